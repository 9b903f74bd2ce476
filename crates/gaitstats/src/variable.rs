//! The kinematic variables: the input columns (Plug-in Gait signs) and the per-leg
//! parameters they become (the paper's signs).

use serde::Serialize;

pub use gait_core::Column;

/// A per-leg parameter, in the paper's signs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// −ankle_dorsiflexion, deg.
    AnklePlantarflexion,
    /// −pelvis_rotation, deg (the simulated/measured side moves back).
    PelvicRetraction,
    /// hip_rotation, deg.
    HipInternalRotation,
    /// pelvis_tilt, deg, anterior +.
    PelvisTilt,
    /// pelvis_obliquity, deg, up +.
    PelvisObliquity,
    /// hip_flexion, deg.
    HipFlexion,
    /// hip_adduction, deg.
    HipAdduction,
    /// knee_flexion, deg.
    KneeFlexion,
    /// foot_progression, deg, internal +.
    FootProgression,
    /// ankle_moment, N·m/kg, plantarflexor +.
    AnkleMoment,
    /// ankle_power, W/kg, generation +.
    AnklePower,
}

impl Parameter {
    /// Every parameter, in output order (the study's three first).
    pub const ALL: [Parameter; 11] = [
        Parameter::AnklePlantarflexion,
        Parameter::PelvicRetraction,
        Parameter::HipInternalRotation,
        Parameter::PelvisTilt,
        Parameter::PelvisObliquity,
        Parameter::HipFlexion,
        Parameter::HipAdduction,
        Parameter::KneeFlexion,
        Parameter::FootProgression,
        Parameter::AnkleMoment,
        Parameter::AnklePower,
    ];

    /// The parameter's name in every output.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::AnklePlantarflexion => "ankle_plantarflexion",
            Parameter::PelvicRetraction => "pelvic_retraction",
            Parameter::HipInternalRotation => "hip_internal_rotation",
            Parameter::PelvisTilt => "pelvis_tilt",
            Parameter::PelvisObliquity => "pelvis_obliquity",
            Parameter::HipFlexion => "hip_flexion",
            Parameter::HipAdduction => "hip_adduction",
            Parameter::KneeFlexion => "knee_flexion",
            Parameter::FootProgression => "foot_progression",
            Parameter::AnkleMoment => "ankle_moment",
            Parameter::AnklePower => "ankle_power",
        }
    }

    /// Looks a parameter up by its output name.
    pub fn from_name(name: &str) -> Option<Parameter> {
        Parameter::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The unit, for table headers.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::AnkleMoment => "N·m/kg",
            Parameter::AnklePower => "W/kg",
            _ => "deg",
        }
    }

    /// The input column it comes from and the sign that turns it into the paper's.
    pub fn source(self) -> (Column, f64) {
        match self {
            Parameter::AnklePlantarflexion => (Column::AnkleDorsiflexion, -1.0),
            Parameter::PelvicRetraction => (Column::PelvisRotation, -1.0),
            Parameter::HipInternalRotation => (Column::HipRotation, 1.0),
            Parameter::PelvisTilt => (Column::PelvisTilt, 1.0),
            Parameter::PelvisObliquity => (Column::PelvisObliquity, 1.0),
            Parameter::HipFlexion => (Column::HipFlexion, 1.0),
            Parameter::HipAdduction => (Column::HipAdduction, 1.0),
            Parameter::KneeFlexion => (Column::KneeFlexion, 1.0),
            Parameter::FootProgression => (Column::FootProgression, 1.0),
            Parameter::AnkleMoment => (Column::AnkleMoment, 1.0),
            Parameter::AnklePower => (Column::AnklePower, 1.0),
        }
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

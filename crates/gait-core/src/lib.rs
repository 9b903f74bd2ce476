//! `gait-core`: the vocabulary every gaitkit crate shares, in one place — the body
//! [`Side`] and the kinematics table's [`Column`]s (names, units, signs). The
//! statistics (`gaitstats`), the model (`triceps-sim`) and the C3D reader
//! (`gait-c3d`) all use these types; none defines its own. The column lists of the
//! legs table ([`legs`]) and of the per-cycle spatiotemporal table
//! ([`spatiotemporal`]) live here too, for the readers and the writers alike.
//!
//! ```
//! use gait_core::{Column, Side};
//!
//! assert_eq!(Side::parse(" l "), Some(Side::Left));
//! assert_eq!(Side::Left.opposite().letter(), "R");
//! assert_eq!(Column::AnkleDorsiflexion.name(), "ankle_dorsiflexion");
//! assert!(Column::AnklePower.may_be_empty());
//! ```

pub mod cancel;
pub mod echo;
pub mod input;
pub mod legs;
pub mod output;
pub mod spatiotemporal;
pub mod spreadsheet;

use std::fmt;

use serde::{Deserialize, Serialize};

/// A leg, or a side of the body. Serialised as `L` / `R`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Side {
    #[serde(rename = "L")]
    /// The left leg or side (`L`).
    Left,
    #[serde(rename = "R")]
    /// The right leg or side (`R`).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// Parses `L` or `R` (either case, surrounding blanks ignored).
    pub fn parse(s: &str) -> Option<Side> {
        match s.trim() {
            "L" | "l" => Some(Side::Left),
            "R" | "r" => Some(Side::Right),
            _ => None,
        }
    }

    /// The side's place in [`Side::BOTH`]: 0 left, 1 right.
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// The other side.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// `L` or `R`, as the tables write it.
    pub fn letter(self) -> &'static str {
        match self {
            Side::Left => "L",
            Side::Right => "R",
        }
    }

    /// The sign of the side's lab Y (lab Y points to the left, ISB): −1 right, +1 left.
    pub fn y_sign(self) -> f64 {
        match self {
            Side::Right => -1.0,
            Side::Left => 1.0,
        }
    }
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.letter())
    }
}

/// An input column of the kinematics table, in the Plug-in Gait / Conventional Gait
/// Model convention.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Column {
    /// Pelvic tilt, deg, anterior +.
    PelvisTilt,
    /// Pelvic obliquity, deg, up +.
    PelvisObliquity,
    /// Pelvic rotation, deg, forward (internal) +.
    PelvisRotation,
    /// Hip flexion, deg, flexion +.
    HipFlexion,
    /// Hip adduction, deg, adduction +.
    HipAdduction,
    /// Hip rotation, deg, internal +.
    HipRotation,
    /// Knee flexion, deg, flexion +.
    KneeFlexion,
    /// Ankle dorsiflexion, deg, dorsiflexion +.
    AnkleDorsiflexion,
    /// Foot progression, deg, internal +.
    FootProgression,
    /// Ankle moment, N·m/kg, plantarflexor +. May be empty.
    AnkleMoment,
    /// Ankle power, W/kg, generation +. May be empty.
    AnklePower,
    /// knee_adduction, deg, varus (adduction) +. Optional (import-c3d), may be empty.
    KneeAdduction,
    /// knee_rotation, deg, internal rotation +. Optional (import-c3d), may be empty.
    KneeRotation,
    /// ankle_inversion, deg, inversion +. Optional (import-c3d), may be empty.
    AnkleInversion,
    /// ankle_rotation, deg, internal rotation +. Optional (import-c3d), may be empty.
    AnkleRotation,
    /// foot_progression_tilt, deg, as Plug-in Gait (FootProgressAngles X). Optional (import-c3d), may be empty.
    FootProgressionTilt,
    /// foot_progression_obliquity, deg, as Plug-in Gait (FootProgressAngles Y). Optional (import-c3d), may be empty.
    FootProgressionObliquity,
    /// thorax_tilt, deg, as Plug-in Gait (ThoraxAngles X). Optional (import-c3d), may be empty.
    ThoraxTilt,
    /// thorax_obliquity, deg, as Plug-in Gait (ThoraxAngles Y). Optional (import-c3d), may be empty.
    ThoraxObliquity,
    /// thorax_rotation, deg, as Plug-in Gait (ThoraxAngles Z). Optional (import-c3d), may be empty.
    ThoraxRotation,
    /// spine_flexion, deg, as Plug-in Gait (SpineAngles X). Optional (import-c3d), may be empty.
    SpineFlexion,
    /// spine_lateral_flexion, deg, as Plug-in Gait (SpineAngles Y). Optional (import-c3d), may be empty.
    SpineLateralFlexion,
    /// spine_rotation, deg, as Plug-in Gait (SpineAngles Z). Optional (import-c3d), may be empty.
    SpineRotation,
    /// shoulder_flexion, deg, as Plug-in Gait (ShoulderAngles X). Optional (import-c3d), may be empty.
    ShoulderFlexion,
    /// shoulder_abduction, deg, as Plug-in Gait (ShoulderAngles Y). Optional (import-c3d), may be empty.
    ShoulderAbduction,
    /// shoulder_rotation, deg, as Plug-in Gait (ShoulderAngles Z). Optional (import-c3d), may be empty.
    ShoulderRotation,
    /// elbow_flexion, deg, flexion +. Optional (import-c3d), may be empty.
    ElbowFlexion,
    /// hip_moment_sagittal, N·m/kg, Plug-in Gait internal moment (extensor +). Optional (import-c3d), may be empty.
    HipMomentSagittal,
    /// hip_moment_frontal, N·m/kg, as Plug-in Gait's internal moment (HipMoment Y). Optional (import-c3d), may be empty.
    HipMomentFrontal,
    /// hip_moment_transverse, N·m/kg, as Plug-in Gait's internal moment (HipMoment Z). Optional (import-c3d), may be empty.
    HipMomentTransverse,
    /// knee_moment_sagittal, N·m/kg, Plug-in Gait internal moment (extensor +). Optional (import-c3d), may be empty.
    KneeMomentSagittal,
    /// knee_moment_frontal, N·m/kg, as Plug-in Gait's internal moment (KneeMoment Y). Optional (import-c3d), may be empty.
    KneeMomentFrontal,
    /// knee_moment_transverse, N·m/kg, as Plug-in Gait's internal moment (KneeMoment Z). Optional (import-c3d), may be empty.
    KneeMomentTransverse,
    /// ankle_moment_frontal, N·m/kg, as Plug-in Gait's internal moment (AnkleMoment Y). Optional (import-c3d), may be empty.
    AnkleMomentFrontal,
    /// ankle_moment_transverse, N·m/kg, as Plug-in Gait's internal moment (AnkleMoment Z). Optional (import-c3d), may be empty.
    AnkleMomentTransverse,
    /// hip_power, W/kg, generation +. Optional (import-c3d), may be empty.
    HipPower,
    /// knee_power, W/kg, generation +. Optional (import-c3d), may be empty.
    KneePower,
}

impl Column {
    /// The core columns, in the table's order: the nine angles and the ankle kinetics
    /// every kinematics table may have (the sample's, the normative set's).
    pub const ALL: [Column; 11] = [
        Column::PelvisTilt,
        Column::PelvisObliquity,
        Column::PelvisRotation,
        Column::HipFlexion,
        Column::HipAdduction,
        Column::HipRotation,
        Column::KneeFlexion,
        Column::AnkleDorsiflexion,
        Column::FootProgression,
        Column::AnkleMoment,
        Column::AnklePower,
    ];

    /// The optional columns `gaitkit import-c3d` writes after the core ones (the rest of
    /// the Plug-in Gait output), in the table's order.
    pub const OPTIONAL: [Column; 26] = [
        Column::KneeAdduction,
        Column::KneeRotation,
        Column::AnkleInversion,
        Column::AnkleRotation,
        Column::FootProgressionTilt,
        Column::FootProgressionObliquity,
        Column::ThoraxTilt,
        Column::ThoraxObliquity,
        Column::ThoraxRotation,
        Column::SpineFlexion,
        Column::SpineLateralFlexion,
        Column::SpineRotation,
        Column::ShoulderFlexion,
        Column::ShoulderAbduction,
        Column::ShoulderRotation,
        Column::ElbowFlexion,
        Column::HipMomentSagittal,
        Column::HipMomentFrontal,
        Column::HipMomentTransverse,
        Column::KneeMomentSagittal,
        Column::KneeMomentFrontal,
        Column::KneeMomentTransverse,
        Column::AnkleMomentFrontal,
        Column::AnkleMomentTransverse,
        Column::HipPower,
        Column::KneePower,
    ];

    /// Every column: [`Column::ALL`] then [`Column::OPTIONAL`].
    pub const EVERY: [Column; 37] = {
        let mut out = [Column::PelvisTilt; 37];
        let mut i = 0;
        while i < 11 {
            out[i] = Column::ALL[i];
            i += 1;
        }
        while i < 37 {
            out[i] = Column::OPTIONAL[i - 11];
            i += 1;
        }
        out
    };

    /// The columns every kinematics file must have (the study's variables).
    pub const REQUIRED: [Column; 3] = [
        Column::AnkleDorsiflexion,
        Column::PelvisRotation,
        Column::HipRotation,
    ];

    /// The column's name in the CSV header.
    pub const fn name(self) -> &'static str {
        match self {
            Column::PelvisTilt => "pelvis_tilt",
            Column::PelvisObliquity => "pelvis_obliquity",
            Column::PelvisRotation => "pelvis_rotation",
            Column::HipFlexion => "hip_flexion",
            Column::HipAdduction => "hip_adduction",
            Column::HipRotation => "hip_rotation",
            Column::KneeFlexion => "knee_flexion",
            Column::AnkleDorsiflexion => "ankle_dorsiflexion",
            Column::FootProgression => "foot_progression",
            Column::AnkleMoment => "ankle_moment",
            Column::AnklePower => "ankle_power",
            Column::KneeAdduction => "knee_adduction",
            Column::KneeRotation => "knee_rotation",
            Column::AnkleInversion => "ankle_inversion",
            Column::AnkleRotation => "ankle_rotation",
            Column::FootProgressionTilt => "foot_progression_tilt",
            Column::FootProgressionObliquity => "foot_progression_obliquity",
            Column::ThoraxTilt => "thorax_tilt",
            Column::ThoraxObliquity => "thorax_obliquity",
            Column::ThoraxRotation => "thorax_rotation",
            Column::SpineFlexion => "spine_flexion",
            Column::SpineLateralFlexion => "spine_lateral_flexion",
            Column::SpineRotation => "spine_rotation",
            Column::ShoulderFlexion => "shoulder_flexion",
            Column::ShoulderAbduction => "shoulder_abduction",
            Column::ShoulderRotation => "shoulder_rotation",
            Column::ElbowFlexion => "elbow_flexion",
            Column::HipMomentSagittal => "hip_moment_sagittal",
            Column::HipMomentFrontal => "hip_moment_frontal",
            Column::HipMomentTransverse => "hip_moment_transverse",
            Column::KneeMomentSagittal => "knee_moment_sagittal",
            Column::KneeMomentFrontal => "knee_moment_frontal",
            Column::KneeMomentTransverse => "knee_moment_transverse",
            Column::AnkleMomentFrontal => "ankle_moment_frontal",
            Column::AnkleMomentTransverse => "ankle_moment_transverse",
            Column::HipPower => "hip_power",
            Column::KneePower => "knee_power",
        }
    }

    /// The identifying and timing columns before the value columns, in order.
    pub const KEY_COLUMNS: [&'static str; 6] = [
        "patient_id",
        "side",
        "visit_date",
        "trial",
        "cycle_pct",
        "foot_off_pct",
    ];

    /// Kinetics and the optional columns may be empty for a sample; the core angles
    /// never.
    pub fn may_be_empty(self) -> bool {
        matches!(self, Column::AnkleMoment | Column::AnklePower) || self.is_optional()
    }

    /// Whether the column is one of [`Column::OPTIONAL`].
    pub const fn is_optional(self) -> bool {
        self as usize >= Column::ALL.len()
    }

    /// What the column holds.
    pub const fn quantity(self) -> Quantity {
        match self {
            Column::AnkleMoment
            | Column::HipMomentSagittal
            | Column::HipMomentFrontal
            | Column::HipMomentTransverse
            | Column::KneeMomentSagittal
            | Column::KneeMomentFrontal
            | Column::KneeMomentTransverse
            | Column::AnkleMomentFrontal
            | Column::AnkleMomentTransverse => Quantity::Moment,
            Column::AnklePower | Column::HipPower | Column::KneePower => Quantity::Power,
            _ => Quantity::Angle,
        }
    }

    /// The unit (`deg`, `N·m/kg`, `W/kg`).
    pub const fn unit(self) -> &'static str {
        self.quantity().unit()
    }

    /// What a positive value means, in Plug-in Gait signs (as the table stores it).
    pub const fn positive(self) -> &'static str {
        match self {
            Column::PelvisTilt => "anterior +",
            Column::PelvisObliquity => "up +",
            Column::PelvisRotation => "forward (internal) +",
            Column::HipFlexion => "flexion +",
            Column::HipAdduction => "adduction +",
            Column::HipRotation => "internal +",
            Column::KneeFlexion => "flexion +",
            Column::AnkleDorsiflexion => "dorsiflexion +",
            Column::FootProgression => "internal +",
            Column::AnkleMoment => "plantarflexor +",
            Column::AnklePower => "generation +",
            Column::KneeAdduction => "varus (adduction) +",
            Column::KneeRotation => "internal rotation +",
            Column::AnkleInversion => "inversion +",
            Column::AnkleRotation => "internal rotation +",
            Column::FootProgressionTilt => "as Plug-in Gait (FootProgressAngles X)",
            Column::FootProgressionObliquity => "as Plug-in Gait (FootProgressAngles Y)",
            Column::ThoraxTilt => "as Plug-in Gait (ThoraxAngles X)",
            Column::ThoraxObliquity => "as Plug-in Gait (ThoraxAngles Y)",
            Column::ThoraxRotation => "as Plug-in Gait (ThoraxAngles Z)",
            Column::SpineFlexion => "as Plug-in Gait (SpineAngles X)",
            Column::SpineLateralFlexion => "as Plug-in Gait (SpineAngles Y)",
            Column::SpineRotation => "as Plug-in Gait (SpineAngles Z)",
            Column::ShoulderFlexion => "as Plug-in Gait (ShoulderAngles X)",
            Column::ShoulderAbduction => "as Plug-in Gait (ShoulderAngles Y)",
            Column::ShoulderRotation => "as Plug-in Gait (ShoulderAngles Z)",
            Column::ElbowFlexion => "flexion +",
            Column::HipMomentSagittal => "Plug-in Gait internal moment (extensor +)",
            Column::HipMomentFrontal => "as Plug-in Gait's internal moment (HipMoment Y)",
            Column::HipMomentTransverse => "as Plug-in Gait's internal moment (HipMoment Z)",
            Column::KneeMomentSagittal => "Plug-in Gait internal moment (extensor +)",
            Column::KneeMomentFrontal => "as Plug-in Gait's internal moment (KneeMoment Y)",
            Column::KneeMomentTransverse => "as Plug-in Gait's internal moment (KneeMoment Z)",
            Column::AnkleMomentFrontal => "as Plug-in Gait's internal moment (AnkleMoment Y)",
            Column::AnkleMomentTransverse => "as Plug-in Gait's internal moment (AnkleMoment Z)",
            Column::HipPower => "generation +",
            Column::KneePower => "generation +",
        }
    }

    /// The column of a header name.
    pub fn from_name(name: &str) -> Option<Column> {
        Column::EVERY.into_iter().find(|c| c.name() == name)
    }

    /// Index into [`Column::EVERY`] (for a core column also into [`Column::ALL`]).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a kinematics column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// An angle, deg.
    Angle,
    /// A joint moment per kg body mass, N·m/kg.
    Moment,
    /// A joint power per kg body mass, W/kg.
    Power,
}

impl Quantity {
    /// `deg`, `N·m/kg` or `W/kg`.
    pub const fn unit(self) -> &'static str {
        match self {
            Quantity::Angle => "deg",
            Quantity::Moment => "N·m/kg",
            Quantity::Power => "W/kg",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_once_in_order_with_its_index() {
        for (i, c) in Column::EVERY.into_iter().enumerate() {
            assert_eq!(c.index(), i);
            assert_eq!(Column::from_name(c.name()), Some(c));
            assert_eq!(c.is_optional(), i >= Column::ALL.len());
        }
        assert_eq!(Column::KneePower.unit(), "W/kg");
        assert_eq!(Column::HipMomentSagittal.quantity(), Quantity::Moment);
        assert!(Column::ThoraxTilt.may_be_empty());
        assert!(!Column::KneeFlexion.may_be_empty());
    }
}

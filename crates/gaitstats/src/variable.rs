//! The kinematic variables: the input columns (Plug-in Gait signs) and the per-leg
//! parameters they become (the paper's signs).

pub use gait_core::Column;

/// A spatiotemporal parameter: the mean over a leg's cycles of one column of the
/// per-cycle table `gaitkit import-c3d --spatiotemporal-out` writes
/// ([`crate::ingest::spatiotemporal`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Spatiotemporal {
    /// Stride time, s.
    StrideTime,
    /// Cadence, steps/min.
    Cadence,
    /// Foot off, % of the cycle.
    FootOff,
    /// Opposite foot off, % of the cycle.
    OppositeFootOff,
    /// Opposite foot contact, % of the cycle.
    OppositeFootContact,
    /// Step time, s.
    StepTime,
    /// Single support, s.
    SingleSupport,
    /// Double support, s.
    DoubleSupport,
    /// Stride length, m.
    StrideLength,
    /// Step length, m.
    StepLength,
    /// Walking speed, m/s.
    WalkingSpeed,
    /// Step width, m.
    StepWidth,
}

impl Spatiotemporal {
    /// Every spatiotemporal parameter, in the table's column order.
    pub const ALL: [Spatiotemporal; 12] = [
        Spatiotemporal::StrideTime,
        Spatiotemporal::Cadence,
        Spatiotemporal::FootOff,
        Spatiotemporal::OppositeFootOff,
        Spatiotemporal::OppositeFootContact,
        Spatiotemporal::StepTime,
        Spatiotemporal::SingleSupport,
        Spatiotemporal::DoubleSupport,
        Spatiotemporal::StrideLength,
        Spatiotemporal::StepLength,
        Spatiotemporal::WalkingSpeed,
        Spatiotemporal::StepWidth,
    ];

    /// The parameter's name (`cadence`, `walking_speed`, …; the foot off, whose
    /// plain name would clash with the legs' `foot_off_pct`, is
    /// `spatiotemporal_foot_off`).
    pub const fn name(self) -> &'static str {
        match self {
            Spatiotemporal::StrideTime => "stride_time",
            Spatiotemporal::Cadence => "cadence",
            Spatiotemporal::FootOff => "spatiotemporal_foot_off",
            Spatiotemporal::OppositeFootOff => "opposite_foot_off",
            Spatiotemporal::OppositeFootContact => "opposite_foot_contact",
            Spatiotemporal::StepTime => "step_time",
            Spatiotemporal::SingleSupport => "single_support",
            Spatiotemporal::DoubleSupport => "double_support",
            Spatiotemporal::StrideLength => "stride_length",
            Spatiotemporal::StepLength => "step_length",
            Spatiotemporal::WalkingSpeed => "walking_speed",
            Spatiotemporal::StepWidth => "step_width",
        }
    }

    /// The column of the per-cycle table it is read from (its entry of
    /// [`gait_core::spatiotemporal::PARAMETER_COLUMNS`], in the order of [`ALL`](Self::ALL)).
    pub const fn column(self) -> &'static str {
        gait_core::spatiotemporal::PARAMETER_COLUMNS[self as usize]
    }

    /// The unit: `s`, `steps/min`, `% of cycle`, `m`, `m/s`.
    pub const fn unit(self) -> &'static str {
        match self {
            Spatiotemporal::StrideTime
            | Spatiotemporal::StepTime
            | Spatiotemporal::SingleSupport
            | Spatiotemporal::DoubleSupport => "s",
            Spatiotemporal::Cadence => "steps/min",
            Spatiotemporal::FootOff
            | Spatiotemporal::OppositeFootOff
            | Spatiotemporal::OppositeFootContact => "% of cycle",
            Spatiotemporal::StrideLength
            | Spatiotemporal::StepLength
            | Spatiotemporal::StepWidth => "m",
            Spatiotemporal::WalkingSpeed => "m/s",
        }
    }

    /// Index into [`Spatiotemporal::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The names of the nine Gait Variable Scores as parameters, in
/// [`crate::indices::GPS_VARIABLES`] order.
const GVS_NAMES: [&str; 9] = [
    "gvs_pelvis_tilt",
    "gvs_pelvis_obliquity",
    "gvs_pelvis_rotation",
    "gvs_hip_flexion",
    "gvs_hip_adduction",
    "gvs_hip_rotation",
    "gvs_knee_flexion",
    "gvs_ankle_dorsiflexion",
    "gvs_foot_progression",
];

/// A per-leg parameter, in the paper's signs.
///
/// Two kinds: a **windowed** parameter is the mean of a curve over a window
/// (`PARAMETER@WINDOW`: the study's variables, and every optional kinematics column);
/// a **leg-level** parameter is one number per leg with no window (the Gait Profile
/// Score `gps`, the Gait Variable Scores `gvs_<variable>`, the spatiotemporal
/// parameters). Serialised as its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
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
    /// An optional kinematics column (one of [`Column::OPTIONAL`]) under its own name,
    /// in Plug-in Gait signs (the paper defines no other sign for them).
    Optional(Column),
    /// The leg's Gait Profile Score, deg (leg-level).
    Gps,
    /// The leg's Gait Variable Score of one of the nine GPS variables, deg (leg-level).
    Gvs(Column),
    /// The leg's Gait Deviation Index (Schwartz & Rozumalski 2008) against a lab's
    /// controls, the mean over its trials; no unit (controls: 100 ± 10), unit `points` (leg-level).
    Gdi,
    /// A spatiotemporal parameter (leg-level).
    Spatiotemporal(Spatiotemporal),
}

impl serde::Serialize for Parameter {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl Parameter {
    /// The study's parameters (core columns), in output order (the study's three first).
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

    /// Every windowed parameter: [`Parameter::ALL`], then one per optional column.
    pub fn windowed() -> impl Iterator<Item = Parameter> {
        Parameter::ALL
            .into_iter()
            .chain(Column::OPTIONAL.into_iter().map(Parameter::Optional))
    }

    /// Every leg-level parameter: `gps`, the nine `gvs_<variable>`, the spatiotemporal
    /// parameters, `gdi`.
    pub fn leg_level() -> impl Iterator<Item = Parameter> {
        std::iter::once(Parameter::Gps)
            .chain(
                crate::indices::GPS_VARIABLES
                    .into_iter()
                    .map(Parameter::Gvs),
            )
            .chain(
                Spatiotemporal::ALL
                    .into_iter()
                    .map(Parameter::Spatiotemporal),
            )
            .chain(std::iter::once(Parameter::Gdi))
    }

    /// Every parameter: windowed, then leg-level.
    pub fn every() -> impl Iterator<Item = Parameter> {
        Parameter::windowed().chain(Parameter::leg_level())
    }

    /// Whether the parameter is one number per leg, with no window.
    pub fn is_leg_level(self) -> bool {
        matches!(
            self,
            Parameter::Gps | Parameter::Gvs(_) | Parameter::Spatiotemporal(_) | Parameter::Gdi
        )
    }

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
            Parameter::Optional(c) => c.name(),
            Parameter::Gps => "gps",
            Parameter::Gvs(c) => crate::indices::GPS_VARIABLES
                .iter()
                .position(|x| *x == c)
                .map_or("gvs", |i| GVS_NAMES[i]),
            Parameter::Spatiotemporal(s) => s.name(),
            Parameter::Gdi => "gdi",
        }
    }

    /// Looks a parameter up by its output name.
    pub fn from_name(name: &str) -> Option<Parameter> {
        Parameter::every().find(|p| p.name() == name)
    }

    /// The unit, for table headers.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::AnkleMoment => "N·m/kg",
            Parameter::AnklePower => "W/kg",
            Parameter::Optional(c) => c.unit(),
            Parameter::Spatiotemporal(s) => s.unit(),
            Parameter::Gdi => "points",
            _ => "deg",
        }
    }

    /// The unit as a column name writes it: `Nm_per_kg`, `W_per_kg`, `steps_per_min`,
    /// `pct`, `m_s`, else the unit itself (`deg`, `s`, `m`, `points`).
    pub fn unit_tag(self) -> &'static str {
        match self.unit() {
            "N·m/kg" => "Nm_per_kg",
            "W/kg" => "W_per_kg",
            "steps/min" => "steps_per_min",
            "% of cycle" => "pct",
            "m/s" => "m_s",
            u => u,
        }
    }

    /// The input column a windowed parameter comes from and the sign that turns it
    /// into the paper's; `None` for a leg-level parameter.
    pub fn curve_source(self) -> Option<(Column, f64)> {
        Some(match self {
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
            Parameter::Optional(c) => (c, 1.0),
            Parameter::Gps | Parameter::Gvs(_) | Parameter::Spatiotemporal(_) | Parameter::Gdi => {
                return None
            }
        })
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

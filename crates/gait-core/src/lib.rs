//! `gait-core`: the vocabulary every gaitkit crate shares, in one place — the body
//! [`Side`] and the kinematics table's [`Column`]s (names, units, signs). The
//! statistics (`gaitstats`), the model (`triceps-sim`) and the C3D reader
//! (`gait-c3d`) all use these types; none defines its own.
//!
//! ```
//! use gait_core::{Column, Side};
//!
//! assert_eq!(Side::parse(" l "), Some(Side::Left));
//! assert_eq!(Side::Left.opposite().letter(), "R");
//! assert_eq!(Column::AnkleDorsiflexion.name(), "ankle_dorsiflexion");
//! assert!(Column::AnklePower.may_be_empty());
//! ```

use std::fmt;

use serde::{Deserialize, Serialize};

/// A leg, or a side of the body. Serialised as `L` / `R`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Side {
    #[serde(rename = "L")]
    Left,
    #[serde(rename = "R")]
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
}

impl Column {
    /// Every column, in the table's order.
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

    /// Kinetics may be empty for a sample; angles never.
    pub fn may_be_empty(self) -> bool {
        matches!(self, Column::AnkleMoment | Column::AnklePower)
    }

    /// Index into [`Column::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

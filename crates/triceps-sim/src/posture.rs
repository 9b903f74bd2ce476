//! Start postures as data: the shipped `data/postures.toml` (both ankle sets, `equinus`
//! and `perry`) or a user's file of the same form.
//!
//! ```toml
//! [swing_leg]              # the other leg in the gait-phase postures
//! hip_flexion_deg = 20.0
//! knee_flexion_deg = 50.0
//! ankle = "sole_level"     # or an ankle dorsiflexion in degrees
//!
//! [[set]]
//! name = "equinus"
//! [[set.posture]]
//! name = "standing"
//! hip_flexion_deg = 0.0
//! knee_flexion_deg = 0.0
//! ankle_dorsiflexion_deg = -15.0
//! other_leg = "same"       # "same": both legs take the posture; "swing": swing_leg
//! ```
//!
//! Angles are for the simulated leg, in degrees: hip and knee flexion +, ankle
//! dorsiflexion +. Trunk upright, pelvis level, arms hanging.

// PostureError carries the file, set, posture, field and value as fields (the
// crate's error convention); that makes it larger than clippy's default limit.
#![allow(clippy::result_large_err)]

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::PostureError;

/// The shipped posture file, the workspace's `data/postures.toml`, embedded at build
/// time.
pub const BUILTIN_POSTURES: &str = include_str!("../../../data/postures.toml");

/// How a leg's ankle is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AnkleSetting {
    /// Dorsiflexion (deg, + dorsiflexion).
    DorsiflexionDeg(f64),
    /// Whatever ankle angle makes the sole's heel-to-toe axis horizontal.
    SoleLevel,
}

/// The joint angles of one leg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LegAngles {
    /// Hip flexion (deg, + flexion), in the sagittal plane.
    pub hip_flexion_deg: f64,
    /// Knee flexion (deg, + flexion).
    pub knee_flexion_deg: f64,
    /// The ankle: a fixed dorsiflexion, or (the swing leg's default) whatever keeps
    /// the sole level.
    pub ankle: AnkleSetting,
}

/// What the other (non-simulated) leg does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OtherLeg {
    /// Both legs take the posture (standing, crouch).
    Same,
    /// The other leg is in swing (the file's `[swing_leg]`).
    Swing,
}

/// One start posture, both legs resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Posture {
    /// The set it belongs to (e.g. `equinus`).
    pub set: String,
    /// The posture's name (e.g. `standing`, `mid_stance`), unique within its set.
    pub name: String,
    /// The simulated leg.
    pub simulated: LegAngles,
    /// The other leg.
    pub other: LegAngles,
    /// Whether the other leg copies the simulated one or is in swing (the file's
    /// `other_leg`).
    pub other_leg: OtherLeg,
}

/// A named set of postures (e.g. `equinus`, `perry`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PostureSet {
    /// The set's name, unique within its file.
    pub name: String,
    /// Its postures, in file order (at least one).
    pub postures: Vec<Posture>,
}

impl PostureSet {
    /// The posture called `name`.
    pub fn posture(&self, name: &str) -> Option<&Posture> {
        self.postures.iter().find(|p| p.name == name)
    }
}

/// A posture file: its sets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PostureLibrary {
    /// Where it came from (a path, or `builtin:data/postures.toml`).
    pub source: PathBuf,
    /// Its posture sets, in file order (at least one).
    pub sets: Vec<PostureSet>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    swing_leg: RawSwing,
    set: Vec<RawSet>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawAnkle {
    Degrees(f64),
    Keyword(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSwing {
    hip_flexion_deg: f64,
    knee_flexion_deg: f64,
    ankle: RawAnkle,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSet {
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    posture: Vec<RawPosture>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPosture {
    name: String,
    hip_flexion_deg: f64,
    knee_flexion_deg: f64,
    ankle_dorsiflexion_deg: f64,
    other_leg: OtherLeg,
}

/// Largest magnitude accepted for a joint angle in a posture file (deg).
const MAX_ABS_ANGLE_DEG: f64 = 180.0;

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

impl PostureLibrary {
    /// The shipped `data/postures.toml`.
    pub fn builtin() -> Result<Self, PostureError> {
        Self::parse(BUILTIN_POSTURES, Path::new("builtin:data/postures.toml"))
    }

    /// Read a posture file.
    pub fn from_file(path: &Path) -> Result<Self, PostureError> {
        let text =
            gait_core::input::read_text_bounded(path).map_err(|source| PostureError::Io {
                path: path.to_owned(),
                source,
            })?;
        Self::parse(&text, path)
    }

    /// Parse posture-file text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, PostureError> {
        let raw: RawFile = toml::from_str(text).map_err(|e: toml::de::Error| {
            let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
            PostureError::Parse {
                path: path.to_owned(),
                line,
                column,
                reason: gait_core::echo::clip_lines(e.message()),
            }
        })?;
        let value_err = |set: &str, posture: &str, field: &str, value: String, reason: &str| {
            PostureError::Value {
                path: path.to_owned(),
                set: set.to_owned(),
                posture: posture.to_owned(),
                field: field.to_owned(),
                value,
                reason: reason.to_owned(),
            }
        };
        let check = |set: &str, posture: &str, field: &str, x: f64| {
            if !x.is_finite() || x.abs() > MAX_ABS_ANGLE_DEG {
                Err(value_err(
                    set,
                    posture,
                    field,
                    x.to_string(),
                    "must be a finite angle within ±180°",
                ))
            } else {
                Ok(x)
            }
        };
        let swing_ankle = match raw.swing_leg.ankle {
            RawAnkle::Degrees(x) => {
                AnkleSetting::DorsiflexionDeg(check("swing_leg", "-", "ankle", x)?)
            }
            RawAnkle::Keyword(k) if k == "sole_level" => AnkleSetting::SoleLevel,
            RawAnkle::Keyword(k) => {
                return Err(value_err(
                    "swing_leg",
                    "-",
                    "ankle",
                    format!("\"{k}\""),
                    "expected a dorsiflexion in degrees or \"sole_level\"",
                ))
            }
        };
        let swing = LegAngles {
            hip_flexion_deg: check(
                "swing_leg",
                "-",
                "hip_flexion_deg",
                raw.swing_leg.hip_flexion_deg,
            )?,
            knee_flexion_deg: check(
                "swing_leg",
                "-",
                "knee_flexion_deg",
                raw.swing_leg.knee_flexion_deg,
            )?,
            ankle: swing_ankle,
        };
        let mut sets: Vec<PostureSet> = Vec::new();
        for s in raw.set {
            if sets.iter().any(|x| x.name == s.name) {
                return Err(value_err(
                    &s.name,
                    "-",
                    "name",
                    s.name.clone(),
                    "duplicate set name",
                ));
            }
            let mut postures: Vec<Posture> = Vec::new();
            for p in s.posture {
                if postures.iter().any(|x| x.name == p.name) {
                    return Err(value_err(
                        &s.name,
                        &p.name,
                        "name",
                        p.name.clone(),
                        "duplicate posture name",
                    ));
                }
                let leg = LegAngles {
                    hip_flexion_deg: check(&s.name, &p.name, "hip_flexion_deg", p.hip_flexion_deg)?,
                    knee_flexion_deg: check(
                        &s.name,
                        &p.name,
                        "knee_flexion_deg",
                        p.knee_flexion_deg,
                    )?,
                    ankle: AnkleSetting::DorsiflexionDeg(check(
                        &s.name,
                        &p.name,
                        "ankle_dorsiflexion_deg",
                        p.ankle_dorsiflexion_deg,
                    )?),
                };
                postures.push(Posture {
                    set: s.name.clone(),
                    name: p.name,
                    simulated: leg,
                    other: match p.other_leg {
                        OtherLeg::Same => leg,
                        OtherLeg::Swing => swing,
                    },
                    other_leg: p.other_leg,
                });
            }
            if postures.is_empty() {
                return Err(value_err(
                    &s.name,
                    "-",
                    "posture",
                    "[]".into(),
                    "a set needs at least one posture",
                ));
            }
            sets.push(PostureSet {
                name: s.name,
                postures,
            });
        }
        if sets.is_empty() {
            return Err(PostureError::Parse {
                path: path.to_owned(),
                line: 1,
                column: 1,
                reason: "no [[set]] in the file".into(),
            });
        }
        Ok(Self {
            source: path.to_owned(),
            sets,
        })
    }

    /// The set called `name`.
    pub fn set(&self, name: &str) -> Result<&PostureSet, PostureError> {
        self.sets
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| PostureError::NotFound {
                path: self.source.clone(),
                what: "posture set",
                name: name.to_owned(),
                available: self
                    .sets
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
}

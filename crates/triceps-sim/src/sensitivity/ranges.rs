//! The factors of a sensitivity study, read from a ranges file (the shipped
//! `data/sensitivity.toml` or a user's file of the same form):
//!
//! ```toml
//! [[parameter]]
//! name = "spine_twist_stiffness_n_m_per_rad"   # a model parameter (Parameters)
//! distribution = "log_uniform"                 # uniform | log_uniform | normal | discrete
//! low = 25.0
//! high = 400.0
//! reason = "four parallel springs give no twist stiffness; the paper names none"
//!
//! [[parameter]]
//! name = "posture.standing.knee_flexion_offset_deg"  # added to a start-posture angle
//! distribution = "uniform"
//! low = 0.0
//! high = 5.0
//! reason = "..."
//!
//! [[parameter]]
//! name = "ankle_set"                           # the start postures' ankle set
//! distribution = "discrete"
//! values = ["equinus", "perry"]
//! reason = "..."
//! ```
//!
//! Names: any numeric field of [`Parameters`]; `posture.<POSTURE>.<hip_flexion |
//! knee_flexion | ankle_dorsiflexion>_offset_deg` (degrees added to the simulated
//! leg's angle of that posture, both legs where the posture has `other_leg =
//! "same"`; default 0); `swing_leg.hip_flexion_deg`, `swing_leg.knee_flexion_deg`
//! (the other leg in the gait-phase postures; default from the posture file); and
//! `ankle_set` (discrete, posture-set names; default the study's posture set).
//! A `normal` factor has mean (low + high)/2 and standard deviation (high − low)/4,
//! so `low`/`high` are the mean ∓ 2 sd (its samples are not truncated).

#![allow(clippy::result_large_err)]

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::params::Parameters;
use crate::posture::{AnkleSetting, PostureLibrary, PostureSet};

/// The shipped ranges file, the workspace's `data/sensitivity.toml`, embedded at
/// build time.
pub const BUILTIN_RANGES: &str = include_str!("../../../../data/sensitivity.toml");

/// How a factor is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on [low, high].
    Uniform,
    /// Uniform in log on [low, high] (both > 0).
    LogUniform,
    /// Normal with mean (low + high)/2 and sd (high − low)/4.
    Normal,
    /// One of `values`, each equally likely.
    Discrete,
}

impl Distribution {
    /// The name in ranges files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Distribution::Uniform => "uniform",
            Distribution::LogUniform => "log_uniform",
            Distribution::Normal => "normal",
            Distribution::Discrete => "discrete",
        }
    }
}

/// Which joint angle of a start posture a factor moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Joint {
    /// Hip flexion (deg).
    HipFlexion,
    /// Knee flexion (deg).
    KneeFlexion,
    /// Ankle dorsiflexion (deg).
    AnkleDorsiflexion,
}

/// What a factor sets.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// A numeric field of [`Parameters`].
    Parameter(String),
    /// Degrees added to one joint angle of one start posture.
    PostureOffset {
        /// The posture.
        posture: String,
        /// The joint angle.
        joint: Joint,
    },
    /// The swing leg's hip or knee flexion (deg, absolute).
    SwingLeg(Joint),
    /// The posture set (its ankle angles).
    AnkleSet,
}

/// A factor's value in one sample.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A numeric factor's value.
    Number(f64),
    /// A discrete factor's category (index into its `values`).
    Category(usize),
}

/// One uncertain input of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    /// The factor's name (the parameter's, or the file's for offsets and sets).
    pub name: String,
    /// What it sets.
    pub target: Target,
    /// How it is sampled.
    pub distribution: Distribution,
    /// Range (uniform, log-uniform) or mean ∓ 2 sd (normal); unused for discrete.
    pub low: f64,
    /// The other end of the range (see `low`).
    pub high: f64,
    /// Categories of a discrete factor.
    pub values: Vec<String>,
    /// The value the model uses without the study.
    pub default: Value,
    /// Why it is uncertain: what the paper does not say.
    pub reason: String,
}

impl Factor {
    /// The factor's value at the unit-interval coordinate `u` ∈ [0, 1): the
    /// inverse of its distribution function.
    pub fn at(&self, u: f64) -> Value {
        let u = u.clamp(0.0, 1.0);
        match self.distribution {
            Distribution::Uniform => Value::Number(self.low + u * (self.high - self.low)),
            Distribution::LogUniform => {
                let (a, b) = (self.low.ln(), self.high.ln());
                Value::Number((a + u * (b - a)).exp())
            }
            Distribution::Normal => {
                let mean = 0.5 * (self.low + self.high);
                let sd = 0.25 * (self.high - self.low);
                // Keep the quantile finite at the interval's ends.
                let p = u.clamp(1e-12, 1.0 - 1e-12);
                Value::Number(mean + sd * standard_normal_quantile(p))
            }
            Distribution::Discrete => {
                let n = self.values.len();
                Value::Category(((u * n as f64) as usize).min(n - 1))
            }
        }
    }

    /// The value as a number (a category's index for a discrete factor).
    pub fn numeric(v: &Value) -> f64 {
        match v {
            Value::Number(x) => *x,
            Value::Category(i) => *i as f64,
        }
    }
}

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1.
pub fn standard_normal_quantile(p: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    Normal::standard().inverse_cdf(p)
}

/// A ranges file that cannot be read or used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RangesError {
    /// The file cannot be read.
    #[error("reading {path}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax or a field of the wrong type; `line`/`column` are 1-based.
    #[error("{path}:{line}:{column}: {reason}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The line (1-based).
        line: usize,
        /// The column (1-based).
        column: usize,
        /// What the TOML reader says.
        reason: String,
    },
    /// A factor that parses but cannot be used.
    #[error("{path}: parameter `{name}`, field `{field}` = {value}: {reason}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The factor.
        name: String,
        /// The field.
        field: String,
        /// Its value, as written.
        value: String,
        /// Why it cannot be used.
        reason: String,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    parameter: Vec<RawFactor>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFactor {
    name: String,
    distribution: Distribution,
    low: Option<f64>,
    high: Option<f64>,
    values: Option<Vec<String>>,
    reason: String,
}

/// The factors of a study, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranges {
    /// Where they came from (a path, or `builtin:data/sensitivity.toml`).
    pub source: PathBuf,
    /// The factors, in file order.
    pub factors: Vec<Factor>,
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

impl Ranges {
    /// The shipped `data/sensitivity.toml`, resolved against `library` and the
    /// study's default posture set `set`.
    pub fn builtin(library: &PostureLibrary, set: &str) -> Result<Self, RangesError> {
        Self::parse(
            BUILTIN_RANGES,
            Path::new("builtin:data/sensitivity.toml"),
            library,
            set,
        )
    }

    /// Read a ranges file.
    pub fn from_file(
        path: &Path,
        library: &PostureLibrary,
        set: &str,
    ) -> Result<Self, RangesError> {
        let text = gait_core::input::read_text_bounded(path).map_err(|source| RangesError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::parse(&text, path, library, set)
    }

    /// Parse ranges-file text; `path` names it in errors. Posture names, swing-leg
    /// defaults and ankle sets are checked against `library`; `set` is the default
    /// of `ankle_set` and the set whose postures the offsets name.
    pub fn parse(
        text: &str,
        path: &Path,
        library: &PostureLibrary,
        set: &str,
    ) -> Result<Self, RangesError> {
        let raw: RawFile = toml::from_str(text).map_err(|e: toml::de::Error| {
            let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
            RangesError::Parse {
                path: path.to_owned(),
                line,
                column,
                reason: gait_core::echo::clip_lines(e.message()),
            }
        })?;
        let defaults = Parameters::default();
        let entries = defaults.entries();
        let default_set = library.sets.iter().find(|s| s.name == set);
        let mut factors: Vec<Factor> = Vec::new();
        for r in raw.parameter {
            let err = |field: &str, value: String, reason: &str| RangesError::Value {
                path: path.to_owned(),
                name: r.name.clone(),
                field: field.to_owned(),
                value,
                reason: reason.to_owned(),
            };
            if factors.iter().any(|f| f.name == r.name) {
                return Err(err("name", r.name.clone(), "listed twice"));
            }
            let (target, default) = if r.name == "ankle_set" {
                (Target::AnkleSet, None)
            } else if let Some(rest) = r.name.strip_prefix("posture.") {
                let (posture, field) = rest.split_once('.').ok_or_else(|| {
                    err(
                        "name",
                        r.name.clone(),
                        "expected posture.<POSTURE>.<JOINT>_offset_deg",
                    )
                })?;
                let joint = match field {
                    "hip_flexion_offset_deg" => Joint::HipFlexion,
                    "knee_flexion_offset_deg" => Joint::KneeFlexion,
                    "ankle_dorsiflexion_offset_deg" => Joint::AnkleDorsiflexion,
                    _ => {
                        return Err(err(
                            "name",
                            r.name.clone(),
                            "expected hip_flexion_offset_deg, knee_flexion_offset_deg or ankle_dorsiflexion_offset_deg",
                        ))
                    }
                };
                if let Some(s) = default_set {
                    if s.posture(posture).is_none() {
                        return Err(err(
                            "name",
                            r.name.clone(),
                            &format!("no posture `{posture}` in set `{set}`"),
                        ));
                    }
                }
                (
                    Target::PostureOffset {
                        posture: posture.to_owned(),
                        joint,
                    },
                    Some(0.0),
                )
            } else if let Some(field) = r.name.strip_prefix("swing_leg.") {
                let joint = match field {
                    "hip_flexion_deg" => Joint::HipFlexion,
                    "knee_flexion_deg" => Joint::KneeFlexion,
                    _ => {
                        return Err(err(
                            "name",
                            r.name.clone(),
                            "expected swing_leg.hip_flexion_deg or swing_leg.knee_flexion_deg",
                        ))
                    }
                };
                let swing = library
                    .sets
                    .iter()
                    .flat_map(|s| s.postures.iter())
                    .find(|p| p.other_leg == crate::posture::OtherLeg::Swing)
                    .map(|p| p.other);
                let d = swing.map(|l| match joint {
                    Joint::HipFlexion => l.hip_flexion_deg,
                    _ => l.knee_flexion_deg,
                });
                (Target::SwingLeg(joint), Some(d.unwrap_or(0.0)))
            } else {
                match entries.iter().find(|(n, _)| *n == r.name) {
                    Some((_, toml::Value::Float(x))) => (Target::Parameter(r.name.clone()), Some(*x)),
                    Some(_) => {
                        return Err(err(
                            "name",
                            r.name.clone(),
                            "not a numeric model parameter",
                        ))
                    }
                    None => {
                        return Err(err(
                            "name",
                            r.name.clone(),
                            "not a model parameter, posture.<POSTURE>.<JOINT>_offset_deg, swing_leg.<JOINT>_deg or ankle_set",
                        ))
                    }
                }
            };
            let factor = if r.distribution == Distribution::Discrete {
                if target != Target::AnkleSet {
                    return Err(err(
                        "distribution",
                        "discrete".into(),
                        "only ankle_set is discrete",
                    ));
                }
                let values = r.values.clone().unwrap_or_default();
                if values.len() < 2 {
                    return Err(err(
                        "values",
                        format!("{values:?}"),
                        "a discrete factor needs at least two values",
                    ));
                }
                for v in &values {
                    if library.sets.iter().all(|s| &s.name != v) {
                        return Err(err("values", v.clone(), "no posture set of that name"));
                    }
                }
                let d = values.iter().position(|v| v == set).ok_or_else(|| {
                    err(
                        "values",
                        format!("{values:?}"),
                        &format!("must include the study's posture set `{set}`"),
                    )
                })?;
                Factor {
                    name: r.name.clone(),
                    target,
                    distribution: r.distribution,
                    low: 0.0,
                    high: (values.len() - 1) as f64,
                    values,
                    default: Value::Category(d),
                    reason: r.reason.clone(),
                }
            } else {
                if target == Target::AnkleSet {
                    return Err(err(
                        "distribution",
                        r.distribution.name().into(),
                        "ankle_set is discrete",
                    ));
                }
                if r.values.is_some() {
                    return Err(err(
                        "values",
                        "[..]".into(),
                        "only a discrete factor lists values",
                    ));
                }
                let low = r
                    .low
                    .ok_or_else(|| err("low", "missing".into(), "required"))?;
                let high = r
                    .high
                    .ok_or_else(|| err("high", "missing".into(), "required"))?;
                if !(low.is_finite() && high.is_finite() && low < high) {
                    return Err(err(
                        "low",
                        format!("{low} (high {high})"),
                        "need finite low < high",
                    ));
                }
                if r.distribution == Distribution::LogUniform && low <= 0.0 {
                    return Err(err(
                        "low",
                        low.to_string(),
                        "a log-uniform range must be positive",
                    ));
                }
                let d = default.unwrap_or(0.0);
                if d < low || d > high {
                    return Err(err(
                        "low",
                        format!("{low} (high {high})"),
                        &format!("the range must contain the default {d}"),
                    ));
                }
                Factor {
                    name: r.name.clone(),
                    target,
                    distribution: r.distribution,
                    low,
                    high,
                    values: Vec::new(),
                    default: Value::Number(d),
                    reason: r.reason.clone(),
                }
            };
            factors.push(factor);
        }
        if factors.is_empty() {
            return Err(RangesError::Parse {
                path: path.to_owned(),
                line: 1,
                column: 1,
                reason: "no [[parameter]] in the file".into(),
            });
        }
        Ok(Self {
            source: path.to_owned(),
            factors,
        })
    }

    /// Drop the ankle-set factor (a study fixed to one posture set).
    pub fn without_ankle_set(mut self) -> Self {
        self.factors.retain(|f| f.target != Target::AnkleSet);
        self
    }

    /// Every factor at its default.
    pub fn defaults(&self) -> Vec<Value> {
        self.factors.iter().map(|f| f.default.clone()).collect()
    }

    /// The model parameters and the start postures of one sample: `base` with
    /// every factor set to `values` (one per factor, in order); `set` is the study's
    /// posture set, replaced by the sample's `ankle_set`.
    pub fn apply(
        &self,
        values: &[Value],
        base: &Parameters,
        library: &PostureLibrary,
        set: &str,
    ) -> Result<(Parameters, PostureSet), crate::error::SimError> {
        let mut params = base.clone();
        let mut set_name = set.to_owned();
        for (f, v) in self.factors.iter().zip(values) {
            if let (Target::AnkleSet, Value::Category(i)) = (&f.target, v) {
                set_name = f.values[*i].clone();
            }
        }
        let mut postures = library
            .set(&set_name)
            .map_err(|e| crate::error::ModelError::ParameterValue {
                name: "ankle_set".into(),
                value: set_name.clone(),
                reason: e.to_string(),
            })?
            .clone();
        for (f, v) in self.factors.iter().zip(values) {
            let x = Factor::numeric(v);
            match &f.target {
                Target::Parameter(name) => {
                    params.set(name, &format!("{x:?}"))?;
                }
                Target::PostureOffset { posture, joint } => {
                    if let Some(p) = postures.postures.iter_mut().find(|p| &p.name == posture) {
                        let same = p.other_leg == crate::posture::OtherLeg::Same;
                        let mut legs = vec![&mut p.simulated];
                        if same {
                            legs.push(&mut p.other);
                        }
                        for leg in legs {
                            match joint {
                                Joint::HipFlexion => leg.hip_flexion_deg += x,
                                Joint::KneeFlexion => leg.knee_flexion_deg += x,
                                Joint::AnkleDorsiflexion => {
                                    if let AnkleSetting::DorsiflexionDeg(d) = &mut leg.ankle {
                                        *d += x;
                                    }
                                }
                            }
                        }
                    }
                }
                Target::SwingLeg(joint) => {
                    for p in postures
                        .postures
                        .iter_mut()
                        .filter(|p| p.other_leg == crate::posture::OtherLeg::Swing)
                    {
                        match joint {
                            Joint::HipFlexion => p.other.hip_flexion_deg = x,
                            _ => p.other.knee_flexion_deg = x,
                        }
                    }
                }
                Target::AnkleSet => {}
            }
        }
        Ok((params, postures))
    }
}

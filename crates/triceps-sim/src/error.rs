//! Typed errors of the simulator.

use std::path::PathBuf;

/// A number as a person writes it: `1e12`, `1e-15`, `0.67`, `1000`.
fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && (x.abs() >= 1e6 || x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A model that cannot be built or a parameter that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The tree of bodies and joints is malformed.
    #[error("malformed body tree: {reason}")]
    Structure { reason: String },
    /// `--set NAME=VALUE` named no parameter.
    #[error("unknown parameter `{name}` (known: {known})")]
    UnknownParameter { name: String, known: String },
    /// A parameter value that cannot be parsed or is out of range.
    #[error("parameter `{name}` = `{value}`: {reason}")]
    ParameterValue {
        name: String,
        value: String,
        reason: String,
    },
    /// A parameter value outside the range in which a run finishes in reasonable time
    /// and the model means something (`triceps_sim::params::RANGES`, docs/model.md).
    #[error("parameter `{name}` = {}: outside its allowed range [{}, {}] (docs/model.md, Parameters and their defaults)", num(*value), num(*min), num(*max))]
    OutOfRange {
        name: String,
        value: f64,
        min: f64,
        max: f64,
    },
}

/// A posture file that cannot be read or used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PostureError {
    #[error("reading {path}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax or a field of the wrong type; `line`/`column` are 1-based.
    #[error("{path}:{line}:{column}: {reason}")]
    Parse {
        path: PathBuf,
        line: usize,
        column: usize,
        reason: String,
    },
    /// A value that parses but cannot be used.
    #[error("{path}: set `{set}`, posture `{posture}`, field `{field}` = {value}: {reason}")]
    Value {
        path: PathBuf,
        set: String,
        posture: String,
        field: String,
        value: String,
        reason: String,
    },
    /// No posture set or posture of that name.
    #[error("{path}: no {what} named `{name}` (available: {available})")]
    NotFound {
        path: PathBuf,
        what: &'static str,
        name: String,
        available: String,
    },
}

/// A run that could not be completed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The start configuration puts a contact point below the floor.
    #[error("posture `{posture}`: start configuration penetrates the floor at {body} point {point} by {depth_m:.3e} m")]
    StartPenetrates {
        posture: String,
        body: String,
        point: usize,
        depth_m: f64,
    },
    /// The joint-space mass matrix was not positive definite.
    #[error("mass matrix not positive definite at t = {time_s} s")]
    SingularMassMatrix { time_s: f64 },
    /// The state became non-finite.
    #[error("state became non-finite at t = {time_s} s")]
    NonFinite { time_s: f64 },
    #[error(transparent)]
    Model(#[from] ModelError),
}

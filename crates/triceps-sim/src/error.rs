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
    Structure {
        /// What is wrong with the tree (counts, parent order, a body's mass).
        reason: String,
    },
    /// `--set NAME=VALUE` named no parameter.
    #[error("unknown parameter `{name}` (known: {known})")]
    UnknownParameter {
        /// The name given.
        name: String,
        /// Every parameter name, comma-separated, for the message.
        known: String,
    },
    /// A parameter value that cannot be parsed or is out of range.
    #[error("parameter `{name}` = `{value}`: {reason}")]
    ParameterValue {
        /// The parameter's name.
        name: String,
        /// The value as given (or as formatted from the parameter set).
        value: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// A parameter value outside the range in which a run finishes in reasonable time
    /// and the model means something (`triceps_sim::params::RANGES`, docs/model.md).
    #[error("parameter `{name}` = {}: outside its allowed range [{}, {}] (docs/model.md, Parameters and their defaults)", num(*value), num(*min), num(*max))]
    OutOfRange {
        /// The parameter's name.
        name: String,
        /// The value given, in the parameter's own unit.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
}

/// A posture file that cannot be read or used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PostureError {
    /// The posture file cannot be read.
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
        /// The file (or `builtin:data/postures.toml`).
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// The TOML parser's message.
        reason: String,
    },
    /// A value that parses but cannot be used.
    #[error("{path}: set `{set}`, posture `{posture}`, field `{field}` = {value}: {reason}")]
    Value {
        /// The file (or `builtin:data/postures.toml`).
        path: PathBuf,
        /// The posture set the value is in.
        set: String,
        /// The posture the value is in.
        posture: String,
        /// The field's name.
        field: String,
        /// The value as written.
        value: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// No posture set or posture of that name.
    #[error("{path}: no {what} named `{name}` (available: {available})")]
    NotFound {
        /// The file the library was read from (or `builtin:data/postures.toml`).
        path: PathBuf,
        /// The kind of thing looked up, for the message (`posture set`).
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names that exist, comma-separated.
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
        /// The start posture's name.
        posture: String,
        /// The body whose contact point is below the floor (a foot).
        body: String,
        /// Index of the point among that foot's four sole corners (0–3).
        point: usize,
        /// How far below Z = 0 it is (m).
        depth_m: f64,
    },
    /// The joint-space mass matrix was not positive definite.
    #[error("mass matrix not positive definite at t = {time_s} s")]
    SingularMassMatrix {
        /// Simulation time when it happened (s).
        time_s: f64,
    },
    /// The state became non-finite.
    #[error("state became non-finite at t = {time_s} s")]
    NonFinite {
        /// Simulation time when it happened (s).
        time_s: f64,
    },
    /// The run was stopped on request ([`gait_core::cancel`]: Ctrl-C in Python).
    #[error("stopped on request at t = {time_s} s")]
    Cancelled {
        /// Simulation time when it stopped (s).
        time_s: f64,
    },
    /// The model could not be built or a parameter could not be used.
    #[error(transparent)]
    Model(#[from] ModelError),
}

//! One simulation call, as `gaitkit simulate` and Python's `gaitkit.simulate()` make
//! it: parameter overrides by name, the posture library (a file or the built-in one),
//! the chosen postures and muscles, every run in order, and the report of the JSON
//! contract ([`Simulation`], `docs/model.md`).
//!
//! [`simulate`] reports each run to a [`SimulationObserver`] (progress, trajectory
//! frames, a request to stop), so front-ends can draw a progress bar, write a
//! trajectory file or check for Ctrl-C without the library printing anything.

use std::fmt;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::angles::Angles;
use crate::claims::{self, ClaimVerdict};
use crate::error::{ModelError, PostureError, SimError};
use crate::model::{Frame, Model, RunResult};
use crate::muscle::{Muscle, Side};
use crate::params::Parameters;
use crate::posture::{Posture, PostureLibrary};

/// One parameter override, `NAME=VALUE` (`--set`), kept as written: the name and
/// value are trimmed when applied, and [`fmt::Display`] gives back the text. A text
/// without `=` is kept too, and refused when applied ([`SimulateError::Assignment`]),
/// so that overrides fail in the order they were given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// The parameter's name, as written (the whole text when it has no `=`).
    pub name: String,
    /// Its value, as written; `None` when the text has no `=`.
    pub value: Option<String>,
}

impl Override {
    /// The override of parameter `name` by `value`.
    pub fn new(name: &str, value: &str) -> Self {
        Self {
            name: name.to_owned(),
            value: Some(value.to_owned()),
        }
    }

    /// `NAME=VALUE`, split at the first `=`.
    pub fn parse(text: &str) -> Self {
        match text.split_once('=') {
            Some((name, value)) => Self::new(name, value),
            None => Self {
                name: text.to_owned(),
                value: None,
            },
        }
    }

    /// Every `NAME=VALUE` of `texts`, in order.
    pub fn parse_all(texts: &[String]) -> Vec<Self> {
        texts.iter().map(|t| Self::parse(t)).collect()
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.value {
            Some(v) => write!(f, "{}={v}", self.name),
            None => write!(f, "{}", self.name),
        }
    }
}

/// Why a simulation (or its inputs) could not be set up or run. The messages name
/// the command-line flags the inputs come from (`--set`, `--postures`, ...).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimulateError {
    /// A parameter override that is not `NAME=VALUE`.
    #[error("--set `{text}`: expected NAME=VALUE")]
    Assignment {
        /// The override as written.
        text: String,
    },
    /// A parameter override that names no parameter or gives an unusable value.
    #[error("--set {assignment}")]
    Parameter {
        /// The override.
        assignment: Override,
        /// Why the parameter refused it.
        #[source]
        source: ModelError,
    },
    /// A posture file that cannot be read or used.
    #[error("--postures {}", path.display())]
    Postures {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        #[source]
        source: Box<PostureError>,
    },
    /// The built-in posture file failed to parse (a broken build).
    #[error("the built-in data/postures.toml")]
    BuiltinPostures {
        /// What is wrong with it.
        #[source]
        source: Box<PostureError>,
    },
    /// No posture set of that name.
    #[error("--posture-set {name}")]
    PostureSet {
        /// The set asked for.
        name: String,
        /// The library's answer (with the sets available).
        #[source]
        source: Box<PostureError>,
    },
    /// No posture of that name in the chosen set.
    #[error("--posture {name}: no such posture in set `{set}` of {} (available: {}, or all)", file.display(), available.join(", "))]
    UnknownPosture {
        /// The posture asked for.
        name: String,
        /// The set searched.
        set: String,
        /// The posture file the set comes from.
        file: PathBuf,
        /// The set's postures, in file order.
        available: Vec<String>,
    },
    /// A muscle name other than soleus, gastrocnemius, both or all.
    #[error("muscle `{name}`: expected soleus, gastrocnemius, both or all")]
    UnknownMuscle {
        /// The name given.
        name: String,
    },
    /// A side other than R or L.
    #[error("side `{name}`: expected R or L")]
    UnknownSide {
        /// The name given.
        name: String,
    },
    /// The model cannot be built from the parameters.
    #[error("building the model")]
    Model {
        /// Why.
        #[source]
        source: ModelError,
    },
    /// One run failed.
    #[error("posture `{posture}` × {} ({})", muscle.name(), side.letter())]
    Run {
        /// The start posture.
        posture: String,
        /// The activated muscle(s).
        muscle: Muscle,
        /// The simulated leg.
        side: Side,
        /// Why the run failed.
        #[source]
        source: SimError,
    },
    /// The observer asked to stop ([`ControlFlow::Break`]).
    #[error("stopped before the last run")]
    Stopped,
}

/// `Parameters::default()` with `overrides` applied in order (names and values
/// trimmed).
pub fn parameters(overrides: &[Override]) -> Result<Parameters, SimulateError> {
    let mut params = Parameters::default();
    for o in overrides {
        let Some(value) = &o.value else {
            return Err(SimulateError::Assignment {
                text: o.name.clone(),
            });
        };
        params
            .set(o.name.trim(), value.trim())
            .map_err(|source| SimulateError::Parameter {
                assignment: o.clone(),
                source,
            })?;
    }
    Ok(params)
}

/// The posture library of `path`, or the built-in `data/postures.toml` without one.
pub fn posture_library(path: Option<&Path>) -> Result<PostureLibrary, SimulateError> {
    match path {
        Some(path) => PostureLibrary::from_file(path).map_err(|source| SimulateError::Postures {
            path: path.to_owned(),
            source: Box::new(source),
        }),
        None => PostureLibrary::builtin().map_err(|source| SimulateError::BuiltinPostures {
            source: Box::new(source),
        }),
    }
}

/// The model's inputs as every model command takes them: the parameters after
/// `overrides`, and the posture library (`postures`, else the built-in file).
pub fn model_inputs(
    overrides: &[Override],
    postures: Option<&Path>,
) -> Result<(Parameters, PostureLibrary), SimulateError> {
    Ok((parameters(overrides)?, posture_library(postures)?))
}

/// Which muscle conditions to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MuscleChoice {
    /// One condition.
    One(Muscle),
    /// All three, in [`Muscle::ALL`] order.
    All,
}

impl MuscleChoice {
    /// Parses `soleus`, `gastrocnemius`, `both` or `all`.
    pub fn parse(name: &str) -> Result<Self, SimulateError> {
        match name {
            "all" => Ok(Self::All),
            other => other
                .parse()
                .map(Self::One)
                .map_err(|_| SimulateError::UnknownMuscle {
                    name: other.to_owned(),
                }),
        }
    }

    /// The conditions, in run order.
    pub fn muscles(&self) -> Vec<Muscle> {
        match self {
            Self::One(m) => vec![*m],
            Self::All => Muscle::ALL.to_vec(),
        }
    }
}

/// Parses a side: `R`, `r` or `right`; `L`, `l` or `left`.
pub fn parse_side(name: &str) -> Result<Side, SimulateError> {
    match name {
        "R" | "r" | "right" => Ok(Side::Right),
        "L" | "l" | "left" => Ok(Side::Left),
        other => Err(SimulateError::UnknownSide {
            name: other.to_owned(),
        }),
    }
}

/// What to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSetup {
    /// The posture set (`equinus`, `perry`, or a set of `postures`).
    pub posture_set: String,
    /// One posture of the set by name, or `all` (every posture, in file order).
    pub posture: String,
    /// The muscle conditions.
    pub muscles: MuscleChoice,
    /// The simulated leg.
    pub side: Side,
    /// Parameter overrides, applied in order to the defaults.
    pub overrides: Vec<Override>,
    /// A posture file; `None`: the built-in `data/postures.toml`.
    pub postures: Option<PathBuf>,
}

/// Told about every run of [`simulate`]; every method has a do-nothing default.
pub trait SimulationObserver {
    /// Before the first run: the model built and the number of runs to come.
    fn begin(&mut self, _model: &Model, _runs: usize) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    /// Whether the runs should record their frames (for [`Self::run_finished`]).
    fn wants_frames(&self) -> bool {
        false
    }

    /// Before each run.
    fn run_starting(&mut self, _posture: &Posture, _muscle: Muscle) {}

    /// After each run, with its frames when [`Self::wants_frames`] (else none).
    fn run_finished(&mut self, _run: &RunResult, _frames: &[Frame]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// An observer that wants nothing.
impl SimulationObserver for () {}

/// The result of one simulation: the JSON contract of `gaitkit simulate --format
/// json` (`docs/model.md`).
#[derive(Debug, Clone, Serialize)]
pub struct Simulation {
    /// Every run, muscle then posture.
    pub runs: Vec<RunResult>,
    /// The four claims, when the runs cover them (all postures and conditions).
    pub claims: Option<Vec<ClaimVerdict>>,
    /// The posture file the postures came from.
    pub postures_file: String,
    /// Every parameter in force.
    pub parameters: Parameters,
}

/// The postures of `setup` from `library`: the named one, or every one for `all`.
fn chosen_postures(
    setup: &SimulationSetup,
    library: &PostureLibrary,
) -> Result<Vec<Posture>, SimulateError> {
    let set = library
        .set(&setup.posture_set)
        .map_err(|source| SimulateError::PostureSet {
            name: setup.posture_set.clone(),
            source: Box::new(source),
        })?;
    if setup.posture == "all" {
        return Ok(set.postures.clone());
    }
    match set.posture(&setup.posture) {
        Some(p) => Ok(vec![p.clone()]),
        None => Err(SimulateError::UnknownPosture {
            name: setup.posture.clone(),
            set: set.name.clone(),
            file: library.source.clone(),
            available: set.postures.iter().map(|p| p.name.clone()).collect(),
        }),
    }
}

/// Runs `setup`: every chosen muscle, then every chosen posture, telling `observer`
/// about each run; the claims are judged when all three muscle conditions ran.
pub fn simulate(
    setup: &SimulationSetup,
    observer: &mut dyn SimulationObserver,
) -> Result<Simulation, SimulateError> {
    let (params, library) = model_inputs(&setup.overrides, setup.postures.as_deref())?;
    let postures = chosen_postures(setup, &library)?;
    let muscles = setup.muscles.muscles();
    let model = Model::new(params.clone()).map_err(|source| SimulateError::Model { source })?;
    if observer
        .begin(&model, muscles.len() * postures.len())
        .is_break()
    {
        return Err(SimulateError::Stopped);
    }
    let side = setup.side;
    let mut runs = Vec::with_capacity(muscles.len() * postures.len());
    for &m in &muscles {
        for p in &postures {
            observer.run_starting(p, m);
            let failed = |source| SimulateError::Run {
                posture: p.name.clone(),
                muscle: m,
                side,
                source,
            };
            let (r, frames) = if observer.wants_frames() {
                model.run_recorded(p, m, side).map_err(failed)?
            } else {
                (model.run(p, m, side).map_err(failed)?, Vec::new())
            };
            if observer.run_finished(&r, &frames).is_break() {
                return Err(SimulateError::Stopped);
            }
            runs.push(r);
        }
    }
    let names: Vec<String> = postures.iter().map(|p| p.name.clone()).collect();
    let claims = if muscles.len() == Muscle::ALL.len() {
        claims::evaluate(&runs, &names).ok()
    } else {
        None
    };
    Ok(Simulation {
        runs,
        claims,
        postures_file: library.source.display().to_string(),
        parameters: params,
    })
}

/// The columns of a run's trajectory table: identifiers, time (s), every body's
/// origin (m) and orientation quaternion, and the nine reported angles (deg).
pub fn trajectory_header(model: &Model) -> Vec<String> {
    let mut header: Vec<String> = ["posture_set", "posture", "muscle", "side", "time_s"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    for b in model.multibody().bodies() {
        for c in ["x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"] {
            header.push(format!("{}_{c}", b.name));
        }
    }
    for a in Angles::NAMES {
        header.push(format!("{a}_deg"));
    }
    header
}

/// The rows of `run`'s trajectory table, one per frame, in the columns of
/// [`trajectory_header`]: time, positions and quaternions to 9 decimals, angles to 6.
pub fn trajectory_rows<'a>(
    run: &'a RunResult,
    frames: &'a [Frame],
) -> impl Iterator<Item = Vec<String>> + 'a {
    frames.iter().map(move |f| {
        let mut rec: Vec<String> = vec![
            run.posture_set.clone(),
            run.posture.clone(),
            run.muscle.name().to_owned(),
            run.side.letter().to_owned(),
            format!("{:.9}", f.configuration.time_s),
        ];
        for b in &f.configuration.bodies {
            rec.extend(b.origin_m.iter().map(|x| format!("{x:.9}")));
            rec.extend(b.orientation_wxyz.iter().map(|x| format!("{x:.9}")));
        }
        rec.extend(f.angles_deg.values().iter().map(|x| format!("{x:.6}")));
        rec
    })
}

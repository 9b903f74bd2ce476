//! The whole summary in one call: the posture check, the model sweep (right leg,
//! the three muscle conditions) and the clinic beside it, as `gaitkit summary` and
//! Python's `gaitkit.summary` both run it.

use std::path::PathBuf;

use triceps_sim::{
    Model, ModelError, Muscle, Parameters, PostureError, PostureLibrary, Side, SimError,
};

use super::{assemble, DataNote, SummaryReport, SUMMARY_POSTURES};
use crate::clinical::ClinicalData;
use crate::error::StudyError;
use crate::study::Study;

/// The model side of a summary: its parameters, the posture file and the set to run.
#[derive(Debug, Clone)]
pub struct ModelInputs<'a> {
    /// The model's parameters (after any overrides).
    pub parameters: Parameters,
    /// The posture file the set is taken from.
    pub postures: &'a PostureLibrary,
    /// The posture set's name (`equinus`, `perry`, …).
    pub posture_set: &'a str,
    /// Worker threads of the model sweep (at least one is used).
    pub threads: usize,
}

/// Why the summary could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SummaryError {
    /// The posture file has no set of that name.
    #[error(transparent)]
    PostureSet(Box<PostureError>),
    /// The posture set lacks postures the summary reads.
    #[error("posture set `{posture_set}` of {} lacks {} (the summary reads {})", file.display(), missing.join(", "), needed.join(", "))]
    MissingPostures {
        /// The set's name.
        posture_set: String,
        /// The posture file (a path, or `builtin:data/postures.toml`).
        file: PathBuf,
        /// The postures it lacks, in the summary's order.
        missing: Vec<String>,
        /// Every posture the summary reads ([`SUMMARY_POSTURES`]).
        needed: Vec<String>,
    },
    /// The model could not be built from the parameters.
    #[error("building the model")]
    Model(#[source] Box<ModelError>),
    /// A run of the sweep failed.
    #[error("running the model sweep")]
    Sweep(#[source] Box<SimError>),
    /// The caller's `keep_going` asked to stop between two muscle conditions.
    #[error("stopped before the model sweep ended")]
    Cancelled,
    /// The clinic's half (analysis, regressions) or the assembly failed.
    #[error(transparent)]
    Study(Box<StudyError>),
}

impl From<StudyError> for SummaryError {
    fn from(e: StudyError) -> Self {
        SummaryError::Study(Box::new(e))
    }
}

/// The summary of `study` on `clinic` beside the model of `model`: checks that the
/// posture set has every posture of [`SUMMARY_POSTURES`], runs them × the three muscle
/// conditions on the right leg, and assembles the report ([`assemble`]).
pub fn run(
    study: &Study,
    clinic: &ClinicalData,
    data: DataNote,
    model: &ModelInputs<'_>,
) -> Result<SummaryReport, SummaryError> {
    run_until(study, clinic, data, model, || true)
}

/// [`run`], asking `keep_going` after each muscle condition's sweep whether to go on
/// (`false` ends with [`SummaryError::Cancelled`]): Python checks for Ctrl-C there.
pub fn run_until(
    study: &Study,
    clinic: &ClinicalData,
    data: DataNote,
    model: &ModelInputs<'_>,
    mut keep_going: impl FnMut() -> bool,
) -> Result<SummaryReport, SummaryError> {
    let set = model
        .postures
        .set(model.posture_set)
        .map_err(|e| SummaryError::PostureSet(Box::new(e)))?;
    let missing: Vec<String> = SUMMARY_POSTURES
        .iter()
        .filter(|p| set.posture(p).is_none())
        .map(|p| (*p).to_owned())
        .collect();
    if !missing.is_empty() {
        return Err(SummaryError::MissingPostures {
            posture_set: set.name.clone(),
            file: model.postures.source.clone(),
            missing,
            needed: SUMMARY_POSTURES.iter().map(|p| (*p).to_owned()).collect(),
        });
    }
    let sim = Model::new(model.parameters.clone()).map_err(|e| SummaryError::Model(Box::new(e)))?;
    let mut runs = Vec::new();
    for m in Muscle::ALL {
        runs.extend(
            sim.sweep_on(set, &[m], Side::Right, model.threads)
                .map_err(|e| SummaryError::Sweep(Box::new(e)))?,
        );
        if !keep_going() {
            return Err(SummaryError::Cancelled);
        }
    }
    Ok(assemble(
        study,
        clinic.summary_input(data),
        &set.name,
        model.parameters.clone(),
        &runs,
    )?)
}

//! The one error type of `gait-study`.

use std::path::PathBuf;

/// What went wrong, with where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A study file (or a study built in code) that is not valid: the key and why.
    #[error("study{}: {reason}", path.as_ref().map(|p| format!(" file {}", p.display())).unwrap_or_default())]
    Study {
        /// The study file (`None` for a study built in code).
        path: Option<PathBuf>,
        /// What is wrong, naming the key.
        reason: String,
    },
    /// A setting given on top of the study (a CLI flag, a keyword argument) that is not
    /// valid: the setting as the caller wrote it, and why.
    #[error("{setting}: {reason}")]
    Setting {
        /// The setting as the caller wrote it (`--windows swing`, `windows='swing'`).
        setting: String,
        /// Why it is not valid.
        reason: String,
    },
    /// The study file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The study file.
        path: PathBuf,
        /// The read's error.
        #[source]
        source: std::io::Error,
    },
    /// A group the study compares has no included leg.
    #[error("group `{group}` has no included legs (groups with legs: {})", if present.is_empty() { "none".to_owned() } else { present.join(", ") })]
    EmptyGroup {
        /// The group without legs.
        group: String,
        /// The groups that have legs.
        present: Vec<String>,
    },
    /// The model runs lack a posture the summary needs.
    #[error("posture set `{posture_set}` lacks the posture `{posture}`, which the summary needs (it reads {})", needed.join(", "))]
    MissingPosture {
        /// The posture set of the runs.
        posture_set: String,
        /// The first posture missing.
        posture: String,
        /// Every posture the summary reads.
        needed: Vec<String>,
    },
    /// The analysis could not be set up.
    #[error(transparent)]
    Analysis(#[from] gaitstats::analysis::AnalysisError),
    /// Reading the inputs or applying the criteria failed.
    #[error(transparent)]
    Input(#[from] gaitstats::Error),
    /// A model run the report needs failed.
    #[error(transparent)]
    Model(#[from] triceps_sim::SimError),
}

/// `Result` with [`StudyError`].
pub type Result<T> = std::result::Result<T, StudyError>;

impl StudyError {
    pub(crate) fn study(reason: impl Into<String>) -> Self {
        StudyError::Study {
            path: None,
            reason: reason.into(),
        }
    }
}

//! The one error type of `gait-study`.

use std::path::PathBuf;

/// What went wrong, with where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A study file (or a study built in code) that is not valid: the key and why.
    #[error("study{}: {reason}", path.as_ref().map(|p| format!(" file {}", p.display())).unwrap_or_default())]
    Study {
        path: Option<PathBuf>,
        reason: String,
    },
    /// A setting given on top of the study (a CLI flag, a keyword argument) that is not
    /// valid: the setting as the caller wrote it, and why.
    #[error("{setting}: {reason}")]
    Setting { setting: String, reason: String },
    /// The study file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A group the study compares has no included leg.
    #[error("group `{group}` has no included legs (groups with legs: {})", if present.is_empty() { "none".to_owned() } else { present.join(", ") })]
    EmptyGroup { group: String, present: Vec<String> },
    /// The model runs lack a posture the summary needs.
    #[error("posture set `{posture_set}` lacks the posture `{posture}`, which the summary needs (it reads {})", needed.join(", "))]
    MissingPosture {
        posture_set: String,
        posture: String,
        needed: Vec<String>,
    },
    /// The analysis could not be set up.
    #[error(transparent)]
    Analysis(#[from] gaitstats::analysis::AnalysisError),
    /// Reading the inputs or applying the criteria failed.
    #[error(transparent)]
    Input(#[from] gaitstats::Error),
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

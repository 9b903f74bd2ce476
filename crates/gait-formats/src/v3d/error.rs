//! The one error type of the Visual3D reader: every problem names the file and, where
//! one is at fault, the row and column (spreadsheet numbering: the first row and the
//! `ITEM` column are 1) and the value as written.

use std::path::PathBuf;

/// What went wrong reading or writing a Visual3D export.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum V3dError {
    /// A file or folder could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A problem with a file, one of its rows or one of its cells.
    #[error("{}{}{}{}: {reason}", path.display(),
        row.map(|r| format!(", row {r}")).unwrap_or_default(),
        column.map(|c| format!(", column {c}")).unwrap_or_default(),
        value.as_ref().map(|v| format!(" (`{}`)", gait_core::echo::clip(v))).unwrap_or_default())]
    Format {
        /// The file.
        path: PathBuf,
        /// Row (the first header row is 1); `None` when the whole file is at fault.
        row: Option<usize>,
        /// Column (the `ITEM` column is 1); `None` when a whole row is at fault.
        column: Option<usize>,
        /// The value as written, when one is at fault.
        value: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// The export as a whole cannot give a kinematics table (no walking trial, a trial
    /// without one of the nine angles, no foot off).
    #[error("{0}")]
    Export(String),
    /// Writing the kinematics or spatiotemporal table failed.
    #[error(transparent)]
    Table(Box<gait_c3d::C3dError>),
    /// Writing the normative table failed.
    #[error(transparent)]
    Normative(#[from] gaitstats::Error),
}

impl V3dError {
    /// A problem at one cell.
    pub(crate) fn cell(
        path: &std::path::Path,
        row: usize,
        column: usize,
        value: &str,
        reason: impl Into<String>,
    ) -> V3dError {
        V3dError::Format {
            path: path.to_path_buf(),
            row: Some(row),
            column: Some(column),
            value: Some(value.to_owned()),
            reason: reason.into(),
        }
    }

    /// A problem with a whole row.
    pub(crate) fn row(path: &std::path::Path, row: usize, reason: impl Into<String>) -> V3dError {
        V3dError::Format {
            path: path.to_path_buf(),
            row: Some(row),
            column: None,
            value: None,
            reason: reason.into(),
        }
    }
}

impl From<gait_c3d::C3dError> for V3dError {
    fn from(e: gait_c3d::C3dError) -> Self {
        V3dError::Table(Box::new(e))
    }
}

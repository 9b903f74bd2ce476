//! The one error type of the OpenSim files: every problem names the file and, where
//! one is at fault, the row (the file's first line is 1, as a text editor numbers it),
//! the column (its label) and the value as written.

use std::path::PathBuf;

/// What went wrong reading or writing an OpenSim file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OpenSimError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A problem with a file, one of its rows or one of its cells.
    #[error("{}{}{}{}: {reason}", path.display(),
        row.map(|r| format!(", row {r}")).unwrap_or_default(),
        column.as_ref().map(|c| format!(", column `{c}`")).unwrap_or_default(),
        value.as_ref().map(|v| format!(", value {v:?}")).unwrap_or_default())]
    Format {
        /// The file.
        path: PathBuf,
        /// Row (the file's first line is 1); `None` when the whole file is at fault.
        row: Option<usize>,
        /// The column's label; `None` when a whole row is at fault.
        column: Option<String>,
        /// The value as written, when one is at fault.
        value: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// The inputs together give no kinematics table (no complete cycle, no contact).
    #[error("{0}")]
    Import(String),
    /// Reading the C3D file, or writing the kinematics table, failed.
    #[error(transparent)]
    C3d(Box<gait_c3d::C3dError>),
}

impl OpenSimError {
    /// A problem at one cell.
    pub(crate) fn cell(
        path: &std::path::Path,
        row: usize,
        column: &str,
        value: &str,
        reason: impl Into<String>,
    ) -> OpenSimError {
        OpenSimError::Format {
            path: path.to_path_buf(),
            row: Some(row),
            column: Some(column.to_owned()),
            value: Some(value.to_owned()),
            reason: reason.into(),
        }
    }

    /// A problem with a whole row (`row` given) or the whole file.
    pub(crate) fn file(
        path: &std::path::Path,
        row: Option<usize>,
        reason: impl Into<String>,
    ) -> OpenSimError {
        OpenSimError::Format {
            path: path.to_path_buf(),
            row,
            column: None,
            value: None,
            reason: reason.into(),
        }
    }

    pub(crate) fn io(path: &std::path::Path) -> impl Fn(std::io::Error) -> OpenSimError + '_ {
        move |source| OpenSimError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

impl From<gait_c3d::C3dError> for OpenSimError {
    fn from(e: gait_c3d::C3dError) -> Self {
        OpenSimError::C3d(Box::new(e))
    }
}

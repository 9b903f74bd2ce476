//! The one error type of `gaitstats`: every input problem names its file, the row as a
//! spreadsheet numbers it (the header is row 1, the first data row row 2), the column
//! and the offending value.

use std::path::PathBuf;

/// What went wrong, with where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem with one cell, row or column of an input file.
    #[error("{}{}{}{}: {reason}", path.display(), fmt_row(*row), fmt_column(column.as_deref()), fmt_value(value.as_deref()))]
    Input {
        /// The file (or the name of the bytes) read.
        path: PathBuf,
        /// Spreadsheet row (header = 1); `None` when the problem is the whole file.
        row: Option<usize>,
        /// The column, when one is at fault.
        column: Option<String>,
        /// The value as written, when one is at fault.
        value: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        #[source]
        /// The I/O error.
        source: std::io::Error,
    },
    /// A criteria file or criteria setting that is invalid.
    #[error("criteria{}: {reason}", path.as_ref().map(|p| format!(" file {}", p.display())).unwrap_or_default())]
    Criteria {
        /// The criteria file, when the criteria came from one.
        path: Option<PathBuf>,
        /// What is wrong.
        reason: String,
    },
    /// A study's group definitions that are invalid (a name twice, overlapping values).
    #[error("groups: {reason}")]
    Groups {
        /// What is wrong.
        reason: String,
    },
    /// A window definition that is invalid.
    #[error("window `{name}`: {reason}")]
    Window {
        /// The window's name.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

impl Error {
    /// An [`Error::Input`] about one cell.
    pub(crate) fn cell(
        path: &std::path::Path,
        row: usize,
        column: &str,
        value: &str,
        reason: impl Into<String>,
    ) -> Self {
        Error::Input {
            path: path.to_path_buf(),
            row: Some(row),
            column: Some(column.to_owned()),
            value: Some(value.to_owned()),
            reason: reason.into(),
        }
    }

    /// An [`Error::Input`] about the whole file.
    pub(crate) fn file(path: &std::path::Path, reason: impl Into<String>) -> Self {
        Error::Input {
            path: path.to_path_buf(),
            row: None,
            column: None,
            value: None,
            reason: reason.into(),
        }
    }
}

fn fmt_row(row: Option<usize>) -> String {
    row.map(|r| format!(", row {r}")).unwrap_or_default()
}

fn fmt_column(column: Option<&str>) -> String {
    column
        .map(|c| format!(", column `{}`", gait_core::echo::clip(c)))
        .unwrap_or_default()
}

fn fmt_value(value: Option<&str>) -> String {
    value
        .map(|v| format!(", value {:?}", gait_core::echo::clip(v)))
        .unwrap_or_default()
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

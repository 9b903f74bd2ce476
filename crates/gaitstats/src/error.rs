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
        path: PathBuf,
        /// Spreadsheet row (header = 1); `None` when the problem is the whole file.
        row: Option<usize>,
        column: Option<String>,
        value: Option<String>,
        reason: String,
    },
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A criteria file or criteria setting that is invalid.
    #[error("criteria{}: {reason}", path.as_ref().map(|p| format!(" file {}", p.display())).unwrap_or_default())]
    Criteria {
        path: Option<PathBuf>,
        reason: String,
    },
    /// A window definition that is invalid.
    #[error("window `{name}`: {reason}")]
    Window { name: String, reason: String },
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
        .map(|c| format!(", column `{c}`"))
        .unwrap_or_default()
}

fn fmt_value(value: Option<&str>) -> String {
    value.map(|v| format!(", value {v:?}")).unwrap_or_default()
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

//! Reading the inputs: the legs table ([`legs`]), the kinematics ([`kinematics`]) and
//! the per-cycle spatiotemporal table ([`spatiotemporal`]).

pub mod kinematics;
pub mod legs;
pub mod spatiotemporal;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::sync::Arc;

use polars::prelude::*;

use crate::error::{Error, Result};

/// The header of a CSV file, read directly so that a missing or duplicated column is
/// reported before polars sees the file; an empty file is an error.
pub(crate) fn read_header(path: &Path) -> Result<Vec<String>> {
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut line = String::new();
    BufReader::new(file)
        .read_line(&mut line)
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
    let line = line
        .trim_start_matches('\u{feff}')
        .trim_end_matches(['\r', '\n']);
    if line.trim().is_empty() {
        return Err(Error::file(path, "the file is empty (no header row)"));
    }
    let names: Vec<String> = line
        .split(',')
        .map(|s| s.trim().trim_matches('"').to_owned())
        .collect();
    for (i, name) in names.iter().enumerate() {
        if name.is_empty() {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(format!("#{}", i + 1)),
                value: Some(String::new()),
                reason: "empty column name in the header".into(),
            });
        }
        if names[..i].contains(name) {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(name.clone()),
                value: Some(name.clone()),
                reason: "the column appears twice in the header".into(),
            });
        }
    }
    Ok(names)
}

/// Error unless `header` has `column`.
pub(crate) fn require_column(path: &Path, header: &[String], column: &str) -> Result<()> {
    if header.iter().any(|h| h == column) {
        Ok(())
    } else {
        Err(Error::Input {
            path: path.to_path_buf(),
            row: Some(1),
            column: Some(column.to_owned()),
            value: None,
            reason: format!(
                "required column is missing (the header has: {})",
                header.join(", ")
            ),
        })
    }
}

/// Reads a CSV with every column as text (nulls for empty cells).
pub(crate) fn read_as_text(path: &Path) -> Result<DataFrame> {
    read_with_schema(path, None)
}

/// Reads a CSV; columns named in `schema` get its types, all others are text.
pub(crate) fn read_with_schema(path: &Path, schema: Option<Schema>) -> Result<DataFrame> {
    let mut options = CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(Some(0))
        .with_raise_if_empty(true);
    if let Some(schema) = schema {
        options = options.with_schema_overwrite(Some(Arc::new(schema)));
    }
    options
        .try_into_reader_with_file_path(Some(path.to_path_buf()))
        .and_then(|r| r.finish())
        .map_err(|source| Error::Csv {
            path: path.to_path_buf(),
            source,
        })
}

/// A text column of a frame read by [`read_as_text`].
pub(crate) fn text_column<'a>(
    df: &'a DataFrame,
    path: &Path,
    name: &str,
) -> Result<&'a StringChunked> {
    df.column(name)
        .and_then(|c| c.str())
        .map_err(|source| Error::Csv {
            path: path.to_path_buf(),
            source,
        })
}

/// Spreadsheet row number of the 0-based data row `i` (the header is row 1).
pub(crate) fn sheet_row(i: usize) -> usize {
    i + 2
}

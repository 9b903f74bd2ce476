//! Reading the inputs: the legs table ([`legs`]), the kinematics ([`kinematics`]) and
//! the per-cycle spatiotemporal table ([`spatiotemporal`]), all through the one CSV
//! dialect of `text` (docs/formats.md), or from Parquet / Arrow IPC ([`columnar`],
//! detected from the file's first bytes).

pub mod columnar;
pub mod kinematics;
pub mod legs;
pub mod spatiotemporal;
pub(crate) mod text;

use std::borrow::Cow;
use std::path::Path;

use chrono::NaiveDate;
use rayon::prelude::*;

use crate::error::{Error, Result};

/// Parses the header row (`line`, the file's first line): a UTF-8 byte-order mark is
/// ignored, names are trimmed and unquoted; an empty file, an empty or duplicated name
/// is an error.
pub(crate) fn parse_header(path: &Path, line: Option<&[u8]>) -> Result<Vec<String>> {
    let line = line.unwrap_or_default();
    let line = line.strip_prefix("\u{feff}".as_bytes()).unwrap_or(line);
    if text::is_blank(line) {
        return Err(Error::file(path, "the file is empty (no header row)"));
    }
    let mut fields: Vec<Cow<[u8]>> = Vec::new();
    text::split(line, &mut fields).map_err(|e| Error::Input {
        path: path.to_path_buf(),
        row: Some(1),
        column: Some(format!("#{}", e.field() + 1)),
        value: None,
        reason: e.reason().into(),
    })?;
    let mut names: Vec<String> = Vec::with_capacity(fields.len());
    for (i, f) in fields.iter().enumerate() {
        let name = std::str::from_utf8(text::trim(f))
            .map_err(|_| Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(format!("#{}", i + 1)),
                value: Some(text::shown(f)),
                reason: "the column name is not UTF-8 text (save the file as UTF-8)".into(),
            })?
            .to_owned();
        if name.is_empty() {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(format!("#{}", i + 1)),
                value: Some(String::new()),
                reason: "empty column name in the header".into(),
            });
        }
        if names.contains(&name) {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(name.clone()),
                value: Some(name),
                reason: "the column appears twice in the header".into(),
            });
        }
        names.push(name);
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
                gait_core::echo::clip(&header.join(", "))
            ),
        })
    }
}

/// A row whose number of fields is not the header's.
pub(crate) fn field_count_error(path: &Path, row: usize, got: usize, want: usize) -> Error {
    Error::Input {
        path: path.to_path_buf(),
        row: Some(row),
        column: None,
        value: None,
        reason: format!(
            "the row has {got} field{} but the header has {want} column{} ({})",
            if got == 1 { "" } else { "s" },
            if want == 1 { "" } else { "s" },
            if got < want {
                "missing separators, or a cut-off row"
            } else {
                "an unquoted `,` in a value, or extra separators"
            }
        ),
    }
}

/// A row that cannot be split into fields (an unclosed quote…); the row's text is not
/// echoed.
pub(crate) fn split_error(
    path: &Path,
    row: usize,
    header: &[String],
    e: text::SplitError,
) -> Error {
    Error::Input {
        path: path.to_path_buf(),
        row: Some(row),
        column: Some(
            header
                .get(e.field())
                .cloned()
                .unwrap_or_else(|| format!("#{}", e.field() + 1)),
        ),
        value: None,
        reason: e.reason().into(),
    }
}

/// A cell as trimmed UTF-8 text, `None` when empty.
pub(crate) fn text_cell<'a>(
    path: &Path,
    row: usize,
    column: &str,
    raw: &'a [u8],
) -> Result<Option<&'a str>> {
    let t = text::trim(raw);
    if t.is_empty() {
        return Ok(None);
    }
    // A cell a CSV writer quoted against formula injection reads back as it was.
    std::str::from_utf8(t)
        .map(|s| Some(gait_core::spreadsheet::unprotect(s)))
        .map_err(|_| {
            Error::cell(
                path,
                row,
                column,
                &text::shown(raw),
                "not UTF-8 text (save the file as UTF-8)",
            )
        })
}

/// Every record of a text table after its header: blank lines skipped (but counted in
/// the spreadsheet row), each line split into exactly the header's number of fields,
/// each cell trimmed UTF-8 text (`None` when empty); `record(row, cells)` gets the
/// spreadsheet row (the header is row 1) and the cells in header order.
pub(crate) fn for_each_record<'a>(
    path: &Path,
    header: &[String],
    lines: impl Iterator<Item = &'a [u8]>,
    mut record: impl FnMut(usize, &[Option<&str>]) -> Result<()>,
) -> Result<()> {
    let mut fields: Vec<Cow<[u8]>> = Vec::with_capacity(header.len());
    for (i, line) in lines.enumerate() {
        let row = i + 2;
        if text::is_blank(line) {
            continue;
        }
        text::split(line, &mut fields).map_err(|e| split_error(path, row, header, e))?;
        if fields.len() != header.len() {
            return Err(field_count_error(path, row, fields.len(), header.len()));
        }
        let mut cells: Vec<Option<&str>> = Vec::with_capacity(header.len());
        for (name, raw) in header.iter().zip(&fields) {
            cells.push(text_cell(path, row, name, raw)?);
        }
        record(row, &cells)?;
    }
    Ok(())
}

/// Earliest visit date accepted.
pub const EARLIEST_VISIT: NaiveDate = match NaiveDate::from_ymd_opt(1900, 1, 1) {
    Some(d) => d,
    None => panic!("valid date"),
};

/// Today's date (UTC) from the system clock.
pub(crate) fn today() -> NaiveDate {
    let days = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400);
    NaiveDate::from_ymd_opt(1970, 1, 1)
        .and_then(|e| e.checked_add_days(chrono::Days::new(days)))
        .unwrap_or(NaiveDate::MAX)
}

/// Latest visit date accepted: today (UTC) plus one day, so that a visit dated today
/// in any time zone passes.
pub(crate) fn latest_visit() -> NaiveDate {
    today()
        .checked_add_days(chrono::Days::new(1))
        .unwrap_or(NaiveDate::MAX)
}

/// Error unless a visit date lies in 1900-01-01 ..= [`latest_visit`].
pub(crate) fn check_visit(
    path: &Path,
    row: usize,
    column: &str,
    text: &str,
    date: NaiveDate,
    latest: NaiveDate,
) -> Result<()> {
    if date < EARLIEST_VISIT {
        Err(Error::cell(
            path,
            row,
            column,
            text,
            "a visit before 1900-01-01 is not plausible",
        ))
    } else if date > latest {
        Err(Error::cell(
            path,
            row,
            column,
            text,
            format!("a visit after today ({}) is not plausible", today()),
        ))
    } else {
        Ok(())
    }
}

/// Where a table is read from: a file, or bytes already in memory (a download, an
/// upload, a test's fixture) under a name that the errors give where they would give
/// the file's path. Every table reader takes one ([`LegsTable::read_source`],
/// [`SpatiotemporalTable::read_source`], [`NormativeTable::read_source`],
/// [`Kinematics::read_sources`]); the same bad input gives the same error from both,
/// the name in place of the path.
///
/// [`LegsTable::read_source`]: crate::LegsTable::read_source
/// [`SpatiotemporalTable::read_source`]: crate::SpatiotemporalTable::read_source
/// [`NormativeTable::read_source`]: crate::normative::NormativeTable::read_source
/// [`Kinematics::read_sources`]: crate::Kinematics::read_sources
///
/// ```
/// use gaitstats::ingest::Source;
///
/// let table = b"patient_id,side,diagnosis,visit_date\nP1,L,hemiplegia,2020-01-15\n";
/// let source = Source::bytes("legs.csv", table);
/// assert_eq!(source.name().to_str(), Some("legs.csv"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source<'a> {
    /// A file, read whole (the kinematics reader maps it and reads it a block at a
    /// time).
    Path(&'a Path),
    /// Bytes in memory, named `name` in errors.
    Bytes {
        /// What the errors call the source, e.g. `legs.csv`.
        name: &'a str,
        /// The table's bytes, as a file would hold them.
        bytes: &'a [u8],
    },
}

impl<'a> Source<'a> {
    /// The bytes `bytes`, named `name` in errors.
    pub fn bytes(name: &'a str, bytes: &'a [u8]) -> Self {
        Source::Bytes { name, bytes }
    }

    /// What errors name: the path of a file, the given name of bytes.
    pub fn name(&self) -> &'a Path {
        match *self {
            Source::Path(p) => p,
            Source::Bytes { name, .. } => Path::new(name),
        }
    }

    /// The whole content: a file read, bytes borrowed.
    pub(crate) fn content(&self) -> Result<Cow<'a, [u8]>> {
        match *self {
            Source::Path(p) => read_all(p).map(Cow::Owned),
            Source::Bytes { bytes, .. } => Ok(Cow::Borrowed(bytes)),
        }
    }
}

impl<'a> From<&'a Path> for Source<'a> {
    fn from(path: &'a Path) -> Self {
        Source::Path(path)
    }
}

/// Reads a whole [`std::io::Read`] for a reader's `read_from`; an I/O error names the
/// source as `name`.
pub(crate) fn read_to_end(mut reader: impl std::io::Read, name: &str) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(|source| Error::Io {
        path: Path::new(name).to_path_buf(),
        source,
    })?;
    Ok(bytes)
}

/// Reads a whole (small) file.
pub(crate) fn read_all(path: &Path) -> Result<Vec<u8>> {
    gait_core::input::read_bounded(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// `f` over `items`, results in the items' order: on the read's pool one item per task
/// (work stealing: a slower thread takes fewer), or in turn on this thread without one.
pub(crate) fn shared<T: Send, R: Send>(
    pool: Option<&rayon::ThreadPool>,
    items: Vec<T>,
    f: impl Fn(T) -> R + Sync + Send,
) -> Vec<R> {
    match pool {
        Some(pool) if items.len() > 1 => {
            pool.install(|| items.into_par_iter().with_max_len(1).map(f).collect())
        }
        _ => items.into_iter().map(f).collect(),
    }
}

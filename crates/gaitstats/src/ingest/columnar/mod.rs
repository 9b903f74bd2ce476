//! Tables in Parquet or Arrow IPC (file or stream) instead of CSV: the same columns,
//! read by the same rules (docs/formats.md, "Parquet and Arrow IPC"). Which format a
//! file is comes from its first bytes (`PAR1`; `ARROW1`; an IPC stream's `0xFFFFFFFF`),
//! never from its name, so `legs.parquet`, `legs.arrow` and `legs.csv` all go to the
//! same reader entry.
//!
//! Row numbers in errors are those of the same table as CSV: the header is row 1, the
//! table's first row (of its first row group or batch) row 2. A null is an empty cell.
//! The legs and spatiotemporal tables (a row per leg, a row per cycle: small) are read
//! by rendering their cells as the CSV text they stand for and handing that to the CSV
//! reader, so that every check and message is the CSV reader's; the kinematics (tens of
//! millions of rows) have their own column-wise reader (`kinematics::columnar`).

pub mod write;

use std::borrow::Cow;
use std::fs::File;
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{
    Decimal128Type, Decimal32Type, Decimal64Type, Float32Type, Float64Type, Int16Type, Int32Type,
    Int64Type, Int8Type, UInt16Type, UInt32Type, UInt64Type, UInt8Type,
};
use arrow_array::{Array, ArrayRef, RecordBatch};
use arrow_schema::{DataType, SchemaRef};
use chrono::NaiveDate;
use parquet::arrow::arrow_reader::{ArrowReaderMetadata, ParquetRecordBatchReaderBuilder};

use super::Source;
use crate::error::{Error, Result};

/// Rows per decoded batch: a column's buffer (64 KiB of doubles) stays among the
/// allocator's reused pages, where 64 Ki rows (512 KiB) had every batch's buffers
/// faulted in afresh (two thirds of the time, `perf`).
const BATCH_ROWS: usize = 8 * 1024;

/// A columnar file format, as its first bytes say.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Columnar {
    /// Apache Parquet (`PAR1`).
    Parquet,
    /// The Arrow IPC file format (`ARROW1`, also called Feather v2).
    ArrowFile,
    /// The Arrow IPC stream format (a continuation marker `0xFFFFFFFF` first).
    ArrowStream,
}

impl Columnar {
    /// The format of a file starting with `head`; `None`: not a columnar file (text).
    pub fn sniff(head: &[u8]) -> Option<Columnar> {
        if head.starts_with(b"PAR1") {
            Some(Columnar::Parquet)
        } else if head.starts_with(b"ARROW1") {
            Some(Columnar::ArrowFile)
        } else if head.starts_with(&[0xff, 0xff, 0xff, 0xff]) {
            Some(Columnar::ArrowStream)
        } else {
            None
        }
    }

    /// The format's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Columnar::Parquet => "Parquet",
            Columnar::ArrowFile => "Arrow IPC file",
            Columnar::ArrowStream => "Arrow IPC stream",
        }
    }

    /// The format of a source: its first eight bytes (a file that cannot be opened is
    /// left to the text reader, which reports it).
    pub fn of(source: Source<'_>) -> Option<Columnar> {
        match source {
            Source::Bytes { bytes, .. } => Columnar::sniff(bytes),
            Source::Path(p) => {
                let mut head = [0u8; 8];
                let mut f = File::open(p).ok()?;
                let mut n = 0;
                while n < head.len() {
                    match f.read(&mut head[n..]) {
                        Ok(0) => break,
                        Ok(k) => n += k,
                        Err(_) => return None,
                    }
                }
                Columnar::sniff(&head[..n])
            }
        }
    }
}

/// A columnar read error, naming the file.
pub(crate) fn unreadable(path: &Path, format: Columnar, e: impl std::fmt::Display) -> Error {
    Error::file(path, format!("not a readable {} file: {e}", format.name()))
}

/// The input of a Parquet reader: a regular file mapped into memory (the decoder reads
/// its pages where they are: no copy into a buffer of its own), a file that cannot be
/// mapped, or bytes given in memory.
enum Input {
    File(File),
    Mapped(Mapped),
    Bytes(bytes::Bytes),
}

/// A file's memory map, as bytes the decoders slice, and the map itself to hand back
/// the pages of the row groups decoded (so the memory held is a window of row groups,
/// whatever the file's size: the pages stay in the page cache).
struct Mapped {
    bytes: bytes::Bytes,
    map: Arc<memmap2::Mmap>,
}

/// The owner of a map that `bytes::Bytes` needs (`Arc<Mmap>` is no `AsRef<[u8]>`).
struct MapOwner(Arc<memmap2::Mmap>);

impl AsRef<[u8]> for MapOwner {
    fn as_ref(&self) -> &[u8] {
        &self.0
    }
}

impl Mapped {
    /// A regular file mapped; `None` when it is not one or cannot be mapped.
    fn of(file: &File) -> Option<Mapped> {
        if !file.metadata().ok()?.is_file() {
            return None;
        }
        // SAFETY: the map is only read, through `&[u8]`. A file changed by another
        // program while it is read may give torn pages (reported as an unreadable
        // file) and one truncated meanwhile ends the process with SIGBUS, as for any
        // memory-mapped reader (the CSV reader maps its files the same way).
        #[allow(unsafe_code)]
        let map = Arc::new(unsafe { memmap2::Mmap::map(file) }.ok()?);
        Some(Mapped {
            bytes: bytes::Bytes::from_owner(MapOwner(Arc::clone(&map))),
            map,
        })
    }

    /// Hands back the pages wholly inside `start..end` (a decoded row group's bytes).
    fn release(&self, start: usize, end: usize) {
        const PAGE: usize = 4096;
        let (a, b) = (
            start.div_ceil(PAGE) * PAGE,
            end.min(self.map.len()) / PAGE * PAGE,
        );
        if b > a {
            // SAFETY: these bytes were one row group's column chunks, decoded into
            // buffers of their own (the Snappy pages are decompressed, the plain ones
            // copied), and no slice into them is read again: a page that is read
            // anyway after the advice is read back from the file. Should the advice
            // fail, the memory is only held longer.
            #[allow(unsafe_code)]
            let _ = unsafe {
                self.map
                    .unchecked_advise_range(memmap2::UncheckedAdvice::DontNeed, a, b - a)
            };
        }
    }
}

/// A columnar table opened: its schema, and its batches a window at a time.
pub(crate) struct Batches {
    path: std::path::PathBuf,
    format: Columnar,
    schema: SchemaRef,
    kind: Kind,
}

enum Kind {
    Parquet {
        input: Input,
        meta: ArrowReaderMetadata,
        next_group: usize,
    },
    Ipc(
        Box<dyn Iterator<Item = std::result::Result<RecordBatch, arrow_schema::ArrowError>> + Send>,
    ),
}

impl Batches {
    /// Opens `source` as `format`.
    pub(crate) fn open(source: Source<'_>, format: Columnar) -> Result<Batches> {
        let path = source.name();
        let bad = |e: &dyn std::fmt::Display| unreadable(path, format, e);
        let input = match source {
            Source::Path(p) => {
                let file = File::open(p).map_err(|e| Error::Io {
                    path: p.to_path_buf(),
                    source: e,
                })?;
                match (format, Mapped::of(&file)) {
                    (Columnar::Parquet, Some(m)) => Input::Mapped(m),
                    _ => Input::File(file),
                }
            }
            Source::Bytes { bytes, .. } => Input::Bytes(bytes::Bytes::copy_from_slice(bytes)),
        };
        let (schema, kind) = match format {
            Columnar::Parquet => {
                let meta = match &input {
                    Input::File(f) => ArrowReaderMetadata::load(f, Default::default()),
                    Input::Mapped(m) => ArrowReaderMetadata::load(&m.bytes, Default::default()),
                    Input::Bytes(b) => ArrowReaderMetadata::load(b, Default::default()),
                }
                .map_err(|e| bad(&e))?;
                (
                    meta.schema().clone(),
                    Kind::Parquet {
                        input,
                        meta,
                        next_group: 0,
                    },
                )
            }
            Columnar::ArrowFile | Columnar::ArrowStream => {
                let reader: Box<dyn SeekRead> = match input {
                    Input::File(f) => Box::new(std::io::BufReader::with_capacity(1 << 20, f)),
                    Input::Mapped(m) => Box::new(std::io::Cursor::new(m.bytes)),
                    Input::Bytes(b) => Box::new(std::io::Cursor::new(b)),
                };
                if format == Columnar::ArrowFile {
                    let r = arrow_ipc::reader::FileReader::try_new(reader, None)
                        .map_err(|e| bad(&e))?;
                    (r.schema(), Kind::Ipc(Box::new(r)))
                } else {
                    let r = arrow_ipc::reader::StreamReader::try_new(reader, None)
                        .map_err(|e| bad(&e))?;
                    (r.schema(), Kind::Ipc(Box::new(r)))
                }
            }
        };
        Ok(Batches {
            path: path.to_path_buf(),
            format,
            schema,
            kind,
        })
    }

    /// The table's schema.
    pub(crate) fn schema(&self) -> &SchemaRef {
        &self.schema
    }

    /// The next batches in table order, about `units` row groups (decoded in parallel
    /// on `pool`) or IPC batches, with `f` applied to each batch on the thread that
    /// decoded it (a window may be empty before the end: a Parquet row group may have
    /// no rows), the batch dropped there as soon as `f` returns (a row group's
    /// decoded columns are allocated and freed on one thread, where the allocator can
    /// reuse them for the next). `f` takes the batch
    /// and the number of its first row counting from `first_row`; returns `f`'s results
    /// in table order, with the window's row count and whether the table ends with it.
    pub(crate) fn next_window<T: Send>(
        &mut self,
        units: usize,
        pool: Option<&rayon::ThreadPool>,
        first_row: usize,
        f: impl Fn(&RecordBatch, usize) -> T + Sync,
    ) -> Result<Window<T>> {
        let path = self.path.clone();
        let file_path = self.path.clone();
        let format = self.format;
        let bad = move |e: &dyn std::fmt::Display| unreadable(&path, format, e);
        match &mut self.kind {
            Kind::Parquet {
                input,
                meta,
                next_group,
            } => {
                let total = meta.metadata().num_row_groups();
                let groups: Vec<usize> =
                    (*next_group..total.min(*next_group + units.max(1))).collect();
                *next_group += groups.len();
                let input = &*input;
                let meta = &*meta;
                // Each row group's first row, from the metadata.
                let mut firsts = Vec::with_capacity(groups.len());
                let mut rows = first_row;
                for &g in &groups {
                    firsts.push(rows);
                    let n = meta.metadata().row_group(g).num_rows();
                    rows += usize::try_from(n)
                        .map_err(|_| bad(&format!("row group {g} has {n} rows")))?;
                }
                let work: Vec<(usize, usize)> = groups.iter().copied().zip(firsts).collect();
                let f = &f;
                let decode = |(g, first): (usize, usize)| -> Result<Vec<T>> {
                    let builder = match input {
                        // A file of its own per row group: handles cloned from one
                        // share its position, which the threads' seeks would race on.
                        Input::File(_) => ParquetRecordBatchReaderBuilder::new_with_metadata(
                            File::open(&file_path).map_err(|e| bad(&e))?,
                            meta.clone(),
                        )
                        .with_row_groups(vec![g])
                        .with_batch_size(BATCH_ROWS)
                        .build(),
                        Input::Mapped(m) => ParquetRecordBatchReaderBuilder::new_with_metadata(
                            m.bytes.clone(),
                            meta.clone(),
                        )
                        .with_row_groups(vec![g])
                        .with_batch_size(BATCH_ROWS)
                        .build(),
                        Input::Bytes(b) => ParquetRecordBatchReaderBuilder::new_with_metadata(
                            b.clone(),
                            meta.clone(),
                        )
                        .with_row_groups(vec![g])
                        .with_batch_size(BATCH_ROWS)
                        .build(),
                    }
                    .map_err(|e| bad(&e))?;
                    let mut row = first;
                    let decoded = builder
                        .map(|b| {
                            let b = b.map_err(|e| bad(&e))?;
                            let out = f(&b, row);
                            row += b.num_rows();
                            Ok(out)
                        })
                        .collect::<Result<Vec<_>>>();
                    if let Input::Mapped(m) = input {
                        let columns = meta.metadata().row_group(g).columns();
                        let range = columns
                            .iter()
                            .map(|c| c.byte_range())
                            .fold((u64::MAX, 0u64), |(lo, hi), (start, len)| {
                                (lo.min(start), hi.max(start + len))
                            });
                        if let (Ok(a), Ok(b)) = (usize::try_from(range.0), usize::try_from(range.1))
                        {
                            m.release(a, b);
                        }
                    }
                    decoded
                };
                let decoded = crate::ingest::shared(pool, work, decode);
                let mut out = Vec::new();
                for d in decoded {
                    out.extend(d?);
                }
                Ok(Window {
                    items: out,
                    rows: rows - first_row,
                    last: *next_group >= total,
                })
            }
            Kind::Ipc(reader) => {
                let mut out = Vec::new();
                let mut row = first_row;
                for b in reader.by_ref().take(units.max(1)) {
                    let b = b.map_err(|e| bad(&e))?;
                    out.push(f(&b, row));
                    row += b.num_rows();
                }
                Ok(Window {
                    last: out.len() < units.max(1),
                    items: out,
                    rows: row - first_row,
                })
            }
        }
    }
}

/// `Read + Seek` for the IPC file reader.
trait SeekRead: Read + std::io::Seek + Send {}
impl<T: Read + std::io::Seek + Send> SeekRead for T {}

/// The header of a columnar table: its field names trimmed; an empty or duplicated
/// name is the CSV reader's error.
pub(crate) fn header(path: &Path, schema: &SchemaRef) -> Result<Vec<String>> {
    let mut names: Vec<String> = Vec::with_capacity(schema.fields().len());
    for (i, f) in schema.fields().iter().enumerate() {
        let name = f.name().trim().to_owned();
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
    if names.is_empty() {
        return Err(Error::file(path, "the file is empty (no header row)"));
    }
    Ok(names)
}

/// A column whose type cannot stand for a CSV cell.
pub(crate) fn unsupported(path: &Path, column: &str, t: &DataType, expected: &str) -> Error {
    Error::Input {
        path: path.to_path_buf(),
        row: Some(1),
        column: Some(column.to_owned()),
        value: Some(t.to_string()),
        reason: format!("unsupported column type: expected {expected}"),
    }
}

/// The date of Arrow's `Date32` (days since 1970-01-01).
pub(crate) fn date32(days: i32) -> Option<NaiveDate> {
    NaiveDate::from_num_days_from_ce_opt(days.checked_add(719_163)?)
}

/// The text a cell stands for, as the CSV holds it: strings as they are, numbers in
/// Rust's shortest round-trip form (read back to the same bits), booleans `true` /
/// `false`, dates ISO `YYYY-MM-DD`; `None` for a null. Any other type is an error
/// (checked once per column by [`check_cell_type`]).
pub(crate) fn cell_text(array: &dyn Array, row: usize) -> Option<Cow<'_, str>> {
    if array.is_null(row) {
        return None;
    }
    macro_rules! prim {
        ($t:ty) => {
            array
                .as_primitive_opt::<$t>()
                .map(|a| Cow::Owned(a.value(row).to_string()))
        };
    }
    let text = match array.data_type() {
        DataType::Utf8 => Some(Cow::Borrowed(array.as_string::<i32>().value(row))),
        DataType::LargeUtf8 => Some(Cow::Borrowed(array.as_string::<i64>().value(row))),
        DataType::Utf8View => Some(Cow::Borrowed(array.as_string_view().value(row))),
        DataType::Boolean => Some(Cow::Borrowed(if array.as_boolean().value(row) {
            "true"
        } else {
            "false"
        })),
        DataType::Float64 => prim!(Float64Type),
        DataType::Float32 => array
            .as_primitive_opt::<Float32Type>()
            .map(|a| Cow::Owned(f64::from(a.value(row)).to_string())),
        DataType::Int8 => prim!(Int8Type),
        DataType::Int16 => prim!(Int16Type),
        DataType::Int32 => prim!(Int32Type),
        DataType::Int64 => prim!(Int64Type),
        DataType::UInt8 => prim!(UInt8Type),
        DataType::UInt16 => prim!(UInt16Type),
        DataType::UInt32 => prim!(UInt32Type),
        DataType::UInt64 => prim!(UInt64Type),
        DataType::Decimal32(_, _) | DataType::Decimal64(_, _) | DataType::Decimal128(_, _) => {
            Some(Cow::Owned(decimal_text(array, row)?))
        }
        DataType::Date32 => array
            .as_primitive_opt::<arrow_array::types::Date32Type>()
            .map(|a| {
                Cow::Owned(
                    date32(a.value(row))
                        .map_or_else(|| a.value(row).to_string(), |d| d.to_string()),
                )
            }),
        DataType::Date64 => array
            .as_primitive_opt::<arrow_array::types::Date64Type>()
            .map(|a| {
                let days = a.value(row).div_euclid(86_400_000);
                Cow::Owned(
                    i32::try_from(days)
                        .ok()
                        .and_then(date32)
                        .map_or_else(|| a.value(row).to_string(), |d| d.to_string()),
                )
            }),
        // Dictionaries are made plain first ([`plain`]).
        _ => None,
    };
    text
}

/// A decimal cell's text (`12.4769` for 124769 at scale 4), as the CSV would hold it.
fn decimal_text(array: &dyn Array, row: usize) -> Option<String> {
    let (unscaled, scale) = match array.data_type() {
        DataType::Decimal32(_, s) => (
            i128::from(array.as_primitive_opt::<Decimal32Type>()?.value(row)),
            *s,
        ),
        DataType::Decimal64(_, s) => (
            i128::from(array.as_primitive_opt::<Decimal64Type>()?.value(row)),
            *s,
        ),
        DataType::Decimal128(_, s) => (array.as_primitive_opt::<Decimal128Type>()?.value(row), *s),
        _ => return None,
    };
    Some(format_decimal(unscaled, scale))
}

/// The text of `unscaled` × 10^-`scale`.
pub(crate) fn format_decimal(unscaled: i128, scale: i8) -> String {
    if scale <= 0 {
        return format!(
            "{unscaled}{}",
            "0".repeat(usize::from(scale.unsigned_abs()))
        );
    }
    let digits = unscaled.unsigned_abs().to_string();
    let scale = usize::from(scale.unsigned_abs());
    let padded = format!("{digits:0>width$}", width = scale + 1);
    let (int, frac) = padded.split_at(padded.len() - scale);
    let sign = if unscaled < 0 { "-" } else { "" };
    format!("{sign}{int}.{frac}")
}

/// A decimal column (`unscaled` × 10^-`scale`) as doubles: each the double nearest the
/// decimal, as its text would parse. `unscaled / 10^scale` is that double whenever
/// both are exact doubles (|unscaled| ≤ 2^53, 10^|scale| ≤ 10^22): one correctly
/// rounded division of exact operands. Any other cell goes through its text.
pub(crate) fn decimal_values(unscaled: impl Iterator<Item = i128>, scale: i8) -> Vec<f64> {
    const EXACT: u128 = 1 << 53;
    // 10^|scale| when it is an exact double.
    let power = crate::ingest::text::POW10.get(usize::from(scale.unsigned_abs()));
    unscaled
        .map(|u| match power {
            Some(&power) if u.unsigned_abs() <= EXACT => {
                if scale >= 0 {
                    u as f64 / power
                } else {
                    u as f64 * power
                }
            }
            _ => crate::ingest::text::parse_f64(format_decimal(u, scale).as_bytes())
                .unwrap_or(f64::NAN),
        })
        .collect()
}

/// Error unless a column's type is one [`cell_text`] renders: text, a number, a
/// boolean, a date, or a dictionary of one of them.
pub(crate) fn check_cell_type(path: &Path, column: &str, t: &DataType) -> Result<()> {
    let ok = |t: &DataType| {
        matches!(
            t,
            DataType::Utf8
                | DataType::LargeUtf8
                | DataType::Utf8View
                | DataType::Boolean
                | DataType::Float64
                | DataType::Float32
                | DataType::Int8
                | DataType::Int16
                | DataType::Int32
                | DataType::Int64
                | DataType::UInt8
                | DataType::UInt16
                | DataType::UInt32
                | DataType::UInt64
                | DataType::Decimal32(_, _)
                | DataType::Decimal64(_, _)
                | DataType::Decimal128(_, _)
                | DataType::Date32
                | DataType::Date64
        )
    };
    let fine = match t {
        DataType::Dictionary(_, v) => ok(v),
        t => ok(t),
    };
    if fine {
        Ok(())
    } else {
        Err(unsupported(
            path,
            column,
            t,
            "text, a number, a boolean or a date (or a dictionary of one)",
        ))
    }
}

/// What [`Batches::next_window`] gives: its function's results for the
/// window's batches, in table order; the window's rows; whether the table ends here.
pub(crate) struct Window<T> {
    pub(crate) items: Vec<T>,
    pub(crate) rows: usize,
    pub(crate) last: bool,
}

/// A whole small table (legs, spatiotemporal) as the CSV text it stands for: the
/// header, then one line per row, each cell [`cell_text`] (quoted when it holds `,` or
/// `"`). A text cell with a line break cannot be a CSV cell: an error naming it.
pub(crate) fn as_csv(source: Source<'_>, format: Columnar) -> Result<Vec<u8>> {
    let path = source.name();
    let mut batches = Batches::open(source, format)?;
    let schema = batches.schema().clone();
    let header = header(path, &schema)?;
    for (name, f) in header.iter().zip(schema.fields()) {
        check_cell_type(path, name, f.data_type())?;
    }
    let mut out = Vec::new();
    push_line(
        &mut out,
        header.iter().map(|h| Some(Cow::Borrowed(h.as_str()))),
    );
    let mut row = 2usize;
    loop {
        let window = batches.next_window(1, None, 0, |b, _| b.clone())?;
        for batch in window.items {
            let columns: Vec<ArrayRef> = batch
                .columns()
                .iter()
                .map(|c| plain(path, format, c))
                .collect::<Result<_>>()?;
            for r in 0..batch.num_rows() {
                let cells: Vec<Option<Cow<str>>> =
                    columns.iter().map(|c| cell_text(c.as_ref(), r)).collect();
                for (name, cell) in header.iter().zip(&cells) {
                    if let Some(c) = cell {
                        if c.contains(['\n', '\r']) {
                            return Err(Error::cell(
                                path,
                                row,
                                name,
                                &crate::ingest::text::shown(c.as_bytes()),
                                "a line break inside a text cell (a table cell holds one line)",
                            ));
                        }
                    }
                }
                push_line(&mut out, cells.into_iter());
                row += 1;
            }
        }
        if window.last {
            break;
        }
    }
    Ok(out)
}

fn push_line<'a>(out: &mut Vec<u8>, cells: impl Iterator<Item = Option<Cow<'a, str>>>) {
    for (i, c) in cells.enumerate() {
        if i > 0 {
            out.push(b',');
        }
        if let Some(c) = c {
            if c.contains([',', '"']) {
                out.push(b'"');
                out.extend_from_slice(c.replace('"', "\"\"").as_bytes());
                out.push(b'"');
            } else {
                out.extend_from_slice(c.as_bytes());
            }
        }
    }
    out.push(b'\n');
}

/// The CSV text of a columnar source for the small tables' readers: `None` when the
/// source is text (then the CSV reader reads it as it is).
pub(crate) fn csv_of(source: Source<'_>) -> Result<Option<Vec<u8>>> {
    match Columnar::of(source) {
        Some(format) => as_csv(source, format).map(Some),
        None => Ok(None),
    }
}

/// A dictionary-encoded column as the plain column it stands for (others as they
/// are).
pub(crate) fn plain(path: &Path, format: Columnar, column: &ArrayRef) -> Result<ArrayRef> {
    match column.as_any_dictionary_opt() {
        Some(d) => arrow_select::take::take(d.values().as_ref(), d.keys(), None)
            .map_err(|e| unreadable(path, format, e)),
        None => Ok(Arc::clone(column)),
    }
}

//! Tables across the boundary through the Arrow C data interface (the Arrow PyCapsule
//! protocol): polars and pyarrow tables in (`__arrow_c_stream__`, or
//! `__arrow_c_array__` of a struct array) without a copy of their buffers, and report
//! tables out as an object that polars and pyarrow import the same way.
//!
//! A table that comes in is read by the same readers as a file (`gaitstats`'
//! [`Source::Bytes`](gaitstats::ingest::Source)), so every rule a file is checked by
//! holds for a DataFrame and names it, its row and column: the columns are written
//! once, in Rust, into the readers' CSV dialect (docs/formats.md) — each cell from its
//! Arrow type, never guessed from its text (strings as written, numbers in the
//! shortest form that reads back to the same `f64`, booleans `true`/`false`, dates
//! `YYYY-MM-DD`, nulls empty).
//!
//! This is the one module of the package with `unsafe`: taking a stream or an array
//! out of a capsule is a raw pointer read by the Arrow C data interface's contract.
#![allow(unsafe_code)]

use std::ffi::CString;
use std::io::Write;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::ffi::{from_ffi, FFI_ArrowArray, FFI_ArrowSchema};
use arrow_array::ffi_stream::{ArrowArrayStreamReader, FFI_ArrowArrayStream};
use arrow_array::types::{
    Date32Type, Date64Type, Float32Type, Float64Type, Int16Type, Int32Type, Int64Type, Int8Type,
    TimestampMicrosecondType, TimestampMillisecondType, TimestampNanosecondType,
    TimestampSecondType, UInt16Type, UInt32Type, UInt64Type, UInt8Type,
};
use arrow_array::{
    make_array, Array, ArrayRef, BooleanArray, Float64Array, RecordBatch, RecordBatchIterator,
    RecordBatchReader, StringArray, UInt64Array,
};
use arrow_schema::{ArrowError, DataType, Field, Schema, TimeUnit};
use gait_study::{Cell, Table};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyCapsule, PyTuple};
use rayon::prelude::*;

use crate::errors::Fail;

/// A table imported through the C data interface: its batches, in order.
pub(crate) struct Imported {
    /// The columns' names and types.
    pub schema: Arc<Schema>,
    /// The rows, in batches (a polars DataFrame's chunks, a pyarrow table's batches).
    pub batches: Vec<RecordBatch>,
}

fn arrow_fail(what: &str, e: ArrowError) -> PyErr {
    PyTypeError::new_err(format!("{what}: the Arrow data cannot be read: {e}"))
}

/// Whether `obj` exports Arrow data (a polars or pyarrow table, …).
pub(crate) fn is_arrow(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    Ok(obj.hasattr("__arrow_c_stream__")? || obj.hasattr("__arrow_c_array__")?)
}

/// Imports the table `obj` exports (`what` names it in errors). Its buffers are
/// shared, not copied: the batches keep the exporter's memory alive.
pub(crate) fn import(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Imported> {
    if obj.hasattr("__arrow_c_stream__")? {
        let capsule = obj.call_method0("__arrow_c_stream__")?;
        let capsule = capsule.cast::<PyCapsule>()?;
        let ptr = capsule.pointer_checked(Some(c"arrow_array_stream"))?;
        // SAFETY: a capsule named `arrow_array_stream` holds an `ArrowArrayStream`
        // (the Arrow PyCapsule interface). `from_raw` moves the stream out and leaves
        // a released one behind, which the capsule's destructor then skips.
        let stream = unsafe { FFI_ArrowArrayStream::from_raw(ptr.as_ptr().cast()) };
        let reader = ArrowArrayStreamReader::try_new(stream).map_err(|e| arrow_fail(what, e))?;
        let schema = reader.schema();
        let batches = reader
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| arrow_fail(what, e))?;
        return Ok(Imported { schema, batches });
    }
    let pair = obj.call_method0("__arrow_c_array__")?;
    let pair = pair.cast::<PyTuple>()?;
    let schema_capsule = pair.get_item(0)?;
    let schema_capsule = schema_capsule.cast::<PyCapsule>()?;
    let array_capsule = pair.get_item(1)?;
    let array_capsule = array_capsule.cast::<PyCapsule>()?;
    let schema_ptr = schema_capsule.pointer_checked(Some(c"arrow_schema"))?;
    let array_ptr = array_capsule.pointer_checked(Some(c"arrow_array"))?;
    // SAFETY: capsules named `arrow_schema` and `arrow_array` hold an `ArrowSchema`
    // and an `ArrowArray` (the Arrow PyCapsule interface). The array is moved out
    // (a released one is left for its capsule's destructor); the schema is only
    // borrowed while its capsule, alive in `pair`, owns it.
    let data = unsafe {
        let array = FFI_ArrowArray::from_raw(array_ptr.as_ptr().cast());
        let schema: &FFI_ArrowSchema = &*schema_ptr.as_ptr().cast::<FFI_ArrowSchema>();
        from_ffi(array, schema)
    }
    .map_err(|e| arrow_fail(what, e))?;
    let array = make_array(data);
    let Some(st) = array.as_struct_opt() else {
        return Err(PyTypeError::new_err(format!(
            "{what}: expected a table (an Arrow struct array), got an array of {}",
            array.data_type()
        )));
    };
    let batch = RecordBatch::from(st.clone());
    Ok(Imported {
        schema: batch.schema(),
        batches: vec![batch],
    })
}

/// One column, typed once for the per-cell writer.
enum Col<'a> {
    Null,
    Text(&'a dyn Array),
    Bool(&'a BooleanArray),
    Int(&'a dyn Array, fn(&dyn Array, usize) -> i128),
    Float(&'a dyn Array, fn(&dyn Array, usize) -> f64),
    Date(
        &'a dyn Array,
        fn(&dyn Array, usize) -> Option<chrono::NaiveDateTime>,
    ),
    Dict(&'a dyn Array),
}

/// Rows per chunk written on one core.
const CHUNK_ROWS: usize = 16_384;

/// A cell that cannot be a cell of a table file.
struct Bad {
    column: String,
    row: usize,
    value: Option<String>,
    reason: String,
}

fn text_at(a: &dyn Array, i: usize) -> Option<&str> {
    match a.data_type() {
        DataType::Utf8 => Some(a.as_string::<i32>().value(i)),
        DataType::LargeUtf8 => Some(a.as_string::<i64>().value(i)),
        DataType::Utf8View => Some(a.as_string_view().value(i)),
        _ => None,
    }
}

fn ts<T: arrow_array::types::ArrowTimestampType>(
    a: &dyn Array,
    i: usize,
) -> Option<chrono::NaiveDateTime> {
    a.as_primitive::<T>().value_as_datetime(i)
}

fn column(a: &ArrayRef) -> Result<Col<'_>, String> {
    macro_rules! int {
        ($t:ty) => {
            Col::Int(a.as_ref(), |a, i| a.as_primitive::<$t>().value(i) as i128)
        };
    }
    Ok(match a.data_type() {
        DataType::Null => Col::Null,
        DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View => Col::Text(a.as_ref()),
        DataType::Boolean => Col::Bool(a.as_boolean()),
        DataType::Int8 => int!(Int8Type),
        DataType::Int16 => int!(Int16Type),
        DataType::Int32 => int!(Int32Type),
        DataType::Int64 => int!(Int64Type),
        DataType::UInt8 => int!(UInt8Type),
        DataType::UInt16 => int!(UInt16Type),
        DataType::UInt32 => int!(UInt32Type),
        DataType::UInt64 => int!(UInt64Type),
        DataType::Float32 => Col::Float(a.as_ref(), |a, i| {
            f64::from(a.as_primitive::<Float32Type>().value(i))
        }),
        DataType::Float64 => {
            Col::Float(a.as_ref(), |a, i| a.as_primitive::<Float64Type>().value(i))
        }
        DataType::Date32 => Col::Date(a.as_ref(), |a, i| {
            a.as_primitive::<Date32Type>().value_as_datetime(i)
        }),
        DataType::Date64 => Col::Date(a.as_ref(), |a, i| {
            a.as_primitive::<Date64Type>().value_as_datetime(i)
        }),
        DataType::Timestamp(unit, _) => Col::Date(
            a.as_ref(),
            match unit {
                TimeUnit::Second => ts::<TimestampSecondType>,
                TimeUnit::Millisecond => ts::<TimestampMillisecondType>,
                TimeUnit::Microsecond => ts::<TimestampMicrosecondType>,
                TimeUnit::Nanosecond => ts::<TimestampNanosecondType>,
            },
        ),
        DataType::Dictionary(_, v)
            if matches!(
                v.as_ref(),
                DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View
            ) =>
        {
            Col::Dict(a.as_ref())
        }
        other => {
            return Err(format!(
                "columns of type {other} cannot be read (give text, numbers, booleans or dates)"
            ))
        }
    })
}

/// A text cell as the dialect writes it: quoted when it holds `,` or `"` (quotes
/// doubled); a line break cannot be in a cell.
fn push_text(out: &mut Vec<u8>, s: &str) -> Result<(), String> {
    if s.contains(['\n', '\r']) {
        return Err("a line break inside a cell (a table file cannot hold one)".into());
    }
    if s.contains([',', '"']) {
        out.push(b'"');
        for b in s.bytes() {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(s.as_bytes());
    }
    Ok(())
}

/// Powers of ten that are exact `f64`s.
const POW10: [f64; 15] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14,
];

/// Writes `x` as the plain decimal with the fewest decimals (at most 15 digits in
/// all) whose value, the digits `m` over `10^k`, is `x` exactly — what a measurement
/// exported with a few decimals is; false (nothing written) when there is none. Both
/// `m` and `10^k` are exact `f64`s, so `m / 10^k` is correctly rounded and equals
/// what any correct parser reads back (the readers' fast path computes exactly that
/// quotient). Several times faster than the general shortest form (ryu), which the
/// caller falls back to.
fn push_short_decimal(out: &mut Vec<u8>, x: f64) -> bool {
    let a = x.abs();
    if a.is_nan() || a >= 1e14 {
        return false;
    }
    for (k, p) in POW10.iter().enumerate() {
        let m = (a * p).round();
        if m >= 1e14 {
            return false;
        }
        if m / p != a {
            continue;
        }
        if x.is_sign_negative() {
            out.push(b'-');
        }
        let mut digits = itoa::Buffer::new();
        let d = digits.format(m as u64).as_bytes();
        if k == 0 {
            out.extend_from_slice(d);
        } else if d.len() <= k {
            out.extend_from_slice(b"0.");
            out.resize(out.len() + (k - d.len()), b'0');
            out.extend_from_slice(d);
        } else {
            let (int, frac) = d.split_at(d.len() - k);
            out.extend_from_slice(int);
            out.push(b'.');
            out.extend_from_slice(frac);
        }
        return true;
    }
    false
}

fn push_cell(out: &mut Vec<u8>, col: &Col<'_>, i: usize) -> Result<(), String> {
    match col {
        Col::Null => {}
        Col::Text(a) => {
            if a.is_valid(i) {
                push_text(out, text_at(*a, i).unwrap_or_default())?;
            }
        }
        Col::Bool(a) => {
            if a.is_valid(i) {
                out.extend_from_slice(if a.value(i) { b"true" } else { b"false" });
            }
        }
        Col::Int(a, get) => {
            if a.is_valid(i) {
                out.extend_from_slice(itoa::Buffer::new().format(get(*a, i)).as_bytes());
            }
        }
        Col::Float(a, get) => {
            if a.is_valid(i) {
                let x = get(*a, i);
                if x.is_finite() {
                    if !push_short_decimal(out, x) {
                        // The shortest form that reads back to the same f64 (ryu).
                        out.extend_from_slice(ryu::Buffer::new().format_finite(x).as_bytes());
                    }
                } else {
                    // NaN and ±inf as Rust writes them: the reader says what it makes of them.
                    let _ = write!(out, "{x}");
                }
            }
        }
        Col::Date(a, get) => {
            if a.is_valid(i) {
                match get(*a, i) {
                    Some(t) if t.time() == chrono::NaiveTime::MIN => {
                        let _ = write!(out, "{}", t.date());
                    }
                    // A time of day is written out: the reader says the date is not one.
                    Some(t) => {
                        let _ = write!(out, "{t}");
                    }
                    None => return Err("a date out of range".into()),
                }
            }
        }
        Col::Dict(a) => {
            if a.is_valid(i) {
                let d = a.as_any_dictionary();
                let key = d.normalized_keys()[i];
                push_text(out, text_at(d.values().as_ref(), key).unwrap_or_default())?;
            }
        }
    }
    Ok(())
}

/// The table as the bytes of a table file (header, then one line per row), for the
/// readers. A column of a type no table file holds, or a cell no file can hold (a
/// line break), is an input error naming `name`, the column and the row (from 0).
pub(crate) fn to_table_file(name: &str, table: &Imported) -> Result<Vec<u8>, Fail> {
    let bad = |b: Bad| Fail::Input {
        message: format!(
            "{name}, row {}, column `{}`{}: {}",
            b.row,
            b.column,
            b.value
                .as_deref()
                .map(|v| format!(", value {v:?}"))
                .unwrap_or_default(),
            b.reason
        ),
        file: Some(name.to_owned()),
        row: Some(b.row),
        column: Some(b.column),
        value: b.value,
    };
    let fields = table.schema.fields();
    let rows: usize = table.batches.iter().map(RecordBatch::num_rows).sum();
    let mut out = Vec::with_capacity(rows.saturating_mul(fields.len()) * 10 + 256);
    for (j, f) in fields.iter().enumerate() {
        if j > 0 {
            out.push(b',');
        }
        push_text(&mut out, f.name()).map_err(|reason| Fail::Input {
            message: format!("{name}, column `{}`: {reason}", f.name()),
            file: Some(name.to_owned()),
            row: None,
            column: Some(f.name().clone()),
            value: None,
        })?;
    }
    out.push(b'\n');
    // A name twice: the readers would take one of the columns and drop the other.
    for (j, f) in fields.iter().enumerate() {
        if fields[..j].iter().any(|g| g.name() == f.name()) {
            return Err(Fail::Input {
                message: format!(
                    "{name}, column `{}`: the column name is given twice (columns {} and {}); each column once",
                    f.name(),
                    fields[..j].iter().position(|g| g.name() == f.name()).unwrap_or(0) + 1,
                    j + 1
                ),
                file: Some(name.to_owned()),
                row: None,
                column: Some(f.name().clone()),
                value: None,
            });
        }
    }
    let mut base = 0;
    for batch in &table.batches {
        let cols = batch
            .columns()
            .iter()
            .zip(fields.iter())
            .map(|(a, f)| {
                column(a).map_err(|reason| Fail::Input {
                    message: format!("{name}, column `{}`: {reason}", f.name()),
                    file: Some(name.to_owned()),
                    row: None,
                    column: Some(f.name().clone()),
                    value: None,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        // Rows written in chunks on every core, joined in order; the first bad cell
        // (in row order) is the one reported.
        let n = batch.num_rows();
        let starts: Vec<usize> = (0..n).step_by(CHUNK_ROWS).collect();
        let chunks: Vec<Result<Vec<u8>, Bad>> = starts
            .par_iter()
            .map(|&start| {
                let end = (start + CHUNK_ROWS).min(n);
                let mut buf = Vec::with_capacity((end - start) * cols.len() * 10);
                for i in start..end {
                    for (j, c) in cols.iter().enumerate() {
                        if j > 0 {
                            buf.push(b',');
                        }
                        push_cell(&mut buf, c, i).map_err(|reason| Bad {
                            column: fields[j].name().clone(),
                            row: base + i,
                            value: None,
                            reason,
                        })?;
                    }
                    buf.push(b'\n');
                }
                Ok(buf)
            })
            .collect();
        for chunk in chunks {
            out.extend_from_slice(&chunk.map_err(bad)?);
        }
        base += n;
    }
    Ok(out)
}

/// A report table as an Arrow batch, typed by its cells (not by their text): a column
/// of counts is UInt64, of numbers or p values Float64 (null where missing), of text
/// Utf8 (a patient id `00001` stays text); a column that mixes text and numbers is
/// text as the CSV writes it.
pub(crate) fn table_batch(t: &Table) -> Result<RecordBatch, ArrowError> {
    let mut fields = Vec::with_capacity(t.header.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(t.header.len());
    for (j, name) in t.header.iter().enumerate() {
        let cells: Vec<&Cell> = t.rows.iter().map(|r| &r[j]).collect();
        // An empty text cell (a count column's blank first row) is missing, not text.
        let blank = |c: &Cell| matches!(c, Cell::Text(t) if t.is_empty());
        let all = |f: fn(&Cell) -> bool| {
            cells.iter().any(|c| !blank(c)) && cells.iter().all(|c| blank(c) || f(c))
        };
        let (dt, array): (DataType, ArrayRef) = if all(|c| matches!(c, Cell::Count(_))) {
            let v: UInt64Array = cells
                .iter()
                .map(|c| match c {
                    Cell::Count(n) => Some(*n as u64),
                    _ => None,
                })
                .collect();
            (DataType::UInt64, Arc::new(v))
        } else if all(Cell::is_numeric) {
            let v: Float64Array = cells
                .iter()
                .map(|c| match c {
                    Cell::Count(n) => Some(*n as f64),
                    Cell::Number { value, .. } | Cell::P(value) => *value,
                    Cell::Text(_) => None,
                })
                .collect();
            (DataType::Float64, Arc::new(v))
        } else {
            let v: StringArray = cells
                .iter()
                .map(|c| match c {
                    Cell::Text(s) => Some(s.clone()),
                    Cell::Number { value: None, .. } | Cell::P(None) => None,
                    other => Some(other.csv()),
                })
                .collect();
            (DataType::Utf8, Arc::new(v))
        };
        fields.push(Field::new(name, dt, true));
        arrays.push(array);
    }
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
}

/// A batch going out: `__arrow_c_stream__` hands it to polars (`pl.DataFrame(x)`),
/// pyarrow (`pa.table(x)`) or any reader of the Arrow PyCapsule interface.
#[pyclass(frozen, module = "pygaitkit._native", name = "ArrowTable")]
pub struct ArrowTable {
    batch: RecordBatch,
}

impl ArrowTable {
    /// The batch, to export.
    pub(crate) fn new(batch: RecordBatch) -> Self {
        ArrowTable { batch }
    }
}

#[pymethods]
impl ArrowTable {
    /// The Arrow PyCapsule stream of the table (a requested schema is ignored: the
    /// table is given in its own types).
    #[pyo3(signature = (requested_schema=None))]
    fn __arrow_c_stream__<'py>(
        &self,
        py: Python<'py>,
        requested_schema: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyCapsule>> {
        let _ = requested_schema;
        let reader = RecordBatchIterator::new(vec![Ok(self.batch.clone())], self.batch.schema());
        let stream = FFI_ArrowArrayStream::new(Box::new(reader));
        PyCapsule::new(py, stream, Some(CString::from(c"arrow_array_stream")))
    }

    /// The number of rows.
    #[getter]
    fn num_rows(&self) -> usize {
        self.batch.num_rows()
    }

    fn __repr__(&self) -> String {
        format!(
            "<pygaitkit ArrowTable: {} rows × {} columns>",
            self.batch.num_rows(),
            self.batch.num_columns()
        )
    }
}

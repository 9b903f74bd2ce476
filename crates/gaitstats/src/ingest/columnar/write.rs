//! Writing tables as Parquet or Arrow IPC: `gaitkit convert` (a legs, kinematics or
//! spatiotemporal CSV, checked by its reader first, then written with typed columns)
//! and any typed table (`gaitkit params --format parquet`).
//!
//! Types (docs/formats.md): dates `Date32`, booleans `Boolean`, numbers `Float64` (the
//! value the CSV reader parses, so a table read back gives the same bits), frame
//! numbers `Int64`, the rest text (`Utf8`) as written (trimmed); an empty cell is a
//! null. In Parquet the kinematics' key columns are dictionary-encoded (a few distinct
//! values in millions of rows), the numbers plain; the keys' and texts' pages are
//! compressed with Snappy, the numbers' stored plain and uncompressed (read fastest).

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::builder::{
    BooleanBuilder, Date32Builder, Decimal32Builder, Decimal64Builder, Float64Builder,
    Int64Builder, StringBuilder, StringDictionaryBuilder,
};
use arrow_array::types::Int32Type;
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding};
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;

use super::Columnar;
use crate::error::{Error, Result};
use crate::ingest::text::{parse_f64, Lines, POW10};
use crate::ingest::{parse_header, read_all, Source};
use crate::leg::{parse_bool, parse_date};
use crate::variable::Column;
use crate::{Kinematics, LegsTable, ReadOptions, SpatiotemporalTable};

/// Rows per Parquet row group (and per written batch).
pub const ROW_GROUP_ROWS: usize = 64 * 1024;

/// Which table a CSV is, from its header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableKind {
    /// The legs table (`diagnosis` but no `cycle_pct`).
    Legs,
    /// The kinematics (`cycle_pct`).
    Kinematics,
    /// The per-cycle spatiotemporal table (`start_frame`).
    Spatiotemporal,
}

impl TableKind {
    /// The table of a header: `cycle_pct` → kinematics, `start_frame` →
    /// spatiotemporal, `diagnosis` → legs.
    pub fn of(header: &[String]) -> Option<TableKind> {
        let has = |c: &str| header.iter().any(|h| h == c);
        if has("cycle_pct") {
            Some(TableKind::Kinematics)
        } else if has("start_frame") {
            Some(TableKind::Spatiotemporal)
        } else if has("diagnosis") {
            Some(TableKind::Legs)
        } else {
            None
        }
    }

    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            TableKind::Legs => "legs",
            TableKind::Kinematics => "kinematics",
            TableKind::Spatiotemporal => "spatiotemporal",
        }
    }
}

/// What [`convert`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Converted {
    /// The table.
    pub kind: TableKind,
    /// Data rows written.
    pub rows: usize,
    /// The columns, with the type each was written as.
    pub columns: Vec<(String, String)>,
}

/// The type a column of a table is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// Text (`Utf8`).
    Text,
    /// Text, dictionary-encoded (Parquet only; Arrow IPC files take it as text).
    Key,
    /// `Float64`.
    Number,
    /// A number stored as a decimal: `Decimal32(9, scale)`, or `Decimal64(18, scale)`
    /// when `wide` (the kinematics' columns whose every value is such a decimal).
    Decimal {
        /// Digits after the point.
        scale: i8,
        /// Whether 9 digits are too few.
        wide: bool,
    },
    /// `Int64`.
    Integer,
    /// `Boolean` (`true/false`, `1/0`, `yes/no`).
    Boolean,
    /// `Date32` (ISO dates).
    Date,
}

impl ColumnType {
    fn arrow(self, format: Columnar) -> DataType {
        match self {
            ColumnType::Text => DataType::Utf8,
            ColumnType::Key if format == Columnar::Parquet => {
                DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8))
            }
            ColumnType::Key => DataType::Utf8,
            ColumnType::Number => DataType::Float64,
            ColumnType::Decimal { scale, wide: false } => DataType::Decimal32(9, scale),
            ColumnType::Decimal { scale, wide: true } => DataType::Decimal64(18, scale),
            ColumnType::Integer => DataType::Int64,
            ColumnType::Boolean => DataType::Boolean,
            ColumnType::Date => DataType::Date32,
        }
    }

    /// Whether a (trimmed, non-empty) cell converts.
    fn takes(self, cell: &str) -> bool {
        match self {
            ColumnType::Text | ColumnType::Key => true,
            ColumnType::Number | ColumnType::Decimal { .. } => parse_f64(cell.as_bytes()).is_some(),
            ColumnType::Integer => cell.parse::<i64>().is_ok(),
            ColumnType::Boolean => parse_bool(cell).is_some(),
            ColumnType::Date => parse_date(cell).is_some(),
        }
    }
}

/// The type a column of `kind` is written as (a column the table does not define:
/// text).
pub fn column_type(kind: TableKind, name: &str) -> ColumnType {
    use ColumnType::*;
    match (kind, name) {
        (_, "visit_date" | "last_botox_date" | "last_casting_date") => Date,
        (TableKind::Kinematics, "patient_id" | "side" | "trial" | "condition") => Key,
        (TableKind::Kinematics, "cycle_pct" | "foot_off_pct") => Number,
        (TableKind::Kinematics, n) if Column::EVERY.iter().any(|c| c.name() == n) => Number,
        (
            TableKind::Legs,
            "involved" | "full_gait_analysis" | "independent_walker" | "mg_terminal_swing"
            | "previous_surgery",
        ) => Boolean,
        (TableKind::Legs, "age_years" | "body_mass_kg") => Number,
        (TableKind::Spatiotemporal, "start_frame" | "end_frame") => Integer,
        (TableKind::Spatiotemporal, n)
            if gait_core::spatiotemporal::PARAMETER_COLUMNS.contains(&n) =>
        {
            Number
        }
        _ => Text,
    }
}

/// One column's builder.
enum Builder {
    Text(StringBuilder),
    Key(StringDictionaryBuilder<Int32Type>),
    Number(Float64Builder),
    Decimal32(Decimal32Builder, f64),
    Decimal64(Decimal64Builder, f64),
    Integer(Int64Builder),
    Boolean(BooleanBuilder),
    Date(Date32Builder),
}

impl Builder {
    fn new(t: ColumnType, format: Columnar) -> Builder {
        match t {
            ColumnType::Key if format == Columnar::Parquet => {
                Builder::Key(StringDictionaryBuilder::new())
            }
            ColumnType::Text | ColumnType::Key => Builder::Text(StringBuilder::new()),
            ColumnType::Number => Builder::Number(Float64Builder::new()),
            ColumnType::Decimal { scale, wide } => {
                let power = POW10[scale as usize];
                if wide {
                    Builder::Decimal64(
                        Decimal64Builder::new().with_data_type(t.arrow(format)),
                        power,
                    )
                } else {
                    Builder::Decimal32(
                        Decimal32Builder::new().with_data_type(t.arrow(format)),
                        power,
                    )
                }
            }
            ColumnType::Integer => Builder::Integer(Int64Builder::new()),
            ColumnType::Boolean => Builder::Boolean(BooleanBuilder::new()),
            ColumnType::Date => Builder::Date(Date32Builder::new()),
        }
    }

    /// Appends a cell (trimmed; `None` = empty); `false` if it does not convert.
    fn push(&mut self, cell: Option<&str>) -> bool {
        let Some(c) = cell else {
            match self {
                Builder::Text(b) => b.append_null(),
                Builder::Key(b) => b.append_null(),
                Builder::Number(b) => b.append_null(),
                Builder::Decimal32(b, _) => b.append_null(),
                Builder::Decimal64(b, _) => b.append_null(),
                Builder::Integer(b) => b.append_null(),
                Builder::Boolean(b) => b.append_null(),
                Builder::Date(b) => b.append_null(),
            }
            return true;
        };
        match self {
            Builder::Text(b) => b.append_value(c),
            Builder::Key(b) => {
                b.append_value(c);
            }
            Builder::Number(b) => match parse_f64(c.as_bytes()) {
                Some(x) => b.append_value(x),
                None => return false,
            },
            Builder::Decimal32(b, power) => {
                match parse_f64(c.as_bytes()).and_then(|x| unscaled(x, *power)) {
                    Some(u) => match i32::try_from(u) {
                        Ok(u) => b.append_value(u),
                        Err(_) => return false,
                    },
                    None => return false,
                }
            }
            Builder::Decimal64(b, power) => {
                match parse_f64(c.as_bytes()).and_then(|x| unscaled(x, *power)) {
                    Some(u) => b.append_value(u),
                    None => return false,
                }
            }
            Builder::Integer(b) => match c.parse::<i64>() {
                Ok(x) => b.append_value(x),
                Err(_) => return false,
            },
            Builder::Boolean(b) => match parse_bool(c) {
                Some(x) => b.append_value(x),
                None => return false,
            },
            Builder::Date(b) => match parse_date(c) {
                Some(d) => b.append_value(days(d)),
                None => return false,
            },
        }
        true
    }

    fn finish(&mut self) -> ArrayRef {
        match self {
            Builder::Text(b) => Arc::new(b.finish()),
            Builder::Key(b) => Arc::new(b.finish()),
            Builder::Number(b) => Arc::new(b.finish()),
            Builder::Decimal32(b, _) => Arc::new(b.finish()),
            Builder::Decimal64(b, _) => Arc::new(b.finish()),
            Builder::Integer(b) => Arc::new(b.finish()),
            Builder::Boolean(b) => Arc::new(b.finish()),
            Builder::Date(b) => Arc::new(b.finish()),
        }
    }
}

/// The most digits after the point a decimal column is given.
const MAX_SCALE: i8 = 9;

/// Largest unscaled value written (2^53: the reader's division is then exact, and it
/// fits a `Decimal64(18, _)`).
const MAX_UNSCALED: i64 = 1 << 53;

/// Largest unscaled value of a `Decimal32(9, _)`.
const MAX_UNSCALED_32: i64 = 999_999_999;

/// `x` × `power` as the integer a decimal column stores, when `x` is read back from it
/// to the same bits (the reader's `unscaled / power`, one correctly rounded division:
/// so `-0` and any value with more digits than the scale are not).
fn unscaled(x: f64, power: f64) -> Option<i64> {
    let n = (x * power).round();
    // NaN and anything beyond 2^53 units stay doubles.
    if n.is_nan() || n.abs() > MAX_UNSCALED as f64 + 2.0 {
        return None;
    }
    let n = n as i64;
    // `x * power` is rounded before `round`: from about 2^51 units on, it can land on
    // a half and round away from the integer whose quotient is `x` (4194304.4 × 10^9
    // gives 4194304400000000.5). That integer is then a neighbour of `n`.
    [n, n - 1, n + 1, n - 2, n + 2]
        .into_iter()
        .find(|u| u.abs() <= MAX_UNSCALED && (*u as f64 / power).to_bits() == x.to_bits())
}

/// What a kinematics number column is written as: the smallest decimal scale at which
/// every value reads back to the same bits, else `Float64`. A decimal of the CSV's
/// digits is a quarter to a half of a double's bytes, and delta-encoded smaller still.
struct ScaleFinder {
    scale: Option<i8>,
    largest: i64,
}

impl ScaleFinder {
    fn new() -> ScaleFinder {
        ScaleFinder {
            scale: Some(0),
            largest: 0,
        }
    }

    fn add(&mut self, x: f64) {
        // A value exact at scale s is exact at every larger scale (the same decimal
        // with more zeros), so the scale only grows.
        while let Some(s) = self.scale {
            if let Some(u) = unscaled(x, POW10[s as usize]) {
                self.largest = self.largest.max(u.abs());
                return;
            }
            self.scale = (s < MAX_SCALE).then_some(s + 1);
            // The largest value so far, at the new scale.
            self.largest = self.largest.saturating_mul(10);
        }
    }

    fn column_type(&self) -> ColumnType {
        match self.scale {
            Some(scale) if self.largest <= MAX_UNSCALED => ColumnType::Decimal {
                scale,
                wide: self.largest > MAX_UNSCALED_32,
            },
            _ => ColumnType::Number,
        }
    }
}

/// Days since 1970-01-01 (Arrow's `Date32`).
fn days(d: chrono::NaiveDate) -> i32 {
    d.signed_duration_since(chrono::NaiveDate::from_ymd_opt(1970, 1, 1).expect("epoch"))
        .num_days() as i32
}

/// A Parquet or Arrow IPC file being written.
enum Sink {
    Parquet(ArrowWriter<File>),
    Ipc(arrow_ipc::writer::FileWriter<File>),
}

impl Sink {
    fn create(path: &Path, schema: &SchemaRef, format: Columnar) -> Result<Sink> {
        let file = File::create(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let bad = |e: &dyn std::fmt::Display| Error::file(path, format!("cannot write: {e}"));
        match format {
            Columnar::Parquet => {
                let mut props = WriterProperties::builder()
                    .set_compression(Compression::SNAPPY)
                    .set_max_row_group_row_count(Some(ROW_GROUP_ROWS));
                // Numbers plain (a dictionary of millions of distinct doubles only
                // costs time); the keys and texts dictionary-encoded.
                for f in schema.fields() {
                    if matches!(
                        f.data_type(),
                        DataType::Decimal32(..) | DataType::Decimal64(..)
                    ) {
                        // Decimals delta-encoded: neighbouring samples of a curve differ
                        // little, so a value takes a few bits; no further compression.
                        let column = ColumnPath::from(f.name().as_str());
                        props = props
                            .set_column_dictionary_enabled(column.clone(), false)
                            .set_column_encoding(column.clone(), Encoding::DELTA_BINARY_PACKED)
                            .set_column_compression(column, Compression::UNCOMPRESSED);
                    } else if matches!(f.data_type(), DataType::Float64 | DataType::Int64) {
                        let column = ColumnPath::from(f.name().as_str());
                        // Uncompressed: Snappy saves 45 % of the kinematics' doubles
                        // but its decompression was most of the read.
                        props = props
                            .set_column_dictionary_enabled(column.clone(), false)
                            .set_column_compression(column, Compression::UNCOMPRESSED);
                    }
                }
                ArrowWriter::try_new(file, Arc::clone(schema), Some(props.build()))
                    .map(Sink::Parquet)
                    .map_err(|e| bad(&e))
            }
            Columnar::ArrowFile | Columnar::ArrowStream => {
                arrow_ipc::writer::FileWriter::try_new(file, schema)
                    .map(Sink::Ipc)
                    .map_err(|e| bad(&e))
            }
        }
    }

    fn write(&mut self, path: &Path, batch: &RecordBatch) -> Result<()> {
        let bad = |e: &dyn std::fmt::Display| Error::file(path, format!("cannot write: {e}"));
        match self {
            Sink::Parquet(w) => w.write(batch).map_err(|e| bad(&e)),
            Sink::Ipc(w) => w.write(batch).map_err(|e| bad(&e)),
        }
    }

    fn close(self, path: &Path) -> Result<()> {
        let bad = |e: &dyn std::fmt::Display| Error::file(path, format!("cannot write: {e}"));
        match self {
            Sink::Parquet(w) => w.close().map(|_| ()).map_err(|e| bad(&e)),
            Sink::Ipc(mut w) => w.finish().map_err(|e| bad(&e)),
        }
    }
}

/// Rows written a batch at a time.
struct TableWriter {
    path: std::path::PathBuf,
    header: Vec<String>,
    schema: SchemaRef,
    builders: Vec<Builder>,
    pending: usize,
    rows: usize,
    sink: Sink,
}

impl TableWriter {
    fn create(
        path: &Path,
        header: &[String],
        types: &[ColumnType],
        format: Columnar,
    ) -> Result<Self> {
        let schema: SchemaRef = Arc::new(Schema::new(
            header
                .iter()
                .zip(types)
                .map(|(h, t)| Field::new(h, t.arrow(format), true))
                .collect::<Vec<_>>(),
        ));
        Ok(TableWriter {
            path: path.to_path_buf(),
            header: header.to_vec(),
            sink: Sink::create(path, &schema, format)?,
            schema,
            builders: types.iter().map(|t| Builder::new(*t, format)).collect(),
            pending: 0,
            rows: 0,
        })
    }

    /// Appends a row (`row`: its spreadsheet row in the input, for an error).
    fn push(&mut self, input: &Path, row: usize, cells: &[Option<&str>]) -> Result<()> {
        for ((b, cell), name) in self.builders.iter_mut().zip(cells).zip(&self.header) {
            if !b.push(*cell) {
                return Err(Error::cell(
                    input,
                    row,
                    name,
                    cell.unwrap_or(""),
                    "does not convert to the column's type",
                ));
            }
        }
        self.pending += 1;
        self.rows += 1;
        if self.pending == ROW_GROUP_ROWS {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        if self.pending == 0 {
            return Ok(());
        }
        let columns: Vec<ArrayRef> = self.builders.iter_mut().map(Builder::finish).collect();
        let batch = RecordBatch::try_new(Arc::clone(&self.schema), columns)
            .map_err(|e| Error::file(&self.path, format!("cannot write: {e}")))?;
        self.pending = 0;
        self.sink.write(&self.path, &batch)
    }

    fn close(mut self) -> Result<usize> {
        self.flush()?;
        let rows = self.rows;
        self.sink.close(&self.path)?;
        Ok(rows)
    }
}

/// Converts a legs, kinematics or spatiotemporal CSV (which, from its header) into a
/// Parquet or Arrow IPC file: the table is first read by its reader (so a table that
/// would not be read is not converted, with the same error), then its rows written
/// with typed columns ([`column_type`]; a column of the legs or spatiotemporal table
/// whose cells do not all convert is written as text).
pub fn convert(input: &Path, out: &Path, format: Columnar) -> Result<Converted> {
    if let Some(f) = Columnar::of(Source::Path(input)) {
        return Err(Error::file(
            input,
            format!("already a {} file: convert reads CSV tables", f.name()),
        ));
    }
    let bytes = read_all(input)?;
    let mut lines = Lines::new(&bytes);
    let header = parse_header(input, lines.next())?;
    let kind = TableKind::of(&header).ok_or_else(|| Error::Input {
        path: input.to_path_buf(),
        row: Some(1),
        column: None,
        value: None,
        reason: format!(
            "not a legs, kinematics or spatiotemporal table (no `diagnosis`, `cycle_pct` or `start_frame` column; the header has: {})",
            gait_core::echo::clip(&header.join(", "))
        ),
    })?;
    match kind {
        TableKind::Legs => drop(LegsTable::read(input)?),
        TableKind::Spatiotemporal => drop(SpatiotemporalTable::read(input)?),
        TableKind::Kinematics => drop(Kinematics::read_with(
            &[input.to_path_buf()],
            &ReadOptions::default().without_trial_sd(),
        )?),
    }
    let mut types: Vec<ColumnType> = header.iter().map(|h| column_type(kind, h)).collect();
    if kind == TableKind::Kinematics && format == Columnar::Parquet {
        // Each number column as the smallest decimal that holds all its values exactly.
        let mut finders: Vec<Option<ScaleFinder>> = types
            .iter()
            .map(|t| (*t == ColumnType::Number).then(ScaleFinder::new))
            .collect();
        crate::ingest::for_each_record(input, &header, Lines::new(&bytes).skip(1), |_, cells| {
            for (f, c) in finders.iter_mut().zip(cells) {
                // A column already found to need doubles is not parsed again.
                if let (Some(f), Some(c)) = (f.as_mut().filter(|f| f.scale.is_some()), c) {
                    match parse_f64(c.as_bytes()) {
                        Some(x) => f.add(x),
                        None => f.scale = None,
                    }
                }
            }
            Ok(())
        })?;
        for (t, f) in types.iter_mut().zip(&finders) {
            if let Some(f) = f {
                *t = f.column_type();
            }
        }
    }
    if kind != TableKind::Kinematics {
        // Small tables: a column whose every cell converts keeps its type, else text.
        crate::ingest::for_each_record(input, &header, Lines::new(&bytes).skip(1), |_, cells| {
            for (t, c) in types.iter_mut().zip(cells) {
                if let Some(c) = c {
                    if !t.takes(c) {
                        *t = ColumnType::Text;
                    }
                }
            }
            Ok(())
        })?;
    }
    let mut writer = TableWriter::create(out, &header, &types, format)?;
    crate::ingest::for_each_record(input, &header, lines, |row, cells| {
        writer.push(input, row, cells)
    })?;
    let rows = writer.close()?;
    Ok(Converted {
        kind,
        rows,
        columns: header
            .iter()
            .zip(&types)
            .map(|(h, t)| (h.clone(), t.arrow(format).to_string()))
            .collect(),
    })
}

/// A column of a typed table ([`write_table`]).
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Text (`None`: empty).
    Text(Vec<Option<String>>),
    /// Numbers (`None`: missing).
    Number(Vec<Option<f64>>),
    /// Counts.
    Integer(Vec<Option<i64>>),
}

/// Writes a typed table (named columns of equal length) as Parquet or Arrow IPC.
pub fn write_table(
    out: &Path,
    format: Columnar,
    columns: &[(String, ColumnData)],
) -> Result<usize> {
    let header: Vec<String> = columns.iter().map(|(n, _)| n.clone()).collect();
    let types: Vec<ColumnType> = columns
        .iter()
        .map(|(_, c)| match c {
            ColumnData::Text(_) => ColumnType::Text,
            ColumnData::Number(_) => ColumnType::Number,
            ColumnData::Integer(_) => ColumnType::Integer,
        })
        .collect();
    let schema: SchemaRef = Arc::new(Schema::new(
        header
            .iter()
            .zip(&types)
            .map(|(h, t)| Field::new(h, t.arrow(format), true))
            .collect::<Vec<_>>(),
    ));
    let arrays: Vec<ArrayRef> = columns
        .iter()
        .map(|(_, c)| -> ArrayRef {
            match c {
                ColumnData::Text(v) => Arc::new(arrow_array::StringArray::from(v.clone())),
                ColumnData::Number(v) => Arc::new(arrow_array::Float64Array::from(v.clone())),
                ColumnData::Integer(v) => Arc::new(arrow_array::Int64Array::from(v.clone())),
            }
        })
        .collect();
    let batch = RecordBatch::try_new(Arc::clone(&schema), arrays)
        .map_err(|e| Error::file(out, format!("cannot write: {e}")))?;
    let mut sink = Sink::create(out, &schema, format)?;
    sink.write(out, &batch)?;
    sink.close(out)?;
    Ok(batch.num_rows())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ingest::columnar::{decimal_values, format_decimal};
    use proptest::prelude::*;

    fn chosen(values: &[f64]) -> ColumnType {
        let mut f = ScaleFinder::new();
        for &x in values {
            f.add(x);
        }
        f.column_type()
    }

    #[test]
    fn the_smallest_exact_scale_is_chosen() {
        // The CSV's values as parse_f64 gives them; the scale is the most digits after
        // the point any of them has.
        let parse = |t: &str| parse_f64(t.as_bytes()).unwrap();
        let four = ["12.4769", "-0.0341", "100", "0.5"].map(parse);
        assert_eq!(
            chosen(&four),
            ColumnType::Decimal {
                scale: 4,
                wide: false
            }
        );
        assert_eq!(
            chosen(&[0.0, 1.0, 100.0]),
            ColumnType::Decimal {
                scale: 0,
                wide: false
            }
        );
        // 12 significant digits: more than a Decimal32 holds.
        assert_eq!(
            chosen(&[parse("123456.789012")]),
            ColumnType::Decimal {
                scale: 6,
                wide: true
            }
        );
    }

    #[test]
    fn values_a_decimal_cannot_hold_exactly_stay_doubles() {
        // -0 would read back as +0; 0.1 + 0.2 has 17 significant digits; 1e-12 needs
        // 12 digits after the point (more than the largest scale); 1e300 is too large.
        for odd in [-0.0, 0.1 + 0.2, 1e-12, 1e300, f64::NAN] {
            assert_eq!(chosen(&[1.5, odd]), ColumnType::Number, "{odd:e}");
        }
    }

    #[test]
    fn decimal_text_is_the_csv_text() {
        assert_eq!(format_decimal(124_769, 4), "12.4769");
        assert_eq!(format_decimal(-341, 4), "-0.0341");
        assert_eq!(format_decimal(5, 0), "5");
        assert_eq!(format_decimal(-5, 1), "-0.5");
        assert_eq!(format_decimal(12, -2), "1200");
    }

    #[test]
    fn a_value_near_2_to_53_units_keeps_its_decimal_at_a_larger_scale() {
        // Each is exact at its own scale; at a larger one (another value of the column
        // needs more digits) its product with the power of ten lands on a half and
        // rounds away from the integer that reads back to it.
        let parse = |t: &str| parse_f64(t.as_bytes()).unwrap();
        for (text, later, scale) in [
            ("4194304.4", "0.000000001", 9),
            ("4311325.510239", "0.000000001", 9),
            ("436268025.1539", "0.0000001", 7),
        ] {
            let x = parse(text);
            let power = 10f64.powi(scale);
            let u = unscaled(x, power).unwrap_or_else(|| panic!("{text} at scale {scale}"));
            assert_eq!((u as f64 / power).to_bits(), x.to_bits(), "{text}");
            assert_eq!(
                chosen(&[x, parse(later)]),
                ColumnType::Decimal {
                    scale: scale as i8,
                    wide: true
                },
                "{text} then {later}"
            );
        }
    }

    proptest! {
        /// A value exact at one scale is written at every larger one (up to 2^53
        /// units): a column's scale grows with its values without re-checking the
        /// earlier ones.
        #[test]
        fn a_value_exact_at_a_scale_is_exact_at_every_larger_one(
            raw in any::<i64>(),
            scale in 0i8..=MAX_SCALE,
            more in 0i8..=MAX_SCALE,
        ) {
            let t = (scale + more).min(MAX_SCALE);
            let k = 10i64.pow(u32::try_from(t - scale).unwrap());
            let n = raw % (MAX_UNSCALED / k + 1);
            let x = n as f64 / 10f64.powi(i32::from(scale));
            let power = 10f64.powi(i32::from(t));
            let u = unscaled(x, power);
            prop_assert!(u.is_some(), "{} at scale {} then {}", n, scale, t);
            prop_assert_eq!((u.unwrap() as f64 / power).to_bits(), x.to_bits());
        }

        /// A decimal read back is the double its text parses to (the CSV reader's
        /// `parse_f64`), to the bit, at every scale and magnitude a column may have,
        /// and beyond 2^53 through the text.
        #[test]
        fn a_decimal_reads_as_its_text_parses(
            unscaled in prop_oneof![-999_999_999i128..=999_999_999, -(1i128 << 60)..=(1i128 << 60)],
            scale in -3i8..=12,
        ) {
            let text = format_decimal(unscaled, scale);
            let want = parse_f64(text.as_bytes()).unwrap();
            let got = decimal_values(std::iter::once(unscaled), scale)[0];
            prop_assert_eq!(got.to_bits(), want.to_bits(), "{}", text);
        }

        /// What the writer stores reads back to the value it was given, and a value
        /// of at most `scale` digits after the point is stored at that scale.
        #[test]
        fn a_stored_value_reads_back_to_its_bits(
            n in -999_999_999i64..=999_999_999,
            scale in 0i8..=MAX_SCALE,
        ) {
            let x = parse_f64(format_decimal(i128::from(n), scale).as_bytes()).unwrap();
            let u = unscaled(x, 10f64.powi(i32::from(scale)));
            prop_assert_eq!(u, Some(n));
            let back = decimal_values(std::iter::once(i128::from(n)), scale)[0];
            prop_assert_eq!(back.to_bits(), x.to_bits());
        }
    }
}

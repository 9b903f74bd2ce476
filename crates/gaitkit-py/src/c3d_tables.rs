//! The tables `import_c3d` returns, typed by their columns' names — never by what
//! their cells look like — so a text cell stays the text it is (a subject `00123`
//! stays `00123`, a trial `NaN` stays `NaN`).
//!
//! The library writes each table as the CLI's CSV (`gait_c3d::batch::Batch::write_*`);
//! here its cells become Arrow columns: the kinematics' values (`cycle_pct`,
//! `foot_off_pct` and every column of `gait_core::Column`), the spatiotemporal
//! parameters and the EMG amplitudes `Float64`; frame numbers and cycle counts
//! `Int64`; `mg_terminal_swing` `Boolean`; every other column text, with the CSV's
//! spreadsheet protection undone (`gait_core::spreadsheet::unprotect`: `'=x` is `=x`).
//! An empty cell is null.

use std::sync::Arc;

use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};

use crate::errors::Fail;

/// The Arrow type of a column of the import's tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Float,
    Int,
    Bool,
    Text,
}

/// The legs table's number and yes/no columns (`gait_core::legs::COLUMNS`; the body
/// measures `import-c3d --legs-out` adds).
const LEGS_FLOATS: [&str; 4] = ["age_years", "body_mass_kg", "height_m", "leg_length_m"];
const LEGS_BOOLS: [&str; 4] = [
    "involved",
    "full_gait_analysis",
    "independent_walker",
    "previous_surgery",
];

/// The EMG fragment's number columns (`gait_c3d::import::EMG_HEADER`).
const EMG_FLOATS: [&str; 2] = ["ts_envelope_mean", "ts_threshold"];
const EMG_COUNTS: [&str; 2] = ["emg_cycles", "emg_cycles_active"];

fn kind(column: &str) -> Kind {
    if matches!(column, "cycle_pct" | "foot_off_pct")
        || gait_core::Column::from_name(column).is_some()
        || gait_core::spatiotemporal::PARAMETER_COLUMNS.contains(&column)
        || EMG_FLOATS.contains(&column)
        || LEGS_FLOATS.contains(&column)
    {
        Kind::Float
    } else if matches!(column, "start_frame" | "end_frame") || EMG_COUNTS.contains(&column) {
        Kind::Int
    } else if column == "mg_terminal_swing" || LEGS_BOOLS.contains(&column) {
        Kind::Bool
    } else {
        Kind::Text
    }
}

/// The CSV `bytes` of the table `name` (as the library wrote it) as a typed batch.
/// `lenient`: a number or yes/no column with a cell that is not one (a lab's own
/// legs table through `merge_emg`, `yes` for true) stays text, as written; else such
/// a cell is an error (the import's own tables never hold one).
pub(crate) fn typed(name: &str, bytes: &[u8], lenient: bool) -> Result<RecordBatch, Fail> {
    let internal = |row: usize, column: &str, value: &str, why: &str| {
        Fail::study(format!(
            "internal: the {name} table, row {row}, column `{column}`, value {value:?}: {why}"
        ))
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(bytes);
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| internal(1, "", "", &e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    let mut cells: Vec<Vec<Option<String>>> = vec![Vec::new(); header.len()];
    for (i, record) in reader.records().enumerate() {
        // A stop request (Ctrl-C, `errors::detached`) every 1,024 rows: a batch of
        // hundreds of files gives millions of cells.
        if i % 1024 == 0 {
            crate::errors::stop_requested()?;
        }
        let record = record.map_err(|e| internal(i + 2, "", "", &e.to_string()))?;
        for (j, col) in cells.iter_mut().enumerate() {
            let v = record.get(j).unwrap_or("");
            col.push((!v.is_empty()).then(|| v.to_owned()));
        }
    }
    let fits = |k: Kind, values: &[Option<String>]| {
        values.iter().flatten().all(|s| match k {
            Kind::Float => s.parse::<f64>().is_ok(),
            Kind::Int => s.parse::<i64>().is_ok(),
            Kind::Bool => s == "true" || s == "false",
            Kind::Text => true,
        })
    };
    let kinds: Vec<Kind> = header
        .iter()
        .zip(&cells)
        .map(|(c, values)| match kind(c) {
            k if lenient && !fits(k, values) => Kind::Text,
            k => k,
        })
        .collect();
    let mut fields = Vec::with_capacity(header.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(header.len());
    for ((column, kind), values) in header.iter().zip(&kinds).zip(cells) {
        let bad = |row: usize, v: &str, why: &str| internal(row + 2, column, v, why);
        let (dt, array): (DataType, ArrayRef) = match kind {
            Kind::Float => {
                let v = values
                    .iter()
                    .enumerate()
                    .map(|(r, c)| {
                        c.as_deref()
                            .map(|s| s.parse::<f64>().map_err(|_| bad(r, s, "not a number")))
                            .transpose()
                    })
                    .collect::<Result<Float64Array, Fail>>()?;
                (DataType::Float64, Arc::new(v))
            }
            Kind::Int => {
                let v = values
                    .iter()
                    .enumerate()
                    .map(|(r, c)| {
                        c.as_deref()
                            .map(|s| s.parse::<i64>().map_err(|_| bad(r, s, "not an integer")))
                            .transpose()
                    })
                    .collect::<Result<Int64Array, Fail>>()?;
                (DataType::Int64, Arc::new(v))
            }
            Kind::Bool => {
                let v = values
                    .iter()
                    .enumerate()
                    .map(|(r, c)| {
                        c.as_deref()
                            .map(|s| match s {
                                "true" => Ok(true),
                                "false" => Ok(false),
                                _ => Err(bad(r, s, "not true or false")),
                            })
                            .transpose()
                    })
                    .collect::<Result<BooleanArray, Fail>>()?;
                (DataType::Boolean, Arc::new(v))
            }
            Kind::Text => {
                let v: StringArray = values
                    .iter()
                    .map(|c| c.as_deref().map(gait_core::spreadsheet::unprotect))
                    .collect();
                (DataType::Utf8, Arc::new(v))
            }
        };
        fields.push(Field::new(column, dt, true));
        arrays.push(array);
    }
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
        .map_err(|e| Fail::study(format!("internal: the {name} table: {e}")))
}

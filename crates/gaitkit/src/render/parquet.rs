//! A table of the table model as a Parquet file (`params --format parquet`): each
//! column typed by its cells — text `Utf8`, numbers and p-values `Float64` at full
//! precision (null where missing), counts `Int64` — written by gaitstats' columnar
//! writer (docs/formats.md, "Parquet and Arrow IPC").

use std::path::Path;

use anyhow::Context;
use gaitstats::ingest::columnar::write::{write_table, ColumnData};
use gaitstats::ingest::columnar::Columnar;

use super::Table;
use gait_study::table_model::Cell;

/// The column of `table` at `j`, typed by its first row's cell.
fn column(table: &Table, j: usize) -> ColumnData {
    let cells = table.rows.iter().map(|r| &r[j]);
    match table.rows.first().map(|r| &r[j]) {
        Some(Cell::Number { .. } | Cell::P(_)) => ColumnData::Number(
            cells
                .map(|c| match c {
                    Cell::Number { value, .. } | Cell::P(value) => *value,
                    _ => None,
                })
                .collect(),
        ),
        Some(Cell::Count(_)) => ColumnData::Integer(
            cells
                .map(|c| match c {
                    Cell::Count(n) => i64::try_from(*n).ok(),
                    _ => None,
                })
                .collect(),
        ),
        _ => ColumnData::Text(
            cells
                .map(|c| match c {
                    Cell::Text(t) if t.is_empty() => None,
                    Cell::Text(t) => Some(t.clone()),
                    other => Some(other.csv()),
                })
                .collect(),
        ),
    }
}

/// Writes `table` to `out` as Parquet; returns the rows written.
pub fn write(table: &Table, out: &Path) -> anyhow::Result<usize> {
    let columns: Vec<(String, ColumnData)> = table
        .header
        .iter()
        .enumerate()
        .map(|(j, h)| (h.clone(), column(table, j)))
        .collect();
    write_table(out, Columnar::Parquet, &columns)
        .with_context(|| format!("writing {}", out.display()))
}

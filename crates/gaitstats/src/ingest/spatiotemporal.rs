//! The per-cycle spatiotemporal table (`gaitkit import-c3d --spatiotemporal-out`): one
//! row per gait cycle, `patient_id, side, visit_date, [condition,] trial, file,
//! start_frame, end_frame`, then the parameters (`stride_time_s`, `cadence_steps_per_min`,
//! …; empty where an event or marker was missing). Each leg's parameter is the mean over
//! its cycles that have a value.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use super::text::Lines;
use super::{for_each_record, parse_header, read_to_end, require_column, Source};
use crate::error::{Error, Result};
use crate::ingest::legs::LegsTable;
use crate::leg::{parse_date, LegKey, Side, CONDITION_COLUMN};
use crate::variable::Spatiotemporal;

/// The table's cells as trimmed text, column by column (empty for an empty cell), and
/// each record's spreadsheet row (blank lines are skipped but counted).
struct TextTable {
    header: Vec<String>,
    columns: Vec<Vec<String>>,
    rows: Vec<usize>,
}

impl TextTable {
    fn read(source: Source<'_>) -> Result<TextTable> {
        let path = source.name();
        let bytes = source.content()?;
        let mut lines = Lines::new(&bytes);
        let header = parse_header(path, lines.next())?;
        let mut columns: Vec<Vec<String>> = vec![Vec::new(); header.len()];
        let mut rows = Vec::new();
        for_each_record(path, &header, lines, |row, cells| {
            for (cell, col) in cells.iter().zip(&mut columns) {
                col.push(cell.unwrap_or("").to_owned());
            }
            rows.push(row);
            Ok(())
        })?;
        Ok(TextTable {
            header,
            columns,
            rows,
        })
    }

    fn column(&self, name: &str) -> Option<&[String]> {
        self.header
            .iter()
            .position(|h| h == name)
            .map(|i| self.columns[i].as_slice())
    }
}

/// The text of row `i` of a column.
fn at(col: &[String], i: usize) -> &str {
    &col[i]
}

pub use gait_core::spatiotemporal::{HEADER, KEY_COLUMNS, PARAMETER_COLUMNS};

/// One leg's spatiotemporal parameters: the mean over its cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct LegSpatiotemporal {
    /// Per [`Spatiotemporal::ALL`]: the mean over the cycles with a value; `None` when no
    /// cycle has one (or the table lacks the column).
    means: [Option<f64>; 12],
    /// Cycles (rows) of the leg.
    pub cycles: usize,
    /// Spreadsheet row of the leg's first cycle.
    pub first_row: usize,
}

impl LegSpatiotemporal {
    /// The leg's mean of `parameter`.
    pub fn get(&self, parameter: Spatiotemporal) -> Option<f64> {
        self.means[parameter.index()]
    }
}

/// A leg's running sums while reading.
struct LegAcc {
    sum: [f64; 12],
    n: [u32; 12],
    cycles: usize,
    first_row: usize,
}

/// The per-leg means of a spatiotemporal table.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatiotemporalTable {
    path: PathBuf,
    has_condition: bool,
    columns: Vec<Spatiotemporal>,
    legs: BTreeMap<LegKey, LegSpatiotemporal>,
}

impl SpatiotemporalTable {
    /// Reads a per-cycle table. Every key cell must be valid (a value, `L`/`R`, an ISO
    /// date), every parameter cell a finite number or empty; the same cycle (leg, file,
    /// start frame) twice is an error naming both rows.
    pub fn read(path: &Path) -> Result<SpatiotemporalTable> {
        SpatiotemporalTable::read_source(Source::Path(path))
    }

    /// [`read`](Self::read) from any reader; errors name the source `name` where they
    /// would name the file.
    pub fn read_from(reader: impl std::io::Read, name: &str) -> Result<SpatiotemporalTable> {
        let bytes = read_to_end(reader, name)?;
        SpatiotemporalTable::read_source(Source::bytes(name, &bytes))
    }

    /// [`read`](Self::read) from a file or from bytes ([`Source`]).
    pub fn read_source(source: Source<'_>) -> Result<SpatiotemporalTable> {
        if let Some(csv) = super::columnar::csv_of(source)? {
            let name = source.name().to_string_lossy();
            return SpatiotemporalTable::read_source(Source::bytes(&name, &csv));
        }
        let path = source.name();
        let table = TextTable::read(source)?;
        let header = &table.header;
        for c in KEY_COLUMNS {
            require_column(path, header, c)?;
        }
        let has_condition = header.iter().any(|h| h == CONDITION_COLUMN);
        let columns: Vec<Spatiotemporal> = Spatiotemporal::ALL
            .into_iter()
            .filter(|s| header.iter().any(|h| h == s.column()))
            .collect();
        if columns.is_empty() {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: None,
                value: None,
                reason: format!(
                    "no spatiotemporal column (expected those `gaitkit import-c3d --spatiotemporal-out` writes: {})",
                    Spatiotemporal::ALL.map(|s| s.column()).join(", ")
                ),
            });
        }
        if table.rows.is_empty() {
            return Err(Error::file(path, "the file has a header but no data rows"));
        }
        let col = |name: &str| table.column(name).expect("column checked");
        let patient = col("patient_id");
        let side = col("side");
        let visit = col("visit_date");
        let condition = if has_condition {
            Some(col(CONDITION_COLUMN))
        } else {
            None
        };
        let cycle_cols: Vec<&str> = ["file", "start_frame"]
            .into_iter()
            .filter(|c| header.iter().any(|h| h == c))
            .collect();
        let cycle_id: Vec<&[String]> = cycle_cols.iter().map(|c| col(c)).collect();
        let values: Vec<&[String]> = columns.iter().map(|s| col(s.column())).collect();

        let mut sums: HashMap<LegKey, LegAcc> = HashMap::new();
        let mut seen: HashMap<(LegKey, Vec<String>), usize> = HashMap::new();
        for (i, &row) in table.rows.iter().enumerate() {
            let (p, s, v) = (at(patient, i), at(side, i), at(visit, i));
            for (name, value) in [("patient_id", p), ("side", s), ("visit_date", v)] {
                if value.is_empty() {
                    return Err(Error::cell(path, row, name, value, "a value is required"));
                }
            }
            let side = Side::parse(s)
                .ok_or_else(|| Error::cell(path, row, "side", s, "expected L or R"))?;
            let visit_date = parse_date(v).ok_or_else(|| {
                Error::cell(
                    path,
                    row,
                    "visit_date",
                    v,
                    "expected an ISO date YYYY-MM-DD",
                )
            })?;
            let cond = match &condition {
                Some(col) => {
                    let c = at(col, i);
                    if c.is_empty() {
                        return Err(Error::cell(
                            path,
                            row,
                            CONDITION_COLUMN,
                            c,
                            "a value is required",
                        ));
                    }
                    Some(c.to_owned())
                }
                None => None,
            };
            let key = LegKey {
                patient_id: p.to_owned(),
                side,
                visit_date,
                condition: cond,
            };
            if !cycle_id.is_empty() {
                let id: Vec<String> = cycle_id.iter().map(|c| at(c, i).to_owned()).collect();
                if let Some(first) = seen.insert((key.clone(), id.clone()), row) {
                    return Err(Error::cell(
                        path,
                        row,
                        cycle_cols[cycle_cols.len() - 1],
                        &id.join(" "),
                        format!(
                            "the same cycle of leg {key} ({}) is also on row {first}",
                            cycle_cols.join(", ")
                        ),
                    ));
                }
            }
            let acc = sums.entry(key).or_insert(LegAcc {
                sum: [0.0; 12],
                n: [0; 12],
                cycles: 0,
                first_row: row,
            });
            acc.cycles += 1;
            for (s, col) in columns.iter().zip(&values) {
                let text = at(col, i);
                if text.is_empty() {
                    continue;
                }
                let x: f64 = text
                    .parse()
                    .map_err(|_| Error::cell(path, row, s.column(), text, "not a number"))?;
                if !x.is_finite() {
                    return Err(Error::cell(
                        path,
                        row,
                        s.column(),
                        text,
                        "not a finite number",
                    ));
                }
                acc.sum[s.index()] += x;
                acc.n[s.index()] += 1;
            }
        }
        let legs = sums
            .into_iter()
            .map(|(key, a)| {
                let mut means = [None; 12];
                for ((m, s), n) in means.iter_mut().zip(a.sum).zip(a.n) {
                    if n > 0 {
                        *m = Some(s / f64::from(n));
                    }
                }
                (
                    key,
                    LegSpatiotemporal {
                        means,
                        cycles: a.cycles,
                        first_row: a.first_row,
                    },
                )
            })
            .collect();
        Ok(SpatiotemporalTable {
            path: path.to_path_buf(),
            has_condition,
            columns,
            legs,
        })
    }

    /// Checks the table against the legs table: the `condition` column in both or in
    /// neither, and every leg of the table a leg of the legs table (an error naming the
    /// file and the leg's first row otherwise).
    pub fn check_legs(&self, legs: &LegsTable) -> Result<()> {
        let legs_condition = legs.has_column(CONDITION_COLUMN);
        if legs_condition != self.has_condition {
            let (with, without) = if self.has_condition {
                (self.path.as_path(), legs.path())
            } else {
                (legs.path(), self.path.as_path())
            };
            return Err(Error::Input {
                path: self.path.clone(),
                row: Some(1),
                column: Some(CONDITION_COLUMN.into()),
                value: None,
                reason: format!(
                    "leg key clash: {} has a `condition` column and {} has none; give both tables the column, or neither",
                    with.display(),
                    without.display()
                ),
            });
        }
        let known: std::collections::HashSet<&LegKey> =
            legs.legs().iter().map(|r| &r.key).collect();
        if let Some((key, leg)) = self
            .legs
            .iter()
            .filter(|(k, _)| !known.contains(k))
            .min_by_key(|(_, l)| l.first_row)
        {
            return Err(Error::cell(
                &self.path,
                leg.first_row,
                "patient_id",
                &key.to_string(),
                format!(
                    "this leg is not in the legs table {}",
                    legs.path().display()
                ),
            ));
        }
        Ok(())
    }

    /// The file read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The parameters the table has a column for.
    pub fn columns(&self) -> &[Spatiotemporal] {
        &self.columns
    }

    /// One leg's means.
    pub fn get(&self, key: &LegKey) -> Option<&LegSpatiotemporal> {
        self.legs.get(key)
    }

    /// Number of legs.
    pub fn len(&self) -> usize {
        self.legs.len()
    }

    /// Whether the table holds no leg.
    pub fn is_empty(&self) -> bool {
        self.legs.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("st.csv");
        std::fs::write(&path, text).unwrap();
        (dir, path)
    }

    const HEAD: &str = "patient_id,side,visit_date,trial,file,start_frame,end_frame,cadence_steps_per_min,walking_speed_m_s\n";

    /// Means over the cycles with a value (closed form: (100 + 110) / 2, 1.0 alone).
    #[test]
    fn a_leg_is_the_mean_of_its_cycles_with_a_value() {
        let (_d, p) = table(&format!(
            "{HEAD}A,L,2024-01-10,t1,f.c3d,10,110,100,1.0\nA,L,2024-01-10,,f.c3d,110,210,110,\nA,R,2024-01-10,t2,f.c3d,60,160,90,0.9\n"
        ));
        let t = SpatiotemporalTable::read(&p).unwrap();
        let key = LegKey::new("A", Side::Left, parse_date("2024-01-10").unwrap());
        let leg = t.get(&key).unwrap();
        assert_eq!(leg.get(Spatiotemporal::Cadence), Some(105.0));
        assert_eq!(leg.get(Spatiotemporal::WalkingSpeed), Some(1.0));
        assert_eq!(leg.get(Spatiotemporal::StepWidth), None);
        assert_eq!(leg.cycles, 2);
        assert_eq!(t.len(), 2);
        assert_eq!(
            t.columns(),
            [Spatiotemporal::Cadence, Spatiotemporal::WalkingSpeed]
        );
    }

    #[test]
    fn bad_rows_name_file_row_and_column() {
        let (_d, p) = table(&format!(
            "{HEAD}A,L,2024-01-10,t1,f.c3d,10,110,100,1.0\nA,L,2024-01-10,t1,f.c3d,10,110,100,1.0\n"
        ));
        let e = SpatiotemporalTable::read(&p).unwrap_err().to_string();
        assert!(e.contains("row 3") && e.contains("also on row 2"), "{e}");
        let (_d, p) = table(&format!("{HEAD}A,L,2024-01-10,t1,f.c3d,10,110,fast,1.0\n"));
        let e = SpatiotemporalTable::read(&p).unwrap_err().to_string();
        assert!(
            e.contains("row 2") && e.contains("cadence_steps_per_min") && e.contains("fast"),
            "{e}"
        );
        let (_d, p) = table(&format!("{HEAD}A,X,2024-01-10,t1,f.c3d,10,110,100,1.0\n"));
        let e = SpatiotemporalTable::read(&p).unwrap_err().to_string();
        assert!(e.contains("expected L or R"), "{e}");
    }
}

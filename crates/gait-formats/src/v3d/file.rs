//! One Visual3D ASCII export file: tab-separated, five header rows (row 1 the source
//! file of each column, row 2 the signal, row 3 its type, row 4 its processing, row 5
//! `ITEM` and the component), then one row per sample, numbered from 1 in the first
//! column.

use std::path::{Path, PathBuf};

use super::error::V3dError;

/// One data column of an export file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportColumn {
    /// The column's number in the file (the `ITEM` column is 1).
    pub number: usize,
    /// Row 1: the source file (trial) of the column, e.g. `Gait FB - IOR 1.c3d`.
    pub source: String,
    /// Row 2: the signal, e.g. `Left Hip Angles`.
    pub variable: String,
    /// Row 3: the signal's type, e.g. `LINK_MODEL_BASED`, `P2D`, `METRIC`.
    pub kind: String,
    /// Row 4: its processing, e.g. `ORIGINAL`, `PROCESSED`, `MAP`, `TEMPORAL_DISTANCE`.
    pub processing: String,
    /// Row 5: the component, e.g. `X`, `Y`, `Z` (or `1`, `2` for a mean and SD pair).
    pub component: String,
    /// One value per sample; `None` where the cell is empty.
    pub values: Vec<Option<f64>>,
}

/// What a file holds, from its header rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FileKind {
    /// Curves of trials: one column per source file, one row per % of the cycle.
    Curves,
    /// A normal curve: two `P2D` columns, the mean and the SD.
    Norm,
    /// Visual3D's Movement Analysis Profile (processing `MAP`).
    Map,
    /// The temporal-distance summary (processing `TEMPORAL_DISTANCE`).
    TemporalDistance,
}

/// One export file read.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportFile {
    /// The file.
    pub path: PathBuf,
    /// The data columns, in file order.
    pub columns: Vec<ExportColumn>,
    /// Samples (data rows) per column.
    pub samples: usize,
}

/// The header rows before the samples.
pub const HEADER_ROWS: usize = 5;

impl ExportFile {
    /// Reads and parses one file.
    pub fn read(path: &Path) -> Result<ExportFile, V3dError> {
        let bytes = gait_core::input::read_bounded(path).map_err(|source| V3dError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let text = String::from_utf8(bytes).map_err(|_| V3dError::Format {
            path: path.to_path_buf(),
            row: None,
            column: None,
            value: None,
            reason: "not UTF-8 text (a Visual3D ASCII export is plain text)".into(),
        })?;
        ExportFile::parse(&text, path)
    }

    /// Parses a file's text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<ExportFile, V3dError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut rows: Vec<Vec<&str>> = text
            .split('\n')
            .map(|l| l.strip_suffix('\r').unwrap_or(l).split('\t').collect())
            .collect();
        while rows
            .last()
            .is_some_and(|r| r.iter().all(|f| f.trim().is_empty()))
        {
            rows.pop();
        }
        if rows.len() < HEADER_ROWS {
            return Err(V3dError::Format {
                path: path.to_path_buf(),
                row: None,
                column: None,
                value: None,
                reason: format!(
                    "{} row(s): a Visual3D ASCII export has five header rows (source file, signal, type, processing, ITEM and components) before its samples",
                    rows.len()
                ),
            });
        }
        let width = rows[0].len();
        if width < 2 {
            return Err(V3dError::row(
                path,
                1,
                "no data column (not a tab-separated Visual3D export)",
            ));
        }
        let item = rows[HEADER_ROWS - 1][0].trim();
        if !item.eq_ignore_ascii_case("ITEM") {
            return Err(V3dError::cell(
                path,
                HEADER_ROWS,
                1,
                item,
                "expected `ITEM` (row 5 of a Visual3D ASCII export names the components)",
            ));
        }
        for (i, r) in rows.iter().enumerate() {
            if r.len() != width {
                return Err(V3dError::row(
                    path,
                    i + 1,
                    format!(
                        "the row has {} tab-separated field(s) but row 1 has {width}",
                        r.len()
                    ),
                ));
            }
        }
        let mut columns: Vec<ExportColumn> = (1..width)
            .map(|j| ExportColumn {
                number: j + 1,
                source: rows[0][j].trim().to_owned(),
                variable: rows[1][j].trim().to_owned(),
                kind: rows[2][j].trim().to_owned(),
                processing: rows[3][j].trim().to_owned(),
                component: rows[4][j].trim().to_owned(),
                values: Vec::with_capacity(rows.len() - HEADER_ROWS),
            })
            .collect();
        for (i, r) in rows.iter().enumerate().skip(HEADER_ROWS) {
            let row = i + 1;
            let n = i + 1 - HEADER_ROWS;
            let first = r[0].trim();
            if first.parse::<usize>().ok() != Some(n) {
                return Err(V3dError::cell(
                    path,
                    row,
                    1,
                    first,
                    format!("expected the sample number {n} (samples are numbered 1, 2, … after the five header rows)"),
                ));
            }
            for (c, cell) in columns.iter_mut().zip(&r[1..]) {
                let t = cell.trim();
                let v = if t.is_empty() {
                    None
                } else {
                    match t.parse::<f64>() {
                        Ok(x) if x.is_finite() => Some(x),
                        _ => {
                            return Err(V3dError::cell(
                                path,
                                row,
                                c.number,
                                t,
                                "not a finite number",
                            ))
                        }
                    }
                };
                c.values.push(v);
            }
        }
        Ok(ExportFile {
            path: path.to_path_buf(),
            samples: rows.len() - HEADER_ROWS,
            columns,
        })
    }

    /// What the file holds: a MAP or temporal-distance table by its processing row, a
    /// normal curve when its two columns are `P2D` (mean and SD), else trial curves.
    pub fn kind(&self) -> FileKind {
        let all = |f: &dyn Fn(&ExportColumn) -> bool| self.columns.iter().all(f);
        if all(&|c| c.processing.eq_ignore_ascii_case("MAP")) {
            FileKind::Map
        } else if all(&|c| c.processing.eq_ignore_ascii_case("TEMPORAL_DISTANCE")) {
            FileKind::TemporalDistance
        } else if self.columns.len() == 2 && all(&|c| c.kind.eq_ignore_ascii_case("P2D")) {
            FileKind::Norm
        } else {
            FileKind::Curves
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ExportFile, V3dError> {
        ExportFile::parse(text, Path::new("x.txt"))
    }

    const HEAD: &str = "\ta.c3d\tb.c3d\n\tLeft Hip Angles\tLeft Hip Angles\n\tLINK_MODEL_BASED\tLINK_MODEL_BASED\n\tORIGINAL\tORIGINAL\nITEM\tX\tX\n";

    #[test]
    fn columns_rows_and_empty_cells() {
        let f = parse(&format!("{HEAD}1\t1.5\t\n2\t-2\t3e1\n")).unwrap();
        assert_eq!(f.samples, 2);
        assert_eq!(f.kind(), FileKind::Curves);
        assert_eq!(f.columns[0].source, "a.c3d");
        assert_eq!(f.columns[1].number, 3);
        assert_eq!(f.columns[0].values, [Some(1.5), Some(-2.0)]);
        assert_eq!(f.columns[1].values, [None, Some(30.0)]);
    }

    #[test]
    fn errors_name_row_column_and_value() {
        let e = parse(&format!("{HEAD}1\t1.5\tabc\n"))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "x.txt, row 6, column 3 (`abc`): not a finite number");
        let e = parse(&format!("{HEAD}1\t1.5\n")).unwrap_err().to_string();
        assert!(e.starts_with("x.txt, row 6: the row has 2"), "{e}");
        let e = parse(&format!("{HEAD}2\t1\t1\n")).unwrap_err().to_string();
        assert!(
            e.starts_with("x.txt, row 6, column 1 (`2`): expected the sample number 1"),
            "{e}"
        );
        let e = parse(&HEAD.replace("ITEM", "FRAME"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.txt, row 5, column 1 (`FRAME`)"), "{e}");
        let e = parse("\ta\n").unwrap_err().to_string();
        assert!(e.contains("five header rows"), "{e}");
    }
}

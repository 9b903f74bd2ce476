//! A GDI feature basis a lab supplies (`--gdi-basis FILE`, `[indices] gdi_basis`):
//! the file format, its reader with every check, and its writer.
//!
//! The file is a CSV whose header is `variable,pct,` then one column per feature
//! (any names, e.g. `feature_1,…,feature_15`), and whose 459 data rows are the gait
//! vector's elements in order: each of the nine GPS angles ([`GPS_VARIABLES`], by
//! their kinematics column names, Plug-in Gait signs) at `pct` 0, 2, …, 100. A column
//! is one feature vector (459 numbers); the columns must be orthonormal to
//! [`ORTHONORMAL_TOLERANCE`]. This is the layout of Schwartz & Rozumalski's feature
//! vectors (459 × 15, the nine angles one after the other at 2 % steps) with the row
//! names written out, so a file with rows in another order or another angle is
//! refused rather than misread.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use super::{GAIT_VECTOR_LEN, GDI_SAMPLES};
use crate::error::{Error, Result};
use crate::indices::GPS_VARIABLES;
use crate::ingest::Source;

/// The largest |BᵀB − I| entry a basis file may have: its columns orthonormal to
/// this (a basis written with 17 significant digits is orthonormal to ~1e-15; a
/// published basis rounded to 6 decimals to ~1e-5).
pub const ORTHONORMAL_TOLERANCE: f64 = 1e-4;

/// A lab's feature basis: 459 × k, orthonormal columns, read from a file.
#[derive(Debug, Clone)]
pub struct GdiBasis {
    path: PathBuf,
    /// The feature columns' names, as the header gives them.
    names: Vec<String>,
    matrix: DMatrix<f64>,
}

/// The gait vector's element of row `i` (0-based): (variable name, % of cycle).
fn element(i: usize) -> (&'static str, usize) {
    (GPS_VARIABLES[i / GDI_SAMPLES].name(), 2 * (i % GDI_SAMPLES))
}

impl GdiBasis {
    /// Reads and checks a basis file (the module's format): the header, 459 rows in
    /// the gait vector's order, every value a finite number, the columns orthonormal.
    /// Each error names the file and, where it is about one, the row (as a
    /// spreadsheet numbers it: header 1) and column.
    pub fn read(path: &Path) -> Result<GdiBasis> {
        let bytes = Source::Path(path).content()?;
        let text = std::str::from_utf8(&bytes)
            .map_err(|_| Error::file(path, "the GDI basis is not UTF-8 text"))?;
        GdiBasis::parse(text, path)
    }

    /// Parses a basis file's text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<GdiBasis> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty());
        let header: Vec<&str> = match lines.next() {
            Some((_, h)) => h.split(',').map(str::trim).collect(),
            None => return Err(Error::file(path, "the GDI basis file is empty")),
        };
        for (i, want) in ["variable", "pct"].iter().enumerate() {
            if header.get(i) != Some(want) {
                return Err(Error::Input {
                    path: path.to_path_buf(),
                    row: Some(1),
                    column: Some(header.get(i).unwrap_or(&"").to_string()),
                    value: None,
                    reason: format!(
                        "a GDI basis file's header is `variable,pct,` then one column per feature; column {} must be `{want}`",
                        i + 1
                    ),
                });
            }
        }
        let names: Vec<String> = header[2..].iter().map(|s| s.to_string()).collect();
        let k = names.len();
        if k == 0 || k > GAIT_VECTOR_LEN {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: None,
                value: None,
                reason: format!(
                    "a GDI basis needs 1 to {GAIT_VECTOR_LEN} feature columns after `variable,pct`; the header has {k}"
                ),
            });
        }
        if let Some(dup) = names
            .iter()
            .enumerate()
            .find(|(i, n)| n.is_empty() || names[..*i].contains(n))
        {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(dup.1.clone()),
                value: None,
                reason: "a feature column's name is empty or repeated".into(),
            });
        }
        let mut matrix = DMatrix::zeros(GAIT_VECTOR_LEN, k);
        let mut rows = 0;
        for (row, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if rows == GAIT_VECTOR_LEN {
                return Err(Error::Input {
                    path: path.to_path_buf(),
                    row: Some(row),
                    column: None,
                    value: None,
                    reason: format!(
                        "a GDI basis has {GAIT_VECTOR_LEN} rows (9 angles × 51 samples); this is one more"
                    ),
                });
            }
            if fields.len() != k + 2 {
                return Err(Error::Input {
                    path: path.to_path_buf(),
                    row: Some(row),
                    column: None,
                    value: None,
                    reason: format!("the row has {} fields, the header {}", fields.len(), k + 2),
                });
            }
            let (variable, pct) = element(rows);
            if fields[0] != variable {
                return Err(Error::cell(
                    path,
                    row,
                    "variable",
                    fields[0],
                    format!(
                        "data row {} of a GDI basis is `{variable}` at {pct} % (the nine GPS angles in order, each at 0, 2, …, 100 %)",
                        rows + 1
                    ),
                ));
            }
            if fields[1].parse::<f64>().ok() != Some(pct as f64) {
                return Err(Error::cell(
                    path,
                    row,
                    "pct",
                    fields[1],
                    format!(
                        "data row {} of a GDI basis is `{variable}` at {pct} %",
                        rows + 1
                    ),
                ));
            }
            for (j, v) in fields[2..].iter().enumerate() {
                let x = v
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| Error::cell(path, row, &names[j], v, "not a finite number"))?;
                matrix[(rows, j)] = x;
            }
            rows += 1;
        }
        if rows < GAIT_VECTOR_LEN {
            let (variable, pct) = element(rows);
            return Err(Error::file(
                path,
                format!(
                    "a GDI basis has {GAIT_VECTOR_LEN} rows (9 angles × 51 samples); the file ends after {rows} (the next would be `{variable}` at {pct} %)"
                ),
            ));
        }
        let basis = GdiBasis {
            path: path.to_path_buf(),
            names,
            matrix,
        };
        basis.check_orthonormal()?;
        Ok(basis)
    }

    /// The columns' inner products: each column of unit length, any two orthogonal,
    /// to [`ORTHONORMAL_TOLERANCE`]; the worst pair named.
    fn check_orthonormal(&self) -> Result<()> {
        let gram = self.matrix.transpose() * &self.matrix;
        let mut worst = (0.0, 0, 0);
        for a in 0..gram.nrows() {
            for b in a..gram.ncols() {
                let dev = (gram[(a, b)] - if a == b { 1.0 } else { 0.0 }).abs();
                if dev > worst.0 {
                    worst = (dev, a, b);
                }
            }
        }
        let (dev, a, b) = worst;
        if dev <= ORTHONORMAL_TOLERANCE {
            return Ok(());
        }
        let reason = if a == b {
            format!(
                "a GDI basis' columns must be orthonormal: this column's length² is {} (1 within {ORTHONORMAL_TOLERANCE})",
                gram[(a, a)]
            )
        } else {
            format!(
                "a GDI basis' columns must be orthonormal: this column's inner product with `{}` is {} (0 within {ORTHONORMAL_TOLERANCE})",
                self.names[a],
                gram[(a, b)]
            )
        };
        Err(Error::Input {
            path: self.path.clone(),
            row: None,
            column: Some(self.names[b].clone()),
            value: None,
            reason,
        })
    }

    /// A basis of orthonormal columns (459 × k) already in memory, e.g. a fitted
    /// model's; `path` names it. Checked as a file is.
    pub fn from_matrix(path: &Path, matrix: DMatrix<f64>) -> Result<GdiBasis> {
        if matrix.nrows() != GAIT_VECTOR_LEN || matrix.ncols() == 0 {
            return Err(Error::file(
                path,
                format!(
                    "a GDI basis is {GAIT_VECTOR_LEN} × k (k ≥ 1); this one is {} × {}",
                    matrix.nrows(),
                    matrix.ncols()
                ),
            ));
        }
        let basis = GdiBasis {
            path: path.to_path_buf(),
            names: (1..=matrix.ncols())
                .map(|j| format!("feature_{j}"))
                .collect(),
            matrix,
        };
        basis.check_orthonormal()?;
        Ok(basis)
    }

    /// The file it was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The 459 × k matrix, one feature per column.
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.matrix
    }

    /// The basis in the file format (each value in the shortest form that reads back
    /// to the same `f64`, so a written basis reads back to the bit).
    pub fn to_csv(&self) -> String {
        to_csv(&self.matrix, &self.names)
    }
}

/// `matrix` (459 × k) in the basis file format, columns named `names`.
pub(crate) fn to_csv(matrix: &DMatrix<f64>, names: &[String]) -> String {
    let mut out = String::from("variable,pct");
    for n in names {
        out.push(',');
        out.push_str(n);
    }
    out.push('\n');
    for i in 0..matrix.nrows() {
        let (variable, pct) = element(i);
        let _ = write!(out, "{variable},{pct}");
        for j in 0..matrix.ncols() {
            let _ = write!(out, ",{}", matrix[(i, j)]);
        }
        out.push('\n');
    }
    out
}

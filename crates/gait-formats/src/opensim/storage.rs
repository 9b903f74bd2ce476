//! OpenSim's motion (`.mot`) and storage (`.sto`) files read: a header ended by
//! `endheader` (`key=value` lines such as `nRows`, `nColumns`, `inDegrees`; the older
//! SIMM header's `datarows`, `datacolumns`), the column labels, then one row of numbers
//! per time. Cells are separated by tabs (a line without a tab by blanks).

use std::path::{Path, PathBuf};

use super::error::OpenSimError;

/// A motion or storage file.
#[derive(Debug, Clone, PartialEq)]
pub struct Storage {
    /// The file.
    pub path: PathBuf,
    /// The column labels, `time` first.
    pub labels: Vec<String>,
    /// `inDegrees=yes` (true) / `no` (false); `None` when the header does not say (the
    /// older SIMM motions, in degrees).
    pub in_degrees: Option<bool>,
    /// The rows: `labels.len()` values each (NaN where the file writes `nan`).
    pub rows: Vec<Vec<f64>>,
    /// The file's line number (1-based) of each row, for errors.
    pub lines: Vec<usize>,
}

fn cells(line: &str) -> Vec<&str> {
    if line.contains('\t') {
        let mut v: Vec<&str> = line.split('\t').map(str::trim).collect();
        while v.last() == Some(&"") {
            v.pop();
        }
        v
    } else {
        line.split_whitespace().collect()
    }
}

impl Storage {
    /// Reads a `.mot` or `.sto` file.
    pub fn read(path: &Path) -> Result<Storage, OpenSimError> {
        let text = gait_core::input::read_text_bounded(path).map_err(OpenSimError::io(path))?;
        Storage::parse(path, &text)
    }

    /// Parses the text of a `.mot` or `.sto` file; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<Storage, OpenSimError> {
        let lines: Vec<&str> = text.lines().collect();
        let end = lines
            .iter()
            .position(|l| l.trim().eq_ignore_ascii_case("endheader"))
            .ok_or_else(|| {
                OpenSimError::file(
                    path,
                    None,
                    "no `endheader` line: not an OpenSim motion or storage file",
                )
            })?;
        let mut in_degrees = None;
        let mut n_rows: Option<(usize, usize)> = None;
        let mut n_columns: Option<(usize, usize)> = None;
        for (i, l) in lines[..end].iter().enumerate() {
            let l = l.trim();
            let (key, value) = match l.split_once('=') {
                Some((k, v)) => (k.trim(), v.trim()),
                None => match l.split_once(char::is_whitespace) {
                    Some((k, v)) => (k.trim(), v.trim()),
                    None => continue,
                },
            };
            let count = |v: &str| {
                v.split_whitespace()
                    .next()
                    .and_then(|x| x.parse::<usize>().ok())
                    .ok_or_else(|| OpenSimError::cell(path, i + 1, key, v, "not a count"))
            };
            match key.to_ascii_lowercase().as_str() {
                "indegrees" => {
                    in_degrees = Some(match value.to_ascii_lowercase().as_str() {
                        "yes" => true,
                        "no" => false,
                        _ => {
                            return Err(OpenSimError::cell(
                                path,
                                i + 1,
                                "inDegrees",
                                value,
                                "expected yes or no",
                            ))
                        }
                    })
                }
                "nrows" | "datarows" => n_rows = Some((count(value)?, i + 1)),
                "ncolumns" | "datacolumns" => n_columns = Some((count(value)?, i + 1)),
                _ => {}
            }
        }
        let (label_line, labels_text) = lines
            .iter()
            .enumerate()
            .skip(end + 1)
            .find(|(_, l)| !l.trim().is_empty())
            .ok_or_else(|| {
                OpenSimError::file(path, Some(end + 1), "no column labels after `endheader`")
            })?;
        let labels: Vec<String> = cells(labels_text).into_iter().map(str::to_owned).collect();
        if !labels
            .first()
            .is_some_and(|l| l.eq_ignore_ascii_case("time"))
        {
            return Err(OpenSimError::cell(
                path,
                label_line + 1,
                labels.first().map_or("", String::as_str),
                labels.first().map_or("", String::as_str),
                "the first column must be `time`",
            ));
        }
        if let Some((n, row)) = n_columns {
            if n != labels.len() {
                return Err(OpenSimError::file(
                    path,
                    Some(row),
                    format!(
                        "the header says {n} columns but the labels row has {}",
                        labels.len()
                    ),
                ));
            }
        }
        let mut rows = Vec::new();
        let mut numbers = Vec::new();
        for (i, l) in lines.iter().enumerate().skip(label_line + 1) {
            if l.trim().is_empty() {
                continue;
            }
            let c = cells(l);
            if c.len() != labels.len() {
                return Err(OpenSimError::file(
                    path,
                    Some(i + 1),
                    format!(
                        "the row has {} values but there are {} columns",
                        c.len(),
                        labels.len()
                    ),
                ));
            }
            let mut row = Vec::with_capacity(c.len());
            for (k, v) in c.iter().enumerate() {
                let x = if v.eq_ignore_ascii_case("nan") {
                    f64::NAN
                } else {
                    v.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            OpenSimError::cell(path, i + 1, &labels[k], v, "not a finite number")
                        })?
                };
                row.push(x);
            }
            if let Some(prev) = rows.last().map(|r: &Vec<f64>| r[0]) {
                if row[0] <= prev {
                    return Err(OpenSimError::cell(
                        path,
                        i + 1,
                        &labels[0],
                        c[0],
                        format!(
                            "time must increase from row to row (the row before is at {prev} s)"
                        ),
                    ));
                }
            }
            rows.push(row);
            numbers.push(i + 1);
        }
        if let Some((n, row)) = n_rows {
            if n != rows.len() {
                return Err(OpenSimError::file(
                    path,
                    Some(row),
                    format!("the header says {n} rows but the file has {}", rows.len()),
                ));
            }
        }
        if rows.len() < 2 {
            return Err(OpenSimError::file(
                path,
                None,
                format!("{} row(s) of data: too few for a motion", rows.len()),
            ));
        }
        Ok(Storage {
            path: path.to_owned(),
            labels,
            in_degrees,
            rows,
            lines: numbers,
        })
    }

    /// The position of a column (labels compared exactly, as OpenSim does).
    pub fn column(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }

    /// The times of the rows (s).
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// One column's values.
    pub fn values(&self, k: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[k]).collect()
    }
}

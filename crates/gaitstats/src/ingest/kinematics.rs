//! The kinematics (`kinematics.csv`, several files, or a glob): long format, one row
//! per sample of one trial of one leg; each trial resampled onto 0, 1, …, 100 % of the
//! cycle and the trials of a leg averaged sample by sample.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use polars::prelude::*;

use super::{read_as_text, read_header, read_with_schema, require_column, sheet_row, text_column};
use crate::error::{Error, Result};
use crate::leg::{parse_date, LegKey, Side, CONDITION_COLUMN};
use crate::variable::Column;

/// Number of samples of the normalised cycle: 0, 1, …, 100 %.
pub const GRID_LEN: usize = 101;

/// The identifying and timing columns every kinematics file must have.
pub const KEY_COLUMNS: [&str; 6] = Column::KEY_COLUMNS;

/// Two `cycle_pct` (or `foot_off_pct`) values closer than this are the same, %.
const PCT_EPS: f64 = 1e-9;

/// Where a leg's first sample is, for error messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceRow {
    pub path: PathBuf,
    /// Spreadsheet row (header = 1).
    pub row: usize,
}

/// One leg's trial-averaged curves on the 0..100 % grid.
#[derive(Debug, Clone)]
pub struct LegCurves {
    key: LegKey,
    trials: usize,
    foot_off_pct: f64,
    /// Per [`Column`] (index), [`GRID_LEN`] samples; NaN where a value is missing
    /// (empty kinetics in every trial, or a column the file does not have).
    values: Vec<[f64; GRID_LEN]>,
    /// Per [`Column`], the sample SD over the trials (n − 1); NaN where fewer than two
    /// trials have a value.
    sd: Vec<[f64; GRID_LEN]>,
    /// SD of the trials' `foot_off_pct` (n − 1); NaN with one trial.
    foot_off_sd: f64,
    source: SourceRow,
}

impl LegCurves {
    pub fn key(&self) -> &LegKey {
        &self.key
    }

    /// How many trials were averaged.
    pub fn trials(&self) -> usize {
        self.trials
    }

    /// Mean toe-off over the leg's trials, % of cycle (not rounded).
    pub fn foot_off_pct(&self) -> f64 {
        self.foot_off_pct
    }

    /// The trial-averaged curve of an input column (input signs), NaN where missing.
    pub fn column(&self, column: Column) -> &[f64; GRID_LEN] {
        &self.values[column.index()]
    }

    /// The sample SD over the trials of an input column at each sample (n − 1
    /// denominator), NaN where fewer than two trials have a value.
    pub fn column_sd(&self, column: Column) -> &[f64; GRID_LEN] {
        &self.sd[column.index()]
    }

    /// SD of the trials' toe-off, % of cycle (n − 1); NaN with one trial.
    pub fn foot_off_sd(&self) -> f64 {
        self.foot_off_sd
    }

    /// File and row of the leg's first sample.
    pub fn source(&self) -> &SourceRow {
        &self.source
    }
}

/// Every leg's curves, by leg.
#[derive(Debug, Clone, Default)]
pub struct Kinematics {
    files: Vec<PathBuf>,
    legs: BTreeMap<LegKey, LegCurves>,
    columns: Vec<Column>,
    has_condition: bool,
}

impl Kinematics {
    /// Reads one or more kinematics files. A trial is identified by its file and its
    /// (patient_id, side, visit_date, trial); trials of one leg may be spread over files.
    ///
    /// The same trial (leg and trial id) in two files, or the same file given twice, is
    /// an error naming both places; so is a `condition` column in some files and not
    /// in others.
    pub fn read(paths: &[PathBuf]) -> Result<Kinematics> {
        let mut acc: HashMap<LegKey, LegAcc> = HashMap::new();
        let mut columns = Vec::new();
        let mut seen: HashMap<(LegKey, String), SourceRow> = HashMap::new();
        let mut condition: Option<(bool, &Path)> = None;
        for (i, path) in paths.iter().enumerate() {
            let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
                (Ok(x), Ok(y)) => x == y,
                _ => a == b,
            };
            if let Some(first) = paths[..i].iter().find(|p| same(p, path)) {
                return Err(Error::file(
                    path,
                    format!(
                        "this kinematics file is given twice (also as {})",
                        first.display()
                    ),
                ));
            }
            let (present, has_condition) = read_file(path, &mut acc, &mut seen)?;
            match condition {
                None => condition = Some((has_condition, path)),
                Some((had, first)) if had != has_condition => {
                    let (with, without) = if had {
                        (first, path.as_path())
                    } else {
                        (path.as_path(), first)
                    };
                    return Err(Error::Input {
                        path: without.to_path_buf(),
                        row: Some(1),
                        column: Some(CONDITION_COLUMN.into()),
                        value: None,
                        reason: format!(
                            "this file has no `condition` column but {} has one: give every kinematics file the column, or none",
                            with.display()
                        ),
                    });
                }
                Some(_) => {}
            }
            for c in present {
                if !columns.contains(&c) {
                    columns.push(c);
                }
            }
        }
        columns.sort();
        let legs = acc
            .into_iter()
            .map(|(key, a)| {
                let curves = a.finish(key.clone());
                (key, curves)
            })
            .collect();
        Ok(Kinematics {
            files: paths.to_vec(),
            legs,
            columns,
            has_condition: condition.is_some_and(|(c, _)| c),
        })
    }

    /// Whether the files have a `condition` column (then every leg key carries one).
    pub fn has_condition(&self) -> bool {
        self.has_condition
    }

    /// Expands file names and glob patterns (`trials/*.csv`) into a sorted list of
    /// files; a pattern that matches nothing is an error.
    pub fn expand(patterns: &[String]) -> Result<Vec<PathBuf>> {
        let mut out = Vec::new();
        for pattern in patterns {
            if !pattern.contains(['*', '?', '[']) {
                out.push(PathBuf::from(pattern));
                continue;
            }
            let entries = glob::glob(pattern).map_err(|e| Error::Input {
                path: PathBuf::from(pattern),
                row: None,
                column: None,
                value: Some(pattern.clone()),
                reason: format!("invalid glob pattern: {e}"),
            })?;
            let mut matched: Vec<PathBuf> = entries
                .filter_map(|e| e.ok())
                .filter(|p| p.is_file())
                .collect();
            if matched.is_empty() {
                return Err(Error::file(
                    Path::new(pattern),
                    "the pattern matches no file",
                ));
            }
            matched.sort();
            out.append(&mut matched);
        }
        Ok(out)
    }

    /// The files read.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// The columns present in at least one file.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Every leg, ordered by key.
    pub fn legs(&self) -> impl Iterator<Item = &LegCurves> {
        self.legs.values()
    }

    /// One leg.
    pub fn get(&self, key: &LegKey) -> Option<&LegCurves> {
        self.legs.get(key)
    }

    /// Number of legs.
    pub fn len(&self) -> usize {
        self.legs.len()
    }

    /// Whether no leg was read.
    pub fn is_empty(&self) -> bool {
        self.legs.is_empty()
    }
}

/// A leg's running sums over its trials.
struct LegAcc {
    sum: Vec<[f64; GRID_LEN]>,
    count: Vec<[u32; GRID_LEN]>,
    /// Welford's running mean and sum of squared deviations, for the SD over trials.
    run_mean: Vec<[f64; GRID_LEN]>,
    m2: Vec<[f64; GRID_LEN]>,
    trials: usize,
    foot_off_sum: f64,
    foot_off: Vec<f64>,
    source: SourceRow,
}

impl LegAcc {
    fn new(source: SourceRow) -> Self {
        LegAcc {
            sum: vec![[0.0; GRID_LEN]; Column::EVERY.len()],
            count: vec![[0; GRID_LEN]; Column::EVERY.len()],
            run_mean: vec![[0.0; GRID_LEN]; Column::EVERY.len()],
            m2: vec![[0.0; GRID_LEN]; Column::EVERY.len()],
            trials: 0,
            foot_off_sum: 0.0,
            foot_off: Vec::new(),
            source,
        }
    }

    fn finish(self, key: LegKey) -> LegCurves {
        let values = self
            .sum
            .iter()
            .zip(&self.count)
            .map(|(s, n)| {
                let mut v = [f64::NAN; GRID_LEN];
                for k in 0..GRID_LEN {
                    if n[k] > 0 {
                        v[k] = s[k] / f64::from(n[k]);
                    }
                }
                v
            })
            .collect();
        let sd = self
            .m2
            .iter()
            .zip(&self.count)
            .map(|(m2, n)| {
                let mut v = [f64::NAN; GRID_LEN];
                for k in 0..GRID_LEN {
                    if n[k] > 1 {
                        v[k] = (m2[k] / f64::from(n[k] - 1)).sqrt();
                    }
                }
                v
            })
            .collect();
        let foot_off_pct = self.foot_off_sum / self.trials as f64;
        let foot_off_sd = if self.trials > 1 {
            let ss: f64 = self
                .foot_off
                .iter()
                .map(|f| (f - foot_off_pct) * (f - foot_off_pct))
                .sum();
            (ss / (self.trials - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        LegCurves {
            key,
            trials: self.trials,
            foot_off_pct,
            values,
            sd,
            foot_off_sd,
            source: self.source,
        }
    }
}

/// A numeric column as a contiguous slice with its validity (None = no nulls).
struct NumColumn<'a> {
    name: &'static str,
    column: Option<Column>,
    values: &'a [f64],
    /// `None` when the column has no empty cell.
    valid: Option<Vec<bool>>,
}

impl NumColumn<'_> {
    fn get(&self, i: usize) -> Option<f64> {
        match &self.valid {
            Some(b) if !b[i] => None,
            _ => Some(self.values[i]),
        }
    }
}

/// Reads one file into `acc`; returns the value columns present and whether the file
/// has a `condition` column. `seen` holds every trial read so far, with where it starts.
fn read_file(
    path: &Path,
    acc: &mut HashMap<LegKey, LegAcc>,
    seen: &mut HashMap<(LegKey, String), SourceRow>,
) -> Result<(Vec<Column>, bool)> {
    let header = read_header(path)?;
    let has_condition = header.iter().any(|h| h == CONDITION_COLUMN);
    for c in KEY_COLUMNS {
        require_column(path, &header, c)?;
    }
    for c in Column::REQUIRED {
        require_column(path, &header, c.name())?;
    }
    let present: Vec<Column> = Column::EVERY
        .into_iter()
        .filter(|c| header.iter().any(|h| h == c.name()))
        .collect();
    let numeric: Vec<&'static str> = ["cycle_pct", "foot_off_pct"]
        .into_iter()
        .chain(present.iter().map(|c| c.name()))
        .collect();
    let schema: Schema = numeric
        .iter()
        .map(|n| Field::new((*n).into(), DataType::Float64))
        .collect();
    let df = match read_with_schema(path, Some(schema)) {
        Ok(df) => df,
        Err(err) => return Err(diagnose(path, &numeric).unwrap_or(err)),
    };
    if df.height() == 0 {
        return Err(Error::file(path, "the file has a header but no data rows"));
    }
    let polars_err = |source| Error::Csv {
        path: path.to_path_buf(),
        source,
    };
    // Float columns, each rechunked once so that it is one contiguous slice.
    let chunked: Vec<Float64Chunked> = numeric
        .iter()
        .map(|n| {
            df.column(n)
                .and_then(|c| c.f64())
                .map(|ca| ca.rechunk().into_owned())
                .map_err(polars_err)
        })
        .collect::<Result<_>>()?;
    let cols: Vec<NumColumn> = numeric
        .iter()
        .zip(&chunked)
        .map(|(name, ca)| {
            let arr = ca.downcast_as_array();
            NumColumn {
                name,
                column: Column::from_name(name),
                values: arr.values().as_slice(),
                valid: arr
                    .validity()
                    .filter(|b| b.unset_bits() > 0)
                    .map(|b| b.iter().collect()),
            }
        })
        .collect();
    for col in &cols {
        check_values(path, col)?;
    }
    let cycle = &cols[0];
    let foot_off = &cols[1];
    let values = &cols[2..];

    // Rows into trials.
    let patient = text_column(&df, path, "patient_id")?;
    let side = text_column(&df, path, "side")?;
    let visit = text_column(&df, path, "visit_date")?;
    let trial = text_column(&df, path, "trial")?;
    let condition = if has_condition {
        Some(text_column(&df, path, CONDITION_COLUMN)?)
    } else {
        None
    };
    let mut trial_index: HashMap<(LegKey, String), usize> = HashMap::new();
    let mut trials: Vec<(LegKey, Vec<u32>)> = Vec::new();
    let mut prev: Option<(&str, &str, &str, &str, &str)> = None;
    let mut current = 0usize;
    for (i, (((p, s), v), t)) in patient
        .iter()
        .zip(side.iter())
        .zip(visit.iter())
        .zip(trial.iter())
        .enumerate()
    {
        let row = sheet_row(i);
        let c = condition
            .as_ref()
            .map_or("", |col| col.get(i).unwrap_or(""));
        let here = (
            p.unwrap_or(""),
            s.unwrap_or(""),
            v.unwrap_or(""),
            t.unwrap_or(""),
            c,
        );
        if prev != Some(here) {
            let (p, s, v, t, c) = here;
            let key_cells = [
                ("patient_id", p),
                ("side", s),
                ("visit_date", v),
                ("trial", t),
                (CONDITION_COLUMN, c),
            ];
            for (name, value) in &key_cells[..if has_condition { 5 } else { 4 }] {
                let (name, value) = (*name, *value);
                if value.trim().is_empty() {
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
            let key = LegKey {
                patient_id: p.trim().to_owned(),
                side,
                visit_date,
                condition: has_condition.then(|| c.trim().to_owned()),
            };
            let next = trials.len();
            let id = (key.clone(), t.trim().to_owned());
            current = *trial_index.entry(id.clone()).or_insert(next);
            if current == next {
                if let Some(first) = seen.get(&id) {
                    return Err(Error::cell(
                        path,
                        row,
                        "trial",
                        t,
                        format!(
                            "trial `{}` of leg {key} is also in {} (row {}): a trial may be in one file only",
                            t.trim(),
                            first.path.display(),
                            first.row
                        ),
                    ));
                }
                seen.insert(
                    id,
                    SourceRow {
                        path: path.to_path_buf(),
                        row,
                    },
                );
                trials.push((key, Vec::with_capacity(GRID_LEN)));
            }
            prev = Some(here);
        }
        trials[current].1.push(i as u32);
    }

    for (key, rows) in &mut trials {
        let first = rows[0] as usize;
        let (foot_off_pct, resampled) = resample_trial(path, key, rows, cycle, foot_off, values)?;
        let leg = acc.entry(key.clone()).or_insert_with(|| {
            LegAcc::new(SourceRow {
                path: path.to_path_buf(),
                row: sheet_row(first),
            })
        });
        leg.trials += 1;
        leg.foot_off_sum += foot_off_pct;
        leg.foot_off.push(foot_off_pct);
        for (col, curve) in values.iter().zip(&resampled) {
            let c = col.column.expect("value columns are known columns").index();
            let (sum, count) = (&mut leg.sum[c], &mut leg.count[c]);
            let (mean, m2) = (&mut leg.run_mean[c], &mut leg.m2[c]);
            for k in 0..GRID_LEN {
                let v = curve[k];
                if v.is_finite() {
                    sum[k] += v;
                    count[k] += 1;
                    let d = v - mean[k];
                    mean[k] += d / f64::from(count[k]);
                    m2[k] += d * (v - mean[k]);
                }
            }
        }
    }
    Ok((present, has_condition))
}

/// Nulls where values are required, and NaN or infinite values anywhere.
fn check_values(path: &Path, col: &NumColumn) -> Result<()> {
    let may_be_empty = col.column.is_some_and(Column::may_be_empty);
    if let Some(valid) = &col.valid {
        if !may_be_empty {
            let i = valid.iter().position(|v| !v).unwrap_or(0);
            return Err(Error::cell(
                path,
                sheet_row(i),
                col.name,
                "",
                "empty cell: this column may never be empty",
            ));
        }
    }
    if let Some(i) = (0..col.values.len()).find(|&i| col.get(i).is_some_and(|x| !x.is_finite())) {
        return Err(Error::cell(
            path,
            sheet_row(i),
            col.name,
            &col.values[i].to_string(),
            "not a finite number",
        ));
    }
    Ok(())
}

/// When polars cannot parse the file with its numeric columns typed, find the first
/// cell that is not a number (reading everything as text).
fn diagnose(path: &Path, numeric: &[&str]) -> Option<Error> {
    let df = read_as_text(path).ok()?;
    for name in numeric {
        let col = text_column(&df, path, name).ok()?;
        for (i, v) in col.iter().enumerate() {
            if let Some(v) = v {
                if v.trim().parse::<f64>().is_err() {
                    return Some(Error::cell(path, sheet_row(i), name, v, "not a number"));
                }
            }
        }
    }
    None
}

/// Validates one trial's samples and resamples every value column onto 0..100 %.
fn resample_trial(
    path: &Path,
    key: &LegKey,
    rows: &mut [u32],
    cycle: &NumColumn,
    foot_off: &NumColumn,
    values: &[NumColumn],
) -> Result<(f64, Vec<[f64; GRID_LEN]>)> {
    let at = |i: u32| cycle.values[i as usize];
    for &r in rows.iter() {
        let x = at(r);
        if !(0.0..=100.0).contains(&x) {
            return Err(Error::cell(
                path,
                sheet_row(r as usize),
                "cycle_pct",
                &x.to_string(),
                "cycle_pct must lie in 0–100",
            ));
        }
    }
    if !rows.windows(2).all(|w| at(w[0]) <= at(w[1])) {
        rows.sort_by(|&a, &b| at(a).total_cmp(&at(b)));
    }
    if let Some(w) = rows
        .windows(2)
        .find(|w| (at(w[1]) - at(w[0])).abs() < PCT_EPS)
    {
        let (a, b) = (w[0].min(w[1]), w[0].max(w[1]));
        return Err(Error::cell(
            path,
            sheet_row(b as usize),
            "cycle_pct",
            &at(b).to_string(),
            format!(
                "duplicate sample: leg {key}, this trial already has cycle_pct {} on row {}",
                at(a),
                sheet_row(a as usize)
            ),
        ));
    }
    let (lo, hi) = (rows[0], rows[rows.len() - 1]);
    if at(lo) > PCT_EPS || at(hi) < 100.0 - PCT_EPS {
        return Err(Error::cell(
            path,
            sheet_row(lo as usize),
            "cycle_pct",
            &format!("{}–{}", at(lo), at(hi)),
            format!("the trial of leg {key} must span 0 to 100 % of the cycle"),
        ));
    }
    let fo = foot_off.values[rows[0] as usize];
    if let Some(&r) = rows
        .iter()
        .find(|&&r| (foot_off.values[r as usize] - fo).abs() > PCT_EPS)
    {
        return Err(Error::cell(
            path,
            sheet_row(r as usize),
            "foot_off_pct",
            &foot_off.values[r as usize].to_string(),
            format!(
                "foot_off_pct differs within one trial (it is {fo} on another row of the trial)"
            ),
        ));
    }
    if !(fo > 0.0 && fo < 100.0) {
        return Err(Error::cell(
            path,
            sheet_row(rows[0] as usize),
            "foot_off_pct",
            &fo.to_string(),
            "foot_off_pct must lie strictly between 0 and 100",
        ));
    }

    let on_grid = rows.len() == GRID_LEN
        && rows
            .iter()
            .enumerate()
            .all(|(k, &r)| (at(r) - k as f64).abs() < PCT_EPS);
    let resampled = values
        .iter()
        .map(|col| {
            let mut out = [f64::NAN; GRID_LEN];
            if on_grid {
                for (k, &r) in rows.iter().enumerate() {
                    out[k] = col.get(r as usize).unwrap_or(f64::NAN);
                }
            } else {
                let mut j = 0;
                for (k, o) in out.iter_mut().enumerate() {
                    let x = k as f64;
                    while j + 2 < rows.len() && at(rows[j + 1]) < x {
                        j += 1;
                    }
                    let (r0, r1) = (rows[j], rows[j + 1]);
                    let (x0, x1) = (at(r0), at(r1));
                    let (y0, y1) = (
                        col.get(r0 as usize).unwrap_or(f64::NAN),
                        col.get(r1 as usize).unwrap_or(f64::NAN),
                    );
                    *o = if (x - x0).abs() < PCT_EPS {
                        y0
                    } else if (x - x1).abs() < PCT_EPS {
                        y1
                    } else {
                        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
                    };
                }
            }
            out
        })
        .collect();
    Ok((fo, resampled))
}

//! The manifest of a lab export: a CSV with a `file` column (a C3D file or a folder
//! searched for `*.c3d`, relative to the manifest's folder) and optional `patient_id`,
//! `visit_date` and `condition` columns; a non-empty cell overrides the batch's options
//! for that row's files.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::import::{is_iso_date, ImportOptions};

use super::error::BatchError;
use super::{check_condition, collect_c3d, identity, Job};

/// The columns a manifest may have.
pub const MANIFEST_COLUMNS: [&str; 4] = ["file", "patient_id", "visit_date", "condition"];

/// The manifest's rows as import jobs: each row's file (or every `*.c3d` of its
/// folder) with the row's patient, visit and condition over `base`.
pub fn manifest_jobs(manifest: &Path, base: &ImportOptions) -> Result<Vec<Job>, BatchError> {
    let bad = |row: Option<usize>, column: Option<&str>, value: Option<&str>, reason: String| {
        BatchError::Manifest {
            path: manifest.to_owned(),
            row,
            column: column.map(str::to_owned),
            value: value.map(str::to_owned),
            reason,
        }
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(manifest)
        .map_err(|source| BatchError::ManifestOpen {
            path: manifest.to_owned(),
            source,
        })?;
    let header = reader
        .headers()
        .map_err(|source| BatchError::ManifestHeader {
            path: manifest.to_owned(),
            source,
        })?
        .clone();
    let col = |n: &str| header.iter().position(|h| h == n);
    let Some(file_col) = col("file") else {
        return Err(bad(
            None,
            None,
            None,
            format!(
                "no `file` column (the header is {:?}; expected file, and optionally patient_id, visit_date, condition)",
                gait_core::echo::clip(&format!("{:?}", header.iter().collect::<Vec<_>>()))
            ),
        ));
    };
    if let Some(unknown) = header.iter().find(|h| !MANIFEST_COLUMNS.contains(h)) {
        return Err(bad(
            None,
            Some(unknown),
            Some(unknown),
            format!(
                "unknown column `{unknown}` (expected file, patient_id, visit_date, condition)"
            ),
        ));
    }
    let (pid, date, cond) = (col("patient_id"), col("visit_date"), col("condition"));
    let dir = manifest.parent().unwrap_or(Path::new(""));
    let mut jobs = Vec::new();
    let mut seen: HashMap<PathBuf, usize> = HashMap::new();
    for (i, rec) in reader.records().enumerate() {
        let row = i + 2; // the header is row 1, as a spreadsheet counts
        let rec = rec.map_err(|source| BatchError::ManifestRow {
            path: manifest.to_owned(),
            row,
            source,
        })?;
        let cell = |c: Option<usize>| {
            c.and_then(|c| rec.get(c))
                .filter(|v| !v.is_empty())
                .map(str::to_owned)
        };
        let Some(file) = cell(Some(file_col)) else {
            return Err(bad(
                Some(row),
                Some("file"),
                Some(""),
                "empty (give a C3D file or a folder)".into(),
            ));
        };
        let path = dir.join(&file);
        if let Some(first) = seen.insert(identity(&path), row) {
            return Err(bad(
                Some(row),
                Some("file"),
                Some(&file),
                format!("{file:?} is listed already in row {first}"),
            ));
        }
        let mut o = base.clone();
        if let Some(p) = cell(pid) {
            o.patient_id = Some(p);
        }
        if let Some(d) = cell(date) {
            if !is_iso_date(&d) {
                return Err(bad(
                    Some(row),
                    Some("visit_date"),
                    Some(&d),
                    format!("{d:?} is not a date YYYY-MM-DD"),
                ));
            }
            o.visit_date = Some(d);
        }
        if let Some(c) = cell(cond) {
            check_condition(&c).map_err(|source| BatchError::ManifestCondition {
                path: manifest.to_owned(),
                row,
                source,
            })?;
            o.condition = Some(c);
        }
        let mut paths = Vec::new();
        if path.is_dir() {
            collect_c3d(&path, &mut paths)?;
            if paths.is_empty() {
                return Err(bad(
                    Some(row),
                    Some("file"),
                    Some(&file),
                    format!("the folder {file:?} holds no .c3d file"),
                ));
            }
        } else if path.is_file() {
            paths.push(path);
        } else {
            return Err(bad(
                Some(row),
                Some("file"),
                Some(&file),
                format!(
                    "{file:?} is neither a file nor a folder (looked for {})",
                    path.display()
                ),
            ));
        }
        jobs.extend(paths.into_iter().map(|path| Job {
            path,
            options: o.clone(),
        }));
    }
    if jobs.is_empty() {
        return Err(bad(None, None, None, "no rows".into()));
    }
    Ok(jobs)
}

//! C3D files from Python: `pygaitkit.C3d`, `import_c3d`, `merge_emg`.
//!
//! `read_c3d` opens a file with `gait_c3d::reader` and hands back what `gaitkit
//! c3d-info --format json` says of it (`gait_c3d::info::file_info`: labels, rates,
//! events, every parameter) as Python objects, with the samples as f64 bytes in native
//! order for NumPy: points frames × points × 3 (NaN where the residual is negative,
//! the C3D mark of an invalid sample), residuals frames × points as stored, analogs
//! samples × channels, scaled.
//!
//! `import_c3d` is `gaitkit import-c3d` (`gait_c3d::batch::BatchImport`) with the
//! tables written to memory by the library's own writers; `merge_emg` is `gaitkit legs
//! merge` (`gait_c3d::merge::merge_emg`, `write_merged`).

use std::path::{Path, PathBuf};

use gait_c3d::batch::{check_condition, parse_emg_channels, BatchError, BatchImport, Unreadable};
use gait_c3d::import::is_iso_date;
use gait_c3d::{C3dError, ImportOptions};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::arrow::ArrowTable;
use crate::c3d_tables;
use crate::errors::{chain, detached, file_only, Fail};
use crate::model::{json_to_py, py_str};

/// A C3D error as the Python exception: an input error naming the file (and the
/// table's row and column for the CSV tables the merge reads).
pub(crate) fn c3d_fail(e: &C3dError) -> Fail {
    let message = chain(e);
    match e {
        C3dError::Table {
            path, row, column, ..
        } => Fail::Input {
            message,
            file: Some(path.display().to_string()),
            row: Some(*row),
            column: column.clone(),
            value: None,
        },
        C3dError::BadParameter {
            path,
            group,
            name,
            value,
            ..
        } => Fail::Input {
            message,
            file: Some(path.display().to_string()),
            row: None,
            column: Some(format!("{group}:{name}")),
            value: Some(value.clone()),
        },
        C3dError::BadVisitDate { path, value } => Fail::Input {
            message,
            file: Some(path.display().to_string()),
            row: None,
            column: Some("TRIAL:DATE".into()),
            value: Some(value.clone()),
        },
        other => crate::errors::c3d_fail(other, other.path()),
    }
}

/// A batch import's error as the Python exception: a file, folder or manifest cell it
/// names is an `InputError` pointing there; the rest are `StudyError`s.
fn batch_fail(e: BatchError) -> Fail {
    let message = chain(&e);
    match e {
        BatchError::Read(inner) => c3d_fail(&inner),
        BatchError::Dir { path, .. }
        | BatchError::ManifestOpen { path, .. }
        | BatchError::ManifestHeader { path, .. } => file_only(message, &path),
        BatchError::ManifestRow { path, row, .. } => Fail::Input {
            message,
            file: Some(path.display().to_string()),
            row: Some(row),
            column: None,
            value: None,
        },
        BatchError::ManifestCondition { path, row, source } => Fail::Input {
            message,
            file: Some(path.display().to_string()),
            row: Some(row),
            column: Some("condition".into()),
            value: Some(source.value),
        },
        BatchError::Manifest {
            path,
            row,
            column,
            value,
            ..
        } => Fail::Input {
            message,
            file: Some(path.display().to_string()),
            row,
            column,
            value,
        },
        _ => Fail::study(message),
    }
}

fn f64s_bytes(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_ne_bytes()).collect()
}

fn internal(e: impl std::fmt::Display) -> Fail {
    Fail::study(format!("internal: {e}"))
}

/// A 32-bit float of the header as the decimal it prints (`0.1`, not
/// `0.10000000149011612`), as the CLI's JSON gives the parameters.
fn decimal(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

/// An opened C3D file: `(info, header, points, residuals, frames, point_count,
/// analogs, samples, channels, analog_units)`. `info` is `c3d-info --format json`'s
/// entry as its text: the parameters' 32-bit floats print as the shortest decimal
/// that reads back as the stored value (`0.1`), and Python's `json` reads that text
/// exactly as a user reading the CLI's output would.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn read_c3d<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(
    String,
    Bound<'py, PyAny>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    usize,
    usize,
    Bound<'py, PyBytes>,
    usize,
    usize,
    Vec<String>,
)> {
    let r = detached(py, move || {
        let file = gait_c3d::reader::read_path(&path).map_err(|e| c3d_fail(&e))?;
        let info =
            serde_json::to_string(&gait_c3d::info::file_info(&path, &file)).map_err(internal)?;
        let h = &file.header;
        let header = serde_json::json!({
            "parameter_block": h.parameter_block,
            "points": h.points,
            "analog_per_frame": h.analog_per_frame,
            "first_frame": h.first_frame,
            "last_frame": h.last_frame,
            "max_gap": h.max_gap,
            "scale": decimal(h.scale),
            "data_block": h.data_block,
            "analog_samples_per_frame": h.analog_samples_per_frame,
            "frame_rate": decimal(h.frame_rate),
            "events": h.events.iter().map(|e| serde_json::json!({
                "label": e.label, "time_s": decimal(e.time_s), "display": e.display,
            })).collect::<Vec<_>>(),
        });
        let (frames, n) = (file.points.frames, file.points.count);
        let mut points = Vec::with_capacity(frames * n * 3);
        let mut residuals = Vec::with_capacity(frames * n);
        for f in 0..frames {
            for i in 0..n {
                points.extend(file.points.get(f, i).unwrap_or([f64::NAN; 3]));
                residuals.push(file.points.residual(f, i));
            }
        }
        let (samples, channels) = (file.analogs.samples(), file.analogs.count);
        let mut analogs = Vec::with_capacity(samples * channels);
        for s in 0..samples {
            for c in 0..channels {
                analogs.push(file.analogs.get(s, c).unwrap_or(f64::NAN));
            }
        }
        let units = file.analogs.units.clone();
        Ok((
            info,
            header,
            f64s_bytes(&points),
            f64s_bytes(&residuals),
            frames,
            n,
            f64s_bytes(&analogs),
            samples,
            channels,
            units,
        ))
    })?;
    let (info, header, points, residuals, frames, n, analogs, samples, channels, units) = r;
    Ok((
        info,
        json_to_py(py, &header)?,
        PyBytes::new(py, &points),
        PyBytes::new(py, &residuals),
        frames,
        n,
        PyBytes::new(py, &analogs),
        samples,
        channels,
        units,
    ))
}

/// What `import_c3d` is given, as `gaitkit import-c3d`'s flags.
struct ImportRequest {
    inputs: Vec<PathBuf>,
    manifest: Option<PathBuf>,
    patient: Option<String>,
    visit_date: Option<String>,
    condition: Option<String>,
    emg_gastrocnemius: Option<String>,
    subject: Option<String>,
    model: Option<String>,
    strict: bool,
}

impl ImportRequest {
    /// The batch import, its arguments checked as the CLI checks its flags.
    fn batch(self) -> Result<BatchImport, Fail> {
        if let Some(d) = &self.visit_date {
            if !is_iso_date(d) {
                return Err(Fail::keyword(
                    "visit_date",
                    format!("visit_date={}: expected a date YYYY-MM-DD", py_str(d)),
                ));
            }
        }
        if let Some(p) = &self.patient {
            if p.trim().is_empty() {
                return Err(Fail::keyword("patient", "patient='': empty id"));
            }
        }
        if let Some(c) = &self.condition {
            check_condition(c)
                .map_err(|e| Fail::keyword("condition", format!("condition={}: {e}", py_str(c))))?;
        }
        let emg_channels = match &self.emg_gastrocnemius {
            Some(spec) => parse_emg_channels(spec).map_err(|e| {
                Fail::keyword(
                    "emg_gastrocnemius",
                    format!("emg_gastrocnemius={}: {e}", py_str(spec)),
                )
            })?,
            None => Vec::new(),
        };
        if self.inputs.is_empty() && self.manifest.is_none() {
            return Err(Fail::study(
                "import_c3d: give C3D files, folders or a manifest",
            ));
        }
        Ok(BatchImport {
            inputs: self.inputs,
            manifest: self.manifest,
            options: ImportOptions {
                patient_id: self.patient,
                visit_date: self.visit_date,
                condition: self.condition,
                emg_channels,
                labels: gait_c3d::labels::LabelChoice {
                    subject: self.subject,
                    model: self.model,
                },
                ..Default::default()
            },
            unreadable: if self.strict {
                Unreadable::Stop
            } else {
                Unreadable::List
            },
        })
    }
}

/// Imports C3D files (directories searched for `*.c3d`, or a manifest) as `gaitkit
/// import-c3d` does: a dict of the tables as CSV bytes (`kinematics`,
/// `spatiotemporal`, and `emg` with `emg_gastrocnemius`), `rejected` (file, error) of
/// the files not read (with `strict=False`), and `files`: what the CLI's JSON report
/// says of each file read.
#[pyfunction]
#[pyo3(signature = (inputs, manifest, patient, visit_date, condition, emg_gastrocnemius, subject, model, strict))]
#[allow(clippy::too_many_arguments)]
fn import_c3d<'py>(
    py: Python<'py>,
    inputs: Vec<PathBuf>,
    manifest: Option<PathBuf>,
    patient: Option<String>,
    visit_date: Option<String>,
    condition: Option<String>,
    emg_gastrocnemius: Option<String>,
    subject: Option<String>,
    model: Option<String>,
    strict: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let with_emg = emg_gastrocnemius.is_some();
    let request = ImportRequest {
        inputs,
        manifest,
        patient,
        visit_date,
        condition,
        emg_gastrocnemius,
        subject,
        model,
        strict,
    };
    let (kinematics, spatiotemporal, emg, rejected, files, tables) = detached(py, move || {
        let batch = request.batch()?.import().map_err(batch_fail)?;
        crate::errors::stop_requested()?;
        let table_fail =
            |e: C3dError| Fail::study(format!("internal: writing a table: {}", chain(&e)));
        let mut kinematics = Vec::new();
        batch
            .write_kinematics(&mut kinematics, Path::new("<kinematics>"))
            .map_err(table_fail)?;
        let mut spatiotemporal = Vec::new();
        batch
            .write_spatiotemporal(&mut spatiotemporal, Path::new("<spatiotemporal>"))
            .map_err(table_fail)?;
        let emg = if with_emg {
            let mut b = Vec::new();
            batch
                .write_emg(&mut b, Path::new("<emg>"))
                .map_err(table_fail)?;
            Some(b)
        } else {
            None
        };
        let rejected: Vec<(String, String)> = batch
            .rejected
            .iter()
            .map(|r| (r.file.display().to_string(), r.error.clone()))
            .collect();
        let outputs = gait_c3d::batch::Outputs {
            kinematics: PathBuf::from("<kinematics>"),
            emg: None,
            spatiotemporal: None,
            legs: None,
        };
        crate::errors::stop_requested()?;
        let files = serde_json::to_value(batch.report(&outputs).files).map_err(internal)?;
        // Typed by column name, text kept as text (`crate::c3d_tables`).
        let tables = (
            c3d_tables::typed("kinematics", &kinematics, false)?,
            c3d_tables::typed("spatiotemporal", &spatiotemporal, false)?,
            emg.as_deref()
                .map(|b| c3d_tables::typed("emg", b, false))
                .transpose()?,
        );
        Ok((kinematics, spatiotemporal, emg, rejected, files, tables))
    })?;
    let (k_table, st_table, emg_table) = tables;
    let d = PyDict::new(py);
    d.set_item("kinematics", PyBytes::new(py, &kinematics))?;
    d.set_item("spatiotemporal", PyBytes::new(py, &spatiotemporal))?;
    d.set_item("emg", emg.map(|b| PyBytes::new(py, &b)))?;
    d.set_item("kinematics_table", ArrowTable::new(k_table))?;
    d.set_item("spatiotemporal_table", ArrowTable::new(st_table))?;
    d.set_item("emg_table", emg_table.map(ArrowTable::new))?;
    d.set_item("rejected", rejected)?;
    d.set_item("files", json_to_py(py, &files)?)?;
    Ok(d)
}

/// Merges the EMG fragment (`import_c3d(..., emg_gastrocnemius=...)`'s `emg`, or
/// the file of `import-c3d --emg-out`) into the legs table, as `gaitkit legs merge`:
/// `(legs, account)` — the merged legs table as the CSV bytes the CLI writes, and
/// what the merge did to each leg (the CLI's JSON).
#[pyfunction]
fn merge_emg<'py>(
    py: Python<'py>,
    legs: PathBuf,
    emg: PathBuf,
) -> PyResult<(Bound<'py, PyBytes>, Bound<'py, PyAny>, ArrowTable)> {
    let (csv, account, table) = detached(py, move || {
        let merged = gait_c3d::merge::merge_emg(&legs, &emg).map_err(|e| c3d_fail(&e))?;
        let mut csv = Vec::new();
        gait_c3d::merge::write_merged(&mut csv, &merged, Path::new("<merged legs>"))
            .map_err(|e| Fail::study(format!("internal: writing the table: {}", chain(&e))))?;
        let account = serde_json::to_value(&merged.legs).map_err(internal)?;
        let table = c3d_tables::typed("merged legs", &csv, true)?;
        Ok((csv, account, table))
    })?;
    Ok((
        PyBytes::new(py, &csv),
        json_to_py(py, &account)?,
        ArrowTable::new(table),
    ))
}

/// Registers the C3D functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(import_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(merge_emg, m)?)?;
    Ok(())
}

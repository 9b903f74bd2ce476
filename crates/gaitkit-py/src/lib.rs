//! `pygaitkit._native`: the gaitkit libraries for the Python package `pygaitkit`.
//!
//! Thin on purpose: every function resolves its inputs the way the CLI does, calls
//! `gait-study`, `gaitstats`, `triceps-sim` or `gait-c3d`, and hands back the report
//! as the CLI's JSON (the same serde types) together with the report's tables (the
//! `gait_study::Table` model every output renders), as one JSON text. The Python half
//! (`python/pygaitkit`) turns those into dicts and polars DataFrames, and DataFrames
//! given as input into CSV files the libraries read.
//!
//! Long work runs with the GIL released; the model runs one at a time between checks
//! for Ctrl-C (`KeyboardInterrupt`).

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use gait_c3d::batch::{BatchError, BatchImport, Unreadable};
use gait_c3d::ImportOptions;
use gait_study::{tables, Table};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde::Serialize;
use triceps_sim::simulate::{
    self as sim, MuscleChoice, Override, SimulateError, SimulationObserver, SimulationSetup,
};
use triceps_sim::{Frame, RunResult};

mod arrow;
mod cohort;
mod cohort_results;
mod errors;

use errors::{c3d_fail, chain, detached, file_only, model_fail, Fail};

/// The JSON handed to Python: the CLI's report and the tables of its text/CSV output.
#[derive(Serialize)]
struct Out<'a, R: Serialize> {
    report: &'a R,
    tables: &'a [Table],
}

fn out_json<R: Serialize>(report: &R, tables: &[Table]) -> Result<String, Fail> {
    serde_json::to_string(&Out { report, tables })
        .map_err(|e| Fail::Study(format!("internal: serialising the report: {e}")))
}

/// A simulation's error as the Python exception says it: the cause of a parameter,
/// posture or model error without the command line's flag names.
fn simulate_fail(e: SimulateError) -> Fail {
    match e {
        SimulateError::Parameter { source, .. } | SimulateError::Model { source } => {
            model_fail(&source)
        }
        SimulateError::Postures { path, source } => match source.as_ref() {
            triceps_sim::PostureError::Io { .. } => file_only(chain(&source), &path),
            _ => model_fail(&source),
        },
        SimulateError::BuiltinPostures { source } | SimulateError::PostureSet { source, .. } => {
            model_fail(&source)
        }
        SimulateError::UnknownPosture {
            name,
            set,
            available,
            ..
        } => Fail::Model(format!(
            "posture `{name}`: no such posture in set `{set}` (available: {}, or all)",
            available.join(", ")
        )),
        other => model_fail(&other),
    }
}

/// Checks for Ctrl-C after each run, taking the GIL back for the check.
struct Interrupts(Option<PyErr>);

impl SimulationObserver for Interrupts {
    fn run_finished(&mut self, _run: &RunResult, _frames: &[Frame]) -> ControlFlow<()> {
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.0 = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// Runs the model: `{"report": <gaitkit simulate --format json>, "tables": [...]}`.
/// The runs go with the GIL released; Ctrl-C between runs stops them.
#[pyfunction]
#[pyo3(signature = (posture_set, muscle, posture, side, set, postures))]
fn simulate(
    py: Python<'_>,
    posture_set: String,
    muscle: String,
    posture: String,
    side: String,
    set: Vec<(String, String)>,
    postures: Option<PathBuf>,
) -> PyResult<String> {
    let fail = |e: SimulateError| simulate_fail(e).into_py(py);
    let setup = SimulationSetup {
        posture_set,
        posture,
        muscles: MuscleChoice::parse(&muscle).map_err(fail)?,
        side: sim::parse_side(&side).map_err(fail)?,
        overrides: set.iter().map(|(n, v)| Override::new(n, v)).collect(),
        postures,
    };
    let mut interrupts = Interrupts(None);
    let result = py.detach(|| sim::simulate(&setup, &mut interrupts));
    if let Some(e) = interrupts.0 {
        return Err(e);
    }
    py.check_signals()?;
    let sim = result.map_err(fail)?;
    let mut t = vec![
        tables::model_table(&sim.runs),
        tables::runs_table(&sim.runs),
    ];
    if let Some(c) = &sim.claims {
        t.push(tables::claims_table(c));
    }
    out_json(&sim, &t).map_err(|f| f.into_py(py))
}

/// An opened C3D file: `(info, header, points, frames, point_count, analogs,
/// samples, channels)` — `info` the JSON of `gaitkit c3d-info --format json` for the
/// file, `header` the JSON of every header field, the arrays as f64 bytes in native
/// order (points frames × points × 3, NaN where missing; analogs samples × channels).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn read_c3d<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(
    String,
    String,
    Bound<'py, PyBytes>,
    usize,
    usize,
    Bound<'py, PyBytes>,
    usize,
    usize,
)> {
    let r = detached(py, move || {
        let file = gait_c3d::reader::read_path(&path).map_err(|e| c3d_fail(&e, &path))?;
        let internal = |e: serde_json::Error| Fail::Study(format!("internal: {e}"));
        let info =
            serde_json::to_string(&gait_c3d::info::file_info(&path, &file)).map_err(internal)?;
        let h = &file.header;
        let header = serde_json::to_string(&serde_json::json!({
            "parameter_block": h.parameter_block,
            "points": h.points,
            "analog_per_frame": h.analog_per_frame,
            "first_frame": h.first_frame,
            "last_frame": h.last_frame,
            "max_gap": h.max_gap,
            "scale": h.scale,
            "data_block": h.data_block,
            "analog_samples_per_frame": h.analog_samples_per_frame,
            "frame_rate": h.frame_rate,
            "events": h.events.iter().map(|e| serde_json::json!({
                "label": e.label, "time_s": e.time_s, "display": e.display,
            })).collect::<Vec<_>>(),
        }))
        .map_err(internal)?;
        let (frames, n) = (file.points.frames, file.points.count);
        let mut points = Vec::with_capacity(frames * n * 3);
        for f in 0..frames {
            for i in 0..n {
                points.extend(file.points.get(f, i).unwrap_or([f64::NAN; 3]));
            }
        }
        let (samples, channels) = (file.analogs.samples(), file.analogs.count);
        let mut analogs = Vec::with_capacity(samples * channels);
        for s in 0..samples {
            for c in 0..channels {
                analogs.push(file.analogs.get(s, c).unwrap_or(f64::NAN));
            }
        }
        Ok((info, header, points, frames, n, analogs, samples, channels))
    })?;
    let (info, header, points, frames, n, analogs, samples, channels) = r;
    Ok((
        info,
        header,
        PyBytes::new(py, &f64s_bytes(&points)),
        frames,
        n,
        PyBytes::new(py, &f64s_bytes(&analogs)),
        samples,
        channels,
    ))
}

fn f64s_bytes(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_ne_bytes()).collect()
}

/// A batch import's error as the Python exception: a file, folder or manifest cell it
/// names is an `InputError` pointing there; the rest are `StudyError`s.
fn batch_fail(e: BatchError) -> Fail {
    let message = chain(&e);
    match e {
        BatchError::Read(inner) => c3d_fail(&inner, inner.path()),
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
        _ => Fail::Study(message),
    }
}

/// Imports C3D files (and directories searched for `*.c3d`) into the kinematics table,
/// as CSV (`gaitkit import-c3d --strict --out`): the same batch import, so the same
/// rules; the first file that cannot be read raises.
#[pyfunction]
#[pyo3(signature = (inputs, patient, visit_date))]
fn import_c3d<'py>(
    py: Python<'py>,
    inputs: Vec<PathBuf>,
    patient: Option<String>,
    visit_date: Option<String>,
) -> PyResult<Bound<'py, PyBytes>> {
    let csv = detached(py, move || {
        if let Some(d) = &visit_date {
            if !gait_c3d::import::is_iso_date(d) {
                return Err(Fail::Study(format!(
                    "visit_date {d:?}: expected a date YYYY-MM-DD"
                )));
            }
        }
        let request = BatchImport {
            inputs,
            manifest: None,
            options: ImportOptions {
                patient_id: patient,
                visit_date,
                ..Default::default()
            },
            unreadable: Unreadable::Stop,
        };
        let batch = request.import().map_err(batch_fail)?;
        let mut buf = Vec::new();
        batch
            .write_kinematics(&mut buf, Path::new("<memory>"))
            .map_err(|e| Fail::Study(format!("internal: writing the table: {}", chain(&e))))?;
        Ok(buf)
    })?;
    Ok(PyBytes::new(py, &csv))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<cohort::PyStudy>()?;
    m.add_class::<cohort::Cohort>()?;
    m.add_class::<cohort_results::Report>()?;
    m.add_class::<arrow::ArrowTable>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(read_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(import_c3d, m)?)?;
    Ok(())
}

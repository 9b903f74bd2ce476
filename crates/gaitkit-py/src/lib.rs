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
use gait_c3d::{C3dError, ImportOptions};
use gait_study::{
    input, tables, AnalysisOverrides, ClinicalData, CurvesOptions, CurvesOptionsError, DataNote,
    Naming, Study, Table,
};
use gaitstats::analysis;
use gaitstats::Criteria;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde::Serialize;
use triceps_sim::simulate::{
    self as sim, MuscleChoice, Override, SimulateError, SimulationObserver, SimulationSetup,
};
use triceps_sim::{Frame, RunResult};

create_exception!(
    _native,
    GaitkitError,
    PyException,
    "Base class of every gaitkit error."
);
create_exception!(
    _native,
    InputError,
    GaitkitError,
    "An input file (or DataFrame) that cannot be used: `.file`, `.row` (as a spreadsheet numbers it: header = 1), `.column`, `.value` say where (None when not known)."
);
create_exception!(
    _native,
    StudyError,
    GaitkitError,
    "A study, criteria, window or analysis setting that is not valid."
);
create_exception!(
    _native,
    ModelError,
    GaitkitError,
    "A model parameter, posture or simulation that fails."
);

/// An error before it becomes a Python exception.
enum Fail {
    Input {
        message: String,
        file: Option<String>,
        row: Option<usize>,
        column: Option<String>,
        value: Option<String>,
    },
    Study(String),
    Model(String),
}

/// The message and its causes, as the CLI prints them (`a: b: c`).
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        let m = x.to_string();
        if !s.contains(&m) {
            s.push_str(": ");
            s.push_str(&m);
        }
        src = x.source();
    }
    s
}

fn file_only(message: String, file: &Path) -> Fail {
    Fail::Input {
        message,
        file: Some(file.display().to_string()),
        row: None,
        column: None,
        value: None,
    }
}

impl From<gaitstats::Error> for Fail {
    fn from(e: gaitstats::Error) -> Self {
        let message = chain(&e);
        match e {
            gaitstats::Error::Input {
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
            gaitstats::Error::Io { path, .. } => file_only(message, &path),
            _ => Fail::Study(message),
        }
    }
}

impl From<gait_study::StudyError> for Fail {
    fn from(e: gait_study::StudyError) -> Self {
        match e {
            gait_study::StudyError::Input(inner) => inner.into(),
            gait_study::StudyError::Io { ref path, .. } => file_only(chain(&e), path),
            other => Fail::Study(chain(&other)),
        }
    }
}

impl From<analysis::AnalysisError> for Fail {
    fn from(e: analysis::AnalysisError) -> Self {
        Fail::Study(chain(&e))
    }
}

impl From<CurvesOptionsError> for Fail {
    fn from(e: CurvesOptionsError) -> Self {
        match e {
            CurvesOptionsError::Study(inner) => inner.into(),
            other => Fail::Study(chain(&other)),
        }
    }
}

fn model_fail(e: &dyn std::error::Error) -> Fail {
    Fail::Model(chain(e))
}

fn c3d_fail(e: &C3dError, file: &Path) -> Fail {
    file_only(chain(e), file)
}

impl Fail {
    fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Fail::Input {
                message,
                file,
                row,
                column,
                value,
            } => {
                let err = InputError::new_err(message);
                let v = err.value(py);
                // Setting attributes on a fresh exception instance cannot fail.
                let _ = v.setattr("file", file);
                let _ = v.setattr("row", row);
                let _ = v.setattr("column", column);
                let _ = v.setattr("value", value);
                err
            }
            Fail::Study(m) => StudyError::new_err(m),
            Fail::Model(m) => ModelError::new_err(m),
        }
    }
}

/// Runs `work` with the GIL released, then raises a pending Ctrl-C.
fn detached<T: Send>(py: Python<'_>, work: impl Send + FnOnce() -> Result<T, Fail>) -> PyResult<T> {
    let out = py.detach(work);
    py.check_signals()?;
    out.map_err(|f| f.into_py(py))
}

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

/// The study's inputs, as the CLI's `--study`, `--legs`, `--kinematics` and criteria.
struct Inputs {
    study: Option<PathBuf>,
    legs: Option<PathBuf>,
    kinematics: Vec<String>,
    /// Criteria overrides: sections of a criteria file as JSON (`{"botox": {"months":
    /// 3}}`), over the study's criteria; with `preset`, over that preset.
    criteria: Option<String>,
}

/// `base` with the criteria-file sections of `over` (JSON) on top
/// (`gait_study::input::criteria_with_sections`).
fn criteria_over(base: &Criteria, over: &str) -> Result<Criteria, Fail> {
    let sections: toml::Table = serde_json::from_str(over).map_err(|e| {
        Fail::Study(format!(
            "criteria: {e} (give sections of a criteria file, e.g. botox={{\"months\": 3}})"
        ))
    })?;
    Ok(input::criteria_with_sections(base, sections)?)
}

impl Inputs {
    fn study(&self) -> Result<Study, Fail> {
        let mut study = match &self.study {
            Some(p) => Study::from_toml(p)?,
            None => Study::brunner2008(),
        };
        if let Some(over) = &self.criteria {
            let c = criteria_over(study.criteria(), over)?;
            study.set_criteria(c);
        }
        Ok(study)
    }

    fn load_with(&self, study: Study) -> Result<(Study, ClinicalData, DataNote), Fail> {
        let files = input::data_files(
            &study,
            self.legs.as_deref(),
            &self.kinematics,
            &input::Fallback::StudyOnly,
        )
        .map_err(|e| Fail::Study(e.to_string()))?;
        let (legs, kinematics) = (files.legs, files.kinematics);
        if kinematics.is_empty() {
            return Err(Fail::Study("give the kinematics with the legs".into()));
        }
        let clinic = ClinicalData::load(&study, &legs, &kinematics)?;
        let data = DataNote {
            legs: legs.display().to_string(),
            kinematics,
            synthetic_sample: false,
            study: study.name().to_owned(),
            study_file: study.path().map(|p| p.display().to_string()),
        };
        Ok((study, clinic, data))
    }

    fn load(&self) -> Result<(Study, ClinicalData, DataNote), Fail> {
        let study = self.study()?;
        self.load_with(study)
    }
}

/// The cohort: `{"report": <gaitkit cohort --format json>, "tables": [...]}`.
#[pyfunction]
#[pyo3(signature = (study, legs, kinematics, criteria))]
fn cohort(
    py: Python<'_>,
    study: Option<PathBuf>,
    legs: Option<PathBuf>,
    kinematics: Vec<String>,
    criteria: Option<String>,
) -> PyResult<String> {
    let inputs = Inputs {
        study,
        legs,
        kinematics,
        criteria,
    };
    detached(py, move || {
        let (_, clinic, _) = inputs.load()?;
        let report = clinic.cohort.report();
        out_json(report, &tables::cohort_tables(report))
    })
}

/// The per-leg parameters as CSV (`gaitkit params --out -`), with extra windows
/// `NAME=START:END`.
#[pyfunction]
#[pyo3(signature = (study, legs, kinematics, criteria, windows))]
fn params<'py>(
    py: Python<'py>,
    study: Option<PathBuf>,
    legs: Option<PathBuf>,
    kinematics: Vec<String>,
    criteria: Option<String>,
    windows: Vec<String>,
) -> PyResult<Bound<'py, PyBytes>> {
    let inputs = Inputs {
        study,
        legs,
        kinematics,
        criteria,
    };
    let csv = detached(py, move || {
        let (study, clinic, _) = inputs.load()?;
        let all = input::with_windows(&gait_study::params::windows(&study), &windows).map_err(
            |e| match e {
                input::WindowSpecError::Parse { source, .. } => Fail::from(*source),
                e => Fail::Study(format!("window {e}")),
            },
        )?;
        // The shipped normative set at free speed, as the CLI's `params` default.
        let set = gaitstats::normative::NormativeTable::schwartz2008()
            .and_then(|t| t.at_speed(gaitstats::normative::DEFAULT_SPEED))
            .map_err(|e| Fail::Study(format!("the shipped normative table: {e}")))?;
        let table =
            gait_study::params::table(&clinic, &all, &set).map_err(|e| Fail::Study(chain(&e)))?;
        let mut buf = Vec::new();
        gait_study::params::write_csv(&table, &mut buf)
            .map_err(|e| Fail::Study(format!("internal: writing the CSV: {e}")))?;
        Ok(buf)
    })?;
    Ok(PyBytes::new(py, &csv))
}

/// The study's analysis: `{"report": <gaitkit analyze --format json>, "tables": [...]}`.
#[pyfunction]
#[pyo3(signature = (study, legs, kinematics, criteria, options))]
fn analyze(
    py: Python<'_>,
    study: Option<PathBuf>,
    legs: Option<PathBuf>,
    kinematics: Vec<String>,
    criteria: Option<String>,
    options: String,
) -> PyResult<String> {
    let inputs = Inputs {
        study,
        legs,
        kinematics,
        criteria,
    };
    detached(py, move || {
        // The CLI's analyze flags as keyword arguments, applied by the same function.
        let overrides: AnalysisOverrides = serde_json::from_str(&options)
            .map_err(|e| Fail::Study(format!("analyze settings: {e}")))?;
        let mut study = inputs.study()?;
        let config = overrides.apply(&study, Naming::Keywords)?;
        *study.analysis_config_mut() = config;
        let (study, clinic, _) = inputs.load_with(study)?;
        let report = clinic.analyze(&study)?;
        let mut t = tables::cohort_tables(&report.cohort);
        t.extend(tables::analysis_tables(&report));
        out_json(&report, &t)
    })
}

/// The pointwise curves: `{"report": <gaitkit curves --format json>, "tables": [...]}`;
/// `options` is JSON of `gaitkit curves`' flags (`gait_study::CurvesOptions`: variables,
/// groups, condition, alpha, welch, unit, method, one_tailed, regress_on, permutations,
/// seed), turned into the comparison by the same function as the CLI's.
#[pyfunction]
#[pyo3(signature = (study, legs, kinematics, criteria, options))]
fn curves(
    py: Python<'_>,
    study: Option<PathBuf>,
    legs: Option<PathBuf>,
    kinematics: Vec<String>,
    criteria: Option<String>,
    options: String,
) -> PyResult<String> {
    let inputs = Inputs {
        study,
        legs,
        kinematics,
        criteria,
    };
    detached(py, move || {
        let o: CurvesOptions = serde_json::from_str(&options)
            .map_err(|e| Fail::Study(format!("curves options: {e}")))?;
        let (study, clinic, _) = inputs.load()?;
        let config = o.config(&study, Naming::Keywords)?;
        let report = clinic.curves(&config)?;
        out_json(&report, &tables::curves_tables(&report))
    })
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

/// The model beside the clinic: `{"report": <gaitkit summary --format json>,
/// "tables": [...]}`. The model sweep runs on every core, one muscle at a time, with
/// the GIL released and a Ctrl-C check between muscles.
#[pyfunction]
#[pyo3(signature = (study, legs, kinematics, criteria, posture_set, set, postures))]
#[allow(clippy::too_many_arguments)]
fn summary(
    py: Python<'_>,
    study: Option<PathBuf>,
    legs: Option<PathBuf>,
    kinematics: Vec<String>,
    criteria: Option<String>,
    posture_set: String,
    set: Vec<(String, String)>,
    postures: Option<PathBuf>,
) -> PyResult<String> {
    let inputs = Inputs {
        study,
        legs,
        kinematics,
        criteria,
    };
    let overrides: Vec<Override> = set.iter().map(|(n, v)| Override::new(n, v)).collect();
    let (params, library) = sim::model_inputs(&overrides, postures.as_deref())
        .map_err(|e| simulate_fail(e).into_py(py))?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // Ctrl-C is looked for between the muscle conditions' sweeps, with the GIL taken
    // back for the check; the KeyboardInterrupt it raises is the one handed back.
    let mut interrupt = None;
    let out = py.detach(|| {
        let (study, clinic, data) = inputs.load()?;
        let model = gait_study::summary::ModelInputs {
            parameters: params,
            postures: &library,
            posture_set: &posture_set,
            threads,
        };
        let report = gait_study::summary::run_until(&study, &clinic, data, &model, || {
            Python::attach(|py| py.check_signals().map_err(|e| interrupt = Some(e)).is_ok())
        })
        .map_err(summary_fail)?;
        out_json(&report, &tables::summary_tables(&report))
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    py.check_signals()?;
    out.map_err(|f| f.into_py(py))
}

fn summary_fail(e: gait_study::summary::SummaryError) -> Fail {
    use gait_study::summary::SummaryError as E;
    match e {
        E::Study(inner) => (*inner).into(),
        E::Model(inner) => model_fail(&*inner),
        E::Sweep(inner) => model_fail(&*inner),
        other => model_fail(&other),
    }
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
    let py = m.py();
    m.add("GaitkitError", py.get_type::<GaitkitError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("StudyError", py.get_type::<StudyError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add_function(wrap_pyfunction!(cohort, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(curves, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(summary, m)?)?;
    m.add_function(wrap_pyfunction!(read_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(import_c3d, m)?)?;
    Ok(())
}

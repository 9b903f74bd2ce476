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

use std::path::{Path, PathBuf};

use gait_study::{
    input, tables, AnalysisOverrides, ClinicalData, CurvesOptions, CurvesOptionsError, DataNote,
    Naming, Study, Table,
};
use gaitstats::analysis;
use gaitstats::Criteria;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde::Serialize;
use triceps_sim::simulate::{self as sim, Override};

mod c3d;
mod errors;
mod model;

use errors::{InputError, ModelError, StudyError};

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
        .map_err(|e| model_fail(&e).into_py(py))?;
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

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(cohort, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(curves, m)?)?;
    m.add_function(wrap_pyfunction!(summary, m)?)?;
    // Model, C3D and pages (src/model.rs, c3d.rs, pages.rs).
    model::register(m)?;
    c3d::register(m)?;
    Ok(())
}

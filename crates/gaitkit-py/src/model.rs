//! The triceps-surae model from Python: `pygaitkit.Model`.
//!
//! A `Model` holds the parameter overrides (`NAME=VALUE`, as `--set` takes them),
//! checked once when it is made, and the posture file. `simulate` runs the model as
//! `gaitkit simulate` does (`triceps_sim::simulate::simulate`); `sensitivity` runs
//! the study of `gaitkit sensitivity` (`triceps_sim::sensitivity::run`), and its
//! slices and their merge (`--shard K/M`, `sensitivity merge`) are what the cluster
//! runs (python/pygaitkit/cluster.py).
//!
//! The sensitivity report crosses to Python as the CLI's JSON text, byte for byte what
//! `gaitkit sensitivity --format json` prints (the report's output contract), and a
//! slice as the slice file's text: both are what a user compares and stores, and the
//! slice is what travels between the cluster's processes.
//!
//! Every run goes with the GIL released. Ctrl-C stops a simulation between two runs
//! and a sensitivity study between two of its slices: the local study runs as slices
//! of about [`SAMPLES_PER_SLICE`] samples per thread, merged by the library's merge,
//! which gives the unsliced report number for number.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use triceps_sim::angles::Angles;
use triceps_sim::sensitivity::{self as sens, Design, Outcome, SensitivityError, StudyOptions};
use triceps_sim::simulate::{self as sim, MuscleChoice, Override, SimulateError, SimulationSetup};
use triceps_sim::RunResult;

use crate::errors::{chain, file_only, model_fail, Fail};

/// `value` (f64 numbers) as Python objects, as the CLI's JSON gives it (a NaN is
/// None).
pub(crate) fn json_to_py<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(value)
        .map_err(|e| Fail::study(format!("internal: serialising: {e}")).into_py(py))?;
    pythonize::pythonize(py, &value).map_err(PyErr::from)
}

/// `s` as Python's `repr` writes a string (`'May 1st'`), for messages that show a
/// keyword argument as it was given.
pub(crate) fn py_str(s: &str) -> String {
    format!("'{}'", s.replace('\\', "\\\\").replace('\'', "\\'"))
}

/// Samples per worker thread in each slice of a local sensitivity study: Ctrl-C is
/// looked for between slices, and each slice repeats the runs at the defaults (one
/// sweep per posture set), so a slice holds many samples.
pub(crate) const SAMPLES_PER_SLICE: usize = 8;

/// A simulation's error as the Python exception says it: the cause of a parameter,
/// posture or model error without the command line's flag names.
fn simulate_fail(e: SimulateError) -> Fail {
    match e {
        SimulateError::Parameter { assignment, source } => {
            if let triceps_sim::error::ModelError::UnknownParameter { name, known } = &source {
                return Fail::Keyword(format!(
                    "Model() got an unexpected keyword argument '{name}' (the model's parameters: {known})"
                ));
            }
            Fail::Model(format!("Model({assignment}): {}", chain(&source)))
        }
        SimulateError::Model { source } => model_fail(&source),
        SimulateError::Postures { path, source } => match source.as_ref() {
            triceps_sim::PostureError::Io { .. } => file_only(chain(&*source), &path),
            _ => Fail::Model(format!("postures={}: {}", path.display(), chain(&*source))),
        },
        SimulateError::BuiltinPostures { source } => model_fail(&*source),
        SimulateError::PostureSet { name, source } => Fail::Model(format!(
            "posture_set={}: {}",
            py_str(&name),
            chain(&*source)
        )),
        SimulateError::UnknownPosture {
            name,
            set,
            available,
            ..
        } => Fail::Model(format!(
            "posture={}: no such posture in set `{set}` (available: {}, or all)",
            py_str(&name),
            available.join(", ")
        )),
        SimulateError::UnknownMuscle { name } => Fail::Model(format!(
            "muscle={}: expected soleus, gastrocnemius, both or all",
            py_str(&name)
        )),
        SimulateError::UnknownSide { name } => {
            Fail::Model(format!("side={}: expected R or L", py_str(&name)))
        }
        other => model_fail(&other),
    }
}

/// A sensitivity study's error: a ranges or posture file that cannot be read is an
/// input error naming it; the rest are the model's.
fn sensitivity_fail(e: SensitivityError) -> Fail {
    match e {
        SensitivityError::Setup(inner) => simulate_fail(*inner),
        SensitivityError::ReadRanges { ref path, .. }
        | SensitivityError::ReadPostures { ref path, .. } => file_only(chain(&e), path),
        SensitivityError::NoSamples => Fail::Model("samples=0: need at least one sample".into()),
        SensitivityError::NoThreads => Fail::Model("threads=0: need at least one thread".into()),
        other => model_fail(&other),
    }
}

/// The runs as columns, one row per run: posture set, posture, muscle, side,
/// recoiled, stop reason, recoil time (s), each angle's start, end and change (deg),
/// and the integration's work.
fn runs_columns<'py>(py: Python<'py>, runs: &[RunResult]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let text = |f: &dyn Fn(&RunResult) -> String| runs.iter().map(f).collect::<Vec<_>>();
    d.set_item("posture_set", text(&|r| r.posture_set.clone()))?;
    d.set_item("posture", text(&|r| r.posture.clone()))?;
    d.set_item("muscle", text(&|r| r.muscle.name().to_owned()))?;
    d.set_item("side", text(&|r| r.side.letter().to_owned()))?;
    d.set_item(
        "recoiled",
        runs.iter().map(|r| r.recoiled).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "stop_reason",
        text(&|r| {
            serde_json::to_value(r.stop_reason)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_default()
        }),
    )?;
    d.set_item(
        "recoil_time_s",
        runs.iter().map(|r| r.recoil_time_s).collect::<Vec<_>>(),
    )?;
    for (what, of) in [
        (
            "start_deg",
            (|r: &RunResult| r.start_deg.values()) as fn(&RunResult) -> [f64; 9],
        ),
        ("end_deg", |r: &RunResult| r.end_deg.values()),
        ("change_deg", |r: &RunResult| r.changes_deg.values()),
    ] {
        let values: Vec<[f64; 9]> = runs.iter().map(of).collect();
        for (i, name) in Angles::NAMES.iter().enumerate() {
            d.set_item(
                format!("{name}_{what}"),
                values.iter().map(|v| v[i]).collect::<Vec<_>>(),
            )?;
        }
    }
    d.set_item(
        "steps",
        runs.iter().map(|r| r.stats.steps).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "max_penetration_mm",
        runs.iter()
            .map(|r| r.stats.max_penetration_m * 1e3)
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

fn design(name: &str) -> Result<Design, Fail> {
    match name {
        "lhs" => Ok(Design::Lhs),
        "sobol" => Ok(Design::Sobol),
        other => Err(Fail::keyword(
            "design",
            format!("design={}: expected 'lhs' or 'sobol'", py_str(other)),
        )),
    }
}

/// The report as `gaitkit sensitivity --format json` prints it.
fn report_json(r: &sens::Report) -> Result<String, Fail> {
    serde_json::to_string_pretty(r)
        .map(|s| s + "\n")
        .map_err(|e| Fail::study(format!("internal: serialising the report: {e}")))
}

/// The model: parameter overrides (checked when it is made) and a posture file.
#[pyclass(module = "pygaitkit._native", name = "Model", frozen)]
pub(crate) struct Model {
    /// `NAME=VALUE`, as `--set` takes them, in the order given.
    set: Vec<String>,
    postures: Option<PathBuf>,
}

impl Model {
    fn overrides(&self) -> Vec<Override> {
        Override::parse_all(&self.set)
    }

    #[allow(clippy::too_many_arguments)]
    fn study_options(
        &self,
        samples: usize,
        seed: u64,
        design_name: &str,
        posture_set: Option<String>,
        ranges: Option<PathBuf>,
        threads: Option<usize>,
        shard: Option<String>,
    ) -> Result<StudyOptions, Fail> {
        Ok(StudyOptions {
            samples,
            seed,
            design: design(design_name)?,
            posture_set,
            ranges,
            postures: self.postures.clone(),
            set: self.set.clone(),
            threads,
            shard,
        })
    }
}

#[pymethods]
impl Model {
    /// `set`: `(name, value)` pairs, values as text (`"2e5"`, `"true"`).
    #[new]
    #[pyo3(signature = (set, postures=None))]
    fn new(
        py: Python<'_>,
        set: Vec<(String, String)>,
        postures: Option<PathBuf>,
    ) -> PyResult<Self> {
        let model = Model {
            set: set.iter().map(|(n, v)| format!("{n}={v}")).collect(),
            postures,
        };
        sim::model_inputs(&model.overrides(), model.postures.as_deref())
            .map_err(|e| simulate_fail(e).into_py(py))?;
        Ok(model)
    }

    /// The overrides as `NAME=VALUE`.
    #[getter]
    fn overrides_text(&self) -> Vec<String> {
        self.set.clone()
    }

    /// Every parameter in force (name → value), as `gaitkit simulate --format json`'s
    /// `parameters`.
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let p = sim::parameters(&self.overrides()).map_err(|e| simulate_fail(e).into_py(py))?;
        json_to_py(py, &p)
    }

    /// Runs the model: `(columns, report)` — the runs as columns (one row per run)
    /// and the whole of `gaitkit simulate --format json` as Python objects. The runs
    /// go with the GIL released; Ctrl-C between runs stops them.
    #[pyo3(signature = (posture_set, muscle, posture, side))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        posture_set: String,
        muscle: String,
        posture: String,
        side: String,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyAny>)> {
        let fail = |e: SimulateError| simulate_fail(e).into_py(py);
        let setup = SimulationSetup {
            posture_set,
            posture,
            muscles: MuscleChoice::parse(&muscle).map_err(fail)?,
            side: sim::parse_side(&side).map_err(fail)?,
            overrides: self.overrides(),
            postures: self.postures.clone(),
        };
        // Ctrl-C requests a stop the integrator polls every 64 steps, so even one long
        // run (a stiff setting) ends within milliseconds ([`crate::errors::detached`]).
        let simulation = crate::errors::detached(py, move || {
            sim::simulate(&setup, &mut ()).map_err(simulate_fail)
        })?;
        Ok((
            runs_columns(py, &simulation.runs)?,
            json_to_py(py, &simulation)?,
        ))
    }

    /// The stick figures of the model before and after contraction (the paper's Figs.
    /// 1 and 2, `gaitkit plot sticks`): every posture of `posture_set` × each muscle
    /// condition, one figure per condition, as `(name, SVG)`. Ctrl-C between runs.
    #[pyo3(signature = (posture_set, side))]
    fn sticks(
        &self,
        py: Python<'_>,
        posture_set: String,
        side: String,
    ) -> PyResult<Vec<(String, String)>> {
        let fail = |e: SimulateError| simulate_fail(e).into_py(py);
        let setup = SimulationSetup {
            posture_set,
            posture: "all".into(),
            muscles: MuscleChoice::parse("all").map_err(fail)?,
            side: sim::parse_side(&side).map_err(fail)?,
            overrides: self.overrides(),
            postures: self.postures.clone(),
        };
        // Ctrl-C requests a stop the integrator polls every 64 steps, so even one long
        // run (a stiff setting) ends within milliseconds ([`crate::errors::detached`]).
        let simulation = crate::errors::detached(py, move || {
            sim::simulate(&setup, &mut ()).map_err(simulate_fail)
        })?;
        crate::errors::detached(py, move || {
            let model = triceps_sim::Model::new(simulation.parameters.clone())
                .map_err(|e| model_fail(&e))?;
            gait_pages::figures::sticks::SticksFigure::from_runs(&model, &simulation.runs)
                .iter()
                .map(|f| {
                    use gait_pages::figures::Figure;
                    gait_pages::figures::to_svg(f)
                        .map(|svg| (f.name().to_owned(), svg))
                        .map_err(|e| Fail::study(chain(&e)))
                })
                .collect()
        })
    }

    /// The number of design rows (samples to run) of a study.
    #[pyo3(signature = (samples, design, posture_set, ranges))]
    fn sensitivity_rows(
        &self,
        py: Python<'_>,
        samples: usize,
        design: &str,
        posture_set: Option<String>,
        ranges: Option<PathBuf>,
    ) -> PyResult<usize> {
        let options = self
            .study_options(samples, 1, design, posture_set, ranges, None, None)
            .map_err(|f| f.into_py(py))?;
        crate::errors::detached(py, move || {
            let study = sens::StudyInputs::read(&options)
                .and_then(|i| i.study())
                .map_err(sensitivity_fail)?;
            Ok(study.row_count())
        })
    }

    /// The sensitivity study on this machine: `gaitkit sensitivity --format json`'s
    /// text. Runs as slices merged by the library (Ctrl-C between slices).
    #[pyo3(signature = (samples, seed, design, posture_set, ranges, threads))]
    #[allow(clippy::too_many_arguments)]
    fn sensitivity(
        &self,
        py: Python<'_>,
        samples: usize,
        seed: u64,
        design: &str,
        posture_set: Option<String>,
        ranges: Option<PathBuf>,
        threads: Option<usize>,
    ) -> PyResult<String> {
        let rows =
            self.sensitivity_rows(py, samples, design, posture_set.clone(), ranges.clone())?;
        let per_slice = SAMPLES_PER_SLICE
            * threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let m = rows.div_ceil(per_slice.max(1)).max(1);
        if m == 1 {
            let options = self
                .study_options(samples, seed, design, posture_set, ranges, threads, None)
                .map_err(|f| f.into_py(py))?;
            return crate::errors::detached(py, move || {
                match sens::run(&options, &()).map_err(sensitivity_fail)? {
                    Outcome::Report(r) => report_json(&r),
                    Outcome::Slice(_) => Err(Fail::study("internal: a slice from a whole run")),
                }
            });
        }
        let mut slices = Vec::with_capacity(m);
        for k in 1..=m {
            let text = self.sensitivity_shard(
                py,
                samples,
                seed,
                design,
                posture_set.clone(),
                ranges.clone(),
                threads,
                format!("{k}/{m}"),
            )?;
            slices.push(text);
        }
        sensitivity_merge(py, slices)
    }

    /// Slice `shard` (`"K/M"`) of a sensitivity study: the slice file's text
    /// (`gaitkit sensitivity --shard K/M --out FILE`).
    #[pyo3(signature = (samples, seed, design, posture_set, ranges, threads, shard))]
    #[allow(clippy::too_many_arguments)]
    fn sensitivity_shard(
        &self,
        py: Python<'_>,
        samples: usize,
        seed: u64,
        design: &str,
        posture_set: Option<String>,
        ranges: Option<PathBuf>,
        threads: Option<usize>,
        shard: String,
    ) -> PyResult<String> {
        let options = self
            .study_options(
                samples,
                seed,
                design,
                posture_set,
                ranges,
                threads,
                Some(shard),
            )
            .map_err(|f| f.into_py(py))?;
        crate::errors::detached(py, move || {
            match sens::run(&options, &()).map_err(sensitivity_fail)? {
                Outcome::Slice(s) => s
                    .to_json()
                    .map_err(|e| Fail::study(format!("internal: serialising a slice: {e}"))),
                Outcome::Report(_) => Err(Fail::study("internal: a report from a slice run")),
            }
        })
    }

    fn __repr__(&self) -> String {
        if self.set.is_empty() {
            "Model()".into()
        } else {
            format!("Model({})", self.set.join(", "))
        }
    }
}

/// Merges slice files' texts (all M slices of one study, any order) into the report
/// (`gaitkit sensitivity merge FILES... --format json`'s text). Slices are named
/// `<slice K>` in errors, K their place in `slices` (from 1).
#[pyfunction]
pub(crate) fn sensitivity_merge(py: Python<'_>, slices: Vec<String>) -> PyResult<String> {
    crate::errors::detached(py, move || {
        let parsed = slices
            .iter()
            .enumerate()
            .map(|(i, text)| {
                let name = PathBuf::from(format!("<slice {}>", i + 1));
                let slice = sens::Slice::parse(text, &name).map_err(sensitivity_fail)?;
                Ok((name, slice))
            })
            .collect::<Result<Vec<_>, Fail>>()?;
        let report = sens::merge(parsed).map_err(sensitivity_fail)?;
        report_json(&report)
    })
}

/// The figure of a sensitivity report's drivers (`gaitkit report --sensitivity`'s:
/// partial rank correlations for a Latin hypercube, Sobol total-order indices for
/// Saltelli's design) as SVG, from the report's JSON text; `None` when the report has
/// no indices of that kind.
#[pyfunction]
pub(crate) fn sensitivity_figure(py: Python<'_>, report: String) -> PyResult<Option<String>> {
    crate::errors::detached(py, move || {
        let r: sens::Report = serde_json::from_str(&report).map_err(|e| {
            Fail::Model(format!(
                "not a `gaitkit sensitivity --format json` report: {e}"
            ))
        })?;
        gait_pages::figures::indices::IndicesFigure::from_report(&r)
            .map(|f| gait_pages::figures::to_svg(&f).map_err(|e| Fail::study(chain(&e))))
            .transpose()
    })
}

/// Registers the model's class and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_function(wrap_pyfunction!(sensitivity_merge, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity_figure, m)?)?;
    Ok(())
}

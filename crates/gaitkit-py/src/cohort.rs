//! `Study` and `Cohort`: a study's design, and its data read and filtered once.
//!
//! A `Cohort` holds what the CLI's study commands load on every run — the study (its
//! criteria with the caller's on top), the legs table, the kinematics, the cohort the
//! criteria and groups leave, the spatiotemporal table if given — as the library's
//! own types ([`ClinicalData`]), and every analysis runs on them without reading
//! anything again. Other modules of the crate (the patient page and the report)
//! reach them through the `pub(crate)` accessors of [`Cohort`]:
//!
//! - [`Cohort::study`]: the `gait_study::Study`, criteria applied;
//! - [`Cohort::clinic`]: the `ClinicalData` (legs table, kinematics with the SD over
//!   each leg's trials, cohort, spatiotemporal table);
//! - [`Cohort::data_note`]: the inputs as reports name them (`DataNote`);
//! - [`Cohort::shipped_sample`]: whether the legs are the shipped synthetic sample's;
//! - [`Cohort::loaded`]: all of it behind an `Arc`, for work on another thread.
//!
//! Tables come as paths (kinematics also glob patterns) or as Arrow tables
//! ([`crate::arrow`]): polars and pyarrow DataFrames, pandas through pyarrow.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use gait_study::{input, ClinicalData, DataNote, ReadChoices, Study};
use gaitstats::ingest::Source;
use gaitstats::Kinematics;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arrow::{self, ArrowTable, Imported};
use crate::cohort_results::{self, Report};
use crate::errors::{settings_fail, Fail, FRAME_PREFIX};

/// A study: groups, criteria, conditions, windows and the analyses' designs.
#[pyclass(frozen, module = "pygaitkit._native", name = "Study")]
pub struct PyStudy {
    pub(crate) inner: Study,
}

#[pymethods]
impl PyStudy {
    /// Reads a study file (TOML, docs/study.md).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyStudy> {
        let inner = py
            .detach(|| Study::from_toml(&path))
            .map_err(|e| Fail::from(e).into_py(py))?;
        Ok(PyStudy { inner })
    }

    /// The paper's study (Brunner et al. 2008).
    #[staticmethod]
    fn brunner2008() -> PyStudy {
        PyStudy {
            inner: Study::brunner2008(),
        }
    }

    /// The study's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Its description (None without one).
    #[getter]
    fn description(&self) -> Option<&str> {
        self.inner.description()
    }

    /// The file it was read from (None when built in).
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.inner.path().map(PathBuf::from)
    }

    /// The group names, in the study's order.
    #[getter]
    fn groups(&self) -> Vec<String> {
        self.inner.group_names()
    }

    /// The conditions (empty without).
    #[getter]
    fn conditions(&self) -> Vec<String> {
        self.inner.conditions().to_vec()
    }

    /// The analysis' windows, by name.
    #[getter]
    fn windows(&self) -> Vec<String> {
        self.inner
            .analysis_config()
            .windows
            .iter()
            .map(|w| w.name().to_owned())
            .collect()
    }

    /// The criteria as the sections of a criteria file (docs/criteria.md).
    #[getter]
    fn criteria<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        cohort_results::to_python(py, self.inner.criteria())
    }

    fn __repr__(&self) -> String {
        format!(
            "<pygaitkit.Study {}: groups {}{}>",
            self.inner.name(),
            self.inner.group_names().join(", "),
            if self.inner.conditions().is_empty() {
                String::new()
            } else {
                format!("; conditions {}", self.inner.conditions().join(", "))
            }
        )
    }
}

/// A study with its data read, filtered and grouped once.
pub(crate) struct Loaded {
    /// The study, with the caller's criteria on top.
    pub study: Study,
    /// Legs table, kinematics (with the SD over trials), cohort, spatiotemporal.
    pub clinic: ClinicalData,
    /// The inputs as the reports name them.
    pub data: DataNote,
}

/// The cohort: a study's data read once, as the library's types.
#[pyclass(frozen, module = "pygaitkit._native", name = "Cohort")]
pub struct Cohort {
    loaded: Arc<Loaded>,
}

impl Cohort {
    /// The study, criteria applied.
    pub(crate) fn study(&self) -> &Study {
        &self.loaded.study
    }

    /// The legs table, kinematics, cohort and spatiotemporal table.
    pub(crate) fn clinic(&self) -> &ClinicalData {
        &self.loaded.clinic
    }

    /// The inputs as reports name them (`legs`, `kinematics`, study).
    pub(crate) fn data_note(&self) -> &DataNote {
        &self.loaded.data
    }

    /// Whether the legs table is the shipped synthetic sample's
    /// (`data/sample/legs.csv`), which pages then say.
    pub(crate) fn shipped_sample(&self) -> bool {
        self.loaded.clinic.legs_path().ends_with(input::SAMPLE_LEGS)
    }

    /// Everything, shared: for work on a thread of its own ([`cancellable`]).
    pub(crate) fn loaded(&self) -> Arc<Loaded> {
        Arc::clone(&self.loaded)
    }
}

/// A table as given: a path (or glob pattern), or a DataFrame imported.
enum Given {
    Path(String),
    Frame { name: String, table: Imported },
}

impl Given {
    fn of(obj: &Bound<'_, PyAny>, name: &str, what: &str) -> PyResult<Given> {
        if arrow::is_arrow(obj)? {
            return Ok(Given::Frame {
                name: name.to_owned(),
                table: arrow::import(obj, name)?,
            });
        }
        if let Ok(s) = obj.cast::<PyString>() {
            return Ok(Given::Path(s.extract::<String>()?));
        }
        match obj.extract::<PathBuf>() {
            Ok(p) => Ok(Given::Path(p.display().to_string())),
            Err(_) => Err(PyTypeError::new_err(format!(
                "{what}: expected a path, a polars or pandas DataFrame or a pyarrow table, got {}",
                obj.get_type().name()?
            ))),
        }
    }

    /// The bytes of a DataFrame as a table file, or None for a path.
    fn bytes(&self) -> Result<Option<(&str, Vec<u8>)>, Fail> {
        match self {
            Given::Path(_) => Ok(None),
            Given::Frame { name, table } => Ok(Some((name, arrow::to_table_file(name, table)?))),
        }
    }

    fn label(&self) -> String {
        match self {
            Given::Path(p) => p.clone(),
            Given::Frame { name, .. } => name.clone(),
        }
    }
}

/// What `Cohort(...)` reads, taken from Python with the GIL held.
struct Request {
    study: Study,
    legs: Given,
    kinematics: Vec<Given>,
    spatiotemporal: Option<Given>,
}

fn load(r: Request, cancel: &Arc<AtomicBool>) -> Result<Loaded, Fail> {
    let Request {
        study,
        legs,
        kinematics,
        spatiotemporal,
    } = r;
    if kinematics.is_empty() {
        return Err(Fail::keyword(
            "kinematics",
            "give the kinematics with the legs",
        ));
    }
    // DataFrames as the bytes of their file; paths (and glob patterns) expanded.
    let legs_bytes = legs.bytes()?;
    let legs_source = match (&legs, &legs_bytes) {
        (_, Some((name, bytes))) => Source::bytes(name, bytes),
        (Given::Path(p), None) => Source::Path(Path::new(p)),
        _ => unreachable!("a frame always has bytes"),
    };
    let mut paths: Vec<Vec<PathBuf>> = Vec::new();
    let mut frames: Vec<(String, Vec<u8>)> = Vec::new();
    for g in &kinematics {
        match g {
            Given::Path(p) => paths.push(Kinematics::expand(std::slice::from_ref(p))?),
            Given::Frame { .. } => {
                let (name, bytes) = g.bytes()?.expect("a frame has bytes");
                frames.push((name.to_owned(), bytes));
            }
        }
    }
    let (mut p, mut f) = (paths.iter(), frames.iter());
    let mut sources: Vec<Source<'_>> = Vec::new();
    for g in &kinematics {
        match g {
            Given::Path(_) => {
                sources.extend(p.next().into_iter().flatten().map(|x| Source::Path(x)))
            }
            Given::Frame { .. } => {
                let (name, bytes) = f.next().expect("one per frame");
                sources.push(Source::bytes(name, bytes));
            }
        }
    }
    let labels: Vec<String> = kinematics.iter().map(Given::label).collect();
    // The one library read the CLI makes, keeping what later calls may ask of the
    // loaded cohort: the SD over each leg's trials (the patient page draws it) and
    // each trial's curves (per-trial measures such as `knee_flexion@swing:max` and
    // the GDI, whichever a later call names).
    let choices = ReadChoices {
        trial_sd: true,
        trial_curves: true,
        normative: None,
        cancel: Some(Arc::clone(cancel)),
    };
    let clinic = ClinicalData::read(&study, legs_source, &sources, labels.clone(), &choices)?;
    // The spatiotemporal table given (a path or a DataFrame's bytes), else the
    // study's [data] one: read and joined to the legs by the call the CLI makes.
    let frame = match &spatiotemporal {
        Some(g) => g.bytes()?,
        None => None,
    };
    let given = match &spatiotemporal {
        Some(Given::Path(p)) => Some(Path::new(p)),
        _ => None,
    };
    let clinic = match (&frame, input::spatiotemporal(&study, given)) {
        (Some((name, bytes)), _) => {
            clinic.with_spatiotemporal_source(Source::bytes(name, bytes))?
        }
        (None, Some(path)) => clinic.with_spatiotemporal(&path)?,
        (None, None) => clinic,
    };
    let data = DataNote::of(&study, legs.label(), labels, false);
    Ok(Loaded {
        study,
        clinic,
        data,
    })
}

/// Runs `work` on a thread of its own with the GIL released, and looks for Ctrl-C
/// every 50 ms meanwhile: on Ctrl-C it sets the flag `work` is given (the readers and
/// the summary's model sweep stop at their next check) and raises
/// `KeyboardInterrupt` once the work has ended (at most 2 s later; the loops poll the
/// stop request within milliseconds), so the next call starts with no request standing.
pub(crate) fn cancellable<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(&Arc<AtomicBool>) -> Result<T, Fail> + Send + 'static,
) -> PyResult<T> {
    let cancel = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel();
    // Waited on with the GIL released, from a closure that must be `Send`.
    let rx = std::sync::Mutex::new(rx);
    let flag = Arc::clone(&cancel);
    std::thread::Builder::new()
        .name("pygaitkit".into())
        .spawn(move || {
            // The libraries' long loops (permutations, the model) poll the process's
            // stop request while this call runs. The watch ends before the result is
            // sent, so a stop request is cleared by the time the caller has it (the
            // caller's next call starts with none standing).
            let out = {
                let _watch = gait_core::cancel::Watch::start();
                work(&flag)
            };
            let _ = tx.send(out);
        })
        .map_err(|e| PyTypeError::new_err(format!("internal: starting a thread: {e}")))?;
    loop {
        match py.detach(|| {
            rx.lock()
                .map_err(|_| mpsc::RecvTimeoutError::Disconnected)?
                .recv_timeout(Duration::from_millis(50))
        }) {
            Ok(out) => return out.map_err(|f| f.into_py(py)),
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    gait_core::cancel::request();
                    // The loops poll the request within milliseconds: wait (at most
                    // 2 s) for the work to end, so that its watch ends and the
                    // request is cleared before the next call starts.
                    let _ = py.detach(|| {
                        rx.lock()
                            .map_err(|_| mpsc::RecvTimeoutError::Disconnected)?
                            .recv_timeout(Duration::from_secs(2))
                    });
                    // The work may have ended just before the request: a watch
                    // started and ended here clears a request no call is left to see
                    // (one that other calls still run under stands for them).
                    drop(gait_core::cancel::Watch::start());
                    return Err(e);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyTypeError::new_err("internal: the work's thread stopped"))
            }
        }
    }
}

/// The study with `criteria` (keyword arguments, each a section of a criteria file)
/// over its criteria.
fn with_criteria(mut study: Study, criteria: Option<&Bound<'_, PyDict>>) -> Result<Study, Fail> {
    let Some(c) = criteria.filter(|c| !c.is_empty()) else {
        return Ok(study);
    };
    let sections: toml::Table =
        pythonize::depythonize(c.as_any()).map_err(|e| settings_fail("Cohort", &e))?;
    let criteria = input::criteria_with_sections(study.criteria(), sections)?;
    study.set_criteria(criteria);
    Ok(study)
}

#[pymethods]
impl Cohort {
    /// Reads the legs and kinematics (paths or Arrow tables; both None: the study's
    /// `[data]`), applies the study's criteria with `criteria` on top, and forms the
    /// groups: once.
    #[new]
    #[pyo3(signature = (legs, kinematics, study=None, spatiotemporal=None, criteria=None, gdi_controls=None, gdi_basis=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        legs: Option<&Bound<'_, PyAny>>,
        kinematics: Vec<Bound<'_, PyAny>>,
        study: Option<&Bound<'_, PyAny>>,
        spatiotemporal: Option<&Bound<'_, PyAny>>,
        criteria: Option<&Bound<'_, PyDict>>,
        gdi_controls: Option<PathBuf>,
        gdi_basis: Option<PathBuf>,
    ) -> PyResult<Cohort> {
        let study = match study {
            None => Study::brunner2008(),
            Some(s) => match s.cast::<PyStudy>() {
                Ok(s) => s.get().inner.clone(),
                Err(_) => {
                    let path: PathBuf = s.extract().map_err(|_| {
                        PyTypeError::new_err("study: expected a pygaitkit.Study or a path")
                    })?;
                    py.detach(|| Study::from_toml(&path))
                        .map_err(|e| Fail::from(e).into_py(py))?
                }
            },
        };
        let mut study = with_criteria(study, criteria).map_err(|f| f.into_py(py))?;
        // As --gdi-controls and --gdi-basis: over the study's [indices].
        study.set_gdi_controls(gdi_controls);
        study.set_gdi_basis(gdi_basis);
        let Some(legs) = legs else {
            if !kinematics.is_empty() {
                return Err(Fail::keyword("legs", "give the legs with the kinematics").into_py(py));
            }
            // Neither given: the study's [data] section names them.
            let files = input::data_files(&study, None, &[], &input::Fallback::StudyOnly)
                .map_err(|e| Fail::study(e.to_string()).into_py(py))?;
            let request = Request {
                spatiotemporal: spatiotemporal
                    .map(|s| {
                        Given::of(
                            s,
                            &format!("{FRAME_PREFIX}spatiotemporal DataFrame>"),
                            "spatiotemporal",
                        )
                    })
                    .transpose()?,
                study,
                legs: Given::Path(files.legs.display().to_string()),
                kinematics: files.kinematics.into_iter().map(Given::Path).collect(),
            };
            let loaded = cancellable(py, move |cancel| load(request, cancel))?;
            return Ok(Cohort {
                loaded: Arc::new(loaded),
            });
        };
        let many = kinematics.len() > 1;
        let request = Request {
            study,
            legs: Given::of(legs, &format!("{FRAME_PREFIX}legs DataFrame>"), "legs")?,
            kinematics: kinematics
                .iter()
                .enumerate()
                .map(|(i, k)| {
                    let name = if many {
                        format!("{FRAME_PREFIX}kinematics DataFrame {i}>")
                    } else {
                        format!("{FRAME_PREFIX}kinematics DataFrame>")
                    };
                    Given::of(k, &name, "kinematics")
                })
                .collect::<PyResult<_>>()?,
            spatiotemporal: spatiotemporal
                .map(|s| {
                    Given::of(
                        s,
                        &format!("{FRAME_PREFIX}spatiotemporal DataFrame>"),
                        "spatiotemporal",
                    )
                })
                .transpose()?,
        };
        let loaded = cancellable(py, move |cancel| load(request, cancel))?;
        Ok(Cohort {
            loaded: Arc::new(loaded),
        })
    }

    /// The study the cohort was formed with (criteria applied).
    #[getter(study)]
    fn py_study(&self) -> PyStudy {
        PyStudy {
            inner: self.study().clone(),
        }
    }

    /// Whether the legs are the shipped synthetic sample's.
    #[getter(shipped_sample)]
    fn py_shipped_sample(&self) -> bool {
        self.shipped_sample()
    }

    /// The cohort flow, groups and removed legs (`gaitkit cohort`).
    fn flow(&self, py: Python<'_>) -> PyResult<Report> {
        cohort_results::cohort_report(py, self)
    }

    /// The per-leg parameters (`gaitkit params`), with extra windows `NAME=START:END`,
    /// measures `WINDOW:MEASURE` (`--measure`) and other GDI controls (and basis)
    /// than the cohort's.
    #[pyo3(signature = (windows=Vec::new(), measure=Vec::new(), gdi_controls=None, gdi_basis=None))]
    fn params(
        &self,
        py: Python<'_>,
        windows: Vec<String>,
        measure: Vec<String>,
        gdi_controls: Option<PathBuf>,
        gdi_basis: Option<PathBuf>,
    ) -> PyResult<ArrowTable> {
        let gdi = cohort_results::GdiArgs {
            controls: gdi_controls,
            basis: gdi_basis,
        };
        cohort_results::params(py, self, windows, measure, gdi)
    }

    /// Descriptives, correlations and comparisons (`gaitkit analyze`); keyword
    /// arguments are its flags, `gdi_controls` and `gdi_basis` other GDI inputs than
    /// the cohort's.
    #[pyo3(signature = (gdi_controls=None, gdi_basis=None, **settings))]
    fn analyze(
        &self,
        py: Python<'_>,
        gdi_controls: Option<PathBuf>,
        gdi_basis: Option<PathBuf>,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Report> {
        let gdi = cohort_results::GdiArgs {
            controls: gdi_controls,
            basis: gdi_basis,
        };
        cohort_results::analyze(py, self, settings, gdi)
    }

    /// The comparison over the gait cycle (`gaitkit curves`); keyword arguments are
    /// its flags.
    #[pyo3(signature = (**settings))]
    fn curves(&self, py: Python<'_>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Report> {
        cohort_results::curves(py, self, settings)
    }

    /// The model beside the clinic (`gaitkit summary`).
    #[pyo3(signature = (posture_set="equinus".to_owned(), set=Vec::new(), postures=None))]
    fn summary(
        &self,
        py: Python<'_>,
        posture_set: String,
        set: Vec<(String, String)>,
        postures: Option<PathBuf>,
    ) -> PyResult<Report> {
        cohort_results::summary(py, self, posture_set, set, postures)
    }

    /// The inputs as the reports name them: `legs`, `kinematics`, `study`, `study_file`.
    #[getter]
    fn data<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        cohort_results::to_python(py, self.data_note())
    }

    /// Legs read, legs included.
    #[getter]
    fn counts(&self) -> (usize, usize) {
        let r = self.clinic().cohort.report();
        (r.legs_in, self.clinic().cohort.included().len())
    }

    fn __repr__(&self) -> String {
        let r = self.loaded.clinic.cohort.report();
        let groups: Vec<String> = r
            .groups
            .iter()
            .map(|(g, c)| format!("{g} {} legs", c.legs))
            .collect();
        format!(
            "<pygaitkit.Cohort: study {}, {} legs of {} patients in, {} included ({})>",
            self.loaded.study.name(),
            r.legs_in,
            r.patients_in,
            self.loaded.clinic.cohort.included().len(),
            groups.join(", ")
        )
    }
}

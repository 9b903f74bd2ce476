//! What a [`Cohort`](crate::cohort::Cohort) computes, as the native `Report` the
//! Python objects (`Analysis`, `Curves`, `Summary`, the cohort flow) wrap:
//!
//! - the CLI's JSON (`--format json`: the same serde types) as Python dicts and
//!   lists, converted in Rust (never through JSON text);
//! - the report's tables (the `gait_study::Table` model every output renders; the
//!   `--csv-dir` file stems as names) as typed Arrow tables;
//! - for curves: per variable, every per-sample number as a list of floats and the
//!   SPM{t} record, and the figure as SVG (gait-pages' curves figure); every figure
//!   `gaitkit plot curves` writes for the comparison (the groups' curves, each paired
//!   design's curves, each F or T² design's field), and which one draws each entry
//!   of the designs list.
//!
//! Settings come as keyword arguments read straight into the library's settings types
//! (`AnalysisOverrides`, `CurvesOptions`, serde with unknown fields denied), so each
//! is checked once, by the library, as the CLI's flags are.

use std::path::PathBuf;
use std::sync::atomic::Ordering;

use gait_pages::figures::curves::{CurvesFigure, Signs};
use gait_pages::figures::field::FieldFigure;
use gait_pages::figures::Figure;
use gait_study::{tables, AnalysisOverrides, CurvesOptions, Naming, Table};
use gaitstats::normative::{NormativeTable, DEFAULT_SPEED};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyTuple};
use serde::Serialize;
use serde_json::Value;
use triceps_sim::simulate::{self as sim, Override};

use crate::arrow::{table_batch, ArrowTable};
use crate::cohort::{cancellable, Cohort, Loaded};
use crate::errors::{chain, model_fail, settings_fail, Fail};
use gaitstats::gdi::GdiControls;

/// `value` as Python objects, as the CLI's JSON holds it: serde's own structure (the
/// fields in the struct's order), a non-finite float None as JSON writes it.
pub(crate) fn to_python<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let obj = pythonize::pythonize(py, value).map_err(|e| {
        Fail::study(format!("internal: the report as Python objects: {e}")).into_py(py)
    })?;
    json_floats(&obj)
}

/// The Python objects as JSON has them: non-finite floats None (serde_json writes NaN
/// and ±inf as null), tuples (a fixed-size array, `[lo, hi]`) lists; in place through
/// dicts and lists.
fn json_floats<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    if let Ok(f) = obj.cast::<PyFloat>() {
        if !f.value().is_finite() {
            return Ok(py.None().into_bound(py));
        }
    } else if let Ok(d) = obj.cast::<PyDict>() {
        for (k, v) in d.iter() {
            let fixed = json_floats(&v)?;
            if !fixed.is(&v) {
                d.set_item(k, fixed)?;
            }
        }
    } else if let Ok(t) = obj.cast::<PyTuple>() {
        let items = t
            .iter()
            .map(|v| json_floats(&v))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(PyList::new(py, items)?.into_any());
    } else if let Ok(l) = obj.cast::<PyList>() {
        for (i, v) in l.iter().enumerate() {
            let fixed = json_floats(&v)?;
            if !fixed.is(&v) {
                l.set_item(i, fixed)?;
            }
        }
    }
    Ok(obj.clone())
}

/// Per variable of a curves report: its name, unit, per-sample numbers (by the
/// report's key: `pct`, `mean_a`, `sd_a`, `t`, `p`, …) and the rest of its record.
struct VariableData {
    variable: String,
    arrays: Vec<(String, Vec<Option<f64>>)>,
    flags: Vec<(String, Vec<bool>)>,
}

/// A computed report.
#[pyclass(frozen, module = "pygaitkit._native", name = "Report")]
pub struct Report {
    kind: &'static str,
    /// The CLI's JSON as Python objects (copied for each caller).
    dict: Py<PyAny>,
    tables: Vec<Table>,
    variables: Vec<VariableData>,
    svg: Option<String>,
    figures: Figures,
}

/// The figures of a curves report as `gaitkit plot curves` writes them: (file stem,
/// SVG) in its order, and per entry of the JSON's `designs` the one drawing it.
#[derive(Default)]
struct Figures {
    svgs: Vec<(String, String)>,
    of_designs: Vec<Option<usize>>,
}

/// A report computed off the GIL, before it becomes a [`Report`].
struct Built<R> {
    report: R,
    tables: Vec<Table>,
    variables: Vec<VariableData>,
    svg: Option<String>,
    figures: Figures,
}

impl<R> Built<R> {
    fn new(report: R, tables: Vec<Table>) -> Self {
        Built {
            report,
            tables,
            variables: Vec::new(),
            svg: None,
            figures: Figures::default(),
        }
    }
}

impl Report {
    fn new<R: Serialize>(py: Python<'_>, kind: &'static str, b: Built<R>) -> PyResult<Report> {
        Ok(Report {
            kind,
            dict: to_python(py, &b.report)?.unbind(),
            tables: b.tables,
            variables: b.variables,
            svg: b.svg,
            figures: b.figures,
        })
    }

    fn table(&self, name: &str) -> Option<&Table> {
        self.tables.iter().find(|t| t.name == name)
    }
}

/// The per-sample numbers of each variable of a curves report's JSON: each key whose
/// values are numbers (or null) becomes a list of floats, each of booleans a list of
/// booleans.
fn curve_variables(json: &Value) -> Vec<VariableData> {
    let Some(vars) = json.get("variables").and_then(Value::as_array) else {
        return Vec::new();
    };
    vars.iter()
        .map(|v| {
            let samples = v
                .get("samples")
                .and_then(Value::as_array)
                .cloned()
                .unwrap_or_default();
            let keys: Vec<String> = samples
                .first()
                .and_then(Value::as_object)
                .map(|o| o.keys().cloned().collect())
                .unwrap_or_default();
            let mut arrays = Vec::new();
            let mut flags = Vec::new();
            for k in keys {
                let col: Vec<&Value> = samples.iter().map(|s| &s[&k]).collect();
                if col.iter().all(|x| x.is_boolean()) {
                    flags.push((k, col.iter().map(|x| x.as_bool() == Some(true)).collect()));
                } else if col.iter().all(|x| x.is_number() || x.is_null()) {
                    arrays.push((k, col.iter().map(|x| x.as_f64()).collect()));
                }
            }
            VariableData {
                variable: v["variable"].as_str().unwrap_or_default().to_owned(),
                arrays,
                flags,
            }
        })
        .collect()
}

#[pymethods]
impl Report {
    /// What the report is: `cohort`, `analysis`, `curves` or `summary`.
    #[getter]
    fn kind(&self) -> &str {
        self.kind
    }

    /// The CLI's `--format json` of the same inputs, as dicts and lists (a fresh copy).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let copy = py.import("copy")?.getattr("deepcopy")?;
        copy.call1((self.dict.bind(py),))
    }

    /// A part of the JSON (`report[key]`), as Python objects (a fresh copy); None when
    /// absent.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let d = self.dict.bind(py).cast::<PyDict>()?;
        match d.get_item(key)? {
            None => Ok(None),
            Some(v) => Ok(Some(py.import("copy")?.getattr("deepcopy")?.call1((v,))?)),
        }
    }

    /// The tables' names (the CLI's `--csv-dir` file stems), in the CLI's order.
    fn table_names(&self) -> Vec<String> {
        self.tables.iter().map(|t| t.name.clone()).collect()
    }

    /// A table's title.
    fn title(&self, name: &str) -> Option<String> {
        self.table(name).map(|t| t.title.clone())
    }

    /// A table as Arrow (typed columns; units in the column names), None when the
    /// report has no table of that name.
    fn arrow(&self, py: Python<'_>, name: &str) -> PyResult<Option<ArrowTable>> {
        let Some(t) = self.table(name) else {
            return Ok(None);
        };
        let batch = table_batch(t)
            .map_err(|e| Fail::study(format!("internal: table {name}: {e}")).into_py(py))?;
        Ok(Some(ArrowTable::new(batch)))
    }

    /// Curves: the variables, in the report's order.
    fn variables(&self) -> Vec<String> {
        self.variables.iter().map(|v| v.variable.clone()).collect()
    }

    /// Curves: one variable's per-sample numbers (key → floats, None where missing)
    /// and flags (key → booleans).
    #[allow(clippy::type_complexity)]
    fn samples(
        &self,
        variable: &str,
    ) -> Option<(Vec<(String, Vec<Option<f64>>)>, Vec<(String, Vec<bool>)>)> {
        self.variables
            .iter()
            .find(|v| v.variable == variable)
            .map(|v| (v.arrays.clone(), v.flags.clone()))
    }

    /// Curves: the figure as SVG (as `gaitkit plot curves` draws it).
    fn svg(&self) -> Option<String> {
        self.svg.clone()
    }

    /// Curves: the stems of every figure `gaitkit plot curves` writes for the
    /// comparison (`curves`, `curves-design-K`, `spm-field-K`), in its order.
    fn figure_names(&self) -> Vec<String> {
        self.figures.svgs.iter().map(|(n, _)| n.clone()).collect()
    }

    /// Curves: one of those figures as SVG (the file's bytes), None for another name.
    fn figure(&self, name: &str) -> Option<String> {
        self.figures
            .svgs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, svg)| svg.clone())
    }

    /// Curves: the stem of the figure drawing the `index`-th entry of the designs
    /// list, None when none does (or no such entry).
    fn design_figure(&self, index: usize) -> Option<String> {
        let k = (*self.figures.of_designs.get(index)?)?;
        Some(self.figures.svgs[k].0.clone())
    }

    fn __repr__(&self) -> String {
        format!(
            "<pygaitkit report {}: tables {}>",
            self.kind,
            self.table_names().join(", ")
        )
    }
}

/// Keyword arguments into a library settings type; an unknown one is a `TypeError`.
fn settings<T: serde::de::DeserializeOwned + Default>(
    call: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> Result<T, Fail> {
    match kwargs {
        None => Ok(T::default()),
        Some(d) => pythonize::depythonize(d.as_any()).map_err(|e| settings_fail(call, &e)),
    }
}

/// The shipped normative set at free speed (the CLI's default).
fn default_normative() -> Result<gaitstats::normative::NormativeSet, Fail> {
    NormativeTable::schwartz2008()
        .and_then(|t| t.at_speed(DEFAULT_SPEED))
        .map_err(|e| Fail::study(format!("the shipped normative table: {e}")))
}

/// `gaitkit cohort`: the flow, groups and removed legs.
pub(crate) fn cohort_report(py: Python<'_>, c: &Cohort) -> PyResult<Report> {
    let report = c.clinic().cohort.report();
    Report::new(
        py,
        "cohort",
        Built::new(report, tables::cohort_tables(report)),
    )
}

/// GDI inputs given to one call (`gdi_controls=`, `gdi_basis=`), over the cohort's.
pub(crate) struct GdiArgs {
    /// A kinematics table of typically developing controls.
    pub controls: Option<PathBuf>,
    /// A lab's basis file.
    pub basis: Option<PathBuf>,
}

impl GdiArgs {
    /// The controls to score against instead of the cohort's, when the call names
    /// some: the call's controls, or the cohort's controls file with the call's basis.
    fn read(&self, loaded: &Loaded) -> Result<Option<GdiControls>, Fail> {
        if self.controls.is_none() && self.basis.is_none() {
            return Ok(None);
        }
        let controls = self.controls.as_deref().or(loaded.study.gdi_controls());
        let basis = self.basis.as_deref().or(if self.controls.is_some() {
            None
        } else {
            loaded.study.gdi_basis()
        });
        Ok(gait_study::read_gdi(controls, basis)?)
    }
}

/// `gaitkit params`: one row per included leg, with extra windows `NAME=START:END`,
/// the measures `WINDOW:MEASURE` of `--measure`, the GDI against `gdi` if given.
pub(crate) fn params(
    py: Python<'_>,
    c: &Cohort,
    windows: Vec<String>,
    measure: Vec<String>,
    gdi: GdiArgs,
) -> PyResult<ArrowTable> {
    let loaded = c.loaded();
    let table = cancellable(py, move |_| {
        let mut study = loaded.study.clone();
        gait_study::params::add_measures(&mut study, &measure)
            .map_err(|e| Fail::keyword("measure", format!("measure: {e}")))?;
        let all = gait_study::input::with_windows(&gait_study::params::windows(&study), &windows)
            .map_err(|e| match e {
            gait_study::input::WindowSpecError::Parse { spec, source } => {
                Fail::keyword("windows", format!("windows='{spec}': {}", chain(&*source)))
            }
            e => Fail::keyword("windows", format!("windows: {e}")),
        })?;
        let set = default_normative()?;
        let controls = gdi.read(&loaded)?;
        let table =
            gait_study::params::table_with_gdi(&loaded.clinic, &all, &set, controls.as_ref())
                .map_err(|e| Fail::study(chain(&e)))?;
        let mut t = Table::with_header(
            "params",
            "Per-leg parameters",
            gait_study::params::header(&table),
        );
        for row in gait_study::params::cells(&table) {
            t.push(row);
        }
        Ok(t)
    })?;
    let batch = table_batch(&table)
        .map_err(|e| Fail::study(format!("internal: the parameter table: {e}")).into_py(py))?;
    Ok(ArrowTable::new(batch))
}

/// `gaitkit analyze`: the analysis settings (the CLI's flags as keywords) over the
/// study's, the GDI against `gdi` if given.
pub(crate) fn analyze(
    py: Python<'_>,
    c: &Cohort,
    kwargs: Option<&Bound<'_, PyDict>>,
    gdi: GdiArgs,
) -> PyResult<Report> {
    let overrides: AnalysisOverrides = settings("analyze", kwargs).map_err(|f| f.into_py(py))?;
    let loaded = c.loaded();
    let built = cancellable(py, move |_| {
        let mut study = loaded.study.clone();
        *study.analysis_config_mut() = overrides.apply(&study, Naming::Keywords)?;
        let controls = gdi.read(&loaded)?;
        let report = loaded.clinic.analyze_with_gdi(&study, controls.as_ref())?;
        let mut t = tables::cohort_tables(&report.cohort);
        t.extend(tables::analysis_tables(&report));
        Ok(Built::new(report, t))
    })?;
    Report::new(py, "analysis", built)
}

/// `gaitkit curves` (and its figure, as `gaitkit plot curves` draws it).
pub(crate) fn curves(
    py: Python<'_>,
    c: &Cohort,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Report> {
    // `signs` is the figure's orientation (`--signs`), not a setting of the comparison.
    let kwargs = match kwargs {
        Some(d) => Some(d.copy()?),
        None => None,
    };
    let signs = match kwargs
        .as_ref()
        .map(|d| d.get_item("signs"))
        .transpose()?
        .flatten()
    {
        None => Signs::default(),
        Some(v) => {
            let text: String = v.extract().unwrap_or_default();
            match text.as_str() {
                "pig" => Signs::Pig,
                "paper" => Signs::Paper,
                _ => {
                    return Err(Fail::keyword(
                        "signs",
                        format!("signs={}: give \"pig\" or \"paper\"", v.repr()?),
                    )
                    .into_py(py))
                }
            }
        }
    };
    if let Some(d) = &kwargs {
        if d.contains("signs")? {
            d.del_item("signs")?;
        }
    }
    let options: CurvesOptions = settings("curves", kwargs.as_ref()).map_err(|f| f.into_py(py))?;
    let loaded = c.loaded();
    let built = cancellable(py, move |_| {
        let config = options.config(&loaded.study, Naming::Keywords)?;
        let report = loaded.clinic.curves(&config)?;
        let set = default_normative()?;
        let figures = curves_figures(&report, &set, signs)?;
        // The groups' figure as `plot curves` draws it (`curves`); a report that
        // compares no groups has none there, and its own is drawn.
        let svg = match figures.svgs.iter().find(|(n, _)| n == "curves") {
            Some((_, svg)) => svg.clone(),
            None => gait_pages::figures::to_svg(&CurvesFigure::from_report(&report, &set, signs))
                .map_err(|e| Fail::study(format!("the curves figure: {}", chain(&e))))?,
        };
        let json = serde_json::to_value(&report)
            .map_err(|e| Fail::study(format!("internal: the report as data: {e}")))?;
        let tables = tables::curves_tables(&report);
        let mut b = Built::new(report, tables);
        b.variables = curve_variables(&json);
        b.svg = Some(svg);
        b.figures = figures;
        Ok(b)
    })?;
    Report::new(py, "curves", built)
}

/// Every figure `gaitkit plot curves` draws of `report` (`CurvesFigure::of_reports`,
/// `FieldFigure::of_reports`), as SVG, and the figure of each designs entry.
fn curves_figures(
    report: &gaitstats::analysis::CurvesReport,
    set: &gaitstats::normative::NormativeSet,
    signs: Signs,
) -> Result<Figures, Fail> {
    let reports = std::slice::from_ref(report);
    let curves = CurvesFigure::of_reports(reports, set, signs);
    let fields = FieldFigure::of_reports(reports);
    let mut svgs = Vec::new();
    for f in &curves {
        svgs.push(svg_of(f)?);
    }
    for f in &fields {
        svgs.push(svg_of(f)?);
    }
    let of_designs = report
        .designs
        .iter()
        .flatten()
        .map(|e| match (e.field(), e.paired()) {
            (Some(d), _) => FieldFigure::index_of(&fields, d).map(|k| curves.len() + k),
            (None, Some(d)) => CurvesFigure::design_index(&curves, d),
            (None, None) => None,
        })
        .collect();
    Ok(Figures { svgs, of_designs })
}

/// A figure's file stem and SVG.
fn svg_of<F: Figure>(f: &F) -> Result<(String, String), Fail> {
    let svg = gait_pages::figures::to_svg(f)
        .map_err(|e| Fail::study(format!("the figure {}: {}", f.name(), chain(&e))))?;
    Ok((f.name().to_owned(), svg))
}

/// `gaitkit summary`: the model swept on every core beside the clinic; Ctrl-C is
/// looked for between the muscle conditions' sweeps.
pub(crate) fn summary(
    py: Python<'_>,
    c: &Cohort,
    posture_set: String,
    set: Vec<(String, String)>,
    postures: Option<PathBuf>,
) -> PyResult<Report> {
    let overrides: Vec<Override> = set.iter().map(|(n, v)| Override::new(n, v)).collect();
    let (parameters, library) = sim::model_inputs(&overrides, postures.as_deref())
        .map_err(|e| model_fail(&e).into_py(py))?;
    let loaded = c.loaded();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let built = cancellable(py, move |cancel| {
        let model = gait_study::summary::ModelInputs {
            parameters,
            postures: &library,
            posture_set: &posture_set,
            threads,
        };
        let report = gait_study::summary::run_until(
            &loaded.study,
            &loaded.clinic,
            loaded.data.clone(),
            &model,
            || !cancel.load(Ordering::Relaxed),
        )?;
        let tables = tables::summary_tables(&report);
        Ok(Built::new(report, tables))
    })?;
    Report::new(py, "summary", built)
}

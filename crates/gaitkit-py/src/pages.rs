//! The single-patient page from Python: `Cohort.patient(...)` →
//! `pygaitkit.PatientReport`.
//!
//! `patient_page` makes the calls `gaitkit patient` makes, in the same order and with
//! the same values: the normative set (`NormativeTable::schwartz2008` or `::read`,
//! then `at_speed`), `gait_study::patient::PatientPage::build` on the cohort's legs
//! table and kinematics files, `gait_pages::patient::html` with the shipped-sample
//! mark when the legs are the shipped sample's. So the page is the CLI's, byte for
//! byte, for the same inputs. The page reads its tables from their files (it chooses
//! the patient's visits and trials from them, not from the cohort the criteria
//! leave); a cohort made from data frames gives the page of its own tables
//! (`PatientPage::from_tables`: every leg of the legs table, each leg's mean curves;
//! no trial overlay, since such a cohort keeps no trials).
//!
//! The scores (each GVS, each leg's GPS, the overall GPS) come from the page's
//! visits, and the Movement Analysis Profile figure is the page's own
//! (`gait_pages::patient::map_figure`), as SVG.

use std::path::PathBuf;

use gait_pages::figures::curves::Signs;
use gait_pages::report::ReportRequest;
use gait_study::patient::{PatientError, PatientPage, PatientPageRequest};
use gait_study::{CurvesOptions, Naming};
use gaitstats::analysis::CurveMethod;
use gaitstats::indices::GPS_VARIABLES;
use gaitstats::normative::{NormativeSet, NormativeTable, DEFAULT_SPEED};
use gaitstats::stats::Alpha;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use triceps_sim::{PostureLibrary, Side};

use crate::cohort::{cancellable, Cohort};
use crate::errors::{chain, detached, Fail, FRAME_PREFIX};
use crate::model::py_str;

/// A patient page's error as the Python exception: a file's is an input error where
/// it points, a visit or condition the page does not know names its keyword.
fn patient_fail(e: PatientError) -> Fail {
    let message = chain(&e);
    match e {
        PatientError::Legs(inner)
        | PatientError::KinematicsFiles(inner)
        | PatientError::Kinematics(inner) => Fail::from(*inner),
        PatientError::VisitDate { ref value, .. } | PatientError::NoSuchVisit { ref value, .. } => {
            Fail::keyword("visits", format!("visits={}: {message}", py_str(value)))
        }
        PatientError::NoSuchCondition { ref condition, .. } => Fail::keyword(
            "conditions",
            format!("conditions={}: {message}", py_str(condition)),
        ),
        PatientError::NoConditionColumn { .. } => {
            Fail::keyword("conditions", format!("conditions: {message}"))
        }
        _ => Fail::study(message),
    }
}

/// The normative set `normative` (a table file; the shipped Schwartz 2008 table when
/// `None`) at `speed` (the default speed when `None`), as `--normative` and
/// `--speed` choose it.
fn normative_set(
    normative: Option<&std::path::Path>,
    speed: Option<String>,
) -> Result<NormativeSet, Fail> {
    let speed = speed.unwrap_or_else(|| DEFAULT_SPEED.to_owned());
    let table = match normative {
        Some(path) => NormativeTable::read(path).map_err(Fail::from)?,
        None => NormativeTable::schwartz2008()
            .map_err(|e| Fail::study(format!("the shipped normative table: {}", chain(&e))))?,
    };
    table
        .at_speed(&speed)
        .map_err(|e| Fail::keyword("speed", format!("speed={}: {}", py_str(&speed), chain(&e))))
}

/// One row per score: visit, side (`L`, `R`, or `both` for the overall GPS),
/// variable (a kinematics column's name, `gps` or `overall_gps`), score (deg).
fn score_columns<'py>(py: Python<'py>, page: &PatientPage) -> PyResult<Bound<'py, PyDict>> {
    let (mut visit, mut side, mut variable, mut score) = (vec![], vec![], vec![], vec![]);
    for v in &page.visits {
        for (s, code) in [(0, "L"), (1, "R")] {
            if v.legs[s].is_none() {
                continue;
            }
            for c in GPS_VARIABLES {
                visit.push(v.name());
                side.push(code);
                variable.push(c.name().to_owned());
                score.push(v.scores(s).and_then(|x| x.gvs(c)));
            }
            visit.push(v.name());
            side.push(code);
            variable.push("gps".to_owned());
            score.push(v.gps(s));
        }
        visit.push(v.name());
        side.push("both");
        variable.push("overall_gps".to_owned());
        score.push(v.overall());
    }
    let d = PyDict::new(py);
    d.set_item("visit", visit)?;
    d.set_item("side", side)?;
    d.set_item("variable", variable)?;
    d.set_item("score_deg", score)?;
    Ok(d)
}

/// The patient page of `patient` from the cohort's files: `(html, scores, map_svg)`
/// — the page as `gaitkit patient` writes it, the scores as columns, the Movement
/// Analysis Profile as SVG.
#[pyfunction]
#[pyo3(signature = (cohort, patient, visits, conditions, normative, speed, spatiotemporal, trials, gdi_controls=None, gdi_basis=None))]
#[allow(clippy::too_many_arguments)]
fn patient_page<'py>(
    py: Python<'py>,
    cohort: Bound<'py, Cohort>,
    patient: String,
    visits: Vec<String>,
    conditions: Vec<String>,
    normative: Option<PathBuf>,
    speed: Option<String>,
    spatiotemporal: Option<PathBuf>,
    trials: bool,
    gdi_controls: Option<PathBuf>,
    gdi_basis: Option<PathBuf>,
) -> PyResult<(String, Bound<'py, PyDict>, String)> {
    let c = cohort.get();
    let note = c.data_note();
    let from_frames = note.legs.starts_with(FRAME_PREFIX)
        || note.kinematics.iter().any(|k| k.starts_with(FRAME_PREFIX));
    // The request's other fields (when the library adds some) keep their defaults:
    // the CLI's without those flags.
    #[allow(clippy::needless_update)]
    let request = PatientPageRequest {
        patient,
        legs: PathBuf::from(&note.legs),
        kinematics: note.kinematics.clone(),
        visits,
        conditions,
        spatiotemporal,
        trials,
        gdi_controls,
        gdi_basis,
        ..Default::default()
    };
    let loaded = c.loaded();
    let inputs = if c.shipped_sample() {
        gait_pages::patient::Inputs::ShippedSample
    } else {
        gait_pages::patient::Inputs::Given
    };
    let (page, html, map) = detached(py, move || {
        let set = normative_set(normative.as_deref(), speed)?;
        let page = if from_frames {
            // The cohort's own tables (a spatiotemporal file given here is read).
            let st = match &request.spatiotemporal {
                Some(path) => Some(
                    gaitstats::SpatiotemporalTable::read(path)
                        .map_err(|e| patient_fail(PatientError::Spatiotemporal(Box::new(e))))?,
                ),
                None => loaded.clinic.spatiotemporal.clone(),
            };
            PatientPage::from_tables(
                &request,
                &loaded.clinic.legs,
                &loaded.clinic.kinematics,
                st.as_ref(),
                &set,
            )
        } else {
            PatientPage::build(&request, &set)
        }
        .map_err(patient_fail)?;
        let pages_fail = |e: gait_pages::PagesError| Fail::study(chain(&e));
        let html = gait_pages::patient::html(&page, env!("CARGO_PKG_VERSION"), inputs)
            .map_err(pages_fail)?;
        let map = gait_pages::figures::to_svg(&gait_pages::patient::map_figure(&page))
            .map_err(pages_fail)?;
        Ok((page, html, map))
    })?;
    Ok((html, score_columns(py, &page)?, map))
}

/// The study's report page (`gaitkit report`), as `gait_pages::report::ReportRequest`
/// builds it for the CLI: the curves at `alpha` and `method`, the model on
/// `posture_set` and `side` when the study asks for it, a sensitivity study beside the
/// summary, the normal band of `normative` at `speed`, the curves drawn in `signs`.
/// Ctrl-C stops it between steps.
#[pyfunction]
#[pyo3(signature = (cohort, alpha, method, posture_set, side, sensitivity, normative, speed, signs))]
#[allow(clippy::too_many_arguments)]
fn report_page(
    py: Python<'_>,
    cohort: Bound<'_, Cohort>,
    alpha: f64,
    method: String,
    posture_set: String,
    side: String,
    sensitivity: Option<PathBuf>,
    normative: Option<PathBuf>,
    speed: Option<String>,
    signs: String,
) -> PyResult<String> {
    let fail = |f: Fail| f.into_py(py);
    Alpha::new(alpha).map_err(|e| fail(Fail::keyword("alpha", format!("alpha={alpha}: {e}"))))?;
    let method: CurveMethod = method.parse().map_err(|e: String| {
        fail(Fail::keyword(
            "method",
            format!("method={}: {e}", py_str(&method)),
        ))
    })?;
    let side = match side.as_str() {
        "R" | "r" | "right" => Side::Right,
        "L" | "l" | "left" => Side::Left,
        _ => {
            return Err(fail(Fail::keyword(
                "side",
                format!("side={}: give \"R\" or \"L\"", py_str(&side)),
            )))
        }
    };
    let signs = match signs.as_str() {
        "pig" => Signs::Pig,
        "paper" => Signs::Paper,
        _ => {
            return Err(fail(Fail::keyword(
                "signs",
                format!("signs={}: give \"pig\" or \"paper\"", py_str(&signs)),
            )))
        }
    };
    let set = PostureLibrary::builtin()
        .map_err(|e| Fail::study(format!("the built-in postures: {}", chain(&e))))
        .and_then(|l| {
            l.set(&posture_set).cloned().map_err(|e| {
                Fail::keyword(
                    "posture_set",
                    format!("posture_set={}: {}", py_str(&posture_set), chain(&e)),
                )
            })
        })
        .map_err(fail)?;
    let loaded = cohort.get().loaded();
    cancellable(py, move |cancel| {
        let normal = normative_set(normative.as_deref(), speed)?;
        let curves = CurvesOptions {
            alpha,
            method,
            ..CurvesOptions::default()
        };
        let request = ReportRequest {
            version: env!("CARGO_PKG_VERSION"),
            study: &loaded.study,
            clinic: &loaded.clinic,
            data: &loaded.data,
            title_suffix: "",
            normal: &normal,
            signs,
            curves: &curves,
            naming: Naming::Keywords,
            posture_set: &set,
            side,
            sensitivity: sensitivity.as_deref(),
        };
        request
            .html(&mut |_| !cancel.load(Ordering::Relaxed))
            .map_err(|e| match e {
                gait_pages::PagesError::Sensitivity(inner) => {
                    Fail::keyword("sensitivity", format!("sensitivity: {}", chain(&inner)))
                }
                gait_pages::PagesError::SensitivityWithoutModel { .. } => {
                    Fail::keyword("sensitivity", format!("sensitivity: {}", chain(&e)))
                }
                e => Fail::study(chain(&e)),
            })
    })
}

/// Registers the pages' functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(patient_page, m)?)?;
    m.add_function(wrap_pyfunction!(report_page, m)?)?;
    Ok(())
}

//! The per-leg parameter table as the CLI's `params` writes it and the Python package
//! returns it: the windows it covers and its CSV (one row per included leg).

use gaitstats::analysis::AnalysisConfig;
use gaitstats::indices::GPS_VARIABLES;
use gaitstats::normative::NormativeSet;
use gaitstats::{ParamTable, Parameter, Window};

use crate::clinical::ClinicalData;
use crate::study::Study;
use crate::table_model::{Cell, Table};

/// The gait indices of the parameter table could not be computed (a variable the
/// normative set lacks, as the cause).
#[derive(Debug, thiserror::Error)]
#[error("the gait indices")]
pub struct GaitIndicesError {
    /// Why the scores could not be computed.
    #[source]
    pub source: gaitstats::Error,
}

/// The per-leg parameter table of the included legs: every parameter over `windows`
/// (e.g. [`windows`] and the caller's), each leg's Gait Profile Score and Gait
/// Variable Scores against `normative`, and the spatiotemporal parameters when the
/// clinic has a spatiotemporal table.
pub fn table(
    clinic: &ClinicalData,
    windows: &[Window],
    normative: &NormativeSet,
) -> Result<ParamTable, GaitIndicesError> {
    table_with_gdi(clinic, windows, normative, None)
}

/// [`table`] with the GDI scored against `gdi` instead of the clinic's controls
/// (`None`: the clinic's, if any).
pub fn table_with_gdi(
    clinic: &ClinicalData,
    windows: &[Window],
    normative: &NormativeSet,
    gdi: Option<&gaitstats::gdi::GdiControls>,
) -> Result<ParamTable, GaitIndicesError> {
    let mut table = ParamTable::compute(&clinic.cohort, &clinic.kinematics, windows)
        .with_gait_indices(&clinic.kinematics, normative)
        .map_err(|source| GaitIndicesError { source })?;
    if let Some(st) = &clinic.spatiotemporal {
        table = table.with_spatiotemporal(st);
    }
    if let Some(controls) = gdi.or(clinic.gdi_controls.as_ref()) {
        table = table
            .with_gdi(&clinic.kinematics, controls)
            .map_err(|source| GaitIndicesError { source })?;
    }
    Ok(table)
}

/// Adds the measured windows `keys` (`swing:max`, `foot_off`; [`gaitstats::measure`])
/// to the study's windows, so that the parameter table has every parameter measured
/// over them (and the data are read with each trial's curves). An unknown window or
/// measure is an error naming it.
pub fn add_measures(study: &mut Study, keys: &[String]) -> Result<(), String> {
    let windows = &mut study.analysis_config_mut().windows;
    for k in keys {
        gaitstats::measure::resolve_window(k, windows).map_err(|e| format!("`{k}`: {e}"))?;
    }
    Ok(())
}

/// The windows of the parameter table: the standard ones, then the study's own.
pub fn windows(study: &Study) -> Vec<Window> {
    let builtin = AnalysisConfig::study_windows();
    let mut base = Window::defaults();
    base.extend(
        study
            .analysis_config()
            .windows
            .iter()
            .filter(|w| !builtin.iter().any(|b| b.key() == w.key()))
            .cloned(),
    );
    base
}

/// The header: `patient_id, side, visit_date, [condition,] group, trials,
/// foot_off_pct`, then one column `<parameter>_<window>_<unit>` per parameter and
/// window, then with gait indices `normative, gps_deg, gps_ln_deg, gps_mean_curve_deg,
/// gvs_<variable>_deg, gvs_<variable>_mean_curve_deg` (per-cycle scores, then those of
/// the trial-averaged curve; docs/patient.md), then with a
/// spatiotemporal table one column `<parameter>_<unit>` per spatiotemporal parameter
/// (`cadence_steps_per_min`, `walking_speed_m_s`, …), then with GDI controls `gdi`.
/// A window with a measure other than its default names it before the unit
/// (`knee_flexion_swing_max_deg`, `knee_flexion_swing_argmax_pct`).
pub fn header(table: &ParamTable) -> Vec<String> {
    let mut header: Vec<String> = [
        "patient_id",
        "side",
        "visit_date",
        "group",
        "trials",
        "foot_off_pct",
    ]
    .into_iter()
    .map(String::from)
    .collect();
    if has_condition(table) {
        header.insert(3, "condition".to_owned());
    }
    for (p, win) in table.value_columns() {
        header.push(ParamTable::column_name(p, win));
    }
    if table.normative().is_some() {
        header.push("normative".to_owned());
        header.push("gps_deg".to_owned());
        header.push("gps_ln_deg".to_owned());
        header.push("gps_mean_curve_deg".to_owned());
        for c in GPS_VARIABLES {
            header.push(format!("gvs_{}_deg", c.name()));
        }
        for c in GPS_VARIABLES {
            header.push(format!("gvs_{}_mean_curve_deg", c.name()));
        }
    }
    for s in table.spatiotemporal() {
        let p = Parameter::Spatiotemporal(*s);
        header.push(format!("{}_{}", p.name(), p.unit_tag()));
    }
    if table.gdi().is_some() {
        header.push("gdi".to_owned());
    }
    header
}

fn has_condition(table: &ParamTable) -> bool {
    table.legs().iter().any(|l| l.key.condition.is_some())
}

/// The rows as typed cells, in [`header`]'s order: numbers at full precision (an
/// empty number where missing), the leg's names as text.
pub fn cells(table: &ParamTable) -> Vec<Vec<Cell>> {
    let with_condition = has_condition(table);
    let num = |v: Option<f64>| Cell::num(v, 2);
    table
        .legs()
        .iter()
        .map(|leg| {
            let mut row = vec![
                Cell::text(leg.key.patient_id.clone()),
                Cell::text(leg.key.side.to_string()),
                Cell::text(leg.key.visit_date.to_string()),
            ];
            if with_condition {
                row.push(Cell::text(leg.key.condition.clone().unwrap_or_default()));
            }
            row.extend([
                Cell::text(leg.group.clone()),
                Cell::Count(leg.trials),
                num(Some(leg.foot_off_pct)),
            ]);
            row.extend(table.row_values(leg).iter().map(|v| num(*v)));
            if let Some(n) = table.normative() {
                row.push(Cell::text(n));
                let scores = leg.scores.as_ref();
                row.push(num(scores.and_then(|s| s.gps())));
                row.push(num(scores.and_then(|s| s.gps_ln())));
                row.push(num(scores.and_then(|s| s.gps_mean_curve())));
                for c in GPS_VARIABLES {
                    row.push(num(scores.and_then(|s| s.gvs(c))));
                }
                for c in GPS_VARIABLES {
                    row.push(num(scores.and_then(|s| s.gvs_mean_curve(c))));
                }
            }
            for s in table.spatiotemporal() {
                let v = leg.spatiotemporal.as_ref().and_then(|m| m.get(*s));
                row.push(num(v));
            }
            if table.gdi().is_some() {
                row.push(num(leg.gdi));
            }
            row
        })
        .collect()
}

/// The rows as CSV text, in [`header`]'s order; empty = missing.
pub fn rows(table: &ParamTable) -> Vec<Vec<String>> {
    cells(table)
        .iter()
        .map(|r| r.iter().map(Cell::csv).collect())
        .collect()
}

/// The parameter table in the table model every exporter reads (named `params`; the
/// leg's patient, side and visit name its rows).
pub fn table_model(table: &ParamTable) -> Table {
    let mut t = Table::with_header("params", "Per-leg parameters", header(table));
    t.keys = Some(3);
    t.rows = cells(table);
    t
}

/// Writes the table as CSV.
pub fn write_csv<W: std::io::Write>(table: &ParamTable, out: W) -> csv::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(gait_core::spreadsheet::safe_cells(&header(table)))?;
    for row in rows(table) {
        w.write_record(gait_core::spreadsheet::safe_cells(&row))?;
    }
    w.flush()?;
    Ok(())
}

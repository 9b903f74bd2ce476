//! The tables of the curves report's F (and T²) designs: per design and variable
//! the field's degrees of freedom, smoothness, threshold and clusters, then the
//! post-hoc pairwise SPM{t} at the Šidák level, then the legs left out.

use gait_core::Side;
use gaitstats::analysis::{CurvesReport, FieldDesign, FieldDesignCurves};
use gaitstats::stats::spm::{FieldRecord, FieldStat, Method};

use super::curves::push_spm_rows;
use crate::table_model::{Cell, Table};

/// `anova1, group: a, b, c (barefoot)`: what an F design compares.
pub fn field_design_label(d: &FieldDesignCurves) -> String {
    if d.design == FieldDesign::HotellingPaired {
        let what = match d.conditions.as_slice() {
            [a, b] => format!("{a} − {b}"),
            [c] => format!("last − first visit ({c})"),
            _ => "last − first visit".to_owned(),
        };
        return format!("{}, {}: {what}", d.design.name(), d.groups.join(", "));
    }
    let what = match d.factors.as_slice() {
        [a, b] => {
            let levels = |f: &str| match f {
                "group" => d.groups.join(", "),
                "condition" => d.conditions.join(", "),
                _ => Side::BOTH.map(Side::letter).join(", "),
            };
            // What the legs are drawn from besides the two factors: the condition
            // of a design between legs, the groups pooled in a repeated one.
            let within = match (a.as_str(), d.conditions.as_slice()) {
                ("group", [c]) if b != "condition" => format!(" ({c})"),
                ("condition", _) => format!(" ({})", d.groups.join(", ")),
                _ => String::new(),
            };
            format!("{a} × {b}: {} × {}{within}", levels(a), levels(b))
        }
        [f] if f == "condition" => format!(
            "condition: {} ({})",
            d.conditions.join(", "),
            d.groups.join(", ")
        ),
        _ => {
            let cond = match d.conditions.as_slice() {
                [c] => format!(" ({c})"),
                _ => String::new(),
            };
            format!("group: {}{cond}", d.groups.join(", "))
        }
    };
    let effect = d
        .effect
        .as_ref()
        .map_or_else(String::new, |e| format!(" [{e}]"));
    let adjusted = if d.covariates.is_empty() {
        String::new()
    } else {
        format!(", adjusted for {}", d.covariates.join(", "))
    };
    format!("{}{effect}, {what}{adjusted}", d.design.name())
}

fn inference_text(rec: &FieldRecord) -> String {
    match (rec.inference, rec.permutations, rec.exhaustive) {
        (Method::Permutation, Some(n), Some(true)) => format!("all {n} permutations"),
        (Method::Permutation, Some(n), _) => format!(
            "{n} random permutations (seed {})",
            rec.seed.map_or_else(String::new, |s| s.to_string())
        ),
        (Method::Permutation, None, _) => "permutations".to_owned(),
        _ => "RFT".to_owned(),
    }
}

/// The F designs' tables (`spm_anova`, its post-hoc tests and legs left out), then
/// the T² designs' (`spm_hotelling`, `spm_hotelling_left_out`): empty without such
/// designs.
pub fn field_designs_tables(r: &CurvesReport) -> Vec<Table> {
    let mut out = stat_tables(r, FieldStat::F);
    out.extend(stat_tables(r, FieldStat::T2));
    out
}

/// The tables of the designs whose field is `stat`.
fn stat_tables(r: &CurvesReport, stat: FieldStat) -> Vec<Table> {
    let designs: Vec<&FieldDesignCurves> = r
        .designs
        .iter()
        .flatten()
        .filter_map(|e| e.field())
        .filter(|d| d.spm.stat == stat)
        .collect();
    if designs.is_empty() {
        return Vec::new();
    }
    let (name, title, left_name, left_title) = match stat {
        FieldStat::T2 => (
            "spm_hotelling",
            format!(
                "SPM{{T²}} of the study's Hotelling designs over the gait cycle (the variables tested together; one-tailed, alpha {}, unit: {})",
                r.alpha, r.unit
            ),
            "spm_hotelling_left_out",
            "Legs left out of the Hotelling designs over the cycle (never dropped silently)",
        ),
        _ => (
            "spm_anova",
            format!(
                "SPM{{F}} of the study's ANOVA designs over the gait cycle (one-tailed, alpha {}, unit: {})",
                r.alpha, r.unit
            ),
            "spm_anova_left_out",
            "Legs left out of the ANOVA designs over the cycle (never dropped silently)",
        ),
    };
    let mut t = Table::new(
        name,
        &title,
        &[
            "design / variable (n)",
            "statistic",
            "df1",
            "df2",
            "FWHM (% of cycle)",
            "threshold",
            "inference",
            "cluster start (% of cycle)",
            "cluster end (% of cycle)",
            "extent (% of cycle)",
            "p",
            "note",
        ],
    );
    let mut post = super::curves::spm_table(
        "spm_anova_post_hoc",
        "Post-hoc pairwise SPM{t} after each ANOVA (two-tailed, each at the Šidák level 1 − (1 − alpha)^(1/m) for its m comparisons)",
        "design / variable: a − b (alpha)",
    );
    let mut left = Table::new(
        left_name,
        left_title,
        &[
            "design / variable",
            "patient_id",
            "side",
            "visit_date",
            "condition",
            "reason",
        ],
    );
    for d in designs {
        let label = format!(
            "{} / {} ({})",
            field_design_label(d),
            d.variables
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(" + "),
            d.n
        );
        let rec = &d.spm;
        let head = || -> Vec<Cell> {
            vec![
                label.clone().into(),
                rec.stat.name().into(),
                Cell::num(rec.df.map(|x| x[0]), 0),
                Cell::num(rec.df.map(|x| x[1]), 2),
                Cell::num(rec.fwhm, 2),
                Cell::num(rec.threshold, 3),
                inference_text(rec).into(),
            ]
        };
        let warning = rec
            .warning
            .as_ref()
            .map(|w| format!("WARNING: {}. What to do: {}.", w.reason, w.what_to_do))
            .or_else(|| rec.note.clone());
        if rec.clusters.is_empty() {
            let mut row = head();
            row.extend([
                Cell::num(None, 1),
                Cell::num(None, 1),
                Cell::num(None, 1),
                Cell::p(None),
            ]);
            let note = match (&warning, &rec.reason) {
                (Some(w), _) => w.clone(),
                (None, Some(r)) => r.clone(),
                (None, None) => format!(
                    "no cluster: {} stays below the threshold over the whole cycle",
                    rec.stat.name()
                ),
            };
            row.push(note.into());
            t.push(row);
        }
        for c in &rec.clusters {
            let mut row = head();
            row.extend([
                Cell::num(Some(c.start_pct), 1),
                Cell::num(Some(c.end_pct), 1),
                Cell::num(Some(c.extent_pct), 1),
                Cell::p(Some(c.p)),
                warning.clone().unwrap_or_default().into(),
            ]);
            t.push(row);
        }
        for ph in &d.post_hoc {
            push_spm_rows(
                &mut post,
                &format!("{label}: {} − {} (alpha {:.4})", ph.a, ph.b, ph.alpha),
                &ph.spm,
            );
        }
        for l in &d.left_out {
            left.push(vec![
                label.clone().into(),
                l.patient_id.clone().into(),
                l.side.to_string().into(),
                l.visit_date.to_string().into(),
                l.condition.clone().unwrap_or_default().into(),
                l.reason.clone().into(),
            ]);
        }
    }
    let mut out = vec![t];
    if !post.rows.is_empty() {
        out.push(post);
    }
    if !left.rows.is_empty() {
        out.push(left);
    }
    out
}

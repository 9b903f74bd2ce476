//! The normality of each curve design's residuals over the cycle (when asked:
//! `--normality`, `[analysis] normality = true`): one table, a row per design and
//! variable (and per cluster of non-normal residuals), beside the designs' own.

use gaitstats::analysis::CurvesReport;
use gaitstats::stats::spm::FieldRecord;

use super::curves::design_label;
use super::curves_anova::field_design_label;
use crate::table_model::{Cell, Table};

/// Every design's normality record with its label, in the report's order.
fn records(r: &CurvesReport) -> Vec<(String, &FieldRecord)> {
    let mut out = Vec::new();
    let ab = format!(
        "{} − {}",
        r.group_a.as_deref().unwrap_or_default(),
        r.group_b.as_deref().unwrap_or_default()
    );
    for v in &r.variables {
        if let Some(n) = v.spm.as_ref().and_then(|s| s.normality.as_ref()) {
            out.push((format!("two-sample {ab} / {}", v.variable), n));
        }
    }
    for g in r.regressions.iter().flatten() {
        if let Some(n) = &g.spm.normality {
            out.push((
                format!("regression on {}, {} / {}", g.x, g.group, g.variable),
                n,
            ));
        }
    }
    for e in r.designs.iter().flatten() {
        if let Some(d) = e.paired() {
            if let Some(n) = &d.spm.normality {
                out.push((format!("{} / {}", design_label(d), d.variable), n));
            }
        }
        if let Some(d) = e.field() {
            if let Some(n) = &d.normality {
                let vars: Vec<&str> = d.variables.iter().map(|v| v.name()).collect();
                out.push((
                    format!("{} / {}", field_design_label(d), vars.join(" + ")),
                    n,
                ));
            }
        }
    }
    out
}

/// The normality table (empty when no design carries a normality record).
pub fn normality_tables(r: &CurvesReport) -> Vec<Table> {
    let recs = records(r);
    if recs.is_empty() {
        return Vec::new();
    }
    let mut t = Table::new(
        "spm_normality",
        &format!(
            "Normality of each design's residuals over the gait cycle (D'Agostino–Pearson K² at each sample, spm1d's normality.k2; random field theory on the χ²(2) field, alpha {})",
            r.alpha
        ),
        &[
            "design / variable",
            "FWHM (% of cycle)",
            "threshold K²*",
            "max K²",
            "cluster start (% of cycle)",
            "cluster end (% of cycle)",
            "p",
            "note",
        ],
    );
    for (label, rec) in recs {
        let max = rec
            .z
            .as_ref()
            .map(|z| z.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let head = || -> Vec<Cell> {
            vec![
                label.clone().into(),
                Cell::num(rec.fwhm, 2),
                Cell::num(rec.threshold, 3),
                Cell::num(max, 3),
            ]
        };
        if rec.clusters.is_empty() {
            let mut row = head();
            row.extend([Cell::num(None, 1), Cell::num(None, 1), Cell::p(None)]);
            let note = match &rec.reason {
                Some(reason) => format!("not tested: {reason}"),
                None => "no evidence against normal residuals anywhere in the cycle".to_owned(),
            };
            row.push(note.into());
            t.push(row);
        }
        for c in &rec.clusters {
            let mut row = head();
            row.extend([
                Cell::num(Some(c.start_pct), 1),
                Cell::num(Some(c.end_pct), 1),
                Cell::p(Some(c.p)),
                "residuals not normal here: read the permutation inference (--method spm-perm) beside the parametric one".into(),
            ]);
            t.push(row);
        }
    }
    vec![t]
}

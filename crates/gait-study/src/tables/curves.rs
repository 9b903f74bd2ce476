//! The curves' tables: toe-off, the SPM{t} clusters and regressions, the paired
//! designs over the cycle, the uncorrected stretches and every sample.

use gaitstats::analysis::{CurveMethod, CurvesReport};
use gaitstats::stats::spm::SpmRecord;
use gaitstats::stats::Variance;

use super::{note, skipped_table};
use crate::table_model::{Cell, Table};

/// Toe-off per group.
pub fn toe_off_table(r: &CurvesReport) -> Table {
    let mut toe = Table::new(
        "toe_off",
        "Mean toe-off per group",
        &[
            "group",
            "n",
            "toe-off mean (% of cycle)",
            "SD (% of cycle)",
            "SEM (% of cycle)",
            "note",
        ],
    );
    for t in &r.toe_off {
        toe.push(vec![
            t.group.clone().into(),
            t.stats.n.into(),
            Cell::num(t.stats.mean, 1),
            Cell::num(t.stats.sd, 1),
            Cell::num(t.stats.sem, 1),
            t.stats.reason.clone().unwrap_or_default().into(),
        ]);
    }
    toe
}

/// The t-test's name as a clinician reads it.
fn test_name(v: gaitstats::stats::Variance) -> &'static str {
    match v {
        gaitstats::stats::Variance::Welch => "Welch's",
        _ => "Student's",
    }
}

/// Where the groups differ: one row per variable (n, the SPM{t} clusters with their
/// p, and the uncorrected pointwise stretches).
pub fn curves_table(r: &CurvesReport) -> Table {
    let spm = r.method != CurveMethod::Pointwise;
    let (group_a, group_b) = groups(r);
    let title = if spm {
        format!(
            "Where {} and {} differ over the gait cycle: SPM{{t}} clusters ({}, alpha {}, {}) and, uncorrected, the pointwise {} t-tests with p < {}",
            group_a,
            group_b,
            spm_method_label(r.method, r.test),
            r.alpha,
            if r.two_tailed { "two-tailed" } else { "one-tailed" },
            test_name(r.test),
            r.alpha
        )
    } else {
        format!(
            "Where {} and {} differ over the gait cycle (pointwise {} t-tests, p < {}, uncorrected)",
            group_a,
            group_b,
            test_name(r.test),
            r.alpha
        )
    };
    let mut header = vec!["variable", "unit", "n a", "n b"];
    if spm {
        header.push("SPM{t} clusters (% of cycle, p)");
    }
    header.push("uncorrected stretches (% of cycle)");
    let mut t = Table::new("curves", &title, &header);
    for v in &r.variables {
        let stretches: Vec<String> = v
            .stretches
            .iter()
            .map(|s| format!("{}–{}", s.start_pct(), s.end_pct()))
            .collect();
        let mut row: Vec<Cell> = vec![
            v.variable.name().into(),
            v.unit.into(),
            v.n_a.into(),
            v.n_b.into(),
        ];
        if let (true, Some(rec)) = (spm, &v.spm) {
            let clusters: Vec<String> = rec
                .clusters
                .iter()
                .map(|c| {
                    format!(
                        "{:.1}–{:.1} (p {})",
                        c.start_pct,
                        c.end_pct,
                        Cell::p(Some(c.p)).display()
                    )
                })
                .collect();
            let mut text = if clusters.is_empty() {
                rec.reason.clone().unwrap_or_else(|| "none".into())
            } else {
                clusters.join(", ")
            };
            if let Some(w) = warning_text(rec) {
                text = format!("{text} — {w}");
            }
            row.push(text.into());
        } else if spm {
            row.push("".into());
        }
        row.push(
            if stretches.is_empty() {
                v.reason.clone().unwrap_or_else(|| "none".into())
            } else {
                stretches.join(", ")
            }
            .into(),
        );
        t.push(row);
    }
    t
}

/// The compared groups' names (empty when the groups are not compared).
fn groups(r: &CurvesReport) -> (&str, &str) {
    (
        r.group_a.as_deref().unwrap_or_default(),
        r.group_b.as_deref().unwrap_or_default(),
    )
}

/// An SPM record's warning as a table's note: `WARNING: <reason>. What to do: …`.
/// The small-sample note follows it (or stands alone).
pub fn warning_text(rec: &SpmRecord) -> Option<String> {
    let warning = rec
        .warning
        .as_ref()
        .map(|w| format!("WARNING: {}. What to do: {}.", w.reason, w.what_to_do));
    match (warning, &rec.note) {
        (Some(w), Some(n)) => Some(format!("{w} {n}.")),
        (None, Some(n)) => Some(format!("{n}.")),
        (w, None) => w,
    }
}

/// `random field theory` and the like.
fn spm_method_label(method: CurveMethod, test: Variance) -> String {
    match (method, test) {
        (CurveMethod::Spm, Variance::Welch) => "random field theory, unequal variances".into(),
        (CurveMethod::Spm, _) => "random field theory".into(),
        (CurveMethod::SpmPermutation, _) => "permutation inference".into(),
        _ => "uncorrected pointwise".into(),
    }
}

pub(super) fn spm_table(name: &str, title: &str, first: &str) -> Table {
    Table::new(
        name,
        title,
        &[
            first,
            "df",
            "FWHM (% of cycle)",
            "t*",
            "inference",
            "cluster start (% of cycle)",
            "cluster end (% of cycle)",
            "extent (% of cycle)",
            "sign",
            "p",
            "note",
        ],
    )
}

/// One row per cluster of an SPM record, or one row saying there is none.
pub(super) fn push_spm_rows(t: &mut Table, label: &str, rec: &SpmRecord) {
    let inference = match (rec.permutations, rec.exhaustive) {
        (Some(n), Some(true)) => format!("all {n} permutations"),
        (Some(n), _) => format!(
            "{n} random permutations (seed {})",
            rec.seed.map_or_else(String::new, |s| s.to_string())
        ),
        _ => "RFT".to_owned(),
    };
    // FWHM is in samples: one sample is 1 % of the cycle on the 101-sample grid.
    let head = || -> Vec<Cell> {
        vec![
            label.into(),
            Cell::num(rec.df.map(|d| d[1]), 2),
            Cell::num(rec.fwhm, 2),
            Cell::num(rec.threshold, 3),
            inference.clone().into(),
        ]
    };
    let warning = warning_text(rec);
    if rec.clusters.is_empty() {
        let mut row = head();
        row.extend([Cell::num(None, 1), Cell::num(None, 1), Cell::num(None, 1)]);
        row.extend(["".into(), Cell::p(None)]);
        // The warning restates a zero-variance reason with what to do: it stands alone.
        let note = match (&warning, &rec.reason) {
            (Some(w), _) => w.clone(),
            (None, Some(r)) => r.clone(),
            (None, None) => "no cluster: |t| stays below t* over the whole cycle".into(),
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
            if c.sign > 0 { "+" } else { "−" }.into(),
            Cell::p(Some(c.p)),
            warning.clone().unwrap_or_default().into(),
        ]);
        t.push(row);
    }
}

/// A paired curve design as a label: `paired by condition, hemiplegia: barefoot − afo`.
pub fn design_label(d: &gaitstats::analysis::DesignCurves) -> String {
    let kind = match d.by {
        "left_right" => "left–right".to_owned(),
        by => format!("paired by {by}"),
    };
    let condition = match (d.by, &d.condition_a) {
        ("condition", _) | (_, None) => String::new(),
        (_, Some(c)) => format!(" ({c})"),
    };
    format!("{kind}, {}: {} − {}{condition}", d.group, d.a, d.b)
}

/// The study's paired designs over the cycle (empty without them): the SPM{t} of
/// a − b per design, group and variable, then the legs without their pair.
pub fn curve_designs_tables(r: &CurvesReport) -> Vec<Table> {
    let designs: Vec<&gaitstats::analysis::DesignCurves> = r
        .designs
        .iter()
        .flatten()
        .filter_map(|e| e.paired())
        .collect();
    if designs.is_empty() {
        return Vec::new();
    }
    let method = designs
        .first()
        .map(|d| match d.spm.inference {
            gaitstats::stats::spm::Method::Permutation => "permutation inference",
            _ => "random field theory",
        })
        .unwrap_or("random field theory");
    let mut t = spm_table(
        "spm_designs",
        &format!(
            "SPM{{t}} of the study's paired designs over the gait cycle (paired: a − b within each pair; {method}, alpha {}, {}, unit: {})",
            r.alpha,
            if r.two_tailed { "two-tailed" } else { "one-tailed" },
            r.unit
        ),
        "design / variable (n pairs)",
    );
    let mut unmatched = Table::new(
        "spm_designs_unmatched",
        "Legs without their pair in the paired designs over the cycle (never dropped silently)",
        &[
            "design",
            "patient_id",
            "side",
            "visit_date",
            "condition",
            "reason",
        ],
    );
    let mut listed: Vec<String> = Vec::new();
    for d in designs {
        let label = design_label(d);
        push_spm_rows(
            &mut t,
            &format!(
                "{label} / {} ({}{})",
                d.variable,
                d.n_pairs,
                if d.unmatched.is_empty() {
                    String::new()
                } else {
                    format!("; {} unmatched", d.unmatched.len())
                }
            ),
            &d.spm,
        );
        if !listed.contains(&label) {
            for u in &d.unmatched {
                unmatched.push(vec![
                    label.clone().into(),
                    u.patient_id.clone().into(),
                    u.side.to_string().into(),
                    u.visit_date.to_string().into(),
                    u.condition.clone().unwrap_or_default().into(),
                    u.reason.clone().into(),
                ]);
            }
            listed.push(label);
        }
    }
    let mut out = vec![t];
    if !unmatched.rows.is_empty() {
        out.push(unmatched);
    }
    out
}

/// Toe-off, the SPM{t} clusters (and regressions, and the study's paired designs),
/// the uncorrected stretches, then one table per variable with every sample.
pub fn curves_tables(r: &CurvesReport) -> Vec<Table> {
    let (a, b) = groups(r);
    if r.group_a.is_none() {
        let mut out = curve_designs_tables(r);
        out.extend(super::curves_anova::field_designs_tables(r));
        out.extend(super::normality::normality_tables(r));
        out.extend(skipped_table(&r.skipped));
        return out;
    }
    let mut spm_tables = Vec::new();
    if r.method != CurveMethod::Pointwise {
        let mut spm = spm_table(
            "spm_clusters",
            &format!(
                "SPM{{t}} clusters ({a} − {b}, {}, alpha {}, {}, unit: {})",
                spm_method_label(r.method, r.test),
                r.alpha,
                if r.two_tailed {
                    "two-tailed"
                } else {
                    "one-tailed"
                },
                r.unit
            ),
            "variable",
        );
        for v in &r.variables {
            if let Some(rec) = &v.spm {
                push_spm_rows(&mut spm, v.variable.name(), rec);
            }
        }
        spm_tables.push(spm);
        if let Some(regs) = &r.regressions {
            let x = regs.first().map(|g| g.x.as_str()).unwrap_or_default();
            let mut t = spm_table(
                "spm_regressions",
                &format!("SPM{{t}} of each curve regressed on {x}, per group (slope; n legs)"),
                "group / variable (n)",
            );
            for g in regs {
                push_spm_rows(
                    &mut t,
                    &format!("{} / {} ({})", g.group, g.variable, g.n),
                    &g.spm,
                );
            }
            spm_tables.push(t);
        }
    }
    spm_tables.extend(curve_designs_tables(r));
    spm_tables.extend(super::curves_anova::field_designs_tables(r));
    spm_tables.extend(super::normality::normality_tables(r));
    let mut stretches = Table::new(
        "stretches",
        &format!(
            "Uncorrected stretches where p < {} ({} t-test at each sample, not corrected for the ~100 tests; {a} vs {b}, unit: {})",
            r.alpha, r.test, r.unit
        ),
        &[
            "variable",
            "start (% of cycle)",
            "end (% of cycle)",
            "samples",
        ],
    );
    for v in &r.variables {
        for s in &v.stretches {
            stretches.push(vec![
                v.variable.to_string().into(),
                Cell::num(Some(s.start_pct()), 0),
                Cell::num(Some(s.end_pct()), 0),
                s.samples().into(),
            ]);
        }
    }
    let mut out = vec![toe_off_table(r)];
    out.extend(spm_tables);
    out.push(stretches);
    for v in &r.variables {
        let u = v.unit;
        let header = vec![
            "% of cycle".to_owned(),
            format!("n {a}"),
            format!("mean {a} ({u})"),
            format!("SEM {a} ({u})"),
            format!("n {b}"),
            format!("mean {b} ({u})"),
            format!("SEM {b} ({u})"),
            "t".to_owned(),
            "df".to_owned(),
            "p (uncorrected)".to_owned(),
            format!("p < {} (uncorrected)", r.alpha),
            "note".to_owned(),
        ];
        let title = format!(
            "{} ({u}): {} {a} vs {} {b}{}",
            v.variable,
            v.n_a,
            v.n_b,
            if v.patients_with_two_legs > 0 {
                format!(
                    "; {} patients with two legs entered as independent",
                    v.patients_with_two_legs
                )
            } else {
                String::new()
            }
        );
        let mut t = Table::with_header(&format!("curve_{}", v.variable), &title, header);
        for s in &v.samples {
            t.push(vec![
                Cell::num(Some(s.pct), 0),
                s.n_a.into(),
                Cell::num(s.mean_a, 2),
                Cell::num(s.sem_a, 2),
                s.n_b.into(),
                Cell::num(s.mean_b, 2),
                Cell::num(s.sem_b, 2),
                Cell::num(s.t, 3),
                Cell::num(s.df, 1),
                Cell::p(s.p),
                if s.significant { "yes" } else { "no" }.into(),
                s.reason.clone().unwrap_or_default().into(),
            ]);
        }
        if !v.left_out.is_empty() || v.reason.is_some() {
            t.title = format!("{} — {}", t.title, note(v.reason.as_deref(), &v.left_out));
        }
        out.push(t);
    }
    out.extend(skipped_table(&r.skipped));
    out
}

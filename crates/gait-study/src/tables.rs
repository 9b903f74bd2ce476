//! One table builder per report section. The CLI's text, Markdown and CSV outputs
//! and the HTML report all render these same tables (units in every header; the
//! paper's signs).

use gaitstats::analysis::{
    AnalysisReport, ComparisonDesign as Design, ComparisonRow, CurveMethod, CurvesReport, LeftOut,
    Skipped, Unmatched,
};
use gaitstats::cohort::CohortReport;
use gaitstats::stats::spm::SpmRecord;
use gaitstats::stats::Variance;
use triceps_sim::claims::ClaimVerdict;
use triceps_sim::{Angles, Muscle, RunResult};

use crate::summary::SummaryReport;
use crate::table::{Cell, Table};

/// Decimals for reading: 2 for angles (deg), 3 for kinetics (N·m/kg, W/kg).
fn decimals(unit: &str) -> usize {
    if unit == "deg" {
        2
    } else {
        3
    }
}

fn unit_slug(unit: &str) -> &'static str {
    match unit {
        "deg" => "deg",
        "N·m/kg" => "n_m_per_kg",
        "W/kg" => "w_per_kg",
        "% of cycle" => "pct_cycle",
        "s" => "s",
        "m" => "m",
        "m/s" => "m_per_s",
        "steps/min" => "steps_per_min",
        _ => "other",
    }
}

/// The reason a statistic is null, or which legs were left out.
pub fn note(reason: Option<&str>, left_out: &[LeftOut]) -> String {
    let mut parts = Vec::new();
    if let Some(r) = reason {
        parts.push(r.to_owned());
    }
    if !left_out.is_empty() {
        let legs: Vec<String> = left_out
            .iter()
            .map(|l| match &l.condition {
                Some(c) => format!("{} {} {} {c}", l.patient_id, l.side, l.visit_date),
                None => format!("{} {} {}", l.patient_id, l.side, l.visit_date),
            })
            .collect();
        parts.push(format!(
            "left out ({}): {}",
            left_out[0].reason,
            legs.join(", ")
        ));
    }
    parts.join("; ")
}

fn unmatched_note(unmatched: &[Unmatched]) -> String {
    if unmatched.is_empty() {
        return String::new();
    }
    let legs: Vec<String> = unmatched
        .iter()
        .map(|u| {
            let c = u
                .condition
                .as_deref()
                .map(|c| format!(" {c}"))
                .unwrap_or_default();
            format!(
                "{} {} {}{c} ({})",
                u.patient_id, u.side, u.visit_date, u.reason
            )
        })
        .collect();
    format!("unmatched: {}", legs.join(", "))
}

/// The flow, the groups and the removed legs.
pub fn cohort_tables(report: &CohortReport) -> Vec<Table> {
    let mut flow = Table::new(
        "cohort_flow",
        &format!(
            "Cohort flow: {} legs of {} patients in",
            report.legs_in, report.patients_in
        ),
        &["step", "criterion", "removed (legs)", "left (legs)"],
    );
    flow.push(vec![
        Cell::Count(0),
        "(legs in)".into(),
        "".into(),
        Cell::Count(report.legs_in),
    ]);
    for (i, s) in report.steps.iter().enumerate() {
        flow.push(vec![
            Cell::Count(i + 1),
            s.criterion.clone().into(),
            Cell::Count(s.removed_legs),
            Cell::Count(s.legs_left),
        ]);
    }
    let mut groups = Table::new(
        "cohort_groups",
        "Included, per group",
        &["group", "patients", "legs"],
    );
    for (g, c) in &report.groups {
        groups.push(vec![g.clone().into(), c.patients.into(), c.legs.into()]);
    }
    let with_condition = report.removed.iter().any(|r| r.condition.is_some());
    let mut header = vec!["patient_id", "side", "visit_date"];
    if with_condition {
        header.push("condition");
    }
    header.extend(["legs row", "criterion", "reason"]);
    let mut removed = Table::new(
        "cohort_removed",
        &format!("Removed legs and why ({})", report.removed.len()),
        &header,
    );
    for r in &report.removed {
        let detail = r
            .reason
            .strip_prefix(&format!("{}: ", r.criterion))
            .unwrap_or(&r.reason);
        let mut row: Vec<Cell> = vec![
            r.patient_id.clone().into(),
            r.side.to_string().into(),
            r.visit_date.to_string().into(),
        ];
        if with_condition {
            row.push(r.condition.clone().unwrap_or_default().into());
        }
        row.extend([r.row.into(), r.criterion.clone().into(), detail.into()]);
        removed.push(row);
    }
    vec![flow, groups, removed]
}

/// Settings and windows.
pub fn settings_tables(r: &AnalysisReport) -> Vec<Table> {
    let s = &r.settings;
    let mut settings = Table::new("settings", "Settings", &["setting", "value"]);
    settings.push(vec!["unit of analysis".into(), s.unit.to_string().into()]);
    settings.push(vec!["t-test".into(), s.test.to_string().into()]);
    let sp = match (s.permutations, s.seed) {
        (Some(m), Some(seed)) => format!(
            "{} (Monte-Carlo above n = 10: {m} permutations, seed {seed})",
            s.spearman_p
        ),
        _ => s.spearman_p.to_owned(),
    };
    settings.push(vec!["Spearman p".into(), sp.into()]);
    settings.push(vec!["p adjustment".into(), s.adjust.to_string().into()]);
    settings.push(vec![
        "confidence level".into(),
        Cell::num(Some(s.confidence_level), 2),
    ]);
    let mut windows = Table::new(
        "windows",
        "Windows (both ends included)",
        &["window", "span (% of cycle)"],
    );
    for w in &r.windows {
        windows.push(vec![w.name().into(), w.describe().into()]);
    }
    vec![settings, windows]
}

/// A descriptive's group, with its condition when the study has conditions.
fn group_in_condition(d: &gaitstats::analysis::DescriptiveRow) -> String {
    match &d.condition {
        Some(c) => format!("{} ({c})", d.group),
        None => d.group.clone(),
    }
}

/// Age and body mass (the rows without a window that are not leg-level parameters).
fn demographic(d: &gaitstats::analysis::DescriptiveRow) -> bool {
    d.window.is_none() && matches!(d.parameter.as_str(), "age_years" | "body_mass_kg")
}

/// Descriptives: one table per unit, then age and body mass.
pub fn descriptives_tables(r: &AnalysisReport) -> Vec<Table> {
    let mut out = Vec::new();
    let mut units: Vec<&str> = Vec::new();
    for d in &r.descriptives {
        if !demographic(d) && !units.contains(&d.unit) {
            units.push(d.unit);
        }
    }
    for u in units {
        let h = |name: &str| format!("{name} ({u})");
        let header = vec![
            "group".to_owned(),
            "parameter".to_owned(),
            "window".to_owned(),
            "n".to_owned(),
            h("mean"),
            h("SD"),
            h("SEM"),
            "note".to_owned(),
        ];
        let mut t = Table::with_header(
            &format!("descriptives_{}", unit_slug(u)),
            &format!("Descriptives per group, {u}"),
            header,
        );
        let dec = decimals(u);
        for d in r
            .descriptives
            .iter()
            .filter(|d| !demographic(d) && d.unit == u)
        {
            t.push(vec![
                group_in_condition(d).into(),
                d.parameter.clone().into(),
                d.window.clone().unwrap_or_default().into(),
                d.stats.n.into(),
                Cell::num(d.stats.mean, dec),
                Cell::num(d.stats.sd, dec),
                Cell::num(d.stats.sem, dec),
                note(d.stats.reason.as_deref(), &d.left_out).into(),
            ]);
        }
        out.push(t);
    }
    let mut demo = Table::new(
        "descriptives_demographics",
        "Age and body mass per group",
        &[
            "group", "quantity", "unit", "n", "mean", "SD", "SEM", "note",
        ],
    );
    for d in r.descriptives.iter().filter(|d| demographic(d)) {
        demo.push(vec![
            group_in_condition(d).into(),
            d.parameter.clone().into(),
            d.unit.into(),
            d.stats.n.into(),
            Cell::num(d.stats.mean, 1),
            Cell::num(d.stats.sd, 1),
            Cell::num(d.stats.sem, 1),
            note(d.stats.reason.as_deref(), &d.left_out).into(),
        ]);
    }
    out.push(demo);
    out
}

/// The correlations (Spearman or Pearson, per group and condition).
pub fn correlations_table(r: &AnalysisReport) -> Table {
    let with_condition = r.correlations.iter().any(|c| c.condition.is_some());
    let mut header = vec!["group"];
    if with_condition {
        header.push("condition");
    }
    header.extend([
        "window",
        "x (deg)",
        "y (deg)",
        "method",
        "n",
        "rho",
        "rho 95 % CI low",
        "rho 95 % CI high",
        "p",
        "p adjusted",
        "p method",
        "patients with two legs",
        "note",
    ]);
    let mut t = Table::new(
        "correlations",
        &format!(
            "Correlations (unit: {}; two-sided p; Pearson's r in the rho column where the method is pearson)",
            r.settings.unit
        ),
        &header,
    );
    for c in &r.correlations {
        let mut row: Vec<Cell> = vec![c.group.clone().into()];
        if with_condition {
            row.push(c.condition.clone().unwrap_or_default().into());
        }
        let method = c
            .stats
            .p_method
            .and_then(|m| serde_json::to_value(m).ok())
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        let reason = c.stats.reason.as_deref().or(c.stats.ci_reason.as_deref());
        let mut n = note(reason, &c.left_out);
        if let Some(small) = &c.stats.note {
            n = if n.is_empty() {
                small.clone()
            } else {
                format!("{small}; {n}")
            };
        }
        if let Some(d) = c
            .stats
            .p_detail
            .as_deref()
            .filter(|d| d.contains("conditional"))
        {
            n = if n.is_empty() {
                d.to_owned()
            } else {
                format!("{n}; {d}")
            };
        }
        row.extend([
            c.window.clone().unwrap_or_default().into(),
            c.x.to_string().into(),
            c.y.to_string().into(),
            c.method.name().into(),
            c.stats.n.into(),
            Cell::num(c.stats.rho, 3),
            Cell::num(c.stats.ci_low, 3),
            Cell::num(c.stats.ci_high, 3),
            Cell::p(c.stats.p),
            Cell::p(c.p_adjusted),
            method.into(),
            c.patients_with_two_legs.into(),
            n.into(),
        ]);
        t.push(row);
    }
    t
}

fn design_title(d: Design) -> &'static str {
    match d {
        Design::Unpaired => "Group comparisons (unpaired, a − b)",
        Design::Paired => "Paired comparisons (a − b within each leg)",
        Design::LeftRight => "Left–right comparisons (involved − other leg, paired)",
        _ => "Comparisons",
    }
}

fn design_slug(d: Design) -> &'static str {
    match d {
        Design::Unpaired => "comparisons",
        Design::Paired => "paired",
        Design::LeftRight => "left_right",
        _ => "comparisons_other",
    }
}

/// The comparisons: one table per design and unit.
pub fn comparisons_tables(r: &AnalysisReport) -> Vec<Table> {
    let mut out = Vec::new();
    let mut keys: Vec<(Design, &str)> = Vec::new();
    for c in &r.comparisons {
        if !keys.contains(&(c.design, c.unit)) {
            keys.push((c.design, c.unit));
        }
    }
    for (design, u) in keys {
        let rows: Vec<&ComparisonRow> = r
            .comparisons
            .iter()
            .filter(|c| c.design == design && c.unit == u)
            .collect();
        let with_condition = rows.iter().any(|c| c.condition_a.is_some());
        let paired = design != Design::Unpaired;
        let h = |name: &str| format!("{name} ({u})");
        let mut header: Vec<String> = vec!["parameter".into(), "window".into()];
        if paired {
            // a and b: the conditions, the visits, or the involved and the other leg.
            header.extend([
                "group".into(),
                "a".into(),
                "b".into(),
                "test".into(),
                "pairs".into(),
            ]);
        } else {
            header.extend(["group a".into(), "group b".into()]);
            if with_condition {
                header.push("condition".into());
            }
            header.extend(["test".into(), "n a".into(), "n b".into()]);
        }
        header.extend([
            h("mean a"),
            h("mean b"),
            h("difference a − b"),
            h("95 % CI low"),
            h("95 % CI high"),
            "t".into(),
            "df".into(),
            "statistic".into(),
            "p".into(),
            "p adjusted".into(),
            "p method".into(),
        ]);
        if !paired {
            header.push("Hedges' g".into());
        }
        header.extend(["patients with two legs".into(), "note".into()]);
        let name = format!("{}_{}", design_slug(design), unit_slug(u));
        let mut t = Table::with_header(
            &name,
            &format!("{} (unit: {}), {u}", design_title(design), r.settings.unit),
            header,
        );
        let dec = decimals(u);
        for c in rows {
            let s = &c.stats;
            let mut row: Vec<Cell> = vec![
                c.parameter.to_string().into(),
                c.window.clone().unwrap_or_default().into(),
            ];
            if paired {
                let a = c.condition_a.clone().unwrap_or_else(|| c.group_a.clone());
                let b = c.condition_b.clone().unwrap_or_else(|| c.group_b.clone());
                row.extend([
                    c.group.clone().unwrap_or_default().into(),
                    a.into(),
                    b.into(),
                    s.test.title().into(),
                    s.n_a.into(),
                ]);
            } else {
                row.extend([c.group_a.clone().into(), c.group_b.clone().into()]);
                if with_condition {
                    row.push(c.condition_a.clone().unwrap_or_default().into());
                }
                row.extend([s.test.title().into(), s.n_a.into(), s.n_b.into()]);
            }
            let mut n = note(s.reason.as_deref(), &c.left_out);
            for extra in [
                s.note.clone().unwrap_or_default(),
                unmatched_note(&c.unmatched),
            ] {
                if !extra.is_empty() {
                    n = if n.is_empty() {
                        extra
                    } else {
                        format!("{n}; {extra}")
                    };
                }
            }
            row.extend([
                Cell::num(s.mean_a, dec),
                Cell::num(s.mean_b, dec),
                Cell::num(s.mean_diff, dec),
                Cell::num(s.ci_low, dec),
                Cell::num(s.ci_high, dec),
                Cell::num(s.t(), 3),
                Cell::num(s.df, 1),
                Cell::num(s.statistic, 3),
                Cell::p(s.p),
                Cell::p(c.p_adjusted),
                s.p_method.clone().unwrap_or_default().into(),
            ]);
            if !paired {
                row.push(Cell::num(s.hedges_g, 3));
            }
            row.extend([c.patients_with_two_legs.into(), n.into()]);
            t.push(row);
        }
        out.push(t);
    }
    out
}

/// The statistics not run for lack of an input column.
pub fn skipped_table(skipped: &[Skipped]) -> Option<Table> {
    if skipped.is_empty() {
        return None;
    }
    let mut t = Table::new(
        "skipped",
        "Not run (input column absent)",
        &["kind", "what", "window", "reason"],
    );
    for s in skipped {
        t.push(vec![
            s.kind.into(),
            s.what.clone().into(),
            s.window.clone().unwrap_or_default().into(),
            s.reason.clone().into(),
        ]);
    }
    Some(t)
}

/// Every table of an analysis: settings, windows, descriptives, correlations,
/// comparisons, what was skipped.
pub fn analysis_tables(r: &AnalysisReport) -> Vec<Table> {
    let mut out = settings_tables(r);
    out.extend(descriptives_tables(r));
    out.push(correlations_table(r));
    out.extend(comparisons_tables(r));
    out.extend(skipped_table(&r.skipped));
    out
}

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
    let title = if spm {
        format!(
            "Where {} and {} differ over the gait cycle: SPM{{t}} clusters ({}, alpha {}, {}) and, uncorrected, the pointwise {} t-tests with p < {}",
            r.group_a,
            r.group_b,
            spm_method_label(r.method, r.test),
            r.alpha,
            if r.two_tailed { "two-tailed" } else { "one-tailed" },
            test_name(r.test),
            r.alpha
        )
    } else {
        format!(
            "Where {} and {} differ over the gait cycle (pointwise {} t-tests, p < {}, uncorrected)",
            r.group_a,
            r.group_b,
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
            row.push(
                if clusters.is_empty() {
                    rec.reason.clone().unwrap_or_else(|| "none".into())
                } else {
                    clusters.join(", ")
                }
                .into(),
            );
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

/// `random field theory` and the like.
fn spm_method_label(method: CurveMethod, test: Variance) -> String {
    match (method, test) {
        (CurveMethod::Spm, Variance::Welch) => "random field theory, unequal variances".into(),
        (CurveMethod::Spm, _) => "random field theory".into(),
        (CurveMethod::SpmPermutation, _) => "permutation inference".into(),
        _ => "uncorrected pointwise".into(),
    }
}

fn spm_table(name: &str, title: &str, first: &str) -> Table {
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
fn push_spm_rows(t: &mut Table, label: &str, rec: &SpmRecord) {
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
    if rec.clusters.is_empty() {
        let mut row = head();
        row.extend([Cell::num(None, 1), Cell::num(None, 1), Cell::num(None, 1)]);
        row.extend(["".into(), Cell::p(None)]);
        row.push(
            rec.reason
                .clone()
                .unwrap_or_else(|| "no cluster: |t| stays below t* over the whole cycle".into())
                .into(),
        );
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
            "".into(),
        ]);
        t.push(row);
    }
}

/// A paired curve design as a label: `paired by condition, hemiplegia: barefoot − afo`.
fn design_label(d: &gaitstats::analysis::DesignCurves) -> String {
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
    let Some(designs) = &r.designs else {
        return Vec::new();
    };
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
    let (a, b) = (&r.group_a, &r.group_b);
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

/// Row labels of the nine model changes, with units (in [`Angles::NAMES`] order).
pub const ANGLE_LABELS: [&str; 9] = [
    "pelvic obliquity (deg)",
    "pelvic anterior tilt (deg)",
    "pelvic retraction (deg)",
    "hip adduction (deg)",
    "hip extension (deg)",
    "hip internal rotation (deg)",
    "knee extension (deg)",
    "ankle plantarflexion (deg)",
    "foot inclination (deg)",
];

/// The model's changes in the paper's Table 2 layout: one column per posture, nine
/// rows and the recoil time per muscle condition.
pub fn model_table(runs: &[RunResult]) -> Table {
    let mut postures: Vec<&str> = Vec::new();
    for r in runs {
        if !postures.contains(&r.posture.as_str()) {
            postures.push(&r.posture);
        }
    }
    let mut header = vec!["muscle", "change at recoil"];
    header.extend(postures.iter().copied());
    let (set, side) = runs
        .first()
        .map(|r| (r.posture_set.clone(), r.side.letter().to_owned()))
        .unwrap_or_default();
    let mut t = Table::new(
        "changes",
        &format!(
            "Model: change from start at muscle recoil (deg; the paper's signs), posture set {set}, side {side}"
        ),
        &header,
    );
    let mut muscles: Vec<Muscle> = Vec::new();
    for r in runs {
        if !muscles.contains(&r.muscle) {
            muscles.push(r.muscle);
        }
    }
    for m in muscles {
        let row_runs: Vec<Option<&RunResult>> = postures
            .iter()
            .map(|p| runs.iter().find(|r| r.posture == *p && r.muscle == m))
            .collect();
        for (i, label) in ANGLE_LABELS.iter().enumerate().take(Angles::NAMES.len()) {
            let mut row: Vec<Cell> = vec![m.name().into(), (*label).into()];
            row.extend(
                row_runs
                    .iter()
                    .map(|r| Cell::num(r.map(|r| r.changes_deg.values()[i]), 1)),
            );
            t.push(row);
        }
        let mut row: Vec<Cell> = vec![m.name().into(), "recoil time (s)".into()];
        row.extend(row_runs.iter().map(|r| match r {
            Some(r) if r.recoiled => Cell::num(Some(r.recoil_time_s), 3),
            Some(r) => format!("none by {:.3}", r.recoil_time_s).into(),
            None => Cell::num(None, 3),
        }));
        t.push(row);
    }
    t
}

/// The runs' integration work and contact.
pub fn runs_table(runs: &[RunResult]) -> Table {
    let mut stats = Table::new(
        "runs",
        "Runs: integration work and contact",
        &[
            "posture",
            "muscle",
            "recoiled",
            "time (s)",
            "steps",
            "rejected steps",
            "function evaluations",
            "max penetration (mm)",
        ],
    );
    for r in runs {
        stats.push(vec![
            r.posture.clone().into(),
            r.muscle.name().into(),
            if r.recoiled { "yes" } else { "no" }.into(),
            Cell::num(Some(r.recoil_time_s), 4),
            r.stats.steps.into(),
            r.stats.rejected_steps.into(),
            r.stats.function_evaluations.into(),
            Cell::num(Some(r.stats.max_penetration_m * 1e3), 4),
        ]);
    }
    stats
}

/// The paper's four claims against this model's runs.
pub fn claims_table(claims: &[ClaimVerdict]) -> Table {
    let mut t = Table::new(
        "claims",
        "The paper's claims (docs/model.md) against this model's physics",
        &[
            "claim",
            "reproduced",
            "criteria held",
            "statement",
            "failures",
        ],
    );
    for c in claims {
        t.push(vec![
            Cell::Count(usize::from(c.claim)),
            if c.reproduced { "yes" } else { "no" }.into(),
            format!("{}/{}", c.held, c.checked).into(),
            c.statement.into(),
            c.failures.join("; ").into(),
        ]);
    }
    t
}

/// The summary: model beside clinic, verdicts, crouch attenuation, stance flexion,
/// the explanation.
pub fn summary_tables(r: &SummaryReport) -> Vec<Table> {
    let condition = r
        .condition
        .as_deref()
        .map(|c| format!(", condition {c}"))
        .unwrap_or_default();
    let mut main = Table::new(
        "summary",
        &format!(
            "Model ({} postures): change of each proximal variable in deg, mean of the {} stance postures, and in crouch — study {}{}",
            r.posture_set,
            r.stance_postures.len(),
            r.data.study,
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "soleus (deg)",
            "gastrocnemius (deg)",
            "both (deg)",
            "both, crouch (deg)",
        ],
    );
    let mut clinic = Table::new(
        "summary_clinic",
        &format!(
            "Clinic: Spearman rho of ankle plantarflexion with the variable, per group{condition} (hip_extension = −hip_flexion){}",
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "group",
            "stance rho",
            "stance p",
            "stance n",
            "mid-stance rho",
            "mid-stance p",
            "mid-stance n",
        ],
    );
    for row in &r.rows {
        let m = |muscle: Muscle| row.model.iter().find(|e| e.muscle == muscle);
        main.push(vec![
            row.variable.into(),
            Cell::signed(m(Muscle::Soleus).map(|e| e.stance_mean_deg), 2),
            Cell::signed(m(Muscle::Gastrocnemius).map(|e| e.stance_mean_deg), 2),
            Cell::signed(m(Muscle::Both).map(|e| e.stance_mean_deg), 2),
            Cell::signed(m(Muscle::Both).map(|e| e.crouch_deg), 2),
        ]);
        for g in &r.groups {
            let cell = |w: &str| row.clinic.iter().find(|c| &c.group == g && c.window == w);
            let (st, mid) = (cell("stance"), cell("midstance"));
            clinic.push(vec![
                row.variable.into(),
                g.clone().into(),
                Cell::num(st.and_then(|c| c.rho), 2),
                Cell::p(st.and_then(|c| c.p)),
                Cell::Count(st.map_or(0, |c| c.n)),
                Cell::num(mid.and_then(|c| c.rho), 2),
                Cell::p(mid.and_then(|c| c.p)),
                Cell::Count(mid.map_or(0, |c| c.n)),
            ]);
        }
    }
    let mut spm = Table::new(
        "summary_spm",
        &format!(
            "Clinic over the cycle: {}, per group{condition}, of the variable's curve on the legs' ankle plantarflexion averaged over the window (x = ankle_plantarflexion@window; hip_extension = −hip_flexion: the SPM{{t}} of hip_flexion, sign flipped){}",
            crate::summary::SPM_METHOD,
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "group",
            "window (% of cycle)",
            "n",
            "t*",
            "clusters within (% of cycle; t sign, p)",
            "clusters outside",
        ],
    );
    for row in &r.rows {
        for g in &r.groups {
            for c in row.clinic.iter().filter(|c| &c.group == g) {
                let s = &c.spm;
                let list = |inside: bool| -> String {
                    let parts: Vec<String> = s
                        .clusters
                        .iter()
                        .filter(|k| k.in_window == inside)
                        .map(|k| {
                            format!(
                                "{:.1}–{:.1} ({}, p {})",
                                k.start_pct,
                                k.end_pct,
                                if k.sign > 0 { "+" } else { "−" },
                                crate::summary::fmt_p(k.p)
                            )
                        })
                        .collect();
                    if parts.is_empty() {
                        "none".into()
                    } else {
                        parts.join("; ")
                    }
                };
                let (inside, outside) = match &s.reason {
                    Some(reason) => (format!("not computable: {reason}"), String::new()),
                    None => (list(true), list(false)),
                };
                let window = s.x.split_once('@').map_or("", |(_, w)| w);
                spm.push(vec![
                    row.variable.into(),
                    g.clone().into(),
                    s.window_pct
                        .map_or_else(
                            || window.to_owned(),
                            |[a, b]| format!("{window} {a:.0}–{b:.0}"),
                        )
                        .into(),
                    Cell::Count(s.n),
                    Cell::num(s.threshold, 2),
                    inside.into(),
                    outside.into(),
                ]);
            }
        }
    }
    let mut verdicts = Table::new(
        "summary_verdicts",
        &format!(
            "Verdicts (stance): {} clusters within stance against the model's direction (never on n < {}); Spearman beside",
            crate::summary::SPM_METHOD,
            gaitstats::analysis::SMALL_N
        ),
        &["variable", "verdict"],
    );
    for row in &r.rows {
        verdicts.push(vec![row.variable.into(), row.verdict.clone().into()]);
    }
    let mut att = Table::new(
        "summary_attenuation",
        "Model: proximal effect in crouch against upright (sum of |change| of the six hip and pelvis angles)",
        &[
            "muscle",
            "standing (deg)",
            "stance postures, mean (deg)",
            "crouch (deg)",
            "crouch / standing",
        ],
    );
    for a in &r.attenuation {
        att.push(vec![
            a.muscle.name().into(),
            Cell::num(Some(a.standing_sum_abs_deg), 2),
            Cell::num(Some(a.stance_mean_sum_abs_deg), 2),
            Cell::num(Some(a.crouch_sum_abs_deg), 2),
            Cell::num(a.crouch_over_standing, 2),
        ]);
    }
    let mut flex = Table::new(
        "summary_flexion",
        "Clinic: flexion in stance by group (Student's t-test)",
        &[
            "parameter",
            "window",
            "group a (n)",
            "mean a (deg)",
            "group b (n)",
            "mean b (deg)",
            "a − b (deg)",
            "p",
        ],
    );
    for f in &r.flexion {
        flex.push(vec![
            f.parameter.name().into(),
            f.window.clone().into(),
            format!("{} {}", f.group_a, f.n_a).into(),
            Cell::num(f.mean_a, 2),
            format!("{} {}", f.group_b, f.n_b).into(),
            Cell::num(f.mean_b, 2),
            Cell::num(f.mean_diff, 2),
            Cell::p(f.p),
        ]);
    }
    let mut why = Table::new(
        "summary_explanation",
        "Why the groups may differ",
        &["explanation"],
    );
    why.push(vec![r.explanation.clone().into()]);
    vec![main, clinic, spm, verdicts, att, flex, why]
}

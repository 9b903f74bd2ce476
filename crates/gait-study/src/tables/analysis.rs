//! The analysis' tables: settings, windows, descriptives, correlations,
//! comparisons and what was skipped.

use gaitstats::analysis::{AnalysisReport, ComparisonDesign as Design, ComparisonRow, Skipped};

use super::{decimals, note, unit_slug, unmatched_note};
use crate::table_model::{Cell, Table};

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
        windows.push(vec![
            gaitstats::measure::window_label(Some(w.name()), w.measure()).into(),
            w.describe().into(),
        ]);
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
                gaitstats::measure::window_label(d.window.as_deref(), d.measure).into(),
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
            gaitstats::measure::window_label(c.window.as_deref(), c.measure).into(),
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
                gaitstats::measure::window_label(c.window.as_deref(), c.measure).into(),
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

/// The mixed models' own numbers (one row per `lmm` comparison): the estimate a − b,
/// its SE, Satterthwaite df, the variances, the ICC and the convergence; `None` when
/// the report has no mixed model.
pub fn mixed_models_table(r: &AnalysisReport) -> Option<Table> {
    let rows: Vec<&ComparisonRow> = r
        .comparisons
        .iter()
        .filter(|c| c.stats.mixed.is_some())
        .collect();
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(
        "mixed_models",
        "Linear mixed models (REML, Satterthwaite df; a − b; variances in the unit squared)",
        &[
            "parameter",
            "window",
            "unit",
            "a",
            "b",
            "model",
            "n (observations)",
            "patients",
            "estimate a − b",
            "SE",
            "df",
            "t",
            "p",
            "95 % CI low",
            "95 % CI high",
            "variance patient",
            "variance leg",
            "variance residual",
            "ICC",
            "converged",
            "note",
        ],
    );
    for c in rows {
        let (s, m) = (&c.stats, c.stats.mixed.as_ref().expect("filtered"));
        let dec = decimals(c.unit);
        let a = c
            .condition_a
            .clone()
            .filter(|_| c.design != Design::Unpaired)
            .unwrap_or_else(|| c.group_a.clone());
        let b = c
            .condition_b
            .clone()
            .filter(|_| c.design != Design::Unpaired)
            .unwrap_or_else(|| c.group_b.clone());
        let n = [s.reason.clone(), m.convergence.clone()]
            .into_iter()
            .flatten()
            .collect::<Vec<_>>()
            .join("; ");
        t.push(vec![
            c.parameter.to_string().into(),
            c.window.clone().unwrap_or_default().into(),
            c.unit.into(),
            a.into(),
            b.into(),
            m.model.into(),
            m.n.into(),
            m.n_patients.into(),
            Cell::num(m.estimate, dec),
            Cell::num(m.se, dec),
            Cell::num(s.df, 1),
            Cell::num(s.t(), 3),
            Cell::p(s.p),
            Cell::num(s.ci_low, dec),
            Cell::num(s.ci_high, dec),
            Cell::num(m.variance_patient, dec),
            Cell::num(m.variance_leg, dec),
            Cell::num(m.variance_residual, dec),
            Cell::num(m.icc, 3),
            m.converged.map_or(String::new(), |c| c.to_string()).into(),
            n.into(),
        ]);
    }
    Some(t)
}

/// The correlations over clustered legs (rmcorr, the cluster bootstrap): their df,
/// patients and interval; `None` when the report has none.
pub fn clustered_correlations_table(r: &AnalysisReport) -> Option<Table> {
    let rows: Vec<_> = r
        .correlations
        .iter()
        .filter_map(|c| c.clustered.as_ref().map(|k| (c, k)))
        .collect();
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(
        "correlations_clustered",
        "Correlations over each patient's legs (rmcorr; Spearman with the cluster-bootstrap CI)",
        &[
            "group",
            "window",
            "x (deg)",
            "y (deg)",
            "method",
            "n",
            "patients",
            "r or rho",
            "df",
            "95 % CI low",
            "95 % CI high",
            "CI method",
            "bootstrap samples",
            "p",
            "note",
        ],
    );
    for (c, k) in rows {
        t.push(vec![
            c.group.clone().into(),
            c.window.clone().unwrap_or_default().into(),
            c.x.to_string().into(),
            c.y.to_string().into(),
            c.method.name().into(),
            c.stats.n.into(),
            k.n_patients.into(),
            Cell::num(c.stats.rho, 3),
            Cell::num(k.df, 0),
            Cell::num(c.stats.ci_low, 3),
            Cell::num(c.stats.ci_high, 3),
            k.ci_method.into(),
            k.bootstrap_samples
                .map_or(String::new(), |b| b.to_string())
                .into(),
            Cell::p(c.stats.p),
            note(
                c.stats.reason.as_deref().or(c.stats.ci_reason.as_deref()),
                &c.left_out,
            )
            .into(),
        ]);
    }
    Some(t)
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
    out.extend(clustered_correlations_table(r));
    out.extend(comparisons_tables(r));
    out.extend(mixed_models_table(r));
    out.extend(skipped_table(&r.skipped));
    out
}

//! One table builder per report section. The CLI's text, Markdown and CSV outputs
//! and the HTML report all render these same tables (units in every header; the
//! paper's signs).

use gaitstats::analysis::{LeftOut, Unmatched};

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

mod analysis;
mod cohort;
mod curves;
mod curves_anova;
mod model;
mod normality;
mod summary;

pub use analysis::{
    analysis_tables, comparisons_tables, correlations_table, descriptives_tables, settings_tables,
    skipped_table,
};
pub use cohort::cohort_tables;
pub use curves::{
    curve_designs_tables, curves_table, curves_tables, design_label, toe_off_table, warning_text,
};
pub use curves_anova::{field_design_label, field_designs_tables};
pub use model::{claims_table, model_table, runs_table, ANGLE_LABELS};
pub use normality::normality_tables;
pub use summary::summary_tables;

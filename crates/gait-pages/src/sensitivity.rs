//! The sensitivity report's tables that the report page and the CLI share: a share as
//! a percentage, and the claims' shares of samples.

use gait_study::{Cell, Table};
use triceps_sim::sensitivity::{Beside, ClaimShare};

/// A share (0 … 1) as a percentage with one decimal; `—` when missing.
pub fn pct(x: Option<f64>) -> String {
    match x.map(|v| 100.0 * v) {
        Some(v) if v.is_finite() => format!("{v:.1}"),
        _ => "—".to_owned(),
    }
}

/// The claims' shares of samples as a table named `name` under `title`: one row per
/// claim with the share of judged samples in which it holds (%).
///
/// ```
/// use triceps_sim::sensitivity::ClaimShare;
///
/// let shares = [ClaimShare { claim: 1, share_holding: Some(0.625) }, ClaimShare { claim: 2, share_holding: None }];
/// let t = gait_pages::sensitivity::claims_table("claims", "Claims", &shares);
/// assert_eq!(t.display_rows(), [["1", "62.5"], ["2", "—"]]);
/// ```
pub fn claims_table(name: &str, title: &str, shares: &[ClaimShare]) -> Table {
    let mut t = Table::new(name, title, &["claim", "holding (%)"]);
    for c in shares {
        t.push(vec![Cell::from(c.claim as usize), share(c.share_holding)]);
    }
    t
}

/// The two tables a sensitivity study adds beside a summary (`summary --sensitivity`,
/// the report's sensitivity section): each model value's 5–95 % band over the
/// samples, and each verdict's share of samples whose direction holds.
pub fn beside_tables(b: &Beside) -> Vec<Table> {
    let note = if b.defaults_match {
        String::new()
    } else {
        " — NOTE: the file's defaults are not this summary's model values (other parameters or postures)".to_owned()
    };
    let mut t = Table::new(
        "model_bands",
        &format!(
            "Model values beside the sensitivity study ({}: {} samples, {}): 5–95 % band over the samples{note}",
            b.file, b.samples, b.design
        ),
        &["variable", "muscle", "value", "model (deg)", "median (deg)", "p05 (deg)", "p95 (deg)", "direction as model (%)"],
    );
    for v in &b.values {
        t.push(vec![
            Cell::text(v.variable.clone()),
            Cell::text(v.muscle.clone()),
            Cell::text(v.value),
            deg(Some(v.default)),
            deg(v.median),
            deg(v.p05),
            deg(v.p95),
            share(v.share_agreeing),
        ]);
    }
    let mut verdicts = Table::new(
        "verdict_shares",
        "Verdicts beside the sensitivity study: share of samples whose model direction (both muscles, stance mean) is the one the verdict reads",
        &["variable", "verdict", "direction holds (%)"],
    );
    for r in &b.verdicts {
        verdicts.push(vec![
            Cell::text(r.variable.clone()),
            Cell::text(r.verdict.clone()),
            share(r.share_agreeing),
        ]);
    }
    vec![t, verdicts]
}

/// An angle (deg) with two decimals; missing when not finite.
fn deg(x: Option<f64>) -> Cell {
    Cell::num(x.filter(|v| v.is_finite()), 2)
}

/// A share (0 … 1) as a percentage with one decimal ([`pct`]); missing when not
/// finite.
pub fn share(x: Option<f64>) -> Cell {
    Cell::num(x.map(|v| 100.0 * v).filter(|v| v.is_finite()), 1)
}

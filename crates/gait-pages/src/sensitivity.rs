//! The sensitivity report's tables that the report page and the CLI share: a share as
//! a percentage, and the claims' shares of samples.

use gait_study::Table;
use triceps_sim::sensitivity::ClaimShare;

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
        t.push_text(vec![c.claim.to_string(), pct(c.share_holding)]);
    }
    t
}

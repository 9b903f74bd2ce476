//! p-values adjusted for the multiple tests of one report.
//!
//! With m p-values sorted ascending, `p_(1) ≤ … ≤ p_(m)`:
//!
//! * **Holm** (step-down, controls the family-wise error rate):
//!   `p̃_(i) = min(1, max_{j ≤ i} (m − j + 1)·p_(j))`.
//! * **Benjamini–Hochberg** (step-up, controls the false discovery rate):
//!   `p̃_(i) = min(1, min_{j ≥ i} p_(j) / (j/m))`.
//!
//! Both equal `statsmodels.stats.multitest.multipletests(method='holm' / 'fdr_bh')`.
//! Tests that could not be computed do not count towards m
//! ([`adjust_available`], as R's `p.adjust` with `NA`s).
//!
//! ```
//! use gaitstats::stats::{adjust, Adjust};
//!
//! let p = [0.01, 0.04, 0.03];
//! assert_eq!(adjust(&p, Adjust::Holm).unwrap(), vec![0.03, 0.06, 0.06]);
//! let bh = adjust(&p, Adjust::BenjaminiHochberg).unwrap();
//! assert!((bh[0] - 0.03).abs() < 1e-15 && (bh[1] - 0.04).abs() < 1e-15);
//! assert_eq!(adjust(&p, Adjust::None).unwrap(), p.to_vec());
//! ```

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::outcome::StatsError;

/// Multiple-testing adjustment across a report's tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[non_exhaustive]
pub enum Adjust {
    /// No adjustment (the default, as in the paper).
    #[default]
    #[serde(rename = "none")]
    None,
    /// Holm's step-down (family-wise error rate).
    #[serde(rename = "holm")]
    Holm,
    /// Benjamini–Hochberg step-up (false discovery rate).
    #[serde(rename = "bh")]
    BenjaminiHochberg,
}

impl Adjust {
    /// Name in reports and on the command line: `none`, `holm`, `bh`.
    pub fn name(self) -> &'static str {
        match self {
            Adjust::None => "none",
            Adjust::Holm => "holm",
            Adjust::BenjaminiHochberg => "bh",
        }
    }
}

impl fmt::Display for Adjust {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Error of parsing an [`Adjust`] name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown p-value adjustment `{0}`: expected none, holm or bh")]
pub struct ParseAdjustError(pub String);

impl FromStr for Adjust {
    type Err = ParseAdjustError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "none" => Ok(Adjust::None),
            "holm" => Ok(Adjust::Holm),
            "bh" | "fdr_bh" | "benjamini-hochberg" => Ok(Adjust::BenjaminiHochberg),
            _ => Err(ParseAdjustError(s.to_string())),
        }
    }
}

/// Adjust `p` (each in [0, 1]); the result is in the input order.
pub fn adjust(p: &[f64], method: Adjust) -> Result<Vec<f64>, StatsError> {
    if let Some(&bad) = p.iter().find(|v| !(0.0..=1.0).contains(*v)) {
        return Err(StatsError::InvalidOption {
            name: "p-value",
            value: bad,
            reason: "p-values lie in [0, 1]",
        });
    }
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    let mut out = vec![0.0; m];
    match method {
        Adjust::None => return Ok(p.to_vec()),
        Adjust::Holm => {
            let mut running = 0.0f64;
            for (rank, &i) in order.iter().enumerate() {
                running = running.max((m - rank) as f64 * p[i]);
                out[i] = running.min(1.0);
            }
        }
        Adjust::BenjaminiHochberg => {
            let mut running = f64::INFINITY;
            for (rank, &i) in order.iter().enumerate().rev() {
                let ecdf = (rank + 1) as f64 / m as f64;
                running = running.min(p[i] / ecdf);
                out[i] = running.min(1.0);
            }
        }
    }
    Ok(out)
}

/// Adjust the available p-values; `None` (a test that was not computable) stays
/// `None` and does not count towards m.
pub fn adjust_available(p: &[Option<f64>], method: Adjust) -> Result<Vec<Option<f64>>, StatsError> {
    let present: Vec<f64> = p.iter().flatten().copied().collect();
    let mut adjusted = adjust(&present, method)?.into_iter();
    Ok(p.iter().map(|v| v.and_then(|_| adjusted.next())).collect())
}

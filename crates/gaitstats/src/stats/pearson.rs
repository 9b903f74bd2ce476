//! Pearson's product-moment correlation, as `scipy.stats.pearsonr(x, y)`.
//!
//! * **r** = `Σ(x − x̄)(y − ȳ) / sqrt(Σ(x − x̄)² Σ(y − ȳ)²)`, computed as scipy does
//!   (centred vectors scaled by their largest |value| before the norms), clipped to
//!   [−1, 1].
//! * **p**, two-sided, from the exact null distribution of r for bivariate normal
//!   data — a beta distribution on [−1, 1] with `a = b = n/2 − 1`, which is
//!   Student's t with n − 2 df for `t = r·sqrt((n − 2)/(1 − r²))` — evaluated as
//!   `I_{1−r²}((n − 2)/2, 1/2)`; r = ±1 gives p = 0.
//! * **95 % CI** by Fisher's z, as `pearsonr(...).confidence_interval()`:
//!   `[tanh(atanh r − 1.959964/sqrt(n − 3)), tanh(atanh r + 1.959964/sqrt(n − 3))]`;
//!   needs n ≥ 4 (scipy reports [−1, 1] for n = 3, we report null with the reason);
//!   r = ±1 gives [r, r].
//!
//! Not computable: fewer than 3 pairs (scipy gives r = ±1, p = 1 for n = 2), x and
//! y of different lengths, a constant x or y (scipy: NaN), a NaN or infinite value.
//!
//! ```
//! use gaitstats::stats::pearson;
//!
//! let x = [1.0, 2.0, 3.0, 4.0, 5.0];
//! let y = [2.0, 4.0, 5.0, 4.0, 5.0];
//! let r = pearson(&x, &y).unwrap();
//! assert!((r.r() - 0.7745966692414834).abs() < 1e-15); // 6 / sqrt(10 · 6)
//! assert!(r.p() > 0.1 && r.ci().unwrap().low() < 0.0);
//! ```

use serde::Serialize;

use super::descriptives::Descriptives;
use super::dist::t_two_sided_p_xy;
use super::outcome::{
    check_finite, small_sample_note, ConfidenceInterval, Input, NotComputable, NoteWording,
};
use super::spearman::fisher_ci;

/// A Pearson correlation.
#[derive(Debug, Clone, PartialEq)]
pub struct Pearson {
    n: usize,
    r: f64,
    p: f64,
    ci: Result<ConfidenceInterval, NotComputable>,
}

impl Pearson {
    /// Number of pairs.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Pearson's r, in [−1, 1].
    pub fn r(&self) -> f64 {
        self.r
    }
    /// Degrees of freedom of the equivalent t, n − 2.
    pub fn df(&self) -> usize {
        self.n - 2
    }
    /// The equivalent t statistic `r·sqrt((n − 2)/(1 − r²))` (±inf for r = ±1).
    pub fn t(&self) -> f64 {
        if self.r.abs() == 1.0 {
            self.r * f64::INFINITY
        } else {
            self.r * (self.df() as f64 / ((1.0 - self.r) * (1.0 + self.r))).sqrt()
        }
    }
    /// Two-sided p-value.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// 95 % Fisher-z confidence interval for r (not computable for n < 4).
    pub fn ci(&self) -> Result<&ConfidenceInterval, &NotComputable> {
        self.ci.as_ref()
    }
}

/// The centred values scaled by their largest |value|, and that scale (as scipy).
fn centred(v: &[f64]) -> (Vec<f64>, f64) {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let c: Vec<f64> = v.iter().map(|x| x - mean).collect();
    let max = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (c, max)
}

/// Pearson's correlation of `x` and `y` (paired by position), as
/// `scipy.stats.pearsonr(x, y)`.
pub fn pearson(x: &[f64], y: &[f64]) -> Result<Pearson, NotComputable> {
    if x.len() != y.len() {
        return Err(NotComputable::LengthMismatch {
            x: x.len(),
            y: y.len(),
        });
    }
    check_finite(x, Input::X)?;
    check_finite(y, Input::Y)?;
    let n = x.len();
    if n < 3 {
        return Err(NotComputable::TooFew {
            what: Input::Pairs,
            n,
            min: 3,
        });
    }
    let const_x = x.iter().all(|&v| v == x[0]);
    let const_y = y.iter().all(|&v| v == y[0]);
    match (const_x, const_y) {
        (true, true) => return Err(NotComputable::ZeroVariance { what: Input::XAndY }),
        (true, false) => return Err(NotComputable::ZeroVariance { what: Input::X }),
        (false, true) => return Err(NotComputable::ZeroVariance { what: Input::Y }),
        (false, false) => {}
    }
    // Not equal, but spread no more than rounding: r would correlate noise.
    for (v, what) in [(x, Input::X), (y, Input::Y)] {
        let d = Descriptives::of(v, what)?;
        if let Some(reason) = d.constant_to_rounding(0.0, what) {
            return Err(reason);
        }
    }
    let (cx, mx) = centred(x);
    let (cy, my) = centred(y);
    // A non-constant input can still centre to all zeros when its spread is below
    // the rounding of its mean (e.g. 1e16 + 1, 1e16): no direction to correlate.
    if mx == 0.0 || my == 0.0 {
        return Err(NotComputable::ZeroVariance {
            what: if mx == 0.0 { Input::X } else { Input::Y },
        });
    }
    let norm = |c: &[f64], m: f64| m * c.iter().map(|v| (v / m) * (v / m)).sum::<f64>().sqrt();
    let (nx, ny) = (norm(&cx, mx), norm(&cy, my));
    let r = cx
        .iter()
        .zip(&cy)
        .map(|(a, b)| (a / nx) * (b / ny))
        .sum::<f64>()
        .clamp(-1.0, 1.0);
    let df = (n - 2) as f64;
    let p = if r.abs() == 1.0 {
        0.0
    } else {
        t_two_sided_p_xy((1.0 - r) * (1.0 + r), r * r, df)?
    };
    Ok(Pearson {
        n,
        r,
        p,
        ci: fisher_ci(r, n),
    })
}

/// A [`Pearson`] result flattened for a report row: numbers or null, plus the reason
/// and the small-sample note.
///
/// JSON keys: `method` (`"pearson"`), `n, r, p, ci_low, ci_high, reason, ci_reason,
/// note`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PearsonRecord {
    /// Always `pearson`.
    pub method: &'static str,
    /// Number of pairs given.
    pub n: usize,
    /// Pearson's r, null when not computable.
    pub r: Option<f64>,
    /// Two-sided p-value (exact for bivariate normal data).
    pub p: Option<f64>,
    /// Lower bound of the 95 % Fisher-z CI for r.
    pub ci_low: Option<f64>,
    /// Upper bound of the 95 % Fisher-z CI for r.
    pub ci_high: Option<f64>,
    /// Why r and p are null.
    pub reason: Option<String>,
    /// Why only the CI is null (n = 3).
    pub ci_reason: Option<String>,
    /// `n < 5: 4 pairs` when fewer than 5 pairs were given.
    pub note: Option<String>,
}

impl PearsonRecord {
    /// The method's name in reports and in this record's `method` field.
    pub const METHOD: &'static str = "pearson";

    /// Correlate and record.
    pub fn compute(x: &[f64], y: &[f64]) -> Self {
        Self::from_result(x.len(), &pearson(x, y))
    }

    /// Record of a computed result; `n` is the number of pairs given.
    pub fn from_result(n: usize, result: &Result<Pearson, NotComputable>) -> Self {
        let note = small_sample_note(&[(Input::Pairs, n)], NoteWording::Counts(None));
        match result {
            Ok(r) => Self {
                method: Self::METHOD,
                n: r.n(),
                r: Some(r.r()),
                p: Some(r.p()),
                ci_low: r.ci().ok().map(|c| c.low()),
                ci_high: r.ci().ok().map(|c| c.high()),
                reason: None,
                ci_reason: r.ci().err().map(|e| e.to_string()),
                note,
            },
            Err(e) => Self {
                method: Self::METHOD,
                n,
                r: None,
                p: None,
                ci_low: None,
                ci_high: None,
                reason: Some(e.to_string()),
                ci_reason: None,
                note,
            },
        }
    }
}

//! The Wilcoxon signed-rank test of paired samples, as `scipy.stats.wilcoxon(a, b)`
//! with scipy's defaults (`zero_method='wilcox'`, `correction=False`, two-sided,
//! `method='auto'`; the rules below are those of scipy 1.17.1, `_wilcoxon.py`).
//!
//! * **Differences** `d = a − b`; pairs with `d = 0` are dropped (`'wilcox'`), the
//!   m remaining |d| get average ranks; `W+` (`W−`) is the sum of the ranks of the
//!   positive (negative) differences, `W+ + W− = m(m + 1)/2`.
//! * **Statistic**: `W = min(W+, W−)`, as scipy reports it for a two-sided test.
//! * **p, `method='auto'`** — which of three ways is named on every result
//!   ([`RankPMethod`]):
//!   - n ≤ 50 pairs ([`Wilcoxon::MAX_EXACT_N`]), no ties among the |d| and no zero
//!     difference: the **exact** null distribution of W+ (every one of the 2^n sign
//!     assignments of the ranks 1…n equally likely), `p = 2·min(P(W+ ≤ w), P(W+ ≥ w))`,
//!     at most 1;
//!   - n ≤ 13 ([`Wilcoxon::MAX_CONDITIONAL_N`]) with ties or zeros: the same
//!     enumeration over the observed (tied) ranks — **exact conditional** on the
//!     ties and zeros (scipy runs `permutation_test`, which enumerates the 2^n sign
//!     flips when 2^n ≤ 9999 resamples);
//!   - otherwise (n > 50, or ties or zeros with n > 13): the **normal
//!     approximation** `z = (W+ − m(m + 1)/4)/σ`,
//!     `σ² = (m(m + 1)(2m + 1) − Σ(t³ − t)/2)/24` (t: sizes of the tie groups of
//!     |d|), no continuity correction, `p = 2·Φ(−|z|)`.
//!
//!   n counts every pair, zeros included, as scipy does.
//!
//! Not computable: a and b of different lengths, fewer than 2 pairs, every
//! difference zero (scipy: p = NaN or 1), a NaN or infinite value.
//!
//! ```
//! use gaitstats::stats::{wilcoxon, RankPMethod};
//!
//! let barefoot = [12.0, 15.5, 9.0, 14.0, 11.0, 13.2];
//! let afo = [8.0, 11.0, 8.5, 9.0, 10.0, 13.7];
//! let w = wilcoxon(&barefoot, &afo).unwrap();
//! // d = 4, 4.5, 0.5, 5, 1, −0.5: |d| 0.5 is tied, so the exact conditional p.
//! assert_eq!(w.method(), RankPMethod::ExactConditional);
//! assert_eq!(w.statistic(), 1.5); // W− = the average rank of |−0.5|, (1 + 2)/2
//! assert!((w.p() - 0.09375).abs() < 1e-15); // 6 of the 64 sign assignments
//! ```

use serde::Serialize;

use super::dist::normal_two_sided_p;
use super::outcome::{small_sample_note, three_digits, Input, NotComputable, NoteWording};
use super::paired::differences;
use super::ranks::{doubled_ranks, has_ties, tie_term, RankPMethod};

/// The result of a Wilcoxon signed-rank test of a against b.
#[derive(Debug, Clone, PartialEq)]
pub struct Wilcoxon {
    n_pairs: usize,
    n_zero: usize,
    w_plus: f64,
    w_minus: f64,
    p: f64,
    method: RankPMethod,
    z: Option<f64>,
    ties_or_zeros: bool,
}

impl Wilcoxon {
    /// scipy's `method='auto'` uses the exact distribution up to this many pairs
    /// (without ties or zeros); `d.shape[-1] > 50` switches to the normal
    /// approximation in scipy 1.17.1.
    pub const MAX_EXACT_N: usize = 50;
    /// With ties or zero differences, up to this many pairs the p-value is the exact
    /// conditional one (scipy: `permutation_test`, deterministic since 2^13 = 8192
    /// is below its 9999 resamples).
    pub const MAX_CONDITIONAL_N: usize = 13;

    /// Number of pairs given (zero differences included).
    pub fn n_pairs(&self) -> usize {
        self.n_pairs
    }
    /// Pairs with a = b (dropped from the ranks).
    pub fn n_zero(&self) -> usize {
        self.n_zero
    }
    /// Pairs ranked: `n_pairs − n_zero`.
    pub fn n_ranked(&self) -> usize {
        self.n_pairs - self.n_zero
    }
    /// `W = min(W+, W−)`, the statistic scipy reports for the two-sided test.
    pub fn statistic(&self) -> f64 {
        self.w_plus.min(self.w_minus)
    }
    /// Sum of the ranks of the positive differences (a > b).
    pub fn w_plus(&self) -> f64 {
        self.w_plus
    }
    /// Sum of the ranks of the negative differences (a < b).
    pub fn w_minus(&self) -> f64 {
        self.w_minus
    }
    /// Two-sided p-value.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// How [`p`](Self::p) was obtained.
    pub fn method(&self) -> RankPMethod {
        self.method
    }
    /// The standardised W+ of the normal approximation (`None` for an exact p).
    pub fn z(&self) -> Option<f64> {
        self.z
    }
    /// Whether the |d| had ties (or there were zero differences): the reason an
    /// exact p is conditional, or that the normal approximation was used.
    pub fn ties_or_zeros(&self) -> bool {
        self.ties_or_zeros
    }
}

/// Counts of the doubled W+ over all 2^m sign assignments of the doubled ranks:
/// `counts[s]` assignments give `2·W+ = s`.
fn signed_rank_counts(doubled: &[u64]) -> Vec<u64> {
    let total: u64 = doubled.iter().sum();
    let mut counts = vec![0u64; total as usize + 1];
    counts[0] = 1;
    let mut reach = 0usize;
    for &r in doubled {
        let r = r as usize;
        for s in (0..=reach).rev() {
            if counts[s] != 0 {
                counts[s + r] += counts[s];
            }
        }
        reach += r;
    }
    counts
}

/// Wilcoxon signed-rank test of `a` against `b` (pairs by position; W+ counts
/// a > b), as `scipy.stats.wilcoxon(a, b)` with its defaults.
pub fn wilcoxon(a: &[f64], b: &[f64]) -> Result<Wilcoxon, NotComputable> {
    let d = differences(a, b)?;
    let n = d.len();
    if n < 2 {
        return Err(NotComputable::TooFew {
            what: Input::Pairs,
            n,
            min: 2,
        });
    }
    let nonzero: Vec<f64> = d.iter().copied().filter(|&v| v != 0.0).collect();
    let m = nonzero.len();
    if m == 0 {
        return Err(NotComputable::AllDifferencesZero { n });
    }
    let n_zero = n - m;
    let abs: Vec<f64> = nonzero.iter().map(|v| v.abs()).collect();
    let (ranks, groups) = doubled_ranks(&abs);
    let w_plus2: u64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, r)| r)
        .sum();
    let total2 = (m * (m + 1)) as u64;
    let w_minus2 = total2 - w_plus2;
    let ties = has_ties(&groups) || n_zero > 0;
    let method = if n > Wilcoxon::MAX_EXACT_N {
        RankPMethod::NormalApprox
    } else if !ties {
        RankPMethod::Exact
    } else if n <= Wilcoxon::MAX_CONDITIONAL_N {
        RankPMethod::ExactConditional
    } else {
        RankPMethod::NormalApprox
    };
    let w_plus = w_plus2 as f64 / 2.0;
    let (p, z) = match method {
        RankPMethod::Exact | RankPMethod::ExactConditional => {
            let counts = signed_rank_counts(&ranks);
            let le: u64 = counts[..=w_plus2 as usize].iter().sum();
            let ge: u64 = counts[w_plus2 as usize..].iter().sum();
            // 2^m assignments (m ≤ 50, so the counts and the ratio are exact).
            let all = (1u64 << m) as f64;
            ((2.0 * le.min(ge) as f64 / all).min(1.0), None)
        }
        _ => {
            let mf = m as f64;
            let mean = mf * (mf + 1.0) * 0.25;
            let var = (mf * (mf + 1.0) * (2.0 * mf + 1.0) - tie_term(&groups) / 2.0) / 24.0;
            let z = (w_plus - mean) / var.sqrt();
            (normal_two_sided_p(z)?, Some(z))
        }
    };
    Ok(Wilcoxon {
        n_pairs: n,
        n_zero,
        w_plus,
        w_minus: w_minus2 as f64 / 2.0,
        p,
        method,
        z,
        ties_or_zeros: ties,
    })
}

/// A Wilcoxon signed-rank test flattened for a report row: numbers or null, plus the
/// reason and the small-sample note.
///
/// JSON keys: `test` (`"wilcoxon"`), `n_pairs, n_zero, statistic, w_plus, w_minus,
/// p, method, z, reason, note`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WilcoxonRecord {
    /// Always `wilcoxon`.
    pub test: &'static str,
    /// Number of pairs given.
    pub n_pairs: usize,
    /// Pairs with a = b, dropped from the ranks.
    pub n_zero: Option<usize>,
    /// W = min(W+, W−), as scipy reports it.
    pub statistic: Option<f64>,
    /// Rank sum of the positive differences (a > b).
    pub w_plus: Option<f64>,
    /// Rank sum of the negative differences (a < b).
    pub w_minus: Option<f64>,
    /// Two-sided p-value.
    pub p: Option<f64>,
    /// `exact`, `exact_conditional` or `normal_approx`.
    pub method: Option<RankPMethod>,
    /// Standardised W+ (normal approximation only).
    pub z: Option<f64>,
    /// Why the test is null.
    pub reason: Option<String>,
    /// `n < 5: 4 pairs; the smallest possible two-sided p is 0.125` when fewer than
    /// 5 pairs were given.
    pub note: Option<String>,
}

impl WilcoxonRecord {
    /// The test's name in reports and in this record's `test` field.
    pub const TEST: &'static str = "wilcoxon";

    /// Test and record.
    pub fn compute(a: &[f64], b: &[f64]) -> Self {
        Self::from_result(a.len().min(b.len()), &wilcoxon(a, b))
    }

    /// Record of a computed result; `n_pairs` is the number of pairs given.
    pub fn from_result(n_pairs: usize, result: &Result<Wilcoxon, NotComputable>) -> Self {
        match result {
            Ok(w) => Self {
                test: Self::TEST,
                n_pairs: w.n_pairs(),
                n_zero: Some(w.n_zero()),
                statistic: Some(w.statistic()),
                w_plus: Some(w.w_plus()),
                w_minus: Some(w.w_minus()),
                p: Some(w.p()),
                method: Some(w.method()),
                z: w.z(),
                reason: None,
                note: note(w.n_pairs(), Some(w.n_ranked())),
            },
            Err(e) => Self {
                test: Self::TEST,
                n_pairs,
                n_zero: None,
                statistic: None,
                w_plus: None,
                w_minus: None,
                p: None,
                method: None,
                z: None,
                reason: Some(e.to_string()),
                note: note(n_pairs, None),
            },
        }
    }
}

/// The note of a test on `n_pairs` pairs of which `n_ranked` have a non-zero
/// difference: with fewer than 5 pairs it also gives the smallest two-sided p the
/// test can reach, `2/2^m` (at most 1).
pub(crate) fn note(n_pairs: usize, n_ranked: Option<usize>) -> Option<String> {
    let extra = n_ranked.map(|m| {
        let floor = (2.0 / 2f64.powi(m as i32)).min(1.0);
        format!(
            "the smallest possible two-sided p is {}",
            three_digits(floor)
        )
    });
    small_sample_note(
        &[(Input::Pairs, n_pairs)],
        NoteWording::Counts(extra.as_deref()),
    )
}

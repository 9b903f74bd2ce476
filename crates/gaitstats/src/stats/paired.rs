//! The paired t-test: one difference a − b per pair (a leg in two conditions, two
//! visits, or the involved and the other leg of a patient).
//!
//! For the n differences `d = a − b` with mean `m` and sample SD `s` (n − 1):
//! `SE = s/√n`, `t = m/SE`, `df = n − 1`, two-sided `p = 2·P(T_df > |t|)`, and the
//! 95 % CI of the mean difference `m ± t_{0.975, df}·SE` — as
//! `scipy.stats.ttest_rel(a, b)` and its `confidence_interval()`.
//!
//! Not computable: a and b of different lengths, fewer than 2 pairs, all differences
//! equal (SD = 0: scipy returns t = ±inf, p = 0, or NaN when they are all zero) or
//! equal to rounding (SD at most ε · max(|a|, |b|) · √n: b entered as a − 5 gives
//! differences 5 ± 1e-15, where scipy reports t = 1e16),
//! a NaN or infinite value.
//!
//! ```
//! use gaitstats::stats::ttest_rel;
//!
//! let barefoot = [12.0, 15.5, 9.0, 14.0, 11.0];
//! let afo = [8.0, 11.0, 8.5, 9.0, 10.0];
//! let t = ttest_rel(&barefoot, &afo).unwrap();
//! assert_eq!(t.n_pairs(), 5);
//! assert_eq!(t.df(), 4.0);
//! assert!((t.mean_diff() - 3.0).abs() < 1e-12); // mean of 4, 4.5, 0.5, 5, 1
//! assert!(t.p() < 0.05 && t.ci().low() > 0.0);
//! // Swapping a and b flips t and the difference, p is unchanged:
//! let s = ttest_rel(&afo, &barefoot).unwrap();
//! assert!((s.t() + t.t()).abs() < 1e-12 && (s.p() - t.p()).abs() < 1e-15);
//! ```

use serde::Serialize;

use super::descriptives::Descriptives;
use super::dist::{t_two_sided_p, t_upper_quantile};
use super::outcome::{
    check_finite, small_sample_note, ConfidenceInterval, Input, NotComputable, NoteWording,
};
use super::CONFIDENCE_LEVEL;

/// The differences `a[i] − b[i]`, after checking lengths and finiteness.
pub(crate) fn differences(a: &[f64], b: &[f64]) -> Result<Vec<f64>, NotComputable> {
    if a.len() != b.len() {
        return Err(NotComputable::PairLengthMismatch {
            a: a.len(),
            b: b.len(),
        });
    }
    check_finite(a, Input::A)?;
    check_finite(b, Input::B)?;
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    // Two finite values can still differ by more than f64::MAX.
    check_finite(&d, Input::Differences)?;
    Ok(d)
}

/// The result of a paired t-test of a against b.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedTTest {
    n_pairs: usize,
    mean_diff: f64,
    sd_diff: f64,
    se: f64,
    t: f64,
    df: f64,
    p: f64,
    ci: ConfidenceInterval,
}

impl PairedTTest {
    /// Number of pairs.
    pub fn n_pairs(&self) -> usize {
        self.n_pairs
    }
    /// Mean of the differences a − b (unit of the data).
    pub fn mean_diff(&self) -> f64 {
        self.mean_diff
    }
    /// SD of the differences, n − 1 denominator (unit of the data).
    pub fn sd_diff(&self) -> f64 {
        self.sd_diff
    }
    /// Standard error of the mean difference, SD/√n (unit of the data).
    pub fn se(&self) -> f64 {
        self.se
    }
    /// t = mean difference / SE; always finite (constant differences are not computable).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Degrees of freedom, n − 1.
    pub fn df(&self) -> f64 {
        self.df
    }
    /// Two-sided p-value.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// 95 % CI of the mean difference a − b.
    pub fn ci(&self) -> &ConfidenceInterval {
        &self.ci
    }
}

/// Paired t-test of `a` against `b` (pairs by position; differences and t are
/// a − b), as `scipy.stats.ttest_rel(a, b)`.
pub fn ttest_rel(a: &[f64], b: &[f64]) -> Result<PairedTTest, NotComputable> {
    let d = differences(a, b)?;
    let n = d.len();
    if n < 2 {
        return Err(NotComputable::TooFew {
            what: Input::Pairs,
            n,
            min: 2,
        });
    }
    let desc = Descriptives::of(&d, Input::Differences)?;
    // The differences' rounding comes from the size of a and b, not of a − b.
    let scale = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    if let Some(reason) = desc.constant_to_rounding(scale, Input::Differences) {
        return Err(reason);
    }
    let sd = desc.sd()?;
    let se = sd / (n as f64).sqrt();
    let mean = desc.mean();
    let t = mean / se;
    let df = (n - 1) as f64;
    let p = t_two_sided_p(t, df)?;
    let q = t_upper_quantile((1.0 - CONFIDENCE_LEVEL) / 2.0, df)?;
    Ok(PairedTTest {
        n_pairs: n,
        mean_diff: mean,
        sd_diff: sd,
        se,
        t,
        df,
        p,
        ci: ConfidenceInterval::new(mean - q * se, mean + q * se, CONFIDENCE_LEVEL),
    })
}

/// A paired t-test flattened for a report row: numbers or null, plus the reason and
/// the small-sample note.
///
/// JSON keys: `test` (`"paired_t"`), `n_pairs, mean_diff, sd_diff, ci_low, ci_high,
/// t, df, p, reason, note`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairedTTestRecord {
    /// Always `paired_t`.
    pub test: &'static str,
    /// Number of pairs given.
    pub n_pairs: usize,
    /// Mean difference a − b.
    pub mean_diff: Option<f64>,
    /// SD of the differences (n − 1).
    pub sd_diff: Option<f64>,
    /// Lower bound of the 95 % CI of the mean difference.
    pub ci_low: Option<f64>,
    /// Upper bound of the 95 % CI of the mean difference.
    pub ci_high: Option<f64>,
    /// t statistic (a − b).
    pub t: Option<f64>,
    /// Degrees of freedom, n − 1.
    pub df: Option<f64>,
    /// Two-sided p-value.
    pub p: Option<f64>,
    /// Why the test is null.
    pub reason: Option<String>,
    /// `n < 5: 4 pairs` when fewer than 5 pairs were given.
    pub note: Option<String>,
}

impl PairedTTestRecord {
    /// The test's name in reports and in this record's `test` field.
    pub const TEST: &'static str = "paired_t";

    /// Test and record. The mean difference is filled whenever the differences have
    /// a mean (also for constant differences, where the test is not computable).
    pub fn compute(a: &[f64], b: &[f64]) -> Self {
        let mut record = Self::from_result(a.len().min(b.len()), &ttest_rel(a, b));
        if record.mean_diff.is_none() {
            if let Ok(d) = differences(a, b) {
                record.mean_diff = Descriptives::new(&d).ok().map(|d| d.mean());
                record.sd_diff = Descriptives::new(&d).ok().and_then(|d| d.sd().ok());
            }
        }
        record
    }

    /// Record of a computed result; `n_pairs` is the number of pairs given.
    pub fn from_result(n_pairs: usize, result: &Result<PairedTTest, NotComputable>) -> Self {
        let note = small_sample_note(&[(Input::Pairs, n_pairs)], NoteWording::Counts(None));
        match result {
            Ok(t) => Self {
                test: Self::TEST,
                n_pairs: t.n_pairs(),
                mean_diff: Some(t.mean_diff()),
                sd_diff: Some(t.sd_diff()),
                ci_low: Some(t.ci().low()),
                ci_high: Some(t.ci().high()),
                t: Some(t.t()),
                df: Some(t.df()),
                p: Some(t.p()),
                reason: None,
                note,
            },
            Err(e) => Self {
                test: Self::TEST,
                n_pairs,
                mean_diff: None,
                sd_diff: None,
                ci_low: None,
                ci_high: None,
                t: None,
                df: None,
                p: None,
                reason: Some(e.to_string()),
                note,
            },
        }
    }
}

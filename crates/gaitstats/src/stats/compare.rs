//! One entry point for every two-sample comparison of the study designs: the test
//! by name and one flat record with the keys every design reports.
//!
//! | design | tests ([`ComparisonTest`]) | statistic (as scipy reports it) |
//! |---|---|---|
//! | unpaired (group a vs b) | `student` (default), `welch`, `mann_whitney` | t; t; U of group a |
//! | paired (condition / visit a vs b, left vs right) | `paired_t`, `wilcoxon` | t; W = min(W+, W−) |
//!
//! ```
//! use gaitstats::stats::{compare, ComparisonTest};
//!
//! let barefoot = [12.0, 15.5, 9.0, 14.0, 11.0, 13.2];
//! let afo = [8.0, 11.0, 8.5, 9.0, 10.0, 13.7];
//! let t = compare(ComparisonTest::PairedT, &barefoot, &afo);
//! let w = compare("wilcoxon".parse().unwrap(), &barefoot, &afo);
//! assert_eq!((t.n_pairs, w.n_pairs), (Some(6), Some(6)));
//! assert_eq!(t.mean_difference, w.mean_difference); // mean of a − b, both
//! assert_eq!(w.statistic, Some(1.5));
//! assert_eq!(w.p_method.as_deref(), Some("exact_conditional"));
//! let json = serde_json::to_value(&w).unwrap();
//! assert_eq!(json["test"], "wilcoxon");
//! ```

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::descriptives::Descriptives;
use super::mannwhitney::{self, mann_whitney_u};
use super::outcome::{small_sample_note, Input, NotComputable};
use super::paired::{differences, ttest_rel};
use super::ttest::{ttest_ind, Variance};
use super::wilcoxon::{self, wilcoxon};

/// A two-sample test, by the name the reports use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ComparisonTest {
    /// Student's t-test, pooled variance ([`ttest_ind`] with [`Variance::Pooled`]).
    Student,
    /// Welch's t-test ([`ttest_ind`] with [`Variance::Welch`]).
    Welch,
    /// Mann–Whitney U ([`mann_whitney_u`]).
    MannWhitney,
    /// Paired t-test ([`ttest_rel`]).
    PairedT,
    /// Wilcoxon signed-rank ([`wilcoxon`](super::wilcoxon())).
    Wilcoxon,
}

impl ComparisonTest {
    /// Every test, unpaired first.
    pub const ALL: [ComparisonTest; 5] = [
        ComparisonTest::Student,
        ComparisonTest::Welch,
        ComparisonTest::MannWhitney,
        ComparisonTest::PairedT,
        ComparisonTest::Wilcoxon,
    ];

    /// The name in reports and JSON: `student`, `welch`, `mann_whitney`, `paired_t`,
    /// `wilcoxon`.
    pub fn name(self) -> &'static str {
        match self {
            ComparisonTest::Student => "student",
            ComparisonTest::Welch => "welch",
            ComparisonTest::MannWhitney => "mann_whitney",
            ComparisonTest::PairedT => "paired_t",
            ComparisonTest::Wilcoxon => "wilcoxon",
        }
    }

    /// The test's name in a table, as a clinician reads it.
    pub fn title(self) -> &'static str {
        match self {
            ComparisonTest::Student => "Student's t-test",
            ComparisonTest::Welch => "Welch's t-test",
            ComparisonTest::MannWhitney => "Mann–Whitney U",
            ComparisonTest::PairedT => "paired t-test",
            ComparisonTest::Wilcoxon => "Wilcoxon signed-rank",
        }
    }

    /// True for the tests of paired designs (`a[i]` and `b[i]` are one pair).
    pub fn is_paired(self) -> bool {
        matches!(self, ComparisonTest::PairedT | ComparisonTest::Wilcoxon)
    }

    /// What [`ComparisonRecord::statistic`] holds for this test.
    pub fn statistic_name(self) -> &'static str {
        match self {
            ComparisonTest::Student | ComparisonTest::Welch | ComparisonTest::PairedT => "t",
            ComparisonTest::MannWhitney => "U of group a",
            ComparisonTest::Wilcoxon => "W = min(W+, W-)",
        }
    }
}

impl fmt::Display for ComparisonTest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A test name that is not one of [`ComparisonTest::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown test `{0}`: expected student, welch, mann_whitney, paired_t or wilcoxon")]
pub struct ParseTestError(pub String);

impl FromStr for ComparisonTest {
    type Err = ParseTestError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ComparisonTest::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| ParseTestError(s.to_string()))
    }
}

/// Any comparison flattened for a report row: the keys every design reports,
/// numbers or null, plus the reason and the small-sample note.
///
/// JSON keys: `test, n_a, n_b, n_pairs, statistic, df, p, p_method,
/// mean_difference, ci_low, ci_high, reason, note`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonRecord {
    /// The test.
    pub test: ComparisonTest,
    /// Size of group a (unpaired tests; null for paired ones).
    pub n_a: Option<usize>,
    /// Size of group b (unpaired tests).
    pub n_b: Option<usize>,
    /// Number of pairs (paired tests; null for unpaired ones).
    pub n_pairs: Option<usize>,
    /// As scipy reports it: t (Student, Welch, paired t), U of group a (Mann–Whitney),
    /// W = min(W+, W−) (Wilcoxon).
    pub statistic: Option<f64>,
    /// Degrees of freedom (t-tests only).
    pub df: Option<f64>,
    /// Two-sided p-value.
    pub p: Option<f64>,
    /// How p was obtained: `t` for the t-tests; `exact`, `exact_conditional` or
    /// `normal_approx` for the rank tests ([`RankPMethod`](super::RankPMethod)).
    pub p_method: Option<String>,
    /// a − b: the difference of the group means (unpaired) or the mean of the
    /// pairwise differences (paired); filled whenever computable, also when the
    /// test is not.
    pub mean_difference: Option<f64>,
    /// Lower bound of the 95 % CI of the mean difference (t-tests only).
    pub ci_low: Option<f64>,
    /// Upper bound of the 95 % CI of the mean difference (t-tests only).
    pub ci_high: Option<f64>,
    /// Why the test is null.
    pub reason: Option<String>,
    /// `n < 5: ...` when a group or the pairs number fewer than 5.
    pub note: Option<String>,
}

/// Runs `test` on `a` and `b` (groups for unpaired tests; pairs by position for
/// paired ones; differences are a − b) and records it. Never panics: a test that is
/// not computable gives nulls and the reason.
pub fn compare(test: ComparisonTest, a: &[f64], b: &[f64]) -> ComparisonRecord {
    let mut r = ComparisonRecord {
        test,
        n_a: None,
        n_b: None,
        n_pairs: None,
        statistic: None,
        df: None,
        p: None,
        p_method: None,
        mean_difference: None,
        ci_low: None,
        ci_high: None,
        reason: None,
        note: None,
    };
    let mean = |v: &[f64]| Descriptives::new(v).ok().map(|d| d.mean());
    let mut n_ranked = None;
    if test.is_paired() {
        r.n_pairs = Some(a.len().min(b.len()));
        r.mean_difference = differences(a, b).ok().and_then(|d| mean(&d));
    } else {
        r.n_a = Some(a.len());
        r.n_b = Some(b.len());
        r.mean_difference = mean(a).zip(mean(b)).map(|(x, y)| x - y);
    }
    let outcome: Result<(), NotComputable> = match test {
        ComparisonTest::Student | ComparisonTest::Welch => {
            let variance = if test == ComparisonTest::Welch {
                Variance::Welch
            } else {
                Variance::Pooled
            };
            ttest_ind(a, b, variance).map(|t| {
                r.statistic = Some(t.t());
                r.df = Some(t.df());
                r.p = Some(t.p());
                r.p_method = Some("t".into());
                r.mean_difference = Some(t.mean_diff());
                r.ci_low = Some(t.ci().low());
                r.ci_high = Some(t.ci().high());
            })
        }
        ComparisonTest::PairedT => ttest_rel(a, b).map(|t| {
            r.statistic = Some(t.t());
            r.df = Some(t.df());
            r.p = Some(t.p());
            r.p_method = Some("t".into());
            r.mean_difference = Some(t.mean_diff());
            r.ci_low = Some(t.ci().low());
            r.ci_high = Some(t.ci().high());
        }),
        ComparisonTest::MannWhitney => mann_whitney_u(a, b).map(|u| {
            r.statistic = Some(u.u_a());
            r.p = Some(u.p());
            r.p_method = Some(u.method().name().into());
        }),
        ComparisonTest::Wilcoxon => wilcoxon(a, b).map(|w| {
            n_ranked = Some(w.n_ranked());
            r.statistic = Some(w.statistic());
            r.p = Some(w.p());
            r.p_method = Some(w.method().name().into());
        }),
    };
    r.reason = outcome.err().map(|e| e.to_string());
    r.note = match test {
        // The rank tests' notes also give the smallest p the test can reach.
        ComparisonTest::MannWhitney => mannwhitney::note(a.len(), b.len()),
        ComparisonTest::Wilcoxon => wilcoxon::note(a.len().min(b.len()), n_ranked),
        _ if test.is_paired() => small_sample_note(&[(Input::Pairs, a.len().min(b.len()))], None),
        _ => small_sample_note(&[(Input::GroupA, a.len()), (Input::GroupB, b.len())], None),
    };
    r
}

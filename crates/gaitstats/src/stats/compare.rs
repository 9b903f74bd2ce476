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
//! assert_eq!(t.mean_diff, w.mean_diff); // mean of a − b, both
//! assert_eq!(w.statistic, Some(1.5));
//! assert_eq!(w.p_method.as_deref(), Some("exact_conditional"));
//! let json = serde_json::to_value(&w).unwrap();
//! assert_eq!(json["test"], "wilcoxon");
//! ```

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::descriptives::Descriptives;
use super::lmm::{self, MixedRecord, Observation};
use super::mannwhitney::{self, mann_whitney_u};
use super::outcome::{small_sample_note, Input, NotComputable, NoteWording};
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
    /// A linear mixed model with a random intercept per patient (and per leg within
    /// patient when a leg is measured repeatedly), REML, Satterthwaite df
    /// ([`lmm::fit`]); in unpaired and paired designs alike.
    Lmm,
}

impl ComparisonTest {
    /// Every test, unpaired first.
    pub const ALL: [ComparisonTest; 6] = [
        ComparisonTest::Student,
        ComparisonTest::Welch,
        ComparisonTest::MannWhitney,
        ComparisonTest::PairedT,
        ComparisonTest::Wilcoxon,
        ComparisonTest::Lmm,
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
            ComparisonTest::Lmm => "lmm",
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
            ComparisonTest::Lmm => "linear mixed model",
        }
    }

    /// True for the tests of paired designs (`a[i]` and `b[i]` are one pair).
    pub fn is_paired(self) -> bool {
        matches!(self, ComparisonTest::PairedT | ComparisonTest::Wilcoxon)
    }

    /// True for Student, Welch, the paired t-test and the mixed model (their
    /// statistic is t).
    pub fn is_t_test(self) -> bool {
        matches!(
            self,
            ComparisonTest::Student
                | ComparisonTest::Welch
                | ComparisonTest::PairedT
                | ComparisonTest::Lmm
        )
    }

    /// True for the mixed model, which needs each observation's patient and leg
    /// ([`lmm::fit`]), and fits unpaired and paired designs alike.
    pub fn is_mixed(self) -> bool {
        self == ComparisonTest::Lmm
    }

    /// What [`ComparisonRecord::statistic`] holds for this test.
    pub fn statistic_name(self) -> &'static str {
        match self {
            ComparisonTest::Student
            | ComparisonTest::Welch
            | ComparisonTest::PairedT
            | ComparisonTest::Lmm => "t",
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
#[error("unknown test `{0}`: expected student, welch, mann_whitney, paired_t, wilcoxon or lmm")]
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

/// The one record of a two-sample comparison, whatever its test: what the analysis
/// report's comparison rows, their tables and the Python package read (numbers or
/// null, plus the reason and the small-sample note).
///
/// JSON keys, in this order (the output contract of the report's comparison rows):
/// `test, n_a, n_b, mean_a, mean_b, mean_diff, ci_low, ci_high, t, df, p, hedges_g,
/// reason, statistic, mean_difference, n_pairs, p_method, note`. Two keys are
/// written from one field each: `t` is [`statistic`](Self::statistic) for the
/// t-tests (null for the rank tests), and `mean_difference` repeats `mean_diff` (the
/// name every design shares).
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRecord {
    /// The test.
    pub test: ComparisonTest,
    /// Observations of group a (the number of pairs in a paired design).
    pub n_a: usize,
    /// Observations of group b (the number of pairs in a paired design).
    pub n_b: usize,
    /// Number of pairs (paired tests; null for unpaired ones).
    pub n_pairs: Option<usize>,
    /// Mean of a (null if empty).
    pub mean_a: Option<f64>,
    /// Mean of b (null if empty).
    pub mean_b: Option<f64>,
    /// a − b: the difference of the group means (unpaired) or the mean of the
    /// pairwise differences (paired). Student and Welch report it with its CI as the
    /// test's estimate, null when the test is not; the other tests fill it whenever
    /// the means exist.
    pub mean_diff: Option<f64>,
    /// Lower bound of the 95 % CI of the mean difference (t-tests only).
    pub ci_low: Option<f64>,
    /// Upper bound of the 95 % CI of the mean difference (t-tests only).
    pub ci_high: Option<f64>,
    /// As scipy reports it: t (Student, Welch, paired t), U of group a (Mann–Whitney),
    /// W = min(W+, W−) (Wilcoxon).
    pub statistic: Option<f64>,
    /// Degrees of freedom (t-tests only).
    pub df: Option<f64>,
    /// Two-sided p-value (scipy's defaults).
    pub p: Option<f64>,
    /// How p was obtained: `t` for the t-tests; `exact`, `exact_conditional` or
    /// `normal_approx` for the rank tests ([`RankPMethod`](super::RankPMethod)).
    pub p_method: Option<String>,
    /// Hedges' g (Student and Welch only).
    pub hedges_g: Option<f64>,
    /// Why the test is null.
    pub reason: Option<String>,
    /// `n < 5: ...` when a group or the pairs number fewer than [`SMALL_N`](super::SMALL_N).
    pub note: Option<String>,
    /// The mixed model's own keys (`model`, `estimate`, `se`, the variances, `icc`,
    /// `n`, `n_patients`, `converged`, `convergence`), written after `note`; `None`
    /// for the other tests.
    pub mixed: Option<MixedRecord>,
}

impl ComparisonRecord {
    /// The t statistic: [`statistic`](Self::statistic) for the t-tests, `None` for
    /// the rank tests.
    pub fn t(&self) -> Option<f64> {
        self.statistic.filter(|_| self.test.is_t_test())
    }
}

impl Serialize for ComparisonRecord {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("ComparisonRecord", 18)?;
        s.serialize_field("test", &self.test)?;
        s.serialize_field("n_a", &self.n_a)?;
        s.serialize_field("n_b", &self.n_b)?;
        s.serialize_field("mean_a", &self.mean_a)?;
        s.serialize_field("mean_b", &self.mean_b)?;
        s.serialize_field("mean_diff", &self.mean_diff)?;
        s.serialize_field("ci_low", &self.ci_low)?;
        s.serialize_field("ci_high", &self.ci_high)?;
        s.serialize_field("t", &self.t())?;
        s.serialize_field("df", &self.df)?;
        s.serialize_field("p", &self.p)?;
        s.serialize_field("hedges_g", &self.hedges_g)?;
        s.serialize_field("reason", &self.reason)?;
        s.serialize_field("statistic", &self.statistic)?;
        s.serialize_field("mean_difference", &self.mean_diff)?;
        s.serialize_field("n_pairs", &self.n_pairs)?;
        s.serialize_field("p_method", &self.p_method)?;
        s.serialize_field("note", &self.note)?;
        if let Some(m) = &self.mixed {
            s.serialize_field("model", m.model)?;
            s.serialize_field("estimate", &m.estimate)?;
            s.serialize_field("se", &m.se)?;
            s.serialize_field("variance_patient", &m.variance_patient)?;
            if m.variance_leg.is_some() {
                s.serialize_field("variance_leg", &m.variance_leg)?;
            }
            s.serialize_field("variance_residual", &m.variance_residual)?;
            s.serialize_field("icc", &m.icc)?;
            s.serialize_field("n", &m.n)?;
            s.serialize_field("n_patients", &m.n_patients)?;
            s.serialize_field("converged", &m.converged)?;
            s.serialize_field("convergence", &m.convergence)?;
        }
        s.end()
    }
}

/// Runs `test` on `a` and `b` (groups for unpaired tests; pairs by position for
/// paired ones; differences are a − b) and records it. Never panics: a test that is
/// not computable gives nulls and the reason.
pub fn compare(test: ComparisonTest, a: &[f64], b: &[f64]) -> ComparisonRecord {
    let mean = |v: &[f64]| Descriptives::new(v).ok().map(|d| d.mean());
    let (n_a, n_b, n_pairs, mean_diff) = if test.is_paired() {
        let n = a.len().min(b.len());
        let diff = differences(a, b).ok().and_then(|d| mean(&d));
        (n, n, Some(n), diff)
    } else {
        (
            a.len(),
            b.len(),
            None,
            mean(a).zip(mean(b)).map(|(x, y)| x - y),
        )
    };
    let mut r = ComparisonRecord {
        test,
        n_a,
        n_b,
        n_pairs,
        mean_a: mean(a),
        mean_b: mean(b),
        mean_diff,
        ci_low: None,
        ci_high: None,
        statistic: None,
        df: None,
        p: None,
        p_method: None,
        hedges_g: None,
        reason: None,
        note: None,
        mixed: None,
    };
    let mut n_ranked = None;
    let outcome: Result<(), NotComputable> = match test {
        ComparisonTest::Student | ComparisonTest::Welch => {
            let variance = if test == ComparisonTest::Welch {
                Variance::Welch
            } else {
                Variance::Pooled
            };
            let t = ttest_ind(a, b, variance);
            // The unpaired t-tests' difference is their estimate, null with them.
            r.mean_diff = t.as_ref().ok().map(|t| t.mean_diff());
            t.map(|t| {
                r.statistic = Some(t.t());
                r.df = Some(t.df());
                r.p = Some(t.p());
                r.p_method = Some("t".into());
                r.ci_low = Some(t.ci().low());
                r.ci_high = Some(t.ci().high());
                r.hedges_g = Some(t.hedges_g());
            })
        }
        ComparisonTest::PairedT => ttest_rel(a, b).map(|t| {
            r.statistic = Some(t.t());
            r.df = Some(t.df());
            r.p = Some(t.p());
            r.p_method = Some("t".into());
            r.mean_diff = Some(t.mean_diff());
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
        // The observations alone do not say which patient and leg they belong to.
        ComparisonTest::Lmm => {
            r.reason = Some(
                "the mixed model needs each observation's patient and leg: fit it with lmm::fit (mixed_record)".to_owned(),
            );
            r.note = None;
            return r;
        }
    };
    r.reason = outcome.err().map(|e| e.to_string());
    let counts = NoteWording::Counts(None);
    r.note = match test {
        // The rank tests' notes also give the smallest p the test can reach.
        ComparisonTest::MannWhitney => mannwhitney::note(a.len(), b.len()),
        ComparisonTest::Wilcoxon => wilcoxon::note(n_pairs.unwrap_or(0), n_ranked),
        _ if test.is_paired() => small_sample_note(&[(Input::Pairs, n_a)], counts),
        _ => small_sample_note(&[(Input::GroupA, n_a), (Input::GroupB, n_b)], counts),
    };
    r
}

/// The comparison record of a mixed model fitted to `obs` (level a: `in_a`): the
/// shared keys from the fit (`mean_diff` = `estimate`, the model's a − b; `t`, `df`,
/// `p`, the CI on Satterthwaite's df) and the model's own keys in
/// [`ComparisonRecord::mixed`]; `mean_a`, `mean_b` are the raw means.
pub fn mixed_record(obs: &[Observation]) -> ComparisonRecord {
    let a: Vec<f64> = obs.iter().filter(|o| o.in_a).map(|o| o.value).collect();
    let b: Vec<f64> = obs.iter().filter(|o| !o.in_a).map(|o| o.value).collect();
    let mean = |v: &[f64]| Descriptives::new(v).ok().map(|d| d.mean());
    let fit = lmm::fit(obs);
    let mut r = ComparisonRecord {
        test: ComparisonTest::Lmm,
        n_a: a.len(),
        n_b: b.len(),
        n_pairs: None,
        mean_a: mean(&a),
        mean_b: mean(&b),
        mean_diff: None,
        ci_low: None,
        ci_high: None,
        statistic: None,
        df: None,
        p: None,
        p_method: None,
        hedges_g: None,
        reason: None,
        note: small_sample_note(
            &[(Input::GroupA, a.len()), (Input::GroupB, b.len())],
            NoteWording::Counts(None),
        ),
        mixed: Some(MixedRecord::of(obs, &fit)),
    };
    match &fit {
        Ok(m) => {
            r.mean_diff = Some(m.estimate);
            r.statistic = Some(m.t);
            r.df = m.df;
            r.p = m.p;
            r.p_method = m.p.map(|_| "satterthwaite".to_owned());
            r.ci_low = m.ci_low;
            r.ci_high = m.ci_high;
        }
        Err(e) => r.reason = Some(e.to_string()),
    }
    r
}

//! Unpaired two-sample t-tests: Student (pooled variance, the default) and Welch.
//!
//! For groups a and b with means m, sample variances v (n − 1) and sizes n:
//!
//! * **Student** ([`Variance::Pooled`]): `s_p² = ((n_a − 1)v_a + (n_b − 1)v_b) / (n_a + n_b − 2)`,
//!   `SE = s_p·sqrt(1/n_a + 1/n_b)`, `df = n_a + n_b − 2`.
//! * **Welch** ([`Variance::Welch`]): `SE = sqrt(v_a/n_a + v_b/n_b)`, Welch–Satterthwaite
//!   `df = (v_a/n_a + v_b/n_b)² / ((v_a/n_a)²/(n_a − 1) + (v_b/n_b)²/(n_b − 1))`.
//! * `t = (m_a − m_b) / SE`, two-sided `p = 2·P(T_df > |t|)`; the mean difference
//!   `m_a − m_b` with the 95 % CI `(m_a − m_b) ± t_{0.975, df}·SE` (as
//!   `scipy.stats.ttest_ind(...).confidence_interval()`).
//! * **Hedges' g** (both tests): `d = (m_a − m_b) / s_p` with the pooled SD `s_p`,
//!   `g = d·(1 − 3/(4(n_a + n_b) − 9))`.
//!
//! Not computable: fewer than 2 observations in a group (scipy's pooled test accepts
//! n = 1; we do not), both groups constant (no standard error) or constant to
//! rounding (each group's SD at most ε · max|value| · √n, where scipy reports
//! t = 5e15), non-finite values. One constant group is fine.
//!
//! ```
//! use gaitstats::stats::{ttest_ind, Variance};
//!
//! let a = [12.0, 14.0, 11.0, 15.0, 13.0];
//! let b = [9.0, 10.0, 8.5, 11.0];
//! let t = ttest_ind(&a, &b, Variance::Pooled).unwrap();
//! assert_eq!(t.df(), 7.0);
//! assert!((t.mean_diff() - 3.375).abs() < 1e-12);
//! assert!(t.p() < 0.01);
//! // Swapping the groups flips t and the difference:
//! let s = ttest_ind(&b, &a, Variance::Pooled).unwrap();
//! assert!((s.t() + t.t()).abs() < 1e-12);
//! ```

use std::fmt;

use serde::Serialize;

use super::descriptives::Descriptives;
use super::dist::{t_two_sided_p, t_upper_quantile};
use super::outcome::{ConfidenceInterval, Input, NotComputable};
use super::CONFIDENCE_LEVEL;

/// Which variance the t-test assumes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[non_exhaustive]
pub enum Variance {
    /// Equal variances, pooled: Student's t-test (the default, as in the paper).
    #[default]
    #[serde(rename = "student")]
    Pooled,
    /// Unequal variances: Welch's t-test with Welch–Satterthwaite df.
    #[serde(rename = "welch")]
    Welch,
}

impl Variance {
    /// The test's name in reports: `student` or `welch`.
    pub fn test_name(self) -> &'static str {
        match self {
            Variance::Pooled => "student",
            Variance::Welch => "welch",
        }
    }
}

impl fmt::Display for Variance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.test_name())
    }
}

/// The result of an unpaired t-test of group a against group b.
#[derive(Debug, Clone, PartialEq)]
pub struct TTest {
    variance: Variance,
    n_a: usize,
    n_b: usize,
    mean_a: f64,
    mean_b: f64,
    se: f64,
    t: f64,
    df: f64,
    p: f64,
    ci: ConfidenceInterval,
    hedges_g: f64,
}

impl TTest {
    /// The test from the two groups' descriptives (each n ≥ 2).
    pub fn from_descriptives(
        a: &Descriptives,
        b: &Descriptives,
        variance: Variance,
    ) -> Result<Self, NotComputable> {
        for (d, what) in [(a, Input::GroupA), (b, Input::GroupB)] {
            if d.n() < 2 {
                return Err(NotComputable::TooFew {
                    what,
                    n: d.n(),
                    min: 2,
                });
            }
        }
        let ra = a.constant_to_rounding(a.largest(), Input::GroupA);
        let rb = b.constant_to_rounding(b.largest(), Input::GroupB);
        match (ra, rb) {
            (
                Some(NotComputable::ZeroVariance { .. }),
                Some(NotComputable::ZeroVariance { .. }),
            ) => {
                return Err(NotComputable::ZeroVariance {
                    what: Input::BothGroups,
                })
            }
            (Some(x), Some(y)) => {
                // Both spreads are rounding (one may be exactly 0): the larger names it.
                let parts = |r: &NotComputable| match r {
                    NotComputable::ConstantToRounding {
                        sd, scale, limit, ..
                    } => (*sd, *scale, *limit),
                    _ => (0.0, 0.0, 0.0),
                };
                let ((sa, ma, la), (sb, mb, lb)) = (parts(&x), parts(&y));
                return Err(NotComputable::ConstantToRounding {
                    what: Input::BothGroups,
                    sd: sa.max(sb),
                    scale: ma.max(mb).max(a.largest()).max(b.largest()),
                    limit: la.max(lb),
                });
            }
            _ => {}
        }
        let (na, nb) = (a.n() as f64, b.n() as f64);
        let relabel = |e: NotComputable, what: Input| match e {
            NotComputable::Overflow {
                statistic, largest, ..
            } => NotComputable::Overflow {
                what,
                statistic,
                largest,
            },
            other => other,
        };
        let va = a.variance().map_err(|e| relabel(e, Input::GroupA))?;
        let vb = b.variance().map_err(|e| relabel(e, Input::GroupB))?;
        let pooled_df = na + nb - 2.0;
        let pooled_var = ((na - 1.0) * va + (nb - 1.0) * vb) / pooled_df;
        let (df, se) = match variance {
            Variance::Pooled => (pooled_df, (pooled_var * (1.0 / na + 1.0 / nb)).sqrt()),
            Variance::Welch => {
                let (vna, vnb) = (va / na, vb / nb);
                let df = (vna + vnb).powi(2) / (vna * vna / (na - 1.0) + vnb * vnb / (nb - 1.0));
                (df, (vna + vnb).sqrt())
            }
        };
        let diff = a.mean() - b.mean();
        if !(se.is_finite() && diff.is_finite() && pooled_var.is_finite()) {
            return Err(NotComputable::Overflow {
                what: Input::BothGroups,
                statistic: "standard error of the difference",
                largest: a.largest().max(b.largest()),
            });
        }
        let t = diff / se;
        let p = t_two_sided_p(t, df)?;
        let q = t_upper_quantile((1.0 - CONFIDENCE_LEVEL) / 2.0, df)?;
        let ci = ConfidenceInterval::new(diff - q * se, diff + q * se, CONFIDENCE_LEVEL);
        let d = diff / pooled_var.sqrt();
        let hedges_g = d * (1.0 - 3.0 / (4.0 * (na + nb) - 9.0));
        Ok(Self {
            variance,
            n_a: a.n(),
            n_b: b.n(),
            mean_a: a.mean(),
            mean_b: b.mean(),
            se,
            t,
            df,
            p,
            ci,
            hedges_g,
        })
    }

    /// Student or Welch.
    pub fn variance(&self) -> Variance {
        self.variance
    }
    /// Size of group a.
    pub fn n_a(&self) -> usize {
        self.n_a
    }
    /// Size of group b.
    pub fn n_b(&self) -> usize {
        self.n_b
    }
    /// Mean of group a (unit of the data).
    pub fn mean_a(&self) -> f64 {
        self.mean_a
    }
    /// Mean of group b (unit of the data).
    pub fn mean_b(&self) -> f64 {
        self.mean_b
    }
    /// Mean difference a − b (unit of the data).
    pub fn mean_diff(&self) -> f64 {
        self.mean_a - self.mean_b
    }
    /// Standard error of the difference (unit of the data).
    pub fn se(&self) -> f64 {
        self.se
    }
    /// t statistic, (mean_a − mean_b) / SE; always finite (SE > 0 because two
    /// constant groups are not computable).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Degrees of freedom (n_a + n_b − 2, or Welch–Satterthwaite, non-integer).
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
    /// Hedges' g: the difference over the pooled SD, small-sample corrected (unitless).
    pub fn hedges_g(&self) -> f64 {
        self.hedges_g
    }
}

/// Unpaired t-test of `a` against `b` (differences and t are a − b).
pub fn ttest_ind(a: &[f64], b: &[f64], variance: Variance) -> Result<TTest, NotComputable> {
    let da = describe_group(a, Input::GroupA)?;
    let db = describe_group(b, Input::GroupB)?;
    TTest::from_descriptives(&da, &db, variance)
}

fn describe_group(values: &[f64], what: Input) -> Result<Descriptives, NotComputable> {
    if values.len() < 2 {
        return Err(NotComputable::TooFew {
            what,
            n: values.len(),
            min: 2,
        });
    }
    Descriptives::of(values, what)
}

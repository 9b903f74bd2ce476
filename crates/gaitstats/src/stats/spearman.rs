//! Spearman rank correlation with a t-approximation or exact permutation p-value and
//! a Fisher-z confidence interval.
//!
//! * **rho**: Pearson's correlation of the average ranks (ties share the mean of the
//!   ranks they span; statrs `RankTieBreaker::Average`, scipy `rankdata`).
//! * **p, t-approximation** (default, [`PValue::TApprox`]): as `scipy.stats.spearmanr`,
//!   `t = rho·sqrt((n − 2) / ((1 + rho)(1 − rho)))`, `p = 2·P(T_{n−2} > |t|)`,
//!   evaluated as `I_{1−rho²}((n−2)/2, 1/2)`; rho = ±1 gives t = ±inf and p = 0.
//! * **p, exact** ([`PValue::Exact`]): the share of pairings of x with a permutation
//!   of y whose |rho| is at least the observed |rho|. For n ≤ 10
//!   ([`Permutation::MAX_ENUMERATION_N`]) all n! permutations are enumerated; above
//!   that, a seeded Monte-Carlo sample of permutations gives `(b + 1)/(m + 1)`. With
//!   ties the tied (average) ranks are permuted like any others, so the null
//!   distribution is the conditional one given the observed tie pattern.
//!   Comparisons are made on doubled centred ranks (integers), so "at least as
//!   extreme" is decided exactly.
//! * **p, auto** ([`PValue::Auto`]): the exact enumeration for n ≤ 10 without ties
//!   in x or y, the t-approximation otherwise. R's `cor.test(method = "spearman")`
//!   likewise does not use the t-approximation for small samples without ties; the
//!   t-approximation is what scipy reports at every n. Which one was used, and why,
//!   is named on every result ([`Spearman::p_detail`]).
//! * **95 % CI** by Fisher's z: `z = atanh(rho)`, `SE = 1/sqrt(n − 3)`,
//!   `[tanh(z − 1.959964·SE), tanh(z + 1.959964·SE)]`; needs n ≥ 4; rho = ±1 gives
//!   the degenerate interval [rho, rho].
//!
//! Not computable: fewer than 3 pairs, x and y of different lengths, a constant x or
//! y (scipy returns NaN there), a NaN or infinite value.
//!
//! ```
//! use gaitstats::stats::{spearman, PValue, Permutation};
//!
//! let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
//! let y = [2.0, 1.0, 4.0, 3.0, 6.0, 5.0];
//! let s = spearman(&x, &y, PValue::TApprox).unwrap();
//! assert!((s.rho() - 0.8285714285714286).abs() < 1e-15); // 1 − 6·6/(6·35)
//! assert!(s.p() > 0.04 && s.p() < 0.05);
//! let exact = spearman(&x, &y, PValue::Exact(Permutation::default())).unwrap();
//! assert_eq!(exact.exact().unwrap().permutations(), 720); // 6! enumerated
//! // A constant variable has no ranks to correlate:
//! assert!(spearman(&x, &[1.0; 6], PValue::TApprox).is_err());
//! ```

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use statrs::statistics::{Data, OrderStatistics, RankTieBreaker};

use super::dist::{normal_upper_quantile, t_two_sided_p_xy};
use super::outcome::{
    check_finite, small_sample_note, ConfidenceInterval, Input, NotComputable, NoteWording,
    StatsError,
};
use super::CONFIDENCE_LEVEL;

/// How the p-value of a correlation is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum PValue {
    /// Student's t with n − 2 df, as `scipy.stats.spearmanr` (the default).
    #[default]
    TApprox,
    /// A permutation p-value: exact enumeration for n ≤ 10, Monte-Carlo above.
    Exact(Permutation),
    /// Exact enumeration for n ≤ [`Permutation::MAX_ENUMERATION_N`] when neither x
    /// nor y has ties; the t-approximation otherwise (larger samples, or ties).
    Auto,
}

impl PValue {
    /// Short name: `t_approx`, `exact` or `auto`.
    pub fn name(&self) -> &'static str {
        match self {
            PValue::TApprox => "t_approx",
            PValue::Exact(_) => "exact",
            PValue::Auto => "auto",
        }
    }
}

/// Settings of the exact permutation test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Permutation {
    permutations: u64,
    seed: u64,
}

impl Permutation {
    /// Samples up to this size are enumerated in full (10! = 3,628,800 pairings).
    pub const MAX_ENUMERATION_N: usize = 10;
    /// Default Monte-Carlo permutations: 100,000 (SE of p at most 0.0016, 0.0007 at
    /// p = 0.05).
    pub const DEFAULT_PERMUTATIONS: u64 = 100_000;
    /// Default seed: 20080301 (so a report is reproducible unless a seed is chosen).
    pub const DEFAULT_SEED: u64 = 20_080_301;

    /// The most Monte-Carlo permutations accepted: 10⁷ (a p of 0.05 then has a
    /// Monte-Carlo standard error of 0.00007; a run takes seconds per correlation).
    pub const MAX_PERMUTATIONS: u64 = 10_000_000;

    /// `permutations` random permutations (1000 to [`MAX_PERMUTATIONS`](Self::MAX_PERMUTATIONS)) for samples above
    /// [`MAX_ENUMERATION_N`](Self::MAX_ENUMERATION_N), drawn from a generator seeded with `seed`.
    pub fn new(permutations: u64, seed: u64) -> Result<Self, StatsError> {
        if permutations < 1000 {
            return Err(StatsError::InvalidOption {
                name: "permutations",
                value: permutations as f64,
                reason: "at least 1000 Monte-Carlo permutations",
            });
        }
        if permutations > Self::MAX_PERMUTATIONS {
            return Err(StatsError::InvalidOption {
                name: "permutations",
                value: permutations as f64,
                reason: "at most 10000000 Monte-Carlo permutations (the p's Monte-Carlo error is then below 0.0002; more only costs time)",
            });
        }
        Ok(Self { permutations, seed })
    }

    /// Monte-Carlo permutations used above the enumeration limit.
    pub fn permutations(&self) -> u64 {
        self.permutations
    }

    /// Seed of the Monte-Carlo generator (ChaCha8 via `seed_from_u64`, portable across platforms).
    pub fn seed(&self) -> u64 {
        self.seed
    }
}

impl Default for Permutation {
    fn default() -> Self {
        Self {
            permutations: Self::DEFAULT_PERMUTATIONS,
            seed: Self::DEFAULT_SEED,
        }
    }
}

/// How a reported p-value was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum PMethod {
    /// t-approximation with n − 2 df.
    TApprox,
    /// All n! permutations enumerated: `p = b / n!`.
    Enumeration,
    /// Seeded Monte-Carlo permutations: `p = (b + 1) / (m + 1)`.
    MonteCarlo,
}

/// The result of a permutation test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExactP {
    p: f64,
    method: PMethod,
    as_extreme: u64,
    permutations: u64,
    seed: Option<u64>,
    conditional_on_ties: bool,
}

impl ExactP {
    /// Two-sided permutation p-value.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// [`PMethod::Enumeration`] or [`PMethod::MonteCarlo`].
    pub fn method(&self) -> PMethod {
        self.method
    }
    /// b: permutations with |rho| ≥ observed |rho| (the identity included when enumerating).
    pub fn as_extreme(&self) -> u64 {
        self.as_extreme
    }
    /// Permutations evaluated: n! or m.
    pub fn permutations(&self) -> u64 {
        self.permutations
    }
    /// The Monte-Carlo seed (`None` for full enumeration).
    pub fn seed(&self) -> Option<u64> {
        self.seed
    }
    /// True when x or y has ties: the tied ranks were permuted as they are, so p is
    /// exact conditional on the observed tie pattern.
    pub fn conditional_on_ties(&self) -> bool {
        self.conditional_on_ties
    }
}

/// A Spearman rank correlation.
#[derive(Debug, Clone, PartialEq)]
pub struct Spearman {
    n: usize,
    rho: f64,
    t: f64,
    p_t_approx: f64,
    exact: Option<ExactP>,
    ci: Result<ConfidenceInterval, NotComputable>,
    asked: PValue,
    ties_x: bool,
    ties_y: bool,
}

impl Spearman {
    /// Number of pairs.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Spearman's rho, in [−1, 1].
    pub fn rho(&self) -> f64 {
        self.rho
    }
    /// The t statistic of the t-approximation (±inf when rho = ±1).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Degrees of freedom of the t-approximation, n − 2.
    pub fn df(&self) -> usize {
        self.n - 2
    }
    /// The p-value asked for: exact if requested, else the t-approximation.
    pub fn p(&self) -> f64 {
        self.exact.map_or(self.p_t_approx, |e| e.p)
    }
    /// How [`p`](Self::p) was obtained.
    pub fn p_method(&self) -> PMethod {
        self.exact.map_or(PMethod::TApprox, |e| e.method)
    }
    /// Two-sided p by the t-approximation (always computed).
    pub fn p_t_approx(&self) -> f64 {
        self.p_t_approx
    }
    /// The permutation test, when [`PValue::Exact`] was asked for.
    pub fn exact(&self) -> Option<&ExactP> {
        self.exact.as_ref()
    }
    /// 95 % Fisher-z confidence interval for rho (not computable for n < 4).
    pub fn ci(&self) -> Result<&ConfidenceInterval, &NotComputable> {
        self.ci.as_ref()
    }
    /// The p-value setting asked for.
    pub fn asked(&self) -> PValue {
        self.asked
    }
    /// Whether x (first) and y (second) have tied values.
    pub fn ties(&self) -> (bool, bool) {
        (self.ties_x, self.ties_y)
    }
    /// How [`p`](Self::p) was obtained, as a phrase for a report row, e.g.
    /// `exact: all 720 orderings of y enumerated (auto: n = 6 ≤ 10, no ties)`,
    /// `t-approximation, 10 df (auto: n = 12 > 10)`,
    /// `exact: all 40320 orderings of y enumerated, conditional on the ties in x`.
    pub fn p_detail(&self) -> String {
        let ties = match (self.ties_x, self.ties_y) {
            (true, true) => Some("x and y"),
            (true, false) => Some("x"),
            (false, true) => Some("y"),
            (false, false) => None,
        };
        let mut detail = match &self.exact {
            None => format!("t-approximation, {} df", self.df()),
            Some(e) => {
                let mut d = match e.method {
                    PMethod::MonteCarlo => format!(
                        "Monte-Carlo: {} random orderings of y (seed {})",
                        e.permutations,
                        e.seed.unwrap_or_default()
                    ),
                    _ => format!("exact: all {} orderings of y enumerated", e.permutations),
                };
                if let Some(t) = ties {
                    d.push_str(&format!(", conditional on the ties in {t}"));
                }
                d
            }
        };
        if self.asked == PValue::Auto {
            let max = Permutation::MAX_ENUMERATION_N;
            let why = match ties {
                _ if self.n > max => format!("n = {} > {max}", self.n),
                Some(t) => format!("ties in {t}"),
                None => format!("n = {} ≤ {max}, no ties", self.n),
            };
            detail.push_str(&format!(" (auto: {why})"));
        }
        detail
    }
}

/// True when `values` holds two equal values.
fn has_ties(values: &[f64]) -> bool {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.windows(2).any(|w| w[0] == w[1])
}

/// Doubled, centred average ranks: `2·rank − (n + 1)`, integers summing to 0.
fn centred_ranks(values: &[f64]) -> Vec<i64> {
    let n = values.len() as i64;
    let ranks = Data::new(values.to_vec()).ranks(RankTieBreaker::Average);
    ranks
        .iter()
        .map(|r| (2.0 * r).round() as i64 - (n + 1))
        .collect()
}

fn dot(a: &[i64], b: &[i64]) -> i128 {
    a.iter().zip(b).map(|(&x, &y)| x as i128 * y as i128).sum()
}

/// Spearman's rank correlation of `x` and `y` (paired by position).
pub fn spearman(x: &[f64], y: &[f64], p_value: PValue) -> Result<Spearman, NotComputable> {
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
    let cx = centred_ranks(x);
    let cy = centred_ranks(y);
    let sxx = dot(&cx, &cx);
    let syy = dot(&cy, &cy);
    match (sxx == 0, syy == 0) {
        (true, true) => return Err(NotComputable::ZeroVariance { what: Input::XAndY }),
        (true, false) => return Err(NotComputable::ZeroVariance { what: Input::X }),
        (false, true) => return Err(NotComputable::ZeroVariance { what: Input::Y }),
        (false, false) => {}
    }
    let sxy = dot(&cx, &cy);
    // rho² = sxy² / (sxx·syy) and 1 − rho² in exact integer arithmetic where it fits.
    let (rho, rho2, one_minus_rho2) = match (sxy.checked_mul(sxy), sxx.checked_mul(syy)) {
        (Some(num), Some(den)) => {
            let rho = if num == den {
                sxy.signum() as f64
            } else {
                (sxy as f64 / (den as f64).sqrt()).clamp(-1.0, 1.0)
            };
            (
                rho,
                num as f64 / den as f64,
                (den - num) as f64 / den as f64,
            )
        }
        _ => {
            let rho = (sxy as f64 / ((sxx as f64).sqrt() * (syy as f64).sqrt())).clamp(-1.0, 1.0);
            (rho, rho * rho, (1.0 - rho) * (1.0 + rho))
        }
    };
    let df = (n - 2) as f64;
    let (t, p_t_approx) = if rho.abs() == 1.0 {
        (rho * f64::INFINITY, 0.0)
    } else {
        let t = rho * (df / ((rho + 1.0) * (1.0 - rho))).sqrt();
        (t, t_two_sided_p_xy(one_minus_rho2, rho2, df)?)
    };
    let (ties_x, ties_y) = (has_ties(x), has_ties(y));
    let ties = ties_x || ties_y;
    let exact = match p_value {
        PValue::TApprox => None,
        PValue::Exact(settings) => Some(permutation_p(&cx, &cy, sxy, settings, ties)),
        PValue::Auto if n <= Permutation::MAX_ENUMERATION_N && !ties => {
            Some(permutation_p(&cx, &cy, sxy, Permutation::default(), false))
        }
        PValue::Auto => None,
    };
    Ok(Spearman {
        n,
        rho,
        t,
        p_t_approx,
        exact,
        ci: fisher_ci(rho, n),
        asked: p_value,
        ties_x,
        ties_y,
    })
}

/// Fisher-z interval at [`CONFIDENCE_LEVEL`].
pub(crate) fn fisher_ci(rho: f64, n: usize) -> Result<ConfidenceInterval, NotComputable> {
    if n < 4 {
        return Err(NotComputable::TooFew {
            what: Input::Pairs,
            n,
            min: 4,
        });
    }
    if rho.abs() == 1.0 {
        return Ok(ConfidenceInterval::new(rho, rho, CONFIDENCE_LEVEL));
    }
    let h = normal_upper_quantile((1.0 - CONFIDENCE_LEVEL) / 2.0)?;
    let z = rho.atanh();
    let se = 1.0 / ((n - 3) as f64).sqrt();
    Ok(ConfidenceInterval::new(
        (z - h * se).tanh(),
        (z + h * se).tanh(),
        CONFIDENCE_LEVEL,
    ))
}

/// Two-sided permutation p for the observed `sxy = Σ cx·cy`.
fn permutation_p(
    cx: &[i64],
    cy: &[i64],
    sxy: i128,
    settings: Permutation,
    conditional_on_ties: bool,
) -> ExactP {
    let observed = sxy.abs();
    let n = cx.len();
    if n <= Permutation::MAX_ENUMERATION_N {
        // Heap's algorithm; each swap updates Σ cx·perm in O(1).
        let mut perm = cy.to_vec();
        let mut s = sxy;
        let mut count = 0u64;
        let mut total = 1u64;
        if s.abs() >= observed {
            count += 1;
        }
        let mut c = vec![0usize; n];
        let mut i = 1;
        while i < n {
            if c[i] < i {
                let j = if i % 2 == 0 { 0 } else { c[i] };
                s += (cx[j] - cx[i]) as i128 * (perm[i] - perm[j]) as i128;
                perm.swap(i, j);
                total += 1;
                if s.abs() >= observed {
                    count += 1;
                }
                c[i] += 1;
                i = 1;
            } else {
                c[i] = 0;
                i += 1;
            }
        }
        ExactP {
            p: count as f64 / total as f64,
            method: PMethod::Enumeration,
            as_extreme: count,
            permutations: total,
            seed: None,
            conditional_on_ties,
        }
    } else {
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let mut perm = cy.to_vec();
        let mut count = 0u64;
        let mut done = 0u64;
        while done < settings.permutations {
            // A stop request ([`gait_core::cancel`], Ctrl-C in Python) ends the draws:
            // the p is then over the permutations drawn, and says so.
            if done % 4096 == 0 && gait_core::cancel::requested() {
                break;
            }
            perm.shuffle(&mut rng);
            if dot(cx, &perm).abs() >= observed {
                count += 1;
            }
            done += 1;
        }
        ExactP {
            p: (count + 1) as f64 / (done + 1) as f64,
            method: PMethod::MonteCarlo,
            as_extreme: count,
            permutations: done,
            seed: Some(settings.seed),
            conditional_on_ties,
        }
    }
}

/// A [`Spearman`] result flattened for a report row: numbers or null, plus the reason.
///
/// JSON keys: `n, rho, p, p_method, p_detail, permutations, ci_low, ci_high, reason,
/// ci_reason, note`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpearmanRecord {
    /// Number of pairs given.
    pub n: usize,
    /// Spearman's rho, null when not computable.
    pub rho: Option<f64>,
    /// Two-sided p by [`p_method`](Self::p_method).
    pub p: Option<f64>,
    /// `t_approx`, `enumeration` or `monte_carlo`.
    pub p_method: Option<PMethod>,
    /// How p was obtained and why, e.g. `t-approximation, 10 df (auto: n = 12 > 10)`
    /// ([`Spearman::p_detail`]); says when an exact p is conditional on ties.
    pub p_detail: Option<String>,
    /// Permutations behind an exact p (n! or the Monte-Carlo count).
    pub permutations: Option<u64>,
    /// Lower bound of the 95 % Fisher-z CI for rho.
    pub ci_low: Option<f64>,
    /// Upper bound of the 95 % Fisher-z CI for rho.
    pub ci_high: Option<f64>,
    /// Why rho and p are null.
    pub reason: Option<String>,
    /// Why only the CI is null (n = 3).
    pub ci_reason: Option<String>,
    /// `n < 5: 4 pairs` when fewer than 5 pairs were given.
    pub note: Option<String>,
}

impl SpearmanRecord {
    /// Correlate and record.
    pub fn compute(x: &[f64], y: &[f64], p_value: PValue) -> Self {
        Self::from_result(x.len(), &spearman(x, y, p_value))
    }

    /// Record of a computed result; `n` is the number of pairs given.
    pub fn from_result(n: usize, result: &Result<Spearman, NotComputable>) -> Self {
        let note = small_sample_note(&[(Input::Pairs, n)], NoteWording::Counts(None));
        match result {
            Ok(s) => Self {
                n: s.n(),
                rho: Some(s.rho()),
                p: Some(s.p()),
                p_method: Some(s.p_method()),
                p_detail: Some(s.p_detail()),
                permutations: s.exact().map(|e| e.permutations()),
                ci_low: s.ci().ok().map(|c| c.low()),
                ci_high: s.ci().ok().map(|c| c.high()),
                reason: None,
                ci_reason: s.ci().err().map(|e| e.to_string()),
                note,
            },
            Err(e) => Self {
                n,
                rho: None,
                p: None,
                p_method: None,
                p_detail: None,
                permutations: None,
                ci_low: None,
                ci_high: None,
                reason: Some(e.to_string()),
                ci_reason: None,
                note,
            },
        }
    }
}

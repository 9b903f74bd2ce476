//! The Mann–Whitney U test of two independent groups, as
//! `scipy.stats.mannwhitneyu(a, b)` with scipy's defaults (`use_continuity=True`,
//! two-sided, `method='auto'`; the rules below are those of scipy 1.17.1,
//! `_mannwhitneyu.py`).
//!
//! * **Ranks** of the pooled sample (average ranks for ties); `R_a` the rank sum of
//!   group a; `U_a = R_a − n_a(n_a + 1)/2` is the **statistic** (U of group a, as
//!   scipy reports it); `U_b = n_a·n_b − U_a`.
//! * **p, `method='auto'`** (named on every result, [`RankPMethod`]):
//!   - no ties and at least one group of at most 8 ([`MannWhitney::MAX_EXACT_N`];
//!     scipy: asymptotic only when both `n_a > 8` and `n_b > 8`, or with ties):
//!     the **exact** null distribution of U (all `C(n_a + n_b, n_a)` splits
//!     equally likely), `p = 2·P(U ≥ max(U_a, U_b))`, at most 1;
//!   - otherwise: the **normal approximation** with tie and continuity
//!     correction, `z = (max(U_a, U_b) − n_a·n_b/2 − 1/2)/σ`,
//!     `σ² = n_a·n_b/12·((n + 1) − Σ(t³ − t)/(n(n − 1)))`, `p = 2·Φ(−z)`, at most 1.
//!
//! Not computable: an empty group, every value of both groups equal (σ = 0; scipy
//! returns p = 1), a NaN or infinite value. A group of one is computable (scipy
//! accepts it); its record carries the n < 5 note.
//!
//! ```
//! use gaitstats::stats::{mann_whitney_u, RankPMethod};
//!
//! let hemiplegia = [12.0, 14.0, 11.0, 15.0, 13.0];
//! let diplegia = [9.0, 10.0, 8.5, 11.5];
//! let u = mann_whitney_u(&hemiplegia, &diplegia).unwrap();
//! assert_eq!(u.method(), RankPMethod::Exact);
//! assert_eq!(u.u_a(), 19.0); // 19 of the 20 (a, b) pairs have a > b
//! assert_eq!(u.u_a() + u.u_b(), 20.0);
//! assert!((u.p() - 4.0 / 126.0).abs() < 1e-15); // 2·P(U ≥ 19) = 2·2/C(9, 4)
//! ```

use serde::Serialize;

use super::dist::normal_two_sided_p;
use super::outcome::{
    check_finite, small_sample_note, three_digits, Input, NotComputable, NoteWording,
};
use super::ranks::{doubled_ranks, has_ties, tie_term, RankPMethod};

/// The result of a Mann–Whitney U test of group a against group b.
#[derive(Debug, Clone, PartialEq)]
pub struct MannWhitney {
    n_a: usize,
    n_b: usize,
    u_a: f64,
    p: f64,
    method: RankPMethod,
    z: Option<f64>,
    ties: bool,
}

impl MannWhitney {
    /// scipy's `method='auto'` is exact (without ties) unless both groups are
    /// larger than this.
    pub const MAX_EXACT_N: usize = 8;

    /// Size of group a.
    pub fn n_a(&self) -> usize {
        self.n_a
    }
    /// Size of group b.
    pub fn n_b(&self) -> usize {
        self.n_b
    }
    /// U of group a: the number of (a, b) pairs with a > b, ties counting 1/2; the
    /// statistic scipy reports.
    pub fn u_a(&self) -> f64 {
        self.u_a
    }
    /// U of group b, `n_a·n_b − U_a`.
    pub fn u_b(&self) -> f64 {
        (self.n_a * self.n_b) as f64 - self.u_a
    }
    /// Alias of [`u_a`](Self::u_a): the statistic as scipy reports it.
    pub fn statistic(&self) -> f64 {
        self.u_a
    }
    /// Two-sided p-value.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// How [`p`](Self::p) was obtained.
    pub fn method(&self) -> RankPMethod {
        self.method
    }
    /// The standardised, continuity-corrected max(U_a, U_b) of the normal
    /// approximation (`None` for an exact p).
    pub fn z(&self) -> Option<f64> {
        self.z
    }
    /// Whether the pooled sample had tied values.
    pub fn ties(&self) -> bool {
        self.ties
    }
    /// Common-language effect size `U_a/(n_a·n_b)`: the probability that a random
    /// value of a exceeds one of b (ties counting 1/2).
    pub fn u_a_fraction(&self) -> f64 {
        self.u_a / (self.n_a * self.n_b) as f64
    }
}

/// The coefficients `c_0..=c_k` of the Gaussian binomial `[small + big choose small]_q`
/// (`c_u` = number of the `C(small + big, small)` splits with `U = u`), built as
/// `Π_{i = 1..small} (1 − q^{big + i})/(1 − q^i)` truncated at degree k: both steps
/// only look down the polynomial, so truncation is exact. `None` when an operation
/// fails (integer overflow).
fn gaussian_binomial<T: Copy + Default>(
    small: usize,
    big: usize,
    k: usize,
    one: T,
    sub: impl Fn(T, T) -> Option<T>,
    add: impl Fn(T, T) -> Option<T>,
) -> Option<Vec<T>> {
    let mut c = vec![T::default(); k + 1];
    c[0] = one;
    for i in 1..=small {
        let up = big + i;
        for u in (up..=k).rev() {
            c[u] = sub(c[u], c[u - up])?;
        }
        for u in i..=k {
            c[u] = add(c[u], c[u - i])?;
        }
    }
    Some(c)
}

/// `(Σ_{u ≤ k} c_u, C(small + big, small))` in exact integers, `None` if they do not
/// fit in i128 (8 against about 200,000).
fn u_lower_tail_exact(small: usize, big: usize, k: usize) -> Option<(f64, f64)> {
    let c = gaussian_binomial(small, big, k, 1i128, i128::checked_sub, i128::checked_add)?;
    // C(big + i, i) = C(big + i − 1, i − 1)·(big + i)/i, exact at every step.
    let total = (1..=small).try_fold(1i128, |acc, i| {
        acc.checked_mul((big + i) as i128).map(|v| v / i as i128)
    })?;
    Some((c.iter().sum::<i128>() as f64, total as f64))
}

/// The same in f64 (as scipy switches to floats beyond u64).
fn u_lower_tail_float(small: usize, big: usize, k: usize) -> (f64, f64) {
    let c = gaussian_binomial(small, big, k, 1f64, |a, b| Some(a - b), |a, b| Some(a + b))
        .unwrap_or_default();
    let total = (1..=small).fold(1f64, |acc, i| acc * (big + i) as f64 / i as f64);
    (c.iter().sum(), total)
}

/// Number of splits with `U ≤ k` and the number of all splits.
fn u_lower_tail(small: usize, big: usize, k: usize) -> (f64, f64) {
    u_lower_tail_exact(small, big, k).unwrap_or_else(|| u_lower_tail_float(small, big, k))
}

/// Mann–Whitney U test of `a` against `b` (the statistic is U of a), as
/// `scipy.stats.mannwhitneyu(a, b)` with its defaults.
pub fn mann_whitney_u(a: &[f64], b: &[f64]) -> Result<MannWhitney, NotComputable> {
    check_finite(a, Input::GroupA)?;
    check_finite(b, Input::GroupB)?;
    for (v, what) in [(a, Input::GroupA), (b, Input::GroupB)] {
        if v.is_empty() {
            return Err(NotComputable::TooFew { what, n: 0, min: 1 });
        }
    }
    let (na, nb) = (a.len(), b.len());
    let pooled: Vec<f64> = a.iter().chain(b).copied().collect();
    let (ranks, groups) = doubled_ranks(&pooled);
    if groups.len() == 1 {
        return Err(NotComputable::ZeroVariance {
            what: Input::BothGroups,
        });
    }
    let r_a2: u64 = ranks[..na].iter().sum();
    // 2·U_a = 2·R_a − n_a(n_a + 1), exact in integers.
    let u_a2 = r_a2 - (na * (na + 1)) as u64;
    let mn = (na * nb) as u64;
    let u_max2 = u_a2.max(2 * mn - u_a2);
    let ties = has_ties(&groups);
    let method = if (na > MannWhitney::MAX_EXACT_N && nb > MannWhitney::MAX_EXACT_N) || ties {
        RankPMethod::NormalApprox
    } else {
        RankPMethod::Exact
    };
    let (p, z) = match method {
        RankPMethod::Exact => {
            // No ties: U is an integer; P(U ≥ u_max) = P(U ≤ n_a·n_b − u_max) by symmetry.
            let k = (2 * mn - u_max2) / 2;
            let (tail, total) = u_lower_tail(na.min(nb), na.max(nb), k as usize);
            ((2.0 * tail / total).min(1.0), None)
        }
        _ => {
            let (naf, nbf) = (na as f64, nb as f64);
            let n = naf + nbf;
            let sigma =
                (naf * nbf / 12.0 * ((n + 1.0) - tie_term(&groups) / (n * (n - 1.0)))).sqrt();
            let z = (u_max2 as f64 / 2.0 - naf * nbf / 2.0 - 0.5) / sigma;
            // scipy: p = 2·ndtr(−z), clipped to 1 (z ≤ 0 when U_a = U_b).
            let p = if z <= 0.0 {
                1.0
            } else {
                normal_two_sided_p(z)?.min(1.0)
            };
            (p, Some(z))
        }
    };
    Ok(MannWhitney {
        n_a: na,
        n_b: nb,
        u_a: u_a2 as f64 / 2.0,
        p,
        method,
        z,
        ties,
    })
}

/// A Mann–Whitney U test flattened for a report row: numbers or null, plus the
/// reason and the small-sample note.
///
/// JSON keys: `test` (`"mann_whitney"`), `n_a, n_b, statistic, u_b, p, method, z,
/// reason, note`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MannWhitneyRecord {
    /// Always `mann_whitney`.
    pub test: &'static str,
    /// Size of group a.
    pub n_a: usize,
    /// Size of group b.
    pub n_b: usize,
    /// U of group a, as scipy reports it.
    pub statistic: Option<f64>,
    /// U of group b, `n_a·n_b − U_a`.
    pub u_b: Option<f64>,
    /// Two-sided p-value.
    pub p: Option<f64>,
    /// `exact` or `normal_approx`.
    pub method: Option<RankPMethod>,
    /// Standardised statistic (normal approximation only).
    pub z: Option<f64>,
    /// Why the test is null.
    pub reason: Option<String>,
    /// `n < 5: 3 in group a, ...` when a group has fewer than 5 observations.
    pub note: Option<String>,
}

impl MannWhitneyRecord {
    /// The test's name in reports and in this record's `test` field.
    pub const TEST: &'static str = "mann_whitney";

    /// Test and record.
    pub fn compute(a: &[f64], b: &[f64]) -> Self {
        let mut record = Self::from_result(&mann_whitney_u(a, b));
        record.n_a = a.len();
        record.n_b = b.len();
        record.note = note(a.len(), b.len());
        record
    }

    /// Record of a computed result (n zero when not computable; use
    /// [`compute`](Self::compute) to keep them).
    pub fn from_result(result: &Result<MannWhitney, NotComputable>) -> Self {
        match result {
            Ok(u) => Self {
                test: Self::TEST,
                n_a: u.n_a(),
                n_b: u.n_b(),
                statistic: Some(u.u_a()),
                u_b: Some(u.u_b()),
                p: Some(u.p()),
                method: Some(u.method()),
                z: u.z(),
                reason: None,
                note: note(u.n_a(), u.n_b()),
            },
            Err(e) => Self {
                test: Self::TEST,
                n_a: 0,
                n_b: 0,
                statistic: None,
                u_b: None,
                p: None,
                method: None,
                z: None,
                reason: Some(e.to_string()),
                note: None,
            },
        }
    }
}

/// The note of a test on groups of `na` and `nb`: with a group below 5 it also gives
/// the smallest two-sided p the test can reach, `2/C(na + nb, na)`.
pub(crate) fn note(na: usize, nb: usize) -> Option<String> {
    let extra = (na >= 1 && nb >= 1).then(|| {
        let (small, big) = (na.min(nb), na.max(nb));
        let splits = (1..=small).fold(1f64, |acc, i| acc * (big + i) as f64 / i as f64);
        format!(
            "the smallest possible two-sided p is {}",
            three_digits((2.0 / splits).min(1.0))
        )
    });
    small_sample_note(
        &[(Input::GroupA, na), (Input::GroupB, nb)],
        NoteWording::Counts(extra.as_deref()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_binomial_counts_splits() {
        // C(7, 3) = 35 splits; U counts 0, 1, 2, 3 (by hand: partitions of u into at
        // most 3 parts of at most 4) are 1, 1, 2, 3.
        let c = gaussian_binomial(3, 4, 12, 1i128, i128::checked_sub, i128::checked_add).unwrap();
        assert_eq!(&c[..4], &[1, 1, 2, 3]);
        assert_eq!(c.iter().sum::<i128>(), 35);
        assert_eq!(c, c.iter().rev().copied().collect::<Vec<_>>()); // symmetric
    }

    #[test]
    fn float_fallback_agrees_with_integers() {
        for (small, big, k) in [(8, 50, 180), (3, 1000, 1400), (8, 8, 31)] {
            let (ti, ni) = u_lower_tail_exact(small, big, k).unwrap();
            let (tf, nf) = u_lower_tail_float(small, big, k);
            assert!(
                (ti - tf).abs() <= 1e-12 * ti,
                "{small} {big} {k}: {ti} {tf}"
            );
            assert_eq!(ni, nf);
        }
        // 8 against 300,000 overflows i128 and falls back to floats.
        assert!(u_lower_tail_exact(8, 300_000, 10).is_none());
        let (t, n) = u_lower_tail(8, 300_000, 10);
        assert!(t > 0.0 && n > 1e38 && t / n < 1e-30);
    }
}

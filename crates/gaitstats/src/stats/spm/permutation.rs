//! Non-parametric (permutation) inference for an SPM{t}, as `spm1d.stats.nonparam`
//! 0.4 does it.
//!
//! * **Permutations.** Two-sample: relabellings of the curves into groups of the
//!   observed sizes (`C(n, n_a)`); one-sample and paired: sign flips of the curves
//!   (`2ⁿ`); regression: orderings of the curves against the scalar (`n!`).
//! * **Every permutation** when there are at most [`EXHAUSTIVE_LIMIT`], in spm1d's
//!   order (lexicographic positions of group a; sign patterns from all `+`; the
//!   lexicographic orderings), and for a two-tailed test only the first half of
//!   that list, as spm1d does (`combinations_half`; a sign flip and its mirror give
//!   the same |t|). Above the limit a Monte-Carlo sample of
//!   [`SpmPermutations::iterations`] random permutations from a ChaCha8 generator
//!   seeded with [`SpmPermutations::seed`] (spm1d draws from numpy's global
//!   generator, so its Monte-Carlo numbers cannot be reproduced draw for draw).
//! * **Threshold.** The max-statistic distribution: per permutation the maximum of
//!   t (one-tailed) or |t| (two-tailed) over the field; t* is its `100(1 − α)`
//!   percentile (numpy's linear interpolation).
//! * **Cluster p.** Per permutation the largest cluster integral above t*
//!   (`MaxClusterIntegral`: the trapezoid sum of `t − t*` over a run of nodes with
//!   `t > t*`, unit spacing; a single node counts `t − t*`; 0 without a run). A
//!   cluster of the observed field (interpolated ends, as in RFT inference) has the
//!   integral of `±t ∓ t*` over its points, and `p` = the share of permutations
//!   whose largest integral is at least that, kept within `[1/N, α]` (N = every
//!   permutation counted, or the Monte-Carlo count) and for a two-tailed test
//!   doubled and capped at α.

use nalgebra::{DMatrixView, DMatrixViewMut};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::super::outcome::NotComputable;
use super::super::pointwise::Alpha;
use super::super::spearman::Permutation;
use super::super::StatsError;
use super::clusters::{clusters, RawCluster};
use super::model::Data;
use super::Tails;

/// Designs with at most this many distinct permutations are enumerated in full
/// (spm1d refuses more without `force_iterations`): 10,000.
pub const EXHAUSTIVE_LIMIT: u64 = 10_000;

/// The Monte-Carlo plan used above [`EXHAUSTIVE_LIMIT`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpmPermutations {
    iterations: u64,
    seed: u64,
}

impl SpmPermutations {
    /// Default Monte-Carlo permutations: 10,000 (spm1d's ceiling without forcing).
    pub const DEFAULT_ITERATIONS: u64 = 10_000;

    /// The most Monte-Carlo permutations of curves accepted: 10⁵ (each keeps its
    /// t field: 10⁵ × 101 samples are 80 MB).
    pub const MAX_ITERATIONS: u64 = 100_000;

    /// `iterations` random permutations (100 to [`MAX_ITERATIONS`](Self::MAX_ITERATIONS))
    /// from a generator seeded with `seed`.
    pub fn new(iterations: u64, seed: u64) -> Result<Self, StatsError> {
        if iterations < 100 {
            return Err(StatsError::InvalidOption {
                name: "permutations",
                value: iterations as f64,
                reason: "at least 100 Monte-Carlo permutations",
            });
        }
        if iterations > Self::MAX_ITERATIONS {
            return Err(StatsError::InvalidOption {
                name: "permutations",
                value: iterations as f64,
                reason: "at most 100000 Monte-Carlo permutations of curves (each keeps its whole t field; a cluster p of 0.05 then has a Monte-Carlo error of 0.0007)",
            });
        }
        Ok(Self { iterations, seed })
    }
    /// Monte-Carlo permutations above the enumeration limit.
    pub fn iterations(&self) -> u64 {
        self.iterations
    }
    /// Seed of the ChaCha8 generator (`seed_from_u64`).
    pub fn seed(&self) -> u64 {
        self.seed
    }
}

impl Default for SpmPermutations {
    /// 10,000 permutations, seed 20080301 (the seed of the Spearman permutations).
    fn default() -> Self {
        Self {
            iterations: Self::DEFAULT_ITERATIONS,
            seed: Permutation::DEFAULT_SEED,
        }
    }
}

/// What a permutation inference ran: the count of permutations behind p and the
/// threshold, and whether they were all of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Ran {
    pub permutations: u64,
    pub exhaustive: bool,
    pub seed: Option<u64>,
}

/// A cluster of the observed field with its permutation p.
pub(crate) struct PermCluster {
    pub raw: RawCluster,
    pub metric: f64,
    pub p: f64,
}

/// The distinct permutations of a design (saturating at u64::MAX).
pub(crate) fn distinct(data: &Data) -> u64 {
    match data {
        Data::TwoSample { n_a, n_b, .. } => binomial(n_a + n_b, (*n_a).min(*n_b)),
        Data::OneSample { n, .. } => {
            if *n >= 64 {
                u64::MAX
            } else {
                1u64 << n
            }
        }
        Data::Regression { x, .. } => (1..=x.len() as u64)
            .try_fold(1u64, |a, k| a.checked_mul(k))
            .unwrap_or(u64::MAX),
    }
}

pub(crate) fn binomial(n: usize, k: usize) -> u64 {
    let mut r: u128 = 1;
    for i in 0..k {
        r = r * (n - i) as u128 / (i + 1) as u128;
        if r > u64::MAX as u128 {
            return u64::MAX;
        }
    }
    r as u64
}

/// Permuted t fields by batches: each permutation is a weight per curve (group-a
/// membership 0/1, a sign ±1, or the regressor value a curve is paired with), so a
/// batch of permutations is one matrix product `W · Y` (weights × curves), then t
/// follows per sample from invariants computed once (totals and sums of squares).
struct Engine {
    /// Curves (row-major, n × q), centred per sample where the design allows.
    y: Vec<f64>,
    n: usize,
    q: usize,
    kind: Kind,
}

enum Kind {
    TwoSample {
        total: Vec<f64>,
        total_sq: Vec<f64>,
        n_a: usize,
        n_b: usize,
    },
    OneSample {
        total_sq: Vec<f64>,
    },
    Regression {
        xc: Vec<f64>,
        sxx: f64,
        syy: Vec<f64>,
    },
}

/// Permutations per matrix product.
const BATCH: usize = 128;

impl Engine {
    fn new(data: &Data, q: usize) -> Self {
        let centred = |y: &[f64], n: usize| -> Vec<f64> {
            let mean: Vec<f64> = col_sum(y, q).iter().map(|s| s / n as f64).collect();
            y.chunks_exact(q)
                .flat_map(|r| r.iter().zip(&mean).map(|(v, m)| v - m))
                .collect()
        };
        match data {
            Data::TwoSample { y, n_a, n_b } => {
                let n = n_a + n_b;
                let yc = centred(y, n);
                let kind = Kind::TwoSample {
                    total: col_sum(&yc, q),
                    total_sq: col_sq(&yc, q),
                    n_a: *n_a,
                    n_b: *n_b,
                };
                Engine { y: yc, n, q, kind }
            }
            Data::OneSample { y, n } => Engine {
                kind: Kind::OneSample {
                    total_sq: col_sq(y, q),
                },
                y: y.clone(),
                n: *n,
                q,
            },
            Data::Regression { y, x } => {
                let n = x.len();
                let yc = centred(y, n);
                let xm = x.iter().sum::<f64>() / n as f64;
                let xc: Vec<f64> = x.iter().map(|v| v - xm).collect();
                let sxx = xc.iter().map(|v| v * v).sum();
                let kind = Kind::Regression {
                    syy: col_sq(&yc, q),
                    xc,
                    sxx,
                };
                Engine { y: yc, n, q, kind }
            }
        }
    }

    /// t fields of `rows` permutations whose weights are `w` (rows × n), into
    /// `out` (rows × q).
    fn fields(&self, w: &[f64], rows: usize, out: &mut [f64]) {
        let (n, q) = (self.n, self.q);
        // Column-major views: Yᵀ is q × n, Wᵀ is n × rows, so (W·Y)ᵀ = Yᵀ·Wᵀ is
        // q × rows column-major, i.e. W·Y row-major.
        let yt = DMatrixView::from_slice(&self.y, q, n);
        let wt = DMatrixView::from_slice(&w[..rows * n], n, rows);
        let mut s = DMatrixViewMut::from_slice(&mut out[..rows * q], q, rows);
        s.gemm(1.0, &yt, &wt, 0.0);
        for f in out[..rows * q].chunks_exact_mut(q) {
            match &self.kind {
                Kind::TwoSample {
                    total,
                    total_sq,
                    n_a,
                    n_b,
                } => {
                    let (na, nb) = (*n_a as f64, *n_b as f64);
                    let df = na + nb - 2.0;
                    let c = (1.0 / na + 1.0 / nb).sqrt();
                    for i in 0..q {
                        let (sa, sb) = (f[i], total[i] - f[i]);
                        let (ma, mb) = (sa / na, sb / nb);
                        let ss = (total_sq[i] - sa * ma - sb * mb).max(0.0);
                        f[i] = (ma - mb) / (ss / df).sqrt() / c;
                    }
                }
                Kind::OneSample { total_sq } => {
                    let nf = n as f64;
                    for i in 0..q {
                        let m = f[i] / nf;
                        let var = ((total_sq[i] - f[i] * m) / (nf - 1.0)).max(0.0);
                        f[i] = m / (var / nf).sqrt();
                    }
                }
                Kind::Regression { sxx, syy, xc } => {
                    let df = (xc.len() - 2) as f64;
                    for i in 0..q {
                        let b = f[i] / sxx;
                        let s2 = ((syy[i] - f[i] * b) / df).max(0.0);
                        f[i] = b / ((s2 / sxx).sqrt() + f64::EPSILON);
                    }
                }
            }
        }
    }
}

fn col_sum(y: &[f64], q: usize) -> Vec<f64> {
    let mut s = vec![0.0; q];
    for r in y.chunks_exact(q) {
        for (a, v) in s.iter_mut().zip(r) {
            *a += v;
        }
    }
    s
}

fn col_sq(y: &[f64], q: usize) -> Vec<f64> {
    let mut s = vec![0.0; q];
    for r in y.chunks_exact(q) {
        for (a, v) in s.iter_mut().zip(r) {
            *a += v * v;
        }
    }
    s
}

/// The weights of the permutations in spm1d's order, or of a seeded Monte-Carlo
/// sample, one row of n per permutation, produced a row at a time.
enum Weights {
    /// Lexicographic positions of group a.
    Combinations(Vec<usize>),
    /// Sign patterns, `itertools.product((1, −1), repeat=n)` order: row i flips
    /// curve j when bit n − 1 − j of i is set.
    Signs(u64),
    /// Lexicographic orderings of the curves.
    Orderings(Vec<usize>),
    /// Random group-a memberships (partial Fisher–Yates on the indices).
    RandomGroups(Vec<usize>, usize, ChaCha8Rng),
    /// Random signs.
    RandomSigns(ChaCha8Rng),
    /// Random orderings.
    RandomOrderings(Vec<usize>, ChaCha8Rng),
}

impl Weights {
    fn fill(&mut self, row: &mut [f64], xc: Option<&[f64]>) {
        let n = row.len();
        match self {
            Weights::Combinations(comb) => {
                row.iter_mut().for_each(|w| *w = 0.0);
                for &j in comb.iter() {
                    row[j] = 1.0;
                }
                next_combination(comb, n);
            }
            Weights::Signs(i) => {
                for (j, w) in row.iter_mut().enumerate() {
                    *w = if (*i >> (n - 1 - j)) & 1 == 1 {
                        -1.0
                    } else {
                        1.0
                    };
                }
                *i += 1;
            }
            Weights::Orderings(order) => {
                regression_weights(order, xc.unwrap_or_default(), row);
                next_permutation(order);
            }
            Weights::RandomGroups(idx, n_a, rng) => {
                row.iter_mut().for_each(|w| *w = 0.0);
                let (chosen, _) = idx.partial_shuffle(rng, *n_a);
                for &j in chosen.iter() {
                    row[j] = 1.0;
                }
            }
            Weights::RandomSigns(rng) => {
                for w in row.iter_mut() {
                    *w = if rng.gen::<bool>() { -1.0 } else { 1.0 };
                }
            }
            Weights::RandomOrderings(order, rng) => {
                order.shuffle(rng);
                regression_weights(order, xc.unwrap_or_default(), row);
            }
        }
    }
}

/// Curve `order[j]` paired with scalar j: its weight is `xc[j]`.
fn regression_weights(order: &[usize], xc: &[f64], row: &mut [f64]) {
    for (j, &r) in order.iter().enumerate() {
        row[r] = xc[j];
    }
}

/// Every permuted t field (row-major, `count × q`) in spm1d's order, or a seeded
/// Monte-Carlo sample.
fn permuted_fields(
    data: &Data,
    q: usize,
    tails: Tails,
    plan: SpmPermutations,
) -> Result<(Vec<f64>, Ran), NotComputable> {
    let total = distinct(data);
    let engine = Engine::new(data, q);
    let n = engine.n;
    let exhaustive = total <= EXHAUSTIVE_LIMIT;
    let count = if exhaustive {
        match tails {
            // spm1d: `i < ncomb/2`, i.e. the first ceil(ncomb/2).
            Tails::Two => total.div_ceil(2),
            Tails::One => total,
        }
    } else {
        plan.iterations
    } as usize;
    let rng = ChaCha8Rng::seed_from_u64(plan.seed);
    let mut weights = match (data, exhaustive) {
        (Data::TwoSample { n_a, .. }, true) => Weights::Combinations((0..*n_a).collect()),
        (Data::TwoSample { n_a, .. }, false) => Weights::RandomGroups((0..n).collect(), *n_a, rng),
        (Data::OneSample { .. }, true) => Weights::Signs(0),
        (Data::OneSample { .. }, false) => Weights::RandomSigns(rng),
        (Data::Regression { .. }, true) => Weights::Orderings((0..n).collect()),
        (Data::Regression { .. }, false) => Weights::RandomOrderings((0..n).collect(), rng),
    };
    let xc = match &engine.kind {
        Kind::Regression { xc, .. } => Some(xc.as_slice()),
        _ => None,
    };
    let mut fields = vec![0.0; count * q];
    let mut w = vec![0.0; BATCH * n];
    for batch in fields.chunks_mut(BATCH * q) {
        // A stop request ([`gait_core::cancel`]) ends the fields here; the caller
        // sees it and reports the call as cancelled, never these fields.
        if gait_core::cancel::requested() {
            return Err(NotComputable::Cancelled);
        }
        let rows = batch.len() / q;
        for row in w.chunks_exact_mut(n).take(rows) {
            weights.fill(row, xc);
        }
        engine.fields(&w, rows, batch);
    }
    let ran = Ran {
        permutations: if exhaustive { total } else { plan.iterations },
        exhaustive,
        seed: (!exhaustive).then_some(plan.seed),
    };
    Ok((fields, ran))
}

/// Next k-combination of 0..n in lexicographic order (no-op after the last).
pub(crate) fn next_combination(c: &mut [usize], n: usize) {
    let k = c.len();
    let mut i = k;
    while i > 0 {
        i -= 1;
        if c[i] < n - k + i {
            c[i] += 1;
            for j in i + 1..k {
                c[j] = c[j - 1] + 1;
            }
            return;
        }
    }
}

/// Next permutation in lexicographic order (no-op after the last).
pub(crate) fn next_permutation(p: &mut [usize]) {
    let n = p.len();
    if n < 2 {
        return;
    }
    let mut i = n - 1;
    while i > 0 && p[i - 1] >= p[i] {
        i -= 1;
    }
    if i == 0 {
        return;
    }
    let mut j = n - 1;
    while p[j] <= p[i - 1] {
        j -= 1;
    }
    p.swap(i - 1, j);
    p[i..].reverse();
}

/// numpy's `percentile(x, 100·(1 − α), method='linear')`.
pub(crate) fn percentile(values: &mut [f64], alpha: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let q = (100.0 * (1.0 - alpha)) / 100.0;
    let virtual_index = n as f64 * q + (1.0 - q) - 1.0;
    let lo = virtual_index.floor().clamp(0.0, (n - 1) as f64);
    let gamma = virtual_index - lo;
    let i = lo as usize;
    let a = values[i];
    let b = values[(i + 1).min(n - 1)];
    let diff = b - a;
    if gamma >= 0.5 {
        b - diff * (1.0 - gamma)
    } else {
        a + diff * gamma
    }
}

/// Largest cluster integral of `t` above `u` (runs of `t > u`, unit spacing).
pub(crate) fn max_cluster_integral(t: &[f64], u: f64) -> f64 {
    let mut best = 0.0_f64;
    let mut i = 0;
    let q = t.len();
    while i < q {
        // Not above the threshold (a NaN is not either: it must not stop the walk).
        if t[i] <= u || t[i].is_nan() {
            i += 1;
            continue;
        }
        let first = i;
        while i < q && t[i] > u {
            i += 1;
        }
        let run = &t[first..i];
        let m = if run.len() == 1 {
            run[0] - u
        } else {
            trapezoid(run.iter().map(|v| v - u))
        };
        best = best.max(m);
    }
    best
}

pub(crate) fn trapezoid(values: impl Iterator<Item = f64>) -> f64 {
    let mut sum = 0.0;
    let mut prev: Option<f64> = None;
    for v in values {
        if let Some(p) = prev {
            sum += 0.5 * (p + v);
        }
        prev = Some(v);
    }
    sum
}

/// Permutation inference of the observed field `t` of `data`.
pub(crate) fn infer(
    data: &Data,
    t: &[f64],
    alpha: Alpha,
    tails: Tails,
    plan: SpmPermutations,
) -> Result<(f64, Vec<PermCluster>, Ran), NotComputable> {
    let q = t.len();
    let total = distinct(data);
    let a = alpha.value();
    let available = if total <= EXHAUSTIVE_LIMIT {
        total
    } else {
        plan.iterations
    };
    if a < 1.0 / available as f64 {
        return Err(NotComputable::TooFewPermutations {
            permutations: available,
            alpha: a,
        });
    }
    let (fields, ran) = permuted_fields(data, q, tails, plan)?;
    let mut maxima: Vec<f64> = fields
        .chunks_exact(q)
        .map(|f| match tails {
            Tails::Two => f.iter().fold(f64::NEG_INFINITY, |m, v| m.max(v.abs())),
            Tails::One => f.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)),
        })
        .collect();
    if maxima.iter().any(|m| !m.is_finite()) {
        return Err(NotComputable::Numerical {
            detail: "a permuted t field is not finite",
        });
    }
    let threshold = percentile(&mut maxima, a);
    let secondary: Vec<f64> = fields
        .chunks_exact(q)
        .map(|f| max_cluster_integral(f, threshold))
        .collect();
    let n_perm = ran.permutations as f64;
    let out = clusters(t, threshold, tails == Tails::Two)
        .into_iter()
        .map(|raw| {
            let s = f64::from(raw.sign);
            let m = if raw.x.len() == 1 {
                raw.z[0] - s * threshold
            } else {
                trapezoid(raw.z.iter().map(|z| z - s * threshold))
            };
            let m = if tails == Tails::Two && m < 0.0 {
                -m
            } else {
                m
            };
            let share =
                secondary.iter().filter(|v| **v >= m).count() as f64 / secondary.len() as f64;
            let mut p = share.max(1.0 / n_perm).min(a);
            if tails == Tails::Two {
                p = (2.0 * p).min(a);
            }
            PermCluster { raw, metric: m, p }
        })
        .collect();
    Ok((threshold, out, ran))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_and_permutations_in_lexicographic_order() {
        let mut c = vec![0, 1];
        let mut all = vec![c.clone()];
        for _ in 0..5 {
            next_combination(&mut c, 4);
            all.push(c.clone());
        }
        assert_eq!(
            all,
            [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]].map(|a| a.to_vec())
        );
        let mut p = vec![0, 1, 2];
        let mut all = vec![p.clone()];
        for _ in 0..5 {
            next_permutation(&mut p);
            all.push(p.clone());
        }
        assert_eq!(all[3], [1, 2, 0]);
        assert_eq!(all[5], [2, 1, 0]);
        assert_eq!(binomial(16, 8), 12_870);
    }

    #[test]
    fn percentile_is_numpys_linear() {
        // numpy.percentile([1, 2, 3, 4, 10], 95) = 8.8 (numpy 2.4.6)
        let mut v = [10.0, 1.0, 3.0, 2.0, 4.0];
        assert!((percentile(&mut v, 0.05) - 8.8).abs() < 1e-12);
    }

    #[test]
    fn cluster_integral_is_the_trapezoid_of_the_excess() {
        // runs: [3, 4] over 2 → trapz([1, 2]) = 1.5; single 5 → 3.
        assert_eq!(max_cluster_integral(&[3.0, 4.0, 0.0, 5.0, 1.0], 2.0), 3.0);
        assert_eq!(max_cluster_integral(&[3.0, 4.0, 0.0], 2.0), 1.5);
        assert_eq!(max_cluster_integral(&[0.0, 1.0], 2.0), 0.0);
    }

    #[test]
    fn a_cluster_walk_passes_over_nan() {
        // A NaN is no part of a cluster (and must not stop the walk): runs [3], [1.5, 2.5].
        let t = [f64::NAN, 3.0, f64::NAN, 1.5, 2.5];
        assert_eq!(max_cluster_integral(&t, 1.0), 2.0);
    }
}

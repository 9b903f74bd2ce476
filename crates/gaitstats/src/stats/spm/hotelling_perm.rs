//! Permutation inference for Hotelling's T² fields (see [`super::hotelling`] for
//! the exchangeable units and where they differ from spm1d 0.4.55's).
//!
//! Each permutation is one weight per leg (a sign ±1, or the group-a membership
//! 0/1), so a batch of permutations is one matrix product `W · Y` (weights × legs ×
//! (samples·variables)); T² then follows per sample from invariants computed once:
//! `S = Σ y y'` (a sign flip leaves it unchanged; a relabelling leaves the total
//! unchanged), so the covariance of a permutation is `S` minus the permuted means'
//! outer products.

use nalgebra::{DMatrixView, DMatrixViewMut};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::super::outcome::NotComputable;
use super::super::pointwise::Alpha;
use super::clusters::clusters;
use super::hotelling::{quad_form, T2Data};
use super::permutation::{
    binomial, max_cluster_integral, next_combination, trapezoid, PermCluster, Ran, SpmPermutations,
    EXHAUSTIVE_LIMIT,
};

const EPS: f64 = f64::EPSILON;
const BATCH: usize = 128;

/// Distinct permutations: 2ⁿ sign flips, or C(n_a + n_b, n_a) splits.
fn distinct(data: &T2Data) -> u64 {
    match data {
        T2Data::OneSample { n, .. } => {
            if *n >= 64 {
                u64::MAX
            } else {
                1u64 << n
            }
        }
        T2Data::TwoSample { n_a, n_b, .. } => binomial(n_a + n_b, (*n_a).min(*n_b)),
    }
}

enum Weights {
    Signs(u64),
    RandomSigns(ChaCha8Rng),
    Combinations(Vec<usize>),
    RandomGroups(Vec<usize>, usize, ChaCha8Rng),
}

impl Weights {
    fn fill(&mut self, row: &mut [f64]) {
        let n = row.len();
        match self {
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
            Weights::RandomSigns(rng) => {
                for w in row.iter_mut() {
                    *w = if rng.gen::<bool>() { -1.0 } else { 1.0 };
                }
            }
            Weights::Combinations(c) => {
                row.iter_mut().for_each(|w| *w = 0.0);
                for &j in c.iter() {
                    row[j] = 1.0;
                }
                next_combination(c, n);
            }
            Weights::RandomGroups(idx, n_a, rng) => {
                row.iter_mut().for_each(|w| *w = 0.0);
                let (chosen, _) = idx.partial_shuffle(rng, *n_a);
                for &j in chosen.iter() {
                    row[j] = 1.0;
                }
            }
        }
    }
}

/// Every permuted T² field (row-major, `count × q`), or a seeded Monte-Carlo sample.
fn permuted_fields(
    data: &T2Data,
    q: usize,
    p: usize,
    plan: SpmPermutations,
) -> Result<(Vec<f64>, Ran), NotComputable> {
    let width = q * p;
    let total = distinct(data);
    let exhaustive = total <= EXHAUSTIVE_LIMIT;
    let count = if exhaustive { total } else { plan.iterations() } as usize;
    let rng = ChaCha8Rng::seed_from_u64(plan.seed());
    // The legs (centred for the two-sample design) and Σ y y' per sample.
    let (y, n, mut weights) = match data {
        T2Data::OneSample { y, n } => {
            let w = if exhaustive {
                Weights::Signs(0)
            } else {
                Weights::RandomSigns(rng)
            };
            (y.clone(), *n, w)
        }
        T2Data::TwoSample { y, n_a, n_b } => {
            let n = n_a + n_b;
            let mut mean = vec![0.0; width];
            for r in y.chunks_exact(width) {
                mean.iter_mut().zip(r).for_each(|(a, v)| *a += v);
            }
            mean.iter_mut().for_each(|a| *a /= n as f64);
            let yc = y
                .chunks_exact(width)
                .flat_map(|r| r.iter().zip(&mean).map(|(v, m)| v - m))
                .collect();
            let w = if exhaustive {
                Weights::Combinations((0..*n_a).collect())
            } else {
                Weights::RandomGroups((0..n).collect(), *n_a, rng)
            };
            (yc, n, w)
        }
    };
    let mut total_sum = vec![0.0; width];
    let mut cross = vec![0.0; q * p * p];
    for r in y.chunks_exact(width) {
        total_sum.iter_mut().zip(r).for_each(|(a, v)| *a += v);
        for i in 0..q {
            let x = &r[i * p..(i + 1) * p];
            let a = &mut cross[i * p * p..(i + 1) * p * p];
            for u in 0..p {
                for v in 0..p {
                    a[u * p + v] += x[u] * x[v];
                }
            }
        }
    }
    let yt = DMatrixView::from_slice(&y, width, n);
    let mut fields = vec![0.0; count * q];
    let mut w = vec![0.0; BATCH * n];
    let mut sums = vec![0.0; BATCH * width];
    let mut cov = vec![0.0; p * p];
    let mut d = vec![0.0; p];
    let mut z = vec![0.0; p];
    for batch in fields.chunks_mut(BATCH * q) {
        let rows = batch.len() / q;
        for row in w.chunks_exact_mut(n).take(rows) {
            weights.fill(row);
        }
        let wt = DMatrixView::from_slice(&w[..rows * n], n, rows);
        let mut s = DMatrixViewMut::from_slice(&mut sums[..rows * width], width, rows);
        s.gemm(1.0, &yt, &wt, 0.0);
        for (f, sr) in batch.chunks_exact_mut(q).zip(sums.chunks_exact(width)) {
            for i in 0..q {
                let sa = &sr[i * p..(i + 1) * p];
                let c0 = &cross[i * p * p..(i + 1) * p * p];
                let (scale, factor) = match data {
                    T2Data::OneSample { .. } => {
                        let nf = n as f64;
                        for u in 0..p {
                            d[u] = sa[u] / nf;
                            for v in 0..p {
                                cov[u * p + v] = c0[u * p + v] - sa[u] * sa[v] / nf;
                            }
                        }
                        (1.0 / (nf - 1.0), nf)
                    }
                    T2Data::TwoSample { n_a, n_b, .. } => {
                        let (na, nb) = (*n_a as f64, *n_b as f64);
                        let tot = &total_sum[i * p..(i + 1) * p];
                        for u in 0..p {
                            let (au, bu) = (sa[u], tot[u] - sa[u]);
                            d[u] = bu / nb - au / na;
                            for v in 0..p {
                                let (av, bv) = (sa[v], tot[v] - sa[v]);
                                cov[u * p + v] = c0[u * p + v] - au * av / na - bu * bv / nb;
                            }
                        }
                        (1.0 / (na + nb - 2.0), na * nb / (na + nb))
                    }
                };
                cov.iter_mut().for_each(|x| *x = *x * scale + EPS);
                f[i] = factor
                    * quad_form(&mut cov, &d, p, &mut z).ok_or(NotComputable::Numerical {
                        detail: "a permuted covariance matrix of the variables is singular",
                    })?;
            }
        }
    }
    let ran = Ran {
        permutations: if exhaustive { total } else { plan.iterations() },
        exhaustive,
        seed: (!exhaustive).then_some(plan.seed()),
    };
    Ok((fields, ran))
}

/// numpy's `percentile(x, 100·(1 − α), method='midpoint')` (spm1d's Hotelling
/// permuter).
fn percentile_midpoint(values: &mut [f64], alpha: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let q = (100.0 * (1.0 - alpha)) / 100.0;
    let index = (n - 1) as f64 * q;
    let (lo, hi) = (index.floor() as usize, (index.ceil() as usize).min(n - 1));
    if index.fract() == 0.0 {
        return values[lo];
    }
    let (a, b) = (values[lo], values[hi]);
    b - (b - a) * 0.5
}

/// Permutation inference of the observed T² field `z` of `data`.
pub(crate) fn infer(
    data: &T2Data,
    z: &[f64],
    p: usize,
    alpha: Alpha,
    plan: SpmPermutations,
) -> Result<(f64, Vec<PermCluster>, Ran), NotComputable> {
    let q = z.len();
    let total = distinct(data);
    let a = alpha.value();
    let available = if total <= EXHAUSTIVE_LIMIT {
        total
    } else {
        plan.iterations()
    };
    if a < 1.0 / available as f64 {
        return Err(NotComputable::TooFewPermutations {
            permutations: available,
            alpha: a,
        });
    }
    let (fields, ran) = permuted_fields(data, q, p, plan)?;
    let mut maxima: Vec<f64> = fields
        .chunks_exact(q)
        .map(|f| f.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)))
        .collect();
    if maxima.iter().any(|m| !m.is_finite()) {
        return Err(NotComputable::Numerical {
            detail: "a permuted T² field is not finite",
        });
    }
    let threshold = percentile_midpoint(&mut maxima, a);
    let secondary: Vec<f64> = fields
        .chunks_exact(q)
        .map(|f| max_cluster_integral(f, threshold))
        .collect();
    let n_perm = ran.permutations as f64;
    let out = clusters(z, threshold, false)
        .into_iter()
        .map(|raw| {
            let m = if raw.x.len() == 1 {
                raw.z[0] - threshold
            } else {
                trapezoid(raw.z.iter().map(|v| v - threshold))
            };
            let share =
                secondary.iter().filter(|v| **v >= m).count() as f64 / secondary.len() as f64;
            let p = share.max(1.0 / n_perm).min(a);
            PermCluster { raw, metric: m, p }
        })
        .collect();
    Ok((threshold, out, ran))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_is_numpys_midpoint() {
        // numpy.percentile([1, 2, 3, 4, 10], 95, method='midpoint') = 7.0 (numpy 1.26.4);
        // at 75 the index is 3 exactly: 4.0.
        let mut v = [10.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(percentile_midpoint(&mut v, 0.05), 7.0);
        assert_eq!(percentile_midpoint(&mut v, 0.25), 4.0);
    }
}

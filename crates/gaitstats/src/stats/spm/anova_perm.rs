//! Permutation inference for an SPM{F} of a one-way design, as spm1d 0.4.55's
//! `spm1d.stats.nonparam.anova1` and `anova1rm` do it.
//!
//! * **anova1**: relabellings of the curves into groups of the observed sizes, the
//!   `N!/(n_1!…n_k!)` distinct ones (`MultiFactorPermuter`); the threshold is the
//!   `100(1 − α)` percentile of the permutations' maxima of F by numpy's linear
//!   interpolation.
//! * **anova1rm**: spm1d 0.4.55 still runs the former implementation
//!   (`nonparam_old`), which permutes every row of the design (all `J!`
//!   orderings of the J = k·n curves, legs and conditions alike, duplicates
//!   included) and takes the percentile by numpy's `midpoint` rule. This is
//!   reproduced as is (so that the numbers are spm1d's); note that such
//!   permutations also exchange curves between legs.
//! * Every permutation is used when there are at most
//!   [`EXHAUSTIVE_LIMIT`](super::EXHAUSTIVE_LIMIT) (the order does not change the
//!   result), else a seeded ChaCha8 Monte-Carlo sample of `plan.iterations()`.
//! * **Cluster p**: per permutation the largest cluster integral above F*
//!   (`MaxClusterIntegral`); a cluster's p is the share of permutations whose
//!   largest integral is at least its own, within `[1/N, α]`, as for SPM{t}.
//!   Permutations that only relabel whole groups of equal size (or, for
//!   `anova1rm`'s row permutations, whole legs and conditions) reproduce the
//!   observed field exactly; such ties count as at least as large (within 1e-9
//!   relative). spm1d compares them bit for bit, so its count of the ties depends
//!   on the rounding of each permutation's sums: its p can be lower by up to
//!   (ties)/N.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::anova::{AnovaData, AnovaDesign};
use super::clusters::clusters;
use super::permutation::{
    max_cluster_integral, next_permutation, percentile, trapezoid, Ran, EXHAUSTIVE_LIMIT,
};
use super::rft_field::FieldCluster;
use super::SpmPermutations;
use crate::stats::outcome::NotComputable;
use crate::stats::pointwise::Alpha;

/// Distinct permutations of the design (saturating at u64::MAX).
pub(crate) fn distinct(d: &AnovaData) -> u64 {
    let j = d.rows() as u64;
    match d.design {
        AnovaDesign::OneWay => {
            // N!/(n_1!…n_k!) as a product of binomials.
            let mut counts = vec![0u64; d.k];
            for &g in &d.labels {
                counts[g] += 1;
            }
            let mut total: u128 = 1;
            let mut left = j;
            for c in counts {
                let mut b: u128 = 1;
                for i in 0..c {
                    b = b * u128::from(left - i) / u128::from(i + 1);
                    if b > u128::from(u64::MAX) {
                        return u64::MAX;
                    }
                }
                total = total.saturating_mul(b);
                if total > u128::from(u64::MAX) {
                    return u64::MAX;
                }
                left -= c;
            }
            total as u64
        }
        AnovaDesign::RepeatedMeasures => (1..=j)
            .try_fold(1u64, |a, k| a.checked_mul(k))
            .unwrap_or(u64::MAX),
    }
}

/// The invariants of the permuted F fields: the curves centred per sample and
/// their total sum of squares.
struct Engine<'a> {
    d: &'a AnovaData,
    yc: Vec<f64>,
    sst: Vec<f64>,
}

impl<'a> Engine<'a> {
    fn new(d: &'a AnovaData) -> Self {
        let q = d.q;
        let n = d.rows() as f64;
        let mut m = vec![0.0; q];
        for r in d.y.chunks_exact(q) {
            for (a, v) in m.iter_mut().zip(r) {
                *a += v;
            }
        }
        m.iter_mut().for_each(|a| *a /= n);
        let yc: Vec<f64> =
            d.y.chunks_exact(q)
                .flat_map(|r| r.iter().zip(&m).map(|(v, mm)| v - mm))
                .collect();
        let mut sst = vec![0.0; q];
        for r in yc.chunks_exact(q) {
            for (a, v) in sst.iter_mut().zip(r) {
                *a += v * v;
            }
        }
        Engine { d, yc, sst }
    }

    /// The F field of one permutation: `labels` (one-way: each row's group) or
    /// `order` (repeated measures: row j of the design holds curve `order[j]`).
    fn field(&self, perm: &[usize], out: &mut [f64]) {
        let d = self.d;
        let (q, k) = (d.q, d.k);
        match d.design {
            AnovaDesign::OneWay => {
                let mut sums = vec![0.0; k * q];
                let mut counts = vec![0.0; k];
                for (r, &g) in self.yc.chunks_exact(q).zip(perm) {
                    counts[g] += 1.0;
                    for (s, v) in sums[g * q..(g + 1) * q].iter_mut().zip(r) {
                        *s += v;
                    }
                }
                let df_a = (k - 1) as f64;
                let df_e = (d.rows() - k) as f64;
                for i in 0..q {
                    let ssa: f64 = (0..k).map(|g| sums[g * q + i].powi(2) / counts[g]).sum();
                    let sse = (self.sst[i] - ssa).max(0.0);
                    out[i] = (ssa / df_a) / (sse / df_e);
                }
            }
            AnovaDesign::RepeatedMeasures => {
                let n = d.subjects;
                let mut cond = vec![0.0; k * q];
                let mut subj = vec![0.0; n * q];
                for (j, &row) in perm.iter().enumerate() {
                    let (c, s) = (j / n, j % n);
                    let r = &self.yc[row * q..(row + 1) * q];
                    for i in 0..q {
                        cond[c * q + i] += r[i];
                        subj[s * q + i] += r[i];
                    }
                }
                let df_a = (k - 1) as f64;
                let df_e = ((k - 1) * (n - 1)) as f64;
                for i in 0..q {
                    let ssa: f64 = (0..k).map(|c| cond[c * q + i].powi(2)).sum::<f64>() / n as f64;
                    let sss: f64 = (0..n).map(|s| subj[s * q + i].powi(2)).sum::<f64>() / k as f64;
                    let sse = (self.sst[i] - ssa - sss).max(0.0);
                    out[i] = (ssa / df_a) / (sse / df_e);
                }
            }
        }
    }
}

/// numpy's `percentile(x, 100·(1 − α), interpolation='midpoint')` (spm1d's
/// former permutation code): the mean of the two order statistics around the
/// virtual index `(n − 1)(1 − α)`, or the one it falls on.
pub(crate) fn percentile_midpoint(values: &mut [f64], alpha: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let vi = (n - 1) as f64 * (1.0 - alpha);
    let lo = vi.floor();
    let i = lo as usize;
    if vi == lo {
        values[i]
    } else {
        0.5 * (values[i] + values[(i + 1).min(n - 1)])
    }
}

/// Permutations per parallel batch.
const BATCH: usize = 64;

/// Permutation inference of the observed field `f` of `d`: F*, the clusters with
/// their p, and what ran.
pub(crate) fn infer(
    d: &AnovaData,
    f: &[f64],
    alpha: Alpha,
    plan: SpmPermutations,
) -> Result<(f64, Vec<FieldCluster>, Ran), NotComputable> {
    let q = d.q;
    let total = distinct(d);
    let a = alpha.value();
    let exhaustive = total <= EXHAUSTIVE_LIMIT;
    let count = if exhaustive { total } else { plan.iterations() };
    if a < 1.0 / count as f64 {
        return Err(NotComputable::TooFewPermutations {
            permutations: count,
            alpha: a,
        });
    }
    let engine = Engine::new(d);
    let j = d.rows();
    let start: Vec<usize> = match d.design {
        AnovaDesign::OneWay => d.labels.clone(),
        AnovaDesign::RepeatedMeasures => (0..j).collect(),
    };
    let mut current = start.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(plan.seed());
    let mut maxima = Vec::with_capacity(count as usize);
    let mut fields = vec![0.0; count as usize * q];
    let mut done = 0usize;
    while done < count as usize {
        let rows = BATCH.min(count as usize - done);
        let mut perms: Vec<Vec<usize>> = Vec::with_capacity(rows);
        for _ in 0..rows {
            if exhaustive {
                perms.push(current.clone());
                next_permutation(&mut current);
            } else {
                let mut p = start.clone();
                p.shuffle(&mut rng);
                perms.push(p);
            }
        }
        fields[done * q..(done + rows) * q]
            .par_chunks_mut(q)
            .zip(perms.par_iter())
            .for_each(|(out, p)| engine.field(p, out));
        done += rows;
    }
    for fld in fields.chunks_exact(q) {
        let m = fld.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
        if !m.is_finite() {
            return Err(NotComputable::Numerical {
                detail: "a permuted F field is not finite",
            });
        }
        maxima.push(m);
    }
    let threshold = match d.design {
        AnovaDesign::OneWay => percentile(&mut maxima, a),
        AnovaDesign::RepeatedMeasures => percentile_midpoint(&mut maxima, a),
    };
    let secondary: Vec<f64> = fields
        .par_chunks(q)
        .map(|fld| max_cluster_integral(fld, threshold))
        .collect();
    let n_perm = count as f64;
    let out = clusters(f, threshold, false)
        .into_iter()
        .map(|raw| {
            let m = if raw.x.len() == 1 {
                raw.z[0] - threshold
            } else {
                trapezoid(raw.z.iter().map(|z| z - threshold))
            };
            // Ties: permutations that relabel legs or levels wholesale give the
            // observed field again; they count as "at least as large" whatever
            // the rounding of their sums (spm1d's count of them depends on it).
            let tie = 1e-9 * m.abs();
            let share =
                secondary.iter().filter(|v| **v >= m - tie).count() as f64 / secondary.len() as f64;
            let p = share.max(1.0 / n_perm).min(a);
            FieldCluster::new(&raw, q, p)
        })
        .collect();
    Ok((
        threshold,
        out,
        Ran {
            permutations: count,
            exhaustive,
            seed: (!exhaustive).then_some(plan.seed()),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn midpoint_percentile_is_numpys() {
        // numpy.percentile([1, 2, 3, 4, 10], 95, method='midpoint') = 7.0 (numpy 2.4.6)
        let mut v = [10.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(percentile_midpoint(&mut v, 0.05), 7.0);
        // virtual index on an order statistic: percentile([1, 2, 3], 50) = 2
        assert_eq!(percentile_midpoint(&mut [3.0, 1.0, 2.0], 0.5), 2.0);
    }
}

//! Permutation inference for the three F fields of a two-way ANOVA, as spm1d
//! 0.4.55's `spm1d.stats.nonparam.anova2`, `anova2onerm` and `anova2rm` do it.
//!
//! spm1d 0.4.55 runs its former permutation code for every two-way design
//! (`nonparam_old`, `_PermuterANOVA1DmultiF`), reproduced as is so that the
//! numbers are spm1d's:
//!
//! * **Permutations**: orderings of all J rows of the design (levels and legs stay
//!   where they are, the curves move: legs and levels alike are exchanged, as for
//!   spm1d's `anova1rm`); `J!` in all, so at least 40,320 for the smallest design
//!   (8 rows) — above [`EXHAUSTIVE_LIMIT`], so always a Monte-Carlo sample of
//!   `plan.iterations()` orderings from a ChaCha8 generator seeded with
//!   `plan.seed()` (spm1d draws `np.random.permutation(J)` from numpy's global
//!   generator; [`super::SpmF2::permutation_orderings`] replays such a recorded
//!   sequence exactly).
//! * **Thresholds**: per effect, the `100(1 − α)` percentile of the orderings'
//!   maxima of its F field by numpy's `midpoint` rule.
//! * **Cluster p**: per effect and ordering the largest cluster integral above
//!   that effect's threshold (`MaxClusterIntegral`); spm1d then compares each
//!   cluster with **all three effects' values pooled** (its `Z2` array of shape
//!   3 × N is passed whole to every cluster's inference) — reproduced. p is the
//!   share of the 3N pooled values at least the cluster's integral (ties within
//!   1e-9 relative, as for the one-way designs), within `[1/N, α]`.
//! * An effect whose observed field cannot be inferred (F = 0/0 at a sample) has
//!   no threshold and contributes nothing to the pooled values.
//!
//! Each ordering's three fields come from one pass over its rows
//! ([`super::anova2_pass`]); the observed fields from the definitions
//! ([`super::anova2::f_fields`]). The orderings are drawn in batches from the one
//! generator, the next batch while the current one is computed in parallel.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::anova2::{Effect, SpmF2, TwoWayData};
use super::anova2_pass::OnePass;
use super::anova_perm::percentile_midpoint;
use super::clusters::clusters;
use super::permutation::{max_cluster_integral, trapezoid, EXHAUSTIVE_LIMIT};

const _: () = assert!(EXHAUSTIVE_LIMIT < 40_320);
use super::rft_field::{FieldCluster, FieldInference, FieldStat};
use super::{Method, SpmPermutations};
use crate::stats::outcome::NotComputable;
use crate::stats::pointwise::Alpha;

/// Where the orderings come from.
pub(crate) enum Orderings<'a> {
    /// Seeded Monte-Carlo orderings.
    Plan(SpmPermutations),
    /// A recorded sequence.
    Given(&'a [Vec<usize>]),
}

/// Orderings per parallel batch.
const BATCH: usize = 64;

type Effects = [Result<FieldInference, NotComputable>; 3];

/// Permutation inference of the three effects of `spm` (data `d`).
pub(crate) fn infer(
    spm: &SpmF2,
    d: &TwoWayData,
    alpha: Alpha,
    orderings: Orderings<'_>,
) -> Result<Effects, NotComputable> {
    let q = d.q;
    let j = d.rows();
    let a = alpha.value();
    // J ≥ 8 rows: J! ≥ 40,320 orderings, above the enumeration limit.
    let (count, seed) = match &orderings {
        Orderings::Plan(p) => (p.iterations(), Some(p.seed())),
        Orderings::Given(o) => (o.len() as u64, None),
    };
    if count == 0 || a < 1.0 / count as f64 {
        return Err(NotComputable::TooFewPermutations {
            permutations: count,
            alpha: a,
        });
    }
    let n = count as usize;
    // Per ordering, the three fields (effect-major within the ordering).
    let mut fields = vec![0.0; n * 3 * q];
    let pass = OnePass::new(d);
    let mut rng = seed.map(ChaCha8Rng::seed_from_u64);
    // The orderings from `done` on, one batch: drawn in sequence from the one
    // generator (the same orderings whatever the threads).
    let batch_from = |done: usize, rng: &mut Option<ChaCha8Rng>| -> Vec<Vec<usize>> {
        let rows = BATCH.min(n - done);
        match &orderings {
            Orderings::Plan(_) => (0..rows)
                .map(|_| {
                    let mut p: Vec<usize> = (0..j).collect();
                    if let Some(r) = rng.as_mut() {
                        p.shuffle(r);
                    }
                    p
                })
                .collect(),
            Orderings::Given(o) => o[done..done + rows].to_vec(),
        }
    };
    let mut batch = batch_from(0, &mut rng);
    let mut done = 0usize;
    while done < n {
        let next = done + batch.len();
        let out = &mut fields[done * 3 * q..next * 3 * q];
        // The next batch is drawn while this one is computed.
        let (following, ()) = rayon::join(
            || {
                if next < n {
                    batch_from(next, &mut rng)
                } else {
                    Vec::new()
                }
            },
            || {
                out.par_chunks_mut(3 * q)
                    .zip(batch.par_iter())
                    .for_each_init(
                        || pass.scratch(),
                        |scratch, (o, p)| pass.fields(p, scratch, o),
                    )
            },
        );
        batch = following;
        done = next;
    }
    let observed: Vec<Result<&[f64], NotComputable>> =
        Effect::ALL.iter().map(|e| spm.field_checked(*e)).collect();
    // Thresholds of the effects whose observed field is valid.
    let mut thresholds: [Option<f64>; 3] = [None; 3];
    for (e, obs) in observed.iter().enumerate() {
        if obs.is_err() {
            continue;
        }
        let mut maxima: Vec<f64> = fields
            .chunks_exact(3 * q)
            .map(|f| {
                f[e * q..(e + 1) * q]
                    .iter()
                    .fold(f64::NEG_INFINITY, |m, v| m.max(*v))
            })
            .collect();
        if maxima.iter().any(|m| !m.is_finite()) {
            return Err(NotComputable::Numerical {
                detail: "a permuted F field is not finite",
            });
        }
        thresholds[e] = Some(percentile_midpoint(&mut maxima, a));
    }
    // The pooled secondary distribution (spm1d's whole Z2 array).
    let pooled: Vec<f64> = (0..3)
        .filter_map(|e| thresholds[e].map(|t| (e, t)))
        .flat_map(|(e, t)| {
            fields
                .par_chunks(3 * q)
                .map(|f| max_cluster_integral(&f[e * q..(e + 1) * q], t))
                .collect::<Vec<f64>>()
        })
        .collect();
    let n_perm = count as f64;
    let mut out: Vec<Result<FieldInference, NotComputable>> = Vec::with_capacity(3);
    for (e, obs) in observed.into_iter().enumerate() {
        let effect = Effect::ALL[e];
        out.push(obs.map(|f| {
            let threshold = thresholds[e].unwrap_or(f64::INFINITY);
            let found = clusters(f, threshold, false)
                .into_iter()
                .map(|raw| {
                    let m = if raw.x.len() == 1 {
                        raw.z[0] - threshold
                    } else {
                        trapezoid(raw.z.iter().map(|z| z - threshold))
                    };
                    let tie = 1e-9 * m.abs();
                    let share = pooled.iter().filter(|v| **v >= m - tie).count() as f64
                        / pooled.len() as f64;
                    let p = share.max(1.0 / n_perm).min(a);
                    FieldCluster::new(&raw, q, p)
                })
                .collect();
            FieldInference {
                stat: FieldStat::F,
                z: f.to_vec(),
                df: spm.df(effect),
                fwhm: spm.fwhm(),
                resels: spm.resels(),
                alpha,
                method: Method::Permutation,
                permutations: Some(count),
                exhaustive: Some(false),
                seed,
                threshold,
                clusters: found,
            }
        }));
    }
    let mut it = out.into_iter();
    match (it.next(), it.next(), it.next()) {
        (Some(x), Some(y), Some(z)) => Ok([x, y, z]),
        _ => Err(NotComputable::Numerical {
            detail: "three effects",
        }),
    }
}

//! SPM{F}: one-way ANOVA between groups and one-way repeated-measures ANOVA over
//! the gait cycle, equal to spm1d 0.4.55's `spm1d.stats.anova1(Y, A,
//! equal_var=True)` and `anova1rm(Y, A, SUBJ)` and to their permutation twins in
//! `spm1d.stats.nonparam`.
//!
//! **Models.** spm1d fits the design matrix (intercept, then one indicator column
//! per level after the first, per term) by least squares and takes each term's
//! sums of squares sequentially from the QR decomposition. With these designs the
//! decomposition has closed forms, used here:
//!
//! * `anova1` (k ≥ 2 groups, any sizes): `SS_A = Σ_g n_g (ȳ_g − ȳ)²`, the error
//!   `SS_E = Σ (y − ȳ_g)²`, `F = (SS_A/(k − 1)) / (SS_E/(N − k))`; the residuals
//!   `y − ȳ_g` give the smoothness.
//! * `anova1rm` (k ≥ 2 conditions, each leg measured once in every condition):
//!   terms intercept, A (condition), S (leg), S×A. With one observation per leg and
//!   condition the S×A term is the error: `SS_A = n Σ_c (ȳ_c − ȳ)²`,
//!   `SS_SA = Σ (y − ȳ_c − ȳ_s + ȳ)²`, `F = (SS_A/(k − 1)) / (SS_SA/((k − 1)(n − 1)))`.
//!   spm1d then estimates the smoothness from approximate residuals
//!   (`approx_residuals=C[:3]`): those of the three-column model intercept,
//!   "not the first condition", "not the first leg" (the contrast rows of the
//!   intercept, A and S terms applied to the design), reproduced here — so the
//!   FWHM, unlike F, depends on which condition and leg come first, as in spm1d.
//!
//! Resels and inference as for SPM{t}: `(1, (Q − 1)/FWHM)`; F is tested one-tailed
//! (F ≥ F*) with the F field's random field theory ([`super::rft_f`]) or by
//! permutations ([`super::anova_perm`]).

use super::clusters::clusters;
use super::rft_field::{FieldCluster, FieldInference, FieldStat};
use super::{anova_perm, model, rft_f, Method, SpmPermutations};
use crate::stats::outcome::{Input, NotComputable};
use crate::stats::pointwise::{Alpha, Curves};

/// The one-way designs of an [`SpmF`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum AnovaDesign {
    /// Groups of independent legs (`anova1`, equal variances).
    OneWay,
    /// Conditions repeated within each leg (`anova1rm`).
    RepeatedMeasures,
}

/// The data of a design, kept for permutation inference: rows (row-major, Q per
/// row) and each row's level; for repeated measures row `c·n + s` is leg s in
/// condition c.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AnovaData {
    pub design: AnovaDesign,
    pub y: Vec<f64>,
    /// Level (group or condition) of each row, 0-based.
    pub labels: Vec<usize>,
    /// Levels.
    pub k: usize,
    /// Legs (repeated measures; 0 for one-way).
    pub subjects: usize,
    pub q: usize,
}

impl AnovaData {
    pub fn rows(&self) -> usize {
        self.labels.len()
    }
}

/// F at every sample and the residuals of `data` whose rows carry `labels`
/// (a permutation of the original labels or rows for permutation inference).
pub(crate) struct FitF {
    pub f: Vec<f64>,
    pub df: [f64; 2],
    pub residuals: Vec<f64>,
}

/// Group (or condition) sums and counts of the rows.
fn level_means(y: &[f64], labels: &[usize], k: usize, q: usize) -> (Vec<f64>, Vec<f64>) {
    let mut sums = vec![0.0; k * q];
    let mut counts = vec![0.0; k];
    for (r, &g) in y.chunks_exact(q).zip(labels) {
        counts[g] += 1.0;
        for (s, v) in sums[g * q..(g + 1) * q].iter_mut().zip(r) {
            *s += v;
        }
    }
    for g in 0..k {
        for s in &mut sums[g * q..(g + 1) * q] {
            *s /= counts[g];
        }
    }
    (sums, counts)
}

fn grand_mean(y: &[f64], q: usize) -> Vec<f64> {
    let n = (y.len() / q) as f64;
    let mut m = vec![0.0; q];
    for r in y.chunks_exact(q) {
        for (a, v) in m.iter_mut().zip(r) {
            *a += v;
        }
    }
    m.iter_mut().for_each(|a| *a /= n);
    m
}

/// spm1d's approximate residuals of a repeated-measures design with one observation
/// per leg and condition (`LinearModel.fit(approx_residuals=C[:3])`): the least-
/// squares residuals of the model `X Cᵀ` whose three columns are the intercept, the
/// sum of the condition columns (1 unless the first condition) and the sum of the
/// leg columns (1 unless the first leg).
fn approx_residuals(d: &AnovaData) -> Vec<f64> {
    let (q, n) = (d.q, d.subjects);
    let z = |j: usize| -> [f64; 3] {
        [
            1.0,
            if d.labels[j] == 0 { 0.0 } else { 1.0 },
            if j % n == 0 { 0.0 } else { 1.0 },
        ]
    };
    let mut ztz = nalgebra::Matrix3::<f64>::zeros();
    let mut zty = vec![[0.0; 3]; q];
    for (j, r) in d.y.chunks_exact(q).enumerate() {
        let zj = z(j);
        for a in 0..3 {
            for b in 0..3 {
                ztz[(a, b)] += zj[a] * zj[b];
            }
        }
        for i in 0..q {
            for a in 0..3 {
                zty[i][a] += zj[a] * r[i];
            }
        }
    }
    // Full rank with two or more conditions and legs; the pseudo-inverse as spm1d.
    let inv = ztz
        .pseudo_inverse(1e-12)
        .unwrap_or_else(|_| nalgebra::Matrix3::zeros());
    let beta: Vec<nalgebra::Vector3<f64>> = zty
        .iter()
        .map(|v| inv * nalgebra::Vector3::new(v[0], v[1], v[2]))
        .collect();
    let mut e = Vec::with_capacity(d.y.len());
    for (j, r) in d.y.chunks_exact(q).enumerate() {
        let zj = z(j);
        e.extend(
            (0..q).map(|i| r[i] - (zj[0] * beta[i][0] + zj[1] * beta[i][1] + zj[2] * beta[i][2])),
        );
    }
    e
}

/// The F field of the design (closed forms of spm1d's sequential sums of squares).
pub(crate) fn fit(d: &AnovaData) -> FitF {
    let q = d.q;
    let k = d.k;
    let m = grand_mean(&d.y, q);
    let (means, counts) = level_means(&d.y, &d.labels, k, q);
    let mut ss_a = vec![0.0; q];
    for g in 0..k {
        for i in 0..q {
            let dlt = means[g * q + i] - m[i];
            ss_a[i] += counts[g] * dlt * dlt;
        }
    }
    let column_ss = |e: &[f64]| {
        let mut ss = vec![0.0; q];
        for r in e.chunks_exact(q) {
            for (a, v) in ss.iter_mut().zip(r) {
                *a += v * v;
            }
        }
        ss
    };
    let (ss_e, df_e, residuals) = match d.design {
        AnovaDesign::OneWay => {
            let mut residuals = Vec::with_capacity(d.y.len());
            for (r, &g) in d.y.chunks_exact(q).zip(&d.labels) {
                residuals.extend(
                    r.iter()
                        .zip(&means[g * q..(g + 1) * q])
                        .map(|(v, mg)| v - mg),
                );
            }
            (column_ss(&residuals), (d.rows() - k) as f64, residuals)
        }
        AnovaDesign::RepeatedMeasures => {
            let n = d.subjects;
            let mut subj = vec![0.0; n * q];
            for (j, r) in d.y.chunks_exact(q).enumerate() {
                let s = j % n;
                for (a, v) in subj[s * q..(s + 1) * q].iter_mut().zip(r) {
                    *a += v / k as f64;
                }
            }
            // The error term S×A: y − ȳ_c − ȳ_s + ȳ.
            let mut ss_sa = vec![0.0; q];
            for (j, (r, &g)) in d.y.chunks_exact(q).zip(&d.labels).enumerate() {
                let s = j % n;
                for i in 0..q {
                    let e = r[i] - means[g * q + i] - subj[s * q + i] + m[i];
                    ss_sa[i] += e * e;
                }
            }
            (ss_sa, ((k - 1) * (n - 1)) as f64, approx_residuals(d))
        }
    };
    let df_a = (k - 1) as f64;
    let f = (0..q)
        .map(|i| (ss_a[i] / df_a) / (ss_e[i] / df_e))
        .collect();
    FitF {
        f,
        df: [df_a, df_e],
        residuals,
    }
}

/// An SPM{F} of a one-way design: F at every sample, its degrees of freedom, the
/// smoothness and resels, ready for inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmF {
    f: Vec<f64>,
    df: [f64; 2],
    fwhm: f64,
    resels: [f64; 2],
    residuals: Vec<f64>,
    data: AnovaData,
}

/// Checks that `curves` (a design's levels or cells, `what` naming them in the error)
/// share one grid of at least two samples; returns Q.
pub(super) fn check_grid<'a>(
    curves: impl IntoIterator<Item = &'a Curves>,
    what: &'static str,
) -> Result<usize, NotComputable> {
    let mut curves = curves.into_iter().peekable();
    let q = curves.peek().map_or(0, |c| c.samples());
    for c in curves {
        if c.samples() != q {
            return Err(NotComputable::SizeMismatch {
                what,
                a: q,
                b: c.samples(),
            });
        }
    }
    if q < 2 {
        return Err(NotComputable::TooFew {
            what: Input::Values,
            n: q,
            min: 2,
        });
    }
    Ok(q)
}

impl SpmF {
    /// One-way ANOVA of `groups` (k ≥ 2 groups of independent curves, sizes may
    /// differ; N − k ≥ 1): spm1d's `anova1(Y, A, equal_var=True)`.
    pub fn anova1(groups: &[Curves]) -> Result<Self, NotComputable> {
        if groups.len() < 2 {
            return Err(NotComputable::TooFew {
                what: Input::BothGroups,
                n: groups.len(),
                min: 2,
            });
        }
        let q = check_grid(groups, "samples per curve of the levels")?;
        let mut y = Vec::new();
        let mut labels = Vec::new();
        for (g, c) in groups.iter().enumerate() {
            if c.legs() == 0 {
                return Err(NotComputable::TooFew {
                    what: Input::Values,
                    n: 0,
                    min: 1,
                });
            }
            y.extend_from_slice(c.data());
            labels.extend(std::iter::repeat_n(g, c.legs()));
        }
        if labels.len() <= groups.len() {
            return Err(NotComputable::TooFew {
                what: Input::BothGroups,
                n: labels.len(),
                min: groups.len() + 1,
            });
        }
        let data = AnovaData {
            design: AnovaDesign::OneWay,
            y,
            labels,
            k: groups.len(),
            subjects: 0,
            q,
        };
        Self::build(data)
    }

    /// One-way repeated-measures ANOVA: `conditions[c]` holds the curves of the
    /// same n ≥ 2 legs in condition c, leg i in row i of each (k ≥ 2): spm1d's
    /// `anova1rm(Y, A, SUBJ)`.
    pub fn anova1rm(conditions: &[Curves]) -> Result<Self, NotComputable> {
        if conditions.len() < 2 {
            return Err(NotComputable::TooFew {
                what: Input::Values,
                n: conditions.len(),
                min: 2,
            });
        }
        let q = check_grid(conditions, "samples per curve of the levels")?;
        let n = conditions[0].legs();
        for c in conditions {
            if c.legs() != n {
                return Err(NotComputable::SizeMismatch {
                    what: "legs per condition (each leg once in every condition)",
                    a: n,
                    b: c.legs(),
                });
            }
        }
        if n < 2 {
            return Err(NotComputable::TooFew {
                what: Input::Values,
                n,
                min: 2,
            });
        }
        let mut y = Vec::with_capacity(n * q * conditions.len());
        let mut labels = Vec::new();
        for (g, c) in conditions.iter().enumerate() {
            y.extend_from_slice(c.data());
            labels.extend(std::iter::repeat_n(g, n));
        }
        let data = AnovaData {
            design: AnovaDesign::RepeatedMeasures,
            y,
            labels,
            k: conditions.len(),
            subjects: n,
            q,
        };
        Self::build(data)
    }

    fn build(data: AnovaData) -> Result<Self, NotComputable> {
        let q = data.q;
        let fit = fit(&data);
        let rows = data.rows();
        let ss = {
            let mut ss = vec![0.0; q];
            for r in fit.residuals.chunks_exact(q) {
                for (a, v) in ss.iter_mut().zip(r) {
                    *a += v * v;
                }
            }
            ss
        };
        if let Some(sample) = ss.iter().position(|s| *s == 0.0) {
            return Err(NotComputable::ZeroVarianceAt {
                what: Input::Values,
                sample,
            });
        }
        // 0/0: neither the effect nor the error varies at that sample (e.g. every
        // leg's curves identical in every condition there).
        if let Some(sample) = fit.f.iter().position(|f| f.is_nan()) {
            return Err(NotComputable::ZeroVarianceAt {
                what: Input::Values,
                sample,
            });
        }
        if let Some(i) = fit.f.iter().position(|f| !f.is_finite()) {
            return Err(NotComputable::NonFinite {
                what: Input::Values,
                index: i,
                value: fit.f[i],
            });
        }
        let fwhm = model::fwhm(&fit.residuals, rows, q);
        if fwhm.is_nan() || fwhm <= 0.0 || fit.df[1] <= 0.0 {
            return Err(NotComputable::Numerical {
                detail: "degrees of freedom or smoothness",
            });
        }
        Ok(Self {
            f: fit.f,
            df: fit.df,
            fwhm,
            resels: [1.0, (q - 1) as f64 / fwhm],
            residuals: fit.residuals,
            data,
        })
    }

    /// The design.
    pub fn design(&self) -> AnovaDesign {
        self.data.design
    }
    /// F at every sample.
    pub fn f(&self) -> &[f64] {
        &self.f
    }
    /// `[effect df, error df]`.
    pub fn df(&self) -> [f64; 2] {
        self.df
    }
    /// Smoothness (FWHM, samples).
    pub fn fwhm(&self) -> f64 {
        self.fwhm
    }
    /// Resel counts.
    pub fn resels(&self) -> [f64; 2] {
        self.resels
    }
    /// The residuals the smoothness is estimated from (row-major, Q per row; rows in
    /// the order the levels were given).
    pub fn residuals(&self) -> &[f64] {
        &self.residuals
    }
    /// Samples per curve.
    pub fn samples(&self) -> usize {
        self.data.q
    }

    /// Random field theory inference at `alpha`: F* where the F field's expected
    /// Euler characteristic (with spm1d's Bonferroni comparison) gives probability
    /// α, the clusters above it and their cluster-level p.
    pub fn rft(&self, alpha: Alpha) -> Result<FieldInference, NotComputable> {
        rft_inference(
            FieldStat::F,
            &self.f,
            self.df,
            self.fwhm,
            self.resels,
            alpha,
        )
    }

    /// Permutation inference at `alpha` (`anova_perm.rs`): every permutation
    /// when there are at most [`super::EXHAUSTIVE_LIMIT`], else `plan`'s seeded
    /// Monte-Carlo.
    pub fn permutation(
        &self,
        alpha: Alpha,
        plan: SpmPermutations,
    ) -> Result<FieldInference, NotComputable> {
        let (threshold, clusters, ran) = anova_perm::infer(&self.data, &self.f, alpha, plan)?;
        Ok(FieldInference {
            stat: FieldStat::F,
            z: self.f.clone(),
            df: self.df,
            fwhm: self.fwhm,
            resels: self.resels,
            alpha,
            method: Method::Permutation,
            permutations: Some(ran.permutations),
            exhaustive: Some(ran.exhaustive),
            seed: ran.seed,
            threshold,
            clusters,
        })
    }
}

/// RFT inference of a one-tailed F or T² field.
pub(crate) fn rft_inference(
    stat: FieldStat,
    z: &[f64],
    df: [f64; 2],
    fwhm: f64,
    resels: [f64; 2],
    alpha: Alpha,
) -> Result<FieldInference, NotComputable> {
    let q = z.len();
    let threshold = rft_f::threshold(stat, alpha.value(), df, resels, q)?;
    let mut out = Vec::new();
    for raw in clusters(z, threshold, false) {
        let extent_resels = raw.extent() / fwhm;
        let p = rft_f::rft_p(stat, 1, extent_resels, raw.height(), df, resels, q)?;
        out.push(FieldCluster::new(&raw, q, p));
    }
    Ok(FieldInference {
        stat,
        z: z.to_vec(),
        df,
        fwhm,
        resels,
        alpha,
        method: Method::Rft,
        permutations: None,
        exhaustive: None,
        seed: None,
        threshold,
        clusters: out,
    })
}

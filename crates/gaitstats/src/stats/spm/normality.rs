//! Normality of a design's residuals over the gait cycle: spm1d 0.4.55's
//! `spm1d.stats.normality.k2` — D'Agostino–Pearson K² at every sample, inferred as
//! a χ² field with 2 degrees of freedom by random field theory — so a user knows
//! where the parametric SPM's assumption fails and the permutation test is the one
//! to read.
//!
//! **Statistic.** At each sample, from the residuals' sample skewness and kurtosis,
//! K² = Z(g1)² + Z(g2)², the sum of the squared transformed skewness (D'Agostino
//! 1970) and kurtosis (Anscombe & Glynn 1983) as D'Agostino, Belanger & D'Agostino
//! (1990, *The American Statistician* 44:316–321) combine them — spm1d's
//! `k2_single_node`, term by term (its sums over the sorted values). Under normality
//! K² ~ χ²(2). One difference: where the kurtosis transform's cube root has a
//! negative argument (tiny samples with extreme kurtosis) spm1d's Python power
//! returns a complex number; this takes the real cube root, as scipy's
//! `kurtosistest` does.
//!
//! **Inference.** spm1d's `normality.residuals`: df = (1, 2), the smoothness of the
//! residuals (`estimate_fwhm`), resels `(1, (Q − 1)/FWHM)`, and `SPM_X2.inference`:
//! one-tailed, the χ² field's EC densities (`rft1d.prob.ec_density_X2`) with the
//! Bonferroni comparison, clusters interpolated to the threshold. A cluster is a
//! stretch of the cycle where the residuals are significantly non-normal. At least
//! 8 residual curves are needed (spm1d's rule).
//!
//! **Residuals.** The model's, as spm1d's wrappers take them: one-sample `y − ȳ`,
//! paired the differences' `d − d̄`, two-sample each group's `y − ȳ_g`, regression
//! `y − (a + b x)`, `anova1` `y − ȳ_g`, `anova1rm` spm1d's approximate residuals
//! (`_force_approx0D=True`), an ANCOVA its GLM residuals.

use super::ancova::SpmAncova;
use super::anova::{rft_inference, SpmF};
use super::rft_field::{FieldInference, FieldStat};
use super::{model, SpmT};
use crate::stats::outcome::{Input, NotComputable};
use crate::stats::pointwise::Alpha;

/// The fewest residual curves spm1d tests for normality.
pub const NORMALITY_MIN_CURVES: usize = 8;

/// The K² field of a design's residuals, ready for inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmK2 {
    z: Vec<f64>,
    fwhm: f64,
    resels: [f64; 2],
    rows: usize,
}

/// D'Agostino–Pearson K² of one sample (spm1d's `k2_single_node`).
pub fn k2(x: &[f64]) -> f64 {
    let mut x = x.to_vec();
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    let (mut s1, mut s2, mut s3, mut s4) = (0.0, 0.0, 0.0, 0.0);
    for v in &x {
        s1 += v;
        s2 += v * v;
        s3 += v * v * v;
        s4 += v * v * v * v;
    }
    let ss = s2 - s1 * s1 / n;
    let v = ss / (n - 1.0);
    let k3 = ((n * s3) - (3.0 * s1 * s2) + ((2.0 * s1.powi(3)) / n)) / ((n - 1.0) * (n - 2.0));
    let g1 = k3 / v.powf(1.5);
    let k4 = ((n + 1.0)
        * ((n * s4) - (4.0 * s1 * s3) + (6.0 * (s1 * s1) * (s2 / n))
            - ((3.0 * s1.powi(4)) / (n * n)))
        / ((n - 1.0) * (n - 2.0) * (n - 3.0)))
        - ((3.0 * ss * ss) / ((n - 2.0) * (n - 3.0)));
    let g2 = k4 / (v * v);
    let eg1 = ((n - 2.0) * g1) / (n * (n - 1.0)).sqrt();
    // Transformed skewness.
    let a = eg1 * (((n + 1.0) * (n + 3.0)) / (6.0 * (n - 2.0))).sqrt();
    let b = (3.0 * ((n * n) + (27.0 * n) - 70.0) * ((n + 1.0) * (n + 3.0)))
        / ((n - 2.0) * (n + 5.0) * (n + 7.0) * (n + 9.0));
    let c = (2.0 * (b - 1.0)).sqrt() - 1.0;
    let d = c.sqrt();
    let e = 1.0 / d.ln().sqrt();
    let f = a / (2.0 / (c - 1.0)).sqrt();
    let zg1 = e * (f + (f * f + 1.0).sqrt()).ln();
    // Transformed kurtosis.
    let g = (24.0 * n * (n - 2.0) * (n - 3.0)) / ((n + 1.0).powi(2) * (n + 3.0) * (n + 5.0));
    let h = ((n - 2.0) * (n - 3.0) * g2) / ((n + 1.0) * (n - 1.0) * g.sqrt());
    let j = ((6.0 * (n * n - (5.0 * n) + 2.0)) / ((n + 7.0) * (n + 9.0)))
        * ((6.0 * (n + 3.0) * (n + 5.0)) / (n * (n - 2.0) * (n - 3.0))).sqrt();
    let k = 6.0 + ((8.0 / j) * ((2.0 / j) + (1.0 + (4.0 / (j * j))).sqrt()));
    let l = (1.0 - (2.0 / k)) / (1.0 + h * (2.0 / (k - 4.0)).sqrt());
    let zg2 = (1.0 - (2.0 / (9.0 * k)) - l.cbrt()) / (2.0 / (9.0 * k)).sqrt();
    zg1 * zg1 + zg2 * zg2
}

impl SpmK2 {
    /// K² at every sample of `residuals` (row-major, `q` per row; at least
    /// [`NORMALITY_MIN_CURVES`] rows): spm1d's `normality.residuals`.
    pub fn of_residuals(residuals: &[f64], q: usize) -> Result<Self, NotComputable> {
        let rows = residuals.len().checked_div(q).unwrap_or(0);
        if rows < NORMALITY_MIN_CURVES {
            return Err(NotComputable::TooFew {
                what: Input::Values,
                n: rows,
                min: NORMALITY_MIN_CURVES,
            });
        }
        let mut z = Vec::with_capacity(q);
        let mut column = vec![0.0; rows];
        for i in 0..q {
            for (r, c) in column.iter_mut().enumerate() {
                *c = residuals[r * q + i];
            }
            if column.iter().all(|v| *v == column[0]) {
                return Err(NotComputable::ZeroVarianceAt {
                    what: Input::Values,
                    sample: i,
                });
            }
            let v = k2(&column);
            if !v.is_finite() {
                return Err(NotComputable::NonFinite {
                    what: Input::Values,
                    index: i,
                    value: v,
                });
            }
            z.push(v);
        }
        let fwhm = model::fwhm(residuals, rows, q);
        if fwhm.is_nan() || fwhm <= 0.0 {
            return Err(NotComputable::Numerical {
                detail: "smoothness of the residuals",
            });
        }
        Ok(Self {
            z,
            fwhm,
            resels: [1.0, (q - 1) as f64 / fwhm],
            rows,
        })
    }

    /// K² at every sample.
    pub fn k2(&self) -> &[f64] {
        &self.z
    }
    /// spm1d's `(1, 2)`: the χ² field has 2 degrees of freedom.
    pub fn df(&self) -> [f64; 2] {
        [1.0, 2.0]
    }
    /// Smoothness of the residuals (FWHM, samples).
    pub fn fwhm(&self) -> f64 {
        self.fwhm
    }
    /// Resel counts.
    pub fn resels(&self) -> [f64; 2] {
        self.resels
    }
    /// Residual curves tested.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Random field theory inference of the χ² field at `alpha` (spm1d's
    /// `SPM_X2.inference`): K²* and the clusters of non-normal residuals.
    pub fn rft(&self, alpha: Alpha) -> Result<FieldInference, NotComputable> {
        rft_inference(
            FieldStat::X2,
            &self.z,
            self.df(),
            self.fwhm,
            self.resels,
            alpha,
        )
    }
}

impl SpmT {
    /// The normality of this design's residuals over the cycle (spm1d's
    /// `normality.ttest`, `ttest_paired`, `ttest2`, `regress`).
    pub fn normality(&self) -> Result<SpmK2, NotComputable> {
        let q = self.samples();
        let fit = model::fit(&self.data, q)?;
        SpmK2::of_residuals(&fit.residuals, q)
    }
}

impl SpmF {
    /// The normality of this ANOVA's residuals over the cycle (spm1d's
    /// `normality.anova1`, `anova1rm`).
    pub fn normality(&self) -> Result<SpmK2, NotComputable> {
        SpmK2::of_residuals(self.residuals(), self.samples())
    }
}

impl SpmAncova {
    /// The normality of the ANCOVA's GLM residuals over the cycle (with every
    /// covariate dropped, the ANOVA's).
    pub fn normality(&self) -> Result<SpmK2, NotComputable> {
        let q = self.f().len();
        SpmK2::of_residuals(self.residuals(), q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k2_of_a_small_sample_is_spm1ds() {
        // spm1d 0.4.55 `normality.k2.k2_single_node` of these values:
        // 16.954890493389314 (scipy 1.17.1 `normaltest`: 16.95489049338933).
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 20.0, 3.5];
        approx::assert_relative_eq!(k2(&x), 16.954_890_493_389_314, max_relative = 1e-12);
    }

    #[test]
    fn too_few_curves_are_refused() {
        let e = SpmK2::of_residuals(&[0.0; 7 * 3], 3).unwrap_err();
        assert!(e.to_string().contains("at least 8"), "{e}");
    }
}

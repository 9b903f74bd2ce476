//! SPM{F} of an analysis of covariance (ANCOVA) over the gait cycle: the one-way
//! designs of [`SpmF`] with one or more per-leg covariates (walking speed, age) in the
//! general linear model, the factor's F-contrast at every sample, inferred as an F
//! field by random field theory. spm1d 0.4.55 has no ANCOVA (its `glm` takes
//! t-contrasts only); the construction here is the textbook one (Friston et al.
//! 2007, *Statistical Parametric Mapping*, ch. 8; Pataky 2016 for the 1D fields),
//! validated against statsmodels' OLS F-test and spm1d's `rft1d`
//! (`tests/reference/spm_ancova_reference.py`).
//!
//! **Models.** With N rows (curves), k levels and c covariates:
//!
//! * between groups: `y = μ + α_g + Σ_j β_j x_j + ε`. The full design is
//!   `[1, x_1 … x_c, indicators of the levels after the first]`, the reduced one drops
//!   the indicators; `F = ((SSE_r − SSE_f)/(k − 1)) / (SSE_f/(N − k − c))`, the
//!   group effect adjusted for the covariates (statsmodels' type II F for the factor
//!   of `y ~ C(group) + x`), df `[k − 1, N − k − c]`;
//! * repeated conditions: `y = μ_s + α_c + Σ_j β_j x_j + ε` with one mean per leg
//!   (a covariate that varies between a leg's conditions, such as the walking speed
//!   measured in each); the leg means are removed by centring every column within
//!   its leg (Frisch–Waugh–Lovell: the same F and residuals as the design with one
//!   indicator per leg), df `[k − 1, (n − 1)(k − 1) − c]`.
//!
//! Both are fitted at every sample by one Householder QR of the design (nalgebra):
//! with the reduced columns first, the effect sum of squares is the squared norm of
//! the last k − 1 rows of `Qᵀy`, and the residuals `y − QQᵀy` give SSE and the
//! smoothness (FWHM, as [`SpmF`]: spm1d's `estimate_fwhm` of the GLM residuals; for
//! repeated conditions these are the model's residuals, not spm1d's approximate
//! ones). Resels `(1, (Q − 1)/FWHM)`; RFT inference as `anova1`'s.
//!
//! **A covariate that carries no information** is dropped, with a note, before the
//! model is fitted: between groups a covariate with one value for every curve (it is
//! the intercept), within legs one whose value does not change between a leg's
//! conditions (it is the leg's mean). "Equal" is exact equality of the values given.
//! With every covariate dropped the result *is* [`SpmF::anova1`] (or `anova1rm`):
//! the same code, so F, df, FWHM, threshold and clusters are bit-identical. A kept
//! covariate that is a linear combination of the others, or that separates the
//! levels (confounded with the factor, e.g. constant within each group), makes the
//! design rank-deficient: not computable, with the reason.

use nalgebra::DMatrix;

use super::anova::{rft_inference, SpmF};
use super::rft_field::{FieldInference, FieldStat};
use super::{model, AnovaDesign};
use crate::stats::outcome::{Input, NotComputable};
use crate::stats::pointwise::{Alpha, Curves};

/// One per-leg covariate: its name (for notes) and one value per curve, in the
/// order of the curves the design is given (group after group, or condition after
/// condition for repeated measures: value `c·n + s` for leg s in condition c).
#[derive(Debug, Clone, PartialEq)]
pub struct Covariate {
    /// The covariate's name (e.g. `walking_speed`).
    pub name: String,
    /// One value per curve.
    pub values: Vec<f64>,
}

/// A covariate left out of the model, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DroppedCovariate {
    /// The covariate's name.
    pub name: String,
    /// Why it carries no information in this design.
    pub reason: String,
}

/// The fitted ANCOVA field (or the plain ANOVA when every covariate was dropped).
#[derive(Debug, Clone, PartialEq)]
enum Fitted {
    Anova(SpmF),
    Glm {
        f: Vec<f64>,
        df: [f64; 2],
        fwhm: f64,
        resels: [f64; 2],
        residuals: Vec<f64>,
        rows: usize,
    },
}

/// An SPM{F} of a one-way design with covariates: the factor's F-contrast adjusted
/// for the covariates at every sample, its degrees of freedom, the smoothness of the
/// GLM residuals and the resels, ready for random field theory inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmAncova {
    design: AnovaDesign,
    fitted: Fitted,
    covariates: Vec<String>,
    dropped: Vec<DroppedCovariate>,
}

fn check_covariates(covariates: &[Covariate], rows: usize) -> Result<(), NotComputable> {
    for c in covariates {
        if c.values.len() != rows {
            return Err(NotComputable::SizeMismatch {
                what: "curves and covariate values",
                a: rows,
                b: c.values.len(),
            });
        }
        if let Some(index) = c.values.iter().position(|v| !v.is_finite()) {
            return Err(NotComputable::NonFinite {
                what: Input::X,
                index,
                value: c.values[index],
            });
        }
    }
    Ok(())
}

impl SpmAncova {
    /// One-way ANCOVA between `groups` (k ≥ 2 groups of independent curves) with
    /// `covariates` (one value per curve, group after group). Without covariates,
    /// or with every covariate dropped, exactly [`SpmF::anova1`].
    pub fn anova1(groups: &[Curves], covariates: &[Covariate]) -> Result<Self, NotComputable> {
        let rows: usize = groups.iter().map(Curves::legs).sum();
        check_covariates(covariates, rows)?;
        let (kept, dropped) = split(covariates, |c| {
            c.values
                .iter()
                .all(|v| *v == c.values[0])
                .then(|| {
                    format!(
                        "`{}` has one value ({}) for every curve: it is the model's intercept and adjusts nothing",
                        c.name, c.values[0]
                    )
                })
        });
        let names = kept.iter().map(|c| c.name.clone()).collect();
        if kept.is_empty() {
            return Ok(Self {
                design: AnovaDesign::OneWay,
                fitted: Fitted::Anova(SpmF::anova1(groups)?),
                covariates: names,
                dropped,
            });
        }
        // The checks of anova1 (sizes, grid), then the GLM.
        let plain = SpmF::anova1(groups);
        if let Err(e @ (NotComputable::TooFew { .. } | NotComputable::SizeMismatch { .. })) = plain
        {
            return Err(e);
        }
        let q = groups[0].samples();
        let k = groups.len();
        let mut y = Vec::with_capacity(rows * q);
        let mut labels = Vec::with_capacity(rows);
        for (g, c) in groups.iter().enumerate() {
            y.extend_from_slice(c.data());
            labels.extend(std::iter::repeat_n(g, c.legs()));
        }
        let p0 = 1 + kept.len();
        let mut x = DMatrix::<f64>::zeros(rows, p0 + k - 1);
        for r in 0..rows {
            x[(r, 0)] = 1.0;
        }
        for (j, c) in kept.iter().enumerate() {
            let mean = c.values.iter().sum::<f64>() / rows as f64;
            for r in 0..rows {
                x[(r, 1 + j)] = c.values[r] - mean;
            }
        }
        for (r, &g) in labels.iter().enumerate() {
            if g > 0 {
                x[(r, p0 + g - 1)] = 1.0;
            }
        }
        let df = [(k - 1) as f64, (rows - k - kept.len()) as f64];
        let fitted = glm(&y, q, x, p0, df, &kept, "the groups")?;
        Ok(Self {
            design: AnovaDesign::OneWay,
            fitted,
            covariates: names,
            dropped,
        })
    }

    /// One-way repeated-measures ANCOVA: `conditions[c]` holds the curves of the
    /// same n ≥ 2 legs in condition c (leg i in row i of each), `covariates` one value
    /// per curve (condition after condition). Without covariates, or with every
    /// covariate dropped, exactly [`SpmF::anova1rm`].
    pub fn anova1rm(
        conditions: &[Curves],
        covariates: &[Covariate],
    ) -> Result<Self, NotComputable> {
        let plain = SpmF::anova1rm(conditions);
        let n = conditions.first().map_or(0, Curves::legs);
        let k = conditions.len();
        let rows = n * k;
        if let Err(e @ (NotComputable::TooFew { .. } | NotComputable::SizeMismatch { .. })) = &plain
        {
            return Err(e.clone());
        }
        check_covariates(covariates, rows)?;
        let (kept, dropped) = split(covariates, |c| {
            (0..n)
                .all(|s| (1..k).all(|cc| c.values[cc * n + s] == c.values[s]))
                .then(|| {
                    format!(
                        "`{}` has the same value in every condition of each leg: the leg's own mean absorbs it and it adjusts nothing",
                        c.name
                    )
                })
        });
        let names = kept.iter().map(|c| c.name.clone()).collect();
        if kept.is_empty() {
            return Ok(Self {
                design: AnovaDesign::RepeatedMeasures,
                fitted: Fitted::Anova(plain?),
                covariates: names,
                dropped,
            });
        }
        let q = conditions[0].samples();
        let mut y = Vec::with_capacity(rows * q);
        for c in conditions {
            y.extend_from_slice(c.data());
        }
        // Centre within each leg (its k rows c·n + s).
        let centre = |v: &mut [f64], width: usize| {
            for s in 0..n {
                for i in 0..width {
                    let m = (0..k).map(|c| v[(c * n + s) * width + i]).sum::<f64>() / k as f64;
                    for c in 0..k {
                        v[(c * n + s) * width + i] -= m;
                    }
                }
            }
        };
        let mut yc = y.clone();
        centre(&mut yc, q);
        let p0 = kept.len();
        let p = p0 + k - 1;
        let mut cols = vec![0.0; rows * p];
        for (j, c) in kept.iter().enumerate() {
            for r in 0..rows {
                cols[r * p + j] = c.values[r];
            }
        }
        for r in 0..rows {
            let c = r / n;
            if c > 0 {
                cols[r * p + p0 + c - 1] = 1.0;
            }
        }
        centre(&mut cols, p);
        let x = DMatrix::from_row_slice(rows, p, &cols);
        let df2 = ((n - 1) * (k - 1)) as f64 - p0 as f64;
        let fitted = glm(
            &yc,
            q,
            x,
            p0,
            [(k - 1) as f64, df2],
            &kept,
            "the conditions",
        )?;
        Ok(Self {
            design: AnovaDesign::RepeatedMeasures,
            fitted,
            covariates: names,
            dropped,
        })
    }

    /// Between groups or repeated conditions.
    pub fn design(&self) -> AnovaDesign {
        self.design
    }
    /// The covariates in the model (those not dropped), in the order given.
    pub fn covariates(&self) -> &[String] {
        &self.covariates
    }
    /// The covariates left out, with the reason.
    pub fn dropped(&self) -> &[DroppedCovariate] {
        &self.dropped
    }
    /// The plain ANOVA this is, when every covariate was dropped.
    pub fn as_anova(&self) -> Option<&SpmF> {
        match &self.fitted {
            Fitted::Anova(s) => Some(s),
            Fitted::Glm { .. } => None,
        }
    }
    /// F of the factor (adjusted for the covariates) at every sample.
    pub fn f(&self) -> &[f64] {
        match &self.fitted {
            Fitted::Anova(s) => s.f(),
            Fitted::Glm { f, .. } => f,
        }
    }
    /// `[effect df, error df]`.
    pub fn df(&self) -> [f64; 2] {
        match &self.fitted {
            Fitted::Anova(s) => s.df(),
            Fitted::Glm { df, .. } => *df,
        }
    }
    /// Smoothness of the residuals (FWHM, samples).
    pub fn fwhm(&self) -> f64 {
        match &self.fitted {
            Fitted::Anova(s) => s.fwhm(),
            Fitted::Glm { fwhm, .. } => *fwhm,
        }
    }
    /// Resel counts.
    pub fn resels(&self) -> [f64; 2] {
        match &self.fitted {
            Fitted::Anova(s) => s.resels(),
            Fitted::Glm { resels, .. } => *resels,
        }
    }
    /// The model's residuals (row-major, Q per row; rows in the order given).
    pub fn residuals(&self) -> &[f64] {
        match &self.fitted {
            Fitted::Anova(s) => s.residuals(),
            Fitted::Glm { residuals, .. } => residuals,
        }
    }
    /// Rows (curves) of the model.
    pub fn rows(&self) -> usize {
        match &self.fitted {
            Fitted::Anova(s) => s.residuals().len() / s.samples(),
            Fitted::Glm { rows, .. } => *rows,
        }
    }

    /// Random field theory inference of the F field at `alpha` (as
    /// [`SpmF::rft`]; with every covariate dropped, that very call).
    pub fn rft(&self, alpha: Alpha) -> Result<FieldInference, NotComputable> {
        match &self.fitted {
            Fitted::Anova(s) => s.rft(alpha),
            Fitted::Glm {
                f,
                df,
                fwhm,
                resels,
                ..
            } => rft_inference(FieldStat::F, f, *df, *fwhm, *resels, alpha),
        }
    }
}

/// The covariates kept and those `drop` gives a reason to leave out.
fn split(
    covariates: &[Covariate],
    drop: impl Fn(&Covariate) -> Option<String>,
) -> (Vec<&Covariate>, Vec<DroppedCovariate>) {
    let mut kept = Vec::new();
    let mut dropped = Vec::new();
    for c in covariates {
        match drop(c) {
            Some(reason) => dropped.push(DroppedCovariate {
                name: c.name.clone(),
                reason,
            }),
            None => kept.push(c),
        }
    }
    (kept, dropped)
}

/// Relative size of a QR pivot below which its column is a combination of the
/// columns before it.
const RANK_TOL: f64 = 1e-10;

/// Fits `y` (rows × q, row-major) on the design `x` whose first `p0` columns are the
/// reduced model: the F of the remaining columns at every sample, the residuals and
/// their smoothness.
fn glm(
    y: &[f64],
    q: usize,
    x: DMatrix<f64>,
    p0: usize,
    df: [f64; 2],
    covariates: &[&Covariate],
    factor: &str,
) -> Result<Fitted, NotComputable> {
    let rows = x.nrows();
    let p = x.ncols();
    if df[1] < 1.0 {
        return Err(NotComputable::TooFew {
            what: Input::Values,
            n: rows,
            min: rows + (1.0 - df[1]) as usize,
        });
    }
    let norms: Vec<f64> = (0..p).map(|j| x.column(j).norm()).collect();
    let qr = x.qr();
    let r = qr.r();
    for j in 0..p {
        if r[(j, j)].abs() <= RANK_TOL * norms[j].max(f64::MIN_POSITIVE) {
            let (first_cov, cov_end) = (p0 - covariates.len(), p0);
            return Err(if (first_cov..cov_end).contains(&j) {
                NotComputable::Collinear {
                    detail: format!(
                        "the covariate `{}` is a linear combination of the intercept and the covariates before it",
                        covariates[j - first_cov].name
                    ),
                }
            } else {
                NotComputable::Collinear {
                    detail: format!(
                        "the covariates ({}) separate {factor}: the factor is confounded with them and its effect cannot be adjusted",
                        covariates
                            .iter()
                            .map(|c| c.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                }
            });
        }
    }
    let qm = qr.q();
    let ym = DMatrix::from_row_slice(rows, q, y);
    let b = qm.transpose() * &ym;
    let e = &ym - &qm * &b;
    let mut residuals = Vec::with_capacity(rows * q);
    for row in 0..rows {
        residuals.extend((0..q).map(|i| e[(row, i)]));
    }
    let mut f = Vec::with_capacity(q);
    for i in 0..q {
        let ss_eff: f64 = (p0..p).map(|j| b[(j, i)] * b[(j, i)]).sum();
        let sse: f64 = e.column(i).iter().map(|v| v * v).sum();
        if sse == 0.0 {
            return Err(NotComputable::ZeroVarianceAt {
                what: Input::Values,
                sample: i,
            });
        }
        f.push((ss_eff / df[0]) / (sse / df[1]));
    }
    if let Some(i) = f.iter().position(|v| !v.is_finite()) {
        return Err(NotComputable::NonFinite {
            what: Input::Values,
            index: i,
            value: f[i],
        });
    }
    let fwhm = model::fwhm(&residuals, rows, q);
    if fwhm.is_nan() || fwhm <= 0.0 {
        return Err(NotComputable::Numerical {
            detail: "smoothness of the ANCOVA residuals",
        });
    }
    Ok(Fitted::Glm {
        f,
        df,
        fwhm,
        resels: [1.0, (q - 1) as f64 / fwhm],
        residuals,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curves(rows: Vec<Vec<f64>>) -> Curves {
        let q = rows[0].len();
        Curves::new(rows, q).unwrap()
    }

    fn groups() -> Vec<Curves> {
        let curve = |g: f64, l: f64| -> Vec<f64> {
            (0..11)
                .map(|i| {
                    let x = i as f64 / 10.0;
                    (3.0 * x + l).sin() + g * x + 0.3 * l * x * x
                })
                .collect()
        };
        vec![
            curves((0..5).map(|l| curve(0.0, l as f64 * 0.7)).collect()),
            curves((0..6).map(|l| curve(0.5, l as f64 * 0.6 + 0.2)).collect()),
            curves((0..4).map(|l| curve(1.0, l as f64 * 0.9 + 0.1)).collect()),
        ]
    }

    #[test]
    fn a_constant_covariate_is_dropped_and_gives_anova1_bit_for_bit() {
        let g = groups();
        let c = Covariate {
            name: "walking_speed".into(),
            values: vec![1.1; 15],
        };
        let a = SpmAncova::anova1(&g, &[c]).unwrap();
        let plain = SpmF::anova1(&g).unwrap();
        assert_eq!(a.f(), plain.f());
        assert_eq!(a.df(), plain.df());
        assert_eq!(a.fwhm().to_bits(), plain.fwhm().to_bits());
        assert_eq!(a.dropped().len(), 1);
        assert!(a.covariates().is_empty());
        let alpha = Alpha::default();
        assert_eq!(a.rft(alpha).unwrap(), plain.rft(alpha).unwrap());
    }

    #[test]
    fn an_informative_covariate_costs_one_error_df() {
        // A covariate that varies between curves stays in the model: the error df
        // are N − k − 1 = 15 − 3 − 1 (values against statsmodels: the reference test).
        let g = groups();
        let c = Covariate {
            name: "x".into(),
            values: (0..15).map(|i| (i as f64 * 1.3).cos()).collect(),
        };
        let a = SpmAncova::anova1(&g, &[c]).unwrap();
        assert_eq!(a.df(), [2.0, 11.0]);
        assert!(a.f().iter().all(|f| f.is_finite() && *f >= 0.0));
    }

    #[test]
    fn a_covariate_constant_within_groups_is_confounded() {
        let g = groups();
        let mut v = vec![1.0; 5];
        v.extend(vec![2.0; 6]);
        v.extend(vec![3.0; 4]);
        let c = Covariate {
            name: "age_years".into(),
            values: v,
        };
        // Three levels: a linear covariate of the level leaves one effect column
        // after it, but the design is rank-deficient (the indicators span it).
        let e = SpmAncova::anova1(&g, &[c]).unwrap_err();
        assert!(e.to_string().contains("confounded"), "{e}");
    }

    #[test]
    fn a_leg_constant_covariate_is_dropped_within_legs() {
        let g = groups();
        // Different curves per condition: shift the second.
        let second: Vec<Vec<f64>> = g[0]
            .data()
            .chunks_exact(11)
            .enumerate()
            .map(|(s, r)| {
                r.iter()
                    .enumerate()
                    .map(|(i, v)| v + 0.1 * (i as f64 + s as f64).sin())
                    .collect()
            })
            .collect();
        let conds = vec![g[0].clone(), curves(second)];
        let speed = Covariate {
            name: "age_years".into(),
            values: [1.0, 2.0, 3.0, 4.0, 5.0, 1.0, 2.0, 3.0, 4.0, 5.0].to_vec(),
        };
        let a = SpmAncova::anova1rm(&conds, &[speed]).unwrap();
        assert_eq!(a.f(), SpmF::anova1rm(&conds).unwrap().f());
        assert_eq!(a.dropped().len(), 1);
        let varying = Covariate {
            name: "walking_speed".into(),
            values: [1.0, 1.2, 0.9, 1.1, 1.0, 1.1, 1.0, 1.0, 1.3, 0.8].to_vec(),
        };
        let a = SpmAncova::anova1rm(&conds, &[varying]).unwrap();
        assert_eq!(a.df(), [1.0, 3.0]);
    }
}

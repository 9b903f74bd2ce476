//! The SPM{t} of each design as spm1d 0.4's general linear model computes it
//! (`spm1d.stats.glm`): parameters by least squares, residuals, the variance
//! `σ² = Σe²/df`, `t = c'β / sqrt(σ² c'(X'X)⁻¹c + ε)`, the smoothness estimated from
//! the residuals' gradients and the resel counts; for unequal variances the
//! degrees of freedom from the ReML estimate of the two group variances
//! (`_reml.estimate_df_T`, after SPM8's `spm_reml.m`).
//!
//! The designs have closed forms, used here instead of a pseudo-inverse:
//! two-sample `X = [1_a 1_b]`, `c = (1, −1)`: `c'β = m_a − m_b`,
//! `c'(X'X)⁻¹c = 1/n_a + 1/n_b`; one-sample `X = 1`: `c'β` = the mean,
//! `c'(X'X)⁻¹c = 1/n`; regression `X = [x 1]`, `c = (1, 0)`: the slope
//! `S_xy/S_xx`, `c'(X'X)⁻¹c = 1/S_xx`.

use std::f64::consts::LN_2;

use super::super::outcome::{Input, NotComputable};
use super::super::pointwise::Curves;

const EPS: f64 = f64::EPSILON;

/// The data of a design, kept for permutation inference.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Data {
    /// Rows of group a then group b (`n_a + n_b` rows × Q).
    TwoSample { y: Vec<f64>, n_a: usize, n_b: usize },
    /// Rows minus the reference curve (one-sample) or differences a − b (paired).
    OneSample { y: Vec<f64>, n: usize },
    /// Curves and the scalar per curve.
    Regression { y: Vec<f64>, x: Vec<f64> },
}

/// What [`fit`] returns: t, the error df, residuals.
pub(crate) struct Fit {
    pub t: Vec<f64>,
    pub df: f64,
    pub residuals: Vec<f64>,
    pub rows: usize,
}

/// Column-wise mean of `rows` rows of `y` (row-major, `q` per row).
fn column_means(y: &[f64], rows: usize, q: usize) -> Vec<f64> {
    let mut m = vec![0.0; q];
    for r in y.chunks_exact(q) {
        for (a, v) in m.iter_mut().zip(r) {
            *a += v;
        }
    }
    for a in &mut m {
        *a /= rows as f64;
    }
    m
}

/// spm1d's data check: a node where every curve of `what` has the same value.
pub(crate) fn check_variance(
    y: &[f64],
    rows: usize,
    q: usize,
    what: Input,
) -> Result<(), NotComputable> {
    if rows == 0 {
        return Err(NotComputable::TooFew { what, n: 0, min: 2 });
    }
    for i in 0..q {
        let first = y[i];
        if y.iter().skip(i).step_by(q).all(|v| *v == first) {
            return Err(NotComputable::ZeroVarianceAt { what, sample: i });
        }
    }
    Ok(())
}

/// Fits the design; `t`, the error degrees of freedom and the residuals.
pub(crate) fn fit(data: &Data, q: usize) -> Result<Fit, NotComputable> {
    match data {
        Data::TwoSample { y, n_a, n_b } => {
            let (ya, yb) = y.split_at(n_a * q);
            let ma = column_means(ya, *n_a, q);
            let mb = column_means(yb, *n_b, q);
            let mut residuals = Vec::with_capacity(y.len());
            for r in ya.chunks_exact(q) {
                residuals.extend(r.iter().zip(&ma).map(|(v, m)| v - m));
            }
            for r in yb.chunks_exact(q) {
                residuals.extend(r.iter().zip(&mb).map(|(v, m)| v - m));
            }
            let df = (n_a + n_b - 2) as f64;
            let ss = column_ss(&residuals, q);
            let cxxc = 1.0 / *n_a as f64 + 1.0 / *n_b as f64;
            let t = (0..q)
                .map(|i| (ma[i] - mb[i]) / (ss[i] / df * cxxc + EPS).sqrt())
                .collect();
            Ok(Fit {
                t,
                df,
                residuals,
                rows: n_a + n_b,
            })
        }
        Data::OneSample { y, n } => {
            let m = column_means(y, *n, q);
            let mut residuals = Vec::with_capacity(y.len());
            for r in y.chunks_exact(q) {
                residuals.extend(r.iter().zip(&m).map(|(v, mm)| v - mm));
            }
            let df = (*n - 1) as f64;
            let ss = column_ss(&residuals, q);
            let t = (0..q)
                .map(|i| m[i] / (ss[i] / df / *n as f64 + EPS).sqrt())
                .collect();
            Ok(Fit {
                t,
                df,
                residuals,
                rows: *n,
            })
        }
        Data::Regression { y, x } => {
            let n = x.len();
            let xm = x.iter().sum::<f64>() / n as f64;
            let xc: Vec<f64> = x.iter().map(|v| v - xm).collect();
            let sxx: f64 = xc.iter().map(|v| v * v).sum();
            let ym = column_means(y, n, q);
            let mut sxy = vec![0.0; q];
            for (r, xcj) in y.chunks_exact(q).zip(&xc) {
                for i in 0..q {
                    sxy[i] += xcj * (r[i] - ym[i]);
                }
            }
            let slope: Vec<f64> = sxy.iter().map(|s| s / sxx).collect();
            let mut residuals = Vec::with_capacity(y.len());
            for (r, xcj) in y.chunks_exact(q).zip(&xc) {
                residuals.extend((0..q).map(|i| r[i] - ym[i] - slope[i] * xcj));
            }
            let df = (n - 2) as f64;
            let ss = column_ss(&residuals, q);
            let t = (0..q)
                .map(|i| slope[i] / (ss[i] / df / sxx + EPS).sqrt())
                .collect();
            Ok(Fit {
                t,
                df,
                residuals,
                rows: n,
            })
        }
    }
}

/// Σ over rows of `e²`, per node.
fn column_ss(e: &[f64], q: usize) -> Vec<f64> {
    let mut ss = vec![0.0; q];
    for r in e.chunks_exact(q) {
        for (a, v) in ss.iter_mut().zip(r) {
            *a += v * v;
        }
    }
    ss
}

/// Smoothness (FWHM, in nodes) from the residuals, as `rft1d.geom.estimate_fwhm`:
/// the gradient along the field (`numpy.gradient`: central differences inside,
/// one-sided at the ends), `v = Σ (∂e)² / (Σ e² + ε)` per node, resels per node
/// `sqrt(v / (4 ln 2))`, FWHM = 1 / their mean.
pub(crate) fn fwhm(residuals: &[f64], rows: usize, q: usize) -> f64 {
    let ss = column_ss(residuals, q);
    let mut grad2 = vec![0.0; q];
    for r in residuals.chunks_exact(q).take(rows) {
        for i in 0..q {
            let d = if i == 0 {
                r[1] - r[0]
            } else if i == q - 1 {
                r[q - 1] - r[q - 2]
            } else {
                (r[i + 1] - r[i - 1]) / 2.0
            };
            grad2[i] += d * d;
        }
    }
    let mean: f64 = grad2
        .iter()
        .zip(&ss)
        .map(|(g, s)| (g / (s + EPS) / (4.0 * LN_2)).sqrt())
        .sum::<f64>()
        / q as f64;
    1.0 / mean
}

/// Effective degrees of freedom of the two-sample design under unequal variances:
/// spm1d's ReML (`estimate_df_T` with one variance component per group).
///
/// With the design's two indicator columns the ReML quantities have closed forms:
/// for group g of size n_g, `S_g = (J − 2)/Q · Σ_nodes SS_g/(SS_a + SS_b)` (the
/// group's residual sum of squares of the variance-normalised data), the gradient
/// `−½(a_g(n_g − 1) − a_g² S_g) − ε₃₂ h_g` and the curvature
/// `−½ a_g²(n_g − 1) − ε₃₂` with `a_g = 1/h_g + ε₃₂`, `ε₃₂ = e⁻³²` (SPM's
/// hyperprior). Fisher scoring from h = (1, 1) with steps divided by ln(k + 3),
/// stopped when the predicted change of the objective falls below 0.1, exactly as
/// `_reml.reml`; then `df = (Σ (n_g − 1) h_g)² / Σ (n_g − 1) h_g²`.
pub(crate) fn reml_df(residuals: &[f64], n_a: usize, n_b: usize, q: usize) -> f64 {
    let (ea, eb) = residuals.split_at(n_a * q);
    let ssa = column_ss(ea, q);
    let ssb = column_ss(eb, q);
    let j = (n_a + n_b) as f64;
    let mut s = [0.0; 2];
    for i in 0..q {
        let res = ssa[i] + ssb[i];
        s[0] += ssa[i] / res;
        s[1] += ssb[i] / res;
    }
    let s = s.map(|v| (j - 2.0) / q as f64 * v);
    let n = [n_a as f64, n_b as f64];
    let e32 = (-32.0_f64).exp();
    let mut h = [1.0, 1.0];
    for k in 0..128 {
        let mut grad = [0.0; 2];
        let mut step = [0.0; 2];
        for g in 0..2 {
            let a = 1.0 / h[g] + e32;
            grad[g] = -0.5 * (a * (n[g] - 1.0) - a * a * s[g]) - e32 * h[g];
            let curv = -0.5 * a * a * (n[g] - 1.0) - e32;
            step[g] = -grad[g] / curv / ((k + 3) as f64).ln();
        }
        h[0] += step[0];
        h[1] += step[1];
        let change = grad[0] * step[0] + grad[1] * step[1];
        if change < 0.1 {
            break;
        }
    }
    let tr = (n[0] - 1.0) * h[0] + (n[1] - 1.0) * h[1];
    let tr2 = (n[0] - 1.0) * h[0] * h[0] + (n[1] - 1.0) * h[1] * h[1];
    tr * tr / tr2
}

/// Rows of `c` as one row-major vector.
pub(crate) fn rows(c: &Curves) -> Vec<f64> {
    c.data().to_vec()
}

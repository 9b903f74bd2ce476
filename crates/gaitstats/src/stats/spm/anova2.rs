//! SPM{F} of the two-way ANOVAs over the gait cycle, equal to spm1d 0.4.55's
//! `spm1d.stats.anova2(Y, A, B)`, `anova2onerm(Y, A, B, SUBJ)` and
//! `anova2rm(Y, A, B, SUBJ)` (and to their permutation twins in
//! `spm1d.stats.nonparam`, [`super::anova2_perm`]): three F fields each, the main
//! effect of A, the main effect of B and the interaction A×B.
//!
//! **Models.** spm1d fits the design matrix (intercept, then per term one
//! indicator column per level after the first, in the order of its term labels)
//! and takes each term's sums of squares sequentially (type I) from its QR
//! decomposition. Sequential sums depend only on the spans of the nested term
//! sets, which for these designs have closed forms (ȳ_x: the mean of the rows
//! sharing x; a: level of A, b: level of B, s: the leg):
//!
//! * `anova2` (A and B between legs, equal cell sizes n ≥ 2, as spm1d requires):
//!   `SS_A = n·b Σ (ȳ_a − ȳ)²`, `SS_B = n·a Σ (ȳ_b − ȳ)²`,
//!   `SS_AB = n Σ (ȳ_ab − ȳ_a − ȳ_b + ȳ)²`, each over the error
//!   `SS_E = Σ (y − ȳ_ab)²` with `J − ab` df; the residuals `y − ȳ_ab` give the
//!   smoothness.
//! * `anova2onerm` (A between legs, group g of n_g legs, sizes may differ as
//!   spm1d allows; B repeated: each leg once in every level of B; N legs):
//!   `SS_A = b Σ_g n_g (ȳ_g − ȳ)²` over the legs within groups
//!   `SS_S = b Σ_s (ȳ_s − ȳ_g(s))²` (`N − a` df); `SS_B = N Σ (ȳ_b − ȳ)²` and
//!   `SS_AB = Σ_g n_g Σ_b (ȳ_gb − ȳ_g − ȳ_b + ȳ)²` over
//!   `SS_SB = Σ (y − ȳ_s − ȳ_g(s)b + ȳ_g(s))²` (`(N − a)(b − 1)` df).
//! * `anova2rm` (A and B both repeated: each of n legs once in every cell):
//!   A over S×A, B over S×B, A×B over S×A×B, with df `(a − 1)(n − 1)`,
//!   `(b − 1)(n − 1)`, `(a − 1)(b − 1)(n − 1)`.
//!
//! **Smoothness.** With one observation per leg and cell spm1d estimates the
//! FWHM of the repeated designs from approximate residuals
//! (`approx_residuals=C[:5]`): the least-squares residuals of the five-column
//! model intercept, "not A's first level", "not B's first level", "not the first
//! leg" (within its group for `anova2onerm`) and "neither A's nor B's first
//! level" (the contrast rows of the first five terms applied to the design),
//! reproduced here. One FWHM and one pair of resel counts serve the three fields.

use super::anova::{check_grid, rft_inference};
use super::rft_field::{FieldInference, FieldStat};
use super::{anova2_perm, model, SpmPermutations};
use crate::stats::outcome::{Input, NotComputable};
use crate::stats::pointwise::{Alpha, Curves};

/// The two-way designs of an [`SpmF2`] (spm1d's names).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TwoWayDesign {
    /// A and B between legs (`anova2`).
    Anova2,
    /// A between legs, B repeated within each leg (`anova2onerm`).
    Anova2onerm,
    /// A and B repeated within each leg (`anova2rm`).
    Anova2rm,
}

/// The three effects of a two-way ANOVA, in spm1d's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    /// Main effect of factor A.
    A,
    /// Main effect of factor B.
    B,
    /// Interaction A×B.
    AB,
}

impl Effect {
    /// A, B, A×B.
    pub const ALL: [Effect; 3] = [Effect::A, Effect::B, Effect::AB];

    fn index(self) -> usize {
        match self {
            Effect::A => 0,
            Effect::B => 1,
            Effect::AB => 2,
        }
    }
}

/// The rows of a two-way design: curves (row-major, Q per row) and each row's
/// level of A, level of B and leg.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TwoWayData {
    pub design: TwoWayDesign,
    pub y: Vec<f64>,
    pub a: Vec<usize>,
    pub b: Vec<usize>,
    /// Leg of each row (global index; `anova2`: the row itself).
    pub s: Vec<usize>,
    /// Levels of A and B.
    pub na: usize,
    pub nb: usize,
    /// Legs (`anova2onerm`, `anova2rm`).
    pub legs: usize,
    /// Group of each leg (`anova2onerm`).
    pub leg_group: Vec<usize>,
    /// Whether each leg is the first of its group (`anova2onerm`) or the first
    /// leg (`anova2rm`).
    pub leg_first: Vec<bool>,
    pub q: usize,
}

impl TwoWayData {
    pub fn rows(&self) -> usize {
        self.a.len()
    }

    /// Error df of each effect.
    pub fn df(&self) -> [[f64; 2]; 3] {
        let (a, b) = (self.na as f64, self.nb as f64);
        let j = self.rows() as f64;
        match self.design {
            TwoWayDesign::Anova2 => {
                let e = j - a * b;
                [[a - 1.0, e], [b - 1.0, e], [(a - 1.0) * (b - 1.0), e]]
            }
            TwoWayDesign::Anova2onerm => {
                let n = self.legs as f64;
                let sb = (n - a) * (b - 1.0);
                [[a - 1.0, n - a], [b - 1.0, sb], [(a - 1.0) * (b - 1.0), sb]]
            }
            TwoWayDesign::Anova2rm => {
                let n1 = self.legs as f64 - 1.0;
                [
                    [a - 1.0, (a - 1.0) * n1],
                    [b - 1.0, (b - 1.0) * n1],
                    [(a - 1.0) * (b - 1.0), (a - 1.0) * (b - 1.0) * n1],
                ]
            }
        }
    }
}

/// Per-sample means of the rows sharing a key (`key(row)` in `0..keys`), the
/// rows read through `order` (row j of the design holds curve `order[j]`).
fn means_by(
    y: &[f64],
    q: usize,
    order: Option<&[usize]>,
    rows: usize,
    keys: usize,
    key: impl Fn(usize) -> usize,
) -> Vec<f64> {
    let mut sums = vec![0.0; keys * q];
    let mut counts = vec![0.0f64; keys];
    for j in 0..rows {
        let src = order.map_or(j, |o| o[j]);
        let k = key(j);
        counts[k] += 1.0;
        for (s, v) in sums[k * q..(k + 1) * q]
            .iter_mut()
            .zip(&y[src * q..(src + 1) * q])
        {
            *s += v;
        }
    }
    for k in 0..keys {
        if counts[k] > 0.0 {
            sums[k * q..(k + 1) * q]
                .iter_mut()
                .for_each(|s| *s /= counts[k]);
        }
    }
    sums
}

/// The three F fields of the design with its rows read through `order` (the
/// identity for the observed fields, an ordering for a permutation), and the
/// effect and error sums of squares behind them.
pub(crate) fn f_fields(d: &TwoWayData, order: Option<&[usize]>) -> [Vec<f64>; 3] {
    let (q, j, na, nb) = (d.q, d.rows(), d.na, d.nb);
    let row = |r: usize| order.map_or(r, |o| o[r]);
    let m = means_by(&d.y, q, order, j, 1, |_| 0);
    let ma = means_by(&d.y, q, order, j, na, |r| d.a[r]);
    let mb = means_by(&d.y, q, order, j, nb, |r| d.b[r]);
    let mab = means_by(&d.y, q, order, j, na * nb, |r| d.a[r] * nb + d.b[r]);
    let count = |f: &dyn Fn(usize) -> bool| (0..j).filter(|r| f(*r)).count() as f64;
    let df = d.df();
    let mut ss = [vec![0.0; q], vec![0.0; q], vec![0.0; q]];
    let mut se = [vec![0.0; q], vec![0.0; q], vec![0.0; q]];
    match d.design {
        TwoWayDesign::Anova2 => {
            for a in 0..na {
                let n = count(&|r| d.a[r] == a);
                for i in 0..q {
                    ss[0][i] += n * (ma[a * q + i] - m[i]).powi(2);
                }
            }
            for b in 0..nb {
                let n = count(&|r| d.b[r] == b);
                for i in 0..q {
                    ss[1][i] += n * (mb[b * q + i] - m[i]).powi(2);
                }
            }
            for a in 0..na {
                for b in 0..nb {
                    let c = a * nb + b;
                    let n = count(&|r| d.a[r] == a && d.b[r] == b);
                    for i in 0..q {
                        let v = mab[c * q + i] - ma[a * q + i] - mb[b * q + i] + m[i];
                        ss[2][i] += n * v * v;
                    }
                }
            }
            let mut e = vec![0.0; q];
            for r in 0..j {
                let c = d.a[r] * nb + d.b[r];
                let y = &d.y[row(r) * q..(row(r) + 1) * q];
                for i in 0..q {
                    e[i] += (y[i] - mab[c * q + i]).powi(2);
                }
            }
            se = [e.clone(), e.clone(), e];
        }
        TwoWayDesign::Anova2onerm => {
            let n = d.legs;
            let ms = means_by(&d.y, q, order, j, n, |r| d.s[r]);
            let mut legs_in = vec![0.0; na];
            for &g in &d.leg_group {
                legs_in[g] += 1.0;
            }
            for g in 0..na {
                for i in 0..q {
                    ss[0][i] += nb as f64 * legs_in[g] * (ma[g * q + i] - m[i]).powi(2);
                }
            }
            for b in 0..nb {
                for i in 0..q {
                    ss[1][i] += n as f64 * (mb[b * q + i] - m[i]).powi(2);
                }
            }
            for g in 0..na {
                for b in 0..nb {
                    let c = g * nb + b;
                    for i in 0..q {
                        let v = mab[c * q + i] - ma[g * q + i] - mb[b * q + i] + m[i];
                        ss[2][i] += legs_in[g] * v * v;
                    }
                }
            }
            let mut s_a = vec![0.0; q];
            for s in 0..n {
                let g = d.leg_group[s];
                for i in 0..q {
                    s_a[i] += nb as f64 * (ms[s * q + i] - ma[g * q + i]).powi(2);
                }
            }
            let mut s_b = vec![0.0; q];
            for r in 0..j {
                let (s, g, b) = (d.s[r], d.a[r], d.b[r]);
                let y = &d.y[row(r) * q..(row(r) + 1) * q];
                for i in 0..q {
                    let v = y[i] - ms[s * q + i] - mab[(g * nb + b) * q + i] + ma[g * q + i];
                    s_b[i] += v * v;
                }
            }
            se = [s_a, s_b.clone(), s_b];
        }
        TwoWayDesign::Anova2rm => {
            let n = d.legs;
            let ms = means_by(&d.y, q, order, j, n, |r| d.s[r]);
            let msa = means_by(&d.y, q, order, j, n * na, |r| d.s[r] * na + d.a[r]);
            let msb = means_by(&d.y, q, order, j, n * nb, |r| d.s[r] * nb + d.b[r]);
            for a in 0..na {
                for i in 0..q {
                    ss[0][i] += (n * nb) as f64 * (ma[a * q + i] - m[i]).powi(2);
                }
            }
            for b in 0..nb {
                for i in 0..q {
                    ss[1][i] += (n * na) as f64 * (mb[b * q + i] - m[i]).powi(2);
                }
            }
            for a in 0..na {
                for b in 0..nb {
                    let c = a * nb + b;
                    for i in 0..q {
                        let v = mab[c * q + i] - ma[a * q + i] - mb[b * q + i] + m[i];
                        ss[2][i] += n as f64 * v * v;
                    }
                }
            }
            for s in 0..n {
                for a in 0..na {
                    for i in 0..q {
                        let v = msa[(s * na + a) * q + i] - ms[s * q + i] - ma[a * q + i] + m[i];
                        se[0][i] += nb as f64 * v * v;
                    }
                }
                for b in 0..nb {
                    for i in 0..q {
                        let v = msb[(s * nb + b) * q + i] - ms[s * q + i] - mb[b * q + i] + m[i];
                        se[1][i] += na as f64 * v * v;
                    }
                }
            }
            for r in 0..j {
                let (s, a, b) = (d.s[r], d.a[r], d.b[r]);
                let y = &d.y[row(r) * q..(row(r) + 1) * q];
                for i in 0..q {
                    let v = y[i]
                        - msa[(s * na + a) * q + i]
                        - msb[(s * nb + b) * q + i]
                        - mab[(a * nb + b) * q + i]
                        + ms[s * q + i]
                        + ma[a * q + i]
                        + mb[b * q + i]
                        - m[i];
                    se[2][i] += v * v;
                }
            }
        }
    }
    let mut out: [Vec<f64>; 3] = Default::default();
    for e in 0..3 {
        out[e] = (0..q)
            .map(|i| (ss[e][i] / df[e][0]) / (se[e][i] / df[e][1]))
            .collect();
    }
    out
}

/// spm1d's approximate residuals of a repeated two-way design with one
/// observation per leg and cell (`fit(approx_residuals=C[:5])`).
fn approx_residuals(d: &TwoWayData) -> Vec<f64> {
    use nalgebra::{SMatrix, SVector};
    let q = d.q;
    let z = |r: usize| -> [f64; 5] {
        let (a, b) = (d.a[r] != 0, d.b[r] != 0);
        [
            1.0,
            f64::from(u8::from(a)),
            f64::from(u8::from(b)),
            f64::from(u8::from(!d.leg_first[d.s[r]])),
            f64::from(u8::from(a && b)),
        ]
    };
    let mut ztz = SMatrix::<f64, 5, 5>::zeros();
    let mut zty = vec![[0.0; 5]; q];
    for (r, y) in d.y.chunks_exact(q).enumerate() {
        let zr = z(r);
        for u in 0..5 {
            for v in 0..5 {
                ztz[(u, v)] += zr[u] * zr[v];
            }
            for i in 0..q {
                zty[i][u] += zr[u] * y[i];
            }
        }
    }
    // Full rank with two or more levels of each factor and two or more legs; the
    // pseudo-inverse as spm1d.
    let inv = ztz
        .pseudo_inverse(1e-12)
        .unwrap_or_else(|_| SMatrix::<f64, 5, 5>::zeros());
    let beta: Vec<SVector<f64, 5>> = zty.iter().map(|v| inv * SVector::from(*v)).collect();
    let mut e = Vec::with_capacity(d.y.len());
    for (r, y) in d.y.chunks_exact(q).enumerate() {
        let zr = SVector::<f64, 5>::from(z(r));
        e.extend((0..q).map(|i| y[i] - zr.dot(&beta[i])));
    }
    e
}

/// The exact residuals of `anova2`: each row minus its cell's mean.
fn cell_residuals(d: &TwoWayData) -> Vec<f64> {
    let q = d.q;
    let nb = d.nb;
    let mab = means_by(&d.y, q, None, d.rows(), d.na * nb, |r| d.a[r] * nb + d.b[r]);
    let mut e = Vec::with_capacity(d.y.len());
    for (r, y) in d.y.chunks_exact(q).enumerate() {
        let c = d.a[r] * nb + d.b[r];
        e.extend(y.iter().zip(&mab[c * q..(c + 1) * q]).map(|(v, m)| v - m));
    }
    e
}

/// An SPM{F} of a two-way design: the three F fields (A, B, A×B), their degrees
/// of freedom, the one smoothness and resel counts, ready for inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmF2 {
    f: [Vec<f64>; 3],
    df: [[f64; 2]; 3],
    fwhm: f64,
    resels: [f64; 2],
    data: TwoWayData,
}

/// Checks the cells `cells[a][b]` form an a × b grid (a, b ≥ 2) of curves on one
/// grid; returns Q.
fn check_cells(cells: &[Vec<Curves>]) -> Result<usize, NotComputable> {
    if cells.len() < 2 {
        return Err(NotComputable::TooFew {
            what: Input::Values,
            n: cells.len(),
            min: 2,
        });
    }
    let nb = cells[0].len();
    if nb < 2 {
        return Err(NotComputable::TooFew {
            what: Input::Values,
            n: nb,
            min: 2,
        });
    }
    if let Some(row) = cells.iter().find(|row| row.len() != nb) {
        return Err(NotComputable::SizeMismatch {
            what: "levels of factor B per level of factor A",
            a: nb,
            b: row.len(),
        });
    }
    check_grid(cells.iter().flatten(), "samples per curve of the cells")
}

impl SpmF2 {
    /// Two-way ANOVA, A and B between legs: `cells[a][b]` holds the curves of
    /// level a of A and level b of B, every cell the same size n ≥ 2 (spm1d's
    /// `anova2(Y, A, B)` requires the balanced design).
    pub fn anova2(cells: &[Vec<Curves>]) -> Result<Self, NotComputable> {
        let q = check_cells(cells)?;
        let n = cells[0][0].legs();
        for c in cells.iter().flatten() {
            if c.legs() != n {
                return Err(NotComputable::SizeMismatch {
                    what: "curves per cell (the two-way ANOVA between legs needs equal cell sizes)",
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
        let (na, nb) = (cells.len(), cells[0].len());
        let mut d = empty(TwoWayDesign::Anova2, na, nb, q);
        for (a, row) in cells.iter().enumerate() {
            for (b, c) in row.iter().enumerate() {
                for leg in 0..n {
                    d.push(c, leg, a, b, d.rows());
                }
            }
        }
        Self::build(d)
    }

    /// Two-way ANOVA with B repeated: `groups[g][b]` holds the curves of the n_g
    /// ≥ 1 legs of group g in level b of B, leg i in row i of each (groups may
    /// differ in size; N − a ≥ 1): spm1d's `anova2onerm(Y, A, B, SUBJ)`.
    pub fn anova2onerm(groups: &[Vec<Curves>]) -> Result<Self, NotComputable> {
        let q = check_cells(groups)?;
        let (na, nb) = (groups.len(), groups[0].len());
        let mut d = empty(TwoWayDesign::Anova2onerm, na, nb, q);
        for (g, row) in groups.iter().enumerate() {
            let n = row[0].legs();
            if n == 0 {
                return Err(NotComputable::TooFew {
                    what: Input::Values,
                    n: 0,
                    min: 1,
                });
            }
            for c in row {
                if c.legs() != n {
                    return Err(NotComputable::SizeMismatch {
                        what: "legs per condition of a group (each leg once in every condition)",
                        a: n,
                        b: c.legs(),
                    });
                }
            }
            for leg in 0..n {
                let s = d.legs;
                d.legs += 1;
                d.leg_group.push(g);
                d.leg_first.push(leg == 0);
                for (b, c) in row.iter().enumerate() {
                    d.push(c, leg, g, b, s);
                }
            }
        }
        if d.legs <= na {
            return Err(NotComputable::TooFew {
                what: Input::Values,
                n: d.legs,
                min: na + 1,
            });
        }
        Self::build(d)
    }

    /// Two-way repeated-measures ANOVA: `cells[a][b]` holds the curves of the same
    /// n ≥ 2 legs in level a of A and level b of B, leg i in row i of each: spm1d's
    /// `anova2rm(Y, A, B, SUBJ)`.
    pub fn anova2rm(cells: &[Vec<Curves>]) -> Result<Self, NotComputable> {
        let q = check_cells(cells)?;
        let n = cells[0][0].legs();
        for c in cells.iter().flatten() {
            if c.legs() != n {
                return Err(NotComputable::SizeMismatch {
                    what: "legs per cell (each leg once in every cell)",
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
        let (na, nb) = (cells.len(), cells[0].len());
        let mut d = empty(TwoWayDesign::Anova2rm, na, nb, q);
        d.legs = n;
        d.leg_first = (0..n).map(|s| s == 0).collect();
        d.leg_group = vec![0; n];
        for (a, row) in cells.iter().enumerate() {
            for (b, c) in row.iter().enumerate() {
                for leg in 0..n {
                    d.push(c, leg, a, b, leg);
                }
            }
        }
        Self::build(d)
    }

    fn build(data: TwoWayData) -> Result<Self, NotComputable> {
        let q = data.q;
        // Every observation equal at a sample: no F there (its residuals are rounding
        // noise, not zero, so the check below would miss it).
        model::check_variance(&data.y, data.rows(), q, Input::Values)?;
        let residuals = match data.design {
            TwoWayDesign::Anova2 => cell_residuals(&data),
            _ => approx_residuals(&data),
        };
        let mut ss = vec![0.0; q];
        for r in residuals.chunks_exact(q) {
            for (a, v) in ss.iter_mut().zip(r) {
                *a += v * v;
            }
        }
        if let Some(sample) = ss.iter().position(|s| *s == 0.0) {
            return Err(NotComputable::ZeroVarianceAt {
                what: Input::Values,
                sample,
            });
        }
        let df = data.df();
        if df.iter().any(|d| d[1] <= 0.0) {
            return Err(NotComputable::Numerical {
                detail: "error degrees of freedom of the two-way design",
            });
        }
        let fwhm = model::fwhm(&residuals, data.rows(), q);
        if fwhm.is_nan() || fwhm <= 0.0 {
            return Err(NotComputable::Numerical {
                detail: "smoothness of the two-way design",
            });
        }
        let f = f_fields(&data, None);
        Ok(Self {
            f,
            df,
            fwhm,
            resels: [1.0, (q - 1) as f64 / fwhm],
            data,
        })
    }

    /// The design.
    pub fn design(&self) -> TwoWayDesign {
        self.data.design
    }
    /// F of `effect` at every sample.
    pub fn f(&self, effect: Effect) -> &[f64] {
        &self.f[effect.index()]
    }
    /// `[effect df, error df]` of `effect`.
    pub fn df(&self, effect: Effect) -> [f64; 2] {
        self.df[effect.index()]
    }
    /// Smoothness (FWHM, samples), one for the three fields.
    pub fn fwhm(&self) -> f64 {
        self.fwhm
    }
    /// Resel counts.
    pub fn resels(&self) -> [f64; 2] {
        self.resels
    }
    /// Samples per curve.
    pub fn samples(&self) -> usize {
        self.data.q
    }

    /// The field of `effect`, or why it cannot be inferred (a sample where
    /// neither the effect nor its error term varies: F = 0/0).
    fn checked(&self, effect: Effect) -> Result<&[f64], NotComputable> {
        let f = self.f(effect);
        if let Some(sample) = f.iter().position(|v| v.is_nan()) {
            return Err(NotComputable::ZeroVarianceAt {
                what: Input::Values,
                sample,
            });
        }
        if let Some(index) = f.iter().position(|v| !v.is_finite()) {
            return Err(NotComputable::NonFinite {
                what: Input::Values,
                index,
                value: f[index],
            });
        }
        Ok(f)
    }

    /// Random field theory inference of `effect` at `alpha`, as spm1d's
    /// `SPM_F.inference` (one-tailed, the F field's RFT with the Bonferroni floor).
    pub fn rft(&self, effect: Effect, alpha: Alpha) -> Result<FieldInference, NotComputable> {
        let f = self.checked(effect)?;
        rft_inference(
            FieldStat::F,
            f,
            self.df(effect),
            self.fwhm,
            self.resels,
            alpha,
        )
    }

    /// Permutation inference of the three effects at `alpha`, as spm1d's
    /// `nonparam.anova2*` (`stats/spm/anova2_perm.rs`): every ordering of the rows when
    /// there are at most [`super::EXHAUSTIVE_LIMIT`] (never for a two-way design:
    /// it has at least 8 rows, 8! = 40,320 orderings), else `plan`'s seeded
    /// Monte-Carlo orderings. In the order of [`Effect::ALL`]; an effect whose field
    /// cannot be inferred is its error.
    pub fn permutation(
        &self,
        alpha: Alpha,
        plan: SpmPermutations,
    ) -> Result<[Result<FieldInference, NotComputable>; 3], NotComputable> {
        anova2_perm::infer(self, &self.data, alpha, anova2_perm::Orderings::Plan(plan))
    }

    /// Permutation inference over the given orderings of the rows (each a
    /// permutation of `0..rows`, rows in the order the constructor lays them out:
    /// by A, then B, then leg for `anova2` and `anova2rm`; by group, leg, then B
    /// for `anova2onerm`). Replays a recorded sequence of permutations — e.g.
    /// spm1d's own numpy draws — so that the threshold and p are exactly
    /// comparable; the count of orderings is the `permutations` reported.
    pub fn permutation_orderings(
        &self,
        alpha: Alpha,
        orderings: &[Vec<usize>],
    ) -> Result<[Result<FieldInference, NotComputable>; 3], NotComputable> {
        let j = self.data.rows();
        for o in orderings {
            let mut seen = vec![false; j];
            if o.len() != j
                || o.iter()
                    .any(|&r| r >= j || std::mem::replace(&mut seen[r], true))
            {
                return Err(NotComputable::Numerical {
                    detail: "an ordering is not a permutation of the design's rows",
                });
            }
        }
        anova2_perm::infer(
            self,
            &self.data,
            alpha,
            anova2_perm::Orderings::Given(orderings),
        )
    }

    pub(crate) fn field_checked(&self, effect: Effect) -> Result<&[f64], NotComputable> {
        self.checked(effect)
    }

    /// The design's rows.
    #[cfg(test)]
    pub(crate) fn data(&self) -> &TwoWayData {
        &self.data
    }
}

fn empty(design: TwoWayDesign, na: usize, nb: usize, q: usize) -> TwoWayData {
    TwoWayData {
        design,
        y: Vec::new(),
        a: Vec::new(),
        b: Vec::new(),
        s: Vec::new(),
        na,
        nb,
        legs: 0,
        leg_group: Vec::new(),
        leg_first: Vec::new(),
        q,
    }
}

impl TwoWayData {
    fn push(&mut self, c: &Curves, leg: usize, a: usize, b: usize, s: usize) {
        let q = self.q;
        self.y.extend_from_slice(&c.data()[leg * q..(leg + 1) * q]);
        self.a.push(a);
        self.b.push(b);
        self.s.push(s);
    }
}

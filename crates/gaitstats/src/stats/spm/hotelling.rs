//! Hotelling's T² over the gait cycle: several variables' curves tested together
//! (e.g. hip rotation and pelvic rotation), with random field theory or permutation
//! inference, equal to spm1d 0.4.55.
//!
//! | design | constructor | spm1d 0.4.55 |
//! |---|---|---|
//! | one group against a reference (or 0) | [`SpmT2::one_sample`] | `spm1d.stats.hotellings(Y, mu)` |
//! | paired curves (a − b) | [`SpmT2::paired`] | `hotellings_paired(YA, YB)` |
//! | two independent groups | [`SpmT2::two_sample`] | `hotellings2(YA, YB)` (equal covariances) |
//! | random field theory | [`SpmT2::rft`] | `.inference(alpha)` (one-tailed, `interp=True`, `withBonf=True`) |
//! | permutations | [`SpmT2::permutation`] | `spm1d.stats.nonparam.hotellings*(..).inference(alpha, iterations)` |
//!
//! **The statistic** at each sample, over the `p` variables there: one-sample
//! `T² = n m'W⁻¹m` with `m` the mean vector and `W` the sample covariance
//! (`numpy.cov`, divisor n − 1); two-sample `T² = n_a n_b/(n_a + n_b) · d'W⁻¹d`
//! with `d = m_b − m_a` and `W` the pooled covariance (divisor n_a + n_b − 2). As in
//! spm1d, machine epsilon is added to every element of `W` before it is inverted.
//! Degrees of freedom `(p, m)`: `m = n − 1` (one-sample, paired), `n_a + n_b − 2`
//! (two-sample).
//!
//! **Smoothness.** The residuals of every variable (each curve minus its group's
//! mean curve) give one FWHM per variable (`rft1d.geom.estimate_fwhm`); the field's
//! FWHM is their mean, the resel counts `(1, (Q − 1)/FWHM)` (spm1d's `_mvbase`).
//!
//! **Inference.** T² is one-tailed. Random field theory: the T² field read as an F
//! field, see [`super::rft_f`].
//! Permutations: the max-T² distribution over relabellings (two-sample) or sign
//! flips (one-sample, paired); T²* its `100(1 − α)` percentile with numpy's
//! `midpoint` rule (as spm1d's Hotelling permuter); cluster p from the largest
//! cluster integral, as for SPM{t}. Two choices differ from spm1d 0.4.55's
//! `nonparam` Hotelling code, because spm1d's are not exchangeable under the null
//! hypothesis: a sign flip changes the sign of a leg's whole vector (spm1d flips
//! every variable of every leg independently, which breaks the correlation between
//! the variables), and a relabelled two-sample split weights each group's
//! covariance by its own size (spm1d swaps the two weights when the groups differ in
//! size). Where the two schemes coincide (one variable; groups of equal size) the
//! results equal spm1d's; elsewhere they equal an independent NumPy enumeration of
//! the exchangeable scheme (`tests/reference/spm_hotelling_reference.py`).

use serde::Serialize;

use super::super::outcome::{Input, NotComputable};
use super::super::pointwise::{Alpha, Curves};
use super::clusters::clusters;
use super::hotelling_perm;
use super::permutation::SpmPermutations;
use super::rft_field::{FieldCluster, FieldRecord, FieldStat};
use super::{model, rft_f, Cluster, ClusterRecord, Method, SpmWarning};

const EPS: f64 = f64::EPSILON;

/// The design of a Hotelling's T² test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum T2Design {
    /// One group's mean vector against a reference (or zero).
    #[serde(rename = "hotelling1")]
    OneSample,
    /// The mean vector of paired differences a − b against zero.
    #[serde(rename = "hotelling_paired")]
    Paired,
    /// Two independent groups (equal covariance matrices).
    #[serde(rename = "hotelling2")]
    TwoSample,
}

impl T2Design {
    /// `hotelling1`, `hotelling_paired`, `hotelling2` (the curves JSON's `design`).
    pub fn name(self) -> &'static str {
        match self {
            T2Design::OneSample => "hotelling1",
            T2Design::Paired => "hotelling_paired",
            T2Design::TwoSample => "hotelling2",
        }
    }
}

/// The data of a design, interleaved: row j holds, for each sample i, the `p`
/// variables at `i·p + k`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum T2Data {
    /// Rows minus the reference (one-sample) or differences a − b (paired).
    OneSample { y: Vec<f64>, n: usize },
    /// Rows of group a then group b.
    TwoSample { y: Vec<f64>, n_a: usize, n_b: usize },
}

/// A Hotelling's T² field: the statistic at every sample with its degrees of
/// freedom, smoothness and resel counts, ready for inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmT2 {
    design: T2Design,
    z: Vec<f64>,
    p: usize,
    q: usize,
    df: [f64; 2],
    fwhm: f64,
    resels: [f64; 2],
    data: T2Data,
}

/// The variables' curves checked: same legs and samples in each, at least one
/// variable, at least `min` legs.
fn check(vars: &[Curves], what: Input, min: usize) -> Result<(usize, usize), NotComputable> {
    let Some(first) = vars.first() else {
        return Err(NotComputable::TooFew { what, n: 0, min: 1 });
    };
    let (n, q) = (first.legs(), first.samples());
    for v in vars {
        if v.legs() != n || v.samples() != q {
            return Err(NotComputable::SizeMismatch {
                what: "curves (legs × samples) of the variables tested together",
                a: n * q,
                b: v.legs() * v.samples(),
            });
        }
    }
    if n < min {
        return Err(NotComputable::TooFew { what, n, min });
    }
    for v in vars {
        model::check_variance(v.data(), n, q, what)?;
    }
    Ok((n, q))
}

/// Interleaves the variables: `out[j·q·p + i·p + k] = vars[k][j][i]`.
fn interleave(vars: &[Curves], n: usize, q: usize) -> Vec<f64> {
    let p = vars.len();
    let mut y = vec![0.0; n * q * p];
    for (k, v) in vars.iter().enumerate() {
        for (j, row) in v.data().chunks_exact(q).enumerate() {
            for (i, x) in row.iter().enumerate() {
                y[j * q * p + i * p + k] = *x;
            }
        }
    }
    y
}

/// `v'W⁻¹v` for a symmetric positive-definite `p × p` matrix `w` (row-major,
/// overwritten by its Cholesky factor); `None` when `w` is not positive definite.
pub(crate) fn quad_form(w: &mut [f64], v: &[f64], p: usize, z: &mut [f64]) -> Option<f64> {
    for j in 0..p {
        let mut d = w[j * p + j];
        for k in 0..j {
            d -= w[j * p + k] * w[j * p + k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        w[j * p + j] = d;
        for i in j + 1..p {
            let mut s = w[i * p + j];
            for k in 0..j {
                s -= w[i * p + k] * w[j * p + k];
            }
            w[i * p + j] = s / d;
        }
    }
    let mut acc = 0.0;
    for i in 0..p {
        let mut s = v[i];
        for k in 0..i {
            s -= w[i * p + k] * z[k];
        }
        z[i] = s / w[i * p + i];
        acc += z[i] * z[i];
    }
    Some(acc)
}

const SINGULAR: NotComputable = NotComputable::Numerical {
    detail: "the variables' covariance matrix is singular at a sample (collinear variables, or fewer legs than variables)",
};

/// Column means (`rows` rows of `width`) and residuals.
fn centre(y: &[f64], rows: usize, width: usize) -> (Vec<f64>, Vec<f64>) {
    let mut m = vec![0.0; width];
    for r in y.chunks_exact(width) {
        for (a, v) in m.iter_mut().zip(r) {
            *a += v;
        }
    }
    m.iter_mut().for_each(|a| *a /= rows as f64);
    let e = y
        .chunks_exact(width)
        .flat_map(|r| r.iter().zip(&m).map(|(v, mm)| v - mm))
        .collect();
    (m, e)
}

/// Σ e e' per sample (p × p, row-major), added into `acc` (q·p·p).
fn add_cross(e: &[f64], q: usize, p: usize, acc: &mut [f64]) {
    for r in e.chunks_exact(q * p) {
        for i in 0..q {
            let x = &r[i * p..(i + 1) * p];
            let a = &mut acc[i * p * p..(i + 1) * p * p];
            for u in 0..p {
                for v in 0..p {
                    a[u * p + v] += x[u] * x[v];
                }
            }
        }
    }
}

impl SpmT2 {
    /// One group's curves of `p` variables (one [`Curves`] per variable, the same
    /// legs in the same order) against reference curves `mu` (one per variable;
    /// `None`: 0). At least p + 1 legs.
    pub fn one_sample(vars: &[Curves], mu: Option<&[Vec<f64>]>) -> Result<Self, NotComputable> {
        let p = vars.len();
        let (n, q) = check(vars, Input::Values, p + 1)?;
        let mut y = interleave(vars, n, q);
        if let Some(mu) = mu {
            if mu.len() != p || mu.iter().any(|m| m.len() != q) {
                return Err(NotComputable::SizeMismatch {
                    what: "samples × variables of the curves and of the reference curves",
                    a: q * p,
                    b: mu.iter().map(Vec::len).sum(),
                });
            }
            for (k, m) in mu.iter().enumerate() {
                if let Some(index) = m.iter().position(|v| !v.is_finite()) {
                    return Err(NotComputable::NonFinite {
                        what: Input::Y,
                        index,
                        value: m[index],
                    });
                }
                for r in y.chunks_exact_mut(q * p) {
                    for i in 0..q {
                        r[i * p + k] -= m[i];
                    }
                }
            }
        }
        Self::build(T2Design::OneSample, T2Data::OneSample { y, n }, p, q)
    }

    /// Paired curves: leg j of `a` with leg j of `b`, for each variable (T² of the
    /// differences a − b; spm1d's `hotellings_paired`, whose b − a gives the same T²).
    pub fn paired(a: &[Curves], b: &[Curves]) -> Result<Self, NotComputable> {
        let p = a.len();
        if b.len() != p {
            return Err(NotComputable::SizeMismatch {
                what: "variables of the paired conditions",
                a: p,
                b: b.len(),
            });
        }
        let (n, q) = check(a, Input::A, p + 1)?;
        let (nb, qb) = check(b, Input::B, p + 1)?;
        if (n, q) != (nb, qb) {
            return Err(NotComputable::SizeMismatch {
                what: "curves (legs × samples) of the paired conditions",
                a: n * q,
                b: nb * qb,
            });
        }
        let ya = interleave(a, n, q);
        let yb = interleave(b, n, q);
        let y: Vec<f64> = ya.iter().zip(&yb).map(|(x, z)| x - z).collect();
        for k in 0..p {
            for i in 0..q {
                let first = y[i * p + k];
                if y.iter().skip(i * p + k).step_by(q * p).all(|v| *v == first) {
                    return Err(NotComputable::ZeroVarianceAt {
                        what: Input::Differences,
                        sample: i,
                    });
                }
            }
        }
        let mut spm = Self::build(T2Design::OneSample, T2Data::OneSample { y, n }, p, q)?;
        spm.design = T2Design::Paired;
        Ok(spm)
    }

    /// Group a against group b, `p` variables each (equal covariance matrices, as
    /// spm1d's `hotellings2(equal_var=True)`); n_a + n_b − 2 ≥ p, each group ≥ 2.
    pub fn two_sample(a: &[Curves], b: &[Curves]) -> Result<Self, NotComputable> {
        let p = a.len();
        if b.len() != p {
            return Err(NotComputable::SizeMismatch {
                what: "variables of group a and group b",
                a: p,
                b: b.len(),
            });
        }
        let (n_a, q) = check(a, Input::GroupA, 2)?;
        let (n_b, qb) = check(b, Input::GroupB, 2)?;
        if q != qb {
            return Err(NotComputable::SizeMismatch {
                what: "samples per curve in group a and group b",
                a: q,
                b: qb,
            });
        }
        if n_a + n_b < p + 2 {
            return Err(NotComputable::TooFew {
                what: Input::BothGroups,
                n: n_a + n_b,
                min: p + 2,
            });
        }
        let mut y = interleave(a, n_a, q);
        y.extend(interleave(b, n_b, q));
        Self::build(T2Design::TwoSample, T2Data::TwoSample { y, n_a, n_b }, p, q)
    }

    fn build(design: T2Design, data: T2Data, p: usize, q: usize) -> Result<Self, NotComputable> {
        let width = q * p;
        let (z, residuals, rows, m) = match &data {
            T2Data::OneSample { y, n } => {
                let (mean, e) = centre(y, *n, width);
                let mut cov = vec![0.0; q * p * p];
                add_cross(&e, q, p, &mut cov);
                let scale = 1.0 / (*n - 1) as f64;
                let z = t2_field(&mean, &mut cov, scale, *n as f64, q, p)?;
                (z, e, *n, (*n - 1) as f64)
            }
            T2Data::TwoSample { y, n_a, n_b } => {
                let (ya, yb) = y.split_at(n_a * width);
                let (ma, mut ea) = centre(ya, *n_a, width);
                let (mb, eb) = centre(yb, *n_b, width);
                // spm1d pools the two numpy covariances: ((n_a − 1)W_a + (n_b − 1)W_b)/df.
                let mut ca = vec![0.0; q * p * p];
                let mut cb = vec![0.0; q * p * p];
                add_cross(&ea, q, p, &mut ca);
                add_cross(&eb, q, p, &mut cb);
                let df = (n_a + n_b - 2) as f64;
                let (fa, fb) = ((*n_a - 1) as f64, (*n_b - 1) as f64);
                let mut cov: Vec<f64> = ca
                    .iter()
                    .zip(&cb)
                    .map(|(x, z)| (fa * (x / fa) + fb * (z / fb)) / df)
                    .collect();
                let d: Vec<f64> = mb.iter().zip(&ma).map(|(b, a)| b - a).collect();
                let c = (n_a * n_b) as f64 / (n_a + n_b) as f64;
                let z = t2_field(&d, &mut cov, 1.0, c, q, p)?;
                ea.extend(eb);
                (z, ea, n_a + n_b, df)
            }
        };
        // One FWHM per variable from its residuals, then their mean (spm1d's `_fwhm`).
        let mut fwhm = 0.0;
        let mut comp = vec![0.0; rows * q];
        for k in 0..p {
            for (c, v) in comp.iter_mut().zip(residuals.iter().skip(k).step_by(p)) {
                *c = *v;
            }
            fwhm += model::fwhm(&comp, rows, q);
        }
        let fwhm = fwhm / p as f64;
        if fwhm.is_nan() || fwhm <= 0.0 {
            return Err(NotComputable::Numerical {
                detail: "smoothness of the T² field",
            });
        }
        Ok(Self {
            design,
            z,
            p,
            q,
            df: [p as f64, m],
            fwhm,
            resels: [1.0, (q - 1) as f64 / fwhm],
            data,
        })
    }

    /// The design.
    pub fn design(&self) -> T2Design {
        self.design
    }
    /// T² at every sample.
    pub fn z(&self) -> &[f64] {
        &self.z
    }
    /// Variables tested together (p).
    pub fn variables(&self) -> usize {
        self.p
    }
    /// spm1d's `(p, m)`: the variables and the error degrees of freedom.
    pub fn df(&self) -> [f64; 2] {
        self.df
    }
    /// Smoothness (FWHM, samples): the mean of the variables' FWHM.
    pub fn fwhm(&self) -> f64 {
        self.fwhm
    }
    /// Resel counts `(1, (Q − 1)/FWHM)`.
    pub fn resels(&self) -> [f64; 2] {
        self.resels
    }
    /// Samples per curve.
    pub fn samples(&self) -> usize {
        self.q
    }

    /// Random field theory inference at level `alpha` (one-tailed): T²* where the
    /// field maximum's probability is α, the clusters above it and their p.
    pub fn rft(&self, alpha: Alpha) -> Result<SpmT2Inference, NotComputable> {
        let threshold =
            rft_f::threshold(FieldStat::T2, alpha.value(), self.df, self.resels, self.q)?;
        let mut out = Vec::new();
        for raw in clusters(&self.z, threshold, false) {
            let k = raw.extent() / self.fwhm;
            let p = rft_f::rft_p(
                FieldStat::T2,
                1,
                k,
                raw.height(),
                self.df,
                self.resels,
                self.q,
            )?;
            out.push(Cluster::new(&raw, self.q, p, None));
        }
        Ok(self.inference(alpha, Method::Rft, threshold, out, None))
    }

    /// Permutation inference at level `alpha`: every permutation when there are at
    /// most [`super::EXHAUSTIVE_LIMIT`] (2ⁿ sign flips, or C(n, n_a) splits), else
    /// `plan`'s seeded Monte-Carlo sample. Not computable when α < 1/N.
    pub fn permutation(
        &self,
        alpha: Alpha,
        plan: SpmPermutations,
    ) -> Result<SpmT2Inference, NotComputable> {
        let (threshold, found, ran) =
            hotelling_perm::infer(&self.data, &self.z, self.p, alpha, plan)?;
        let out = found
            .into_iter()
            .map(|c| Cluster::new(&c.raw, self.q, c.p, Some(c.metric)))
            .collect();
        Ok(self.inference(alpha, Method::Permutation, threshold, out, Some(ran)))
    }

    fn inference(
        &self,
        alpha: Alpha,
        method: Method,
        threshold: f64,
        clusters: Vec<Cluster>,
        ran: Option<super::permutation::Ran>,
    ) -> SpmT2Inference {
        SpmT2Inference {
            design: self.design,
            z: self.z.clone(),
            df: self.df,
            fwhm: self.fwhm,
            resels: self.resels,
            alpha,
            method,
            permutations: ran.map(|r| r.permutations),
            exhaustive: ran.map(|r| r.exhaustive),
            seed: ran.and_then(|r| r.seed),
            threshold,
            clusters,
        }
    }
}

/// T² at every sample from the mean (or difference) vectors `m` (q·p), the cross
/// products `cov` (q·p·p, scaled by `scale` to the covariance) and the factor `c`.
fn t2_field(
    m: &[f64],
    cov: &mut [f64],
    scale: f64,
    c: f64,
    q: usize,
    p: usize,
) -> Result<Vec<f64>, NotComputable> {
    let mut z = vec![0.0; p];
    (0..q)
        .map(|i| {
            let w = &mut cov[i * p * p..(i + 1) * p * p];
            w.iter_mut().for_each(|x| *x = *x * scale + EPS);
            quad_form(w, &m[i * p..(i + 1) * p], p, &mut z)
                .map(|v| c * v)
                .ok_or(SINGULAR)
        })
        .collect()
}

/// A Hotelling's T² field with its inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmT2Inference {
    design: T2Design,
    z: Vec<f64>,
    df: [f64; 2],
    fwhm: f64,
    resels: [f64; 2],
    alpha: Alpha,
    method: Method,
    permutations: Option<u64>,
    exhaustive: Option<bool>,
    seed: Option<u64>,
    threshold: f64,
    clusters: Vec<Cluster>,
}

impl SpmT2Inference {
    /// The design.
    pub fn design(&self) -> T2Design {
        self.design
    }
    /// T² at every sample.
    pub fn z(&self) -> &[f64] {
        &self.z
    }
    /// `(p, m)`.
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
    /// Level.
    pub fn alpha(&self) -> Alpha {
        self.alpha
    }
    /// RFT or permutation.
    pub fn method(&self) -> Method {
        self.method
    }
    /// Permutations behind the inference; `None` for RFT.
    pub fn permutations(&self) -> Option<u64> {
        self.permutations
    }
    /// Every permutation enumerated (`Some(true)`) or a Monte-Carlo sample; `None` for RFT.
    pub fn exhaustive(&self) -> Option<bool> {
        self.exhaustive
    }
    /// Seed of the Monte-Carlo sample.
    pub fn seed(&self) -> Option<u64> {
        self.seed
    }
    /// Critical threshold T²*.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }
    /// Clusters (T² ≥ T²*), left to right.
    pub fn clusters(&self) -> &[Cluster] {
        &self.clusters
    }
    /// A degenerate smoothness under random field theory ([`SpmWarning::smoothness`]).
    pub fn warning(&self) -> Option<SpmWarning> {
        SpmWarning::smoothness(self.fwhm, self.z.len(), self.method)
    }
    /// Flattened as every F or T² field of the curves JSON's `designs` list is
    /// ([`FieldRecord`], stat `T2`): one shape for the ANOVA and Hotelling entries.
    pub fn field_record(&self) -> FieldRecord {
        let r = self.record();
        FieldRecord {
            stat: FieldStat::T2,
            z: Some(r.z),
            df: Some(r.df),
            fwhm: Some(r.fwhm),
            resels: Some(r.resels),
            alpha: r.alpha,
            threshold: Some(r.threshold),
            inference: r.inference,
            permutations: r.permutations,
            exhaustive: r.exhaustive,
            seed: r.seed,
            clusters: r
                .clusters
                .iter()
                .map(|c| FieldCluster {
                    start_pct: c.start_pct,
                    end_pct: c.end_pct,
                    p: c.p,
                    extent_pct: c.extent_pct,
                })
                .collect(),
            reason: None,
            warning: r.warning,
            note: None,
        }
    }
    /// Flattened for output (the curves JSON's `spm` object of a T² design).
    pub fn record(&self) -> SpmT2Record {
        SpmT2Record {
            stat: "T2",
            z: self.z.clone(),
            df: self.df,
            fwhm: self.fwhm,
            resels: self.resels,
            alpha: self.alpha.value(),
            threshold: self.threshold,
            inference: self.method,
            permutations: self.permutations,
            exhaustive: self.exhaustive,
            seed: self.seed,
            clusters: self.clusters.iter().map(T2ClusterRecord::from).collect(),
            reason: None,
            warning: self.warning(),
        }
    }
}

/// A T² field and its inference flattened for a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpmT2Record {
    /// `T2`.
    pub stat: &'static str,
    /// T² at every sample.
    pub z: Vec<f64>,
    /// `[p, m]`: variables and error degrees of freedom.
    pub df: [f64; 2],
    /// Smoothness, samples.
    pub fwhm: f64,
    /// Resel counts.
    pub resels: [f64; 2],
    /// Significance level.
    pub alpha: f64,
    /// Critical threshold T²*.
    pub threshold: f64,
    /// `rft` or `permutation`.
    pub inference: Method,
    /// Permutations behind the inference (`null` for RFT).
    pub permutations: Option<u64>,
    /// Every permutation (`true`) or a seeded Monte-Carlo sample; `null` for RFT.
    pub exhaustive: Option<bool>,
    /// Seed of the Monte-Carlo sample.
    pub seed: Option<u64>,
    /// The suprathreshold clusters, in order along the cycle.
    pub clusters: Vec<T2ClusterRecord>,
    /// Why the statistics are null (always `None` for a computed field; the field
    /// is there so a record of a design that could not be computed has the same shape).
    pub reason: Option<String>,
    /// A degenerate smoothness under random field theory.
    pub warning: Option<SpmWarning>,
}

/// One cluster of an [`SpmT2Record`] (the curves JSON's `{start_pct, end_pct, p,
/// extent_pct}`; T² has no sign).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct T2ClusterRecord {
    /// % of cycle (interpolated).
    pub start_pct: f64,
    /// % of cycle (interpolated).
    pub end_pct: f64,
    /// Cluster-level p.
    pub p: f64,
    /// Width, % of cycle.
    pub extent_pct: f64,
}

impl From<&Cluster> for T2ClusterRecord {
    fn from(c: &Cluster) -> Self {
        let r = ClusterRecord::from(c);
        Self {
            start_pct: r.start_pct,
            end_pct: r.end_pct,
            p: r.p,
            extent_pct: r.extent_pct,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quad_form_inverts_a_2x2() {
        // W = [[4, 1], [1, 3]], v = (1, 2): W⁻¹ = [[3, −1], [−1, 4]]/11, v'W⁻¹v = 15/11.
        let mut w = [4.0, 1.0, 1.0, 3.0];
        let mut z = [0.0; 2];
        let v = quad_form(&mut w, &[1.0, 2.0], 2, &mut z).unwrap();
        assert_relative_eq!(v, 15.0 / 11.0, max_relative = 1e-15);
        let mut s = [1.0, 1.0, 1.0, 1.0];
        assert!(quad_form(&mut s, &[1.0, 0.0], 2, &mut z).is_none());
    }
}

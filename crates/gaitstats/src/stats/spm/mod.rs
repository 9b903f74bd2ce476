//! Statistical parametric mapping of curves over the gait cycle: SPM{t} with random
//! field theory or permutation inference, equal to spm1d 0.4 (Pataky 2010, 2012,
//! 2015).
//!
//! | design | constructor | spm1d 0.4 equivalent |
//! |---|---|---|
//! | two groups, equal variances (default) | [`SpmT::two_sample`] with [`Variance::Pooled`] | `spm1d.stats.ttest2(a, b, equal_var=True)` |
//! | two groups, unequal variances | [`SpmT::two_sample`] with [`Variance::Welch`] | `ttest2(a, b, equal_var=False)` (ReML df) |
//! | paired curves | [`SpmT::paired`] | `ttest_paired(a, b)` |
//! | one group against a curve (or 0) | [`SpmT::one_sample`] | `ttest(y, y0)` |
//! | regression of a curve on a scalar | [`SpmT::regression`] | `regress(y, x)` |
//! | random field theory | [`SpmT::rft`] | `.inference(alpha, two_tailed, interp=True)` |
//! | permutations | [`SpmT::permutation`] | `spm1d.stats.nonparam.*(..).inference(alpha, two_tailed, iterations)` |
//! | several variables together (Hotelling's T²) | [`SpmT2`] | `hotellings`, `hotellings_paired`, `hotellings2` |
//! | one-way ANOVA with covariates (ANCOVA) | [`SpmAncova`] | none (spm1d's `glm` has t-contrasts only) |
//! | normality of the residuals over the cycle | [`SpmK2`], `normality()` of each design | `spm1d.stats.normality.k2.*` |
//! | simultaneous confidence bands | [`ci_onesample`], [`ci_pairedsample`], [`ci_twosample`] | `spm1d.stats.ci_*` |
//!
//! **What SPM tests.** The null hypothesis is about the whole curve: the two groups
//! have the same mean curve (or the slope is zero) at *every* sample. t* is the
//! height the largest |t| of a smooth random field of the estimated smoothness
//! exceeds with probability α, so the chance of any false cluster anywhere in the
//! cycle is α — unlike a t-test at each of 101 samples at level α
//! ([`pointwise`](super::pointwise()), "uncorrected").
//!
//! **Clusters.** Stretches where t ≥ t* (or t ≤ −t* two-tailed), ends interpolated
//! to t* between samples (spm1d's `interp=True`); a cluster touching 0 % or 100 %
//! ends there. Each has a p-value: by random field theory the probability of a
//! cluster at least as wide (in resels) above t*; by permutation the share of
//! permutations whose largest cluster integral is at least this one's. Positions
//! are in % of the cycle (sample i of Q at `100·i/(Q − 1)`; on 101 samples the
//! same numbers as spm1d's node axis 0…100).
//!
//! **One-tailed** tests look for t ≥ t* only: group a above group b, a positive
//! slope, the curve above the reference. Swap the groups for the other direction.
//!
//! Validated against spm1d 0.4.55 (`tests/reference/spm_reference.py`,
//! `tests/spm_reference.rs`); see `docs/statistics.md`.
//!
//! ```
//! use gaitstats::stats::spm::{SpmT, Tails};
//! use gaitstats::stats::{Alpha, Curves, Variance};
//!
//! // Two groups of 6 curves over 0–100 % (101 samples); group a is 4 deg higher
//! // in mid-cycle.
//! let curve = |i: usize, shift: f64, leg: f64| {
//!     let x = i as f64 / 100.0;
//!     20.0 * (std::f64::consts::PI * x).sin()
//!         + shift * (-((x - 0.5) / 0.1).powi(2)).exp()
//!         + leg * (3.0 * x + leg).cos()
//! };
//! let a: Vec<Vec<f64>> = (0..6).map(|k| (0..101).map(|i| curve(i, 4.0, k as f64 * 0.3)).collect()).collect();
//! let b: Vec<Vec<f64>> = (0..6).map(|k| (0..101).map(|i| curve(i, 0.0, k as f64 * 0.3 + 0.1)).collect()).collect();
//! let spm = SpmT::two_sample(&Curves::new(a, 101)?, &Curves::new(b, 101)?, Variance::Pooled)
//!     .unwrap();
//! assert_eq!(spm.df(), 10.0);
//! let rft = spm.rft(Alpha::default(), Tails::Two).unwrap();
//! assert!(rft.threshold() > 3.0);
//! for c in rft.clusters() {
//!     println!("{:.1}–{:.1} % p = {:.4}", c.start_pct(), c.end_pct(), c.p());
//! }
//! # Ok::<(), gaitstats::stats::StatsError>(())
//! ```

mod ancova;
mod anova;
mod anova2;
mod anova2_pass;
mod anova2_perm;
mod anova_perm;
mod ci;
mod clusters;
mod hotelling;
mod hotelling_perm;
mod model;
mod normality;
mod permutation;
mod rft;
mod rft_f;
mod rft_field;
mod warning;

use serde::Serialize;

use super::outcome::{Input, NotComputable};
use super::pointwise::{Alpha, Curves};
use super::ttest::Variance;
use model::Data;

pub use ancova::{Covariate, DroppedCovariate, SpmAncova};
pub use anova::{AnovaDesign, SpmF};
pub use anova2::{Effect, SpmF2, TwoWayDesign};
pub use ci::{ci_onesample, ci_pairedsample, ci_twosample, Band, CiDatum, CiKind, SpmCi};
pub use hotelling::{SpmT2, SpmT2Inference, SpmT2Record, T2ClusterRecord, T2Design};
pub use normality::{k2, SpmK2, NORMALITY_MIN_CURVES};
pub use permutation::{SpmPermutations, EXHAUSTIVE_LIMIT};
pub use rft_field::{FieldCluster, FieldInference, FieldRecord, FieldStat};
pub use warning::{fwhm_reason, small_n_note, SpmWarning, SpmWarningKind, DEGENERATE_FWHM_FACTOR};

/// The design of an SPM{t}'s linear model: which curves are tested against what.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SpmDesign {
    /// Two independent groups (t = a − b).
    TwoSample,
    /// Paired curves (t of the differences a − b).
    Paired,
    /// One group against a reference curve or zero.
    OneSample,
    /// A curve regressed on a scalar per curve (t of the slope).
    Regression,
}

impl SpmDesign {
    /// `two_sample`, `paired`, `one_sample`, `regression`.
    pub fn name(self) -> &'static str {
        match self {
            SpmDesign::TwoSample => "two_sample",
            SpmDesign::Paired => "paired",
            SpmDesign::OneSample => "one_sample",
            SpmDesign::Regression => "regression",
        }
    }
}

/// Which tails of the SPM{t} are tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tails {
    /// t ≥ t* and t ≤ −t*, each at α/2 (default, as spm1d's `two_tailed=True`).
    #[default]
    Two,
    /// t ≥ t* only, at α.
    One,
}

/// How t* and the cluster p-values are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Random field theory (expected Euler characteristic of a smooth t field).
    Rft,
    /// Permutations (max-statistic distribution).
    Permutation,
}

/// An SPM{t}: the t statistic at every sample with its degrees of freedom, the
/// estimated smoothness and the resel counts, ready for inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmT {
    design: SpmDesign,
    variance: Variance,
    t: Vec<f64>,
    df: f64,
    fwhm: f64,
    resels: [f64; 2],
    data: Data,
}

impl SpmT {
    /// Group a against group b (t = a − b). [`Variance::Pooled`] is spm1d's
    /// `equal_var=True`; [`Variance::Welch`] its `equal_var=False`: the same t (the
    /// GLM's pooled residual variance) with degrees of freedom from the ReML
    /// estimate of each group's variance.
    ///
    /// Not computable: a group with fewer than 2 curves, grids of different
    /// lengths, or a sample where every curve of a group has the same value.
    pub fn two_sample(a: &Curves, b: &Curves, variance: Variance) -> Result<Self, NotComputable> {
        if a.samples() != b.samples() {
            return Err(NotComputable::SizeMismatch {
                what: "samples per curve in group a and group b",
                a: a.samples(),
                b: b.samples(),
            });
        }
        let q = a.samples();
        for (c, what) in [(a, Input::GroupA), (b, Input::GroupB)] {
            if c.legs() < 2 {
                return Err(NotComputable::TooFew {
                    what,
                    n: c.legs(),
                    min: 2,
                });
            }
            model::check_variance(c.data(), c.legs(), q, what)?;
        }
        let mut y = model::rows(a);
        y.extend_from_slice(b.data());
        let data = Data::TwoSample {
            y,
            n_a: a.legs(),
            n_b: b.legs(),
        };
        Self::build(SpmDesign::TwoSample, variance, data, q)
    }

    /// Paired curves: curve i of `a` with curve i of `b` (t of a − b).
    pub fn paired(a: &Curves, b: &Curves) -> Result<Self, NotComputable> {
        if a.legs() != b.legs() || a.samples() != b.samples() {
            return Err(NotComputable::SizeMismatch {
                what: "curves (legs × samples) of the paired conditions",
                a: a.legs() * a.samples(),
                b: b.legs() * b.samples(),
            });
        }
        let q = a.samples();
        for (c, what) in [(a, Input::GroupA), (b, Input::GroupB)] {
            if c.legs() < 2 {
                return Err(NotComputable::TooFew {
                    what,
                    n: c.legs(),
                    min: 2,
                });
            }
            model::check_variance(c.data(), c.legs(), q, what)?;
        }
        let y: Vec<f64> = a.data().iter().zip(b.data()).map(|(x, y)| x - y).collect();
        model::check_variance(&y, a.legs(), q, Input::Pairs)?;
        let data = Data::OneSample { y, n: a.legs() };
        Self::build(SpmDesign::Paired, Variance::Pooled, data, q)
    }

    /// One group against a reference curve `mu` (one value per sample; `None`: 0).
    pub fn one_sample(y: &Curves, mu: Option<&[f64]>) -> Result<Self, NotComputable> {
        let q = y.samples();
        if let Some(m) = mu {
            if m.len() != q {
                return Err(NotComputable::SizeMismatch {
                    what: "samples per curve and of the reference curve",
                    a: q,
                    b: m.len(),
                });
            }
            if let Some(index) = m.iter().position(|v| !v.is_finite()) {
                return Err(NotComputable::NonFinite {
                    what: Input::Y,
                    index,
                    value: m[index],
                });
            }
        }
        if y.legs() < 2 {
            return Err(NotComputable::TooFew {
                what: Input::Values,
                n: y.legs(),
                min: 2,
            });
        }
        model::check_variance(y.data(), y.legs(), q, Input::Values)?;
        let data = match mu {
            None => model::rows(y),
            Some(m) => y
                .data()
                .chunks_exact(q)
                .flat_map(|r| r.iter().zip(m).map(|(v, mm)| v - mm))
                .collect(),
        };
        let data = Data::OneSample {
            y: data,
            n: y.legs(),
        };
        Self::build(SpmDesign::OneSample, Variance::Pooled, data, q)
    }

    /// The curves `y` regressed on the scalar `x` (one value per curve): t of the
    /// slope at every sample.
    pub fn regression(y: &Curves, x: &[f64]) -> Result<Self, NotComputable> {
        let q = y.samples();
        if x.len() != y.legs() {
            return Err(NotComputable::SizeMismatch {
                what: "curves and regressor values",
                a: y.legs(),
                b: x.len(),
            });
        }
        if let Some(index) = x.iter().position(|v| !v.is_finite()) {
            return Err(NotComputable::NonFinite {
                what: Input::X,
                index,
                value: x[index],
            });
        }
        if x.len() < 3 {
            return Err(NotComputable::TooFew {
                what: Input::Pairs,
                n: x.len(),
                min: 3,
            });
        }
        if x.iter().all(|v| *v == x[0]) {
            return Err(NotComputable::ZeroVariance { what: Input::X });
        }
        model::check_variance(y.data(), y.legs(), q, Input::Y)?;
        let data = Data::Regression {
            y: model::rows(y),
            x: x.to_vec(),
        };
        Self::build(SpmDesign::Regression, Variance::Pooled, data, q)
    }

    fn build(
        design: SpmDesign,
        variance: Variance,
        data: Data,
        q: usize,
    ) -> Result<Self, NotComputable> {
        let fit = model::fit(&data, q)?;
        let fwhm = model::fwhm(&fit.residuals, fit.rows, q);
        let df = match (&data, variance) {
            (Data::TwoSample { n_a, n_b, .. }, Variance::Welch) => {
                model::reml_df(&fit.residuals, *n_a, *n_b, q)
            }
            _ => fit.df,
        };
        if !(df.is_finite() && df > 0.0 && fwhm > 0.0 && !fwhm.is_nan()) {
            return Err(NotComputable::Numerical {
                detail: "degrees of freedom or smoothness",
            });
        }
        if let Some(i) = fit.t.iter().position(|t| !t.is_finite()) {
            return Err(NotComputable::NonFinite {
                what: Input::Values,
                index: i,
                value: fit.t[i],
            });
        }
        Ok(Self {
            design,
            variance,
            t: fit.t,
            df,
            fwhm,
            // A field of Q nodes without gaps: (1, (Q − 1)/FWHM).
            resels: [1.0, (q - 1) as f64 / fwhm],
            data,
        })
    }

    /// The design.
    pub fn design(&self) -> SpmDesign {
        self.design
    }
    /// Pooled (equal variances) or Welch (ReML degrees of freedom); two-sample only.
    pub fn variance(&self) -> Variance {
        self.variance
    }
    /// t at every sample (unitless).
    pub fn t(&self) -> &[f64] {
        &self.t
    }
    /// Error degrees of freedom (spm1d's `df[1]`; non-integer with unequal variances).
    pub fn df(&self) -> f64 {
        self.df
    }
    /// Estimated smoothness of the residuals: full width at half maximum, in samples.
    pub fn fwhm(&self) -> f64 {
        self.fwhm
    }
    /// Resel counts `(R0, R1)`: one unbroken field, `(Q − 1)/FWHM` resels long.
    pub fn resels(&self) -> [f64; 2] {
        self.resels
    }
    /// Samples per curve.
    pub fn samples(&self) -> usize {
        self.t.len()
    }

    /// Random field theory inference at level `alpha`: t* where the expected Euler
    /// characteristic of the field (with spm1d's Bonferroni comparison) gives
    /// probability α (α/2 per tail two-tailed), the clusters above it and their
    /// cluster-level p (doubled, at most 1, two-tailed).
    pub fn rft(&self, alpha: Alpha, tails: Tails) -> Result<SpmInference, NotComputable> {
        let q = self.samples();
        let a = match tails {
            Tails::Two => 0.5 * alpha.value(),
            Tails::One => alpha.value(),
        };
        let threshold = rft::threshold(a, self.df, self.resels, q)?;
        let mut clusters = Vec::new();
        for raw in clusters::clusters(&self.t, threshold, tails == Tails::Two) {
            let extent_resels = raw.extent() / self.fwhm;
            let mut p = rft::rft_p(1, extent_resels, raw.height(), self.df, self.resels, q)?;
            if tails == Tails::Two {
                p = (2.0 * p).min(1.0);
            }
            clusters.push(Cluster::new(&raw, q, p, None));
        }
        Ok(self.inference(alpha, tails, Method::Rft, threshold, clusters, None))
    }

    /// Permutation inference at level `alpha` (see [`SpmPermutations`]): every
    /// permutation when there are at most [`EXHAUSTIVE_LIMIT`], else `plan`'s
    /// seeded Monte-Carlo. The permutation distribution uses t only, so a Welch
    /// design is inferred exactly as a pooled one.
    ///
    /// Not computable when α < 1/N for the N permutations available.
    pub fn permutation(
        &self,
        alpha: Alpha,
        tails: Tails,
        plan: SpmPermutations,
    ) -> Result<SpmInference, NotComputable> {
        let q = self.samples();
        let (threshold, found, ran) = permutation::infer(&self.data, &self.t, alpha, tails, plan)?;
        let clusters = found
            .into_iter()
            .map(|c| Cluster::new(&c.raw, q, c.p, Some(c.metric)))
            .collect();
        Ok(self.inference(
            alpha,
            tails,
            Method::Permutation,
            threshold,
            clusters,
            Some(ran),
        ))
    }

    /// Curves per group (two-sample: a, b), or pairs / curves (the other designs).
    pub fn counts(&self) -> Vec<usize> {
        match &self.data {
            Data::TwoSample { n_a, n_b, .. } => vec![*n_a, *n_b],
            Data::OneSample { n, .. } => vec![*n],
            Data::Regression { x, .. } => vec![x.len()],
        }
    }

    fn inference(
        &self,
        alpha: Alpha,
        tails: Tails,
        method: Method,
        threshold: f64,
        clusters: Vec<Cluster>,
        ran: Option<permutation::Ran>,
    ) -> SpmInference {
        SpmInference {
            design: self.design,
            t: self.t.clone(),
            df: self.df,
            fwhm: self.fwhm,
            resels: self.resels,
            alpha,
            tails,
            method,
            permutations: ran.map(|r| r.permutations),
            exhaustive: ran.map(|r| r.exhaustive),
            seed: ran.and_then(|r| r.seed),
            threshold,
            clusters,
            note: warning::small_n_note(self.design, &self.counts()),
        }
    }
}

/// A supra-threshold cluster.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cluster {
    sign: i8,
    start: f64,
    end: f64,
    start_pct: f64,
    end_pct: f64,
    height: f64,
    nodes: usize,
    p: f64,
    metric: Option<f64>,
}

impl Cluster {
    fn new(raw: &clusters::RawCluster, q: usize, p: f64, metric: Option<f64>) -> Self {
        let scale = 100.0 / (q - 1) as f64;
        Self {
            sign: raw.sign,
            start: raw.start(),
            end: raw.end(),
            start_pct: raw.start() * scale,
            end_pct: raw.end() * scale,
            height: raw.height(),
            nodes: raw.nodes,
            p,
            metric,
        }
    }
    /// +1: t ≥ t* (a above b, positive slope); −1: t ≤ −t*.
    pub fn sign(&self) -> i8 {
        self.sign
    }
    /// Start in samples (0-based, interpolated).
    pub fn start(&self) -> f64 {
        self.start
    }
    /// End in samples (interpolated).
    pub fn end(&self) -> f64 {
        self.end
    }
    /// Start, % of cycle.
    pub fn start_pct(&self) -> f64 {
        self.start_pct
    }
    /// End, % of cycle.
    pub fn end_pct(&self) -> f64 {
        self.end_pct
    }
    /// Width, % of cycle (`end − start`; below one sample for a one-sample cluster).
    pub fn extent_pct(&self) -> f64 {
        self.end_pct - self.start_pct
    }
    /// Smallest |t| over the cluster, interpolated ends included (t* unless the
    /// cluster spans the whole cycle).
    pub fn height(&self) -> f64 {
        self.height
    }
    /// Samples of the cycle inside the cluster.
    pub fn samples(&self) -> usize {
        self.nodes
    }
    /// Cluster-level p.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// Permutation inference: the cluster integral (Σ of |t| − t* by trapezoids).
    pub fn metric(&self) -> Option<f64> {
        self.metric
    }
    /// Touches 0 % or 100 % of the cycle.
    pub fn touches_end(&self, samples: usize) -> bool {
        self.start == 0.0 || self.end == (samples - 1) as f64
    }
}

/// An SPM{t} with its inference.
#[derive(Debug, Clone, PartialEq)]
pub struct SpmInference {
    design: SpmDesign,
    t: Vec<f64>,
    df: f64,
    fwhm: f64,
    resels: [f64; 2],
    alpha: Alpha,
    tails: Tails,
    method: Method,
    permutations: Option<u64>,
    exhaustive: Option<bool>,
    seed: Option<u64>,
    threshold: f64,
    clusters: Vec<Cluster>,
    note: Option<String>,
}

impl SpmInference {
    /// The design.
    pub fn design(&self) -> SpmDesign {
        self.design
    }
    /// t at every sample.
    pub fn t(&self) -> &[f64] {
        &self.t
    }
    /// Error degrees of freedom.
    pub fn df(&self) -> f64 {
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
    /// Tails tested.
    pub fn tails(&self) -> Tails {
        self.tails
    }
    /// RFT or permutation.
    pub fn method(&self) -> Method {
        self.method
    }
    /// Permutations behind the inference (all of them, or the Monte-Carlo count);
    /// `None` for RFT.
    pub fn permutations(&self) -> Option<u64> {
        self.permutations
    }
    /// Every permutation enumerated (`Some(true)`), a Monte-Carlo sample
    /// (`Some(false)`); `None` for RFT.
    pub fn exhaustive(&self) -> Option<bool> {
        self.exhaustive
    }
    /// Seed of the Monte-Carlo sample.
    pub fn seed(&self) -> Option<u64> {
        self.seed
    }
    /// Critical threshold t*.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }
    /// Clusters, left to right.
    pub fn clusters(&self) -> &[Cluster] {
        &self.clusters
    }
    /// The small-sample note ([`small_n_note`]): fewer than 5 curves in a group or pairs.
    pub fn note(&self) -> Option<&str> {
        self.note.as_deref()
    }
    /// Why this inference cannot be trusted, if it cannot: random field theory on a
    /// degenerate smoothness estimate ([`SpmWarning::smoothness`]). The numbers are
    /// unchanged (spm1d's); the warning says what they rest on.
    pub fn warning(&self) -> Option<SpmWarning> {
        SpmWarning::smoothness(self.fwhm, self.t.len(), self.method)
    }

    /// Flattened for output (the JSON contract's `spm` object).
    pub fn record(&self) -> SpmRecord {
        SpmRecord {
            design: self.design,
            t: Some(self.t.clone()),
            df: Some([1.0, self.df]),
            fwhm: Some(self.fwhm),
            resels: Some(self.resels),
            alpha: self.alpha.value(),
            two_tailed: self.tails == Tails::Two,
            inference: self.method,
            permutations: self.permutations,
            exhaustive: self.exhaustive,
            seed: self.seed,
            threshold: Some(self.threshold),
            clusters: self.clusters.iter().map(ClusterRecord::from).collect(),
            reason: None,
            fwhm_reason: None,
            note: self.note.clone(),
            warning: self.warning(),
            normality: None,
        }
    }
}

/// One cluster of an [`SpmRecord`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClusterRecord {
    /// % of cycle (interpolated).
    pub start_pct: f64,
    /// % of cycle (interpolated).
    pub end_pct: f64,
    /// Cluster-level p.
    pub p: f64,
    /// Width, % of cycle.
    pub extent_pct: f64,
    /// +1 (t ≥ t*: a above b, positive slope) or −1.
    pub sign: i8,
}

impl From<&Cluster> for ClusterRecord {
    fn from(c: &Cluster) -> Self {
        Self {
            start_pct: c.start_pct(),
            end_pct: c.end_pct(),
            p: c.p(),
            extent_pct: c.extent_pct(),
            sign: c.sign(),
        }
    }
}

/// An SPM{t} and its inference flattened for a report; the statistics are `null`
/// with a `reason` when not computable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpmRecord {
    /// The design of the test.
    pub design: SpmDesign,
    /// t at every sample.
    pub t: Option<Vec<f64>>,
    /// spm1d's `(1, error df)`.
    pub df: Option<[f64; 2]>,
    /// Smoothness, samples.
    pub fwhm: Option<f64>,
    /// Resel counts.
    pub resels: Option<[f64; 2]>,
    /// Significance level.
    pub alpha: f64,
    /// Whether both tails are tested.
    pub two_tailed: bool,
    /// `rft` or `permutation`.
    pub inference: Method,
    /// Permutations behind the inference (`null` for RFT).
    pub permutations: Option<u64>,
    /// Every permutation (`true`) or a seeded Monte-Carlo sample (`false`); `null` for RFT.
    pub exhaustive: Option<bool>,
    /// Seed of the Monte-Carlo sample.
    pub seed: Option<u64>,
    /// Critical threshold t*.
    pub threshold: Option<f64>,
    /// The suprathreshold clusters, in order along the cycle.
    pub clusters: Vec<ClusterRecord>,
    /// Why the statistics are null.
    pub reason: Option<String>,
    /// Why `fwhm` is null (present only then).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fwhm_reason: Option<String>,
    /// `n < 5: 2 pairs; ...` when a group (or the pairs) holds fewer than
    /// [`SMALL_N`](super::SMALL_N) curves (present only then).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Why the result cannot be trusted, in words, with what to do (null when nothing
    /// is wrong): a degenerate smoothness estimate under random field theory, or a
    /// sample with zero variance ([`SpmWarning`]).
    pub warning: Option<SpmWarning>,
    /// When asked: the normality of the design's residuals over the cycle (spm1d's
    /// `normality.k2`, a χ² field inferred by random field theory; [`SpmK2`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normality: Option<FieldRecord>,
}

impl SpmRecord {
    /// The record of an inference, or of why it could not be made.
    pub fn of(
        design: SpmDesign,
        alpha: Alpha,
        tails: Tails,
        method: Method,
        result: &Result<SpmInference, NotComputable>,
    ) -> Self {
        match result {
            Ok(i) => i.record(),
            Err(e) => Self {
                design,
                t: None,
                df: None,
                fwhm: None,
                resels: None,
                alpha: alpha.value(),
                two_tailed: tails == Tails::Two,
                inference: method,
                permutations: None,
                exhaustive: None,
                seed: None,
                threshold: None,
                clusters: Vec::new(),
                reason: Some(e.to_string()),
                fwhm_reason: Some(warning::fwhm_reason(e)),
                note: None,
                warning: SpmWarning::not_computable(e, design),
                normality: None,
            },
        }
    }
}

//! The inference of an SPM{F} (ANOVA, ANCOVA) or SPM{T²} (Hotelling) field and its
//! flattened record: the statistic at every sample, its two degrees of freedom, the
//! smoothness and resels, the threshold and the clusters above it — one shape for
//! every design of the curves JSON's `designs` list.
//!
//! F and T² are non-negative and tested one-tailed (a large value is evidence),
//! as spm1d does (`SPM_F.inference` has no `two_tailed`).

use serde::Serialize;

use super::clusters::RawCluster;
use super::{Method, SpmWarning};
use crate::stats::outcome::NotComputable;
use crate::stats::pointwise::Alpha;

/// The statistic of a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum FieldStat {
    /// Snedecor's F (ANOVA, ANCOVA F-contrast): df = (effect, error).
    F,
    /// Hotelling's T² (several variables' curves together): df = (variables, error).
    T2,
    /// χ² (the D'Agostino–Pearson K² of a design's residuals, spm1d's
    /// `normality.k2`): df = (1, χ² degrees of freedom).
    X2,
}

impl FieldStat {
    /// `F`, `T2` or `X2`.
    pub fn name(self) -> &'static str {
        match self {
            FieldStat::F => "F",
            FieldStat::T2 => "T2",
            FieldStat::X2 => "X2",
        }
    }
}

/// A supra-threshold cluster of an F or T² field (always above the threshold).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FieldCluster {
    /// % of cycle (interpolated to the threshold, as spm1d's `interp=True`).
    pub start_pct: f64,
    /// % of cycle (interpolated).
    pub end_pct: f64,
    /// Cluster-level p.
    pub p: f64,
    /// Width, % of cycle.
    pub extent_pct: f64,
}

impl FieldCluster {
    pub(crate) fn new(raw: &RawCluster, q: usize, p: f64) -> Self {
        let scale = 100.0 / (q - 1) as f64;
        Self {
            start_pct: raw.start() * scale,
            end_pct: raw.end() * scale,
            p,
            extent_pct: raw.extent() * scale,
        }
    }
}

/// An F or T² field with its inference.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldInference {
    pub(crate) stat: FieldStat,
    pub(crate) z: Vec<f64>,
    pub(crate) df: [f64; 2],
    pub(crate) fwhm: f64,
    pub(crate) resels: [f64; 2],
    pub(crate) alpha: Alpha,
    pub(crate) method: Method,
    pub(crate) permutations: Option<u64>,
    pub(crate) exhaustive: Option<bool>,
    pub(crate) seed: Option<u64>,
    pub(crate) threshold: f64,
    pub(crate) clusters: Vec<FieldCluster>,
}

impl FieldInference {
    /// F or T².
    pub fn stat(&self) -> FieldStat {
        self.stat
    }
    /// The statistic at every sample.
    pub fn z(&self) -> &[f64] {
        &self.z
    }
    /// Degrees of freedom `[df1, df2]` (effect and error; for T²: variables and error).
    pub fn df(&self) -> [f64; 2] {
        self.df
    }
    /// Smoothness (FWHM, samples).
    pub fn fwhm(&self) -> f64 {
        self.fwhm
    }
    /// Resel counts `(R0, R1)`.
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
    /// Permutations behind the inference (`None` for RFT).
    pub fn permutations(&self) -> Option<u64> {
        self.permutations
    }
    /// Critical threshold (F* or T²*).
    pub fn threshold(&self) -> f64 {
        self.threshold
    }
    /// Clusters, left to right.
    pub fn clusters(&self) -> &[FieldCluster] {
        &self.clusters
    }
    /// Random field theory on a degenerate smoothness ([`SpmWarning::smoothness`]).
    pub fn warning(&self) -> Option<SpmWarning> {
        SpmWarning::smoothness(self.fwhm, self.z.len(), self.method)
    }

    /// Flattened for output (the `spm` object of a `designs` entry).
    pub fn record(&self) -> FieldRecord {
        FieldRecord {
            stat: self.stat,
            z: Some(self.z.clone()),
            df: Some(self.df),
            fwhm: Some(self.fwhm),
            resels: Some(self.resels),
            alpha: self.alpha.value(),
            threshold: Some(self.threshold),
            inference: self.method,
            permutations: self.permutations,
            exhaustive: self.exhaustive,
            seed: self.seed,
            clusters: self.clusters.clone(),
            reason: None,
            warning: self.warning(),
            note: None,
        }
    }
}

/// An F or T² field and its inference flattened for a report: the `spm` object of
/// each entry of the curves JSON's `designs` list. The statistics are `null` with a
/// `reason` when not computable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldRecord {
    /// `F` or `T2`.
    pub stat: FieldStat,
    /// The statistic at every sample (0, 1, …, 100 % of the cycle).
    pub z: Option<Vec<f64>>,
    /// `[df1, df2]`: effect (or variables) and error degrees of freedom.
    pub df: Option<[f64; 2]>,
    /// Smoothness of the residuals, samples.
    pub fwhm: Option<f64>,
    /// Resel counts `(R0, R1)`.
    pub resels: Option<[f64; 2]>,
    /// Significance level.
    pub alpha: f64,
    /// Critical threshold.
    pub threshold: Option<f64>,
    /// `rft` or `permutation`.
    pub inference: Method,
    /// Permutations behind the inference (`null` for RFT).
    pub permutations: Option<u64>,
    /// Every permutation (`true`) or a seeded Monte-Carlo sample (`false`); `null` for RFT.
    pub exhaustive: Option<bool>,
    /// Seed of the Monte-Carlo sample.
    pub seed: Option<u64>,
    /// The suprathreshold clusters, in order along the cycle.
    pub clusters: Vec<FieldCluster>,
    /// Why the statistics are null.
    pub reason: Option<String>,
    /// Why the result cannot be trusted (degenerate smoothness under RFT), with what
    /// to do; null when nothing is wrong.
    pub warning: Option<SpmWarning>,
    /// What the reader should know about the model (an ANCOVA's covariate left out
    /// because it carries no information); present only then.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl FieldRecord {
    /// The record of an inference, or of why it could not be made.
    pub fn of(
        stat: FieldStat,
        alpha: Alpha,
        method: Method,
        result: &Result<FieldInference, NotComputable>,
    ) -> Self {
        match result {
            Ok(i) => i.record(),
            Err(e) => Self::not_computable(stat, alpha, method, e.to_string()),
        }
    }

    /// The record of a field that could not be computed, for `reason`.
    pub fn not_computable(stat: FieldStat, alpha: Alpha, method: Method, reason: String) -> Self {
        Self {
            stat,
            z: None,
            df: None,
            fwhm: None,
            resels: None,
            alpha: alpha.value(),
            threshold: None,
            inference: method,
            permutations: None,
            exhaustive: None,
            seed: None,
            clusters: Vec::new(),
            reason: Some(reason),
            warning: None,
            note: None,
        }
    }
}

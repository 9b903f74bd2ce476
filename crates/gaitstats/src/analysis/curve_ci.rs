//! The simultaneous confidence band of a t design's mean difference over the gait
//! cycle (spm1d's `ci_twosample` between groups, `ci_pairedsample` within pairs),
//! when the study asks it (`ci = true` on the comparison): a − b ± h* at every
//! sample, h* from the two-tailed RFT threshold t* of the matching SPM{t}, so the
//! whole band covers the true mean difference with probability 1 − α. Where the
//! band leaves 0, the SPM{t} (with RFT) has a cluster.
//!
//! The two-sample band is spm1d's `equal_var=True` band (pooled SD) also when the
//! comparison's SPM{t} is Welch's: spm1d has no unequal-variance band.

use serde::Serialize;

use crate::stats::spm::{CiKind, SpmCi};
use crate::stats::{Alpha, NotComputable};

/// The band of a curve comparison's mean difference a − b (the `ci` object of a
/// `variables` entry or a paired `designs` entry).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveCi {
    /// `two_sample` (`ci_twosample`) or `paired_sample` (`ci_pairedsample`).
    pub kind: CiKind,
    /// The band is 100(1 − alpha) %.
    pub alpha: f64,
    /// The two-tailed RFT threshold t* the half-width comes from (null: not computable).
    pub threshold: Option<f64>,
    /// The mean difference a − b at every sample (0, 1, …, 100 % of the cycle), in
    /// the variable's unit.
    pub mean_difference: Option<Vec<f64>>,
    /// The band's lower limit at every sample.
    pub lower: Option<Vec<f64>>,
    /// The band's upper limit at every sample.
    pub upper: Option<Vec<f64>>,
    /// Whether the band leaves 0 somewhere (spm1d's `h0reject`: the SPM{t} with RFT
    /// has a cluster).
    pub h0reject: Option<bool>,
    /// Why the band is null.
    pub reason: Option<String>,
}

impl CurveCi {
    /// The record of a band, or of why it could not be computed.
    pub fn of(kind: CiKind, alpha: Alpha, band: Result<SpmCi, NotComputable>) -> Self {
        match band {
            Ok(b) => Self {
                kind,
                alpha: alpha.value(),
                threshold: Some(b.threshold),
                mean_difference: Some(b.ci.centre),
                lower: Some(b.ci.lower),
                upper: Some(b.ci.upper),
                h0reject: b.h0reject,
                reason: None,
            },
            Err(e) => Self::not_computable(kind, alpha, e.to_string()),
        }
    }

    /// A band that could not be computed, for `reason`.
    pub fn not_computable(kind: CiKind, alpha: Alpha, reason: String) -> Self {
        Self {
            kind,
            alpha: alpha.value(),
            threshold: None,
            mean_difference: None,
            lower: None,
            upper: None,
            h0reject: None,
            reason: Some(reason),
        }
    }
}

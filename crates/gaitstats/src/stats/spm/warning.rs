//! When an SPM{t} cannot be trusted, in words: the reason and what to do.
//!
//! Two cases, both where spm1d gives (or refuses) the same numbers without a word:
//!
//! - **Degenerate smoothness** (random field theory only). The FWHM is estimated from
//!   the residuals' gradients along the cycle. When every residual curve is constant
//!   along the cycle (each curve differs from its group's mean — or each pair's
//!   difference from the mean difference — by a constant offset) the gradients are
//!   float rounding and the FWHM is absurd (1e12 samples and more). The field then
//!   holds a vanishing number of resels, t* falls to that of a single t-test, and a
//!   cluster over the whole cycle is that one test of the offset. The criterion: the
//!   FWHM exceeds [`DEGENERATE_FWHM_FACTOR`] times the field's length (Q − 1 samples,
//!   the whole cycle), i.e. the field holds fewer than 0.1 resels. Smooth gait
//!   curves give FWHM of 5–65 % of the cycle; no gait signal is smoother than ten
//!   cycles. Permutation inference does not use the smoothness and gets no warning.
//! - **Zero variance at a sample**: every curve (or every pair's difference) has the
//!   same value there, so t is undefined; the statistic is null with the `reason`,
//!   and the warning says what this usually means.

use serde::Serialize;

use super::super::outcome::{small_sample_note, Input, NotComputable, NoteWording};
use super::{Method, SpmDesign};

/// The small-sample note of an SPM{t} on `counts` curves (legs or patients per group,
/// or pairs): `None` from [`SMALL_N`](super::super::SMALL_N) curves per group on, else
/// e.g. `n < 5: 2 pairs; an SPM{t} on so few curves rests on ...`. Both inferences get
/// it: random field theory's smoothness estimate and a permutation distribution are
/// as fragile as a scalar test on so few curves.
pub fn small_n_note(design: SpmDesign, counts: &[usize]) -> Option<String> {
    let labelled: Vec<(Input, usize)> = match (design, counts) {
        (SpmDesign::TwoSample, [a, b]) => vec![(Input::GroupA, *a), (Input::GroupB, *b)],
        (SpmDesign::Paired | SpmDesign::Regression, [n]) => vec![(Input::Pairs, *n)],
        (_, [n, ..]) => vec![(Input::Values, *n)],
        _ => return None,
    };
    small_sample_note(
        &labelled,
        NoteWording::Counts(Some(
            "the smoothness, t* and cluster p rest on so few curves that a cluster may be one \
             curve's shape; read with caution",
        )),
    )
}

/// Why an [`SpmRecord`](super::SpmRecord)'s `fwhm` is null, given why its statistics are:
/// the FWHM is estimated from the residuals of the fitted design, so without a fit
/// (zero variance at a sample, too few curves, a missing group) there is none.
pub fn fwhm_reason(error: &NotComputable) -> String {
    match error {
        NotComputable::ZeroVarianceAt { .. } => format!(
            "no FWHM: the smoothness is estimated from the residual curves, and with {error} \
             the design is not fitted (constant curves have no residuals to be smooth)"
        ),
        _ => format!(
            "no FWHM: the smoothness is estimated from the residual curves of the fitted \
             design, which was not fitted ({error})"
        ),
    }
}

/// The FWHM, in multiples of the field's length (Q − 1 samples), above which the
/// smoothness estimate is degenerate (the field holds fewer than 1/10 resel).
pub const DEGENERATE_FWHM_FACTOR: f64 = 10.0;

/// What is wrong with an SPM{t}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SpmWarningKind {
    /// The residuals are constant along the cycle: the FWHM is beyond any meaningful
    /// value, and random field theory's t* and cluster p rest on it.
    DegenerateSmoothness,
    /// A sample where every curve (or pair's difference) is the same: t undefined.
    ZeroVariance,
}

/// Why an SPM{t} cannot be trusted, and what to do: the `warning` of the JSON's
/// `spm` object, printed in the tables' note and on the figure.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SpmWarning {
    /// What is wrong.
    pub kind: SpmWarningKind,
    /// The reason, in words, with the number behind it.
    pub reason: String,
    /// What to do instead.
    pub what_to_do: String,
}

impl SpmWarning {
    /// The warning of random field theory on smoothness `fwhm` (samples) over `q`
    /// samples, when the FWHM exceeds [`DEGENERATE_FWHM_FACTOR`] × (q − 1); `None`
    /// otherwise and for permutation inference (which does not use the smoothness).
    pub fn smoothness(fwhm: f64, q: usize, method: Method) -> Option<SpmWarning> {
        let length = q.saturating_sub(1).max(1) as f64;
        if method != Method::Rft || fwhm <= DEGENERATE_FWHM_FACTOR * length {
            return None;
        }
        let pct = fwhm * 100.0 / length;
        Some(SpmWarning {
            kind: SpmWarningKind::DegenerateSmoothness,
            reason: format!(
                "degenerate smoothness: FWHM = {pct:.3e} % of the cycle, more than {DEGENERATE_FWHM_FACTOR} \
                 times the whole cycle; the residual curves are constant along the cycle (each differs \
                 from its mean by a constant offset), so random field theory's t* and cluster p rest \
                 on a field of {:.1e} resels and amount to a single t-test of that offset",
                length / fwhm
            ),
            what_to_do: "read the scalar comparison of a window mean (analyze) instead, or infer by \
                 permutations (--method spm-perm), which do not use the smoothness; curves that differ \
                 only by a constant per leg are typical of synthetic data or of curves offset per trial"
                .to_owned(),
        })
    }

    /// The warning of an SPM{t} that could not be computed because a sample has zero
    /// variance (`None` for any other reason, which the `reason` says alone).
    pub fn not_computable(error: &NotComputable, design: SpmDesign) -> Option<SpmWarning> {
        let NotComputable::ZeroVarianceAt { what, sample } = error else {
            return None;
        };
        let (who, usual) = match (design, what) {
            (SpmDesign::Paired, Input::Pairs) => (
                "every pair's difference a − b",
                "the two curves of each pair are identical there (often 0: a variable the \
                 condition does not change, as in synthetic data, or one trial entered as both)",
            ),
            _ => (
                "every curve of the input",
                "a variable fixed at that sample (e.g. set to 0 by the processing)",
            ),
        };
        Some(SpmWarning {
            kind: SpmWarningKind::ZeroVariance,
            reason: format!(
                "zero variance: {who} is the same at sample {sample} ({sample} % of the cycle on \
                 the 101-sample grid), so t is undefined there and no SPM{{t}} is computed (spm1d \
                 refuses such data too); usually {usual}"
            ),
            what_to_do: "check the curves of this variable in both inputs; if they truly do not \
                 differ, there is nothing to test over the cycle: compare a window mean (analyze), \
                 where the scalar test says so"
                .to_owned(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_criterion_is_ten_cycles_and_rft_only() {
        // 101 samples: the field is 100 samples long.
        assert!(SpmWarning::smoothness(1000.0, 101, Method::Rft).is_none());
        let w = SpmWarning::smoothness(1000.1, 101, Method::Rft).expect("degenerate");
        assert_eq!(w.kind, SpmWarningKind::DegenerateSmoothness);
        assert!(w.reason.contains("1.000e3 % of the cycle"), "{}", w.reason);
        assert!(SpmWarning::smoothness(1e15, 101, Method::Permutation).is_none());
    }
}

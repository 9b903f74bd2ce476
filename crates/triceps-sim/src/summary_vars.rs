//! The model values a summary reads: which start postures make up "stance", which
//! six proximal angles it reports, and how small a change has no direction. The one
//! home of these choices for `gait-study`'s summary and the sensitivity study.

/// The stance-phase start postures the model's "stance" effect averages over (the
/// weight-bearing phases from initial contact to pre-swing; toe-off is the
/// transition to swing, standing and crouch are reported on their own).
pub const STANCE_POSTURES: [&str; 5] = [
    "initial_contact",
    "loading_response",
    "mid_stance",
    "late_stance",
    "preswing",
];

/// The summary's six proximal variables (model angle names, [`crate::Angles::NAMES`]).
pub const SUMMARY_VARIABLES: [&str; 6] = [
    "pelvic_retraction",
    "hip_internal_rotation",
    "hip_adduction",
    "hip_extension",
    "pelvic_obliquity",
    "pelvic_anterior_tilt",
];

/// A model change (a stance mean) smaller than this has no direction: the summary's
/// "no clear effect" (deg).
pub const NO_EFFECT_DEG: f64 = 0.05;

//! The tolerance policy of [`stats`](super): the accuracy every statistic is
//! validated to against scipy (`tests/reference/stats_reference.py`, values in
//! `tests/reference/stats_expected.json`, checked by `tests/stats_reference.rs`).

/// Relative agreement with scipy for every statistic (rho, t, df, CI bounds, means,
/// SD, SEM, Hedges' g, adjusted p): `|rust − scipy| ≤ 1e-10 · |scipy|`.
pub const REFERENCE_RELATIVE: f64 = 1e-10;

/// p-values below this are compared in absolute terms ([`P_ABSOLUTE`]) instead of
/// relative ones: far-tail p-values (1e-30) carry no clinical meaning in their
/// tenth digit.
pub const P_SMALL: f64 = 1e-10;

/// Absolute agreement for p-values below [`P_SMALL`].
pub const P_ABSOLUTE: f64 = 1e-12;

/// True when `actual` matches the scipy value `expected` under this policy for a
/// p-value.
pub fn p_matches(actual: f64, expected: f64) -> bool {
    if expected < P_SMALL {
        (actual - expected).abs() <= P_ABSOLUTE
    } else {
        relative_matches(actual, expected)
    }
}

/// True when `actual` matches `expected` to [`REFERENCE_RELATIVE`] (exact match for 0).
pub fn relative_matches(actual: f64, expected: f64) -> bool {
    if actual == expected {
        return true;
    }
    (actual - expected).abs() <= REFERENCE_RELATIVE * expected.abs()
}

/// SPM{t} against spm1d (`tests/reference/spm_reference.py`): t and the
/// degrees of freedom to 1e-10 relative (the same GLM, summed in another order).
pub const SPM_T_RELATIVE: f64 = 1e-10;

/// SPM smoothness (FWHM) and resel counts against spm1d: 1e-8 relative (a mean of
/// square roots of gradient ratios).
pub const SPM_FWHM_RELATIVE: f64 = 1e-8;

/// RFT threshold t* and cluster heights against spm1d: 1e-6 relative. spm1d finds
/// t* with Nelder–Mead to `xtol = 1e-9`; gaitstats bisects to the last bit.
pub const SPM_THRESHOLD_RELATIVE: f64 = 1e-6;

/// RFT cluster p against spm1d: 1e-6 relative (below [`P_SMALL`]: [`P_ABSOLUTE`]).
pub const SPM_P_RELATIVE: f64 = 1e-6;

/// Cluster ends against spm1d: 1e-6 % of the cycle.
pub const SPM_ENDPOINT_PCT: f64 = 1e-6;

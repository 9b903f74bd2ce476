//! The repeated-measures correlation (Bakdash & Marusich 2017): the common
//! within-patient association of x and y when a patient gives several observations
//! (two legs, several visits), equal to pingouin's `rm_corr`.
//!
//! * **r**: the ANCOVA `y ~ patient + x`; with x̃, ỹ the values centred on their
//!   patient's means, `r = Σx̃ỹ / √(Σx̃² Σỹ²)` (= sign(β)·√(SS_x / (SS_x + SS_error))).
//! * **df** = N − k − 1 (N observations, k patients); **p** from Student's t,
//!   `t = r √(df / (1 − r²))` (the ANCOVA's F test of x).
//! * **95 % CI** by Fisher's z with n = df + 2 as pingouin 0.7 computes it:
//!   `tanh(atanh(r) ± 1.959964 / √(df − 1))` (pingouin rounds the interval to two
//!   decimals; gaitkit does not).
//!
//! Not computable: fewer than 3 patients (pingouin's rule), df < 2, a non-finite
//! value, x or y constant within every patient.
//!
//! ```
//! use gaitstats::stats::rmcorr::rmcorr;
//!
//! // Three patients, two legs each: within each patient y rises with x.
//! let x = [1.0, 2.0, 5.0, 7.0, 3.0, 3.5];
//! let y = [10.0, 11.0, 4.0, 6.5, 8.0, 8.2];
//! let patient = [0, 0, 1, 1, 2, 2];
//! let r = rmcorr(&x, &y, &patient).unwrap();
//! assert_eq!((r.n, r.n_patients, r.df), (6, 3, 2.0));
//! assert!((r.r - 0.986).abs() < 1e-3); // 3.05 / √(2.625 · 3.645), by hand
//! ```

use std::collections::BTreeMap;

use super::dist::{normal_upper_quantile, t_two_sided_p_xy};
use super::CONFIDENCE_LEVEL;

/// A repeated-measures correlation.
#[derive(Debug, Clone, PartialEq)]
pub struct Rmcorr {
    /// The correlation.
    pub r: f64,
    /// N − k − 1.
    pub df: f64,
    /// Two-sided p.
    pub p: f64,
    /// Lower bound of the 95 % CI.
    pub ci_low: f64,
    /// Upper bound.
    pub ci_high: f64,
    /// Observations.
    pub n: usize,
    /// Patients.
    pub n_patients: usize,
}

/// Why a repeated-measures correlation is undefined.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RmcorrError {
    /// x, y and the patients of different lengths.
    #[error("x, y and patient have {x}, {y} and {patient} values")]
    Lengths {
        /// Length of x.
        x: usize,
        /// Length of y.
        y: usize,
        /// Length of patient.
        patient: usize,
    },
    /// Fewer than 3 patients.
    #[error("too few patients for rmcorr: {0}, at least 3 needed")]
    TooFewPatients(usize),
    /// df = N − k − 1 below 2.
    #[error("too few repeated observations for rmcorr: df = N − k − 1 = {df} ({n} observations of {k} patients), at least 2 needed")]
    TooFewRepeats {
        /// N − k − 1.
        df: i64,
        /// Observations.
        n: usize,
        /// Patients.
        k: usize,
    },
    /// A NaN or infinite value.
    #[error("non-finite value {0}")]
    NonFinite(f64),
    /// x or y does not vary within any patient.
    #[error("{0} is constant within every patient: no within-patient association")]
    NoWithinVariance(&'static str),
}

/// The repeated-measures correlation of `x` and `y`, observation i of patient
/// `patient[i]`.
pub fn rmcorr(x: &[f64], y: &[f64], patient: &[usize]) -> Result<Rmcorr, RmcorrError> {
    if x.len() != y.len() || x.len() != patient.len() {
        return Err(RmcorrError::Lengths {
            x: x.len(),
            y: y.len(),
            patient: patient.len(),
        });
    }
    if let Some(v) = x.iter().chain(y).find(|v| !v.is_finite()) {
        return Err(RmcorrError::NonFinite(*v));
    }
    let mut by: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (i, p) in patient.iter().enumerate() {
        by.entry(*p).or_default().push(i);
    }
    let (n, k) = (x.len(), by.len());
    if k < 3 {
        return Err(RmcorrError::TooFewPatients(k));
    }
    let df = n as i64 - k as i64 - 1;
    if df < 2 {
        return Err(RmcorrError::TooFewRepeats { df, n, k });
    }
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for idx in by.values() {
        let m = idx.len() as f64;
        let mx = idx.iter().map(|&i| x[i]).sum::<f64>() / m;
        let my = idx.iter().map(|&i| y[i]).sum::<f64>() / m;
        for &i in idx {
            let (dx, dy) = (x[i] - mx, y[i] - my);
            sxy += dx * dy;
            sxx += dx * dx;
            syy += dy * dy;
        }
    }
    if sxx <= 0.0 {
        return Err(RmcorrError::NoWithinVariance("x"));
    }
    if syy <= 0.0 {
        return Err(RmcorrError::NoWithinVariance("y"));
    }
    let r = (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0);
    let dff = df as f64;
    // t² / (df + t²) = r², df / (df + t²) = 1 − r²; the residual share computed
    // from the sums so that it keeps its digits when |r| is near 1.
    let resid = (syy - sxy * sxy / sxx).max(0.0) / syy;
    let p = t_two_sided_p_xy(resid, r * r, dff).unwrap_or(if r.abs() == 1.0 { 0.0 } else { 1.0 });
    let crit = normal_upper_quantile((1.0 - CONFIDENCE_LEVEL) / 2.0).unwrap_or(1.959963984540054);
    let se = 1.0 / (dff - 1.0).sqrt();
    let z = r.atanh();
    let (ci_low, ci_high) = if r.abs() == 1.0 {
        (r, r)
    } else {
        ((z - crit * se).tanh(), (z + crit * se).tanh())
    };
    Ok(Rmcorr {
        r,
        df: dff,
        p,
        ci_low,
        ci_high,
        n,
        n_patients: k,
    })
}

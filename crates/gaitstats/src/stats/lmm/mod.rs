//! Linear mixed models for two legs (and repeated visits or conditions) per patient:
//! `value ~ factor + (1 | patient)`, with a leg-within-patient intercept
//! (`(1 | patient/side)` in lme4's words) when some leg has more than one
//! observation, fitted by REML; the factor's effect a − b with Satterthwaite's
//! degrees of freedom, equal to R's lme4 + lmerTest.
//!
//! * **Fit.** The relative standard deviations θ = (σ_patient/σ[, σ_leg/σ]) minimise
//!   the profiled REML deviance (lme4's criterion)
//!   `d(θ) = log|V| + log|X'V⁻¹X| + (n − p)(1 + ln(2π r²/(n − p)))`, V the
//!   observations' covariance over σ², r² the generalised residual sum of squares,
//!   p = 2 fixed effects; then β is the GLS estimate and σ² = r²/(n − p).
//! * **Satterthwaite df** as lmerTest computes them: with φ = (θ, σ), A = 2 H⁻¹ the
//!   asymptotic covariance of φ (H the Hessian of the REML deviance at φ̂) and g the
//!   gradient of var(β̂_factor) = σ²[(X'V⁻¹X)⁻¹]₂₂ in φ, `df = 2 var² / (g'Ag)`
//!   (finite differences with Richardson extrapolation).
//! * **Singular fits**: a variance estimated at 0 is reported as 0, with
//!   `converged = false` and the reason; the estimate, SE and df are those of the
//!   fit at the boundary, as lmerTest reports them.
//!
//! ```
//! use gaitstats::stats::lmm::{fit, Observation};
//!
//! // Three patients, two legs each, one leg in a and one in b.
//! let v = [(10.0, 7.0), (14.0, 12.5), (9.0, 5.0)];
//! let obs: Vec<Observation> = v
//!     .iter()
//!     .enumerate()
//!     .flat_map(|(p, &(a, b))| {
//!         [
//!             Observation { value: a, in_a: true, patient: p, leg: 2 * p },
//!             Observation { value: b, in_a: false, patient: p, leg: 2 * p + 1 },
//!         ]
//!     })
//!     .collect();
//! let m = fit(&obs).unwrap();
//! // Balanced pairs: the estimate is the mean difference, as the paired t-test's.
//! assert!((m.estimate - 8.5 / 3.0).abs() < 1e-9);
//! assert_eq!((m.n, m.n_patients, m.variance_leg), (6, 3, None));
//! ```

mod optimize;
mod reml;

use std::collections::BTreeMap;

use nalgebra::DMatrix;
use serde::Serialize;

use super::dist::{t_two_sided_p, t_upper_quantile};
use super::CONFIDENCE_LEVEL;
use reml::{Block, Model, P};

/// One observation: its value, its level of the factor (a or b), its patient and its
/// leg (any numbers; legs are distinct across patients).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// The value (deg, N·m/kg, …).
    pub value: f64,
    /// Level a of the factor (differences are a − b).
    pub in_a: bool,
    /// The patient.
    pub patient: usize,
    /// The leg (patient and side).
    pub leg: usize,
}

/// Why a mixed model could not be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NotFitted {
    /// A level of the factor has no observation.
    #[error("no observation in {0}")]
    EmptyLevel(&'static str),
    /// Fewer than three observations or two patients.
    #[error("too few observations for a mixed model: {n} observations of {patients} patients (at least 3 of 2 needed)")]
    TooFew {
        /// Observations.
        n: usize,
        /// Patients.
        patients: usize,
    },
    /// A NaN or infinite value.
    #[error("non-finite value {0} among the observations")]
    NonFinite(f64),
    /// The model fits the data exactly (no residual variance).
    #[error("zero residual variance: the model reproduces every observation")]
    ZeroResidual,
    /// A numerical routine failed (defensive).
    #[error("numerical failure: {0}")]
    Numerical(&'static str),
}

/// The fit of `value ~ factor + (1 | patient)` (+ `(1 | patient:leg)`).
#[derive(Debug, Clone, PartialEq)]
pub struct MixedModel {
    /// The factor's effect a − b.
    pub estimate: f64,
    /// Its standard error.
    pub se: f64,
    /// Satterthwaite's degrees of freedom (`None` when the Hessian of the criterion
    /// is not positive definite; `reason` says so).
    pub df: Option<f64>,
    /// estimate / se.
    pub t: f64,
    /// Two-sided p on `df`.
    pub p: Option<f64>,
    /// 95 % CI of the estimate on `df`.
    pub ci_low: Option<f64>,
    /// Upper bound.
    pub ci_high: Option<f64>,
    /// Between-patient variance σ²_patient.
    pub variance_patient: f64,
    /// Between-leg (within-patient) variance σ²_leg, when the leg term is fitted.
    pub variance_leg: Option<f64>,
    /// Residual variance σ².
    pub variance_residual: f64,
    /// σ²_patient / (σ²_patient + σ²_leg + σ²).
    pub icc: f64,
    /// Observations.
    pub n: usize,
    /// Observations in a.
    pub n_a: usize,
    /// Observations in b.
    pub n_b: usize,
    /// Patients.
    pub n_patients: usize,
    /// False for a singular fit (a variance at 0) or a search that did not converge.
    pub converged: bool,
    /// Why `converged` is false, or why `df` is missing.
    pub reason: Option<String>,
    /// The REML criterion at the optimum (lme4's `REMLcrit`).
    pub reml_criterion: f64,
}

/// The JSON keys a mixed model adds to a comparison record (the shared ones: `t`,
/// `df`, `p`, `ci_low`, `ci_high` are the record's own).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixedRecord {
    /// The model, in lme4's formula: `value ~ factor + (1 | patient)` or
    /// `value ~ factor + (1 | patient/side)`.
    pub model: &'static str,
    /// The factor's effect a − b.
    pub estimate: Option<f64>,
    /// Its standard error.
    pub se: Option<f64>,
    /// Between-patient variance.
    pub variance_patient: Option<f64>,
    /// Between-leg variance (only with the leg term).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub variance_leg: Option<f64>,
    /// Residual variance.
    pub variance_residual: Option<f64>,
    /// Intra-class correlation of the patient.
    pub icc: Option<f64>,
    /// Observations.
    pub n: usize,
    /// Patients.
    pub n_patients: usize,
    /// False for a singular fit or a search that did not converge (null when the
    /// model could not be fitted).
    pub converged: Option<bool>,
    /// Why `converged` is false.
    pub convergence: Option<String>,
}

/// The formula of the model without the leg term.
pub const MODEL_PATIENT: &str = "value ~ factor + (1 | patient)";
/// The formula of the model with the leg term.
pub const MODEL_PATIENT_LEG: &str = "value ~ factor + (1 | patient/side)";

/// Whether the observations need the leg-within-patient term: some leg has more than
/// one observation (repeated conditions or visits of the same leg) and some patient
/// more than one leg (when every patient has one leg, the patient term is the leg's).
pub fn needs_leg_term(obs: &[Observation]) -> bool {
    let mut count: BTreeMap<usize, usize> = BTreeMap::new();
    let mut legs: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for o in obs {
        *count.entry(o.leg).or_insert(0) += 1;
        let l = legs.entry(o.patient).or_default();
        if !l.contains(&o.leg) {
            l.push(o.leg);
        }
    }
    count.values().any(|&c| c > 1) && legs.values().any(|l| l.len() > 1)
}

impl MixedRecord {
    /// The record of a fit, or of one that failed (`n`, `n_patients` still counted).
    pub fn of(obs: &[Observation], fit: &Result<MixedModel, NotFitted>) -> Self {
        let model = if needs_leg_term(obs) {
            MODEL_PATIENT_LEG
        } else {
            MODEL_PATIENT
        };
        let mut patients: Vec<usize> = obs.iter().map(|o| o.patient).collect();
        patients.sort_unstable();
        patients.dedup();
        match fit {
            Ok(m) => MixedRecord {
                model,
                estimate: Some(m.estimate),
                se: Some(m.se),
                variance_patient: Some(m.variance_patient),
                variance_leg: m.variance_leg,
                variance_residual: Some(m.variance_residual),
                icc: Some(m.icc),
                n: m.n,
                n_patients: m.n_patients,
                converged: Some(m.converged),
                convergence: m.reason.clone(),
            },
            Err(_) => MixedRecord {
                model,
                estimate: None,
                se: None,
                variance_patient: None,
                variance_leg: None,
                variance_residual: None,
                icc: None,
                n: obs.len(),
                n_patients: patients.len(),
                converged: None,
                convergence: None,
            },
        }
    }
}

/// Fits the model to `obs` by REML (see the module documentation).
pub fn fit(obs: &[Observation]) -> Result<MixedModel, NotFitted> {
    if let Some(o) = obs.iter().find(|o| !o.value.is_finite()) {
        return Err(NotFitted::NonFinite(o.value));
    }
    let n_a = obs.iter().filter(|o| o.in_a).count();
    let n_b = obs.len() - n_a;
    if n_a == 0 {
        return Err(NotFitted::EmptyLevel("a"));
    }
    if n_b == 0 {
        return Err(NotFitted::EmptyLevel("b"));
    }
    let mut by_patient: BTreeMap<usize, Vec<&Observation>> = BTreeMap::new();
    for o in obs {
        by_patient.entry(o.patient).or_default().push(o);
    }
    let n = obs.len();
    if n < P + 1 || by_patient.len() < 2 {
        return Err(NotFitted::TooFew {
            n,
            patients: by_patient.len(),
        });
    }
    let blocks = by_patient
        .values()
        .map(|os| {
            let mut legs: Vec<usize> = Vec::new();
            let leg = os
                .iter()
                .map(|o| match legs.iter().position(|&l| l == o.leg) {
                    Some(i) => i,
                    None => {
                        legs.push(o.leg);
                        legs.len() - 1
                    }
                })
                .collect();
            Block {
                y: os.iter().map(|o| o.value).collect(),
                x: os.iter().map(|o| f64::from(u8::from(o.in_a))).collect(),
                leg,
            }
        })
        .collect();
    let model = Model {
        blocks,
        n,
        leg_term: needs_leg_term(obs),
    };
    let k = model.k();
    let profiled = |theta: &[f64]| {
        model
            .sums(theta)
            .map_or(f64::INFINITY, |s| s.profiled(model.n))
    };
    let (theta, searched) = optimize::minimise(&profiled, k);
    let sums = model
        .sums(&theta)
        .ok_or(NotFitted::Numerical("covariance not positive definite"))?;
    let dof = (n - P) as f64;
    let r2 = sums.r2();
    if !r2.is_finite() || r2 <= 1e-300 * sums.ytvy.abs().max(1.0) {
        return Err(NotFitted::ZeroResidual);
    }
    let sigma2 = r2 / dof;
    let sigma = sigma2.sqrt();
    let estimate = sums.beta()[1];
    let var = sigma2 * sums.inv_11();
    let se = var.sqrt();
    let t = estimate / se;

    let names = ["patient", "leg"];
    let mut reasons = Vec::new();
    for (j, th) in theta.iter().enumerate() {
        if *th == 0.0 {
            reasons.push(format!(
                "singular fit: the {} variance is estimated at 0 (the boundary)",
                names[j]
            ));
        } else if *th >= optimize::THETA_MAX * 0.999 {
            reasons.push(format!(
                "the {} variance reached the search bound ({}² times the residual)",
                names[j],
                optimize::THETA_MAX
            ));
        }
    }
    if !searched {
        reasons.push("the REML search did not converge".to_owned());
    }
    let converged = reasons.is_empty();

    let df = satterthwaite(&model, &theta, sigma, var);
    let df = match df {
        Some(d) if d.is_finite() && d > 0.0 => Some(d),
        _ => {
            reasons.push(
                "Satterthwaite's df are undefined: the Hessian of the REML criterion is not positive definite"
                    .to_owned(),
            );
            None
        }
    };
    let p = df.and_then(|d| t_two_sided_p(t, d).ok());
    let q = df.and_then(|d| t_upper_quantile((1.0 - CONFIDENCE_LEVEL) / 2.0, d).ok());
    let variance_patient = theta[0] * theta[0] * sigma2;
    let variance_leg = model.leg_term.then(|| theta[1] * theta[1] * sigma2);
    let total = variance_patient + variance_leg.unwrap_or(0.0) + sigma2;
    Ok(MixedModel {
        estimate,
        se,
        df,
        t,
        p,
        ci_low: q.map(|q| estimate - q * se),
        ci_high: q.map(|q| estimate + q * se),
        variance_patient,
        variance_leg,
        variance_residual: sigma2,
        icc: variance_patient / total,
        n,
        n_a,
        n_b,
        n_patients: by_patient.len(),
        converged,
        reason: (!reasons.is_empty()).then(|| reasons.join("; ")),
        reml_criterion: sums.profiled(n),
    })
}

/// Satterthwaite's df of the factor's effect, as lmerTest: φ = (θ, σ), A = 2 H⁻¹ with
/// H the Hessian of the REML deviance in φ, g the gradient of var(β̂) in φ.
fn satterthwaite(model: &Model, theta: &[f64], sigma: f64, var: f64) -> Option<f64> {
    let k = theta.len();
    let deviance = |phi: &[f64]| {
        model
            .sums(&phi[..k])
            .map_or(f64::INFINITY, |s| s.at_sigma(model.n, phi[k]))
    };
    let mut phi = theta.to_vec();
    phi.push(sigma);
    let h = optimize::hessian(&deviance, &phi);
    let m = k + 1;
    let h = DMatrix::from_fn(m, m, |i, j| h[i][j]);
    let a = h.try_inverse()? * 2.0;
    let mut g = Vec::with_capacity(m);
    for j in 0..k {
        let f = |x: f64| {
            let mut t = theta.to_vec();
            t[j] = x;
            model
                .sums(&t)
                .map_or(f64::NAN, |s| sigma * sigma * s.inv_11())
        };
        g.push(optimize::derivative(&f, theta[j]));
    }
    g.push(2.0 * var / sigma);
    let g = nalgebra::DVector::from_vec(g);
    let gag = (g.transpose() * &a * &g)[(0, 0)];
    (gag > 0.0).then(|| 2.0 * var * var / gag)
}

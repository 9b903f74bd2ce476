//! A percentile confidence interval for Spearman's rho that resamples patients, not
//! legs: each bootstrap sample draws k patients with replacement from the k patients
//! and takes every observation of each patient drawn (a patient drawn twice
//! contributes its legs twice), so that a child's two legs stay together and are
//! never counted as two children.
//!
//! * **Draws**: `samples` bootstrap samples from ChaCha8 seeded with `seed`
//!   (`rand_chacha`'s `seed_from_u64`, portable across platforms).
//! * **Interval**: the 2.5 % and 97.5 % quantiles of the bootstrap rhos, linear
//!   interpolation between order statistics (`numpy.percentile`'s default,
//!   h = (B − 1)·q). Samples whose rho is undefined (every drawn patient with the
//!   same rank of x, say) are left out and counted.
//!
//! ```
//! use gaitstats::stats::cluster_bootstrap::{spearman_ci, ClusterBootstrap};
//!
//! let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
//! let y = [1.5, 2.5, 2.0, 4.5, 4.0, 7.0, 6.5, 8.0];
//! let patient = [0, 0, 1, 1, 2, 2, 3, 3];
//! let ci = spearman_ci(&x, &y, &patient, ClusterBootstrap::default()).unwrap();
//! assert!(ci.low <= ci.high && ci.high <= 1.0);
//! assert_eq!(ci.valid + ci.undefined, 2000);
//! ```

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::outcome::StatsError;
use super::spearman::{spearman, PValue};

/// The settings of the cluster bootstrap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClusterBootstrap {
    samples: u64,
    seed: u64,
}

impl ClusterBootstrap {
    /// Default bootstrap samples: 2000.
    pub const DEFAULT_SAMPLES: u64 = 2000;
    /// Default seed: 20080301 (the permutations' default).
    pub const DEFAULT_SEED: u64 = 20_080_301;

    /// `samples` bootstrap samples (at least 200), drawn with `seed`.
    pub fn new(samples: u64, seed: u64) -> Result<Self, StatsError> {
        if samples < 200 {
            return Err(StatsError::InvalidOption {
                name: "bootstrap_samples",
                value: samples as f64,
                reason: "at least 200 bootstrap samples for a 95 % percentile interval",
            });
        }
        Ok(ClusterBootstrap { samples, seed })
    }

    /// Bootstrap samples.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Seed of the generator.
    pub fn seed(&self) -> u64 {
        self.seed
    }
}

impl Default for ClusterBootstrap {
    fn default() -> Self {
        ClusterBootstrap {
            samples: Self::DEFAULT_SAMPLES,
            seed: Self::DEFAULT_SEED,
        }
    }
}

/// A bootstrap percentile interval.
#[derive(Debug, Clone, PartialEq)]
pub struct BootstrapCi {
    /// The 2.5 % quantile.
    pub low: f64,
    /// The 97.5 % quantile.
    pub high: f64,
    /// Bootstrap samples with a defined rho.
    pub valid: u64,
    /// Bootstrap samples left out (rho undefined).
    pub undefined: u64,
}

/// Why a bootstrap interval is undefined.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BootstrapError {
    /// Fewer than 3 patients.
    #[error("too few patients for a cluster bootstrap: {0}, at least 3 needed")]
    TooFewPatients(usize),
    /// x, y and the patients of different lengths.
    #[error("x, y and patient have different lengths")]
    Lengths,
    /// Too many samples without a defined rho.
    #[error(
        "only {valid} of {samples} bootstrap samples have a defined rho (at least half needed)"
    )]
    TooFewValid {
        /// Samples with a rho.
        valid: u64,
        /// Samples drawn.
        samples: u64,
    },
}

/// The patients' observations, patients in order of their number.
fn clusters(patient: &[usize]) -> Vec<Vec<usize>> {
    let mut by: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (i, p) in patient.iter().enumerate() {
        by.entry(*p).or_default().push(i);
    }
    by.into_values().collect()
}

/// The seeded cluster-bootstrap percentile interval of Spearman's rho.
pub fn spearman_ci(
    x: &[f64],
    y: &[f64],
    patient: &[usize],
    settings: ClusterBootstrap,
) -> Result<BootstrapCi, BootstrapError> {
    if x.len() != y.len() || x.len() != patient.len() {
        return Err(BootstrapError::Lengths);
    }
    let k = clusters(patient).len();
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let draws = (0..settings.samples).map(move |_| (0..k).map(|_| rng.gen_range(0..k)).collect());
    spearman_ci_of_draws(x, y, patient, draws)
}

/// The percentile interval over given draws: each draw lists k indices into the
/// patients (in order of their number). [`spearman_ci`] draws them; a test may give
/// draws made elsewhere.
pub fn spearman_ci_of_draws(
    x: &[f64],
    y: &[f64],
    patient: &[usize],
    draws: impl IntoIterator<Item = Vec<usize>>,
) -> Result<BootstrapCi, BootstrapError> {
    if x.len() != y.len() || x.len() != patient.len() {
        return Err(BootstrapError::Lengths);
    }
    let groups = clusters(patient);
    if groups.len() < 3 {
        return Err(BootstrapError::TooFewPatients(groups.len()));
    }
    let mut rhos = Vec::new();
    let mut samples = 0u64;
    let (mut bx, mut by) = (Vec::with_capacity(x.len()), Vec::with_capacity(x.len()));
    for draw in draws {
        samples += 1;
        bx.clear();
        by.clear();
        for c in draw {
            for &i in &groups[c] {
                bx.push(x[i]);
                by.push(y[i]);
            }
        }
        if let Ok(s) = spearman(&bx, &by, PValue::TApprox) {
            rhos.push(s.rho());
        }
    }
    let valid = rhos.len() as u64;
    if valid == 0 || 2 * valid < samples {
        return Err(BootstrapError::TooFewValid { valid, samples });
    }
    rhos.sort_by(f64::total_cmp);
    Ok(BootstrapCi {
        low: quantile(&rhos, 0.025),
        high: quantile(&rhos, 0.975),
        valid,
        undefined: samples - valid,
    })
}

/// numpy.percentile's linear quantile of sorted values.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

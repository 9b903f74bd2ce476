//! The Gait Deviation Index (GDI) against a lab's own typically developing controls,
//! as defined by Schwartz MH, Rozumalski A. The gait deviation index: a new
//! comprehensive index of gait pathology. Gait Posture 28 (2008) 351–357.
//!
//! - A trial's **gait vector**: the nine GPS angles ([`GPS_VARIABLES`], Plug-in Gait
//!   signs) at 0, 2, …, 100 % of the cycle, variable after variable: 9 × 51 = 459
//!   numbers.
//! - The **feature basis**: the first [`GDI_FEATURES`] right singular vectors of the
//!   uncentred matrix whose rows are the gait vectors of every control trial and of
//!   every included cohort trial.
//! - A trial's **features**: its vector's projections on the basis; its **distance**:
//!   the Euclidean distance of its features to the mean of the control trials'
//!   features.
//! - With μ and σ (ddof 1) of the control trials' ln distances, a trial's
//!   **GDI = 100 − 10 (ln distance − μ) / σ**: the controls score 100 ± 10 by
//!   construction; each 10 points below 100 is one SD further from them.
//! - A leg's GDI is the mean over its trials.
//!
//! A trial with a missing sample in one of the 459 values has no gait vector: it
//! enters neither the basis nor the scores (the counts say how many were used).
//!
//! Instead of the fitted basis, a lab may supply its own ([`GdiBasis`], the file
//! format in [`basis`]): the features are then the projections on it, and the rest
//! (the controls' mean features, μ, σ) is computed as above from the controls.

pub mod basis;

pub use basis::{GdiBasis, ORTHONORMAL_TOLERANCE};

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::indices::GPS_VARIABLES;
use crate::ingest::kinematics::{Kinematics, ReadOptions, TrialCurves};

/// Samples of each variable in a gait vector: 0, 2, …, 100 % of the cycle.
pub const GDI_SAMPLES: usize = 51;

/// Length of a gait vector: 9 variables × 51 samples.
pub const GAIT_VECTOR_LEN: usize = GPS_VARIABLES.len() * GDI_SAMPLES;

/// Features kept (Schwartz & Rozumalski's 15, which reconstruct about 98 % of the
/// gait vectors' variance in their data).
pub const GDI_FEATURES: usize = 15;

/// A trial's gait vector (Plug-in Gait signs), `None` when a sample is missing.
pub fn gait_vector(trial: &TrialCurves) -> Option<Vec<f64>> {
    let mut v = Vec::with_capacity(GAIT_VECTOR_LEN);
    for c in GPS_VARIABLES {
        let curve = trial.column(c);
        for k in 0..GDI_SAMPLES {
            let x = curve[2 * k];
            if !x.is_finite() {
                return None;
            }
            v.push(x);
        }
    }
    Some(v)
}

/// A lab's typically developing controls: every trial of a kinematics table (the
/// format of `kinematics.csv`), each leg and trial one control trial.
#[derive(Debug, Clone)]
pub struct GdiControls {
    path: PathBuf,
    vectors: Vec<Vec<f64>>,
    trials: usize,
    /// A lab's basis, used instead of the fitted one.
    basis: Option<GdiBasis>,
}

impl GdiControls {
    /// Reads the controls' kinematics table. It must have the nine GPS columns and at
    /// least two trials with every sample (σ needs two).
    pub fn read(path: &Path) -> Result<GdiControls> {
        let kin = Kinematics::read_with(
            &[path.to_path_buf()],
            &ReadOptions::default()
                .without_trial_sd()
                .with_trial_curves(),
        )?;
        GdiControls::from_kinematics(path, &kin)
    }

    /// [`GdiControls::read`], with the lab's basis file `basis` (if any) read and
    /// checked ([`GdiBasis::read`]) and used instead of the fitted basis.
    pub fn read_with_basis(path: &Path, basis: Option<&Path>) -> Result<GdiControls> {
        let controls = GdiControls::read(path)?;
        Ok(match basis {
            Some(b) => controls.with_basis(GdiBasis::read(b)?),
            None => controls,
        })
    }

    /// The controls with the lab's basis `basis`: the features are the projections
    /// on it (no basis is fitted).
    pub fn with_basis(mut self, basis: GdiBasis) -> GdiControls {
        self.basis = Some(basis);
        self
    }

    /// The lab's basis, when one was given.
    pub fn basis(&self) -> Option<&GdiBasis> {
        self.basis.as_ref()
    }

    /// The controls of kinematics already read with each trial's curves; `path` names
    /// them in errors and outputs.
    pub fn from_kinematics(path: &Path, kinematics: &Kinematics) -> Result<GdiControls> {
        if let Some(c) = GPS_VARIABLES
            .iter()
            .find(|c| !kinematics.columns().contains(c))
        {
            return Err(Error::Input {
                path: path.to_path_buf(),
                row: Some(1),
                column: Some(c.name().to_owned()),
                value: None,
                reason: "the GDI's controls need the nine GPS angles; this column is missing"
                    .into(),
            });
        }
        let mut vectors = Vec::new();
        let mut trials = 0;
        for leg in kinematics.legs() {
            let Some(ts) = leg.trial_curves() else {
                return Err(Error::file(
                    path,
                    "the controls were read without each trial's curves",
                ));
            };
            trials += ts.len();
            vectors.extend(ts.iter().filter_map(gait_vector));
        }
        if vectors.len() < 2 {
            return Err(Error::file(
                path,
                format!(
                    "the GDI needs at least two control trials with all 459 values (0, 2, …, 100 % of the nine GPS angles); {} of {trials} have them",
                    vectors.len()
                ),
            ));
        }
        Ok(GdiControls {
            path: path.to_path_buf(),
            vectors,
            trials,
            basis: None,
        })
    }

    /// The controls' file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The control trials with a full gait vector.
    pub fn vectors(&self) -> &[Vec<f64>] {
        &self.vectors
    }

    /// The control trials read (with or without a full vector).
    pub fn trials(&self) -> usize {
        self.trials
    }
}

/// The fitted index: the feature basis, the controls' mean features and the μ, σ of
/// their ln distances.
#[derive(Debug, Clone)]
pub struct GdiModel {
    /// 459 × 15, orthonormal columns.
    basis: DMatrix<f64>,
    control_mean: Vec<f64>,
    mu: f64,
    sigma: f64,
    summary: GdiSummary,
}

/// What the GDI was computed from, for outputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GdiSummary {
    /// The controls' file.
    pub controls: String,
    /// Control trials with a full gait vector (those used).
    pub control_trials: usize,
    /// Cohort trials with a full gait vector (in the basis, when it is fitted).
    pub cohort_trials: usize,
    /// The lab's basis file, when the basis was read rather than fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub basis: Option<String>,
    /// Features kept (15).
    pub features: usize,
    /// Mean of the control trials' ln distances.
    pub ln_distance_mean: f64,
    /// SD (ddof 1) of the control trials' ln distances.
    pub ln_distance_sd: f64,
}

impl GdiModel {
    /// Fits the index on the controls' and the cohort's gait vectors (the basis from
    /// both; with the lab's basis of [`GdiControls::with_basis`], that one and the
    /// cohort's vectors unused). `None` when the controls' ln distances have no
    /// spread (all control trials identical).
    pub fn fit(controls: &GdiControls, cohort: &[Vec<f64>]) -> Option<GdiModel> {
        let basis = match &controls.basis {
            Some(b) => b.matrix().clone(),
            None => fitted_basis(controls, cohort)?,
        };
        let k = basis.ncols();
        let features = |v: &[f64]| -> Vec<f64> {
            (0..k)
                .map(|j| basis.column(j).iter().zip(v).map(|(b, x)| b * x).sum())
                .collect()
        };
        let control_features: Vec<Vec<f64>> =
            controls.vectors.iter().map(|v| features(v)).collect();
        let n = control_features.len() as f64;
        let control_mean: Vec<f64> = (0..k)
            .map(|j| control_features.iter().map(|f| f[j]).sum::<f64>() / n)
            .collect();
        let ln_d: Vec<f64> = control_features
            .iter()
            .map(|f| distance(f, &control_mean).ln())
            .collect();
        let mu = ln_d.iter().sum::<f64>() / n;
        let sigma = (ln_d.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        if !(sigma.is_finite() && sigma > 0.0) {
            return None;
        }
        Some(GdiModel {
            basis,
            control_mean,
            mu,
            sigma,
            summary: GdiSummary {
                controls: controls.path.display().to_string(),
                control_trials: controls.vectors.len(),
                cohort_trials: cohort.len(),
                basis: controls
                    .basis
                    .as_ref()
                    .map(|b| b.path().display().to_string()),
                features: k,
                ln_distance_mean: mu,
                ln_distance_sd: sigma,
            },
        })
    }

    /// The GDI of one gait vector.
    pub fn score(&self, vector: &[f64]) -> f64 {
        let f: Vec<f64> = (0..self.basis.ncols())
            .map(|j| {
                self.basis
                    .column(j)
                    .iter()
                    .zip(vector)
                    .map(|(b, x)| b * x)
                    .sum()
            })
            .collect();
        let d = distance(&f, &self.control_mean);
        100.0 - 10.0 * (d.ln() - self.mu) / self.sigma
    }

    /// The mean GDI of `trials` (those with a full gait vector); `None` when none has.
    pub fn leg(&self, trials: &[TrialCurves]) -> Option<f64> {
        let scores: Vec<f64> = trials
            .iter()
            .filter_map(gait_vector)
            .map(|v| self.score(&v))
            .collect();
        (!scores.is_empty()).then(|| scores.iter().sum::<f64>() / scores.len() as f64)
    }

    /// What the index was computed from.
    pub fn summary(&self) -> &GdiSummary {
        &self.summary
    }

    /// The basis the features are projections on (459 × k, orthonormal columns).
    pub fn basis(&self) -> &DMatrix<f64> {
        &self.basis
    }

    /// The basis in the basis file format ([`basis`]): a lab can keep the basis of
    /// one run and give it to later ones (`--gdi-basis`), which then score the same
    /// trials identically.
    pub fn basis_csv(&self) -> String {
        let names: Vec<String> = (1..=self.basis.ncols())
            .map(|j| format!("feature_{j}"))
            .collect();
        basis::to_csv(&self.basis, &names)
    }
}

/// The first [`GDI_FEATURES`] right singular vectors of the uncentred matrix of the
/// controls' and the cohort's gait vectors, largest singular value first.
fn fitted_basis(controls: &GdiControls, cohort: &[Vec<f64>]) -> Option<DMatrix<f64>> {
    let rows = controls.vectors.len() + cohort.len();
    let all = controls.vectors.iter().chain(cohort);
    let m = DMatrix::from_row_iterator(rows, GAIT_VECTOR_LEN, all.flatten().copied());
    let svd = m.svd(false, true);
    let v_t = svd.v_t?;
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let k = GDI_FEATURES.min(order.len());
    let mut basis = DMatrix::zeros(GAIT_VECTOR_LEN, k);
    for (j, &i) in order.iter().take(k).enumerate() {
        basis.set_column(j, &v_t.row(i).transpose());
    }
    Some(basis)
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

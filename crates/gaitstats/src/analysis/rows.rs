//! The report of an analysis: its rows (descriptives, correlations, comparisons),
//! the legs left out or unmatched, the skipped statistics and the settings.

use chrono::NaiveDate;
use serde::Serialize;

use crate::cohort::CohortReport;
use crate::leg::{LegKey, Side};
use crate::measure::Measure;
use crate::stats::{Adjust, ComparisonRecord, DescriptivesRecord, SpearmanRecord, Variance};
use crate::variable::Parameter;
use crate::window::Window;

use super::config::{ComparisonDesign, CorrMethod, Unit};

/// A leg left out of one test, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeftOut {
    /// The patient of the leg.
    pub patient_id: String,
    /// Its side.
    pub side: Side,
    /// The visit.
    pub visit_date: NaiveDate,
    /// The leg's condition (only when the tables have a `condition` column).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    /// e.g. `no ankle_moment value over stance (an empty sample in the window)`.
    pub reason: String,
}

impl LeftOut {
    /// The leg of `key`, left out for `reason`.
    pub fn of(key: &LegKey, reason: impl Into<String>) -> Self {
        LeftOut {
            patient_id: key.patient_id.clone(),
            side: key.side,
            visit_date: key.visit_date,
            condition: key.condition.clone(),
            reason: reason.into(),
        }
    }
}

/// A requested statistic that was not run because its input column is absent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Skipped {
    /// `correlation`, `comparison` or `curve`.
    pub kind: &'static str,
    /// The parameters, e.g. `ankle_moment` or `ankle_plantarflexion vs ankle_power`.
    pub what: String,
    /// The window (`null` for curves).
    pub window: Option<String>,
    /// Why it was not run (the absent column).
    pub reason: String,
}

/// The settings an analysis ran with (the `settings` object of the JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// `leg` or `patient`.
    pub unit: Unit,
    /// `student` or `welch`.
    pub test: Variance,
    /// `t_approx` or `permutation` (the record's `p_method` says enumeration or
    /// Monte-Carlo).
    pub spearman_p: &'static str,
    /// Monte-Carlo permutations above the enumeration limit (permutation p only).
    pub permutations: Option<u64>,
    /// Monte-Carlo seed (permutation p only).
    pub seed: Option<u64>,
    /// `none`, `holm` or `bh`.
    pub adjust: Adjust,
    /// Coverage of every confidence interval (0.95).
    pub confidence_level: f64,
}

/// One row of `descriptives`: a group's n, mean, SD, SEM of one parameter over one
/// window (or of `age_years` / `body_mass_kg`, whose `window` is null).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DescriptiveRow {
    /// The group described.
    pub group: String,
    /// The condition of the legs described (only when the tables have a `condition`
    /// column: then a group is described in each condition, never pooled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    /// The parameter (or `age_years`, `body_mass_kg`).
    pub parameter: String,
    /// The window (null for age, body mass and the leg-level parameters).
    pub window: Option<String>,
    /// What is taken over the window (`max`, `argmax`, …; absent: the mean).
    #[serde(skip_serializing_if = "Measure::is_mean")]
    pub measure: Measure,
    /// `deg`, `N·m/kg`, `W/kg`, `s`, `m`, …, `years`, `kg`.
    pub unit: &'static str,
    /// n, mean, sd, sem, reason (flattened).
    #[serde(flatten)]
    pub stats: DescriptivesRecord,
    /// Legs behind the n observations.
    pub legs: usize,
    /// Distinct patients behind them.
    pub patients: usize,
    /// Patients with more than one leg among the observations (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// Legs left out of this row, with the reason.
    pub left_out: Vec<LeftOut>,
}

/// One row of `correlations`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrelationRow {
    /// The group whose legs are correlated.
    pub group: String,
    /// The window of the windowed parameters (null when both are leg-level).
    pub window: Option<String>,
    /// What is taken over the window (`max`, `argmax`, …; absent: the mean).
    #[serde(skip_serializing_if = "Measure::is_mean")]
    pub measure: Measure,
    /// The first variable.
    pub x: Parameter,
    /// The second variable.
    pub y: Parameter,
    /// The condition of the legs correlated (null when the study has none).
    pub condition: Option<String>,
    /// `spearman` or `pearson`.
    pub method: CorrMethod,
    /// n, rho (Pearson's r under `pearson`), p, p_method, permutations, ci_low,
    /// ci_high, reason, ci_reason, note (flattened).
    #[serde(flatten)]
    pub stats: SpearmanRecord,
    /// p after the report's adjustment (`= p` with `adjust: none`).
    pub p_adjusted: Option<f64>,
    /// Legs behind the n pairs.
    pub legs: usize,
    /// Distinct patients behind them.
    pub patients: usize,
    /// Patients with two legs entered as independent pairs (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// Legs left out of this correlation, with the reason.
    pub left_out: Vec<LeftOut>,
    /// rmcorr's and the cluster bootstrap's own keys (flattened; absent for a
    /// Spearman or Pearson correlation with Fisher's z interval).
    #[serde(flatten)]
    pub clustered: Option<ClusteredKeys>,
}

/// The keys a correlation over clustered legs adds: rmcorr's `r`, `df`, `n_patients`;
/// the cluster bootstrap's `ci_method`, `bootstrap_samples`, `bootstrap_seed`,
/// `bootstrap_valid`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClusteredKeys {
    /// rmcorr's r (the same as `rho`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    /// rmcorr's degrees of freedom N − k − 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub df: Option<f64>,
    /// Patients behind the observations.
    pub n_patients: usize,
    /// `fisher_z` (rmcorr: z with SE 1/√(df − 1)) or `cluster_bootstrap`.
    pub ci_method: &'static str,
    /// Bootstrap samples drawn (cluster bootstrap only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_samples: Option<u64>,
    /// Seed of the bootstrap (cluster bootstrap only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_seed: Option<u64>,
    /// Bootstrap samples with a defined rho (cluster bootstrap only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_valid: Option<u64>,
}

/// A pair that could not be formed, and why (a paired design never drops a leg
/// silently).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unmatched {
    /// The patient of the leg.
    pub patient_id: String,
    /// Its side.
    pub side: Side,
    /// The visit.
    pub visit_date: NaiveDate,
    /// The leg's condition (null when the tables have none).
    pub condition: Option<String>,
    /// Why the leg has no pair.
    pub reason: String,
}

impl Unmatched {
    pub(super) fn of(key: &LegKey, reason: impl Into<String>) -> Self {
        Unmatched {
            patient_id: key.patient_id.clone(),
            side: key.side,
            visit_date: key.visit_date,
            condition: key.condition.clone(),
            reason: reason.into(),
        }
    }
}

/// Below this many observations in a group (or pairs), a test carries a note and no
/// summary verdict rests on it (the statistics' threshold, [`crate::stats::SMALL_N`]).
pub use crate::stats::SMALL_N;

/// One row of `comparisons`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonRow {
    /// The parameter compared.
    pub parameter: Parameter,
    /// The window (null for a leg-level parameter).
    pub window: Option<String>,
    /// What is taken over the window (`max`, `argmax`, …; absent: the mean).
    #[serde(skip_serializing_if = "Measure::is_mean")]
    pub measure: Measure,
    /// `deg`, `N·m/kg` or `W/kg` (`% of cycle` for argmax, argmin).
    pub unit: &'static str,
    /// `unpaired`, `paired` or `left_right`.
    pub design: ComparisonDesign,
    /// Unpaired: the two groups. Paired: both the group; left–right: `involved` and
    /// `other` within the group.
    pub group_a: String,
    /// What b is (see `group_a`).
    pub group_b: String,
    /// The group of a paired design (null for unpaired).
    pub group: Option<String>,
    /// The conditions compared (paired by condition), or the one condition an
    /// unpaired comparison is restricted to (both the same); null otherwise.
    pub condition_a: Option<String>,
    /// The condition of b (see `condition_a`).
    pub condition_b: Option<String>,
    /// test, n_a, n_b, mean_a, mean_b, mean_diff, ci_low, ci_high, t, df, p,
    /// hedges_g, reason, statistic, mean_difference, n_pairs, p_method, note
    /// (flattened).
    #[serde(flatten)]
    pub stats: ComparisonRecord,
    /// p after the report's adjustment (`= p` with `adjust: none`).
    pub p_adjusted: Option<f64>,
    /// Legs behind the observations of a.
    pub legs_a: usize,
    /// Legs behind the observations of b.
    pub legs_b: usize,
    /// Distinct patients behind a.
    pub patients_a: usize,
    /// Distinct patients behind b.
    pub patients_b: usize,
    /// Patients with two legs entered as independent observations, both groups
    /// together (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// Legs left out of this comparison, with the reason.
    pub left_out: Vec<LeftOut>,
    /// Legs of a paired design without their pair, with the reason (empty for
    /// unpaired).
    pub unmatched: Vec<Unmatched>,
}

/// Everything `gaitkit analyze` prints; the output contract's `cohort`,
/// `descriptives`, `correlations`, `comparisons` plus `settings`, `windows`, `skipped`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisReport {
    /// The cohort's flow and counts.
    pub cohort: CohortReport,
    /// The settings the analysis ran with.
    pub settings: Settings,
    /// Every window defined.
    pub windows: Vec<Window>,
    /// Each group's descriptives of every parameter used.
    pub descriptives: Vec<DescriptiveRow>,
    /// The correlations, in the order asked.
    pub correlations: Vec<CorrelationRow>,
    /// The comparisons (unpaired, then paired), in the order asked.
    pub comparisons: Vec<ComparisonRow>,
    /// Statistics not run because their input column is absent.
    pub skipped: Vec<Skipped>,
}

//! The report of a study (the JSON contract of `gaitkit sensitivity`) and its
//! records: factors, cells, claims' and directions' shares, summary bands, indices
//! and failed runs.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::muscle::Muscle;

use super::{headline_outputs, Design};

/// A number or a category name (a discrete factor's range and default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    /// A number.
    Number(f64),
    /// A category name.
    Text(String),
}

/// One factor as the report lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterRow {
    /// The factor (a parameter or posture offset name).
    pub name: String,
    /// `uniform`, `log_uniform`, `normal` or `discrete`.
    pub distribution: String,
    /// The low end of its range (a discrete factor: its first category).
    pub low: Scalar,
    /// The high end of its range (a discrete factor: its last category).
    pub high: Scalar,
    /// Its value at the defaults.
    pub default: Scalar,
    /// Why it is a factor, as the ranges file says.
    pub reason: String,
}

/// One cell: a posture × muscle × angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The posture set.
    pub posture_set: String,
    /// The start posture.
    pub posture: String,
    /// The muscle condition.
    pub muscle: Muscle,
    /// The angle ([`crate::Angles::NAMES`]).
    pub angle: String,
    /// The change at the defaults (deg); `None` if the default run failed.
    pub default: Option<f64>,
    /// Median and 5 % / 95 % quantiles over the samples that ran this set and
    /// whose run recoiled (deg); `None` when there are none.
    pub median: Option<f64>,
    /// 5 % quantile (deg).
    pub p05: Option<f64>,
    /// 95 % quantile (deg).
    pub p95: Option<f64>,
}

/// The share of samples in which a claim holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimShare {
    /// The claim (1–4, [`crate::claims`]).
    pub claim: u8,
    /// Share of the judged samples in which it holds; `None` when none was judged.
    pub share_holding: Option<f64>,
}

/// The share of samples whose summary variable moves as at the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DirectionShare {
    /// The summary variable ([`crate::summary_vars::SUMMARY_VARIABLES`]).
    pub variable: String,
    /// The muscle condition.
    pub muscle: Muscle,
    /// Share of the samples with a stance mean whose direction is the default's; `None` without a default or samples.
    pub share_agreeing: Option<f64>,
}

/// The band of one summary variable: its mean change over the stance postures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryBand {
    /// The summary variable ([`crate::summary_vars::SUMMARY_VARIABLES`]).
    pub variable: String,
    /// The muscle condition.
    pub muscle: Muscle,
    /// At the defaults of the study's posture set (deg).
    pub default: Option<f64>,
    /// Over every sample whose stance runs all recoiled (deg).
    pub median: Option<f64>,
    /// 5 % quantile (deg).
    pub p05: Option<f64>,
    /// 95 % quantile (deg).
    pub p95: Option<f64>,
}

/// Which kind of sensitivity index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IndexKind {
    /// Partial rank correlation coefficient (LHS).
    Prcc,
    /// Sobol first-order index (Saltelli).
    FirstOrder,
    /// Sobol total-order index (Saltelli).
    TotalOrder,
}

/// One parameter's influence on one headline output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndexRow {
    /// `<variable>/<muscle>`: the stance mean of a summary variable.
    pub output: String,
    /// The factor.
    pub parameter: String,
    /// Which index.
    pub kind: IndexKind,
    /// The estimate.
    pub value: f64,
    /// Lower end of its 95 % confidence interval.
    pub ci_low: f64,
    /// Upper end of its 95 % confidence interval.
    pub ci_high: f64,
}

/// A headline output, or one factor of it, without an index, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndexGap {
    /// `<variable>/<muscle>`, as [`IndexRow::output`].
    pub output: String,
    /// The factor without an index; `None` when the output has none at all.
    pub parameter: Option<String>,
    /// Why the index cannot be computed.
    pub reason: String,
}

/// A run whose swing leg was lifted off the floor at the start
/// ([`crate::model::Model::start`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LiftedRun {
    /// The design row.
    pub sample: usize,
    /// The start posture.
    pub posture: String,
    /// The muscle condition.
    pub muscle: Muscle,
    /// Hip flexion added to the swing leg (deg).
    pub hip_flexion_deg: f64,
    /// Knee flexion added to the swing leg (deg).
    pub knee_flexion_deg: f64,
    /// How far the swing foot was below the floor before the lift (m).
    pub penetration_m: f64,
}

/// A run left out of the statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    /// The design row.
    pub sample: usize,
    /// The start posture.
    pub posture: String,
    /// The muscle condition.
    pub muscle: Muscle,
    /// Why it cannot be used ([`super::RunRecord::failure`]).
    pub reason: String,
    /// The sample's factor values by name.
    pub parameters: BTreeMap<String, Scalar>,
}

/// The result of a study (the JSON contract of `gaitkit sensitivity`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Base samples N.
    pub samples: usize,
    /// Seed of the design and of the bootstrap.
    pub seed: u64,
    /// The sampling design.
    pub design: Design,
    /// The factors, in ranges-file order.
    pub parameters: Vec<ParameterRow>,
    /// Every posture × muscle × angle of every posture set run.
    pub cells: Vec<Cell>,
    /// The four claims' shares.
    pub claims: Vec<ClaimShare>,
    /// Each summary variable's share of samples agreeing in direction.
    pub directions: Vec<DirectionShare>,
    /// Every factor's influence on every headline output.
    pub indices: Vec<IndexRow>,
    /// Why no index could be computed at all (e.g. too few samples for the
    /// design); `None` when some were.
    #[serde(default)]
    pub indices_reason: Option<String>,
    /// Every output (or output × factor) without an index, with the reason.
    #[serde(default)]
    pub index_gaps: Vec<IndexGap>,
    /// The runs left out of the statistics.
    pub failed_runs: Vec<FailedRun>,
    /// The runs whose swing leg was lifted off the floor at the start (they count
    /// in the statistics as every other run).
    #[serde(default)]
    pub lifted_runs: Vec<LiftedRun>,
    /// The band of each summary variable's stance mean (what `gaitkit summary`
    /// prints as the model's value).
    pub summary_variables: Vec<SummaryBand>,
}

impl IndexKind {
    /// The name in the JSON report and the tables.
    pub fn name(&self) -> &'static str {
        match self {
            IndexKind::Prcc => "prcc",
            IndexKind::FirstOrder => "first_order",
            IndexKind::TotalOrder => "total_order",
        }
    }

    /// The indices a design gives, the one that ranks the parameters first: partial
    /// rank correlation for LHS; total- then first-order Sobol indices for Saltelli.
    pub fn of(design: Design) -> &'static [IndexKind] {
        match design {
            Design::Lhs => &[IndexKind::Prcc],
            Design::Sobol => &[IndexKind::TotalOrder, IndexKind::FirstOrder],
        }
    }
}

impl Report {
    /// The `top` strongest drivers of every headline output (in
    /// [`super::headline_outputs`] order): ranked by the magnitude of the design's first
    /// index kind ([`IndexKind::of`]), each followed by its other kinds' rows.
    pub fn drivers(&self, top: usize) -> Vec<&IndexRow> {
        let kinds = IndexKind::of(self.design);
        let mut out = Vec::new();
        for (output, _, _) in headline_outputs() {
            let mut ranked: Vec<&IndexRow> = self
                .indices
                .iter()
                .filter(|i| i.output == output && i.kind == kinds[0])
                .collect();
            ranked.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
            for row in ranked.into_iter().take(top) {
                for kind in kinds {
                    out.extend(self.indices.iter().find(|i| {
                        i.output == output && i.parameter == row.parameter && i.kind == *kind
                    }));
                }
            }
        }
        out
    }
}

//! How sure is the model? Sensitivity of every prediction and of the paper's claims
//! to the choices the paper leaves to the builder.
//!
//! A [`Study`] samples the factors of a [`Ranges`] file (Latin hypercube or
//! Saltelli design, [`design`]), runs the whole sweep (every posture × soleus,
//! gastrocnemius, both) for each sample on a rayon pool, and keeps per sample the
//! nine angle changes of every run, its stop reason, and the verdicts of the
//! paper's four claims ([`crate::claims`], unchanged). [`summarize`] turns the
//! samples into a [`Report`]: per cell (posture × muscle × angle) the default, the
//! median and the 5–95 % band; per claim the share of samples where it holds; per
//! summary variable (the six hip and pelvis angles' mean over the stance postures)
//! the share of samples whose direction agrees with the default's; and the
//! parameters that drive each headline output (PRCC with 95 % CIs, or Sobol first-
//! and total-order indices with bootstrap CIs). A run that does not recoil, ends on
//! a step limit or fails is listed with its sample's parameters and left out of the
//! statistics that need it (the cell's band; the sample's claims, directions and
//! indices).
//!
//! Samples can be computed in slices ([`Study::run_rows`]) on different machines and
//! summarised together: [`summarize`] depends only on the samples, sorted by index,
//! so the merge of all slices equals the single run.

pub mod beside;
pub mod design;
mod error;
pub mod ranges;
mod report;
pub mod shard;
pub mod stats;

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::angles::Angles;
use crate::claims;
use crate::error::SimError;
use crate::integrate::StopReason;
use crate::model::{Model, RunResult};
use crate::muscle::{Muscle, Side};
use crate::params::Parameters;
use crate::posture::PostureLibrary;

pub use beside::{Beside, BesideValue, BesideVerdict, ModelValue};
pub use design::Design;
pub use error::SensitivityError;
pub use ranges::{Distribution, Factor, Ranges, RangesError, Target, Value};
pub use report::{
    Cell, ClaimShare, DirectionShare, FailedRun, IndexKind, IndexRow, ParameterRow, Report, Scalar,
    SummaryBand,
};
pub use shard::{
    merge, merge_files, run, Outcome, Progress, ShardSpec, Slice, StudyInputs, StudyOptions,
};

pub use crate::summary_vars::{NO_EFFECT_DEG, STANCE_POSTURES, SUMMARY_VARIABLES};

/// Bootstrap resamples of the Sobol indices' confidence intervals.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// An f64 that serialises as its shortest round-trip decimal text, so a slice
/// file read back gives bit-identical numbers whatever the reader's float parser.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact(pub f64);

impl Serialize for Exact {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{:?}", self.0))
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let t = String::deserialize(d)?;
        t.parse::<f64>()
            .map(Exact)
            .map_err(|_| serde::de::Error::custom(format!("not a number: {t}")))
    }
}

/// One run of one sample, compactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The start posture.
    pub posture: String,
    /// The muscle condition.
    pub muscle: Muscle,
    /// Why the integration stopped; `None` when the run failed (`error`).
    pub stop_reason: Option<StopReason>,
    /// Why the run failed, when it did.
    pub error: Option<String>,
    /// The nine angle changes in [`Angles::NAMES`] order (deg).
    pub changes_deg: Vec<Exact>,
}

impl RunRecord {
    /// A run whose reading can be used: it recoiled.
    pub fn ok(&self) -> bool {
        self.stop_reason == Some(StopReason::Recoiled)
    }

    fn from_result(r: &RunResult) -> Self {
        Self {
            posture: r.posture.clone(),
            muscle: r.muscle,
            stop_reason: Some(r.stop_reason),
            error: None,
            changes_deg: r.changes_deg.values().iter().map(|v| Exact(*v)).collect(),
        }
    }

    /// Why the run cannot be used, if it cannot.
    pub fn failure(&self) -> Option<String> {
        match (&self.error, self.stop_reason) {
            (Some(e), _) => Some(e.clone()),
            (None, Some(StopReason::Recoiled)) => None,
            (None, Some(StopReason::TimeLimit)) => Some("did not recoil by t_max_s".into()),
            (None, Some(StopReason::StepLimit)) => Some("reached the step limit".into()),
            (None, Some(StopReason::StepTooSmall)) => Some("step fell below min_step_s".into()),
            (None, None) => Some("no result".into()),
        }
    }
}

/// Everything kept of one sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleResult {
    /// Row of the design (0-based).
    pub sample: usize,
    /// The posture set the sample ran (its ankle set).
    pub posture_set: String,
    /// The factors' values in [`Ranges::factors`] order (a discrete factor's
    /// category index).
    pub values: Vec<Exact>,
    /// Every run, muscle then posture, as [`Model::sweep`] orders them.
    pub runs: Vec<RunRecord>,
    /// Whether each of the four claims held; `None` when a run is missing.
    pub claims: Option<Vec<bool>>,
}

/// The default runs of one posture set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DefaultRuns {
    /// The posture set.
    pub posture_set: String,
    /// Its postures, in file order.
    pub postures: Vec<String>,
    /// Its runs, muscle then posture.
    pub runs: Vec<RunRecord>,
}

/// A sensitivity study: what to sample and how to run it.
#[derive(Debug, Clone)]
pub struct Study {
    /// The factors.
    pub ranges: Ranges,
    /// The sampling design.
    pub design: Design,
    /// Base samples N (the design has N rows, or N·(k + 2) for Saltelli).
    pub samples: usize,
    /// Seed of the design and of the bootstrap.
    pub seed: u64,
    /// The study's posture set (the default of `ankle_set`).
    pub posture_set: String,
    /// Parameters the factors are applied to.
    pub base: Parameters,
    /// The postures.
    pub library: PostureLibrary,
    /// The simulated leg.
    pub side: Side,
}

impl Study {
    /// Number of design rows (samples to run).
    pub fn row_count(&self) -> usize {
        self.design.rows(self.samples, self.ranges.factors.len())
    }

    /// The design's unit-cube coordinates, every row.
    pub fn unit_rows(&self) -> Vec<Vec<f64>> {
        design::rows(
            self.design,
            self.samples,
            self.ranges.factors.len(),
            self.seed,
        )
    }

    /// The factor values of unit coordinates `u`.
    pub fn values_at(&self, u: &[f64]) -> Vec<Value> {
        self.ranges
            .factors
            .iter()
            .zip(u)
            .map(|(f, x)| f.at(*x))
            .collect()
    }

    /// Run the whole sweep at `values` (labelled sample `index`).
    pub fn run_values(&self, index: usize, values: &[Value]) -> SampleResult {
        let numeric: Vec<Exact> = values.iter().map(|v| Exact(Factor::numeric(v))).collect();
        let applied = self
            .ranges
            .apply(values, &self.base, &self.library, &self.posture_set);
        let (params, set) = match applied {
            Ok(x) => x,
            Err(e) => {
                return SampleResult {
                    sample: index,
                    posture_set: self.posture_set.clone(),
                    values: numeric,
                    runs: Vec::new(),
                    claims: None,
                }
                .failed_all(&self.library, &self.posture_set, &e.to_string())
            }
        };
        let names: Vec<String> = set.postures.iter().map(|p| p.name.clone()).collect();
        let model = match Model::new(params) {
            Ok(m) => m,
            Err(e) => {
                return SampleResult {
                    sample: index,
                    posture_set: set.name.clone(),
                    values: numeric,
                    runs: Vec::new(),
                    claims: None,
                }
                .failed_all(&self.library, &set.name, &e.to_string())
            }
        };
        let mut results: Vec<RunResult> = Vec::new();
        let mut runs = Vec::new();
        for m in Muscle::ALL {
            for p in &set.postures {
                match model.run(p, m, self.side) {
                    Ok(r) => {
                        runs.push(RunRecord::from_result(&r));
                        results.push(r);
                    }
                    Err(e) => runs.push(RunRecord {
                        posture: p.name.clone(),
                        muscle: m,
                        stop_reason: None,
                        error: Some(e.to_string()),
                        changes_deg: Vec::new(),
                    }),
                }
            }
        }
        let claims = if runs.iter().all(RunRecord::ok) {
            claims::evaluate(&results, &names)
                .ok()
                .map(|v| v.iter().map(|c| c.reproduced).collect())
        } else {
            None
        };
        SampleResult {
            sample: index,
            posture_set: set.name.clone(),
            values: numeric,
            runs,
            claims,
        }
    }

    /// Run design rows `rows` (a slice of `0..row_count()`) on `threads` worker
    /// threads; `progress` is called once per finished sample. Results in row order.
    pub fn run_rows(
        &self,
        rows: std::ops::Range<usize>,
        threads: usize,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Vec<SampleResult>, rayon::ThreadPoolBuildError> {
        let unit = self.unit_rows();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()?;
        let out = pool.install(|| {
            rows.into_par_iter()
                .map(|i| {
                    let values = self.values_at(&unit[i]);
                    let r = self.run_values(i, &values);
                    progress();
                    r
                })
                .collect::<Vec<_>>()
        });
        Ok(out)
    }

    /// The default runs of every posture set the study can sample.
    pub fn default_runs(&self, threads: usize) -> Result<Vec<DefaultRuns>, SimError> {
        let mut sets = vec![self.posture_set.clone()];
        for f in &self.ranges.factors {
            if f.target == Target::AnkleSet {
                for v in &f.values {
                    if !sets.contains(v) {
                        sets.push(v.clone());
                    }
                }
            }
        }
        let model = Model::new(self.base.clone())?;
        let mut out = Vec::new();
        for name in sets {
            let set = self.library.set(&name).map_err(|e| {
                SimError::Model(crate::error::ModelError::ParameterValue {
                    name: "posture_set".into(),
                    value: name.clone(),
                    reason: e.to_string(),
                })
            })?;
            let runs = model.sweep_on(set, &Muscle::ALL, self.side, threads)?;
            out.push(DefaultRuns {
                posture_set: name,
                postures: set.postures.iter().map(|p| p.name.clone()).collect(),
                runs: runs.iter().map(RunRecord::from_result).collect(),
            });
        }
        Ok(out)
    }
}

impl SampleResult {
    fn failed_all(mut self, library: &PostureLibrary, set: &str, why: &str) -> Self {
        let postures: Vec<String> = library
            .set(set)
            .map(|s| s.postures.iter().map(|p| p.name.clone()).collect())
            .unwrap_or_default();
        for m in Muscle::ALL {
            for p in &postures {
                self.runs.push(RunRecord {
                    posture: p.clone(),
                    muscle: m,
                    stop_reason: None,
                    error: Some(why.to_owned()),
                    changes_deg: Vec::new(),
                });
            }
        }
        self
    }

    fn run(&self, posture: &str, muscle: Muscle) -> Option<&RunRecord> {
        self.runs
            .iter()
            .find(|r| r.posture == posture && r.muscle == muscle)
    }

    /// Mean change of `angle` over the stance postures for `muscle`; `None` if a
    /// stance run is missing or did not recoil.
    pub fn stance_mean(&self, angle: usize, muscle: Muscle) -> Option<f64> {
        stance_mean(&self.runs, angle, muscle)
    }
}

fn stance_mean(runs: &[RunRecord], angle: usize, muscle: Muscle) -> Option<f64> {
    let mut s = 0.0;
    for p in STANCE_POSTURES {
        let r = runs.iter().find(|r| r.posture == p && r.muscle == muscle)?;
        if !r.ok() {
            return None;
        }
        s += r.changes_deg[angle].0;
    }
    Some(s / STANCE_POSTURES.len() as f64)
}

fn direction(x: f64) -> i8 {
    if x.abs() < NO_EFFECT_DEG {
        0
    } else if x > 0.0 {
        1
    } else {
        -1
    }
}

fn scalar(f: &Factor, x: f64) -> Scalar {
    if f.distribution == Distribution::Discrete {
        Scalar::Text(f.values[(x as usize).min(f.values.len() - 1)].clone())
    } else {
        Scalar::Number(x)
    }
}

/// The headline outputs: each summary variable's stance mean for each muscle.
pub fn headline_outputs() -> Vec<(String, usize, Muscle)> {
    let mut out = Vec::new();
    for v in SUMMARY_VARIABLES {
        let a = Angles::NAMES
            .iter()
            .position(|n| *n == v)
            .expect("an angle");
        for m in Muscle::ALL {
            out.push((format!("{v}/{}", m.name()), a, m));
        }
    }
    out
}

/// Summarise a study's samples (every design row, any order) into its report.
pub fn summarize(
    study_samples: usize,
    seed: u64,
    design: Design,
    ranges: &Ranges,
    defaults: &[DefaultRuns],
    samples: &[SampleResult],
) -> Report {
    let mut samples: Vec<&SampleResult> = samples.iter().collect();
    samples.sort_by_key(|s| s.sample);
    let factors = &ranges.factors;
    let parameters = factors
        .iter()
        .map(|f| {
            let (low, high, default) = match (&f.distribution, &f.default) {
                (Distribution::Discrete, Value::Category(d)) => (
                    Scalar::Text(f.values[0].clone()),
                    Scalar::Text(f.values[f.values.len() - 1].clone()),
                    Scalar::Text(f.values[*d].clone()),
                ),
                (_, d) => (
                    Scalar::Number(f.low),
                    Scalar::Number(f.high),
                    Scalar::Number(Factor::numeric(d)),
                ),
            };
            ParameterRow {
                name: f.name.clone(),
                distribution: f.distribution.name().to_owned(),
                low,
                high,
                default,
                reason: f.reason.clone(),
            }
        })
        .collect();

    // Cells.
    let mut cells = Vec::new();
    for d in defaults {
        for m in Muscle::ALL {
            for p in &d.postures {
                let def = d.runs.iter().find(|r| &r.posture == p && r.muscle == m);
                for (a, name) in Angles::NAMES.iter().enumerate() {
                    let mut xs: Vec<f64> = samples
                        .iter()
                        .filter(|s| s.posture_set == d.posture_set)
                        .filter_map(|s| s.run(p, m))
                        .filter(|r| r.ok())
                        .map(|r| r.changes_deg[a].0)
                        .collect();
                    xs.sort_by(|x, y| x.total_cmp(y));
                    let q = |q: f64| (!xs.is_empty()).then(|| stats::quantile_sorted(&xs, q));
                    cells.push(Cell {
                        posture_set: d.posture_set.clone(),
                        posture: p.clone(),
                        muscle: m,
                        angle: (*name).to_owned(),
                        default: def.filter(|r| r.ok()).map(|r| r.changes_deg[a].0),
                        median: q(0.5),
                        p05: q(0.05),
                        p95: q(0.95),
                    });
                }
            }
        }
    }

    // Claims.
    let judged: Vec<&Vec<bool>> = samples.iter().filter_map(|s| s.claims.as_ref()).collect();
    let claims = (0..4)
        .map(|c| ClaimShare {
            claim: c as u8 + 1,
            share_holding: (!judged.is_empty()).then(|| {
                judged.iter().filter(|v| v.get(c) == Some(&true)).count() as f64
                    / judged.len() as f64
            }),
        })
        .collect();

    // Directions, against the defaults of the study's set (the first).
    let base = defaults.first();
    let mut directions = Vec::new();
    let mut summary_variables = Vec::new();
    for v in SUMMARY_VARIABLES {
        let a = Angles::NAMES
            .iter()
            .position(|n| *n == v)
            .expect("an angle");
        for m in Muscle::ALL {
            let default = base.and_then(|d| stance_mean(&d.runs, a, m));
            let want = default.map(direction);
            let mut means: Vec<f64> = samples.iter().filter_map(|s| s.stance_mean(a, m)).collect();
            let got: Vec<i8> = means.iter().map(|x| direction(*x)).collect();
            means.sort_by(|x, y| x.total_cmp(y));
            let q = |q: f64| (!means.is_empty()).then(|| stats::quantile_sorted(&means, q));
            summary_variables.push(SummaryBand {
                variable: v.to_owned(),
                muscle: m,
                default,
                median: q(0.5),
                p05: q(0.05),
                p95: q(0.95),
            });
            directions.push(DirectionShare {
                variable: v.to_owned(),
                muscle: m,
                share_agreeing: match want {
                    Some(w) if !got.is_empty() => {
                        Some(got.iter().filter(|g| **g == w).count() as f64 / got.len() as f64)
                    }
                    _ => None,
                },
            });
        }
    }

    // Indices.
    let mut indices = Vec::new();
    let k = factors.len();
    for (oi, (output, a, m)) in headline_outputs().into_iter().enumerate() {
        match design {
            Design::Lhs => {
                let (x, y): (Vec<Vec<f64>>, Vec<f64>) = samples
                    .iter()
                    .filter_map(|s| {
                        s.stance_mean(a, m)
                            .map(|y| (s.values.iter().map(|v| v.0).collect(), y))
                    })
                    .unzip();
                if let Some(est) = stats::prcc(&x, &y) {
                    for (f, e) in factors.iter().zip(est) {
                        if let Some(e) = e {
                            indices.push(IndexRow {
                                output: output.clone(),
                                parameter: f.name.clone(),
                                kind: IndexKind::Prcc,
                                value: e.value,
                                ci_low: e.ci_low,
                                ci_high: e.ci_high,
                            });
                        }
                    }
                }
            }
            Design::Sobol => {
                // Base samples with all k + 2 rows usable.
                let by_row: BTreeMap<usize, f64> = samples
                    .iter()
                    .filter_map(|s| s.stance_mean(a, m).map(|y| (s.sample, y)))
                    .collect();
                let mut o = stats::SaltelliOutputs {
                    a: Vec::new(),
                    b: Vec::new(),
                    ab: Vec::new(),
                };
                for j in 0..study_samples {
                    let base = j * (k + 2);
                    let row: Option<Vec<f64>> = (0..k + 2)
                        .map(|r| by_row.get(&(base + r)).copied())
                        .collect();
                    if let Some(row) = row {
                        o.a.push(row[0]);
                        o.b.push(row[1]);
                        o.ab.push(row[2..].to_vec());
                    }
                }
                if o.a.len() < 2 {
                    continue;
                }
                let seed_o = seed ^ (0x9e37_79b9_7f4a_7c15_u64.wrapping_mul(oi as u64 + 1));
                if let Some(ix) = stats::sobol(&o, BOOTSTRAP_RESAMPLES, seed_o) {
                    for (i, f) in factors.iter().enumerate() {
                        for (kind, e) in [
                            (IndexKind::FirstOrder, ix.first_order[i]),
                            (IndexKind::TotalOrder, ix.total_order[i]),
                        ] {
                            indices.push(IndexRow {
                                output: output.clone(),
                                parameter: f.name.clone(),
                                kind,
                                value: e.value,
                                ci_low: e.ci_low,
                                ci_high: e.ci_high,
                            });
                        }
                    }
                }
            }
        }
    }

    // Failed runs.
    let mut failed_runs = Vec::new();
    for s in &samples {
        for r in &s.runs {
            if let Some(reason) = r.failure() {
                failed_runs.push(FailedRun {
                    sample: s.sample,
                    posture: r.posture.clone(),
                    muscle: r.muscle,
                    reason,
                    parameters: factors
                        .iter()
                        .zip(&s.values)
                        .map(|(f, v)| (f.name.clone(), scalar(f, v.0)))
                        .collect(),
                });
            }
        }
    }

    Report {
        samples: study_samples,
        seed,
        design,
        parameters,
        cells,
        claims,
        directions,
        indices,
        failed_runs,
        summary_variables,
    }
}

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
pub mod indices;
pub mod ranges;
mod report;
pub mod samples;
pub mod shard;
pub mod stats;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::angles::Angles;
use crate::claims;
use crate::error::SimError;
use crate::integrate::StopReason;
use crate::model::{Model, RunResult, SwingLift};
use crate::muscle::{Muscle, Side};
use crate::params::Parameters;
use crate::posture::PostureLibrary;

pub use beside::{Beside, BesideValue, BesideVerdict, ModelValue};
pub use design::Design;
pub use error::SensitivityError;
pub use ranges::{Distribution, Factor, Ranges, RangesError, Target, Value};
pub use report::{
    Cell, ClaimShare, DirectionShare, FailedRun, IndexGap, IndexKind, IndexRow, LiftedRun,
    ParameterRow, Report, Scalar, SummaryBand,
};
pub use samples::{SampleRow, SampleTable};
pub use shard::{
    merge, merge_files, merge_files_with_samples, merge_with_samples, run, run_with_samples,
    Outcome, Progress, ShardSpec, Slice, StudyInputs, StudyOptions,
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
    /// How the swing leg was lifted off the floor at the start, when it was
    /// ([`crate::model::Model::start`]); absent in slices written before the lift.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swing_lift: Option<LiftRecord>,
}

/// A swing leg's lift ([`SwingLift`]) with its numbers kept exactly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LiftRecord {
    /// Hip flexion added (deg).
    pub hip_flexion_deg: Exact,
    /// Knee flexion added (deg).
    pub knee_flexion_deg: Exact,
    /// Depth of the swing foot below the floor before the lift (m).
    pub penetration_m: Exact,
}

impl From<SwingLift> for LiftRecord {
    fn from(l: SwingLift) -> Self {
        Self {
            hip_flexion_deg: Exact(l.hip_flexion_deg),
            knee_flexion_deg: Exact(l.knee_flexion_deg),
            penetration_m: Exact(l.penetration_m),
        }
    }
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
            swing_lift: r.swing_lift.map(LiftRecord::from),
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

    /// The warning for a study too small for its design's indices, naming the
    /// minimum ([`indices::too_few_samples`]); `None` when it is large enough.
    pub fn too_few_samples(&self) -> Option<String> {
        indices::too_few_samples(self.design, self.samples, &self.ranges.factors)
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
                        swing_lift: None,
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
                    swing_lift: None,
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
    let indices = indices::compute(study_samples, seed, design, factors, &samples);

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

    // Lifted runs.
    let lifted_runs = samples
        .iter()
        .flat_map(|s| {
            s.runs.iter().filter_map(move |r| {
                r.swing_lift.map(|l| LiftedRun {
                    sample: s.sample,
                    posture: r.posture.clone(),
                    muscle: r.muscle,
                    hip_flexion_deg: l.hip_flexion_deg.0,
                    knee_flexion_deg: l.knee_flexion_deg.0,
                    penetration_m: l.penetration_m.0,
                })
            })
        })
        .collect();

    Report {
        samples: study_samples,
        seed,
        design,
        parameters,
        cells,
        claims,
        directions,
        indices: indices.rows,
        indices_reason: indices.reason,
        index_gaps: indices.gaps,
        failed_runs,
        lifted_runs,
        summary_variables,
    }
}

//! The study's analysis: descriptives per group, the Spearman correlations, the
//! group comparisons ([`Analysis::run`]) and the pointwise comparison of curves over
//! the gait cycle ([`curves`]), on the included legs of a [`Cohort`].
//!
//! Every number comes from [`crate::stats`]; this module decides *what* is tested on
//! *which* observations:
//!
//! * **Observations.** A parameter is the mean of a variable (paper signs) over a
//!   window of the leg's trial-averaged curve ([`crate::params`]). With
//!   [`Unit::Leg`] (the default, as in the paper) each leg is one observation; when a
//!   patient contributes more than one leg to a test, the record counts such
//!   patients (`patients_with_two_legs`), since their legs are not independent. With
//!   [`Unit::Patient`] the legs of one patient in a group are averaged into one
//!   observation (field by field, after the missing-data rule).
//! * **Missing data.** A leg without a value that a test needs (empty kinetics
//!   somewhere in the window, an empty `age_years`) is left out of that test only;
//!   n is reduced and the record lists the leg with the reason (`left_out`).
//! * **Not computable.** A statistic that cannot be computed (n too small, zero
//!   variance, a group with no legs at all) is `null` in JSON with a `reason`;
//!   never NaN.
//! * **Multiplicity.** With [`Adjust::Holm`] or [`Adjust::BenjaminiHochberg`] the
//!   p-values of every computable correlation and comparison of the report form one
//!   family (`p_adjusted`); [`Adjust::None`] (the default, as in the paper) leaves
//!   `p_adjusted` equal to `p`.
//!
//! ```no_run
//! use std::path::{Path, PathBuf};
//! use gaitstats::analysis::{Analysis, AnalysisConfig};
//! use gaitstats::{Cohort, Criteria, Kinematics, LegsTable};
//!
//! let legs = LegsTable::read(Path::new("legs.csv"))?;
//! let kin = Kinematics::read(&[PathBuf::from("kinematics.csv")])?;
//! let cohort = Cohort::apply(&legs, &kin, &Criteria::default())?;
//! let report = Analysis::run(&cohort, &kin, &legs, &AnalysisConfig::study()).unwrap();
//! for c in &report.correlations {
//!     println!("{} {:?} {} vs {}: rho = {:?}", c.group, c.window, c.x, c.y, c.stats.rho);
//! }
//! # Ok::<(), gaitstats::Error>(())
//! ```

mod design_curves;
mod paired;

pub use design_curves::{design_curves, CurveDesignSpec, DesignCurves};

use std::collections::{BTreeSet, HashMap};
use std::fmt;
use std::str::FromStr;

use chrono::NaiveDate;
use serde::Serialize;

use crate::cohort::{Cohort, CohortReport};
use crate::ingest::kinematics::{Kinematics, GRID_LEN};
use crate::ingest::legs::LegsTable;
use crate::ingest::spatiotemporal::SpatiotemporalTable;
use crate::leg::{LegKey, Side};
use crate::normative::{NormativeSet, NormativeTable, DEFAULT_SPEED};
use crate::params::{self, ParamTable};
use crate::stats::spm::{Design as SpmDesign, Method, SpmPermutations, SpmRecord, SpmT, Tails};
use crate::stats::{
    adjust_available, pointwise, Adjust, Alpha, Curves, DescriptivesRecord, NotComputable, PValue,
    SampleRecord, SpearmanRecord, StatsError, Stretch, TTestRecord, Variance, CONFIDENCE_LEVEL,
};
use crate::variable::Parameter;
use crate::window::Window;

/// The first group of the study's comparisons (differences are a − b).
pub const GROUP_A: &str = "hemiplegia";
/// The second group of the study's comparisons.
pub const GROUP_B: &str = "diplegia";
/// The window of the anterior pelvic tilt comparison: 0–25 % of the cycle.
pub const CYCLE_0_25: &str = "cycle_0_25";

/// The unit of analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Unit {
    /// Each leg is one observation (the default, as in the paper); patients with two
    /// legs in a test are counted in the record.
    #[default]
    Leg,
    /// The legs of one patient in a group are averaged into one observation.
    Patient,
}

impl Unit {
    /// `leg` or `patient`.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Leg => "leg",
            Unit::Patient => "patient",
        }
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Unit {
    type Err = AnalysisError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "leg" => Ok(Unit::Leg),
            "patient" => Ok(Unit::Patient),
            _ => Err(AnalysisError::UnknownUnit(s.to_owned())),
        }
    }
}

/// How a correlation is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum CorrMethod {
    /// Spearman's rank correlation (the default, as in the paper).
    #[default]
    Spearman,
    /// Pearson's product-moment correlation.
    Pearson,
}

impl CorrMethod {
    /// `spearman` or `pearson`.
    pub fn name(self) -> &'static str {
        match self {
            CorrMethod::Spearman => "spearman",
            CorrMethod::Pearson => "pearson",
        }
    }
}

/// One correlation to compute: `x` against `y` over `window` in `group` (and, when the
/// study has conditions, in one `condition`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct CorrelationSpec {
    pub group: String,
    /// A window name of [`AnalysisConfig::windows`], for the windowed parameters of the
    /// pair; `None` when both are leg-level (`gps`, `cadence`, …).
    pub window: Option<String>,
    pub x: Parameter,
    pub y: Parameter,
    /// Only legs in this condition (`None`: every leg of the group).
    pub condition: Option<String>,
    pub method: CorrMethod,
}

/// The design of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Design {
    /// Group a against group b (independent samples).
    Unpaired,
    /// Condition a against condition b, or the first against the last visit, within
    /// the same leg.
    Paired,
    /// The involved leg against the other leg of the same patient (paired).
    LeftRight,
}

/// The test of a comparison: `student`, `welch`, `mann_whitney`, `paired_t`,
/// `wilcoxon` (scipy's `ttest_ind`, `ttest_ind(equal_var=False)`, `mannwhitneyu`,
/// `ttest_rel`, `wilcoxon`).
pub use crate::stats::ComparisonTest as Test;

/// One comparison to compute: `parameter` over `window`, `group_a` against `group_b`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ComparisonSpec {
    pub parameter: Parameter,
    /// A window name of [`AnalysisConfig::windows`]; `None` for a leg-level parameter.
    pub window: Option<String>,
    pub group_a: String,
    pub group_b: String,
    /// Only legs in this condition (`None`: every leg of the groups).
    pub condition: Option<String>,
    /// `None`: Student or Welch as [`AnalysisConfig::variance`] says.
    pub test: Option<Test>,
}

/// How the two observations of a pair are found.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum Pairing {
    /// The same leg and visit in condition `a` and in condition `b`.
    Conditions { a: String, b: String },
    /// The same leg (and condition) at its first and at its last visit (a = first).
    Visits,
    /// The involved leg (a) and the other leg (b) of one patient at one visit.
    LeftRight,
}

/// One paired comparison: `parameter` over `window` within `group`, paired as
/// `pairing` says, by `test` ([`Test::PairedT`] or [`Test::Wilcoxon`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PairedSpec {
    pub parameter: Parameter,
    /// `None` for a leg-level parameter.
    pub window: Option<String>,
    pub group: String,
    pub pairing: Pairing,
    pub test: Test,
    /// Pairs by visit or left–right: only legs in this condition (`None`: every leg;
    /// a study with conditions asks one condition at a time, so that the pairs of
    /// different conditions never enter one test). Ignored when pairing by condition.
    pub condition: Option<String>,
}

/// What [`Analysis::run`] computes, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisConfig {
    /// Leg (default) or patient.
    pub unit: Unit,
    /// Student (pooled, default) or Welch t-tests.
    pub variance: Variance,
    /// Spearman p by t-approximation (default) or permutation.
    pub p_value: PValue,
    /// Adjustment of the report's p-values (default none).
    pub adjust: Adjust,
    /// Every window a correlation or comparison may name.
    pub windows: Vec<Window>,
    /// The correlations, in output order.
    pub correlations: Vec<CorrelationSpec>,
    /// The comparisons, in output order.
    pub comparisons: Vec<ComparisonSpec>,
    /// The paired comparisons (after `comparisons` in the output).
    pub paired: Vec<PairedSpec>,
}

impl Default for AnalysisConfig {
    fn default() -> Self {
        Self::study()
    }
}

impl AnalysisConfig {
    /// The study's analysis (Brunner et al. 2008): the eight correlations and the
    /// hemiplegia-vs-diplegia comparisons, leg as the unit, Student's t-test,
    /// t-approximation p, no adjustment.
    pub fn study() -> Self {
        let groups = [GROUP_A, GROUP_B];
        let windows = ["stance", "midstance"];
        AnalysisConfig {
            unit: Unit::Leg,
            variance: Variance::Pooled,
            p_value: PValue::TApprox,
            adjust: Adjust::None,
            windows: Self::study_windows(),
            correlations: Self::correlation_set(
                &groups,
                &windows,
                &[Parameter::AnklePlantarflexion],
                &[Parameter::PelvicRetraction, Parameter::HipInternalRotation],
            ),
            comparisons: Self::study_comparisons(GROUP_A, GROUP_B, &windows),
            paired: Vec::new(),
        }
    }

    /// The standard windows ([`Window::defaults`]) and `cycle_0_25` = [0, 25] % of the
    /// cycle (the anterior pelvic tilt comparison).
    pub fn study_windows() -> Vec<Window> {
        let mut w = Window::defaults();
        w.push(cycle_0_25());
        w
    }

    /// Every combination, ordered group, window, x, y. A pair of two leg-level
    /// parameters has no window: it is asked once per group (with the first window's
    /// pairs).
    pub fn correlation_set(
        groups: &[&str],
        windows: &[&str],
        xs: &[Parameter],
        ys: &[Parameter],
    ) -> Vec<CorrelationSpec> {
        let mut out = Vec::new();
        for g in groups {
            for (k, w) in windows.iter().enumerate() {
                for x in xs {
                    for y in ys {
                        let leg_level = x.is_leg_level() && y.is_leg_level();
                        if leg_level && k > 0 {
                            continue;
                        }
                        out.push(CorrelationSpec {
                            group: (*g).to_owned(),
                            window: (!leg_level).then(|| (*w).to_owned()),
                            x: *x,
                            y: *y,
                            condition: None,
                            method: CorrMethod::Spearman,
                        });
                    }
                }
            }
        }
        out
    }

    /// The same parameters over the same windows, `group_a` against `group_b`
    /// (ordered parameter, window).
    pub fn comparison_set(
        group_a: &str,
        group_b: &str,
        parameters: &[Parameter],
        windows: &[&str],
    ) -> Vec<ComparisonSpec> {
        parameters
            .iter()
            .flat_map(|p| {
                windows.iter().map(move |w| ComparisonSpec {
                    parameter: *p,
                    window: Some((*w).to_owned()),
                    group_a: group_a.to_owned(),
                    group_b: group_b.to_owned(),
                    condition: None,
                    test: None,
                })
            })
            .collect()
    }

    /// The study's comparisons: plantarflexion, pelvic retraction and hip internal
    /// rotation over each of `study_windows` (the paper's: stance and midstance);
    /// knee flexion at initial contact and over loading response; hip flexion over
    /// stance; anterior pelvic tilt over 0–25 % (`cycle_0_25`); foot progression over
    /// stance; ankle moment and power over stance (left out by [`Analysis::run`], and
    /// listed under `skipped`, when the kinematics have no such column).
    pub fn study_comparisons(
        group_a: &str,
        group_b: &str,
        study_windows: &[&str],
    ) -> Vec<ComparisonSpec> {
        let mut out = Self::comparison_set(
            group_a,
            group_b,
            &[
                Parameter::AnklePlantarflexion,
                Parameter::PelvicRetraction,
                Parameter::HipInternalRotation,
            ],
            study_windows,
        );
        let fixed = [
            (Parameter::KneeFlexion, "initial_contact"),
            (Parameter::KneeFlexion, "loading_response"),
            (Parameter::HipFlexion, "stance"),
            (Parameter::PelvisTilt, CYCLE_0_25),
            (Parameter::FootProgression, "stance"),
            (Parameter::AnkleMoment, "stance"),
            (Parameter::AnklePower, "stance"),
        ];
        for (p, w) in fixed {
            out.extend(Self::comparison_set(group_a, group_b, &[p], &[w]));
        }
        out
    }

    /// The groups named by the correlations and comparisons, in order of first use.
    pub fn groups(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let names = self
            .correlations
            .iter()
            .map(|c| c.group.as_str())
            .chain(
                self.comparisons
                    .iter()
                    .flat_map(|c| [c.group_a.as_str(), c.group_b.as_str()]),
            )
            .chain(self.paired.iter().map(|p| p.group.as_str()));
        for g in names {
            if !out.iter().any(|x| x == g) {
                out.push(g.to_owned());
            }
        }
        out
    }

    /// The window of a spec naming `parameters`: its index, `None` when every
    /// parameter is leg-level (a window given then is ignored for them); a windowed
    /// parameter without a window is an error.
    fn spec_window(
        &self,
        window: Option<&str>,
        parameters: &[Parameter],
    ) -> Result<Option<usize>, AnalysisError> {
        if parameters.iter().all(|p| p.is_leg_level()) {
            return Ok(None);
        }
        match window {
            Some(w) => self.window_index(w).map(Some),
            None => Err(AnalysisError::NoWindow {
                parameter: parameters
                    .iter()
                    .find(|p| !p.is_leg_level())
                    .map_or("", |p| p.name())
                    .to_owned(),
            }),
        }
    }

    fn window_index(&self, name: &str) -> Result<usize, AnalysisError> {
        self.windows
            .iter()
            .position(|w| w.name() == name)
            .ok_or_else(|| AnalysisError::UnknownWindow {
                window: name.to_owned(),
                known: self.windows.iter().map(|w| w.name().to_owned()).collect(),
            })
    }
}

/// `cycle_0_25` = [0, 25] % of the cycle.
fn cycle_0_25() -> Window {
    Window::fixed(CYCLE_0_25, 0.0, 25.0).expect("0–25 % is a valid window")
}

/// Errors of an analysis set-up (the data themselves never make an analysis fail:
/// what cannot be computed is reported as such).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// A correlation or comparison names a window that is not defined.
    #[error("unknown window `{window}` (defined: {})", known.join(", "))]
    UnknownWindow { window: String, known: Vec<String> },
    /// A unit of analysis other than `leg` or `patient`.
    #[error("unknown unit of analysis `{0}`: expected leg or patient")]
    UnknownUnit(String),
    /// A parameter name that does not exist.
    #[error("unknown parameter `{name}` (known: {})", Parameter::every().map(|p| p.name()).collect::<Vec<_>>().join(", "))]
    UnknownParameter { name: String },
    /// A windowed parameter asked without a window.
    #[error("parameter `{parameter}` is the mean over a window: write {parameter}@WINDOW")]
    NoWindow { parameter: String },
    /// A leg-level parameter where a curve is needed.
    #[error("`{name}` is a leg-level parameter (one number per leg): it has no curve over the gait cycle")]
    NotACurve { name: String },
    /// A parameter whose data the inputs lack (an optional kinematics column, a
    /// spatiotemporal table or column).
    #[error("parameter `{parameter}`: {reason}")]
    MissingData { parameter: String, reason: String },
    /// The normative set cannot score the legs (a variable it lacks).
    #[error("the gait indices (gps, gvs_*): {0}")]
    Normative(String),
    /// A design that cannot be run (an unpaired test in a paired design, …).
    #[error("{0}")]
    Design(String),
    /// An invalid statistics option (alpha, permutations).
    #[error("{context}: {source}")]
    Stats {
        context: &'static str,
        #[source]
        source: StatsError,
    },
}

/// The unpaired test `test` of `a` against `b`.
fn unpaired_stats(test: Test, a: &[f64], b: &[f64]) -> ComparisonStats {
    let mut stats = match test {
        Test::Welch => {
            ComparisonStats::from_ttest(test, TTestRecord::compute(a, b, Variance::Welch))
        }
        Test::MannWhitney => paired::test_stats(test, a, b),
        _ => {
            ComparisonStats::from_ttest(Test::Student, TTestRecord::compute(a, b, Variance::Pooled))
        }
    };
    stats.note = small_note(a.len(), b.len(), false);
    stats
}

/// Looks up a parameter by its output name (`ankle_plantarflexion`, `knee_power`,
/// `gps`, `gvs_knee_flexion`, `cadence`, ...).
pub fn parameter(name: &str) -> Result<Parameter, AnalysisError> {
    Parameter::from_name(name.trim()).ok_or_else(|| AnalysisError::UnknownParameter {
        name: name.to_owned(),
    })
}

/// A parameter with a curve over the gait cycle (a windowed one): for `gaitkit
/// curves`' variables and regressions. A leg-level name is an error saying so.
pub fn curve_parameter(name: &str) -> Result<Parameter, AnalysisError> {
    let p = parameter(name)?;
    if p.is_leg_level() {
        return Err(AnalysisError::NotACurve {
            name: name.trim().to_owned(),
        });
    }
    Ok(p)
}

/// A `PARAMETER@WINDOW` of a windowed parameter, or the bare name of a leg-level one
/// (`gps`, `gvs_knee_flexion`, `cadence`): the parameter and its window (`None` for a
/// leg-level parameter). `defined` are the window names known.
pub fn parameter_at(spec: &str, defined: &[&str]) -> Result<(Parameter, Option<String>), String> {
    match spec.split_once('@') {
        Some((p, w)) => {
            let p = parameter(p).map_err(|e| e.to_string())?;
            let w = w.trim();
            if p.is_leg_level() {
                return Err(format!(
                    "`{}` is a leg-level parameter with no window: write it without @{w}",
                    p.name()
                ));
            }
            if !defined.contains(&w) {
                return Err(format!(
                    "no window named `{w}` (defined: {})",
                    defined.join(", ")
                ));
            }
            Ok((p, Some(w.to_owned())))
        }
        None => {
            let p = parameter(spec).map_err(|e| e.to_string())?;
            if p.is_leg_level() {
                Ok((p, None))
            } else {
                Err(format!(
                    "`{}` is the mean over a window: write PARAMETER@WINDOW, e.g. {}@stance (leg-level parameters such as gps or cadence take no window)",
                    spec.trim(),
                    p.name()
                ))
            }
        }
    }
}

/// A leg left out of one test, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeftOut {
    pub patient_id: String,
    pub side: Side,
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
    pub group: String,
    /// The condition of the legs described (only when the tables have a `condition`
    /// column: then a group is described in each condition, never pooled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    pub parameter: String,
    /// The window (null for age, body mass and the leg-level parameters).
    pub window: Option<String>,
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
    pub left_out: Vec<LeftOut>,
}

/// One row of `correlations`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrelationRow {
    pub group: String,
    /// The window of the windowed parameters (null when both are leg-level).
    pub window: Option<String>,
    pub x: Parameter,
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
    pub legs: usize,
    pub patients: usize,
    /// Patients with two legs entered as independent pairs (0 with unit patient).
    pub patients_with_two_legs: usize,
    pub left_out: Vec<LeftOut>,
}

/// A pair that could not be formed, and why (a paired design never drops a leg
/// silently).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unmatched {
    pub patient_id: String,
    pub side: Side,
    pub visit_date: NaiveDate,
    pub condition: Option<String>,
    pub reason: String,
}

impl Unmatched {
    fn of(key: &LegKey, reason: impl Into<String>) -> Self {
        Unmatched {
            patient_id: key.patient_id.clone(),
            side: key.side,
            visit_date: key.visit_date,
            condition: key.condition.clone(),
            reason: reason.into(),
        }
    }
}

/// The statistics of one comparison, whatever its test: the t-test keys of the output
/// contract (null where a test has no such quantity) and the keys every design shares.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonStats {
    /// `student`, `welch`, `mann_whitney`, `paired_t` or `wilcoxon`.
    pub test: Test,
    /// Observations of a and of b (the number of pairs in a paired design).
    pub n_a: usize,
    pub n_b: usize,
    pub mean_a: Option<f64>,
    pub mean_b: Option<f64>,
    /// Mean difference a − b (paired: the mean of the pairs' differences).
    pub mean_diff: Option<f64>,
    /// 95 % CI of the mean difference (t-tests).
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    /// t and its df (t-tests).
    pub t: Option<f64>,
    pub df: Option<f64>,
    /// Two-sided p-value (scipy's defaults).
    pub p: Option<f64>,
    /// Hedges' g (unpaired t-tests).
    pub hedges_g: Option<f64>,
    /// Why the test is null.
    pub reason: Option<String>,
    /// The test statistic as scipy reports it: t; U of group a; Wilcoxon's
    /// W = min(W+, W−).
    pub statistic: Option<f64>,
    /// = `mean_diff` (the name every design shares).
    pub mean_difference: Option<f64>,
    /// Pairs (paired designs; null for unpaired).
    pub n_pairs: Option<usize>,
    /// How p was obtained (`t`, `exact`, `normal_approximation`, …).
    pub p_method: Option<String>,
    /// A caution, e.g. fewer than 5 observations in a group.
    pub note: Option<String>,
}

impl ComparisonStats {
    fn from_ttest(test: Test, r: TTestRecord) -> Self {
        ComparisonStats {
            test,
            n_a: r.n_a,
            n_b: r.n_b,
            mean_a: r.mean_a,
            mean_b: r.mean_b,
            mean_diff: r.mean_diff,
            ci_low: r.ci_low,
            ci_high: r.ci_high,
            t: r.t,
            df: r.df,
            p: r.p,
            hedges_g: r.hedges_g,
            reason: r.reason,
            statistic: r.t,
            mean_difference: r.mean_diff,
            n_pairs: None,
            p_method: r.p.map(|_| "t".to_owned()),
            note: None,
        }
    }
}

/// Below this many observations in a group (or pairs), a test carries a note and no
/// summary verdict rests on it.
pub const SMALL_N: usize = 5;

fn small_note(n_a: usize, n_b: usize, paired: bool) -> Option<String> {
    if paired {
        (n_a < SMALL_N).then(|| format!("n < {SMALL_N}: only {n_a} pairs; read with caution"))
    } else {
        (n_a.min(n_b) < SMALL_N).then(|| {
            format!("n < {SMALL_N} in a group (n_a = {n_a}, n_b = {n_b}); read with caution")
        })
    }
}

/// One row of `comparisons`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonRow {
    pub parameter: Parameter,
    /// The window (null for a leg-level parameter).
    pub window: Option<String>,
    /// `deg`, `N·m/kg` or `W/kg`.
    pub unit: &'static str,
    /// `unpaired`, `paired` or `left_right`.
    pub design: Design,
    /// Unpaired: the two groups. Paired: both the group; left–right: `involved` and
    /// `other` within the group.
    pub group_a: String,
    pub group_b: String,
    /// The group of a paired design (null for unpaired).
    pub group: Option<String>,
    /// The conditions compared (paired by condition), or the one condition an
    /// unpaired comparison is restricted to (both the same); null otherwise.
    pub condition_a: Option<String>,
    pub condition_b: Option<String>,
    /// test, n_a, n_b, mean_a, mean_b, mean_diff, ci_low, ci_high, t, df, p,
    /// hedges_g, reason, statistic, mean_difference, n_pairs, p_method, note
    /// (flattened).
    #[serde(flatten)]
    pub stats: ComparisonStats,
    /// p after the report's adjustment (`= p` with `adjust: none`).
    pub p_adjusted: Option<f64>,
    pub legs_a: usize,
    pub legs_b: usize,
    pub patients_a: usize,
    pub patients_b: usize,
    /// Patients with two legs entered as independent observations, both groups
    /// together (0 with unit patient).
    pub patients_with_two_legs: usize,
    pub left_out: Vec<LeftOut>,
    /// Legs of a paired design without their pair, with the reason (empty for
    /// unpaired).
    pub unmatched: Vec<Unmatched>,
}

/// Everything `gaitkit analyze` prints; the output contract's `cohort`,
/// `descriptives`, `correlations`, `comparisons` plus `settings`, `windows`, `skipped`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisReport {
    pub cohort: CohortReport,
    pub settings: Settings,
    pub windows: Vec<Window>,
    pub descriptives: Vec<DescriptiveRow>,
    pub correlations: Vec<CorrelationRow>,
    pub comparisons: Vec<ComparisonRow>,
    pub skipped: Vec<Skipped>,
}

/// The analysis of [`AnalysisConfig`] on a cohort.
#[derive(Debug)]
pub enum Analysis {}

/// Where a [`Field`] is for every leg ([`Context::locate`]).
#[derive(Debug, Clone, Copy)]
enum Located {
    Table(params::ValueAt),
    Age,
    Mass,
}

/// A value an observation may carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Field {
    /// A parameter over the window of this index (`None`: a leg-level parameter).
    Param(Parameter, Option<usize>),
    Age,
    Mass,
}

impl Field {
    /// The field of `p`, over window `w` for a windowed parameter (a leg-level one has
    /// none, whatever window its spec names).
    fn of(p: Parameter, w: Option<usize>) -> Field {
        Field::Param(p, if p.is_leg_level() { None } else { w })
    }
}

/// An included leg with what the analysis reads of it.
struct LegView<'a> {
    key: &'a LegKey,
    group: &'a str,
    params: &'a params::LegParams,
    age_years: Option<f64>,
    body_mass_kg: Option<f64>,
    involved: Option<bool>,
}

/// The observations of one group for some fields.
struct Gathered {
    /// One vector per field, all the same length (the n of the test).
    values: Vec<Vec<f64>>,
    legs: usize,
    patients: usize,
    patients_with_two_legs: usize,
    left_out: Vec<LeftOut>,
}

struct Context<'a> {
    table: &'a ParamTable,
    legs: Vec<LegView<'a>>,
    groups_present: BTreeSet<&'a str>,
    windows: &'a [Window],
    unit: Unit,
}

impl<'a> Context<'a> {
    fn new(
        cohort: &'a Cohort,
        legs: &'a LegsTable,
        table: &'a ParamTable,
        windows: &'a [Window],
        unit: Unit,
    ) -> Self {
        let record: HashMap<&LegKey, usize> = cohort
            .included()
            .iter()
            .map(|i| (&i.key, i.record))
            .collect();
        let views = table
            .legs()
            .iter()
            .map(|l| {
                let rec = record.get(&l.key).and_then(|&r| legs.legs().get(r));
                LegView {
                    key: &l.key,
                    group: &l.group,
                    params: l,
                    age_years: rec.and_then(|r| r.age_years),
                    body_mass_kg: rec.and_then(|r| r.body_mass_kg),
                    involved: rec.and_then(|r| r.involved),
                }
            })
            .collect();
        Context {
            table,
            legs: views,
            groups_present: cohort.included().iter().map(|i| i.group.as_str()).collect(),
            windows,
            unit,
        }
    }

    fn value(&self, leg: &LegView<'_>, field: Field) -> Option<f64> {
        self.value_at(leg, self.locate(field))
    }

    /// Where each leg has `field`: found once for the legs of a gather.
    fn locate(&self, field: Field) -> Located {
        match field {
            Field::Param(p, w) => Located::Table(
                self.table
                    .locate(p, w.map_or("", |w| self.windows[w].name())),
            ),
            Field::Age => Located::Age,
            Field::Mass => Located::Mass,
        }
    }

    #[inline]
    fn value_at(&self, leg: &LegView<'_>, at: Located) -> Option<f64> {
        match at {
            Located::Table(at) => self.table.value_at(leg.params, at),
            Located::Age => leg.age_years,
            Located::Mass => leg.body_mass_kg,
        }
    }

    fn missing_reason(&self, field: Field) -> String {
        match field {
            Field::Param(p, None) => leg_level_missing(p),
            Field::Param(p, Some(w)) => format!(
                "no {} value over {} (an empty sample in the window)",
                p.name(),
                self.windows[w].name()
            ),
            Field::Age => "age_years is empty".into(),
            Field::Mass => "body_mass_kg is empty".into(),
        }
    }

    /// The group's observations with every field present, per the unit of analysis.
    fn gather(&self, group: &str, condition: Option<&str>, fields: &[Field]) -> Gathered {
        let mut left_out = Vec::new();
        let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
        let in_condition =
            |l: &LegView<'_>| condition.is_none() || l.key.condition.as_deref() == condition;
        let at: Vec<(Field, Located)> = fields.iter().map(|f| (*f, self.locate(*f))).collect();
        for leg in self
            .legs
            .iter()
            .filter(|l| l.group == group && in_condition(l))
        {
            let mut vals = Vec::with_capacity(fields.len());
            let mut missing = None;
            for &(f, at) in &at {
                match self.value_at(leg, at) {
                    Some(v) => vals.push(v),
                    None => {
                        missing = Some(f);
                        break;
                    }
                }
            }
            match missing {
                Some(f) => left_out.push(LeftOut::of(leg.key, self.missing_reason(f))),
                None => rows.push((leg.key.patient_id.as_str(), vals)),
            }
        }
        let (values, patients, two) = by_unit(&rows, fields.len(), self.unit);
        Gathered {
            values,
            legs: rows.len(),
            patients,
            patients_with_two_legs: two,
            left_out,
        }
    }

    fn missing_group(&self, group: &str) -> Option<String> {
        missing_group(&self.groups_present, group)
    }
}

fn missing_group(present: &BTreeSet<&str>, group: &str) -> Option<String> {
    (!present.contains(group)).then(|| {
        NotComputable::MissingGroup {
            group: group.to_owned(),
        }
        .to_string()
    })
}

/// Observations per the unit of analysis from `(patient_id, values)` rows of one
/// group: the value vectors (one per field), the number of patients, and the
/// patients with more than one leg entered as independent observations.
fn by_unit<V: AsRef<[f64]>>(
    rows: &[(&str, V)],
    fields: usize,
    unit: Unit,
) -> (Vec<Vec<f64>>, usize, usize) {
    let patients = patients_of(rows);
    let mut values = vec![Vec::with_capacity(patients.len()); fields];
    match unit {
        Unit::Leg => {
            for (_, vals) in rows {
                for (k, v) in vals.as_ref().iter().enumerate() {
                    values[k].push(*v);
                }
            }
            let two = patients.iter().filter(|idx| idx.len() > 1).count();
            (values, patients.len(), two)
        }
        Unit::Patient => {
            for idx in &patients {
                for (k, out) in values.iter_mut().enumerate() {
                    let sum: f64 = idx.iter().map(|&i| rows[i].1.as_ref()[k]).sum();
                    out.push(sum / idx.len() as f64);
                }
            }
            (values, patients.len(), 0)
        }
    }
}

/// The rows of each patient, patients in order of first appearance. Rows in the
/// cohort's order are sorted by patient, each patient's rows one run: then no hash
/// map is needed (it was most of the statistics' time at 4,000 legs).
fn patients_of<V>(rows: &[(&str, V)]) -> Vec<Vec<usize>> {
    let mut patients: Vec<Vec<usize>> = Vec::new();
    if rows.windows(2).all(|w| w[0].0 <= w[1].0) {
        for (i, (p, _)) in rows.iter().enumerate() {
            match patients.last_mut() {
                Some(run) if rows[run[0]].0 == *p => run.push(i),
                _ => patients.push(vec![i]),
            }
        }
        return patients;
    }
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(rows.len());
    for (i, (p, _)) in rows.iter().enumerate() {
        let k = *index.entry(p).or_insert_with(|| {
            patients.push(Vec::new());
            patients.len() - 1
        });
        patients[k].push(i);
    }
    patients
}

/// Why a leg has no value of a leg-level parameter.
fn leg_level_missing(p: Parameter) -> String {
    match p {
        Parameter::Gps => "no gps value (a GVS variable is missing for this leg)".to_owned(),
        Parameter::Gvs(_) => format!(
            "no {} value (the variable is missing for this leg)",
            p.name()
        ),
        _ => format!(
            "no {} value (the spatiotemporal table has no cycle of this leg with one)",
            p.name()
        ),
    }
}

/// Whether the kinematics have the column of a windowed parameter (leg-level ones are
/// checked by [`LegInputs::check`]).
fn present(kinematics: &Kinematics, p: Parameter) -> bool {
    p.curve_source()
        .is_none_or(|(c, _)| kinematics.columns().contains(&c))
}

fn absent_reason(p: Parameter) -> String {
    format!(
        "the kinematics have no `{}` column (needed for {})",
        p.curve_source().map_or("", |(c, _)| c.name()),
        p.name()
    )
}

/// What the leg-level parameters are computed from, besides the kinematics: the
/// normative set of `gps` and `gvs_*` (default: the shipped Schwartz et al. 2008 set
/// at the free speed) and the spatiotemporal table of the spatiotemporal parameters.
#[derive(Debug, Clone, Copy, Default)]
pub struct LegInputs<'a> {
    pub normative: Option<&'a NormativeSet>,
    pub spatiotemporal: Option<&'a SpatiotemporalTable>,
}

impl LegInputs<'_> {
    /// Error unless the inputs hold what `p` needs: an optional kinematics column
    /// (naming the kinematics files), a spatiotemporal table and its column (naming
    /// the table). The study's core columns are not checked here: an absent one skips
    /// its statistics, as before.
    fn check(&self, kinematics: &Kinematics, p: Parameter) -> Result<(), AnalysisError> {
        let missing = |reason: String| AnalysisError::MissingData {
            parameter: p.name().to_owned(),
            reason,
        };
        match p {
            Parameter::Optional(c) if !kinematics.columns().contains(&c) => {
                Err(missing(format!(
                    "the kinematics ({}) have no `{}` column",
                    kinematics
                        .files()
                        .iter()
                        .map(|f| f.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                    c.name()
                )))
            }
            Parameter::Spatiotemporal(s) => match self.spatiotemporal {
                None => Err(missing(
                    "no spatiotemporal table was given (--spatiotemporal FILE, or [data] spatiotemporal in the study file; `gaitkit import-c3d --spatiotemporal-out` writes one)".to_owned(),
                )),
                Some(t) if !t.columns().contains(&s) => Err(missing(format!(
                    "the spatiotemporal table {} has no `{}` column",
                    t.path().display(),
                    s.column()
                ))),
                Some(_) => Ok(()),
            },
            _ => Ok(()),
        }
    }
}

fn p_value_settings(p: PValue) -> (&'static str, Option<u64>, Option<u64>) {
    match p {
        PValue::Exact(perm) => ("permutation", Some(perm.permutations()), Some(perm.seed())),
        PValue::Auto => ("auto", None, None),
        _ => ("t_approx", None, None),
    }
}

impl Analysis {
    /// Runs `config` on the included legs of `cohort` (`legs` supplies age and body
    /// mass, `kinematics` the curves).
    ///
    /// Errors only on a set-up problem (a window name not in `config.windows`); data
    /// on which a statistic is undefined give records with nulls and reasons.
    pub fn run(
        cohort: &Cohort,
        kinematics: &Kinematics,
        legs: &LegsTable,
        config: &AnalysisConfig,
    ) -> Result<AnalysisReport, AnalysisError> {
        Analysis::run_with(cohort, kinematics, legs, config, LegInputs::default())
    }

    /// [`Analysis::run`] with the inputs of the leg-level parameters (`gps`, `gvs_*`
    /// against `inputs.normative`, the spatiotemporal parameters from
    /// `inputs.spatiotemporal`). Asking for a parameter whose data the inputs lack (an
    /// optional kinematics column, a spatiotemporal table or column) is an error
    /// naming the parameter and the file.
    pub fn run_with(
        cohort: &Cohort,
        kinematics: &Kinematics,
        legs: &LegsTable,
        config: &AnalysisConfig,
        inputs: LegInputs<'_>,
    ) -> Result<AnalysisReport, AnalysisError> {
        let asked: Vec<Parameter> = config
            .correlations
            .iter()
            .flat_map(|c| [c.x, c.y])
            .chain(config.comparisons.iter().map(|c| c.parameter))
            .chain(config.paired.iter().map(|c| c.parameter))
            .collect();
        for p in &asked {
            inputs.check(kinematics, *p)?;
        }
        let mut skipped = Vec::new();
        let mut corr_specs = Vec::new();
        for c in &config.correlations {
            let w = config.spec_window(c.window.as_deref(), &[c.x, c.y])?;
            match [c.x, c.y].into_iter().find(|p| !present(kinematics, *p)) {
                Some(p) => skipped.push(Skipped {
                    kind: "correlation",
                    what: format!("{} vs {}", c.x, c.y),
                    window: c.window.clone(),
                    reason: absent_reason(p),
                }),
                None => corr_specs.push((c, w)),
            }
        }
        let mut comp_specs = Vec::new();
        for c in &config.comparisons {
            let w = config.spec_window(c.window.as_deref(), &[c.parameter])?;
            if present(kinematics, c.parameter) {
                comp_specs.push((c, w));
            } else {
                skipped.push(Skipped {
                    kind: "comparison",
                    what: c.parameter.name().to_owned(),
                    window: c.window.clone(),
                    reason: absent_reason(c.parameter),
                });
            }
        }

        let mut paired_specs = Vec::new();
        for c in &config.paired {
            let w = config.spec_window(c.window.as_deref(), &[c.parameter])?;
            if !c.test.is_paired() {
                return Err(AnalysisError::Design(format!(
                    "{} is not a paired test (paired designs use paired_t or wilcoxon)",
                    c.test.name()
                )));
            }
            if present(kinematics, c.parameter) {
                paired_specs.push((c, w));
            } else {
                skipped.push(Skipped {
                    kind: "comparison",
                    what: c.parameter.name().to_owned(),
                    window: c.window.clone(),
                    reason: absent_reason(c.parameter),
                });
            }
        }
        for c in &config.comparisons {
            if c.test.is_some_and(Test::is_paired) {
                return Err(AnalysisError::Design(format!(
                    "{} is a paired test: an unpaired comparison uses student, welch or mann_whitney",
                    c.test.map_or("", Test::name)
                )));
            }
        }

        let mut table = ParamTable::compute(cohort, kinematics, &config.windows);
        if asked
            .iter()
            .any(|p| matches!(p, Parameter::Gps | Parameter::Gvs(_)))
        {
            let shipped;
            let set = match inputs.normative {
                Some(s) => s,
                None => {
                    shipped = NormativeTable::schwartz2008()
                        .and_then(|t| t.at_speed(DEFAULT_SPEED))
                        .map_err(|e| AnalysisError::Normative(e.to_string()))?;
                    &shipped
                }
            };
            table = table
                .with_gait_indices(kinematics, set)
                .map_err(|e| AnalysisError::Normative(e.to_string()))?;
        }
        if let Some(st) = inputs.spatiotemporal {
            table = table.with_spatiotemporal(st);
        }
        let ctx = Context::new(cohort, legs, &table, &config.windows, config.unit);

        // Descriptives: every parameter × window used, then age and body mass.
        let mut fields: Vec<Field> = Vec::new();
        let mut use_field = |f: Field| {
            if !fields.contains(&f) {
                fields.push(f);
            }
        };
        for (c, w) in &corr_specs {
            use_field(Field::of(c.x, *w));
            use_field(Field::of(c.y, *w));
        }
        for (c, w) in &comp_specs {
            use_field(Field::of(c.parameter, *w));
        }
        for (c, w) in &paired_specs {
            use_field(Field::of(c.parameter, *w));
        }
        fields.push(Field::Age);
        fields.push(Field::Mass);
        // With conditions, each group is described in each condition (in order of
        // first appearance among the included legs): the legs of different
        // conditions are the same legs measured twice, never pooled.
        let mut conditions: Vec<Option<String>> = Vec::new();
        for inc in cohort.included() {
            if !conditions.contains(&inc.key.condition) {
                conditions.push(inc.key.condition.clone());
            }
        }
        if conditions.is_empty() {
            conditions.push(None);
        }
        let mut descriptives = Vec::new();
        for (group, condition) in config
            .groups()
            .into_iter()
            .flat_map(|g| conditions.iter().map(move |c| (g.clone(), c.clone())))
        {
            for f in &fields {
                let g = ctx.gather(&group, condition.as_deref(), &[*f]);
                let mut stats = DescriptivesRecord::compute(&g.values[0]);
                if let Some(r) = ctx.missing_group(&group) {
                    stats.reason = Some(r);
                }
                let (parameter, window, unit) = match f {
                    Field::Param(p, w) => (
                        p.name().to_owned(),
                        w.map(|w| config.windows[w].name().to_owned()),
                        p.unit(),
                    ),
                    Field::Age => ("age_years".to_owned(), None, "years"),
                    Field::Mass => ("body_mass_kg".to_owned(), None, "kg"),
                };
                descriptives.push(DescriptiveRow {
                    group: group.clone(),
                    condition: condition.clone(),
                    parameter,
                    window,
                    unit,
                    stats,
                    legs: g.legs,
                    patients: g.patients,
                    patients_with_two_legs: g.patients_with_two_legs,
                    left_out: g.left_out,
                });
            }
        }

        let mut correlations: Vec<CorrelationRow> = corr_specs
            .iter()
            .map(|(c, w)| {
                let g = ctx.gather(
                    &c.group,
                    c.condition.as_deref(),
                    &[Field::of(c.x, *w), Field::of(c.y, *w)],
                );
                let mut stats = match c.method {
                    CorrMethod::Spearman => {
                        SpearmanRecord::compute(&g.values[0], &g.values[1], config.p_value)
                    }
                    CorrMethod::Pearson => paired::pearson_record(&g.values[0], &g.values[1]),
                };
                if let Some(r) = ctx.missing_group(&c.group) {
                    stats.reason = Some(r);
                }
                CorrelationRow {
                    group: c.group.clone(),
                    window: c.window.clone(),
                    x: c.x,
                    y: c.y,
                    condition: c.condition.clone(),
                    method: c.method,
                    stats,
                    p_adjusted: None,
                    legs: g.legs,
                    patients: g.patients,
                    patients_with_two_legs: g.patients_with_two_legs,
                    left_out: g.left_out,
                }
            })
            .collect();

        let mut comparisons: Vec<ComparisonRow> = comp_specs
            .iter()
            .map(|(c, w)| {
                let f = [Field::of(c.parameter, *w)];
                let a = ctx.gather(&c.group_a, c.condition.as_deref(), &f);
                let b = ctx.gather(&c.group_b, c.condition.as_deref(), &f);
                let test = c.test.unwrap_or(match config.variance {
                    Variance::Welch => Test::Welch,
                    _ => Test::Student,
                });
                let mut stats = unpaired_stats(test, &a.values[0], &b.values[0]);
                if let Some(r) = ctx
                    .missing_group(&c.group_a)
                    .or_else(|| ctx.missing_group(&c.group_b))
                {
                    stats.reason = Some(r);
                }
                let mut left_out = a.left_out;
                left_out.extend(b.left_out);
                ComparisonRow {
                    parameter: c.parameter,
                    window: c.window.clone(),
                    unit: c.parameter.unit(),
                    design: Design::Unpaired,
                    group_a: c.group_a.clone(),
                    group_b: c.group_b.clone(),
                    group: None,
                    condition_a: c.condition.clone(),
                    condition_b: c.condition.clone(),
                    stats,
                    p_adjusted: None,
                    legs_a: a.legs,
                    legs_b: b.legs,
                    patients_a: a.patients,
                    patients_b: b.patients,
                    patients_with_two_legs: a.patients_with_two_legs + b.patients_with_two_legs,
                    left_out,
                    unmatched: Vec::new(),
                }
            })
            .collect();
        for (spec, w) in &paired_specs {
            comparisons.push(paired::compare(&ctx, spec, *w));
        }

        // One family: every computable p of the report.
        let ps: Vec<Option<f64>> = correlations
            .iter()
            .map(|c| c.stats.p)
            .chain(comparisons.iter().map(|c| c.stats.p))
            .collect();
        let adjusted =
            adjust_available(&ps, config.adjust).map_err(|source| AnalysisError::Stats {
                context: "adjusting p-values",
                source,
            })?;
        let slots = correlations
            .iter_mut()
            .map(|c| &mut c.p_adjusted)
            .chain(comparisons.iter_mut().map(|c| &mut c.p_adjusted));
        for (slot, q) in slots.zip(adjusted) {
            *slot = q;
        }

        let (spearman_p, permutations, seed) = p_value_settings(config.p_value);
        Ok(AnalysisReport {
            cohort: cohort.report().clone(),
            settings: Settings {
                unit: config.unit,
                test: config.variance,
                spearman_p,
                permutations,
                seed,
                adjust: config.adjust,
                confidence_level: CONFIDENCE_LEVEL,
            },
            windows: config.windows.clone(),
            descriptives,
            correlations,
            comparisons,
            skipped,
        })
    }
}

/// The variables of [`curves`] by default (the paper's Fig. 3 and the study's
/// variables): hip flexion, knee flexion, ankle plantarflexion, hip internal
/// rotation, pelvic retraction, foot progression — all in the paper's signs.
pub const DEFAULT_CURVE_VARIABLES: [Parameter; 6] = [
    Parameter::HipFlexion,
    Parameter::KneeFlexion,
    Parameter::AnklePlantarflexion,
    Parameter::HipInternalRotation,
    Parameter::PelvicRetraction,
    Parameter::FootProgression,
];

/// What [`curves`] compares.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesConfig {
    /// Variables, in output order (default [`DEFAULT_CURVE_VARIABLES`]).
    pub variables: Vec<Parameter>,
    /// Default `hemiplegia`.
    pub group_a: String,
    /// Default `diplegia`.
    pub group_b: String,
    /// Leg (default) or patient (a patient's curves averaged sample by sample).
    pub unit: Unit,
    /// Student (default) or Welch at each sample.
    pub variance: Variance,
    /// Significance level of the SPM inference and of the uncorrected stretches
    /// (default 0.05).
    pub alpha: Alpha,
    /// Only legs in this condition (`None`: every leg; a study with conditions
    /// compares one condition at a time).
    pub condition: Option<String>,
    /// How the curves are compared (default [`CurveMethod::Spm`]).
    pub method: CurveMethod,
    /// Two-tailed (default) or one-tailed (a above b, positive slope) SPM inference.
    pub tails: Tails,
    /// Monte-Carlo plan of [`CurveMethod::SpmPermutation`] above 10,000 permutations.
    pub permutations: SpmPermutations,
    /// Regress each variable's curve, per group, on this per-leg scalar (a parameter
    /// averaged over a window), e.g. ankle plantarflexion over stance; inferred by
    /// `method` (RFT when the method is pointwise).
    pub regress_on: Option<(Parameter, Window)>,
    /// The study's paired designs compared over the cycle ([`curves_with_legs`]; they
    /// need the legs table's `involved`): one SPM{t} of a − b per design and variable.
    pub designs: Vec<CurveDesignSpec>,
}

/// How [`curves`] compares the groups' curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[non_exhaustive]
pub enum CurveMethod {
    /// SPM{t} with random field theory inference (default).
    #[default]
    #[serde(rename = "spm")]
    Spm,
    /// SPM{t} with permutation inference.
    #[serde(rename = "spm-perm")]
    SpmPermutation,
    /// Only the t-test at each sample, uncorrected for the ~100 tests.
    #[serde(rename = "pointwise")]
    Pointwise,
}

impl CurveMethod {
    /// `spm`, `spm-perm`, `pointwise`.
    pub fn name(self) -> &'static str {
        match self {
            CurveMethod::Spm => "spm",
            CurveMethod::SpmPermutation => "spm-perm",
            CurveMethod::Pointwise => "pointwise",
        }
    }
    /// The SPM inference this method runs, if any.
    pub fn spm_inference(self) -> Option<Method> {
        match self {
            CurveMethod::Spm => Some(Method::Rft),
            CurveMethod::SpmPermutation => Some(Method::Permutation),
            CurveMethod::Pointwise => None,
        }
    }
}

impl fmt::Display for CurveMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CurveMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "spm" => Ok(CurveMethod::Spm),
            "spm-perm" => Ok(CurveMethod::SpmPermutation),
            "pointwise" => Ok(CurveMethod::Pointwise),
            other => Err(format!(
                "unknown method `{other}`: expected spm, spm-perm or pointwise"
            )),
        }
    }
}

impl Default for CurvesConfig {
    fn default() -> Self {
        CurvesConfig {
            variables: DEFAULT_CURVE_VARIABLES.to_vec(),
            group_a: GROUP_A.into(),
            group_b: GROUP_B.into(),
            unit: Unit::Leg,
            variance: Variance::Pooled,
            alpha: Alpha::default(),
            condition: None,
            method: CurveMethod::default(),
            tails: Tails::Two,
            permutations: SpmPermutations::default(),
            regress_on: None,
            designs: Vec::new(),
        }
    }
}

/// A group's mean toe-off (% of cycle) over its legs (or patients).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToeOff {
    pub group: String,
    /// n, mean, sd, sem, reason (flattened), % of cycle.
    #[serde(flatten)]
    pub stats: DescriptivesRecord,
}

/// One variable's pointwise comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableCurves {
    pub variable: Parameter,
    /// `deg`, `N·m/kg` or `W/kg`.
    pub unit: &'static str,
    /// Observations (legs or patients) in group a and b.
    pub n_a: usize,
    pub n_b: usize,
    /// Patients with two legs entered as independent curves (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// Why every sample is null (a missing group), else null.
    pub reason: Option<String>,
    /// Every sample (0, 1, …, 100 % of the cycle): each group's mean and SEM, and the
    /// uncorrected t-test at that sample (t, df, p).
    pub samples: Vec<SampleRecord>,
    /// Stretches where the uncorrected pointwise p < alpha, both ends included
    /// (% of cycle).
    pub stretches: Vec<Stretch>,
    /// The SPM{t} of a − b with its inference and clusters (`null` with method
    /// `pointwise`).
    pub spm: Option<SpmRecord>,
    pub left_out: Vec<LeftOut>,
}

/// One group's regression of a variable's curve on the per-leg scalar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegressionCurves {
    pub group: String,
    pub variable: Parameter,
    /// The scalar: `PARAMETER@WINDOW`, e.g. `ankle_plantarflexion@stance`.
    pub x: String,
    /// Observations (legs or patients) with both the curve and the scalar.
    pub n: usize,
    /// Patients with two legs entered as independent observations (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// The mean toe-off of these observations, % of cycle (null with none).
    pub toe_off_pct: Option<f64>,
    /// The SPM{t} of the slope (design `regression`).
    pub spm: SpmRecord,
    pub left_out: Vec<LeftOut>,
}

/// Everything `gaitkit curves` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvesReport {
    pub cohort: CohortReport,
    pub group_a: String,
    pub group_b: String,
    /// The condition compared (null: every leg).
    pub condition: Option<String>,
    pub unit: Unit,
    pub test: Variance,
    pub alpha: f64,
    /// `spm` (RFT), `spm-perm` or `pointwise`.
    pub method: CurveMethod,
    /// Two-tailed SPM inference.
    pub two_tailed: bool,
    /// The per-sample tests and `stretches` are not corrected for multiplicity:
    /// always `"uncorrected"`.
    pub pointwise: &'static str,
    /// Each group's mean toe-off, % of cycle.
    pub toe_off: Vec<ToeOff>,
    pub variables: Vec<VariableCurves>,
    /// With `regress_on`: per group and variable, the curve regressed on the scalar.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regressions: Option<Vec<RegressionCurves>>,
    /// With the study's paired designs ([`curves_with_legs`]): per design and
    /// variable, the SPM{t} of the pairs' differences.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub designs: Option<Vec<DesignCurves>>,
    pub skipped: Vec<Skipped>,
}

/// The SPM record of a design inferred by `method` under `config` (its reason is
/// `reason` when a group is missing).
fn spm_record(
    config: &CurvesConfig,
    method: Method,
    design: SpmDesign,
    reason: Option<&str>,
    spm: impl FnOnce() -> Result<SpmT, NotComputable>,
) -> SpmRecord {
    let result = match reason {
        Some(_) => Err(NotComputable::Numerical {
            detail: "a group is missing",
        }),
        None => spm().and_then(|s| match method {
            Method::Rft => s.rft(config.alpha, config.tails),
            Method::Permutation => s.permutation(config.alpha, config.tails, config.permutations),
        }),
    };
    let mut record = SpmRecord::of(design, config.alpha, config.tails, method, &result);
    if let Some(r) = reason {
        record.reason = Some(r.to_owned());
    }
    record
}

/// The pointwise comparison (the paper's Fig. 3) of `config.group_a` against
/// `config.group_b`: per variable, each group's mean and SEM at every % of the cycle,
/// the t-test at each sample, and the stretches where p < α; and each group's mean
/// toe-off. A leg whose curve has an empty sample (kinetics) is left out of that
/// variable with the reason.
pub fn curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    config: &CurvesConfig,
) -> Result<CurvesReport, AnalysisError> {
    if !config.designs.is_empty() {
        return Err(AnalysisError::Design(
            "paired curve designs need the legs table (involved legs): use curves_with_legs".into(),
        ));
    }
    let present_groups: BTreeSet<&str> =
        cohort.included().iter().map(|i| i.group.as_str()).collect();
    let legs = curve_legs(cohort, kinematics, config.condition.as_deref());
    let group_reason = missing_group(&present_groups, &config.group_a)
        .or_else(|| missing_group(&present_groups, &config.group_b));

    let toe_off = [&config.group_a, &config.group_b]
        .into_iter()
        .map(|g| {
            let rows: Vec<(&str, [f64; 1])> = legs
                .iter()
                .filter(|(inc, _)| &inc.group == g)
                .map(|(inc, c)| (inc.key.patient_id.as_str(), [c.foot_off_pct()]))
                .collect();
            let (v, _, _) = by_unit(&rows, 1, config.unit);
            let mut stats = DescriptivesRecord::compute(&v[0]);
            if let Some(r) = missing_group(&present_groups, g) {
                stats.reason = Some(r);
            }
            ToeOff {
                group: g.clone(),
                stats,
            }
        })
        .collect();

    let mut variables = Vec::new();
    let mut skipped = Vec::new();
    for &var in &config.variables {
        if !present(kinematics, var) {
            skipped.push(Skipped {
                kind: "curve",
                what: var.name().to_owned(),
                window: None,
                reason: absent_reason(var),
            });
            continue;
        }
        let mut left_out = Vec::new();
        let mut group_curves = Vec::with_capacity(2);
        let mut two_total = 0;
        for g in [&config.group_a, &config.group_b] {
            let mut rows: Vec<(&str, [f64; GRID_LEN])> = Vec::new();
            for (inc, c) in legs.iter().filter(|(inc, _)| &inc.group == g) {
                let y = params::curve(c, var);
                match y.iter().position(|v| !v.is_finite()) {
                    Some(k) => left_out.push(LeftOut::of(
                        &inc.key,
                        format!(
                            "no {} value at {k} % of the cycle (empty sample)",
                            var.name()
                        ),
                    )),
                    None => rows.push((inc.key.patient_id.as_str(), y)),
                }
            }
            let (columns, _, two) = by_unit(&rows, GRID_LEN, config.unit);
            two_total += two;
            // by_unit returns one vector per sample; Curves wants one row per leg.
            let n = columns.first().map_or(0, Vec::len);
            let rows: Vec<Vec<f64>> = (0..n)
                .map(|i| columns.iter().map(|c| c[i]).collect())
                .collect();
            let curves = Curves::new(rows, GRID_LEN).map_err(|source| AnalysisError::Stats {
                context: "building the curves",
                source,
            })?;
            group_curves.push(curves);
        }
        let pw = pointwise(
            &group_curves[0],
            &group_curves[1],
            config.variance,
            config.alpha,
        )
        .map_err(|source| AnalysisError::Stats {
            context: "pointwise comparison",
            source,
        })?;
        let spm = config.method.spm_inference().map(|method| {
            spm_record(
                config,
                method,
                SpmDesign::TwoSample,
                group_reason.as_deref(),
                || SpmT::two_sample(&group_curves[0], &group_curves[1], config.variance),
            )
        });
        variables.push(VariableCurves {
            variable: var,
            unit: var.unit(),
            n_a: group_curves[0].legs(),
            n_b: group_curves[1].legs(),
            patients_with_two_legs: two_total,
            reason: group_reason.clone(),
            samples: pw.records(),
            stretches: pw.stretches().to_vec(),
            spm,
            left_out,
        });
    }
    let regressions = config.regress_on.as_ref().map(|(xp, window)| {
        let mut out = Vec::new();
        if !present(kinematics, *xp) {
            skipped.push(Skipped {
                kind: "regression",
                what: format!("{}@{}", xp.name(), window.name()),
                window: Some(window.name().to_owned()),
                reason: absent_reason(*xp),
            });
            return out;
        }
        for g in [&config.group_a, &config.group_b] {
            for v in variables.iter().map(|v| v.variable) {
                out.push(regression(
                    &legs,
                    g,
                    v,
                    *xp,
                    window,
                    config,
                    &present_groups,
                ));
            }
        }
        out
    });
    Ok(CurvesReport {
        cohort: cohort.report().clone(),
        group_a: config.group_a.clone(),
        group_b: config.group_b.clone(),
        condition: config.condition.clone(),
        unit: config.unit,
        test: config.variance,
        alpha: config.alpha.value(),
        method: config.method,
        two_tailed: config.tails == Tails::Two,
        pointwise: "uncorrected",
        toe_off,
        variables,
        regressions,
        designs: None,
        skipped,
    })
}

/// [`curves`], and with `config.designs` the study's paired designs over the cycle
/// ([`design_curves`]; `legs` gives each leg's `involved`).
pub fn curves_with_legs(
    cohort: &Cohort,
    kinematics: &Kinematics,
    legs: &LegsTable,
    config: &CurvesConfig,
) -> Result<CurvesReport, AnalysisError> {
    let plain = CurvesConfig {
        designs: Vec::new(),
        ..config.clone()
    };
    let mut report = curves(cohort, kinematics, &plain)?;
    if !config.designs.is_empty() {
        report.designs = Some(design_curves(
            cohort,
            kinematics,
            legs,
            config,
            &config.designs,
        )?);
    }
    Ok(report)
}

/// An included leg and its curves.
type CurveLegRef<'a> = (
    &'a crate::cohort::Included,
    &'a crate::ingest::kinematics::LegCurves,
);

/// The included legs with kinematics, in `condition` when given.
fn curve_legs<'a>(
    cohort: &'a Cohort,
    kinematics: &'a Kinematics,
    condition: Option<&str>,
) -> Vec<CurveLegRef<'a>> {
    cohort
        .included()
        .iter()
        .filter(|inc| condition.is_none() || inc.key.condition.as_deref() == condition)
        .filter_map(|inc| kinematics.get(&inc.key).map(|c| (inc, c)))
        .collect()
}

/// Per group and variable, the variable's curve regressed on the per-leg scalar `x`
/// averaged over `window` (the legs of `config.condition`, per `config.unit`),
/// inferred as `config` says (RFT when its method is pointwise): the regressions of
/// [`curves`] with `regress_on`, for any groups. A variable the kinematics lack gives
/// a record whose every leg is left out with the reason.
pub fn regression_curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    groups: &[String],
    variables: &[Parameter],
    x: Parameter,
    window: &Window,
    config: &CurvesConfig,
) -> Vec<RegressionCurves> {
    let present_groups: BTreeSet<&str> =
        cohort.included().iter().map(|i| i.group.as_str()).collect();
    let legs = curve_legs(cohort, kinematics, config.condition.as_deref());
    let mut out = Vec::new();
    for g in groups {
        for v in variables {
            out.push(regression(&legs, g, *v, x, window, config, &present_groups));
        }
    }
    out
}

/// One group's regression of `var`'s curve on `xp` over `window`, per leg (or
/// patient: the curve and the scalar averaged over the patient's legs).
fn regression(
    legs: &[CurveLegRef<'_>],
    group: &str,
    var: Parameter,
    xp: Parameter,
    window: &Window,
    config: &CurvesConfig,
    present_groups: &BTreeSet<&str>,
) -> RegressionCurves {
    let mut left_out = Vec::new();
    let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
    for (inc, c) in legs.iter().filter(|(inc, _)| inc.group == group) {
        let y = params::curve(c, var);
        let x = window.mean(&params::curve(c, xp), c.foot_off_pct());
        let reason = match (y.iter().position(|v| !v.is_finite()), x) {
            (Some(k), _) => Some(format!(
                "no {} value at {k} % of the cycle (empty sample)",
                var.name()
            )),
            (None, None) => Some(format!(
                "no {} value over {} (an empty sample in the window)",
                xp.name(),
                window.name()
            )),
            (None, Some(x)) => {
                let mut row = y.to_vec();
                row.push(x);
                row.push(c.foot_off_pct());
                rows.push((inc.key.patient_id.as_str(), row));
                None
            }
        };
        if let Some(reason) = reason {
            left_out.push(LeftOut::of(&inc.key, reason));
        }
    }
    let (columns, _, two) = by_unit(&rows, GRID_LEN + 2, config.unit);
    let n = columns.first().map_or(0, Vec::len);
    let toe_off_pct = (n > 0).then(|| columns[GRID_LEN + 1].iter().sum::<f64>() / n as f64);
    let curves: Vec<Vec<f64>> = (0..n)
        .map(|i| columns[..GRID_LEN].iter().map(|c| c[i]).collect())
        .collect();
    let x = columns[GRID_LEN].clone();
    let reason = missing_group(present_groups, group);
    // The regression has no uncorrected variant: with method pointwise it uses RFT.
    let method = config.method.spm_inference().unwrap_or(Method::Rft);
    let spm = spm_record(
        config,
        method,
        SpmDesign::Regression,
        reason.as_deref(),
        || {
            let y = Curves::new(curves, GRID_LEN).map_err(|_| NotComputable::Numerical {
                detail: "regression curves",
            })?;
            SpmT::regression(&y, &x)
        },
    );
    RegressionCurves {
        group: group.to_owned(),
        variable: var,
        x: format!("{}@{}", xp.name(), window.name()),
        n,
        patients_with_two_legs: two,
        toe_off_pct,
        spm,
        left_out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_config_is_the_papers() {
        let c = AnalysisConfig::study();
        assert_eq!(c.correlations.len(), 8);
        assert_eq!(c.comparisons.len(), 13);
        assert_eq!(c.groups(), ["hemiplegia", "diplegia"]);
        for name in c
            .correlations
            .iter()
            .map(|x| x.window.as_deref().unwrap())
            .chain(c.comparisons.iter().map(|x| x.window.as_deref().unwrap()))
        {
            assert!(c.window_index(name).is_ok(), "{name}");
        }
        // 0–25 % holds the samples 0..=25.
        assert_eq!(cycle_0_25().samples(60.0), 0..=25);
        assert!(c.window_index("swing").is_err());
    }

    #[test]
    fn unit_leg_counts_two_leg_patients_and_unit_patient_averages() {
        let rows = [
            ("P1", [1.0, 10.0]),
            ("P2", [2.0, 20.0]),
            ("P1", [3.0, 30.0]),
        ];
        let (v, patients, two) = by_unit(&rows, 2, Unit::Leg);
        assert_eq!(v, [vec![1.0, 2.0, 3.0], vec![10.0, 20.0, 30.0]]);
        assert_eq!((patients, two), (2, 1));
        let (v, patients, two) = by_unit(&rows, 2, Unit::Patient);
        // P1: (1 + 3)/2 = 2, (10 + 30)/2 = 20; P2 as is; patients in order of first leg.
        assert_eq!(v, [vec![2.0, 2.0], vec![20.0, 20.0]]);
        assert_eq!((patients, two), (2, 0));
        // Rows sorted by patient (the cohort's order) are grouped by runs, others
        // through a map: the same patients, in order of first appearance.
        let sorted = [("P1", ()), ("P1", ()), ("P2", ()), ("P3", ())];
        assert_eq!(patients_of(&sorted), [vec![0, 1], vec![2], vec![3]]);
        let unsorted = [("P2", ()), ("P1", ()), ("P2", ()), ("P3", ())];
        assert_eq!(patients_of(&unsorted), [vec![0, 2], vec![1], vec![3]]);
        let (v, patients, two) = by_unit(
            &[("P1", [1.0]), ("P1", [3.0]), ("P2", [5.0])],
            1,
            Unit::Patient,
        );
        assert_eq!((v, patients, two), (vec![vec![2.0, 5.0]], 2, 0));
    }

    #[test]
    fn names_parse() {
        assert_eq!("Patient".parse::<Unit>().unwrap(), Unit::Patient);
        assert!("legs".parse::<Unit>().is_err());
        assert_eq!(parameter("knee_flexion").unwrap(), Parameter::KneeFlexion);
        assert!(parameter("knee")
            .unwrap_err()
            .to_string()
            .contains("unknown parameter `knee`"));
        let present: BTreeSet<&str> = ["hemiplegia"].into_iter().collect();
        assert_eq!(missing_group(&present, "hemiplegia"), None);
        assert_eq!(
            missing_group(&present, "diplegia").as_deref(),
            Some("group `diplegia` has no observations")
        );
    }
}

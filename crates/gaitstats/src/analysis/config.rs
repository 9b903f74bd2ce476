//! What an analysis computes: its settings, windows and the specs of its
//! correlations and comparisons, the study's sets of them, parameter names, and the
//! errors of a set-up.

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use crate::stats::cluster_bootstrap::ClusterBootstrap;
use crate::stats::{Adjust, PValue, StatsError, Variance};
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
    /// The repeated-measures correlation (Bakdash & Marusich 2017) over the legs
    /// (and visits) of each patient ([`rmcorr`](crate::stats::rmcorr::rmcorr)):
    /// always on the legs, whatever the unit of analysis.
    Rmcorr,
}

impl CorrMethod {
    /// `spearman`, `pearson` or `rmcorr`.
    pub fn name(self) -> &'static str {
        match self {
            CorrMethod::Spearman => "spearman",
            CorrMethod::Pearson => "pearson",
            CorrMethod::Rmcorr => "rmcorr",
        }
    }
}

impl FromStr for CorrMethod {
    type Err = AnalysisError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "spearman" => Ok(CorrMethod::Spearman),
            "pearson" => Ok(CorrMethod::Pearson),
            "rmcorr" => Ok(CorrMethod::Rmcorr),
            _ => Err(AnalysisError::Design(format!(
                "unknown correlation method `{s}`: expected spearman, pearson or rmcorr"
            ))),
        }
    }
}

/// The confidence interval of a correlation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum CorrCi {
    /// Fisher's z (the default; rmcorr's own interval for rmcorr).
    #[default]
    FisherZ,
    /// Spearman only: the percentile interval of a seeded bootstrap that resamples
    /// patients ([`cluster_bootstrap`](crate::stats::cluster_bootstrap)).
    ClusterBootstrap(ClusterBootstrap),
}

impl CorrCi {
    /// `fisher_z` or `cluster_bootstrap`.
    pub fn name(self) -> &'static str {
        match self {
            CorrCi::FisherZ => "fisher_z",
            CorrCi::ClusterBootstrap(_) => "cluster_bootstrap",
        }
    }
}

impl Serialize for CorrCi {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// One correlation to compute: `x` against `y` over `window` in `group` (and, when the
/// study has conditions, in one `condition`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct CorrelationSpec {
    /// The group whose legs are correlated.
    pub group: String,
    /// A window name of [`AnalysisConfig::windows`], for the windowed parameters of the
    /// pair; `None` when both are leg-level (`gps`, `cadence`, …).
    pub window: Option<String>,
    /// The first variable.
    pub x: Parameter,
    /// The second variable.
    pub y: Parameter,
    /// Only legs in this condition (`None`: every leg of the group).
    pub condition: Option<String>,
    /// Spearman (default), Pearson or rmcorr.
    pub method: CorrMethod,
    /// The confidence interval (Fisher's z unless a Spearman asks for the cluster
    /// bootstrap).
    pub ci: CorrCi,
}

/// The design of a comparison: who is compared with whom (two independent groups,
/// the two observations of a pair, or the two legs of a patient). Not the SPM's
/// linear model, which is [`SpmDesign`](crate::stats::spm::SpmDesign).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ComparisonDesign {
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
    /// The parameter compared.
    pub parameter: Parameter,
    /// A window name of [`AnalysisConfig::windows`]; `None` for a leg-level parameter.
    pub window: Option<String>,
    /// Group a (differences are a − b).
    pub group_a: String,
    /// Group b.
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
    Conditions {
        /// Condition a (differences are a − b).
        a: String,
        /// Condition b.
        b: String,
    },
    /// The same leg (and condition) at its first and at its last visit (a = first).
    Visits,
    /// The involved leg (a) and the other leg (b) of one patient at one visit.
    LeftRight,
}

/// One paired comparison: `parameter` over `window` within `group`, paired as
/// `pairing` says, by `test` ([`Test::PairedT`] or [`Test::Wilcoxon`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PairedSpec {
    /// The parameter compared.
    pub parameter: Parameter,
    /// `None` for a leg-level parameter.
    pub window: Option<String>,
    /// The group whose legs are paired.
    pub group: String,
    /// How the two observations of a pair are found.
    pub pairing: Pairing,
    /// The paired test: [`Test::PairedT`] or [`Test::Wilcoxon`], or the mixed model
    /// [`Test::Lmm`] on the pairs' observations.
    pub test: Test,
    /// Pairs by visit or left–right: only legs in this condition (`None`: every leg;
    /// a study with conditions asks one condition at a time, so that the pairs of
    /// different conditions never enter one test). Ignored when pairing by condition.
    pub condition: Option<String>,
}

/// What [`run`](super::run) computes, and how.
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

impl AnalysisConfig {
    /// An analysis over `windows` that computes nothing yet: leg as the unit,
    /// Student's t-test, t-approximation p, no adjustment (the paper's settings); the
    /// caller adds the correlations and comparisons (with [`correlation_set`],
    /// [`comparison_set`], [`study_comparisons`]). A study's analysis is defined by
    /// its study file (`gait_study::Study`), not here.
    ///
    /// [`correlation_set`]: Self::correlation_set
    /// [`comparison_set`]: Self::comparison_set
    /// [`study_comparisons`]: Self::study_comparisons
    pub fn new(windows: Vec<Window>) -> Self {
        AnalysisConfig {
            unit: Unit::Leg,
            variance: Variance::Pooled,
            p_value: PValue::TApprox,
            adjust: Adjust::None,
            windows,
            correlations: Vec::new(),
            comparisons: Vec::new(),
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
                            ci: CorrCi::FisherZ,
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
    /// stance; ankle moment and power over stance (left out by [`run`](super::run), and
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
    pub(super) fn spec_window(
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

    pub(super) fn window_index(&self, name: &str) -> Result<usize, AnalysisError> {
        self.windows
            .iter()
            .position(|w| w.key() == name)
            .ok_or_else(|| AnalysisError::UnknownWindow {
                window: name.to_owned(),
                known: self.windows.iter().map(|w| w.key()).collect(),
            })
    }
}

/// `cycle_0_25` = [0, 25] % of the cycle.
pub(super) fn cycle_0_25() -> Window {
    Window::fixed(CYCLE_0_25, 0.0, 25.0).expect("0–25 % is a valid window")
}

/// Errors of an analysis set-up (the data themselves never make an analysis fail:
/// what cannot be computed is reported as such).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// A correlation or comparison names a window that is not defined.
    #[error("unknown window `{window}` (defined: {})", known.join(", "))]
    UnknownWindow {
        /// The name asked.
        window: String,
        /// The windows defined.
        known: Vec<String>,
    },
    /// A unit of analysis other than `leg` or `patient`.
    #[error("unknown unit of analysis `{0}`: expected leg or patient")]
    UnknownUnit(String),
    /// A parameter name that does not exist.
    #[error("unknown parameter `{name}` (known: {})", Parameter::every().map(|p| p.name()).collect::<Vec<_>>().join(", "))]
    UnknownParameter {
        /// The name asked.
        name: String,
    },
    /// A windowed parameter asked without a window.
    #[error("parameter `{parameter}` is the mean over a window: write {parameter}@WINDOW")]
    NoWindow {
        /// The parameter.
        parameter: String,
    },
    /// A leg-level parameter where a curve is needed.
    #[error("`{name}` is a leg-level parameter (one number per leg): it has no curve over the gait cycle")]
    NotACurve {
        /// The name asked.
        name: String,
    },
    /// A parameter whose data the inputs lack (an optional kinematics column, a
    /// spatiotemporal table or column).
    #[error("parameter `{parameter}`: {reason}")]
    MissingData {
        /// The parameter.
        parameter: String,
        /// What the inputs lack, naming the file.
        reason: String,
    },
    /// The normative set cannot score the legs (a variable it lacks).
    #[error("the gait indices (gps, gvs_*): {0}")]
    Normative(String),
    /// A design that cannot be run (an unpaired test in a paired design, …).
    #[error("{0}")]
    Design(String),
    /// An invalid statistics option (alpha, permutations).
    #[error("{context}: {source}")]
    Stats {
        /// What was being set up, e.g. `adjusting p-values`.
        context: &'static str,
        #[source]
        /// The invalid option.
        source: StatsError,
    },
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

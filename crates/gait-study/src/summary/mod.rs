//! The model beside the clinic: for each proximal variable, the simulator's predicted
//! change (soleus, gastrocnemius, both; over the stance postures and in crouch) beside
//! the cohort's Spearman correlations of plantarflexion with that variable (each group
//! of the study, stance and mid-stance), with a verdict in plain words; then the
//! model's crouch attenuation beside the groups' measured hip and knee flexion in
//! stance.
//!
//! Every number comes from one run of `gaitstats::analysis::run` and the
//! model runs passed in — the same calls `gaitkit analyze` and `gaitkit simulate`
//! make; nothing is computed a second way (the one transformation, hip extension =
//! −hip flexion, flips the sign of rho and is stated).

use gaitstats::analysis::{
    self, regression_curves, AnalysisConfig, AnalysisReport, CorrelationSpec, CurveMethod,
    CurvesConfig, RegressionCurves, Unit, SMALL_N,
};
use gaitstats::stats::spm::Tails;
use gaitstats::stats::Alpha;
use gaitstats::window::Span;
use gaitstats::{Cohort, Kinematics, LegsTable, Parameter, Window};
use serde::Serialize;
use triceps_sim::claims::{self, ClaimVerdict};
use triceps_sim::{Angles, Muscle, Parameters, RunResult, Side};

use crate::error::{Result, StudyError};
use crate::p_value::{format_p, PStyle};
use crate::study::Study;

mod clinic;
mod conclusion;
mod model;
mod run;
mod stance;
mod variable_claims;
mod verdicts;

use clinic::{summary_regressions, summary_row};
pub use conclusion::{Conclusion, ModelUncertainty, Pattern};
use model::{attenuation, model_effect};
pub use run::{run, run_until, ModelInputs, SummaryError};
pub use stance::cluster_text;
pub use variable_claims::{ClaimOnVariable, FailedCriterion, VariableClaims};
use verdicts::{explanation, verdict};
pub use verdicts::{Agreement, GroupVerdict};

use triceps_sim::sensitivity::SUMMARY_VARIABLES;
/// The stance postures the model's "stance" effect averages over and the model
/// change below which a stance mean has no direction: one definition, in
/// `triceps-sim`, for the summary and the sensitivity study.
pub use triceps_sim::sensitivity::{NO_EFFECT_DEG, STANCE_POSTURES};

/// Every posture the summary reads: the stance postures, standing and crouch.
pub const SUMMARY_POSTURES: [&str; STANCE_POSTURES.len() + 2] = {
    let mut all = [""; STANCE_POSTURES.len() + 2];
    let mut i = 0;
    while i < STANCE_POSTURES.len() {
        all[i] = STANCE_POSTURES[i];
        i += 1;
    }
    all[i] = "standing";
    all[i + 1] = "crouch";
    all
};

/// A correlation "agrees" or "contradicts" when its p is below this.
pub const ALPHA: f64 = 0.05;

/// The windows of the summary's correlations.
pub const SUMMARY_WINDOWS: [&str; 2] = ["stance", "midstance"];

/// The method the verdicts rest on, as the verdicts name it.
pub const SPM_METHOD: &str = "SPM{t} regression, RFT, α 0.05";

/// A proximal variable: the model's angle and the clinical parameter it is read
/// against.
struct Proximal {
    /// The model's name (`changes_deg` key).
    model: &'static str,
    /// The clinical parameter correlated with plantarflexion.
    clinic: Parameter,
    /// +1, or −1 where the model's angle is the negative of the clinical one.
    sign: f64,
    /// What a positive / negative change does, in words.
    positive: &'static str,
    negative: &'static str,
    /// A positive / negative change as a noun ("more pelvic retraction").
    positive_noun: &'static str,
    negative_noun: &'static str,
}

/// The proximal variables, in the order (and with the names) of
/// [`SUMMARY_VARIABLES`]: entry `i` describes `SUMMARY_VARIABLES[i]`.
const PROXIMAL: [Proximal; SUMMARY_VARIABLES.len()] = [
    Proximal {
        model: SUMMARY_VARIABLES[0],
        clinic: Parameter::PelvicRetraction,
        sign: 1.0,
        positive: "retracts the pelvis",
        negative: "protracts the pelvis",
        positive_noun: "pelvic retraction",
        negative_noun: "pelvic protraction",
    },
    Proximal {
        model: SUMMARY_VARIABLES[1],
        clinic: Parameter::HipInternalRotation,
        sign: 1.0,
        positive: "rotates the hip internally",
        negative: "rotates the hip externally",
        positive_noun: "hip internal rotation",
        negative_noun: "hip external rotation",
    },
    Proximal {
        model: SUMMARY_VARIABLES[2],
        clinic: Parameter::HipAdduction,
        sign: 1.0,
        positive: "adducts the hip",
        negative: "abducts the hip",
        positive_noun: "hip adduction",
        negative_noun: "hip abduction",
    },
    Proximal {
        model: SUMMARY_VARIABLES[3],
        clinic: Parameter::HipFlexion,
        sign: -1.0,
        positive: "extends the hip",
        negative: "flexes the hip",
        positive_noun: "hip extension",
        negative_noun: "hip flexion",
    },
    Proximal {
        model: SUMMARY_VARIABLES[4],
        clinic: Parameter::PelvisObliquity,
        sign: 1.0,
        positive: "raises the pelvis on that side",
        negative: "lowers the pelvis on that side",
        positive_noun: "pelvic rise on that side",
        negative_noun: "pelvic drop on that side",
    },
    Proximal {
        model: SUMMARY_VARIABLES[5],
        clinic: Parameter::PelvisTilt,
        sign: 1.0,
        positive: "tilts the pelvis anteriorly",
        negative: "tilts the pelvis posteriorly",
        positive_noun: "anterior pelvic tilt",
        negative_noun: "posterior pelvic tilt",
    },
];

/// The model's change of one variable for one muscle condition.
#[derive(Debug, Clone, Serialize)]
pub struct ModelEffect {
    /// The muscle condition (soleus, gastrocnemius, both).
    pub muscle: Muscle,
    /// Mean change over [`STANCE_POSTURES`], deg.
    pub stance_mean_deg: f64,
    /// Smallest change over the stance postures, deg.
    pub stance_min_deg: f64,
    /// Largest change over the stance postures, deg.
    pub stance_max_deg: f64,
    /// How many of the stance postures change in the direction of the mean.
    pub stance_postures_agreeing: usize,
    /// How many stance postures the mean is over.
    pub stance_postures: usize,
    /// Change in standing and in crouch, deg.
    pub standing_deg: f64,
    /// Change in crouch, deg.
    pub crouch_deg: f64,
}

/// One clinical correlation as the summary reads it.
#[derive(Debug, Clone, Serialize)]
pub struct ClinicCell {
    /// The study group.
    pub group: String,
    /// The window of the correlation (`stance`, `midstance`).
    pub window: String,
    /// The clinical parameter correlated with `ankle_plantarflexion`.
    pub y: Parameter,
    /// +1, or −1 when rho is read for the negated parameter (hip extension).
    pub sign: f64,
    /// Legs in the correlation.
    pub n: usize,
    /// Patients those legs belong to.
    pub patients: usize,
    /// Patients with both legs in the correlation (not independent observations
    /// when the unit is the leg).
    pub patients_with_two_legs: usize,
    /// rho of plantarflexion with the model's variable (sign × rho of y).
    pub rho: Option<f64>,
    /// p of the Spearman correlation.
    pub p: Option<f64>,
    /// How p was obtained (`t_approx`, `enumeration`, …).
    pub p_method: Option<String>,
    /// Why rho or p is null.
    pub reason: Option<String>,
    /// The same question at every % of the cycle: the SPM{t} regression of the
    /// variable's curve on the legs' plantarflexion averaged over this window.
    pub spm: CellSpm,
}

/// A clinic cell's SPM{t} regression (in the model variable's sign).
#[derive(Debug, Clone, Serialize)]
pub struct CellSpm {
    /// [`SPM_METHOD`]: `SPM{t} regression, RFT, α 0.05` (two-tailed).
    pub method: &'static str,
    /// The per-leg regressor, e.g. `ankle_plantarflexion@stance`.
    pub x: String,
    /// The curve regressed: the clinical parameter (`hip_flexion` for hip_extension).
    pub curve: Parameter,
    /// +1, or −1 when the model's variable has no curve of its own (hip extension =
    /// −hip flexion): t and the clusters' signs are then those of −curve.
    pub sign: f64,
    /// Legs with the curve and the regressor.
    pub n: usize,
    /// The window on the cycle, % of cycle (stance ends at the legs' mean toe-off).
    pub window_pct: Option<[f64; 2]>,
    /// Stance on the cycle: 0 % to the regression's legs' mean foot off, % of cycle
    /// (null when the legs have no foot off).
    pub stance_pct: Option<[f64; 2]>,
    /// Critical threshold t*.
    pub threshold: Option<f64>,
    /// Every supra-threshold cluster of the slope's SPM{t}, and whether it lies
    /// (at least partly) within the window.
    pub clusters: Vec<CellCluster>,
    /// Why the SPM{t} is not computable (null when it is).
    pub reason: Option<String>,
    /// Stated when the curve is not the model variable's own (its sign flipped).
    pub note: Option<String>,
}

/// One supra-threshold cluster of a [`CellSpm`].
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CellCluster {
    /// % of cycle (interpolated, as spm1d's).
    pub start_pct: f64,
    /// End of the cluster, % of cycle.
    pub end_pct: f64,
    /// Length of the cluster, % of cycle.
    pub extent_pct: f64,
    /// Cluster-level p (RFT).
    pub p: f64,
    /// +1: plantarflexion goes with more of the model's variable; −1: with less.
    pub sign: i8,
    /// Overlaps the cell's window.
    pub in_window: bool,
    /// The cluster's part within stance (0 % to the legs' mean foot off), % of
    /// cycle: `[start, end]`, null when the cluster lies in swing only or the legs
    /// have no foot off.
    pub stance_part_pct: Option<[f64; 2]>,
    /// Share of stance the cluster covers, 0–1 (null without a foot off).
    pub stance_share: Option<f64>,
    /// The cluster's part after foot off (swing), % of cycle (null when none).
    pub swing_part_pct: Option<[f64; 2]>,
}

/// One row of the summary.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    /// The model's variable (one of `SUMMARY_VARIABLES`).
    pub variable: &'static str,
    /// The model's change per muscle condition.
    pub model: Vec<ModelEffect>,
    /// The clinic's cells: each group × window.
    pub clinic: Vec<ClinicCell>,
    /// What the paper's claims say of this variable in this model (the claims
    /// evaluated once, on the summary's runs: [`SummaryReport::claims`]).
    pub model_claims: VariableClaims,
    /// Each group's verdict (stance window), typed; [`SummaryRow::verdict`] joins
    /// their words after the model's.
    pub groups: Vec<GroupVerdict>,
    /// The verdict, in plain words.
    pub verdict: String,
}

/// The model's proximal effect in crouch against standing, for one muscle.
#[derive(Debug, Clone, Serialize)]
pub struct Attenuation {
    /// The muscle condition.
    pub muscle: Muscle,
    /// Sum of the absolute changes of the six hip and pelvis angles, deg.
    pub standing_sum_abs_deg: f64,
    /// The same sum, mean over the stance postures, deg.
    pub stance_mean_sum_abs_deg: f64,
    /// The same sum in crouch, deg.
    pub crouch_sum_abs_deg: f64,
    /// crouch / standing (docs/specification/model.md's claim 4 holds below 0.5).
    pub crouch_over_standing: Option<f64>,
}

/// A measured group difference in stance flexion.
#[derive(Debug, Clone, Serialize)]
pub struct FlexionDifference {
    /// The parameter compared (hip or knee flexion).
    pub parameter: Parameter,
    /// The window it is averaged over.
    pub window: String,
    /// The first group (a).
    pub group_a: String,
    /// The second group (b).
    pub group_b: String,
    /// Legs in group a.
    pub n_a: usize,
    /// Legs in group b.
    pub n_b: usize,
    /// Mean of group a, deg.
    pub mean_a: Option<f64>,
    /// Mean of group b, deg.
    pub mean_b: Option<f64>,
    /// a − b, deg.
    pub mean_diff: Option<f64>,
    /// p of the t-test.
    pub p: Option<f64>,
    /// Why the difference is not computable (null when it is).
    pub reason: Option<String>,
}

/// The whole summary (JSON).
#[derive(Debug, Clone, Serialize)]
pub struct SummaryReport {
    /// Which inputs and study were used.
    pub data: DataNote,
    /// The study's groups, in order (the clinic cells' groups).
    pub groups: Vec<String>,
    /// The condition whose legs the correlations use (null without conditions).
    pub condition: Option<String>,
    /// The unit of analysis of the correlations (`leg`, `patient`).
    pub unit: Unit,
    /// The model's posture set.
    pub posture_set: String,
    /// The stance postures the model's stance effect averages over.
    pub stance_postures: Vec<&'static str>,
    /// One row per proximal variable.
    pub rows: Vec<SummaryRow>,
    /// The paper's four claims against the summary's runs (`triceps_sim::claims`,
    /// as `gaitkit simulate` reports them; empty when the runs lack a posture a claim
    /// needs, `claims_reason` says which).
    pub claims: Vec<ClaimVerdict>,
    /// Why the claims were not evaluated (null when they were).
    pub claims_reason: Option<String>,
    /// The model's crouch attenuation, per muscle condition.
    pub attenuation: Vec<Attenuation>,
    /// The groups' measured stance hip and knee flexion.
    pub flexion: Vec<FlexionDifference>,
    /// Attenuation and flexion in words.
    pub explanation: String,
    /// One conclusion per group: what the pattern is consistent with, how strong
    /// the evidence is and what the model's uncertainty does to it.
    pub conclusions: Vec<Conclusion>,
    /// The cohort the correlations are over.
    pub cohort: gaitstats::cohort::CohortReport,
    /// The model's parameters.
    pub model_parameters: Parameters,
}

/// Which inputs and study were used.
#[derive(Debug, Clone, Serialize)]
pub struct DataNote {
    /// The legs table read.
    pub legs: String,
    /// The kinematics files or patterns read.
    pub kinematics: Vec<String>,
    /// True for the shipped sample, which is synthetic, not patient data.
    pub synthetic_sample: bool,
    /// The study's name and file (null when built in).
    pub study: String,
    /// The study file (null when built in).
    pub study_file: Option<String>,
}

impl DataNote {
    /// The note of a study run on the given tables: the study's name and file come from
    /// the study, so every front end words them alike.
    pub fn of(
        study: &crate::Study,
        legs: String,
        kinematics: Vec<String>,
        synthetic_sample: bool,
    ) -> Self {
        DataNote {
            legs,
            kinematics,
            synthetic_sample,
            study: study.name().to_owned(),
            study_file: study.path().map(|p| p.display().to_string()),
        }
    }
}

/// The analysis the summary reads: the study's settings and groups with the six
/// proximal correlations per group (in the study's first condition, if it has
/// conditions) and window, and stance hip and knee flexion compared between the
/// first two groups.
pub fn summary_config(study: &Study) -> AnalysisConfig {
    let mut config = study.analysis_config().clone();
    let groups = study.group_names();
    let condition = study.conditions().first().cloned();
    let ys: Vec<Parameter> = PROXIMAL.iter().map(|p| p.clinic).collect();
    config.correlations = AnalysisConfig::correlation_set(
        &groups.iter().map(String::as_str).collect::<Vec<_>>(),
        &SUMMARY_WINDOWS,
        &[Parameter::AnklePlantarflexion],
        &ys,
    )
    .into_iter()
    .map(|c| CorrelationSpec {
        condition: condition.clone(),
        ..c
    })
    .collect();
    config.comparisons = match study.curve_groups() {
        Some((a, b)) => {
            let mut c = AnalysisConfig::comparison_set(
                &a,
                &b,
                &[Parameter::HipFlexion, Parameter::KneeFlexion],
                &["stance"],
            );
            for s in &mut c {
                s.condition = condition.clone();
            }
            c
        }
        None => Vec::new(),
    };
    config.paired = Vec::new();
    config
}

/// What the summary reads of the clinic.
pub struct ClinicInput<'a> {
    /// The cohort.
    pub cohort: &'a Cohort,
    /// The kinematics.
    pub kinematics: &'a Kinematics,
    /// The legs table.
    pub legs: &'a LegsTable,
    /// Which inputs and study were used.
    pub data: DataNote,
}

/// Whether `runs` hold every posture the summary reads × the three muscle conditions
/// on the right leg in `posture_set`; `Err` names the first posture missing.
pub fn check_runs(runs: &[RunResult], posture_set: &str) -> Result<()> {
    for p in SUMMARY_POSTURES {
        let covered = Muscle::ALL.iter().all(|m| {
            runs.iter().any(|r| {
                r.posture == p
                    && r.muscle == *m
                    && r.side == Side::Right
                    && r.posture_set == posture_set
            })
        });
        if !covered {
            return Err(StudyError::MissingPosture {
                posture_set: posture_set.to_owned(),
                posture: p.to_owned(),
                needed: SUMMARY_POSTURES.iter().map(|s| (*s).to_owned()).collect(),
            });
        }
    }
    Ok(())
}

/// Puts the analysis of the clinic (with [`summary_config`]) beside the model
/// `runs`, which must cover [`SUMMARY_POSTURES`] × the three muscle conditions on the
/// right leg of `posture_set` ([`check_runs`]).
pub fn assemble(
    study: &Study,
    clinic: ClinicInput<'_>,
    posture_set: &str,
    params: Parameters,
    runs: &[RunResult],
) -> Result<SummaryReport> {
    check_runs(runs, posture_set)?;
    let runs: Vec<RunResult> = runs
        .iter()
        .filter(|r| r.side == Side::Right && r.posture_set == posture_set)
        .cloned()
        .collect();
    let runs = runs.as_slice();
    let analysis = analysis::run(
        clinic.cohort,
        clinic.kinematics,
        clinic.legs,
        &summary_config(study),
    )?;
    let groups = study.group_names();
    let regressions = summary_regressions(study, &clinic)?;
    let mut postures: Vec<String> = Vec::new();
    for r in runs {
        if !postures.contains(&r.posture) {
            postures.push(r.posture.clone());
        }
    }
    let (claims, claims_reason) = match claims::evaluate(runs, &postures) {
        Ok(c) => (c, None),
        Err(e) => (Vec::new(), Some(e.to_string())),
    };
    let rows = PROXIMAL
        .iter()
        .map(|p| {
            let on = VariableClaims::of(p.model, &claims, claims_reason.as_deref());
            summary_row(p, runs, &analysis, &groups, &regressions, on)
        })
        .collect();
    let attenuation: Vec<Attenuation> = Muscle::ALL.iter().map(|m| attenuation(*m, runs)).collect();
    let flexion: Vec<FlexionDifference> = analysis
        .comparisons
        .iter()
        .map(|c| FlexionDifference {
            parameter: c.parameter,
            window: c.window.clone().unwrap_or_default(),
            group_a: c.group_a.clone(),
            group_b: c.group_b.clone(),
            n_a: c.stats.n_a,
            n_b: c.stats.n_b,
            mean_a: c.stats.mean_a,
            mean_b: c.stats.mean_b,
            mean_diff: c.stats.mean_diff,
            p: c.stats.p,
            reason: c.stats.reason.clone(),
        })
        .collect();
    let explanation = explanation(&attenuation, &flexion);
    let mut report = SummaryReport {
        data: clinic.data,
        groups,
        condition: study.conditions().first().cloned(),
        unit: study.analysis_config().unit,
        posture_set: posture_set.to_owned(),
        stance_postures: STANCE_POSTURES.to_vec(),
        rows,
        claims,
        claims_reason,
        attenuation,
        flexion,
        explanation,
        conclusions: Vec::new(),
        cohort: analysis.cohort.clone(),
        model_parameters: params,
    };
    report.conclusions = conclusion::conclusions(&report, None);
    Ok(report)
}

impl SummaryReport {
    /// The sensitivity study `report` (read from `path`) put beside this summary: for
    /// every model value (each variable's stance mean, standing and crouch change per
    /// muscle) its band over the samples, and for every verdict the share of samples
    /// whose direction agrees.
    pub fn beside(
        &self,
        path: &std::path::Path,
        report: &triceps_sim::sensitivity::Report,
    ) -> std::result::Result<
        triceps_sim::sensitivity::Beside,
        triceps_sim::sensitivity::SensitivityError,
    > {
        let values: Vec<triceps_sim::sensitivity::ModelValue> = self
            .rows
            .iter()
            .flat_map(|row| {
                row.model
                    .iter()
                    .map(|m| triceps_sim::sensitivity::ModelValue {
                        variable: row.variable,
                        muscle: m.muscle,
                        stance_mean_deg: m.stance_mean_deg,
                        standing_deg: m.standing_deg,
                        crouch_deg: m.crouch_deg,
                    })
            })
            .collect();
        let verdicts: Vec<(&str, &str)> = self
            .rows
            .iter()
            .map(|r| (r.variable, r.verdict.as_str()))
            .collect();
        report.beside(path, &self.posture_set, &values, &verdicts)
    }

    /// Words the model's uncertainty (a sensitivity study read beside this summary)
    /// into every group's conclusion: the conclusions are rebuilt with it.
    pub fn set_uncertainty(&mut self, uncertainty: &ModelUncertainty) {
        self.conclusions = conclusion::conclusions(self, Some(uncertainty));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_proximal_variable_is_a_model_angle() {
        for p in &PROXIMAL {
            assert!(Angles::NAMES.contains(&p.model), "{}", p.model);
        }
    }

    #[test]
    fn the_spm_alpha_is_the_summary_alpha() {
        assert_eq!(Alpha::default().value(), ALPHA);
        assert!(SPM_METHOD.contains("α 0.05"));
    }

    #[test]
    fn p_below_a_thousandth_is_written_as_such() {
        assert_eq!(format_p(0.0004, PStyle::Threshold), "<0.001");
        assert_eq!(format_p(0.0123, PStyle::Threshold), "0.012");
    }

    #[test]
    fn the_proximal_table_follows_the_summary_variables() {
        for (p, name) in PROXIMAL.iter().zip(SUMMARY_VARIABLES) {
            assert_eq!(p.model, name);
        }
        // The one variable read as the negative of its clinical parameter.
        let hip = PROXIMAL.iter().find(|p| p.model == "hip_extension");
        assert!(hip.is_some_and(|p| p.sign < 0.0 && p.clinic == Parameter::HipFlexion));
    }
}

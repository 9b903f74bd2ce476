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
    CurvesConfig, RegressionCurves, SMALL_N,
};
use gaitstats::stats::spm::Tails;
use gaitstats::stats::Alpha;
use gaitstats::window::Span;
use gaitstats::{Cohort, Kinematics, LegsTable, Parameter, Window};
use serde::Serialize;
use triceps_sim::{Angles, Muscle, Parameters, RunResult, Side};

use crate::error::{Result, StudyError};
use crate::study::Study;

/// The stance-phase start postures the model's "stance" effect averages over (the
/// weight-bearing phases from initial contact to pre-swing; toe-off is the
/// transition to swing, standing and crouch are reported on their own).
pub const STANCE_POSTURES: [&str; 5] = [
    "initial_contact",
    "loading_response",
    "mid_stance",
    "late_stance",
    "preswing",
];

/// Every posture the summary reads: the stance postures, standing and crouch.
pub const SUMMARY_POSTURES: [&str; 7] = [
    "initial_contact",
    "loading_response",
    "mid_stance",
    "late_stance",
    "preswing",
    "standing",
    "crouch",
];

/// A model change smaller than this is "no clear effect", deg.
pub const NO_EFFECT_DEG: f64 = 0.05;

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
}

const PROXIMAL: [Proximal; 6] = [
    Proximal {
        model: "pelvic_retraction",
        clinic: Parameter::PelvicRetraction,
        sign: 1.0,
        positive: "retracts the pelvis",
        negative: "protracts the pelvis",
    },
    Proximal {
        model: "hip_internal_rotation",
        clinic: Parameter::HipInternalRotation,
        sign: 1.0,
        positive: "rotates the hip internally",
        negative: "rotates the hip externally",
    },
    Proximal {
        model: "hip_adduction",
        clinic: Parameter::HipAdduction,
        sign: 1.0,
        positive: "adducts the hip",
        negative: "abducts the hip",
    },
    Proximal {
        model: "hip_extension",
        clinic: Parameter::HipFlexion,
        sign: -1.0,
        positive: "extends the hip",
        negative: "flexes the hip",
    },
    Proximal {
        model: "pelvic_obliquity",
        clinic: Parameter::PelvisObliquity,
        sign: 1.0,
        positive: "raises the pelvis on that side",
        negative: "lowers the pelvis on that side",
    },
    Proximal {
        model: "pelvic_anterior_tilt",
        clinic: Parameter::PelvisTilt,
        sign: 1.0,
        positive: "tilts the pelvis anteriorly",
        negative: "tilts the pelvis posteriorly",
    },
];

/// The change of the model angle named `name` (one of [`Angles::NAMES`]).
fn angle(a: &Angles, name: &str) -> f64 {
    // PROXIMAL names only model angles (tested below).
    Angles::NAMES
        .iter()
        .position(|n| *n == name)
        .map_or(f64::NAN, |i| a.values()[i])
}

/// The model's change of one variable for one muscle condition.
#[derive(Debug, Clone, Serialize)]
pub struct ModelEffect {
    pub muscle: Muscle,
    /// Mean change over [`STANCE_POSTURES`], deg.
    pub stance_mean_deg: f64,
    pub stance_min_deg: f64,
    pub stance_max_deg: f64,
    /// How many of the stance postures change in the direction of the mean.
    pub stance_postures_agreeing: usize,
    pub stance_postures: usize,
    /// Change in standing and in crouch, deg.
    pub standing_deg: f64,
    pub crouch_deg: f64,
}

/// One clinical correlation as the summary reads it.
#[derive(Debug, Clone, Serialize)]
pub struct ClinicCell {
    pub group: String,
    pub window: String,
    /// The clinical parameter correlated with `ankle_plantarflexion`.
    pub y: Parameter,
    /// +1, or −1 when rho is read for the negated parameter (hip extension).
    pub sign: f64,
    pub n: usize,
    /// rho of plantarflexion with the model's variable (sign × rho of y).
    pub rho: Option<f64>,
    pub p: Option<f64>,
    /// How p was obtained (`t_approx`, `enumeration`, …).
    pub p_method: Option<String>,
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
    pub end_pct: f64,
    pub extent_pct: f64,
    /// Cluster-level p (RFT).
    pub p: f64,
    /// +1: plantarflexion goes with more of the model's variable; −1: with less.
    pub sign: i8,
    /// Overlaps the cell's window.
    pub in_window: bool,
}

/// One row of the summary.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    pub variable: &'static str,
    pub model: Vec<ModelEffect>,
    pub clinic: Vec<ClinicCell>,
    pub verdict: String,
}

/// The model's proximal effect in crouch against standing, for one muscle.
#[derive(Debug, Clone, Serialize)]
pub struct Attenuation {
    pub muscle: Muscle,
    /// Sum of the absolute changes of the six hip and pelvis angles, deg.
    pub standing_sum_abs_deg: f64,
    pub stance_mean_sum_abs_deg: f64,
    pub crouch_sum_abs_deg: f64,
    /// crouch / standing (docs/specification/model.md's claim 4 holds below 0.5).
    pub crouch_over_standing: Option<f64>,
}

/// A measured group difference in stance flexion.
#[derive(Debug, Clone, Serialize)]
pub struct FlexionDifference {
    pub parameter: Parameter,
    pub window: String,
    pub group_a: String,
    pub group_b: String,
    pub n_a: usize,
    pub n_b: usize,
    pub mean_a: Option<f64>,
    pub mean_b: Option<f64>,
    /// a − b, deg.
    pub mean_diff: Option<f64>,
    pub p: Option<f64>,
    pub reason: Option<String>,
}

/// The whole summary (JSON).
#[derive(Debug, Clone, Serialize)]
pub struct SummaryReport {
    pub data: DataNote,
    /// The study's groups, in order (the clinic cells' groups).
    pub groups: Vec<String>,
    /// The condition whose legs the correlations use (null without conditions).
    pub condition: Option<String>,
    pub posture_set: String,
    pub stance_postures: Vec<&'static str>,
    pub rows: Vec<SummaryRow>,
    pub attenuation: Vec<Attenuation>,
    pub flexion: Vec<FlexionDifference>,
    pub explanation: String,
    pub cohort: gaitstats::cohort::CohortReport,
    pub model_parameters: Parameters,
}

/// Which inputs and study were used.
#[derive(Debug, Clone, Serialize)]
pub struct DataNote {
    pub legs: String,
    pub kinematics: Vec<String>,
    /// True for the shipped sample, which is synthetic, not patient data.
    pub synthetic_sample: bool,
    /// The study's name and file (null when built in).
    pub study: String,
    pub study_file: Option<String>,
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
    pub cohort: &'a Cohort,
    pub kinematics: &'a Kinematics,
    pub legs: &'a LegsTable,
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
    let rows = PROXIMAL
        .iter()
        .map(|p| summary_row(p, runs, &analysis, &groups, &regressions))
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
    Ok(SummaryReport {
        data: clinic.data,
        groups,
        condition: study.conditions().first().cloned(),
        posture_set: posture_set.to_owned(),
        stance_postures: STANCE_POSTURES.to_vec(),
        rows,
        attenuation,
        flexion,
        explanation,
        cohort: analysis.cohort.clone(),
        model_parameters: params,
    })
}

/// The change of `model` angle in the run of `posture` × `muscle` (NaN if absent —
/// [`check_runs`] rules that out before any is read).
fn change(runs: &[RunResult], posture: &str, muscle: Muscle, model: &str) -> f64 {
    runs.iter()
        .find(|r| r.posture == posture && r.muscle == muscle)
        .map_or(f64::NAN, |r| angle(&r.changes_deg, model))
}

fn model_effect(p: &Proximal, muscle: Muscle, runs: &[RunResult]) -> ModelEffect {
    let values: Vec<f64> = STANCE_POSTURES
        .iter()
        .map(|s| change(runs, s, muscle, p.model))
        .collect();
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    ModelEffect {
        muscle,
        stance_mean_deg: mean,
        stance_min_deg: values.iter().copied().fold(f64::INFINITY, f64::min),
        stance_max_deg: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        stance_postures_agreeing: values
            .iter()
            .filter(|v| v.signum() == mean.signum())
            .count(),
        stance_postures: values.len(),
        standing_deg: change(runs, "standing", muscle, p.model),
        crouch_deg: change(runs, "crouch", muscle, p.model),
    }
}

/// The regressions the verdicts read: per window of [`SUMMARY_WINDOWS`], group and
/// proximal variable, its curve on the legs' plantarflexion over that window (the
/// study's first condition, its unit of analysis), RFT at α 0.05, two-tailed.
struct Regressions {
    /// (window, the window's definition, the records; empty when a curve is absent).
    by_window: Vec<(String, Window, Vec<RegressionCurves>)>,
    /// The clinical parameters whose kinematics column is missing.
    absent: Vec<Parameter>,
}

fn summary_regressions(study: &Study, clinic: &ClinicInput<'_>) -> Result<Regressions> {
    let analysis = study.analysis_config();
    let config = CurvesConfig {
        condition: study.conditions().first().cloned(),
        unit: analysis.unit,
        // Alpha's default is 0.05 = ALPHA (tested below).
        alpha: Alpha::default(),
        method: CurveMethod::Spm,
        tails: Tails::Two,
        ..CurvesConfig::default()
    };
    let has = |p: Parameter| {
        p.curve_source()
            .is_some_and(|(c, _)| clinic.kinematics.columns().contains(&c))
    };
    let present: Vec<Parameter> = PROXIMAL
        .iter()
        .map(|p| p.clinic)
        .filter(|p| has(*p))
        .collect();
    let absent = PROXIMAL
        .iter()
        .map(|p| p.clinic)
        .filter(|p| !has(*p))
        .collect();
    let groups = study.group_names();
    let mut by_window = Vec::new();
    for w in SUMMARY_WINDOWS {
        let window = analysis
            .windows
            .iter()
            .find(|x| x.name() == w)
            .cloned()
            .ok_or_else(|| {
                StudyError::study(format!(
                    "the summary needs the window `{w}`, which study `{}` does not define",
                    study.name()
                ))
            })?;
        let records = if has(Parameter::AnklePlantarflexion) {
            regression_curves(
                clinic.cohort,
                clinic.kinematics,
                &groups,
                &present,
                Parameter::AnklePlantarflexion,
                &window,
                &config,
            )
        } else {
            Vec::new()
        };
        by_window.push((w.to_owned(), window, records));
    }
    Ok(Regressions { by_window, absent })
}

/// The SPM{t} of `p`'s curve in `group` over `window`, in the model variable's sign.
fn cell_spm(p: &Proximal, group: &str, window: &str, regs: &Regressions) -> CellSpm {
    let x = format!("{}@{window}", Parameter::AnklePlantarflexion.name());
    let note = (p.sign < 0.0).then(|| {
        format!(
            "{} has no curve of its own: the SPM{{t}} of {} with its sign flipped ({} = −{})",
            p.model,
            p.clinic.name(),
            p.model,
            p.clinic.name()
        )
    });
    let mut cell = CellSpm {
        method: SPM_METHOD,
        x,
        curve: p.clinic,
        sign: p.sign,
        n: 0,
        window_pct: None,
        threshold: None,
        clusters: Vec::new(),
        reason: None,
        note,
    };
    let Some((_, def, records)) = regs.by_window.iter().find(|(w, _, _)| w == window) else {
        cell.reason = Some(format!("no window `{window}`"));
        return cell;
    };
    if regs.absent.contains(&p.clinic) || records.is_empty() {
        let missing = if regs.absent.contains(&p.clinic) {
            p.clinic
        } else {
            Parameter::AnklePlantarflexion
        };
        cell.reason = Some(format!(
            "the kinematics have no `{}` column (needed for {})",
            missing.curve_source().map_or("", |(c, _)| c.name()),
            missing.name()
        ));
        return cell;
    }
    let Some(r) = records
        .iter()
        .find(|r| r.group == group && r.variable == p.clinic)
    else {
        cell.reason = Some("not in the regressions".into());
        return cell;
    };
    cell.n = r.n;
    cell.window_pct = match def.span() {
        Span::Stance => r.toe_off_pct.map(|t| [0.0, t]),
        Span::Fixed { start_pct, end_pct } => Some([start_pct, end_pct]),
    };
    cell.threshold = r.spm.threshold;
    cell.reason = r.spm.reason.clone();
    cell.clusters = r
        .spm
        .clusters
        .iter()
        .map(|c| CellCluster {
            start_pct: c.start_pct,
            end_pct: c.end_pct,
            extent_pct: c.extent_pct,
            p: c.p,
            sign: if p.sign < 0.0 { -c.sign } else { c.sign },
            in_window: cell
                .window_pct
                .is_some_and(|[a, b]| c.start_pct <= b && c.end_pct >= a),
        })
        .collect();
    cell
}

fn summary_row(
    p: &Proximal,
    runs: &[RunResult],
    analysis: &AnalysisReport,
    groups: &[String],
    regs: &Regressions,
) -> SummaryRow {
    let model: Vec<ModelEffect> = Muscle::ALL
        .iter()
        .map(|m| model_effect(p, *m, runs))
        .collect();
    let mut clinic = Vec::new();
    for group in groups {
        for window in SUMMARY_WINDOWS {
            let row = analysis.correlations.iter().find(|c| {
                c.group == *group
                    && c.window.as_deref() == Some(window)
                    && c.x == Parameter::AnklePlantarflexion
                    && c.y == p.clinic
            });
            clinic.push(match row {
                Some(c) => ClinicCell {
                    group: group.clone(),
                    window: window.into(),
                    y: p.clinic,
                    sign: p.sign,
                    n: c.stats.n,
                    rho: c.stats.rho.map(|r| p.sign * r),
                    p: c.stats.p,
                    p_method: c
                        .stats
                        .p_method
                        .and_then(|m| serde_json::to_value(m).ok())
                        .and_then(|v| v.as_str().map(str::to_owned)),
                    reason: c.stats.reason.clone(),
                    spm: cell_spm(p, group, window, regs),
                },
                None => ClinicCell {
                    group: group.clone(),
                    window: window.into(),
                    y: p.clinic,
                    sign: p.sign,
                    n: 0,
                    rho: None,
                    p: None,
                    p_method: None,
                    reason: Some("not in the analysis".into()),
                    spm: cell_spm(p, group, window, regs),
                },
            });
        }
    }
    let verdict = verdict(p, &model, &clinic);
    SummaryRow {
        variable: p.model,
        model,
        clinic,
        verdict,
    }
}

fn verdict(p: &Proximal, model: &[ModelEffect], clinic: &[ClinicCell]) -> String {
    let Some(both) = model.iter().find(|m| m.muscle == Muscle::Both) else {
        return "model: no run with both muscles".into();
    };
    let direction = if both.stance_mean_deg.abs() < NO_EFFECT_DEG {
        0.0
    } else {
        both.stance_mean_deg.signum()
    };
    let model_text = match direction {
        d if d > 0.0 => format!(
            "model: plantarflexor overactivity {} ({:+.2}° with both muscles, mean of {} stance postures)",
            p.positive, both.stance_mean_deg, both.stance_postures
        ),
        d if d < 0.0 => format!(
            "model: plantarflexor overactivity {} ({:+.2}° with both muscles, mean of {} stance postures)",
            p.negative, both.stance_mean_deg, both.stance_postures
        ),
        _ => format!(
            "model: no clear effect ({:+.2}° with both muscles, mean of {} stance postures)",
            both.stance_mean_deg, both.stance_postures
        ),
    };
    let mut parts = vec![model_text];
    for cell in clinic.iter().filter(|c| c.window == "stance") {
        parts.push(group_verdict(cell, direction));
    }
    parts.join("; ")
}

/// The Spearman numbers quoted beside the SPM verdict.
fn spearman_text(cell: &ClinicCell) -> String {
    match (cell.rho, cell.p) {
        (Some(rho), Some(pv)) => format!("Spearman rho {rho:.2}, p {}, n {}", fmt_p(pv), cell.n),
        _ => format!(
            "Spearman not computable: {}",
            cell.reason.as_deref().unwrap_or("no value")
        ),
    }
}

/// A cluster as the verdict quotes it: `12.3–40.1 % (t +, p 0.004)`.
fn cluster_text(c: &CellCluster) -> String {
    format!(
        "{:.1}–{:.1} % (t {}, p {})",
        c.start_pct,
        c.end_pct,
        if c.sign > 0 { "+" } else { "−" },
        fmt_p(c.p)
    )
}

/// One group's verdict: SPM{t} clusters within the window against the model's
/// `direction` (+1, −1, or 0 for no clear effect), never on fewer than
/// [`SMALL_N`] legs; the Spearman numbers quoted beside.
fn group_verdict(cell: &ClinicCell, direction: f64) -> String {
    let spm = &cell.spm;
    let rho = spearman_text(cell);
    let basis = |detail: String| format!("{}, on {}: {detail}; {rho}", spm.method, spm.x);
    if let Some(reason) = &spm.reason {
        return format!(
            "{}: not computable ({})",
            cell.group,
            basis(format!("{reason}, n {}", spm.n))
        );
    }
    let n_min = spm.n.min(cell.n);
    if n_min < SMALL_N {
        return format!(
            "{}: too few legs to judge ({})",
            cell.group,
            basis(format!("n {} < {SMALL_N}", spm.n))
        );
    }
    let window = spm
        .window_pct
        .map(|[a, b]| format!("{a:.0}–{b:.0} %"))
        .unwrap_or_else(|| "?".into());
    let inside: Vec<&CellCluster> = spm.clusters.iter().filter(|c| c.in_window).collect();
    let list = |cs: &[&CellCluster]| {
        cs.iter()
            .map(|c| cluster_text(c))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let t_star = spm.threshold.map_or("?".into(), |t| format!("{t:.2}"));
    let none = format!(
        "no supra-threshold cluster within stance {window} (t* ±{t_star}), n {}",
        spm.n
    );
    let within =
        |cs: &[&CellCluster]| format!("cluster {} within stance {window}, n {}", list(cs), spm.n);
    let (word, detail) = if direction == 0.0 {
        if inside.is_empty() {
            ("does not", none)
        } else {
            (
                "shows an association the model does not predict",
                within(&inside),
            )
        }
    } else {
        let agree: Vec<&CellCluster> = inside
            .iter()
            .copied()
            .filter(|c| f64::from(c.sign) == direction)
            .collect();
        let against: Vec<&CellCluster> = inside
            .iter()
            .copied()
            .filter(|c| f64::from(c.sign) != direction)
            .collect();
        match (agree.is_empty(), against.is_empty()) {
            (true, true) => ("does not", none),
            (false, true) => ("agrees", within(&agree)),
            (true, false) => ("contradicts it", within(&against)),
            (false, false) => (
                "is mixed",
                format!(
                    "agrees over {}, contradicts over {} within stance {window}, n {}",
                    list(&agree),
                    list(&against),
                    spm.n
                ),
            ),
        }
    };
    format!("{} {word} ({})", cell.group, basis(detail))
}

/// A p-value in words: `<0.001`, else three decimals.
pub fn fmt_p(p: f64) -> String {
    if p < 0.001 {
        "<0.001".into()
    } else {
        format!("{p:.3}")
    }
}

fn attenuation(muscle: Muscle, runs: &[RunResult]) -> Attenuation {
    let sum_abs = |posture: &str| -> f64 {
        PROXIMAL
            .iter()
            .map(|p| change(runs, posture, muscle, p.model).abs())
            .sum()
    };
    let standing = sum_abs("standing");
    let crouch = sum_abs("crouch");
    let stance =
        STANCE_POSTURES.iter().map(|s| sum_abs(s)).sum::<f64>() / STANCE_POSTURES.len() as f64;
    Attenuation {
        muscle,
        standing_sum_abs_deg: standing,
        stance_mean_sum_abs_deg: stance,
        crouch_sum_abs_deg: crouch,
        crouch_over_standing: (standing > 0.0).then(|| crouch / standing),
    }
}

fn explanation(att: &[Attenuation], flexion: &[FlexionDifference]) -> String {
    let ratio = att
        .iter()
        .find(|a| a.muscle == Muscle::Both)
        .and_then(|a| a.crouch_over_standing);
    let model = match ratio {
        Some(r) if r < 0.5 => format!(
            "In crouch the model's proximal effect (both muscles) is {:.0} % of standing's: crouch attenuates it (claim 4 holds).",
            100.0 * r
        ),
        Some(r) => format!(
            "In crouch the model's proximal effect (both muscles) is {:.0} % of standing's: the model does not show crouch removing it (claim 4 does not hold).",
            100.0 * r
        ),
        None => "The model shows no proximal effect in standing to compare crouch with.".into(),
    };
    let clinic: Vec<String> = flexion
        .iter()
        .map(|f| match (f.mean_a, f.mean_b, f.p) {
            (Some(a), Some(b), Some(p)) => format!(
                "{} over {}: {} {a:.1}°, {} {b:.1}° (p {})",
                f.parameter.name(),
                f.window,
                f.group_a,
                f.group_b,
                fmt_p(p)
            ),
            _ => format!(
                "{} over {}: not computable ({})",
                f.parameter.name(),
                f.window,
                f.reason.as_deref().unwrap_or("no value")
            ),
        })
        .collect();
    format!("{model} Measured: {}.", clinic.join("; "))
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

    fn cell(n: usize, clusters: &[(f64, f64, i8)]) -> ClinicCell {
        ClinicCell {
            group: "hemiplegia".into(),
            window: "stance".into(),
            y: Parameter::PelvicRetraction,
            sign: 1.0,
            n,
            rho: Some(0.3),
            p: Some(0.04),
            p_method: Some("t_approx".into()),
            reason: None,
            spm: CellSpm {
                method: SPM_METHOD,
                x: "ankle_plantarflexion@stance".into(),
                curve: Parameter::PelvicRetraction,
                sign: 1.0,
                n,
                window_pct: Some([0.0, 60.0]),
                threshold: Some(3.0),
                clusters: clusters
                    .iter()
                    .map(|&(a, b, sign)| CellCluster {
                        start_pct: a,
                        end_pct: b,
                        extent_pct: b - a,
                        p: 0.01,
                        sign,
                        in_window: a <= 60.0 && b >= 0.0,
                    })
                    .collect(),
                reason: None,
                note: None,
            },
        }
    }

    #[test]
    fn group_verdicts_follow_the_clusters_within_stance() {
        // The rules of docs/summary.md, one case each.
        let v = |n, c: &[(f64, f64, i8)], d| group_verdict(&cell(n, c), d);
        assert!(v(20, &[(10.0, 30.0, 1)], 1.0).starts_with("hemiplegia agrees (SPM{t} regression, RFT, α 0.05, on ankle_plantarflexion@stance: cluster 10.0–30.0 % (t +, p 0.010)"));
        assert!(v(20, &[(10.0, 30.0, 1)], -1.0).starts_with("hemiplegia contradicts it ("));
        assert!(
            v(20, &[(10.0, 30.0, 1), (40.0, 50.0, -1)], 1.0).starts_with("hemiplegia is mixed (")
        );
        // A cluster in swing only does not count.
        let swing = v(20, &[(70.0, 90.0, 1)], 1.0);
        assert!(
            swing.starts_with("hemiplegia does not (")
                && swing.contains("no supra-threshold cluster within stance 0–60 %"),
            "{swing}"
        );
        assert!(v(20, &[], 0.0).starts_with("hemiplegia does not ("));
        assert!(v(20, &[(10.0, 30.0, -1)], 0.0)
            .starts_with("hemiplegia shows an association the model does not predict ("));
        // Never on n < 5, whatever the clusters say; the Spearman numbers beside.
        let small = v(4, &[(10.0, 30.0, 1)], 1.0);
        assert!(
            small.starts_with("hemiplegia: too few legs to judge (") && small.contains("n 4 < 5"),
            "{small}"
        );
        assert!(small.contains("Spearman rho 0.30, p 0.040, n 4"), "{small}");
        let mut c = cell(20, &[]);
        c.spm.reason = Some("zero variance".into());
        assert!(group_verdict(&c, 1.0).starts_with("hemiplegia: not computable ("));
    }

    #[test]
    fn the_spm_alpha_is_the_summary_alpha() {
        assert_eq!(Alpha::default().value(), ALPHA);
        assert!(SPM_METHOD.contains("α 0.05"));
    }

    #[test]
    fn p_below_a_thousandth_is_written_as_such() {
        assert_eq!(fmt_p(0.0004), "<0.001");
        assert_eq!(fmt_p(0.0123), "0.012");
    }
}

//! `gaitkit summary`: the model beside the clinic. For each proximal variable, the
//! simulator's predicted change (soleus, gastrocnemius, both; over the stance
//! postures and in crouch) beside the cohort's Spearman correlations of
//! plantarflexion with that variable (hemiplegia and diplegia, stance and mid-stance),
//! with a verdict in plain words; then the model's crouch attenuation beside the
//! groups' measured hip and knee flexion in stance.
//!
//! Every number comes from one run of `gaitstats::analysis::Analysis::run` and one
//! sweep of `triceps_sim::Model` — the same calls `gaitkit analyze` and `gaitkit
//! simulate` make; nothing is computed a second way (the one transformation, hip
//! extension = −hip flexion, flips the sign of rho and is stated).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use gaitstats::analysis::{Analysis, AnalysisConfig, AnalysisReport, GROUP_A, GROUP_B};
use gaitstats::Parameter;
use serde::Serialize;
use triceps_sim::{Angles, Model, Muscle, Parameters, RunResult, Side};

use super::input::{CohortInput, Loaded, StudyInput};
use crate::render::{num, print_json, print_tables, Format, Table};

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

/// A model change smaller than this is "no clear effect", deg.
pub const NO_EFFECT_DEG: f64 = 0.05;

/// A correlation "agrees" or "contradicts" when its p is below this.
pub const ALPHA: f64 = 0.05;

#[derive(Args, Debug)]
pub struct SummaryArgs {
    #[command(flatten)]
    pub input: StudyInput,
    /// Posture file (TOML, the form of data/postures.toml); default: the built-in one.
    #[arg(long, value_name = "FILE")]
    pub postures: Option<PathBuf>,
    /// Posture set of the model: equinus (the paper's forefoot contact) or perry.
    #[arg(long, value_name = "NAME", default_value = "equinus")]
    pub posture_set: String,
    /// Override a model parameter by name (repeatable), as for `simulate`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
}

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
    let i = Angles::NAMES
        .iter()
        .position(|n| *n == name)
        .expect("PROXIMAL names model angles");
    a.values()[i]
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
    pub reason: Option<String>,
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
    /// crouch / standing (model.md's claim 4 holds below 0.5).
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
    pub posture_set: String,
    pub stance_postures: Vec<&'static str>,
    pub rows: Vec<SummaryRow>,
    pub attenuation: Vec<Attenuation>,
    pub flexion: Vec<FlexionDifference>,
    pub explanation: String,
    pub cohort: gaitstats::cohort::CohortReport,
    pub model_parameters: Parameters,
}

/// Which inputs were used.
#[derive(Debug, Clone, Serialize)]
pub struct DataNote {
    pub legs: String,
    pub kinematics: Vec<String>,
    /// True for the shipped sample, which is synthetic, not patient data.
    pub synthetic_sample: bool,
}

/// The analysis the summary reads: the study's settings with the six proximal
/// correlations per group and window, and stance hip and knee flexion compared.
pub fn summary_config() -> AnalysisConfig {
    let mut config = AnalysisConfig::study();
    let ys: Vec<Parameter> = PROXIMAL.iter().map(|p| p.clinic).collect();
    config.correlations = AnalysisConfig::correlation_set(
        &[GROUP_A, GROUP_B],
        &["stance", "midstance"],
        &[Parameter::AnklePlantarflexion],
        &ys,
    );
    config.comparisons = AnalysisConfig::comparison_set(
        GROUP_A,
        GROUP_B,
        &[Parameter::HipFlexion, Parameter::KneeFlexion],
        &["stance"],
    );
    config
}

pub fn run(args: &SummaryArgs) -> anyhow::Result<ExitCode> {
    let report = build(args)?;
    match args.format {
        Format::Json => print_json(&report)?,
        f => print_tables(&tables(&report), f, args.csv_dir.as_deref())?,
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs the analysis and the model sweep and puts them side by side.
pub fn build(args: &SummaryArgs) -> anyhow::Result<SummaryReport> {
    let input = args.input.resolve()?;
    let loaded = input.load()?;
    let (params, library) = super::simulate::model_inputs(&args.set, args.postures.as_deref())?;
    let set = library
        .set(&args.posture_set)
        .with_context(|| format!("--posture-set {}", args.posture_set))?;
    let model = Model::new(params.clone()).context("building the model")?;
    // The runs are independent: spread them over the machine's cores.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let runs = model
        .sweep_on(set, &Muscle::ALL, Side::Right, threads)
        .context("running the model sweep")?;
    assemble(
        &input,
        args.input.legs.is_none(),
        &loaded,
        &set.name,
        params,
        &runs,
        || unreachable!("a full right-leg sweep was just run"),
    )
}

/// Puts the analysis of `loaded` (with [`summary_config`]) beside the model `runs`.
/// `runs` must hold every posture the summary reads × the three muscle conditions on
/// the right leg; if they do not (a left-leg sweep, another set), `sweep` is called
/// for a right-leg sweep of `posture_set`.
pub fn assemble(
    input: &CohortInput,
    synthetic_sample: bool,
    loaded: &Loaded,
    posture_set: &str,
    params: Parameters,
    runs: &[RunResult],
    sweep: impl FnOnce() -> anyhow::Result<Vec<RunResult>>,
) -> anyhow::Result<SummaryReport> {
    let analysis = Analysis::run(
        &loaded.cohort,
        &loaded.kinematics,
        &loaded.legs,
        &summary_config(),
    )
    .context("running the analysis")?;
    let needed = STANCE_POSTURES.iter().chain(&["standing", "crouch"]);
    let covered = |runs: &[RunResult]| {
        needed.clone().all(|p| {
            Muscle::ALL.iter().all(|m| {
                runs.iter().any(|r| {
                    r.posture == *p
                        && r.muscle == *m
                        && r.side == Side::Right
                        && r.posture_set == posture_set
                })
            })
        })
    };
    let own;
    let runs = if covered(runs) {
        runs
    } else {
        own = sweep()?;
        if !covered(&own) {
            bail!(
                "posture set `{posture_set}` lacks a posture the summary needs ({})",
                needed.copied().collect::<Vec<_>>().join(", ")
            );
        }
        &own
    };

    let rows = PROXIMAL
        .iter()
        .map(|p| summary_row(p, runs, &analysis))
        .collect();
    let attenuation: Vec<Attenuation> = Muscle::ALL.iter().map(|m| attenuation(*m, runs)).collect();
    let flexion: Vec<FlexionDifference> = analysis
        .comparisons
        .iter()
        .map(|c| FlexionDifference {
            parameter: c.parameter,
            window: c.window.clone(),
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
        data: DataNote {
            legs: input.legs.display().to_string(),
            kinematics: input.kinematics.clone(),
            synthetic_sample,
        },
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

fn run_of<'a>(runs: &'a [RunResult], posture: &str, muscle: Muscle) -> &'a RunResult {
    runs.iter()
        .find(|r| r.posture == posture && r.muscle == muscle)
        .expect("the sweep covers every posture and muscle")
}

fn model_effect(p: &Proximal, muscle: Muscle, runs: &[RunResult]) -> ModelEffect {
    let values: Vec<f64> = STANCE_POSTURES
        .iter()
        .map(|s| angle(&run_of(runs, s, muscle).changes_deg, p.model))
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
        standing_deg: angle(&run_of(runs, "standing", muscle).changes_deg, p.model),
        crouch_deg: angle(&run_of(runs, "crouch", muscle).changes_deg, p.model),
    }
}

fn summary_row(p: &Proximal, runs: &[RunResult], analysis: &AnalysisReport) -> SummaryRow {
    let model: Vec<ModelEffect> = Muscle::ALL
        .iter()
        .map(|m| model_effect(p, *m, runs))
        .collect();
    let mut clinic = Vec::new();
    for group in [GROUP_A, GROUP_B] {
        for window in ["stance", "midstance"] {
            let row = analysis.correlations.iter().find(|c| {
                c.group == group
                    && c.window == window
                    && c.x == Parameter::AnklePlantarflexion
                    && c.y == p.clinic
            });
            clinic.push(match row {
                Some(c) => ClinicCell {
                    group: group.into(),
                    window: window.into(),
                    y: p.clinic,
                    sign: p.sign,
                    n: c.stats.n,
                    rho: c.stats.rho.map(|r| p.sign * r),
                    p: c.stats.p,
                    reason: c.stats.reason.clone(),
                },
                None => ClinicCell {
                    group: group.into(),
                    window: window.into(),
                    y: p.clinic,
                    sign: p.sign,
                    n: 0,
                    rho: None,
                    p: None,
                    reason: Some("not in the analysis".into()),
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
    let both = model
        .iter()
        .find(|m| m.muscle == Muscle::Both)
        .expect("three conditions");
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
        let text = match (cell.rho, cell.p) {
            (Some(rho), Some(pv)) => {
                let stats = format!("rho {rho:.2}, p {}, n {}", fmt_p(pv), cell.n);
                let word = if pv >= ALPHA || direction == 0.0 {
                    if direction == 0.0 && pv < ALPHA {
                        "shows a correlation the model does not predict"
                    } else {
                        "does not"
                    }
                } else if rho.signum() == direction {
                    "agrees"
                } else {
                    "contradicts it"
                };
                format!("{} {word} ({stats})", cell.group)
            }
            _ => format!(
                "{}: not computable ({})",
                cell.group,
                cell.reason.as_deref().unwrap_or("no value")
            ),
        };
        parts.push(text);
    }
    parts.join("; ")
}

fn fmt_p(p: f64) -> String {
    if p < 0.001 {
        format!("{p:.1e}")
    } else {
        format!("{p:.3}")
    }
}

fn attenuation(muscle: Muscle, runs: &[RunResult]) -> Attenuation {
    let sum_abs = |posture: &str| -> f64 {
        let c = &run_of(runs, posture, muscle).changes_deg;
        PROXIMAL.iter().map(|p| angle(c, p.model).abs()).sum()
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
    let both = att
        .iter()
        .find(|a| a.muscle == Muscle::Both)
        .expect("three conditions");
    let model = match both.crouch_over_standing {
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

/// The summary as tables.
pub fn tables(r: &SummaryReport) -> Vec<Table> {
    let mut main = Table::new(
        "summary",
        &format!(
            "Model ({} postures; change in deg, mean of the {} stance postures) beside the clinic (Spearman rho of ankle plantarflexion with the variable){}",
            r.posture_set,
            r.stance_postures.len(),
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "soleus (deg)",
            "gastrocnemius (deg)",
            "both (deg)",
            "both, crouch (deg)",
            "hemiplegia stance rho (p, n)",
            "hemiplegia mid-stance rho (p, n)",
            "diplegia stance rho (p, n)",
            "diplegia mid-stance rho (p, n)",
        ],
    );
    for row in &r.rows {
        let m = |muscle: Muscle| {
            row.model
                .iter()
                .find(|e| e.muscle == muscle)
                .expect("three conditions")
        };
        let cell = |g: &str, w: &str| {
            let c = row
                .clinic
                .iter()
                .find(|c| c.group == g && c.window == w)
                .expect("four cells");
            match (c.rho, c.p) {
                (Some(rho), Some(p)) => format!("{rho:.2} ({}, {})", fmt_p(p), c.n),
                _ => format!("— ({})", c.reason.as_deref().unwrap_or("no value")),
            }
        };
        main.push(vec![
            row.variable.to_owned(),
            format!("{:+.2}", m(Muscle::Soleus).stance_mean_deg),
            format!("{:+.2}", m(Muscle::Gastrocnemius).stance_mean_deg),
            format!("{:+.2}", m(Muscle::Both).stance_mean_deg),
            format!("{:+.2}", m(Muscle::Both).crouch_deg),
            cell(GROUP_A, "stance"),
            cell(GROUP_A, "midstance"),
            cell(GROUP_B, "stance"),
            cell(GROUP_B, "midstance"),
        ]);
    }
    let mut verdicts = Table::new(
        "summary_verdicts",
        "Verdicts (stance)",
        &["variable", "verdict"],
    );
    for row in &r.rows {
        verdicts.push(vec![row.variable.to_owned(), row.verdict.clone()]);
    }
    let mut att = Table::new(
        "summary_attenuation",
        "Model: proximal effect in crouch against upright (sum of |change| of the six hip and pelvis angles)",
        &[
            "muscle",
            "standing (deg)",
            "stance postures, mean (deg)",
            "crouch (deg)",
            "crouch / standing",
        ],
    );
    for a in &r.attenuation {
        att.push(vec![
            a.muscle.name().to_owned(),
            format!("{:.2}", a.standing_sum_abs_deg),
            format!("{:.2}", a.stance_mean_sum_abs_deg),
            format!("{:.2}", a.crouch_sum_abs_deg),
            num(a.crouch_over_standing, 2),
        ]);
    }
    let mut flex = Table::new(
        "summary_flexion",
        "Clinic: flexion in stance by group (Student's t-test)",
        &[
            "parameter",
            "window",
            "group a (n)",
            "mean a (deg)",
            "group b (n)",
            "mean b (deg)",
            "a − b (deg)",
            "p",
        ],
    );
    for f in &r.flexion {
        flex.push(vec![
            f.parameter.name().to_owned(),
            f.window.clone(),
            format!("{} {}", f.group_a, f.n_a),
            num(f.mean_a, 2),
            format!("{} {}", f.group_b, f.n_b),
            num(f.mean_b, 2),
            num(f.mean_diff, 2),
            f.p.map(fmt_p).unwrap_or_else(|| "—".into()),
        ]);
    }
    let mut why = Table::new(
        "summary_explanation",
        "Why diplegia may differ",
        &["explanation"],
    );
    why.push(vec![r.explanation.clone()]);
    vec![main, verdicts, att, flex, why]
}

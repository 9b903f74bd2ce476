//! `gaitkit plot curves|scatter|flow|sticks|all --out DIR [--png]`: the study's
//! figures as SVG files (and PNG with `--png`), drawn from the library results.
//!
//! Without `--legs`/`--kinematics` the figures are drawn from the shipped synthetic
//! sample (`data/sample/`). Exit codes: 0 success; 1 bad input or an unwritable
//! directory; 2 usage.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use gaitstats::analysis::{AnalysisReport, CurveMethod, CurvesConfig, CurvesReport};
use gaitstats::normative::NormativeSet;
use gaitstats::stats::Alpha;
use gaitstats::ParamTable;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use triceps_sim::{Model, Muscle, Parameters, PostureLibrary, RunResult, Side};

use super::input::{Loaded, NormativeArgs, StudyInput};
use crate::figures::curves::{normal_label, CurvePanel, CurvesFigure, NormalBand, Signs};
use crate::figures::flow::FlowFigure;
use crate::figures::scatter::{ScatterFigure, ScatterPanel};
use crate::figures::sticks::{StickRun, SticksFigure};
use crate::figures::{self, ImageFormat};

#[derive(Args, Debug)]
pub struct PlotArgs {
    #[command(subcommand)]
    pub figure: PlotFigure,
}

/// Output options of every figure.
#[derive(Args, Debug, Clone)]
pub struct OutArgs {
    /// Directory for the figure files (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Also write a PNG beside each SVG.
    #[arg(long)]
    pub png: bool,
}

/// Model options of the stick figures.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Posture set of the model runs (`equinus`, the paper's, or `perry`).
    #[arg(long, value_name = "NAME", default_value = "equinus")]
    pub posture_set: String,
    /// Simulated leg.
    #[arg(long, value_enum, default_value_t = SideArg::R)]
    pub side: SideArg,
}

/// The simulated leg.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SideArg {
    #[value(name = "R")]
    R,
    #[value(name = "L")]
    L,
}

impl SideArg {
    pub fn side(self) -> Side {
        match self {
            SideArg::R => Side::Right,
            SideArg::L => Side::Left,
        }
    }
}

/// Options of the statistics drawn.
#[derive(Args, Debug, Clone)]
pub struct StatsArgs {
    /// Significance level of the SPM inference and of the uncorrected pointwise bar.
    #[arg(long, value_name = "ALPHA", default_value_t = 0.05)]
    pub alpha: f64,
    /// The SPM{t} strip beneath each panel: spm (random field theory, default),
    /// spm-perm (permutations) or pointwise (no strip, only the uncorrected bar).
    #[arg(long, value_name = "METHOD", default_value = "spm", value_parser = parse_method)]
    pub method: CurveMethod,
    /// Orientation of the curve figures: pig (Plug-in Gait's, as Nexus and Polygon
    /// draw them: dorsiflexion, flexion, internal rotation up; default) or paper (the
    /// paper's signs: plantarflexion, pelvic retraction up). Each axis states it;
    /// tables and JSON are always in the paper's signs.
    #[arg(long, value_enum, value_name = "SIGNS", default_value_t = Signs::Pig)]
    pub signs: Signs,
}

fn parse_method(s: &str) -> Result<CurveMethod, String> {
    s.parse()
}

#[derive(Subcommand, Debug)]
pub enum PlotFigure {
    /// Gait-cycle curves per variable, group means ± SEM (the paper's Fig. 3).
    Curves {
        #[command(flatten)]
        input: StudyInput,
        #[command(flatten)]
        stats: StatsArgs,
        #[command(flatten)]
        normative: NormativeArgs,
        #[command(flatten)]
        out: OutArgs,
    },
    /// Scatter plots of the study's correlations with ρ, p and n.
    Scatter {
        #[command(flatten)]
        input: StudyInput,
        #[command(flatten)]
        out: OutArgs,
    },
    /// The cohort flow as a diagram.
    Flow {
        #[command(flatten)]
        input: StudyInput,
        #[command(flatten)]
        out: OutArgs,
    },
    /// Stick figures of the model before and after contraction (Figs. 1 and 2).
    Sticks {
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        out: OutArgs,
    },
}

/// A progress bar on the terminal's stderr, hidden when stderr is not a terminal.
pub fn progress(len: u64) -> ProgressBar {
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}") {
        bar.set_style(style);
    }
    bar
}

pub fn run(args: &PlotArgs) -> anyhow::Result<ExitCode> {
    let (out, written) = match &args.figure {
        PlotFigure::Curves {
            input,
            stats,
            normative,
            out,
        } => {
            let set = normative.resolve()?;
            let loaded = input.load()?;
            let report = curves_report(&loaded, alpha(stats.alpha)?, stats.method)?;
            let fig = curves_figure(&report, &set, stats.signs);
            (out, write_all(&[fig], out)?)
        }
        PlotFigure::Scatter { input, out } => {
            let loaded = input.load()?;
            let fig = scatter_figure(&loaded, &analysis(&loaded)?);
            (out, write_all(&[fig], out)?)
        }
        PlotFigure::Flow { input, out } => {
            let loaded = input.load()?;
            (out, write_all(&[flow_figure(&loaded)], out)?)
        }
        PlotFigure::Sticks { model, out } => {
            let bar = progress(model_run_count(model)?);
            let (sim, runs) = model_runs(model, &bar)?;
            bar.finish_and_clear();
            (out, write_all(&sticks_figures(&sim, &runs), out)?)
        }
    };
    for p in written {
        println!("{}", p.display());
    }
    debug_assert!(out.out.is_dir());
    Ok(ExitCode::SUCCESS)
}

/// α from the flag.
pub fn alpha(value: f64) -> anyhow::Result<Alpha> {
    Alpha::new(value).with_context(|| format!("--alpha {value}"))
}

/// Writes each figure as SVG (and PNG on request) into `out.out`.
pub fn write_all<F: figures::Figure>(figs: &[F], out: &OutArgs) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(&out.out)
        .with_context(|| format!("--out: creating {}", out.out.display()))?;
    let mut written = Vec::new();
    for f in figs {
        written.push(figures::write(f, &out.out, ImageFormat::Svg)?);
        if out.png {
            written.push(figures::write(f, &out.out, ImageFormat::Png)?);
        }
    }
    Ok(written)
}

/// The library's analysis of the loaded cohort: the study's configuration.
pub fn analysis(loaded: &Loaded) -> anyhow::Result<AnalysisReport> {
    loaded
        .clinic
        .analyze(&loaded.study)
        .context("running the analysis")
}

/// The curve comparison of the study's first two groups (in its first condition,
/// if it has conditions) at level `alpha`; both groups must have legs.
pub fn curves_config(
    loaded: &Loaded,
    alpha: Alpha,
    method: CurveMethod,
) -> anyhow::Result<CurvesConfig> {
    let Some((a, b)) = loaded.study.curve_groups() else {
        anyhow::bail!(
            "study `{}` has fewer than two groups: the curves compare two",
            loaded.study.name()
        );
    };
    Ok(CurvesConfig {
        alpha,
        group_a: a,
        group_b: b,
        condition: loaded.study.conditions().first().cloned(),
        unit: loaded.study.analysis_config().unit,
        method,
        ..CurvesConfig::default()
    })
}

/// The library's curve comparison of the loaded cohort at level `alpha`: the
/// uncorrected t-test at each sample and the SPM{t} inferred by `method`.
pub fn curves_report(
    loaded: &Loaded,
    alpha: Alpha,
    method: CurveMethod,
) -> anyhow::Result<CurvesReport> {
    let config = curves_config(loaded, alpha, method)?;
    loaded
        .clinic
        .curves(&config)
        .context("comparing the curves")
}

pub fn flow_figure(loaded: &Loaded) -> FlowFigure {
    FlowFigure {
        report: loaded.clinic.cohort.report().clone(),
        group_order: loaded.study.group_names(),
    }
}

/// One panel per correlation of the analysis: ρ, p and n are the analysis' own; the
/// points are the per-leg parameters the correlation was computed on (the legs of
/// the group with both values; the unit is the leg).
pub fn scatter_figure(loaded: &Loaded, report: &AnalysisReport) -> ScatterFigure {
    let mut params = ParamTable::compute(
        &loaded.clinic.cohort,
        &loaded.clinic.kinematics,
        &report.windows,
    );
    // The leg-level parameters' values, as the analysis computed them.
    let inputs = loaded.clinic.leg_inputs();
    let shipped = gaitstats::normative::NormativeTable::schwartz2008()
        .and_then(|t| t.at_speed(gaitstats::normative::DEFAULT_SPEED))
        .ok();
    if let Some(set) = inputs.normative.or(shipped.as_ref()) {
        if let Ok(p) = params
            .clone()
            .with_gait_indices(&loaded.clinic.kinematics, set)
        {
            params = p;
        }
    }
    if let Some(st) = inputs.spatiotemporal {
        params = params.with_spatiotemporal(st);
    }
    let groups: Vec<&str> = {
        let mut g: Vec<&str> = Vec::new();
        for c in &report.correlations {
            if !g.contains(&c.group.as_str()) {
                g.push(&c.group);
            }
        }
        g
    };
    let panels: Vec<ScatterPanel> = report
        .correlations
        .iter()
        .map(|c| {
            let points: Vec<(f64, f64)> = params
                .legs()
                .iter()
                .filter(|l| l.group == c.group)
                .filter(|l| c.condition.is_none() || l.key.condition == c.condition)
                .filter_map(|l| {
                    Some((
                        params.value(l, c.x, c.window.as_deref().unwrap_or(""))?,
                        params.value(l, c.y, c.window.as_deref().unwrap_or(""))?,
                    ))
                })
                .collect();
            ScatterPanel {
                group: match &c.condition {
                    Some(cond) => format!("{} ({cond})", c.group),
                    None => c.group.clone(),
                },
                group_index: groups.iter().position(|g| *g == c.group).unwrap_or(0),
                window: c.window.clone().unwrap_or_else(|| "leg-level".to_owned()),
                x: c.x,
                y: c.y,
                points,
                rho: c.stats.rho,
                p: c.stats.p,
                n: c.stats.n,
                reason: c.stats.reason.clone(),
            }
        })
        .collect();
    let per_group = panels.len() / groups.len().max(1);
    ScatterFigure {
        panels,
        columns: per_group.clamp(1, 4),
    }
}

/// The curves figure of the library's curves report, with the normal band of `set`,
/// drawn in `signs`.
pub fn curves_figure(report: &CurvesReport, set: &NormativeSet, signs: Signs) -> CurvesFigure {
    let panels = report
        .variables
        .iter()
        .map(|v| CurvePanel::from_report(v, report, NormalBand::of(set, v.variable), signs))
        .collect();
    CurvesFigure {
        panels,
        normal_label: normal_label(set),
        signs,
    }
}

/// How many runs [`model_runs`] makes (progress steps).
pub fn model_run_count(model: &ModelArgs) -> anyhow::Result<u64> {
    let library = PostureLibrary::builtin().context("the built-in data/postures.toml")?;
    let set = library
        .set(&model.posture_set)
        .with_context(|| format!("--posture-set {}", model.posture_set))?;
    Ok((set.postures.len() * Muscle::ALL.len()) as u64)
}

/// Every posture of the set × the three muscle conditions, on one side; one step of
/// `bar` per run.
pub fn model_runs(model: &ModelArgs, bar: &ProgressBar) -> anyhow::Result<(Model, Vec<RunResult>)> {
    let library = PostureLibrary::builtin().context("the built-in data/postures.toml")?;
    let set = library
        .set(&model.posture_set)
        .with_context(|| format!("--posture-set {}", model.posture_set))?;
    let sim = Model::new(Parameters::default()).context("building the model")?;
    let mut runs = Vec::new();
    for m in Muscle::ALL {
        for p in &set.postures {
            bar.set_message(format!("model: {} × {}", p.name, m.name()));
            runs.push(
                sim.run(p, m, model.side.side())
                    .with_context(|| format!("posture `{}` × {}", p.name, m.name()))?,
            );
            bar.inc(1);
        }
    }
    Ok((sim, runs))
}

/// One stick figure per muscle condition, rows in posture order.
pub fn sticks_figures(sim: &Model, runs: &[RunResult]) -> Vec<SticksFigure> {
    Muscle::ALL
        .iter()
        .filter_map(|m| {
            let rs: Vec<&RunResult> = runs.iter().filter(|r| r.muscle == *m).collect();
            let first = rs.first()?;
            Some(SticksFigure {
                muscle: m.name().to_owned(),
                posture_set: first.posture_set.clone(),
                side: first.side.letter().to_owned(),
                stem: format!("sticks-{}", m.name()),
                runs: rs
                    .iter()
                    .map(|r| StickRun {
                        posture: r.posture.clone(),
                        recoiled: r.recoiled,
                        recoil_time_s: r.recoil_time_s,
                        start: sim.segments(&r.start),
                        end: sim.segments(&r.end),
                    })
                    .collect(),
            })
        })
        .collect()
}

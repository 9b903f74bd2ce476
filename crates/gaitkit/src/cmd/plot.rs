//! `gaitkit plot curves|scatter|flow|sticks|all --out DIR [--png]`: the study's
//! figures as SVG files (and PNG with `--png`), drawn from the library results.
//!
//! Without `--legs`/`--kinematics` the figures are drawn from the shipped synthetic
//! sample (`data/sample/`). Exit codes: 0 success; 1 bad input or an unwritable
//! directory; 2 usage.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Subcommand};
use gait_pages::figures::curves::CurvesFigure;
use gait_pages::figures::field::FieldFigure;
use gait_pages::figures::flow::FlowFigure;
use gait_pages::figures::scatter::ScatterFigure;
use gait_pages::figures::sticks::SticksFigure;
use gait_pages::figures::{self, Figure, ImageFormat};
use gait_study::{CurvesOptions, Naming};
use gaitstats::analysis::CurvesConfig;
use gaitstats::normative::NormativeSet;
use indicatif::ProgressBar;
use triceps_sim::{Model, Muscle, Parameters, PostureLibrary, PostureSet, RunResult};

use super::args::{alpha, progress, ModelArgs, OutArgs, StatsArgs};
use super::input::{Loaded, NormativeArgs, StudyInput};

#[derive(Args, Debug)]
pub struct PlotArgs {
    #[command(subcommand)]
    pub figure: PlotFigure,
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

pub fn run(args: &PlotArgs) -> anyhow::Result<ExitCode> {
    let written = match &args.figure {
        PlotFigure::Curves {
            input,
            stats,
            normative,
            out,
        } => {
            let set = normative.resolve()?;
            let loaded = input.load()?;
            let (curves, fields) = curves_figures(&loaded, stats, &set)?;
            let mut written = write_all(&curves, out)?;
            written.extend(write_all(&fields, out)?);
            written
        }
        PlotFigure::Scatter { input, out } => {
            let loaded = input.load()?;
            let analysis = loaded
                .clinic
                .analyze(&loaded.study)
                .context("running the analysis")?;
            write_all(
                &[ScatterFigure::from_analysis(&loaded.clinic, &analysis)],
                out,
            )?
        }
        PlotFigure::Flow { input, out } => {
            let loaded = input.load()?;
            write_all(&[FlowFigure::of(&loaded.clinic, &loaded.study)], out)?
        }
        PlotFigure::Sticks { model, out } => {
            let bar = progress(model_run_count(model)?);
            let (sim, runs) = model_runs(model, &bar)?;
            bar.finish_and_clear();
            write_all(&SticksFigure::from_runs(&sim, &runs), out)?
        }
    };
    for p in written {
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes each figure as SVG (and PNG on request) into `out.out`.
pub fn write_all<F: Figure>(figs: &[F], out: &OutArgs) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(&out.out)
        .with_context(|| format!("--out: creating {}", out.out.display()))?;
    let formats: &[ImageFormat] = if out.png {
        &[ImageFormat::Svg, ImageFormat::Png]
    } else {
        &[ImageFormat::Svg]
    };
    let mut written = Vec::new();
    for f in figs {
        for format in formats {
            let path = out.out.join(format.file_name(f));
            let bytes = figures::render(f, *format)?;
            gait_core::output::write(&path, bytes)?;
            written.push(path);
        }
    }
    Ok(written)
}

/// The curve comparisons the study asks (`CurvesOptions::study_configs`) at the
/// flags' α and method.
fn curves_configs(loaded: &Loaded, stats: &StatsArgs) -> anyhow::Result<Vec<CurvesConfig>> {
    alpha(stats.alpha)?;
    let options = CurvesOptions {
        alpha: stats.alpha,
        method: stats.method,
        ..CurvesOptions::default()
    };
    Ok(options.study_configs(&loaded.study, Naming::Flags)?)
}

/// Every curve figure of the study (`CurvesFigure::of_reports`) and every F or T²
/// field of its designs (`FieldFigure::of_reports`).
fn curves_figures(
    loaded: &Loaded,
    stats: &StatsArgs,
    set: &NormativeSet,
) -> anyhow::Result<(Vec<CurvesFigure>, Vec<FieldFigure>)> {
    let configs = curves_configs(loaded, stats)?;
    let reports = gait_study::report::study_curves(&loaded.clinic, &configs)
        .context("comparing the curves")?;
    if reports.is_empty() {
        anyhow::bail!(
            "the study `{}` compares nothing over the gait cycle",
            loaded.study.name()
        );
    }
    Ok((
        CurvesFigure::of_reports(&reports, set, stats.signs.signs()),
        FieldFigure::of_reports(&reports),
    ))
}

/// How many runs [`model_runs`] makes (progress steps).
fn model_run_count(model: &ModelArgs) -> anyhow::Result<u64> {
    Ok((posture_set(model)?.postures.len() * Muscle::ALL.len()) as u64)
}

/// The built-in posture set `--posture-set` names.
pub fn posture_set(model: &ModelArgs) -> anyhow::Result<PostureSet> {
    let library = PostureLibrary::builtin().context("the built-in data/postures.toml")?;
    let set = library
        .set(&model.posture_set)
        .with_context(|| format!("--posture-set {}", model.posture_set))?;
    Ok(set.clone())
}

/// Every posture of the set × the three muscle conditions, on one side; one step of
/// `bar` per run.
fn model_runs(model: &ModelArgs, bar: &ProgressBar) -> anyhow::Result<(Model, Vec<RunResult>)> {
    let set = posture_set(model)?;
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

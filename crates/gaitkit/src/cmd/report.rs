//! `gaitkit report [--study S] [--legs L --kinematics K] [--out report.html]`: one
//! self-contained HTML file (figures as inline SVG, no script, no network access
//! needed to view it) with the cohort flow, descriptives, correlations, comparisons
//! (every design of the study), curves, the model's table, its claims and the
//! summary (model beside clinic), written by `gait_pages::report::ReportPage`.
//!
//! Without inputs it runs on the shipped synthetic sample (`data/sample/`) and the
//! paper's study, and says so. A progress bar shows on a terminal's stderr, never on
//! a pipe. Exit codes: 0 success; 1 bad input or an unwritable file; 2 usage.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gait_pages::report::{ReportPage, SensitivitySection};
use gait_study::StudyReport;

use super::args::{alpha, progress, ModelArgs, StatsArgs};
use super::input::{NormativeArgs, StudyInput};
use super::plot;

#[derive(Args, Debug)]
pub struct ReportArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub stats: StatsArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// The HTML file to write.
    #[arg(long, value_name = "FILE.html", default_value = "report.html")]
    pub out: PathBuf,
    /// A `gaitkit sensitivity --format json` report: adds its bands and shares beside
    /// the summary's model values and verdicts, and a figure of the indices.
    #[arg(long, value_name = "FILE")]
    pub sensitivity: Option<PathBuf>,
}

pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let normal = args.normative.resolve()?;
    let alpha = alpha(args.stats.alpha)?;
    // Load, analysis and curves, summary, figures, writing; the model runs add theirs.
    let bar = progress(5 + plot::model_run_count(&args.model)?);
    bar.set_message("reading the cohort");
    let loaded = args.input.load()?;
    bar.inc(1);
    let mut curves_config = plot::curves_config(&loaded, alpha, args.stats.method)?;
    // The study's paired designs over the cycle: one SPM{t} of a − b per design.
    curves_config.designs =
        gaitstats::analysis::CurveDesignSpec::from_paired(&loaded.study.analysis_config().paired);
    let (model, runs) = plot::model_runs(&args.model, &bar)?;
    bar.set_message("analysis, curves, summary");
    let mut report = StudyReport::with_model_runs(
        &loaded.study,
        &loaded.clinic,
        loaded.data.clone(),
        Some(&curves_config),
        &model,
        &plot::posture_set(&args.model)?,
        runs.clone(),
    )
    .context("building the report")?;
    bar.inc(2);
    bar.set_message("figures");
    let sensitivity = match (&args.sensitivity, report.summary.as_mut()) {
        (Some(path), Some(sum)) => {
            let file = triceps_sim::sensitivity::Report::read(path)?;
            let beside = super::sensitivity::Beside::of(path, &file, sum)?;
            sum.set_uncertainty(&gait_study::summary::ModelUncertainty::new(&beside, &file));
            Some(SensitivitySection::new(&file, &beside, beside.tables()))
        }
        (Some(_), None) => {
            anyhow::bail!("--sensitivity: this report has no summary to put it beside")
        }
        _ => None,
    };
    let page = ReportPage {
        version: env!("CARGO_PKG_VERSION"),
        study: &loaded.study,
        clinic: &loaded.clinic,
        report: &report,
        title_suffix: &loaded.title_suffix(),
        normal: &normal,
        signs: args.stats.signs.signs(),
        model: &model,
        runs: &runs,
        sensitivity: sensitivity.as_ref(),
    };
    let html = page.html()?;
    bar.inc(1);
    bar.set_message("writing");
    std::fs::write(&args.out, html)
        .with_context(|| format!("--out: writing {}", args.out.display()))?;
    bar.inc(1);
    bar.finish_and_clear();
    println!("{}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

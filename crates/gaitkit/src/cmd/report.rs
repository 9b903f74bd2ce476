//! `gaitkit report [--study S] [--legs L --kinematics K] [--out report.html] [--pdf]`:
//! one self-contained HTML file (figures as inline SVG, no script, no network access
//! needed to view it) with what the study asks: the cohort flow, descriptives,
//! correlations with their scatter plots, comparisons (every design of the study),
//! the curves of each design over the cycle, and — when the study asks for the model
//! (`model = true`) — the model's table, its claims and the summary (model beside
//! clinic), written by `gait_pages::report::ReportPage`; `--pdf` prints it.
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

use super::args::{progress, ModelArgs, StatsArgs};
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
    /// Also print the report to PDF (the --out path with .pdf) through headless
    /// Chromium (`chromium` on PATH, or the CHROMIUM variable).
    #[arg(long)]
    pub pdf: bool,
}

pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let normal = args.normative.resolve()?;
    let loaded = args.input.load()?;
    // The model's sections only when the study asks for them (`model = true`).
    let with_model = loaded.study.includes_model();
    if args.sensitivity.is_some() && !with_model {
        anyhow::bail!(
            "--sensitivity: the study `{}` does not ask for the model (model = true), so the \
             report has no summary to put it beside",
            loaded.study.name()
        );
    }
    let runs_count = if with_model {
        plot::model_run_count(&args.model)?
    } else {
        0
    };
    // Analysis and curves, summary, figures, writing; the model runs add theirs.
    let bar = progress(4 + runs_count);
    let curves = plot::curves_configs(&loaded, &args.stats)?;
    let (model, runs) = if with_model {
        let (m, r) = plot::model_runs(&args.model, &bar)?;
        (Some(m), r)
    } else {
        (None, Vec::new())
    };
    bar.set_message("analysis, curves, summary");
    let (study, clinic, data) = (&loaded.study, &loaded.clinic, loaded.data.clone());
    let mut report = match &model {
        Some(m) => {
            let set = plot::posture_set(&args.model)?;
            StudyReport::with_model_runs(study, clinic, data, &curves, m, &set, runs.clone())
        }
        None => StudyReport::build(study, clinic, data, &curves, None),
    }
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
        model: model.as_ref(),
        runs: &runs,
        sensitivity: sensitivity.as_ref(),
    };
    let pdf = args.out.with_extension("pdf");
    let plan = loaded
        .inputs
        .clone()
        .inputs("--sensitivity", args.sensitivity.iter())
        .output("--out", &args.out);
    if args.pdf {
        plan.output("--pdf", &pdf).check()?;
    } else {
        plan.check()?;
    }
    let html = page.html()?;
    bar.inc(1);
    bar.set_message("writing");
    gait_core::output::write(&args.out, html).context("--out")?;
    bar.inc(1);
    bar.finish_and_clear();
    println!("{}", args.out.display());
    if args.pdf {
        super::pdf::print_pdf(&args.out, &pdf)?;
        println!("{}", pdf.display());
    }
    Ok(ExitCode::SUCCESS)
}

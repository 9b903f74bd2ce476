//! `gaitkit report [--study S] [--legs L --kinematics K] [--out report.html] [--pdf]`:
//! one self-contained HTML file (figures as inline SVG, no script, no network access
//! needed to view it) with what the study asks: the cohort flow, descriptives,
//! correlations with their scatter plots, comparisons (every design of the study),
//! the curves of each design over the cycle, and — when the study asks for the model
//! (`model = true`) — the model's table, its claims and the summary (model beside
//! clinic), built by `gait_pages::report::ReportRequest` (the call Python's `Cohort.report()`
//! makes); `--pdf` prints it.
//!
//! Without inputs it runs on the shipped synthetic sample (`data/sample/`) and the
//! paper's study, and says so. A progress bar shows on a terminal's stderr, never on
//! a pipe. Exit codes: 0 success; 1 bad input or an unwritable file; 2 usage.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gait_pages::report::ReportRequest;
use gait_pages::PagesError;
use gait_study::{CurvesOptions, Naming};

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
    /// Also print the report to PDF (the --out path with .pdf) through headless
    /// Chromium (`chromium` on PATH, or the CHROMIUM variable).
    #[arg(long)]
    pub pdf: bool,
}

pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let normal = args.normative.resolve()?;
    let loaded = args.input.load()?;
    alpha(args.stats.alpha)?;
    let curves = CurvesOptions {
        alpha: args.stats.alpha,
        method: args.stats.method,
        ..CurvesOptions::default()
    };
    let posture_set = plot::posture_set(&args.model)?;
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
    let request = ReportRequest {
        version: env!("CARGO_PKG_VERSION"),
        study: &loaded.study,
        clinic: &loaded.clinic,
        data: &loaded.data,
        title_suffix: &loaded.title_suffix(),
        normal: &normal,
        signs: args.stats.signs.signs(),
        curves: &curves,
        naming: Naming::Flags,
        posture_set: &posture_set,
        side: args.model.side.side(),
        sensitivity: args.sensitivity.as_deref(),
    };
    // The library's steps, then writing.
    let bar = progress(request.steps() + 1);
    let mut started = false;
    let html = request
        .html(&mut |step| {
            if std::mem::replace(&mut started, true) {
                bar.inc(1);
            }
            bar.set_message(step.to_owned());
            true
        })
        .map_err(|e| match e {
            PagesError::SensitivityWithoutModel { .. } => {
                anyhow::Error::new(e).context("--sensitivity")
            }
            e => anyhow::Error::new(e),
        })?;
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

//! `gaitkit sensitivity`: how much each prediction and each of the paper's claims
//! depends on what the paper did not say. Samples the factors of a ranges file
//! (`data/sensitivity.toml` by default) by Latin hypercube or Saltelli's design, runs
//! the whole sweep for every sample on every core, and reports bands, the claims'
//! and directions' shares, and the drivers of each headline output
//! (`triceps_sim::sensitivity`).
//!
//! `--shard K/M` runs the K-th of M slices of the design and writes a slice file
//! (JSON); `gaitkit sensitivity merge FILES...` summarises slices into the report,
//! byte for byte what the unsharded run prints. `--samples-out FILE` (run, shard or
//! merge) also writes one CSV row per sample (`triceps_sim::sensitivity::samples`).
//!
//! Exit codes: 0 success (failed runs are listed, not errors); 1 bad input (ranges
//! or posture file, parameter, shard, slice files that do not belong together).

mod beside;
mod render;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};
use gait_core::output::Plan;
use indicatif::ProgressBar;
use triceps_sim::sensitivity::{self as sens, Design, Outcome, StudyOptions};

use crate::render::Format;

pub use beside::WithSensitivity;
pub use render::render;

/// The sampling design.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignArg {
    /// Latin hypercube; partial rank correlation coefficients.
    Lhs,
    /// Saltelli's design (N·(k + 2) samples); Sobol first- and total-order indices.
    Sobol,
}

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SensitivityArgs {
    #[command(subcommand)]
    pub command: Option<SensitivityCommand>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Subcommand, Debug)]
pub enum SensitivityCommand {
    /// Combine the slice files of `--shard` runs into the report.
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Base samples N (the Saltelli design runs N·(k + 2)).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub samples: usize,
    /// Seed of the design (and of the bootstrap).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = DesignArg::Lhs)]
    pub design: DesignArg,
    /// Fix the posture set (drops the ranges file's `ankle_set` factor); without it
    /// the set is `equinus` and the ankle set is sampled as the file says.
    #[arg(long, value_name = "NAME")]
    pub posture_set: Option<String>,
    /// Ranges file (TOML, the form of data/sensitivity.toml); default: the shipped one.
    #[arg(long, value_name = "FILE")]
    pub ranges: Option<PathBuf>,
    /// Posture file (TOML, the form of data/postures.toml); default: the shipped one.
    #[arg(long, value_name = "FILE")]
    pub postures: Option<PathBuf>,
    /// Override a model parameter for every sample (repeatable), as for `simulate`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "T")]
    pub threads: Option<usize>,
    /// Run only slice K of M (1 ≤ K ≤ M) and write its slice file (JSON) for
    /// `sensitivity merge`.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Output format (not for --shard, which writes a slice file).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Also write one row per sample (factors as used, headline outputs, swing-leg
    /// lifts) to this CSV file; with --shard, the slice's rows.
    #[arg(long, value_name = "FILE")]
    pub samples_out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The slice files, all M of them, in any order.
    #[arg(required = true, value_name = "FILES")]
    pub files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Also write one row per sample of every slice, in row order, to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub samples_out: Option<PathBuf>,
}

/// The samples' progress bar on a terminal's stderr.
struct Bar(ProgressBar);

impl sens::Progress for Bar {
    fn warn(&self, message: &str) {
        self.0.suspend(|| eprintln!("warning: {message}"));
    }
    fn begin(&self, samples: usize) {
        self.0.set_length(samples as u64);
        self.0.set_message("samples");
    }
    fn sample_done(&self) {
        self.0.inc(1);
    }
    fn end(&self) {
        self.0.finish_and_clear();
    }
}

pub fn run(args: &SensitivityArgs) -> anyhow::Result<ExitCode> {
    // A workbook is binary: refused on the terminal before the runs start.
    let (format, out) = match &args.command {
        Some(SensitivityCommand::Merge(m)) => (m.format, &m.out),
        None => (args.run.format, &args.run.out),
    };
    if format == Format::Xlsx {
        crate::render::workbook_path(format, out.as_deref(), "--out")?;
    }
    let samples_out = match &args.command {
        Some(SensitivityCommand::Merge(m)) => &m.samples_out,
        None => &args.run.samples_out,
    };
    if let Some(path) = samples_out {
        sens::SampleTable::check_path(path)?;
    }
    let inputs = match &args.command {
        Some(SensitivityCommand::Merge(m)) => Plan::new().inputs("slice", m.files.iter()),
        None => Plan::new()
            .inputs("--ranges", args.run.ranges.iter())
            .inputs("--postures", args.run.postures.iter()),
    };
    inputs
        .maybe_output("--out", out.as_ref())
        .maybe_output("--samples-out", samples_out.as_ref())
        .check()?;
    let (bytes, out, samples) = match &args.command {
        Some(SensitivityCommand::Merge(m)) => {
            let (report, samples) = sens::merge_files_with_samples(&m.files)?;
            (render(&report, m.format)?, &m.out, samples)
        }
        None => {
            let a = &args.run;
            let options = StudyOptions {
                samples: a.samples,
                seed: a.seed,
                design: match a.design {
                    DesignArg::Lhs => Design::Lhs,
                    DesignArg::Sobol => Design::Sobol,
                },
                posture_set: a.posture_set.clone(),
                ranges: a.ranges.clone(),
                postures: a.postures.clone(),
                set: a.set.clone(),
                threads: a.threads,
                shard: a.shard.clone(),
            };
            let (outcome, samples) =
                sens::run_with_samples(&options, &Bar(super::args::progress(0)))?;
            let bytes = match outcome {
                Outcome::Slice(slice) => slice.to_json()?.into_bytes(),
                Outcome::Report(report) => render(&report, a.format)?,
            };
            (bytes, &a.out, samples)
        }
    };
    if let Some(path) = samples_out {
        samples.write(path)?;
    }
    write_out(out.as_deref(), &bytes)?;
    Ok(ExitCode::SUCCESS)
}

fn write_out(out: Option<&Path>, bytes: &[u8]) -> anyhow::Result<()> {
    match out {
        Some(p) => Ok(gait_core::output::write(p, bytes)?),
        None => {
            let stdout = std::io::stdout();
            let mut o = stdout.lock();
            o.write_all(bytes)?;
            o.flush()?;
            Ok(())
        }
    }
}

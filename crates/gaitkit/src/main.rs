//! `gaitkit`: the command-line front end of gaitkit.
//!
//! A thin binary over the `gait-study`, `gaitstats`, `triceps-sim` and `gait-c3d`
//! libraries: it
//! parses arguments into validated configurations, calls the libraries, and renders
//! their reports as tables, JSON, CSV or Markdown.
//!
//! Exit codes: 0 success; 1 an error (bad input, unreadable file, invalid option
//! value); 2 a usage error reported by the argument parser.

/// The allocator: mimalloc, not the system's. A run allocates each trial's resampled
/// curves on the parsing threads and frees them on another; glibc's per-thread
/// arenas then grow and shrink by `mprotect` and fault in fresh pages, which cost
/// 10–15 % of `analyze` (docs/analysis.md, "Performance").
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cmd;
mod render;

#[derive(Parser, Debug)]
#[command(name = "gaitkit", version, about = "Clinical gait analysis beside a forward-dynamics model of the triceps surae", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Print text tables at full width (by default they wrap to the terminal's width,
    /// or to $COLUMNS / 120 columns on a pipe).
    #[arg(long, global = true)]
    wide: bool,
    /// The most bytes read from an input that is not a regular file (a device, FIFO or
    /// pipe); default 1 GiB (docs/safety.md).
    #[arg(long, global = true, value_name = "BYTES", default_value_t = gait_core::input::DEFAULT_LIMIT)]
    max_input_bytes: u64,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Apply the study's inclusion and exclusion criteria and print the cohort flow.
    Cohort(cmd::cohort::CohortArgs),
    /// Write the per-leg parameter table of the included legs.
    Params(cmd::params::ParamsArgs),
    /// Run the forward-dynamics model of the triceps surae (Brunner et al. 2008).
    Simulate(cmd::simulate::SimulateArgs),
    /// Import Plug-in Gait C3D files into gaitkit's kinematics table.
    #[command(name = "import-c3d")]
    ImportC3d(cmd::import_c3d::ImportC3dArgs),
    /// Import a Visual3D ASCII export into gaitkit's kinematics table (and its norm).
    #[command(name = "import-v3d")]
    ImportV3d(cmd::import_v3d::ImportV3dArgs),
    /// Import an OpenSim inverse-kinematics result into gaitkit's kinematics table.
    #[command(name = "import-opensim")]
    ImportOpenSim(cmd::import_opensim::ImportOpenSimArgs),
    /// What a C3D file holds: processor, rates, frames, labels, events, every parameter.
    #[command(name = "c3d-info")]
    C3dInfo(cmd::c3d_info::C3dInfoArgs),
    /// Legs-table tools: `legs merge` sets mg_terminal_swing from an EMG fragment.
    Legs(cmd::legs::LegsArgs),
    /// A C3D file's points (and analog channels) as wide CSV tables; its markers and
    /// force plates as OpenSim's .trc and ground-reaction .mot.
    #[command(name = "c3d-export")]
    C3dExport(cmd::c3d_export::C3dExportArgs),
    /// Write a synthetic cohort (SYNTHETIC — NOT PATIENT DATA) in the input formats.
    Synth(cmd::synth::SynthArgs),
    /// Draw the study's figures (SVG; PNG with --png).
    Plot(cmd::plot::PlotArgs),
    /// Write one self-contained HTML report (figures inline); default: the shipped sample.
    Report(cmd::report::ReportArgs),
    /// Descriptives, the study's Spearman correlations and the group comparisons.
    Analyze(cmd::analyze::AnalyzeArgs),
    /// Pointwise comparison of two groups over the gait cycle (the paper's Fig. 3).
    Curves(cmd::curves::CurvesArgs),
    /// One patient against the norm: a print-ready HTML page with GPS, GVS and the MAP.
    Patient(cmd::patient::PatientArgs),
    /// The model beside the clinic: predicted proximal effects next to the cohort's correlations.
    Summary(cmd::summary::SummaryArgs),
    /// How sure is the model? Bands, claims' shares and drivers under the undocumented choices.
    Sensitivity(cmd::sensitivity::SensitivityArgs),
    /// A legs, kinematics or spatiotemporal CSV as Parquet or Arrow IPC.
    Convert(cmd::convert::ConvertArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    gait_core::input::set_limit(cli.max_input_bytes);
    render::set_width(if cli.wide {
        render::Width::Full
    } else {
        render::Width::Fit
    });
    let result = match &cli.command {
        Command::Cohort(args) => cmd::cohort::run(args),
        Command::Params(args) => cmd::params::run(args),
        Command::Simulate(args) => cmd::simulate::run(args),
        Command::ImportC3d(args) => cmd::import_c3d::run(args),
        Command::ImportV3d(args) => cmd::import_v3d::run(args),
        Command::ImportOpenSim(args) => cmd::import_opensim::run(args),
        Command::C3dInfo(args) => cmd::c3d_info::run(args),
        Command::C3dExport(args) => cmd::c3d_export::run(args),
        Command::Legs(args) => cmd::legs::run(args),
        Command::Synth(args) => cmd::synth::run(args),
        Command::Plot(args) => cmd::plot::run(args),
        Command::Report(args) => cmd::report::run(args),
        Command::Analyze(args) => cmd::analyze::run(args),
        Command::Curves(args) => cmd::curves::run(args),
        Command::Summary(args) => cmd::summary::run(args),
        Command::Patient(args) => cmd::patient::run(args),
        Command::Sensitivity(args) => cmd::sensitivity::run(args),
        Command::Convert(args) => cmd::convert::run(args),
    };
    match result {
        Ok(code) => code,
        // The reader went away (`gaitkit ... | head`): nothing more to say.
        Err(err) if is_broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(1)
        }
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    use std::io::ErrorKind::BrokenPipe;
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == BrokenPipe)
            || e.downcast_ref::<serde_json::Error>()
                .is_some_and(|j| j.io_error_kind() == Some(BrokenPipe))
            || e.downcast_ref::<csv::Error>().is_some_and(
                |c| matches!(c.kind(), csv::ErrorKind::Io(io) if io.kind() == BrokenPipe),
            )
    })
}

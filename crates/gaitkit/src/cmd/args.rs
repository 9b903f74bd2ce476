//! Arguments and helpers shared by several subcommands: the simulated leg, the
//! figures' output, model and statistics options, α from its flag, and the progress
//! bar (on a terminal's stderr only).

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use gait_pages::figures::curves::Signs;
use gaitstats::analysis::CurveMethod;
use gaitstats::stats::Alpha;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use triceps_sim::Side;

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

/// The sign convention a curve figure is drawn in ([`Signs`]).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SignsArg {
    /// Plug-in Gait's plotting orientation (Nexus, Polygon): dorsiflexion, flexion,
    /// internal rotation up (the default).
    #[default]
    #[value(name = "pig")]
    Pig,
    /// The paper's signs: plantarflexion and pelvic retraction up.
    #[value(name = "paper")]
    Paper,
}

impl SignsArg {
    pub fn signs(self) -> Signs {
        match self {
            SignsArg::Pig => Signs::Pig,
            SignsArg::Paper => Signs::Paper,
        }
    }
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
    #[arg(long, value_enum, value_name = "SIGNS", default_value_t = SignsArg::Pig)]
    pub signs: SignsArg,
}

fn parse_method(s: &str) -> Result<CurveMethod, String> {
    s.parse()
}

/// α from the flag.
pub fn alpha(value: f64) -> anyhow::Result<Alpha> {
    Alpha::new(value).with_context(|| format!("--alpha {value}"))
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

/// The trial identity a format's importer (`import-v3d`, `import-opensim`) takes from
/// the command line, checked by the libraries' rules: `--visit-date` a calendar date,
/// `--patient` not empty, `--condition` a condition name.
pub fn check_identity(
    patient: &str,
    visit_date: &str,
    condition: Option<&str>,
) -> anyhow::Result<()> {
    if !gait_c3d::import::is_iso_date(visit_date) {
        anyhow::bail!("--visit-date {visit_date:?}: expected a date YYYY-MM-DD");
    }
    if patient.trim().is_empty() {
        anyhow::bail!("--patient: empty id");
    }
    if let Some(c) = condition {
        gait_c3d::batch::check_condition(c).context("--condition")?;
    }
    Ok(())
}

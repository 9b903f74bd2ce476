//! `gaitkit simulate`: the triceps-surae model of Brunner et al. (2008) — start from a
//! posture, activate soleus, gastrocnemius or both on one leg, and report how pelvis,
//! hip, knee and ankle changed at muscle recoil (the paper's Table 2 layout), with
//! every parameter in force (`triceps_sim::simulate`).
//!
//! Exit codes: 0 success (runs that reach `t_max_s` without recoil are reported and
//! flagged, not errors); 1 bad input (unknown posture, set, parameter or value, a value
//! outside its allowed range — docs/model.md lists them; unreadable posture file; a
//! start posture inside the floor). On a terminal, stderr shows a progress bar per run.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, ValueEnum};
use indicatif::ProgressBar;
use triceps_sim::simulate::{self, MuscleChoice, Override, SimulationObserver, SimulationSetup};
use triceps_sim::{Frame, Model, Muscle, Posture, RunResult};

use gait_study::tables;

use super::args::{progress, SideArg};
use crate::render::{print_json, print_tables, workbook_path, Dest, Format};

/// Which muscle condition(s) to run.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuscleArg {
    Soleus,
    Gastrocnemius,
    Both,
    /// All three conditions.
    All,
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Start posture by name (see the posture file), or `all`.
    #[arg(long, value_name = "NAME|all", default_value = "all")]
    pub posture: String,
    /// Activated muscle: soleus, gastrocnemius, both (each at half stiffness), or all
    /// three conditions.
    #[arg(long, value_enum, default_value_t = MuscleArg::All)]
    pub muscle: MuscleArg,
    /// Simulated leg (the other mirrors it exactly).
    #[arg(long, value_enum, default_value_t = SideArg::R)]
    pub side: SideArg,
    /// Posture set: `equinus` (forefoot contact, the paper's) or `perry` (normal
    /// ankles), or a set of a user's --postures file.
    #[arg(long, value_name = "NAME", default_value = "equinus")]
    pub posture_set: String,
    /// Posture file (TOML, the form of data/postures.toml); default: the shipped
    /// data/postures.toml, built into the binary.
    #[arg(long, value_name = "FILE")]
    pub postures: Option<PathBuf>,
    /// Override a model parameter by name (repeatable), e.g.
    /// `--set contact_stiffness_n_per_m=2e5`; the JSON output lists them all.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format xlsx: the workbook to write (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub out: Option<PathBuf>,
    /// Write the time course of every body's position and orientation and every
    /// reported angle to this CSV file (one row per accepted step of every run).
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: Option<PathBuf>,
}

/// The progress bar, and the trajectory file when asked for.
struct Observer<'a> {
    bar: ProgressBar,
    trajectory: Option<&'a Path>,
    writer: Option<TrajectoryWriter>,
    /// The first error of the trajectory file, which stops the runs.
    failed: Option<anyhow::Error>,
}

impl Observer<'_> {
    /// Go on, or keep `r`'s error and stop the runs.
    fn go(&mut self, r: anyhow::Result<()>) -> ControlFlow<()> {
        match r {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.failed = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

impl SimulationObserver for Observer<'_> {
    fn begin(&mut self, model: &Model, runs: usize) -> ControlFlow<()> {
        let created = self.trajectory.map(|p| TrajectoryWriter::create(p, model));
        let r = created.transpose().map(|w| self.writer = w);
        // Progress per run on a terminal's stderr only (24 runs take a few seconds;
        // with a stiff contact or a tight tolerance, minutes).
        self.bar = progress(runs as u64);
        self.go(r)
    }
    fn wants_frames(&self) -> bool {
        self.trajectory.is_some()
    }
    fn run_starting(&mut self, posture: &Posture, muscle: Muscle) {
        self.bar
            .set_message(format!("{} × {}", posture.name, muscle.name()));
    }
    fn run_finished(&mut self, run: &RunResult, frames: &[Frame]) -> ControlFlow<()> {
        let r = self
            .writer
            .as_mut()
            .map_or(Ok(()), |w| w.write(run, frames));
        self.bar.inc(1);
        self.go(r)
    }
}

pub fn run(args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.out.as_deref(), "--out")?;
    let setup = SimulationSetup {
        posture_set: args.posture_set.clone(),
        posture: args.posture.clone(),
        muscles: match args.muscle {
            MuscleArg::Soleus => MuscleChoice::One(Muscle::Soleus),
            MuscleArg::Gastrocnemius => MuscleChoice::One(Muscle::Gastrocnemius),
            MuscleArg::Both => MuscleChoice::One(Muscle::Both),
            MuscleArg::All => MuscleChoice::All,
        },
        side: args.side.side(),
        overrides: Override::parse_all(&args.set),
        postures: args.postures.clone(),
    };
    let mut observer = Observer {
        bar: ProgressBar::hidden(),
        trajectory: args.trajectory.as_deref(),
        writer: None,
        failed: None,
    };
    // A trajectory file's error stops the runs: it is the error to report.
    let sim = simulate::simulate(&setup, &mut observer)
        .map_err(|e| observer.failed.take().unwrap_or_else(|| e.into()))?;
    observer.bar.finish_and_clear();
    if let Some(w) = observer.writer {
        w.finish()?;
    }
    match args.format {
        Format::Json => print_json(&sim)?,
        f => {
            let runs = &sim.runs;
            let mut t = vec![tables::model_table(runs), tables::runs_table(runs)];
            t.extend(sim.claims.as_deref().map(tables::claims_table));
            let about = vec![
                ("posture set".to_owned(), args.posture_set.clone()),
                (
                    "postures".to_owned(),
                    args.postures.as_ref().map_or_else(
                        || "built in (data/postures.toml)".to_owned(),
                        |p| p.display().to_string(),
                    ),
                ),
            ];
            let dest = Dest {
                workbook,
                about,
                ..Dest::default()
            };
            print_tables(&t, f, &dest)?
        }
    }
    Ok(ExitCode::SUCCESS)
}
/// Writes the trajectory CSV (`triceps_sim::simulate::trajectory_rows`).
struct TrajectoryWriter {
    path: PathBuf,
    w: csv::Writer<gait_core::output::AtomicFile>,
}

impl TrajectoryWriter {
    fn create(path: &Path, model: &Model) -> anyhow::Result<Self> {
        let f = gait_core::output::AtomicFile::create(path).context("--trajectory")?;
        let mut w = Self {
            path: path.to_owned(),
            w: csv::Writer::from_writer(f),
        };
        w.record(&simulate::trajectory_header(model))?;
        Ok(w)
    }

    fn record(&mut self, rec: &[String]) -> anyhow::Result<()> {
        self.w
            .write_record(rec)
            .with_context(|| format!("writing {}", self.path.display()))
    }

    fn write(&mut self, r: &RunResult, frames: &[Frame]) -> anyhow::Result<()> {
        simulate::trajectory_rows(r, frames).try_for_each(|rec| self.record(&rec))
    }

    fn finish(self) -> anyhow::Result<()> {
        let file = self
            .w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("writing {}", self.path.display()))?;
        file.commit()?;
        Ok(())
    }
}

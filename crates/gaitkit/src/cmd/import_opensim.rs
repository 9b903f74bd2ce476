//! `gaitkit import-opensim`: an OpenSim inverse-kinematics result (`.mot` / `.sto`,
//! gait2392 or Rajagopal coordinates) → the kinematics table, one trial per gait cycle,
//! the cycles from an events file (`--events`) or from the foot contacts of a
//! ground-reaction file (`--from-grf`); docs/formats.md (OpenSim).
//!
//! Prints the cycles imported, the foot-strike pairs skipped and the coordinates left
//! out, with the reasons. Exit 1 on an unreadable file, a missing coordinate, no
//! complete cycle, or a bad option.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use gait_formats::opensim::{import_to, Cycles, Model, OpenSimImport, OpenSimOptions};

use crate::render::{print_json, print_tables, Dest, Format, Table};

/// The model the motion's coordinates belong to.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModelArg {
    /// gait2392 (also gait2354, gait10dof18musc): knee flexion negative.
    Gait2392,
    /// Rajagopal 2015/2016: knee flexion positive.
    Rajagopal,
}

#[derive(Args, Debug)]
pub struct ImportOpenSimArgs {
    /// The inverse-kinematics result (.mot or .sto).
    #[arg(value_name = "IK.mot")]
    pub motion: PathBuf,
    /// The gait events: CSV `side,event,time` (L/R, foot_strike/foot_off, s).
    #[arg(
        long,
        value_name = "EVENTS.csv",
        required_unless_present = "from_grf",
        conflicts_with = "from_grf"
    )]
    pub events: Option<PathBuf>,
    /// Find the foot contacts in a ground-reaction file (vertical force ≥ 20 N).
    #[arg(long, value_name = "grf.mot")]
    pub from_grf: Option<PathBuf>,
    /// The model of the motion (the sign of its knee angle differs).
    #[arg(long, value_enum)]
    pub model: ModelArg,
    /// Patient id of every trial.
    #[arg(long, value_name = "ID")]
    pub patient: String,
    /// Visit date, YYYY-MM-DD.
    #[arg(long, value_name = "YYYY-MM-DD")]
    pub visit_date: String,
    /// The condition of every trial, written as a `condition` column.
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
    /// The kinematics table to write.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Output format of the report.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

pub fn run(args: &ImportOpenSimArgs) -> anyhow::Result<ExitCode> {
    super::args::check_identity(&args.patient, &args.visit_date, args.condition.as_deref())?;
    let cycles = match (&args.events, &args.from_grf) {
        (Some(e), _) => Cycles::Events(e.clone()),
        (None, Some(g)) => Cycles::Grf(g.clone()),
        (None, None) => bail!("give --events EVENTS.csv or --from-grf grf.mot"),
    };
    let options = OpenSimOptions {
        patient_id: args.patient.clone(),
        visit_date: args.visit_date.clone(),
        condition: args.condition.clone(),
        model: match args.model {
            ModelArg::Gait2392 => Model::Gait2392,
            ModelArg::Rajagopal => Model::Rajagopal,
        },
        cycles,
    };
    let plan = gait_core::output::Plan::new()
        .input("IK.mot", &args.motion)
        .inputs("--events", args.events.iter())
        .inputs("--from-grf", args.from_grf.iter())
        .output("--out", &args.out);
    plan.check()?;
    let imported =
        import_to(&args.motion, &options, &args.out).context("importing the OpenSim motion")?;
    match args.format {
        Format::Json => print_json(&imported)?,
        f => {
            let dest = Dest {
                csv_dir: None,
                workbook: None,
                about: vec![(
                    "kinematics table".to_owned(),
                    args.out.display().to_string(),
                )],
                inputs: plan,
            };
            print_tables(&tables(&imported), f, &dest)?
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The report: the cycles imported, the pairs skipped, what was left out.
fn tables(i: &OpenSimImport) -> Vec<Table> {
    let mut cycles = Table::new(
        "import_cycles",
        "Cycles imported",
        &[
            "trial",
            "side",
            "start (s)",
            "end (s)",
            "foot_off_pct (% of cycle)",
        ],
    );
    for (key, c) in i.trials() {
        cycles.push_text(vec![
            key.trial.clone(),
            c.side.letter().to_owned(),
            format!("{:.4}", c.start_s),
            format!("{:.4}", c.end_s),
            format!("{:.1}", c.foot_off_pct),
        ]);
    }
    let mut skipped = Table::new(
        "import_skipped",
        "Foot-strike pairs without a cycle",
        &["side", "start (s)", "end (s)", "why"],
    );
    for s in &i.skipped {
        skipped.push_text(vec![
            s.side.letter().to_owned(),
            format!("{:.4}", s.start_s),
            format!("{:.4}", s.end_s),
            s.reason.clone(),
        ]);
    }
    let mut left_out = Table::new("import_left_out", "Left out", &["what and why"]);
    for n in &i.notes {
        left_out.push_text(vec![n.clone()]);
    }
    vec![cycles, skipped, left_out]
}

//! `gaitkit simulate`: the triceps-surae model of Brunner et al. (2008) — start from a
//! posture, activate soleus, gastrocnemius or both on one leg, and report how pelvis,
//! hip, knee and ankle changed at muscle recoil (the paper's Table 2 layout), with
//! every parameter in force.
//!
//! Exit codes: 0 success (runs that reach `t_max_s` without recoil are reported and
//! flagged, not errors); 1 bad input (unknown posture, set, parameter or value, a value
//! outside its allowed range — docs/model.md lists them; unreadable posture file; a
//! start posture inside the floor). On a terminal, stderr shows a progress bar per run.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use serde::Serialize;
use triceps_sim::claims::{self, ClaimVerdict};
use triceps_sim::{Angles, Model, Muscle, Parameters, Posture, PostureLibrary, RunResult, Side};

use gait_study::tables;

use crate::render::{print_json, print_tables, Format, Table};

/// Which muscle condition(s) to run.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuscleArg {
    Soleus,
    Gastrocnemius,
    Both,
    /// All three conditions.
    All,
}

/// The simulated leg.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SideArg {
    #[value(name = "R")]
    R,
    #[value(name = "L")]
    L,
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
    /// Write the time course of every body's position and orientation and every
    /// reported angle to this CSV file (one row per accepted step of every run).
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: Option<PathBuf>,
}

/// The validated configuration of one `simulate` call.
struct Config {
    params: Parameters,
    library: PostureLibrary,
    postures: Vec<Posture>,
    muscles: Vec<Muscle>,
    side: Side,
}

/// The model parameters after `--set NAME=VALUE` overrides, and the posture library
/// (`--postures FILE`, else the built-in data/postures.toml); shared with `summary`.
pub fn model_inputs(
    set: &[String],
    postures: Option<&std::path::Path>,
) -> anyhow::Result<(Parameters, PostureLibrary)> {
    let mut params = Parameters::default();
    for s in set {
        let Some((name, value)) = s.split_once('=') else {
            bail!("--set `{s}`: expected NAME=VALUE");
        };
        params
            .set(name.trim(), value.trim())
            .with_context(|| format!("--set {s}"))?;
    }
    let library = match postures {
        Some(path) => PostureLibrary::from_file(path)
            .with_context(|| format!("--postures {}", path.display()))?,
        None => PostureLibrary::builtin().context("the built-in data/postures.toml")?,
    };
    Ok((params, library))
}

fn configure(args: &SimulateArgs) -> anyhow::Result<Config> {
    let (params, library) = model_inputs(&args.set, args.postures.as_deref())?;
    let set = library
        .set(&args.posture_set)
        .with_context(|| format!("--posture-set {}", args.posture_set))?;
    let postures = if args.posture == "all" {
        set.postures.clone()
    } else {
        match set.posture(&args.posture) {
            Some(p) => vec![p.clone()],
            None => bail!(
                "--posture {}: no such posture in set `{}` of {} (available: {}, or all)",
                args.posture,
                set.name,
                library.source.display(),
                set.postures
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    };
    let muscles = match args.muscle {
        MuscleArg::Soleus => vec![Muscle::Soleus],
        MuscleArg::Gastrocnemius => vec![Muscle::Gastrocnemius],
        MuscleArg::Both => vec![Muscle::Both],
        MuscleArg::All => Muscle::ALL.to_vec(),
    };
    let side = match args.side {
        SideArg::R => Side::Right,
        SideArg::L => Side::Left,
    };
    Ok(Config {
        params,
        library,
        postures,
        muscles,
        side,
    })
}

/// The JSON report (the output contract of model.md).
#[derive(Serialize)]
struct Report<'a> {
    runs: &'a [RunResult],
    /// The four claims, when the runs cover them (all postures and conditions).
    claims: Option<Vec<ClaimVerdict>>,
    /// The posture file the postures came from.
    postures_file: String,
    parameters: &'a Parameters,
}

pub fn run(args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    let cfg = configure(args)?;
    let model = Model::new(cfg.params.clone()).context("building the model")?;
    let mut runs = Vec::new();
    let mut trajectory = match &args.trajectory {
        Some(path) => Some(TrajectoryWriter::create(path, &model)?),
        None => None,
    };
    // Progress per run on a terminal's stderr only (24 runs take a few seconds; with
    // a stiff contact or a tight tolerance, minutes).
    let bar = super::plot::progress((cfg.muscles.len() * cfg.postures.len()) as u64);
    for &m in &cfg.muscles {
        for p in &cfg.postures {
            bar.set_message(format!("{} × {}", p.name, m.name()));
            let what = || {
                format!(
                    "posture `{}` × {} ({})",
                    p.name,
                    m.name(),
                    cfg.side.letter()
                )
            };
            let r = match trajectory.as_mut() {
                Some(w) => {
                    let (r, frames) = model.run_recorded(p, m, cfg.side).with_context(what)?;
                    w.write(&r, &frames)?;
                    r
                }
                None => model.run(p, m, cfg.side).with_context(what)?,
            };
            runs.push(r);
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    if let Some(w) = trajectory {
        w.finish()?;
    }
    let names: Vec<String> = cfg.postures.iter().map(|p| p.name.clone()).collect();
    let claims = if cfg.muscles.len() == 3 {
        claims::evaluate(&runs, &names).ok()
    } else {
        None
    };
    match args.format {
        Format::Json => print_json(&Report {
            runs: &runs,
            claims,
            postures_file: cfg.library.source.display().to_string(),
            parameters: &cfg.params,
        })?,
        f => print_tables(&tables(&runs, claims.as_deref()), f, None)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn tables(runs: &[RunResult], claims: Option<&[ClaimVerdict]>) -> Vec<Table> {
    let mut out = vec![tables::model_table(runs), tables::runs_table(runs)];
    if let Some(claims) = claims {
        out.push(tables::claims_table(claims));
    }
    out
}

/// Writes the trajectory CSV: identifiers, time, every body's origin (m) and
/// orientation quaternion, and the nine reported angles (deg).
struct TrajectoryWriter {
    path: PathBuf,
    w: csv::Writer<std::fs::File>,
}

impl TrajectoryWriter {
    fn create(path: &std::path::Path, model: &Model) -> anyhow::Result<Self> {
        let f = std::fs::File::create(path)
            .with_context(|| format!("--trajectory: creating {}", path.display()))?;
        let mut w = csv::Writer::from_writer(f);
        let mut header: Vec<String> = ["posture_set", "posture", "muscle", "side", "time_s"]
            .iter()
            .map(|s| (*s).to_owned())
            .collect();
        for b in model.multibody().bodies() {
            for c in ["x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"] {
                header.push(format!("{}_{c}", b.name));
            }
        }
        for a in Angles::NAMES {
            header.push(format!("{a}_deg"));
        }
        w.write_record(&header)
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(Self {
            path: path.to_owned(),
            w,
        })
    }

    fn write(&mut self, r: &RunResult, frames: &[triceps_sim::Frame]) -> anyhow::Result<()> {
        for f in frames {
            let mut rec: Vec<String> = vec![
                r.posture_set.clone(),
                r.posture.clone(),
                r.muscle.name().to_owned(),
                r.side.letter().to_owned(),
                format!("{:.9}", f.configuration.time_s),
            ];
            for b in &f.configuration.bodies {
                rec.extend(b.origin_m.iter().map(|x| format!("{x:.9}")));
                rec.extend(b.orientation_wxyz.iter().map(|x| format!("{x:.9}")));
            }
            rec.extend(f.angles_deg.values().iter().map(|x| format!("{x:.6}")));
            self.w
                .write_record(&rec)
                .with_context(|| format!("writing {}", self.path.display()))?;
        }
        Ok(())
    }

    fn finish(mut self) -> anyhow::Result<()> {
        self.w
            .flush()
            .with_context(|| format!("writing {}", self.path.display()))
    }
}

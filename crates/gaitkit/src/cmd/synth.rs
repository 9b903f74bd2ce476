//! `gaitkit synth`: write a synthetic cohort (SYNTHETIC — NOT PATIENT DATA) in the two
//! input formats, from the model documented in `docs/sample-cohort.md`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Args, ValueEnum};
use gait_synth::{self as synth, SynthConfig, TrialLayout};

use crate::render::{print_tables, workbook_path, Cell, Dest, Format, Table};

/// Trial layout on the command line.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayoutArg {
    /// 3–5 trials per leg, some on a 2 % grid, some without kinetics (default at scale 1).
    Varied,
    /// 5 trials × 101 samples per leg, kinetics everywhere (default at scale > 1).
    Uniform,
}

#[derive(Args, Debug)]
pub struct SynthArgs {
    /// Directory to write legs.csv, kinematics.csv and README.txt into (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Random seed; the shipped sample (data/sample/) is seed 2008.
    #[arg(long, default_value_t = synth::SAMPLE_SEED)]
    pub seed: u64,
    /// Copies of the study's design (1 = 111 children, 224 legs; counts scale with K).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub scale: u32,
    /// Trial layout (default: varied at scale 1, uniform above).
    #[arg(long)]
    pub layout: Option<LayoutArg>,
    /// A small paired cohort instead: each leg in each of these conditions,
    /// comma-separated (e.g. barefoot,afo; the later ones carry an orthosis effect,
    /// docs/sample-cohort.md). Both tables get a `condition` column.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub conditions: Vec<String>,
    /// With --conditions: keep every K-th child of the design (default 4: 28 children).
    #[arg(long, value_name = "K", default_value_t = 4, requires = "conditions")]
    pub every: usize,
    /// How to print the summary of what was written.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format xlsx: the workbook of the summary (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub tables_out: Option<PathBuf>,
    /// Write into a folder that holds legs.csv or kinematics.csv synth did not write
    /// (they are replaced by synthetic data).
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: &SynthArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.tables_out.as_deref(), "--tables-out")?;
    let mut config = SynthConfig::new(args.seed, args.scale).context("invalid --scale")?;
    if let Some(layout) = args.layout {
        config = config.with_layout(match layout {
            LayoutArg::Varied => TrialLayout::Varied,
            LayoutArg::Uniform => TrialLayout::Uniform,
        });
    }
    if !args.force {
        synth::check_folder(&args.out)?;
    }
    let start = Instant::now();
    let cohort = synth::generate(&config).context("generating the synthetic cohort")?;
    let written = if args.conditions.is_empty() {
        cohort.write_to(&args.out)
    } else {
        let conditions: Vec<String> = args
            .conditions
            .iter()
            .map(|c| c.trim().to_owned())
            .collect();
        cohort.write_conditions_to(&args.out, &conditions, args.every)
    }
    .with_context(|| format!("writing the synthetic cohort to {}", args.out.display()))?;
    let seconds = start.elapsed().as_secs_f64();

    let size = |p: &std::path::Path| std::fs::metadata(p).map(|m| m.len()).unwrap_or(0);
    let mut files = Table::new(
        "files",
        &format!(
            "SYNTHETIC — NOT PATIENT DATA: seed {}, scale {}, written in {seconds:.2} s",
            config.seed(),
            config.scale()
        ),
        &["file", "rows", "size (bytes)"],
    );
    for (path, rows) in [
        (&written.legs, Some(written.legs_rows)),
        (&written.kinematics, Some(written.kinematics_rows)),
        (&written.readme, None),
    ] {
        files.push(vec![
            Cell::text(path.display().to_string()),
            rows.map_or(Cell::text(""), |r| Cell::from(r as usize)),
            Cell::from(size(path) as usize),
        ]);
    }
    let flow = cohort.designed_flow();
    let mut steps = Table::new(
        "designed_flow",
        &format!(
            "Designed cohort flow (study criteria in order): {} legs, {} patients in",
            flow.legs_in, flow.patients_in
        ),
        &["step", "criterion", "removed (legs)", "left (legs)"],
    );
    for (i, (criterion, removed, left)) in flow.steps.iter().enumerate() {
        steps.push(vec![
            Cell::Count(i + 1),
            Cell::text(gaitstats::Criteria::default().name(*criterion)),
            Cell::from(*removed),
            Cell::from(*left),
        ]);
    }
    let mut groups = Table::new(
        "designed_groups",
        "Designed groups left",
        &["group", "patients", "legs"],
    );
    for (name, (patients, legs)) in [("hemiplegia", flow.hemiplegia), ("diplegia", flow.diplegia)] {
        groups.push(vec![
            Cell::text(name),
            Cell::from(patients),
            Cell::from(legs),
        ]);
    }
    match args.format {
        Format::Json => crate::render::print_json(&serde_json::json!({
            "synthetic": true,
            "seed": config.seed(),
            "scale": config.scale(),
            "seconds": seconds,
            "files": {
                "legs": { "path": written.legs, "rows": written.legs_rows, "bytes": size(&written.legs) },
                "kinematics": { "path": written.kinematics, "rows": written.kinematics_rows, "bytes": size(&written.kinematics) },
                "readme": { "path": written.readme, "bytes": size(&written.readme) },
            },
            "designed_flow": {
                "legs_in": flow.legs_in,
                "patients_in": flow.patients_in,
                "steps": flow.steps.iter().map(|(c, removed, left)| serde_json::json!({
                    "criterion": gaitstats::Criteria::default().name(*c), "removed_legs": removed, "legs_left": left,
                })).collect::<Vec<_>>(),
                "groups": {
                    "hemiplegia": { "patients": flow.hemiplegia.0, "legs": flow.hemiplegia.1 },
                    "diplegia": { "patients": flow.diplegia.0, "legs": flow.diplegia.1 },
                },
            },
        }))?,
        format => {
            let dest = Dest {
                workbook,
                about: vec![("data".to_owned(), "SYNTHETIC — NOT PATIENT DATA".to_owned())],
                ..Dest::default()
            };
            print_tables(&[files, steps, groups], format, &dest)?
        }
    }
    Ok(ExitCode::SUCCESS)
}

//! `gaitkit params`: the per-leg parameter table of the included legs, one row per leg
//! (patient, side, visit, group, then every parameter over every window, then the
//! leg's Gait Profile Score and nine Gait Variable Scores against the normative set
//! named in the `normative` column), as CSV.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, ValueEnum};
use gaitstats::ParamTable;

use crate::render::{print_tables, workbook_path, Dest, Format};

use super::input::{NormativeArgs, StudyInput, WindowArgs};

#[derive(Args, Debug)]
pub struct ParamsArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub windows: WindowArgs,
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// Measures over windows to add, WINDOW:MEASURE, comma-separated (e.g.
    /// swing:max,swing:argmax,stance:range,foot_off): every parameter's maximum,
    /// minimum, range, argmax or argmin (% of cycle) on each trial over its own window,
    /// averaged over the leg's trials; `foot_off` the value at each trial's foot off
    /// (docs/parameters.md).
    #[arg(long, value_name = "WINDOW:MEASURE", value_delimiter = ',')]
    pub measure: Vec<String>,
    /// The file to write: CSV ('-' for standard output), or with --format xlsx the
    /// workbook.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// csv, xlsx (a workbook: the about sheet, then the table) or parquet.
    #[arg(long, value_enum, default_value_t = ParamsFormat::Csv)]
    pub format: ParamsFormat,
}

/// How `params` writes its table.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParamsFormat {
    /// CSV, full precision, empty where missing.
    #[default]
    Csv,
    /// An Excel workbook (not to standard output).
    Xlsx,
    /// Parquet (not to standard output): text, `Float64` and `Int64` columns.
    Parquet,
}

pub fn run(args: &ParamsArgs) -> anyhow::Result<ExitCode> {
    let set = args.normative.resolve()?;
    let mut study = args.input.study()?;
    gait_study::params::add_measures(&mut study, &args.measure)
        .map_err(|e| anyhow::anyhow!("--measure: {e}"))?;
    let loaded = args.input.load_scored(study, Some(&set))?;
    // The standard windows, the study's own, then the flags'.
    let windows = args
        .windows
        .resolve_over(&gait_study::params::windows(&loaded.study))?;
    let clinic = &loaded.clinic;
    let table = gait_study::params::table(clinic, &windows, &set)?;
    let inputs = args.normative.inputs(loaded.inputs.clone());
    if args.format == ParamsFormat::Xlsx {
        let out = (args.out.as_os_str() != "-").then_some(args.out.as_path());
        let dest = Dest {
            csv_dir: None,
            workbook: workbook_path(Format::Xlsx, out, "--out")?,
            about: loaded.about(),
            inputs,
        };
        print_tables(
            &[gait_study::params::table_model(&table)],
            Format::Xlsx,
            &dest,
        )?;
    } else if args.format == ParamsFormat::Parquet {
        if args.out.as_os_str() == "-" {
            anyhow::bail!("--format parquet writes a file: give --out FILE.parquet");
        }
        let rows =
            crate::render::parquet::write(&gait_study::params::table_model(&table), &args.out)?;
        eprintln!("wrote {rows} legs to {} (Parquet)", args.out.display());
    } else if args.out.as_os_str() == "-" {
        write_params(&table, std::io::stdout().lock())?;
    } else {
        inputs.output("--out", &args.out).check()?;
        gait_core::output::write_with(&args.out, |f| {
            write_params(&table, f).with_context(|| format!("writing {}", args.out.display()))
        })?;
        let r = clinic.cohort.report();
        eprintln!(
            "wrote {} legs × {} parameters to {} ({} of {} legs included)",
            table.legs().len(),
            table.value_columns().len(),
            args.out.display(),
            table.legs().len(),
            r.legs_in
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The CSV of `gait_study::params` (header: `patient_id, side, visit_date, group,
/// trials, foot_off_pct`, then `<parameter>_<window>_<unit>`, then with gait indices
/// `normative`, `gps_deg` and `gvs_<variable>_deg`, with a spatiotemporal table its
/// parameters `<parameter>_<unit>`; empty = missing).
pub fn write_params<W: std::io::Write>(table: &ParamTable, out: W) -> anyhow::Result<()> {
    gait_study::params::write_csv(table, out)?;
    Ok(())
}

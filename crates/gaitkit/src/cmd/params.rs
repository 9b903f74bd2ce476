//! `gaitkit params`: the per-leg parameter table of the included legs, one row per leg
//! (patient, side, visit, group, then every parameter over every window, then the
//! leg's Gait Profile Score and nine Gait Variable Scores against the normative set
//! named in the `normative` column), as CSV.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gaitstats::indices::GPS_VARIABLES;
use gaitstats::ParamTable;

use super::input::{NormativeArgs, StudyInput, WindowArgs};

#[derive(Args, Debug)]
pub struct ParamsArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub windows: WindowArgs,
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// The CSV file to write ('-' for standard output).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
}

pub fn run(args: &ParamsArgs) -> anyhow::Result<ExitCode> {
    let loaded = args.input.load()?;
    // The standard windows, the study's own, then the flags'.
    let builtin = gaitstats::analysis::AnalysisConfig::study_windows();
    let mut base = gaitstats::Window::defaults();
    base.extend(
        loaded
            .study
            .analysis_config()
            .windows
            .iter()
            .filter(|w| !builtin.iter().any(|b| b.name() == w.name()))
            .cloned(),
    );
    let windows = args.windows.resolve_over(&base)?;
    let set = args.normative.resolve()?;
    let clinic = &loaded.clinic;
    let table = ParamTable::compute(&clinic.cohort, &clinic.kinematics, &windows)
        .with_gait_indices(&clinic.kinematics, &set)
        .context("the gait indices")?;
    if args.out.as_os_str() == "-" {
        write_params(&table, std::io::stdout().lock())?;
    } else {
        let file = std::fs::File::create(&args.out)
            .with_context(|| format!("creating {}", args.out.display()))?;
        write_params(&table, std::io::BufWriter::new(file))
            .with_context(|| format!("writing {}", args.out.display()))?;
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

/// Header: `patient_id, side, visit_date, group, trials, foot_off_pct`, then one
/// column `<parameter>_<window>_<unit>` per parameter and window; when the table has
/// gait indices, then `normative` (the set), `gps_deg` and `gvs_<variable>_deg` for the
/// nine GPS variables; empty = missing.
pub fn write_params<W: std::io::Write>(table: &ParamTable, out: W) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = [
        "patient_id",
        "side",
        "visit_date",
        "group",
        "trials",
        "foot_off_pct",
    ]
    .into_iter()
    .map(String::from)
    .collect();
    let with_condition = table.legs().iter().any(|l| l.key.condition.is_some());
    if with_condition {
        header.insert(3, "condition".to_owned());
    }
    for (p, win) in table.value_columns() {
        let unit = match p.unit() {
            "N·m/kg" => "Nm_per_kg",
            "W/kg" => "W_per_kg",
            u => u,
        };
        header.push(format!("{}_{}_{}", p.name(), win.name(), unit));
    }
    let normative = table.normative();
    if normative.is_some() {
        header.push("normative".to_owned());
        header.push("gps_deg".to_owned());
        for c in GPS_VARIABLES {
            header.push(format!("gvs_{}_deg", c.name()));
        }
    }
    w.write_record(&header)?;
    for leg in table.legs() {
        let mut row = vec![
            leg.key.patient_id.clone(),
            leg.key.side.to_string(),
            leg.key.visit_date.to_string(),
        ];
        if with_condition {
            row.push(leg.key.condition.clone().unwrap_or_default());
        }
        row.extend([
            leg.group.clone(),
            leg.trials.to_string(),
            format!("{}", leg.foot_off_pct),
        ]);
        row.extend(
            table
                .row_values(leg)
                .iter()
                .map(|v| v.map(|x| format!("{x}")).unwrap_or_default()),
        );
        if let Some(n) = normative {
            let f = |v: Option<f64>| v.map(|x| format!("{x}")).unwrap_or_default();
            row.push(n.to_owned());
            let scores = leg.scores.as_ref();
            row.push(f(scores.and_then(|s| s.gps())));
            for c in GPS_VARIABLES {
                row.push(f(scores.and_then(|s| s.gvs(c))));
            }
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

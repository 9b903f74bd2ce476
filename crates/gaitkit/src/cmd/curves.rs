//! `gaitkit curves`: the groups' curves compared over the gait cycle (the paper's
//! Fig. 3): per variable, each group's mean and SEM at every % of the cycle, the
//! SPM{t} of a − b with its clusters (random field theory by default, or
//! permutations), the uncorrected t-test at each sample with its stretches
//! where p < α, and each group's mean toe-off; with `--regress-on`, each curve
//! regressed per group on a per-leg scalar; with a study holding paired designs
//! (by condition, by visit, left–right), the SPM{t} of a − b per design with both
//! members' curves. A study with paired designs only (one group) compares no groups
//! and needs no `--groups`; an SPM{t} that cannot be trusted carries a warning.
//!
//! Exit codes: 0 success; 1 bad input or an invalid option combination; 2 usage.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gaitstats::analysis::{CurveMethod, CurvesConfig, Unit};
use gaitstats::stats::spm::SpmPermutations;

use gait_study::tables::curves_tables;
use gait_study::{CurvesOptions, Naming};

use super::input::StudyInput;
use crate::render::{print_json, print_tables, workbook_path, Dest, Format};

#[derive(Args, Debug)]
pub struct CurvesArgs {
    #[command(flatten)]
    pub input: StudyInput,
    /// Significance level of the SPM inference and of the uncorrected stretches.
    #[arg(long, value_name = "ALPHA", default_value_t = 0.05)]
    pub alpha: f64,
    /// spm: SPM{t} with random field theory (default); spm-perm: SPM{t} with
    /// permutation inference; pointwise: only the uncorrected t-test at each sample.
    #[arg(long, value_name = "METHOD", default_value = "spm", value_parser = parse_method)]
    pub method: CurveMethod,
    /// One-tailed SPM inference: group a above group b (or a positive slope) only.
    #[arg(long)]
    pub one_tailed: bool,
    /// Regress each variable's curve, per group, on a per-leg scalar
    /// PARAMETER@WINDOW, e.g. ankle_plantarflexion@stance (windows: stance,
    /// midstance, initial_contact, loading_response, cycle_0_25, or NAME=START:END).
    #[arg(long, value_name = "PARAMETER@WINDOW")]
    pub regress_on: Option<String>,
    /// spm-perm: Monte-Carlo permutations when there are more than 10,000 distinct
    /// ones (at most 10,000 are all enumerated).
    #[arg(long, value_name = "N", default_value_t = SpmPermutations::DEFAULT_ITERATIONS)]
    pub permutations: u64,
    /// spm-perm: seed of the Monte-Carlo permutations.
    #[arg(long, value_name = "SEED", default_value_t = SpmPermutations::default().seed())]
    pub seed: u64,
    /// Variables, comma-separated, in the paper's signs (default hip_flexion,
    /// knee_flexion, ankle_plantarflexion, hip_internal_rotation, pelvic_retraction,
    /// foot_progression).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub variables: Vec<String>,
    /// The two groups compared, a,b (differences a − b; default: the first pair the
    /// study's unpaired comparisons name, hemiplegia,diplegia in the paper's; none for
    /// a study with paired designs only).
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub groups: Vec<String>,
    /// Compare the legs in this condition (default: the study's first condition, when
    /// it has conditions).
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
    /// Unequal variances: Welch's t-test at each sample, and spm1d's
    /// `equal_var=False` SPM{t} (ReML degrees of freedom).
    #[arg(long)]
    pub welch: bool,
    /// Report beside every design the normality of its residuals over the cycle
    /// (spm1d's normality.k2: D'Agostino–Pearson K² at each sample, random field
    /// theory on the χ² field; also on with the study's `[analysis] normality`).
    #[arg(long)]
    pub normality: bool,
    /// Unit of analysis: leg (default) or patient (a patient's curves averaged).
    #[arg(long, value_name = "UNIT", default_value = "leg", value_parser = parse_unit)]
    pub unit: Unit,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
    /// With --format xlsx: the workbook to write (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub out: Option<PathBuf>,
}

fn parse_method(s: &str) -> Result<CurveMethod, String> {
    s.parse()
}

fn parse_unit(s: &str) -> Result<Unit, String> {
    s.parse()
        .map_err(|e: gaitstats::analysis::AnalysisError| e.to_string())
}

impl CurvesArgs {
    fn config(&self, study: &gait_study::Study) -> anyhow::Result<CurvesConfig> {
        let options = CurvesOptions {
            alpha: self.alpha,
            method: self.method,
            one_tailed: self.one_tailed,
            regress_on: self.regress_on.clone(),
            permutations: self.permutations,
            seed: self.seed,
            variables: self.variables.clone(),
            groups: self.groups.clone(),
            condition: self.condition.clone(),
            welch: self.welch,
            unit: self.unit,
            normality: self.normality,
        };
        Ok(options.config(study, Naming::Flags)?)
    }
}

pub fn run(args: &CurvesArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.out.as_deref(), "--out")?;
    let loaded = args.input.load()?;
    let config = args.config(&loaded.study)?;
    let report = loaded
        .clinic
        .curves(&config)
        .context("comparing the curves")?;
    match args.format {
        Format::Json => print_json(&report)?,
        f => {
            let mut t = curves_tables(&report);
            loaded.mark(&mut t);
            print_tables(
                &t,
                f,
                &Dest {
                    csv_dir: args.csv_dir.as_deref(),
                    workbook,
                    about: loaded.about(),
                    inputs: loaded.inputs.clone(),
                },
            )?
        }
    }
    Ok(ExitCode::SUCCESS)
}

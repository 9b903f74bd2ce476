//! `gaitkit analyze`: the cohort, descriptives per group, the study's Spearman
//! correlations and the hemiplegia-vs-diplegia comparisons (or the pairs, windows and
//! groups a user asks for), as tables, JSON (the output contract), CSV or Markdown.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, ValueEnum};
use gait_study::overrides::{self, AnalysisOverrides, Naming};
use gait_study::tables;
use gait_study::SpearmanP;
use gaitstats::analysis::{AnalysisConfig, Unit};
use gaitstats::stats::{Adjust, Permutation};

use super::input::{NormativeArgs, StudyInput, WindowArgs};
use crate::render::{print_json, print_tables, workbook_path, Dest, Format};

#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub windows: WindowArgs,
    #[command(flatten)]
    pub stats: StatsArgs,
    /// The normative set of the leg-level parameters gps and gvs_* (default the shipped
    /// Schwartz et al. 2008 table at the free speed).
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// x parameters of the correlations, comma-separated (default: the study's;
    /// ankle_plantarflexion in the paper's). Any parameter of docs/formats.md: the
    /// windowed ones over --windows, the leg-level ones (gps, gvs_knee_flexion,
    /// cadence, …) as they are. With --y, --windows, --groups or
    /// --compare the flags replace the study's correlations.
    #[arg(long = "x", value_name = "PARAM", value_delimiter = ',')]
    pub x: Vec<String>,
    /// y parameters of the correlations, comma-separated (default
    /// pelvic_retraction,hip_internal_rotation); every x is correlated with every y.
    #[arg(long = "y", value_name = "PARAM", value_delimiter = ',')]
    pub y: Vec<String>,
    /// Windows of the correlations and of the plantarflexion / retraction / hip
    /// rotation comparisons, comma-separated (default stance,midstance and every
    /// --window given).
    #[arg(long = "windows", value_name = "LIST", value_delimiter = ',')]
    pub over: Vec<String>,
    /// The groups: one (correlations only) or two (group a, group b; differences are
    /// a − b). Default: the study's first two (hemiplegia,diplegia).
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub groups: Vec<String>,
    /// Replace the comparisons by these, PARAM@WINDOW, comma-separated (e.g.
    /// knee_flexion@midstance), or the bare name of a leg-level parameter (gps,
    /// gvs_knee_flexion, cadence).
    #[arg(long, value_name = "PARAM@WINDOW", value_delimiter = ',')]
    pub compare: Vec<String>,
    /// The test of every comparison: student, welch, mann_whitney or lmm (the linear
    /// mixed model value ~ factor + (1 | patient), with (1 | patient/side) when a leg
    /// is measured repeatedly; REML, Satterthwaite df); the study's paired designs take
    /// paired_t, wilcoxon or lmm. Default: the study's.
    #[arg(long, value_name = "TEST")]
    pub compare_test: Option<String>,
    /// The method of every correlation: spearman, pearson or rmcorr (the
    /// repeated-measures correlation over each patient's legs). Default: the study's.
    #[arg(long, value_name = "METHOD")]
    pub correlation: Option<String>,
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

/// How Spearman's p is obtained (`--spearman-p`).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpearmanPArg {
    /// Exact enumeration for n ≤ 10 without ties, t-approximation above (default).
    Auto,
    /// The t-approximation everywhere, as scipy.stats.spearmanr.
    T,
    /// Permutation p everywhere (enumeration n ≤ 10, seeded Monte-Carlo above).
    Exact,
}

/// The statistics options shared with `gaitkit curves`; each, when given, overrides
/// the study file.
#[derive(Args, Debug, Clone)]
pub struct StatsArgs {
    /// Welch's t-test (unequal variances) instead of Student's (pooled, the default).
    #[arg(long)]
    pub welch: bool,
    /// Spearman p by permutation everywhere (= --spearman-p exact).
    #[arg(long, conflicts_with = "spearman_p")]
    pub exact: bool,
    /// Spearman p: auto (default: exact for n ≤ 10 without ties, else t), t (scipy's
    /// t-approximation everywhere) or exact.
    #[arg(long, value_enum, value_name = "METHOD")]
    pub spearman_p: Option<SpearmanPArg>,
    /// Monte-Carlo permutations of an exact p above n = 10, at least 1000.
    #[arg(long, value_name = "N", default_value_t = Permutation::DEFAULT_PERMUTATIONS)]
    pub permutations: u64,
    /// Seed of the Monte-Carlo permutations.
    #[arg(long, value_name = "S", default_value_t = Permutation::DEFAULT_SEED)]
    pub seed: u64,
    /// Adjust the report's p-values: none (the paper's), holm, bh. Default: the study's.
    #[arg(long, value_name = "METHOD", value_parser = parse_adjust)]
    pub adjust: Option<Adjust>,
    /// Unit of analysis: leg (the paper's) or patient (a patient's legs averaged).
    /// Default: the study's.
    #[arg(long, value_name = "UNIT", value_parser = parse_unit)]
    pub unit: Option<Unit>,
}

fn parse_adjust(s: &str) -> Result<Adjust, String> {
    s.parse()
        .map_err(|e: gaitstats::stats::ParseAdjustError| e.to_string())
}

fn parse_unit(s: &str) -> Result<Unit, String> {
    s.parse()
        .map_err(|e: gaitstats::analysis::AnalysisError| e.to_string())
}

impl StatsArgs {
    /// The flags given, as settings over the study's (the one function the Python
    /// package also calls).
    pub fn overrides(&self) -> AnalysisOverrides {
        AnalysisOverrides {
            welch: self.welch,
            spearman_p: match (self.exact, self.spearman_p) {
                (true, _) | (_, Some(SpearmanPArg::Exact)) => Some(SpearmanP::Exact),
                (_, Some(SpearmanPArg::T)) => Some(SpearmanP::T),
                (_, Some(SpearmanPArg::Auto)) => Some(SpearmanP::Auto),
                (false, None) => None,
            },
            permutations: Some(self.permutations),
            seed: Some(self.seed),
            adjust: self.adjust.map(|a| a.to_string()),
            unit: self.unit.map(|u| u.to_string()),
            ..AnalysisOverrides::default()
        }
    }
}

/// The groups of `--groups` (default: the study's first `max`).
pub fn groups(
    list: &[String],
    max: usize,
    study: &gait_study::Study,
) -> anyhow::Result<Vec<String>> {
    Ok(overrides::groups(list, max, study, Naming::Flags)?)
}

impl AnalyzeArgs {
    /// The analysis: the study's, with the flags given on top.
    pub fn config(&self, study: &gait_study::Study) -> anyhow::Result<AnalysisConfig> {
        let o = AnalysisOverrides {
            x: self.x.clone(),
            y: self.y.clone(),
            windows: self.over.clone(),
            window: self.windows.windows.clone(),
            groups: self.groups.clone(),
            compare: self.compare.clone(),
            compare_test: self.compare_test.clone(),
            correlation: self.correlation.clone(),
            ..self.stats.overrides()
        };
        Ok(o.apply(study, Naming::Flags)?)
    }
}

pub fn run(args: &AnalyzeArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.out.as_deref(), "--out")?;
    let mut study = args.input.study()?;
    let config = args.config(&study)?;
    *study.analysis_config_mut() = config;
    let set = args.normative.resolve()?;
    let mut loaded = args.input.load_scored(study, Some(&set))?;
    loaded.clinic.normative = Some(set);
    // A group named on the command line must have legs: an analysis of an empty group
    // is only nulls, never a silent empty result.
    if !args.groups.is_empty() {
        for g in groups(&args.groups, 2, &loaded.study)? {
            loaded
                .clinic
                .require_group(&g)
                .with_context(|| format!("--groups {}", args.groups.join(",")))?;
        }
    }
    let report = loaded
        .clinic
        .analyze(&loaded.study)
        .context("running the analysis")?;
    match args.format {
        Format::Json => print_json(&report)?,
        f => {
            let mut t = tables::cohort_tables(&report.cohort);
            t.extend(tables::analysis_tables(&report));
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
            )?;
        }
    }
    // The process ends next: its memory goes back at once. Freeing every leg's curves
    // one by one first cost 2–3 % of the run (more at 100,000 legs).
    std::mem::forget(report);
    std::mem::forget(loaded);
    Ok(ExitCode::SUCCESS)
}

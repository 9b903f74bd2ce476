//! `gaitkit analyze`: the cohort, descriptives per group, the study's Spearman
//! correlations and the hemiplegia-vs-diplegia comparisons (or the pairs, windows and
//! groups a user asks for), as tables, JSON (the output contract), CSV or Markdown.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, ValueEnum};
use gait_study::tables;
use gaitstats::analysis::{self, AnalysisConfig, ComparisonSpec, CorrelationSpec, Unit};
use gaitstats::stats::{Adjust, PValue, Permutation, Variance};
use gaitstats::{Parameter, Window};

use super::input::{StudyInput, WindowArgs};
use crate::render::{print_json, print_tables, Format};

#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub windows: WindowArgs,
    #[command(flatten)]
    pub stats: StatsArgs,
    /// x parameters of the correlations, comma-separated (default: the study's;
    /// ankle_plantarflexion in the paper's). With --y, --windows, --groups or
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
    /// knee_flexion@midstance).
    #[arg(long, value_name = "PARAM@WINDOW", value_delimiter = ',')]
    pub compare: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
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
    /// Applies the flags given to `config`.
    pub fn apply(&self, config: &mut AnalysisConfig) -> anyhow::Result<()> {
        if self.welch {
            config.variance = Variance::Welch;
        }
        let perm = || Permutation::new(self.permutations, self.seed).context("--permutations");
        match (self.exact, self.spearman_p) {
            (true, _) | (_, Some(SpearmanPArg::Exact)) => config.p_value = PValue::Exact(perm()?),
            (_, Some(SpearmanPArg::T)) => config.p_value = PValue::TApprox,
            (_, Some(SpearmanPArg::Auto)) => config.p_value = PValue::Auto,
            (false, None) => {}
        }
        if let Some(a) = self.adjust {
            config.adjust = a;
        }
        if let Some(u) = self.unit {
            config.unit = u;
        }
        Ok(())
    }
}

fn parameters(names: &[String], flag: &str) -> anyhow::Result<Vec<Parameter>> {
    names
        .iter()
        .map(|n| analysis::parameter(n).with_context(|| format!("--{flag} {n}")))
        .collect()
}

/// The groups of `--groups` (default: the study's first `max`). A study that defines
/// its groups (a study file) knows them all: another name is an error naming them.
pub fn groups(
    list: &[String],
    max: usize,
    study: &gait_study::Study,
) -> anyhow::Result<Vec<String>> {
    let default = study.group_names();
    if list.is_empty() {
        return Ok(default.iter().take(max).cloned().collect());
    }
    let g: Vec<String> = list.iter().map(|s| s.trim().to_owned()).collect();
    if g.iter().any(String::is_empty) || g.len() > max {
        anyhow::bail!(
            "--groups {}: give {} group name(s), comma-separated",
            list.join(","),
            if max == 1 { "one" } else { "one or two" }
        );
    }
    if g.len() == 2 && g[0] == g[1] {
        anyhow::bail!("--groups {}: the two groups are the same", list.join(","));
    }
    if study.groups().is_some() {
        if let Some(bad) = g.iter().find(|x| !study.has_group(x)) {
            anyhow::bail!(
                "--groups {}: the study `{}` has no group `{bad}` (its groups: {})",
                list.join(","),
                study.name(),
                default.join(", ")
            );
        }
    }
    Ok(g)
}

impl AnalyzeArgs {
    /// Whether a flag replaces the study's correlations and comparisons.
    fn replaces_specs(&self) -> bool {
        !(self.x.is_empty()
            && self.y.is_empty()
            && self.over.is_empty()
            && self.groups.is_empty()
            && self.compare.is_empty()
            && self.windows.windows.is_empty())
    }

    /// The analysis: the study's, with the flags given on top.
    pub fn config(&self, study: &gait_study::Study) -> anyhow::Result<AnalysisConfig> {
        let mut config = study.analysis_config().clone();
        self.stats.apply(&mut config)?;
        if !self.replaces_specs() {
            return Ok(config);
        }
        let windows = &mut config.windows;
        let mut user_windows = Vec::new();
        for spec in &self.windows.windows {
            let w = Window::parse(spec).with_context(|| format!("--window {spec}"))?;
            if windows.iter().any(|x| x.name() == w.name()) {
                anyhow::bail!(
                    "--window {spec}: a window named `{}` exists already",
                    w.name()
                );
            }
            user_windows.push(w.name().to_owned());
            windows.push(w);
        }
        let over: Vec<String> = if self.over.is_empty() {
            ["stance", "midstance"]
                .into_iter()
                .map(String::from)
                .chain(user_windows)
                .collect()
        } else {
            self.over.iter().map(|w| w.trim().to_owned()).collect()
        };
        for w in &over {
            if !windows.iter().any(|x| x.name() == w) {
                anyhow::bail!(
                    "--windows {w}: no such window (defined: {}; add one with --window NAME=START:END)",
                    windows.iter().map(|x| x.name()).collect::<Vec<_>>().join(", ")
                );
            }
        }
        let over_ref: Vec<&str> = over.iter().map(String::as_str).collect();
        let xs = if self.x.is_empty() {
            vec![Parameter::AnklePlantarflexion]
        } else {
            parameters(&self.x, "x")?
        };
        let ys = if self.y.is_empty() {
            vec![Parameter::PelvicRetraction, Parameter::HipInternalRotation]
        } else {
            parameters(&self.y, "y")?
        };
        let groups = groups(&self.groups, 2, study)?;
        let group_ref: Vec<&str> = groups.iter().map(String::as_str).collect();
        // In a study with conditions, each correlation is asked in each condition.
        let conditions: Vec<Option<String>> = if study.conditions().is_empty() {
            vec![None]
        } else {
            study.conditions().iter().cloned().map(Some).collect()
        };
        let mut correlations = Vec::new();
        for c in AnalysisConfig::correlation_set(&group_ref, &over_ref, &xs, &ys) {
            for cond in &conditions {
                correlations.push(CorrelationSpec {
                    condition: cond.clone(),
                    ..c.clone()
                });
            }
        }
        let comparisons = match (groups.as_slice(), self.compare.is_empty()) {
            ([a, b], true) => AnalysisConfig::study_comparisons(a, b, &over_ref),
            ([a, b], false) => self
                .compare
                .iter()
                .map(|spec| {
                    let (p, w) = spec.split_once('@').with_context(|| {
                        format!(
                            "--compare {spec}: expected PARAM@WINDOW, e.g. knee_flexion@midstance"
                        )
                    })?;
                    let parameter =
                        analysis::parameter(p).with_context(|| format!("--compare {spec}"))?;
                    let w = w.trim();
                    if !windows.iter().any(|x| x.name() == w) {
                        anyhow::bail!("--compare {spec}: no window named `{w}`");
                    }
                    Ok(ComparisonSpec {
                        parameter,
                        window: w.to_owned(),
                        group_a: a.clone(),
                        group_b: b.clone(),
                        condition: None,
                        test: None,
                    })
                })
                .collect::<anyhow::Result<Vec<_>>>()?,
            _ => Vec::new(),
        };
        config.correlations = correlations;
        config.comparisons = comparisons;
        Ok(config)
    }
}

pub fn run(args: &AnalyzeArgs) -> anyhow::Result<ExitCode> {
    let mut study = args.input.study()?;
    let config = args.config(&study)?;
    *study.analysis_config_mut() = config;
    let loaded = args.input.load_with(study)?;
    // A group named on the command line must have legs: an analysis of an empty group
    // is only nulls (issue 14: no silent empties).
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
            print_tables(&t, f, args.csv_dir.as_deref())?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

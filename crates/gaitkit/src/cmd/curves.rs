//! `gaitkit curves`: the pointwise comparison over the gait cycle (the paper's
//! Fig. 3): per variable, each group's mean and SEM at every % of the cycle, the
//! t-test at each sample, the stretches where p < α, and each group's mean toe-off.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gaitstats::analysis::{self, CurvesConfig, Unit};
use gaitstats::stats::{Alpha, Variance};

use gait_study::tables::curves_tables;

use super::analyze::groups;
use super::input::StudyInput;
use crate::render::{print_json, print_tables, Format};

#[derive(Args, Debug)]
pub struct CurvesArgs {
    #[command(flatten)]
    pub input: StudyInput,
    /// Significance level of the stretches (unadjusted, as in the paper).
    #[arg(long, value_name = "ALPHA", default_value_t = 0.05)]
    pub alpha: f64,
    /// Variables, comma-separated, in the paper's signs (default hip_flexion,
    /// knee_flexion, ankle_plantarflexion, hip_internal_rotation, pelvic_retraction,
    /// foot_progression).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub variables: Vec<String>,
    /// The two groups compared, a,b (differences a − b; default: the study's first
    /// two, hemiplegia,diplegia in the paper's).
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub groups: Vec<String>,
    /// Compare the legs in this condition (default: the study's first condition, when
    /// it has conditions).
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
    /// Welch's t-test at each sample instead of Student's.
    #[arg(long)]
    pub welch: bool,
    /// Unit of analysis: leg (default) or patient (a patient's curves averaged).
    #[arg(long, value_name = "UNIT", default_value = "leg", value_parser = parse_unit)]
    pub unit: Unit,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
}

fn parse_unit(s: &str) -> Result<Unit, String> {
    s.parse()
        .map_err(|e: gaitstats::analysis::AnalysisError| e.to_string())
}

impl CurvesArgs {
    fn config(&self, study: &gait_study::Study) -> anyhow::Result<CurvesConfig> {
        let mut c = CurvesConfig::default();
        if !self.variables.is_empty() {
            c.variables = self
                .variables
                .iter()
                .map(|v| analysis::parameter(v).with_context(|| format!("--variables {v}")))
                .collect::<anyhow::Result<_>>()?;
        }
        let g = groups(&self.groups, 2, study)?;
        if g.len() != 2 {
            anyhow::bail!("--groups {}: give two groups, a,b", self.groups.join(","));
        }
        c.group_a = g[0].clone();
        c.group_b = g[1].clone();
        c.alpha = Alpha::new(self.alpha).context("--alpha")?;
        c.variance = if self.welch {
            Variance::Welch
        } else {
            Variance::Pooled
        };
        c.unit = self.unit;
        c.condition = match &self.condition {
            Some(x) if study.conditions().iter().any(|s| s == x) => Some(x.clone()),
            Some(x) => anyhow::bail!(
                "--condition {x}: the study's conditions are {}",
                if study.conditions().is_empty() {
                    "none".to_owned()
                } else {
                    study.conditions().join(", ")
                }
            ),
            None => study.conditions().first().cloned(),
        };
        Ok(c)
    }
}

pub fn run(args: &CurvesArgs) -> anyhow::Result<ExitCode> {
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
            print_tables(&t, f, args.csv_dir.as_deref())?
        }
    }
    Ok(ExitCode::SUCCESS)
}

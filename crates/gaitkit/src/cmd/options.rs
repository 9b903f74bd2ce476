//! The option groups several subcommands share beside the study input: the
//! normative reference, the criteria (a file, then flags over it) and extra windows.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use gait_study::input;
use gaitstats::normative::{NormativeSet, NormativeTable, DEFAULT_SPEED};
use gaitstats::{Criteria, Window};

/// The normal reference: the shipped Schwartz et al. (2008) table or a lab's own, at
/// one walking speed.
#[derive(Args, Debug, Clone)]
pub struct NormativeArgs {
    /// Normative table, CSV with columns speed, variable, cycle_pct, mean, sd (see
    /// docs/patient.md); default: the shipped Schwartz et al. 2008 table.
    #[arg(long, value_name = "FILE")]
    pub normative: Option<PathBuf>,
    /// Walking speed of the normative set: VerySlow, Slow, Free, Fast, VeryFast (or a
    /// speed of the lab's own file).
    #[arg(long, value_name = "SPEED", default_value = DEFAULT_SPEED)]
    pub speed: String,
}

impl NormativeArgs {
    /// `plan` with the normative table as an input, when one is given.
    pub fn inputs(&self, plan: gait_core::output::Plan) -> gait_core::output::Plan {
        plan.inputs("--normative", self.normative.iter())
    }

    /// The set in use.
    pub fn resolve(&self) -> anyhow::Result<NormativeSet> {
        let table = match &self.normative {
            Some(path) => NormativeTable::read(path)
                .with_context(|| format!("--normative {}", path.display()))?,
            None => NormativeTable::schwartz2008().context("the shipped normative table")?,
        };
        table
            .at_speed(&self.speed)
            .with_context(|| format!("--speed {}", self.speed))
    }
}

/// Criteria: a TOML file, then flags on top of it.
#[derive(Args, Debug, Clone, Default)]
pub struct CriteriaArgs {
    /// A TOML criteria file (see docs/criteria.md); flags below override it.
    #[arg(long, value_name = "FILE")]
    pub criteria: Option<PathBuf>,
    /// Switch off the diagnosis criterion (every diagnosis becomes its own group).
    #[arg(long)]
    pub no_diagnosis_criterion: bool,
    /// Diagnoses to include, comma-separated (default hemiplegia,diplegia).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub diagnoses: Option<Vec<String>>,
    /// Switch off the involved-leg criterion.
    #[arg(long)]
    pub no_involved_criterion: bool,
    /// Switch off the full-gait-analysis criterion.
    #[arg(long)]
    pub no_full_gait_criterion: bool,
    /// Minimum plantarflexion at initial contact, deg (default 5).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub min_pf_ic: Option<f64>,
    /// Switch off the plantarflexion-at-initial-contact criterion.
    #[arg(long)]
    pub no_pf_criterion: bool,
    /// Switch off the EMG criterion (mg_terminal_swing).
    #[arg(long)]
    pub no_emg_criterion: bool,
    /// Exclude botulinum toxin within this many months before the visit (default 6).
    #[arg(long, value_name = "MONTHS")]
    pub botox_months: Option<u32>,
    /// Switch off the botulinum toxin criterion.
    #[arg(long)]
    pub no_botox_criterion: bool,
    /// Exclude casting within this many months before the visit (default 12).
    #[arg(long, value_name = "MONTHS")]
    pub casting_months: Option<u32>,
    /// Switch off the casting criterion.
    #[arg(long)]
    pub no_casting_criterion: bool,
    /// Switch off the previous-surgery criterion.
    #[arg(long)]
    pub no_surgery_criterion: bool,
}

impl CriteriaArgs {
    /// The criteria in force: `base` (the study's), or the `--criteria` file, then the
    /// flags (`gait_study::input::CriteriaOverrides`).
    pub fn resolve_over(&self, base: &Criteria) -> anyhow::Result<Criteria> {
        let base = match &self.criteria {
            Some(path) => Criteria::from_toml(path)
                .with_context(|| format!("reading the criteria file {}", path.display()))?,
            None => base.clone(),
        };
        let overrides = input::CriteriaOverrides {
            no_diagnosis: self.no_diagnosis_criterion,
            diagnoses: self.diagnoses.clone(),
            no_involved: self.no_involved_criterion,
            no_full_gait: self.no_full_gait_criterion,
            min_pf_ic: self.min_pf_ic,
            no_pf: self.no_pf_criterion,
            no_emg: self.no_emg_criterion,
            botox_months: self.botox_months,
            no_botox: self.no_botox_criterion,
            casting_months: self.casting_months,
            no_casting: self.no_casting_criterion,
            no_surgery: self.no_surgery_criterion,
        };
        overrides
            .apply(base)
            .context("invalid criteria (--min-pf-ic, --diagnoses)")
    }
}

/// Extra windows, as `--window NAME=START:END`.
#[derive(Args, Debug, Clone, Default)]
pub struct WindowArgs {
    /// An extra window NAME=START:END, % of cycle, both ends included (repeatable).
    #[arg(long = "window", value_name = "NAME=START:END")]
    pub windows: Vec<String>,
}

impl WindowArgs {
    /// `base` (e.g. the study's windows) followed by the user's.
    pub fn resolve_over(&self, base: &[Window]) -> anyhow::Result<Vec<Window>> {
        input::with_windows(base, &self.windows).map_err(|e| match e {
            input::WindowSpecError::Parse { spec, source } => {
                anyhow::Error::new(*source).context(format!("--window {spec}"))
            }
            e => anyhow::anyhow!("--window {e}"),
        })
    }
}

//! The arguments every cohort-based subcommand shares (legs, kinematics, criteria,
//! windows), and their conversion into validated library inputs.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, Window};

/// Inputs and criteria.
#[derive(Args, Debug, Clone)]
pub struct CohortInput {
    /// The legs table (CSV, one row per leg per gait analysis).
    #[arg(long, value_name = "FILE")]
    pub legs: PathBuf,
    /// Kinematics: one or more CSV files or glob patterns (e.g. 'trials/*.csv').
    #[arg(long, value_name = "FILE|GLOB", num_args = 1.., required = true)]
    pub kinematics: Vec<String>,
    #[command(flatten)]
    pub criteria: CriteriaArgs,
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
    /// The criteria in force: defaults, then the file, then the flags.
    pub fn resolve(&self) -> anyhow::Result<Criteria> {
        let mut c = match &self.criteria {
            Some(path) => Criteria::from_toml(path)
                .with_context(|| format!("reading the criteria file {}", path.display()))?,
            None => Criteria::default(),
        };
        if self.no_diagnosis_criterion {
            c.diagnosis.enabled = false;
        }
        if let Some(list) = &self.diagnoses {
            c.diagnosis.include = list.iter().map(|d| d.trim().to_lowercase()).collect();
        }
        if self.no_involved_criterion {
            c.involved.enabled = false;
        }
        if self.no_full_gait_criterion {
            c.full_gait_analysis.enabled = false;
        }
        if let Some(v) = self.min_pf_ic {
            c.pf_at_initial_contact.min_deg = v;
        }
        if self.no_pf_criterion {
            c.pf_at_initial_contact.enabled = false;
        }
        if self.no_emg_criterion {
            c.mg_terminal_swing.enabled = false;
        }
        if let Some(m) = self.botox_months {
            c.botox.months = m;
        }
        if self.no_botox_criterion {
            c.botox.enabled = false;
        }
        if let Some(m) = self.casting_months {
            c.casting.months = m;
        }
        if self.no_casting_criterion {
            c.casting.enabled = false;
        }
        if self.no_surgery_criterion {
            c.previous_surgery.enabled = false;
        }
        c.validated()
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
    /// The standard windows followed by the user's.
    pub fn resolve(&self) -> anyhow::Result<Vec<Window>> {
        let mut all = Window::defaults();
        for spec in &self.windows {
            let w = Window::parse(spec).with_context(|| format!("--window {spec}"))?;
            if all.iter().any(|x| x.name() == w.name()) {
                anyhow::bail!(
                    "--window {spec}: a window named `{}` exists already",
                    w.name()
                );
            }
            all.push(w);
        }
        Ok(all)
    }
}

/// Everything loaded: the legs, the kinematics, the cohort.
pub struct Loaded {
    pub legs: LegsTable,
    pub kinematics: Kinematics,
    pub criteria: Criteria,
    pub cohort: Cohort,
}

impl CohortInput {
    /// Reads both inputs and applies the criteria.
    pub fn load(&self) -> anyhow::Result<Loaded> {
        let criteria = self.criteria.resolve()?;
        let legs = LegsTable::read(&self.legs).context("reading the legs table")?;
        let files = Kinematics::expand(&self.kinematics).context("finding the kinematics files")?;
        let kinematics = Kinematics::read(&files).context("reading the kinematics")?;
        let cohort =
            Cohort::apply(&legs, &kinematics, &criteria).context("applying the criteria")?;
        Ok(Loaded {
            legs,
            kinematics,
            criteria,
            cohort,
        })
    }
}

/// The cohort inputs, defaulting to the shipped sample.
#[derive(Args, Debug, Clone)]
pub struct StudyInput {
    /// The legs table (CSV); default: the shipped sample data/sample/legs.csv.
    #[arg(long, value_name = "FILE", requires = "kinematics")]
    pub legs: Option<PathBuf>,
    /// Kinematics: CSV files or glob patterns; default: data/sample/kinematics.csv.
    #[arg(long, value_name = "FILE|GLOB", num_args = 1.., requires = "legs")]
    pub kinematics: Vec<String>,
    #[command(flatten)]
    pub criteria: CriteriaArgs,
}

/// The shipped sample, relative to the workspace root.
pub const SAMPLE_LEGS: &str = "data/sample/legs.csv";
pub const SAMPLE_KINEMATICS: &str = "data/sample/kinematics.csv";

impl StudyInput {
    /// The inputs: the user's, or the shipped sample found from the current directory
    /// or the workspace root (where the binary was built).
    pub fn resolve(&self) -> anyhow::Result<CohortInput> {
        if let Some(legs) = &self.legs {
            return Ok(CohortInput {
                legs: legs.clone(),
                kinematics: self.kinematics.clone(),
                criteria: self.criteria.clone(),
            });
        }
        let roots = [
            PathBuf::from("."),
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."),
        ];
        for root in &roots {
            let legs = root.join(SAMPLE_LEGS);
            let kin = root.join(SAMPLE_KINEMATICS);
            if legs.is_file() && kin.is_file() {
                let legs = legs.canonicalize().unwrap_or(legs);
                let kin = kin.canonicalize().unwrap_or(kin);
                return Ok(CohortInput {
                    legs,
                    kinematics: vec![kin.to_string_lossy().into_owned()],
                    criteria: self.criteria.clone(),
                });
            }
        }
        bail!(
            "no --legs/--kinematics given and the shipped sample ({SAMPLE_LEGS}, \
             {SAMPLE_KINEMATICS}) is not under the current directory nor under {}; \
             pass --legs FILE --kinematics FILE",
            roots[1].display()
        )
    }
}

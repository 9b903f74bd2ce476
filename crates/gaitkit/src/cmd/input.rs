//! The arguments every analysing subcommand shares (study, legs, kinematics,
//! criteria, windows), and their conversion into validated library inputs.
//!
//! Precedence: the built-in defaults, then the study file (`--study`, default the
//! paper's study), then the flags. Without `--legs`/`--kinematics` (and without a
//! `[data]` section in the study) the shipped synthetic sample is used, and stderr and
//! every title say so.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use gait_study::{Clinic, DataNote, Study};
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
    /// flags.
    pub fn resolve_over(&self, base: &Criteria) -> anyhow::Result<Criteria> {
        let mut c = match &self.criteria {
            Some(path) => Criteria::from_toml(path)
                .with_context(|| format!("reading the criteria file {}", path.display()))?,
            None => base.clone(),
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
    /// `base` (e.g. the study's windows) followed by the user's.
    pub fn resolve_over(&self, base: &[Window]) -> anyhow::Result<Vec<Window>> {
        let mut all = base.to_vec();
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

/// The study, its inputs and its cohort.
#[derive(Args, Debug, Clone, Default)]
pub struct StudyInput {
    /// A study file (TOML; docs/study.md): groups, criteria, conditions, designs.
    /// Default: the paper's study (data/studies/brunner2008.toml). Flags override it.
    #[arg(long, value_name = "FILE")]
    pub study: Option<PathBuf>,
    /// The legs table (CSV); default: the study's [data], else the shipped sample
    /// data/sample/legs.csv.
    #[arg(long, value_name = "FILE", requires = "kinematics")]
    pub legs: Option<PathBuf>,
    /// Kinematics: CSV files or glob patterns (e.g. 'trials/*.csv'); default as --legs.
    #[arg(long, value_name = "FILE|GLOB", num_args = 1.., requires = "legs")]
    pub kinematics: Vec<String>,
    /// The per-cycle spatiotemporal table (`gaitkit import-c3d --spatiotemporal-out`):
    /// its means per leg become the leg-level parameters cadence, walking_speed, …
    /// (docs/formats.md). Default: the study's [data] spatiotemporal, if any.
    #[arg(long, value_name = "FILE")]
    pub spatiotemporal: Option<PathBuf>,
    #[command(flatten)]
    pub criteria: CriteriaArgs,
}

/// The shipped sample, relative to the workspace root.
pub const SAMPLE_LEGS: &str = "data/sample/legs.csv";
pub const SAMPLE_KINEMATICS: &str = "data/sample/kinematics.csv";

/// A study with its data loaded.
pub struct Loaded {
    pub study: Study,
    pub clinic: Clinic,
    pub data: DataNote,
    /// Set when the shipped sample (or the built-in study) stands in for inputs not
    /// given: what every title says.
    pub default_note: Option<String>,
}

impl Loaded {
    /// ` — <note>` for a title, or nothing.
    pub fn title_suffix(&self) -> String {
        self.default_note
            .as_deref()
            .map(|n| format!(" — {n}"))
            .unwrap_or_default()
    }

    /// Marks every table's title with [`Loaded::title_suffix`].
    pub fn mark(&self, tables: &mut [gait_study::Table]) {
        let suffix = self.title_suffix();
        if suffix.is_empty() {
            return;
        }
        for t in tables {
            if !t.title.contains(&suffix) && !t.title.contains("SYNTHETIC") {
                t.title.push_str(&suffix);
            }
        }
    }
}

/// The workspace roots the shipped files are looked for under: the current directory,
/// then where the binary was built.
fn roots() -> [PathBuf; 2] {
    [
        PathBuf::from("."),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."),
    ]
}

/// The shipped sample's two files.
fn shipped_sample() -> anyhow::Result<(PathBuf, String)> {
    for root in roots() {
        let legs = root.join(SAMPLE_LEGS);
        let kin = root.join(SAMPLE_KINEMATICS);
        if legs.is_file() && kin.is_file() {
            let legs = legs.canonicalize().unwrap_or(legs);
            let kin = kin.canonicalize().unwrap_or(kin);
            return Ok((legs, kin.to_string_lossy().into_owned()));
        }
    }
    bail!(
        "no --legs/--kinematics given and the shipped sample ({SAMPLE_LEGS}, \
         {SAMPLE_KINEMATICS}) is not under the current directory nor under {}; \
         pass --legs FILE --kinematics FILE",
        roots()[1].display()
    )
}

impl StudyInput {
    /// The study: `--study`, else the paper's; the criteria flags applied on top.
    pub fn study(&self) -> anyhow::Result<Study> {
        let mut study = match &self.study {
            Some(path) => {
                Study::from_toml(path).with_context(|| format!("--study {}", path.display()))?
            }
            None => Study::brunner2008(),
        };
        let criteria = self.criteria.resolve_over(study.criteria())?;
        study.set_criteria(criteria);
        Ok(study)
    }

    /// The study and its data: the flags' files, the study's [data], or the shipped
    /// sample (said on stderr).
    pub fn load(&self) -> anyhow::Result<Loaded> {
        let study = self.study()?;
        self.load_with(study)
    }

    /// [`StudyInput::load`] with a study already resolved (and adjusted by the caller).
    pub fn load_with(&self, study: Study) -> anyhow::Result<Loaded> {
        let (legs, kinematics, sample) = match (&self.legs, study.data()) {
            (Some(legs), _) => (legs.clone(), self.kinematics.clone(), false),
            (None, Some(d)) => (d.legs.clone(), d.kinematics.clone(), false),
            (None, None) => {
                let (l, k) = shipped_sample()?;
                (l, vec![k], true)
            }
        };
        let default_note = if sample {
            let note = format!(
                "shipped SYNTHETIC sample (data/sample, not patient data), study {}",
                study.name()
            );
            eprintln!(
                "note: no --legs/--kinematics given: using the {note}; pass --legs FILE --kinematics FILE for your own data"
            );
            Some(note)
        } else {
            None
        };
        let mut clinic = Clinic::load(&study, &legs, &kinematics).with_context(|| {
            format!(
                "loading the study `{}` on {} and {}",
                study.name(),
                legs.display(),
                kinematics.join(", ")
            )
        })?;
        let spatiotemporal = self
            .spatiotemporal
            .clone()
            .or_else(|| study.data().and_then(|d| d.spatiotemporal.clone()));
        if let Some(path) = spatiotemporal {
            clinic = clinic
                .with_spatiotemporal(&path)
                .with_context(|| format!("the spatiotemporal table {}", path.display()))?;
        }
        let data = DataNote {
            legs: legs.display().to_string(),
            kinematics: kinematics.clone(),
            synthetic_sample: sample,
            study: study.name().to_owned(),
            study_file: study.path().map(|p| p.display().to_string()),
        };
        Ok(Loaded {
            study,
            clinic,
            data,
            default_note,
        })
    }
}

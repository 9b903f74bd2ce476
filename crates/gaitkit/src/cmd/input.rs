//! The arguments every analysing subcommand shares (study, legs, kinematics,
//! criteria, windows), and their conversion into validated library inputs.
//!
//! Precedence: the built-in defaults, then the study file (`--study`, default the
//! paper's study), then the flags. Without `--legs`/`--kinematics` (and without a
//! `[data]` section in the study) the shipped synthetic sample is used, and stderr and
//! every title say so.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use gait_core::output::Plan;
use gait_study::{input, ClinicalData, DataNote, Study};

pub use super::options::{CriteriaArgs, NormativeArgs, WindowArgs};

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
    /// A kinematics table (the format of kinematics.csv) of typically developing
    /// controls: each leg's Gait Deviation Index `gdi` is scored against them
    /// (docs/parameters.md). Default: the study's [indices] gdi_controls, if any.
    #[arg(long, value_name = "FILE")]
    pub gdi_controls: Option<PathBuf>,
    /// A lab's GDI feature basis (CSV: variable,pct, then one column per feature; 459
    /// rows; docs/parameters.md): the features are the projections on it instead of
    /// the basis fitted on each run. Default: the study's [indices] gdi_basis, if any.
    #[arg(long, value_name = "FILE")]
    pub gdi_basis: Option<PathBuf>,
    #[command(flatten)]
    pub criteria: CriteriaArgs,
}

pub use gait_study::input::SAMPLE_LEGS;

/// A study with its data loaded.
pub struct Loaded {
    pub study: Study,
    pub clinic: ClinicalData,
    pub data: DataNote,
    /// Set when the shipped sample (or the built-in study) stands in for inputs not
    /// given: what every title says.
    pub default_note: Option<String>,
    /// Every file read (study, criteria, legs, kinematics, spatiotemporal), for the
    /// outputs' check (`gait_core::output`).
    pub inputs: Plan,
}

impl Loaded {
    /// ` — <note>` for a title, or nothing.
    pub fn title_suffix(&self) -> String {
        self.default_note
            .as_deref()
            .map(|n| format!(" — {n}"))
            .unwrap_or_default()
    }

    /// The study and the data read, for a workbook's first sheet.
    pub fn about(&self) -> Vec<(String, String)> {
        let d = &self.data;
        vec![
            ("study".to_owned(), d.study.clone()),
            (
                "study file".to_owned(),
                d.study_file
                    .clone()
                    .unwrap_or_else(|| "built in".to_owned()),
            ),
            ("legs".to_owned(), d.legs.clone()),
            ("kinematics".to_owned(), d.kinematics.join(", ")),
            (
                "data".to_owned(),
                self.default_note
                    .clone()
                    .unwrap_or_else(|| "the files above".to_owned()),
            ),
        ]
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

/// The workspace roots the shipped sample is looked for under: the current
/// directory, then where the binary was built.
fn roots() -> Vec<PathBuf> {
    vec![
        PathBuf::from("."),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."),
    ]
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
        study.set_gdi_controls(self.gdi_controls.clone());
        study.set_gdi_basis(self.gdi_basis.clone());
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
        self.load_scored(study, None)
    }

    /// [`StudyInput::load_with`] with each gait cycle scored against `normative` (the
    /// per-cycle GVS and GPS; `None`: the shipped set at its default speed).
    pub fn load_scored(
        &self,
        study: Study,
        normative: Option<&gaitstats::normative::NormativeSet>,
    ) -> anyhow::Result<Loaded> {
        let files = input::data_files(
            &study,
            self.legs.as_deref(),
            &self.kinematics,
            &input::Fallback::Sample(roots()),
        )?;
        let (legs, kinematics, sample) = (files.legs, files.kinematics, files.sample);
        let default_note = if sample {
            let note = input::sample_note(&study);
            eprintln!(
                "note: no --legs/--kinematics given: using the {note}; pass --legs FILE --kinematics FILE for your own data"
            );
            Some(note)
        } else {
            None
        };
        let mut clinic = ClinicalData::load_scored(&study, &legs, &kinematics, normative)
            .with_context(|| {
                format!(
                    "loading the study `{}` on {} and {}",
                    study.name(),
                    legs.display(),
                    kinematics.join(", ")
                )
            })?;
        let mut inputs = Plan::new()
            .inputs("--study", self.study.iter())
            .inputs("--criteria", self.criteria.criteria.iter())
            .input("--legs", &legs)
            .inputs("--kinematics", kinematics_files(&kinematics))
            .inputs("--gdi-controls", study.gdi_controls().iter())
            .inputs("--gdi-basis", study.gdi_basis().iter());
        if let Some(path) = input::spatiotemporal(&study, self.spatiotemporal.as_deref()) {
            inputs = inputs.input("--spatiotemporal", &path);
            clinic = clinic
                .with_spatiotemporal(&path)
                .with_context(|| format!("the spatiotemporal table {}", path.display()))?;
        }
        let data = DataNote::of(
            &study,
            legs.display().to_string(),
            kinematics.clone(),
            sample,
        );
        Ok(Loaded {
            study,
            clinic,
            data,
            default_note,
            inputs,
        })
    }
}

/// The files of kinematics patterns (globs expanded; a pattern that matches nothing
/// stands for itself, its reader reports it).
pub fn kinematics_files(patterns: &[String]) -> Vec<PathBuf> {
    gaitstats::Kinematics::expand(patterns)
        .unwrap_or_else(|_| patterns.iter().map(PathBuf::from).collect())
}

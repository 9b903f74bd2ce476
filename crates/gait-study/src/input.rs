//! What a study run reads, decided once for the CLI and Python: the criteria
//! overrides on top of a study's criteria, the extra windows on top of its windows,
//! and which legs and kinematics files are read (given ones, the study's `[data]`,
//! or the shipped synthetic sample).

use std::path::{Path, PathBuf};

use gaitstats::{Criteria, Window};

use crate::study::{Study, StudyData};

/// The shipped synthetic sample's legs table, relative to the workspace root.
pub const SAMPLE_LEGS: &str = "data/sample/legs.csv";
/// The shipped synthetic sample's kinematics, relative to the workspace root.
pub const SAMPLE_KINEMATICS: &str = "data/sample/kinematics.csv";

/// Criteria switched off or changed on top of a study's criteria (the CLI's
/// criteria flags): `true` switches a criterion off, a value replaces its threshold.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CriteriaOverrides {
    /// Switch off the diagnosis criterion.
    pub no_diagnosis: bool,
    /// The diagnoses to include (trimmed and lower-cased).
    pub diagnoses: Option<Vec<String>>,
    /// Switch off the involved-leg criterion.
    pub no_involved: bool,
    /// Switch off the full-gait-analysis criterion.
    pub no_full_gait: bool,
    /// Minimum plantarflexion at initial contact, deg.
    pub min_pf_ic: Option<f64>,
    /// Switch off the plantarflexion-at-initial-contact criterion.
    pub no_pf: bool,
    /// Switch off the EMG criterion (mg_terminal_swing).
    pub no_emg: bool,
    /// Months before the visit within which botulinum toxin excludes a leg.
    pub botox_months: Option<u32>,
    /// Switch off the botulinum toxin criterion.
    pub no_botox: bool,
    /// Months before the visit within which casting excludes a leg.
    pub casting_months: Option<u32>,
    /// Switch off the casting criterion.
    pub no_casting: bool,
    /// Switch off the previous-surgery criterion.
    pub no_surgery: bool,
}

impl CriteriaOverrides {
    /// `base` with the overrides on top, validated (a threshold out of range, an
    /// empty diagnosis list are errors).
    pub fn apply(&self, base: Criteria) -> gaitstats::Result<Criteria> {
        let mut c = base;
        if self.no_diagnosis {
            c.diagnosis.enabled = false;
        }
        if let Some(list) = &self.diagnoses {
            c.diagnosis.include = list.iter().map(|d| d.trim().to_lowercase()).collect();
        }
        if self.no_involved {
            c.involved.enabled = false;
        }
        if self.no_full_gait {
            c.full_gait_analysis.enabled = false;
        }
        if let Some(v) = self.min_pf_ic {
            c.pf_at_initial_contact.min_deg = v;
        }
        if self.no_pf {
            c.pf_at_initial_contact.enabled = false;
        }
        if self.no_emg {
            c.mg_terminal_swing.enabled = false;
        }
        if let Some(m) = self.botox_months {
            c.botox.months = m;
        }
        if self.no_botox {
            c.botox.enabled = false;
        }
        if let Some(m) = self.casting_months {
            c.casting.months = m;
        }
        if self.no_casting {
            c.casting.enabled = false;
        }
        if self.no_surgery {
            c.previous_surgery.enabled = false;
        }
        c.validated()
    }
}

/// `base` with the sections of a criteria file in `sections` on top, key by key
/// (`{"botox": {"months": 3}}`); a `preset` key starts from that preset instead of
/// `base`. Unknown sections and keys are errors, as in a criteria file.
pub fn criteria_with_sections(
    base: &Criteria,
    sections: toml::Table,
) -> gaitstats::Result<Criteria> {
    if sections.contains_key("preset") {
        return Criteria::from_table(sections);
    }
    let mut table = toml::Table::try_from(base).map_err(|e| gaitstats::Error::Criteria {
        path: None,
        reason: format!("internal: criteria as TOML: {e}"),
    })?;
    for (section, value) in sections {
        match (table.get_mut(&section), value) {
            (Some(toml::Value::Table(into)), toml::Value::Table(o)) => into.extend(o),
            (_, v) => {
                table.insert(section, v);
            }
        }
    }
    table.insert("preset".into(), toml::Value::String("none".into()));
    Criteria::from_table(table)
}

/// An extra window that cannot be added.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WindowSpecError {
    /// Not `NAME=START:END` with valid bounds.
    #[error("{spec}")]
    Parse {
        /// The window as given.
        spec: String,
        /// Why it is not a window.
        #[source]
        source: Box<gaitstats::Error>,
    },
    /// A window of that name exists already.
    #[error("{spec}: a window named `{name}` exists already")]
    Duplicate {
        /// The window as given.
        spec: String,
        /// Its name.
        name: String,
    },
}

/// `base` (e.g. the study's windows) followed by the windows `NAME=START:END` of
/// `specs`, each name once.
pub fn with_windows(base: &[Window], specs: &[String]) -> Result<Vec<Window>, WindowSpecError> {
    let mut all = base.to_vec();
    for spec in specs {
        let w = Window::parse(spec).map_err(|source| WindowSpecError::Parse {
            spec: spec.clone(),
            source: Box::new(source),
        })?;
        if all.iter().any(|x| x.name() == w.name()) {
            return Err(WindowSpecError::Duplicate {
                spec: spec.clone(),
                name: w.name().to_owned(),
            });
        }
        all.push(w);
    }
    Ok(all)
}

/// The data a study run reads.
#[derive(Debug, Clone, PartialEq)]
pub struct DataFiles {
    /// The legs table.
    pub legs: PathBuf,
    /// The kinematics files or glob patterns.
    pub kinematics: Vec<String>,
    /// True when the shipped synthetic sample stands in for data not given.
    pub sample: bool,
}

/// Where the data come from when none are given.
#[derive(Debug, Clone, PartialEq)]
pub enum Fallback {
    /// The study's `[data]`, else the shipped sample found under one of these roots
    /// (the CLI: the current directory, then where it was built).
    Sample(Vec<PathBuf>),
    /// The study's `[data]`, else nothing (Python: the data must be given).
    StudyOnly,
}

/// Why no data could be chosen.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// No data given, none in the study, and the shipped sample not found.
    #[error("no --legs/--kinematics given and the shipped sample ({SAMPLE_LEGS}, {SAMPLE_KINEMATICS}) is not under the current directory nor under {}; pass --legs FILE --kinematics FILE", searched.last().map(|p| p.display().to_string()).unwrap_or_default())]
    NoSample {
        /// The roots looked under.
        searched: Vec<PathBuf>,
    },
    /// No data given and the study has no `[data]` section.
    #[error("give legs and kinematics (study `{study}` has no [data] section)")]
    NotGiven {
        /// The study's name.
        study: String,
    },
}

/// The legs and kinematics to read: `legs` and `kinematics` when given, else the
/// study's `[data]`, else as `fallback` says.
pub fn data_files(
    study: &Study,
    legs: Option<&Path>,
    kinematics: &[String],
    fallback: &Fallback,
) -> Result<DataFiles, DataError> {
    match (legs, study.data()) {
        (Some(legs), _) => Ok(DataFiles {
            legs: legs.to_path_buf(),
            kinematics: kinematics.to_vec(),
            sample: false,
        }),
        (
            None,
            Some(StudyData {
                legs, kinematics, ..
            }),
        ) => Ok(DataFiles {
            legs: legs.clone(),
            kinematics: kinematics.clone(),
            sample: false,
        }),
        (None, None) => match fallback {
            Fallback::StudyOnly => Err(DataError::NotGiven {
                study: study.name().to_owned(),
            }),
            Fallback::Sample(roots) => shipped_sample(roots).ok_or_else(|| DataError::NoSample {
                searched: roots.clone(),
            }),
        },
    }
}

/// The shipped sample under the first of `roots` that has both files.
fn shipped_sample(roots: &[PathBuf]) -> Option<DataFiles> {
    roots.iter().find_map(|root| {
        let legs = root.join(SAMPLE_LEGS);
        let kin = root.join(SAMPLE_KINEMATICS);
        (legs.is_file() && kin.is_file()).then(|| DataFiles {
            legs: legs.canonicalize().unwrap_or(legs),
            kinematics: vec![kin
                .canonicalize()
                .unwrap_or(kin)
                .to_string_lossy()
                .into_owned()],
            sample: true,
        })
    })
}

/// What every title says when the shipped sample stands in for the data.
pub fn sample_note(study: &Study) -> String {
    format!(
        "shipped SYNTHETIC sample (data/sample, not patient data), study {}",
        study.name()
    )
}

/// The per-cycle spatiotemporal table to join: the one given, else the study's.
pub fn spatiotemporal(study: &Study, given: Option<&Path>) -> Option<PathBuf> {
    given
        .map(Path::to_path_buf)
        .or_else(|| study.data().and_then(|d| d.spatiotemporal.clone()))
}

//! The criteria: each switch and threshold (the paper's defaults), the presets,
//! reading them from TOML, and the test of one leg against one criterion.

use std::path::Path;

use chrono::{Months, NaiveDate};
use serde::{Deserialize, Serialize};

use super::no_kinematics;
use crate::error::{Error, Result};
use crate::ingest::kinematics::Kinematics;
use crate::ingest::legs::LegRecord;
use crate::variable::Column;

/// Comparisons against an angle threshold allow this much rounding from trial
/// averaging, deg (so that 5.0 computed as 4.999999999999 is still 5.0).
pub const THRESHOLD_EPS_DEG: f64 = 1e-9;

fn on() -> bool {
    true
}

/// A criterion that is simply on or off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Switch {
    #[serde(default = "on")]
    /// Whether the criterion is applied.
    pub enabled: bool,
}

impl Default for Switch {
    fn default() -> Self {
        Switch { enabled: true }
    }
}

/// Include: the diagnosis is one of `include` (case-insensitive).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiagnosisCriterion {
    /// Whether the criterion is applied.
    pub enabled: bool,
    /// Default: `hemiplegia`, `diplegia` (the paper's two groups).
    pub include: Vec<String>,
}

impl Default for DiagnosisCriterion {
    fn default() -> Self {
        DiagnosisCriterion {
            enabled: true,
            include: vec!["hemiplegia".into(), "diplegia".into()],
        }
    }
}

/// Include: plantarflexion at initial contact (the 0 % sample of the trial-averaged
/// curve, −ankle_dorsiflexion) of at least `min_deg`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantarflexionCriterion {
    /// Whether the criterion is applied.
    pub enabled: bool,
    /// Degrees; default 5 (the paper's).
    pub min_deg: f64,
}

impl Default for PlantarflexionCriterion {
    fn default() -> Self {
        PlantarflexionCriterion {
            enabled: true,
            min_deg: 5.0,
        }
    }
}

/// Exclude: a treatment within `months` calendar months before the visit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonthsCriterion {
    #[serde(default = "on")]
    /// Whether the criterion is applied.
    pub enabled: bool,
    /// Calendar months before the visit (the day clamped to the month's end).
    pub months: u32,
}

/// Every criterion, in the order they run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    /// Diagnosis in the list ([`Criterion::Diagnosis`]).
    pub diagnosis: DiagnosisCriterion,
    /// Only involved legs ([`Criterion::Involved`]).
    pub involved: Switch,
    /// A full gait analysis ([`Criterion::FullGaitAnalysis`]).
    pub full_gait_analysis: Switch,
    /// Plantarflexion at initial contact ([`Criterion::PfAtInitialContact`]).
    pub pf_at_initial_contact: PlantarflexionCriterion,
    /// Gastrocnemius in terminal swing ([`Criterion::MgTerminalSwing`]).
    pub mg_terminal_swing: Switch,
    /// Default 6 months (the paper's).
    pub botox: MonthsCriterion,
    /// Default 12 months (the paper's).
    pub casting: MonthsCriterion,
    /// No previous surgery ([`Criterion::PreviousSurgery`]).
    pub previous_surgery: Switch,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            diagnosis: DiagnosisCriterion::default(),
            involved: Switch::default(),
            full_gait_analysis: Switch::default(),
            pf_at_initial_contact: PlantarflexionCriterion::default(),
            mg_terminal_swing: Switch::default(),
            botox: MonthsCriterion {
                enabled: true,
                months: 6,
            },
            casting: MonthsCriterion {
                enabled: true,
                months: 12,
            },
            previous_surgery: Switch::default(),
        }
    }
}

/// One criterion (the order of the variants is the order they run).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Criterion {
    /// Diagnosis in the study's list (by default hemiplegia or diplegia).
    Diagnosis,
    /// Only the involved leg.
    Involved,
    /// A full gait analysis was done (`full_gait_analysis`).
    FullGaitAnalysis,
    /// Ankle plantarflexion at initial contact of at least the threshold (5° by default).
    PfAtInitialContact,
    /// Medial gastrocnemius active in terminal swing.
    MgTerminalSwing,
    /// No botulinum toxin within the months before the visit.
    Botox,
    /// No serial casting within the months before the visit.
    Casting,
    /// No previous surgery.
    PreviousSurgery,
}

impl Criterion {
    /// Every criterion, in the order they are applied.
    pub const ALL: [Criterion; 8] = [
        Criterion::Diagnosis,
        Criterion::Involved,
        Criterion::FullGaitAnalysis,
        Criterion::PfAtInitialContact,
        Criterion::MgTerminalSwing,
        Criterion::Botox,
        Criterion::Casting,
        Criterion::PreviousSurgery,
    ];

    /// The legs-table column the criterion reads (`None`: it reads the kinematics).
    pub fn column(self) -> Option<&'static str> {
        match self {
            Criterion::Diagnosis => Some("diagnosis"),
            Criterion::Involved => Some("involved"),
            Criterion::FullGaitAnalysis => Some("full_gait_analysis"),
            Criterion::PfAtInitialContact => None,
            Criterion::MgTerminalSwing => Some("mg_terminal_swing"),
            Criterion::Botox => Some("last_botox_date"),
            Criterion::Casting => Some("last_casting_date"),
            Criterion::PreviousSurgery => Some("previous_surgery"),
        }
    }
}

/// A named set of criteria a study starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Preset {
    /// The paper's eight criteria, in order (Brunner et al. 2008): the default.
    #[default]
    Brunner2008,
    /// No criterion: every leg with kinematics is in (groups still apply).
    None,
}

impl Preset {
    /// `brunner2008` or `none`.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Brunner2008 => "brunner2008",
            Preset::None => "none",
        }
    }

    /// The criteria of the preset.
    pub fn criteria(self) -> Criteria {
        let mut c = Criteria::default();
        if self == Preset::None {
            c.diagnosis.enabled = false;
            c.involved.enabled = false;
            c.full_gait_analysis.enabled = false;
            c.pf_at_initial_contact.enabled = false;
            c.mg_terminal_swing.enabled = false;
            c.botox.enabled = false;
            c.casting.enabled = false;
            c.previous_surgery.enabled = false;
        }
        c
    }
}

impl Criteria {
    /// Reads a TOML criteria file: an optional `preset = "brunner2008" | "none"`
    /// (default brunner2008), then sections that override it — a section may list only
    /// what changes (`[botox] enabled = false`).
    pub fn from_toml(path: &Path) -> Result<Criteria> {
        let text = gait_core::input::read_text_bounded(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| Error::Criteria {
            path: Some(path.to_path_buf()),
            reason: gait_core::echo::clip_lines(&e.to_string()),
        })?;
        Criteria::from_table(table).map_err(|e| match e {
            Error::Criteria { reason, .. } => Error::Criteria {
                path: Some(path.to_path_buf()),
                reason,
            },
            other => other,
        })
    }

    /// Criteria from a parsed TOML table (a criteria file, or a study file's
    /// `[criteria]` section): the preset, overridden key by key, then validated.
    pub fn from_table(mut table: toml::Table) -> Result<Criteria> {
        let bad = |reason: String| Error::Criteria { path: None, reason };
        let preset = match table.remove("preset") {
            None => Preset::default(),
            Some(v) => v
                .try_into::<Preset>()
                .map_err(|_| bad("preset must be \"brunner2008\" or \"none\"".into()))?,
        };
        let mut base =
            toml::Table::try_from(preset.criteria()).map_err(|e| bad(format!("internal: {e}")))?;
        for (section, value) in table {
            match (base.get_mut(&section), value) {
                (Some(toml::Value::Table(into)), toml::Value::Table(over)) => {
                    for (k, v) in over {
                        if !into.contains_key(&k) {
                            return Err(bad(format!(
                                "[{section}] has no key `{k}` (it has: {})",
                                into.keys().cloned().collect::<Vec<_>>().join(", ")
                            )));
                        }
                        into.insert(k, v);
                    }
                }
                (Some(_), _) => {
                    return Err(bad(format!("`{section}` must be a section ([{section}])")))
                }
                (None, _) => {
                    return Err(bad(format!(
                        "unknown criterion `{section}` (known: preset, {})",
                        base.keys().cloned().collect::<Vec<_>>().join(", ")
                    )))
                }
            }
        }
        let criteria: Criteria = base
            .try_into()
            .map_err(|e: toml::de::Error| bad(gait_core::echo::clip_lines(&e.to_string())))?;
        criteria.validated()
    }

    /// Checks the settings make sense (a threshold is a number, an include list is not
    /// empty).
    pub fn validated(self) -> Result<Criteria> {
        let bad = |reason: &str| Error::Criteria {
            path: None,
            reason: reason.to_owned(),
        };
        if !self.pf_at_initial_contact.min_deg.is_finite() {
            return Err(bad("pf_at_initial_contact.min_deg must be a number (deg)"));
        }
        if !(-90.0..=90.0).contains(&self.pf_at_initial_contact.min_deg) {
            return Err(bad(
                "pf_at_initial_contact.min_deg must lie within -90..90 deg",
            ));
        }
        for (name, m) in [
            ("botox", self.botox.months),
            ("casting", self.casting.months),
        ] {
            if m > 1200 {
                return Err(bad(&format!(
                    "{name}.months must be at most 1200 (100 years)"
                )));
            }
        }
        if self.diagnosis.enabled && self.diagnosis.include.iter().all(|d| d.trim().is_empty()) {
            return Err(bad("diagnosis.include must name at least one diagnosis"));
        }
        Ok(self)
    }

    /// Whether `criterion` is on.
    pub fn enabled(&self, criterion: Criterion) -> bool {
        match criterion {
            Criterion::Diagnosis => self.diagnosis.enabled,
            Criterion::Involved => self.involved.enabled,
            Criterion::FullGaitAnalysis => self.full_gait_analysis.enabled,
            Criterion::PfAtInitialContact => self.pf_at_initial_contact.enabled,
            Criterion::MgTerminalSwing => self.mg_terminal_swing.enabled,
            Criterion::Botox => self.botox.enabled,
            Criterion::Casting => self.casting.enabled,
            Criterion::PreviousSurgery => self.previous_surgery.enabled,
        }
    }

    /// The criterion's name in every output; the month counts follow the setting.
    pub fn name(&self, criterion: Criterion) -> String {
        match criterion {
            Criterion::Diagnosis => "diagnosis".into(),
            Criterion::Involved => "involved".into(),
            Criterion::FullGaitAnalysis => "full_gait_analysis".into(),
            Criterion::PfAtInitialContact => "pf_at_initial_contact".into(),
            Criterion::MgTerminalSwing => "mg_terminal_swing".into(),
            Criterion::Botox => format!("botox_{}_months", self.botox.months),
            Criterion::Casting => format!("casting_{}_months", self.casting.months),
            Criterion::PreviousSurgery => "previous_surgery".into(),
        }
    }

    /// The criteria in force, in order.
    pub fn active(&self) -> Vec<Criterion> {
        Criterion::ALL
            .into_iter()
            .filter(|c| self.enabled(*c))
            .collect()
    }

    /// `Some(detail)` if the leg fails `criterion`.
    pub(super) fn check(
        &self,
        criterion: Criterion,
        leg: &LegRecord,
        kinematics: &Kinematics,
        legs_path: &Path,
    ) -> Result<Option<String>> {
        let missing = |column: &str| Ok(Some(format!("{column} is empty for this leg")));
        Ok(match criterion {
            Criterion::Diagnosis => match &leg.diagnosis {
                None => return missing("diagnosis"),
                Some(d) if self.includes_diagnosis(d) => None,
                Some(d) => Some(format!(
                    "diagnosis `{d}` is not {}",
                    self.diagnosis.include.join(" or ")
                )),
            },
            Criterion::Involved => match leg.involved {
                None => return missing("involved"),
                Some(true) => None,
                Some(false) => Some("leg not involved".into()),
            },
            Criterion::FullGaitAnalysis => match leg.full_gait_analysis {
                None => return missing("full_gait_analysis"),
                Some(true) => None,
                Some(false) => Some("no full gait analysis".into()),
            },
            Criterion::PfAtInitialContact => {
                let curves = kinematics.get(&leg.key).ok_or_else(|| {
                    no_kinematics(legs_path, leg, "pf_at_initial_contact needs its kinematics")
                })?;
                let pf = -curves.column(Column::AnkleDorsiflexion)[0];
                let min = self.pf_at_initial_contact.min_deg;
                (pf + THRESHOLD_EPS_DEG < min)
                    .then(|| format!("plantarflexion at initial contact {pf:.2} deg < {min} deg"))
            }
            Criterion::MgTerminalSwing => match leg.mg_terminal_swing {
                None => return missing("mg_terminal_swing"),
                Some(true) => None,
                Some(false) => {
                    Some("no abnormal medial gastrocnemius activity in terminal swing".into())
                }
            },
            Criterion::Botox => within(leg.last_botox_date, leg.key.visit_date, self.botox.months)
                .then(|| {
                    format!(
                        "botulinum toxin on {} is within {} months before the visit on {}",
                        leg.last_botox_date.expect("within implies a date"),
                        self.botox.months,
                        leg.key.visit_date
                    )
                }),
            Criterion::Casting => within(
                leg.last_casting_date,
                leg.key.visit_date,
                self.casting.months,
            )
            .then(|| {
                format!(
                    "casting on {} is within {} months before the visit on {}",
                    leg.last_casting_date.expect("within implies a date"),
                    self.casting.months,
                    leg.key.visit_date
                )
            }),
            Criterion::PreviousSurgery => match leg.previous_surgery {
                None => return missing("previous_surgery"),
                Some(false) => None,
                Some(true) => Some("previous surgery".into()),
            },
        })
    }

    fn includes_diagnosis(&self, d: &str) -> bool {
        self.diagnosis
            .include
            .iter()
            .any(|i| i.trim().eq_ignore_ascii_case(d.trim()))
    }
}

/// "Within N months before the visit": after the visit date minus N calendar months
/// (day clamped to the month's end) and not after the visit date.
pub fn within(treatment: Option<NaiveDate>, visit: NaiveDate, months: u32) -> bool {
    let Some(t) = treatment else { return false };
    let start = visit
        .checked_sub_months(Months::new(months))
        .unwrap_or(NaiveDate::MIN);
    t > start && t <= visit
}

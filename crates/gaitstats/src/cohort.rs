//! The study's inclusion and exclusion criteria, applied in order with an audit trail
//! (legs in, removed per criterion, left per group, the removed legs with reasons).
//!
//! Defaults are the paper's (Brunner et al. 2008); each criterion can be switched off
//! or adjusted in a TOML file ([`Criteria::from_toml`]) or field by field.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use chrono::{Months, NaiveDate};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::ingest::kinematics::Kinematics;
use crate::ingest::legs::{LegRecord, LegsTable};
use crate::leg::LegKey;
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
    pub enabled: bool,
    /// Calendar months before the visit (the day clamped to the month's end).
    pub months: u32,
}

/// Every criterion, in the order they run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    pub diagnosis: DiagnosisCriterion,
    pub involved: Switch,
    pub full_gait_analysis: Switch,
    pub pf_at_initial_contact: PlantarflexionCriterion,
    pub mg_terminal_swing: Switch,
    /// Default 6 months (the paper's).
    pub botox: MonthsCriterion,
    /// Default 12 months (the paper's).
    pub casting: MonthsCriterion,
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
    Diagnosis,
    Involved,
    FullGaitAnalysis,
    PfAtInitialContact,
    MgTerminalSwing,
    Botox,
    Casting,
    PreviousSurgery,
}

impl Criterion {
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
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| Error::Criteria {
            path: Some(path.to_path_buf()),
            reason: e.to_string(),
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
            .map_err(|e: toml::de::Error| bad(e.to_string()))?;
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
    fn check(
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

fn no_kinematics(legs_path: &Path, leg: &LegRecord, why: &str) -> Error {
    Error::Input {
        path: legs_path.to_path_buf(),
        row: Some(leg.row),
        column: Some("patient_id".into()),
        value: Some(leg.key.to_string()),
        reason: format!("this leg has no kinematics ({why})"),
    }
}

/// The group of an included leg, or why it is in none.
fn group_of(groups: &Groups, leg: &LegRecord) -> std::result::Result<String, String> {
    match groups {
        Groups::ByDiagnosis => Ok(leg
            .diagnosis
            .clone()
            .unwrap_or_else(|| "unspecified".into())),
        Groups::Defined(defs) => {
            let matches = |g: &GroupDef| {
                leg.cell(&g.column).is_some_and(|v| {
                    g.values
                        .iter()
                        .any(|w| w.trim().eq_ignore_ascii_case(v.trim()))
                })
            };
            let Some(g) = defs.iter().find(|g| matches(g)) else {
                let described: Vec<String> = defs
                    .iter()
                    .map(|g| format!("{} ({} = {})", g.name, g.column, g.values.join("/")))
                    .collect();
                let column = &defs[0].column;
                return Err(format!(
                    "{column} `{}` puts the leg in no group of the study ({})",
                    leg.cell(column).unwrap_or(""),
                    described.join(", ")
                ));
            };
            if g.involved_only && leg.involved != Some(true) {
                return Err(match leg.involved {
                    None => format!(
                        "involved is empty for this leg (group `{}` counts involved legs only)",
                        g.name
                    ),
                    _ => format!(
                        "leg not involved (group `{}` counts involved legs only)",
                        g.name
                    ),
                });
            }
            Ok(g.name.clone())
        }
    }
}

/// One step of the flow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    pub criterion: String,
    pub removed_legs: usize,
    pub legs_left: usize,
}

/// Patients and legs left in a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct GroupCount {
    pub patients: usize,
    pub legs: usize,
}

/// A removed leg and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Removed {
    pub patient_id: String,
    pub side: crate::leg::Side,
    pub visit_date: NaiveDate,
    /// The leg's condition (only when the tables have a `condition` column).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    /// `criterion_name: detail`.
    pub reason: String,
    /// The criterion's name alone.
    pub criterion: String,
    /// The leg's row in the legs table (spreadsheet numbering).
    pub row: usize,
}

/// The flow: the `cohort` object of the output contract.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CohortReport {
    pub legs_in: usize,
    pub patients_in: usize,
    pub steps: Vec<Step>,
    pub groups: BTreeMap<String, GroupCount>,
    pub removed: Vec<Removed>,
}

/// An included leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Included {
    pub key: LegKey,
    /// The diagnosis group (lower case; `unspecified` when empty and the diagnosis
    /// criterion is off).
    pub group: String,
    /// Index into the legs table.
    pub record: usize,
}

/// One group of a study: the legs whose legs-table `column` holds one of `values`
/// (case-insensitive, trimmed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupDef {
    /// The group's name in every table, legend and verdict.
    pub name: String,
    /// A legs-table column (default `diagnosis`).
    #[serde(default = "diagnosis_column")]
    pub column: String,
    /// The values of `column` that put a leg in this group.
    pub values: Vec<String>,
    /// Count only involved legs (`involved = true`) in this group.
    #[serde(default)]
    pub involved_only: bool,
}

fn diagnosis_column() -> String {
    "diagnosis".into()
}

/// How included legs are put into groups.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum Groups {
    /// Each diagnosis (lower case) is its own group — the paper's hemiplegia and
    /// diplegia once the diagnosis criterion has run (the default).
    #[default]
    ByDiagnosis,
    /// The study's groups, in order; a leg goes to the first group it matches, and a
    /// leg in no group is removed at the flow's `group` step with the reason.
    Defined(Vec<GroupDef>),
}

impl Groups {
    /// Checks names are unique and non-empty and every group lists a value.
    pub fn validated(self) -> Result<Groups> {
        let bad = |reason: String| Error::Criteria { path: None, reason };
        if let Groups::Defined(defs) = &self {
            if defs.is_empty() {
                return Err(bad("a study needs at least one group".into()));
            }
            for (i, g) in defs.iter().enumerate() {
                if g.name.trim().is_empty() {
                    return Err(bad(format!("group #{} has an empty name", i + 1)));
                }
                if defs[..i].iter().any(|h| h.name == g.name) {
                    return Err(bad(format!("group `{}` is defined twice", g.name)));
                }
                if g.values.iter().all(|v| v.trim().is_empty()) {
                    return Err(bad(format!(
                        "group `{}` lists no value of `{}`",
                        g.name, g.column
                    )));
                }
            }
        }
        Ok(self)
    }

    /// The group names a study declares (empty for [`Groups::ByDiagnosis`]).
    pub fn names(&self) -> Vec<String> {
        match self {
            Groups::ByDiagnosis => Vec::new(),
            Groups::Defined(defs) => defs.iter().map(|g| g.name.clone()).collect(),
        }
    }
}

/// The flow step of [`Groups::Defined`]: legs in no group, or not involved in an
/// involved-only group.
pub const GROUP_STEP: &str = "group";

/// The cohort: which legs are in, and the audit trail.
#[derive(Debug, Clone)]
pub struct Cohort {
    report: CohortReport,
    included: Vec<Included>,
}

impl Cohort {
    /// Applies `criteria` in order. Every leg of the kinematics must be in the legs
    /// table; a leg that reaches a criterion needing kinematics (or is included) must
    /// have them. Either failure is an [`Error::Input`] naming file and row.
    pub fn apply(legs: &LegsTable, kinematics: &Kinematics, criteria: &Criteria) -> Result<Cohort> {
        Cohort::apply_with(legs, kinematics, criteria, &Groups::ByDiagnosis)
    }

    /// [`Cohort::apply`] with the study's `groups`. The criteria are validated first
    /// (a NaN threshold is an error); a `condition` column in one table and not the
    /// other is an error naming the file without it.
    pub fn apply_with(
        legs: &LegsTable,
        kinematics: &Kinematics,
        criteria: &Criteria,
        groups: &Groups,
    ) -> Result<Cohort> {
        let criteria = &criteria.clone().validated()?;
        let groups = &groups.clone().validated()?;
        let legs_condition = legs.has_column(crate::leg::CONDITION_COLUMN);
        if legs_condition != kinematics.has_condition() && !kinematics.is_empty() {
            let (path, other) = if legs_condition {
                (
                    kinematics.files().first().cloned().unwrap_or_default(),
                    legs.path().display().to_string(),
                )
            } else {
                (
                    legs.path().to_path_buf(),
                    kinematics
                        .files()
                        .first()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default(),
                )
            };
            return Err(Error::Input {
                path,
                row: Some(1),
                column: Some(crate::leg::CONDITION_COLUMN.into()),
                value: None,
                reason: format!(
                    "this file has no `condition` column but {other} has one: a condition joins the leg key (patient_id, side, visit_date, condition), so both tables need it, or neither"
                ),
            });
        }
        if let Groups::Defined(defs) = groups {
            for g in defs {
                if !legs.has_column(&g.column) {
                    return Err(Error::Input {
                        path: legs.path().to_path_buf(),
                        row: Some(1),
                        column: Some(g.column.clone()),
                        value: None,
                        reason: format!(
                            "group `{}` is defined on this column, which the legs table lacks",
                            g.name
                        ),
                    });
                }
            }
        }
        let by_key: HashMap<&LegKey, &LegRecord> =
            legs.legs().iter().map(|l| (&l.key, l)).collect();
        if let Some(orphan) = kinematics.legs().find(|c| !by_key.contains_key(c.key())) {
            let src = orphan.source();
            return Err(Error::Input {
                path: src.path.clone(),
                row: Some(src.row),
                column: Some("patient_id".into()),
                value: Some(orphan.key().to_string()),
                reason: format!(
                    "this leg (patient_id, side, visit_date) is not in the legs table {}",
                    legs.path().display()
                ),
            });
        }
        let active = criteria.active();
        for c in &active {
            if let Some(column) = c.column() {
                if !legs.has_column(column) {
                    return Err(Error::Input {
                        path: legs.path().to_path_buf(),
                        row: Some(1),
                        column: Some(column.into()),
                        value: None,
                        reason: format!(
                            "the column is missing but criterion `{}` needs it (switch the criterion off to run without it)",
                            criteria.name(*c)
                        ),
                    });
                }
            }
        }

        let mut removed_by: Vec<usize> = vec![0; active.len()];
        let mut removed_by_group = 0usize;
        let mut removed = Vec::new();
        let mut included = Vec::new();
        for (index, leg) in legs.legs().iter().enumerate() {
            let mut failed = None;
            for (i, c) in active.iter().enumerate() {
                if let Some(detail) = criteria.check(*c, leg, kinematics, legs.path())? {
                    failed = Some((i, detail));
                    break;
                }
            }
            match failed {
                Some((i, detail)) => {
                    removed_by[i] += 1;
                    let name = criteria.name(active[i]);
                    removed.push(Removed {
                        patient_id: leg.key.patient_id.clone(),
                        side: leg.key.side,
                        visit_date: leg.key.visit_date,
                        condition: leg.key.condition.clone(),
                        reason: format!("{name}: {detail}"),
                        criterion: name,
                        row: leg.row,
                    });
                }
                None => {
                    let group = match group_of(groups, leg) {
                        Ok(g) => g,
                        Err(detail) => {
                            removed_by_group += 1;
                            removed.push(Removed {
                                patient_id: leg.key.patient_id.clone(),
                                side: leg.key.side,
                                visit_date: leg.key.visit_date,
                                condition: leg.key.condition.clone(),
                                reason: format!("{GROUP_STEP}: {detail}"),
                                criterion: GROUP_STEP.into(),
                                row: leg.row,
                            });
                            continue;
                        }
                    };
                    if kinematics.get(&leg.key).is_none() {
                        return Err(no_kinematics(
                            legs.path(),
                            leg,
                            "an included leg needs its kinematics",
                        ));
                    }
                    included.push(Included {
                        key: leg.key.clone(),
                        group,
                        record: index,
                    });
                }
            }
        }

        let legs_in = legs.legs().len();
        let patients_in = legs
            .legs()
            .iter()
            .map(|l| &l.key.patient_id)
            .collect::<BTreeSet<_>>()
            .len();
        let mut left = legs_in;
        let mut steps: Vec<Step> = active
            .iter()
            .zip(&removed_by)
            .map(|(c, &n)| {
                left -= n;
                Step {
                    criterion: criteria.name(*c),
                    removed_legs: n,
                    legs_left: left,
                }
            })
            .collect();
        if removed_by_group > 0 {
            steps.push(Step {
                criterion: GROUP_STEP.into(),
                removed_legs: removed_by_group,
                legs_left: left - removed_by_group,
            });
        }
        let group_names = groups.names();
        let mut groups: BTreeMap<String, GroupCount> = BTreeMap::new();
        if group_names.is_empty() {
            if criteria.diagnosis.enabled {
                for d in &criteria.diagnosis.include {
                    groups.entry(d.trim().to_lowercase()).or_default();
                }
            }
        } else {
            for g in &group_names {
                groups.entry(g.clone()).or_default();
            }
        }
        let mut patients: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
        for inc in &included {
            groups.entry(inc.group.clone()).or_default().legs += 1;
            patients
                .entry(&inc.group)
                .or_default()
                .insert(&inc.key.patient_id);
        }
        for (g, p) in patients {
            groups.get_mut(g).expect("group inserted above").patients = p.len();
        }
        Ok(Cohort {
            report: CohortReport {
                legs_in,
                patients_in,
                steps,
                groups,
                removed,
            },
            included,
        })
    }

    /// The flow and the removed legs (the output contract's `cohort`).
    pub fn report(&self) -> &CohortReport {
        &self.report
    }

    /// The included legs, in legs-table order.
    pub fn included(&self) -> &[Included] {
        &self.included
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(s: &str) -> NaiveDate {
        crate::leg::parse_date(s).unwrap()
    }

    #[test]
    fn exactly_six_months_before_stays_in_one_day_later_is_out() {
        let visit = d("2005-06-15");
        assert!(!within(Some(d("2004-12-15")), visit, 6));
        assert!(within(Some(d("2004-12-16")), visit, 6));
    }

    #[test]
    fn month_end_is_clamped() {
        // 2005-08-31 minus 6 calendar months is 2005-02-28 (February has 28 days).
        let visit = d("2005-08-31");
        assert!(!within(Some(d("2005-02-28")), visit, 6));
        assert!(within(Some(d("2005-03-01")), visit, 6));
    }

    #[test]
    fn treatment_after_the_visit_does_not_exclude() {
        let visit = d("2005-08-31");
        assert!(!within(Some(d("2005-09-01")), visit, 6));
        assert!(
            within(Some(visit), visit, 6),
            "on the visit day counts as before"
        );
        assert!(!within(None, visit, 6));
    }

    #[test]
    fn criterion_names_follow_the_setting() {
        let mut c = Criteria::default();
        assert_eq!(c.name(Criterion::Botox), "botox_6_months");
        assert_eq!(c.name(Criterion::Casting), "casting_12_months");
        c.botox.months = 3;
        assert_eq!(c.name(Criterion::Botox), "botox_3_months");
    }

    #[test]
    fn toml_overrides_keep_other_defaults() {
        let c: Criteria = toml::from_str(
            "[pf_at_initial_contact]\nmin_deg = 8.0\n[mg_terminal_swing]\nenabled = false\n[botox]\nmonths = 3\n",
        )
        .unwrap();
        assert_eq!(c.pf_at_initial_contact.min_deg, 8.0);
        assert!(c.pf_at_initial_contact.enabled);
        assert!(!c.mg_terminal_swing.enabled);
        assert_eq!(c.botox.months, 3);
        assert_eq!(c.casting.months, 12);
        assert!(toml::from_str::<Criteria>("[botx]\nenabled = false\n").is_err());
    }
}

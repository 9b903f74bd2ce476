//! The study's inclusion and exclusion criteria, applied in order with an audit trail
//! (legs in, removed per criterion, left per group, the removed legs with reasons).
//!
//! Defaults are the paper's (Brunner et al. 2008); each criterion can be switched off
//! or adjusted in a TOML file ([`Criteria::from_toml`]) or field by field.

mod criteria;
mod groups;
mod report;

pub use criteria::{
    within, Criteria, Criterion, DiagnosisCriterion, MonthsCriterion, PlantarflexionCriterion,
    Preset, Switch, THRESHOLD_EPS_DEG,
};
pub use groups::{GroupDef, Groups, GROUP_STEP};
pub use report::{CohortReport, GroupCount, Included, Removed, Step};

use groups::group_of;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use crate::error::{Error, Result};
use crate::ingest::kinematics::Kinematics;
use crate::ingest::legs::{LegRecord, LegsTable};
use crate::leg::LegKey;

pub(super) fn no_kinematics(legs_path: &Path, leg: &LegRecord, why: &str) -> Error {
    Error::Input {
        path: legs_path.to_path_buf(),
        row: Some(leg.row),
        column: Some("patient_id".into()),
        value: Some(leg.key.to_string()),
        reason: format!("this leg has no kinematics ({why})"),
    }
}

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
    use chrono::NaiveDate;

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

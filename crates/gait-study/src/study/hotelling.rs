//! A `design = "hotelling"` comparison of the study file: several variables'
//! curves tested together by one SPM{T²} per group, pair of groups or pairing.
//!
//! - `groups = [a, b]`: two-sample (`hotelling2`), one design per condition;
//! - `groups = [g]` (or a study with one group): one-sample against 0
//!   (`hotelling1`), one design per condition;
//! - `by = "condition"` with `a` and `b` (or `by = "visit"`): paired
//!   (`hotelling_paired`, differences a − b), one design per group named (default:
//!   every group of the study); by visit, one per condition.

use gaitstats::analysis::{self, HotellingGroups, HotellingSpec, Pairing};

use super::{comparison_conditions, ComparisonFile};
use crate::error::{Result, StudyError};
use crate::limits::groups_once;

/// The Hotelling designs of one `design = "hotelling"` comparison.
pub(super) fn hotelling_specs(
    c: &ComparisonFile,
    group_names: &[String],
    conditions: &[String],
    known_group: &dyn Fn(&str, &str) -> Result<String>,
    known_condition: &dyn Fn(&str, &str) -> Result<String>,
    key: &str,
) -> Result<Vec<HotellingSpec>> {
    if !c.parameters.is_empty()
        || c.tests.is_some()
        || c.factors.is_some()
        || c.ci.is_some()
        || c.balance.is_some()
    {
        return Err(StudyError::study(format!(
            "{key}: a Hotelling design over the cycle takes `variables`, `groups`, `conditions`, and `by` with `a`/`b` when paired (not parameters, tests, factors, ci or balance)"
        )));
    }
    let variables = match &c.variables {
        None => {
            return Err(StudyError::study(format!(
                "{key}: a Hotelling design needs `variables`: the two or more curves tested together (e.g. [\"hip_internal_rotation\", \"pelvic_retraction\"])"
            )))
        }
        Some(v) => v
            .iter()
            .map(|x| {
                analysis::curve_parameter(x.trim())
                    .map_err(|e| StudyError::study(format!("{key}: variables: {e}")))
            })
            .collect::<Result<Vec<_>>>()?,
    };
    if variables.len() < 2 {
        return Err(StudyError::study(format!(
            "{key}: a Hotelling design tests two or more variables together, got {} (one variable: use an unpaired or paired comparison)",
            variables.len()
        )));
    }
    if let Some(v) = variables
        .iter()
        .enumerate()
        .find(|(i, v)| variables[..*i].contains(v))
    {
        return Err(StudyError::study(format!(
            "{key}: variables names {} twice",
            v.1.name()
        )));
    }
    let groups = match &c.groups {
        Some(g) => g
            .iter()
            .map(|g| known_group(g, key))
            .collect::<Result<Vec<_>>>()?,
        None => group_names.to_vec(),
    };
    groups_once(key, &groups)?;
    let pairing = match (c.by.as_deref(), &c.a, &c.b) {
        (None, None, None) => None,
        (Some("condition"), Some(a), Some(b)) => {
            if a == b {
                return Err(StudyError::study(format!(
                    "{key}: a and b are the same condition `{a}`"
                )));
            }
            if c.conditions.is_some() {
                return Err(StudyError::study(format!(
                    "{key}: a design paired by condition names its conditions in `a` and `b`, not in `conditions`"
                )));
            }
            Some(Pairing::Conditions {
                a: known_condition(a, key)?,
                b: known_condition(b, key)?,
            })
        }
        (Some("condition"), _, _) => {
            return Err(StudyError::study(format!(
                "{key}: paired by condition needs `a` and `b` (the two conditions; differences a − b)"
            )))
        }
        (Some("visit"), None, None) => Some(Pairing::Visits),
        (Some("visit"), _, _) => {
            return Err(StudyError::study(format!(
                "{key}: paired by visit pairs the first and the last visit; it takes no `a` or `b`"
            )))
        }
        (None, _, _) => {
            return Err(StudyError::study(format!(
                "{key}: `a` and `b` need by = \"condition\" (the paired Hotelling design)"
            )))
        }
        (Some(other), _, _) => {
            return Err(StudyError::study(format!(
                "{key}: a paired Hotelling design needs by = \"condition\" or \"visit\" (got `{other}`)"
            )))
        }
    };
    let mut out = Vec::new();
    match pairing {
        Some(pairing) => {
            let conds = match pairing {
                Pairing::Conditions { .. } => vec![None],
                _ => comparison_conditions(c, conditions, known_condition, key)?,
            };
            for condition in conds {
                for g in &groups {
                    out.push(HotellingSpec {
                        groups: HotellingGroups::Paired {
                            group: g.clone(),
                            pairing: pairing.clone(),
                        },
                        condition: condition.clone(),
                        variables: variables.clone(),
                    });
                }
            }
        }
        None => {
            let compared = match groups.as_slice() {
                [g] => HotellingGroups::One { group: g.clone() },
                [a, b] => HotellingGroups::Two {
                    a: a.clone(),
                    b: b.clone(),
                },
                _ => {
                    return Err(StudyError::study(format!(
                        "{key}: an unpaired Hotelling design compares one group (against 0) or two groups (a against b), got {}: name them in `groups`",
                        groups.len()
                    )))
                }
            };
            for condition in comparison_conditions(c, conditions, known_condition, key)? {
                out.push(HotellingSpec {
                    groups: compared.clone(),
                    condition,
                    variables: variables.clone(),
                });
            }
        }
    }
    Ok(out)
}

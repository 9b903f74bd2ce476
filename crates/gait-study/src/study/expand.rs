//! The helpers of a study file's expansion: the unit and p-value settings, a
//! parameter named at a window, windows named inline, a comparison's conditions, and
//! the ANOVA designs of a comparison.

use super::*;

pub(super) fn parse_unit(s: &str) -> Result<Unit> {
    s.parse()
        .map_err(|_| StudyError::study(format!("analysis.unit `{s}`: expected leg or patient")))
}

pub(super) fn p_value(
    kind: SpearmanP,
    permutations: Option<u64>,
    seed: Option<u64>,
) -> Result<PValue> {
    let perm = || {
        Permutation::new(
            permutations.unwrap_or(Permutation::DEFAULT_PERMUTATIONS),
            seed.unwrap_or(Permutation::DEFAULT_SEED),
        )
        .map_err(|e| StudyError::study(format!("analysis.permutations: {e}")))
    };
    Ok(match kind {
        SpearmanP::T => PValue::TApprox,
        SpearmanP::Auto => PValue::Auto,
        SpearmanP::Exact => PValue::Exact(perm()?),
    })
}

/// `PARAM@WINDOW` with both known, or the bare name of a leg-level parameter (`gps`,
/// `gvs_knee_flexion`, `cadence`; no window).
pub(super) fn param_at(
    spec: &str,
    windows: &mut Vec<Window>,
    key: &str,
) -> Result<(Parameter, Option<String>)> {
    measure::resolve_spec(spec, windows).map_err(|e| {
        StudyError::study(format!(
            "{key}: `{spec}`: {e}{}",
            if e.contains("no window named") {
                "; add one under [[windows]]"
            } else {
                ""
            }
        ))
    })
}

pub(super) fn window_name(w: &str, windows: &mut Vec<Window>, key: &str) -> Result<String> {
    measure::resolve_window(w, windows).map_err(|e| {
        StudyError::study(format!(
            "{key}: {e}{}",
            if e.contains("no window named") {
                "; add one under [[windows]]"
            } else {
                ""
            }
        ))
    })
}

/// The conditions a comparison is asked in: its `conditions`, else every condition of
/// the study (none: one comparison over every leg). Legs of different conditions never
/// enter one test.
pub(super) fn comparison_conditions(
    c: &ComparisonFile,
    conditions: &[String],
    known_condition: &dyn Fn(&str, &str) -> Result<String>,
    key: &str,
) -> Result<Vec<Option<String>>> {
    match &c.conditions {
        Some(list) if list.is_empty() => {
            Err(StudyError::study(format!("{key}: conditions is empty")))
        }
        Some(list) => list
            .iter()
            .map(|x| known_condition(x, key).map(Some))
            .collect(),
        None if conditions.is_empty() => Ok(vec![None]),
        None => Ok(conditions.iter().cloned().map(Some).collect()),
    }
}

/// ` in condition afo`, or nothing.
pub(super) fn in_condition(c: &Option<String>) -> String {
    c.as_deref()
        .map(|c| format!(" in condition {c}"))
        .unwrap_or_default()
}

/// The ANOVA designs of one `design = "anova"` comparison: `factors = ["group"]`
/// (two or more of the study's groups; one design per condition, as unpaired
/// comparisons), `["condition"]` (two or more conditions repeated within each
/// leg of the named groups, pooled), `["group", "condition"]` (two or more
/// groups × two or more conditions repeated within each leg: `anova2onerm`),
/// `["group", "side"]` (two or more groups × the left and right legs, both
/// between legs: `anova2`, one design per condition; `balance` says what unequal
/// cells do) or `["condition", "side"]` (two or more conditions × both legs,
/// repeated within each patient: `anova2rm`, the named groups' legs pooled).
pub(super) fn anova_specs(
    c: &ComparisonFile,
    group_names: &[String],
    conditions: &[String],
    known_group: &dyn Fn(&str, &str) -> Result<String>,
    known_condition: &dyn Fn(&str, &str) -> Result<String>,
    key: &str,
) -> Result<Vec<AnovaSpec>> {
    if !c.parameters.is_empty()
        || c.tests.is_some()
        || c.by.is_some()
        || c.a.is_some()
        || c.b.is_some()
    {
        return Err(StudyError::study(format!(
            "{key}: an ANOVA over the cycle takes `factors`, `groups`, `conditions`, `variables` and `covariates` (not parameters, tests, by, a or b)"
        )));
    }
    let covariates: Vec<analysis::CovariateName> = match &c.covariates {
        None => Vec::new(),
        Some(v) if v.is_empty() => {
            return Err(StudyError::study(format!("{key}: covariates is empty")))
        }
        Some(v) => {
            let list = v
                .iter()
                .map(|x| {
                    x.parse()
                        .map_err(|e: String| StudyError::study(format!("{key}: covariates: {e}")))
                })
                .collect::<Result<Vec<analysis::CovariateName>>>()?;
            if let Some(d) = list
                .iter()
                .enumerate()
                .find(|(i, x)| list[..*i].contains(x))
            {
                return Err(StudyError::study(format!(
                    "{key}: covariates: `{}` is listed twice",
                    d.1
                )));
            }
            list
        }
    };
    let factors = c.factors.as_deref().unwrap_or_default();
    let names: Vec<&str> = factors.iter().map(|f| f.trim()).collect();
    let factors = match names.as_slice() {
        ["group"] => AnovaFactors::Group,
        ["condition"] => AnovaFactors::Condition,
        ["group", "condition"] => AnovaFactors::GroupCondition,
        ["group", "side"] => AnovaFactors::GroupSide,
        ["condition", "side"] => AnovaFactors::ConditionSide,
        ["condition", "group"] => {
            return Err(StudyError::study(format!(
                "{key}: factors = [\"condition\", \"group\"]: write [\"group\", \"condition\"] (the group is factor A, between legs; the condition factor B, repeated within each leg)"
            )))
        }
        ["side", a @ ("group" | "condition")] => {
            return Err(StudyError::study(format!(
                "{key}: factors = [\"side\", \"{a}\"]: write [\"{a}\", \"side\"] (the side, L or R, is factor B)"
            )))
        }
        _ => {
            return Err(StudyError::study(format!(
                "{key}: factors = {factors:?}: expected [\"group\"] (groups compared), [\"condition\"] (conditions repeated within each leg), [\"group\", \"condition\"] (both: conditions repeated), [\"group\", \"side\"] (groups × left and right legs, between legs) or [\"condition\", \"side\"] (conditions × both legs, repeated within each patient)"
            )))
        }
    };
    let balance = match c.balance.as_deref().map(str::trim) {
        None => Balance::Required,
        Some(_) if factors != AnovaFactors::GroupSide => {
            return Err(StudyError::study(format!(
                "{key}: `balance` belongs to factors = [\"group\", \"side\"] (the two-way ANOVA between legs, which needs equal cells); the repeated designs pair each leg or patient with itself"
            )))
        }
        Some("first") => Balance::First,
        Some(other) => {
            return Err(StudyError::study(format!(
                "{key}: balance = `{}`: expected \"first\" (keep the first n legs of each cell, n the smallest cell; the others listed as left out)",
                gait_core::echo::clip(other)
            )))
        }
    };
    if factors.effects().is_some() && !covariates.is_empty() {
        return Err(StudyError::study(format!(
            "{key}: covariates: an ANCOVA is built for the one-way designs (factors = [\"group\"] or [\"condition\"]), not a two-way design"
        )));
    }
    let groups = match &c.groups {
        Some(g) => g
            .iter()
            .map(|g| known_group(g, key))
            .collect::<Result<Vec<_>>>()?,
        None => group_names.to_vec(),
    };
    let variables = match &c.variables {
        None => Vec::new(),
        Some(v) if v.is_empty() => {
            return Err(StudyError::study(format!("{key}: variables is empty")))
        }
        Some(v) => v
            .iter()
            .map(|x| {
                analysis::curve_parameter(x.trim())
                    .map_err(|e| StudyError::study(format!("{key}: variables: {e}")))
            })
            .collect::<Result<Vec<_>>>()?,
    };
    match factors {
        AnovaFactors::Group | AnovaFactors::GroupSide => {
            if groups.len() < 2 {
                return Err(StudyError::study(format!(
                    "{key}: an ANOVA between groups needs two or more groups, got {}",
                    groups.len()
                )));
            }
            let conds = comparison_conditions(c, conditions, known_condition, key)?;
            Ok(conds
                .into_iter()
                .map(|condition| AnovaSpec {
                    factors,
                    groups: groups.clone(),
                    conditions: Vec::new(),
                    condition,
                    variables: variables.clone(),
                    covariates: covariates.clone(),
                    balance,
                })
                .collect())
        }
        _ => {
            if factors == AnovaFactors::GroupCondition && groups.len() < 2 {
                return Err(StudyError::study(format!(
                    "{key}: a two-way ANOVA group × condition needs two or more groups, got {}",
                    groups.len()
                )));
            }
            let conds: Vec<String> = match &c.conditions {
                Some(list) => list
                    .iter()
                    .map(|x| known_condition(x, key))
                    .collect::<Result<_>>()?,
                None => conditions.to_vec(),
            };
            if conds.len() < 2 {
                return Err(StudyError::study(format!(
                    "{key}: a repeated-measures ANOVA (factor condition) needs two or more conditions (the study's `conditions`, or this comparison's), got {}",
                    conds.len()
                )));
            }
            Ok(vec![AnovaSpec {
                factors,
                groups,
                conditions: conds,
                condition: None,
                variables,
                covariates,
                balance,
            }])
        }
    }
}

//! A study file's contents checked and expanded into a [`Study`]: windows, groups,
//! correlations, comparisons and ANOVAs, each error naming its entry.

use super::*;

/// `@stance`, or nothing.
fn at_window(w: &Option<String>) -> String {
    w.as_deref().map(|w| format!("@{w}")).unwrap_or_default()
}

pub(super) fn build(file: StudyFile, path: Option<&Path>) -> Result<Study> {
    use crate::limits::{check_length, MAX_DESCRIPTION_CHARS, MAX_NAME_CHARS};
    check_length("the study's name", &file.name, MAX_NAME_CHARS)?;
    if let Some(d) = &file.description {
        check_length("the description", d, MAX_DESCRIPTION_CHARS)?;
    }
    for g in &file.groups {
        check_length("the group name", &g.name, MAX_NAME_CHARS)?;
    }
    for w in &file.windows {
        check_length("the window name", &w.name, MAX_NAME_CHARS)?;
    }
    for c in &file.conditions {
        check_length("the condition name", c, MAX_NAME_CHARS)?;
    }
    let base = path.and_then(Path::parent).unwrap_or(Path::new(""));
    let data = file.data.map(|d| StudyData {
        legs: base.join(&d.legs),
        kinematics: d
            .kinematics
            .list()
            .iter()
            .map(|k| base.join(k).to_string_lossy().into_owned())
            .collect(),
        spatiotemporal: d.spatiotemporal.as_ref().map(|s| base.join(s)),
    });
    if file.groups.is_empty() {
        return Err(StudyError::study(
            "a study file defines its groups ([[groups]] name, column, values)",
        ));
    }
    Groups::Defined(file.groups.clone())
        .validated()
        .map_err(|e| StudyError::study(e.to_string()))?;
    let groups = file.groups;
    let group_names: Vec<String> = groups.iter().map(|g| g.name.clone()).collect();
    let (preset, criteria) = match file.criteria {
        None => (Preset::Brunner2008, Criteria::default()),
        Some(table) => {
            let preset = match table.get("preset") {
                Some(v) => v.clone().try_into::<Preset>().map_err(|_| {
                    StudyError::study("criteria.preset must be \"brunner2008\" or \"none\"")
                })?,
                None => Preset::Brunner2008,
            };
            let criteria = Criteria::from_table(table)
                .map_err(|e| StudyError::study(format!("[criteria] {e}")))?;
            (preset, criteria)
        }
    };
    for (i, c) in file.conditions.iter().enumerate() {
        if c.trim().is_empty() || file.conditions[..i].contains(c) {
            return Err(StudyError::study(format!(
                "conditions: `{c}` is empty or listed twice"
            )));
        }
    }
    let conditions = file.conditions;

    let a = &file.analysis;
    let unit = a
        .unit
        .as_deref()
        .map(parse_unit)
        .transpose()?
        .unwrap_or(Unit::Leg);
    let variance = match a.t_test.as_deref() {
        None | Some("student") => Variance::Pooled,
        Some("welch") => Variance::Welch,
        Some(other) => {
            return Err(StudyError::study(format!(
                "analysis.t_test `{other}`: expected student or welch"
            )))
        }
    };
    let spearman_p = a.spearman_p.unwrap_or_default();
    let p_value = p_value(spearman_p, a.permutations, a.seed)?;
    let adjust: Adjust = match &a.adjust {
        None => Adjust::None,
        Some(s) => s.parse().map_err(|e: gaitstats::stats::ParseAdjustError| {
            StudyError::study(format!("analysis.adjust: {e}"))
        })?,
    };

    let mut windows = AnalysisConfig::study_windows();
    for w in &file.windows {
        let bound = |b: &BoundFile| {
            b.bound()
                .map_err(|e| StudyError::study(format!("[[windows]] `{}`: {e}", w.name)))
        };
        let win = Window::bounded(&w.name, bound(&w.start)?, bound(&w.end)?)
            .map_err(|e| StudyError::study(format!("[[windows]] {e}")))?;
        if windows.iter().any(|x| x.name() == win.name()) {
            return Err(StudyError::study(format!(
                "[[windows]] `{}` exists already (built in: stance, midstance, initial_contact, loading_response, {CYCLE_0_25})",
                w.name
            )));
        }
        windows.push(win);
    }

    let known_group = |g: &str, key: &str| -> Result<String> {
        if group_names.iter().any(|n| n == g) {
            Ok(g.to_owned())
        } else {
            Err(StudyError::study(format!(
                "{key}: no group named `{g}` (groups: {})",
                group_names.join(", ")
            )))
        }
    };
    let known_condition = |c: &str, key: &str| -> Result<String> {
        if conditions.iter().any(|n| n == c) {
            Ok(c.to_owned())
        } else if conditions.is_empty() {
            Err(StudyError::study(format!(
                "{key}: condition `{c}`, but the study declares no conditions (add conditions = [..])"
            )))
        } else {
            Err(StudyError::study(format!(
                "{key}: no condition named `{c}` (conditions: {})",
                conditions.join(", ")
            )))
        }
    };

    let mut expansion = Expansion::default();
    let mut correlations = Vec::new();
    for (i, c) in file.correlations.iter().enumerate() {
        let key = format!("correlations[{}]", i + 1);
        let groups = match &c.groups {
            Some(g) => g
                .iter()
                .map(|g| known_group(g, &key))
                .collect::<Result<Vec<_>>>()?,
            None => group_names.clone(),
        };
        let conds: Vec<Option<String>> = match &c.conditions {
            Some(list) => list
                .iter()
                .map(|x| known_condition(x, &key).map(Some))
                .collect::<Result<_>>()?,
            None if conditions.is_empty() => vec![None],
            None => conditions.iter().cloned().map(Some).collect(),
        };
        // A name with `@WINDOW[:MEASURE]` keeps its own window (`knee_flexion@swing:max`).
        let mut params = |list: &OneOrMany| -> Result<Vec<(Parameter, Option<String>)>> {
            list.list()
                .iter()
                .map(|p| {
                    if p.contains('@') {
                        let (p, w) = param_at(p.trim(), &mut windows, &key)?;
                        Ok((p, w))
                    } else {
                        analysis::parameter(p.trim())
                            .map(|p| (p, None))
                            .map_err(|e| StudyError::study(format!("{key}: {e}")))
                    }
                })
                .collect()
        };
        let (xs, ys) = (params(&c.x)?, params(&c.y)?);
        let wins: Vec<String> = c
            .windows
            .as_ref()
            .map(|w| w.list())
            .unwrap_or_default()
            .iter()
            .map(|w| window_name(w.trim(), &mut windows, &key))
            .collect::<Result<_>>()?;
        let method = c.method.unwrap_or_default();
        let ci = correlation_ci(c, method, &key)?;
        let windowed = xs
            .iter()
            .chain(&ys)
            .any(|(p, pin)| !p.is_leg_level() && pin.is_none());
        if wins.is_empty() && windowed {
            return Err(StudyError::study(format!(
                "{key}: `windows` is needed (a windowed parameter is the mean over a window; only leg-level pairs such as gps with cadence take none)"
            )));
        }
        let passes: Vec<Option<String>> = if wins.is_empty() {
            vec![None]
        } else {
            wins.iter().cloned().map(Some).collect()
        };
        groups_once(&key, &groups)?;
        let per_group: usize = xs
            .iter()
            .flat_map(|x| ys.iter().map(move |y| (x, y)))
            .map(|((x, px), (y, py))| {
                if (x.is_leg_level() && y.is_leg_level()) || px.is_some() || py.is_some() {
                    1
                } else {
                    passes.len()
                }
            })
            .sum();
        expansion.reserve(
            &key,
            per_group.saturating_mul(groups.len() * conds.len()),
            &format!(
                "{} x × {} y × {} windows × {} groups × {} conditions",
                xs.len(),
                ys.len(),
                passes.len(),
                groups.len(),
                conds.len()
            ),
        )?;
        for g in &groups {
            for cond in &conds {
                for (k, w) in passes.iter().enumerate() {
                    for (x, px) in &xs {
                        for (y, py) in &ys {
                            // Two leg-level parameters: one correlation, no window;
                            // a parameter with its own window: one, over that window.
                            let leg_level = x.is_leg_level() && y.is_leg_level();
                            let pin = px.as_ref().or(py.as_ref());
                            if (leg_level || pin.is_some()) && k > 0 {
                                continue;
                            }
                            if let (Some(a), Some(b)) = (px, py) {
                                if a != b {
                                    return Err(StudyError::study(format!(
                                        "{key}: x and y of one correlation share one window and measure (got {x}@{a} and {y}@{b})"
                                    )));
                                }
                            }
                            let spec = CorrelationSpec {
                                group: g.clone(),
                                window: if leg_level {
                                    None
                                } else {
                                    pin.cloned().or_else(|| w.clone())
                                },
                                x: *x,
                                y: *y,
                                condition: cond.clone(),
                                method,
                                ci,
                            };
                            let label = format!(
                                "the correlation of {x} with {y}{} in {g}{}",
                                spec.window
                                    .as_deref()
                                    .map(|w| format!(" over {w}"))
                                    .unwrap_or_default(),
                                in_condition(&spec.condition)
                            );
                            expansion.add(&key, &spec, &label)?;
                            correlations.push(spec);
                        }
                    }
                }
            }
        }
    }

    let mut comparisons = Vec::new();
    let mut paired = Vec::new();
    let mut anovas = Vec::new();
    let mut hotellings = Vec::new();
    let mut ci_pairs: Vec<(String, String)> = Vec::new();
    let mut ci_designs: Vec<CurveDesignSpec> = Vec::new();
    for (i, c) in file.comparisons.iter().enumerate() {
        let key = format!("comparisons[{}]", i + 1);
        let design = match c.design {
            FileDesign::Hotelling => {
                hotellings.extend(super::hotelling::hotelling_specs(
                    c,
                    &group_names,
                    &conditions,
                    &known_group,
                    &known_condition,
                    &key,
                )?);
                continue;
            }
            FileDesign::Anova => {
                if c.ci.is_some() {
                    return Err(StudyError::study(format!(
                        "{key}: `ci` is the band of a t comparison's mean difference (unpaired, paired, left_right), not of an ANOVA"
                    )));
                }
                anovas.extend(anova_specs(
                    c,
                    &group_names,
                    &conditions,
                    &known_group,
                    &known_condition,
                    &key,
                )?);
                continue;
            }
            FileDesign::Unpaired => Design::Unpaired,
            FileDesign::Paired => Design::Paired,
            FileDesign::LeftRight => Design::LeftRight,
        };
        if c.factors.is_some() || c.variables.is_some() {
            return Err(StudyError::study(format!(
                "{key}: `factors` and `variables` belong to design = \"anova\" (the curves over the cycle); a scalar comparison names `parameters`"
            )));
        }
        if c.balance.is_some() {
            return Err(StudyError::study(format!(
                "{key}: `balance` belongs to design = \"anova\" with factors = [\"group\", \"side\"] (equal cells of the two-way ANOVA between legs)"
            )));
        }
        if c.covariates.is_some() {
            return Err(StudyError::study(format!(
                "{key}: `covariates` belong to design = \"anova\" (an ANCOVA of the curves over the cycle; two groups or two conditions are the two-sample and paired designs)"
            )));
        }
        if c.parameters.is_empty() {
            return Err(StudyError::study(format!(
                "{key}: `parameters` is missing or empty (PARAMETER@WINDOW, e.g. knee_flexion@stance)"
            )));
        }
        let params: Vec<(Parameter, Option<String>)> = c
            .parameters
            .iter()
            .map(|s| param_at(s, &mut windows, &key))
            .collect::<Result<_>>()?;
        let groups = match &c.groups {
            Some(g) => g
                .iter()
                .map(|g| known_group(g, &key))
                .collect::<Result<Vec<_>>>()?,
            None => group_names.clone(),
        };
        groups_once(&key, &groups)?;
        match design {
            Design::Unpaired => {
                if c.by.is_some() || c.a.is_some() || c.b.is_some() {
                    return Err(StudyError::study(format!(
                        "{key}: `by`, `a` and `b` belong to paired designs; an unpaired comparison names its two groups in `groups`"
                    )));
                }
                let [ga, gb] = groups.as_slice() else {
                    return Err(StudyError::study(format!(
                        "{key}: an unpaired comparison needs exactly two groups (a, b; differences a − b), got {}",
                        groups.len()
                    )));
                };
                let tests: Vec<Option<Test>> = match &c.tests {
                    None => vec![None],
                    Some(t) if t.is_empty() => {
                        return Err(StudyError::study(format!("{key}: tests is empty")))
                    }
                    Some(t) => {
                        if let Some(bad) = t.iter().find(|t| t.is_paired()) {
                            return Err(StudyError::study(format!(
                                "{key}: {} is a paired test; unpaired comparisons use student, welch, mann_whitney or lmm",
                                bad.name()
                            )));
                        }
                        t.iter().copied().map(Some).collect()
                    }
                };
                let conds = comparison_conditions(c, &conditions, &known_condition, &key)?;
                expansion.reserve(
                    &key,
                    conds.len() * params.len() * tests.len(),
                    &format!(
                        "{} parameters × {} tests × {} conditions",
                        params.len(),
                        tests.len(),
                        conds.len()
                    ),
                )?;
                for cond in &conds {
                    for (p, w) in &params {
                        for t in &tests {
                            let spec = ComparisonSpec {
                                parameter: *p,
                                window: w.clone(),
                                group_a: ga.clone(),
                                group_b: gb.clone(),
                                condition: cond.clone(),
                                test: *t,
                            };
                            let label = format!(
                                "{p}{} {ga} against {gb}{}{}",
                                at_window(w),
                                t.map(|t| format!(" by {t}")).unwrap_or_default(),
                                in_condition(cond)
                            );
                            expansion.add(&key, &spec, &label)?;
                            comparisons.push(spec);
                            let pair = (ga.clone(), gb.clone());
                            if c.ci == Some(true) && !ci_pairs.contains(&pair) {
                                ci_pairs.push(pair);
                            }
                        }
                    }
                }
            }
            Design::Paired | Design::LeftRight => {
                let pairing = match (design, c.by.as_deref()) {
                    (Design::LeftRight, None) => Pairing::LeftRight,
                    (Design::LeftRight, Some(_)) => {
                        return Err(StudyError::study(format!(
                        "{key}: left_right pairs the involved and the other leg; it takes no `by`"
                    )))
                    }
                    (_, Some("condition")) => {
                        let (Some(a), Some(b)) = (&c.a, &c.b) else {
                            return Err(StudyError::study(format!(
                                "{key}: paired by condition needs `a` and `b` (the two conditions; differences a − b)"
                            )));
                        };
                        if a == b {
                            return Err(StudyError::study(format!(
                                "{key}: a and b are the same condition `{a}`"
                            )));
                        }
                        Pairing::Conditions {
                            a: known_condition(a, &key)?,
                            b: known_condition(b, &key)?,
                        }
                    }
                    (_, Some("visit")) => Pairing::Visits,
                    (_, other) => {
                        return Err(StudyError::study(format!(
                            "{key}: a paired design needs by = \"condition\" or \"visit\" (got {})",
                            other.map_or("nothing".to_owned(), |o| format!("`{o}`"))
                        )))
                    }
                };
                if c.conditions.is_some() && matches!(pairing, Pairing::Conditions { .. }) {
                    return Err(StudyError::study(format!(
                        "{key}: a design paired by condition names its conditions in `a` and `b`, not in `conditions`"
                    )));
                }
                // Pairs by visit or left–right are formed within one condition at a
                // time (each condition of the study unless `conditions` says).
                let conds = match pairing {
                    Pairing::Conditions { .. } => vec![None],
                    _ => comparison_conditions(c, &conditions, &known_condition, &key)?,
                };
                let tests = c.tests.clone().unwrap_or_else(|| vec![Test::PairedT]);
                if tests.is_empty() {
                    return Err(StudyError::study(format!("{key}: tests is empty")));
                }
                if let Some(bad) = tests.iter().find(|t| !t.is_paired() && !t.is_mixed()) {
                    return Err(StudyError::study(format!(
                        "{key}: {} is an unpaired test; paired designs use paired_t, wilcoxon or lmm",
                        bad.name()
                    )));
                }
                expansion.reserve(
                    &key,
                    conds.len() * groups.len() * params.len() * tests.len(),
                    &format!(
                        "{} parameters × {} tests × {} groups × {} conditions",
                        params.len(),
                        tests.len(),
                        groups.len(),
                        conds.len()
                    ),
                )?;
                for cond in &conds {
                    for g in &groups {
                        for (p, w) in &params {
                            for t in &tests {
                                let spec = PairedSpec {
                                    parameter: *p,
                                    window: w.clone(),
                                    group: g.clone(),
                                    pairing: pairing.clone(),
                                    test: *t,
                                    condition: cond.clone(),
                                };
                                let label = format!(
                                    "the paired {p}{} in {g} by {t}{}",
                                    at_window(w),
                                    in_condition(cond)
                                );
                                expansion.add(&key, &spec, &label)?;
                                if c.ci == Some(true) {
                                    ci_designs.extend(CurveDesignSpec::from_paired(
                                        std::slice::from_ref(&spec),
                                    ));
                                }
                                paired.push(spec);
                            }
                        }
                    }
                }
            }
            _ => return Err(StudyError::study(format!("{key}: unknown design"))),
        }
    }

    let config = AnalysisConfig {
        unit,
        variance,
        p_value,
        adjust,
        windows,
        correlations,
        comparisons,
        paired,
    };
    Ok(Study {
        name: file.name,
        description: file.description,
        path: path.map(Path::to_path_buf),
        data,
        groups: Some(groups),
        preset,
        criteria,
        conditions,
        config,
        spearman_p,
        model: file.model,
        anovas,
        hotellings,
        ci_pairs,
        ci_designs,
        normality: file.analysis.normality.unwrap_or(false),
        gdi_controls: file
            .indices
            .as_ref()
            .and_then(|i| i.gdi_controls.as_ref())
            .map(|p| base.join(p)),
        gdi_basis: file
            .indices
            .as_ref()
            .and_then(|i| i.gdi_basis.as_ref())
            .map(|p| base.join(p)),
    })
}

//! The study's ANOVA designs over the gait cycle: per design and variable, the
//! SPM{F} of a one-way ANOVA between groups (spm1d's `anova1`, equal variances) or
//! of a one-way repeated-measures ANOVA over conditions within each leg
//! (`anova1rm`), inferred as [`CurvesConfig`] says (random field theory, or
//! permutations with `spm-perm`), with the post-hoc pairwise SPM{t} at the Šidák
//! level — one entry of the curves JSON's `designs` list each.
//!
//! **Legs.** Between groups: the included legs of the design's groups (in its
//! condition, when given); with unit patient a patient's legs averaged. Repeated
//! conditions: a leg (patient, side, visit) enters when it has a curve in every
//! condition of the design; a leg missing one is left out with the reason (the
//! repeated-measures model needs each leg once in every condition, as spm1d's
//! balanced design does). A leg whose curve has an empty sample is left out of
//! that variable.

use std::collections::BTreeMap;

use serde::Serialize;

use super::ancova_curves::{
    covariates, infer_ancova, normality_record, split_covariates, CovariateData, CovariateName,
};
use super::curves::{curve_legs, CurveLegRef};
use super::design_curves::{FieldDesign, FieldDesignCurves, PostHoc};
use super::gather::{by_unit, present};
use super::rows::LeftOut;
use super::CurvesConfig;
use crate::cohort::Cohort;
use crate::ingest::kinematics::{Kinematics, GRID_LEN};
use crate::params;
use crate::stats::spm::{
    FieldRecord, FieldStat, Method, SpmAncova, SpmDesign, SpmF, SpmRecord, SpmT, Tails,
};
use crate::stats::{Alpha, Curves, NotComputable, Variance};
use crate::variable::Parameter;
use crate::LegKey;

/// The factors of an ANOVA design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum AnovaFactors {
    /// Between groups (`factors = ["group"]`): one-way ANOVA.
    Group,
    /// Conditions repeated within each leg (`factors = ["condition"]`): one-way
    /// repeated-measures ANOVA.
    Condition,
    /// Groups between legs × conditions repeated within each leg
    /// (`factors = ["group", "condition"]`): two-way ANOVA with one repeated
    /// factor (`anova2onerm`), three entries (group, condition, group×condition).
    GroupCondition,
    /// Groups × side (left, right), both between legs (`factors = ["group",
    /// "side"]`): two-way ANOVA (`anova2`), three entries (group, side,
    /// group×side).
    GroupSide,
    /// Conditions × side, both repeated within each patient (`factors =
    /// ["condition", "side"]`: every patient walked each condition, both legs
    /// measured): two-way repeated-measures ANOVA (`anova2rm`), three entries
    /// (condition, side, condition×side).
    ConditionSide,
}

impl AnovaFactors {
    /// The factor names as the study file and the JSON write them.
    pub fn names(self) -> Vec<String> {
        match self {
            AnovaFactors::Group => vec!["group".into()],
            AnovaFactors::Condition => vec!["condition".into()],
            AnovaFactors::GroupCondition => vec!["group".into(), "condition".into()],
            AnovaFactors::GroupSide => vec!["group".into(), "side".into()],
            AnovaFactors::ConditionSide => vec!["condition".into(), "side".into()],
        }
    }

    /// A two-way design's three effects as the curves JSON's `effect` writes them
    /// (factor A, factor B, `A×B`); `None` for a one-way design.
    pub fn effects(self) -> Option<[&'static str; 3]> {
        match self {
            AnovaFactors::Group | AnovaFactors::Condition => None,
            AnovaFactors::GroupCondition => Some(["group", "condition", "group×condition"]),
            AnovaFactors::GroupSide => Some(["group", "side", "group×side"]),
            AnovaFactors::ConditionSide => Some(["condition", "side", "condition×side"]),
        }
    }
}

/// What a two-way design between legs (`anova2`) does when its cells differ in
/// size: spm1d's `anova2` needs equal cells.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Balance {
    /// Unequal cells make the design not computable, naming each cell's size.
    #[default]
    Required,
    /// Every cell keeps its first n legs in the cohort's order (n: the smallest
    /// cell); the others are listed under `left_out` with the reason
    /// (`balance = "first"`).
    First,
}

/// One ANOVA design of a study, run over the cycle per variable.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AnovaSpec {
    /// The factors.
    pub factors: AnovaFactors,
    /// Between groups (and group × condition): the groups compared (two or more).
    /// Repeated conditions: the groups whose legs enter (pooled).
    pub groups: Vec<String>,
    /// Repeated conditions (and group × condition): the conditions (two or more).
    /// Between groups: empty.
    pub conditions: Vec<String>,
    /// Between groups: only legs in this condition (`None`: every leg).
    pub condition: Option<String>,
    /// The curves tested (empty: the comparison's variables).
    pub variables: Vec<Parameter>,
    /// Per-leg covariates of an ANCOVA (`ancova_curves.rs`); empty: the ANOVA.
    pub covariates: Vec<CovariateName>,
    /// Group × side (`anova2`): what unequal cells do.
    pub balance: Balance,
}

/// The Šidák-corrected level of each of `m` comparisons at family level `alpha`:
/// `1 − (1 − α)^(1/m)`.
pub fn sidak(alpha: f64, m: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / m.max(1) as f64)
}

/// Curves of rows (one per observation) on the 101-sample grid.
pub(crate) fn curves_of(rows: Vec<Vec<f64>>) -> Result<Curves, NotComputable> {
    Curves::new(rows, GRID_LEN).map_err(|_| NotComputable::Numerical {
        detail: "curves of the design",
    })
}

/// Observations of one level: rows of `fields` values (per unit) from
/// `(patient_id, values)`.
fn level_rows(rows: &[(&str, Vec<f64>)], fields: usize, config: &CurvesConfig) -> Vec<Vec<f64>> {
    let (columns, _, _) = by_unit(rows, fields, config.unit);
    let n = columns.first().map_or(0, Vec::len);
    (0..n)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// The F record and, when asked, the normality of the residuals.
fn infer(
    spm: Result<SpmF, NotComputable>,
    config: &CurvesConfig,
    method: Method,
) -> (FieldRecord, Option<FieldRecord>) {
    let normality = config.normality.then(|| {
        normality_record(
            spm.as_ref().map_err(Clone::clone).and_then(SpmF::normality),
            config.alpha,
        )
    });
    let result = spm.and_then(|s| match method {
        Method::Rft => s.rft(config.alpha),
        Method::Permutation => s.permutation(config.alpha, config.permutations),
    });
    (infer_field(&result, config, method), normality)
}

/// The record of an F field's inference (or why it could not be computed).
pub(crate) fn infer_field(
    result: &Result<crate::stats::spm::FieldInference, NotComputable>,
    config: &CurvesConfig,
    method: Method,
) -> FieldRecord {
    FieldRecord::of(FieldStat::F, config.alpha, method, result)
}

/// The pairwise SPM{t} of the levels (two-sample between groups, paired within
/// legs), two-tailed at the Šidák level for their number.
fn post_hoc(
    factor: &str,
    names: &[String],
    levels: &[Curves],
    paired: bool,
    config: &CurvesConfig,
    method: Method,
) -> Vec<PostHoc> {
    let m = names.len() * (names.len() - 1) / 2;
    let level = sidak(config.alpha.value(), m);
    let mut out = Vec::new();
    for i in 0..names.len() {
        for j in i + 1..names.len() {
            let design = if paired {
                SpmDesign::Paired
            } else {
                SpmDesign::TwoSample
            };
            let result = Alpha::new(level)
                .map_err(|_| NotComputable::Numerical {
                    detail: "Šidák level",
                })
                .and_then(|alpha| {
                    let spm = if paired {
                        SpmT::paired(&levels[i], &levels[j])
                    } else {
                        SpmT::two_sample(&levels[i], &levels[j], Variance::Pooled)
                    }?;
                    match method {
                        Method::Rft => spm.rft(alpha, Tails::Two),
                        Method::Permutation => {
                            spm.permutation(alpha, Tails::Two, config.permutations)
                        }
                    }
                });
            let alpha = Alpha::new(level).unwrap_or(config.alpha);
            out.push(PostHoc {
                factor: factor.to_owned(),
                a: names[i].clone(),
                b: names[j].clone(),
                alpha: level,
                comparisons: m,
                spm: SpmRecord::of(design, alpha, Tails::Two, method, &result),
            });
        }
    }
    out
}

/// Per design of `specs` and variable (those the kinematics have), the SPM{F} and
/// its post-hoc tests, as `designs` entries.
pub fn anova_curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    config: &CurvesConfig,
    specs: &[AnovaSpec],
    data: CovariateData<'_>,
) -> Vec<FieldDesignCurves> {
    let method = config.method.spm_inference().unwrap_or(Method::Rft);
    let mut out = Vec::new();
    for spec in specs {
        let variables = if spec.variables.is_empty() {
            &config.variables
        } else {
            &spec.variables
        };
        match spec.factors {
            AnovaFactors::Group => {
                let legs = curve_legs(cohort, kinematics, spec.condition.as_deref());
                for &var in variables.iter().filter(|v| present(kinematics, **v)) {
                    out.push(between_groups(spec, &legs, var, config, method, data));
                }
            }
            AnovaFactors::Condition => {
                let legs = curve_legs(cohort, kinematics, None);
                for &var in variables.iter().filter(|v| present(kinematics, **v)) {
                    out.push(within_legs(spec, &legs, var, config, method, data));
                }
            }
            AnovaFactors::GroupCondition
            | AnovaFactors::GroupSide
            | AnovaFactors::ConditionSide => {
                let condition = match spec.factors {
                    AnovaFactors::GroupSide => spec.condition.as_deref(),
                    _ => None,
                };
                let legs = curve_legs(cohort, kinematics, condition);
                for &var in variables.iter().filter(|v| present(kinematics, **v)) {
                    out.extend(super::anova2_curves::two_way(
                        spec, &legs, var, config, method,
                    ));
                }
            }
        }
    }
    out
}

/// The curves `keys` of one unit of a repeated design (a leg in every condition, a
/// patient's legs in every condition), all left out because `bad`'s cannot enter:
/// `bad` with `reasons.0`, the others with `reasons.1` (which says whose curve), each
/// followed by `: {outcome}`.
pub(crate) fn every_curve_left_out<'k>(
    keys: impl Iterator<Item = &'k LegKey> + 'k,
    bad: &'k LegKey,
    reasons: (&'k str, &'k str),
    outcome: &'k str,
) -> impl Iterator<Item = LeftOut> + 'k {
    keys.map(move |key| {
        let why = if key == bad { reasons.0 } else { reasons.1 };
        LeftOut::of(key, format!("{why}: {outcome}"))
    })
}

pub(crate) fn empty_sample(var: Parameter, y: &[f64]) -> Option<String> {
    y.iter().position(|v| !v.is_finite()).map(|k| {
        format!(
            "no {} value at {k} % of the cycle (empty sample)",
            var.name()
        )
    })
}

fn between_groups(
    spec: &AnovaSpec,
    legs: &[CurveLegRef<'_>],
    var: Parameter,
    config: &CurvesConfig,
    method: Method,
    data: CovariateData<'_>,
) -> FieldDesignCurves {
    let mut left_out = Vec::new();
    let mut levels = Vec::new();
    let names = &spec.covariates;
    let unreadable = data.missing(names);
    for g in &spec.groups {
        let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
        for (inc, c) in legs.iter().filter(|(inc, _)| &inc.group == g) {
            let y = params::curve(c, var);
            let x = match unreadable {
                Some(_) => Ok(Vec::new()),
                None => data.values(inc, names),
            };
            match (empty_sample(var, &y), x) {
                (Some(r), _) | (None, Err(r)) => left_out.push(LeftOut::of(&inc.key, r)),
                (None, Ok(x)) => {
                    let mut row = y.to_vec();
                    row.extend(x);
                    rows.push((inc.key.patient_id.as_str(), row));
                }
            }
        }
        let width = if unreadable.is_some() {
            GRID_LEN
        } else {
            GRID_LEN + names.len()
        };
        levels.push(level_rows(&rows, width, config));
    }
    // Each row: the curve, then its covariates.
    let mut cov_values = vec![Vec::new(); names.len()];
    if unreadable.is_none() {
        for l in &mut levels {
            for (all, v) in cov_values
                .iter_mut()
                .zip(split_covariates(l, GRID_LEN, names))
            {
                all.extend(v);
            }
        }
    }
    let mut kept = names.iter().map(|c| c.name().to_owned()).collect();
    let mut normality = None;
    let n = levels.iter().map(Vec::len).sum();
    let missing: Vec<&String> = spec
        .groups
        .iter()
        .zip(&levels)
        .filter(|(_, l)| l.is_empty())
        .map(|(g, _)| g)
        .collect();
    let (spm, post) = if let Some(g) = missing.first() {
        let reason = NotComputable::MissingGroup {
            group: (*g).clone(),
        };
        (
            FieldRecord::not_computable(FieldStat::F, config.alpha, method, reason.to_string()),
            Vec::new(),
        )
    } else if let Some(reason) = unreadable {
        (
            FieldRecord::not_computable(FieldStat::F, config.alpha, method, reason),
            Vec::new(),
        )
    } else {
        let curves: Result<Vec<Curves>, NotComputable> =
            levels.into_iter().map(curves_of).collect();
        match curves {
            Ok(c) if !names.is_empty() => {
                let spm = SpmAncova::anova1(&c, &covariates(names, cov_values));
                let (record, norm, k) = infer_ancova(spm, config, method);
                normality = norm;
                // Every covariate left out: the ANOVA, with its post-hoc tests.
                let post = match &k {
                    Some(k) if k.is_empty() => {
                        post_hoc("group", &spec.groups, &c, false, config, method)
                    }
                    _ => Vec::new(),
                };
                if let Some(k) = k {
                    kept = k;
                }
                (record, post)
            }
            Ok(c) => {
                let (record, norm) = infer(SpmF::anova1(&c), config, method);
                normality = norm;
                (
                    record,
                    post_hoc("group", &spec.groups, &c, false, config, method),
                )
            }
            Err(e) => (infer(Err(e), config, method).0, Vec::new()),
        }
    };
    FieldDesignCurves {
        design: FieldDesign::Anova1,
        effect: None,
        factors: spec.factors.names(),
        groups: spec.groups.clone(),
        conditions: spec.condition.iter().cloned().collect(),
        variables: vec![var],
        covariates: kept,
        n,
        spm,
        post_hoc: post,
        normality,
        left_out,
    }
}

/// The observations of a repeated-conditions design: per leg (patient, side,
/// visit) of `groups` with a curve of `var` in every condition, its k curves side
/// by side (with unit patient, a patient's legs averaged), in the cohort's order,
/// followed by the covariates' values of every condition (an ANCOVA's, when
/// `covariates` can be read from `data`); and the legs left out with the reason (a
/// missing condition, an empty sample, a missing covariate).
pub(crate) fn repeated_rows(
    groups: &[String],
    conditions: &[String],
    legs: &[CurveLegRef<'_>],
    var: Parameter,
    config: &CurvesConfig,
    covariates: &[CovariateName],
    data: CovariateData<'_>,
) -> (Vec<Vec<f64>>, Vec<LeftOut>) {
    let k = conditions.len();
    let names = covariates;
    let c_n = if data.missing(names).is_some() {
        0
    } else {
        names.len()
    };
    // Each leg identity (patient, side, visit): its curve per condition.
    type Identity<'a> = (&'a str, gait_core::Side, chrono::NaiveDate);
    let mut by_leg: BTreeMap<Identity<'_>, Vec<Option<&CurveLegRef<'_>>>> = BTreeMap::new();
    let mut order: Vec<Identity<'_>> = Vec::new();
    for leg in legs.iter().filter(|(inc, _)| groups.contains(&inc.group)) {
        let key = &leg.0.key;
        let Some(c) = key
            .condition
            .as_deref()
            .and_then(|c| conditions.iter().position(|x| x == c))
        else {
            continue;
        };
        let id = (key.patient_id.as_str(), key.side, key.visit_date);
        let slot = by_leg.entry(id).or_insert_with(|| {
            order.push(id);
            vec![None; k]
        });
        slot[c] = Some(leg);
    }
    let mut left_out = Vec::new();
    let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
    for id in &order {
        let slots = &by_leg[id];
        if let Some(missing) = slots.iter().position(Option::is_none) {
            for leg in slots.iter().flatten() {
                left_out.push(LeftOut::of(
                    &leg.0.key,
                    format!(
                        "no curve in condition `{}`: the repeated-measures ANOVA needs each leg in every condition",
                        conditions[missing]
                    ),
                ));
            }
            continue;
        }
        let mut row = Vec::with_capacity(k * (GRID_LEN + c_n));
        let mut xs = Vec::with_capacity(k * c_n);
        let mut empty = None;
        for leg in slots.iter().flatten() {
            let y = params::curve(leg.1, var);
            if let Some(r) = empty_sample(var, &y) {
                empty = Some((leg, r));
                break;
            }
            if c_n > 0 {
                match data.values(leg.0, names) {
                    Ok(x) => xs.extend(x),
                    Err(r) => {
                        empty = Some((leg, r));
                        break;
                    }
                }
            }
            row.extend_from_slice(&y);
        }
        // The curves of every condition, then the covariates of every condition.
        row.extend(xs);
        match empty {
            // The leg leaves the design in every condition: each curve is listed.
            Some((bad, r)) => {
                let bad = &bad.0.key;
                let other = format!(
                    "{r} in condition `{}`",
                    bad.condition.as_deref().unwrap_or_default()
                );
                left_out.extend(every_curve_left_out(
                    slots.iter().flatten().map(|leg| &leg.0.key),
                    bad,
                    (&r, &other),
                    "the leg is left out of every condition",
                ));
            }
            None => rows.push((id.0, row)),
        }
    }
    (level_rows(&rows, k * (GRID_LEN + c_n), config), left_out)
}

fn within_legs(
    spec: &AnovaSpec,
    legs: &[CurveLegRef<'_>],
    var: Parameter,
    config: &CurvesConfig,
    method: Method,
    data: CovariateData<'_>,
) -> FieldDesignCurves {
    let k = spec.conditions.len();
    let names = &spec.covariates;
    let unreadable = data.missing(names);
    let c_n = if unreadable.is_some() { 0 } else { names.len() };
    let (mut obs, left_out) = repeated_rows(
        &spec.groups,
        &spec.conditions,
        legs,
        var,
        config,
        names,
        data,
    );
    let n = obs.len();
    // Per covariate: its values condition after condition (leg s of condition c at
    // c·n + s), as the repeated-measures ANCOVA takes them.
    let mut cov_values = vec![vec![0.0; n * k]; c_n];
    for (s, r) in obs.iter_mut().enumerate() {
        for c in 0..k {
            for (j, v) in cov_values.iter_mut().enumerate() {
                v[c * n + s] = r[k * GRID_LEN + c * c_n + j];
            }
        }
        r.truncate(k * GRID_LEN);
    }
    let mut kept: Vec<String> = names.iter().map(|c| c.name().to_owned()).collect();
    let mut normality = None;
    let conditions: Result<Vec<Curves>, NotComputable> = (0..k)
        .map(|c| {
            curves_of(
                obs.iter()
                    .map(|r| r[c * GRID_LEN..(c + 1) * GRID_LEN].to_vec())
                    .collect(),
            )
        })
        .collect();
    let (spm, post) = match conditions {
        _ if unreadable.is_some() => (
            FieldRecord::not_computable(
                FieldStat::F,
                config.alpha,
                method,
                unreadable.clone().unwrap_or_default(),
            ),
            Vec::new(),
        ),
        Ok(c) if n > 0 && c_n > 0 => {
            let spm = SpmAncova::anova1rm(&c, &covariates(names, cov_values));
            let (record, norm, k) = infer_ancova(spm, config, method);
            normality = norm;
            let post = match &k {
                Some(k) if k.is_empty() => {
                    post_hoc("condition", &spec.conditions, &c, true, config, method)
                }
                _ => Vec::new(),
            };
            if let Some(k) = k {
                kept = k;
            }
            (record, post)
        }
        Ok(c) if n > 0 => {
            let (record, norm) = infer(SpmF::anova1rm(&c), config, method);
            normality = norm;
            (
                record,
                post_hoc("condition", &spec.conditions, &c, true, config, method),
            )
        }
        Ok(_) => (
            infer(
                Err(NotComputable::TooFew {
                    what: crate::stats::Input::Values,
                    n: 0,
                    min: 2,
                }),
                config,
                method,
            )
            .0,
            Vec::new(),
        ),
        Err(e) => (infer(Err(e), config, method).0, Vec::new()),
    };
    FieldDesignCurves {
        design: FieldDesign::Anova1rm,
        effect: None,
        factors: spec.factors.names(),
        groups: spec.groups.clone(),
        conditions: spec.conditions.clone(),
        variables: vec![var],
        covariates: kept,
        n,
        spm,
        post_hoc: post,
        normality,
        left_out,
    }
}

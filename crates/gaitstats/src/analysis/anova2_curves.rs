//! The study's two-way ANOVAs over the gait cycle, per variable three entries of
//! the curves JSON's `designs` list — the main effect of factor A, the main effect
//! of factor B and their interaction (`effect`: [`AnovaFactors::effects`]), each
//! inferred as [`CurvesConfig`] says:
//!
//! * `factors = ["group", "condition"]` (spm1d's `anova2onerm`): groups between
//!   legs × conditions repeated within each leg. Per group, the legs (patient,
//!   side, visit) with a curve in every condition, as the one-way repeated design
//!   forms them ([`super::anova_curves`]); groups may differ in size.
//! * `factors = ["group", "side"]` (`anova2`): groups × side (L, R), both between
//!   legs, in one condition (one design per condition, as the one-way design
//!   between groups). spm1d's `anova2` needs equal cells: with unequal cells the
//!   entries are not computable, naming each cell's size, unless the spec's
//!   [`Balance::First`] keeps the first n legs of each cell in the cohort's order
//!   (n: the smallest cell; the others listed under `left_out`).
//! * `factors = ["condition", "side"]` (`anova2rm`): conditions × side, both
//!   repeated within the patient (the subject: a patient at one visit, both legs
//!   measured in every condition). Subjects in the cohort's order; a patient at a
//!   visit without both legs in every condition is left out with the reason.
//!
//! A leg missing a condition, or whose curve has an empty sample, is left out with
//! the reason (listed under each of the three entries); nothing is dropped
//! silently. A side is a leg, so the side designs take unit leg only (with unit
//! patient their entries are not computable, with the reason).
//!
//! **Post-hoc tests** are not run after a two-way design: its effects are not the
//! pairwise comparisons of one factor's levels (run a one-way design per level of
//! the other factor for those).

use std::collections::BTreeMap;

use gait_core::Side;

use super::anova_curves::{curves_of, empty_sample, every_curve_left_out, infer_field};
use super::anova_curves::{repeated_rows, AnovaSpec};
use super::anova_curves::{AnovaFactors, Balance};
use super::curves::CurveLegRef;
use super::design_curves::{FieldDesign, FieldDesignCurves};
use super::rows::LeftOut;
use super::{CurvesConfig, Unit};
use crate::ingest::kinematics::GRID_LEN;
use crate::params;
use crate::stats::spm::{Effect, FieldInference, FieldRecord, FieldStat, Method, SpmF2};
use crate::stats::{Curves, NotComputable};
use crate::variable::Parameter;

/// The three results of one two-way design.
type Results = [Result<FieldInference, NotComputable>; 3];

/// The three entries of one variable of a two-way design (`spec.factors` is one of
/// the two-way factor pairs; a one-way spec gives none).
pub(crate) fn two_way(
    spec: &AnovaSpec,
    legs: &[CurveLegRef<'_>],
    var: Parameter,
    config: &CurvesConfig,
    method: Method,
) -> Vec<FieldDesignCurves> {
    let Some(effects) = spec.factors.effects() else {
        return Vec::new();
    };
    // The side designs compare a patient's two legs: unit patient would average them.
    let side_unit = || Cells {
        outcome: Outcome::Reason(SIDE_UNIT.to_owned()),
        n: 0,
        left_out: Vec::new(),
    };
    let (design, cells) = match spec.factors {
        AnovaFactors::GroupSide if config.unit == Unit::Patient => {
            (FieldDesign::Anova2, side_unit())
        }
        AnovaFactors::GroupSide => (FieldDesign::Anova2, group_by_side(spec, legs, var)),
        AnovaFactors::ConditionSide if config.unit == Unit::Patient => {
            (FieldDesign::Anova2rm, side_unit())
        }
        AnovaFactors::ConditionSide => (FieldDesign::Anova2rm, condition_by_side(spec, legs, var)),
        _ => (
            FieldDesign::Anova2onerm,
            group_by_condition(spec, legs, var, config),
        ),
    };
    let records: [FieldRecord; 3] = match &cells.outcome {
        Outcome::Reason(r) => [0, 1, 2]
            .map(|_| FieldRecord::not_computable(FieldStat::F, config.alpha, method, r.clone())),
        Outcome::Spm(spm) => {
            let results: Results = match spm.as_ref() {
                Err(e) => [Err(e.clone()), Err(e.clone()), Err(e.clone())],
                Ok(spm) => match method {
                    Method::Permutation => match spm.permutation(config.alpha, config.permutations)
                    {
                        Ok(r) => r,
                        Err(e) => [Err(e.clone()), Err(e.clone()), Err(e)],
                    },
                    _ => Effect::ALL.map(|e| spm.rft(e, config.alpha)),
                },
            };
            results.map(|r| infer_field(&r, config, method))
        }
    };
    let conditions = match spec.factors {
        AnovaFactors::GroupSide => spec.condition.iter().cloned().collect(),
        _ => spec.conditions.clone(),
    };
    records
        .into_iter()
        .zip(effects)
        .map(|(spm, effect)| FieldDesignCurves {
            design,
            effect: Some(effect.to_owned()),
            factors: spec.factors.names(),
            groups: spec.groups.clone(),
            conditions: conditions.clone(),
            variables: vec![var],
            covariates: Vec::new(),
            n: cells.n,
            spm,
            post_hoc: Vec::new(),
            normality: None,
            left_out: cells.left_out.clone(),
        })
        .collect()
}

/// What a two-way design's rows gave: the SPM{F} (or why not), or a reason the
/// design is not computable that no library error names (unequal cells, the unit).
enum Outcome {
    Spm(Box<Result<SpmF2, NotComputable>>),
    Reason(String),
}

/// One design's rows: the outcome, the observations entering, the legs left out.
struct Cells {
    outcome: Outcome,
    n: usize,
    left_out: Vec<LeftOut>,
}

/// The reason a side design cannot take unit patient.
const SIDE_UNIT: &str =
    "unit patient averages a patient's legs, but the side factor compares them: run the side designs with unit leg";

/// Groups between legs × conditions repeated within each leg (`anova2onerm`).
fn group_by_condition(
    spec: &AnovaSpec,
    legs: &[CurveLegRef<'_>],
    var: Parameter,
    config: &CurvesConfig,
) -> Cells {
    let k = spec.conditions.len();
    let mut left_out = Vec::new();
    let mut groups: Vec<Vec<Curves>> = Vec::new();
    let mut n = 0;
    let mut failed: Option<NotComputable> = None;
    for g in &spec.groups {
        let (obs, out) = repeated_rows(
            std::slice::from_ref(g),
            &spec.conditions,
            legs,
            var,
            config,
            &[],
            Default::default(),
        );
        left_out.extend(out);
        n += obs.len();
        if obs.is_empty() && failed.is_none() {
            failed = Some(NotComputable::MissingGroup { group: g.clone() });
        }
        let cells: Result<Vec<Curves>, NotComputable> = (0..k)
            .map(|c| {
                curves_of(
                    obs.iter()
                        .map(|r| r[c * GRID_LEN..(c + 1) * GRID_LEN].to_vec())
                        .collect(),
                )
            })
            .collect();
        match cells {
            Ok(c) => groups.push(c),
            Err(e) => failed = failed.or(Some(e)),
        }
    }
    let spm = match failed {
        Some(e) => Err(e),
        None => SpmF2::anova2onerm(&groups),
    };
    Cells {
        outcome: Outcome::Spm(Box::new(spm)),
        n,
        left_out,
    }
}

/// One cell of a design between legs: its legs and their curves, in the cohort's
/// order.
type SideCell<'l, 'a> = Vec<(&'l CurveLegRef<'a>, Vec<f64>)>;

/// Groups × side, both between legs (`anova2`), in the legs given (the spec's
/// condition already chosen).
fn group_by_side(spec: &AnovaSpec, legs: &[CurveLegRef<'_>], var: Parameter) -> Cells {
    let mut left_out = Vec::new();
    // cells[g][side]: the legs' curves, in the cohort's order.
    let mut cells: Vec<[SideCell<'_, '_>; 2]> = spec
        .groups
        .iter()
        .map(|_| [Vec::new(), Vec::new()])
        .collect();
    for leg in legs {
        let Some(g) = spec.groups.iter().position(|g| g == &leg.0.group) else {
            continue;
        };
        let y = params::curve(leg.1, var);
        match empty_sample(var, &y) {
            Some(r) => left_out.push(LeftOut::of(&leg.0.key, r)),
            None => cells[g][leg.0.key.side.index()].push((leg, y.to_vec())),
        }
    }
    let sizes: Vec<usize> = cells.iter().flat_map(|c| c.iter().map(Vec::len)).collect();
    let smallest = sizes.iter().copied().min().unwrap_or(0);
    let describe = || {
        spec.groups
            .iter()
            .flat_map(|g| Side::BOTH.map(|s| format!("{g} {s}")))
            .zip(&sizes)
            .map(|(c, n)| format!("{c}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(empty) = sizes.iter().position(|n| *n == 0) {
        let (g, s) = (empty / 2, Side::BOTH[empty % 2]);
        return Cells {
            outcome: Outcome::Reason(format!(
                "no {s} legs in group `{}` (cells {}): the group × side ANOVA needs legs in every cell",
                spec.groups[g],
                describe()
            )),
            n: 0,
            left_out,
        };
    }
    if sizes.iter().any(|n| *n != smallest) {
        match spec.balance {
            Balance::Required => {
                let n = sizes.iter().sum();
                return Cells {
                    outcome: Outcome::Reason(format!(
                        "unequal cells ({}): the two-way ANOVA between legs needs equal cell sizes (spm1d's anova2); balance = \"first\" keeps the first {smallest} legs of each cell",
                        describe()
                    )),
                    n,
                    left_out,
                };
            }
            Balance::First => {
                for cell in cells.iter_mut().flat_map(|c| c.iter_mut()) {
                    for (leg, _) in cell.drain(smallest..) {
                        left_out.push(LeftOut::of(
                            &leg.0.key,
                            format!(
                                "beyond the first {smallest} legs of its cell (balance = \"first\": the two-way ANOVA between legs needs equal cell sizes)"
                            ),
                        ));
                    }
                }
            }
        }
    }
    let curves: Result<Vec<Vec<Curves>>, NotComputable> = cells
        .into_iter()
        .map(|sides| {
            sides
                .into_iter()
                .map(|c| curves_of(c.into_iter().map(|(_, y)| y).collect()))
                .collect()
        })
        .collect();
    Cells {
        outcome: Outcome::Spm(Box::new(curves.and_then(|c| SpmF2::anova2(&c)))),
        n: smallest * 2 * spec.groups.len(),
        left_out,
    }
}

/// Conditions × side, both repeated within the patient at one visit (`anova2rm`):
/// the legs of the spec's groups, pooled.
fn condition_by_side(spec: &AnovaSpec, legs: &[CurveLegRef<'_>], var: Parameter) -> Cells {
    let mut left_out = Vec::new();
    let k = spec.conditions.len();
    // Each subject (patient, visit): its leg per condition and side.
    type Subject<'a> = (&'a str, chrono::NaiveDate);
    let mut by_subject: BTreeMap<Subject<'_>, Vec<Option<&CurveLegRef<'_>>>> = BTreeMap::new();
    let mut order: Vec<Subject<'_>> = Vec::new();
    for leg in legs
        .iter()
        .filter(|(inc, _)| spec.groups.contains(&inc.group))
    {
        let key = &leg.0.key;
        let Some(c) = key
            .condition
            .as_deref()
            .and_then(|c| spec.conditions.iter().position(|x| x == c))
        else {
            continue;
        };
        let id = (key.patient_id.as_str(), key.visit_date);
        let slot = by_subject.entry(id).or_insert_with(|| {
            order.push(id);
            vec![None; 2 * k]
        });
        slot[c * 2 + key.side.index()] = Some(leg);
    }
    // cells[condition][side]: one curve per subject, subject i in row i.
    let mut rows: Vec<Vec<Vec<f64>>> = vec![Vec::new(); 2 * k];
    for id in &order {
        let slots = &by_subject[id];
        if let Some(missing) = slots.iter().position(Option::is_none) {
            let (c, s) = (&spec.conditions[missing / 2], Side::BOTH[missing % 2]);
            for leg in slots.iter().flatten() {
                left_out.push(LeftOut::of(
                    &leg.0.key,
                    format!(
                        "no {s} leg of the patient in condition `{c}` (in the design's groups): the condition × side ANOVA needs both legs in every condition"
                    ),
                ));
            }
            continue;
        }
        let curves: Vec<Vec<f64>> = slots
            .iter()
            .flatten()
            .map(|leg| params::curve(leg.1, var).to_vec())
            .collect();
        if let Some((bad, r)) = slots
            .iter()
            .flatten()
            .zip(&curves)
            .find_map(|(leg, y)| empty_sample(var, y).map(|r| (leg, r)))
        {
            // Every curve of the patient leaves the design: each is listed.
            let bad = &bad.0.key;
            let other = format!(
                "{r} in the {} leg's curve in condition `{}`",
                bad.side,
                bad.condition.as_deref().unwrap_or_default()
            );
            left_out.extend(every_curve_left_out(
                slots.iter().flatten().map(|leg| &leg.0.key),
                bad,
                (&r, &other),
                "the patient's legs are left out of every condition",
            ));
            continue;
        }
        for (cell, y) in rows.iter_mut().zip(curves) {
            cell.push(y);
        }
    }
    let n = rows[0].len();
    // cells[condition][side], the first error in that order if any.
    let cells: Result<Vec<Vec<Curves>>, NotComputable> = rows
        .chunks_mut(2)
        .map(|sides| {
            sides
                .iter_mut()
                .map(|y| curves_of(std::mem::take(y)))
                .collect()
        })
        .collect();
    Cells {
        outcome: Outcome::Spm(Box::new(cells.and_then(|c| SpmF2::anova2rm(&c)))),
        n,
        left_out,
    }
}

//! The study's two-way ANOVA over the gait cycle: groups between legs ×
//! conditions repeated within each leg (`factors = ["group", "condition"]`,
//! spm1d's `anova2onerm`), per variable three entries of the curves JSON's
//! `designs` list — the main effect of the group, the main effect of the
//! condition and their interaction (`effect` = `group`, `condition`,
//! `group×condition`), each inferred as [`CurvesConfig`] says.
//!
//! **Legs.** Per group, the legs (patient, side, visit) with a curve in every
//! condition of the design, as the one-way repeated design forms them
//! ([`super::anova_curves`]); a leg missing a condition or with an empty sample is
//! left out with the reason (listed under each of the three entries). Groups may
//! differ in size (spm1d's `anova2onerm` allows it).
//!
//! **Post-hoc tests** are not run after a two-way design: its effects are not the
//! pairwise comparisons of one factor's levels (run `factors = ["group"]` per
//! condition or `["condition"]` per group for those).

use super::anova_curves::{curves_of, infer_field, repeated_rows, AnovaSpec};
use super::curves::CurveLegRef;
use super::design_curves::{FieldDesign, FieldDesignCurves};
use super::CurvesConfig;
use crate::ingest::kinematics::GRID_LEN;
use crate::stats::spm::{Effect, FieldInference, Method, SpmF2};
use crate::stats::{Curves, NotComputable};
use crate::variable::Parameter;

/// The `effect` of each of the three entries, in [`Effect::ALL`]'s order.
pub const EFFECTS: [&str; 3] = ["group", "condition", "group×condition"];

/// The three entries (group, condition, group×condition) of one variable.
pub(crate) fn group_by_condition(
    spec: &AnovaSpec,
    legs: &[CurveLegRef<'_>],
    var: Parameter,
    config: &CurvesConfig,
    method: Method,
) -> Vec<FieldDesignCurves> {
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
    let results: [Result<FieldInference, NotComputable>; 3] = match failed {
        Some(e) => [Err(e.clone()), Err(e.clone()), Err(e)],
        None => match SpmF2::anova2onerm(&groups) {
            Err(e) => [Err(e.clone()), Err(e.clone()), Err(e)],
            Ok(spm) => match method {
                Method::Permutation => match spm.permutation(config.alpha, config.permutations) {
                    Ok(r) => r,
                    Err(e) => [Err(e.clone()), Err(e.clone()), Err(e)],
                },
                _ => Effect::ALL.map(|e| spm.rft(e, config.alpha)),
            },
        },
    };
    results
        .iter()
        .zip(EFFECTS)
        .map(|(r, effect)| FieldDesignCurves {
            design: FieldDesign::Anova2onerm,
            effect: Some(effect.to_owned()),
            factors: spec.factors.names(),
            groups: spec.groups.clone(),
            conditions: spec.conditions.clone(),
            variables: vec![var],
            covariates: Vec::new(),
            n,
            spm: infer_field(r, config, method),
            post_hoc: Vec::new(),
            normality: None,
            left_out: left_out.clone(),
        })
        .collect()
}

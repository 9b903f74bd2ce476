//! The study's Hotelling designs over the gait cycle: several variables' curves
//! tested together (e.g. hip rotation and pelvic rotation) by one SPM{T²}, inferred
//! as [`CurvesConfig`] says (random field theory, or permutations with `spm-perm`)
//! — one entry of the curves JSON's `designs` list each.
//!
//! | spec | design | legs |
//! |---|---|---|
//! | two groups | `hotelling2` (spm1d's `hotellings2`) | the included legs of each group, in the spec's condition when given |
//! | one group | `hotelling1` (`hotellings`, against 0) | the included legs of the group, in the spec's condition when given |
//! | paired | `hotelling_paired` (`hotellings_paired`, a − b) | the pairs the paired SPM{t} designs form (by condition a/b, or first/last visit) in the group |
//!
//! With unit patient a patient's curves are averaged sample by sample (pairs: the
//! a and the b curves each). A leg whose curve of any tested variable has an empty
//! sample is left out of the design with the reason (T² needs every variable of a
//! leg); a leg without its pair likewise.

use serde::Serialize;

use super::curves::{curve_legs, CurveLegRef};
use super::design_curves::{FieldDesign, FieldDesignCurves};
use super::gather::{absent_reason, by_unit, present};
use super::paired::{pairs_of, PairLeg};
use super::rows::LeftOut;
use super::{CurvesConfig, Pairing};
use crate::cohort::Cohort;
use crate::ingest::kinematics::{Kinematics, GRID_LEN};
use crate::leg::LegKey;
use crate::params;
use crate::stats::spm::{FieldRecord, FieldStat, Method, SpmT2};
use crate::stats::{Curves, NotComputable};
use crate::variable::Parameter;

/// What a Hotelling design compares.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
#[non_exhaustive]
pub enum HotellingGroups {
    /// One group's mean vector against 0 (`hotelling1`).
    One {
        /// The group.
        group: String,
    },
    /// Group a against group b (`hotelling2`).
    Two {
        /// Group a.
        a: String,
        /// Group b.
        b: String,
    },
    /// The pairs of one group (`hotelling_paired`, differences a − b).
    Paired {
        /// The group whose legs are paired.
        group: String,
        /// By conditions a and b, or first against last visit.
        pairing: Pairing,
    },
}

/// One Hotelling design of a study: its variables tested together over the cycle.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct HotellingSpec {
    /// The groups (and pairing) compared.
    pub groups: HotellingGroups,
    /// Only legs in this condition (`None`: every leg; ignored when paired by
    /// condition).
    pub condition: Option<String>,
    /// The curves tested together (two or more).
    pub variables: Vec<Parameter>,
}

impl HotellingSpec {
    /// `hotelling1`, `hotelling_paired` or `hotelling2`.
    pub fn design(&self) -> FieldDesign {
        match self.groups {
            HotellingGroups::One { .. } => FieldDesign::Hotelling1,
            HotellingGroups::Two { .. } => FieldDesign::Hotelling2,
            HotellingGroups::Paired { .. } => FieldDesign::HotellingPaired,
        }
    }
}

/// Per spec whose variables the kinematics all have, the SPM{T²} as a `designs`
/// entry (a spec naming a variable the kinematics lack is one entry whose field
/// is not computable, with the reason).
pub fn hotelling_curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    config: &CurvesConfig,
    specs: &[HotellingSpec],
) -> Vec<FieldDesignCurves> {
    let method = config.method.spm_inference().unwrap_or(Method::Rft);
    specs
        .iter()
        .map(|spec| one(cohort, kinematics, config, method, spec))
        .collect()
}

/// A leg's curves of every variable, one after the other (`p · GRID_LEN`), or the
/// reason it has none.
fn stacked(
    c: &crate::ingest::kinematics::LegCurves,
    vars: &[Parameter],
) -> Result<Vec<f64>, String> {
    let mut row = Vec::with_capacity(vars.len() * GRID_LEN);
    for &var in vars {
        let y = params::curve(c, var);
        if let Some(k) = y.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "no {} value at {k} % of the cycle (empty sample): the leg is left out of every variable tested together",
                var.name()
            ));
        }
        row.extend_from_slice(&y);
    }
    Ok(row)
}

/// Per variable, the curves of rows holding `p` stacked curves from `offset`.
fn split(rows: &[Vec<f64>], p: usize, offset: usize) -> Result<Vec<Curves>, NotComputable> {
    (0..p)
        .map(|k| {
            let s = offset + k * GRID_LEN;
            Curves::new(
                rows.iter()
                    .map(|r| r[s..s + GRID_LEN].to_vec())
                    .collect::<Vec<_>>(),
                GRID_LEN,
            )
            .map_err(|_| NotComputable::Numerical {
                detail: "curves of the Hotelling design",
            })
        })
        .collect()
}

/// Rows (one per unit) from `(patient_id, row)` of `fields` values.
fn unit_rows(rows: &[(&str, Vec<f64>)], fields: usize, config: &CurvesConfig) -> Vec<Vec<f64>> {
    let (columns, _, _) = by_unit(rows, fields, config.unit);
    let n = columns.first().map_or(0, Vec::len);
    (0..n)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// The legs of `group` as `(patient_id, stacked curves)`, the others left out.
fn group_rows<'a>(
    legs: &'a [CurveLegRef<'a>],
    group: &str,
    vars: &[Parameter],
    left_out: &mut Vec<LeftOut>,
) -> Vec<(&'a str, Vec<f64>)> {
    let mut rows = Vec::new();
    for (inc, c) in legs.iter().filter(|(inc, _)| inc.group == group) {
        match stacked(c, vars) {
            Ok(r) => rows.push((inc.key.patient_id.as_str(), r)),
            Err(reason) => left_out.push(LeftOut::of(&inc.key, reason)),
        }
    }
    rows
}

struct Leg<'a>(CurveLegRef<'a>);

impl PairLeg for Leg<'_> {
    fn key(&self) -> &LegKey {
        &self.0 .0.key
    }
    fn group(&self) -> &str {
        &self.0 .0.group
    }
    fn involved(&self) -> Option<bool> {
        None
    }
}

/// The field's record, or why it could not be computed (`reason`).
fn infer(spm: Result<SpmT2, String>, config: &CurvesConfig, method: Method) -> FieldRecord {
    let result = spm.and_then(|s| {
        match method {
            Method::Rft => s.rft(config.alpha),
            Method::Permutation => s.permutation(config.alpha, config.permutations),
        }
        .map_err(|e| e.to_string())
    });
    match result {
        Ok(i) => i.field_record(),
        Err(reason) => FieldRecord::not_computable(FieldStat::T2, config.alpha, method, reason),
    }
}

fn one(
    cohort: &Cohort,
    kinematics: &Kinematics,
    config: &CurvesConfig,
    method: Method,
    spec: &HotellingSpec,
) -> FieldDesignCurves {
    let vars = &spec.variables;
    let p = vars.len();
    let mut left_out = Vec::new();
    let present_groups: std::collections::BTreeSet<&str> =
        cohort.included().iter().map(|i| i.group.as_str()).collect();
    let missing = |g: &str| -> Option<NotComputable> {
        (!present_groups.contains(g)).then(|| NotComputable::MissingGroup {
            group: g.to_owned(),
        })
    };
    let absent = vars.iter().find(|v| !present(kinematics, **v));
    let (groups, conditions, n, spm) = match &spec.groups {
        HotellingGroups::Two { a, b } => {
            let legs = curve_legs(cohort, kinematics, spec.condition.as_deref());
            let ra = unit_rows(
                &group_rows(&legs, a, vars, &mut left_out),
                p * GRID_LEN,
                config,
            );
            let rb = unit_rows(
                &group_rows(&legs, b, vars, &mut left_out),
                p * GRID_LEN,
                config,
            );
            let n = ra.len() + rb.len();
            let spm = match (absent, missing(a).or_else(|| missing(b))) {
                (Some(v), _) => Err(absent_reason(*v)),
                (None, Some(e)) => Err(e.to_string()),
                (None, None) => split(&ra, p, 0)
                    .and_then(|ca| SpmT2::two_sample(&ca, &split(&rb, p, 0)?))
                    .map_err(|e| e.to_string()),
            };
            (
                vec![a.clone(), b.clone()],
                spec.condition.iter().cloned().collect(),
                n,
                spm,
            )
        }
        HotellingGroups::One { group } => {
            let legs = curve_legs(cohort, kinematics, spec.condition.as_deref());
            let rows = unit_rows(
                &group_rows(&legs, group, vars, &mut left_out),
                p * GRID_LEN,
                config,
            );
            let spm = match (absent, missing(group)) {
                (Some(v), _) => Err(absent_reason(*v)),
                (None, Some(e)) => Err(e.to_string()),
                (None, None) => split(&rows, p, 0)
                    .and_then(|c| SpmT2::one_sample(&c, None))
                    .map_err(|e| e.to_string()),
            };
            (
                vec![group.clone()],
                spec.condition.iter().cloned().collect(),
                rows.len(),
                spm,
            )
        }
        HotellingGroups::Paired { group, pairing } => {
            let all: Vec<Leg<'_>> = curve_legs(cohort, kinematics, None)
                .into_iter()
                .map(Leg)
                .collect();
            let (pairs, unmatched) = pairs_of(&all, group, pairing, spec.condition.as_deref());
            left_out.extend(unmatched.into_iter().map(|u| LeftOut {
                patient_id: u.patient_id,
                side: u.side,
                visit_date: u.visit_date,
                condition: u.condition,
                reason: u.reason,
            }));
            let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
            for pair in &pairs {
                match (stacked(pair.a.0 .1, vars), stacked(pair.b.0 .1, vars)) {
                    (Ok(mut a), Ok(b)) => {
                        a.extend(b);
                        rows.push((pair.a.key().patient_id.as_str(), a));
                    }
                    (x, y) => {
                        for (leg, r) in [(pair.a, x), (pair.b, y)] {
                            if let Err(reason) = r {
                                left_out.push(LeftOut::of(
                                    leg.key(),
                                    format!("{reason}; its pair is left out"),
                                ));
                            }
                        }
                    }
                }
            }
            let rows = unit_rows(&rows, 2 * p * GRID_LEN, config);
            let spm = match (absent, missing(group)) {
                (Some(v), _) => Err(absent_reason(*v)),
                (None, Some(e)) => Err(e.to_string()),
                (None, None) => split(&rows, p, 0)
                    .and_then(|a| SpmT2::paired(&a, &split(&rows, p, p * GRID_LEN)?))
                    .map_err(|e| e.to_string()),
            };
            let conditions = match pairing {
                Pairing::Conditions { a, b } => vec![a.clone(), b.clone()],
                _ => spec.condition.iter().cloned().collect(),
            };
            (vec![group.clone()], conditions, rows.len(), spm)
        }
    };
    FieldDesignCurves {
        design: spec.design(),
        effect: None,
        factors: Vec::new(),
        groups,
        conditions,
        variables: vars.clone(),
        covariates: Vec::new(),
        n,
        spm: infer(spm, config, method),
        post_hoc: Vec::new(),
        normality: None,
        left_out,
    }
}

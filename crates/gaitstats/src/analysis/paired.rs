//! Paired designs: the two observations of each pair (condition a and b of one leg,
//! its first and last visit, or the involved and the other leg of one patient), the
//! pairs that cannot be formed (listed, never dropped), and the paired tests.

use std::collections::BTreeMap;

use super::{
    by_unit, ComparisonDesign, ComparisonRow, Context, Field, Ids, LeftOut, LegView, PairedSpec,
    Pairing, Unmatched,
};
use crate::leg::{LegKey, Side};
use crate::measure::Measure;
use crate::stats::lmm::Observation;
use crate::stats::{self, SpearmanRecord};

/// A leg as the pairing reads it: its key, group and whether it is involved.
pub(super) trait PairLeg {
    fn key(&self) -> &LegKey;
    fn group(&self) -> &str;
    fn involved(&self) -> Option<bool>;
}

impl PairLeg for LegView<'_> {
    fn key(&self) -> &LegKey {
        self.key
    }
    fn group(&self) -> &str {
        self.group
    }
    fn involved(&self) -> Option<bool> {
        self.involved
    }
}

/// A pair's two legs.
pub(super) struct Pair<'c, T> {
    pub(super) a: &'c T,
    pub(super) b: &'c T,
}

/// The pairs of `spec` in its group, and the legs without a pair.
fn pairs<'c, 'a>(
    ctx: &'c Context<'a>,
    spec: &PairedSpec,
) -> (Vec<Pair<'c, LegView<'a>>>, Vec<Unmatched>) {
    pairs_of(
        &ctx.legs,
        &spec.group,
        &spec.pairing,
        spec.condition.as_deref(),
    )
}

/// The pairs `pairing` forms among the legs of `group` (by visit and left–right: only
/// legs in `condition`, when given), and the legs without a pair, with the reason.
pub(super) fn pairs_of<'c, T: PairLeg>(
    legs: &'c [T],
    group_name: &str,
    pairing: &Pairing,
    condition: Option<&str>,
) -> (Vec<Pair<'c, T>>, Vec<Unmatched>) {
    let in_condition = |l: &T| match (pairing, condition) {
        (Pairing::Conditions { .. }, _) | (_, None) => true,
        (_, Some(c)) => l.key().condition.as_deref() == Some(c),
    };
    let group: Vec<&'c T> = legs
        .iter()
        .filter(|l| l.group() == group_name && in_condition(l))
        .collect();
    let mut out = Vec::new();
    let mut unmatched = Vec::new();
    match pairing {
        Pairing::Conditions { a, b } => {
            // Legs by (patient, side, visit); each needs its a and its b.
            let mut by_leg: BTreeMap<_, Vec<&T>> = BTreeMap::new();
            for l in &group {
                by_leg
                    .entry((&l.key().patient_id, l.key().side, l.key().visit_date))
                    .or_default()
                    .push(*l);
            }
            for legs in by_leg.values() {
                let find = |c: &str| {
                    legs.iter()
                        .find(|l| l.key().condition.as_deref() == Some(c))
                };
                match (find(a), find(b)) {
                    (Some(x), Some(y)) => out.push(Pair { a: *x, b: *y }),
                    (Some(x), None) => unmatched.push(Unmatched::of(
                        x.key(),
                        format!("no `{b}` trial of this leg at this visit (included)"),
                    )),
                    (None, Some(y)) => unmatched.push(Unmatched::of(
                        y.key(),
                        format!("no `{a}` trial of this leg at this visit (included)"),
                    )),
                    (None, None) => {}
                }
            }
        }
        Pairing::Visits => {
            let mut by_leg: BTreeMap<_, Vec<&T>> = BTreeMap::new();
            for l in &group {
                by_leg
                    .entry((&l.key().patient_id, l.key().side, &l.key().condition))
                    .or_default()
                    .push(*l);
            }
            for legs in by_leg.values_mut() {
                legs.sort_by_key(|l| l.key().visit_date);
                match legs.as_slice() {
                    [only] => unmatched.push(Unmatched::of(
                        only.key(),
                        "only one visit of this leg is included",
                    )),
                    [first, middle @ .., last] => {
                        out.push(Pair {
                            a: *first,
                            b: *last,
                        });
                        for m in middle {
                            unmatched.push(Unmatched::of(
                                m.key(),
                                "neither the first nor the last visit of this leg",
                            ));
                        }
                    }
                    [] => {}
                }
            }
        }
        Pairing::LeftRight => {
            let mut by_visit: BTreeMap<_, Vec<&T>> = BTreeMap::new();
            for l in &group {
                by_visit
                    .entry((&l.key().patient_id, l.key().visit_date, &l.key().condition))
                    .or_default()
                    .push(*l);
            }
            for legs in by_visit.values() {
                let side = |s: Side| legs.iter().find(|l| l.key().side == s).copied();
                match (side(Side::Left), side(Side::Right)) {
                    (Some(l), Some(r)) => match (l.involved(), r.involved()) {
                        (Some(true), Some(false)) => out.push(Pair { a: l, b: r }),
                        (Some(false), Some(true)) => out.push(Pair { a: r, b: l }),
                        (Some(true), Some(true)) => {
                            for x in [l, r] {
                                unmatched.push(Unmatched::of(
                                    x.key(),
                                    "both legs are involved: no uninvolved leg to pair with",
                                ));
                            }
                        }
                        (Some(false), Some(false)) => {
                            for x in [l, r] {
                                unmatched.push(Unmatched::of(x.key(), "neither leg is involved"));
                            }
                        }
                        _ => {
                            for x in [l, r] {
                                unmatched.push(Unmatched::of(
                                    x.key(),
                                    "`involved` is empty for a leg of this patient",
                                ));
                            }
                        }
                    },
                    (Some(x), None) | (None, Some(x)) => unmatched.push(Unmatched::of(
                        x.key(),
                        "the other leg of this patient at this visit is not included",
                    )),
                    (None, None) => {}
                }
            }
        }
    }
    (out, unmatched)
}

/// Runs one paired comparison.
pub(super) fn compare(
    ctx: &Context<'_>,
    spec: &PairedSpec,
    window: Option<usize>,
) -> ComparisonRow {
    let field = Field::of(spec.parameter, window);
    let (pairs, unmatched) = pairs(ctx, spec);
    let mut left_out = Vec::new();
    let mut rows: Vec<(&str, [f64; 2])> = Vec::new();
    for p in &pairs {
        match (ctx.value(p.a, field), ctx.value(p.b, field)) {
            (Some(x), Some(y)) => rows.push((p.a.key.patient_id.as_str(), [x, y])),
            (None, _) => left_out.push(LeftOut::of(p.a.key, ctx.missing_reason(field))),
            (_, None) => left_out.push(LeftOut::of(p.b.key, ctx.missing_reason(field))),
        }
    }
    let (values, patients, two) = by_unit(&rows, 2, ctx.unit);
    let (a, b) = (&values[0], &values[1]);
    let mut stats = if spec.test.is_mixed() {
        mixed_of_pairs(ctx, &pairs, field)
    } else {
        stats::compare(spec.test, a, b)
    };
    if let Some(r) = ctx.missing_group(&spec.group) {
        stats.reason = Some(r);
    }
    let (group_a, group_b, condition_a, condition_b, design) = match &spec.pairing {
        Pairing::Conditions { a, b } => (
            spec.group.clone(),
            spec.group.clone(),
            Some(a.clone()),
            Some(b.clone()),
            ComparisonDesign::Paired,
        ),
        Pairing::Visits => (
            format!("{} first visit", spec.group),
            format!("{} last visit", spec.group),
            spec.condition.clone(),
            spec.condition.clone(),
            ComparisonDesign::Paired,
        ),
        Pairing::LeftRight => (
            "involved".to_owned(),
            "other".to_owned(),
            spec.condition.clone(),
            spec.condition.clone(),
            ComparisonDesign::LeftRight,
        ),
    };
    ComparisonRow {
        parameter: spec.parameter,
        window: window.map(|w| ctx.windows[w].name().to_owned()),
        measure: window.map_or(Measure::Mean, |w| ctx.windows[w].measure()),
        unit: window
            .map_or(Measure::Mean, |w| ctx.windows[w].measure())
            .unit(spec.parameter),
        design,
        group_a,
        group_b,
        group: Some(spec.group.clone()),
        condition_a,
        condition_b,
        stats,
        p_adjusted: None,
        legs_a: rows.len(),
        legs_b: rows.len(),
        patients_a: patients,
        patients_b: patients,
        patients_with_two_legs: two,
        left_out,
        unmatched,
    }
}

/// The mixed model on the observations of the pairs (a: the pair's first member):
/// every pair's two legs with their patient and leg, the pairs with a missing value
/// left out as for the paired tests.
fn mixed_of_pairs(
    ctx: &Context<'_>,
    pairs: &[Pair<'_, LegView<'_>>],
    field: Field,
) -> stats::ComparisonRecord {
    let mut ids = Ids::default();
    let mut obs = Vec::with_capacity(2 * pairs.len());
    for p in pairs {
        if let (Some(x), Some(y)) = (ctx.value(p.a, field), ctx.value(p.b, field)) {
            for (leg, value, in_a) in [(p.a, x, true), (p.b, y, false)] {
                let (patient, leg) = ids.of(leg.key);
                obs.push(Observation {
                    value,
                    in_a,
                    patient,
                    leg,
                });
            }
        }
    }
    stats::mixed_record(&obs)
}

/// Pearson's r of `x` and `y`, in the shape of a correlation row's record.
/// `rho` holds r; p is from Student's t with n − 2 df, as `scipy.stats.pearsonr`.
pub(super) fn pearson_record(x: &[f64], y: &[f64]) -> SpearmanRecord {
    let r = crate::stats::PearsonRecord::compute(x, y);
    SpearmanRecord {
        n: r.n,
        rho: r.r,
        p: r.p,
        p_method: r.p.map(|_| crate::stats::PMethod::TApprox),
        permutations: None,
        ci_low: r.ci_low,
        ci_high: r.ci_high,
        reason: r.reason,
        ci_reason: r.ci_reason,
        p_detail: r
            .p
            .map(|_| "Student's t with n − 2 df (scipy.stats.pearsonr)".to_owned()),
        note: r.note,
    }
}

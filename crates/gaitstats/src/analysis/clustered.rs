//! The statistics that model a patient's legs as a cluster: the repeated-measures
//! correlation, Spearman's rho with the cluster-bootstrap interval, and the mixed
//! model of an unpaired comparison. They read every leg with its patient, whatever
//! the unit of analysis (the cluster is the point).

use crate::stats::cluster_bootstrap::spearman_ci;
use crate::stats::lmm::Observation;
use crate::stats::rmcorr::rmcorr;
use crate::stats::{mixed_record, ComparisonRecord, PMethod, PValue, SpearmanRecord};

use super::config::{ComparisonSpec, CorrCi, CorrMethod, CorrelationSpec};
use super::gather::{Context, Field, Ids};
use super::rows::{ClusteredKeys, CorrelationRow, LeftOut};

/// A correlation row of rmcorr, or of Spearman with the cluster bootstrap; `None`
/// for the others (computed as before).
pub(super) fn correlation(
    ctx: &Context<'_>,
    spec: &CorrelationSpec,
    window: Option<usize>,
    p_value: PValue,
) -> Option<CorrelationRow> {
    let boot = match (spec.method, spec.ci) {
        (CorrMethod::Rmcorr, _) => None,
        (CorrMethod::Spearman, CorrCi::ClusterBootstrap(b)) => Some(b),
        _ => return None,
    };
    let fields = [Field::of(spec.x, window), Field::of(spec.y, window)];
    let (rows, left_out) = ctx.leg_rows(&spec.group, spec.condition.as_deref(), &fields);
    let mut ids = Ids::default();
    let patient: Vec<usize> = rows.iter().map(|(l, _)| ids.of(l.key).0).collect();
    let n_patients = patient.iter().max().map_or(0, |m| m + 1);
    let legs = rows.len();
    let two = {
        let mut count = vec![0usize; n_patients];
        for p in &patient {
            count[*p] += 1;
        }
        count.iter().filter(|c| **c > 1).count()
    };
    let (stats, clustered) = match boot {
        None => {
            let x: Vec<f64> = rows.iter().map(|(_, v)| v[0]).collect();
            let y: Vec<f64> = rows.iter().map(|(_, v)| v[1]).collect();
            let rec = match rmcorr(&x, &y, &patient) {
                Ok(r) => SpearmanRecord {
                    n: r.n,
                    rho: Some(r.r),
                    p: Some(r.p),
                    p_method: Some(PMethod::TApprox),
                    permutations: None,
                    ci_low: Some(r.ci_low),
                    ci_high: Some(r.ci_high),
                    reason: None,
                    ci_reason: None,
                    p_detail: Some(
                        "Student's t with N − k − 1 df (the ANCOVA y ~ patient + x; pingouin.rm_corr)"
                            .to_owned(),
                    ),
                    note: None,
                },
                Err(e) => SpearmanRecord {
                    n: x.len(),
                    rho: None,
                    p: None,
                    p_method: None,
                    permutations: None,
                    ci_low: None,
                    ci_high: None,
                    reason: Some(e.to_string()),
                    ci_reason: None,
                    p_detail: None,
                    note: None,
                },
            };
            let df = rec.rho.map(|_| (legs as f64) - (n_patients as f64) - 1.0);
            let keys = ClusteredKeys {
                r: rec.rho,
                df,
                n_patients,
                ci_method: "fisher_z",
                bootstrap_samples: None,
                bootstrap_seed: None,
                bootstrap_valid: None,
            };
            (rec, keys)
        }
        Some(b) => {
            // rho and p on the observations of the unit of analysis, as without the
            // bootstrap; the interval from resampling the patients' legs.
            let g = ctx.gather(&spec.group, spec.condition.as_deref(), &fields);
            let mut rec = SpearmanRecord::compute(&g.values[0], &g.values[1], p_value);
            let (x, y, cl): (Vec<f64>, Vec<f64>, Vec<usize>) = match ctx.unit {
                super::Unit::Patient => (
                    g.values[0].clone(),
                    g.values[1].clone(),
                    (0..g.values[0].len()).collect(),
                ),
                _ => (
                    rows.iter().map(|(_, v)| v[0]).collect(),
                    rows.iter().map(|(_, v)| v[1]).collect(),
                    patient.clone(),
                ),
            };
            let mut valid = None;
            match spearman_ci(&x, &y, &cl, b) {
                Ok(ci) if rec.rho.is_some() => {
                    rec.ci_low = Some(ci.low);
                    rec.ci_high = Some(ci.high);
                    rec.ci_reason = None;
                    valid = Some(ci.valid);
                }
                Ok(_) => {}
                Err(e) => {
                    rec.ci_low = None;
                    rec.ci_high = None;
                    rec.ci_reason = Some(e.to_string());
                }
            }
            let keys = ClusteredKeys {
                r: None,
                df: None,
                n_patients,
                ci_method: "cluster_bootstrap",
                bootstrap_samples: Some(b.samples()),
                bootstrap_seed: Some(b.seed()),
                bootstrap_valid: valid,
            };
            (rec, keys)
        }
    };
    let mut stats = stats;
    if let Some(r) = ctx.missing_group(&spec.group) {
        stats.reason = Some(r);
    }
    Some(CorrelationRow {
        group: spec.group.clone(),
        window: spec.window.as_deref().map(crate::measure::key_name),
        // The caller sets the window's measure.
        measure: crate::measure::Measure::Mean,
        x: spec.x,
        y: spec.y,
        condition: spec.condition.clone(),
        method: spec.method,
        stats,
        p_adjusted: None,
        legs,
        patients: n_patients,
        patients_with_two_legs: if boot.is_some() && ctx.unit == super::Unit::Patient {
            0
        } else {
            two
        },
        left_out,
        clustered: Some(clustered),
    })
}

/// The counts of an unpaired mixed model: legs and patients of a and b.
pub(super) struct MixedCounts {
    pub(super) legs_a: usize,
    pub(super) legs_b: usize,
    pub(super) patients_a: usize,
    pub(super) patients_b: usize,
    pub(super) patients_with_two_legs: usize,
}

/// The mixed model of an unpaired comparison: every included leg of group a and of
/// group b (in the spec's condition), patient and leg numbered.
pub(super) fn unpaired_mixed(
    ctx: &Context<'_>,
    spec: &ComparisonSpec,
    window: Option<usize>,
) -> (ComparisonRecord, MixedCounts, Vec<LeftOut>) {
    let f = [Field::of(spec.parameter, window)];
    let (a, mut left_out) = ctx.leg_rows(&spec.group_a, spec.condition.as_deref(), &f);
    let (b, left_b) = ctx.leg_rows(&spec.group_b, spec.condition.as_deref(), &f);
    left_out.extend(left_b);
    let mut ids = Ids::default();
    let mut obs = Vec::with_capacity(a.len() + b.len());
    let mut per_patient: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    let mut counts = [0usize; 2];
    for (k, (rows, in_a)) in [(&a, true), (&b, false)].into_iter().enumerate() {
        let mut ps = std::collections::BTreeSet::new();
        for (l, v) in rows.iter() {
            let (patient, leg) = ids.of(l.key);
            ps.insert(patient);
            let legs = per_patient.entry(patient).or_default();
            if !legs.contains(&leg) {
                legs.push(leg);
            }
            obs.push(Observation {
                value: v[0],
                in_a,
                patient,
                leg,
            });
        }
        counts[k] = ps.len();
    }
    let [patients_a, patients_b] = counts;
    let two = per_patient.values().filter(|l| l.len() > 1).count();
    let mut stats = mixed_record(&obs);
    if let Some(r) = ctx
        .missing_group(&spec.group_a)
        .or_else(|| ctx.missing_group(&spec.group_b))
    {
        stats.reason = Some(r);
    }
    (
        stats,
        MixedCounts {
            legs_a: a.len(),
            legs_b: b.len(),
            patients_a,
            patients_b,
            patients_with_two_legs: two,
        },
        left_out,
    )
}

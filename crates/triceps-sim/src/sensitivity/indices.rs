//! The indices of a study's headline outputs, and why an index is missing when it
//! is: partial rank correlation for a Latin hypercube, Sobol first- and total-order
//! indices for Saltelli's design.
//!
//! An index cannot be computed when the design is too small (PRCC: fewer usable
//! samples than the varying factors + 3, [`stats::prcc_min_samples`]; Sobol: fewer
//! than [`stats::SOBOL_MIN_BASE_SAMPLES`] base samples whose k + 2 runs are all
//! usable), when the output does not vary over the usable samples, or (PRCC) when a
//! factor is constant over them. Each missing index is listed with its reason
//! ([`IndexGap`]); when no output has an index the report says why once
//! ([`Indices::reason`]).

use std::collections::BTreeMap;

use super::design::Design;
use super::ranges::{Distribution, Factor};
use super::report::{IndexGap, IndexKind, IndexRow};
use super::{headline_outputs, stats, SampleResult, BOOTSTRAP_RESAMPLES};

/// The indices of every headline output, the gaps, and the reason when there is no
/// index at all.
#[derive(Debug, Clone, PartialEq)]
pub struct Indices {
    /// Every index computed.
    pub rows: Vec<IndexRow>,
    /// Every output, or output × factor, without an index, with the reason.
    pub gaps: Vec<IndexGap>,
    /// Why no output has an index; `None` when some have.
    pub reason: Option<String>,
}

/// Whether a factor's range lets it take more than one value.
fn can_vary(f: &Factor) -> bool {
    f.distribution != Distribution::Discrete || f.values.len() > 1
}

/// The fewest samples (LHS: design rows; Saltelli: base samples) with which the
/// design's indices can be computed for `factors`, when every run is usable.
pub fn minimum_samples(design: Design, factors: &[Factor]) -> usize {
    match design {
        Design::Lhs => stats::prcc_min_samples(factors.iter().filter(|f| can_vary(f)).count()),
        Design::Sobol => stats::SOBOL_MIN_BASE_SAMPLES,
    }
}

/// What the design lacks when `samples` base samples are too few for `design` with
/// `factors` (if every run is usable).
fn shortfall(design: Design, samples: usize, factors: &[Factor]) -> Option<String> {
    let min = minimum_samples(design, factors);
    (samples < min).then(|| match design {
        Design::Lhs => format!(
            "partial rank correlation of {} varying factors needs at least {min} usable \
             samples (factors + 3)",
            min - 3
        ),
        Design::Sobol => format!("Sobol indices need at least {min} base samples"),
    })
}

/// The warning for a study whose `samples` are too few for `design` with
/// `factors`, naming the minimum; `None` when they are enough (if every run is
/// usable).
pub fn too_few_samples(design: Design, samples: usize, factors: &[Factor]) -> Option<String> {
    shortfall(design, samples, factors).map(|why| {
        format!(
            "--samples {samples} is too small for the {} design: {why}; the drivers will not \
             be computed (use --samples {} or more)",
            design.name(),
            minimum_samples(design, factors)
        )
    })
}

/// The indices of every headline output over `samples` (sorted by row).
pub fn compute(
    study_samples: usize,
    seed: u64,
    design: Design,
    factors: &[Factor],
    samples: &[&SampleResult],
) -> Indices {
    let mut rows = Vec::new();
    let mut gaps = Vec::new();
    let gap = |output: &str, parameter: Option<&str>, reason: String| IndexGap {
        output: output.to_owned(),
        parameter: parameter.map(str::to_owned),
        reason,
    };
    let k = factors.len();
    for (oi, (output, a, m)) in headline_outputs().into_iter().enumerate() {
        match design {
            Design::Lhs => {
                let (x, y): (Vec<Vec<f64>>, Vec<f64>) = samples
                    .iter()
                    .filter_map(|s| {
                        s.stance_mean(a, m)
                            .map(|y| (s.values.iter().map(|v| v.0).collect(), y))
                    })
                    .unzip();
                let n = y.len();
                let varying = (0..k)
                    .filter(|&j| x.iter().any(|r| r[j] != x[0][j]))
                    .count();
                let min = stats::prcc_min_samples(varying);
                if n < min {
                    gaps.push(gap(
                        &output,
                        None,
                        format!(
                            "partial rank correlation needs at least {min} usable samples \
                             (varying factors + 3 = {varying} + 3); {n} of {} have this output",
                            samples.len()
                        ),
                    ));
                    continue;
                }
                if y.iter().all(|v| *v == y[0]) {
                    gaps.push(gap(
                        &output,
                        None,
                        format!("the output does not vary over the {n} usable samples"),
                    ));
                    continue;
                }
                let Some(est) = stats::prcc(&x, &y) else {
                    gaps.push(gap(
                        &output,
                        None,
                        "the rank correlation matrix cannot be inverted".into(),
                    ));
                    continue;
                };
                for (j, (f, e)) in factors.iter().zip(est).enumerate() {
                    match e {
                        Some(e) => rows.push(IndexRow {
                            output: output.clone(),
                            parameter: f.name.clone(),
                            kind: IndexKind::Prcc,
                            value: e.value,
                            ci_low: e.ci_low,
                            ci_high: e.ci_high,
                        }),
                        None if x.iter().all(|r| r[j] == x[0][j]) => gaps.push(gap(
                            &output,
                            Some(&f.name),
                            format!("the factor is constant over the {n} usable samples"),
                        )),
                        None => gaps.push(gap(
                            &output,
                            Some(&f.name),
                            "the coefficient is not finite".into(),
                        )),
                    }
                }
            }
            Design::Sobol => {
                // Base samples with all k + 2 rows usable.
                let by_row: BTreeMap<usize, f64> = samples
                    .iter()
                    .filter_map(|s| s.stance_mean(a, m).map(|y| (s.sample, y)))
                    .collect();
                let mut o = stats::SaltelliOutputs {
                    a: Vec::new(),
                    b: Vec::new(),
                    ab: Vec::new(),
                };
                for j in 0..study_samples {
                    let base = j * (k + 2);
                    let row: Option<Vec<f64>> = (0..k + 2)
                        .map(|r| by_row.get(&(base + r)).copied())
                        .collect();
                    if let Some(row) = row {
                        o.a.push(row[0]);
                        o.b.push(row[1]);
                        o.ab.push(row[2..].to_vec());
                    }
                }
                let min = stats::SOBOL_MIN_BASE_SAMPLES;
                if o.a.len() < min {
                    gaps.push(gap(
                        &output,
                        None,
                        format!(
                            "Sobol indices need at least {min} base samples whose k + 2 = {} \
                             runs all have this output; {} of {study_samples} have",
                            k + 2,
                            o.a.len()
                        ),
                    ));
                    continue;
                }
                let seed_o = seed ^ (0x9e37_79b9_7f4a_7c15_u64.wrapping_mul(oi as u64 + 1));
                let Some(ix) = stats::sobol(&o, BOOTSTRAP_RESAMPLES, seed_o) else {
                    gaps.push(gap(
                        &output,
                        None,
                        format!(
                            "the output does not vary over the {} usable base samples (no variance to share out)",
                            o.a.len()
                        ),
                    ));
                    continue;
                };
                for (i, f) in factors.iter().enumerate() {
                    for (kind, e) in [
                        (IndexKind::FirstOrder, ix.first_order[i]),
                        (IndexKind::TotalOrder, ix.total_order[i]),
                    ] {
                        rows.push(IndexRow {
                            output: output.clone(),
                            parameter: f.name.clone(),
                            kind,
                            value: e.value,
                            ci_low: e.ci_low,
                            ci_high: e.ci_high,
                        });
                    }
                }
            }
        }
    }
    let reason = rows.is_empty().then(|| {
        shortfall(design, study_samples, factors)
            .map(|why| format!("the design is too small ({study_samples} samples): {why}"))
            .unwrap_or_else(|| {
                let mut reasons: Vec<&str> = gaps.iter().map(|g| g.reason.as_str()).collect();
                reasons.dedup();
                match reasons.as_slice() {
                    [one] => (*one).to_owned(),
                    _ => "no output has an index; index_gaps gives each output's reason".to_owned(),
                }
            })
    });
    Indices { rows, gaps, reason }
}

//! The regression of a curve on a scalar per leg (SPM{t} of the slope):
//! [`regression_curves`].

use std::collections::BTreeSet;

use crate::cohort::Cohort;
use crate::ingest::kinematics::{Kinematics, GRID_LEN};
use crate::params::{self};
use crate::stats::spm::{Method, SpmDesign, SpmT};
use crate::stats::{Curves, NotComputable};
use crate::variable::Parameter;
use crate::window::Window;

use super::curves::{curve_legs, spm_record, CurveLegRef, CurvesConfig, RegressionCurves};
use super::gather::{by_unit, missing_group};
use super::rows::LeftOut;

/// Per group and variable, the variable's curve regressed on the per-leg scalar `x`
/// averaged over `window` (the legs of `config.condition`, per `config.unit`),
/// inferred as `config` says (RFT when its method is pointwise): the regressions of
/// [`curves`](super::curves()) with `regress_on`, for any groups. A variable the kinematics lack gives
/// a record whose every leg is left out with the reason.
pub fn regression_curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    groups: &[String],
    variables: &[Parameter],
    x: Parameter,
    window: &Window,
    config: &CurvesConfig,
) -> Vec<RegressionCurves> {
    let present_groups: BTreeSet<&str> =
        cohort.included().iter().map(|i| i.group.as_str()).collect();
    let legs = curve_legs(cohort, kinematics, config.condition.as_deref());
    let mut out = Vec::new();
    for g in groups {
        for v in variables {
            out.push(regression(&legs, g, *v, x, window, config, &present_groups));
        }
    }
    out
}

/// One group's regression of `var`'s curve on `xp` over `window`, per leg (or
/// patient: the curve and the scalar averaged over the patient's legs).
pub(super) fn regression(
    legs: &[CurveLegRef<'_>],
    group: &str,
    var: Parameter,
    xp: Parameter,
    window: &Window,
    config: &CurvesConfig,
    present_groups: &BTreeSet<&str>,
) -> RegressionCurves {
    let mut left_out = Vec::new();
    let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
    for (inc, c) in legs.iter().filter(|(inc, _)| inc.group == group) {
        let y = params::curve(c, var);
        let x = window.mean(&params::curve(c, xp), c.foot_off_pct());
        let reason = match (y.iter().position(|v| !v.is_finite()), x) {
            (Some(k), _) => Some(format!(
                "no {} value at {k} % of the cycle (empty sample)",
                var.name()
            )),
            (None, None) => Some(format!(
                "no {} value over {} (an empty sample in the window)",
                xp.name(),
                window.name()
            )),
            (None, Some(x)) => {
                let mut row = y.to_vec();
                row.push(x);
                row.push(c.foot_off_pct());
                rows.push((inc.key.patient_id.as_str(), row));
                None
            }
        };
        if let Some(reason) = reason {
            left_out.push(LeftOut::of(&inc.key, reason));
        }
    }
    let (columns, _, two) = by_unit(&rows, GRID_LEN + 2, config.unit);
    let n = columns.first().map_or(0, Vec::len);
    let toe_off_pct = (n > 0).then(|| columns[GRID_LEN + 1].iter().sum::<f64>() / n as f64);
    let curves: Vec<Vec<f64>> = (0..n)
        .map(|i| columns[..GRID_LEN].iter().map(|c| c[i]).collect())
        .collect();
    let x = columns[GRID_LEN].clone();
    let reason = missing_group(present_groups, group);
    // The regression has no uncorrected variant: with method pointwise it uses RFT.
    let method = config.method.spm_inference().unwrap_or(Method::Rft);
    let spm = spm_record(
        config,
        method,
        SpmDesign::Regression,
        reason.as_deref(),
        || {
            let y = Curves::new(curves, GRID_LEN).map_err(|_| NotComputable::Numerical {
                detail: "regression curves",
            })?;
            SpmT::regression(&y, &x)
        },
    );
    RegressionCurves {
        group: group.to_owned(),
        variable: var,
        x: format!("{}@{}", xp.name(), window.name()),
        n,
        patients_with_two_legs: two,
        toe_off_pct,
        spm,
        left_out,
    }
}

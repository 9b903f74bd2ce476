//! Gait indices against a normative set: the Gait Variable Score (GVS) of each of the
//! nine Plug-in Gait variables, the Gait Profile Score (GPS) of a leg, the overall GPS
//! of both legs and the Movement Analysis Profile (MAP) that shows them, as defined by
//! Baker R, McGinley JL, Schwartz MH, Beynon S, Rozumalski A, Graham HK, Tirosh O.
//! The Gait Profile Score and Movement Analysis Profile. Gait Posture 30 (2009) 265–269.
//!
//! - GVS of variable *i*: `sqrt( (1/T) Σ_t (x_i,t − x̄ref_i,t)² )`, deg, over the
//!   normative set's T samples (51 for the shipped table: 0, 2, …, 100 % of the cycle),
//!   *x* the leg's trial-averaged curve (linear between its 1 % samples where a
//!   normative sample falls between them), *x̄ref* the normative mean.
//! - GPS of a leg: `sqrt( (1/9) Σ_i GVS_i² )` over its nine GVS.
//! - Overall GPS: the same over 15 GVS: the three pelvic GVS of the left leg (the pelvis
//!   is one segment; Baker et al. count it once, from the left side) and the six hip,
//!   knee, ankle and foot-progression GVS of each leg.
//! - MAP: the nine GVS of each leg with each leg's GPS and the overall GPS.
//!
//! The minimal clinically important difference of the GPS is 1.6° (Baker R, McGinley JL,
//! Schwartz M, Thomason P, Rodda J, Graham HK. The minimal clinically important
//! difference for the Gait Profile Score. Gait Posture 35 (2012) 612–615):
//! [`GPS_MCID_DEG`].
//!
//! Both the curves and the normative set are in Plug-in Gait signs (the kinematics
//! table's), so the scores do not depend on the paper's sign convention.

use serde::Serialize;

use crate::error::Result;
use crate::ingest::kinematics::{LegCurves, GRID_LEN};
use crate::normative::{NormalCurve, NormativeSet};
use crate::variable::Column;

/// The nine variables of the GPS, in Baker et al.'s order (pelvis, hip, knee, ankle,
/// foot; sagittal, frontal, transverse within a joint).
pub const GPS_VARIABLES: [Column; 9] = [
    Column::PelvisTilt,
    Column::PelvisObliquity,
    Column::PelvisRotation,
    Column::HipFlexion,
    Column::HipAdduction,
    Column::HipRotation,
    Column::KneeFlexion,
    Column::AnkleDorsiflexion,
    Column::FootProgression,
];

/// Minimal clinically important difference of the GPS, deg (Baker et al. 2012).
pub const GPS_MCID_DEG: f64 = 1.6;

/// How many of [`GPS_VARIABLES`] are the pelvis' (the first three).
const PELVIC: usize = 3;

/// The value of a 0, 1, …, 100 % curve at `pct` % of the cycle: the sample there, or
/// linear between the two around it. NaN where a sample used is missing.
pub fn curve_at(curve: &[f64; GRID_LEN], pct: f64) -> f64 {
    let pct = pct.clamp(0.0, 100.0);
    let i = (pct.floor() as usize).min(GRID_LEN - 1);
    let f = pct - i as f64;
    if f == 0.0 {
        curve[i]
    } else {
        curve[i] + f * (curve[i + 1] - curve[i])
    }
}

/// The GVS of one curve against one normal curve, deg (same unit as the curve): RMS of
/// the difference at the normal curve's samples. `None` when a sample is missing.
pub fn gait_variable_score(curve: &[f64; GRID_LEN], normal: &NormalCurve) -> Option<f64> {
    let mut sum = 0.0;
    for (p, m) in normal.pct().iter().zip(normal.mean()) {
        let d = curve_at(curve, *p) - m;
        if !d.is_finite() {
            return None;
        }
        sum += d * d;
    }
    Some((sum / normal.pct().len() as f64).sqrt())
}

/// RMS of a set of scores.
fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

/// One leg's GVS and GPS.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegScores {
    /// GVS per variable of [`GPS_VARIABLES`], deg; `None` where the leg lacks the
    /// variable (a column the kinematics do not have).
    gvs: [Option<f64>; 9],
}

impl LegScores {
    /// The nine GVS of a leg's trial-averaged curves against `set`. A variable the set
    /// does not have is an error naming it.
    pub fn compute(curves: &LegCurves, set: &NormativeSet) -> Result<LegScores> {
        let mut gvs = [None; 9];
        for (g, column) in gvs.iter_mut().zip(GPS_VARIABLES) {
            let normal = set.require(column)?;
            *g = gait_variable_score(curves.column(column), normal);
        }
        Ok(LegScores { gvs })
    }

    /// From nine GVS already computed (deg), in [`GPS_VARIABLES`] order.
    pub fn from_gvs(gvs: [Option<f64>; 9]) -> LegScores {
        LegScores { gvs }
    }

    /// The GVS of `column`, deg; `None` for a column not among [`GPS_VARIABLES`] or one
    /// the leg lacks.
    pub fn gvs(&self, column: Column) -> Option<f64> {
        let i = GPS_VARIABLES.iter().position(|c| *c == column)?;
        self.gvs[i]
    }

    /// The nine GVS in [`GPS_VARIABLES`] order.
    pub fn all_gvs(&self) -> &[Option<f64>; 9] {
        &self.gvs
    }

    /// The leg's GPS, deg: RMS of its nine GVS; `None` when one is missing.
    pub fn gps(&self) -> Option<f64> {
        let v: Option<Vec<f64>> = self.gvs.iter().copied().collect();
        v.map(|v| rms(&v))
    }
}

/// Both legs of one visit: the Movement Analysis Profile.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MovementAnalysisProfile {
    /// The left leg's scores.
    pub left: LegScores,
    /// The right leg's scores.
    pub right: LegScores,
}

impl MovementAnalysisProfile {
    /// The overall GPS, deg: RMS of the left leg's nine GVS and the right leg's six
    /// non-pelvic ones (15 values); `None` when one is missing.
    pub fn overall_gps(&self) -> Option<f64> {
        let mut v = Vec::with_capacity(15);
        for g in self.left.gvs.iter().chain(&self.right.gvs[PELVIC..]) {
            v.push((*g)?);
        }
        Some(rms(&v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normative::NormativeTable;
    use std::path::Path;

    #[test]
    fn gvs_of_a_constant_offset_is_the_offset() {
        // Normal curve 0 at 0 and 100 %; a curve 3 deg above it everywhere.
        let set = NormativeTable::parse(
            "speed,variable,cycle_pct,mean,sd\nS,knee_flexion,0,0,1\nS,knee_flexion,50,10,1\nS,knee_flexion,100,0,1\n",
            Path::new("t.csv"),
            "t",
        )
        .unwrap()
        .at_speed("S")
        .unwrap();
        let normal = set.column(Column::KneeFlexion).unwrap();
        let mut curve = [0.0; GRID_LEN];
        for (k, c) in curve.iter_mut().enumerate() {
            // The normal curve, linear 0 → 10 → 0, plus 3.
            let x = k as f64;
            *c = 3.0
                + if x <= 50.0 {
                    x / 5.0
                } else {
                    (100.0 - x) / 5.0
                };
        }
        let g = gait_variable_score(&curve, normal).unwrap();
        assert!((g - 3.0).abs() < 1e-12, "{g}");
        curve[50] = f64::NAN;
        assert_eq!(gait_variable_score(&curve, normal), None);
    }

    #[test]
    fn gps_and_overall_gps_are_rms_of_nine_and_fifteen() {
        let left = LegScores::from_gvs([Some(1.0); 9]);
        let right = LegScores::from_gvs([
            Some(10.0),
            Some(10.0),
            Some(10.0),
            Some(2.0),
            Some(2.0),
            Some(2.0),
            Some(2.0),
            Some(2.0),
            Some(2.0),
        ]);
        assert!((left.gps().unwrap() - 1.0).abs() < 1e-12);
        // sqrt((3·100 + 6·4)/9) = sqrt(36)
        assert!((right.gps().unwrap() - 6.0).abs() < 1e-12);
        // Right pelvis left out: sqrt((9·1 + 6·4)/15) = sqrt(33/15)
        let map = MovementAnalysisProfile { left, right };
        assert!((map.overall_gps().unwrap() - (33.0f64 / 15.0).sqrt()).abs() < 1e-12);
        let mut gvs = [Some(1.0); 9];
        gvs[4] = None;
        assert_eq!(LegScores::from_gvs(gvs).gps(), None);
    }

    #[test]
    fn curve_at_interpolates_between_samples() {
        let mut c = [0.0; GRID_LEN];
        for (k, v) in c.iter_mut().enumerate() {
            *v = (k * k) as f64;
        }
        assert_eq!(curve_at(&c, 4.0), 16.0);
        assert!((curve_at(&c, 4.5) - 20.5).abs() < 1e-12);
        assert_eq!(curve_at(&c, 100.0), 10000.0);
    }
}

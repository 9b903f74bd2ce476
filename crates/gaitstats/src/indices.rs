//! Gait indices against a normative set: the Gait Variable Score (GVS) of each of the
//! nine Plug-in Gait variables, the Gait Profile Score (GPS) of a leg, the overall GPS
//! of both legs and the Movement Analysis Profile (MAP) that shows them, as defined by
//! Baker R, McGinley JL, Schwartz MH, Beynon S, Rozumalski A, Graham HK, Tirosh O.
//! The Gait Profile Score and Movement Analysis Profile. Gait Posture 30 (2009) 265–269.
//!
//! - GVS of variable *i* in one gait cycle (trial) *k*: `sqrt( (1/T) Σ_t (x_ik,t −
//!   x̄ref_i,t)² )`, deg, over the normative set's T samples (51 for the shipped table:
//!   0, 2, …, 100 % of the cycle; 101 for a Visual3D norm), *x* the cycle's curve
//!   (linear between its 1 % samples where a normative sample falls between them),
//!   *x̄ref* the normative mean.
//! - GPS of a cycle: `sqrt( (1/9) Σ_i GVS_ik² )` over its nine GVS.
//! - A leg's GVS and GPS are the **means over its cycles** of the cycles' GVS and GPS
//!   ("the RMS difference between a specific gait trial and the averaged data", Baker
//!   et al. 2009; Visual3D reports the same mean, and the mean of the logarithms of the
//!   GPS: [`LegScores::gps_ln`]). The scores of the leg's trial-averaged curve, which
//!   gaitkit gave before and which are smaller (the mean curve is smoother than each
//!   cycle), stay available: [`LegScores::gvs_mean_curve`], [`LegScores::gps_mean_curve`].
//! - Overall GPS: the mean over both legs' cycles of each cycle's GPS (Visual3D's
//!   `Overall_GPS`). The 15-GVS RMS of Baker et al. (the pelvis counted once, from the
//!   left) needs a left and a right cycle of one stride, which a table of cycles per leg
//!   does not pair; on the trial-averaged curves it stays
//!   [`MovementAnalysisProfile::overall_gps_mean_curve`].
//! - MAP: the nine GVS of each leg with each leg's GPS and the overall GPS.
//!
//! The minimal clinically important difference of the GPS is 1.6° (Baker R, McGinley JL,
//! Schwartz M, Thomason P, Rodda J, Graham HK. The minimal clinically important
//! difference for the Gait Profile Score. Gait Posture 35 (2012) 612–615):
//! [`GPS_MCID_DEG`].
//!
//! Both the curves and the normative set are in Plug-in Gait signs (the kinematics
//! table's), so the scores do not depend on the paper's sign convention.
//!
//! The cycles are scored as the kinematics are read ([`TrialScoring`], given by
//! [`crate::ReadOptions::with_trial_scores`]; the default options score against the
//! shipped set at its default speed), so that a cohort's trials need not be kept.

use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::ingest::kinematics::{LegCurves, GRID_LEN};
use crate::normative::{NormalCurve, NormativeSet, NormativeTable, DEFAULT_SPEED};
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

/// The mean of the values there are; `None` without one.
fn mean_of(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values.flatten() {
        sum += v;
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

/// A cycle's nine GVS, [`GPS_VARIABLES`] order; `None` where the cycle lacks the
/// variable (or a sample of it).
pub type CycleGvs = [Option<f64>; 9];

/// The GPS of one cycle: RMS of its nine GVS; `None` when one is missing.
pub fn cycle_gps(gvs: &CycleGvs) -> Option<f64> {
    let v: Option<Vec<f64>> = gvs.iter().copied().collect();
    v.map(|v| rms(&v))
}

/// What each cycle is scored against as the kinematics are read: the nine normal
/// curves of a normative set, and the set's name and file, so that the scores are
/// used only against that set.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialScoring {
    label: String,
    path: PathBuf,
    normals: [Option<NormalCurve>; 9],
    /// Each normal curve's samples as [`curve_at`] takes them, found once: a cycle is
    /// then scored without a `floor` per sample (the same arithmetic, so the same bits).
    samples: [Option<Vec<Sample>>; 9],
}

/// Where [`curve_at`] reads a curve for one normal sample: index, fraction (0: the
/// sample itself) and the normal mean there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    i: usize,
    f: f64,
    mean: f64,
}

impl Sample {
    fn of(normal: &NormalCurve) -> Vec<Sample> {
        normal
            .pct()
            .iter()
            .zip(normal.mean())
            .map(|(p, m)| {
                let pct = p.clamp(0.0, 100.0);
                let i = (pct.floor() as usize).min(GRID_LEN - 1);
                Sample {
                    i,
                    f: pct - i as f64,
                    mean: *m,
                }
            })
            .collect()
    }

    /// [`curve_at`] at this sample.
    #[inline]
    fn at(&self, curve: &[f64; GRID_LEN]) -> f64 {
        if self.f == 0.0 {
            curve[self.i]
        } else {
            curve[self.i] + self.f * (curve[self.i + 1] - curve[self.i])
        }
    }
}

/// [`gait_variable_score`] from the samples of [`Sample::of`].
fn score_samples(curve: &[f64; GRID_LEN], samples: &[Sample]) -> Option<f64> {
    let (mut sum, mut finite) = (0.0, true);
    for s in samples {
        let d = s.at(curve) - s.mean;
        // No branch per sample: a missing sample leaves the score missing.
        finite &= d.is_finite();
        sum += d * d;
    }
    finite.then(|| (sum / samples.len() as f64).sqrt())
}

impl TrialScoring {
    /// The nine normal curves of `set` (a variable it lacks: no score, and an error
    /// once the leg's scores are asked for).
    pub fn new(set: &NormativeSet) -> TrialScoring {
        TrialScoring {
            label: set.label(),
            path: set.path().to_path_buf(),
            normals: GPS_VARIABLES.map(|c| set.column(c).cloned()),
            samples: GPS_VARIABLES.map(|c| set.column(c).map(Sample::of)),
        }
    }

    /// The shipped set at its default speed (Schwartz et al. 2008, `Free`), built once.
    pub fn shipped() -> Option<Arc<TrialScoring>> {
        static SHIPPED: OnceLock<Option<Arc<TrialScoring>>> = OnceLock::new();
        SHIPPED
            .get_or_init(|| {
                NormativeTable::schwartz2008()
                    .and_then(|t| t.at_speed(DEFAULT_SPEED))
                    .ok()
                    .map(|s| Arc::new(TrialScoring::new(&s)))
            })
            .clone()
    }

    /// Whether these are `set`'s curves.
    pub fn is_of(&self, set: &NormativeSet) -> bool {
        self.label == set.label()
            && self.path == set.path()
            && GPS_VARIABLES
                .iter()
                .zip(&self.normals)
                .all(|(c, n)| n.as_ref() == set.column(*c))
    }

    /// The name of the set ([`NormativeSet::label`]).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// One cycle's nine GVS; `curve(column)` gives the cycle's curve of a column (NaN
    /// where missing).
    pub fn score<'a>(&self, curve: impl Fn(Column) -> &'a [f64; GRID_LEN]) -> CycleGvs {
        let mut out = [None; 9];
        for ((o, c), n) in out.iter_mut().zip(GPS_VARIABLES).zip(&self.samples) {
            *o = n.as_ref().and_then(|n| score_samples(curve(c), n));
        }
        out
    }
}

/// One leg's GVS and GPS: each cycle's, and those of the trial-averaged curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegScores {
    /// Per cycle (trial, in file order), its nine GVS in [`GPS_VARIABLES`] order, deg.
    cycles: Vec<CycleGvs>,
    /// The nine GVS of the trial-averaged curve, deg.
    mean_curve: CycleGvs,
}

impl LegScores {
    /// The scores of a leg against `set`: each cycle's from the trials' curves when the
    /// kinematics were read with them, else from the per-cycle scores the read made
    /// against the same set ([`crate::ReadOptions::with_trial_scores`]); and the
    /// trial-averaged curve's. A variable the set does not have is an error naming it;
    /// so is a read that scored against another set (naming both).
    pub fn compute(curves: &LegCurves, set: &NormativeSet) -> Result<LegScores> {
        let mut mean_curve = [None; 9];
        for (g, column) in mean_curve.iter_mut().zip(GPS_VARIABLES) {
            let normal = set.require(column)?;
            *g = gait_variable_score(curves.column(column), normal);
        }
        let cycles = if let Some(trials) = curves.trial_curves() {
            let scoring = TrialScoring::new(set);
            trials
                .iter()
                .map(|t| scoring.score(|c| t.column(c)))
                .collect()
        } else {
            match curves.trial_scores() {
                Some((scoring, scores)) if scoring.is_of(set) => scores.to_vec(),
                other => {
                    return Err(Error::Input {
                        path: set.path().to_path_buf(),
                        row: None,
                        column: None,
                        value: None,
                        reason: format!(
                            "the per-cycle scores of leg {} against {} need the kinematics read scored against that set ({})",
                            curves.key(),
                            set.label(),
                            match other {
                                Some((s, _)) => format!("they were scored against {}", s.label()),
                                None => "they were read without scores".to_owned(),
                            }
                        ),
                    })
                }
            }
        };
        Ok(LegScores { cycles, mean_curve })
    }

    /// From cycles' GVS already computed (deg, [`GPS_VARIABLES`] order) and the
    /// trial-averaged curve's.
    pub fn from_cycles(cycles: Vec<CycleGvs>, mean_curve: CycleGvs) -> LegScores {
        LegScores { cycles, mean_curve }
    }

    /// From nine GVS of a single cycle (deg): its own trial-averaged curve.
    pub fn from_gvs(gvs: CycleGvs) -> LegScores {
        LegScores {
            cycles: vec![gvs],
            mean_curve: gvs,
        }
    }

    /// The GVS of `column`, deg: the mean over the cycles that have it; `None` for a
    /// column not among [`GPS_VARIABLES`] or one no cycle has.
    pub fn gvs(&self, column: Column) -> Option<f64> {
        let i = GPS_VARIABLES.iter().position(|c| *c == column)?;
        mean_of(self.cycles.iter().map(|g| g[i]))
    }

    /// The nine GVS (means over the cycles) in [`GPS_VARIABLES`] order.
    pub fn all_gvs(&self) -> [Option<f64>; 9] {
        GPS_VARIABLES.map(|c| self.gvs(c))
    }

    /// Each cycle's nine GVS, in file order.
    pub fn cycles(&self) -> &[CycleGvs] {
        &self.cycles
    }

    /// Each cycle's GPS (`None` for a cycle missing one of the nine variables).
    pub fn cycle_gps(&self) -> impl Iterator<Item = Option<f64>> + '_ {
        self.cycles.iter().map(cycle_gps)
    }

    /// The leg's GPS, deg: the mean over its cycles of each cycle's GPS (cycles with
    /// all nine variables); `None` when no cycle has them.
    pub fn gps(&self) -> Option<f64> {
        mean_of(self.cycle_gps())
    }

    /// The mean over the cycles of ln GPS (ln deg), as Visual3D prints beside the mean:
    /// the GPS is skewed, its logarithm nearly normal.
    pub fn gps_ln(&self) -> Option<f64> {
        mean_of(self.cycle_gps().map(|g| g.map(f64::ln)))
    }

    /// The GVS of `column` on the leg's trial-averaged curve, deg (gaitkit's score
    /// before the per-cycle one).
    pub fn gvs_mean_curve(&self, column: Column) -> Option<f64> {
        let i = GPS_VARIABLES.iter().position(|c| *c == column)?;
        self.mean_curve[i]
    }

    /// The GPS of the leg's trial-averaged curve, deg: RMS of its nine GVS.
    pub fn gps_mean_curve(&self) -> Option<f64> {
        cycle_gps(&self.mean_curve)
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

/// How many of [`GPS_VARIABLES`] are the pelvis' (the first three).
const PELVIC: usize = 3;

impl MovementAnalysisProfile {
    /// The overall GPS, deg: the mean over both legs' cycles of each cycle's GPS
    /// (Visual3D's `Overall_GPS`); `None` when neither leg has a complete cycle.
    pub fn overall_gps(&self) -> Option<f64> {
        mean_of(self.left.cycle_gps().chain(self.right.cycle_gps()))
    }

    /// The overall GPS of the trial-averaged curves, deg (Baker et al.'s 15 GVS: the
    /// left leg's nine and the right leg's six non-pelvic ones); `None` when one is
    /// missing.
    pub fn overall_gps_mean_curve(&self) -> Option<f64> {
        let mut v = Vec::with_capacity(15);
        for g in self
            .left
            .mean_curve
            .iter()
            .chain(&self.right.mean_curve[PELVIC..])
        {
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
        assert!((map.overall_gps_mean_curve().unwrap() - (33.0f64 / 15.0).sqrt()).abs() < 1e-12);
        // Per cycle: the mean of the two cycles' GPS, (1 + 6) / 2.
        assert!((map.overall_gps().unwrap() - 3.5).abs() < 1e-12);
        let mut gvs = [Some(1.0); 9];
        gvs[4] = None;
        assert_eq!(LegScores::from_gvs(gvs).gps(), None);
    }

    /// A leg's GVS and GPS are the means over its cycles (not the scores of the mean
    /// curve), and `gps_ln` the mean of ln GPS.
    #[test]
    fn leg_scores_are_means_over_cycles() {
        let s = LegScores::from_cycles(
            vec![
                [Some(1.0); 9],
                [Some(3.0); 9],
                [Some(2.0), None, None, None, None, None, None, None, None],
            ],
            [Some(1.5); 9],
        );
        assert!((s.gvs(Column::PelvisTilt).unwrap() - 2.0).abs() < 1e-12);
        assert!((s.gvs(Column::HipFlexion).unwrap() - 2.0).abs() < 1e-12);
        // The third cycle has no GPS: mean of 1 and 3; ln mean (ln 1 + ln 3) / 2.
        assert!((s.gps().unwrap() - 2.0).abs() < 1e-12);
        assert!((s.gps_ln().unwrap() - 3f64.ln() / 2.0).abs() < 1e-12);
        assert_eq!(s.gps_mean_curve(), Some(1.5));
        assert_eq!(s.gvs_mean_curve(Column::KneeFlexion), Some(1.5));
        assert_eq!(LegScores::from_cycles(Vec::new(), [None; 9]).gps(), None);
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

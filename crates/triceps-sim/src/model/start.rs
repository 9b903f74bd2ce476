//! Start configurations: a posture's joint angles set on both legs, the body placed
//! so that the simulated foot's lowest sole corner touches the floor, and a swing
//! foot that would start below the floor lifted by the least extra flexion of its
//! hip and knee, in the ratio of the swing leg's own.
//!
//! The lift: the swing leg's hip and knee flexion (h, k) become (h·(1 + t),
//! k·(1 + t)) — the ankle as the posture file says (`sole_level` is recomputed for
//! the new hip and knee) — with the least t ≥ 0 that puts the swing foot's lowest
//! sole corner on the floor. t is scanned upwards in steps of
//! [`SWING_LIFT_SCAN_STEP`] up to [`SWING_LIFT_MAX`] and the first step that clears
//! the floor is bisected to the crossing, so the lifted corner touches Z = 0 (to
//! about 1e-15 m). A posture whose swing foot does not penetrate is left exactly as
//! it is (the shipped postures at the defaults).

use nalgebra::{DVector, Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
use crate::posture::OtherLeg;

/// Numerical slack for "touches the floor" (m): a contact point up to this far
/// below Z = 0 counts as on the floor.
pub const START_CONTACT_SLACK_M: f64 = 1e-12;

/// Step of the lift's scan: a fraction of the swing leg's own hip and knee flexion
/// (1/128: 0.16° of hip and 0.39° of knee flexion for the shipped 20°/50°, about
/// 1 mm of foot height).
pub const SWING_LIFT_SCAN_STEP: f64 = 1.0 / 128.0;

/// The largest lift tried, as a fraction of the swing leg's own flexion (1: the
/// swing leg's hip and knee flexion at most doubled). A swing foot that this does
/// not clear is an error of the run ([`SimError::StartPenetrates`]).
pub const SWING_LIFT_MAX: f64 = 1.0;

/// Bisections of the scan step that clears the floor (2⁻⁶⁰ of a step).
const SWING_LIFT_BISECTIONS: usize = 60;

/// How a swing leg that would start below the floor was lifted
/// ([`Model::start`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SwingLift {
    /// Hip flexion added to the swing leg's (deg).
    pub hip_flexion_deg: f64,
    /// Knee flexion added to the swing leg's (deg).
    pub knee_flexion_deg: f64,
    /// How far the swing foot's lowest sole corner was below the floor before the
    /// lift (m).
    pub penetration_m: f64,
}

/// A start configuration: the coordinates, and the swing leg's lift if it needed one.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The generalised coordinates at t = 0.
    pub coordinates: DVector<f64>,
    /// The lift of the swing leg, when its foot would have started below the floor.
    pub swing_lift: Option<SwingLift>,
}

impl Model {
    /// The ankle angle (θ, rad, + plantarflexion) that levels the sole of the foot
    /// below `shank` whose lab orientation is `r_shank`.
    fn sole_level_angle(&self, foot: usize, r_shank: &Matrix3<f64>) -> f64 {
        let a = r_shank * self.mb.joints()[foot].rest.matrix();
        // f = A (cos θ, 0, −sin θ): f_z = A20 cos θ − A22 sin θ = 0.
        let mut th = a[(2, 0)].atan2(a[(2, 2)]);
        let fx = a[(0, 0)] * th.cos() - a[(0, 2)] * th.sin();
        if fx < 0.0 {
            th += std::f64::consts::PI;
        }
        th
    }

    fn set_leg(&self, q: &mut DVector<f64>, side: Side, leg: &LegAngles) {
        let (thigh, shank, foot) = leg_bodies(side);
        let hip = Rotation3::from_axis_angle(&Vector3::y_axis(), -leg.hip_flexion_deg.to_radians());
        let uq = nalgebra::UnitQuaternion::from_rotation_matrix(&hip);
        let o = self.mb.q_offset(thigh);
        q[o] = uq.w;
        q[o + 1] = uq.i;
        q[o + 2] = uq.j;
        q[o + 3] = uq.k;
        q[self.mb.q_offset(shank)] = leg.knee_flexion_deg.to_radians();
        q[self.mb.q_offset(foot)] = match leg.ankle {
            AnkleSetting::DorsiflexionDeg(d) => -d.to_radians(),
            AnkleSetting::SoleLevel => {
                // Pelvis level and upright: the shank's lab orientation is the
                // product of the hip and knee rotations.
                let r_sh = hip.matrix()
                    * Rotation3::from_axis_angle(
                        &Vector3::y_axis(),
                        leg.knee_flexion_deg.to_radians(),
                    )
                    .matrix();
                self.sole_level_angle(foot, &r_sh)
            }
        };
    }

    /// The height (m) of the lowest sole corner of `foot` at coordinates `q`.
    fn lowest_corner(&self, q: &DVector<f64>, foot: usize, k: &mut BodyKinematics) -> f64 {
        let v = vec![0.0; self.mb.nv()];
        self.mb.kinematics(q.as_slice(), &v, k);
        self.contacts
            .iter()
            .filter(|c| c.body == foot)
            .map(|c| self.mb.point(k, c.body, &c.local).z)
            .fold(f64::INFINITY, f64::min)
    }

    /// The start coordinates of `posture` with the simulated leg on `side`
    /// ([`Model::start`] without the lift's report).
    pub fn start_coordinates(
        &self,
        posture: &Posture,
        side: Side,
    ) -> Result<DVector<f64>, SimError> {
        self.start(posture, side).map(|s| s.coordinates)
    }

    /// The start configuration of `posture` with the simulated leg on `side`: placed
    /// so that the simulated foot's lowest contact point is at Z = 0; a swing foot
    /// that would start below the floor is lifted (the module docs give the rule)
    /// and the lift reported. Errors if a contact point still starts below the
    /// floor (a swing leg without flexion to scale, or one the largest lift does not
    /// clear).
    pub fn start(&self, posture: &Posture, side: Side) -> Result<Start, SimError> {
        let p = &self.params;
        let mut q = self.mb.neutral_q();
        q[self.mb.q_offset(index::TRUNK) + 4] = p.pelvis_trunk_gap_m;
        q[self.mb.q_offset(index::HEAD) + 4] = p.trunk_head_gap_m;
        self.set_leg(&mut q, side, &posture.simulated);
        self.set_leg(&mut q, side.opposite(), &posture.other);
        let mut k = self.mb.kinematics_buffer();
        let (_, _, foot) = leg_bodies(side);
        q[2] = -self.lowest_corner(&q, foot, &mut k);
        let mut swing_lift = None;
        if posture.other_leg == OtherLeg::Swing {
            let (_, _, swing_foot) = leg_bodies(side.opposite());
            let depth = -self.lowest_corner(&q, swing_foot, &mut k);
            if depth > START_CONTACT_SLACK_M {
                swing_lift = self.lift_swing_leg(&mut q, side.opposite(), &posture.other, depth);
            }
        }
        let v = vec![0.0; self.mb.nv()];
        self.mb.kinematics(q.as_slice(), &v, &mut k);
        for (i, c) in self.contacts.iter().enumerate() {
            let zc = self.mb.point(&k, c.body, &c.local).z;
            if zc < -START_CONTACT_SLACK_M {
                return Err(SimError::StartPenetrates {
                    posture: posture.name.clone(),
                    body: self.mb.bodies()[c.body].name.clone(),
                    point: i % 4,
                    depth_m: -zc,
                });
            }
        }
        Ok(Start {
            coordinates: q,
            swing_lift,
        })
    }

    /// Lifts the swing leg on `side` (angles `leg`, its foot `depth` m below the
    /// floor) by the least scale 1 + t of its hip and knee flexion that puts its
    /// lowest sole corner on the floor, and sets it in `q`; `None` (q unchanged)
    /// when no t up to [`SWING_LIFT_MAX`] does, or the leg has no flexion to scale.
    fn lift_swing_leg(
        &self,
        q: &mut DVector<f64>,
        side: Side,
        leg: &LegAngles,
        depth: f64,
    ) -> Option<SwingLift> {
        if leg.hip_flexion_deg == 0.0 && leg.knee_flexion_deg == 0.0 {
            return None;
        }
        let (_, _, foot) = leg_bodies(side);
        let scaled = |t: f64| LegAngles {
            hip_flexion_deg: leg.hip_flexion_deg * (1.0 + t),
            knee_flexion_deg: leg.knee_flexion_deg * (1.0 + t),
            ankle: leg.ankle,
        };
        let mut trial = q.clone();
        let mut k = self.mb.kinematics_buffer();
        let mut clears = |t: f64| {
            self.set_leg(&mut trial, side, &scaled(t));
            self.lowest_corner(&trial, foot, &mut k) >= 0.0
        };
        let steps = (SWING_LIFT_MAX / SWING_LIFT_SCAN_STEP).round() as usize;
        let first = (1..=steps).find(|&i| clears(i as f64 * SWING_LIFT_SCAN_STEP))?;
        let (mut lo, mut hi) = (
            (first - 1) as f64 * SWING_LIFT_SCAN_STEP,
            first as f64 * SWING_LIFT_SCAN_STEP,
        );
        for _ in 0..SWING_LIFT_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if clears(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.set_leg(q, side, &scaled(hi));
        Some(SwingLift {
            hip_flexion_deg: leg.hip_flexion_deg * hi,
            knee_flexion_deg: leg.knee_flexion_deg * hi,
            penetration_m: depth,
        })
    }
}

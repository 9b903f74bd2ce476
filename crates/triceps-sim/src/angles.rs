//! The reported angles: Cardan decompositions in the paper's signs.
//!
//! Every rotation is decomposed as a Cardan sequence about the mediolateral axis
//! (Y), then the anteroposterior (X′), then the long axis (Z″):
//! `R = R_y(a)·R_x(b)·R_z(c)`, so `b = asin(−R₁₂)`, `a = atan2(R₀₂, R₂₂)`,
//! `c = atan2(R₁₀, R₁₁)`. With lab X forward, Y left, Z up:
//!
//! | angle | rotation | sign (+) | right side | left side |
//! |---|---|---|---|---|
//! | pelvic anterior tilt | lab → pelvis, a | top forward | a | a |
//! | pelvic obliquity | lab → pelvis, b | simulated side up | −b | b |
//! | pelvic retraction | lab → pelvis, c | simulated side back | −c | c |
//! | hip extension | pelvis → thigh, a | knee back | a | a |
//! | hip adduction | pelvis → thigh, b | knee medial | b | −b |
//! | hip internal rotation | pelvis → thigh, c | toes medial | c | −c |
//! | knee extension | thigh → shank, a | | −a | −a |
//! | ankle plantarflexion | (shank·toe-out) → foot, a | toes down | a | a |
//!
//! The thigh's frame is parallel to the pelvis's in neutral standing (the 5° valgus
//! is in the thigh's geometry), so all hip angles are 0 there. Foot inclination is
//! the pitch of the sole's heel-to-toe axis f against the floor, heel up +:
//! `atan2(−f_z, s·|f_h|)`, s the sign of f's horizontal part against the start heading.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use crate::muscle::Side;

/// Cardan angles (a, b, c) of `R = R_y(a)·R_x(b)·R_z(c)` (rad).
pub fn cardan_yxz(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let b = (-r[(1, 2)]).clamp(-1.0, 1.0).asin();
    let a = r[(0, 2)].atan2(r[(2, 2)]);
    let c = r[(1, 0)].atan2(r[(1, 1)]);
    (a, b, c)
}

/// The nine reported angles (deg), in the paper's signs (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Angles {
    /// Pelvic obliquity (deg): lab → pelvis Cardan angle b about the anteroposterior
    /// axis, + when the simulated side's hip rises.
    pub pelvic_obliquity: f64,
    /// Pelvic anterior tilt (deg): lab → pelvis Cardan angle a about the mediolateral
    /// axis, + when the top of the pelvis tips forward.
    pub pelvic_anterior_tilt: f64,
    /// Pelvic retraction (deg): lab → pelvis Cardan angle c about the long axis,
    /// + when the simulated side moves back (external rotation of that side).
    pub pelvic_retraction: f64,
    /// Hip adduction (deg): pelvis → thigh Cardan angle b, + when the knee moves medially.
    pub hip_adduction: f64,
    /// Hip extension (deg): pelvis → thigh Cardan angle a, + when the knee moves back.
    pub hip_extension: f64,
    /// Hip internal rotation (deg): pelvis → thigh Cardan angle c, + when the toes turn
    /// medially.
    pub hip_internal_rotation: f64,
    /// Knee extension (deg): minus the thigh → shank Cardan angle a (flexion), so 0 when
    /// straight and negative when flexed.
    pub knee_extension: f64,
    /// Ankle plantarflexion (deg): angle of the foot about the ankle axis from its
    /// neutral (toe-out) orientation in the shank, + toes down.
    pub ankle_plantarflexion: f64,
    /// Foot inclination (deg): pitch of the sole's heel-to-toe axis against the floor,
    /// heel up +, as a directed angle that passes 90° without folding.
    pub foot_inclination: f64,
}

/// Change of the nine angles from the start (deg), same fields and signs as [`Angles`].
pub type Changes = Angles;

impl Angles {
    /// Field names in report order.
    pub const NAMES: [&'static str; 9] = [
        "pelvic_obliquity",
        "pelvic_anterior_tilt",
        "pelvic_retraction",
        "hip_adduction",
        "hip_extension",
        "hip_internal_rotation",
        "knee_extension",
        "ankle_plantarflexion",
        "foot_inclination",
    ];

    /// Values in the order of [`Angles::NAMES`].
    pub fn values(&self) -> [f64; 9] {
        [
            self.pelvic_obliquity,
            self.pelvic_anterior_tilt,
            self.pelvic_retraction,
            self.hip_adduction,
            self.hip_extension,
            self.hip_internal_rotation,
            self.knee_extension,
            self.ankle_plantarflexion,
            self.foot_inclination,
        ]
    }

    /// `self − start`, field by field.
    pub fn minus(&self, start: &Angles) -> Changes {
        Angles {
            pelvic_obliquity: self.pelvic_obliquity - start.pelvic_obliquity,
            pelvic_anterior_tilt: self.pelvic_anterior_tilt - start.pelvic_anterior_tilt,
            pelvic_retraction: self.pelvic_retraction - start.pelvic_retraction,
            hip_adduction: self.hip_adduction - start.hip_adduction,
            hip_extension: self.hip_extension - start.hip_extension,
            hip_internal_rotation: self.hip_internal_rotation - start.hip_internal_rotation,
            knee_extension: self.knee_extension - start.knee_extension,
            ankle_plantarflexion: self.ankle_plantarflexion - start.ankle_plantarflexion,
            foot_inclination: self.foot_inclination - start.foot_inclination,
        }
    }

    /// Largest absolute difference to `other` over the nine angles (deg).
    pub fn max_abs_difference(&self, other: &Angles) -> f64 {
        self.values()
            .iter()
            .zip(other.values().iter())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

/// Lab orientations of the four bodies the angles are read from.
#[derive(Debug, Clone, Copy)]
pub struct LegFrames {
    /// Pelvis orientation (body → lab rotation).
    pub pelvis: Matrix3<f64>,
    /// Simulated-side thigh orientation (body → lab rotation).
    pub thigh: Matrix3<f64>,
    /// Simulated-side shank orientation (body → lab rotation).
    pub shank: Matrix3<f64>,
    /// Simulated-side foot orientation (body → lab rotation); its X is the
    /// heel-to-toe axis.
    pub foot: Matrix3<f64>,
    /// The ankle joint's neutral orientation in the shank frame (the toe-out).
    pub ankle_rest: Matrix3<f64>,
}

/// The heel-to-toe axis of the foot (lab), the foot frame's X.
pub fn foot_axis(foot: &Matrix3<f64>) -> Vector3<f64> {
    foot.column(0).into_owned()
}

/// The horizontal heading of the foot (unit, lab), for the foot inclination's sign.
pub fn heading(foot: &Matrix3<f64>) -> Vector3<f64> {
    let f = foot_axis(foot);
    let h = Vector3::new(f.x, f.y, 0.0);
    let n = h.norm();
    if n > 0.0 {
        h / n
    } else {
        Vector3::x()
    }
}

/// The nine angles (deg) of `frames` for the simulated `side`; `start_heading` is
/// the foot's horizontal heading at the start.
pub fn reported(frames: &LegFrames, side: Side, start_heading: &Vector3<f64>) -> Angles {
    let m = match side {
        Side::Right => -1.0,
        Side::Left => 1.0,
    };
    let (pa, pb, pc) = cardan_yxz(&frames.pelvis);
    let (ha, hb, hc) = cardan_yxz(&(frames.pelvis.transpose() * frames.thigh));
    let (ka, _, _) = cardan_yxz(&(frames.thigh.transpose() * frames.shank));
    let (aa, _, _) =
        cardan_yxz(&(frames.ankle_rest.transpose() * frames.shank.transpose() * frames.foot));
    let f = foot_axis(&frames.foot);
    let fh = Vector3::new(f.x, f.y, 0.0);
    let s = if fh.dot(start_heading) < 0.0 {
        -1.0
    } else {
        1.0
    };
    let incl = (-f.z).atan2(s * fh.norm());
    Angles {
        pelvic_obliquity: (m * pb).to_degrees(),
        pelvic_anterior_tilt: pa.to_degrees(),
        pelvic_retraction: (m * pc).to_degrees(),
        hip_adduction: (-m * hb).to_degrees(),
        hip_extension: ha.to_degrees(),
        hip_internal_rotation: (-m * hc).to_degrees(),
        knee_extension: (-ka).to_degrees(),
        ankle_plantarflexion: aa.to_degrees(),
        foot_inclination: incl.to_degrees(),
    }
}

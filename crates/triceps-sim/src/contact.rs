//! Unilateral ground contact with friction: a critically damped normal penalty and a
//! regularised Coulomb law at points of the soles.
//!
//! At a contact point x with penetration δ = −x_z > 0 and velocity u:
//!
//! ```text
//! N   = max(0, k·δ − c·u_z),          c = 2ζ·√(k·m_ref)
//! F_t = −μ·N · u_t / max(|u_t|, v_ε)   (linear below the slip speed v_ε, Coulomb above)
//! ```
//!
//! The floor never pulls (N ≥ 0), so contact is unilateral; with ζ = 1 the normal
//! response is critically damped and does not rebound.

use nalgebra::{DVector, Vector3};

use crate::multibody::{BodyKinematics, Multibody};

/// A point of a body that may touch the floor Z = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPoint {
    /// Index of the body (in the multibody's body order) the point is fixed to.
    pub body: usize,
    /// Body-frame position (m).
    pub local: Vector3<f64>,
}

/// The penalty contact law's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Normal stiffness per point (N/m).
    pub stiffness: f64,
    /// Normal damping per point (N·s/m).
    pub damping: f64,
    /// Friction coefficient μ.
    pub friction: f64,
    /// Slip speed of full friction (m/s).
    pub slip_velocity: f64,
}

impl ContactLaw {
    /// Add the floor's forces on all `points` to `qf`; returns the deepest
    /// penetration (m, 0 if none).
    pub fn apply(
        &self,
        mb: &Multibody,
        k: &BodyKinematics,
        points: &[ContactPoint],
        qf: &mut DVector<f64>,
    ) -> f64 {
        let mut deepest: f64 = 0.0;
        for p in points {
            let x = mb.point(k, p.body, &p.local);
            if x.z >= 0.0 {
                continue;
            }
            let depth = -x.z;
            deepest = deepest.max(depth);
            let u = mb.point_velocity(k, p.body, &x);
            let normal = (self.stiffness * depth - self.damping * u.z).max(0.0);
            if normal <= 0.0 {
                continue;
            }
            let ut = Vector3::new(u.x, u.y, 0.0);
            let speed = ut.norm();
            let ft = -ut * (self.friction * normal / speed.max(self.slip_velocity));
            let f = Vector3::new(ft.x, ft.y, normal);
            mb.add_point_force(k, p.body, &x, &f, qf);
        }
        deepest
    }

    /// [`ContactLaw::apply`] accumulating the floor's forces into the feet's wrenches
    /// (for [`Multibody::accelerations`]); returns the deepest penetration (m).
    pub fn add_wrenches(
        &self,
        mb: &Multibody,
        k: &mut BodyKinematics,
        points: &[ContactPoint],
    ) -> f64 {
        let mut deepest: f64 = 0.0;
        for p in points {
            let x = mb.point(k, p.body, &p.local);
            if x.z >= 0.0 {
                continue;
            }
            let depth = -x.z;
            deepest = deepest.max(depth);
            let u = mb.point_velocity(k, p.body, &x);
            let normal = (self.stiffness * depth - self.damping * u.z).max(0.0);
            if normal <= 0.0 {
                continue;
            }
            let speed = (u.x * u.x + u.y * u.y).sqrt();
            let s = -(self.friction * normal / speed.max(self.slip_velocity));
            let f = Vector3::new(u.x * s, u.y * s, normal);
            mb.add_body_force(k, p.body, &x, &f);
        }
        deepest
    }
}

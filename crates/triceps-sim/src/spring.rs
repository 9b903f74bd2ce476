//! Passive force elements: linear spring/dampers between two body points, the
//! torsional twist spring of the spine and neck, and unilateral joint stops.

use nalgebra::{DVector, Vector3};

use crate::multibody::{BodyKinematics, Multibody};

/// Whether a spring can push.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpringLaw {
    /// Pulls and pushes: F = k(L − L₀) + c·L̇.
    Linear,
    /// Only pulls: F = max(0, k(L − L₀) + c·L̇) (a muscle).
    TensionOnly,
}

/// A spring/damper between point `point_a` of body `body_a` and point `point_b` of
/// body `body_b` (body frames, m).
#[derive(Debug, Clone, PartialEq)]
pub struct SpringDamper {
    /// The first body.
    pub body_a: usize,
    /// Its attachment point (body frame, m).
    pub point_a: Vector3<f64>,
    /// The second body.
    pub body_b: usize,
    /// Its attachment point (body frame, m).
    pub point_b: Vector3<f64>,
    /// Stiffness (N/m).
    pub stiffness: f64,
    /// Damping (N·s/m).
    pub damping: f64,
    /// Natural length L₀ (m).
    pub natural_length: f64,
    /// How force follows length and speed.
    pub law: SpringLaw,
}

impl SpringDamper {
    /// Current length (m).
    pub fn length(&self, mb: &Multibody, k: &BodyKinematics) -> f64 {
        (mb.point(k, self.body_b, &self.point_b) - mb.point(k, self.body_a, &self.point_a)).norm()
    }

    /// Add the spring's generalised force to `qf`; returns its tension (N, + pulls).
    pub fn apply(&self, mb: &Multibody, k: &BodyKinematics, qf: &mut DVector<f64>) -> f64 {
        let xa = mb.point(k, self.body_a, &self.point_a);
        let xb = mb.point(k, self.body_b, &self.point_b);
        let d = xb - xa;
        let len = d.norm();
        if len <= 0.0 {
            return 0.0;
        }
        let u = d / len;
        let rate = u.dot(
            &(mb.point_velocity(k, self.body_b, &xb) - mb.point_velocity(k, self.body_a, &xa)),
        );
        let mut tension = self.stiffness * (len - self.natural_length) + self.damping * rate;
        if self.law == SpringLaw::TensionOnly {
            tension = tension.max(0.0);
        }
        let f = u * tension;
        mb.add_point_force(k, self.body_a, &xa, &f, qf);
        mb.add_point_force(k, self.body_b, &xb, &(-f), qf);
        tension
    }

    /// [`SpringDamper::apply`] accumulating the two point forces into the bodies'
    /// wrenches (for [`Multibody::accelerations`]); returns the tension (N).
    pub fn add_wrenches(&self, mb: &Multibody, k: &mut BodyKinematics) -> f64 {
        let xa = mb.point(k, self.body_a, &self.point_a);
        let xb = mb.point(k, self.body_b, &self.point_b);
        let d = xb - xa;
        let len = d.norm();
        if len <= 0.0 {
            return 0.0;
        }
        let u = d * (1.0 / len);
        let rate = u.dot(
            &(mb.point_velocity(k, self.body_b, &xb) - mb.point_velocity(k, self.body_a, &xa)),
        );
        let mut tension = self.stiffness * (len - self.natural_length) + self.damping * rate;
        if self.law == SpringLaw::TensionOnly {
            tension = tension.max(0.0);
        }
        let f = u * tension;
        mb.add_body_force(k, self.body_a, &xa, &f);
        mb.add_body_force(k, self.body_b, &xb, &(-f));
        tension
    }

    /// Stored elastic energy (J); exact for the undamped element.
    pub fn potential_energy(&self, mb: &Multibody, k: &BodyKinematics) -> f64 {
        let s = self.length(mb, k) - self.natural_length;
        match self.law {
            SpringLaw::Linear => 0.5 * self.stiffness * s * s,
            SpringLaw::TensionOnly => 0.5 * self.stiffness * s.max(0.0).powi(2),
        }
    }
}

/// A torsional spring/damper on the twist ψ of a spherical(-plus-slide) joint's
/// rotation about `axis` (child frame, unit): ψ = 2·atan2(v·a, |w|) for the joint
/// quaternion (w, v) — the twist of a swing–twist decomposition. The generalised
/// torque on the joint's three rotational velocities (child axes) is
/// −(kψ + cψ̇)·∂ψ̇/∂Ω, with ∂ψ̇/∂Ω = [w(w·a + a×v) + s·v]/(w² + s²), s = v·a: the
/// exact gradient of ½kψ², so the undamped spring conserves energy.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistSpring {
    /// The child body of the joint.
    pub body: usize,
    /// The twist axis (child frame, unit).
    pub axis: Vector3<f64>,
    /// N·m/rad.
    pub stiffness: f64,
    /// N·m·s/rad.
    pub damping: f64,
}

impl TwistSpring {
    fn twist(&self, mb: &Multibody, q: &[f64]) -> (f64, Vector3<f64>) {
        let o = mb.q_offset(self.body);
        let (mut w, mut v) = (q[o], Vector3::new(q[o + 1], q[o + 2], q[o + 3]));
        let n = (w * w + v.norm_squared()).sqrt();
        w /= n;
        v /= n;
        if w < 0.0 {
            w = -w;
            v = -v;
        }
        let a = self.axis;
        let s = v.dot(&a);
        let psi = 2.0 * s.atan2(w);
        let denom = w * w + s * s;
        let grad = if denom > 0.0 {
            (w * (w * a + a.cross(&v)) + v * s) / denom
        } else {
            Vector3::zeros()
        };
        (psi, grad)
    }

    /// Twist angle (rad).
    pub fn angle(&self, mb: &Multibody, q: &[f64]) -> f64 {
        self.twist(mb, q).0
    }

    /// Add the generalised torque to `qf`.
    pub fn apply(&self, mb: &Multibody, q: &[f64], v: &[f64], qf: &mut DVector<f64>) {
        let (psi, g) = self.twist(mb, q);
        let vo = mb.v_offset(self.body);
        let omega = Vector3::new(v[vo], v[vo + 1], v[vo + 2]);
        let rate = g.dot(&omega);
        let torque = -(self.stiffness * psi + self.damping * rate);
        for a in 0..3 {
            qf[vo + a] += torque * g[a];
        }
    }

    /// Stored energy ½kψ² (J).
    pub fn potential_energy(&self, mb: &Multibody, q: &[f64]) -> f64 {
        let psi = self.angle(mb, q);
        0.5 * self.stiffness * psi * psi
    }
}

/// Which side of the limit the joint must stay on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitSide {
    /// θ ≥ limit.
    Lower,
    /// θ ≤ limit.
    Upper,
}

/// A unilateral stop on a revolute joint: beyond the limit a spring/damper pushes
/// the joint back, never pulls: τ = max(0, k·δ + c·δ̇), δ the overrun.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimit {
    /// The child body of the joint.
    pub body: usize,
    /// Limit angle (rad).
    pub limit: f64,
    /// Which side of the limit is the overrun.
    pub side: LimitSide,
    /// N·m/rad.
    pub stiffness: f64,
    /// N·m·s/rad.
    pub damping: f64,
}

impl JointLimit {
    fn overrun(&self, mb: &Multibody, q: &[f64], v: &[f64]) -> (f64, f64, f64) {
        let th = q[mb.q_offset(self.body)];
        let thd = v[mb.v_offset(self.body)];
        match self.side {
            LimitSide::Lower => (self.limit - th, -thd, 1.0),
            LimitSide::Upper => (th - self.limit, thd, -1.0),
        }
    }

    /// Add the stop torque to `qf`.
    pub fn apply(&self, mb: &Multibody, q: &[f64], v: &[f64], qf: &mut DVector<f64>) {
        let (d, dd, dir) = self.overrun(mb, q, v);
        if d > 0.0 {
            let tau = (self.stiffness * d + self.damping * dd).max(0.0);
            qf[mb.v_offset(self.body)] += dir * tau;
        }
    }

    /// Stored energy ½kδ² (J) when over the limit.
    pub fn potential_energy(&self, mb: &Multibody, q: &[f64]) -> f64 {
        let zeros = vec![0.0; mb.nv()];
        let (d, _, _) = self.overrun(mb, q, &zeros);
        if d > 0.0 {
            0.5 * self.stiffness * d * d
        } else {
            0.0
        }
    }
}

//! The kinematic tree in reduced coordinates: forward kinematics, the joint-space mass
//! matrix, the velocity-product (bias) forces, and the mapping of lab-frame point
//! forces and torques to generalised forces.
//!
//! Equations of motion (Kane's form of Newton–Euler, equivalent to Featherstone's
//! CRBA + RNEA): with `J_i` the 6×n Jacobian of body i at its centre of mass
//! (linear velocity of the centre of mass; angular velocity),
//!
//! ```text
//! M(q) = Σ_i  m_i J_v,iᵀ J_v,i + J_ω,iᵀ I_i J_ω,i
//! h(q,v) = Σ_i  J_v,iᵀ m_i a_i⁰ + J_ω,iᵀ (I_i α_i⁰ + ω_i × I_i ω_i)
//! M v̇ = Q(q, v, t) − h(q, v)
//! ```
//!
//! where `a_i⁰`, `α_i⁰` are the accelerations of body i when v̇ = 0 (computed by a
//! forward recursion over the tree) and `Q = Σ J(x)ᵀ f` sums the external point forces
//! and torques. Each Jacobian column is non-zero only for degrees of freedom on the
//! body's path to the root, which the sums exploit.

use nalgebra::{DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::body::Body;
use crate::error::ModelError;
use crate::joint::{DofMotion, Joint, JointKind};

mod articulated;
mod dynamics;

/// A tree of rigid bodies joined by joints; bodies are listed parents first.
#[derive(Debug, Clone)]
pub struct Multibody {
    bodies: Vec<Body>,
    joints: Vec<Joint>,
    q_offset: Vec<usize>,
    v_offset: Vec<usize>,
    /// Velocity indices of each body's own joint and all its ancestors' joints.
    chain: Vec<Vec<usize>>,
    /// Each degree of freedom's proper ancestors, nearest first.
    dof_ancestors: Vec<Vec<usize>>,
    /// Start of each degree of freedom's row in the compact mass-matrix storage
    /// (length nv + 1).
    row_offset: Vec<usize>,
    /// Each degree of freedom's body.
    dof_body: Vec<usize>,
    /// The ancestors of every degree of freedom, flattened (nearest first), with
    /// each ancestor's row offset beside it: `anc_flat[anc_start[d]..anc_start[d + 1]]`.
    anc_flat: Vec<usize>,
    anc_row: Vec<usize>,
    anc_start: Vec<usize>,
    /// Whether each joint's rest orientation is the identity (skips a product).
    rest_identity: Vec<bool>,
    /// Each body's inertia as principal axes (body frame; `None` when they are the
    /// body's own) and principal moments: I = Q diag(λ) Qᵀ.
    principal: Vec<(Option<Matrix3<f64>>, Vector3<f64>)>,
    nq: usize,
    nv: usize,
}

/// Lab-frame kinematic quantities of every body for one (q, v), reused between
/// evaluations.
#[derive(Debug, Clone)]
pub struct BodyKinematics {
    /// Body-to-lab rotation matrices.
    pub rot: Vec<Matrix3<f64>>,
    /// Body-frame origins in the lab (m).
    pub origin: Vec<Vector3<f64>>,
    /// Angular velocities (rad/s, lab axes).
    pub omega: Vec<Vector3<f64>>,
    /// Velocities of the body origins (m/s).
    pub vel: Vec<Vector3<f64>>,
    /// Centres of mass in the lab (m).
    pub com: Vec<Vector3<f64>>,
    /// Each degree of freedom's motion.
    pub dofs: Vec<DofMotion>,
    /// Angular acceleration with v̇ = 0 (rad/s²).
    pub alpha0: Vec<Vector3<f64>>,
    /// Origin acceleration with v̇ = 0 (m/s²).
    pub acc0: Vec<Vector3<f64>>,
    /// Inertia tensors about the centres of mass, lab axes (kg·m²).
    pub inertia: Vec<Matrix3<f64>>,
    /// Net force on each body (N, lab), accumulated by [`Multibody::add_body_force`];
    /// with its subtree's after [`Multibody::generalized_forces`].
    pub force: Vec<Vector3<f64>>,
    /// Net moment about the lab origin on each body (N·m), as `force`.
    pub moment: Vec<Vector3<f64>>,
    /// Composite-rigid-body buffers of [`Multibody::mass_matrix_rows`]: subtree mass,
    /// first moment about the pelvis origin, inertia about it.
    composite: Vec<(f64, Vector3<f64>, Matrix3<f64>)>,
    /// Each degree of freedom's motion (ω, t) at the pelvis origin.
    motions: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Buffers of [`Multibody::solve_mass_articulated`].
    articulated: articulated::Articulated,
}

/// The rotation matrix of the (not necessarily unit) quaternion (w, x, y, z),
/// normalised: R = I + 2/|q|²·(w[v]ₓ + [v]ₓ²).
#[inline]
fn quat_matrix(q: &[f64]) -> Matrix3<f64> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (wx, wy, wz) = (w * xs, w * ys, w * zs);
    let (xx, xy, xz) = (x * xs, x * ys, x * zs);
    let (yy, yz, zz) = (y * ys, y * zs, z * zs);
    Matrix3::new(
        1.0 - (yy + zz),
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - (xx + zz),
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - (xx + yy),
    )
}

#[allow(dead_code)]
fn quat(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

impl Multibody {
    /// Build a tree; every joint's parent must come before its child.
    pub fn new(bodies: Vec<Body>, joints: Vec<Joint>) -> Result<Self, ModelError> {
        if bodies.len() != joints.len() {
            return Err(ModelError::Structure {
                reason: format!("{} bodies but {} joints", bodies.len(), joints.len()),
            });
        }
        let mut q_offset = Vec::with_capacity(bodies.len());
        let mut v_offset = Vec::with_capacity(bodies.len());
        let mut chain: Vec<Vec<usize>> = Vec::with_capacity(bodies.len());
        let (mut nq, mut nv) = (0, 0);
        let mut dof_parent = Vec::new();
        let mut dof_body = Vec::new();
        for (i, j) in joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(ModelError::Structure {
                        reason: format!(
                            "body {} ({}) lists parent {p}, which does not come before it",
                            i, bodies[i].name
                        ),
                    });
                }
            }
            if bodies[i].mass.is_nan() || bodies[i].mass <= 0.0 {
                return Err(ModelError::Structure {
                    reason: format!("body {} has mass {} kg", bodies[i].name, bodies[i].mass),
                });
            }
            q_offset.push(nq);
            v_offset.push(nv);
            for d in 0..j.kind.nv() {
                dof_body.push(i);
                dof_parent.push(if d > 0 {
                    Some(nv + d - 1)
                } else {
                    j.parent.map(|p| v_offset[p] + joints[p].kind.nv() - 1)
                });
            }
            let mut c: Vec<usize> = match j.parent {
                Some(p) => chain[p].clone(),
                None => Vec::new(),
            };
            c.extend(nv..nv + j.kind.nv());
            chain.push(c);
            nq += j.kind.nq();
            nv += j.kind.nv();
        }
        let dof_ancestors: Vec<Vec<usize>> = (0..nv)
            .map(|d| {
                let mut out = Vec::new();
                let mut p = dof_parent[d];
                while let Some(pp) = p {
                    out.push(pp);
                    p = dof_parent[pp];
                }
                out
            })
            .collect();
        let mut row_offset = vec![0usize; nv + 1];
        for d in 0..nv {
            row_offset[d + 1] = row_offset[d] + 1 + dof_ancestors[d].len();
        }
        let mut anc_start = vec![0usize; nv + 1];
        let mut anc_flat = Vec::new();
        let mut anc_row = Vec::new();
        for d in 0..nv {
            anc_flat.extend(&dof_ancestors[d]);
            anc_row.extend(dof_ancestors[d].iter().map(|&a| row_offset[a]));
            anc_start[d + 1] = anc_flat.len();
        }
        let rest_identity = joints
            .iter()
            .map(|j| *j.rest.matrix() == Matrix3::identity())
            .collect();
        let principal = bodies
            .iter()
            .map(|b| {
                let i = b.inertia;
                let off = i[(0, 1)].abs() + i[(0, 2)].abs() + i[(1, 2)].abs();
                if off == 0.0 && i[(1, 0)] == 0.0 && i[(2, 0)] == 0.0 && i[(2, 1)] == 0.0 {
                    (None, i.diagonal())
                } else {
                    let e = nalgebra::SymmetricEigen::new(i);
                    (Some(e.eigenvectors), e.eigenvalues)
                }
            })
            .collect();
        Ok(Self {
            principal,
            rest_identity,
            anc_flat,
            anc_row,
            anc_start,
            dof_ancestors,
            row_offset,
            bodies,
            joints,
            q_offset,
            v_offset,
            chain,
            dof_body,
            nq,
            nv,
        })
    }

    /// The bodies in tree order (every parent before its children).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    /// The joints, one per body and in the same order: `joints()[i]` joins body `i`
    /// to its parent.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Number of position coordinates.
    pub fn nq(&self) -> usize {
        self.nq
    }
    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.nv
    }
    /// Offset of body `i`'s joint coordinates in q.
    pub fn q_offset(&self, i: usize) -> usize {
        self.q_offset[i]
    }
    /// Offset of body `i`'s joint velocities in v.
    pub fn v_offset(&self, i: usize) -> usize {
        self.v_offset[i]
    }
    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The neutral coordinates: identity quaternions, zero angles, slides and positions.
    pub fn neutral_q(&self) -> DVector<f64> {
        let mut q = DVector::zeros(self.nq);
        for (i, j) in self.joints.iter().enumerate() {
            let o = self.q_offset[i];
            match j.kind {
                JointKind::Free => q[o + 3] = 1.0,
                JointKind::Spherical | JointKind::SphericalSlide { .. } => q[o] = 1.0,
                JointKind::Revolute { .. } => {}
            }
        }
        q
    }

    /// Scale every quaternion in `q` back to unit length.
    pub fn normalize(&self, q: &mut [f64]) {
        for (i, j) in self.joints.iter().enumerate() {
            let o = match j.kind {
                JointKind::Free => self.q_offset[i] + 3,
                JointKind::Spherical | JointKind::SphericalSlide { .. } => self.q_offset[i],
                JointKind::Revolute { .. } => continue,
            };
            let n = (q[o] * q[o] + q[o + 1] * q[o + 1] + q[o + 2] * q[o + 2] + q[o + 3] * q[o + 3])
                .sqrt();
            if n > 0.0 {
                for x in &mut q[o..o + 4] {
                    *x /= n;
                }
            }
        }
    }

    /// Largest deviation of any quaternion's norm from 1.
    pub fn quaternion_norm_error(&self, q: &[f64]) -> f64 {
        let mut worst: f64 = 0.0;
        for (i, j) in self.joints.iter().enumerate() {
            let o = match j.kind {
                JointKind::Free => self.q_offset[i] + 3,
                JointKind::Spherical | JointKind::SphericalSlide { .. } => self.q_offset[i],
                JointKind::Revolute { .. } => continue,
            };
            let n = (q[o] * q[o] + q[o + 1] * q[o + 1] + q[o + 2] * q[o + 2] + q[o + 3] * q[o + 3])
                .sqrt();
            worst = worst.max((n - 1.0).abs());
        }
        worst
    }

    /// The joint's own rotation `R_joint(q)` (joint frame to child frame).
    pub fn joint_rotation(&self, i: usize, q: &[f64]) -> Matrix3<f64> {
        let o = self.q_offset[i];
        match self.joints[i].kind {
            JointKind::Free => quat_matrix(&q[o + 3..o + 7]),
            JointKind::Spherical | JointKind::SphericalSlide { .. } => quat_matrix(&q[o..o + 4]),
            JointKind::Revolute { axis } if axis == Vector3::y() => {
                let (sn, c) = q[o].sin_cos();
                Matrix3::new(c, 0.0, sn, 0.0, 1.0, 0.0, -sn, 0.0, c)
            }
            JointKind::Revolute { axis } => {
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), q[o])
                    .into_inner()
            }
        }
    }

    /// `R_parent · R_rest · R_joint(q)`.
    #[inline(always)]
    fn child_rotation(&self, i: usize, rp: &Matrix3<f64>, q: &[f64]) -> Matrix3<f64> {
        if let JointKind::Revolute { axis } = self.joints[i].kind {
            if axis == Vector3::y() {
                // A turn about y mixes only the first and third columns.
                let (sn, c) = q[self.q_offset[i]].sin_cos();
                let m = if self.rest_identity[i] {
                    *rp
                } else {
                    rp * self.joints[i].rest.matrix()
                };
                let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
                return Matrix3::from_columns(&[
                    c0 * c - c2 * sn,
                    c1.into_owned(),
                    c0 * sn + c2 * c,
                ]);
            }
        }
        let rj = self.joint_rotation(i, q);
        if self.rest_identity[i] {
            rp * rj
        } else {
            rp * (self.joints[i].rest.matrix() * rj)
        }
    }

    /// Positions only: every body's rotation, origin and centre of mass for `q`
    /// (what the recoil event and the observer need; no velocities).
    pub fn positions(&self, q: &[f64], k: &mut BodyKinematics) {
        for i in 0..self.bodies.len() {
            self.position_of(i, q, k);
        }
    }

    /// The bodies `of` and all their ancestors, parents first: the set
    /// [`Multibody::positions_of`] needs.
    pub fn ancestry(&self, of: impl IntoIterator<Item = usize>) -> Vec<usize> {
        let mut keep = vec![false; self.bodies.len()];
        for b in of {
            let mut at = Some(b);
            while let Some(i) = at {
                keep[i] = true;
                at = self.joints[i].parent;
            }
        }
        (0..keep.len()).filter(|&i| keep[i]).collect()
    }

    /// [`Multibody::positions`] for the bodies of an [`Multibody::ancestry`] only (the
    /// others keep what they held).
    pub fn positions_of(&self, bodies: &[usize], q: &[f64], k: &mut BodyKinematics) {
        for &i in bodies {
            self.position_of(i, q, k);
        }
    }

    #[inline]
    fn position_of(&self, i: usize, q: &[f64], k: &mut BodyKinematics) {
        let j = &self.joints[i];
        let qo = self.q_offset[i];
        let (rp, op) = match j.parent {
            Some(p) => (k.rot[p], k.origin[p]),
            None => (Matrix3::identity(), Vector3::zeros()),
        };
        let r = self.child_rotation(i, &rp, q);
        let o = match j.kind {
            JointKind::Free => Vector3::new(q[qo], q[qo + 1], q[qo + 2]),
            JointKind::SphericalSlide { axis } => op + rp * j.parent_point + r * axis * q[qo + 4],
            _ => op + rp * j.parent_point,
        };
        k.rot[i] = r;
        k.origin[i] = o;
        k.com[i] = o + r * self.bodies[i].com;
    }

    /// Body `i`'s inertia about its centre of mass in lab axes for its rotation `r`:
    /// R I Rᵀ = Σ_k λ_k c_k c_kᵀ with c_k the principal axes in the lab (symmetric,
    /// a third of the products of R I Rᵀ).
    #[inline]
    fn lab_inertia(&self, i: usize, r: &Matrix3<f64>) -> Matrix3<f64> {
        let (axes, l) = &self.principal[i];
        let c = match axes {
            Some(q) => r * q,
            None => *r,
        };
        let e = |a: usize, b: usize| {
            l.x * c[(a, 0)] * c[(b, 0)] + l.y * c[(a, 1)] * c[(b, 1)] + l.z * c[(a, 2)] * c[(b, 2)]
        };
        let (xx, yy, zz, xy, xz, yz) = (e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2));
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// An empty kinematics buffer sized for this tree.
    pub fn kinematics_buffer(&self) -> BodyKinematics {
        let n = self.bodies.len();
        BodyKinematics {
            rot: vec![Matrix3::identity(); n],
            origin: vec![Vector3::zeros(); n],
            omega: vec![Vector3::zeros(); n],
            vel: vec![Vector3::zeros(); n],
            com: vec![Vector3::zeros(); n],
            dofs: vec![
                DofMotion::Translation {
                    axis: Vector3::zeros()
                };
                self.nv
            ],
            alpha0: vec![Vector3::zeros(); n],
            acc0: vec![Vector3::zeros(); n],
            inertia: vec![Matrix3::zeros(); n],
            force: vec![Vector3::zeros(); n],
            moment: vec![Vector3::zeros(); n],
            composite: vec![(0.0, Vector3::zeros(), Matrix3::zeros()); n],
            motions: vec![(Vector3::zeros(), Vector3::zeros()); self.nv],
            articulated: articulated::Articulated::new(n),
        }
    }

    /// Forward kinematics: positions, velocities, degree-of-freedom motions and the
    /// v̇ = 0 accelerations of every body, for coordinates `q` and velocities `v`.
    pub fn kinematics(&self, q: &[f64], v: &[f64], k: &mut BodyKinematics) {
        for (i, j) in self.joints.iter().enumerate() {
            let qo = self.q_offset[i];
            let vo = self.v_offset[i];
            let (rp, op, wp, vp, ap, alp) = match j.parent {
                Some(p) => (
                    k.rot[p],
                    k.origin[p],
                    k.omega[p],
                    k.vel[p],
                    k.acc0[p],
                    k.alpha0[p],
                ),
                None => (
                    Matrix3::identity(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                ),
            };
            match j.kind {
                JointKind::Free => {
                    let r = if j.parent.is_none() && self.rest_identity[i] {
                        self.joint_rotation(i, q)
                    } else {
                        self.child_rotation(i, &rp, q)
                    };
                    let o = Vector3::new(q[qo], q[qo + 1], q[qo + 2]);
                    let wb = Vector3::new(v[vo + 3], v[vo + 4], v[vo + 5]);
                    k.rot[i] = r;
                    k.origin[i] = o;
                    k.vel[i] = Vector3::new(v[vo], v[vo + 1], v[vo + 2]);
                    k.omega[i] = r * wb;
                    k.alpha0[i] = Vector3::zeros();
                    k.acc0[i] = Vector3::zeros();
                    for a in 0..3 {
                        k.dofs[vo + a] = DofMotion::Translation {
                            axis: Vector3::ith(a, 1.0),
                        };
                        k.dofs[vo + 3 + a] = DofMotion::Rotation {
                            axis: r.column(a).into_owned(),
                            pivot: o,
                        };
                    }
                }
                _ => {
                    let r = self.child_rotation(i, &rp, q);
                    let jc = op + rp * j.parent_point;
                    let vj = vp + wp.cross(&(jc - op));
                    let aj = ap + alp.cross(&(jc - op)) + wp.cross(&wp.cross(&(jc - op)));
                    let (rel, slide_u, slide_s, slide_sd) = match j.kind {
                        JointKind::Spherical => {
                            let w = Vector3::new(v[vo], v[vo + 1], v[vo + 2]);
                            for a in 0..3 {
                                k.dofs[vo + a] = DofMotion::Rotation {
                                    axis: r.column(a).into_owned(),
                                    pivot: jc,
                                };
                            }
                            (r * w, Vector3::zeros(), 0.0, 0.0)
                        }
                        JointKind::SphericalSlide { axis } => {
                            let w = Vector3::new(v[vo], v[vo + 1], v[vo + 2]);
                            for a in 0..3 {
                                k.dofs[vo + a] = DofMotion::Rotation {
                                    axis: r.column(a).into_owned(),
                                    pivot: jc,
                                };
                            }
                            let u = r * axis;
                            k.dofs[vo + 3] = DofMotion::Translation { axis: u };
                            (r * w, u, q[qo + 4], v[vo + 3])
                        }
                        JointKind::Revolute { axis } => {
                            let aw = r * axis;
                            k.dofs[vo] = DofMotion::Rotation {
                                axis: aw,
                                pivot: jc,
                            };
                            (aw * v[vo], Vector3::zeros(), 0.0, 0.0)
                        }
                        JointKind::Free => unreachable!("handled above"),
                    };
                    let w = wp + rel;
                    let alpha = alp + wp.cross(&rel);
                    k.rot[i] = r;
                    k.omega[i] = w;
                    k.alpha0[i] = alpha;
                    if let JointKind::SphericalSlide { .. } = j.kind {
                        let d = slide_u * slide_s;
                        k.origin[i] = jc + d;
                        k.vel[i] = vj + w.cross(&d) + slide_u * slide_sd;
                        k.acc0[i] = aj
                            + alpha.cross(&d)
                            + w.cross(&w.cross(&d))
                            + 2.0 * w.cross(&(slide_u * slide_sd));
                    } else {
                        // No slide: the origin is the joint centre.
                        k.origin[i] = jc;
                        k.vel[i] = vj;
                        k.acc0[i] = aj;
                    }
                }
            }
            k.com[i] = k.origin[i] + k.rot[i] * self.bodies[i].com;
            k.inertia[i] = self.lab_inertia(i, &k.rot[i]);
        }
    }

    /// Lab position of the point `local` (body frame) of body `i`.
    #[inline]
    pub fn point(&self, k: &BodyKinematics, i: usize, local: &Vector3<f64>) -> Vector3<f64> {
        k.origin[i] + k.rot[i] * local
    }

    /// Lab velocity of the lab point `x` moving with body `i`.
    #[inline]
    pub fn point_velocity(&self, k: &BodyKinematics, i: usize, x: &Vector3<f64>) -> Vector3<f64> {
        k.vel[i] + k.omega[i].cross(&(x - k.origin[i]))
    }
}

//! The joint-space dynamics of the tree: the mass matrix (by the body Jacobians and
//! by rows), its solves, the bias forces, point forces and torques mapped to
//! generalised forces, the quaternion rates, and the energy and momentum checks.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::{BodyKinematics, Multibody};
use crate::joint::{DofMotion, JointKind};

impl Multibody {
    /// Joint-space mass matrix by the body Jacobians, Σ mJ_vᵀJ_v + J_ωᵀIJ_ω (slower
    /// than [`Multibody::mass_matrix`]; kept as its independent cross-check).
    pub fn mass_matrix_jacobian(&self, k: &BodyKinematics, m: &mut DMatrix<f64>) {
        m.fill(0.0);
        let mut jv: Vec<Vector3<f64>> = Vec::with_capacity(self.nv);
        let mut jw: Vec<Vector3<f64>> = Vec::with_capacity(self.nv);
        let mut ijw: Vec<Vector3<f64>> = Vec::with_capacity(self.nv);
        for (i, b) in self.bodies.iter().enumerate() {
            let c = &k.com[i];
            let iw = k.rot[i] * b.inertia * k.rot[i].transpose();
            jv.clear();
            jw.clear();
            ijw.clear();
            for &d in &self.chain[i] {
                jv.push(k.dofs[d].linear_at(c));
                let w = k.dofs[d].angular();
                ijw.push(iw * w);
                jw.push(w);
            }
            let ch = &self.chain[i];
            for a in 0..ch.len() {
                for bb in a..ch.len() {
                    let val = b.mass * jv[a].dot(&jv[bb]) + jw[a].dot(&ijw[bb]);
                    m[(ch[a], ch[bb])] += val;
                }
            }
        }
        for a in 0..self.nv {
            for bb in 0..a {
                m[(a, bb)] = m[(bb, a)];
            }
        }
    }

    /// Joint-space mass matrix M(q) into `m` (nv×nv), by composite rigid bodies:
    /// for degrees of freedom a (deeper) and b on a's path to the root, with each
    /// degree of freedom's motion written as (ω, t) — angular velocity and the
    /// velocity of the lab point at the reference r₀ —
    /// `M_ab = ω_a·I_c ω_b + (ω_a × s_c)·t_b + t_a·(ω_b × s_c) + m_c t_a·t_b`, where
    /// m_c, s_c = Σ m(c − r₀) and I_c (about r₀) are the composite mass, first moment
    /// and inertia of the subtree that a moves (Featherstone 2008, §6.2).
    pub fn mass_matrix(&self, k: &BodyKinematics, m: &mut DMatrix<f64>) {
        let mut rows = self.mass_rows_buffer();
        let mut kk = k.clone();
        self.mass_matrix_rows(&mut kk, &mut rows);
        m.fill(0.0);
        for a in 0..self.nv {
            let o = self.row_offset[a];
            m[(a, a)] = rows[o];
            for (p, &b) in self.dof_ancestors[a].iter().enumerate() {
                m[(a, b)] = rows[o + 1 + p];
                m[(b, a)] = rows[o + 1 + p];
            }
        }
    }

    /// A buffer for [`Multibody::mass_matrix_rows`].
    pub fn mass_rows_buffer(&self) -> Vec<f64> {
        vec![0.0; self.row_offset[self.nv]]
    }

    /// The mass matrix in the tree's compact row storage: for each degree of freedom
    /// a, `[M_aa, M_a,λ(a), M_a,λ(λ(a)), …]` along its path to the root (every other
    /// entry of M is zero).
    pub fn mass_matrix_rows(&self, k: &mut BodyKinematics, rows: &mut [f64]) {
        let n = self.bodies.len();
        let r0 = k.origin[0];
        for (i, b) in self.bodies.iter().enumerate() {
            let c = k.com[i] - r0;
            k.composite[i] = (
                b.mass,
                c * b.mass,
                k.inertia[i]
                    + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * b.mass,
            );
        }
        for i in (1..n).rev() {
            if let Some(p) = self.joints[i].parent {
                let (m, s, inertia) = k.composite[i];
                let cp = &mut k.composite[p];
                cp.0 += m;
                cp.1 += s;
                cp.2 += inertia;
            }
        }
        self.dof_motions(k);
        let motions = &k.motions;
        for a in 0..self.nv {
            let body = self.dof_body[a];
            let (wa, ta) = motions[a];
            let (mc, sc, ic) = k.composite[body];
            let iwa = ic * wa;
            let was = wa.cross(&sc);
            let tas = sc.cross(&ta); // t_a·(ω_b × s) = ω_b·(s × t_a)
            let mta = ta * mc;
            // ω-part and t-part of row a against any motion (ω_b, t_b).
            let wpart = iwa + tas;
            let tpart = was + mta;
            let o = self.row_offset[a];
            let row = &mut rows[o..self.row_offset[a + 1]];
            row[0] = wpart.dot(&wa) + tpart.dot(&ta);
            for (slot, &bb) in row[1..].iter_mut().zip(self.dof_ancestors[a].iter()) {
                let (wb, tb) = motions[bb];
                *slot = wpart.dot(&wb) + tpart.dot(&tb);
            }
        }
    }

    /// Each degree of freedom's motion (ω, t) as a spatial vector at the pelvis
    /// origin, into `k.motions`.
    fn dof_motions(&self, k: &mut BodyKinematics) {
        let r0 = k.origin[0];
        for (slot, d) in k.motions.iter_mut().zip(&k.dofs) {
            *slot = match *d {
                DofMotion::Rotation { axis, pivot } => (axis, (pivot - r0).cross(&axis)),
                DofMotion::Translation { axis } => (Vector3::zeros(), axis),
            };
        }
    }

    /// Solve M x = rhs in place (rhs becomes x), factorising `m` in place as LᵀL
    /// along the tree (Featherstone 2005: no fill-in when parents precede children).
    /// Returns `false` if M is not positive definite.
    pub fn solve_mass(&self, m: &mut DMatrix<f64>, rhs: &mut DVector<f64>) -> bool {
        let mut rows = self.mass_rows_buffer();
        for a in 0..self.nv {
            let o = self.row_offset[a];
            rows[o] = m[(a, a)];
            for (p, &b) in self.dof_ancestors[a].iter().enumerate() {
                rows[o + 1 + p] = m[(a, b)];
            }
        }
        self.solve_mass_rows(&mut rows, rhs.as_mut_slice())
    }

    /// [`Multibody::solve_mass`] on the compact rows of
    /// [`Multibody::mass_matrix_rows`], which it overwrites with L.
    pub fn solve_mass_rows(&self, rows: &mut [f64], x: &mut [f64]) -> bool {
        let n = self.nv;
        let off = &self.row_offset;
        let start = &self.anc_start;
        let anc_row = &self.anc_row;
        let anc = &self.anc_flat;
        let x = &mut x[..n];
        for kk in (0..n).rev() {
            let ok = off[kk];
            let (a0, a1) = (start[kk], start[kk + 1]);
            let len = a1 - a0;
            let (before, after) = rows.split_at_mut(ok);
            let (diag, lk) = after[..1 + len]
                .split_first_mut()
                .expect("a row has its diagonal");
            let dkk = *diag;
            if dkk.is_nan() || dkk <= 0.0 {
                return false;
            }
            let d = dkk.sqrt();
            *diag = d;
            let inv = 1.0 / d;
            for v in lk.iter_mut() {
                *v *= inv;
            }
            // Row kk's entries for its ancestors update each ancestor ii's row: the
            // ancestors of ii are the ancestors of kk after ii.
            for (pos, &oi) in anc_row[a0..a1].iter().enumerate() {
                let lki = lk[pos];
                let m = len - pos - 1;
                let tail = &lk[pos + 1..pos + 1 + m];
                let ri = &mut before[oi..oi + 1 + m];
                ri[0] -= lki * lki;
                let ri = &mut ri[1..1 + m];
                for t in 0..m {
                    ri[t] -= lki * tail[t];
                }
            }
        }
        // Lᵀ y = rhs, then L x = y.
        for i in (0..n).rev() {
            let oi = off[i];
            let xi = x[i] / rows[oi];
            x[i] = xi;
            let m = start[i + 1] - start[i];
            let li = &rows[oi + 1..oi + 1 + m];
            let ai = &anc[start[i]..start[i] + m];
            for t in 0..m {
                x[ai[t]] -= li[t] * xi;
            }
        }
        for i in 0..n {
            let oi = off[i];
            let m = start[i + 1] - start[i];
            let li = &rows[oi + 1..oi + 1 + m];
            let ai = &anc[start[i]..start[i] + m];
            let mut s = x[i];
            for t in 0..m {
                s -= li[t] * x[ai[t]];
            }
            x[i] = s / rows[oi];
        }
        true
    }

    /// Velocity-product generalised forces h(q, v) (Coriolis, centripetal, gyroscopic)
    /// into `h`.
    pub fn bias(&self, k: &BodyKinematics, h: &mut DVector<f64>) {
        h.fill(0.0);
        for (i, b) in self.bodies.iter().enumerate() {
            let c = k.com[i];
            let r = c - k.origin[i];
            let w = k.omega[i];
            let ac = k.acc0[i] + k.alpha0[i].cross(&r) + w.cross(&w.cross(&r));
            let iw = k.rot[i] * b.inertia * k.rot[i].transpose();
            let f = ac * b.mass;
            let tau = iw * k.alpha0[i] + w.cross(&(iw * w));
            for &d in &self.chain[i] {
                h[d] += k.dofs[d].linear_at(&c).dot(&f) + k.dofs[d].angular().dot(&tau);
            }
        }
    }

    /// Add the generalised force of the lab-frame force `f` (N) acting at lab point `x`
    /// of body `i` to `qf`.
    #[inline]
    pub fn add_point_force(
        &self,
        k: &BodyKinematics,
        i: usize,
        x: &Vector3<f64>,
        f: &Vector3<f64>,
        qf: &mut DVector<f64>,
    ) {
        for &d in &self.chain[i] {
            qf[d] += k.dofs[d].linear_at(x).dot(f);
        }
    }

    /// Add the generalised force of the lab-frame torque `tau` (N·m) on body `i`.
    #[inline]
    pub fn add_torque(
        &self,
        k: &BodyKinematics,
        i: usize,
        tau: &Vector3<f64>,
        qf: &mut DVector<f64>,
    ) {
        for &d in &self.chain[i] {
            qf[d] += k.dofs[d].angular().dot(tau);
        }
    }

    /// Zero every body's accumulated force and moment (start of an evaluation).
    pub fn clear_wrenches(&self, k: &mut BodyKinematics) {
        k.force.fill(Vector3::zeros());
        k.moment.fill(Vector3::zeros());
    }

    /// Accumulate the lab-frame force `f` (N) acting at lab point `x` on body `i`
    /// (O(1); mapped to generalised forces by [`Multibody::generalized_forces`]).
    #[inline]
    pub fn add_body_force(
        &self,
        k: &mut BodyKinematics,
        i: usize,
        x: &Vector3<f64>,
        f: &Vector3<f64>,
    ) {
        k.force[i] += f;
        k.moment[i] += x.cross(f);
    }

    /// Accumulate the lab-frame torque `tau` (N·m) on body `i`.
    #[inline]
    pub fn add_body_torque(&self, k: &mut BodyKinematics, i: usize, tau: &Vector3<f64>) {
        k.moment[i] += tau;
    }

    /// Add `Q − h` to `qf`: the generalised forces of the accumulated body wrenches
    /// minus the velocity-product (bias) forces, by one backward pass over the tree
    /// (recursive Newton–Euler): each body's wrench about the lab origin, less its
    /// inertial wrench at v̇ = 0 (`m a_c⁰`, `I α⁰ + ω × Iω`), is summed over its
    /// subtree; a rotation k about axis a through o receives `a·(N − o × F)`, a
    /// translation along a `a·F`. Equal to [`Multibody::bias`] and
    /// [`Multibody::add_point_force`] (tested) in O(n) instead of O(n·depth).
    /// Leaves the subtree sums in `k.force` / `k.moment`.
    pub fn generalized_forces(&self, k: &mut BodyKinematics, qf: &mut [f64]) {
        let n = self.bodies.len();
        for (i, b) in self.bodies.iter().enumerate() {
            let c = k.com[i];
            let r = c - k.origin[i];
            let w = k.omega[i];
            let ac = k.acc0[i] + k.alpha0[i].cross(&r) + w.cross(&w.cross(&r));
            let iw = &k.inertia[i];
            let f = ac * b.mass;
            let tau = iw * k.alpha0[i] + w.cross(&(iw * w));
            k.force[i] -= f;
            k.moment[i] -= c.cross(&f) + tau;
        }
        for i in (1..n).rev() {
            if let Some(p) = self.joints[i].parent {
                let (f, m) = (k.force[i], k.moment[i]);
                k.force[p] += f;
                k.moment[p] += m;
            }
        }
        for (d, motion) in k.dofs.iter().enumerate() {
            let body = self.dof_body[d];
            let (f, m) = (&k.force[body], &k.moment[body]);
            qf[d] += match motion {
                DofMotion::Rotation { axis, pivot } => axis.dot(&(m - pivot.cross(f))),
                DofMotion::Translation { axis } => axis.dot(f),
            };
        }
    }

    /// Time derivative of the coordinates, q̇(q, v), into `qd`.
    pub fn qdot(&self, q: &[f64], v: &[f64], qd: &mut [f64]) {
        for (i, j) in self.joints.iter().enumerate() {
            let qo = self.q_offset[i];
            let vo = self.v_offset[i];
            let quat_dot = |qd: &mut [f64], qo: usize, w: [f64; 3]| {
                // q̇ = ½ q ⊗ (0, ω_body)
                let (qw, qx, qy, qz) = (q[qo], q[qo + 1], q[qo + 2], q[qo + 3]);
                qd[qo] = 0.5 * (-qx * w[0] - qy * w[1] - qz * w[2]);
                qd[qo + 1] = 0.5 * (qw * w[0] + qy * w[2] - qz * w[1]);
                qd[qo + 2] = 0.5 * (qw * w[1] + qz * w[0] - qx * w[2]);
                qd[qo + 3] = 0.5 * (qw * w[2] + qx * w[1] - qy * w[0]);
            };
            match j.kind {
                JointKind::Free => {
                    // Position rate: linear velocity of the origin, lab axes.
                    qd[qo..qo + 3].copy_from_slice(&v[vo..vo + 3]);
                    quat_dot(&mut qd[..], qo + 3, [v[vo + 3], v[vo + 4], v[vo + 5]]);
                }
                JointKind::Spherical => {
                    quat_dot(&mut qd[..], qo, [v[vo], v[vo + 1], v[vo + 2]]);
                }
                JointKind::SphericalSlide { .. } => {
                    quat_dot(&mut qd[..], qo, [v[vo], v[vo + 1], v[vo + 2]]);
                    qd[qo + 4] = v[vo + 3];
                }
                JointKind::Revolute { .. } => qd[qo] = v[vo],
            }
        }
    }

    /// Kinetic energy Σ ½ m |v_c|² + ½ ωᵀ I ω (J).
    pub fn kinetic_energy(&self, k: &BodyKinematics) -> f64 {
        self.bodies
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let vc = self.point_velocity(k, i, &k.com[i]);
                let iw = k.rot[i] * b.inertia * k.rot[i].transpose();
                0.5 * b.mass * vc.norm_squared() + 0.5 * k.omega[i].dot(&(iw * k.omega[i]))
            })
            .sum()
    }

    /// Linear momentum (kg·m/s) and angular momentum about the lab origin (kg·m²/s).
    pub fn momentum(&self, k: &BodyKinematics) -> (Vector3<f64>, Vector3<f64>) {
        let mut p = Vector3::zeros();
        let mut l = Vector3::zeros();
        for (i, b) in self.bodies.iter().enumerate() {
            let vc = self.point_velocity(k, i, &k.com[i]);
            let iw = k.rot[i] * b.inertia * k.rot[i].transpose();
            p += vc * b.mass;
            l += k.com[i].cross(&(vc * b.mass)) + iw * k.omega[i];
        }
        (p, l)
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}

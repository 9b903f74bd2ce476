//! M(q) x = τ solved in O(n) by the articulated-body recursion (Featherstone 2008,
//! ch. 7), without forming M.
//!
//! With zero velocity, no gravity and no external force, the articulated-body
//! algorithm's joint accelerations are exactly M⁻¹τ ([`Multibody::solve_mass_articulated`]).
//! The engine ([`Multibody::accelerations`]) also hands each body's net wrench — the
//! applied one (springs, contacts, gravity) less the inertial one at v̇ = 0 (velocity
//! products) — to the recursion as its bias force pᵢ, which gives M⁻¹(τ + Q − h) in
//! the same pass. Every spatial quantity is expressed in one frame — lab axes, at
//! the pelvis origin — so no coordinate transform is needed between a body and its
//! parent, and at zero velocity the spatial accelerations of a body and its parent
//! simply add. Spatial vectors are (angular; linear): motions (ω; velocity of the
//! point at the pelvis origin), forces (moment about the pelvis origin; force).
//!
//! Per body i with motion subspace S (6 × nᵢ), leaves first:
//!
//! ```text
//! Iᴬ = Iᵢ + Σ_children Iᵃ        pᴬ = pᵢ + Σ_children pᵃ
//! U = Iᴬ S    D = Sᵀ U    u = τᵢ − Sᵀ pᴬ
//! Iᵃ = Iᴬ − U D⁻¹ Uᵀ              pᵃ = pᴬ + U D⁻¹ u
//! ```
//!
//! then root first: `xᵢ = D⁻¹ (u − Uᵀ a_parent)`, `aᵢ = a_parent + S xᵢ`.

// Index loops over fixed-size matrix entries read as the formulas do (and unroll
// fully); iterator chains over rows and columns would hide which entry is which.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, Vector3};

use super::{BodyKinematics, Multibody};
use crate::joint::{DofMotion, JointKind};

/// A spatial vector (angular; linear).
type Sv = [f64; 6];

/// Per-body buffers of the recursion, reused between evaluations.
#[derive(Debug, Clone)]
pub(super) struct Articulated {
    /// Articulated inertia Iᴬ (symmetric 6 × 6, row-major).
    ia: Vec<[Sv; 6]>,
    /// Force pᴬ handed up by the children (and the body's own bias force).
    pa: Vec<Sv>,
    /// Z = U L⁻ᵀ with U = Iᴬ S, column by column (the first nᵢ are used).
    z: Vec<[Sv; 6]>,
    /// The unit lower factor L of D = Sᵀ Iᴬ S = L Δ Lᵀ (strictly lower part used).
    l: Vec<[[f64; 6]; 6]>,
    /// 1/Δ.
    dinv: Vec<[f64; 6]>,
    /// w = L⁻¹ (τ − Sᵀ pᴬ).
    w: Vec<[f64; 6]>,
    /// Spatial acceleration of the body in the forward pass.
    acc: Vec<Sv>,
}

impl Articulated {
    pub(super) fn new(bodies: usize) -> Self {
        Self {
            ia: vec![[[0.0; 6]; 6]; bodies],
            pa: vec![[0.0; 6]; bodies],
            z: vec![[[0.0; 6]; 6]; bodies],
            l: vec![[[0.0; 6]; 6]; bodies],
            dinv: vec![[0.0; 6]; bodies],
            w: vec![[0.0; 6]; bodies],
            acc: vec![[0.0; 6]; bodies],
        }
    }
}

#[inline(always)]
fn dot6(a: &Sv, b: &Sv) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

/// A degree of freedom's motion as a spatial vector at `r0` (only the revolute and
/// slide ones are needed: the rotations of spherical joints enter as
/// [`LabRotations`]).
#[inline(always)]
fn motion_at(d: &DofMotion, r0: &Vector3<f64>) -> Sv {
    match *d {
        DofMotion::Rotation { axis, pivot } => {
            let t = (pivot - r0).cross(&axis);
            [axis.x, axis.y, axis.z, t.x, t.y, t.z]
        }
        DofMotion::Translation { axis } => [0.0, 0.0, 0.0, axis.x, axis.y, axis.z],
    }
}

/// The upper triangle (the recursion mirrors it) of the spatial inertia at `r0`
/// (lab axes) of a body of mass `m`, centre of mass `com` and inertia `ic` about it
/// (lab axes): [[I_O, [h]×], [[h]×ᵀ, m·1]] with h = m(com − r0) and
/// I_O = I_c + m(|c|²1 − c cᵀ).
#[inline(always)]
fn spatial_inertia(
    ia: &mut [Sv; 6],
    m: f64,
    com: &Vector3<f64>,
    ic: &Matrix3<f64>,
    r0: &Vector3<f64>,
) {
    let c = com - r0;
    let h = c * m;
    let (hx, hy, hz) = (h.x, h.y, h.z);
    ia[0][0] = ic[(0, 0)] + hy * c.y + hz * c.z;
    ia[0][1] = ic[(0, 1)] - hx * c.y;
    ia[0][2] = ic[(0, 2)] - hx * c.z;
    ia[1][1] = ic[(1, 1)] + hx * c.x + hz * c.z;
    ia[1][2] = ic[(1, 2)] - hy * c.z;
    ia[2][2] = ic[(2, 2)] + hx * c.x + hy * c.y;
    ia[0][3] = 0.0;
    ia[0][4] = -hz;
    ia[0][5] = hy;
    ia[1][3] = hz;
    ia[1][4] = 0.0;
    ia[1][5] = -hx;
    ia[2][3] = -hy;
    ia[2][4] = hx;
    ia[2][5] = 0.0;
    ia[3][3] = m;
    ia[3][4] = 0.0;
    ia[3][5] = 0.0;
    ia[4][4] = m;
    ia[4][5] = 0.0;
    ia[5][5] = m;
}

impl Multibody {
    /// Solve M(q) x = rhs in place (rhs becomes x) by the articulated-body recursion,
    /// for the kinematics `k` of [`Multibody::kinematics`]. Returns `false` if a
    /// joint's articulated inertia is not positive definite. Equal to
    /// [`Multibody::solve_mass_rows`] on [`Multibody::mass_matrix_rows`] up to
    /// rounding.
    pub fn solve_mass_articulated(&self, k: &mut BodyKinematics, x: &mut [f64]) -> bool {
        self.articulated(k, x, false)
    }

    /// The accelerations v̇ = M⁻¹(τ + Q − h) into `tau`, where τ is `tau` (joint-space
    /// forces), Q the generalised forces of the body wrenches accumulated in `k` by
    /// [`Multibody::add_body_force`] / [`Multibody::add_body_torque`], and h the
    /// velocity products: [`Multibody::generalized_forces`] followed by
    /// [`Multibody::solve_mass_articulated`], in one recursion (each body's net
    /// wrench enters as its bias force instead of being summed over its subtree and
    /// projected on every joint first). `false` as for the solve.
    pub fn accelerations(&self, k: &mut BodyKinematics, tau: &mut [f64]) -> bool {
        self.articulated(k, tau, true)
    }

    fn articulated(&self, k: &mut BodyKinematics, x: &mut [f64], wrenches: bool) -> bool {
        let r0 = k.origin[0];
        let ab = &mut k.articulated;
        for (i, b) in self.bodies.iter().enumerate() {
            spatial_inertia(&mut ab.ia[i], b.mass, &k.com[i], &k.inertia[i], &r0);
            ab.pa[i] = if wrenches {
                // Bias force: minus (applied wrench − inertial wrench at v̇ = 0),
                // moments about the pelvis origin.
                let c = k.com[i];
                let r = c - k.origin[i];
                let w = k.omega[i];
                let ac = k.acc0[i] + k.alpha0[i].cross(&r) + w.cross(&w.cross(&r));
                let iw = &k.inertia[i];
                let f = k.force[i] - ac * b.mass;
                let n = k.moment[i]
                    - (c.cross(&(ac * b.mass)) + iw * k.alpha0[i] + w.cross(&(iw * w)))
                    - r0.cross(&f);
                [-n.x, -n.y, -n.z, -f.x, -f.y, -f.z]
            } else {
                [0.0; 6]
            };
        }
        for i in (0..self.bodies.len()).rev() {
            let v0 = self.v_offset[i];
            let parent = self.joints[i].parent;
            let ia = &mut ab.ia[i];
            for r in 1..6 {
                for c in 0..r {
                    ia[r][c] = ia[c][r];
                }
            }
            let ia = &*ia;
            let rot = &k.rot[i];
            let ok = match self.joints[i].kind {
                JointKind::Revolute { .. } => {
                    let s = Dense([motion_at(&k.dofs[v0], &r0)]);
                    let u = [mat_vec(ia, &s.0[0])];
                    backward::<1, _>(ab, i, parent, &s, &u, &[x[v0]])
                }
                JointKind::Spherical => {
                    let s = LabRotations(pivot(&k.dofs, v0) - r0);
                    let u = lab_rotations(ia, &s.0);
                    let t = to_lab(rot, &[x[v0], x[v0 + 1], x[v0 + 2]]);
                    backward::<3, _>(ab, i, parent, &s, &u, &t)
                }
                JointKind::SphericalSlide { .. } => {
                    let s =
                        LabRotationsSlide(pivot(&k.dofs, v0) - r0, motion_at(&k.dofs[v0 + 3], &r0));
                    let u3 = lab_rotations(ia, &s.0);
                    let u = [u3[0], u3[1], u3[2], mat_vec(ia, &s.1)];
                    let t3 = to_lab(rot, &[x[v0], x[v0 + 1], x[v0 + 2]]);
                    backward::<4, _>(ab, i, parent, &s, &u, &[t3[0], t3[1], t3[2], x[v0 + 3]])
                }
                JointKind::Free if i == 0 => {
                    // The floating base at the pelvis origin: the unit spatial axes.
                    let t3 = to_lab(rot, &[x[v0 + 3], x[v0 + 4], x[v0 + 5]]);
                    let t = [t3[0], t3[1], t3[2], x[v0], x[v0 + 1], x[v0 + 2]];
                    let u = *ia;
                    backward::<6, _>(ab, i, parent, &Unit6, &u, &t)
                }
                JointKind::Free => {
                    // Rotations about the lab axes through the body origin, then
                    // translations along them; the body's own coordinates are
                    // translations (lab axes) first, rotations about its axes next.
                    let s = LabFree(k.origin[i] - r0);
                    let u3 = lab_rotations(ia, &s.0);
                    let col =
                        |c: usize| [ia[0][c], ia[1][c], ia[2][c], ia[3][c], ia[4][c], ia[5][c]];
                    let u = [u3[0], u3[1], u3[2], col(3), col(4), col(5)];
                    let t3 = to_lab(rot, &[x[v0 + 3], x[v0 + 4], x[v0 + 5]]);
                    let t = [t3[0], t3[1], t3[2], x[v0], x[v0 + 1], x[v0 + 2]];
                    backward::<6, _>(ab, i, parent, &s, &u, &t)
                }
            };
            if !ok {
                return false;
            }
        }
        for i in 0..self.bodies.len() {
            let v0 = self.v_offset[i];
            let parent = self.joints[i].parent;
            let rot = &k.rot[i];
            match self.joints[i].kind {
                JointKind::Revolute { .. } => {
                    let s = Dense([motion_at(&k.dofs[v0], &r0)]);
                    x[v0] = forward::<1, _>(ab, i, parent, &s)[0];
                }
                JointKind::Spherical => {
                    let s = LabRotations(pivot(&k.dofs, v0) - r0);
                    let xl = forward::<3, _>(ab, i, parent, &s);
                    x[v0..v0 + 3].copy_from_slice(&from_lab(rot, &xl));
                }
                JointKind::SphericalSlide { .. } => {
                    let s =
                        LabRotationsSlide(pivot(&k.dofs, v0) - r0, motion_at(&k.dofs[v0 + 3], &r0));
                    let xl = forward::<4, _>(ab, i, parent, &s);
                    x[v0..v0 + 3].copy_from_slice(&from_lab(rot, &[xl[0], xl[1], xl[2]]));
                    x[v0 + 3] = xl[3];
                }
                JointKind::Free if i == 0 => {
                    let xl = forward::<6, _>(ab, i, parent, &Unit6);
                    x[v0..v0 + 3].copy_from_slice(&xl[3..6]);
                    x[v0 + 3..v0 + 6].copy_from_slice(&from_lab(rot, &[xl[0], xl[1], xl[2]]));
                }
                JointKind::Free => {
                    let s = LabFree(k.origin[i] - r0);
                    let xl = forward::<6, _>(ab, i, parent, &s);
                    x[v0..v0 + 3].copy_from_slice(&xl[3..6]);
                    x[v0 + 3..v0 + 6].copy_from_slice(&from_lab(rot, &[xl[0], xl[1], xl[2]]));
                }
            }
        }
        true
    }
}

/// The pivot of the rotational degree of freedom `d` relative to the lab origin.
#[inline(always)]
fn pivot(dofs: &[DofMotion], d: usize) -> Vector3<f64> {
    match dofs[d] {
        DofMotion::Rotation { pivot, .. } => pivot,
        DofMotion::Translation { .. } => unreachable!("a rotational degree of freedom"),
    }
}

/// I·s for a symmetric spatial inertia.
#[inline(always)]
fn mat_vec(ia: &[Sv; 6], s: &Sv) -> Sv {
    [
        dot6(&ia[0], s),
        dot6(&ia[1], s),
        dot6(&ia[2], s),
        dot6(&ia[3], s),
        dot6(&ia[4], s),
        dot6(&ia[5], s),
    ]
}

/// A joint's motion subspace S (N columns), with the two products the recursion
/// needs, so that sparse columns cost only their non-zero entries.
trait Columns<const N: usize> {
    /// s_j · v.
    fn dot(&self, j: usize, v: &Sv) -> f64;
    /// a += x s_j.
    fn axpy(&self, j: usize, a: &mut Sv, x: f64);
}

/// Columns as given.
struct Dense<const N: usize>([Sv; N]);

impl<const N: usize> Columns<N> for Dense<N> {
    #[inline(always)]
    fn dot(&self, j: usize, v: &Sv) -> f64 {
        dot6(&self.0[j], v)
    }
    #[inline(always)]
    fn axpy(&self, j: usize, a: &mut Sv, x: f64) {
        for (ar, sr) in a.iter_mut().zip(&self.0[j]) {
            *ar += sr * x;
        }
    }
}

/// Rotations about the lab axes through the point p (relative to the pelvis origin):
/// s_k = (e_k; p × e_k). A spherical joint's subspace in lab axes instead of its own:
/// the articulated inertia and force handed to the parent do not depend on the
/// basis, and the joint's forces and accelerations are rotated in and out with
/// `to_lab` / `from_lab`.
struct LabRotations(Vector3<f64>);

#[inline(always)]
fn lab_rotation_dot(p: &Vector3<f64>, k: usize, v: &Sv) -> f64 {
    match k {
        0 => v[0] + p.z * v[4] - p.y * v[5],
        1 => v[1] - p.z * v[3] + p.x * v[5],
        _ => v[2] + p.y * v[3] - p.x * v[4],
    }
}

#[inline(always)]
fn lab_rotation_axpy(p: &Vector3<f64>, k: usize, a: &mut Sv, x: f64) {
    match k {
        0 => {
            a[0] += x;
            a[4] += p.z * x;
            a[5] -= p.y * x;
        }
        1 => {
            a[1] += x;
            a[3] -= p.z * x;
            a[5] += p.x * x;
        }
        _ => {
            a[2] += x;
            a[3] += p.y * x;
            a[4] -= p.x * x;
        }
    }
}

impl Columns<3> for LabRotations {
    #[inline(always)]
    fn dot(&self, j: usize, v: &Sv) -> f64 {
        lab_rotation_dot(&self.0, j, v)
    }
    #[inline(always)]
    fn axpy(&self, j: usize, a: &mut Sv, x: f64) {
        lab_rotation_axpy(&self.0, j, a, x)
    }
}

/// [`LabRotations`] and a slide (the spherical-plus-slide joint).
struct LabRotationsSlide(Vector3<f64>, Sv);

impl Columns<4> for LabRotationsSlide {
    #[inline(always)]
    fn dot(&self, j: usize, v: &Sv) -> f64 {
        if j < 3 {
            lab_rotation_dot(&self.0, j, v)
        } else {
            dot6(&self.1, v)
        }
    }
    #[inline(always)]
    fn axpy(&self, j: usize, a: &mut Sv, x: f64) {
        if j < 3 {
            lab_rotation_axpy(&self.0, j, a, x)
        } else {
            for (ar, sr) in a.iter_mut().zip(&self.1) {
                *ar += sr * x;
            }
        }
    }
}

/// The six unit spatial axes: rotations about the lab axes through the pelvis origin,
/// then translations along them (the floating base, whose origin is that point).
struct Unit6;

impl Columns<6> for Unit6 {
    #[inline(always)]
    fn dot(&self, j: usize, v: &Sv) -> f64 {
        v[j]
    }
    #[inline(always)]
    fn axpy(&self, j: usize, a: &mut Sv, x: f64) {
        a[j] += x;
    }
}

/// [`LabRotations`] through the body origin, then translations along the lab axes
/// (the floating base).
struct LabFree(Vector3<f64>);

impl Columns<6> for LabFree {
    #[inline(always)]
    fn dot(&self, j: usize, v: &Sv) -> f64 {
        if j < 3 {
            lab_rotation_dot(&self.0, j, v)
        } else {
            v[j]
        }
    }
    #[inline(always)]
    fn axpy(&self, j: usize, a: &mut Sv, x: f64) {
        if j < 3 {
            lab_rotation_axpy(&self.0, j, a, x)
        } else {
            a[j] += x;
        }
    }
}

/// U = Iᴬ S for [`LabRotations`] through `p`, using their sparsity.
#[inline(always)]
fn lab_rotations(ia: &[Sv; 6], p: &Vector3<f64>) -> [Sv; 3] {
    let mut u = [[0.0; 6]; 3];
    for r in 0..6 {
        let row = &ia[r];
        u[0][r] = row[0] + row[4] * p.z - row[5] * p.y;
        u[1][r] = row[1] - row[3] * p.z + row[5] * p.x;
        u[2][r] = row[2] + row[3] * p.y - row[4] * p.x;
    }
    u
}

/// A joint's generalised forces about its own axes (the columns of `rot`) as forces
/// about the lab axes: R τ.
#[inline(always)]
fn to_lab(rot: &Matrix3<f64>, t: &[f64; 3]) -> [f64; 3] {
    let v = rot * Vector3::new(t[0], t[1], t[2]);
    [v.x, v.y, v.z]
}

/// Accelerations about the lab axes as the joint's own: Rᵀ x.
#[inline(always)]
fn from_lab(rot: &Matrix3<f64>, x: &[f64; 3]) -> [f64; 3] {
    let v = rot.transpose() * Vector3::new(x[0], x[1], x[2]);
    [v.x, v.y, v.z]
}

/// The leaves-first step for body `i` with `N` degrees of freedom, motion subspace
/// `s`, U = Iᴬ S in `u` and generalised forces `t` (all in the same basis; Iᴬ already
/// mirrored). `false` if D is not positive definite. Only the upper triangle of the
/// articulated inertia handed to the parent is accumulated (it is symmetric).
///
/// D = L Δ Lᵀ (L unit lower) is factorised together with Z = U L⁻ᵀ, column by column:
/// `Z_j = U_j − Σ_{p<j} L_jp Z_p`, `Δ_j = s_j·Z_j`, `L_rj = s_r·Z_j / Δ_j` (since
/// Sᵀ Z = L Δ). Then U D⁻¹ Uᵀ = Z Δ⁻¹ Zᵀ and U D⁻¹ u = Z Δ⁻¹ w with w = L⁻¹ u: one
/// division per degree of freedom and no square root.
#[inline(always)]
fn backward<const N: usize, S: Columns<N>>(
    ab: &mut Articulated,
    i: usize,
    parent: Option<usize>,
    s: &S,
    u: &[Sv; N],
    t: &[f64; N],
) -> bool {
    let Articulated {
        ia: ia_all,
        pa: pa_all,
        z: z_all,
        l: l_all,
        dinv: dinv_all,
        w: w_all,
        ..
    } = ab;
    let (ia_before, ia_rest) = ia_all.split_at_mut(i);
    let ia = &ia_rest[0];
    let (pa_before, pa_rest) = pa_all.split_at_mut(i);
    let pa = &pa_rest[0];
    let (z, l, dinv) = (&mut z_all[i], &mut l_all[i], &mut dinv_all[i]);
    for j in 0..N {
        let mut zj = u[j];
        for p in 0..j {
            for r in 0..6 {
                zj[r] -= l[j][p] * z[p][r];
            }
        }
        let d = s.dot(j, &zj);
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let di = 1.0 / d;
        dinv[j] = di;
        for r in j + 1..N {
            l[r][j] = s.dot(r, &zj) * di;
        }
        z[j] = zj;
    }
    let w = &mut w_all[i];
    for j in 0..N {
        let mut v = t[j] - s.dot(j, pa);
        for p in 0..j {
            v -= l[j][p] * w[p];
        }
        w[j] = v;
    }
    if let Some(p) = parent {
        // Iᵃ = Iᴬ − Z Δ⁻¹ Zᵀ (upper triangle) and pᵃ = pᴬ + Z Δ⁻¹ w go to the parent.
        let mut zs = [[0.0; 6]; N];
        for j in 0..N {
            for r in 0..6 {
                zs[j][r] = z[j][r] * dinv[j];
            }
        }
        let (ip, pp) = (&mut ia_before[p], &mut pa_before[p]);
        for r in 0..6 {
            for c in r..6 {
                let mut v = ia[r][c];
                for j in 0..N {
                    v -= zs[j][r] * z[j][c];
                }
                ip[r][c] += v;
            }
            let mut f = pa[r];
            for j in 0..N {
                f += zs[j][r] * w[j];
            }
            pp[r] += f;
        }
    }
    true
}

/// The root-first step for body `i`: its joint accelerations
/// x = L⁻ᵀ Δ⁻¹ (w − Zᵀ a_parent) in the basis `s` of [`backward`].
#[inline(always)]
fn forward<const N: usize, S: Columns<N>>(
    ab: &mut Articulated,
    i: usize,
    parent: Option<usize>,
    s: &S,
) -> [f64; N] {
    let ap = parent.map_or([0.0; 6], |p| ab.acc[p]);
    let (z, l, dinv, w) = (&ab.z[i], &ab.l[i], &ab.dinv[i], &ab.w[i]);
    let mut b = [0.0; N];
    for j in 0..N {
        b[j] = (w[j] - dot6(&z[j], &ap)) * dinv[j];
    }
    for j in (0..N).rev() {
        let mut v = b[j];
        for r in j + 1..N {
            v -= l[r][j] * b[r];
        }
        b[j] = v;
    }
    let mut a = ap;
    for (j, &bj) in b.iter().enumerate() {
        s.axpy(j, &mut a, bj);
    }
    ab.acc[i] = a;
    b
}

//! M(q) x = τ solved in O(n) by the articulated-body recursion (Featherstone 2008,
//! ch. 7), without forming M.
//!
//! With zero velocity, no gravity and no external force, the articulated-body
//! algorithm's joint accelerations are exactly M⁻¹τ: the right-hand side τ = Q − h
//! is assembled as before (velocity products, springs, contacts, gravity), and only
//! the solve changes. Every spatial quantity is expressed in one frame — lab axes, at
//! the pelvis origin — so no coordinate transform is needed between a body and its
//! parent, and at zero velocity the spatial accelerations of a body and its parent
//! simply add. Spatial vectors are (angular; linear): motions (ω; velocity of the
//! point at the pelvis origin), forces (moment about the pelvis origin; force).
//!
//! Per body i with motion subspace S (6 × nᵢ), leaves first:
//!
//! ```text
//! Iᴬ = Iᵢ + Σ_children Iᵃ        pᴬ = Σ_children pᵃ
//! U = Iᴬ S    D = Sᵀ U    u = τᵢ − Sᵀ pᴬ
//! Iᵃ = Iᴬ − U D⁻¹ Uᵀ              pᵃ = pᴬ + U D⁻¹ u
//! ```
//!
//! then root first: `xᵢ = D⁻¹ (u − Uᵀ a_parent)`, `aᵢ = a_parent + S xᵢ`.

use nalgebra::{Matrix3, Vector3};

use super::{Kinematics, Multibody};
use crate::joint::JointKind;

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

#[inline(always)]
fn motion(m: &(Vector3<f64>, Vector3<f64>)) -> Sv {
    [m.0.x, m.0.y, m.0.z, m.1.x, m.1.y, m.1.z]
}

/// The spatial inertia at `r0` (lab axes) of a body of mass `m`, centre of mass `com`
/// and inertia `ic` about it (lab axes).
#[inline(always)]
fn spatial_inertia(m: f64, com: &Vector3<f64>, ic: &Matrix3<f64>, r0: &Vector3<f64>) -> [Sv; 6] {
    let c = com - r0;
    let io = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
    let h = c * m;
    // [[I_O, [h]×], [−[h]× = [h]×ᵀ, m·1]]
    [
        [io[(0, 0)], io[(0, 1)], io[(0, 2)], 0.0, -h.z, h.y],
        [io[(1, 0)], io[(1, 1)], io[(1, 2)], h.z, 0.0, -h.x],
        [io[(2, 0)], io[(2, 1)], io[(2, 2)], -h.y, h.x, 0.0],
        [0.0, h.z, -h.y, m, 0.0, 0.0],
        [-h.z, 0.0, h.x, 0.0, m, 0.0],
        [h.y, -h.x, 0.0, 0.0, 0.0, m],
    ]
}

impl Multibody {
    /// Solve M(q) x = rhs in place (rhs becomes x) by the articulated-body recursion,
    /// for the kinematics `k` of [`Multibody::kinematics`]. Returns `false` if a
    /// joint's articulated inertia is not positive definite. Equal to
    /// [`Multibody::solve_mass_rows`] on [`Multibody::mass_matrix_rows`] up to
    /// rounding.
    pub fn solve_mass_articulated(&self, k: &mut Kinematics, x: &mut [f64]) -> bool {
        self.articulated(k, x, false)
    }

    /// The accelerations v̇ = M⁻¹(τ + Q − h) into `tau`, where τ is `tau` (joint-space
    /// forces), Q the generalised forces of the body wrenches accumulated in `k` by
    /// [`Multibody::add_body_force`] / [`Multibody::add_body_torque`], and h the
    /// velocity products: [`Multibody::generalized_forces`] followed by
    /// [`Multibody::solve_mass_articulated`], in one recursion (each body's net
    /// wrench enters as its bias force instead of being summed over its subtree and
    /// projected on every joint first). `false` as for the solve.
    pub fn accelerations(&self, k: &mut Kinematics, tau: &mut [f64]) -> bool {
        self.articulated(k, tau, true)
    }

    fn articulated(&self, k: &mut Kinematics, x: &mut [f64], wrenches: bool) -> bool {
        self.dof_motions(k);
        let r0 = k.origin[0];
        let ab = &mut k.articulated;
        for (i, b) in self.bodies.iter().enumerate() {
            ab.ia[i] = spatial_inertia(b.mass, &k.com[i], &k.inertia[i], &r0);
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
            let ok = match self.joints[i].kind {
                JointKind::Revolute { .. } => backward::<1>(ab, i, parent, &k.motions, v0, x),
                JointKind::Spherical => backward::<3>(ab, i, parent, &k.motions, v0, x),
                JointKind::SphericalSlide { .. } => {
                    backward::<4>(ab, i, parent, &k.motions, v0, x)
                }
                JointKind::Free => backward::<6>(ab, i, parent, &k.motions, v0, x),
            };
            if !ok {
                return false;
            }
        }
        for i in 0..self.bodies.len() {
            let v0 = self.v_offset[i];
            let parent = self.joints[i].parent;
            match self.joints[i].kind {
                JointKind::Revolute { .. } => forward::<1>(ab, i, parent, &k.motions, v0, x),
                JointKind::Spherical => forward::<3>(ab, i, parent, &k.motions, v0, x),
                JointKind::SphericalSlide { .. } => forward::<4>(ab, i, parent, &k.motions, v0, x),
                JointKind::Free => forward::<6>(ab, i, parent, &k.motions, v0, x),
            }
        }
        true
    }
}

/// The leaves-first step for body `i` with `N` degrees of freedom starting at `v0`;
/// `tau[v0..v0 + N]` holds its generalised forces. `false` if D is not positive
/// definite. Only the upper triangle of the articulated inertias handed to a parent
/// is accumulated (they are symmetric); it is mirrored here.
///
/// D = L Δ Lᵀ (L unit lower) is factorised together with Z = U L⁻ᵀ, column by column:
/// `Z_j = U_j − Σ_{p<j} L_jp Z_p`, `Δ_j = s_j·Z_j`, `L_rj = s_r·Z_j / Δ_j` (since
/// Sᵀ Z = L Δ). Then U D⁻¹ Uᵀ = Z Δ⁻¹ Zᵀ and U D⁻¹ u = Z Δ⁻¹ w with w = L⁻¹ u: one
/// division per degree of freedom and no square root.
#[inline(always)]
fn backward<const N: usize>(
    ab: &mut Articulated,
    i: usize,
    parent: Option<usize>,
    motions: &[(Vector3<f64>, Vector3<f64>)],
    v0: usize,
    tau: &[f64],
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
    let ia = &mut ia_rest[0];
    for r in 1..6 {
        for c in 0..r {
            ia[r][c] = ia[c][r];
        }
    }
    let ia = &*ia;
    let (pa_before, pa_rest) = pa_all.split_at_mut(i);
    let pa = &pa_rest[0];
    let mut s = [[0.0; 6]; N];
    for (j, sj) in s.iter_mut().enumerate() {
        *sj = motion(&motions[v0 + j]);
    }
    let (z, l, dinv) = (&mut z_all[i], &mut l_all[i], &mut dinv_all[i]);
    for j in 0..N {
        let mut zj = [0.0; 6];
        for r in 0..6 {
            let mut v = dot6(&ia[r], &s[j]);
            for p in 0..j {
                v -= l[j][p] * z[p][r];
            }
            zj[r] = v;
        }
        let d = dot6(&s[j], &zj);
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let di = 1.0 / d;
        dinv[j] = di;
        for r in j + 1..N {
            l[r][j] = dot6(&s[r], &zj) * di;
        }
        z[j] = zj;
    }
    let w = &mut w_all[i];
    for j in 0..N {
        let mut v = tau[v0 + j] - dot6(&s[j], pa);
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
/// x = L⁻ᵀ Δ⁻¹ (w − Zᵀ a_parent) into `x[v0..v0 + N]`.
#[inline(always)]
fn forward<const N: usize>(
    ab: &mut Articulated,
    i: usize,
    parent: Option<usize>,
    motions: &[(Vector3<f64>, Vector3<f64>)],
    v0: usize,
    x: &mut [f64],
) {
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
        let sj = motion(&motions[v0 + j]);
        for r in 0..6 {
            a[r] += sj[r] * bj;
        }
        x[v0 + j] = bj;
    }
    ab.acc[i] = a;
}

//! Closed-form mechanics: a physical pendulum under gravity (small- and
//! large-angle periods) on a revolute and on a spherical joint, and a two-body
//! spring oscillator.

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};
use triceps_sim::body::{Body, Shape};
use triceps_sim::error::SimError;
use triceps_sim::integrate::{integrate, Event, NoObserver, OdeSystem, StepControl, StopReason};
use triceps_sim::joint::{Joint, JointKind};
use triceps_sim::multibody::{BodyKinematics, Multibody};
use triceps_sim::spring::{SpringDamper, SpringLaw};

const G: f64 = 9.81;

/// A tree under gravity with optional springs: M v̇ = Q − h.
struct Sys {
    mb: Multibody,
    springs: Vec<SpringDamper>,
    gravity: f64,
    k: BodyKinematics,
}

impl Sys {
    fn new(mb: Multibody, springs: Vec<SpringDamper>, gravity: f64) -> Self {
        let k = mb.kinematics_buffer();
        Self {
            mb,
            springs,
            gravity,
            k,
        }
    }
}

impl OdeSystem for Sys {
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        let nq = self.mb.nq();
        let nv = self.mb.nv();
        let (q, v) = y.split_at(nq);
        self.mb.kinematics(q, v, &mut self.k);
        let mut qf = DVector::zeros(nv);
        for (i, b) in self.mb.bodies().iter().enumerate() {
            let f = Vector3::new(0.0, 0.0, -b.mass * self.gravity);
            self.mb
                .add_point_force(&self.k, i, &self.k.com[i], &f, &mut qf);
        }
        for s in &self.springs {
            s.apply(&self.mb, &self.k, &mut qf);
        }
        let mut m = DMatrix::zeros(nv, nv);
        self.mb.mass_matrix(&self.k, &mut m);
        let mut h = DVector::zeros(nv);
        self.mb.bias(&self.k, &mut h);
        let vd = m
            .cholesky()
            .ok_or(SimError::SingularMassMatrix { time_s: t })?
            .solve(&(qf - h));
        let (dq, dv) = dy.split_at_mut(nq);
        self.mb.qdot(q, v, dq);
        dv.copy_from_slice(vd.as_slice());
        Ok(())
    }
    fn project(&mut self, y: &mut [f64]) {
        let nq = self.mb.nq();
        self.mb.normalize(&mut y[..nq]);
    }
}

/// Event: the pendulum's centre of mass passes below the pivot (x crosses 0).
struct ComCrossesVertical {
    k: BodyKinematics,
    mb: Multibody,
}
impl Event for ComCrossesVertical {
    fn value(&mut self, _t: f64, y: &[f64]) -> f64 {
        let (q, v) = y.split_at(self.mb.nq());
        self.mb.kinematics(q, v, &mut self.k);
        self.k.com[0].x
    }
}

/// Complete elliptic integral of the first kind K(k) by the arithmetic–geometric
/// mean: K = π / (2·AGM(1, √(1−k²))) (Abramowitz & Stegun 17.6).
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
    }
    std::f64::consts::PI / (2.0 * a)
}

fn rod() -> Body {
    // The thigh of Table 1: a 4.63 kg cylinder, r 0.06 m, l 0.35 m, hanging from
    // its top end.
    Body::from_shape(
        "rod",
        4.63,
        Shape::Cylinder {
            radius: 0.06,
            length: 0.35,
        },
        Vector3::new(0.0, 0.0, -0.175),
        Rotation3::identity(),
    )
}

/// Quarter period of the rod released from rest at `theta0` (rad) from vertical.
fn quarter_period(kind: JointKind, theta0: f64) -> f64 {
    let mb = Multibody::new(
        vec![rod()],
        vec![Joint {
            kind,
            parent: None,
            parent_point: Vector3::zeros(),
            rest: Rotation3::identity(),
        }],
    )
    .unwrap();
    let mut y = vec![0.0; mb.nq() + mb.nv()];
    match kind {
        JointKind::Revolute { .. } => y[0] = -theta0, // about +Y: −θ swings the bottom forward (+X)
        JointKind::Spherical => {
            let q = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -theta0);
            y[..4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        }
        _ => unreachable!(),
    }
    let control = StepControl {
        tolerance: 1e-12,
        initial_step: 1e-5,
        max_step: 1e-3,
        min_step: 1e-14,
        t_max: 10.0,
        max_steps: 10_000_000,
    };
    let mut ev = ComCrossesVertical {
        k: mb.kinematics_buffer(),
        mb: mb.clone(),
    };
    let mut sys = Sys::new(mb, vec![], G);
    let res = integrate(&mut sys, 0.0, &y, &control, &mut ev, &mut NoObserver).unwrap();
    assert_eq!(res.reason, StopReason::Recoiled);
    res.t
}

/// ω₀² = m g d / I_pivot for the rod: d = l/2, I_pivot = m(3r² + l²)/12 + m d².
fn omega0() -> f64 {
    let (r, l) = (0.06_f64, 0.35_f64);
    let i_pivot = (3.0 * r * r + l * l) / 12.0 + (l / 2.0).powi(2);
    (G * l / 2.0 / i_pivot).sqrt()
}

#[test]
fn pendulum_small_angle_period() {
    // T = 2π/ω₀ (1 + θ₀²/16 + …): at θ₀ = 1e-3 rad the correction is 6e-8.
    let theta0 = 1e-3;
    let t_quarter = std::f64::consts::FRAC_PI_2 / omega0() * (1.0 + theta0 * theta0 / 16.0);
    for kind in [
        JointKind::Revolute { axis: Vector3::y() },
        JointKind::Spherical,
    ] {
        let t = quarter_period(kind, theta0);
        assert!(
            (t - t_quarter).abs() / t_quarter < 1e-8,
            "{kind:?}: {t} vs {t_quarter}"
        );
    }
}

#[test]
fn pendulum_large_angle_period() {
    // T = (4/ω₀)·K(sin(θ₀/2)); quarter period K/ω₀, at θ₀ = 2.5 rad (143°).
    let theta0: f64 = 2.5;
    let t_quarter = elliptic_k((theta0 / 2.0).sin()) / omega0();
    for kind in [
        JointKind::Revolute { axis: Vector3::y() },
        JointKind::Spherical,
    ] {
        let t = quarter_period(kind, theta0);
        assert!(
            (t - t_quarter).abs() / t_quarter < 1e-8,
            "{kind:?}: {t} vs {t_quarter}"
        );
    }
    // The large-angle period is 1.5× the small-angle one at this amplitude: the
    // test distinguishes the two.
    assert!(t_quarter * omega0() / std::f64::consts::FRAC_PI_2 > 1.4);
}

/// Event: the two bodies' separation falls to the spring's natural length.
struct SeparationAtRest {
    mb: Multibody,
    k: BodyKinematics,
    rest: f64,
}
impl Event for SeparationAtRest {
    fn value(&mut self, _t: f64, y: &[f64]) -> f64 {
        let (q, v) = y.split_at(self.mb.nq());
        self.mb.kinematics(q, v, &mut self.k);
        (self.k.com[1] - self.k.com[0]).norm() - self.rest
    }
}

#[test]
fn two_body_spring_oscillator() {
    // Two free spheres (2 kg and 3 kg) joined centre to centre by a 500 N/m spring
    // of natural length 0.4 m, released from rest stretched by 0.05 m:
    // ω = √(k/μ), μ = m₁m₂/(m₁+m₂); the separation reaches L₀ at T/4 = π/(2ω), and
    // the centre of mass stays put.
    let (m1, m2, k, l0, a) = (2.0, 3.0, 500.0, 0.4, 0.05);
    let sphere = |name: &str, m: f64| {
        Body::from_shape(
            name,
            m,
            Shape::Sphere { radius: 0.05 },
            Vector3::zeros(),
            Rotation3::identity(),
        )
    };
    let free = Joint {
        kind: JointKind::Free,
        parent: None,
        parent_point: Vector3::zeros(),
        rest: Rotation3::identity(),
    };
    let mb = Multibody::new(
        vec![sphere("a", m1), sphere("b", m2)],
        vec![free.clone(), free],
    )
    .unwrap();
    let spring = SpringDamper {
        body_a: 0,
        point_a: Vector3::zeros(),
        body_b: 1,
        point_b: Vector3::zeros(),
        stiffness: k,
        damping: 0.0,
        natural_length: l0,
        law: SpringLaw::Linear,
    };
    let mut y = vec![0.0; mb.nq() + mb.nv()];
    let mut q = mb.neutral_q();
    q[7] = l0 + a; // body b's x
    y[..mb.nq()].copy_from_slice(q.as_slice());
    let control = StepControl {
        tolerance: 1e-12,
        initial_step: 1e-5,
        max_step: 1e-3,
        min_step: 1e-14,
        t_max: 10.0,
        max_steps: 10_000_000,
    };
    let mut ev = SeparationAtRest {
        k: mb.kinematics_buffer(),
        mb: mb.clone(),
        rest: l0,
    };
    let mut sys = Sys::new(mb.clone(), vec![spring], 0.0);
    let res = integrate(&mut sys, 0.0, &y, &control, &mut ev, &mut NoObserver).unwrap();
    let mu = m1 * m2 / (m1 + m2);
    let expected = std::f64::consts::FRAC_PI_2 / (k / mu).sqrt();
    assert!(
        (res.t - expected).abs() / expected < 1e-9,
        "{} vs {expected}",
        res.t
    );
    let mut kin = mb.kinematics_buffer();
    let (qe, ve) = res.y.split_at(mb.nq());
    mb.kinematics(qe, ve, &mut kin);
    let com = (kin.com[0] * m1 + kin.com[1] * m2) / (m1 + m2);
    approx::assert_abs_diff_eq!(com.x, m2 * (l0 + a) / (m1 + m2), epsilon = 1e-12);
    // At T/4 the relative speed is a·ω.
    let vrel = (kin.vel[1] - kin.vel[0]).norm();
    approx::assert_relative_eq!(vrel, a * (k / mu).sqrt(), max_relative = 1e-8);
}

#[test]
fn composite_mass_matrix_and_tree_factorisation_match_the_dense_forms() {
    // The composite-rigid-body mass matrix against Σ mJᵀJ + JᵀIJ from the body
    // Jacobians, and the no-fill LᵀL solve against nalgebra's dense Cholesky, on the
    // full 13-body model in a tumbling state.
    use triceps_sim::{Model, Parameters, PostureLibrary, Side};
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let p = lib.set("equinus").unwrap().posture("preswing").unwrap();
    let mut q = model.start_coordinates(p, Side::Left).unwrap();
    let mb = model.multibody();
    // Tilt the pelvis so no axis is aligned with the lab.
    let o = mb.q_offset(0) + 3;
    let r = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
    q[o] = r.w;
    q[o + 1] = r.i;
    q[o + 2] = r.j;
    q[o + 3] = r.k;
    let v: Vec<f64> = (0..mb.nv()).map(|i| (i as f64 * 0.37).cos()).collect();
    let mut k = mb.kinematics_buffer();
    mb.kinematics(q.as_slice(), &v, &mut k);
    let mut m1 = DMatrix::zeros(mb.nv(), mb.nv());
    let mut m2 = DMatrix::zeros(mb.nv(), mb.nv());
    mb.mass_matrix(&k, &mut m1);
    mb.mass_matrix_jacobian(&k, &mut m2);
    assert!((&m1 - &m2).abs().max() < 1e-12 * m2.abs().max());
    let rhs = DVector::from_fn(mb.nv(), |i, _| (i as f64).sin());
    let dense = m2.clone().cholesky().unwrap().solve(&rhs);
    let mut x = rhs.clone();
    assert!(mb.solve_mass(&mut m1, &mut x));
    assert!((&x - &dense).abs().max() < 1e-9 * dense.abs().max());
}

#[test]
fn articulated_body_solve_matches_the_dense_cholesky() {
    // M x = τ by the articulated-body recursion (never forming M) against nalgebra's
    // dense Cholesky of the Jacobian-built mass matrix, on the full 13-body model in
    // tumbling states of both legs and several right-hand sides.
    use triceps_sim::{Model, Parameters, PostureLibrary, Side};
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let mb = model.multibody();
    let mut k = mb.kinematics_buffer();
    for (case, (posture, side)) in [
        ("preswing", Side::Left),
        ("mid_stance", Side::Right),
        ("initial_contact", Side::Right),
    ]
    .into_iter()
    .enumerate()
    {
        let p = lib.set("equinus").unwrap().posture(posture).unwrap();
        let mut q = model.start_coordinates(p, side).unwrap();
        let o = mb.q_offset(0) + 3;
        let c = case as f64;
        let r = nalgebra::UnitQuaternion::from_euler_angles(0.3 - c, -0.2 + 0.5 * c, 0.7 * c);
        q[o] = r.w;
        q[o + 1] = r.i;
        q[o + 2] = r.j;
        q[o + 3] = r.k;
        let v: Vec<f64> = (0..mb.nv()).map(|i| (i as f64 * 0.37 + c).cos()).collect();
        mb.kinematics(q.as_slice(), &v, &mut k);
        let mut m = DMatrix::zeros(mb.nv(), mb.nv());
        mb.mass_matrix_jacobian(&k, &mut m);
        let chol = m.clone().cholesky().unwrap();
        for shift in [0.0, 1.3, 2.9] {
            let rhs = DVector::from_fn(mb.nv(), |i, _| (i as f64 + shift).sin() * 10.0);
            let dense = chol.solve(&rhs);
            let mut x = rhs.clone();
            assert!(mb.solve_mass_articulated(&mut k, x.as_mut_slice()));
            let err = (&x - &dense).abs().max();
            assert!(
                err < 1e-9 * dense.abs().max(),
                "{posture}: max |Δx| {err:e} against {:e}",
                dense.abs().max()
            );
        }
    }
}

#[test]
fn articulated_body_accelerations_match_the_generalised_forces_and_dense_solve() {
    // The engine's one-pass accelerations, M⁻¹(τ + Q − h) with the body wrenches and
    // velocity products as the recursion's bias forces, against the reference path:
    // Q − h by the O(n) backward pass (`generalized_forces`), then nalgebra's dense
    // Cholesky of the Jacobian-built mass matrix. Tumbling state, forces and torques on
    // five bodies, joint-space torques on every degree of freedom.
    use triceps_sim::{Model, Parameters, PostureLibrary, Side};
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let mb = model.multibody();
    let p = lib.set("equinus").unwrap().posture("mid_stance").unwrap();
    let q = model.start_coordinates(p, Side::Right).unwrap();
    let v: Vec<f64> = (0..mb.nv()).map(|i| (i as f64 * 0.61).sin()).collect();
    let mut k = mb.kinematics_buffer();
    mb.kinematics(q.as_slice(), &v, &mut k);
    mb.clear_wrenches(&mut k);
    for (n, body) in [0, 1, 4, 9, 12].into_iter().enumerate() {
        let c = n as f64;
        let x = k.com[body] + Vector3::new(0.05 * c, -0.02, 0.1);
        mb.add_body_force(&mut k, body, &x, &Vector3::new(10.0 - c, 3.0 * c, -40.0));
        mb.add_body_torque(&mut k, body, &Vector3::new(0.5, -c, 0.2 * c));
    }
    let tau: Vec<f64> = (0..mb.nv()).map(|i| (i as f64 * 0.37).cos()).collect();
    let mut reference = k.clone();
    let mut rhs = DVector::from_vec(tau.clone());
    mb.generalized_forces(&mut reference, rhs.as_mut_slice());
    let mut m = DMatrix::zeros(mb.nv(), mb.nv());
    mb.mass_matrix_jacobian(&reference, &mut m);
    let dense = m.cholesky().unwrap().solve(&rhs);
    let mut x = tau;
    assert!(mb.accelerations(&mut k, &mut x));
    let err = (DVector::from_vec(x) - &dense).abs().max();
    assert!(
        err < 1e-9 * dense.abs().max(),
        "max |Δv̇| {err:e} against {:e}",
        dense.abs().max()
    );
}

//! Free flight of the whole body without damping and without the floor: energy and
//! linear and angular momentum are conserved, and the joints hold.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use triceps_sim::integrate::{integrate, NoEvent, Observer, StepControl};

use triceps_sim::{Activation, ContactMode, Model, Muscle, Parameters, PostureLibrary, Side};

/// The conservation checks of docs/specification/model.md: relative drift over 2 s.
const CONSERVATION_REL_TOL: f64 = 1e-8;
/// Joint constraint drift (m).
const JOINT_DRIFT_TOL_M: f64 = 1e-9;
/// Integrator tolerance used for these checks (tighter than the default 1e-8, so the
/// integrator's own error sits well below the conservation bound).
const CHECK_TOLERANCE: f64 = 1e-12;

fn undamped() -> Parameters {
    let mut p = Parameters::default();
    for name in [
        "spring_damping_n_s_per_m",
        "spine_twist_damping_n_m_s_per_rad",
        "neck_twist_damping_n_m_s_per_rad",
        "muscle_damping_n_s_per_m",
        "joint_stop_damping_n_m_s_per_rad",
    ] {
        p.set(name, "0").unwrap();
    }
    p.set("tolerance", &CHECK_TOLERANCE.to_string()).unwrap();
    p
}

struct Record<'a> {
    model: &'a Model,
    muscles: Vec<triceps_sim::spring::SpringDamper>,
    e0: Option<f64>,
    p_scale: f64,
    p0: Vector3<f64>,
    l0: Vector3<f64>,
    max_e: f64,
    max_p: f64,
    max_l: f64,
    max_joint: f64,
    max_quat: f64,
}

fn quat(w: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(w[0], w[1], w[2], w[3]))
}

impl Observer for Record<'_> {
    fn observe(&mut self, t: f64, y: &[f64]) {
        let mb = self.model.multibody();
        let (q, v) = y.split_at(mb.nq());
        let e = self.model.energy(q, v, &self.muscles);
        let e0 = *self.e0.get_or_insert(e);
        self.max_e = self.max_e.max((e - e0).abs() / e0.abs());
        let mut k = mb.kinematics_buffer();
        mb.kinematics(q, v, &mut k);
        let (p, l) = mb.momentum(&k);
        // Momentum scale: Σ m|v_c| and Σ |r×m v_c| + |Iω| at this instant (kg·m/s,
        // kg·m²/s), floored at the peak seen so far.
        let mut ps: f64 = 0.0;
        let mut ls: f64 = 0.0;
        for (i, b) in mb.bodies().iter().enumerate() {
            let vc = mb.point_velocity(&k, i, &k.com[i]);
            ps += b.mass * vc.norm();
            let iw = k.rot[i] * b.inertia * k.rot[i].transpose();
            ls += k.com[i].cross(&(vc * b.mass)).norm() + (iw * k.omega[i]).norm();
        }
        self.p_scale = self.p_scale.max(ps).max(ls);
        if t > 0.0 {
            // Under gravity the momentum changes by the weight's impulse, −M·g·t·ẑ.
            let g = self.model.parameters().gravity_m_s2;
            let expected = self.p0 - Vector3::z() * (mb.total_mass() * g * t);
            self.max_p = self.max_p.max((p - expected).norm() / self.p_scale);
            self.max_l = self.max_l.max((l - self.l0).norm() / self.p_scale);
        } else {
            self.p0 = p;
            self.l0 = l;
        }
        // Joint constraints from the body poses alone: each child's proximal joint
        // centre, as a point of the parent, coincides with the child's origin.
        let c = self.model.configuration(t, q);
        let pose = |i: usize| {
            (
                Vector3::from(c.bodies[i].origin_m),
                quat(c.bodies[i].orientation_wxyz),
            )
        };
        for (i, j) in mb.joints().iter().enumerate() {
            let Some(par) = j.parent else { continue };
            let (op, rp) = pose(par);
            let (oc, rc) = pose(i);
            let jc = op + rp * j.parent_point;
            let d = match j.kind {
                triceps_sim::joint::JointKind::SphericalSlide { axis } => {
                    // On the slide line through the hinge along the child's axis.
                    let u = rc * axis;
                    let r = oc - jc;
                    (r - u * u.dot(&r)).norm()
                }
                triceps_sim::joint::JointKind::Revolute { axis } => {
                    // Coincident centres, and the hinge axis is the same line in
                    // both bodies (0.1 m lever turns the angle into a distance).
                    let ap = rp * (j.rest * axis);
                    let ac = rc * axis;
                    (oc - jc).norm().max(0.1 * ap.cross(&ac).norm())
                }
                _ => (oc - jc).norm(),
            };
            self.max_joint = self.max_joint.max(d);
        }
        self.max_quat = self.max_quat.max(mb.quaternion_norm_error(q));
    }
}

fn free_flight(posture: &str, activation: &[(Muscle, Side)], spin: bool) -> Record<'static> {
    free_flight_with(undamped(), posture, activation, spin)
}

fn free_flight_with(
    params: Parameters,
    posture: &str,
    activation: &[(Muscle, Side)],
    spin: bool,
) -> Record<'static> {
    let model: &'static Model = Box::leak(Box::new(
        Model::new(params).unwrap().with_contact(ContactMode::Off),
    ));
    let lib = PostureLibrary::builtin().unwrap();
    let post = lib
        .set("equinus")
        .unwrap()
        .posture(posture)
        .unwrap()
        .clone();
    let q0 = model.start_coordinates(&post, Side::Right).unwrap();
    let act = Activation {
        muscles: activation.to_vec(),
    };
    let muscles = model.muscles_at(&act, q0.as_slice());
    let mb = model.multibody();
    let mut y0 = vec![0.0; mb.nq() + mb.nv()];
    y0[..mb.nq()].copy_from_slice(q0.as_slice());
    if spin {
        // Give every degree of freedom a velocity so all terms of the equations act.
        for i in 0..mb.nv() {
            y0[mb.nq() + i] = 0.3 * ((i as f64) * 1.7).sin();
        }
    }
    let mut rec = Record {
        model,
        muscles: muscles.clone(),
        e0: None,
        p_scale: 0.0,
        p0: Vector3::zeros(),
        l0: Vector3::zeros(),
        max_e: 0.0,
        max_p: 0.0,
        max_l: 0.0,
        max_joint: 0.0,
        max_quat: 0.0,
    };
    let p = model.parameters();
    let control = StepControl {
        tolerance: p.tolerance,
        initial_step: 1e-5,
        max_step: 1e-3,
        min_step: 1e-14,
        t_max: 2.0,
        max_steps: 10_000_000,
    };
    let mut sys = model.dynamics(muscles);
    let res = integrate(&mut sys, 0.0, &y0, &control, &mut NoEvent, &mut rec).unwrap();
    assert_eq!(res.reason, triceps_sim::StopReason::TimeLimit);
    assert!((res.t - 2.0).abs() < 1e-12);
    rec
}

fn check(rec: &Record) {
    eprintln!(
        "energy {:e}, linear momentum {:e}, angular momentum {:e}, joint {:e} m, quaternion {:e}",
        rec.max_e, rec.max_p, rec.max_l, rec.max_joint, rec.max_quat
    );
    assert!(
        rec.max_e < CONSERVATION_REL_TOL,
        "energy drift {:e}",
        rec.max_e
    );
    assert!(
        rec.max_p < CONSERVATION_REL_TOL,
        "linear momentum drift {:e}",
        rec.max_p
    );
    assert!(
        rec.max_l < CONSERVATION_REL_TOL,
        "angular momentum drift {:e}",
        rec.max_l
    );
    assert!(
        rec.max_joint < JOINT_DRIFT_TOL_M,
        "joint drift {:e} m",
        rec.max_joint
    );
    assert!(
        rec.max_quat < 1e-12,
        "quaternion norm drift {:e}",
        rec.max_quat
    );
}

#[test]
fn muscle_driven_free_flight_conserves_energy_and_momentum() {
    // Both muscles of the right leg and soleus of the left: asymmetric, so every
    // momentum component is exercised; energy starts as 0.25 + 0.125 J of spring work.
    let rec = free_flight(
        "mid_stance",
        &[(Muscle::Both, Side::Right), (Muscle::Soleus, Side::Left)],
        false,
    );
    check(&rec);
    assert!(rec.e0.unwrap() > 0.3);
}

#[test]
fn tumbling_free_flight_conserves_energy_and_momentum() {
    // Every degree of freedom moving: exercises the gyroscopic and Coriolis terms,
    // the quaternion kinematics, the joint stops and the spine's twist springs.
    let rec = free_flight("crouch", &[(Muscle::Gastrocnemius, Side::Right)], true);
    check(&rec);
}

#[test]
fn falling_body_conserves_energy_with_gravity_on() {
    // Gravity as a parameter: kinetic + elastic + m·g·z is conserved, and the total
    // linear momentum grows as −M·g·t along Z (a free fall of the centre of mass).
    let mut p = undamped();
    p.set("gravity_m_s2", "9.81").unwrap();
    let rec = free_flight_with(
        p,
        "loading_response",
        &[(Muscle::Soleus, Side::Right)],
        false,
    );
    eprintln!("gravity: energy drift {:e}", rec.max_e);
    assert!(
        rec.max_e < CONSERVATION_REL_TOL,
        "energy drift {:e}",
        rec.max_e
    );
    assert!(
        rec.max_p < CONSERVATION_REL_TOL,
        "momentum vs −M·g·t: {:e}",
        rec.max_p
    );
    assert!(rec.max_joint < JOINT_DRIFT_TOL_M);
}

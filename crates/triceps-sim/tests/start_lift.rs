//! A swing foot that would start below the floor is lifted by the least extra hip and
//! knee flexion in the swing leg's own ratio (`Model::start`); the shipped postures
//! need no lift, so every default result is unchanged.

use triceps_sim::model::leg_bodies;
use triceps_sim::posture::LegAngles;
use triceps_sim::{Model, Parameters, Posture, PostureLibrary, Side, SimError};

fn model() -> Model {
    Model::new(Parameters::default()).unwrap()
}

/// The lowest sole corner of `side`'s foot at coordinates `q` (m).
fn lowest(model: &Model, q: &nalgebra::DVector<f64>, side: Side) -> f64 {
    let mb = model.multibody();
    let mut k = mb.kinematics_buffer();
    mb.kinematics(q.as_slice(), &vec![0.0; mb.nv()], &mut k);
    let (_, _, foot) = leg_bodies(side);
    model
        .contact_points()
        .iter()
        .filter(|c| c.body == foot)
        .map(|c| mb.point(&k, c.body, &c.local).z)
        .fold(f64::INFINITY, f64::min)
}

/// The shipped toe-off with 5° more stance-knee flexion and 5° less hip flexion:
/// the shorter stance leg puts the swing foot (hip 20°, knee 50°) into the floor,
/// the case the sensitivity study's samples met.
fn deep_toe_off() -> Posture {
    let lib = PostureLibrary::builtin().unwrap();
    let mut p = lib
        .set("equinus")
        .unwrap()
        .posture("toe_off")
        .unwrap()
        .clone();
    p.simulated.knee_flexion_deg += 5.0;
    p.simulated.hip_flexion_deg -= 5.0;
    p
}

fn with_swing(p: &Posture, hip: f64, knee: f64) -> Posture {
    let mut q = p.clone();
    q.other = LegAngles {
        hip_flexion_deg: hip,
        knee_flexion_deg: knee,
        ankle: p.other.ankle,
    };
    q
}

#[test]
fn the_shipped_postures_need_no_lift() {
    let m = model();
    for set in &PostureLibrary::builtin().unwrap().sets {
        for p in &set.postures {
            for side in [Side::Right, Side::Left] {
                let s = m.start(p, side).unwrap();
                assert_eq!(s.swing_lift, None, "{} {} {side:?}", set.name, p.name);
            }
        }
    }
}

#[test]
fn a_swing_foot_below_the_floor_is_lifted_by_the_least_flexion_in_its_own_ratio() {
    let m = model();
    let p = deep_toe_off();
    let (h0, k0) = (p.other.hip_flexion_deg, p.other.knee_flexion_deg);
    let s = m.start(&p, Side::Right).unwrap();
    let lift = s
        .swing_lift
        .expect("the swing foot penetrates and is lifted");
    assert!(lift.penetration_m > 1e-4, "{lift:?}");
    assert!(lift.hip_flexion_deg > 0.0 && lift.knee_flexion_deg > 0.0);
    // In the ratio of the swing leg's own flexion.
    approx::assert_relative_eq!(
        lift.hip_flexion_deg / lift.knee_flexion_deg,
        h0 / k0,
        max_relative = 1e-12
    );
    // The lifted foot's lowest corner is on the floor, the stance foot's too.
    approx::assert_abs_diff_eq!(lowest(&m, &s.coordinates, Side::Left), 0.0, epsilon = 1e-12);
    approx::assert_abs_diff_eq!(
        lowest(&m, &s.coordinates, Side::Right),
        0.0,
        epsilon = 1e-12
    );
    // The same start as a posture file holding the lifted swing leg: no lift needed.
    let lifted = with_swing(&p, h0 + lift.hip_flexion_deg, k0 + lift.knee_flexion_deg);
    let again = m.start(&lifted, Side::Right).unwrap();
    assert_eq!(again.swing_lift, None);
    let d = (&again.coordinates - &s.coordinates).amax();
    assert!(d < 1e-12, "same coordinates: {d}");
    // The least: 0.1 % less of it still leaves the foot below the floor (by about
    // 0.1 % of the depth: the height is near linear in the lift).
    let short = with_swing(
        &p,
        h0 + 0.999 * lift.hip_flexion_deg,
        k0 + 0.999 * lift.knee_flexion_deg,
    );
    let rest = m.start(&short, Side::Right).unwrap().swing_lift.unwrap();
    assert!(rest.penetration_m > 0.0 && rest.penetration_m < 1e-2 * lift.penetration_m);
}

#[test]
fn a_lifted_run_reports_its_lift_and_mirrors() {
    let m = model();
    let p = deep_toe_off();
    let right = m.run(&p, triceps_sim::Muscle::Soleus, Side::Right).unwrap();
    let left = m.run(&p, triceps_sim::Muscle::Soleus, Side::Left).unwrap();
    assert!(right.recoiled);
    let (r, l) = (right.swing_lift.unwrap(), left.swing_lift.unwrap());
    approx::assert_abs_diff_eq!(r.hip_flexion_deg, l.hip_flexion_deg, epsilon = 1e-9);
    approx::assert_abs_diff_eq!(r.knee_flexion_deg, l.knee_flexion_deg, epsilon = 1e-9);
    approx::assert_abs_diff_eq!(r.penetration_m, l.penetration_m, epsilon = 1e-12);
    for (a, b) in right
        .changes_deg
        .values()
        .iter()
        .zip(left.changes_deg.values())
    {
        approx::assert_abs_diff_eq!(a, &b, epsilon = 1e-6);
    }
    // In the run's JSON; a run without a lift has no such key (simulate's output
    // for the shipped postures is unchanged).
    let json = serde_json::to_value(&right).unwrap();
    assert!(json["swing_lift"]["knee_flexion_deg"].as_f64().unwrap() > 0.0);
    let lib = PostureLibrary::builtin().unwrap();
    let plain = m
        .run(
            lib.set("equinus").unwrap().posture("toe_off").unwrap(),
            triceps_sim::Muscle::Soleus,
            Side::Right,
        )
        .unwrap();
    assert!(serde_json::to_value(&plain)
        .unwrap()
        .get("swing_lift")
        .is_none());
}

#[test]
fn a_swing_leg_without_flexion_to_scale_is_still_an_error() {
    // A straight swing leg beside a flexed stance leg: nothing to scale.
    let p = with_swing(&deep_toe_off(), 0.0, 0.0);
    match model().start(&p, Side::Right) {
        Err(SimError::StartPenetrates { posture, body, .. }) => {
            assert_eq!(posture, "toe_off");
            assert_eq!(body, "foot_l");
        }
        other => panic!("expected StartPenetrates, got {other:?}"),
    }
}

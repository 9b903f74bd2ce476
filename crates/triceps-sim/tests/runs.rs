//! Whole-body runs: start postures, mirror, symmetry, the knee stop, and the
//! insensitivity of the reported angles to contact stiffness and tolerance.

use std::sync::OnceLock;

use triceps_sim::model::leg_bodies;
use triceps_sim::{
    Activation, Model, Muscle, Parameters, PostureLibrary, PostureSet, RunResult, Side,
};

/// docs/specification/model.md: halving/doubling contact stiffness changes no reported angle by more.
const CONTACT_STIFFNESS_ANGLE_TOL_DEG: f64 = 0.3;
/// docs/specification/model.md: penetration stays under this (m).
const PENETRATION_TOL_M: f64 = 1e-3;
/// docs/specification/model.md: tightening the tolerance 10× changes no reported angle by more.
const TOLERANCE_ANGLE_TOL_DEG: f64 = 0.01;
/// docs/specification/model.md: left equals mirrored right, and symmetric runs are symmetric, to this.
const MIRROR_TOL: f64 = 1e-9;
/// docs/specification/model.md: with the stop on, no run ends with knee flexion below this (deg).
const KNEE_STOP_TOL_DEG: f64 = -0.1;

fn library() -> &'static PostureLibrary {
    static LIB: OnceLock<PostureLibrary> = OnceLock::new();
    LIB.get_or_init(|| PostureLibrary::builtin().unwrap())
}

fn sweep_with(set: &str, changes: &[(&str, String)]) -> Vec<RunResult> {
    let mut p = Parameters::default();
    for (n, v) in changes {
        p.set(n, v).unwrap();
    }
    let model = Model::new(p).unwrap();
    model
        .sweep(library().set(set).unwrap(), &Muscle::ALL, Side::Right)
        .unwrap()
}

fn base(set: &str) -> &'static [RunResult] {
    static EQ: OnceLock<Vec<RunResult>> = OnceLock::new();
    static PE: OnceLock<Vec<RunResult>> = OnceLock::new();
    match set {
        "equinus" => EQ.get_or_init(|| sweep_with("equinus", &[])),
        _ => PE.get_or_init(|| sweep_with("perry", &[])),
    }
}

fn max_change(a: &[RunResult], b: &[RunResult]) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for (x, y) in a.iter().zip(b) {
        assert_eq!((&x.posture, x.muscle), (&y.posture, y.muscle));
        for (i, (u, v)) in x
            .changes_deg
            .values()
            .iter()
            .zip(y.changes_deg.values())
            .enumerate()
        {
            let d = (u - v).abs();
            if d > worst.0 {
                worst = (
                    d,
                    format!(
                        "{} {} {}",
                        x.posture,
                        x.muscle.name(),
                        triceps_sim::Angles::NAMES[i]
                    ),
                );
            }
        }
    }
    worst
}

#[test]
fn every_run_recoils_and_reports_finite_angles() {
    for set in ["equinus", "perry"] {
        let runs = base(set);
        assert_eq!(runs.len(), 24);
        for r in runs {
            assert!(
                r.recoiled,
                "{set} {} {} did not recoil",
                r.posture,
                r.muscle.name()
            );
            assert!(r.recoil_time_s > 0.0 && r.recoil_time_s < 2.0);
            assert!(r.changes_deg.values().iter().all(|x| x.is_finite()));
        }
    }
}

#[test]
fn soleus_recoil_plantarflexion_is_set_by_geometry_alone() {
    // Soleus spans only the ankle: its length is a function of the ankle angle, so
    // at recoil (length − 50 mm) the plantarflexion change depends only on the start
    // ankle angle. Equinus standing and preswing both start at 15° plantarflexion.
    let runs = base("equinus");
    let get = |p: &str| {
        runs.iter()
            .find(|r| r.posture == p && r.muscle == Muscle::Soleus)
            .unwrap()
    };
    approx::assert_abs_diff_eq!(
        get("standing").changes_deg.ankle_plantarflexion,
        get("preswing").changes_deg.ankle_plantarflexion,
        epsilon = 1e-6
    );
}

#[test]
fn no_start_posture_penetrates_and_the_simulated_foot_touches() {
    let model = Model::new(Parameters::default()).unwrap();
    let mb = model.multibody();
    for set in &library().sets {
        for posture in &set.postures {
            for side in [Side::Right, Side::Left] {
                let q = model.start_coordinates(posture, side).unwrap();
                let mut k = mb.kinematics_buffer();
                mb.kinematics(q.as_slice(), &vec![0.0; mb.nv()], &mut k);
                let (_, _, foot) = leg_bodies(side);
                let mut lowest_sim = f64::INFINITY;
                for c in model.contact_points() {
                    let z = mb.point(&k, c.body, &c.local).z;
                    assert!(
                        z >= -1e-12,
                        "{} {} {side:?} penetrates: {z}",
                        set.name,
                        posture.name
                    );
                    if c.body == foot {
                        lowest_sim = lowest_sim.min(z);
                    }
                }
                approx::assert_abs_diff_eq!(lowest_sim, 0.0, epsilon = 1e-12);
            }
        }
    }
}

fn mirrored_equal(right: &RunResult, left: &RunResult) {
    let ctx = format!("{} {}", right.posture, right.muscle.name());
    assert_eq!(right.stop_reason, left.stop_reason, "{ctx}");
    assert!(
        (right.recoil_time_s - left.recoil_time_s).abs() < MIRROR_TOL,
        "{ctx}"
    );
    let d = right.changes_deg.max_abs_difference(&left.changes_deg);
    assert!(d < MIRROR_TOL, "{ctx}: changes differ by {d:e} deg");
    // Every body of the left run is the mirror (y → −y, R ↔ L) of the right run's.
    let swap = |name: &str| {
        if let Some(s) = name.strip_suffix("_r") {
            format!("{s}_l")
        } else if let Some(s) = name.strip_suffix("_l") {
            format!("{s}_r")
        } else {
            name.to_owned()
        }
    };
    for b in &right.end.bodies {
        let m = left
            .end
            .bodies
            .iter()
            .find(|x| x.name == swap(&b.name))
            .unwrap();
        let [x, y, z] = b.com_m;
        let [mx, my, mz] = m.com_m;
        let e = (x - mx).abs().max((y + my).abs()).max((z - mz).abs());
        assert!(
            e < MIRROR_TOL,
            "{ctx}: {} mirrored position error {e:e} m",
            b.name
        );
        // Mirror of a rotation quaternion (w, x, y, z) about the XZ plane: (w, −x, y, −z),
        // up to the quaternion's sign.
        let [w, qx, qy, qz] = b.orientation_wxyz;
        let [mw, mqx, mqy, mqz] = m.orientation_wxyz;
        let e1 = (w - mw)
            .abs()
            .max((qx + mqx).abs())
            .max((qy - mqy).abs())
            .max((qz + mqz).abs());
        let e2 = (w + mw)
            .abs()
            .max((qx - mqx).abs())
            .max((qy + mqy).abs())
            .max((qz - mqz).abs());
        assert!(
            e1.min(e2) < MIRROR_TOL,
            "{ctx}: {} mirrored orientation error",
            b.name
        );
    }
}

/// Integrator tolerance of the mirror check. The left and right runs are the same
/// physics, but the floating-point sums over the tree run in a different order, so
/// the adaptive step sequences part at the contact and friction kinks and the two
/// runs differ at the level of the integration error (≈ 1e-7° at the default 1e-8);
/// at 1e-11 that error is far below the 1e-9 of the check.
const MIRROR_INTEGRATOR_TOLERANCE: &str = "1e-11";

#[test]
fn left_run_equals_mirrored_right_run() {
    let mut p = Parameters::default();
    p.set("tolerance", MIRROR_INTEGRATOR_TOLERANCE).unwrap();
    let model = Model::new(p).unwrap();
    let set = library().set("equinus").unwrap();
    for (posture, muscle) in [
        ("standing", Muscle::Soleus),
        ("initial_contact", Muscle::Gastrocnemius),
        ("mid_stance", Muscle::Both),
        ("preswing", Muscle::Soleus),
        ("toe_off", Muscle::Gastrocnemius),
        ("crouch", Muscle::Both),
    ] {
        let p = set.posture(posture).unwrap();
        let r = model.run(p, muscle, Side::Right).unwrap();
        let l = model.run(p, muscle, Side::Left).unwrap();
        assert_eq!(l.side, Side::Left);
        mirrored_equal(&r, &l);
    }
}

fn symmetric_run(
    set: &PostureSet,
    posture: &str,
    muscle: Muscle,
) -> (RunResult, triceps_sim::Angles) {
    let model = Model::new(Parameters::default()).unwrap();
    let p = set.posture(posture).unwrap();
    let r = model
        .run_activation(
            p,
            Side::Right,
            &Activation {
                muscles: vec![(muscle, Side::Right), (muscle, Side::Left)],
            },
            muscle,
            None,
        )
        .unwrap();
    let left = model
        .reported_angles(&r.end, &r.start, Side::Left)
        .minus(&model.reported_angles(&r.start, &r.start, Side::Left));
    (r, left)
}

#[test]
fn symmetric_bilateral_runs_have_no_frontal_or_transverse_change() {
    for set in ["equinus", "perry"] {
        let s = library().set(set).unwrap();
        for posture in ["standing", "crouch"] {
            for muscle in Muscle::ALL {
                let (r, left) = symmetric_run(s, posture, muscle);
                let c = r.changes_deg;
                let ctx = format!("{set} {posture} {}", muscle.name());
                assert!(r.recoiled, "{ctx}");
                assert!(
                    c.pelvic_obliquity.abs() < MIRROR_TOL,
                    "{ctx}: obliquity {:e}",
                    c.pelvic_obliquity
                );
                assert!(
                    c.pelvic_retraction.abs() < MIRROR_TOL,
                    "{ctx}: retraction {:e}",
                    c.pelvic_retraction
                );
                // Hip rotation: by mirror symmetry the two hips rotate alike (each
                // reported in its own side's signs); a symmetric motion does not make
                // them zero (the 15° toe-out turns the plantarflexion moment into a
                // rotation moment at each hip), so the check is right = left.
                let d = c.max_abs_difference(&left);
                assert!(
                    d < MIRROR_TOL,
                    "{ctx}: right and left hip/leg angles differ by {d:e} deg"
                );
                // The sagittal response is not zero: the check is not vacuous.
                assert!(c.ankle_plantarflexion > 1.0, "{ctx}");
            }
        }
    }
}

#[test]
fn knee_stop_holds() {
    for set in ["equinus", "perry"] {
        for r in base(set) {
            assert!(
                r.stats.end_min_knee_flexion_deg >= KNEE_STOP_TOL_DEG,
                "{set} {} {}: knee flexion {} deg at the end",
                r.posture,
                r.muscle.name(),
                r.stats.end_min_knee_flexion_deg
            );
        }
    }
    // And with the stop off the knee does hyperextend in standing soleus: the stop
    // is what holds it.
    let mut p = Parameters::default();
    p.set("knee_stop", "off").unwrap();
    let model = Model::new(p).unwrap();
    let standing = library()
        .set("equinus")
        .unwrap()
        .posture("standing")
        .unwrap();
    let r = model.run(standing, Muscle::Soleus, Side::Right).unwrap();
    assert!(
        r.stats.end_min_knee_flexion_deg < KNEE_STOP_TOL_DEG,
        "{}",
        r.stats.end_min_knee_flexion_deg
    );
}

#[test]
fn contact_stiffness_insensitivity_and_penetration() {
    let k0 = Parameters::default().contact_stiffness_n_per_m;
    for set in ["equinus", "perry"] {
        let b = base(set);
        for factor in [0.5, 2.0] {
            let runs = sweep_with(
                set,
                &[("contact_stiffness_n_per_m", (k0 * factor).to_string())],
            );
            let (d, at) = max_change(b, &runs);
            let pen = runs
                .iter()
                .map(|r| r.stats.max_penetration_m)
                .fold(0.0, f64::max);
            eprintln!("{set}: contact stiffness ×{factor}: max angle change {d:.4} deg ({at}); max penetration {pen:.3e} m");
            assert!(
                d < CONTACT_STIFFNESS_ANGLE_TOL_DEG,
                "{set} ×{factor}: {d} deg at {at}"
            );
            assert!(
                pen < PENETRATION_TOL_M,
                "{set} ×{factor}: penetration {pen} m"
            );
        }
        let pen = b
            .iter()
            .map(|r| r.stats.max_penetration_m)
            .fold(0.0, f64::max);
        eprintln!("{set}: default stiffness: max penetration {pen:.3e} m");
        assert!(pen < PENETRATION_TOL_M);
    }
}

#[test]
fn tolerance_insensitivity() {
    let tol = Parameters::default().tolerance;
    for set in ["equinus", "perry"] {
        let runs = sweep_with(set, &[("tolerance", (tol * 0.1).to_string())]);
        let (d, at) = max_change(base(set), &runs);
        eprintln!("{set}: tolerance ×0.1: max angle change {d:.2e} deg ({at})");
        assert!(d < TOLERANCE_ANGLE_TOL_DEG, "{set}: {d} deg at {at}");
    }
}

#[test]
fn hip_angles_are_zero_in_neutral_standing() {
    // The thigh frame is parallel to the pelvis's in neutral standing (model.md):
    // the perry standing posture starts with every hip and pelvis angle at 0.
    let r = &base("perry")[0];
    assert_eq!(r.posture, "standing");
    let s = r.start_deg;
    for x in [
        s.pelvic_obliquity,
        s.pelvic_anterior_tilt,
        s.pelvic_retraction,
        s.hip_adduction,
        s.hip_extension,
        s.hip_internal_rotation,
        s.knee_extension,
        s.ankle_plantarflexion,
        s.foot_inclination,
    ] {
        approx::assert_abs_diff_eq!(x, 0.0, epsilon = 1e-9);
    }
}

#[test]
fn a_sweep_on_two_threads_equals_the_sequential_sweep_bit_for_bit() {
    let model = Model::new(Parameters::default()).unwrap();
    let set = library().set("equinus").unwrap();
    let parallel = model.sweep_on(set, &Muscle::ALL, Side::Right, 2).unwrap();
    let sequential = base("equinus");
    assert_eq!(parallel.len(), sequential.len());
    for (p, s) in parallel.iter().zip(sequential) {
        assert_eq!((&p.posture, p.muscle), (&s.posture, s.muscle));
        // Each run is independent and deterministic: identical, not merely close.
        assert_eq!(p.changes_deg.values(), s.changes_deg.values());
        assert_eq!(p.stats, s.stats);
    }
}

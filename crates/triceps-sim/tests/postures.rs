//! The shipped posture file and the parameter set: contents, validation, errors.

use std::path::Path;

use triceps_sim::{Model, Muscle, OtherLeg, Parameters, PostureError, PostureLibrary, Side};

/// docs/specification/model.md's table: (posture, hip flexion, knee flexion, perry ankle dorsiflexion).
const TABLE: [(&str, f64, f64, f64); 8] = [
    ("standing", 0.0, 0.0, 0.0),
    ("initial_contact", 30.0, 5.0, 0.0),
    ("loading_response", 25.0, 15.0, -10.0),
    ("mid_stance", 0.0, 5.0, 5.0),
    ("late_stance", -10.0, 5.0, 10.0),
    ("preswing", -5.0, 40.0, -15.0),
    ("toe_off", 0.0, 55.0, -20.0),
    ("crouch", 30.0, 40.0, 10.0),
];

/// Closed-form heel-up pitch of the sole (deg) for a level pelvis: shank pitched
/// φ = knee − hip about the lab Y axis, foot turned out 15° about the shank's long
/// axis, plantarflexed p about its own ankle axis:
/// pitch = asin(sin φ·cos 15°·cos p + cos φ·sin p).
fn pitch_deg(hip: f64, knee: f64, dorsi: f64) -> f64 {
    let (phi, p, t) = (
        (knee - hip).to_radians(),
        (-dorsi).to_radians(),
        15f64.to_radians(),
    );
    (phi.sin() * t.cos() * p.cos() + phi.cos() * p.sin())
        .asin()
        .to_degrees()
}

fn dorsi(p: &triceps_sim::Posture) -> f64 {
    match p.simulated.ankle {
        triceps_sim::posture::AnkleSetting::DorsiflexionDeg(d) => d,
        _ => panic!("posture ankles are angles"),
    }
}

#[test]
fn shipped_sets_hold_model_md_table() {
    let lib = PostureLibrary::builtin().unwrap();
    for set in ["equinus", "perry"] {
        let s = lib.set(set).unwrap();
        assert_eq!(s.postures.len(), 8);
        for (p, (name, hip, knee, ankle)) in s.postures.iter().zip(TABLE) {
            assert_eq!(p.name, name);
            assert_eq!(p.set, set);
            approx::assert_abs_diff_eq!(p.simulated.hip_flexion_deg, hip);
            approx::assert_abs_diff_eq!(p.simulated.knee_flexion_deg, knee);
            let both = matches!(name, "standing" | "crouch");
            assert_eq!(
                p.other_leg,
                if both {
                    OtherLeg::Same
                } else {
                    OtherLeg::Swing
                }
            );
            if set == "perry" {
                approx::assert_abs_diff_eq!(dorsi(p), ankle);
            }
        }
    }
}

#[test]
fn equinus_ankles_give_forefoot_contact_with_least_extra_plantarflexion() {
    // The perry ankle, or the least plantarflexion (to 0.1°) pitching the sole at
    // least 15° heel-up.
    let lib = PostureLibrary::builtin().unwrap();
    let eq = lib.set("equinus").unwrap();
    let model = Model::new(Parameters::default()).unwrap();
    for (p, (name, hip, knee, perry)) in eq.postures.iter().zip(TABLE) {
        let d = dorsi(p);
        let pitch = pitch_deg(hip, knee, d);
        assert!(pitch >= 15.0 - 1e-9, "{name}: pitch {pitch}");
        if pitch_deg(hip, knee, perry) >= 15.0 {
            approx::assert_abs_diff_eq!(d, perry);
        } else {
            assert!(d <= perry);
            assert!(
                pitch_deg(hip, knee, d + 0.1) < 15.0,
                "{name}: not the least"
            );
        }
        // The model's own start configuration agrees with the closed form.
        let r = model.start_coordinates(p, Side::Right).unwrap();
        let c = model.configuration(0.0, r.as_slice());
        let a = model.reported_angles(&c, &c, Side::Right);
        approx::assert_abs_diff_eq!(a.foot_inclination, pitch, epsilon = 1e-9);
    }
}

#[test]
fn swing_leg_sole_is_level() {
    let lib = PostureLibrary::builtin().unwrap();
    let model = Model::new(Parameters::default()).unwrap();
    let p = lib.set("equinus").unwrap().posture("mid_stance").unwrap();
    let q = model.start_coordinates(p, Side::Right).unwrap();
    let c = model.configuration(0.0, q.as_slice());
    let left = model.reported_angles(&c, &c, Side::Left);
    approx::assert_abs_diff_eq!(left.foot_inclination, 0.0, epsilon = 1e-9);
    // hip 20°, knee 50° → hip extension −20°, knee extension −50°.
    approx::assert_abs_diff_eq!(left.hip_extension, -20.0, epsilon = 1e-9);
    approx::assert_abs_diff_eq!(left.knee_extension, -50.0, epsilon = 1e-9);
}

#[test]
fn bad_posture_files_name_file_line_and_field() {
    let path = Path::new("mine.toml");
    let err = PostureLibrary::parse(
        "[swing_leg]\nhip_flexion_deg = 20.0\nknee_flexion_deg = \"x\"\n",
        path,
    )
    .unwrap_err();
    match &err {
        PostureError::Parse { path, line, .. } => {
            assert_eq!(path, Path::new("mine.toml"));
            assert_eq!(*line, 3);
        }
        e => panic!("{e}"),
    }
    assert!(err.to_string().starts_with("mine.toml:3:"), "{err}");

    let text = PostureLibrary::builtin()
        .map(|_| triceps_sim::posture::BUILTIN_POSTURES)
        .unwrap();
    let bad = text.replacen("hip_flexion_deg = 30.0", "hip_flexion_deg = 300.0", 1);
    let err = PostureLibrary::parse(&bad, path).unwrap_err().to_string();
    assert!(
        err.contains("initial_contact") && err.contains("hip_flexion_deg") && err.contains("300"),
        "{err}"
    );

    let lib = PostureLibrary::builtin().unwrap();
    let err = lib.set("tiptoe").unwrap_err().to_string();
    assert!(
        err.contains("tiptoe") && err.contains("equinus, perry"),
        "{err}"
    );
}

#[test]
fn parameters_set_by_name_and_reject_unknown_or_bad_values() {
    let mut p = Parameters::default();
    p.set("contact_stiffness_n_per_m", "2e5").unwrap();
    approx::assert_abs_diff_eq!(p.contact_stiffness_n_per_m, 2e5);
    p.set("knee_stop", "off").unwrap();
    assert_eq!(p.knee_stop, triceps_sim::JointStop::Off);
    let e = p.set("stiffness", "1").unwrap_err().to_string();
    assert!(
        e.contains("unknown parameter `stiffness`") && e.contains("muscle_stiffness_n_per_m"),
        "{e}"
    );
    let e = p.set("tolerance", "abc").unwrap_err().to_string();
    assert!(e.contains("tolerance") && e.contains("abc"), "{e}");
    let e = p.set("tolerance", "-1").unwrap_err().to_string();
    assert!(e.contains("positive") || e.contains("negative"), "{e}");
    let e = p.set("knee_stop", "maybe").unwrap_err().to_string();
    assert!(e.contains("knee_stop") && e.contains("maybe"), "{e}");
    // Every parameter is listed by name.
    let names = Parameters::names();
    assert!(names.len() > 40);
    assert!(names
        .iter()
        .any(|n| n == "spine_twist_stiffness_n_m_per_rad"));
}

#[test]
fn more_muscle_work_means_more_plantarflexion_for_soleus() {
    // A property of the physics, not a tuned number: soleus recoil is geometric, so
    // a larger shortening gives a larger plantarflexion change.
    let lib = PostureLibrary::builtin().unwrap();
    let p = lib.set("equinus").unwrap().posture("toe_off").unwrap();
    let a = Model::new(Parameters::default())
        .unwrap()
        .run(p, Muscle::Soleus, Side::Right)
        .unwrap();
    let mut params = Parameters::default();
    params.set("muscle_shortening_m", "0.06").unwrap();
    let b = Model::new(params)
        .unwrap()
        .run(p, Muscle::Soleus, Side::Right)
        .unwrap();
    assert!(b.changes_deg.ankle_plantarflexion > a.changes_deg.ankle_plantarflexion + 1.0);
}

/// The built-in postures are the workspace's shipped `data/postures.toml`, byte for
/// byte (the one copy users read and edit).
#[test]
fn shipped_postures_file_is_the_embedded_one() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = std::fs::read_to_string(root.join("../../data/postures.toml")).unwrap();
    assert_eq!(
        shipped,
        triceps_sim::BUILTIN_POSTURES,
        "the built-in postures are not data/postures.toml"
    );
}

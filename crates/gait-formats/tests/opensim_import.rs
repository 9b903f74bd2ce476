//! `import-opensim` on OpenSim's own example output (tests/data/opensim: gait2392
//! subject01 walking, inverse kinematics and ground reactions), against NumPy
//! (tests/reference/opensim_import_reference.py → opensim_import_expected.json: the
//! contacts at 20 N, the sides, the cycles and the curves in Plug-in Gait signs).
//! Times to 1e-12 s, curves to 1e-9 deg (the same interpolations in another language).

use std::path::PathBuf;

use gait_core::Side;
use gait_formats::opensim::{import, Cycles, Model, OpenSimError, OpenSimOptions};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn data(name: &str) -> PathBuf {
    root().join("tests/data/opensim").join(name)
}

fn expected() -> Value {
    let p = root().join("tests/reference/opensim_import_expected.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn options(cycles: Cycles, model: Model) -> OpenSimOptions {
    OpenSimOptions {
        patient_id: "S01".into(),
        visit_date: "2017-03-08".into(),
        condition: None,
        model,
        cycles,
    }
}

const COLUMNS: [&str; 8] = [
    "pelvis_tilt",
    "pelvis_obliquity",
    "pelvis_rotation",
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
    "knee_flexion",
    "ankle_dorsiflexion",
];

fn check(cycles: Cycles) {
    let want = expected();
    let got = import(
        &data("subject01_walk1_ik.mot"),
        &options(cycles, Model::Gait2392),
    )
    .unwrap();
    let w = want["cycles"].as_array().unwrap();
    assert_eq!(got.cycles.len(), w.len());
    for (c, e) in got.cycles.iter().zip(w) {
        let side = if e["side"] == "L" {
            Side::Left
        } else {
            Side::Right
        };
        assert_eq!(c.side, side);
        for (a, b) in [
            (c.start_s, &e["start_s"]),
            (c.end_s, &e["end_s"]),
            (c.foot_off_s, &e["foot_off_s"]),
        ] {
            assert!((a - b.as_f64().unwrap()).abs() < 1e-12, "{a} {b}");
        }
        assert!((c.foot_off_pct - e["foot_off_pct"].as_f64().unwrap()).abs() < 1e-9);
        for (k, name) in COLUMNS.iter().enumerate() {
            let exp = e["curves"][name].as_array().unwrap();
            for (p, v) in exp.iter().enumerate() {
                let d = (c.angles[k][p] - v.as_f64().unwrap()).abs();
                assert!(d < 1e-9, "{name} at {p} %: {} against {v}", c.angles[k][p]);
            }
        }
        // No foot progression: the model has no such coordinate.
        assert!(c.angles[8].is_empty());
    }
}

#[test]
fn cycles_from_the_ground_reactions_match_numpy() {
    check(Cycles::Grf(data("subject01_walk1_grf.mot")));
    let want = expected();
    let got = import(
        &data("subject01_walk1_ik.mot"),
        &options(
            Cycles::Grf(data("subject01_walk1_grf.mot")),
            Model::Gait2392,
        ),
    )
    .unwrap();
    assert_eq!(got.vertical_axis, Some('y'));
    let contacts = want["contacts"].as_array().unwrap();
    assert_eq!(got.contacts.len(), contacts.len());
    for (c, e) in got.contacts.iter().zip(contacts) {
        assert_eq!(c.force, e["force"].as_str().unwrap());
        assert_eq!(c.side.letter(), e["side"].as_str().unwrap());
        assert_eq!(c.strike_s.is_some(), !e["strike_s"].is_null());
        assert_eq!(c.off_s.is_some(), !e["off_s"].is_null());
    }
}

#[test]
fn cycles_from_the_events_file_match_numpy() {
    check(Cycles::Events(data("subject01_walk1_events.csv")));
}

#[test]
fn the_wrong_model_is_refused_by_the_knee() {
    let e = import(
        &data("subject01_walk1_ik.mot"),
        &options(
            Cycles::Events(data("subject01_walk1_events.csv")),
            Model::Rajagopal,
        ),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, OpenSimError::Format { .. }));
    assert!(
        msg.contains("knee_angle_") && msg.contains("--model gait2392"),
        "{msg}"
    );
}

#[test]
fn bad_events_name_file_row_column_value() {
    let dir = std::env::temp_dir().join(format!("gaitkit-opensim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("ev.csv");
    std::fs::write(&p, "side,event,time\nR,foot_strike,0.6\nX,foot_off,1.4\n").unwrap();
    let e = import(
        &data("subject01_walk1_ik.mot"),
        &options(Cycles::Events(p.clone()), Model::Gait2392),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("ev.csv, row 3, column `side`, value \"X\""),
        "{e}"
    );
    std::fs::write(&p, "side,event,time\nR,foot_strike,0.6x\n").unwrap();
    let e = import(
        &data("subject01_walk1_ik.mot"),
        &options(Cycles::Events(p.clone()), Model::Gait2392),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("row 2, column `time`, value \"0.6x\""), "{e}");
    // A motion cell that is no number.
    let m = dir.join("ik.mot");
    let text = std::fs::read_to_string(data("subject01_walk1_ik.mot")).unwrap();
    let bad = text.replacen("\t      4.76281529", "\t      4.7628x", 1);
    std::fs::write(&m, bad).unwrap();
    let e = import(
        &m,
        &options(
            Cycles::Events(data("subject01_walk1_events.csv")),
            Model::Gait2392,
        ),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("ik.mot, row 12, column `pelvis_tilt`, value \"4.7628x\": not a finite number"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

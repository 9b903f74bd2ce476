//! The engine speed-up kept the physics: every reported angle of the default sweeps
//! (both posture sets, soleus / gastrocnemius / both, side R) is within 0.01° of the
//! values the engine gave before the speed-up, and every run recoils as it did, at
//! the same time to 1e-4 s.
//!
//! Expected values: `tests/data/angles_before.json`, written by
//! `cargo run --release -p triceps-sim --example angles_snapshot` on the engine at
//! commit e25c363 (mass matrix + tree LᵀL solve, fixed-gain step controller), before
//! any change of the speed-up.

use triceps_sim::{Angles, Model, Muscle, Parameters, PostureLibrary, Side};

/// Every reported angle within 0.01° of the engine before the speed-up.
const ANGLE_TOL_DEG: f64 = 0.01;
/// The recoil instant within 0.1 ms of the engine before the speed-up.
const RECOIL_TIME_TOL_S: f64 = 1e-4;

#[test]
fn default_sweeps_match_the_engine_before_the_speed_up() {
    let text = include_str!("data/angles_before.json");
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    let stored = doc["runs"].as_array().unwrap();
    assert_eq!(stored.len(), 48);
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let mut now = Vec::new();
    for set in ["equinus", "perry"] {
        now.extend(
            model
                .sweep_on(lib.set(set).unwrap(), &Muscle::ALL, Side::Right, 2)
                .unwrap()
                .into_iter()
                .map(|r| (set, r)),
        );
    }
    let mut worst = (0.0_f64, String::new());
    for ((set, r), s) in now.iter().zip(stored) {
        let label = format!("{set}/{}/{:?}", r.posture, r.muscle);
        assert_eq!(s["posture_set"].as_str().unwrap(), *set, "{label}");
        assert_eq!(s["posture"].as_str().unwrap(), r.posture, "{label}");
        assert_eq!(
            s["muscle"].as_str().unwrap(),
            serde_json::to_value(r.muscle).unwrap().as_str().unwrap(),
            "{label}"
        );
        assert_eq!(s["recoiled"].as_bool().unwrap(), r.recoiled, "{label}");
        let dt = (s["recoil_time_s"].as_f64().unwrap() - r.recoil_time_s).abs();
        assert!(dt <= RECOIL_TIME_TOL_S, "{label}: recoil time moved {dt} s");
        for (key, values) in [
            ("changes_deg", r.changes_deg.values()),
            ("end_deg", r.end_deg.values()),
        ] {
            for (name, v) in Angles::NAMES.iter().zip(values) {
                let before = s[key][name].as_f64().unwrap();
                let d = (before - v).abs();
                if d > worst.0 {
                    worst = (d, format!("{label} {key}.{name}: {before} -> {v}"));
                }
            }
        }
    }
    assert!(
        worst.0 <= ANGLE_TOL_DEG,
        "largest angle change {:.2e}° at {}",
        worst.0,
        worst.1
    );
}

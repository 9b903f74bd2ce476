//! End-to-end tests of `gaitkit curves` on `tests/data/analyze_fixture`, against the
//! pointwise scipy.stats.ttest_ind of `tests/reference/analyze_reference.py`
//! (stored in `tests/reference/analyze_expected.json`, key `curves`).

use crate::analyze::{check_num, expected, run_json, KIN, LEGS};
use crate::common::gaitkit;

#[test]
fn curves_match_scipy_at_every_sample() {
    let j = run_json("curves", &[]);
    let e = &expected()["curves"];
    assert_eq!(j["alpha"], 0.05);
    let vars = j["variables"].as_array().unwrap();
    let names: Vec<&str> = vars
        .iter()
        .map(|v| v["variable"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "hip_flexion",
            "knee_flexion",
            "ankle_plantarflexion",
            "hip_internal_rotation",
            "pelvic_retraction",
            "foot_progression"
        ]
    );
    for v in vars {
        let name = v["variable"].as_str().unwrap();
        let ev = &e["variables"][name];
        let samples = v["samples"].as_array().unwrap();
        assert_eq!(samples.len(), 101);
        for (a, x) in samples.iter().zip(ev["samples"].as_array().unwrap()) {
            assert_eq!(a["pct"], x["pct"]);
            assert_eq!(a["n_a"], x["n_a"]);
            assert_eq!(a["n_b"], x["n_b"]);
            for f in ["mean_a", "sem_a", "mean_b", "sem_b", "t", "df", "p"] {
                let what = format!("{name} at {} %: {f}", x["pct"]);
                check_num(&a[f], &x[f], &what, f == "p");
            }
        }
        let stretches: Vec<[f64; 2]> = v["stretches"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                [
                    s["start_pct"].as_f64().unwrap(),
                    s["end_pct"].as_f64().unwrap(),
                ]
            })
            .collect();
        let exp: Vec<[f64; 2]> = ev["stretches"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| [s[0].as_f64().unwrap(), s[1].as_f64().unwrap()])
            .collect();
        assert_eq!(stretches, exp, "{name} stretches");
    }
    // Knee flexion differs by design around 72 % only: one partial stretch.
    assert_eq!(
        e["variables"]["knee_flexion"]["stretches"],
        serde_json::json!([[56.0, 88.0]])
    );
    for t in j["toe_off"].as_array().unwrap() {
        let g = t["group"].as_str().unwrap();
        check_num(
            &t["mean"],
            &e["toe_off_pct"][g],
            &format!("toe-off {g}"),
            false,
        );
    }
}

#[test]
fn kinetics_curve_leaves_out_the_leg_without_kinetics() {
    let j = run_json("curves", &["--variables", "ankle_moment,ankle_power"]);
    for v in j["variables"].as_array().unwrap() {
        assert_eq!(v["n_a"], 17, "H05 left out");
        assert_eq!(v["n_b"], 17);
        assert_eq!(
            v["unit"],
            if v["variable"] == "ankle_moment" {
                "N·m/kg"
            } else {
                "W/kg"
            }
        );
        let left = v["left_out"].as_array().unwrap();
        assert_eq!(left.len(), 1);
        assert_eq!(left[0]["patient_id"], "H05");
        assert_eq!(v["patients_with_two_legs"], 6);
    }
}

#[test]
fn missing_group_and_bad_alpha() {
    // A group with no legs is an error naming the group (not empty panels).
    let out = gaitkit()
        .args([
            "curves",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--groups",
            "hemiplegia,quadriplegia",
            "--variables",
            "knee_flexion",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("group `quadriplegia` has no included legs"),
        "{err}"
    );
    let out = gaitkit()
        .args([
            "curves",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--alpha",
            "1.5",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("alpha"));
}

#[test]
fn curves_table_has_units() {
    let out = gaitkit()
        .args([
            "curves",
            "--wide",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--variables",
            "knee_flexion",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for h in [
        "% of cycle",
        "mean hemiplegia (deg)",
        "SEM diplegia (deg)",
        "toe-off mean (% of cycle)",
        "start (% of cycle)",
    ] {
        assert!(text.contains(h), "missing {h}");
    }
}

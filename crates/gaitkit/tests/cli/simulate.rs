//! End-to-end tests of `gaitkit simulate`.

use predicates::prelude::*;
use serde_json::Value;
use triceps_sim::{Model, Muscle, Parameters, PostureLibrary, Side};

use crate::common::{gaitkit, json_of};

fn json(args: &[&str]) -> Value {
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    json_of(&all)
}

#[test]
fn default_sweep_follows_the_output_contract() {
    // docs/specification/model.md "Output contract": all 8 postures × 3 conditions, equinus, side R.
    let v = json(&[]);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 24);
    let names = [
        "pelvic_obliquity",
        "pelvic_anterior_tilt",
        "pelvic_retraction",
        "hip_adduction",
        "hip_extension",
        "hip_internal_rotation",
        "knee_extension",
        "ankle_plantarflexion",
        "foot_inclination",
    ];
    for r in runs {
        assert_eq!(r["posture_set"], "equinus");
        assert_eq!(r["side"], "R");
        assert!(["soleus", "gastrocnemius", "both"].contains(&r["muscle"].as_str().unwrap()));
        assert_eq!(r["recoiled"], true);
        assert!(r["recoil_time_s"].as_f64().unwrap() > 0.0);
        for n in names {
            assert!(r["changes_deg"][n].as_f64().unwrap().is_finite(), "{n}");
        }
    }
    // Every parameter in force, by name.
    let params = v["parameters"].as_object().unwrap();
    for n in Parameters::names() {
        assert!(
            params.contains_key(&n),
            "parameter {n} missing from the JSON"
        );
    }
    assert_eq!(v["claims"].as_array().unwrap().len(), 4);
}

#[test]
fn json_numbers_are_the_library_run() {
    let v = json(&["--posture", "mid_stance", "--muscle", "gastrocnemius"]);
    let lib = PostureLibrary::builtin().unwrap();
    let p = lib.set("equinus").unwrap().posture("mid_stance").unwrap();
    let r = Model::new(Parameters::default())
        .unwrap()
        .run(p, Muscle::Gastrocnemius, Side::Right)
        .unwrap();
    let c = &v["runs"][0]["changes_deg"];
    for (n, x) in triceps_sim::Angles::NAMES
        .iter()
        .zip(r.changes_deg.values())
    {
        let got = c[n].as_f64().unwrap();
        assert!((got - x).abs() < 1e-12, "{n}: CLI {got} library {x}");
    }
}

#[test]
fn table_is_the_papers_table_2_layout() {
    gaitkit()
        .args([
            "simulate",
            "--wide",
            "--muscle",
            "soleus",
            "--posture-set",
            "perry",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("posture set perry, side R"))
        .stdout(predicate::str::contains("standing"))
        .stdout(predicate::str::contains("toe_off"))
        .stdout(predicate::str::contains("ankle plantarflexion (deg)"))
        .stdout(predicate::str::contains("max penetration (mm)"));
}

#[test]
fn left_side_mirrors_right() {
    let r = json(&["--posture", "loading_response", "--muscle", "soleus"]);
    let l = json(&[
        "--posture",
        "loading_response",
        "--muscle",
        "soleus",
        "--side",
        "L",
    ]);
    assert_eq!(l["runs"][0]["side"], "L");
    for n in triceps_sim::Angles::NAMES {
        let (a, b) = (
            r["runs"][0]["changes_deg"][n].as_f64().unwrap(),
            l["runs"][0]["changes_deg"][n].as_f64().unwrap(),
        );
        // Same physics; the two runs differ only by floating-point summation order,
        // which lets the adaptive step sequences part (the library's mirror test runs
        // at a 1e-11 tolerance to check 1e-9): at the default tolerance the worst of
        // all 48 runs differs by 2e-5 deg.
        assert!((a - b).abs() < 1e-3, "{n}: R {a} L {b}");
    }
}

#[test]
fn set_overrides_a_parameter_by_name() {
    let v = json(&[
        "--posture",
        "toe_off",
        "--muscle",
        "soleus",
        "--set",
        "contact_stiffness_n_per_m=2e5",
        "--set",
        "knee_stop=off",
    ]);
    assert_eq!(v["parameters"]["contact_stiffness_n_per_m"], 2e5);
    assert_eq!(v["parameters"]["knee_stop"], "off");
}

#[test]
fn bad_options_fail_with_the_flag_and_value_named() {
    gaitkit()
        .args(["simulate", "--set", "bogus=1"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--set bogus=1"))
        .stderr(predicate::str::contains("unknown parameter `bogus`"));
    gaitkit()
        .args(["simulate", "--set", "tolerance"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("expected NAME=VALUE"));
    gaitkit()
        .args(["simulate", "--set", "tolerance=fast"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("fast"));
    gaitkit()
        .args(["simulate", "--posture", "sprint"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--posture sprint"))
        .stderr(predicate::str::contains("mid_stance"));
    gaitkit()
        .args(["simulate", "--posture-set", "ballet"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("ballet"))
        .stderr(predicate::str::contains("equinus, perry"));
    gaitkit()
        .args(["simulate", "--muscle", "tibialis"])
        .assert()
        .code(2);
}

#[test]
fn user_posture_file_is_used_and_its_errors_name_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("mine.toml");
    std::fs::write(
        &good,
        r#"
[swing_leg]
hip_flexion_deg = 20.0
knee_flexion_deg = 50.0
ankle = "sole_level"

[[set]]
name = "tiptoe"
[[set.posture]]
name = "high_heel"
hip_flexion_deg = 0.0
knee_flexion_deg = 0.0
ankle_dorsiflexion_deg = -30.0
other_leg = "same"
"#,
    )
    .unwrap();
    let v = json(&[
        "--postures",
        good.to_str().unwrap(),
        "--posture-set",
        "tiptoe",
        "--muscle",
        "soleus",
    ]);
    assert_eq!(v["runs"][0]["posture_set"], "tiptoe");
    assert_eq!(v["runs"][0]["posture"], "high_heel");
    // 30° plantarflexed at the start: the sole is pitched 30° heel-up.
    let start = v["runs"][0]["start_deg"]["foot_inclination"]
        .as_f64()
        .unwrap();
    assert!((start - 30.0).abs() < 1e-9);

    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[swing_leg]\nhip_flexion_deg = 20.0\nknee_flexion_deg = [1]\n",
    )
    .unwrap();
    gaitkit()
        .args(["simulate", "--postures", bad.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("bad.toml:3:"));
    gaitkit()
        .args(["simulate", "--postures", "no/such/file.toml"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("no/such/file.toml"));
}

#[test]
fn trajectory_csv_holds_every_body_and_angle_over_time() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("traj.csv");
    let v = json(&[
        "--posture",
        "toe_off",
        "--muscle",
        "soleus",
        "--trajectory",
        path.to_str().unwrap(),
    ]);
    let mut rdr = csv::Reader::from_path(&path).unwrap();
    let header = rdr.headers().unwrap().clone();
    assert_eq!(header.len(), 5 + 13 * 7 + 9);
    assert!(header.iter().any(|h| h == "foot_r_qw"));
    assert!(header.iter().any(|h| h == "ankle_plantarflexion_deg"));
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert!(rows.len() > 10);
    let t = |r: &csv::StringRecord| r[4].parse::<f64>().unwrap();
    assert_eq!(t(&rows[0]), 0.0);
    assert!(
        rows.windows(2).all(|w| t(&w[1]) > t(&w[0])),
        "time increases"
    );
    let last = t(rows.last().unwrap());
    let recoil = v["runs"][0]["recoil_time_s"].as_f64().unwrap();
    assert!((last - recoil).abs() < 1e-8);
    // The last row's angles minus the first row's are the reported changes.
    let col = header
        .iter()
        .position(|h| h == "ankle_plantarflexion_deg")
        .unwrap();
    let a = |r: &csv::StringRecord| r[col].parse::<f64>().unwrap();
    let change = a(rows.last().unwrap()) - a(&rows[0]);
    let reported = v["runs"][0]["changes_deg"]["ankle_plantarflexion"]
        .as_f64()
        .unwrap();
    assert!((change - reported).abs() < 1e-5);
}

#[test]
fn csv_format_prints_the_sections() {
    gaitkit()
        .args([
            "simulate",
            "--posture",
            "toe_off",
            "--muscle",
            "both",
            "--format",
            "csv",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("# changes"))
        .stdout(predicate::str::contains("# runs"))
        .stdout(predicate::str::contains("muscle,change at recoil,toe_off"));
}

/// No silent hang: settings a run cannot finish with in reasonable time are refused
/// before any run, naming the parameter, the value and the allowed range (docs/model.md).
#[test]
fn settings_that_cannot_finish_are_refused_with_the_range() {
    for (set, want) in [
        (
            "contact_stiffness_n_per_m=1e12",
            "parameter `contact_stiffness_n_per_m` = 1e12: outside its allowed range [1000, 1e7]",
        ),
        (
            "gravity_m_s2=1e10",
            "parameter `gravity_m_s2` = 1e10: outside its allowed range [-100, 100]",
        ),
        (
            "tolerance=1e-15",
            "parameter `tolerance` = 1e-15: outside its allowed range [1e-12, 0.01]",
        ),
        (
            "t_max_s=3600",
            "parameter `t_max_s` = 3600: outside its allowed range [0.001, 10]",
        ),
        (
            "max_steps=1000000000",
            "parameter `max_steps` = 1e9: outside its allowed range [1, 5e7]",
        ),
    ] {
        let started = std::time::Instant::now();
        gaitkit()
            .args(["simulate", "--set", set])
            .assert()
            .code(1)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains(format!("--set {set}")))
            .stderr(predicate::str::contains(want));
        // Refused up front, not after running (a full default sweep takes seconds).
        assert!(started.elapsed().as_secs_f64() < 30.0);
    }
    // The bounds themselves are accepted (one short run each).
    gaitkit()
        .args([
            "simulate",
            "--posture",
            "standing",
            "--muscle",
            "soleus",
            "--set",
            "contact_stiffness_n_per_m=1e7",
            "--set",
            "gravity_m_s2=-100",
        ])
        .assert()
        .code(0);
}

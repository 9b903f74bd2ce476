//! End-to-end tests of `gaitkit cohort` and `gaitkit params` on the small committed
//! fixture `tests/data/cohort_small` (its make_fixture.py says which leg sits at
//! which criterion's boundary; the expected flow is counted from that list).

use crate::common::{gaitkit, json_of};

const LEGS: &str = "tests/data/cohort_small/legs.csv";
const KIN: &str = "tests/data/cohort_small/kinematics.csv";

fn cohort_json(extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "cohort",
        "--legs",
        LEGS,
        "--kinematics",
        KIN,
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    json_of(&args)
}

#[test]
fn cohort_flow_counts() {
    let j = cohort_json(&[]);
    assert_eq!(j["legs_in"], 20);
    assert_eq!(j["patients_in"], 10);
    let steps: Vec<(String, u64, u64)> = j["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["criterion"].as_str().unwrap().to_owned(),
                s["removed_legs"].as_u64().unwrap(),
                s["legs_left"].as_u64().unwrap(),
            )
        })
        .collect();
    let expected: Vec<(String, u64, u64)> = [
        ("diagnosis", 2, 18),
        ("involved", 4, 14),
        ("full_gait_analysis", 2, 12),
        ("pf_at_initial_contact", 1, 11),
        ("mg_terminal_swing", 1, 10),
        ("botox_6_months", 1, 9),
        ("casting_12_months", 1, 8),
        ("previous_surgery", 1, 7),
    ]
    .iter()
    .map(|(c, r, l)| (c.to_string(), *r, *l))
    .collect();
    assert_eq!(steps, expected);
    assert_eq!(j["groups"]["hemiplegia"]["legs"], 2);
    assert_eq!(j["groups"]["hemiplegia"]["patients"], 2);
    assert_eq!(j["groups"]["diplegia"]["legs"], 5);
    assert_eq!(j["groups"]["diplegia"]["patients"], 4);
    let removed = j["removed"].as_array().unwrap();
    assert_eq!(removed.len(), 13);
    let d2r = removed
        .iter()
        .find(|r| r["patient_id"] == "D2" && r["side"] == "R")
        .unwrap();
    assert_eq!(d2r["visit_date"], "2005-06-15");
    assert!(d2r["reason"]
        .as_str()
        .unwrap()
        .starts_with("botox_6_months: "));
}

#[test]
fn cohort_flags_and_criteria_file() {
    let j = cohort_json(&[
        "--no-emg-criterion",
        "--botox-months",
        "3",
        "--min-pf-ic",
        "4.9",
    ]);
    let names: Vec<&str> = j["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["criterion"].as_str().unwrap())
        .collect();
    assert!(!names.contains(&"mg_terminal_swing"));
    assert!(names.contains(&"botox_3_months"));
    // H2 L (4.9°), D5 L (EMG) and D2 R (botox 6 months less a day) come back in.
    assert_eq!(j["groups"]["hemiplegia"]["legs"], 3);
    assert_eq!(j["groups"]["diplegia"]["legs"], 7);

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("criteria.toml");
    std::fs::write(
        &file,
        "[casting]\nmonths = 1\n[previous_surgery]\nenabled = false\n",
    )
    .unwrap();
    let j = cohort_json(&["--criteria", file.to_str().unwrap()]);
    let names: Vec<&str> = j["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["criterion"].as_str().unwrap())
        .collect();
    assert_eq!(names.last(), Some(&"casting_1_months"));
    // D3 R (casting 6 months before) and D3 L (surgery) are back.
    assert_eq!(j["groups"]["diplegia"]["legs"], 7);
}

#[test]
fn cohort_table_and_csv() {
    let out = gaitkit()
        .args(["cohort", "--legs", LEGS, "--kinematics", KIN])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("Cohort flow: 20 legs of 10 patients in"),
        "{text}"
    );
    assert!(text.contains("pf_at_initial_contact"), "{text}");
    let dir = tempfile::tempdir().unwrap();
    gaitkit()
        .args([
            "cohort",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--format",
            "csv",
            "--csv-dir",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let removed = std::fs::read_to_string(dir.path().join("cohort_removed.csv")).unwrap();
    assert_eq!(removed.lines().count(), 14, "header + 13 removed legs");
}

#[test]
fn params_writes_one_row_per_included_leg() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("params.csv");
    gaitkit()
        .args([
            "params",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--window",
            "terminal_stance=30:50",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..4], ["patient_id", "side", "visit_date", "group"]);
    assert!(header.contains(&"ankle_plantarflexion_stance_deg"));
    assert!(header.contains(&"pelvic_retraction_midstance_deg"));
    assert!(header.contains(&"hip_internal_rotation_terminal_stance_deg"));
    assert!(header.contains(&"ankle_moment_stance_Nm_per_kg"));
    assert_eq!(lines.count(), 7);
}

#[test]
fn bad_input_exits_non_zero_naming_file_row_column() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(crate::common::root().join(KIN)).unwrap();
    let bad: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 9 {
                l.replacen(",60,", ",sixty,", 1)
            } else {
                l.to_owned()
            }
        })
        .map(|l| l + "\n")
        .collect();
    let k = dir.path().join("k.csv");
    std::fs::write(&k, bad).unwrap();
    let out = gaitkit()
        .args(["cohort", "--legs", LEGS, "--kinematics"])
        .arg(&k)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("k.csv, row 10, column `foot_off_pct`, value \"sixty\""),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

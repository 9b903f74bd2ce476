//! End-to-end tests of `gaitkit analyze` on the committed fixture
//! `tests/data/analyze_fixture` (SYNTHETIC; its make_fixture.py says what each leg is
//! for). Every expected number comes from `tests/reference/analyze_reference.py`
//! (pandas / numpy / scipy.stats / statsmodels recomputing the cohort, the per-leg
//! parameters and the statistics from the CSVs), stored in
//! `tests/reference/analyze_expected.json`. Tolerances: gaitstats::stats::prec
//! (1e-10 relative; p-values below 1e-10 to 1e-12 absolute).

use gaitstats::stats::prec::{p_matches, relative_matches};
use serde_json::Value;

use crate::common::{gaitkit, json_of, root, stdout_of};

pub const LEGS: &str = "tests/data/analyze_fixture/legs.csv";
pub const KIN: &str = "tests/data/analyze_fixture/kinematics.csv";

/// The stored scipy values.
pub fn expected() -> Value {
    let path = root().join("tests/reference/analyze_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Runs `gaitkit <command> --legs .. --kinematics .. --format json <extra>`; checks
/// exit 0 and that the output has no NaN / inf.
pub fn run_json(command: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        command,
        "--legs",
        LEGS,
        "--kinematics",
        KIN,
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    let j = json_of(&args);
    assert!(!has_non_finite(&j), "no NaN or inf in the JSON");
    j
}

/// A NaN or infinity written as a string value (serde_json writes non-finite
/// numbers as null, so that is how one would leak out). Keys such as `inference`
/// are not values.
fn has_non_finite(v: &Value) -> bool {
    match v {
        Value::String(s) => {
            ["nan", "inf", "-inf", "infinity"].contains(&s.to_ascii_lowercase().as_str())
        }
        Value::Array(a) => a.iter().any(has_non_finite),
        Value::Object(o) => o.values().any(has_non_finite),
        _ => false,
    }
}

/// Compares a number under the reference tolerance (p-values by `p_matches`).
pub fn check_num(actual: &Value, expected: &Value, what: &str, is_p: bool) {
    let e = expected
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: expected value {expected}"));
    let a = actual
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: got {actual}, expected {e}"));
    let ok = if is_p {
        p_matches(a, e)
    } else {
        relative_matches(a, e)
    };
    assert!(ok, "{what}: got {a}, scipy {e}");
}

fn find<'a>(rows: &'a Value, keys: &[(&str, &Value)]) -> &'a Value {
    rows.as_array()
        .unwrap()
        .iter()
        .find(|r| keys.iter().all(|(k, v)| &r[*k] == *v))
        .unwrap_or_else(|| panic!("no row with {keys:?}"))
}

fn check_fields(actual: &Value, expected: &Value, what: &str, fields: &[&str]) {
    for f in fields {
        let is_p = *f == "p" || f.starts_with("p_");
        match &expected[*f] {
            Value::Number(_) if f.starts_with("n") || f.starts_with("patients") => {
                assert_eq!(actual[*f], expected[*f], "{what}: {f}")
            }
            Value::Number(_) => {
                check_num(&actual[*f], &expected[*f], &format!("{what}: {f}"), is_p)
            }
            other => assert_eq!(&actual[*f], other, "{what}: {f}"),
        }
    }
}

const DESC: [&str; 4] = ["n", "mean", "sd", "sem"];
const CORR: [&str; 6] = [
    "n",
    "rho",
    "p",
    "ci_low",
    "ci_high",
    "patients_with_two_legs",
];
const COMP: [&str; 13] = [
    "test",
    "n_a",
    "n_b",
    "mean_a",
    "mean_b",
    "mean_diff",
    "ci_low",
    "ci_high",
    "t",
    "df",
    "p",
    "hedges_g",
    "patients_with_two_legs",
];

fn check_descriptives(actual: &Value, expected: &Value) {
    let exp = expected.as_array().unwrap();
    assert_eq!(
        actual.as_array().unwrap().len(),
        exp.len(),
        "descriptive rows"
    );
    for e in exp {
        let keys = [
            ("group", &e["group"]),
            ("parameter", &e["parameter"]),
            ("window", &e["window"]),
        ];
        let a = find(actual, &keys);
        let what = format!(
            "descriptives {} {} {}",
            e["group"], e["parameter"], e["window"]
        );
        check_fields(a, e, &what, &DESC);
        assert_eq!(a["reason"], Value::Null, "{what}");
    }
}

fn check_correlations(actual: &Value, expected: &Value) {
    let exp = expected.as_array().unwrap();
    assert_eq!(
        actual.as_array().unwrap().len(),
        exp.len(),
        "correlation rows"
    );
    for e in exp {
        let keys = [
            ("group", &e["group"]),
            ("window", &e["window"]),
            ("x", &e["x"]),
            ("y", &e["y"]),
        ];
        let a = find(actual, &keys);
        let what = format!(
            "correlation {} {} {} {}",
            e["group"], e["window"], e["x"], e["y"]
        );
        check_fields(a, e, &what, &CORR);
        assert_eq!(a["p_method"], "t_approx", "{what}");
    }
}

fn check_comparisons(actual: &Value, expected: &Value) {
    let exp = expected.as_array().unwrap();
    assert_eq!(
        actual.as_array().unwrap().len(),
        exp.len(),
        "comparison rows"
    );
    for e in exp {
        let keys = [
            ("parameter", &e["parameter"]),
            ("window", &e["window"]),
            ("group_a", &e["group_a"]),
            ("group_b", &e["group_b"]),
        ];
        let a = find(actual, &keys);
        let what = format!("comparison {} {}", e["parameter"], e["window"]);
        check_fields(a, e, &what, &COMP);
    }
}

#[test]
fn analyze_json_matches_scipy() {
    let j = run_json("analyze", &[]);
    let exp = expected();

    // The cohort object is the one `gaitkit cohort --format json` prints.
    let cohort = run_json("cohort", &[]);
    assert_eq!(j["cohort"], cohort);
    let ec = &exp["cohort"];
    assert_eq!(j["cohort"]["legs_in"], ec["legs_in"]);
    assert_eq!(j["cohort"]["patients_in"], ec["patients_in"]);
    assert_eq!(j["cohort"]["steps"], ec["steps"]);
    assert_eq!(j["cohort"]["groups"], ec["groups"]);
    let removed = j["cohort"]["removed"].as_array().unwrap();
    assert_eq!(removed.len(), ec["removed"].as_array().unwrap().len());
    for e in ec["removed"].as_array().unwrap() {
        let r = find(
            &j["cohort"]["removed"],
            &[
                ("patient_id", &e["patient_id"]),
                ("side", &e["side"]),
                ("visit_date", &e["visit_date"]),
            ],
        );
        let prefix = format!("{}: ", e["criterion"].as_str().unwrap());
        assert!(r["reason"].as_str().unwrap().starts_with(&prefix), "{r}");
    }

    let e = &exp["unit_leg"];
    check_descriptives(&j["descriptives"], &e["descriptives"]);
    check_correlations(&j["correlations"], &e["correlations"]);
    check_comparisons(&j["comparisons"], &e["comparisons"]);

    // Settings and the adjustment default (none: p_adjusted = p).
    assert_eq!(j["settings"]["unit"], "leg");
    assert_eq!(j["settings"]["test"], "student");
    assert_eq!(j["settings"]["adjust"], "none");
    for row in j["correlations"]
        .as_array()
        .unwrap()
        .iter()
        .chain(j["comparisons"].as_array().unwrap())
    {
        assert_eq!(row["p_adjusted"], row["p"]);
    }
    // The study's eight correlations and thirteen comparisons, in order.
    assert_eq!(j["correlations"].as_array().unwrap().len(), 8);
    assert_eq!(j["comparisons"][0]["parameter"], "ankle_plantarflexion");
    assert_eq!(j["comparisons"][0]["window"], "stance");
    assert_eq!(j["comparisons"][9]["window"], "cycle_0_25");

    // H05's leg has no kinetics: left out of the kinetics tests, with the reason.
    let moment = find(
        &j["comparisons"],
        &[
            ("parameter", &"ankle_moment".into()),
            ("window", &"stance".into()),
        ],
    );
    assert_eq!(moment["n_a"], 17);
    assert_eq!(moment["legs_a"], 17);
    let left = moment["left_out"].as_array().unwrap();
    assert_eq!(left.len(), 1);
    assert_eq!(left[0]["patient_id"], "H05");
    assert!(left[0]["reason"]
        .as_str()
        .unwrap()
        .contains("no ankle_moment value over stance"));
    // D01..D06 contribute both legs: 6 diplegic patients with two legs.
    let pf = &j["comparisons"][0];
    assert_eq!(pf["patients_with_two_legs"], 6);
    assert_eq!(pf["patients_b"], 11);
    assert!(j["skipped"].as_array().unwrap().is_empty());
}

#[test]
fn analyze_welch_matches_scipy() {
    let j = run_json("analyze", &["--welch"]);
    check_comparisons(
        &j["comparisons"],
        &expected()["unit_leg_welch"]["comparisons"],
    );
    assert_eq!(j["settings"]["test"], "welch");
}

#[test]
fn analyze_unit_patient_matches_scipy() {
    let j = run_json("analyze", &["--unit", "patient"]);
    let e = &expected()["unit_patient"];
    check_descriptives(&j["descriptives"], &e["descriptives"]);
    check_correlations(&j["correlations"], &e["correlations"]);
    check_comparisons(&j["comparisons"], &e["comparisons"]);
    // 11 diplegic patients (17 legs averaged into 11 observations).
    let pf = &j["comparisons"][0];
    assert_eq!(pf["n_b"], 11);
    assert_eq!(pf["legs_b"], 17);
}

#[test]
fn analyze_holm_matches_statsmodels() {
    let j = run_json("analyze", &["--adjust", "holm"]);
    let e = &expected()["unit_leg"];
    for (kind, keys) in [
        ("correlations", &["group", "window", "x", "y"][..]),
        ("comparisons", &["parameter", "window"][..]),
    ] {
        for row in e[kind].as_array().unwrap() {
            let k: Vec<(&str, &Value)> = keys.iter().map(|k| (*k, &row[*k])).collect();
            let a = find(&j[kind], &k);
            check_num(
                &a["p_adjusted"],
                &row["p_holm"],
                &format!("holm {kind} {k:?}"),
                true,
            );
        }
    }
}

#[test]
fn two_leg_group_compares_but_does_not_correlate() {
    // Athetosis: two legs. The t-test (n_b = 2) is computable and matches scipy; the
    // correlations need 3 pairs and are null with the reason.
    let j = run_json(
        "analyze",
        &[
            "--diagnoses",
            "hemiplegia,athetosis",
            "--groups",
            "hemiplegia,athetosis",
        ],
    );
    check_comparisons(
        &j["comparisons"],
        &expected()["hemiplegia_vs_athetosis"]["comparisons"],
    );
    for c in j["correlations"].as_array().unwrap() {
        if c["group"] == "athetosis" {
            assert_eq!(c["n"], 2);
            assert_eq!(c["rho"], Value::Null);
            assert_eq!(c["p"], Value::Null);
            assert_eq!(c["p_adjusted"], Value::Null);
            assert_eq!(
                c["reason"], "too few pairs: n = 2, at least 3 needed",
                "{c}"
            );
        } else {
            assert!(c["rho"].is_number());
        }
    }
}

#[test]
fn constant_variable_is_not_computable() {
    // pelvis_obliquity is 2.0 deg in every sample of the fixture.
    let j = run_json(
        "analyze",
        &[
            "--x",
            "pelvis_obliquity",
            "--compare",
            "pelvis_obliquity@stance,knee_flexion@midstance",
        ],
    );
    for c in j["correlations"].as_array().unwrap() {
        assert_eq!(c["rho"], Value::Null);
        assert_eq!(
            c["reason"], "zero variance in x: all values are equal",
            "{c}"
        );
    }
    let obl = &j["comparisons"][0];
    assert_eq!(obl["parameter"], "pelvis_obliquity");
    assert_eq!(obl["t"], Value::Null);
    assert_eq!(obl["p"], Value::Null);
    assert_eq!(obl["mean_a"], 2.0);
    assert_eq!(
        obl["reason"],
        "zero variance in both groups: all values are equal"
    );
    assert!(j["comparisons"][1]["t"].is_number());
    assert_eq!(j["comparisons"].as_array().unwrap().len(), 2);
    let d = find(
        &j["descriptives"],
        &[
            ("group", &"hemiplegia".into()),
            ("parameter", &"pelvis_obliquity".into()),
            ("window", &"stance".into()),
        ],
    );
    assert_eq!(d["sd"], 0.0);
}

#[test]
fn missing_group_is_null_with_reason() {
    // No silent empties: `--groups` naming a group without legs used to give
    // nulls with the reason "group `quadriplegia` has no observations"; now the CLI
    // refuses it, naming the group (the library's analysis keeps the null-with-reason
    // contract for a study's own groups).
    let out = gaitkit()
        .args(["analyze", "--legs", LEGS, "--kinematics", KIN])
        .args(["--groups", "hemiplegia,quadriplegia", "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("group `quadriplegia` has no included legs"),
        "{err}"
    );
}

#[test]
fn user_window_and_pairs() {
    // A user window joins stance and midstance for the correlations and the three
    // study variables' comparisons; its values equal scipy's for the same samples
    // only if the window is honoured, so check n and the set of windows.
    let j = run_json(
        "analyze",
        &[
            "--window",
            "terminal_stance=30:50",
            "--x",
            "ankle_plantarflexion",
            "--y",
            "pelvic_retraction",
            "--groups",
            "hemiplegia",
        ],
    );
    let windows: Vec<&str> = j["correlations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["window"].as_str().unwrap())
        .collect();
    assert_eq!(windows, ["stance", "midstance", "terminal_stance"]);
    assert!(j["comparisons"].as_array().unwrap().is_empty());
    // Stance and midstance agree with scipy (same legs, same windows).
    let e = &expected()["unit_leg"]["correlations"];
    for w in ["stance", "midstance"] {
        let k = [
            ("group", &Value::from("hemiplegia")),
            ("window", &Value::from(w)),
            ("y", &Value::from("pelvic_retraction")),
        ];
        check_fields(find(&j["correlations"], &k), find(e, &k), w, &CORR);
    }
}

#[test]
fn tables_have_units_and_csv_writes_sections() {
    // Full width (--wide): headers are not wrapped.
    let out = gaitkit()
        .args(["analyze", "--wide", "--legs", LEGS, "--kinematics", KIN])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for h in [
        "mean a (deg)",
        "mean a (N·m/kg)",
        "mean a (W/kg)",
        "mean (deg)",
        "rho 95 % CI low",
        "Hedges' g",
    ] {
        assert!(text.contains(h), "missing header {h}");
    }
    let dir = tempfile::tempdir().unwrap();
    gaitkit()
        .args([
            "analyze",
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
    for f in [
        "cohort_flow",
        "correlations",
        "comparisons_deg",
        "descriptives_deg",
        "descriptives_demographics",
    ] {
        assert!(dir.path().join(format!("{f}.csv")).exists(), "{f}.csv");
    }
    let corr = std::fs::read_to_string(dir.path().join("correlations.csv")).unwrap();
    assert_eq!(corr.lines().count(), 9, "header + 8 correlations");
}

#[test]
fn bad_options_are_clear_errors() {
    let out = gaitkit()
        .args([
            "analyze",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--x",
            "ankle_plantar",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown parameter `ankle_plantar`"), "{err}");
    let out = gaitkit()
        .args([
            "analyze",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--windows",
            "terminal_swing",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--windows terminal_swing: no such window")
    );
    let out = gaitkit()
        .args([
            "analyze",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--exact",
            "--permutations",
            "10",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("permutations"));
}

#[test]
fn exact_p_is_reported_as_monte_carlo() {
    // n = 17 and 18 > 10: seeded Monte-Carlo (its accuracy is tested in gaitstats'
    // stats_reference). Here: the method and the count are reported, and p has the
    // form (b + 1)/(m + 1).
    let j = run_json(
        "analyze",
        &["--exact", "--permutations", "2000", "--seed", "7"],
    );
    assert_eq!(j["settings"]["spearman_p"], "permutation");
    assert_eq!(j["settings"]["permutations"], 2000);
    for c in j["correlations"].as_array().unwrap() {
        assert_eq!(c["p_method"], "monte_carlo");
        assert_eq!(c["permutations"], 2000);
        let p = c["p"].as_f64().unwrap();
        // (b + 1) / (m + 1) with 0 <= b <= m.
        assert!((1.0 / 2001.0..=1.0).contains(&p), "{p}");
        let b = p * 2001.0 - 1.0;
        assert!((b - b.round()).abs() < 1e-6, "p = (b + 1)/(m + 1): {p}");
    }
}

#[test]
fn kinetics_comparisons_are_skipped_without_the_columns() {
    // The fixture's kinematics without its last two columns (ankle_moment, ankle_power).
    let text = std::fs::read_to_string(root().join(KIN)).unwrap();
    let mut header = text.lines().next().unwrap().split(',');
    assert_eq!(header.nth(15), Some("ankle_moment"));
    let stripped: String = text
        .lines()
        .map(|l| l.split(',').take(15).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let kin = dir.path().join("kinematics.csv");
    std::fs::write(&kin, stripped).unwrap();
    let stdout = stdout_of(
        gaitkit()
            .args([
                "analyze",
                "--legs",
                LEGS,
                "--format",
                "json",
                "--kinematics",
            ])
            .arg(&kin),
    );
    let j: Value = serde_json::from_slice(&stdout).unwrap();
    assert_eq!(j["comparisons"].as_array().unwrap().len(), 11);
    let skipped = j["skipped"].as_array().unwrap();
    let what: Vec<&str> = skipped
        .iter()
        .map(|s| s["what"].as_str().unwrap())
        .collect();
    assert_eq!(what, ["ankle_moment", "ankle_power"]);
    assert!(skipped[0]["reason"]
        .as_str()
        .unwrap()
        .contains("no `ankle_moment` column"));
    // The angle comparisons are unchanged (same scipy values).
    check_comparisons(
        &Value::Array(j["comparisons"].as_array().unwrap().clone()),
        &Value::Array(expected()["unit_leg"]["comparisons"].as_array().unwrap()[..11].to_vec()),
    );
}

/// No silent empties: `--groups` naming a group without legs (none in the table, or all
/// removed by the criteria) is an error naming it, not a report of nulls.
#[test]
fn groups_without_legs_are_errors_naming_the_group() {
    for (groups, empty) in [
        ("hemiplegia,quadriplegia", "quadriplegia"),
        ("idiopathic toe walking,diplegia", "idiopathic toe walking"),
        ("nobody", "nobody"),
    ] {
        let out = gaitkit()
            .args([
                "analyze",
                "--legs",
                "tests/data/cohort_small/legs.csv",
                "--kinematics",
                "tests/data/cohort_small/kinematics.csv",
                "--groups",
                groups,
                "--format",
                "json",
            ])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{groups}");
        assert!(out.stdout.is_empty(), "no report of an empty group");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("--groups {groups}"))
                && err.contains(&format!("group `{empty}` has no included legs")),
            "{err}"
        );
    }
}

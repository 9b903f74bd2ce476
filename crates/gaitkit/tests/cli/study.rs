//! End-to-end tests of `gaitkit analyze --study FILE` (study files and their designs).
//!
//! * On the committed fixture `tests/data/study_designs` (SYNTHETIC; its
//!   make_fixture.py says what each leg is for) with the study files `unpaired.toml`
//!   and `paired.toml` there: every comparison's statistic, p, n_pairs,
//!   mean_difference (and n, means), every correlation's rho, p and n, and the
//!   descriptives per group and condition are compared with
//!   `tests/reference/study_designs_reference.py` (pandas + scipy.stats `ttest_ind`,
//!   `mannwhitneyu`, `ttest_rel`, `wilcoxon`, `spearmanr`, `pearsonr` recomputing the
//!   legs' curves, windows and pairs from the CSVs), stored in
//!   `tests/reference/study_designs_expected.json`. Tolerances:
//!   gaitstats::stats::prec (1e-10 relative; p below 1e-10 to 1e-12 absolute). The
//!   unmatched and left-out legs are those the reference finds, with the reason.
//! * Nothing is pooled across conditions: no descriptive equals what averaging a
//!   leg's barefoot and afo trials together would give (also from the reference).
//! * On the shipped sample: `--study data/studies/brunner2008.toml` equals the run
//!   without `--study` exactly, and equals the outputs from before study files
//!   `tests/data/pre_study/{analyze,summary}.json` (written by the binary of commit
//!   e25c363 on the same sample) but for the keys study files add.
//! * Errors: a `condition` column in one table only, an unknown group in `--groups`
//!   with a study file, a group without legs in `curves`.

use gaitstats::stats::prec::{p_matches, relative_matches};
use serde_json::Value;

use crate::common::{gaitkit, json_of, root};

const FIXTURE: &str = "tests/data/study_designs";

fn read_json(rel: &str) -> Value {
    let text = std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// The stored scipy values of one study file.
fn expected(study: &str) -> Value {
    read_json("tests/reference/study_designs_expected.json")["studies"][study].clone()
}

fn analyze_study(study: &str) -> Value {
    let path = format!("{FIXTURE}/{study}.toml");
    let j = json_of(&["analyze", "--study", &path, "--format", "json"]);
    let text = j.to_string();
    assert!(!text.contains("NaN") && !text.contains("inf"), "no NaN/inf");
    j
}

/// A number (or null) under the reference tolerance.
fn check_num(actual: &Value, expected: &Value, what: &str, is_p: bool) {
    match expected.as_f64() {
        None => assert!(actual.is_null(), "{what}: got {actual}, scipy null"),
        Some(e) => {
            let a = actual
                .as_f64()
                .unwrap_or_else(|| panic!("{what}: got {actual}, scipy {e}"));
            let ok = if is_p {
                p_matches(a, e)
            } else {
                relative_matches(a, e)
            };
            assert!(ok, "{what}: got {a}, scipy {e}");
        }
    }
}

/// (patient_id, side, visit_date, condition) of a listed leg.
fn leg_key(v: &Value) -> (String, String, String, String) {
    let s = |k: &str| v[k].as_str().unwrap_or_default().to_owned();
    (s("patient_id"), s("side"), s("visit_date"), s("condition"))
}

fn keys(list: &Value) -> Vec<(String, String, String, String)> {
    let mut k: Vec<_> = list.as_array().unwrap().iter().map(leg_key).collect();
    k.sort();
    k
}

/// The words gaitkit's reason must hold for each kind of unmatched leg the reference
/// names.
fn reason_words(kind: &str) -> &'static str {
    match kind {
        "no_afo" => "no `afo` trial of this leg",
        "no_barefoot" => "no `barefoot` trial of this leg",
        "one_visit" => "only one visit",
        "middle_visit" => "neither the first nor the last visit",
        "both_involved" => "both legs are involved",
        "neither_involved" => "neither leg is involved",
        "other_leg_missing" => "the other leg of this patient at this visit is not included",
        other => panic!("unknown kind {other}"),
    }
}

fn check_comparisons(actual: &Value, expected: &Value, study: &str) {
    let (a, e) = (
        actual["comparisons"].as_array().unwrap(),
        expected["comparisons"].as_array().unwrap(),
    );
    assert_eq!(a.len(), e.len(), "{study}: number of comparisons");
    for (i, (a, e)) in a.iter().zip(e).enumerate() {
        let what = format!(
            "{study} comparison {i} ({} {} {}@{} {} {})",
            e["design"], e["test"], e["parameter"], e["window"], e["group"], e["condition_a"]
        );
        for k in [
            "design",
            "test",
            "parameter",
            "window",
            "group",
            "condition_a",
            "condition_b",
            "n_a",
            "n_b",
            "n_pairs",
        ] {
            assert_eq!(a[k], e[k], "{what}: {k}");
        }
        if e["design"] == "unpaired" {
            assert_eq!(a["group_a"], e["group_a"], "{what}: group_a");
            assert_eq!(a["group_b"], e["group_b"], "{what}: group_b");
        }
        for k in ["statistic", "mean_difference", "mean_a", "mean_b"] {
            check_num(&a[k], &e[k], &format!("{what}: {k}"), false);
        }
        check_num(&a["p"], &e["p"], &format!("{what}: p"), true);
        // Same number under both names; t-tests also report it as t.
        assert_eq!(a["mean_difference"], a["mean_diff"], "{what}");
        if ["student", "welch", "paired_t"].contains(&e["test"].as_str().unwrap()) {
            assert_eq!(a["statistic"], a["t"], "{what}: statistic = t");
        }
        if e["p"].is_null() {
            assert!(a["reason"].is_string(), "{what}: a null p has a reason");
        }
        assert_eq!(
            keys(&a["left_out"]),
            keys(&e["left_out"]),
            "{what}: left_out"
        );
        for l in a["left_out"].as_array().unwrap() {
            assert!(
                l["reason"].as_str().unwrap().contains("an empty sample"),
                "{what}: {l}"
            );
        }
        // Unmatched: the same legs as the reference, each with its reason.
        assert_eq!(
            keys(&a["unmatched"]),
            keys(&e["unmatched"]),
            "{what}: unmatched"
        );
        for u in e["unmatched"].as_array().unwrap() {
            let got = a["unmatched"]
                .as_array()
                .unwrap()
                .iter()
                .find(|x| leg_key(x) == leg_key(u))
                .unwrap();
            let reason = got["reason"].as_str().unwrap();
            let words = reason_words(u["kind"].as_str().unwrap());
            assert!(reason.contains(words), "{what}: {reason:?} lacks {words:?}");
        }
    }
}

fn check_correlations(actual: &Value, expected: &Value, study: &str) {
    let (a, e) = (
        actual["correlations"].as_array().unwrap(),
        expected["correlations"].as_array().unwrap(),
    );
    assert_eq!(a.len(), e.len(), "{study}: number of correlations");
    for (i, (a, e)) in a.iter().zip(e).enumerate() {
        let what = format!(
            "{study} correlation {i} ({} {} {} {} {} {})",
            e["method"], e["group"], e["condition"], e["window"], e["x"], e["y"]
        );
        for k in ["method", "group", "condition", "window", "x", "y", "n"] {
            assert_eq!(a[k], e[k], "{what}: {k}");
        }
        check_num(&a["rho"], &e["rho"], &format!("{what}: rho"), false);
        check_num(&a["p"], &e["p"], &format!("{what}: p"), true);
    }
}

/// Descriptives per group and condition as scipy has them; none equals the mean a
/// pooled (barefoot and afo trials averaged together) analysis would give.
fn check_descriptives(actual: &Value, expected: &Value, study: &str) {
    let rows = actual["descriptives"].as_array().unwrap();
    let find = |e: &Value, with_condition: bool| {
        rows.iter().find(|d| {
            d["group"] == e["group"]
                && d["parameter"] == e["parameter"]
                && d["window"] == e["window"]
                && (!with_condition || d["condition"] == e["condition"])
        })
    };
    for e in expected["descriptives"].as_array().unwrap() {
        let what = format!(
            "{study} descriptive {} {} {}@{}",
            e["group"], e["condition"], e["parameter"], e["window"]
        );
        let d = find(e, true).unwrap_or_else(|| panic!("{what}: no such row"));
        assert_eq!(d["n"], e["n"], "{what}: n");
        check_num(&d["mean"], &e["mean"], &format!("{what}: mean"), false);
        check_num(&d["sd"], &e["sd"], &format!("{what}: sd"), false);
    }
    // Every parameter row carries its condition: no row pools the two.
    for d in rows.iter().filter(|d| !d["window"].is_null()) {
        assert!(d["condition"].is_string(), "{study}: pooled row {d}");
    }
    for e in expected["pooled_descriptives"].as_array().unwrap() {
        let pooled = e["mean"].as_f64().unwrap();
        for d in rows.iter().filter(|d| {
            d["group"] == e["group"]
                && d["parameter"] == e["parameter"]
                && d["window"] == e["window"]
        }) {
            let m = d["mean"].as_f64().unwrap();
            assert!(
                (m - pooled).abs() > 0.02,
                "{study}: {} {} {}@{} mean {m} is the pooled {pooled}",
                e["group"],
                d["condition"],
                e["parameter"],
                e["window"]
            );
        }
    }
}

#[test]
fn unpaired_designs_match_scipy_within_each_condition() {
    let a = analyze_study("unpaired");
    let e = expected("unpaired");
    check_comparisons(&a, &e, "unpaired");
    check_descriptives(&a, &e, "unpaired");
    assert_eq!(a["settings"]["test"], "welch", "the study's default test");
}

#[test]
fn paired_left_right_and_correlations_match_scipy() {
    let a = analyze_study("paired");
    let e = expected("paired");
    check_comparisons(&a, &e, "paired");
    check_correlations(&a, &e, "paired");
    check_descriptives(&a, &e, "paired");
    // The fixture's point: one-condition legs (H07 L barefoot only, D06 R afo only)
    // are listed, with their reason, in the pairs by condition.
    let by_condition = a["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| {
            c["design"] == "paired"
                && c["condition_a"] == "barefoot"
                && c["condition_b"] == "afo"
                && c["group"] == "hemiplegia"
        })
        .unwrap();
    let h07 = by_condition["unmatched"]
        .as_array()
        .unwrap()
        .iter()
        .find(|u| u["patient_id"] == "H07" && u["side"] == "L")
        .expect("H07 L (barefoot only) is unmatched");
    assert_eq!(h07["condition"], "barefoot");
    assert!(h07["reason"].as_str().unwrap().contains("no `afo` trial"));
}

/// Every key of `pre` is in `new` with the same value (numbers to the reference
/// tolerance), except those `skip` names; `new` may add only the keys `added`
/// allows for the path.
fn same_but_added(
    pre: &Value,
    new: &Value,
    path: &str,
    added: &dyn Fn(&str) -> &'static [&'static str],
) {
    match (pre, new) {
        (Value::Object(p), Value::Object(n)) => {
            for k in n.keys() {
                assert!(
                    p.contains_key(k) || added(path).contains(&k.as_str()),
                    "{path}: key `{k}` is new and not one study files add"
                );
            }
            for (k, v) in p {
                let n = new
                    .get(k)
                    .unwrap_or_else(|| panic!("{path}: key `{k}` is gone"));
                same_but_added(v, n, &format!("{path}.{k}"), added);
            }
        }
        (Value::Array(p), Value::Array(n)) => {
            assert_eq!(p.len(), n.len(), "{path}: length");
            for (i, (a, b)) in p.iter().zip(n).enumerate() {
                same_but_added(a, b, &format!("{path}[]{i}"), added);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if path.ends_with(".model_parameters.tolerance") {
                // The default tolerance went from 1e-6 to 1e-5 with the engine speed-up
                // (docs/model.md, "Engine speed-up": converged, no angle moves by more
                // than 4e-5 deg).
                assert_eq!((a, b), (1e-6, 1e-5), "{path}");
            } else if path.contains(".attenuation[]") || path.contains(".model[]") {
                // Model values: the engine was sped up since, with every
                // reported angle held within 0.01 deg of the pre-change snapshot
                // (triceps-sim tests/engine_snapshot.rs); the same bound here.
                assert!((b - a).abs() <= 0.01, "{path}: before {a}, now {b}");
            } else {
                assert!(relative_matches(b, a), "{path}: before {a}, now {b}");
            }
        }
        _ => assert_eq!(pre, new, "{path}"),
    }
}

/// The keys study files add to `analyze --format json`, by where they are.
fn analyze_added(path: &str) -> &'static [&'static str] {
    let last = path.rsplit('.').next().unwrap_or("");
    if last.starts_with("comparisons[]") {
        &[
            "design",
            "test",
            "group",
            "condition_a",
            "condition_b",
            "n_pairs",
            "statistic",
            "mean_difference",
            "p_method",
            "note",
            "unmatched",
        ]
    } else if last.starts_with("correlations[]") {
        &["condition", "method", "p_detail", "note"]
    } else {
        &[]
    }
}

#[test]
fn brunner2008_study_file_reproduces_the_pre_issue_analysis() {
    let with_study = gaitkit()
        .args([
            "analyze",
            "--study",
            "data/studies/brunner2008.toml",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    let without = gaitkit()
        .args(["analyze", "--format", "json"])
        .output()
        .unwrap();
    assert!(with_study.status.success() && without.status.success());
    assert_eq!(
        String::from_utf8_lossy(&with_study.stdout),
        String::from_utf8_lossy(&without.stdout),
        "--study brunner2008.toml and the built-in study print the same JSON"
    );
    let new: Value = serde_json::from_slice(&with_study.stdout).unwrap();
    // Written by the binary from before study files (commit e25c363):
    // gaitkit analyze --legs data/sample/legs.csv --kinematics data/sample/kinematics.csv --format json
    let mut pre = read_json("tests/data/pre_study/analyze.json");
    // The one value study files change: Spearman's p is "auto" (for n = 49 and 80
    // that is the t-approximation, as before: p_method stays t_approx below).
    assert_eq!(pre["settings"]["spearman_p"], "t_approx");
    assert_eq!(new["settings"]["spearman_p"], "auto");
    pre["settings"]["spearman_p"] = "auto".into();
    same_but_added(&pre, &new, "analyze", &analyze_added);
    assert!(!pre["comparisons"].as_array().unwrap().is_empty());
    for c in new["comparisons"].as_array().unwrap() {
        assert_eq!(c["design"], "unpaired");
        assert_eq!(c["test"], "student");
        assert_eq!(c["statistic"], c["t"]);
        assert!(c["unmatched"].as_array().unwrap().is_empty());
    }
    for c in new["correlations"].as_array().unwrap() {
        assert_eq!(c["method"], "spearman");
        assert!(c["condition"].is_null());
    }
}

#[test]
fn brunner2008_study_file_leaves_every_summary_value_unchanged() {
    let args = [
        "summary",
        "--study",
        "data/studies/brunner2008.toml",
        "--legs",
        "data/sample/legs.csv",
        "--kinematics",
        "data/sample/kinematics.csv",
        "--format",
        "json",
    ];
    let mut new = json_of(&args);
    // Written by the binary from before study files (commit e25c363):
    // gaitkit summary --legs data/sample/legs.csv --kinematics data/sample/kinematics.csv --format json
    let mut pre = read_json("tests/data/pre_study/summary.json");
    // The explanation's text prints p < 0.001 as "<0.001" now;
    // its numbers are those of `flexion`, compared below.
    let p_free = |s: &Value| {
        let s = s.as_str().unwrap();
        let mut out = String::new();
        let mut rest = s;
        while let Some(i) = rest.find("(p ") {
            out.push_str(&rest[..i]);
            rest = &rest[i + rest[i..].find(')').unwrap() + 1..];
        }
        out + rest
    };
    assert_eq!(p_free(&pre["explanation"]), p_free(&new["explanation"]));
    pre.as_object_mut().unwrap().remove("explanation");
    new.as_object_mut().unwrap().remove("explanation");
    // The verdicts' text changed since: they rest on SPM{t} regression clusters now and
    // name the method (crates/gaitkit/tests/cli/summary.rs checks them); every value
    // stays.
    for doc in [&mut pre, &mut new] {
        for row in doc["rows"].as_array_mut().unwrap() {
            assert!(row["verdict"].is_string());
            row.as_object_mut().unwrap().remove("verdict");
        }
    }
    let added = |path: &str| -> &'static [&'static str] {
        if path == "summary" {
            // unit, claims, claims_reason, conclusions: the verdicts read from the
            // claims table, and one conclusion per group.
            &[
                "groups",
                "condition",
                "unit",
                "claims",
                "claims_reason",
                "conclusions",
            ]
        } else if path == "summary.data" {
            &["study", "study_file"]
        } else if path.contains(".clinic[]") {
            // p_method: added with study files; spm: the cell's SPM{t} regression;
            // patients: whose legs the correlation holds.
            &["p_method", "spm", "patients", "patients_with_two_legs"]
        } else if path.starts_with("summary.rows[]") {
            // The paper's claims on the row's variable, and each group's typed verdict.
            &["model_claims", "groups"]
        } else {
            &[]
        }
    };
    same_but_added(&pre, &new, "summary", &added);
    // Every model value, rho, p and n is there to compare.
    let rows = pre["rows"].as_array().unwrap();
    assert!(rows.len() >= 6);
    assert!(rows
        .iter()
        .all(|r| !r["clinic"].as_array().unwrap().is_empty()));
}

#[test]
fn a_condition_column_in_one_table_only_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let legs = dir.path().join("legs.csv");
    // The fixture's legs without their condition column.
    let text = std::fs::read_to_string(root().join(FIXTURE).join("legs.csv")).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    let no_condition: String = text
        .lines()
        .filter_map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(5);
            let row = cells.join(",");
            seen.insert(row.clone()).then_some(row + "\n")
        })
        .collect();
    std::fs::write(&legs, no_condition).unwrap();
    let out = gaitkit()
        .args([
            "analyze",
            "--study",
            &format!("{FIXTURE}/paired.toml"),
            "--legs",
        ])
        .arg(&legs)
        .args([
            "--kinematics",
            &format!("{FIXTURE}/kinematics.csv"),
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty(), "no partial output");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("legs.csv")
            && err.contains("has no `condition` column")
            && err.contains("kinematics.csv has one"),
        "{err}"
    );
}

#[test]
fn an_unknown_group_with_a_study_file_is_an_error() {
    for command in ["analyze", "curves"] {
        let out = gaitkit()
            .args([
                command,
                "--study",
                &format!("{FIXTURE}/paired.toml"),
                "--groups",
                "hemiplegia,quadriplegia",
                "--format",
                "json",
            ])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{command}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("no group `quadriplegia`") && err.contains("hemiplegia, diplegia"),
            "{command}: {err}"
        );
    }
}

#[test]
fn a_group_without_legs_in_curves_is_an_error() {
    // empty_group.toml: groups hemiplegia and quadriplegia; the fixture has no
    // quadriplegic leg.
    let out = gaitkit()
        .args([
            "curves",
            "--study",
            &format!("{FIXTURE}/empty_group.toml"),
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty(), "no empty figure or table");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("group `quadriplegia` has no included legs"),
        "{err}"
    );
}

//! End-to-end tests of `gaitkit sensitivity` and `gaitkit sensitivity merge`.

use std::path::Path;

use predicates::prelude::*;
use serde_json::Value;

use crate::common::{gaitkit, json_of};

/// Two factors keep these runs short (the shipped file has 45).
const SMALL_RANGES: &str = "\
[[parameter]]
name = \"spine_twist_stiffness_n_m_per_rad\"
distribution = \"log_uniform\"
low = 25.0
high = 400.0
reason = \"no twist stiffness in the paper\"

[[parameter]]
name = \"muscle_shortening_m\"
distribution = \"uniform\"
low = 0.04
high = 0.06
reason = \"pre-stretch +-10 mm\"
";

fn small_ranges(dir: &Path) -> String {
    let p = dir.join("small.toml");
    std::fs::write(&p, SMALL_RANGES).unwrap();
    p.display().to_string()
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

fn sorted(k: &[&str]) -> Vec<String> {
    let mut k: Vec<String> = k.iter().map(|s| s.to_string()).collect();
    k.sort();
    k
}

#[test]
fn json_follows_the_issue_contract_and_defaults_equal_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let ranges = small_ranges(dir.path());
    let v = json_of(&[
        "sensitivity",
        "--samples",
        "6",
        "--seed",
        "5",
        "--posture-set",
        "equinus",
        "--ranges",
        &ranges,
        "--threads",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(v["samples"], 6);
    assert_eq!(v["seed"], 5);
    assert_eq!(v["design"], "lhs");
    let p = &v["parameters"][0];
    assert_eq!(
        keys(p),
        sorted(&["name", "distribution", "low", "high", "default", "reason"])
    );
    assert_eq!(p["name"], "spine_twist_stiffness_n_m_per_rad");
    assert_eq!(p["distribution"], "log_uniform");
    assert_eq!(p["default"], 100.0);
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 8 * 3 * 9);
    assert_eq!(
        keys(&cells[0]),
        sorted(&[
            "posture_set",
            "posture",
            "muscle",
            "angle",
            "default",
            "median",
            "p05",
            "p95"
        ])
    );
    for c in cells {
        let (lo, med, hi) = (
            c["p05"].as_f64().unwrap(),
            c["median"].as_f64().unwrap(),
            c["p95"].as_f64().unwrap(),
        );
        assert!(lo <= med && med <= hi, "{c}");
    }
    let claims = v["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 4);
    assert_eq!(keys(&claims[0]), sorted(&["claim", "share_holding"]));
    let dirs = v["directions"].as_array().unwrap();
    assert_eq!(dirs.len(), 18);
    assert_eq!(
        keys(&dirs[0]),
        sorted(&["variable", "muscle", "share_agreeing"])
    );
    let idx = v["indices"].as_array().unwrap();
    assert!(!idx.is_empty());
    assert_eq!(
        keys(&idx[0]),
        sorted(&["output", "parameter", "kind", "value", "ci_low", "ci_high"])
    );
    assert!(idx.iter().all(|i| i["kind"] == "prcc"));
    assert!(v["failed_runs"].as_array().unwrap().is_empty());

    // The cells' defaults are `simulate`'s numbers.
    let sim = json_of(&["simulate", "--format", "json"]);
    for r in sim["runs"].as_array().unwrap() {
        for (angle, want) in r["changes_deg"].as_object().unwrap() {
            let cell = cells
                .iter()
                .find(|c| {
                    c["posture"] == r["posture"]
                        && c["muscle"] == r["muscle"]
                        && c["angle"] == angle.as_str()
                })
                .unwrap();
            assert_eq!(
                cell["default"].as_f64().unwrap(),
                want.as_f64().unwrap(),
                "{cell}"
            );
        }
    }
}

#[test]
fn shards_merge_to_the_unsharded_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let ranges = small_ranges(dir.path());
    let common = [
        "--samples",
        "5",
        "--seed",
        "9",
        "--posture-set",
        "equinus",
        "--ranges",
        &ranges,
        "--threads",
        "2",
    ];
    for format in ["json", "table"] {
        let single = gaitkit()
            .arg("sensitivity")
            .args(common)
            .args(["--format", format])
            .output()
            .unwrap();
        assert!(
            single.status.success(),
            "{}",
            String::from_utf8_lossy(&single.stderr)
        );
        let mut files = Vec::new();
        // Shards given out of order.
        for k in [3, 1, 2] {
            let f = dir.path().join(format!("slice{k}.json"));
            gaitkit()
                .arg("sensitivity")
                .args(common)
                .args(["--shard", &format!("{k}/3"), "--out", f.to_str().unwrap()])
                .assert()
                .success();
            files.push(f.display().to_string());
        }
        let merged = gaitkit()
            .args(["sensitivity", "merge"])
            .args(&files)
            .args(["--format", format])
            .output()
            .unwrap();
        assert!(
            merged.status.success(),
            "{}",
            String::from_utf8_lossy(&merged.stderr)
        );
        assert!(!single.stdout.is_empty());
        assert_eq!(single.stdout, merged.stdout, "format {format}");
        // A missing slice is named.
        gaitkit()
            .args(["sensitivity", "merge", &files[0], &files[1]])
            .assert()
            .code(1)
            .stderr(predicate::str::contains("missing slices: 2/3"));
    }
}

#[test]
fn sobol_design_reports_first_and_total_order_indices() {
    let dir = tempfile::tempdir().unwrap();
    let ranges = small_ranges(dir.path());
    let v = json_of(&[
        "sensitivity",
        "--design",
        "sobol",
        "--samples",
        "3",
        "--posture-set",
        "perry",
        "--ranges",
        &ranges,
        "--format",
        "json",
    ]);
    assert_eq!(v["design"], "sobol");
    assert_eq!(v["samples"], 3);
    let idx = v["indices"].as_array().unwrap();
    for kind in ["first_order", "total_order"] {
        assert!(idx.iter().any(|i| i["kind"] == kind), "no {kind}");
    }
    // 3 base samples × (2 + 2) rows, every cell from perry.
    assert!(v["cells"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["posture_set"] == "perry"));
}

#[test]
fn bad_input_is_an_error_naming_it() {
    gaitkit()
        .args(["sensitivity", "--shard", "3/2"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--shard `3/2`"));
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[[parameter]]\nname = \"friction_coefficient\"\ndistribution = \"uniform\"\nlow = 2.0\nhigh = 3.0\nreason = \"x\"\n",
    )
    .unwrap();
    gaitkit()
        .args([
            "sensitivity",
            "--samples",
            "2",
            "--ranges",
            bad.to_str().unwrap(),
        ])
        .assert()
        .code(1)
        .stderr(
            predicate::str::contains("bad.toml")
                .and(predicate::str::contains("friction_coefficient")),
        );
    let junk = dir.path().join("junk.json");
    std::fs::write(&junk, "{}").unwrap();
    gaitkit()
        .args(["sensitivity", "merge", junk.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("not a sensitivity slice file"));
}

#[test]
fn samples_out_writes_every_sample_and_shards_join_in_row_order() {
    let dir = tempfile::tempdir().unwrap();
    let ranges = small_ranges(dir.path());
    let path = |name: &str| dir.path().join(name).display().to_string();
    // 4 samples of 2 factors: fewer than the 2 + 3 partial rank correlation needs.
    let common = [
        "--samples",
        "4",
        "--seed",
        "9",
        "--posture-set",
        "equinus",
        "--ranges",
        &ranges,
        "--threads",
        "2",
    ];
    let all = gaitkit()
        .arg("sensitivity")
        .args(common)
        .args(["--format", "json", "--samples-out", &path("all.csv")])
        .output()
        .unwrap();
    assert!(all.status.success());
    let stderr = String::from_utf8_lossy(&all.stderr);
    assert!(
        stderr.starts_with("warning: --samples 4 is too small for the lhs design")
            && stderr.contains("use --samples 5 or more"),
        "{stderr}"
    );
    let v: Value = serde_json::from_slice(&all.stdout).unwrap();
    assert!(v["indices"].as_array().unwrap().is_empty());
    assert!(v["indices_reason"]
        .as_str()
        .unwrap()
        .contains("at least 5 usable samples"));
    let csv = std::fs::read_to_string(path("all.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 4);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..4],
        [
            "sample",
            "spine_twist_stiffness_n_m_per_rad",
            "muscle_shortening_m",
            "pelvic_retraction/soleus"
        ]
    );
    // The outputs are the indices' output names.
    assert!(header.contains(&"hip_internal_rotation/both"));
    for (i, line) in lines[1..].iter().enumerate() {
        assert!(line.starts_with(&format!("{i},")), "{line}");
    }
    // The table says why there are no drivers.
    gaitkit()
        .arg("sensitivity")
        .args(common)
        .assert()
        .success()
        .stdout(
            predicate::str::contains("not computed").and(predicate::str::contains(
                "the design is too small (4 samples)",
            )),
        );
    // Shards write their own rows; merge joins them in row order.
    let mut slices = Vec::new();
    let mut rows = Vec::new();
    for k in [2, 1] {
        let (slice, out) = (
            path(&format!("slice{k}.json")),
            path(&format!("rows{k}.csv")),
        );
        gaitkit()
            .arg("sensitivity")
            .args(common)
            .args([
                "--shard",
                &format!("{k}/2"),
                "--out",
                &slice,
                "--samples-out",
                &out,
            ])
            .assert()
            .success();
        slices.push(slice);
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text.lines().next(), Some(lines[0]));
        rows.push(text.lines().skip(1).map(str::to_owned).collect::<Vec<_>>());
    }
    assert_eq!(rows[1].len() + rows[0].len(), 4);
    assert_eq!([rows[1].clone(), rows[0].clone()].concat(), lines[1..]);
    gaitkit()
        .args(["sensitivity", "merge"])
        .args(&slices)
        .args(["--format", "json", "--samples-out", &path("merged.csv")])
        .assert()
        .success();
    assert_eq!(std::fs::read_to_string(path("merged.csv")).unwrap(), csv);
    // Parquet is refused before anything runs.
    gaitkit()
        .arg("sensitivity")
        .args(common)
        .args(["--samples-out", &path("all.parquet")])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("Parquet is not available yet"));
}

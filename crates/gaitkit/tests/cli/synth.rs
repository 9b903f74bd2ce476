//! End-to-end tests of `gaitkit synth` (SYNTHETIC — NOT PATIENT DATA).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use predicates::prelude::*;

use crate::common::{gaitkit, root};

/// The seed `docs/sample-cohort.md` names for the shipped `data/sample/`.
const DOC_SEED: &str = "2008";

fn synth(dir: &Path, extra: &[&str]) {
    gaitkit()
        .arg("synth")
        .arg("--out")
        .arg(dir)
        .args(extra)
        .assert()
        .success();
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn same_seed_gives_the_same_bytes_and_another_seed_does_not() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let c = tempfile::tempdir().unwrap();
    synth(a.path(), &["--seed", "17"]);
    synth(b.path(), &["--seed", "17"]);
    synth(c.path(), &["--seed", "18"]);
    for f in ["legs.csv", "kinematics.csv", "README.txt"] {
        assert!(
            read(&a.path().join(f)) == read(&b.path().join(f)),
            "{f} differs between two runs with seed 17"
        );
    }
    assert!(read(&a.path().join("kinematics.csv")) != read(&c.path().join("kinematics.csv")));
}

#[test]
fn shipped_sample_is_synth_of_the_documented_seed() {
    let docs = std::fs::read_to_string(root().join("docs/sample-cohort.md")).unwrap();
    assert!(
        docs.contains(&format!("--seed {DOC_SEED}")),
        "docs/sample-cohort.md must name seed {DOC_SEED}"
    );
    let out = tempfile::tempdir().unwrap();
    synth(out.path(), &["--seed", DOC_SEED]);
    for f in ["legs.csv", "kinematics.csv", "README.txt"] {
        let shipped = read(&root().join("data/sample").join(f));
        assert!(
            shipped == read(&out.path().join(f)),
            "data/sample/{f} is not `gaitkit synth --seed {DOC_SEED}` output: regenerate it"
        );
    }
    let readme = String::from_utf8(read(&out.path().join("README.txt"))).unwrap();
    assert!(readme.starts_with("SYNTHETIC — NOT PATIENT DATA"));
    assert!(readme.contains(&format!("seed:   {DOC_SEED}")));
    assert!(readme.contains(&format!("gaitkit version {}", env!("CARGO_PKG_VERSION"))));
}

/// `YYYY-MM-DD` minus `months` calendar months, day clamped to the month's end
/// (docs/specification/data-and-stats.md), computed by hand, independently of the generator's chrono.
fn minus_months((y, m, d): (i32, u32, u32), months: u32) -> (i32, u32, u32) {
    let total = y * 12 + (m as i32 - 1) - months as i32;
    let (y2, m2) = (total.div_euclid(12), total.rem_euclid(12) as u32 + 1);
    let leap = (y2 % 4 == 0 && y2 % 100 != 0) || y2 % 400 == 0;
    let last = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ][m2 as usize - 1];
    (y2, m2, d.min(last))
}

fn ymd(s: &str) -> (i32, u32, u32) {
    let p: Vec<&str> = s.split('-').collect();
    assert_eq!(p.len(), 3, "date {s}");
    (
        p[0].parse().unwrap(),
        p[1].parse().unwrap(),
        p[2].parse().unwrap(),
    )
}

fn within(treatment: &str, visit: &str, months: u32) -> bool {
    if treatment.is_empty() {
        return false;
    }
    let (t, v) = (ymd(treatment), ymd(visit));
    t > minus_months(v, months) && t <= v
}

/// Plantarflexion at initial contact per leg: minus the mean over trials of the 0 %
/// `ankle_dorsiflexion` sample (every trial has a 0 % sample; no resampling needed).
fn pf_at_ic(dir: &Path) -> BTreeMap<(String, String, String), f64> {
    let mut rdr = csv::Reader::from_path(dir.join("kinematics.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let col = |name: &str| {
        h.iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let (pid, side, visit, pct, ankle) = (
        col("patient_id"),
        col("side"),
        col("visit_date"),
        col("cycle_pct"),
        col("ankle_dorsiflexion"),
    );
    let mut acc: BTreeMap<(String, String, String), (f64, f64)> = BTreeMap::new();
    for rec in rdr.records() {
        let rec = rec.unwrap();
        if rec[pct].parse::<f64>().unwrap() == 0.0 {
            let e = acc
                .entry((rec[pid].into(), rec[side].into(), rec[visit].into()))
                .or_default();
            e.0 += rec[ankle].parse::<f64>().unwrap();
            e.1 += 1.0;
        }
    }
    acc.into_iter().map(|(k, (s, n))| (k, -s / n)).collect()
}

#[test]
fn shipped_sample_has_the_designed_cohort_flow() {
    let dir = root().join("data/sample");
    let pf = pf_at_ic(&dir);
    let mut rdr = csv::Reader::from_path(dir.join("legs.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let col = |name: &str| {
        h.iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let order = [
        "diagnosis",
        "involved",
        "full_gait_analysis",
        "pf_at_initial_contact",
        "mg_terminal_swing",
        "botox_6_months",
        "casting_12_months",
        "previous_surgery",
    ];
    let mut removed: BTreeMap<&str, usize> = BTreeMap::new();
    let mut patients = BTreeSet::new();
    let mut included: BTreeMap<String, (BTreeSet<String>, usize)> = BTreeMap::new();
    let mut ages: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    let mut legs = 0;
    let (mut min_pf_in, mut max_pf_failing) = (f64::INFINITY, f64::NEG_INFINITY);
    for rec in rdr.records() {
        let r = rec.unwrap();
        legs += 1;
        let f = |name: &str| r[col(name)].to_string();
        let t = |name: &str| f(name) == "true";
        patients.insert(f("patient_id"));
        let diag = f("diagnosis").to_lowercase();
        let p = pf[&(f("patient_id"), f("side"), f("visit_date"))];
        // The study's criteria in order (docs/specification/data-and-stats.md); the first failure counts.
        let outcome = if diag != "hemiplegia" && diag != "diplegia" {
            "diagnosis"
        } else if !t("involved") {
            "involved"
        } else if !t("full_gait_analysis") {
            "full_gait_analysis"
        } else if p < 5.0 {
            max_pf_failing = max_pf_failing.max(p);
            "pf_at_initial_contact"
        } else if !t("mg_terminal_swing") {
            "mg_terminal_swing"
        } else if within(&f("last_botox_date"), &f("visit_date"), 6) {
            "botox_6_months"
        } else if within(&f("last_casting_date"), &f("visit_date"), 12) {
            "casting_12_months"
        } else if t("previous_surgery") {
            "previous_surgery"
        } else {
            "included"
        };
        assert_eq!(
            outcome,
            f("synth_expected"),
            "leg {} {} {}",
            f("patient_id"),
            f("side"),
            f("visit_date")
        );
        if outcome == "included" {
            min_pf_in = min_pf_in.min(p);
            let g = included.entry(diag.clone()).or_default();
            g.0.insert(f("patient_id"));
            g.1 += 1;
            ages.entry(diag)
                .or_default()
                .insert(f("patient_id"), f("age_years").parse().unwrap());
        } else {
            *removed
                .entry(order.iter().find(|c| **c == outcome).unwrap())
                .or_default() += 1;
        }
    }
    // Expected counts: the design table of docs/sample-cohort.md (49 hemiplegic and 47
    // diplegic children with 80 legs, as in Brunner et al. 2008, plus designed failures).
    assert_eq!((legs, patients.len()), (224, 111));
    let expected = [6, 61, 3, 6, 6, 5, 4, 4];
    for (c, n) in order.iter().zip(expected) {
        assert_eq!(removed.get(c).copied().unwrap_or(0), n, "removed by {c}");
    }
    assert_eq!(included["hemiplegia"].0.len(), 49);
    assert_eq!(included["hemiplegia"].1, 49);
    assert_eq!(included["diplegia"].0.len(), 47);
    assert_eq!(included["diplegia"].1, 80);
    // Robust margins around the 5° criterion (docs: ≥ 7° in, ≤ 3° failing).
    assert!(
        min_pf_in >= 7.0,
        "smallest included plantarflexion at IC {min_pf_in}"
    );
    assert!(
        max_pf_failing <= 3.0,
        "largest failing plantarflexion at IC {max_pf_failing}"
    );
    // Ages of the included children: the paper's mean ± SD (Brunner et al. 2008), to
    // the 0.05 y that writing one decimal allows.
    for (g, (m, sd)) in [("hemiplegia", (12.8, 5.6)), ("diplegia", (11.4, 3.8))] {
        let a: Vec<f64> = ages[g].values().copied().collect();
        let n = a.len() as f64;
        let mean = a.iter().sum::<f64>() / n;
        let s = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        assert!(
            (mean - m).abs() < 0.05 && (s - sd).abs() < 0.05,
            "{g}: {mean} ± {s}"
        );
    }
}

#[test]
fn scale_multiplies_the_design_with_five_full_trials_per_leg() {
    let out = tempfile::tempdir().unwrap();
    let assert = gaitkit()
        .args([
            "synth", "--seed", "3", "--scale", "2", "--format", "json", "--out",
        ])
        .arg(out.path())
        .assert()
        .success();
    let report: serde_json::Value = serde_json::from_slice(&assert.get_output().stdout).unwrap();
    assert_eq!(report["synthetic"], true);
    // Two copies of the 224-leg, 111-child design; uniform layout: 5 trials × 101 rows.
    assert_eq!(report["designed_flow"]["legs_in"], 448);
    assert_eq!(report["designed_flow"]["patients_in"], 222);
    assert_eq!(report["designed_flow"]["groups"]["diplegia"]["legs"], 160);
    assert_eq!(report["files"]["kinematics"]["rows"], 448 * 5 * 101);
    let legs = std::fs::read_to_string(out.path().join("legs.csv")).unwrap();
    assert_eq!(legs.lines().count(), 1 + 448);
    let kin = std::fs::read_to_string(out.path().join("kinematics.csv")).unwrap();
    assert_eq!(kin.lines().count(), 1 + 448 * 5 * 101);
    assert!(
        !kin.contains(",,"),
        "uniform layout has kinetics in every row"
    );
}

#[test]
fn bad_options_are_clear_errors() {
    let out = tempfile::tempdir().unwrap();
    gaitkit()
        .args(["synth", "--scale", "0", "--out"])
        .arg(out.path())
        .assert()
        .code(1)
        .stderr(predicates::str::contains("scale").and(predicates::str::contains("between 1 and")));
    // A directory that cannot be created: under a regular file.
    let file = out.path().join("plain-file");
    std::fs::write(&file, "x").unwrap();
    gaitkit()
        .args(["synth", "--out"])
        .arg(file.join("sub"))
        .assert()
        .code(1)
        .stderr(predicates::str::contains("plain-file"));
}

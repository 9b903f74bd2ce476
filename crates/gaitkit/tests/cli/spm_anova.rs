//! `curves --study` with `design = "anova"` on the shipped samples against spm1d 0.4.55.
//!
//! Expected values: the `sample` section of `tests/reference/spm_anova_expected.json`,
//! written by `tests/reference/spm_anova_reference.py`: the legs' curves rebuilt from
//! the CSVs in Python (each trial resampled onto 0–100 %, a leg's curve the mean of
//! its trials; paper signs), then spm1d 0.4.55 `anova1(Y, A, equal_var=True)` on
//! data/sample's three groups (tests/data/spm_anova/sample-anova1.toml) and
//! `anova1rm(Y, A, SUBJ)` on data/sample-paired's involved legs barefoot and with the
//! AFO (tests/data/spm_anova/sample-paired-anova1rm.toml), `.inference(0.05)`.
//! Tolerances: F 1e-9 relative; FWHM 1e-8; F* and cluster p 1e-6 relative (p below
//! 1e-10: 1e-12 absolute); cluster ends 1e-6 % of the cycle (the CSVs hold 4
//! decimals, read the same by both sides).

use crate::common::field_matches;
use serde_json::Value;

fn expected() -> Value {
    let path = crate::common::root().join("tests/reference/spm_anova_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn check(study: &str, design: &str) {
    let all = expected();
    let want: Vec<&Value> = all["sample"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["study"] == study)
        .collect();
    assert!(!want.is_empty());
    let j = crate::common::curves_json(study, &[]);
    let designs = j["designs"].as_array().expect("a `designs` array");
    let mut worst = 0.0_f64;
    for w in want {
        let var = w["variable"].as_str().unwrap();
        let what = format!("{design} {var}");
        let d = designs
            .iter()
            .find(|d| d["design"] == design && d["variables"][0] == var)
            .unwrap_or_else(|| panic!("{what}: missing"));
        assert_eq!(d["n"], w["n"], "{what}: legs");
        if w.get("error").is_some() {
            // Every leg's curves equal in both conditions at a sample: F is 0/0 there
            // (spm1d returns rounding noise); gaitkit says why it has no F.
            assert!(d["spm"]["z"].is_null(), "{what}");
            let reason = d["spm"]["reason"].as_str().unwrap();
            assert!(reason.contains("zero variance"), "{what}: {reason}");
            continue;
        }
        let (spm, e) = (&d["spm"], &w["expected"]);
        assert_eq!(spm["stat"], "F");
        assert_eq!(spm["inference"], "rft");
        worst = worst.max(field_matches(&what, spm, e));
        // Post-hoc: every pair of levels once, at the Šidák level.
        let levels = if design == "anova1" { 3 } else { 2 };
        let m = levels * (levels - 1) / 2;
        let post = d["post_hoc"].as_array().unwrap();
        assert_eq!(post.len(), m, "{what}: post-hoc pairs");
        let sidak = 1.0 - (1.0 - 0.05_f64).powf(1.0 / m as f64);
        for ph in post {
            assert!((ph["alpha"].as_f64().unwrap() - sidak).abs() < 1e-15);
            assert_eq!(
                ph["spm"]["alpha"].as_f64().unwrap(),
                ph["alpha"].as_f64().unwrap()
            );
        }
    }
    println!("{study}: largest relative difference to spm1d {worst:e}");
}

#[test]
fn spm_anova1_on_the_shipped_sample_equals_spm1d() {
    check("tests/data/spm_anova/sample-anova1.toml", "anova1");
}

#[test]
fn spm_anova1rm_on_the_shipped_paired_sample_equals_spm1d() {
    check(
        "tests/data/spm_anova/sample-paired-anova1rm.toml",
        "anova1rm",
    );
}

#[test]
fn spm_anova_study_errors_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("bad.toml");
    std::fs::write(
        &study,
        "name = \"x\"\n[[groups]]\nname = \"a\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"b\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"anova\"\nfactors = [\"speed\"]\n",
    )
    .unwrap();
    let err = crate::common::failure(crate::common::gaitkit().args([
        "curves",
        "--study",
        study.to_str().unwrap(),
    ]));
    assert!(
        err.contains("comparisons[1]") && err.contains("factors"),
        "{err}"
    );
}

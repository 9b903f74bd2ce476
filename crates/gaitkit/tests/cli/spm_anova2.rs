//! `curves --study` with `design = "anova"`, `factors = ["group", "condition"]` (the
//! two-way ANOVA with the condition repeated, spm1d's `anova2onerm`) on the shipped
//! paired sample against spm1d 0.4.55.
//!
//! Expected values: the `sample` section of `tests/reference/spm_anova2_expected.json`,
//! written by `tests/reference/spm_anova2_reference.py`: the legs' curves rebuilt from
//! the CSVs in Python (each trial resampled onto 0–100 %, a leg's curve the mean of
//! its trials; paper signs), then `spm1d.stats.anova2onerm(Y, A, B, SUBJ)` on
//! data/sample-paired's involved hemiplegic and diplegic legs, barefoot and with the
//! AFO (tests/data/spm_anova/sample-paired-anova2onerm.toml), `.inference(0.05)`.
//! Tolerances: F 1e-9 relative; FWHM 1e-8; F* and cluster p 1e-6 relative (p below
//! 1e-10: 1e-12 absolute); cluster ends 1e-6 % of the cycle.

use serde_json::Value;

const STUDY: &str = "tests/data/spm_anova/sample-paired-anova2onerm.toml";
const EFFECTS: [&str; 3] = ["group", "condition", "group×condition"];

fn rel(what: &str, got: f64, want: f64, tol: f64) -> f64 {
    let r = if want == 0.0 {
        got.abs()
    } else {
        ((got - want) / want).abs()
    };
    assert!(r <= tol, "{what}: {got} vs spm1d {want} (relative {r:e})");
    r
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn spm_anova2onerm_on_the_shipped_paired_sample_equals_spm1d() {
    let path = crate::common::root().join("tests/reference/spm_anova2_expected.json");
    let all: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let j = crate::common::json_of(&["curves", "--study", STUDY, "--format", "json"]);
    let designs = j["designs"].as_array().expect("a `designs` array");
    let mut worst = 0.0_f64;
    let want = all["sample"].as_array().unwrap();
    assert_eq!(want.len(), 2);
    for w in want {
        let var = w["variable"].as_str().unwrap();
        for (k, effect) in EFFECTS.iter().enumerate() {
            let what = format!("{var} {effect}");
            let d = designs
                .iter()
                .find(|d| {
                    d["design"] == "anova2onerm"
                        && d["effect"] == *effect
                        && d["variables"][0] == var
                })
                .unwrap_or_else(|| panic!("{what}: missing"));
            assert_eq!(d["factors"], serde_json::json!(["group", "condition"]));
            assert_eq!(d["groups"], serde_json::json!(["hemiplegia", "diplegia"]));
            assert_eq!(d["conditions"], serde_json::json!(["barefoot", "afo"]));
            assert_eq!(d["n"], w["n"], "{what}: legs");
            assert!(d.get("post_hoc").is_none(), "{what}: no post-hoc");
            let (spm, e) = (&d["spm"], &w["rft"][k]);
            assert_eq!(spm["stat"], "F");
            assert_eq!(spm["inference"], "rft");
            assert_eq!(spm["df"], e["df"], "{what}: df");
            for (i, (g, x)) in floats(&spm["z"]).iter().zip(floats(&e["z"])).enumerate() {
                worst = worst.max(rel(&format!("{what} F[{i}]"), *g, x, 1e-9));
            }
            worst = worst.max(rel(
                &what,
                spm["fwhm"].as_f64().unwrap(),
                e["fwhm"].as_f64().unwrap(),
                1e-8,
            ));
            worst = worst.max(rel(
                &format!("{what} F*"),
                spm["threshold"].as_f64().unwrap(),
                e["zstar"].as_f64().unwrap(),
                1e-6,
            ));
            let got = spm["clusters"].as_array().unwrap();
            let exp = e["clusters"].as_array().unwrap();
            assert_eq!(got.len(), exp.len(), "{what}: clusters");
            for (c, x) in got.iter().zip(exp) {
                for (k, kk) in [("start_pct", "start"), ("end_pct", "end")] {
                    let d = (c[k].as_f64().unwrap() - x[kk].as_f64().unwrap()).abs();
                    assert!(d < 1e-6, "{what}: {k} {c} vs {x}");
                }
                let (p, pe) = (c["p"].as_f64().unwrap(), x["p"].as_f64().unwrap());
                if pe < 1e-10 {
                    assert!((p - pe).abs() < 1e-12, "{what}: p {p} vs {pe}");
                } else {
                    worst = worst.max(rel(&format!("{what} cluster p"), p, pe, 1e-6));
                }
            }
        }
    }
    println!("{STUDY}: largest relative difference to spm1d {worst:e}");
}

#[test]
fn spm_anova2onerm_by_permutations_runs_from_the_study() {
    let j = crate::common::json_of(&[
        "curves",
        "--study",
        STUDY,
        "--method",
        "spm-perm",
        "--permutations",
        "1000",
        "--format",
        "json",
    ]);
    let designs = j["designs"].as_array().unwrap();
    let two_way: Vec<&Value> = designs
        .iter()
        .filter(|d| d["design"] == "anova2onerm")
        .collect();
    assert_eq!(two_way.len(), 6, "three effects × two variables");
    for d in two_way {
        assert_eq!(d["spm"]["inference"], "permutation", "{d}");
        assert_eq!(d["spm"]["permutations"], 1000);
        assert!(d["spm"]["threshold"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn factors_condition_group_names_the_order_to_write() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("bad.toml");
    std::fs::write(
        &study,
        "name = \"x\"\nconditions = [\"barefoot\", \"afo\"]\n[[groups]]\nname = \"a\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"b\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"anova\"\nfactors = [\"condition\", \"group\"]\n",
    )
    .unwrap();
    let err = crate::common::failure(crate::common::gaitkit().args([
        "curves",
        "--study",
        study.to_str().unwrap(),
    ]));
    assert!(
        err.contains("comparisons[1]") && err.contains("[\"group\", \"condition\"]"),
        "{err}"
    );
}

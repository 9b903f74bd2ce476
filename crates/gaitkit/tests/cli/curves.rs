//! End-to-end tests of `gaitkit curves` on `tests/data/analyze_fixture`, against the
//! pointwise scipy.stats.ttest_ind of `tests/reference/analyze_reference.py`
//! (stored in `tests/reference/analyze_expected.json`, key `curves`).

use crate::analyze::{check_num, expected, run_json, KIN, LEGS};
use crate::common::{gaitkit, stdout_of};
use serde_json::Value;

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

// ---------------------------------------------------------------------------- SPM
//
// Expected values: `tests/reference/spm_expected.json`, key `end_to_end`, written by
// `tests/reference/spm_reference.py`: the per-leg curves rebuilt from the same CSVs
// by `analyze_reference.py`'s pipeline, then spm1d 0.4.55 `ttest2(equal_var=True /
// False)` and `regress`, each with `inference(0.05, two_tailed=True, interp=True)`.
// Tolerances as `gaitstats::stats::prec`: t 1e-10 relative, FWHM 1e-8, t* and
// cluster p 1e-6 relative (1e-12 absolute below 1e-10), cluster ends 1e-6 %.

use gaitstats::stats::prec::{
    P_ABSOLUTE, P_SMALL, SPM_ENDPOINT_PCT, SPM_FWHM_RELATIVE, SPM_P_RELATIVE,
    SPM_THRESHOLD_RELATIVE, SPM_T_RELATIVE,
};

const SAMPLE_LEGS: &str = "data/sample/legs.csv";
const SAMPLE_KIN: &str = "data/sample/kinematics.csv";

fn spm_expected() -> Value {
    let path = crate::common::root().join("tests/reference/spm_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn rel(actual: &Value, expected: &Value, tol: f64, what: &str) {
    let (a, e) = (actual.as_f64().unwrap(), expected.as_f64().unwrap());
    let err = if a == e { 0.0 } else { (a - e).abs() / e.abs() };
    assert!(err <= tol, "{what}: {a} vs spm1d {e} (relative {err:e})");
}

/// An `spm` block against spm1d's numbers for the same curves.
fn check_spm(spm: &Value, want: &Value, what: &str) {
    let t = spm["t"].as_array().unwrap();
    let wt = want["t"].as_array().unwrap();
    assert_eq!(t.len(), 101, "{what}");
    for (i, (a, e)) in t.iter().zip(wt).enumerate() {
        rel(a, e, SPM_T_RELATIVE, &format!("{what}: t at {i} %"));
    }
    assert_eq!(spm["df"][0], 1.0);
    rel(
        &spm["df"][1],
        &want["df"],
        SPM_T_RELATIVE,
        &format!("{what}: df"),
    );
    rel(
        &spm["fwhm"],
        &want["fwhm"],
        SPM_FWHM_RELATIVE,
        &format!("{what}: FWHM"),
    );
    rel(
        &spm["threshold"],
        &want["threshold"],
        SPM_THRESHOLD_RELATIVE,
        &format!("{what}: t*"),
    );
    let got = spm["clusters"].as_array().unwrap();
    let exp = want["clusters"].as_array().unwrap();
    assert_eq!(
        got.len(),
        exp.len(),
        "{what}: clusters {got:?} vs spm1d {exp:?}"
    );
    for (c, w) in got.iter().zip(exp) {
        for (k, wk) in [
            ("start_pct", "start"),
            ("end_pct", "end"),
            ("extent_pct", "extent"),
        ] {
            let err = (c[k].as_f64().unwrap() - w[wk].as_f64().unwrap()).abs();
            assert!(err <= SPM_ENDPOINT_PCT, "{what}: {k} {} vs {}", c[k], w[wk]);
        }
        assert_eq!(c["sign"], w["sign"], "{what}: sign");
        let (p, wp) = (c["p"].as_f64().unwrap(), w["p"].as_f64().unwrap());
        if wp < P_SMALL {
            assert!((p - wp).abs() <= P_ABSOLUTE, "{what}: p {p} vs {wp}");
        } else {
            rel(
                &c["p"],
                &w["p"],
                SPM_P_RELATIVE,
                &format!("{what}: cluster p"),
            );
        }
    }
}

fn check_end_to_end(legs: &str, kin: &str, key: &str) {
    let e = &spm_expected()["end_to_end"][key];
    for (flag, label) in [(None, "pooled"), (Some("--welch"), "welch")] {
        let mut args = vec![
            "curves",
            "--legs",
            legs,
            "--kinematics",
            kin,
            "--format",
            "json",
        ];
        args.extend(flag);
        let j = crate::common::json_of(&args);
        assert_eq!(j["method"], "spm");
        assert_eq!(j["pointwise"], "uncorrected");
        for v in j["variables"].as_array().unwrap() {
            let name = v["variable"].as_str().unwrap();
            let spm = &v["spm"];
            assert_eq!(spm["design"], "two_sample");
            assert_eq!(spm["inference"], "rft");
            assert_eq!(spm["permutations"], Value::Null);
            assert_eq!(spm["alpha"], 0.05);
            assert_eq!(spm["two_tailed"], true);
            check_spm(
                spm,
                &e["variables"][name][label],
                &format!("{key} {label} {name}"),
            );
        }
    }
    let j = crate::common::json_of(&[
        "curves",
        "--legs",
        legs,
        "--kinematics",
        kin,
        "--format",
        "json",
        "--variables",
        "pelvic_retraction,hip_internal_rotation",
        "--regress-on",
        "ankle_plantarflexion@stance",
    ]);
    let regs = j["regressions"].as_array().unwrap();
    let want = e["regressions"].as_array().unwrap();
    assert_eq!(regs.len(), want.len());
    for w in want {
        let r = regs
            .iter()
            .find(|r| r["group"] == w["group"] && r["variable"] == w["variable"])
            .unwrap_or_else(|| panic!("no regression {} {}", w["group"], w["variable"]));
        assert_eq!(r["x"], "ankle_plantarflexion@stance");
        assert_eq!(r["n"], w["n"]);
        assert_eq!(r["spm"]["design"], "regression");
        check_spm(
            &r["spm"],
            w,
            &format!("{key} regression {} {}", w["group"], w["variable"]),
        );
    }
}

#[test]
fn spm_equals_spm1d_on_the_fixture() {
    check_end_to_end(LEGS, KIN, "fixture");
}

#[test]
fn spm_equals_spm1d_on_the_shipped_sample() {
    check_end_to_end(SAMPLE_LEGS, SAMPLE_KIN, "sample");
    // The example: the uncorrected test marks two hip-internal-rotation
    // stretches that random field theory does not support.
    let j = crate::common::json_of(&[
        "curves",
        "--legs",
        SAMPLE_LEGS,
        "--kinematics",
        SAMPLE_KIN,
        "--format",
        "json",
        "--variables",
        "hip_internal_rotation",
    ]);
    let v = &j["variables"][0];
    let stretches: Vec<(f64, f64)> = v["stretches"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["start_pct"].as_f64().unwrap(),
                s["end_pct"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(stretches, [(21.0, 29.0), (46.0, 57.0)]);
    assert!(v["spm"]["clusters"].as_array().unwrap().is_empty());
}

#[test]
fn spm_clusters_lie_inside_the_uncorrected_stretches() {
    // t* of RFT is above the pointwise critical t, so every sample inside an SPM
    // cluster is also significant uncorrected (Student: the same t).
    let j = run_json("curves", &[]);
    for v in j["variables"].as_array().unwrap() {
        let t_star = v["spm"]["threshold"].as_f64().unwrap();
        for s in v["samples"].as_array().unwrap() {
            let t = s["t"].as_f64().unwrap();
            if t.abs() >= t_star {
                assert_eq!(
                    s["significant"], true,
                    "{} at {} %",
                    v["variable"], s["pct"]
                );
            }
        }
        for c in v["spm"]["clusters"].as_array().unwrap() {
            let (a, b) = (
                c["start_pct"].as_f64().unwrap(),
                c["end_pct"].as_f64().unwrap(),
            );
            assert!((0.0..=100.0).contains(&a) && a <= b && b <= 100.0);
        }
    }
}

#[test]
fn permutation_inference_is_seeded_and_stated() {
    let args = [
        "--method",
        "spm-perm",
        "--variables",
        "knee_flexion",
        "--permutations",
        "2000",
    ];
    let a = run_json("curves", &args);
    let b = run_json("curves", &args);
    let spm = &a["variables"][0]["spm"];
    assert_eq!(a["method"], "spm-perm");
    assert_eq!(spm["inference"], "permutation");
    // C(35, 18) relabellings: far above 10,000, so a seeded Monte-Carlo sample.
    assert_eq!(spm["permutations"], 2000);
    assert_eq!(spm["exhaustive"], false);
    assert_eq!(spm["seed"], 20_080_301);
    assert_eq!(a, b, "same seed, same output");
    let mut other = args.to_vec();
    other.extend(["--seed", "7"]);
    let c = run_json("curves", &other);
    assert_eq!(c["variables"][0]["spm"]["seed"], 7);
    assert_ne!(c["variables"][0]["spm"]["threshold"], spm["threshold"]);
    // The t field is the same SPM{t} whatever the inference.
    let rft = run_json("curves", &["--variables", "knee_flexion"]);
    assert_eq!(rft["variables"][0]["spm"]["t"], spm["t"]);
}

#[test]
fn one_tailed_and_pointwise() {
    let j = run_json(
        "curves",
        &[
            "--one-tailed",
            "--variables",
            "knee_flexion,ankle_plantarflexion",
        ],
    );
    assert_eq!(j["two_tailed"], false);
    let two = run_json(
        "curves",
        &["--variables", "knee_flexion,ankle_plantarflexion"],
    );
    for (v, w) in j["variables"]
        .as_array()
        .unwrap()
        .iter()
        .zip(two["variables"].as_array().unwrap())
    {
        assert_eq!(v["spm"]["two_tailed"], false);
        // One tail at α is below two tails at α/2 each.
        assert!(v["spm"]["threshold"].as_f64().unwrap() < w["spm"]["threshold"].as_f64().unwrap());
        for c in v["spm"]["clusters"].as_array().unwrap() {
            assert_eq!(c["sign"], 1, "one-tailed: a above b only");
        }
    }
    let p = run_json(
        "curves",
        &["--method", "pointwise", "--variables", "knee_flexion"],
    );
    assert_eq!(p["method"], "pointwise");
    assert_eq!(p["pointwise"], "uncorrected");
    assert_eq!(p["variables"][0]["spm"], Value::Null);
    assert!(!p["variables"][0]["stretches"]
        .as_array()
        .unwrap()
        .is_empty());
}

#[test]
fn spm_option_errors_name_the_flag() {
    for (args, code, needle) in [
        (
            vec!["--method", "bonferroni"],
            2,
            "unknown method `bonferroni`",
        ),
        (
            vec!["--regress-on", "ankle_plantarflexion"],
            1,
            "--regress-on ankle_plantarflexion: expected PARAMETER@WINDOW",
        ),
        (
            vec!["--regress-on", "ankle@stance"],
            1,
            "unknown parameter `ankle`",
        ),
        (
            vec!["--regress-on", "ankle_plantarflexion@swing"],
            1,
            "unknown window `swing`",
        ),
        (
            vec!["--method", "spm-perm", "--welch"],
            1,
            "--welch with --method spm-perm",
        ),
        (
            vec![
                "--method",
                "pointwise",
                "--regress-on",
                "ankle_plantarflexion@stance",
            ],
            1,
            "--regress-on needs --method spm",
        ),
        (
            vec!["--method", "spm-perm", "--permutations", "5"],
            1,
            "--permutations",
        ),
    ] {
        let out = gaitkit()
            .args(["curves", "--legs", LEGS, "--kinematics", KIN])
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(code), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn spm_tables_label_the_methods() {
    let out = gaitkit()
        .args([
            "curves",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            "--variables",
            "knee_flexion",
            "--wide",
            "--regress-on",
            "ankle_plantarflexion@stance",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for h in [
        "SPM{t} clusters (hemiplegia − diplegia, random field theory, alpha 0.05, two-tailed",
        "SPM{t} of each curve regressed on ankle_plantarflexion@stance",
        "Uncorrected stretches where p < 0.05",
        "p (uncorrected)",
        "cluster start (% of cycle)",
        "t*",
    ] {
        assert!(text.contains(h), "missing {h}:\n{text}");
    }
}

// ------------------------------------------------------------- paired designs
//
// Expected values: `tests/reference/spm_designs_expected.json`, written by
// `tests/reference/spm_designs_reference.py`: the shipped paired cohort
// (data/sample-paired with data/studies/orthosis-paired.toml: barefoot − afo within
// each involved leg) and the shipped sample's left–right pairs
// (tests/data/spm_designs/sample-left-right.toml: involved − other leg), the pairs
// formed and the curves rebuilt from the CSVs in Python, then spm1d 0.4.55
// `ttest_paired(A, B).inference(0.05, two_tailed=True, interp=True)`. Tolerances as
// above (gaitstats::stats::prec). Where spm1d refuses (zero variance: the synthetic
// AFO leaves hip flexion and foot progression unchanged), gaitkit reports the SPM{t}
// as not computable with the reason.

fn spm_designs_expected() -> Value {
    let path = crate::common::root().join("tests/reference/spm_designs_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn leg_key(v: &Value) -> String {
    format!(
        "{}|{}|{}|{}",
        v["patient_id"].as_str().unwrap(),
        v["side"].as_str().unwrap(),
        v["visit_date"].as_str().unwrap(),
        v["condition"].as_str().unwrap_or("")
    )
}

fn check_designs(study: &str, key: &str, design: &str) {
    let want = spm_designs_expected()[key].as_array().unwrap().clone();
    let j = crate::common::json_of(&["curves", "--study", study, "--format", "json"]);
    let designs = j["designs"].as_array().expect("a `designs` array");
    assert_eq!(
        designs.len(),
        want.len(),
        "{key}: one block per group × variable"
    );
    for w in &want {
        let what = format!("{key} {} {}", w["group"], w["variable"]);
        let d = designs
            .iter()
            .find(|d| d["group"] == w["group"] && d["variable"] == w["variable"])
            .unwrap_or_else(|| panic!("{what}: missing"));
        assert_eq!(d["design"], design, "{what}");
        assert_eq!(d["a"], w["a"], "{what}");
        assert_eq!(d["b"], w["b"], "{what}");
        assert_eq!(d["n_pairs"], w["n_pairs"], "{what}");
        assert_eq!(d["spm"]["design"], "paired", "{what}");
        assert_eq!(d["spm"]["inference"], "rft", "{what}");
        // The same legs are unmatched, each with its reason.
        let got: std::collections::BTreeMap<String, String> = d["unmatched"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| (leg_key(u), u["reason"].as_str().unwrap().to_owned()))
            .collect();
        let exp: std::collections::BTreeMap<String, String> = w["unmatched"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| (leg_key(u), u["reason"].as_str().unwrap().to_owned()))
            .collect();
        assert_eq!(
            got.keys().collect::<Vec<_>>(),
            exp.keys().collect::<Vec<_>>(),
            "{what}: unmatched legs"
        );
        for (k, reason) in &exp {
            assert!(
                got[k].contains(reason.as_str()),
                "{what}: {k}: {} lacks {reason}",
                got[k]
            );
        }
        if w.get("error").is_some() {
            assert!(
                d["spm"]["t"].is_null(),
                "{what}: spm1d refuses ({})",
                w["error"]
            );
            let reason = d["spm"]["reason"].as_str().unwrap();
            assert!(reason.contains("variance"), "{what}: {reason}");
            // Said in words, with what to do.
            assert_eq!(d["spm"]["warning"]["kind"], "zero_variance", "{what}");
            assert!(d["spm"]["warning"]["what_to_do"].is_string(), "{what}");
        } else if w["fwhm"].as_f64().unwrap() > 1e6 {
            // Degenerate smoothness: the numbers stay spm1d's (below), and the
            // record says they cannot be trusted (docs/statistics.md's criterion:
            // FWHM above ten times the field's length).
            assert_eq!(
                d["spm"]["warning"]["kind"], "degenerate_smoothness",
                "{what}"
            );
            // The synthetic AFO shifts some curves by a constant per leg: the pairs'
            // residuals are then constant over the cycle, their gradients float
            // rounding, and the FWHM (both spm1d's and ours, ~1e12 samples) is that
            // rounding — meaningless beyond "far smoother than the 100-sample field",
            // where the resels, t* and clusters no longer depend on it. Both must say
            // so; every other number is compared as usual.
            let fwhm = d["spm"]["fwhm"].as_f64().unwrap();
            assert!(fwhm > 1e6, "{what}: FWHM {fwhm} vs spm1d {}", w["fwhm"]);
            let mut w = w.clone();
            w["fwhm"] = d["spm"]["fwhm"].clone();
            check_spm(&d["spm"], &w, &what);
        } else {
            assert!(
                d["spm"]["warning"].is_null(),
                "{what}: {}",
                d["spm"]["warning"]
            );
            check_spm(&d["spm"], w, &what);
        }
    }
}

#[test]
fn spm_paired_designs_equal_spm1d_on_the_paired_cohort() {
    check_designs(
        "data/studies/orthosis-paired.toml",
        "paired_condition",
        "paired",
    );
    let j = crate::common::json_of(&[
        "curves",
        "--study",
        "data/studies/orthosis-paired.toml",
        "--format",
        "json",
    ]);
    let d = &j["designs"][0];
    assert_eq!(d["by"], "condition");
    assert_eq!(d["condition_a"], "barefoot");
    assert_eq!(d["condition_b"], "afo");
    assert_eq!(d["unit"], "deg");
}

#[test]
fn spm_left_right_equals_spm1d_on_the_shipped_sample() {
    check_designs(
        "tests/data/spm_designs/sample-left-right.toml",
        "left_right",
        "left_right",
    );
}

#[test]
fn spm_designs_in_the_tables() {
    let stdout = stdout_of(gaitkit().args([
        "curves",
        "--study",
        "tests/data/spm_designs/sample-left-right.toml",
        "--format",
        "markdown",
    ]));
    let text = String::from_utf8(stdout).unwrap();
    for want in [
        "SPM{t} of the study's paired designs over the gait cycle",
        "left–right, hemiplegia: involved − other / pelvic_retraction (59)",
        "left–right, diplegia: involved − other / hip_flexion (2; 96 unmatched)",
        "Legs without their pair in the paired designs",
        "both legs are involved: no uninvolved leg to pair with",
    ] {
        assert!(text.contains(want), "missing `{want}`");
    }
    // Without paired designs the JSON has no `designs` key.
    let j = run_json("curves", &[]);
    assert!(j.get("designs").is_none());
}

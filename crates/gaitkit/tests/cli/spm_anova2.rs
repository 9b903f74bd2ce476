//! `curves --study` with the two-way designs on the shipped samples against spm1d
//! 0.4.55: `factors = ["group", "condition"]` (condition repeated, spm1d's
//! `anova2onerm`; tests/data/spm_anova/sample-paired-anova2onerm.toml),
//! `["group", "side"]` (both between legs, `anova2`; sample-anova2.toml on
//! data/sample, balance = "first") and `["condition", "side"]` (both repeated
//! within the patient, `anova2rm`; sample-paired-anova2rm.toml).
//!
//! Expected values: the `sample` section of `tests/reference/spm_anova2_expected.json`,
//! written by `tests/reference/spm_anova2_reference.py`: the legs' curves rebuilt from
//! the CSVs in Python (each trial resampled onto 0–100 %, a leg's curve the mean of
//! its trials; paper signs), the study's legs chosen there independently (diagnosis
//! and involved columns, the first n legs of each cell for balance = "first",
//! the diplegic children with both legs in both conditions), then spm1d's
//! `anova2onerm(Y, A, B, SUBJ)`, `anova2(Y, A, B)` or `anova2rm(Y, A, B, SUBJ)`,
//! `.inference(0.05)`. Tolerances: F 1e-9 relative; FWHM 1e-8; F* and cluster p 1e-6
//! relative (p below 1e-10: 1e-12 absolute); cluster ends 1e-6 % of the cycle.
//! Permutations: spm1d's `nonparam` twins with 1,000 of numpy's draws against the
//! CLI's 10,000 seeded ones, F* within 12 % (Monte-Carlo error; see
//! crates/gaitstats/tests/spm_anova2_reference.rs for the exact replay of spm1d's
//! orderings on the same data).

use crate::common::field_matches;
use serde_json::Value;

/// Study, design, factors, effects.
const STUDIES: [(&str, &str, [&str; 2], [&str; 3]); 3] = [
    (
        "tests/data/spm_anova/sample-paired-anova2onerm.toml",
        "anova2onerm",
        ["group", "condition"],
        ["group", "condition", "group×condition"],
    ),
    (
        "tests/data/spm_anova/sample-anova2.toml",
        "anova2",
        ["group", "side"],
        ["group", "side", "group×side"],
    ),
    (
        "tests/data/spm_anova/sample-paired-anova2rm.toml",
        "anova2rm",
        ["condition", "side"],
        ["condition", "side", "condition×side"],
    ),
];

fn expected() -> Value {
    let path = crate::common::root().join("tests/reference/spm_anova2_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The study's entry of `design`, `effect` and `var`.
fn entry<'a>(designs: &'a [Value], design: &str, effect: &str, var: &str) -> &'a Value {
    designs
        .iter()
        .find(|d| d["design"] == design && d["effect"] == effect && d["variables"][0] == var)
        .unwrap_or_else(|| panic!("{design} {effect} {var}: missing"))
}

#[test]
fn two_way_designs_on_the_shipped_samples_equal_spm1d() {
    let all = expected();
    for (study, design, factors, effects) in STUDIES {
        let j = crate::common::curves_json(study, &[]);
        let designs = j["designs"].as_array().expect("a `designs` array");
        let want: Vec<&Value> = all["sample"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|w| w["study"] == study)
            .collect();
        assert_eq!(want.len(), 2, "{study}: two variables");
        let mut worst = 0.0_f64;
        for w in want {
            let var = w["variable"].as_str().unwrap();
            for (k, effect) in effects.iter().enumerate() {
                let what = format!("{design} {var} {effect}");
                let d = entry(designs, design, effect, var);
                assert_eq!(d["factors"], serde_json::json!(factors));
                assert_eq!(d["n"], w["n"], "{what}: legs");
                assert!(d.get("post_hoc").is_none(), "{what}: no post-hoc");
                let (spm, e) = (&d["spm"], &w["rft"][k]);
                assert_eq!(spm["stat"], "F");
                assert_eq!(spm["inference"], "rft");
                worst = worst.max(field_matches(&what, spm, e));
            }
        }
        println!("{study}: largest relative difference to spm1d {worst:e}");
    }
}

#[test]
fn the_side_designs_list_the_legs_they_leave_out() {
    // data/sample's involved legs: hemiplegia 30 L, 29 R; diplegia 50 L, 48 R
    // (counted from data/sample/legs.csv): balance = "first" keeps 29 per cell and
    // lists the other 1 + 0 + 21 + 19 = 41 legs.
    let j = crate::common::curves_json("tests/data/spm_anova/sample-anova2.toml", &[]);
    let d = entry(
        j["designs"].as_array().unwrap(),
        "anova2",
        "group",
        "knee_flexion",
    );
    assert_eq!(d["n"], 116);
    let out = d["left_out"].as_array().unwrap();
    assert_eq!(out.len(), 41, "{out:?}");
    assert!(out.iter().all(|l| l["reason"]
        .as_str()
        .unwrap()
        .contains("beyond the first 29 legs of its cell")));
    // data/sample-paired: one diplegic child has only the left leg involved; its two
    // curves (barefoot, AFO) are listed, the 11 complete children enter.
    let j = crate::common::curves_json("tests/data/spm_anova/sample-paired-anova2rm.toml", &[]);
    let d = entry(
        j["designs"].as_array().unwrap(),
        "anova2rm",
        "side",
        "knee_flexion",
    );
    assert_eq!(d["n"], 11);
    assert_eq!(d["conditions"], serde_json::json!(["barefoot", "afo"]));
    let out = d["left_out"].as_array().unwrap();
    assert_eq!(out.len(), 2, "{out:?}");
    for l in out {
        assert_eq!(l["side"], "L");
        assert!(
            l["reason"]
                .as_str()
                .unwrap()
                .contains("no R leg of the patient"),
            "{l}"
        );
    }
}

#[test]
fn unequal_cells_without_balance_name_each_cell() {
    let text = std::fs::read_to_string(
        crate::common::root().join("tests/data/spm_anova/sample-anova2.toml"),
    )
    .unwrap()
    .replace("balance = \"first\"\n", "")
    .replace(
        "../../../data",
        &crate::common::root().join("data").display().to_string(),
    );
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("unbalanced.toml");
    std::fs::write(&study, text).unwrap();
    let j = crate::common::curves_json(study.to_str().unwrap(), &[]);
    let two_way: Vec<&Value> = j["designs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["design"] == "anova2")
        .collect();
    assert_eq!(two_way.len(), 6);
    for d in two_way {
        assert!(d["spm"]["z"].is_null(), "{d}");
        let reason = d["spm"]["reason"].as_str().unwrap();
        assert!(
            reason.contains("hemiplegia L: 30, hemiplegia R: 29, diplegia L: 50, diplegia R: 48")
                && reason.contains("balance = \"first\""),
            "{reason}"
        );
    }
}

#[test]
fn two_way_permutations_from_the_study_agree_with_spm1d_nonparam() {
    let all = expected();
    for (study, design, _, effects) in STUDIES {
        let j =
            crate::common::curves_json(study, &["--method", "spm-perm", "--permutations", "10000"]);
        let designs = j["designs"].as_array().unwrap();
        let two_way: Vec<&Value> = designs.iter().filter(|d| d["design"] == design).collect();
        assert_eq!(two_way.len(), 6, "{study}: three effects × two variables");
        for d in &two_way {
            assert_eq!(d["spm"]["inference"], "permutation", "{d}");
            assert_eq!(d["spm"]["permutations"], 10000);
            assert!(d["spm"]["threshold"].as_f64().unwrap() > 0.0);
        }
        // spm1d's nonparam twin of the same data (1,000 numpy draws): F* within the
        // Monte-Carlo error of the two samples of orderings.
        for w in all["sample"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|w| w["study"] == study)
        {
            let Some(perm) = w.get("perm") else { continue };
            let var = w["variable"].as_str().unwrap();
            for (k, effect) in effects.iter().enumerate() {
                let got = entry(designs, design, effect, var)["spm"]["threshold"]
                    .as_f64()
                    .unwrap();
                let want = perm["effects"][k]["zstar"].as_f64().unwrap();
                let r = (got - want).abs() / want;
                assert!(r < 0.12, "{study} {var} {effect}: F* {got} vs spm1d {want}");
                println!("{study} {var} {effect}: F* {got:.4} vs spm1d {want:.4} ({r:.3})");
            }
        }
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

#[test]
fn the_side_designs_keys_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let head = "name = \"x\"\nconditions = [\"barefoot\", \"afo\"]\n[[groups]]\nname = \"a\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"b\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"anova\"\n";
    for (body, want) in [
        (
            "factors = [\"side\", \"group\"]\n",
            "write [\"group\", \"side\"]",
        ),
        (
            "factors = [\"side\", \"condition\"]\n",
            "write [\"condition\", \"side\"]",
        ),
        (
            "factors = [\"group\", \"side\"]\nbalance = \"random\"\n",
            "balance = `random`: expected \"first\"",
        ),
        (
            "factors = [\"condition\", \"side\"]\nbalance = \"first\"\n",
            "`balance` belongs to factors = [\"group\", \"side\"]",
        ),
        (
            "factors = [\"group\", \"side\"]\ncovariates = [\"age_years\"]\n",
            "not a two-way design",
        ),
        (
            "factors = [\"group\", \"condition\"]\ncovariates = [\"age_years\"]\n",
            "not a two-way design",
        ),
        (
            "factors = [\"group\", \"side\"]\ngroups = [\"a\"]\n",
            "two or more groups, got 1",
        ),
        (
            "factors = [\"side\"]\n",
            "[\"condition\", \"side\"] (conditions × both legs",
        ),
    ] {
        let study = dir.path().join("bad.toml");
        std::fs::write(&study, format!("{head}{body}")).unwrap();
        let err = crate::common::failure(crate::common::gaitkit().args([
            "curves",
            "--study",
            study.to_str().unwrap(),
        ]));
        assert!(
            err.contains("comparisons[1]") && err.contains(want),
            "{body}: {err}"
        );
    }
    let study = dir.path().join("bad.toml");
    let unpaired = head.replace(
        "design = \"anova\"\n",
        "design = \"unpaired\"\nparameters = [\"knee_flexion@stance\"]\nbalance = \"first\"\n",
    );
    std::fs::write(&study, unpaired).unwrap();
    let err = crate::common::failure(crate::common::gaitkit().args([
        "curves",
        "--study",
        study.to_str().unwrap(),
    ]));
    assert!(
        err.contains("`balance` belongs to design = \"anova\""),
        "{err}"
    );
}

#[test]
fn the_side_designs_refuse_unit_patient_with_the_reason() {
    // --unit patient averages a patient's legs, which the side factor compares: both
    // side designs give their three entries without a statistic, with the reason.
    for (study, design) in [
        ("tests/data/spm_anova/sample-anova2.toml", "anova2"),
        (
            "tests/data/spm_anova/sample-paired-anova2rm.toml",
            "anova2rm",
        ),
    ] {
        let j = crate::common::curves_json(study, &["--unit", "patient"]);
        let entries: Vec<&Value> = j["designs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d["design"] == design)
            .collect();
        assert_eq!(entries.len(), 6, "{design}: 3 effects × 2 variables");
        for d in entries {
            assert!(d["spm"]["z"].is_null(), "{design}: {d}");
            let reason = d["spm"]["reason"].as_str().unwrap();
            assert!(
                reason.contains("unit patient averages a patient's legs"),
                "{design}: {reason}"
            );
            assert_eq!(d["n"], 0, "{design}");
        }
    }
}

#[test]
fn an_empty_sample_lists_every_curve_it_takes_out_of_a_repeated_design() {
    // data/sample-paired with S0005's left ankle moment blanked barefoot (column 17,
    // every row of that leg and condition): the condition × side design leaves out
    // all four of the child's curves, the one-way repeated design the leg's two, each
    // listed with the reason.
    let dir = tempfile::tempdir().unwrap();
    let root = crate::common::root();
    let text = std::fs::read_to_string(root.join("data/sample-paired/kinematics.csv")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let mut cells: Vec<&str> = line.split(',').collect();
        if cells[0] == "S0005" && cells[1] == "L" && cells[3] == "barefoot" {
            cells[16] = "";
        }
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    let kin = dir.path().join("kinematics.csv");
    std::fs::write(&kin, out).unwrap();
    let study = dir.path().join("s.toml");
    std::fs::write(
        &study,
        format!(
            "name = \"x\"\nconditions = [\"barefoot\", \"afo\"]\n[data]\nlegs = \"{}\"\nkinematics = \"{}\"\n\
             [[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\ninvolved_only = true\n\
             [criteria]\npreset = \"none\"\n\
             [[comparisons]]\ndesign = \"anova\"\nfactors = [\"condition\", \"side\"]\nvariables = [\"ankle_moment\"]\n\
             [[comparisons]]\ndesign = \"anova\"\nfactors = [\"condition\"]\nvariables = [\"ankle_moment\"]\n",
            root.join("data/sample-paired/legs.csv").display(),
            kin.display()
        ),
    )
    .unwrap();
    let j = crate::common::curves_json(study.to_str().unwrap(), &[]);
    for (design, want) in [
        (
            "anova2rm",
            vec![
                ("L", "barefoot"),
                ("R", "barefoot"),
                ("L", "afo"),
                ("R", "afo"),
            ],
        ),
        ("anova1rm", vec![("L", "barefoot"), ("L", "afo")]),
    ] {
        let d = j["designs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["design"] == design)
            .unwrap();
        let got: Vec<(&str, &str)> = d["left_out"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|l| l["patient_id"] == "S0005")
            .map(|l| {
                let reason = l["reason"].as_str().unwrap();
                assert!(
                    reason.contains("no ankle_moment value at 0 % of the cycle"),
                    "{design}: {reason}"
                );
                (
                    l["side"].as_str().unwrap(),
                    l["condition"].as_str().unwrap(),
                )
            })
            .collect();
        assert_eq!(got, want, "{design}");
    }
}

//! `curves --study` with `covariates` (ANCOVA over the cycle) and the residuals'
//! normality, end to end on the shipped sample and on the C3D-derived legs of
//! tests/data/leg_params (walking speed from their spatiotemporal table).
//!
//! Expected values: the `cli` section of `tests/reference/spm_ancova_expected.json`,
//! written by `tests/reference/spm_ancova_reference.py`: the legs' curves rebuilt from
//! the CSVs in Python (each trial resampled onto 0–100 %, a leg's curve the mean of
//! its trials; paper signs), statsmodels' OLS F of the groups adjusted for the
//! covariate at every sample, spm1d 0.4.55's rft1d for the FWHM and `SPM_F.inference`,
//! and `spm1d.stats.normality.k2.residuals` of the OLS residuals. Tolerances: F and K²
//! 1e-9 relative; FWHM 1e-8; thresholds and cluster p 1e-6 relative (p below 1e-10:
//! 1e-12 absolute); cluster ends 1e-6 % of the cycle.

use crate::common::field_matches;
use serde_json::Value;

fn expected() -> Value {
    let path = crate::common::root().join("tests/reference/spm_ancova_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn check(study: &str) {
    let all = expected();
    let want: Vec<&Value> = all["cli"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["study"] == study)
        .collect();
    assert!(!want.is_empty());
    let j = crate::common::curves_json(study, &["--normality"]);
    let designs = j["designs"].as_array().expect("a `designs` array");
    for w in want {
        let var = w["variable"].as_str().unwrap();
        let d = designs
            .iter()
            .find(|d| {
                d["design"] == "anova1"
                    && d["variables"][0] == var
                    && !d["covariates"].as_array().unwrap().is_empty()
            })
            .unwrap_or_else(|| panic!("{study} {var}: no ANCOVA entry"));
        assert_eq!(d["n"], w["n"], "{var}: legs");
        assert_eq!(d["spm"]["stat"], "F");
        let worst = field_matches(&format!("{study} {var}"), &d["spm"], &w["expected"]);
        println!(
            "{study} {var}: within {worst:.1e} of statsmodels (F) and rft1d (FWHM, threshold, p)"
        );
        let n = &d["normality"];
        assert_eq!(n["stat"], "X2");
        match w.get("normality") {
            Some(e) => {
                let worst = field_matches(&format!("{study} {var} normality"), n, e);
                println!("{study} {var}: K² within {worst:.1e} of spm1d");
            }
            // Fewer than 8 legs: spm1d refuses, and so does gaitkit, saying why.
            None => assert!(n["reason"].as_str().unwrap().contains("at least 8"), "{n}"),
        }
    }
}

#[test]
fn ancova_on_the_sample_adjusted_for_age() {
    check("tests/data/spm_ancova/sample-ancova-age.toml");
}

#[test]
fn ancova_on_c3d_legs_adjusted_for_walking_speed() {
    check("tests/data/leg_params/ancova.toml");
}

#[test]
fn a_covariate_fixed_per_leg_is_left_out_and_the_result_is_anova1rm() {
    // data/studies/ancova-conditions.toml asks age as a covariate of barefoot against
    // AFO within legs; the same study without it must give the same entries but for
    // the covariate's note.
    let root = crate::common::root();
    let text = std::fs::read_to_string(root.join("data/studies/ancova-conditions.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain.toml");
    let data = root.join("data/sample-paired");
    std::fs::write(
        &plain,
        text.replace("covariates = [\"age_years\"]\n", "")
            .replace("../sample-paired", &data.to_string_lossy()),
    )
    .unwrap();
    let with = crate::common::curves_json("data/studies/ancova-conditions.toml", &[]);
    let without = crate::common::curves_json(plain.to_str().unwrap(), &[]);
    let (a, b) = (
        with["designs"].as_array().unwrap(),
        without["designs"].as_array().unwrap(),
    );
    assert_eq!(a.len(), 2);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        let mut x = x.clone();
        let note = x["spm"]
            .as_object_mut()
            .unwrap()
            .remove("note")
            .expect("the note");
        assert!(
            note.as_str().unwrap().contains("age_years left out"),
            "{note}"
        );
        assert_eq!(x["design"], "anova1rm");
        assert_eq!(&x, y, "bit-identical to the plain anova1rm entry");
    }
}

#[test]
fn covariates_and_normality_errors_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("s.toml");
    let legs = crate::common::root().join("data/sample/legs.csv");
    let kin = crate::common::root().join("data/sample/kinematics.csv");
    let write = |extra: &str| {
        std::fs::write(
            &study,
            format!(
                "name = \"s\"\n[data]\nlegs = {legs:?}\nkinematics = {kin:?}\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n{extra}"
            ),
        )
        .unwrap();
    };
    write("[[comparisons]]\ndesign = \"anova\"\nfactors = [\"group\"]\ncovariates = [\"speed\"]\n");
    let e = crate::common::failure(crate::common::gaitkit().args([
        "curves",
        "--study",
        study.to_str().unwrap(),
    ]));
    assert!(
        e.contains("unknown covariate `speed`") && e.contains("walking_speed"),
        "{e}"
    );
    write("[[comparisons]]\ndesign = \"unpaired\"\ncovariates = [\"age_years\"]\nparameters = [\"knee_flexion@stance\"]\n");
    let e = crate::common::failure(crate::common::gaitkit().args([
        "curves",
        "--study",
        study.to_str().unwrap(),
    ]));
    assert!(
        e.contains("`covariates` belong to design = \"anova\""),
        "{e}"
    );
    // Walking speed without a spatiotemporal table: the entry says what is missing.
    write("[[comparisons]]\ndesign = \"anova\"\nfactors = [\"group\"]\ncovariates = [\"walking_speed\"]\nvariables = [\"knee_flexion\"]\n");
    let j = crate::common::curves_json(study.to_str().unwrap(), &[]);
    let reason = j["designs"][0]["spm"]["reason"].as_str().unwrap();
    assert!(reason.contains("needs a spatiotemporal table"), "{reason}");
    // Permutations with a covariate: refused with the reason, not run silently by RFT.
    write("[[comparisons]]\ndesign = \"anova\"\nfactors = [\"group\"]\ncovariates = [\"age_years\"]\nvariables = [\"knee_flexion\"]\n");
    let j = crate::common::curves_json(study.to_str().unwrap(), &["--method", "spm-perm"]);
    let reason = j["designs"][0]["spm"]["reason"].as_str().unwrap();
    assert!(reason.contains("random field theory only"), "{reason}");
}

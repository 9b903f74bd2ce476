//! `curves --study` with `design = "hotelling"` and `ci = true` on the shipped samples
//! against spm1d 0.4.55.
//!
//! Expected values: `tests/reference/spm_hotelling_designs_expected.json`, written by
//! `tests/reference/spm_hotelling_designs_reference.py`: the legs' curves rebuilt from
//! the CSVs in Python (the paired designs' script's loader: each trial resampled onto
//! 0–100 %, a leg's curve the mean of its trials; paper signs), then spm1d 0.4.55
//! `hotellings2` / `hotellings` on data/sample (hip internal rotation and pelvic
//! retraction together; tests/data/spm_hotelling/sample-hotelling.toml),
//! `hotellings_paired` on data/sample-paired's involved legs barefoot − afo
//! (tests/data/spm_hotelling/sample-paired-hotelling.toml), `.inference(0.05)`; and
//! `ci_twosample` / `ci_pairedsample(…, 0.05, datum="difference")` per curve variable.
//! Tolerances: T² 1e-9 relative; FWHM 1e-8; T²*, t* and cluster p 1e-6 relative
//! (p below 1e-10: 1e-12 absolute); cluster ends 1e-6 % of the cycle; band limits
//! 1e-6 of the variable's unit (they carry t*'s 1e-6 relative tolerance). Where the
//! residuals are constant along the cycle (the synthetic AFO's paired differences)
//! the FWHM is rounding noise on both sides: only its degeneracy is compared.

use crate::common::{num as f, rel};
use serde_json::Value;

fn expected() -> Value {
    let path = crate::common::root().join("tests/reference/spm_hotelling_designs_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A `designs` entry's T² field against spm1d's.
fn check_field(d: &Value, w: &Value, what: &str) {
    let spm = &d["spm"];
    assert_eq!(spm["stat"], "T2", "{what}");
    assert_eq!(spm["inference"], "rft", "{what}");
    assert_eq!(d["n"], w["n"], "{what}: legs");
    assert_eq!(d["variables"], w["variables"], "{what}: variables");
    let z = spm["z"].as_array().unwrap();
    assert_eq!(z.len(), 101, "{what}");
    for (i, (a, e)) in z.iter().zip(w["z"].as_array().unwrap()).enumerate() {
        rel(&format!("{what}: T² at {i} %"), f(a), f(e), 1e-9);
    }
    assert_eq!(spm["df"], w["df"], "{what}: df");
    if spm["warning"]["kind"] == "degenerate_smoothness" {
        // Residuals constant along the cycle: both FWHM are rounding noise over a
        // vanishing gradient (~1e15 samples), equal only in being degenerate.
        assert!(
            f(&spm["fwhm"]) > 1e10 && f(&w["fwhm"]) > 1e10,
            "{what}: FWHM"
        );
    } else {
        rel(
            &format!("{what}: FWHM"),
            f(&spm["fwhm"]),
            f(&w["fwhm"]),
            1e-8,
        );
    }
    rel(
        &format!("{what}: T²*"),
        f(&spm["threshold"]),
        f(&w["threshold"]),
        1e-6,
    );
    let (got, want) = (
        spm["clusters"].as_array().unwrap(),
        w["clusters"].as_array().unwrap(),
    );
    assert_eq!(got.len(), want.len(), "{what}: clusters");
    for (c, e) in got.iter().zip(want) {
        assert!((f(&c["start_pct"]) - f(&e["start"])).abs() < 1e-6, "{what}");
        assert!((f(&c["end_pct"]) - f(&e["end"])).abs() < 1e-6, "{what}");
        let (p, pe) = (f(&c["p"]), f(&e["p"]));
        if pe < 1e-10 {
            assert!((p - pe).abs() < 1e-12, "{what}: p {p} vs {pe}");
        } else {
            rel(&format!("{what}: cluster p"), p, pe, 1e-6);
        }
    }
}

/// A `ci` object against spm1d's band.
fn check_band(ci: &Value, w: &Value, kind: &str, what: &str) {
    assert_eq!(ci["kind"], kind, "{what}");
    assert_eq!(ci["alpha"], 0.05, "{what}");
    rel(
        &format!("{what}: t*"),
        f(&ci["threshold"]),
        f(&w["threshold"]),
        1e-6,
    );
    for key in ["mean_difference", "lower", "upper"] {
        let (a, e) = (ci[key].as_array().unwrap(), w[key].as_array().unwrap());
        assert_eq!(a.len(), 101, "{what}");
        for (i, (x, y)) in a.iter().zip(e).enumerate() {
            assert!(
                (f(x) - f(y)).abs() < 1e-6,
                "{what}: {key} at {i} %: {x} vs spm1d {y}"
            );
        }
    }
    assert_eq!(ci["h0reject"], w["h0reject"], "{what}: h0reject");
}

#[test]
fn hotelling_designs_two_and_one_sample_equal_spm1d() {
    let study = "tests/data/spm_hotelling/sample-hotelling.toml";
    let want = &expected()["sample"];
    let j = crate::common::curves_json(study, &[]);
    let designs = j["designs"].as_array().expect("a `designs` array");
    assert_eq!(designs.len(), 2, "hotelling2 and hotelling1");
    for (name, groups) in [
        ("hotelling2", vec!["hemiplegia", "diplegia"]),
        ("hotelling1", vec!["hemiplegia"]),
    ] {
        let d = designs
            .iter()
            .find(|d| d["design"] == name)
            .unwrap_or_else(|| panic!("{name}: missing"));
        assert_eq!(d["groups"], serde_json::json!(groups), "{name}");
        assert_eq!(d["factors"], serde_json::json!([]), "{name}");
        check_field(d, &want[name], name);
    }
    // ci = true on the unpaired comparison: every variable carries its band.
    for v in j["variables"].as_array().unwrap() {
        let var = v["variable"].as_str().unwrap();
        check_band(
            &v["ci"],
            &want["ci_twosample"][var],
            "two_sample",
            &format!("ci_twosample {var}"),
        );
    }
}

#[test]
fn hotelling_designs_paired_equal_spm1d() {
    let study = "tests/data/spm_hotelling/sample-paired-hotelling.toml";
    let want = &expected()["paired"];
    let j = crate::common::curves_json(study, &[]);
    let designs = j["designs"].as_array().expect("a `designs` array");
    for g in ["hemiplegia", "diplegia"] {
        let d = designs
            .iter()
            .find(|d| d["design"] == "hotelling_paired" && d["groups"][0] == g)
            .unwrap_or_else(|| panic!("hotelling_paired {g}: missing"));
        assert_eq!(d["conditions"], serde_json::json!(["barefoot", "afo"]));
        check_field(d, &want[g], &format!("hotelling_paired {g}"));
        // The synthetic AFO shifts each leg by a constant: the residuals do not vary
        // along the cycle, and the record says RFT does not hold.
        assert_eq!(
            d["spm"]["warning"]["kind"], "degenerate_smoothness",
            "hotelling_paired {g}"
        );
        for p in designs
            .iter()
            .filter(|p| p["design"] == "paired" && p["group"] == g)
        {
            let var = p["variable"].as_str().unwrap();
            let w = &want[g]["ci_pairedsample"][var];
            let what = format!("ci_pairedsample {g} {var}");
            if w.get("error").is_some() {
                assert!(p["ci"]["lower"].is_null(), "{what}: spm1d refuses");
                assert!(p["ci"]["reason"].is_string(), "{what}");
            } else {
                check_band(&p["ci"], w, "paired_sample", &what);
            }
        }
    }
}

#[test]
fn hotelling_study_errors_name_the_entry() {
    let dir = tempfile::tempdir().unwrap();
    let root = crate::common::root();
    let write = |body: &str| {
        let p = dir.path().join("s.toml");
        std::fs::write(
            &p,
            format!(
                "name = \"x\"\n[data]\nlegs = \"{}\"\nkinematics = \"{}\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"hotelling\"\n{body}",
                root.join("data/sample/legs.csv").display(),
                root.join("data/sample/kinematics.csv").display()
            ),
        )
        .unwrap();
        p
    };
    for (body, needle) in [
        ("groups = [\"hemiplegia\"]\nvariables = [\"hip_internal_rotation\"]\n", "two or more variables"),
        ("groups = [\"hemiplegia\"]\n", "needs `variables`"),
        ("variables = [\"hip_internal_rotation\", \"hip_internal_rotation\"]\n", "twice"),
        ("groups = [\"hemiplegia\"]\nvariables = [\"hip_internal_rotation\", \"pelvic_retraction\"]\nci = true\n", "not parameters"),
        ("groups = [\"hemiplegia\"]\nvariables = [\"hip_internal_rotation\", \"pelvic_retraction\"]\na = \"x\"\n", "by = \"condition\""),
    ] {
        let p = write(body);
        let err = crate::common::failure(
            crate::common::gaitkit().args(["curves", "--study", p.to_str().unwrap()]),
        );
        assert!(err.contains("comparisons[1]"), "{body}: {err}");
        assert!(err.contains(needle), "{body}: {needle} not in {err}");
    }
}

//! gaitstats::stats::spm::{ci_onesample, ci_pairedsample, ci_twosample} against spm1d
//! 0.4.55's `spm1d.stats.ci_*`.
//!
//! Inputs and expected values: `tests/reference/spm_ci_expected.json`, written by
//! `tests/reference/spm_ci_reference.py` (versions recorded): spm1d's example data
//! sets (`spm1d.data.uv1d`) and the shipped samples. Every expected number is spm1d's:
//! `zstar`, `df`, `fwhm`, `resels`, `hstar`, the band (`ci` or `ciA`, `ciB`, with
//! `mean`/`meanA`/`meanB`) and `h0reject`.
//!
//! Tolerances: t* and h* 1e-6 relative (`SPM_THRESHOLD_RELATIVE`: spm1d's Nelder–Mead
//! threshold against gaitkit's bisection), FWHM 1e-8 relative, band limits 1e-6 of the
//! band's half-width plus 1e-9 of the centre (absolute, curves in deg).

use std::path::PathBuf;

use gaitstats::stats::prec::{SPM_FWHM_RELATIVE, SPM_THRESHOLD_RELATIVE};
use gaitstats::stats::spm::{ci_onesample, ci_pairedsample, ci_twosample, Band, CiDatum, SpmCi};
use gaitstats::stats::{Alpha, Curves};
use serde_json::Value;

fn expected() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/spm_ci_expected.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn curves(v: &Value) -> Curves {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(floats).collect();
    let q = rows[0].len();
    Curves::new(rows, q).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs()
    }
}

fn check_band(name: &str, got: &Band, want: &Value, hstar: &[f64], worst: &mut f64) {
    for (key, g) in [
        ("centre", &got.centre),
        ("lower", &got.lower),
        ("upper", &got.upper),
    ] {
        let w = floats(&want[key]);
        assert_eq!(g.len(), w.len(), "{name}: {key}");
        for (i, (a, b)) in g.iter().zip(&w).enumerate() {
            let tol = 1e-6 * hstar[i] + 1e-9 * b.abs().max(1.0);
            assert!((a - b).abs() < tol, "{name}: {key}[{i}] {a} vs {b}");
            *worst = worst.max((a - b).abs() / hstar[i]);
        }
    }
}

fn ci_of(case: &Value) -> SpmCi {
    let i = &case["inputs"];
    let alpha = Alpha::new(case["alpha"].as_f64().unwrap()).unwrap();
    let datum = match case["datum"].as_str().unwrap() {
        "difference" => CiDatum::Difference,
        "mean_a" => CiDatum::MeanA,
        "tail_b" => CiDatum::TailB,
        d => panic!("datum {d}"),
    };
    let r = match case["kind"].as_str().unwrap() {
        "one_sample" => {
            let mu = i.get("mu").map(floats);
            ci_onesample(&curves(&i["y"]), alpha, mu.as_deref())
        }
        "paired_sample" => ci_pairedsample(&curves(&i["a"]), &curves(&i["b"]), alpha, datum),
        "two_sample" => ci_twosample(&curves(&i["a"]), &curves(&i["b"]), alpha, datum),
        k => panic!("kind {k}"),
    };
    r.unwrap_or_else(|e| panic!("{}: {e}", case["name"]))
}

#[test]
fn confidence_bands_equal_spm1d() {
    let all = expected();
    let mut worst_t: f64 = 0.0;
    let mut worst_band: f64 = 0.0;
    for case in all["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let ci = ci_of(case);
        let rt = rel(ci.threshold, case["threshold"].as_f64().unwrap());
        assert!(rt < SPM_THRESHOLD_RELATIVE, "{name}: t* {rt:.2e}");
        worst_t = worst_t.max(rt);
        assert_eq!(ci.df.to_vec(), floats(&case["df"]), "{name}: df");
        assert!(
            rel(ci.fwhm, case["fwhm"].as_f64().unwrap()) < SPM_FWHM_RELATIVE,
            "{name}: fwhm"
        );
        let hstar = floats(&case["hstar"]);
        for (a, b) in ci.hstar.iter().zip(&hstar) {
            assert!(
                rel(*a, *b) < SPM_THRESHOLD_RELATIVE,
                "{name}: h* {a} vs {b}"
            );
        }
        // spm1d reports h0reject also for a one-sample band without a reference (0).
        if let Some(r) = ci.h0reject {
            assert_eq!(r, case["h0reject"].as_bool().unwrap(), "{name}: h0reject");
        }
        check_band(name, &ci.ci, &case["ci"], &hstar, &mut worst_band);
        match (&ci.ci_b, case.get("ci_b")) {
            (Some(b), Some(w)) => check_band(name, b, w, &hstar, &mut worst_band),
            (None, None) => {}
            _ => panic!("{name}: ci_b"),
        }
    }
    println!("largest relative difference: t* {worst_t:.3e}; band limits {worst_band:.3e} of h*");
}

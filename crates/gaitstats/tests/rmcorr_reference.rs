//! The repeated-measures correlation against pingouin 0.7's `rm_corr`, and the
//! cluster-bootstrap interval of Spearman's rho against scipy + numpy on the same
//! draws; values generated once by `tests/reference/rmcorr_reference.py` on the
//! observations of `tests/reference/rmcorr_cases.csv` (the shipped samples'
//! plantarflexion and pelvic retraction over stance, and a synthetic case), stored in
//! `tests/reference/rmcorr_reference.json` and `bootstrap_reference.json`.
//! Tolerance 1e-9 (relative on r, df and the CI; absolute on p).

mod common;

use std::collections::BTreeMap;
use std::path::PathBuf;

use gaitstats::stats::cluster_bootstrap::{spearman_ci, spearman_ci_of_draws, ClusterBootstrap};
use gaitstats::stats::rmcorr::rmcorr;

/// Per case: x, y and the patient numbers (patients numbered by sorted id).
/// One case: x, y and each observation's patient.
type Case = (Vec<f64>, Vec<f64>, Vec<usize>);

fn cases() -> BTreeMap<String, Case> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference/rmcorr_cases.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows: BTreeMap<String, Vec<(String, f64, f64)>> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        rows.entry(f[0].to_owned()).or_default().push((
            f[1].to_owned(),
            f[2].parse().unwrap(),
            f[3].parse().unwrap(),
        ));
    }
    rows.into_iter()
        .map(|(name, r)| {
            let mut ids: Vec<&str> = r.iter().map(|x| x.0.as_str()).collect();
            ids.sort_unstable();
            ids.dedup();
            let patient = r
                .iter()
                .map(|x| ids.binary_search(&x.0.as_str()).unwrap())
                .collect();
            let x = r.iter().map(|x| x.1).collect();
            let y = r.iter().map(|x| x.2).collect();
            (name, (x, y, patient))
        })
        .collect()
}

#[test]
fn rmcorr_equals_pingouin() {
    let reference = common::load("rmcorr_reference.json");
    let mut worst = 0.0f64;
    for (name, (x, y, patient)) in cases() {
        let e = &reference["cases"][&name];
        let r = rmcorr(&x, &y, &patient).unwrap();
        let num = |k: &str| e[k].as_f64().unwrap();
        for (k, a, b) in [
            ("r", r.r, num("r")),
            ("dof", r.df, num("dof")),
            ("ci_low", r.ci_low, num("ci_low")),
            ("ci_high", r.ci_high, num("ci_high")),
        ] {
            let err = ((a - b) / b).abs();
            worst = worst.max(err);
            assert!(err < 1e-9, "{name} {k}: {a} vs pingouin {b}");
        }
        assert!(
            (r.p - num("p")).abs() < 1e-9,
            "{name} p: {} vs {}",
            r.p,
            num("p")
        );
        // pingouin's own CI95 is rounded to two decimals.
        let rounded = e["ci95_rounded"].as_array().unwrap();
        assert!((r.ci_low - rounded[0].as_f64().unwrap()).abs() <= 0.005 + 1e-12);
        assert!((r.ci_high - rounded[1].as_f64().unwrap()).abs() <= 0.005 + 1e-12);
        assert_eq!(r.n as u64, e["n"].as_u64().unwrap());
        assert_eq!(r.n_patients as u64, e["n_patients"].as_u64().unwrap());
    }
    eprintln!("largest relative error against pingouin: {worst:e}");
}

#[test]
fn rmcorr_not_computable_says_why() {
    let e = rmcorr(&[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0, 3.0, 5.0], &[0, 0, 1, 1]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "too few patients for rmcorr: 2, at least 3 needed"
    );
    let e = rmcorr(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0], &[0, 1, 2]).unwrap_err();
    assert!(e.to_string().contains("df = N − k − 1 = -1"), "{e}");
}

#[test]
fn cluster_bootstrap_equals_numpy_on_the_same_draws() {
    let reference = common::load("bootstrap_reference.json");
    let (x, y, patient) = cases().remove("sample_diplegia").unwrap();
    let draws: Vec<Vec<usize>> = reference["draws"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            d.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_u64().unwrap() as usize)
                .collect()
        })
        .collect();
    let ci = spearman_ci_of_draws(&x, &y, &patient, draws).unwrap();
    let num = |k: &str| reference[k].as_f64().unwrap();
    assert!(
        ((ci.low - num("ci_low")) / num("ci_low")).abs() < 1e-9,
        "{ci:?}"
    );
    assert!(
        ((ci.high - num("ci_high")) / num("ci_high")).abs() < 1e-9,
        "{ci:?}"
    );
    assert_eq!(ci.valid, reference["valid"].as_u64().unwrap());
    // The seeded draws: reproducible, and a different seed gives another interval.
    let b = ClusterBootstrap::new(1000, 5).unwrap();
    let one = spearman_ci(&x, &y, &patient, b).unwrap();
    assert_eq!(one, spearman_ci(&x, &y, &patient, b).unwrap());
    assert_ne!(
        one,
        spearman_ci(&x, &y, &patient, ClusterBootstrap::new(1000, 6).unwrap()).unwrap()
    );
    assert!(ClusterBootstrap::new(100, 1).is_err());
}

//! The linear mixed models against R: lme4 + lmerTest (REML, Satterthwaite df),
//! values generated once by `tests/reference/lmm_reference.R` on the observations of
//! `tests/reference/lmm_cases.csv` (the shipped samples' knee flexion over stance,
//! and synthetic unbalanced, singular and small cases), stored in
//! `tests/reference/lmm_reference.json`. Tolerances as the statistics promise: 1e-6
//! relative on estimate, SE, df (and t, the CI, the variances, the ICC), 1e-6
//! absolute on p.

mod common;

use std::collections::BTreeMap;
use std::path::PathBuf;

use gaitstats::stats::lmm::{fit, needs_leg_term, Observation, MODEL_PATIENT_LEG};

fn cases() -> BTreeMap<String, Vec<Observation>> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference/lmm_cases.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut ids: BTreeMap<String, usize> = BTreeMap::new();
    let mut id = |s: &str| {
        let n = ids.len();
        *ids.entry(s.to_owned()).or_insert(n)
    };
    let mut out: BTreeMap<String, Vec<Observation>> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let obs = Observation {
            patient: id(&format!("p {}", f[1])),
            leg: id(&format!("l {}", f[2])),
            in_a: f[3] == "TRUE",
            value: f[4].parse().unwrap(),
        };
        out.entry(f[0].to_owned()).or_default().push(obs);
    }
    out
}

fn rel(a: f64, e: f64) -> f64 {
    if e == 0.0 {
        a.abs()
    } else {
        ((a - e) / e).abs()
    }
}

#[test]
fn mixed_models_equal_lme4_and_lmertest() {
    let reference = common::load("lmm_reference.json");
    let cases = cases();
    assert_eq!(cases.len(), 5);
    let mut worst: BTreeMap<&str, f64> = BTreeMap::new();
    for (name, obs) in &cases {
        let r = &reference["cases"][name];
        let m = fit(obs).unwrap_or_else(|e| panic!("{name}: {e}"));
        let leg = r["model"] == MODEL_PATIENT_LEG;
        assert_eq!(needs_leg_term(obs), leg, "{name}");
        let num = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{name}: {k}"));
        let checks: Vec<(&str, f64, f64)> = vec![
            ("estimate", m.estimate, num("estimate")),
            ("se", m.se, num("se")),
            ("df", m.df.unwrap(), num("df")),
            ("t", m.t, num("t")),
            ("ci_low", m.ci_low.unwrap(), num("ci_low")),
            ("ci_high", m.ci_high.unwrap(), num("ci_high")),
            (
                "variance_residual",
                m.variance_residual,
                num("variance_residual"),
            ),
            ("reml_criterion", m.reml_criterion, num("reml_criterion")),
        ];
        for (k, a, e) in checks {
            let err = rel(a, e);
            assert!(err < 1e-6, "{name} {k}: {a} vs R {e} (relative {err:e})");
            let w = worst.entry(k).or_insert(0.0);
            *w = w.max(err);
        }
        // Variances and the ICC: relative, or absolute where R's is 0 (singular).
        for (k, a) in [("variance_patient", m.variance_patient), ("icc", m.icc)]
            .into_iter()
            .chain(m.variance_leg.map(|v| ("variance_leg", v)))
        {
            let e = num(k);
            let err = if e == 0.0 { a.abs() } else { rel(a, e) };
            assert!(err < 1e-6, "{name} {k}: {a} vs R {e}");
            let w = worst.entry(k).or_insert(0.0);
            *w = w.max(err);
        }
        let p_err = (m.p.unwrap() - num("p")).abs();
        assert!(p_err < 1e-6, "{name} p: {:?} vs R {}", m.p, num("p"));
        let w = worst.entry("p (absolute)").or_insert(0.0);
        *w = w.max(p_err);
        assert_eq!(
            (m.n, m.n_patients),
            (
                r["n"].as_u64().unwrap() as usize,
                r["n_patients"].as_u64().unwrap() as usize
            )
        );
        let singular = r["singular"].as_bool().unwrap();
        assert_eq!(!m.converged, singular, "{name}: {:?}", m.reason);
        if singular {
            assert_eq!(m.variance_patient, 0.0);
            assert!(
                m.reason.as_deref().unwrap().contains("singular fit"),
                "{:?}",
                m.reason
            );
        }
    }
    eprintln!("largest error against lme4 + lmerTest: {worst:?}");
}

#[test]
fn not_fitted_says_why() {
    let o = |value, in_a, patient, leg| Observation {
        value,
        in_a,
        patient,
        leg,
    };
    let one_level = [o(1.0, true, 0, 0), o(2.0, true, 1, 1), o(3.0, true, 2, 2)];
    assert_eq!(
        fit(&one_level).unwrap_err().to_string(),
        "no observation in b"
    );
    let one_patient = [o(1.0, true, 0, 0), o(2.0, false, 0, 1), o(3.0, true, 0, 0)];
    assert!(fit(&one_patient)
        .unwrap_err()
        .to_string()
        .contains("1 patients"));
    let nan = [
        o(f64::NAN, true, 0, 0),
        o(2.0, false, 1, 1),
        o(3.0, true, 2, 2),
    ];
    assert!(fit(&nan).unwrap_err().to_string().contains("non-finite"));
}

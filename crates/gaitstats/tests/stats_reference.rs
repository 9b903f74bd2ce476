//! gaitstats::stats against scipy / statsmodels, plus property tests.
//!
//! Expected values: `tests/reference/stats_expected.json`, written by
//! `tests/reference/stats_reference.py` from the inputs it also wrote
//! (`tests/reference/stats_inputs.json`, numpy `default_rng(20080301)`); the scipy,
//! numpy and statsmodels versions are recorded in the JSON (`versions`). Tolerances:
//! `gaitstats::stats::prec` (1e-10 relative; p-values below 1e-10 to 1e-12 absolute).
//! Each test prints the largest error it saw (`cargo test -- --nocapture`).

mod common;

use approx::assert_relative_eq;
use gaitstats::stats::prec::p_matches;
use gaitstats::stats::{
    adjust, adjust_available, compare, pointwise, spearman, ttest_ind, Adjust, Alpha,
    ComparisonTest, Curves, Descriptives, DescriptivesRecord, Input, NotComputable, PMethod,
    PValue, Permutation, SpearmanRecord, Variance,
};
use proptest::prelude::*;
use serde_json::Value;

use common::{by_name, floats, load, num, Errors};

fn inputs() -> Value {
    load("stats_inputs.json")
}

fn expected() -> Value {
    load("stats_expected.json")
}

// ------------------------------------------------------------------ Spearman

#[test]
fn spearman_matches_scipy_spearmanr() {
    let (inp, exp) = (inputs(), expected());
    let mut errors = Errors::default();
    let mut checked = 0;
    for case in inp["spearman"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        let e = by_name(&exp["spearman"], name);
        let result = spearman(&x, &y, PValue::TApprox);
        let n = x.len();
        if n < 3 {
            // scipy gives rho = ±1 and p = NaN for n = 2, NaN for n = 1; we need 3 pairs.
            assert_eq!(
                result,
                Err(NotComputable::TooFew {
                    what: Input::Pairs,
                    n,
                    min: 3
                }),
                "{name}"
            );
            continue;
        }
        let Some(rho) = num(&e["rho"]) else {
            // scipy: NaN (ConstantInputWarning) for a constant input.
            assert!(
                matches!(result, Err(NotComputable::ZeroVariance { .. })),
                "{name}: {result:?}"
            );
            continue;
        };
        let s = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        errors.rel(name, "rho", s.rho(), rho);
        errors.p(name, "p", s.p(), num(&e["p"]).unwrap());
        assert_eq!(s.p_method(), PMethod::TApprox);
        let t = num(&e["t"]).unwrap();
        if t.is_infinite() {
            assert_eq!(s.t(), t, "{name}: t");
            assert_eq!(s.p(), 0.0, "{name}: scipy p = 0 for rho = ±1");
        } else {
            errors.rel(name, "t", s.t(), t);
        }
        match s.ci() {
            Err(reason) => {
                assert_eq!(n, 3, "{name}: CI not computable only for n = 3");
                assert_eq!(
                    reason,
                    &NotComputable::TooFew {
                        what: Input::Pairs,
                        n: 3,
                        min: 4
                    }
                );
            }
            Ok(ci) => {
                // scipy.stats.pearsonr(rankdata(x), rankdata(y)).confidence_interval(0.95)
                errors.rel(
                    name,
                    "ci_low (pearsonr)",
                    ci.low(),
                    num(&e["ci_low"]).unwrap(),
                );
                errors.rel(
                    name,
                    "ci_high (pearsonr)",
                    ci.high(),
                    num(&e["ci_high"]).unwrap(),
                );
                // the formula written out with numpy on spearmanr's rho
                errors.rel(
                    name,
                    "ci_low (numpy)",
                    ci.low(),
                    num(&e["ci_low_numpy"]).unwrap(),
                );
                errors.rel(
                    name,
                    "ci_high (numpy)",
                    ci.high(),
                    num(&e["ci_high_numpy"]).unwrap(),
                );
                assert!(ci.low() <= s.rho() && s.rho() <= ci.high());
            }
        }
        checked += 1;
    }
    assert!(checked >= 30, "only {checked} cases checked");
    errors.print("spearman");
}

#[test]
fn spearman_exact_p_equals_full_enumeration() {
    let (inp, exp) = (inputs(), expected());
    let mut checked = 0;
    for case in inp["spearman"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        if !case["exact"].as_bool().unwrap() || x.len() > Permutation::MAX_ENUMERATION_N {
            continue;
        }
        let e = by_name(&exp["spearman"], name);
        let s = spearman(&x, &y, PValue::Exact(Permutation::default())).unwrap();
        let exact = s.exact().unwrap();
        assert_eq!(exact.method(), PMethod::Enumeration, "{name}");
        assert_eq!(s.p_method(), PMethod::Enumeration, "{name}");
        // Python: itertools.permutations over all n! orders of y, |Σ cx·cy| ≥ observed.
        assert_eq!(
            exact.permutations(),
            e["exact_total"].as_u64().unwrap(),
            "{name}"
        );
        assert_eq!(
            exact.as_extreme(),
            e["exact_count"].as_u64().unwrap(),
            "{name}"
        );
        assert_relative_eq!(s.p(), e["exact_p"].as_f64().unwrap(), max_relative = 1e-15);
        if let Some(pt) = e.get("exact_p_permutation_test") {
            // scipy.stats.permutation_test(permutation_type='pairings', n_resamples=inf)
            assert_relative_eq!(s.p(), pt.as_f64().unwrap(), max_relative = 1e-12);
        }
        // The t-approximation is still reported beside it.
        assert!(p_matches(s.p_t_approx(), num(&e["p"]).unwrap()), "{name}");
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} exact cases");
}

#[test]
fn spearman_monte_carlo_p_within_sampling_error_of_enumeration() {
    let (inp, exp) = (inputs(), expected());
    let m = 200_000u64;
    let mut checked = 0;
    for name in ["n11_no_ties_mc", "n11_ties_mc"] {
        let case = by_name(&inp["spearman"], name);
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        // Python enumerated all 11! = 39,916,800 pairings for the exact value.
        let truth = by_name(&exp["spearman"], name)["exact_p"].as_f64().unwrap();
        for seed in [1u64, 20_080_301] {
            let s = spearman(&x, &y, PValue::Exact(Permutation::new(m, seed).unwrap())).unwrap();
            let e = s.exact().unwrap();
            assert_eq!(e.method(), PMethod::MonteCarlo);
            assert_eq!(e.permutations(), m);
            assert_eq!(e.seed(), Some(seed));
            // p = (b + 1) / (m + 1)
            assert_eq!(e.p(), (e.as_extreme() + 1) as f64 / (m + 1) as f64);
            // 4.5 binomial standard errors (+ the 1/m of the estimator's offset)
            let bound = 4.5 * (truth * (1.0 - truth) / m as f64).sqrt() + 1.0 / m as f64;
            assert!(
                (e.p() - truth).abs() <= bound,
                "{name} seed {seed}: MC p {} vs exact {truth} (bound {bound})",
                e.p()
            );
            // Same seed, same answer.
            let again =
                spearman(&x, &y, PValue::Exact(Permutation::new(m, seed).unwrap())).unwrap();
            assert_eq!(again.exact().unwrap().as_extreme(), e.as_extreme());
            println!(
                "monte carlo {name} seed {seed}: p = {} vs exact {truth}",
                e.p()
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 4);
}

// ------------------------------------------------------------------ t-tests

#[test]
fn ttest_ind_matches_scipy() {
    let (inp, exp) = (inputs(), expected());
    let mut errors = Errors::default();
    let mut checked = 0;
    for case in inp["ttest"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (a, b) = (floats(&case["a"]), floats(&case["b"]));
        let e = by_name(&exp["ttest"], name);
        // Descriptives: numpy mean, std(ddof=1), scipy.stats.sem
        for (values, key) in [(&a, "a"), (&b, "b")] {
            let ed = &e[key];
            match Descriptives::new(values) {
                Err(reason) => {
                    assert!(values.is_empty(), "{name}.{key}: {reason}");
                    assert_eq!(
                        reason,
                        NotComputable::TooFew {
                            what: Input::Values,
                            n: 0,
                            min: 1
                        }
                    );
                }
                Ok(d) => {
                    assert_eq!(d.n() as u64, ed["n"].as_u64().unwrap());
                    errors.rel(name, "mean", d.mean(), num(&ed["mean"]).unwrap());
                    match num(&ed["sd"]) {
                        None => {
                            assert!(d.sd().is_err() && d.sem().is_err(), "{name}.{key}: n = 1");
                        }
                        Some(0.0) => {
                            assert_eq!(d.sd().unwrap(), 0.0);
                            assert_eq!(d.sem().unwrap(), 0.0);
                        }
                        Some(sd) => {
                            errors.rel(name, "sd", d.sd().unwrap(), sd);
                            errors.rel(name, "sem", d.sem().unwrap(), num(&ed["sem"]).unwrap());
                        }
                    }
                }
            }
        }
        for (variance, key) in [(Variance::Pooled, "student"), (Variance::Welch, "welch")] {
            let result = ttest_ind(&a, &b, variance);
            if a.len() < 2 || b.len() < 2 {
                let (what, n) = if a.len() < 2 {
                    (Input::GroupA, a.len())
                } else {
                    (Input::GroupB, b.len())
                };
                assert_eq!(
                    result,
                    Err(NotComputable::TooFew { what, n, min: 2 }),
                    "{name}"
                );
                continue;
            }
            let es = &e[key];
            if num(&es["t"]).unwrap().is_infinite() {
                // scipy: t = ±inf, p = 0 for two constant groups; we say why instead.
                assert_eq!(
                    result,
                    Err(NotComputable::ZeroVariance {
                        what: Input::BothGroups
                    }),
                    "{name}"
                );
                continue;
            }
            let t = result.unwrap_or_else(|e| panic!("{name} {key}: {e}"));
            let label = |q: &str| format!("{key} {q}");
            errors.rel(name, &label("t"), t.t(), num(&es["t"]).unwrap());
            errors.p(name, &label("p"), t.p(), num(&es["p"]).unwrap());
            errors.rel(name, &label("df"), t.df(), num(&es["df"]).unwrap());
            errors.rel(
                name,
                &label("mean_diff"),
                t.mean_diff(),
                num(&es["mean_diff"]).unwrap(),
            );
            // scipy TtestResult.confidence_interval(0.95): diff ± stdtrit(df, 0.975)·SE
            errors.rel(
                name,
                &label("ci_low"),
                t.ci().low(),
                num(&es["ci_low"]).unwrap(),
            );
            errors.rel(
                name,
                &label("ci_high"),
                t.ci().high(),
                num(&es["ci_high"]).unwrap(),
            );
            // numpy: d = diff / pooled SD, g = d (1 − 3 / (4 (na + nb) − 9))
            errors.rel(name, "hedges_g", t.hedges_g(), num(&e["hedges_g"]).unwrap());
            if variance == Variance::Pooled {
                // scipy.stats.f_oneway(a, b): F = t² and the same p.
                errors.rel(
                    name,
                    "t² vs f_oneway F",
                    t.t() * t.t(),
                    num(&e["f_oneway_f"]).unwrap(),
                );
                errors.p(
                    name,
                    "p vs f_oneway p",
                    t.p(),
                    num(&e["f_oneway_p"]).unwrap(),
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 24, "only {checked} t-tests checked");
    errors.print("ttest");
}

// ------------------------------------------------------------------ adjustment

#[test]
fn adjusted_p_matches_statsmodels_multipletests() {
    let (inp, exp) = (inputs(), expected());
    let mut errors = Errors::default();
    for case in inp["adjust"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let p = floats(&case["p"]);
        let e = by_name(&exp["adjust"], name);
        for (method, key) in [(Adjust::Holm, "holm"), (Adjust::BenjaminiHochberg, "bh")] {
            let got = adjust(&p, method).unwrap();
            // statsmodels.stats.multitest.multipletests(p, method='holm' / 'fdr_bh')[1]
            let want = floats(&e[key]);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                errors.p(name, key, *g, *w);
            }
        }
        assert_eq!(adjust(&p, Adjust::None).unwrap(), p);
    }
    errors.print("adjust");
}

#[test]
fn adjust_skips_tests_that_were_not_computable() {
    let holm = adjust_available(&[Some(0.01), None, Some(0.04)], Adjust::Holm).unwrap();
    // m = 2 computed tests: 2·0.01, max(0.02, 1·0.04) (Holm by hand)
    assert_eq!(holm.len(), 3);
    assert_relative_eq!(holm[0].unwrap(), 0.02, max_relative = 1e-15);
    assert_eq!(holm[1], None);
    assert_relative_eq!(holm[2].unwrap(), 0.04, max_relative = 1e-15);
    assert!(adjust(&[0.5, 1.2], Adjust::Holm).is_err());
    assert!(adjust(&[f64::NAN], Adjust::BenjaminiHochberg).is_err());
    assert_eq!("bh".parse::<Adjust>().unwrap(), Adjust::BenjaminiHochberg);
    assert!("bonferroni".parse::<Adjust>().is_err());
}

// ------------------------------------------------------------------ pointwise

#[test]
fn pointwise_matches_scipy_per_sample() {
    let (inp, exp) = (inputs(), expected());
    let mut errors = Errors::default();
    for case in inp["pointwise"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let rows =
            |v: &Value| -> Vec<Vec<f64>> { v.as_array().unwrap().iter().map(floats).collect() };
        let a = Curves::new(rows(&case["a"]), 101).unwrap();
        let b = Curves::new(rows(&case["b"]), 101).unwrap();
        let alpha = Alpha::new(case["alpha"].as_f64().unwrap()).unwrap();
        let e = by_name(&exp["pointwise"], name);
        for (variance, key) in [(Variance::Pooled, "student"), (Variance::Welch, "welch")] {
            let pw = pointwise(&a, &b, variance, alpha).unwrap();
            assert_eq!(pw.samples().len(), 101);
            let es = &e[key];
            for (i, s) in pw.samples().iter().enumerate() {
                assert_relative_eq!(s.pct(), i as f64, max_relative = 1e-15);
                let (da, db) = (s.a().unwrap(), s.b().unwrap());
                for (d, mk, sk) in [(da, "mean_a", "sem_a"), (db, "mean_b", "sem_b")] {
                    let mean = e[mk][i].as_f64().unwrap();
                    let sem = e[sk][i].as_f64().unwrap();
                    if mean == 0.0 {
                        assert_eq!(d.mean(), 0.0);
                        assert_eq!(d.sem().unwrap(), sem);
                    } else {
                        errors.rel(name, "mean", d.mean(), mean);
                        errors.rel(name, "sem", d.sem().unwrap(), sem);
                    }
                }
                match num(&es["t"][i]) {
                    None => {
                        // scipy: 0/0 = NaN where every leg has the same value.
                        assert!(
                            matches!(s.test(), Err(NotComputable::ZeroVariance { .. })),
                            "{name} sample {i}"
                        );
                        assert!(!s.significant());
                        let rec = s.record();
                        assert_eq!(rec.p, None);
                        assert!(rec.reason.is_some());
                    }
                    Some(t) => {
                        let test = s.test().unwrap();
                        errors.rel(name, &format!("{key} t"), test.t(), t);
                        errors.rel(
                            name,
                            &format!("{key} df"),
                            test.df(),
                            num(&es["df"][i]).unwrap(),
                        );
                        errors.p(
                            name,
                            &format!("{key} p"),
                            test.p(),
                            num(&es["p"][i]).unwrap(),
                        );
                    }
                }
            }
            // Stretches computed in Python from scipy's p-values (p < alpha, runs).
            let want: Vec<(u64, u64)> = es["stretches"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| {
                    (
                        s["start_index"].as_u64().unwrap(),
                        s["end_index"].as_u64().unwrap(),
                    )
                })
                .collect();
            let got: Vec<(u64, u64)> = pw
                .stretches()
                .iter()
                .map(|s| (s.start_index() as u64, s.end_index() as u64))
                .collect();
            assert_eq!(got, want, "{name} {key}");
            assert!(!want.is_empty(), "fixture must have significant stretches");
            for s in pw.stretches() {
                assert_relative_eq!(s.start_pct(), s.start_index() as f64, max_relative = 1e-15);
                assert_relative_eq!(s.end_pct(), s.end_index() as f64, max_relative = 1e-15);
            }
        }
    }
    errors.print("pointwise");
}

#[test]
fn pointwise_input_errors_and_empty_groups() {
    assert!(Curves::new(vec![vec![0.0; 101], vec![0.0; 100]], 101).is_err());
    assert!(Curves::new(vec![vec![f64::NAN; 3]], 3).is_err());
    assert!(Alpha::new(0.0).is_err() && Alpha::new(1.0).is_err() && Alpha::new(f64::NAN).is_err());
    // Rows may be arrays (as the ingest's [f64; GRID_LEN] curves) or vectors.
    let legs = [[1.0, 2.0, 3.0], [2.0, 3.0, 5.0]];
    let a = Curves::new(legs.iter(), 3).unwrap();
    assert_eq!((a.legs(), a.samples()), (2, 3));
    let b3 = Curves::new(Vec::<Vec<f64>>::new(), 4).unwrap();
    assert!(pointwise(&a, &b3, Variance::Pooled, Alpha::default()).is_err());
    // An empty group: every sample not computable, with a reason, no stretches.
    let empty = Curves::new(Vec::<[f64; 3]>::new(), 3).unwrap();
    let pw = pointwise(&a, &empty, Variance::Pooled, Alpha::default()).unwrap();
    assert!(pw.stretches().is_empty());
    for s in pw.samples() {
        assert_eq!(
            s.test().unwrap_err(),
            &NotComputable::TooFew {
                what: Input::GroupB,
                n: 0,
                min: 1
            }
        );
    }
    let json = serde_json::to_value(&pw).unwrap();
    assert_eq!(json["samples"][1]["p"], Value::Null);
    assert_eq!(json["samples"][1]["mean_a"], 2.5);
    assert_eq!(
        json["samples"][1]["reason"],
        "too few observations in group b: n = 0, at least 1 needed"
    );
}

// ------------------------------------------------------------------ not computable

#[test]
fn not_computable_serialises_to_nulls_with_a_reason() {
    let rec = SpearmanRecord::compute(&[1.0, 2.0, 3.0, 4.0], &[2.0; 4], PValue::TApprox);
    let json = serde_json::to_value(&rec).unwrap();
    assert_eq!(json["n"], 4);
    assert_eq!(json["rho"], Value::Null);
    assert_eq!(json["p"], Value::Null);
    assert_eq!(json["reason"], "zero variance in y: all values are equal");

    let rec = SpearmanRecord::compute(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0], PValue::TApprox);
    assert_relative_eq!(rec.rho.unwrap(), 0.5, max_relative = 1e-15);
    assert_eq!(rec.ci_low, None);
    assert_eq!(
        rec.ci_reason.as_deref(),
        Some("too few pairs: n = 3, at least 4 needed")
    );

    let mismatch = spearman(&[1.0, 2.0, 3.0], &[1.0, 2.0], PValue::TApprox);
    assert_eq!(mismatch, Err(NotComputable::LengthMismatch { x: 3, y: 2 }));
    let nan = spearman(&[1.0, f64::NAN, 3.0], &[1.0, 2.0, 3.0], PValue::TApprox);
    assert!(matches!(
        nan,
        Err(NotComputable::NonFinite {
            what: Input::X,
            index: 1,
            ..
        })
    ));

    let rec = compare(ComparisonTest::Welch, &[1.0], &[2.0, 3.0, 4.0]);
    let json = serde_json::to_value(&rec).unwrap();
    assert_eq!(json["test"], "welch");
    assert_eq!(
        (json["n_a"].clone(), json["n_b"].clone()),
        (1.into(), 3.into())
    );
    assert_eq!(json["mean_a"], 1.0);
    assert_eq!(json["mean_b"], 3.0);
    assert_eq!(json["t"], Value::Null);
    assert_eq!(json["p"], Value::Null);
    assert_eq!(
        json["reason"],
        "too few observations in group a: n = 1, at least 2 needed"
    );
    let rec = compare(ComparisonTest::Student, &[1.0; 4], &[1.0; 3]);
    assert_eq!(rec.test, ComparisonTest::Student);
    assert_eq!(
        rec.reason.as_deref(),
        Some("zero variance in both groups: all values are equal")
    );
    let rec = compare(ComparisonTest::Student, &[], &[1.0, 2.0]);
    assert_eq!(rec.mean_a, None);
    assert_eq!(rec.mean_b, Some(1.5));

    let rec = DescriptivesRecord::compute(&[7.5]);
    assert_eq!((rec.n, rec.mean, rec.sd), (1, Some(7.5), None));
    assert_eq!(
        rec.reason.as_deref(),
        Some("too few values: n = 1, at least 2 needed")
    );
    let json = serde_json::to_value(DescriptivesRecord::compute(&[])).unwrap();
    assert_eq!(json["mean"], Value::Null);
    assert_eq!(json["n"], 0);

    let missing = NotComputable::MissingGroup {
        group: "diplegia".into(),
    };
    assert_eq!(missing.to_string(), "group `diplegia` has no observations");
    assert!(Permutation::new(10, 1).is_err());
}

// ------------------------------------------------------------------ properties

/// Values with ties: integers in a small range, scaled.
fn tied_values(n: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec((-20i32..20).prop_map(|v| v as f64 * 0.5), n)
}

fn pairs() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (3usize..60).prop_flat_map(|n| (tied_values(n..n + 1), tied_values(n..n + 1)))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        failure_persistence: None, // failures are printed with their minimal input
        ..ProptestConfig::default()
    })]

    #[test]
    fn spearman_rho_in_unit_interval_and_symmetric((x, y) in pairs()) {
        if let Ok(s) = spearman(&x, &y, PValue::TApprox) {
            prop_assert!((-1.0..=1.0).contains(&s.rho()));
            prop_assert!((0.0..=1.0).contains(&s.p()));
            let r = spearman(&y, &x, PValue::TApprox).unwrap();
            assert_relative_eq!(s.rho(), r.rho(), max_relative = 1e-15);
            assert_relative_eq!(s.p(), r.p(), max_relative = 1e-15);
        } else {
            // Only a constant variable makes it not computable here (n ≥ 3, finite).
            let constant = |v: &[f64]| v.iter().all(|&a| a == v[0]);
            prop_assert!(constant(&x) || constant(&y));
        }
    }

    #[test]
    fn spearman_invariant_under_monotone_transforms((x, y) in pairs()) {
        let Ok(s) = spearman(&x, &y, PValue::TApprox) else { return Ok(()) };
        // strictly increasing: x³ + x (exact on these half-integers), exp(y / 10)
        let fx: Vec<f64> = x.iter().map(|v| v * v * v + v).collect();
        let gy: Vec<f64> = y.iter().map(|v| (v / 10.0).exp()).collect();
        let t = spearman(&fx, &gy, PValue::TApprox).unwrap();
        assert_relative_eq!(s.rho(), t.rho(), max_relative = 1e-15);
        assert_relative_eq!(s.p(), t.p(), max_relative = 1e-15);
        // strictly decreasing: flips the sign, keeps p
        let neg: Vec<f64> = x.iter().map(|v| -v).collect();
        let u = spearman(&neg, &y, PValue::TApprox).unwrap();
        assert_relative_eq!(s.rho(), -u.rho(), max_relative = 1e-15, epsilon = 1e-300);
        assert_relative_eq!(s.p(), u.p(), max_relative = 1e-15);
    }

    #[test]
    fn exact_p_is_a_probability_and_counts_the_identity(
        (x, y) in (3usize..8).prop_flat_map(|n| (tied_values(n..n + 1), tied_values(n..n + 1)))
    ) {
        if let Ok(s) = spearman(&x, &y, PValue::Exact(Permutation::default())) {
            let e = s.exact().unwrap();
            prop_assert!(e.as_extreme() >= 1 && e.as_extreme() <= e.permutations());
            prop_assert!(s.p() > 0.0 && s.p() <= 1.0);
        }
    }

    #[test]
    fn t_flips_sign_when_groups_swap(
        a in prop::collection::vec(-50.0f64..50.0, 2..40),
        b in prop::collection::vec(-50.0f64..50.0, 2..40),
        welch in any::<bool>(),
    ) {
        let variance = if welch { Variance::Welch } else { Variance::Pooled };
        let ab = ttest_ind(&a, &b, variance).unwrap();
        let ba = ttest_ind(&b, &a, variance).unwrap();
        assert_relative_eq!(ab.t(), -ba.t(), max_relative = 1e-15, epsilon = 1e-300);
        assert_relative_eq!(ab.mean_diff(), -ba.mean_diff(), max_relative = 1e-15, epsilon = 1e-300);
        assert_relative_eq!(ab.hedges_g(), -ba.hedges_g(), max_relative = 1e-15, epsilon = 1e-300);
        assert_relative_eq!(ab.p(), ba.p(), max_relative = 1e-15);
        assert_relative_eq!(ab.df(), ba.df(), max_relative = 1e-15);
        assert_relative_eq!(ab.ci().low(), -ba.ci().high(), max_relative = 1e-12, epsilon = 1e-12);
        prop_assert!(ab.ci().low() <= ab.mean_diff() && ab.mean_diff() <= ab.ci().high());
        prop_assert!((0.0..=1.0).contains(&ab.p()));
    }

    #[test]
    fn adjusted_p_bounded_and_monotone(p in prop::collection::vec(0.0f64..=1.0, 1..30)) {
        for method in [Adjust::Holm, Adjust::BenjaminiHochberg] {
            let adj = adjust(&p, method).unwrap();
            for (i, (&raw, &a)) in p.iter().zip(&adj).enumerate() {
                prop_assert!(a >= raw && a <= 1.0, "{method} {i}: {raw} -> {a}");
                for (j, &other) in p.iter().enumerate() {
                    if other > raw {
                        prop_assert!(adj[j] >= a, "{method}: order not kept");
                    }
                }
            }
        }
        let holm = adjust(&p, Adjust::Holm).unwrap();
        let bh = adjust(&p, Adjust::BenjaminiHochberg).unwrap();
        for (h, b) in holm.iter().zip(&bh) {
            // m/i ≤ m − i + 1, so BH ≤ Holm up to the rounding of p/(1/m) vs m·p.
            prop_assert!(*b <= h * (1.0 + 4.0 * f64::EPSILON), "BH above Holm: {b} > {h}");
        }
    }
}

//! The tests of the study designs against scipy, plus property tests: paired t
//! (`ttest_rel`), Wilcoxon signed-rank (`wilcoxon`), Mann–Whitney U
//! (`mannwhitneyu`), Pearson (`pearsonr`) and Spearman's `auto` p-value.
//!
//! Expected values: `tests/reference/design_tests_expected.json`, written by
//! `tests/reference/design_tests_reference.py` (scipy's defaults; the inputs are in
//! the same file, numpy `default_rng(20100101)` plus hand-written edge cases; the
//! scipy and numpy versions are recorded under `versions`). Tolerances:
//! `gaitstats::stats::prec` (1e-10 relative; p-values below 1e-10 to 1e-12
//! absolute); exact p-values, U, W and the test chosen by `method='auto'` must be
//! identical. Each test prints the largest error it saw (`-- --nocapture`).

mod common;

use gaitstats::stats::{
    compare, mann_whitney_u, pearson, spearman, ttest_ind, ttest_rel, wilcoxon, ComparisonTest,
    Input, MannWhitneyRecord, NotComputable, PMethod, PValue, PairedTTestRecord, PearsonRecord,
    RankPMethod, SpearmanRecord, Variance, WilcoxonRecord,
};
use proptest::prelude::*;
use serde_json::Value;

use common::{floats, load, num, Errors};

fn expected() -> Value {
    load("design_tests_expected.json")
}

fn cases<'a>(exp: &'a Value, key: &str) -> &'a [Value] {
    exp[key].as_array().unwrap_or_else(|| panic!("no {key}"))
}

fn name(case: &Value) -> &str {
    case["name"].as_str().unwrap()
}

fn method(case: &Value) -> RankPMethod {
    match case["method"].as_str().unwrap() {
        "exact" => RankPMethod::Exact,
        "exact_conditional" => RankPMethod::ExactConditional,
        "normal_approx" => RankPMethod::NormalApprox,
        m => panic!("unknown method {m}"),
    }
}

/// Position of a method in a per-method tally.
fn slot(m: RankPMethod) -> usize {
    match m {
        RankPMethod::Exact => 0,
        RankPMethod::ExactConditional => 1,
        _ => 2,
    }
}

#[test]
fn reference_records_scipy_version() {
    let exp = expected();
    assert_eq!(exp["versions"]["scipy"], "1.17.1");
    for key in [
        "ttest_rel",
        "wilcoxon",
        "mannwhitneyu",
        "pearsonr",
        "spearman_auto",
    ] {
        assert!(
            cases(&exp, key).len() >= 15,
            "{key}: fewer than 15 input sets"
        );
    }
}

// ------------------------------------------------------------------ paired t

#[test]
fn ttest_rel_matches_scipy() {
    let exp = expected();
    let mut errors = Errors::default();
    let mut checked = 0;
    for case in cases(&exp, "ttest_rel") {
        let name = name(case);
        let (a, b) = (floats(&case["a"]), floats(&case["b"]));
        let result = ttest_rel(&a, &b);
        let record = PairedTTestRecord::compute(&a, &b);
        let Some(t_scipy) = num(&case["t"]) else {
            // scipy: NaN (all differences zero) or refused (n < 2).
            let reason = result.expect_err(name);
            if a.len() < 2 {
                assert_eq!(
                    reason,
                    NotComputable::TooFew {
                        what: Input::Pairs,
                        n: a.len(),
                        min: 2
                    },
                    "{name}"
                );
            } else {
                assert_eq!(
                    reason,
                    NotComputable::ZeroVariance {
                        what: Input::Differences
                    },
                    "{name}"
                );
            }
            assert_eq!(record.t, None);
            assert_eq!(record.reason, Some(reason.to_string()));
            continue;
        };
        if t_scipy.is_infinite() {
            // scipy: t = ±inf, p = 0 for constant non-zero differences; we refuse.
            assert_eq!(
                result,
                Err(NotComputable::ZeroVariance {
                    what: Input::Differences
                }),
                "{name}"
            );
            assert_eq!(record.mean_diff, num(&case["mean_diff"]), "{name}");
            assert_eq!(record.sd_diff, Some(0.0), "{name}");
            continue;
        }
        let t = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        errors.rel(name, "t", t.t(), t_scipy);
        errors.p(name, "p", t.p(), num(&case["p"]).unwrap());
        assert_eq!(t.df(), num(&case["df"]).unwrap(), "{name}: df");
        errors.rel(
            name,
            "mean_diff",
            t.mean_diff(),
            num(&case["mean_diff"]).unwrap(),
        );
        errors.rel(name, "sd_diff", t.sd_diff(), num(&case["sd_diff"]).unwrap());
        errors.rel(name, "ci_low", t.ci().low(), num(&case["ci_low"]).unwrap());
        errors.rel(
            name,
            "ci_high",
            t.ci().high(),
            num(&case["ci_high"]).unwrap(),
        );
        assert_eq!(t.n_pairs(), a.len());
        assert_eq!(record.t, Some(t.t()));
        assert_eq!(record.p, Some(t.p()));
        assert_eq!(record.test, "paired_t");
        assert_eq!(record.note.is_some(), a.len() < 5, "{name}: note");
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} cases checked");
    errors.print("ttest_rel");
}

// ------------------------------------------------------------------ Wilcoxon

#[test]
fn wilcoxon_matches_scipy() {
    let exp = expected();
    let mut errors = Errors::default();
    let mut by_method = [0usize; 3];
    for case in cases(&exp, "wilcoxon") {
        let name = name(case);
        let (a, b) = (floats(&case["a"]), floats(&case["b"]));
        let result = wilcoxon(&a, &b);
        let record = WilcoxonRecord::compute(&a, &b);
        let Some(statistic) = num(&case["statistic"]) else {
            // scipy: p = 1 for n = 1, NaN or 1 for all-zero differences; we refuse.
            let reason = result.expect_err(name);
            let expected = if a.len() < 2 {
                NotComputable::TooFew {
                    what: Input::Pairs,
                    n: a.len(),
                    min: 2,
                }
            } else {
                NotComputable::AllDifferencesZero { n: a.len() }
            };
            assert_eq!(reason, expected, "{name}");
            assert_eq!(record.p, None);
            assert_eq!(record.reason, Some(reason.to_string()));
            continue;
        };
        let w = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        // W = min(W+, W−) and W+ are sums of half-integers: identical.
        assert_eq!(w.statistic(), statistic, "{name}: W");
        assert_eq!(w.w_plus(), num(&case["w_plus"]).unwrap(), "{name}: W+");
        assert_eq!(
            w.n_zero() as u64,
            case["n_zero"].as_u64().unwrap(),
            "{name}"
        );
        let m = method(case);
        assert_eq!(w.method(), m, "{name}: method 'auto' chose");
        let p = num(&case["p"]).unwrap();
        match m {
            // counts / 2^n: exact rationals, scipy sums float pmfs
            RankPMethod::Exact | RankPMethod::ExactConditional => {
                errors.rel(name, "p (exact)", w.p(), p);
                assert_eq!(w.z(), None);
            }
            _ => {
                errors.p(name, "p (normal)", w.p(), p);
                errors.rel(
                    name,
                    "|z|",
                    w.z().unwrap().abs(),
                    num(&case["z_abs"]).unwrap(),
                );
            }
        }
        by_method[slot(m)] += 1;
        assert_eq!(record.statistic, Some(statistic));
        assert_eq!(record.method, Some(m));
        assert_eq!(record.note.is_some(), a.len() < 5, "{name}: note");
    }
    // Every branch of scipy's 'auto' rule is exercised.
    assert!(
        by_method.iter().all(|&c| c >= 4),
        "cases per method: {by_method:?}"
    );
    assert!(by_method.iter().sum::<usize>() >= 15);
    errors.print("wilcoxon");
}

// ------------------------------------------------------------------ Mann–Whitney

#[test]
fn mann_whitney_matches_scipy() {
    let exp = expected();
    let mut errors = Errors::default();
    let mut by_method = [0usize; 3];
    for case in cases(&exp, "mannwhitneyu") {
        let name = name(case);
        let (a, b) = (floats(&case["a"]), floats(&case["b"]));
        let result = mann_whitney_u(&a, &b);
        let record = MannWhitneyRecord::compute(&a, &b);
        let Some(statistic) = num(&case["statistic"]) else {
            // scipy: NaN for an empty group, p = 1 when every value is equal.
            let reason = result.expect_err(name);
            let expected = if b.is_empty() {
                NotComputable::TooFew {
                    what: Input::GroupB,
                    n: 0,
                    min: 1,
                }
            } else {
                NotComputable::ZeroVariance {
                    what: Input::BothGroups,
                }
            };
            assert_eq!(reason, expected, "{name}");
            assert_eq!(record.reason, Some(reason.to_string()));
            continue;
        };
        let u = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(u.u_a(), statistic, "{name}: U of a");
        assert_eq!(u.u_b(), num(&case["u_b"]).unwrap(), "{name}: U of b");
        let m = method(case);
        assert_eq!(u.method(), m, "{name}: method 'auto' chose");
        let p = num(&case["p"]).unwrap();
        match m {
            RankPMethod::Exact => errors.rel(name, "p (exact)", u.p(), p),
            _ => errors.p(name, "p (normal)", u.p(), p),
        }
        by_method[slot(m)] += 1;
        assert_eq!(record.statistic, Some(statistic));
        assert_eq!(record.p, Some(u.p()));
        assert_eq!(
            record.note.is_some(),
            a.len() < 5 || b.len() < 5,
            "{name}: note"
        );
    }
    assert!(by_method[slot(RankPMethod::Exact)] >= 8, "{by_method:?}");
    assert!(
        by_method[slot(RankPMethod::NormalApprox)] >= 6,
        "{by_method:?}"
    );
    errors.print("mannwhitneyu");
}

// ------------------------------------------------------------------ Pearson

#[test]
fn pearson_matches_scipy() {
    let exp = expected();
    let mut errors = Errors::default();
    let mut checked = 0;
    for case in cases(&exp, "pearsonr") {
        let name = name(case);
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        let result = pearson(&x, &y);
        let record = PearsonRecord::compute(&x, &y);
        if x.len() < 3 {
            // scipy gives r = ±1, p = 1 for n = 2: no information; we need 3 pairs.
            assert_eq!(
                result,
                Err(NotComputable::TooFew {
                    what: Input::Pairs,
                    n: x.len(),
                    min: 3
                })
            );
            continue;
        }
        let Some(r_scipy) = num(&case["r"]) else {
            // scipy: NaN with a ConstantInputWarning.
            assert!(
                matches!(result, Err(NotComputable::ZeroVariance { .. })),
                "{name}: {result:?}"
            );
            assert_eq!(record.r, None);
            continue;
        };
        let r = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        errors.rel(name, "r", r.r(), r_scipy);
        errors.p(name, "p", r.p(), num(&case["p"]).unwrap());
        match r.ci() {
            Err(_) => assert_eq!(x.len(), 3, "{name}: CI null only for n = 3"),
            Ok(ci) => {
                errors.rel(name, "ci_low", ci.low(), num(&case["ci_low"]).unwrap());
                errors.rel(name, "ci_high", ci.high(), num(&case["ci_high"]).unwrap());
            }
        }
        assert_eq!(record.r, Some(r.r()));
        assert_eq!(record.note.is_some(), x.len() < 5, "{name}: note");
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} cases checked");
    errors.print("pearsonr");
}

// ------------------------------------------------------------------ Spearman auto

#[test]
fn spearman_auto_is_exact_for_small_untied_samples_else_t() {
    let exp = expected();
    let mut errors = Errors::default();
    let (mut exact, mut t) = (0, 0);
    for case in cases(&exp, "spearman_auto") {
        let name = name(case);
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        let s = spearman(&x, &y, PValue::Auto).unwrap_or_else(|e| panic!("{name}: {e}"));
        let record = SpearmanRecord::compute(&x, &y, PValue::Auto);
        let ties = case["ties"].as_bool().unwrap();
        let detail = s.p_detail();
        assert!(detail.contains("(auto: "), "{name}: {detail}");
        // scipy.stats.spearmanr's t-approximation is always computed beside it.
        errors.p(
            name,
            "p_t_approx",
            s.p_t_approx(),
            num(&case["p_t_approx"]).unwrap(),
        );
        match case["auto_method"].as_str().unwrap() {
            "enumeration" => {
                assert_eq!(s.p_method(), PMethod::Enumeration, "{name}");
                let e = s.exact().unwrap();
                // Python: itertools.permutations over all n! orders of y.
                assert_eq!(e.as_extreme(), case["exact_count"].as_u64().unwrap());
                assert_eq!(e.permutations(), case["exact_total"].as_u64().unwrap());
                assert_eq!(s.p(), num(&case["exact_p"]).unwrap(), "{name}");
                if let Some(pt) = num(&case["exact_p_permutation_test"]) {
                    // scipy.stats.permutation_test(permutation_type='pairings')
                    errors.rel(name, "exact p (permutation_test)", s.p(), pt);
                }
                assert!(!e.conditional_on_ties());
                assert!(detail.starts_with("exact: all "), "{name}: {detail}");
                exact += 1;
            }
            _ => {
                assert_eq!(s.p_method(), PMethod::TApprox, "{name}");
                assert_eq!(s.p(), s.p_t_approx());
                let why = if x.len() > 10 { "> 10" } else { "ties in" };
                assert!(detail.contains(why), "{name}: {detail}");
                t += 1;
            }
        }
        if ties {
            // Asked for explicitly, an exact p with ties says it is conditional on them.
            let forced = spearman(&x, &y, PValue::Exact(Default::default())).unwrap();
            assert!(forced.exact().unwrap().conditional_on_ties());
            assert!(
                forced.p_detail().contains("conditional on the ties"),
                "{name}: {}",
                forced.p_detail()
            );
            assert_eq!(forced.p(), num(&case["exact_p"]).unwrap(), "{name}");
        }
        assert_eq!(record.p, Some(s.p()));
        assert_eq!(record.p_detail, Some(detail));
        assert_eq!(record.note.is_some(), x.len() < 5, "{name}: note");
    }
    assert!(exact >= 8 && t >= 5, "exact {exact}, t {t}");
    errors.print("spearman auto");
}

#[test]
fn spearman_default_stays_t_approximation() {
    // The reference tests of stats_reference.rs and the analyze JSON rely on it.
    assert_eq!(PValue::default(), PValue::TApprox);
    let s = spearman(
        &[1.0, 2.0, 3.0, 4.0],
        &[1.0, 3.0, 2.0, 4.0],
        PValue::default(),
    )
    .unwrap();
    assert_eq!(s.p_method(), PMethod::TApprox);
    assert_eq!(s.p_detail(), "t-approximation, 2 df");
}

// ------------------------------------------------------------------ compare()

#[test]
fn compare_reports_each_test_as_scipy() {
    let exp = expected();
    // Paired designs: the same scipy values through the one entry point.
    for (key, test) in [
        ("ttest_rel", ComparisonTest::PairedT),
        ("wilcoxon", ComparisonTest::Wilcoxon),
    ] {
        for case in cases(&exp, key) {
            let (a, b) = (floats(&case["a"]), floats(&case["b"]));
            let r = compare(test, &a, &b);
            let name = name(case);
            assert_eq!(r.test, test);
            assert_eq!(r.n_pairs, Some(a.len()));
            // A paired record counts the pairs as the observations of a and of b.
            assert_eq!((r.n_a, r.n_b), (a.len(), a.len()));
            let expected = if key == "ttest_rel" {
                &case["t"]
            } else {
                &case["statistic"]
            };
            match num(expected) {
                Some(s) if s.is_finite() => {
                    assert!(r.reason.is_none(), "{name}: {:?}", r.reason);
                    let st = r.statistic.unwrap();
                    assert!((st - s).abs() <= 1e-10 * s.abs(), "{name}: {st} vs {s}");
                    let p = r.p.unwrap();
                    let ps = num(&case["p"]).unwrap();
                    assert!(
                        (p - ps).abs() <= 1e-10 * ps + 1e-12,
                        "{name}: p {p} vs {ps}"
                    );
                }
                _ => assert!(r.p.is_none() && r.reason.is_some(), "{name}"),
            }
            if !a.is_empty() {
                // numpy mean of a − b (scipy's ttest_rel mean difference)
                let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
                let m = d.iter().sum::<f64>() / d.len() as f64;
                assert!((r.mean_diff.unwrap() - m).abs() <= 1e-12 * m.abs().max(1.0));
            }
            assert_eq!(r.note.is_some(), a.len() < 5, "{name}");
        }
    }
    for case in cases(&exp, "mannwhitneyu") {
        let (a, b) = (floats(&case["a"]), floats(&case["b"]));
        let r = compare(ComparisonTest::MannWhitney, &a, &b);
        assert_eq!((r.n_a, r.n_b, r.n_pairs), (a.len(), b.len(), None));
        assert_eq!(r.statistic, num(&case["statistic"]), "{}", name(case));
        assert_eq!(r.p_method.as_deref(), case["method"].as_str());
    }
    // Student and Welch as ttest_ind.
    let (a, b) = ([12.0, 14.0, 11.0, 15.0, 13.0], [9.0, 10.0, 8.5, 11.0]);
    for (test, v) in [
        (ComparisonTest::Student, Variance::Pooled),
        (ComparisonTest::Welch, Variance::Welch),
    ] {
        let r = compare(test, &a, &b);
        let t = ttest_ind(&a, &b, v).unwrap();
        assert_eq!(
            (r.statistic, r.t(), r.df, r.p),
            (Some(t.t()), Some(t.t()), Some(t.df()), Some(t.p()))
        );
        assert_eq!(
            (r.ci_low, r.ci_high, r.mean_diff, r.hedges_g),
            (
                Some(t.ci().low()),
                Some(t.ci().high()),
                Some(t.mean_diff()),
                Some(t.hedges_g())
            )
        );
        assert_eq!(r.note.as_deref(), Some("n < 5: 4 in group b"));
    }
    for test in ComparisonTest::ALL {
        assert_eq!(test.name().parse::<ComparisonTest>(), Ok(test));
        assert_eq!(serde_json::to_value(test).unwrap(), test.name());
    }
    assert!("t_test".parse::<ComparisonTest>().is_err());
}

// ------------------------------------------------------------------ not computable

#[test]
fn not_computable_never_nan_never_panic() {
    let nan = [1.0, f64::NAN, 3.0];
    let ok = [1.0, 2.0, 4.0];
    assert!(matches!(
        ttest_rel(&nan, &ok),
        Err(NotComputable::NonFinite {
            what: Input::A,
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        wilcoxon(&ok, &nan),
        Err(NotComputable::NonFinite {
            what: Input::B,
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        mann_whitney_u(&nan, &ok),
        Err(NotComputable::NonFinite {
            what: Input::GroupA,
            ..
        })
    ));
    assert!(matches!(
        pearson(&ok, &[1.0, f64::INFINITY, 2.0]),
        Err(NotComputable::NonFinite { what: Input::Y, .. })
    ));
    assert_eq!(
        ttest_rel(&[1.0, 2.0, 3.0], &[1.0, 2.0]),
        Err(NotComputable::PairLengthMismatch { a: 3, b: 2 })
    );
    assert_eq!(
        wilcoxon(&[1.0, 2.0, 3.0], &[1.0, 2.0]),
        Err(NotComputable::PairLengthMismatch { a: 3, b: 2 })
    );
    // Differences overflowing f64 are caught too.
    assert!(matches!(
        ttest_rel(&[f64::MAX, 0.0], &[-f64::MAX, 1.0]),
        Err(NotComputable::NonFinite {
            what: Input::Differences,
            ..
        })
    ));
    // The records serialise nulls with the reason.
    let rec = WilcoxonRecord::compute(&[2.0, 3.0, 4.0], &[2.0, 3.0, 4.0]);
    let json = serde_json::to_value(&rec).unwrap();
    assert_eq!(json["p"], Value::Null);
    assert_eq!(
        json["reason"],
        "all 3 differences are zero: no signed ranks"
    );
    assert_eq!(json["test"], "wilcoxon");
    let rec = PairedTTestRecord::compute(&[1.0], &[2.0]);
    assert_eq!(
        rec.reason.as_deref(),
        Some("too few pairs: n = 1, at least 2 needed")
    );
    assert_eq!(rec.note.as_deref(), Some("n < 5: 1 pair"));
    let rec = MannWhitneyRecord::compute(&[1.0, 2.0, 3.0], &[4.0, 5.0]);
    assert_eq!(
        rec.note.as_deref(),
        Some("n < 5: 3 in group a, 2 in group b; the smallest possible two-sided p is 0.2")
    );
    let rec = WilcoxonRecord::compute(&[1.0, 2.0, 3.0, 4.0], &[0.0, 0.5, 1.0, 1.25]);
    assert_eq!(
        rec.note.as_deref(),
        Some("n < 5: 4 pairs; the smallest possible two-sided p is 0.125")
    );
    assert_eq!(rec.p, Some(0.125)); // all four differences positive: 2/2^4
    assert_eq!(
        serde_json::to_value(&rec).unwrap()["method"],
        Value::from("exact")
    );
}

// ------------------------------------------------------------------ properties

fn sample(n: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    // Values on a 0.5 grid, so ties and zero differences are common.
    prop::collection::vec((-20i32..20).prop_map(|v| v as f64 * 0.5), n)
}

fn pairs(n: std::ops::Range<usize>) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    n.prop_flat_map(|n| (sample(n..n + 1), sample(n..n + 1)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn wilcoxon_symmetric_under_swap((a, b) in pairs(2..70)) {
        match (wilcoxon(&a, &b), wilcoxon(&b, &a)) {
            (Ok(w), Ok(s)) => {
                prop_assert_eq!(w.statistic(), s.statistic());
                prop_assert_eq!(w.w_plus(), s.w_minus());
                prop_assert_eq!(w.method(), s.method());
                prop_assert!((w.p() - s.p()).abs() <= 1e-15 * w.p().max(1e-300));
                prop_assert!((0.0..=1.0).contains(&w.p()));
                let m = w.n_ranked() as f64;
                prop_assert_eq!(w.w_plus() + w.w_minus(), m * (m + 1.0) / 2.0);
            }
            (Err(e), Err(f)) => prop_assert_eq!(e, f),
            (x, y) => prop_assert!(false, "swap changed computability: {:?} {:?}", x, y),
        }
    }

    #[test]
    fn mann_whitney_u_a_plus_u_b_is_na_nb(a in sample(1..40), b in sample(1..40)) {
        if let Ok(u) = mann_whitney_u(&a, &b) {
            prop_assert_eq!(u.u_a() + u.u_b(), (a.len() * b.len()) as f64);
            let s = mann_whitney_u(&b, &a).unwrap();
            prop_assert_eq!(s.u_a(), u.u_b());
            prop_assert_eq!(s.method(), u.method());
            prop_assert!((u.p() - s.p()).abs() <= 1e-15 * u.p().max(1e-300));
            prop_assert!((0.0..=1.0).contains(&u.p()));
        }
    }

    #[test]
    fn paired_t_flips_sign_on_swap((a, b) in pairs(2..60)) {
        if let Ok(t) = ttest_rel(&a, &b) {
            let s = ttest_rel(&b, &a).unwrap();
            prop_assert!((t.t() + s.t()).abs() <= 1e-12 * t.t().abs().max(1.0));
            prop_assert!((t.mean_diff() + s.mean_diff()).abs() <= 1e-12 * t.mean_diff().abs().max(1.0));
            prop_assert!((t.p() - s.p()).abs() <= 1e-12 * t.p());
            prop_assert!(t.ci().low() <= t.mean_diff() && t.mean_diff() <= t.ci().high());
            prop_assert!((0.0..=1.0).contains(&t.p()));
        }
    }

    #[test]
    fn pearson_in_unit_interval((x, y) in pairs(3..80)) {
        if let Ok(r) = pearson(&x, &y) {
            prop_assert!((-1.0..=1.0).contains(&r.r()));
            prop_assert!((0.0..=1.0).contains(&r.p()));
            if let Ok(ci) = r.ci() {
                prop_assert!(-1.0 <= ci.low() && ci.low() <= r.r() && r.r() <= ci.high() && ci.high() <= 1.0);
            }
            let s = pearson(&y, &x).unwrap();
            prop_assert!((r.r() - s.r()).abs() <= 1e-14);
        }
    }

    #[test]
    fn spearman_auto_exact_iff_small_and_untied(
        (x, y) in (3usize..14).prop_flat_map(|n| (
            prop::collection::vec(-1000i32..1000, n),
            prop::collection::vec(-1000i32..1000, n),
        ))
    ) {
        let x: Vec<f64> = x.into_iter().map(f64::from).collect();
        let y: Vec<f64> = y.into_iter().map(f64::from).collect();
        if let Ok(s) = spearman(&x, &y, PValue::Auto) {
            let untied = |v: &[f64]| {
                let mut w = v.to_vec();
                w.sort_by(f64::total_cmp);
                w.windows(2).all(|p| p[0] != p[1])
            };
            let expect_exact = x.len() <= 10 && untied(&x) && untied(&y);
            prop_assert_eq!(s.p_method() == PMethod::Enumeration, expect_exact);
            prop_assert!((0.0..=1.0).contains(&s.p()));
        }
    }
}

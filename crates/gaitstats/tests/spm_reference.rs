//! gaitstats::stats::spm against spm1d 0.4.55.
//!
//! Inputs and expected values: `tests/reference/spm_expected.json`, written by
//! `tests/reference/spm_reference.py` (spm1d, numpy, scipy and Python versions are
//! recorded in the JSON's `versions`; inputs from numpy `default_rng(20080301)`,
//! rounded to 6 decimals). Every expected number is spm1d's own output for the
//! case: `spm.z`, `spm.df`, `spm.fwhm`, `spm.resels`, and from
//! `spm.inference(alpha, two_tailed, interp=True)` `zstar` and each cluster's
//! `endpoints`, `P`, `csign`; for permutations `spm1d.stats.nonparam.*` with
//! `iterations=-1` (every permutation).
//!
//! Tolerances (`gaitstats::stats::prec`): t and df 1e-10 relative, FWHM 1e-8
//! relative, t* and cluster p 1e-6 relative (p below 1e-10: 1e-12 absolute),
//! cluster ends 1e-6 % of the cycle; permutation t* 1e-10 relative and cluster p
//! to 1e-12 (they are counts over the same permutations). Each test prints the
//! largest error it saw (`cargo test -- --nocapture`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use gaitstats::stats::prec::{
    P_ABSOLUTE, P_SMALL, SPM_ENDPOINT_PCT, SPM_FWHM_RELATIVE, SPM_P_RELATIVE,
    SPM_THRESHOLD_RELATIVE, SPM_T_RELATIVE,
};
use gaitstats::stats::spm::{Method, SpmDesign, SpmInference, SpmPermutations, SpmT, Tails};
use gaitstats::stats::{Alpha, Curves, Variance};
use serde_json::Value;

fn expected() -> Value {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference/spm_expected.json");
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

/// The SPM{t} of a case's design and inputs.
fn spm_of(case: &Value) -> SpmT {
    let inputs = &case["inputs"];
    let welch = case["welch"].as_bool().unwrap_or(false);
    let r = match case["design"].as_str().unwrap() {
        "two_sample" => SpmT::two_sample(
            &curves(&inputs["a"]),
            &curves(&inputs["b"]),
            if welch {
                Variance::Welch
            } else {
                Variance::Pooled
            },
        ),
        "paired" => SpmT::paired(&curves(&inputs["a"]), &curves(&inputs["b"])),
        "one_sample" => {
            let mu = inputs.get("mu").map(floats);
            SpmT::one_sample(&curves(&inputs["y"]), mu.as_deref())
        }
        "regression" => SpmT::regression(&curves(&inputs["y"]), &floats(&inputs["x"])),
        d => panic!("unknown design {d}"),
    };
    r.unwrap_or_else(|e| panic!("{}: {e}", case["name"]))
}

/// Largest error per quantity.
#[derive(Default)]
struct Errors(BTreeMap<&'static str, f64>);

impl Errors {
    fn rel(&mut self, what: &'static str, case: &str, actual: f64, expected: f64, tol: f64) {
        let err = if actual == expected {
            0.0
        } else {
            (actual - expected).abs() / expected.abs()
        };
        let e = self.0.entry(what).or_insert(0.0);
        *e = e.max(err);
        assert!(
            err <= tol,
            "{case}: {what} = {actual:e}, spm1d {expected:e} (relative error {err:e} > {tol:e})"
        );
    }
    fn abs(&mut self, what: &'static str, case: &str, actual: f64, expected: f64, tol: f64) {
        let err = (actual - expected).abs();
        let e = self.0.entry(what).or_insert(0.0);
        *e = e.max(err);
        assert!(
            err <= tol,
            "{case}: {what} = {actual}, spm1d {expected} (error {err:e} > {tol:e})"
        );
    }
    fn p(&mut self, what: &'static str, case: &str, actual: f64, expected: f64) {
        if expected < P_SMALL {
            self.abs(
                "cluster p below 1e-10 (abs.)",
                case,
                actual,
                expected,
                P_ABSOLUTE,
            );
        } else {
            self.rel(what, case, actual, expected, SPM_P_RELATIVE);
        }
    }
    fn print(&self, title: &str) {
        println!("{title}: largest errors");
        for (k, v) in &self.0 {
            println!("  {k:32} {v:.2e}");
        }
    }
}

fn tails_of(inf: &Value) -> Tails {
    if inf["two_tailed"].as_bool().unwrap() {
        Tails::Two
    } else {
        Tails::One
    }
}

fn check_clusters(errs: &mut Errors, case: &str, got: &SpmInference, want: &Value, perm: bool) {
    let want = want["clusters"].as_array().unwrap();
    assert_eq!(
        got.clusters().len(),
        want.len(),
        "{case}: {} clusters, spm1d {} ({:?})",
        got.clusters().len(),
        want.len(),
        got.clusters()
    );
    for (c, w) in got.clusters().iter().zip(want) {
        assert_eq!(
            i64::from(c.sign()),
            w["sign"].as_i64().unwrap(),
            "{case}: cluster sign"
        );
        // spm1d's node axis 0..100 is % of the cycle on 101 samples.
        errs.abs(
            "cluster start (%)",
            case,
            c.start_pct(),
            w["start"].as_f64().unwrap(),
            SPM_ENDPOINT_PCT,
        );
        errs.abs(
            "cluster end (%)",
            case,
            c.end_pct(),
            w["end"].as_f64().unwrap(),
            SPM_ENDPOINT_PCT,
        );
        errs.abs(
            "cluster extent (%)",
            case,
            c.extent_pct(),
            w["extent"].as_f64().unwrap(),
            SPM_ENDPOINT_PCT,
        );
        let p = w["p"].as_f64().unwrap();
        if perm {
            errs.abs("permutation cluster p", case, c.p(), p, 1e-12);
            errs.rel(
                "permutation cluster integral",
                case,
                c.metric().unwrap(),
                w["metric"].as_f64().unwrap(),
                SPM_THRESHOLD_RELATIVE,
            );
        } else {
            errs.p("cluster p", case, c.p(), p);
            errs.rel(
                "cluster height",
                case,
                c.height(),
                w["height"].as_f64().unwrap(),
                SPM_THRESHOLD_RELATIVE,
            );
            if let Some(n) = w.get("nodes") {
                assert_eq!(
                    c.samples() as u64,
                    n.as_u64().unwrap(),
                    "{case}: samples in cluster"
                );
            }
        }
    }
}

#[test]
fn spm_t_and_rft_inference_equal_spm1d() {
    let exp = expected();
    assert_eq!(exp["versions"]["spm1d"], "0.4.55");
    let cases = exp["cases"].as_array().unwrap();
    assert!(cases.len() >= 20, "{} cases", cases.len());
    let mut errs = Errors::default();
    let mut designs = std::collections::BTreeSet::new();
    let (mut touching_start, mut touching_end, mut single, mut none, mut welch) = (0, 0, 0, 0, 0);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let spm = spm_of(case);
        designs.insert(spm.design().name());
        welch += usize::from(spm.variance() == Variance::Welch);
        let t = floats(&case["t"]);
        assert_eq!(spm.t().len(), t.len());
        for (a, e) in spm.t().iter().zip(&t) {
            errs.rel("t", name, *a, *e, SPM_T_RELATIVE);
        }
        let df = floats(&case["df"]);
        errs.rel("df", name, spm.df(), df[1], SPM_T_RELATIVE);
        errs.rel(
            "fwhm",
            name,
            spm.fwhm(),
            case["fwhm"].as_f64().unwrap(),
            SPM_FWHM_RELATIVE,
        );
        let resels = floats(&case["resels"]);
        assert_eq!(spm.resels()[0], resels[0]);
        errs.rel(
            "resels",
            name,
            spm.resels()[1],
            resels[1],
            SPM_FWHM_RELATIVE,
        );
        for inf in case["rft"].as_array().unwrap() {
            let alpha = Alpha::new(inf["alpha"].as_f64().unwrap()).unwrap();
            let got = spm.rft(alpha, tails_of(inf)).unwrap();
            assert_eq!(got.method(), Method::Rft);
            errs.rel(
                "threshold t*",
                name,
                got.threshold(),
                inf["threshold"].as_f64().unwrap(),
                SPM_THRESHOLD_RELATIVE,
            );
            check_clusters(&mut errs, name, &got, inf, false);
            for c in got.clusters() {
                touching_start += usize::from(c.start() == 0.0);
                touching_end += usize::from(c.end() == 100.0);
                single += usize::from(c.samples() == 1);
            }
            none += usize::from(got.clusters().is_empty());
        }
        let record = spm.rft(Alpha::default(), Tails::Two).unwrap().record();
        assert_eq!(record.df, Some([1.0, spm.df()]));
    }
    // The data sets cover what the issue lists.
    assert_eq!(designs.len(), 4, "{designs:?}");
    assert!(welch >= 3 && touching_start > 0 && touching_end > 0 && single > 0 && none > 0);
    errs.print("RFT");
}

#[test]
fn exhaustive_permutation_inference_equals_spm1d() {
    let exp = expected();
    let mut errs = Errors::default();
    for case in exp["permutation"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let spm = spm_of(case);
        for (a, e) in spm.t().iter().zip(floats(&case["t"])) {
            errs.rel("t", name, *a, e, SPM_T_RELATIVE);
        }
        for inf in case["inference"].as_array().unwrap() {
            let alpha = Alpha::new(inf["alpha"].as_f64().unwrap()).unwrap();
            let tails = tails_of(inf);
            let total = inf["permutations"].as_u64().unwrap();
            let got = spm
                .permutation(alpha, tails, SpmPermutations::default())
                .unwrap();
            assert_eq!(got.method(), Method::Permutation);
            if total <= 10_000 {
                assert_eq!(got.permutations(), Some(total), "{name}");
                assert_eq!(got.exhaustive(), Some(true), "{name}");
                errs.rel(
                    "permutation t*",
                    name,
                    got.threshold(),
                    inf["threshold"].as_f64().unwrap(),
                    SPM_T_RELATIVE,
                );
                check_clusters(&mut errs, name, &got, inf, true);
            } else {
                // 12,870 relabellings: spm1d enumerated them (force_iterations); we
                // draw 10,000 at random. t* within 2 %, each p within 4.5 binomial
                // standard errors of the enumeration's, the clusters the same.
                assert_eq!(got.exhaustive(), Some(false), "{name}");
                assert_eq!(got.permutations(), Some(10_000));
                assert_eq!(got.seed(), Some(20_080_301));
                let t_ref = inf["threshold"].as_f64().unwrap();
                errs.rel("Monte-Carlo t*", name, got.threshold(), t_ref, 0.02);
                let want = inf["clusters"].as_array().unwrap();
                assert_eq!(got.clusters().len(), want.len());
                for (c, w) in got.clusters().iter().zip(want) {
                    let p = w["p"].as_f64().unwrap();
                    let se = (p * (1.0 - p) / 10_000.0).sqrt();
                    assert!(
                        (c.p() - p).abs() <= 4.5 * se + 1e-4,
                        "{name}: p {} vs {p}",
                        c.p()
                    );
                    errs.abs(
                        "Monte-Carlo cluster start (%)",
                        name,
                        c.start_pct(),
                        w["start"].as_f64().unwrap(),
                        0.5,
                    );
                }
            }
        }
    }
    errs.print("permutation");
}

#[test]
fn monte_carlo_is_seeded() {
    let exp = expected();
    let case = exp["permutation"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "mc_ts_8_8")
        .unwrap();
    let spm = spm_of(case);
    let run = |seed| {
        spm.permutation(
            Alpha::default(),
            Tails::Two,
            SpmPermutations::new(2_000, seed).unwrap(),
        )
        .unwrap()
    };
    let (a, b, c) = (run(1), run(1), run(2));
    assert_eq!(a.threshold(), b.threshold());
    assert_ne!(a.threshold(), c.threshold());
    assert_eq!(a.permutations(), Some(2_000));
    assert_eq!(a.seed(), Some(1));
}

#[test]
fn swapping_groups_flips_t_and_keeps_the_inference() {
    let exp = expected();
    let case = &exp["cases"].as_array().unwrap()[1];
    let a = curves(&case["inputs"]["a"]);
    let b = curves(&case["inputs"]["b"]);
    let ab = SpmT::two_sample(&a, &b, Variance::Pooled).unwrap();
    let ba = SpmT::two_sample(&b, &a, Variance::Pooled).unwrap();
    // Group means are summed in another order when swapped: equal to rounding.
    for (x, y) in ab.t().iter().zip(ba.t()) {
        approx::assert_relative_eq!(*x, -*y, max_relative = 1e-12);
    }
    approx::assert_relative_eq!(ab.fwhm(), ba.fwhm(), max_relative = 1e-12);
    let (i, j) = (
        ab.rft(Alpha::default(), Tails::Two).unwrap(),
        ba.rft(Alpha::default(), Tails::Two).unwrap(),
    );
    approx::assert_relative_eq!(i.threshold(), j.threshold(), max_relative = 1e-12);
    assert_eq!(i.clusters().len(), j.clusters().len());
    assert_eq!(ab.design(), SpmDesign::TwoSample);
}

#[test]
fn degenerate_data_are_not_computable() {
    let flat = Curves::new(vec![vec![1.0, 2.0, 3.0], vec![1.0, 2.5, 3.5]], 3).unwrap();
    let other = Curves::new(vec![vec![0.0, 2.0, 3.0], vec![1.0, 1.0, 1.0]], 3).unwrap();
    let e = SpmT::two_sample(&flat, &other, Variance::Pooled).unwrap_err();
    assert_eq!(
        e.to_string(),
        "zero variance in group a at sample 0: every curve has the same value there"
    );
    let one = Curves::new(vec![vec![0.0, 2.0, 3.0]], 3).unwrap();
    assert!(SpmT::two_sample(&one, &other, Variance::Pooled)
        .unwrap_err()
        .to_string()
        .starts_with("too few observations in group a"));
    assert!(SpmT::regression(&other, &[1.0, 1.0]).is_err());
    // 2 curves: 2² = 4 sign flips cannot reach α = 0.05.
    let y = Curves::new(vec![vec![0.0, 2.0, 3.0], vec![1.0, 1.0, 1.5]], 3).unwrap();
    let spm = SpmT::one_sample(&y, None).unwrap();
    let e = spm
        .permutation(Alpha::default(), Tails::Two, SpmPermutations::default())
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "only 4 permutations: alpha = 0.05 needs at least 20"
    );
}

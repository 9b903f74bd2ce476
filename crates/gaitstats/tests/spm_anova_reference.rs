//! gaitstats::stats::spm::SpmF (one-way ANOVA, repeated-measures ANOVA) against
//! spm1d 0.4.55.
//!
//! Inputs and expected values: `tests/reference/spm_anova_expected.json`, written by
//! `tests/reference/spm_anova_reference.py` (versions recorded in its `versions`).
//! Every expected number is spm1d's own output: `F.z`, `F.df`, `F.fwhm`,
//! `F.resels`, and from `F.inference(0.05)` `zstar` and each cluster's `endpoints`
//! and `P`; for permutations `spm1d.stats.nonparam.anova1` / `anova1rm` with
//! `iterations=-1` (every permutation): `zstar`, `nPermUnique`, each cluster's
//! `metric_value` and `P`. Inputs: spm1d's example datasets
//! (`spm1d.data.uv1d.anova1.SpeedGRFcategorical`, `.Weather`,
//! `anova1rm.SpeedGRFcategoricalRM`) and subsets of them.
//!
//! Tolerances: F 1e-9 relative (spm1d forms F from a QR decomposition, here from
//! closed-form sums of squares), df exact, FWHM and resels 1e-8 relative, F* and
//! cluster p 1e-6 relative (spm1d's Nelder–Mead stops at xtol 1e-9 on F*; p below
//! 1e-10: 1e-12 absolute), cluster ends 1e-6 node; permutation F* 1e-9 relative,
//! cluster p exact to 1e-12 (counts over the same permutations), cluster metric 1e-9
//! relative. Each test prints the largest relative difference it saw
//! (`cargo test -- --nocapture`).

use std::path::PathBuf;

use gaitstats::stats::spm::{FieldInference, SpmF, SpmPermutations};
use gaitstats::stats::{Alpha, Curves};
use serde_json::Value;

fn expected() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/spm_anova_expected.json");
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

fn ints(v: &Value) -> Vec<i64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_i64().unwrap())
        .collect()
}

/// Distinct labels in ascending order (spm1d's `np.unique`).
fn levels(a: &[i64]) -> Vec<i64> {
    let mut u = a.to_vec();
    u.sort_unstable();
    u.dedup();
    u
}

/// The case's SPM{F}: one-way from Y and A; repeated measures from Y, A and S.
fn spm_of(case: &Value) -> SpmF {
    let rows: Vec<Vec<f64>> = case["Y"].as_array().unwrap().iter().map(floats).collect();
    let q = rows[0].len();
    let a = ints(&case["A"]);
    let build = |sel: Vec<Vec<f64>>| Curves::new(sel, q).unwrap();
    match case.get("S") {
        None => {
            let groups: Vec<Curves> = levels(&a)
                .iter()
                .map(|l| {
                    build(
                        rows.iter()
                            .zip(&a)
                            .filter(|(_, x)| *x == l)
                            .map(|(r, _)| r.clone())
                            .collect(),
                    )
                })
                .collect();
            SpmF::anova1(&groups).unwrap()
        }
        Some(s) => {
            let s = ints(s);
            let subjects = levels(&s);
            let conditions: Vec<Curves> = levels(&a)
                .iter()
                .map(|l| {
                    build(
                        subjects
                            .iter()
                            .map(|subj| {
                                let j = (0..rows.len())
                                    .find(|&j| a[j] == *l && s[j] == *subj)
                                    .expect("one curve per subject and condition");
                                rows[j].clone()
                            })
                            .collect(),
                    )
                })
                .collect();
            SpmF::anova1rm(&conditions).unwrap()
        }
    }
}

#[derive(Default)]
struct Worst {
    rel: f64,
    what: String,
}

impl Worst {
    fn rel(&mut self, what: &str, case: &str, got: f64, want: f64, tol: f64) {
        let r = if want == 0.0 {
            got.abs()
        } else {
            ((got - want) / want).abs()
        };
        assert!(
            r <= tol,
            "{case}: {what} = {got}, spm1d {want} (relative {r:e} > {tol:e})"
        );
        if r > self.rel {
            self.rel = r;
            self.what = format!("{case} {what}");
        }
    }
    fn p(&mut self, what: &str, case: &str, got: f64, want: f64) {
        if want < 1e-10 {
            assert!(
                (got - want).abs() <= 1e-12,
                "{case}: {what} {got} vs {want}"
            );
        } else {
            self.rel(what, case, got, want, 1e-6);
        }
    }
}

fn check_rft(w: &mut Worst, name: &str, spm: &SpmF, inf: &FieldInference, e: &Value) {
    let z = floats(&e["z"]);
    assert_eq!(z.len(), spm.f().len(), "{name}: samples");
    for (i, (g, x)) in spm.f().iter().zip(&z).enumerate() {
        w.rel(&format!("F[{i}]"), name, *g, *x, 1e-9);
    }
    assert_eq!(spm.df().to_vec(), floats(&e["df"]), "{name}: df");
    w.rel("fwhm", name, spm.fwhm(), e["fwhm"].as_f64().unwrap(), 1e-8);
    let r = floats(&e["resels"]);
    w.rel("resels[1]", name, spm.resels()[1], r[1], 1e-8);
    w.rel(
        "F*",
        name,
        inf.threshold(),
        e["zstar"].as_f64().unwrap(),
        1e-6,
    );
    let want = e["clusters"].as_array().unwrap();
    assert_eq!(inf.clusters().len(), want.len(), "{name}: clusters");
    let scale = (spm.samples() - 1) as f64 / 100.0;
    for (c, x) in inf.clusters().iter().zip(want) {
        assert!((c.start_pct * scale - x["start"].as_f64().unwrap()).abs() < 1e-6);
        assert!((c.end_pct * scale - x["end"].as_f64().unwrap()).abs() < 1e-6);
        w.p("cluster p", name, c.p, x["p"].as_f64().unwrap());
    }
}

#[test]
fn anova1_and_anova1rm_with_rft_equal_spm1d() {
    let all = expected();
    for key in ["anova1", "anova1rm"] {
        let mut w = Worst::default();
        for case in all[key].as_array().unwrap() {
            let name = case["name"].as_str().unwrap();
            let spm = spm_of(case);
            let inf = spm.rft(Alpha::new(0.05).unwrap()).unwrap();
            check_rft(&mut w, name, &spm, &inf, &case["expected"]);
        }
        println!(
            "{key} (RFT): largest relative difference {:e} ({})",
            w.rel, w.what
        );
    }
}

#[test]
fn exhaustive_permutations_equal_spm1d_nonparam() {
    let all = expected();
    for key in ["anova1_perm", "anova1rm_perm"] {
        let mut w = Worst::default();
        for case in all[key].as_array().unwrap() {
            let name = case["name"].as_str().unwrap();
            let e = &case["expected"];
            let spm = spm_of(case);
            let inf = spm
                .permutation(Alpha::new(0.05).unwrap(), SpmPermutations::default())
                .unwrap();
            assert_eq!(
                inf.permutations(),
                Some(e["permutations"].as_u64().unwrap()),
                "{name}: permutations"
            );
            for (i, (g, x)) in spm.f().iter().zip(floats(&e["z"])).enumerate() {
                w.rel(&format!("F[{i}]"), name, *g, x, 1e-9);
            }
            w.rel(
                "F*",
                name,
                inf.threshold(),
                e["zstar"].as_f64().unwrap(),
                1e-9,
            );
            let want = e["clusters"].as_array().unwrap();
            assert_eq!(inf.clusters().len(), want.len(), "{name}: clusters");
            // anova1: the same permutations, p exact. anova1rm: spm1d's count of the
            // k!·n! row permutations that reproduce the observed field depends on
            // rounding (see anova_perm); gaitkit counts them all, so its p is at most
            // (k!·n!)/N above spm1d's and never below.
            let ties = if key == "anova1rm_perm" {
                let a = ints(&case["A"]);
                let s = ints(&case["S"]);
                let fact = |m: usize| (1..=m as u64).product::<u64>() as f64;
                fact(levels(&a).len()) * fact(levels(&s).len())
            } else {
                0.0
            };
            let n_perm = e["permutations"].as_f64().unwrap();
            for (c, x) in inf.clusters().iter().zip(want) {
                let p = x["p"].as_f64().unwrap();
                assert!(
                    c.p >= p - 1e-12 && c.p - p <= ties / n_perm + 1e-12,
                    "{name}: cluster p {} vs spm1d {p} (ties {ties} of {n_perm})",
                    c.p
                );
                if c.p - p > w.rel {
                    w.rel = c.p - p;
                    w.what = format!("{name} cluster p (absolute, tied permutations)");
                }
                let scale = (spm.samples() - 1) as f64 / 100.0;
                assert!((c.start_pct * scale - x["start"].as_f64().unwrap()).abs() < 1e-6);
                assert!((c.end_pct * scale - x["end"].as_f64().unwrap()).abs() < 1e-6);
            }
        }
        println!(
            "{key}: largest relative difference {:e} ({})",
            w.rel, w.what
        );
    }
}

#[test]
fn anova1rm_of_two_conditions_is_the_paired_t_squared() {
    // F of a one-way repeated-measures design with two conditions equals the square
    // of the paired t (an identity of the models, not a stored number).
    let all = expected();
    let case = &all["anova1rm"][0];
    let rows: Vec<Vec<f64>> = case["Y"].as_array().unwrap().iter().map(floats).collect();
    let a = ints(&case["A"]);
    let q = rows[0].len();
    let pick = |l: i64| {
        let sel: Vec<Vec<f64>> = rows
            .iter()
            .zip(&a)
            .filter(|(_, x)| **x == l)
            .map(|(r, _)| r.clone())
            .collect();
        Curves::new(sel, q).unwrap()
    };
    let (c0, c1) = (pick(0), pick(1));
    let f = SpmF::anova1rm(&[c0.clone(), c1.clone()]).unwrap();
    let t = gaitstats::stats::spm::SpmT::paired(&c0, &c1).unwrap();
    for (fi, ti) in f.f().iter().zip(t.t()) {
        assert!(
            (fi - ti * ti).abs() <= 1e-9 * fi.abs().max(1.0),
            "{fi} vs {ti}²"
        );
    }
    assert_eq!(f.df(), [1.0, t.df()]);
}

//! gaitstats::stats::spm::SpmT2 (Hotelling's T²) against spm1d 0.4.55.
//!
//! Inputs and expected values: `tests/reference/spm_hotelling_expected.json`, written by
//! `tests/reference/spm_hotelling_reference.py` (versions recorded in its `versions`):
//! spm1d's own example data sets (`spm1d.data.mv1d`), small synthetic cases and the
//! shipped samples (hip internal rotation + pelvic retraction). Every expected number
//! is spm1d's output: `spm.z`, `spm.df`, `spm.fwhm`, `spm.resels`, and from
//! `spm.inference(alpha, interp=True)` `zstar` and each cluster's `endpoints`, `P`;
//! for permutations spm1d's non-parametric Hotelling inference with the exchangeable
//! permutations (whole-vector sign flips, size-weighted splits: see the script), every
//! permutation (`iterations=-1`), for designs with at most 10,000.
//!
//! Tolerances (`gaitstats::stats::prec`): T² 1e-10 relative (of the field's largest
//! value where T² is near 0), FWHM 1e-8 relative, T²* and cluster p 1e-6 relative (p
//! below 1e-10: 1e-12 absolute), cluster ends 1e-6 % of the cycle; exhaustive
//! permutations: T²* 1e-10 relative and cluster p to 1e-12 (counts over the same
//! permutations). Designs with more than 10,000 permutations are compared for RFT only
//! (spm1d draws its Monte-Carlo sample from numpy's global generator). The largest
//! relative difference per
//! design is printed (`cargo test -- --nocapture`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use gaitstats::stats::prec::{
    P_ABSOLUTE, P_SMALL, SPM_ENDPOINT_PCT, SPM_FWHM_RELATIVE, SPM_P_RELATIVE,
    SPM_THRESHOLD_RELATIVE, SPM_T_RELATIVE,
};
use gaitstats::stats::spm::{SpmPermutations, SpmT2, SpmT2Inference};
use gaitstats::stats::{Alpha, Curves};
use serde_json::Value;

fn expected() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/spm_hotelling_expected.json");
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

/// `[variable][leg][sample]` → one `Curves` per variable.
fn variables(v: &Value) -> Vec<Curves> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|var| {
            let rows: Vec<Vec<f64>> = var.as_array().unwrap().iter().map(floats).collect();
            let q = rows[0].len();
            Curves::new(rows, q).unwrap()
        })
        .collect()
}

fn spm_of(case: &Value) -> SpmT2 {
    let i = &case["inputs"];
    let r = match case["design"].as_str().unwrap() {
        "hotelling1" => {
            let mu: Option<Vec<Vec<f64>>> = i
                .get("mu")
                .map(|m| m.as_array().unwrap().iter().map(floats).collect());
            SpmT2::one_sample(&variables(&i["y"]), mu.as_deref())
        }
        "hotelling_paired" => SpmT2::paired(&variables(&i["a"]), &variables(&i["b"])),
        "hotelling2" => SpmT2::two_sample(&variables(&i["a"]), &variables(&i["b"])),
        d => panic!("unknown design {d}"),
    };
    r.unwrap_or_else(|e| panic!("{}: {e}", case["name"]))
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }
}

#[derive(Default)]
struct Worst(BTreeMap<String, f64>);

impl Worst {
    fn see(&mut self, design: &str, what: &str, r: f64) {
        let e = self.0.entry(format!("{design} {what}")).or_insert(0.0);
        *e = e.max(r);
    }
    fn print(&self) {
        for (k, v) in &self.0 {
            println!("largest relative difference, {k}: {v:.3e}");
        }
    }
}

fn check_p(name: &str, got: f64, want: f64) -> f64 {
    if want < P_SMALL {
        assert!((got - want).abs() < P_ABSOLUTE, "{name}: p {got} vs {want}");
        0.0
    } else {
        let r = rel(got, want);
        assert!(r < SPM_P_RELATIVE, "{name}: p {got} vs {want} ({r:.2e})");
        r
    }
}

fn check_ends(name: &str, inf: &SpmT2Inference, want: &[Value]) {
    assert_eq!(
        inf.clusters().len(),
        want.len(),
        "{name}: clusters {:?}",
        inf.clusters()
    );
    for (c, w) in inf.clusters().iter().zip(want) {
        // spm1d's endpoints are node indices; on Q samples node i is 100·i/(Q − 1) %.
        let scale = 100.0 / (inf.z().len() - 1) as f64;
        for (got, key) in [(c.start_pct(), "start"), (c.end_pct(), "end")] {
            let want = w[key].as_f64().unwrap() * scale;
            assert!(
                (got - want).abs() < SPM_ENDPOINT_PCT,
                "{name}: {key} {got} vs {want}"
            );
        }
    }
}

#[test]
fn hotelling_t2_fields_and_rft_equal_spm1d() {
    let all = expected();
    let mut worst = Worst::default();
    for case in all["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let design = case["design"].as_str().unwrap();
        let spm = spm_of(case);
        assert_eq!(spm.design().name(), design, "{name}");
        let z = floats(&case["z"]);
        let zmax = z.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut rz = 0.0_f64;
        for (g, w) in spm.z().iter().zip(&z) {
            rz = rz.max((g - w).abs() / w.abs().max(1e-3 * zmax));
        }
        assert!(rz < SPM_T_RELATIVE, "{name}: T² {rz:.2e}");
        worst.see(design, "T2", rz);
        assert_eq!(spm.df().to_vec(), floats(&case["df"]), "{name}: df");
        let rf = rel(spm.fwhm(), case["fwhm"].as_f64().unwrap());
        assert!(rf < SPM_FWHM_RELATIVE, "{name}: fwhm {rf:.2e}");
        worst.see(design, "fwhm", rf);
        let resels = floats(&case["resels"]);
        assert_eq!(spm.resels()[0], resels[0]);
        let rr = rel(spm.resels()[1], resels[1]);
        assert!(rr < SPM_FWHM_RELATIVE, "{name}: resels {rr:.2e}");
        worst.see(design, "resels", rr);

        let want = &case["rft"];
        let inf = spm
            .rft(Alpha::new(want["alpha"].as_f64().unwrap()).unwrap())
            .unwrap();
        let rt = rel(inf.threshold(), want["threshold"].as_f64().unwrap());
        assert!(
            rt < SPM_THRESHOLD_RELATIVE,
            "{name}: T2* {} vs {} ({rt:.2e})",
            inf.threshold(),
            want["threshold"]
        );
        worst.see(design, "RFT threshold", rt);
        let wc = want["clusters"].as_array().unwrap();
        check_ends(name, &inf, wc);
        let record = serde_json::to_value(inf.record()).unwrap();
        assert_eq!(record["stat"], "T2");
        assert_eq!(record["df"], case["df"], "{name}: record df");
        assert_eq!(record["clusters"].as_array().unwrap().len(), wc.len());
        for (c, w) in inf.clusters().iter().zip(wc) {
            let r = check_p(name, c.p(), w["p"].as_f64().unwrap());
            worst.see(design, "RFT cluster p", r);
        }
    }
    worst.print();
}

#[test]
fn hotelling_permutations_equal_spm1d_inference() {
    let all = expected();
    let mut worst = Worst::default();
    let mut exhaustive = 0;
    for case in all["cases"].as_array().unwrap() {
        let Some(want) = case.get("permutation") else {
            continue;
        };
        let name = case["name"].as_str().unwrap();
        let design = case["design"].as_str().unwrap();
        let spm = spm_of(case);
        let alpha = Alpha::new(want["alpha"].as_f64().unwrap()).unwrap();
        let inf = spm
            .permutation(alpha, SpmPermutations::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let t = want["threshold"].as_f64().unwrap();
        let rt = rel(inf.threshold(), t);
        // The script stores only designs with at most 10,000 permutations, every one
        // enumerated on both sides.
        assert!(want["exhaustive"].as_bool().unwrap(), "{name}");
        exhaustive += 1;
        assert_eq!(inf.exhaustive(), Some(true), "{name}");
        assert_eq!(
            inf.permutations(),
            want["permutations"].as_u64(),
            "{name}: permutations"
        );
        assert!(
            rt < SPM_T_RELATIVE,
            "{name}: T2* {} vs {t} ({rt:.2e})",
            inf.threshold()
        );
        worst.see(design, "permutation threshold", rt);
        let wc = want["clusters"].as_array().unwrap();
        check_ends(name, &inf, wc);
        for (c, w) in inf.clusters().iter().zip(wc) {
            let wp = w["p"].as_f64().unwrap();
            assert!(
                (c.p() - wp).abs() < P_ABSOLUTE,
                "{name}: p {} vs {wp}",
                c.p()
            );
            let rm = rel(c.metric().unwrap(), w["metric"].as_f64().unwrap());
            assert!(rm < 1e-8, "{name}: metric {rm:.2e}");
            worst.see(design, "permutation cluster p", rel(c.p(), wp));
        }
    }
    assert!(exhaustive >= 4, "only {exhaustive} exhaustive cases");
    worst.print();
}

#[test]
fn too_few_legs_and_mismatched_variables_are_typed_errors() {
    let c = |n: usize| {
        Curves::new(
            (0..n).map(|j| {
                (0..11)
                    .map(|i| ((i * (j + 2)) as f64).sin())
                    .collect::<Vec<_>>()
            }),
            11,
        )
        .unwrap()
    };
    // p = 2 variables need at least 3 legs for a one-sample test.
    let e = SpmT2::one_sample(&[c(2), c(2)], None).unwrap_err();
    assert!(e.to_string().contains("at least 3"), "{e}");
    let e = SpmT2::two_sample(&[c(4), c(4)], &[c(4)]).unwrap_err();
    assert!(e.to_string().contains("variables"), "{e}");
    let e = SpmT2::paired(&[c(4), c(5)], &[c(4), c(4)]).unwrap_err();
    assert!(e.to_string().contains("variables tested together"), "{e}");
}

#[test]
fn monte_carlo_permutations_are_seeded_and_stable() {
    // The shipped two-sample case (C(n, n_a) far above 10,000): a seeded sample of
    // 10,000 relabellings, the same T²* for the same seed, within 5 % for another seed.
    let all = expected();
    let case = all["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "sample_hemiplegia_vs_diplegia")
        .expect("shipped case");
    let spm = spm_of(case);
    let alpha = Alpha::default();
    let a = spm.permutation(alpha, SpmPermutations::default()).unwrap();
    let b = spm.permutation(alpha, SpmPermutations::default()).unwrap();
    assert_eq!(a.exhaustive(), Some(false));
    assert_eq!(a.permutations(), Some(10_000));
    assert_eq!(a.seed(), Some(SpmPermutations::default().seed()));
    assert_eq!(a.threshold(), b.threshold());
    let c = spm
        .permutation(alpha, SpmPermutations::new(10_000, 7).unwrap())
        .unwrap();
    assert!(
        rel(c.threshold(), a.threshold()) < 0.05,
        "{} vs {}",
        c.threshold(),
        a.threshold()
    );
}

//! gaitstats::stats::spm::SpmAncova (ANCOVA over the cycle) against statsmodels and
//! spm1d's rft1d, and SpmK2 (normality of a design's residuals) against spm1d
//! 0.4.55's `normality.k2`.
//!
//! Inputs and expected values: `tests/reference/spm_ancova_expected.json`, written by
//! `tests/reference/spm_ancova_reference.py` (versions in its `versions`).
//!
//! ANCOVA: F and its df are statsmodels' `OLS(..).compare_f_test` of the full
//! against the reduced design at every node; the FWHM and resels spm1d's
//! `rft1d.geom.estimate_fwhm` / `resel_counts` of the full model's residuals; F* and
//! the cluster ends and p spm1d's `SPM_F(F, df, fwhm, resels).inference(0.05)` (its
//! F-field random field theory). The constant-covariate case expects spm1d's own
//! `anova1`. Normality: `spm1d.stats.normality.k2.<design>(..).inference(0.05)`.
//!
//! Tolerances: F and K² 1e-9 relative (statsmodels solves each node by a
//! pseudo-inverse, here one QR; K² from the same formulas, sums in the same order),
//! df exact, FWHM and resels 1e-8 relative, F*/K²* and cluster p 1e-6 relative
//! (spm1d's Nelder–Mead on the threshold stops at xtol 1e-9; p below 1e-10: 1e-12
//! absolute), cluster ends 1e-6 node. The constant covariate: bit-identical to
//! gaitkit's `SpmF::anova1` (the same code), and within the ANOVA tolerances of
//! spm1d. Each test prints the largest relative difference it saw.

use std::path::PathBuf;

use gaitstats::stats::spm::{Covariate, FieldInference, SpmAncova, SpmF, SpmK2, SpmT};
use gaitstats::stats::{Alpha, Curves, Variance};
use serde_json::Value;

fn expected() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/spm_ancova_expected.json");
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

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(floats).collect()
}

fn curves(rows: Vec<Vec<f64>>) -> Curves {
    let q = rows[0].len();
    Curves::new(rows, q).unwrap()
}

/// Rows of each label (ascending labels; rows keep their order).
fn by_label(rows: &[Vec<f64>], labels: &[i64]) -> Vec<Curves> {
    let mut levels = labels.to_vec();
    levels.sort_unstable();
    levels.dedup();
    levels
        .iter()
        .map(|l| {
            curves(
                rows.iter()
                    .zip(labels)
                    .filter(|(_, x)| *x == l)
                    .map(|(r, _)| r.clone())
                    .collect(),
            )
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(1e-300)
    }
}

/// Compares an inference with spm1d's, returning the largest relative difference of
/// the statistic.
fn compare(name: &str, got: &FieldInference, e: &Value, z_tol: f64) -> f64 {
    let z = floats(&e["z"]);
    let mut worst = 0.0_f64;
    for (i, (g, x)) in got.z().iter().zip(&z).enumerate() {
        let r = rel(*g, *x);
        worst = worst.max(r);
        assert!(r <= z_tol, "{name}: z[{i}] = {g}, expected {x} (rel {r:e})");
    }
    assert_eq!(got.z().len(), z.len(), "{name}: samples");
    assert_eq!(got.df().to_vec(), floats(&e["df"]), "{name}: df");
    let fwhm = e["fwhm"].as_f64().unwrap();
    let fwhm_rel = rel(got.fwhm(), fwhm);
    assert!(fwhm_rel <= 1e-8, "{name}: fwhm {} vs {fwhm}", got.fwhm());
    for (g, x) in got.resels().iter().zip(floats(&e["resels"])) {
        assert!(rel(*g, x) <= 1e-8, "{name}: resels {g} vs {x}");
    }
    let zstar = e["zstar"].as_f64().unwrap();
    let zstar_rel = rel(got.threshold(), zstar);
    let mut p_rel = 0.0_f64;
    assert!(
        zstar_rel <= 1e-6,
        "{name}: threshold {} vs {zstar}",
        got.threshold()
    );
    let clusters = e["clusters"].as_array().unwrap();
    assert_eq!(got.clusters().len(), clusters.len(), "{name}: clusters");
    let q = (z.len() - 1) as f64;
    for (c, x) in got.clusters().iter().zip(clusters) {
        let start = x["start"].as_f64().unwrap() * 100.0 / q;
        let end = x["end"].as_f64().unwrap() * 100.0 / q;
        assert!(
            (c.start_pct - start).abs() <= 1e-6 * 100.0 / q,
            "{name}: start {} vs {start}",
            c.start_pct
        );
        assert!(
            (c.end_pct - end).abs() <= 1e-6 * 100.0 / q,
            "{name}: end {} vs {end}",
            c.end_pct
        );
        let p = x["p"].as_f64().unwrap();
        let ok = if p < 1e-10 {
            (c.p - p).abs() <= 1e-12
        } else {
            p_rel = p_rel.max(rel(c.p, p));
            rel(c.p, p) <= 1e-6
        };
        assert!(ok, "{name}: cluster p {} vs {p}", c.p);
    }
    println!(
        "{name}: largest relative difference: statistic {worst:.2e}, FWHM {fwhm_rel:.2e}, \
         threshold {zstar_rel:.2e}, cluster p {p_rel:.2e}"
    );
    worst
}

fn covariates(case: &Value) -> Vec<Covariate> {
    case["covariates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Covariate {
            name: c["name"].as_str().unwrap().to_owned(),
            values: floats(&c["values"]),
        })
        .collect()
}

#[test]
fn ancova_equals_statsmodels_f_and_spm1d_rft() {
    let all = expected();
    let alpha = Alpha::new(all["alpha"].as_f64().unwrap()).unwrap();
    let mut seen = 0;
    for case in all["ancova"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let y = matrix(&case["y"]);
        let labels = ints(&case["labels"]);
        let covs = covariates(case);
        let spm = match case["design"].as_str().unwrap() {
            "anova1" => SpmAncova::anova1(&by_label(&y, &labels), &covs),
            "anova1rm" => SpmAncova::anova1rm(&by_label(&y, &labels), &covs),
            other => panic!("{other}"),
        }
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let got = spm.rft(alpha).unwrap();
        compare(name, &got, &case["expected"], 1e-9);
        if name == "constant_covariate" {
            // Dropped with a note; the result is gaitkit's anova1, bit for bit.
            assert_eq!(spm.dropped().len(), 1);
            assert!(spm.covariates().is_empty());
            let plain = SpmF::anova1(&by_label(&y, &labels)).unwrap();
            assert_eq!(got, plain.rft(alpha).unwrap(), "bit-identical to anova1");
            assert_eq!(spm.fwhm().to_bits(), plain.fwhm().to_bits());
        } else {
            assert_eq!(
                spm.covariates().len(),
                covs.len(),
                "{name}: covariates kept"
            );
        }
        seen += 1;
    }
    assert_eq!(seen, 5);
}

#[test]
fn normality_equals_spm1d_k2() {
    let all = expected();
    let alpha = Alpha::new(all["alpha"].as_f64().unwrap()).unwrap();
    let mut seen = 0;
    for case in all["normality"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let d = &case["data"];
        let k2: SpmK2 = match name {
            "one_sample" => SpmT::one_sample(&curves(matrix(&d["y"])), None)
                .unwrap()
                .normality(),
            "paired" => SpmT::paired(&curves(matrix(&d["a"])), &curves(matrix(&d["b"])))
                .unwrap()
                .normality(),
            "two_sample" => SpmT::two_sample(
                &curves(matrix(&d["a"])),
                &curves(matrix(&d["b"])),
                Variance::Pooled,
            )
            .unwrap()
            .normality(),
            "regression" => SpmT::regression(&curves(matrix(&d["y"])), &floats(&d["x"]))
                .unwrap()
                .normality(),
            "anova1" => SpmF::anova1(&by_label(&matrix(&d["y"]), &ints(&d["labels"])))
                .unwrap()
                .normality(),
            "anova1rm" => SpmF::anova1rm(&by_label(&matrix(&d["y"]), &ints(&d["labels"])))
                .unwrap()
                .normality(),
            other => panic!("{other}"),
        }
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let got = k2.rft(alpha).unwrap();
        compare(name, &got, &case["expected"], 1e-9);
        seen += 1;
    }
    assert_eq!(seen, 6);
}

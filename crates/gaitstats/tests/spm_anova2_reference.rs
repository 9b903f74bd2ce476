//! gaitstats::stats::spm::SpmF2 (two-way ANOVAs: anova2, anova2onerm, anova2rm)
//! against spm1d 0.4.55 on spm1d's own example datasets, and on the knee flexion
//! curves of the shipped samples' `anova2` (data/sample, group × side) and
//! `anova2rm` (data/sample-paired, condition × side) study designs (cases
//! `sample_anova2_knee_flexion`, `sample_anova2rm_knee_flexion`; their
//! permutations replay 400 of spm1d's orderings).
//!
//! Inputs and expected values: `tests/reference/spm_anova2_expected.json`, written
//! by `tests/reference/spm_anova2_reference.py` (versions recorded in its
//! `versions`). Every expected number is spm1d's own output: per effect (main A,
//! main B, interaction AB) `F.z`, `F.df`, `F.fwhm`, `F.resels`, and from
//! `inference(0.05)` `zstar` and each cluster's `endpoints` and `P`; for the
//! permutations `spm1d.stats.nonparam.anova2*` with 1,000 iterations after
//! `np.random.seed(20080301)`, replayed here over the very orderings spm1d drew
//! (stored beside it): `zstar` and each cluster's `endpoints` and `P`.
//!
//! Tolerances: F 1e-9 relative (spm1d forms F from a QR decomposition, here from
//! closed-form sums of squares), df exact, FWHM and resels 1e-8 relative, F* and
//! cluster p 1e-6 relative (spm1d's Nelder–Mead stops at xtol 1e-9 on F*),
//! cluster ends 1e-6 node; permutations over the same orderings: F* 1e-9
//! relative, cluster p 1e-12 absolute (counts). Each test prints the largest
//! relative difference per design (`cargo test -- --nocapture`).

use std::path::PathBuf;

use gaitstats::stats::spm::{Effect, FieldInference, SpmF2};
use gaitstats::stats::{Alpha, Curves};
use serde_json::Value;

fn expected() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/spm_anova2_expected.json");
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

fn ints(v: &Value) -> Vec<usize> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect()
}

/// The case's SPM{F}s: cells `[a][b]` of the rows (in the stored order, which is
/// gaitkit's layout).
fn spm_of(case: &Value) -> SpmF2 {
    let rows: Vec<Vec<f64>> = case["Y"].as_array().unwrap().iter().map(floats).collect();
    let q = rows[0].len();
    let (a, b) = (ints(&case["A"]), ints(&case["B"]));
    let na = a.iter().max().unwrap() + 1;
    let nb = b.iter().max().unwrap() + 1;
    let cells: Vec<Vec<Curves>> = (0..na)
        .map(|i| {
            (0..nb)
                .map(|k| {
                    let sel: Vec<Vec<f64>> = (0..rows.len())
                        .filter(|&j| a[j] == i && b[j] == k)
                        .map(|j| rows[j].clone())
                        .collect();
                    Curves::new(sel, q).unwrap()
                })
                .collect()
        })
        .collect();
    match case["design"].as_str().unwrap() {
        "anova2" => SpmF2::anova2(&cells),
        "anova2onerm" => SpmF2::anova2onerm(&cells),
        "anova2rm" => SpmF2::anova2rm(&cells),
        other => panic!("design {other}"),
    }
    .unwrap()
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
}

const NAMES: [&str; 3] = ["A", "B", "AB"];

fn check_clusters(
    w: &mut Worst,
    name: &str,
    q: usize,
    inf: &FieldInference,
    want: &Value,
    p_abs: bool,
) {
    let want = want.as_array().unwrap();
    assert_eq!(inf.clusters().len(), want.len(), "{name}: clusters");
    let scale = (q - 1) as f64 / 100.0;
    for (c, x) in inf.clusters().iter().zip(want) {
        assert!(
            (c.start_pct * scale - x["start"].as_f64().unwrap()).abs() < 1e-6,
            "{name}: cluster start {} vs {}",
            c.start_pct * scale,
            x["start"]
        );
        assert!((c.end_pct * scale - x["end"].as_f64().unwrap()).abs() < 1e-6);
        let p = x["p"].as_f64().unwrap();
        if p_abs || p < 1e-10 {
            assert!(
                (c.p - p).abs() <= 1e-12,
                "{name}: cluster p {} vs spm1d {p}",
                c.p
            );
        } else {
            w.rel("cluster p", name, c.p, p, 1e-6);
        }
    }
}

#[test]
fn two_way_anovas_with_rft_equal_spm1d_on_its_example_datasets() {
    let all = expected();
    let alpha = Alpha::new(0.05).unwrap();
    let mut worst: Vec<(String, Worst)> = Vec::new();
    for case in all["cases"].as_array().unwrap() {
        let design = case["design"].as_str().unwrap().to_owned();
        let name = case["name"].as_str().unwrap();
        let spm = spm_of(case);
        let slot = match worst.iter().position(|(d, _)| *d == design) {
            Some(i) => i,
            None => {
                worst.push((design.clone(), Worst::default()));
                worst.len() - 1
            }
        };
        let w = &mut worst[slot].1;
        for (k, effect) in Effect::ALL.into_iter().enumerate() {
            let e = &case["rft"][k];
            let label = format!("{name} {}", NAMES[k]);
            let z = floats(&e["z"]);
            assert_eq!(z.len(), spm.f(effect).len(), "{label}: samples");
            for (i, (g, x)) in spm.f(effect).iter().zip(&z).enumerate() {
                w.rel(&format!("F[{i}]"), &label, *g, *x, 1e-9);
            }
            assert_eq!(spm.df(effect).to_vec(), floats(&e["df"]), "{label}: df");
            w.rel(
                "fwhm",
                &label,
                spm.fwhm(),
                e["fwhm"].as_f64().unwrap(),
                1e-8,
            );
            w.rel(
                "resels[1]",
                &label,
                spm.resels()[1],
                floats(&e["resels"])[1],
                1e-8,
            );
            let inf = spm.rft(effect, alpha).unwrap();
            w.rel(
                "F*",
                &label,
                inf.threshold(),
                e["zstar"].as_f64().unwrap(),
                1e-6,
            );
            check_clusters(w, &label, spm.samples(), &inf, &e["clusters"], false);
        }
    }
    for (design, w) in &worst {
        println!(
            "{design} (RFT): largest relative difference {:e} ({})",
            w.rel, w.what
        );
    }
    assert_eq!(worst.len(), 3, "the three designs are covered");
}

#[test]
fn two_way_permutations_over_spm1ds_own_orderings_equal_spm1d_nonparam() {
    let all = expected();
    let alpha = Alpha::new(0.05).unwrap();
    let mut seen = 0;
    for case in all["cases"].as_array().unwrap() {
        let Some(perm) = case.get("perm") else {
            continue;
        };
        seen += 1;
        let name = case["name"].as_str().unwrap();
        let spm = spm_of(case);
        let orderings: Vec<Vec<usize>> = perm["orderings"]
            .as_array()
            .unwrap()
            .iter()
            .map(ints)
            .collect();
        let got = spm.permutation_orderings(alpha, &orderings).unwrap();
        let mut w = Worst::default();
        for (k, inf) in got.iter().enumerate() {
            let inf = inf.as_ref().unwrap();
            let e = &perm["effects"][k];
            let label = format!("{name} {}", NAMES[k]);
            assert_eq!(inf.permutations(), Some(orderings.len() as u64));
            w.rel(
                "F*",
                &label,
                inf.threshold(),
                e["zstar"].as_f64().unwrap(),
                1e-9,
            );
            check_clusters(&mut w, &label, spm.samples(), inf, &e["clusters"], true);
        }
        println!(
            "{} (permutations, spm1d's orderings): largest relative difference {:e} ({})",
            case["design"], w.rel, w.what
        );
    }
    assert_eq!(
        seen, 5,
        "one permutation case per design, and the shipped samples' anova2 and anova2rm"
    );
}

#[test]
fn seeded_monte_carlo_permutations_agree_with_spm1d_within_monte_carlo_error() {
    // Our own 10,000 ChaCha8 orderings (not numpy's): both thresholds are
    // Monte-Carlo estimates of the same percentile of the maximum of F, so they
    // agree only within its sampling error — dominated by spm1d's 1,000 draws,
    // whose F* of the tail percentile varies by several per cent: bound 12 %.
    let all = expected();
    let alpha = Alpha::new(0.05).unwrap();
    for case in all["cases"].as_array().unwrap() {
        let Some(perm) = case.get("perm") else {
            continue;
        };
        let spm = spm_of(case);
        let plan = gaitstats::stats::spm::SpmPermutations::new(10_000, 20080301).unwrap();
        let got = spm.permutation(alpha, plan).unwrap();
        for (k, inf) in got.iter().enumerate() {
            let inf = inf.as_ref().unwrap();
            let want = perm["effects"][k]["zstar"].as_f64().unwrap();
            let r = (inf.threshold() - want).abs() / want;
            assert!(
                r < 0.12,
                "{} {}: F* {} vs spm1d {want}",
                case["name"],
                NAMES[k],
                inf.threshold()
            );
        }
    }
}

#[test]
fn anova2rm_main_effect_of_a_is_anova1rm_of_the_means_over_b() {
    // A 2 × 2 repeated design's main effect of A equals the one-way repeated
    // ANOVA of the legs' means over B (an identity of the balanced models).
    let all = expected();
    let case = all["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "SPM1D_ANOVA2RM_2x2")
        .unwrap();
    let spm = spm_of(case);
    let rows: Vec<Vec<f64>> = case["Y"].as_array().unwrap().iter().map(floats).collect();
    let (a, b) = (ints(&case["A"]), ints(&case["B"]));
    let q = rows[0].len();
    let n = rows.len() / 4;
    let mean_over_b = |lvl: usize| {
        let pick = |k: usize| -> Vec<&Vec<f64>> {
            (0..rows.len())
                .filter(|&j| a[j] == lvl && b[j] == k)
                .map(|j| &rows[j])
                .collect()
        };
        let (r0, r1) = (pick(0), pick(1));
        let m: Vec<Vec<f64>> = (0..n)
            .map(|s| (0..q).map(|i| 0.5 * (r0[s][i] + r1[s][i])).collect())
            .collect();
        Curves::new(m, q).unwrap()
    };
    let one = gaitstats::stats::spm::SpmF::anova1rm(&[mean_over_b(0), mean_over_b(1)]).unwrap();
    for (x, y) in spm.f(Effect::A).iter().zip(one.f()) {
        assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{x} vs {y}");
    }
    assert_eq!(spm.df(Effect::A), one.df());
}

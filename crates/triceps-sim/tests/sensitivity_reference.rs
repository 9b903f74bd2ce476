//! gaitkit's indices against NumPy and SALib on the same samples.
//!
//! The expected values are `tests/reference/sensitivity_samples_expected.json`,
//! computed by `tests/reference/sensitivity_samples_reference.py` from gaitkit's
//! `--samples-out` tables (fixtures in `tests/reference/sensitivity_samples/`):
//! PRCC of the default study at N = 80 with NumPy (ranks, the inverse of the rank
//! correlation matrix, Fisher's z interval), and the Sobol first- and total-order
//! indices of a 5-factor Saltelli study (N = 16) with SALib's `sobol.analyze` (total
//! order) and with NumPy by the documented estimators (first order: SALib centres
//! the outputs first, which changes that estimator; see the script). Both
//! the indices gaitkit reported for those runs (the trimmed reports beside the
//! tables) and the indices this build computes from the tables are checked.
//! Tolerance 1e-9 on every value and interval end: the computations are the same
//! closed forms in double precision (measured agreement ≈ 1e-13).

use std::path::{Path, PathBuf};

use serde_json::Value;
use triceps_sim::sensitivity::{stats, Ranges};
use triceps_sim::PostureLibrary;

const TOLERANCE: f64 = 1e-9;

fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference")
}

fn json(name: &str) -> Value {
    let p = reference_dir().join(name);
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

/// A `--samples-out` table: header and rows of text.
fn table(name: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let p = reference_dir().join("sensitivity_samples").join(name);
    let mut r = csv::Reader::from_path(&p).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// Each output column by name, empty where the run failed.
type Outputs = Vec<(String, Vec<Option<f64>>)>;

/// The factor matrix (a category by its index in `ranges`) and each output column.
fn columns(ranges: &Ranges, header: &[String], rows: &[Vec<String>]) -> (Vec<Vec<f64>>, Outputs) {
    let k = ranges.factors.len();
    for (f, h) in ranges.factors.iter().zip(&header[1..=k]) {
        assert_eq!(&f.name, h);
    }
    let x = rows
        .iter()
        .map(|r| {
            ranges
                .factors
                .iter()
                .zip(&r[1..=k])
                .map(|(f, v)| match f.values.iter().position(|c| c == v) {
                    Some(i) => i as f64,
                    None => v.parse().unwrap(),
                })
                .collect()
        })
        .collect();
    let outputs = header
        .iter()
        .enumerate()
        .skip(1 + k)
        .filter(|(_, h)| !h.starts_with("swing_lift."))
        .map(|(c, h)| {
            let col = rows
                .iter()
                .map(|r| (!r[c].is_empty()).then(|| r[c].parse().unwrap()))
                .collect();
            (h.clone(), col)
        })
        .collect();
    (x, outputs)
}

/// gaitkit's reported index `kind` of `parameter` for `output`.
fn reported<'a>(report: &'a Value, output: &str, parameter: &str, kind: &str) -> &'a Value {
    report["indices"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["output"] == output && i["parameter"] == parameter && i["kind"] == kind)
        .unwrap_or_else(|| panic!("no {kind} of {parameter} for {output}"))
}

#[test]
fn prcc_of_the_default_study_at_n80_matches_numpy() {
    let expected = json("sensitivity_samples_expected.json");
    let report = json("sensitivity_samples/lhs80_indices.json");
    assert_eq!(report["samples"], 80);
    let lib = PostureLibrary::builtin().unwrap();
    let ranges = Ranges::builtin(&lib, "equinus").unwrap();
    let (header, rows) = table("lhs80_samples.csv");
    assert_eq!(rows.len(), 80);
    let (x, outputs) = columns(&ranges, &header, &rows);
    assert_eq!(outputs.len(), 18);
    let (mut worst_reported, mut worst_now) = (0.0f64, 0.0f64);
    for (output, y) in &outputs {
        let want = &expected["prcc_lhs80"][output];
        let keep: Vec<usize> = (0..y.len()).filter(|&i| y[i].is_some()).collect();
        assert_eq!(want["n"].as_u64().unwrap() as usize, keep.len(), "{output}");
        let xs: Vec<Vec<f64>> = keep.iter().map(|&i| x[i].clone()).collect();
        let ys: Vec<f64> = keep.iter().map(|&i| y[i].unwrap()).collect();
        let now = stats::prcc(&xs, &ys).expect("enough samples");
        for (j, f) in ranges.factors.iter().enumerate() {
            let w = &want["indices"][&f.name];
            let got = reported(&report, output, &f.name, "prcc");
            let e = now[j].expect("a varying factor");
            for (key, this) in [
                ("value", e.value),
                ("ci_low", e.ci_low),
                ("ci_high", e.ci_high),
            ] {
                let w = w[key].as_f64().unwrap();
                worst_reported = worst_reported.max((got[key].as_f64().unwrap() - w).abs());
                worst_now = worst_now.max((this - w).abs());
            }
        }
    }
    eprintln!("PRCC vs NumPy, max |difference|: reported {worst_reported:.3e}, this build {worst_now:.3e}");
    assert!(worst_reported < TOLERANCE, "{worst_reported}");
    assert!(worst_now < TOLERANCE, "{worst_now}");
}

#[test]
fn sobol_indices_of_a_small_saltelli_study_match_salib() {
    let expected = json("sensitivity_samples_expected.json");
    let report = json("sensitivity_samples/sobol16_indices.json");
    assert_eq!(report["design"], "sobol");
    let lib = PostureLibrary::builtin().unwrap();
    let text =
        std::fs::read_to_string(reference_dir().join("sensitivity_samples/sobol_ranges.toml"))
            .unwrap();
    let ranges = Ranges::parse(&text, Path::new("sobol_ranges.toml"), &lib, "equinus").unwrap();
    let k = ranges.factors.len();
    let (header, rows) = table("sobol16_samples.csv");
    assert_eq!(rows.len(), 16 * (k + 2));
    let (_, outputs) = columns(&ranges, &header, &rows);
    let (mut worst_reported, mut worst_now, mut compared) = (0.0f64, 0.0f64, 0);
    for (output, y) in &outputs {
        let want = &expected["sobol16"][output];
        // gaitkit's rows per base sample: A, B, A_B^(1..k); whole groups only.
        let mut o = stats::SaltelliOutputs {
            a: Vec::new(),
            b: Vec::new(),
            ab: Vec::new(),
        };
        for g in y.chunks(k + 2) {
            if let Some(g) = g.iter().copied().collect::<Option<Vec<f64>>>() {
                o.a.push(g[0]);
                o.b.push(g[1]);
                o.ab.push(g[2..].to_vec());
            }
        }
        assert_eq!(want["base_samples"].as_u64().unwrap() as usize, o.a.len());
        let Some(now) = stats::sobol(&o, 10, 1) else {
            // A constant output has no index in gaitkit (SALib gives zeros).
            assert!(!report["indices"]
                .as_array()
                .unwrap()
                .iter()
                .any(|i| i["output"] == *output));
            continue;
        };
        for (i, f) in ranges.factors.iter().enumerate() {
            // First order against NumPy's estimate on the outputs as they are (SALib
            // centres them first, which moves this estimator); total order against
            // SALib (and NumPy).
            for (kind, source, this) in [
                ("first_order", "numpy_first_order", now.first_order[i].value),
                ("total_order", "salib_total_order", now.total_order[i].value),
                ("total_order", "numpy_total_order", now.total_order[i].value),
            ] {
                let w = want[source][&f.name].as_f64().unwrap();
                let got = reported(&report, output, &f.name, kind)["value"]
                    .as_f64()
                    .unwrap();
                worst_reported = worst_reported.max((got - w).abs());
                worst_now = worst_now.max((this - w).abs());
                compared += 1;
            }
        }
    }
    eprintln!("Sobol vs SALib/NumPy ({compared} comparisons), max |difference|: reported {worst_reported:.3e}, this build {worst_now:.3e}");
    assert!(compared >= 3 * k * 12, "{compared}");
    assert!(worst_reported < TOLERANCE, "{worst_reported}");
    assert!(worst_now < TOLERANCE, "{worst_now}");
}

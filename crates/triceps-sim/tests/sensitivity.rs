//! The sensitivity library: its statistics against independent references, its
//! designs, a sample at the defaults against `simulate`'s sweep, and slices that
//! summarise to the single run's report.
//!
//! Expected values of the statistics: `tests/reference/sensitivity_expected.json`,
//! written by `tests/reference/sensitivity_reference.py` (numpy + scipy; PRCC by rank
//! regression residuals, Ishigami's closed-form Sobol indices, numpy's quantile,
//! scipy's normal quantile).

use std::path::Path;

use triceps_sim::sensitivity::design::{self, Design, SaltelliRow};
use triceps_sim::sensitivity::ranges::{standard_normal_quantile, RangesError};
use triceps_sim::sensitivity::stats::{self, SaltelliOutputs};
use triceps_sim::sensitivity::{self as sens, Ranges, Study};
use triceps_sim::{Model, Muscle, Parameters, PostureLibrary, Side};

fn reference() -> serde_json::Value {
    let text = include_str!("../../../tests/reference/sensitivity_expected.json");
    serde_json::from_str(text).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// PRCC and its Fisher-z interval equal numpy/scipy's rank-regression residuals to
/// this (the two compute the same quantity by different algebra).
const PRCC_TOL: f64 = 1e-10;

#[test]
fn prcc_of_a_linear_model_matches_the_rank_regression_reference() {
    let r = reference();
    let x: Vec<Vec<f64>> = r["prcc_linear"]["x"]
        .as_array()
        .unwrap()
        .iter()
        .map(floats)
        .collect();
    let y = floats(&r["prcc_linear"]["y"]);
    let est = stats::prcc(&x, &y).unwrap();
    for (j, want) in r["prcc_linear"]["prcc"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let e = est[j].unwrap();
        for (got, key) in [
            (e.value, "value"),
            (e.ci_low, "ci_low"),
            (e.ci_high, "ci_high"),
        ] {
            let w = want[key].as_f64().unwrap();
            assert!((got - w).abs() < PRCC_TOL, "x{} {key}: {got} vs {w}", j + 1);
        }
    }
    // The known answer of the model y = 2x1 − x2 + 0.5x3 + 0·x4: signs and order.
    let v: Vec<f64> = est.iter().map(|e| e.unwrap().value).collect();
    assert!(v[0] > -v[1] && -v[1] > v[2] && v[2] > 0.0, "{v:?}");
    let e4 = est[3].unwrap();
    assert!(
        e4.ci_low < 0.0 && e4.ci_high > 0.0,
        "x4 has no effect: {e4:?}"
    );
}

/// Ishigami with N = 20 000 base samples: Monte-Carlo error of the estimators is
/// about 0.01; this tolerance is three times that.
const ISHIGAMI_TOL: f64 = 0.03;

#[test]
fn sobol_indices_recover_the_ishigami_closed_form() {
    let r = reference();
    let (a, b) = (
        r["ishigami"]["a"].as_f64().unwrap(),
        r["ishigami"]["b"].as_f64().unwrap(),
    );
    let first = floats(&r["ishigami"]["first_order"]);
    let total = floats(&r["ishigami"]["total_order"]);
    let n = 20_000;
    let k = 3;
    let rows = design::saltelli(n, k, 7);
    assert_eq!(rows.len(), n * (k + 2));
    let pi = std::f64::consts::PI;
    let f = |u: &[f64]| {
        let x: Vec<f64> = u.iter().map(|v| -pi + 2.0 * pi * v).collect();
        x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
    };
    let mut o = SaltelliOutputs {
        a: vec![0.0; n],
        b: vec![0.0; n],
        ab: vec![vec![0.0; k]; n],
    };
    for (i, u) in rows.iter().enumerate() {
        match design::saltelli_row(i, k) {
            SaltelliRow::A(j) => o.a[j] = f(u),
            SaltelliRow::B(j) => o.b[j] = f(u),
            SaltelliRow::AB(j, c) => o.ab[j][c] = f(u),
        }
    }
    let ix = stats::sobol(&o, 200, 11).unwrap();
    for i in 0..k {
        let (s, st) = (ix.first_order[i], ix.total_order[i]);
        assert!(
            (s.value - first[i]).abs() < ISHIGAMI_TOL,
            "S{}: {} vs {}",
            i + 1,
            s.value,
            first[i]
        );
        assert!(
            (st.value - total[i]).abs() < ISHIGAMI_TOL,
            "ST{}: {} vs {}",
            i + 1,
            st.value,
            total[i]
        );
        for e in [s, st] {
            assert!(e.ci_low <= e.value && e.value <= e.ci_high, "{e:?}");
            assert!(e.ci_high - e.ci_low < 0.1, "interval too wide: {e:?}");
        }
    }
}

#[test]
fn quantiles_and_the_normal_quantile_match_numpy_and_scipy() {
    let r = reference();
    let mut data = floats(&r["quantiles"]["data"]);
    data.sort_by(|a, b| a.total_cmp(b));
    for (q, want) in floats(&r["quantiles"]["q"])
        .into_iter()
        .zip(floats(&r["quantiles"]["values"]))
    {
        let got = stats::quantile_sorted(&data, q);
        assert!((got - want).abs() < 1e-12, "q{q}: {got} vs {want}");
    }
    for (p, want) in floats(&r["normal_quantile"]["p"])
        .into_iter()
        .zip(floats(&r["normal_quantile"]["values"]))
    {
        let got = standard_normal_quantile(p);
        assert!(
            (got - want).abs() < 1e-9 * want.abs().max(1.0),
            "p{p}: {got} vs {want}"
        );
    }
}

#[test]
fn latin_hypercube_uses_every_stratum_once_and_is_seeded() {
    let (n, k) = (50, 7);
    let rows = design::latin_hypercube(n, k, 3);
    for d in 0..k {
        let mut seen = vec![false; n];
        for r in &rows {
            let s = (r[d] * n as f64).floor() as usize;
            assert!(!seen[s], "stratum {s} of dimension {d} used twice");
            seen[s] = true;
        }
    }
    assert_eq!(rows, design::latin_hypercube(n, k, 3));
    assert_ne!(rows, design::latin_hypercube(n, k, 4));
}

fn library() -> PostureLibrary {
    PostureLibrary::builtin().unwrap()
}

#[test]
fn shipped_ranges_cover_every_unstated_choice() {
    let lib = library();
    let r = Ranges::builtin(&lib, "equinus").unwrap();
    let names: Vec<&str> = r.factors.iter().map(|f| f.name.as_str()).collect();
    for want in [
        "spine_spring_stiffness_n_per_m",
        "neck_spring_stiffness_n_per_m",
        "spine_twist_stiffness_n_m_per_rad",
        "spine_twist_damping_n_m_s_per_rad",
        "muscle_stiffness_n_per_m",
        "muscle_shortening_m",
        "muscle_damping_n_s_per_m",
        "soleus_origin_posterior_m",
        "gastrocnemius_origin_posterior_m",
        "insertion_posterior_m",
        "insertion_distal_m",
        "friction_coefficient",
        "contact_stiffness_n_per_m",
        "swing_leg.hip_flexion_deg",
        "swing_leg.knee_flexion_deg",
        "ankle_set",
    ] {
        assert!(names.contains(&want), "{want} missing");
    }
    for p in &lib.set("equinus").unwrap().postures {
        for j in ["hip_flexion", "knee_flexion", "ankle_dorsiflexion"] {
            let n = format!("posture.{}.{j}_offset_deg", p.name);
            assert!(names.contains(&n.as_str()), "{n} missing");
        }
    }
    for d in ["uniform", "log_uniform", "normal", "discrete"] {
        assert!(
            r.factors.iter().any(|f| f.distribution.name() == d),
            "no {d} factor"
        );
    }
}

#[test]
fn bad_ranges_are_typed_errors_naming_the_place() {
    let lib = library();
    let path = Path::new("mine.toml");
    let cases = [
        ("[[parameter]]\nname = \"spine_twist_stiffness_n_m_per_rad\"\ndistribution = \"uniform\"\nlow = 200.0\nhigh = 400.0\nreason = \"x\"\n", "contain the default"),
        ("[[parameter]]\nname = \"no_such\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\nreason = \"x\"\n", "not a model parameter"),
        ("[[parameter]]\nname = \"posture.nowhere.hip_flexion_offset_deg\"\ndistribution = \"uniform\"\nlow = -1.0\nhigh = 1.0\nreason = \"x\"\n", "no posture `nowhere`"),
        ("[[parameter]]\nname = \"friction_coefficient\"\ndistribution = \"log_uniform\"\nlow = 0.0\nhigh = 2.0\nreason = \"x\"\n", "must be positive"),
    ];
    for (text, want) in cases {
        match Ranges::parse(text, path, &lib, "equinus") {
            Err(e @ RangesError::Value { .. }) => {
                let m = e.to_string();
                assert!(m.contains("mine.toml") && m.contains(want), "{m}");
            }
            other => panic!("expected a value error for {want}, got {other:?}"),
        }
    }
    match Ranges::parse("[[parameter]]\nname = 3\n", path, &lib, "equinus") {
        Err(RangesError::Parse { line, .. }) => assert_eq!(line, 2),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

fn study(ranges: Ranges, n: usize, design: Design) -> Study {
    Study {
        ranges,
        design,
        samples: n,
        seed: 13,
        posture_set: "equinus".into(),
        base: Parameters::default(),
        library: library(),
        side: Side::Right,
    }
}

#[test]
fn a_sample_at_the_defaults_reproduces_simulate_exactly() {
    let lib = library();
    let s = study(Ranges::builtin(&lib, "equinus").unwrap(), 1, Design::Lhs);
    let sample = s.run_values(0, &s.ranges.defaults());
    let model = Model::new(Parameters::default()).unwrap();
    let runs = model
        .sweep(lib.set("equinus").unwrap(), &Muscle::ALL, Side::Right)
        .unwrap();
    assert_eq!(sample.posture_set, "equinus");
    assert_eq!(sample.runs.len(), runs.len());
    for (a, b) in sample.runs.iter().zip(&runs) {
        assert_eq!((&a.posture, a.muscle), (&b.posture, b.muscle));
        assert_eq!(a.stop_reason, Some(b.stop_reason));
        let got: Vec<u64> = a.changes_deg.iter().map(|v| v.0.to_bits()).collect();
        let want: Vec<u64> = b.changes_deg.values().iter().map(|v| v.to_bits()).collect();
        assert_eq!(got, want, "{} {:?}: not bit for bit", a.posture, a.muscle);
    }
    let verdicts = triceps_sim::claims::evaluate(
        &runs,
        &lib.set("equinus")
            .unwrap()
            .postures
            .iter()
            .map(|p| p.name.clone())
            .collect::<Vec<_>>(),
    )
    .unwrap();
    assert_eq!(
        sample.claims.unwrap(),
        verdicts.iter().map(|v| v.reproduced).collect::<Vec<_>>()
    );
}

/// A small study: three factors, so a few samples are enough.
fn small_ranges(lib: &PostureLibrary) -> Ranges {
    let text = "\
[[parameter]]
name = \"spine_twist_stiffness_n_m_per_rad\"
distribution = \"log_uniform\"
low = 25.0
high = 400.0
reason = \"t\"

[[parameter]]
name = \"friction_coefficient\"
distribution = \"normal\"
low = 0.6
high = 1.4
reason = \"t\"

[[parameter]]
name = \"ankle_set\"
distribution = \"discrete\"
values = [\"equinus\", \"perry\"]
reason = \"t\"
";
    Ranges::parse(text, Path::new("small.toml"), lib, "equinus").unwrap()
}

#[test]
fn slices_summarise_to_the_single_run() {
    let lib = library();
    let s = study(small_ranges(&lib), 8, Design::Lhs);
    let defaults = s.default_runs(2).unwrap();
    let all = s.run_rows(0..8, 2, &|| {}).unwrap();
    // Two slices, each written and read back as a slice file would be.
    let mut parts = Vec::new();
    for range in [0..3, 3..8] {
        let part = s.run_rows(range, 1, &|| {}).unwrap();
        let text = serde_json::to_string(&part).unwrap();
        let back: Vec<sens::SampleResult> = serde_json::from_str(&text).unwrap();
        assert_eq!(back, part);
        parts.extend(back);
    }
    parts.reverse();
    let one = sens::summarize(8, 13, Design::Lhs, &s.ranges, &defaults, &all);
    let merged = sens::summarize(8, 13, Design::Lhs, &s.ranges, &defaults, &parts);
    assert_eq!(
        serde_json::to_string(&one).unwrap(),
        serde_json::to_string(&merged).unwrap()
    );
    // The report is complete: 2 sets × 8 postures × 3 muscles × 9 angles, 4 claims,
    // 6 × 3 directions, up to 18 outputs × 3 factors of PRCC (an output that does
    // not vary over the samples has none).
    assert_eq!(one.cells.len(), 2 * 8 * 3 * 9);
    assert_eq!(one.claims.len(), 4);
    assert_eq!(one.directions.len(), 18);
    assert!(one.indices.len() > 18 && one.indices.len() <= 18 * 3);
    for i in &one.indices {
        assert!(
            i.value.abs() <= 1.0 && i.ci_low <= i.value && i.value <= i.ci_high,
            "{i:?}"
        );
    }
    let set_counts = all.iter().filter(|r| r.posture_set == "perry").count();
    assert!(
        set_counts > 0 && set_counts < 8,
        "the ankle set varies: {set_counts} perry"
    );
}

#[test]
fn a_failed_run_is_listed_with_its_parameters() {
    let lib = library();
    // t_max 0.05 s: most runs cannot recoil in time.
    let mut s = study(small_ranges(&lib), 2, Design::Lhs);
    s.base.t_max_s = 0.05;
    let samples = s.run_rows(0..2, 2, &|| {}).unwrap();
    let defaults = s.default_runs(2).unwrap();
    let rep = sens::summarize(2, 13, Design::Lhs, &s.ranges, &defaults, &samples);
    let not_recoiled: usize = samples
        .iter()
        .map(|x| x.runs.iter().filter(|r| !r.ok()).count())
        .sum();
    assert!(not_recoiled > 0);
    assert_eq!(rep.failed_runs.len(), not_recoiled);
    let f = &rep.failed_runs[0];
    assert_eq!(f.reason, "did not recoil by t_max_s");
    assert_eq!(f.parameters.len(), 3);
    assert!(f
        .parameters
        .contains_key("spine_twist_stiffness_n_m_per_rad"));
}

#[test]
fn the_builtin_ranges_are_the_shipped_file() {
    // The crate embeds the workspace's data/sensitivity.toml, the one copy users
    // read and edit.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = std::fs::read_to_string(root.join("../../data/sensitivity.toml")).unwrap();
    assert!(
        shipped == triceps_sim::sensitivity::ranges::BUILTIN_RANGES,
        "the built-in ranges are not data/sensitivity.toml"
    );
}

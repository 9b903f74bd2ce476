//! The Gait Deviation Index (Schwartz & Rozumalski 2008) against an independent numpy
//! implementation of its definition, and on the controls themselves.
//!
//! Expected values: `tests/reference/gdi_expected.json`, written once by
//! `tests/reference/gdi_reference.py` (numpy only, `np.linalg.svd`; its version is
//! recorded in the JSON) from the SYNTHETIC controls `tests/data/gdi/controls.csv` and
//! every leg of the shipped sample `data/sample/` that has a legs-table row (criteria
//! off). Tolerances: 1e-8 GDI points absolute on each leg (two SVD implementations
//! agree on the 15-dimensional subspace to about 1e-12 relative here: the 15th and 16th
//! singular values, recorded in the JSON, 317.4 and 310.1, are 2 % apart), 1e-10 on μ
//! and σ.

use std::path::PathBuf;

use gaitstats::analysis::{self, AnalysisConfig, CorrelationSpec, LegInputs};
use gaitstats::gdi::GdiControls;
use gaitstats::{
    Cohort, Kinematics, LegKey, LegsTable, ParamTable, Parameter, Preset, ReadOptions, Side, Window,
};
use serde_json::Value;

/// Absolute tolerance on a GDI, points.
const TOL_GDI: f64 = 1e-8;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn expected() -> Value {
    let path = root().join("tests/reference/gdi_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn sample() -> (LegsTable, Kinematics, Cohort) {
    let kin = Kinematics::read_with(
        &[root().join("data/sample/kinematics.csv")],
        &ReadOptions::default().with_trial_curves(),
    )
    .unwrap();
    let legs = LegsTable::read(&root().join("data/sample/legs.csv")).unwrap();
    let cohort = Cohort::apply(&legs, &kin, &Preset::None.criteria()).unwrap();
    (legs, kin, cohort)
}

fn controls_path() -> PathBuf {
    root().join("tests/data/gdi/controls.csv")
}

#[test]
fn leg_gdi_equals_the_numpy_reference() {
    let want = expected();
    let (_, kin, cohort) = sample();
    let controls = GdiControls::read(&controls_path()).unwrap();
    let table = ParamTable::compute(&cohort, &kin, &Window::defaults())
        .with_gdi(&kin, &controls)
        .unwrap();
    let g = table.gdi().unwrap();
    assert_eq!(
        g.control_trials as u64,
        want["control_trials"].as_u64().unwrap()
    );
    assert_eq!(
        g.cohort_trials as u64,
        want["cohort_trials"].as_u64().unwrap()
    );
    assert_eq!(g.features, 15);
    assert!((g.ln_distance_mean - want["ln_distance_mean"].as_f64().unwrap()).abs() < 1e-10);
    assert!((g.ln_distance_sd - want["ln_distance_sd"].as_f64().unwrap()).abs() < 1e-10);
    let mut compared = 0;
    for leg in want["legs"].as_array().unwrap() {
        let key = LegKey::new(
            leg["patient_id"].as_str().unwrap(),
            Side::parse(leg["side"].as_str().unwrap()).unwrap(),
            leg["visit_date"].as_str().unwrap().parse().unwrap(),
        );
        let row = table.legs().iter().find(|l| l.key == key).unwrap();
        let got = table.value(row, Parameter::Gdi, "");
        match (leg["gdi"].as_f64(), got) {
            (Some(a), Some(b)) => {
                assert!((a - b).abs() < TOL_GDI, "{key}: numpy {a}, gaitkit {b}");
                compared += 1;
            }
            (a, b) => assert_eq!(a, b, "{key}"),
        }
    }
    assert_eq!(compared, table.legs().len());
}

#[test]
fn the_controls_score_100_on_average_with_sd_10() {
    // Scored as a cohort of their own: the control trials' GDI has mean 100 and SD 10
    // by construction (the numpy reference's values agree).
    let want = expected();
    assert!((want["control_trial_gdi_mean"].as_f64().unwrap() - 100.0).abs() < 1e-9);
    assert!((want["control_trial_gdi_sd"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    let path = controls_path();
    let kin = Kinematics::read_with(
        std::slice::from_ref(&path),
        &ReadOptions::default().with_trial_curves(),
    )
    .unwrap();
    let controls = GdiControls::from_kinematics(&path, &kin).unwrap();
    let model = gaitstats::gdi::GdiModel::fit(&controls, &[]).unwrap();
    let scores: Vec<f64> = controls.vectors().iter().map(|v| model.score(v)).collect();
    let n = scores.len() as f64;
    let mean = scores.iter().sum::<f64>() / n;
    let sd = (scores.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!((mean - 100.0).abs() < 1e-9, "mean {mean}");
    assert!((sd - 10.0).abs() < 1e-9, "sd {sd}");
    // Control legs (with the sample's legs in the basis) against the reference.
    let (_, sample_kin, cohort) = sample();
    let table = ParamTable::compute(&cohort, &sample_kin, &Window::defaults())
        .with_gdi(&sample_kin, &controls)
        .unwrap();
    let cohort_vectors: Vec<Vec<f64>> = table
        .legs()
        .iter()
        .filter_map(|l| sample_kin.get(&l.key)?.trial_curves())
        .flat_map(|ts| ts.iter().filter_map(gaitstats::gdi::gait_vector))
        .collect();
    let model = gaitstats::gdi::GdiModel::fit(&controls, &cohort_vectors).unwrap();
    for leg in want["control_legs"].as_array().unwrap() {
        let l = kin
            .legs()
            .find(|l| {
                l.key().patient_id == leg["patient_id"].as_str().unwrap()
                    && l.key().side.to_string() == leg["side"].as_str().unwrap()
            })
            .unwrap();
        let got = model.leg(l.trial_curves().unwrap()).unwrap();
        let a = leg["gdi"].as_f64().unwrap();
        assert!(
            (a - got).abs() < TOL_GDI,
            "{}: numpy {a}, gaitkit {got}",
            l.key()
        );
    }
}

#[test]
fn gdi_is_a_leg_level_parameter_of_the_analysis() {
    let (legs, kin, cohort) = sample();
    let controls = GdiControls::read(&controls_path()).unwrap();
    let mut config = AnalysisConfig::new(AnalysisConfig::study_windows());
    config.correlations = vec![CorrelationSpec {
        group: "diplegia".into(),
        window: None,
        x: Parameter::Gdi,
        y: Parameter::Gps,
        condition: None,
        method: Default::default(),
        ci: Default::default(),
    }];
    // Without controls: an error naming the flag.
    let err = analysis::run(&cohort, &kin, &legs, &config).unwrap_err();
    assert!(err.to_string().contains("--gdi-controls"), "{err}");
    let inputs = LegInputs {
        gdi_controls: Some(&controls),
        ..LegInputs::default()
    };
    let report = analysis::run_with(&cohort, &kin, &legs, &config, inputs).unwrap();
    let c = &report.correlations[0];
    // The further from the controls, the lower the GDI and the higher the GPS.
    assert!(c.stats.rho.unwrap() < -0.5, "{:?}", c.stats.rho);
}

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
use gaitstats::gdi::{GdiBasis, GdiControls};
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

/// A lab's basis file (`--gdi-basis`): `tests/data/gdi/basis_controls.csv`, written by
/// the numpy reference (the controls' own first 15 right singular vectors, a basis
/// gaitkit does not fit), read and used for the features; every sample leg's GDI
/// against the reference's `basis_file` values (1e-8 points; the file's 17
/// significant digits keep the basis to ~1e-16).
#[test]
fn a_lab_basis_file_gives_the_numpy_reference() {
    let want = &expected()["basis_file"];
    let (_, kin, cohort) = sample();
    let basis = root().join(want["file"].as_str().unwrap());
    let controls = GdiControls::read_with_basis(&controls_path(), Some(&basis)).unwrap();
    let table = ParamTable::compute(&cohort, &kin, &Window::defaults())
        .with_gdi(&kin, &controls)
        .unwrap();
    let g = table.gdi().unwrap();
    assert_eq!(g.features, 15);
    assert_eq!(
        g.basis.as_deref(),
        Some(basis.display().to_string().as_str())
    );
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

/// gaitkit's own fitted basis written in the file format and read back scores every
/// leg identically (to the bit): the writer's shortest round-trip decimals.
#[test]
fn a_written_basis_read_back_gives_identical_gdi() {
    let (_, kin, cohort) = sample();
    let controls = GdiControls::read(&controls_path()).unwrap();
    let fitted = ParamTable::compute(&cohort, &kin, &Window::defaults())
        .with_gdi(&kin, &controls)
        .unwrap();
    let cohort_vectors: Vec<Vec<f64>> = fitted
        .legs()
        .iter()
        .filter_map(|l| kin.get(&l.key)?.trial_curves())
        .flat_map(|ts| ts.iter().filter_map(gaitstats::gdi::gait_vector))
        .collect();
    let model = gaitstats::gdi::GdiModel::fit(&controls, &cohort_vectors).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("basis.csv");
    std::fs::write(&file, model.basis_csv()).unwrap();
    let read = GdiBasis::read(&file).unwrap();
    assert_eq!(read.matrix(), model.basis());
    let with_file = ParamTable::compute(&cohort, &kin, &Window::defaults())
        .with_gdi(&kin, &controls.clone().with_basis(read))
        .unwrap();
    let mut compared = 0;
    for (a, b) in fitted.legs().iter().zip(with_file.legs()) {
        let (x, y) = (
            fitted.value(a, Parameter::Gdi, ""),
            with_file.value(b, Parameter::Gdi, ""),
        );
        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "{}", a.key);
        compared += usize::from(x.is_some());
    }
    assert!(compared > 100, "{compared}");
    let (f, w) = (fitted.gdi().unwrap(), with_file.gdi().unwrap());
    assert_eq!(f.ln_distance_mean.to_bits(), w.ln_distance_mean.to_bits());
    assert_eq!(f.ln_distance_sd.to_bits(), w.ln_distance_sd.to_bits());
}

/// Each fault of a basis file is an error naming the file and, where it is about one,
/// the row (header = 1) and column.
#[test]
fn a_bad_basis_file_is_an_error_naming_row_and_column() {
    let good = std::fs::read_to_string(root().join("tests/data/gdi/basis_controls.csv")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("basis.csv");
    let check = |text: String, row: Option<usize>, column: Option<&str>, words: &str| {
        std::fs::write(&file, text).unwrap();
        let err = GdiBasis::read(&file).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("basis.csv"), "{msg}");
        assert!(msg.contains(words), "{msg}");
        match err {
            gaitstats::Error::Input {
                row: r, column: c, ..
            } => {
                assert_eq!(r, row, "{msg}");
                assert_eq!(c.as_deref(), column, "{msg}");
            }
            other => panic!("{other}"),
        }
    };
    let with = |i: usize, line: String| {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        l[i] = line;
        l.join("\n") + "\n"
    };
    // The header.
    check(
        with(0, lines[0].replacen("variable", "angle", 1)),
        Some(1),
        Some("angle"),
        "`variable`",
    );
    check(
        "variable,pct\n".into(),
        Some(1),
        None,
        "1 to 459 feature columns",
    );
    // A missing row, one too many.
    check(lines[..459].join("\n") + "\n", None, None, "ends after 458");
    check(
        good.clone() + lines[459] + "\n",
        Some(461),
        None,
        "one more",
    );
    // A row of another angle or sample, a short row, a non-finite cell.
    check(
        with(52, lines[52].replacen("pelvis_obliquity", "pelvis_tilt", 1)),
        Some(53),
        Some("variable"),
        "`pelvis_obliquity` at 0 %",
    );
    check(
        with(3, lines[3].replacen(",4,", ",5,", 1)),
        Some(4),
        Some("pct"),
        "at 4 %",
    );
    let short: Vec<&str> = lines[10].split(',').collect();
    check(with(10, short[..5].join(",")), Some(11), None, "5 fields");
    let mut cells: Vec<String> = lines[7].split(',').map(str::to_owned).collect();
    cells[4] = "NaN".into();
    check(
        with(7, cells.join(",")),
        Some(8),
        Some("feature_3"),
        "finite",
    );
    // Not orthonormal: a column scaled, two columns the same.
    let scaled: String = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let mut c: Vec<String> = l.split(',').map(str::to_owned).collect();
            c[6] = (c[6].parse::<f64>().unwrap() * 1.01).to_string();
            format!("{}\n", c.join(","))
        })
        .collect();
    check(scaled, None, Some("feature_5"), "length²");
    let twin: String = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let mut c: Vec<String> = l.split(',').map(str::to_owned).collect();
            c[3] = c[2].clone();
            format!("{}\n", c.join(","))
        })
        .collect();
    check(
        twin,
        None,
        Some("feature_2"),
        "inner product with `feature_1`",
    );
}

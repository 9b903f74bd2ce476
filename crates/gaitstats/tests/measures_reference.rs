//! The per-trial measures (`PARAMETER@WINDOW:max|min|range|argmax|argmin`, the value
//! at foot off) and the windows bounded by each trial's events, on the shipped sample
//! `data/sample/` against an independent numpy implementation.
//!
//! Expected values: `tests/reference/measures_expected.json`, written once by
//! `tests/reference/measures_reference.py` (numpy only; its version is recorded in the
//! JSON) from the raw rows of `data/sample/kinematics.csv`: 27 legs (the first twelve
//! of the file, both sampling grids and legs with empty kinetics, then every
//! fifteenth), four parameters (knee flexion, plantarflexion, hip flexion, ankle
//! power), windows stance, swing, early_swing (foot off to half of swing) and
//! late_stance (half of stance to foot off). Tolerances: 1e-9 absolute (deg, W/kg,
//! % of cycle): both sides average at most five trials of the same resampled samples;
//! only the order of the additions differs.

use std::path::PathBuf;

use gaitstats::measure::resolve_spec;
use gaitstats::window::{Bound, Window};
use gaitstats::{Cohort, Kinematics, LegKey, LegsTable, ParamTable, ReadOptions, Side};
use serde_json::Value;

/// Absolute tolerance on every value.
const TOL: f64 = 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn per_trial_measures_equal_the_numpy_reference_on_the_shipped_sample() {
    let path = root().join("tests/reference/measures_expected.json");
    let expected: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let kin = Kinematics::read_with(
        &[root().join("data/sample/kinematics.csv")],
        &ReadOptions::default().with_trial_curves(),
    )
    .unwrap();
    let legs = LegsTable::read(&root().join("data/sample/legs.csv")).unwrap();
    // Every leg in: the reference legs are taken from the file, criteria or not.
    let cohort = Cohort::apply(&legs, &kin, &gaitstats::Preset::None.criteria()).unwrap();
    let mut windows = Window::defaults();
    windows.push(
        Window::bounded(
            "early_swing",
            Bound::FootOff,
            Bound::Swing { fraction: 0.5 },
        )
        .unwrap(),
    );
    windows.push(Window::parse("late_stance=stance:0.5:foot_off").unwrap());
    let first = &expected["legs"][0]["values"];
    let specs: Vec<(String, gaitstats::Parameter, String)> = first
        .as_object()
        .unwrap()
        .keys()
        .map(|k| {
            let (p, w) = resolve_spec(k, &mut windows).unwrap();
            (k.clone(), p, w.unwrap())
        })
        .collect();
    let table = ParamTable::compute(&cohort, &kin, &windows);
    let mut compared = 0;
    for leg in expected["legs"].as_array().unwrap() {
        let key = LegKey::new(
            leg["patient_id"].as_str().unwrap(),
            Side::parse(leg["side"].as_str().unwrap()).unwrap(),
            leg["visit_date"].as_str().unwrap().parse().unwrap(),
        );
        let Some(row) = table.legs().iter().find(|l| l.key == key) else {
            // A leg the cohort excludes (no legs-table row) is not compared.
            continue;
        };
        assert_eq!(row.trials as u64, leg["trials"].as_u64().unwrap(), "{key}");
        for (name, p, w) in &specs {
            let want = leg["values"][name].as_f64();
            let got = table.value(row, *p, w);
            match (want, got) {
                (Some(a), Some(b)) => {
                    assert!((a - b).abs() <= TOL, "{key} {name}: numpy {a}, gaitkit {b}");
                    compared += 1;
                }
                (None, None) => {}
                _ => panic!("{key} {name}: numpy {want:?}, gaitkit {got:?}"),
            }
        }
    }
    assert!(compared > 2000, "only {compared} values compared");
}

#[test]
fn measures_need_each_trials_curves() {
    // Read without the trials: the per-trial measures have no value, the mean has.
    let kin = Kinematics::read(&[root().join("data/sample/kinematics.csv")]).unwrap();
    let legs = LegsTable::read(&root().join("data/sample/legs.csv")).unwrap();
    let cohort = Cohort::apply(&legs, &kin, &gaitstats::Preset::None.criteria()).unwrap();
    let mut windows = Window::defaults();
    let (p, w) = resolve_spec("knee_flexion@swing:max", &mut windows).unwrap();
    let table = ParamTable::compute(&cohort, &kin, &windows);
    assert!(!table.has_trial_curves());
    let leg = &table.legs()[0];
    assert_eq!(table.value(leg, p, w.as_deref().unwrap()), None);
    assert!(table.value(leg, p, "swing").is_some());
}

//! The gait indices of Baker et al. (2009) — GVS per variable, GPS per leg, overall GPS
//! (the MAP's numbers), each the mean over the leg's cycles of the cycles' scores, the
//! mean of ln GPS, and the scores of the trial-averaged curve — on the shipped sample
//! `data/sample/` against an independent numpy implementation.
//!
//! Expected values: `tests/reference/gait_indices_expected.json`, written once by
//! `tests/reference/gait_indices_reference.py` (numpy only; its version is recorded in
//! the JSON) from `data/sample/kinematics.csv` and the Free-speed rows of the shipped
//! Schwartz et al. (2008) table; also the SD over a leg's trials at 50 % of the cycle
//! and of its toe-off (the patient page's ± SD band). Tolerance: 1e-10 deg absolute on every score (both
//! sides round differently only in the last bits of sums of ≤ 51 squares).

use std::collections::BTreeMap;
use std::path::PathBuf;

use gaitstats::indices::{LegScores, MovementAnalysisProfile, GPS_VARIABLES};
use gaitstats::normative::NormativeTable;
use gaitstats::{Kinematics, LegKey, Side};
use serde_json::Value;

/// Absolute tolerance on every score, deg.
const TOL_DEG: f64 = 1e-10;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn expected() -> Value {
    let path = root().join("tests/reference/gait_indices_expected.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

fn key(patient: &str, side: &str, visit: &str) -> LegKey {
    LegKey::new(patient, Side::parse(side).unwrap(), visit.parse().unwrap())
}

#[test]
fn gvs_gps_and_overall_gps_equal_the_numpy_reference_on_the_shipped_sample() {
    let kin = Kinematics::read(&[root().join("data/sample/kinematics.csv")]).unwrap();
    let set = NormativeTable::schwartz2008()
        .unwrap()
        .at_speed("Free")
        .unwrap();
    let exp = expected();
    let legs = exp["legs"].as_array().unwrap();
    assert_eq!(
        legs.len(),
        kin.len(),
        "every leg of the sample is in the reference"
    );
    let mut scores: BTreeMap<LegKey, LegScores> = BTreeMap::new();
    let mut worst = 0.0f64;
    let mut check = |what: String, got: Option<f64>, want: f64| {
        let got = got.unwrap_or_else(|| panic!("{what}: not computed"));
        let err = (got - want).abs();
        worst = worst.max(err);
        assert!(
            err <= TOL_DEG,
            "{what}: {got} vs numpy {want} (|Δ| = {err:e})"
        );
    };
    for leg in legs {
        let k = key(
            leg["patient_id"].as_str().unwrap(),
            leg["side"].as_str().unwrap(),
            leg["visit_date"].as_str().unwrap(),
        );
        let curves = kin.get(&k).unwrap();
        let s = LegScores::compute(curves, &set).unwrap();
        // The SD over trials the patient page draws (numpy std, ddof 1).
        for c in GPS_VARIABLES {
            let want = leg["sd_at_50pct_deg"][c.name()].as_f64().unwrap();
            check(
                format!("{k} SD {} at 50 %", c.name()),
                curves.column_sd(c).map(|sd| sd[50]),
                want,
            );
        }
        let want = leg["foot_off_sd_pct"].as_f64().unwrap();
        check(format!("{k} toe-off SD"), Some(curves.foot_off_sd()), want);
        assert_eq!(s.cycles().len() as u64, leg["cycles"].as_u64().unwrap());
        for c in GPS_VARIABLES {
            let want = leg["gvs_deg"][c.name()].as_f64().unwrap();
            check(format!("{k} GVS {}", c.name()), s.gvs(c), want);
            let want = leg["gvs_mean_curve_deg"][c.name()].as_f64().unwrap();
            check(
                format!("{k} GVS {} of the mean curve", c.name()),
                s.gvs_mean_curve(c),
                want,
            );
        }
        check(
            format!("{k} GPS"),
            s.gps(),
            leg["gps_deg"].as_f64().unwrap(),
        );
        check(
            format!("{k} mean ln GPS"),
            s.gps_ln(),
            leg["gps_ln_deg"].as_f64().unwrap(),
        );
        check(
            format!("{k} GPS of the mean curve"),
            s.gps_mean_curve(),
            leg["gps_mean_curve_deg"].as_f64().unwrap(),
        );
        scores.insert(k, s);
    }
    let visits = exp["visits"].as_array().unwrap();
    assert_eq!(visits.len(), 112);
    for v in visits {
        let (p, d) = (
            v["patient_id"].as_str().unwrap(),
            v["visit_date"].as_str().unwrap(),
        );
        assert_eq!(v["n_gvs"].as_u64(), Some(15));
        let map = MovementAnalysisProfile {
            left: scores[&key(p, "L", d)].clone(),
            right: scores[&key(p, "R", d)].clone(),
        };
        check(
            format!("{p} {d} overall GPS"),
            map.overall_gps(),
            v["overall_gps_deg"].as_f64().unwrap(),
        );
        check(
            format!("{p} {d} overall GPS of the mean curves"),
            map.overall_gps_mean_curve(),
            v["overall_gps_mean_curve_deg"].as_f64().unwrap(),
        );
    }
    println!("largest |Δ| against numpy: {worst:e} deg");
}

#[test]
fn a_normative_file_without_a_gps_variable_is_an_error_naming_it() {
    let kin = Kinematics::read(&[root().join("data/sample/kinematics.csv")]).unwrap();
    let text: String = gaitstats::normative::SCHWARTZ_2008_CSV
        .lines()
        .filter(|l| !l.contains(",hip_adduction,"))
        .map(|l| format!("{l}\n"))
        .collect();
    let set = NormativeTable::parse(&text, std::path::Path::new("lab.csv"), "lab.csv")
        .unwrap()
        .at_speed("Free")
        .unwrap();
    let leg = kin.legs().next().unwrap();
    let err = LegScores::compute(leg, &set).unwrap_err().to_string();
    assert!(
        err.contains("lab.csv") && err.contains("hip_adduction"),
        "{err}"
    );
}

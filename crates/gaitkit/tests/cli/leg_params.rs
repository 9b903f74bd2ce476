//! End-to-end tests of the leg-level parameters (`gps`, `gvs_<variable>`, the
//! spatiotemporal ones) and the optional-column parameters in `gaitkit analyze` and
//! `gaitkit params`.
//!
//! Expected numbers come from `tests/reference/leg_params_reference.py` (numpy, pandas,
//! scipy.stats recomputing the GPS of Baker et al. 2009, the leg means and the tests from
//! the CSVs), stored in `tests/reference/leg_params_expected.json`. Tolerances:
//! gaitstats::stats::prec (1e-10 relative; p-values below 1e-10 to 1e-12 absolute).
//! The C3D fixture is `tests/data/leg_params` (three Plug-in Gait captures of
//! tests/data/c3d imported by `gaitkit import-c3d`; its study.toml says how).

use gaitstats::stats::prec::{p_matches, relative_matches};
use serde_json::Value;

use crate::common::{gaitkit, json_of, root, stdout_of};

const STUDY: &str = "tests/data/leg_params/study.toml";

fn expected() -> Value {
    let path = root().join("tests/reference/leg_params_expected.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn close(what: &str, got: &Value, want: &Value) {
    let (g, w) = (got.as_f64().unwrap(), want.as_f64().unwrap());
    assert!(relative_matches(g, w), "{what}: {g} vs scipy {w}");
}

fn close_p(what: &str, got: &Value, want: &Value) {
    let (g, w) = (got.as_f64().unwrap(), want.as_f64().unwrap());
    assert!(p_matches(g, w), "{what}: p {g} vs scipy {w}");
}

fn check_t(what: &str, row: &Value, want: &Value) {
    assert_eq!(row["test"], "student", "{what}");
    assert_eq!(row["n_a"], want["n_a"], "{what}");
    assert_eq!(row["n_b"], want["n_b"], "{what}");
    for k in ["mean_a", "mean_b", "t", "df"] {
        close(&format!("{what} {k}"), &row[k], &want[k]);
    }
    close_p(what, &row["p"], &want["p"]);
}

/// Spearman of gps with ankle_plantarflexion over stance per group, and the Student
/// t-test of gps between the groups, on the shipped sample.
#[test]
fn gps_correlates_and_compares_on_the_shipped_sample() {
    let e = &expected()["sample"];
    let j = json_of(&[
        "analyze",
        "--x",
        "gps",
        "--y",
        "ankle_plantarflexion",
        "--windows",
        "stance",
        "--compare",
        "gps,knee_flexion@stance",
        "--format",
        "json",
    ]);
    let corr = j["correlations"].as_array().unwrap();
    assert_eq!(corr.len(), 2);
    for c in corr {
        let g = c["group"].as_str().unwrap();
        assert_eq!(c["x"], "gps");
        assert_eq!(c["y"], "ankle_plantarflexion");
        assert_eq!(c["window"], "stance");
        let want = &e["correlations"][g];
        assert_eq!(c["n"], want["n"], "{g}");
        close(&format!("{g} rho"), &c["rho"], &want["rho"]);
        close_p(g, &c["p"], &want["p"]);
    }
    let comp = &j["comparisons"][0];
    assert_eq!(comp["parameter"], "gps");
    assert_eq!(
        comp["window"],
        Value::Null,
        "a leg-level parameter has no window"
    );
    assert_eq!(comp["unit"], "deg");
    check_t("gps", comp, &e["comparison"]);
    // The leg-level descriptives have no window either.
    let d = j["descriptives"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["parameter"] == "gps")
        .unwrap();
    assert_eq!(d["window"], Value::Null);
}

/// A spatiotemporal and an optional-column parameter compared between left and right
/// legs of the imported captures (study file with `[data] spatiotemporal`).
#[test]
fn spatiotemporal_and_optional_column_parameters_compare_on_imported_c3d() {
    let e = &expected()["fixture"];
    let j = json_of(&["analyze", "--study", STUDY, "--format", "json"]);
    let comps = j["comparisons"].as_array().unwrap();
    let find = |p: &str| comps.iter().find(|c| c["parameter"] == p).unwrap();
    let ws = find("walking_speed");
    assert_eq!(ws["unit"], "m/s");
    assert_eq!(ws["window"], Value::Null);
    check_t("walking_speed", ws, &e["walking_speed"]);
    let kr = find("knee_rotation");
    assert_eq!(kr["window"], "stance");
    assert_eq!(kr["unit"], "deg");
    check_t("knee_rotation@stance", kr, &e["knee_rotation@stance"]);
    // Two leg-level parameters: one correlation per group, without a window.
    let corr = j["correlations"].as_array().unwrap();
    assert_eq!(corr.len(), 1);
    assert_eq!(corr[0]["window"], Value::Null);
    // The same through --spatiotemporal on the flags.
    let j = json_of(&[
        "analyze",
        "--legs",
        "tests/data/leg_params/legs.csv",
        "--kinematics",
        "tests/data/leg_params/kinematics.csv",
        "--spatiotemporal",
        "tests/data/leg_params/spatiotemporal.csv",
        "--study",
        STUDY,
        "--compare",
        "walking_speed",
        "--groups",
        "left,right",
        "--format",
        "json",
    ]);
    check_t(
        "walking_speed (flags)",
        &j["comparisons"][0],
        &e["walking_speed"],
    );
}

/// `params` writes the optional-column parameters and the spatiotemporal means.
#[test]
fn params_writes_optional_and_spatiotemporal_columns() {
    let stdout = stdout_of(gaitkit().args(["params", "--study", STUDY, "--out", "-"]));
    let mut rd = csv::Reader::from_reader(stdout.as_slice());
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "knee_rotation_stance_deg",
        "hip_power_stance_W_per_kg",
        "hip_moment_sagittal_stance_Nm_per_kg",
        "gps_deg",
        "walking_speed_m_s",
        "cadence_steps_per_min",
        "spatiotemporal_foot_off_pct",
    ] {
        assert!(header.iter().any(|h| h == col), "{col} in {header:?}");
    }
    // The walking speed of the left legs, whose mean the reference compares.
    let k = header
        .iter()
        .position(|h| h == "walking_speed_m_s")
        .unwrap();
    let side = header.iter().position(|h| h == "side").unwrap();
    let left: Vec<f64> = rd
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[side] == "L")
        .map(|r| r[k].parse().unwrap())
        .collect();
    assert_eq!(left.len(), 3);
    let mean = left.iter().sum::<f64>() / left.len() as f64;
    let want = expected()["fixture"]["walking_speed"]["mean_a"]
        .as_f64()
        .unwrap();
    assert!(relative_matches(mean, want), "{mean} vs {want}");
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let out = gaitkit().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
}

#[test]
fn missing_data_and_bad_syntax_are_errors_naming_parameter_and_file() {
    // The shipped sample has no optional columns and no spatiotemporal table.
    fails_with(
        &["analyze", "--compare", "knee_rotation@stance"],
        &[
            "knee_rotation",
            "kinematics.csv",
            "no `knee_rotation` column",
        ],
    );
    fails_with(
        &["analyze", "--compare", "cadence"],
        &["cadence", "no spatiotemporal table"],
    );
    fails_with(
        &["analyze", "--compare", "gps@stance"],
        &["leg-level", "gps"],
    );
    fails_with(
        &["analyze", "--compare", "knee_flexion"],
        &["knee_flexion@stance"],
    );
    fails_with(
        &["curves", "--variables", "gps"],
        &["leg-level", "no curve"],
    );
    // A spatiotemporal row whose leg is not in the legs table names file and row.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("st.csv");
    let text =
        std::fs::read_to_string(root().join("tests/data/leg_params/spatiotemporal.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[3] = lines[3].replacen("C1,", "C9,", 1);
    std::fs::write(&bad, lines.join("\n") + "\n").unwrap();
    let bad = bad.display().to_string();
    fails_with(
        &[
            "analyze",
            "--study",
            STUDY,
            "--spatiotemporal",
            &bad,
            "--format",
            "json",
        ],
        &["st.csv", "row 4", "C9", "not in the legs table"],
    );
}

/// A paired design with a leg-level parameter: left_right paired t of gps (involved
/// against the other leg), criteria off, on the shipped sample.
#[test]
fn gps_in_a_left_right_design() {
    let e = &expected()["sample"]["left_right_gps"];
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("lr.toml");
    std::fs::write(
        &study,
        "name = \"lr\"\n[criteria]\npreset = \"none\"\n[[groups]]\nname = \"hemiplegia\"\ncolumn = \"diagnosis\"\nvalues = [\"hemiplegia\"]\n[[comparisons]]\ndesign = \"left_right\"\ngroups = [\"hemiplegia\"]\nparameters = [\"gps\"]\n",
    )
    .unwrap();
    let study = study.display().to_string();
    let j = json_of(&[
        "analyze",
        "--study",
        &study,
        "--legs",
        "data/sample/legs.csv",
        "--kinematics",
        "data/sample/kinematics.csv",
        "--format",
        "json",
    ]);
    let c = &j["comparisons"][0];
    assert_eq!(c["design"], "left_right");
    assert_eq!(c["parameter"], "gps");
    assert_eq!(c["window"], Value::Null);
    assert_eq!(c["n_pairs"], e["n_pairs"]);
    for k in ["mean_a", "mean_b", "t"] {
        close(&format!("left_right gps {k}"), &c[k], &e[k]);
    }
    close_p("left_right gps", &c["p"], &e["p"]);
}

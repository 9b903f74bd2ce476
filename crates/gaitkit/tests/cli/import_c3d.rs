//! End-to-end tests of `gaitkit import-c3d` on the real files in tests/data/c3d (public
//! BTKData samples, see tests/data/c3d-corpus/README.md). Expected values come from the
//! ezc3d and scipy references stored under tests/reference/ (see c3d_reference.py,
//! emg_reference.py).

use std::path::Path;

use predicates::prelude::*;
use serde_json::Value;

use crate::common::{failure, gaitkit, root, stdout_of};

/// Same bound as gait-c3d's reference tests: ezc3d and gaitkit decode the same floats;
/// the CSV writes shortest round-trip decimals, so only operation order differs (deg).
const ANGLE_TOL_DEG: f64 = 1e-6;

const HEADER: &str = "patient_id,side,visit_date,trial,cycle_pct,foot_off_pct,pelvis_tilt,pelvis_obliquity,pelvis_rotation,hip_flexion,hip_adduction,hip_rotation,knee_flexion,ankle_dorsiflexion,foot_progression,ankle_moment,ankle_power";

fn reference(rel: &str) -> Value {
    let p = root().join("tests/reference").join(rel);
    serde_json::from_str(&std::fs::read_to_string(p).expect("reference file")).expect("JSON")
}

pub(crate) fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).expect("csv");
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// |got − want| ≤ rel·|want|.
fn assert_close(got: f64, want: f64, rel: f64) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{got} vs {want} (relative bound {rel:e})"
    );
}

const WALKING: [&str; 3] = ["PiG_Motion-FlatFoot-Full", "PiG_Motion3_FF", "PlugInC3D"];

#[test]
fn imports_the_directory_and_matches_ezc3d() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("kinematics.csv");
    let assert = gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d",
            "--visit-date",
            "2020-01-01",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    // The two unreadable files are listed with their errors, by name.
    assert!(
        stdout.contains("Empty.c3d") && stdout.contains("the file is empty"),
        "{stdout}"
    );
    assert!(
        stdout.contains("badParameterOffset.c3d") && stdout.contains("malformed parameter section"),
        "{stdout}"
    );

    let text = std::fs::read_to_string(&out).unwrap();
    // The required columns first, then the optional ones these files hold.
    let header_line = text.lines().next().unwrap();
    assert!(
        header_line.starts_with(&format!("{HEADER},")),
        "{header_line}"
    );
    let header: Vec<&str> = header_line.split(',').collect();
    let optional: Vec<&str> = header[HEADER.split(',').count()..].to_vec();
    assert!(optional.contains(&"knee_adduction") && optional.contains(&"hip_power"));
    let (_, rows) = read_csv(&out);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut expected_rows = 0;
    for stem in WALKING {
        let r = reference(&format!("c3d/{stem}.json"));
        let patient = r["subject_names"][0].as_str().unwrap();
        for side in ["L", "R"] {
            let cycles = r["sides"][side]["cycles"].as_array().unwrap();
            expected_rows += 101 * cycles.len();
            for (k, c) in cycles.iter().enumerate() {
                let trial = format!("{stem}_{side}{}", k + 1);
                let mine: Vec<&Vec<String>> = rows
                    .iter()
                    .filter(|row| row[col("trial")] == trial)
                    .collect();
                assert_eq!(mine.len(), 101, "{trial}");
                for (p, row) in mine.iter().enumerate() {
                    assert_eq!(row[col("patient_id")], patient);
                    assert_eq!(row[col("side")], side);
                    assert_eq!(row[col("visit_date")], "2020-01-01");
                    assert_eq!(row[col("cycle_pct")], p.to_string());
                    let fo: f64 = row[col("foot_off_pct")].parse().unwrap();
                    assert_close(fo, c["foot_off_pct"].as_f64().unwrap(), 1e-14);
                    for a in [
                        "pelvis_tilt",
                        "pelvis_obliquity",
                        "pelvis_rotation",
                        "hip_flexion",
                        "hip_adduction",
                        "hip_rotation",
                        "knee_flexion",
                        "ankle_dorsiflexion",
                        "foot_progression",
                    ] {
                        let got: f64 = row[col(a)].parse().unwrap();
                        let want = c["angles"][a][p].as_f64().unwrap();
                        assert!(
                            (got - want).abs() <= ANGLE_TOL_DEG,
                            "{trial} {a} {p}%: {got} vs ezc3d {want}"
                        );
                    }
                    for k in ["ankle_moment", "ankle_power"] {
                        assert_eq!(row[col(k)].is_empty(), c[k].is_null(), "{trial} {k}");
                    }
                    // Optional columns: ezc3d's curve, or empty where it has none.
                    for k in &optional {
                        let want = &c["optional"][*k];
                        let cell = &row[col(k)];
                        if want.is_null() {
                            assert!(cell.is_empty(), "{trial} {k}: {cell}");
                        } else {
                            let got: f64 = cell.parse().unwrap();
                            let w = want[p].as_f64().unwrap();
                            assert!(
                                (got - w).abs() <= ANGLE_TOL_DEG,
                                "{trial} {k} {p}%: {got} vs {w}"
                            );
                        }
                    }
                }
            }
        }
        assert!(stdout.contains(&format!("{stem}.c3d")), "{stdout}");
    }
    assert_eq!(rows.len(), expected_rows);
}

#[test]
fn unreadable_files_alone_are_errors_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    for (file, what) in [
        ("Empty.c3d", "the file is empty (0 bytes)"),
        (
            "badParameterOffset.c3d",
            "malformed parameter section at byte",
        ),
    ] {
        gaitkit()
            .args([
                "import-c3d",
                &format!("tests/data/c3d/{file}"),
                "--visit-date",
                "2020-01-01",
                "--out",
            ])
            .arg(tmp.path().join("k.csv"))
            .assert()
            .code(1)
            .stderr(predicate::str::contains(file).and(predicate::str::contains(what)))
            .stderr(predicate::str::contains("panicked").not());
    }
    // --strict stops at the first unreadable file even when others are fine.
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d",
            "--strict",
            "--visit-date",
            "2020-01-01",
            "--out",
        ])
        .arg(tmp.path().join("k.csv"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("Empty.c3d"));
}

#[test]
fn a_visit_date_is_required_when_the_file_has_none() {
    let tmp = tempfile::tempdir().unwrap();
    gaitkit()
        .args(["import-c3d", "tests/data/c3d/PlugInC3D.c3d", "--out"])
        .arg(tmp.path().join("k.csv"))
        .assert()
        .code(1)
        .stderr(
            predicate::str::contains("PlugInC3D.c3d").and(predicate::str::contains("--visit-date")),
        );
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d/PlugInC3D.c3d",
            "--visit-date",
            "2020-02-30",
            "--out",
        ])
        .arg(tmp.path().join("k.csv"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--visit-date"));
}

#[test]
fn patient_option_overrides_the_subject_name() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k.csv");
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d/PiG_Motion3_FF.c3d",
            "--patient",
            "P07",
            "--visit-date",
            "2021-03-04",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let (_, rows) = read_csv(&out);
    assert!(!rows.is_empty());
    assert!(rows.iter().all(|r| r[0] == "P07" && r[2] == "2021-03-04"));
}

/// The EMG fragment of FlatFoot: per leg, mg_terminal_swing = terminal swing active in
/// more than half of the cycles, the per-cycle flags being scipy's (emg_reference.py).
#[test]
fn emg_fragment_matches_scipy_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let emg = tmp.path().join("emg.csv");
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d/PiG_Motion-FlatFoot-Full.c3d",
            "tests/data/c3d/PiG_Motion3_FF.c3d",
            "--visit-date",
            "2020-01-01",
            "--emg-gastrocnemius",
            "R=R_GL,L=L_GL",
            "--emg-out",
        ])
        .arg(&emg)
        .arg("--out")
        .arg(tmp.path().join("k.csv"))
        .assert()
        .success()
        .stdout(predicate::str::contains("not available"));
    let (header, rows) = read_csv(&emg);
    assert_eq!(
        header,
        [
            "patient_id",
            "side",
            "visit_date",
            "mg_terminal_swing",
            "emg_channel",
            "emg_unit",
            "emg_cycles",
            "emg_cycles_active",
            "ts_envelope_mean",
            "ts_threshold",
            "emg_problem"
        ]
    );
    let r = reference("emg/flatfoot_envelopes.json");
    for (side, ch) in [("R", "R_GL"), ("L", "L_GL")] {
        let cycles = r["cycles"][ch].as_array().unwrap();
        let active = cycles
            .iter()
            .filter(|c| c["active"].as_bool().unwrap())
            .count();
        let row = rows
            .iter()
            .find(|x| x[0] == "BELT_C" && x[1] == side)
            .expect("leg row");
        assert_eq!(row[3], (2 * active > cycles.len()).to_string(), "{side}");
        assert_eq!(row[4], ch);
        assert_eq!(row[6], cycles.len().to_string());
        assert_eq!(row[7], active.to_string());
        let mean_ts: f64 = cycles
            .iter()
            .map(|c| c["terminal_swing_mean"].as_f64().unwrap())
            .sum::<f64>()
            / cycles.len() as f64;
        assert_close(row[8].parse::<f64>().unwrap(), mean_ts, 1e-9);
    }
    // PiG_Motion3_FF has no R_GL/L_GL channels: its legs are listed with the reason.
    let ff: Vec<_> = rows.iter().filter(|x| x[0] == "flatFoot").collect();
    assert_eq!(ff.len(), 2);
    assert!(ff
        .iter()
        .all(|x| x[3].is_empty() && x[10].contains("no analog channel")));
}

/// Import the real files, then compute the per-leg parameters on the result.
#[test]
fn import_then_params_runs_clean() {
    let tmp = tempfile::tempdir().unwrap();
    let kin = tmp.path().join("kinematics.csv");
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d",
            "--visit-date",
            "2020-01-01",
            "--out",
        ])
        .arg(&kin)
        .assert()
        .success();
    // A small legs table for the three subjects of the files (ids from SUBJECTS:NAMES).
    let legs = tmp.path().join("legs.csv");
    let mut text = String::from(
        "patient_id,side,diagnosis,involved,visit_date,age_years,body_mass_kg,full_gait_analysis,independent_walker,mg_terminal_swing,last_botox_date,last_casting_date,previous_surgery\n",
    );
    for (p, diag, mass) in [
        ("BELT_C", "hemiplegia", 47.5),
        ("flatFoot", "diplegia", 74.0),
        ("42798", "diplegia", 30.0),
    ] {
        for side in ["L", "R"] {
            text.push_str(&format!(
                "{p},{side},{diag},true,2020-01-01,10,{mass},true,true,true,,,false\n"
            ));
        }
    }
    std::fs::write(&legs, text).unwrap();
    let params = tmp.path().join("p.csv");
    gaitkit()
        .arg("params")
        .arg("--legs")
        .arg(&legs)
        .arg("--kinematics")
        .arg(&kin)
        .args(["--min-pf-ic", "-90"])
        .arg("--out")
        .arg(&params)
        .assert()
        .success();
    let (header, rows) = read_csv(&params);
    assert_eq!(&header[..3], ["patient_id", "side", "visit_date"]);
    // Every leg passes the criteria (plantarflexion threshold lowered to −90°).
    assert_eq!(rows.len(), 6, "{rows:?}");
}

/// `--spatiotemporal-out`: one row per cycle, against the numpy reference
/// (tests/reference/spatiotemporal_reference.py, 1e-9 relative); the first complete cycle
/// of each side of FlatFoot against Nexus's ANALYSIS group is in gait-c3d's tests.
#[test]
fn spatiotemporal_table_per_cycle() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k.csv");
    let st = tmp.path().join("st.csv");
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d",
            "--visit-date",
            "2020-01-01",
            "--out",
        ])
        .arg(&out)
        .arg("--spatiotemporal-out")
        .arg(&st)
        .assert()
        .success();
    let mut rd = csv::Reader::from_path(&st).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(str::to_owned).collect();
    let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    let mut n = 0;
    for stem in WALKING {
        let r = reference(&format!("spatiotemporal/{stem}.json"));
        let mine: Vec<&csv::StringRecord> = rows
            .iter()
            .filter(|row| row[4].ends_with(&format!("{stem}.c3d")))
            .collect();
        let want = r["cycles"].as_array().unwrap();
        assert_eq!(mine.len(), want.len(), "{stem}");
        for (row, w) in mine.iter().zip(want) {
            for (i, h) in header.iter().enumerate().skip(5) {
                match w[h.as_str()].as_f64() {
                    None => assert_eq!(&row[i], "", "{stem} {h}"),
                    Some(b) => {
                        let a: f64 = row[i].parse().unwrap();
                        assert!(
                            (a - b).abs() <= 1e-9 * b.abs().max(1e-12),
                            "{stem} {h}: {a} vs {b}"
                        );
                    }
                }
            }
            n += 1;
        }
    }
    assert_eq!(n, 11);
}

const LEGS_HEADER: &str = "patient_id,side,diagnosis,involved,visit_date,age_years,body_mass_kg,full_gait_analysis,independent_walker,mg_terminal_swing,last_botox_date,last_casting_date,previous_surgery";

/// One Vicon session in two folders, barefoot and with orthoses, the same file name in
/// each: a manifest imports both in one call with their conditions, the trial ids do not
/// clash, and `params` keeps the two conditions apart (the same capture in both, so
/// both conditions' parameters are equal; nothing is pooled or dropped).
#[test]
fn manifest_imports_a_lab_export_with_conditions() {
    let tmp = tempfile::tempdir().unwrap();
    let src = root().join("tests/data/c3d/PiG_Motion-FlatFoot-Full.c3d");
    for dir in ["s1/barefoot", "s1/afo"] {
        std::fs::create_dir_all(tmp.path().join(dir)).unwrap();
        std::fs::copy(&src, tmp.path().join(dir).join("Walk01.c3d")).unwrap();
    }
    let manifest = tmp.path().join("manifest.csv");
    std::fs::write(
        &manifest,
        "file,patient_id,visit_date,condition\ns1/barefoot,P01,2024-03-05,barefoot\ns1/afo,P01,2024-03-05,afo\n",
    )
    .unwrap();
    let kin = tmp.path().join("k.csv");
    let st = tmp.path().join("st.csv");
    gaitkit()
        .args(["import-c3d", "--manifest"])
        .arg(&manifest)
        .arg("--out")
        .arg(&kin)
        .arg("--spatiotemporal-out")
        .arg(&st)
        .assert()
        .success();
    let (header, rows) = read_csv(&kin);
    assert_eq!(
        &header[..5],
        ["patient_id", "side", "visit_date", "condition", "trial"]
    );
    // FlatFoot: 2 left + 3 right cycles per condition, 101 samples each.
    for cond in ["barefoot", "afo"] {
        let n = rows.iter().filter(|r| r[3] == cond).count();
        assert_eq!(n, 5 * 101, "{cond}");
    }
    assert!(rows.iter().all(|r| r[0] == "P01" && r[2] == "2024-03-05"));
    let (st_header, st_rows) = read_csv(&st);
    assert_eq!(st_header[3], "condition");
    assert!(st_rows.iter().any(|r| r[3] == "afo"));

    let legs = tmp.path().join("legs.csv");
    let mut text = format!("{LEGS_HEADER},condition\n");
    for cond in ["barefoot", "afo"] {
        for side in ["L", "R"] {
            text.push_str(&format!(
                "P01,{side},hemiplegia,true,2024-03-05,10,30,true,true,true,,,false,{cond}\n"
            ));
        }
    }
    std::fs::write(&legs, text).unwrap();
    let params = tmp.path().join("p.csv");
    gaitkit()
        .arg("params")
        .arg("--legs")
        .arg(&legs)
        .arg("--kinematics")
        .arg(&kin)
        .args(["--study", "data/studies/orthosis-paired.toml", "--out"])
        .arg(&params)
        .assert()
        .success();
    let (ph, prow) = read_csv(&params);
    assert_eq!(ph[3], "condition");
    assert_eq!(prow.len(), 4, "{prow:?}");
    let trials = ph.iter().position(|h| h == "trials").unwrap();
    let pf = ph
        .iter()
        .position(|h| h == "ankle_plantarflexion_stance_deg")
        .unwrap();
    for side in ["L", "R"] {
        let of = |c: &str| {
            prow.iter()
                .find(|r| r[1] == side && r[3] == c)
                .unwrap_or_else(|| panic!("{side} {c}"))
                .clone()
        };
        let (b, a) = (of("barefoot"), of("afo"));
        // Each condition's leg averages its own cycles (2 left, 3 right), not both folders'.
        assert_eq!(b[trials], if side == "L" { "2" } else { "3" });
        assert_eq!(b[trials], a[trials]);
        assert_eq!(b[pf], a[pf]);
    }
}

/// The same file name in two folders for one leg would give one trial id twice: the
/// import stops and names both paths.
#[test]
fn a_trial_id_clash_across_folders_names_both_paths() {
    let tmp = tempfile::tempdir().unwrap();
    let src = root().join("tests/data/c3d/PiG_Motion-FlatFoot-Full.c3d");
    for dir in ["day1", "day2"] {
        std::fs::create_dir_all(tmp.path().join(dir)).unwrap();
        std::fs::copy(&src, tmp.path().join(dir).join("Walk01.c3d")).unwrap();
    }
    let err = failure(
        gaitkit()
            .arg("import-c3d")
            .arg(tmp.path().join("day1"))
            .arg(tmp.path().join("day2"))
            .args(["--visit-date", "2024-03-05", "--out"])
            .arg(tmp.path().join("k.csv")),
    );
    assert!(err.contains("Walk01_L1"), "{err}");
    for d in ["day1", "day2"] {
        let p = tmp.path().join(d).join("Walk01.c3d");
        assert!(err.contains(&p.display().to_string()), "{err}");
    }
    assert!(!tmp.path().join("k.csv").exists());
}

/// Bad manifests: each error names the manifest, row, column and value.
#[test]
fn manifest_errors_name_row_column_and_value() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(tmp.path().join("a")).unwrap();
    std::fs::copy(
        root().join("tests/data/c3d/PlugInC3D.c3d"),
        tmp.path().join("a/PlugInC3D.c3d"),
    )
    .unwrap();
    let cases = [
        (
            "file,patient_id\na,P1\nmissing_dir,P2\n",
            "row 3, column file: \"missing_dir\"",
        ),
        (
            "file,visit_date\na,2024-02-30\n",
            "row 2, column visit_date: \"2024-02-30\"",
        ),
        ("file,condition\na,bare foot,\n", "row 2"),
        ("file,condition\na,\"a,b\"\n", "row 2, column condition"),
        ("path,patient_id\na,P1\n", "no `file` column"),
        ("file,session\na,1\n", "unknown column `session`"),
        (
            "file\na\na\n",
            "row 3, column file: \"a\" is listed already in row 2",
        ),
        ("file,patient_id\n,P1\n", "row 2, column file: empty"),
    ];
    for (text, want) in cases {
        let m = tmp.path().join("m.csv");
        std::fs::write(&m, text).unwrap();
        let out = gaitkit()
            .args(["import-c3d", "--manifest"])
            .arg(&m)
            .args(["--visit-date", "2024-03-05", "--out"])
            .arg(tmp.path().join("k.csv"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{text:?} was accepted");
        assert!(err.contains(want), "{text:?}: {err}");
        assert!(err.contains("m.csv"), "{text:?}: {err}");
    }
    // Some files with a condition and others without cannot share one table.
    let m = tmp.path().join("m.csv");
    std::fs::write(&m, "file,condition\na,afo\n").unwrap();
    let out = gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d/PiG_Motion3_FF.c3d",
            "--manifest",
        ])
        .arg(&m)
        .args(["--visit-date", "2024-03-05", "--out"])
        .arg(tmp.path().join("k.csv"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("has the condition `afo` but") && err.contains("PiG_Motion3_FF.c3d"),
        "{err}"
    );
}

/// `legs merge`: the EMG fragment sets mg_terminal_swing in one step; the flags equal the
/// fragment's (themselves checked against scipy in emg_fragment_matches_scipy_flags);
/// legs without the channel or without EMG keep their value and are listed as such.
#[test]
fn legs_merge_sets_the_emg_flag_and_lists_every_leg() {
    let tmp = tempfile::tempdir().unwrap();
    let emg = tmp.path().join("emg.csv");
    gaitkit()
        .args([
            "import-c3d",
            "tests/data/c3d/PiG_Motion-FlatFoot-Full.c3d",
            "tests/data/c3d/PiG_Motion3_FF.c3d",
            "--visit-date",
            "2020-01-01",
            "--emg-gastrocnemius",
            "R=R_GL,L=L_GL",
            "--emg-out",
        ])
        .arg(&emg)
        .arg("--out")
        .arg(tmp.path().join("k.csv"))
        .assert()
        .success();
    let (_, frag) = read_csv(&emg);
    let flag = |p: &str, s: &str| {
        frag.iter()
            .find(|r| r[0] == p && r[1] == s)
            .map(|r| r[3].clone())
            .unwrap()
    };
    let legs = tmp.path().join("legs.csv");
    let mut text = format!("{LEGS_HEADER},clinic_note\n");
    // BELT_C's right leg says false in the legs table; its EMG says otherwise.
    text.push_str("BELT_C,R,hemiplegia,true,2020-01-01,10,47.5,true,true,false,,,false,x\n");
    text.push_str("BELT_C,L,hemiplegia,false,2020-01-01,10,47.5,true,true,,,,false,\"a, b\"\n");
    text.push_str("flatFoot,R,diplegia,true,2020-01-01,12,74,true,true,true,,,false,\n");
    text.push_str("OTHER,L,diplegia,true,2020-01-01,9,25,true,true,true,,,false,\n");
    std::fs::write(&legs, &text).unwrap();
    // flatFoot L is in the fragment but not in the legs table: an error naming the row.
    let out_path = tmp.path().join("merged.csv");
    let err = failure(
        gaitkit()
            .args(["legs", "merge", "--legs"])
            .arg(&legs)
            .arg("--emg")
            .arg(&emg)
            .arg("--out")
            .arg(&out_path),
    );
    assert!(
        err.contains("emg.csv: row")
            && err.contains("flatFoot L 2020-01-01 is not in the legs table"),
        "{err}"
    );

    text.push_str("flatFoot,L,diplegia,true,2020-01-01,12,74,,true,true,,,false,\n");
    std::fs::write(&legs, &text).unwrap();
    let stdout = stdout_of(
        gaitkit()
            .args(["legs", "merge", "--format", "json", "--legs"])
            .arg(&legs)
            .arg("--emg")
            .arg(&emg)
            .arg("--out")
            .arg(&out_path),
    );
    let account: Value = serde_json::from_slice(&stdout).unwrap();
    let status = |row: u64| {
        account
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["row"] == row)
            .map(|l| l["status"].as_str().unwrap().to_owned())
            .unwrap()
    };
    let r_flag = flag("BELT_C", "R");
    assert_eq!(
        status(2),
        if r_flag == "false" {
            "unchanged"
        } else {
            "changed"
        }
    );
    assert_eq!(status(3), "set");
    assert_eq!(status(4), "no_usable_emg");
    assert_eq!(status(5), "not_in_emg");
    assert_eq!(status(6), "no_usable_emg");
    let (mh, mrows) = read_csv(&out_path);
    assert_eq!(mh.join(","), format!("{LEGS_HEADER},clinic_note"));
    assert_eq!(mrows.len(), 5);
    let mg = mh.iter().position(|h| h == "mg_terminal_swing").unwrap();
    assert_eq!(mrows[0][mg], r_flag);
    assert_eq!(mrows[1][mg], flag("BELT_C", "L"));
    // Kept as written: no usable EMG (flatFoot has no R_GL) and not in the EMG (OTHER).
    assert_eq!(mrows[2][mg], "true");
    assert_eq!(mrows[3][mg], "true");
    assert_eq!(mrows[1][13], "a, b");
    // The table names the reason for a leg without the channel.
    let out = gaitkit()
        .args(["--wide", "legs", "merge", "--legs"])
        .arg(&legs)
        .arg("--emg")
        .arg(&emg)
        .arg("--out")
        .arg(&out_path)
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("kept: no usable EMG") && table.contains("no analog channel"),
        "{table}"
    );
    // The merged table feeds the cohort as any legs table (without OTHER, who has no
    // kinematics).
    let merged_text = std::fs::read_to_string(&out_path).unwrap();
    let kept: Vec<&str> = merged_text
        .lines()
        .filter(|l| !l.starts_with("OTHER,"))
        .collect();
    let for_cohort = tmp.path().join("merged-for-cohort.csv");
    std::fs::write(&for_cohort, kept.join("\n") + "\n").unwrap();
    gaitkit()
        .args(["cohort", "--legs"])
        .arg(&for_cohort)
        .arg("--kinematics")
        .arg(tmp.path().join("k.csv"))
        .assert()
        .success();
}

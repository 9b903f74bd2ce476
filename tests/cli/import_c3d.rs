//! End-to-end tests of `gaitkit import-c3d` on the real files in tests/data/c3d
//! (copies of ../shared/data/c3d). Expected values come from the ezc3d and scipy
//! references stored under tests/reference/ (see c3d_reference.py, emg_reference.py).

use std::path::Path;

use predicates::prelude::*;
use serde_json::Value;

use crate::common::{gaitkit, root};

/// Same bound as gait-c3d's reference tests: ezc3d and gaitkit decode the same floats;
/// the CSV writes shortest round-trip decimals, so only operation order differs (deg).
const ANGLE_TOL_DEG: f64 = 1e-6;

const HEADER: &str = "patient_id,side,visit_date,trial,cycle_pct,foot_off_pct,pelvis_tilt,pelvis_obliquity,pelvis_rotation,hip_flexion,hip_adduction,hip_rotation,knee_flexion,ankle_dorsiflexion,foot_progression,ankle_moment,ankle_power";

fn reference(rel: &str) -> Value {
    let p = root().join("tests/reference").join(rel);
    serde_json::from_str(&std::fs::read_to_string(p).expect("reference file")).expect("JSON")
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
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

/// Import the shared files, then compute the per-leg parameters on the result.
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

/// Writes a built C3D file into `dir`.
fn built(dir: &Path, name: &str, spec: &crate::c3d_build::Spec) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, spec.build()).unwrap();
    p
}

fn walking(strides: usize) -> crate::c3d_build::Spec {
    let mut s = crate::c3d_build::Spec::pig(0);
    s.events = crate::c3d_build::gait_events(strides, 0.4, 0.05);
    let last = s.events.iter().map(|e| e.2).fold(0.0f32, f32::max);
    s.frames = (last * 100.0) as usize + 20;
    s
}

fn import(file: &Path, out: &Path) -> std::process::Output {
    gaitkit()
        .args(["import-c3d"])
        .arg(file)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// Issue 14's five crash classes of c3dio, end to end: each file built in the test
/// gives a table or a clean error naming the file, never a panic.
#[test]
fn the_five_c3dio_crash_classes_import_or_fail_cleanly() {
    use crate::c3d_build::{Param, Val};
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k.csv");
    // 1. A valid file with 54 events (13 strides per side): every cycle imported.
    let f = built(tmp.path(), "many_events.c3d", &walking(13));
    let o = import(&f, &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (_, rows) = read_csv(&out);
    assert_eq!(rows.len(), 2 * 13 * 101);
    // 2. EVENT:USED negative: an error naming the file and the parameter.
    let mut s = walking(3);
    s.replace.push(Param {
        group: "EVENT".into(),
        name: "USED".into(),
        value: Val::Ints(vec![-1]),
    });
    let f = built(tmp.path(), "neg_used.c3d", &s);
    let o = import(&f, &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("neg_used.c3d")
            && err.contains("EVENT:USED = [-1]")
            && !err.contains("panick"),
        "{err}"
    );
    // 3. FORCE_PLATFORM:CHANNEL missing: imported.
    let mut s = walking(3);
    s.drop.push("FORCE_PLATFORM:CHANNEL".into());
    let o = import(&built(tmp.path(), "no_fp_channel.c3d", &s), &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(read_csv(&out).1.len(), 2 * 3 * 101);
    // 4. Analog count 0 in the header: the parameters decide; imported.
    let mut s = walking(3);
    s.header_words.push((3, 0));
    let o = import(&built(tmp.path(), "analog0.c3d", &s), &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // 5. Analog samples per frame = −1 and no ANALOG:RATE: frames of 65535 × 2 analog
    // values cannot be in the file: an error naming it, in bounded memory.
    let mut s = walking(3);
    s.header_words.push((10, 0xFFFF));
    s.drop.push("ANALOG:RATE".into());
    let f = built(tmp.path(), "spf_minus_one.c3d", &s);
    let o = import(&f, &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("spf_minus_one.c3d") && err.contains("truncated") && !err.contains("panick"),
        "{err}"
    );
}

/// Issue 14, item 5: files that give no cycle are an error listing why, per file and
/// side, and no table is written (it used to be a header-only CSV and exit 0).
#[test]
fn an_import_without_any_cycle_is_an_error_with_the_reasons() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k.csv");
    // No events at all.
    let mut none = walking(3);
    none.events.clear();
    let a = built(tmp.path(), "no_events.c3d", &none);
    // Foot offs removed: every pair of foot strikes is skipped.
    let mut no_off = walking(2);
    no_off.events.retain(|e| e.1 != "Foot Off");
    let b = built(tmp.path(), "no_foot_off.c3d", &no_off);
    for (files, wants) in [
        (
            vec![a.clone()],
            vec!["no_events.c3d: side L: fewer than two foot strikes", "no_events.c3d: side R"],
        ),
        (
            vec![a.clone(), b.clone()],
            vec![
                "from 2 file(s)",
                "no_foot_off.c3d: side L: cycle from frame 6 to 46 skipped: no foot off between the two foot strikes",
                "no_foot_off.c3d: side R: cycle from frame 26 to 66 skipped",
            ],
        ),
    ] {
        let o = gaitkit()
            .arg("import-c3d")
            .args(&files)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("no gait cycle could be imported"), "{err}");
        for w in wants {
            assert!(err.contains(w), "{w}: {err}");
        }
        assert!(!out.exists(), "no header-only table is written");
    }
    // One file with cycles beside them: exit 0, the others' skips in the report.
    let c = built(tmp.path(), "walk.c3d", &walking(2));
    let o = gaitkit()
        .arg("import-c3d")
        .args([&a, &b, &c])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(read_csv(&out).1.len(), 2 * 2 * 101);
}

//! `gaitkit c3d-info` and `gaitkit c3d-export` end to end on corpus files.
//!
//! Expected values: the ezc3d 1.7.2 reference files `tests/reference/c3d_corpus/*.json`
//! (written by `tests/reference/c3d_corpus_reference.py`): labels, frame counts, rates,
//! first frames and point coordinates at chosen frames (1e-3 mm or 1e-6 relative).

use crate::common::{c3d_corpus, gaitkit, json_of, root};

fn corpus(name: &str) -> String {
    c3d_corpus().join(name).display().to_string()
}

fn reference(name: &str) -> serde_json::Value {
    let p = root()
        .join("tests/reference/c3d_corpus")
        .join(format!("{name}.json"));
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn c3d_info_json_agrees_with_ezc3d() {
    let files = ["pc_int.c3d", "Dec_real.c3d", "PiG_Motion3_noFF.c3d"];
    let args: Vec<String> = ["c3d-info", "--format", "json"]
        .iter()
        .map(|s| s.to_string())
        .chain(files.iter().map(|f| corpus(f)))
        .collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = json_of(&args);
    let v = v.as_array().unwrap();
    assert_eq!(v.len(), 3);
    for (info, name) in v.iter().zip(files) {
        let r = reference(name);
        assert!(info["file"].as_str().unwrap().ends_with(name));
        assert_eq!(info["frames"], r["points"]["frames"], "{name}");
        assert_eq!(info["first_frame"], r["header"]["first_frame"], "{name}");
        assert_eq!(
            info["point_rate_hz"].as_f64(),
            r["header"]["point_rate_hz"].as_f64()
        );
        let labels: Vec<&str> = r["points"]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["label"].as_str().unwrap().trim())
            .collect();
        let ours: Vec<&str> = info["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        assert_eq!(ours, labels, "{name}");
        assert_eq!(
            info["analogs"].as_array().unwrap().len() as u64,
            r["analogs"]["count"].as_u64().unwrap()
        );
        // Every parameter group ezc3d read from the file is there.
        assert_eq!(
            info["parameters"]["POINT"]["USED"], r["points"]["count"],
            "{name}"
        );
    }
    assert_eq!(v[0]["processor"], "Intel");
    assert_eq!(v[1]["processor"], "DEC");
    // PiG_Motion3_noFF: 12 gait events from the EVENT group, frames round(t·100) + 1.
    let ev = v[2]["events"].as_array().unwrap();
    assert_eq!(ev.len(), 12);
    for e in ev {
        let t = e["time_s"].as_f64().unwrap();
        assert_eq!(e["frame"].as_i64().unwrap(), (t * 100.0).round() as i64 + 1);
        assert!(["Left", "Right"].contains(&e["context"].as_str().unwrap()));
        assert!(["Foot Strike", "Foot Off"].contains(&e["label"].as_str().unwrap()));
    }
    // pc_int's header event block (no EVENT group): 9 events, the first `RHS` at 0.38 s.
    let ev0 = &v[0]["events"][0];
    assert_eq!(ev0["label"], "RHS");
    assert!((ev0["time_s"].as_f64().unwrap() - 0.38).abs() < 1e-6);
}

#[test]
fn c3d_info_lists_unreadable_files_with_the_byte_and_exits_1() {
    let bad = root().join("tests/data/c3d/badParameterOffset.c3d");
    let out = gaitkit()
        .args(["c3d-info", "--format", "json", &corpus("pc_real.c3d")])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[0]["frames"], 89);
    let err = v[1]["error"].as_str().unwrap();
    assert!(err.contains("at byte 753"), "{err}");
    // Table output: a row per file and the warnings (TYPE-2: parameters of an undefined group).
    let out = gaitkit()
        .args(["--wide", "c3d-info", &corpus("TYPE-2.C3D")])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("belongs to group id 7, which the file does not define"),
        "{text}"
    );
}

#[test]
fn c3d_export_writes_wide_csv_with_ezc3d_values() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.csv");
    let a = dir.path().join("a.csv");
    for name in ["pc_real.c3d", "sgi_int.c3d"] {
        gaitkit()
            .args(["c3d-export", &corpus(name), "--points"])
            .arg(&p)
            .arg("--analogs")
            .arg(&a)
            .assert()
            .success();
        // sgi_int (MIPS) is checked against its Intel twin's ezc3d values.
        let r = reference(if name == "sgi_int.c3d" {
            "pc_int.c3d"
        } else {
            name
        });
        let mut rd = csv::Reader::from_path(&p).unwrap();
        let header: Vec<String> = rd.headers().unwrap().iter().map(str::to_owned).collect();
        let pts = r["points"]["points"].as_array().unwrap();
        assert_eq!(header.len(), 2 + 3 * pts.len());
        assert_eq!(&header[..2], ["frame", "time_s"]);
        assert_eq!(
            header[2],
            format!("{}_x", pts[0]["label"].as_str().unwrap().trim())
        );
        let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
        assert_eq!(rows.len() as u64, r["points"]["frames"].as_u64().unwrap());
        let first = r["header"]["first_frame"].as_i64().unwrap();
        assert_eq!(rows[0][0].parse::<i64>().unwrap(), first);
        let frames_at = r["points"]["frames_at"].as_array().unwrap();
        let mut empties = 0;
        for (i, pt) in pts.iter().enumerate() {
            for (k, f) in frames_at.iter().enumerate() {
                let row = &rows[f.as_u64().unwrap() as usize];
                for c in 0..3 {
                    let cell = &row[2 + 3 * i + c];
                    match pt["at"][k][c].as_f64() {
                        None => {
                            assert_eq!(cell, "", "{name} point {i}");
                            empties += 1;
                        }
                        Some(want) => {
                            let got: f64 = cell.parse().unwrap();
                            assert!(
                                (got - want).abs() <= 1e-3f64.max(1e-6 * want.abs()),
                                "{name} point {i} frame {f}: {got} vs {want}"
                            );
                        }
                    }
                }
            }
        }
        assert!(
            empties > 0,
            "pc files have missing points at the first frame"
        );
        let mut rd = csv::Reader::from_path(&a).unwrap();
        let arows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
        assert_eq!(
            arows.len() as u64,
            r["analogs"]["samples"].as_u64().unwrap()
        );
        let ch = r["analogs"]["channels"].as_array().unwrap();
        for (k, s) in r["analogs"]["samples_at"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
        {
            let row = &arows[s.as_u64().unwrap() as usize];
            for (i, c) in ch.iter().enumerate() {
                let want = c["at"][k].as_f64().unwrap();
                let got: f64 = row[2 + i].parse().unwrap();
                assert!(
                    (got - want).abs() <= 1e-12f64.max(1e-6 * want.abs()),
                    "{name} analog {i}"
                );
            }
        }
        // 4 analog samples per frame at 200 Hz: the 2nd sample of frame 1 is at 5 ms.
        assert_eq!(&arows[1][0], "1");
        assert!((arows[1][1].parse::<f64>().unwrap() - 0.005).abs() < 1e-12);
    }
}

//! The `.trc` and `.mot` files `gaitkit c3d-export` writes, against what **OpenSim's own
//! reader** read of them and what **ezc3d** computes of the force plates
//! (tests/reference/opensim_reference.py, values in opensim_reference.json, for the
//! Plug-in Gait trials of tests/data/c3d and four corpus files with type-2 and type-4
//! plates and both directions of `ORIGIN`: OpenSim 4.6
//! TimeSeriesTableVec3, MarkerData, Storage, TimeSeriesTable and ExternalForce; ezc3d
//! 1.7.2's force-plate extraction).
//!
//! The files are written again here by the library and compared: labels, row counts,
//! rates and metadata exactly; the values at the script's rows to 1e-12 (relative: both
//! parse the same text); each plate's force (N), centre of pressure (m) and free moment
//! (N·m) to ezc3d's within 1e-9 (the script measured at most 1.2e-13 N, 2.3e-16 m and
//! 2.9e-14 N·m over every sample in contact); the loads OpenSim's ExternalForce found
//! by the identifiers `ground_force_<i>_v`, `_p`, `ground_torque_<i>_` to 1e-6 (it
//! interpolates the columns with splines, exact at a row's time up to its arithmetic).

use std::path::{Path, PathBuf};

use gait_formats::opensim::{write_grf, write_trc, Storage};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn reference() -> Value {
    let p = root().join("tests/reference/opensim_reference.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// Writes the .trc and .mot of a test C3D file (`stem`: its path under tests/data).
fn written(stem: &str) -> (String, String) {
    let c3d = root().join("tests/data").join(stem);
    let file = gait_c3d::reader::read_path(&c3d).unwrap();
    let mut trc = Vec::new();
    write_trc(&file, &c3d, &mut trc, Path::new(&format!("{stem}.trc"))).unwrap();
    let mut mot = Vec::new();
    write_grf(&file, &c3d, &mut mot, Path::new(&format!("{stem}.mot"))).unwrap();
    (
        String::from_utf8(trc).unwrap(),
        String::from_utf8(mot).unwrap(),
    )
}

#[test]
fn trc_reads_in_opensim_as_written() {
    let r = reference();
    for (stem, want) in r["files"].as_object().unwrap() {
        let want = &want["trc"];
        let (trc, _) = written(stem);
        let lines: Vec<&str> = trc.lines().collect();
        // The header line OpenSim's metadata come from.
        let keys: Vec<&str> = lines[1].split('\t').collect();
        let vals: Vec<&str> = lines[2].split('\t').collect();
        for (k, v) in keys.iter().zip(&vals) {
            let w = want["metadata"][*k].as_str().unwrap();
            assert!(
                w == *v || close(w.parse().unwrap(), v.parse().unwrap(), 0.0),
                "{stem}: {k} = {v}, OpenSim read {w}"
            );
        }
        let markers: Vec<&str> = lines[3]
            .split('\t')
            .skip(2)
            .filter(|s| !s.is_empty())
            .collect();
        let labels: Vec<&str> = want["labels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(markers, labels, "{stem}: marker names");
        let rows: Vec<Vec<&str>> = lines[6..].iter().map(|l| l.split('\t').collect()).collect();
        assert_eq!(
            rows.len() as u64,
            want["rows"].as_u64().unwrap(),
            "{stem}: rows"
        );
        assert_eq!(want["marker_data"]["units"], "mm");
        assert_eq!(
            want["marker_data"]["frames"].as_u64().unwrap(),
            rows.len() as u64
        );
        assert!(close(
            rows[0][1].parse().unwrap(),
            f(&want["first_time"]),
            1e-12
        ));
        assert!(close(
            rows[rows.len() - 1][1].parse().unwrap(),
            f(&want["last_time"]),
            1e-12
        ));
        let empty = rows
            .iter()
            .map(|r| {
                r[2..2 + 3 * markers.len()]
                    .iter()
                    .filter(|c| c.is_empty())
                    .count()
            })
            .sum::<usize>();
        assert_eq!(
            empty as u64,
            3 * want["missing_samples"].as_u64().unwrap(),
            "{stem}: missing markers (OpenSim: NaN)"
        );
        for v in want["values"].as_array().unwrap() {
            let row = &rows[v["row"].as_u64().unwrap() as usize];
            let m = markers
                .iter()
                .position(|m| *m == v["marker"].as_str().unwrap())
                .unwrap();
            for d in 0..3 {
                let cell = row[2 + 3 * m + d];
                match v["xyz"][d].as_f64() {
                    None => assert!(
                        cell.is_empty(),
                        "{stem}: {v}: OpenSim read NaN, gaitkit wrote {cell}"
                    ),
                    Some(w) => assert!(
                        close(cell.parse().unwrap(), w, 1e-12),
                        "{stem}: {v}: {cell}"
                    ),
                }
            }
        }
    }
}

#[test]
fn mot_reads_in_opensim_and_agrees_with_ezc3d() {
    let r = reference();
    for (stem, want) in r["files"].as_object().unwrap() {
        let want = &want["mot"];
        let (_, mot) = written(stem);
        let s = Storage::parse(Path::new(stem), &mot).unwrap();
        let labels: Vec<&str> = want["labels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(s.labels, labels, "{stem}: labels");
        assert_eq!(s.rows.len() as u64, want["rows"].as_u64().unwrap());
        assert_eq!(s.rows.len() as u64, want["storage_size"].as_u64().unwrap());
        assert_eq!(s.in_degrees, Some(true));
        for v in want["values"].as_array().unwrap() {
            let row = &s.rows[v["row"].as_u64().unwrap() as usize];
            assert!(close(row[0], f(&v["time"]), 1e-12));
            for (k, w) in v["values"].as_array().unwrap().iter().enumerate() {
                assert!(
                    close(row[k + 1], f(w), 1e-12),
                    "{stem} row {}: {} = {}, OpenSim read {w}",
                    v["row"],
                    labels[k + 1],
                    row[k + 1]
                );
            }
        }
        for e in want["ezc3d"].as_array().unwrap() {
            let i = e["plate"].as_u64().unwrap() as usize;
            let row = &s.rows[e["row"].as_u64().unwrap() as usize];
            let cols = &row[1 + 9 * (i - 1)..10 + 9 * (i - 1)];
            if !e["in_contact"].as_bool().unwrap() {
                assert!(
                    cols.iter().all(|v| *v == 0.0),
                    "{stem}: out of contact, all zero"
                );
                continue;
            }
            for d in 0..3 {
                assert!(
                    (cols[d] - f(&e["force"][d])).abs() < 1e-9,
                    "{stem} plate {i}: force {d}"
                );
                assert!(
                    (cols[3 + d] - f(&e["cop"][d])).abs() < 1e-9,
                    "{stem} plate {i}: CoP {d}"
                );
                assert!(
                    (cols[6 + d] - f(&e["free_moment"][d])).abs() < 1e-9,
                    "{stem} plate {i}: Tz {d}"
                );
                let os = &e["opensim_external_force"];
                assert!(
                    close(cols[d], f(&os["force"][d]), 1e-6),
                    "{stem} plate {i}: ExternalForce force"
                );
                assert!(
                    close(cols[3 + d], f(&os["point"][d]), 1e-6),
                    "{stem} plate {i}: ExternalForce point"
                );
                assert!(
                    close(cols[6 + d], f(&os["torque"][d]), 1e-6),
                    "{stem} plate {i}: ExternalForce torque"
                );
            }
        }
        // The script's whole-file comparison: gaitkit's file as OpenSim read it, against ezc3d.
        for d in want["largest_difference_to_ezc3d"].as_array().unwrap() {
            assert!(
                d["samples_in_contact"].as_u64().unwrap() > 400,
                "{stem}: {d}"
            );
            for k in ["force_N", "cop_m", "free_moment_Nm"] {
                assert!(f(&d[k]) < 1e-9, "{stem}: {d}");
            }
        }
    }
}

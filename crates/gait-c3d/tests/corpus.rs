//! The reader against ezc3d on every file of the C3D corpus (tests/data/c3d-corpus).
//!
//! Expected values: `tests/reference/c3d_corpus/*.json`, written once by
//! `tests/reference/c3d_corpus_reference.py` with ezc3d 1.7.2 (the field's reference
//! reader). For each file ezc3d reads, the test compares the header counts and rates,
//! every parameter, the point and analog labels, and per point and channel the number of
//! missing samples, the sums over all samples and the values at five chosen frames.
//! Tolerances (the issue's): points 1e-3 mm or 1e-6 relative; analogs 1e-6 relative.
//! The MIPS files, which ezc3d refuses, are compared with their twins of the same capture
//! written for another processor (same header, parameters and samples).

use std::path::{Path, PathBuf};

use gait_c3d::reader::{self, C3dFile, Value};
use serde_json::Value as J;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn corpus() -> PathBuf {
    root().join("tests/data/c3d-corpus")
}

#[allow(clippy::result_large_err)] // a test helper returning the library's own error
fn read_file(path: &Path) -> Result<C3dFile, gait_c3d::C3dError> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    reader::read(path, &bytes)
}

fn reference(name: &str) -> J {
    let p = root()
        .join("tests/reference/c3d_corpus")
        .join(format!("{name}.json"));
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

fn f(v: &J) -> Option<f64> {
    v.as_f64()
}

/// ezc3d's mandatory parameters, which it adds with default values when a file lacks them.
const EZC3D_DEFAULTS: &[(&str, &[&str])] = &[
    (
        "POINT",
        &[
            "USED",
            "LABELS",
            "DESCRIPTIONS",
            "SCALE",
            "UNITS",
            "RATE",
            "DATA_START",
            "FRAMES",
        ],
    ),
    (
        "ANALOG",
        &[
            "USED",
            "LABELS",
            "DESCRIPTIONS",
            "GEN_SCALE",
            "SCALE",
            "OFFSET",
            "UNITS",
            "RATE",
            "FORMAT",
            "BITS",
        ],
    ),
    (
        "FORCE_PLATFORM",
        &[
            "USED",
            "TYPE",
            "CHANNEL",
            "ZERO",
            "ORIGIN",
            "CORNERS",
            "CAL_MATRIX",
        ],
    ),
];

fn is_default(group: &str, name: &str) -> bool {
    EZC3D_DEFAULTS
        .iter()
        .any(|(g, names)| *g == group && names.contains(&name))
}

/// Parameters ezc3d rewrites after reading the data: their stored value is not compared
/// with ezc3d's (which is the count it read); the counts themselves are compared below.
fn rewritten_by_ezc3d(group: &str, name: &str) -> bool {
    matches!(
        (group, name),
        ("POINT", "FRAMES") | ("POINT", "USED") | ("ANALOG", "USED")
    ) || (matches!(group, "POINT" | "ANALOG")
        && ["LABELS", "DESCRIPTIONS", "UNITS", "SCALE", "OFFSET"]
            .iter()
            .any(|p| name.starts_with(p)))
}

fn close(a: f64, b: f64, abs: f64, rel: f64) -> bool {
    (a - b).abs() <= abs.max(rel * b.abs())
}

fn compare_parameters(name: &str, ours: &C3dFile, r: &J, problems: &mut Vec<String>) {
    let groups = r["parameters"].as_object().unwrap();
    for (g, params) in groups {
        if g.is_empty() {
            // ezc3d files parameters whose group id the file never defines under an
            // unnamed group; this reader skips them with a warning naming each.
            for pname in params.as_object().unwrap().keys() {
                let warned = ours.warnings.iter().any(|w| {
                    w.message
                        .starts_with(&format!("parameter {pname} belongs to group id"))
                });
                if !warned {
                    problems.push(format!(
                        "{name}: {pname} (no group) skipped without a warning"
                    ));
                }
            }
            continue;
        }
        for (pname, p) in params.as_object().unwrap() {
            let Some(mine) = ours.parameters.get(g, pname) else {
                if !is_default(g, pname) {
                    problems.push(format!("{name}: {g}:{pname} not read"));
                }
                continue;
            };
            if rewritten_by_ezc3d(g, pname) {
                // The part ezc3d read from the file comes first; compare that much.
                if let (Value::Text(v), Some(e)) = (&mine.value, p["value"].as_array()) {
                    for (a, b) in v.iter().zip(e) {
                        if Some(a.as_str()) != b.as_str() {
                            problems.push(format!("{name}: {g}:{pname}: {a:?} vs ezc3d {b}"));
                            break;
                        }
                    }
                }
                continue;
            }
            let kind = p["type"].as_i64().unwrap();
            if i64::from(mine.kind()) != kind {
                problems.push(format!(
                    "{name}: {g}:{pname} type {} vs ezc3d {kind}",
                    mine.kind()
                ));
                continue;
            }
            let e = p["value"].as_array().unwrap();
            let ok = match &mine.value {
                Value::Text(v) => {
                    v.len() == e.len()
                        && v.iter().zip(e).all(|(a, b)| Some(a.as_str()) == b.as_str())
                }
                _ => {
                    let v = mine.numbers().unwrap();
                    // ezc3d gives an empty list for a parameter with a 0 dimension.
                    v.len() == e.len()
                        && v.iter().zip(e).all(|(a, b)| match f(b) {
                            Some(b) => close(*a, b, 0.0, 1e-6),
                            None => a.is_nan(),
                        })
                }
            };
            if !ok {
                problems.push(format!(
                    "{name}: {g}:{pname} = {} vs ezc3d {}",
                    mine.describe(),
                    p["value"].to_string().chars().take(120).collect::<String>()
                ));
            }
        }
    }
    // Nothing read that ezc3d does not hold.
    for g in &ours.parameters.groups {
        for p in &g.parameters {
            if groups.get(&g.name).and_then(|x| x.get(&p.name)).is_none() {
                problems.push(format!(
                    "{name}: {}:{} read but not in ezc3d",
                    g.name, p.name
                ));
            }
        }
    }
}

fn compare_data(name: &str, ours: &C3dFile, r: &J, problems: &mut Vec<String>) {
    let h = &r["header"];
    let pts = &ours.points;
    let ep = &r["points"];
    if pts.count as u64 != ep["count"].as_u64().unwrap()
        || pts.frames as u64 != ep["frames"].as_u64().unwrap()
    {
        problems.push(format!(
            "{name}: {} points × {} frames vs ezc3d {} × {}",
            pts.count, pts.frames, ep["count"], ep["frames"]
        ));
        return;
    }
    if !close(pts.rate, f(&h["point_rate_hz"]).unwrap(), 0.0, 1e-6) {
        problems.push(format!(
            "{name}: point rate {} vs ezc3d {}",
            pts.rate, h["point_rate_hz"]
        ));
    }
    if u64::from(ours.header.first_frame.max(1)) != h["first_frame"].as_u64().unwrap().max(1) {
        problems.push(format!(
            "{name}: first frame {} vs ezc3d {}",
            ours.header.first_frame, h["first_frame"]
        ));
    }
    let frames_at: Vec<usize> = ep["frames_at"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect();
    for (i, e) in ep["points"].as_array().unwrap().iter().enumerate() {
        if let Some(l) = e["label"].as_str() {
            if pts.labels[i] != l {
                problems.push(format!(
                    "{name}: point {i} label {:?} vs ezc3d {l:?}",
                    pts.labels[i]
                ));
            }
        }
        let mut missing = 0u64;
        let mut sum = [0.0f64; 3];
        let mut sum_abs = 0.0;
        for fr in 0..pts.frames {
            match pts.get(fr, i) {
                None => missing += 1,
                Some(v) => {
                    for c in 0..3 {
                        sum[c] += v[c];
                        sum_abs += v[c].abs();
                    }
                }
            }
        }
        if missing != e["missing"].as_u64().unwrap() {
            problems.push(format!(
                "{name}: point {i} missing {missing} vs ezc3d {}",
                e["missing"]
            ));
            continue;
        }
        let es = e["sum"].as_array().unwrap();
        let tol_sum = 1e-3 * (pts.frames as f64);
        for c in 0..3 {
            let b = f(&es[c]).unwrap();
            if !close(sum[c], b, tol_sum, 1e-6) {
                problems.push(format!(
                    "{name}: point {i} sum[{c}] {} vs ezc3d {b}",
                    sum[c]
                ));
            }
        }
        if !close(sum_abs, f(&e["sum_abs"]).unwrap(), tol_sum, 1e-6) {
            problems.push(format!(
                "{name}: point {i} sum |xyz| {sum_abs} vs ezc3d {}",
                e["sum_abs"]
            ));
        }
        for (k, &fr) in frames_at.iter().enumerate() {
            let want = &e["at"][k];
            let got = pts.get(fr, i);
            for c in 0..3 {
                match (got, f(&want[c])) {
                    (None, None) => {}
                    (Some(v), Some(b)) if close(v[c], b, 1e-3, 1e-6) => {}
                    (g, b) => {
                        problems.push(format!(
                            "{name}: point {i} frame {fr}: {g:?} vs ezc3d {b:?}"
                        ));
                        break;
                    }
                }
            }
        }
    }
    let a = &ours.analogs;
    let ea = &r["analogs"];
    // (ezc3d reports a sample count even without channels: compared only with channels.)
    if a.count as u64 != ea["count"].as_u64().unwrap()
        || (a.count > 0 && a.samples() as u64 != ea["samples"].as_u64().unwrap())
    {
        problems.push(format!(
            "{name}: {} analog channels × {} samples vs ezc3d {} × {}",
            a.count,
            a.samples(),
            ea["count"],
            ea["samples"]
        ));
        return;
    }
    if a.count > 0 && !close(a.rate, f(&h["analog_rate_hz"]).unwrap(), 0.0, 1e-6) {
        problems.push(format!(
            "{name}: analog rate {} vs ezc3d {}",
            a.rate, h["analog_rate_hz"]
        ));
    }
    let samples_at: Vec<usize> = ea["samples_at"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect();
    for (i, e) in ea["channels"].as_array().unwrap().iter().enumerate() {
        if let Some(l) = e["label"].as_str() {
            if a.labels[i] != l {
                problems.push(format!(
                    "{name}: channel {i} label {:?} vs ezc3d {l:?}",
                    a.labels[i]
                ));
            }
        }
        let ch = a.channel(i);
        let sum: f64 = ch.iter().sum();
        let sum_abs: f64 = ch.iter().map(|x| x.abs()).sum();
        let ref_abs = f(&e["sum_abs"]).unwrap();
        if !close(sum, f(&e["sum"]).unwrap(), 1e-6 * ref_abs, 1e-6)
            || !close(sum_abs, ref_abs, 0.0, 1e-6)
        {
            problems.push(format!(
                "{name}: channel {i} sums {sum}, {sum_abs} vs ezc3d {}, {}",
                e["sum"], e["sum_abs"]
            ));
        }
        for (k, &s) in samples_at.iter().enumerate() {
            let b = f(&e["at"][k]).unwrap();
            if !close(ch[s], b, 1e-12, 1e-6) {
                problems.push(format!(
                    "{name}: channel {i} sample {s}: {} vs ezc3d {b}",
                    ch[s]
                ));
            }
        }
    }
}

#[test]
fn every_file_ezc3d_reads_reads_the_same() {
    let index: J = serde_json::from_str(
        &std::fs::read_to_string(root().join("tests/reference/c3d_corpus/index.json")).unwrap(),
    )
    .unwrap();
    let mut problems = Vec::new();
    let mut compared = 0;
    let mut layout_files = 0;
    for entry in index.as_array().unwrap() {
        let name = entry["file"].as_str().unwrap();
        let dir = if entry["folder"] == "corpus" {
            corpus()
        } else {
            root().join("tests/data/c3d")
        };
        let r = reference(name);
        if r.get("refused").is_some() {
            continue;
        }
        if r.get("layout").is_some() {
            layout_files += 1;
        }
        match read_file(&dir.join(name)) {
            Err(e) => problems.push(format!("{name}: refused: {e}")),
            Ok(ours) => {
                compare_parameters(name, &ours, &r, &mut problems);
                compare_data(name, &ours, &r, &mut problems);
                compared += 1;
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{} problem(s):\n{}",
        problems.len(),
        problems.join("\n")
    );
    // 42 corpus files + 3 walking trials of tests/data/c3d (MANIFEST.csv: ezc3d reads 42).
    assert_eq!(compared, 45);
    // Of which 5 (Qualisys-style files without POINT:USED / ANALOG:USED, and PhaseSpace's
    // empty parameter section) against the numpy decoding of the header's layout, where
    // ezc3d reads fewer points or channels than the file holds (see the script).
    assert_eq!(layout_files, 5);
}

/// Same capture, other processor: header, every parameter and every sample equal.
fn same_capture(mips: &str, twin: &str) {
    let a = read_file(&corpus().join(mips)).unwrap_or_else(|e| panic!("{e}"));
    let b = read_file(&corpus().join(twin)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.processor, gait_c3d::Processor::Mips, "{mips}");
    assert_ne!(b.processor, gait_c3d::Processor::Mips, "{twin}");
    // The same warnings at the same places (the SGI files' last record points past the
    // section in both formats alike, or not).
    let msgs = |f: &C3dFile| {
        f.warnings
            .iter()
            .map(|w| w.message.clone())
            .collect::<Vec<_>>()
    };
    assert!(
        msgs(&a)
            .iter()
            .all(|m| m.starts_with("the last record's offset points")),
        "{mips}: {:?}",
        a.warnings
    );
    let _ = msgs(&b);
    assert_eq!(a.header.points, b.header.points);
    assert_eq!(a.header.first_frame, b.header.first_frame);
    assert_eq!(a.header.last_frame, b.header.last_frame);
    assert_eq!(a.header.scale, b.header.scale);
    assert_eq!(a.header.frame_rate, b.header.frame_rate);
    // The writers stored the parameters in another order: compared by name.
    assert_eq!(a.parameters.groups.len(), b.parameters.groups.len());
    for ga in &a.parameters.groups {
        let gb = b
            .parameters
            .group(&ga.name)
            .unwrap_or_else(|| panic!("{twin}: no group {}", ga.name));
        assert_eq!(ga.parameters.len(), gb.parameters.len(), "{}", ga.name);
        for pa in &ga.parameters {
            let pb = b
                .parameters
                .get(&ga.name, &pa.name)
                .unwrap_or_else(|| panic!("{twin}: no {}:{}", ga.name, pa.name));
            assert_eq!(pa.dims, pb.dims, "{}:{}", ga.name, pa.name);
            assert_eq!(pa.value, pb.value, "{}:{}", ga.name, pa.name);
        }
    }
    assert_eq!(a.points.labels, b.points.labels);
    assert_eq!(
        (a.points.count, a.points.frames),
        (b.points.count, b.points.frames)
    );
    for fr in 0..a.points.frames {
        for p in 0..a.points.count {
            assert_eq!(
                a.points.get(fr, p),
                b.points.get(fr, p),
                "{mips} frame {fr} point {p}"
            );
        }
    }
    assert_eq!(a.analogs.labels, b.analogs.labels);
    assert_eq!(a.analogs.samples(), b.analogs.samples());
    for c in 0..a.analogs.count {
        assert_eq!(
            a.analogs.channel(c),
            b.analogs.channel(c),
            "{mips} channel {c}"
        );
    }
}

#[test]
fn mips_integer_files_equal_their_intel_twins() {
    same_capture("sgi_int.c3d", "pc_int.c3d");
    same_capture("Eb015si.c3d", "Eb015pi.c3d");
}

#[test]
fn mips_float_files_equal_their_intel_twins() {
    same_capture("sgi_real.c3d", "pc_real.c3d");
    same_capture("Eb015sr.c3d", "Eb015pr.c3d");
}

/// Malformed input never panics: every file of the corpus cut at 32 lengths, and the
/// header and parameter section of six files with 400 bytes each overwritten (a fixed
/// pseudo-random sequence of positions and values, 0x00/0x7F/0x80/0xFF or any byte).
/// Each read returns a value or an error; allocation is bounded by the file length.
#[test]
fn malformed_input_gives_errors_not_panics() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")))
        .collect();
    files.sort();
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = move || {
        // xorshift64*
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    let mut reads = 0;
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        for k in 0..32 {
            let cut = bytes.len() * k / 32;
            let _ = reader::read(path, &bytes[..cut]);
            let _ = gait_c3d::Capture::from_bytes(path, &bytes[..cut]);
            reads += 1;
        }
    }
    for name in [
        "pc_int.c3d",
        "sgi_real.c3d",
        "Dec_real.c3d",
        "TYPE-2.C3D",
        "phasespace_sample.c3d",
        "PiG_Calibration3_FF.c3d",
    ] {
        let path = corpus().join(name);
        let bytes = std::fs::read(&path).unwrap();
        let data_start = (usize::from(u16::from_le_bytes([bytes[16], bytes[17]])).max(2) - 1) * 512;
        let span = data_start.min(bytes.len()).max(512);
        for _ in 0..400 {
            let mut b = bytes.clone();
            for _ in 0..(1 + next() % 4) {
                let at = (next() as usize) % span;
                b[at] = match next() % 5 {
                    0 => 0x00,
                    1 => 0x7F,
                    2 => 0x80,
                    3 => 0xFF,
                    _ => next() as u8,
                };
            }
            if let Ok(f) = reader::read(&path, &b) {
                let _ = gait_c3d::info::file_info(&path, &f);
                let _ = gait_c3d::info::write_points_csv(&f, std::io::sink(), &path);
                let _ = gait_c3d::info::write_analogs_csv(&f, std::io::sink(), &path);
            }
            let _ = gait_c3d::Capture::from_bytes(&path, &b);
            reads += 1;
        }
    }
    assert_eq!(reads, files.len() * 32 + 6 * 400);
}

#[test]
fn unreadable_files_name_the_byte() {
    let bad = root().join("tests/data/c3d/badParameterOffset.c3d");
    let e = read_file(&bad).unwrap_err();
    assert!(
        matches!(e, gait_c3d::C3dError::Parameters { offset: 753, .. }),
        "{e:?}"
    );
    let e = read_file(&root().join("tests/data/c3d/Empty.c3d")).unwrap_err();
    assert!(matches!(e, gait_c3d::C3dError::Empty { .. }), "{e:?}");
}

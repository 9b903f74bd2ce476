//! gait-c3d against independent references on the real files of tests/data/c3d:
//! ezc3d (tests/reference/c3d_reference.py → tests/reference/c3d/*.json) for events,
//! cycles and curves; scipy.signal (tests/reference/emg_reference.py →
//! tests/reference/emg/*.json) for the Butterworth filters and the EMG envelopes.

use std::path::{Path, PathBuf};

use gait_c3d::filter::{Band, Butterworth};
use gait_c3d::import::{channel_envelope, import_capture};
use gait_c3d::kinematics::{Quantity, ANGLE_COLUMNS, OPTIONAL_COLUMNS};
use gait_c3d::{
    Activity, C3dError, Capture, EnvelopeSettings, EventKind, ImportOptions, Side, SkipReason,
};
use serde_json::Value;

/// Angles: ezc3d and gait-c3d decode the same 32-bit floats and both interpolate linearly;
/// what is left is the order of floating-point operations (deg).
const ANGLE_TOL_DEG: f64 = 1e-6;
/// Kinetics: same argument (N·m/kg, W/kg).
const KINETICS_TOL: f64 = 1e-9;
/// Filters and envelopes: relative to scipy.signal, as the issue asks. For a curve the
/// scale is its largest magnitude (an envelope passes near 0, where a pointwise relative
/// error means nothing).
const SCIPY_REL: f64 = 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn data(name: &str) -> PathBuf {
    root().join("tests/data/c3d").join(name)
}

fn reference(rel: &str) -> Value {
    let p = root().join("tests/reference").join(rel);
    serde_json::from_str(
        &std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
    )
    .expect("reference JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn side_letter(s: Side) -> &'static str {
    s.letter()
}

const WALKING: [&str; 3] = ["PiG_Motion-FlatFoot-Full", "PiG_Motion3_FF", "PlugInC3D"];

fn opts() -> ImportOptions {
    ImportOptions {
        visit_date: Some("2020-01-01".into()),
        ..Default::default()
    }
}

#[test]
fn events_cycles_and_curves_equal_ezc3d() {
    let mut max_angle: f64 = 0.0;
    let mut max_kin: f64 = 0.0;
    let mut optional_compared = 0;
    // The walking trials of tests/data/c3d and the corpus's one Plug-in Gait trial with
    // gait events.
    for stem in WALKING.iter().copied().chain(["PiG_Motion3_noFF"]) {
        let r = reference(&format!("c3d/{stem}.json"));
        let path = if stem == "PiG_Motion3_noFF" {
            root().join("tests/data/c3d-corpus/PiG_Motion3_noFF.c3d")
        } else {
            data(&format!("{stem}.c3d"))
        };
        let cap = Capture::open(&path).unwrap();
        assert_eq!(
            cap.first_frame(),
            r["first_frame"].as_i64().unwrap(),
            "{stem} first frame"
        );
        assert_eq!(
            cap.frames() as u64,
            r["frames"].as_u64().unwrap(),
            "{stem} frames"
        );
        approx::assert_relative_eq!(cap.point_rate(), r["point_rate_hz"].as_f64().unwrap());
        // Events: exactly the same frames, in file order.
        let ev = r["events"].as_array().unwrap();
        assert_eq!(cap.events().len(), ev.len(), "{stem} events");
        for (e, x) in cap.events().iter().zip(ev) {
            assert_eq!(side_letter(e.side), x["side"].as_str().unwrap());
            let kind = match e.kind {
                EventKind::FootStrike => "FootStrike",
                EventKind::FootOff => "FootOff",
            };
            assert_eq!(kind, x["kind"].as_str().unwrap());
            assert_eq!(
                e.capture_frame,
                x["capture_frame"].as_i64().unwrap(),
                "{stem} event frame"
            );
            assert_eq!(e.index, x["index"].as_i64().unwrap());
            approx::assert_relative_eq!(
                e.time_s,
                x["time_s"].as_f64().unwrap(),
                max_relative = 1e-15
            );
        }
        let imp = import_capture(&cap, &opts()).unwrap();
        for sc in &imp.sides {
            let rs = &r["sides"][side_letter(sc.side)];
            let rc = rs["cycles"].as_array().unwrap();
            assert_eq!(sc.cycles.len(), rc.len(), "{stem} {:?} cycles", sc.side);
            assert_eq!(sc.skipped.len(), rs["skipped"].as_array().unwrap().len());
            for (c, x) in sc.cycles.iter().zip(rc) {
                assert_eq!(c.cycle.start_frame, x["start_frame"].as_i64().unwrap());
                assert_eq!(c.cycle.end_frame, x["end_frame"].as_i64().unwrap());
                assert_eq!(c.cycle.foot_off as u64, x["foot_off"].as_u64().unwrap());
                approx::assert_relative_eq!(
                    c.foot_off_pct,
                    x["foot_off_pct"].as_f64().unwrap(),
                    max_relative = 1e-14
                );
                for (col, got) in ANGLE_COLUMNS.iter().zip(&c.angles) {
                    let want = floats(&x["angles"][col]);
                    assert_eq!(got.len(), 101);
                    for (g, w) in got.iter().zip(&want) {
                        let d = (g - w).abs();
                        max_angle = max_angle.max(d);
                        assert!(d <= ANGLE_TOL_DEG, "{stem} {col}: {g} vs ezc3d {w}");
                    }
                }
                for (name, got) in [
                    ("ankle_moment", &c.ankle_moment),
                    ("ankle_power", &c.ankle_power),
                ] {
                    match (got, x[name].is_null()) {
                        (None, true) => {}
                        (Some(g), false) => {
                            for (a, b) in g.iter().zip(floats(&x[name])) {
                                max_kin = max_kin.max((a - b).abs());
                                assert!((a - b).abs() <= KINETICS_TOL, "{stem} {name}: {a} vs {b}");
                            }
                        }
                        (g, _) => panic!(
                            "{stem} {name}: gait-c3d {:?} present, ezc3d {}",
                            g.is_some(),
                            x[name]
                        ),
                    }
                }
                // The optional columns: present exactly where ezc3d has the output without
                // a gap in the cycle; angles to ANGLE_TOL_DEG, kinetics to KINETICS_TOL.
                for ((col, _, _, q), got) in OPTIONAL_COLUMNS.iter().zip(&c.optional) {
                    let want = &x["optional"][col];
                    let tol = if *q == Quantity::Angle {
                        ANGLE_TOL_DEG
                    } else {
                        KINETICS_TOL
                    };
                    match (got, want.is_null()) {
                        (None, true) => {}
                        (Some(g), false) => {
                            for (a, b) in g.iter().zip(floats(want)) {
                                assert!((a - b).abs() <= tol, "{stem} {col}: {a} vs ezc3d {b}");
                            }
                            optional_compared += 1;
                        }
                        (g, _) => panic!(
                            "{stem} {col}: gait-c3d {:?} present, ezc3d {want}",
                            g.is_some()
                        ),
                    }
                }
            }
        }
    }
    eprintln!("max |angle − ezc3d| = {max_angle:e} deg; max |kinetics − ezc3d| = {max_kin:e}; {optional_compared} optional cycle curves");
    // Cycle curves of optional columns compared (FlatFoot: 16 angles + 10 kinetics per cycle
    // where the force plates cover it; the others: angles).
    assert!(optional_compared > 100, "{optional_compared}");
}

fn message(e: &C3dError) -> String {
    e.to_string()
}

#[test]
fn empty_and_malformed_files_give_clear_errors() {
    let p = data("Empty.c3d");
    let e = Capture::open(&p).unwrap_err();
    assert!(matches!(e, C3dError::Empty { .. }), "{e:?}");
    assert!(
        message(&e).contains("Empty.c3d") && message(&e).contains("empty"),
        "{e}"
    );

    let p = data("badParameterOffset.c3d");
    let e = Capture::open(&p).unwrap_err();
    assert!(matches!(e, C3dError::Parameters { .. }), "{e:?}");
    let m = message(&e);
    assert!(
        m.contains("badParameterOffset.c3d") && m.contains("parameter section at byte"),
        "{m}"
    );

    // A file cut inside its data section.
    let bytes = std::fs::read(data("PlugInC3D.c3d")).unwrap();
    let e = Capture::from_bytes(Path::new("cut.c3d"), &bytes[..bytes.len() / 2]).unwrap_err();
    assert!(
        matches!(
            e,
            C3dError::Truncated {
                section: "data section",
                ..
            }
        ),
        "{e:?}"
    );
    // Not a C3D file at all.
    let e = Capture::from_bytes(Path::new("text.c3d"), &[b'x'; 2048]).unwrap_err();
    assert!(matches!(e, C3dError::Header { .. }), "{e:?}");
    // An unknown processor byte.
    let mut b = bytes.clone();
    let pstart = (b[0] as usize - 1) * 512;
    b[pstart + 3] = 90;
    let e = Capture::from_bytes(Path::new("proc.c3d"), &b).unwrap_err();
    assert!(
        matches!(e, C3dError::UnsupportedProcessor { value: 90, .. }),
        "{e:?}"
    );
}

/// Marks one sample of `LHipAngles` missing (residual word −1) inside PlugInC3D's left
/// cycle: that cycle must be skipped for a gap in hip_flexion, the right one kept.
#[test]
fn a_gap_inside_a_cycle_skips_it() {
    let path = data("PlugInC3D.c3d");
    let mut bytes = std::fs::read(&path).unwrap();
    let cap = Capture::from_bytes(&path, &bytes).unwrap();
    let li = cap
        .point_labels()
        .iter()
        .position(|l| l == "LHipAngles")
        .unwrap();
    let imp = import_capture(&cap, &opts()).unwrap();
    let left = &imp.sides[0].cycles[0].cycle;
    let frame = left.start + 10;
    // Integer data (positive scale): each point is 4 i16 words; Intel byte order.
    let data_block = u16::from_le_bytes([bytes[16], bytes[17]]) as usize;
    let points = u16::from_le_bytes([bytes[2], bytes[3]]) as usize;
    let analog = u16::from_le_bytes([bytes[4], bytes[5]]) as usize;
    let per_frame = points * 8 + analog * 2;
    let at = (data_block - 1) * 512 + frame * per_frame + li * 8 + 6;
    bytes[at..at + 2].copy_from_slice(&(-1i16).to_le_bytes());
    let cap = Capture::from_bytes(&path, &bytes).unwrap();
    let imp = import_capture(&cap, &opts()).unwrap();
    assert!(imp.sides[0].cycles.is_empty());
    assert_eq!(
        imp.sides[0].skipped[0].reason,
        SkipReason::Gap {
            column: "hip_flexion",
            frame: frame as i64 + cap.first_frame(),
            missing: 1
        }
    );
    assert_eq!(imp.sides[1].cycles.len(), 1);
}

fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(want)
        .map(|(g, w)| (g - w).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn butterworth_designs_and_filtfilt_equal_scipy() {
    let r = reference("emg/filters.json");
    let x = floats(&r["signal"]);
    let mut worst: f64 = 0.0;
    for d in r["designs"].as_array().unwrap() {
        let order = d["order"].as_u64().unwrap() as usize;
        let edges = floats(&d["edges_hz"]);
        let fs = d["fs_hz"].as_f64().unwrap();
        let band = match d["band"].as_str().unwrap() {
            "lowpass" => Band::LowPass {
                cutoff_hz: edges[0],
            },
            "highpass" => Band::HighPass {
                cutoff_hz: edges[0],
            },
            _ => Band::BandPass {
                low_hz: edges[0],
                high_hz: edges[1],
            },
        };
        let f = Butterworth::new(order, band, fs).unwrap();
        for (got, key) in [
            (f.b().to_vec(), "b"),
            (f.a().to_vec(), "a"),
            (f.lfilter_zi(), "lfilter_zi"),
            (f.filtfilt(&x).unwrap(), "filtfilt"),
        ] {
            let e = max_rel(&got, &floats(&d[key]));
            eprintln!("{band:?} order {order} fs {fs}: {key} {e:e}");
            worst = worst.max(e);
            assert!(
                e <= SCIPY_REL,
                "{band:?} order {order} at {fs} Hz: {key} relative error {e:e}"
            );
        }
    }
    eprintln!("max relative error of butter/lfilter_zi/filtfilt vs scipy: {worst:e}");
}

#[test]
fn emg_envelopes_of_flatfoot_equal_scipy() {
    let r = reference("emg/flatfoot_envelopes.json");
    let cap = Capture::open(&data("PiG_Motion-FlatFoot-Full.c3d")).unwrap();
    let settings = EnvelopeSettings::default();
    let mut worst: f64 = 0.0;
    for (ch, want) in r["envelopes"].as_object().unwrap() {
        let got = channel_envelope(&cap, ch, &settings).unwrap();
        let e = max_rel(&got, &floats(want));
        worst = worst.max(e);
        assert!(e <= SCIPY_REL, "{ch}: relative error {e:e}");
    }
    // Per-cycle normalised envelopes and the terminal-swing figures of R_GL and L_GL.
    let options = ImportOptions {
        emg_channels: vec![(Side::Right, "R_GL".into()), (Side::Left, "L_GL".into())],
        ..opts()
    };
    let imp = import_capture(&cap, &options).unwrap();
    let mut worst_cycle: f64 = 0.0;
    for e in &imp.emg {
        let rc = r["cycles"][&e.channel].as_array().unwrap();
        assert_eq!(e.cycles.len(), rc.len(), "{}", e.channel);
        for ((ts, env), x) in e.cycles.iter().zip(&e.envelopes).zip(rc) {
            worst_cycle = worst_cycle.max(max_rel(env, &floats(&x["envelope"])));
            for (got, key) in [
                (ts.terminal_swing_mean, "terminal_swing_mean"),
                (ts.baseline_mean, "baseline_mean"),
                (ts.baseline_sd, "baseline_sd"),
                (ts.threshold, "threshold"),
            ] {
                approx::assert_relative_eq!(
                    got,
                    x[key].as_f64().unwrap(),
                    max_relative = SCIPY_REL
                );
            }
            assert_eq!(
                ts.baseline_start_pct as u64,
                x["baseline_start_pct"].as_u64().unwrap()
            );
            assert_eq!(
                ts.activity == Activity::Active,
                x["active"].as_bool().unwrap()
            );
        }
    }
    assert!(worst_cycle <= SCIPY_REL, "cycle envelopes: {worst_cycle:e}");
    eprintln!("max relative error of the FlatFoot EMG envelopes vs scipy: {worst:e} (whole channels), {worst_cycle:e} (cycle-normalised)");
}

/// The same file with every `L…Angles` label given a subject prefix (`M:`, as Nexus's
/// `Matt:`) in place (the labels are blank-padded to 21 characters, so the record keeps
/// its size): the import finds the
/// same outputs and the same curves as ezc3d found under the plain labels.
#[test]
fn subject_prefixed_labels_give_the_same_cycles() {
    let path = data("PiG_Motion-FlatFoot-Full.c3d");
    let mut bytes = std::fs::read(&path).unwrap();
    let mut renamed = 0;
    for core in [
        "LPelvisAngles",
        "LHipAngles",
        "LKneeAngles",
        "LAnkleAngles",
        "LFootProgressAngles",
    ] {
        let needle = format!("{core}  ");
        let at = bytes
            .windows(needle.len())
            .position(|w| w == needle.as_bytes())
            .expect("label in the parameter section");
        let new = format!("M:{core}");
        bytes[at..at + new.len()].copy_from_slice(new.as_bytes());
        renamed += 1;
    }
    let cap = Capture::from_bytes(&path, &bytes).unwrap();
    assert_eq!(
        cap.point_labels()
            .iter()
            .filter(|l| l.starts_with("M:"))
            .count(),
        renamed
    );
    let imp = import_capture(&cap, &opts()).unwrap();
    let left = &imp.sides[0];
    assert!(
        left.labels.iter().any(|l| l == "M:LHipAngles"),
        "{:?}",
        left.labels
    );
    let r = reference("c3d/PiG_Motion-FlatFoot-Full.json");
    let rc = r["sides"]["L"]["cycles"].as_array().unwrap();
    assert_eq!(left.cycles.len(), rc.len());
    for (c, x) in left.cycles.iter().zip(rc) {
        for (col, got) in ANGLE_COLUMNS.iter().zip(&c.angles) {
            for (g, w) in got.iter().zip(floats(&x["angles"][col])) {
                assert!((g - w).abs() <= ANGLE_TOL_DEG, "{col}: {g} vs {w}");
            }
        }
    }
}

//! Spatiotemporal parameters per cycle against (1) an independent numpy computation from
//! ezc3d's data and (2) the values Vicon Nexus stored in the file's ANALYSIS group.
//!
//! Expected values: `tests/reference/spatiotemporal/*.json`, written by
//! `tests/reference/spatiotemporal_reference.py` (ezc3d 1.7.2, numpy). Tolerances: 1e-9
//! relative against numpy (same definitions, double precision); against Nexus 1e-5
//! relative (Nexus stores 32-bit floats: 6–7 significant digits) for the first complete
//! cycle of each side, the cycle Nexus reports.

use std::path::PathBuf;

use gait_c3d::spatiotemporal::{analysis_values, side_spatiotemporal, CycleSpatiotemporal};
use gait_c3d::{Capture, Side};
use serde_json::Value as J;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const FILES: [(&str, &str); 4] = [
    ("tests/data/c3d", "PiG_Motion-FlatFoot-Full"),
    ("tests/data/c3d", "PiG_Motion3_FF"),
    ("tests/data/c3d", "PlugInC3D"),
    ("tests/data/c3d-corpus", "PiG_Motion3_noFF"),
];

fn fields(c: &CycleSpatiotemporal) -> [(&'static str, Option<f64>); 13] {
    [
        ("stride_time_s", Some(c.stride_time_s)),
        ("cadence_steps_per_min", Some(c.cadence_steps_per_min)),
        ("foot_off_pct", Some(c.foot_off_pct)),
        ("opposite_foot_off_pct", c.opposite_foot_off_pct),
        ("opposite_foot_contact_pct", c.opposite_foot_contact_pct),
        ("step_time_s", c.step_time_s),
        ("single_support_s", c.single_support_s),
        ("double_support_s", c.double_support_s),
        ("stride_length_m", c.stride_length_m),
        ("step_length_m", c.step_length_m),
        ("walking_speed_m_s", c.walking_speed_m_s),
        ("step_width_m", c.step_width_m),
        ("end_frame", Some(c.end_frame as f64)),
    ]
}

fn open(dir: &str, stem: &str) -> (Capture, J) {
    let cap = Capture::open(&root().join(dir).join(format!("{stem}.c3d"))).unwrap();
    let r: J = serde_json::from_str(
        &std::fs::read_to_string(
            root().join(format!("tests/reference/spatiotemporal/{stem}.json")),
        )
        .unwrap(),
    )
    .unwrap();
    (cap, r)
}

#[test]
fn every_cycle_matches_the_numpy_reference() {
    let mut n = 0;
    for (dir, stem) in FILES {
        let (cap, r) = open(dir, stem);
        let mut ours = side_spatiotemporal(&cap, Side::Left).unwrap();
        ours.extend(side_spatiotemporal(&cap, Side::Right).unwrap());
        let want = r["cycles"].as_array().unwrap();
        assert_eq!(ours.len(), want.len(), "{stem}");
        for (c, w) in ours.iter().zip(want) {
            assert_eq!(c.start_frame, w["start_frame"].as_i64().unwrap(), "{stem}");
            for (name, v) in fields(c) {
                match (v, w[name].as_f64()) {
                    (None, None) => {}
                    (Some(a), Some(b)) => assert!(
                        (a - b).abs() <= 1e-9 * b.abs().max(1e-12),
                        "{stem} {:?} {name}: {a} vs numpy {b}",
                        c.side
                    ),
                    (a, b) => panic!("{stem} {:?} {name}: {a:?} vs numpy {b:?}", c.side),
                }
            }
            n += 1;
        }
    }
    // 5 + 4 + 2 + 4 cycles.
    assert_eq!(n, 15);
}

#[test]
fn first_complete_cycle_matches_nexus_analysis_group() {
    let (cap, r) = open("tests/data/c3d", "PiG_Motion-FlatFoot-Full");
    let analysis = analysis_values(&cap);
    assert_eq!(analysis.len(), 22);
    // The file's ANALYSIS group read by this crate equals ezc3d's.
    for (a, w) in analysis.iter().zip(r["analysis"].as_array().unwrap()) {
        assert_eq!(a.name, w["name"].as_str().unwrap());
        assert_eq!(a.context, w["context"].as_str().unwrap());
        assert!((a.value - w["value"].as_f64().unwrap()).abs() <= 1e-12 * a.value.abs());
    }
    let names = [
        ("Cadence", "cadence_steps_per_min"),
        ("Walking Speed", "walking_speed_m_s"),
        ("Stride Time", "stride_time_s"),
        ("Step Time", "step_time_s"),
        ("Opposite Foot Off", "opposite_foot_off_pct"),
        ("Opposite Foot Contact", "opposite_foot_contact_pct"),
        ("Foot Off", "foot_off_pct"),
        ("Single Support", "single_support_s"),
        ("Double Support", "double_support_s"),
        ("Stride Length", "stride_length_m"),
        ("Step Length", "step_length_m"),
    ];
    let mut checked = 0;
    for side in Side::BOTH {
        let context = if side == Side::Left { "Left" } else { "Right" };
        let first = side_spatiotemporal(&cap, side)
            .unwrap()
            .into_iter()
            .find(CycleSpatiotemporal::complete)
            .unwrap();
        let f = fields(&first);
        for (nexus, ours) in names {
            let want = analysis
                .iter()
                .find(|a| a.context == context && a.name == nexus)
                .unwrap()
                .value;
            let got = f.iter().find(|(n, _)| *n == ours).unwrap().1.unwrap();
            assert!(
                (got - want).abs() <= 1e-5 * want.abs(),
                "{context} {nexus}: {got} vs Nexus {want}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 22);
}

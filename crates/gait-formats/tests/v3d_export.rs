//! The Visual3D reader on a real export (`tests/data/v3d/barefoot/`, MIT licence), end to
//! end: the export imported, its tables written through gaitkit's writers and read back
//! by gaitkit's readers, the trials scored against the export's own norm — and the
//! scores set beside **Visual3D's own Movement Analysis Profile of the same export**
//! (`MAP.txt`, an independent source: Visual3D computed it, gaitkit did not).
//!
//! `MAP.txt` gives each leg's GPS as the mean over its cycles (`Left_GPS_mean_MEAN`) and
//! the mean of ln GPS (`Left_GPS_ln_mean_MEAN`), the overall GPS likewise, and each GVS
//! as the mean of ln GVS over the cycles (`Left Hip Angles_X_gvs_ln_mean_MEAN`), every
//! value rounded to 0.1. Tolerance: half that rounding unit, 0.05 (+1e-9): gaitkit's
//! unrounded value must round to Visual3D's printed one. (The MAP's medians are not
//! checked: with five cycles the median is the third value, and Visual3D's printed
//! medians do not all match it, e.g. left foot progression 4.0 against 4.12 — its
//! median is some other estimator, which the export does not say.)

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gait_core::{Column, Side};
use gait_formats::v3d::{import, FileKind, Mapping, V3dError, V3dOptions};
use gaitstats::indices::{LegScores, MovementAnalysisProfile, GPS_VARIABLES};
use gaitstats::normative::NormativeTable;
use gaitstats::{Kinematics, LegKey, ReadOptions, Spatiotemporal, SpatiotemporalTable};

/// Half of the MAP's rounding unit (0.1).
const MAP_TOL: f64 = 0.05 + 1e-9;

fn export() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/v3d/barefoot")
}

fn options() -> V3dOptions {
    V3dOptions {
        patient_id: "P01".into(),
        visit_date: "2025-03-14".into(),
        condition: None,
        mapping: Mapping::builtin(),
    }
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitkit-v3d-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Visual3D's MAP: name → value (row 2 names, row 6 values).
fn visual3d_map() -> BTreeMap<String, f64> {
    let text = std::fs::read_to_string(export().join("MAP.txt")).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split('\t').collect()).collect();
    rows[1][1..]
        .iter()
        .zip(&rows[5][1..])
        .map(|(n, v)| (n.to_string(), v.trim().parse().unwrap()))
        .collect()
}

/// The MAP's name of a GPS variable: (signal, component).
fn map_name(c: Column) -> (&'static str, &'static str) {
    match c {
        Column::PelvisTilt => ("Pelvic Angles", "X"),
        Column::PelvisObliquity => ("Pelvic Angles", "Y"),
        Column::PelvisRotation => ("Pelvic Angles", "Z"),
        Column::HipFlexion => ("Hip Angles", "X"),
        Column::HipAdduction => ("Hip Angles", "Y"),
        Column::HipRotation => ("Hip Angles", "Z"),
        Column::KneeFlexion => ("Knee Angles", "X"),
        Column::AnkleDorsiflexion => ("Ankle Angles", "X"),
        Column::FootProgression => ("Foot Progression", "Z"),
        _ => unreachable!(),
    }
}

#[test]
fn the_export_imports_one_cycle_per_trial_and_side_static_left_out() {
    let i = import(&[export()], &options()).unwrap();
    assert_eq!(i.cycles.len(), 10);
    assert_eq!(i.cycles.iter().filter(|c| c.side == Side::Left).count(), 5);
    assert!(i.cycles.iter().all(|c| !c.source.contains("Static")));
    assert!(i
        .notes
        .iter()
        .any(|n| n.note.contains("Static.c3d: a static trial")));
    assert!(i.files.iter().any(|f| f.kind == FileKind::Map));
    assert_eq!(i.normative.len(), 22);
    // Left Hip Angles.txt, row 6 (sample 1), column 2 (Gait FB - IOR 1.c3d): 22.81;
    // Right Ankle Plantarflexor Moment.txt, row 56 (50 %), column 2: 1.422.
    let (keys, first) = (i.trials(), &i.cycles[0]);
    assert_eq!(keys[0].0.trial, "Gait FB - IOR 1_L1");
    assert_eq!(first.angles[3][0], 22.81);
    let r1 = i.cycles.iter().find(|c| c.side == Side::Right).unwrap();
    assert_eq!(r1.ankle_moment.as_ref().unwrap()[50], 1.422);
    // Foot off: Left_Stance_Time_Mean / Left_Cycle_Time_Mean = 0.62 / 1.042.
    assert_eq!(first.foot_off_pct, 100.0 * 0.62 / 1.042);
}

#[test]
fn gvs_and_gps_per_cycle_agree_with_visual3d_s_own_map_of_the_export() {
    let i = import(&[export()], &options()).unwrap();
    let (kin_path, norm_path, st_path) = (tmp("k.csv"), tmp("norm.csv"), tmp("st.csv"));
    i.write_kinematics(std::fs::File::create(&kin_path).unwrap(), &kin_path)
        .unwrap();
    i.write_normative(std::fs::File::create(&norm_path).unwrap(), &norm_path)
        .unwrap();
    i.write_spatiotemporal(std::fs::File::create(&st_path).unwrap(), &st_path)
        .unwrap();
    // Read back by gaitkit's own readers, scored against the export's norm.
    let set = NormativeTable::read(&norm_path)
        .unwrap()
        .at_speed("Free")
        .unwrap();
    let kin = Kinematics::read_with(
        std::slice::from_ref(&kin_path),
        &ReadOptions::default().with_trial_scores(&set),
    )
    .unwrap();
    let map = visual3d_map();
    let mut legs = BTreeMap::new();
    let mut report = Vec::new();
    for (side, word) in [(Side::Left, "Left"), (Side::Right, "Right")] {
        let key = LegKey::new("P01", side, "2025-03-14".parse().unwrap());
        let s = LegScores::compute(kin.get(&key).unwrap(), &set).unwrap();
        assert_eq!(s.cycles().len(), 5);
        let mut check = |what: String, got: f64, want: f64| {
            report.push(format!("{what}: gaitkit {got:.4}, Visual3D {want:.1}"));
            assert!(
                (got - want).abs() <= MAP_TOL,
                "{what}: gaitkit {got} vs Visual3D {want}"
            );
        };
        check(
            format!("{word} GPS"),
            s.gps().unwrap(),
            map[&format!("{word}_GPS_mean_MEAN")],
        );
        check(
            format!("{word} mean ln GPS"),
            s.gps_ln().unwrap(),
            map[&format!("{word}_GPS_ln_mean_MEAN")],
        );
        for (k, c) in GPS_VARIABLES.iter().enumerate() {
            let (signal, comp) = map_name(*c);
            let ln_mean = s.cycles().iter().map(|g| g[k].unwrap().ln()).sum::<f64>() / 5.0;
            check(
                format!("{word} mean ln GVS {}", c.name()),
                ln_mean,
                map[&format!("{word} {signal}_{comp}_gvs_ln_mean_MEAN")],
            );
        }
        legs.insert(side, s);
    }
    let both = MovementAnalysisProfile {
        left: legs[&Side::Left].clone(),
        right: legs[&Side::Right].clone(),
    };
    let overall = both.overall_gps().unwrap();
    assert!(
        (overall - map["Overall_GPS_mean_MEAN"]).abs() <= MAP_TOL,
        "{overall}"
    );
    // The old score of the trial-averaged curve does not round to Visual3D's left GPS:
    // the per-cycle mean is what Visual3D reports.
    let old = legs[&Side::Left].gps_mean_curve().unwrap();
    assert!((old - map["Left_GPS_mean_MEAN"]).abs() > MAP_TOL, "{old}");
    println!("{}", report.join("\n"));
    // The spatiotemporal table reads back: the left stride time is the export's.
    let st = SpatiotemporalTable::read(&st_path).unwrap();
    let key = LegKey::new("P01", Side::Left, "2025-03-14".parse().unwrap());
    assert_eq!(
        st.get(&key).unwrap().get(Spatiotemporal::StrideTime),
        Some(1.042)
    );
}

/// A copy of the export with one file changed.
fn edited(file: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let dir = tmp(&format!("edited-{}", file.replace(' ', "_")));
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(export()).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        let name = p.file_name().unwrap().to_str().unwrap().to_owned();
        let text = if name == file { edit(text) } else { text };
        std::fs::write(dir.join(name), text).unwrap();
    }
    dir
}

#[test]
fn errors_name_the_file_row_and_column() {
    let dir = edited("Left Hip Angles.txt", |t| t.replacen("22.87", "22,87", 1));
    let e = import(&[dir], &options()).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(
            e,
            V3dError::Format {
                row: Some(7),
                column: Some(2),
                ..
            }
        ),
        "{msg}"
    );
    assert!(
        msg.contains("Left Hip Angles.txt, row 7, column 2 (`22,87`)"),
        "{msg}"
    );

    let dir = edited("Left Hip Angles.txt", |t| t.replacen("22.87", "", 1));
    let msg = import(&[dir], &options()).unwrap_err().to_string();
    assert!(
        msg.contains("row 7, column 2") && msg.contains("hip_flexion"),
        "{msg}"
    );

    // Without the hip rotation of the left side, no left trial has its nine angles.
    let dir = edited("Left Hip Rotation.txt", |t| {
        t.replace("Left Hip Angles", "Left Hip Thing")
    });
    let msg = import(&[dir], &options()).unwrap_err().to_string();
    assert!(
        msg.contains("Gait FB - IOR 1.c3d (L): no signal gives hip_rotation"),
        "{msg}"
    );

    let dir = edited("Temporal Distance.txt", |t| {
        t.replace("Left_Stance_Time_Mean", "X")
    });
    let msg = import(&[dir], &options()).unwrap_err().to_string();
    assert!(msg.contains("Left_Stance_Time_Mean"), "{msg}");
    let _ = Path::new("");
}

#[test]
fn a_lab_mapping_flips_a_sign() {
    let mapping = Mapping::parse(
        "variable,component,side,column,sign\nLeft Hip Angles,Z,,hip_rotation,-1\n",
        Path::new("lab.csv"),
    )
    .unwrap();
    let i = import(
        &[export()],
        &V3dOptions {
            mapping,
            ..options()
        },
    )
    .unwrap();
    // Left Hip Rotation.txt, sample 1 of trial 1: -5.22, flipped.
    assert_eq!(i.cycles[0].angles[5][0], 5.22);
}

//! A C3D file's markers as OpenSim's `.trc` and its force plates as OpenSim's
//! ground-reaction `.mot`, in the C3D's lab frame (no rotation: OpenSim's ground frame
//! is y-up, a Vicon lab's z-up; the rotation belongs to the model's setup, and markers
//! and loads written in one frame stay consistent with each other).

use std::io::Write;
use std::path::Path;

use gait_c3d::forceplate::{force_plates, length_factor, ForcePlate};
use gait_c3d::info::names;
use gait_c3d::reader::C3dFile;

use super::error::OpenSimError;

/// The `POINT` parameters that list model outputs (Plug-in Gait's angles, forces,
/// moments, powers…), stored as points but no markers: left out of the `.trc`.
pub const MODEL_OUTPUT_GROUPS: [&str; 6] = [
    "ANGLES",
    "FORCES",
    "MOMENTS",
    "POWERS",
    "SCALARS",
    "REACTIONS",
];

/// What [`write_trc`] wrote.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrcSummary {
    /// Frames written.
    pub frames: usize,
    /// Markers written.
    pub markers: usize,
    /// Points left out as model outputs.
    pub model_outputs: usize,
    /// `DataRate` (Hz).
    pub rate: f64,
    /// `OrigDataStartFrame`: the first frame's number.
    pub first_frame: i64,
}

/// What [`write_grf`] wrote.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GrfSummary {
    /// Rows written (analog samples).
    pub rows: usize,
    /// Plates written.
    pub plates: usize,
    /// The rate of the rows (Hz): the analog rate.
    pub rate: f64,
}

/// The first stored frame's number (the header's first frame; a header holding 0
/// counts from 1), as `c3d-export --points` numbers its rows.
fn first_frame(file: &C3dFile) -> i64 {
    i64::from(file.header.first_frame.max(1))
}

fn name_of(out: &Path) -> String {
    out.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| out.display().to_string())
}

/// The labels of the points that are markers: every point not named in one of
/// [`MODEL_OUTPUT_GROUPS`], with the names `c3d-export` gives them (`point<n>`, `#2`).
pub fn marker_points(file: &C3dFile) -> (Vec<(usize, String)>, usize) {
    let mut outputs: Vec<String> = Vec::new();
    for g in MODEL_OUTPUT_GROUPS {
        outputs.extend(
            file.parameters
                .joined_strings("POINT", g)
                .into_iter()
                .map(|s| s.trim().to_owned()),
        );
    }
    let all = names(&file.points.labels, "point");
    let mut left_out = 0;
    let markers = all
        .into_iter()
        .enumerate()
        .filter(|(i, _)| {
            let out = outputs.iter().any(|o| o == file.points.labels[*i].trim());
            left_out += usize::from(out);
            !out
        })
        .collect();
    (markers, left_out)
}

/// Writes the markers as OpenSim's marker file (`PathFileType 4`): the C3D's rate,
/// its frame numbers (`Frame#` from the header's first frame, `Time = (frame − 1) /
/// rate`, as the C3D's events count), coordinates in mm in the lab frame, a missing
/// marker as three empty cells (OpenSim reads them as NaN), each row closed by a tab. `out` names the file in the header and errors.
pub fn write_trc<W: Write>(
    file: &C3dFile,
    path: &Path,
    mut w: W,
    out: &Path,
) -> Result<TrcSummary, OpenSimError> {
    let mm = length_factor(file, path)? * 1000.0;
    let (markers, model_outputs) = marker_points(file);
    let pts = &file.points;
    let first = first_frame(file);
    let rate = pts.rate;
    let float = pts.scale < 0.0;
    let io = OpenSimError::io(out);
    let mut text = String::with_capacity(1 << 16);
    text.push_str(&format!("PathFileType\t4\t(X/Y/Z)\t{}\n", name_of(out)));
    text.push_str(
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    text.push_str(&format!(
        "{rate}\t{rate}\t{}\t{}\tmm\t{rate}\t{first}\t{}\n",
        pts.frames,
        markers.len(),
        pts.frames
    ));
    text.push_str("Frame#\tTime");
    for (_, n) in &markers {
        text.push_str(&format!("\t{n}\t\t"));
    }
    text.push_str("\n\t");
    for k in 1..=markers.len() {
        text.push_str(&format!("\tX{k}\tY{k}\tZ{k}"));
    }
    text.push_str("\n\n");
    for f in 0..pts.frames {
        let frame = first + f as i64;
        text.push_str(&frame.to_string());
        text.push('\t');
        if rate > 0.0 {
            text.push_str(&((frame - 1) as f64 / rate).to_string());
        }
        for (p, _) in &markers {
            match pts.get(f, *p) {
                Some(v) => {
                    for c in v {
                        text.push('\t');
                        if float && mm == 1.0 {
                            text.push_str(&(c as f32).to_string());
                        } else {
                            text.push_str(&(c * mm).to_string());
                        }
                    }
                }
                None => text.push_str("\t\t\t"),
            }
        }
        // A closing tab: OpenSim's reader drops the empty cell after a row's last tab,
        // so a row ending in a missing marker would otherwise be one cell short.
        text.push_str("\t\n");
        if text.len() > 1 << 20 {
            w.write_all(text.as_bytes()).map_err(&io)?;
            text.clear();
        }
    }
    w.write_all(text.as_bytes()).map_err(&io)?;
    w.flush().map_err(&io)?;
    Ok(TrcSummary {
        frames: pts.frames,
        markers: markers.len(),
        model_outputs,
        rate,
        first_frame: first,
    })
}

/// The column labels of plate `i` (1-based) in the ground-reaction file: force,
/// point and torque, as OpenSim's `ExternalForce` finds them by the identifiers
/// `ground_force_<i>_v`, `ground_force_<i>_p` and `ground_torque_<i>_`.
pub fn plate_columns(i: usize) -> [String; 9] {
    [
        format!("ground_force_{i}_vx"),
        format!("ground_force_{i}_vy"),
        format!("ground_force_{i}_vz"),
        format!("ground_force_{i}_px"),
        format!("ground_force_{i}_py"),
        format!("ground_force_{i}_pz"),
        format!("ground_torque_{i}_x"),
        format!("ground_torque_{i}_y"),
        format!("ground_torque_{i}_z"),
    ]
}

/// The nine values of a plate at one analog sample: the reaction (N), the centre of
/// pressure (m) and the free moment (N·m), all zero below the contact threshold.
fn plate_row(plate: &ForcePlate, file: &C3dFile, s: usize) -> [f64; 9] {
    match plate.wrench(file, s) {
        Some(w) => match w.cop {
            Some(p) => {
                let (f, t) = (w.force, w.free_moment);
                [f[0], f[1], f[2], p[0], p[1], p[2], t[0], t[1], t[2]]
            }
            None => [0.0; 9],
        },
        None => [0.0; 9],
    }
}

/// Writes every force plate's ground reaction as OpenSim's ground-reaction motion
/// file: header `name`, `version=1`, `nRows`, `nColumns`, `inDegrees=yes`,
/// `endheader`; then `time` and per plate [`plate_columns`], one row per analog
/// sample (`time = (frame − 1) / point rate + k / analog rate`, the C3D's clock).
/// Forces in N, points in m, torques in N·m, in the lab frame. A file without force
/// plates is an error.
pub fn write_grf<W: Write>(
    file: &C3dFile,
    path: &Path,
    mut w: W,
    out: &Path,
) -> Result<GrfSummary, OpenSimError> {
    let plates = force_plates(file, path)?;
    if plates.is_empty() {
        return Err(OpenSimError::file(
            path,
            None,
            "the file has no force plate (FORCE_PLATFORM:USED is 0 or absent): no ground-reaction file to write",
        ));
    }
    let a = &file.analogs;
    let rows = a.samples();
    let io = OpenSimError::io(out);
    let mut text = String::with_capacity(1 << 16);
    text.push_str(&format!(
        "{}\nversion=1\nnRows={rows}\nnColumns={}\ninDegrees=yes\nendheader\ntime",
        name_of(out),
        1 + 9 * plates.len()
    ));
    for p in &plates {
        for c in plate_columns(p.number) {
            text.push('\t');
            text.push_str(&c);
        }
    }
    text.push('\n');
    let first = first_frame(file);
    let per = a.per_frame.max(1);
    for s in 0..rows {
        let frame = first + (s / per) as i64;
        let t = if file.points.rate > 0.0 && a.rate > 0.0 {
            (frame - 1) as f64 / file.points.rate + (s % per) as f64 / a.rate
        } else if a.rate > 0.0 {
            s as f64 / a.rate
        } else {
            s as f64
        };
        text.push_str(&t.to_string());
        for p in &plates {
            for v in plate_row(p, file, s) {
                text.push('\t');
                // −0 is written 0: a reader comparing text need not know the sign of zero.
                text.push_str(&(v + 0.0).to_string());
            }
        }
        text.push('\n');
        if text.len() > 1 << 20 {
            w.write_all(text.as_bytes()).map_err(&io)?;
            text.clear();
        }
    }
    w.write_all(text.as_bytes()).map_err(&io)?;
    w.flush().map_err(&io)?;
    Ok(GrfSummary {
        rows,
        plates: plates.len(),
        rate: a.rate,
    })
}

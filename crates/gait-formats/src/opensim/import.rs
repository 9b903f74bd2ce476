//! An OpenSim inverse-kinematics result cut into gait cycles and written as gaitkit's
//! kinematics table: the coordinates mapped to the table's columns in Plug-in Gait's
//! signs ([`COORDINATES`]), the cycles from an events file or from the foot contacts of
//! a ground-reaction file.

use std::path::{Path, PathBuf};

use gait_c3d::forceplate::CONTACT_THRESHOLD_N;
use gait_c3d::kinematics::{CycleColumns, TrialKey, ANGLE_COLUMNS, CYCLE_SAMPLES};
use gait_core::{Column, Side};

use super::error::OpenSimError;
use super::storage::Storage;

/// The OpenSim model whose coordinates the motion holds: the models differ in the sign
/// of the knee angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// gait2392 (and gait2354, gait10dof18musc, which share its coordinates): knee
    /// flexion negative (`knee_angle_r` ranges −120° … 10°).
    Gait2392,
    /// Rajagopal 2015/2016 (and its OpenSense variant): knee flexion positive
    /// (`knee_angle_r` ranges 0° … 120°).
    Rajagopal,
}

impl Model {
    /// The sign taking the model's `knee_angle` to knee flexion (+).
    pub fn knee_sign(self) -> f64 {
        match self {
            Model::Gait2392 => -1.0,
            Model::Rajagopal => 1.0,
        }
    }

    /// The model's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Model::Gait2392 => "gait2392",
            Model::Rajagopal => "rajagopal",
        }
    }
}

/// How each kinematics column comes from an OpenSim coordinate: (column, coordinate —
/// `_r`/`_l` appended for a leg's, none for the pelvis's —, sign for the right leg,
/// sign for the left leg). The knee's sign is the model's ([`Model::knee_sign`]); the
/// reasoning per coordinate is in docs/formats.md. Both models' pelvis is a
/// tilt–list–rotation sequence about the ground's z (right), x (forward), y (up) axes
/// and each hip a flexion–adduction–rotation sequence (the left hip's adduction and
/// rotation axes mirrored), the order of Plug-in Gait's Cardan angles.
pub const COORDINATES: [(Column, &str, bool, f64, f64); 8] = [
    // +z rotation lifts the pelvis's front: posterior tilt +; Plug-in Gait: anterior +.
    (Column::PelvisTilt, "pelvis_tilt", false, -1.0, -1.0),
    // +x rotation leans the pelvis's vertical to the right: the left side up.
    (Column::PelvisObliquity, "pelvis_list", false, -1.0, 1.0),
    // +y rotation turns the pelvis's front to the left: the right side forward.
    (Column::PelvisRotation, "pelvis_rotation", false, 1.0, -1.0),
    (Column::HipFlexion, "hip_flexion", true, 1.0, 1.0),
    (Column::HipAdduction, "hip_adduction", true, 1.0, 1.0),
    (Column::HipRotation, "hip_rotation", true, 1.0, 1.0),
    // The sign of the knee is the model's; this entry's is replaced by it.
    (Column::KneeFlexion, "knee_angle", true, 1.0, 1.0),
    (Column::AnkleDorsiflexion, "ankle_angle", true, 1.0, 1.0),
];

/// A coordinate of the motion that is no column of the kinematics table: left out,
/// with a note.
const LEFT_OUT: [(&str, &str); 6] = [
    (
        "subtalar_angle",
        "the subtalar joint's oblique axis is not Plug-in Gait's ankle inversion",
    ),
    ("mtp_angle", "no column of the kinematics table"),
    (
        "lumbar_",
        "the lumbar joint (pelvis to torso) is not Plug-in Gait's spine angle",
    ),
    ("pelvis_tx", "a translation of the pelvis, no angle"),
    ("pelvis_ty", "a translation of the pelvis, no angle"),
    ("pelvis_tz", "a translation of the pelvis, no angle"),
];

fn suffix(side: Side) -> &'static str {
    if side == Side::Left {
        "_l"
    } else {
        "_r"
    }
}

/// A gait event of the events file, or found from the contacts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Event {
    /// The side.
    pub side: Side,
    /// Foot strike (`true`) or foot off.
    pub strike: bool,
    /// Time (s), on the motion's clock.
    pub time: f64,
}

/// Where the cycles come from.
#[derive(Debug, Clone)]
pub enum Cycles {
    /// An events file: CSV `side,event,time` (docs/formats.md).
    Events(PathBuf),
    /// A ground-reaction file: foot contacts where the vertical force is at least
    /// [`CONTACT_THRESHOLD_N`].
    Grf(PathBuf),
}

/// What the caller decides about an import.
#[derive(Debug, Clone)]
pub struct OpenSimOptions {
    /// The patient id of every trial.
    pub patient_id: String,
    /// The visit date (ISO `YYYY-MM-DD`).
    pub visit_date: String,
    /// The condition of every trial, written as a `condition` column.
    pub condition: Option<String>,
    /// The model the motion comes from.
    pub model: Model,
    /// Where the cycles come from.
    pub cycles: Cycles,
}

/// One cycle, normalised to 0..100 %, in the kinematics table's signs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OpenSimCycle {
    /// The side.
    pub side: Side,
    /// The opening foot strike (s).
    pub start_s: f64,
    /// The closing foot strike (s).
    pub end_s: f64,
    /// The foot off (s).
    pub foot_off_s: f64,
    /// `foot_off_pct` (%).
    pub foot_off_pct: f64,
    /// The angles in [`ANGLE_COLUMNS`] order, 101 samples each; `foot_progression`
    /// empty (a motion has no foot progression angle: it is the foot's heading in the
    /// ground, which the model's coordinates give only through its geometry).
    pub angles: Vec<Vec<f64>>,
}

impl CycleColumns for OpenSimCycle {
    fn foot_off_pct(&self) -> f64 {
        self.foot_off_pct
    }
    fn angles(&self) -> &[Vec<f64>] {
        &self.angles
    }
    fn ankle_moment(&self) -> Option<&[f64]> {
        None
    }
    fn ankle_power(&self) -> Option<&[f64]> {
        None
    }
    fn optional(&self, _k: usize) -> Option<&[f64]> {
        None
    }
}

/// A pair of foot strikes that gave no cycle, and why.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SkippedCycle {
    /// The side.
    pub side: Side,
    /// The opening foot strike (s).
    pub start_s: f64,
    /// The closing foot strike (s).
    pub end_s: f64,
    /// Why.
    pub reason: String,
}

/// A foot contact found in the ground-reaction file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Contact {
    /// The force's column prefix (`ground_force_1_`, `1_ground_force_`).
    pub force: String,
    /// The side it was given.
    pub side: Side,
    /// How the side was found: `name` (the prefix says `r`/`l`) or `hip flexion`.
    pub side_from: &'static str,
    /// The foot strike (s); `None` when the contact began before the file.
    pub strike_s: Option<f64>,
    /// The foot off (s); `None` when the contact lasts past the file.
    pub off_s: Option<f64>,
}

/// A whole motion imported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OpenSimImport {
    /// The motion file.
    pub motion: PathBuf,
    /// The patient id.
    pub patient_id: String,
    /// The visit date.
    pub visit_date: String,
    /// The condition.
    pub condition: Option<String>,
    /// The model.
    pub model: Model,
    /// The motion's rows and time span (s).
    pub rows: usize,
    /// First time (s).
    pub first_s: f64,
    /// Last time (s).
    pub last_s: f64,
    /// The ground-reaction file's vertical axis (`x`, `y`, `z`) when the cycles come
    /// from contacts.
    pub vertical_axis: Option<char>,
    /// The contacts found (ground-reaction file only).
    pub contacts: Vec<Contact>,
    /// The events the cycles were cut by, in time order.
    pub events: Vec<Event>,
    /// The cycles, left then right, each side in time order.
    pub cycles: Vec<OpenSimCycle>,
    /// Foot-strike pairs that gave no cycle.
    pub skipped: Vec<SkippedCycle>,
    /// Coordinates of the motion left out, and why.
    pub notes: Vec<String>,
}

/// The side a text names: `L`, `R`, `left`, `right` (any case).
fn parse_side(s: &str) -> Option<Side> {
    match s.trim().to_ascii_lowercase().as_str() {
        "l" | "left" => Some(Side::Left),
        "r" | "right" => Some(Side::Right),
        _ => None,
    }
}

/// Reads an events file: CSV with a header `side,event,time` (any column order, other
/// columns ignored), `side` L/R (or left/right), `event` `foot_strike`/`foot_off`
/// (also as C3D writes them, `Foot Strike`, `Foot Off`), `time` in s on the motion's
/// clock.
pub fn read_events(path: &Path) -> Result<Vec<Event>, OpenSimError> {
    let text = gait_core::input::read_text_bounded(path).map_err(OpenSimError::io(path))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| OpenSimError::file(path, None, "the file is empty (no header row)"))?;
    let header: Vec<String> = header
        .trim_start_matches('\u{feff}')
        .split(',')
        .map(|c| c.trim().to_ascii_lowercase())
        .collect();
    let col = |name: &str| {
        header.iter().position(|h| h == name).ok_or_else(|| {
            OpenSimError::Format {
                path: path.to_owned(),
                row: Some(1),
                column: Some(name.to_owned()),
                value: None,
                reason: format!(
                    "required column is missing (an events file has columns side,event,time; the header has: {})",
                    header.join(",")
                ),
            }
        })
    };
    let (cs, ce, ct) = (col("side")?, col("event")?, col("time")?);
    let mut events = Vec::new();
    for (i, l) in lines {
        let row = i + 1;
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(OpenSimError::file(
                path,
                Some(row),
                format!(
                    "the row has {} fields but the header has {} columns",
                    cells.len(),
                    header.len()
                ),
            ));
        }
        let side = parse_side(cells[cs])
            .ok_or_else(|| OpenSimError::cell(path, row, "side", cells[cs], "expected L or R"))?;
        let strike = match cells[ce]
            .to_ascii_lowercase()
            .replace([' ', '-'], "_")
            .as_str()
        {
            "foot_strike" | "foot_contact" | "fs" | "ic" => true,
            "foot_off" | "fo" | "to" => false,
            _ => {
                return Err(OpenSimError::cell(
                    path,
                    row,
                    "event",
                    cells[ce],
                    "expected foot_strike or foot_off",
                ))
            }
        };
        let time = cells[ct]
            .parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .ok_or_else(|| {
                OpenSimError::cell(path, row, "time", cells[ct], "not a finite number (s)")
            })?;
        events.push(Event { side, strike, time });
    }
    if events.is_empty() {
        return Err(OpenSimError::file(
            path,
            None,
            "no event (the file has only its header)",
        ));
    }
    events.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(events)
}

/// Linear interpolation of `v` (sampled at increasing `t`) at `x` inside `t`'s span.
fn interpolate(t: &[f64], v: &[f64], x: f64) -> f64 {
    let k = t.partition_point(|&ti| ti <= x);
    if k == 0 {
        return v[0];
    }
    if k >= t.len() {
        return v[t.len() - 1];
    }
    let (t0, t1) = (t[k - 1], t[k]);
    v[k - 1] + (v[k] - v[k - 1]) * (x - t0) / (t1 - t0)
}

/// The force sets of a ground-reaction file: each prefix `P` with columns `Pvx`,
/// `Pvy`, `Pvz` (`ground_force_1_`, OpenSim's examples' `ground_force_` and
/// `1_ground_force_`, `ground_force_r_`), in column order.
fn force_sets(grf: &Storage) -> Vec<(String, [usize; 3])> {
    let mut out = Vec::new();
    for l in &grf.labels {
        if let Some(p) = l.strip_suffix("vx") {
            let (Some(y), Some(z)) = (grf.column(&format!("{p}vy")), grf.column(&format!("{p}vz")))
            else {
                continue;
            };
            out.push((p.to_owned(), [grf.column(l).unwrap_or(0), y, z]));
        }
    }
    out
}

/// The side a force's prefix names: a token `r`/`l` (or `right`/`left`) between
/// underscores.
fn side_of_prefix(p: &str) -> Option<Side> {
    p.split('_').find_map(parse_side)
}

/// The foot contacts of a ground-reaction file: for each force set, each stretch where
/// the vertical force is at least [`CONTACT_THRESHOLD_N`], its ends at the threshold
/// crossings (linear between samples). The vertical axis is the one carrying the most
/// force over the file (body weight dwarfs the shear forces in walking). The side is
/// the one the prefix names, else the hip the motion shows more flexed at the strike
/// (the leading leg) or, for a contact begun before the file, more extended at the
/// foot off (the trailing leg).
pub fn contacts(
    grf: &Storage,
    motion_t: &[f64],
    hip: [&[f64]; 2],
) -> Result<(char, Vec<Contact>), OpenSimError> {
    let sets = force_sets(grf);
    if sets.is_empty() {
        return Err(OpenSimError::file(
            &grf.path,
            None,
            "no force columns (a set of columns <prefix>vx, <prefix>vy, <prefix>vz, as ground_force_1_vx …)",
        ));
    }
    let mut load = [0.0f64; 3];
    for r in &grf.rows {
        for (_, c) in &sets {
            for d in 0..3 {
                load[d] += r[c[d]].abs();
            }
        }
    }
    let axis = (0..3)
        .max_by(|&a, &b| load[a].total_cmp(&load[b]))
        .unwrap_or(1);
    let t = grf.times();
    let in_motion = |x: f64| {
        motion_t.first().is_some_and(|&a| x >= a) && motion_t.last().is_some_and(|&b| x <= b)
    };
    let mut out = Vec::new();
    for (prefix, c) in &sets {
        let v = grf.values(c[axis]);
        let on = |k: usize| v[k] >= CONTACT_THRESHOLD_N;
        let cross = |k: usize| {
            // Between samples k − 1 and k.
            let (a, b) = (v[k - 1], v[k]);
            t[k - 1] + (t[k] - t[k - 1]) * (CONTACT_THRESHOLD_N - a) / (b - a)
        };
        let mut start: Option<Option<f64>> = on(0).then_some(None);
        let mut stretches = Vec::new();
        for k in 1..v.len() {
            match (on(k - 1), on(k)) {
                (false, true) => start = Some(Some(cross(k))),
                (true, false) => {
                    stretches.push((start.take().flatten(), Some(cross(k))));
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            stretches.push((s, None));
        }
        for (strike, off) in stretches {
            let (side, from) = match side_of_prefix(prefix) {
                Some(s) => (s, "name"),
                None => {
                    let pick = match (strike, off) {
                        (Some(s), _) if in_motion(s) => Some((s, true)),
                        (_, Some(o)) if in_motion(o) => Some((o, false)),
                        _ => None,
                    };
                    let Some((at, leading)) = pick else { continue };
                    let r = interpolate(motion_t, hip[1], at);
                    let l = interpolate(motion_t, hip[0], at);
                    let right = if leading { r > l } else { r < l };
                    (if right { Side::Right } else { Side::Left }, "hip flexion")
                }
            };
            out.push(Contact {
                force: prefix.clone(),
                side,
                side_from: from,
                strike_s: strike,
                off_s: off,
            });
        }
    }
    Ok((char::from(b"xyz"[axis]), out))
}

/// The events of the contacts, in time order.
fn contact_events(contacts: &[Contact]) -> Vec<Event> {
    let mut e: Vec<Event> = contacts
        .iter()
        .flat_map(|c| {
            c.strike_s
                .map(|t| Event {
                    side: c.side,
                    strike: true,
                    time: t,
                })
                .into_iter()
                .chain(c.off_s.map(|t| Event {
                    side: c.side,
                    strike: false,
                    time: t,
                }))
        })
        .collect();
    e.sort_by(|a, b| a.time.total_cmp(&b.time));
    e
}

/// The motion's angle curves per side in the table's signs: `[side][column]`, one
/// value per row.
fn side_angles(motion: &Storage, model: Model) -> Result<[Vec<Vec<f64>>; 2], OpenSimError> {
    let scale = if motion.in_degrees == Some(false) {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    let mut out: [Vec<Vec<f64>>; 2] = [Vec::new(), Vec::new()];
    for (si, side) in Side::BOTH.into_iter().enumerate() {
        for (column, coordinate, per_side, right, left) in COORDINATES {
            let name = if per_side {
                format!("{coordinate}{}", suffix(side))
            } else {
                coordinate.to_owned()
            };
            let k = motion.column(&name).ok_or_else(|| OpenSimError::Format {
                path: motion.path.clone(),
                row: None,
                column: Some(name.clone()),
                value: None,
                reason: format!(
                    "the motion has no coordinate `{name}` (needed for {}; gait2392 and Rajagopal names: pelvis_tilt, pelvis_list, pelvis_rotation, hip_flexion_r, hip_adduction_r, hip_rotation_r, knee_angle_r, ankle_angle_r and the _l ones)",
                    column.name()
                ),
            })?;
            let sign = if column == Column::KneeFlexion {
                model.knee_sign()
            } else if side == Side::Right {
                right
            } else {
                left
            };
            let mut v = Vec::with_capacity(motion.rows.len());
            for (r, row) in motion.rows.iter().enumerate() {
                if row[k].is_nan() {
                    return Err(OpenSimError::cell(
                        &motion.path,
                        motion.lines[r],
                        &name,
                        "nan",
                        "an angle must be a number",
                    ));
                }
                v.push(sign * scale * row[k]);
            }
            out[si].push(v);
        }
        // The model's knee convention checked on the data: a walking knee is flexed
        // (positive) most of the time.
        let knee = &out[si][6];
        let mut sorted = knee.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        if median < 0.0 {
            let other = if model == Model::Gait2392 {
                "rajagopal"
            } else {
                "gait2392"
            };
            return Err(OpenSimError::Format {
                path: motion.path.clone(),
                row: None,
                column: Some(format!("knee_angle{}", suffix(side))),
                value: Some(format!("median {:.1}° of knee flexion", median)),
                reason: format!(
                    "with the {} model's sign the knee would be extended most of the time: the motion looks like a {other} model's (give --model {other})",
                    model.name()
                ),
            });
        }
    }
    Ok(out)
}

/// The cycles of one side: each foot strike to the side's next, with exactly one foot
/// off of the side between them, inside the motion's time span.
fn side_cycles(
    side: Side,
    events: &[Event],
    t: &[f64],
    angles: &[Vec<f64>],
) -> (Vec<OpenSimCycle>, Vec<SkippedCycle>) {
    let strikes: Vec<f64> = events
        .iter()
        .filter(|e| e.side == side && e.strike)
        .map(|e| e.time)
        .collect();
    let (first, last) = (t[0], t[t.len() - 1]);
    let mut cycles = Vec::new();
    let mut skipped = Vec::new();
    for w in strikes.windows(2) {
        let (s0, s1) = (w[0], w[1]);
        let skip = |reason: String| SkippedCycle {
            side,
            start_s: s0,
            end_s: s1,
            reason,
        };
        let offs: Vec<f64> = events
            .iter()
            .filter(|e| e.side == side && !e.strike && e.time > s0 && e.time < s1)
            .map(|e| e.time)
            .collect();
        if s1 <= s0 {
            skipped.push(skip("both foot strikes at the same time".into()));
            continue;
        }
        if offs.len() != 1 {
            skipped.push(skip(if offs.is_empty() {
                "no foot off between the two foot strikes".into()
            } else {
                format!(
                    "{} foot offs between the two foot strikes ({offs:?} s)",
                    offs.len()
                )
            }));
            continue;
        }
        if s0 < first || s1 > last {
            skipped.push(skip(format!("outside the motion ({first} … {last} s)")));
            continue;
        }
        let at: Vec<f64> = (0..CYCLE_SAMPLES)
            .map(|p| s0 + (s1 - s0) * p as f64 / (CYCLE_SAMPLES - 1) as f64)
            .collect();
        let mut curves: Vec<Vec<f64>> = angles
            .iter()
            .map(|v| at.iter().map(|&x| interpolate(t, v, x)).collect())
            .collect();
        // foot_progression: none (see OpenSimCycle::angles).
        curves.push(Vec::new());
        cycles.push(OpenSimCycle {
            side,
            start_s: s0,
            end_s: s1,
            foot_off_s: offs[0],
            foot_off_pct: 100.0 * (offs[0] - s0) / (s1 - s0),
            angles: curves,
        });
    }
    (cycles, skipped)
}

/// Imports a motion: its coordinates in the kinematics table's signs, cut into cycles.
pub fn import(motion_path: &Path, options: &OpenSimOptions) -> Result<OpenSimImport, OpenSimError> {
    let motion = Storage::read(motion_path)?;
    let angles = side_angles(&motion, options.model)?;
    let t = motion.times();
    let mut notes = Vec::new();
    for l in &motion.labels[1..] {
        if let Some((_, why)) = LEFT_OUT.iter().find(|(p, _)| l.starts_with(p)) {
            notes.push(format!("{l}: {why}, left out"));
        }
    }
    notes.push(
        "foot_progression: not a coordinate of the model (the foot's heading in the ground needs the model's geometry), not written".into(),
    );
    let (vertical_axis, contacts, events) = match &options.cycles {
        Cycles::Events(p) => (None, Vec::new(), read_events(p)?),
        Cycles::Grf(p) => {
            let grf = Storage::read(p)?;
            let hip = |s: usize| angles[s][3].as_slice();
            let (axis, c) = contacts(&grf, &t, [hip(0), hip(1)])?;
            let e = contact_events(&c);
            (Some(axis), c, e)
        }
    };
    let mut cycles = Vec::new();
    let mut skipped = Vec::new();
    for (si, side) in Side::BOTH.into_iter().enumerate() {
        let (c, s) = side_cycles(side, &events, &t, &angles[si]);
        cycles.extend(c);
        skipped.extend(s);
    }
    if cycles.is_empty() {
        let source = match &options.cycles {
            Cycles::Events(p) | Cycles::Grf(p) => p.display().to_string(),
        };
        return Err(OpenSimError::Import(format!(
            "{}: no complete gait cycle (a foot strike, one foot off, the next foot strike of the same side, inside the motion's {} … {} s) from {source}{}",
            motion_path.display(),
            t[0],
            t[t.len() - 1],
            skipped
                .iter()
                .map(|s| format!("; {} {} … {} s: {}", s.side.letter(), s.start_s, s.end_s, s.reason))
                .collect::<String>()
        )));
    }
    Ok(OpenSimImport {
        motion: motion_path.to_owned(),
        patient_id: options.patient_id.clone(),
        visit_date: options.visit_date.clone(),
        condition: options.condition.clone(),
        model: options.model,
        rows: motion.rows.len(),
        first_s: t[0],
        last_s: t[t.len() - 1],
        vertical_axis,
        contacts,
        events,
        cycles,
        skipped,
        notes,
    })
}

impl OpenSimImport {
    /// The kinematics rows: each cycle a trial `<motion stem>_<side><n>`, n counting the
    /// side's cycles from 1, left then right.
    pub fn trials(&self) -> Vec<(TrialKey, &OpenSimCycle)> {
        let stem = self
            .motion
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut n = [0usize; 2];
        self.cycles
            .iter()
            .map(|c| {
                let k = usize::from(c.side == Side::Right);
                n[k] += 1;
                (
                    TrialKey {
                        patient_id: self.patient_id.clone(),
                        side: c.side,
                        visit_date: self.visit_date.clone(),
                        condition: self.condition.clone(),
                        trial: format!("{stem}_{}{}", c.side.letter(), n[k]),
                    },
                    c,
                )
            })
            .collect()
    }

    /// Writes the kinematics table (gait-c3d's writer; no `foot_progression` column).
    pub fn write_kinematics<W: std::io::Write>(
        &self,
        out: W,
        path: &Path,
    ) -> Result<(), OpenSimError> {
        Ok(gait_c3d::kinematics::write_table(
            out,
            &self.trials(),
            path,
        )?)
    }
}

/// [`import`] and the kinematics table written to `out`: the one call of `gaitkit
/// import-opensim`.
pub fn import_to(
    motion: &Path,
    options: &OpenSimOptions,
    out: &Path,
) -> Result<OpenSimImport, OpenSimError> {
    let imported = import(motion, options)?;
    let f = std::fs::File::create(out).map_err(OpenSimError::io(out))?;
    imported.write_kinematics(std::io::BufWriter::new(f), out)?;
    Ok(imported)
}

/// The number of angle columns written: [`ANGLE_COLUMNS`] without `foot_progression`.
pub const WRITTEN_ANGLES: usize = ANGLE_COLUMNS.len() - 1;

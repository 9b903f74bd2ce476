//! Spatiotemporal parameters per gait cycle, from the events and the heel and toe
//! markers, by the definitions Vicon Nexus uses for its `ANALYSIS` group (checked against
//! the values Nexus stored in `PiG_Motion-FlatFoot-Full.c3d`, see `docs/c3d.md`).
//!
//! For a cycle of side S from foot strike `a` to foot strike `b` (stored frames, rate r),
//! with S's foot off `fo`, the opposite side's first foot off `ofo` and first foot strike
//! `ofs` inside the cycle:
//! - stride time `(b − a)/r` (s); cadence `120 / stride time` (steps/min: two steps a stride);
//! - step time `(b − ofs)/r`; foot off, opposite foot off and opposite foot contact in % of
//!   the cycle; single support `(ofs − ofo)/r`; double support `((ofo − a) + (fo − ofs))/r`;
//! - stride length: the distance of S's toe marker from `a` to `b` (m); walking speed
//!   stride length / stride time (m/s);
//! - step length: S's toe at `b` minus the opposite toe at `ofs`, along the stride
//!   direction (S's toe from `a` to `b`);
//! - step width: the distance of the opposite heel at `ofs` from the line of S's heel
//!   from `a` to `b` (not in Nexus's group; heels, as step width is usually measured).

use crate::capture::{Capture, EventKind, Side};
use crate::cycles::{find_cycles, Cycle};
use crate::error::C3dError;
use crate::labels::{choices, find_with, LabelChoice, Match};

/// The spatiotemporal parameters of one cycle; `None` where an event or marker sample
/// the definition needs is missing. Symbols as in the module's documentation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CycleSpatiotemporal {
    /// The side of the cycle.
    pub side: Side,
    /// Capture frame of the opening foot strike.
    pub start_frame: i64,
    /// Capture frame of the closing foot strike.
    pub end_frame: i64,
    /// Stride time `(b − a)/r` (s).
    pub stride_time_s: f64,
    /// Cadence `120 / stride time` (steps/min: two steps a stride).
    pub cadence_steps_per_min: f64,
    /// The side's foot off (% of the cycle).
    pub foot_off_pct: f64,
    /// The opposite side's first foot off inside the cycle (% of the cycle).
    pub opposite_foot_off_pct: Option<f64>,
    /// The opposite side's first foot strike inside the cycle (% of the cycle).
    pub opposite_foot_contact_pct: Option<f64>,
    /// Step time `(b − ofs)/r` (s).
    pub step_time_s: Option<f64>,
    /// Single support `(ofs − ofo)/r` (s).
    pub single_support_s: Option<f64>,
    /// Double support `((ofo − a) + (fo − ofs))/r` (s).
    pub double_support_s: Option<f64>,
    /// Stride length: the distance of the side's toe marker from `a` to `b` (m).
    pub stride_length_m: Option<f64>,
    /// Step length: the side's toe at `b` minus the opposite toe at `ofs`, along the
    /// stride direction (m).
    pub step_length_m: Option<f64>,
    /// Walking speed: stride length / stride time (m/s).
    pub walking_speed_m_s: Option<f64>,
    /// Step width: the distance of the opposite heel at `ofs` from the line of the
    /// side's heel from `a` to `b` (m).
    pub step_width_m: Option<f64>,
}

impl CycleSpatiotemporal {
    /// Complete: every event and marker the parameters need was there.
    pub fn complete(&self) -> bool {
        self.opposite_foot_off_pct.is_some()
            && self.opposite_foot_contact_pct.is_some()
            && self.stride_length_m.is_some()
            && self.step_length_m.is_some()
    }
}

/// The metres per unit of `POINT:UNITS` (mm when absent).
fn metres_per_unit(capture: &Capture) -> Result<f64, C3dError> {
    let unit = capture
        .parameters()
        .get("POINT", "UNITS")
        .and_then(|p| p.strings())
        .and_then(|v| v.first().cloned())
        .unwrap_or_else(|| "mm".to_owned());
    match unit.trim().to_ascii_lowercase().as_str() {
        "mm" | "" => Ok(1e-3),
        "cm" => Ok(1e-2),
        "m" => Ok(1.0),
        _ => Err(C3dError::BadParameter {
            path: capture.path().to_owned(),
            group: "POINT".into(),
            name: "UNITS".into(),
            value: unit,
            reason: "expected mm, cm or m".into(),
        }),
    }
}

fn marker(
    capture: &Capture,
    core: &str,
    choice: &LabelChoice,
) -> Result<Option<Vec<Option<[f64; 3]>>>, C3dError> {
    match find_with(capture.point_labels(), core, choice) {
        Match::Found(i) => Ok(Some(capture.point_samples(i))),
        Match::Missing => Ok(None),
        Match::Ambiguous(candidates) => {
            let (subjects, models) = choices(&candidates, core);
            Err(C3dError::AmbiguousLabel {
                path: capture.path().to_owned(),
                core: core.to_owned(),
                candidates,
                subjects,
                models,
            })
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The spatiotemporal parameters of every cycle of `side` (all cycles the events give,
/// whatever gaps the angle outputs have).
pub fn side_spatiotemporal(
    capture: &Capture,
    side: Side,
) -> Result<Vec<CycleSpatiotemporal>, C3dError> {
    side_spatiotemporal_with(capture, side, &LabelChoice::default())
}

/// [`side_spatiotemporal`] with the markers of the chosen subject (its `Name:` prefix;
/// the model suffix does not apply to markers).
pub fn side_spatiotemporal_with(
    capture: &Capture,
    side: Side,
    choice: &LabelChoice,
) -> Result<Vec<CycleSpatiotemporal>, C3dError> {
    let markers = LabelChoice {
        subject: choice.subject.clone(),
        model: None,
    };
    let (cycles, _) = find_cycles(capture.events(), side, capture.frames());
    let other = match side {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    };
    let unit = metres_per_unit(capture)?;
    let l = side.letter();
    let o = other.letter();
    let toe = marker(capture, &format!("{l}TOE"), &markers)?;
    let heel = marker(capture, &format!("{l}HEE"), &markers)?;
    let otoe = marker(capture, &format!("{o}TOE"), &markers)?;
    let oheel = marker(capture, &format!("{o}HEE"), &markers)?;
    let rate = capture.point_rate();
    let first_index = |kind: EventKind, c: &Cycle| -> Option<usize> {
        capture
            .events()
            .iter()
            .filter(|e| e.side == other && e.kind == kind)
            .filter(|e| e.index > c.start as i64 && e.index < c.end as i64)
            .map(|e| e.index as usize)
            .min()
    };
    let at = |m: &Option<Vec<Option<[f64; 3]>>>, i: usize| {
        m.as_ref().and_then(|v| v.get(i).copied().flatten())
    };
    let mut out = Vec::with_capacity(cycles.len());
    for c in &cycles {
        let span = (c.end - c.start) as f64;
        let pct = |i: usize| 100.0 * (i - c.start) as f64 / span;
        let stride_time = span / rate;
        let ofo = first_index(EventKind::FootOff, c);
        let ofs = first_index(EventKind::FootStrike, c);
        let stride = match (at(&toe, c.start), at(&toe, c.end)) {
            (Some(a), Some(b)) => Some(sub(b, a)),
            _ => None,
        };
        let stride_length = stride.map(|s| norm(s) * unit);
        let step_length = match (stride, at(&toe, c.end), ofs.and_then(|i| at(&otoe, i))) {
            (Some(s), Some(b), Some(ot)) if norm(s) > 0.0 => {
                Some(dot(sub(b, ot), s) / norm(s) * unit)
            }
            _ => None,
        };
        let step_width = match (
            at(&heel, c.start),
            at(&heel, c.end),
            ofs.and_then(|i| at(&oheel, i)),
        ) {
            (Some(a), Some(b), Some(oh)) => {
                let line = sub(b, a);
                let n = norm(line);
                (n > 0.0).then(|| {
                    let w = sub(oh, a);
                    let along = dot(w, line) / n;
                    (dot(w, w) - along * along).max(0.0).sqrt() * unit
                })
            }
            _ => None,
        };
        out.push(CycleSpatiotemporal {
            side,
            start_frame: c.start_frame,
            end_frame: c.end_frame,
            stride_time_s: stride_time,
            cadence_steps_per_min: 120.0 / stride_time,
            foot_off_pct: c.foot_off_pct(),
            opposite_foot_off_pct: ofo.map(pct),
            opposite_foot_contact_pct: ofs.map(pct),
            step_time_s: ofs.map(|i| (c.end - i) as f64 / rate),
            single_support_s: match (ofo, ofs) {
                (Some(a), Some(b)) if b > a => Some((b - a) as f64 / rate),
                _ => None,
            },
            double_support_s: match (ofo, ofs) {
                (Some(a), Some(b)) if c.foot_off > b => {
                    Some(((a - c.start) + (c.foot_off - b)) as f64 / rate)
                }
                _ => None,
            },
            stride_length_m: stride_length,
            step_length_m: step_length,
            walking_speed_m_s: stride_length.map(|s| s / stride_time),
            step_width_m: step_width,
        });
    }
    Ok(out)
}

/// One value of Nexus's `ANALYSIS` group.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AnalysisValue {
    /// `ANALYSIS:CONTEXTS` (`Left`, `Right`).
    pub context: String,
    /// `ANALYSIS:NAMES` (e.g. `Cadence`).
    pub name: String,
    /// `ANALYSIS:UNITS`.
    pub unit: String,
    /// `ANALYSIS:VALUES`.
    pub value: f64,
}

/// The `ANALYSIS` group's first `ANALYSIS:USED` values (empty without the group).
pub fn analysis_values(capture: &Capture) -> Vec<AnalysisValue> {
    let p = capture.parameters();
    let n = p
        .get("ANALYSIS", "USED")
        .and_then(|u| u.first_number())
        .unwrap_or(0.0)
        .max(0.0) as usize;
    let names = p.joined_strings("ANALYSIS", "NAMES");
    let contexts = p.joined_strings("ANALYSIS", "CONTEXTS");
    let units = p.joined_strings("ANALYSIS", "UNITS");
    let values = p.joined_numbers("ANALYSIS", "VALUES");
    (0..n.min(names.len()).min(values.len()))
        .map(|i| AnalysisValue {
            context: contexts.get(i).cloned().unwrap_or_default(),
            name: names[i].clone(),
            unit: units.get(i).cloned().unwrap_or_default(),
            value: values[i],
        })
        .collect()
}

/// The header of the per-cycle spatiotemporal table (`import-c3d --spatiotemporal-out`).
pub const SPATIOTEMPORAL_HEADER: [&str; 19] = gait_core::spatiotemporal::HEADER;

/// One row of the per-cycle spatiotemporal table, whatever it was computed from (a C3D
/// file's events and markers, another program's per-side summary).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatiotemporalRow {
    /// The patient id.
    pub patient_id: String,
    /// The side.
    pub side: Side,
    /// The visit date (ISO).
    pub visit_date: String,
    /// The condition; a `condition` column is written when any row has one.
    pub condition: Option<String>,
    /// The kinematics trial of the cycle (empty when none).
    pub trial: String,
    /// The file the row comes from.
    pub file: String,
    /// Capture frame of the opening foot strike (empty when the source has none).
    pub start_frame: Option<i64>,
    /// Capture frame of the closing foot strike (empty when the source has none).
    pub end_frame: Option<i64>,
    /// One value per [`gait_core::spatiotemporal::PARAMETER_COLUMNS`], in order; empty
    /// where missing.
    pub values: [Option<f64>; 12],
}

/// Writes one row per cycle of every file: the leg, the kinematics trial id of the cycle
/// (empty when the cycle was skipped for the kinematics table, e.g. for a gap in an
/// angle), the file, the cycle's capture frames and its parameters (empty where an event
/// or marker is missing).
pub fn write_spatiotemporal<W: std::io::Write>(
    out: W,
    files: &[crate::import::FileImport],
    path: &std::path::Path,
) -> Result<(), C3dError> {
    let mut rows = Vec::new();
    for f in files {
        let trials = f.trials();
        for c in &f.spatiotemporal {
            let trial = trials
                .iter()
                .find(|(k, n)| k.side == c.side && n.cycle.start_frame == c.start_frame)
                .map(|(k, _)| k.trial.clone())
                .unwrap_or_default();
            rows.push(SpatiotemporalRow {
                patient_id: f.patient_id.clone(),
                side: c.side,
                visit_date: f.visit_date.clone(),
                condition: f.condition.clone(),
                trial,
                file: f.path.display().to_string(),
                start_frame: Some(c.start_frame),
                end_frame: Some(c.end_frame),
                values: [
                    Some(c.stride_time_s),
                    Some(c.cadence_steps_per_min),
                    Some(c.foot_off_pct),
                    c.opposite_foot_off_pct,
                    c.opposite_foot_contact_pct,
                    c.step_time_s,
                    c.single_support_s,
                    c.double_support_s,
                    c.stride_length_m,
                    c.step_length_m,
                    c.walking_speed_m_s,
                    c.step_width_m,
                ],
            });
        }
    }
    write_spatiotemporal_rows(out, &rows, path)
}

/// Writes the per-cycle spatiotemporal table ([`SPATIOTEMPORAL_HEADER`], with a
/// `condition` column after `visit_date` when a row has one): the one writer of the
/// format. Numbers in Rust's shortest round-trip form; missing values empty.
pub fn write_spatiotemporal_rows<W: std::io::Write>(
    out: W,
    rows: &[SpatiotemporalRow],
    path: &std::path::Path,
) -> Result<(), C3dError> {
    let err = |source| C3dError::Write {
        path: path.to_owned(),
        source,
    };
    let mut w = csv::Writer::from_writer(out);
    let with_condition = rows.iter().any(|r| r.condition.is_some());
    let mut header: Vec<&str> = SPATIOTEMPORAL_HEADER.to_vec();
    if with_condition {
        header.insert(3, "condition");
    }
    w.write_record(gait_core::spreadsheet::safe_cells(&header))
        .map_err(err)?;
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    let frame = |v: Option<i64>| v.map(|x| x.to_string()).unwrap_or_default();
    for r in rows {
        let mut rec = vec![
            r.patient_id.clone(),
            r.side.letter().to_owned(),
            r.visit_date.clone(),
        ];
        if with_condition {
            rec.push(r.condition.clone().unwrap_or_default());
        }
        rec.extend([
            r.trial.clone(),
            r.file.clone(),
            frame(r.start_frame),
            frame(r.end_frame),
        ]);
        rec.extend(r.values.iter().map(|v| opt(*v)));
        w.write_record(gait_core::spreadsheet::safe_cells(&rec))
            .map_err(err)?;
    }
    w.flush().map_err(|e| err(e.into()))?;
    Ok(())
}

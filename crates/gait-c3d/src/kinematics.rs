//! Plug-in Gait outputs of one capture, cut into normalised gait cycles, and the long
//! kinematics table of `docs/specification/data-and-stats.md`.

use std::io::Write;
use std::path::Path;

use gait_core::Column;

use crate::capture::{Capture, Sample, Side};
use crate::cycles::{find_cycles, Cycle, SkipReason, Skipped};
use crate::error::C3dError;
use crate::labels::{choices, find_with, LabelChoice, Match};

/// Samples per normalised cycle: 0, 1, …, 100 % of the cycle.
pub const CYCLE_SAMPLES: usize = 101;

/// The angle columns of the kinematics table, in order (degrees, Plug-in Gait signs):
/// the first nine of the one column list, [`gait_core::Column::ALL`].
pub const ANGLE_COLUMNS: [&str; 9] = {
    let c = Column::ALL;
    [
        c[0].name(),
        c[1].name(),
        c[2].name(),
        c[3].name(),
        c[4].name(),
        c[5].name(),
        c[6].name(),
        c[7].name(),
        c[8].name(),
    ]
};

/// The full header of the kinematics table, in order: the key columns, then every
/// column of [`gait_core::Column::ALL`].
pub const HEADER: [&str; 17] = {
    let k = Column::KEY_COLUMNS;
    let c = Column::ALL;
    [
        k[0],
        k[1],
        k[2],
        k[3],
        k[4],
        k[5],
        c[0].name(),
        c[1].name(),
        c[2].name(),
        c[3].name(),
        c[4].name(),
        c[5].name(),
        c[6].name(),
        c[7].name(),
        c[8].name(),
        c[9].name(),
        c[10].name(),
    ]
};

/// Where each angle column comes from: (Plug-in Gait output without the side letter,
/// component 0/1/2 = X/Y/Z).
pub const ANGLE_SOURCES: [(&str, usize); 9] = [
    ("PelvisAngles", 0),
    ("PelvisAngles", 1),
    ("PelvisAngles", 2),
    ("HipAngles", 0),
    ("HipAngles", 1),
    ("HipAngles", 2),
    ("KneeAngles", 0),
    ("AnkleAngles", 0),
    ("FootProgressAngles", 2),
];

/// What an optional column holds: the one list of `gait-core`.
pub use gait_core::Quantity;

/// Where each of [`gait_core::Column::OPTIONAL`] comes from, in its order: (Plug-in Gait
/// output without the side letter, component X/Y/Z = 0/1/2).
const OPTIONAL_SOURCES: [(&str, usize); 26] = [
    ("KneeAngles", 1),
    ("KneeAngles", 2),
    ("AnkleAngles", 1),
    ("AnkleAngles", 2),
    ("FootProgressAngles", 0),
    ("FootProgressAngles", 1),
    ("ThoraxAngles", 0),
    ("ThoraxAngles", 1),
    ("ThoraxAngles", 2),
    ("SpineAngles", 0),
    ("SpineAngles", 1),
    ("SpineAngles", 2),
    ("ShoulderAngles", 0),
    ("ShoulderAngles", 1),
    ("ShoulderAngles", 2),
    ("ElbowAngles", 0),
    ("HipMoment", 0),
    ("HipMoment", 1),
    ("HipMoment", 2),
    ("KneeMoment", 0),
    ("KneeMoment", 1),
    ("KneeMoment", 2),
    ("AnkleMoment", 1),
    ("AnkleMoment", 2),
    ("HipPower", 2),
    ("KneePower", 2),
];

/// The optional columns, after [`HEADER`], in order: (column, Plug-in Gait output without
/// the side letter, component X/Y/Z = 0/1/2, quantity). Names and quantities are those of
/// [`gait_core::Column::OPTIONAL`] (the list gaitstats reads too). Written when a file of
/// the import holds the output; Plug-in Gait signs, as for the required columns
/// (docs/formats.md).
pub const OPTIONAL_COLUMNS: [(&str, &str, usize, Quantity); 26] = {
    let mut out = [("", "", 0, Quantity::Angle); 26];
    let mut i = 0;
    while i < 26 {
        let c = Column::OPTIONAL[i];
        out[i] = (
            c.name(),
            OPTIONAL_SOURCES[i].0,
            OPTIONAL_SOURCES[i].1,
            c.quantity(),
        );
        i += 1;
    }
    out
};

/// `AnkleMoment` X (plantarflexor +), converted to N·m/kg.
pub const MOMENT_SOURCE: (&str, usize) = ("AnkleMoment", 0);
/// `AnklePower` Z (generation +), W/kg.
pub const POWER_SOURCE: (&str, usize) = ("AnklePower", 2);

/// One side's raw series, one value per stored frame (`None`: missing).
#[derive(Debug, Clone)]
struct SideSeries {
    angles: Vec<Vec<Option<f64>>>,
    moment: Option<Vec<Option<f64>>>,
    power: Option<Vec<Option<f64>>>,
    /// One per [`OPTIONAL_COLUMNS`]: `None` when the file lacks the output.
    optional: Vec<Option<Vec<Option<f64>>>>,
}

/// A normalised gait cycle: 101 samples of each column.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NormalisedCycle {
    /// The cycle in stored frames and capture frames.
    pub cycle: Cycle,
    /// `foot_off_pct`: the foot off's position in the cycle (%).
    pub foot_off_pct: f64,
    /// `angles[c][p]`: column `ANGLE_COLUMNS[c]` at `p` % of the cycle (deg).
    pub angles: Vec<Vec<f64>>,
    /// Ankle moment (N·m/kg) at 0..100 %; `None` when absent or with a gap in the cycle.
    pub ankle_moment: Option<Vec<f64>>,
    /// Ankle power (W/kg) at 0..100 %; `None` when absent or with a gap in the cycle.
    pub ankle_power: Option<Vec<f64>>,
    /// One per [`OPTIONAL_COLUMNS`] at 0..100 %: `None` when the file lacks the output
    /// or it has a gap in the cycle.
    pub optional: Vec<Option<Vec<f64>>>,
}

/// The cycles of one side of one capture.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SideCycles {
    /// The side.
    pub side: Side,
    /// The cycles imported, in time order.
    pub cycles: Vec<NormalisedCycle>,
    /// The foot-strike pairs skipped, with the reason.
    pub skipped: Vec<Skipped>,
    /// The point labels used for each output (angle sources first, then moment, power).
    pub labels: Vec<String>,
}

fn column_of(capture: &Capture, index: usize, component: usize, scale: f64) -> Vec<Option<f64>> {
    capture
        .point_samples(index)
        .into_iter()
        .map(|s: Sample| s.map(|v| v[component] * scale))
        .collect()
}

fn lookup(capture: &Capture, core: &str, choice: &LabelChoice) -> Result<Option<usize>, C3dError> {
    match find_with(capture.point_labels(), core, choice) {
        Match::Found(i) => Ok(Some(i)),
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

/// Factor from the file's moment unit to N·m/kg: `Nmm` (Nexus, per kg) → 1/1000.
fn moment_scale(capture: &Capture) -> Result<f64, C3dError> {
    let unit = capture.moment_units().unwrap_or_else(|| "Nmm".to_owned());
    let u = unit
        .trim()
        .to_ascii_lowercase()
        .replace(['.', '·', ' '], "");
    let u = u.trim_end_matches("/kg");
    match u {
        "nmm" | "" => Ok(1e-3),
        "nm" => Ok(1.0),
        _ => Err(C3dError::BadParameter {
            path: capture.path().to_owned(),
            group: "POINT".into(),
            name: "MOMENT_UNITS".into(),
            value: unit.clone(),
            reason: "expected Nmm or Nm (per kg body mass)".into(),
        }),
    }
}

fn side_series(
    capture: &Capture,
    side: Side,
    choice: &LabelChoice,
) -> Result<(SideSeries, Vec<String>), C3dError> {
    let l = side.letter();
    let mut angles = Vec::new();
    let mut labels = Vec::new();
    for (output, comp) in ANGLE_SOURCES {
        let core = format!("{l}{output}");
        let i = lookup(capture, &core, choice)?.ok_or_else(|| C3dError::MissingLabel {
            path: capture.path().to_owned(),
            core: core.clone(),
        })?;
        if !labels.contains(&capture.point_labels()[i]) {
            labels.push(capture.point_labels()[i].clone());
        }
        angles.push(column_of(capture, i, comp, 1.0));
    }
    let mscale = moment_scale(capture)?;
    let moment = match lookup(capture, &format!("{l}{}", MOMENT_SOURCE.0), choice)? {
        Some(i) => {
            labels.push(capture.point_labels()[i].clone());
            Some(column_of(capture, i, MOMENT_SOURCE.1, mscale))
        }
        None => None,
    };
    let power = match lookup(capture, &format!("{l}{}", POWER_SOURCE.0), choice)? {
        Some(i) => {
            labels.push(capture.point_labels()[i].clone());
            Some(column_of(capture, i, POWER_SOURCE.1, 1.0))
        }
        None => None,
    };
    let mut optional = Vec::with_capacity(OPTIONAL_COLUMNS.len());
    for (_, output, comp, quantity) in OPTIONAL_COLUMNS {
        let scale = if quantity == Quantity::Moment {
            mscale
        } else {
            1.0
        };
        optional.push(match lookup(capture, &format!("{l}{output}"), choice)? {
            Some(i) => {
                if !labels.contains(&capture.point_labels()[i]) {
                    labels.push(capture.point_labels()[i].clone());
                }
                Some(column_of(capture, i, comp, scale))
            }
            None => None,
        });
    }
    Ok((
        SideSeries {
            angles,
            moment,
            power,
            optional,
        },
        labels,
    ))
}

/// Linear interpolation of `v[start..=end]` at 0, 1, …, 100 % of the cycle, the event
/// positions being whole frames (`numpy.interp` on the frame grid).
pub fn normalise(v: &[f64], start: usize, end: usize) -> Vec<f64> {
    let span = (end - start) as f64;
    (0..CYCLE_SAMPLES)
        .map(|p| {
            let x = start as f64 + span * p as f64 / 100.0;
            let i = (x.floor() as usize).min(end);
            if i >= end {
                v[end]
            } else {
                let t = x - i as f64;
                v[i] + t * (v[i + 1] - v[i])
            }
        })
        .collect()
}

fn complete(series: &[Option<f64>], start: usize, end: usize) -> Option<Vec<f64>> {
    series[start..=end].iter().copied().collect()
}

/// The cycles of one side: found from the events, checked for gaps, normalised.
pub fn side_cycles(capture: &Capture, side: Side) -> Result<SideCycles, C3dError> {
    side_cycles_with(capture, side, &LabelChoice::default())
}

/// [`side_cycles`] with the outputs chosen by subject prefix and model suffix.
pub fn side_cycles_with(
    capture: &Capture,
    side: Side,
    choice: &LabelChoice,
) -> Result<SideCycles, C3dError> {
    let (series, labels) = side_series(capture, side, choice)?;
    let (found, mut skipped) = find_cycles(capture.events(), side, capture.frames());
    let first = capture.first_frame();
    let mut cycles = Vec::new();
    'cycle: for c in found {
        let mut angles = Vec::with_capacity(ANGLE_COLUMNS.len());
        for (col, s) in ANGLE_COLUMNS.iter().zip(&series.angles) {
            match complete(s, c.start, c.end) {
                Some(v) => angles.push(normalise(&v, 0, c.end - c.start)),
                None => {
                    let missing_at: Vec<usize> =
                        (c.start..=c.end).filter(|&i| s[i].is_none()).collect();
                    skipped.push(Skipped {
                        side,
                        start_frame: c.start_frame,
                        end_frame: c.end_frame,
                        reason: SkipReason::Gap {
                            column: col,
                            frame: missing_at[0] as i64 + first,
                            missing: missing_at.len(),
                        },
                    });
                    continue 'cycle;
                }
            }
        }
        let kin = |s: &Option<Vec<Option<f64>>>| {
            s.as_ref()
                .and_then(|s| complete(s, c.start, c.end))
                .map(|v| normalise(&v, 0, c.end - c.start))
        };
        cycles.push(NormalisedCycle {
            cycle: c,
            foot_off_pct: c.foot_off_pct(),
            angles,
            ankle_moment: kin(&series.moment),
            ankle_power: kin(&series.power),
            optional: series.optional.iter().map(kin).collect(),
        });
    }
    skipped.sort_by_key(|s| s.start_frame);
    Ok(SideCycles {
        side,
        cycles,
        skipped,
        labels,
    })
}

/// One trial's identity in the kinematics table.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TrialKey {
    /// The patient id.
    pub patient_id: String,
    /// The side.
    pub side: Side,
    /// ISO date of the gait analysis.
    pub visit_date: String,
    /// The trial's condition; a `condition` column is written when any trial has one.
    pub condition: Option<String>,
    /// Unique per leg: `<file stem>_<side><n>`, n counting the side's cycles from 1.
    pub trial: String,
}

/// What the kinematics table holds of one normalised cycle, whatever it was read from
/// (a C3D file's events, another program's export): the one writer, [`write_table`],
/// takes any of them.
pub trait CycleColumns {
    /// `foot_off_pct`: the foot off's position in the cycle (%).
    fn foot_off_pct(&self) -> f64;
    /// The nine angle curves in [`ANGLE_COLUMNS`] order, [`CYCLE_SAMPLES`] each (deg).
    fn angles(&self) -> &[Vec<f64>];
    /// Ankle moment (N·m/kg) at 0..100 %, if the cycle has it.
    fn ankle_moment(&self) -> Option<&[f64]>;
    /// Ankle power (W/kg) at 0..100 %, if the cycle has it.
    fn ankle_power(&self) -> Option<&[f64]>;
    /// Optional column `k` of [`OPTIONAL_COLUMNS`] at 0..100 %, if the cycle has it.
    fn optional(&self, k: usize) -> Option<&[f64]>;
}

impl CycleColumns for NormalisedCycle {
    fn foot_off_pct(&self) -> f64 {
        self.foot_off_pct
    }
    fn angles(&self) -> &[Vec<f64>] {
        &self.angles
    }
    fn ankle_moment(&self) -> Option<&[f64]> {
        self.ankle_moment.as_deref()
    }
    fn ankle_power(&self) -> Option<&[f64]> {
        self.ankle_power.as_deref()
    }
    fn optional(&self, k: usize) -> Option<&[f64]> {
        self.optional.get(k).and_then(Option::as_deref)
    }
}

/// Writes the kinematics table (header of [`HEADER`] — without an angle column some
/// cycle lacks —, then the [`OPTIONAL_COLUMNS`] that at least one cycle holds, one row
/// per sample) to `out`. Numbers are written in Rust's
/// shortest round-trip form; empty kinetics and optional values stay empty.
pub fn write_table<W: Write, C: CycleColumns>(
    out: W,
    rows: &[(TrialKey, &C)],
    path: &Path,
) -> Result<(), C3dError> {
    let err = |source| C3dError::Write {
        path: path.to_owned(),
        source,
    };
    let mut w = csv::Writer::from_writer(out);
    let present: Vec<usize> = (0..OPTIONAL_COLUMNS.len())
        .filter(|&k| rows.iter().any(|(_, c)| c.optional(k).is_some()))
        .collect();
    // An angle column is written when every cycle has it (an empty curve is none: an
    // OpenSim motion has no foot progression angle); the reader takes a file without
    // an optional angle column.
    let angles: Vec<usize> = (0..ANGLE_COLUMNS.len())
        .filter(|&a| {
            rows.iter()
                .all(|(_, c)| c.angles().get(a).is_some_and(|v| !v.is_empty()))
        })
        .collect();
    let with_condition = rows.iter().any(|(k, _)| k.condition.is_some());
    let keys = Column::KEY_COLUMNS.len();
    let mut header: Vec<&str> = HEADER[..keys]
        .iter()
        .copied()
        .chain(angles.iter().map(|&a| ANGLE_COLUMNS[a]))
        .chain(HEADER[keys + ANGLE_COLUMNS.len()..].iter().copied())
        .chain(present.iter().map(|&k| OPTIONAL_COLUMNS[k].0))
        .collect();
    if with_condition {
        // After the leg key's visit date, as in the legs table (docs/formats.md).
        header.insert(3, "condition");
    }
    w.write_record(gait_core::spreadsheet::safe_cells(&header))
        .map_err(err)?;
    let mut rec: Vec<String> = Vec::with_capacity(header.len());
    for (key, c) in rows {
        // A stop request ([`gait_core::cancel`], Ctrl-C in Python) between trials: a
        // batch of hundreds of files writes a table of a hundred megabytes.
        if gait_core::cancel::requested() {
            return Err(err(csv::Error::from(std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                "stopped on request",
            ))));
        }
        for p in 0..CYCLE_SAMPLES {
            rec.clear();
            rec.push(key.patient_id.clone());
            rec.push(key.side.letter().to_owned());
            rec.push(key.visit_date.clone());
            if with_condition {
                rec.push(key.condition.clone().unwrap_or_default());
            }
            rec.push(key.trial.clone());
            rec.push(p.to_string());
            rec.push(c.foot_off_pct().to_string());
            for &a in &angles {
                rec.push(c.angles()[a][p].to_string());
            }
            for k in [c.ankle_moment(), c.ankle_power()] {
                rec.push(k.map(|v| v[p].to_string()).unwrap_or_default());
            }
            for &k in &present {
                rec.push(c.optional(k).map(|v| v[p].to_string()).unwrap_or_default());
            }
            w.write_record(gait_core::spreadsheet::safe_cells(&rec))
                .map_err(err)?;
        }
    }
    w.flush().map_err(|e| err(e.into()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a straight line interpolation is exact: v = 2·frame + 1 sampled at frames
    /// 10..=60 gives 2·(10 + 0.5·p) + 1 at p %.
    #[test]
    fn normalise_is_exact_on_a_line() {
        let v: Vec<f64> = (0..80).map(|f| 2.0 * f as f64 + 1.0).collect();
        let n = normalise(&v, 10, 60);
        assert_eq!(n.len(), CYCLE_SAMPLES);
        for (p, x) in n.iter().enumerate() {
            approx::assert_relative_eq!(
                *x,
                2.0 * (10.0 + 0.5 * p as f64) + 1.0,
                max_relative = 1e-14
            );
        }
    }
}

//! The subject's measures a Plug-in Gait C3D file holds (body mass, height, leg
//! lengths in `PROCESSING`), and the starting legs table written from them
//! (`gaitkit import-c3d --legs-out`): one row per leg the import found, with the columns
//! of the legs table (`gait_core::legs::COLUMNS`), the clinical ones left empty for the
//! lab to fill, then `height_m` and `leg_length_m`.

use std::io::Write;
use std::path::Path;

use crate::capture::{Capture, Side};
use crate::error::C3dError;
use crate::import::FileImport;

/// Millimetres per metre: Plug-in Gait stores height and leg lengths in mm.
const MM_PER_M: f64 = 1000.0;

/// The subject's measures of one file, where it has them.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SubjectMeasures {
    /// Body mass, kg (`PROCESSING:Bodymass`).
    pub body_mass_kg: Option<f64>,
    /// Height, m (`PROCESSING:Height`, mm).
    pub height_m: Option<f64>,
    /// Leg length, m, left then right (`PROCESSING:LLegLength` / `RLegLength`, or
    /// `LeftLegLength` / `RightLegLength`, mm).
    pub leg_length_m: [Option<f64>; 2],
}

impl SubjectMeasures {
    /// The leg length of `side`, m.
    pub fn leg_length(&self, side: Side) -> Option<f64> {
        self.leg_length_m[usize::from(side == Side::Right)]
    }
}

/// The first finite, positive number of the first of `names` found in `PROCESSING`,
/// else in `SUBJECTS` (some exporters put the subject's measures there).
fn measure(capture: &Capture, names: &[&str]) -> Option<f64> {
    let p = capture.parameters();
    ["PROCESSING", "SUBJECTS"].iter().find_map(|group| {
        names.iter().find_map(|name| {
            p.get(group, name)
                .and_then(|x| x.first_number())
                .filter(|v| v.is_finite() && *v > 0.0)
        })
    })
}

/// The measures `capture` holds (none of them is required).
pub fn subject_measures(capture: &Capture) -> SubjectMeasures {
    let mm = |names: &[&str]| measure(capture, names).map(|v| v / MM_PER_M);
    SubjectMeasures {
        body_mass_kg: measure(capture, &["Bodymass", "BodyMass"]),
        height_m: mm(&["Height"]),
        leg_length_m: [
            mm(&["LLegLength", "LeftLegLength"]),
            mm(&["RLegLength", "RightLegLength"]),
        ],
    }
}

/// The columns of the starting legs table after those of the legs table.
pub const LEGS_EXTRA_COLUMNS: [&str; 2] = ["height_m", "leg_length_m"];

/// Writes the starting legs table: the legs table's columns (with `condition` after
/// `visit_date` when the import gave conditions), then [`LEGS_EXTRA_COLUMNS`]; one row
/// per leg (patient, side, visit, condition) with a cycle, in the order the files
/// give them, its measures from the leg's first file. Only `patient_id`, `side`,
/// `visit_date`, `body_mass_kg` and the extra columns are filled: the diagnosis, the
/// age and the criterion columns are the lab's.
pub fn write_legs_start<W: Write>(
    out: W,
    files: &[FileImport],
    path: &Path,
) -> Result<(), C3dError> {
    let err = |source| C3dError::Write {
        path: path.to_owned(),
        source,
    };
    let with_condition = files.iter().any(|f| f.condition.is_some());
    let mut header: Vec<&str> = gait_core::legs::COLUMNS.to_vec();
    let visit = header
        .iter()
        .position(|c| *c == "visit_date")
        .expect("the legs table has a visit_date column");
    if with_condition {
        header.insert(visit + 1, "condition");
    }
    header.extend(LEGS_EXTRA_COLUMNS);
    let mut w = csv::Writer::from_writer(out);
    w.write_record(gait_core::spreadsheet::safe_cells(&header))
        .map_err(err)?;
    let num = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    let mut seen: Vec<(&str, Side, &str, Option<&str>)> = Vec::new();
    for f in files {
        for s in f.sides.iter().filter(|s| !s.cycles.is_empty()) {
            let key = (
                f.patient_id.as_str(),
                s.side,
                f.visit_date.as_str(),
                f.condition.as_deref(),
            );
            if seen.contains(&key) {
                continue;
            }
            seen.push(key);
            let rec: Vec<String> = header
                .iter()
                .map(|c| match *c {
                    "patient_id" => f.patient_id.clone(),
                    "side" => s.side.letter().to_owned(),
                    "visit_date" => f.visit_date.clone(),
                    "condition" => f.condition.clone().unwrap_or_default(),
                    "body_mass_kg" => num(f.subject.body_mass_kg),
                    "height_m" => num(f.subject.height_m),
                    "leg_length_m" => num(f.subject.leg_length(s.side)),
                    _ => String::new(),
                })
                .collect();
            w.write_record(gait_core::spreadsheet::safe_cells(&rec))
                .map_err(err)?;
        }
    }
    w.flush().map_err(|e| err(e.into()))?;
    Ok(())
}

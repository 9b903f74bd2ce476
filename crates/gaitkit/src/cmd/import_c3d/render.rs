//! The import report as tables: cycles per file and side, the cycles, the files not
//! read, and the EMG terminal-swing figures per cycle.

use gait_c3d::batch::BatchReport;
use gait_c3d::FileImport;

use crate::render::{Cell, Table};

pub fn report_tables(r: &BatchReport) -> Vec<Table> {
    // A condition column only when the import gave conditions.
    let with_condition = r.files.iter().any(|f| f.condition.is_some());
    let mut header = vec!["file", "patient_id", "visit_date"];
    if with_condition {
        header.push("condition");
    }
    header.extend(["rate (Hz)", "side", "cycles", "skipped", "skipped: reasons"]);
    let mut per_side = Table::new(
        "import_sides",
        &format!(
            "Cycles per file and side (written to {})",
            r.kinematics.display()
        ),
        &header,
    );
    let mut cycles = Table::new(
        "import_cycles",
        "Cycles (frames counted from the capture's frame 1)",
        &[
            "file",
            "side",
            "trial",
            "start frame",
            "end frame",
            "foot_off_pct (% of cycle)",
            "kinetics",
        ],
    );
    for f in &r.files {
        let name = file_name(f.file);
        for s in &f.sides {
            let reasons: Vec<String> = s
                .skipped
                .iter()
                .map(|k| format!("{}–{}: {}", k.start_frame, k.end_frame, k.reason))
                .collect();
            let mut row = vec![
                Cell::text(name.clone()),
                Cell::text(f.patient_id),
                Cell::text(f.visit_date),
            ];
            if with_condition {
                row.push(Cell::text(f.condition.unwrap_or_default()));
            }
            row.extend([
                Cell::num(Some(f.point_rate_hz), 0),
                Cell::text(s.side),
                Cell::Count(s.cycles.len()),
                Cell::Count(s.skipped.len()),
                Cell::text(reasons.join("; ")),
            ]);
            per_side.push(row);
            for c in &s.cycles {
                cycles.push(vec![
                    Cell::text(name.clone()),
                    Cell::text(s.side),
                    Cell::text(c.trial.clone()),
                    Cell::from(c.start_frame as usize),
                    Cell::from(c.end_frame as usize),
                    Cell::num(Some(c.foot_off_pct), 2),
                    Cell::text(if c.kinetics { "yes" } else { "empty (gap)" }),
                ]);
            }
        }
    }
    let mut tables = vec![per_side, cycles];
    if !r.rejected.is_empty() {
        let mut rej = Table::new("import_rejected", "Files not imported", &["file", "error"]);
        for x in r.rejected {
            rej.push_text(vec![x.file.display().to_string(), x.error.clone()]);
        }
        tables.push(rej);
    }
    tables
}

fn file_name(p: &std::path::Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

pub fn emg_table(files: &[FileImport]) -> Table {
    let mut t = Table::new(
        "import_emg",
        "EMG terminal swing (87–100 % of the cycle) per cycle: envelope mean vs quietest-window mean + 3 SD",
        &["file", "side", "channel", "cycle", "ts mean", "threshold", "unit", "terminal swing"],
    );
    for f in files {
        let name = file_name(&f.path);
        for e in &f.emg {
            if let Some(p) = &e.problem {
                t.push_text(vec![
                    name.clone(),
                    e.side.letter().into(),
                    e.channel.clone(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    format!("not available: {p}"),
                ]);
            }
            for (i, c) in e.cycles.iter().enumerate() {
                t.push(vec![
                    Cell::text(name.clone()),
                    Cell::text(e.side.letter()),
                    Cell::text(e.channel.clone()),
                    Cell::Count(i + 1),
                    Cell::scientific(Some(c.terminal_swing_mean), 4),
                    Cell::scientific(Some(c.threshold), 4),
                    Cell::text(e.unit.clone()),
                    Cell::text(format!("{:?}", c.activity).to_lowercase()),
                ]);
            }
        }
    }
    t
}

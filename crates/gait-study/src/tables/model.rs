//! The model's tables: its changes in the paper's Table 2 layout, the runs'
//! integration work and the paper's claims.

use triceps_sim::claims::ClaimVerdict;
use triceps_sim::{Angles, Muscle, RunResult};

use crate::table_model::{Cell, Table};

/// Row labels of the nine model changes, with units (in [`Angles::NAMES`] order).
pub const ANGLE_LABELS: [&str; 9] = [
    "pelvic obliquity (deg)",
    "pelvic anterior tilt (deg)",
    "pelvic retraction (deg)",
    "hip adduction (deg)",
    "hip extension (deg)",
    "hip internal rotation (deg)",
    "knee extension (deg)",
    "ankle plantarflexion (deg)",
    "foot inclination (deg)",
];

/// The model's changes in the paper's Table 2 layout: one column per posture, nine
/// rows and the recoil time per muscle condition.
pub fn model_table(runs: &[RunResult]) -> Table {
    let mut postures: Vec<&str> = Vec::new();
    for r in runs {
        if !postures.contains(&r.posture.as_str()) {
            postures.push(&r.posture);
        }
    }
    let mut header = vec!["muscle", "change at recoil"];
    header.extend(postures.iter().copied());
    let (set, side) = runs
        .first()
        .map(|r| (r.posture_set.clone(), r.side.letter().to_owned()))
        .unwrap_or_default();
    let mut t = Table::new(
        "changes",
        &format!(
            "Model: change from start at muscle recoil (deg; the paper's signs), posture set {set}, side {side}"
        ),
        &header,
    );
    let mut muscles: Vec<Muscle> = Vec::new();
    for r in runs {
        if !muscles.contains(&r.muscle) {
            muscles.push(r.muscle);
        }
    }
    for m in muscles {
        let row_runs: Vec<Option<&RunResult>> = postures
            .iter()
            .map(|p| runs.iter().find(|r| r.posture == *p && r.muscle == m))
            .collect();
        for (i, label) in ANGLE_LABELS.iter().enumerate().take(Angles::NAMES.len()) {
            let mut row: Vec<Cell> = vec![m.name().into(), (*label).into()];
            row.extend(
                row_runs
                    .iter()
                    .map(|r| Cell::num(r.map(|r| r.changes_deg.values()[i]), 1)),
            );
            t.push(row);
        }
        let mut row: Vec<Cell> = vec![m.name().into(), "recoil time (s)".into()];
        row.extend(row_runs.iter().map(|r| match r {
            Some(r) if r.recoiled => Cell::num(Some(r.recoil_time_s), 3),
            Some(r) => format!("none by {:.3}", r.recoil_time_s).into(),
            None => Cell::num(None, 3),
        }));
        t.push(row);
    }
    t
}

/// The runs' integration work and contact.
pub fn runs_table(runs: &[RunResult]) -> Table {
    let mut stats = Table::new(
        "runs",
        "Runs: integration work and contact",
        &[
            "posture",
            "muscle",
            "recoiled",
            "time (s)",
            "steps",
            "rejected steps",
            "function evaluations",
            "max penetration (mm)",
        ],
    );
    for r in runs {
        stats.push(vec![
            r.posture.clone().into(),
            r.muscle.name().into(),
            if r.recoiled { "yes" } else { "no" }.into(),
            Cell::num(Some(r.recoil_time_s), 4),
            r.stats.steps.into(),
            r.stats.rejected_steps.into(),
            r.stats.function_evaluations.into(),
            Cell::num(Some(r.stats.max_penetration_m * 1e3), 4),
        ]);
    }
    stats
}

/// The paper's four claims against this model's runs.
pub fn claims_table(claims: &[ClaimVerdict]) -> Table {
    let mut t = Table::new(
        "claims",
        "The paper's claims (docs/model.md) against this model's physics",
        &[
            "claim",
            "reproduced",
            "criteria held",
            "statement",
            "failures",
        ],
    );
    for c in claims {
        t.push(vec![
            Cell::Count(usize::from(c.claim)),
            if c.reproduced { "yes" } else { "no" }.into(),
            format!("{}/{}", c.held, c.checked).into(),
            c.statement.into(),
            c.failures.join("; ").into(),
        ]);
    }
    t
}

//! Writes every reported angle of the default sweeps (both posture sets, all three
//! muscle conditions, side R, default parameters) to a JSON file, at full precision.
//! Run once on the engine before the speed-up; `tests/engine_snapshot.rs` checks the
//! current engine against the stored file.
//!
//! `cargo run --release -p triceps-sim --example angles_snapshot -- OUT.json`

use std::io::Write;

use triceps_sim::{Angles, Model, Muscle, Parameters, PostureLibrary, Side};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .ok_or("usage: angles_snapshot OUT.json")?;
    let model = Model::new(Parameters::default())?;
    let lib = PostureLibrary::builtin()?;
    let mut runs = Vec::new();
    for set in ["equinus", "perry"] {
        for r in model.sweep(lib.set(set)?, &Muscle::ALL, Side::Right)? {
            let changes: serde_json::Map<String, serde_json::Value> = Angles::NAMES
                .iter()
                .zip(r.changes_deg.values())
                .map(|(n, v)| (n.to_string(), v.into()))
                .collect();
            let end: serde_json::Map<String, serde_json::Value> = Angles::NAMES
                .iter()
                .zip(r.end_deg.values())
                .map(|(n, v)| (n.to_string(), v.into()))
                .collect();
            runs.push(serde_json::json!({
                "posture_set": set,
                "posture": r.posture,
                "muscle": r.muscle,
                "recoiled": r.recoiled,
                "recoil_time_s": r.recoil_time_s,
                "changes_deg": changes,
                "end_deg": end,
            }));
        }
    }
    let doc = serde_json::json!({
        "source": "triceps-sim at commit e25c363 (before the engine speed-up), default parameters, side R",
        "runs": runs,
    });
    let mut f = std::fs::File::create(out)?;
    writeln!(f, "{}", serde_json::to_string_pretty(&doc)?)?;
    Ok(())
}

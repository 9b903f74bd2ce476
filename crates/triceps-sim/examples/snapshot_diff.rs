//! The largest change of any reported angle (and recoil time) of both default sweeps
//! against the engine before the speed-up (`tests/data/angles_before.json`, the
//! reference of `tests/engine_snapshot.rs`), with the integration work, for the
//! default tolerance or the ones given:
//!
//! `cargo run --release -p triceps-sim --example snapshot_diff [TOL...]`

use triceps_sim::{Angles, Model, Muscle, Parameters, PostureLibrary, Side};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = include_str!("../tests/data/angles_before.json");
    let doc: serde_json::Value = serde_json::from_str(text)?;
    let stored = doc["runs"].as_array().ok_or("no runs")?;
    let tolerances: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let defaults = Parameters::default();
    let tolerances = if tolerances.is_empty() {
        vec![defaults.tolerance]
    } else {
        tolerances
    };
    let lib = PostureLibrary::builtin()?;
    for tol in tolerances {
        let model = Model::new(Parameters {
            tolerance: tol,
            ..defaults.clone()
        })?;
        let mut runs = Vec::new();
        for set in ["equinus", "perry"] {
            runs.extend(
                model
                    .sweep_on(lib.set(set)?, &Muscle::ALL, Side::Right, 2)?
                    .into_iter()
                    .map(|r| (set, r)),
            );
        }
        let (mut worst, mut at, mut worst_t) = (0.0_f64, String::new(), 0.0_f64);
        let mut evals = 0;
        for ((set, r), s) in runs.iter().zip(stored) {
            evals += r.stats.function_evaluations;
            worst_t = worst_t
                .max((s["recoil_time_s"].as_f64().unwrap_or(f64::NAN) - r.recoil_time_s).abs());
            for (key, values) in [
                ("changes_deg", r.changes_deg.values()),
                ("end_deg", r.end_deg.values()),
            ] {
                for (name, v) in Angles::NAMES.iter().zip(values) {
                    let d = (s[key][name].as_f64().unwrap_or(f64::NAN) - v).abs();
                    if d > worst {
                        worst = d;
                        at = format!("{set}/{}/{:?} {key}.{name}", r.posture, r.muscle);
                    }
                }
            }
        }
        println!(
            "tolerance {tol:e}: largest angle change {worst:.2e} deg ({at}), recoil time {worst_t:.1e} s, evaluations {evals}"
        );
    }
    Ok(())
}

//! Wall time, CPU time (Linux: /proc/self/stat) and integration work of the 24-run
//! sweep of each posture set on one thread — a quick look that stays meaningful on a
//! loaded machine (CPU time); the benchmark of record is `benches/sweep.rs`.
//!
//! `cargo run --release -p triceps-sim --example sweep_time`

use std::time::Instant;

use triceps_sim::{Model, Muscle, Parameters, PostureLibrary, Side};

/// User + system CPU seconds of this process so far (0 where /proc is absent).
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the parenthesised command name; utime and stime are 14 and 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = Model::new(Parameters::default())?;
    let lib = PostureLibrary::builtin()?;
    for set in ["equinus", "perry"] {
        let s = lib.set(set)?;
        let mut best = f64::INFINITY;
        let mut best_cpu = f64::INFINITY;
        let mut runs = Vec::new();
        for _ in 0..3 {
            let (t0, c0) = (Instant::now(), cpu_seconds());
            runs = model.sweep(s, &Muscle::ALL, Side::Right)?;
            best = best.min(t0.elapsed().as_secs_f64());
            best_cpu = best_cpu.min(cpu_seconds() - c0);
        }
        let steps: u64 = runs.iter().map(|r| r.stats.steps).sum();
        let rejected: u64 = runs.iter().map(|r| r.stats.rejected_steps).sum();
        let evals: u64 = runs.iter().map(|r| r.stats.function_evaluations).sum();
        println!(
            "{set}: wall {best:.3} s, CPU {best_cpu:.2} s (best of 3); steps {steps}, rejected {rejected}, evaluations {evals}, {:.2} µs CPU per evaluation",
            best_cpu / evals as f64 * 1e6
        );
    }
    Ok(())
}

//! One-shot timings of the two-way permutation tests on 10,000 curves × 101
//! samples (`anova2` 2 × 2 cells of 2,500 legs, `anova2onerm` 2 groups of 2,500
//! legs × 2 conditions, `anova2rm` 2,500 legs × 2 × 2 cells: the data of the
//! `spm_anova` bench): per design the three fields' permutation inference with
//! 10,000 seeded Monte-Carlo orderings, timed once (a run takes seconds to
//! minutes, too long for criterion's repeated samples), wall clock and the
//! process's CPU time (all threads), and the three thresholds so that two builds
//! can be compared.
//!
//! `cargo bench --workspace --bench spm_anova2_perm [-- [--permutations N] [DESIGN...]]`
//! (designs `anova2`, `anova2onerm`, `anova2rm`; all three by default).

use std::time::Instant;

use gaitstats::stats::spm::{SpmF2, SpmPermutations};
use gaitstats::stats::Alpha;

#[path = "common/two_way.rs"]
mod common;

/// CPU time of this process so far (user + system, all threads) from
/// `/proc/self/stat` (Linux; in USER_HZ = 100 ticks per second, fixed by the
/// kernel's ABI), or `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (which is in parentheses and may hold spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime: fields 14 and 15 of the line, 12 and 13 after the name.
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn main() {
    let mut permutations = SpmPermutations::DEFAULT_ITERATIONS;
    let mut chosen: Vec<String> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            // cargo bench passes --bench to a harness-less bench.
            "--bench" => {}
            "--permutations" => {
                permutations = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--permutations N");
            }
            _ => chosen.push(a),
        }
    }
    let cohorts = common::two_way_cohorts();
    let designs = [
        ("anova2", SpmF2::anova2(&cohorts.between)),
        ("anova2onerm", SpmF2::anova2onerm(&cohorts.onerm)),
        ("anova2rm", SpmF2::anova2rm(&cohorts.rm)),
    ];
    let alpha = Alpha::default();
    let plan = SpmPermutations::new(permutations, SpmPermutations::default().seed())
        .expect("a permutation count within the limits");
    println!("design       permutations  threads  wall_s   cpu_s    thresholds (A, B, A×B)");
    for (name, spm) in designs {
        if !chosen.is_empty() && !chosen.iter().any(|c| c == name) {
            continue;
        }
        let spm = spm.expect("the design's F fields");
        let cpu0 = cpu_seconds();
        let t0 = Instant::now();
        let result = spm.permutation(alpha, plan).expect("permutation inference");
        let wall = t0.elapsed().as_secs_f64();
        let cpu = cpu0.zip(cpu_seconds()).map(|(a, b)| b - a);
        let thresholds: Vec<String> = result
            .iter()
            .map(|r| match r {
                Ok(inf) => format!("{:.17e}", inf.threshold()),
                Err(e) => format!("({e})"),
            })
            .collect();
        println!(
            "{name:<12} {permutations:>12}  {:>7}  {wall:>7.2}  {:>7}  {}",
            rayon::current_num_threads(),
            cpu.map_or("-".to_string(), |c| format!("{c:.2}")),
            thresholds.join(", ")
        );
    }
}

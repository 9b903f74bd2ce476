//! One-shot timings of the curve designs on 10,000 legs × 101 samples, with random
//! field theory and with 10,000 seeded Monte-Carlo permutations: a permutation run
//! takes seconds to minutes, too long for criterion's repeated samples. Per design
//! the RFT inference (building the statistic and inferring every effect; the
//! fastest of 3 runs, wall clock) and the permutation inference once (wall clock
//! and the process's CPU time over all threads), with the permutation thresholds
//! printed so that two builds can be compared. The data are those of the
//! `spm_anova` and `spm_hotelling` benches:
//!
//! * `anova1` (4 groups × 2,500 legs), `anova1rm` (5,000 legs × 2 conditions);
//! * `anova2` (2 × 2 cells of 2,500 legs), `anova2onerm` (2 groups of 2,500 legs
//!   × 2 conditions), `anova2rm` (2,500 legs × 2 × 2 cells): the three effects;
//! * `hotelling2` (5,000 + 5,000 legs), `hotelling_paired` (10,000 pairs),
//!   `hotelling1` (10,000 legs), 2 variables;
//! * `ancova1` (the `anova1` groups with one covariate, a speed drawn per leg) and
//!   `ancova1rm` (the `anova1rm` legs with a speed per leg and condition): RFT only,
//!   an ANCOVA has no permutation twin (docs/statistics.md).
//!
//! `cargo bench --workspace --bench spm_once [-- [--permutations N] [DESIGN...]]`
//! (all designs by default).

use std::time::Instant;

use gaitstats::stats::spm::{Covariate, Effect, SpmAncova, SpmF, SpmF2, SpmPermutations, SpmT2};
use gaitstats::stats::Alpha;

#[path = "common/anova.rs"]
mod anova;
#[path = "common/hotelling.rs"]
mod hotelling;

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

/// The fastest of 3 runs of `f`, in ms.
fn best_of_3(mut f: impl FnMut()) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

/// Times `perm` once; prints the row of `name`.
fn report(name: &str, rft_ms: f64, permutations: u64, perm: impl FnOnce() -> Vec<f64>) {
    let cpu0 = cpu_seconds();
    let t0 = Instant::now();
    let thresholds = perm();
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu0.zip(cpu_seconds()).map(|(a, b)| b - a);
    let thresholds: Vec<String> = thresholds.iter().map(|t| format!("{t:.17e}")).collect();
    println!(
        "{name:<17} {rft_ms:>8.1}  {permutations:>12}  {:>7}  {wall:>8.2}  {:>8}  {}",
        rayon::current_num_threads(),
        cpu.map_or("-".to_string(), |c| format!("{c:.2}")),
        thresholds.join(", ")
    );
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
    let wanted = |name: &str| chosen.is_empty() || chosen.iter().any(|c| c == name);
    let alpha = Alpha::default();
    let plan = SpmPermutations::new(permutations, SpmPermutations::default().seed())
        .expect("a permutation count within the limits");
    println!(
        "design             rft_ms  permutations  threads  perm_wall_s  perm_cpu_s  thresholds"
    );
    let (groups, conditions) = anova::one_way_cohorts();
    type OneWay<'a> = (&'a str, Box<dyn Fn() -> SpmF + 'a>);
    let one_way: [OneWay<'_>; 2] = [
        ("anova1", Box::new(|| SpmF::anova1(&groups).expect("F"))),
        (
            "anova1rm",
            Box::new(|| SpmF::anova1rm(&conditions).expect("F")),
        ),
    ];
    for (name, build) in &one_way {
        if !wanted(name) {
            continue;
        }
        let rft = best_of_3(|| {
            build().rft(alpha).expect("rft");
        });
        let spm = build();
        report(name, rft, permutations, || {
            vec![spm.permutation(alpha, plan).expect("perm").threshold()]
        });
    }
    // A walking speed per curve (m/s), 0.6–1.4, from a fixed sequence (the data
    // are the one-way designs'; the timing does not depend on the values).
    let speed = |n: usize| Covariate {
        name: "walking_speed".into(),
        values: (0..n)
            .map(|i| 0.6 + 0.8 * ((i * 7919) % 1000) as f64 / 1000.0)
            .collect(),
    };
    let rows: usize = groups.iter().map(|g| g.legs()).sum();
    let cond_rows: usize = conditions.iter().map(|c| c.legs()).sum();
    type Ancova<'a> = (&'a str, Box<dyn Fn() -> SpmAncova + 'a>);
    let ancova: [Ancova<'_>; 2] = [
        (
            "ancova1",
            Box::new(|| SpmAncova::anova1(&groups, &[speed(rows)]).expect("F")),
        ),
        (
            "ancova1rm",
            Box::new(|| SpmAncova::anova1rm(&conditions, &[speed(cond_rows)]).expect("F")),
        ),
    ];
    for (name, build) in &ancova {
        if !wanted(name) {
            continue;
        }
        let rft = best_of_3(|| {
            build().rft(alpha).expect("rft");
        });
        report(name, rft, 0, Vec::new);
    }
    let cohorts = anova::two_way_cohorts();
    type TwoWay<'a> = (&'a str, Box<dyn Fn() -> SpmF2 + 'a>);
    let two_way: [TwoWay<'_>; 3] = [
        (
            "anova2",
            Box::new(|| SpmF2::anova2(&cohorts.between).expect("F")),
        ),
        (
            "anova2onerm",
            Box::new(|| SpmF2::anova2onerm(&cohorts.onerm).expect("F")),
        ),
        (
            "anova2rm",
            Box::new(|| SpmF2::anova2rm(&cohorts.rm).expect("F")),
        ),
    ];
    for (name, build) in &two_way {
        if !wanted(name) {
            continue;
        }
        let rft = best_of_3(|| {
            let f = build();
            for e in Effect::ALL {
                f.rft(e, alpha).expect("rft");
            }
        });
        let spm = build();
        report(name, rft, permutations, || {
            spm.permutation(alpha, plan)
                .expect("perm")
                .iter()
                .map(|r| r.as_ref().map_or(f64::NAN, |i| i.threshold()))
                .collect()
        });
    }
    let [a, b, pa, pb] = hotelling::hotelling_cohorts();
    type T2<'a> = (&'a str, Box<dyn Fn() -> SpmT2 + 'a>);
    let t2: [T2<'_>; 3] = [
        (
            "hotelling2",
            Box::new(|| SpmT2::two_sample(&a, &b).expect("T2")),
        ),
        (
            "hotelling_paired",
            Box::new(|| SpmT2::paired(&pa, &pb).expect("T2")),
        ),
        (
            "hotelling1",
            Box::new(|| SpmT2::one_sample(&pa, None).expect("T2")),
        ),
    ];
    for (name, build) in &t2 {
        if !wanted(name) {
            continue;
        }
        let rft = best_of_3(|| {
            build().rft(alpha).expect("rft");
        });
        let spm = build();
        report(name, rft, permutations, || {
            vec![spm.permutation(alpha, plan).expect("perm").threshold()]
        });
    }
}

//! SPM{F} on 10,000 legs × 101 samples: the one-way ANOVA of four groups of 2,500
//! legs (`anova1`) and the repeated-measures ANOVA of 5,000 legs in two conditions
//! (`anova1rm`, 10,000 curves), each with random field theory inference and with
//! 10,000 Monte-Carlo permutations (smooth random curves around a gait-like mean);
//! and the two-way designs on 10,000 curves: `anova2` (2 × 2 cells of 2,500 legs),
//! `anova2onerm` (2 groups of 2,500 legs × 2 conditions), `anova2rm` (2,500 legs ×
//! 2 × 2 cells), the three effects each, by RFT and by 10,000 permutations.
//!
//! `cargo bench -p gaitstats --bench spm_anova` (`-- two_way` for the two-way ones)

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use gaitstats::stats::spm::{Effect, SpmF, SpmF2, SpmPermutations};
use gaitstats::stats::{Alpha, Curves};

#[path = "common/anova.rs"]
mod common;
use common::{one_way_cohorts, two_way_cohorts};

fn bench(c: &mut Criterion) {
    let (groups, conditions) = one_way_cohorts();
    let alpha = Alpha::default();
    let plan = SpmPermutations::default();
    let mut g = c.benchmark_group("spm_anova_10000x101");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("anova1_rft", |b| {
        b.iter(|| {
            SpmF::anova1(&groups)
                .expect("F")
                .rft(alpha)
                .expect("rft")
                .clusters()
                .len()
        })
    });
    g.bench_function("anova1rm_rft", |b| {
        b.iter(|| {
            SpmF::anova1rm(&conditions)
                .expect("F")
                .rft(alpha)
                .expect("rft")
                .clusters()
                .len()
        })
    });
    let f1 = SpmF::anova1(&groups).expect("F");
    let frm = SpmF::anova1rm(&conditions).expect("F");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("anova1_permutation_10000", |b| {
        b.iter(|| f1.permutation(alpha, plan).expect("perm").threshold())
    });
    g.bench_function("anova1rm_permutation_10000", |b| {
        b.iter(|| frm.permutation(alpha, plan).expect("perm").threshold())
    });
    g.finish();
}

/// A two-way design's constructor.
type Build = fn(&[Vec<Curves>]) -> Result<SpmF2, gaitstats::stats::NotComputable>;

/// The three two-way designs on 10,000 curves.
fn two_way(c: &mut Criterion) {
    let common::TwoWayCohorts { between, onerm, rm } = two_way_cohorts();
    let alpha = Alpha::default();
    let plan = SpmPermutations::default();
    let designs: [(&str, Build, &Vec<Vec<Curves>>); 3] = [
        ("anova2", SpmF2::anova2, &between),
        ("anova2onerm", SpmF2::anova2onerm, &onerm),
        ("anova2rm", SpmF2::anova2rm, &rm),
    ];
    let mut g = c.benchmark_group("spm_anova_two_way_10000x101");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    for (name, build, data) in designs {
        g.bench_function(format!("{name}_rft"), |b| {
            b.iter(|| {
                let f = build(data).expect("F");
                Effect::ALL
                    .map(|e| f.rft(e, alpha).expect("rft").clusters().len())
                    .iter()
                    .sum::<usize>()
            })
        });
    }
    g.sampling_mode(criterion::SamplingMode::Flat)
        .measurement_time(Duration::from_secs(10));
    for (name, build, data) in designs {
        let f = build(data).expect("F");
        g.bench_function(format!("{name}_permutation_10000"), |b| {
            b.iter(|| {
                f.permutation(alpha, plan)
                    .expect("perm")
                    .iter()
                    .filter(|r| r.is_ok())
                    .count()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench, two_way);
criterion_main!(benches);

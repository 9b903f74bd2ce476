//! Two-sample SPM{t} on 10,000 legs × 101 samples (5,000 per group, smooth random
//! curves around a gait-like mean): the SPM{t} with random field theory inference
//! (target < 50 ms) and with 10,000 Monte-Carlo permutations (target < 5 s), one
//! core.
//!
//! Measured (2 shared cores, load about 2.5): SPM{t} + RFT 11.8 ms; 10,000
//! permutations 1.04 s.
//!
//! `cargo bench -p gaitstats --bench spm`

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use gaitstats::stats::spm::{SpmPermutations, SpmT, Tails};
use gaitstats::stats::{Alpha, Variance};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Legs per group.
const LEGS_PER_GROUP: usize = 5_000;

/// The same smooth curves as the ANOVA benches (a knee-like mean plus random cosine
/// modes per leg).
#[path = "common/anova.rs"]
#[allow(dead_code)]
mod anova;

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let a = anova::group(&mut rng, LEGS_PER_GROUP, 0.3);
    let b = anova::group(&mut rng, LEGS_PER_GROUP, 0.0);
    let alpha = Alpha::default();
    let mut g = c.benchmark_group("spm_two_sample_10000x101");
    g.bench_function("spm_t_and_rft", |bch| {
        bch.iter(|| {
            let spm = SpmT::two_sample(&a, &b, Variance::Pooled).expect("spm");
            spm.rft(alpha, Tails::Two).expect("rft").clusters().len()
        })
    });
    let spm = SpmT::two_sample(&a, &b, Variance::Pooled).expect("spm");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    g.bench_function("permutation_10000", |bch| {
        bch.iter(|| {
            spm.permutation(alpha, Tails::Two, SpmPermutations::default())
                .expect("permutation")
                .threshold()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

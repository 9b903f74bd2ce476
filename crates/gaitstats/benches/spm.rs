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
use gaitstats::stats::{Alpha, Curves, Variance};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const LEGS_PER_GROUP: usize = 5_000;
const SAMPLES: usize = 101;

/// Smooth curves: a knee-like mean plus three random cosine modes per leg.
fn group(rng: &mut ChaCha8Rng, shift: f64) -> Curves {
    let rows: Vec<Vec<f64>> = (0..LEGS_PER_GROUP)
        .map(|_| {
            let (a, b, c): (f64, f64, f64) = (rng.gen(), rng.gen(), rng.gen());
            (0..SAMPLES)
                .map(|i| {
                    let x = i as f64 / (SAMPLES - 1) as f64;
                    let mean = 5.0 + 55.0 * (-0.5 * ((x - 0.72) / 0.09f64).powi(2)).exp();
                    mean + shift * (-0.5 * ((x - 0.3) / 0.05f64).powi(2)).exp()
                        + 4.0 * (a - 0.5) * (std::f64::consts::TAU * x + b).cos()
                        + 3.0 * (c - 0.5) * (2.0 * std::f64::consts::TAU * x + a).sin()
                        + 0.5 * (rng.gen::<f64>() - 0.5)
                })
                .collect()
        })
        .collect();
    Curves::new(rows, SAMPLES).expect("finite curves")
}

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let a = group(&mut rng, 0.3);
    let b = group(&mut rng, 0.0);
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

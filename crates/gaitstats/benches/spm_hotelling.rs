//! Hotelling's T² on 10,000 legs × 101 samples × 2 variables (hip rotation and pelvic
//! rotation-like smooth curves, correlated): the two-sample T² (5,000 legs per group),
//! the paired T² (10,000 pairs) and the one-sample T² (10,000 legs), each with random
//! field theory inference and with 10,000 Monte-Carlo permutations; and the confidence
//! bands (two-sample and paired) on the same curves. One core.
//!
//! Measured (2 shared cores at a load of about 20, so upper bounds): T² + RFT 593 ms
//! (two-sample), 526 ms (paired), 517 ms (one-sample); bands 44 ms (two-sample),
//! 60 ms (paired); two-sample 10,000 permutations [7.7 s, 33 s, 69 s] (at nice 19).
//!
//! `cargo bench -p gaitstats --bench spm_hotelling`

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use gaitstats::stats::spm::{ci_pairedsample, ci_twosample, CiDatum, SpmPermutations, SpmT2};
use gaitstats::stats::{Alpha, Curves};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SAMPLES: usize = 101;

/// `legs` legs of two correlated smooth variables (random cosine modes per leg).
fn legs(rng: &mut ChaCha8Rng, legs: usize, shift: f64) -> [Curves; 2] {
    let mut hip = Vec::with_capacity(legs);
    let mut pelvis = Vec::with_capacity(legs);
    for _ in 0..legs {
        let (a, b, c): (f64, f64, f64) = (rng.gen(), rng.gen(), rng.gen());
        let h: Vec<f64> = (0..SAMPLES)
            .map(|i| {
                let x = i as f64 / (SAMPLES - 1) as f64;
                5.0 * (std::f64::consts::TAU * x).sin()
                    + shift * (-0.5 * ((x - 0.3) / 0.05f64).powi(2)).exp()
                    + 4.0 * (a - 0.5) * (std::f64::consts::TAU * x + b).cos()
                    + 0.5 * (rng.gen::<f64>() - 0.5)
            })
            .collect();
        let p: Vec<f64> = h
            .iter()
            .enumerate()
            .map(|(i, v)| {
                0.5 * v + 3.0 * (c - 0.5) * (i as f64 / 16.0).sin() + 0.3 * rng.gen::<f64>()
            })
            .collect();
        hip.push(h);
        pelvis.push(p);
    }
    [
        Curves::new(hip, SAMPLES).expect("finite"),
        Curves::new(pelvis, SAMPLES).expect("finite"),
    ]
}

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let a = legs(&mut rng, 5_000, 0.3);
    let b = legs(&mut rng, 5_000, 0.0);
    let pa = legs(&mut rng, 10_000, 0.2);
    let pb = legs(&mut rng, 10_000, 0.0);
    let alpha = Alpha::default();
    let mut g = c.benchmark_group("hotelling_10000x101x2");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("two_sample_rft", |bch| {
        bch.iter(|| {
            SpmT2::two_sample(&a, &b)
                .expect("t2")
                .rft(alpha)
                .expect("rft")
                .threshold()
        })
    });
    g.bench_function("paired_rft", |bch| {
        bch.iter(|| {
            SpmT2::paired(&pa, &pb)
                .expect("t2")
                .rft(alpha)
                .expect("rft")
                .threshold()
        })
    });
    g.bench_function("one_sample_rft", |bch| {
        bch.iter(|| {
            SpmT2::one_sample(&pa, None)
                .expect("t2")
                .rft(alpha)
                .expect("rft")
                .threshold()
        })
    });
    g.bench_function("ci_twosample", |bch| {
        bch.iter(|| {
            ci_twosample(&a[0], &b[0], alpha, CiDatum::Difference)
                .expect("ci")
                .threshold
        })
    });
    g.bench_function("ci_pairedsample", |bch| {
        bch.iter(|| {
            ci_pairedsample(&pa[0], &pb[0], alpha, CiDatum::Difference)
                .expect("ci")
                .threshold
        })
    });
    let two = SpmT2::two_sample(&a, &b).expect("t2");
    let paired = SpmT2::paired(&pa, &pb).expect("t2");
    let one = SpmT2::one_sample(&pa, None).expect("t2");
    g.measurement_time(Duration::from_secs(30));
    for (name, spm) in [
        ("two_sample", &two),
        ("paired", &paired),
        ("one_sample", &one),
    ] {
        g.bench_function(format!("{name}_permutation_10000"), |bch| {
            bch.iter(|| {
                spm.permutation(alpha, SpmPermutations::default())
                    .expect("permutation")
                    .threshold()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

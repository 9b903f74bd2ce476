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
use gaitstats::stats::Alpha;

#[path = "common/hotelling.rs"]
mod common;
use common::hotelling_cohorts;

fn bench(c: &mut Criterion) {
    let [a, b, pa, pb] = hotelling_cohorts();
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

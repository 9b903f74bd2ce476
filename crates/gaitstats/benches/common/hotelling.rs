//! The cohorts of the Hotelling benches (10,000 legs × 101 samples × 2 correlated
//! variables), shared by `spm_hotelling` (criterion) and `spm_once` (one-shot
//! timings).

use gaitstats::stats::Curves;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Samples per curve.
pub const SAMPLES: usize = 101;

/// `legs` legs of two correlated smooth variables (random cosine modes per leg).
pub fn legs(rng: &mut ChaCha8Rng, legs: usize, shift: f64) -> [Curves; 2] {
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

/// The cohorts (seed 11): two groups of 5,000 legs (`a`, `b`; two-sample) and
/// 10,000 legs in two conditions (`pa`, `pb`; paired, and `pa` alone one-sample).
pub fn hotelling_cohorts() -> [[Curves; 2]; 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let a = legs(&mut rng, 5_000, 0.3);
    let b = legs(&mut rng, 5_000, 0.0);
    let pa = legs(&mut rng, 10_000, 0.2);
    let pb = legs(&mut rng, 10_000, 0.0);
    [a, b, pa, pb]
}

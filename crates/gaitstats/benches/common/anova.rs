//! The cohorts of the ANOVA benches: smooth random curves around a gait-like mean
//! (10,000 curves × 101 samples per design), shared by `spm_anova` (criterion) and
//! `spm_once` (one-shot timings), so both time the same data.

use gaitstats::stats::Curves;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Samples per curve.
pub const SAMPLES: usize = 101;

/// `legs` smooth curves: a knee-like mean plus random cosine modes per leg.
pub fn group(rng: &mut ChaCha8Rng, legs: usize, shift: f64) -> Curves {
    Curves::new(group_rows(rng, legs, shift), SAMPLES).expect("finite curves")
}

/// A mid-stance bump of height 1 at `x` (0–1 of the cycle), the effect the cohorts'
/// groups and conditions differ by.
fn bump(x: f64) -> f64 {
    (-0.5 * ((x - 0.3) / 0.05f64).powi(2)).exp()
}

/// `rows` with `shift` × [`bump`] added, plus fresh noise (the same legs in another
/// condition or cell).
fn shifted(rng: &mut ChaCha8Rng, rows: &[Vec<f64>], shift: f64) -> Vec<Vec<f64>> {
    rows.iter()
        .map(|r| {
            r.iter()
                .enumerate()
                .map(|(i, v)| {
                    v + shift * bump(i as f64 / (SAMPLES - 1) as f64)
                        + 0.5 * (rng.gen::<f64>() - 0.5)
                })
                .collect()
        })
        .collect()
}

/// The rows of [`group`].
pub fn group_rows(rng: &mut ChaCha8Rng, legs: usize, shift: f64) -> Vec<Vec<f64>> {
    (0..legs)
        .map(|_| {
            let (a, b, c): (f64, f64, f64) = (rng.gen(), rng.gen(), rng.gen());
            (0..SAMPLES)
                .map(|i| {
                    let x = i as f64 / (SAMPLES - 1) as f64;
                    let mean = 5.0 + 55.0 * (-0.5 * ((x - 0.72) / 0.09f64).powi(2)).exp();
                    mean + shift * bump(x)
                        + 4.0 * (a - 0.5) * (std::f64::consts::TAU * x + b).cos()
                        + 3.0 * (c - 0.5) * (2.0 * std::f64::consts::TAU * x + a).sin()
                        + 0.5 * (rng.gen::<f64>() - 0.5)
                })
                .collect()
        })
        .collect()
}

/// The one-way cohorts (seed 11): four groups of 2,500 legs (`anova1`) and 5,000
/// legs in two conditions (`anova1rm`; the second the same legs shifted in
/// mid-stance plus noise).
pub fn one_way_cohorts() -> (Vec<Curves>, [Curves; 2]) {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let groups: Vec<Curves> = (0..4)
        .map(|g| group(&mut rng, 2_500, 0.1 * g as f64))
        .collect();
    let base_rows = group_rows(&mut rng, 5_000, 0.0);
    let afo = shifted(&mut rng, &base_rows, 0.2);
    let base = Curves::new(base_rows, SAMPLES).expect("finite");
    (groups, [base, Curves::new(afo, SAMPLES).expect("finite")])
}

/// The cells of the three two-way designs on 10,000 curves each: `anova2` (2 × 2
/// cells of 2,500 legs), `anova2onerm` (2 groups of 2,500 legs × 2 conditions),
/// `anova2rm` (2,500 legs × 2 × 2 cells).
pub struct TwoWayCohorts {
    /// `cells[a][b]`, A and B between legs.
    pub between: Vec<Vec<Curves>>,
    /// `groups[g][b]`, B repeated within each leg.
    pub onerm: Vec<Vec<Curves>>,
    /// `cells[a][b]`, the same legs in every cell.
    pub rm: Vec<Vec<Curves>>,
}

/// The two-way cohorts (seed 12).
pub fn two_way_cohorts() -> TwoWayCohorts {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let cells = |rng: &mut ChaCha8Rng| -> Vec<Vec<Curves>> {
        (0..2)
            .map(|a| {
                (0..2)
                    .map(|b| group(rng, 2_500, 0.1 * (a + 2 * b) as f64))
                    .collect()
            })
            .collect()
    };
    let between = cells(&mut rng);
    // Repeated cells: the same legs in each cell, shifted per cell plus noise.
    let repeated = |rng: &mut ChaCha8Rng, legs: usize, cells: usize| -> Vec<Curves> {
        let base = group_rows(rng, legs, 0.0);
        (0..cells)
            .map(|k| Curves::new(shifted(rng, &base, 0.1 * k as f64), SAMPLES).expect("finite"))
            .collect()
    };
    let onerm: Vec<Vec<Curves>> = (0..2).map(|_| repeated(&mut rng, 2_500, 2)).collect();
    let mut rm4 = repeated(&mut rng, 2_500, 4).into_iter();
    let rm: Vec<Vec<Curves>> = (0..2).map(|_| rm4.by_ref().take(2).collect()).collect();
    TwoWayCohorts { between, onerm, rm }
}

//! The SPM{t}'s warnings on constructed degenerate cases: the warning is there, in
//! words, and the statistic is what it is without it.
//!
//! Expected t: the textbook one-sample t of the pairs' differences,
//! `mean(d) / (sd(d) / sqrt(n))` with the n − 1 standard deviation, computed here
//! from the offsets (scipy's `ttest_rel` gives the same; its formula, not this
//! crate's GLM, is what the test restates). Expected t* : the same data with a
//! smooth wobble added (a non-degenerate field) gives a larger t*, and the
//! degenerate one is the t* of a field of ~0 resels, as spm1d computes it
//! (`tests/reference/spm_designs_expected.json` holds spm1d's own values for such
//! pairs on the shipped paired cohort, checked by the CLI's curves tests).

use gaitstats::stats::spm::{
    Method, SpmDesign, SpmRecord, SpmT, SpmWarningKind, Tails, DEGENERATE_FWHM_FACTOR,
};
use gaitstats::stats::{Alpha, Curves};

const Q: usize = 101;

/// Curve k of condition b: a smooth shape common to all, plus a per-leg shape.
fn base(k: usize, i: usize) -> f64 {
    let x = i as f64 / (Q - 1) as f64;
    20.0 * (std::f64::consts::PI * x).sin() + (k as f64 * 0.7) * (3.0 * x + k as f64).cos()
}

/// Per-leg constant offsets a − b.
const OFFSETS: [f64; 6] = [5.0, 7.5, 4.0, 6.5, 8.0, 5.5];

fn curves(rows: Vec<Vec<f64>>) -> Curves {
    Curves::new(rows, Q).expect("valid curves")
}

#[test]
fn a_constant_offset_per_pair_warns_and_keeps_spm1ds_statistic() {
    let b: Vec<Vec<f64>> = (0..6)
        .map(|k| (0..Q).map(|i| base(k, i)).collect())
        .collect();
    let a: Vec<Vec<f64>> = b
        .iter()
        .zip(OFFSETS)
        .map(|(row, d)| row.iter().map(|v| v + d).collect())
        .collect();
    let spm = SpmT::paired(&curves(a), &curves(b)).expect("computable");
    // The residuals are constant along the cycle: the FWHM is float rounding.
    assert!(
        spm.fwhm() > DEGENERATE_FWHM_FACTOR * (Q - 1) as f64,
        "fwhm {}",
        spm.fwhm()
    );
    let n = OFFSETS.len() as f64;
    let mean = OFFSETS.iter().sum::<f64>() / n;
    let sd = (OFFSETS.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let t_expected = mean / (sd / n.sqrt());
    for (i, t) in spm.t().iter().enumerate() {
        assert!(
            (t - t_expected).abs() < 1e-9 * t_expected,
            "t at {i}: {t}, textbook {t_expected}"
        );
    }
    let rft = spm.rft(Alpha::default(), Tails::Two).expect("inference");
    let record = rft.record();
    let w = record
        .warning
        .clone()
        .expect("a degenerate-smoothness warning");
    assert_eq!(w.kind, SpmWarningKind::DegenerateSmoothness);
    assert!(w.reason.contains("% of the cycle"), "{}", w.reason);
    assert!(w.what_to_do.contains("spm-perm"), "{}", w.what_to_do);
    // The statistic is unchanged by the warning.
    assert_eq!(record.t.as_deref(), Some(spm.t()));
    assert_eq!(record.fwhm, Some(spm.fwhm()));
    assert_eq!(record.threshold, Some(rft.threshold()));
    assert_eq!(record.clusters.len(), 1);
    assert_eq!(
        (record.clusters[0].start_pct, record.clusters[0].end_pct),
        (0.0, 100.0)
    );
    // Permutation inference does not use the smoothness: no warning.
    let perm = spm
        .permutation(
            Alpha::default(),
            Tails::Two,
            gaitstats::stats::spm::SpmPermutations::default(),
        )
        .expect("inference");
    assert!(perm.record().warning.is_none());

    // A smooth wobble per pair makes the field non-degenerate: no warning.
    let b2: Vec<Vec<f64>> = (0..6)
        .map(|k| (0..Q).map(|i| base(k, i)).collect())
        .collect();
    let a2: Vec<Vec<f64>> = b2
        .iter()
        .zip(OFFSETS)
        .enumerate()
        .map(|(k, (row, d))| {
            row.iter()
                .enumerate()
                .map(|(i, v)| v + d + ((i as f64 / 12.0) + k as f64).sin())
                .collect()
        })
        .collect();
    let smooth = SpmT::paired(&curves(a2), &curves(b2)).expect("computable");
    assert!(smooth.fwhm() < (Q - 1) as f64, "fwhm {}", smooth.fwhm());
    let rft2 = smooth.rft(Alpha::default(), Tails::Two).expect("inference");
    assert!(rft2.record().warning.is_none());
    assert!(rft2.threshold() > rft.threshold());
}

#[test]
fn identical_pairs_at_a_sample_say_why_and_what_to_do() {
    let b: Vec<Vec<f64>> = (0..6)
        .map(|k| (0..Q).map(|i| base(k, i)).collect())
        .collect();
    // a equals b at sample 0 in every pair, and differs elsewhere.
    let a: Vec<Vec<f64>> = b
        .iter()
        .enumerate()
        .map(|(k, row)| {
            row.iter()
                .enumerate()
                .map(|(i, v)| v + (i as f64 / 20.0) * (1.0 + k as f64 * 0.1))
                .collect()
        })
        .collect();
    let result =
        SpmT::paired(&curves(a), &curves(b)).and_then(|s| s.rft(Alpha::default(), Tails::Two));
    let record = SpmRecord::of(
        SpmDesign::Paired,
        Alpha::default(),
        Tails::Two,
        Method::Rft,
        &result,
    );
    assert!(record.t.is_none());
    assert_eq!(
        record.reason.as_deref(),
        Some("zero variance in pairs at sample 0: every curve has the same value there")
    );
    let w = record.warning.expect("a zero-variance warning");
    assert_eq!(w.kind, SpmWarningKind::ZeroVariance);
    assert!(w.reason.contains("every pair's difference"), "{}", w.reason);
    assert!(w.what_to_do.contains("window mean"), "{}", w.what_to_do);
}

//! Hostile data for the statistics: spreads that are float rounding, SPM{t} on too
//! few curves, and constant curves. Each case states what a correct answer is.
//!
//! Where these numbers come from: the data are built so that the true spread is 0
//! (b = a − 5 written as decimals; values equal in decimal reached along different
//! float paths). scipy 1.11's `ttest_rel` / `ttest_ind` on the same floats return
//! |t| ≈ 1e15–1e16 and p ≈ 1e-200 (the absurd statistic these tests rule out); the
//! correct answer is "not computable, zero variance", which is what they assert.

use gaitstats::stats::spm::{SpmDesign, SpmPermutations, SpmRecord, SpmT, Tails};
use gaitstats::stats::{
    compare, pearson, ttest_ind, ttest_rel, Alpha, ComparisonTest, Curves, Input, NotComputable,
    Permutation, Variance,
};

/// Window means as a CSV holds them: four decimals, parsed.
fn decimals(values: &[f64]) -> Vec<f64> {
    values
        .iter()
        .map(|v| format!("{v:.4}").parse().unwrap())
        .collect()
}

fn barefoot() -> Vec<f64> {
    decimals(&[
        12.3456, 15.0912, 9.87, 14.0023, 11.1111, 13.3333, 10.4567, 16.789, 8.0101, 12.9876,
    ])
}

#[test]
fn a_paired_design_with_b_equal_to_a_minus_5_is_zero_variance_not_t_1e16() {
    let a = barefoot();
    // afo = barefoot − 5, as the CSV writes it (decimals), then read back.
    let b = decimals(&a.iter().map(|v| v - 5.0).collect::<Vec<_>>());
    let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    assert!(
        d.iter().any(|v| *v != 5.0),
        "the differences differ by rounding: {d:?}"
    );
    let err = ttest_rel(&a, &b).unwrap_err();
    assert!(
        matches!(
            err,
            NotComputable::ConstantToRounding {
                what: Input::Differences,
                ..
            }
        ),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("the differences are constant to rounding"),
        "{text}"
    );
    // The comparison record: no t, no p, the reason, and the mean difference (5).
    let rec = compare(ComparisonTest::PairedT, &a, &b);
    assert_eq!((rec.statistic, rec.p), (None, None));
    assert!(rec
        .reason
        .as_deref()
        .unwrap()
        .contains("constant to rounding"));
    assert!((rec.mean_diff.unwrap() - 5.0).abs() < 1e-12);
}

#[test]
fn groups_equal_in_decimal_give_no_student_or_welch_t() {
    // 0.3 reached as 0.1 + 0.2 and as 0.3; 0.7 as 0.4 + 0.3 and 0.7: equal in
    // decimal, not in binary.
    let a = [0.1 + 0.2, 0.3, 0.3, 0.1 + 0.2, 0.3];
    let b = [0.4 + 0.3, 0.7, 0.7, 0.4 + 0.3];
    assert!(a.iter().any(|v| *v != 0.3));
    for v in [Variance::Pooled, Variance::Welch] {
        let err = ttest_ind(&a, &b, v).unwrap_err();
        assert!(
            matches!(
                err,
                NotComputable::ConstantToRounding {
                    what: Input::BothGroups,
                    ..
                }
            ),
            "{v}: {err}"
        );
        assert!(err
            .to_string()
            .contains("both groups are constant to rounding"));
    }
}

#[test]
fn one_group_constant_to_rounding_beside_a_real_spread_is_computed() {
    let a = [0.1 + 0.2, 0.3, 0.3, 0.1 + 0.2, 0.3];
    let b = [0.9, 0.5, 0.7, 0.65, 0.8];
    let t = ttest_ind(&a, &b, Variance::Pooled).expect("one near-constant group is fine");
    assert!(t.t().is_finite() && t.t().abs() < 100.0, "t = {}", t.t());
}

#[test]
fn a_small_real_spread_on_a_large_scale_is_not_rounding() {
    // SD 1e-9 on values of 1000: ε·1000·√5 = 5e-13, far below, so a real spread.
    let a: Vec<f64> = (0..5).map(|k| 1000.0 + k as f64 * 1e-9).collect();
    let b: Vec<f64> = (0..5).map(|k| 1000.0 + (k as f64 * 1.3) * 1e-9).collect();
    let t = ttest_rel(&a, &b).expect("a real (tiny) spread is tested");
    assert!(t.t().is_finite());
    assert!(ttest_ind(&a, &b, Variance::Welch).is_ok());
}

#[test]
fn exactly_constant_data_keep_the_zero_variance_reason() {
    let a = [3.0, 4.0, 5.0];
    let b = [1.0, 2.0, 3.0];
    let err = ttest_rel(&a, &b).unwrap_err();
    assert!(matches!(err, NotComputable::ZeroVariance { .. }), "{err}");
    let err = ttest_ind(&[1.0, 1.0], &[2.0, 2.0], Variance::Pooled).unwrap_err();
    assert!(
        matches!(
            err,
            NotComputable::ZeroVariance {
                what: Input::BothGroups
            }
        ),
        "{err}"
    );
}

#[test]
fn a_correlation_of_a_variable_constant_to_rounding_is_not_computed() {
    let x = [0.1 + 0.2, 0.3, 0.3, 0.1 + 0.2, 0.3, 0.3];
    let y = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let err = pearson(&x, &y).unwrap_err();
    assert!(
        matches!(
            err,
            NotComputable::ConstantToRounding { what: Input::X, .. }
        ),
        "{err}"
    );
}

const Q: usize = 101;

fn wave(k: usize, shift: f64) -> Vec<f64> {
    (0..Q)
        .map(|i| {
            let x = i as f64 / (Q - 1) as f64;
            20.0 * (std::f64::consts::PI * x).sin()
                + shift
                + (k as f64 + 1.0) * 0.9 * (2.0 * std::f64::consts::PI * x + k as f64).sin()
        })
        .collect()
}

fn record(spm: &Result<SpmT, NotComputable>, design: SpmDesign) -> SpmRecord {
    let inference = spm
        .as_ref()
        .map_err(Clone::clone)
        .and_then(|s| s.rft(Alpha::default(), Tails::Two));
    SpmRecord::of(
        design,
        Alpha::default(),
        Tails::Two,
        gaitstats::stats::spm::Method::Rft,
        &inference,
    )
}

#[test]
fn an_spm_on_two_pairs_carries_the_small_n_note() {
    let a = Curves::new((0..2).map(|k| wave(k, 8.0)).collect::<Vec<_>>(), Q).unwrap();
    let b = Curves::new((0..2).map(|k| wave(k + 3, 0.0)).collect::<Vec<_>>(), Q).unwrap();
    let rec = record(&SpmT::paired(&a, &b), SpmDesign::Paired);
    assert!(rec.t.is_some(), "{:?}", rec.reason);
    let note = rec.note.expect("small-n note");
    assert!(note.starts_with("n < 5: 2 pairs"), "{note}");
    // Permutation inference carries it too.
    let perm = SpmT::paired(&a, &b)
        .unwrap()
        .permutation(
            Alpha::new(0.25).unwrap(),
            Tails::Two,
            SpmPermutations::default(),
        )
        .unwrap();
    assert!(perm.note().unwrap().contains("2 pairs"));
}

#[test]
fn a_two_sample_spm_with_three_legs_in_a_group_carries_the_note_and_five_do_not() {
    let rows = |n: usize, shift: f64| {
        Curves::new((0..n).map(|k| wave(k, shift)).collect::<Vec<_>>(), Q).unwrap()
    };
    let small = record(
        &SpmT::two_sample(&rows(3, 4.0), &rows(6, 0.0), Variance::Pooled),
        SpmDesign::TwoSample,
    );
    assert_eq!(
        small
            .note
            .as_deref()
            .map(|n| n.starts_with("n < 5: 3 in group a")),
        Some(true)
    );
    let enough = record(
        &SpmT::two_sample(&rows(5, 4.0), &rows(5, 0.0), Variance::Pooled),
        SpmDesign::TwoSample,
    );
    assert_eq!(enough.note, None);
    // Absent from the JSON when there is nothing to say.
    let json = serde_json::to_value(&enough).unwrap();
    assert!(json.get("note").is_none() && json.get("fwhm_reason").is_none());
}

#[test]
fn exactly_constant_curves_give_a_null_fwhm_with_its_reason() {
    let flat = Curves::new(vec![vec![3.0; Q]; 4], Q).unwrap();
    let other = Curves::new((0..4).map(|k| wave(k, 0.0)).collect::<Vec<_>>(), Q).unwrap();
    let rec = record(
        &SpmT::two_sample(&flat, &other, Variance::Pooled),
        SpmDesign::TwoSample,
    );
    assert_eq!(rec.fwhm, None);
    let why = rec.fwhm_reason.clone().expect("a reason for the null FWHM");
    assert!(
        why.starts_with("no FWHM: the smoothness is estimated from the residual curves"),
        "{why}"
    );
    assert!(why.contains("sample 0"), "{why}");
    let json = serde_json::to_value(&rec).unwrap();
    assert!(json["fwhm"].is_null() && json["fwhm_reason"].is_string());
}

#[test]
fn permutation_counts_have_ranges() {
    for n in [u64::MAX, Permutation::MAX_PERMUTATIONS + 1] {
        let e = Permutation::new(n, 1).unwrap_err().to_string();
        assert!(e.contains("at most 10000000"), "{e}");
    }
    assert!(Permutation::new(Permutation::MAX_PERMUTATIONS, 1).is_ok());
    for n in [u64::MAX, SpmPermutations::MAX_ITERATIONS + 1] {
        let e = SpmPermutations::new(n, 1).unwrap_err().to_string();
        assert!(e.contains("at most 100000 "), "{e}");
    }
    assert!(SpmPermutations::new(SpmPermutations::MAX_ITERATIONS, 1).is_ok());
}

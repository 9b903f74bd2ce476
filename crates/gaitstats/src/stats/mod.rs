//! Statistics of the study, equal to scipy: descriptives, Spearman and Pearson
//! correlation, unpaired and paired t-tests, the Mann–Whitney U and Wilcoxon
//! signed-rank tests, adjusted p-values and the pointwise comparison of curves.
//!
//! | what | function / type | scipy / statsmodels equivalent |
//! |---|---|---|
//! | n, mean, SD, SEM | [`Descriptives::new`] | `numpy.mean`, `numpy.std(ddof=1)`, `scipy.stats.sem` |
//! | Spearman rho, p, 95 % CI | [`spearman()`] with [`PValue`] | `scipy.stats.spearmanr`; Fisher z as `pearsonr(...).confidence_interval()` on the ranks |
//! | Pearson r, p, 95 % CI | [`pearson()`] | `scipy.stats.pearsonr`, `.confidence_interval()` |
//! | Student / Welch t-test | [`ttest_ind`] with [`Variance`] | `scipy.stats.ttest_ind(equal_var=True/False)` |
//! | paired t-test | [`ttest_rel`] | `scipy.stats.ttest_rel`, `.confidence_interval()` |
//! | Mann–Whitney U | [`mann_whitney_u`] | `scipy.stats.mannwhitneyu` (defaults: continuity, `method='auto'`) |
//! | Wilcoxon signed-rank | [`wilcoxon()`] | `scipy.stats.wilcoxon(a, b)` (defaults: `'wilcox'` zeros, `method='auto'`) |
//! | any of the five tests by name | [`compare()`] with [`ComparisonTest`] → [`ComparisonRecord`] | the rows above |
//! | Holm / BH adjustment | [`adjust()`] with [`Adjust`] | `statsmodels multipletests('holm' / 'fdr_bh')` |
//! | curves over the cycle, uncorrected | [`pointwise()`] on [`Curves`] | `ttest_ind(axis=0)` per sample |
//! | curves over the cycle, SPM{t} | [`spm::SpmT`] (RFT, permutations) | `spm1d.stats.ttest2` etc., spm1d 0.4.55 |
//!
//! Agreement with scipy is validated to [`prec::REFERENCE_RELATIVE`] (p-values below
//! [`prec::P_SMALL`] to [`prec::P_ABSOLUTE`]); see `docs/statistics.md`,
//! `tests/reference/stats_reference.py` and, for the tests of the paired and
//! rank-based designs and Pearson, `tests/reference/design_tests_reference.py`.
//!
//! # Not computable
//! Every statistic returns `Result<_, `[`NotComputable`]`>`: too few observations, a
//! constant variable, a missing group, a NaN. Never NaN, never a panic. The
//! `*Record` types ([`DescriptivesRecord`], [`SpearmanRecord`], [`PearsonRecord`],
//! [`ComparisonRecord`] (every two-sample test), [`PairedTTestRecord`], [`MannWhitneyRecord`], [`WilcoxonRecord`],
//! [`SampleRecord`]) flatten a result into `Option<f64>` fields plus a `reason`
//! string, so a report serialises a non-computable statistic as JSON nulls with the
//! reason beside them. The records of tests and correlations also carry a `note`
//! when a group or the pairs number fewer than [`SMALL_N`] (`"n < 5: 4 pairs; ..."`).
//!
//! # Example
//! ```
//! use gaitstats::stats::{spearman, ttest_ind, PValue, SpearmanRecord, Variance};
//!
//! let plantarflexion = [8.0, 12.5, 6.0, 15.0, 10.0, 9.5];
//! let retraction = [2.0, 6.0, 1.0, 7.5, 4.0, 5.0];
//! let r = spearman(&plantarflexion, &retraction, PValue::TApprox).unwrap();
//! assert!(r.rho() > 0.9 && r.p() < 0.05);
//!
//! let hemi = [12.0, 14.0, 11.0, 15.0];
//! let di = [9.0, 10.0, 8.5];
//! let t = ttest_ind(&hemi, &di, Variance::Welch).unwrap();
//! assert!(t.mean_diff() > 0.0 && t.ci().low() < t.mean_diff());
//!
//! // Two pairs: rho is undefined; the record says why.
//! let rec = SpearmanRecord::compute(&[1.0, 2.0], &[2.0, 1.0], PValue::TApprox);
//! assert_eq!(rec.rho, None);
//! assert_eq!(rec.reason.as_deref(), Some("too few pairs: n = 2, at least 3 needed"));
//! let json = serde_json::to_string(&rec).unwrap();
//! assert!(json.contains(r#""rho":null"#));
//! ```

pub mod adjust;
pub mod cluster_bootstrap;
pub mod compare;
pub mod descriptives;
mod dist;
pub mod lmm;
pub mod mannwhitney;
mod outcome;
pub mod paired;
pub mod pearson;
pub mod pointwise;
pub mod prec;
mod ranks;
pub mod rmcorr;
pub mod spearman;
pub mod spm;
pub mod ttest;
pub mod wilcoxon;

pub use adjust::{adjust, adjust_available, Adjust, ParseAdjustError};
pub use compare::{compare, mixed_record, ComparisonRecord, ComparisonTest, ParseTestError};
pub use descriptives::{Descriptives, DescriptivesRecord, ROUNDING_EPSILON};
pub use mannwhitney::{mann_whitney_u, MannWhitney, MannWhitneyRecord};
pub use outcome::{
    small_sample_note, ConfidenceInterval, Input, NotComputable, NoteWording, StatsError, SMALL_N,
};
pub use paired::{ttest_rel, PairedTTest, PairedTTestRecord};
pub use pearson::{pearson, Pearson, PearsonRecord};
pub use pointwise::{pointwise, Alpha, Curves, Pointwise, SamplePoint, SampleRecord, Stretch};
pub use ranks::RankPMethod;
pub use spearman::{spearman, ExactP, PMethod, PValue, Permutation, Spearman, SpearmanRecord};
pub use ttest::{ttest_ind, TTest, Variance};
pub use wilcoxon::{wilcoxon, Wilcoxon, WilcoxonRecord};

/// Coverage of every confidence interval reported: 95 %.
pub const CONFIDENCE_LEVEL: f64 = 0.95;

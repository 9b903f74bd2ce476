//! Why a statistic could not be computed, and the errors of invalid options.

use std::fmt;

use serde::Serialize;

/// Which input a [`NotComputable`] reason is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Input {
    /// The single sample of [`Descriptives`](super::Descriptives).
    Values,
    /// The first variable of a correlation.
    X,
    /// The second variable of a correlation.
    Y,
    /// Both variables of a correlation.
    XAndY,
    /// The (x, y) pairs of a correlation.
    Pairs,
    /// The first group of a comparison (differences are a − b).
    GroupA,
    /// The second group of a comparison.
    GroupB,
    /// Both groups of a comparison.
    BothGroups,
    /// The first member of each pair of a paired test (differences are a − b).
    A,
    /// The second member of each pair of a paired test.
    B,
    /// The pairwise differences a − b of a paired test.
    Differences,
}

impl Input {
    /// Short name: `x`, `group a`, ...
    pub fn name(self) -> &'static str {
        match self {
            Input::Values => "values",
            Input::X => "x",
            Input::Y => "y",
            Input::XAndY => "x and y",
            Input::Pairs => "pairs",
            Input::GroupA => "group a",
            Input::GroupB => "group b",
            Input::BothGroups => "both groups",
            Input::A => "a",
            Input::B => "b",
            Input::Differences => "differences",
        }
    }

    /// The input as the subject of a sentence, with its verb: `the differences are`.
    fn subject(self) -> &'static str {
        match self {
            Input::Values => "the values are",
            Input::X => "x is",
            Input::Y => "y is",
            Input::XAndY => "x and y are",
            Input::Pairs => "the pairs are",
            Input::GroupA => "group a is",
            Input::GroupB => "group b is",
            Input::BothGroups => "both groups are",
            Input::A => "a is",
            Input::B => "b is",
            Input::Differences => "the differences are",
        }
    }

    /// What is counted, as a plural noun phrase: `pairs`, `observations in group a`.
    fn counted(self) -> &'static str {
        match self {
            Input::Values => "values",
            Input::X => "values in x",
            Input::Y => "values in y",
            Input::XAndY => "values in x and y",
            Input::Pairs => "pairs",
            Input::GroupA => "observations in group a",
            Input::GroupB => "observations in group b",
            Input::BothGroups => "observations in both groups",
            Input::A => "values in a",
            Input::B => "values in b",
            Input::Differences => "differences",
        }
    }
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a statistic cannot be computed on the data given.
///
/// Returned as the `Err` of every statistic in [`stats`](super); never NaN, never a
/// panic. `Display` gives the reason as a sentence fragment for reports
/// (`too few pairs: n = 2, at least 3 needed`); the `*Record` types carry it as
/// their `reason` string.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum NotComputable {
    /// Fewer observations than the statistic needs.
    #[error("too few {}: n = {n}, at least {min} needed", what.counted())]
    TooFew {
        /// The input that is too small.
        what: Input,
        /// Observations present.
        n: usize,
        /// Observations needed.
        min: usize,
    },
    /// All values equal, so the statistic is undefined (a constant variable has no
    /// ranks to correlate; two constant groups have no standard error).
    #[error("zero variance in {what}: all values are equal")]
    ZeroVariance {
        /// The constant input.
        what: Input,
    },
    /// The values are not exactly equal but their spread is no more than the float
    /// rounding of values of their size (see
    /// [`Descriptives::constant_to_rounding`](super::Descriptives::constant_to_rounding)):
    /// a test on them would divide by rounding noise (t ≈ 1e16). Typical of a
    /// condition entered as the other minus a constant, or of decimal values that are
    /// equal but were computed along different paths.
    #[error("zero variance in {what}: {} constant to rounding (SD {sd:.1e}, within the float rounding of values up to {scale:.4}: at most ε·max|value|·√n = {limit:.1e})", what.subject())]
    ConstantToRounding {
        /// The input whose spread is rounding.
        what: Input,
        /// Its SD (n − 1), unit of the data.
        sd: f64,
        /// The largest magnitude among the values the input comes from.
        scale: f64,
        /// The limit the SD is below: `f64::EPSILON · scale · √n`.
        limit: f64,
    },
    /// Every curve of an input has the same value at one sample of the cycle, so its
    /// SPM{t} is undefined there (spm1d refuses such data too).
    #[error("zero variance in {what} at sample {sample}: every curve has the same value there")]
    ZeroVarianceAt {
        /// The constant input.
        what: Input,
        /// Zero-based sample index (sample i of 101 lies at i % of the cycle).
        sample: usize,
    },
    /// Two inputs that must match in size do not (paired curves, a regressor per
    /// curve, a reference curve per sample).
    #[error("{what}: {a} against {b}")]
    SizeMismatch {
        /// What is compared, e.g. `curves per group (paired)`.
        what: &'static str,
        /// Size of the first input.
        a: usize,
        /// Size of the second input.
        b: usize,
    },
    /// Too few distinct permutations for the significance level: α must be at least
    /// 1/N.
    #[error("only {permutations} permutations: alpha = {alpha} needs at least {}", (1.0 / alpha).ceil())]
    TooFewPermutations {
        /// Permutations available.
        permutations: u64,
        /// The level asked for.
        alpha: f64,
    },
    /// The two variables of a correlation have different lengths.
    #[error("x has {x} values but y has {y}")]
    LengthMismatch {
        /// Length of x.
        x: usize,
        /// Length of y.
        y: usize,
    },
    /// The two members of a paired test have different lengths.
    #[error("a has {a} values but b has {b}: a paired test needs one b per a")]
    PairLengthMismatch {
        /// Length of a.
        a: usize,
        /// Length of b.
        b: usize,
    },
    /// Every pair of a signed-rank test has a = b: no difference has a sign.
    #[error("all {n} differences are zero: no signed ranks")]
    AllDifferencesZero {
        /// Number of pairs.
        n: usize,
    },
    /// A NaN or infinite value in the input.
    #[error("non-finite value {value} at position {index} of {what}")]
    NonFinite {
        /// The input holding it.
        what: Input,
        /// Zero-based position.
        index: usize,
        /// The value (NaN or ±inf; serialised as null in JSON).
        value: f64,
    },
    /// A group named in the analysis has no observations at all.
    #[error("group `{group}` has no observations")]
    MissingGroup {
        /// The group's name.
        group: String,
    },
    /// The values are so large that a statistic of them (a variance, a standard error)
    /// exceeds the range of a 64-bit float; the data are in the wrong unit.
    #[error("values of {what} up to {largest:e} are too large: the {statistic} exceeds the range of a 64-bit float (check the unit)")]
    Overflow {
        /// The input holding them.
        what: Input,
        /// The statistic that overflows, e.g. `variance`.
        statistic: &'static str,
        /// The largest magnitude in the input.
        largest: f64,
    },
    /// The computation was stopped on request ([`gait_core::cancel`]: Ctrl-C in
    /// Python); never in the CLI.
    #[error("stopped on request")]
    Cancelled,
    /// A design whose columns are linearly dependent (a covariate that is a
    /// combination of the others, or confounded with the factor tested).
    #[error("rank-deficient design: {detail}")]
    Collinear {
        /// Which columns, in words.
        detail: String,
    },
    /// A numerical routine failed on valid input (defensive; not expected).
    #[error("numerical failure: {detail}")]
    Numerical {
        /// What failed.
        detail: &'static str,
    },
}

/// Invalid options or malformed input to a statistics routine (programming or
/// input errors, as opposed to data on which a statistic is simply undefined).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StatsError {
    /// An option outside its valid range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A curve with the wrong number of samples.
    #[error("curve {row} has {len} samples, expected {expected}")]
    RaggedCurves {
        /// Zero-based curve (leg) index.
        row: usize,
        /// Its number of samples.
        len: usize,
        /// The number expected.
        expected: usize,
    },
    /// A NaN or infinite value in a curve.
    #[error("curve {row}, sample {sample}: non-finite value {value}")]
    NonFiniteCurve {
        /// Zero-based curve (leg) index.
        row: usize,
        /// Zero-based sample index.
        sample: usize,
        /// The value.
        value: f64,
    },
    /// Two groups of curves sampled on different grids.
    #[error("group a has {a} samples per curve but group b has {b}")]
    SampleCountMismatch {
        /// Samples per curve in group a.
        a: usize,
        /// Samples per curve in group b.
        b: usize,
    },
}

/// Below this many observations in a group (or pairs) a result carries a note:
/// a test on 4 legs per group has little power and a p-value resting on so few
/// observations is fragile. (With 4 pairs the exact signed-rank test cannot reach
/// p < 0.125.)
pub const SMALL_N: usize = 5;

/// How a small-sample note words the counts (both wordings come from
/// [`small_sample_note`], so the threshold and the rule are one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum NoteWording<'a> {
    /// Only the small counts, e.g. `n < 5: 4 pairs` or `n < 5: 3 in group a, 2 in
    /// group b`, followed by `; ` and the extra text if given (what the small n
    /// implies for the test, e.g. the smallest p it can reach): the statistics'
    /// records.
    Counts(Option<&'a str>),
    /// Every count by its short name, e.g. `n < 5 in a group (n_a = 3, n_b = 7); read
    /// with caution`: the unpaired comparison rows of the analysis report, whose
    /// output contract has given both group sizes beside the caution from the start
    /// (its tables and JSON are compared byte for byte with saved outputs).
    GroupSizes,
}

/// The `note` of a result whose counts include one below [`SMALL_N`]: `None` when
/// every count is at least [`SMALL_N`], else the note in `wording`.
pub fn small_sample_note(counts: &[(Input, usize)], wording: NoteWording<'_>) -> Option<String> {
    if counts.iter().all(|(_, n)| *n >= SMALL_N) {
        return None;
    }
    match wording {
        NoteWording::Counts(extra) => {
            let small: Vec<String> = counts
                .iter()
                .filter(|(_, n)| *n < SMALL_N)
                .map(|(what, n)| match what {
                    Input::Pairs => format!("{n} pair{}", if *n == 1 { "" } else { "s" }),
                    Input::Values => format!("{n} value{}", if *n == 1 { "" } else { "s" }),
                    other => format!("{n} in {}", other.name()),
                })
                .collect();
            let mut note = format!("n < {SMALL_N}: {}", small.join(", "));
            if let Some(extra) = extra {
                note.push_str("; ");
                note.push_str(extra);
            }
            Some(note)
        }
        NoteWording::GroupSizes => {
            let sizes: Vec<String> = counts
                .iter()
                .map(|(what, n)| match what {
                    Input::GroupA => format!("n_a = {n}"),
                    Input::GroupB => format!("n_b = {n}"),
                    other => format!("{} = {n}", other.name()),
                })
                .collect();
            Some(format!(
                "n < {SMALL_N} in a group ({}); read with caution",
                sizes.join(", ")
            ))
        }
    }
}

/// `v` to 3 significant digits for a sentence: 0.125, 0.0159, 1.
pub(crate) fn three_digits(v: f64) -> String {
    format!("{v:.2e}")
        .parse::<f64>()
        .map_or_else(|_| v.to_string(), |r| r.to_string())
}

/// The first non-finite value of `values`, as a [`NotComputable::NonFinite`].
pub(crate) fn check_finite(values: &[f64], what: Input) -> Result<(), NotComputable> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(NotComputable::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// A two-sided confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConfidenceInterval {
    low: f64,
    high: f64,
    level: f64,
}

impl ConfidenceInterval {
    pub(crate) fn new(low: f64, high: f64, level: f64) -> Self {
        Self { low, high, level }
    }
    /// Lower bound (same unit as the estimate).
    pub fn low(&self) -> f64 {
        self.low
    }
    /// Upper bound (same unit as the estimate).
    pub fn high(&self) -> f64 {
        self.high
    }
    /// Coverage, e.g. 0.95.
    pub fn level(&self) -> f64 {
        self.level
    }
}

//! Descriptive statistics of one sample: n, mean, SD (n − 1), SEM.
//!
//! ```
//! use gaitstats::stats::Descriptives;
//!
//! let d = Descriptives::new(&[10.0, 12.0, 14.0]).unwrap();
//! assert_eq!(d.n(), 3);
//! assert_eq!(d.mean(), 12.0);
//! assert_eq!(d.sd().unwrap(), 2.0); // sqrt(((−2)² + 0² + 2²) / (3 − 1))
//! assert!((d.sem().unwrap() - 2.0 / 3f64.sqrt()).abs() < 1e-15);
//! // One value has a mean but no SD:
//! assert!(Descriptives::new(&[5.0]).unwrap().sd().is_err());
//! ```

use serde::Serialize;

use super::outcome::{check_finite, Input, NotComputable};

/// n, mean and sample variance of one sample (at least one finite value).
///
/// The variance is the two-pass `Σ(x − mean)² / (n − 1)` (numpy `var(ddof=1)`),
/// exactly 0 when all values are equal. SD and SEM need n ≥ 2.
#[derive(Debug, Clone, PartialEq)]
pub struct Descriptives {
    n: usize,
    mean: f64,
    /// Sample variance, `None` for n = 1 (+inf when it exceeds the f64 range).
    variance: Option<f64>,
    /// Sample SD, `None` for n = 1.
    sd: Option<f64>,
    /// Largest magnitude among the values.
    largest: f64,
    constant: bool,
}

impl Descriptives {
    /// Describe `values` (any unit; results in the same unit).
    ///
    /// Not computable for an empty sample or a NaN / infinite value.
    pub fn new(values: &[f64]) -> Result<Self, NotComputable> {
        Self::of(values, Input::Values)
    }

    /// As [`new`](Self::new), naming `what` in the reasons.
    pub(crate) fn of(values: &[f64], what: Input) -> Result<Self, NotComputable> {
        check_finite(values, what)?;
        let n = values.len();
        if n == 0 {
            return Err(NotComputable::TooFew { what, n, min: 1 });
        }
        let first = values[0];
        let constant = values.iter().all(|&v| v == first);
        let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // Below 2^500 (3e150) neither the sum nor a square can overflow; above it the
        // values are scaled by a power of two (exact) before summing and squaring.
        let scale = if largest > SCALE_ABOVE {
            2f64.powi(largest.log2().ceil() as i32)
        } else {
            1.0
        };
        let mean = if constant {
            first
        } else if scale == 1.0 {
            values.iter().sum::<f64>() / n as f64
        } else {
            values.iter().map(|v| v / scale).sum::<f64>() / n as f64 * scale
        };
        let (variance, sd) = if n < 2 {
            (None, None)
        } else if constant {
            (Some(0.0), Some(0.0))
        } else if scale == 1.0 {
            let ss: f64 = values.iter().map(|&v| (v - mean) * (v - mean)).sum();
            let var = ss / (n - 1) as f64;
            (Some(var), Some(var.sqrt()))
        } else {
            let m = mean / scale;
            let ss: f64 = values
                .iter()
                .map(|&v| (v / scale - m) * (v / scale - m))
                .sum();
            let var = ss / (n - 1) as f64;
            (Some(var * scale * scale), Some(var.sqrt() * scale))
        };
        Ok(Self {
            n,
            mean,
            variance,
            sd,
            largest,
            constant,
        })
    }

    /// Number of values.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Arithmetic mean.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Sample variance `Σ(x − mean)² / (n − 1)` (unit²); needs n ≥ 2, and values
    /// whose variance fits a 64-bit float.
    pub fn variance(&self) -> Result<f64, NotComputable> {
        match self.variance {
            None => Err(self.too_few()),
            Some(v) if !v.is_finite() => Err(self.overflow("variance")),
            Some(v) => Ok(v),
        }
    }

    /// Sample standard deviation (n − 1 denominator); needs n ≥ 2. Computed with the
    /// values scaled first, so it is finite whenever the values are.
    pub fn sd(&self) -> Result<f64, NotComputable> {
        match self.sd {
            None => Err(self.too_few()),
            Some(v) if !v.is_finite() => Err(self.overflow("standard deviation")),
            Some(v) => Ok(v),
        }
    }

    fn too_few(&self) -> NotComputable {
        NotComputable::TooFew {
            what: Input::Values,
            n: self.n,
            min: 2,
        }
    }

    /// The reason a statistic of these values overflows.
    pub(crate) fn overflow(&self, statistic: &'static str) -> NotComputable {
        NotComputable::Overflow {
            what: Input::Values,
            statistic,
            largest: self.largest,
        }
    }

    /// Standard error of the mean, SD / √n; needs n ≥ 2.
    pub fn sem(&self) -> Result<f64, NotComputable> {
        self.sd().map(|sd| sd / (self.n as f64).sqrt())
    }

    /// Largest magnitude among the values.
    pub(crate) fn largest(&self) -> f64 {
        self.largest
    }

    /// Whether the spread is no more than float rounding: all values equal, or the
    /// SD at most `f64::EPSILON · scale · √n` (a variance below (ε · scale)² · n),
    /// where `scale` is the largest magnitude of the values the sample comes from
    /// (the values themselves, or for differences a − b the largest |a| and |b|).
    ///
    /// Each value read from a decimal or computed from one carries a rounding error
    /// of about ε times its size; n such errors have an SD of at most ε · scale, and
    /// the factor √n leaves room for errors that accumulate in sums (window means).
    /// A spread this small is no signal: a t-test on it divides by rounding noise.
    /// Returns the reason when so, `None` otherwise.
    pub fn constant_to_rounding(&self, scale: f64, what: Input) -> Option<NotComputable> {
        if self.n < 2 {
            return None;
        }
        if self.constant {
            return Some(NotComputable::ZeroVariance { what });
        }
        let sd = self.sd?;
        let limit = ROUNDING_EPSILON * scale.max(self.largest) * (self.n as f64).sqrt();
        (sd <= limit).then_some(NotComputable::ConstantToRounding {
            what,
            sd,
            scale: scale.max(self.largest),
            limit,
        })
    }
}

/// The relative rounding of one value: the spread of n values of magnitude up to
/// M counts as zero below `ROUNDING_EPSILON · M · √n`
/// ([`Descriptives::constant_to_rounding`]).
pub const ROUNDING_EPSILON: f64 = f64::EPSILON;

/// Magnitude above which [`Descriptives`] scales the values before summing and
/// squaring (2^500 ≈ 3.3e150: below it no square or sum of squares can overflow).
const SCALE_ABOVE: f64 = 3.273_390_607_896_142e150;

/// [`Descriptives`] flattened for a report row: every statistic is a number or
/// null, and `reason` says why when one is null.
///
/// JSON: `{"n": 3, "mean": 12.0, "sd": 2.0, "sem": 1.1547005383792517, "reason": null}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DescriptivesRecord {
    /// Number of values (also when nothing else is computable).
    pub n: usize,
    /// Mean, null for an empty or non-finite sample.
    pub mean: Option<f64>,
    /// SD (n − 1), null for n < 2.
    pub sd: Option<f64>,
    /// SEM = SD / √n, null for n < 2.
    pub sem: Option<f64>,
    /// Why a statistic is null (`None` when all are present).
    pub reason: Option<String>,
}

impl DescriptivesRecord {
    /// Describe `values` into a record.
    pub fn compute(values: &[f64]) -> Self {
        Self::from_result(values.len(), &Descriptives::new(values))
    }

    /// Record of an already computed result; `n` is the sample size used.
    pub fn from_result(n: usize, result: &Result<Descriptives, NotComputable>) -> Self {
        match result {
            Ok(d) => Self {
                n: d.n(),
                mean: Some(d.mean()),
                sd: d.sd().ok(),
                sem: d.sem().ok(),
                reason: d.sd().err().map(|e| e.to_string()),
            },
            Err(e) => Self {
                n,
                mean: None,
                sd: None,
                sem: None,
                reason: Some(e.to_string()),
            },
        }
    }
}

#[cfg(test)]
mod overflow_tests {
    use super::*;

    /// Expected values in closed form: with x = (4, −2, 1)·1e300 the mean is 1e300 and
    /// Σ(x − mean)² = (9 + 9 + 0)·1e600, so SD = √(18/2)·1e300 = 3e300; the variance
    /// (9e600) exceeds f64 and is not computable, with its reason. Tolerance 1e-12
    /// relative (three additions and one square root).
    #[test]
    fn huge_values_are_scaled_before_squaring() {
        let d = Descriptives::new(&[4e300, -2e300, 1e300]).unwrap();
        assert!((d.mean() - 1e300).abs() <= 1e-12 * 1e300);
        assert!((d.sd().unwrap() - 3e300).abs() <= 1e-12 * 3e300);
        let err = d.variance().unwrap_err();
        assert!(matches!(err, NotComputable::Overflow { .. }), "{err}");
        assert!(err.to_string().contains("variance exceeds"), "{err}");
        let rec = DescriptivesRecord::compute(&[4e300, -2e300, 1e300]);
        assert_eq!(rec.sd, Some(d.sd().unwrap()));
        // Ordinary values take the unscaled path, to the bit.
        let small = Descriptives::new(&[1.0, 2.0, 4.0]).unwrap();
        assert!((small.variance().unwrap() - 7.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn a_t_test_on_huge_values_is_a_null_with_its_reason() {
        use crate::stats::ttest::TTest;
        use crate::stats::Variance;
        let a = Descriptives::new(&[4e300, -2e300, 1e300]).unwrap();
        let b = Descriptives::new(&[1.0, 2.0, 3.0]).unwrap();
        let err = TTest::from_descriptives(&a, &b, Variance::Pooled).unwrap_err();
        assert!(
            matches!(
                err,
                NotComputable::Overflow {
                    what: Input::GroupA,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("group a"), "{err}");
    }
}

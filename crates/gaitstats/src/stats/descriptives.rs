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
    /// Sample variance, `None` for n = 1.
    variance: Option<f64>,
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
        let mean = if constant {
            first
        } else {
            values.iter().sum::<f64>() / n as f64
        };
        let variance = if n < 2 {
            None
        } else if constant {
            Some(0.0)
        } else {
            let ss: f64 = values.iter().map(|&v| (v - mean) * (v - mean)).sum();
            Some(ss / (n - 1) as f64)
        };
        Ok(Self {
            n,
            mean,
            variance,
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

    /// Sample variance `Σ(x − mean)² / (n − 1)` (unit²); needs n ≥ 2.
    pub fn variance(&self) -> Result<f64, NotComputable> {
        self.variance.ok_or(NotComputable::TooFew {
            what: Input::Values,
            n: self.n,
            min: 2,
        })
    }

    /// Sample standard deviation (n − 1 denominator); needs n ≥ 2.
    pub fn sd(&self) -> Result<f64, NotComputable> {
        self.variance().map(f64::sqrt)
    }

    /// Standard error of the mean, SD / √n; needs n ≥ 2.
    pub fn sem(&self) -> Result<f64, NotComputable> {
        self.sd().map(|sd| sd / (self.n as f64).sqrt())
    }

    /// All values equal (variance exactly 0).
    pub(crate) fn is_constant(&self) -> bool {
        self.constant
    }
}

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

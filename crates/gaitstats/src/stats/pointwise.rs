//! Pointwise comparison of two groups of curves over the gait cycle (the paper's
//! Fig. 3): each group's mean ± SEM at every sample, an unpaired t-test at every
//! sample, and the stretches of the cycle where p < α.
//!
//! Curves are sampled on a uniform grid from 0 to 100 % of the gait cycle (101
//! samples is usual): sample i of s lies at `100·i/(s − 1)` % of the cycle. The
//! t-tests are not adjusted for multiplicity (as in the paper); a stretch is a run of
//! consecutive samples with a computable test and p < α, reported with both ends
//! included. A sample where the test is not computable (e.g. every leg has the same
//! value there) is never significant and ends a stretch.
//!
//! ```
//! use gaitstats::stats::{pointwise, Alpha, Curves, Variance};
//!
//! // Two groups of three legs, 5 samples (0, 25, 50, 75, 100 % of the cycle).
//! let a = Curves::new(vec![
//!     vec![0.0, 10.0, 20.0, 1.0, 0.0],
//!     vec![0.0, 11.0, 21.0, 2.0, 0.0],
//!     vec![0.0, 12.0, 22.0, 0.0, 0.0],
//! ], 5).unwrap();
//! let b = Curves::new(vec![
//!     vec![0.0, 1.0, 2.0, 1.5, 0.0],
//!     vec![0.0, 2.0, 1.0, 0.5, 0.0],
//!     vec![0.0, 0.0, 3.0, 1.0, 0.0],
//! ], 5).unwrap();
//! let pw = pointwise(&a, &b, Variance::Pooled, Alpha::default()).unwrap();
//! assert_eq!(pw.stretches().len(), 1);
//! assert_eq!(pw.stretches()[0].start_pct(), 25.0);
//! assert_eq!(pw.stretches()[0].end_pct(), 50.0);
//! assert!(pw.samples()[0].test().is_err()); // all legs 0 at 0 %: zero variance
//! ```

use serde::Serialize;

use super::descriptives::Descriptives;
use super::outcome::{Input, NotComputable, StatsError};
use super::ttest::{TTest, Variance};

/// Significance level α for the pointwise tests, 0 < α < 1 (default 0.05).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Alpha(f64);

impl Alpha {
    /// Validate 0 < `alpha` < 1.
    pub fn new(alpha: f64) -> Result<Self, StatsError> {
        if alpha > 0.0 && alpha < 1.0 {
            Ok(Self(alpha))
        } else {
            Err(StatsError::InvalidOption {
                name: "alpha",
                value: alpha,
                reason: "must lie strictly between 0 and 1",
            })
        }
    }
    /// The level.
    pub fn value(self) -> f64 {
        self.0
    }
}

impl Default for Alpha {
    /// 0.05, the paper's level.
    fn default() -> Self {
        Self(0.05)
    }
}

/// One group's curves: legs × samples, finite, on a common 0–100 % grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    samples: usize,
    /// Row-major, `legs × samples`.
    data: Vec<f64>,
}

impl Curves {
    /// One row per leg, each with `samples` values (≥ 2) from 0 to 100 % of the
    /// cycle: `Vec<Vec<f64>>`, `Vec<[f64; 101]>`, an iterator of `&[f64; 101]`, ...
    /// No rows is allowed (an empty group: its statistics are not computable).
    pub fn new<R: AsRef<[f64]>>(
        rows: impl IntoIterator<Item = R>,
        samples: usize,
    ) -> Result<Self, StatsError> {
        if samples < 2 {
            return Err(StatsError::InvalidOption {
                name: "samples per curve",
                value: samples as f64,
                reason: "at least 2 (0 and 100 % of the cycle)",
            });
        }
        let mut data = Vec::new();
        for (row, curve) in rows.into_iter().enumerate() {
            let curve = curve.as_ref();
            if curve.len() != samples {
                return Err(StatsError::RaggedCurves {
                    row,
                    len: curve.len(),
                    expected: samples,
                });
            }
            if let Some(sample) = curve.iter().position(|v| !v.is_finite()) {
                return Err(StatsError::NonFiniteCurve {
                    row,
                    sample,
                    value: curve[sample],
                });
            }
            data.extend_from_slice(curve);
        }
        Ok(Self { samples, data })
    }

    /// Number of curves (legs).
    pub fn legs(&self) -> usize {
        self.data.len() / self.samples
    }

    /// Samples per curve.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Row-major `legs × samples` values.
    pub(crate) fn data(&self) -> &[f64] {
        &self.data
    }

    /// The values of all legs at sample `i`.
    fn column(&self, i: usize) -> Vec<f64> {
        self.data
            .iter()
            .skip(i)
            .step_by(self.samples)
            .copied()
            .collect()
    }
}

/// Both groups and the test at one sample of the cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplePoint {
    index: usize,
    pct: f64,
    a: Result<Descriptives, NotComputable>,
    b: Result<Descriptives, NotComputable>,
    test: Result<TTest, NotComputable>,
    significant: bool,
}

impl SamplePoint {
    /// Zero-based sample index.
    pub fn index(&self) -> usize {
        self.index
    }
    /// Position in the gait cycle (% of cycle).
    pub fn pct(&self) -> f64 {
        self.pct
    }
    /// Group a at this sample (mean, SEM).
    pub fn a(&self) -> Result<&Descriptives, &NotComputable> {
        self.a.as_ref()
    }
    /// Group b at this sample.
    pub fn b(&self) -> Result<&Descriptives, &NotComputable> {
        self.b.as_ref()
    }
    /// The t-test at this sample.
    pub fn test(&self) -> Result<&TTest, &NotComputable> {
        self.test.as_ref()
    }
    /// Computable and p < α.
    pub fn significant(&self) -> bool {
        self.significant
    }

    /// Flattened for output.
    pub fn record(&self) -> SampleRecord {
        let a = self.a.as_ref().ok();
        let b = self.b.as_ref().ok();
        let t = self.test.as_ref().ok();
        SampleRecord {
            pct: self.pct,
            n_a: a.map_or(0, Descriptives::n),
            mean_a: a.map(Descriptives::mean),
            sem_a: a.and_then(|d| d.sem().ok()),
            n_b: b.map_or(0, Descriptives::n),
            mean_b: b.map(Descriptives::mean),
            sem_b: b.and_then(|d| d.sem().ok()),
            t: t.map(TTest::t),
            df: t.map(TTest::df),
            p: t.map(TTest::p),
            significant: self.significant,
            reason: self.test.as_ref().err().map(|e| e.to_string()),
        }
    }
}

/// One sample of a [`Pointwise`] comparison, flattened for a report (nulls + reason).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleRecord {
    /// Position in the gait cycle (% of cycle).
    pub pct: f64,
    /// Legs in group a.
    pub n_a: usize,
    /// Mean of group a (unit of the variable).
    pub mean_a: Option<f64>,
    /// SEM of group a.
    pub sem_a: Option<f64>,
    /// Legs in group b.
    pub n_b: usize,
    /// Mean of group b.
    pub mean_b: Option<f64>,
    /// SEM of group b.
    pub sem_b: Option<f64>,
    /// t statistic (a − b).
    pub t: Option<f64>,
    /// Degrees of freedom.
    pub df: Option<f64>,
    /// Two-sided p-value (unadjusted).
    pub p: Option<f64>,
    /// p < α.
    pub significant: bool,
    /// Why the test is null here.
    pub reason: Option<String>,
}

/// A run of consecutive significant samples, both ends included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stretch {
    start_index: usize,
    end_index: usize,
    start_pct: f64,
    end_pct: f64,
}

impl Stretch {
    /// First significant sample (index).
    pub fn start_index(&self) -> usize {
        self.start_index
    }
    /// Last significant sample (index, included).
    pub fn end_index(&self) -> usize {
        self.end_index
    }
    /// Start, % of cycle.
    pub fn start_pct(&self) -> f64 {
        self.start_pct
    }
    /// End (included), % of cycle.
    pub fn end_pct(&self) -> f64 {
        self.end_pct
    }
    /// Number of samples in the stretch.
    pub fn samples(&self) -> usize {
        self.end_index - self.start_index + 1
    }
}

/// The pointwise comparison of group a against group b.
#[derive(Debug, Clone, PartialEq)]
pub struct Pointwise {
    variance: Variance,
    alpha: Alpha,
    samples: Vec<SamplePoint>,
    stretches: Vec<Stretch>,
}

impl Pointwise {
    /// Student or Welch.
    pub fn variance(&self) -> Variance {
        self.variance
    }
    /// The significance level used.
    pub fn alpha(&self) -> Alpha {
        self.alpha
    }
    /// Every sample, in cycle order.
    pub fn samples(&self) -> &[SamplePoint] {
        &self.samples
    }
    /// Stretches where p < α, in cycle order.
    pub fn stretches(&self) -> &[Stretch] {
        &self.stretches
    }
    /// Every sample flattened for output.
    pub fn records(&self) -> Vec<SampleRecord> {
        self.samples.iter().map(SamplePoint::record).collect()
    }
}

impl Serialize for Pointwise {
    /// `{"test": "student", "alpha": 0.05, "samples": [SampleRecord…], "stretches": [Stretch…]}`
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("Pointwise", 4)?;
        s.serialize_field("test", &self.variance)?;
        s.serialize_field("alpha", &self.alpha)?;
        s.serialize_field("samples", &self.records())?;
        s.serialize_field("stretches", &self.stretches)?;
        s.end()
    }
}

/// Compare the curves of group a with those of group b at every sample.
///
/// Errors only when the groups are sampled on different grids; an empty or
/// one-leg group gives samples whose statistics are not computable (with reasons).
pub fn pointwise(
    a: &Curves,
    b: &Curves,
    variance: Variance,
    alpha: Alpha,
) -> Result<Pointwise, StatsError> {
    if a.samples() != b.samples() {
        return Err(StatsError::SampleCountMismatch {
            a: a.samples(),
            b: b.samples(),
        });
    }
    let s = a.samples();
    let samples: Vec<SamplePoint> = (0..s)
        .map(|i| {
            let da = Descriptives::of(&a.column(i), Input::GroupA);
            let db = Descriptives::of(&b.column(i), Input::GroupB);
            let test = match (&da, &db) {
                (Ok(x), Ok(y)) => TTest::from_descriptives(x, y, variance),
                (Err(e), _) | (_, Err(e)) => Err(e.clone()),
            };
            let significant = matches!(&test, Ok(t) if t.p() < alpha.value());
            SamplePoint {
                index: i,
                pct: 100.0 * i as f64 / (s - 1) as f64,
                a: da,
                b: db,
                test,
                significant,
            }
        })
        .collect();
    let mut stretches = Vec::new();
    let mut start: Option<usize> = None;
    for i in 0..=s {
        let sig = i < s && samples[i].significant;
        match (sig, start) {
            (true, None) => start = Some(i),
            (false, Some(first)) => {
                stretches.push(Stretch {
                    start_index: first,
                    end_index: i - 1,
                    start_pct: samples[first].pct,
                    end_pct: samples[i - 1].pct,
                });
                start = None;
            }
            _ => {}
        }
    }
    Ok(Pointwise {
        variance,
        alpha,
        samples,
        stretches,
    })
}

//! Simultaneous confidence bands over the gait cycle, equal to spm1d 0.4.55's
//! `spm1d.stats.ci_onesample`, `ci_pairedsample` and `ci_twosample`.
//!
//! The band is the mean (or mean difference) ± `h*` at every sample, with
//! `h* = t* · s / √n` (one-sample, paired: `s` the SD of the curves or of the
//! pairs' differences) or `h* = t* · s · √(1/n_a + 1/n_b)` (two-sample, `s` the
//! pooled SD), where t* is the two-tailed random-field threshold of the matching
//! SPM{t} at level α (`ttest`, `ttest_paired` as `ttest(a − b)`, `ttest2` with
//! equal variances). So the whole band covers the true mean curve with probability
//! 1 − α (not each sample separately): where the band leaves the reference (the
//! criterion), the SPM{t} has a cluster.
//!
//! Datum and criterion, as spm1d names them:
//! - [`CiDatum::Difference`] (default): the band around the mean difference a − b,
//!   criterion 0 (or the one-sample reference curve).
//! - [`CiDatum::MeanA`]: the band `m_a ± h*` around group a's mean, criterion
//!   group b's mean curve (`mu="meanB"`).
//! - [`CiDatum::TailB`]: half-width bands `m_a ± h*/2` and `m_b ± h*/2`; the null
//!   hypothesis is rejected where they do not overlap (`mu="tailB"`).

use serde::Serialize;

use super::super::outcome::NotComputable;
use super::super::pointwise::{Alpha, Curves};
use super::super::ttest::Variance;
use super::{SpmT, Tails};

/// Where the band is drawn and what it is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CiDatum {
    /// The mean difference a − b ± h*, against 0.
    #[default]
    Difference,
    /// Group a's mean ± h*, against group b's mean.
    MeanA,
    /// a's mean ± h*/2 and b's mean ± h*/2, rejected where they do not overlap.
    TailB,
}

/// The kind of band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CiKind {
    /// `ci_onesample`.
    OneSample,
    /// `ci_pairedsample`.
    PairedSample,
    /// `ci_twosample`.
    TwoSample,
}

/// A band: lower and upper curves around a centre curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Band {
    /// Centre curve (the mean, or the mean difference).
    pub centre: Vec<f64>,
    /// Lower limit at every sample.
    pub lower: Vec<f64>,
    /// Upper limit at every sample.
    pub upper: Vec<f64>,
}

impl Band {
    fn around(centre: Vec<f64>, half: &[f64]) -> Self {
        Self {
            lower: centre.iter().zip(half).map(|(c, h)| c - h).collect(),
            upper: centre.iter().zip(half).map(|(c, h)| c + h).collect(),
            centre,
        }
    }
}

/// A simultaneous confidence band over the cycle, with the SPM{t} behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpmCi {
    /// One-sample, paired or two-sample.
    pub kind: CiKind,
    /// Datum and criterion.
    pub datum: CiDatum,
    /// Significance level (the band is 100(1 − α) %).
    pub alpha: f64,
    /// spm1d's `(1, error df)` of the SPM{t}.
    pub df: [f64; 2],
    /// Smoothness of the SPM{t}'s residuals, samples.
    pub fwhm: f64,
    /// Resel counts.
    pub resels: [f64; 2],
    /// Two-tailed RFT threshold t*.
    pub threshold: f64,
    /// Half-width h* at every sample (the full width of the [`CiDatum::MeanA`] band;
    /// each [`CiDatum::TailB`] band is h*/2 wide on each side).
    pub hstar: Vec<f64>,
    /// The band of the datum: the difference, or group a's mean.
    pub ci: Band,
    /// Group b's band ([`CiDatum::TailB`] only).
    pub ci_b: Option<Band>,
    /// The criterion curve: the reference (0 or the one-sample reference curve) or
    /// group b's mean; `None` for a one-sample band without a reference.
    pub criterion: Option<Vec<f64>>,
    /// Whether the SPM{t} rejects the null hypothesis (a cluster above t*), as
    /// spm1d's `h0reject`; `None` without a criterion.
    pub h0reject: Option<bool>,
}

fn mean(c: &Curves) -> Vec<f64> {
    mean_rows(c.data(), c.samples())
}

/// Column means of row-major rows of `q`.
fn mean_rows(y: &[f64], q: usize) -> Vec<f64> {
    let mut m = vec![0.0; q];
    for r in y.chunks_exact(q) {
        m.iter_mut().zip(r).for_each(|(a, v)| *a += v);
    }
    let n = (y.len() / q) as f64;
    m.iter_mut().for_each(|a| *a /= n);
    m
}

fn ss(c: &Curves, m: &[f64]) -> Vec<f64> {
    ss_rows(c.data(), c.samples(), m)
}

/// Σ (y − ȳ)² per sample.
fn ss_rows(y: &[f64], q: usize, m: &[f64]) -> Vec<f64> {
    let mut s = vec![0.0; q];
    for r in y.chunks_exact(q) {
        for i in 0..q {
            let e = r[i] - m[i];
            s[i] += e * e;
        }
    }
    s
}

/// The one-sample band: the mean curve of `y` ± h*; criterion `mu` when given
/// (`ci_onesample(y, alpha, mu)`).
pub fn ci_onesample(y: &Curves, alpha: Alpha, mu: Option<&[f64]>) -> Result<SpmCi, NotComputable> {
    let spm = SpmT::one_sample(y, mu)?;
    let inf = spm.rft(alpha, Tails::Two)?;
    let m = mean(y);
    let n = y.legs() as f64;
    let df = spm.df();
    let half: Vec<f64> = ss(y, &m)
        .iter()
        .map(|s| inf.threshold() * (s / df).sqrt() / n.sqrt())
        .collect();
    Ok(SpmCi {
        kind: CiKind::OneSample,
        datum: CiDatum::Difference,
        alpha: alpha.value(),
        df: [1.0, df],
        fwhm: spm.fwhm(),
        resels: spm.resels(),
        threshold: inf.threshold(),
        ci: Band::around(m, &half),
        hstar: half,
        ci_b: None,
        criterion: mu.map(<[f64]>::to_vec),
        h0reject: mu.map(|_| !inf.clusters().is_empty()),
    })
}

/// The paired band (`ci_pairedsample(yA, yB, alpha, datum)`): the SPM{t} of the
/// differences a − b against 0.
pub fn ci_pairedsample(
    a: &Curves,
    b: &Curves,
    alpha: Alpha,
    datum: CiDatum,
) -> Result<SpmCi, NotComputable> {
    let spm = SpmT::paired(a, b)?;
    let inf = spm.rft(alpha, Tails::Two)?;
    let q = a.samples();
    let d: Vec<f64> = a.data().iter().zip(b.data()).map(|(x, y)| x - y).collect();
    let md = mean_rows(&d, q);
    let n = a.legs() as f64;
    let df = spm.df();
    let half: Vec<f64> = ss_rows(&d, q, &md)
        .iter()
        .map(|s| inf.threshold() * (s / df).sqrt() / n.sqrt())
        .collect();
    Ok(assemble(
        CiKind::PairedSample,
        datum,
        alpha,
        &spm,
        inf.threshold(),
        !inf.clusters().is_empty(),
        (md, mean(a), mean(b)),
        half,
    ))
}

/// The two-sample band (`ci_twosample(yA, yB, alpha, equal_var=True, datum)`): the
/// pooled-variance SPM{t} of a − b.
pub fn ci_twosample(
    a: &Curves,
    b: &Curves,
    alpha: Alpha,
    datum: CiDatum,
) -> Result<SpmCi, NotComputable> {
    let spm = SpmT::two_sample(a, b, Variance::Pooled)?;
    let inf = spm.rft(alpha, Tails::Two)?;
    let (ma, mb) = (mean(a), mean(b));
    let df = spm.df();
    let (sa, sb) = (ss(a, &ma), ss(b, &mb));
    let k = (1.0 / a.legs() as f64 + 1.0 / b.legs() as f64).sqrt();
    let half: Vec<f64> = sa
        .iter()
        .zip(&sb)
        .map(|(x, y)| inf.threshold() * ((x + y) / df).sqrt() * k)
        .collect();
    let md = ma.iter().zip(&mb).map(|(x, y)| x - y).collect();
    Ok(assemble(
        CiKind::TwoSample,
        datum,
        alpha,
        &spm,
        inf.threshold(),
        !inf.clusters().is_empty(),
        (md, ma, mb),
        half,
    ))
}

#[allow(clippy::too_many_arguments)]
fn assemble(
    kind: CiKind,
    datum: CiDatum,
    alpha: Alpha,
    spm: &SpmT,
    threshold: f64,
    reject: bool,
    (md, ma, mb): (Vec<f64>, Vec<f64>, Vec<f64>),
    half: Vec<f64>,
) -> SpmCi {
    let q = half.len();
    let (ci, ci_b, criterion) = match datum {
        CiDatum::Difference => (Band::around(md, &half), None, vec![0.0; q]),
        CiDatum::MeanA => (Band::around(ma, &half), None, mb),
        CiDatum::TailB => {
            let h2: Vec<f64> = half.iter().map(|h| 0.5 * h).collect();
            (
                Band::around(ma, &h2),
                Some(Band::around(mb.clone(), &h2)),
                mb,
            )
        }
    };
    SpmCi {
        kind,
        datum,
        alpha: alpha.value(),
        df: [1.0, spm.df()],
        fwhm: spm.fwhm(),
        resels: spm.resels(),
        threshold,
        hstar: half,
        ci,
        ci_b,
        criterion: Some(criterion),
        h0reject: Some(reject),
    }
}

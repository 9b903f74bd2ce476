//! The statistics of a sensitivity study: quantiles, partial rank correlation
//! coefficients with Fisher-z confidence intervals, and Sobol first- and
//! total-order indices with bootstrap confidence intervals.

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The q-quantile (0 ≤ q ≤ 1) of `sorted` (ascending, non-empty) by linear
/// interpolation between order statistics (Hyndman & Fan type 7, numpy's default).
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 1 {
        return sorted[0];
    }
    let h = (n - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Ranks 1..n, ties given their average rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// The fewest samples partial rank correlation needs with `factors` varying
/// factors: factors + 3, so that Fisher's z has n − 3 − (factors − 1) ≥ 1 degree of
/// freedom.
pub fn prcc_min_samples(factors: usize) -> usize {
    factors + 3
}

/// The fewest base samples (each with all its k + 2 runs usable) the Sobol
/// indices are computed from: with one, every bootstrap resample is that sample and
/// the interval collapses to the point.
pub const SOBOL_MIN_BASE_SAMPLES: usize = 2;

/// A coefficient with its 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Lower end of the 95 % confidence interval.
    pub ci_low: f64,
    /// Upper end of the 95 % confidence interval.
    pub ci_high: f64,
}

/// Partial rank correlation coefficients of each column of `x` (n rows × k) with
/// `y`: the Pearson correlation of the rank residuals of x_j and y after linear
/// regression on the ranks of every other column, computed from the inverse P of
/// the rank correlation matrix as −P_jy / √(P_jj·P_yy). 95 % CI by Fisher's z with
/// standard error 1/√(n − 3 − (k − 1)). Columns that are constant get `None`.
/// `None` overall when there are too few rows (n below [`prcc_min_samples`] of the
/// varying columns) or y is constant.
pub fn prcc(x: &[Vec<f64>], y: &[f64]) -> Option<Vec<Option<Estimate>>> {
    let n = y.len();
    let k = x.first().map_or(0, |r| r.len());
    let cols: Vec<usize> = (0..k)
        .filter(|&j| x.iter().any(|r| r[j] != x[0][j]))
        .collect();
    let p = cols.len();
    if n < prcc_min_samples(p) || y.iter().all(|v| *v == y[0]) {
        return None;
    }
    // Standardised ranks: columns of the varying factors, then y.
    let mut z = DMatrix::<f64>::zeros(n, p + 1);
    let standardise = |r: Vec<f64>| {
        let m = r.iter().sum::<f64>() / n as f64;
        let s = (r.iter().map(|v| (v - m) * (v - m)).sum::<f64>()).sqrt();
        r.into_iter().map(move |v| (v - m) / s)
    };
    for (c, &j) in cols.iter().enumerate() {
        let col: Vec<f64> = x.iter().map(|r| r[j]).collect();
        for (i, v) in standardise(ranks(&col)).enumerate() {
            z[(i, c)] = v;
        }
    }
    for (i, v) in standardise(ranks(y)).enumerate() {
        z[(i, p)] = v;
    }
    let corr = z.transpose() * &z;
    // The inverse by Cholesky; where the ranks are collinear (an output whose ranks
    // equal a factor's, common with few samples) a ridge of 1e-10 on the diagonal
    // makes it definite and the coefficient tends to ±1, its limit.
    let inv = match corr.clone().cholesky() {
        Some(c) => c.inverse(),
        None => {
            let ridge = corr + DMatrix::<f64>::identity(p + 1, p + 1) * 1e-10;
            ridge.cholesky()?.inverse()
        }
    };
    let df = n as f64 - 3.0 - (p as f64 - 1.0);
    let se = 1.0 / df.sqrt();
    let zq = super::ranges::standard_normal_quantile(0.975);
    let mut out = vec![None; k];
    for (c, &j) in cols.iter().enumerate() {
        let r = -inv[(c, p)] / (inv[(c, c)] * inv[(p, p)]).sqrt();
        if !r.is_finite() {
            continue;
        }
        let r = r.clamp(-1.0, 1.0);
        let fz = r.clamp(-1.0 + 1e-15, 1.0 - 1e-15).atanh();
        // (min/max: at |r| = 1 the interval is the point itself.)
        out[j] = Some(Estimate {
            value: r,
            ci_low: (fz - zq * se).tanh().min(r),
            ci_high: (fz + zq * se).tanh().max(r),
        });
    }
    Some(out)
}

/// Model outputs of a Saltelli design for one output: f(A_j), f(B_j) and
/// f(A_B^(i)_j) for base samples j (rows) and factors i.
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliOutputs {
    /// `a[j]` = f(A_j), the output at base sample j of matrix A.
    pub a: Vec<f64>,
    /// `b[j]` = f(B_j), the output at base sample j of matrix B.
    pub b: Vec<f64>,
    /// `ab[j][i]` = f(A_B^(i)_j), the output at row j of A with factor i taken from B.
    pub ab: Vec<Vec<f64>>,
}

/// First- and total-order Sobol indices of every factor.
#[derive(Debug, Clone, PartialEq)]
pub struct SobolIndices {
    /// First-order index of each factor.
    pub first_order: Vec<Estimate>,
    /// Total-order index of each factor.
    pub total_order: Vec<Estimate>,
}

/// Point estimates over the base samples `rows`: first order by Saltelli et al.
/// (2010, Table 2 (b)), S_i = mean(f_B·(f_ABi − f_A)) / V; total order by Jansen
/// (1999), S_Ti = mean((f_A − f_ABi)²) / (2V); V the variance of f_A and f_B pooled,
/// about their mean and divided by their number 2n (as SALib's `sobol.analyze`
/// normalises, so the two agree on the same outputs).
fn sobol_point(o: &SaltelliOutputs, rows: &[usize], k: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = rows.len() as f64;
    let mut mean = 0.0;
    for &j in rows {
        mean += o.a[j] + o.b[j];
    }
    mean /= 2.0 * n;
    let mut var = 0.0;
    for &j in rows {
        var += (o.a[j] - mean).powi(2) + (o.b[j] - mean).powi(2);
    }
    var /= 2.0 * n;
    if var.is_nan() || var <= 0.0 {
        return None;
    }
    let mut s = vec![0.0; k];
    let mut st = vec![0.0; k];
    for &j in rows {
        for i in 0..k {
            let fab = o.ab[j][i];
            s[i] += o.b[j] * (fab - o.a[j]);
            st[i] += (o.a[j] - fab).powi(2);
        }
    }
    for i in 0..k {
        s[i] /= n * var;
        st[i] /= 2.0 * n * var;
    }
    Some((s, st))
}

/// Sobol indices with 95 % bootstrap percentile intervals (`resamples` resamplings
/// of the base samples with replacement, seeded). `None` when the output does not
/// vary.
pub fn sobol(o: &SaltelliOutputs, resamples: usize, seed: u64) -> Option<SobolIndices> {
    let n = o.a.len();
    let k = o.ab.first().map_or(0, |r| r.len());
    let all: Vec<usize> = (0..n).collect();
    let (s, st) = sobol_point(o, &all, k)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut boot_s: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); k];
    let mut boot_st: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); k];
    let mut rows = vec![0usize; n];
    for _ in 0..resamples {
        for r in rows.iter_mut() {
            *r = rng.gen_range(0..n as u64) as usize;
        }
        if let Some((bs, bst)) = sobol_point(o, &rows, k) {
            for i in 0..k {
                boot_s[i].push(bs[i]);
                boot_st[i].push(bst[i]);
            }
        }
    }
    let interval = |v: &mut Vec<f64>, point: f64| {
        if v.is_empty() {
            return Estimate {
                value: point,
                ci_low: f64::NAN,
                ci_high: f64::NAN,
            };
        }
        v.sort_by(|a, b| a.total_cmp(b));
        Estimate {
            value: point,
            ci_low: quantile_sorted(v, 0.025),
            ci_high: quantile_sorted(v, 0.975),
        }
    };
    Some(SobolIndices {
        first_order: (0..k).map(|i| interval(&mut boot_s[i], s[i])).collect(),
        total_order: (0..k).map(|i| interval(&mut boot_st[i], st[i])).collect(),
    })
}

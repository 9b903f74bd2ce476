//! Digital Butterworth filters designed and applied exactly as `scipy.signal` does.
//!
//! [`Butterworth::new`] follows `scipy.signal.butter(N, Wn, btype, fs=fs)` (output
//! `'ba'`): the analog prototype `buttap`, pre-warping `4·tan(π·Wn/2)`, `lp2lp_zpk` /
//! `lp2hp_zpk` / `lp2bp_zpk`, `bilinear_zpk` at fs = 2 and `zpk2tf`. [`Butterworth::filtfilt`]
//! follows `scipy.signal.filtfilt(b, a, x)` with its defaults: odd extension of
//! `3·max(len(a), len(b))` samples at each end, initial state `lfilter_zi(b, a)` scaled by
//! the first sample, forward pass, backward pass from the last output, extension cut.
//!
//! Written here rather than taken from a crate: the study's envelope must equal scipy's
//! `butter` + `filtfilt` to 1e-9 relative (`tests/reference/emg_reference.py`). `biquad`
//! offers single biquads without design or zero-phase filtering; `sci-rs` designs `ba`
//! and `sos` filters but filters only in SOS form (`sosfiltfilt`, whose default padding,
//! 3·(2·sections + 1) minus trailing zeros, is not `filtfilt`'s 3·max(len(a), len(b)),
//! so the first and last samples differ) and brings ndarray, nalgebra, rustfft and
//! gnuplot into a crate meant to stay light.
//!
//! ```
//! use gait_c3d::filter::{Band, Butterworth};
//! let lp = Butterworth::new(2, Band::LowPass { cutoff_hz: 6.0 }, 1000.0).unwrap();
//! let x: Vec<f64> = (0..200).map(|i| (i as f64 * 0.01).sin()).collect();
//! let y = lp.filtfilt(&x).unwrap();
//! assert_eq!(y.len(), x.len());
//! ```

/// A complex number (only what the design needs).
#[derive(Debug, Clone, Copy, PartialEq)]
struct C {
    re: f64,
    im: f64,
}

impl C {
    const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    fn add(self, o: C) -> C {
        C::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C) -> C {
        C::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C) -> C {
        C::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn scale(self, s: f64) -> C {
        C::new(self.re * s, self.im * s)
    }
    fn div(self, o: C) -> C {
        // Smith's algorithm, as numpy's complex division.
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            C::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            C::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
    fn sqrt(self) -> C {
        // Principal square root (numpy's csqrt).
        if self.re == 0.0 && self.im == 0.0 {
            return C::new(0.0, self.im);
        }
        let t = ((self.re.abs() + self.re.hypot(self.im)) / 2.0).sqrt();
        if self.re >= 0.0 {
            C::new(t, self.im / (2.0 * t))
        } else {
            C::new(self.im.abs() / (2.0 * t), t.copysign(self.im))
        }
    }
}

/// Which frequencies pass.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Band {
    /// Below the cutoff (Hz).
    LowPass {
        /// The cutoff (Hz).
        cutoff_hz: f64,
    },
    /// Above the cutoff (Hz).
    HighPass {
        /// The cutoff (Hz).
        cutoff_hz: f64,
    },
    /// Between the two edges (Hz); `low_hz < high_hz`.
    BandPass {
        /// The low edge (Hz).
        low_hz: f64,
        /// The high edge (Hz).
        high_hz: f64,
    },
}

/// Why a filter cannot be designed or applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FilterError {
    /// A critical frequency is not inside (0, fs/2).
    #[error("critical frequency {frequency_hz} Hz must be inside (0, {nyquist_hz}) Hz (the Nyquist frequency of {rate_hz} Hz sampling)")]
    Frequency {
        /// The critical frequency (Hz).
        frequency_hz: f64,
        /// Half the sampling rate (Hz).
        nyquist_hz: f64,
        /// The sampling rate (Hz).
        rate_hz: f64,
    },
    /// Band edges in the wrong order.
    #[error(
        "band-pass edges {low_hz} Hz and {high_hz} Hz: the low edge must be below the high edge"
    )]
    BandOrder {
        /// The low edge (Hz).
        low_hz: f64,
        /// The high edge (Hz).
        high_hz: f64,
    },
    /// Order 0 or above 8 (ba form loses precision beyond that).
    #[error("filter order {order}: must be 1 to 8")]
    Order {
        /// The order given.
        order: usize,
    },
    /// The signal is not longer than the padding `filtfilt` needs.
    #[error("signal of {len} samples is too short: filtfilt pads {padlen} samples at each end and needs more than that")]
    TooShort {
        /// The signal's length (samples).
        len: usize,
        /// The padding at each end (samples).
        padlen: usize,
    },
}

/// A digital Butterworth filter in transfer-function form (`b`, `a`, with `a[0] = 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    b: Vec<f64>,
    a: Vec<f64>,
}

impl Butterworth {
    /// Designs the filter as `scipy.signal.butter(order, Wn, btype, fs=rate_hz)`.
    ///
    /// `order` is the prototype order N (a band-pass has 2N poles); `rate_hz` the
    /// sampling rate.
    pub fn new(order: usize, band: Band, rate_hz: f64) -> Result<Self, FilterError> {
        if order == 0 || order > 8 {
            return Err(FilterError::Order { order });
        }
        let nyq = rate_hz / 2.0;
        let check = |f: f64| {
            if f > 0.0 && f < nyq && f.is_finite() {
                Ok(f / nyq)
            } else {
                Err(FilterError::Frequency {
                    frequency_hz: f,
                    nyquist_hz: nyq,
                    rate_hz,
                })
            }
        };
        // buttap: no zeros, poles -exp(iπm/(2N)), m = -N+1, -N+3, …, N-1; k = 1.
        let n = order as f64;
        let mut p: Vec<C> = (0..order)
            .map(|i| {
                let m = -(order as f64) + 1.0 + 2.0 * i as f64;
                let th = std::f64::consts::PI * m / (2.0 * n);
                C::new(-th.cos(), -th.sin())
            })
            .collect();
        let mut z: Vec<C> = Vec::new();
        let mut k = 1.0_f64;
        let warp = |wn: f64| 2.0 * 2.0 * (std::f64::consts::PI * wn / 2.0).tan();
        match band {
            Band::LowPass { cutoff_hz } => {
                let wo = warp(check(cutoff_hz)?);
                // lp2lp_zpk
                let degree = (p.len() - z.len()) as i32;
                z = z.iter().map(|&x| x.scale(wo)).collect();
                p = p.iter().map(|&x| x.scale(wo)).collect();
                k *= wo.powi(degree);
            }
            Band::HighPass { cutoff_hz } => {
                let wo = warp(check(cutoff_hz)?);
                // lp2hp_zpk
                let degree = p.len() - z.len();
                let prod_z = z
                    .iter()
                    .fold(C::new(1.0, 0.0), |acc, &x| acc.mul(x.scale(-1.0)));
                let prod_p = p
                    .iter()
                    .fold(C::new(1.0, 0.0), |acc, &x| acc.mul(x.scale(-1.0)));
                k *= prod_z.div(prod_p).re;
                let wo_c = C::new(wo, 0.0);
                z = z.iter().map(|&x| wo_c.div(x)).collect();
                p = p.iter().map(|&x| wo_c.div(x)).collect();
                z.extend(std::iter::repeat_n(C::new(0.0, 0.0), degree));
            }
            Band::BandPass { low_hz, high_hz } => {
                if low_hz >= high_hz {
                    return Err(FilterError::BandOrder { low_hz, high_hz });
                }
                let w0 = warp(check(low_hz)?);
                let w1 = warp(check(high_hz)?);
                let bw = w1 - w0;
                let wo = (w0 * w1).sqrt();
                // lp2bp_zpk
                let degree = p.len() - z.len();
                let wo2 = C::new(wo * wo, 0.0);
                let split = |v: &[C]| -> Vec<C> {
                    let lp: Vec<C> = v.iter().map(|&x| x.scale(bw / 2.0)).collect();
                    let plus = lp.iter().map(|&x| x.add(x.mul(x).sub(wo2).sqrt()));
                    let minus = lp.iter().map(|&x| x.sub(x.mul(x).sub(wo2).sqrt()));
                    plus.chain(minus).collect()
                };
                z = split(&z);
                p = split(&p);
                z.extend(std::iter::repeat_n(C::new(0.0, 0.0), degree));
                k *= bw.powi(degree as i32);
            }
        }
        // bilinear_zpk at fs = 2.
        let fs2 = C::new(4.0, 0.0);
        let degree = p.len() - z.len();
        let prod_z = z
            .iter()
            .fold(C::new(1.0, 0.0), |acc, &x| acc.mul(fs2.sub(x)));
        let prod_p = p
            .iter()
            .fold(C::new(1.0, 0.0), |acc, &x| acc.mul(fs2.sub(x)));
        let zz: Vec<C> = z
            .iter()
            .map(|&x| fs2.add(x).div(fs2.sub(x)))
            .chain(std::iter::repeat_n(C::new(-1.0, 0.0), degree))
            .collect();
        let pz: Vec<C> = p.iter().map(|&x| fs2.add(x).div(fs2.sub(x))).collect();
        k *= prod_z.div(prod_p).re;
        // zpk2tf: b = k·poly(z), a = poly(p); the roots come in conjugate pairs, so the
        // coefficients are real.
        let b: Vec<f64> = poly(&zz).into_iter().map(|c| k * c).collect();
        let a = poly(&pz);
        Ok(Self { b, a })
    }

    /// Numerator coefficients.
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// Denominator coefficients (`a[0] = 1`).
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// The steady state of the filter's step response, as `scipy.signal.lfilter_zi`.
    pub fn lfilter_zi(&self) -> Vec<f64> {
        let n = self.a.len().max(self.b.len());
        let mut a = self.a.clone();
        let mut b = self.b.clone();
        a.resize(n, 0.0);
        b.resize(n, 0.0);
        let m = n - 1;
        if m == 0 {
            return Vec::new();
        }
        // I − companion(a)ᵀ; companion(a) has first row −a[1..]/a[0] and ones below the diagonal.
        let mut mat = vec![vec![0.0; m]; m];
        for (i, row) in mat.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                let comp_t = if j == 0 {
                    -a[i + 1] / a[0]
                } else if i == j - 1 {
                    1.0
                } else {
                    0.0
                };
                let eye = if i == j { 1.0 } else { 0.0 };
                *cell = eye - comp_t;
            }
        }
        let rhs: Vec<f64> = (1..n).map(|i| b[i] - a[i] * b[0]).collect();
        solve(mat, rhs)
    }

    /// Filters `x` in one direction from the state `zi` (direct form II transposed, as
    /// `scipy.signal.lfilter`).
    fn lfilter(&self, x: &[f64], mut z: Vec<f64>) -> Vec<f64> {
        let n = self.a.len().max(self.b.len());
        let mut a = self.a.clone();
        let mut b = self.b.clone();
        a.resize(n, 0.0);
        b.resize(n, 0.0);
        let a0 = a[0];
        for v in a.iter_mut().chain(b.iter_mut()) {
            *v /= a0;
        }
        let mut y = Vec::with_capacity(x.len());
        for &xi in x {
            let yi = z.first().copied().unwrap_or(0.0) + b[0] * xi;
            for k in 0..n.saturating_sub(2) {
                z[k] = z[k + 1] + xi * b[k + 1] - yi * a[k + 1];
            }
            if n >= 2 {
                z[n - 2] = xi * b[n - 1] - yi * a[n - 1];
            }
            y.push(yi);
        }
        y
    }

    /// Number of samples `filtfilt` adds at each end: `3·max(len(a), len(b))`
    /// (scipy's default `padlen=None`).
    pub fn padlen(&self) -> usize {
        3 * self.a.len().max(self.b.len())
    }

    /// Zero-phase filtering, as `scipy.signal.filtfilt(b, a, x)` with its defaults
    /// (`padtype='odd'`, `padlen=None`, `method='pad'`).
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, FilterError> {
        let edge = self.padlen();
        if x.len() <= edge {
            return Err(FilterError::TooShort {
                len: x.len(),
                padlen: edge,
            });
        }
        // odd_ext
        let first = x[0];
        let last = x[x.len() - 1];
        let mut ext = Vec::with_capacity(x.len() + 2 * edge);
        ext.extend((1..=edge).rev().map(|i| 2.0 * first - x[i]));
        ext.extend_from_slice(x);
        ext.extend((1..=edge).map(|i| 2.0 * last - x[x.len() - 1 - i]));
        let zi = self.lfilter_zi();
        let forward = self.lfilter(&ext, zi.iter().map(|z| z * ext[0]).collect());
        let y0 = forward[forward.len() - 1];
        let reversed: Vec<f64> = forward.into_iter().rev().collect();
        let backward = self.lfilter(&reversed, zi.iter().map(|z| z * y0).collect());
        let mut y: Vec<f64> = backward.into_iter().rev().collect();
        y.truncate(y.len() - edge);
        y.drain(..edge);
        Ok(y)
    }
}

/// Coefficients of the monic polynomial with the given roots (as `numpy.poly`), real parts.
fn poly(roots: &[C]) -> Vec<f64> {
    let mut c = vec![C::new(1.0, 0.0)];
    for &r in roots {
        let mut next = vec![C::new(0.0, 0.0); c.len() + 1];
        for (i, &ci) in c.iter().enumerate() {
            next[i] = next[i].add(ci);
            next[i + 1] = next[i + 1].sub(ci.mul(r));
        }
        c = next;
    }
    c.into_iter().map(|x| x.re).collect()
}

/// Solves `mat · x = rhs` by Gaussian elimination with partial pivoting (the system is
/// small: the filter order, at most 16 for a band-pass of order 8).
fn solve(mut mat: Vec<Vec<f64>>, mut rhs: Vec<f64>) -> Vec<f64> {
    let m = rhs.len();
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&i, &j| mat[i][col].abs().total_cmp(&mat[j][col].abs()))
            .unwrap_or(col);
        mat.swap(col, pivot);
        rhs.swap(col, pivot);
        let d = mat[col][col];
        for row in col + 1..m {
            let f = mat[row][col] / d;
            if f != 0.0 {
                let (upper, lower) = mat.split_at_mut(row);
                for (x, p) in lower[0][col..].iter_mut().zip(&upper[col][col..]) {
                    *x -= f * p;
                }
                rhs[row] -= f * rhs[col];
            }
        }
    }
    let mut x = vec![0.0; m];
    for row in (0..m).rev() {
        let s: f64 = (row + 1..m).map(|k| mat[row][k] * x[k]).sum();
        x[row] = (rhs[row] - s) / mat[row][row];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A low-pass passes a constant unchanged: filtfilt of a constant is that constant
    /// (lfilter_zi is the step response's steady state, so no transient at all).
    #[test]
    fn constant_passes_low_pass() {
        let f = Butterworth::new(2, Band::LowPass { cutoff_hz: 6.0 }, 1000.0).unwrap();
        let y = f.filtfilt(&[3.5; 100]).unwrap();
        for v in y {
            approx::assert_relative_eq!(v, 3.5, max_relative = 1e-10);
        }
    }

    /// A high-pass removes a constant: the DC gain is 0.
    #[test]
    fn high_pass_blocks_dc() {
        let f = Butterworth::new(2, Band::HighPass { cutoff_hz: 10.0 }, 1000.0).unwrap();
        let dc: f64 = f.b().iter().sum::<f64>() / f.a().iter().sum::<f64>();
        approx::assert_abs_diff_eq!(dc, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn rejects_edges_at_or_above_nyquist() {
        let e = Butterworth::new(
            2,
            Band::BandPass {
                low_hz: 10.0,
                high_hz: 700.0,
            },
            1000.0,
        );
        assert!(matches!(e, Err(FilterError::Frequency { .. })));
        let e = Butterworth::new(2, Band::LowPass { cutoff_hz: 6.0 }, 1000.0)
            .unwrap()
            .filtfilt(&[0.0; 9]);
        assert_eq!(e, Err(FilterError::TooShort { len: 9, padlen: 9 }));
    }
}

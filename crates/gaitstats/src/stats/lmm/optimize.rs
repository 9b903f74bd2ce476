//! Minimising the profiled REML deviance over θ ≥ 0: Brent's one-dimensional
//! minimiser coordinate by coordinate, then Newton steps on a finite-difference
//! gradient and Hessian to polish the interior coordinates (the criterion is flat at
//! its minimum, so a bracketing search alone leaves θ good to ~1e-8 only).

/// The largest relative standard deviation searched: a between-patient SD 1000 times
/// the residual one.
pub(super) const THETA_MAX: f64 = 1e3;

/// Brent's minimiser of `f` on [a, b] (the algorithm of R's `optimize`), to the
/// absolute tolerance `tol` on x.
pub(super) fn brent(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let c = 0.5 * (3.0 - 5f64.sqrt());
    let eps = f64::EPSILON.sqrt();
    let (mut a, mut b) = (a, b);
    let mut v = a + c * (b - a);
    let mut w = v;
    let mut x = v;
    let mut d: f64 = 0.0;
    let mut e: f64 = 0.0;
    let mut fx = f(x);
    let mut fv = fx;
    let mut fw = fx;
    let tol3 = tol / 3.0;
    for _ in 0..500 {
        let xm = 0.5 * (a + b);
        let tol1 = eps * x.abs() + tol3;
        let t2 = 2.0 * tol1;
        if (x - xm).abs() <= t2 - 0.5 * (b - a) {
            break;
        }
        let mut p = 0.0;
        let mut q = 0.0;
        let mut r = 0.0;
        if e.abs() > tol1 {
            r = (x - w) * (fx - fv);
            q = (x - v) * (fx - fw);
            p = (x - v) * q - (x - w) * r;
            q = (q - r) * 2.0;
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            r = e;
            e = d;
        }
        if p.abs() >= (0.5 * q * r).abs() || p <= q * (a - x) || p >= q * (b - x) {
            e = if x < xm { b - x } else { a - x };
            d = c * e;
        } else {
            d = p / q;
            let u = x + d;
            if u - a < t2 || b - u < t2 {
                d = if x < xm { tol1 } else { -tol1 };
            }
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else if d > 0.0 {
            x + tol1
        } else {
            x - tol1
        };
        let fu = f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    x
}

/// The θ ≥ 0 minimising `f` (one or two coordinates), and whether the search
/// converged. A coordinate whose minimum lies at the boundary is set to exactly 0
/// when the criterion there is no larger.
pub(super) fn minimise(f: &dyn Fn(&[f64]) -> f64, k: usize) -> (Vec<f64>, bool) {
    let mut theta = vec![1.0; k];
    let mut converged = false;
    for _ in 0..50 {
        let before = theta.clone();
        for j in 0..k {
            let mut t = theta.clone();
            let x = brent(
                |v| {
                    t[j] = v;
                    f(&t)
                },
                0.0,
                THETA_MAX,
                1e-11,
            );
            theta[j] = x;
        }
        let change = theta
            .iter()
            .zip(&before)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if change < 1e-9 {
            converged = true;
            break;
        }
    }
    // Exactly at the boundary when it is no worse there (the criterion is even in
    // each θ, so its slope at 0 is 0 and Brent stops just short of it).
    for j in 0..k {
        if theta[j] < 1e-5 {
            let mut t = theta.clone();
            t[j] = 0.0;
            if f(&t) <= f(&theta) {
                theta = t;
            }
        }
    }
    let polished = newton_polish(f, &mut theta);
    (theta, converged || polished)
}

/// Newton steps on the coordinates away from 0, with central differences; a step is
/// kept only when it does not raise the criterion. True when the steps converged
/// (the last step moved θ by less than 1e-10 relative).
fn newton_polish(f: &dyn Fn(&[f64]) -> f64, theta: &mut [f64]) -> bool {
    let free: Vec<usize> = (0..theta.len()).filter(|&j| theta[j] > 0.0).collect();
    if free.is_empty() {
        return false;
    }
    for _ in 0..20 {
        let m = free.len();
        let h: Vec<f64> = free.iter().map(|&j| 1e-4 * theta[j].max(1e-2)).collect();
        let at = |d: &[(usize, f64)]| {
            let mut t = theta.to_vec();
            for &(j, s) in d {
                t[free[j]] += s;
            }
            f(&t)
        };
        let f0 = f(theta);
        let mut g = vec![0.0; m];
        let mut hess = vec![vec![0.0; m]; m];
        for a in 0..m {
            let (fp, fm) = (at(&[(a, h[a])]), at(&[(a, -h[a])]));
            g[a] = (fp - fm) / (2.0 * h[a]);
            hess[a][a] = (fp - 2.0 * f0 + fm) / (h[a] * h[a]);
            for b in 0..a {
                let v = (at(&[(a, h[a]), (b, h[b])])
                    - at(&[(a, h[a]), (b, -h[b])])
                    - at(&[(a, -h[a]), (b, h[b])])
                    + at(&[(a, -h[a]), (b, -h[b])]))
                    / (4.0 * h[a] * h[b]);
                hess[a][b] = v;
                hess[b][a] = v;
            }
        }
        let step = match m {
            1 if hess[0][0] > 0.0 => vec![g[0] / hess[0][0]],
            2 => {
                let det = hess[0][0] * hess[1][1] - hess[0][1] * hess[1][0];
                if !(det > 0.0 && hess[0][0] > 0.0) {
                    return false;
                }
                vec![
                    (hess[1][1] * g[0] - hess[0][1] * g[1]) / det,
                    (-hess[1][0] * g[0] + hess[0][0] * g[1]) / det,
                ]
            }
            _ => return false,
        };
        let mut t = theta.to_vec();
        for (a, s) in step.iter().enumerate() {
            t[free[a]] = (t[free[a]] - s).max(0.0);
        }
        let moved = t
            .iter()
            .zip(theta.iter())
            .map(|(a, b)| (a - b).abs() / b.abs().max(1e-3))
            .fold(0.0, f64::max);
        // Near the minimum the criterion changes by less than its rounding.
        let ft = f(&t);
        if ft.is_nan() || ft > f0 + 1e-12 * f0.abs().max(1.0) {
            return false;
        }
        if moved < 1e-9 {
            theta.copy_from_slice(&t);
            return true;
        }
        theta.copy_from_slice(&t);
    }
    false
}

/// Central second differences of `f` at `x` with Richardson extrapolation (steps h
/// and h/2): the Hessian, symmetric.
pub(super) fn hessian(f: &dyn Fn(&[f64]) -> f64, x: &[f64]) -> Vec<Vec<f64>> {
    let m = x.len();
    let base: Vec<f64> = x.iter().map(|v| 2e-3 * v.abs().max(0.05)).collect();
    let at = |d: &[(usize, f64)]| {
        let mut t = x.to_vec();
        for &(j, s) in d {
            t[j] += s;
        }
        f(&t)
    };
    let f0 = f(x);
    let once = |scale: f64| {
        let h: Vec<f64> = base.iter().map(|b| b * scale).collect();
        let mut out = vec![vec![0.0; m]; m];
        for a in 0..m {
            out[a][a] = (at(&[(a, h[a])]) - 2.0 * f0 + at(&[(a, -h[a])])) / (h[a] * h[a]);
            for b in 0..a {
                let v = (at(&[(a, h[a]), (b, h[b])])
                    - at(&[(a, h[a]), (b, -h[b])])
                    - at(&[(a, -h[a]), (b, h[b])])
                    + at(&[(a, -h[a]), (b, -h[b])]))
                    / (4.0 * h[a] * h[b]);
                out[a][b] = v;
                out[b][a] = v;
            }
        }
        out
    };
    let (big, small) = (once(1.0), once(0.5));
    (0..m)
        .map(|a| {
            (0..m)
                .map(|b| (4.0 * small[a][b] - big[a][b]) / 3.0)
                .collect()
        })
        .collect()
}

/// Central first difference of a scalar function of one coordinate, Richardson
/// extrapolated.
pub(super) fn derivative(f: &dyn Fn(f64) -> f64, x: f64) -> f64 {
    let h = 2e-3 * x.abs().max(0.05);
    let d = |h: f64| (f(x + h) - f(x - h)) / (2.0 * h);
    (4.0 * d(h / 2.0) - d(h)) / 3.0
}

//! Student-t and normal tail probabilities and quantiles, accurate in the far tails.
//!
//! Built on statrs' regularised incomplete beta function. The two-sided t p-value is
//! `I_x(df/2, 1/2)` with `x = df/(df + t²)` (what scipy's `stdtr` evaluates) while
//! that is the smaller tail (|t| above about 1.7); for small |t| the complement
//! `1 − I_y(1/2, df/2)` with `y = t²/(df + t²)` is used so that `x` never rounds to
//! 1 (which would lose the p-value's last digits) and a small p is never formed as
//! `1 − (1 − p)` (which would lose them too: 2e-8 relative at p = 2e-10). The
//! t quantile starts from statrs' `inverse_cdf` and is polished by Newton steps on
//! the t tail function, so it is as accurate as the tail itself.

use statrs::distribution::{Continuous, ContinuousCDF, Normal, StudentsT};
use statrs::function::beta::checked_beta_reg;
use statrs::function::gamma::checked_gamma_ur;

use super::outcome::NotComputable;

const NUMERICAL: NotComputable = NotComputable::Numerical {
    detail: "incomplete beta function",
};

/// Two-sided p-value of a t statistic with `df` degrees of freedom, from
/// `x = df/(df + t²)` and `y = t²/(df + t²)` given separately (so callers that know
/// them exactly, as Spearman does, avoid the rounding of `t²`).
pub(crate) fn t_two_sided_p_xy(x: f64, y: f64, df: f64) -> Result<f64, NotComputable> {
    if df.is_nan() || df <= 0.0 {
        return Err(NotComputable::Numerical {
            detail: "degrees of freedom must be positive",
        });
    }
    if y <= 0.0 {
        return Ok(1.0);
    }
    if x <= 0.0 {
        return Ok(0.0);
    }
    // Evaluate the small tail directly and never as 1 − (1 − small): statrs switches
    // to I_x(a, b) = 1 − I_{1−x}(b, a) at x ≥ (a + 1)/(a + b + 2), so choose the
    // argument on the same threshold.
    let a = df / 2.0;
    if x < (a + 1.0) / (a + 2.5) {
        checked_beta_reg(a, 0.5, x).map_err(|_| NUMERICAL)
    } else {
        checked_beta_reg(0.5, a, y)
            .map(|i| 1.0 - i)
            .map_err(|_| NUMERICAL)
    }
}

/// Two-sided p-value `P(|T| ≥ |t|)` for Student's t with `df` degrees of freedom.
/// `t = ±inf` gives 0 (scipy: `2 * stdtr(df, -inf) = 0`).
pub(crate) fn t_two_sided_p(t: f64, df: f64) -> Result<f64, NotComputable> {
    if t.is_infinite() {
        return Ok(0.0);
    }
    let t2 = t * t;
    if t2.is_infinite() {
        return Ok(0.0);
    }
    let den = df + t2;
    t_two_sided_p_xy(df / den, t2 / den, df)
}

/// Upper quantile of Student's t: the `q` with `P(T > q) = tail` (e.g. `tail = 0.025`
/// gives the 97.5 % point used by a 95 % interval). `0 < tail < 0.5`.
pub(crate) fn t_upper_quantile(tail: f64, df: f64) -> Result<f64, NotComputable> {
    let dist = StudentsT::new(0.0, 1.0, df).map_err(|_| NotComputable::Numerical {
        detail: "Student t distribution",
    })?;
    let mut q = dist.inverse_cdf(1.0 - tail);
    if !(q.is_finite() && q > 0.0) {
        q = normal_upper_quantile(tail)?;
    }
    for _ in 0..50 {
        let upper = 0.5 * t_two_sided_p(q, df)?;
        let step = (upper - tail) / dist.pdf(q);
        if !step.is_finite() {
            return Err(NotComputable::Numerical {
                detail: "t quantile did not converge",
            });
        }
        q += step;
        if step.abs() <= 4.0 * f64::EPSILON * q.abs() {
            return Ok(q);
        }
    }
    Ok(q)
}

/// Two-sided p-value `P(|Z| ≥ |z|) = 2·Φ(−|z|)` of a standard normal statistic.
///
/// Evaluated as the regularised upper incomplete gamma `Q(1/2, z²/2)` (equal to
/// `erfc(|z|/√2)`): statrs' `gamma_ur` agrees with scipy's `2·ndtr(−|z|)` to 3e-15
/// relative up to |z| = 5 and 2e-14 at |z| = 20 (the rounding of z² there), where
/// statrs' `erfc` is only good to ~9e-11. `z = ±inf` gives 0.
pub(crate) fn normal_two_sided_p(z: f64) -> Result<f64, NotComputable> {
    if z.is_nan() {
        return Err(NotComputable::Numerical {
            detail: "normal statistic is NaN",
        });
    }
    if z == 0.0 {
        return Ok(1.0);
    }
    let half_z2 = 0.5 * z * z;
    if half_z2.is_infinite() {
        return Ok(0.0);
    }
    checked_gamma_ur(0.5, half_z2).map_err(|_| NotComputable::Numerical {
        detail: "incomplete gamma function",
    })
}

/// Upper quantile of the standard normal: `P(Z > z) = tail`, `0 < tail < 0.5`.
///
/// statrs' `inverse_cdf` (via `erf_inv`) is accurate to an ulp here; it is not
/// Newton-polished because statrs' `erfc` is only good to ~5e-11 relative near
/// z = 2 (measured against scipy's `ndtr`), which would make it worse.
pub(crate) fn normal_upper_quantile(tail: f64) -> Result<f64, NotComputable> {
    let dist = Normal::new(0.0, 1.0).map_err(|_| NotComputable::Numerical {
        detail: "normal distribution",
    })?;
    let z = dist.inverse_cdf(1.0 - tail);
    if z.is_finite() {
        Ok(z)
    } else {
        Err(NotComputable::Numerical {
            detail: "normal quantile",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn normal_975() {
        // scipy.special.ndtri(0.975) = 1.959963984540054 (scipy 1.17.1)
        let z = normal_upper_quantile(0.025).unwrap();
        assert_relative_eq!(z, 1.959963984540054, max_relative = 1e-15);
    }

    #[test]
    fn normal_p_values() {
        // 2 * scipy.special.ndtr(-z), scipy 1.17.1
        for (z, p) in [
            (0.01, 0.9920212873707368),
            (1.0, 0.31731050786291415),
            (1.959963984540054, 0.05),
            (4.0, 6.334248366623973e-05),
            (9.0, 2.2571768119076647e-19),
            (20.0, 5.507248237212311e-89),
        ] {
            assert_relative_eq!(normal_two_sided_p(z).unwrap(), p, max_relative = 1e-13);
            assert_relative_eq!(normal_two_sided_p(-z).unwrap(), p, max_relative = 1e-13);
        }
        assert_eq!(normal_two_sided_p(0.0).unwrap(), 1.0);
        assert_eq!(normal_two_sided_p(f64::NEG_INFINITY).unwrap(), 0.0);
    }

    #[test]
    fn t_quantiles() {
        // scipy.special.stdtrit(df, 0.975), scipy 1.17.1
        for (df, q) in [
            (1.0, 12.706204736174694),
            (2.0, 4.302652729749462),
            (10.0, 2.228138851986274),
            (94.0, 1.985523441866604),
            (998.0, 1.9623438462163343),
            (7.5, 2.333039626864974),
        ] {
            assert_relative_eq!(
                t_upper_quantile(0.025, df).unwrap(),
                q,
                max_relative = 1e-13
            );
        }
    }

    #[test]
    fn t_p_values() {
        // 2 * scipy.special.stdtr(df, -|t|), scipy 1.17.1
        for (t, df, p) in [
            (0.0, 5.0, 1.0),
            (1e-9, 5.0, 0.9999999992407866),
            (2.0, 10.0, 0.07338803477074037),
            (12.0, 998.0, 4.362269491888048e-31),
            (-3.5, 3.0, 0.039481037619282774),
        ] {
            assert_relative_eq!(t_two_sided_p(t, df).unwrap(), p, max_relative = 1e-12);
        }
        assert_eq!(t_two_sided_p(f64::INFINITY, 4.0).unwrap(), 0.0);
    }
}

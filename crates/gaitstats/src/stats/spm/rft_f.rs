//! Random field theory for a 1D F field (and a T² field through its F
//! transform), as `rft1d` (spm1d 0.4.55, `rft1d.prob.rft` after SPM's
//! `spm_P_RF.m`) computes it for one field, with the Bonferroni comparison spm1d's
//! inference enables.
//!
//! For an F field with `(k, v)` degrees of freedom the EC densities are
//! `ρ0 = 1 − F_{k,v}(z)` and
//! `ρ1 = sqrt(4 ln 2 / 2π) · Γ((v + k − 1)/2)/(Γ(v/2) Γ(k/2)) · √2 · (kz/v)^((k − 1)/2)
//! · (1 + kz/v)^(−(v + k − 2)/2)` (Worsley et al. 1996), each at least ε; below
//! z = 0 they are `(1, ∞)` as rft1d bypasses them. A T² field of `(p, m)` is the F
//! field of `(p, m − p + 1)` at `z (m − p + 1)/(p m)`. The expected number of
//! upcrossings, the resels per upcrossing, the Poisson clumping heuristic and the
//! Bonferroni and 0D floors are those of the t field ([`super::rft`]).
//!
//! A χ² field of `(·, v)` degrees of freedom (spm1d's `SPM_X2`, the normality test's
//! K²) has `ρ0 = 1 − χ²_v(z)` and `ρ1 = sqrt(4 ln 2 / 2π) · z^((v − 1)/2) e^(−z/2) /
//! (Γ(v/2) 2^((v − 2)/2))` (`rft1d.prob.ec_density_X2`), its pointwise tail that of
//! χ²_v.

use std::f64::consts::{LN_2, PI};

use statrs::function::beta::checked_beta_reg;
use statrs::function::gamma::{checked_gamma_lr, checked_gamma_ur, ln_gamma};

use super::rft::poisson_cdf;
use super::rft_field::FieldStat;
use crate::stats::outcome::NotComputable;

const EPS: f64 = f64::EPSILON;

const NUMERICAL: NotComputable = NotComputable::Numerical {
    detail: "incomplete beta function (F distribution)",
};

/// The F distribution's CDF and upper tail at `z`, each from the incomplete beta
/// function on its own side (so a small tail is never `1 − (1 − p)`).
pub(crate) fn f_cdf_sf(z: f64, k: f64, v: f64) -> Result<(f64, f64), NotComputable> {
    if z <= 0.0 {
        return Ok((0.0, 1.0));
    }
    if z.is_infinite() {
        return Ok((1.0, 0.0));
    }
    let x = k * z / (k * z + v);
    let cdf = checked_beta_reg(k / 2.0, v / 2.0, x).map_err(|_| NUMERICAL)?;
    let sf = checked_beta_reg(v / 2.0, k / 2.0, v / (k * z + v)).map_err(|_| NUMERICAL)?;
    Ok((cdf, sf))
}

/// The χ² distribution's CDF and upper tail at `z` with `v` degrees of freedom.
fn chi2_cdf_sf(z: f64, v: f64) -> Result<(f64, f64), NotComputable> {
    if z <= 0.0 {
        return Ok((0.0, 1.0));
    }
    if z.is_infinite() {
        return Ok((1.0, 0.0));
    }
    let err = |_| NotComputable::Numerical {
        detail: "incomplete gamma function (chi-squared distribution)",
    };
    Ok((
        checked_gamma_lr(v / 2.0, z / 2.0).map_err(err)?,
        checked_gamma_ur(v / 2.0, z / 2.0).map_err(err)?,
    ))
}

/// The χ² field's EC densities (`rft1d.prob.ec_density_X2`, each at least ε).
fn chi2_ec_density(z: f64, v: f64) -> Result<Option<[f64; 2]>, NotComputable> {
    if z < 0.0 {
        return Ok(None);
    }
    let a = 4.0 * LN_2 / (2.0 * PI);
    let b =
        z.powf(0.5 * (v - 1.0)) * (-0.5 * z - ln_gamma(0.5 * v)).exp() / 2f64.powf(0.5 * (v - 2.0));
    let (cdf, _) = chi2_cdf_sf(z, v)?;
    Ok(Some([(1.0 - cdf).max(EPS), (a.sqrt() * b).max(EPS)]))
}

/// The field's statistic as an F height and F degrees of freedom (χ²: unchanged).
fn as_f(stat: FieldStat, z: f64, df: [f64; 2]) -> (f64, [f64; 2]) {
    match stat {
        FieldStat::F | FieldStat::X2 => (z, df),
        FieldStat::T2 => {
            let (p, m) = (df[0], df[1]);
            (z * (m - p + 1.0) / (p * m), [p, m - p + 1.0])
        }
    }
}

/// Upper tail `P(Z > z)` of the field's pointwise distribution.
pub(crate) fn sf(stat: FieldStat, z: f64, df: [f64; 2]) -> Result<f64, NotComputable> {
    if stat == FieldStat::X2 {
        return Ok(chi2_cdf_sf(z, df[1])?.1);
    }
    let (zf, d) = as_f(stat, z, df);
    Ok(f_cdf_sf(zf, d[0].max(1.0), d[1])?.1)
}

/// The EC densities `[ρ0, ρ1]`; `None` below 0 (rft1d's `(1, ∞)`).
fn ec_density(stat: FieldStat, z: f64, df: [f64; 2]) -> Result<Option<[f64; 2]>, NotComputable> {
    if stat == FieldStat::X2 {
        return chi2_ec_density(z, df[1]);
    }
    let (z, [k, v]) = as_f(stat, z, df);
    if z < 0.0 {
        return Ok(None);
    }
    let k = k.max(1.0);
    let a = 4.0 * LN_2 / (2.0 * PI);
    let b = ln_gamma(v / 2.0) + ln_gamma(k / 2.0);
    let (cdf, _) = f_cdf_sf(z, k, v)?;
    let rho0 = 1.0 - cdf;
    let rho1 = a.sqrt()
        * (ln_gamma((v + k - 1.0) / 2.0) - b).exp()
        * 2f64.sqrt()
        * (k * z / v).powf(0.5 * (k - 1.0))
        * (1.0 + k * z / v).powf(-0.5 * (v + k - 2.0));
    Ok(Some([rho0.max(EPS), rho1.max(EPS)]))
}

/// `P(c or more clusters of extent ≥ k resels above z)` for one field of resel
/// counts `resels` and `nodes` nodes (`rft1d.prob.rft(c, k, STAT, z, df, R, Q=nodes)`).
pub(crate) fn rft_p(
    stat: FieldStat,
    c: u32,
    k: f64,
    z: f64,
    df: [f64; 2],
    resels: [f64; 2],
    nodes: usize,
) -> Result<f64, NotComputable> {
    let r = if resels[1] == 0.0 {
        [resels[0], EPS]
    } else {
        resels
    };
    let mut p = match ec_density(stat, z, df)? {
        // rft1d's (1, ∞) densities: E[c] = ∞, E[k] = 0 → p = 1.
        None => 1.0,
        Some(ec) => {
            let em = [r[0] * ec[0], r[1] * ec[1]];
            let en = ec[0] * r[1];
            let expected_c = em[0] + em[1];
            let expected_k = en / em[1];
            let p_k = if k == 0.0 {
                1.0
            } else {
                let beta = (0.5 * PI.sqrt() / expected_k).powi(2);
                (-beta * k * k).exp()
            };
            if p_k == 0.0 {
                0.0
            } else {
                1.0 - poisson_cdf(c - 1, (expected_c + EPS) * p_k)
            }
        }
    };
    if c == 1 && k == 0.0 {
        let s = sf(stat, z, df)?;
        p = p.min((nodes as f64 * s).min(1.0));
        let p0 = s.min(1.0);
        if p0 > p {
            p = p0;
        }
    }
    Ok(p)
}

/// The critical threshold: the height whose field-maximum probability equals
/// `alpha` (spm1d minimises `(P − α)²` with Nelder–Mead, `xtol = 1e-9`; this
/// bisects `P(z) = α` to the last bit).
pub(crate) fn threshold(
    stat: FieldStat,
    alpha: f64,
    df: [f64; 2],
    resels: [f64; 2],
    nodes: usize,
) -> Result<f64, NotComputable> {
    let f = |z: f64| rft_p(stat, 1, 0.0, z, df, resels, nodes).map(|p| p - alpha);
    let mut lo = 0.0_f64;
    let mut hi = 1.0_f64;
    if f(lo)? <= 0.0 {
        return Ok(0.0);
    }
    while f(hi)? > 0.0 {
        lo = hi;
        hi *= 2.0;
        if hi > 1e12 {
            return Err(NotComputable::Numerical {
                detail: "RFT threshold did not bracket",
            });
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid)? > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn f_tails_are_scipys() {
        // scipy.stats.f.sf(3.5, 2, 27) = 0.04450875394640024 (scipy 1.17.1)
        let (cdf, sf) = f_cdf_sf(3.5, 2.0, 27.0).unwrap();
        assert_relative_eq!(cdf + sf, 1.0, max_relative = 1e-14);
        assert_relative_eq!(sf, 0.044_508_753_946_400_24, max_relative = 1e-9);
    }

    #[test]
    fn threshold_solves_the_field_maximum() {
        let r = [1.0, 10.0];
        let z = threshold(FieldStat::F, 0.05, [2.0, 27.0], r, 101).unwrap();
        assert_relative_eq!(
            rft_p(FieldStat::F, 1, 0.0, z, [2.0, 27.0], r, 101).unwrap(),
            0.05,
            max_relative = 1e-12
        );
    }
}

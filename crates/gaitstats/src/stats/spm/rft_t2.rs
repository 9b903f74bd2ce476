//! Random field theory for a 1D Hotelling's T² field, as spm1d 0.4's `rft1d` computes
//! it (`rft1d.T2`, `rft1d.prob.rft` with `STAT = "T2"`): the T² field of `p`
//! variables and `m` error degrees of freedom is read as the F field of
//! `(p, m − p + 1)` degrees of freedom at height `z·(m − p + 1)/(p·m)` (the exact
//! pointwise relation between T² and F), whose EC densities are Worsley's (1994):
//!
//! `ρ0 = 1 − F_{k,v}(f)`,
//! `ρ1 = sqrt(4 ln 2 / 2π) · Γ((v + k − 1)/2) / (Γ(v/2) Γ(k/2)) · √2 · (k f/v)^((k − 1)/2) · (1 + k f/v)^(−(v + k − 2)/2)`,
//!
//! each at least machine epsilon (spm12's rule). The cluster and field-maximum
//! probabilities follow the same Poisson clumping heuristic as the t field
//! ([`super::rft`]), with spm1d's Bonferroni comparison over the nodes
//! (`withBonf=True`, the F survival of the transformed height) and the 0D floor.
//! T² is one-tailed: large values only.

use std::f64::consts::{LN_2, PI};

use statrs::distribution::{ContinuousCDF, FisherSnedecor};
use statrs::function::gamma::ln_gamma;

use super::super::outcome::NotComputable;

const EPS: f64 = f64::EPSILON;

/// The F field's degrees of freedom and the factor from T² to F, for `df = [p, m]`.
fn as_f(df: [f64; 2]) -> (f64, f64, f64) {
    let [p, m] = df;
    (p, m - p + 1.0, (m - p + 1.0) / (p * m))
}

fn f_dist(k: f64, v: f64) -> Result<FisherSnedecor, NotComputable> {
    FisherSnedecor::new(k.max(1.0), v).map_err(|_| NotComputable::Numerical {
        detail: "F distribution of the T² field (degrees of freedom)",
    })
}

/// Upper tail `P(T² > z)` of Hotelling's T² with `df = [p, m]` (via F).
pub(crate) fn t2_sf(z: f64, df: [f64; 2]) -> Result<f64, NotComputable> {
    let (k, v, c) = as_f(df);
    let f = z * c;
    if f <= 0.0 {
        return Ok(1.0);
    }
    Ok(f_dist(k, v)?.sf(f))
}

/// The EC densities of the F field at F height `f` (spm1d's `ec_density_F`).
fn ec_density_f(f: f64, k: f64, v: f64) -> Result<[f64; 2], NotComputable> {
    if f < 0.0 {
        return Ok([1.0, f64::INFINITY]);
    }
    let k = k.max(1.0);
    let rho0 = 1.0 - f_dist(k, v)?.cdf(f);
    let a = 4.0 * LN_2 / (2.0 * PI);
    let b = ln_gamma(v / 2.0) + ln_gamma(k / 2.0);
    let rho1 = a.sqrt()
        * (ln_gamma((v + k - 1.0) / 2.0) - b).exp()
        * 2f64.sqrt()
        * (k * f / v).powf(0.5 * (k - 1.0))
        * (1.0 + k * f / v).powf(-0.5 * (v + k - 2.0));
    Ok([rho0.max(EPS), rho1.max(EPS)])
}

/// `P(c or more clusters of extent ≥ k resels above z)` for one T² field of resel
/// counts `resels` and `nodes` nodes; `df = [p, m]`.
pub(crate) fn rft_p(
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
    let (kf, vf, scale) = as_f(df);
    let ec = ec_density_f(z * scale, kf, vf)?;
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
    let mut p = if p_k == 0.0 {
        0.0
    } else {
        1.0 - poisson_cdf(c - 1, (expected_c + EPS) * p_k)
    };
    if c == 1 && k == 0.0 {
        let sf = t2_sf(z, df)?;
        p = p.min((nodes as f64 * sf).min(1.0));
        let p0 = sf.min(1.0);
        if p0 > p {
            p = p0;
        }
    }
    Ok(p)
}

/// Poisson CDF `P(N ≤ a)` with mean `b`; 0 for `b ≤ 0` (spm8's convention).
fn poisson_cdf(a: u32, b: f64) -> f64 {
    if b <= 0.0 {
        return 0.0;
    }
    let mut term = (-b).exp();
    let mut sum = term;
    for i in 1..=a {
        term *= b / i as f64;
        sum += term;
    }
    sum
}

/// The critical threshold T²*: the height whose field-maximum probability equals
/// `alpha`, by bisection (spm1d minimises `(P − α)²` with Nelder–Mead, `xtol =
/// 1e-9`; the two agree to about 1e-9 relative).
pub(crate) fn threshold(
    alpha: f64,
    df: [f64; 2],
    resels: [f64; 2],
    nodes: usize,
) -> Result<f64, NotComputable> {
    let f = |z: f64| rft_p(1, 0.0, z, df, resels, nodes).map(|p| p - alpha);
    let mut lo = 0.0_f64;
    let mut hi = 1.0_f64;
    if f(lo)? <= 0.0 {
        return Ok(0.0);
    }
    while f(hi)? > 0.0 {
        lo = hi;
        hi *= 2.0;
        if hi > 1e15 {
            return Err(NotComputable::Numerical {
                detail: "RFT threshold of the T² field did not bracket",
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
    fn threshold_solves_the_field_maximum() {
        let (df, r) = ([2.0, 14.0], [1.0, 8.0]);
        let z = threshold(0.05, df, r, 101).unwrap();
        assert_relative_eq!(
            rft_p(1, 0.0, z, df, r, 101).unwrap(),
            0.05,
            max_relative = 1e-12
        );
        // Above the 0D critical T² (scipy: f.isf(0.05, 2, 13) · 2·14/13 = 8.3274).
        assert!(z > 8.3, "{z}");
    }
}

//! Random field theory for a 1D Student-t field: the expected Euler characteristic,
//! the critical threshold t* and cluster-level p-values, as spm1d 0.4's `rft1d`
//! (after `spm_P_RF.m` of SPM8/12) computes them for one field (no conjunction),
//! with the Bonferroni comparison spm1d's `inference` enables (`withBonf=True`).
//!
//! For a field of resel counts `R = (R0, R1)` and height `z` with `ν` degrees of
//! freedom the EC densities are `ρ0 = 1 − F_ν(z)` and
//! `ρ1 = sqrt(4 ln 2)/(2π) · (1 + z²/ν)^((1 − ν)/2)` (Worsley et al. 1996), each at
//! least machine epsilon. The expected number of upcrossings is
//! `E[c] = R0 ρ0 + R1 ρ1` and the expected resels per upcrossing `E[k] = ρ0/ρ1`.
//! The probability of `c` or more clusters of at least `k` resels above `z`
//! follows the Poisson clumping heuristic: `p_k = exp(−(Γ(3/2)/E[k])² k²)`,
//! `P = 1 − Poisson_cdf(c − 1; (E[c] + ε) p_k)`.

use std::f64::consts::{LN_2, PI};

use super::super::dist::t_two_sided_p;
use super::super::outcome::NotComputable;

const EPS: f64 = f64::EPSILON;

/// Upper tail `P(T > z)` of Student's t.
pub(crate) fn t_sf(z: f64, df: f64) -> Result<f64, NotComputable> {
    let two = t_two_sided_p(z, df)?;
    Ok(if z >= 0.0 { 0.5 * two } else { 1.0 - 0.5 * two })
}

/// The two EC densities `[ρ0, ρ1]` at height `z`, each at least ε (spm12's rule).
fn ec_density(z: f64, df: f64) -> Result<[f64; 2], NotComputable> {
    // spm1d forms ρ0 as 1 − cdf: reproduce its rounding.
    let cdf = 1.0 - t_sf(z, df)?;
    let rho0 = 1.0 - cdf;
    let rho1 = (4.0 * LN_2).sqrt() / (2.0 * PI) * (1.0 + z * z / df).powf((1.0 - df) / 2.0);
    Ok([rho0.max(EPS), rho1.max(EPS)])
}

/// `P(c or more clusters of extent ≥ k resels above z)` for one field of resel counts
/// `resels` and `nodes` nodes (the Bonferroni comparison applies to the field
/// maximum, c = 1 and k = 0, as in `rft1d.prob.rft`).
pub(crate) fn rft_p(
    c: u32,
    k: f64,
    z: f64,
    df: f64,
    resels: [f64; 2],
    nodes: usize,
) -> Result<f64, NotComputable> {
    let r = if resels[1] == 0.0 {
        [resels[0], EPS]
    } else {
        resels
    };
    let ec = ec_density(z, df)?;
    let em = [r[0] * ec[0], r[1] * ec[1]];
    let en = ec[0] * r[1];
    let expected_c = em[0] + em[1];
    let expected_k = en / em[1];
    let p_k = if k == 0.0 {
        1.0
    } else {
        // D = 1: β = (Γ(D/2 + 1)/E[k])^(2/D), Γ(3/2) = √π/2.
        let beta = (0.5 * PI.sqrt() / expected_k).powi(2);
        (-beta * k * k).exp()
    };
    let mut p = if p_k == 0.0 {
        0.0
    } else {
        1.0 - poisson_cdf(c - 1, (expected_c + EPS) * p_k)
    };
    if c == 1 && k == 0.0 {
        // Bonferroni over the nodes when less severe, then never below the 0D p.
        let sf = t_sf(z, df)?;
        p = p.min((nodes as f64 * sf).min(1.0));
        let p0 = sf.min(1.0);
        if p0 > p {
            p = p0;
        }
    }
    Ok(p)
}

/// Poisson CDF `P(N ≤ a)` with mean `b`; 0 for `b ≤ 0` (spm8's convention).
pub(crate) fn poisson_cdf(a: u32, b: f64) -> f64 {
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

/// The critical threshold t*: the height whose field-maximum probability
/// `rft_p(1, 0, t*, ..)` equals `alpha` (one tail; pass α/2 for a two-tailed test).
///
/// spm1d minimises `(P(z) − α)²` with Nelder–Mead (`xtol = 1e-9`); this solves
/// `P(z) = α` by bisection to the last bit, so the two agree to about 1e-9.
pub(crate) fn threshold(
    alpha: f64,
    df: f64,
    resels: [f64; 2],
    nodes: usize,
) -> Result<f64, NotComputable> {
    let f = |z: f64| rft_p(1, 0.0, z, df, resels, nodes).map(|p| p - alpha);
    // P is decreasing in z: bracket the root, then bisect.
    let mut lo = 0.0_f64;
    let mut hi = 1.0_f64;
    if f(lo)? <= 0.0 {
        // The 0D p alone is below α at z = 0 only if α ≥ 1/2: threshold 0 or below.
        lo = -1.0;
        while f(lo)? <= 0.0 {
            lo *= 2.0;
            if lo < -1e6 {
                return Err(NotComputable::Numerical {
                    detail: "RFT threshold did not bracket",
                });
            }
        }
        hi = lo / 2.0;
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
    fn rft1d_docstring_values() {
        // rft1d's own docstrings (spm1d 0.4.55, rft1d.prob.RFTCalculator('T', (1,8), 101, 15.0)):
        // expected upcrossings at u = 1.0 is 1.343 and at 4.5 is 0.0223; resels = (1, 100/15).
        let r = [1.0, 100.0 / 15.0];
        let ec = ec_density(1.0, 8.0).unwrap();
        assert_relative_eq!(r[0] * ec[0] + r[1] * ec[1], 1.343, max_relative = 5e-4);
        let ec = ec_density(4.5, 8.0).unwrap();
        assert_relative_eq!(r[0] * ec[0] + r[1] * ec[1], 0.0223, max_relative = 3e-3);
    }

    #[test]
    fn threshold_solves_the_field_maximum() {
        let r = [1.0, 10.0];
        let z = threshold(0.025, 12.0, r, 101).unwrap();
        assert_relative_eq!(
            rft_p(1, 0.0, z, 12.0, r, 101).unwrap(),
            0.025,
            max_relative = 1e-12
        );
        assert!(z > 3.0 && z < 5.0, "{z}");
    }
}

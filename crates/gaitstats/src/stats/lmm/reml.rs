//! The REML criterion of `value ~ factor + (1 | patient)` (and `+ (1 | patient:leg)`)
//! for given relative standard deviations θ, evaluated patient by patient: the
//! covariance of the observations is block-diagonal, one block per patient, so every
//! quantity is a sum over small dense blocks (nalgebra's Cholesky).

use nalgebra::{DMatrix, DVector};

/// The observations of one patient.
pub(super) struct Block {
    /// The values.
    pub(super) y: Vec<f64>,
    /// 1 for an observation of level a of the factor, 0 for b.
    pub(super) x: Vec<f64>,
    /// The leg of each observation, numbered within the patient.
    pub(super) leg: Vec<usize>,
}

/// The sums the criterion needs at one θ: log|V|, X'V⁻¹X, X'V⁻¹y, y'V⁻¹y, where V is
/// the covariance of the observations divided by the residual variance.
pub(super) struct Sums {
    pub(super) log_det_v: f64,
    pub(super) xtvx: [[f64; 2]; 2],
    pub(super) xtvy: [f64; 2],
    pub(super) ytvy: f64,
}

/// The model's data: patients' blocks, the number of observations, and whether the
/// leg-within-patient term is fitted.
pub(super) struct Model {
    pub(super) blocks: Vec<Block>,
    pub(super) n: usize,
    pub(super) leg_term: bool,
}

/// Fixed effects: intercept and factor.
pub(super) const P: usize = 2;

impl Model {
    /// The number of variance parameters θ (1 or 2).
    pub(super) fn k(&self) -> usize {
        if self.leg_term {
            2
        } else {
            1
        }
    }

    /// The sums at θ = (θ_patient[, θ_leg]); `None` when a block is not positive
    /// definite (cannot happen for real θ: V = I + non-negative terms).
    pub(super) fn sums(&self, theta: &[f64]) -> Option<Sums> {
        let tp = theta[0] * theta[0];
        let tl = if self.leg_term {
            theta[1] * theta[1]
        } else {
            0.0
        };
        let mut s = Sums {
            log_det_v: 0.0,
            xtvx: [[0.0; 2]; 2],
            xtvy: [0.0; 2],
            ytvy: 0.0,
        };
        for b in &self.blocks {
            let m = b.y.len();
            let v = DMatrix::from_fn(m, m, |i, j| {
                let mut e = tp;
                if b.leg[i] == b.leg[j] {
                    e += tl;
                }
                if i == j {
                    e += 1.0;
                }
                e
            });
            let chol = v.cholesky()?;
            s.log_det_v += 2.0
                * chol
                    .l_dirty()
                    .diagonal()
                    .iter()
                    .map(|d| d.ln())
                    .sum::<f64>();
            let rhs = DMatrix::from_fn(m, 3, |i, c| match c {
                0 => 1.0,
                1 => b.x[i],
                _ => b.y[i],
            });
            let sol = chol.solve(&rhs);
            let col = |c: usize| DVector::from_fn(m, |i, _| rhs[(i, c)]);
            let (one, x, y) = (col(0), col(1), col(2));
            let (s1, sx, sy) = (sol.column(0), sol.column(1), sol.column(2));
            s.xtvx[0][0] += one.dot(&s1);
            s.xtvx[0][1] += one.dot(&sx);
            s.xtvx[1][1] += x.dot(&sx);
            s.xtvy[0] += one.dot(&sy);
            s.xtvy[1] += x.dot(&sy);
            s.ytvy += y.dot(&sy);
        }
        s.xtvx[1][0] = s.xtvx[0][1];
        Some(s)
    }
}

impl Sums {
    fn det(&self) -> f64 {
        self.xtvx[0][0] * self.xtvx[1][1] - self.xtvx[0][1] * self.xtvx[1][0]
    }

    /// The GLS estimate β = (X'V⁻¹X)⁻¹X'V⁻¹y: (intercept, factor effect a − b).
    pub(super) fn beta(&self) -> [f64; 2] {
        let d = self.det();
        let [[a, b], [c, e]] = self.xtvx;
        [
            (e * self.xtvy[0] - b * self.xtvy[1]) / d,
            (-c * self.xtvy[0] + a * self.xtvy[1]) / d,
        ]
    }

    /// The penalised residual sum of squares r² = y'V⁻¹y − β'X'V⁻¹y.
    pub(super) fn r2(&self) -> f64 {
        let beta = self.beta();
        self.ytvy - beta[0] * self.xtvy[0] - beta[1] * self.xtvy[1]
    }

    /// The factor's element of (X'V⁻¹X)⁻¹ (its variance divided by σ²).
    pub(super) fn inv_11(&self) -> f64 {
        self.xtvx[0][0] / self.det()
    }

    /// The REML deviance with σ² profiled out (lme4's criterion):
    /// log|V| + log|X'V⁻¹X| + (n − p)(1 + ln(2π r²/(n − p))).
    pub(super) fn profiled(&self, n: usize) -> f64 {
        let dof = (n - P) as f64;
        self.log_det_v
            + self.det().ln()
            + dof * (1.0 + (2.0 * std::f64::consts::PI * self.r2() / dof).ln())
    }

    /// The REML deviance at a given residual SD σ (lmerTest's `devfun_vp`):
    /// log|V| + log|X'V⁻¹X| + r²/σ² + (n − p) ln(2πσ²).
    pub(super) fn at_sigma(&self, n: usize, sigma: f64) -> f64 {
        let s2 = sigma * sigma;
        self.log_det_v
            + self.det().ln()
            + self.r2() / s2
            + (n - P) as f64 * (2.0 * std::f64::consts::PI * s2).ln()
    }
}

//! The Kutta–Merson stepper: 4th order, and its error estimate tracks the error.

use triceps_sim::error::SimError;
use triceps_sim::integrate::{KuttaMerson, OdeSystem};

/// y′ = λ·y with the exact solution y₀·e^{λt}.
struct Linear(f64);
impl OdeSystem for Linear {
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        dy[0] = self.0 * y[0];
        Ok(())
    }
}

/// y′ = cos t (non-autonomous), exact y = sin t.
struct Forced;
impl OdeSystem for Forced {
    fn derivative(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        dy[0] = t.cos();
        Ok(())
    }
}

fn global_error<S: OdeSystem>(sys: &mut S, exact: impl Fn(f64) -> f64, n: usize) -> f64 {
    let mut km = KuttaMerson::new(1);
    let h = 1.0 / n as f64;
    let mut y = vec![exact(0.0)];
    let (mut y1, mut e) = (vec![0.0], vec![0.0]);
    for i in 0..n {
        km.step(sys, i as f64 * h, &y, h, &mut y1, &mut e).unwrap();
        y.copy_from_slice(&y1);
    }
    (y[0] - exact(1.0)).abs()
}

#[test]
fn global_error_shrinks_at_fourth_order() {
    // Halving h divides the global error by 2⁴ = 16 (within 10 %).
    let linear = |n| global_error(&mut Linear(-2.0), |t| (-2.0 * t).exp(), n);
    let forced = |n| global_error(&mut Forced, f64::sin, n);
    for (name, e1, e2) in [
        ("linear", linear(20), linear(40)),
        ("forced", forced(20), forced(40)),
    ] {
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.4, "{name}: observed order {order}");
    }
}

#[test]
fn error_estimate_bounds_the_local_error() {
    // Merson's estimate is exact to leading order for linear problems: it must be
    // within a factor 5 of the true one-step error (and not zero).
    let mut km = KuttaMerson::new(1);
    for h in [0.05, 0.1, 0.2] {
        let (mut y1, mut e) = (vec![0.0], vec![0.0]);
        km.step(&mut Linear(-1.0), 0.0, &[1.0], h, &mut y1, &mut e)
            .unwrap();
        let true_err = (y1[0] - (-h).exp()).abs();
        let est = e[0].abs();
        assert!(
            est > true_err / 5.0 && est < true_err * 5.0 + 1e-15,
            "h {h}: est {est} true {true_err}"
        );
    }
}

//! The Kutta–Merson integrator (stepper) and its adaptive driver.
//!
//! Stepper and driver are apart: [`KuttaMerson::step`] advances one step and returns
//! an error estimate; [`integrate`] owns step-size control, the step limits and the
//! stop condition, and returns why it stopped as data ([`StopReason`]).
//!
//! Kutta–Merson (Merson 1957; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4):
//!
//! ```text
//! k1 = f(t, y)
//! k2 = f(t + h/3, y + h/3·k1)
//! k3 = f(t + h/3, y + h/6·(k1 + k2))
//! k4 = f(t + h/2, y + h/8·(k1 + 3k3))
//! k5 = f(t + h,   y + h/2·(k1 − 3k3 + 4k4))
//! y₁ = y + h/6·(k1 + 4k4 + k5)                   (4th order)
//! err = h/30·(2k1 − 9k3 + 8k4 − k5)
//! ```
//!
//! A step is accepted when `r = max_i |err_i| / (tol·(1 + max(|y_i|, |y₁_i|))) ≤ 1`;
//! the next step is `h·clamp(0.95·r_n^(−0.14)·r_{n−1}^(0.08), 0.2, 5)` (PI control, not
//! growing right after a rejection); a rejected step is retried with
//! `h·max(0.9·r^(−1/5), 0.1)`.

use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// A first-order system y′ = f(t, y).
pub trait OdeSystem {
    /// Evaluate f(t, y) into `dy`.
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError>;
    /// Project an accepted state back onto its manifold (unit quaternions).
    fn project(&mut self, _y: &mut [f64]) {}
}

/// A scalar event function g(t, y); the driver stops where it first falls to ≤ 0,
/// the crossing located within the step.
pub trait Event {
    /// The event function's value.
    fn value(&mut self, t: f64, y: &[f64]) -> f64;
    /// Called with every accepted state (to latch sub-events).
    fn accept(&mut self, _t: f64, _y: &[f64]) {}
}

/// Sees the start state, every accepted step and the final state.
pub trait Observer {
    /// Called with time `t` (s) and state `y` at the start, after every accepted step
    /// and at the end.
    fn observe(&mut self, t: f64, y: &[f64]);
}

/// An observer that does nothing.
pub struct NoObserver;
impl Observer for NoObserver {
    fn observe(&mut self, _t: f64, _y: &[f64]) {}
}

/// An event that never fires.
pub struct NoEvent;
impl Event for NoEvent {
    fn value(&mut self, _t: f64, _y: &[f64]) -> f64 {
        1.0
    }
}

/// Step-size control and limits of the driver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepControl {
    /// Error tolerance per step (absolute and relative).
    pub tolerance: f64,
    /// First trial step (s).
    pub initial_step: f64,
    /// Largest step (s).
    pub max_step: f64,
    /// Smallest step before giving up (s).
    pub min_step: f64,
    /// End time (s).
    pub t_max: f64,
    /// Accepted-step limit.
    pub max_steps: u64,
}

/// Why the driver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The event function crossed zero (the muscle recoiled).
    Recoiled,
    /// `t_max` was reached first.
    TimeLimit,
    /// The step fell below `min_step`.
    StepTooSmall,
    /// `max_steps` accepted steps were taken.
    StepLimit,
}

/// Work done by the driver.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Evaluations of f (including those of the event location).
    pub function_evaluations: u64,
    /// Smallest accepted step (s).
    pub min_step_s: f64,
    /// Largest accepted step (s).
    pub max_step_s: f64,
}

/// The driver's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Integration {
    /// Why the driver stopped.
    pub reason: StopReason,
    /// Final time (s).
    pub t: f64,
    /// Final state.
    pub y: Vec<f64>,
    /// Steps taken, rejected and evaluations spent.
    pub stats: IntegrationStats,
}

/// The Kutta–Merson stepper with its stage buffers.
#[derive(Debug, Clone)]
pub struct KuttaMerson {
    k: [Vec<f64>; 5],
    tmp: Vec<f64>,
    /// Evaluations of f so far.
    pub evaluations: u64,
}

impl KuttaMerson {
    /// A stepper for systems of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            evaluations: 0,
        }
    }

    /// One step of size `h` from (t, y): the new state into `y1`, the error estimate
    /// into `err`.
    pub fn step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: f64,
        y1: &mut [f64],
        err: &mut [f64],
    ) -> Result<(), SimError> {
        self.step_from(sys, t, y, h, y1, err, false)
    }

    /// [`KuttaMerson::step`]; with `reuse_k1` the first stage is taken from the
    /// previous call, which must have started from the same (t, y) (a retried or
    /// shortened step: same result, one evaluation fewer).
    #[allow(clippy::too_many_arguments)]
    pub fn step_from<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: f64,
        y1: &mut [f64],
        err: &mut [f64],
        reuse_k1: bool,
    ) -> Result<(), SimError> {
        let n = y.len();
        let [k1, k2, k3, k4, k5] = &mut self.k;
        let tmp = &mut self.tmp;
        if !reuse_k1 {
            sys.derivative(t, y, k1)?;
            self.evaluations += 1;
        }
        for i in 0..n {
            tmp[i] = y[i] + h / 3.0 * k1[i];
        }
        sys.derivative(t + h / 3.0, tmp, k2)?;
        for i in 0..n {
            tmp[i] = y[i] + h / 6.0 * (k1[i] + k2[i]);
        }
        sys.derivative(t + h / 3.0, tmp, k3)?;
        for i in 0..n {
            tmp[i] = y[i] + h / 8.0 * (k1[i] + 3.0 * k3[i]);
        }
        sys.derivative(t + h / 2.0, tmp, k4)?;
        for i in 0..n {
            tmp[i] = y[i] + h / 2.0 * (k1[i] - 3.0 * k3[i] + 4.0 * k4[i]);
        }
        sys.derivative(t + h, tmp, k5)?;
        for i in 0..n {
            y1[i] = y[i] + h / 6.0 * (k1[i] + 4.0 * k4[i] + k5[i]);
            err[i] = h / 30.0 * (2.0 * k1[i] - 9.0 * k3[i] + 8.0 * k4[i] - k5[i]);
        }
        self.evaluations += 4;
        Ok(())
    }
}

/// Safety factor of the step-size choice.
const SAFETY: f64 = 0.9;
/// Exponent base of the error ratio: the estimate is treated as O(h⁵).
const ERROR_ORDER: f64 = 5.0;
/// Proportional–integral step control (Gustafsson 1991; Hairer & Wanner, *Solving
/// ODEs II*, §IV.2): after an accepted step `h·PI_SAFETY·r_n^(−α)·r_{n−1}^(β)` with
/// α = 0.7/5, β = 0.4/5, which damps the accept/reject cycling of a step size held at
/// the stability limit of stiff contact (a pure `r^(−1/5)` controller oscillates there:
/// 22 % of the default sweep's steps were rejected, 2 % with this one). A step after a
/// rejection does not grow.
const PI_ALPHA: f64 = 0.7 / ERROR_ORDER;
const PI_BETA: f64 = 0.4 / ERROR_ORDER;
/// Safety factor of the PI step choice (0.90, 0.93, 0.95, 0.97, 1.0 tried on the
/// equinus sweep: 322, 309, 300, 297, 326 thousand evaluations; 0.95 keeps a margin).
const PI_SAFETY: f64 = 0.95;

fn error_ratio(tol: f64, y: &[f64], y1: &[f64], err: &[f64]) -> f64 {
    let mut r: f64 = 0.0;
    for i in 0..y.len() {
        let scale = tol * (1.0 + y[i].abs().max(y1[i].abs()));
        r = r.max(err[i].abs() / scale);
    }
    r
}

/// Integrate from (t0, y0) under `control` until `event` crosses zero or a limit
/// is met. The event crossing is located by re-stepping from the last accepted state
/// (Illinois false position on the step length) to 1e-12 s.
pub fn integrate<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    control: &StepControl,
    event: &mut dyn Event,
    observer: &mut dyn Observer,
) -> Result<Integration, SimError> {
    /// Time resolution of the event location (s).
    const EVENT_TIME_TOLERANCE_S: f64 = 1e-12;
    /// Iteration cap of the event location.
    const EVENT_MAX_ITERATIONS: usize = 60;

    let n = y0.len();
    let mut stepper = KuttaMerson::new(n);
    let mut y = y0.to_vec();
    sys.project(&mut y);
    let mut y1 = vec![0.0; n];
    let mut err = vec![0.0; n];
    let mut t = t0;
    let mut h = control.initial_step.min(control.max_step);
    let mut stats = IntegrationStats {
        min_step_s: f64::INFINITY,
        ..Default::default()
    };
    observer.observe(t, &y);
    let mut g0 = event.value(t, &y);
    // k1 = f(t, y) is still in the stepper after a rejected or re-located step.
    let mut k1_current = false;
    // The previous accepted step's error ratio (PI control) and whether the step
    // being tried follows a rejection (then it may not grow).
    let mut prev_ratio: f64 = 1.0;
    let mut after_reject = false;
    let finish = |reason, t, y: Vec<f64>, stepper: &KuttaMerson, mut stats: IntegrationStats| {
        stats.function_evaluations = stepper.evaluations;
        if !stats.min_step_s.is_finite() {
            stats.min_step_s = 0.0;
        }
        Ok(Integration {
            reason,
            t,
            y,
            stats,
        })
    };
    loop {
        if t >= control.t_max {
            return finish(StopReason::TimeLimit, t, y, &stepper, stats);
        }
        if stats.steps >= control.max_steps {
            return finish(StopReason::StepLimit, t, y, &stepper, stats);
        }
        // A few thousand steps a second: polled every 64 steps, a stop is seen in ms.
        if stats.steps % 64 == 0 && gait_core::cancel::requested() {
            return Err(SimError::Cancelled { time_s: t });
        }
        let last = t + h >= control.t_max;
        if last {
            h = control.t_max - t;
        }
        stepper.step_from(sys, t, &y, h, &mut y1, &mut err, k1_current)?;
        k1_current = true;
        let ratio = error_ratio(control.tolerance, &y, &y1, &err);
        if !ratio.is_finite() {
            h *= 0.1;
            after_reject = true;
            stats.rejected_steps += 1;
            if h < control.min_step {
                return finish(StopReason::StepTooSmall, t, y, &stepper, stats);
            }
            continue;
        }
        if ratio > 1.0 {
            stats.rejected_steps += 1;
            after_reject = true;
            h *= (SAFETY * ratio.powf(-1.0 / ERROR_ORDER)).max(0.1);
            if h < control.min_step {
                return finish(StopReason::StepTooSmall, t, y, &stepper, stats);
            }
            continue;
        }
        sys.project(&mut y1);
        let t1 = if last { control.t_max } else { t + h };
        let g1 = event.value(t1, &y1);
        stats.steps += 1;
        stats.min_step_s = stats.min_step_s.min(h);
        stats.max_step_s = stats.max_step_s.max(h);
        if g0 > 0.0 && g1 <= 0.0 {
            // Locate the crossing: find hs in (0, h] with g(step(y, hs)) = 0.
            let (mut a, mut ga) = (0.0_f64, g0);
            let (mut b, mut gb) = (h, g1);
            let mut side = 0i8;
            let mut ys = y1.clone();
            let mut es = vec![0.0; n];
            let mut hs = b;
            for _ in 0..EVENT_MAX_ITERATIONS {
                if b - a <= EVENT_TIME_TOLERANCE_S {
                    break;
                }
                hs = (a * gb - b * ga) / (gb - ga);
                if !(hs > a && hs < b) {
                    hs = 0.5 * (a + b);
                }
                stepper.step_from(sys, t, &y, hs, &mut ys, &mut es, true)?;
                sys.project(&mut ys);
                let gs = event.value(t + hs, &ys);
                if gs <= 0.0 {
                    b = hs;
                    gb = gs;
                    if side == -1 {
                        ga *= 0.5;
                    }
                    side = -1;
                } else {
                    a = hs;
                    ga = gs;
                    if side == 1 {
                        gb *= 0.5;
                    }
                    side = 1;
                }
            }
            // Report the bracketing state at or just past the crossing (g ≤ 0).
            if hs != b {
                stepper.step_from(sys, t, &y, b, &mut ys, &mut es, true)?;
                sys.project(&mut ys);
            }
            let te = t + b;
            observer.observe(te, &ys);
            return finish(StopReason::Recoiled, te, ys, &stepper, stats);
        }
        event.accept(t1, &y1);
        std::mem::swap(&mut y, &mut y1);
        t = t1;
        g0 = g1;
        observer.observe(t, &y);
        k1_current = false;
        let r = ratio.max(1e-10);
        let mut factor = (PI_SAFETY * r.powf(-PI_ALPHA) * prev_ratio.powf(PI_BETA)).clamp(0.2, 5.0);
        if after_reject {
            factor = factor.min(1.0);
        }
        prev_ratio = r;
        after_reject = false;
        h *= factor;
        h = h.min(control.max_step);
    }
}

//! The curve model: a leg's curve of each variable over the gait cycle is
//!
//! ```text
//! x(t) = m + a·(N(w(t)) − m)          normal curve N (Schwartz 2008, free speed), its
//!                                     cycle mean m, range-of-motion scale a (per leg),
//!                                     time-warped so that its foot off (60 %) lands on
//!                                     the trial's foot off
//!      + o + D(t)                     static offset o and group deviation D (equinus,
//!                                     crouch), per leg
//!      + Σₖ (cₖ cos 2πkt/100 + sₖ sin 2πkt/100)   smooth per-leg shape, k = 1..3
//!      + o' + Σₖ (c'ₖ cos … + s'ₖ sin …)         smooth per-trial variation, k = 1..2
//! ```
//!
//! Kinetics (ankle moment N·m/kg, ankle power W/kg) take the same form with the
//! per-leg and per-trial terms multiplied by a foot-contact window, so they vanish in
//! swing as a force plate's would. Every parameter, unit and default is listed in
//! `docs/sample-cohort.md`.

use std::f64::consts::PI;

use chrono::NaiveDate;

use crate::format::{push_fixed, push_uint, rounded};
use crate::normative::Normative;
use crate::{SynthLeg, Var, FOOT_OFF_DECIMALS, VALUE_DECIMALS};

/// Foot off of the normal curves, % of cycle: stance is 60 % of the cycle at
/// self-selected speed (Perry & Burnfield, Gait Analysis, 2nd ed. 2010, ch. 1).
pub(crate) const FOOT_OFF_NORMAL_PCT: f64 = 60.0;

/// Harmonics of the per-leg shape perturbation.
pub(crate) const LEG_HARMONICS: usize = 3;
/// Harmonics of the per-trial perturbation.
pub(crate) const TRIAL_HARMONICS: usize = 2;

/// Early plantarflexor moment per degree of equinus, N·m/kg per deg, peaking at 8 % of
/// the cycle (toe-first contact loads the plantarflexors in loading response).
pub(crate) const EARLY_MOMENT_PER_EQUINUS_DEG: f64 = 0.015;
/// Loss of push-off power per degree of equinus, fraction per deg (floored at
/// [`MIN_POWER_FRACTION`]).
pub(crate) const POWER_LOSS_PER_EQUINUS_DEG: f64 = 0.025;
pub(crate) const MIN_POWER_FRACTION: f64 = 0.35;

/// cos/sin of 2πkt/100 for k = 1..4 and t = 0..100 (the only abscissae ever evaluated).
#[derive(Debug, Clone)]
pub(crate) struct Trig {
    cos: [[f64; 101]; 4],
    sin: [[f64; 101]; 4],
}

impl Trig {
    pub(crate) fn new() -> Self {
        let mut cos = [[0.0; 101]; 4];
        let mut sin = [[0.0; 101]; 4];
        for k in 0..4 {
            for t in 0..=100 {
                let arg = 2.0 * PI * (k + 1) as f64 * t as f64 / 100.0;
                cos[k][t] = arg.cos();
                sin[k][t] = arg.sin();
            }
        }
        Self { cos, sin }
    }
}

/// A constant plus `K` harmonics over the cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Wave<const K: usize> {
    pub(crate) offset: f64,
    pub(crate) cos: [f64; K],
    pub(crate) sin: [f64; K],
}

impl<const K: usize> Default for Wave<K> {
    fn default() -> Self {
        Self {
            offset: 0.0,
            cos: [0.0; K],
            sin: [0.0; K],
        }
    }
}

impl<const K: usize> Wave<K> {
    #[inline]
    fn at(&self, t: usize, trig: &Trig) -> f64 {
        let mut v = self.offset;
        for k in 0..K {
            v += self.cos[k] * trig.cos[k][t] + self.sin[k] * trig.sin[k][t];
        }
        v
    }
}

/// One variable of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VarModel {
    /// Range-of-motion scale of the normal curve (1 = normal).
    pub(crate) amp: f64,
    /// Static offset (`shape.offset`) and smooth shape perturbation.
    pub(crate) shape: Wave<LEG_HARMONICS>,
}

impl Default for VarModel {
    fn default() -> Self {
        Self {
            amp: 1.0,
            shape: Wave::default(),
        }
    }
}

/// A leg's group-specific deviations from normal (Plug-in Gait signs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Deviation {
    /// Equinus E, deg: `ankle_dorsiflexion` lowered by E at initial contact and by
    /// 0.8·E at mid-cycle (E·(0.9 + 0.1·cos 2πt/100)).
    pub(crate) equinus_deg: f64,
    /// Extra knee flexion in stance (crouch), deg, over the stance window.
    pub(crate) crouch_knee_deg: f64,
    /// Loss of peak swing knee flexion (stiff knee), deg, a bump 12 % after foot off.
    pub(crate) swing_knee_loss_deg: f64,
    /// Extra hip flexion, deg: 0.6 of it throughout, all of it in stance.
    pub(crate) crouch_hip_deg: f64,
}

/// One trial of one leg.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TrialModel {
    /// Foot off, % of cycle, already rounded to what is written.
    pub(crate) foot_off_pct: f64,
    /// `cycle_pct` step: 1 (101 samples) or 2 (51 samples).
    pub(crate) step: usize,
    /// Whether the trial has kinetics (a clean force-plate strike).
    pub(crate) kinetics: bool,
    /// Per-trial variation of each variable, in [`Var::ALL`] order.
    pub(crate) noise: [Wave<TRIAL_HARMONICS>; 11],
}

/// Everything needed to evaluate a leg's curves.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegModel {
    pub(crate) vars: [VarModel; 11],
    pub(crate) dev: Deviation,
    pub(crate) trials: Vec<TrialModel>,
}

/// Raised-cosine step from 1 (t ≤ a) to 0 (t ≥ b).
#[inline]
fn step_down(t: f64, a: f64, b: f64) -> f64 {
    if t <= a {
        1.0
    } else if t >= b {
        0.0
    } else {
        0.5 * (1.0 + (PI * (t - a) / (b - a)).cos())
    }
}

/// Raised-cosine bump of height 1 at `c`, zero beyond `c ± h`.
#[inline]
fn bump(t: f64, c: f64, h: f64) -> f64 {
    let d = (t - c).abs();
    if d >= h {
        0.0
    } else {
        0.5 * (1.0 + (PI * d / h).cos())
    }
}

/// Crouch window: 1 in stance, falling over foot off ± 8 %, 0 in mid-swing, rising
/// again from 85 % to 100 % (the knee and hip are flexed again at the next contact).
#[inline]
fn crouch_window(t: f64, fo: f64) -> f64 {
    if t <= fo + 8.0 {
        step_down(t, fo - 8.0, fo + 8.0)
    } else {
        1.0 - step_down(t, 85.0, 100.0)
    }
}

/// Foot-contact window for kinetics: 1 until 4 % before foot off, 0 from 1 % after.
#[inline]
fn contact_window(t: f64, fo: f64) -> f64 {
    step_down(t, fo - 4.0, fo + 1.0)
}

/// Piecewise-linear time warp taking the trial's foot off to the normal curve's.
#[inline]
fn warp(t: f64, fo: f64) -> f64 {
    if t <= fo {
        t * FOOT_OFF_NORMAL_PCT / fo
    } else {
        FOOT_OFF_NORMAL_PCT + (t - fo) * (100.0 - FOOT_OFF_NORMAL_PCT) / (100.0 - fo)
    }
}

impl LegModel {
    /// Number of kinematics rows of the leg.
    pub(crate) fn rows(&self) -> usize {
        self.trials.iter().map(|tr| 100 / tr.step + 1).sum()
    }

    /// Variable `var` of trial `trial` at `t` % (integer 0..=100), unrounded.
    #[inline]
    pub(crate) fn eval(
        &self,
        trial: usize,
        var: Var,
        t: usize,
        norm: &Normative,
        trig: &Trig,
    ) -> f64 {
        let tr = &self.trials[trial];
        let fo = tr.foot_off_pct;
        let tf = t as f64;
        let curve = norm.curve(var);
        let vm = &self.vars[var as usize];
        let u = warp(tf, fo);
        let perturbation = vm.shape.at(t, trig) + tr.noise[var as usize].at(t, trig);
        let d = &self.dev;
        match var {
            Var::AnkleMoment => {
                let w = contact_window(tf, fo);
                vm.amp * curve.at(u)
                    + w * (perturbation
                        + EARLY_MOMENT_PER_EQUINUS_DEG
                            * d.equinus_deg.max(0.0)
                            * bump(tf, 8.0, 8.0))
            }
            Var::AnklePower => {
                let w = contact_window(tf, fo);
                let keep = (1.0 - POWER_LOSS_PER_EQUINUS_DEG * d.equinus_deg.max(0.0))
                    .max(MIN_POWER_FRACTION);
                vm.amp * keep * curve.at(u) + w * perturbation
            }
            _ => {
                let base = curve.cycle_mean + vm.amp * (curve.at(u) - curve.cycle_mean);
                let deviation = match var {
                    Var::AnkleDorsiflexion => -d.equinus_deg * (0.9 + 0.1 * trig.cos[0][t]),
                    Var::KneeFlexion => {
                        d.crouch_knee_deg * crouch_window(tf, fo)
                            - d.swing_knee_loss_deg * bump(tf, fo + 12.0, 12.0)
                    }
                    Var::HipFlexion => d.crouch_hip_deg * (0.6 + 0.4 * crouch_window(tf, fo)),
                    _ => 0.0,
                };
                base + deviation + perturbation
            }
        }
    }

    /// The leg's foot off: the mean over its trials of the written values, % of cycle.
    pub(crate) fn foot_off_pct(&self) -> f64 {
        self.trials.iter().map(|t| t.foot_off_pct).sum::<f64>() / self.trials.len() as f64
    }

    /// The trial-averaged curve of an angle on 0, 1, …, 100 %, as an analysis would
    /// compute it from the written file: values rounded to the written decimals, trials
    /// on the 2 % grid resampled linearly, then averaged sample by sample.
    pub(crate) fn mean_curve(&self, var: Var, norm: &Normative, trig: &Trig) -> [f64; 101] {
        let mut sum = [0.0; 101];
        for (i, tr) in self.trials.iter().enumerate() {
            let mut c = [0.0; 101];
            for t in (0..=100).step_by(tr.step) {
                c[t] = rounded(self.eval(i, var, t, norm, trig), VALUE_DECIMALS);
            }
            if tr.step == 2 {
                for t in (1..100).step_by(2) {
                    c[t] = c[t - 1] + 0.5 * (c[t + 1] - c[t - 1]);
                }
            }
            for t in 0..=100 {
                sum[t] += c[t];
            }
        }
        let n = self.trials.len() as f64;
        sum.map(|s| s / n)
    }

    /// Mean of `var`'s trial-averaged curve over samples `lo..=hi_pct` (inclusive).
    pub(crate) fn window_mean(
        &self,
        var: Var,
        lo: usize,
        hi_pct: f64,
        norm: &Normative,
        trig: &Trig,
    ) -> f64 {
        let c = self.mean_curve(var, norm, trig);
        let vals: Vec<f64> = (lo..=100)
            .filter(|&t| t as f64 <= hi_pct)
            .map(|t| c[t])
            .collect();
        vals.iter().sum::<f64>() / vals.len() as f64
    }

    /// Stance mean: samples in [0, foot_off_pct].
    pub(crate) fn stance_mean(&self, var: Var, norm: &Normative, trig: &Trig) -> f64 {
        self.window_mean(var, 0, self.foot_off_pct(), norm, trig)
    }

    /// Append the leg's kinematics rows; returns how many.
    pub(crate) fn push_rows(
        &self,
        out: &mut Vec<u8>,
        leg: &SynthLeg,
        norm: &Normative,
        trig: &Trig,
    ) -> u64 {
        let mut prefix = Vec::with_capacity(48);
        prefix.extend_from_slice(leg.patient_id.as_bytes());
        prefix.push(b',');
        prefix.extend_from_slice(leg.side.letter().as_bytes());
        prefix.push(b',');
        push_date(&mut prefix, leg.visit_date);
        prefix.push(b',');
        let mut rows = 0;
        for (i, tr) in self.trials.iter().enumerate() {
            let mut trial_prefix = prefix.clone();
            push_uint(&mut trial_prefix, i as u64 + 1);
            trial_prefix.push(b',');
            let mut fo = Vec::with_capacity(8);
            push_fixed(&mut fo, tr.foot_off_pct, FOOT_OFF_DECIMALS);
            for t in (0..=100).step_by(tr.step) {
                out.extend_from_slice(&trial_prefix);
                push_uint(out, t as u64);
                out.push(b',');
                out.extend_from_slice(&fo);
                for var in Var::ALL {
                    out.push(b',');
                    if var.may_be_empty() && !tr.kinetics {
                        continue;
                    }
                    push_fixed(out, self.eval(i, var, t, norm, trig), VALUE_DECIMALS);
                }
                out.push(b'\n');
                rows += 1;
            }
        }
        rows
    }
}

/// Append an ISO date (`YYYY-MM-DD`).
pub(crate) fn push_date(out: &mut Vec<u8>, d: NaiveDate) {
    use chrono::Datelike;
    let (y, m, day) = (d.year(), d.month(), d.day());
    out.extend_from_slice(format!("{y:04}-{m:02}-{day:02}").as_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leg_with(dev: Deviation, fo: f64, step: usize) -> LegModel {
        LegModel {
            vars: [VarModel::default(); 11],
            dev,
            trials: vec![TrialModel {
                foot_off_pct: fo,
                step,
                kinetics: true,
                noise: [Wave::default(); 11],
            }],
        }
    }

    #[test]
    fn unperturbed_leg_reproduces_the_normal_curve() {
        let norm = Normative::embedded().unwrap();
        let trig = Trig::new();
        let leg = leg_with(Deviation::default(), FOOT_OFF_NORMAL_PCT, 1);
        for var in Var::ALL {
            for t in [0, 1, 37, 60, 99, 100] {
                let expected = norm.curve(var).mean[t];
                assert!(
                    (leg.eval(0, var, t, &norm, &trig) - expected).abs() < 1e-9,
                    "{var:?} {t}"
                );
            }
        }
    }

    #[test]
    fn equinus_lowers_dorsiflexion_by_e_at_contact() {
        let norm = Normative::embedded().unwrap();
        let trig = Trig::new();
        let dev = Deviation {
            equinus_deg: 10.0,
            ..Deviation::default()
        };
        let leg = leg_with(dev, FOOT_OFF_NORMAL_PCT, 2);
        // Closed form: D(0) = −E·(0.9 + 0.1·cos 0) = −E.
        let at_ic = leg.eval(0, Var::AnkleDorsiflexion, 0, &norm, &trig);
        assert!((at_ic - (norm.curve(Var::AnkleDorsiflexion).mean[0] - 10.0)).abs() < 1e-9);
        // D(50) = −E·(0.9 − 0.1) = −0.8·E.
        let mid = leg.eval(0, Var::AnkleDorsiflexion, 50, &norm, &trig);
        assert!((mid - (norm.curve(Var::AnkleDorsiflexion).mean[50] - 8.0)).abs() < 1e-9);
        // A 2 % trial resampled: odd samples are midpoints of the written even ones.
        let c = leg.mean_curve(Var::AnkleDorsiflexion, &norm, &trig);
        assert!((c[1] - 0.5 * (c[0] + c[2])).abs() < 1e-12);
    }

    #[test]
    fn warp_maps_foot_off_and_ends() {
        assert_eq!(warp(0.0, 55.0), 0.0);
        assert!((warp(55.0, 55.0) - FOOT_OFF_NORMAL_PCT).abs() < 1e-12);
        assert!((warp(100.0, 55.0) - 100.0).abs() < 1e-12);
    }

    #[test]
    fn kinetics_vanish_in_swing_perturbations() {
        let norm = Normative::embedded().unwrap();
        let trig = Trig::new();
        let mut leg = leg_with(
            Deviation {
                equinus_deg: 12.0,
                ..Deviation::default()
            },
            60.0,
            1,
        );
        leg.vars[Var::AnkleMoment as usize].shape.offset = 0.3;
        let swing = leg.eval(0, Var::AnkleMoment, 80, &norm, &trig);
        assert!((swing - norm.curve(Var::AnkleMoment).mean[80]).abs() < 1e-12);
        let stance = leg.eval(0, Var::AnkleMoment, 30, &norm, &trig);
        assert!((stance - (norm.curve(Var::AnkleMoment).mean[30] + 0.3)).abs() < 1e-12);
    }
}

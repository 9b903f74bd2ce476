//! The model's side of the summary: each proximal variable's change per muscle
//! condition over the stance postures, standing and crouch, and crouch's
//! attenuation of the proximal effect.

use super::*;

/// The change of the model angle named `name` (one of [`Angles::NAMES`]).
pub(super) fn angle(a: &Angles, name: &str) -> f64 {
    // PROXIMAL names only model angles (tested below).
    Angles::NAMES
        .iter()
        .position(|n| *n == name)
        .map_or(f64::NAN, |i| a.values()[i])
}

/// The change of `model` angle in the run of `posture` × `muscle` (NaN if absent —
/// [`check_runs`] rules that out before any is read).
pub(super) fn change(runs: &[RunResult], posture: &str, muscle: Muscle, model: &str) -> f64 {
    runs.iter()
        .find(|r| r.posture == posture && r.muscle == muscle)
        .map_or(f64::NAN, |r| angle(&r.changes_deg, model))
}

pub(super) fn model_effect(p: &Proximal, muscle: Muscle, runs: &[RunResult]) -> ModelEffect {
    let values: Vec<f64> = STANCE_POSTURES
        .iter()
        .map(|s| change(runs, s, muscle, p.model))
        .collect();
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    ModelEffect {
        muscle,
        stance_mean_deg: mean,
        stance_min_deg: values.iter().copied().fold(f64::INFINITY, f64::min),
        stance_max_deg: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        stance_postures_agreeing: values
            .iter()
            .filter(|v| v.signum() == mean.signum())
            .count(),
        stance_postures: values.len(),
        standing_deg: change(runs, "standing", muscle, p.model),
        crouch_deg: change(runs, "crouch", muscle, p.model),
    }
}

pub(super) fn attenuation(muscle: Muscle, runs: &[RunResult]) -> Attenuation {
    let sum_abs = |posture: &str| -> f64 {
        PROXIMAL
            .iter()
            .map(|p| change(runs, posture, muscle, p.model).abs())
            .sum()
    };
    let standing = sum_abs("standing");
    let crouch = sum_abs("crouch");
    let stance =
        STANCE_POSTURES.iter().map(|s| sum_abs(s)).sum::<f64>() / STANCE_POSTURES.len() as f64;
    Attenuation {
        muscle,
        standing_sum_abs_deg: standing,
        stance_mean_sum_abs_deg: stance,
        crouch_sum_abs_deg: crouch,
        crouch_over_standing: (standing > 0.0).then(|| crouch / standing),
    }
}

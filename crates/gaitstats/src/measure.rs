//! What a windowed parameter measures over its window: the mean (the default), the
//! maximum, minimum, range, the timing of the maximum or minimum, or the value at an
//! event; and the grammar `PARAMETER@WINDOW[:MEASURE]` that names them.
//!
//! `mean` is taken on the leg's trial-averaged curve over the window placed at the
//! leg's mean foot off ([`Window::mean`]), as it always was. Every other measure is
//! taken on each trial within that trial's own window (placed at its own foot off)
//! and averaged over the leg's trials, as a lab computes per-cycle parameters: peak
//! knee flexion in swing is the mean over the trials of each trial's peak.

use serde::Serialize;

use crate::ingest::kinematics::{TrialCurves, GRID_LEN};
use crate::variable::Parameter;
use crate::window::{Span, Window};

/// The statistic of a curve over a window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Default)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Measure {
    /// The mean of the trial-averaged curve over the leg's window (the default).
    #[default]
    Mean,
    /// Each trial's maximum over its window, averaged over the trials.
    Max,
    /// Each trial's minimum over its window, averaged over the trials.
    Min,
    /// Each trial's range (maximum − minimum: the range of motion), averaged.
    Range,
    /// Where each trial's maximum occurs, % of cycle (the first sample if it recurs),
    /// averaged.
    Argmax,
    /// Where each trial's minimum occurs, % of cycle, averaged.
    Argmin,
    /// The value at an event: at foot off, each trial's curve interpolated linearly
    /// at its own foot off; averaged.
    Value,
}

impl Measure {
    /// Every measure, in the order of the docs.
    pub const ALL: [Measure; 7] = [
        Measure::Mean,
        Measure::Max,
        Measure::Min,
        Measure::Range,
        Measure::Argmax,
        Measure::Argmin,
        Measure::Value,
    ];

    /// `mean`, `max`, `min`, `range`, `argmax`, `argmin`, `value`.
    pub const fn name(self) -> &'static str {
        match self {
            Measure::Mean => "mean",
            Measure::Max => "max",
            Measure::Min => "min",
            Measure::Range => "range",
            Measure::Argmax => "argmax",
            Measure::Argmin => "argmin",
            Measure::Value => "value",
        }
    }

    /// Looks a measure up by name.
    pub fn from_name(name: &str) -> Option<Measure> {
        Measure::ALL.into_iter().find(|m| m.name() == name.trim())
    }

    /// Whether it is the mean (a record then names no measure).
    pub fn is_mean(&self) -> bool {
        *self == Measure::Mean
    }

    /// Whether it is taken on each trial (all but the mean).
    pub fn per_trial(self) -> bool {
        self != Measure::Mean
    }

    /// The unit of `parameter` measured so: `% of cycle` for argmax/argmin, else the
    /// parameter's own.
    pub fn unit(self, parameter: Parameter) -> &'static str {
        match self {
            Measure::Argmax | Measure::Argmin => "% of cycle",
            _ => parameter.unit(),
        }
    }

    /// The unit as a column name writes it (`pct` for argmax/argmin).
    pub fn unit_tag(self, parameter: Parameter) -> &'static str {
        match self {
            Measure::Argmax | Measure::Argmin => "pct",
            _ => parameter.unit_tag(),
        }
    }

    /// The measure of one trial's curve (paper signs) over `window` placed at the
    /// trial's foot off `foot_off_pct`; `None` when the window holds no sample or a
    /// missing one.
    pub fn of_trial(
        self,
        curve: &[f64; GRID_LEN],
        window: &Window,
        foot_off_pct: f64,
    ) -> Option<f64> {
        if self == Measure::Value {
            let (at, _) = window.bounds(foot_off_pct);
            return interpolate(curve, at);
        }
        let range = window.samples(foot_off_pct);
        let first = *range.start();
        let samples = &curve[range];
        if samples.is_empty() || samples.iter().any(|v| !v.is_finite()) {
            return None;
        }
        // The first sample of the maximum and of the minimum.
        let (mut imax, mut imin) = (0, 0);
        for (i, v) in samples.iter().enumerate() {
            if *v > samples[imax] {
                imax = i;
            }
            if *v < samples[imin] {
                imin = i;
            }
        }
        Some(match self {
            Measure::Max => samples[imax],
            Measure::Min => samples[imin],
            Measure::Range => samples[imax] - samples[imin],
            Measure::Argmax => (first + imax) as f64,
            Measure::Argmin => (first + imin) as f64,
            Measure::Mean => window.mean(curve, foot_off_pct)?,
            Measure::Value => unreachable!("handled above"),
        })
    }

    /// The leg's value of `parameter` measured over `window` on each of `trials`
    /// (each at its own foot off), averaged over the trials that have one; `None`
    /// when none has.
    pub fn over_trials(
        self,
        parameter: Parameter,
        window: &Window,
        trials: &[TrialCurves],
    ) -> Option<f64> {
        let (column, sign) = parameter.curve_source()?;
        let mut sum = 0.0;
        let mut n = 0usize;
        for t in trials {
            let mut y = *t.column(column);
            for v in &mut y {
                *v *= sign;
            }
            if let Some(v) = self.of_trial(&y, window, t.foot_off_pct()) {
                sum += v;
                n += 1;
            }
        }
        (n > 0).then(|| sum / n as f64)
    }
}

/// `curve` linearly interpolated at `pct` % of the cycle; `None` outside 0–100 or
/// next to a missing sample.
pub fn interpolate(curve: &[f64; GRID_LEN], pct: f64) -> Option<f64> {
    if !(0.0..=100.0).contains(&pct) {
        return None;
    }
    let lo = pct.floor() as usize;
    let hi = pct.ceil() as usize;
    let (a, b) = (curve[lo], curve[hi]);
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    Some(if lo == hi {
        a
    } else {
        a + (pct - lo as f64) * (b - a)
    })
}

/// Splits a window key `NAME[:MEASURE]` (`swing:max`) into the window's name and the
/// measure named (`None`: the window's default).
pub fn split_key(key: &str) -> (&str, Option<&str>) {
    match key.split_once(':') {
        Some((w, m)) => (w.trim(), Some(m.trim())),
        None => (key.trim(), None),
    }
}

/// The window's name in a window key (`swing` of `swing:max`).
pub fn key_name(key: &str) -> String {
    split_key(key).0.to_owned()
}

/// How tables show a window with its measure: the name for the mean or the value at
/// an event (`stance`, `foot_off`), else `NAME:MEASURE` (`swing:max`); empty for none.
pub fn window_label(window: Option<&str>, measure: Measure) -> String {
    match (window, measure) {
        (None, _) => String::new(),
        (Some(w), Measure::Mean | Measure::Value) => w.to_owned(),
        (Some(w), m) => format!("{w}:{}", m.name()),
    }
}

/// Finds the window a spec names by its key `NAME[:MEASURE]` among `windows`, adding
/// it when it is not there yet: a defined or built-in window (`swing`, `foot_off`)
/// with the measure named. Returns the key as the specs and records name it
/// ([`Window::key`]).
pub fn resolve_window(key: &str, windows: &mut Vec<Window>) -> Result<String, String> {
    let (name, measure) = split_key(key);
    let base = windows
        .iter()
        .find(|w| w.name() == name && w.measure() == w.default_measure())
        .cloned()
        .or_else(|| Window::builtin(name));
    let Some(base) = base else {
        let mut known: Vec<String> = windows.iter().map(|w| w.name().to_owned()).collect();
        for b in ["swing", "foot_off"] {
            if !known.iter().any(|k| k == b) {
                known.push(b.to_owned());
            }
        }
        known.dedup();
        return Err(format!(
            "no window named `{name}` (defined: {})",
            known.join(", ")
        ));
    };
    let window = match measure {
        None => base.clone(),
        Some(m) => {
            let measure = Measure::from_name(m).ok_or_else(|| {
                format!(
                    "unknown measure `{m}` (known: {})",
                    Measure::ALL.map(Measure::name).join(", ")
                )
            })?;
            base.with_measure(measure).map_err(|e| e.to_string())?
        }
    };
    let key = window.key();
    if !windows.iter().any(|w| w.key() == key) {
        if !windows.iter().any(|w| w.name() == base.name()) {
            windows.push(base);
        }
        if !windows.iter().any(|w| w.key() == key) {
            windows.push(window);
        }
    }
    Ok(key)
}

/// A `PARAMETER@WINDOW[:MEASURE]` of a windowed parameter (`knee_flexion@swing:max`,
/// `knee_flexion@foot_off`), or the bare name of a leg-level one (`gps`, `gdi`,
/// `cadence`): the parameter and its window key (`None` for a leg-level parameter),
/// the window added to `windows` when it is a built-in one or a measure not yet
/// there.
pub fn resolve_spec(
    spec: &str,
    windows: &mut Vec<Window>,
) -> Result<(Parameter, Option<String>), String> {
    match spec.split_once('@') {
        Some((p, w)) => {
            let base = crate::analysis::parameter(p).map_err(|e| e.to_string())?;
            if base.is_leg_level() {
                return Err(format!(
                    "`{}` is a leg-level parameter with no window: write it without @{}",
                    base.name(),
                    w.trim()
                ));
            }
            let key = resolve_window(w, windows)?;
            Ok((base, Some(key)))
        }
        None => {
            let defined: Vec<&str> = windows.iter().map(|w| w.name()).collect();
            crate::analysis::parameter_at(spec, &defined)
        }
    }
}

/// Whether a window needs each trial's curves (a measure other than the mean).
pub fn needs_trials(window: &Window) -> bool {
    window.measure().per_trial()
}

/// Whether the window is placed at each leg's or trial's events.
pub fn follows_events(window: &Window) -> bool {
    !matches!(window.span(), Span::Fixed { .. })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> [f64; GRID_LEN] {
        // 0 at 0 %, rising to 50 at 50 %, falling back to 0 at 100 %.
        let mut c = [0.0; GRID_LEN];
        for (i, v) in c.iter_mut().enumerate() {
            *v = 50.0 - (i as f64 - 50.0).abs();
        }
        c
    }

    #[test]
    fn measures_of_one_curve() {
        let c = ramp();
        let swing = Window::swing();
        // Swing from 60.4 %: samples 61..=100, values 39 down to 0.
        assert_eq!(Measure::Max.of_trial(&c, &swing, 60.4), Some(39.0));
        assert_eq!(Measure::Argmax.of_trial(&c, &swing, 60.4), Some(61.0));
        assert_eq!(Measure::Min.of_trial(&c, &swing, 60.4), Some(0.0));
        assert_eq!(Measure::Argmin.of_trial(&c, &swing, 60.4), Some(100.0));
        assert_eq!(Measure::Range.of_trial(&c, &swing, 60.4), Some(39.0));
        let stance = Window::stance();
        assert_eq!(Measure::Argmax.of_trial(&c, &stance, 60.4), Some(50.0));
        // At foot off 60.4 %: between 40 (60 %) and 39 (61 %).
        let v = Measure::Value
            .of_trial(&c, &Window::foot_off(), 60.4)
            .unwrap();
        assert!((v - 39.6).abs() < 1e-12);
        // A missing sample inside the window gives no value.
        let mut gap = c;
        gap[70] = f64::NAN;
        assert_eq!(Measure::Max.of_trial(&gap, &swing, 60.4), None);
    }

    #[test]
    fn specs_name_window_and_measure() {
        let mut w = Window::defaults();
        let (p, k) = resolve_spec("knee_flexion@swing:max", &mut w).unwrap();
        assert_eq!(
            (p, k.as_deref()),
            (Parameter::KneeFlexion, Some("swing:max"))
        );
        // The base window and the measured one are added once.
        assert!(w.iter().any(|x| x.key() == "swing"));
        assert!(w.iter().any(|x| x.key() == "swing:max"));
        let n = w.len();
        resolve_spec("hip_flexion@swing:max", &mut w).unwrap();
        assert_eq!(w.len(), n);
        let (_, k) = resolve_spec("knee_flexion@foot_off", &mut w).unwrap();
        assert_eq!(k.as_deref(), Some("foot_off"));
        let (_, k) = resolve_spec("knee_flexion@stance", &mut w).unwrap();
        assert_eq!(k.as_deref(), Some("stance"));
        assert!(resolve_spec("knee_flexion@swing:peak", &mut w)
            .unwrap_err()
            .contains("unknown measure `peak`"));
        assert!(resolve_spec("knee_flexion@foot_off:max", &mut w).is_err());
        assert!(resolve_spec("knee_flexion@stance:value", &mut w).is_err());
        assert!(resolve_spec("knee_flexion@nowhere:max", &mut w)
            .unwrap_err()
            .contains("no window named `nowhere`"));
        assert!(resolve_spec("gps@swing:max", &mut w).is_err());
        // initial_contact is one sample: its value is its mean.
        let (_, k) = resolve_spec("knee_flexion@initial_contact:value", &mut w).unwrap();
        assert_eq!(k.as_deref(), Some("initial_contact:value"));
    }
}

//! Windows of the gait cycle over which a parameter is measured (Perry's phases, and
//! stretches bounded by each trial's events).
//!
//! Every window includes both ends. Its bounds are % of the cycle, the leg's (or a
//! trial's) foot off, or a fraction of its stance or swing ([`Bound`]). A parameter's
//! `mean` is the mean of the samples of the leg's trial-averaged curve (on 0, 1, …,
//! 100 %) inside the window placed at the leg's mean foot off; the other measures
//! ([`crate::measure::Measure`]) are taken on each trial inside the window placed at
//! that trial's own foot off.

use std::ops::RangeInclusive;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::ingest::kinematics::GRID_LEN;
use crate::measure::Measure;

/// One end of a window bounded by events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "at", rename_all = "snake_case")]
pub enum Bound {
    /// A fixed % of the cycle.
    Pct {
        /// % of the cycle, 0–100.
        pct: f64,
    },
    /// The foot off (the leg's mean one for `mean`, each trial's own for the others).
    FootOff,
    /// A fraction of stance: `fraction · foot_off` (`"stance:0.5"`).
    Stance {
        /// 0–1.
        fraction: f64,
    },
    /// A fraction of swing: `foot_off + fraction · (100 − foot_off)` (`"swing:1"`).
    Swing {
        /// 0–1.
        fraction: f64,
    },
}

impl Bound {
    /// The bound, % of the cycle, for a foot off at `foot_off_pct`.
    pub fn at(self, foot_off_pct: f64) -> f64 {
        match self {
            Bound::Pct { pct } => pct,
            Bound::FootOff => foot_off_pct,
            Bound::Stance { fraction } => fraction * foot_off_pct,
            Bound::Swing { fraction } => foot_off_pct + fraction * (100.0 - foot_off_pct),
        }
    }

    /// Parses `foot_off`, a % of the cycle (`30`), `stance:F` or `swing:F` (F in 0–1).
    pub fn parse(text: &str) -> std::result::Result<Bound, String> {
        let t = text.trim();
        if t == "foot_off" {
            return Ok(Bound::FootOff);
        }
        let fraction = |f: &str, phase: &str| -> std::result::Result<f64, String> {
            match f.trim().parse::<f64>() {
                Ok(x) if (0.0..=1.0).contains(&x) => Ok(x),
                _ => Err(format!(
                    "`{t}`: the fraction of {phase} is a number from 0 to 1"
                )),
            }
        };
        if let Some(f) = t.strip_prefix("stance:") {
            return Ok(Bound::Stance {
                fraction: fraction(f, "stance")?,
            });
        }
        if let Some(f) = t.strip_prefix("swing:") {
            return Ok(Bound::Swing {
                fraction: fraction(f, "swing")?,
            });
        }
        match t.parse::<f64>() {
            Ok(pct) if pct.is_finite() && (0.0..=100.0).contains(&pct) => Ok(Bound::Pct { pct }),
            Ok(_) => Err(format!("`{t}` lies outside 0–100 % of the cycle")),
            Err(_) => Err(format!(
                "`{t}`: a bound is a % of the cycle, foot_off, stance:F or swing:F (F from 0 to 1)"
            )),
        }
    }

    fn describe(self) -> String {
        match self {
            Bound::Pct { pct } => format!("{pct} %"),
            Bound::FootOff => "foot off".into(),
            Bound::Stance { fraction } => format!("{fraction} of stance"),
            Bound::Swing { fraction } => format!("{fraction} of swing"),
        }
    }
}

/// Where a window lies on the cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Span {
    /// From initial contact (0 %) to the leg's mean toe-off (`foot_off_pct`).
    Stance,
    /// A fixed stretch, % of cycle, both ends included.
    Fixed {
        /// Start, % of the cycle.
        start_pct: f64,
        /// End, % of the cycle.
        end_pct: f64,
    },
    /// From foot off to the end of the cycle (100 %).
    Swing,
    /// The instant of foot off (a window of one instant: its value is interpolated).
    FootOff,
    /// A stretch bounded by events (`start`/`end` of [`Bound`]).
    Bounded {
        /// The start.
        start: Bound,
        /// The end.
        end: Bound,
    },
}

/// A named window, with the measure taken over it (`mean` unless a parameter names
/// another: `knee_flexion@swing:max`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Window {
    name: String,
    span: Span,
    #[serde(skip_serializing_if = "Measure::is_mean")]
    measure: Measure,
}

impl Window {
    /// `stance` = [0, foot_off_pct].
    pub fn stance() -> Window {
        Window::of("stance", Span::Stance)
    }

    /// `swing` = [foot_off_pct, 100].
    pub fn swing() -> Window {
        Window::of("swing", Span::Swing)
    }

    /// `foot_off`: the instant of foot off (its default measure is the value there).
    pub fn foot_off() -> Window {
        Window {
            measure: Measure::Value,
            ..Window::of("foot_off", Span::FootOff)
        }
    }

    /// `midstance` = [10, 30] % (Perry).
    pub fn midstance() -> Window {
        Window::fixed_unchecked("midstance", 10.0, 30.0)
    }

    /// `initial_contact` = the 0 % sample.
    pub fn initial_contact() -> Window {
        Window::fixed_unchecked("initial_contact", 0.0, 0.0)
    }

    /// `loading_response` = [0, 10] % (Perry).
    pub fn loading_response() -> Window {
        Window::fixed_unchecked("loading_response", 0.0, 10.0)
    }

    /// The four standard windows, in output order.
    pub fn defaults() -> Vec<Window> {
        vec![
            Window::stance(),
            Window::midstance(),
            Window::initial_contact(),
            Window::loading_response(),
        ]
    }

    /// A built-in window by name: the four of [`Window::defaults`], `swing` and
    /// `foot_off` (the last two are defined only where a parameter names them, so that
    /// they add no column to a table that does not use them).
    pub fn builtin(name: &str) -> Option<Window> {
        Window::defaults()
            .into_iter()
            .chain([Window::swing(), Window::foot_off()])
            .find(|w| w.name == name)
    }

    fn of(name: &str, span: Span) -> Window {
        Window {
            name: name.into(),
            span,
            measure: Measure::Mean,
        }
    }

    fn fixed_unchecked(name: &str, start_pct: f64, end_pct: f64) -> Window {
        Window::of(name, Span::Fixed { start_pct, end_pct })
    }

    fn check_name(name: &str) -> Result<()> {
        let valid_name = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if valid_name {
            Ok(())
        } else {
            Err(Error::Window {
                name: name.to_owned(),
                reason: "a window name is letters, digits, `_` or `-`".into(),
            })
        }
    }

    /// A user window `[start_pct, end_pct]` % of cycle; it must lie in 0–100, start ≤
    /// end, and hold at least one whole-percent sample.
    pub fn fixed(name: &str, start_pct: f64, end_pct: f64) -> Result<Window> {
        let bad = |reason: String| Error::Window {
            name: name.to_owned(),
            reason,
        };
        Window::check_name(name)?;
        if !(start_pct.is_finite() && end_pct.is_finite()) {
            return Err(bad("start and end must be numbers".into()));
        }
        if !(0.0..=100.0).contains(&start_pct) || !(0.0..=100.0).contains(&end_pct) {
            return Err(bad(format!(
                "{start_pct}:{end_pct} lies outside 0–100 % of the cycle"
            )));
        }
        if start_pct > end_pct {
            return Err(bad(format!("start {start_pct} is after end {end_pct}")));
        }
        if start_pct.ceil() > end_pct.floor() {
            return Err(bad(format!(
                "{start_pct}:{end_pct} holds no whole-percent sample"
            )));
        }
        Ok(Window::fixed_unchecked(name, start_pct, end_pct))
    }

    /// A user window between two bounds; two fixed % give [`Window::fixed`]. A bound
    /// by events is checked where it can be: a start after the end at every foot off
    /// (fraction of swing before foot off, a later fraction first) is an error; a
    /// trial whose window holds no whole-percent sample has no value.
    pub fn bounded(name: &str, start: Bound, end: Bound) -> Result<Window> {
        if let (Bound::Pct { pct: a }, Bound::Pct { pct: b }) = (start, end) {
            return Window::fixed(name, a, b);
        }
        Window::check_name(name)?;
        if Window::reserved(name) {
            return Err(Error::Window {
                name: name.to_owned(),
                reason: format!("`{name}` is a built-in window and cannot be redefined"),
            });
        }
        // A start after the end for every foot off between 1 and 99 % cannot hold a
        // sample for any trial.
        if (1..100).all(|f| start.at(f as f64) > end.at(f as f64)) {
            return Err(Error::Window {
                name: name.to_owned(),
                reason: format!(
                    "start ({}) is after end ({}) at every foot off",
                    start.describe(),
                    end.describe()
                ),
            });
        }
        Ok(Window::of(name, Span::Bounded { start, end }))
    }

    /// Whether `name` is a window defined by each leg's events (`stance`, `swing`,
    /// `foot_off`), which a user cannot redefine.
    pub fn reserved(name: &str) -> bool {
        matches!(name, "stance" | "swing" | "foot_off")
    }

    /// Parses `NAME=START:END`, as given to `--window`: each bound a % of cycle
    /// (`terminal_stance=30:50`), `foot_off`, or a fraction of stance or swing
    /// (`early_swing=foot_off:swing:0.5`, `late_stance=stance:0.5:foot_off`).
    pub fn parse(spec: &str) -> Result<Window> {
        let bad = |reason: &str| Error::Window {
            name: spec.to_owned(),
            reason: reason.to_owned(),
        };
        let usage =
            "expected NAME=START:END, e.g. terminal_stance=30:50 or early_swing=foot_off:swing:0.5";
        let (name, range) = spec.split_once('=').ok_or_else(|| bad(usage))?;
        let name = name.trim();
        if Window::reserved(name) {
            return Err(bad(&format!(
                "`{name}` is defined by each leg's toe-off and cannot be redefined"
            )));
        }
        // Tokens split at `:`; `stance`/`swing` take the next token as their fraction.
        let tokens: Vec<&str> = range.split(':').collect();
        let mut bounds = Vec::new();
        let mut i = 0;
        while i < tokens.len() {
            let t = tokens[i].trim();
            let text = if matches!(t, "stance" | "swing") && i + 1 < tokens.len() {
                i += 1;
                format!("{t}:{}", tokens[i].trim())
            } else {
                t.to_owned()
            };
            bounds.push(Bound::parse(&text).map_err(|e| bad(&e))?);
            i += 1;
        }
        let [start, end] = bounds[..] else {
            return Err(bad(usage));
        };
        Window::bounded(name, start, end)
    }

    /// The window's name, e.g. `stance`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The name a parameter's spec gives the window with its measure: the name for
    /// the window's default measure, else `NAME:MEASURE` (`swing:max`).
    pub fn key(&self) -> String {
        if self.measure == self.default_measure() {
            self.name.clone()
        } else {
            format!("{}:{}", self.name, self.measure.name())
        }
    }

    /// The measure taken over the window.
    pub fn measure(&self) -> Measure {
        self.measure
    }

    /// The measure a spec that names none takes: the value at an instant (`foot_off`),
    /// else the mean.
    pub fn default_measure(&self) -> Measure {
        match self.span {
            Span::FootOff => Measure::Value,
            _ => Measure::Mean,
        }
    }

    /// The same window with `measure` taken over it. `value` is only for an instant
    /// (`foot_off`, `initial_contact`), the other measures only for a stretch.
    pub fn with_measure(&self, measure: Measure) -> Result<Window> {
        let instant = self.is_instant();
        let bad = |reason: &str| Error::Window {
            name: format!("{}:{}", self.name, measure.name()),
            reason: reason.to_owned(),
        };
        match measure {
            Measure::Value if !instant => Err(bad(
                "`value` is taken at an event (foot_off, initial_contact), not over a window",
            )),
            Measure::Value | Measure::Mean => Ok(Window {
                measure,
                ..self.clone()
            }),
            _ if instant => Err(bad(
                "an event is one instant: it has a value, not a maximum, minimum or range",
            )),
            _ => Ok(Window {
                measure,
                ..self.clone()
            }),
        }
    }

    /// Whether the window is one instant (`foot_off`, a fixed window of one sample).
    pub fn is_instant(&self) -> bool {
        match self.span {
            Span::FootOff => true,
            Span::Fixed { start_pct, end_pct } => start_pct == end_pct,
            _ => false,
        }
    }

    /// Where the window lies in the cycle.
    pub fn span(&self) -> Span {
        self.span
    }

    /// The window's bounds, % of cycle, for a foot off at `foot_off_pct`.
    pub fn bounds(&self, foot_off_pct: f64) -> (f64, f64) {
        match self.span {
            Span::Stance => (0.0, foot_off_pct),
            Span::Swing => (foot_off_pct, 100.0),
            Span::FootOff => (foot_off_pct, foot_off_pct),
            Span::Fixed { start_pct, end_pct } => (start_pct, end_pct),
            Span::Bounded { start, end } => (start.at(foot_off_pct), end.at(foot_off_pct)),
        }
    }

    /// The grid samples inside the window for a leg whose toe-off is `foot_off_pct`
    /// (empty when the window holds no whole-percent sample).
    pub fn samples(&self, foot_off_pct: f64) -> RangeInclusive<usize> {
        let (a, b) = self.bounds(foot_off_pct);
        let last = GRID_LEN - 1;
        (a.ceil().max(0.0) as usize).min(last)..=(b.floor().max(0.0) as usize).min(last)
    }

    /// Mean of `curve` over the window; `None` if a sample inside it is missing (NaN)
    /// or it holds none.
    ///
    /// The sum is compensated (Neumaier), so that legs whose window means are equal
    /// in exact arithmetic (common with values recorded to a few decimals) get the same
    /// mean — and Spearman's ranks see the tie — whatever the order of the samples.
    pub fn mean(&self, curve: &[f64; GRID_LEN], foot_off_pct: f64) -> Option<f64> {
        let window = &curve[self.samples(foot_off_pct)];
        if window.is_empty() || window.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let (mut sum, mut compensation) = (0.0_f64, 0.0_f64);
        for &v in window {
            let t = sum + v;
            compensation += if sum.abs() >= v.abs() {
                (sum - t) + v
            } else {
                (v - t) + sum
            };
            sum = t;
        }
        Some((sum + compensation) / window.len() as f64)
    }

    /// A human description, e.g. `0–30 %` or `0 % to toe-off`.
    pub fn describe(&self) -> String {
        match self.span {
            Span::Stance => "0 % to toe-off".into(),
            Span::Swing => "toe-off to 100 %".into(),
            Span::FootOff => "at toe-off".into(),
            Span::Fixed { start_pct, end_pct } if start_pct == end_pct => format!("{start_pct} %"),
            Span::Fixed { start_pct, end_pct } => format!("{start_pct}–{end_pct} %"),
            Span::Bounded { start, end } => {
                format!("{} to {}", start.describe(), end.describe())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_include_both_ends() {
        assert_eq!(Window::midstance().samples(60.0), 10..=30);
        assert_eq!(Window::initial_contact().samples(60.0), 0..=0);
        assert_eq!(Window::loading_response().samples(60.0), 0..=10);
        // Stance ends at the last whole-percent sample not after toe-off.
        assert_eq!(Window::stance().samples(61.7), 0..=61);
        assert_eq!(Window::stance().samples(62.0), 0..=62);
    }

    #[test]
    fn mean_of_a_ramp() {
        let mut c = [0.0; GRID_LEN];
        for (k, v) in c.iter_mut().enumerate() {
            *v = k as f64;
        }
        // Mean of 10..=30 is 20 (exact for a ramp).
        assert_eq!(Window::midstance().mean(&c, 60.0), Some(20.0));
        c[15] = f64::NAN;
        assert_eq!(Window::midstance().mean(&c, 60.0), None);
    }

    #[test]
    fn compensated_mean_is_exact_where_plain_summation_is_not() {
        // Plain summation depends on the order: 0.1 + 0.2 + 0.3 is 0.6000000000000001,
        // 0.3 + 0.2 + 0.1 is 0.6 (Python floats). The compensated sum is the double
        // nearest the exact sum, 0.6, in either order.
        let mut c = [0.0; GRID_LEN];
        c[10] = 0.1;
        c[11] = 0.2;
        c[12] = 0.3;
        let w = Window::fixed("w", 10.0, 12.0).unwrap();
        assert_eq!(w.mean(&c, 60.0), Some(0.6 / 3.0));
        // The same values in another order give the same mean.
        c[10] = 0.3;
        c[12] = 0.1;
        assert_eq!(w.mean(&c, 60.0), Some(0.6 / 3.0));
    }

    #[test]
    fn user_windows_are_validated() {
        let w = Window::parse("terminal_stance=30:50").unwrap();
        assert_eq!(w.samples(60.0), 30..=50);
        assert!(Window::parse("x=50:30").is_err());
        assert!(Window::parse("x=-1:30").is_err());
        assert!(Window::parse("x=10.2:10.8").is_err());
        assert!(Window::parse("x10:20").is_err());
        assert!(Window::parse("stance=0:60").is_err());
        assert!(Window::parse("swing=60:100").is_err());
        // Bounds by events: foot off, fractions of stance and swing.
        let w = Window::parse("early_swing=foot_off:swing:0.5").unwrap();
        assert_eq!(w.bounds(60.0), (60.0, 80.0));
        assert_eq!(w.samples(60.4), 61..=80);
        let w = Window::parse("late_stance=stance:0.5:foot_off").unwrap();
        assert_eq!(w.bounds(60.0), (30.0, 60.0));
        assert!(Window::parse("x=swing:0.5:stance:0.5").is_err());
        assert!(Window::parse("x=foot_off:swing:1.5").is_err());
        assert!(Window::parse("x=foot_off:swing").is_err());
        assert_eq!(Window::swing().samples(61.7), 62..=100);
        // The instant of foot off holds a sample only at a whole percent.
        assert!(Window::foot_off().mean(&[1.0; GRID_LEN], 60.5).is_none());
        assert!(Window::parse("bad name=0:10").is_err());
    }
}

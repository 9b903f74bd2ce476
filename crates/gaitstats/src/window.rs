//! Windows of the gait cycle over which a parameter is averaged (Perry's phases).
//!
//! Every window includes both ends; a parameter is the mean of the samples of the
//! leg's trial-averaged curve (on 0, 1, …, 100 %) that fall inside it.

use std::ops::RangeInclusive;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::ingest::kinematics::GRID_LEN;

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
}

/// A named window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Window {
    name: String,
    span: Span,
}

impl Window {
    /// `stance` = [0, foot_off_pct].
    pub fn stance() -> Window {
        Window {
            name: "stance".into(),
            span: Span::Stance,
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

    fn fixed_unchecked(name: &str, start_pct: f64, end_pct: f64) -> Window {
        Window {
            name: name.into(),
            span: Span::Fixed { start_pct, end_pct },
        }
    }

    /// A user window `[start_pct, end_pct]` % of cycle; it must lie in 0–100, start ≤
    /// end, and hold at least one whole-percent sample.
    pub fn fixed(name: &str, start_pct: f64, end_pct: f64) -> Result<Window> {
        let bad = |reason: String| Error::Window {
            name: name.to_owned(),
            reason,
        };
        let valid_name = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !valid_name {
            return Err(bad("a window name is letters, digits, `_` or `-`".into()));
        }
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

    /// Parses `NAME=START:END` (% of cycle), as given to `--window`.
    pub fn parse(spec: &str) -> Result<Window> {
        let bad = |reason: &str| Error::Window {
            name: spec.to_owned(),
            reason: reason.to_owned(),
        };
        let (name, range) = spec
            .split_once('=')
            .ok_or_else(|| bad("expected NAME=START:END, e.g. terminal_stance=30:50"))?;
        let (a, b) = range
            .split_once(':')
            .ok_or_else(|| bad("expected NAME=START:END, e.g. terminal_stance=30:50"))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| bad("START and END are numbers (% of cycle)"))
        };
        let name = name.trim();
        if name == "stance" {
            return Err(bad(
                "`stance` is defined by each leg's toe-off and cannot be redefined",
            ));
        }
        Window::fixed(name, num(a)?, num(b)?)
    }

    /// The window's name, e.g. `stance`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the window lies in the cycle.
    pub fn span(&self) -> Span {
        self.span
    }

    /// The grid samples inside the window for a leg whose toe-off is `foot_off_pct`.
    pub fn samples(&self, foot_off_pct: f64) -> RangeInclusive<usize> {
        let (a, b) = match self.span {
            Span::Stance => (0.0, foot_off_pct),
            Span::Fixed { start_pct, end_pct } => (start_pct, end_pct),
        };
        let last = GRID_LEN - 1;
        (a.ceil().max(0.0) as usize).min(last)..=(b.floor().max(0.0) as usize).min(last)
    }

    /// Mean of `curve` over the window; `None` if a sample inside it is missing (NaN).
    ///
    /// The sum is compensated (Neumaier), so that legs whose window means are equal
    /// in exact arithmetic (common with values recorded to a few decimals) get the same
    /// mean — and Spearman's ranks see the tie — whatever the order of the samples.
    pub fn mean(&self, curve: &[f64; GRID_LEN], foot_off_pct: f64) -> Option<f64> {
        let window = &curve[self.samples(foot_off_pct)];
        if window.iter().any(|v| !v.is_finite()) {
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
            Span::Fixed { start_pct, end_pct } if start_pct == end_pct => format!("{start_pct} %"),
            Span::Fixed { start_pct, end_pct } => format!("{start_pct}–{end_pct} %"),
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
        assert!(Window::parse("bad name=0:10").is_err());
    }
}

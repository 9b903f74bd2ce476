//! EMG linear envelope and the terminal-swing activity flag.
//!
//! Envelope (the study's processing): band-pass 10–700 Hz — or, when 700 Hz is not
//! below the Nyquist frequency, a high-pass at 10 Hz, i.e. a pass band up to Nyquist —,
//! full-wave rectification, low-pass 6 Hz; each filter a 2nd-order Butterworth run
//! forward and backward ([`Butterworth::filtfilt`], zero phase, `scipy.signal.filtfilt`
//! defaults).
//!
//! Activity rule, per gait cycle, on the envelope time-normalised to 0, 1, …, 100 % of
//! the cycle: the baseline is the cycle's quietest window — the run of
//! [`QUIET_WINDOW_SAMPLES`] consecutive samples (10 % of the cycle) with the lowest
//! mean —, the threshold is its mean + [`THRESHOLD_SD`]·SD (sample SD, n − 1); terminal
//! swing (87–100 %, [`TERMINAL_SWING_START_PCT`]) is active when the envelope's mean over
//! it exceeds the threshold.

use crate::filter::{Band, Butterworth, FilterError};
use crate::kinematics::{normalise, CYCLE_SAMPLES};

/// The envelope's filters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeSettings {
    /// Butterworth prototype order of each filter (default 2; zero-phase doubles it).
    pub order: usize,
    /// Band-pass low edge (Hz, default 10).
    pub band_low_hz: f64,
    /// Band-pass high edge (Hz, default 700, the study's); dropped when not below Nyquist.
    pub band_high_hz: f64,
    /// Low-pass cutoff after rectification (Hz, default 6).
    pub lowpass_hz: f64,
}

impl Default for EnvelopeSettings {
    fn default() -> Self {
        Self {
            order: 2,
            band_low_hz: 10.0,
            band_high_hz: 700.0,
            lowpass_hz: 6.0,
        }
    }
}

impl EnvelopeSettings {
    /// The first filter's band at this sampling rate (Hz).
    pub fn band(&self, rate_hz: f64) -> Band {
        if self.band_high_hz < rate_hz / 2.0 {
            Band::BandPass {
                low_hz: self.band_low_hz,
                high_hz: self.band_high_hz,
            }
        } else {
            Band::HighPass {
                cutoff_hz: self.band_low_hz,
            }
        }
    }
}

/// The linear envelope of a raw EMG signal sampled at `rate_hz`.
pub fn linear_envelope(
    signal: &[f64],
    rate_hz: f64,
    settings: &EnvelopeSettings,
) -> Result<Vec<f64>, FilterError> {
    let band = Butterworth::new(settings.order, settings.band(rate_hz), rate_hz)?;
    let low = Butterworth::new(
        settings.order,
        Band::LowPass {
            cutoff_hz: settings.lowpass_hz,
        },
        rate_hz,
    )?;
    let rectified: Vec<f64> = band.filtfilt(signal)?.into_iter().map(f64::abs).collect();
    low.filtfilt(&rectified)
}

/// Start of terminal swing (% of the cycle); it runs to 100 %.
pub const TERMINAL_SWING_START_PCT: usize = 87;
/// Length of the quietest-window baseline: 11 samples = 10 % of the cycle.
pub const QUIET_WINDOW_SAMPLES: usize = 11;
/// Threshold = baseline mean + this many baseline SDs.
pub const THRESHOLD_SD: f64 = 3.0;

/// Whether the muscle is active in terminal swing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Activity {
    /// Terminal-swing mean above the threshold.
    Active,
    /// Terminal-swing mean at or below the threshold.
    Quiet,
}

/// The terminal-swing figures of one cycle (envelope units, e.g. V).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TerminalSwing {
    /// Mean of the normalised envelope over 87–100 %.
    pub terminal_swing_mean: f64,
    /// Start (%) of the quietest window.
    pub baseline_start_pct: usize,
    /// Mean of the envelope in the quietest window.
    pub baseline_mean: f64,
    /// SD of the envelope in the quietest window.
    pub baseline_sd: f64,
    /// `baseline_mean + 3·baseline_sd`.
    pub threshold: f64,
    /// Whether the terminal-swing mean is above the threshold.
    pub activity: Activity,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Applies the activity rule to one cycle's normalised envelope (101 samples).
pub fn terminal_swing(envelope: &[f64]) -> TerminalSwing {
    debug_assert_eq!(envelope.len(), CYCLE_SAMPLES);
    let w = QUIET_WINDOW_SAMPLES;
    let (start, base) = (0..=envelope.len() - w)
        .map(|s| (s, mean(&envelope[s..s + w])))
        .fold(
            (0, f64::INFINITY),
            |best, cur| if cur.1 < best.1 { cur } else { best },
        );
    let window = &envelope[start..start + w];
    let sd = (window.iter().map(|x| (x - base).powi(2)).sum::<f64>() / (w - 1) as f64).sqrt();
    let threshold = base + THRESHOLD_SD * sd;
    let ts = mean(&envelope[TERMINAL_SWING_START_PCT..]);
    TerminalSwing {
        terminal_swing_mean: ts,
        baseline_start_pct: start,
        baseline_mean: base,
        baseline_sd: sd,
        threshold,
        activity: if ts > threshold {
            Activity::Active
        } else {
            Activity::Quiet
        },
    }
}

/// The envelope of one gait cycle: analog samples `start·r ..= end·r` (r analog samples
/// per point frame) normalised to 0..100 %.
pub fn cycle_envelope(envelope: &[f64], start: usize, end: usize, per_frame: usize) -> Vec<f64> {
    normalise(envelope, start * per_frame, end * per_frame)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_drops_the_high_edge_above_nyquist() {
        let s = EnvelopeSettings::default();
        assert_eq!(s.band(1000.0), Band::HighPass { cutoff_hz: 10.0 });
        assert_eq!(
            s.band(2000.0),
            Band::BandPass {
                low_hz: 10.0,
                high_hz: 700.0
            }
        );
    }

    /// A cycle quiet at 1.0 except a burst of 5.0 in 90–100 %: the quietest window is
    /// flat (SD 0), the threshold 1.0, terminal swing mean (3·1 + 11·5)/14 > 1.
    #[test]
    fn burst_in_terminal_swing_is_active() {
        let env: Vec<f64> = (0..=100).map(|p| if p >= 90 { 5.0 } else { 1.0 }).collect();
        let t = terminal_swing(&env);
        approx::assert_relative_eq!(t.threshold, 1.0, max_relative = 1e-15);
        approx::assert_relative_eq!(
            t.terminal_swing_mean,
            (3.0 + 55.0) / 14.0,
            max_relative = 1e-15
        );
        assert_eq!(t.activity, Activity::Active);
        let flat = vec![2.0; 101];
        assert_eq!(terminal_swing(&flat).activity, Activity::Quiet);
    }
}

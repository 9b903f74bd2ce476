//! The confidence band of a curve comparison's mean difference, drawn beneath a
//! curve panel (when the study asks `ci = true`): a − b at every % of the cycle with
//! its simultaneous 100(1 − α) % band (spm1d's `ci_twosample`, `ci_pairedsample`)
//! shaded and the zero line; where the band leaves 0 the SPM{t} has a cluster.

use gaitstats::analysis::CurveCi;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::spm_strip::WARNING_COLOUR;
use super::{font, DrawResult};

/// The band's colour (a teal no group uses).
pub const CI_COLOUR: RGBColor = RGBColor(20, 120, 120);

/// The band as drawn (already in the plotted orientation).
#[derive(Debug, Clone)]
pub struct CiStrip {
    /// a − b at every sample (empty when not computable).
    pub difference: Vec<f64>,
    /// Lower limit at every sample.
    pub lower: Vec<f64>,
    /// Upper limit at every sample.
    pub upper: Vec<f64>,
    /// The band is 100(1 − alpha) %.
    pub alpha: f64,
    /// The band leaves 0 somewhere.
    pub leaves_zero: Option<bool>,
    /// Why there is no band (drawn in its place).
    pub reason: Option<String>,
    /// The variable's unit.
    pub unit: &'static str,
}

impl CiStrip {
    /// The strip of a record; `factor` (±1) flips a variable drawn flipped (the
    /// limits swap).
    pub fn of(ci: &CurveCi, factor: f64, unit: &'static str) -> CiStrip {
        let flip =
            |v: &Option<Vec<f64>>| -> Vec<f64> { v.iter().flatten().map(|x| factor * x).collect() };
        let (lower, upper) = if factor < 0.0 {
            (flip(&ci.upper), flip(&ci.lower))
        } else {
            (flip(&ci.lower), flip(&ci.upper))
        };
        CiStrip {
            difference: flip(&ci.mean_difference),
            lower,
            upper,
            alpha: ci.alpha,
            leaves_zero: ci.h0reject,
            reason: ci.reason.clone(),
            unit,
        }
    }

    /// The strip's text: what the band is and whether it leaves 0.
    pub fn text(&self) -> String {
        let level = 100.0 * (1.0 - self.alpha);
        let leaves = match self.leaves_zero {
            Some(true) => ": leaves 0",
            Some(false) => ": contains 0 over the whole cycle",
            None => "",
        };
        format!("a − b with its simultaneous {level:.0} % band{leaves}")
    }

    /// Draws the band on `area`.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        if self.difference.is_empty() {
            area.draw(&Text::new(
                format!(
                    "No confidence band: {}.",
                    self.reason.as_deref().unwrap_or("not computable")
                ),
                (64, 16),
                font(13.0).color(&WARNING_COLOUR),
            ))?;
            return Ok(());
        }
        let n = self.difference.len();
        let pct = |i: usize| 100.0 * i as f64 / (n - 1).max(1) as f64;
        let lo = self.lower.iter().copied().fold(0.0, f64::min);
        let hi = self.upper.iter().copied().fold(0.0, f64::max);
        let span = (hi - lo).max(1.0);
        let (y0, y1) = (lo - 0.08 * span, hi + 0.3 * span);
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .margin_top(0)
            .margin_right(18)
            .x_label_area_size(24)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..100f64, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .y_desc(format!("a − b, {}", self.unit))
            .label_style(font(12.0))
            .axis_desc_style(font(13.0))
            .x_labels(6)
            .y_labels(4)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()?;
        let mut pts: Vec<(f64, f64)> = (0..n).map(|i| (pct(i), self.upper[i])).collect();
        pts.extend((0..n).rev().map(|i| (pct(i), self.lower[i])));
        chart.draw_series(std::iter::once(Polygon::new(
            pts,
            CI_COLOUR.mix(0.3).filled(),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (100.0, 0.0)],
            BLACK.mix(0.5),
        )))?;
        chart.draw_series(LineSeries::new(
            (0..n).map(|i| (pct(i), self.difference[i])),
            CI_COLOUR.stroke_width(2),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            self.text(),
            (1.5, y1 - 0.04 * (y1 - y0)),
            font(12.0),
        )))?;
        Ok(())
    }
}

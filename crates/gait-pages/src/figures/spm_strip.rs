//! The SPM{t} strip beneath a curve panel: t over the cycle, ±t* dashed, the
//! clusters shaded with their p, and the record's warning in words where the SPM{t}
//! cannot be trusted (or why there is none).

use gait_study::p_value::{format_p, PStyle};
use gaitstats::stats::spm::{SpmRecord, SpmWarningKind};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{font, DrawResult};

/// The SPM{t} curve, its thresholds and clusters (a colour no group uses).
pub const SPM_COLOUR: RGBColor = RGBColor(110, 60, 150);

/// The SPM{t} strip beneath a panel's curves.
#[derive(Debug, Clone)]
pub struct SpmStrip {
    /// t at every sample.
    pub t: Vec<f64>,
    /// Critical threshold t*.
    pub threshold: f64,
    /// Whether the inference is two-tailed (thresholds at ±t*).
    pub two_tailed: bool,
    /// +1, or −1 when the curve is drawn flipped (t is then −t, and a one-tailed
    /// threshold lies at −t*).
    pub tail_sign: f64,
    /// `RFT` or `N permutations`.
    pub inference: String,
    /// (start, end, p, sign) per cluster, % of cycle.
    pub clusters: Vec<(f64, f64, f64, i8)>,
    /// The record's warning in words, one line per entry (empty: none).
    pub warning: Vec<String>,
}

impl SpmStrip {
    /// The strip of a computable SPM record (`None` when it is not computable).
    /// `factor` (±1) flips t and the clusters' signs for a variable drawn flipped.
    pub fn from_record(rec: &SpmRecord, factor: f64) -> Option<SpmStrip> {
        Some(SpmStrip {
            t: rec.t.as_ref()?.iter().map(|t| factor * t).collect(),
            threshold: rec.threshold?,
            two_tailed: rec.two_tailed,
            tail_sign: factor,
            inference: match (rec.permutations, rec.exhaustive) {
                (Some(n), Some(true)) => format!("all {n} permutations"),
                (Some(n), _) => format!("{n} permutations"),
                _ => "RFT".to_owned(),
            },
            clusters: rec
                .clusters
                .iter()
                .map(|c| {
                    let sign = if factor < 0.0 { -c.sign } else { c.sign };
                    (c.start_pct, c.end_pct, c.p, sign)
                })
                .collect(),
            warning: warning_lines(rec),
        })
    }

    /// The text printed in the strip: t*, the inference and each cluster with p.
    pub fn text(&self) -> String {
        let head = format!(
            "SPM{{t}} {}t* = {:.2} ({})",
            match (self.two_tailed, self.tail_sign < 0.0) {
                (true, _) => "±",
                (false, true) => "−",
                (false, false) => "",
            },
            self.threshold,
            self.inference
        );
        if self.clusters.is_empty() {
            return format!("{head}: no cluster");
        }
        let parts: Vec<String> = self
            .clusters
            .iter()
            .map(|(s, e, p, _)| {
                if *p < 1e-15 {
                    format!("{s:.0}–{e:.0} % p < 1e-15")
                } else {
                    format!("{s:.0}–{e:.0} % p = {}", format_p(*p, PStyle::Scientific))
                }
            })
            .collect();
        format!("{head}: {}", parts.join(", "))
    }
}

/// An SPM record's warning as the figure prints it, in two short lines (empty
/// without a warning); the tables' note and the JSON hold the whole text.
pub fn warning_lines(rec: &SpmRecord) -> Vec<String> {
    let Some(w) = &rec.warning else {
        return Vec::new();
    };
    match w.kind {
        SpmWarningKind::DegenerateSmoothness => vec![
            format!(
                "WARNING: degenerate smoothness (FWHM {:.1e} % of cycle): residuals",
                rec.fwhm.unwrap_or(f64::NAN)
            ),
            "constant along the cycle; RFT's t* and p do not hold. Use spm-perm or a window mean."
                .to_owned(),
        ],
        _ => vec![
            format!(
                "No SPM{{t}}: {}.",
                rec.reason.as_deref().unwrap_or("zero variance")
            ),
            "WARNING: the curves do not vary there (identical pairs?); compare a window mean."
                .to_owned(),
        ],
    }
}

/// The colour of a warning printed on a figure.
pub const WARNING_COLOUR: RGBColor = RGBColor(180, 20, 20);

/// Why an SPM{t} is not computable, as the strip's place prints it.
pub(super) fn not_computable_lines(rec: &SpmRecord) -> Vec<String> {
    let lines = warning_lines(rec);
    if lines.is_empty() {
        vec![format!(
            "No SPM{{t}}: {}.",
            rec.reason.as_deref().unwrap_or("not computable")
        )]
    } else {
        lines
    }
}

/// The SPM{t} strip: t over the cycle, ±t* dashed, clusters shaded between t and t*.
pub(super) fn draw_spm<DB: DrawingBackend>(
    spm: &SpmStrip,
    area: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
    let n = spm.t.len();
    let pct = |i: usize| 100.0 * i as f64 / (n - 1).max(1) as f64;
    let lo = spm.t.iter().copied().fold(-spm.threshold, f64::min);
    let hi = spm.t.iter().copied().fold(spm.threshold, f64::max);
    let pad = 0.08 * (hi - lo).max(1.0);
    // Room above for the strip's text (and its warning's lines, clear of the data).
    let room = 0.22 + 0.3 * spm.warning.len() as f64;
    let (y0, y1) = (lo - pad, hi + pad + room * (hi - lo).max(1.0));
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_top(0)
        .margin_right(18)
        .x_label_area_size(30)
        .y_label_area_size(56)
        .build_cartesian_2d(0f64..100f64, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .y_desc("SPM{t} (of the plotted curve)")
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .x_labels(6)
        .y_labels(4)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (100.0, 0.0)],
        BLACK.mix(0.3),
    )))?;
    for (s, e, _, sign) in &spm.clusters {
        let u = f64::from(*sign) * spm.threshold;
        let mut pts = vec![(*s, u)];
        pts.extend(
            (0..n)
                .map(|i| (pct(i), spm.t[i]))
                .filter(|(x, _)| x > s && x < e),
        );
        pts.push((*e, u));
        chart.draw_series(std::iter::once(Polygon::new(
            pts,
            SPM_COLOUR.mix(0.45).filled(),
        )))?;
    }
    let mut levels = vec![spm.tail_sign * spm.threshold];
    if spm.two_tailed {
        levels.push(-spm.tail_sign * spm.threshold);
    }
    for u in levels {
        chart.draw_series(DashedLineSeries::new(
            vec![(0.0, u), (100.0, u)],
            5,
            4,
            RGBColor(200, 30, 30).stroke_width(1),
        ))?;
    }
    chart.draw_series(LineSeries::new(
        (0..n).map(|i| (pct(i), spm.t[i])),
        SPM_COLOUR.stroke_width(2),
    ))?;
    chart.draw_series(std::iter::once(Text::new(
        spm.text(),
        (1.5, y1 - 0.04 * (y1 - y0)),
        font(12.0),
    )))?;
    for (i, line) in spm.warning.iter().enumerate() {
        chart.draw_series(std::iter::once(Text::new(
            line.clone(),
            (1.5, y1 - (0.16 + 0.12 * i as f64) * (y1 - y0)),
            font(12.0).color(&WARNING_COLOUR),
        )))?;
    }
    Ok(())
}

//! The F and T² fields of the study's designs over the gait cycle (ANOVA, ANCOVA,
//! Hotelling's T²), drawn as the SPM{t} strips are: the statistic over 0–100 % of
//! the cycle, its critical threshold dashed, the supra-threshold clusters shaded
//! with their cluster p, and the record's warning (or why there is no field) in
//! red. One figure per design (a design's entries, one per variable of an ANOVA,
//! are its panels); any `designs` entry with an F or T² field is drawn, whatever
//! the design, so a new design needs no figure code. When the residuals' normality
//! was asked (`--normality`), each panel has its K² field (spm1d's `normality.k2`,
//! a χ² field) to its right, drawn the same way: where K² crosses K²*, the
//! residuals are not normal there, and the permutation inference is the one to read.

use gait_study::p_value::{format_p, PStyle};
use gaitstats::analysis::{CurvesReport, FieldDesignCurves};
use gaitstats::stats::spm::{FieldRecord, FieldStat, Method, SpmWarningKind};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::spm_strip::{SPM_COLOUR, WARNING_COLOUR};
use super::{font, DrawResult, Figure};

/// The threshold's colour (as the SPM{t} strip's ±t*).
const THRESHOLD_COLOUR: RGBColor = RGBColor(200, 30, 30);

/// One F or T² field over the cycle.
#[derive(Debug, Clone)]
pub struct FieldPanel {
    /// What is tested: the variable (ANOVA) or the variables together (T²), with n.
    pub title: String,
    /// F, T² or the normality test's χ² (drawn as `F`, `T²`, `K²`).
    pub stat: FieldStat,
    /// The statistic at every sample (empty when not computable).
    pub z: Vec<f64>,
    /// The critical threshold (`None` when not computable).
    pub threshold: Option<f64>,
    /// `[df1, df2]`.
    pub df: Option<[f64; 2]>,
    /// `RFT` or `N permutations`.
    pub inference: String,
    /// (start, end, p) per cluster, % of cycle.
    pub clusters: Vec<(f64, f64, f64)>,
    /// The warning or the reason there is no field, one line per entry (red).
    pub note: Vec<String>,
}

/// `T²` for T2, `K²` for the normality test's χ² field (the figure's text), `F`
/// for F.
fn stat_text(stat: FieldStat) -> &'static str {
    match stat {
        FieldStat::T2 => "T²",
        FieldStat::X2 => "K²",
        _ => "F",
    }
}

/// The record's warning, or why the field is missing, in short lines.
fn note_lines(rec: &FieldRecord) -> Vec<String> {
    let s = stat_text(rec.stat);
    if let Some(w) = &rec.warning {
        return match w.kind {
            SpmWarningKind::DegenerateSmoothness => vec![
                format!(
                    "WARNING: degenerate smoothness (FWHM {:.1e} % of cycle): residuals",
                    rec.fwhm.unwrap_or(f64::NAN)
                ),
                format!("constant along the cycle; RFT's {s}* and p do not hold. Use spm-perm."),
            ],
            _ => vec![format!("WARNING: {}.", w.reason)],
        };
    }
    match (&rec.z, &rec.reason) {
        (None, Some(r)) => vec![format!("No SPM{{{s}}}: {r}.")],
        (None, None) => vec![format!("No SPM{{{s}}}: not computable.")],
        _ => Vec::new(),
    }
}

/// The entry's variables, joined with ` + ` (T²'s several).
fn variables(d: &FieldDesignCurves) -> String {
    let vars: Vec<&str> = d.variables.iter().map(|v| v.name()).collect();
    vars.join(" + ")
}

impl FieldPanel {
    /// The panel of one `designs` entry with an F or T² field (a two-way design's
    /// effect is in its figure's title: one figure per effect).
    pub fn of(d: &FieldDesignCurves) -> FieldPanel {
        FieldPanel::of_record(format!("{} (n = {})", variables(d), d.n), &d.spm)
    }

    /// The K² panel of the entry's residuals' normality, when it was asked.
    pub fn normality_of(d: &FieldDesignCurves) -> Option<FieldPanel> {
        let title = format!("{}: normality of the residuals (n = {})", variables(d), d.n);
        d.normality
            .as_ref()
            .map(|rec| FieldPanel::of_record(title, rec))
    }

    fn of_record(title: String, rec: &FieldRecord) -> FieldPanel {
        FieldPanel {
            title,
            stat: rec.stat,
            z: rec.z.clone().unwrap_or_default(),
            threshold: rec.threshold,
            df: rec.df,
            inference: match (rec.inference, rec.permutations, rec.exhaustive) {
                (Method::Permutation, Some(n), Some(true)) => format!("all {n} permutations"),
                (Method::Permutation, Some(n), _) => format!("{n} permutations"),
                _ => "RFT".to_owned(),
            },
            clusters: rec
                .clusters
                .iter()
                .map(|c| (c.start_pct, c.end_pct, c.p))
                .collect(),
            note: note_lines(rec),
        }
    }

    /// The text printed in the panel: the threshold, df, the inference and each
    /// cluster with its p.
    pub fn text(&self) -> String {
        let Some(u) = self.threshold else {
            return String::new();
        };
        // K² is χ² with df[1] degrees of freedom (spm1d's SPM_X2 keeps df (1, ν)).
        let df = match (self.stat, self.df) {
            (FieldStat::X2, Some([_, b])) => format!(", χ² {b:.0} df"),
            (_, Some([a, b])) => format!(", df ({a:.0}, {b:.2})"),
            (_, None) => String::new(),
        };
        let head = format!(
            "SPM{{{s}}} {s}* = {u:.2} ({}{df})",
            self.inference,
            s = stat_text(self.stat)
        );
        if self.clusters.is_empty() {
            return format!("{head}: no cluster");
        }
        let parts: Vec<String> = self
            .clusters
            .iter()
            .map(|(s, e, p)| {
                if *p < 1e-15 {
                    format!("{s:.0}–{e:.0} % p < 1e-15")
                } else {
                    format!("{s:.0}–{e:.0} % p = {}", format_p(*p, PStyle::Scientific))
                }
            })
            .collect();
        format!("{head}: {}", parts.join(", "))
    }

    /// Draws the field on `area`.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (Some(u), false) = (self.threshold, self.z.is_empty()) else {
            area.draw(&Text::new(self.title.clone(), (64, 12), font(15.0)))?;
            for (i, line) in self.note.iter().enumerate() {
                area.draw(&Text::new(
                    line.clone(),
                    (64, 44 + 20 * i as i32),
                    font(13.0).color(&WARNING_COLOUR),
                ))?;
            }
            return Ok(());
        };
        let z = &self.z;
        let n = z.len();
        let pct = |i: usize| 100.0 * i as f64 / (n - 1).max(1) as f64;
        let hi = z.iter().copied().fold(u, f64::max).max(1e-9);
        // Room above the data for the text (and the warning's lines).
        let room = 0.22 + 0.14 * self.note.len() as f64;
        let (y0, y1) = (0.0, hi * (1.06 + room));
        let mut chart = ChartBuilder::on(area)
            .caption(self.title.clone(), font(15.0))
            .margin(8)
            .margin_right(18)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..100f64, y0..y1)?;
        let digits = if hi < 10.0 { 1 } else { 0 };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("% of gait cycle")
            .y_desc(format!("SPM{{{}}}", stat_text(self.stat)))
            .label_style(font(12.0))
            .axis_desc_style(font(13.0))
            .x_labels(6)
            .y_labels(5)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.digits$}"))
            .draw()?;
        for (s, e, _) in &self.clusters {
            let mut pts = vec![(*s, u)];
            pts.extend(
                (0..n)
                    .map(|i| (pct(i), z[i]))
                    .filter(|(x, _)| x > s && x < e),
            );
            pts.push((*e, u));
            chart.draw_series(std::iter::once(Polygon::new(
                pts,
                SPM_COLOUR.mix(0.45).filled(),
            )))?;
        }
        chart.draw_series(DashedLineSeries::new(
            vec![(0.0, u), (100.0, u)],
            5,
            4,
            THRESHOLD_COLOUR.stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new(
            (0..n).map(|i| (pct(i), z[i])),
            SPM_COLOUR.stroke_width(2),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            self.text(),
            (1.5, y1 - 0.03 * (y1 - y0)),
            font(12.0),
        )))?;
        for (i, line) in self.note.iter().enumerate() {
            chart.draw_series(std::iter::once(Text::new(
                line.clone(),
                (1.5, y1 - (0.11 + 0.07 * i as f64) * (y1 - y0)),
                font(12.0).color(&WARNING_COLOUR),
            )))?;
        }
        Ok(())
    }
}

/// The figure of one F or T² design: a panel per entry (an ANOVA's variables).
#[derive(Debug, Clone)]
pub struct FieldFigure {
    /// The file stem: `spm-field-K`.
    pub name: String,
    /// The design's label (`gait_study::tables::field_design_label`).
    pub title: String,
    /// `F` or `T²` (the heading's statistic).
    pub stat: &'static str,
    /// One panel per entry.
    pub panels: Vec<FieldPanel>,
    /// Per panel, its residuals' K² field, drawn to its right; `None` for a panel
    /// without it (not asked, or a design without normality).
    pub normality: Vec<Option<FieldPanel>>,
}

/// Panel size, px.
const PANEL: (u32, u32) = (560, 300);
const COLUMNS: usize = 2;
/// Heading height, px.
const HEAD: u32 = 56;

impl FieldFigure {
    /// One figure per F or T² design of `reports`, in order (`spm-field-1`, …);
    /// entries of one design (same label) are its panels.
    pub fn of_reports(reports: &[CurvesReport]) -> Vec<FieldFigure> {
        let mut out: Vec<FieldFigure> = Vec::new();
        for d in reports
            .iter()
            .flat_map(|r| r.designs.iter().flatten())
            .filter_map(|e| e.field())
        {
            let title = gait_study::tables::field_design_label(d);
            let panel = FieldPanel::of(d);
            let normality = FieldPanel::normality_of(d);
            let f = match out.iter().position(|f| f.title == title) {
                Some(i) => &mut out[i],
                None => {
                    let k = out.len() + 1;
                    out.push(FieldFigure {
                        name: format!("spm-field-{k}"),
                        title,
                        stat: stat_text(d.spm.stat),
                        panels: Vec::new(),
                        normality: Vec::new(),
                    });
                    out.last_mut().expect("just pushed")
                }
            };
            f.panels.push(panel);
            f.normality.push(normality);
        }
        out
    }

    /// Whether any panel has its K² field beside it.
    fn has_normality(&self) -> bool {
        self.normality.iter().any(Option::is_some)
    }

    /// The figure (its index in `figures`, as [`FieldFigure::of_reports`] made them)
    /// that draws the entry `d`.
    pub fn index_of(figures: &[FieldFigure], d: &FieldDesignCurves) -> Option<usize> {
        let title = gait_study::tables::field_design_label(d);
        figures.iter().position(|f| f.title == title)
    }

    /// Columns and rows of panels: two panels a row, or with the normality one entry
    /// a row, its K² field beside it.
    fn grid(&self) -> (usize, usize) {
        if !self.has_normality() {
            let columns = self.panels.len().clamp(1, COLUMNS);
            (columns, self.panels.len().div_ceil(COLUMNS).max(1))
        } else {
            (2, self.panels.len().max(1))
        }
    }

    /// The report's caption of the figure.
    pub fn caption(&self) -> String {
        let normality = if !self.has_normality() {
            ""
        } else {
            " To the right of each, the normality of its residuals over the cycle: D'Agostino–Pearson K² at every sample (spm1d's normality.k2) with its RFT threshold K²* (dashed); where K² crosses K²* (shaded) the residuals are not normal there, and the permutation inference (--method spm-perm) is the one to read."
        };
        format!(
            "SPM{{{s}}} over the gait cycle, {}: the statistic (one-tailed) with its critical threshold {s}* (dashed) and the supra-threshold clusters shaded, each with its cluster p; a warning in red where the field cannot be trusted or is not computable.{normality}",
            self.title,
            s = self.stat
        )
    }
}

impl Figure for FieldFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let (columns, rows) = self.grid();
        (PANEL.0 * columns as u32, PANEL.1 * rows as u32 + HEAD)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (head, body) = root.split_vertically(HEAD);
        head.draw(&Text::new(
            format!("SPM{{{}}}, {}", self.stat, self.title),
            (10, 8),
            font(17.0),
        ))?;
        let (mut x, y) = (12, 40);
        head.draw(&PathElement::new(
            vec![(x, y), (x + 20, y)],
            SPM_COLOUR.stroke_width(2),
        ))?;
        let text = |t: String, x: &mut i32| -> DrawResult<DB> {
            head.draw(&Text::new(t.clone(), (*x + 26, y - 8), font(13.0)))?;
            let w = head
                .estimate_text_size(&t, &font(13.0))
                .map(|(w, _)| w as i32)
                .unwrap_or(8 * t.len() as i32);
            *x += 26 + w + 18;
            Ok(())
        };
        text(format!("SPM{{{}}}", self.stat), &mut x)?;
        head.draw(&PathElement::new(
            vec![(x, y), (x + 20, y)],
            THRESHOLD_COLOUR.stroke_width(1),
        ))?;
        text(format!("{}* (threshold)", self.stat), &mut x)?;
        head.draw(&Rectangle::new(
            [(x, y - 5), (x + 20, y + 5)],
            SPM_COLOUR.mix(0.45).filled(),
        ))?;
        text("cluster (p in each panel)".to_owned(), &mut x)?;
        if self.has_normality() {
            text("right: K² of the residuals".to_owned(), &mut x)?;
        }
        let (columns, rows) = self.grid();
        let cells = body.split_evenly((rows, columns));
        if !self.has_normality() {
            for (p, cell) in self.panels.iter().zip(cells.iter()) {
                p.draw(cell)?;
            }
        } else {
            for (i, (p, k)) in self.panels.iter().zip(&self.normality).enumerate() {
                p.draw(&cells[2 * i])?;
                if let Some(k) = k {
                    k.draw(&cells[2 * i + 1])?;
                }
            }
        }
        Ok(())
    }
}

//! Gait-cycle curves (the paper's Fig. 3): one panel per variable, each group's mean
//! with a ±SEM band over 0–100 % of the cycle, a dashed vertical line at each group's
//! mean toe-off, a bar under the curves where the uncorrected pointwise t-tests give
//! p < α, and the normal band (mean ± 1 SD of the normative set in use, by default
//! Schwartz et al. 2008 at free speed, named in the legend) behind them; beneath each
//! panel the SPM{t} of a − b with ±t* (dashed) and its supra-threshold clusters
//! shaded, each with its cluster p.
//!
//! Orientation ([`Signs`]): by default the curves are drawn as Plug-in Gait's Nexus
//! and Polygon draw them — dorsiflexion, flexion, internal rotation (and pelvic
//! protraction) up; `--signs paper` draws the paper's signs (plantarflexion, pelvic
//! retraction up). Each panel's y-axis states which; the SPM{t} strip's t is the t of
//! the plotted curve (a flipped variable flips t and its clusters' signs, not their
//! extent or p). Tables and JSON stay in the paper's signs.

use gait_study::p_value::{format_p, PStyle};
use gaitstats::analysis::{CurvesReport, VariableCurves};
use gaitstats::normative::NormativeSet;
use gaitstats::stats::spm::SpmRecord;
use gaitstats::stats::Variance;
use gaitstats::Parameter;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{font, group_colour, DrawResult, Figure, NORMAL_COLOUR, SIGNIFICANCE_COLOUR};

/// The sign convention a curve figure is drawn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Signs {
    /// Plug-in Gait's plotting orientation (Nexus, Polygon): dorsiflexion, flexion,
    /// internal rotation up (the default).
    #[default]
    Pig,
    /// The paper's signs: plantarflexion and pelvic retraction up.
    Paper,
}

impl Signs {
    /// The factor from the paper's sign of `parameter` to the plotted sign.
    pub fn factor(self, parameter: Parameter) -> f64 {
        match self {
            // Paper = sign × Plug-in Gait with sign ±1, so Plug-in Gait = sign × paper.
            Signs::Pig => parameter.curve_source().map_or(1.0, |(_, sign)| sign),
            Signs::Paper => 1.0,
        }
    }

    /// How the figure's heading names the orientation (each axis says which way is up).
    pub fn heading(self) -> &'static str {
        match self {
            Signs::Pig => "Plug-in Gait signs",
            Signs::Paper => "the paper's signs",
        }
    }
}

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

/// What the normal band's legend says: `normal ±1 SD (Schwartz et al. 2008, Free speed)`.
pub fn normal_label(set: &NormativeSet) -> String {
    format!("normal ±1 SD ({})", set.label())
}

/// Panel title and the direction that is positive, in the paper's signs.
pub fn title(parameter: Parameter) -> (&'static str, &'static str) {
    match parameter {
        Parameter::HipFlexion => ("Hip flexion", "flexion +"),
        Parameter::KneeFlexion => ("Knee flexion", "flexion +"),
        Parameter::AnklePlantarflexion => ("Ankle dorsi-/plantarflexion", "plantarflexion +"),
        Parameter::HipInternalRotation => ("Hip rotation", "internal +"),
        Parameter::PelvicRetraction => ("Pelvic rotation", "retraction +"),
        Parameter::FootProgression => ("Foot progression", "internal +"),
        Parameter::PelvisTilt => ("Pelvic tilt", "anterior +"),
        Parameter::PelvisObliquity => ("Pelvic obliquity", "up +"),
        Parameter::HipAdduction => ("Hip adduction", "adduction +"),
        Parameter::AnkleMoment => ("Ankle moment", "plantarflexor +"),
        Parameter::AnklePower => ("Ankle power", "generation +"),
        Parameter::Optional(c) => (c.name(), c.positive()),
        p => (p.name(), ""),
    }
}

/// Panel title and the y-axis text in `signs`: the unit, the direction up and the
/// convention, e.g. `deg, dorsiflexion + (Plug-in Gait)`.
pub fn axis(parameter: Parameter, signs: Signs) -> (&'static str, String) {
    let (name, paper) = title(parameter);
    let unit = parameter.unit();
    match signs {
        Signs::Paper => (name, format!("{unit}, {paper} (paper)")),
        Signs::Pig => {
            let up = match parameter {
                Parameter::AnklePlantarflexion => "dorsiflexion +",
                Parameter::PelvicRetraction => "internal (protraction) +",
                // Every other variable has the Plug-in Gait sign in the paper too.
                _ => paper,
            };
            let name = match parameter {
                Parameter::AnklePlantarflexion => "Ankle dors/plan",
                _ => name,
            };
            (name, format!("{unit}, {up} (Plug-in Gait)"))
        }
    }
}

/// One group's curve.
#[derive(Debug, Clone)]
pub struct GroupSeries {
    /// The group's name.
    pub group: String,
    /// Legs in the group.
    pub n: usize,
    /// Mean per sample (unit of the variable); `None` where not computable.
    pub mean: Vec<Option<f64>>,
    /// SEM per sample; `None` where not computable (one leg).
    pub sem: Vec<Option<f64>>,
    /// The group's mean toe-off, % of cycle.
    pub toe_off_pct: Option<f64>,
}

/// The normal band: mean ± SD on its own grid, and the set it comes from.
#[derive(Debug, Clone)]
pub struct NormalBand {
    /// Sample positions, % of cycle.
    pub pct: Vec<f64>,
    /// The normal mean at each sample (the variable's unit).
    pub mean: Vec<f64>,
    /// The normal SD at each sample.
    pub sd: Vec<f64>,
    /// The legend: [`normal_label`] of the set.
    pub label: String,
}

impl NormalBand {
    /// The band of `parameter` in the normative set, in the paper's signs (the table's
    /// Plug-in Gait curve times the parameter's sign; the SD unchanged). `None` for a
    /// variable the set does not have.
    pub fn of(set: &NormativeSet, parameter: Parameter) -> Option<NormalBand> {
        let (column, sign) = parameter.curve_source()?;
        let curve = set.column(column)?;
        Some(NormalBand {
            pct: curve.pct().to_vec(),
            mean: curve.mean().iter().map(|m| sign * m).collect(),
            sd: curve.sd().to_vec(),
            label: normal_label(set),
        })
    }
}

/// One variable's panel.
#[derive(Debug, Clone)]
pub struct CurvePanel {
    /// The variable drawn.
    pub parameter: Parameter,
    /// Sample positions, % of cycle.
    pub pct: Vec<f64>,
    /// Each group's curve, in the comparison's order.
    pub groups: Vec<GroupSeries>,
    /// Stretches where p < α: (start, end) % of cycle, both ends included.
    pub stretches: Vec<(f64, f64)>,
    /// The significance level of the bar and the SPM{t}.
    pub alpha: f64,
    /// The test behind the bar (`Student` or `Welch`).
    pub test: String,
    /// The normal band behind the curves (`None`: the set lacks the variable).
    pub normal: Option<NormalBand>,
    /// The SPM{t} drawn beneath the curves (none with method pointwise).
    pub spm: Option<SpmStrip>,
    /// The orientation drawn (the means, the band and t are already in it).
    pub signs: Signs,
}

impl CurvePanel {
    /// The panel of one variable of the library's curves report (paper's signs),
    /// drawn in `signs`; `normal` is in the paper's signs too.
    pub fn from_report(
        variable: &VariableCurves,
        report: &CurvesReport,
        normal: Option<NormalBand>,
        signs: Signs,
    ) -> CurvePanel {
        let f = signs.factor(variable.variable);
        let flip = |v: Option<f64>| v.map(|x| f * x);
        let normal = normal.map(|n| NormalBand {
            mean: n.mean.iter().map(|m| f * m).collect(),
            ..n
        });
        let rec = &variable.samples;
        let toe = |g: &str| {
            report
                .toe_off
                .iter()
                .find(|t| t.group == g)
                .and_then(|t| t.stats.mean)
        };
        CurvePanel {
            parameter: variable.variable,
            pct: rec.iter().map(|r| r.pct).collect(),
            groups: vec![
                GroupSeries {
                    group: report.group_a.clone(),
                    n: variable.n_a,
                    mean: rec.iter().map(|r| flip(r.mean_a)).collect(),
                    sem: rec.iter().map(|r| r.sem_a).collect(),
                    toe_off_pct: toe(&report.group_a),
                },
                GroupSeries {
                    group: report.group_b.clone(),
                    n: variable.n_b,
                    mean: rec.iter().map(|r| flip(r.mean_b)).collect(),
                    sem: rec.iter().map(|r| r.sem_b).collect(),
                    toe_off_pct: toe(&report.group_b),
                },
            ],
            stretches: variable
                .stretches
                .iter()
                .map(|s| (s.start_pct(), s.end_pct()))
                .collect(),
            alpha: report.alpha,
            test: match report.test {
                Variance::Welch => "Welch".to_owned(),
                _ => "Student".to_owned(),
            },
            normal,
            spm: variable
                .spm
                .as_ref()
                .and_then(|r| SpmStrip::from_record(r, f)),
            signs,
        }
    }

    /// The text printed under the panel's bar: where the groups differ.
    pub fn stretch_text(&self) -> String {
        let a = format!("p < {} ({}'s t, uncorrected)", self.alpha, self.test);
        if self.stretches.is_empty() {
            return format!("{a}: nowhere");
        }
        let parts: Vec<String> = self
            .stretches
            .iter()
            .map(|(s, e)| {
                if s == e {
                    format!("{s:.0} %")
                } else {
                    format!("{s:.0}–{e:.0} %")
                }
            })
            .collect();
        format!("{a}: {}", parts.join(", "))
    }

    /// (min, max) of everything drawn, with a margin.
    fn y_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for g in &self.groups {
            for (m, s) in g.mean.iter().zip(&g.sem) {
                if let Some(m) = m {
                    let s = s.unwrap_or(0.0);
                    lo = lo.min(m - s);
                    hi = hi.max(m + s);
                }
            }
        }
        if let Some(n) = &self.normal {
            for (m, s) in n.mean.iter().zip(&n.sd) {
                lo = lo.min(m - s);
                hi = hi.max(m + s);
            }
        }
        if !lo.is_finite() {
            return (-1.0, 1.0);
        }
        if hi - lo < 1.0 {
            lo -= 0.5;
            hi += 0.5;
        }
        let pad = 0.06 * (hi - lo);
        // Room under the curves for the significance bar.
        (lo - pad - 0.10 * (hi - lo), hi + pad)
    }

    /// Draws the panel on `area`: the curves, and the SPM{t} strip beneath them.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        match &self.spm {
            Some(spm) => {
                let h = area.dim_in_pixel().1;
                let (top, bottom) = area.split_vertically(h * 64 / 100);
                self.draw_curves(&top)?;
                draw_spm(spm, &bottom)
            }
            None => self.draw_curves(area),
        }
    }

    fn draw_curves<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (name, y_desc) = axis(self.parameter, self.signs);
        let (y0, y1) = self.y_range();
        let mut chart = ChartBuilder::on(area)
            .caption(name, font(19.0))
            .margin(8)
            .margin_right(18)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..100f64, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("% of gait cycle")
            .y_desc(y_desc)
            .label_style(font(13.0))
            .axis_desc_style(font(14.0))
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()?;
        if let Some(n) = &self.normal {
            let mut pts: Vec<(f64, f64)> = n
                .pct
                .iter()
                .zip(n.mean.iter().zip(&n.sd))
                .map(|(x, (m, s))| (*x, m + s))
                .collect();
            pts.extend(
                n.pct
                    .iter()
                    .zip(n.mean.iter().zip(&n.sd))
                    .rev()
                    .map(|(x, (m, s))| (*x, m - s)),
            );
            chart
                .draw_series(std::iter::once(Polygon::new(
                    pts,
                    NORMAL_COLOUR.mix(0.6).filled(),
                )))?
                .label(n.label.clone())
                .legend(|(x, y)| {
                    Rectangle::new(
                        [(x, y - 5), (x + 18, y + 5)],
                        NORMAL_COLOUR.mix(0.6).filled(),
                    )
                });
        }
        // Zero line.
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (100.0, 0.0)],
            BLACK.mix(0.3),
        )))?;
        for (i, g) in self.groups.iter().enumerate() {
            let colour = group_colour(i);
            // ±SEM band over each run of samples where both are defined.
            for run in runs(&self.pct, &g.mean, &g.sem) {
                let mut pts: Vec<(f64, f64)> = run.iter().map(|(x, m, s)| (*x, m + s)).collect();
                pts.extend(run.iter().rev().map(|(x, m, s)| (*x, m - s)));
                chart.draw_series(std::iter::once(Polygon::new(
                    pts,
                    colour.mix(0.25).filled(),
                )))?;
            }
            for run in mean_runs(&self.pct, &g.mean) {
                chart.draw_series(LineSeries::new(run, colour.stroke_width(2)))?;
            }
            if let Some(t) = g.toe_off_pct {
                chart.draw_series(DashedLineSeries::new(
                    vec![(t, y0), (t, y1)],
                    6,
                    4,
                    colour.stroke_width(1),
                ))?;
            }
        }
        // The significance bar under the curves; a one-sample stretch is 1 % wide.
        let bar_top = y0 + 0.05 * (y1 - y0);
        let bar_bottom = y0 + 0.015 * (y1 - y0);
        for (s, e) in &self.stretches {
            let (x0, x1) = ((s - 0.5).max(0.0), (e + 0.5).min(100.0));
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0, bar_top), (x1, bar_bottom)],
                SIGNIFICANCE_COLOUR.filled(),
            )))?;
        }
        chart.draw_series(std::iter::once(Text::new(
            self.stretch_text(),
            (1.5, y0 + 0.12 * (y1 - y0)),
            font(12.0),
        )))?;
        Ok(())
    }
}

/// The SPM{t} strip: t over the cycle, ±t* dashed, clusters shaded between t and t*.
fn draw_spm<DB: DrawingBackend>(spm: &SpmStrip, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
    let n = spm.t.len();
    let pct = |i: usize| 100.0 * i as f64 / (n - 1).max(1) as f64;
    let lo = spm.t.iter().copied().fold(-spm.threshold, f64::min);
    let hi = spm.t.iter().copied().fold(spm.threshold, f64::max);
    let pad = 0.08 * (hi - lo).max(1.0);
    // Room above for the strip's text.
    let (y0, y1) = (lo - pad, hi + pad + 0.22 * (hi - lo).max(1.0));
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
    Ok(())
}

/// Runs of consecutive samples with mean and SEM both defined.
fn runs(pct: &[f64], mean: &[Option<f64>], sem: &[Option<f64>]) -> Vec<Vec<(f64, f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64, f64)>> = vec![Vec::new()];
    for ((x, m), s) in pct.iter().zip(mean).zip(sem) {
        match (m, s) {
            (Some(m), Some(s)) => out.last_mut().expect("one run").push((*x, *m, *s)),
            _ => out.push(Vec::new()),
        }
    }
    out.retain(|r| r.len() >= 2);
    out
}

/// Runs of consecutive samples with a defined mean.
fn mean_runs(pct: &[f64], mean: &[Option<f64>]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (x, m) in pct.iter().zip(mean) {
        match m {
            Some(m) => out.last_mut().expect("one run").push((*x, *m)),
            None => out.push(Vec::new()),
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// The figure: panels in a grid (two columns, as the paper's Fig. 3).
#[derive(Debug, Clone)]
pub struct CurvesFigure {
    /// One panel per variable.
    pub panels: Vec<CurvePanel>,
    /// The normal band's legend (names the normative set in use).
    pub normal_label: String,
    /// The orientation drawn (named in the heading).
    pub signs: Signs,
}

/// Panel size, px.
const PANEL: (u32, u32) = (560, 360);
/// Panel height with the SPM{t} strip beneath, px.
const PANEL_WITH_SPM: u32 = 560;
const COLUMNS: usize = 2;
/// Title and legend height, px.
const HEAD: u32 = 64;

impl CurvesFigure {
    /// The curves figure of the library's curves report: one panel per variable, with
    /// the normal band of `set`, drawn in `signs`.
    pub fn from_report(report: &CurvesReport, set: &NormativeSet, signs: Signs) -> Self {
        let panels = report
            .variables
            .iter()
            .map(|v| CurvePanel::from_report(v, report, NormalBand::of(set, v.variable), signs))
            .collect();
        CurvesFigure {
            panels,
            normal_label: normal_label(set),
            signs,
        }
    }
}

impl Figure for CurvesFigure {
    fn name(&self) -> &str {
        "curves"
    }

    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(COLUMNS).max(1);
        let h = if self.panels.iter().any(|p| p.spm.is_some()) {
            PANEL_WITH_SPM
        } else {
            PANEL.1
        };
        (PANEL.0 * COLUMNS as u32, h * rows as u32 + HEAD)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (head, body) = root.split_vertically(HEAD);
        let groups: Vec<(String, usize)> = self
            .panels
            .first()
            .map(|p| p.groups.iter().map(|g| (g.group.clone(), g.n)).collect())
            .unwrap_or_default();
        let names: Vec<&str> = groups.iter().map(|g| g.0.as_str()).collect();
        head.draw(&Text::new(
            format!(
                "Gait-cycle curves, {} ({})",
                names.join(" vs "),
                self.signs.heading()
            ),
            (10, 8),
            font(17.0),
        ))?;
        // The legend, once for every panel.
        let y = 44;
        let mut x = 12;
        let entry = |text: String, x: &mut i32| -> DrawResult<DB> {
            head.draw(&Text::new(text.clone(), (*x + 26, y - 8), font(13.0)))?;
            let w = head
                .estimate_text_size(&text, &font(13.0))
                .map(|(w, _)| w as i32)
                .unwrap_or(8 * text.len() as i32);
            *x += 26 + w + 22;
            Ok(())
        };
        head.draw(&Rectangle::new(
            [(x, y - 6), (x + 20, y + 6)],
            NORMAL_COLOUR.mix(0.6).filled(),
        ))?;
        entry(self.normal_label.clone(), &mut x)?;
        for (i, (g, n)) in groups.iter().enumerate() {
            let c = group_colour(i);
            head.draw(&Rectangle::new(
                [(x, y - 5), (x + 20, y + 5)],
                c.mix(0.25).filled(),
            ))?;
            head.draw(&PathElement::new(
                vec![(x, y), (x + 20, y)],
                c.stroke_width(2),
            ))?;
            entry(format!("{g} (n = {n}) mean ± SEM"), &mut x)?;
        }
        head.draw(&PathElement::new(
            vec![(x + 10, y - 8), (x + 10, y + 8)],
            BLACK.stroke_width(1),
        ))?;
        entry("mean toe-off (dashed)".to_owned(), &mut x)?;
        head.draw(&Rectangle::new(
            [(x, y - 3), (x + 20, y + 3)],
            SIGNIFICANCE_COLOUR.filled(),
        ))?;
        let alpha = self.panels.first().map(|p| p.alpha).unwrap_or(0.05);
        entry(format!("uncorrected p < {alpha}"), &mut x)?;
        if self.panels.iter().any(|p| p.spm.is_some()) {
            // On the title's line (the legend's line is full).
            let (mut x, y) = (560, 16);
            head.draw(&PathElement::new(
                vec![(x, y), (x + 20, y)],
                SPM_COLOUR.stroke_width(2),
            ))?;
            head.draw(&Text::new(
                "SPM{t} of a − b (below each panel),".to_owned(),
                (x + 26, y - 8),
                font(13.0),
            ))?;
            x += 26 + 230;
            head.draw(&PathElement::new(
                vec![(x, y), (x + 20, y)],
                RGBColor(200, 30, 30).stroke_width(1),
            ))?;
            head.draw(&Text::new("±t*,".to_owned(), (x + 26, y - 8), font(13.0)))?;
            x += 26 + 34;
            head.draw(&Rectangle::new(
                [(x, y - 5), (x + 20, y + 5)],
                SPM_COLOUR.mix(0.45).filled(),
            ))?;
            head.draw(&Text::new(
                "cluster".to_owned(),
                (x + 26, y - 8),
                font(13.0),
            ))?;
        }
        let rows = self.panels.len().div_ceil(COLUMNS).max(1);
        let cells = body.split_evenly((rows, COLUMNS));
        for (p, cell) in self.panels.iter().zip(cells.iter()) {
            p.draw(cell)?;
        }
        Ok(())
    }
}

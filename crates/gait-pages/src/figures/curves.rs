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

use gaitstats::analysis::{CurvesReport, DesignCurves, VariableCurves};
use gaitstats::normative::NormativeSet;
use gaitstats::stats::Variance;
use gaitstats::Parameter;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::ci_band::CiStrip;
use super::spm_strip::{draw_spm, not_computable_lines};
pub use super::spm_strip::{warning_lines, SpmStrip, SPM_COLOUR, WARNING_COLOUR};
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
    /// Where an SPM{t} was asked but is not computable: why, in words (drawn in the
    /// strip's place; empty otherwise).
    pub spm_note: Vec<String>,
    /// The orientation drawn (the means, the band and t are already in it).
    pub signs: Signs,
    /// The confidence band of the mean difference a − b (when the study asks it),
    /// drawn between the curves and the SPM{t} strip.
    pub ci: Option<CiStrip>,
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
        let (a, b) = (
            report.group_a.clone().unwrap_or_default(),
            report.group_b.clone().unwrap_or_default(),
        );
        CurvePanel {
            parameter: variable.variable,
            pct: rec.iter().map(|r| r.pct).collect(),
            groups: vec![
                GroupSeries {
                    toe_off_pct: toe(&a),
                    group: a,
                    n: variable.n_a,
                    mean: rec.iter().map(|r| flip(r.mean_a)).collect(),
                    sem: rec.iter().map(|r| r.sem_a).collect(),
                },
                GroupSeries {
                    toe_off_pct: toe(&b),
                    group: b,
                    n: variable.n_b,
                    mean: rec.iter().map(|r| flip(r.mean_b)).collect(),
                    sem: rec.iter().map(|r| r.sem_b).collect(),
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
            spm_note: variable
                .spm
                .as_ref()
                .filter(|r| r.t.is_none())
                .map(not_computable_lines)
                .unwrap_or_default(),
            signs,
            ci: variable
                .ci
                .as_ref()
                .map(|c| CiStrip::of(c, f, variable.unit)),
        }
    }

    /// The panel of one paired design's variable: both members' curves (the two
    /// conditions, visits or legs; mean ± SEM over the pairs) and the SPM{t} of the
    /// pairs' differences beneath; no pointwise bar (the paired curves have none).
    pub fn from_design(d: &DesignCurves, normal: Option<NormalBand>, signs: Signs) -> CurvePanel {
        let f = signs.factor(d.variable);
        let flip = |v: &[Option<f64>]| v.iter().map(|x| x.map(|x| f * x)).collect();
        let normal = normal.map(|n| NormalBand {
            mean: n.mean.iter().map(|m| f * m).collect(),
            ..n
        });
        let q = d.mean_a.len();
        CurvePanel {
            parameter: d.variable,
            pct: (0..q)
                .map(|i| 100.0 * i as f64 / (q.max(2) - 1) as f64)
                .collect(),
            groups: vec![
                GroupSeries {
                    group: d.a.clone(),
                    n: d.n_pairs,
                    mean: flip(&d.mean_a),
                    sem: d.sem_a.clone(),
                    toe_off_pct: d.toe_off_a,
                },
                GroupSeries {
                    group: d.b.clone(),
                    n: d.n_pairs,
                    mean: flip(&d.mean_b),
                    sem: d.sem_b.clone(),
                    toe_off_pct: d.toe_off_b,
                },
            ],
            stretches: Vec::new(),
            alpha: d.spm.alpha,
            test: String::new(),
            normal,
            spm: SpmStrip::from_record(&d.spm, f),
            spm_note: if d.spm.t.is_none() {
                not_computable_lines(&d.spm)
            } else {
                Vec::new()
            },
            signs,
            ci: d.ci.as_ref().map(|c| CiStrip::of(c, f, d.unit)),
        }
    }

    /// Whether a strip is drawn beneath the curves (an SPM{t}, or why there is none).
    pub fn has_strip(&self) -> bool {
        self.spm.is_some() || !self.spm_note.is_empty() || self.ci.is_some()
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
        if !self.has_strip() {
            return self.draw_curves(area);
        }
        let h = area.dim_in_pixel().1;
        let bottom = match &self.ci {
            Some(ci) => {
                let (curves, rest) = area.split_vertically(h * 50 / 100);
                let (band, strip) = rest.split_vertically(h * 22 / 100);
                self.draw_curves(&curves)?;
                ci.draw(&band)?;
                strip
            }
            None => {
                let (curves, strip) = area.split_vertically(h * 64 / 100);
                self.draw_curves(&curves)?;
                strip
            }
        };
        match &self.spm {
            Some(spm) => draw_spm(spm, &bottom),
            None => {
                for (i, line) in self.spm_note.iter().enumerate() {
                    bottom.draw(&Text::new(
                        line.clone(),
                        (64, 24 + 20 * i as i32),
                        font(13.0).color(&WARNING_COLOUR),
                    ))?;
                }
                Ok(())
            }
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
        if !self.test.is_empty() {
            chart.draw_series(std::iter::once(Text::new(
                self.stretch_text(),
                (1.5, y0 + 0.12 * (y1 - y0)),
                font(12.0),
            )))?;
        }
        Ok(())
    }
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
    /// The file stem: `curves`, or `curves-<design>` for a paired design.
    pub name: String,
    /// What the curves are: `hemiplegia vs diplegia`, or the design's label.
    pub title: String,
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
/// Panel height with the confidence band and the SPM{t} strip beneath, px.
const PANEL_WITH_CI: u32 = 760;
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
        let title = match (&report.group_a, &report.group_b) {
            (Some(a), Some(b)) => format!("{a} vs {b}"),
            _ => String::new(),
        };
        CurvesFigure {
            name: "curves".to_owned(),
            title,
            panels,
            normal_label: normal_label(set),
            signs,
        }
    }
}

impl CurvesFigure {
    /// One figure per paired design of the report (by condition, by visit,
    /// left–right; per group and condition): a panel per variable with both members'
    /// curves and the SPM{t} of the pairs' differences. `label` names each design
    /// (`gait_study::tables::design_label`), in the figure's title and its file stem.
    pub fn from_designs(
        report: &CurvesReport,
        set: &NormativeSet,
        signs: Signs,
        label: impl Fn(&DesignCurves) -> String,
    ) -> Vec<CurvesFigure> {
        let mut out: Vec<CurvesFigure> = Vec::new();
        for d in report.designs.iter().flatten().filter_map(|e| e.paired()) {
            let title = label(d);
            let panel = CurvePanel::from_design(d, NormalBand::of(set, d.variable), signs);
            match out.iter_mut().find(|f| f.title == title) {
                Some(f) => f.panels.push(panel),
                None => {
                    let k = out.len() + 1;
                    out.push(CurvesFigure {
                        name: format!("curves-design-{k}"),
                        title,
                        panels: vec![panel],
                        normal_label: normal_label(set),
                        signs,
                    });
                }
            }
        }
        out
    }
}

impl CurvesFigure {
    /// The figure (its index in `figures`, as [`CurvesFigure::of_reports`] made them)
    /// that draws the paired design `d`.
    pub fn design_index(figures: &[CurvesFigure], d: &DesignCurves) -> Option<usize> {
        let title = gait_study::tables::design_label(d);
        figures
            .iter()
            .position(|f| f.name.starts_with("curves-design-") && f.title == title)
    }

    /// Every curve figure of the study's comparisons, in order: per comparison the
    /// groups' curves (`curves`, then `curves-2`, …; none when it compares no groups)
    /// and its paired designs' figures (`curves-design-K`).
    pub fn of_reports(
        reports: &[CurvesReport],
        set: &NormativeSet,
        signs: Signs,
    ) -> Vec<CurvesFigure> {
        let mut out = Vec::new();
        for (i, report) in reports.iter().enumerate() {
            if report.group_a.is_some() {
                let mut fig = CurvesFigure::from_report(report, set, signs);
                if i > 0 {
                    fig.name = format!("curves-{}", i + 1);
                }
                out.push(fig);
            }
            let label = gait_study::tables::design_label;
            out.extend(CurvesFigure::from_designs(report, set, signs, label));
        }
        out
    }
}

impl Figure for CurvesFigure {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(COLUMNS).max(1);
        let h = if self.panels.iter().any(|p| p.ci.is_some()) {
            PANEL_WITH_CI
        } else if self.panels.iter().any(CurvePanel::has_strip) {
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
        head.draw(&Text::new(
            format!(
                "Gait-cycle curves, {} ({})",
                self.title,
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
        let pointwise = self.panels.iter().any(|p| !p.test.is_empty());
        head.draw(&PathElement::new(
            vec![(x + 10, y - 8), (x + 10, y + 8)],
            BLACK.stroke_width(1),
        ))?;
        entry("mean toe-off (dashed)".to_owned(), &mut x)?;
        if pointwise {
            head.draw(&Rectangle::new(
                [(x, y - 3), (x + 20, y + 3)],
                SIGNIFICANCE_COLOUR.filled(),
            ))?;
            let alpha = self.panels.first().map(|p| p.alpha).unwrap_or(0.05);
            entry(format!("uncorrected p < {alpha}"), &mut x)?;
        }
        if self.panels.iter().any(|p| p.spm.is_some()) {
            // On the title's line (the legend's line is full), after the title.
            let title_w = head
                .estimate_text_size(&self.title, &font(17.0))
                .map(|(w, _)| w as i32)
                .unwrap_or(0);
            let (mut x, y) = (560.max(title_w + 330), 16);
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

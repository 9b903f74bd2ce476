//! Scatter plots of the study's correlations (in the paper's study plantarflexion
//! against pelvic retraction and against hip internal rotation), per group,
//! condition and window, one leg per point, with ρ, its p and n printed in the
//! panel; the caption names the study's own variables ([`ScatterFigure::caption`]).

use gait_study::p_value::{format_p, PStyle};
use gait_study::ClinicalData;
use gaitstats::analysis::{AnalysisReport, CorrMethod};
use gaitstats::normative::{NormativeTable, DEFAULT_SPEED};
use gaitstats::{ParamTable, Parameter};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{font, group_colour, DrawResult, Figure};

/// One correlation's panel.
#[derive(Debug, Clone)]
pub struct ScatterPanel {
    /// The group (with its condition, if any), as the panel's title names it.
    pub group: String,
    /// Index of the group (its colour).
    pub group_index: usize,
    /// The window of the parameters (`leg-level` for leg-level ones).
    pub window: String,
    /// The parameter on the x axis.
    pub x: Parameter,
    /// The parameter on the y axis.
    pub y: Parameter,
    /// One point per leg (x, y), units of the parameters.
    pub points: Vec<(f64, f64)>,
    /// ρ, p, n of the library's result; `None` with the reason when not computable.
    pub rho: Option<f64>,
    /// p of ρ.
    pub p: Option<f64>,
    /// Legs with both values.
    pub n: usize,
    /// Why ρ is not computable, when it is not.
    pub reason: Option<String>,
}

impl ScatterPanel {
    /// The statistics line printed in the panel.
    pub fn stats_text(&self) -> String {
        match (self.rho, self.p) {
            (Some(r), Some(p)) => format!(
                "ρ = {r:.3}, p = {}, n = {}",
                format_p(p, PStyle::Scientific),
                self.n
            ),
            _ => format!(
                "ρ not computable ({}), n = {}",
                self.reason.as_deref().unwrap_or("no result"),
                self.n
            ),
        }
    }

    /// Draws the panel on `area`.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let range = |v: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            if !lo.is_finite() {
                return (-1.0, 1.0);
            }
            let span = (hi - lo).max(1.0);
            (lo - 0.08 * span, hi + 0.08 * span)
        };
        let (x0, x1) = range(&mut self.points.iter().map(|p| p.0));
        let (y0, y1) = range(&mut self.points.iter().map(|p| p.1));
        // Room above the points for the statistics.
        let y1 = y1 + 0.18 * (y1 - y0);
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{} — {}", self.group, self.window), font(16.0))
            .margin(8)
            .x_label_area_size(42)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(format!("{} ({})", label(self.x), self.x.unit()))
            .y_desc(format!("{} ({})", label(self.y), self.y.unit()))
            .label_style(font(12.0))
            .axis_desc_style(font(13.0))
            .x_labels(5)
            .y_labels(5)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()?;
        let colour = group_colour(self.group_index);
        chart.draw_series(
            self.points
                .iter()
                .map(|p| Circle::new(*p, 3, colour.mix(0.75).filled())),
        )?;
        chart.draw_series(std::iter::once(Text::new(
            self.stats_text(),
            (x0 + 0.03 * (x1 - x0), y1 - 0.04 * (y1 - y0)),
            font(13.0),
        )))?;
        Ok(())
    }
}

/// `Spearman` or `Pearson`, as the figure names a correlation's method.
fn method_name(method: &CorrMethod) -> String {
    let mut c = method.name().chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// The parameter as an axis label (words, not the snake-case name).
pub fn label(p: Parameter) -> String {
    p.name().replace('_', " ")
}

/// The figure: a grid of panels, one row per group.
#[derive(Debug, Clone)]
pub struct ScatterFigure {
    /// One panel per correlation, row by row.
    pub panels: Vec<ScatterPanel>,
    /// Panels per row.
    pub columns: usize,
    /// The methods of the correlations drawn (`Spearman`, `Pearson`), in order.
    pub methods: Vec<String>,
}

/// `a`, `a and b`, `a, b and c`.
fn words(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

impl ScatterFigure {
    /// The figure's caption from the study's own correlations: `ankle plantarflexion
    /// against pelvic retraction and hip internal rotation, …`, one point per leg.
    pub fn caption(&self) -> String {
        let mut pairs: Vec<(String, Vec<String>)> = Vec::new();
        for p in &self.panels {
            let (x, y) = (label(p.x), label(p.y));
            match pairs.iter_mut().find(|(px, _)| *px == x) {
                Some((_, ys)) if !ys.contains(&y) => ys.push(y),
                Some(_) => {}
                None => pairs.push((x, vec![y])),
            }
        }
        let what: Vec<String> = pairs
            .iter()
            .map(|(x, ys)| format!("{x} against {}", words(ys)))
            .collect();
        let mut first = what.join("; ");
        if let Some(c) = first.get(..1) {
            first = c.to_uppercase() + &first[1..];
        }
        format!(
            "{first} ({} correlations), one point per leg, per group, condition and window; \
             ρ, p and n are those of the correlations table.",
            words(&self.methods)
        )
    }
}

const PANEL: (u32, u32) = (380, 330);

impl ScatterFigure {
    /// One panel per correlation of the analysis: ρ, p and n are the analysis' own; the
    /// points are the per-leg parameters the correlation was computed on (the legs of
    /// the group with both values; the unit is the leg).
    pub fn from_analysis(clinic: &ClinicalData, report: &AnalysisReport) -> Self {
        let mut params = ParamTable::compute(&clinic.cohort, &clinic.kinematics, &report.windows);
        // The leg-level parameters' values, as the analysis computed them.
        let inputs = clinic.leg_inputs();
        let shipped = NormativeTable::schwartz2008()
            .and_then(|t| t.at_speed(DEFAULT_SPEED))
            .ok();
        if let Some(set) = inputs.normative.or(shipped.as_ref()) {
            if let Ok(p) = params.clone().with_gait_indices(&clinic.kinematics, set) {
                params = p;
            }
        }
        if let Some(st) = inputs.spatiotemporal {
            params = params.with_spatiotemporal(st);
        }
        let mut groups: Vec<&str> = Vec::new();
        for c in &report.correlations {
            if !groups.contains(&c.group.as_str()) {
                groups.push(&c.group);
            }
        }
        let panels: Vec<ScatterPanel> = report
            .correlations
            .iter()
            .map(|c| {
                let window = c.window.as_deref().unwrap_or("");
                let points: Vec<(f64, f64)> = params
                    .legs()
                    .iter()
                    .filter(|l| l.group == c.group)
                    .filter(|l| c.condition.is_none() || l.key.condition == c.condition)
                    .filter_map(|l| {
                        Some((params.value(l, c.x, window)?, params.value(l, c.y, window)?))
                    })
                    .collect();
                ScatterPanel {
                    group: match &c.condition {
                        Some(cond) => format!("{} ({cond})", c.group),
                        None => c.group.clone(),
                    },
                    group_index: groups.iter().position(|g| *g == c.group).unwrap_or(0),
                    window: c.window.clone().unwrap_or_else(|| "leg-level".to_owned()),
                    x: c.x,
                    y: c.y,
                    points,
                    rho: c.stats.rho,
                    p: c.stats.p,
                    n: c.stats.n,
                    reason: c.stats.reason.clone(),
                }
            })
            .collect();
        let per_group = panels.len() / groups.len().max(1);
        let mut methods: Vec<String> = Vec::new();
        for c in &report.correlations {
            let m = method_name(&c.method);
            if !methods.contains(&m) {
                methods.push(m);
            }
        }
        ScatterFigure {
            panels,
            columns: per_group.clamp(1, 4),
            methods,
        }
    }
}

impl Figure for ScatterFigure {
    fn name(&self) -> &str {
        "scatter"
    }

    fn size(&self) -> (u32, u32) {
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        (PANEL.0 * cols as u32, PANEL.1 * rows as u32 + 36)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (head, body) = root.split_vertically(36);
        head.draw(&Text::new(
            format!(
                "{} correlations, one point per leg (the paper's signs)",
                words(&self.methods)
            ),
            (10, 8),
            font(17.0),
        ))?;
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        let cells = body.split_evenly((rows, cols));
        for (p, cell) in self.panels.iter().zip(cells.iter()) {
            p.draw(cell)?;
        }
        Ok(())
    }
}

//! The single-patient figures of `gaitkit patient`: one small panel per variable in the
//! conventional Plug-in Gait layout (each leg's mean ± SD over its trials, optionally
//! each trial as a thin line, vertical lines across the panel at the leg's foot off
//! (solid) and the opposite foot's off and contact (dashed), left red and right green,
//! earlier visits dashed, over the normal band, under a strip of Perry's gait phases),
//! and the Movement Analysis Profile (Baker et al. 2009) as a bar chart.

use plotters::coord::Shift;
use plotters::prelude::*;

use gait_study::patient::LegEvents;

use super::curves::NormalBand;
use super::{font, DrawResult, Figure, NORMAL_COLOUR};

/// Perry's phases of the gait cycle (Perry J, Burnfield JM. Gait Analysis: Normal and
/// Pathological Function, 2nd ed., 2010) at their nominal timing in normal gait, % of
/// cycle: loading response, mid stance, terminal stance, pre-swing, initial, mid and
/// terminal swing.
pub const PERRY_PHASES: [(&str, f64, f64); 7] = [
    ("LR", 0.0, 10.0),
    ("MSt", 10.0, 30.0),
    ("TSt", 30.0, 50.0),
    ("PSw", 50.0, 60.0),
    ("ISw", 60.0, 73.0),
    ("MSw", 73.0, 87.0),
    ("TSw", 87.0, 100.0),
];

/// The field's colour of the left leg (red).
pub const LEFT_COLOUR: RGBColor = RGBColor(214, 39, 40);
/// The field's colour of the right leg (green).
pub const RIGHT_COLOUR: RGBColor = RGBColor(0, 140, 60);

/// The colour of a side (`true` = left).
pub fn side_colour(left: bool) -> RGBColor {
    if left {
        LEFT_COLOUR
    } else {
        RIGHT_COLOUR
    }
}

/// One leg at one visit (or condition) in a panel.
#[derive(Debug, Clone)]
pub struct LegSeries {
    /// The left leg (red), else the right (green).
    pub left: bool,
    /// 0 for the first visit shown, 1 for the second, …: earlier ones are dashed.
    pub visit_index: usize,
    /// How many visits the page shows (the last is drawn solid).
    pub visits: usize,
    /// Mean over trials at 0, 1, …, 100 % (NaN where missing).
    pub mean: Vec<f64>,
    /// SD over trials at each sample (NaN where fewer than two trials).
    pub sd: Vec<f64>,
    /// Each trial's curve (drawn as thin lines; empty: not overlaid).
    pub trials: Vec<Vec<f64>>,
    /// The leg's mean events, % of cycle.
    pub events: LegEvents,
}

impl LegSeries {
    fn solid(&self) -> bool {
        self.visit_index + 1 == self.visits
    }
}

/// One variable's panel.
#[derive(Debug, Clone)]
pub struct PatientPanel {
    /// Element id and file stem (`panel-knee_flexion`).
    pub id: String,
    /// The variable, as the panel's title.
    pub title: String,
    /// Axis text: unit and the positive direction (`deg, flexion +`).
    pub y_desc: String,
    /// Each leg at each session shown.
    pub series: Vec<LegSeries>,
    /// The normal band behind the curves (`None`: the set lacks the variable).
    pub normal: Option<NormalBand>,
    /// Width and height, px ([`PANEL`], or [`PANEL_NARROW`] in a four-column grid).
    pub size: (u32, u32),
}

/// A panel of a three-column grid, px.
pub const PANEL: (u32, u32) = (380, 260);
/// A panel of a four-column grid (the kinetics), px: drawn smaller so that its text
/// keeps its size on the page.
pub const PANEL_NARROW: (u32, u32) = (300, 240);

/// The share of the panel's height above the data kept for the strip of Perry's phases.
const PHASE_STRIP: f64 = 0.11;

impl PatientPanel {
    fn y_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for s in &self.series {
            for (m, sd) in s.mean.iter().zip(&s.sd) {
                if m.is_finite() {
                    let sd = if sd.is_finite() { *sd } else { 0.0 };
                    lo = lo.min(m - sd);
                    hi = hi.max(m + sd);
                }
            }
            for v in s.trials.iter().flatten().filter(|v| v.is_finite()) {
                lo = lo.min(*v);
                hi = hi.max(*v);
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
        (lo - pad, hi + pad)
    }
}

/// Runs of consecutive samples (x = index, % of cycle) where `ok` holds.
fn runs(n: usize, ok: impl Fn(usize) -> bool) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = None;
    for k in 0..=n {
        match (k < n && ok(k), start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push(s..k);
                start = None;
            }
            _ => {}
        }
    }
    out
}

impl Figure for PatientPanel {
    fn name(&self) -> &str {
        &self.id
    }

    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (y0, data_top) = self.y_range();
        // The strip of Perry's phases above the data.
        let y1 = data_top + PHASE_STRIP * (data_top - y0);
        let decimals = if data_top - y0 < 4.0 { 1 } else { 0 };
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, font(17.0))
            .margin(6)
            .margin_right(12)
            .x_label_area_size(38)
            .y_label_area_size(54)
            .build_cartesian_2d(0f64..100f64, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("% of gait cycle")
            .y_desc(self.y_desc.clone())
            .label_style(font(12.0))
            .axis_desc_style(font(12.0))
            .x_labels(6)
            .y_labels(5)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| {
                if *v > data_top {
                    String::new()
                } else {
                    format!("{v:.decimals$}")
                }
            })
            .draw()?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, data_top), (100.0, y1)],
            RGBColor(238, 238, 238).filled(),
        )))?;
        for (label, a, b) in PERRY_PHASES {
            if a > 0.0 {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(a, data_top), (a, y1)],
                    BLACK.mix(0.35),
                )))?;
            }
            chart.draw_series(std::iter::once(Text::new(
                label,
                (
                    0.5 * (a + b) - 0.9 * label.len() as f64,
                    y1 - 0.2 * (y1 - data_top),
                ),
                font(9.5),
            )))?;
        }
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
            chart.draw_series(std::iter::once(Polygon::new(
                pts,
                NORMAL_COLOUR.mix(0.6).filled(),
            )))?;
        }
        if y0 < 0.0 && data_top > 0.0 {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), (100.0, 0.0)],
                BLACK.mix(0.3),
            )))?;
        }
        for s in &self.series {
            let c = side_colour(s.left);
            let n = s.mean.len();
            for trial in &s.trials {
                for r in runs(trial.len(), |k| trial[k].is_finite()) {
                    let pts: Vec<(f64, f64)> = r.map(|k| (k as f64, trial[k])).collect();
                    chart.draw_series(LineSeries::new(pts, c.mix(0.55).stroke_width(1)))?;
                }
            }
            // ± SD band where mean and SD are both defined.
            for r in runs(n, |k| s.mean[k].is_finite() && s.sd[k].is_finite()) {
                if r.len() < 2 {
                    continue;
                }
                let mut pts: Vec<(f64, f64)> =
                    r.clone().map(|k| (k as f64, s.mean[k] + s.sd[k])).collect();
                pts.extend(r.rev().map(|k| (k as f64, s.mean[k] - s.sd[k])));
                let alpha = if s.solid() { 0.18 } else { 0.10 };
                chart.draw_series(std::iter::once(Polygon::new(pts, c.mix(alpha).filled())))?;
            }
            for r in runs(n, |k| s.mean[k].is_finite()) {
                let pts: Vec<(f64, f64)> = r.map(|k| (k as f64, s.mean[k])).collect();
                if s.solid() {
                    chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
                } else {
                    chart.draw_series(DashedLineSeries::new(pts, 5, 4, c.stroke_width(2)))?;
                }
            }
            // The leg's foot off (solid), the opposite foot's off and contact (dashed),
            // across the data (not the phase strip).
            let width = if s.solid() { 2 } else { 1 };
            let e = s.events;
            if e.foot_off.is_finite() {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(e.foot_off, y0), (e.foot_off, data_top)],
                    c.stroke_width(width),
                )))?;
            }
            for t in [e.opposite_foot_off, e.opposite_foot_contact]
                .into_iter()
                .flatten()
                .filter(|t| t.is_finite())
            {
                chart.draw_series(DashedLineSeries::new(
                    vec![(t, y0), (t, data_top)],
                    4,
                    4,
                    c.stroke_width(width),
                ))?;
            }
        }
        Ok(())
    }
}

/// One bar group of the MAP: a variable's GVS, or a GPS.
#[derive(Debug, Clone)]
pub struct MapGroup {
    /// The variable (or `GPS`, `Overall GPS`) under the group.
    pub label: String,
    /// (left?, visit index, value, deg); `left = None` for the overall GPS.
    pub bars: Vec<(Option<bool>, usize, Option<f64>)>,
}

/// The Movement Analysis Profile: the nine GVS of each leg, each leg's GPS and the
/// overall GPS, per visit.
#[derive(Debug, Clone)]
pub struct MapFigure {
    /// The bar groups, left to right.
    pub groups: Vec<MapGroup>,
    /// How many sessions the page shows (earlier ones pale).
    pub visits: usize,
    /// The normative set, named under the chart.
    pub normative: String,
}

const MAP_SIZE: (u32, u32) = (1140, 360);

impl Figure for MapFigure {
    fn name(&self) -> &str {
        "map"
    }

    fn size(&self) -> (u32, u32) {
        MAP_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (w, h) = MAP_SIZE;
        let (left, right, top, bottom) = (64i32, 12i32, 30i32, h as i32 - 70);
        root.draw(&Text::new(
            "Movement Analysis Profile: GVS per variable, GPS per leg and overall (deg)",
            (left, 6),
            font(15.0),
        ))?;
        let max = self
            .groups
            .iter()
            .flat_map(|g| g.bars.iter().filter_map(|b| b.2))
            .fold(0.0f64, f64::max);
        // A round axis maximum.
        let step = if max > 20.0 {
            5.0
        } else if max > 8.0 {
            2.0
        } else {
            1.0
        };
        let ymax = ((max / step).floor() + 1.0) * step;
        let y = |v: f64| bottom - ((v / ymax) * f64::from(bottom - top)).round() as i32;
        // Axis and grid.
        let mut v = 0.0;
        while v <= ymax + 1e-9 {
            let yy = y(v);
            root.draw(&PathElement::new(
                vec![(left, yy), (w as i32 - right, yy)],
                BLACK.mix(if v == 0.0 { 0.8 } else { 0.12 }),
            ))?;
            root.draw(&Text::new(
                format!("{v:.0}"),
                (left - 26, yy - 7),
                font(11.0),
            ))?;
            v += step;
        }
        root.draw(&PathElement::new(vec![(left, top), (left, bottom)], BLACK))?;
        let n = self.groups.len().max(1) as i32;
        let gw = (w as i32 - left - right) / n;
        for (i, g) in self.groups.iter().enumerate() {
            let x0 = left + i as i32 * gw;
            let nb = g.bars.len().max(1) as i32;
            let bw = ((gw - 14) / nb).min(26);
            let start = x0 + (gw - bw * nb) / 2;
            for (j, (side, visit, value)) in g.bars.iter().enumerate() {
                let c = match side {
                    Some(l) => side_colour(*l),
                    None => RGBColor(60, 60, 60),
                };
                let solid = visit + 1 == self.visits;
                let bx = start + j as i32 * bw;
                match value {
                    Some(v) => {
                        root.draw(&Rectangle::new(
                            [(bx + 1, y(*v)), (bx + bw - 1, bottom)],
                            c.mix(if solid { 0.9 } else { 0.4 }).filled(),
                        ))?;
                    }
                    None => {
                        root.draw(&Text::new("–", (bx + bw / 2 - 3, bottom - 14), font(11.0)))?;
                    }
                }
            }
            // The label under the group, on up to two lines.
            let words: Vec<&str> = g.label.split(' ').collect();
            let (l1, l2) = if words.len() > 1 {
                (words[0].to_owned(), words[1..].join(" "))
            } else {
                (g.label.clone(), String::new())
            };
            for (k, line) in [l1, l2].iter().enumerate() {
                let tw = root
                    .estimate_text_size(line, &font(12.0))
                    .map(|(w, _)| w as i32)
                    .unwrap_or(7 * line.len() as i32);
                root.draw(&Text::new(
                    line.clone(),
                    (x0 + (gw - tw) / 2, bottom + 6 + 15 * k as i32),
                    font(12.0),
                ))?;
            }
            if i > 0 && g.label.contains("GPS") && !self.groups[i - 1].label.contains("GPS") {
                root.draw(&PathElement::new(
                    vec![(x0, top), (x0, bottom + 36)],
                    BLACK.mix(0.4),
                ))?;
            }
        }
        root.draw(&Text::new(
            format!("normal reference: {}", self.normative),
            (left, h as i32 - 22),
            font(12.0),
        ))?;
        Ok(())
    }
}

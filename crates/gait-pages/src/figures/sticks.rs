//! Stick figures of the model (the paper's Figs. 1 and 2): every body as a line
//! between its landmarks, at the start posture (grey) and at muscle recoil (colour),
//! in lateral, frontal and top views, one row per posture, one figure per muscle
//! condition. Every view is drawn to scale (equal metres per pixel on both axes, the
//! same scale in every row of a figure), with a 0.2 m scale bar.

use plotters::coord::Shift;
use plotters::prelude::*;
use triceps_sim::{Model, Muscle, RunResult, Segment};

use super::{font, DrawResult, Figure};

/// A view of the lab frame (X forward, Y left, Z up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// From the right side: horizontal X (forward to the right), vertical Z.
    Lateral,
    /// From the front, facing the subject: horizontal Y (its left on the viewer's
    /// right), vertical Z.
    Frontal,
    /// From above: horizontal −Y (the subject's left on the viewer's left), vertical X
    /// (forward up).
    Top,
}

impl View {
    /// The three views, in the figure's column order.
    pub const ALL: [View; 3] = [View::Lateral, View::Frontal, View::Top];

    /// Column heading, with the axes shown.
    pub fn heading(self) -> &'static str {
        match self {
            View::Lateral => "lateral (X forward →, Z up)",
            View::Frontal => "frontal (Y left →, Z up)",
            View::Top => "top (Y left ←, X forward up)",
        }
    }

    /// (horizontal, vertical) of a lab point in this view, m.
    pub fn project(self, p: [f64; 3]) -> (f64, f64) {
        match self {
            View::Lateral => (p[0], p[2]),
            View::Frontal => (p[1], p[2]),
            View::Top => (-p[1], p[0]),
        }
    }
}

/// One run drawn: its start and end segments.
#[derive(Debug, Clone)]
pub struct StickRun {
    /// The start posture's name.
    pub posture: String,
    /// Whether the leg recoiled before t_max.
    pub recoiled: bool,
    /// Time of the reading (recoil, or t_max), s.
    pub recoil_time_s: f64,
    /// The segments at the start.
    pub start: Vec<Segment>,
    /// The segments at the reading.
    pub end: Vec<Segment>,
}

impl StickRun {
    /// The row label: posture and the time of the end configuration.
    pub fn label(&self) -> String {
        if self.recoiled {
            format!("{}: recoil at {:.3} s", self.posture, self.recoil_time_s)
        } else {
            format!(
                "{}: no recoil, t = {:.3} s",
                self.posture, self.recoil_time_s
            )
        }
    }
}

/// One muscle condition: every posture in three views.
#[derive(Debug, Clone)]
pub struct SticksFigure {
    /// `soleus`, `gastrocnemius` or `both`.
    pub muscle: String,
    /// Posture set and side, for the title.
    pub posture_set: String,
    /// `R` or `L`.
    pub side: String,
    /// One row per run, in posture order.
    pub runs: Vec<StickRun>,
    /// File stem (`sticks-soleus`).
    pub stem: String,
}

const CELL: (u32, u32) = (250, 250);
const HEAD: u32 = 64;
/// Start configuration colour.
pub const START_COLOUR: RGBColor = RGBColor(160, 160, 160);
/// End configuration colour.
pub const END_COLOUR: RGBColor = RGBColor(0, 0, 0);
/// Length of the scale bar, m.
pub const SCALE_BAR_M: f64 = 0.2;

impl SticksFigure {
    /// One stick figure per muscle condition of `runs` (made with `model`), rows in
    /// the runs' posture order; a condition without runs has no figure.
    pub fn from_runs(model: &Model, runs: &[RunResult]) -> Vec<SticksFigure> {
        Muscle::ALL
            .iter()
            .filter_map(|m| {
                let rs: Vec<&RunResult> = runs.iter().filter(|r| r.muscle == *m).collect();
                let first = rs.first()?;
                Some(SticksFigure {
                    muscle: m.name().to_owned(),
                    posture_set: first.posture_set.clone(),
                    side: first.side.letter().to_owned(),
                    stem: format!("sticks-{}", m.name()),
                    runs: rs
                        .iter()
                        .map(|r| StickRun {
                            posture: r.posture.clone(),
                            recoiled: r.recoiled,
                            recoil_time_s: r.recoil_time_s,
                            start: model.segments(&r.start),
                            end: model.segments(&r.end),
                        })
                        .collect(),
                })
            })
            .collect()
    }

    /// Bounding box of a view over every run, (xmin, xmax, ymin, ymax), m.
    fn bounds(&self, view: View) -> (f64, f64, f64, f64) {
        let mut b = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for r in &self.runs {
            for s in r.start.iter().chain(&r.end) {
                for p in [s.proximal_m, s.distal_m] {
                    let (x, y) = view.project(p);
                    b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
                }
            }
        }
        if view != View::Top {
            b.2 = b.2.min(0.0);
        }
        b
    }
}

impl Figure for SticksFigure {
    fn name(&self) -> &str {
        &self.stem
    }

    fn size(&self) -> (u32, u32) {
        (CELL.0 * 3, HEAD + CELL.1 * self.runs.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (head, body) = root.split_vertically(HEAD);
        head.draw(&Text::new(
            format!(
                "Model: {} activated, side {}, posture set {} — grey start, black at recoil",
                self.muscle, self.side, self.posture_set
            ),
            (10, 8),
            font(15.0),
        ))?;
        for (j, v) in View::ALL.iter().enumerate() {
            head.draw(&Text::new(
                v.heading(),
                (j as i32 * CELL.0 as i32 + 10, 38),
                font(13.0),
            ))?;
        }
        // One scale per view, the same in every row: the view's extent fits its cell.
        let bounds: Vec<_> = View::ALL.iter().map(|v| self.bounds(*v)).collect();
        let pad = 14.0;
        let top_pad = 24.0;
        let avail = (CELL.0 as f64 - 2.0 * pad, CELL.1 as f64 - pad - top_pad);
        let scales: Vec<f64> = bounds
            .iter()
            .map(|b| {
                let sx = avail.0 / (b.1 - b.0).max(1e-6);
                let sy = avail.1 / (b.3 - b.2).max(1e-6);
                sx.min(sy)
            })
            .collect();
        let cells = body.split_evenly((self.runs.len().max(1), 3));
        for (i, run) in self.runs.iter().enumerate() {
            for (j, view) in View::ALL.iter().enumerate() {
                let cell = &cells[i * 3 + j];
                let b = bounds[j];
                let scale = scales[j];
                let cx = pad + avail.0 / 2.0;
                let cy = top_pad + avail.1 / 2.0;
                let mx = (b.0 + b.1) / 2.0;
                let my = (b.2 + b.3) / 2.0;
                let px = |p: [f64; 3]| {
                    let (x, y) = view.project(p);
                    (
                        (cx + (x - mx) * scale).round() as i32,
                        (cy - (y - my) * scale).round() as i32,
                    )
                };
                cell.draw(&Rectangle::new(
                    [(0, 0), (CELL.0 as i32 - 1, CELL.1 as i32 - 1)],
                    RGBColor(225, 225, 225).stroke_width(1),
                ))?;
                if *view != View::Top {
                    let g = (cy - (0.0 - my) * scale).round() as i32;
                    cell.draw(&PathElement::new(
                        vec![(6, g), (CELL.0 as i32 - 6, g)],
                        RGBColor(120, 80, 40).stroke_width(1),
                    ))?;
                }
                for (segs, colour, w) in [(&run.start, START_COLOUR, 4), (&run.end, END_COLOUR, 2)]
                {
                    for s in segs.iter() {
                        cell.draw(&PathElement::new(
                            vec![px(s.proximal_m), px(s.distal_m)],
                            colour.stroke_width(w),
                        ))?;
                    }
                    // The shoulder line joins the two upper arms' proximal ends.
                    let shoulders: Vec<_> = segs
                        .iter()
                        .filter(|s| s.body.starts_with("upper_arm"))
                        .map(|s| px(s.proximal_m))
                        .collect();
                    if shoulders.len() == 2 {
                        cell.draw(&PathElement::new(shoulders, colour.stroke_width(w)))?;
                    }
                }
                if j == 0 {
                    cell.draw(&Text::new(run.label(), (6, 6), font(12.0)))?;
                }
                // Scale bar, bottom right.
                let len = (SCALE_BAR_M * scale).round() as i32;
                let (x1, y) = (CELL.0 as i32 - 10, CELL.1 as i32 - 10);
                cell.draw(&PathElement::new(
                    vec![(x1 - len, y), (x1, y)],
                    BLACK.stroke_width(2),
                ))?;
                cell.draw(&Text::new(
                    format!("{SCALE_BAR_M} m"),
                    (x1 - len, y - 16),
                    font(11.0),
                ))?;
            }
        }
        Ok(())
    }
}

//! The cohort flow as a diagram (as a CONSORT diagram): the legs and patients at the
//! start, one box per criterion in the order they ran with the legs it removed and
//! the legs left, and one box per group at the end.

use gait_study::{ClinicalData, Study};
use gaitstats::cohort::CohortReport;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{font, group_colour, DrawResult, Figure};

/// The flow figure of one cohort.
#[derive(Debug, Clone)]
pub struct FlowFigure {
    /// The cohort's flow: counts before and after each criterion, per group.
    pub report: CohortReport,
    /// Group names in the order of the other figures (their colours).
    pub group_order: Vec<String>,
}

const WIDTH: u32 = 900;
const TOP: i32 = 50;
const ROW: i32 = 62;
const BOX_H: i32 = 40;
const MAIN_X: (i32, i32) = (60, 420);
const SIDE_X: (i32, i32) = (500, 880);

impl FlowFigure {
    /// The flow of `clinic`'s cohort, its groups in the order `study` names them.
    pub fn of(clinic: &ClinicalData, study: &Study) -> Self {
        FlowFigure {
            report: clinic.cohort.report().clone(),
            group_order: study.group_names(),
        }
    }

    /// The text of the start box.
    pub fn start_text(&self) -> String {
        format!(
            "Start: {} legs, {} patients",
            self.report.legs_in, self.report.patients_in
        )
    }

    /// The text of the side box of step `i`.
    pub fn removed_text(&self, i: usize) -> String {
        let s = &self.report.steps[i];
        format!("{}: removed {} legs", s.criterion, s.removed_legs)
    }

    /// The text of the main box after step `i`.
    pub fn left_text(&self, i: usize) -> String {
        format!("{} legs left", self.report.steps[i].legs_left)
    }

    /// The texts of the group boxes.
    pub fn group_texts(&self) -> Vec<(usize, String)> {
        let mut out: Vec<(usize, String)> = self
            .report
            .groups
            .iter()
            .enumerate()
            .map(|(i, (g, c))| {
                let colour = self
                    .group_order
                    .iter()
                    .position(|o| o == g)
                    .unwrap_or(self.group_order.len() + i);
                (
                    colour,
                    format!("{g}: {} patients, {} legs", c.patients, c.legs),
                )
            })
            .collect();
        out.sort_by_key(|(c, _)| *c);
        out
    }
}

fn centred(size: f64) -> TextStyle<'static> {
    font(size).pos(Pos::new(HPos::Center, VPos::Center))
}

fn boxed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (x0, x1): (i32, i32),
    y: i32,
    text: &str,
    edge: RGBColor,
) -> DrawResult<DB> {
    root.draw(&Rectangle::new(
        [(x0, y), (x1, y + BOX_H)],
        RGBColor(248, 248, 248).filled(),
    ))?;
    root.draw(&Rectangle::new(
        [(x0, y), (x1, y + BOX_H)],
        edge.stroke_width(2),
    ))?;
    root.draw(&Text::new(
        text.to_owned(),
        ((x0 + x1) / 2, y + BOX_H / 2),
        centred(14.0),
    ))
}

fn arrow<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    from: (i32, i32),
    to: (i32, i32),
) -> DrawResult<DB> {
    root.draw(&PathElement::new(vec![from, to], BLACK.stroke_width(1)))?;
    let (dx, dy) = ((to.0 - from.0) as f64, (to.1 - from.1) as f64);
    let len = (dx * dx + dy * dy).sqrt().max(1.0);
    let (ux, uy) = (dx / len, dy / len);
    let back = |s: f64, side: f64| {
        (
            (to.0 as f64 - 9.0 * ux * s - 4.5 * uy * side).round() as i32,
            (to.1 as f64 - 9.0 * uy * s + 4.5 * ux * side).round() as i32,
        )
    };
    root.draw(&Polygon::new(
        vec![to, back(1.0, 1.0), back(1.0, -1.0)],
        BLACK.filled(),
    ))
}

impl Figure for FlowFigure {
    fn name(&self) -> &str {
        "flow"
    }

    fn size(&self) -> (u32, u32) {
        let rows = self.report.steps.len() as i32 + 1;
        (WIDTH, (TOP + rows * ROW + BOX_H + 50) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.draw(&Text::new(
            "Cohort flow: criteria in the order they ran (a leg counts under the first it fails)",
            (10, 14),
            font(16.0),
        ))?;
        let grey = RGBColor(90, 90, 90);
        let mid = (MAIN_X.0 + MAIN_X.1) / 2;
        boxed(root, MAIN_X, TOP, &self.start_text(), BLACK)?;
        for i in 0..self.report.steps.len() {
            let y = TOP + (i as i32 + 1) * ROW;
            arrow(root, (mid, y - ROW + BOX_H), (mid, y))?;
            // The side box is centred on the arrow that leaves the chain for it.
            let yh = y - (ROW - BOX_H) / 2;
            arrow(root, (mid, yh), (SIDE_X.0, yh))?;
            boxed(root, SIDE_X, yh - BOX_H / 2, &self.removed_text(i), grey)?;
            boxed(root, MAIN_X, y, &self.left_text(i), BLACK)?;
        }
        let groups = self.group_texts();
        let y = TOP + (self.report.steps.len() as i32 + 1) * ROW;
        let n = groups.len().max(1) as i32;
        let gap = 20;
        let w = ((WIDTH as i32 - 20) - gap * (n - 1)) / n;
        for (i, (colour, g)) in groups.iter().enumerate() {
            let x0 = 10 + i as i32 * (w + gap);
            arrow(root, (mid, y - ROW + BOX_H), (x0 + w / 2, y))?;
            boxed(root, (x0, x0 + w), y, g, group_colour(*colour))?;
        }
        Ok(())
    }
}

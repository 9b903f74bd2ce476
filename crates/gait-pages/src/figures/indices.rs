//! The drivers of the model's headline outputs as a heat map: one column per output
//! (the six summary variables' stance means × soleus, gastrocnemius, both), one row
//! per parameter (the strongest by their largest |index| over the outputs), each
//! cell coloured by the index (PRCC −1 … +1 blue–white–red; Sobol total order 0 … 1
//! white–red) with its value written in it. Built from a sensitivity
//! [`Report`] (what `gaitkit sensitivity --format json` writes).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use triceps_sim::sensitivity::{Design, IndexKind, IndexRow, Report};

use super::{font, DrawResult, Figure};

/// How many parameters the figure shows.
pub const ROWS: usize = 14;

/// The heat map's data.
#[derive(Debug, Clone)]
pub struct IndicesFigure {
    /// The heading.
    pub title: String,
    /// [`IndexKind::Prcc`] (LHS) or [`IndexKind::TotalOrder`] (Sobol).
    pub kind: IndexKind,
    /// The columns: one per output.
    pub outputs: Vec<String>,
    /// The rows: one per parameter, strongest first.
    pub parameters: Vec<String>,
    /// values[row][column].
    pub values: Vec<Vec<Option<f64>>>,
}

impl IndicesFigure {
    /// From a sensitivity report: PRCC for LHS, total order for Sobol; the `ROWS`
    /// parameters with the largest |index| over the outputs. `None` when the report
    /// has no index of that kind.
    pub fn from_report(report: &Report) -> Option<Self> {
        let kind = match report.design {
            Design::Sobol => IndexKind::TotalOrder,
            Design::Lhs => IndexKind::Prcc,
        };
        let rows: Vec<&IndexRow> = report.indices.iter().filter(|i| i.kind == kind).collect();
        let mut outputs: Vec<String> = Vec::new();
        let mut params: Vec<(String, f64)> = Vec::new();
        for i in &rows {
            if !outputs.contains(&i.output) {
                outputs.push(i.output.clone());
            }
            match params.iter_mut().find(|(n, _)| *n == i.parameter) {
                Some((_, m)) => *m = m.max(i.value.abs()),
                None => params.push((i.parameter.clone(), i.value.abs())),
            }
        }
        if outputs.is_empty() {
            return None;
        }
        params.sort_by(|a, b| b.1.total_cmp(&a.1));
        params.truncate(ROWS);
        let parameters: Vec<String> = params.into_iter().map(|(n, _)| n).collect();
        let values = parameters
            .iter()
            .map(|p| {
                outputs
                    .iter()
                    .map(|o| {
                        rows.iter()
                            .find(|i| i.parameter == *p && i.output == *o)
                            .map(|i| i.value)
                    })
                    .collect()
            })
            .collect();
        Some(Self {
            title: format!(
                "Drivers of the model's stance-mean changes: {} ({} samples); the {} strongest parameters",
                if kind == IndexKind::Prcc { "partial rank correlation" } else { "Sobol total-order index" },
                report.samples,
                ROWS
            ),
            kind,
            outputs,
            parameters,
            values,
        })
    }

    fn colour(&self, x: f64) -> RGBColor {
        let t = x.clamp(-1.0, 1.0);
        let mix = |a: f64, b: f64, s: f64| (a + (b - a) * s).round() as u8;
        if t >= 0.0 {
            RGBColor(
                mix(255.0, 202.0, t),
                mix(255.0, 0.0, t),
                mix(255.0, 32.0, t),
            )
        } else {
            RGBColor(
                mix(255.0, 5.0, -t),
                mix(255.0, 113.0, -t),
                mix(255.0, 176.0, -t),
            )
        }
    }
}

const LEFT: i32 = 330;
const TOP: i32 = 120;
const CELL_W: i32 = 52;
const CELL_H: i32 = 30;

impl Figure for IndicesFigure {
    fn name(&self) -> &str {
        "indices"
    }

    fn size(&self) -> (u32, u32) {
        (
            (LEFT + CELL_W * self.outputs.len() as i32 + 30) as u32,
            (TOP + CELL_H * self.parameters.len() as i32 + 60) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.draw(&Text::new(self.title.clone(), (10, 10), font(16.0)))?;
        // Column heads: the variable on one line, the muscle below.
        for (c, o) in self.outputs.iter().enumerate() {
            let (var, muscle) = o.split_once('/').unwrap_or((o, ""));
            let short: String = var
                .split('_')
                .map(|w| w.chars().take(4).collect::<String>())
                .collect::<Vec<_>>()
                .join(" ");
            let x = LEFT + CELL_W * c as i32 + CELL_W / 2;
            let centred = |s: f64| font(s).pos(Pos::new(HPos::Center, VPos::Center));
            root.draw(&Text::new(short, (x, TOP - 50), centred(11.0)))?;
            let m = match muscle {
                "soleus" => "sol",
                "gastrocnemius" => "gas",
                _ => "both",
            };
            root.draw(&Text::new(m.to_owned(), (x, TOP - 30), centred(11.0)))?;
        }
        for (r, p) in self.parameters.iter().enumerate() {
            let y = TOP + CELL_H * r as i32;
            root.draw(&Text::new(
                p.clone(),
                (LEFT - 8, y + CELL_H / 2),
                font(12.0).pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
            for (c, v) in self.values[r].iter().enumerate() {
                let x = LEFT + CELL_W * c as i32;
                let fill = v.map_or(RGBColor(230, 230, 230), |x| self.colour(x));
                root.draw(&Rectangle::new(
                    [(x, y), (x + CELL_W, y + CELL_H)],
                    fill.filled(),
                ))?;
                root.draw(&Rectangle::new(
                    [(x, y), (x + CELL_W, y + CELL_H)],
                    RGBColor(200, 200, 200).stroke_width(1),
                ))?;
                let text = v.map_or("—".to_owned(), |x| format!("{x:.2}"));
                let ink = if v.is_some_and(|x| x.abs() > 0.6) {
                    WHITE
                } else {
                    BLACK
                };
                root.draw(&Text::new(
                    text,
                    (x + CELL_W / 2, y + CELL_H / 2),
                    font(11.0)
                        .color(&ink)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))?;
            }
        }
        let y = TOP + CELL_H * self.parameters.len() as i32 + 20;
        let legend = if self.kind == IndexKind::Prcc {
            "blue: the output falls as the parameter rises; red: it rises; white: no partial rank correlation (ankle_set: equinus 0, perry 1)"
        } else {
            "red: the share of the output's variance the parameter is involved in (total order; ankle_set: equinus 0, perry 1)"
        };
        root.draw(&Text::new(legend.to_owned(), (10, y), font(12.0)))
    }
}

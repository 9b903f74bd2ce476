//! The sensitivity report as tables, and in each output format.

use std::io::Write;

use gait_pages::sensitivity::{claims_table, share};
use triceps_sim::sensitivity::{self as sens, Design, Report};

use crate::render::{to_markdown, to_text, write_csv, Cell, Format, Table};

fn scalar(s: &sens::Scalar) -> Cell {
    match s {
        // As many decimals as the number's shortest exact text has.
        sens::Scalar::Number(x) => {
            let shown = format!("{x}");
            match shown.split_once('.') {
                _ if shown.contains('e') => Cell::scientific(Some(*x), 3),
                Some((_, d)) => Cell::num(Some(*x), d.len()),
                None => Cell::num(Some(*x), 0),
            }
        }
        sens::Scalar::Text(t) => Cell::text(t.clone()),
    }
}

/// A number with `decimals` places; missing when absent.
fn num(x: Option<f64>, decimals: usize) -> Cell {
    Cell::num(x.filter(|v| v.is_finite()), decimals)
}

/// A text cell.
fn text(s: &str) -> Cell {
    Cell::text(s)
}

/// Strongest drivers shown per output in the text formats.
const TOP_DRIVERS: usize = 5;

/// A table of `rows` under `name`, `title` and `header`.
fn table(name: &str, title: &str, header: &[&str], rows: impl Iterator<Item = Vec<Cell>>) -> Table {
    let mut t = Table::new(name, title, header);
    rows.for_each(|r| t.push(r));
    t
}

/// The report as tables.
pub fn tables(r: &Report) -> Vec<Table> {
    let band = |d: Option<f64>, m: Option<f64>, lo: Option<f64>, hi: Option<f64>| {
        [num(d, 2), num(m, 2), num(lo, 2), num(hi, 2)]
    };
    let study = vec![
        Cell::from(r.samples),
        Cell::from(r.seed),
        text(r.design.name()),
        Cell::from(r.parameters.len()),
        Cell::from(r.failed_runs.len()),
        Cell::from(r.lifted_runs.len()),
    ];
    let summary = r.summary_variables.iter().map(|b| {
        let mut row = vec![text(&b.variable), text(b.muscle.name())];
        row.extend(band(b.default, b.median, b.p05, b.p95));
        row.push(share(r.share_agreeing(&b.variable, b.muscle)));
        row
    });
    let directions = r.directions.iter().map(|d| {
        vec![
            text(&d.variable),
            text(d.muscle.name()),
            share(d.share_agreeing),
        ]
    });
    let title = match r.design {
        Design::Lhs => format!("Drivers of each headline output: partial rank correlation (95 % CI), the {TOP_DRIVERS} strongest"),
        Design::Sobol => format!("Drivers of each headline output: Sobol total-order and first-order indices (95 % bootstrap CI), the {TOP_DRIVERS} largest total-order"),
    };
    // No index at all: the reason instead of an empty table.
    let drivers = if r.indices.is_empty() {
        let why = r
            .indices_reason
            .clone()
            .unwrap_or_else(|| "no index was computed".into());
        table(
            "indices",
            &format!("{title}: not computed"),
            &["reason"],
            std::iter::once(vec![Cell::text(why)]),
        )
    } else {
        table(
            "indices",
            &title,
            &["output", "parameter", "index", "value", "ci low", "ci high"],
            r.drivers(TOP_DRIVERS).into_iter().map(|i| {
                vec![
                    text(&i.output),
                    text(&i.parameter),
                    text(i.kind.name()),
                    num(Some(i.value), 3),
                    num(Some(i.ci_low), 3),
                    num(Some(i.ci_high), 3),
                ]
            }),
        )
    };
    // Some outputs or factors without an index: which, and why.
    let gaps = (!r.indices.is_empty() && !r.index_gaps.is_empty()).then(|| {
        table(
            "index_gaps",
            "Indices not computed, and why",
            &["output", "parameter", "reason"],
            r.index_gaps.iter().map(|g| {
                vec![
                    text(&g.output),
                    text(g.parameter.as_deref().unwrap_or("(every factor)")),
                    text(&g.reason),
                ]
            }),
        )
    });
    let cells = r.cells.iter().map(|c| {
        let mut row = vec![
            text(&c.posture_set),
            text(&c.posture),
            text(c.muscle.name()),
            text(&c.angle),
        ];
        row.extend(band(c.default, c.median, c.p05, c.p95));
        row
    });
    let parameters = r.parameters.iter().map(|p| {
        vec![
            text(&p.name),
            text(&p.distribution),
            scalar(&p.low),
            scalar(&p.high),
            scalar(&p.default),
            text(&p.reason),
        ]
    });
    let lifted = lift_rows(r);
    let failed = r.failed_runs.iter().map(|f| {
        vec![
            Cell::from(f.sample),
            text(&f.posture),
            text(f.muscle.name()),
            text(&f.reason),
        ]
    });
    let mut out = vec![
        table("study", "Sensitivity study", &["samples (N)", "seed", "design", "factors", "failed runs", "lifted runs"], std::iter::once(study)),
        table(
            "summary_variables",
            "Summary variables: mean change over the stance postures (deg), default and 5–95 % band",
            &["variable", "muscle", "default (deg)", "median (deg)", "p05 (deg)", "p95 (deg)", "direction as default (%)"],
            summary,
        ),
        claims_table("claims", "The paper's claims: share of samples in which each holds", &r.claims),
        table(
            "directions",
            "Summary variables: share of samples whose direction (stance mean; |change| < 0.05 deg is none) agrees with the default's",
            &["variable", "muscle", "agreeing (%)"],
            directions,
        ),
        drivers,
    ];
    out.extend(gaps);
    out.extend([
        table(
            "cells",
            "Every cell: change at recoil (deg), default and 5–95 % band",
            &["posture_set", "posture", "muscle", "angle", "default (deg)", "median (deg)", "p05 (deg)", "p95 (deg)"],
            cells,
        ),
        table("parameters", "Factors", &["name", "distribution", "low", "high", "default", "reason"], parameters),
        table(
            "failed_runs",
            "Runs left out of the statistics (JSON lists each one's parameters)",
            &["sample", "posture", "muscle", "reason"],
            failed,
        ),
        table(
            "lifted_runs",
            "Start postures whose swing foot was lifted onto the floor, per posture (JSON lists each run)",
            &["posture", "runs", "samples", "hip flexion added, median (deg)", "max (deg)", "knee flexion added, median (deg)", "max (deg)", "penetration resolved, max (mm)"],
            lifted,
        ),
    ]);
    out
}

/// The lifted runs per posture (in the order they first appear): how many, and the
/// median and largest lift.
fn lift_rows(r: &Report) -> impl Iterator<Item = Vec<Cell>> + '_ {
    let mut postures: Vec<&str> = Vec::new();
    for l in &r.lifted_runs {
        if !postures.contains(&l.posture.as_str()) {
            postures.push(&l.posture);
        }
    }
    postures.into_iter().map(move |p| {
        let runs: Vec<&sens::LiftedRun> = r.lifted_runs.iter().filter(|l| l.posture == p).collect();
        let mut samples: Vec<usize> = runs.iter().map(|l| l.sample).collect();
        samples.dedup();
        let sorted = |f: fn(&sens::LiftedRun) -> f64| {
            let mut v: Vec<f64> = runs.iter().map(|l| f(l)).collect();
            v.sort_by(|a, b| a.total_cmp(b));
            v
        };
        let hip = sorted(|l| l.hip_flexion_deg);
        let knee = sorted(|l| l.knee_flexion_deg);
        let depth = sorted(|l| l.penetration_m);
        let median = |v: &[f64]| num(Some(sens::stats::quantile_sorted(v, 0.5)), 2);
        let max = |v: &[f64]| num(v.last().copied(), 2);
        vec![
            text(p),
            Cell::from(runs.len()),
            Cell::from(samples.len()),
            median(&hip),
            max(&hip),
            median(&knee),
            max(&knee),
            num(depth.last().map(|d| d * 1000.0), 2),
        ]
    })
}

/// The report in `format`, as bytes.
pub fn render(r: &Report, format: Format) -> anyhow::Result<Vec<u8>> {
    let mut out = Vec::new();
    match format {
        Format::Json => {
            serde_json::to_writer_pretty(&mut out, r)?;
            writeln!(out)?;
        }
        Format::Table => {
            for t in tables(r) {
                writeln!(out, "{}", to_text(&t))?;
            }
        }
        Format::Markdown => {
            for t in tables(r) {
                writeln!(out, "{}", to_markdown(&t))?;
            }
        }
        Format::Xlsx => out = crate::render::workbook_bytes(&tables(r), &[])?,
        Format::Csv => {
            for (i, t) in tables(r).iter().enumerate() {
                if i > 0 {
                    writeln!(out)?;
                }
                writeln!(out, "# {}", t.name)?;
                write_csv(t, &mut out)?;
            }
        }
    }
    Ok(out)
}

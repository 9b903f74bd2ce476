//! `gaitkit report [--legs L --kinematics K] [--out report.html]`: one self-contained
//! HTML file (figures as inline SVG, no script, no network access needed to view it)
//! with the cohort flow, descriptives, correlations, comparisons, curves, the model's
//! table and the summary (model beside clinic), all from the library results (`gaitstats::analysis`,
//! `triceps_sim`): the report formats numbers, it computes none.
//!
//! Without `--legs`/`--kinematics` it runs on the shipped synthetic sample
//! (`data/sample/`). A progress bar shows on a terminal's stderr, never on a pipe.
//! Exit codes: 0 success; 1 bad input or an unwritable file; 2 usage.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gaitstats::analysis::{AnalysisReport, CurvesReport};
use gaitstats::stats::Variance;
use triceps_sim::claims;
use triceps_sim::{Angles, Muscle, Parameters, PostureLibrary, RunResult, Side};

use super::input::{CohortInput, StudyInput, SAMPLE_LEGS};
use super::plot::{self, ModelArgs, StatsArgs};
use crate::figures::{self, format_p, Figure};
use crate::render::{num, Table};

#[derive(Args, Debug)]
pub struct ReportArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub stats: StatsArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// The HTML file to write.
    #[arg(long, value_name = "FILE.html", default_value = "report.html")]
    pub out: PathBuf,
}

pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let input = args.input.resolve()?;
    let alpha = plot::alpha(args.stats.alpha)?;
    // Load, analysis, curves, summary, figures, writing; the model runs add theirs.
    let bar = plot::progress(6 + plot::model_run_count(&args.model)?);
    bar.set_message("reading the cohort");
    let loaded = input.load()?;
    bar.inc(1);
    bar.set_message("analysis");
    let analysis = plot::analysis(&loaded)?;
    bar.inc(1);
    bar.set_message("curves");
    let curves = plot::curves_report(&loaded, alpha)?;
    bar.inc(1);
    let (model, runs) = plot::model_runs(&args.model, &bar)?;
    bar.set_message("summary");
    // The summary reads its own correlation set from the same cohort and, on the
    // right leg, the model runs above (no second sweep).
    let summary = super::summary::assemble(
        &input,
        args.input.legs.is_none(),
        &loaded,
        &args.model.posture_set,
        Parameters::default(),
        &runs,
        || {
            let library = PostureLibrary::builtin()?;
            let set = library.set(&args.model.posture_set)?;
            Ok(model.sweep(set, &Muscle::ALL, Side::Right)?)
        },
    )
    .context("building the summary")?;
    let summary_tables = super::summary::tables(&summary);
    bar.inc(1);
    bar.set_message("figures");
    let mut figs: Vec<(String, String, String)> = Vec::new();
    let mut add = |f: &dyn Fn() -> anyhow::Result<String>, id: &str, caption: &str| {
        f().map(|svg| figs.push((id.to_owned(), caption.to_owned(), svg)))
    };
    add(
        &|| figures::to_svg(&plot::flow_figure(&loaded)),
        "fig-flow",
        "Cohort flow: legs removed by each criterion, in the order the criteria ran.",
    )?;
    add(
        &|| figures::to_svg(&plot::scatter_figure(&loaded, &analysis)),
        "fig-scatter",
        "Plantarflexion against pelvic retraction and hip internal rotation, one point per leg; ρ, p and n are those of the correlations table.",
    )?;
    add(
        &|| figures::to_svg(&plot::curves_figure(&curves)?),
        "fig-curves",
        "Gait-cycle curves (the paper's Fig. 3): group means ± SEM, mean toe-off (dashed), the stretches where the groups differ (bar), the normal band behind.",
    )?;
    let sticks = plot::sticks_figures(&model, &runs);
    let mut stick_svgs = Vec::new();
    for s in &sticks {
        stick_svgs.push((s.name().to_owned(), figures::to_svg(s)?, s.muscle.clone()));
    }
    bar.inc(1);
    bar.set_message("writing");
    let criteria = serde_json::to_string_pretty(&loaded.criteria)
        .context("serialising the criteria in force")?;
    let html = html(&HtmlInput {
        input: &input,
        criteria: &criteria,
        analysis: &analysis,
        curves: &curves,
        runs: &runs,
        figures: &figs,
        sticks: &stick_svgs,
        summary: &summary_tables,
    });
    std::fs::write(&args.out, html)
        .with_context(|| format!("--out: writing {}", args.out.display()))?;
    bar.inc(1);
    bar.finish_and_clear();
    println!("{}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

struct HtmlInput<'a> {
    input: &'a CohortInput,
    /// The criteria in force, as JSON.
    criteria: &'a str,
    analysis: &'a AnalysisReport,
    curves: &'a CurvesReport,
    runs: &'a [RunResult],
    /// (id, caption, svg)
    figures: &'a [(String, String, String)],
    /// (stem, svg, muscle)
    sticks: &'a [(String, String, String)],
    /// The summary's tables.
    summary: &'a [Table],
}

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// A [`Table`] as an HTML table with its title as caption.
pub fn html_table(t: &Table) -> String {
    let mut s = format!(
        "<table id=\"table-{}\"><caption>{}</caption><thead><tr>",
        esc(&t.name),
        esc(&t.title)
    );
    for h in &t.header {
        let _ = write!(s, "<th>{}</th>", esc(h));
    }
    s.push_str("</tr></thead><tbody>");
    for row in &t.rows {
        s.push_str("<tr>");
        for c in row {
            let numeric = c.parse::<f64>().is_ok() || c == "—";
            let _ = write!(
                s,
                "<td{}>{}</td>",
                if numeric { " class=\"num\"" } else { "" },
                esc(c)
            );
        }
        s.push_str("</tr>");
    }
    s.push_str("</tbody></table>\n");
    s
}

fn figure(id: &str, caption: &str, svg: &str) -> String {
    format!(
        "<figure class=\"figure\" id=\"{}\">{}<figcaption>{}</figcaption></figure>\n",
        esc(id),
        svg,
        esc(caption)
    )
}

fn p_cell(p: Option<f64>) -> String {
    p.map_or_else(|| "—".to_owned(), format_p)
}

fn flow_tables(a: &AnalysisReport) -> Vec<Table> {
    let c = &a.cohort;
    let mut steps = Table::new(
        "flow",
        &format!(
            "Cohort flow: {} legs of {} patients at the start",
            c.legs_in, c.patients_in
        ),
        &["criterion", "removed (legs)", "left (legs)"],
    );
    for s in &c.steps {
        steps.push(vec![
            s.criterion.clone(),
            s.removed_legs.to_string(),
            s.legs_left.to_string(),
        ]);
    }
    let mut groups = Table::new(
        "groups",
        "Included, per group",
        &["group", "patients", "legs"],
    );
    for (g, n) in &c.groups {
        groups.push(vec![g.clone(), n.patients.to_string(), n.legs.to_string()]);
    }
    let mut removed = Table::new(
        "removed",
        "Removed legs and why",
        &["patient_id", "side", "visit_date", "reason"],
    );
    for r in &c.removed {
        removed.push(vec![
            r.patient_id.clone(),
            r.side.to_string(),
            r.visit_date.to_string(),
            r.reason.clone(),
        ]);
    }
    vec![steps, groups, removed]
}

fn descriptives_table(a: &AnalysisReport) -> Table {
    let mut t = Table::new(
        "descriptives",
        "Descriptives per group (unit of the parameter in the unit column)",
        &[
            "group",
            "parameter",
            "window",
            "unit",
            "n",
            "mean (unit)",
            "SD (unit)",
            "SEM (unit)",
            "note",
        ],
    );
    for d in &a.descriptives {
        t.push(vec![
            d.group.clone(),
            d.parameter.clone(),
            d.window.clone().unwrap_or_else(|| "—".into()),
            d.unit.to_owned(),
            d.stats.n.to_string(),
            num(d.stats.mean, 2),
            num(d.stats.sd, 2),
            num(d.stats.sem, 2),
            d.stats.reason.clone().unwrap_or_default(),
        ]);
    }
    t
}

fn correlations_table(a: &AnalysisReport) -> Table {
    let mut t = Table::new(
        "correlations",
        "Spearman correlations (deg against deg; two-sided p)",
        &[
            "group",
            "window",
            "x",
            "y",
            "n",
            "rho",
            "95 % CI",
            "p",
            "p adjusted",
            "patients with two legs",
            "note",
        ],
    );
    for c in &a.correlations {
        let s = &c.stats;
        t.push(vec![
            c.group.clone(),
            c.window.clone(),
            c.x.name().to_owned(),
            c.y.name().to_owned(),
            s.n.to_string(),
            num(s.rho, 3),
            match (s.ci_low, s.ci_high) {
                (Some(l), Some(h)) => format!("{l:.3} to {h:.3}"),
                _ => "—".into(),
            },
            p_cell(s.p),
            p_cell(c.p_adjusted),
            c.patients_with_two_legs.to_string(),
            s.reason.clone().unwrap_or_default(),
        ]);
    }
    t
}

fn comparisons_table(a: &AnalysisReport) -> Table {
    let mut t = Table::new(
        "comparisons",
        "Unpaired t-tests, group a − group b (unit of the parameter in the unit column)",
        &[
            "parameter",
            "window",
            "unit",
            "group a",
            "n a",
            "mean a (unit)",
            "group b",
            "n b",
            "mean b (unit)",
            "difference (unit)",
            "95 % CI (unit)",
            "t",
            "df",
            "p",
            "Hedges' g",
            "note",
        ],
    );
    for c in &a.comparisons {
        let s = &c.stats;
        t.push(vec![
            c.parameter.name().to_owned(),
            c.window.clone(),
            c.unit.to_owned(),
            c.group_a.clone(),
            s.n_a.to_string(),
            num(s.mean_a, 2),
            c.group_b.clone(),
            s.n_b.to_string(),
            num(s.mean_b, 2),
            num(s.mean_diff, 2),
            match (s.ci_low, s.ci_high) {
                (Some(l), Some(h)) => format!("{l:.2} to {h:.2}"),
                _ => "—".into(),
            },
            num(s.t, 3),
            num(s.df, 1),
            p_cell(s.p),
            num(s.hedges_g, 2),
            s.reason.clone().unwrap_or_default(),
        ]);
    }
    t
}

/// The t-test's name as a clinician reads it.
fn test_name(v: Variance) -> &'static str {
    match v {
        Variance::Welch => "Welch's",
        _ => "Student's",
    }
}

fn curves_table(c: &CurvesReport) -> Table {
    let mut t = Table::new(
        "curves",
        &format!(
            "Where {} and {} differ over the gait cycle (pointwise {} t-tests, p < {}, unadjusted)",
            c.group_a,
            c.group_b,
            test_name(c.test),
            c.alpha
        ),
        &[
            "variable",
            "unit",
            "n a",
            "n b",
            "stretches (% of gait cycle)",
        ],
    );
    for v in &c.variables {
        let stretches: Vec<String> = v
            .stretches
            .iter()
            .map(|s| format!("{}–{}", s.start_pct(), s.end_pct()))
            .collect();
        t.push(vec![
            v.variable.name().to_owned(),
            v.unit.to_owned(),
            v.n_a.to_string(),
            v.n_b.to_string(),
            if stretches.is_empty() {
                v.reason.clone().unwrap_or_else(|| "none".into())
            } else {
                stretches.join(", ")
            },
        ]);
    }
    t
}

fn toe_off_table(c: &CurvesReport) -> Table {
    let mut t = Table::new(
        "toe_off",
        "Mean toe-off per group",
        &[
            "group",
            "n",
            "mean (% of gait cycle)",
            "SD (% of gait cycle)",
        ],
    );
    for g in &c.toe_off {
        t.push(vec![
            g.group.clone(),
            g.stats.n.to_string(),
            num(g.stats.mean, 1),
            num(g.stats.sd, 1),
        ]);
    }
    t
}

/// The model's changes in the paper's Table 2 layout.
fn model_table(runs: &[RunResult]) -> Table {
    let mut postures: Vec<&str> = Vec::new();
    for r in runs {
        if !postures.contains(&r.posture.as_str()) {
            postures.push(&r.posture);
        }
    }
    let mut header = vec!["muscle", "change at recoil (deg)"];
    header.extend(postures.iter().copied());
    let (set, side) = runs
        .first()
        .map(|r| (r.posture_set.clone(), r.side.letter().to_owned()))
        .unwrap_or_default();
    let mut t = Table::new(
        "model",
        &format!(
            "Model: change from start at muscle recoil (deg, the paper's signs), posture set {set}, side {side}"
        ),
        &header,
    );
    let mut muscles = Vec::new();
    for r in runs {
        if !muscles.contains(&r.muscle) {
            muscles.push(r.muscle);
        }
    }
    for m in muscles {
        let row_runs: Vec<Option<&RunResult>> = postures
            .iter()
            .map(|p| runs.iter().find(|r| r.posture == *p && r.muscle == m))
            .collect();
        for (i, name) in Angles::NAMES.iter().enumerate() {
            let mut row = vec![m.name().to_owned(), name.replace('_', " ")];
            row.extend(
                row_runs
                    .iter()
                    .map(|r| num(r.map(|r| r.changes_deg.values()[i]), 1)),
            );
            t.push(row);
        }
        let mut row = vec![m.name().to_owned(), "recoil time (s)".to_owned()];
        row.extend(row_runs.iter().map(|r| match r {
            Some(r) if r.recoiled => num(Some(r.recoil_time_s), 3),
            Some(r) => format!("none by {}", num(Some(r.recoil_time_s), 3)),
            None => "—".into(),
        }));
        t.push(row);
    }
    t
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1200px;padding:0 1em;color:#111}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.85em}caption{text-align:left;font-weight:bold;padding:.3em 0}\
th,td{border:1px solid #ddd;padding:.2em .5em}th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto;display:block}figcaption{font-size:.9em;color:#444}\
.note{background:#fff8e0;border:1px solid #e8d890;padding:.5em 1em}.sticks{display:flex;flex-wrap:wrap;gap:1em}\
.sticks figure{flex:0 1 auto}";

fn html(h: &HtmlInput) -> String {
    let a = h.analysis;
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>gaitkit report</title><style>{STYLE}</style></head><body>\n\
         <h1>gaitkit report</h1>\n<p>gaitkit {}. Legs table <code>{}</code>; kinematics <code>{}</code>. \
         Unit of analysis: {}; t-test: {}; Spearman p: {}; adjustment: {:?}. Angles in deg, \
         the paper's signs (plantarflexion +, pelvic retraction +, hip internal rotation +).</p>\n",
        env!("CARGO_PKG_VERSION"),
        esc(&h.input.legs.display().to_string()),
        esc(&h.input.kinematics.join(", ")),
        a.settings.unit.name(),
        test_name(a.settings.test),
        a.settings.spearman_p,
        a.settings.adjust,
    );
    if h.input.legs.ends_with(SAMPLE_LEGS) {
        s.push_str(
            "<p class=\"note\">These inputs are the shipped sample: SYNTHETIC — NOT PATIENT DATA \
             (see data/sample/README.txt).</p>\n",
        );
    }
    let fig = |id: &str| {
        h.figures
            .iter()
            .find(|f| f.0 == id)
            .map(|(id, c, svg)| figure(id, c, svg))
            .unwrap_or_default()
    };
    s.push_str("<h2 id=\"cohort\">1. Cohort</h2>\n");
    s.push_str(&fig("fig-flow"));
    let flow = flow_tables(a);
    s.push_str(&html_table(&flow[0]));
    s.push_str(&html_table(&flow[1]));
    let _ = writeln!(
        s,
        "<details><summary>Criteria in force</summary><pre>{}</pre></details>",
        esc(h.criteria)
    );
    let _ = writeln!(
        s,
        "<details><summary>{} removed legs</summary>{}</details>",
        a.cohort.removed.len(),
        html_table(&flow[2])
    );
    s.push_str("<h2 id=\"descriptives\">2. Descriptives</h2>\n");
    s.push_str(&html_table(&descriptives_table(a)));
    s.push_str("<h2 id=\"correlations\">3. Correlations</h2>\n");
    s.push_str(&html_table(&correlations_table(a)));
    s.push_str(&fig("fig-scatter"));
    s.push_str("<h2 id=\"comparisons\">4. Comparisons</h2>\n");
    s.push_str(&html_table(&comparisons_table(a)));
    if !a.skipped.is_empty() {
        let mut t = Table::new(
            "skipped",
            "Not run (input column absent)",
            &["kind", "what", "window", "reason"],
        );
        for k in &a.skipped {
            t.push(vec![
                k.kind.to_owned(),
                k.what.clone(),
                k.window.clone().unwrap_or_default(),
                k.reason.clone(),
            ]);
        }
        s.push_str(&html_table(&t));
    }
    s.push_str("<h2 id=\"curves\">5. Curves over the gait cycle</h2>\n");
    s.push_str(&fig("fig-curves"));
    s.push_str(&html_table(&curves_table(h.curves)));
    s.push_str(&html_table(&toe_off_table(h.curves)));
    s.push_str("<h2 id=\"model\">6. The model</h2>\n");
    s.push_str(&html_table(&model_table(h.runs)));
    let mut postures: Vec<String> = Vec::new();
    for r in h.runs {
        if !postures.contains(&r.posture) {
            postures.push(r.posture.clone());
        }
    }
    if let Ok(c) = claims::evaluate(h.runs, &postures) {
        s.push_str(&html_table(&super::simulate::claims_table(&c)));
    }
    s.push_str("<div class=\"sticks\">\n");
    for (stem, svg, muscle) in h.sticks {
        s.push_str(&figure(
            &format!("fig-{stem}"),
            &format!("Stick figures, {muscle} activated: start posture (grey) and at recoil (black); lateral, frontal and top views."),
            svg,
        ));
    }
    s.push_str("</div>\n");
    s.push_str("<h2 id=\"summary\">7. Summary: the model beside the clinic</h2>\n");
    for t in h.summary {
        s.push_str(&html_table(t));
    }
    s.push_str("</body></html>\n");
    s
}

//! `gaitkit report [--study S] [--legs L --kinematics K] [--out report.html]`: one
//! self-contained HTML file (figures as inline SVG, no script, no network access
//! needed to view it) with the cohort flow, descriptives, correlations, comparisons
//! (every design of the study), curves, the model's table, its claims and the
//! summary (model beside clinic). Every table is built by `gait_study::tables` — the
//! same builders the text, Markdown and CSV outputs use; the report formats numbers,
//! it computes none.
//!
//! Without inputs it runs on the shipped synthetic sample (`data/sample/`) and the
//! paper's study, and says so. A progress bar shows on a terminal's stderr, never on
//! a pipe. Exit codes: 0 success; 1 bad input or an unwritable file; 2 usage.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gait_study::{tables, ModelSection, StudyReport};
use triceps_sim::Parameters;

use super::input::{Loaded, NormativeArgs, StudyInput};
use super::plot::{self, ModelArgs, StatsArgs};
use crate::figures::{self, Figure};
use crate::render::Table;

#[derive(Args, Debug)]
pub struct ReportArgs {
    #[command(flatten)]
    pub input: StudyInput,
    #[command(flatten)]
    pub stats: StatsArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// The HTML file to write.
    #[arg(long, value_name = "FILE.html", default_value = "report.html")]
    pub out: PathBuf,
    /// A `gaitkit sensitivity --format json` report: adds its bands and shares beside
    /// the summary's model values and verdicts, and a figure of the indices.
    #[arg(long, value_name = "FILE")]
    pub sensitivity: Option<PathBuf>,
}

pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let normal = args.normative.resolve()?;
    let alpha = plot::alpha(args.stats.alpha)?;
    // Load, analysis and curves, summary, figures, writing; the model runs add theirs.
    let bar = plot::progress(5 + plot::model_run_count(&args.model)?);
    bar.set_message("reading the cohort");
    let loaded = args.input.load()?;
    bar.inc(1);
    let mut curves_config = plot::curves_config(&loaded, alpha, args.stats.method)?;
    // The study's paired designs over the cycle: one SPM{t} of a − b per design.
    curves_config.designs =
        gaitstats::analysis::CurveDesignSpec::from_paired(&loaded.study.analysis_config().paired);
    let (model, runs) = plot::model_runs(&args.model, &bar)?;
    bar.set_message("analysis, curves, summary");
    // The summary reads the right-leg runs above; on a left-leg report it runs its own
    // right-leg sweep (the summary's verdicts are stated for the right leg).
    let summary_runs = if runs.iter().all(|r| r.side == triceps_sim::Side::Right) {
        runs.clone()
    } else {
        let library = triceps_sim::PostureLibrary::builtin()?;
        let set = library.set(&args.model.posture_set)?;
        model.sweep(set, &triceps_sim::Muscle::ALL, triceps_sim::Side::Right)?
    };
    let mut report = StudyReport::build(
        &loaded.study,
        &loaded.clinic,
        loaded.data.clone(),
        Some(&curves_config),
        Some(ModelSection::new(
            &args.model.posture_set,
            Parameters::default(),
            summary_runs,
        )),
    )
    .context("building the report")?;
    if let Some(m) = &mut report.model {
        if runs.iter().any(|r| r.side != triceps_sim::Side::Right) {
            *m = ModelSection::new(&args.model.posture_set, Parameters::default(), runs.clone());
        }
    }
    bar.inc(2);
    bar.set_message("figures");
    let mut figs: Vec<(String, String, String)> = Vec::new();
    let analysis = &report.analysis;
    let curves = report.curves.as_ref().context("the report's curves")?;
    figs.push((
        "fig-flow".into(),
        "Cohort flow: legs removed by each criterion, in the order the criteria ran.".into(),
        figures::to_svg(&plot::flow_figure(&loaded))?,
    ));
    figs.push((
        "fig-scatter".into(),
        "Plantarflexion against pelvic retraction and hip internal rotation, one point per leg; ρ, p and n are those of the correlations table.".into(),
        figures::to_svg(&plot::scatter_figure(&loaded, analysis))?,
    ));
    figs.push((
        "fig-curves".into(),
        format!("Gait-cycle curves (the paper's Fig. 3): group means ± SEM, mean toe-off (dashed), the stretches where the pointwise t-tests give p < α (bar; uncorrected), the normal band behind ({}); beneath each panel the SPM{{t}} with ±t* (dashed) and its clusters shaded, with cluster p. Drawn in {}: {} (each axis states it; the tables are in the paper's signs).", normal.label(), args.stats.signs.heading(), match args.stats.signs {
            figures::curves::Signs::Pig => "dorsiflexion, flexion and internal rotation up, as Nexus and Polygon draw them; the SPM{t} is that of the plotted curve",
            figures::curves::Signs::Paper => "plantarflexion and pelvic retraction up (--signs paper)",
        }),
        figures::to_svg(&plot::curves_figure(curves, &normal, args.stats.signs))?,
    ));
    let sensitivity = match (&args.sensitivity, &report.summary) {
        (Some(path), Some(sum)) => {
            let beside = super::sensitivity::Beside::read(path, sum)?;
            let json = super::sensitivity::read_report(path)?;
            let fig = figures::indices::IndicesFigure::from_report(&json)
                .map(|f| figures::to_svg(&f))
                .transpose()?;
            Some((beside, json, fig))
        }
        (Some(_), None) => {
            anyhow::bail!("--sensitivity: this report has no summary to put it beside")
        }
        _ => None,
    };
    let sticks = plot::sticks_figures(&model, &runs);
    let mut stick_svgs = Vec::new();
    for s in &sticks {
        stick_svgs.push((s.name().to_owned(), figures::to_svg(s)?, s.muscle.clone()));
    }
    bar.inc(1);
    bar.set_message("writing");
    let criteria = serde_json::to_string_pretty(&loaded.clinic.criteria)
        .context("serialising the criteria in force")?;
    let html = html(&HtmlInput {
        loaded: &loaded,
        criteria: &criteria,
        report: &report,
        figures: &figs,
        sticks: &stick_svgs,
        sensitivity: sensitivity.as_ref(),
    });
    std::fs::write(&args.out, html)
        .with_context(|| format!("--out: writing {}", args.out.display()))?;
    bar.inc(1);
    bar.finish_and_clear();
    println!("{}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

struct HtmlInput<'a> {
    loaded: &'a Loaded,
    /// The criteria in force, as JSON.
    criteria: &'a str,
    report: &'a StudyReport,
    /// (id, caption, svg)
    figures: &'a [(String, String, String)],
    /// (stem, svg, muscle)
    sticks: &'a [(String, String, String)],
    /// The sensitivity study beside the summary: its tables' data, its JSON, the
    /// indices figure (SVG).
    sensitivity: Option<&'a (
        super::sensitivity::Beside,
        serde_json::Value,
        Option<String>,
    )>,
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
            let _ = write!(
                s,
                "<td{}>{}</td>",
                if c.is_numeric() { " class=\"num\"" } else { "" },
                esc(&c.display())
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

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1200px;padding:0 1em;color:#111}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.85em}caption{text-align:left;font-weight:bold;padding:.3em 0}\
th,td{border:1px solid #ddd;padding:.2em .5em}th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto;display:block}figcaption{font-size:.9em;color:#444}\
.note{background:#fff8e0;border:1px solid #e8d890;padding:.5em 1em}.sticks{display:flex;flex-wrap:wrap;gap:1em}\
.sticks figure{flex:0 1 auto}";

fn html(h: &HtmlInput) -> String {
    let r = h.report;
    let a = &r.analysis;
    let mut s = String::new();
    let suffix = h.loaded.title_suffix();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>gaitkit report — study {}{}</title><style>{STYLE}</style></head><body>\n\
         <h1>gaitkit report — study {}</h1>\n<p>gaitkit {}. Study <code>{}</code>{}; groups {}{}. \
         Legs table <code>{}</code>; kinematics <code>{}</code>. \
         Unit of analysis: {}; t-test: {}; Spearman p: {}; adjustment: {}. Angles in deg, \
         the paper's signs (plantarflexion +, pelvic retraction +, hip internal rotation +).</p>\n",
        esc(&r.study.name),
        esc(&suffix),
        esc(&r.study.name),
        env!("CARGO_PKG_VERSION"),
        esc(&r.study.name),
        r.study
            .file
            .as_deref()
            .map(|f| format!(" (<code>{}</code>)", esc(f)))
            .unwrap_or_else(|| " (built in)".into()),
        esc(&r.study.groups.join(", ")),
        if r.study.conditions.is_empty() {
            String::new()
        } else {
            format!("; conditions {}", esc(&r.study.conditions.join(", ")))
        },
        esc(&r.data.legs),
        esc(&r.data.kinematics.join(", ")),
        a.settings.unit.name(),
        a.settings.test,
        a.settings.spearman_p,
        a.settings.adjust,
    );
    if r.data.synthetic_sample {
        s.push_str(
            "<p class=\"note\">These inputs are the shipped sample: SYNTHETIC — NOT PATIENT DATA \
             (see data/sample/README.txt).</p>\n",
        );
    }
    let mark = |mut t: Table| {
        if !suffix.is_empty() && !t.title.contains(&suffix) {
            t.title.push_str(&suffix);
        }
        html_table(&t)
    };
    let fig = |id: &str| {
        h.figures
            .iter()
            .find(|f| f.0 == id)
            .map(|(id, c, svg)| figure(id, c, svg))
            .unwrap_or_default()
    };
    s.push_str("<h2 id=\"cohort\">1. Cohort</h2>\n");
    s.push_str(&fig("fig-flow"));
    let mut flow = tables::cohort_tables(&a.cohort).into_iter();
    let (steps, groups, removed) = (flow.next(), flow.next(), flow.next());
    for t in [steps, groups].into_iter().flatten() {
        s.push_str(&mark(t));
    }
    let _ = writeln!(
        s,
        "<details><summary>Criteria in force</summary><pre>{}</pre></details>",
        esc(h.criteria)
    );
    if let Some(t) = removed {
        let _ = writeln!(
            s,
            "<details><summary>{} removed legs</summary>{}</details>",
            a.cohort.removed.len(),
            mark(t)
        );
    }
    s.push_str("<h2 id=\"descriptives\">2. Descriptives</h2>\n");
    for t in tables::settings_tables(a) {
        s.push_str(&mark(t));
    }
    for t in tables::descriptives_tables(a) {
        s.push_str(&mark(t));
    }
    s.push_str("<h2 id=\"correlations\">3. Correlations</h2>\n");
    s.push_str(&mark(tables::correlations_table(a)));
    s.push_str(&fig("fig-scatter"));
    s.push_str("<h2 id=\"comparisons\">4. Comparisons</h2>\n");
    for t in tables::comparisons_tables(a) {
        s.push_str(&mark(t));
    }
    if let Some(t) = tables::skipped_table(&a.skipped) {
        s.push_str(&mark(t));
    }
    s.push_str("<h2 id=\"curves\">5. Curves over the gait cycle</h2>\n");
    s.push_str(&fig("fig-curves"));
    if let Some(c) = &r.curves {
        s.push_str(&mark(tables::curves_table(c)));
        for t in tables::curve_designs_tables(c) {
            s.push_str(&mark(t));
        }
        s.push_str(&mark(tables::toe_off_table(c)));
    }
    s.push_str("<h2 id=\"model\">6. The model</h2>\n");
    if let Some(m) = &r.model {
        s.push_str(&mark(tables::model_table(&m.runs)));
        if !m.claims.is_empty() {
            s.push_str(&mark(tables::claims_table(&m.claims)));
        }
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
    if let Some(sum) = &r.summary {
        for t in tables::summary_tables(sum) {
            s.push_str(&mark(t));
        }
    }
    if let Some((beside, json, fig)) = h.sensitivity {
        s.push_str("<h2 id=\"sensitivity\">8. How sure is the model?</h2>\n");
        let _ = writeln!(
            s,
            "<p>The model's values and verdicts above under the choices the paper leaves open \
             (<code>{}</code>: {} samples, design {}; factors, ranges and reasons in its JSON and \
             in docs/sensitivity.md).</p>",
            esc(&beside.file),
            beside.samples,
            esc(&beside.design)
        );
        for t in beside.tables() {
            s.push_str(&mark(t));
        }
        s.push_str(&mark(super::sensitivity::claims_table_json(json)));
        if let Some(svg) = fig {
            s.push_str(&figure(
                "fig-indices",
                "Which choices drive the model's stance-mean changes: partial rank correlation (LHS) or Sobol total-order index (Saltelli) of each parameter with each output; the strongest parameters.",
                svg,
            ));
        }
    }
    s.push_str("</body></html>\n");
    s
}

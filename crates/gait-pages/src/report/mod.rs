//! The study report as one self-contained HTML page: figures as inline SVG, no script,
//! no network access needed to view it. Its sections are those the study asks: the
//! cohort flow, descriptives, correlations (when asked) with their scatter plots,
//! comparisons (every design of the study), the curves of each design over the cycle
//! (per pair of groups; per paired design both members' curves and the paired
//! SPM{t}; per F or T² design its field with the threshold and the F/T² tables),
//! and, when the study asks for the model, the model's table, its claims and
//! stick figures, the summary (model beside clinic) and, when given, the sensitivity
//! study beside the summary. Every table is built by
//! `gait_study::tables` (the same builders the text, Markdown and CSV outputs use):
//! the page formats numbers, it computes none.

use std::fmt::Write as _;

mod build;
pub use build::ReportRequest;

use gait_study::{tables, ClinicalData, Study, StudyReport, Table};
use gaitstats::normative::NormativeSet;
use triceps_sim::sensitivity::{Beside, Report};
use triceps_sim::{Model, RunResult};

use crate::figures::curves::{CurvesFigure, Signs};
use crate::figures::field::FieldFigure;
use crate::figures::flow::FlowFigure;
use crate::figures::indices::IndicesFigure;
use crate::figures::scatter::ScatterFigure;
use crate::figures::sticks::SticksFigure;
use crate::figures::{to_svg, Figure};
use crate::html::{escape, figure, table, CSP_META};
use crate::sensitivity::claims_table;
use crate::PagesError;

/// The sensitivity study beside the summary: the bands and shares beside the
/// summary's values and verdicts, the claims' shares and the indices figure of its
/// report ([`SensitivitySection::new`]).
#[derive(Debug, Clone)]
pub struct SensitivitySection {
    /// The sensitivity report's file, as the page names it.
    pub file: String,
    /// How many parameter samples the study ran.
    pub samples: u64,
    /// Its design (`lhs`, `sobol`).
    pub design: String,
    /// The bands and shares beside the summary's model values and verdicts.
    pub tables: Vec<Table>,
    /// The claims' shares of samples.
    pub claims: Table,
    /// Which choices drive the model's outputs (`None`: the report has no indices).
    pub indices: Option<IndicesFigure>,
}

impl SensitivitySection {
    /// The section of `report` put `beside` the summary, with `tables` (the bands and
    /// shares beside the summary's model values and verdicts).
    pub fn new(report: &Report, beside: &Beside, tables: Vec<Table>) -> Self {
        Self {
            tables,
            claims: claims_table(
                "sensitivity_claims",
                "The paper's claims under the sensitivity study: share of samples in which each holds",
                &report.claims,
            ),
            indices: IndicesFigure::from_report(report),
            file: beside.file.clone(),
            samples: beside.samples,
            design: beside.design.clone(),
        }
    }
}

/// Everything the report page shows.
#[derive(Debug, Clone, Copy)]
pub struct ReportPage<'a> {
    /// The program's version, as the page's first line names it (`gaitkit <version>`).
    pub version: &'a str,
    /// The study the report is of (its groups name the flow's boxes).
    pub study: &'a Study,
    /// Its legs, kinematics and cohort (the flow and the scatter plots' points).
    pub clinic: &'a ClinicalData,
    /// The report: analysis, curves, model and summary.
    pub report: &'a StudyReport,
    /// ` — <note>` appended to every table's title (the shipped sample standing in for
    /// inputs not given), or empty.
    pub title_suffix: &'a str,
    /// The normal band behind the curves.
    pub normal: &'a NormativeSet,
    /// The orientation the curves are drawn in.
    pub signs: Signs,
    /// The model of the stick figures (`None`: the study does not ask for the model,
    /// and the page has no model sections).
    pub model: Option<&'a Model>,
    /// The runs drawn as stick figures (every posture × muscle condition).
    pub runs: &'a [RunResult],
    /// The sensitivity study beside the summary, when given.
    pub sensitivity: Option<&'a SensitivitySection>,
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1200px;padding:0 1em;color:#111}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.85em}caption{text-align:left;font-weight:bold;padding:.3em 0}\
th,td{border:1px solid #ddd;padding:.2em .5em}th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto;display:block}figcaption{font-size:.9em;color:#444}\
.note{background:#fff8e0;border:1px solid #e8d890;padding:.5em 1em}.sticks{display:flex;flex-wrap:wrap;gap:1em}\
.sticks figure{flex:0 1 auto}";

/// What a curve figure's caption adds when its panels carry the confidence band of
/// the mean difference (`ci = true`); empty otherwise.
fn ci_caption(fig: &CurvesFigure) -> &'static str {
    if fig.panels.iter().any(|p| p.ci.is_some()) {
        "Between the curves and the SPM{t}: the mean difference a − b with its simultaneous 100(1 − α) % confidence band (spm1d's ci_twosample / ci_pairedsample; where the band leaves 0 the SPM{t} has a cluster). "
    } else {
        ""
    }
}

/// A figure of the page: its id, caption and SVG.
type PageFigure = (String, String, String);

impl ReportPage<'_> {
    /// The caption of the curve figures' orientation.
    fn orientation(&self) -> String {
        let how = match self.signs {
            Signs::Pig => "dorsiflexion, flexion and internal rotation up, as Nexus and Polygon draw them; the SPM{t} is that of the plotted curve",
            Signs::Paper => "plantarflexion and pelvic retraction up (--signs paper)",
        };
        format!(
            "Drawn in {}: {how} (each axis states it; the tables are in the paper's signs).",
            self.signs.heading()
        )
    }

    /// The page's figures: the flow, the scatter plots (when the study asks
    /// correlations), and per curves comparison the groups' curves and one figure per
    /// paired design.
    fn figures(&self) -> Result<Vec<PageFigure>, PagesError> {
        let mut out = vec![(
            "fig-flow".into(),
            "Cohort flow: legs removed by each criterion, in the order the criteria ran.".into(),
            to_svg(&FlowFigure::of(self.clinic, self.study))?,
        )];
        if !self.report.analysis.correlations.is_empty() {
            let scatter = ScatterFigure::from_analysis(self.clinic, &self.report.analysis);
            out.push(("fig-scatter".into(), scatter.caption(), to_svg(&scatter)?));
        }
        for (i, c) in self.report.curves.iter().enumerate() {
            if c.group_a.is_some() {
                let fig = CurvesFigure::from_report(c, self.normal, self.signs);
                out.push((
                    format!("fig-curves-{}", i + 1),
                    format!("Gait-cycle curves, {}{}: group means ± SEM, mean toe-off (dashed), the stretches where the pointwise t-tests give p < α (bar; uncorrected), the normal band behind ({}); beneath each panel the two-sample SPM{{t}} of a − b with ±t* (dashed) and its clusters shaded, with cluster p; a warning in red where the SPM{{t}} cannot be trusted. {}",
                        fig.title,
                        c.condition.as_deref().map(|x| format!(" ({x})")).unwrap_or_default(),
                        self.normal.label(),
                        [ci_caption(&fig), self.orientation().as_str()].concat()),
                    to_svg(&fig)?,
                ));
            }
            for (k, fig) in
                CurvesFigure::from_designs(c, self.normal, self.signs, tables::design_label)
                    .into_iter()
                    .enumerate()
            {
                out.push((
                    format!("fig-design-{}-{}", i + 1, k + 1),
                    format!("Gait-cycle curves of the pairs, {}: both members' means ± SEM over the pairs, their mean toe-off (dashed), the normal band behind ({}); beneath each panel the SPM{{t}} of the pairs' differences a − b (paired) with ±t* (dashed) and its clusters shaded, with cluster p; a warning in red where the SPM{{t}} cannot be trusted or is not computable. {}",
                        fig.title, self.normal.label(), [ci_caption(&fig), self.orientation().as_str()].concat()),
                    to_svg(&fig)?,
                ));
            }
            for (k, fig) in FieldFigure::of_reports(std::slice::from_ref(c))
                .into_iter()
                .enumerate()
            {
                out.push((
                    format!("fig-field-{}-{}", i + 1, k + 1),
                    fig.caption(),
                    to_svg(&fig)?,
                ));
            }
        }
        Ok(out)
    }

    /// The whole page.
    pub fn html(&self) -> Result<String, PagesError> {
        let figs = self.figures()?;
        let indices = self
            .sensitivity
            .and_then(|b| b.indices.as_ref())
            .map(to_svg)
            .transpose()?;
        let mut sticks = Vec::new();
        if let Some(model) = self.model {
            for s in SticksFigure::from_runs(model, self.runs) {
                sticks.push((s.name().to_owned(), to_svg(&s)?, s.muscle.clone()));
            }
        }
        let criteria =
            serde_json::to_string_pretty(&self.clinic.criteria).map_err(PagesError::Criteria)?;
        Ok(self.write(&criteria, &figs, &sticks, indices.as_deref()))
    }

    /// The page's text around its drawn figures: `figs` (id, caption, SVG), `sticks`
    /// (stem, SVG, muscle) and the sensitivity indices' SVG.
    fn write(
        &self,
        criteria: &str,
        figs: &[PageFigure],
        sticks: &[(String, String, String)],
        indices: Option<&str>,
    ) -> String {
        let r = self.report;
        let a = &r.analysis;
        let mut s = String::new();
        let suffix = self.title_suffix;
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">{CSP_META}\
             <title>gaitkit report — study {}{}</title><style>{STYLE}</style></head><body>\n\
             <h1>gaitkit report — study {}</h1>\n<p>gaitkit {}. Study <code>{}</code>{}; groups {}{}. \
             Legs table <code>{}</code>; kinematics <code>{}</code>. \
             Unit of analysis: {}; t-test: {}; Spearman p: {}; adjustment: {}. Angles in deg, \
             the paper's signs (plantarflexion +, pelvic retraction +, hip internal rotation +).</p>\n",
            escape(&r.study.name),
            escape(suffix),
            escape(&r.study.name),
            self.version,
            escape(&r.study.name),
            r.study
                .file
                .as_deref()
                .map(|f| format!(" (<code>{}</code>)", escape(f)))
                .unwrap_or_else(|| " (built in)".into()),
            escape(&r.study.groups.join(", ")),
            if r.study.conditions.is_empty() {
                String::new()
            } else {
                format!("; conditions {}", escape(&r.study.conditions.join(", ")))
            },
            escape(&r.data.legs),
            escape(&r.data.kinematics.join(", ")),
            a.settings.unit.name(),
            a.settings.test,
            a.settings.spearman_p,
            a.settings.adjust,
        );
        if let Some(d) = &r.study.description {
            let _ = writeln!(s, "<p class=\"description\">{}</p>", escape(d));
        }
        if r.data.synthetic_sample {
            s.push_str(
                "<p class=\"note\">These inputs are the shipped sample: SYNTHETIC — NOT PATIENT DATA \
                 (see data/sample/README.txt).</p>\n",
            );
        }
        let mark = |mut t: Table| {
            if !suffix.is_empty() && !t.title.contains(suffix) {
                t.title.push_str(suffix);
            }
            table(&t)
        };
        let fig = |id: &str| {
            figs.iter()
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
            escape(criteria)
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
        let mut section = 2;
        let mut heading = |s: &mut String, id: &str, title: &str| {
            section += 1;
            let _ = writeln!(s, "<h2 id=\"{id}\">{section}. {title}</h2>");
        };
        if !a.correlations.is_empty() {
            heading(&mut s, "correlations", "Correlations");
            s.push_str(&mark(tables::correlations_table(a)));
            s.push_str(&fig("fig-scatter"));
        }
        heading(&mut s, "comparisons", "Comparisons");
        for t in tables::comparisons_tables(a) {
            s.push_str(&mark(t));
        }
        if let Some(t) = tables::skipped_table(&a.skipped) {
            s.push_str(&mark(t));
        }
        if !r.curves.is_empty() {
            heading(&mut s, "curves", "Curves over the gait cycle");
        }
        for (i, c) in r.curves.iter().enumerate() {
            if c.group_a.is_some() {
                s.push_str(&fig(&format!("fig-curves-{}", i + 1)));
                s.push_str(&mark(tables::curves_table(c)));
                s.push_str(&mark(tables::toe_off_table(c)));
            }
            for f in figs
                .iter()
                .filter(|f| f.0.starts_with(&format!("fig-design-{}-", i + 1)))
            {
                s.push_str(&figure(&f.0, &f.1, &f.2));
            }
            for t in tables::curve_designs_tables(c) {
                s.push_str(&mark(t));
            }
            for f in figs
                .iter()
                .filter(|f| f.0.starts_with(&format!("fig-field-{}-", i + 1)))
            {
                s.push_str(&figure(&f.0, &f.1, &f.2));
            }
            for t in tables::field_designs_tables(c) {
                s.push_str(&mark(t));
            }
        }
        if let Some(m) = &r.model {
            heading(&mut s, "model", "The model");
            s.push_str(&mark(tables::model_table(&m.runs)));
            if !m.claims.is_empty() {
                s.push_str(&mark(tables::claims_table(&m.claims)));
            }
            s.push_str("<div class=\"sticks\">\n");
            for (stem, svg, muscle) in sticks {
                s.push_str(&figure(
                    &format!("fig-{stem}"),
                    &format!("Stick figures, {muscle} activated: start posture (grey) and at recoil (black); lateral, frontal and top views."),
                    svg,
                ));
            }
            s.push_str("</div>\n");
        }
        if let Some(sum) = &r.summary {
            heading(&mut s, "summary", "Summary: the model beside the clinic");
            for t in tables::summary_tables(sum) {
                s.push_str(&mark(t));
            }
        }
        if let Some(beside) = self.sensitivity {
            heading(&mut s, "sensitivity", "How sure is the model?");
            let _ = writeln!(
                s,
                "<p>The model's values and verdicts above under the choices the paper leaves open \
                 (<code>{}</code>: {} samples, design {}; factors, ranges and reasons in its JSON and \
                 in docs/sensitivity.md).</p>",
                escape(&beside.file),
                beside.samples,
                escape(&beside.design)
            );
            for t in &beside.tables {
                s.push_str(&mark(t.clone()));
            }
            s.push_str(&mark(beside.claims.clone()));
            if let Some(svg) = indices {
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
}

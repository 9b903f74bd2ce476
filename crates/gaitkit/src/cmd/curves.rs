//! `gaitkit curves`: the pointwise comparison over the gait cycle (the paper's
//! Fig. 3): per variable, each group's mean and SEM at every % of the cycle, the
//! t-test at each sample, the stretches where p < α, and each group's mean toe-off.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gaitstats::analysis::{self, CurvesConfig, CurvesReport, Unit};
use gaitstats::stats::{Alpha, Variance};

use super::analyze::{cell, groups, note, p_cell, skipped_table};
use super::input::CohortInput;
use crate::render::{print_json, print_tables, Format, Table};

#[derive(Args, Debug)]
pub struct CurvesArgs {
    #[command(flatten)]
    pub input: CohortInput,
    /// Significance level of the stretches (unadjusted, as in the paper).
    #[arg(long, value_name = "ALPHA", default_value_t = 0.05)]
    pub alpha: f64,
    /// Variables, comma-separated, in the paper's signs (default hip_flexion,
    /// knee_flexion, ankle_plantarflexion, hip_internal_rotation, pelvic_retraction,
    /// foot_progression).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub variables: Vec<String>,
    /// The two groups compared, a,b (differences a − b; default hemiplegia,diplegia).
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub groups: Vec<String>,
    /// Welch's t-test at each sample instead of Student's.
    #[arg(long)]
    pub welch: bool,
    /// Unit of analysis: leg (default) or patient (a patient's curves averaged).
    #[arg(long, value_name = "UNIT", default_value = "leg", value_parser = parse_unit)]
    pub unit: Unit,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
}

fn parse_unit(s: &str) -> Result<Unit, String> {
    s.parse()
        .map_err(|e: gaitstats::analysis::AnalysisError| e.to_string())
}

impl CurvesArgs {
    fn config(&self) -> anyhow::Result<CurvesConfig> {
        let mut c = CurvesConfig::default();
        if !self.variables.is_empty() {
            c.variables = self
                .variables
                .iter()
                .map(|v| analysis::parameter(v).with_context(|| format!("--variables {v}")))
                .collect::<anyhow::Result<_>>()?;
        }
        let g = groups(&self.groups, 2)?;
        if g.len() != 2 {
            anyhow::bail!("--groups {}: give two groups, a,b", self.groups.join(","));
        }
        c.group_a = g[0].clone();
        c.group_b = g[1].clone();
        c.alpha = Alpha::new(self.alpha).context("--alpha")?;
        c.variance = if self.welch {
            Variance::Welch
        } else {
            Variance::Pooled
        };
        c.unit = self.unit;
        Ok(c)
    }
}

pub fn run(args: &CurvesArgs) -> anyhow::Result<ExitCode> {
    let config = args.config()?;
    let loaded = args.input.load()?;
    let report = analysis::curves(&loaded.cohort, &loaded.kinematics, &config)
        .context("comparing the curves")?;
    match args.format {
        Format::Json => print_json(&report)?,
        f => print_tables(
            &curves_tables(&report, f == Format::Csv),
            f,
            args.csv_dir.as_deref(),
        )?,
    }
    Ok(ExitCode::SUCCESS)
}

/// Toe-off, stretches, then one table per variable with every sample.
pub fn curves_tables(r: &CurvesReport, full: bool) -> Vec<Table> {
    let (a, b) = (&r.group_a, &r.group_b);
    let mut toe = Table::new(
        "toe_off",
        "Mean toe-off per group",
        &[
            "group",
            "n",
            "toe-off mean (% of cycle)",
            "SD (% of cycle)",
            "SEM (% of cycle)",
            "note",
        ],
    );
    for t in &r.toe_off {
        toe.push(vec![
            t.group.clone(),
            t.stats.n.to_string(),
            cell(t.stats.mean, 1, full),
            cell(t.stats.sd, 1, full),
            cell(t.stats.sem, 1, full),
            t.stats.reason.clone().unwrap_or_default(),
        ]);
    }
    let mut stretches = Table::new(
        "stretches",
        &format!(
            "Stretches where p < {} ({} t-test at each sample, {a} vs {b}, unit: {})",
            r.alpha, r.test, r.unit
        ),
        &[
            "variable",
            "start (% of cycle)",
            "end (% of cycle)",
            "samples",
        ],
    );
    for v in &r.variables {
        for s in &v.stretches {
            stretches.push(vec![
                v.variable.to_string(),
                format!("{}", s.start_pct()),
                format!("{}", s.end_pct()),
                s.samples().to_string(),
            ]);
        }
    }
    let mut out = vec![toe, stretches];
    for v in &r.variables {
        let u = v.unit;
        let headers = [
            "% of cycle".to_owned(),
            format!("n {a}"),
            format!("mean {a} ({u})"),
            format!("SEM {a} ({u})"),
            format!("n {b}"),
            format!("mean {b} ({u})"),
            format!("SEM {b} ({u})"),
            "t".to_owned(),
            "df".to_owned(),
            "p".to_owned(),
            format!("p < {}", r.alpha),
            "note".to_owned(),
        ];
        let refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let title = format!(
            "{} ({u}): {} {a} vs {} {b}{}",
            v.variable,
            v.n_a,
            v.n_b,
            if v.patients_with_two_legs > 0 {
                format!(
                    "; {} patients with two legs entered as independent",
                    v.patients_with_two_legs
                )
            } else {
                String::new()
            }
        );
        let mut t = Table::new(&format!("curve_{}", v.variable), &title, &refs);
        for s in &v.samples {
            t.push(vec![
                format!("{}", s.pct),
                s.n_a.to_string(),
                cell(s.mean_a, 2, full),
                cell(s.sem_a, 2, full),
                s.n_b.to_string(),
                cell(s.mean_b, 2, full),
                cell(s.sem_b, 2, full),
                cell(s.t, 3, full),
                cell(s.df, 1, full),
                p_cell(s.p, full),
                if s.significant { "yes" } else { "no" }.to_owned(),
                s.reason.clone().unwrap_or_default(),
            ]);
        }
        if !v.left_out.is_empty() || v.reason.is_some() {
            t.title = format!("{} — {}", t.title, note(v.reason.as_deref(), &v.left_out));
        }
        out.push(t);
    }
    if let Some(t) = skipped_table(&r.skipped) {
        out.push(t);
    }
    out
}

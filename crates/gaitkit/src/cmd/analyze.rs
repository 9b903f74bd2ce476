//! `gaitkit analyze`: the cohort, descriptives per group, the study's Spearman
//! correlations and the hemiplegia-vs-diplegia comparisons (or the pairs, windows and
//! groups a user asks for), as tables, JSON (the output contract), CSV or Markdown.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gaitstats::analysis::{
    self, Analysis, AnalysisConfig, AnalysisReport, ComparisonSpec, LeftOut, Skipped, Unit,
};
use gaitstats::stats::{Adjust, PValue, Permutation, Variance};
use gaitstats::{Parameter, Window};

use super::input::{CohortInput, WindowArgs};
use crate::render::{num, print_json, print_tables, Format, Table};

#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub input: CohortInput,
    #[command(flatten)]
    pub windows: WindowArgs,
    #[command(flatten)]
    pub stats: StatsArgs,
    /// x parameters of the correlations, comma-separated (default ankle_plantarflexion).
    #[arg(long = "x", value_name = "PARAM", value_delimiter = ',')]
    pub x: Vec<String>,
    /// y parameters of the correlations, comma-separated (default
    /// pelvic_retraction,hip_internal_rotation); every x is correlated with every y.
    #[arg(long = "y", value_name = "PARAM", value_delimiter = ',')]
    pub y: Vec<String>,
    /// Windows of the correlations and of the plantarflexion / retraction / hip
    /// rotation comparisons, comma-separated (default stance,midstance and every
    /// --window given).
    #[arg(long = "windows", value_name = "LIST", value_delimiter = ',')]
    pub over: Vec<String>,
    /// The groups: one (correlations only) or two (group a, group b; differences are
    /// a − b). Default hemiplegia,diplegia.
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub groups: Vec<String>,
    /// Replace the comparisons by these, PARAM@WINDOW, comma-separated (e.g.
    /// knee_flexion@midstance).
    #[arg(long, value_name = "PARAM@WINDOW", value_delimiter = ',')]
    pub compare: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
}

/// The statistics options shared with `gaitkit curves`.
#[derive(Args, Debug, Clone)]
pub struct StatsArgs {
    /// Welch's t-test (unequal variances) instead of Student's (pooled, the default).
    #[arg(long)]
    pub welch: bool,
    /// Spearman p by permutation (full enumeration for n ≤ 10, else seeded Monte-Carlo).
    #[arg(long)]
    pub exact: bool,
    /// Monte-Carlo permutations with --exact (n > 10), at least 1000.
    #[arg(long, value_name = "N", default_value_t = Permutation::DEFAULT_PERMUTATIONS, requires = "exact")]
    pub permutations: u64,
    /// Seed of the Monte-Carlo permutations with --exact.
    #[arg(long, value_name = "S", default_value_t = Permutation::DEFAULT_SEED, requires = "exact")]
    pub seed: u64,
    /// Adjust the report's p-values: none (default, as the paper), holm, bh.
    #[arg(long, value_name = "METHOD", default_value = "none", value_parser = parse_adjust)]
    pub adjust: Adjust,
    /// Unit of analysis: leg (default, as the paper) or patient (a patient's legs averaged).
    #[arg(long, value_name = "UNIT", default_value = "leg", value_parser = parse_unit)]
    pub unit: Unit,
}

fn parse_adjust(s: &str) -> Result<Adjust, String> {
    s.parse()
        .map_err(|e: gaitstats::stats::ParseAdjustError| e.to_string())
}

fn parse_unit(s: &str) -> Result<Unit, String> {
    s.parse()
        .map_err(|e: gaitstats::analysis::AnalysisError| e.to_string())
}

impl StatsArgs {
    pub fn variance(&self) -> Variance {
        if self.welch {
            Variance::Welch
        } else {
            Variance::Pooled
        }
    }

    fn p_value(&self) -> anyhow::Result<PValue> {
        if !self.exact {
            return Ok(PValue::TApprox);
        }
        let perm = Permutation::new(self.permutations, self.seed).context("--permutations")?;
        Ok(PValue::Exact(perm))
    }
}

fn parameters(names: &[String], flag: &str) -> anyhow::Result<Vec<Parameter>> {
    names
        .iter()
        .map(|n| analysis::parameter(n).with_context(|| format!("--{flag} {n}")))
        .collect()
}

/// The groups of `--groups` (default hemiplegia, diplegia), lower case.
pub fn groups(list: &[String], max: usize) -> anyhow::Result<Vec<String>> {
    if list.is_empty() {
        return Ok(vec![analysis::GROUP_A.into(), analysis::GROUP_B.into()]);
    }
    let g: Vec<String> = list.iter().map(|s| s.trim().to_lowercase()).collect();
    if g.iter().any(String::is_empty) || g.len() > max {
        anyhow::bail!(
            "--groups {}: give {} group name(s), comma-separated",
            list.join(","),
            if max == 1 { "one" } else { "one or two" }
        );
    }
    if g.len() == 2 && g[0] == g[1] {
        anyhow::bail!("--groups {}: the two groups are the same", list.join(","));
    }
    Ok(g)
}

impl AnalyzeArgs {
    /// The analysis the flags describe (the study's when none is given).
    pub fn config(&self) -> anyhow::Result<AnalysisConfig> {
        let mut windows = AnalysisConfig::study_windows();
        let mut user_windows = Vec::new();
        for spec in &self.windows.windows {
            let w = Window::parse(spec).with_context(|| format!("--window {spec}"))?;
            if windows.iter().any(|x| x.name() == w.name()) {
                anyhow::bail!(
                    "--window {spec}: a window named `{}` exists already",
                    w.name()
                );
            }
            user_windows.push(w.name().to_owned());
            windows.push(w);
        }
        let over: Vec<String> = if self.over.is_empty() {
            ["stance", "midstance"]
                .into_iter()
                .map(String::from)
                .chain(user_windows)
                .collect()
        } else {
            self.over.iter().map(|w| w.trim().to_owned()).collect()
        };
        for w in &over {
            if !windows.iter().any(|x| x.name() == w) {
                anyhow::bail!(
                    "--windows {w}: no such window (defined: {}; add one with --window NAME=START:END)",
                    windows.iter().map(|x| x.name()).collect::<Vec<_>>().join(", ")
                );
            }
        }
        let over_ref: Vec<&str> = over.iter().map(String::as_str).collect();
        let xs = if self.x.is_empty() {
            vec![Parameter::AnklePlantarflexion]
        } else {
            parameters(&self.x, "x")?
        };
        let ys = if self.y.is_empty() {
            vec![Parameter::PelvicRetraction, Parameter::HipInternalRotation]
        } else {
            parameters(&self.y, "y")?
        };
        let groups = groups(&self.groups, 2)?;
        let group_ref: Vec<&str> = groups.iter().map(String::as_str).collect();
        let correlations = AnalysisConfig::correlation_set(&group_ref, &over_ref, &xs, &ys);
        let comparisons = match (groups.as_slice(), self.compare.is_empty()) {
            ([_], _) => Vec::new(),
            ([a, b], true) => AnalysisConfig::study_comparisons(a, b, &over_ref),
            ([a, b], false) => self
                .compare
                .iter()
                .map(|spec| {
                    let (p, w) = spec.split_once('@').with_context(|| {
                        format!(
                            "--compare {spec}: expected PARAM@WINDOW, e.g. knee_flexion@midstance"
                        )
                    })?;
                    let parameter =
                        analysis::parameter(p).with_context(|| format!("--compare {spec}"))?;
                    let w = w.trim();
                    if !windows.iter().any(|x| x.name() == w) {
                        anyhow::bail!("--compare {spec}: no window named `{w}`");
                    }
                    Ok(ComparisonSpec {
                        parameter,
                        window: w.to_owned(),
                        group_a: a.clone(),
                        group_b: b.clone(),
                    })
                })
                .collect::<anyhow::Result<Vec<_>>>()?,
            _ => unreachable!("groups() returns one or two groups"),
        };
        Ok(AnalysisConfig {
            unit: self.stats.unit,
            variance: self.stats.variance(),
            p_value: self.stats.p_value()?,
            adjust: self.stats.adjust,
            windows,
            correlations,
            comparisons,
        })
    }
}

pub fn run(args: &AnalyzeArgs) -> anyhow::Result<ExitCode> {
    let config = args.config()?;
    let loaded = args.input.load()?;
    let report = Analysis::run(&loaded.cohort, &loaded.kinematics, &loaded.legs, &config)
        .context("running the analysis")?;
    match args.format {
        Format::Json => print_json(&report)?,
        f => {
            let mut tables = super::cohort::cohort_tables(&report.cohort);
            tables.extend(report_tables(&report, f == Format::Csv));
            print_tables(&tables, f, args.csv_dir.as_deref())?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// A number cell: full precision for CSV, `decimals` places for reading.
pub fn cell(v: Option<f64>, decimals: usize, full: bool) -> String {
    match v {
        Some(x) if full && x.is_finite() => format!("{x}"),
        _ => num(v, decimals),
    }
}

/// A p-value cell: 4 decimals, or 2 significant digits below 0.0001.
pub fn p_cell(p: Option<f64>, full: bool) -> String {
    match p {
        Some(x) if full && x.is_finite() => format!("{x}"),
        Some(x) if x.is_finite() && x < 1e-4 => format!("{x:.1e}"),
        _ => num(p, 4),
    }
}

/// The reason a statistic is null, or which legs were left out.
pub fn note(reason: Option<&str>, left_out: &[LeftOut]) -> String {
    let mut parts = Vec::new();
    if let Some(r) = reason {
        parts.push(r.to_owned());
    }
    if !left_out.is_empty() {
        let legs: Vec<String> = left_out
            .iter()
            .map(|l| format!("{} {} {}", l.patient_id, l.side, l.visit_date))
            .collect();
        parts.push(format!(
            "left out ({}): {}",
            left_out[0].reason,
            legs.join(", ")
        ));
    }
    parts.join("; ")
}

/// Decimals for reading: 2 for angles (deg), 3 for kinetics (N·m/kg, W/kg).
fn decimals(unit: &str) -> usize {
    if unit == "deg" {
        2
    } else {
        3
    }
}

fn unit_slug(unit: &str) -> &'static str {
    match unit {
        "deg" => "deg",
        "N·m/kg" => "n_m_per_kg",
        "W/kg" => "w_per_kg",
        _ => "other",
    }
}

/// Settings, descriptives, correlations and comparisons as tables (units in headers).
pub fn report_tables(r: &AnalysisReport, full: bool) -> Vec<Table> {
    let s = &r.settings;
    let mut settings = Table::new("settings", "Settings", &["setting", "value"]);
    settings.push(vec!["unit of analysis".into(), s.unit.to_string()]);
    settings.push(vec!["t-test".into(), s.test.to_string()]);
    let sp = match (s.permutations, s.seed) {
        (Some(m), Some(seed)) => format!(
            "{} (Monte-Carlo above n = 10: {m} permutations, seed {seed})",
            s.spearman_p
        ),
        _ => s.spearman_p.to_owned(),
    };
    settings.push(vec!["Spearman p".into(), sp]);
    settings.push(vec!["p adjustment".into(), s.adjust.to_string()]);
    settings.push(vec![
        "confidence level".into(),
        format!("{}", s.confidence_level),
    ]);
    let mut windows = Table::new(
        "windows",
        "Windows (both ends included)",
        &["window", "span (% of cycle)"],
    );
    for w in &r.windows {
        windows.push(vec![w.name().to_owned(), w.describe()]);
    }
    let mut out = vec![settings, windows];

    // Descriptives: one table per unit.
    let mut units: Vec<&str> = Vec::new();
    for d in &r.descriptives {
        if d.window.is_some() && !units.contains(&d.unit) {
            units.push(d.unit);
        }
    }
    for u in units {
        let h = |name: &str| format!("{name} ({u})");
        let (m, sd, sem) = (h("mean"), h("SD"), h("SEM"));
        let mut t = Table::new(
            &format!("descriptives_{}", unit_slug(u)),
            &format!("Descriptives per group, {u}"),
            &["group", "parameter", "window", "n", &m, &sd, &sem, "note"],
        );
        let dec = decimals(u);
        for d in r
            .descriptives
            .iter()
            .filter(|d| d.window.is_some() && d.unit == u)
        {
            t.push(vec![
                d.group.clone(),
                d.parameter.clone(),
                d.window.clone().unwrap_or_default(),
                d.stats.n.to_string(),
                cell(d.stats.mean, dec, full),
                cell(d.stats.sd, dec, full),
                cell(d.stats.sem, dec, full),
                note(d.stats.reason.as_deref(), &d.left_out),
            ]);
        }
        out.push(t);
    }
    let mut demo = Table::new(
        "descriptives_demographics",
        "Age and body mass per group",
        &[
            "group", "quantity", "n", "mean", "SD", "SEM", "unit", "note",
        ],
    );
    for d in r.descriptives.iter().filter(|d| d.window.is_none()) {
        demo.push(vec![
            d.group.clone(),
            d.parameter.clone(),
            d.stats.n.to_string(),
            cell(d.stats.mean, 1, full),
            cell(d.stats.sd, 1, full),
            cell(d.stats.sem, 1, full),
            d.unit.to_owned(),
            note(d.stats.reason.as_deref(), &d.left_out),
        ]);
    }
    out.push(demo);

    let mut corr = Table::new(
        "correlations",
        &format!("Spearman correlations (unit: {})", s.unit),
        &[
            "group",
            "window",
            "x",
            "y",
            "n",
            "rho",
            "rho 95 % CI low",
            "rho 95 % CI high",
            "p",
            "p adjusted",
            "p method",
            "patients with two legs",
            "note",
        ],
    );
    for c in &r.correlations {
        corr.push(vec![
            c.group.clone(),
            c.window.clone(),
            c.x.to_string(),
            c.y.to_string(),
            c.stats.n.to_string(),
            cell(c.stats.rho, 3, full),
            cell(c.stats.ci_low, 3, full),
            cell(c.stats.ci_high, 3, full),
            p_cell(c.stats.p, full),
            p_cell(c.p_adjusted, full),
            c.stats
                .p_method
                .map(|m| {
                    serde_json::to_value(m)
                        .ok()
                        .and_then(|v| v.as_str().map(String::from))
                        .unwrap_or_default()
                })
                .unwrap_or_else(|| "—".into()),
            c.patients_with_two_legs.to_string(),
            note(
                c.stats.reason.as_deref().or(c.stats.ci_reason.as_deref()),
                &c.left_out,
            ),
        ]);
    }
    out.push(corr);

    let mut units: Vec<&str> = Vec::new();
    for c in &r.comparisons {
        if !units.contains(&c.unit) {
            units.push(c.unit);
        }
    }
    for u in units {
        let h = |name: &str| format!("{name} ({u})");
        let headers = [
            "parameter".to_owned(),
            "window".to_owned(),
            "group a".to_owned(),
            "group b".to_owned(),
            "n a".to_owned(),
            "n b".to_owned(),
            h("mean a"),
            h("mean b"),
            h("difference a − b"),
            h("95 % CI low"),
            h("95 % CI high"),
            "t".to_owned(),
            "df".to_owned(),
            "p".to_owned(),
            "p adjusted".to_owned(),
            "Hedges' g".to_owned(),
            "patients with two legs".to_owned(),
            "note".to_owned(),
        ];
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let mut t = Table::new(
            &format!("comparisons_{}", unit_slug(u)),
            &format!(
                "Group comparisons ({} t-test, unit: {}), {u}",
                s.test, s.unit
            ),
            &header_refs,
        );
        let dec = decimals(u);
        for c in r.comparisons.iter().filter(|c| c.unit == u) {
            t.push(vec![
                c.parameter.to_string(),
                c.window.clone(),
                c.group_a.clone(),
                c.group_b.clone(),
                c.stats.n_a.to_string(),
                c.stats.n_b.to_string(),
                cell(c.stats.mean_a, dec, full),
                cell(c.stats.mean_b, dec, full),
                cell(c.stats.mean_diff, dec, full),
                cell(c.stats.ci_low, dec, full),
                cell(c.stats.ci_high, dec, full),
                cell(c.stats.t, 3, full),
                cell(c.stats.df, 1, full),
                p_cell(c.stats.p, full),
                p_cell(c.p_adjusted, full),
                cell(c.stats.hedges_g, 3, full),
                c.patients_with_two_legs.to_string(),
                note(c.stats.reason.as_deref(), &c.left_out),
            ]);
        }
        out.push(t);
    }
    if let Some(t) = skipped_table(&r.skipped) {
        out.push(t);
    }
    out
}

/// The statistics not run for lack of an input column.
pub fn skipped_table(skipped: &[Skipped]) -> Option<Table> {
    if skipped.is_empty() {
        return None;
    }
    let mut t = Table::new("skipped", "Not run", &["kind", "what", "window", "reason"]);
    for s in skipped {
        t.push(vec![
            s.kind.to_owned(),
            s.what.clone(),
            s.window.clone().unwrap_or_default(),
            s.reason.clone(),
        ]);
    }
    Some(t)
}

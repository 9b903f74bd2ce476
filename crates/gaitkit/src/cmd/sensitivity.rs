//! `gaitkit sensitivity`: how much each prediction and each of the paper's claims
//! depends on what the paper did not say. Samples the factors of a ranges file
//! (`data/sensitivity.toml` by default) by Latin hypercube or Saltelli's design, runs
//! the whole sweep for every sample on every core, and reports bands, the claims'
//! and directions' shares, and the drivers of each headline output
//! (`triceps_sim::sensitivity`).
//!
//! `--shard K/M` runs the K-th of M slices of the design and writes a slice file
//! (JSON); `gaitkit sensitivity merge FILES...` summarises slices into the report,
//! byte for byte what the unsharded run prints.
//!
//! Exit codes: 0 success (failed runs are listed, not errors); 1 bad input (ranges
//! or posture file, parameter, shard, slice files that do not belong together).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, Subcommand, ValueEnum};
use serde::{Deserialize, Serialize};
use triceps_sim::sensitivity::{
    self as sens, DefaultRuns, Design, IndexKind, Ranges, Report, SampleResult, Study,
};
use triceps_sim::{Parameters, PostureLibrary, Side};

use crate::render::{num, to_markdown, to_text, write_csv, Format, Table};

/// The sampling design.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignArg {
    /// Latin hypercube; partial rank correlation coefficients.
    Lhs,
    /// Saltelli's design (N·(k + 2) samples); Sobol first- and total-order indices.
    Sobol,
}

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SensitivityArgs {
    #[command(subcommand)]
    pub command: Option<SensitivityCommand>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Subcommand, Debug)]
pub enum SensitivityCommand {
    /// Combine the slice files of `--shard` runs into the report.
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Base samples N (the Saltelli design runs N·(k + 2)).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub samples: usize,
    /// Seed of the design (and of the bootstrap).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = DesignArg::Lhs)]
    pub design: DesignArg,
    /// Fix the posture set (drops the ranges file's `ankle_set` factor); without it
    /// the set is `equinus` and the ankle set is sampled as the file says.
    #[arg(long, value_name = "NAME")]
    pub posture_set: Option<String>,
    /// Ranges file (TOML, the form of data/sensitivity.toml); default: the shipped one.
    #[arg(long, value_name = "FILE")]
    pub ranges: Option<PathBuf>,
    /// Posture file (TOML, the form of data/postures.toml); default: the shipped one.
    #[arg(long, value_name = "FILE")]
    pub postures: Option<PathBuf>,
    /// Override a model parameter for every sample (repeatable), as for `simulate`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "T")]
    pub threads: Option<usize>,
    /// Run only slice K of M (1 ≤ K ≤ M) and write its slice file (JSON) for
    /// `sensitivity merge`.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Output format (not for --shard, which writes a slice file).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The slice files, all M of them, in any order.
    #[arg(required = true, value_name = "FILES")]
    pub files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// What a slice was computed from, verbatim, so the merge rebuilds the same study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Inputs {
    samples: usize,
    seed: u64,
    design: Design,
    posture_set: String,
    fixed_set: bool,
    ranges_source: String,
    ranges_text: String,
    postures_source: String,
    postures_text: String,
    set: Vec<String>,
}

/// A slice file.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Slice {
    kind: String,
    shard: usize,
    shards: usize,
    rows: usize,
    first_row: usize,
    end_row: usize,
    inputs: Inputs,
    defaults: Vec<DefaultRuns>,
    results: Vec<SampleResult>,
}

const SLICE_KIND: &str = "gaitkit sensitivity slice v1";

fn parse_shard(s: &str) -> anyhow::Result<(usize, usize)> {
    let bad = || anyhow::anyhow!("--shard `{s}`: expected K/M with 1 ≤ K ≤ M, e.g. 3/10");
    let (k, m) = s.split_once('/').ok_or_else(bad)?;
    let (k, m): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        m.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || m == 0 || k > m {
        return Err(bad());
    }
    Ok((k, m))
}

/// The rows of slice k of m (1-based) of `rows` rows: contiguous, sizes within one.
fn slice_rows(rows: usize, k: usize, m: usize) -> std::ops::Range<usize> {
    (rows * (k - 1) / m)..(rows * k / m)
}

fn build_study(inputs: &Inputs) -> anyhow::Result<Study> {
    let mut params = Parameters::default();
    for s in &inputs.set {
        let Some((name, value)) = s.split_once('=') else {
            bail!("--set `{s}`: expected NAME=VALUE");
        };
        params
            .set(name.trim(), value.trim())
            .with_context(|| format!("--set {s}"))?;
    }
    let library = PostureLibrary::parse(&inputs.postures_text, Path::new(&inputs.postures_source))
        .with_context(|| format!("posture file {}", inputs.postures_source))?;
    library
        .set(&inputs.posture_set)
        .with_context(|| format!("--posture-set {}", inputs.posture_set))?;
    let mut ranges = Ranges::parse(
        &inputs.ranges_text,
        Path::new(&inputs.ranges_source),
        &library,
        &inputs.posture_set,
    )
    .with_context(|| format!("ranges file {}", inputs.ranges_source))?;
    if inputs.fixed_set {
        ranges = ranges.without_ankle_set();
    }
    if inputs.samples == 0 {
        bail!("--samples 0: need at least one sample");
    }
    Ok(Study {
        ranges,
        design: inputs.design,
        samples: inputs.samples,
        seed: inputs.seed,
        posture_set: inputs.posture_set.clone(),
        base: params,
        library,
        side: Side::Right,
    })
}

fn inputs_of(args: &RunArgs) -> anyhow::Result<Inputs> {
    let (ranges_source, ranges_text) = match &args.ranges {
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p)
                .with_context(|| format!("reading --ranges {}", p.display()))?,
        ),
        None => (
            "builtin:data/sensitivity.toml".to_owned(),
            sens::ranges::BUILTIN_RANGES.to_owned(),
        ),
    };
    let (postures_source, postures_text) = match &args.postures {
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p)
                .with_context(|| format!("reading --postures {}", p.display()))?,
        ),
        None => (
            "builtin:data/postures.toml".to_owned(),
            triceps_sim::posture::BUILTIN_POSTURES.to_owned(),
        ),
    };
    Ok(Inputs {
        samples: args.samples,
        seed: args.seed,
        design: match args.design {
            DesignArg::Lhs => Design::Lhs,
            DesignArg::Sobol => Design::Sobol,
        },
        posture_set: args.posture_set.clone().unwrap_or_else(|| "equinus".into()),
        fixed_set: args.posture_set.is_some(),
        ranges_source,
        ranges_text,
        postures_source,
        postures_text,
        set: args.set.clone(),
    })
}

fn threads(t: Option<usize>) -> anyhow::Result<usize> {
    match t {
        Some(0) => bail!("--threads 0: need at least one thread"),
        Some(t) => Ok(t),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

pub fn run(args: &SensitivityArgs) -> anyhow::Result<ExitCode> {
    match &args.command {
        Some(SensitivityCommand::Merge(m)) => merge(m),
        None => run_study(&args.run),
    }
}

fn run_study(args: &RunArgs) -> anyhow::Result<ExitCode> {
    let inputs = inputs_of(args)?;
    let study = build_study(&inputs)?;
    let threads = threads(args.threads)?;
    let rows = study.row_count();
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let range = match shard {
        Some((k, m)) => slice_rows(rows, k, m),
        None => 0..rows,
    };
    let defaults = study
        .default_runs(threads)
        .context("the runs at the defaults")?;
    let bar = super::plot::progress(range.len() as u64);
    bar.set_message("samples");
    let results = study
        .run_rows(range.clone(), threads, &|| bar.inc(1))
        .context("starting the worker threads")?;
    bar.finish_and_clear();
    match shard {
        Some((k, m)) => {
            let slice = Slice {
                kind: SLICE_KIND.into(),
                shard: k,
                shards: m,
                rows,
                first_row: range.start,
                end_row: range.end,
                inputs,
                defaults,
                results,
            };
            let text = serde_json::to_string(&slice)? + "\n";
            write_out(args.out.as_deref(), text.as_bytes())?;
        }
        None => {
            let report = sens::summarize(
                study.samples,
                study.seed,
                study.design,
                &study.ranges,
                &defaults,
                &results,
            );
            write_out(args.out.as_deref(), &render(&report, args.format)?)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn merge(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    let mut slices: Vec<(PathBuf, Slice)> = Vec::new();
    for f in &args.files {
        let text =
            std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        let s: Slice = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a sensitivity slice file", f.display()))?;
        if s.kind != SLICE_KIND {
            bail!(
                "{}: kind `{}`, expected `{SLICE_KIND}`",
                f.display(),
                s.kind
            );
        }
        slices.push((f.clone(), s));
    }
    let (first_path, first) = &slices[0];
    for (p, s) in &slices[1..] {
        if s.inputs != first.inputs || s.shards != first.shards || s.rows != first.rows {
            bail!(
                "{} and {} are slices of different studies (samples, seed, design, posture set, ranges, postures or --set differ)",
                first_path.display(),
                p.display()
            );
        }
        if s.defaults != first.defaults {
            bail!(
                "{} and {}: the runs at the defaults differ (different builds?)",
                first_path.display(),
                p.display()
            );
        }
    }
    let m = first.shards;
    let mut seen = vec![None::<&Path>; m];
    for (p, s) in &slices {
        if s.shard == 0 || s.shard > m {
            bail!("{}: shard {} of {m}", p.display(), s.shard);
        }
        if let Some(q) = seen[s.shard - 1] {
            bail!(
                "{} and {} are both shard {}/{m}",
                q.display(),
                p.display(),
                s.shard
            );
        }
        let want = slice_rows(s.rows, s.shard, m);
        let got: Vec<usize> = s.results.iter().map(|r| r.sample).collect();
        if got != want.clone().collect::<Vec<_>>() {
            bail!(
                "{}: shard {}/{m} should hold rows {}..{}",
                p.display(),
                s.shard,
                want.start,
                want.end
            );
        }
        seen[s.shard - 1] = Some(p);
    }
    let missing: Vec<String> = seen
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| format!("{}/{m}", i + 1))
        .collect();
    if !missing.is_empty() {
        bail!("missing slices: {}", missing.join(", "));
    }
    let study = build_study(&first.inputs)?;
    let defaults = first.defaults.clone();
    let mut results: Vec<SampleResult> = Vec::new();
    for (_, s) in slices {
        results.extend(s.results);
    }
    let report = sens::summarize(
        study.samples,
        study.seed,
        study.design,
        &study.ranges,
        &defaults,
        &results,
    );
    write_out(args.out.as_deref(), &render(&report, args.format)?)?;
    Ok(ExitCode::SUCCESS)
}

fn write_out(out: Option<&Path>, bytes: &[u8]) -> anyhow::Result<()> {
    match out {
        Some(p) => std::fs::write(p, bytes).with_context(|| format!("writing {}", p.display())),
        None => {
            let stdout = std::io::stdout();
            let mut o = stdout.lock();
            o.write_all(bytes)?;
            o.flush()?;
            Ok(())
        }
    }
}

fn pct(x: Option<f64>) -> String {
    num(x.map(|v| 100.0 * v), 1)
}

fn scalar(s: &sens::Scalar) -> String {
    match s {
        sens::Scalar::Number(x) => format!("{x}"),
        sens::Scalar::Text(t) => t.clone(),
    }
}

/// Strongest drivers shown per output in the text formats.
const TOP_DRIVERS: usize = 5;

/// The report as tables.
pub fn tables(r: &Report) -> Vec<Table> {
    let mut out = Vec::new();
    let mut t = Table::new(
        "study",
        "Sensitivity study",
        &["samples (N)", "seed", "design", "factors", "failed runs"],
    );
    t.push_text(vec![
        r.samples.to_string(),
        r.seed.to_string(),
        r.design.name().to_owned(),
        r.parameters.len().to_string(),
        r.failed_runs.len().to_string(),
    ]);
    out.push(t);

    let mut t = Table::new(
        "summary_variables",
        "Summary variables: mean change over the stance postures (deg), default and 5–95 % band",
        &[
            "variable",
            "muscle",
            "default (deg)",
            "median (deg)",
            "p05 (deg)",
            "p95 (deg)",
            "direction as default (%)",
        ],
    );
    for b in &r.summary_variables {
        let share = r
            .directions
            .iter()
            .find(|d| d.variable == b.variable && d.muscle == b.muscle)
            .and_then(|d| d.share_agreeing);
        t.push_text(vec![
            b.variable.to_owned(),
            b.muscle.name().to_owned(),
            num(b.default, 2),
            num(b.median, 2),
            num(b.p05, 2),
            num(b.p95, 2),
            pct(share),
        ]);
    }
    out.push(t);

    let mut t = Table::new(
        "claims",
        "The paper's claims: share of samples in which each holds",
        &["claim", "holding (%)"],
    );
    for c in &r.claims {
        t.push_text(vec![c.claim.to_string(), pct(c.share_holding)]);
    }
    out.push(t);

    let mut t = Table::new(
        "directions",
        "Summary variables: share of samples whose direction (stance mean; |change| < 0.05 deg is none) agrees with the default's",
        &["variable", "muscle", "agreeing (%)"],
    );
    for d in &r.directions {
        t.push_text(vec![
            d.variable.to_owned(),
            d.muscle.name().to_owned(),
            pct(d.share_agreeing),
        ]);
    }
    out.push(t);

    let (title, kinds): (String, Vec<IndexKind>) = match r.design {
        Design::Lhs => (
            format!("Drivers of each headline output: partial rank correlation (95 % CI), the {TOP_DRIVERS} strongest"),
            vec![IndexKind::Prcc],
        ),
        Design::Sobol => (
            format!("Drivers of each headline output: Sobol total-order and first-order indices (95 % bootstrap CI), the {TOP_DRIVERS} largest total-order"),
            vec![IndexKind::TotalOrder, IndexKind::FirstOrder],
        ),
    };
    let mut t = Table::new(
        "indices",
        &title,
        &["output", "parameter", "index", "value", "ci low", "ci high"],
    );
    for (output, _, _) in sens::headline_outputs() {
        let mut rows: Vec<&sens::IndexRow> = r
            .indices
            .iter()
            .filter(|i| i.output == output && i.kind == kinds[0])
            .collect();
        rows.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
        for row in rows.into_iter().take(TOP_DRIVERS) {
            for kind in &kinds {
                if let Some(i) = r
                    .indices
                    .iter()
                    .find(|i| i.output == output && i.parameter == row.parameter && i.kind == *kind)
                {
                    t.push_text(vec![
                        output.clone(),
                        i.parameter.clone(),
                        serde_json::to_value(i.kind)
                            .ok()
                            .and_then(|v| v.as_str().map(str::to_owned))
                            .unwrap_or_default(),
                        num(Some(i.value), 3),
                        num(Some(i.ci_low), 3),
                        num(Some(i.ci_high), 3),
                    ]);
                }
            }
        }
    }
    out.push(t);

    let mut t = Table::new(
        "cells",
        "Every cell: change at recoil (deg), default and 5–95 % band",
        &[
            "posture_set",
            "posture",
            "muscle",
            "angle",
            "default (deg)",
            "median (deg)",
            "p05 (deg)",
            "p95 (deg)",
        ],
    );
    for c in &r.cells {
        t.push_text(vec![
            c.posture_set.clone(),
            c.posture.clone(),
            c.muscle.name().to_owned(),
            c.angle.to_owned(),
            num(c.default, 2),
            num(c.median, 2),
            num(c.p05, 2),
            num(c.p95, 2),
        ]);
    }
    out.push(t);

    let mut t = Table::new(
        "parameters",
        "Factors",
        &["name", "distribution", "low", "high", "default", "reason"],
    );
    for p in &r.parameters {
        t.push_text(vec![
            p.name.clone(),
            p.distribution.to_owned(),
            scalar(&p.low),
            scalar(&p.high),
            scalar(&p.default),
            p.reason.clone(),
        ]);
    }
    out.push(t);

    let mut t = Table::new(
        "failed_runs",
        "Runs left out of the statistics (JSON lists each one's parameters)",
        &["sample", "posture", "muscle", "reason"],
    );
    for f in &r.failed_runs {
        t.push_text(vec![
            f.sample.to_string(),
            f.posture.clone(),
            f.muscle.name().to_owned(),
            f.reason.clone(),
        ]);
    }
    out.push(t);
    out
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

/// Read a report written by `gaitkit sensitivity --format json` (for `summary` and
/// `report --sensitivity`).
pub fn read_report(path: &Path) -> anyhow::Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not JSON (write it with `gaitkit sensitivity --format json`)",
            path.display()
        )
    })?;
    for key in [
        "samples",
        "cells",
        "claims",
        "directions",
        "indices",
        "summary_variables",
    ] {
        if v.get(key).is_none() {
            bail!(
                "{}: no `{key}`: not a `gaitkit sensitivity --format json` report",
                path.display()
            );
        }
    }
    Ok(v)
}

/// A sensitivity report read beside a summary: for every model value of the
/// summary (each variable's stance mean, standing and crouch change per muscle) its
/// 5–95 % band, and for every verdict the share of samples whose direction agrees.
#[derive(Debug, Clone, Serialize)]
pub struct Beside {
    pub file: String,
    pub samples: u64,
    pub design: String,
    /// Whether the file's defaults are this summary's model values (same parameters
    /// and posture set), to 1e-9 deg.
    pub defaults_match: bool,
    pub values: Vec<BesideValue>,
    pub verdicts: Vec<BesideVerdict>,
}

/// One model value of the summary with its band.
#[derive(Debug, Clone, Serialize)]
pub struct BesideValue {
    pub variable: String,
    pub muscle: String,
    /// `stance_mean`, `standing` or `crouch`.
    pub value: &'static str,
    /// The summary's value (deg).
    pub default: f64,
    pub median: Option<f64>,
    pub p05: Option<f64>,
    pub p95: Option<f64>,
    /// Share of samples whose stance mean has the default's direction (stance mean only).
    pub share_agreeing: Option<f64>,
}

/// One verdict with the share of samples that keep its model direction (both
/// muscles' stance mean, which the verdict reads).
#[derive(Debug, Clone, Serialize)]
pub struct BesideVerdict {
    pub variable: String,
    pub verdict: String,
    pub share_agreeing: Option<f64>,
}

/// A summary with its sensitivity beside it (JSON).
#[derive(Serialize)]
pub struct WithSensitivity<'a> {
    #[serde(flatten)]
    pub report: &'a gait_study::summary::SummaryReport,
    pub sensitivity: &'a Beside,
}

impl Beside {
    pub fn read(path: &Path, summary: &gait_study::summary::SummaryReport) -> anyhow::Result<Self> {
        let v = read_report(path)?;
        let f = |x: &serde_json::Value| x.as_f64();
        let mut values = Vec::new();
        let mut matches = true;
        let cell = |posture: &str, muscle: &str, angle: &str| {
            v["cells"].as_array().and_then(|cs| {
                cs.iter().find(|c| {
                    c["posture_set"] == summary.posture_set.as_str()
                        && c["posture"] == posture
                        && c["muscle"] == muscle
                        && c["angle"] == angle
                })
            })
        };
        let share = |variable: &str, muscle: &str| {
            v["directions"].as_array().and_then(|ds| {
                ds.iter()
                    .find(|d| d["variable"] == variable && d["muscle"] == muscle)
                    .and_then(|d| f(&d["share_agreeing"]))
            })
        };
        for row in &summary.rows {
            for m in &row.model {
                let muscle = m.muscle.name();
                let band = v["summary_variables"].as_array().and_then(|bs| {
                    bs.iter()
                        .find(|b| b["variable"] == row.variable && b["muscle"] == muscle)
                });
                let Some(band) = band else {
                    bail!(
                        "{}: no summary variable {}/{muscle}",
                        path.display(),
                        row.variable
                    );
                };
                if f(&band["default"]).is_none_or(|d| (d - m.stance_mean_deg).abs() > 1e-9) {
                    matches = false;
                }
                values.push(BesideValue {
                    variable: row.variable.to_owned(),
                    muscle: muscle.to_owned(),
                    value: "stance_mean",
                    default: m.stance_mean_deg,
                    median: f(&band["median"]),
                    p05: f(&band["p05"]),
                    p95: f(&band["p95"]),
                    share_agreeing: share(row.variable, muscle),
                });
                for (posture, default) in [("standing", m.standing_deg), ("crouch", m.crouch_deg)] {
                    let c = cell(posture, muscle, row.variable);
                    let Some(c) = c else {
                        bail!(
                            "{}: no cell {}/{posture}/{muscle}/{} (was it run on posture set {}?)",
                            path.display(),
                            summary.posture_set,
                            row.variable,
                            summary.posture_set
                        );
                    };
                    if f(&c["default"]).is_none_or(|d| (d - default).abs() > 1e-9) {
                        matches = false;
                    }
                    values.push(BesideValue {
                        variable: row.variable.to_owned(),
                        muscle: muscle.to_owned(),
                        value: posture_value(posture),
                        default,
                        median: f(&c["median"]),
                        p05: f(&c["p05"]),
                        p95: f(&c["p95"]),
                        share_agreeing: None,
                    });
                }
            }
        }
        let verdicts = summary
            .rows
            .iter()
            .map(|row| BesideVerdict {
                variable: row.variable.to_owned(),
                verdict: row.verdict.clone(),
                share_agreeing: share(row.variable, "both"),
            })
            .collect();
        Ok(Self {
            file: path.display().to_string(),
            samples: v["samples"].as_u64().unwrap_or(0),
            design: v["design"].as_str().unwrap_or("").to_owned(),
            defaults_match: matches,
            values,
            verdicts,
        })
    }

    /// The two tables the summary and the report add.
    pub fn tables(&self) -> Vec<Table> {
        let note = if self.defaults_match {
            String::new()
        } else {
            " — NOTE: the file's defaults are not this summary's model values (other parameters or postures)".to_owned()
        };
        let mut t = Table::new(
            "model_bands",
            &format!(
                "Model values beside the sensitivity study ({}: {} samples, {}): 5–95 % band over the samples{note}",
                self.file, self.samples, self.design
            ),
            &["variable", "muscle", "value", "model (deg)", "median (deg)", "p05 (deg)", "p95 (deg)", "direction as model (%)"],
        );
        for b in &self.values {
            t.push_text(vec![
                b.variable.clone(),
                b.muscle.clone(),
                b.value.to_owned(),
                num(Some(b.default), 2),
                num(b.median, 2),
                num(b.p05, 2),
                num(b.p95, 2),
                pct(b.share_agreeing),
            ]);
        }
        let mut v = Table::new(
            "verdict_shares",
            "Verdicts beside the sensitivity study: share of samples whose model direction (both muscles, stance mean) is the one the verdict reads",
            &["variable", "verdict", "direction holds (%)"],
        );
        for r in &self.verdicts {
            v.push_text(vec![
                r.variable.clone(),
                r.verdict.clone(),
                pct(r.share_agreeing),
            ]);
        }
        vec![t, v]
    }
}

fn posture_value(p: &str) -> &'static str {
    if p == "standing" {
        "standing"
    } else {
        "crouch"
    }
}

/// The claims' shares of a sensitivity report (JSON) as a table.
pub fn claims_table_json(v: &serde_json::Value) -> Table {
    let mut t = Table::new(
        "sensitivity_claims",
        "The paper's claims under the sensitivity study: share of samples in which each holds",
        &["claim", "holding (%)"],
    );
    for c in v["claims"].as_array().into_iter().flatten() {
        t.push_text(vec![
            c["claim"].to_string(),
            pct(c["share_holding"].as_f64()),
        ]);
    }
    t
}

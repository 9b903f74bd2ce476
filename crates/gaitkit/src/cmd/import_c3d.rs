//! `gaitkit import-c3d`: Plug-in Gait C3D files → the kinematics table (and, with EMG
//! channels named, a legs-table fragment with `mg_terminal_swing`).
//!
//! Prints, per file, the cycles found per side and those skipped with the reason, and
//! the files that could not be read. Exit codes: 0 when at least one gait cycle was
//! imported (unreadable files are listed, not fatal, unless `--strict`); 1 when no file
//! could be imported, when the files read give no cycle at all (every skip reason is
//! listed and no table is written), with `--strict` on the first unreadable file, or on
//! a bad option.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use gait_c3d::import::is_iso_date;
use gait_c3d::kinematics::TrialKey;
use gait_c3d::{
    import_file, legs_emg, write_emg_fragment, write_table, FileImport, ImportOptions, Side,
};

use crate::render::{num, print_json, print_tables, Format, Table};

#[derive(Args, Debug)]
pub struct ImportC3dArgs {
    /// C3D files, or directories searched (recursively) for `*.c3d`.
    #[arg(required_unless_present = "manifest", value_name = "FILES_OR_DIRS")]
    pub inputs: Vec<PathBuf>,
    /// A whole lab export in one call: a CSV with a `file` column (a C3D file or a
    /// folder searched for `*.c3d`, relative to the manifest's folder) and optional
    /// `patient_id`, `visit_date` and `condition` columns; a non-empty cell overrides
    /// the flags for that row's files (docs/c3d.md).
    #[arg(long, value_name = "FILE.csv")]
    pub manifest: Option<PathBuf>,
    /// The kinematics table to write (CSV, long format, one row per sample).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Patient id for every file [default: SUBJECTS:NAMES, else the file name].
    #[arg(long, value_name = "ID")]
    pub patient: Option<String>,
    /// Visit date for every file, YYYY-MM-DD [default: the file's capture date
    /// (TRIAL:DATE); Vicon Nexus writes none, so such files need this].
    #[arg(long, value_name = "YYYY-MM-DD")]
    pub visit_date: Option<String>,
    /// The condition of every file (e.g. barefoot, afo), written as a `condition`
    /// column of the kinematics, EMG and spatiotemporal tables.
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
    /// Gastrocnemius EMG channel per side, e.g. `R=R_GL,L=L_GL` (ANALOG:LABELS names).
    #[arg(long, value_name = "SIDE=CHANNEL,...", requires = "emg_out")]
    pub emg_gastrocnemius: Option<String>,
    /// Where to write the EMG legs-table fragment (patient_id, side, visit_date,
    /// mg_terminal_swing and the figures behind it).
    #[arg(long, value_name = "FILE.csv", requires = "emg_gastrocnemius")]
    pub emg_out: Option<PathBuf>,
    /// The subject whose outputs to import when a file holds several (the `Name:` label
    /// prefix; also the patient id when SUBJECTS:NAMES lists it).
    #[arg(long, value_name = "NAME")]
    pub subject: Option<String>,
    /// The model whose outputs to import when a file holds several (the label suffix
    /// after the output name, e.g. `V` for `LHipAnglesV`; "" for unsuffixed outputs).
    #[arg(long, value_name = "SUFFIX")]
    pub model: Option<String>,
    /// Where to write the spatiotemporal parameters of every cycle (cadence, walking
    /// speed, stride and step length and time, step width, single and double support,
    /// foot off %; docs/c3d.md).
    #[arg(long, value_name = "FILE.csv")]
    pub spatiotemporal_out: Option<PathBuf>,
    /// Stop at the first file that cannot be read instead of listing it and going on.
    #[arg(long)]
    pub strict: bool,
    /// Output format of the report.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per report section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
}

/// `R=R_GL,L=L_GL` → [(Right, "R_GL"), (Left, "L_GL")].
fn parse_channels(spec: &str) -> anyhow::Result<Vec<(Side, String)>> {
    let mut out: Vec<(Side, String)> = Vec::new();
    for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((side, channel)) = part.split_once('=') else {
            bail!("--emg-gastrocnemius: {part:?} is not SIDE=CHANNEL (e.g. R=R_GL)");
        };
        let side = match side.trim().to_ascii_uppercase().as_str() {
            "L" | "LEFT" => Side::Left,
            "R" | "RIGHT" => Side::Right,
            other => bail!("--emg-gastrocnemius: side {other:?} in {part:?} is not L or R"),
        };
        if channel.trim().is_empty() {
            bail!("--emg-gastrocnemius: no channel name in {part:?}");
        }
        if out.iter().any(|(s, _)| *s == side) {
            bail!("--emg-gastrocnemius: side {} given twice", side.letter());
        }
        out.push((side, channel.trim().to_owned()));
    }
    if out.is_empty() {
        bail!("--emg-gastrocnemius: no SIDE=CHANNEL given");
    }
    Ok(out)
}

fn collect_c3d(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading directory {}", dir.display()))?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .with_context(|| format!("reading directory {}", dir.display()))?;
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect_c3d(&p, out)?;
        } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")) {
            out.push(p);
        }
    }
    Ok(())
}

/// The report printed after an import.
#[derive(serde::Serialize)]
struct Report<'a> {
    kinematics: &'a Path,
    emg: Option<&'a Path>,
    files: Vec<FileSummary<'a>>,
    rejected: Vec<Rejected>,
}

#[derive(serde::Serialize)]
struct FileSummary<'a> {
    file: &'a Path,
    patient_id: &'a str,
    visit_date: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    condition: Option<&'a str>,
    point_rate_hz: f64,
    sides: Vec<SideSummary<'a>>,
}

#[derive(serde::Serialize)]
struct SideSummary<'a> {
    side: &'static str,
    cycles: Vec<CycleSummary>,
    skipped: Vec<SkipSummary>,
    labels: &'a [String],
}

#[derive(serde::Serialize)]
struct CycleSummary {
    trial: String,
    start_frame: i64,
    end_frame: i64,
    foot_off_pct: f64,
    kinetics: bool,
}

#[derive(serde::Serialize)]
struct SkipSummary {
    start_frame: i64,
    end_frame: i64,
    reason: String,
}

#[derive(serde::Serialize)]
struct Rejected {
    file: PathBuf,
    error: String,
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        s.push_str(": ");
        s.push_str(&x.to_string());
        src = x.source();
    }
    s
}

pub fn run(args: &ImportC3dArgs) -> anyhow::Result<ExitCode> {
    if let Some(d) = &args.visit_date {
        if !is_iso_date(d) {
            bail!("--visit-date {d:?}: expected a date YYYY-MM-DD");
        }
    }
    if let Some(p) = &args.patient {
        if p.trim().is_empty() {
            bail!("--patient: empty id");
        }
    }
    let emg_channels = match &args.emg_gastrocnemius {
        Some(spec) => parse_channels(spec)?,
        None => Vec::new(),
    };
    if let Some(c) = &args.condition {
        check_condition(c).context("--condition")?;
    }
    let options = ImportOptions {
        patient_id: args.patient.clone(),
        visit_date: args.visit_date.clone(),
        condition: args.condition.clone(),
        emg_channels,
        labels: gait_c3d::labels::LabelChoice {
            subject: args.subject.clone(),
            model: args.model.clone(),
        },
        ..Default::default()
    };
    // (path, options): the files given, then the manifest's rows.
    let mut jobs: Vec<(PathBuf, ImportOptions)> = Vec::new();
    for input in &args.inputs {
        let mut paths = Vec::new();
        if input.is_dir() {
            collect_c3d(input, &mut paths)?;
        } else {
            paths.push(input.clone());
        }
        jobs.extend(paths.into_iter().map(|p| (p, options.clone())));
    }
    if let Some(m) = &args.manifest {
        jobs.extend(manifest_jobs(m, &options)?);
    }
    if jobs.is_empty() {
        bail!("no .c3d files in {:?}", args.inputs);
    }
    let mut given: HashMap<PathBuf, &Path> = HashMap::new();
    for (p, _) in &jobs {
        if let Some(q) = given.insert(identity(p), p) {
            bail!(
                "{} is given twice ({} and {}): each file is imported once",
                p.display(),
                q.display(),
                p.display()
            );
        }
    }
    let mut files: Vec<FileImport> = Vec::new();
    let mut rejected = Vec::new();
    for (p, o) in &jobs {
        match import_file(p, o) {
            Ok(f) => files.push(f),
            Err(e) if args.strict => return Err(e).context("importing C3D files (--strict)"),
            Err(e) => rejected.push(Rejected {
                file: p.clone(),
                error: error_chain(&e),
            }),
        }
    }
    if files.is_empty() {
        let why: Vec<String> = rejected.iter().map(|r| r.error.clone()).collect();
        bail!("no C3D file could be imported:\n  {}", why.join("\n  "));
    }
    // Conditions: every file has one, or none does (one table cannot hold both).
    if let (Some(with), Some(without)) = (
        files.iter().find(|f| f.condition.is_some()),
        files.iter().find(|f| f.condition.is_none()),
    ) {
        bail!(
            "{} has the condition `{}` but {} has none: give every file a condition (--condition, or the manifest's condition column)",
            with.path.display(),
            with.condition.as_deref().unwrap_or_default(),
            without.path.display()
        );
    }
    // Trials must be unique per leg: two files with the same name (in two folders) for
    // one leg would give the same trial ids.
    let rows: Vec<_> = files
        .iter()
        .flat_map(|f| f.trials().into_iter().map(move |t| (f, t)))
        .collect();
    if rows.is_empty() {
        // Nothing to write: a header-only table would pass for an import (issue 14).
        bail!(
            "no gait cycle could be imported from {} file(s); nothing written to {}:\n  {}",
            jobs.len(),
            args.out.display(),
            no_cycle_reasons(&files, &rejected).join("\n  ")
        );
    }
    let mut trial_files: HashMap<&TrialKey, &Path> = HashMap::new();
    for (f, (k, _)) in &rows {
        if let Some(g) = trial_files.insert(k, &f.path) {
            bail!(
                "trial {} of patient {} side {} visit {}{} comes from two files, {} and {} (same file name): rename one, or give them other patients, visits or conditions",
                k.trial,
                k.patient_id,
                k.side.letter(),
                k.visit_date,
                k.condition
                    .as_deref()
                    .map(|c| format!(" condition {c}"))
                    .unwrap_or_default(),
                g.display(),
                f.path.display()
            );
        }
    }
    let rows: Vec<_> = rows.into_iter().map(|(_, t)| t).collect();
    let out = std::fs::File::create(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    write_table(std::io::BufWriter::new(out), &rows, &args.out)
        .with_context(|| format!("writing {}", args.out.display()))?;
    if let Some(path) = &args.emg_out {
        let legs = legs_emg(&files);
        let f =
            std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
        write_emg_fragment(std::io::BufWriter::new(f), &legs, path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.spatiotemporal_out {
        let f =
            std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
        gait_c3d::spatiotemporal::write_spatiotemporal(std::io::BufWriter::new(f), &files, path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let report = build_report(args, &files, rejected);
    match args.format {
        Format::Json => print_json(&report)?,
        f => {
            let mut tables = report_tables(&report);
            if args.emg_out.is_some() {
                tables.push(emg_table(&files));
            }
            print_tables(&tables, f, args.csv_dir.as_deref())?
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// A condition name: not empty, no comma (it is a CSV cell and a list item).
fn check_condition(c: &str) -> anyhow::Result<()> {
    if c.trim().is_empty() || c.trim() != c || c.contains(',') {
        bail!("{c:?} is not a condition name (no spaces around it, no comma, not empty)");
    }
    Ok(())
}

/// What makes two paths the same file: the canonical path (symlinks, `..`), else the
/// path as given when it cannot be resolved.
fn identity(p: &Path) -> PathBuf {
    p.canonicalize().unwrap_or_else(|_| p.to_owned())
}

/// The manifest's rows as import jobs: each row's file (or every `*.c3d` of its
/// folder) with the row's patient, visit and condition over the flags.
fn manifest_jobs(
    manifest: &Path,
    base: &ImportOptions,
) -> anyhow::Result<Vec<(PathBuf, ImportOptions)>> {
    let name = manifest.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(manifest)
        .with_context(|| format!("reading the manifest {name}"))?;
    let header = reader
        .headers()
        .with_context(|| format!("{name}: reading the header"))?
        .clone();
    let col = |n: &str| header.iter().position(|h| h == n);
    let Some(file_col) = col("file") else {
        bail!(
            "{name}: no `file` column (the header is {:?}; expected file, and optionally patient_id, visit_date, condition)",
            header.iter().collect::<Vec<_>>()
        );
    };
    let known = ["file", "patient_id", "visit_date", "condition"];
    if let Some(bad) = header.iter().find(|h| !known.contains(h)) {
        bail!("{name}: unknown column `{bad}` (expected file, patient_id, visit_date, condition)");
    }
    let (pid, date, cond) = (col("patient_id"), col("visit_date"), col("condition"));
    let dir = manifest.parent().unwrap_or(Path::new(""));
    let mut jobs = Vec::new();
    let mut seen: HashMap<PathBuf, usize> = HashMap::new();
    for (i, rec) in reader.records().enumerate() {
        let row = i + 2; // the header is row 1, as a spreadsheet counts
        let rec = rec.with_context(|| format!("{name}: row {row}"))?;
        let cell = |c: Option<usize>| {
            c.and_then(|c| rec.get(c))
                .filter(|v| !v.is_empty())
                .map(str::to_owned)
        };
        let Some(file) = cell(Some(file_col)) else {
            bail!("{name}: row {row}, column file: empty (give a C3D file or a folder)");
        };
        let path = dir.join(&file);
        if let Some(first) = seen.insert(identity(&path), row) {
            bail!("{name}: row {row}, column file: {file:?} is listed already in row {first}");
        }
        let mut o = base.clone();
        if let Some(p) = cell(pid) {
            o.patient_id = Some(p);
        }
        if let Some(d) = cell(date) {
            if !is_iso_date(&d) {
                bail!("{name}: row {row}, column visit_date: {d:?} is not a date YYYY-MM-DD");
            }
            o.visit_date = Some(d);
        }
        if let Some(c) = cell(cond) {
            check_condition(&c).with_context(|| format!("{name}: row {row}, column condition"))?;
            o.condition = Some(c);
        }
        let mut paths = Vec::new();
        if path.is_dir() {
            collect_c3d(&path, &mut paths)?;
            if paths.is_empty() {
                bail!("{name}: row {row}, column file: the folder {file:?} holds no .c3d file");
            }
        } else if path.is_file() {
            paths.push(path);
        } else {
            bail!(
                "{name}: row {row}, column file: {file:?} is neither a file nor a folder (looked for {})",
                path.display()
            );
        }
        jobs.extend(paths.into_iter().map(|p| (p, o.clone())));
    }
    if jobs.is_empty() {
        bail!("{name}: no rows");
    }
    Ok(jobs)
}

/// Why each file gave no cycle: per side, every skipped foot-strike pair with its reason,
/// or that the side has fewer than two foot strikes; then the files not read.
fn no_cycle_reasons(files: &[FileImport], rejected: &[Rejected]) -> Vec<String> {
    let mut out = Vec::new();
    for f in files {
        for s in &f.sides {
            let side = s.side.letter();
            if s.skipped.is_empty() {
                // Every pair of consecutive foot strikes is a cycle or a skip.
                out.push(format!(
                    "{}: side {side}: fewer than two foot strikes of this side in EVENT",
                    f.path.display()
                ));
            }
            for k in &s.skipped {
                out.push(format!(
                    "{}: side {side}: cycle from frame {} to {} skipped: {}",
                    f.path.display(),
                    k.start_frame,
                    k.end_frame,
                    k.reason
                ));
            }
        }
    }
    for r in rejected {
        out.push(format!("{}: not read: {}", r.file.display(), r.error));
    }
    out
}

fn build_report<'a>(
    args: &'a ImportC3dArgs,
    files: &'a [FileImport],
    rejected: Vec<Rejected>,
) -> Report<'a> {
    let files = files
        .iter()
        .map(|f| {
            let trials = f.trials();
            FileSummary {
                file: &f.path,
                patient_id: &f.patient_id,
                visit_date: &f.visit_date,
                condition: f.condition.as_deref(),
                point_rate_hz: f.point_rate_hz,
                sides: f
                    .sides
                    .iter()
                    .map(|s| SideSummary {
                        side: s.side.letter(),
                        cycles: s
                            .cycles
                            .iter()
                            .map(|c| CycleSummary {
                                trial: trials
                                    .iter()
                                    .find(|(_, t)| std::ptr::eq(*t, c))
                                    .map(|(k, _)| k.trial.clone())
                                    .unwrap_or_default(),
                                start_frame: c.cycle.start_frame,
                                end_frame: c.cycle.end_frame,
                                foot_off_pct: c.foot_off_pct,
                                kinetics: c.ankle_moment.is_some() && c.ankle_power.is_some(),
                            })
                            .collect(),
                        skipped: s
                            .skipped
                            .iter()
                            .map(|k| SkipSummary {
                                start_frame: k.start_frame,
                                end_frame: k.end_frame,
                                reason: k.reason.to_string(),
                            })
                            .collect(),
                        labels: &s.labels,
                    })
                    .collect(),
            }
        })
        .collect();
    Report {
        kinematics: &args.out,
        emg: args.emg_out.as_deref(),
        files,
        rejected,
    }
}

fn report_tables(r: &Report) -> Vec<Table> {
    // A condition column only when the import gave conditions.
    let with_condition = r.files.iter().any(|f| f.condition.is_some());
    let mut header = vec!["file", "patient_id", "visit_date"];
    if with_condition {
        header.push("condition");
    }
    header.extend(["rate (Hz)", "side", "cycles", "skipped", "skipped: reasons"]);
    let mut per_side = Table::new(
        "import_sides",
        &format!(
            "Cycles per file and side (written to {})",
            r.kinematics.display()
        ),
        &header,
    );
    let mut cycles = Table::new(
        "import_cycles",
        "Cycles (frames counted from the capture's frame 1)",
        &[
            "file",
            "side",
            "trial",
            "start frame",
            "end frame",
            "foot_off_pct (% of cycle)",
            "kinetics",
        ],
    );
    for f in &r.files {
        let name = f
            .file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        for s in &f.sides {
            let reasons: Vec<String> = s
                .skipped
                .iter()
                .map(|k| format!("{}–{}: {}", k.start_frame, k.end_frame, k.reason))
                .collect();
            let mut row = vec![
                name.clone(),
                f.patient_id.to_owned(),
                f.visit_date.to_owned(),
            ];
            if with_condition {
                row.push(f.condition.unwrap_or_default().to_owned());
            }
            row.extend([
                num(Some(f.point_rate_hz), 0),
                s.side.to_owned(),
                s.cycles.len().to_string(),
                s.skipped.len().to_string(),
                reasons.join("; "),
            ]);
            per_side.push_text(row);
            for c in &s.cycles {
                cycles.push_text(vec![
                    name.clone(),
                    s.side.to_owned(),
                    c.trial.clone(),
                    c.start_frame.to_string(),
                    c.end_frame.to_string(),
                    num(Some(c.foot_off_pct), 2),
                    if c.kinetics { "yes" } else { "empty (gap)" }.to_owned(),
                ]);
            }
        }
    }
    let mut tables = vec![per_side, cycles];
    if !r.rejected.is_empty() {
        let mut rej = Table::new("import_rejected", "Files not imported", &["file", "error"]);
        for x in &r.rejected {
            rej.push_text(vec![x.file.display().to_string(), x.error.clone()]);
        }
        tables.push(rej);
    }
    tables
}

fn emg_table(files: &[FileImport]) -> Table {
    let mut t = Table::new(
        "import_emg",
        "EMG terminal swing (87–100 % of the cycle) per cycle: envelope mean vs quietest-window mean + 3 SD",
        &["file", "side", "channel", "cycle", "ts mean", "threshold", "unit", "terminal swing"],
    );
    for f in files {
        let name = f
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        for e in &f.emg {
            if let Some(p) = &e.problem {
                t.push_text(vec![
                    name.clone(),
                    e.side.letter().into(),
                    e.channel.clone(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    format!("not available: {p}"),
                ]);
            }
            for (i, c) in e.cycles.iter().enumerate() {
                t.push_text(vec![
                    name.clone(),
                    e.side.letter().into(),
                    e.channel.clone(),
                    (i + 1).to_string(),
                    format!("{:.4e}", c.terminal_swing_mean),
                    format!("{:.4e}", c.threshold),
                    e.unit.clone(),
                    format!("{:?}", c.activity).to_lowercase(),
                ]);
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_spec() {
        let c = parse_channels("R=R_GL, l=L_GL").unwrap();
        assert_eq!(
            c,
            vec![
                (Side::Right, "R_GL".to_owned()),
                (Side::Left, "L_GL".to_owned())
            ]
        );
        assert!(parse_channels("X=R_GL").is_err());
        assert!(parse_channels("R_GL").is_err());
        assert!(parse_channels("R=A,R=B").is_err());
    }
}

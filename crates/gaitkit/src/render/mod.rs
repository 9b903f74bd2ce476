//! Output formats shared by every subcommand: one exporter per format.
//!
//! A report is built as named [`Table`]s (header with units, rows of text cells) for
//! the text and CSV outputs, and as a `Serialize` value for JSON.

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use clap::ValueEnum;

pub mod parquet;
mod text;
pub mod xlsx;

/// How a report is printed.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// Aligned text tables (the default).
    #[default]
    Table,
    /// One JSON object (the output contract).
    Json,
    /// CSV: one table per section (to stdout, sections separated by a blank line and
    /// a `# section` line, or one file per section with `--csv-dir`).
    Csv,
    /// Markdown tables.
    Markdown,
    /// An Excel workbook (needs `--out FILE.xlsx`): a first sheet naming the study and
    /// the data, then one sheet per table, numbers at full precision.
    Xlsx,
}

pub use gait_study::{Cell, Table};

/// How wide text tables may be: [`Width::Fit`] fits them to the terminal (its width
/// on a terminal, else `COLUMNS`, else 120 columns); [`Width::Full`] (`--wide`) never
/// wraps or splits them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Width {
    Fit,
    Full,
}

static WIDTH: std::sync::OnceLock<Width> = std::sync::OnceLock::new();

/// The narrowest width text tables are fitted to: a `COLUMNS` below it counts as it.
const MIN_COLUMNS: usize = 40;

/// The width text tables are fitted to off a terminal without `COLUMNS`.
const DEFAULT_COLUMNS: usize = 120;

/// Sets the width policy once, from the global `--wide` flag.
pub fn set_width(width: Width) {
    let _ = WIDTH.set(width);
}

/// The columns text tables are fitted to, or `None` for full width.
fn columns() -> Option<usize> {
    use std::io::IsTerminal;
    if WIDTH.get() == Some(&Width::Full) {
        return None;
    }
    if std::io::stdout().is_terminal() {
        if let Some((terminal_size::Width(w), _)) = terminal_size::terminal_size() {
            return Some(usize::from(w).max(MIN_COLUMNS));
        }
    }
    Some(
        std::env::var("COLUMNS")
            .ok()
            .and_then(|c| c.trim().parse::<usize>().ok())
            .map_or(DEFAULT_COLUMNS, |c| c.max(MIN_COLUMNS)),
    )
}

/// Aligned text (numbers right-aligned), fitted to the width in force: wrapped at
/// spaces, split into column groups that repeat the key columns (`text`).
pub fn to_text(t: &Table) -> String {
    text::to_text(t, columns())
}

/// A Markdown table (never wrapped: Markdown rows are one line each).
pub fn to_markdown(t: &Table) -> String {
    text::to_markdown(t)
}

/// CSV: full precision, empty cells for missing numbers.
pub fn write_csv<W: Write>(t: &Table, out: W) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(gait_core::spreadsheet::safe_cells(&t.header))?;
    for row in t.csv_rows() {
        w.write_record(gait_core::spreadsheet::safe_cells(&row))?;
    }
    w.flush()?;
    Ok(())
}

/// Where a command's tables go besides standard output, and what the workbook's
/// first sheet says.
#[derive(Debug, Default)]
pub struct Dest<'a> {
    /// With `--format csv`: one file per table in this directory.
    pub csv_dir: Option<&'a Path>,
    /// With `--format xlsx`: the workbook.
    pub workbook: Option<&'a Path>,
    /// The workbook's first sheet, beside the program's version and command line:
    /// the study, the input files.
    pub about: Vec<(String, String)>,
    /// The command's inputs: no table file may be one of them (`gait_core::output`).
    pub inputs: gait_core::output::Plan,
}

/// The workbook file of `--format xlsx` (given as `flag`), refused without one (a
/// binary workbook is no output for a terminal) and refused with another format.
pub fn workbook_path<'a>(
    format: Format,
    out: Option<&'a Path>,
    flag: &str,
) -> anyhow::Result<Option<&'a Path>> {
    match (format, out) {
        (Format::Xlsx, None) => anyhow::bail!(
            "--format xlsx writes a binary workbook, not text for the terminal: name the file with {flag} FILE.xlsx"
        ),
        (Format::Xlsx, Some(p)) => Ok(Some(p)),
        (_, Some(p)) => anyhow::bail!(
            "{flag} {} names the workbook of --format xlsx: add --format xlsx, or leave {flag} out",
            p.display()
        ),
        (_, None) => Ok(None),
    }
}

/// The first sheet's lines every workbook has: the program and its version, and the
/// command line (with the input files as given).
fn about_program(about: &[(String, String)]) -> Vec<(String, String)> {
    let command: Vec<String> = std::iter::once("gaitkit".to_owned())
        .chain(
            std::env::args_os()
                .skip(1)
                .map(|a| a.to_string_lossy().into_owned()),
        )
        .collect();
    let mut all = vec![
        (
            "program".to_owned(),
            format!("gaitkit {}", env!("CARGO_PKG_VERSION")),
        ),
        ("command".to_owned(), command.join(" ")),
    ];
    all.extend(about.iter().cloned());
    all
}

/// The workbook of `tables` as bytes, with `about` on its first sheet (after the
/// program and the command line).
pub fn workbook_bytes(tables: &[Table], about: &[(String, String)]) -> anyhow::Result<Vec<u8>> {
    xlsx::workbook(tables, &about_program(about))
}

/// Print `tables` in `format` (not JSON: the caller serialises its own report), to
/// stdout; for CSV with a directory, one file per table; for xlsx, the workbook.
pub fn print_tables(tables: &[Table], format: Format, dest: &Dest) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match format {
        Format::Table => {
            for t in tables {
                writeln!(out, "{}", to_text(t))?;
            }
        }
        Format::Markdown => {
            for t in tables {
                writeln!(out, "{}", to_markdown(t))?;
            }
        }
        Format::Csv => match dest.csv_dir {
            Some(dir) => {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating CSV directory {}", dir.display()))?;
                let mut plan = dest.inputs.clone();
                for t in tables {
                    plan = plan.output("--csv-dir", dir.join(format!("{}.csv", t.name)));
                }
                plan.check()?;
                for t in tables {
                    let path = dir.join(format!("{}.csv", t.name));
                    gait_core::output::write_with(&path, |f| {
                        write_csv(t, f).with_context(|| format!("writing {}", path.display()))
                    })?;
                }
            }
            None => {
                for (i, t) in tables.iter().enumerate() {
                    if i > 0 {
                        writeln!(out)?;
                    }
                    writeln!(out, "# {}", t.name)?;
                    write_csv(t, &mut out)?;
                }
            }
        },
        Format::Xlsx => {
            let path = dest
                .workbook
                .context("--format xlsx writes a binary workbook: name the file (FILE.xlsx)")?;
            dest.inputs.clone().output("--out", path).check()?;
            let bytes = workbook_bytes(tables, &dest.about)?;
            gait_core::output::write(path, bytes)?;
            eprintln!("wrote {} ({} tables)", path.display(), tables.len());
        }
        Format::Json => anyhow::bail!("internal: JSON is serialised by the caller"),
    }
    Ok(())
}

/// Print a serialisable report as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(report: &T) -> anyhow::Result<()> {
    // Buffered: the standard output's own buffer flushes at every line, a write call
    // per line of the pretty JSON (10 ms of a 4,000-leg analysis).
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    serde_json::to_writer_pretty(&mut out, report)?;
    writeln!(out)?;
    out.flush()?;
    Ok(())
}

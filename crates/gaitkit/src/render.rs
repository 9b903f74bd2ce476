//! Output formats shared by every subcommand: one exporter per format.
//!
//! A report is built as named [`Table`]s (header with units, rows of text cells) for
//! the text and CSV outputs, and as a `Serialize` value for JSON.

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use clap::ValueEnum;
use comfy_table::{presets, CellAlignment, ContentArrangement};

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
}

/// A titled table of text cells; the header names carry their units.
#[derive(Debug, Clone)]
pub struct Table {
    /// Section name, used as the CSV file stem (`<name>.csv`) and as the title.
    pub name: String,
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(name: &str, title: &str, header: &[&str]) -> Self {
        Self {
            name: name.to_owned(),
            title: title.to_owned(),
            header: header.iter().map(|h| (*h).to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(row.len(), self.header.len());
        self.rows.push(row);
    }

    /// Aligned text: numbers right-aligned, text left-aligned.
    pub fn to_text(&self) -> String {
        let mut t = comfy_table::Table::new();
        t.load_preset(presets::ASCII_BORDERS_ONLY_CONDENSED)
            .set_content_arrangement(ContentArrangement::Disabled)
            .set_header(self.header.clone());
        for row in &self.rows {
            t.add_row(row.clone());
        }
        for (i, col) in t.column_iter_mut().enumerate() {
            let numeric = self
                .rows
                .iter()
                .all(|r| r.get(i).is_some_and(|c| looks_numeric(c)));
            if numeric && !self.rows.is_empty() {
                col.set_cell_alignment(CellAlignment::Right);
            }
        }
        format!("{}\n{}\n", self.title, t)
    }

    pub fn to_markdown(&self) -> String {
        let mut t = comfy_table::Table::new();
        t.load_preset(presets::ASCII_MARKDOWN)
            .set_content_arrangement(ContentArrangement::Disabled)
            .set_header(self.header.clone());
        for row in &self.rows {
            t.add_row(row.clone());
        }
        format!("### {}\n\n{}\n", self.title, t)
    }

    pub fn write_csv<W: Write>(&self, out: W) -> anyhow::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(&self.header)?;
        for row in &self.rows {
            w.write_record(row)?;
        }
        w.flush()?;
        Ok(())
    }
}

fn looks_numeric(s: &str) -> bool {
    s.is_empty() || s == "—" || s.parse::<f64>().is_ok()
}

/// Print `tables` in `format` (not JSON: the caller serialises its own report), to
/// stdout, or for CSV with a directory, one file per table.
pub fn print_tables(
    tables: &[Table],
    format: Format,
    csv_dir: Option<&Path>,
) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match format {
        Format::Table => {
            for t in tables {
                writeln!(out, "{}", t.to_text())?;
            }
        }
        Format::Markdown => {
            for t in tables {
                writeln!(out, "{}", t.to_markdown())?;
            }
        }
        Format::Csv => match csv_dir {
            Some(dir) => {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating CSV directory {}", dir.display()))?;
                for t in tables {
                    let path = dir.join(format!("{}.csv", t.name));
                    let f = std::fs::File::create(&path)
                        .with_context(|| format!("creating {}", path.display()))?;
                    t.write_csv(f)
                        .with_context(|| format!("writing {}", path.display()))?;
                }
            }
            None => {
                for (i, t) in tables.iter().enumerate() {
                    if i > 0 {
                        writeln!(out)?;
                    }
                    writeln!(out, "# {}", t.name)?;
                    t.write_csv(&mut out)?;
                }
            }
        },
        Format::Json => anyhow::bail!("internal: JSON is serialised by the caller"),
    }
    Ok(())
}

/// Print a serialisable report as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(report: &T) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    serde_json::to_writer_pretty(&mut out, report)?;
    writeln!(out)?;
    Ok(())
}

/// A number for a table cell with `decimals` places; `—` for a missing value.
pub fn num(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "—".to_owned(),
    }
}

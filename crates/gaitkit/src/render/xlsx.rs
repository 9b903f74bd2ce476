//! The xlsx exporter: the same [`Table`]s the text, CSV and Markdown exporters read,
//! one worksheet per table, after a first sheet (`about`) naming the program, the
//! command, the study and the data (docs/formats.md, "Excel workbooks").
//!
//! Numbers are written as numbers at full precision (a missing one: an empty cell),
//! text as strings, never as formulas (a cell reading `=1+1` stays that text). The
//! header row carries the units, as in every table.

use anyhow::Context;
use rust_xlsxwriter::{DocProperties, ExcelDateTime, Format, Workbook, Worksheet, XlsxError};

use gait_study::table_model::Cell;
use gait_study::Table;

/// The first sheet's name.
pub const ABOUT_SHEET: &str = "about";

/// Excel's longest sheet name.
const MAX_SHEET_NAME: usize = 31;

/// A sheet name Excel accepts, unique among `taken` (compared without case):
/// `[]:*?/\` become `_`, at most 31 characters, `_2`, `_3`… on a clash.
fn sheet_name(name: &str, taken: &[String]) -> String {
    let clean: String = name
        .chars()
        .map(|c| if "[]:*?/\\".contains(c) { '_' } else { c })
        .collect();
    let clean = clean.trim_matches('\'');
    let clean = if clean.is_empty() { "table" } else { clean };
    let clash = |n: &str| taken.iter().any(|t| t.eq_ignore_ascii_case(n));
    let cut = |s: &str, n: usize| s.chars().take(n).collect::<String>();
    let mut candidate = cut(clean, MAX_SHEET_NAME);
    let mut k = 2;
    while clash(&candidate) {
        let suffix = format!("_{k}");
        candidate = format!("{}{suffix}", cut(clean, MAX_SHEET_NAME - suffix.len()));
        k += 1;
    }
    candidate
}

fn cell(sheet: &mut Worksheet, row: u32, col: u16, c: &Cell) -> Result<(), XlsxError> {
    match c {
        Cell::Text(s) => {
            sheet.write_string(row, col, s)?;
        }
        Cell::Count(n) => {
            // A count is exact in an f64 up to 2^53.
            sheet.write_number(row, col, *n as f64)?;
        }
        Cell::Number { value: Some(x), .. } | Cell::P(Some(x)) if x.is_finite() => {
            sheet.write_number(row, col, *x)?;
        }
        // Excel has no infinity or NaN: the value is kept as its text.
        Cell::Number { value: Some(x), .. } | Cell::P(Some(x)) => {
            sheet.write_string(row, col, x.to_string())?;
        }
        Cell::Number { value: None, .. } | Cell::P(None) => {}
    }
    Ok(())
}

/// Header (bold, frozen) and rows of one table.
fn table_sheet(sheet: &mut Worksheet, t: &Table, bold: &Format) -> Result<(), XlsxError> {
    for (j, h) in t.header.iter().enumerate() {
        sheet.write_string_with_format(0, col(j)?, h, bold)?;
    }
    for (i, r) in t.rows.iter().enumerate() {
        let row = u32::try_from(i + 1).map_err(|_| XlsxError::RowColumnLimitError)?;
        for (j, c) in r.iter().enumerate() {
            cell(sheet, row, col(j)?, c)?;
        }
    }
    sheet.set_freeze_panes(1, 0)?;
    sheet.autofit();
    Ok(())
}

fn col(j: usize) -> Result<u16, XlsxError> {
    u16::try_from(j).map_err(|_| XlsxError::RowColumnLimitError)
}

/// The workbook of `tables` as bytes: the `about` sheet (`about`'s name–value
/// pairs, then each sheet's name and title), then one sheet per table.
pub fn workbook(tables: &[Table], about: &[(String, String)]) -> anyhow::Result<Vec<u8>> {
    let build = || -> Result<Vec<u8>, XlsxError> {
        let mut book = Workbook::new();
        // A fixed creation time: the same inputs give the same bytes.
        let epoch = ExcelDateTime::from_ymd(1980, 1, 1)?;
        book.set_properties(&DocProperties::new().set_creation_datetime(&epoch));
        let bold = Format::new().set_bold();
        let mut names = vec![ABOUT_SHEET.to_owned()];
        for t in tables {
            let name = sheet_name(&t.name, &names);
            names.push(name);
        }
        let first = book.add_worksheet().set_name(ABOUT_SHEET)?;
        first.write_string_with_format(0, 0, "item", &bold)?;
        first.write_string_with_format(0, 1, "value", &bold)?;
        let mut row = 1;
        for (k, v) in about {
            first.write_string(row, 0, k)?;
            first.write_string(row, 1, v)?;
            row += 1;
        }
        row += 1;
        first.write_string_with_format(row, 0, "sheet", &bold)?;
        first.write_string_with_format(row, 1, "table", &bold)?;
        for (t, name) in tables.iter().zip(&names[1..]) {
            row += 1;
            first.write_string(row, 0, name)?;
            first.write_string(row, 1, &t.title)?;
        }
        first.autofit();
        for (t, name) in tables.iter().zip(&names[1..]) {
            let sheet = book.add_worksheet().set_name(name)?;
            table_sheet(sheet, t, &bold)?;
        }
        book.save_to_buffer()
    };
    build().context("building the xlsx workbook")
}

#[cfg(test)]
mod tests {
    use super::sheet_name;

    #[test]
    fn sheet_names_are_valid_and_unique() {
        let taken = vec!["about".to_owned(), "descriptives".to_owned()];
        assert_eq!(sheet_name("a/b:c", &taken), "a_b_c");
        assert_eq!(sheet_name("Descriptives", &taken), "Descriptives_2");
        let long = "x".repeat(40);
        assert_eq!(sheet_name(&long, &taken).chars().count(), 31);
        let taken = vec![long.chars().take(31).collect::<String>()];
        let second = sheet_name(&long, &taken);
        assert_eq!(second.chars().count(), 31);
        assert!(second.ends_with("_2"));
    }
}

//! Spreadsheet-safe CSV text cells (the OWASP guidance on CSV injection), written and
//! read in one place.
//!
//! A spreadsheet opening a CSV runs a cell that begins with `=`, `+`, `-` or `@` as a
//! formula (and a leading tab or carriage return can hide one). Every CSV writer of
//! gaitkit passes its text cells through [`protect`]: such a cell is written with a
//! leading `'`, which the spreadsheet shows as text. A `-` followed by a digit or a
//! `.` (a negative number) is left alone. gaitkit's readers pass every cell through
//! [`unprotect`], so the cell reads back as it was.
//!
//! ```
//! use gait_core::spreadsheet::{protect, unprotect};
//!
//! assert_eq!(protect("=HYPERLINK(\"x\")"), "'=HYPERLINK(\"x\")");
//! assert_eq!(protect("-5.2"), "-5.2");
//! assert_eq!(protect("-x"), "'-x");
//! assert_eq!(protect("S0001"), "S0001");
//! assert_eq!(unprotect(&protect("@SUM(A1)")), "@SUM(A1)");
//! assert_eq!(unprotect(&protect("'quoted")), "'quoted");
//! ```

use std::borrow::Cow;

/// Whether a spreadsheet would take `cell` for a formula: it begins with `=`, `+`,
/// `@`, a tab, a carriage return, or `-` followed by anything but a digit or `.`;
/// or it already begins with `'` followed by such a cell (so that [`unprotect`]
/// gives back exactly what was written).
pub fn needs_quote(cell: &str) -> bool {
    let mut chars = cell.chars();
    match chars.next() {
        Some('=' | '+' | '@' | '\t' | '\r') => true,
        Some('-') => !matches!(chars.next(), Some('0'..='9' | '.')),
        Some('\'') => needs_quote(&cell[1..]),
        _ => false,
    }
}

/// The cell as written to CSV: with a leading `'` when [`needs_quote`].
pub fn protect(cell: &str) -> Cow<'_, str> {
    if needs_quote(cell) {
        Cow::Owned(format!("'{cell}"))
    } else {
        Cow::Borrowed(cell)
    }
}

/// The cell as it was before [`protect`]: the leading `'` removed when what follows
/// needed it.
pub fn unprotect(cell: &str) -> &str {
    match cell.strip_prefix('\'') {
        Some(rest) if needs_quote(rest) => rest,
        _ => cell,
    }
}

/// A cell as [`protect`] writes it, ready for `csv::Writer::write_record`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SafeCell<'a>(Cow<'a, str>);

impl AsRef<[u8]> for SafeCell<'_> {
    fn as_ref(&self) -> &[u8] {
        self.0.as_bytes()
    }
}

/// Every cell of a record through [`protect`]: `w.write_record(safe_cells(&row))`.
pub fn safe_cells<'a, I, S>(cells: I) -> impl Iterator<Item = SafeCell<'a>>
where
    I: IntoIterator<Item = &'a S>,
    S: AsRef<str> + ?Sized + 'a,
{
    cells.into_iter().map(|c| SafeCell(protect(c.as_ref())))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hostile starts of the OWASP page, and what must stay as it is.
    #[test]
    fn formulas_are_quoted_and_read_back() {
        let hostile = [
            "=1+1",
            "+1",
            "@SUM(A1)",
            "\t=1",
            "\r=1",
            "-x",
            "-",
            "--1",
            "=HYPERLINK(\"http://x\",\"y\")",
            "'=1",
            "''=1",
        ];
        for h in hostile {
            let p = protect(h);
            assert!(p.starts_with('\''), "{h:?} → {p:?}");
            assert_eq!(unprotect(&p), h, "{h:?}");
        }
        for plain in ["S0001", "-5", "-0.5", "-.5", "", "a=b", "'plain", "1e-3"] {
            assert_eq!(protect(plain), plain, "{plain:?}");
            assert_eq!(unprotect(plain), plain, "{plain:?}");
        }
    }
}

//! A report section as one table of typed cells, rendered by every output: aligned
//! text and Markdown (rounded, `<0.001`, `—` for a missing number), CSV (full
//! precision, an empty cell for a missing number) and HTML.
//!
//! ```
//! use gait_study::table_model::{Cell, Table};
//!
//! let mut t = Table::new("t", "Title", &["group", "rho", "p"]);
//! t.push(vec![Cell::text("hemiplegia"), Cell::num(Some(0.4234), 2), Cell::p(Some(0.0004))]);
//! t.push(vec![Cell::text("diplegia"), Cell::num(None, 2), Cell::p(None)]);
//! assert_eq!(t.display_rows()[0], ["hemiplegia", "0.42", "<0.001"]);
//! assert_eq!(t.display_rows()[1], ["diplegia", "—", "—"]);
//! assert_eq!(t.csv_rows()[0], ["hemiplegia", "0.4234", "0.0004"]);
//! assert_eq!(t.csv_rows()[1], ["diplegia", "", ""]);
//! ```

use serde::Serialize;

use crate::p_value::{format_p, PStyle};

/// One cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Cell {
    /// Text as it is.
    Text(String),
    /// A number shown with `decimals` places (`signed`: with its sign, `+1.20`).
    Number {
        /// The number (`None`: missing).
        value: Option<f64>,
        /// Decimal places for reading.
        decimals: usize,
        /// Whether the sign is always shown (`+1.20`).
        signed: bool,
        /// Whether it is read in scientific notation (`1.2345e-5`: EMG amplitudes).
        scientific: bool,
    },
    /// A p-value: three decimals, `<0.001` below that.
    P(Option<f64>),
    /// A count.
    Count(usize),
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Cell {
        Cell::Text(s.into())
    }

    /// A number with `decimals` places.
    pub fn num(value: Option<f64>, decimals: usize) -> Cell {
        Cell::Number {
            value,
            decimals,
            signed: false,
            scientific: false,
        }
    }

    /// A number with its sign always shown.
    pub fn signed(value: Option<f64>, decimals: usize) -> Cell {
        Cell::Number {
            value,
            decimals,
            signed: true,
            scientific: false,
        }
    }

    /// A number read in scientific notation with `decimals` places (`1.2345e-5`).
    pub fn scientific(value: Option<f64>, decimals: usize) -> Cell {
        Cell::Number {
            value,
            decimals,
            signed: false,
            scientific: true,
        }
    }

    /// A p-value.
    pub fn p(value: Option<f64>) -> Cell {
        Cell::P(value)
    }

    /// For reading: rounded, `<0.001`, `—` when missing.
    pub fn display(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Count(n) => n.to_string(),
            Cell::Number {
                value: Some(x),
                decimals,
                scientific: true,
                ..
            } if x.is_finite() => format!("{x:.decimals$e}"),
            Cell::Number {
                value: Some(x),
                decimals,
                signed,
                ..
            } if x.is_finite() => {
                if *signed {
                    format!("{x:+.decimals$}")
                } else {
                    format!("{x:.decimals$}")
                }
            }
            Cell::Number { value: Some(x), .. } => format!("{x}"),
            Cell::P(Some(p)) if p.is_finite() => format_p(*p, PStyle::Threshold),
            Cell::Number { value: None, .. } | Cell::P(_) => "—".into(),
        }
    }

    /// For CSV: full precision, empty when missing.
    pub fn csv(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Count(n) => n.to_string(),
            Cell::Number { value: Some(x), .. } | Cell::P(Some(x)) => format!("{x}"),
            Cell::Number { value: None, .. } | Cell::P(None) => String::new(),
        }
    }

    /// Whether the cell is a number (right-aligned).
    pub fn is_numeric(&self) -> bool {
        !matches!(self, Cell::Text(_))
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Self {
        Cell::Text(s)
    }
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Cell::Text(s.to_owned())
    }
}

impl From<u64> for Cell {
    fn from(n: u64) -> Self {
        Cell::Count(usize::try_from(n).unwrap_or(usize::MAX))
    }
}

impl From<usize> for Cell {
    fn from(n: usize) -> Self {
        Cell::Count(n)
    }
}

/// A titled table; the header names carry their units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Section name: the CSV file stem (`<name>.csv`) and the HTML id (`table-<name>`).
    pub name: String,
    /// The title above the table.
    pub title: String,
    /// Column names, with their units.
    pub header: Vec<String>,
    /// The rows, as many cells as the header has names.
    pub rows: Vec<Vec<Cell>>,
    /// How many leading columns name a row: a text table too wide for its width is
    /// split into column groups, each repeating these. `None`: [`Table::key_columns`]
    /// chooses.
    #[serde(skip)]
    pub keys: Option<usize>,
}

impl Table {
    /// An empty table.
    pub fn new(name: &str, title: &str, header: &[&str]) -> Self {
        Self {
            name: name.to_owned(),
            title: title.to_owned(),
            header: header.iter().map(|h| (*h).to_owned()).collect(),
            rows: Vec::new(),
            keys: None,
        }
    }

    /// An empty table with owned header names.
    pub fn with_header(name: &str, title: &str, header: Vec<String>) -> Self {
        Self {
            name: name.to_owned(),
            title: title.to_owned(),
            header,
            rows: Vec::new(),
            keys: None,
        }
    }

    /// Appends a row of typed cells (as many as the header has names).
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.header.len(), "table {}", self.name);
        self.rows.push(row);
    }

    /// Appends a row of text cells.
    pub fn push_text(&mut self, row: Vec<String>) {
        self.push(row.into_iter().map(Cell::Text).collect());
    }

    /// The rows as read (rounded).
    pub fn display_rows(&self) -> Vec<Vec<String>> {
        self.rows
            .iter()
            .map(|r| r.iter().map(Cell::display).collect())
            .collect()
    }

    /// The rows for CSV (full precision, empty for missing).
    pub fn csv_rows(&self) -> Vec<Vec<String>> {
        self.rows
            .iter()
            .map(|r| r.iter().map(Cell::csv).collect())
            .collect()
    }

    /// Whether column `i` holds numbers only (right-aligned).
    pub fn numeric_column(&self, i: usize) -> bool {
        !self.rows.is_empty()
            && self
                .rows
                .iter()
                .all(|r| r.get(i).is_some_and(Cell::is_numeric))
    }

    /// Marks the first `n` columns as the ones that name a row.
    pub fn with_keys(mut self, n: usize) -> Self {
        self.keys = Some(n);
        self
    }

    /// How many leading columns name a row (at least one, for a table with columns):
    /// those marked with [`Table::with_keys`]; unmarked, the fewest leading text
    /// columns, at most three, whose values tell every row apart (`variable, group`
    /// where each variable has a row per group), else the first column.
    ///
    /// ```
    /// use gait_study::table_model::{Cell, Table};
    ///
    /// let mut t = Table::new("t", "T", &["variable", "group", "rho (1)"]);
    /// t.push(vec![Cell::text("pelvis"), Cell::text("hemiplegia"), Cell::num(Some(0.4), 2)]);
    /// t.push(vec![Cell::text("pelvis"), Cell::text("diplegia"), Cell::num(Some(0.1), 2)]);
    /// assert_eq!(t.key_columns(), 2);
    /// assert_eq!(t.clone().with_keys(1).key_columns(), 1);
    /// ```
    pub fn key_columns(&self) -> usize {
        let n = self.header.len();
        if let Some(k) = self.keys {
            return k.min(n);
        }
        let distinct = |k: usize| {
            let mut seen = std::collections::HashSet::new();
            self.rows
                .iter()
                .all(|r| seen.insert(r.iter().take(k).map(Cell::display).collect::<Vec<_>>()))
        };
        (1..=n.min(3))
            .take_while(|&k| !self.numeric_column(k - 1))
            .find(|&k| distinct(k))
            .unwrap_or(n.min(1))
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

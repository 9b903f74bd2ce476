//! The legs table (`legs.csv`): one row per leg per gait analysis.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

use chrono::NaiveDate;
use serde::Serialize;

use super::{read_as_text, read_header, require_column, sheet_row, text_column};
use crate::error::{Error, Result};
use crate::leg::{parse_bool, parse_date, LegKey, Side, CONDITION_COLUMN};

/// Columns every legs table must have. The criterion columns are required only while
/// their criterion is on (checked by the cohort), the descriptive ones never.
pub const REQUIRED_COLUMNS: [&str; 4] = ["patient_id", "side", "diagnosis", "visit_date"];

/// One row of the legs table. Empty cells are `None`.
#[derive(Debug, Clone, Serialize)]
pub struct LegRecord {
    pub key: LegKey,
    /// Spreadsheet row in the legs file (header = 1).
    pub row: usize,
    /// Lower-cased and trimmed; diagnoses match case-insensitively.
    pub diagnosis: Option<String>,
    pub involved: Option<bool>,
    /// Age at the visit, years.
    pub age_years: Option<f64>,
    /// Body mass, kg.
    pub body_mass_kg: Option<f64>,
    pub full_gait_analysis: Option<bool>,
    pub independent_walker: Option<bool>,
    pub mg_terminal_swing: Option<bool>,
    pub last_botox_date: Option<NaiveDate>,
    pub last_casting_date: Option<NaiveDate>,
    pub previous_surgery: Option<bool>,
    /// Every non-empty cell of the row as written (trimmed), by column name — what a
    /// study's groups may be defined on.
    #[serde(skip)]
    pub cells: BTreeMap<String, String>,
}

impl LegRecord {
    /// The trimmed text of `column` in this row (`None`: empty or no such column).
    pub fn cell(&self, column: &str) -> Option<&str> {
        self.cells.get(column).map(String::as_str)
    }
}

/// The legs table as read.
#[derive(Debug, Clone)]
pub struct LegsTable {
    path: PathBuf,
    columns: BTreeSet<String>,
    legs: Vec<LegRecord>,
}

impl LegsTable {
    /// Reads and validates a legs table: required columns, one row per leg, every
    /// boolean, date and number parsed (a bad cell is an [`Error::Input`]).
    pub fn read(path: &Path) -> Result<LegsTable> {
        let header = read_header(path)?;
        for column in REQUIRED_COLUMNS {
            require_column(path, &header, column)?;
        }
        let df = read_as_text(path)?;
        if df.height() == 0 {
            return Err(Error::file(path, "the file has a header but no data rows"));
        }
        let cell = |name: &str| -> Result<Vec<Option<String>>> {
            if header.iter().any(|h| h == name) {
                Ok(text_column(&df, path, name)?
                    .iter()
                    .map(|v| {
                        v.map(str::trim)
                            .filter(|v| !v.is_empty())
                            .map(str::to_owned)
                    })
                    .collect())
            } else {
                Ok(vec![None; df.height()])
            }
        };
        let patient = cell("patient_id")?;
        let side = cell("side")?;
        let diagnosis = cell("diagnosis")?;
        let visit = cell("visit_date")?;
        let involved = cell("involved")?;
        let age = cell("age_years")?;
        let mass = cell("body_mass_kg")?;
        let full = cell("full_gait_analysis")?;
        let walker = cell("independent_walker")?;
        let mg = cell("mg_terminal_swing")?;
        let botox = cell("last_botox_date")?;
        let casting = cell("last_casting_date")?;
        let surgery = cell("previous_surgery")?;
        let condition = header
            .iter()
            .any(|h| h == CONDITION_COLUMN)
            .then(|| cell(CONDITION_COLUMN))
            .transpose()?;
        // Every column's text, for groups defined on any column.
        let mut all_cells: Vec<(String, Vec<Option<String>>)> = Vec::with_capacity(header.len());
        for name in &header {
            all_cells.push((name.clone(), cell(name)?));
        }

        let mut legs = Vec::with_capacity(df.height());
        let mut seen: HashMap<LegKey, usize> = HashMap::new();
        for i in 0..df.height() {
            let row = sheet_row(i);
            let required = |col: &[Option<String>], name: &str| -> Result<String> {
                col[i]
                    .clone()
                    .ok_or_else(|| Error::cell(path, row, name, "", "a value is required"))
            };
            let patient_id = required(&patient, "patient_id")?;
            let side_text = required(&side, "side")?;
            let side = Side::parse(&side_text)
                .ok_or_else(|| Error::cell(path, row, "side", &side_text, "expected L or R"))?;
            let visit_text = required(&visit, "visit_date")?;
            let visit_date = parse_date(&visit_text).ok_or_else(|| {
                Error::cell(
                    path,
                    row,
                    "visit_date",
                    &visit_text,
                    "expected an ISO date YYYY-MM-DD",
                )
            })?;
            let condition = match &condition {
                Some(col) => Some(required(col, CONDITION_COLUMN)?),
                None => None,
            };
            let key = LegKey {
                patient_id,
                side,
                visit_date,
                condition,
            };
            if let Some(first) = seen.insert(key.clone(), row) {
                return Err(Error::cell(
                    path,
                    row,
                    "patient_id",
                    &key.to_string(),
                    format!(
                        "the same leg ({}) is also on row {first}",
                        if key.condition.is_some() {
                            "patient_id, side, visit_date, condition"
                        } else {
                            "patient_id, side, visit_date"
                        }
                    ),
                ));
            }
            let boolean = |col: &[Option<String>], name: &str| -> Result<Option<bool>> {
                col[i]
                    .as_deref()
                    .map(|v| {
                        parse_bool(v).ok_or_else(|| {
                            Error::cell(path, row, name, v, "expected true/false, 1/0 or yes/no")
                        })
                    })
                    .transpose()
            };
            let date = |col: &[Option<String>], name: &str| -> Result<Option<NaiveDate>> {
                col[i]
                    .as_deref()
                    .map(|v| {
                        parse_date(v).ok_or_else(|| {
                            Error::cell(
                                path,
                                row,
                                name,
                                v,
                                "expected an ISO date YYYY-MM-DD or empty",
                            )
                        })
                    })
                    .transpose()
            };
            let number = |col: &[Option<String>], name: &str| -> Result<Option<f64>> {
                col[i]
                    .as_deref()
                    .map(|v| match v.parse::<f64>() {
                        Ok(x) if x.is_finite() => Ok(x),
                        _ => Err(Error::cell(
                            path,
                            row,
                            name,
                            v,
                            "expected a finite number or empty",
                        )),
                    })
                    .transpose()
            };
            legs.push(LegRecord {
                row,
                diagnosis: diagnosis[i].as_deref().map(str::to_lowercase),
                involved: boolean(&involved, "involved")?,
                age_years: number(&age, "age_years")?,
                body_mass_kg: number(&mass, "body_mass_kg")?,
                full_gait_analysis: boolean(&full, "full_gait_analysis")?,
                independent_walker: boolean(&walker, "independent_walker")?,
                mg_terminal_swing: boolean(&mg, "mg_terminal_swing")?,
                last_botox_date: date(&botox, "last_botox_date")?,
                last_casting_date: date(&casting, "last_casting_date")?,
                previous_surgery: boolean(&surgery, "previous_surgery")?,
                cells: all_cells
                    .iter()
                    .filter_map(|(name, col)| col[i].clone().map(|v| (name.clone(), v)))
                    .collect(),
                key,
            });
        }
        Ok(LegsTable {
            path: path.to_path_buf(),
            columns: header.into_iter().collect(),
            legs,
        })
    }

    /// Builds a table from records already in memory (for library users and tests).
    pub fn from_records(path: &Path, columns: &[&str], legs: Vec<LegRecord>) -> LegsTable {
        LegsTable {
            path: path.to_path_buf(),
            columns: columns.iter().map(|c| (*c).to_owned()).collect(),
            legs,
        }
    }

    /// The file it was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether the header has `column`.
    pub fn has_column(&self, column: &str) -> bool {
        self.columns.contains(column)
    }

    /// The legs, in file order.
    pub fn legs(&self) -> &[LegRecord] {
        &self.legs
    }
}

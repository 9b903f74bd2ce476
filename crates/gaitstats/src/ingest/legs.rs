//! The legs table (`legs.csv`): one row per leg per gait analysis.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

use chrono::NaiveDate;
use serde::Serialize;

use super::text::{parse_f64, Lines};
use super::{
    check_visit, for_each_record, latest_visit, parse_header, read_to_end, require_column, Source,
};
use crate::error::{Error, Result};
use crate::leg::{parse_bool, parse_date, LegKey, Side, CONDITION_COLUMN};

pub use gait_core::legs::{columns_with, COLUMNS, REQUIRED_COLUMNS};

/// Largest plausible age at a visit, years.
pub const MAX_AGE_YEARS: f64 = 120.0;
/// Largest plausible body mass, kg.
pub const MAX_BODY_MASS_KG: f64 = 300.0;
const AGE_LIMIT: &str = "age_years must lie in 0–120 (docs/formats.md)";
const MASS_LIMIT: &str = "body_mass_kg must be above 0 and at most 300 kg (docs/formats.md)";

/// One row of the legs table. Empty cells are `None`.
#[derive(Debug, Clone, Serialize)]
pub struct LegRecord {
    /// The leg (patient, side, visit, condition).
    pub key: LegKey,
    /// Spreadsheet row in the legs file (header = 1).
    pub row: usize,
    /// Lower-cased and trimmed; diagnoses match case-insensitively.
    pub diagnosis: Option<String>,
    /// Whether this is the involved leg (empty: unknown).
    pub involved: Option<bool>,
    /// Age at the visit, years.
    pub age_years: Option<f64>,
    /// Body mass, kg.
    pub body_mass_kg: Option<f64>,
    /// Whether a full gait analysis was done.
    pub full_gait_analysis: Option<bool>,
    /// Whether the patient walks independently.
    pub independent_walker: Option<bool>,
    /// Whether the medial gastrocnemius is active in terminal swing.
    pub mg_terminal_swing: Option<bool>,
    /// The last botulinum toxin injection.
    pub last_botox_date: Option<NaiveDate>,
    /// The last serial casting.
    pub last_casting_date: Option<NaiveDate>,
    /// Whether the leg had surgery before.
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
    /// Reads and validates a legs table: required columns, one row per leg, every row
    /// with the header's number of fields, every boolean, date and number parsed and
    /// plausible (docs/formats.md); a bad cell is an [`Error::Input`] naming file, row,
    /// column and the value as written.
    pub fn read(path: &Path) -> Result<LegsTable> {
        LegsTable::read_source(Source::Path(path))
    }

    /// [`read`](Self::read) from any reader; errors name the source `name` where they
    /// would name the file.
    pub fn read_from(reader: impl std::io::Read, name: &str) -> Result<LegsTable> {
        let bytes = read_to_end(reader, name)?;
        LegsTable::read_source(Source::bytes(name, &bytes))
    }

    /// [`read`](Self::read) from a file or from bytes ([`Source`]).
    pub fn read_source(source: Source<'_>) -> Result<LegsTable> {
        if let Some(csv) = super::columnar::csv_of(source)? {
            let name = source.name().to_string_lossy();
            return LegsTable::read_source(Source::bytes(&name, &csv));
        }
        let path = source.name();
        let bytes = source.content()?;
        let mut lines = Lines::new(&bytes);
        let header = parse_header(path, lines.next())?;
        for column in REQUIRED_COLUMNS {
            require_column(path, &header, column)?;
        }
        let index = |name: &str| header.iter().position(|h| h == name);
        let at = |name: &str| (name.to_owned(), index(name));
        let patient = at("patient_id");
        let side_col = at("side");
        let diagnosis = at("diagnosis");
        let visit = at("visit_date");
        let involved = at("involved");
        let age = at("age_years");
        let mass = at("body_mass_kg");
        let full = at("full_gait_analysis");
        let walker = at("independent_walker");
        let mg = at("mg_terminal_swing");
        let botox = at("last_botox_date");
        let casting = at("last_casting_date");
        let surgery = at("previous_surgery");
        let condition = index(CONDITION_COLUMN).map(|i| (CONDITION_COLUMN.to_owned(), Some(i)));
        let latest = latest_visit();

        let mut legs = Vec::new();
        let mut seen: HashMap<LegKey, usize> = HashMap::new();
        for_each_record(path, &header, lines, |row, cells| {
            let get = |col: &(String, Option<usize>)| col.1.and_then(|i| cells[i]);
            let required = |col: &(String, Option<usize>)| -> Result<String> {
                get(col)
                    .map(str::to_owned)
                    .ok_or_else(|| Error::cell(path, row, &col.0, "", "a value is required"))
            };
            let patient_id = required(&patient)?;
            let side_text = required(&side_col)?;
            let side = Side::parse(&side_text)
                .ok_or_else(|| Error::cell(path, row, "side", &side_text, "expected L or R"))?;
            let visit_text = required(&visit)?;
            let visit_date = parse_date(&visit_text).ok_or_else(|| {
                Error::cell(
                    path,
                    row,
                    "visit_date",
                    &visit_text,
                    "expected an ISO date YYYY-MM-DD",
                )
            })?;
            check_visit(path, row, "visit_date", &visit_text, visit_date, latest)?;
            let condition = match &condition {
                Some(col) => Some(required(col)?),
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
            let boolean = |col: &(String, Option<usize>)| -> Result<Option<bool>> {
                get(col)
                    .map(|v| {
                        parse_bool(v).ok_or_else(|| {
                            Error::cell(path, row, &col.0, v, "expected true/false, 1/0 or yes/no")
                        })
                    })
                    .transpose()
            };
            let date = |col: &(String, Option<usize>)| -> Result<Option<NaiveDate>> {
                get(col)
                    .map(|v| {
                        parse_date(v).ok_or_else(|| {
                            Error::cell(
                                path,
                                row,
                                &col.0,
                                v,
                                "expected an ISO date YYYY-MM-DD or empty",
                            )
                        })
                    })
                    .transpose()
            };
            let number = |col: &(String, Option<usize>), lo: f64, hi: f64, what: &str| {
                get(col)
                    .map(|v| match parse_f64(v.as_bytes()) {
                        Some(x) if x.is_finite() && (lo..=hi).contains(&x) => Ok(x),
                        Some(x) if x.is_finite() => Err(Error::cell(
                            path,
                            row,
                            &col.0,
                            v,
                            format!("not plausible: {what}"),
                        )),
                        _ => Err(Error::cell(
                            path,
                            row,
                            &col.0,
                            v,
                            "expected a finite number or empty",
                        )),
                    })
                    .transpose()
            };
            legs.push(LegRecord {
                row,
                diagnosis: get(&diagnosis).map(str::to_lowercase),
                involved: boolean(&involved)?,
                age_years: number(&age, 0.0, MAX_AGE_YEARS, AGE_LIMIT)?,
                body_mass_kg: number(&mass, f64::MIN_POSITIVE, MAX_BODY_MASS_KG, MASS_LIMIT)?,
                full_gait_analysis: boolean(&full)?,
                independent_walker: boolean(&walker)?,
                mg_terminal_swing: boolean(&mg)?,
                last_botox_date: date(&botox)?,
                last_casting_date: date(&casting)?,
                previous_surgery: boolean(&surgery)?,
                cells: header
                    .iter()
                    .zip(cells)
                    .filter_map(|(name, v)| v.map(|v| (name.clone(), v.to_owned())))
                    .collect(),
                key,
            });
            Ok(())
        })?;
        if legs.is_empty() {
            return Err(Error::file(path, "the file has a header but no data rows"));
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

//! The EMG legs-table fragment (`import-c3d --emg-out`) merged into a legs table: each
//! fragment row sets its leg's `mg_terminal_swing`; every other column of the legs
//! table is kept as written. Legs without usable EMG keep their value and are listed,
//! never passed over silently.

use std::path::{Path, PathBuf};

use crate::error::C3dError;

/// What the merge did to one leg of the legs table.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MergeStatus {
    /// `mg_terminal_swing` set from the EMG (it was empty or absent).
    Set,
    /// The EMG agrees with the value the legs table held.
    Unchanged,
    /// The EMG replaced a different value the legs table held.
    Changed,
    /// The fragment lists the leg without a usable result (the named channel missing,
    /// no cycle…): the legs table's value is kept.
    NoUsableEmg,
    /// The fragment has no row for the leg: its value is kept.
    NotInEmg,
}

/// One leg of the legs table and what the merge did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LegMerge {
    /// 1-based row of the legs table (header = row 1).
    pub row: usize,
    /// The leg's patient id.
    pub patient_id: String,
    /// `L` or `R`.
    pub side: String,
    /// The visit date as written.
    pub visit_date: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The condition, when the tables have a condition column.
    pub condition: Option<String>,
    /// What the merge did.
    pub status: MergeStatus,
    /// The legs table's value before, as written (empty when absent).
    pub before: String,
    /// The value written.
    pub after: String,
    /// The fragment's channel and problem, where there is one.
    pub detail: String,
}

/// The merged legs table, ready to write, and the per-leg account.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Merged {
    /// The legs table read.
    pub legs_file: PathBuf,
    /// The EMG fragment read.
    pub emg_file: PathBuf,
    /// The merged table's header (the legs table's, with `mg_terminal_swing` added when absent).
    pub header: Vec<String>,
    /// The merged table's rows, in the legs table's order.
    pub rows: Vec<Vec<String>>,
    /// What the merge did to each leg, in the legs table's order.
    pub legs: Vec<LegMerge>,
}

struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

fn read(path: &Path) -> Result<Table, C3dError> {
    let csv_err = |source| C3dError::Csv {
        path: path.to_owned(),
        source,
    };
    let mut r = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .map_err(csv_err)?;
    let header: Vec<String> = r
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(|h| h.trim().to_owned())
        .collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        rows.push(rec.map_err(csv_err)?.iter().map(str::to_owned).collect());
    }
    Ok(Table { header, rows })
}

/// The leg key of a row: patient, side letter, visit date, condition.
type Key = (String, String, String, Option<String>);

fn key_columns(
    t: &Table,
    path: &Path,
    condition: bool,
) -> Result<(usize, usize, usize, Option<usize>), C3dError> {
    let col = |name: &str| {
        t.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| C3dError::Table {
                path: path.to_owned(),
                row: 1,
                column: Some(name.to_owned()),
                reason: format!(
                    "no `{name}` column (the leg key is patient_id, side, visit_date[, condition])"
                ),
            })
    };
    Ok((
        col("patient_id")?,
        col("side")?,
        col("visit_date")?,
        if condition {
            Some(col("condition")?)
        } else {
            None
        },
    ))
}

/// `L`/`R` (any case, or left/right) → the letter; else `None`.
fn side_letter(s: &str) -> Option<&'static str> {
    match s.trim().to_ascii_lowercase().as_str() {
        "l" | "left" => Some("L"),
        "r" | "right" => Some("R"),
        _ => None,
    }
}

fn keys(
    t: &Table,
    path: &Path,
    cols: (usize, usize, usize, Option<usize>),
) -> Result<Vec<Key>, C3dError> {
    let (p, s, d, c) = cols;
    t.rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let side = side_letter(&r[s]).ok_or_else(|| C3dError::Table {
                path: path.to_owned(),
                row: i + 2,
                column: Some("side".into()),
                reason: format!("{:?} is not a side (L or R)", r[s]),
            })?;
            Ok((
                r[p].trim().to_owned(),
                side.to_owned(),
                r[d].trim().to_owned(),
                c.map(|c| r[c].trim().to_owned()),
            ))
        })
        .collect()
}

/// Merges the EMG fragment at `emg` into the legs table at `legs`.
///
/// Errors: a table that cannot be read (named with its row), a key column missing, a
/// `condition` column in one table and not the other, a fragment row whose leg is not
/// in the legs table, a leg twice in either table, a fragment value that is not
/// `true`/`false`/empty.
pub fn merge_emg(legs: &Path, emg: &Path) -> Result<Merged, C3dError> {
    let l = read(legs)?;
    let e = read(emg)?;
    let l_cond = l.header.iter().any(|h| h == "condition");
    let e_cond = e.header.iter().any(|h| h == "condition");
    if l_cond != e_cond {
        let (with, without) = if l_cond { (legs, emg) } else { (emg, legs) };
        return Err(C3dError::Table {
            path: without.to_owned(),
            row: 1,
            column: Some("condition".into()),
            reason: format!(
                "no `condition` column, but {} has one: import the EMG with the same conditions (--condition or a manifest)",
                with.display()
            ),
        });
    }
    let l_keys = keys(&l, legs, key_columns(&l, legs, l_cond)?)?;
    let e_keys = keys(&e, emg, key_columns(&e, emg, e_cond)?)?;
    for (name, path, ks) in [
        ("legs table", legs, &l_keys),
        ("EMG fragment", emg, &e_keys),
    ] {
        for (i, k) in ks.iter().enumerate() {
            if let Some(j) = ks[..i].iter().position(|o| o == k) {
                return Err(C3dError::Table {
                    path: path.to_owned(),
                    row: i + 2,
                    column: None,
                    reason: format!(
                        "the leg {} {} {} is in the {name} twice (rows {} and {})",
                        k.0,
                        k.1,
                        k.2,
                        j + 2,
                        i + 2
                    ),
                });
            }
        }
    }
    let e_col = |name: &str| e.header.iter().position(|h| h == name);
    let Some(e_mg) = e_col("mg_terminal_swing") else {
        return Err(C3dError::Table {
            path: emg.to_owned(),
            row: 1,
            column: Some("mg_terminal_swing".into()),
            reason: "no `mg_terminal_swing` column: not an EMG fragment of import-c3d --emg-out"
                .into(),
        });
    };
    let (e_channel, e_problem) = (e_col("emg_channel"), e_col("emg_problem"));
    for (i, k) in e_keys.iter().enumerate() {
        if !l_keys.contains(k) {
            return Err(C3dError::Table {
                path: emg.to_owned(),
                row: i + 2,
                column: None,
                reason: format!(
                    "the leg {} {} {}{} is not in the legs table {}",
                    k.0,
                    k.1,
                    k.2,
                    k.3.as_deref()
                        .map(|c| format!(" ({c})"))
                        .unwrap_or_default(),
                    legs.display()
                ),
            });
        }
        let v = e.rows[i][e_mg].trim();
        if !matches!(v, "" | "true" | "false") {
            return Err(C3dError::Table {
                path: emg.to_owned(),
                row: i + 2,
                column: Some("mg_terminal_swing".into()),
                reason: format!("{v:?} is not true, false or empty"),
            });
        }
    }
    let mut header = l.header.clone();
    let mut rows = l.rows.clone();
    let mg = match header.iter().position(|h| h == "mg_terminal_swing") {
        Some(c) => c,
        None => {
            header.push("mg_terminal_swing".into());
            for r in &mut rows {
                r.push(String::new());
            }
            header.len() - 1
        }
    };
    let mut out = Vec::with_capacity(rows.len());
    for (i, k) in l_keys.iter().enumerate() {
        let before = rows[i][mg].trim().to_owned();
        let found = e_keys.iter().position(|o| o == k);
        let (status, after, detail) = match found {
            None => (MergeStatus::NotInEmg, before.clone(), String::new()),
            Some(j) => {
                let r = &e.rows[j];
                let value = r[e_mg].trim().to_owned();
                let channel = e_channel.map(|c| r[c].clone()).unwrap_or_default();
                let problem = e_problem.map(|c| r[c].clone()).unwrap_or_default();
                let detail = match (channel.is_empty(), problem.is_empty()) {
                    (_, false) => format!("channel {channel}: {problem}"),
                    (false, true) => format!("channel {channel}"),
                    (true, true) => String::new(),
                };
                if value.is_empty() {
                    (MergeStatus::NoUsableEmg, before.clone(), detail)
                } else if before.is_empty() {
                    (MergeStatus::Set, value, detail)
                } else if before.eq_ignore_ascii_case(&value) {
                    (MergeStatus::Unchanged, before.clone(), detail)
                } else {
                    (MergeStatus::Changed, value, detail)
                }
            }
        };
        rows[i][mg] = after.clone();
        out.push(LegMerge {
            row: i + 2,
            patient_id: k.0.clone(),
            side: k.1.clone(),
            visit_date: k.2.clone(),
            condition: k.3.clone(),
            status,
            before,
            after,
            detail,
        });
    }
    Ok(Merged {
        legs_file: legs.to_owned(),
        emg_file: emg.to_owned(),
        header,
        rows,
        legs: out,
    })
}

/// Writes the merged legs table as CSV.
pub fn write_merged<W: std::io::Write>(
    out: W,
    merged: &Merged,
    path: &Path,
) -> Result<(), C3dError> {
    let err = |source| C3dError::Write {
        path: path.to_owned(),
        source,
    };
    let mut w = csv::Writer::from_writer(out);
    w.write_record(gait_core::spreadsheet::safe_cells(&merged.header))
        .map_err(err)?;
    for r in &merged.rows {
        w.write_record(gait_core::spreadsheet::safe_cells(r))
            .map_err(err)?;
    }
    w.flush().map_err(|e| err(e.into()))?;
    Ok(())
}

impl Merged {
    /// How many legs the merge gave `status`.
    pub fn count(&self, status: MergeStatus) -> usize {
        self.legs.iter().filter(|l| l.status == status).count()
    }
}

/// An error of [`merge_emg_to`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// The output is one of the inputs (the same file by device and inode, through
    /// any link), or could not be put in place (`gait_core::output`).
    #[error(transparent)]
    Output(#[from] gait_core::output::OutputError),
    /// The tables cannot be merged ([`merge_emg`]'s errors).
    #[error(transparent)]
    Merge(Box<C3dError>),
    /// The output could not be created.
    #[error("creating {}", path.display())]
    Create {
        /// The output.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The merged table could not be written.
    #[error("writing {}", path.display())]
    Write {
        /// The output.
        path: PathBuf,
        /// The writer's error.
        #[source]
        source: Box<C3dError>,
    },
}

/// `gaitkit legs merge` in one call: merges the EMG fragment at `emg` into the legs
/// table at `legs` ([`merge_emg`]) and writes the merged table to `out`, which may not
/// be one of the inputs. Nothing is written when the merge fails.
pub fn merge_emg_to(legs: &Path, emg: &Path, out: &Path) -> Result<Merged, MergeError> {
    gait_core::output::Plan::new()
        .input("--legs", legs)
        .input("--emg", emg)
        .output("--out", out)
        .check()?;
    let merged = merge_emg(legs, emg).map_err(|e| MergeError::Merge(Box::new(e)))?;
    let mut f = gait_core::output::AtomicFile::create(out)?;
    write_merged(&mut f, &merged, out).map_err(|source| MergeError::Write {
        path: out.to_owned(),
        source: Box::new(source),
    })?;
    f.commit()?;
    Ok(merged)
}

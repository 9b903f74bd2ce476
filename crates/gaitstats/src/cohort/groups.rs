//! The groups of a cohort: by diagnosis, or defined by the study (by column values,
//! involved legs only), and the group of an included leg.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::ingest::legs::LegRecord;

/// The group of an included leg, or why it is in none.
pub(super) fn group_of(groups: &Groups, leg: &LegRecord) -> std::result::Result<String, String> {
    match groups {
        Groups::ByDiagnosis => Ok(leg
            .diagnosis
            .clone()
            .unwrap_or_else(|| "unspecified".into())),
        Groups::Defined(defs) => {
            let matches = |g: &GroupDef| {
                leg.cell(&g.column).is_some_and(|v| {
                    g.values
                        .iter()
                        .any(|w| w.trim().eq_ignore_ascii_case(v.trim()))
                })
            };
            let Some(g) = defs.iter().find(|g| matches(g)) else {
                let described: Vec<String> = defs
                    .iter()
                    .map(|g| format!("{} ({} = {})", g.name, g.column, g.values.join("/")))
                    .collect();
                let column = &defs[0].column;
                return Err(format!(
                    "{column} `{}` puts the leg in no group of the study ({})",
                    leg.cell(column).unwrap_or(""),
                    described.join(", ")
                ));
            };
            if g.involved_only && leg.involved != Some(true) {
                return Err(match leg.involved {
                    None => format!(
                        "involved is empty for this leg (group `{}` counts involved legs only)",
                        g.name
                    ),
                    _ => format!(
                        "leg not involved (group `{}` counts involved legs only)",
                        g.name
                    ),
                });
            }
            Ok(g.name.clone())
        }
    }
}

/// One group of a study: the legs whose legs-table `column` holds one of `values`
/// (case-insensitive, trimmed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupDef {
    /// The group's name in every table, legend and verdict.
    pub name: String,
    /// A legs-table column (default `diagnosis`).
    #[serde(default = "diagnosis_column")]
    pub column: String,
    /// The values of `column` that put a leg in this group.
    pub values: Vec<String>,
    /// Count only involved legs (`involved = true`) in this group.
    #[serde(default)]
    pub involved_only: bool,
}

pub(super) fn diagnosis_column() -> String {
    "diagnosis".into()
}

/// How included legs are put into groups.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum Groups {
    /// Each diagnosis (lower case) is its own group — the paper's hemiplegia and
    /// diplegia once the diagnosis criterion has run (the default).
    #[default]
    ByDiagnosis,
    /// The study's groups, in order; a leg goes to the first group it matches, and a
    /// leg in no group is removed at the flow's `group` step with the reason.
    Defined(Vec<GroupDef>),
}

impl Groups {
    /// Checks names are unique and non-empty, every group lists a value, and no value
    /// of a column puts a leg in two groups (a leg goes to the first group it matches,
    /// so the second would silently lose those legs).
    pub fn validated(self) -> Result<Groups> {
        let bad = |reason: String| Error::Groups { reason };
        if let Groups::Defined(defs) = &self {
            if defs.is_empty() {
                return Err(bad("a study needs at least one group".into()));
            }
            for (i, g) in defs.iter().enumerate() {
                if g.name.trim().is_empty() {
                    return Err(bad(format!("group #{} has an empty name", i + 1)));
                }
                if defs[..i].iter().any(|h| h.name == g.name) {
                    return Err(bad(format!("group `{}` is defined twice", g.name)));
                }
                if g.values.iter().all(|v| v.trim().is_empty()) {
                    return Err(bad(format!(
                        "group `{}` lists no value of `{}`",
                        g.name, g.column
                    )));
                }
                let same = |v: &String, w: &String| v.trim().eq_ignore_ascii_case(w.trim());
                for h in defs[..i].iter().filter(|h| h.column == g.column) {
                    if let Some(v) = g
                        .values
                        .iter()
                        .find(|v| h.values.iter().any(|w| same(v, w)))
                    {
                        return Err(bad(format!(
                            "groups `{}` and `{}` both take {} `{}`: a leg goes to the first group it matches, so `{}` would lose those legs; give each value to one group",
                            h.name, g.name, g.column, v.trim(), g.name
                        )));
                    }
                }
            }
        }
        Ok(self)
    }

    /// The group names a study declares (empty for [`Groups::ByDiagnosis`]).
    pub fn names(&self) -> Vec<String> {
        match self {
            Groups::ByDiagnosis => Vec::new(),
            Groups::Defined(defs) => defs.iter().map(|g| g.name.clone()).collect(),
        }
    }
}

/// The flow step of [`Groups::Defined`]: legs in no group, or not involved in an
/// involved-only group.
pub const GROUP_STEP: &str = "group";

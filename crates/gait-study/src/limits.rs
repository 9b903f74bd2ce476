//! A study's limits: how many statistics one study file may expand to, and no
//! statistic asked twice.
//!
//! A study file is a compact description: `x = [..]` × `y = [..]` × groups ×
//! conditions × windows correlations, parameters × tests × groups × conditions
//! comparisons. A few lines can ask for a million statistics (gigabytes of JSON, a
//! table output that cannot be held in memory), so the expansion is counted before
//! it is built and refused above [`MAX_STATISTICS`], naming the count and the entry.
//! The same statistic asked twice (a comparison repeated, a group listed twice) is
//! an error naming both entries: it would be reported twice and counted twice by a
//! multiplicity adjustment (Holm's divides α by the number of tests).

use std::collections::HashMap;

use serde::Serialize;

use crate::error::{Result, StudyError};

/// The most statistics (correlations, unpaired and paired comparisons together) a
/// study file may expand to: 10,000. The paper's study has 48; a lab's study with
/// every kinematic variable against every other in four windows and three groups
/// stays below 5,000. 10,000 statistics are about 10 MB of JSON.
pub const MAX_STATISTICS: usize = 10_000;

/// The most characters of a name a study file gives (the study, a group, a window, a
/// condition): 100. Names are repeated in every title, table and message.
pub const MAX_NAME_CHARS: usize = 100;

/// The most characters of a study's one-line `description`: 1,000.
pub const MAX_DESCRIPTION_CHARS: usize = 1_000;

/// An error naming `what` when `text` is longer than `max` characters (the text shown
/// by its first 40).
pub(crate) fn check_length(what: &str, text: &str, max: usize) -> Result<()> {
    let n = text.chars().count();
    if n <= max {
        return Ok(());
    }
    Err(StudyError::study(format!(
        "{what} `{}…` has {n} characters; at most {max}",
        text.chars().take(40).collect::<String>()
    )))
}

/// Counts a study's statistics as they are expanded and remembers each one, so that
/// a repeat is named with the entry that asked for it first.
#[derive(Debug, Default)]
pub(crate) struct Expansion {
    total: usize,
    seen: HashMap<String, String>,
}

impl Expansion {
    /// Reserves `count` more statistics for entry `key` (`correlations[2]`), refused
    /// when the study would exceed [`MAX_STATISTICS`]; `how` says how the count
    /// arises (`3 x × 4 y × 2 groups`).
    pub(crate) fn reserve(&mut self, key: &str, count: usize, how: &str) -> Result<()> {
        let total = self.total.saturating_add(count);
        if total > MAX_STATISTICS {
            return Err(StudyError::study(format!(
                "{key} expands to {count} statistics ({how}), {total} in the study so far: more than the limit of {MAX_STATISTICS} (split the study, or list fewer variables)"
            )));
        }
        self.total = total;
        Ok(())
    }

    /// Records one statistic of entry `key`, described as `label`; an error naming
    /// both entries when the same statistic was asked before.
    pub(crate) fn add(&mut self, key: &str, spec: &impl Serialize, label: &str) -> Result<()> {
        let id = serde_json::to_string(spec).unwrap_or_else(|_| label.to_owned());
        if let Some(first) = self.seen.get(&id) {
            let place = if first == key {
                format!("{key} asks for it twice")
            } else {
                format!("{key} repeats {first}")
            };
            return Err(StudyError::study(format!(
                "{place}: {label} (each statistic once: a repeat is reported twice and counted twice by the p adjustment)"
            )));
        }
        self.seen.insert(id, key.to_owned());
        Ok(())
    }
}

/// Each group of a design's `groups` once: an error naming the group listed twice.
pub(crate) fn groups_once(key: &str, groups: &[String]) -> Result<()> {
    for (i, g) in groups.iter().enumerate() {
        if groups[..i].contains(g) {
            return Err(StudyError::study(format!(
                "{key}: group `{g}` is listed twice in groups{}",
                if groups.len() == 2 {
                    " (an unpaired comparison of a group with itself gives t = 0, p = 1)"
                } else {
                    ""
                }
            )));
        }
    }
    Ok(())
}

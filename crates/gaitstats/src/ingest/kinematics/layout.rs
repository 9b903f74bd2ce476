//! What reading one file needs: its context (paths, threads, cancellation) and
//! where its columns are (the header's layout).

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use chrono::NaiveDate;
use std::sync::atomic::AtomicBool;

use super::KEY_COLUMNS;
use crate::error::Result;
use crate::ingest::text::{self};
use crate::ingest::Source;
use crate::ingest::{latest_visit, require_column};
use crate::leg::CONDITION_COLUMN;
use crate::variable::Column;

/// What every step of reading one file needs.
pub(super) struct FileCtx<'a> {
    /// What errors name: the file's path, or the name of bytes.
    pub(super) path: &'a Path,
    /// Where the file's bytes are.
    pub(super) source: Source<'a>,
    /// Every file of the read.
    pub(super) paths: &'a [PathBuf],
    /// Index of the file in the list read.
    pub(super) file: usize,
    pub(super) trial_sd: bool,
    /// Keep each trial's resampled curves ([`super::ReadOptions::with_trial_curves`]).
    pub(super) trial_curves: bool,
    /// Score each trial against this ([`super::ReadOptions::with_trial_scores`]).
    pub(super) trial_scores: Option<&'a std::sync::Arc<crate::indices::TrialScoring>>,
    pub(super) threads: usize,
    pub(super) block: usize,
    /// The read's worker threads (`None`: one thread).
    pub(super) pool: Option<&'a rayon::ThreadPool>,
    /// Set when the read is to stop ([`ReadOptions::cancelled_by`]).
    pub(super) cancel: Option<&'a AtomicBool>,
}

/// Where the columns of one file are.
pub(super) struct Layout {
    pub(super) header: Vec<String>,
    pub(super) patient: usize,
    pub(super) side: usize,
    pub(super) visit: usize,
    pub(super) trial: usize,
    pub(super) condition: Option<usize>,
    pub(super) cycle: usize,
    pub(super) foot_off: usize,
    /// The value columns the file has, ascending [`Column::index`], with their field.
    pub(super) values: Vec<(Column, usize)>,
    pub(super) mask: u64,
    pub(super) latest: NaiveDate,
}

impl Layout {
    pub(super) fn new(path: &Path, header: Vec<String>) -> Result<Layout> {
        for c in KEY_COLUMNS {
            require_column(path, &header, c)?;
        }
        for c in Column::REQUIRED {
            require_column(path, &header, c.name())?;
        }
        let at = |name: &str| header.iter().position(|h| h == name);
        let need = |name: &str| at(name).expect("required columns checked");
        let mut values: Vec<(Column, usize)> = Column::EVERY
            .into_iter()
            .filter_map(|c| at(c.name()).map(|i| (c, i)))
            .collect();
        values.sort_by_key(|(c, _)| c.index());
        let mask = values.iter().fold(0u64, |m, (c, _)| m | 1 << c.index());
        Ok(Layout {
            patient: need("patient_id"),
            side: need("side"),
            visit: need("visit_date"),
            trial: need("trial"),
            condition: at(CONDITION_COLUMN),
            cycle: need("cycle_pct"),
            foot_off: need("foot_off_pct"),
            values,
            mask,
            latest: latest_visit(),
            header,
        })
    }

    pub(super) fn key_fields(&self) -> impl Iterator<Item = usize> + '_ {
        [self.patient, self.side, self.visit, self.trial]
            .into_iter()
            .chain(self.condition)
    }

    /// Whether two split rows name the same trial, compared as written (trimmed; the
    /// side in either case).
    pub(super) fn same_trial(&self, a: &[Cow<[u8]>], b: &[Cow<[u8]>]) -> bool {
        self.key_fields().all(|i| {
            let (x, y) = (text::trim(&a[i]), text::trim(&b[i]));
            if i == self.side {
                x.eq_ignore_ascii_case(y)
            } else {
                x == y
            }
        })
    }
}

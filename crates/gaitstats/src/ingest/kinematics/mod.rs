//! The kinematics (`kinematics.csv`, several files, or a glob): long format, one row
//! per sample of one trial of one leg; each trial resampled onto 0, 1, …, 100 % of the
//! cycle and the trials of a leg averaged sample by sample.
//!
//! The reader streams: a file is read in blocks of [`BLOCK_BYTES`], each block cut at
//! a trial boundary, its pieces parsed, validated and resampled in parallel (one piece
//! per core), and the resampled trials added to their leg's running sums in file order
//! (legs sharded over the cores, so every leg sees its trials in the same order as a
//! sequential read, and the averages are the same to the bit). Memory is one block plus
//! the running sums of the legs, whatever the size of the file.

mod blocks;
mod columnar;
mod layout;
mod plain_row;
mod row;
mod shard;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use super::Source;
use crate::error::{Error, Result};
use crate::indices::{CycleGvs, TrialScoring};
use crate::leg::{LegKey, CONDITION_COLUMN};
use crate::normative::NormativeSet;
use crate::variable::Column;

use crate::ingest::shared;
use blocks::read_file;
use layout::FileCtx;
use shard::Shard;

/// Number of samples of the normalised cycle: 0, 1, …, 100 %.
pub const GRID_LEN: usize = 101;

/// The identifying and timing columns every kinematics file must have.
pub const KEY_COLUMNS: [&str; 6] = Column::KEY_COLUMNS;

/// Largest plausible magnitude of a joint or segment angle, deg.
pub const MAX_ANGLE_DEG: f64 = 180.0;

/// Bytes read from a file at a time (a block grows only if one trial is larger).
pub const BLOCK_BYTES: usize = 32 << 20;

/// Below this many bytes a block is parsed on one thread.
const PARALLEL_MIN_BYTES: usize = 1 << 20;

/// Pieces of a block per thread, and shards of the legs per thread: work stealing
/// then evens out threads that run at different speeds.
const PIECES_PER_THREAD: usize = 4;
const SHARDS_PER_THREAD: usize = 4;

/// Two `cycle_pct` (or `foot_off_pct`) values closer than this are the same, %.
const PCT_EPS: f64 = 1e-9;

/// The curve of a column a leg has no value for.
static NAN_CURVE: [f64; GRID_LEN] = [f64::NAN; GRID_LEN];

// A leg's columns are a bit set over `Column::EVERY`.
const _: () = assert!(Column::EVERY.len() <= 64);

/// The plausible range of an input column's values, and the limit as docs/formats.md
/// states it; `None`: not range-checked (kinetics).
pub fn plausible_range(column: Column) -> Option<(f64, f64)> {
    // Every angle column, the optional planes included; kinetics are not checked.
    (column.quantity() == gait_core::Quantity::Angle).then_some((-MAX_ANGLE_DEG, MAX_ANGLE_DEG))
}

/// How to read: whether to keep the SD over trials (the patient report's bands; it
/// doubles the memory of the running sums) and on how many threads.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    trial_sd: bool,
    trial_curves: bool,
    trial_scores: Option<Arc<TrialScoring>>,
    threads: Option<usize>,
    block_bytes: usize,
    cancel: Option<Arc<AtomicBool>>,
}

impl Default for ReadOptions {
    /// The SD over trials kept, each cycle scored against the shipped normative set at
    /// its default speed ([`TrialScoring::shipped`]), one thread per core.
    fn default() -> Self {
        ReadOptions {
            trial_sd: true,
            trial_curves: false,
            trial_scores: TrialScoring::shipped(),
            threads: None,
            block_bytes: BLOCK_BYTES,
            cancel: None,
        }
    }
}

impl ReadOptions {
    /// Do not keep the SD over trials ([`LegCurves::column_sd`] is then `None`).
    pub fn without_trial_sd(mut self) -> Self {
        self.trial_sd = false;
        self
    }

    /// Also keep each trial's resampled curves ([`LegCurves::trial_curves`]: the
    /// patient page's overlay of the trials; memory grows with the number of trials).
    pub fn with_trial_curves(mut self) -> Self {
        self.trial_curves = true;
        self
    }

    /// Score each cycle (trial) against `set` as it is read: its nine GVS, kept per
    /// leg ([`LegCurves::trial_scores`]; 9 numbers a trial), from which
    /// [`crate::indices::LegScores::compute`] gives the leg's per-cycle GVS and GPS
    /// against that set. Default: the shipped set at its default speed.
    pub fn with_trial_scores(mut self, set: &NormativeSet) -> Self {
        self.trial_scores = Some(Arc::new(TrialScoring::new(set)));
        self
    }

    /// Parse on `n` threads (at least 1); default: the cores available.
    pub fn threads(mut self, n: usize) -> Self {
        self.threads = Some(n.max(1));
        self
    }

    /// Read `n` bytes at a time (default [`BLOCK_BYTES`]; at least 64). Results do not
    /// depend on it; tests use small blocks to cross many block and thread boundaries.
    pub fn block_bytes(mut self, n: usize) -> Self {
        self.block_bytes = n.max(64);
        self
    }

    /// Stop at the next block once `flag` is set (another read the caller runs beside
    /// this one has failed, so this one's result will not be used): the read then ends
    /// with an error saying so.
    pub fn cancelled_by(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    fn thread_count(&self) -> usize {
        self.threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .clamp(1, 64)
    }
}

/// Where a leg's first sample is, for error messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceRow {
    /// The file.
    pub path: PathBuf,
    /// Spreadsheet row (header = 1).
    pub row: usize,
}

/// The slot of column index `idx` in a bit set's dense storage.
fn slot(mask: u64, idx: usize) -> Option<usize> {
    (mask >> idx & 1 == 1).then(|| (mask & ((1u64 << idx) - 1)).count_ones() as usize)
}

/// One leg's trial-averaged curves on the 0..100 % grid.
#[derive(Debug, Clone)]
pub struct LegCurves {
    key: LegKey,
    trials: usize,
    foot_off_pct: f64,
    /// The columns the leg's files have (bit = [`Column::index`]).
    present: u64,
    /// Per present column (ascending index), [`GRID_LEN`] samples; NaN where every
    /// trial's value is empty.
    values: Vec<[f64; GRID_LEN]>,
    /// Per present column, the sample SD over the trials (n − 1); NaN where fewer than
    /// two trials have a value. `None` when read without it.
    sd: Option<Vec<[f64; GRID_LEN]>>,
    /// SD of the trials' `foot_off_pct` (n − 1); NaN with one trial.
    foot_off_sd: f64,
    source: SourceRow,
    /// Each trial's curves, in file order, when read with them.
    trial_curves: Option<Vec<TrialCurves>>,
    /// Each trial's nine GVS and the set they are against, when read scored.
    trial_scores: Option<(Arc<TrialScoring>, Vec<CycleGvs>)>,
}

/// One trial of a leg resampled onto the 0..100 % grid (kept when the kinematics are
/// read [`ReadOptions::with_trial_curves`]).
#[derive(Debug, Clone)]
pub struct TrialCurves {
    trial: String,
    foot_off_pct: f64,
    present: u64,
    values: Vec<[f64; GRID_LEN]>,
}

impl TrialCurves {
    /// The trial's id (the table's `trial`).
    pub fn trial(&self) -> &str {
        &self.trial
    }

    /// The trial's toe-off, % of cycle.
    pub fn foot_off_pct(&self) -> f64 {
        self.foot_off_pct
    }

    /// The trial's curve of an input column, NaN where empty or absent.
    pub fn column(&self, column: Column) -> &[f64; GRID_LEN] {
        slot(self.present, column.index()).map_or(&NAN_CURVE, |s| &self.values[s])
    }
}

impl LegCurves {
    /// The leg.
    pub fn key(&self) -> &LegKey {
        &self.key
    }

    /// How many trials were averaged.
    pub fn trials(&self) -> usize {
        self.trials
    }

    /// Mean toe-off over the leg's trials, % of cycle (not rounded).
    pub fn foot_off_pct(&self) -> f64 {
        self.foot_off_pct
    }

    /// The trial-averaged curve of an input column (input signs), NaN where missing
    /// (empty in every trial, or a column the leg's files do not have).
    pub fn column(&self, column: Column) -> &[f64; GRID_LEN] {
        slot(self.present, column.index()).map_or(&NAN_CURVE, |s| &self.values[s])
    }

    /// The sample SD over the trials of an input column at each sample (n − 1
    /// denominator), NaN where fewer than two trials have a value; `None` when the
    /// kinematics were read without SDs ([`ReadOptions::without_trial_sd`]).
    pub fn column_sd(&self, column: Column) -> Option<&[f64; GRID_LEN]> {
        let sd = self.sd.as_ref()?;
        Some(slot(self.present, column.index()).map_or(&NAN_CURVE, |s| &sd[s]))
    }

    /// SD of the trials' toe-off, % of cycle (n − 1); NaN with one trial.
    pub fn foot_off_sd(&self) -> f64 {
        self.foot_off_sd
    }

    /// File and row of the leg's first sample.
    pub fn source(&self) -> &SourceRow {
        &self.source
    }

    /// Each trial's curves, in file order; `None` unless read
    /// [`ReadOptions::with_trial_curves`].
    pub fn trial_curves(&self) -> Option<&[TrialCurves]> {
        self.trial_curves.as_deref()
    }

    /// Each trial's nine GVS (file order) and the scoring they are against; `None`
    /// when read without ([`ReadOptions::with_trial_scores`]).
    pub fn trial_scores(&self) -> Option<(&TrialScoring, &[CycleGvs])> {
        self.trial_scores
            .as_ref()
            .map(|(s, g)| (s.as_ref(), g.as_slice()))
    }
}

/// Every leg's curves, by leg.
#[derive(Debug, Clone, Default)]
pub struct Kinematics {
    files: Vec<PathBuf>,
    legs: BTreeMap<LegKey, LegCurves>,
    columns: Vec<Column>,
    has_condition: bool,
}

impl Kinematics {
    /// Reads one or more kinematics files with the SD over trials
    /// ([`Kinematics::read_with`] and [`ReadOptions::default`]).
    pub fn read(paths: &[PathBuf]) -> Result<Kinematics> {
        Kinematics::read_with(paths, &ReadOptions::default())
    }

    /// Reads one or more kinematics files. A trial is identified by its leg
    /// (patient_id, side, visit_date[, condition]) and its `trial`; its rows are
    /// consecutive; trials of one leg may be spread over files. Every known column the
    /// header has is read.
    ///
    /// The same trial twice (in two files, or again further down one file), or the
    /// same file given twice, is an error naming both places; so is a `condition`
    /// column in some files and not in others.
    pub fn read_with(paths: &[PathBuf], options: &ReadOptions) -> Result<Kinematics> {
        let sources: Vec<Source<'_>> = paths.iter().map(|p| Source::Path(p)).collect();
        Kinematics::read_sources(&sources, options)
    }

    /// [`read_with`](Self::read_with) from files or bytes ([`Source`]): errors name a
    /// source of bytes by its given name where they would name the file, and so does
    /// [`files`](Self::files). Two sources of one name are the same file given twice.
    pub fn read_sources(sources: &[Source<'_>], options: &ReadOptions) -> Result<Kinematics> {
        let paths: Vec<PathBuf> = sources.iter().map(|s| s.name().to_path_buf()).collect();
        let paths = paths.as_slice();
        let threads = options.thread_count();
        // The worker threads of the whole read; without them (one thread, or a pool
        // the system refuses) everything runs on this one.
        let pool = (threads > 1)
            .then(|| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .ok()
            })
            .flatten();
        let threads = if pool.is_some() { threads } else { 1 };
        // Several shards per thread: a thread that runs slower takes fewer.
        let shard_count = if threads > 1 {
            threads * SHARDS_PER_THREAD
        } else {
            1
        };
        let mut shards: Vec<Shard> = (0..shard_count).map(|_| Shard::default()).collect();
        let mut columns = Vec::new();
        let mut condition: Option<(bool, &Path)> = None;
        for (i, path) in paths.iter().enumerate() {
            let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
                (Ok(x), Ok(y)) => x == y,
                _ => a == b,
            };
            if let Some(first) = paths[..i].iter().find(|p| same(p, path)) {
                return Err(Error::file(
                    path,
                    format!(
                        "this kinematics file is given twice (also as {})",
                        first.display()
                    ),
                ));
            }
            let ctx = FileCtx {
                path,
                source: sources[i],
                paths,
                file: i,
                trial_sd: options.trial_sd,
                trial_curves: options.trial_curves,
                trial_scores: options.trial_scores.as_ref(),
                threads,
                block: options.block_bytes,
                pool: pool.as_ref(),
                cancel: options.cancel.as_deref(),
            };
            let (present, has_condition) = read_file(&ctx, &mut shards)?;
            match condition {
                None => condition = Some((has_condition, path)),
                Some((had, first)) if had != has_condition => {
                    let (with, without) = if had {
                        (first, path.as_path())
                    } else {
                        (path.as_path(), first)
                    };
                    return Err(Error::Input {
                        path: without.to_path_buf(),
                        row: Some(1),
                        column: Some(CONDITION_COLUMN.into()),
                        value: None,
                        reason: format!(
                            "this file has no `condition` column but {} has one: give every kinematics file the column, or none",
                            with.display()
                        ),
                    });
                }
                Some(_) => {}
            }
            for c in present {
                if !columns.contains(&c) {
                    columns.push(c);
                }
            }
        }
        columns.sort();
        // Each shard's legs finished on its own thread, then ordered by key.
        // Sorted by key on the shards' threads: the map below is then built from
        // sorted runs (merged, not sorted, on this one).
        let finish = |shard: Shard| -> Vec<(LegKey, LegCurves)> {
            let mut legs: Vec<(LegKey, LegCurves)> = shard
                .legs
                .into_iter()
                .map(|(key, acc)| {
                    let curves = acc.finish(key.clone(), paths);
                    (key, curves)
                })
                .collect();
            legs.sort_unstable_by(|a, b| a.0.cmp(&b.0));
            legs
        };
        let finished = shared(pool.as_ref(), shards, finish);
        // The workers are done: let them go now, not spin beside the rest of the run.
        drop(pool);
        let legs: BTreeMap<LegKey, LegCurves> = finished.into_iter().flatten().collect();
        Ok(Kinematics {
            files: paths.to_vec(),
            legs,
            columns,
            has_condition: condition.is_some_and(|(c, _)| c),
        })
    }

    /// Whether the files have a `condition` column (then every leg key carries one).
    pub fn has_condition(&self) -> bool {
        self.has_condition
    }

    /// Expands file names and glob patterns (`trials/*.csv`) into a sorted list of
    /// files; a pattern that matches nothing is an error.
    pub fn expand(patterns: &[String]) -> Result<Vec<PathBuf>> {
        let mut out = Vec::new();
        for pattern in patterns {
            if !pattern.contains(['*', '?', '[']) {
                out.push(PathBuf::from(pattern));
                continue;
            }
            let entries = glob::glob(pattern).map_err(|e| Error::Input {
                path: PathBuf::from(pattern),
                row: None,
                column: None,
                value: Some(pattern.clone()),
                reason: format!("invalid glob pattern: {e}"),
            })?;
            let mut matched: Vec<PathBuf> = entries
                .filter_map(|e| e.ok())
                .filter(|p| p.is_file())
                .collect();
            if matched.is_empty() {
                return Err(Error::file(
                    Path::new(pattern),
                    "the pattern matches no file",
                ));
            }
            matched.sort();
            out.append(&mut matched);
        }
        Ok(out)
    }

    /// The files read.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// The columns present in at least one file.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Every leg, ordered by key.
    pub fn legs(&self) -> impl Iterator<Item = &LegCurves> {
        self.legs.values()
    }

    /// One leg.
    pub fn get(&self, key: &LegKey) -> Option<&LegCurves> {
        self.legs.get(key)
    }

    /// Number of legs.
    pub fn len(&self) -> usize {
        self.legs.len()
    }

    /// Whether no leg was read.
    pub fn is_empty(&self) -> bool {
        self.legs.is_empty()
    }
}

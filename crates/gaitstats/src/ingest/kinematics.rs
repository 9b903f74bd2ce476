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

use std::borrow::Cow;
use std::collections::{BTreeMap, HashMap};
use std::hash::{Hash, Hasher};
use std::io::Read;
use std::path::{Path, PathBuf};

use chrono::NaiveDate;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::text::{
    self, complete_prefix, is_blank, line_before, parse_f64, plain_digits, split, Lines,
};
use super::{
    check_visit, field_count_error, latest_visit, parse_header, require_column, split_error,
};
use crate::error::{Error, Result};
use crate::leg::{parse_date, LegKey, Side, CONDITION_COLUMN};
use crate::variable::Column;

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
    threads: Option<usize>,
    block_bytes: usize,
    cancel: Option<Arc<AtomicBool>>,
}

impl Default for ReadOptions {
    /// The SD over trials kept, one thread per core.
    fn default() -> Self {
        ReadOptions {
            trial_sd: true,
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
}

impl LegCurves {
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
                paths,
                file: i,
                trial_sd: options.trial_sd,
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

/// What every step of reading one file needs.
struct FileCtx<'a> {
    path: &'a Path,
    /// Every file of the read.
    paths: &'a [PathBuf],
    /// Index of the file in the list read.
    file: usize,
    trial_sd: bool,
    threads: usize,
    block: usize,
    /// The read's worker threads (`None`: one thread).
    pool: Option<&'a rayon::ThreadPool>,
    /// Set when the read is to stop ([`ReadOptions::cancelled_by`]).
    cancel: Option<&'a AtomicBool>,
}

/// Where the columns of one file are.
struct Layout {
    header: Vec<String>,
    patient: usize,
    side: usize,
    visit: usize,
    trial: usize,
    condition: Option<usize>,
    cycle: usize,
    foot_off: usize,
    /// The value columns the file has, ascending [`Column::index`], with their field.
    values: Vec<(Column, usize)>,
    mask: u64,
    latest: NaiveDate,
}

impl Layout {
    fn new(path: &Path, header: Vec<String>) -> Result<Layout> {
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

    fn key_fields(&self) -> impl Iterator<Item = usize> + '_ {
        [self.patient, self.side, self.visit, self.trial]
            .into_iter()
            .chain(self.condition)
    }

    /// Whether two split rows name the same trial, compared as written (trimmed; the
    /// side in either case).
    fn same_trial(&self, a: &[Cow<[u8]>], b: &[Cow<[u8]>]) -> bool {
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

/// The legs whose key hashes to one shard, with their running sums.
#[derive(Default)]
struct Shard {
    legs: HashMap<LegKey, LegAcc>,
}

/// A leg's running sums over its trials.
struct LegAcc {
    /// The columns with a slot (bit = [`Column::index`]).
    mask: u64,
    sum: Vec<[f64; GRID_LEN]>,
    count: Vec<[u16; GRID_LEN]>,
    /// Welford's running mean and sum of squared deviations, for the SD over trials.
    welford: Option<Vec<[[f64; GRID_LEN]; 2]>>,
    trials: usize,
    foot_off_sum: f64,
    foot_off: Vec<f64>,
    /// File index and first row of the leg's first sample.
    source: (usize, usize),
    /// Every trial added: its id, file index and first row.
    ids: Vec<(String, usize, usize)>,
}

impl LegAcc {
    fn new(source: (usize, usize), trial_sd: bool) -> Self {
        LegAcc {
            mask: 0,
            sum: Vec::new(),
            count: Vec::new(),
            welford: trial_sd.then(Vec::new),
            trials: 0,
            foot_off_sum: 0.0,
            foot_off: Vec::new(),
            source,
            ids: Vec::new(),
        }
    }

    /// Adds one resampled trial (after the checks of [`Shard::add`]).
    fn add(&mut self, t: &TrialOut) {
        if self.mask == 0 {
            // Exactly one slot per column: growth by doubling would leave 16 slots for
            // 11 columns, 40 % more memory per leg.
            let n = t.mask.count_ones() as usize;
            self.sum.reserve_exact(n);
            self.count.reserve_exact(n);
            if let Some(w) = &mut self.welford {
                w.reserve_exact(n);
            }
        }
        self.trials += 1;
        self.foot_off_sum += t.foot_off;
        self.foot_off.push(t.foot_off);
        let mut bits = t.mask;
        let mut j = 0;
        while bits != 0 {
            let idx = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let s = match slot(self.mask, idx) {
                Some(s) => s,
                None => {
                    self.mask |= 1 << idx;
                    let s = slot(self.mask, idx).expect("bit just set");
                    self.sum.insert(s, [0.0; GRID_LEN]);
                    self.count.insert(s, [0; GRID_LEN]);
                    if let Some(w) = &mut self.welford {
                        w.insert(s, [[0.0; GRID_LEN]; 2]);
                    }
                    s
                }
            };
            let curve = &t.curves[j];
            j += 1;
            let (sum, count) = (&mut self.sum[s], &mut self.count[s]);
            match &mut self.welford {
                None => {
                    // Without a branch (vectorised): a missing sample adds +0, which
                    // leaves every sum as it is (a sum from +0 is never -0).
                    for k in 0..GRID_LEN {
                        let v = curve[k];
                        let finite = v.is_finite();
                        sum[k] += if finite { v } else { 0.0 };
                        count[k] += u16::from(finite);
                    }
                }
                Some(w) => {
                    let [mean, m2] = &mut w[s];
                    for k in 0..GRID_LEN {
                        let v = curve[k];
                        if v.is_finite() {
                            sum[k] += v;
                            count[k] += 1;
                            let d = v - mean[k];
                            mean[k] += d / f64::from(count[k]);
                            m2[k] += d * (v - mean[k]);
                        }
                    }
                }
            }
        }
    }

    fn finish(self, key: LegKey, paths: &[PathBuf]) -> LegCurves {
        let mut values = self.sum;
        for (v, n) in values.iter_mut().zip(&self.count) {
            for k in 0..GRID_LEN {
                v[k] = if n[k] > 0 {
                    v[k] / f64::from(n[k])
                } else {
                    f64::NAN
                };
            }
        }
        let sd = self.welford.map(|w| {
            w.iter()
                .zip(&self.count)
                .map(|([_, m2], n)| {
                    let mut v = [f64::NAN; GRID_LEN];
                    for k in 0..GRID_LEN {
                        if n[k] > 1 {
                            v[k] = (m2[k] / f64::from(n[k] - 1)).sqrt();
                        }
                    }
                    v
                })
                .collect()
        });
        let foot_off_pct = self.foot_off_sum / self.trials as f64;
        let foot_off_sd = if self.trials > 1 {
            let ss: f64 = self
                .foot_off
                .iter()
                .map(|f| (f - foot_off_pct) * (f - foot_off_pct))
                .sum();
            (ss / (self.trials - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        LegCurves {
            key,
            trials: self.trials,
            foot_off_pct,
            present: self.mask,
            values,
            sd,
            foot_off_sd,
            source: SourceRow {
                path: paths[self.source.0].clone(),
                row: self.source.1,
            },
        }
    }
}

impl Shard {
    /// Adds a trial to its leg, unless the leg has that trial already.
    fn add(&mut self, ctx: &FileCtx, t: &TrialOut) -> Result<()> {
        // One lookup for a leg already seen (the key is cloned only for a new leg).
        if !self.legs.contains_key(&t.key) {
            self.legs
                .insert(t.key.clone(), LegAcc::new((ctx.file, t.row), ctx.trial_sd));
        }
        let acc = self.legs.get_mut(&t.key).expect("inserted above");
        if let Some((_, file, row)) = acc.ids.iter().find(|(id, _, _)| *id == t.trial) {
            let reason = if *file == ctx.file {
                format!(
                    "trial `{}` of leg {} appears again here, after rows of other trials (its rows began on row {row}): the rows of one trial must be consecutive",
                    t.trial, t.key
                )
            } else {
                format!(
                    "trial `{}` of leg {} is also in {} (row {row}): a trial may be in one file only",
                    t.trial,
                    t.key,
                    ctx.paths[*file].display()
                )
            };
            return Err(Error::cell(ctx.path, t.row, "trial", &t.trial, reason));
        }
        if acc.trials >= usize::from(u16::MAX) {
            return Err(Error::cell(
                ctx.path,
                t.row,
                "trial",
                &t.trial,
                format!("leg {} has more than {} trials", t.key, u16::MAX),
            ));
        }
        acc.ids.push((t.trial.clone(), ctx.file, t.row));
        acc.add(t);
        Ok(())
    }
}

/// One validated trial resampled onto the grid.
struct TrialOut {
    shard: usize,
    key: LegKey,
    trial: String,
    /// Spreadsheet row of its first sample.
    row: usize,
    foot_off: f64,
    /// Its file's value columns; `curves` has one per bit, ascending.
    mask: u64,
    curves: Vec<[f64; GRID_LEN]>,
}

/// Reads `len` more bytes (or to the end of the file) onto `buf`; whether the file
/// ended.
fn fill(ctx: &FileCtx, file: &mut std::fs::File, buf: &mut Vec<u8>, len: usize) -> Result<bool> {
    let want = len as u64;
    let got = file
        .by_ref()
        .take(want)
        .read_to_end(buf)
        .map_err(|source| Error::Io {
            path: ctx.path.to_path_buf(),
            source,
        })?;
    Ok((got as u64) < want)
}

/// The bytes of a file, a window of blocks at a time: a memory map of a regular
/// file (no copy; the pages of the blocks read are handed back, so the memory held is
/// about one block whatever the file's size), else (a pipe, a special file, or a
/// file that cannot be mapped) blocks read into a buffer.
enum Blocks {
    Mapped {
        map: memmap2::Mmap,
        /// The window is `map[base..limit]`.
        base: usize,
        limit: usize,
        /// The pages before this offset have been handed back.
        released: usize,
        block: usize,
    },
    Read {
        file: std::fs::File,
        buf: Vec<u8>,
        eof: bool,
        block: usize,
    },
}

impl Blocks {
    fn open(ctx: &FileCtx) -> Result<Blocks> {
        let io = |source| Error::Io {
            path: ctx.path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(ctx.path).map_err(io)?;
        let regular = file.metadata().map_err(io)?.is_file();
        if regular {
            // SAFETY: the map is only read, through `&[u8]`. A file changed by another
            // program while it is read may give torn rows (reported as bad rows) and
            // one truncated meanwhile ends the process with SIGBUS, as for any
            // memory-mapped reader; gait exports are written once and then read.
            if let Ok(map) = unsafe { memmap2::Mmap::map(&file) } {
                let _ = map.advise(memmap2::Advice::Sequential);
                return Ok(Blocks::Mapped {
                    limit: ctx.block.min(map.len()),
                    map,
                    base: 0,
                    released: 0,
                    block: ctx.block,
                });
            }
        }
        let mut blocks = Blocks::Read {
            file,
            buf: Vec::new(),
            eof: false,
            block: ctx.block,
        };
        blocks.more(ctx)?;
        Ok(blocks)
    }

    /// The bytes of the window.
    fn buf(&self) -> &[u8] {
        match self {
            Blocks::Mapped {
                map, base, limit, ..
            } => &map[*base..*limit],
            Blocks::Read { buf, .. } => buf,
        }
    }

    /// Whether the window reaches the end of the file.
    fn eof(&self) -> bool {
        match self {
            Blocks::Mapped { map, limit, .. } => *limit == map.len(),
            Blocks::Read { eof, .. } => *eof,
        }
    }

    /// Widens the window by one block.
    fn more(&mut self, ctx: &FileCtx) -> Result<()> {
        match self {
            Blocks::Mapped {
                map, limit, block, ..
            } => *limit = limit.saturating_add(*block).min(map.len()),
            Blocks::Read {
                file,
                buf,
                eof,
                block,
            } => *eof = fill(ctx, file, buf, *block)?,
        }
        Ok(())
    }

    /// Drops the first `n` bytes of the window and moves on by one block.
    fn consume(&mut self, ctx: &FileCtx, n: usize) -> Result<()> {
        match self {
            Blocks::Mapped {
                map,
                base,
                limit,
                released,
                block,
            } => {
                *base += n;
                *limit = base.saturating_add(*block).min(map.len()).max(*limit);
                // Hand back the whole pages read (they stay in the page cache; only
                // this process's hold on them goes).
                const PAGE: usize = 4096;
                let upto = *base / PAGE * PAGE;
                if upto > *released {
                    // SAFETY: the pages before `base` are never read again (every
                    // slice into them has been dropped: the window starts at `base`).
                    // Should the advice fail, the memory is only held longer.
                    let _ = unsafe {
                        map.unchecked_advise_range(
                            memmap2::UncheckedAdvice::DontNeed,
                            *released,
                            upto - *released,
                        )
                    };
                    *released = upto;
                }
            }
            Blocks::Read {
                file,
                buf,
                eof,
                block,
            } => {
                buf.drain(..n);
                *eof = fill(ctx, file, buf, *block)?;
            }
        }
        Ok(())
    }
}

/// Reads one file into the shards; returns the value columns present and whether the
/// file has a `condition` column.
fn read_file(ctx: &FileCtx, shards: &mut [Shard]) -> Result<(Vec<Column>, bool)> {
    let path = ctx.path;
    let mut blocks = Blocks::open(ctx)?;
    while !blocks.eof() && complete_prefix(blocks.buf()) == 0 {
        blocks.more(ctx)?;
    }
    let mut lines = Lines::new(blocks.buf());
    let header = parse_header(path, lines.next())?;
    let mut start = lines.offset();
    let layout = Layout::new(path, header)?;
    let has_condition = layout.condition.is_some();
    let present: Vec<Column> = layout.values.iter().map(|(c, _)| *c).collect();

    let mut row0 = 2;
    let mut trials = 0usize;
    loop {
        if ctx.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(Error::file(path, "the read was cancelled"));
        }
        let eof = blocks.eof();
        let buf = blocks.buf();
        let cut = if eof {
            buf.len()
        } else {
            let complete = start + complete_prefix(&buf[start..]);
            if complete == start {
                start
            } else {
                trial_start(buf, start, complete, &layout)
            }
        };
        if cut == start && !eof {
            // One trial fills the block: read more.
            blocks.more(ctx)?;
            continue;
        }
        let region = &buf[start..cut];
        let (n, lines) = parse_block(ctx, &layout, region, row0, shards)?;
        trials += n;
        if eof {
            break;
        }
        row0 += lines;
        blocks.consume(ctx, cut)?;
        start = 0;
    }
    if trials == 0 {
        return Err(Error::file(path, "the file has a header but no data rows"));
    }
    Ok((present, has_condition))
}

/// The start of the line at or after `pos` (`pos` itself when a line starts there).
fn next_line_start(buf: &[u8], pos: usize) -> usize {
    if pos == 0 || pos >= buf.len() {
        return pos.min(buf.len());
    }
    if buf[pos - 1] == b'\n' || (buf[pos - 1] == b'\r' && buf[pos] != b'\n') {
        return pos;
    }
    match memchr::memchr2(b'\n', b'\r', &buf[pos..]) {
        Some(j) => {
            let p = pos + j;
            if buf[p] == b'\r' && buf.get(p + 1) == Some(&b'\n') {
                p + 2
            } else {
                p + 1
            }
        }
        None => buf.len(),
    }
}

/// Within `buf[lo..end]` (`end` a line start), the start of the run of lines of the
/// trial of the last non-blank line before `end`; blank lines go with the run. A line
/// that cannot be split ends the run (it is reported where it is parsed).
fn trial_start(buf: &[u8], lo: usize, end: usize, layout: &Layout) -> usize {
    let width = layout.header.len();
    let mut last: Vec<Cow<[u8]>> = Vec::with_capacity(width);
    let mut here: Vec<Cow<[u8]>> = Vec::with_capacity(width);
    let mut pos = end;
    let mut have_last = false;
    while pos > lo {
        let (s, line) = line_before(buf, pos);
        let s = s.max(lo);
        if is_blank(line) {
            pos = s;
            continue;
        }
        if !have_last {
            if split(line, &mut last).is_err() || last.len() != width {
                return s;
            }
            have_last = true;
        } else if split(line, &mut here).is_err()
            || here.len() != width
            || !layout.same_trial(&last, &here)
        {
            return pos;
        }
        pos = s;
    }
    lo
}

/// Parses one block (whole trials) on the threads and adds its trials to the shards in
/// file order; returns the number of trials and of lines.
fn parse_block(
    ctx: &FileCtx,
    layout: &Layout,
    region: &[u8],
    row0: usize,
    shards: &mut [Shard],
) -> Result<(usize, usize)> {
    let pieces = if ctx.threads > 1 && region.len() >= PARALLEL_MIN_BYTES.min(ctx.block / 8) {
        ctx.threads * PIECES_PER_THREAD
    } else {
        1
    };
    let mut bounds = vec![0usize];
    for k in 1..pieces {
        let target = next_line_start(region, region.len() * k / pieces);
        if target >= region.len() {
            break;
        }
        let s = trial_start(region, *bounds.last().expect("non-empty"), target, layout);
        if s > *bounds.last().expect("non-empty") {
            bounds.push(s);
        }
    }
    bounds.push(region.len());
    // The pieces after the first are parsed with rows counted from 0 (their first
    // rows are known only once the pieces before them are read: counting their lines
    // first was a serial pass over the block); their trials' rows are moved on below,
    // and a piece with an error is read again from its true first row, so that the
    // error names the row of the file.
    let shard_count = shards.len();
    let first_row = |k: usize| if k == 0 { row0 } else { 0 };
    let pieces: Vec<(usize, &[u8])> = bounds
        .windows(2)
        .map(|w| &region[w[0]..w[1]])
        .enumerate()
        .collect();
    let parsed = shared(ctx.pool, pieces, |(k, piece)| {
        parse_piece(ctx, layout, piece, first_row(k), shard_count)
    });
    // Trials up to the first parse error, in file order.
    let mut first_parse_error = None;
    let mut outs: Vec<Vec<TrialOut>> = Vec::with_capacity(parsed.len());
    // The first row of the piece at hand.
    let mut row = row0;
    for (k, (mut trials, read)) in parsed.into_iter().enumerate() {
        match read {
            Ok(lines) => {
                if k > 0 {
                    for t in &mut trials {
                        t.row += row;
                    }
                }
                outs.push(trials);
                row += lines;
            }
            Err(e) => {
                let (trials, e) = if k > 0 {
                    let piece = &region[bounds[k]..bounds[k + 1]];
                    let (trials, read) = parse_piece(ctx, layout, piece, row, shard_count);
                    // The same bytes give the same error again (and an error still,
                    // should they not).
                    (trials, read.err().unwrap_or(e))
                } else {
                    (trials, e)
                };
                outs.push(trials);
                first_parse_error = Some(e);
                break;
            }
        }
    }
    let n: usize = outs.iter().map(Vec::len).sum();
    // Each shard takes its legs' trials in file order (with their place in the file
    // order); the earliest error wins. The trials are freed on the shards' threads as
    // they are added, not on this one after them.
    let mut per_shard: Vec<Vec<((usize, usize), TrialOut)>> =
        (0..shards.len()).map(|_| Vec::new()).collect();
    for (p, trials) in outs.into_iter().enumerate() {
        for (i, t) in trials.into_iter().enumerate() {
            per_shard[t.shard].push(((p, i), t));
        }
    }
    let add_all = |shard: &mut Shard,
                   trials: Vec<((usize, usize), TrialOut)>|
     -> Option<((usize, usize), Error)> {
        for (pos, t) in trials {
            if let Err(e) = shard.add(ctx, &t) {
                return Some((pos, e));
            }
        }
        None
    };
    let work: Vec<_> = shards.iter_mut().zip(per_shard).collect();
    let errors = shared(ctx.pool, work, |(shard, trials)| add_all(shard, trials));
    if let Some((_, e)) = errors.into_iter().flatten().min_by_key(|(pos, _)| *pos) {
        return Err(e);
    }
    match first_parse_error {
        Some(e) => Err(e),
        None => Ok((n, row - row0)),
    }
}

/// `f` over `items`, results in the items' order: on the read's pool one item per task
/// (work stealing: a slower thread takes fewer), or in turn on this thread without one.
fn shared<T: Send, R: Send>(
    pool: Option<&rayon::ThreadPool>,
    items: Vec<T>,
    f: impl Fn(T) -> R + Sync + Send,
) -> Vec<R> {
    match pool {
        Some(pool) if items.len() > 1 => {
            pool.install(|| items.into_par_iter().with_max_len(1).map(f).collect())
        }
        _ => items.into_iter().map(f).collect(),
    }
}

/// The samples of the trial being read.
struct Samples {
    key: LegKey,
    trial: String,
    shard: usize,
    rows: Vec<usize>,
    /// Byte offset of each sample's line in the piece (to quote its cells in errors).
    offsets: Vec<usize>,
    /// The number of values of a sample.
    width: usize,
    /// The samples in rows of `width`: cycle_pct, foot_off_pct, then the file's value
    /// columns (NaN where empty). One copy per row, where a vector per column took
    /// one push per value.
    data: Vec<f64>,
}

impl Samples {
    fn len(&self) -> usize {
        self.rows.len()
    }

    fn cycle(&self, i: usize) -> f64 {
        self.data[i * self.width]
    }

    fn foot_off(&self, i: usize) -> f64 {
        self.data[i * self.width + 1]
    }

    /// Value column `j` of sample `i`.
    fn value(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.width + 2 + j]
    }
}

/// Parses a cell of a numeric column: a finite number within the column's plausible
/// range; NaN when empty and the column may be empty.
#[inline]
fn number(
    ctx: &FileCtx,
    row: usize,
    name: &str,
    raw: &[u8],
    may_be_empty: bool,
    range: Option<(f64, f64, &str)>,
) -> Result<f64> {
    let t = text::trim(raw);
    if !t.is_empty() {
        if let Some(x) = parse_f64(t) {
            if x.is_finite() && range.is_none_or(|(lo, hi, _)| (lo..=hi).contains(&x)) {
                return Ok(x);
            }
        }
    }
    not_a_number(ctx, row, name, t, may_be_empty, range)
}

/// The slow path of [`number`]: an empty cell, or an error.
#[cold]
fn not_a_number(
    ctx: &FileCtx,
    row: usize,
    name: &str,
    t: &[u8],
    may_be_empty: bool,
    range: Option<(f64, f64, &str)>,
) -> Result<f64> {
    if t.is_empty() {
        return if may_be_empty {
            Ok(f64::NAN)
        } else {
            Err(Error::cell(
                ctx.path,
                row,
                name,
                "",
                "empty cell: this column may never be empty",
            ))
        };
    }
    let shown = text::shown(t);
    Err(match parse_f64(t) {
        None => Error::cell(ctx.path, row, name, &shown, "not a number"),
        Some(x) if !x.is_finite() => {
            Error::cell(ctx.path, row, name, &shown, "not a finite number")
        }
        Some(_) => Error::cell(
            ctx.path,
            row,
            name,
            &shown,
            range.map_or("out of range", |(_, _, why)| why),
        ),
    })
}

/// The shard of a leg.
fn shard_of(key: &LegKey, shards: usize) -> usize {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    key.hash(&mut h);
    (h.finish() % shards as u64) as usize
}

/// Parses, validates and resamples the trials of one piece (whole trials; its first
/// line is spreadsheet row `row0`). Returns the trials up to the first error, and it;
/// without an error, also the number of lines read.
fn parse_piece(
    ctx: &FileCtx,
    layout: &Layout,
    piece: &[u8],
    row0: usize,
    shards: usize,
) -> (Vec<TrialOut>, Result<usize>) {
    let mut out = Vec::new();
    let lines = parse_piece_into(ctx, layout, piece, row0, shards, &mut out);
    (out, lines)
}

fn parse_piece_into(
    ctx: &FileCtx,
    layout: &Layout,
    piece: &[u8],
    row0: usize,
    shards: usize,
    out: &mut Vec<TrialOut>,
) -> Result<usize> {
    let path = ctx.path;
    let width = layout.header.len();
    let angle_why: Vec<Option<(f64, f64, String)>> = layout
        .values
        .iter()
        .map(|(c, _)| {
            plausible_range(*c).map(|(lo, hi)| {
                (
                    lo,
                    hi,
                    format!(
                        "not plausible: {} must lie in {lo}…{hi} deg (docs/formats.md)",
                        c.name()
                    ),
                )
            })
        })
        .collect();
    let may_be_empty: Vec<bool> = layout
        .values
        .iter()
        .map(|(c, _)| c.may_be_empty())
        .collect();
    let mut fields: Vec<Cow<[u8]>> = Vec::with_capacity(width);
    let mut prev: Vec<Vec<u8>> = Vec::new();
    let mut cur: Option<Samples> = None;
    let mut plain = PlainRow::new(layout, &may_be_empty);
    // The key fields of the last row as written, when it had no quote (then a row
    // whose key fields are the same bytes is of the same trial).
    let mut prev_raw: Vec<u8> = Vec::new();
    let mut prev_key: Vec<(usize, usize)> = vec![(0, 0); plain.runs.len()];
    let mut prev_plain = false;
    let mut scratch = vec![0.0; layout.values.len() + 2];
    let mut pos = 0;
    let mut row = row0;
    while pos < piece.len() {
        let offset = pos;
        let r = row;
        row += 1;
        if prev_plain {
            if let Some(end) = plain.parse(&piece[pos..], &prev_raw, &prev_key, &mut scratch) {
                // The same trial as the row before (`prev_plain` implies one is open).
                let s = cur.as_mut().expect("a trial is open");
                s.data.extend_from_slice(&scratch);
                s.rows.push(r);
                s.offsets.push(offset);
                pos += end + terminator_len(&piece[pos + end..]);
                continue;
            }
        }
        let mut lines = Lines::new(&piece[pos..]);
        let line = lines.next().expect("pos < piece.len()");
        pos += lines.offset();
        if is_blank(line) {
            continue;
        }
        split(line, &mut fields).map_err(|e| split_error(path, r, &layout.header, e))?;
        if fields.len() != width {
            return Err(field_count_error(path, r, fields.len(), width));
        }
        let same = cur.is_some()
            && layout.key_fields().all(|i| {
                let (x, y) = (text::trim(&fields[i]), prev[i].as_slice());
                if i == layout.side {
                    x.eq_ignore_ascii_case(y)
                } else {
                    x == y
                }
            });
        prev_plain = false;
        if !same {
            let (key, trial) = parse_key(ctx, layout, r, &fields)?;
            let continues = cur
                .as_ref()
                .is_some_and(|s| s.key == key && s.trial == trial);
            prev.resize(width, Vec::new());
            for (p, f) in prev.iter_mut().zip(&fields) {
                p.clear();
                p.extend_from_slice(text::trim(f));
            }
            if !continues {
                let shard = shard_of(&key, shards);
                let next = match cur.take() {
                    Some(mut done) => {
                        out.push(finish_trial(ctx, layout, piece, &done)?);
                        // Reuse the buffers.
                        done.rows.clear();
                        done.offsets.clear();
                        done.data.clear();
                        done.key = key;
                        done.trial = trial;
                        done.shard = shard;
                        done
                    }
                    None => Samples {
                        key,
                        trial,
                        shard,
                        rows: Vec::with_capacity(GRID_LEN),
                        offsets: Vec::with_capacity(GRID_LEN),
                        width: scratch.len(),
                        data: Vec::with_capacity(GRID_LEN * scratch.len()),
                    },
                };
                cur = Some(next);
            }
        }
        let s = cur.as_mut().expect("a trial is open");
        let cycle = number(
            ctx,
            r,
            "cycle_pct",
            &fields[layout.cycle],
            false,
            Some((0.0, 100.0, "cycle_pct must lie in 0–100")),
        )?;
        let foot_off = number(
            ctx,
            r,
            "foot_off_pct",
            &fields[layout.foot_off],
            false,
            None,
        )?;
        if !(foot_off > 0.0 && foot_off < 100.0) {
            return Err(Error::cell(
                path,
                r,
                "foot_off_pct",
                &text::shown(text::trim(&fields[layout.foot_off])),
                "foot_off_pct must lie strictly between 0 and 100",
            ));
        }
        scratch[0] = cycle;
        scratch[1] = foot_off;
        for (j, (c, i)) in layout.values.iter().enumerate() {
            let range = angle_why[j]
                .as_ref()
                .map(|(lo, hi, why)| (*lo, *hi, why.as_str()));
            scratch[j + 2] = number(ctx, r, c.name(), &fields[*i], may_be_empty[j], range)?;
        }
        s.data.extend_from_slice(&scratch);
        s.rows.push(r);
        s.offsets.push(offset);
        if memchr::memchr(b'"', line).is_none() {
            // Unquoted: every field is a slice of the line as written.
            // Each run of adjacent key fields as one span of the line, its
            // separators included.
            prev_raw.clear();
            for (k, &(first, last)) in plain.runs.iter().enumerate() {
                let at = |f: &[u8]| f.as_ptr() as usize - line.as_ptr() as usize;
                let (a, b) = (at(&fields[first]), at(&fields[last]) + fields[last].len());
                let start = prev_raw.len();
                prev_raw.extend_from_slice(&line[a..b]);
                prev_key[k] = (start, prev_raw.len());
            }
            prev_plain = true;
        }
    }
    if let Some(done) = cur.take() {
        out.push(finish_trial(ctx, layout, piece, &done)?);
    }
    Ok(row - row0)
}

/// The leg and trial id of a row.
fn parse_key(
    ctx: &FileCtx,
    layout: &Layout,
    row: usize,
    fields: &[Cow<[u8]>],
) -> Result<(LegKey, String)> {
    let path = ctx.path;
    let cell = |i: usize| -> Result<&str> {
        let name = layout.header[i].as_str();
        match super::text_cell(path, row, name, &fields[i])? {
            Some(v) => Ok(v),
            None => Err(Error::cell(path, row, name, "", "a value is required")),
        }
    };
    let patient = cell(layout.patient)?;
    let side_text = cell(layout.side)?;
    let visit_text = cell(layout.visit)?;
    let trial = cell(layout.trial)?;
    let condition = layout.condition.map(cell).transpose()?;
    let side = Side::parse(side_text)
        .ok_or_else(|| Error::cell(path, row, "side", side_text, "expected L or R"))?;
    let visit_date = parse_date(visit_text).ok_or_else(|| {
        Error::cell(
            path,
            row,
            "visit_date",
            visit_text,
            "expected an ISO date YYYY-MM-DD",
        )
    })?;
    check_visit(
        path,
        row,
        "visit_date",
        visit_text,
        visit_date,
        layout.latest,
    )?;
    Ok((
        LegKey {
            patient_id: patient.to_owned(),
            side,
            visit_date,
            condition: condition.map(str::to_owned),
        },
        trial.to_owned(),
    ))
}

/// The cell `field` of the line at `offset` of `piece`, as written (trimmed).
fn written(piece: &[u8], offset: usize, field: usize) -> String {
    let line = Lines::new(&piece[offset..]).next().unwrap_or_default();
    let mut fields = Vec::new();
    match split(line, &mut fields) {
        Ok(()) => fields
            .get(field)
            .map(|f| text::shown(text::trim(f)))
            .unwrap_or_default(),
        Err(_) => String::new(),
    }
}

/// Validates one trial's samples and resamples every value column onto 0..100 %.
fn finish_trial(ctx: &FileCtx, layout: &Layout, piece: &[u8], s: &Samples) -> Result<TrialOut> {
    let path = ctx.path;
    let key = &s.key;
    let at = |i: usize| s.cycle(i);
    let cycle_text = |i: usize| written(piece, s.offsets[i], layout.cycle);
    let mut order: Vec<usize> = (0..s.len()).collect();
    if !order.windows(2).all(|w| at(w[0]) <= at(w[1])) {
        order.sort_by(|&a, &b| at(a).total_cmp(&at(b)));
    }
    if let Some(w) = order
        .windows(2)
        .find(|w| (at(w[1]) - at(w[0])).abs() < PCT_EPS)
    {
        let (a, b) = (w[0].min(w[1]), w[0].max(w[1]));
        return Err(Error::cell(
            path,
            s.rows[b],
            "cycle_pct",
            &cycle_text(b),
            format!(
                "duplicate sample: leg {key}, this trial already has cycle_pct {} on row {}",
                cycle_text(a),
                s.rows[a]
            ),
        ));
    }
    let (lo, hi) = (order[0], order[order.len() - 1]);
    if at(lo) > PCT_EPS || at(hi) < 100.0 - PCT_EPS {
        return Err(Error::cell(
            path,
            s.rows[lo],
            "cycle_pct",
            &format!("{}–{}", cycle_text(lo), cycle_text(hi)),
            format!(
                "the trial of leg {key} must span 0 to 100 % of the cycle (and its rows be consecutive)"
            ),
        ));
    }
    let fo = s.foot_off(order[0]);
    if let Some(&r) = order
        .iter()
        .find(|&&r| (s.foot_off(r) - fo).abs() > PCT_EPS)
    {
        return Err(Error::cell(
            path,
            s.rows[r],
            "foot_off_pct",
            &written(piece, s.offsets[r], layout.foot_off),
            format!(
                "foot_off_pct differs within one trial (it is {} on row {} of the trial)",
                written(piece, s.offsets[order[0]], layout.foot_off),
                s.rows[order[0]]
            ),
        ));
    }

    let on_grid = order.len() == GRID_LEN
        && order
            .iter()
            .enumerate()
            .all(|(k, &r)| (at(r) - k as f64).abs() < PCT_EPS);
    // Written in place (an array built and then moved into the Vec is a copy per
    // column); a trial already in order on the grid is copied as it is.
    let identity = on_grid && order.iter().enumerate().all(|(k, &r)| k == r);
    let columns = s.width - 2;
    let mut curves = vec![[f64::NAN; GRID_LEN]; columns];
    if identity {
        // Sample k is grid point k: each column read down the rows.
        for (c, out) in curves.iter_mut().enumerate() {
            let at = 2 + c;
            assert!(at < s.width, "a value column within the row");
            for (o, row) in out.iter_mut().zip(s.data.chunks_exact(s.width)) {
                *o = row[at];
            }
        }
    } else {
        for (c, out) in curves.iter_mut().enumerate() {
            let col = |r: usize| s.value(r, c);
            if on_grid {
                for (k, &r) in order.iter().enumerate() {
                    out[k] = col(r);
                }
                continue;
            }
            let mut j = 0;
            for (k, o) in out.iter_mut().enumerate() {
                let x = k as f64;
                while j + 2 < order.len() && at(order[j + 1]) < x {
                    j += 1;
                }
                let (r0, r1) = (order[j], order[j + 1]);
                let (x0, x1) = (at(r0), at(r1));
                let (y0, y1) = (col(r0), col(r1));
                *o = if (x - x0).abs() < PCT_EPS {
                    y0
                } else if (x - x1).abs() < PCT_EPS {
                    y1
                } else {
                    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
                };
            }
        }
    }
    Ok(TrialOut {
        shard: s.shard,
        key: s.key.clone(),
        trial: s.trial.clone(),
        row: s.rows[0],
        foot_off: fo,
        mask: layout.mask,
        curves,
    })
}

/// Length of the line terminator at the start of `rest` (`\r\n`, `\n`, `\r`; 0 at the
/// end of the buffer), as [`Lines`] steps over it.
#[inline]
fn terminator_len(rest: &[u8]) -> usize {
    match rest {
        [b'\r', b'\n', ..] => 2,
        [] => 0,
        _ => 1,
    }
}

/// What a field of a kinematics row is, for [`PlainRow`].
#[derive(Debug, Clone, Copy)]
enum Role {
    /// A run of adjacent key fields (patient_id, side, visit_date, trial, condition):
    /// the n-th.
    Key(usize),
    /// A column the reader does not use.
    Skip,
    /// A number: its slot in the row read (0 cycle_pct, 1 foot_off_pct, 2.. the value
    /// columns), and whether it may be empty.
    Number { slot: usize, may_be_empty: bool },
}

/// The one-pass reader of a plain row: split, compared and parsed in a single walk
/// over the bytes, for the rows that make up nearly every file. A row qualifies when
/// it has no quote, its key fields are byte for byte those of the row before (same
/// trial), every number is written `-?d*.d*` with 1 to 15 digits and no blank, every
/// value lies in its column's range, and it has exactly the header's field count.
/// Any other row is read by the general path (split, trim, [`parse_f64`], checks),
/// which gives the same values for plain rows and every error message; so this path
/// changes speed only.
struct PlainRow {
    /// The fields in order, a run of adjacent key fields as one step; each with the
    /// index of its (last) field.
    steps: Vec<(Role, usize)>,
    /// The runs of adjacent key fields: first and last field index.
    runs: Vec<(usize, usize)>,
    /// Per slot, the accepted range, both ends included (the open range of
    /// foot_off_pct as its closed equivalent in `f64`s).
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Per slot, the signed digits and the power of ten of the row being read.
    digits: Vec<f64>,
    pow: Vec<f64>,
    /// When the row is one run of key fields and then numbers only (the layout of
    /// every export seen): the numbers' slots and whether each may be empty, read by
    /// [`PlainRow::parse_numbers`] without the per-field dispatch.
    numbers: Option<Vec<(usize, bool)>>,
}

impl PlainRow {
    fn new(layout: &Layout, may_be_empty: &[bool]) -> PlainRow {
        let width = layout.header.len();
        let slots = layout.values.len() + 2;
        let mut roles = vec![Role::Skip; width];
        let (mut lo, mut hi) = (vec![0.0; slots], vec![0.0; slots]);
        roles[layout.cycle] = Role::Number {
            slot: 0,
            may_be_empty: false,
        };
        (lo[0], hi[0]) = (0.0, 100.0);
        roles[layout.foot_off] = Role::Number {
            slot: 1,
            may_be_empty: false,
        };
        // 0 < x < 100 ⟺ smallest positive f64 ≤ x ≤ the f64 below 100.
        (lo[1], hi[1]) = (f64::from_bits(1), f64::from_bits(100f64.to_bits() - 1));
        for (j, (c, i)) in layout.values.iter().enumerate() {
            roles[*i] = Role::Number {
                slot: j + 2,
                may_be_empty: may_be_empty[j],
            };
            (lo[j + 2], hi[j + 2]) =
                plausible_range(*c).unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        }
        let mut runs: Vec<(usize, usize)> = Vec::new();
        let mut key_fields: Vec<usize> = layout.key_fields().collect();
        key_fields.sort_unstable();
        for i in key_fields {
            match runs.last_mut() {
                Some((_, last)) if *last + 1 == i => *last = i,
                _ => runs.push((i, i)),
            }
        }
        let mut steps = Vec::new();
        let mut f = 0;
        while f < width {
            match runs.iter().position(|&(first, _)| first == f) {
                Some(k) => {
                    steps.push((Role::Key(k), runs[k].1));
                    f = runs[k].1 + 1;
                }
                None => {
                    steps.push((roles[f], f));
                    f += 1;
                }
            }
        }
        let numbers = match steps.split_first() {
            Some(((Role::Key(0), _), rest)) if runs.len() == 1 && !rest.is_empty() => rest
                .iter()
                .map(|(role, _)| match role {
                    Role::Number { slot, may_be_empty } => Some((*slot, *may_be_empty)),
                    _ => None,
                })
                .collect(),
            _ => None,
        };
        PlainRow {
            steps,
            runs,
            lo,
            hi,
            digits: vec![0.0; slots],
            pow: vec![1.0; slots],
            numbers,
        }
    }

    /// [`PlainRow::parse`] for a row of one key run and then numbers only.
    #[inline(always)]
    fn parse_numbers(
        &self,
        numbers: &[(usize, bool)],
        rest: &[u8],
        want: &[u8],
        out: &mut [f64],
    ) -> Option<usize> {
        let mut p = want.len();
        if !same_bytes(rest.get(..p)?, want) || rest.get(p) != Some(&b',') {
            return None;
        }
        p += 1;
        let last = numbers.len() - 1;
        for (i, &(slot, may_be_empty)) in numbers.iter().enumerate() {
            let (v, after) = plain_digits(rest, p)?;
            out[slot] = match v {
                Some((d, pow)) => d / pow,
                None if may_be_empty => f64::NAN,
                None => return None,
            };
            p = after;
            // A comma after every number but the last, the line's end after it.
            match rest.get(p) {
                Some(b',') if i < last => p += 1,
                None | Some(b'\n' | b'\r') if i == last => break,
                _ => return None,
            }
        }
        self.in_ranges(out).then_some(p)
    }

    /// Whether every value of the row read lies in its slot's range (NaN, an empty
    /// cell, passes).
    #[inline(always)]
    fn in_ranges(&self, out: &[f64]) -> bool {
        let mut inside = true;
        for ((&v, &lo), &hi) in out.iter().zip(&self.lo).zip(&self.hi) {
            inside &= v.is_nan() | ((v >= lo) & (v <= hi));
        }
        inside
    }

    /// Reads the plain row at the start of `rest` into `out` (by slot; NaN for an
    /// empty cell); returns the length of its line (without terminator), `None` when
    /// the row is not plain. `prev` holds the previous row's runs of key fields,
    /// `prev_key` their spans.
    #[inline]
    fn parse(
        &mut self,
        rest: &[u8],
        prev: &[u8],
        prev_key: &[(usize, usize)],
        out: &mut [f64],
    ) -> Option<usize> {
        if let Some(numbers) = &self.numbers {
            let (a, b) = prev_key[0];
            return self.parse_numbers(numbers, rest, &prev[a..b], out);
        }
        let last = self.steps.last()?.1;
        let mut p = 0;
        let mut end = None;
        for &(role, f) in &self.steps {
            match role {
                Role::Key(k) => {
                    let (a, b) = prev_key[k];
                    let want = &prev[a..b];
                    if !same_bytes(rest.get(p..p + want.len())?, want) {
                        return None;
                    }
                    p += want.len();
                }
                Role::Skip => loop {
                    match rest.get(p) {
                        None | Some(b',' | b'\n' | b'\r') => break,
                        Some(b'"') => return None,
                        Some(_) => p += 1,
                    }
                },
                Role::Number { slot, may_be_empty } => {
                    let (v, after) = plain_digits(rest, p)?;
                    let (d, pow) = match v {
                        Some(v) => v,
                        None if may_be_empty => (f64::NAN, 1.0),
                        None => return None,
                    };
                    self.digits[slot] = d;
                    self.pow[slot] = pow;
                    p = after;
                }
            }
            // The separator after the field, or the line's end after the last.
            match rest.get(p) {
                Some(b',') if f < last => p += 1,
                None | Some(b'\n' | b'\r') if f == last => {
                    end = Some(p);
                    break;
                }
                _ => return None,
            }
        }
        // The divisions of the whole row at once (vectorised; the parse above never
        // waits for one), then the ranges.
        for ((o, &d), &pow) in out.iter_mut().zip(&self.digits).zip(&self.pow) {
            *o = d / pow;
        }
        if self.in_ranges(out) {
            end
        } else {
            None
        }
    }
}

/// Whether two short byte strings of equal length are equal, eight bytes at a time
/// (inline: the key fields are a few bytes, too short to be worth a `memcmp` call).
#[inline(always)]
fn same_bytes(a: &[u8], b: &[u8]) -> bool {
    debug_assert_eq!(a.len(), b.len());
    let mut x = a.chunks_exact(8);
    let mut y = b.chunks_exact(8);
    for (u, v) in x.by_ref().zip(y.by_ref()) {
        if u64::from_le_bytes(u.try_into().expect("8 bytes"))
            != u64::from_le_bytes(v.try_into().expect("8 bytes"))
        {
            return false;
        }
    }
    x.remainder().iter().zip(y.remainder()).all(|(u, v)| u == v)
}

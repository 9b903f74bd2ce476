//! A file read in blocks, each cut at a trial boundary and its pieces parsed in
//! parallel.

use std::borrow::Cow;
use std::io::Read;

use std::sync::atomic::Ordering;

use super::layout::{FileCtx, Layout};
use super::row::parse_piece;
use super::shard::{Shard, TrialOut};
use super::{PARALLEL_MIN_BYTES, PIECES_PER_THREAD};
use crate::error::{Error, Result};
use crate::ingest::text::{complete_prefix, is_blank, line_before, split, Lines};
use crate::ingest::Source;
use crate::ingest::{parse_header, shared};
use crate::variable::Column;

/// Reads `len` more bytes (or to the end of the file) onto `buf`; whether the file
/// ended.
pub(super) fn fill(
    ctx: &FileCtx,
    file: &mut std::fs::File,
    buf: &mut Vec<u8>,
    len: usize,
) -> Result<bool> {
    let want = len as u64;
    if buf.len() as u64 > gait_core::input::limit() {
        return Err(Error::Io {
            path: ctx.path.to_path_buf(),
            source: std::io::Error::other(format!(
                "not a regular file and longer than the limit of {} bytes held at once; \
                 raise it with --max-input-bytes if the input is real",
                gait_core::input::limit()
            )),
        });
    }
    buf.try_reserve(len).map_err(|_| Error::Io {
        path: ctx.path.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::OutOfMemory,
            format!("{len} more bytes do not fit in the memory"),
        ),
    })?;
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
pub(super) enum Blocks<'a> {
    /// Bytes given in memory ([`Source::Bytes`]): the window is `bytes[base..limit]`.
    Slice {
        bytes: &'a [u8],
        base: usize,
        limit: usize,
        block: usize,
    },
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

impl<'a> Blocks<'a> {
    pub(super) fn open(ctx: &FileCtx<'a>) -> Result<Blocks<'a>> {
        if let Source::Bytes { bytes, .. } = ctx.source {
            return Ok(Blocks::Slice {
                bytes,
                base: 0,
                limit: ctx.block.min(bytes.len()),
                block: ctx.block,
            });
        }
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
            #[allow(unsafe_code)]
            let mapped = unsafe { memmap2::Mmap::map(&file) };
            if let Ok(map) = mapped {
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
    pub(super) fn buf(&self) -> &[u8] {
        match self {
            Blocks::Slice {
                bytes, base, limit, ..
            } => &bytes[*base..*limit],
            Blocks::Mapped {
                map, base, limit, ..
            } => &map[*base..*limit],
            Blocks::Read { buf, .. } => buf,
        }
    }

    /// Whether the window reaches the end of the file.
    pub(super) fn eof(&self) -> bool {
        match self {
            Blocks::Slice { bytes, limit, .. } => *limit == bytes.len(),
            Blocks::Mapped { map, limit, .. } => *limit == map.len(),
            Blocks::Read { eof, .. } => *eof,
        }
    }

    /// Widens the window by one block.
    pub(super) fn more(&mut self, ctx: &FileCtx) -> Result<()> {
        match self {
            Blocks::Slice {
                bytes,
                limit,
                block,
                ..
            } => *limit = limit.saturating_add(*block).min(bytes.len()),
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
    pub(super) fn consume(&mut self, ctx: &FileCtx, n: usize) -> Result<()> {
        match self {
            Blocks::Slice {
                bytes,
                base,
                limit,
                block,
            } => {
                *base += n;
                *limit = base.saturating_add(*block).min(bytes.len()).max(*limit);
            }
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
                    #[allow(unsafe_code)]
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
pub(super) fn read_file(ctx: &FileCtx, shards: &mut [Shard]) -> Result<(Vec<Column>, bool)> {
    if let Some(format) = crate::ingest::columnar::Columnar::of(ctx.source) {
        return super::columnar::read_file(ctx, format, shards);
    }
    let path = ctx.path;
    let mut blocks = Blocks::open(ctx)?;
    while !blocks.eof() && complete_prefix(blocks.buf()) == 0 {
        long_line(path, 1, blocks.buf().len())?;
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
            // One trial fills the block: read more (a line without end is an error).
            if complete_prefix(&buf[start..]) == 0 {
                long_line(path, row0, buf.len() - start)?;
            }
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

/// A line of `len` bytes so far at spreadsheet row `row`: an error past
/// `gait_core::input::MAX_LINE`.
fn long_line(path: &std::path::Path, row: usize, len: usize) -> Result<()> {
    if len > gait_core::input::MAX_LINE {
        return Err(Error::Input {
            path: path.to_path_buf(),
            row: Some(row),
            column: None,
            value: None,
            reason: format!(
                "a line longer than {} bytes (no line end in the first {len}): not a table \
                 (a device or a binary file?)",
                gait_core::input::MAX_LINE
            ),
        });
    }
    Ok(())
}

/// The start of the line at or after `pos` (`pos` itself when a line starts there).
pub(super) fn next_line_start(buf: &[u8], pos: usize) -> usize {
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
pub(super) fn trial_start(buf: &[u8], lo: usize, end: usize, layout: &Layout) -> usize {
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
pub(super) fn parse_block(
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
    add_trials(ctx, outs, shards)?;
    match first_parse_error {
        Some(e) => Err(e),
        None => Ok((n, row - row0)),
    }
}

/// Adds trials (pieces of them, in file order) to their shards, each shard on the
/// pool; the earliest error in file order wins.
pub(super) fn add_trials(
    ctx: &FileCtx,
    outs: Vec<Vec<TrialOut>>,
    shards: &mut [Shard],
) -> Result<()> {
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
    match errors.into_iter().flatten().min_by_key(|(pos, _)| *pos) {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

//! A piece of a block parsed into trials: each row's key and numbers, validated,
//! and each trial resampled onto the cycle grid (the fast path for the common
//! layout of plain digits).

use std::borrow::Cow;
use std::hash::{Hash, Hasher};

use super::layout::{FileCtx, Layout};
use super::plain_row::PlainRow;
use super::shard::{Curves, TrialOut};
use super::{plausible_range, GRID_LEN, PCT_EPS};
use crate::error::{Error, Result};
use crate::ingest::text::{self, is_blank, parse_f64, split, Lines};
use crate::ingest::{check_visit, field_count_error, split_error};
use crate::leg::{parse_date, LegKey, Side};

/// The samples of the trial being read.
pub(super) struct Samples {
    pub(super) key: LegKey,
    pub(super) trial: String,
    pub(super) shard: usize,
    pub(super) rows: Vec<usize>,
    /// Byte offset of each sample's line in the piece (to quote its cells in errors).
    pub(super) offsets: Vec<usize>,
    /// The number of values of a sample.
    pub(super) width: usize,
    /// The samples in rows of `width`: cycle_pct, foot_off_pct, then the file's value
    /// columns (NaN where empty). One copy per row, where a vector per column took
    /// one push per value.
    pub(super) data: Vec<f64>,
}

impl Samples {
    pub(super) fn len(&self) -> usize {
        self.rows.len()
    }

    pub(super) fn cycle(&self, i: usize) -> f64 {
        self.data[i * self.width]
    }

    pub(super) fn foot_off(&self, i: usize) -> f64 {
        self.data[i * self.width + 1]
    }

    /// Value column `j` of sample `i`.
    pub(super) fn value(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.width + 2 + j]
    }
}

/// Parses a cell of a numeric column: a finite number within the column's plausible
/// range; NaN when empty and the column may be empty.
#[inline]
pub(super) fn number(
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
pub(super) fn not_a_number(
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
pub(super) fn shard_of(key: &LegKey, shards: usize) -> usize {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    key.hash(&mut h);
    (h.finish() % shards as u64) as usize
}

/// Parses, validates and resamples the trials of one piece (whole trials; its first
/// line is spreadsheet row `row0`). Returns the trials up to the first error, and it;
/// without an error, also the number of lines read.
pub(super) fn parse_piece(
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

pub(super) fn parse_piece_into(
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
                        out.push(finish_trial(
                            ctx,
                            layout,
                            &|i, f| written(piece, done.offsets[i], f),
                            &done,
                        )?);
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
        out.push(finish_trial(
            ctx,
            layout,
            &|i, f| written(piece, done.offsets[i], f),
            &done,
        )?);
    }
    Ok(row - row0)
}

/// The leg and trial id of a row.
pub(super) fn parse_key(
    ctx: &FileCtx,
    layout: &Layout,
    row: usize,
    fields: &[Cow<[u8]>],
) -> Result<(LegKey, String)> {
    let path = ctx.path;
    let cell = |i: usize| -> Result<&str> {
        let name = layout.header[i].as_str();
        match crate::ingest::text_cell(path, row, name, &fields[i])? {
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
pub(super) fn written(piece: &[u8], offset: usize, field: usize) -> String {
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
/// `written(i, field)` is the cell `field` of sample `i` as the file holds it (for
/// the messages).
pub(super) fn finish_trial(
    ctx: &FileCtx,
    layout: &Layout,
    written: &dyn Fn(usize, usize) -> String,
    s: &Samples,
) -> Result<TrialOut> {
    let path = ctx.path;
    let key = &s.key;
    let at = |i: usize| s.cycle(i);
    let cycle_text = |i: usize| written(i, layout.cycle);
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
            &written(r, layout.foot_off),
            format!(
                "foot_off_pct differs within one trial (it is {} on row {} of the trial)",
                written(order[0], layout.foot_off),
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
        curves: Curves::Owned(curves),
    })
}

/// Length of the line terminator at the start of `rest` (`\r\n`, `\n`, `\r`; 0 at the
/// end of the buffer), as [`Lines`] steps over it.
#[inline]
pub(super) fn terminator_len(rest: &[u8]) -> usize {
    match rest {
        [b'\r', b'\n', ..] => 2,
        [] => 0,
        _ => 1,
    }
}

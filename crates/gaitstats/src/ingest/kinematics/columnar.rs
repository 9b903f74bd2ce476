//! The kinematics from a Parquet or Arrow IPC table (the same columns as the CSV):
//! row groups decoded in parallel, a window at a time, then walked in table order
//! trial by trial. Every check is the CSV reader's, in the CSV reader's order, so the
//! same table gives the same first error and the same curves to the bit: a number is
//! the same `f64` whether parsed from its CSV text or stored as a double, and each
//! trial goes through the same resampling ([`finish_trial`]) and the same running sums
//! ([`Shard`]), in the same order. A trial already on the 0..100 grid in order (what
//! the synthesiser and `gaitkit convert` write) is copied column by column without
//! the row-major detour; its checks then pass by construction.

use std::borrow::Cow;
use std::sync::atomic::Ordering;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{
    Date32Type, Decimal128Type, Decimal32Type, Decimal64Type, Float32Type, Float64Type, Int16Type,
    Int32Type, Int64Type, Int8Type, UInt16Type, UInt32Type, UInt64Type, UInt8Type,
};
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch};
use arrow_schema::DataType;

use super::blocks::add_trials;
use super::layout::{FileCtx, Layout};
use super::row::{finish_trial, not_a_number, parse_key, shard_of, Samples};
use super::shard::{Curves, Shard, TrialOut};
use super::{plausible_range, GRID_LEN, PCT_EPS};
use crate::error::{Error, Result};
use crate::ingest::columnar::{self, cell_text, check_cell_type, unsupported, Batches, Columnar};
use crate::leg::LegKey;
use crate::variable::Column;

/// A key column of one batch, compared row to row without building its text.
enum KeyCol {
    /// Dictionary-encoded: the rows' codes and the dictionary.
    Dict {
        codes: Vec<usize>,
        array: ArrayRef,
        values: ArrayRef,
    },
    /// Dictionary-encoded with 32-bit keys (what `convert` writes): the keys as stored.
    Dict32 { array: ArrayRef, values: ArrayRef },
    /// Integers (or dates) by value.
    Ints { ints: Vec<i64>, array: ArrayRef },
    /// Anything else (text) by its text.
    Other(ArrayRef),
}

impl KeyCol {
    fn new(array: &ArrayRef) -> KeyCol {
        if let Some(d) = array.as_dictionary_opt::<Int32Type>() {
            return KeyCol::Dict32 {
                array: Arc::clone(array),
                values: Arc::clone(d.values()),
            };
        }
        if let Some(d) = array.as_any_dictionary_opt() {
            return KeyCol::Dict {
                codes: d.normalized_keys(),
                array: Arc::clone(array),
                values: Arc::clone(d.values()),
            };
        }
        macro_rules! ints {
            ($t:ty) => {
                array
                    .as_primitive_opt::<$t>()
                    .map(|a| a.values().iter().map(|&v| v as i64).collect::<Vec<i64>>())
            };
        }
        let ints = match array.data_type() {
            DataType::Int8 => ints!(Int8Type),
            DataType::Int16 => ints!(Int16Type),
            DataType::Int32 => ints!(Int32Type),
            DataType::Int64 => ints!(Int64Type),
            DataType::UInt8 => ints!(UInt8Type),
            DataType::UInt16 => ints!(UInt16Type),
            DataType::UInt32 => ints!(UInt32Type),
            DataType::Date32 => ints!(Date32Type),
            _ => None,
        };
        match ints {
            Some(ints) => KeyCol::Ints {
                ints,
                array: Arc::clone(array),
            },
            None => KeyCol::Other(Arc::clone(array)),
        }
    }

    fn array(&self) -> &ArrayRef {
        match self {
            KeyCol::Dict { array, .. }
            | KeyCol::Dict32 { array, .. }
            | KeyCol::Ints { array, .. }
            | KeyCol::Other(array) => array,
        }
    }

    /// Whether rows `i` and `j` hold the same cell.
    #[inline]
    fn same(&self, i: usize, j: usize) -> bool {
        let a = self.array();
        if a.null_count() > 0 && (a.is_null(i) || a.is_null(j)) {
            return a.is_null(i) == a.is_null(j);
        }
        match self {
            KeyCol::Dict { codes, .. } => codes[i] == codes[j],
            KeyCol::Dict32 { array, .. } => {
                let k = array.as_dictionary::<Int32Type>().keys().values();
                k[i] == k[j]
            }
            KeyCol::Ints { ints, .. } => ints[i] == ints[j],
            KeyCol::Other(a) => match a.data_type() {
                DataType::Utf8 => {
                    let s = a.as_string::<i32>();
                    s.value(i) == s.value(j)
                }
                _ => cell_text(a.as_ref(), i) == cell_text(a.as_ref(), j),
            },
        }
    }

    /// Sets `change[r]` where row `r` differs from row `r - 1` (r ≥ 1).
    fn changes(&self, change: &mut [bool]) {
        let n = change.len();
        fn mark<T: PartialEq>(v: &[T], change: &mut [bool]) {
            for (c, w) in change[1..].iter_mut().zip(v.windows(2)) {
                *c |= w[0] != w[1];
            }
        }
        if self.array().null_count() == 0 {
            match self {
                KeyCol::Dict { codes, .. } => return mark(&codes[..n], change),
                KeyCol::Dict32 { array, .. } => {
                    let k = array.as_dictionary::<Int32Type>().keys().values();
                    return mark(&k[..n], change);
                }
                KeyCol::Ints { ints, .. } => return mark(&ints[..n], change),
                KeyCol::Other(_) => {}
            }
        }
        for (r, c) in change.iter_mut().enumerate().skip(1) {
            *c |= !self.same(r - 1, r);
        }
    }

    /// The cell's text (`None`: null).
    fn text(&self, i: usize) -> Option<Cow<'_, str>> {
        match self {
            KeyCol::Dict {
                codes,
                array,
                values,
            } => {
                if array.is_null(i) {
                    None
                } else {
                    cell_text(values.as_ref(), codes[i])
                }
            }
            KeyCol::Dict32 { array, values } => {
                if array.is_null(i) {
                    None
                } else {
                    let k = array.as_dictionary::<Int32Type>().keys().value(i);
                    cell_text(values.as_ref(), usize::try_from(k).ok()?)
                }
            }
            KeyCol::Ints { array, .. } | KeyCol::Other(array) => cell_text(array.as_ref(), i),
        }
    }
}

/// A number column as doubles (integers and singles widened exactly as their text
/// would parse).
fn numbers(path: &std::path::Path, name: &str, array: &ArrayRef) -> Result<Float64Array> {
    macro_rules! widen {
        ($t:ty) => {
            array
                .as_primitive::<$t>()
                .unary::<_, Float64Type>(|v| v as f64)
        };
    }
    Ok(match array.data_type() {
        DataType::Float64 => array.as_primitive::<Float64Type>().clone(),
        DataType::Float32 => array
            .as_primitive::<Float32Type>()
            .unary::<_, Float64Type>(f64::from),
        DataType::Int8 => widen!(Int8Type),
        DataType::Int16 => widen!(Int16Type),
        DataType::Int32 => widen!(Int32Type),
        DataType::Int64 => widen!(Int64Type),
        DataType::UInt8 => widen!(UInt8Type),
        DataType::UInt16 => widen!(UInt16Type),
        DataType::UInt32 => widen!(UInt32Type),
        DataType::UInt64 => widen!(UInt64Type),
        // A decimal (what `convert` writes): the double nearest it, as its text parses.
        DataType::Decimal32(_, s) if (0..=9).contains(s) => {
            // Every i32 and 10^s is an exact double: one division each, vectorised.
            let a = array.as_primitive::<Decimal32Type>();
            let power = crate::ingest::text::POW10[*s as usize];
            let values: Vec<f64> = a.values().iter().map(|&v| f64::from(v) / power).collect();
            Float64Array::new(values.into(), a.nulls().cloned())
        }
        DataType::Decimal32(_, s) => {
            let a = array.as_primitive::<Decimal32Type>();
            decimals(a, a.values().iter().map(|&v| i128::from(v)), *s)
        }
        DataType::Decimal64(_, s) => {
            let a = array.as_primitive::<Decimal64Type>();
            decimals(a, a.values().iter().map(|&v| i128::from(v)), *s)
        }
        DataType::Decimal128(_, s) => {
            let a = array.as_primitive::<Decimal128Type>();
            decimals(a, a.values().iter().copied(), *s)
        }
        t => {
            return Err(unsupported(
                path,
                name,
                t,
                "a number (a floating-point or integer column)",
            ))
        }
    })
}

/// A decimal column's values as doubles, with its nulls.
fn decimals(array: &dyn Array, unscaled: impl Iterator<Item = i128>, scale: i8) -> Float64Array {
    Float64Array::new(
        columnar::decimal_values(unscaled, scale).into(),
        array.nulls().cloned(),
    )
}

/// One batch's columns, as the walk reads them, with what can be found out about
/// them column by column before the walk (on the read's threads): where the key
/// changes, and whether every cell passes its check.
pub(super) struct Cols {
    /// Spreadsheet row of the batch's first row.
    first_row: usize,
    len: usize,
    /// The key fields of [`Layout::key_fields`], in its order.
    keys: Vec<KeyCol>,
    cycle: Float64Array,
    foot_off: Float64Array,
    /// [`Layout::values`], in its order.
    values: Vec<Float64Array>,
    /// Whether a value column has an empty cell.
    value_nulls: bool,
    /// The rows (ascending, from 1) whose key cells differ from the row before.
    starts: Vec<usize>,
    /// Whether every cell of the batch passes [`Checks::pass`].
    valid: bool,
}

impl Cols {
    fn new(
        ctx: &FileCtx,
        layout: &Layout,
        checks: &Checks,
        batch: &RecordBatch,
        first_row: usize,
    ) -> Result<Cols> {
        let col = |i: usize| batch.column(i);
        let num = |i: usize| numbers(ctx.path, &layout.header[i], col(i));
        let values: Vec<Float64Array> = layout
            .values
            .iter()
            .map(|(_, i)| num(*i))
            .collect::<Result<_>>()?;
        let mut c = Cols {
            first_row,
            len: batch.num_rows(),
            keys: layout.key_fields().map(|i| KeyCol::new(col(i))).collect(),
            cycle: num(layout.cycle)?,
            foot_off: num(layout.foot_off)?,
            value_nulls: values.iter().any(|v| v.null_count() > 0),
            values,
            starts: Vec::new(),
            valid: false,
        };
        let mut change = vec![false; c.len];
        for k in &c.keys {
            k.changes(&mut change);
        }
        c.starts = (1..c.len).filter(|&r| change[r]).collect();
        c.valid = checks.pass(&c, 0, c.len);
        Ok(c)
    }

    /// The curve of value column `j` over rows `start..start + GRID_LEN` (within the
    /// batch).
    #[inline]
    pub(super) fn curve(&self, j: usize, start: usize) -> &[f64; GRID_LEN] {
        self.values[j].values()[start..start + GRID_LEN]
            .try_into()
            .expect("a span of the grid's length")
    }

    /// The number of value columns.
    pub(super) fn value_columns(&self) -> usize {
        self.values.len()
    }

    fn key_texts(&self, i: usize) -> Vec<Option<String>> {
        self.keys
            .iter()
            .map(|k| k.text(i).map(Cow::into_owned))
            .collect()
    }
}

/// A double's text, where the CSV reader quotes the cell as written.
fn shown(x: f64) -> String {
    x.to_string()
}

/// The trial being walked: its rows as spans of batches.
struct Open {
    key: LegKey,
    trial: String,
    shard: usize,
    spans: Vec<(Arc<Cols>, usize, usize)>,
    /// Spans whose rows have been checked.
    checked: usize,
}

/// The per-column checks of [`super::row::parse_piece_into`], prepared once.
struct Checks {
    ranges: Vec<Option<(f64, f64, String)>>,
    may_be_empty: Vec<bool>,
}

impl Checks {
    fn new(layout: &Layout) -> Checks {
        Checks {
            ranges: layout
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
                .collect(),
            may_be_empty: layout
                .values
                .iter()
                .map(|(c, _)| c.may_be_empty())
                .collect(),
        }
    }

    /// Whether rows `a..b` pass every cell check (fast, column by column).
    fn pass(&self, c: &Cols, a: usize, b: usize) -> bool {
        let no_nulls = |x: &Float64Array| x.null_count() == 0;
        let cyc = &c.cycle.values()[a..b];
        let fo = &c.foot_off.values()[a..b];
        if !(no_nulls(&c.cycle) && no_nulls(&c.foot_off)) {
            return false;
        }
        if !cyc.iter().all(|x| (0.0..=100.0).contains(x))
            || !fo.iter().all(|&x| x > 0.0 && x < 100.0)
        {
            return false;
        }
        for (j, col) in c.values.iter().enumerate() {
            let v = &col.values()[a..b];
            let ok = |x: f64| match &self.ranges[j] {
                Some((lo, hi, _)) => (*lo..=*hi).contains(&x),
                None => x.is_finite(),
            };
            if col.null_count() == 0 {
                if !v.iter().all(|&x| ok(x)) {
                    return false;
                }
            } else if !(a..b).all(|r| {
                if col.is_null(r) {
                    self.may_be_empty[j]
                } else {
                    ok(col.value(r))
                }
            }) {
                return false;
            }
        }
        true
    }

    /// The first failing cell of rows `a..b`, in the CSV reader's order (the row's
    /// cycle_pct, foot_off_pct, then its value columns).
    fn first_error(
        &self,
        ctx: &FileCtx,
        layout: &Layout,
        c: &Cols,
        a: usize,
        b: usize,
    ) -> Result<()> {
        let num = |row: usize,
                   name: &str,
                   col: &Float64Array,
                   r: usize,
                   empty: bool,
                   range: Option<(f64, f64, &str)>|
         -> Result<f64> {
            if col.is_null(r) {
                return not_a_number(ctx, row, name, b"", empty, range);
            }
            let x = col.value(r);
            if x.is_finite() && range.is_none_or(|(lo, hi, _)| (lo..=hi).contains(&x)) {
                Ok(x)
            } else {
                not_a_number(ctx, row, name, shown(x).as_bytes(), empty, range)
            }
        };
        for r in a..b {
            let row = c.first_row + r;
            num(
                row,
                "cycle_pct",
                &c.cycle,
                r,
                false,
                Some((0.0, 100.0, "cycle_pct must lie in 0–100")),
            )?;
            let fo = num(row, "foot_off_pct", &c.foot_off, r, false, None)?;
            if !(fo > 0.0 && fo < 100.0) {
                return Err(Error::cell(
                    ctx.path,
                    row,
                    "foot_off_pct",
                    &shown(fo),
                    "foot_off_pct must lie strictly between 0 and 100",
                ));
            }
            for (j, ((col, _), values)) in layout.values.iter().zip(&c.values).enumerate() {
                let range = self.ranges[j]
                    .as_ref()
                    .map(|(lo, hi, why)| (*lo, *hi, why.as_str()));
                num(row, col.name(), values, r, self.may_be_empty[j], range)?;
            }
        }
        Ok(())
    }
}

/// Walks the batches trial by trial.
struct Walker<'a> {
    ctx: &'a FileCtx<'a>,
    layout: &'a Layout,
    checks: &'a Checks,
    shards: usize,
    open: Option<Open>,
    /// The key cells of the last row walked (for the first row of the next batch).
    last: Option<Vec<Option<String>>>,
    trials: usize,
}

impl Walker<'_> {
    /// Checks the rows of the open trial not yet checked.
    fn check_open(&mut self) -> Result<()> {
        let Some(o) = &mut self.open else {
            return Ok(());
        };
        for (c, a, b) in &o.spans[o.checked..] {
            if !c.valid && !self.checks.pass(c, *a, *b) {
                self.checks.first_error(self.ctx, self.layout, c, *a, *b)?;
            }
        }
        o.checked = o.spans.len();
        Ok(())
    }

    /// The leg and trial of row `r` of `c` (the CSV reader's `parse_key`).
    fn key_at(&self, c: &Cols, r: usize) -> Result<(LegKey, String)> {
        let mut fields: Vec<Cow<[u8]>> = vec![Cow::Borrowed(&b""[..]); self.layout.header.len()];
        for (k, i) in c.keys.iter().zip(self.layout.key_fields()) {
            if let Some(t) = k.text(r) {
                fields[i] = Cow::Owned(t.into_owned().into_bytes());
            }
        }
        parse_key(self.ctx, self.layout, c.first_row + r, &fields)
    }

    /// The open trial resampled (it is closed).
    fn finish(&mut self, out: &mut Vec<TrialOut>) -> Result<()> {
        let Some(o) = self.open.take() else {
            return Ok(());
        };
        self.trials += 1;
        if let [(c, a, b)] = o.spans.as_slice() {
            if let Some(t) = on_grid(self.layout, &o, c, *a, *b) {
                out.push(t);
                return Ok(());
            }
        }
        let width = self.layout.values.len() + 2;
        let mut s = Samples {
            key: o.key,
            trial: o.trial,
            shard: o.shard,
            rows: Vec::new(),
            offsets: Vec::new(),
            width,
            data: Vec::new(),
        };
        for (c, a, b) in &o.spans {
            for r in *a..*b {
                s.rows.push(c.first_row + r);
                s.offsets.push(0);
                s.data.push(c.cycle.value(r));
                s.data.push(c.foot_off.value(r));
                for v in &c.values {
                    s.data
                        .push(if v.is_null(r) { f64::NAN } else { v.value(r) });
                }
            }
        }
        let layout = self.layout;
        let written = |i: usize, field: usize| {
            shown(if field == layout.cycle {
                s.cycle(i)
            } else {
                s.foot_off(i)
            })
        };
        out.push(finish_trial(self.ctx, layout, &written, &s)?);
        Ok(())
    }

    /// Walks one batch, closing the trials that end in it: only its first row and the
    /// rows where the key changes ([`Cols::starts`]) are looked at one by one.
    fn batch(&mut self, c: Arc<Cols>, out: &mut Vec<TrialOut>) -> Result<()> {
        let mut start = 0;
        let first_same =
            c.len > 0 && self.open.is_some() && self.last.as_ref() == Some(&c.key_texts(0));
        let first = (c.len > 0 && !first_same).then_some(0);
        for r in first.into_iter().chain(c.starts.iter().copied()) {
            if let Some(o) = &mut self.open {
                if r > start {
                    o.spans.push((Arc::clone(&c), start, r));
                }
            }
            start = r;
            self.check_open()?;
            let (key, trial) = self.key_at(&c, r)?;
            let continues = self
                .open
                .as_ref()
                .is_some_and(|o| o.key == key && o.trial == trial);
            if !continues {
                self.finish(out)?;
                let shard = shard_of(&key, self.shards);
                self.open = Some(Open {
                    key,
                    trial,
                    shard,
                    spans: Vec::new(),
                    checked: 0,
                });
            }
        }
        if c.len > start {
            if let Some(o) = &mut self.open {
                o.spans.push((Arc::clone(&c), start, c.len));
            }
        }
        if c.len > 0 {
            self.last = Some(c.key_texts(c.len - 1));
        }
        Ok(())
    }
}

/// A trial already on the grid, in order, as one span: its curves copied column by
/// column. `None` when it is not (then [`finish_trial`] does the general work). The
/// span's cells have been checked; on the grid, the order, duplicate, span and toe-off
/// checks of [`finish_trial`] pass by construction but for toe-off, checked here.
fn on_grid(layout: &Layout, o: &Open, c: &Arc<Cols>, a: usize, b: usize) -> Option<TrialOut> {
    if b - a != GRID_LEN {
        return None;
    }
    let cyc = &c.cycle.values()[a..b];
    if !cyc
        .iter()
        .enumerate()
        .all(|(k, &x)| (x - k as f64).abs() < PCT_EPS)
    {
        return None;
    }
    let fo = &c.foot_off.values()[a..b];
    if !fo.iter().all(|&x| (x - fo[0]).abs() <= PCT_EPS) {
        return None;
    }
    let curves = if c.value_nulls {
        Curves::Owned(
            c.values
                .iter()
                .map(|col| {
                    let mut curve = [f64::NAN; GRID_LEN];
                    curve.copy_from_slice(&col.values()[a..b]);
                    for (k, v) in curve.iter_mut().enumerate() {
                        if col.is_null(a + k) {
                            *v = f64::NAN;
                        }
                    }
                    curve
                })
                .collect(),
        )
    } else {
        Curves::Columns {
            batch: Arc::clone(c),
            start: a,
        }
    };
    Some(TrialOut {
        shard: o.shard,
        key: o.key.clone(),
        trial: o.trial.clone(),
        row: c.first_row + a,
        foot_off: fo[0],
        mask: layout.mask,
        curves,
    })
}

/// Reads one columnar kinematics file into the shards; returns the value columns
/// present and whether the file has a `condition` column (as the CSV reader's
/// `read_file`).
pub(super) fn read_file(
    ctx: &FileCtx,
    format: Columnar,
    shards: &mut [Shard],
) -> Result<(Vec<Column>, bool)> {
    let path = ctx.path;
    let mut batches = Batches::open(ctx.source, format)?;
    let schema = batches.schema().clone();
    let header = columnar::header(path, &schema)?;
    let layout = Layout::new(path, header)?;
    for i in layout.key_fields() {
        check_cell_type(path, &layout.header[i], schema.field(i).data_type())?;
    }
    let present: Vec<Column> = layout.values.iter().map(|(c, _)| *c).collect();
    let checks = Checks::new(&layout);
    let mut walker = Walker {
        ctx,
        checks: &checks,
        layout: &layout,
        shards: shards.len(),
        open: None,
        last: None,
        trials: 0,
    };
    let mut row = 2usize;
    loop {
        if ctx.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(Error::file(path, "the read was cancelled"));
        }
        // One row group per thread: a window is decoded in parallel, and no more of
        // the table is held decoded than the threads work on (the peak memory stays
        // that of the legs' sums, as from CSV). Each batch's columns are prepared (key
        // changes, cell checks) on the thread that decoded it. A window may be empty
        // before the end (a row group of no rows).
        let window = batches.next_window(ctx.threads, ctx.pool, row, |b, first| {
            Cols::new(ctx, &layout, &checks, b, first)
        })?;
        row += window.rows;
        let (prepared, last) = (window.items, window.last);
        let mut out = Vec::new();
        let mut walked = Ok(());
        for cols in prepared {
            walked = cols.and_then(|c| walker.batch(Arc::new(c), &mut out));
            if walked.is_err() {
                break;
            }
        }
        if last && walked.is_ok() {
            walked = walker.check_open().and_then(|()| walker.finish(&mut out));
        }
        // The trials before an error are added first: a duplicate among them is the
        // earlier error, as in the CSV reader.
        add_trials(ctx, vec![out], shards)?;
        walked?;
        if last {
            break;
        }
    }
    if walker.trials == 0 {
        return Err(Error::file(path, "the file has a header but no data rows"));
    }
    Ok((present, layout.condition.is_some()))
}

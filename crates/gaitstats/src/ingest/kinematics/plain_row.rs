//! The plain row reader: any layout of columns, each cell read by its role (the
//! general path beside the fast one of `row`).

use super::layout::Layout;
use super::plausible_range;
use crate::ingest::text::plain_digits;

/// What a field of a kinematics row is, for [`PlainRow`].
#[derive(Debug, Clone, Copy)]
pub(super) enum Role {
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
pub(super) struct PlainRow {
    /// The fields in order, a run of adjacent key fields as one step; each with the
    /// index of its (last) field.
    pub(super) steps: Vec<(Role, usize)>,
    /// The runs of adjacent key fields: first and last field index.
    pub(super) runs: Vec<(usize, usize)>,
    /// Per slot, the accepted range, both ends included (the open range of
    /// foot_off_pct as its closed equivalent in `f64`s).
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    /// Per slot, the signed digits and the power of ten of the row being read.
    pub(super) digits: Vec<f64>,
    pub(super) pow: Vec<f64>,
    /// When the row is one run of key fields and then numbers only (the layout of
    /// every export seen): the numbers' slots and whether each may be empty, read by
    /// [`PlainRow::parse_numbers`] without the per-field dispatch.
    pub(super) numbers: Option<Vec<(usize, bool)>>,
}

impl PlainRow {
    pub(super) fn new(layout: &Layout, may_be_empty: &[bool]) -> PlainRow {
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
    pub(super) fn parse_numbers(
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
    pub(super) fn in_ranges(&self, out: &[f64]) -> bool {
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
    pub(super) fn parse(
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
pub(super) fn same_bytes(a: &[u8], b: &[u8]) -> bool {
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

//! The legs' running sums: each shard holds a share of the legs and adds their
//! resampled trials in file order, so the averages are those of a sequential read.

use std::collections::HashMap;
use std::path::PathBuf;

use super::layout::FileCtx;
use std::sync::Arc;

use super::{slot, LegCurves, SourceRow, TrialCurves, GRID_LEN, NAN_CURVE};
use crate::error::{Error, Result};
use crate::indices::{CycleGvs, TrialScoring};
use crate::leg::LegKey;

/// The legs whose key hashes to one shard, with their running sums.
#[derive(Default)]
pub(super) struct Shard {
    pub(super) legs: HashMap<LegKey, LegAcc>,
}

/// A leg's running sums over its trials.
pub(super) struct LegAcc {
    /// The columns with a slot (bit = [`Column::index`]).
    pub(super) mask: u64,
    pub(super) sum: Vec<[f64; GRID_LEN]>,
    pub(super) count: Vec<[u16; GRID_LEN]>,
    /// Welford's running mean and sum of squared deviations, for the SD over trials.
    pub(super) welford: Option<Vec<[[f64; GRID_LEN]; 2]>>,
    pub(super) trials: usize,
    pub(super) foot_off_sum: f64,
    pub(super) foot_off: Vec<f64>,
    /// File index and first row of the leg's first sample.
    pub(super) source: (usize, usize),
    /// Every trial added: its id, file index and first row.
    pub(super) ids: Vec<(String, usize, usize)>,
    /// Every trial's curves, when kept.
    pub(super) trial_curves: Option<Vec<TrialCurves>>,
    /// Every trial's nine GVS, when scored, and the scoring.
    pub(super) trial_scores: Option<(Arc<TrialScoring>, Vec<CycleGvs>)>,
}

impl LegAcc {
    pub(super) fn new(
        source: (usize, usize),
        trial_sd: bool,
        trial_curves: bool,
        trial_scores: Option<&Arc<TrialScoring>>,
    ) -> Self {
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
            trial_curves: trial_curves.then(Vec::new),
            trial_scores: trial_scores.map(|s| (Arc::clone(s), Vec::new())),
        }
    }

    /// Adds one resampled trial (after the checks of [`Shard::add`]).
    pub(super) fn add(&mut self, t: &TrialOut) {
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
        if let Some((scoring, scores)) = &mut self.trial_scores {
            scores.push(
                scoring.score(|c| slot(t.mask, c.index()).map_or(&NAN_CURVE, |s| t.curves.get(s))),
            );
        }
        if let Some(kept) = &mut self.trial_curves {
            kept.push(TrialCurves {
                trial: t.trial.clone(),
                foot_off_pct: t.foot_off,
                present: t.mask,
                values: t.curves.to_vec(),
            });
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
            let curve = t.curves.get(j);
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

    pub(super) fn finish(self, key: LegKey, paths: &[PathBuf]) -> LegCurves {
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
            trial_curves: self.trial_curves,
            trial_scores: self.trial_scores,
        }
    }
}

impl Shard {
    /// Adds a trial to its leg, unless the leg has that trial already.
    pub(super) fn add(&mut self, ctx: &FileCtx, t: &TrialOut) -> Result<()> {
        // One lookup for a leg already seen (the key is cloned only for a new leg).
        if !self.legs.contains_key(&t.key) {
            self.legs.insert(
                t.key.clone(),
                LegAcc::new(
                    (ctx.file, t.row),
                    ctx.trial_sd,
                    ctx.trial_curves,
                    ctx.trial_scores,
                ),
            );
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
pub(super) struct TrialOut {
    pub(super) shard: usize,
    pub(super) key: LegKey,
    pub(super) trial: String,
    /// Spreadsheet row of its first sample.
    pub(super) row: usize,
    pub(super) foot_off: f64,
    /// Its file's value columns; `curves` has one per bit, ascending.
    pub(super) mask: u64,
    pub(super) curves: Curves,
}

/// A trial's resampled curves, one per value column of its file (ascending column
/// index): built by the resampling, or — a columnar trial already on the grid without
/// an empty cell — the decoded columns themselves, read where they are (no copy and no
/// allocation per trial; the batch is freed once its trials are added).
pub(super) enum Curves {
    /// Curves of their own.
    Owned(Vec<[f64; GRID_LEN]>),
    /// Rows `start..start + GRID_LEN` of every value column of a decoded batch.
    Columns {
        batch: Arc<super::columnar::Cols>,
        start: usize,
    },
}

impl Curves {
    /// The curve of value column `j`.
    #[inline]
    pub(super) fn get(&self, j: usize) -> &[f64; GRID_LEN] {
        match self {
            Curves::Owned(v) => &v[j],
            Curves::Columns { batch, start } => batch.curve(j, *start),
        }
    }

    /// Every curve, as curves of their own.
    pub(super) fn to_vec(&self) -> Vec<[f64; GRID_LEN]> {
        match self {
            Curves::Owned(v) => v.clone(),
            Curves::Columns { batch, start } => (0..batch.value_columns())
                .map(|j| *batch.curve(j, *start))
                .collect(),
        }
    }
}

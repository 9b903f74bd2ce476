//! The three F fields of a two-way design under one ordering of its rows, in one
//! pass over the rows: the permutation engine's inner loop
//! ([`super::anova2_perm`]).
//!
//! [`super::anova2::f_fields`] computes the fields from their definitions: every
//! marginal mean (grand, A, B, A×B, leg, leg×A, leg×B) is a pass over all J rows,
//! and the error sums a further pass — five to eight passes of J × Q per ordering.
//! Here each ordering reads each row once (the rows of one leg together), into
//! small per-leg sums that stay in the cache, and the cell sums; every sum of
//! squares then follows from these by the orthogonal decompositions of the
//! balanced designs (ȳ_x: the mean of the rows sharing x; s: the leg, g: its
//! group):
//!
//! * `anova2`: `SS_E = Σ (y − ȳ_ab)² = Σ y² − Σ n_ab ȳ_ab²`, Σ y² being the same
//!   for every ordering (computed once).
//! * `anova2onerm`: with the leg-centred rows `r = y − ȳ_s`,
//!   `SS_S = b (Σ_s ȳ_s² − Σ_g n_g ȳ_g²)` and
//!   `SS_SB = Σ r² − Σ_g n_g Σ_b (ȳ_gb − ȳ_g)²` (since `Σ_{s∈g} r_sb = n_g (ȳ_gb − ȳ_g)`),
//!   `Σ r² = Σ y² − b Σ_s ȳ_s²`: per leg only its mean.
//! * `anova2rm`: with `d_sa = ȳ_sa − ȳ_s`, `d_sb = ȳ_sb − ȳ_s` and
//!   `r = y − ȳ_sa − ȳ_sb + ȳ_s` per leg, `SS_SA = b Σ d_sa² − SS_A`,
//!   `SS_SB = a Σ d_sb² − SS_B`, `SS_SAB = Σ r² − SS_AB` (since the legs' sums of
//!   `d` and `r` are n times the corresponding centred marginal means).
//!
//! The curves are first centred on the observed grand mean at each sample (F does
//! not change; the ordering does not change it), so that the subtracted terms are
//! small beside the sums they come from under the permutations (the cell and
//! marginal means of a permuted design are near the grand mean): the fields equal
//! [`super::anova2::f_fields`]'s within a few units of rounding (the unit tests
//! below hold them within 1e-12 relative). The observed fields keep the
//! definitions.

use super::anova2::{TwoWayData, TwoWayDesign};

/// A design's rows prepared for the one-pass fields of many orderings.
pub(crate) struct OnePass<'a> {
    d: &'a TwoWayData,
    /// The curves centred on the grand mean at each sample (J × Q).
    yc: Vec<f64>,
    /// Σ of the centred curves squared, per sample (`anova2`, `anova2onerm`).
    total: Vec<f64>,
    /// Cell of each row (`a · nb + b`).
    cell: Vec<usize>,
    /// Rows per cell, per level of A, per level of B.
    n_cell: Vec<f64>,
    n_a: Vec<f64>,
    n_b: Vec<f64>,
    /// The rows of each leg (`anova2onerm`: leg × B; `anova2rm`: leg × A × B).
    leg_rows: Vec<usize>,
    df: [[f64; 2]; 3],
}

/// Per-thread working sums of [`OnePass::fields`].
pub(crate) struct Scratch {
    cells: Vec<f64>,
    ma: Vec<f64>,
    mb: Vec<f64>,
    m: Vec<f64>,
    /// One leg's sum, and its sums per level of A and of B.
    leg: Vec<f64>,
    leg_a: Vec<f64>,
    leg_b: Vec<f64>,
    /// The per-leg sums of squares accumulated over the legs.
    acc: [Vec<f64>; 3],
}

impl<'a> OnePass<'a> {
    /// Prepares the rows of `d`.
    pub fn new(d: &'a TwoWayData) -> Self {
        let (q, j, na, nb) = (d.q, d.rows(), d.na, d.nb);
        let mut mean = vec![0.0; q];
        for row in d.y.chunks_exact(q) {
            mean.iter_mut().zip(row).for_each(|(m, v)| *m += v);
        }
        mean.iter_mut().for_each(|m| *m /= j as f64);
        let mut yc = Vec::with_capacity(d.y.len());
        let mut total = vec![0.0; q];
        for row in d.y.chunks_exact(q) {
            for ((v, m), t) in row.iter().zip(&mean).zip(total.iter_mut()) {
                let c = v - m;
                yc.push(c);
                *t += c * c;
            }
        }
        let cell: Vec<usize> = (0..j).map(|r| d.a[r] * nb + d.b[r]).collect();
        let mut n_cell = vec![0.0; na * nb];
        let mut n_a = vec![0.0; na];
        let mut n_b = vec![0.0; nb];
        for r in 0..j {
            n_cell[cell[r]] += 1.0;
            n_a[d.a[r]] += 1.0;
            n_b[d.b[r]] += 1.0;
        }
        // Each leg is once in every level of B (`anova2onerm`) or every cell
        // (`anova2rm`), as the constructors check.
        let per_leg = match d.design {
            TwoWayDesign::Anova2 => 0,
            TwoWayDesign::Anova2onerm => nb,
            TwoWayDesign::Anova2rm => na * nb,
        };
        let mut leg_rows = vec![0; d.legs * per_leg];
        for r in 0..j {
            match d.design {
                TwoWayDesign::Anova2 => {}
                TwoWayDesign::Anova2onerm => leg_rows[d.s[r] * nb + d.b[r]] = r,
                TwoWayDesign::Anova2rm => leg_rows[d.s[r] * per_leg + cell[r]] = r,
            }
        }
        Self {
            d,
            yc,
            total,
            cell,
            n_cell,
            n_a,
            n_b,
            leg_rows,
            df: d.df(),
        }
    }

    /// Working sums for one thread.
    pub fn scratch(&self) -> Scratch {
        let (q, na, nb) = (self.d.q, self.d.na, self.d.nb);
        Scratch {
            cells: vec![0.0; na * nb * q],
            ma: vec![0.0; na * q],
            mb: vec![0.0; nb * q],
            m: vec![0.0; q],
            leg: vec![0.0; q],
            leg_a: vec![0.0; na * q],
            leg_b: vec![0.0; nb * q],
            acc: [vec![0.0; q], vec![0.0; q], vec![0.0; q]],
        }
    }

    /// The centred curve of row `r` under `order`.
    fn row(&self, order: &[usize], r: usize) -> &[f64] {
        let q = self.d.q;
        let src = order[r];
        &self.yc[src * q..(src + 1) * q]
    }

    /// The three F fields (A, B, A×B; effect-major, 3 × Q, into `out`) with row r
    /// of the design holding curve `order[r]`.
    pub fn fields(&self, order: &[usize], s: &mut Scratch, out: &mut [f64]) {
        let d = self.d;
        let (q, na, nb) = (d.q, d.na, d.nb);
        s.cells.iter_mut().for_each(|v| *v = 0.0);
        s.acc
            .iter_mut()
            .for_each(|a| a.iter_mut().for_each(|v| *v = 0.0));
        match d.design {
            TwoWayDesign::Anova2 => {
                for (r, &c) in self.cell.iter().enumerate() {
                    add(&mut s.cells[c * q..(c + 1) * q], self.row(order, r));
                }
            }
            TwoWayDesign::Anova2onerm => self.legs_onerm(order, s),
            TwoWayDesign::Anova2rm => self.legs_rm(order, s),
        }
        self.means(s);
        for i in 0..q {
            let m = s.m[i];
            let ma = |a: usize| s.ma[a * q + i];
            let mb = |b: usize| s.mb[b * q + i];
            let mab = |c: usize| s.cells[c * q + i];
            let ss_a: f64 = (0..na).map(|a| self.n_a[a] * (ma(a) - m).powi(2)).sum();
            let ss_b: f64 = (0..nb).map(|b| self.n_b[b] * (mb(b) - m).powi(2)).sum();
            let ss_ab: f64 = (0..na * nb)
                .map(|c| {
                    let v = mab(c) - ma(c / nb) - mb(c % nb) + m;
                    self.n_cell[c] * v * v
                })
                .sum();
            let se = match d.design {
                TwoWayDesign::Anova2 => {
                    let cells: f64 = (0..na * nb).map(|c| self.n_cell[c] * mab(c).powi(2)).sum();
                    let e = self.total[i] - cells;
                    [e, e, e]
                }
                TwoWayDesign::Anova2onerm => {
                    // SS_S = b (Σ_s ȳ_s² − Σ_g n_g ȳ_g²), n_a[g] = b · n_g.
                    let groups: f64 = (0..na).map(|g| self.n_a[g] * ma(g).powi(2)).sum();
                    let within: f64 = (0..na * nb)
                        .map(|c| self.n_cell[c] * (mab(c) - ma(c / nb)).powi(2))
                        .sum();
                    // Σ r² = Σ y² − b Σ_s ȳ_s², the legs of a permuted design
                    // being rows drawn at random (no leg offsets to cancel).
                    let sb = self.total[i] - nb as f64 * s.acc[0][i] - within;
                    [nb as f64 * s.acc[0][i] - groups, sb, sb]
                }
                TwoWayDesign::Anova2rm => [
                    nb as f64 * s.acc[0][i] - ss_a,
                    na as f64 * s.acc[1][i] - ss_b,
                    s.acc[2][i] - ss_ab,
                ],
            };
            let ss = [ss_a, ss_b, ss_ab];
            for e in 0..3 {
                // A sum of squares rounded below zero is zero.
                let err = se[e].max(0.0);
                out[e * q + i] = (ss[e] / self.df[e][0]) / (err / self.df[e][1]);
            }
        }
    }

    /// `anova2onerm`: per leg, its mean ȳ_s; accumulates Σ_s ȳ_s² (acc 0) and the
    /// cell sums.
    fn legs_onerm(&self, order: &[usize], s: &mut Scratch) {
        let (q, nb) = (self.d.q, self.d.nb);
        let inv = 1.0 / nb as f64;
        for (leg, rows) in self.leg_rows.chunks_exact(nb).enumerate() {
            let g = self.d.leg_group[leg];
            s.leg.iter_mut().for_each(|v| *v = 0.0);
            for (b, &r) in rows.iter().enumerate() {
                let y = self.row(order, r);
                add(&mut s.leg, y);
                let c = g * nb + b;
                add(&mut s.cells[c * q..(c + 1) * q], y);
            }
            s.leg.iter_mut().for_each(|v| *v *= inv);
            for (a, v) in s.acc[0].iter_mut().zip(&s.leg) {
                *a += v * v;
            }
        }
    }

    /// `anova2rm`: per leg, its means ȳ_s, ȳ_sa, ȳ_sb; accumulates Σ d_sa² (acc
    /// 0), Σ d_sb² (acc 1), Σ r² (acc 2) and the cell sums.
    fn legs_rm(&self, order: &[usize], s: &mut Scratch) {
        let (q, na, nb) = (self.d.q, self.d.na, self.d.nb);
        let per_leg = na * nb;
        let Scratch {
            cells,
            leg,
            leg_a,
            leg_b,
            acc,
            ..
        } = s;
        for rows in self.leg_rows.chunks_exact(per_leg) {
            leg_a.iter_mut().for_each(|v| *v = 0.0);
            leg_b.iter_mut().for_each(|v| *v = 0.0);
            for (c, &r) in rows.iter().enumerate() {
                let y = self.row(order, r);
                let (a, b) = (c / nb, c % nb);
                add(&mut leg_a[a * q..(a + 1) * q], y);
                add(&mut leg_b[b * q..(b + 1) * q], y);
                add(&mut cells[c * q..(c + 1) * q], y);
            }
            // ȳ_s from the sums per level of A; then the means per level.
            leg.iter_mut().for_each(|v| *v = 0.0);
            for la in leg_a.chunks_exact(q) {
                add(leg, la);
            }
            let inv = 1.0 / per_leg as f64;
            leg.iter_mut().for_each(|v| *v *= inv);
            let (inv_a, inv_b) = (1.0 / nb as f64, 1.0 / na as f64);
            leg_a.iter_mut().for_each(|v| *v *= inv_a);
            leg_b.iter_mut().for_each(|v| *v *= inv_b);
            for la in leg_a.chunks_exact(q) {
                for ((ac, v), m) in acc[0].iter_mut().zip(la).zip(leg.iter()) {
                    let e = v - m;
                    *ac += e * e;
                }
            }
            for lb in leg_b.chunks_exact(q) {
                for ((ac, v), m) in acc[1].iter_mut().zip(lb).zip(leg.iter()) {
                    let e = v - m;
                    *ac += e * e;
                }
            }
            for (c, &r) in rows.iter().enumerate() {
                let y = self.row(order, r);
                let (a, b) = (c / nb, c % nb);
                let la = &leg_a[a * q..(a + 1) * q];
                let lb = &leg_b[b * q..(b + 1) * q];
                for ((((ac, v), x), z), m) in
                    acc[2].iter_mut().zip(y).zip(la).zip(lb).zip(leg.iter())
                {
                    let e = v - x - z + m;
                    *ac += e * e;
                }
            }
        }
    }

    /// The cell sums into cell means, and the means per level of A and B and the
    /// grand mean.
    fn means(&self, s: &mut Scratch) {
        let (q, na, nb) = (self.d.q, self.d.na, self.d.nb);
        s.ma.iter_mut().for_each(|v| *v = 0.0);
        s.mb.iter_mut().for_each(|v| *v = 0.0);
        s.m.iter_mut().for_each(|v| *v = 0.0);
        for c in 0..na * nb {
            let sums = &s.cells[c * q..(c + 1) * q];
            let (a, b) = (c / nb, c % nb);
            add(&mut s.ma[a * q..(a + 1) * q], sums);
            add(&mut s.mb[b * q..(b + 1) * q], sums);
            add(&mut s.m, sums);
        }
        let j: f64 = self.n_cell.iter().sum();
        s.m.iter_mut().for_each(|v| *v /= j);
        for (a, n) in self.n_a.iter().enumerate() {
            s.ma[a * q..(a + 1) * q].iter_mut().for_each(|v| *v /= n);
        }
        for (b, n) in self.n_b.iter().enumerate() {
            s.mb[b * q..(b + 1) * q].iter_mut().for_each(|v| *v /= n);
        }
        for (c, n) in self.n_cell.iter().enumerate() {
            s.cells[c * q..(c + 1) * q].iter_mut().for_each(|v| *v /= n);
        }
    }
}

/// `acc += y`, element by element.
fn add(acc: &mut [f64], y: &[f64]) {
    acc.iter_mut().zip(y).for_each(|(a, v)| *a += v);
}

#[cfg(test)]
mod tests {
    //! The one-pass fields against the definitions ([`super::super::anova2::f_fields`])
    //! under random orderings, on designs whose legs differ far more than their
    //! conditions (the case where a subtraction of sums of squares would lose the
    //! most digits).
    use rand::seq::SliceRandom;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::super::anova2::{f_fields, SpmF2};
    use super::OnePass;
    use crate::stats::pointwise::Curves;

    const Q: usize = 31;

    /// `legs` curves per cell of `na × nb`: a gait-like mean, a per-leg offset and
    /// mode of 20 deg, cell shifts of 1 deg and noise of 0.5 deg. `same_legs`: the
    /// same legs (offsets) in every cell (repeated designs).
    fn cells(rng: &mut ChaCha8Rng, legs: &[usize], nb: usize, same_legs: bool) -> Vec<Vec<Curves>> {
        let leg = |rng: &mut ChaCha8Rng| -> (f64, f64) { (rng.gen::<f64>() * 20.0, rng.gen()) };
        let mut shared: Vec<(f64, f64)> = (0..legs[0]).map(|_| leg(rng)).collect();
        legs.iter()
            .enumerate()
            .map(|(a, &n)| {
                if !same_legs || shared.len() != n {
                    shared = (0..n).map(|_| leg(rng)).collect();
                }
                (0..nb)
                    .map(|b| {
                        let rows: Vec<Vec<f64>> = shared
                            .iter()
                            .map(|&(off, ph)| {
                                (0..Q)
                                    .map(|i| {
                                        let x = i as f64 / (Q - 1) as f64;
                                        40.0 + 20.0 * (std::f64::consts::TAU * x).sin()
                                            + off
                                            + 10.0 * (std::f64::consts::TAU * x + ph).cos()
                                            + (a + 2 * b) as f64 * x
                                            + 0.5 * rng.gen::<f64>()
                                    })
                                    .collect()
                            })
                            .collect();
                        if !same_legs {
                            shared = (0..n).map(|_| leg(rng)).collect();
                        }
                        Curves::new(rows, Q).unwrap()
                    })
                    .collect()
            })
            .collect()
    }

    /// Largest difference of the one-pass fields to the definitions, relative to
    /// F or to 1 where F < 1 (an F near zero is the difference of nearly equal
    /// means in both computations, its relative rounding error unbounded in
    /// either): under the identity (the design's own effects) and over 300 random
    /// orderings.
    fn largest_difference(spm: &SpmF2, rng: &mut ChaCha8Rng) -> (f64, f64) {
        let d = spm.data();
        let pass = OnePass::new(d);
        let mut scratch = pass.scratch();
        let mut out = vec![0.0; 3 * d.q];
        let mut worst = [0.0f64; 2];
        let mut order: Vec<usize> = (0..d.rows()).collect();
        for k in 0..301 {
            if k > 0 {
                order.shuffle(rng);
            }
            pass.fields(&order, &mut scratch, &mut out);
            let want = f_fields(d, Some(&order));
            for (e, w) in want.iter().enumerate() {
                for (got, w) in out[e * d.q..(e + 1) * d.q].iter().zip(w) {
                    assert!(got.is_finite() && w.is_finite(), "{got} {w}");
                    let rel = (got - w).abs() / w.abs().max(1.0);
                    worst[usize::from(k > 0)] = worst[usize::from(k > 0)].max(rel);
                }
            }
        }
        (worst[0], worst[1])
    }

    #[test]
    fn one_pass_fields_equal_the_definitions_within_1e_12() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let between = cells(&mut rng, &[4, 4, 4], 2, false);
        let onerm = cells(&mut rng, &[5, 3], 3, true);
        let rm = cells(&mut rng, &[4, 4], 3, true);
        for (name, spm) in [
            ("anova2", SpmF2::anova2(&between).unwrap()),
            ("anova2onerm", SpmF2::anova2onerm(&onerm).unwrap()),
            ("anova2rm", SpmF2::anova2rm(&rm).unwrap()),
        ] {
            let (identity, permuted) = largest_difference(&spm, &mut rng);
            eprintln!("{name}: largest difference {permuted:e} permuted, {identity:e} identity");
            assert!(permuted <= 1e-12, "{name}: {permuted:e} (permuted)");
            // The design's own effects (large here beside the noise) are what the
            // subtracted terms carry under the identity: a few digits fewer, and
            // the engine takes the observed fields from the definitions.
            assert!(identity <= 1e-11, "{name}: {identity:e} (identity)");
        }
    }

    /// On 4,000 curves (40–60 deg from zero, as a knee in swing) the
    /// definitions' means of the raw curves carry rounding of about 1e-13 deg,
    /// which the differences of nearly equal permuted means (≈ 0.05 deg) turn into
    /// relative errors near 1e-11 in F; on the curves centred at the grand mean the
    /// definitions and the one pass agree to rounding. This is why the engine's
    /// thresholds at 10,000 curves differ from the former (definitions') ones by
    /// up to about 1e-11 relative.
    #[test]
    fn one_pass_fields_on_4000_curves_equal_the_definitions_on_centred_curves() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let between = cells(&mut rng, &[1_000, 1_000], 2, false);
        let onerm = cells(&mut rng, &[1_200, 800], 2, true);
        let rm = cells(&mut rng, &[1_000, 1_000], 2, true);
        for (name, spm) in [
            ("anova2", SpmF2::anova2(&between).unwrap()),
            ("anova2onerm", SpmF2::anova2onerm(&onerm).unwrap()),
            ("anova2rm", SpmF2::anova2rm(&rm).unwrap()),
        ] {
            let d = spm.data();
            let q = d.q;
            let mut centred = d.clone();
            let j = d.rows() as f64;
            for i in 0..q {
                let mean = d.y.iter().skip(i).step_by(q).sum::<f64>() / j;
                centred
                    .y
                    .iter_mut()
                    .skip(i)
                    .step_by(q)
                    .for_each(|v| *v -= mean);
            }
            let pass = OnePass::new(d);
            let mut scratch = pass.scratch();
            let mut out = vec![0.0; 3 * q];
            let mut order: Vec<usize> = (0..d.rows()).collect();
            let (mut worst, mut raw) = (0.0f64, 0.0f64);
            for _ in 0..20 {
                order.shuffle(&mut rng);
                pass.fields(&order, &mut scratch, &mut out);
                let want = f_fields(&centred, Some(&order));
                let todays = f_fields(d, Some(&order));
                for e in 0..3 {
                    for i in 0..q {
                        let w = want[e][i];
                        worst = worst.max((out[e * q + i] - w).abs() / w.abs().max(1.0));
                        raw = raw.max((todays[e][i] - w).abs() / w.abs().max(1.0));
                    }
                }
            }
            eprintln!(
                "{name}: one pass {worst:e}, definitions on the raw curves {raw:e} (to the definitions on centred curves)"
            );
            assert!(worst <= 1e-12, "{name}: {worst:e}");
            // The observed fields are still the definitions on the raw curves: their
            // rounding stays near the 1e-11 said above (measured 2.8e-12).
            assert!(
                raw <= 1e-10,
                "{name}: {raw:e} (definitions on the raw curves)"
            );
        }
    }

    #[test]
    fn a_sample_where_every_curve_is_equal_is_refused_not_permuted() {
        // Every curve 0.1 at the first sample: the residuals there are rounding noise
        // (~1e-17, not 0), the centred curves exactly 0, so a permuted F would be 0/0.
        // The design names the sample instead (and a permutation test never starts).
        use crate::stats::NotComputable;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for repeated in [false, true] {
            let mut c = cells(&mut rng, &[5, 5], 2, repeated);
            for row in c.iter_mut() {
                for cell in row.iter_mut() {
                    let rows: Vec<Vec<f64>> = cell
                        .data()
                        .chunks_exact(Q)
                        .map(|r| {
                            let mut r = r.to_vec();
                            r[0] = 0.1;
                            r
                        })
                        .collect();
                    *cell = Curves::new(rows, Q).unwrap();
                }
            }
            let built = [
                SpmF2::anova2(&c),
                SpmF2::anova2onerm(&c),
                SpmF2::anova2rm(&c),
            ];
            for (k, b) in built.into_iter().enumerate() {
                if repeated || k == 0 {
                    assert!(
                        matches!(b, Err(NotComputable::ZeroVarianceAt { sample: 0, .. })),
                        "design {k}: {b:?}"
                    );
                }
            }
        }
    }
}

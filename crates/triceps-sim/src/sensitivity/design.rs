//! Sampling designs on the unit hypercube [0, 1)^k, reproducible from a seed
//! (ChaCha8, the same numbers on every platform).
//!
//! - **Latin hypercube** (McKay, Beckman & Conover 1979): each factor's range is cut
//!   into N equal-probability strata and each stratum is used exactly once, the
//!   strata paired at random between factors; the point is uniform inside its
//!   stratum.
//! - **Saltelli** (Saltelli et al. 2010, *Comput. Phys. Commun.* 181, 259): two
//!   independent N × k matrices A and B and, for each factor i, A with its column i
//!   taken from B (A_B^(i)); N·(k + 2) model evaluations, rows in the order
//!   A₁, B₁, A_B₁^(1) … A_B₁^(k), A₂, …, so any prefix of whole groups is a smaller
//!   design. A and B are pseudo-random (not a low-discrepancy sequence).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Latin hypercube; analysed by partial rank correlation.
    Lhs,
    /// Saltelli's A, B, A_B matrices; analysed by Sobol indices.
    Sobol,
}

impl Design {
    /// The name in reports and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Design::Lhs => "lhs",
            Design::Sobol => "sobol",
        }
    }

    /// Model evaluations for `n` base samples of `k` factors.
    pub fn rows(&self, n: usize, k: usize) -> usize {
        match self {
            Design::Lhs => n,
            Design::Sobol => n * (k + 2),
        }
    }
}

/// The role of a Saltelli row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SaltelliRow {
    /// Row A of base sample j.
    A(usize),
    /// Row B of base sample j.
    B(usize),
    /// A_B^(i) of base sample j: (j, i).
    AB(usize, usize),
}

/// The Saltelli role of design row `r` with `k` factors.
pub fn saltelli_row(r: usize, k: usize) -> SaltelliRow {
    let (j, within) = (r / (k + 2), r % (k + 2));
    match within {
        0 => SaltelliRow::A(j),
        1 => SaltelliRow::B(j),
        i => SaltelliRow::AB(j, i - 2),
    }
}

/// A Latin hypercube of `n` points in `k` dimensions (row-major, n × k).
pub fn latin_hypercube(n: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![vec![0.0; k]; n];
    let mut perm: Vec<usize> = (0..n).collect();
    for d in 0..k {
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        // Fisher–Yates with 64-bit draws (platform-independent).
        for i in (1..n).rev() {
            let j = rng.gen_range(0..=i as u64) as usize;
            perm.swap(i, j);
        }
        for (i, row) in out.iter_mut().enumerate() {
            let u: f64 = rng.gen();
            row[d] = (perm[i] as f64 + u) / n as f64;
        }
    }
    out
}

/// The Saltelli design: N·(k + 2) rows of k coordinates (see the module docs).
pub fn saltelli(n: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n * (k + 2));
    for _ in 0..n {
        let a: Vec<f64> = (0..k).map(|_| rng.gen()).collect();
        let b: Vec<f64> = (0..k).map(|_| rng.gen()).collect();
        out.push(a.clone());
        out.push(b.clone());
        for i in 0..k {
            let mut ab = a.clone();
            ab[i] = b[i];
            out.push(ab);
        }
    }
    out
}

/// The design's rows for `n` base samples of `k` factors.
pub fn rows(design: Design, n: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
    match design {
        Design::Lhs => latin_hypercube(n, k, seed),
        Design::Sobol => saltelli(n, k, seed),
    }
}

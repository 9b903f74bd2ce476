//! Average ranks in exact integer form, with the sizes of the tie groups.
//!
//! Ranks are returned doubled (`2·rank`), so an average rank such as 2.5 is the
//! integer 5 and every rank sum is exact; the rank-based tests compare statistics on
//! this doubled scale and halve only for reporting.

use std::fmt;

use serde::Serialize;

/// How the p-value of a rank test ([`wilcoxon`](super::wilcoxon()),
/// [`mann_whitney_u`](super::mann_whitney_u())) was obtained — scipy's `method='auto'`
/// choice, named on every result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum RankPMethod {
    /// The exact null distribution of the statistic (no ties, no zero differences):
    /// scipy's `method='exact'`.
    Exact,
    /// The exact null distribution given the observed ties and zero differences:
    /// all 2^n sign assignments of the signed ranks enumerated (scipy's
    /// `permutation_test`, which `wilcoxon` uses for n ≤ 13 with ties or zeros).
    ExactConditional,
    /// The normal approximation with the tie correction (and, for Mann–Whitney,
    /// the continuity correction): scipy's `method='asymptotic'`.
    NormalApprox,
}

impl RankPMethod {
    /// Short name, as serialised: `exact`, `exact_conditional`, `normal_approx`.
    pub fn name(self) -> &'static str {
        match self {
            RankPMethod::Exact => "exact",
            RankPMethod::ExactConditional => "exact_conditional",
            RankPMethod::NormalApprox => "normal_approx",
        }
    }
}

impl fmt::Display for RankPMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Doubled average ranks of `values` (1-based: the smallest value has doubled rank 2)
/// and the sizes of the groups of equal values (every group, singletons included,
/// in ascending order of value). Values must be finite.
pub(crate) fn doubled_ranks(values: &[f64]) -> (Vec<u64>, Vec<u64>) {
    let n = values.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks = vec![0u64; n];
    let mut groups = Vec::new();
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        // -0.0 and 0.0 are equal values (total_cmp orders them, == does not separate them).
        while end < n && values[order[end]] == values[order[start]] {
            end += 1;
        }
        // Ranks start + 1 ..= end share their mean, (start + 1 + end) / 2; doubled:
        let doubled = (start + 1 + end) as u64;
        for &i in &order[start..end] {
            ranks[i] = doubled;
        }
        groups.push((end - start) as u64);
        start = end;
    }
    (ranks, groups)
}

/// `Σ (t³ − t)` over the tie groups (0 without ties), as a float: the tie term of the
/// normal approximations of the rank tests.
pub(crate) fn tie_term(groups: &[u64]) -> f64 {
    groups
        .iter()
        .map(|&t| {
            let t = t as f64;
            t * t * t - t
        })
        .sum()
}

/// True when a tie group holds more than one value.
pub(crate) fn has_ties(groups: &[u64]) -> bool {
    groups.iter().any(|&t| t > 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn average_ranks_doubled() {
        // scipy.stats.rankdata([3, 1, 4, 1, 5]) = [3, 1.5, 4, 1.5, 5]
        let (r, g) = doubled_ranks(&[3.0, 1.0, 4.0, 1.0, 5.0]);
        assert_eq!(r, vec![6, 3, 8, 3, 10]);
        assert_eq!(g, vec![2, 1, 1, 1]);
        assert!(has_ties(&g));
        assert_eq!(tie_term(&g), 6.0);
        let (r, g) = doubled_ranks(&[-0.0, 0.0, 2.0]);
        assert_eq!(r, vec![3, 3, 6]);
        assert_eq!(g, vec![2, 1]);
    }
}

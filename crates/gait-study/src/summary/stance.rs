//! A cluster's part within stance: the triceps' push against the floor acts only
//! while the foot is on it, from 0 % of the cycle to the legs' mean foot off, so a
//! cluster is read by its stance part, with the whole range and its swing part
//! beside.

use super::*;

/// A cluster's `[start, end]` on the cycle split at foot off: (its stance part,
/// the share of stance it covers, its swing part), each null where empty; all
/// null but the swing part when `stance` is unknown.
pub(super) fn split_at_foot_off(
    start_pct: f64,
    end_pct: f64,
    stance: Option<[f64; 2]>,
) -> (Option<[f64; 2]>, Option<f64>, Option<[f64; 2]>) {
    let Some([s0, s1]) = stance else {
        return (None, None, None);
    };
    let (a, b) = (start_pct.max(s0), end_pct.min(s1));
    let length = s1 - s0;
    // A cluster that only touches foot off has no stance part.
    let part = (b > a).then_some([a, b]);
    let share = (length > 0.0).then(|| part.map_or(0.0, |[a, b]| (b - a) / length));
    let swing = (end_pct > s1).then(|| [start_pct.max(s1), end_pct]);
    (part, share, swing)
}

/// "all of stance" or "43 % of stance".
pub(super) fn share_text(share: f64) -> String {
    if share >= 0.995 {
        "all of stance".into()
    } else {
        format!("{:.0} % of stance", 100.0 * share)
    }
}

/// A cluster by its part within stance, the whole range alongside:
/// `20.9–46.0 % of cycle (stance 20.9–46.0 %, 43 % of stance; t +, p 0.024)`, or
/// `0.0–100.0 % of cycle (stance 0.0–59.2 %, all of stance; swing 59.2–100.0 %; t +,
/// p <0.001)`, or `70.0–90.0 % of cycle (swing only; t +, p 0.010)`.
pub fn cluster_text(c: &CellCluster) -> String {
    let mut parts = Vec::new();
    match (c.stance_part_pct, c.stance_share) {
        (Some([a, b]), Some(share)) => {
            parts.push(format!("stance {a:.1}–{b:.1} %, {}", share_text(share)));
        }
        (Some([a, b]), None) => parts.push(format!("stance {a:.1}–{b:.1} %")),
        (None, Some(_)) => parts.push("swing only".into()),
        (None, None) => parts.push("stance unknown: no foot off".into()),
    }
    if let (Some([a, b]), Some(_)) = (c.swing_part_pct, c.stance_part_pct) {
        parts.push(format!("swing {a:.1}–{b:.1} %"));
    }
    parts.push(format!(
        "t {}, p {}",
        if c.sign > 0 { "+" } else { "−" },
        format_p(c.p, PStyle::Threshold)
    ));
    format!(
        "{:.1}–{:.1} % of cycle ({})",
        c.start_pct,
        c.end_pct,
        parts.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cluster(a: f64, b: f64, stance: Option<[f64; 2]>) -> CellCluster {
        let (stance_part_pct, stance_share, swing_part_pct) = split_at_foot_off(a, b, stance);
        CellCluster {
            start_pct: a,
            end_pct: b,
            extent_pct: b - a,
            p: 0.024,
            sign: 1,
            in_window: true,
            stance_part_pct,
            stance_share,
            swing_part_pct,
        }
    }

    #[test]
    fn a_cluster_is_split_at_foot_off() {
        let stance = Some([0.0, 60.0]);
        // Within stance: all of it stance, none swing.
        assert_eq!(
            split_at_foot_off(15.0, 45.0, stance),
            (Some([15.0, 45.0]), Some(0.5), None)
        );
        // The whole cycle: all of stance, and the swing part.
        assert_eq!(
            split_at_foot_off(0.0, 100.0, stance),
            (Some([0.0, 60.0]), Some(1.0), Some([60.0, 100.0]))
        );
        // Swing only: no stance part, a share of 0.
        assert_eq!(
            split_at_foot_off(70.0, 90.0, stance),
            (None, Some(0.0), Some([70.0, 90.0]))
        );
        // Across foot off.
        assert_eq!(
            split_at_foot_off(45.0, 75.0, stance),
            (Some([45.0, 60.0]), Some(0.25), Some([60.0, 75.0]))
        );
        // No foot off: nothing is said of stance.
        assert_eq!(split_at_foot_off(10.0, 20.0, None), (None, None, None));
    }

    #[test]
    fn a_cluster_is_quoted_by_its_stance_part() {
        let stance = Some([0.0, 61.0]);
        assert_eq!(
            cluster_text(&cluster(0.0, 61.0, stance)),
            "0.0–61.0 % of cycle (stance 0.0–61.0 %, all of stance; t +, p 0.024)"
        );
        assert_eq!(
            cluster_text(&cluster(0.0, 100.0, stance)),
            "0.0–100.0 % of cycle (stance 0.0–61.0 %, all of stance; swing 61.0–100.0 %; t +, p 0.024)"
        );
        assert_eq!(
            cluster_text(&cluster(20.9, 46.0, Some([0.0, 59.0]))),
            "20.9–46.0 % of cycle (stance 20.9–46.0 %, 43 % of stance; t +, p 0.024)"
        );
        assert_eq!(
            cluster_text(&cluster(70.0, 90.0, stance)),
            "70.0–90.0 % of cycle (swing only; t +, p 0.024)"
        );
    }
}

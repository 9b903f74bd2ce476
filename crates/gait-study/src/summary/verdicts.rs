//! The summary's words: each row's verdict (the model's direction and the paper's
//! claims on the variable, against the SPM{t} clusters within stance, the Spearman
//! numbers beside) and the explanation of crouch attenuation against the measured
//! stance flexion.

use super::stance::cluster_text;
use super::*;

/// How a group's SPM{t} clusters within stance stand to the model's direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Agreement {
    /// Every cluster within stance has the model's sign.
    Agrees,
    /// Every cluster within stance has the other sign.
    Contradicts,
    /// Clusters of both signs within stance.
    Mixed,
    /// No supra-threshold cluster within stance.
    NoAssociation,
    /// A cluster within stance where the model has no clear effect.
    Unpredicted,
    /// Fewer than [`SMALL_N`] legs.
    TooFewLegs,
    /// The SPM{t} could not be computed.
    NotComputable,
}

/// One group's verdict on one variable (its stance cell).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupVerdict {
    /// The group.
    pub group: String,
    /// How its clusters within stance stand to the model's direction.
    pub agreement: Agreement,
    /// Share of the group's stance (0 % to its legs' mean foot off) covered by the
    /// clusters that decide the verdict (those of the model's sign when it agrees or
    /// is mixed, of the other sign when it contradicts, any when the model has no
    /// clear effect), 0–1; null when no cluster decides or stance is unknown.
    pub stance_share: Option<f64>,
    /// Whether a deciding cluster continues into swing, when the foot is off the
    /// floor.
    pub into_swing: bool,
    /// The verdict in words.
    pub text: String,
}

/// The model's direction for `p`: +1, −1, or 0 for no clear effect (both muscles'
/// stance mean under [`NO_EFFECT_DEG`]); `None` without a run with both muscles.
pub(super) fn model_direction(model: &[ModelEffect]) -> Option<(f64, &ModelEffect)> {
    let both = model.iter().find(|m| m.muscle == Muscle::Both)?;
    let direction = if both.stance_mean_deg.abs() < NO_EFFECT_DEG {
        0.0
    } else {
        both.stance_mean_deg.signum()
    };
    Some((direction, both))
}

/// The row's verdict: the model's part (its direction with both muscles, and what
/// the paper's claims on the variable say in this model: [`VariableClaims`]), then
/// each group's ([`group_verdict`]).
pub(super) fn verdict(
    p: &Proximal,
    model: &[ModelEffect],
    claims: &VariableClaims,
    clinic: &[ClinicCell],
) -> (String, Vec<GroupVerdict>) {
    let Some((direction, both)) = model_direction(model) else {
        return ("model: no run with both muscles".into(), Vec::new());
    };
    let how = format!(
        "{:+.2}°, mean of {} stance postures, {} of {} that way",
        both.stance_mean_deg,
        both.stance_postures,
        both.stance_postures_agreeing,
        both.stance_postures
    );
    let effect = match direction {
        d if d > 0.0 => format!("model: with both muscles this model {} ({how})", p.positive),
        d if d < 0.0 => format!("model: with both muscles this model {} ({how})", p.negative),
        _ => format!(
            "model: no clear effect ({:+.2}° with both muscles, mean of {} stance postures)",
            both.stance_mean_deg, both.stance_postures
        ),
    };
    let joint = if claims.reason.is_none() && !claims.hold() {
        ", but "
    } else {
        "; "
    };
    let model_text = format!("{effect}{joint}{}", claims.text());
    let groups: Vec<GroupVerdict> = clinic
        .iter()
        .filter(|c| c.window == "stance")
        .map(|c| group_verdict(c, direction))
        .collect();
    let mut parts = vec![model_text];
    parts.extend(groups.iter().map(|g| g.text.clone()));
    (parts.join("; "), groups)
}

/// The Spearman numbers quoted beside the SPM verdict.
pub(super) fn spearman_text(cell: &ClinicCell) -> String {
    match (cell.rho, cell.p) {
        (Some(rho), Some(pv)) => format!(
            "Spearman rho {rho:.2}, p {}, n {}",
            format_p(pv, PStyle::Threshold),
            cell.n
        ),
        _ => format!(
            "Spearman not computable: {}",
            cell.reason.as_deref().unwrap_or("no value")
        ),
    }
}

/// Whether a cluster counts for a stance verdict: it has a part within stance
/// (the window, when the legs have no foot off).
pub(super) fn in_stance(c: &CellCluster) -> bool {
    match c.stance_share {
        Some(_) => c.stance_part_pct.is_some(),
        None => c.in_window,
    }
}

/// One group's verdict: SPM{t} clusters with a part within stance against the
/// model's `direction` (+1, −1, or 0 for no clear effect), never on fewer than
/// [`SMALL_N`] legs; each cluster quoted by its stance part, the whole range
/// alongside; the Spearman numbers beside.
pub(super) fn group_verdict(cell: &ClinicCell, direction: f64) -> GroupVerdict {
    let spm = &cell.spm;
    let rho = spearman_text(cell);
    let basis = |detail: String| format!("{}, on {}: {detail}; {rho}", spm.method, spm.x);
    let done = |agreement, text: String| GroupVerdict {
        group: cell.group.clone(),
        agreement,
        stance_share: None,
        into_swing: false,
        text,
    };
    if let Some(reason) = &spm.reason {
        return done(
            Agreement::NotComputable,
            format!(
                "{}: not computable ({})",
                cell.group,
                basis(format!("{reason}, n {}", spm.n))
            ),
        );
    }
    let n_min = spm.n.min(cell.n);
    if n_min < SMALL_N {
        return done(
            Agreement::TooFewLegs,
            format!(
                "{}: too few legs to judge ({})",
                cell.group,
                basis(format!("n {} < {SMALL_N}", spm.n))
            ),
        );
    }
    let window = spm
        .stance_pct
        .or(spm.window_pct)
        .map(|[a, b]| format!("{a:.0}–{b:.0} %"))
        .unwrap_or_else(|| "?".into());
    let inside: Vec<&CellCluster> = spm.clusters.iter().filter(|c| in_stance(c)).collect();
    let swing_only: Vec<&CellCluster> = spm.clusters.iter().filter(|c| !in_stance(c)).collect();
    let list = |cs: &[&CellCluster]| {
        cs.iter()
            .map(|c| cluster_text(c))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let t_star = spm.threshold.map_or("?".into(), |t| format!("{t:.2}"));
    let not_counted = if swing_only.is_empty() {
        String::new()
    } else {
        format!("; not counted, in swing only: {}", list(&swing_only))
    };
    let none = format!(
        "no supra-threshold cluster within stance {window} (t* ±{t_star}), n {}{not_counted}",
        spm.n
    );
    let within = |cs: &[&CellCluster]| {
        format!(
            "cluster {} within stance {window}, n {}{not_counted}",
            list(cs),
            spm.n
        )
    };
    let (agreement, word, detail, deciding): (Agreement, &str, String, Vec<&CellCluster>) =
        if direction == 0.0 {
            if inside.is_empty() {
                (
                    Agreement::NoAssociation,
                    "shows no association within stance",
                    none,
                    Vec::new(),
                )
            } else {
                (
                    Agreement::Unpredicted,
                    "shows an association the model does not predict",
                    within(&inside),
                    inside.clone(),
                )
            }
        } else {
            let agree: Vec<&CellCluster> = inside
                .iter()
                .copied()
                .filter(|c| f64::from(c.sign) == direction)
                .collect();
            let against: Vec<&CellCluster> = inside
                .iter()
                .copied()
                .filter(|c| f64::from(c.sign) != direction)
                .collect();
            match (agree.is_empty(), against.is_empty()) {
                (true, true) => (
                    Agreement::NoAssociation,
                    "shows no association within stance",
                    none,
                    Vec::new(),
                ),
                (false, true) => (
                    Agreement::Agrees,
                    "agrees with the model's direction",
                    within(&agree),
                    agree,
                ),
                (true, false) => (
                    Agreement::Contradicts,
                    "contradicts the model's direction",
                    within(&against),
                    against,
                ),
                (false, false) => (
                    Agreement::Mixed,
                    "is mixed",
                    format!(
                        "agrees over {}, contradicts over {} within stance {window}, n {}{not_counted}",
                        list(&agree),
                        list(&against),
                        spm.n
                    ),
                    agree,
                ),
            }
        };
    let stance_share = (!deciding.is_empty())
        .then(|| {
            deciding
                .iter()
                .map(|c| c.stance_share)
                .sum::<Option<f64>>()
                .map(|s| s.min(1.0))
        })
        .flatten();
    GroupVerdict {
        group: cell.group.clone(),
        agreement,
        stance_share,
        into_swing: deciding.iter().any(|c| c.swing_part_pct.is_some()),
        text: format!("{} {word} ({})", cell.group, basis(detail)),
    }
}

pub(super) fn explanation(att: &[Attenuation], flexion: &[FlexionDifference]) -> String {
    let ratio = att
        .iter()
        .find(|a| a.muscle == Muscle::Both)
        .and_then(|a| a.crouch_over_standing);
    let model = match ratio {
        Some(r) if r < 0.5 => format!(
            "In crouch the model's proximal effect (both muscles) is {:.0} % of standing's: crouch attenuates it (claim 4 holds).",
            100.0 * r
        ),
        Some(r) => format!(
            "In crouch the model's proximal effect (both muscles) is {:.0} % of standing's: the model does not show crouch removing it (claim 4 does not hold).",
            100.0 * r
        ),
        None => "The model shows no proximal effect in standing to compare crouch with.".into(),
    };
    let clinic: Vec<String> = flexion
        .iter()
        .map(|f| match (f.mean_a, f.mean_b, f.p) {
            (Some(a), Some(b), Some(p)) => format!(
                "{} over {}: {} {a:.1}°, {} {b:.1}° (p {})",
                f.parameter.name(),
                f.window,
                f.group_a,
                f.group_b,
                format_p(p, PStyle::Threshold)
            ),
            _ => format!(
                "{} over {}: not computable ({})",
                f.parameter.name(),
                f.window,
                f.reason.as_deref().unwrap_or("no value")
            ),
        })
        .collect();
    format!("{model} Measured: {}.", clinic.join("; "))
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::stance::split_at_foot_off;
    use super::*;

    /// A stance cell of `n` legs whose stance is 0–60 % of the cycle, with clusters
    /// (start, end, sign of the model's variable).
    pub(crate) fn cell(n: usize, clusters: &[(f64, f64, i8)]) -> ClinicCell {
        let stance = Some([0.0, 60.0]);
        ClinicCell {
            group: "hemiplegia".into(),
            window: "stance".into(),
            y: Parameter::PelvicRetraction,
            sign: 1.0,
            n,
            patients: n,
            patients_with_two_legs: 0,
            rho: Some(0.3),
            p: Some(0.04),
            p_method: Some("t_approx".into()),
            reason: None,
            spm: CellSpm {
                method: SPM_METHOD,
                x: "ankle_plantarflexion@stance".into(),
                curve: Parameter::PelvicRetraction,
                sign: 1.0,
                n,
                window_pct: stance,
                stance_pct: stance,
                threshold: Some(3.0),
                clusters: clusters
                    .iter()
                    .map(|&(a, b, sign)| {
                        let (stance_part_pct, stance_share, swing_part_pct) =
                            split_at_foot_off(a, b, stance);
                        CellCluster {
                            start_pct: a,
                            end_pct: b,
                            extent_pct: b - a,
                            p: 0.01,
                            sign,
                            in_window: a <= 60.0 && b >= 0.0,
                            stance_part_pct,
                            stance_share,
                            swing_part_pct,
                        }
                    })
                    .collect(),
                reason: None,
                note: None,
            },
        }
    }

    #[test]
    fn group_verdicts_follow_the_clusters_within_stance() {
        // The rules of docs/summary.md, one case each.
        let v = |n, c: &[(f64, f64, i8)], d| group_verdict(&cell(n, c), d);
        let agrees = v(20, &[(10.0, 30.0, 1)], 1.0);
        assert_eq!(agrees.agreement, Agreement::Agrees);
        assert!(agrees.text.starts_with("hemiplegia agrees with the model's direction (SPM{t} regression, RFT, α 0.05, on ankle_plantarflexion@stance: cluster 10.0–30.0 % of cycle (stance 10.0–30.0 %, 33 % of stance; t +, p 0.010) within stance 0–60 %"), "{}", agrees.text);
        assert!(!agrees.into_swing);
        assert!((agrees.stance_share.unwrap_or(0.0) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(
            v(20, &[(10.0, 30.0, 1)], -1.0).agreement,
            Agreement::Contradicts
        );
        assert_eq!(
            v(20, &[(10.0, 30.0, 1), (40.0, 50.0, -1)], 1.0).agreement,
            Agreement::Mixed
        );
        // A cluster in swing only is not stance support: it is quoted as not counted.
        let swing = v(20, &[(70.0, 90.0, 1)], 1.0);
        assert_eq!(swing.agreement, Agreement::NoAssociation);
        assert!(
            swing
                .text
                .starts_with("hemiplegia shows no association within stance (")
                && swing
                    .text
                    .contains("no supra-threshold cluster within stance 0–60 %")
                && swing.text.contains(
                    "not counted, in swing only: 70.0–90.0 % of cycle (swing only; t +, p 0.010)"
                ),
            "{}",
            swing.text
        );
        // A cluster that only touches foot off has no stance part.
        assert_eq!(
            v(20, &[(60.0, 90.0, 1)], 1.0).agreement,
            Agreement::NoAssociation
        );
        // A whole-cycle cluster agrees on its stance part and is flagged as going
        // on into swing.
        let whole = v(20, &[(0.0, 100.0, 1)], 1.0);
        assert_eq!(whole.agreement, Agreement::Agrees);
        assert!(whole.into_swing && whole.stance_share == Some(1.0));
        assert!(
            whole.text.contains("0.0–100.0 % of cycle (stance 0.0–60.0 %, all of stance; swing 60.0–100.0 %; t +, p 0.010)"),
            "{}",
            whole.text
        );
        assert_eq!(v(20, &[], 0.0).agreement, Agreement::NoAssociation);
        let unpredicted = v(20, &[(10.0, 30.0, -1)], 0.0);
        assert_eq!(unpredicted.agreement, Agreement::Unpredicted);
        assert!(unpredicted
            .text
            .starts_with("hemiplegia shows an association the model does not predict ("));
        // Never on n < 5, whatever the clusters say; the Spearman numbers beside.
        let small = v(4, &[(10.0, 30.0, 1)], 1.0);
        assert_eq!(small.agreement, Agreement::TooFewLegs);
        assert!(
            small
                .text
                .starts_with("hemiplegia: too few legs to judge (")
                && small.text.contains("n 4 < 5"),
            "{}",
            small.text
        );
        assert!(
            small.text.contains("Spearman rho 0.30, p 0.040, n 4"),
            "{}",
            small.text
        );
        let mut c = cell(20, &[]);
        c.spm.reason = Some("zero variance".into());
        let none = group_verdict(&c, 1.0);
        assert_eq!(none.agreement, Agreement::NotComputable);
        assert!(none.text.starts_with("hemiplegia: not computable ("));
    }

    pub(crate) fn effect(stance_mean_deg: f64) -> ModelEffect {
        ModelEffect {
            muscle: Muscle::Both,
            stance_mean_deg,
            stance_min_deg: stance_mean_deg,
            stance_max_deg: stance_mean_deg,
            stance_postures_agreeing: 5,
            stance_postures: 5,
            standing_deg: stance_mean_deg,
            crouch_deg: stance_mean_deg,
        }
    }

    #[test]
    fn a_claim_that_fails_is_said_in_the_verdict_not_the_effect_asserted() {
        let p = &PROXIMAL[0];
        let failing = VariableClaims {
            claims: vec![ClaimOnVariable {
                claim: 1,
                muscle: Muscle::Soleus,
                checked: 5,
                held: 3,
                failures: vec![FailedCriterion {
                    posture: "preswing".into(),
                    expected: -1,
                    value_deg: 0.44,
                }],
            }],
            reason: None,
        };
        let (text, groups) = verdict(
            p,
            &[effect(3.84)],
            &failing,
            &[cell(20, &[(10.0, 30.0, 1)])],
        );
        assert!(
            text.starts_with("model: with both muscles this model retracts the pelvis (+3.84°, mean of 5 stance postures, 5 of 5 that way), but the paper's claim 1 (soleus: preswing +0.44°, where the paper has −; 3/5 criteria hold) fails for it in this model; hemiplegia agrees with the model's direction ("),
            "{text}"
        );
        assert_eq!(groups.len(), 1);
        let holding = VariableClaims {
            claims: vec![ClaimOnVariable {
                claim: 1,
                muscle: Muscle::Soleus,
                checked: 5,
                held: 5,
                failures: Vec::new(),
            }],
            reason: None,
        };
        let (text, _) = verdict(p, &[effect(3.84)], &holding, &[]);
        assert!(text.ends_with("5 of 5 that way); the paper's claims on it hold in this model (claim 1: 5/5 criteria)"), "{text}");
        let (text, _) = verdict(p, &[effect(0.01)], &holding, &[]);
        assert!(text.starts_with("model: no clear effect (+0.01°"), "{text}");
    }
}

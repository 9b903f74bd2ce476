//! The summary's words: each row's verdict (the model's direction against the
//! SPM{t} clusters within stance, the Spearman numbers beside) and the
//! explanation of crouch attenuation against the measured stance flexion.

use super::*;

pub(super) fn verdict(p: &Proximal, model: &[ModelEffect], clinic: &[ClinicCell]) -> String {
    let Some(both) = model.iter().find(|m| m.muscle == Muscle::Both) else {
        return "model: no run with both muscles".into();
    };
    let direction = if both.stance_mean_deg.abs() < NO_EFFECT_DEG {
        0.0
    } else {
        both.stance_mean_deg.signum()
    };
    let model_text = match direction {
        d if d > 0.0 => format!(
            "model: plantarflexor overactivity {} ({:+.2}° with both muscles, mean of {} stance postures)",
            p.positive, both.stance_mean_deg, both.stance_postures
        ),
        d if d < 0.0 => format!(
            "model: plantarflexor overactivity {} ({:+.2}° with both muscles, mean of {} stance postures)",
            p.negative, both.stance_mean_deg, both.stance_postures
        ),
        _ => format!(
            "model: no clear effect ({:+.2}° with both muscles, mean of {} stance postures)",
            both.stance_mean_deg, both.stance_postures
        ),
    };
    let mut parts = vec![model_text];
    for cell in clinic.iter().filter(|c| c.window == "stance") {
        parts.push(group_verdict(cell, direction));
    }
    parts.join("; ")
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

/// A cluster as the verdict quotes it: `12.3–40.1 % (t +, p 0.004)`.
pub(super) fn cluster_text(c: &CellCluster) -> String {
    format!(
        "{:.1}–{:.1} % (t {}, p {})",
        c.start_pct,
        c.end_pct,
        if c.sign > 0 { "+" } else { "−" },
        format_p(c.p, PStyle::Threshold)
    )
}

/// One group's verdict: SPM{t} clusters within the window against the model's
/// `direction` (+1, −1, or 0 for no clear effect), never on fewer than
/// [`SMALL_N`] legs; the Spearman numbers quoted beside.
pub(super) fn group_verdict(cell: &ClinicCell, direction: f64) -> String {
    let spm = &cell.spm;
    let rho = spearman_text(cell);
    let basis = |detail: String| format!("{}, on {}: {detail}; {rho}", spm.method, spm.x);
    if let Some(reason) = &spm.reason {
        return format!(
            "{}: not computable ({})",
            cell.group,
            basis(format!("{reason}, n {}", spm.n))
        );
    }
    let n_min = spm.n.min(cell.n);
    if n_min < SMALL_N {
        return format!(
            "{}: too few legs to judge ({})",
            cell.group,
            basis(format!("n {} < {SMALL_N}", spm.n))
        );
    }
    let window = spm
        .window_pct
        .map(|[a, b]| format!("{a:.0}–{b:.0} %"))
        .unwrap_or_else(|| "?".into());
    let inside: Vec<&CellCluster> = spm.clusters.iter().filter(|c| c.in_window).collect();
    let list = |cs: &[&CellCluster]| {
        cs.iter()
            .map(|c| cluster_text(c))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let t_star = spm.threshold.map_or("?".into(), |t| format!("{t:.2}"));
    let none = format!(
        "no supra-threshold cluster within stance {window} (t* ±{t_star}), n {}",
        spm.n
    );
    let within =
        |cs: &[&CellCluster]| format!("cluster {} within stance {window}, n {}", list(cs), spm.n);
    let (word, detail) = if direction == 0.0 {
        if inside.is_empty() {
            ("does not", none)
        } else {
            (
                "shows an association the model does not predict",
                within(&inside),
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
            (true, true) => ("does not", none),
            (false, true) => ("agrees", within(&agree)),
            (true, false) => ("contradicts it", within(&against)),
            (false, false) => (
                "is mixed",
                format!(
                    "agrees over {}, contradicts over {} within stance {window}, n {}",
                    list(&agree),
                    list(&against),
                    spm.n
                ),
            ),
        }
    };
    format!("{} {word} ({})", cell.group, basis(detail))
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
mod tests {
    use super::*;

    fn cell(n: usize, clusters: &[(f64, f64, i8)]) -> ClinicCell {
        ClinicCell {
            group: "hemiplegia".into(),
            window: "stance".into(),
            y: Parameter::PelvicRetraction,
            sign: 1.0,
            n,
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
                window_pct: Some([0.0, 60.0]),
                threshold: Some(3.0),
                clusters: clusters
                    .iter()
                    .map(|&(a, b, sign)| CellCluster {
                        start_pct: a,
                        end_pct: b,
                        extent_pct: b - a,
                        p: 0.01,
                        sign,
                        in_window: a <= 60.0 && b >= 0.0,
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
        assert!(v(20, &[(10.0, 30.0, 1)], 1.0).starts_with("hemiplegia agrees (SPM{t} regression, RFT, α 0.05, on ankle_plantarflexion@stance: cluster 10.0–30.0 % (t +, p 0.010)"));
        assert!(v(20, &[(10.0, 30.0, 1)], -1.0).starts_with("hemiplegia contradicts it ("));
        assert!(
            v(20, &[(10.0, 30.0, 1), (40.0, 50.0, -1)], 1.0).starts_with("hemiplegia is mixed (")
        );
        // A cluster in swing only does not count.
        let swing = v(20, &[(70.0, 90.0, 1)], 1.0);
        assert!(
            swing.starts_with("hemiplegia does not (")
                && swing.contains("no supra-threshold cluster within stance 0–60 %"),
            "{swing}"
        );
        assert!(v(20, &[], 0.0).starts_with("hemiplegia does not ("));
        assert!(v(20, &[(10.0, 30.0, -1)], 0.0)
            .starts_with("hemiplegia shows an association the model does not predict ("));
        // Never on n < 5, whatever the clusters say; the Spearman numbers beside.
        let small = v(4, &[(10.0, 30.0, 1)], 1.0);
        assert!(
            small.starts_with("hemiplegia: too few legs to judge (") && small.contains("n 4 < 5"),
            "{small}"
        );
        assert!(small.contains("Spearman rho 0.30, p 0.040, n 4"), "{small}");
        let mut c = cell(20, &[]);
        c.spm.reason = Some("zero variance".into());
        assert!(group_verdict(&c, 1.0).starts_with("hemiplegia: not computable ("));
    }
}

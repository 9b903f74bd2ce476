//! The summary's tables: model beside clinic, the paper's claims, verdicts,
//! conclusions, crouch attenuation, stance flexion and the explanation.

use triceps_sim::Muscle;

use crate::summary::{cluster_text, SummaryReport};
use crate::table_model::{Cell, Table};

/// The summary: model beside clinic, the paper's claims against the summary's runs,
/// verdicts, one conclusion per group, crouch attenuation, stance flexion, the
/// explanation.
pub fn summary_tables(r: &SummaryReport) -> Vec<Table> {
    let condition = r
        .condition
        .as_deref()
        .map(|c| format!(", condition {c}"))
        .unwrap_or_default();
    let mut main = Table::new(
        "summary",
        &format!(
            "Model ({} postures): change of each proximal variable in deg, mean of the {} stance postures, and in crouch — study {}{}",
            r.posture_set,
            r.stance_postures.len(),
            r.data.study,
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "soleus (deg)",
            "gastrocnemius (deg)",
            "both (deg)",
            "both, crouch (deg)",
        ],
    );
    let mut clinic = Table::new(
        "summary_clinic",
        &format!(
            "Clinic: Spearman rho of ankle plantarflexion with the variable, per group{condition} (hip_extension = −hip_flexion){}",
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "group",
            "stance rho",
            "stance p",
            "stance n",
            "mid-stance rho",
            "mid-stance p",
            "mid-stance n",
        ],
    );
    for row in &r.rows {
        let m = |muscle: Muscle| row.model.iter().find(|e| e.muscle == muscle);
        main.push(vec![
            row.variable.into(),
            Cell::signed(m(Muscle::Soleus).map(|e| e.stance_mean_deg), 2),
            Cell::signed(m(Muscle::Gastrocnemius).map(|e| e.stance_mean_deg), 2),
            Cell::signed(m(Muscle::Both).map(|e| e.stance_mean_deg), 2),
            Cell::signed(m(Muscle::Both).map(|e| e.crouch_deg), 2),
        ]);
        for g in &r.groups {
            let cell = |w: &str| row.clinic.iter().find(|c| &c.group == g && c.window == w);
            let (st, mid) = (cell("stance"), cell("midstance"));
            clinic.push(vec![
                row.variable.into(),
                g.clone().into(),
                Cell::num(st.and_then(|c| c.rho), 2),
                Cell::p(st.and_then(|c| c.p)),
                Cell::Count(st.map_or(0, |c| c.n)),
                Cell::num(mid.and_then(|c| c.rho), 2),
                Cell::p(mid.and_then(|c| c.p)),
                Cell::Count(mid.map_or(0, |c| c.n)),
            ]);
        }
    }
    let mut spm = Table::new(
        "summary_spm",
        &format!(
            "Clinic over the cycle: {}, per group{condition}, of the variable's curve on the legs' ankle plantarflexion averaged over the window (x = ankle_plantarflexion@window; hip_extension = −hip_flexion: the SPM{{t}} of hip_flexion, sign flipped){}",
            crate::summary::SPM_METHOD,
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &[
            "variable",
            "group",
            "window (% of cycle)",
            "stance (% of cycle)",
            "n",
            "t*",
            "clusters within the window (% of cycle; stance part; t sign, p)",
            "clusters outside",
        ],
    );
    for row in &r.rows {
        for g in &r.groups {
            for c in row.clinic.iter().filter(|c| &c.group == g) {
                let s = &c.spm;
                let list = |inside: bool| -> String {
                    let parts: Vec<String> = s
                        .clusters
                        .iter()
                        .filter(|k| k.in_window == inside)
                        .map(cluster_text)
                        .collect();
                    if parts.is_empty() {
                        "none".into()
                    } else {
                        parts.join("; ")
                    }
                };
                let (inside, outside) = match &s.reason {
                    Some(reason) => (format!("not computable: {reason}"), String::new()),
                    None => (list(true), list(false)),
                };
                let window = s.x.split_once('@').map_or("", |(_, w)| w);
                spm.push(vec![
                    row.variable.into(),
                    g.clone().into(),
                    s.window_pct
                        .map_or_else(
                            || window.to_owned(),
                            |[a, b]| format!("{window} {a:.0}–{b:.0}"),
                        )
                        .into(),
                    s.stance_pct
                        .map_or_else(String::new, |[a, b]| format!("{a:.0}–{b:.0}"))
                        .into(),
                    Cell::Count(s.n),
                    Cell::num(s.threshold, 2),
                    inside.into(),
                    outside.into(),
                ]);
            }
        }
    }
    let mut verdicts = Table::new(
        "summary_verdicts",
        &format!(
            "Verdicts (stance): the model's direction with both muscles and the paper's claims on the variable; {} clusters within stance (0 % to the group's mean foot off; each by its stance part, the whole range alongside) against the model's direction (never on n < {}); Spearman beside",
            crate::summary::SPM_METHOD,
            gaitstats::analysis::SMALL_N
        ),
        &["variable", "verdict"],
    );
    for row in &r.rows {
        verdicts.push(vec![row.variable.into(), row.verdict.clone().into()]);
    }
    let mut conclusions = Table::new(
        "summary_conclusions",
        &format!(
            "Conclusions: per group, what the pattern is consistent with (a direct effect of triceps overactivity or a compensation), how strong the evidence is and what the model's uncertainty does to it{}",
            if r.data.synthetic_sample { " — SYNTHETIC sample, not patient data" } else { "" }
        ),
        &["group", "pattern", "conclusion"],
    );
    for c in &r.conclusions {
        let pattern = serde_json::to_value(c.pattern)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        conclusions.push(vec![
            c.group.clone().into(),
            pattern.into(),
            c.text.clone().into(),
        ]);
    }
    let mut claims = super::model::claims_table(&r.claims);
    if let Some(reason) = &r.claims_reason {
        claims.title = format!("{} — not evaluated: {reason}", claims.title);
    }
    let mut att = Table::new(
        "summary_attenuation",
        "Model: proximal effect in crouch against upright (sum of |change| of the six hip and pelvis angles)",
        &[
            "muscle",
            "standing (deg)",
            "stance postures, mean (deg)",
            "crouch (deg)",
            "crouch / standing",
        ],
    );
    for a in &r.attenuation {
        att.push(vec![
            a.muscle.name().into(),
            Cell::num(Some(a.standing_sum_abs_deg), 2),
            Cell::num(Some(a.stance_mean_sum_abs_deg), 2),
            Cell::num(Some(a.crouch_sum_abs_deg), 2),
            Cell::num(a.crouch_over_standing, 2),
        ]);
    }
    let mut flex = Table::new(
        "summary_flexion",
        "Clinic: flexion in stance by group (Student's t-test)",
        &[
            "parameter",
            "window",
            "group a (n)",
            "mean a (deg)",
            "group b (n)",
            "mean b (deg)",
            "a − b (deg)",
            "p",
        ],
    );
    for f in &r.flexion {
        flex.push(vec![
            f.parameter.name().into(),
            f.window.clone().into(),
            format!("{} {}", f.group_a, f.n_a).into(),
            Cell::num(f.mean_a, 2),
            format!("{} {}", f.group_b, f.n_b).into(),
            Cell::num(f.mean_b, 2),
            Cell::num(f.mean_diff, 2),
            Cell::p(f.p),
        ]);
    }
    let mut why = Table::new(
        "summary_explanation",
        "Why the groups may differ",
        &["explanation"],
    );
    why.push(vec![r.explanation.clone().into()]);
    vec![
        main,
        clinic,
        spm,
        claims,
        verdicts,
        conclusions,
        att,
        flex,
        why,
    ]
}

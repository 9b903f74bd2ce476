//! The summary's tables: model beside clinic, verdicts, crouch attenuation,
//! stance flexion and the explanation.

use triceps_sim::Muscle;

use crate::summary::SummaryReport;
use crate::table_model::{Cell, Table};

/// The summary: model beside clinic, verdicts, crouch attenuation, stance flexion,
/// the explanation.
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
            "n",
            "t*",
            "clusters within (% of cycle; t sign, p)",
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
                        .map(|k| {
                            format!(
                                "{:.1}–{:.1} ({}, p {})",
                                k.start_pct,
                                k.end_pct,
                                if k.sign > 0 { "+" } else { "−" },
                                crate::p_value::format_p(k.p, crate::p_value::PStyle::Threshold)
                            )
                        })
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
            "Verdicts (stance): {} clusters within stance against the model's direction (never on n < {}); Spearman beside",
            crate::summary::SPM_METHOD,
            gaitstats::analysis::SMALL_N
        ),
        &["variable", "verdict"],
    );
    for row in &r.rows {
        verdicts.push(vec![row.variable.into(), row.verdict.clone().into()]);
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
    vec![main, clinic, spm, verdicts, att, flex, why]
}

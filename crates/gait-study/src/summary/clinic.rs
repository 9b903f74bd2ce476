//! The clinic's side of the summary: the SPM{t} regressions of each proximal
//! variable's curve on plantarflexion, and each row's clinic cells.

use super::stance::split_at_foot_off;
use super::*;

/// The regressions the verdicts read: per window of [`SUMMARY_WINDOWS`], group and
/// proximal variable, its curve on the legs' plantarflexion over that window (the
/// study's first condition, its unit of analysis), RFT at α 0.05, two-tailed.
pub(super) struct Regressions {
    /// (window, the window's definition, the records; empty when a curve is absent).
    by_window: Vec<(String, Window, Vec<RegressionCurves>)>,
    /// The clinical parameters whose kinematics column is missing.
    absent: Vec<Parameter>,
}

pub(super) fn summary_regressions(study: &Study, clinic: &ClinicInput<'_>) -> Result<Regressions> {
    let analysis = study.analysis_config();
    let config = CurvesConfig {
        condition: study.conditions().first().cloned(),
        unit: analysis.unit,
        // Alpha's default is 0.05 = ALPHA (tested below).
        alpha: Alpha::default(),
        method: CurveMethod::Spm,
        tails: Tails::Two,
        ..CurvesConfig::default()
    };
    let has = |p: Parameter| {
        p.curve_source()
            .is_some_and(|(c, _)| clinic.kinematics.columns().contains(&c))
    };
    let present: Vec<Parameter> = PROXIMAL
        .iter()
        .map(|p| p.clinic)
        .filter(|p| has(*p))
        .collect();
    let absent = PROXIMAL
        .iter()
        .map(|p| p.clinic)
        .filter(|p| !has(*p))
        .collect();
    let groups = study.group_names();
    let mut by_window = Vec::new();
    for w in SUMMARY_WINDOWS {
        let window = analysis
            .windows
            .iter()
            .find(|x| x.name() == w)
            .cloned()
            .ok_or_else(|| {
                StudyError::study(format!(
                    "the summary needs the window `{w}`, which study `{}` does not define",
                    study.name()
                ))
            })?;
        let records = if has(Parameter::AnklePlantarflexion) {
            regression_curves(
                clinic.cohort,
                clinic.kinematics,
                &groups,
                &present,
                Parameter::AnklePlantarflexion,
                &window,
                &config,
            )
        } else {
            Vec::new()
        };
        by_window.push((w.to_owned(), window, records));
    }
    Ok(Regressions { by_window, absent })
}

/// The SPM{t} of `p`'s curve in `group` over `window`, in the model variable's sign.
pub(super) fn cell_spm(p: &Proximal, group: &str, window: &str, regs: &Regressions) -> CellSpm {
    let x = format!("{}@{window}", Parameter::AnklePlantarflexion.name());
    let note = (p.sign < 0.0).then(|| {
        format!(
            "{} has no curve of its own: the SPM{{t}} of {} with its sign flipped ({} = −{})",
            p.model,
            p.clinic.name(),
            p.model,
            p.clinic.name()
        )
    });
    let mut cell = CellSpm {
        method: SPM_METHOD,
        x,
        curve: p.clinic,
        sign: p.sign,
        n: 0,
        window_pct: None,
        stance_pct: None,
        threshold: None,
        clusters: Vec::new(),
        reason: None,
        note,
    };
    let Some((_, def, records)) = regs.by_window.iter().find(|(w, _, _)| w == window) else {
        cell.reason = Some(format!("no window `{window}`"));
        return cell;
    };
    if regs.absent.contains(&p.clinic) || records.is_empty() {
        let missing = if regs.absent.contains(&p.clinic) {
            p.clinic
        } else {
            Parameter::AnklePlantarflexion
        };
        cell.reason = Some(format!(
            "the kinematics have no `{}` column (needed for {})",
            missing.curve_source().map_or("", |(c, _)| c.name()),
            missing.name()
        ));
        return cell;
    }
    let Some(r) = records
        .iter()
        .find(|r| r.group == group && r.variable == p.clinic)
    else {
        cell.reason = Some("not in the regressions".into());
        return cell;
    };
    cell.n = r.n;
    cell.window_pct = match def.span() {
        Span::Fixed { start_pct, end_pct } => Some([start_pct, end_pct]),
        _ => r.toe_off_pct.map(|t| {
            let (a, b) = def.bounds(t);
            [a, b]
        }),
    };
    cell.stance_pct = r.toe_off_pct.map(|t| [0.0, t]);
    cell.threshold = r.spm.threshold;
    cell.reason = r.spm.reason.clone();
    cell.clusters = r
        .spm
        .clusters
        .iter()
        .map(|c| {
            let (stance_part_pct, stance_share, swing_part_pct) =
                split_at_foot_off(c.start_pct, c.end_pct, cell.stance_pct);
            CellCluster {
                start_pct: c.start_pct,
                end_pct: c.end_pct,
                extent_pct: c.extent_pct,
                p: c.p,
                sign: if p.sign < 0.0 { -c.sign } else { c.sign },
                in_window: cell
                    .window_pct
                    .is_some_and(|[a, b]| c.start_pct <= b && c.end_pct >= a),
                stance_part_pct,
                stance_share,
                swing_part_pct,
            }
        })
        .collect();
    cell
}

pub(super) fn summary_row(
    p: &Proximal,
    runs: &[RunResult],
    analysis: &AnalysisReport,
    groups: &[String],
    regs: &Regressions,
    model_claims: VariableClaims,
) -> SummaryRow {
    let model: Vec<ModelEffect> = Muscle::ALL
        .iter()
        .map(|m| model_effect(p, *m, runs))
        .collect();
    let mut clinic = Vec::new();
    for group in groups {
        for window in SUMMARY_WINDOWS {
            let row = analysis.correlations.iter().find(|c| {
                c.group == *group
                    && c.window.as_deref() == Some(window)
                    && c.x == Parameter::AnklePlantarflexion
                    && c.y == p.clinic
            });
            clinic.push(match row {
                Some(c) => ClinicCell {
                    group: group.clone(),
                    window: window.into(),
                    y: p.clinic,
                    sign: p.sign,
                    n: c.stats.n,
                    patients: c.patients,
                    patients_with_two_legs: c.patients_with_two_legs,
                    rho: c.stats.rho.map(|r| p.sign * r),
                    p: c.stats.p,
                    p_method: c
                        .stats
                        .p_method
                        .and_then(|m| serde_json::to_value(m).ok())
                        .and_then(|v| v.as_str().map(str::to_owned)),
                    reason: c.stats.reason.clone(),
                    spm: cell_spm(p, group, window, regs),
                },
                None => ClinicCell {
                    group: group.clone(),
                    window: window.into(),
                    y: p.clinic,
                    sign: p.sign,
                    n: 0,
                    patients: 0,
                    patients_with_two_legs: 0,
                    rho: None,
                    p: None,
                    p_method: None,
                    reason: Some("not in the analysis".into()),
                    spm: cell_spm(p, group, window, regs),
                },
            });
        }
    }
    let (verdict, groups) = verdict(p, &model, &model_claims, &clinic);
    SummaryRow {
        variable: p.model,
        model,
        clinic,
        model_claims,
        groups,
        verdict,
    }
}

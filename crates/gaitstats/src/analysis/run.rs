//! [`run`]: the descriptives, correlations and comparisons of an
//! [`AnalysisConfig`] on a cohort, their p-values adjusted as one family.

use crate::cohort::Cohort;
use crate::ingest::kinematics::Kinematics;
use crate::ingest::legs::LegsTable;
use crate::measure::{key_name, Measure};
use crate::normative::{NormativeTable, DEFAULT_SPEED};
use crate::params::ParamTable;
use crate::stats::{
    self, adjust_available, small_sample_note, ComparisonRecord, DescriptivesRecord, Input,
    NoteWording, PValue, SpearmanRecord, Variance, CONFIDENCE_LEVEL,
};
use crate::variable::Parameter;

use super::config::{AnalysisConfig, AnalysisError, ComparisonDesign, CorrMethod, Test};
use super::gather::{absent_reason, present, Context, Field, LegInputs};
use super::rows::{
    AnalysisReport, ComparisonRow, CorrelationRow, DescriptiveRow, Settings, Skipped,
};
use super::{clustered, paired};

/// The unpaired test `test` of `a` against `b` (Student unless Welch or Mann–Whitney
/// is asked), with the report's wording of the small-sample note.
fn unpaired_stats(test: Test, a: &[f64], b: &[f64]) -> ComparisonRecord {
    let test = match test {
        Test::Welch | Test::MannWhitney => test,
        _ => Test::Student,
    };
    let mut stats = stats::compare(test, a, b);
    stats.note = small_sample_note(
        &[(Input::GroupA, a.len()), (Input::GroupB, b.len())],
        NoteWording::GroupSizes,
    );
    stats
}

/// The measure over window `w` of a spec (the mean for a leg-level parameter).
fn measure_of(config: &AnalysisConfig, w: Option<usize>) -> Measure {
    w.map_or(Measure::Mean, |w| config.windows[w].measure())
}

fn p_value_settings(p: PValue) -> (&'static str, Option<u64>, Option<u64>) {
    match p {
        PValue::Exact(perm) => ("permutation", Some(perm.permutations()), Some(perm.seed())),
        PValue::Auto => ("auto", None, None),
        _ => ("t_approx", None, None),
    }
}

/// Runs `config` on the included legs of `cohort` (`legs` supplies age and body
/// mass, `kinematics` the curves).
///
/// Errors only on a set-up problem (a window name not in `config.windows`); data
/// on which a statistic is undefined give records with nulls and reasons.
pub fn run(
    cohort: &Cohort,
    kinematics: &Kinematics,
    legs: &LegsTable,
    config: &AnalysisConfig,
) -> Result<AnalysisReport, AnalysisError> {
    run_with(cohort, kinematics, legs, config, LegInputs::default())
}

/// [`run`] with the inputs of the leg-level parameters (`gps`, `gvs_*`
/// against `inputs.normative`, the spatiotemporal parameters from
/// `inputs.spatiotemporal`). Asking for a parameter whose data the inputs lack (an
/// optional kinematics column, a spatiotemporal table or column) is an error
/// naming the parameter and the file.
pub fn run_with(
    cohort: &Cohort,
    kinematics: &Kinematics,
    legs: &LegsTable,
    config: &AnalysisConfig,
    inputs: LegInputs<'_>,
) -> Result<AnalysisReport, AnalysisError> {
    let asked: Vec<Parameter> = config
        .correlations
        .iter()
        .flat_map(|c| [c.x, c.y])
        .chain(config.comparisons.iter().map(|c| c.parameter))
        .chain(config.paired.iter().map(|c| c.parameter))
        .collect();
    for p in &asked {
        inputs.check(kinematics, *p)?;
    }
    let mut skipped = Vec::new();
    let mut corr_specs = Vec::new();
    for c in &config.correlations {
        let w = config.spec_window(c.window.as_deref(), &[c.x, c.y])?;
        match [c.x, c.y].into_iter().find(|p| !present(kinematics, *p)) {
            Some(p) => skipped.push(Skipped {
                kind: "correlation",
                what: format!("{} vs {}", c.x, c.y),
                window: c.window.clone(),
                reason: absent_reason(p),
            }),
            None => corr_specs.push((c, w)),
        }
    }
    let mut comp_specs = Vec::new();
    for c in &config.comparisons {
        let w = config.spec_window(c.window.as_deref(), &[c.parameter])?;
        if present(kinematics, c.parameter) {
            comp_specs.push((c, w));
        } else {
            skipped.push(Skipped {
                kind: "comparison",
                what: c.parameter.name().to_owned(),
                window: c.window.clone(),
                reason: absent_reason(c.parameter),
            });
        }
    }

    let mut paired_specs = Vec::new();
    for c in &config.paired {
        let w = config.spec_window(c.window.as_deref(), &[c.parameter])?;
        if !c.test.is_paired() && !c.test.is_mixed() {
            return Err(AnalysisError::Design(format!(
                "{} is not a paired test (paired designs use paired_t, wilcoxon or lmm)",
                c.test.name()
            )));
        }
        if present(kinematics, c.parameter) {
            paired_specs.push((c, w));
        } else {
            skipped.push(Skipped {
                kind: "comparison",
                what: c.parameter.name().to_owned(),
                window: c.window.clone(),
                reason: absent_reason(c.parameter),
            });
        }
    }
    for c in &config.comparisons {
        if c.test.is_some_and(Test::is_paired) {
            return Err(AnalysisError::Design(format!(
                "{} is a paired test: an unpaired comparison uses student, welch or mann_whitney",
                c.test.map_or("", Test::name)
            )));
        }
    }

    let mut table = ParamTable::compute(cohort, kinematics, &config.windows);
    if asked
        .iter()
        .any(|p| matches!(p, Parameter::Gps | Parameter::Gvs(_)))
    {
        let shipped;
        let set = match inputs.normative {
            Some(s) => s,
            None => {
                shipped = NormativeTable::schwartz2008()
                    .and_then(|t| t.at_speed(DEFAULT_SPEED))
                    .map_err(|e| AnalysisError::Normative(e.to_string()))?;
                &shipped
            }
        };
        table = table
            .with_gait_indices(kinematics, set)
            .map_err(|e| AnalysisError::Normative(e.to_string()))?;
    }
    if let Some(st) = inputs.spatiotemporal {
        table = table.with_spatiotemporal(st);
    }
    if let Some(controls) = inputs
        .gdi_controls
        .filter(|_| asked.contains(&Parameter::Gdi))
    {
        table = table
            .with_gdi(kinematics, controls)
            .map_err(|e| AnalysisError::MissingData {
                parameter: Parameter::Gdi.name().to_owned(),
                reason: e.to_string(),
            })?;
    }
    let ctx = Context::new(cohort, legs, &table, &config.windows, config.unit);

    // Descriptives: every parameter × window used, then age and body mass.
    let mut fields: Vec<Field> = Vec::new();
    let mut use_field = |f: Field| {
        if !fields.contains(&f) {
            fields.push(f);
        }
    };
    for (c, w) in &corr_specs {
        use_field(Field::of(c.x, *w));
        use_field(Field::of(c.y, *w));
    }
    for (c, w) in &comp_specs {
        use_field(Field::of(c.parameter, *w));
    }
    for (c, w) in &paired_specs {
        use_field(Field::of(c.parameter, *w));
    }
    fields.push(Field::Age);
    fields.push(Field::Mass);
    // With conditions, each group is described in each condition (in order of
    // first appearance among the included legs): the legs of different
    // conditions are the same legs measured twice, never pooled.
    let mut conditions: Vec<Option<String>> = Vec::new();
    for inc in cohort.included() {
        if !conditions.contains(&inc.key.condition) {
            conditions.push(inc.key.condition.clone());
        }
    }
    if conditions.is_empty() {
        conditions.push(None);
    }
    let mut descriptives = Vec::new();
    for (group, condition) in config
        .groups()
        .into_iter()
        .flat_map(|g| conditions.iter().map(move |c| (g.clone(), c.clone())))
    {
        for f in &fields {
            let g = ctx.gather(&group, condition.as_deref(), &[*f]);
            let mut stats = DescriptivesRecord::compute(&g.values[0]);
            if let Some(r) = ctx.missing_group(&group) {
                stats.reason = Some(r);
            }
            let (parameter, window, unit, measure) = match f {
                Field::Param(p, w) => {
                    let m = measure_of(config, *w);
                    (
                        p.name().to_owned(),
                        w.map(|w| config.windows[w].name().to_owned()),
                        m.unit(*p),
                        m,
                    )
                }
                Field::Age => ("age_years".to_owned(), None, "years", Measure::Mean),
                Field::Mass => ("body_mass_kg".to_owned(), None, "kg", Measure::Mean),
            };
            descriptives.push(DescriptiveRow {
                group: group.clone(),
                condition: condition.clone(),
                parameter,
                window,
                measure,
                unit,
                stats,
                legs: g.legs,
                patients: g.patients,
                patients_with_two_legs: g.patients_with_two_legs,
                left_out: g.left_out,
            });
        }
    }

    let mut correlations: Vec<CorrelationRow> = corr_specs
        .iter()
        .map(|(c, w)| {
            if let Some(mut row) = clustered::correlation(&ctx, c, *w, config.p_value) {
                row.measure = measure_of(config, *w);
                return row;
            }
            let g = ctx.gather(
                &c.group,
                c.condition.as_deref(),
                &[Field::of(c.x, *w), Field::of(c.y, *w)],
            );
            let mut stats = match c.method {
                CorrMethod::Spearman => {
                    SpearmanRecord::compute(&g.values[0], &g.values[1], config.p_value)
                }
                _ => paired::pearson_record(&g.values[0], &g.values[1]),
            };
            if let Some(r) = ctx.missing_group(&c.group) {
                stats.reason = Some(r);
            }
            CorrelationRow {
                group: c.group.clone(),
                window: c.window.as_deref().map(key_name),
                measure: measure_of(config, *w),
                x: c.x,
                y: c.y,
                condition: c.condition.clone(),
                method: c.method,
                stats,
                p_adjusted: None,
                legs: g.legs,
                patients: g.patients,
                patients_with_two_legs: g.patients_with_two_legs,
                left_out: g.left_out,
                clustered: None,
            }
        })
        .collect();

    let mut comparisons: Vec<ComparisonRow> = comp_specs
        .iter()
        .map(|(c, w)| {
            if c.test.is_some_and(Test::is_mixed) {
                let (stats, n, left_out) = clustered::unpaired_mixed(&ctx, c, *w);
                return ComparisonRow {
                    parameter: c.parameter,
                    window: c.window.as_deref().map(key_name),
                    measure: measure_of(config, *w),
                    unit: measure_of(config, *w).unit(c.parameter),
                    design: ComparisonDesign::Unpaired,
                    group_a: c.group_a.clone(),
                    group_b: c.group_b.clone(),
                    group: None,
                    condition_a: c.condition.clone(),
                    condition_b: c.condition.clone(),
                    stats,
                    p_adjusted: None,
                    legs_a: n.legs_a,
                    legs_b: n.legs_b,
                    patients_a: n.patients_a,
                    patients_b: n.patients_b,
                    patients_with_two_legs: n.patients_with_two_legs,
                    left_out,
                    unmatched: Vec::new(),
                };
            }
            let f = [Field::of(c.parameter, *w)];
            let a = ctx.gather(&c.group_a, c.condition.as_deref(), &f);
            let b = ctx.gather(&c.group_b, c.condition.as_deref(), &f);
            let test = c.test.unwrap_or(match config.variance {
                Variance::Welch => Test::Welch,
                _ => Test::Student,
            });
            let mut stats = unpaired_stats(test, &a.values[0], &b.values[0]);
            if let Some(r) = ctx
                .missing_group(&c.group_a)
                .or_else(|| ctx.missing_group(&c.group_b))
            {
                stats.reason = Some(r);
            }
            let mut left_out = a.left_out;
            left_out.extend(b.left_out);
            ComparisonRow {
                parameter: c.parameter,
                window: c.window.as_deref().map(key_name),
                measure: measure_of(config, *w),
                unit: measure_of(config, *w).unit(c.parameter),
                design: ComparisonDesign::Unpaired,
                group_a: c.group_a.clone(),
                group_b: c.group_b.clone(),
                group: None,
                condition_a: c.condition.clone(),
                condition_b: c.condition.clone(),
                stats,
                p_adjusted: None,
                legs_a: a.legs,
                legs_b: b.legs,
                patients_a: a.patients,
                patients_b: b.patients,
                patients_with_two_legs: a.patients_with_two_legs + b.patients_with_two_legs,
                left_out,
                unmatched: Vec::new(),
            }
        })
        .collect();
    for (spec, w) in &paired_specs {
        comparisons.push(paired::compare(&ctx, spec, *w));
    }

    // One family: every computable p of the report.
    let ps: Vec<Option<f64>> = correlations
        .iter()
        .map(|c| c.stats.p)
        .chain(comparisons.iter().map(|c| c.stats.p))
        .collect();
    let adjusted = adjust_available(&ps, config.adjust).map_err(|source| AnalysisError::Stats {
        context: "adjusting p-values",
        source,
    })?;
    let slots = correlations
        .iter_mut()
        .map(|c| &mut c.p_adjusted)
        .chain(comparisons.iter_mut().map(|c| &mut c.p_adjusted));
    for (slot, q) in slots.zip(adjusted) {
        *slot = q;
    }

    let (spearman_p, permutations, seed) = p_value_settings(config.p_value);
    Ok(AnalysisReport {
        cohort: cohort.report().clone(),
        settings: Settings {
            unit: config.unit,
            test: config.variance,
            spearman_p,
            permutations,
            seed,
            adjust: config.adjust,
            confidence_level: CONFIDENCE_LEVEL,
        },
        windows: config.windows.clone(),
        descriptives,
        correlations,
        comparisons,
        skipped,
    })
}

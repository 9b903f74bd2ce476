//! The comparison of curves over the gait cycle between two groups ([`curves`]):
//! pointwise and SPM{t}, with the groups' mean curves and toe-off.

use std::collections::BTreeSet;
use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use crate::cohort::{Cohort, CohortReport};
use crate::ingest::kinematics::{Kinematics, GRID_LEN};
use crate::ingest::legs::LegsTable;
use crate::params::{self};
use crate::stats::spm::{Method, SpmDesign, SpmPermutations, SpmRecord, SpmT, Tails};
use crate::stats::{
    pointwise, Alpha, Curves, DescriptivesRecord, NotComputable, SampleRecord, Stretch, Variance,
};
use crate::variable::Parameter;
use crate::window::Window;

use super::ancova_curves::{normality_record, CovariateData};
use super::anova_curves::{anova_curves, AnovaSpec};
use super::config::{AnalysisError, Unit, GROUP_A, GROUP_B};
use super::curve_ci::CurveCi;
use super::design_curves::{design_curves, CurveDesignSpec, DesignEntry};
use super::gather::LegInputs;
use super::gather::{absent_reason, by_unit, missing_group, present};
use super::hotelling_curves::{hotelling_curves, HotellingSpec};
use super::regression::regression;
use super::rows::{LeftOut, Skipped};
use crate::stats::spm::{ci_twosample, CiDatum, CiKind};

/// The variables of [`curves`] by default (the paper's Fig. 3 and the study's
/// variables): hip flexion, knee flexion, ankle plantarflexion, hip internal
/// rotation, pelvic retraction, foot progression — all in the paper's signs.
pub const DEFAULT_CURVE_VARIABLES: [Parameter; 6] = [
    Parameter::HipFlexion,
    Parameter::KneeFlexion,
    Parameter::AnklePlantarflexion,
    Parameter::HipInternalRotation,
    Parameter::PelvicRetraction,
    Parameter::FootProgression,
];

/// What [`curves`] compares.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesConfig {
    /// Variables, in output order (default [`DEFAULT_CURVE_VARIABLES`]).
    pub variables: Vec<Parameter>,
    /// Default `hemiplegia`.
    pub group_a: String,
    /// Default `diplegia`.
    pub group_b: String,
    /// Compare group a with group b (default true). False: only the paired designs
    /// (`designs`), for a study that asks no comparison between groups — one group
    /// paired by condition or visit; `group_a` and `group_b` are then not read.
    pub between_groups: bool,
    /// Leg (default) or patient (a patient's curves averaged sample by sample).
    pub unit: Unit,
    /// Student (default) or Welch at each sample.
    pub variance: Variance,
    /// Significance level of the SPM inference and of the uncorrected stretches
    /// (default 0.05).
    pub alpha: Alpha,
    /// Only legs in this condition (`None`: every leg; a study with conditions
    /// compares one condition at a time).
    pub condition: Option<String>,
    /// How the curves are compared (default [`CurveMethod::Spm`]).
    pub method: CurveMethod,
    /// Two-tailed (default) or one-tailed (a above b, positive slope) SPM inference.
    pub tails: Tails,
    /// Monte-Carlo plan of [`CurveMethod::SpmPermutation`] above 10,000 permutations.
    pub permutations: SpmPermutations,
    /// Regress each variable's curve, per group, on this per-leg scalar (a parameter
    /// averaged over a window), e.g. ankle plantarflexion over stance; inferred by
    /// `method` (RFT when the method is pointwise).
    pub regress_on: Option<(Parameter, Window)>,
    /// The study's paired designs compared over the cycle ([`curves_with_legs`]; they
    /// need the legs table's `involved`): one SPM{t} of a − b per design and variable.
    pub designs: Vec<CurveDesignSpec>,
    /// The study's ANOVA designs over the cycle ([`anova_curves`]): one SPM{F} per
    /// design and variable, entries of the report's `designs` list.
    pub anovas: Vec<AnovaSpec>,
    /// The study's Hotelling designs over the cycle ([`hotelling_curves`]): one
    /// SPM{T²} of several variables per design, entries of the report's `designs` list.
    pub hotellings: Vec<HotellingSpec>,
    /// The confidence band of the mean difference a − b between the groups
    /// ([`CurveCi`], spm1d's `ci_twosample`) for every variable.
    pub ci: bool,
    /// Report the normality of every design's residuals over the cycle beside it
    /// (spm1d's `normality.k2`; `ancova_curves.rs`). Default false.
    pub normality: bool,
}

/// How [`curves`] compares the groups' curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[non_exhaustive]
pub enum CurveMethod {
    /// SPM{t} with random field theory inference (default).
    #[default]
    #[serde(rename = "spm")]
    Spm,
    /// SPM{t} with permutation inference.
    #[serde(rename = "spm-perm")]
    SpmPermutation,
    /// Only the t-test at each sample, uncorrected for the ~100 tests.
    #[serde(rename = "pointwise")]
    Pointwise,
}

impl CurveMethod {
    /// `spm`, `spm-perm`, `pointwise`.
    pub fn name(self) -> &'static str {
        match self {
            CurveMethod::Spm => "spm",
            CurveMethod::SpmPermutation => "spm-perm",
            CurveMethod::Pointwise => "pointwise",
        }
    }
    /// The SPM inference this method runs, if any.
    pub fn spm_inference(self) -> Option<Method> {
        match self {
            CurveMethod::Spm => Some(Method::Rft),
            CurveMethod::SpmPermutation => Some(Method::Permutation),
            CurveMethod::Pointwise => None,
        }
    }
}

impl fmt::Display for CurveMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CurveMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "spm" => Ok(CurveMethod::Spm),
            "spm-perm" => Ok(CurveMethod::SpmPermutation),
            "pointwise" => Ok(CurveMethod::Pointwise),
            other => Err(format!(
                "unknown method `{other}`: expected spm, spm-perm or pointwise"
            )),
        }
    }
}

impl Default for CurvesConfig {
    fn default() -> Self {
        CurvesConfig {
            variables: DEFAULT_CURVE_VARIABLES.to_vec(),
            group_a: GROUP_A.into(),
            group_b: GROUP_B.into(),
            between_groups: true,
            unit: Unit::Leg,
            variance: Variance::Pooled,
            alpha: Alpha::default(),
            condition: None,
            method: CurveMethod::default(),
            tails: Tails::Two,
            permutations: SpmPermutations::default(),
            regress_on: None,
            designs: Vec::new(),
            anovas: Vec::new(),
            hotellings: Vec::new(),
            ci: false,
            normality: false,
        }
    }
}

/// A group's mean toe-off (% of cycle) over its legs (or patients).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToeOff {
    /// The group of the curve.
    pub group: String,
    /// n, mean, sd, sem, reason (flattened), % of cycle.
    #[serde(flatten)]
    pub stats: DescriptivesRecord,
}

/// One variable's pointwise comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableCurves {
    /// The variable compared.
    pub variable: Parameter,
    /// `deg`, `N·m/kg` or `W/kg`.
    pub unit: &'static str,
    /// Observations (legs or patients) in group a and b.
    pub n_a: usize,
    /// Legs (or patients) of group b.
    pub n_b: usize,
    /// Patients with two legs entered as independent curves (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// Why every sample is null (a missing group), else null.
    pub reason: Option<String>,
    /// Every sample (0, 1, …, 100 % of the cycle): each group's mean and SEM, and the
    /// uncorrected t-test at that sample (t, df, p).
    pub samples: Vec<SampleRecord>,
    /// Stretches where the uncorrected pointwise p < alpha, both ends included
    /// (% of cycle).
    pub stretches: Vec<Stretch>,
    /// The SPM{t} of a − b with its inference and clusters (`null` with method
    /// `pointwise`).
    pub spm: Option<SpmRecord>,
    /// Legs left out of this variable, with the reason.
    pub left_out: Vec<LeftOut>,
    /// The simultaneous confidence band of the mean difference a − b (when the
    /// study asks it: `ci = true`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ci: Option<CurveCi>,
}

/// One group's regression of a variable's curve on the per-leg scalar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegressionCurves {
    /// The group whose curves are regressed.
    pub group: String,
    /// The variable regressed.
    pub variable: Parameter,
    /// The scalar: `PARAMETER@WINDOW`, e.g. `ankle_plantarflexion@stance`.
    pub x: String,
    /// Observations (legs or patients) with both the curve and the scalar.
    pub n: usize,
    /// Patients with two legs entered as independent observations (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// The mean toe-off of these observations, % of cycle (null with none).
    pub toe_off_pct: Option<f64>,
    /// The SPM{t} of the slope (design `regression`).
    pub spm: SpmRecord,
    /// Legs left out of this regression, with the reason.
    pub left_out: Vec<LeftOut>,
}

/// Everything `gaitkit curves` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvesReport {
    /// The cohort the curves are of.
    pub cohort: CohortReport,
    /// Group a (differences are a − b); null when the groups are not compared
    /// (only the study's paired designs).
    pub group_a: Option<String>,
    /// Group b (null as `group_a`).
    pub group_b: Option<String>,
    /// The condition compared (null: every leg).
    pub condition: Option<String>,
    /// Leg or patient as the unit of analysis.
    pub unit: Unit,
    /// Student or Welch at each sample.
    pub test: Variance,
    /// Significance level of the tests.
    pub alpha: f64,
    /// `spm` (RFT), `spm-perm` or `pointwise`.
    pub method: CurveMethod,
    /// Two-tailed SPM inference.
    pub two_tailed: bool,
    /// The per-sample tests and `stretches` are not corrected for multiplicity:
    /// always `"uncorrected"`.
    pub pointwise: &'static str,
    /// Each group's mean toe-off, % of cycle.
    pub toe_off: Vec<ToeOff>,
    /// One comparison per variable, in the order asked.
    pub variables: Vec<VariableCurves>,
    /// With `regress_on`: per group and variable, the curve regressed on the scalar.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regressions: Option<Vec<RegressionCurves>>,
    /// With the study's paired designs ([`curves_with_legs`]): per design and
    /// variable, the SPM{t} of the pairs' differences.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub designs: Option<Vec<DesignEntry>>,
    /// Variables not compared because their column is absent.
    pub skipped: Vec<Skipped>,
}

/// The SPM record of a design inferred by `method` under `config` (its reason is
/// `reason` when a group is missing).
pub(super) fn spm_record(
    config: &CurvesConfig,
    method: Method,
    design: SpmDesign,
    reason: Option<&str>,
    spm: impl FnOnce() -> Result<SpmT, NotComputable>,
) -> SpmRecord {
    let built = match reason {
        Some(_) => Err(NotComputable::Numerical {
            detail: "a group is missing",
        }),
        None => spm(),
    };
    let result = built
        .as_ref()
        .map_err(Clone::clone)
        .and_then(|s| match method {
            Method::Rft => s.rft(config.alpha, config.tails),
            Method::Permutation => s.permutation(config.alpha, config.tails, config.permutations),
        });
    let mut record = SpmRecord::of(design, config.alpha, config.tails, method, &result);
    if config.normality {
        record.normality = Some(normality_record(
            built.and_then(|s| s.normality()),
            config.alpha,
        ));
    }
    if let Some(r) = reason {
        record.reason = Some(r.to_owned());
    }
    record
}

/// The pointwise comparison (the paper's Fig. 3) of `config.group_a` against
/// `config.group_b`: per variable, each group's mean and SEM at every % of the cycle,
/// the t-test at each sample, and the stretches where p < α; and each group's mean
/// toe-off. A leg whose curve has an empty sample (kinetics) is left out of that
/// variable with the reason.
pub fn curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    config: &CurvesConfig,
) -> Result<CurvesReport, AnalysisError> {
    if !config.designs.is_empty() {
        return Err(AnalysisError::Design(
            "paired curve designs need the legs table (involved legs): use curves_with_legs".into(),
        ));
    }
    if !config.between_groups {
        let mut report = paired_only(cohort, config);
        add_anovas(
            &mut report,
            cohort,
            kinematics,
            config,
            CovariateData::default(),
        );
        return Ok(report);
    }
    let present_groups: BTreeSet<&str> =
        cohort.included().iter().map(|i| i.group.as_str()).collect();
    let legs = curve_legs(cohort, kinematics, config.condition.as_deref());
    let group_reason = missing_group(&present_groups, &config.group_a)
        .or_else(|| missing_group(&present_groups, &config.group_b));

    let toe_off = [&config.group_a, &config.group_b]
        .into_iter()
        .map(|g| {
            let rows: Vec<(&str, [f64; 1])> = legs
                .iter()
                .filter(|(inc, _)| &inc.group == g)
                .map(|(inc, c)| (inc.key.patient_id.as_str(), [c.foot_off_pct()]))
                .collect();
            let (v, _, _) = by_unit(&rows, 1, config.unit);
            let mut stats = DescriptivesRecord::compute(&v[0]);
            if let Some(r) = missing_group(&present_groups, g) {
                stats.reason = Some(r);
            }
            ToeOff {
                group: g.clone(),
                stats,
            }
        })
        .collect();

    let mut variables = Vec::new();
    let mut skipped = Vec::new();
    for &var in &config.variables {
        if !present(kinematics, var) {
            skipped.push(Skipped {
                kind: "curve",
                what: var.name().to_owned(),
                window: None,
                reason: absent_reason(var),
            });
            continue;
        }
        let mut left_out = Vec::new();
        let mut group_curves = Vec::with_capacity(2);
        let mut two_total = 0;
        for g in [&config.group_a, &config.group_b] {
            let mut rows: Vec<(&str, [f64; GRID_LEN])> = Vec::new();
            for (inc, c) in legs.iter().filter(|(inc, _)| &inc.group == g) {
                let y = params::curve(c, var);
                match y.iter().position(|v| !v.is_finite()) {
                    Some(k) => left_out.push(LeftOut::of(
                        &inc.key,
                        format!(
                            "no {} value at {k} % of the cycle (empty sample)",
                            var.name()
                        ),
                    )),
                    None => rows.push((inc.key.patient_id.as_str(), y)),
                }
            }
            let (columns, _, two) = by_unit(&rows, GRID_LEN, config.unit);
            two_total += two;
            // by_unit returns one vector per sample; Curves wants one row per leg.
            let n = columns.first().map_or(0, Vec::len);
            let rows: Vec<Vec<f64>> = (0..n)
                .map(|i| columns.iter().map(|c| c[i]).collect())
                .collect();
            let curves = Curves::new(rows, GRID_LEN).map_err(|source| AnalysisError::Stats {
                context: "building the curves",
                source,
            })?;
            group_curves.push(curves);
        }
        let pw = pointwise(
            &group_curves[0],
            &group_curves[1],
            config.variance,
            config.alpha,
        )
        .map_err(|source| AnalysisError::Stats {
            context: "pointwise comparison",
            source,
        })?;
        let spm = config.method.spm_inference().map(|method| {
            spm_record(
                config,
                method,
                SpmDesign::TwoSample,
                group_reason.as_deref(),
                || SpmT::two_sample(&group_curves[0], &group_curves[1], config.variance),
            )
        });
        variables.push(VariableCurves {
            variable: var,
            unit: var.unit(),
            n_a: group_curves[0].legs(),
            n_b: group_curves[1].legs(),
            patients_with_two_legs: two_total,
            reason: group_reason.clone(),
            samples: pw.records(),
            stretches: pw.stretches().to_vec(),
            spm,
            left_out,
            ci: config.ci.then(|| {
                let kind = CiKind::TwoSample;
                match &group_reason {
                    Some(r) => CurveCi::not_computable(kind, config.alpha, r.clone()),
                    None => CurveCi::of(
                        kind,
                        config.alpha,
                        ci_twosample(
                            &group_curves[0],
                            &group_curves[1],
                            config.alpha,
                            CiDatum::Difference,
                        ),
                    ),
                }
            }),
        });
    }
    let regressions = config.regress_on.as_ref().map(|(xp, window)| {
        let mut out = Vec::new();
        if !present(kinematics, *xp) {
            skipped.push(Skipped {
                kind: "regression",
                what: format!("{}@{}", xp.name(), window.name()),
                window: Some(window.name().to_owned()),
                reason: absent_reason(*xp),
            });
            return out;
        }
        for g in [&config.group_a, &config.group_b] {
            for v in variables.iter().map(|v| v.variable) {
                out.push(regression(
                    &legs,
                    g,
                    v,
                    *xp,
                    window,
                    config,
                    &present_groups,
                ));
            }
        }
        out
    });
    let mut report = CurvesReport {
        cohort: cohort.report().clone(),
        group_a: Some(config.group_a.clone()),
        group_b: Some(config.group_b.clone()),
        condition: config.condition.clone(),
        unit: config.unit,
        test: config.variance,
        alpha: config.alpha.value(),
        method: config.method,
        two_tailed: config.tails == Tails::Two,
        pointwise: "uncorrected",
        toe_off,
        variables,
        regressions,
        designs: None,
        skipped,
    };
    add_anovas(
        &mut report,
        cohort,
        kinematics,
        config,
        CovariateData::default(),
    );
    Ok(report)
}

/// Appends the ANOVA and Hotelling designs of `config` to the report's `designs` list.
fn add_anovas(
    report: &mut CurvesReport,
    cohort: &Cohort,
    kinematics: &Kinematics,
    config: &CurvesConfig,
    data: CovariateData<'_>,
) {
    if config.anovas.is_empty() && config.hotellings.is_empty() {
        return;
    }
    let mut entries = anova_curves(cohort, kinematics, config, &config.anovas, data);
    entries.extend(hotelling_curves(
        cohort,
        kinematics,
        config,
        &config.hotellings,
    ));
    report
        .designs
        .get_or_insert_with(Vec::new)
        .extend(entries.into_iter().map(|e| DesignEntry::Field(Box::new(e))));
}

/// The report of a comparison without groups compared: no variables, no toe-off;
/// [`curves_with_legs`] adds the paired designs.
fn paired_only(cohort: &Cohort, config: &CurvesConfig) -> CurvesReport {
    CurvesReport {
        cohort: cohort.report().clone(),
        group_a: None,
        group_b: None,
        condition: config.condition.clone(),
        unit: config.unit,
        test: config.variance,
        alpha: config.alpha.value(),
        method: config.method,
        two_tailed: config.tails == Tails::Two,
        pointwise: "uncorrected",
        toe_off: Vec::new(),
        variables: Vec::new(),
        regressions: None,
        designs: None,
        skipped: Vec::new(),
    }
}

/// [`curves`], and with `config.designs` the study's paired designs over the cycle
/// ([`design_curves`]; `legs` gives each leg's `involved`).
pub fn curves_with_legs(
    cohort: &Cohort,
    kinematics: &Kinematics,
    legs: &LegsTable,
    config: &CurvesConfig,
) -> Result<CurvesReport, AnalysisError> {
    curves_with_inputs(cohort, kinematics, legs, config, LegInputs::default())
}

/// [`curves_with_legs`], with the spatiotemporal table of `inputs` for the
/// covariates of the ANCOVA designs (`walking_speed`; `ancova_curves.rs`).
pub fn curves_with_inputs(
    cohort: &Cohort,
    kinematics: &Kinematics,
    legs: &LegsTable,
    config: &CurvesConfig,
    inputs: LegInputs<'_>,
) -> Result<CurvesReport, AnalysisError> {
    let plain = CurvesConfig {
        designs: Vec::new(),
        anovas: Vec::new(),
        hotellings: Vec::new(),
        ..config.clone()
    };
    let mut report = curves(cohort, kinematics, &plain)?;
    if !config.designs.is_empty() {
        report.designs = Some(
            design_curves(cohort, kinematics, legs, config, &config.designs)?
                .into_iter()
                .map(|d| DesignEntry::Paired(Box::new(d)))
                .collect(),
        );
    }
    let data = CovariateData {
        legs: Some(legs),
        spatiotemporal: inputs.spatiotemporal,
    };
    add_anovas(&mut report, cohort, kinematics, config, data);
    Ok(report)
}

/// An included leg and its curves.
pub(super) type CurveLegRef<'a> = (
    &'a crate::cohort::Included,
    &'a crate::ingest::kinematics::LegCurves,
);

/// The included legs with kinematics, in `condition` when given.
pub(super) fn curve_legs<'a>(
    cohort: &'a Cohort,
    kinematics: &'a Kinematics,
    condition: Option<&str>,
) -> Vec<CurveLegRef<'a>> {
    cohort
        .included()
        .iter()
        .filter(|inc| condition.is_none() || inc.key.condition.as_deref() == condition)
        .filter_map(|inc| kinematics.get(&inc.key).map(|c| (inc, c)))
        .collect()
}

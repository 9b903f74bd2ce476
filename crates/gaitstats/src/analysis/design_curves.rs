//! The paired designs over the gait cycle: for each paired design of a study
//! (condition a against b of one leg, its first against its last visit, or the
//! involved against the other leg of one patient), the SPM{t} of the pairs'
//! differences a − b at every % of the cycle (spm1d's `ttest_paired`), with the
//! same inference as the two-sample curves ([`CurvesConfig`]'s method, α and tails).
//!
//! The pairs are those of the scalar paired comparisons ([`super::paired`]): one
//! rule forms them, and the legs without their pair are listed with the reason.

use serde::Serialize;

use super::curve_ci::CurveCi;
use super::paired::{pairs_of, PairLeg};
use super::{
    by_unit, missing_group, present, spm_record, AnalysisError, ComparisonDesign, CurvesConfig,
    LeftOut, PairedSpec, Pairing, Unmatched,
};
use crate::cohort::Cohort;
use crate::ingest::kinematics::{Kinematics, LegCurves, GRID_LEN};
use crate::ingest::legs::LegsTable;
use crate::leg::LegKey;
use crate::params;
use crate::stats::spm::{
    ci_pairedsample, CiDatum, CiKind, FieldRecord, Method, SpmDesign, SpmRecord, SpmT,
};
use crate::stats::{Curves, DescriptivesRecord, NotComputable};
use crate::variable::Parameter;

/// One paired design of curves: the pairs `pairing` forms in `group` (by visit and
/// left–right: among the legs in `condition`, when given).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct CurveDesignSpec {
    /// The group whose legs are paired.
    pub group: String,
    /// How the two curves of a pair are found.
    pub pairing: Pairing,
    /// Only legs in this condition (`None`: every leg; ignored when pairing by condition).
    pub condition: Option<String>,
    /// The confidence band of the mean difference a − b ([`CurveCi`], spm1d's
    /// `ci_pairedsample`) for every variable.
    pub ci: bool,
}

impl CurveDesignSpec {
    /// The distinct designs of a study's paired comparisons, in their order (the
    /// scalar specs repeat a design per parameter and test; a curve design is one
    /// per group, pairing and condition).
    pub fn from_paired(specs: &[PairedSpec]) -> Vec<CurveDesignSpec> {
        let mut out: Vec<CurveDesignSpec> = Vec::new();
        for s in specs {
            let d = CurveDesignSpec {
                group: s.group.clone(),
                pairing: s.pairing.clone(),
                condition: match s.pairing {
                    Pairing::Conditions { .. } => None,
                    _ => s.condition.clone(),
                },
                ci: false,
            };
            if !out.contains(&d) {
                out.push(d);
            }
        }
        out
    }

    /// `paired` (by condition or by visit) or `left_right`.
    pub fn design(&self) -> ComparisonDesign {
        match self.pairing {
            Pairing::LeftRight => ComparisonDesign::LeftRight,
            _ => ComparisonDesign::Paired,
        }
    }

    /// What a and b are: the two conditions, `first visit` / `last visit`, or
    /// `involved` / `other`.
    pub fn labels(&self) -> (String, String) {
        match &self.pairing {
            Pairing::Conditions { a, b } => (a.clone(), b.clone()),
            Pairing::Visits => ("first visit".into(), "last visit".into()),
            Pairing::LeftRight => ("involved".into(), "other".into()),
        }
    }
}

/// One variable's curves compared within the pairs of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignCurves {
    /// `paired` (by condition or visit) or `left_right`.
    pub design: ComparisonDesign,
    /// `condition`, `visit` or `left_right`.
    pub by: &'static str,
    /// The group whose legs are paired.
    pub group: String,
    /// What a and b are (the differences are a − b): the conditions, `first visit` /
    /// `last visit`, or `involved` / `other`.
    pub a: String,
    /// What b is: a condition, `last visit`, or `other` (leg).
    pub b: String,
    /// The conditions of a and b (paired by visit and left–right: the condition the
    /// pairs were formed in, for both; null without conditions).
    pub condition_a: Option<String>,
    /// The condition of the b curves (null when the study has none).
    pub condition_b: Option<String>,
    /// The variable compared.
    pub variable: Parameter,
    /// `deg`, `N·m/kg` or `W/kg`.
    pub unit: &'static str,
    /// Pairs entering the SPM{t} (with unit patient: patients).
    pub n_pairs: usize,
    /// The a curves' mean at every sample (0, 1, …, 100 % of the cycle; null where
    /// there is no pair), in the variable's unit.
    pub mean_a: Vec<Option<f64>>,
    /// The a curves' SEM at every sample (null below two pairs).
    pub sem_a: Vec<Option<f64>>,
    /// The b curves' mean at every sample.
    pub mean_b: Vec<Option<f64>>,
    /// The b curves' SEM at every sample.
    pub sem_b: Vec<Option<f64>>,
    /// The a legs' mean toe-off, % of cycle (null without pairs).
    pub toe_off_a: Option<f64>,
    /// The b legs' mean toe-off, % of cycle.
    pub toe_off_b: Option<f64>,
    /// Patients with two pairs entered as independent observations (0 with unit patient).
    pub patients_with_two_legs: usize,
    /// The SPM{t} of a − b (design `paired`: spm1d's `ttest_paired`).
    pub spm: SpmRecord,
    /// Legs without their pair, with the reason.
    pub unmatched: Vec<Unmatched>,
    /// Legs of a pair whose curve has an empty sample (the pair is left out).
    pub left_out: Vec<LeftOut>,
    /// The simultaneous confidence band of the mean difference a − b (when the
    /// study asks it: `ci = true`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ci: Option<CurveCi>,
}

/// An included leg with its curves.
struct CurveLeg<'a> {
    key: &'a LegKey,
    group: &'a str,
    involved: Option<bool>,
    curves: &'a LegCurves,
}

impl PairLeg for CurveLeg<'_> {
    fn key(&self) -> &LegKey {
        self.key
    }
    fn group(&self) -> &str {
        self.group
    }
    fn involved(&self) -> Option<bool> {
        self.involved
    }
}

/// Per design and variable of `config.variables` (those the kinematics have), the
/// SPM{t} of the pairs' differences, inferred as `config` says (RFT when its method
/// is pointwise: the paired curves have no uncorrected variant here). `legs` gives
/// each leg's `involved` (left–right).
pub fn design_curves(
    cohort: &Cohort,
    kinematics: &Kinematics,
    legs: &LegsTable,
    config: &CurvesConfig,
    designs: &[CurveDesignSpec],
) -> Result<Vec<DesignCurves>, AnalysisError> {
    let present_groups: std::collections::BTreeSet<&str> =
        cohort.included().iter().map(|i| i.group.as_str()).collect();
    let all: Vec<CurveLeg<'_>> = cohort
        .included()
        .iter()
        .filter_map(|inc| {
            kinematics.get(&inc.key).map(|c| CurveLeg {
                key: &inc.key,
                group: &inc.group,
                involved: legs.legs().get(inc.record).and_then(|r| r.involved),
                curves: c,
            })
        })
        .collect();
    let method = config.method.spm_inference().unwrap_or(Method::Rft);
    let mut out = Vec::new();
    for d in designs {
        let (pairs, unmatched) = pairs_of(&all, &d.group, &d.pairing, d.condition.as_deref());
        let (a, b) = d.labels();
        let (condition_a, condition_b) = match &d.pairing {
            Pairing::Conditions { a, b } => (Some(a.clone()), Some(b.clone())),
            _ => (d.condition.clone(), d.condition.clone()),
        };
        let reason = missing_group(&present_groups, &d.group);
        for &var in &config.variables {
            if !present(kinematics, var) {
                continue;
            }
            let mut left_out = Vec::new();
            let mut rows: Vec<(&str, Vec<f64>)> = Vec::new();
            for p in &pairs {
                let ya = params::curve(p.a.curves, var);
                let yb = params::curve(p.b.curves, var);
                let empty = |leg: &CurveLeg<'_>, y: &[f64]| {
                    y.iter().position(|v| !v.is_finite()).map(|k| {
                        LeftOut::of(
                            leg.key,
                            format!(
                                "no {} value at {k} % of the cycle (empty sample): its pair is left out",
                                var.name()
                            ),
                        )
                    })
                };
                match (empty(p.a, &ya[..]), empty(p.b, &yb[..])) {
                    (None, None) => {
                        let mut row = ya.to_vec();
                        row.extend_from_slice(&yb);
                        row.extend([p.a.curves.foot_off_pct(), p.b.curves.foot_off_pct()]);
                        rows.push((p.a.key.patient_id.as_str(), row));
                    }
                    (x, y) => left_out.extend(x.into_iter().chain(y)),
                }
            }
            // Per pair: the a curve, the b curve, then the a and b toe-offs.
            let (columns, _, two) = by_unit(&rows, 2 * GRID_LEN + 2, config.unit);
            let n = columns.first().map_or(0, Vec::len);
            let side = |offset: usize| -> Vec<Vec<f64>> {
                (0..n)
                    .map(|i| {
                        columns[offset..offset + GRID_LEN]
                            .iter()
                            .map(|c| c[i])
                            .collect()
                    })
                    .collect()
            };
            let (ca, cb) = (side(0), side(GRID_LEN));
            let described = |offset: usize| -> (Vec<Option<f64>>, Vec<Option<f64>>) {
                columns[offset..offset + GRID_LEN]
                    .iter()
                    .map(|c| {
                        let d = DescriptivesRecord::compute(c);
                        (d.mean, d.sem)
                    })
                    .unzip()
            };
            let ((mean_a, sem_a), (mean_b, sem_b)) = (described(0), described(GRID_LEN));
            let toe_off = |k: usize| DescriptivesRecord::compute(&columns[2 * GRID_LEN + k]).mean;
            let build = |rows: &[Vec<f64>]| {
                Curves::new(rows.to_vec(), GRID_LEN).map_err(|_| NotComputable::Numerical {
                    detail: "paired curves",
                })
            };
            let spm = spm_record(config, method, SpmDesign::Paired, reason.as_deref(), || {
                SpmT::paired(&build(&ca)?, &build(&cb)?)
            });
            let ci = d.ci.then(|| {
                let kind = CiKind::PairedSample;
                match &reason {
                    Some(r) => CurveCi::not_computable(kind, config.alpha, r.clone()),
                    None => CurveCi::of(
                        kind,
                        config.alpha,
                        build(&ca).and_then(|a| {
                            ci_pairedsample(&a, &build(&cb)?, config.alpha, CiDatum::Difference)
                        }),
                    ),
                }
            });
            out.push(DesignCurves {
                design: d.design(),
                by: match d.pairing {
                    Pairing::Conditions { .. } => "condition",
                    Pairing::Visits => "visit",
                    Pairing::LeftRight => "left_right",
                },
                group: d.group.clone(),
                a: a.clone(),
                b: b.clone(),
                condition_a: condition_a.clone(),
                condition_b: condition_b.clone(),
                variable: var,
                unit: var.unit(),
                n_pairs: n,
                mean_a,
                sem_a,
                mean_b,
                sem_b,
                toe_off_a: toe_off(0),
                toe_off_b: toe_off(1),
                patients_with_two_legs: two,
                spm,
                unmatched: unmatched.clone(),
                left_out,
                ci,
            });
        }
    }
    Ok(out)
}

/// The design of a `designs` entry tested by an F or T² field (spm1d's names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum FieldDesign {
    /// One-way ANOVA between groups (`spm1d.stats.anova1`, equal variances).
    Anova1,
    /// One-way repeated-measures ANOVA: conditions within each leg (`anova1rm`).
    Anova1rm,
    /// Two-way ANOVA, both factors between legs (`anova2`).
    Anova2,
    /// Two-way ANOVA, group × condition with condition repeated (`anova2onerm`).
    Anova2onerm,
    /// Two-way ANOVA, both factors repeated within each leg (`anova2rm`).
    Anova2rm,
    /// Hotelling's T², one group against zero (`hotellings`).
    Hotelling1,
    /// Hotelling's T², paired conditions (`hotellings_paired`).
    HotellingPaired,
    /// Hotelling's T², two groups (`hotellings2`).
    Hotelling2,
}

impl FieldDesign {
    /// `anova1`, `anova1rm`, `anova2`, `anova2onerm`, `anova2rm`, `hotelling1`,
    /// `hotelling_paired`, `hotelling2`.
    pub fn name(self) -> &'static str {
        match self {
            FieldDesign::Anova1 => "anova1",
            FieldDesign::Anova1rm => "anova1rm",
            FieldDesign::Anova2 => "anova2",
            FieldDesign::Anova2onerm => "anova2onerm",
            FieldDesign::Anova2rm => "anova2rm",
            FieldDesign::Hotelling1 => "hotelling1",
            FieldDesign::HotellingPaired => "hotelling_paired",
            FieldDesign::Hotelling2 => "hotelling2",
        }
    }
}

/// One post-hoc comparison after an ANOVA: the SPM{t} of level a against level b
/// (two-sample between groups, paired within legs) at the Šidák-corrected level
/// `1 − (1 − α)^(1/m)` for the m pairwise comparisons (spm1d's recommended practice).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PostHoc {
    /// The factor whose levels are compared.
    pub factor: String,
    /// Level a (t = a − b).
    pub a: String,
    /// Level b.
    pub b: String,
    /// The Šidák-corrected level each comparison is inferred at.
    pub alpha: f64,
    /// Comparisons the correction is for.
    pub comparisons: usize,
    /// The SPM{t} of a − b (two-tailed) at `alpha`.
    pub spm: SpmRecord,
}

/// One entry of the curves JSON's `designs` list tested by an F field (ANOVA,
/// ANCOVA) or a T² field (Hotelling): the design, what it tests and the field's
/// inference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldDesignCurves {
    /// `anova1`, `anova1rm`, `anova2`, `anova2onerm`, `anova2rm`, `hotelling1`,
    /// `hotelling_paired`, `hotelling2`.
    pub design: FieldDesign,
    /// A two-way design's effect: the factor's name for a main effect (`group`,
    /// `condition`, `side`), `A×B` for the interaction (`group×condition`,
    /// `group×side`, `condition×side`); absent for one-way designs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effect: Option<String>,
    /// The factors: `group`, `condition`, `side` (empty for Hotelling's designs).
    pub factors: Vec<String>,
    /// The groups entering (in order).
    pub groups: Vec<String>,
    /// The conditions entering (in order; empty when the study has none).
    pub conditions: Vec<String>,
    /// The variables tested (one for an ANOVA; several together for Hotelling's T²).
    pub variables: Vec<Parameter>,
    /// The per-leg covariates in the model (ANCOVA); empty without.
    pub covariates: Vec<String>,
    /// Observations entering: legs (or patients with unit patient); with repeated
    /// conditions, the legs measured in every condition.
    pub n: usize,
    /// The F (or T²) field and its inference.
    pub spm: FieldRecord,
    /// After an ANOVA: the pairwise SPM{t} of the factor's levels at the Šidák α.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub post_hoc: Vec<PostHoc>,
    /// The normality of the residuals over the cycle (spm1d's `normality.k2`:
    /// D'Agostino–Pearson K² at every sample, RFT-inferred as a χ² field), when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normality: Option<FieldRecord>,
    /// Legs left out, with the reason (an empty sample, a missing condition).
    pub left_out: Vec<LeftOut>,
}

/// One entry of the curves JSON's `designs` list: a paired SPM{t} design or a
/// design tested by an F or T² field (serialised as the record itself; the
/// `design` key tells them apart).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum DesignEntry {
    /// Paired by condition or visit, or left–right: the SPM{t} of a − b.
    Paired(Box<DesignCurves>),
    /// An ANOVA, ANCOVA or Hotelling design.
    Field(Box<FieldDesignCurves>),
}

impl DesignEntry {
    /// The paired design, if this is one.
    pub fn paired(&self) -> Option<&DesignCurves> {
        match self {
            DesignEntry::Paired(d) => Some(d.as_ref()),
            DesignEntry::Field(_) => None,
        }
    }
    /// The F or T² design, if this is one.
    pub fn field(&self) -> Option<&FieldDesignCurves> {
        match self {
            DesignEntry::Field(d) => Some(d.as_ref()),
            DesignEntry::Paired(_) => None,
        }
    }
}

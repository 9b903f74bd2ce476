//! The covariates of an ANOVA over the cycle (ANCOVA) and the normality of a
//! design's residuals, as the study's curves report them.
//!
//! **Covariates.** A covariate is one number per leg: a spatiotemporal parameter
//! (the leg's mean over its cycles in the spatiotemporal table — `walking_speed`,
//! `cadence`, `stride_length`, …; with conditions, the mean over the cycles in that
//! condition, so the walking speed of each condition), or the legs table's
//! `age_years` or `body_mass_kg`. With unit patient a patient's legs' values are
//! averaged as the curves are. A leg without a value of a covariate is left out of
//! that design with the reason.
//!
//! **Which designs.** `anova1` between groups (two groups are the two-sample design:
//! F = t² of the covariate-adjusted difference) and `anova1rm` over conditions
//! within legs (two conditions are the paired design), with
//! [`SpmAncova`](crate::stats::spm::SpmAncova). Within legs only a covariate that
//! changes between a leg's conditions (walking speed measured in each) adjusts the
//! effect; one fixed per leg (age) is absorbed by the leg's mean and dropped with a
//! note. Inference is by random field theory only: with `spm-perm` the ANCOVA is
//! not computable, with the reason (exchangeability under a covariate needs a
//! residual-permutation scheme, Freedman & Lane 1983, not built here). No post-hoc
//! tests are run after an ANCOVA (the pairwise SPM{t} would not be adjusted).
//!
//! **Normality.** When asked ([`CurvesConfig::normality`]), every design's record
//! carries the normality of its residuals over the cycle ([`SpmK2`]), inferred by
//! random field theory at the curves' α whatever the method (spm1d's
//! `normality.k2` has no permutation twin).

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::gather::leg_level_missing;
use super::CurvesConfig;
use crate::cohort::Included;
use crate::ingest::legs::LegsTable;
use crate::ingest::spatiotemporal::SpatiotemporalTable;
use crate::stats::spm::{Covariate, FieldRecord, FieldStat, Method, SpmAncova, SpmK2};
use crate::stats::{Alpha, NotComputable};
use crate::variable::{Parameter, Spatiotemporal};

/// A per-leg covariate of an ANCOVA over the cycle (`covariates = [..]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CovariateName {
    /// A spatiotemporal parameter: the leg's mean over its cycles.
    Spatiotemporal(Spatiotemporal),
    /// The legs table's `age_years`.
    AgeYears,
    /// The legs table's `body_mass_kg`.
    BodyMassKg,
}

impl CovariateName {
    /// `walking_speed`, `cadence`, …, `age_years`, `body_mass_kg`.
    pub fn name(self) -> &'static str {
        match self {
            CovariateName::Spatiotemporal(s) => s.name(),
            CovariateName::AgeYears => "age_years",
            CovariateName::BodyMassKg => "body_mass_kg",
        }
    }
}

impl Serialize for CovariateName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl fmt::Display for CovariateName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CovariateName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "age_years" => return Ok(CovariateName::AgeYears),
            "body_mass_kg" => return Ok(CovariateName::BodyMassKg),
            _ => {}
        }
        match Parameter::from_name(s.trim()) {
            Some(Parameter::Spatiotemporal(st)) => Ok(CovariateName::Spatiotemporal(st)),
            _ => Err(format!(
                "unknown covariate `{}`: expected a spatiotemporal parameter ({}) or age_years, body_mass_kg",
                s.trim(),
                Spatiotemporal::ALL
                    .iter()
                    .map(|s| s.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    }
}

/// What the covariates are read from: the legs table (age, body mass) and the
/// spatiotemporal table (its parameters' per-leg means).
#[derive(Debug, Clone, Copy, Default)]
pub struct CovariateData<'a> {
    /// The legs table.
    pub legs: Option<&'a LegsTable>,
    /// The spatiotemporal table.
    pub spatiotemporal: Option<&'a SpatiotemporalTable>,
}

impl CovariateData<'_> {
    /// Why `covariates` cannot be read at all (no table, or the table lacks the
    /// column), or `None`.
    pub(super) fn missing(&self, covariates: &[CovariateName]) -> Option<String> {
        for c in covariates {
            match c {
                CovariateName::Spatiotemporal(s) => match self.spatiotemporal {
                    None => return Some(format!(
                        "the covariate {c} needs a spatiotemporal table (--spatiotemporal FILE, or [data] spatiotemporal in the study file; `gaitkit import-c3d --spatiotemporal-out` writes one)"
                    )),
                    Some(t) if !t.columns().contains(s) => {
                        return Some(format!(
                            "the spatiotemporal table {} has no `{}` column (the covariate {c})",
                            t.path().display(),
                            s.column()
                        ))
                    }
                    Some(_) => {}
                },
                CovariateName::AgeYears | CovariateName::BodyMassKg if self.legs.is_none() => {
                    return Some(format!("the covariate {c} needs the legs table"))
                }
                _ => {}
            }
        }
        None
    }

    /// The leg's values of `covariates`, or why one is missing.
    pub(super) fn values(
        &self,
        leg: &Included,
        covariates: &[CovariateName],
    ) -> Result<Vec<f64>, String> {
        covariates
            .iter()
            .map(|c| {
                let v = match c {
                    CovariateName::Spatiotemporal(s) => self
                        .spatiotemporal
                        .and_then(|t| t.get(&leg.key))
                        .and_then(|l| l.get(*s)),
                    CovariateName::AgeYears => self
                        .legs
                        .and_then(|t| t.legs().get(leg.record))
                        .and_then(|r| r.age_years),
                    CovariateName::BodyMassKg => self
                        .legs
                        .and_then(|t| t.legs().get(leg.record))
                        .and_then(|r| r.body_mass_kg),
                };
                v.ok_or_else(|| match c {
                    CovariateName::Spatiotemporal(s) => format!(
                        "{} (a covariate of the ANCOVA)",
                        leg_level_missing(Parameter::Spatiotemporal(*s))
                    ),
                    other => format!("{other} is empty (a covariate of the ANCOVA)"),
                })
            })
            .collect()
    }
}

/// The covariates of `rows` (each `width` curve values then one value per covariate
/// and slot): the curve part of each row, and per covariate its values slot after
/// slot (group after group, or condition after condition), for
/// [`SpmAncova`].
pub(super) fn split_covariates(
    rows: &mut [Vec<f64>],
    width: usize,
    names: &[CovariateName],
) -> Vec<Vec<f64>> {
    let c = names.len();
    let mut out = vec![Vec::with_capacity(rows.len()); c];
    for r in rows.iter_mut() {
        for (j, o) in out.iter_mut().enumerate() {
            o.push(r[width + j]);
        }
        r.truncate(width);
    }
    out
}

/// The named covariates of [`SpmAncova`] from their value columns.
pub(super) fn covariates(names: &[CovariateName], values: Vec<Vec<f64>>) -> Vec<Covariate> {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| Covariate {
            name: n.name().to_owned(),
            values: v,
        })
        .collect()
}

/// The normality record of a design's residuals (RFT at `alpha`).
pub(super) fn normality_record(k2: Result<SpmK2, NotComputable>, alpha: Alpha) -> FieldRecord {
    FieldRecord::of(
        FieldStat::X2,
        alpha,
        Method::Rft,
        &k2.and_then(|k| k.rft(alpha)),
    )
}

/// The F record of an ANCOVA and, when asked, its residuals' normality; the
/// covariates the model kept.
pub(super) fn infer_ancova(
    spm: Result<SpmAncova, NotComputable>,
    config: &CurvesConfig,
    method: Method,
) -> (FieldRecord, Option<FieldRecord>, Option<Vec<String>>) {
    let normality = config.normality.then(|| {
        normality_record(
            spm.as_ref()
                .map_err(Clone::clone)
                .and_then(SpmAncova::normality),
            config.alpha,
        )
    });
    let kept = spm.as_ref().ok().map(|s| s.covariates().to_vec());
    let record = match (&spm, method) {
        (Ok(s), Method::Permutation) if s.as_anova().is_none() => FieldRecord::not_computable(
            FieldStat::F,
            config.alpha,
            method,
            "an ANCOVA over the cycle is inferred by random field theory only (--method spm): \
             permutations of the curves would permute the covariate's effect too"
                .to_owned(),
        ),
        (Ok(s), Method::Permutation) => FieldRecord::of(
            FieldStat::F,
            config.alpha,
            method,
            &s.as_anova()
                .expect("checked")
                .permutation(config.alpha, config.permutations),
        ),
        (Ok(s), Method::Rft) => {
            FieldRecord::of(FieldStat::F, config.alpha, method, &s.rft(config.alpha))
        }
        (Err(e), _) => {
            FieldRecord::not_computable(FieldStat::F, config.alpha, method, e.to_string())
        }
    };
    let mut record = record;
    if let Ok(s) = &spm {
        if !s.dropped().is_empty() {
            record.note = Some(
                s.dropped()
                    .iter()
                    .map(|d| format!("covariate {} left out: {}", d.name, d.reason))
                    .collect::<Vec<_>>()
                    .join("; "),
            );
        }
    }
    (record, normality, kept)
}

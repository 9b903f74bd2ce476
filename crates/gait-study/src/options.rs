//! The curves' settings a caller gives on top of a study: the CLI's `curves` flags and
//! the Python package's keyword arguments, turned into one [`CurvesConfig`] by one
//! function so both compare the same curves.

use std::fmt::Display;
use std::str::FromStr;

use gaitstats::analysis::{self, CurveDesignSpec, CurveMethod, CurvesConfig, Unit};
use gaitstats::stats::spm::{SpmPermutations, Tails};
use gaitstats::stats::{Alpha, Variance};
use gaitstats::{Parameter, Window};
use serde::{Deserialize, Deserializer};

use crate::error::StudyError;
use crate::overrides::{groups, Naming};
use crate::study::Study;

/// A curves setting that is not valid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CurvesOptionsError {
    /// A value that does not parse: the setting as the caller wrote it (`--alpha`,
    /// `variables='x'`), the parse's error as the cause.
    #[error("{setting}")]
    Value {
        /// The setting as the caller wrote it.
        setting: String,
        /// Why its value does not parse.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// Two settings that cannot go together, and what to change.
    #[error("{0}")]
    Conflict(String),
    /// A setting the study cannot take.
    #[error(transparent)]
    Study(#[from] StudyError),
}

/// The settings of a curves comparison over the study's; every field left at its
/// default keeps the study's (groups, condition) or the comparison's default.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CurvesOptions {
    /// Significance level of the SPM inference and of the uncorrected stretches.
    pub alpha: f64,
    /// spm, spm-perm or pointwise.
    #[serde(deserialize_with = "from_str")]
    pub method: CurveMethod,
    /// One-tailed SPM inference (a above b, or a positive slope, only).
    pub one_tailed: bool,
    /// A per-leg scalar `PARAMETER@WINDOW` each curve is regressed on, per group.
    pub regress_on: Option<String>,
    /// spm-perm: Monte-Carlo permutations above the enumerated ones.
    pub permutations: u64,
    /// spm-perm: seed of the Monte-Carlo permutations.
    pub seed: u64,
    /// The variables (default: the paper's six).
    pub variables: Vec<String>,
    /// The two groups a, b (default: the pairs the study compares, `Study::curve_pairs`).
    pub groups: Vec<String>,
    /// The condition of the legs compared (default: the study's first, if any).
    pub condition: Option<String>,
    /// Welch's unequal variances.
    pub welch: bool,
    /// Unit of analysis: leg or patient.
    #[serde(deserialize_with = "from_str")]
    pub unit: Unit,
    /// Report the normality of every design's residuals over the cycle (also on when
    /// the study's `[analysis] normality` is true).
    pub normality: bool,
}

impl Default for CurvesOptions {
    fn default() -> Self {
        CurvesOptions {
            alpha: 0.05,
            method: CurveMethod::default(),
            one_tailed: false,
            regress_on: None,
            permutations: SpmPermutations::DEFAULT_ITERATIONS,
            seed: SpmPermutations::default().seed(),
            variables: Vec::new(),
            groups: Vec::new(),
            condition: None,
            welch: false,
            unit: Unit::default(),
            normality: false,
        }
    }
}

fn from_str<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: FromStr,
    T::Err: Display,
{
    let s = String::deserialize(d)?;
    s.parse().map_err(serde::de::Error::custom)
}

/// A switch as the caller writes it: `--welch` or `welch`.
fn switch(naming: Naming, setting: &str) -> String {
    match naming {
        Naming::Flags => format!("--{}", setting.replace('_', "-")),
        Naming::Keywords => setting.to_owned(),
    }
}

fn value_error(
    setting: String,
    source: impl std::error::Error + Send + Sync + 'static,
) -> CurvesOptionsError {
    CurvesOptionsError::Value {
        setting,
        source: Box::new(source),
    }
}

impl CurvesOptions {
    /// The comparison these settings ask of `study`: the first of
    /// [`CurvesOptions::configs`] (the pair of groups `groups` names, else the study's
    /// first, with the study's paired designs); an error when the study compares
    /// nothing over the cycle.
    pub fn config(
        &self,
        study: &Study,
        naming: Naming,
    ) -> Result<CurvesConfig, CurvesOptionsError> {
        let mut all = self.configs(study, naming)?;
        if all.is_empty() {
            return Err(CurvesOptionsError::Conflict(format!(
                "the study `{}` compares nothing over the gait cycle (no unpaired comparison \
                 of two groups, no paired design): give two groups with {}",
                study.name(),
                naming.name("groups", "A,B")
            )));
        }
        Ok(all.remove(0))
    }

    /// The comparisons a study's report and figures draw: [`CurvesOptions::configs`]
    /// in the study's own unit of analysis, whatever `unit` says.
    pub fn study_configs(
        &self,
        study: &Study,
        naming: Naming,
    ) -> Result<Vec<CurvesConfig>, CurvesOptionsError> {
        CurvesOptions {
            unit: study.analysis_config().unit,
            ..self.clone()
        }
        .configs(study, naming)
    }

    /// Every comparison over the cycle these settings ask of `study` (none when it
    /// asks none and `groups` names none): one per pair of groups ([`Study::curve_pairs`], or the pair `groups` names),
    /// the study's paired designs (by condition, by visit, left–right; one SPM{t} of
    /// a − b per design) on the first; a study with paired designs only gives one
    /// comparison of those designs alone (`between_groups` false).
    pub fn configs(
        &self,
        study: &Study,
        naming: Naming,
    ) -> Result<Vec<CurvesConfig>, CurvesOptionsError> {
        let pairs = if self.groups.is_empty() {
            study.curve_pairs()
        } else {
            match groups(&self.groups, 2, study, naming)?.as_slice() {
                [a, b] => vec![(a.clone(), b.clone())],
                _ => {
                    return Err(StudyError::Setting {
                        setting: naming.name("groups", &self.groups.join(",")),
                        reason: "give two groups, a,b".into(),
                    }
                    .into())
                }
            }
        };
        let base = self.base(study, naming)?;
        let designs: Vec<CurveDesignSpec> =
            CurveDesignSpec::from_paired(&study.analysis_config().paired)
                .into_iter()
                .map(|d| CurveDesignSpec {
                    ci: study.curve_design_ci(&d),
                    ..d
                })
                .collect();
        let anovas = study.curve_anovas().to_vec();
        let hotellings = study.curve_hotellings().to_vec();
        if pairs.is_empty() {
            if designs.is_empty() && anovas.is_empty() && hotellings.is_empty() {
                return Ok(Vec::new());
            }
            if self.regress_on.is_some() {
                return Err(CurvesOptionsError::Conflict(format!(
                    "{} regresses the curves of two compared groups; the study `{}` compares \
                     no groups: give two with {}",
                    switch(naming, "regress_on"),
                    study.name(),
                    naming.name("groups", "A,B")
                )));
            }
            return Ok(vec![CurvesConfig {
                between_groups: false,
                designs,
                anovas,
                hotellings,
                ..base
            }]);
        }
        Ok(pairs
            .into_iter()
            .enumerate()
            .map(|(i, (a, b))| CurvesConfig {
                ci: study.curve_ci(&a, &b),
                group_a: a,
                group_b: b,
                designs: if i == 0 { designs.clone() } else { Vec::new() },
                anovas: if i == 0 { anovas.clone() } else { Vec::new() },
                hotellings: if i == 0 {
                    hotellings.clone()
                } else {
                    Vec::new()
                },
                ..base.clone()
            })
            .collect())
    }

    /// Every setting but the groups and the designs.
    fn base(&self, study: &Study, naming: Naming) -> Result<CurvesConfig, CurvesOptionsError> {
        let bad = |setting: &str, value: &str, reason: String| StudyError::Setting {
            setting: naming.name(setting, value),
            reason,
        };
        let mut c = CurvesConfig::default();
        if !self.variables.is_empty() {
            c.variables = self
                .variables
                .iter()
                .map(|v| {
                    analysis::curve_parameter(v)
                        .map_err(|e| value_error(naming.name("variables", v), e))
                })
                .collect::<Result<_, _>>()?;
        }
        c.alpha = Alpha::new(self.alpha).map_err(|e| value_error(switch(naming, "alpha"), e))?;
        c.variance = if self.welch {
            Variance::Welch
        } else {
            Variance::Pooled
        };
        c.unit = self.unit;
        c.condition = match &self.condition {
            Some(x) if study.conditions().iter().any(|s| s == x) => Some(x.clone()),
            Some(x) => {
                let known = if study.conditions().is_empty() {
                    "none".to_owned()
                } else {
                    study.conditions().join(", ")
                };
                let reason = format!("the study's conditions are {known}");
                return Err(bad("condition", x, reason).into());
            }
            None => study.conditions().first().cloned(),
        };
        c.method = self.method;
        c.normality = self.normality || study.curve_normality();
        c.tails = if self.one_tailed {
            Tails::One
        } else {
            Tails::Two
        };
        c.permutations = SpmPermutations::new(self.permutations, self.seed)
            .map_err(|e| value_error(switch(naming, "permutations"), e))?;
        if self.welch && self.method == CurveMethod::SpmPermutation {
            return Err(StudyError::Setting {
                setting: format!(
                    "{} with {}",
                    switch(naming, "welch"),
                    naming.name("method", "spm-perm")
                ),
                reason: format!(
                    "permutation inference uses t only, so it does not assume equal \
                     variances; drop {} (or use {})",
                    switch(naming, "welch"),
                    naming.name("method", "spm")
                ),
            }
            .into());
        }
        if let Some(spec) = &self.regress_on {
            if self.method == CurveMethod::Pointwise {
                return Err(CurvesOptionsError::Conflict(format!(
                    "{} needs {} or spm-perm (a regression has no uncorrected pointwise \
                     variant here)",
                    switch(naming, "regress_on"),
                    naming.name("method", "spm")
                )));
            }
            c.regress_on = Some(regress_on(spec, naming)?);
        }
        Ok(c)
    }
}

/// `PARAMETER@WINDOW`: a parameter name and a study window or `NAME=START:END`.
pub fn regress_on(spec: &str, naming: Naming) -> Result<(Parameter, Window), CurvesOptionsError> {
    let setting = || naming.name("regress_on", spec);
    let Some((p, w)) = spec.split_once('@') else {
        return Err(StudyError::Setting {
            setting: setting(),
            reason: "expected PARAMETER@WINDOW, e.g. ankle_plantarflexion@stance".into(),
        }
        .into());
    };
    let parameter = analysis::curve_parameter(p).map_err(|e| value_error(setting(), e))?;
    let known = analysis::AnalysisConfig::study_windows();
    let window = match known.iter().find(|k| k.name() == w.trim()) {
        Some(k) => k.clone(),
        None if w.contains('=') => Window::parse(w).map_err(|e| value_error(setting(), e))?,
        None => {
            let names: Vec<&str> = known.iter().map(|k| k.name()).collect();
            return Err(StudyError::Setting {
                setting: setting(),
                reason: format!(
                    "unknown window `{w}` (known: {}; or NAME=START:END)",
                    names.join(", ")
                ),
            }
            .into());
        }
    };
    Ok((parameter, window))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_setting_as_the_caller_wrote_it() {
        let study = Study::brunner2008();
        let one = CurvesOptions {
            groups: vec!["hemiplegia".into()],
            ..CurvesOptions::default()
        };
        let flags = one.config(&study, Naming::Flags).unwrap_err().to_string();
        assert_eq!(flags, "--groups hemiplegia: give two groups, a,b");
        let keywords = one
            .config(&study, Naming::Keywords)
            .unwrap_err()
            .to_string();
        assert_eq!(keywords, "groups='hemiplegia': give two groups, a,b");
        let pointwise = CurvesOptions {
            method: CurveMethod::Pointwise,
            regress_on: Some("ankle_plantarflexion@stance".into()),
            ..CurvesOptions::default()
        };
        let e = pointwise.config(&study, Naming::Flags).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("--regress-on needs --method spm or spm-perm"));
    }

    #[test]
    fn defaults_compare_the_studys_first_two_groups() {
        let study = Study::brunner2008();
        let c = CurvesOptions::default()
            .config(&study, Naming::Keywords)
            .unwrap();
        let groups = study.group_names();
        assert_eq!(
            (c.group_a, c.group_b),
            (groups[0].clone(), groups[1].clone())
        );
        assert!(c.between_groups && c.designs.is_empty());
        assert_eq!(c.alpha, Alpha::new(0.05).unwrap());
        let (p, w) = regress_on("ankle_plantarflexion@stance", Naming::Flags).unwrap();
        assert_eq!((p, w.name()), (Parameter::AnklePlantarflexion, "stance"));
    }

    #[test]
    fn a_one_group_paired_study_compares_its_pairs_only() {
        let study = Study::from_toml_str(
            "name = \"one\"\nconditions = [\"barefoot\", \"afo\"]\n[[groups]]\nname = \"all\"\ncolumn = \"involved\"\nvalues = [\"true\"]\n[criteria]\npreset = \"none\"\n[[comparisons]]\ndesign = \"paired\"\nby = \"condition\"\na = \"barefoot\"\nb = \"afo\"\nparameters = [\"knee_flexion@stance\"]\n",
            None,
        )
        .unwrap();
        let all = CurvesOptions::default()
            .configs(&study, Naming::Flags)
            .unwrap();
        assert_eq!(all.len(), 1);
        assert!(!all[0].between_groups);
        assert_eq!(all[0].designs.len(), 1);
        assert_eq!(all[0].designs[0].group, "all");
        // Asking for a regression on groups the study does not compare is an error.
        let e = CurvesOptions {
            regress_on: Some("ankle_plantarflexion@stance".into()),
            ..CurvesOptions::default()
        }
        .config(&study, Naming::Flags)
        .unwrap_err();
        assert!(e.to_string().starts_with("--regress-on regresses"), "{e}");
    }
}

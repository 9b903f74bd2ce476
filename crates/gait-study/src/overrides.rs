//! The analysis settings a caller gives on top of a study: the CLI's `analyze` flags
//! and the Python package's keyword arguments, applied by one function so both give
//! the same analysis.

use gaitstats::analysis::{
    self, AnalysisConfig, ComparisonSpec, CorrCi, CorrMethod, CorrelationSpec, Test, Unit,
};
use gaitstats::stats::{Adjust, PValue, ParseTestError, Permutation, Variance};
use gaitstats::{measure, Parameter, Window};
use serde::Deserialize;

use crate::error::{Result, StudyError};
use crate::study::{SpearmanP, Study};

/// How a setting is named in errors: as a CLI flag (`--windows swing`) or as a
/// keyword argument (`windows='swing'`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naming {
    /// As a CLI flag: `--windows swing`.
    Flags,
    /// As a Python keyword argument: `windows='swing'`.
    Keywords,
}

impl Naming {
    pub(crate) fn name(self, setting: &str, value: &str) -> String {
        match self {
            Naming::Flags => format!("--{} {value}", setting.replace('_', "-")),
            Naming::Keywords => format!("{setting}='{value}'"),
        }
    }
}

/// Settings over the study's analysis; every field left empty keeps the study's.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnalysisOverrides {
    /// x parameters of the correlations (default `ankle_plantarflexion`).
    pub x: Vec<String>,
    /// y parameters (default `pelvic_retraction`, `hip_internal_rotation`).
    pub y: Vec<String>,
    /// Windows of the correlations and comparisons (default stance, midstance and
    /// every user window).
    pub windows: Vec<String>,
    /// User windows `NAME=START:END`.
    pub window: Vec<String>,
    /// One or two groups (a, b).
    pub groups: Vec<String>,
    /// Comparisons `PARAM@WINDOW` (or the bare name of a leg-level parameter: `gps`,
    /// `gvs_knee_flexion`, `cadence`) replacing the study's.
    pub compare: Vec<String>,
    /// Welch's t-test instead of Student's.
    pub welch: bool,
    /// Spearman's p: auto, t or exact.
    pub spearman_p: Option<SpearmanP>,
    /// Monte-Carlo permutations of an exact p above n = 10.
    pub permutations: Option<u64>,
    /// Seed of the permutations.
    pub seed: Option<u64>,
    /// p adjustment: none, holm, bh.
    pub adjust: Option<String>,
    /// Unit of analysis: leg or patient.
    pub unit: Option<String>,
    /// The test of every comparison (`student`, `welch`, `mann_whitney`, `lmm`; a
    /// paired design takes `paired_t`, `wilcoxon` or `lmm`).
    pub compare_test: Option<String>,
    /// The method of every correlation: `spearman`, `pearson` or `rmcorr`.
    pub correlation: Option<String>,
}

impl AnalysisOverrides {
    /// Whether a setting replaces the study's correlations and comparisons.
    fn replaces_specs(&self) -> bool {
        !(self.x.is_empty()
            && self.y.is_empty()
            && self.windows.is_empty()
            && self.groups.is_empty()
            && self.compare.is_empty()
            && self.window.is_empty())
    }

    /// The study's analysis with these settings on top.
    pub fn apply(&self, study: &Study, naming: Naming) -> Result<AnalysisConfig> {
        let bad = |setting: &str, value: &str, reason: String| StudyError::Setting {
            setting: naming.name(setting, value),
            reason,
        };
        let mut config = study.analysis_config().clone();
        if self.welch {
            config.variance = Variance::Welch;
        }
        if let Some(method) = self.spearman_p {
            config.p_value = match method {
                SpearmanP::Auto => PValue::Auto,
                SpearmanP::T => PValue::TApprox,
                SpearmanP::Exact => {
                    let n = self
                        .permutations
                        .unwrap_or(Permutation::DEFAULT_PERMUTATIONS);
                    let seed = self.seed.unwrap_or(Permutation::DEFAULT_SEED);
                    PValue::Exact(
                        Permutation::new(n, seed)
                            .map_err(|e| bad("permutations", &n.to_string(), e.to_string()))?,
                    )
                }
            };
        }
        if let Some(a) = &self.adjust {
            config.adjust = a
                .parse::<Adjust>()
                .map_err(|e| bad("adjust", a, e.to_string()))?;
        }
        if let Some(u) = &self.unit {
            config.unit = u
                .parse::<Unit>()
                .map_err(|e| bad("unit", u, e.to_string()))?;
        }
        if !self.replaces_specs() {
            return self.retest(config, naming);
        }
        let windows = &mut config.windows;
        let mut user_windows = Vec::new();
        for spec in &self.window {
            let w = Window::parse(spec).map_err(|e| bad("window", spec, e.to_string()))?;
            if windows.iter().any(|x| x.name() == w.name()) {
                return Err(bad(
                    "window",
                    spec,
                    format!("a window named `{}` exists already", w.name()),
                ));
            }
            user_windows.push(w.name().to_owned());
            windows.push(w);
        }
        let over: Vec<String> = if self.windows.is_empty() {
            ["stance", "midstance"]
                .into_iter()
                .map(String::from)
                .chain(user_windows)
                .collect()
        } else {
            self.windows.iter().map(|w| w.trim().to_owned()).collect()
        };
        let mut over_keys = Vec::with_capacity(over.len());
        for w in &over {
            let known = windows.iter().any(|x| x.name() == measure::key_name(w));
            match measure::resolve_window(w, windows) {
                Ok(key) => over_keys.push(key),
                Err(e) if known || !e.contains("no window named") => {
                    return Err(bad("windows", w, e))
                }
                Err(_) => {
                    return Err(bad(
                        "windows",
                        w,
                        format!(
                            "no such window (defined: {}; add one with {})",
                            windows
                                .iter()
                                .map(|x| x.name())
                                .collect::<Vec<_>>()
                                .join(", "),
                            naming.name("window", "NAME=START:END")
                        ),
                    ))
                }
            }
        }
        let over_ref: Vec<&str> = over_keys.iter().map(String::as_str).collect();
        // A name with `@WINDOW[:MEASURE]` keeps its own window (`knee_flexion@swing:max`).
        let mut parameters =
            |names: &[String], setting: &str| -> Result<Vec<(Parameter, Option<String>)>> {
                names
                    .iter()
                    .map(|n| {
                        if n.contains('@') {
                            measure::resolve_spec(n, windows).map_err(|e| bad(setting, n, e))
                        } else {
                            analysis::parameter(n)
                                .map(|p| (p, None))
                                .map_err(|e| bad(setting, n, e.to_string()))
                        }
                    })
                    .collect()
            };
        let xs = if self.x.is_empty() {
            vec![(Parameter::AnklePlantarflexion, None)]
        } else {
            parameters(&self.x, "x")?
        };
        let ys = if self.y.is_empty() {
            vec![
                (Parameter::PelvicRetraction, None),
                (Parameter::HipInternalRotation, None),
            ]
        } else {
            parameters(&self.y, "y")?
        };
        let groups = groups(&self.groups, 2, study, naming)?;
        let group_ref: Vec<&str> = groups.iter().map(String::as_str).collect();
        // In a study with conditions, each correlation is asked in each condition.
        let conditions: Vec<Option<String>> = if study.conditions().is_empty() {
            vec![None]
        } else {
            study.conditions().iter().cloned().map(Some).collect()
        };
        let free = |list: &[(Parameter, Option<String>)]| -> Vec<Parameter> {
            list.iter()
                .filter(|(_, w)| w.is_none())
                .map(|(p, _)| *p)
                .collect()
        };
        let (free_x, free_y) = (free(&xs), free(&ys));
        // The pairs without a window of their own over the windows; those with one
        // over it (x and y of one pair share one window and measure).
        let mut set = AnalysisConfig::correlation_set(&group_ref, &over_ref, &free_x, &free_y);
        for (x, wx) in &xs {
            for (y, wy) in &ys {
                let key = match (wx, wy) {
                    (None, None) => continue,
                    (Some(a), Some(b)) if a != b => {
                        return Err(bad(
                            "x",
                            &format!("{x}@{a}"),
                            format!(
                                "x and y of one correlation share one window and measure (y is {y}@{b})"
                            ),
                        ))
                    }
                    (Some(k), _) | (None, Some(k)) => k,
                };
                set.extend(AnalysisConfig::correlation_set(
                    &group_ref,
                    &[key.as_str()],
                    &[*x],
                    &[*y],
                ));
            }
        }
        let mut correlations = Vec::new();
        for c in set {
            for cond in &conditions {
                correlations.push(CorrelationSpec {
                    condition: cond.clone(),
                    ..c.clone()
                });
            }
        }
        let comparisons = match (groups.as_slice(), self.compare.is_empty()) {
            ([a, b], true) => AnalysisConfig::study_comparisons(a, b, &over_ref),
            ([a, b], false) => self
                .compare
                .iter()
                .map(|spec| {
                    let (parameter, window) = measure::resolve_spec(spec, windows)
                        .map_err(|e| bad("compare", spec, e))?;
                    Ok(ComparisonSpec {
                        parameter,
                        window,
                        group_a: a.clone(),
                        group_b: b.clone(),
                        condition: None,
                        test: None,
                    })
                })
                .collect::<Result<Vec<_>>>()?,
            _ => Vec::new(),
        };
        config.correlations = correlations;
        config.comparisons = comparisons;
        self.retest(config, naming)
    }

    /// `compare_test` on every comparison (unpaired ones take an unpaired test or
    /// lmm, paired ones a paired test or lmm) and `correlation` on every correlation.
    fn retest(&self, mut config: AnalysisConfig, naming: Naming) -> Result<AnalysisConfig> {
        let bad = |setting: &str, value: &str, reason: String| StudyError::Setting {
            setting: naming.name(setting, value),
            reason,
        };
        if let Some(t) = &self.compare_test {
            let test: Test = t
                .trim()
                .parse()
                .map_err(|e: ParseTestError| bad("compare_test", t, e.to_string()))?;
            if test.is_paired() && !config.comparisons.is_empty() {
                return Err(bad(
                    "compare_test",
                    t,
                    "a paired test; the unpaired comparisons take student, welch, mann_whitney or lmm".into(),
                ));
            }
            for c in &mut config.comparisons {
                c.test = Some(test);
            }
            if !(test.is_paired() || test.is_mixed() || config.paired.is_empty()) {
                return Err(bad(
                    "compare_test",
                    t,
                    "an unpaired test; the study's paired designs take paired_t, wilcoxon or lmm"
                        .into(),
                ));
            }
            for c in &mut config.paired {
                c.test = test;
            }
            // A design that asked two tests now asks the same one twice.
            config.comparisons.dedup();
            config.paired.dedup();
        }
        if let Some(m) = &self.correlation {
            let method: CorrMethod = m
                .parse()
                .map_err(|e: analysis::AnalysisError| bad("correlation", m, e.to_string()))?;
            for c in &mut config.correlations {
                c.method = method;
                if method != CorrMethod::Spearman {
                    c.ci = CorrCi::FisherZ;
                }
            }
        }
        Ok(config)
    }
}

/// The groups a caller names (default: the study's first `max`). A study that defines
/// its groups (a study file) knows them all: another name is an error naming them.
pub fn groups(list: &[String], max: usize, study: &Study, naming: Naming) -> Result<Vec<String>> {
    let default = study.group_names();
    if list.is_empty() {
        return Ok(default.iter().take(max).cloned().collect());
    }
    let joined = list.join(",");
    let bad = |reason: String| StudyError::Setting {
        setting: naming.name("groups", &joined),
        reason,
    };
    let g: Vec<String> = list.iter().map(|s| s.trim().to_owned()).collect();
    if g.iter().any(String::is_empty) || g.len() > max {
        return Err(bad(format!(
            "give {} group name(s), comma-separated",
            if max == 1 { "one" } else { "one or two" }
        )));
    }
    if g.len() == 2 && g[0] == g[1] {
        return Err(bad("the two groups are the same".into()));
    }
    if study.groups().is_some() {
        if let Some(x) = g.iter().find(|x| !study.has_group(x)) {
            return Err(bad(format!(
                "the study `{}` has no group `{x}` (its groups: {})",
                study.name(),
                default.join(", ")
            )));
        }
    }
    Ok(g)
}

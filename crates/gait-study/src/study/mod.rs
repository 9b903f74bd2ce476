//! A study's design: groups, criteria, conditions, windows, correlations and
//! comparisons (unpaired, paired, left–right), read from a TOML study file
//! ([`Study::from_toml`]) or built in code ([`Study::brunner2008`]), validated once.
//!
//! Every key is documented with examples in `docs/study.md`.

use std::path::{Path, PathBuf};

use gaitstats::analysis::{
    self, AnalysisConfig, AnovaFactors, AnovaSpec, Balance, ComparisonDesign as Design,
    ComparisonSpec, CorrCi, CorrMethod, CorrelationSpec, CurveDesignSpec, HotellingSpec,
    PairedSpec, Pairing, Test, Unit, CYCLE_0_25,
};
use gaitstats::cohort::{GroupDef, Groups, Preset};
use gaitstats::measure;
use gaitstats::stats::{Adjust, PValue, Permutation, Variance};
use gaitstats::window::Bound;
use gaitstats::{Criteria, Parameter, Window};
use serde::{Deserialize, Serialize};

use crate::error::{Result, StudyError};
use crate::limits::{groups_once, Expansion};

mod build;
mod expand;
mod hotelling;
use build::build;
use expand::*;

/// Where the study's data are (paths as given, relative ones resolved against the
/// study file's folder).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyData {
    /// The legs table.
    pub legs: PathBuf,
    /// The kinematics files or glob patterns.
    pub kinematics: Vec<String>,
    /// The per-cycle spatiotemporal table (`import-c3d --spatiotemporal-out`), if any.
    pub spatiotemporal: Option<PathBuf>,
}

/// How the p of a Spearman correlation is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SpearmanP {
    /// Exact (full enumeration) for n ≤ 10 without ties, the t-approximation above,
    /// as R's `cor.test` (the default).
    #[default]
    Auto,
    /// The t-approximation everywhere, as `scipy.stats.spearmanr`.
    T,
    /// A permutation p everywhere (enumeration for n ≤ 10, seeded Monte-Carlo above).
    Exact,
}

/// The shipped study file of the paper, `data/studies/brunner2008.toml`: what
/// [`Study::brunner2008`] reads.
pub const BRUNNER2008_TOML: &str = include_str!("../../../../data/studies/brunner2008.toml");

/// A validated study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    name: String,
    description: Option<String>,
    path: Option<PathBuf>,
    data: Option<StudyData>,
    /// `None`: each diagnosis the diagnosis criterion admits is its own group (the
    /// paper's study built in code, whose groups follow `--diagnoses`).
    groups: Option<Vec<GroupDef>>,
    preset: Preset,
    criteria: Criteria,
    conditions: Vec<String>,
    config: AnalysisConfig,
    spearman_p: SpearmanP,
    model: bool,
    /// The ANOVA designs over the gait cycle (`design = "anova"`).
    anovas: Vec<AnovaSpec>,
    /// The Hotelling designs over the gait cycle (`design = "hotelling"`).
    hotellings: Vec<HotellingSpec>,
    /// The group pairs whose curve comparison carries the mean difference's
    /// confidence band (`ci = true` on an unpaired comparison).
    ci_pairs: Vec<(String, String)>,
    /// The paired curve designs carrying the band (`ci = true` on a paired or
    /// left–right comparison).
    ci_designs: Vec<CurveDesignSpec>,
    /// `[analysis] normality`: every curve design reports its residuals' normality.
    normality: bool,
    /// The GDI's typically developing controls (`[indices] gdi_controls`).
    gdi_controls: Option<PathBuf>,
    /// A lab's GDI feature basis (`[indices] gdi_basis`).
    gdi_basis: Option<PathBuf>,
}

// ---------------------------------------------------------------------------------
// The file's shape (serde), turned into a `Study` by `build`.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: String,
    description: Option<String>,
    data: Option<DataFile>,
    #[serde(default)]
    groups: Vec<GroupDef>,
    criteria: Option<toml::Table>,
    #[serde(default)]
    conditions: Vec<String>,
    #[serde(default)]
    analysis: AnalysisFile,
    #[serde(default)]
    windows: Vec<WindowFile>,
    #[serde(default)]
    correlations: Vec<CorrelationFile>,
    #[serde(default)]
    comparisons: Vec<ComparisonFile>,
    /// The triceps model's sections in the report (runs, claims, summary).
    #[serde(default)]
    model: bool,
    /// Inputs of the gait indices (the GDI's controls).
    indices: Option<IndicesFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IndicesFile {
    /// A kinematics table of typically developing controls (the GDI's).
    gdi_controls: Option<PathBuf>,
    /// A lab's GDI feature basis (459 rows × k features; gaitstats::gdi::basis).
    gdi_basis: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DataFile {
    legs: PathBuf,
    kinematics: OneOrMany,
    spatiotemporal: Option<PathBuf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnalysisFile {
    unit: Option<String>,
    /// `student` (default) or `welch` for comparisons that name no test.
    t_test: Option<String>,
    spearman_p: Option<SpearmanP>,
    permutations: Option<u64>,
    seed: Option<u64>,
    adjust: Option<String>,
    /// Report the normality of every curve design's residuals (spm1d's `normality.k2`).
    normality: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WindowFile {
    name: String,
    start: BoundFile,
    end: BoundFile,
}

/// A window's bound: a % of the cycle, or `"foot_off"`, `"stance:F"`, `"swing:F"`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum BoundFile {
    Pct(f64),
    Event(String),
}

impl BoundFile {
    fn bound(&self) -> std::result::Result<Bound, String> {
        match self {
            BoundFile::Pct(p) => Ok(Bound::Pct { pct: *p }),
            BoundFile::Event(t) => Bound::parse(t),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    fn list(&self) -> Vec<String> {
        match self {
            OneOrMany::One(s) => vec![s.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CorrelationFile {
    x: OneOrMany,
    y: OneOrMany,
    /// Required unless every x and y is leg-level.
    windows: Option<OneOrMany>,
    groups: Option<Vec<String>>,
    conditions: Option<Vec<String>>,
    method: Option<CorrMethod>,
    /// `fisher_z` (default) or, for Spearman, `cluster_bootstrap`.
    ci: Option<String>,
    /// Samples of the cluster bootstrap (default 2000).
    bootstrap_samples: Option<u64>,
    /// Seed of the cluster bootstrap (default 20080301).
    bootstrap_seed: Option<u64>,
}

/// A comparison's `design` key: the scalar designs, or an ANOVA over the cycle.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum FileDesign {
    Unpaired,
    Paired,
    LeftRight,
    Anova,
    Hotelling,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ComparisonFile {
    design: FileDesign,
    /// ANOVA: `["group"]`, `["condition"]`, `["group", "condition"]`,
    /// `["group", "side"]` or `["condition", "side"]`.
    factors: Option<Vec<String>>,
    /// ANOVA, Hotelling: the curves tested (Hotelling: together).
    variables: Option<Vec<String>>,
    /// Unpaired, paired, left–right: the curve comparison carries the simultaneous
    /// confidence band of the mean difference a − b.
    ci: Option<bool>,
    /// ANOVA: per-leg covariates (ANCOVA), e.g. `["walking_speed"]`.
    covariates: Option<Vec<String>>,
    /// ANOVA `factors = ["group", "side"]`: `"first"` keeps the first n legs of each
    /// cell when the cells differ in size (spm1d's `anova2` needs equal cells).
    balance: Option<String>,
    /// `condition` or `visit` (paired designs).
    by: Option<String>,
    a: Option<String>,
    b: Option<String>,
    groups: Option<Vec<String>>,
    tests: Option<Vec<Test>>,
    #[serde(default)]
    parameters: Vec<String>,
    /// Unpaired comparisons within each of these conditions.
    conditions: Option<Vec<String>>,
}

/// The interval a `[[correlations]]` entry asks: `ci`, `bootstrap_samples`,
/// `bootstrap_seed`.
fn correlation_ci(c: &CorrelationFile, method: CorrMethod, key: &str) -> Result<CorrCi> {
    use gaitstats::stats::cluster_bootstrap::ClusterBootstrap;
    match c.ci.as_deref().map(str::trim) {
        None | Some("fisher_z") => {
            if c.bootstrap_samples.is_some() || c.bootstrap_seed.is_some() {
                return Err(StudyError::study(format!(
                    "{key}: bootstrap_samples and bootstrap_seed belong to ci = \"cluster_bootstrap\""
                )));
            }
            Ok(CorrCi::FisherZ)
        }
        Some("cluster_bootstrap") if method == CorrMethod::Spearman => {
            let b = ClusterBootstrap::new(
                c.bootstrap_samples.unwrap_or(ClusterBootstrap::DEFAULT_SAMPLES),
                c.bootstrap_seed.unwrap_or(ClusterBootstrap::DEFAULT_SEED),
            )
            .map_err(|e| StudyError::study(format!("{key}: {e}")))?;
            Ok(CorrCi::ClusterBootstrap(b))
        }
        Some("cluster_bootstrap") => Err(StudyError::study(format!(
            "{key}: ci = \"cluster_bootstrap\" is for Spearman's rho (method = \"{}\" has its own interval)",
            method.name()
        ))),
        Some(other) => Err(StudyError::study(format!(
            "{key}: unknown ci `{other}`: expected fisher_z or cluster_bootstrap"
        ))),
    }
}

impl Study {
    /// The paper's study (Brunner et al. 2008): the shipped
    /// `data/studies/brunner2008.toml` ([`BRUNNER2008_TOML`]), with one difference
    /// from reading that file with `--study`: its groups are the diagnoses the
    /// diagnosis criterion admits (hemiplegia and diplegia, the two the file names),
    /// so that `--diagnoses` changes the groups too. No path: nothing is resolved
    /// against it and reports name no file.
    pub fn brunner2008() -> Study {
        let mut study = Study::from_toml_str(BRUNNER2008_TOML, None)
            .expect("the shipped data/studies/brunner2008.toml is a valid study (tested)");
        study.groups = None;
        study
    }

    /// Reads and validates a study file.
    pub fn from_toml(path: &Path) -> Result<Study> {
        let text = gait_core::input::read_text_bounded(path).map_err(|source| StudyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Study::from_toml_str(&text, Some(path)).map_err(|e| match e {
            StudyError::Study { reason, .. } => StudyError::Study {
                path: Some(path.to_path_buf()),
                reason,
            },
            other => other,
        })
    }

    /// Parses a study from TOML text; `path` (the file it came from) resolves the
    /// `[data]` paths.
    pub fn from_toml_str(text: &str, path: Option<&Path>) -> Result<Study> {
        let file: StudyFile = toml::from_str(text)
            .map_err(|e| StudyError::study(gait_core::echo::clip_lines(e.to_string().trim())))?;
        build(file, path)
    }

    /// The study's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What the study is, in one line.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// The file it was read from (`None`: built in code).
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The study's own data (`[data]`), if it names any.
    pub fn data(&self) -> Option<&StudyData> {
        self.data.as_ref()
    }

    /// The groups the study defines (`None`: one group per admitted diagnosis).
    pub fn groups(&self) -> Option<&[GroupDef]> {
        self.groups.as_deref()
    }

    /// The group names, in order: the defined groups, or the diagnoses the diagnosis
    /// criterion admits (empty when it is off: then every diagnosis in the data).
    pub fn group_names(&self) -> Vec<String> {
        match &self.groups {
            Some(defs) => defs.iter().map(|g| g.name.clone()).collect(),
            None if self.criteria.diagnosis.enabled => self
                .criteria
                .diagnosis
                .include
                .iter()
                .map(|d| d.trim().to_lowercase())
                .collect(),
            None => vec![analysis::GROUP_A.into(), analysis::GROUP_B.into()],
        }
    }

    /// Whether `name` is one of the study's groups (always, for diagnosis groups
    /// once the diagnosis criterion is off).
    pub fn has_group(&self, name: &str) -> bool {
        match &self.groups {
            Some(defs) => defs.iter().any(|g| g.name == name),
            None if self.criteria.diagnosis.enabled => self.group_names().iter().any(|g| g == name),
            None => true,
        }
    }

    /// The groups as the cohort applies them.
    pub fn cohort_groups(&self) -> Groups {
        match &self.groups {
            Some(defs) => Groups::Defined(defs.clone()),
            None => Groups::ByDiagnosis,
        }
    }

    /// The criteria preset the file started from.
    pub fn preset(&self) -> Preset {
        self.preset
    }

    /// The criteria in force.
    pub fn criteria(&self) -> &Criteria {
        &self.criteria
    }

    /// Replaces the criteria (the CLI's flags override the file's).
    pub fn set_criteria(&mut self, criteria: Criteria) {
        self.criteria = criteria;
    }

    /// The conditions the study declares (empty: the tables have no `condition`
    /// column).
    pub fn conditions(&self) -> &[String] {
        &self.conditions
    }

    /// How Spearman's p is obtained.
    pub fn spearman_p(&self) -> SpearmanP {
        self.spearman_p
    }

    /// The analysis the study describes.
    pub fn analysis_config(&self) -> &AnalysisConfig {
        &self.config
    }

    /// The analysis, to adjust (the CLI's flags override the file's).
    pub fn analysis_config_mut(&mut self) -> &mut AnalysisConfig {
        &mut self.config
    }

    /// The two groups a figure sets side by side when nothing else says: the first two.
    pub fn curve_groups(&self) -> Option<(String, String)> {
        match self.group_names().as_slice() {
            [a, b, ..] => Some((a.clone(), b.clone())),
            _ => None,
        }
    }

    /// The pairs of groups the study compares over the gait cycle: the distinct
    /// (a, b) of its unpaired comparisons, in their order. A study that asks no
    /// comparison at all (neither unpaired nor paired nor ANOVA) compares its first two
    /// groups, when it has two; a study with only paired or ANOVA designs compares none.
    pub fn curve_pairs(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = Vec::new();
        for c in &self.config.comparisons {
            let pair = (c.group_a.clone(), c.group_b.clone());
            if !out.contains(&pair) {
                out.push(pair);
            }
        }
        if out.is_empty()
            && self.config.paired.is_empty()
            && self.anovas.is_empty()
            && self.hotellings.is_empty()
        {
            out.extend(self.curve_groups());
        }
        out
    }

    /// The ANOVA designs over the gait cycle (`design = "anova"`), in file order.
    pub fn curve_anovas(&self) -> &[AnovaSpec] {
        &self.anovas
    }

    /// The Hotelling designs over the gait cycle (`design = "hotelling"`), in file order.
    pub fn curve_hotellings(&self) -> &[HotellingSpec] {
        &self.hotellings
    }

    /// Whether the curve comparison of groups a and b carries the confidence band of
    /// the mean difference (`ci = true` on an unpaired comparison of a and b).
    pub fn curve_ci(&self, a: &str, b: &str) -> bool {
        self.ci_pairs.iter().any(|(x, y)| x == a && y == b)
    }

    /// Whether a paired curve design carries the band (`ci = true` on a paired or
    /// left–right comparison that forms it).
    pub fn curve_design_ci(&self, d: &CurveDesignSpec) -> bool {
        self.ci_designs
            .iter()
            .any(|c| c.group == d.group && c.pairing == d.pairing && c.condition == d.condition)
    }

    /// Whether every curve design reports the normality of its residuals over the
    /// cycle (`[analysis] normality = true`).
    pub fn curve_normality(&self) -> bool {
        self.normality
    }

    /// The GDI's controls (`[indices] gdi_controls`, resolved against the study file's
    /// folder), if any.
    pub fn gdi_controls(&self) -> Option<&Path> {
        self.gdi_controls.as_deref()
    }

    /// Sets the GDI's controls (the CLI's `--gdi-controls` overrides the file's).
    pub fn set_gdi_controls(&mut self, path: Option<PathBuf>) {
        if path.is_some() {
            self.gdi_controls = path;
        }
    }

    /// A lab's GDI feature basis (`[indices] gdi_basis`, resolved against the study
    /// file's folder), if any: used instead of the basis fitted on each run.
    pub fn gdi_basis(&self) -> Option<&Path> {
        self.gdi_basis.as_deref()
    }

    /// Sets the GDI's basis file (the CLI's `--gdi-basis` overrides the file's).
    pub fn set_gdi_basis(&mut self, path: Option<PathBuf>) {
        if path.is_some() {
            self.gdi_basis = path;
        }
    }

    /// Whether the data must be read with each trial's curves: the study measures a
    /// parameter per trial (`knee_flexion@swing:max`) or has GDI controls.
    pub fn needs_trial_curves(&self) -> bool {
        self.gdi_controls.is_some() || self.config.windows.iter().any(measure::needs_trials)
    }

    /// Whether the study asks for the triceps model's sections (`model = true`): its
    /// runs, the paper's claims and the summary beside the clinic.
    pub fn includes_model(&self) -> bool {
        self.model
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_study_is_the_shipped_file() {
        let file =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/studies/brunner2008.toml");
        let read = Study::from_toml(&file).expect("the shipped study file");
        let built_in = Study::brunner2008();
        assert_eq!(built_in.name(), "brunner2008");
        assert_eq!(built_in.name(), read.name());
        assert_eq!(built_in.description(), read.description());
        assert_eq!(built_in.preset(), read.preset());
        assert_eq!(built_in.criteria(), read.criteria());
        assert_eq!(built_in.conditions(), read.conditions());
        assert_eq!(built_in.spearman_p(), read.spearman_p());
        assert_eq!(built_in.analysis_config(), read.analysis_config());
        assert_eq!(built_in.data(), None);
        assert!(built_in.includes_model() && read.includes_model());
        assert_eq!(built_in.path(), None);
        // Its groups follow the diagnosis criterion, which admits exactly the file's
        // two groups, each one diagnosis.
        assert_eq!(built_in.groups(), None);
        assert_eq!(built_in.group_names(), read.group_names());
        for g in read.groups().expect("the file's groups") {
            assert_eq!(g.column, "diagnosis");
            assert_eq!(g.values, std::slice::from_ref(&g.name));
        }
        // The paper's analysis as gaitstats defines it (Spearman p: auto).
        let (groups, windows) = (
            [analysis::GROUP_A, analysis::GROUP_B],
            ["stance", "midstance"],
        );
        let mut paper = AnalysisConfig::new(AnalysisConfig::study_windows());
        paper.correlations = AnalysisConfig::correlation_set(
            &groups,
            &windows,
            &[Parameter::AnklePlantarflexion],
            &[Parameter::PelvicRetraction, Parameter::HipInternalRotation],
        );
        paper.comparisons = AnalysisConfig::study_comparisons(groups[0], groups[1], &windows);
        paper.p_value = PValue::Auto;
        assert_eq!(built_in.analysis_config(), &paper);
    }

    #[test]
    fn a_criteria_section_may_list_only_what_changes() {
        let s = Study::from_toml_str(
            "name = \"x\"\n[[groups]]\nname = \"g\"\nvalues = [\"hemiplegia\"]\n[criteria]\n[criteria.botox]\nenabled = false\n",
            None,
        )
        .unwrap();
        assert!(!s.criteria().botox.enabled);
        assert_eq!(s.criteria().botox.months, 6);
        assert!(s.criteria().casting.enabled);
    }

    #[test]
    fn preset_none_switches_every_criterion_off() {
        let s = Study::from_toml_str("name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[criteria]\npreset = \"none\"\n", None).unwrap();
        assert!(s.criteria().active().is_empty());
        assert_eq!(s.preset(), Preset::None);
        let s = Study::from_toml_str(
            "name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[criteria]\npreset = \"none\"\n[criteria.involved]\nenabled = true\n",
            None,
        )
        .unwrap();
        assert_eq!(s.criteria().active().len(), 1);
    }

    #[test]
    fn a_study_file_defines_its_groups() {
        let e = Study::from_toml_str("name = \"x\"\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("[[groups]]"), "{e}");
    }

    #[test]
    fn unknown_keys_groups_and_windows_are_named() {
        let err = |t: &str| Study::from_toml_str(t, None).unwrap_err().to_string();
        assert!(err("name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\nfoo = 1\n").contains("foo"));
        let e = err("name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"unpaired\"\ngroups = [\"hemiplegia\", \"quadriplegia\"]\nparameters = [\"knee_flexion@stance\"]\n");
        assert!(e.contains("no group named `quadriplegia`"), "{e}");
        let e = err("name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"unpaired\"\nparameters = [\"knee_flexion@terminal_swing\"]\n");
        assert!(e.contains("no window named `terminal_swing`"), "{e}");
        let e = err("name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"paired\"\nby = \"condition\"\na = \"barefoot\"\nb = \"afo\"\nparameters = [\"knee_flexion@stance\"]\n");
        assert!(e.contains("declares no conditions"), "{e}");
        let e = err("name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n[[comparisons]]\ndesign = \"unpaired\"\ntests = [\"wilcoxon\"]\nparameters = [\"knee_flexion@stance\"]\n");
        assert!(e.contains("paired test"), "{e}");
    }

    #[test]
    fn paired_comparisons_expand_per_group_parameter_and_test() {
        let s = Study::from_toml_str(
            r#"name = "p"
groups = [
  { name = "hemiplegia", values = ["hemiplegia"] },
  { name = "diplegia", values = ["diplegia"] },
]
conditions = ["barefoot", "afo"]
[criteria]
preset = "none"
[[comparisons]]
design = "paired"
by = "condition"
a = "barefoot"
b = "afo"
tests = ["paired_t", "wilcoxon"]
parameters = ["ankle_plantarflexion@stance", "knee_flexion@initial_contact"]
"#,
            None,
        )
        .unwrap();
        let c = s.analysis_config();
        assert_eq!(c.paired.len(), 2 * 2 * 2);
        assert_eq!(c.paired[0].group, "hemiplegia");
        assert_eq!(c.paired[0].test, Test::PairedT);
        assert_eq!(c.paired[1].test, Test::Wilcoxon);
        assert!(c.comparisons.is_empty());
    }
}

//! Synthetic cohorts in gaitkit's two input formats — **SYNTHETIC, NOT PATIENT DATA**.
//!
//! [`generate`] draws, from a documented statistical model (`docs/sample-cohort.md`), a
//! cohort that mirrors the retrospective study of Brunner et al. (Gait & Posture 2008):
//! 49 hemiplegic children with one involved leg each and 47 diplegic children with 80
//! involved legs that pass every inclusion and exclusion criterion, plus children and
//! legs designed to fail each criterion in turn. Kinematics are the Schwartz et al.
//! (2008) normal curves at free speed plus group-specific deviations (equinus; crouch
//! in diplegia), smooth between-child and between-trial variation, and — in hemiplegia
//! only — a link between plantarflexion and pelvic retraction / hip internal rotation.
//!
//! [`SynthCohort::write_to`] writes `legs.csv`, `kinematics.csv` and `README.txt`;
//! the same [`SynthConfig`] always gives the same bytes (ChaCha8 random streams).
//!
//! ```
//! use gait_synth::{generate, SynthConfig, SAMPLE_SEED};
//!
//! // The shipped sample's design: 224 legs of 111 children, in memory.
//! let cohort = generate(&SynthConfig::new(SAMPLE_SEED, 1)?)?;
//! assert_eq!(cohort.legs().len(), 224);
//! let flow = cohort.designed_flow();
//! assert_eq!(flow.hemiplegia, (49, 49)); // (patients, legs) the criteria keep
//! assert_eq!(flow.diplegia, (47, 80));
//!
//! // legs.csv into any writer: the header, then one row per leg.
//! let mut legs = Vec::new();
//! let rows = cohort.write_legs(&mut legs)?;
//! let text = String::from_utf8(legs)?;
//! assert!(text.starts_with("patient_id,side,diagnosis,"));
//! assert_eq!(rows as usize, text.lines().count() - 1);
//!
//! // kinematics.csv is streamed from the model, one row per sample.
//! assert_eq!(cohort.write_kinematics(std::io::sink())?, cohort.kinematics_rows());
//!
//! // Or the three files into a directory.
//! let dir = std::env::temp_dir().join(format!("gait-synth-doc-{}", std::process::id()));
//! let written = cohort.write_to(&dir)?;
//! assert_eq!(written.legs_rows, 224);
//! assert!(std::fs::read_to_string(&written.readme)?.starts_with("SYNTHETIC"));
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod conditions;
mod controls;
mod design;
mod format;
mod model;
mod normative;

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use chrono::NaiveDate;

pub use controls::{write_controls, CONTROL_TRIALS};
pub use design::{Criterion, Expected, Group};

/// The seed the shipped sample (`data/sample/`) is generated with — the study's year.
pub const SAMPLE_SEED: u64 = 2008;

/// Largest accepted `scale` (1000 ⇒ 224 000 legs, about 1.1·10⁸ kinematics rows).
pub const MAX_SCALE: u32 = 1000;

/// Decimals written for angles (deg) and kinetics (N·m/kg, W/kg): 10⁻⁴ is far below
/// any measurement's resolution and keeps the file compact.
pub const VALUE_DECIMALS: u32 = 4;

/// Decimals written for `foot_off_pct` (% of cycle): an event time resolved to 0.01 %.
pub const FOOT_OFF_DECIMALS: u32 = 2;

/// Errors of the synthesiser.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SynthError {
    /// A configuration value outside its valid range.
    #[error("synth option `{field}` = {value}: {reason}")]
    InvalidConfig {
        /// The option's name (`scale`).
        field: &'static str,
        /// The value given, as text.
        value: String,
        /// Why it is refused (the valid range).
        reason: String,
    },
    /// The normative table could not be used.
    #[error("the normative table: {0}")]
    Normative(#[source] gaitstats::Error),
    /// The output folder holds a table synth did not write (no README.txt of synth's
    /// beside it): writing would replace a lab's data with synthetic data.
    #[error(
        "{}: holds {} and no README.txt of `gaitkit synth` ({README_MARK}); synth would \
         overwrite it with synthetic data — choose an empty folder, or pass --force",
        dir.display(),
        file
    )]
    NotSynthetic {
        /// The folder.
        dir: PathBuf,
        /// The table found (`legs.csv`).
        file: &'static str,
    },
    /// A table could not be put in place (`gait_core::output`).
    #[error(transparent)]
    Output(#[from] gait_core::output::OutputError),
    /// A file or directory could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
}

/// The first line of every `README.txt` synth writes: how a folder of synth's is known.
pub const README_MARK: &str = "SYNTHETIC — NOT PATIENT DATA";

/// Refuses an output folder that holds `legs.csv` or `kinematics.csv` without a
/// `README.txt` beginning with [`README_MARK`] (tables synth did not write); a
/// missing or empty folder, or one synth wrote, is fine. The CLI skips it with
/// `--force`.
pub fn check_folder(dir: &Path) -> Result<(), SynthError> {
    let ours =
        std::fs::read_to_string(dir.join("README.txt")).is_ok_and(|s| s.starts_with(README_MARK));
    if ours {
        return Ok(());
    }
    for file in ["legs.csv", "kinematics.csv"] {
        if std::fs::symlink_metadata(dir.join(file)).is_ok() {
            return Err(SynthError::NotSynthetic {
                dir: dir.to_path_buf(),
                file,
            });
        }
    }
    Ok(())
}

/// How many trials each leg has and on which `cycle_pct` grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TrialLayout {
    /// What a gait lab exports: 3–5 trials per leg; about one trial in four sampled
    /// every 2 % (51 samples) rather than every 1 % (101), to exercise resampling; about
    /// one in four without a clean force-plate strike (kinetics empty). The default at
    /// `scale` 1.
    Varied,
    /// A uniform benchmark load: 5 trials × 101 samples per leg, kinetics everywhere.
    /// The default at `scale` > 1 (a 10 000-leg cohort is then 5.05 M rows).
    Uniform,
}

/// What to synthesise. Fields are private; [`SynthConfig::new`] validates.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SynthConfig {
    seed: u64,
    scale: u32,
    layout: TrialLayout,
}

impl SynthConfig {
    /// `seed`: any `u64` (the shipped sample uses [`SAMPLE_SEED`]). `scale` (≥ 1, ≤
    /// [`MAX_SCALE`]): how many copies of the study's design to draw — every count of
    /// the cohort flow is multiplied by it. The layout defaults to
    /// [`TrialLayout::Varied`] at scale 1 and [`TrialLayout::Uniform`] above.
    pub fn new(seed: u64, scale: u32) -> Result<Self, SynthError> {
        if scale == 0 || scale > MAX_SCALE {
            return Err(SynthError::InvalidConfig {
                field: "scale",
                value: scale.to_string(),
                reason: format!("must be between 1 and {MAX_SCALE}"),
            });
        }
        let layout = if scale == 1 {
            TrialLayout::Varied
        } else {
            TrialLayout::Uniform
        };
        Ok(Self {
            seed,
            scale,
            layout,
        })
    }

    /// The same configuration with another trial layout.
    pub fn with_layout(mut self, layout: TrialLayout) -> Self {
        self.layout = layout;
        self
    }

    /// The seed of the random streams.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// How many copies of the study's design are drawn.
    pub fn scale(&self) -> u32 {
        self.scale
    }

    /// How many trials each leg has and on which grid.
    pub fn layout(&self) -> TrialLayout {
        self.layout
    }
}

/// The body side of a leg (gaitstats' own).
pub use gaitstats::Side;

/// One row of the synthetic legs table, with what the design intends for it.
#[derive(Debug, Clone)]
pub struct SynthLeg {
    pub(crate) patient_id: String,
    pub(crate) side: Side,
    pub(crate) diagnosis: String,
    pub(crate) group: Group,
    pub(crate) involved: bool,
    pub(crate) visit_date: NaiveDate,
    pub(crate) age_years: f64,
    pub(crate) body_mass_kg: f64,
    pub(crate) full_gait_analysis: bool,
    pub(crate) independent_walker: bool,
    pub(crate) mg_terminal_swing: bool,
    pub(crate) last_botox_date: Option<NaiveDate>,
    pub(crate) last_casting_date: Option<NaiveDate>,
    pub(crate) previous_surgery: bool,
    pub(crate) expected: Expected,
    /// Realised plantarflexion at initial contact, deg (paper's sign): minus the 0 %
    /// sample of the trial-averaged `ankle_dorsiflexion`, from the values as written.
    pub(crate) pf_at_initial_contact_deg: f64,
}

impl SynthLeg {
    /// The pseudonymous patient id (`S0001`, …; says nothing about the group).
    pub fn patient_id(&self) -> &str {
        &self.patient_id
    }
    /// The leg's side.
    pub fn side(&self) -> Side {
        self.side
    }
    /// The diagnosis as written (some rows capitalised, e.g. `Diplegia`).
    pub fn diagnosis(&self) -> &str {
        &self.diagnosis
    }
    /// The group the design puts the child in.
    pub fn group(&self) -> Group {
        self.group
    }
    /// Whether the diagnosis involves this leg.
    pub fn involved(&self) -> bool {
        self.involved
    }
    /// The date of the gait analysis.
    pub fn visit_date(&self) -> NaiveDate {
        self.visit_date
    }
    /// Age at the visit, years (written with 1 decimal).
    pub fn age_years(&self) -> f64 {
        self.age_years
    }
    /// Body mass at the visit, kg (written with 1 decimal).
    pub fn body_mass_kg(&self) -> f64 {
        self.body_mass_kg
    }
    /// Whether the visit was a full gait analysis (kinematics and kinetics).
    pub fn full_gait_analysis(&self) -> bool {
        self.full_gait_analysis
    }
    /// Whether the child walks without aids.
    pub fn independent_walker(&self) -> bool {
        self.independent_walker
    }
    /// Whether the medial gastrocnemius is active in terminal swing (EMG).
    pub fn mg_terminal_swing(&self) -> bool {
        self.mg_terminal_swing
    }
    /// The last botulinum toxin injection into this leg, if any.
    pub fn last_botox_date(&self) -> Option<NaiveDate> {
        self.last_botox_date
    }
    /// The last serial casting of this leg, if any.
    pub fn last_casting_date(&self) -> Option<NaiveDate> {
        self.last_casting_date
    }
    /// Whether this leg had orthopaedic surgery before the visit.
    pub fn previous_surgery(&self) -> bool {
        self.previous_surgery
    }
    /// What the study's criteria should do with this leg, by design.
    pub fn expected(&self) -> Expected {
        self.expected
    }
    /// Plantarflexion at initial contact of the trial-averaged curve, deg (+ = plantarflexion).
    pub fn pf_at_initial_contact_deg(&self) -> f64 {
        self.pf_at_initial_contact_deg
    }
}

/// The cohort flow the design intends, for the study's default criteria in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DesignedFlow {
    /// Legs before any criterion.
    pub legs_in: usize,
    /// Patients before any criterion.
    pub patients_in: usize,
    /// Legs removed by each criterion, in the study's order, and legs left after it.
    pub steps: Vec<(Criterion, usize, usize)>,
    /// (patients, legs) left in hemiplegia.
    pub hemiplegia: (usize, usize),
    /// (patients, legs) left in diplegia.
    pub diplegia: (usize, usize),
}

/// What [`SynthCohort::write_to`] wrote.
#[derive(Debug, Clone)]
pub struct WrittenFiles {
    /// The path of `legs.csv`.
    pub legs: PathBuf,
    /// The path of `kinematics.csv`.
    pub kinematics: PathBuf,
    /// The path of `README.txt`.
    pub readme: PathBuf,
    /// Data rows (header excluded) of `legs.csv`.
    pub legs_rows: u64,
    /// Data rows (header excluded) of `kinematics.csv`.
    pub kinematics_rows: u64,
}

/// A generated cohort: the legs table in memory, the kinematics as per-leg model
/// parameters, evaluated while streaming (so a 10 000-leg cohort stays small in memory).
#[derive(Debug, Clone)]
pub struct SynthCohort {
    config: SynthConfig,
    legs: Vec<SynthLeg>,
    models: Vec<model::LegModel>,
    normative: normative::Normative,
    trig: model::Trig,
}

/// Generate the cohort `config` describes. Deterministic: the same configuration gives
/// the same cohort and the same bytes on every platform.
pub fn generate(config: &SynthConfig) -> Result<SynthCohort, SynthError> {
    let normative = normative::Normative::embedded()?;
    let trig = model::Trig::new();
    let (legs, models) = design::build(config, &normative, &trig);
    Ok(SynthCohort {
        config: config.clone(),
        legs,
        models,
        normative,
        trig,
    })
}

/// Column order of `legs.csv`. The last column, `synth_expected`, is not part of the
/// input format: it records what the design intends for the leg (`included`, or the
/// name of the first criterion it should fail); readers keep and ignore it.
pub const LEGS_COLUMNS: [&str; 14] = gaitstats::ingest::legs::columns_with("synth_expected");

/// The synthesised variables: the kinematics table's value columns, in its order.
pub(crate) use gaitstats::Column as Var;

impl SynthCohort {
    /// The configuration the cohort was generated from.
    pub fn config(&self) -> &SynthConfig {
        &self.config
    }

    /// The legs table, sorted by `patient_id`, `visit_date`, `side`.
    pub fn legs(&self) -> &[SynthLeg] {
        &self.legs
    }

    /// Data rows `kinematics.csv` will have.
    pub fn kinematics_rows(&self) -> u64 {
        self.models.iter().map(|m| m.rows() as u64).sum()
    }

    /// The cohort flow the design intends under the study's default criteria.
    pub fn designed_flow(&self) -> DesignedFlow {
        design::flow(&self.legs)
    }

    /// Write `legs.csv` (header + one row per leg); returns the data rows written.
    pub fn write_legs<W: Write>(&self, out: W) -> io::Result<u64> {
        let mut w = BufWriter::with_capacity(1 << 16, out);
        writeln!(w, "{}", LEGS_COLUMNS.join(","))?;
        let mut line = Vec::with_capacity(256);
        for leg in &self.legs {
            line.clear();
            design::push_leg_row(&mut line, leg);
            w.write_all(&line)?;
        }
        w.flush()?;
        Ok(self.legs.len() as u64)
    }

    /// Stream `kinematics.csv` (header + one row per sample), evaluating the model;
    /// returns the data rows written.
    pub fn write_kinematics<W: Write>(&self, out: W) -> io::Result<u64> {
        let mut w = BufWriter::with_capacity(1 << 20, out);
        let mut header = String::from("patient_id,side,visit_date,trial,cycle_pct,foot_off_pct");
        for var in Var::ALL {
            header.push(',');
            header.push_str(var.name());
        }
        writeln!(w, "{header}")?;
        let mut buf = Vec::with_capacity(1 << 16);
        let mut rows = 0u64;
        for (leg, m) in self.legs.iter().zip(&self.models) {
            buf.clear();
            rows += m.push_rows(&mut buf, leg, &self.normative, &self.trig);
            w.write_all(&buf)?;
        }
        w.flush()?;
        Ok(rows)
    }

    /// The `README.txt` that labels a written cohort.
    pub fn readme(&self) -> String {
        design::readme(self)
    }

    /// Create `dir` if needed and write `legs.csv`, `kinematics.csv` and `README.txt`.
    pub fn write_to(&self, dir: &Path) -> Result<WrittenFiles, SynthError> {
        let io_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| SynthError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let legs = dir.join("legs.csv");
        let kinematics = dir.join("kinematics.csv");
        let readme = dir.join("README.txt");
        let mut f = gait_core::output::AtomicFile::create(&legs)?;
        let legs_rows = self.write_legs(&mut f).map_err(io_err(&legs))?;
        f.commit()?;
        let mut f = gait_core::output::AtomicFile::create(&kinematics)?;
        let kinematics_rows = self.write_kinematics(&mut f).map_err(io_err(&kinematics))?;
        f.commit()?;
        gait_core::output::write(&readme, self.readme())?;
        Ok(WrittenFiles {
            legs,
            kinematics,
            readme,
            legs_rows,
            kinematics_rows,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bytes(c: &SynthCohort) -> (Vec<u8>, Vec<u8>) {
        let mut legs = Vec::new();
        let mut kin = Vec::new();
        c.write_legs(&mut legs).unwrap();
        c.write_kinematics(&mut kin).unwrap();
        (legs, kin)
    }

    #[test]
    fn same_config_same_bytes() {
        let cfg = SynthConfig::new(11, 1).unwrap();
        let a = bytes(&generate(&cfg).unwrap());
        let b = bytes(&generate(&cfg).unwrap());
        assert!(a == b);
        let other = bytes(&generate(&SynthConfig::new(12, 1).unwrap()).unwrap());
        assert!(a.1 != other.1);
    }

    #[test]
    fn scale_zero_and_too_large_are_rejected() {
        for bad in [0, MAX_SCALE + 1] {
            let err = SynthConfig::new(1, bad).unwrap_err().to_string();
            assert!(
                err.contains("scale") && err.contains(&bad.to_string()),
                "{err}"
            );
        }
    }

    #[test]
    fn designed_flow_matches_the_design_tables() {
        let c = generate(&SynthConfig::new(5, 1).unwrap()).unwrap();
        let f = c.designed_flow();
        // The design (src/design/, docs/sample-cohort.md): 111 children, 224 legs.
        assert_eq!((f.legs_in, f.patients_in), (224, 111));
        let removed: Vec<usize> = f.steps.iter().map(|s| s.1).collect();
        assert_eq!(removed, [6, 61, 3, 6, 6, 5, 4, 4]);
        assert_eq!(f.hemiplegia, (49, 49));
        assert_eq!(f.diplegia, (47, 80));
        for leg in c.legs() {
            match leg.expected() {
                Expected::Included => assert!(leg.pf_at_initial_contact_deg() >= 7.0),
                Expected::RemovedBy(Criterion::PfAtInitialContact) => {
                    assert!(leg.pf_at_initial_contact_deg() <= 3.0)
                }
                _ => {}
            }
        }
        // Rows: the sum over legs and trials of 101 (1 % grid) or 51 (2 % grid).
        let lines = bytes(&c).1.iter().filter(|b| **b == b'\n').count() as u64;
        assert_eq!(lines, 1 + c.kinematics_rows());
    }

    #[test]
    fn readme_is_labelled_synthetic() {
        let c = generate(&SynthConfig::new(SAMPLE_SEED, 1).unwrap()).unwrap();
        let r = c.readme();
        assert!(r.starts_with("SYNTHETIC — NOT PATIENT DATA"));
        assert!(r.contains("seed:   2008"));
    }
}

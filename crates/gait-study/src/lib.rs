//! `gait-study`: a gait study's design and its report — the only crate that joins the
//! statistics (`gaitstats`) and the model (`triceps-sim`).
//!
//! Main types: [`Study`] (groups, criteria, conditions, windows, correlations and
//! comparisons — unpaired, paired, left–right — from a TOML study file or built in
//! code), [`ClinicalData`] (the legs table, kinematics and cohort of a study),
//! [`StudyReport`] (cohort flow, descriptives, correlations, comparisons, curves,
//! model runs, claims and the model-vs-clinic summary, serde), and [`Table`], the one
//! table model every output renders (text, Markdown, CSV, HTML).
//!
//! The model beside the clinic on the shipped synthetic sample, as `gaitkit summary`
//! builds it:
//!
//! ```
//! use std::path::Path;
//! use gait_study::{summary, ClinicalData, DataNote, Study};
//! use triceps_sim::{Parameters, PostureLibrary};
//!
//! let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let legs = root.join(gait_study::input::SAMPLE_LEGS);
//! let kinematics = vec![root
//!     .join(gait_study::input::SAMPLE_KINEMATICS)
//!     .display()
//!     .to_string()];
//! let study = Study::brunner2008();
//! let clinic = ClinicalData::load(&study, &legs, &kinematics)?;
//! let data = DataNote {
//!     legs: legs.display().to_string(),
//!     kinematics: kinematics.clone(),
//!     synthetic_sample: true,
//!     study: study.name().to_owned(),
//!     study_file: None,
//! };
//! let postures = PostureLibrary::builtin().expect("the built-in postures");
//! let model = summary::ModelInputs {
//!     parameters: Parameters::default(),
//!     postures: &postures,
//!     posture_set: "equinus",
//!     threads: 2,
//! };
//! let report = summary::run(&study, &clinic, data, &model).expect("the summary");
//! // One row per proximal variable, each with a verdict in words.
//! assert_eq!(report.rows.len(), 6);
//! assert!(report.rows[0].verdict.starts_with("model: "));
//! for t in gait_study::tables::summary_tables(&report) {
//!     println!("{}: {} rows", t.title, t.rows.len());
//! }
//! # Ok::<(), gait_study::StudyError>(())
//! ```
//!
//! The library never prints: results are returned as data.

pub mod clinical;
pub mod error;
pub mod input;
pub mod limits;
pub mod options;
pub mod overrides;
pub mod p_value;
pub mod params;
pub mod patient;
pub mod report;
pub mod study;
pub mod summary;
pub mod table_model;
pub mod tables;

pub use clinical::{read_gdi, ClinicalData, ReadChoices};
pub use error::{Result, StudyError};
pub use options::{CurvesOptions, CurvesOptionsError};
pub use overrides::{AnalysisOverrides, Naming};
pub use p_value::{format_p, PStyle};
pub use report::{ModelSection, StudyInfo, StudyReport};
pub use study::{SpearmanP, Study, StudyData};
pub use summary::{DataNote, SummaryReport};
pub use table_model::{Cell, Table};

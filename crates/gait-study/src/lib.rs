//! `gait-study`: a gait study's design and its report — the only crate that joins the
//! statistics (`gaitstats`) and the model (`triceps-sim`).
//!
//! Main types: [`Study`] (groups, criteria, conditions, windows, correlations and
//! comparisons — unpaired, paired, left–right — from a TOML study file or built in
//! code), [`Clinic`] (the legs table, kinematics and cohort of a study),
//! [`StudyReport`] (cohort flow, descriptives, correlations, comparisons, curves,
//! model runs, claims and the model-vs-clinic summary, serde), and [`Table`], the one
//! table model every output renders (text, Markdown, CSV, HTML).
//!
//! ```no_run
//! use std::path::Path;
//! use gait_study::{Clinic, Study, tables};
//!
//! let study = Study::from_toml(Path::new("data/studies/orthosis-paired.toml"))?;
//! let clinic = Clinic::load(
//!     &study,
//!     Path::new("data/sample-paired/legs.csv"),
//!     &["data/sample-paired/kinematics.csv".to_owned()],
//! )?;
//! let analysis = clinic.analyze(&study)?;
//! for t in tables::comparisons_tables(&analysis) {
//!     println!("{}: {} rows", t.title, t.rows.len());
//! }
//! # Ok::<(), gait_study::StudyError>(())
//! ```
//!
//! The library never prints: results are returned as data.

pub mod error;
pub mod overrides;
pub mod params;
pub mod patient;
pub mod report;
pub mod study;
pub mod summary;
pub mod table;
pub mod tables;

pub use error::{Result, StudyError};
pub use overrides::{AnalysisOverrides, Naming};
pub use report::{Clinic, ModelSection, StudyInfo, StudyReport};
pub use study::{SpearmanP, Study, StudyData};
pub use summary::{DataNote, SummaryReport};
pub use table::{Cell, Table};

//! `gaitstats`: a gait lab's legs table and kinematics in, the study's cohort, per-leg
//! parameters and statistics out.
//!
//! Main types: [`LegsTable`] and [`Kinematics`] (ingest), [`Criteria`] and
//! [`Cohort`] (inclusion and exclusion with an audit trail), [`Window`] and
//! [`ParamTable`] (per-leg parameters in the paper's signs).
//!
//! ```no_run
//! use std::path::{Path, PathBuf};
//! use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, ParamTable, Window};
//!
//! let legs = LegsTable::read(Path::new("data/sample/legs.csv"))?;
//! let kin = Kinematics::read(&[PathBuf::from("data/sample/kinematics.csv")])?;
//! let cohort = Cohort::apply(&legs, &kin, &Criteria::default())?;
//! println!("{} legs included", cohort.included().len());
//! let params = ParamTable::compute(&cohort, &kin, &Window::defaults());
//! # Ok::<(), gaitstats::Error>(())
//! ```
//!
//! The library never prints: results and exclusions are returned as data.

pub mod analysis;
pub mod cohort;
pub mod error;
pub mod indices;
pub mod ingest;
pub mod leg;
pub mod normative;
pub mod params;
pub mod stats;
pub mod variable;
pub mod window;

pub use cohort::{Cohort, Criteria, GroupDef, Groups, Preset};
pub use error::{Error, Result};
pub use ingest::kinematics::{Kinematics, LegCurves, ReadOptions, GRID_LEN};
pub use ingest::legs::{LegRecord, LegsTable};
pub use ingest::spatiotemporal::SpatiotemporalTable;
pub use ingest::Source;
pub use leg::{LegKey, Side, CONDITION_COLUMN};
pub use params::ParamTable;
pub use variable::{Column, Parameter, Spatiotemporal};
pub use window::Window;

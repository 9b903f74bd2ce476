//! `gaitstats`: a gait lab's legs table and kinematics in, the study's cohort, per-leg
//! parameters and statistics out.
//!
//! Main types: [`LegsTable`] and [`Kinematics`] (ingest), [`Criteria`] and
//! [`Cohort`] (inclusion and exclusion with an audit trail), [`Window`] and
//! [`ParamTable`] (per-leg parameters in the paper's signs).
//!
//! # Load a cohort and apply the study's criteria
//!
//! The shipped sample (`data/sample`), read from its files, or from bytes already in
//! memory through [`Source`] (errors then name the source as given):
//!
//! ```
//! use std::path::Path;
//! use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, ParamTable, Source, Window};
//!
//! let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/sample");
//! let legs = LegsTable::read(&sample.join("legs.csv"))?;
//! let kin = Kinematics::read(&[sample.join("kinematics.csv")])?;
//! // The paper's eight criteria (Brunner et al. 2008), in order, with an audit trail.
//! let cohort = Cohort::apply(&legs, &kin, &Criteria::default())?;
//! assert!(!cohort.included().is_empty());
//! assert!(cohort.included().len() < legs.legs().len());
//! let params = ParamTable::compute(&cohort, &kin, &Window::defaults());
//! assert_eq!(params.legs().len(), cohort.included().len());
//!
//! // A table in memory: the same reader, the name in place of a path in errors.
//! let bad = b"patient_id,side,diagnosis,visit_date\nP1,X,hemiplegia,2020-01-15\n";
//! let err = LegsTable::read_source(Source::bytes("upload.csv", bad)).unwrap_err();
//! assert!(err.to_string().starts_with("upload.csv, row 2"));
//! # Ok::<(), gaitstats::Error>(())
//! ```
//!
//! # A Spearman correlation
//!
//! ```
//! use gaitstats::stats::{spearman, PValue, SpearmanRecord};
//!
//! let plantarflexion = [8.0, 12.5, 6.0, 15.0, 10.0, 9.5];
//! let retraction = [2.0, 6.0, 1.0, 7.5, 4.0, 5.0];
//! let r = spearman(&plantarflexion, &retraction, PValue::TApprox).unwrap();
//! assert!(r.rho() > 0.9 && r.p() < 0.05);
//! // The record a report writes: numbers or null, the reason, the small-n note.
//! let rec = SpearmanRecord::compute(&plantarflexion, &retraction, PValue::TApprox);
//! assert_eq!(rec.n, 6);
//! ```
//!
//! # An SPM{t} test of two groups of curves
//!
//! ```
//! use gaitstats::stats::spm::{SpmT, Tails};
//! use gaitstats::stats::{Alpha, Curves, Variance};
//!
//! // Eight curves per group over 21 samples: group a lies 3 units above group b
//! // in the middle of the cycle.
//! let curve = |shift: f64, k: usize| -> Vec<f64> {
//!     (0..21)
//!         .map(|i| {
//!             let x = i as f64 / 20.0;
//!             let bump = if (0.3..=0.7).contains(&x) { shift } else { 0.0 };
//!             (x * 6.0).sin() + bump + 0.3 * ((k * 7 + i * 3) % 5) as f64
//!         })
//!         .collect()
//! };
//! let a = Curves::new((0..8).map(|k| curve(3.0, k)).collect::<Vec<_>>(), 21).unwrap();
//! let b = Curves::new((0..8).map(|k| curve(0.0, k + 1)).collect::<Vec<_>>(), 21).unwrap();
//! let spm = SpmT::two_sample(&a, &b, Variance::Pooled).unwrap();
//! let inference = spm.rft(Alpha::default(), Tails::Two).unwrap();
//! assert!(!inference.clusters().is_empty()); // the difference is found
//! assert!(spm.t()[10] > inference.threshold());
//! ```
//!
//! The library never prints: results and exclusions are returned as data.

pub mod analysis;
pub mod cohort;
pub mod error;
pub mod gdi;
pub mod indices;
pub mod ingest;
pub mod leg;
pub mod measure;
pub mod normative;
pub mod params;
pub mod stats;
pub mod variable;
pub mod window;

pub use cohort::{Cohort, Criteria, GroupDef, Groups, Preset};
pub use error::{Error, Result};
pub use ingest::kinematics::{Kinematics, LegCurves, ReadOptions, TrialCurves, GRID_LEN};
pub use ingest::legs::{LegRecord, LegsTable};
pub use ingest::spatiotemporal::SpatiotemporalTable;
pub use ingest::Source;
pub use leg::{LegKey, Side, CONDITION_COLUMN};
pub use params::ParamTable;
pub use variable::{Column, Parameter, Spatiotemporal};
pub use window::Window;

//! `gait-pages`: the study's figures and its HTML pages.
//!
//! - [`figures`]: one [`Figure`](figures::Figure) per figure of the study (gait-cycle
//!   curves, correlation scatter plots, the cohort flow, the model's stick figures,
//!   the sensitivity indices, the patient page's panels and Movement Analysis
//!   Profile), drawn with `plotters` to SVG ([`figures::to_svg`]) or PNG
//!   ([`figures::to_png`]) with the embedded DejaVu Sans;
//! - [`report`]: the study report as one self-contained HTML page
//!   ([`ReportPage`](report::ReportPage));
//! - [`sensitivity`]: the sensitivity report's claims table and share format, shared
//!   by the report page and the CLI;
//! - [`patient`]: the single-patient page of a
//!   [`gait_study::patient::PatientPage`]'s content;
//! - [`html`]: the one HTML escaping of text from data ([`html::escape`]) and the
//!   tables and figures as the pages write them.
//!
//! ```
//! use gait_pages::figures::{indices::IndicesFigure, to_svg, Figure};
//! use triceps_sim::sensitivity::IndexKind;
//!
//! let figure = IndicesFigure {
//!     title: "Which choices drive the model's outputs".to_owned(),
//!     kind: IndexKind::Prcc,
//!     outputs: vec!["knee soleus".to_owned()],
//!     parameters: vec!["contact_stiffness_n_per_m".to_owned()],
//!     values: vec![vec![Some(0.62)]],
//! };
//! let svg = to_svg(&figure)?;
//! assert!(svg.starts_with("<svg"));
//! assert!(svg.contains("0.62"));
//! assert_eq!(figure.name(), "indices");
//! assert_eq!(gait_pages::html::escape("<b>S0001</b>"), "&lt;b&gt;S0001&lt;/b&gt;");
//! # Ok::<(), gait_pages::PagesError>(())
//! ```
//!
//! The library never prints and never writes files: figures come back as SVG text or
//! PNG bytes, pages as HTML text, errors as [`PagesError`].

pub mod error;
pub mod figures;
pub mod html;
pub mod patient;
pub mod report;
pub mod sensitivity;

pub use error::PagesError;

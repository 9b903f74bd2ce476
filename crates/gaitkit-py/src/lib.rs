//! `pygaitkit._native`: the gaitkit libraries for the Python package `pygaitkit`.
//!
//! Thin on purpose: every function resolves its inputs the way the CLI does, calls
//! `gait-study`, `gaitstats`, `triceps-sim` or `gait-c3d`, and hands back the report
//! as the CLI's JSON (the same serde types) together with the report's tables (the
//! `gait_study::Table` model every output renders), as one JSON text. The Python half
//! (`python/pygaitkit`) turns those into dicts and polars DataFrames, and DataFrames
//! given as input into CSV files the libraries read.
//!
//! Long work runs with the GIL released; the model runs one at a time between checks
//! for Ctrl-C (`KeyboardInterrupt`).

mod arrow;
mod c3d;
mod c3d_tables;
mod cohort;
mod cohort_results;
mod errors;
mod files;
mod model;
mod pages;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<cohort::PyStudy>()?;
    m.add_class::<cohort::Cohort>()?;
    m.add_class::<cohort_results::Report>()?;
    m.add_class::<arrow::ArrowTable>()?;
    // Model, C3D and pages (src/model.rs, c3d.rs, pages.rs).
    model::register(m)?;
    c3d::register(m)?;
    pages::register(m)?;
    files::register(m)?;
    Ok(())
}

//! End-to-end tests of the `gaitkit` binary, one module per subcommand. They run the
//! binary Cargo builds for this crate (`cargo test --release -p gaitkit`).

mod analyze;
/// C3D files built in memory (shared with gait-c3d's tests).
#[path = "../../../gait-c3d/tests/support/build.rs"]
mod c3d_build;
mod c3d_info;
mod cohort;
mod common;
mod curves;
mod fuzz_corpus;
mod hostile;
mod hostile_errors;
mod hotelling_designs;
mod import_c3d;
mod import_c3d_built;
mod ingest;
mod leg_params;
mod patient;
mod patient_c3d;
mod plot;
mod readme;
mod report;
mod sensitivity;
mod simulate;
mod spm_ancova;
mod spm_anova;
mod spm_anova2;
mod study;
mod summary;
mod synth;
mod width;
mod xlsx;

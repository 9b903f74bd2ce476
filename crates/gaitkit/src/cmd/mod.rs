//! One module per subcommand: its clap arguments, their validation, and `run`.

pub mod analyze;
pub mod args;
pub mod c3d_export;
pub mod c3d_info;
pub mod cohort;
pub mod convert;
pub mod curves;
pub mod import_c3d;
pub mod import_opensim;
pub mod import_v3d;
pub mod input;
pub mod legs;
pub mod options;
pub mod params;
pub mod patient;
pub mod pdf;
pub mod plot;
pub mod report;
pub mod sensitivity;
pub mod simulate;
pub mod summary;
pub mod synth;

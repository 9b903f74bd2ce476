//! Visual3D ASCII exports: one variable per file, five header rows, one column per
//! trial, 101 rows per cycle; with the lab's normal curves (`Norm …` files), the
//! temporal-distance summary and Visual3D's Movement Analysis Profile beside them.
//!
//! [`import`] reads the files (or folders) of an export into a [`V3dImport`]: one
//! cycle per source file and side (static trials left out with a note), each signal
//! mapped to a kinematics column by [`Mapping`] (built-in names or a lab's mapping
//! file), the normal curves as a normative table, the temporal-distance table as the
//! spatiotemporal parameters of each side. The tables are written by the one writer
//! of each format (gait-c3d's kinematics and spatiotemporal writers, gaitstats'
//! normative writer). docs/formats.md describes the mapping and what was chosen.

mod error;
pub mod file;
mod import;
pub mod mapping;

pub use error::V3dError;
pub use file::{ExportColumn, ExportFile, FileKind};
pub use import::{
    export_files, import, import_files, import_to, is_static, FileRead, Note, V3dCycle, V3dImport,
    V3dOptions, V3dOutputs, NORM_SPEED,
};
pub use mapping::{Lookup, Mapping, Target};

//! gait-c3d: from a gait lab's C3D files (Vicon Nexus, Plug-in Gait) to gaitkit's
//! kinematics table, and from their EMG to the legs table's `mg_terminal_swing`.
//!
//! ```
//! use gait_c3d::reader;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/c3d/PiG_Motion3_FF.c3d");
//! let file = reader::read_path(path)?;
//! println!(
//!     "{} frames at {} Hz; first point label {}",
//!     file.points.frames, file.points.rate, file.points.labels[0]
//! );
//! assert!(file.points.frames > 0);
//!
//! // The same file from any byte source: the name given stands for the path in errors.
//! let bytes = std::fs::read(path).map_err(|source| gait_c3d::C3dError::Io {
//!     path: path.into(),
//!     source,
//! })?;
//! let again = reader::read_from("upload/PiG_Motion3_FF.c3d", bytes.as_slice())?;
//! assert_eq!(again.points.frames, file.points.frames);
//! # Ok::<(), gait_c3d::C3dError>(())
//! ```
//!
//! - [`reader`] reads a whole C3D file — header, every parameter, every point and analog
//!   sample — in the Intel, DEC and MIPS formats, from a path, bytes or any
//!   [`std::io::Read`], tolerating what real writers do (with [`Warning`]s) and refusing
//!   what it cannot read with the byte offset.
//! - [`Capture`] opens a file for gait analysis: capture frame numbers and gait events.
//! - [`import_file`] finds each side's gait cycles from the `EVENT` group
//!   ([`cycles`]), the Plug-in Gait outputs by label ([`labels`]), normalises every
//!   cycle to 0..100 % ([`kinematics`]) and, for named EMG channels, computes the linear
//!   envelope and the terminal-swing activity flag ([`emg`], [`filter`]).
//! - [`batch`] imports many files (folders, a lab export's manifest) with the rules the
//!   CLI and Python share, and writes the kinematics table, the EMG fragment and the
//!   spatiotemporal table.
//! - [`merge`] sets the legs table's `mg_terminal_swing` from an EMG fragment, with an
//!   account of every leg.
//! - [`write_table`] writes the long kinematics table, [`write_emg_fragment`] the
//!   legs-table fragment.
//!
//! ```
//! use gait_c3d::{import_file, write_table, ImportOptions};
//! use std::path::Path;
//! let opts = ImportOptions { visit_date: Some("2024-05-01".into()), ..Default::default() };
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/c3d/PiG_Motion3_FF.c3d");
//! let file = import_file(Path::new(path), &opts)?;
//! for side in &file.sides {
//!     println!("{:?}: {} cycles, {} skipped", side.side, side.cycles.len(), side.skipped.len());
//! }
//! let mut table = Vec::new();
//! write_table(&mut table, &file.trials(), Path::new("<memory>"))?;
//! # Ok::<(), gait_c3d::C3dError>(())
//! ```

pub mod batch;
pub mod capture;
pub mod cycles;
pub mod emg;
mod error;
pub mod filter;
pub mod forceplate;
pub mod import;
pub mod info;
pub mod kinematics;
pub mod labels;
pub mod merge;
pub mod reader;
pub mod spatiotemporal;
pub mod subject;

pub use capture::{Capture, EventKind, GaitEvent, Side};
pub use cycles::{Cycle, SkipReason, Skipped};
pub use emg::{Activity, EnvelopeSettings, TerminalSwing};
pub use error::C3dError;
pub use import::{
    import_capture, import_file, legs_emg, write_emg_fragment, FileImport, ImportOptions, LegEmg,
    SideEmg,
};
pub use kinematics::{write_table, NormalisedCycle, SideCycles, HEADER, OPTIONAL_COLUMNS};
pub use reader::{C3dFile, Processor, Warning};

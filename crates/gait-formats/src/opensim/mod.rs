//! OpenSim files: `.trc` markers and the ground-reaction `.mot` written from a C3D
//! file ([`write_trc`], [`write_grf`]); `.mot` / `.sto` motions and storages read
//! ([`Storage`]); an inverse-kinematics result imported as gaitkit's kinematics table
//! ([`import`]: the coordinates in Plug-in Gait's signs, cut into cycles by an events
//! file or by the foot contacts of a ground-reaction file). docs/formats.md describes
//! the files, units, axes, signs and events.

mod error;
mod export;
mod import;
mod storage;

pub use error::OpenSimError;
pub use export::{
    marker_points, plate_columns, write_grf, write_trc, GrfSummary, TrcSummary, MODEL_OUTPUT_GROUPS,
};
pub use import::{
    contacts, import, import_to, read_events, Contact, Cycles, Event, Model, OpenSimCycle,
    OpenSimImport, OpenSimOptions, SkippedCycle, COORDINATES, WRITTEN_ANGLES,
};
pub use storage::Storage;

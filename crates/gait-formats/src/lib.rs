//! `gait-formats`: the files a gait lab and a modeller exchange besides C3D —
//! Visual3D's ASCII exports ([`v3d`]) and OpenSim's marker, motion and storage files
//! ([`opensim`]). Readers return typed errors naming file, row and column; nothing
//! here prints.

pub mod opensim;
pub mod v3d;

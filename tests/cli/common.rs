//! Helpers shared by the CLI tests.

#![allow(dead_code)]

use std::path::PathBuf;

/// The workspace root (two levels above the gaitkit crate).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A `gaitkit` command run from the workspace root.
pub fn gaitkit() -> assert_cmd::Command {
    let mut cmd = assert_cmd::Command::cargo_bin("gaitkit").expect("gaitkit binary");
    cmd.current_dir(root());
    cmd
}

/// The shared real data (`../shared/data`), when present on this machine.
pub fn shared_data() -> PathBuf {
    root().join("../shared/data")
}

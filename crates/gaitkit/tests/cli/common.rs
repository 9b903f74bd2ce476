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

/// The C3D corpus: 50 public sample files from many vendors (tests/data/c3d-corpus).
pub fn c3d_corpus() -> PathBuf {
    root().join("tests/data/c3d-corpus")
}

/// Runs `cmd`, asserts it succeeded (showing its stderr otherwise), and returns its
/// standard output.
pub fn stdout_of(cmd: &mut assert_cmd::Command) -> Vec<u8> {
    let out = cmd.output().expect("run gaitkit");
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// Runs `gaitkit ARGS`, asserts it succeeded (showing its stderr otherwise), and
/// parses its standard output as JSON.
pub fn json_of(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&stdout_of(gaitkit().args(args))).expect("gaitkit prints JSON")
}

/// Runs `cmd`, asserts it failed (showing its stdout otherwise), and returns its
/// standard error, where the CLI names what was wrong.
pub fn failure(cmd: &mut assert_cmd::Command) -> String {
    let out = cmd.output().expect("run gaitkit");
    assert!(
        !out.status.success(),
        "expected an error; stdout:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

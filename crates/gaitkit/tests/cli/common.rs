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

/// The relative difference of `got` from a reference value `want` (the absolute one
/// where `want` is 0), asserted to be within `tol`, and returned so that a test can
/// print the largest.
pub fn rel(what: &str, got: f64, want: f64, tol: f64) -> f64 {
    let r = if want == 0.0 {
        got.abs()
    } else {
        ((got - want) / want).abs()
    };
    assert!(
        r <= tol,
        "{what}: {got} vs reference {want} (relative {r:e})"
    );
    r
}

/// A JSON number.
pub fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number, got {v}"))
}

/// A JSON array of numbers.
pub fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("an array, got {v}"))
        .iter()
        .map(num)
        .collect()
}

/// An F or χ² field of the curves JSON (`z`, `df`, `fwhm`, `threshold`, `clusters`
/// with `start_pct`, `end_pct`, `p`) against a reference's RFT inference (`z`, `df`,
/// `fwhm`, `zstar`, `clusters` with `start`, `end`, `p`), at the reference tests'
/// tolerances: the field 1e-9 relative; FWHM 1e-8; the threshold and cluster p 1e-6
/// relative (a p below 1e-10: 1e-12 absolute); cluster ends 1e-6 % of the cycle.
/// Returns the largest relative difference.
pub fn field_matches(what: &str, rec: &serde_json::Value, e: &serde_json::Value) -> f64 {
    let mut worst = 0.0_f64;
    let (z, ze) = (floats(&rec["z"]), floats(&e["z"]));
    assert_eq!(z.len(), ze.len(), "{what}: samples");
    for (i, (g, w)) in z.iter().zip(ze).enumerate() {
        worst = worst.max(rel(&format!("{what} z[{i}]"), *g, w, 1e-9));
    }
    assert_eq!(floats(&rec["df"]), floats(&e["df"]), "{what}: df");
    worst = worst.max(rel(
        &format!("{what} fwhm"),
        num(&rec["fwhm"]),
        num(&e["fwhm"]),
        1e-8,
    ));
    worst = worst.max(rel(
        &format!("{what} threshold"),
        num(&rec["threshold"]),
        num(&e["zstar"]),
        1e-6,
    ));
    let (got, want) = (
        rec["clusters"].as_array().unwrap(),
        e["clusters"].as_array().unwrap(),
    );
    assert_eq!(got.len(), want.len(), "{what}: clusters");
    for (c, w) in got.iter().zip(want) {
        for (k, kw) in [("start_pct", "start"), ("end_pct", "end")] {
            let (g, x) = (num(&c[k]), num(&w[kw]));
            assert!((g - x).abs() <= 1e-6, "{what} {k}: {g} vs {x}");
        }
        let (p, pw) = (num(&c["p"]), num(&w["p"]));
        if pw < 1e-10 {
            assert!((p - pw).abs() <= 1e-12, "{what} p: {p} vs {pw}");
        } else {
            worst = worst.max(rel(&format!("{what} p"), p, pw, 1e-6));
        }
    }
    worst
}

/// `gaitkit curves --study STUDY [EXTRA…] --format json`, parsed.
pub fn curves_json(study: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["curves", "--study", study];
    args.extend_from_slice(extra);
    args.extend(["--format", "json"]);
    json_of(&args)
}

//! Replays the saved fuzz corpus and the regression inputs of the `c3d` fuzz target
//! (fuzz/corpus/c3d, fuzz/regressions/c3d; fuzz/README.md) through the very same code
//! the target runs (fuzz/src/run/c3d.rs, included below), so that stable CI guards what
//! the nightly fuzzer found: every input gives a value or an error, never a panic.
//! gait-c3d is built with overflow checks in release (root Cargo.toml), so a wrap on a
//! header field would panic here too.

use std::path::{Path, PathBuf};

#[path = "../../../fuzz/src/run/c3d.rs"]
mod run;

/// The files of `fuzz/<dir>` (none when the directory does not exist: git keeps no
/// empty regressions directory).
fn inputs(dir: &str) -> Vec<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz")
        .join(dir);
    let mut v: Vec<PathBuf> = match std::fs::read_dir(&d) {
        Ok(r) => r
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file() && p.extension().is_none_or(|e| e != "md"))
            .collect(),
        Err(_) => Vec::new(),
    };
    v.sort();
    v
}

#[test]
fn saved_c3d_corpus_and_regressions_replay_without_panic() {
    let corpus = inputs("corpus/c3d");
    let regressions = inputs("regressions/c3d");
    // The corpus is committed (cargo fuzz cmin); an empty directory means it was lost.
    assert!(corpus.len() >= 20, "{} corpus inputs", corpus.len());
    let mut imported = 0;
    for p in corpus.iter().chain(&regressions) {
        let bytes = std::fs::read(p).unwrap();
        if run::c3d(&bytes) {
            imported += 1;
        }
    }
    // The seeds include whole, importable Plug-in Gait captures.
    assert!(imported >= 1, "no corpus input imported");
}

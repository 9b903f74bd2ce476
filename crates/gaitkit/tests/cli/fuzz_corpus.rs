//! Replays the saved fuzz corpora and regression inputs of the CSV and TOML fuzz
//! targets (fuzz/corpus/<target>, fuzz/regressions/<target>; fuzz/README.md) through the
//! very same code the targets run (fuzz/src/run/*.rs, included below): every input gives
//! a value or an error, never a panic. The C3D corpus is replayed by
//! crates/gait-c3d/tests/fuzz_corpus.rs.

use std::path::PathBuf;

#[path = "../../../../fuzz/src/run/csv.rs"]
mod csv_run;
#[path = "../../../../fuzz/src/run/toml.rs"]
mod toml_run;

use crate::common::root;

fn inputs(target: &str) -> (Vec<PathBuf>, Vec<PathBuf>) {
    let list = |dir: PathBuf| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = match std::fs::read_dir(&dir) {
            Ok(r) => r
                .map(|e| e.unwrap().path())
                .filter(|p| p.is_file() && p.extension().is_none_or(|e| e != "md"))
                .collect(),
            Err(_) => Vec::new(),
        };
        v.sort();
        v
    };
    (
        list(root().join("fuzz/corpus").join(target)),
        list(root().join("fuzz/regressions").join(target)),
    )
}

/// Replays one target; `min_ok` inputs at least must be accepted (the seeds are valid
/// files), so the test fails if the corpus is lost or the entry point stops reading.
fn replay(target: &str, run: fn(&std::path::Path) -> bool, min_ok: usize) {
    let (corpus, regressions) = inputs(target);
    assert!(
        corpus.len() >= 5,
        "{target}: {} corpus inputs",
        corpus.len()
    );
    let ok = corpus.iter().chain(&regressions).filter(|p| run(p)).count();
    assert!(ok >= min_ok, "{target}: only {ok} inputs accepted");
}

#[test]
fn legs_csv_corpus() {
    replay("legs_csv", csv_run::legs_csv, 1);
}

#[test]
fn kinematics_csv_corpus() {
    replay("kinematics_csv", csv_run::kinematics_csv, 1);
}

#[test]
fn study_toml_corpus() {
    replay("study_toml", toml_run::study_toml, 1);
}

#[test]
fn criteria_toml_corpus() {
    replay("criteria_toml", toml_run::criteria_toml, 1);
}

#[test]
fn postures_toml_corpus() {
    replay("postures_toml", toml_run::postures_toml, 1);
}

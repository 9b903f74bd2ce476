//! What the TOML fuzz targets do with one input file; also replayed by the stable test
//! crates/gaitkit/tests/cli/fuzz_corpus.rs (included with `#[path]`).

use std::path::Path;

/// A study file (`gait_study::Study::from_toml`); returns whether it was accepted.
pub fn study_toml(path: &Path) -> bool {
    match gait_study::Study::from_toml(path) {
        Ok(s) => {
            let _ = s.group_names();
            let _ = s.cohort_groups();
            true
        }
        Err(_) => false,
    }
}

/// A criteria file (`gaitstats::Criteria::from_toml`); returns whether it was accepted.
pub fn criteria_toml(path: &Path) -> bool {
    match gaitstats::Criteria::from_toml(path) {
        Ok(c) => {
            let _ = c.active();
            true
        }
        Err(_) => false,
    }
}

/// A postures file (`triceps_sim::PostureLibrary::from_file`), each set looked up;
/// returns whether it was accepted.
pub fn postures_toml(path: &Path) -> bool {
    match triceps_sim::PostureLibrary::from_file(path) {
        Ok(lib) => {
            for set in &lib.sets {
                let _ = lib.set(&set.name);
            }
            true
        }
        Err(_) => false,
    }
}

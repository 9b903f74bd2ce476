//! What the `legs_csv` and `kinematics_csv` fuzz targets do with one input file; also
//! replayed by the stable test crates/gaitkit/tests/cli/fuzz_corpus.rs (included with `#[path]`).

use std::path::Path;

/// The legs table read and validated; returns whether it was accepted.
pub fn legs_csv(path: &Path) -> bool {
    gaitstats::LegsTable::read(path).is_ok()
}

/// The kinematics table read and averaged per leg; returns whether it was accepted.
pub fn kinematics_csv(path: &Path) -> bool {
    match gaitstats::Kinematics::read(&[path.to_path_buf()]) {
        Ok(k) => {
            for leg in k.legs() {
                let _ = leg.foot_off_pct();
            }
            true
        }
        Err(_) => false,
    }
}

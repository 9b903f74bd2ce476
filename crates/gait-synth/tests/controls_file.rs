//! `tests/data/gdi/controls.csv` — SYNTHETIC typically developing controls, NOT PATIENT
//! DATA — is what `gait_synth::write_controls(CONTROLS_SEED, 10, ..)` writes: the test
//! checks the committed file byte for byte (regenerate it by writing the bytes below
//! to the file when the generator changes on purpose).

use std::path::PathBuf;

/// The seed of the committed controls table.
const CONTROLS_SEED: u64 = 2008;

#[test]
fn the_committed_controls_table_is_the_generators_output() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gdi/controls.csv");
    let mut bytes = Vec::new();
    let rows = gait_synth::write_controls(CONTROLS_SEED, 10, &mut bytes).unwrap();
    assert_eq!(rows, 10 * 2 * gait_synth::CONTROL_TRIALS as u64 * 101);
    let committed = std::fs::read(&path).unwrap();
    assert!(
        committed == bytes,
        "{} is not the generator's output",
        path.display()
    );
}

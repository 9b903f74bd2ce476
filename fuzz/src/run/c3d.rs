//! What the `c3d` fuzz target does with one input; also replayed by the stable test
//! crates/gait-c3d/tests/fuzz_corpus.rs (included there with `#[path]`), so that the
//! saved corpus goes through the very same entry points on every `cargo test`.
//!
//! A whole C3D file through gait-c3d's public reader (header, parameters, events, point
//! and analog data), then what `c3d-info`, `c3d-export` and `import-c3d` do with it: the
//! events, the info JSON, the point and analog tables, the gait cycles of both sides,
//! their spatiotemporal parameters, an EMG envelope of the first analog channel and the
//! tables written.

use std::path::Path;

use gait_c3d::{import_capture, Capture, ImportOptions, Side};

/// Runs one input; returns whether it imported (for the replay's counts).
pub fn c3d(data: &[u8]) -> bool {
    let path = Path::new("fuzz.c3d");
    let Ok(file) = gait_c3d::reader::read(path, data) else {
        return false;
    };
    let _ = gait_c3d::info::file_events(&file);
    let info = gait_c3d::info::file_info(path, &file);
    let _ = serde_json::to_writer(std::io::sink(), &info);
    let _ = gait_c3d::info::write_points_csv(&file, std::io::sink(), path);
    let _ = gait_c3d::info::write_analogs_csv(&file, std::io::sink(), path);
    let Ok(capture) = Capture::from_file(path, file) else {
        return false;
    };
    let mut options = ImportOptions {
        visit_date: Some("2024-05-01".into()),
        ..Default::default()
    };
    if let Some(first) = capture.analog_labels().first() {
        options.emg_channels = vec![(Side::Left, first.clone())];
    }
    match import_capture(&capture, &options) {
        Ok(import) => {
            let _ = gait_c3d::write_table(std::io::sink(), &import.trials(), path);
            let legs = gait_c3d::legs_emg(std::slice::from_ref(&import));
            let _ = gait_c3d::write_emg_fragment(std::io::sink(), &legs, path);
            let _ = gait_c3d::spatiotemporal::write_spatiotemporal(
                std::io::sink(),
                std::slice::from_ref(&import),
                path,
            );
            true
        }
        Err(_) => false,
    }
}

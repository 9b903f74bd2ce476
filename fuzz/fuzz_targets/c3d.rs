//! A whole C3D file through gait-c3d's public reader (header, parameters, events, point
//! and analog data), then what `c3d-info` and `import-c3d` do with it: the events, the
//! info JSON, the gait cycles of both sides, their spatiotemporal parameters and an EMG
//! envelope of the first analog channel.
#![no_main]
use std::path::Path;

use gait_c3d::{import_capture, Capture, ImportOptions, Side};
use libfuzzer_sys::fuzz_target;

gaitkit_fuzz::bounded_allocator!();

fuzz_target!(|data: &[u8]| {
    gaitkit_fuzz::limit_allocations(data.len(), 8, 16 << 20);
    let path = Path::new("fuzz.c3d");
    let Ok(file) = gait_c3d::reader::read(path, data) else {
        return;
    };
    let _ = gait_c3d::info::file_events(&file);
    let info = gait_c3d::info::file_info(path, &file);
    let _ = serde_json::to_writer(std::io::sink(), &info);
    let _ = gait_c3d::info::write_points_csv(&file, std::io::sink(), path);
    let _ = gait_c3d::info::write_analogs_csv(&file, std::io::sink(), path);
    drop(info);
    let Ok(capture) = Capture::from_file(path, file) else {
        return;
    };
    let mut options = ImportOptions {
        visit_date: Some("2024-05-01".into()),
        ..Default::default()
    };
    if let Some(first) = capture.analog_labels().first() {
        options.emg_channels = vec![(Side::Left, first.clone())];
    }
    if let Ok(import) = import_capture(&capture, &options) {
        let _ = gait_c3d::write_table(std::io::sink(), &import.trials(), path);
        let legs = gait_c3d::legs_emg(std::slice::from_ref(&import));
        let _ = gait_c3d::write_emg_fragment(std::io::sink(), &legs, path);
    }
});

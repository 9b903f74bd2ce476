//! Time to import the shipped test files (tests/data/c3d), with the EMG envelope.

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, Criterion};
use gait_c3d::{import_file, ImportOptions, Side};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/c3d")
        .join(name)
}

fn bench(c: &mut Criterion) {
    let plain = ImportOptions {
        visit_date: Some("2020-01-01".into()),
        ..Default::default()
    };
    let files = [
        "PiG_Motion-FlatFoot-Full.c3d",
        "PiG_Motion3_FF.c3d",
        "PlugInC3D.c3d",
    ];
    c.bench_function("import three walking trials", |b| {
        b.iter(|| {
            for f in files {
                import_file(&data(f), &plain).unwrap();
            }
        })
    });
    let emg = ImportOptions {
        emg_channels: vec![(Side::Right, "R_GL".into()), (Side::Left, "L_GL".into())],
        ..plain.clone()
    };
    c.bench_function("import FlatFoot with two EMG envelopes", |b| {
        b.iter(|| import_file(&data(files[0]), &emg).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

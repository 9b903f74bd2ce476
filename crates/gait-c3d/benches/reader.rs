//! Time to read the whole C3D corpus (tests/data/c3d-corpus) (50 files, 18 MB): every header, parameter and
//! sample decoded, from bytes already in memory (file reading excluded), and the
//! c3d-info summary of each.

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, Criterion};
use gait_c3d::{info, reader};
use std::path::PathBuf;

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/c3d-corpus");
    let mut files: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")))
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    files.sort();
    c.bench_function("read the 50 corpus files", |b| {
        b.iter(|| {
            for (p, bytes) in &files {
                let f = reader::read(p, bytes).unwrap();
                std::hint::black_box(info::file_info(p, &f).frames);
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

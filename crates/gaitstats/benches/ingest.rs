//! Ingest of a generated cohort of 10,080 legs × 5 trials × 101 samples (5.05 M rows,
//! about 584 MB): the kinematics reader on one thread and on every core, beside the
//! floor of any CSV path (reading the bytes and finding the line ends), and the whole
//! ingest with per-leg parameters. Python polars' `read_csv` of the same file is the
//! peer the issue measures against (docs/analysis.md, "Performance"), outside criterion.
//!
//! `cargo bench -p gaitstats --bench ingest`

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gait_synth::{generate, SynthConfig};
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, ParamTable, ReadOptions, Window};

/// 45 copies of the study's design: 10,080 legs, 5 trials × 101 samples each.
const SCALE: u32 = 45;

fn cohort_dir() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().expect("temp dir");
    let cohort = generate(&SynthConfig::new(11, SCALE).expect("config")).expect("synth");
    cohort.write_to(dir.path()).expect("write cohort");
    let legs = dir.path().join("legs.csv");
    let kin = dir.path().join("kinematics.csv");
    (dir, legs, kin)
}

/// The bytes read and their line ends counted: no CSV reader can be faster.
fn floor(path: &Path) -> usize {
    let bytes = std::fs::read(path).expect("read");
    bytes.iter().filter(|&&b| b == b'\n').count()
}

fn ingest_and_params(legs: &Path, kin: &Path) -> usize {
    let legs = LegsTable::read(legs).expect("legs");
    let kin = Kinematics::read_with(
        &[kin.to_path_buf()],
        &ReadOptions::default().without_trial_sd(),
    )
    .expect("kinematics");
    let cohort = Cohort::apply(&legs, &kin, &Criteria::default()).expect("cohort");
    ParamTable::compute(&cohort, &kin, &Window::defaults())
        .legs()
        .len()
}

fn bench(c: &mut Criterion) {
    let (_dir, legs, kin) = cohort_dir();
    let rows = floor(&kin) as u64;
    let mut g = c.benchmark_group("ingest_10k_legs");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(30))
        .throughput(Throughput::Elements(rows));
    g.bench_function("read_bytes_and_lines_floor", |b| b.iter(|| floor(&kin)));
    let files = [kin.clone()];
    for (name, options) in [
        (
            "kinematics_1_thread",
            ReadOptions::default().without_trial_sd().threads(1),
        ),
        (
            "kinematics_all_cores",
            ReadOptions::default().without_trial_sd(),
        ),
        ("kinematics_all_cores_with_sd", ReadOptions::default()),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                Kinematics::read_with(&files, &options)
                    .expect("kinematics")
                    .len()
            })
        });
    }
    g.bench_function("ingest_cohort_params", |b| {
        b.iter(|| ingest_and_params(&legs, &kin))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Ingest and per-leg parameters for a generated cohort of about 10,000 legs × 5
//! trials × 101 samples (5 M rows), beside polars' own CSV read of the same file in the
//! same run (the target: the whole ingest within 3× of the bare read).
//!
//! `cargo bench -p gaitstats --bench ingest`

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gait_synth::{generate, SynthConfig};
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, ParamTable, Window};
use polars::prelude::*;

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

fn bare_polars_read(path: &Path) -> DataFrame {
    CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(path.to_path_buf()))
        .and_then(|r| r.finish())
        .expect("polars read")
}

fn ingest_and_params(legs: &Path, kin: &Path) -> usize {
    let legs = LegsTable::read(legs).expect("legs");
    let kin = Kinematics::read(&[kin.to_path_buf()]).expect("kinematics");
    let cohort = Cohort::apply(&legs, &kin, &Criteria::default()).expect("cohort");
    ParamTable::compute(&cohort, &kin, &Window::defaults())
        .legs()
        .len()
}

fn bench(c: &mut Criterion) {
    let (_dir, legs, kin) = cohort_dir();
    let rows = bare_polars_read(&kin).height() as u64;
    let mut g = c.benchmark_group("ingest_10k_legs");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(40))
        .throughput(Throughput::Elements(rows));
    g.bench_function("polars_csv_read", |b| {
        b.iter(|| bare_polars_read(&kin).height())
    });
    g.bench_function("ingest_cohort_params", |b| {
        b.iter(|| ingest_and_params(&legs, &kin))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

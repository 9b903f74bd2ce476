//! `analyze` end to end from CSV and from the same cohort converted to Parquet
//! (`gaitstats::ingest::columnar::write::convert`, what `gaitkit convert` runs): the
//! 10,080-leg synthetic cohort of the `analyze` bench (`SynthConfig::new(11, 45)`, 5
//! trials × 101 samples, 5.05 M kinematics rows). The whole-process timing at 100,800
//! legs is in docs/formats.md ("Parquet and Arrow IPC", sizes and speed, with this
//! bench's figures).
//!
//! `cargo bench -p gaitstats --bench columnar`

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use gait_synth::{generate, SynthConfig};
use gaitstats::analysis::{self, AnalysisConfig, GROUP_A, GROUP_B};
use gaitstats::ingest::columnar::write::convert;
use gaitstats::ingest::columnar::Columnar;
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, Parameter, ReadOptions};

const SCALE: u32 = 45;
const SEED: u64 = 11;

fn study_config() -> AnalysisConfig {
    let windows = ["stance", "midstance"];
    let mut config = AnalysisConfig::new(AnalysisConfig::study_windows());
    config.correlations = AnalysisConfig::correlation_set(
        &[GROUP_A, GROUP_B],
        &windows,
        &[Parameter::AnklePlantarflexion],
        &[Parameter::PelvicRetraction, Parameter::HipInternalRotation],
    );
    config.comparisons = AnalysisConfig::study_comparisons(GROUP_A, GROUP_B, &windows);
    config
}

/// Read, criteria, parameters and statistics, as `gaitkit analyze`; returns the
/// report's correlations as bits (so the two formats can be compared).
fn analyze(legs: &Path, kin: &Path) -> Vec<Option<u64>> {
    let legs = LegsTable::read(legs).expect("legs");
    let kin = Kinematics::read_with(
        &[kin.to_path_buf()],
        &ReadOptions::default().without_trial_sd(),
    )
    .expect("kinematics");
    let cohort = Cohort::apply(&legs, &kin, &Criteria::default()).expect("cohort");
    let report = analysis::run(&cohort, &kin, &legs, &study_config()).expect("analysis");
    report
        .correlations
        .iter()
        .map(|c| c.stats.rho.map(f64::to_bits))
        .collect()
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temp dir");
    let cohort = generate(&SynthConfig::new(SEED, SCALE).expect("config")).expect("synth");
    cohort.write_to(dir.path()).expect("write cohort");
    let legs_csv = dir.path().join("legs.csv");
    let kin_csv = dir.path().join("kinematics.csv");
    let legs_pq = dir.path().join("legs.parquet");
    let kin_pq = dir.path().join("kinematics.parquet");
    convert(&legs_csv, &legs_pq, Columnar::Parquet).expect("convert legs");
    convert(&kin_csv, &kin_pq, Columnar::Parquet).expect("convert kinematics");
    assert_eq!(
        analyze(&legs_csv, &kin_csv),
        analyze(&legs_pq, &kin_pq),
        "the same correlations, bit for bit"
    );

    let mut g = c.benchmark_group("analyze_10k_legs_by_format");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("csv", |b| b.iter(|| analyze(&legs_csv, &kin_csv)));
    g.bench_function("parquet", |b| b.iter(|| analyze(&legs_pq, &kin_pq)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! `analyze` end to end on a generated cohort of about 10,000 legs × 5 trials × 101
//! samples (5.05 M kinematics rows): read both CSVs, apply the paper's criteria,
//! trial-average, compute the windows, then the study's descriptives, eight Spearman
//! correlations and thirteen t-tests (`analysis::run`). The same computation in
//! pandas + scipy is `benches/analyze_pandas.py`, and the speed peer is Python polars'
//! `read_csv` of the kinematics alone (`benches/read_polars.py`); run both on the same
//! cohort (`gaitkit synth --out DIR --seed 11 --scale 45`). Figures: docs/analysis.md.
//!
//! `cargo bench -p gaitstats --bench analyze`

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use gait_synth::{generate, SynthConfig};
use gaitstats::analysis::{self, curves, AnalysisConfig, CurvesConfig, GROUP_A, GROUP_B};
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, Parameter, ReadOptions};

/// 45 copies of the study's design: 10,080 legs, 5 trials × 101 samples each.
const SCALE: u32 = 45;
/// The seed of the benchmark cohort (the pandas script's cohort uses the same).
const SEED: u64 = 11;

/// The paper's analysis, as `data/studies/brunner2008.toml` writes it: the eight
/// correlations and thirteen comparisons over stance and mid-stance.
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

/// Read, criteria, parameters and statistics; returns the number of correlations
/// computed (so nothing is optimised away).
fn analyze(legs: &Path, kin: &Path) -> usize {
    let legs = LegsTable::read(legs).expect("legs");
    // As `gaitkit analyze` reads them (gait_study::ClinicalData::load): without trial SDs.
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
        .filter(|c| c.stats.rho.is_some())
        .count()
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temp dir");
    let cohort = generate(&SynthConfig::new(SEED, SCALE).expect("config")).expect("synth");
    cohort.write_to(dir.path()).expect("write cohort");
    let legs_path = dir.path().join("legs.csv");
    let kin_path = dir.path().join("kinematics.csv");
    assert_eq!(
        analyze(&legs_path, &kin_path),
        8,
        "all eight correlations computable"
    );

    let mut g = c.benchmark_group("analyze_10k_legs");
    g.sample_size(10).measurement_time(Duration::from_secs(40));
    g.bench_function("read_cohort_params_statistics", |b| {
        b.iter(|| analyze(&legs_path, &kin_path))
    });

    // The statistics alone, on the loaded cohort (for the breakdown).
    let legs = LegsTable::read(&legs_path).expect("legs");
    let kin = Kinematics::read(std::slice::from_ref(&kin_path)).expect("kinematics");
    let cohort = Cohort::apply(&legs, &kin, &Criteria::default()).expect("cohort");
    g.bench_function("params_statistics_only", |b| {
        b.iter(|| {
            analysis::run(&cohort, &kin, &legs, &study_config())
                .expect("analysis")
                .comparisons
                .len()
        })
    });
    g.bench_function("curves_only", |b| {
        b.iter(|| {
            curves(&cohort, &kin, &CurvesConfig::default())
                .expect("curves")
                .variables
                .len()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

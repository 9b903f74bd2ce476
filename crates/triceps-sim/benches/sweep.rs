//! The 24-run sweep of one posture set (8 postures × soleus, gastrocnemius, both;
//! side R; default parameters), and one evaluation of the equations of motion.
//! The sweep runs on one thread: the wall time is the one-core time.
//!
//! `cargo bench -p triceps-sim --bench sweep`

// criterion's macros define undocumented public functions.
#![allow(missing_docs)]

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use triceps_sim::integrate::OdeSystem;
use triceps_sim::{Activation, Model, Muscle, Parameters, PostureLibrary, Side};

fn sweep(c: &mut Criterion) {
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    for set in ["equinus", "perry"] {
        let s = lib.set(set).unwrap();
        // Work per run, printed once beside the timing.
        let runs = model.sweep(s, &Muscle::ALL, Side::Right).unwrap();
        let steps: Vec<u64> = runs.iter().map(|r| r.stats.steps).collect();
        let evals: Vec<u64> = runs.iter().map(|r| r.stats.function_evaluations).collect();
        eprintln!(
            "{set}: steps per run mean {:.0} (min {}, max {}); function evaluations per run mean {:.0} (min {}, max {})",
            steps.iter().sum::<u64>() as f64 / 24.0,
            steps.iter().min().unwrap(),
            steps.iter().max().unwrap(),
            evals.iter().sum::<u64>() as f64 / 24.0,
            evals.iter().min().unwrap(),
            evals.iter().max().unwrap(),
        );
        g.bench_function(format!("{set}_24_runs"), |b| {
            b.iter(|| model.sweep(s, &Muscle::ALL, Side::Right).unwrap())
        });
    }
    g.finish();
}

fn evaluation(c: &mut Criterion) {
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let p = lib.set("equinus").unwrap().posture("mid_stance").unwrap();
    let q = model.start_coordinates(p, Side::Right).unwrap();
    let act = Activation {
        muscles: vec![(Muscle::Both, Side::Right)],
    };
    let muscles = model.muscles_at(&act, q.as_slice());
    let mb = model.multibody();
    let mut y = vec![0.0; mb.nq() + mb.nv()];
    y[..mb.nq()].copy_from_slice(q.as_slice());
    for i in 0..mb.nv() {
        y[mb.nq() + i] = 0.1 * (i as f64).sin();
    }
    let mut sys = model.dynamics(muscles);
    let mut dy = vec![0.0; y.len()];
    c.bench_function("equations_of_motion_one_evaluation", |b| {
        b.iter_batched_ref(
            || (),
            |_| sys.derivative(0.0, &y, &mut dy).unwrap(),
            BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, evaluation, sweep);
criterion_main!(benches);

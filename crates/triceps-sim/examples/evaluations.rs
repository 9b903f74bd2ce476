//! Repeated evaluations of the equations of motion (the state of the criterion bench
//! `equations_of_motion_one_evaluation`, its first velocity nudged each time), for
//! instruction counts that do not depend on the machine's load:
//!
//! `valgrind --tool=callgrind --branch-sim=yes target/release/examples/evaluations 5000`
//!
//! Prints a checksum of the accelerations so the work cannot be optimised away.

use triceps_sim::integrate::OdeSystem;
use triceps_sim::{Activation, Model, Muscle, Parameters, PostureLibrary, Side};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => 20_000,
    };
    let model = Model::new(Parameters::default())?;
    let lib = PostureLibrary::builtin()?;
    let set = lib.set("equinus")?;
    let p = set.posture("mid_stance").ok_or("no mid_stance posture")?;
    let q = model.start_coordinates(p, Side::Right)?;
    let act = Activation {
        muscles: vec![(Muscle::Both, Side::Right)],
    };
    let muscles = model.muscles_at(&act, q.as_slice());
    let mb = model.multibody();
    let (nq, nv) = (mb.nq(), mb.nv());
    let mut y = vec![0.0; nq + nv];
    y[..nq].copy_from_slice(q.as_slice());
    for i in 0..nv {
        y[nq + i] = 0.1 * (i as f64).sin();
    }
    let mut sys = model.dynamics(muscles);
    let mut dy = vec![0.0; y.len()];
    let mut checksum = 0.0;
    for i in 0..n {
        y[nq] += 1e-9 * i as f64;
        sys.derivative(0.0, &y, &mut dy)?;
        checksum += dy[nq..].iter().sum::<f64>();
    }
    println!("{n} evaluations, checksum {checksum:.6e}");
    Ok(())
}

use nalgebra::{DMatrix, DVector};
use triceps_sim::*;
fn main() {
    let model = Model::new(Parameters::default()).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let p = lib.set("equinus").unwrap().posture("mid_stance").unwrap();
    let q = model.start_coordinates(p, Side::Right).unwrap();
    let mb = model.multibody();
    let v: Vec<f64> = (0..mb.nv()).map(|i| 0.1 * (i as f64).sin()).collect();
    let mut k = mb.kinematics_buffer();
    let n = 100000;
    let t = std::time::Instant::now();
    for _ in 0..n {
        mb.kinematics(q.as_slice(), &v, &mut k);
    }
    println!("kin {:.2} us", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let mut m = DMatrix::zeros(32, 32);
    let t = std::time::Instant::now();
    for _ in 0..n {
        mb.mass_matrix(&k, &mut m);
    }
    println!("M {:.2} us", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let mut h = DVector::zeros(32);
    let t = std::time::Instant::now();
    for _ in 0..n {
        mb.bias(&k, &mut h);
    }
    println!("h {:.2} us", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let t = std::time::Instant::now();
    let mut s = 0.0;
    for _ in 0..n {
        let c = nalgebra::Cholesky::new(m.clone()).unwrap();
        s += c.solve(&h)[0];
    }
    println!(
        "chol {:.2} us {s}",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let mut mj = DMatrix::zeros(32, 32);
    mb.mass_matrix_jacobian(&k, &mut mj);
    println!("M diff {:e}", (&mj - &m).abs().max());
    let t = std::time::Instant::now();
    let mut s2 = 0.0;
    for _ in 0..n {
        let mut mm = m.clone();
        let mut x = h.clone();
        mb.solve_mass(&mut mm, &mut x);
        s2 += x[0];
    }
    println!(
        "ltl {:.2} us {s2}",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = std::time::Instant::now();
    for _ in 0..n {
        mb.mass_matrix_jacobian(&k, &mut mj);
    }
    println!("Mjac {:.2} us", t.elapsed().as_secs_f64() / n as f64 * 1e6);
}
#[allow(dead_code)]
fn check() {}

use triceps_sim::*;
fn main() {
    let mut params = Parameters::default();
    let args: Vec<String> = std::env::args().collect();
    for a in &args[1..] {
        let (n, v) = a.split_once('=').unwrap();
        params.set(n, v).unwrap();
    }
    let model = Model::new(params).unwrap();
    let lib = PostureLibrary::builtin().unwrap();
    let t0 = std::time::Instant::now();
    for setname in [std::env::var("SET").unwrap_or("equinus".into()).as_str()] {
        let set = lib.set(setname).unwrap();
        for m in Muscle::ALL {
            for p in set
                .postures
                .iter()
                .filter(|p| std::env::var("P").map_or(true, |x| x == p.name))
            {
                let t = std::time::Instant::now();
                match model.run(p, m, Side::Right) {
                    Ok(r) => {
                        let c = r.changes_deg.values();
                        println!("{setname:8} {:14} {:17} rec={} t={:.4} steps={} rej={} fev={} pen={:.2e} kneemin={:.3} {:?} [{:.1}ms]",
                            m.name(), p.name, r.recoiled, r.recoil_time_s, r.stats.steps, r.stats.rejected_steps, r.stats.function_evaluations, r.stats.max_penetration_m, r.stats.min_knee_flexion_deg,
                            c.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>(), t.elapsed().as_secs_f64()*1e3);
                    }
                    Err(e) => println!("{setname} {} {} ERROR {e}", m.name(), p.name),
                }
            }
        }
    }
    println!("total {:.3}s", t0.elapsed().as_secs_f64());
}

//! Print the 8 × 3 table of changes for each posture set as Markdown, with the
//! claims verdicts: `cargo run --release -p triceps-sim --example table`.
use triceps_sim::claims;
use triceps_sim::{Angles, Model, Muscle, Parameters, PostureLibrary, Side};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = Model::new(Parameters::default())?;
    let lib = PostureLibrary::builtin()?;
    for set in &lib.sets {
        let runs = model.sweep(set, &Muscle::ALL, Side::Right)?;
        let names: Vec<String> = set.postures.iter().map(|p| p.name.clone()).collect();
        println!(
            "\n#### Posture set `{}` (side R), change at recoil (deg)\n",
            set.name
        );
        println!("| muscle | angle | {} |", names.join(" | "));
        println!("|---|---|{}", "---:|".repeat(names.len()));
        for m in Muscle::ALL {
            let row: Vec<_> = names
                .iter()
                .map(|p| {
                    runs.iter()
                        .find(|r| &r.posture == p && r.muscle == m)
                        .unwrap()
                })
                .collect();
            for (i, a) in Angles::NAMES.iter().enumerate() {
                let cells: Vec<String> = row
                    .iter()
                    .map(|r| format!("{:.1}", r.changes_deg.values()[i]))
                    .collect();
                println!("| {} | {a} | {} |", m.name(), cells.join(" | "));
            }
            let cells: Vec<String> = row
                .iter()
                .map(|r| format!("{:.3}", r.recoil_time_s))
                .collect();
            println!("| {} | recoil time (s) | {} |", m.name(), cells.join(" | "));
        }
        println!();
        for c in claims::evaluate(&runs, &names)? {
            println!(
                "- Claim {}: {} ({}/{} criteria hold){}",
                c.claim,
                if c.reproduced {
                    "reproduced"
                } else {
                    "not reproduced"
                },
                c.held,
                c.checked,
                if c.failures.is_empty() {
                    String::new()
                } else {
                    format!(" — fails: {}", c.failures.join("; "))
                }
            );
        }
        let steps: u64 = runs.iter().map(|r| r.stats.steps).sum();
        let evals: u64 = runs.iter().map(|r| r.stats.function_evaluations).sum();
        let pen = runs
            .iter()
            .map(|r| r.stats.max_penetration_m)
            .fold(0.0, f64::max);
        println!(
            "\nsteps per run {:.0}, function evaluations per run {:.0}, max penetration {:.4} mm",
            steps as f64 / 24.0,
            evals as f64 / 24.0,
            pen * 1e3
        );
    }
    Ok(())
}

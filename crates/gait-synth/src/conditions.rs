//! A small paired cohort: the same legs walking in several conditions (e.g. barefoot
//! and with an ankle-foot orthosis) — **SYNTHETIC, NOT PATIENT DATA**.
//!
//! [`SynthCohort::write_conditions_to`] keeps every `every`-th child of the design
//! (all their legs), writes each leg once per condition in `legs.csv` (a `condition`
//! column after `visit_date`) and each trial once per condition in `kinematics.csv`.
//! The first condition is the cohort as designed; every later condition adds, per leg,
//! a documented orthosis effect in Plug-in Gait signs (`docs/sample-cohort.md`):
//!
//! | column | effect (mean, SD over legs) | where in the cycle |
//! |---|---|---|
//! | `ankle_dorsiflexion` | +6° (SD 3°) | whole cycle |
//! | `knee_flexion` | −2° (SD 2°) | tapering from initial contact to 60 % |
//! | `hip_rotation` | −1.5° (SD 2°) | whole cycle |
//! | `pelvis_rotation` | −1° (SD 1.5°), with the leg's sign of retraction | whole cycle |
//!
//! plus, per trial and variable, a constant offset of SD 0.5° so that no two trials
//! are equal. The same seed gives the same bytes.

use std::io::Write;
use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::{design, Side, SynthCohort, SynthError, Var, WrittenFiles, LEGS_COLUMNS};

/// Per-leg effect of a later condition, deg (Plug-in Gait signs).
struct Effect {
    ankle: f64,
    knee: f64,
    hip_rotation: f64,
    pelvis_rotation: f64,
}

fn normal(mean: f64, sd: f64) -> Normal<f64> {
    Normal::new(mean, sd).expect("finite mean and positive SD")
}

impl SynthCohort {
    /// Writes the paired cohort into `dir` (`legs.csv`, `kinematics.csv`,
    /// `README.txt`): every `every`-th child, each leg in each of `conditions`.
    pub fn write_conditions_to(
        &self,
        dir: &Path,
        conditions: &[String],
        every: usize,
    ) -> Result<WrittenFiles, SynthError> {
        if conditions.len() < 2
            || conditions
                .iter()
                .any(|c| c.trim().is_empty() || c.contains(','))
        {
            return Err(SynthError::InvalidConfig {
                field: "conditions",
                value: conditions.join(","),
                reason: "give at least two condition names, comma-separated, without commas inside"
                    .into(),
            });
        }
        if every == 0 {
            return Err(SynthError::InvalidConfig {
                field: "every",
                value: "0".into(),
                reason: "keep every k-th child, k ≥ 1".into(),
            });
        }
        let io_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| SynthError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        // The children kept: every `every`-th patient id in the legs' order.
        let mut patients: Vec<&str> = Vec::new();
        for l in &self.legs {
            if patients.last() != Some(&l.patient_id.as_str())
                && !patients.contains(&l.patient_id.as_str())
            {
                patients.push(&l.patient_id);
            }
        }
        let kept: Vec<&str> = patients.iter().step_by(every).copied().collect();
        let keep = |id: &str| kept.contains(&id);

        let legs_path = dir.join("legs.csv");
        let mut legs_rows = 0u64;
        {
            let mut w = gait_core::output::AtomicFile::create(&legs_path)?;
            let mut header: Vec<&str> = LEGS_COLUMNS.to_vec();
            let at = header
                .iter()
                .position(|c| *c == "visit_date")
                .map_or(header.len(), |i| i + 1);
            header.insert(at, "condition");
            writeln!(w, "{}", header.join(",")).map_err(io_err(&legs_path))?;
            for leg in self.legs.iter().filter(|l| keep(&l.patient_id)) {
                let mut line = Vec::new();
                design::push_leg_row(&mut line, leg);
                let text = String::from_utf8_lossy(&line).trim_end().to_owned();
                let mut cells: Vec<&str> = text.split(',').collect();
                for c in conditions {
                    let mut row = cells.clone();
                    row.insert(at, c);
                    writeln!(w, "{}", row.join(",")).map_err(io_err(&legs_path))?;
                    legs_rows += 1;
                }
                cells.clear();
            }
            w.commit()?;
        }

        let kin_path = dir.join("kinematics.csv");
        let mut kinematics_rows = 0u64;
        {
            let mut w = gait_core::output::AtomicFile::create(&kin_path)?;
            let mut header =
                String::from("patient_id,side,visit_date,condition,trial,cycle_pct,foot_off_pct");
            for var in Var::ALL {
                header.push(',');
                header.push_str(var.name());
            }
            writeln!(w, "{header}").map_err(io_err(&kin_path))?;
            let col = |v: Var| {
                6 + Var::ALL
                    .iter()
                    .position(|x| *x == v)
                    .expect("a kinematics column")
            };
            let mut rng = ChaCha8Rng::seed_from_u64(self.config.seed ^ 0xAF0_2008);
            let mut buf = Vec::new();
            for (leg, m) in self.legs.iter().zip(&self.models) {
                if !keep(&leg.patient_id) {
                    continue;
                }
                buf.clear();
                m.push_rows(&mut buf, leg, &self.normative, &self.trig);
                let text = String::from_utf8_lossy(&buf);
                let retraction_sign = if leg.side == Side::Left { -1.0 } else { 1.0 };
                for (k, cond) in conditions.iter().enumerate() {
                    let effect = Effect {
                        ankle: normal(6.0, 3.0).sample(&mut rng),
                        knee: normal(-2.0, 2.0).sample(&mut rng),
                        hip_rotation: normal(-1.5, 2.0).sample(&mut rng),
                        pelvis_rotation: retraction_sign * normal(-1.0, 1.5).sample(&mut rng),
                    };
                    let mut trial = "";
                    let mut offsets = [0.0; 4];
                    for line in text.lines() {
                        let mut cells: Vec<String> = line.split(',').map(str::to_owned).collect();
                        if cells[3] != trial {
                            trial = line.split(',').nth(3).unwrap_or("");
                            for o in &mut offsets {
                                *o = if k == 0 {
                                    0.0
                                } else {
                                    normal(0.0, 0.5).sample(&mut rng)
                                };
                            }
                        }
                        if k > 0 {
                            let pct: f64 = cells[4].parse().unwrap_or(0.0);
                            let taper = (1.0 - pct / 60.0).max(0.0);
                            for (v, add) in [
                                (Var::AnkleDorsiflexion, effect.ankle + offsets[0]),
                                (Var::KneeFlexion, effect.knee * taper + offsets[1]),
                                (Var::HipRotation, effect.hip_rotation + offsets[2]),
                                (Var::PelvisRotation, effect.pelvis_rotation + offsets[3]),
                            ] {
                                let c = col(v);
                                if let Ok(x) = cells[c].parse::<f64>() {
                                    cells[c] = format!("{:.4}", x + add);
                                }
                            }
                        }
                        cells.insert(3, cond.clone());
                        writeln!(w, "{}", cells.join(",")).map_err(io_err(&kin_path))?;
                        kinematics_rows += 1;
                    }
                }
            }
            w.commit()?;
        }
        let readme = dir.join("README.txt");
        gait_core::output::write(
            &readme,
            format!(
                "SYNTHETIC — NOT PATIENT DATA.\n\nA small paired cohort written by `gaitkit synth --seed {} --conditions {} --every {every}`:\n\
                 every {every}th child of the synthetic design ({} children), each leg in each condition ({}).\n\
                 The first condition is the design as drawn; later ones add an orthosis effect (ankle dorsiflexion +6 deg, SD 3;\n\
                 knee flexion -2 deg, SD 2, tapering to 60 % of the cycle; hip rotation -1.5 deg, SD 2; pelvic retraction -1 deg, SD 1.5)\n\
                 per leg, and a 0.5 deg SD offset per trial. See docs/sample-cohort.md. Use with data/studies/orthosis-paired.toml.\n",
                self.config.seed,
                conditions.join(","),
                kept.len(),
                conditions.join(", ")
            ),
        )?;
        Ok(WrittenFiles {
            legs: legs_path,
            kinematics: kin_path,
            readme,
            legs_rows,
            kinematics_rows,
        })
    }
}

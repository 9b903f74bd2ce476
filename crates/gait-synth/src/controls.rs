//! Synthetic typically developing controls — **SYNTHETIC, NOT PATIENT DATA** — for the
//! Gait Deviation Index (`gaitstats::gdi`) where a lab's own controls are not at hand
//! (tests, the docs' example).
//!
//! Each control child walks with both legs, [`CONTROL_TRIALS`] trials per leg, on the
//! 1 % grid. Every one of the nine GPS angles is the Schwartz et al. (2008) free-speed
//! mean curve plus a smooth deviation scaled by the table's SD at each sample: a child's
//! own (offset and two harmonics, each N(0, 0.5²) SD units) and a trial's (offset and
//! two harmonics, N(0, 0.2²)). Foot off: 60 % + N(0, 1.5²) per child + N(0, 0.5²) per
//! trial. Plug-in Gait signs, as the kinematics table. The same seed gives the same
//! bytes (ChaCha8).

use std::f64::consts::PI;
use std::io::{self, Write};

use gaitstats::indices::GPS_VARIABLES;
use gaitstats::normative::{NormativeTable, DEFAULT_SPEED};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::format::push_fixed;
use crate::{SynthError, FOOT_OFF_DECIMALS, VALUE_DECIMALS};

/// Trials per leg of a control child.
pub const CONTROL_TRIALS: usize = 3;

/// Writes the kinematics table of `children` synthetic control children (patient
/// ids `C0001`, …, visit 2020-01-15) into `out`; returns the rows written.
pub fn write_controls<W: Write>(seed: u64, children: usize, out: W) -> Result<u64, SynthError> {
    let set = NormativeTable::schwartz2008()
        .and_then(|t| t.at_speed(DEFAULT_SPEED))
        .map_err(SynthError::Normative)?;
    let mut curves = Vec::new();
    for c in GPS_VARIABLES {
        let n = set.require(c).map_err(SynthError::Normative)?;
        let mean = n.mean_on_grid();
        // The SD on the grid: linear between the table's 2 % samples.
        let mut sd = [0.0; 101];
        for (t, s) in sd.iter_mut().enumerate() {
            let x = t as f64;
            let j = n.pct().iter().rposition(|p| *p <= x).unwrap_or(0);
            let j = j.min(n.pct().len() - 2);
            let (x0, x1) = (n.pct()[j], n.pct()[j + 1]);
            let f = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
            *s = n.sd()[j] + f * (n.sd()[j + 1] - n.sd()[j]);
        }
        curves.push((c, mean, sd));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let unit = Normal::new(0.0, 1.0).expect("a unit normal");
    let wave = |scale: f64, rng: &mut ChaCha8Rng| -> [f64; 5] {
        std::array::from_fn(|_| scale * unit.sample(rng))
    };
    let at = |w: &[f64; 5], t: usize| {
        let a = 2.0 * PI * t as f64 / 100.0;
        w[0] + w[1] * a.cos() + w[2] * a.sin() + w[3] * (2.0 * a).cos() + w[4] * (2.0 * a).sin()
    };
    let io = |source: io::Error| SynthError::Io {
        path: "controls".into(),
        source,
    };
    let mut out = io::BufWriter::new(out);
    let mut header = String::from("patient_id,side,visit_date,trial,cycle_pct,foot_off_pct");
    for (c, _, _) in &curves {
        header.push(',');
        header.push_str(c.name());
    }
    writeln!(out, "{header}").map_err(io)?;
    let mut rows = 0;
    let mut buf = Vec::new();
    for child in 1..=children {
        let child_fo = 60.0 + 1.5 * unit.sample(&mut rng);
        for side in ["L", "R"] {
            let child_dev: Vec<[f64; 5]> = curves.iter().map(|_| wave(0.5, &mut rng)).collect();
            for trial in 1..=CONTROL_TRIALS {
                let fo = child_fo + 0.5 * unit.sample(&mut rng);
                let trial_dev: Vec<[f64; 5]> = curves.iter().map(|_| wave(0.2, &mut rng)).collect();
                for t in 0..=100 {
                    buf.clear();
                    write!(buf, "C{child:04},{side},2020-01-15,{trial},{t},").map_err(io)?;
                    push_fixed(&mut buf, fo, FOOT_OFF_DECIMALS);
                    for (k, (_, mean, sd)) in curves.iter().enumerate() {
                        buf.push(b',');
                        let v = mean[t] + sd[t] * (at(&child_dev[k], t) + at(&trial_dev[k], t));
                        push_fixed(&mut buf, v, VALUE_DECIMALS);
                    }
                    buf.push(b'\n');
                    out.write_all(&buf).map_err(io)?;
                    rows += 1;
                }
            }
        }
    }
    out.flush().map_err(io)?;
    Ok(rows)
}

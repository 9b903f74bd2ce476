//! One row per sample: the factors' values as the sample used them, its headline
//! outputs, and its swing legs' lifts — what `gaitkit sensitivity --samples-out`
//! writes (CSV), so that indices can be recomputed, other methods tried, or an
//! output plotted against a factor outside gaitkit.
//!
//! Columns: `sample` (the design row, 0-based); every factor by name, in ranges-file
//! order (a discrete factor by its category's name, e.g. `perry`); every headline
//! output `<variable>/<muscle>` ([`super::headline_outputs`], the names of the
//! indices' `output`: the stance mean, deg), empty where a stance run of the sample
//! failed; then, for every posture with a swing leg, `swing_lift.<posture>.
//! hip_flexion_deg` and `…knee_flexion_deg`, the flexion added to lift the swing foot
//! off the floor (0 when it needed none; empty when no run of that posture started).
//! Numbers are written as their shortest round-trip decimals.

use std::io::Write;
use std::path::Path;

use crate::muscle::Muscle;
use crate::posture::OtherLeg;

use super::report::Scalar;
use super::{headline_outputs, scalar, SampleResult, SensitivityError, Study};

/// Extensions of formats `--samples-out` does not write (yet).
const NOT_CSV: [&str; 6] = ["parquet", "pq", "arrow", "feather", "xlsx", "json"];

/// The samples of a study (or of one slice), one row each, in row order.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleTable {
    /// The factors' names, in ranges-file order.
    pub factors: Vec<String>,
    /// The headline outputs' names (`<variable>/<muscle>`).
    pub outputs: Vec<String>,
    /// The postures with a swing leg, whose lifts are columns.
    pub swing_postures: Vec<String>,
    /// The rows, by design row.
    pub rows: Vec<SampleRow>,
}

/// One sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRow {
    /// The design row (0-based).
    pub sample: usize,
    /// Each factor's value as used (a discrete factor's category name).
    pub factors: Vec<Scalar>,
    /// Each headline output (deg); `None` where a stance run failed.
    pub outputs: Vec<Option<f64>>,
    /// Per swing posture, the hip and knee flexion added to lift the swing foot
    /// (deg; 0 without a lift); `None` when no run of the posture started.
    pub lifts: Vec<Option<(f64, f64)>>,
}

impl SampleTable {
    /// The column names.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["sample".to_owned()];
        h.extend(self.factors.iter().cloned());
        h.extend(self.outputs.iter().cloned());
        for p in &self.swing_postures {
            h.push(format!("swing_lift.{p}.hip_flexion_deg"));
            h.push(format!("swing_lift.{p}.knee_flexion_deg"));
        }
        h
    }

    /// The table as CSV to `out`.
    pub fn write_csv<W: Write>(&self, out: W) -> Result<(), csv::Error> {
        let num = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
        let mut w = csv::Writer::from_writer(out);
        w.write_record(self.header())?;
        for r in &self.rows {
            let mut rec = vec![r.sample.to_string()];
            rec.extend(r.factors.iter().map(|v| match v {
                Scalar::Number(x) => x.to_string(),
                Scalar::Text(t) => t.clone(),
            }));
            rec.extend(r.outputs.iter().map(|x| num(*x)));
            for l in &r.lifts {
                rec.push(num(l.map(|l| l.0)));
                rec.push(num(l.map(|l| l.1)));
            }
            w.write_record(&rec)?;
        }
        w.flush()?;
        Ok(())
    }

    /// Checks that `path` names a file the table can be written to as CSV: a
    /// Parquet (or other non-CSV) extension is refused, not written as CSV under the
    /// wrong name. (Check before a study runs, so it does not fail at the end.)
    pub fn check_path(path: &Path) -> Result<(), SensitivityError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if ext.is_some_and(|e| NOT_CSV.contains(&e.as_str())) {
            return Err(SensitivityError::SamplesFormat {
                path: path.to_owned(),
            });
        }
        Ok(())
    }

    /// Writes the table to `path` as CSV ([`SampleTable::check_path`] first).
    pub fn write(&self, path: &Path) -> Result<(), SensitivityError> {
        Self::check_path(path)?;
        let write_err = |source| SensitivityError::WriteSamples {
            path: path.to_owned(),
            source,
        };
        let mut file = gait_core::output::AtomicFile::create(path)
            .map_err(|e| write_err(std::io::Error::other(e).into()))?;
        self.write_csv(&mut file).map_err(write_err)?;
        file.commit()
            .map_err(|e| write_err(std::io::Error::other(e).into()))
    }
}

impl Study {
    /// The table of `results` (any order; written in row order).
    pub fn sample_table(&self, results: &[SampleResult]) -> SampleTable {
        let factors = &self.ranges.factors;
        let outputs = headline_outputs();
        let swing_postures: Vec<String> = self
            .library
            .set(&self.posture_set)
            .map(|s| {
                s.postures
                    .iter()
                    .filter(|p| p.other_leg == OtherLeg::Swing)
                    .map(|p| p.name.clone())
                    .collect()
            })
            .unwrap_or_default();
        let mut sorted: Vec<&SampleResult> = results.iter().collect();
        sorted.sort_by_key(|s| s.sample);
        let rows = sorted
            .into_iter()
            .map(|s| SampleRow {
                sample: s.sample,
                factors: factors
                    .iter()
                    .zip(&s.values)
                    .map(|(f, v)| scalar(f, v.0))
                    .collect(),
                outputs: outputs
                    .iter()
                    .map(|(_, a, m)| s.stance_mean(*a, *m))
                    .collect(),
                lifts: swing_postures.iter().map(|p| lift_of(s, p)).collect(),
            })
            .collect();
        SampleTable {
            factors: factors.iter().map(|f| f.name.clone()).collect(),
            outputs: outputs.into_iter().map(|(name, _, _)| name).collect(),
            swing_postures,
            rows,
        }
    }
}

/// The lift of `posture`'s swing leg in sample `s` (the same for every muscle: the
/// start does not depend on it); (0, 0) when a run started without one.
fn lift_of(s: &SampleResult, posture: &str) -> Option<(f64, f64)> {
    let runs = || Muscle::ALL.iter().filter_map(move |m| s.run(posture, *m));
    if let Some(l) = runs().find_map(|r| r.swing_lift) {
        return Some((l.hip_flexion_deg.0, l.knee_flexion_deg.0));
    }
    runs()
        .any(|r| r.stop_reason.is_some())
        .then_some((0.0, 0.0))
}

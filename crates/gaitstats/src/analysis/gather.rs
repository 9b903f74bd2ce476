//! The observations of a test: the included legs' values of the fields it needs,
//! per the unit of analysis, with the legs left out and why.

use std::collections::{BTreeSet, HashMap};

use crate::cohort::Cohort;
use crate::gdi::GdiControls;
use crate::ingest::kinematics::Kinematics;
use crate::ingest::legs::LegsTable;
use crate::ingest::spatiotemporal::SpatiotemporalTable;
use crate::leg::LegKey;
use crate::normative::NormativeSet;
use crate::params::{self, ParamTable};
use crate::stats::NotComputable;
use crate::variable::Parameter;
use crate::window::Window;

use super::config::{AnalysisError, Unit};
use super::rows::LeftOut;

/// Where a [`Field`] is for every leg ([`Context::locate`]).
#[derive(Debug, Clone, Copy)]
pub(super) enum Located {
    Table(params::ValueAt),
    Age,
    Mass,
}

/// A value an observation may carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Field {
    /// A parameter over the window of this index (`None`: a leg-level parameter).
    Param(Parameter, Option<usize>),
    Age,
    Mass,
}

impl Field {
    /// The field of `p`, over window `w` for a windowed parameter (a leg-level one has
    /// none, whatever window its spec names).
    pub(super) fn of(p: Parameter, w: Option<usize>) -> Field {
        Field::Param(p, if p.is_leg_level() { None } else { w })
    }
}

/// An included leg with what the analysis reads of it.
pub(super) struct LegView<'a> {
    pub(super) key: &'a LegKey,
    pub(super) group: &'a str,
    pub(super) params: &'a params::LegParams,
    pub(super) age_years: Option<f64>,
    pub(super) body_mass_kg: Option<f64>,
    pub(super) involved: Option<bool>,
}

/// The observations of one group for some fields.
pub(super) struct Gathered {
    /// One vector per field, all the same length (the n of the test).
    pub(super) values: Vec<Vec<f64>>,
    pub(super) legs: usize,
    pub(super) patients: usize,
    pub(super) patients_with_two_legs: usize,
    pub(super) left_out: Vec<LeftOut>,
}

pub(super) struct Context<'a> {
    pub(super) table: &'a ParamTable,
    pub(super) legs: Vec<LegView<'a>>,
    pub(super) groups_present: BTreeSet<&'a str>,
    pub(super) windows: &'a [Window],
    pub(super) unit: Unit,
}

impl<'a> Context<'a> {
    pub(super) fn new(
        cohort: &'a Cohort,
        legs: &'a LegsTable,
        table: &'a ParamTable,
        windows: &'a [Window],
        unit: Unit,
    ) -> Self {
        let record: HashMap<&LegKey, usize> = cohort
            .included()
            .iter()
            .map(|i| (&i.key, i.record))
            .collect();
        let views = table
            .legs()
            .iter()
            .map(|l| {
                let rec = record.get(&l.key).and_then(|&r| legs.legs().get(r));
                LegView {
                    key: &l.key,
                    group: &l.group,
                    params: l,
                    age_years: rec.and_then(|r| r.age_years),
                    body_mass_kg: rec.and_then(|r| r.body_mass_kg),
                    involved: rec.and_then(|r| r.involved),
                }
            })
            .collect();
        Context {
            table,
            legs: views,
            groups_present: cohort.included().iter().map(|i| i.group.as_str()).collect(),
            windows,
            unit,
        }
    }

    pub(super) fn value(&self, leg: &LegView<'_>, field: Field) -> Option<f64> {
        self.value_at(leg, self.locate(field))
    }

    /// Where each leg has `field`: found once for the legs of a gather.
    pub(super) fn locate(&self, field: Field) -> Located {
        match field {
            Field::Param(p, w) => Located::Table(
                self.table
                    .locate(p, &w.map_or(String::new(), |w| self.windows[w].key())),
            ),
            Field::Age => Located::Age,
            Field::Mass => Located::Mass,
        }
    }

    #[inline]
    pub(super) fn value_at(&self, leg: &LegView<'_>, at: Located) -> Option<f64> {
        match at {
            Located::Table(at) => self.table.value_at(leg.params, at),
            Located::Age => leg.age_years,
            Located::Mass => leg.body_mass_kg,
        }
    }

    pub(super) fn missing_reason(&self, field: Field) -> String {
        match field {
            Field::Param(p, None) => leg_level_missing(p),
            Field::Param(p, Some(w)) if self.windows[w].measure().per_trial() => {
                let w = &self.windows[w];
                if self.table.has_trial_curves() {
                    format!(
                        "no {} {} over {} (no trial has its window without an empty sample)",
                        p.name(),
                        w.measure().name(),
                        w.name()
                    )
                } else {
                    format!(
                        "no {} {} over {} (the kinematics were read without each trial's curves)",
                        p.name(),
                        w.measure().name(),
                        w.name()
                    )
                }
            }
            Field::Param(p, Some(w)) => format!(
                "no {} value over {} (an empty sample in the window)",
                p.name(),
                self.windows[w].name()
            ),
            Field::Age => "age_years is empty".into(),
            Field::Mass => "body_mass_kg is empty".into(),
        }
    }

    /// The group's observations with every field present, per the unit of analysis.
    pub(super) fn gather(
        &self,
        group: &str,
        condition: Option<&str>,
        fields: &[Field],
    ) -> Gathered {
        let (legs, left_out) = self.leg_rows(group, condition, fields);
        let rows: Vec<(&str, &[f64])> = legs
            .iter()
            .map(|(l, v)| (l.key.patient_id.as_str(), v.as_slice()))
            .collect();
        let (values, patients, two) = by_unit(&rows, fields.len(), self.unit);
        Gathered {
            values,
            legs: rows.len(),
            patients,
            patients_with_two_legs: two,
            left_out,
        }
    }

    /// The group's legs with every field present (whatever the unit of analysis),
    /// with their values, and the legs left out.
    pub(super) fn leg_rows(
        &self,
        group: &str,
        condition: Option<&str>,
        fields: &[Field],
    ) -> (Vec<(&LegView<'a>, Vec<f64>)>, Vec<LeftOut>) {
        let mut left_out = Vec::new();
        let mut rows = Vec::new();
        let in_condition =
            |l: &LegView<'_>| condition.is_none() || l.key.condition.as_deref() == condition;
        let at: Vec<(Field, Located)> = fields.iter().map(|f| (*f, self.locate(*f))).collect();
        for leg in self
            .legs
            .iter()
            .filter(|l| l.group == group && in_condition(l))
        {
            let mut vals = Vec::with_capacity(fields.len());
            let mut missing = None;
            for &(f, at) in &at {
                match self.value_at(leg, at) {
                    Some(v) => vals.push(v),
                    None => {
                        missing = Some(f);
                        break;
                    }
                }
            }
            match missing {
                Some(f) => left_out.push(LeftOut::of(leg.key, self.missing_reason(f))),
                None => rows.push((leg, vals)),
            }
        }
        (rows, left_out)
    }

    pub(super) fn missing_group(&self, group: &str) -> Option<String> {
        missing_group(&self.groups_present, group)
    }
}

pub(super) fn missing_group(present: &BTreeSet<&str>, group: &str) -> Option<String> {
    (!present.contains(group)).then(|| {
        NotComputable::MissingGroup {
            group: group.to_owned(),
        }
        .to_string()
    })
}

/// Observations per the unit of analysis from `(patient_id, values)` rows of one
/// group: the value vectors (one per field), the number of patients, and the
/// patients with more than one leg entered as independent observations.
pub(super) fn by_unit<V: AsRef<[f64]>>(
    rows: &[(&str, V)],
    fields: usize,
    unit: Unit,
) -> (Vec<Vec<f64>>, usize, usize) {
    let patients = patients_of(rows);
    let mut values = vec![Vec::with_capacity(patients.len()); fields];
    match unit {
        Unit::Leg => {
            for (_, vals) in rows {
                for (k, v) in vals.as_ref().iter().enumerate() {
                    values[k].push(*v);
                }
            }
            let two = patients.iter().filter(|idx| idx.len() > 1).count();
            (values, patients.len(), two)
        }
        Unit::Patient => {
            for idx in &patients {
                for (k, out) in values.iter_mut().enumerate() {
                    let sum: f64 = idx.iter().map(|&i| rows[i].1.as_ref()[k]).sum();
                    out.push(sum / idx.len() as f64);
                }
            }
            (values, patients.len(), 0)
        }
    }
}

/// The rows of each patient, patients in order of first appearance. Rows in the
/// cohort's order are sorted by patient, each patient's rows one run: then no hash
/// map is needed (it was most of the statistics' time at 4,000 legs).
pub(super) fn patients_of<V>(rows: &[(&str, V)]) -> Vec<Vec<usize>> {
    let mut patients: Vec<Vec<usize>> = Vec::new();
    if rows.windows(2).all(|w| w[0].0 <= w[1].0) {
        for (i, (p, _)) in rows.iter().enumerate() {
            match patients.last_mut() {
                Some(run) if rows[run[0]].0 == *p => run.push(i),
                _ => patients.push(vec![i]),
            }
        }
        return patients;
    }
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(rows.len());
    for (i, (p, _)) in rows.iter().enumerate() {
        let k = *index.entry(p).or_insert_with(|| {
            patients.push(Vec::new());
            patients.len() - 1
        });
        patients[k].push(i);
    }
    patients
}

/// Numbers for the patients and legs (patient and side) of a mixed model or a
/// repeated-measures correlation, in order of first appearance.
#[derive(Default)]
pub(super) struct Ids<'k> {
    patients: HashMap<&'k str, usize>,
    legs: HashMap<(&'k str, crate::leg::Side), usize>,
}

impl<'k> Ids<'k> {
    /// The patient's and the leg's numbers of `key`.
    pub(super) fn of(&mut self, key: &'k LegKey) -> (usize, usize) {
        let n = self.patients.len();
        let p = *self.patients.entry(key.patient_id.as_str()).or_insert(n);
        let n = self.legs.len();
        let l = *self
            .legs
            .entry((key.patient_id.as_str(), key.side))
            .or_insert(n);
        (p, l)
    }
}

/// Why a leg has no value of a leg-level parameter.
pub(super) fn leg_level_missing(p: Parameter) -> String {
    match p {
        Parameter::Gps => "no gps value (a GVS variable is missing for this leg)".to_owned(),
        Parameter::Gdi => {
            "no gdi value (no trial of this leg has all nine GPS angles at 0, 2, …, 100 %)"
                .to_owned()
        }
        Parameter::Gvs(_) => format!(
            "no {} value (the variable is missing for this leg)",
            p.name()
        ),
        _ => format!(
            "no {} value (the spatiotemporal table has no cycle of this leg with one)",
            p.name()
        ),
    }
}

/// Whether the kinematics have the column of a windowed parameter (leg-level ones are
/// checked by [`LegInputs::check`]).
pub(super) fn present(kinematics: &Kinematics, p: Parameter) -> bool {
    p.curve_source()
        .is_none_or(|(c, _)| kinematics.columns().contains(&c))
}

pub(super) fn absent_reason(p: Parameter) -> String {
    format!(
        "the kinematics have no `{}` column (needed for {})",
        p.curve_source().map_or("", |(c, _)| c.name()),
        p.name()
    )
}

/// What the leg-level parameters are computed from, besides the kinematics: the
/// normative set of `gps` and `gvs_*` (default: the shipped Schwartz et al. 2008 set
/// at the free speed) and the spatiotemporal table of the spatiotemporal parameters.
#[derive(Debug, Clone, Copy, Default)]
pub struct LegInputs<'a> {
    /// The normative set of `gps` and `gvs_*` (`None`: the shipped one).
    pub normative: Option<&'a NormativeSet>,
    /// The spatiotemporal table of the spatiotemporal parameters.
    pub spatiotemporal: Option<&'a SpatiotemporalTable>,
    /// The typically developing controls of `gdi`.
    pub gdi_controls: Option<&'a GdiControls>,
}

impl LegInputs<'_> {
    /// Error unless the inputs hold what `p` needs: an optional kinematics column
    /// (naming the kinematics files), a spatiotemporal table and its column (naming
    /// the table). The study's core columns are not checked here: an absent one skips
    /// its statistics, as before.
    pub(super) fn check(&self, kinematics: &Kinematics, p: Parameter) -> Result<(), AnalysisError> {
        let missing = |reason: String| AnalysisError::MissingData {
            parameter: p.name().to_owned(),
            reason,
        };
        match p {
            Parameter::Optional(c) if !kinematics.columns().contains(&c) => {
                Err(missing(format!(
                    "the kinematics ({}) have no `{}` column",
                    kinematics
                        .files()
                        .iter()
                        .map(|f| f.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                    c.name()
                )))
            }
            Parameter::Spatiotemporal(s) => match self.spatiotemporal {
                None => Err(missing(
                    "no spatiotemporal table was given (--spatiotemporal FILE, or [data] spatiotemporal in the study file; `gaitkit import-c3d --spatiotemporal-out` writes one)".to_owned(),
                )),
                Some(t) if !t.columns().contains(&s) => Err(missing(format!(
                    "the spatiotemporal table {} has no `{}` column",
                    t.path().display(),
                    s.column()
                ))),
                Some(_) => Ok(()),
            },
            Parameter::Gdi if self.gdi_controls.is_none() => Err(missing(
                "no GDI controls were given (--gdi-controls FILE, or gdi_controls under [indices] in the study file: a kinematics table of typically developing controls)".to_owned(),
            )),
            _ => Ok(()),
        }
    }
}

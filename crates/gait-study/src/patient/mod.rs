//! The single-patient page's content: which visits and conditions of one patient are
//! shown, each leg's curves and its Gait Variable and Gait Profile Scores against the
//! normative set in use (Baker et al. 2009, from `gaitstats::indices`), and with two or
//! more visits the GPS change against its minimal clinically important difference
//! (Baker et al. 2012). A front end turns a [`PatientPageRequest`] into a
//! [`PatientPage`] with one call, [`PatientPage::build`], and renders it (gaitkit:
//! `gait_pages::patient`).
//!
//! The choices: the visits are the dates asked for (every visit of the patient by
//! default); the conditions those asked for (every condition of the visits by
//! default); the sessions shown are the patient's (visit, condition) pairs among
//! them, by date, then conditions in the order asked (the first is the baseline of the
//! GPS change), else alphabetically. A leg without kinematics in a session is left
//! out of it; a patient without kinematics in any session shown is an error. With a
//! spatiotemporal table (`import-c3d --spatiotemporal-out`), each leg also has its
//! means over its cycles (speed, cadence, lengths, support times) and the opposite
//! foot's events, drawn as lines on every panel. A patient older (or younger) than the
//! normative set's stated ages gets a note ([`PatientPage::age_note`]).

mod error;
mod tables;

use std::path::PathBuf;

use chrono::NaiveDate;
use gaitstats::gdi::{gait_vector, GdiControls, GdiModel, GdiSummary};
use gaitstats::indices::{LegScores, MovementAnalysisProfile};
use gaitstats::ingest::spatiotemporal::LegSpatiotemporal;
use gaitstats::normative::NormativeSet;
use gaitstats::variable::Spatiotemporal;
use gaitstats::{
    Column, Kinematics, LegCurves, LegKey, LegRecord, LegsTable, ReadOptions, Side,
    SpatiotemporalTable,
};

pub use error::PatientError;
pub use tables::{panel_label, GpsChange, GpsChangeMeaning};

/// The legs in the order the page shows them, with their one-letter codes.
pub const SIDES: [(Side, &str); 2] = [(Side::Left, "L"), (Side::Right, "R")];

/// What the page is asked to show.
#[derive(Debug, Clone, Default)]
pub struct PatientPageRequest {
    /// The patient, as the legs table's `patient_id`.
    pub patient: String,
    /// The legs table (CSV, one row per leg per gait analysis).
    pub legs: PathBuf,
    /// Kinematics: CSV files or glob patterns.
    pub kinematics: Vec<String>,
    /// The visits to show, each `YYYY-MM-DD` as written (surrounding blanks are
    /// ignored); empty: every visit of the patient.
    pub visits: Vec<String>,
    /// The conditions to show, in the order of the GPS change (the first is its
    /// baseline); empty: every condition of the visits shown. Needs a `condition`
    /// column in the legs table.
    pub conditions: Vec<String>,
    /// The per-cycle spatiotemporal table (`import-c3d --spatiotemporal-out`), if any.
    pub spatiotemporal: Option<PathBuf>,
    /// Keep each trial's curves, to overlay them on the mean.
    pub trials: bool,
    /// A kinematics table of typically developing controls: each leg's Gait
    /// Deviation Index against them (the basis from the controls and every trial of
    /// the kinematics read).
    pub gdi_controls: Option<PathBuf>,
    /// A lab's GDI feature basis file (with `gdi_controls`), used instead of the
    /// fitted basis (gaitstats::gdi::basis).
    pub gdi_basis: Option<PathBuf>,
}

/// One leg of a session, where the kinematics have it: its curves and scores.
#[derive(Debug, Clone)]
pub struct VisitLeg {
    /// The leg's trial-averaged curves (with their SDs over the trials).
    pub curves: LegCurves,
    /// Its GVS and GPS against the page's normative set.
    pub scores: LegScores,
    /// The leg's Gait Deviation Index (mean over its trials), with GDI controls.
    pub gdi: Option<f64>,
    /// Its spatiotemporal means over its cycles, when a table with the leg was given.
    pub spatiotemporal: Option<LegSpatiotemporal>,
}

/// A leg's mean gait events, % of its cycle: what the panels draw as vertical lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegEvents {
    /// The leg's own foot off (the kinematics table's mean `foot_off_pct`).
    pub foot_off: f64,
    /// The opposite foot's off (the spatiotemporal table's mean), where known.
    pub opposite_foot_off: Option<f64>,
    /// The opposite foot's contact (the spatiotemporal table's mean), where known.
    pub opposite_foot_contact: Option<f64>,
}

impl VisitLeg {
    /// The leg's mean events.
    pub fn events(&self) -> LegEvents {
        let st = |p| self.spatiotemporal.as_ref().and_then(|s| s.get(p));
        LegEvents {
            foot_off: self.curves.foot_off_pct(),
            opposite_foot_off: st(Spatiotemporal::OppositeFootOff),
            opposite_foot_contact: st(Spatiotemporal::OppositeFootContact),
        }
    }
}

/// One session of the patient: a visit, in a condition when the study has them.
#[derive(Debug, Clone)]
pub struct PatientVisit {
    /// The visit's date.
    pub date: NaiveDate,
    /// The condition (`None` without a `condition` column).
    pub condition: Option<String>,
    /// The session's rows of the legs table, in the table's order.
    pub records: Vec<LegRecord>,
    /// Left, right: the leg where the kinematics have it.
    pub legs: [Option<VisitLeg>; 2],
}

impl PatientVisit {
    /// `2003-11-07`, or `2003-11-07 afo` with a condition.
    pub fn name(&self) -> String {
        match &self.condition {
            Some(c) => format!("{} {c}", self.date),
            None => self.date.to_string(),
        }
    }

    /// The scores of leg `side` (0 left, 1 right), where it has kinematics.
    pub fn scores(&self, side: usize) -> Option<&LegScores> {
        self.legs[side].as_ref().map(|l| &l.scores)
    }

    /// The Movement Analysis Profile of both legs (`None` unless both have kinematics).
    pub fn map(&self) -> Option<MovementAnalysisProfile> {
        Some(MovementAnalysisProfile {
            left: self.scores(0)?.clone(),
            right: self.scores(1)?.clone(),
        })
    }

    /// The GPS of leg `side` (0 left, 1 right).
    pub fn gps(&self, side: usize) -> Option<f64> {
        self.scores(side).and_then(LegScores::gps)
    }

    /// The overall GPS of both legs.
    pub fn overall(&self) -> Option<f64> {
        self.map().and_then(|m| m.overall_gps())
    }
}

/// The page's content: the patient's sessions shown, with their curves and scores.
#[derive(Debug, Clone)]
pub struct PatientPage {
    /// The patient.
    pub patient: String,
    /// The legs table read.
    pub legs: PathBuf,
    /// The kinematics files or patterns, as given.
    pub kinematics: Vec<String>,
    /// The columns the kinematics table has.
    pub columns: Vec<Column>,
    /// The normative set every score and band is against.
    pub normative: NormativeSet,
    /// The spatiotemporal table read, if any.
    pub spatiotemporal: Option<PathBuf>,
    /// Whether each trial is overlaid on the mean (the curves then hold the trials).
    pub trials: bool,
    /// What the legs' GDI was computed from, with GDI controls.
    pub gdi: Option<GdiSummary>,
    /// The sessions shown, in order (at least one; at least one leg with kinematics).
    pub visits: Vec<PatientVisit>,
}

impl PatientPage {
    /// Reads the legs table and the kinematics of `request` and chooses what the page
    /// shows; the scores are against `normative`.
    pub fn build(
        request: &PatientPageRequest,
        normative: &NormativeSet,
    ) -> Result<PatientPage, PatientError> {
        let table = LegsTable::read(&request.legs).map_err(|e| PatientError::Legs(Box::new(e)))?;
        // The visits asked for are checked before the kinematics are read.
        sessions(request, &table)?;
        let files = Kinematics::expand(&request.kinematics)
            .map_err(|e| PatientError::KinematicsFiles(Box::new(e)))?;
        let options = if request.trials || request.gdi_controls.is_some() {
            ReadOptions::default().with_trial_curves()
        } else {
            ReadOptions::default()
        }
        .with_trial_scores(normative);
        let kin = Kinematics::read_with(&files, &options)
            .map_err(|e| PatientError::Kinematics(Box::new(e)))?;
        let st = match &request.spatiotemporal {
            Some(path) => {
                let t = SpatiotemporalTable::read(path)
                    .map_err(|e| PatientError::Spatiotemporal(Box::new(e)))?;
                Some(t)
            }
            None => None,
        };
        PatientPage::from_tables(request, &table, &kin, st.as_ref(), normative)
    }

    /// [`PatientPage::build`] on tables already read (a cohort made from data frames):
    /// `request`'s paths are only named on the page, the patient's legs, curves and
    /// spatiotemporal means come from `table`, `kin` and `st`. Each trial's curves
    /// are overlaid only when `kin` kept them (`request.trials` needs them).
    pub fn from_tables(
        request: &PatientPageRequest,
        table: &LegsTable,
        kin: &Kinematics,
        st: Option<&SpatiotemporalTable>,
        normative: &NormativeSet,
    ) -> Result<PatientPage, PatientError> {
        let sessions = sessions(request, table)?;
        let gdi = match &request.gdi_controls {
            Some(path) => {
                let controls = GdiControls::read_with_basis(path, request.gdi_basis.as_deref())
                    .map_err(|e| PatientError::Kinematics(Box::new(e)))?;
                let cohort: Vec<Vec<f64>> = kin
                    .legs()
                    .filter_map(|l| l.trial_curves())
                    .flat_map(|ts| ts.iter().filter_map(gait_vector))
                    .collect();
                let model = GdiModel::fit(&controls, &cohort).ok_or_else(|| {
                    PatientError::Kinematics(Box::new(gaitstats::Error::Input {
                        path: path.clone(),
                        row: None,
                        column: None,
                        value: None,
                        reason: "the controls have no spread (every control trial the same)".into(),
                    }))
                })?;
                Some(model)
            }
            None => None,
        };
        let mut visits = Vec::new();
        for (date, condition) in sessions {
            let mut legs = [None, None];
            for (leg, (side, _)) in legs.iter_mut().zip(SIDES) {
                let key = LegKey {
                    patient_id: request.patient.clone(),
                    side,
                    visit_date: date,
                    condition: condition.clone(),
                };
                if let Some(c) = kin.get(&key) {
                    let scores = LegScores::compute(c, normative).map_err(|source| {
                        PatientError::Indices {
                            leg: key.to_string(),
                            source: Box::new(source),
                        }
                    })?;
                    *leg = Some(VisitLeg {
                        curves: c.clone(),
                        scores,
                        gdi: gdi
                            .as_ref()
                            .and_then(|m| c.trial_curves().and_then(|ts| m.leg(ts))),
                        spatiotemporal: st.and_then(|t| t.get(&key)).cloned(),
                    });
                }
            }
            visits.push(PatientVisit {
                date,
                records: table
                    .legs()
                    .iter()
                    .filter(|r| {
                        r.key.patient_id == request.patient
                            && r.key.visit_date == date
                            && r.key.condition == condition
                    })
                    .cloned()
                    .collect(),
                condition,
                legs,
            });
        }
        if visits.iter().all(|v| v.legs.iter().all(Option::is_none)) {
            return Err(PatientError::NoKinematics {
                patient: request.patient.clone(),
                kinematics: request.kinematics.clone(),
            });
        }
        if let Some(path) = &request.spatiotemporal {
            let legs = visits.iter().flat_map(|v| v.legs.iter().flatten());
            if legs.clone().all(|l| l.spatiotemporal.is_none()) {
                return Err(PatientError::NoSpatiotemporal {
                    path: path.clone(),
                    legs: legs.map(|l| l.curves.key().to_string()).collect(),
                });
            }
        }
        Ok(PatientPage {
            patient: request.patient.clone(),
            legs: request.legs.clone(),
            kinematics: request.kinematics.clone(),
            columns: kin.columns().to_vec(),
            normative: normative.clone(),
            spatiotemporal: request.spatiotemporal.clone(),
            trials: request.trials,
            gdi: gdi.map(|m| m.summary().clone()),
            visits,
        })
    }

    /// A note when a session's age lies outside the normative set's stated ages
    /// (`Schwartz et al. 2008, Free speed is of children aged 4–17 years; patient P
    /// was 35 years old at 2024-05-01: …`); `None` when every age is inside, unknown,
    /// or the set states no ages.
    pub fn age_note(&self) -> Option<String> {
        let (lo, hi) = self.normative.age_range_years()?;
        let outside: Vec<String> = self
            .visits
            .iter()
            .filter_map(|v| {
                let age = v.records.iter().find_map(|r| r.age_years)?;
                (age < lo || age > hi).then(|| format!("{age} years at {}", v.name()))
            })
            .collect();
        if outside.is_empty() {
            return None;
        }
        let older = self.visits.iter().any(|v| {
            v.records
                .iter()
                .find_map(|r| r.age_years)
                .is_some_and(|a| a > hi)
        });
        Some(format!(
            "The normal reference ({}) was measured on people aged {lo}–{hi} years; patient {} was {}. \
             The bands and the GVS/GPS compare {} gait with {}: read them with care, or give a normative \
             table of the patient's age (--normative FILE).",
            self.normative.label(),
            self.patient,
            outside.join(", "),
            if older { "this patient's" } else { "a younger patient's" },
            if older { "that of younger people" } else { "that of older people" },
        ))
    }

    /// The patient's diagnosis, from the first row of the first session.
    pub fn diagnosis(&self) -> Option<&str> {
        self.visits
            .first()
            .and_then(|v| v.records.first())
            .and_then(|r| r.diagnosis.as_deref())
    }
}

/// The sessions shown: the patient's (visit, condition) pairs chosen by `request`, in
/// the page's order.
fn sessions(
    request: &PatientPageRequest,
    table: &LegsTable,
) -> Result<Vec<(NaiveDate, Option<String>)>, PatientError> {
    let patient = &request.patient;
    if !request.conditions.is_empty() && !table.has_column("condition") {
        return Err(PatientError::NoConditionColumn {
            path: request.legs.clone(),
            conditions: request.conditions.clone(),
        });
    }
    let records: Vec<&LegRecord> = table
        .legs()
        .iter()
        .filter(|r| &r.key.patient_id == patient)
        .collect();
    if records.is_empty() {
        let mut ids: Vec<&str> = table
            .legs()
            .iter()
            .map(|r| r.key.patient_id.as_str())
            .collect();
        ids.dedup();
        return Err(PatientError::UnknownPatient {
            patient: patient.clone(),
            path: request.legs.clone(),
            patients: ids.len(),
            first: ids.iter().take(5).map(|s| (*s).to_owned()).collect(),
        });
    }
    let mut dates: Vec<NaiveDate> = records.iter().map(|r| r.key.visit_date).collect();
    dates.sort();
    dates.dedup();
    let mut chosen = Vec::new();
    for v in &request.visits {
        let d: NaiveDate = v.trim().parse().map_err(|source| PatientError::VisitDate {
            value: v.clone(),
            source,
        })?;
        if !dates.contains(&d) {
            return Err(PatientError::NoSuchVisit {
                value: v.clone(),
                patient: patient.clone(),
                visits: dates,
            });
        }
        chosen.push(d);
    }
    let mut conditions: Vec<&str> = records
        .iter()
        .filter_map(|r| r.key.condition.as_deref())
        .collect();
    conditions.sort();
    conditions.dedup();
    for c in &request.conditions {
        if !conditions.contains(&c.as_str()) {
            return Err(PatientError::NoSuchCondition {
                condition: c.clone(),
                patient: patient.clone(),
                conditions: conditions.iter().map(|s| (*s).to_owned()).collect(),
            });
        }
    }
    let mut sessions: Vec<(NaiveDate, Option<String>)> = records
        .iter()
        .filter(|r| chosen.is_empty() || chosen.contains(&r.key.visit_date))
        .filter(|r| {
            request.conditions.is_empty()
                || r.key
                    .condition
                    .as_ref()
                    .is_some_and(|c| request.conditions.contains(c))
        })
        .map(|r| (r.key.visit_date, r.key.condition.clone()))
        .collect();
    // By date, then conditions in the order asked (the first is the baseline of the
    // GPS change), else alphabetically.
    let rank = |c: &Option<String>| {
        c.as_ref()
            .and_then(|c| request.conditions.iter().position(|x| x == c))
            .unwrap_or(usize::MAX)
    };
    sessions.sort_by(|a, b| (a.0, rank(&a.1), &a.1).cmp(&(b.0, rank(&b.1), &b.1)));
    sessions.dedup();
    if sessions.is_empty() {
        return Err(PatientError::NoSession {
            patient: patient.clone(),
            visits: request.visits.clone(),
            conditions: request.conditions.clone(),
        });
    }
    Ok(sessions)
}

//! A study's inputs ([`Clinic`]) and its whole report ([`StudyReport`]).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use gaitstats::analysis::{self, AnalysisReport, CurvesConfig, CurvesReport, LegInputs};
use gaitstats::normative::NormativeSet;
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, ReadOptions, SpatiotemporalTable};
use serde::Serialize;
use triceps_sim::claims::{self, ClaimVerdict};
use triceps_sim::{Parameters, RunResult};

use crate::error::{Result, StudyError};
use crate::study::Study;
use crate::summary::{self, ClinicInput, DataNote, SummaryReport};
use crate::table::Table;
use crate::tables;

/// A study's clinical inputs: the legs table, the kinematics and the cohort the
/// study's criteria and groups leave.
#[derive(Debug, Clone)]
pub struct Clinic {
    pub legs: LegsTable,
    pub kinematics: Kinematics,
    pub cohort: Cohort,
    pub criteria: Criteria,
    /// The per-cycle spatiotemporal table, when given ([`Clinic::with_spatiotemporal`]).
    pub spatiotemporal: Option<SpatiotemporalTable>,
    /// The normative set of the analysis' `gps` and `gvs_*` (`None`: the shipped
    /// Schwartz et al. 2008 set at the free speed).
    pub normative: Option<NormativeSet>,
    legs_path: PathBuf,
    kinematics_files: Vec<String>,
}

impl Clinic {
    /// Reads the legs table and the kinematics (files or glob patterns) and applies
    /// the study's criteria and groups. The SD over each leg's trials is not kept (no
    /// cohort output uses it; it would double the memory of a large cohort).
    pub fn load(study: &Study, legs: &Path, kinematics: &[String]) -> Result<Clinic> {
        // The legs table is read on a thread of its own while the kinematics are
        // (it is small; this takes its time off the start of a run). Its error, if
        // any, is reported first, as when the two were read one after the other, and
        // stops the kinematics' read at its next block.
        let failed = Arc::new(AtomicBool::new(false));
        let (table, kin) = std::thread::scope(|scope| {
            let table = scope.spawn(|| {
                let table = LegsTable::read(legs);
                if table.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                table
            });
            let options = ReadOptions::default()
                .without_trial_sd()
                .cancelled_by(Arc::clone(&failed));
            let kin = Kinematics::expand(kinematics)
                .and_then(|files| Kinematics::read_with(&files, &options));
            (table.join().expect("the legs-table thread panicked"), kin)
        });
        Clinic::from_tables(study, table?, kin?, kinematics.to_vec())
    }

    /// The cohort of tables already read.
    pub fn from_tables(
        study: &Study,
        legs: LegsTable,
        kinematics: Kinematics,
        kinematics_files: Vec<String>,
    ) -> Result<Clinic> {
        if !study.conditions().is_empty() && !kinematics.has_condition() {
            return Err(StudyError::study(format!(
                "study `{}` declares conditions ({}) but the kinematics have no `condition` column",
                study.name(),
                study.conditions().join(", ")
            )));
        }
        let cohort =
            Cohort::apply_with(&legs, &kinematics, study.criteria(), &study.cohort_groups())?;
        if !study.conditions().is_empty() {
            let found: BTreeSet<&str> = cohort
                .included()
                .iter()
                .filter_map(|i| i.key.condition.as_deref())
                .collect();
            if let Some(unknown) = found
                .iter()
                .find(|c| !study.conditions().iter().any(|s| s == *c))
            {
                return Err(StudyError::study(format!(
                    "the data have condition `{unknown}`, which study `{}` does not declare (conditions: {})",
                    study.name(),
                    study.conditions().join(", ")
                )));
            }
        }
        Ok(Clinic {
            legs_path: legs.path().to_path_buf(),
            legs,
            kinematics,
            cohort,
            criteria: study.criteria().clone(),
            spatiotemporal: None,
            normative: None,
            kinematics_files,
        })
    }

    /// Reads the per-cycle spatiotemporal table at `path` and joins it to the legs:
    /// a row whose leg is not in the legs table, or a `condition` column in one table
    /// and not the other, is an error naming the file and row.
    pub fn with_spatiotemporal(mut self, path: &Path) -> Result<Clinic> {
        let table = SpatiotemporalTable::read(path)?;
        table.check_legs(&self.legs)?;
        self.spatiotemporal = Some(table);
        Ok(self)
    }

    /// What the analysis' leg-level parameters are computed from.
    pub fn leg_inputs(&self) -> LegInputs<'_> {
        LegInputs {
            normative: self.normative.as_ref(),
            spatiotemporal: self.spatiotemporal.as_ref(),
        }
    }

    /// The legs file read.
    pub fn legs_path(&self) -> &Path {
        &self.legs_path
    }

    /// The kinematics files or patterns given.
    pub fn kinematics_files(&self) -> &[String] {
        &self.kinematics_files
    }

    /// The groups with at least one included leg.
    pub fn groups_present(&self) -> Vec<String> {
        let set: BTreeSet<&str> = self
            .cohort
            .included()
            .iter()
            .map(|i| i.group.as_str())
            .collect();
        set.into_iter().map(str::to_owned).collect()
    }

    /// Error unless `group` has included legs ([`StudyError::EmptyGroup`]).
    pub fn require_group(&self, group: &str) -> Result<()> {
        let present = self.groups_present();
        if present.iter().any(|g| g == group) {
            Ok(())
        } else {
            Err(StudyError::EmptyGroup {
                group: group.to_owned(),
                present,
            })
        }
    }

    /// The study's analysis of this cohort.
    pub fn analyze(&self, study: &Study) -> Result<AnalysisReport> {
        Ok(analysis::run_with(
            &self.cohort,
            &self.kinematics,
            &self.legs,
            study.analysis_config(),
            self.leg_inputs(),
        )?)
    }

    /// The curves of `config` (with its paired designs, if any); both groups must
    /// have legs.
    pub fn curves(&self, config: &CurvesConfig) -> Result<CurvesReport> {
        self.require_group(&config.group_a)?;
        self.require_group(&config.group_b)?;
        Ok(analysis::curves_with_legs(
            &self.cohort,
            &self.kinematics,
            &self.legs,
            config,
        )?)
    }

    /// What the summary reads of this clinic.
    pub fn summary_input(&self, data: DataNote) -> ClinicInput<'_> {
        ClinicInput {
            cohort: &self.cohort,
            kinematics: &self.kinematics,
            legs: &self.legs,
            data,
        }
    }
}

/// The study as the report names it.
#[derive(Debug, Clone, Serialize)]
pub struct StudyInfo {
    pub name: String,
    pub description: Option<String>,
    pub file: Option<String>,
    pub groups: Vec<String>,
    pub conditions: Vec<String>,
    pub criteria_preset: &'static str,
    pub criteria: Criteria,
}

impl StudyInfo {
    /// The study's identity and settings.
    pub fn of(study: &Study) -> StudyInfo {
        StudyInfo {
            name: study.name().to_owned(),
            description: study.description().map(str::to_owned),
            file: study.path().map(|p| p.display().to_string()),
            groups: study.group_names(),
            conditions: study.conditions().to_vec(),
            criteria_preset: study.preset().name(),
            criteria: study.criteria().clone(),
        }
    }
}

/// The model's part of a report.
#[derive(Debug, Clone, Serialize)]
pub struct ModelSection {
    pub posture_set: String,
    pub parameters: Parameters,
    pub runs: Vec<RunResult>,
    /// The paper's claims against these runs (empty when the runs lack a posture a
    /// claim needs; `claims_reason` says which).
    pub claims: Vec<ClaimVerdict>,
    pub claims_reason: Option<String>,
}

impl ModelSection {
    /// The runs with the paper's claims evaluated on them (`triceps_sim::claims`).
    pub fn new(posture_set: &str, parameters: Parameters, runs: Vec<RunResult>) -> ModelSection {
        let mut postures: Vec<String> = Vec::new();
        for r in &runs {
            if !postures.contains(&r.posture) {
                postures.push(r.posture.clone());
            }
        }
        let (claims, claims_reason) = match claims::evaluate(&runs, &postures) {
            Ok(c) => (c, None),
            Err(e) => (Vec::new(), Some(e.to_string())),
        };
        ModelSection {
            posture_set: posture_set.to_owned(),
            parameters,
            runs,
            claims,
            claims_reason,
        }
    }
}

/// A study's whole report: one serde value, one set of tables.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    pub study: StudyInfo,
    pub data: DataNote,
    pub analysis: AnalysisReport,
    pub curves: Option<CurvesReport>,
    pub model: Option<ModelSection>,
    pub summary: Option<SummaryReport>,
}

impl StudyReport {
    /// Analysis, curves of the first two groups (when the study has two), and, given
    /// the model's runs, the claims and the summary.
    pub fn build(
        study: &Study,
        clinic: &Clinic,
        data: DataNote,
        curves: Option<&CurvesConfig>,
        model: Option<ModelSection>,
    ) -> Result<StudyReport> {
        let analysis = clinic.analyze(study)?;
        let curves = curves.map(|c| clinic.curves(c)).transpose()?;
        let summary = match &model {
            Some(m) => Some(summary::assemble(
                study,
                clinic.summary_input(data.clone()),
                &m.posture_set,
                m.parameters.clone(),
                &m.runs,
            )?),
            None => None,
        };
        Ok(StudyReport {
            study: StudyInfo::of(study),
            data,
            analysis,
            curves,
            model,
            summary,
        })
    }

    /// Every section's tables, in report order.
    pub fn tables(&self) -> Vec<Table> {
        let mut out = tables::cohort_tables(&self.analysis.cohort);
        out.extend(tables::analysis_tables(&self.analysis));
        if let Some(c) = &self.curves {
            out.push(tables::curves_table(c));
            out.extend(tables::curve_designs_tables(c));
            out.push(tables::toe_off_table(c));
        }
        if let Some(m) = &self.model {
            out.push(tables::model_table(&m.runs));
            if !m.claims.is_empty() {
                out.push(tables::claims_table(&m.claims));
            }
        }
        if let Some(s) = &self.summary {
            out.extend(tables::summary_tables(s));
        }
        out
    }
}

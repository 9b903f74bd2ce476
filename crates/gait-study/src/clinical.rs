//! A study's clinical data ([`ClinicalData`]): the legs table, the kinematics and
//! the cohort the study's criteria and groups leave, with the analyses run on them.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use gaitstats::analysis::{self, AnalysisReport, CurvesConfig, CurvesReport, LegInputs};
use gaitstats::gdi::GdiControls;
use gaitstats::normative::NormativeSet;
use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, ReadOptions, SpatiotemporalTable};

use crate::error::{Result, StudyError};
use crate::study::Study;
use crate::summary::{ClinicInput, DataNote};

/// A study's clinical inputs: the legs table, the kinematics and the cohort the
/// study's criteria and groups leave.
#[derive(Debug, Clone)]
pub struct ClinicalData {
    /// The legs table read.
    pub legs: LegsTable,
    /// The kinematics read (one mean curve per leg and variable).
    pub kinematics: Kinematics,
    /// The cohort: every leg with its group, or the criterion that removed it.
    pub cohort: Cohort,
    /// The criteria the cohort was formed with.
    pub criteria: Criteria,
    /// The per-cycle spatiotemporal table, when given ([`ClinicalData::with_spatiotemporal`]).
    pub spatiotemporal: Option<SpatiotemporalTable>,
    /// The normative set of the analysis' `gps` and `gvs_*` (`None`: the shipped
    /// Schwartz et al. 2008 set at the free speed).
    pub normative: Option<NormativeSet>,
    /// The GDI's typically developing controls, when the study names them
    /// (`[indices] gdi_controls`, `--gdi-controls`).
    pub gdi_controls: Option<GdiControls>,
    legs_path: PathBuf,
    kinematics_files: Vec<String>,
}

impl ClinicalData {
    /// Reads the legs table and the kinematics (files or glob patterns) and applies
    /// the study's criteria and groups. The SD over each leg's trials is not kept (no
    /// cohort output uses it; it would double the memory of a large cohort).
    pub fn load(study: &Study, legs: &Path, kinematics: &[String]) -> Result<ClinicalData> {
        ClinicalData::load_scored(study, legs, kinematics, None)
    }

    /// [`ClinicalData::load`] with each gait cycle scored against `normative` as the
    /// kinematics are read (the per-cycle GVS and GPS of `params`, the analysis and the
    /// figures; `None`: against the shipped set at its default speed).
    pub fn load_scored(
        study: &Study,
        legs: &Path,
        kinematics: &[String],
        normative: Option<&NormativeSet>,
    ) -> Result<ClinicalData> {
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
            let mut options = ReadOptions::default()
                .without_trial_sd()
                .cancelled_by(Arc::clone(&failed));
            // Each trial's curves only when the study measures per trial or scores
            // the GDI (they grow the memory with the number of trials).
            if study.needs_trial_curves() {
                options = options.with_trial_curves();
            }
            let options = match normative {
                Some(set) => options.with_trial_scores(set),
                None => options,
            };
            let kin = Kinematics::expand(kinematics)
                .and_then(|files| Kinematics::read_with(&files, &options));
            (table.join().expect("the legs-table thread panicked"), kin)
        });
        let mut clinic = ClinicalData::from_tables(study, table?, kin?, kinematics.to_vec())?;
        if let Some(path) = study.gdi_controls() {
            clinic.gdi_controls = Some(GdiControls::read(path).map_err(|e| {
                StudyError::study(format!("the GDI controls {}: {e}", path.display()))
            })?);
        }
        Ok(clinic)
    }

    /// The cohort of tables already read.
    pub fn from_tables(
        study: &Study,
        legs: LegsTable,
        kinematics: Kinematics,
        kinematics_files: Vec<String>,
    ) -> Result<ClinicalData> {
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
        Ok(ClinicalData {
            legs_path: legs.path().to_path_buf(),
            legs,
            kinematics,
            cohort,
            criteria: study.criteria().clone(),
            spatiotemporal: None,
            normative: None,
            gdi_controls: None,
            kinematics_files,
        })
    }

    /// Reads the per-cycle spatiotemporal table at `path` and joins it to the legs:
    /// a row whose leg is not in the legs table, or a `condition` column in one table
    /// and not the other, is an error naming the file and row.
    pub fn with_spatiotemporal(mut self, path: &Path) -> Result<ClinicalData> {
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
            gdi_controls: self.gdi_controls.as_ref(),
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

    /// The curves of `config` (with its paired designs, if any); both groups compared
    /// must have legs.
    pub fn curves(&self, config: &CurvesConfig) -> Result<CurvesReport> {
        if config.between_groups {
            self.require_group(&config.group_a)?;
            self.require_group(&config.group_b)?;
        }
        Ok(analysis::curves_with_inputs(
            &self.cohort,
            &self.kinematics,
            &self.legs,
            config,
            self.leg_inputs(),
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

//! A study's clinical data ([`ClinicalData`]): the legs table, the kinematics and
//! the cohort the study's criteria and groups leave, with the analyses run on them.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use gaitstats::analysis::{self, AnalysisReport, CurvesConfig, CurvesReport, LegInputs};
use gaitstats::gdi::{GdiBasis, GdiControls};
use gaitstats::normative::NormativeSet;
use gaitstats::{
    Cohort, Criteria, Kinematics, LegsTable, ReadOptions, Source, SpatiotemporalTable,
};

use crate::error::{Result, StudyError};
use crate::study::Study;
use crate::summary::{ClinicInput, DataNote};

/// The GDI's controls (and a lab's basis file, used instead of the fitted basis),
/// when `controls` names them: a basis without controls is an error (the controls'
/// features give the mean and spread every score is measured against).
pub fn read_gdi(controls: Option<&Path>, basis: Option<&Path>) -> Result<Option<GdiControls>> {
    match (controls, basis) {
        (Some(path), basis) => {
            let controls = GdiControls::read(path).map_err(|e| {
                StudyError::study(format!("the GDI controls {}: {e}", path.display()))
            })?;
            Ok(Some(match basis {
                Some(b) => controls.with_basis(GdiBasis::read(b)?),
                None => controls,
            }))
        }
        (None, Some(b)) => Err(StudyError::study(format!(
            "the GDI basis {} needs the controls it scores against: give the controls too (--gdi-controls FILE, or gdi_controls under [indices])",
            b.display()
        ))),
        (None, None) => Ok(None),
    }
}

/// What [`ClinicalData::read`] keeps beyond what the study needs.
#[derive(Debug, Clone, Default)]
pub struct ReadChoices {
    /// Keep the SD over each leg's trials (the patient page draws it; it doubles the
    /// kinematics' memory).
    pub trial_sd: bool,
    /// Keep each trial's curves whatever the study measures: a caller that analyses
    /// the loaded cohort again with other parameters (the Python `Cohort`) needs
    /// them for a per-trial measure (`knee_flexion@swing:max`) or the GDI asked later.
    pub trial_curves: bool,
    /// Score each cycle against this set as it is read (`None`: the shipped set at
    /// its default speed).
    pub normative: Option<NormativeSet>,
    /// A stop request: the kinematics' read stops at its next block once it is set
    /// (a legs-table error sets it too, to stop the read).
    pub cancel: Option<Arc<AtomicBool>>,
}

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
        let files = match Kinematics::expand(kinematics) {
            Ok(files) => files,
            Err(e) => {
                // The legs table's error, if any, is reported first.
                LegsTable::read(legs)?;
                return Err(e.into());
            }
        };
        let sources: Vec<Source<'_>> = files.iter().map(|p| Source::Path(p)).collect();
        let choices = ReadChoices {
            normative: normative.cloned(),
            ..ReadChoices::default()
        };
        ClinicalData::read(
            study,
            Source::Path(legs),
            &sources,
            kinematics.to_vec(),
            &choices,
        )
    }

    /// Reads the legs table and the kinematics from files or bytes ([`Source`]: a
    /// DataFrame written as its file) and applies the study's criteria and groups;
    /// the kinematics with each trial's curves when the study measures per trial or
    /// scores the GDI (or `choices` asks for them), each cycle scored against
    /// `choices.normative`; the study's GDI controls (and the lab's basis) read.
    /// `kinematics_files` names the kinematics in reports.
    pub fn read(
        study: &Study,
        legs: Source<'_>,
        kinematics: &[Source<'_>],
        kinematics_files: Vec<String>,
        choices: &ReadChoices,
    ) -> Result<ClinicalData> {
        // The legs table is read on a thread of its own while the kinematics are
        // (it is small; this takes its time off the start of a run). Its error, if
        // any, is reported first, as when the two were read one after the other, and
        // stops the kinematics' read at its next block.
        let failed = choices
            .cancel
            .clone()
            .unwrap_or_else(|| Arc::new(AtomicBool::new(false)));
        let (table, kin) = std::thread::scope(|scope| {
            let table = scope.spawn(|| {
                let table = LegsTable::read_source(legs);
                if table.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                table
            });
            let mut options = ReadOptions::default().cancelled_by(Arc::clone(&failed));
            if !choices.trial_sd {
                options = options.without_trial_sd();
            }
            // Each trial's curves only when the study measures per trial or scores
            // the GDI (they grow the memory with the number of trials).
            if choices.trial_curves || study.needs_trial_curves() {
                options = options.with_trial_curves();
            }
            let options = match &choices.normative {
                Some(set) => options.with_trial_scores(set),
                None => options,
            };
            let kin = Kinematics::read_sources(kinematics, &options);
            (table.join().expect("the legs-table thread panicked"), kin)
        });
        let mut clinic = ClinicalData::from_tables(study, table?, kin?, kinematics_files)?;
        clinic.gdi_controls = read_gdi(study.gdi_controls(), study.gdi_basis())?;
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
    pub fn with_spatiotemporal(self, path: &Path) -> Result<ClinicalData> {
        self.with_spatiotemporal_source(Source::Path(path))
    }

    /// [`with_spatiotemporal`](Self::with_spatiotemporal) from a file or from bytes
    /// ([`Source`]: a DataFrame given from Python as the bytes of its table file).
    pub fn with_spatiotemporal_source(mut self, source: Source<'_>) -> Result<ClinicalData> {
        let table = SpatiotemporalTable::read_source(source)?;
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
        self.analyze_with_gdi(study, None)
    }

    /// [`ClinicalData::analyze`] with the GDI scored against `gdi` instead of the
    /// cohort's controls (`None`: the cohort's), for a caller that keeps one cohort
    /// and varies the controls (the Python `Cohort.analyze(gdi_controls=…)`).
    pub fn analyze_with_gdi(
        &self,
        study: &Study,
        gdi: Option<&GdiControls>,
    ) -> Result<AnalysisReport> {
        let mut inputs = self.leg_inputs();
        if gdi.is_some() {
            inputs.gdi_controls = gdi;
        }
        Ok(analysis::run_with(
            &self.cohort,
            &self.kinematics,
            &self.legs,
            study.analysis_config(),
            inputs,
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

//! The study report from a loaded study and its data, in the one call both front-ends
//! make (`gaitkit report` and Python's `Cohort.report()`): the curves the study asks,
//! the model's runs when it asks for the model (every posture of the set × muscle
//! condition, on one side), the analysis and summary (`StudyReport`), the sensitivity
//! study beside the summary when one is given, and the page (`ReportPage`).

use std::path::Path;

use gait_study::summary::{DataNote, ModelUncertainty};
use gait_study::{ClinicalData, CurvesOptions, Naming, Study, StudyReport};
use gaitstats::normative::NormativeSet;
use triceps_sim::{Model, Muscle, Parameters, PostureSet, Side};

use super::{ReportPage, SensitivitySection};
use crate::figures::curves::Signs;
use crate::sensitivity::beside_tables;
use crate::PagesError;

/// What a study's report is made of besides the study and its data.
#[derive(Debug, Clone, Copy)]
pub struct ReportRequest<'a> {
    /// The program's version, as the page's first line names it.
    pub version: &'a str,
    /// The study.
    pub study: &'a Study,
    /// Its legs, kinematics and cohort.
    pub clinic: &'a ClinicalData,
    /// Which inputs were read.
    pub data: &'a DataNote,
    /// ` — <note>` appended to every table's title, or empty.
    pub title_suffix: &'a str,
    /// The normal band behind the curves.
    pub normal: &'a NormativeSet,
    /// The orientation the curves are drawn in.
    pub signs: Signs,
    /// The curves' α and method (in the study's unit: [`CurvesOptions::study_configs`]).
    pub curves: &'a CurvesOptions,
    /// How the curve settings are named in errors (flags or keywords).
    pub naming: Naming,
    /// The model's posture set (used only when the study asks for the model).
    pub posture_set: &'a PostureSet,
    /// The leg the model runs on.
    pub side: Side,
    /// A sensitivity study (`gaitkit sensitivity --format json`) to put beside the
    /// summary: its file.
    pub sensitivity: Option<&'a Path>,
}

impl ReportRequest<'_> {
    /// How many steps [`ReportRequest::html`] reports: one per model run (when the
    /// study asks for the model), then the analysis and the figures.
    pub fn steps(&self) -> u64 {
        let runs = if self.study.includes_model() {
            self.posture_set.postures.len() * Muscle::ALL.len()
        } else {
            0
        };
        runs as u64 + 2
    }

    /// The report page. `progress` is called as each step starts, with its name
    /// (`model: <posture> × <muscle>`, `analysis, curves, summary`, `figures`); when
    /// it returns false the report stops with [`PagesError::Cancelled`].
    pub fn html(&self, progress: &mut dyn FnMut(&str) -> bool) -> Result<String, PagesError> {
        let study = self.study;
        let with_model = study.includes_model();
        if self.sensitivity.is_some() && !with_model {
            return Err(PagesError::SensitivityWithoutModel {
                study: study.name().to_owned(),
            });
        }
        let mut step = |name: &str| {
            if progress(name) {
                Ok(())
            } else {
                Err(PagesError::Cancelled)
            }
        };
        let curves = self.curves.study_configs(study, self.naming)?;
        let (model, runs) = if with_model {
            let sim = Model::new(Parameters::default())?;
            let mut runs = Vec::new();
            for m in Muscle::ALL {
                for p in &self.posture_set.postures {
                    step(&format!("model: {} × {}", p.name, m.name()))?;
                    runs.push(
                        sim.run(p, m, self.side)
                            .map_err(|source| PagesError::ModelRun {
                                posture: p.name.clone(),
                                muscle: m.name().to_owned(),
                                source,
                            })?,
                    );
                }
            }
            (Some(sim), runs)
        } else {
            (None, Vec::new())
        };
        step("analysis, curves, summary")?;
        let data = self.data.clone();
        let mut report = match &model {
            Some(m) => StudyReport::with_model_runs(
                study,
                self.clinic,
                data,
                &curves,
                m,
                self.posture_set,
                runs.clone(),
            ),
            None => StudyReport::build(study, self.clinic, data, &curves, None),
        }
        .map_err(PagesError::Report)?;
        step("figures")?;
        let sensitivity = match (self.sensitivity, report.summary.as_mut()) {
            (Some(path), Some(sum)) => {
                let file = triceps_sim::sensitivity::Report::read(path)?;
                let beside = sum.beside(path, &file)?;
                sum.set_uncertainty(&ModelUncertainty::new(&beside, &file));
                let tables = beside_tables(&beside);
                Some(SensitivitySection::new(&file, &beside, tables))
            }
            _ => None,
        };
        ReportPage {
            version: self.version,
            study,
            clinic: self.clinic,
            report: &report,
            title_suffix: self.title_suffix,
            normal: self.normal,
            signs: self.signs,
            model: model.as_ref(),
            runs: &runs,
            sensitivity: sensitivity.as_ref(),
        }
        .html()
    }
}

//! A study's whole report ([`StudyReport`]): the study, the analysis of its
//! [`ClinicalData`], curves, model runs and the summary.

use gaitstats::analysis::{AnalysisReport, CurvesConfig, CurvesReport};
use gaitstats::Criteria;
use serde::Serialize;
use triceps_sim::claims::{self, ClaimVerdict};
use triceps_sim::{Model, Muscle, Parameters, PostureSet, RunResult, Side};

use crate::clinical::ClinicalData;
use crate::error::Result;
use crate::study::Study;
use crate::summary::{self, DataNote, SummaryReport};
use crate::table_model::Table;
use crate::tables;

/// The study as the report names it.
#[derive(Debug, Clone, Serialize)]
pub struct StudyInfo {
    /// The study's name.
    pub name: String,
    /// What the study is, in one line.
    pub description: Option<String>,
    /// The study file (null when built in).
    pub file: Option<String>,
    /// The study's groups, in order.
    pub groups: Vec<String>,
    /// The conditions the study declares.
    pub conditions: Vec<String>,
    /// The criteria preset the study started from.
    pub criteria_preset: &'static str,
    /// The criteria in force.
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
    /// The posture set the runs used.
    pub posture_set: String,
    /// The model's parameters.
    pub parameters: Parameters,
    /// Every run: posture × muscle condition × side.
    pub runs: Vec<RunResult>,
    /// The paper's claims against these runs (empty when the runs lack a posture a
    /// claim needs; `claims_reason` says which).
    pub claims: Vec<ClaimVerdict>,
    /// Why the claims were not evaluated (null when they were).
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

/// The curves of each of `configs` (`CurvesOptions::configs`: what the study asks
/// over the cycle), in order.
pub fn study_curves(clinic: &ClinicalData, configs: &[CurvesConfig]) -> Result<Vec<CurvesReport>> {
    configs.iter().map(|c| clinic.curves(c)).collect()
}

/// A study's whole report: one serde value, one set of tables.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    /// The study's identity and settings.
    pub study: StudyInfo,
    /// Which inputs were read.
    pub data: DataNote,
    /// The study's analysis.
    pub analysis: AnalysisReport,
    /// The curves the study asks: one comparison per pair of groups it compares, the
    /// study's paired designs on the first (empty when none was asked).
    pub curves: Vec<CurvesReport>,
    /// The model's runs and claims (null without a model run).
    pub model: Option<ModelSection>,
    /// The model beside the clinic (null without a model run).
    pub summary: Option<SummaryReport>,
}

impl StudyReport {
    /// Analysis, the curves of each of `curves` (`CurvesOptions::configs`: what the
    /// study asks over the cycle), and, given the model's runs, the claims and the
    /// summary.
    pub fn build(
        study: &Study,
        clinic: &ClinicalData,
        data: DataNote,
        curves: &[CurvesConfig],
        model: Option<ModelSection>,
    ) -> Result<StudyReport> {
        let analysis = clinic.analyze(study)?;
        let curves = study_curves(clinic, curves)?;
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

    /// [`StudyReport::build`] with `model`'s `runs` of one leg (every posture of `set`
    /// × muscle condition): the model section holds `runs`; the summary reads
    /// right-leg runs, since its verdicts are stated for the right leg, so when any run
    /// is of the left leg `model` sweeps `set` on the right leg for it.
    pub fn with_model_runs(
        study: &Study,
        clinic: &ClinicalData,
        data: DataNote,
        curves: &[CurvesConfig],
        model: &Model,
        set: &PostureSet,
        runs: Vec<RunResult>,
    ) -> Result<StudyReport> {
        let parameters = model.parameters().clone();
        let all_right = runs.iter().all(|r| r.side == Side::Right);
        let summary_runs = if all_right {
            runs.clone()
        } else {
            model.sweep(set, &Muscle::ALL, Side::Right)?
        };
        let mut report = StudyReport::build(
            study,
            clinic,
            data,
            curves,
            Some(ModelSection::new(
                &set.name,
                parameters.clone(),
                summary_runs,
            )),
        )?;
        if !all_right {
            report.model = Some(ModelSection::new(&set.name, parameters, runs));
        }
        Ok(report)
    }

    /// Every section's tables, in report order.
    pub fn tables(&self) -> Vec<Table> {
        let mut out = tables::cohort_tables(&self.analysis.cohort);
        out.extend(tables::analysis_tables(&self.analysis));
        for c in &self.curves {
            if c.group_a.is_some() {
                out.push(tables::curves_table(c));
            }
            out.extend(tables::curve_designs_tables(c));
            if c.group_a.is_some() {
                out.push(tables::toe_off_table(c));
            }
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

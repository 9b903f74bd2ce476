//! Per-leg parameters: each variable (paper signs) measured over each window: the mean
//! on the leg's trial-averaged curve, or another measure ([`crate::measure`]) on each
//! trial, averaged over the leg's trials.

use serde::Serialize;

use crate::cohort::Cohort;
use crate::error::Result;
use crate::gdi::{GdiControls, GdiModel, GdiSummary};
use crate::indices::LegScores;
use crate::ingest::kinematics::{Kinematics, LegCurves, GRID_LEN};
use crate::ingest::spatiotemporal::{LegSpatiotemporal, SpatiotemporalTable};
use crate::leg::LegKey;
use crate::normative::NormativeSet;
use crate::variable::Parameter;
use crate::window::Window;

/// A windowed parameter's trial-averaged curve in the paper's signs, NaN where missing
/// (all NaN for a leg-level parameter, which has no curve).
pub fn curve(curves: &LegCurves, parameter: Parameter) -> [f64; GRID_LEN] {
    let Some((column, sign)) = parameter.curve_source() else {
        return [f64::NAN; GRID_LEN];
    };
    let mut out = *curves.column(column);
    for v in &mut out {
        *v *= sign;
    }
    out
}

/// One included leg's parameters.
#[derive(Debug, Clone, Serialize)]
pub struct LegParams {
    /// The leg.
    pub key: LegKey,
    /// Its group.
    pub group: String,
    /// Trials averaged.
    pub trials: usize,
    /// Mean toe-off, % of cycle.
    pub foot_off_pct: f64,
    /// `values[p * windows + w]`: parameter `p`, window `w`; `None` when the window
    /// holds a missing sample (empty kinetics) or the column is absent.
    values: Vec<Option<f64>>,
    /// GVS and GPS against the normative set, once [`ParamTable::with_gait_indices`]
    /// has computed them.
    pub scores: Option<LegScores>,
    /// The leg's Gait Deviation Index (the mean over its trials), once
    /// [`ParamTable::with_gdi`] has computed it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gdi: Option<f64>,
    /// The leg's spatiotemporal means, once [`ParamTable::with_spatiotemporal`] has
    /// joined a table (`None` also for a leg the table lacks).
    #[serde(skip)]
    pub spatiotemporal: Option<LegSpatiotemporal>,
}

/// Where a parameter over a window is in a [`ParamTable`] ([`ParamTable::locate`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueAt {
    /// A windowed parameter: its column in each leg's values.
    Column(usize),
    /// A leg-level parameter (GPS, GVS, a spatiotemporal mean).
    LegLevel(Parameter),
    /// Not in the table.
    Absent,
}

/// The parameter table of the included legs.
#[derive(Debug, Clone, Serialize)]
pub struct ParamTable {
    parameters: Vec<Parameter>,
    windows: Vec<Window>,
    legs: Vec<LegParams>,
    /// The normative set of the scores ([`NormativeSet::label`]).
    normative: Option<String>,
    /// The spatiotemporal parameters joined ([`ParamTable::with_spatiotemporal`]).
    #[serde(skip)]
    spatiotemporal: Vec<crate::variable::Spatiotemporal>,
    /// Whether every leg's trial curves were kept.
    #[serde(skip)]
    trial_curves: bool,
    /// The GDI's controls, once [`ParamTable::with_gdi`] has scored the legs.
    #[serde(skip_serializing_if = "Option::is_none")]
    gdi: Option<GdiSummary>,
}

impl ParamTable {
    /// Every parameter over every window for each included leg (cohort order).
    pub fn compute(cohort: &Cohort, kinematics: &Kinematics, windows: &[Window]) -> ParamTable {
        let parameters: Vec<Parameter> = Parameter::windowed()
            .filter(|p| {
                p.curve_source()
                    .is_some_and(|(c, _)| kinematics.columns().contains(&c))
            })
            .collect();
        let leg = |inc: &crate::cohort::Included| {
            let c = kinematics.get(&inc.key)?;
            let mut values = Vec::with_capacity(parameters.len() * windows.len());
            for p in &parameters {
                let y = curve(c, *p);
                for w in windows {
                    values.push(if w.measure().per_trial() {
                        c.trial_curves()
                            .and_then(|t| w.measure().over_trials(*p, w, t))
                    } else {
                        w.mean(&y, c.foot_off_pct())
                    });
                }
            }
            Some(LegParams {
                key: inc.key.clone(),
                group: inc.group.clone(),
                trials: c.trials(),
                foot_off_pct: c.foot_off_pct(),
                values,
                scores: None,
                gdi: None,
                spatiotemporal: None,
            })
        };
        // Legs are independent: shared out by work stealing (a core slowed by a busy
        // neighbour takes fewer), collected in cohort order.
        let included = cohort.included();
        let legs: Vec<LegParams> = if included.len() < 1024 {
            included.iter().filter_map(leg).collect()
        } else {
            use rayon::prelude::*;
            included
                .par_iter()
                .with_min_len(256)
                .filter_map(leg)
                .collect()
        };
        ParamTable {
            parameters,
            windows: windows.to_vec(),
            legs,
            normative: None,
            spatiotemporal: Vec::new(),
            trial_curves: kinematics.legs().all(|l| l.trial_curves().is_some()),
            gdi: None,
        }
    }

    /// Whether every leg's trials were kept (the per-trial measures need them).
    pub fn has_trial_curves(&self) -> bool {
        self.trial_curves
    }

    /// The column name of `parameter` over `window`: `<parameter>_<window>_<unit>`,
    /// with the measure before the unit when it is not the window's default
    /// (`knee_flexion_swing_max_deg`, `knee_flexion_swing_argmax_pct`,
    /// `knee_flexion_foot_off_deg`).
    pub fn column_name(parameter: Parameter, window: &Window) -> String {
        let m = window.measure();
        if m == window.default_measure() {
            format!(
                "{}_{}_{}",
                parameter.name(),
                window.name(),
                m.unit_tag(parameter)
            )
        } else {
            format!(
                "{}_{}_{}_{}",
                parameter.name(),
                window.name(),
                m.name(),
                m.unit_tag(parameter)
            )
        }
    }

    /// Joins each leg's spatiotemporal means (the mean over its cycles) from `table`;
    /// a leg the table lacks has none (missing, never an error: the table may cover
    /// some sessions only).
    pub fn with_spatiotemporal(mut self, table: &SpatiotemporalTable) -> ParamTable {
        for leg in &mut self.legs {
            leg.spatiotemporal = table.get(&leg.key).cloned();
        }
        self.spatiotemporal = table.columns().to_vec();
        self
    }

    /// The spatiotemporal parameters joined (empty: none).
    pub fn spatiotemporal(&self) -> &[crate::variable::Spatiotemporal] {
        &self.spatiotemporal
    }

    /// Adds each leg's Gait Variable Scores and Gait Profile Score against `set`
    /// ([`crate::indices`]). A variable the set lacks is an error naming it.
    pub fn with_gait_indices(
        mut self,
        kinematics: &Kinematics,
        set: &NormativeSet,
    ) -> Result<ParamTable> {
        for leg in &mut self.legs {
            if let Some(c) = kinematics.get(&leg.key) {
                leg.scores = Some(LegScores::compute(c, set)?);
            }
        }
        self.normative = Some(set.label());
        Ok(self)
    }

    /// Adds each leg's Gait Deviation Index against `controls` ([`crate::gdi`]): the
    /// feature basis from the controls' trials and every trial of the table's legs.
    /// The kinematics must have been read with each trial's curves.
    pub fn with_gdi(
        mut self,
        kinematics: &Kinematics,
        controls: &GdiControls,
    ) -> Result<ParamTable> {
        let trials = |leg: &LegParams| kinematics.get(&leg.key).map(|c| c.trial_curves());
        if self.legs.iter().any(|l| matches!(trials(l), Some(None))) {
            return Err(crate::Error::file(
                controls.path(),
                "the cohort's kinematics were read without each trial's curves (the GDI is computed per trial)",
            ));
        }
        let cohort: Vec<Vec<f64>> = self
            .legs
            .iter()
            .filter_map(|l| trials(l).flatten())
            .flat_map(|ts| ts.iter().filter_map(crate::gdi::gait_vector))
            .collect();
        let model = GdiModel::fit(controls, &cohort).ok_or_else(|| {
            crate::Error::file(
                controls.path(),
                "the controls have no spread (every control trial the same)",
            )
        })?;
        for leg in &mut self.legs {
            leg.gdi = kinematics
                .get(&leg.key)
                .and_then(|c| c.trial_curves())
                .and_then(|ts| model.leg(ts));
        }
        self.gdi = Some(model.summary().clone());
        Ok(self)
    }

    /// What the GDI was computed from, when it was ([`ParamTable::with_gdi`]).
    pub fn gdi(&self) -> Option<&GdiSummary> {
        self.gdi.as_ref()
    }

    /// The normative set of the scores, when they were computed.
    pub fn normative(&self) -> Option<&str> {
        self.normative.as_deref()
    }

    /// The parameters computed (those whose input column exists), in order.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// The windows the parameters are computed over.
    pub fn windows(&self) -> &[Window] {
        &self.windows
    }

    /// Every included leg's parameters, in the cohort's order.
    pub fn legs(&self) -> &[LegParams] {
        &self.legs
    }

    /// Column names `<parameter>_<window>_<unit>` of the value columns, in the order of
    /// [`ParamTable::row_values`].
    pub fn value_columns(&self) -> Vec<(Parameter, &Window)> {
        self.parameters
            .iter()
            .flat_map(|p| self.windows.iter().map(move |w| (*p, w)))
            .collect()
    }

    /// One leg's values in the order of [`ParamTable::value_columns`].
    pub fn row_values<'a>(&self, leg: &'a LegParams) -> &'a [Option<f64>] {
        &leg.values
    }

    /// A leg's value of `parameter` over the window whose key ([`Window::key`]:
    /// `stance`, `swing:max`) is `window` (a leg-level
    /// parameter ignores the window: its GPS or GVS once computed, its spatiotemporal
    /// mean once joined).
    pub fn value(&self, leg: &LegParams, parameter: Parameter, window: &str) -> Option<f64> {
        self.value_at(leg, self.locate(parameter, window))
    }

    /// Where [`ParamTable::value`] finds `parameter` over the window named `window`,
    /// found once for reading many legs with [`ParamTable::value_at`].
    pub fn locate(&self, parameter: Parameter, window: &str) -> ValueAt {
        if parameter.is_leg_level() {
            return ValueAt::LegLevel(parameter);
        }
        let p = self.parameters.iter().position(|x| *x == parameter);
        let w = self.windows.iter().position(|x| x.key() == window);
        match (p, w) {
            (Some(p), Some(w)) => ValueAt::Column(p * self.windows.len() + w),
            _ => ValueAt::Absent,
        }
    }

    /// A leg's value at a place [`ParamTable::locate`] found.
    #[inline]
    pub fn value_at(&self, leg: &LegParams, at: ValueAt) -> Option<f64> {
        match at {
            ValueAt::Column(i) => leg.values[i],
            ValueAt::LegLevel(Parameter::Gps) => leg.scores.as_ref()?.gps(),
            ValueAt::LegLevel(Parameter::Gdi) => leg.gdi,
            ValueAt::LegLevel(Parameter::Gvs(c)) => leg.scores.as_ref()?.gvs(c),
            ValueAt::LegLevel(Parameter::Spatiotemporal(s)) => leg.spatiotemporal.as_ref()?.get(s),
            ValueAt::LegLevel(_) | ValueAt::Absent => None,
        }
    }
}

//! The study's design — who is in the synthetic cohort, which legs pass or fail which
//! criterion — and the draws of every child's, leg's and trial's parameters.
//!
//! Per copy of the design (`scale` copies, each from its own ChaCha8 stream):
//! 49 hemiplegic children (involved leg included, the other leg uninvolved), 33
//! bilateral and 14 unilateral diplegic children (80 included legs), 9 hemiplegic and
//! 3 diplegic children designed to fail one criterion each, and 3 children with another
//! diagnosis. See `docs/sample-cohort.md` for the tables of counts and parameters.
//!
//! This module holds the design's counts and parameters and assembles the cohort
//! ([`build`], [`flow`]); `draws` holds the random draws of a child's and a leg's
//! parameters, `children` the children of one copy, `links` their ages, masses and
//! designed correlations, `rows` the written `legs.csv` rows and README.

mod children;
mod draws;
mod links;
mod rows;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::format::rounded;
use crate::model::{LegModel, Trig};
use crate::normative::Normative;
use crate::{DesignedFlow, SynthConfig, SynthLeg};
use children::draw_copy;
use draws::{pf_at_ic, Draw};
pub(crate) use rows::{push_leg_row, readme};

/// The group a child belongs to by design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    /// Hemiplegic cerebral palsy: one involved leg.
    Hemiplegia,
    /// Diplegic cerebral palsy: one or both legs involved.
    Diplegia,
    /// Any other diagnosis (removed by the diagnosis criterion).
    Other,
}

/// The study's criteria are gaitstats' own: the design names the one each leg fails.
pub use gaitstats::cohort::Criterion;

/// What the study's default criteria should do with a leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Expected {
    /// Passes every criterion.
    Included,
    /// Removed, counted under this (the first failed) criterion.
    RemovedBy(Criterion),
}

impl Expected {
    /// `included` or the criterion's name, as the cohort names it with the study's
    /// default criteria (`botox_6_months`, `pf_at_initial_contact`, …).
    pub fn label(self) -> String {
        match self {
            Expected::Included => "included".to_owned(),
            Expected::RemovedBy(c) => gaitstats::Criteria::default().name(c),
        }
    }
}

// ---------------------------------------------------------------------------------
// Design counts (per copy of the design).

/// Hemiplegic children whose involved leg is included (Brunner et al. 2008).
pub(crate) const HEMI_INCLUDED: usize = 49;
/// Diplegic children with both legs included.
pub(crate) const DIPL_BILATERAL: usize = 33;
/// Diplegic children with one leg included; the other fails, in order, one of these.
/// 2·33 + 14 = 80 included diplegic legs (Brunner et al. 2008).
pub(crate) const DIPL_UNILATERAL_OTHER_LEG: [Criterion; 14] = [
    Criterion::Involved,
    Criterion::Involved,
    Criterion::PfAtInitialContact,
    Criterion::PfAtInitialContact,
    Criterion::PfAtInitialContact,
    Criterion::PfAtInitialContact,
    Criterion::MgTerminalSwing,
    Criterion::MgTerminalSwing,
    Criterion::MgTerminalSwing,
    Criterion::MgTerminalSwing,
    Criterion::Botox, // injected on the visit day itself
    Criterion::Botox,
    Criterion::Casting,
    Criterion::PreviousSurgery,
];
/// Extra hemiplegic children whose involved leg fails this criterion.
pub(crate) const HEMI_EXTRA: [Criterion; 9] = [
    Criterion::FullGaitAnalysis,
    Criterion::PfAtInitialContact,
    Criterion::PfAtInitialContact,
    Criterion::MgTerminalSwing,
    Criterion::MgTerminalSwing,
    Criterion::Botox,
    Criterion::Botox, // one day inside the window, month-end visit
    Criterion::Casting,
    Criterion::PreviousSurgery,
];
/// Extra diplegic children whose two legs both fail this criterion.
pub(crate) const DIPL_EXTRA: [Criterion; 3] = [
    Criterion::FullGaitAnalysis,
    Criterion::Casting,
    Criterion::PreviousSurgery,
];
/// Children with another diagnosis (both legs removed by the diagnosis criterion).
pub(crate) const OTHER_DIAGNOSES: [&str; 3] = [
    "idiopathic toe walking",
    "idiopathic toe walking",
    "hereditary spastic paraplegia",
];

// ---------------------------------------------------------------------------------
// Descriptives (Brunner et al. 2008), exact in each copy's included children.

/// Diplegia: age 11.4 ± 3.8 years, body mass 37.2 ± 13.9 kg.
pub(crate) const DIPL_AGE: (f64, f64) = (11.4, 3.8);
pub(crate) const DIPL_MASS: (f64, f64) = (37.2, 13.9);
/// Hemiplegia: age 12.8 ± 5.6 years, body mass 43.7 ± 17.4 kg.
pub(crate) const HEMI_AGE: (f64, f64) = (12.8, 5.6);
pub(crate) const HEMI_MASS: (f64, f64) = (43.7, 17.4);
/// Plausible ranges for a paediatric gait lab: age 3.5–30 years, mass 12–120 kg.
pub(crate) const AGE_RANGE: (f64, f64) = (3.5, 30.0);
pub(crate) const MASS_RANGE: (f64, f64) = (12.0, 120.0);
/// Raw mass before standardisation: (8 kg + 2.7 kg/year · age) · exp(N(0, 0.12)).
const MASS_INTERCEPT_KG: f64 = 8.0;
const MASS_PER_YEAR_KG: f64 = 2.7;
const MASS_LOG_SD: f64 = 0.12;

// ---------------------------------------------------------------------------------
// The link between plantarflexion and the proximal variables (stance means).

/// Target Pearson correlation, per copy, of the stance means of ankle plantarflexion
/// and pelvic retraction in hemiplegia (Spearman lands near it).
pub(crate) const HEMI_RHO_RETRACTION: f64 = 0.45;
/// … and of ankle plantarflexion and hip internal rotation in hemiplegia.
pub(crate) const HEMI_RHO_HIP_IR: f64 = 0.45;
/// Diplegia: no link.
pub(crate) const DIPL_RHO_RETRACTION: f64 = 0.0;
pub(crate) const DIPL_RHO_HIP_IR: f64 = 0.0;
/// Stance-mean pelvic retraction (deg, paper's sign), hemiplegic involved legs: mean, SD.
pub(crate) const HEMI_RETRACTION: (f64, f64) = (4.0, 4.5);
/// Stance-mean hip internal rotation (deg), hemiplegic involved legs: mean, SD.
pub(crate) const HEMI_HIP_IR: (f64, f64) = (4.0, 6.0);
/// Stance-mean hip internal rotation (deg), diplegic included legs: mean, SD.
pub(crate) const DIPL_HIP_IR: (f64, f64) = (6.0, 6.5);
/// Pelvic rotation asymmetry of a diplegic child (deg, left side forward +): SD. The
/// pelvis is one segment: Plug-in Gait's left and right pelvis rotation are opposite.
pub(crate) const DIPL_PELVIS_ASYM_SD: f64 = 3.5;
/// Foot progression follows hip rotation: deg of internal foot progression per deg of
/// hip internal rotation offset.
pub(crate) const FOOT_PER_HIP_ROTATION: f64 = 0.5;

// ---------------------------------------------------------------------------------
// Plantarflexion at initial contact (deg, paper's sign) on the trial-averaged curve.

/// Every leg meant to pass has at least this (the criterion is ≥ 5°).
pub(crate) const PF_IC_PASS_MIN_DEG: f64 = 7.0;
/// Every leg meant to fail the criterion has at most this.
pub(crate) const PF_IC_FAIL_MAX_DEG: f64 = 3.0;

// ---------------------------------------------------------------------------------
// Variation, Plug-in Gait units (deg; ankle_moment N·m/kg; ankle_power W/kg), in
// `Var::ALL` order: pelvis_tilt, pelvis_obliquity, pelvis_rotation, hip_flexion,
// hip_adduction, hip_rotation, knee_flexion, ankle_dorsiflexion, foot_progression,
// ankle_moment, ankle_power. Static offsets of pelvis rotation and obliquity, hip
// rotation, ankle and foot progression come from the group model instead (0 here).

/// Per-leg static offset SD.
pub(crate) const LEG_OFFSET_SD: [f64; 11] =
    [2.0, 0.0, 0.0, 3.0, 1.5, 0.0, 3.0, 0.0, 0.0, 0.05, 0.05];
/// Per-leg shape SD of the first harmonic (the k-th has SD/k), k = 1..3.
pub(crate) const LEG_SHAPE_SD: [f64; 11] =
    [0.8, 0.8, 1.2, 1.5, 1.0, 1.5, 2.0, 1.2, 1.2, 0.04, 0.05];
/// Per-leg range-of-motion scale SD (scale 1 + N(0, SD), clamped to 0.6–1.4).
pub(crate) const LEG_AMP_SD: [f64; 11] = [
    0.15, 0.15, 0.15, 0.10, 0.15, 0.15, 0.10, 0.12, 0.15, 0.12, 0.15,
];
/// Per-trial offset SD.
pub(crate) const TRIAL_OFFSET_SD: [f64; 11] =
    [0.6, 0.4, 0.6, 0.8, 0.6, 0.8, 0.8, 0.6, 0.8, 0.02, 0.03];
/// Per-trial shape SD of the first harmonic (the k-th has SD/k), k = 1..2.
pub(crate) const TRIAL_SHAPE_SD: [f64; 11] =
    [0.3, 0.3, 0.4, 0.5, 0.4, 0.5, 0.6, 0.5, 0.5, 0.015, 0.02];
/// Trial-to-trial SD of foot off, % of cycle.
pub(crate) const TRIAL_FOOT_OFF_SD: f64 = 0.8;
/// Varied layout: probability that a trial is on the 2 % grid; that it has kinetics.
pub(crate) const P_TWO_PERCENT_GRID: f64 = 0.25;
pub(crate) const P_KINETICS: f64 = 0.75;

/// Probability that a diplegic child is an independent walker.
pub(crate) const P_DIPL_INDEPENDENT: f64 = 0.85;

/// Draw every copy, assign pseudonymous ids (shuffled within each copy), and return the
/// legs sorted by patient id, visit date and side with their models.
pub(crate) fn build(
    config: &SynthConfig,
    norm: &Normative,
    trig: &Trig,
) -> (Vec<SynthLeg>, Vec<LegModel>) {
    let per_copy = HEMI_INCLUDED
        + DIPL_BILATERAL
        + DIPL_UNILATERAL_OTHER_LEG.len()
        + HEMI_EXTRA.len()
        + DIPL_EXTRA.len()
        + OTHER_DIAGNOSES.len();
    let total = per_copy * config.scale() as usize;
    let width = total.to_string().len().max(4);
    let mut out: Vec<(SynthLeg, LegModel)> = Vec::new();
    for copy in 0..config.scale() {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed());
        rng.set_stream(u64::from(copy));
        let mut d = Draw { rng };
        let mut children = draw_copy(&mut d, config.layout(), norm, trig);
        // Fisher–Yates, so that ids say nothing about the group.
        for i in (1..children.len()).rev() {
            let j = d.int(0, i as u64) as usize;
            children.swap(i, j);
        }
        for (k, child) in children.into_iter().enumerate() {
            let id = format!("S{:0width$}", copy as usize * per_copy + k + 1);
            for visit in child.visits {
                let age = child.age - visit.years_earlier;
                let mass = child.mass * (1.0 - 0.06 * visit.years_earlier);
                for leg in visit.legs {
                    let pf = pf_at_ic(&leg.model, norm, trig);
                    out.push((
                        SynthLeg {
                            patient_id: id.clone(),
                            side: leg.side,
                            diagnosis: child.diagnosis.clone(),
                            group: child.group,
                            involved: leg.involved,
                            visit_date: visit.date,
                            age_years: rounded(age, 1),
                            body_mass_kg: rounded(mass, 1),
                            full_gait_analysis: leg.fga,
                            independent_walker: leg.independent,
                            mg_terminal_swing: leg.mg,
                            last_botox_date: leg.botox,
                            last_casting_date: leg.casting,
                            previous_surgery: leg.surgery,
                            expected: leg.expected,
                            pf_at_initial_contact_deg: pf,
                        },
                        leg.model,
                    ));
                }
            }
        }
    }
    out.sort_by(|a, b| {
        (&a.0.patient_id, a.0.visit_date, a.0.side).cmp(&(
            &b.0.patient_id,
            b.0.visit_date,
            b.0.side,
        ))
    });
    out.into_iter().unzip()
}

/// The designed flow: legs counted under their first failed criterion.
pub(crate) fn flow(legs: &[SynthLeg]) -> DesignedFlow {
    use std::collections::BTreeSet;
    let patients = |it: &mut dyn Iterator<Item = &SynthLeg>| {
        it.map(|l| l.patient_id.as_str())
            .collect::<BTreeSet<_>>()
            .len()
    };
    let mut left = legs.len();
    let steps = Criterion::ALL
        .iter()
        .map(|&c| {
            let removed = legs
                .iter()
                .filter(|l| l.expected == Expected::RemovedBy(c))
                .count();
            left -= removed;
            (c, removed, left)
        })
        .collect();
    let group = |g: Group| {
        let mut it = legs
            .iter()
            .filter(move |l| l.group == g && l.expected == Expected::Included);
        let n_legs = it.clone().count();
        (patients(&mut it), n_legs)
    };
    DesignedFlow {
        legs_in: legs.len(),
        patients_in: patients(&mut legs.iter()),
        steps,
        hemiplegia: group(Group::Hemiplegia),
        diplegia: group(Group::Diplegia),
    }
}

#[cfg(test)]
mod tests {
    use super::draws::date;
    use super::links::impose_correlation;

    #[test]
    fn imposed_correlation_is_exact() {
        let x = [1.0, 2.0, 4.0, 3.0, 7.0, 5.5];
        let raw = [0.3, -1.0, 2.0, 0.1, 0.5, -0.7];
        let y = impose_correlation(&raw, &x, 0.45, 4.0, 2.0).unwrap();
        let n = x.len() as f64;
        let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
        let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
        let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
        // Pearson r = sxy / sqrt(sxx·syy), by definition.
        assert!((sxy / (sxx * syy).sqrt() - 0.45).abs() < 1e-12);
        assert!((my - 4.0).abs() < 1e-12);
        assert!(((syy / (n - 1.0)).sqrt() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn calendar_month_edge_dates_are_what_the_docs_say() {
        use chrono::Months;
        // 2005-08-31 − 6 months clamps to 2005-02-28; 2004-02-29 − 12 months to 2003-02-28.
        assert_eq!(
            date(2005, 8, 31).checked_sub_months(Months::new(6)),
            Some(date(2005, 2, 28))
        );
        assert_eq!(
            date(2004, 2, 29).checked_sub_months(Months::new(12)),
            Some(date(2003, 2, 28))
        );
        assert_eq!(
            date(2004, 5, 17).checked_sub_months(Months::new(6)),
            Some(date(2003, 11, 17))
        );
    }
}

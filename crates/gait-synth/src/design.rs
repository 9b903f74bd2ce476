//! The study's design — who is in the synthetic cohort, which legs pass or fail which
//! criterion — and the draws of every child's, leg's and trial's parameters.
//!
//! Per copy of the design (`scale` copies, each from its own ChaCha8 stream):
//! 49 hemiplegic children (involved leg included, the other leg uninvolved), 33
//! bilateral and 14 unilateral diplegic children (80 included legs), 9 hemiplegic and
//! 3 diplegic children designed to fail one criterion each, and 3 children with another
//! diagnosis. See `docs/sample-cohort.md` for the tables of counts and parameters.

use chrono::{Days, NaiveDate};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Gamma, StandardNormal};

use crate::format::{push_fixed, rounded};
use crate::model::{push_date, Deviation, LegModel, TrialModel, Trig, VarModel, Wave};
use crate::normative::Normative;
use crate::{
    DesignedFlow, Side, SynthCohort, SynthConfig, SynthLeg, TrialLayout, Var, VALUE_DECIMALS,
};

/// The group a child belongs to by design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    Hemiplegia,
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

/// Visits fall between 2001-01-01 and 2006-12-31.
const VISIT_SPAN_DAYS: u64 = 2190;

fn date(y: i32, m: u32, d: u32) -> NaiveDate {
    NaiveDate::from_ymd_opt(y, m, d).expect("valid constant date")
}

fn days_before(d: NaiveDate, n: u64) -> NaiveDate {
    d.checked_sub_days(Days::new(n)).expect("date in range")
}

struct Draw {
    rng: ChaCha8Rng,
}

impl Draw {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        let z: f64 = self.rng.sample(StandardNormal);
        mean + sd * z
    }
    fn clipped(&mut self, mean: f64, sd: f64, lo: f64, hi: f64) -> f64 {
        self.normal(mean, sd).clamp(lo, hi)
    }
    fn chance(&mut self, p: f64) -> bool {
        self.rng.gen::<f64>() < p
    }
    fn int(&mut self, lo: u64, hi_inclusive: u64) -> u64 {
        self.rng.gen_range(lo..=hi_inclusive)
    }
    fn side(&mut self) -> Side {
        if self.chance(0.5) {
            Side::Left
        } else {
            Side::Right
        }
    }
    fn visit(&mut self) -> NaiveDate {
        let n = self.int(0, VISIT_SPAN_DAYS);
        date(2001, 1, 1)
            .checked_add_days(Days::new(n))
            .expect("date in range")
    }
}

/// What a leg's kinematics look like.
#[derive(Debug, Clone, Copy, PartialEq)]
enum LegKind {
    HemiInvolved,
    HemiUninvolved,
    DiplInvolved,
    /// The less involved (uninvolved) leg of an asymmetric diplegic child.
    DiplMild,
    ToeWalker,
}

/// Plantarflexion at initial contact the design requires of a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PfRule {
    Pass,
    Fail,
    Any,
}

/// Parameters a child's legs share.
#[derive(Debug, Clone, Copy)]
struct ChildShared {
    /// Pelvic tilt offset, deg (anterior +), both legs.
    tilt: f64,
    /// Pelvic rotation asymmetry, deg (left side forward +): left leg +, right leg −.
    pelvis_asym: f64,
    /// Pelvic obliquity asymmetry, deg (left side up +): left +, right −.
    obliquity_asym: f64,
    equinus: f64,
    crouch_knee: f64,
    hip_rotation: f64,
    hip_adduction: f64,
    foot_off: f64,
}

impl ChildShared {
    fn draw(d: &mut Draw, group: Group) -> Self {
        match group {
            Group::Hemiplegia => Self {
                tilt: d.normal(3.0, 3.0),
                pelvis_asym: 0.0, // set from the involved leg
                obliquity_asym: d.normal(0.0, 1.5),
                equinus: 0.0,
                crouch_knee: 0.0,
                hip_rotation: 0.0,
                hip_adduction: 0.0,
                foot_off: 0.0,
            },
            Group::Diplegia => Self {
                tilt: d.normal(7.0, 4.0),
                pelvis_asym: d.normal(0.0, DIPL_PELVIS_ASYM_SD),
                obliquity_asym: d.normal(0.0, 1.5),
                equinus: d.normal(10.0, 4.0),
                crouch_knee: d.normal(14.0, 6.0),
                hip_rotation: d.normal(6.0, 5.0),
                hip_adduction: d.normal(3.0, 3.0),
                foot_off: d.normal(62.5, 2.0),
            },
            Group::Other => Self {
                tilt: d.normal(2.0, 3.0),
                pelvis_asym: d.normal(0.0, 2.0),
                obliquity_asym: d.normal(0.0, 1.0),
                equinus: d.normal(12.0, 3.0),
                crouch_knee: d.normal(10.0, 5.0),
                hip_rotation: d.normal(2.0, 5.0),
                hip_adduction: d.normal(1.0, 2.0),
                foot_off: d.normal(59.0, 1.5),
            },
        }
    }
}

/// Group-specific static deviations of one leg.
struct LegDraw {
    dev: Deviation,
    hip_rotation: f64,
    hip_adduction: f64,
    torsion: f64,
    foot_off: f64,
}

fn draw_equinus(d: &mut Draw, kind: LegKind, shared: &ChildShared, rule: PfRule) -> f64 {
    if rule == PfRule::Fail {
        return d.normal(0.5, 1.5);
    }
    match kind {
        LegKind::HemiInvolved => d.normal(11.0, 4.0),
        LegKind::HemiUninvolved => d.normal(0.0, 2.0),
        LegKind::DiplInvolved => shared.equinus + d.normal(0.0, 2.0),
        LegKind::DiplMild => d.normal(2.0, 2.0),
        LegKind::ToeWalker => shared.equinus + d.normal(0.0, 1.5),
    }
}

fn draw_leg_deviation(d: &mut Draw, kind: LegKind, shared: &ChildShared, rule: PfRule) -> LegDraw {
    let equinus = draw_equinus(d, kind, shared, rule);
    let (knee, knee_loss, hip_extra, hip_rot, hip_add, torsion, fo) = match kind {
        LegKind::HemiInvolved => {
            let k = d.clipped(3.0, 4.0, -6.0, 14.0);
            (
                k,
                d.clipped(8.0, 4.0, 0.0, 20.0),
                0.5 * k + d.normal(2.0, 2.0),
                d.normal(4.0, 6.0),
                d.normal(1.0, 2.0),
                d.normal(2.0, 5.0),
                d.normal(59.5, 1.5),
            )
        }
        LegKind::HemiUninvolved => {
            let k = d.normal(0.0, 3.0);
            (
                k,
                0.0,
                d.normal(0.0, 2.0),
                d.normal(0.0, 5.0),
                d.normal(-1.0, 2.0),
                d.normal(-2.0, 5.0),
                d.normal(62.0, 1.5),
            )
        }
        LegKind::DiplInvolved => {
            let k = (shared.crouch_knee + d.normal(0.0, 3.0)).clamp(2.0, 35.0);
            (
                k,
                d.clipped(6.0, 4.0, 0.0, 20.0),
                0.6 * k + d.normal(3.0, 3.0),
                shared.hip_rotation + d.normal(0.0, 4.0),
                shared.hip_adduction + d.normal(0.0, 1.5),
                d.normal(0.0, 6.0),
                shared.foot_off + d.normal(0.0, 0.8),
            )
        }
        LegKind::DiplMild => {
            let k = 0.3 * shared.crouch_knee + d.normal(0.0, 2.0);
            (
                k,
                0.0,
                0.5 * k,
                shared.hip_rotation + d.normal(0.0, 4.0),
                shared.hip_adduction + d.normal(0.0, 1.5),
                d.normal(0.0, 6.0),
                shared.foot_off + d.normal(-1.0, 0.8),
            )
        }
        LegKind::ToeWalker => {
            let k = d.normal(-2.0, 3.0);
            (
                k,
                0.0,
                d.normal(0.0, 2.0),
                shared.hip_rotation + d.normal(0.0, 3.0),
                shared.hip_adduction,
                d.normal(0.0, 5.0),
                shared.foot_off + d.normal(0.0, 0.8),
            )
        }
    };
    LegDraw {
        dev: Deviation {
            equinus_deg: equinus,
            crouch_knee_deg: knee,
            swing_knee_loss_deg: knee_loss,
            crouch_hip_deg: hip_extra,
        },
        hip_rotation: hip_rot,
        hip_adduction: hip_add,
        torsion,
        foot_off: fo.clamp(52.0, 70.0),
    }
}

fn wave<const K: usize>(d: &mut Draw, offset: f64, sd1: f64) -> Wave<K> {
    let mut w = Wave::<K> {
        offset,
        ..Wave::default()
    };
    for k in 0..K {
        let sd = sd1 / (k + 1) as f64;
        w.cos[k] = d.normal(0.0, sd);
        w.sin[k] = d.normal(0.0, sd);
    }
    w
}

fn draw_trials(d: &mut Draw, layout: TrialLayout, leg_foot_off: f64) -> Vec<TrialModel> {
    let n = match layout {
        TrialLayout::Varied => d.int(3, 5) as usize,
        TrialLayout::Uniform => 5,
    };
    let mut trials: Vec<TrialModel> = (0..n)
        .map(|_| {
            let (step, kinetics) = match layout {
                TrialLayout::Varied => (
                    if d.chance(P_TWO_PERCENT_GRID) { 2 } else { 1 },
                    d.chance(P_KINETICS),
                ),
                TrialLayout::Uniform => (1, true),
            };
            let fo = rounded(
                d.normal(leg_foot_off, TRIAL_FOOT_OFF_SD).clamp(50.0, 72.0),
                crate::FOOT_OFF_DECIMALS,
            );
            let mut noise = [Wave::default(); 11];
            for var in Var::ALL {
                let i = var as usize;
                let offset = d.normal(0.0, TRIAL_OFFSET_SD[i]);
                noise[i] = wave(d, offset, TRIAL_SHAPE_SD[i]);
            }
            TrialModel {
                foot_off_pct: fo,
                step,
                kinetics,
                noise,
            }
        })
        .collect();
    if !trials.iter().any(|t| t.kinetics) {
        trials[0].kinetics = true;
    }
    // Keep the leg's mean foot off ≥ 0.01 % away from a sample, so that whether a
    // sample is in the stance window never depends on rounding in the reader.
    for _ in 0..10 {
        let mean = trials.iter().map(|t| t.foot_off_pct).sum::<f64>() / n as f64;
        if (mean - mean.round()).abs() >= 0.01 {
            break;
        }
        trials[0].foot_off_pct = rounded(trials[0].foot_off_pct + 0.05, crate::FOOT_OFF_DECIMALS);
    }
    trials
}

/// The leg's pelvic rotation offset (Plug-in Gait, per side) from the child's asymmetry.
fn pelvis_offset(side: Side, asym: f64) -> f64 {
    match side {
        Side::Left => asym,
        Side::Right => -asym,
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_leg_model(
    d: &mut Draw,
    kind: LegKind,
    side: Side,
    shared: &ChildShared,
    rule: PfRule,
    layout: TrialLayout,
    norm: &Normative,
    trig: &Trig,
) -> (LegModel, f64) {
    let ld = draw_leg_deviation(d, kind, shared, rule);
    let mut vars = [VarModel::default(); 11];
    for var in Var::ALL {
        let i = var as usize;
        let offset = match var {
            Var::PelvisTilt => shared.tilt + d.normal(0.0, LEG_OFFSET_SD[i]),
            Var::PelvisObliquity => pelvis_offset(side, shared.obliquity_asym),
            Var::PelvisRotation => pelvis_offset(side, shared.pelvis_asym),
            Var::HipAdduction => ld.hip_adduction + d.normal(0.0, LEG_OFFSET_SD[i]),
            Var::HipRotation => ld.hip_rotation,
            Var::AnkleDorsiflexion | Var::FootProgression => 0.0,
            _ => d.normal(0.0, LEG_OFFSET_SD[i]),
        };
        let amp = d.normal(1.0, LEG_AMP_SD[i]).clamp(0.6, 1.4);
        vars[i] = VarModel {
            amp,
            shape: wave(d, offset, LEG_SHAPE_SD[i]),
        };
    }
    let trials = draw_trials(d, layout, ld.foot_off);
    let mut model = LegModel {
        vars,
        dev: ld.dev,
        trials,
    };
    enforce_pf_rule(d, &mut model, kind, shared, rule, norm, trig);
    (model, ld.torsion)
}

/// Plantarflexion at initial contact (deg, +) of the trial-averaged, written curve.
fn pf_at_ic(model: &LegModel, norm: &Normative, trig: &Trig) -> f64 {
    let n = model.trials.len() as f64;
    -(0..model.trials.len())
        .map(|i| {
            rounded(
                model.eval(i, Var::AnkleDorsiflexion, 0, norm, trig),
                VALUE_DECIMALS,
            )
        })
        .sum::<f64>()
        / n
}

/// Redraw the equinus until the leg meets its rule (truncated distribution); after 200
/// draws, shift it to the bound plus 0.5°.
fn enforce_pf_rule(
    d: &mut Draw,
    model: &mut LegModel,
    kind: LegKind,
    shared: &ChildShared,
    rule: PfRule,
    norm: &Normative,
    trig: &Trig,
) {
    let ok = |pf: f64| match rule {
        PfRule::Pass => pf >= PF_IC_PASS_MIN_DEG,
        PfRule::Fail => pf <= PF_IC_FAIL_MAX_DEG,
        PfRule::Any => true,
    };
    for _ in 0..200 {
        if ok(pf_at_ic(model, norm, trig)) {
            return;
        }
        model.dev.equinus_deg = draw_equinus(d, kind, shared, rule);
    }
    let pf = pf_at_ic(model, norm, trig);
    match rule {
        PfRule::Pass => model.dev.equinus_deg += PF_IC_PASS_MIN_DEG + 0.5 - pf,
        PfRule::Fail => model.dev.equinus_deg -= pf - (PF_IC_FAIL_MAX_DEG - 0.5),
        PfRule::Any => {}
    }
}

/// A leg before ids and sorting.
struct LegDraft {
    side: Side,
    involved: bool,
    fga: bool,
    independent: bool,
    mg: bool,
    botox: Option<NaiveDate>,
    casting: Option<NaiveDate>,
    surgery: bool,
    expected: Expected,
    model: LegModel,
    torsion: f64,
}

struct VisitDraft {
    date: NaiveDate,
    /// Years before the child's main visit (0 for the main visit).
    years_earlier: f64,
    legs: Vec<LegDraft>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// Counted in the paper's descriptives of its group.
    Study,
    Extra,
}

struct ChildDraft {
    diagnosis: String,
    group: Group,
    role: Role,
    age: f64,
    mass: f64,
    visits: Vec<VisitDraft>,
}

/// Treatment history that stays outside the exclusion windows (botox ≥ 200 days, casting
/// ≥ 380 days before the visit: 6 calendar months are at most 184 days, 12 at most 366).
fn old_history(
    d: &mut Draw,
    visit: NaiveDate,
    p_botox: f64,
    p_cast: f64,
) -> (Option<NaiveDate>, Option<NaiveDate>) {
    let botox = d
        .chance(p_botox)
        .then(|| days_before(visit, d.int(200, 1460)));
    let cast = d
        .chance(p_cast)
        .then(|| days_before(visit, d.int(380, 2000)));
    (botox, cast)
}

/// A leg meant to reach `fails` (or pass everything with `None`): all flags for earlier
/// criteria pass, the flag of `fails` fails, later ones are drawn freely.
#[allow(clippy::too_many_arguments)]
fn leg_for(
    d: &mut Draw,
    kind: LegKind,
    side: Side,
    shared: &ChildShared,
    visit: NaiveDate,
    fails: Option<Criterion>,
    layout: TrialLayout,
    norm: &Normative,
    trig: &Trig,
) -> LegDraft {
    use Criterion as C;
    let fails_at = |c: C| fails == Some(c);
    let involved = !fails_at(C::Involved) && kind != LegKind::HemiUninvolved;
    let fga = !fails_at(C::FullGaitAnalysis);
    let rule = if fails_at(C::PfAtInitialContact) {
        PfRule::Fail
    } else if fails.is_none_or(|f| f > C::PfAtInitialContact) {
        PfRule::Pass
    } else {
        PfRule::Any
    };
    let mg = if fails_at(C::MgTerminalSwing) || kind == LegKind::HemiUninvolved {
        false
    } else if fails.is_none_or(|f| f > C::MgTerminalSwing) {
        true
    } else {
        d.chance(0.7)
    };
    let cp = matches!(kind, LegKind::HemiInvolved | LegKind::DiplInvolved);
    let (mut botox, mut casting) = if cp {
        old_history(d, visit, 0.5, 0.3)
    } else {
        (None, None)
    };
    if fails_at(C::Botox) {
        botox = Some(days_before(visit, d.int(20, 150)));
    }
    if fails_at(C::Casting) {
        casting = Some(days_before(visit, d.int(30, 330)));
    }
    let surgery = fails_at(C::PreviousSurgery);
    let (model, torsion) = draw_leg_model(d, kind, side, shared, rule, layout, norm, trig);
    LegDraft {
        side,
        involved,
        fga,
        independent: true,
        mg,
        botox,
        casting,
        surgery,
        expected: match fails {
            None => Expected::Included,
            Some(c) => Expected::RemovedBy(c),
        },
        model,
        torsion,
    }
}

fn diagnosis_text(d: &mut Draw, group: Group) -> String {
    // About one export in ten capitalises the diagnosis; criteria match case-insensitively.
    let cap = d.chance(0.1);
    match (group, cap) {
        (Group::Hemiplegia, false) => "hemiplegia".into(),
        (Group::Hemiplegia, true) => "Hemiplegia".into(),
        (Group::Diplegia, false) => "diplegia".into(),
        (Group::Diplegia, true) => "Diplegia".into(),
        (Group::Other, _) => "other".into(),
    }
}

/// A hemiplegic child with its involved leg reaching `fails` (None: included).
#[allow(clippy::too_many_arguments)]
fn hemi_child(
    d: &mut Draw,
    role: Role,
    fails: Option<Criterion>,
    visit: NaiveDate,
    layout: TrialLayout,
    norm: &Normative,
    trig: &Trig,
) -> ChildDraft {
    let shared = ChildShared::draw(d, Group::Hemiplegia);
    let side = d.side();
    let diagnosis = diagnosis_text(d, Group::Hemiplegia);
    let inv = leg_for(
        d,
        LegKind::HemiInvolved,
        side,
        &shared,
        visit,
        fails,
        layout,
        norm,
        trig,
    );
    let mut uninv = leg_for(
        d,
        LegKind::HemiUninvolved,
        side.opposite(),
        &shared,
        visit,
        Some(Criterion::Involved),
        layout,
        norm,
        trig,
    );
    if fails == Some(Criterion::FullGaitAnalysis) {
        uninv.fga = false;
    }
    ChildDraft {
        diagnosis,
        group: Group::Hemiplegia,
        role,
        age: 0.0,
        mass: 0.0,
        visits: vec![VisitDraft {
            date: visit,
            years_earlier: 0.0,
            legs: vec![inv, uninv],
        }],
    }
}

/// A diplegic child whose left and right legs reach `fails_l` / `fails_r`.
#[allow(clippy::too_many_arguments)]
fn dipl_child(
    d: &mut Draw,
    role: Role,
    fails: [Option<Criterion>; 2],
    visit: NaiveDate,
    layout: TrialLayout,
    norm: &Normative,
    trig: &Trig,
) -> ChildDraft {
    let shared = ChildShared::draw(d, Group::Diplegia);
    let diagnosis = diagnosis_text(d, Group::Diplegia);
    let mut legs = [Side::Left, Side::Right]
        .into_iter()
        .zip(fails)
        .map(|(side, f)| {
            let kind = if f == Some(Criterion::Involved) {
                LegKind::DiplMild
            } else {
                LegKind::DiplInvolved
            };
            leg_for(d, kind, side, &shared, visit, f, layout, norm, trig)
        })
        .collect::<Vec<_>>();
    // 85 % of diplegic children walk without aids (a property of the child).
    let independent = d.chance(P_DIPL_INDEPENDENT);
    for leg in &mut legs {
        leg.independent = independent;
    }
    ChildDraft {
        diagnosis,
        group: Group::Diplegia,
        role,
        age: 0.0,
        mass: 0.0,
        visits: vec![VisitDraft {
            date: visit,
            years_earlier: 0.0,
            legs,
        }],
    }
}

/// Draw one copy of the design.
fn draw_copy(d: &mut Draw, layout: TrialLayout, norm: &Normative, trig: &Trig) -> Vec<ChildDraft> {
    use Criterion as C;
    let mut children = Vec::new();

    // Hemiplegia, included. Children 0–3 carry the date edge cases.
    for i in 0..HEMI_INCLUDED {
        let visit = match i {
            0 => date(2004, 5, 17),
            1 => date(2003, 9, 10),
            2 => date(2004, 2, 29),
            _ => d.visit(),
        };
        let mut child = hemi_child(d, Role::Study, None, visit, layout, norm, trig);
        let inv = child.visits[0]
            .legs
            .iter_mut()
            .find(|l| l.involved)
            .expect("involved leg");
        match i {
            // Botox exactly 6 calendar months before: not within, stays in.
            0 => inv.botox = Some(date(2003, 11, 17)),
            // Botox two weeks after the visit: not before it, stays in.
            1 => inv.botox = Some(date(2003, 9, 24)),
            // Casting exactly 12 months before a leap day (2003-02-29 clamps to 02-28).
            2 => inv.casting = Some(date(2003, 2, 28)),
            _ => {}
        }
        if i == 3 {
            // Seen twice: an earlier visit 371 days before, 60 days after an injection
            // (involved leg removed by botox, the other by `involved`).
            let earlier = days_before(visit, 371);
            let injection = days_before(earlier, 60);
            inv.botox = Some(injection);
            inv.casting = None;
            let shared = ChildShared::draw(d, Group::Hemiplegia);
            let side = inv.side;
            let mut e_inv = leg_for(
                d,
                LegKind::HemiInvolved,
                side,
                &shared,
                earlier,
                Some(C::Botox),
                layout,
                norm,
                trig,
            );
            e_inv.botox = Some(injection);
            e_inv.casting = None;
            let e_uninv = leg_for(
                d,
                LegKind::HemiUninvolved,
                side.opposite(),
                &shared,
                earlier,
                Some(C::Involved),
                layout,
                norm,
                trig,
            );
            child.visits.push(VisitDraft {
                date: earlier,
                years_earlier: 371.0 / 365.25,
                legs: vec![e_inv, e_uninv],
            });
        }
        children.push(child);
    }

    // Diplegia, both legs included. Child 0: a month-end visit, botox exactly 6 months
    // before once the day is clamped (2005-08-31 − 6 months = 2005-02-28): stays in.
    for i in 0..DIPL_BILATERAL {
        let visit = if i == 0 { date(2005, 8, 31) } else { d.visit() };
        let mut child = dipl_child(d, Role::Study, [None, None], visit, layout, norm, trig);
        if i == 0 {
            for leg in &mut child.visits[0].legs {
                leg.botox = Some(date(2005, 2, 28));
            }
        }
        children.push(child);
    }

    // Diplegia, one leg included, the other failing one criterion. The first botox
    // failure is an injection on the visit day ("not after the visit date": within).
    let visit_day_botox = nth_index(&DIPL_UNILATERAL_OTHER_LEG, C::Botox, 0);
    for (i, fail) in DIPL_UNILATERAL_OTHER_LEG.iter().copied().enumerate() {
        let visit = d.visit();
        let failing_side = d.side();
        let fails = match failing_side {
            Side::Left => [Some(fail), None],
            Side::Right => [None, Some(fail)],
        };
        let mut child = dipl_child(d, Role::Study, fails, visit, layout, norm, trig);
        if Some(i) == visit_day_botox {
            for leg in child.visits[0]
                .legs
                .iter_mut()
                .filter(|l| l.side == failing_side)
            {
                leg.botox = Some(visit);
            }
        }
        children.push(child);
    }

    // Hemiplegia, designed exclusions. The second botox failure is the month-end case:
    // 2005-03-01 is one day after 2005-08-31 − 6 months (= 2005-02-28): within.
    let month_end = nth_index(&HEMI_EXTRA, C::Botox, 1);
    for (i, fail) in HEMI_EXTRA.iter().copied().enumerate() {
        let visit = if Some(i) == month_end {
            date(2005, 8, 31)
        } else {
            d.visit()
        };
        let mut child = hemi_child(d, Role::Extra, Some(fail), visit, layout, norm, trig);
        if Some(i) == month_end {
            for leg in child.visits[0].legs.iter_mut().filter(|l| l.involved) {
                leg.botox = Some(date(2005, 3, 1));
            }
        }
        children.push(child);
    }

    // Diplegia, designed exclusions of both legs.
    for fail in DIPL_EXTRA {
        let visit = d.visit();
        children.push(dipl_child(
            d,
            Role::Extra,
            [Some(fail), Some(fail)],
            visit,
            layout,
            norm,
            trig,
        ));
    }

    // Other diagnoses.
    for diagnosis in OTHER_DIAGNOSES {
        let visit = d.visit();
        let shared = ChildShared::draw(d, Group::Other);
        let legs = [Side::Left, Side::Right]
            .into_iter()
            .map(|side| {
                leg_for(
                    d,
                    LegKind::ToeWalker,
                    side,
                    &shared,
                    visit,
                    Some(C::Diagnosis),
                    layout,
                    norm,
                    trig,
                )
            })
            .collect();
        children.push(ChildDraft {
            diagnosis: diagnosis.to_owned(),
            group: Group::Other,
            role: Role::Extra,
            age: 0.0,
            mass: 0.0,
            visits: vec![VisitDraft {
                date: visit,
                years_earlier: 0.0,
                legs,
            }],
        });
    }

    draw_descriptives(d, &mut children);
    impose_links(d, &mut children, norm, trig);
    for child in &mut children {
        for visit in &mut child.visits {
            for leg in &mut visit.legs {
                let hip = leg.model.vars[Var::HipRotation as usize].shape.offset;
                leg.model.vars[Var::FootProgression as usize].shape.offset =
                    leg.torsion + FOOT_PER_HIP_ROTATION * hip;
            }
        }
    }
    children
}

/// Index of the `n`-th (0-based) occurrence of `c` in `list`.
fn nth_index(list: &[Criterion], c: Criterion, n: usize) -> Option<usize> {
    list.iter()
        .enumerate()
        .filter(|(_, x)| **x == c)
        .nth(n)
        .map(|(i, _)| i)
}

/// Raw age (gamma with the group's mean and SD) and mass for one child.
fn raw_age_mass(d: &mut Draw, (age_m, age_sd): (f64, f64)) -> (f64, f64) {
    let shape = (age_m / age_sd).powi(2);
    let scale = age_sd * age_sd / age_m;
    let gamma = Gamma::new(shape, scale).expect("positive gamma parameters");
    let age: f64 = d.rng.sample(gamma);
    let mass = (MASS_INTERCEPT_KG + MASS_PER_YEAR_KG * age) * d.normal(0.0, MASS_LOG_SD).exp();
    (age, mass)
}

fn in_range(v: f64, (lo, hi): (f64, f64)) -> bool {
    (lo..=hi).contains(&v)
}

fn standardise(v: &[f64], mean: f64, sd: f64) -> Vec<f64> {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    v.iter().map(|x| mean + sd * (x - m) / s).collect()
}

/// Ages and masses: the study children of each group get the paper's mean ± SD exactly
/// (redrawn as a set until all lie in the plausible ranges); the others are drawn from
/// the same raw distribution, redrawn until in range.
fn draw_descriptives(d: &mut Draw, children: &mut [ChildDraft]) {
    for (group, age_p, mass_p) in [
        (Group::Hemiplegia, HEMI_AGE, HEMI_MASS),
        (Group::Diplegia, DIPL_AGE, DIPL_MASS),
    ] {
        let idx: Vec<usize> = (0..children.len())
            .filter(|&i| children[i].group == group && children[i].role == Role::Study)
            .collect();
        for attempt in 0..1000 {
            let raw: Vec<(f64, f64)> = idx.iter().map(|_| raw_age_mass(d, age_p)).collect();
            let ages = standardise(
                &raw.iter().map(|r| r.0).collect::<Vec<_>>(),
                age_p.0,
                age_p.1,
            );
            let masses = standardise(
                &raw.iter().map(|r| r.1).collect::<Vec<_>>(),
                mass_p.0,
                mass_p.1,
            );
            let ok = ages.iter().all(|a| in_range(*a, AGE_RANGE))
                && masses.iter().all(|m| in_range(*m, MASS_RANGE));
            if ok || attempt == 999 {
                for (k, &i) in idx.iter().enumerate() {
                    children[i].age = ages[k].clamp(AGE_RANGE.0, AGE_RANGE.1);
                    children[i].mass = masses[k].clamp(MASS_RANGE.0, MASS_RANGE.1);
                }
                break;
            }
        }
    }
    for child in children.iter_mut().filter(|c| c.role == Role::Extra) {
        let p = if child.group == Group::Diplegia {
            DIPL_AGE
        } else {
            HEMI_AGE
        };
        for _ in 0..1000 {
            let (a, m) = raw_age_mass(d, p);
            child.age = a.clamp(AGE_RANGE.0, AGE_RANGE.1);
            child.mass = m.clamp(MASS_RANGE.0, MASS_RANGE.1);
            if in_range(a, AGE_RANGE) && in_range(m, MASS_RANGE) {
                break;
            }
        }
    }
}

/// `y` with the same length as `x`: sample Pearson correlation with `x` exactly `rho`,
/// sample mean `mean` and SD `sd`, keeping from `raw` what is not explained by `x`.
fn impose_correlation(raw: &[f64], x: &[f64], rho: f64, mean: f64, sd: f64) -> Option<Vec<f64>> {
    let n = x.len();
    if n < 3 {
        return None;
    }
    let centred = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|a| a - m).collect::<Vec<f64>>()
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    let xc = centred(x);
    let xn = dot(&xc, &xc).sqrt();
    if xn < 1e-12 {
        return None;
    }
    let xu: Vec<f64> = xc.iter().map(|a| a / xn).collect();
    let rc = centred(raw);
    let proj = dot(&rc, &xu);
    let e: Vec<f64> = rc.iter().zip(&xu).map(|(r, u)| r - proj * u).collect();
    let en = dot(&e, &e).sqrt();
    if en < 1e-12 {
        return None;
    }
    let k = sd * ((n - 1) as f64).sqrt();
    let c = (1.0 - rho * rho).sqrt();
    Some(
        xu.iter()
            .zip(&e)
            .map(|(u, ei)| mean + k * (rho * u + c * ei / en))
            .collect(),
    )
}

/// Ranks 1..n (ties get their average rank).
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Set the pelvic rotation and hip rotation offsets of the included legs so that, in
/// this copy, their stance means correlate with the stance mean of plantarflexion as
/// designed (hemiplegia linked, diplegia not). The correlation is imposed with the
/// *ranks* of plantarflexion (Pearson with the ranks = the target), so that Spearman's
/// rho — the study's statistic — lands near the target, not pulled by outliers.
fn impose_links(d: &mut Draw, children: &mut [ChildDraft], norm: &Normative, trig: &Trig) {
    const PR: usize = Var::PelvisRotation as usize;
    const HR: usize = Var::HipRotation as usize;
    let pf_stance = |m: &LegModel| -m.stance_mean(Var::AnkleDorsiflexion, norm, trig);

    // Hemiplegia: one included leg per child.
    let hemi: Vec<(usize, usize, usize)> = included_legs(children, Group::Hemiplegia);
    let x = ranks(
        &hemi
            .iter()
            .map(|&(c, v, l)| pf_stance(&children[c].visits[v].legs[l].model))
            .collect::<Vec<_>>(),
    );
    let retr_raw: Vec<f64> = hemi
        .iter()
        .map(|&(c, v, l)| {
            -children[c].visits[v].legs[l]
                .model
                .stance_mean(Var::PelvisRotation, norm, trig)
        })
        .collect();
    // The residual of the retraction target is fresh noise: retraction of the involved
    // side is set by the child's pelvis, not by the normal curve's small wiggles.
    let fresh: Vec<f64> = retr_raw
        .iter()
        .map(|r| r + d.normal(0.0, HEMI_RETRACTION.1))
        .collect();
    if let Some(t) = impose_correlation(
        &fresh,
        &x,
        HEMI_RHO_RETRACTION,
        HEMI_RETRACTION.0,
        HEMI_RETRACTION.1,
    ) {
        for (k, &(c, v, l)) in hemi.iter().enumerate() {
            let visit = &mut children[c].visits[v];
            let leg = &visit.legs[l];
            let offset = leg.model.vars[PR].shape.offset - (t[k] - retr_raw[k]);
            let asym = pelvis_offset(leg.side, offset);
            for other in &mut visit.legs {
                other.model.vars[PR].shape.offset = pelvis_offset(other.side, asym);
            }
        }
    }
    let hip_raw: Vec<f64> = hemi
        .iter()
        .map(|&(c, v, l)| {
            children[c].visits[v].legs[l]
                .model
                .stance_mean(Var::HipRotation, norm, trig)
        })
        .collect();
    if let Some(t) = impose_correlation(&hip_raw, &x, HEMI_RHO_HIP_IR, HEMI_HIP_IR.0, HEMI_HIP_IR.1)
    {
        for (k, &(c, v, l)) in hemi.iter().enumerate() {
            children[c].visits[v].legs[l].model.vars[HR].shape.offset += t[k] - hip_raw[k];
        }
    }

    // Diplegia: up to two included legs per child, one pelvis per child.
    let dipl = included_legs(children, Group::Diplegia);
    let x = ranks(
        &dipl
            .iter()
            .map(|&(c, v, l)| pf_stance(&children[c].visits[v].legs[l].model))
            .collect::<Vec<_>>(),
    );
    let hip_raw: Vec<f64> = dipl
        .iter()
        .map(|&(c, v, l)| {
            children[c].visits[v].legs[l]
                .model
                .stance_mean(Var::HipRotation, norm, trig)
        })
        .collect();
    if let Some(t) = impose_correlation(&hip_raw, &x, DIPL_RHO_HIP_IR, DIPL_HIP_IR.0, DIPL_HIP_IR.1)
    {
        for (k, &(c, v, l)) in dipl.iter().enumerate() {
            children[c].visits[v].legs[l].model.vars[HR].shape.offset += t[k] - hip_raw[k];
        }
    }
    // Retraction of a leg = −(q + s·P): q its stance-mean pelvis rotation without the
    // offset, s = +1 left / −1 right, P the child's asymmetry. Move P along
    // d_c = Σ s·x̃ (x̃ centred) until the correlation with x is the target.
    let n = x.len() as f64;
    let xm = x.iter().sum::<f64>() / n;
    let xc: Vec<f64> = x.iter().map(|v| v - xm).collect();
    let sign = |s: Side| if s == Side::Left { 1.0 } else { -1.0 };
    let q: Vec<f64> = dipl
        .iter()
        .map(|&(c, v, l)| {
            let m = &children[c].visits[v].legs[l].model;
            m.stance_mean(Var::PelvisRotation, norm, trig) - m.vars[PR].shape.offset
        })
        .collect();
    let mut kids: Vec<usize> = dipl.iter().map(|t| t.0).collect();
    kids.dedup();
    let mut asym: Vec<f64> = kids
        .iter()
        .map(|&c| {
            let leg = &children[c].visits[0].legs[0];
            sign(leg.side) * leg.model.vars[PR].shape.offset
        })
        .collect();
    let kid_of = |c: usize| kids.iter().position(|&k| k == c).expect("child listed");
    let mut dvec = vec![0.0; kids.len()];
    for (k, &(c, v, l)) in dipl.iter().enumerate() {
        dvec[kid_of(c)] += sign(children[c].visits[v].legs[l].side) * xc[k];
    }
    let dd: f64 = dvec.iter().map(|a| a * a).sum();
    if dd > 1e-12 {
        for _ in 0..4 {
            let r: Vec<f64> = dipl
                .iter()
                .enumerate()
                .map(|(k, &(c, v, l))| {
                    -(q[k] + sign(children[c].visits[v].legs[l].side) * asym[kid_of(c)])
                })
                .collect();
            let rm = r.iter().sum::<f64>() / n;
            let rss = r.iter().map(|a| (a - rm).powi(2)).sum::<f64>().sqrt();
            let xss = xc.iter().map(|a| a * a).sum::<f64>().sqrt();
            let cov = r.iter().zip(&xc).map(|(a, b)| a * b).sum::<f64>();
            let target = DIPL_RHO_RETRACTION * rss * xss;
            // cov(P + λd) = cov(P) − λ·|d|²
            let lambda = (cov - target) / dd;
            for (a, dk) in asym.iter_mut().zip(&dvec) {
                *a += lambda * dk;
            }
        }
        for (k, &c) in kids.iter().enumerate() {
            for leg in &mut children[c].visits[0].legs {
                leg.model.vars[PR].shape.offset = pelvis_offset(leg.side, asym[k]);
            }
        }
    }
}

/// (child, visit, leg) of every leg meant to be included in `group`, in draw order.
fn included_legs(children: &[ChildDraft], group: Group) -> Vec<(usize, usize, usize)> {
    let mut out = Vec::new();
    for (c, child) in children
        .iter()
        .enumerate()
        .filter(|(_, ch)| ch.group == group)
    {
        for (v, visit) in child.visits.iter().enumerate() {
            for (l, leg) in visit.legs.iter().enumerate() {
                if leg.expected == Expected::Included {
                    out.push((c, v, l));
                }
            }
        }
    }
    out
}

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

fn push_bool(out: &mut Vec<u8>, b: bool) {
    out.extend_from_slice(if b { b"true" } else { b"false" });
}

fn push_opt_date(out: &mut Vec<u8>, d: Option<NaiveDate>) {
    if let Some(d) = d {
        push_date(out, d);
    }
}

/// One `legs.csv` row, in [`crate::LEGS_COLUMNS`] order.
pub(crate) fn push_leg_row(out: &mut Vec<u8>, leg: &SynthLeg) {
    out.extend_from_slice(leg.patient_id.as_bytes());
    out.push(b',');
    out.extend_from_slice(leg.side.letter().as_bytes());
    out.push(b',');
    out.extend_from_slice(leg.diagnosis.as_bytes());
    out.push(b',');
    push_bool(out, leg.involved);
    out.push(b',');
    push_date(out, leg.visit_date);
    out.push(b',');
    push_fixed(out, leg.age_years, 1);
    out.push(b',');
    push_fixed(out, leg.body_mass_kg, 1);
    out.push(b',');
    push_bool(out, leg.full_gait_analysis);
    out.push(b',');
    push_bool(out, leg.independent_walker);
    out.push(b',');
    push_bool(out, leg.mg_terminal_swing);
    out.push(b',');
    push_opt_date(out, leg.last_botox_date);
    out.push(b',');
    push_opt_date(out, leg.last_casting_date);
    out.push(b',');
    push_bool(out, leg.previous_surgery);
    out.push(b',');
    out.extend_from_slice(leg.expected.label().as_bytes());
    out.push(b'\n');
}

/// The README that goes beside a written cohort.
pub(crate) fn readme(cohort: &SynthCohort) -> String {
    use std::fmt::Write;
    let cfg = cohort.config();
    let f = cohort.designed_flow();
    let mut s = String::new();
    let _ = writeln!(s, "SYNTHETIC — NOT PATIENT DATA");
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Every child, leg and curve in this directory was drawn from a statistical model by"
    );
    let _ = writeln!(
        s,
        "`gaitkit synth` (gaitkit version {}). No value comes from a person.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "The model, its parameters and the design are documented in docs/sample-cohort.md."
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "seed:   {}", cfg.seed());
    let _ = writeln!(s, "scale:  {}", cfg.scale());
    let layout = match cfg.layout() {
        TrialLayout::Varied => {
            "varied (3-5 trials per leg, some on a 2 % grid, some without kinetics)"
        }
        TrialLayout::Uniform => "uniform (5 trials x 101 samples per leg)",
    };
    let _ = writeln!(s, "trials: {layout}");
    let _ = writeln!(
        s,
        "regenerate: gaitkit synth --out DIR --seed {} --scale {}",
        cfg.seed(),
        cfg.scale()
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "files:");
    let _ = writeln!(
        s,
        "  legs.csv        one row per leg per visit ({} rows); the last column,",
        f.legs_in
    );
    let _ = writeln!(
        s,
        "                  synth_expected, is the design's intent, not an input field"
    );
    let _ = writeln!(
        s,
        "  kinematics.csv  Plug-in Gait angles (deg), ankle moment (N.m/kg), ankle power"
    );
    let _ = writeln!(
        s,
        "                  (W/kg) over the gait cycle ({} rows)",
        cohort.kinematics_rows()
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "designed cohort flow (the study's default criteria, in order):"
    );
    let _ = writeln!(s, "  start: {} legs, {} patients", f.legs_in, f.patients_in);
    for (c, removed, left) in &f.steps {
        let _ = writeln!(
            s,
            "  {:<34} removed {:>5}  left {:>6}",
            gaitstats::Criteria::default().name(*c),
            removed,
            left
        );
    }
    let _ = writeln!(
        s,
        "  left: hemiplegia {} patients / {} legs; diplegia {} patients / {} legs",
        f.hemiplegia.0, f.hemiplegia.1, f.diplegia.0, f.diplegia.1
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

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

//! The random draws: one ChaCha8 stream per copy of the design, and the parameters a
//! child's legs share, each leg's deviations from the normal curves and its trials.

use chrono::{Days, NaiveDate};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::{
    Group, DIPL_PELVIS_ASYM_SD, LEG_AMP_SD, LEG_OFFSET_SD, LEG_SHAPE_SD, PF_IC_FAIL_MAX_DEG,
    PF_IC_PASS_MIN_DEG, P_KINETICS, P_TWO_PERCENT_GRID, TRIAL_FOOT_OFF_SD, TRIAL_OFFSET_SD,
    TRIAL_SHAPE_SD,
};
use crate::format::rounded;
use crate::model::{Deviation, LegModel, TrialModel, Trig, VarModel, Wave};
use crate::normative::Normative;
use crate::{Side, TrialLayout, Var, VALUE_DECIMALS};

/// Visits fall between 2001-01-01 and 2006-12-31.
const VISIT_SPAN_DAYS: u64 = 2190;

pub(super) fn date(y: i32, m: u32, d: u32) -> NaiveDate {
    NaiveDate::from_ymd_opt(y, m, d).expect("valid constant date")
}

pub(super) fn days_before(d: NaiveDate, n: u64) -> NaiveDate {
    d.checked_sub_days(Days::new(n)).expect("date in range")
}

pub(super) struct Draw {
    pub(super) rng: ChaCha8Rng,
}

impl Draw {
    pub(super) fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        let z: f64 = self.rng.sample(StandardNormal);
        mean + sd * z
    }
    pub(super) fn clipped(&mut self, mean: f64, sd: f64, lo: f64, hi: f64) -> f64 {
        self.normal(mean, sd).clamp(lo, hi)
    }
    pub(super) fn chance(&mut self, p: f64) -> bool {
        self.rng.gen::<f64>() < p
    }
    pub(super) fn int(&mut self, lo: u64, hi_inclusive: u64) -> u64 {
        self.rng.gen_range(lo..=hi_inclusive)
    }
    pub(super) fn side(&mut self) -> Side {
        if self.chance(0.5) {
            Side::Left
        } else {
            Side::Right
        }
    }
    pub(super) fn visit(&mut self) -> NaiveDate {
        let n = self.int(0, VISIT_SPAN_DAYS);
        date(2001, 1, 1)
            .checked_add_days(Days::new(n))
            .expect("date in range")
    }
}

/// What a leg's kinematics look like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum LegKind {
    HemiInvolved,
    HemiUninvolved,
    DiplInvolved,
    /// The less involved (uninvolved) leg of an asymmetric diplegic child.
    DiplMild,
    ToeWalker,
}

/// Plantarflexion at initial contact the design requires of a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum PfRule {
    Pass,
    Fail,
    Any,
}

/// Parameters a child's legs share.
#[derive(Debug, Clone, Copy)]
pub(super) struct ChildShared {
    /// Pelvic tilt offset, deg (anterior +), both legs.
    pub(super) tilt: f64,
    /// Pelvic rotation asymmetry, deg (left side forward +): left leg +, right leg −.
    pub(super) pelvis_asym: f64,
    /// Pelvic obliquity asymmetry, deg (left side up +): left +, right −.
    pub(super) obliquity_asym: f64,
    pub(super) equinus: f64,
    pub(super) crouch_knee: f64,
    pub(super) hip_rotation: f64,
    pub(super) hip_adduction: f64,
    pub(super) foot_off: f64,
}

impl ChildShared {
    pub(super) fn draw(d: &mut Draw, group: Group) -> Self {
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
pub(super) fn pelvis_offset(side: Side, asym: f64) -> f64 {
    match side {
        Side::Left => asym,
        Side::Right => -asym,
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_leg_model(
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
pub(super) fn pf_at_ic(model: &LegModel, norm: &Normative, trig: &Trig) -> f64 {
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

//! The children of one copy of the design: who they are, their visits and legs, and
//! which criterion each leg is designed to pass or fail.

use chrono::NaiveDate;

use super::draws::{date, days_before, draw_leg_model, ChildShared, Draw, LegKind, PfRule};
use super::links::{draw_descriptives, impose_links};
use super::{
    Criterion, Expected, Group, DIPL_BILATERAL, DIPL_EXTRA, DIPL_UNILATERAL_OTHER_LEG,
    FOOT_PER_HIP_ROTATION, HEMI_EXTRA, HEMI_INCLUDED, OTHER_DIAGNOSES, P_DIPL_INDEPENDENT,
};
use crate::model::{LegModel, Trig};
use crate::normative::Normative;
use crate::{Side, TrialLayout, Var};

/// A leg before ids and sorting.
pub(super) struct LegDraft {
    pub(super) side: Side,
    pub(super) involved: bool,
    pub(super) fga: bool,
    pub(super) independent: bool,
    pub(super) mg: bool,
    pub(super) botox: Option<NaiveDate>,
    pub(super) casting: Option<NaiveDate>,
    pub(super) surgery: bool,
    pub(super) expected: Expected,
    pub(super) model: LegModel,
    pub(super) torsion: f64,
}

pub(super) struct VisitDraft {
    pub(super) date: NaiveDate,
    /// Years before the child's main visit (0 for the main visit).
    pub(super) years_earlier: f64,
    pub(super) legs: Vec<LegDraft>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Role {
    /// Counted in the paper's descriptives of its group.
    Study,
    Extra,
}

pub(super) struct ChildDraft {
    pub(super) diagnosis: String,
    pub(super) group: Group,
    pub(super) role: Role,
    pub(super) age: f64,
    pub(super) mass: f64,
    pub(super) visits: Vec<VisitDraft>,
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
pub(super) fn draw_copy(
    d: &mut Draw,
    layout: TrialLayout,
    norm: &Normative,
    trig: &Trig,
) -> Vec<ChildDraft> {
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

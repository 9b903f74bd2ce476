//! The cohort's descriptives and links: ages and masses with the paper's mean ± SD, and
//! the designed correlation of plantarflexion with pelvic retraction and hip rotation.

use rand::Rng;
use rand_distr::Gamma;

use super::children::{ChildDraft, Role};
use super::draws::{pelvis_offset, Draw};
use super::{
    Expected, Group, AGE_RANGE, DIPL_AGE, DIPL_HIP_IR, DIPL_MASS, DIPL_RHO_HIP_IR,
    DIPL_RHO_RETRACTION, HEMI_AGE, HEMI_HIP_IR, HEMI_MASS, HEMI_RETRACTION, HEMI_RHO_HIP_IR,
    HEMI_RHO_RETRACTION, MASS_INTERCEPT_KG, MASS_LOG_SD, MASS_PER_YEAR_KG, MASS_RANGE,
};
use crate::model::{LegModel, Trig};
use crate::normative::Normative;
use crate::{Side, Var};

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
pub(super) fn draw_descriptives(d: &mut Draw, children: &mut [ChildDraft]) {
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
pub(super) fn impose_correlation(
    raw: &[f64],
    x: &[f64],
    rho: f64,
    mean: f64,
    sd: f64,
) -> Option<Vec<f64>> {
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
pub(super) fn impose_links(
    d: &mut Draw,
    children: &mut [ChildDraft],
    norm: &Normative,
    trig: &Trig,
) {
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

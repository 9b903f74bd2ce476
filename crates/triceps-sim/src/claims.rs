//! The paper's four claims (docs/specification/model.md, "What the model answers") as explicit,
//! testable criteria on a sweep's results. The tool reports which hold; the model is
//! never tuned to them.
//!
//! Criteria (signs are the paper's: plantarflexion, knee extension, hip adduction,
//! hip internal rotation, pelvic retraction, anterior tilt and obliquity "side up"
//! are +; hip flexion is a negative hip extension):
//!
//! 1. Soleus alone: in every posture plantarflexion > 0, knee extension ≥ 0 (within
//!    the knee stop's 0.1°) and hip adduction > 0; in initial contact, loading
//!    response and mid stance hip extension < 0, hip internal rotation > 0, pelvic
//!    retraction > 0, anterior tilt > 0 and obliquity > 0; in preswing and toe off all
//!    five of these the other way.
//! 2. Gastrocnemius alone, in every posture: plantarflexion less than soleus's,
//!    knee extension < 0, hip extension < 0, hip internal rotation > 0, hip adduction
//!    > 0, anterior tilt > 0, obliquity > 0.
//! 3. Both: in every posture the six hip and pelvis changes are closer (summed
//!    absolute difference) to gastrocnemius's than to soleus's.
//! 4. Crouch: for every muscle condition, the summed absolute change of the six hip
//!    and pelvis angles in crouch is under half of that in standing.

use serde::Serialize;

use crate::angles::Changes;
use crate::model::RunResult;
use crate::muscle::Muscle;

/// Allowance for "knee extension ≥ 0" where the knee stop holds it at 0 (deg).
pub const KNEE_AT_STOP_TOL_DEG: f64 = 0.1;

/// One claim's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimVerdict {
    /// 1–4, as numbered in docs/specification/model.md.
    pub claim: u8,
    /// The claim in words, as the paper states it.
    pub statement: &'static str,
    /// Whether every criterion held.
    pub reproduced: bool,
    /// The criteria that failed, posture by posture (empty when reproduced).
    pub failures: Vec<String>,
    /// How many individual criteria were checked.
    pub checked: usize,
    /// How many of the `checked` criteria held.
    pub held: usize,
    /// The criteria that are the sign of one angle's change in one run (claims 1
    /// and 2), each with its outcome: what a reader of one angle (the summary's
    /// verdicts) takes from the claim. Not in the JSON, whose `failures` say the same
    /// in words.
    #[serde(skip)]
    pub angle_criteria: Vec<AngleCriterion>,
}

/// One criterion of a claim that is the sign of one model angle's change in one run.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleCriterion {
    /// The start posture of the run.
    pub posture: String,
    /// The muscle condition of the run.
    pub muscle: Muscle,
    /// The model angle (one of [`crate::Angles::NAMES`], the paper's signs).
    pub angle: &'static str,
    /// The sign of the change the paper predicts for `angle`: +1 or −1.
    pub expected: i8,
    /// The run's change of `angle`, deg.
    pub value_deg: f64,
    /// Whether the criterion held.
    pub held: bool,
}

/// Why a claim could not be evaluated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("claim {claim} needs the run {posture} × {muscle}, which is not in the sweep")]
pub struct MissingRun {
    /// The claim (1–4) that needed the run.
    pub claim: u8,
    /// The posture name of the missing run.
    pub posture: String,
    /// The muscle condition of the missing run (`soleus`, `gastrocnemius` or `both`).
    pub muscle: &'static str,
}

fn hip_pelvis(c: &Changes) -> [f64; 6] {
    [
        c.pelvic_obliquity,
        c.pelvic_anterior_tilt,
        c.pelvic_retraction,
        c.hip_adduction,
        c.hip_extension,
        c.hip_internal_rotation,
    ]
}

/// Summed absolute change of the six hip and pelvis angles (deg).
pub fn proximal_sum(c: &Changes) -> f64 {
    hip_pelvis(c).iter().map(|x| x.abs()).sum()
}

struct Tally {
    failures: Vec<String>,
    checked: usize,
    held: usize,
    angle_criteria: Vec<AngleCriterion>,
}
impl Tally {
    fn new() -> Self {
        Self {
            failures: Vec::new(),
            checked: 0,
            held: 0,
            angle_criteria: Vec::new(),
        }
    }
    /// [`Tally::check`] of a criterion on one angle's sign, which it also records.
    fn check_angle(
        &mut self,
        ok: bool,
        run: (&str, Muscle),
        (angle, expected, value_deg): (&'static str, i8, f64),
        what: impl FnOnce() -> String,
    ) {
        self.angle_criteria.push(AngleCriterion {
            posture: run.0.to_owned(),
            muscle: run.1,
            angle,
            expected,
            value_deg,
            held: ok,
        });
        self.check(ok, what);
    }
    fn check(&mut self, ok: bool, what: impl FnOnce() -> String) {
        self.checked += 1;
        if ok {
            self.held += 1;
        } else {
            self.failures.push(what());
        }
    }
    fn verdict(self, claim: u8, statement: &'static str) -> ClaimVerdict {
        ClaimVerdict {
            claim,
            statement,
            reproduced: self.failures.is_empty(),
            failures: self.failures,
            checked: self.checked,
            held: self.held,
            angle_criteria: self.angle_criteria,
        }
    }
}

const EARLY: [&str; 3] = ["initial_contact", "loading_response", "mid_stance"];
const LATE: [&str; 2] = ["preswing", "toe_off"];

/// Evaluate the four claims on the runs of one posture set and side. `postures`
/// lists the set's postures in order; claims 1 and 4 need the standard names.
pub fn evaluate(runs: &[RunResult], postures: &[String]) -> Result<Vec<ClaimVerdict>, MissingRun> {
    let get = |claim: u8, posture: &str, muscle: Muscle| {
        runs.iter()
            .find(|r| r.posture == posture && r.muscle == muscle)
            .map(|r| r.changes_deg)
            .ok_or(MissingRun {
                claim,
                posture: posture.to_owned(),
                muscle: muscle.name(),
            })
    };
    let mut out = Vec::new();

    let mut t = Tally::new();
    for p in postures {
        let c = get(1, p, Muscle::Soleus)?;
        let run = (p.as_str(), Muscle::Soleus);
        t.check_angle(
            c.ankle_plantarflexion > 0.0,
            run,
            ("ankle_plantarflexion", 1, c.ankle_plantarflexion),
            || format!("{p}: plantarflexion {:.2}", c.ankle_plantarflexion),
        );
        t.check_angle(
            c.knee_extension >= -KNEE_AT_STOP_TOL_DEG,
            run,
            ("knee_extension", 1, c.knee_extension),
            || format!("{p}: knee extension {:.2}", c.knee_extension),
        );
        t.check_angle(
            c.hip_adduction > 0.0,
            run,
            ("hip_adduction", 1, c.hip_adduction),
            || format!("{p}: hip adduction {:.2}", c.hip_adduction),
        );
    }
    for (names, sign, label) in [
        (&EARLY[..], 1.0, "early/mid stance"),
        (&LATE[..], -1.0, "pre-swing/toe-off"),
    ] {
        for p in names {
            let c = get(1, p, Muscle::Soleus)?;
            // (words, value as worded, model angle, its sign against the words)
            for (name, v, angle, to_angle) in [
                ("hip flexion", -c.hip_extension, "hip_extension", -1),
                (
                    "hip internal rotation",
                    c.hip_internal_rotation,
                    "hip_internal_rotation",
                    1,
                ),
                (
                    "pelvic retraction",
                    c.pelvic_retraction,
                    "pelvic_retraction",
                    1,
                ),
                (
                    "pelvic anterior tilt",
                    c.pelvic_anterior_tilt,
                    "pelvic_anterior_tilt",
                    1,
                ),
                (
                    "pelvic obliquity (rise)",
                    c.pelvic_obliquity,
                    "pelvic_obliquity",
                    1,
                ),
            ] {
                let expected: i8 = if sign > 0.0 { to_angle } else { -to_angle };
                t.check_angle(
                    sign * v > 0.0,
                    (p, Muscle::Soleus),
                    (angle, expected, f64::from(to_angle) * v),
                    || format!("{p} ({label}): {name} {v:.2}"),
                );
            }
        }
    }
    out.push(t.verdict(
        1,
        "Soleus alone: strong plantarflexion and knee extension; hip adducted in all phases; in early/mid stance hip flexion, internal rotation, pelvic retraction, anterior tilt and rise; in pre-swing and toe-off the opposite",
    ));

    let mut t = Tally::new();
    for p in postures {
        let g = get(2, p, Muscle::Gastrocnemius)?;
        let s = get(2, p, Muscle::Soleus)?;
        t.check(g.ankle_plantarflexion < s.ankle_plantarflexion, || {
            format!(
                "{p}: plantarflexion {:.2} not less than soleus {:.2}",
                g.ankle_plantarflexion, s.ankle_plantarflexion
            )
        });
        // (words, value as worded, model angle, its sign against the words)
        for (name, v, angle, to_angle) in [
            ("knee flexion", -g.knee_extension, "knee_extension", -1),
            ("hip flexion", -g.hip_extension, "hip_extension", -1),
            (
                "hip internal rotation",
                g.hip_internal_rotation,
                "hip_internal_rotation",
                1,
            ),
            ("hip adduction", g.hip_adduction, "hip_adduction", 1),
            (
                "pelvic anterior tilt",
                g.pelvic_anterior_tilt,
                "pelvic_anterior_tilt",
                1,
            ),
            (
                "pelvic obliquity (rise)",
                g.pelvic_obliquity,
                "pelvic_obliquity",
                1,
            ),
        ] {
            t.check_angle(
                v > 0.0,
                (p, Muscle::Gastrocnemius),
                (angle, to_angle, f64::from(to_angle) * v),
                || format!("{p}: {name} {v:.2}"),
            );
        }
    }
    out.push(t.verdict(
        2,
        "Gastrocnemius alone: less plantarflexion than soleus, knee and hip flexion, hip internal rotation and adduction, pelvis tilted anteriorly and elevated",
    ));

    let mut t = Tally::new();
    for p in postures {
        let b = hip_pelvis(&get(3, p, Muscle::Both)?);
        let g = hip_pelvis(&get(3, p, Muscle::Gastrocnemius)?);
        let s = hip_pelvis(&get(3, p, Muscle::Soleus)?);
        let dg: f64 = b.iter().zip(&g).map(|(x, y)| (x - y).abs()).sum();
        let ds: f64 = b.iter().zip(&s).map(|(x, y)| (x - y).abs()).sum();
        t.check(dg < ds, || {
            format!("{p}: distance to gastrocnemius {dg:.2} ≥ to soleus {ds:.2}")
        });
    }
    out.push(t.verdict(
        3,
        "Both together: like gastrocnemius for the hip and pelvis",
    ));

    let mut t = Tally::new();
    for m in Muscle::ALL {
        let st = proximal_sum(&get(4, "standing", m)?);
        let cr = proximal_sum(&get(4, "crouch", m)?);
        t.check(cr < 0.5 * st, || {
            format!(
                "{}: crouch {cr:.2} vs standing {st:.2} (needs < {:.2})",
                m.name(),
                0.5 * st
            )
        });
    }
    out.push(t.verdict(
        4,
        "A crouch start posture largely removes the proximal effects (summed |hip and pelvis changes| in crouch under half of standing)",
    ));
    Ok(out)
}

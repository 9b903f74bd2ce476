//! Every number of the model that the paper does not fix, as one named, documented,
//! overridable parameter set.
//!
//! Marked **(paper)**: from Brunner et al. (2008). Marked **(default)**: ours, with
//! the reason. Override by name with [`Parameters::set`] (`--set NAME=VALUE` on the
//! command line); [`Parameters::entries`] lists every value in force.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// Whether a unilateral joint stop is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointStop {
    /// The stop acts: the joint cannot extend past 0° flexion.
    On,
    /// No stop: the joint may hyperextend.
    Off,
}

/// The model's parameters. Lengths m, angles deg, stiffness N/m or N·m/rad,
/// damping N·s/m or N·m·s/rad, times s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    /// Gravitational acceleration along −Z (m/s²). Default 0: the paper's model has
    /// no gravity **(paper)**; non-zero only for tests (pendulum periods).
    pub gravity_m_s2: f64,
    /// Hip centres' distance from the midline on the pelvis's lower face (m). Default
    /// 0.09 **(default)**: inside the 0.12 m half-width of the pelvis box.
    pub hip_half_width_m: f64,
    /// Shoulder centres' distance from the midline on the trunk's upper face (m).
    /// Default 0.19 **(default)**: just outside the trunk's 0.15 m half-width so the
    /// arms hang beside it.
    pub shoulder_half_width_m: f64,
    /// Knee valgus: the thigh leans this far medially from hip to knee in standing
    /// (deg). Default 5 **(paper)**.
    pub knee_valgus_deg: f64,
    /// Toe-out: external rotation of the foot's long axis about the vertical (deg).
    /// Default 15 **(paper)**.
    pub toe_out_deg: f64,
    /// Ankle centre height above the sole (m). Default 0.06 **(default)**: the foot
    /// box's height, so the ankle sits on its upper face.
    pub ankle_height_m: f64,
    /// Ankle centre in front of the heel's back edge (m). Default 0.08 **(default)**:
    /// consistent with the Achilles insertion 0.08 m behind the ankle centre.
    pub ankle_to_heel_m: f64,
    /// Gap between the pelvis's upper face and the trunk's lower face (m). Default
    /// 0.05 **(default)**; with the neck gap gives the paper's 1.60 m standing height.
    pub pelvis_trunk_gap_m: f64,
    /// Gap between the trunk's upper face and the head sphere (m). Default 0.12
    /// **(default)**.
    pub trunk_head_gap_m: f64,
    /// Pelvis–trunk spring corners: ± this AP offset (m). Default 0.05 **(default)**.
    pub spine_spring_ap_m: f64,
    /// Pelvis–trunk spring corners: ± this ML offset (m). Default 0.10 **(default)**.
    pub spine_spring_ml_m: f64,
    /// Neck spring points on the trunk's upper face: ± this AP offset (m). Default
    /// 0.05 **(default)**.
    pub neck_spring_ap_m: f64,
    /// Neck spring points: ± this ML offset (m). Default 0.05 **(default)**.
    pub neck_spring_ml_m: f64,
    /// Stiffness of each of the four pelvis–trunk springs (N/m). Default 5000
    /// **(default)**: holds the trunk upright against the small muscle forces.
    pub spine_spring_stiffness_n_per_m: f64,
    /// Stiffness of each of the four neck springs (N/m). Default 5000 **(default)**.
    pub neck_spring_stiffness_n_per_m: f64,
    /// Damping of each spine and neck spring (N·s/m). Default 1 **(paper: 1 N·s/m on
    /// every spring/damper element)**.
    pub spring_damping_n_s_per_m: f64,
    /// Torsional stiffness against twist of the trunk about its slide axis
    /// (N·m/rad). Default 100 **(default)**: four parallel springs give none; the
    /// predicted pelvic retraction depends strongly on it.
    pub spine_twist_stiffness_n_m_per_rad: f64,
    /// Torsional damping of the trunk twist (N·m·s/rad). Default 1 **(default)**.
    pub spine_twist_damping_n_m_s_per_rad: f64,
    /// Torsional stiffness against twist of the head (N·m/rad). Default 100
    /// **(default)**, as for the trunk.
    pub neck_twist_stiffness_n_m_per_rad: f64,
    /// Torsional damping of the head twist (N·m·s/rad). Default 1 **(default)**.
    pub neck_twist_damping_n_m_s_per_rad: f64,
    /// Shortening of the activated muscle's natural length at t = 0 (m). Default
    /// 0.05 **(paper)**.
    pub muscle_shortening_m: f64,
    /// Stiffness of a muscle activated alone (N/m). Default 200 **(paper)**: the
    /// force jumps to 10 N.
    pub muscle_stiffness_n_per_m: f64,
    /// Stiffness of each muscle when both are activated (N/m). Default 100
    /// **(paper)**: the same 0.25 J of stored work.
    pub muscle_stiffness_both_n_per_m: f64,
    /// Muscle damping (N·s/m). Default 1 **(paper)**.
    pub muscle_damping_n_s_per_m: f64,
    /// Soleus origin behind the shank axis (m). Default 0.02 **(paper)**.
    pub soleus_origin_posterior_m: f64,
    /// Soleus origin below the knee centre (m). Default 0.14 **(paper)**.
    pub soleus_origin_distal_m: f64,
    /// Gastrocnemius origin behind the thigh axis (m). Default 0.06 **(paper)**.
    pub gastrocnemius_origin_posterior_m: f64,
    /// Gastrocnemius origin above the knee centre (m). Default 0.023 **(paper)**.
    pub gastrocnemius_origin_proximal_m: f64,
    /// Achilles insertion behind the ankle centre, along the foot (m). Default 0.08
    /// **(paper)**.
    pub insertion_posterior_m: f64,
    /// Achilles insertion below the ankle centre (m). Default 0.06 **(paper)**.
    pub insertion_distal_m: f64,
    /// Normal penalty stiffness at each contact point (N/m). Default 8e5
    /// **(default)**: the reported angles have converged in stiffness (hip internal
    /// rotation, the most sensitive angle, moves 0.4° from 5e4 to 1e5 N/m, 0.28° from
    /// 2e5 to 4e5, ≈ 0.1° from 4e5 to 8e5), so halving or doubling it stays well
    /// inside docs/specification/model.md's 0.3° (tested); penetration ≈ 0.01 mm.
    pub contact_stiffness_n_per_m: f64,
    /// Damping ratio of the normal penalty, relative to critical damping of
    /// `contact_reference_mass_kg` on one point's spring. Default 1 **(default)**:
    /// critically damped, so contact is inelastic (no rebound).
    pub contact_damping_ratio: f64,
    /// Mass used to set the critical damping c = 2ζ√(k m) of each contact point (kg).
    /// Default 0.67 **(default)**: the foot's mass, the least mass a point can carry.
    pub contact_reference_mass_kg: f64,
    /// Coulomb friction coefficient. Default 1.0 **(default, model.md)**.
    pub friction_coefficient: f64,
    /// Slip speed below which friction grows linearly from zero to μ·N (m/s). Default
    /// 0.001 **(default)**: docs/specification/model.md requires the transition below 1 mm/s.
    pub friction_slip_velocity_m_s: f64,
    /// Knee extension stop at 0° flexion. Default `on` **(default; the paper's knee
    /// extension of exactly 0 in standing implies one)**.
    pub knee_stop: JointStop,
    /// Elbow extension stop at 0° flexion. Default `on` **(default)**.
    pub elbow_stop: JointStop,
    /// Stiffness of the joint stops (N·m/rad). Default 1000 **(default)**: the
    /// muscles' knee moments (< 1 N·m) then overrun the stop by < 0.1°.
    pub joint_stop_stiffness_n_m_per_rad: f64,
    /// Damping of the joint stops (N·m·s/rad; the stop only pushes). Default 20
    /// **(default)**: about critical for the shank and foot (0.1 kg·m² about the knee).
    pub joint_stop_damping_n_m_s_per_rad: f64,
    /// Kutta–Merson error tolerance per step, absolute and relative, on every state
    /// component (m, rad, m/s, rad/s). Default 1e-5 **(default)** (1e-6 before the
    /// engine's speed-up): converged — tightening it 10× changes no reported angle of the default
    /// runs by more than 7e-5° (docs/specification/model.md asks < 0.01°; tested) — and
    /// near the stability floor of the step size, where looser tolerances save little
    /// (3e-5: −3 % evaluations) and tighter ones cost (1e-6: +20 %).
    pub tolerance: f64,
    /// First trial step (s). Default 1e-5 **(default)**.
    pub initial_step_s: f64,
    /// Largest step (s). Default 0.005 **(default)**: keeps the recoil crossing
    /// bracketing fine.
    pub max_step_s: f64,
    /// Smallest step before giving up (s). Default 1e-12 **(default)**.
    pub min_step_s: f64,
    /// Report at this time if the muscle has not recoiled (s). Default 2 **(model.md)**.
    pub t_max_s: f64,
    /// Step limit per run. Default 5 000 000 **(default)**: far above any run.
    pub max_steps: u64,
}

impl Default for Parameters {
    fn default() -> Self {
        Self {
            gravity_m_s2: 0.0,
            hip_half_width_m: 0.09,
            shoulder_half_width_m: 0.19,
            knee_valgus_deg: 5.0,
            toe_out_deg: 15.0,
            ankle_height_m: 0.06,
            ankle_to_heel_m: 0.08,
            pelvis_trunk_gap_m: 0.05,
            trunk_head_gap_m: 0.12,
            spine_spring_ap_m: 0.05,
            spine_spring_ml_m: 0.10,
            neck_spring_ap_m: 0.05,
            neck_spring_ml_m: 0.05,
            spine_spring_stiffness_n_per_m: 5000.0,
            neck_spring_stiffness_n_per_m: 5000.0,
            spring_damping_n_s_per_m: 1.0,
            spine_twist_stiffness_n_m_per_rad: 100.0,
            spine_twist_damping_n_m_s_per_rad: 1.0,
            neck_twist_stiffness_n_m_per_rad: 100.0,
            neck_twist_damping_n_m_s_per_rad: 1.0,
            muscle_shortening_m: 0.05,
            muscle_stiffness_n_per_m: 200.0,
            muscle_stiffness_both_n_per_m: 100.0,
            muscle_damping_n_s_per_m: 1.0,
            soleus_origin_posterior_m: 0.02,
            soleus_origin_distal_m: 0.14,
            gastrocnemius_origin_posterior_m: 0.06,
            gastrocnemius_origin_proximal_m: 0.023,
            insertion_posterior_m: 0.08,
            insertion_distal_m: 0.06,
            contact_stiffness_n_per_m: 8e5,
            contact_damping_ratio: 1.0,
            contact_reference_mass_kg: 0.67,
            friction_coefficient: 1.0,
            friction_slip_velocity_m_s: 1e-3,
            knee_stop: JointStop::On,
            elbow_stop: JointStop::On,
            joint_stop_stiffness_n_m_per_rad: 1000.0,
            joint_stop_damping_n_m_s_per_rad: 20.0,
            tolerance: 1e-5,
            initial_step_s: 1e-5,
            max_step_s: 0.005,
            min_step_s: 1e-12,
            t_max_s: 2.0,
            max_steps: 5_000_000,
        }
    }
}

/// The allowed range of every numeric parameter: `(name, min, max)`, both ends included.
///
/// The bounds keep a run finite in time: the integrator's step follows the fastest time
/// scale of the model, √(m/k) for a spring k on a mass m and m/c for a damper c, so a
/// stiffness or damping far above the defaults (contact 1e12 N/m: ~1e3× more steps) or
/// a tolerance far below them makes one run take hours; gravity beyond ±100 m/s² (10 g)
/// or a simulated time beyond 10 s is no experiment of this model. Lengths are bounded by
/// the bodies (≤ 0.5 m: no offset on a segment of Table 1 is longer), angles by ±45°.
/// Each bound is stated in docs/model.md (Parameters and their defaults).
pub const RANGES: &[(&str, f64, f64)] = &[
    ("gravity_m_s2", -100.0, 100.0),
    ("hip_half_width_m", 0.0, 0.5),
    ("shoulder_half_width_m", 0.0, 0.5),
    ("knee_valgus_deg", 0.0, 45.0),
    ("toe_out_deg", 0.0, 45.0),
    ("ankle_height_m", 0.0, 0.5),
    ("ankle_to_heel_m", 0.0, 0.5),
    ("pelvis_trunk_gap_m", 0.0, 0.5),
    ("trunk_head_gap_m", 0.0, 0.5),
    ("spine_spring_ap_m", 0.0, 0.5),
    ("spine_spring_ml_m", 0.0, 0.5),
    ("neck_spring_ap_m", 0.0, 0.5),
    ("neck_spring_ml_m", 0.0, 0.5),
    ("spine_spring_stiffness_n_per_m", 0.0, 1e6),
    ("neck_spring_stiffness_n_per_m", 0.0, 1e6),
    ("spring_damping_n_s_per_m", 0.0, 1e3),
    ("spine_twist_stiffness_n_m_per_rad", 0.0, 1e5),
    ("spine_twist_damping_n_m_s_per_rad", 0.0, 1e3),
    ("neck_twist_stiffness_n_m_per_rad", 0.0, 1e5),
    ("neck_twist_damping_n_m_s_per_rad", 0.0, 1e3),
    ("muscle_shortening_m", 0.0, 0.2),
    ("muscle_stiffness_n_per_m", 0.0, 1e5),
    ("muscle_stiffness_both_n_per_m", 0.0, 1e5),
    ("muscle_damping_n_s_per_m", 0.0, 1e3),
    ("soleus_origin_posterior_m", 0.0, 0.5),
    ("soleus_origin_distal_m", 0.0, 0.5),
    ("gastrocnemius_origin_posterior_m", 0.0, 0.5),
    ("gastrocnemius_origin_proximal_m", 0.0, 0.5),
    ("insertion_posterior_m", 0.0, 0.5),
    ("insertion_distal_m", 0.0, 0.5),
    ("contact_stiffness_n_per_m", 1e3, 1e7),
    ("contact_damping_ratio", 0.0, 10.0),
    ("contact_reference_mass_kg", 0.01, 50.0),
    ("friction_coefficient", 0.0, 5.0),
    ("friction_slip_velocity_m_s", 1e-6, 1.0),
    ("joint_stop_stiffness_n_m_per_rad", 0.0, 1e6),
    ("joint_stop_damping_n_m_s_per_rad", 0.0, 1e4),
    ("tolerance", 1e-12, 1e-2),
    ("initial_step_s", 1e-12, 0.01),
    ("max_step_s", 1e-6, 0.05),
    ("min_step_s", 1e-15, 1e-4),
    ("t_max_s", 0.001, 10.0),
    ("max_steps", 1.0, 5e7),
];

impl Parameters {
    /// The allowed range `[min, max]` of a numeric parameter (see [`RANGES`]).
    pub fn range(name: &str) -> Option<(f64, f64)> {
        RANGES
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|&(_, lo, hi)| (lo, hi))
    }

    /// Every parameter by name with its value, in declaration order.
    pub fn entries(&self) -> Vec<(String, toml::Value)> {
        match toml::Value::try_from(self) {
            Ok(toml::Value::Table(t)) => t.into_iter().collect(),
            _ => Vec::new(),
        }
    }

    /// Parameter names.
    pub fn names() -> Vec<String> {
        Parameters::default()
            .entries()
            .into_iter()
            .map(|(k, _)| k)
            .collect()
    }

    /// Set the parameter `name` from its text `value` (a number, or `on`/`off` for
    /// the joint stops), then re-validate.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), ModelError> {
        let mut table = match toml::Value::try_from(&*self) {
            Ok(toml::Value::Table(t)) => t,
            _ => {
                return Err(ModelError::ParameterValue {
                    name: name.into(),
                    value: value.into(),
                    reason: "internal: parameters did not serialise".into(),
                })
            }
        };
        let bad = |reason: &str| ModelError::ParameterValue {
            name: name.into(),
            value: value.into(),
            reason: reason.into(),
        };
        let new = match table.get(name) {
            None => {
                return Err(ModelError::UnknownParameter {
                    name: name.into(),
                    known: Parameters::names().join(", "),
                })
            }
            Some(toml::Value::Float(_)) => toml::Value::Float(
                value
                    .trim()
                    .parse::<f64>()
                    .map_err(|_| bad("not a number"))?,
            ),
            Some(toml::Value::Integer(_)) => toml::Value::Integer(
                value
                    .trim()
                    .parse::<i64>()
                    .map_err(|_| bad("not a whole number"))?,
            ),
            Some(_) => toml::Value::String(value.trim().to_owned()),
        };
        table.insert(name.to_owned(), new);
        let p: Parameters = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| bad(e.message()))?;
        p.validate()?;
        *self = p;
        Ok(())
    }

    /// Check every value is finite, of its sign, and inside its allowed range
    /// ([`RANGES`]; [`ModelError::OutOfRange`] names the parameter, value and range).
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, v) in self.entries() {
            if let toml::Value::Float(x) = v {
                let nonneg = !matches!(name.as_str(), "gravity_m_s2");
                let bad = if !x.is_finite() {
                    Some("must be finite")
                } else if nonneg && x < 0.0 {
                    Some("must not be negative")
                } else {
                    None
                };
                if let Some(reason) = bad {
                    return Err(ModelError::ParameterValue {
                        name,
                        value: x.to_string(),
                        reason: reason.into(),
                    });
                }
            }
        }
        let positive = [
            ("tolerance", self.tolerance),
            ("initial_step_s", self.initial_step_s),
            ("max_step_s", self.max_step_s),
            ("min_step_s", self.min_step_s),
            ("t_max_s", self.t_max_s),
            (
                "friction_slip_velocity_m_s",
                self.friction_slip_velocity_m_s,
            ),
            ("contact_reference_mass_kg", self.contact_reference_mass_kg),
        ];
        for (name, x) in positive {
            if x.is_nan() || x <= 0.0 {
                return Err(ModelError::ParameterValue {
                    name: name.into(),
                    value: x.to_string(),
                    reason: "must be positive".into(),
                });
            }
        }
        for (name, v) in self.entries() {
            let x = match v {
                toml::Value::Float(x) => x,
                toml::Value::Integer(i) => i as f64,
                _ => continue,
            };
            let Some((min, max)) = Parameters::range(&name) else {
                continue;
            };
            if !(min..=max).contains(&x) {
                return Err(ModelError::OutOfRange {
                    name,
                    value: x,
                    min,
                    max,
                });
            }
        }
        if self.min_step_s > self.max_step_s {
            return Err(ModelError::ParameterValue {
                name: "min_step_s".into(),
                value: self.min_step_s.to_string(),
                reason: format!("exceeds max_step_s = {}", self.max_step_s),
            });
        }
        Ok(())
    }
}

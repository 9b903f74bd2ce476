//! What a run gives: its result (recoil, angle changes, start and end
//! configurations, statistics), its recorded frames, and the stick-figure segments.

use serde::Serialize;

use crate::angles::{Angles, Changes};
use crate::integrate::StopReason;
use crate::muscle::{Muscle, Side};

use super::SwingLift;

/// The pose of one body in a configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyPose {
    /// The body's name (e.g. `pelvis`, `thigh_r`).
    pub name: String,
    /// Body-frame origin (its proximal joint centre; the pelvis's centre) in the lab (m).
    pub origin_m: [f64; 3],
    /// Centre of mass in the lab (m).
    pub com_m: [f64; 3],
    /// Body-to-lab rotation as a unit quaternion (w, x, y, z).
    pub orientation_wxyz: [f64; 4],
}

/// A snapshot of the model: time, generalised coordinates and every body's pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Configuration {
    /// Simulation time of the snapshot (s; 0 at the start).
    pub time_s: f64,
    /// Generalised coordinates q (see [`crate::joint`]).
    pub coordinates: Vec<f64>,
    /// The pose of every body, in the model's body order ([`crate::model::index`]).
    pub bodies: Vec<BodyPose>,
}

/// A body drawn as a line from its proximal to its distal landmark (lab, m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// The body's name (e.g. `shank_l`).
    pub body: String,
    /// The proximal landmark in the lab (m).
    pub proximal_m: [f64; 3],
    /// The distal landmark in the lab (m).
    pub distal_m: [f64; 3],
}

/// Counters and extremes of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunStats {
    /// Accepted integration steps.
    pub steps: u64,
    /// Integration steps rejected by the error control and retried smaller.
    pub rejected_steps: u64,
    /// Evaluations of the equations of motion.
    pub function_evaluations: u64,
    /// Deepest floor penetration over all accepted states (m).
    pub max_penetration_m: f64,
    /// Least knee flexion of either leg over all accepted states (deg).
    pub min_knee_flexion_deg: f64,
    /// Knee flexion of either leg at the end, the lesser (deg).
    pub end_min_knee_flexion_deg: f64,
    /// Smallest accepted step (s).
    pub min_step_s: f64,
    /// Largest accepted step (s).
    pub max_step_s: f64,
}

/// The result of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// Name of the posture set the start posture came from (e.g. `equinus`).
    pub posture_set: String,
    /// Name of the start posture (e.g. `mid_stance`).
    pub posture: String,
    /// The muscle condition activated.
    pub muscle: Muscle,
    /// The simulated leg, whose angles are reported.
    pub side: Side,
    /// Whether the muscle length reached its new natural length before `t_max_s`.
    pub recoiled: bool,
    /// Why the integration stopped (recoil, time limit, or a step limit).
    pub stop_reason: StopReason,
    /// Time of the reading: the recoil, or `t_max_s` if none (s).
    pub recoil_time_s: f64,
    /// End minus start of the nine angles (deg, the paper's signs).
    pub changes_deg: Changes,
    /// Angles at the start (deg).
    pub start_deg: Angles,
    /// Angles at the reading (deg).
    pub end_deg: Angles,
    /// The start configuration (t = 0), for drawing.
    pub start: Configuration,
    /// The configuration at the reading, for drawing.
    pub end: Configuration,
    /// Integration work and the penetration and knee-flexion extremes of the run.
    pub stats: RunStats,
    /// How the swing leg was lifted because its foot would have started below the
    /// floor ([`super::Model::start`]); absent (and not serialised) otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub swing_lift: Option<SwingLift>,
}

/// One recorded instant of a run, for drawing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frame {
    /// The configuration at this instant.
    pub configuration: Configuration,
    /// The nine reported angles at this instant (deg, absolute, not changes).
    pub angles_deg: Angles,
}

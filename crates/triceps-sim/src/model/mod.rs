//! The 13-segment body of Brunner et al. (2008), its start configurations, and the
//! runs: activate a muscle, integrate to recoil, read the angles.

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::Serialize;

use crate::angles::{self, Angles, LegFrames};
use crate::body::{Body, Shape};
use crate::contact::{ContactLaw, ContactPoint};
use crate::error::{ModelError, SimError};
use crate::integrate::{
    self, Event, IntegrationStats, Observer, OdeSystem, StepControl, StopReason,
};
use crate::joint::{Joint, JointKind};
use crate::multibody::{BodyKinematics, Multibody};
use crate::muscle::{Muscle, Side};
use crate::params::{JointStop, Parameters};
use crate::posture::{AnkleSetting, LegAngles, Posture, PostureSet};
use crate::spring::{JointLimit, LimitSide, SpringDamper, SpringLaw, TwistSpring};

mod result;
mod run;
mod start;

pub use result::{BodyPose, Configuration, Frame, RunResult, RunStats, Segment};
pub use run::Dynamics;
pub use start::{Start, SwingLift, START_CONTACT_SLACK_M, SWING_LIFT_MAX, SWING_LIFT_SCAN_STEP};

/// One row of the paper's Table 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentSpec {
    /// Segment name without side (`upper_arm`, not `upper_arm_r`); the paired segments
    /// use the same row on both sides.
    pub name: &'static str,
    /// Mass (kg).
    pub mass: f64,
    /// The uniform-density solid the segment is (sizes in m), from which its centre of
    /// mass and inertia follow.
    pub shape: Shape,
}

/// Brunner et al. (2008), Table 1: 45 kg, 1.60 m, uniform density.
pub const TABLE1: [SegmentSpec; 8] = [
    SegmentSpec {
        name: "head",
        mass: 3.28,
        shape: Shape::Sphere { radius: 0.10 },
    },
    SegmentSpec {
        name: "trunk",
        mass: 15.70,
        shape: Shape::Box {
            ap: 0.18,
            ml: 0.30,
            height: 0.30,
        },
    },
    SegmentSpec {
        name: "pelvis",
        mass: 7.11,
        shape: Shape::Box {
            ap: 0.12,
            ml: 0.24,
            height: 0.16,
        },
    },
    SegmentSpec {
        name: "upper_arm",
        mass: 1.17,
        shape: Shape::Cylinder {
            radius: 0.04,
            length: 0.28,
        },
    },
    SegmentSpec {
        name: "forearm",
        mass: 1.03,
        shape: Shape::Cylinder {
            radius: 0.035,
            length: 0.30,
        },
    },
    SegmentSpec {
        name: "thigh",
        mass: 4.63,
        shape: Shape::Cylinder {
            radius: 0.06,
            length: 0.35,
        },
    },
    SegmentSpec {
        name: "shank",
        mass: 1.98,
        shape: Shape::Cylinder {
            radius: 0.045,
            length: 0.36,
        },
    },
    SegmentSpec {
        name: "foot",
        mass: 0.67,
        shape: Shape::Box {
            ap: 0.24,
            ml: 0.08,
            height: 0.06,
        },
    },
];

fn spec(name: &str) -> SegmentSpec {
    *TABLE1.iter().find(|s| s.name == name).expect("Table 1 row")
}

/// Body indices of the 13-segment model.
pub mod index {
    /// The pelvis: the floating base, first in the tree.
    pub const PELVIS: usize = 0;
    /// The trunk, on the pelvis by a spherical-plus-slide joint.
    pub const TRUNK: usize = 1;
    /// The head, on the trunk by a spherical-plus-slide joint.
    pub const HEAD: usize = 2;
    /// Right upper arm (spherical shoulder on the trunk).
    pub const UPPER_ARM_R: usize = 3;
    /// Right forearm with hand (revolute elbow).
    pub const FOREARM_R: usize = 4;
    /// Left upper arm (spherical shoulder on the trunk).
    pub const UPPER_ARM_L: usize = 5;
    /// Left forearm with hand (revolute elbow).
    pub const FOREARM_L: usize = 6;
    /// Right thigh (spherical hip on the pelvis).
    pub const THIGH_R: usize = 7;
    /// Right shank (revolute knee).
    pub const SHANK_R: usize = 8;
    /// Right foot (revolute ankle); carries four sole contact points.
    pub const FOOT_R: usize = 9;
    /// Left thigh (spherical hip on the pelvis).
    pub const THIGH_L: usize = 10;
    /// Left shank (revolute knee).
    pub const SHANK_L: usize = 11;
    /// Left foot (revolute ankle); carries four sole contact points.
    pub const FOOT_L: usize = 12;
}

/// (thigh, shank, foot) body indices of a side.
pub fn leg_bodies(side: Side) -> (usize, usize, usize) {
    match side {
        Side::Right => (index::THIGH_R, index::SHANK_R, index::FOOT_R),
        Side::Left => (index::THIGH_L, index::SHANK_L, index::FOOT_L),
    }
}

fn length_of(shape: Shape) -> f64 {
    match shape {
        Shape::Cylinder { length, .. } => length,
        Shape::Box { height, .. } => height,
        Shape::Sphere { radius } => 2.0 * radius,
    }
}

/// Where a muscle attaches on one side (body, body-frame point).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Attachments {
    soleus_origin: (usize, Vector3<f64>),
    gastrocnemius_origin: (usize, Vector3<f64>),
    insertion: (usize, Vector3<f64>),
}

/// The body model for one parameter set.
#[derive(Debug, Clone)]
pub struct Model {
    params: Parameters,
    mb: Multibody,
    springs: Vec<SpringDamper>,
    twists: Vec<TwistSpring>,
    limits: Vec<JointLimit>,
    contacts: Vec<ContactPoint>,
    contact_law: ContactLaw,
    attachments: [Attachments; 2],
    /// Proximal and distal landmark of every body (body frame), for drawing.
    landmarks: Vec<(Vector3<f64>, Vector3<f64>)>,
    contact: ContactMode,
}

/// Whether the floor acts (off only for conservation tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ContactMode {
    /// The floor acts at the sole contact points (every real run).
    On,
    /// No floor: the body floats, so energy and momentum can be checked for
    /// conservation.
    Off,
}

/// How the muscles are activated in a run: (muscle, side) pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Activation {
    /// The muscles activated at t = 0, each on its side; [`Muscle::Both`] adds
    /// soleus and gastrocnemius, each at the both-muscles stiffness.
    pub muscles: Vec<(Muscle, Side)>,
}

fn side_index(side: Side) -> usize {
    match side {
        Side::Right => 0,
        Side::Left => 1,
    }
}

fn quat_wxyz(r: &Matrix3<f64>) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_matrix(r);
    let q = q.quaternion();
    [q.w, q.i, q.j, q.k]
}

impl Model {
    /// Build the 13-segment model for `params` (validated).
    pub fn new(params: Parameters) -> Result<Self, ModelError> {
        params.validate()?;
        let p = &params;
        let deg = |x: f64| x.to_radians();
        let mut bodies = Vec::new();
        let mut joints = Vec::new();
        let mut landmarks = Vec::new();
        let ident = Rotation3::identity();
        let z = Vector3::z();
        let y = Vector3::y();

        // Pelvis: floating base, origin at its centre.
        let pel = spec("pelvis");
        let pel_h = length_of(pel.shape);
        bodies.push(Body::from_shape(
            "pelvis",
            pel.mass,
            pel.shape,
            Vector3::zeros(),
            ident,
        ));
        joints.push(Joint {
            kind: JointKind::Free,
            parent: None,
            parent_point: Vector3::zeros(),
            rest: ident,
        });
        landmarks.push((
            Vector3::new(0.0, -p.hip_half_width_m, -pel_h / 2.0),
            Vector3::new(0.0, p.hip_half_width_m, -pel_h / 2.0),
        ));

        // Trunk: spherical + slide on the pelvis's upper face; origin at its lower face.
        let tr = spec("trunk");
        let tr_h = length_of(tr.shape);
        bodies.push(Body::from_shape(
            "trunk",
            tr.mass,
            tr.shape,
            Vector3::new(0.0, 0.0, tr_h / 2.0),
            ident,
        ));
        joints.push(Joint {
            kind: JointKind::SphericalSlide { axis: z },
            parent: Some(index::PELVIS),
            parent_point: Vector3::new(0.0, 0.0, pel_h / 2.0),
            rest: ident,
        });
        landmarks.push((Vector3::zeros(), Vector3::new(0.0, 0.0, tr_h)));

        // Head: spherical + slide on the trunk's upper face; origin at the sphere's
        // lowest point.
        let hd = spec("head");
        let r_head = match hd.shape {
            Shape::Sphere { radius } => radius,
            _ => unreachable!("Table 1 head is a sphere"),
        };
        bodies.push(Body::from_shape(
            "head",
            hd.mass,
            hd.shape,
            Vector3::new(0.0, 0.0, r_head),
            ident,
        ));
        joints.push(Joint {
            kind: JointKind::SphericalSlide { axis: z },
            parent: Some(index::TRUNK),
            parent_point: Vector3::new(0.0, 0.0, tr_h),
            rest: ident,
        });
        landmarks.push((Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0 * r_head)));

        // Arms, right then left.
        let ua = spec("upper_arm");
        let fa = spec("forearm");
        for side in [Side::Right, Side::Left] {
            let s = side.y_sign();
            let l_ua = length_of(ua.shape);
            let l_fa = length_of(fa.shape);
            bodies.push(Body::from_shape(
                &format!("upper_arm_{}", side.letter().to_lowercase()),
                ua.mass,
                ua.shape,
                Vector3::new(0.0, 0.0, -l_ua / 2.0),
                ident,
            ));
            joints.push(Joint {
                kind: JointKind::Spherical,
                parent: Some(index::TRUNK),
                parent_point: Vector3::new(0.0, s * p.shoulder_half_width_m, tr_h),
                rest: ident,
            });
            landmarks.push((Vector3::zeros(), Vector3::new(0.0, 0.0, -l_ua)));
            bodies.push(Body::from_shape(
                &format!("forearm_{}", side.letter().to_lowercase()),
                fa.mass,
                fa.shape,
                Vector3::new(0.0, 0.0, -l_fa / 2.0),
                ident,
            ));
            joints.push(Joint {
                kind: JointKind::Revolute { axis: y },
                parent: Some(bodies.len() - 2),
                parent_point: Vector3::new(0.0, 0.0, -l_ua),
                rest: ident,
            });
            landmarks.push((Vector3::zeros(), Vector3::new(0.0, 0.0, -l_fa)));
        }

        // Legs, right then left.
        let th = spec("thigh");
        let sh = spec("shank");
        let ft = spec("foot");
        let (foot_ap, foot_h) = match ft.shape {
            Shape::Box { ap, height, .. } => (ap, height),
            _ => unreachable!("Table 1 foot is a box"),
        };
        let foot_ml = match ft.shape {
            Shape::Box { ml, .. } => ml,
            _ => unreachable!(),
        };
        let valgus = deg(p.knee_valgus_deg);
        let mut attachments = Vec::new();
        let mut contacts = Vec::new();
        for side in [Side::Right, Side::Left] {
            let s = side.y_sign();
            let l_th = length_of(th.shape);
            let l_sh = length_of(sh.shape);
            // Knee centre from the hip: leans `valgus` medially (towards −s·Y... i.e.
            // towards the midline) from hip to knee.
            let knee = Vector3::new(0.0, -s * valgus.sin(), -valgus.cos()) * l_th;
            let thigh_i = bodies.len();
            bodies.push(Body::from_shape(
                &format!("thigh_{}", side.letter().to_lowercase()),
                th.mass,
                th.shape,
                knee / 2.0,
                Rotation3::from_axis_angle(&Vector3::x_axis(), -s * valgus),
            ));
            joints.push(Joint {
                kind: JointKind::Spherical,
                parent: Some(index::PELVIS),
                parent_point: Vector3::new(0.0, s * p.hip_half_width_m, -pel_h / 2.0),
                rest: ident,
            });
            landmarks.push((Vector3::zeros(), knee));
            let shank_i = bodies.len();
            bodies.push(Body::from_shape(
                &format!("shank_{}", side.letter().to_lowercase()),
                sh.mass,
                sh.shape,
                Vector3::new(0.0, 0.0, -l_sh / 2.0),
                ident,
            ));
            joints.push(Joint {
                kind: JointKind::Revolute { axis: y },
                parent: Some(thigh_i),
                parent_point: knee,
                rest: ident,
            });
            landmarks.push((Vector3::zeros(), Vector3::new(0.0, 0.0, -l_sh)));
            let foot_i = bodies.len();
            let heel_x = -p.ankle_to_heel_m;
            let toe_x = heel_x + foot_ap;
            let sole_z = -p.ankle_height_m;
            bodies.push(Body::from_shape(
                &format!("foot_{}", side.letter().to_lowercase()),
                ft.mass,
                ft.shape,
                Vector3::new(heel_x + foot_ap / 2.0, 0.0, sole_z + foot_h / 2.0),
                ident,
            ));
            // Toe-out: the foot's long axis turned externally (towards the side) by
            // `toe_out_deg` about the vertical.
            joints.push(Joint {
                kind: JointKind::Revolute { axis: y },
                parent: Some(shank_i),
                parent_point: Vector3::new(0.0, 0.0, -l_sh),
                rest: Rotation3::from_axis_angle(&Vector3::z_axis(), s * deg(p.toe_out_deg)),
            });
            landmarks.push((
                Vector3::new(heel_x, 0.0, sole_z),
                Vector3::new(toe_x, 0.0, sole_z),
            ));
            for (cx, cy) in [(heel_x, -1.0), (heel_x, 1.0), (toe_x, -1.0), (toe_x, 1.0)] {
                contacts.push(ContactPoint {
                    body: foot_i,
                    local: Vector3::new(cx, cy * foot_ml / 2.0, sole_z),
                });
            }
            let up = -knee / l_th; // unit, knee towards hip
            attachments.push(Attachments {
                soleus_origin: (
                    shank_i,
                    Vector3::new(-p.soleus_origin_posterior_m, 0.0, -p.soleus_origin_distal_m),
                ),
                gastrocnemius_origin: (
                    thigh_i,
                    knee + up * p.gastrocnemius_origin_proximal_m
                        + Vector3::new(-p.gastrocnemius_origin_posterior_m, 0.0, 0.0),
                ),
                insertion: (
                    foot_i,
                    Vector3::new(-p.insertion_posterior_m, 0.0, -p.insertion_distal_m),
                ),
            });
        }
        let mb = Multibody::new(bodies, joints)?;

        // Spine and neck springs, natural length = length in the (upright) start.
        let mut springs = Vec::new();
        for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let (x, yy) = (sx * p.spine_spring_ap_m, sy * p.spine_spring_ml_m);
            springs.push(SpringDamper {
                body_a: index::PELVIS,
                point_a: Vector3::new(x, yy, pel_h / 2.0),
                body_b: index::TRUNK,
                point_b: Vector3::new(x, yy, 0.0),
                stiffness: p.spine_spring_stiffness_n_per_m,
                damping: p.spring_damping_n_s_per_m,
                natural_length: p.pelvis_trunk_gap_m,
                law: SpringLaw::Linear,
            });
        }
        for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let (x, yy) = (sx * p.neck_spring_ap_m, sy * p.neck_spring_ml_m);
            let rho2 = x * x + yy * yy;
            if rho2 >= r_head * r_head {
                return Err(ModelError::ParameterValue {
                    name: "neck_spring_ap_m".into(),
                    value: format!(
                        "{} (with neck_spring_ml_m {})",
                        p.neck_spring_ap_m, p.neck_spring_ml_m
                    ),
                    reason: format!(
                        "neck spring points must lie under the head sphere (radius {r_head} m)"
                    ),
                });
            }
            let zh = r_head - (r_head * r_head - rho2).sqrt();
            springs.push(SpringDamper {
                body_a: index::TRUNK,
                point_a: Vector3::new(x, yy, tr_h),
                body_b: index::HEAD,
                point_b: Vector3::new(x, yy, zh),
                stiffness: p.neck_spring_stiffness_n_per_m,
                damping: p.spring_damping_n_s_per_m,
                natural_length: p.trunk_head_gap_m + zh,
                law: SpringLaw::Linear,
            });
        }
        let twists = vec![
            TwistSpring {
                body: index::TRUNK,
                axis: z,
                stiffness: p.spine_twist_stiffness_n_m_per_rad,
                damping: p.spine_twist_damping_n_m_s_per_rad,
            },
            TwistSpring {
                body: index::HEAD,
                axis: z,
                stiffness: p.neck_twist_stiffness_n_m_per_rad,
                damping: p.neck_twist_damping_n_m_s_per_rad,
            },
        ];
        let mut limits = Vec::new();
        if p.knee_stop == JointStop::On {
            for b in [index::SHANK_R, index::SHANK_L] {
                limits.push(JointLimit {
                    body: b,
                    limit: 0.0,
                    side: LimitSide::Lower,
                    stiffness: p.joint_stop_stiffness_n_m_per_rad,
                    damping: p.joint_stop_damping_n_m_s_per_rad,
                });
            }
        }
        if p.elbow_stop == JointStop::On {
            for b in [index::FOREARM_R, index::FOREARM_L] {
                limits.push(JointLimit {
                    body: b,
                    limit: 0.0,
                    side: LimitSide::Upper,
                    stiffness: p.joint_stop_stiffness_n_m_per_rad,
                    damping: p.joint_stop_damping_n_m_s_per_rad,
                });
            }
        }
        let contact_law = ContactLaw {
            stiffness: p.contact_stiffness_n_per_m,
            damping: 2.0
                * p.contact_damping_ratio
                * (p.contact_stiffness_n_per_m * p.contact_reference_mass_kg).sqrt(),
            friction: p.friction_coefficient,
            slip_velocity: p.friction_slip_velocity_m_s,
        };
        Ok(Self {
            params,
            mb,
            springs,
            twists,
            limits,
            contacts,
            contact_law,
            attachments: [attachments[0], attachments[1]],
            landmarks,
            contact: ContactMode::On,
        })
    }

    /// The parameters in force.
    pub fn parameters(&self) -> &Parameters {
        &self.params
    }
    /// The multibody tree.
    pub fn multibody(&self) -> &Multibody {
        &self.mb
    }
    /// The floor's contact points.
    pub fn contact_points(&self) -> &[ContactPoint] {
        &self.contacts
    }
    /// Switch the floor on or off (off: conservation checks in free flight).
    pub fn with_contact(mut self, mode: ContactMode) -> Self {
        self.contact = mode;
        self
    }

    fn muscle_springs(&self, activation: &Activation, k: &BodyKinematics) -> Vec<SpringDamper> {
        let p = &self.params;
        let mut out = Vec::new();
        for &(muscle, side) in &activation.muscles {
            let att = &self.attachments[side_index(side)];
            let stiffness = if muscle == Muscle::Both {
                p.muscle_stiffness_both_n_per_m
            } else {
                p.muscle_stiffness_n_per_m
            };
            for part in muscle.parts() {
                let origin = match part {
                    Muscle::Soleus => att.soleus_origin,
                    _ => att.gastrocnemius_origin,
                };
                let mut s = SpringDamper {
                    body_a: origin.0,
                    point_a: origin.1,
                    body_b: att.insertion.0,
                    point_b: att.insertion.1,
                    stiffness,
                    damping: p.muscle_damping_n_s_per_m,
                    natural_length: 0.0,
                    law: SpringLaw::TensionOnly,
                };
                s.natural_length = s.length(&self.mb, k) - p.muscle_shortening_m;
                out.push(s);
            }
        }
        out
    }

    /// Configuration snapshot of the state `q` at `time_s`.
    pub fn configuration(&self, time_s: f64, q: &[f64]) -> Configuration {
        let v = vec![0.0; self.mb.nv()];
        let mut k = self.mb.kinematics_buffer();
        self.mb.kinematics(q, &v, &mut k);
        self.configuration_from(time_s, q, &k)
    }

    fn configuration_from(&self, time_s: f64, q: &[f64], k: &BodyKinematics) -> Configuration {
        Configuration {
            time_s,
            coordinates: q.to_vec(),
            bodies: self
                .mb
                .bodies()
                .iter()
                .enumerate()
                .map(|(i, b)| BodyPose {
                    name: b.name.clone(),
                    origin_m: k.origin[i].into(),
                    com_m: k.com[i].into(),
                    orientation_wxyz: quat_wxyz(&k.rot[i]),
                })
                .collect(),
        }
    }

    /// Every body as a line between its landmarks (lab, m), for stick figures:
    /// pelvis right hip → left hip; trunk and head bottom → top; arms and legs
    /// proximal joint → distal joint (forearm to the hand's end); feet heel → toe.
    pub fn segments(&self, config: &Configuration) -> Vec<Segment> {
        config
            .bodies
            .iter()
            .zip(self.landmarks.iter())
            .map(|(b, (a, d))| {
                let [w, x, y, z] = b.orientation_wxyz;
                let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    w, x, y, z,
                ));
                let o = Vector3::from(b.origin_m);
                Segment {
                    body: b.name.clone(),
                    proximal_m: (o + r * a).into(),
                    distal_m: (o + r * d).into(),
                }
            })
            .collect()
    }

    /// The nine angles (deg) of `config` read for `side`, the foot-inclination sign
    /// taken against the foot's heading in `start`.
    pub fn reported_angles(
        &self,
        config: &Configuration,
        start: &Configuration,
        side: Side,
    ) -> Angles {
        let v = vec![0.0; self.mb.nv()];
        let mut k = self.mb.kinematics_buffer();
        self.mb.kinematics(&start.coordinates, &v, &mut k);
        let heading = angles::heading(&self.frames(&k, side).foot);
        self.mb.kinematics(&config.coordinates, &v, &mut k);
        angles::reported(&self.frames(&k, side), side, &heading)
    }

    fn frames(&self, k: &BodyKinematics, side: Side) -> LegFrames {
        let (thigh, shank, foot) = leg_bodies(side);
        LegFrames {
            pelvis: k.rot[index::PELVIS],
            thigh: k.rot[thigh],
            shank: k.rot[shank],
            foot: k.rot[foot],
            ankle_rest: *self.mb.joints()[foot].rest.matrix(),
        }
    }
}

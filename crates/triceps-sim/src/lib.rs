//! # triceps-sim
//!
//! A forward-dynamics model of the body contracting soleus and gastrocnemius against
//! the floor, after Brunner, Dreher, Romkes & Frigo, *Effects of plantarflexion on
//! pelvis and lower limb kinematics*, Gait & Posture 28 (2008) 150–156: 13 rigid
//! segments (Table 1), a floating pelvis, spherical hips and shoulders, revolute
//! knees, elbows and ankles, spherical-plus-slide spine and neck held by springs,
//! tension-only spring/damper muscles, unilateral ground contact with friction, and
//! the Kutta–Merson adaptive integrator. The specification is `docs/specification/model.md`; the user
//! documentation, with the equations and every default, is `docs/model.md`.
//!
//! Main types:
//! - [`Parameters`]: every number the paper does not fix, by name (serde).
//! - [`Model`]: the body built for a parameter set; [`Model::run`],
//!   [`Model::sweep`], [`Model::run_recorded`] (trajectories), [`Model::segments`]
//!   (stick-figure lines).
//! - [`PostureLibrary`] / [`PostureSet`] / [`Posture`]: start postures as data.
//! - [`RunResult`]: recoil flag and time, the nine angle [`Changes`], start and end
//!   [`Configuration`]s, [`RunStats`].
//! - [`Muscle`], [`Side`], [`StopReason`]: choices and outcomes as enums.
//!
//! ```
//! use triceps_sim::{Model, Muscle, Parameters, PostureLibrary, Side};
//!
//! let model = Model::new(Parameters::default())?;
//! let postures = PostureLibrary::builtin()?;
//! let standing = postures.set("equinus")?.posture("standing").unwrap();
//! let run = model.run(standing, Muscle::Soleus, Side::Right)?;
//! assert!(run.recoiled);
//! // Soleus plantarflexes the ankle.
//! assert!(run.changes_deg.ankle_plantarflexion > 0.0);
//! // Stick-figure lines of the end configuration (lab frame, m).
//! let lines = model.segments(&run.end);
//! assert_eq!(lines.len(), 13);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The library never prints; progress and trajectories come back as data.

pub mod angles;
pub mod body;
pub mod claims;
pub mod contact;
pub mod error;
pub mod integrate;
pub mod joint;
pub mod model;
pub mod multibody;
pub mod muscle;
pub mod params;
pub mod posture;
pub mod sensitivity;
pub mod simulate;
pub mod spring;
pub mod summary_vars;

pub use angles::{Angles, Changes};
pub use error::{ModelError, PostureError, SimError};
pub use integrate::StopReason;
pub use model::{
    Activation, BodyPose, Configuration, ContactMode, Frame, Model, RunResult, RunStats, Segment,
    Start, SwingLift,
};
pub use muscle::{Muscle, Side};
pub use params::{JointStop, Parameters};
pub use posture::{OtherLeg, Posture, PostureLibrary, PostureSet, BUILTIN_POSTURES};

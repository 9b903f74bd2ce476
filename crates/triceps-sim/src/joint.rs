//! Joints of the kinematic tree and how their coordinates map to motion.
//!
//! Generalised coordinates `q` and velocities `v` (Featherstone's reduced
//! coordinates):
//!
//! | kind | q (count) | v (count) |
//! |---|---|---|
//! | [`JointKind::Free`] | position (3, lab), unit quaternion w,x,y,z (4) | linear velocity of the body origin (3, lab axes), angular velocity (3, body axes) |
//! | [`JointKind::Spherical`] | unit quaternion (4) | angular velocity relative to the parent (3, child axes) |
//! | [`JointKind::SphericalSlide`] | unit quaternion (4), slide s (1, m) | relative angular velocity (3, child axes), ṡ (1) |
//! | [`JointKind::Revolute`] | angle θ (1, rad) | θ̇ (1) |
//!
//! A child's orientation is `R_child = R_parent · rest · R_joint(q)`; its origin is the
//! joint centre `J = O_parent + R_parent·parent_point`, moved along the slide axis by
//! `s` for a spherical-plus-slide joint: `O_child = J + R_child·axis·s`.

use nalgebra::{Rotation3, Vector3};

/// The kind of a joint and its kind-specific data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Six degrees of freedom (the floating base).
    Free,
    /// Three rotations about the joint centre.
    Spherical,
    /// Three rotations about the joint centre and a slide along `axis` (unit vector,
    /// child frame), which turns with the child.
    SphericalSlide {
        /// The slide direction (unit vector, child frame).
        axis: Vector3<f64>,
    },
    /// One rotation about `axis` (unit vector, joint frame = child frame).
    Revolute {
        /// The hinge axis (unit vector, joint frame = child frame); positive angles
        /// turn the child right-handed about it.
        axis: Vector3<f64>,
    },
}

impl JointKind {
    /// Number of position coordinates.
    pub fn nq(&self) -> usize {
        match self {
            JointKind::Free => 7,
            JointKind::Spherical => 4,
            JointKind::SphericalSlide { .. } => 5,
            JointKind::Revolute { .. } => 1,
        }
    }

    /// Number of velocity coordinates (degrees of freedom).
    pub fn nv(&self) -> usize {
        match self {
            JointKind::Free => 6,
            JointKind::Spherical => 3,
            JointKind::SphericalSlide { .. } => 4,
            JointKind::Revolute { .. } => 1,
        }
    }
}

/// A joint joining a body to its parent (or to the lab when `parent` is `None`).
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Which degrees of freedom the joint allows, with their axes.
    pub kind: JointKind,
    /// Parent body index; `None` joins the body to the lab frame.
    pub parent: Option<usize>,
    /// The joint centre in the parent's frame (m); ignored for [`JointKind::Free`].
    pub parent_point: Vector3<f64>,
    /// Orientation of the joint frame in the parent's frame (the neutral relative
    /// orientation: identity joint coordinates give `R_child = R_parent · rest`).
    pub rest: Rotation3<f64>,
}

/// One degree of freedom's instantaneous motion in the lab frame: a rotation about
/// `axis` through `pivot`, or a translation along `axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DofMotion {
    /// A rotation about a line through a point.
    Rotation {
        /// The rotation axis (unit vector, lab).
        axis: Vector3<f64>,
        /// A point on the axis (lab, m).
        pivot: Vector3<f64>,
    },
    /// A translation.
    Translation {
        /// The direction of motion (unit vector, lab).
        axis: Vector3<f64>,
    },
}

impl DofMotion {
    /// Linear velocity per unit generalised velocity of the lab point `x` (m/s per unit).
    #[inline]
    pub fn linear_at(&self, x: &Vector3<f64>) -> Vector3<f64> {
        match self {
            DofMotion::Rotation { axis, pivot } => axis.cross(&(x - pivot)),
            DofMotion::Translation { axis } => *axis,
        }
    }

    /// Angular velocity per unit generalised velocity (rad/s per unit).
    #[inline]
    pub fn angular(&self) -> Vector3<f64> {
        match self {
            DofMotion::Rotation { axis, .. } => *axis,
            DofMotion::Translation { .. } => Vector3::zeros(),
        }
    }
}

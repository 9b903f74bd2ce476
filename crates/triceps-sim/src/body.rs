//! Rigid bodies: shapes of uniform density, their mass, centre of mass and inertia.
//!
//! The 13 segments of Brunner et al. (2008), Table 1, are boxes, cylinders and a
//! sphere of uniform density; [`Shape::inertia_about_centre`] gives the closed-form
//! inertia tensor of each shape about its centroid, in the shape's own axes (a
//! cylinder's axis and a box's "height" along local Z).

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::Serialize;

/// A solid of uniform density. Lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Shape {
    /// Solid sphere of radius `radius` (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Solid box; `ap` along local X, `ml` along local Y, `height` along local Z (m).
    Box {
        /// Anteroposterior depth, along local X (m).
        ap: f64,
        /// Mediolateral width, along local Y (m).
        ml: f64,
        /// Height, along local Z (m).
        height: f64,
    },
    /// Solid circular cylinder of `radius` and `length` (m), its axis along local Z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along the axis, local Z (m).
        length: f64,
    },
}

impl Shape {
    /// Inertia tensor (kg·m²) of a solid of mass `mass` (kg) about its centroid, in
    /// the shape's axes. Closed forms: sphere 2/5·m·r²; box m/12·(b²+c²);
    /// cylinder m/12·(3r²+l²) transverse, m·r²/2 axial.
    pub fn inertia_about_centre(&self, mass: f64) -> Matrix3<f64> {
        match *self {
            Shape::Sphere { radius } => Matrix3::identity() * (0.4 * mass * radius * radius),
            Shape::Box { ap, ml, height } => Matrix3::from_diagonal(&Vector3::new(
                mass / 12.0 * (ml * ml + height * height),
                mass / 12.0 * (ap * ap + height * height),
                mass / 12.0 * (ap * ap + ml * ml),
            )),
            Shape::Cylinder { radius, length } => {
                let t = mass / 12.0 * (3.0 * radius * radius + length * length);
                Matrix3::from_diagonal(&Vector3::new(t, t, 0.5 * mass * radius * radius))
            }
        }
    }

    /// Volume (m³).
    pub fn volume(&self) -> f64 {
        match *self {
            Shape::Sphere { radius } => 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
            Shape::Box { ap, ml, height } => ap * ml * height,
            Shape::Cylinder { radius, length } => std::f64::consts::PI * radius * radius * length,
        }
    }
}

/// One rigid body of the tree, described in its own body frame (whose origin is the
/// body's proximal joint centre, or its centre of mass for the floating base).
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name (e.g. `thigh_r`).
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in body-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The solid the mass and inertia came from, with its placement in the body
    /// frame (centroid `com`, axes rotated by `shape_axes`), kept for drawing and checks.
    pub shape: Shape,
    /// Orientation of the shape's axes in the body frame.
    pub shape_axes: Rotation3<f64>,
}

impl Body {
    /// A body made of `shape` with mass `mass` (kg), its centroid at `com` (m, body
    /// frame) and the shape's axes rotated by `shape_axes` relative to the body frame.
    pub fn from_shape(
        name: &str,
        mass: f64,
        shape: Shape,
        com: Vector3<f64>,
        shape_axes: Rotation3<f64>,
    ) -> Self {
        let local = shape.inertia_about_centre(mass);
        let r = shape_axes.matrix();
        Self {
            name: name.to_owned(),
            mass,
            com,
            inertia: r * local * r.transpose(),
            shape,
            shape_axes,
        }
    }
}

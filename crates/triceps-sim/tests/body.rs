//! Masses and inertias of Table 1 (Brunner et al. 2008) from the shapes, checked
//! against an independent midpoint-rule quadrature of uniform-density solids.

use nalgebra::{Matrix3, Vector3};
use triceps_sim::body::Shape;
use triceps_sim::model::{index, TABLE1};
use triceps_sim::{Model, Parameters};

/// Relative accuracy of the 80³-cell midpoint quadrature of the inertia integrals
/// (its error is O(h²) ≈ 1e-4 for these shapes; curved boundaries add cell noise).
const QUADRATURE_REL_TOL: f64 = 2e-3;

/// Inertia about the centroid by quadrature: I = ρ∫(|r|²E − r rᵀ) dV, with ρ = m/V
/// from the counted cells (so the mass is exact by construction of ρ).
fn quadrature_inertia(shape: Shape, mass: f64) -> Matrix3<f64> {
    let n = 80;
    let (hx, hy, hz) = match shape {
        Shape::Sphere { radius } => (radius, radius, radius),
        Shape::Box { ap, ml, height } => (ap / 2.0, ml / 2.0, height / 2.0),
        Shape::Cylinder { radius, length } => (radius, radius, length / 2.0),
    };
    let inside = |p: Vector3<f64>| match shape {
        Shape::Sphere { radius } => p.norm() <= radius,
        Shape::Box { .. } => true,
        Shape::Cylinder { radius, .. } => p.x * p.x + p.y * p.y <= radius * radius,
    };
    let mut sum = Matrix3::zeros();
    let mut count = 0usize;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let p = Vector3::new(
                    -hx + (i as f64 + 0.5) * 2.0 * hx / n as f64,
                    -hy + (j as f64 + 0.5) * 2.0 * hy / n as f64,
                    -hz + (k as f64 + 0.5) * 2.0 * hz / n as f64,
                );
                if inside(p) {
                    count += 1;
                    sum += Matrix3::identity() * p.norm_squared() - p * p.transpose();
                }
            }
        }
    }
    sum * (mass / count as f64)
}

#[test]
fn table1_masses_sum_to_45_05_kg() {
    let model = Model::new(Parameters::default()).unwrap();
    let mb = model.multibody();
    assert_eq!(mb.bodies().len(), 13);
    // Paper, Table 1: 3.28 + 15.70 + 7.11 + 2·(1.17 + 1.03 + 4.63 + 1.98 + 0.67).
    approx::assert_abs_diff_eq!(mb.total_mass(), 45.05, epsilon = 1e-12);
    let expect = [
        ("pelvis", 7.11),
        ("trunk", 15.70),
        ("head", 3.28),
        ("upper_arm_r", 1.17),
        ("forearm_r", 1.03),
        ("upper_arm_l", 1.17),
        ("forearm_l", 1.03),
        ("thigh_r", 4.63),
        ("shank_r", 1.98),
        ("foot_r", 0.67),
        ("thigh_l", 4.63),
        ("shank_l", 1.98),
        ("foot_l", 0.67),
    ];
    for (name, m) in expect {
        let i = mb
            .body_index(name)
            .unwrap_or_else(|| panic!("no body {name}"));
        approx::assert_abs_diff_eq!(mb.bodies()[i].mass, m, epsilon = 1e-12);
    }
    assert_eq!(mb.nv(), 32, "32 degrees of freedom");
}

#[test]
fn closed_form_inertias_match_quadrature() {
    for row in TABLE1 {
        let closed = row.shape.inertia_about_centre(row.mass);
        let quad = quadrature_inertia(row.shape, row.mass);
        let scale = closed.norm();
        assert!(
            (closed - quad).norm() / scale < QUADRATURE_REL_TOL,
            "{}: closed {closed} quadrature {quad}",
            row.name
        );
    }
}

#[test]
fn body_inertias_are_the_shapes_placed_in_the_body_frames() {
    let p = Parameters::default();
    let model = Model::new(p.clone()).unwrap();
    let mb = model.multibody();
    // The thigh's cylinder lies along hip→knee, leaning `knee_valgus_deg` medially;
    // its frame is parallel to the pelvis's. Expected: quadrature inertia rotated by
    // the independently built rotation taking local Z to the hip→knee line.
    for (thigh, medial) in [(index::THIGH_R, 1.0), (index::THIGH_L, -1.0)] {
        let b = &mb.bodies()[thigh];
        let v = p.knee_valgus_deg.to_radians();
        let axis = Vector3::new(0.0, medial * v.sin(), -v.cos());
        let z = Vector3::z();
        let rot = nalgebra::Rotation3::rotation_between(&z, &axis).unwrap();
        let row = TABLE1.iter().find(|r| r.name == "thigh").unwrap();
        let quad = quadrature_inertia(row.shape, row.mass);
        let expected = rot.matrix() * quad * rot.matrix().transpose();
        assert!((b.inertia - expected).norm() / expected.norm() < QUADRATURE_REL_TOL);
        // Centre of mass halfway along the 0.35 m thigh.
        approx::assert_abs_diff_eq!(b.com, axis * 0.175, epsilon = 1e-12);
    }
    // The foot box's centre: 0.12 m in front of the heel edge (0.08 m behind the
    // ankle) and half its 0.06 m height above the sole (0.06 m below the ankle).
    let foot = &mb.bodies()[index::FOOT_R];
    approx::assert_abs_diff_eq!(foot.com, Vector3::new(0.04, 0.0, -0.03), epsilon = 1e-12);
}

#[test]
fn standing_height_is_1_60_m() {
    // Paper: 1.60 m. Sole→ankle 0.06, shank 0.36, thigh 0.35·cos 5°, pelvis 0.16,
    // gap 0.05, trunk 0.30, gap 0.12, head 0.20 — with the perry (flat) standing foot.
    let model = Model::new(Parameters::default()).unwrap();
    let lib = triceps_sim::PostureLibrary::builtin().unwrap();
    let standing = lib.set("perry").unwrap().posture("standing").unwrap();
    let q = model
        .start_coordinates(standing, triceps_sim::Side::Right)
        .unwrap();
    let c = model.configuration(0.0, q.as_slice());
    let seg = model.segments(&c);
    let head = seg.iter().find(|s| s.body == "head").unwrap();
    let expected = 0.06 + 0.36 + 0.35 * 5f64.to_radians().cos() + 0.16 + 0.05 + 0.30 + 0.12 + 0.20;
    approx::assert_abs_diff_eq!(head.distal_m[2], expected, epsilon = 1e-12);
    assert!((head.distal_m[2] - 1.60).abs() < 0.002);
}

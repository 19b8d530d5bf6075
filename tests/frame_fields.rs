//! Frame fields against their defining Euler-angle formulas (Eqs. 1, 35–37),
//! Mitsuba 3's `coordinate_system` bit for bit (Eq. 1d, 36), and their
//! documented values at singular directions.

mod common;
use common::peer_rows;

use glam::{DMat3, DVec3, Vec3};
use proptest::prelude::*;
use s2l2::frame::{to_euler, to_quaternion};
use s2l2::FrameField;
use std::f64::consts::PI;

fn zyz(phi: f64, theta: f64, psi: f64) -> DMat3 {
    DMat3::from_rotation_z(phi) * DMat3::from_rotation_y(theta) * DMat3::from_rotation_z(psi)
}

fn dir(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

fn close(a: DMat3, b: DMat3, tol: f64) -> Result<(), TestCaseError> {
    prop_assert!(a.abs_diff_eq(b, tol), "{a} vs {b}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn fields_match_their_euler_formulas(theta in 1e-3..PI - 1e-3, phi in -PI..PI) {
        let w = dir(theta, phi);
        close(FrameField::ThetaPhi.frame(w), zyz(phi, theta, 0.0), 1e-14)?;
        close(FrameField::PhiTheta.frame(w), zyz(phi, theta, PI / 2.0), 1e-14)?;
        close(FrameField::Geodesic.frame(w), zyz(phi, theta, -phi), 1e-14)?;
        // Eq. (1d): Duff = geodesic on the upper hemisphere, R_zyz(φ, θ, φ − π) below.
        let duff = if theta <= PI / 2.0 { zyz(phi, theta, -phi) } else { zyz(phi, theta, phi - PI) };
        // Duff (Mitsuba's formula, kept operation for operation) divides by 1 + |z|;
        // below the equator it is compared with the θ > π/2 branch of Eq. (1d),
        // which is ill-conditioned near the south pole for the rounded ω.
        close(FrameField::Duff.frame(w), duff, 1e-14 / (1.0 - w.z.abs()).max(1e-300))?;
        // Eq. (37): φθ columns.
        let f = FrameField::PhiTheta.frame(w);
        close(DMat3::from_cols(f.x_axis, f.y_axis, w), DMat3::from_cols(
            DVec3::new(-phi.sin(), phi.cos(), 0.0),
            DVec3::new(-theta.cos() * phi.cos(), -theta.cos() * phi.sin(), theta.sin()),
            w), 1e-14)?;
        // Eq. (33) with u = ẑ is the φθ field.
        close(FrameField::Perspective { up: [0.0, 0.0, 1.0] }.frame(w), f, 1e-14)?;
    }

    #[test]
    fn duff_is_eq_36(theta in 1e-3..PI - 1e-3, phi in -PI..PI) {
        // Eq. (36): below the equator, R_x(π) F_geo(R_x(π) ω).
        let w = dir(theta, phi);
        if w.z < 0.0 {
            let rx = DMat3::from_rotation_x(PI);
            close(FrameField::Duff.frame(w), rx * FrameField::Geodesic.frame(rx * w), 1e-14 / (1.0 + w.z))?;
        }
    }

    #[test]
    fn every_field_is_a_rotation_at_the_direction(theta in 0.0..PI, phi in -PI..PI, up in prop::array::uniform3(-1.0..1.0f64)) {
        let w = dir(theta, phi);
        for field in [FrameField::ThetaPhi, FrameField::PhiTheta, FrameField::Geodesic, FrameField::Duff,
                      FrameField::Perspective { up }, FrameField::CubeMap] {
            let f = field.frame(w);
            prop_assert!(s2l2::frame::check_frame_at(f.to_cols_array_2d(), w.to_array()).is_ok(), "{field:?} at {w}");
            // Quaternion and Euler forms give back the same frame.
            let q = field.quaternion(w);
            close(DMat3::from_quat(q), f, 1e-12)?;
            let (a, b, c) = field.euler(w);
            close(zyz(a, b, c), f, 1e-12)?;
        }
    }
}

/// In f32 every field's frame passes the library's own f32 rotation check
/// (`check_rotation`, tolerance 1e−6) on a dense spiral of 400 000 directions, half of
/// them within 0.2 rad of the south pole, where the geodesic field's `1 − z` is near 2.
#[test]
fn f32_frames_pass_the_f32_rotation_check() {
    let n = 200_000;
    let fields = [
        FrameField::ThetaPhi,
        FrameField::PhiTheta,
        FrameField::Geodesic,
        FrameField::Duff,
        FrameField::Perspective {
            up: [0.3, -0.2, 0.9],
        },
        FrameField::CubeMap,
    ];
    let golden = PI * (3.0 - 5f64.sqrt());
    let mut failures = Vec::new();
    for i in 0..2 * n {
        let k = (i % n) as f64 + 0.5;
        // cos θ uniform on [−1, 1], then on [−1, cos(π − 0.2)].
        let top = if i < n { 1.0 } else { (PI - 0.2).cos() };
        let z = -1.0 + (top + 1.0) * k / n as f64;
        let w = dir(z.acos(), golden * k).as_vec3().normalize();
        for field in fields {
            let f = field.frame(w).to_cols_array_2d();
            if s2l2::frame::check_rotation(f).is_err() && failures.len() < 5 {
                failures.push((field, w));
            }
        }
    }
    assert!(failures.is_empty(), "not rotations in f32: {failures:?}");
}

#[test]
fn singular_directions_have_defined_frames() {
    let s = DVec3::NEG_Z;
    assert_eq!(FrameField::ThetaPhi.frame(DVec3::Z), DMat3::IDENTITY);
    assert!(FrameField::ThetaPhi
        .frame(s)
        .abs_diff_eq(zyz(0.0, PI, 0.0), 1e-15));
    assert!(FrameField::Geodesic
        .frame(s)
        .abs_diff_eq(zyz(0.0, PI, 0.0), 1e-15));
    for field in [
        FrameField::ThetaPhi,
        FrameField::PhiTheta,
        FrameField::Geodesic,
        FrameField::Duff,
        FrameField::CubeMap,
    ] {
        for w in [
            DVec3::Z,
            s,
            DVec3::X,
            DVec3::new(1.0, 0.0, -0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ] {
            let f = field.frame(w);
            assert!(f.is_finite(), "{field:?} at {w}");
            assert!(s2l2::frame::check_frame_at(f.to_cols_array_2d(), w.to_array()).is_ok());
        }
    }
    // Perspective with ω = ±up falls back to the Duff frame.
    let p = FrameField::Perspective {
        up: [0.0, 0.0, 2.0],
    };
    assert_eq!(p.frame(DVec3::Z), FrameField::Duff.frame(DVec3::Z));
    assert_eq!(p.frame(s), FrameField::Duff.frame(s));
}

#[test]
fn array_columns_are_the_glam_frame() {
    let w = [0.36_f64, -0.48, 0.8];
    for field in [
        FrameField::ThetaPhi,
        FrameField::Geodesic,
        FrameField::Duff,
        FrameField::CubeMap,
    ] {
        assert_eq!(
            field.columns(w),
            field.frame(DVec3::from_array(w)).to_cols_array_2d()
        );
        assert_eq!(field.columns(w)[2], w);
    }
}

#[test]
fn cube_map_uses_the_face_up_vectors() {
    let w = DVec3::new(0.1, 0.2, 0.9).normalize(); // top face: up = −ŷ
    assert_eq!(
        FrameField::CubeMap.frame(w),
        FrameField::Perspective {
            up: [0.0, -1.0, 0.0]
        }
        .frame(w)
    );
    let w = DVec3::new(0.1, -0.2, -0.9).normalize(); // bottom face: up = +ŷ
    assert_eq!(
        FrameField::CubeMap.frame(w),
        FrameField::Perspective {
            up: [0.0, 1.0, 0.0]
        }
        .frame(w)
    );
    let w = DVec3::new(0.9, -0.2, 0.3).normalize(); // side face: up = ẑ
    assert_eq!(
        FrameField::CubeMap.frame(w),
        FrameField::Perspective {
            up: [0.0, 0.0, 1.0]
        }
        .frame(w)
    );
}

#[test]
fn duff_is_bit_for_bit_mitsuba_coordinate_system() {
    let rows = peer_rows("peer_mitsuba_stokes_basis.csv");
    assert!(rows.len() >= 50);
    for (class, v) in rows {
        let w = Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32);
        let f = FrameField::Duff.frame(w);
        let want = [v[3] as f32, v[4] as f32, v[5] as f32];
        assert_eq!(
            f.x_axis.to_array().map(f32::to_bits),
            want.map(f32::to_bits),
            "{class}: {v:?}"
        );
    }
}

#[test]
fn quaternion_and_euler_of_gimbal_frames() {
    for f in [
        DMat3::IDENTITY,
        zyz(0.7, 0.0, 0.0),
        zyz(0.3, PI, 0.0),
        zyz(-2.0, PI, 1.0),
    ] {
        let q = to_quaternion(f.to_cols_array_2d());
        let back = DMat3::from_quat(glam::DQuat::from_xyzw(q[1], q[2], q[3], q[0]));
        assert!(back.abs_diff_eq(f, 1e-15));
        let (a, b, c) = to_euler(f.to_cols_array_2d());
        assert!(zyz(a, b, c).abs_diff_eq(f, 1e-15));
    }
}

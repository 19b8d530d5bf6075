//! The emitted `frame_*` kernels (`kernels!(… frame(…))`, the same programs that
//! `s2l2 emit` prints for C, CUDA, GLSL, WGSL and NumPy) against the hand-written
//! frame fields of `s2l2::FrameField`, on each kernel's hemisphere, including the
//! poles, the equator (z = ±0) and directions next to the south pole; the
//! square-root fields (θφ, φθ, perspective, and the cube map through perspective)
//! everywhere off their singular sets.

use glam::{DVec3, Vec3};
use proptest::prelude::*;
use s2l2::FrameField;
use s2l2_codegen::accuracy::{err, worst};

// The library's own emission of every frame form (`s2l2::raw`, `kernels!(… frame(…))`).
use s2l2::raw::{f32 as f32k, f64 as f64k};

fn cols64(f: glam::DMat3) -> [[f64; 3]; 3] {
    [f.x_axis.into(), f.y_axis.into(), f.z_axis.into()]
}

/// Max abs difference of a kernel's frame `a` from the field's `b` (NaN-proof: see
/// `s2l2_codegen::accuracy::err`).
fn max_diff<const N: usize, T: Into<f64> + Copy>(a: [[T; N]; 3], b: [[T; N]; 3]) -> f64 {
    let mut m = 0.0f64;
    for c in 0..3 {
        for r in 0..N {
            m = worst(m, err(a[c][r].into(), b[c][r].into(), 1.0));
        }
    }
    m
}

fn unit(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// (kernel, field, hemisphere: upper when true) for each emitted frame kernel.
fn check64(w: DVec3, tol: f64) -> Result<(), TestCaseError> {
    let a = w.to_array();
    if !w.z.is_sign_negative() {
        let k = f64k::frame_upper(a);
        for field in [FrameField::Geodesic, FrameField::Duff] {
            let d = max_diff(k, cols64(field.frame(w)));
            prop_assert!(d <= tol, "upper vs {field:?} at {w}: {d:e}");
        }
    } else {
        let d = max_diff(f64k::frame_duff_lower(a), cols64(FrameField::Duff.frame(w)));
        prop_assert!(d <= tol, "duff_lower at {w}: {d:e}");
        if w.x != 0.0 || w.y != 0.0 {
            let d = max_diff(
                f64k::frame_geodesic_lower(a),
                cols64(FrameField::Geodesic.frame(w)),
            );
            prop_assert!(d <= tol, "geodesic_lower at {w}: {d:e}");
        }
    }
    // The third column is ω itself, bit for bit.
    prop_assert_eq!(f64k::frame_upper(a)[2], a);
    Ok(())
}

/// The square-root frame kernels against `FrameField` (relative tolerance `tol`).
fn check_sqrt64(w: DVec3, up: DVec3, tol: f64) -> Result<(), TestCaseError> {
    let a = w.to_array();
    if w.x != 0.0 || w.y != 0.0 {
        let d = max_diff(
            f64k::frame_theta_phi_field(a),
            cols64(FrameField::ThetaPhi.frame(w)),
        );
        prop_assert!(d <= tol, "θφ at {w}: {d:e}");
        let d = max_diff(
            f64k::frame_phi_theta_field(a),
            cols64(FrameField::PhiTheta.frame(w)),
        );
        prop_assert!(d <= tol, "φθ at {w}: {d:e}");
    }
    // x̂ ∝ u × ω: its rounding error is relative to |u × ω| = |u| sin∠(u, ω), so
    // the tolerance grows as 1/sin near the singular set ω ∥ u (a case with
    // sin = 0.005 differed by 6.8e-15).
    let sin = up.cross(w).length() / up.length();
    if sin > 1e-6 {
        let field = FrameField::Perspective { up: up.to_array() };
        let d = max_diff(
            f64k::frame_perspective(a, up.to_array()),
            cols64(field.frame(w)),
        );
        prop_assert!(d <= tol / sin.min(1.0), "perspective up {up} at {w}: {d:e}");
    }
    Ok(())
}

/// The cube-map field's up vector on ω's face (`s2l2::frame_field`'s face rule).
fn cube_up(w: DVec3) -> DVec3 {
    let m = w.x.abs().max(w.y.abs());
    if w.z > 0.0 && w.z >= m {
        DVec3::NEG_Y
    } else if w.z < 0.0 && -w.z >= m {
        DVec3::Y
    } else {
        DVec3::Z
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn f64_sqrt_frames_are_the_fields(
        theta in 0.0..std::f64::consts::PI,
        phi in -3.2..3.2f64,
        up in prop::array::uniform3(-2.0..2.0f64),
    ) {
        check_sqrt64(unit(theta, phi), DVec3::from_array(up), 4e-15)?;
    }

    #[test]
    fn the_cube_map_field_is_perspective_with_the_face_up_vector(
        theta in 0.0..std::f64::consts::PI,
        phi in -3.2..3.2f64,
    ) {
        let w = unit(theta, phi);
        let k = f64k::frame_perspective(w.to_array(), cube_up(w).to_array());
        let d = max_diff(k, cols64(FrameField::CubeMap.frame(w)));
        prop_assert!(d <= 4e-15, "{w}: {d:e}");
    }

    #[test]
    fn f64_frames_are_the_fields(theta in 0.0..std::f64::consts::PI, phi in -3.2..3.2f64) {
        check64(unit(theta, phi), 2e-15)?;
    }

    #[test]
    fn f32_frames_are_the_fields(theta in 0.0..std::f64::consts::PI, phi in -3.2..3.2f64) {
        let w = unit(theta, phi).as_vec3();
        let a = w.to_array();
        let field = |f: FrameField| {
            let m = f.frame(w);
            [m.x_axis.to_array(), m.y_axis.to_array(), m.z_axis.to_array()]
        };
        // Away from the geodesic field's singular south pole (where f32 loses
        // digits in both the kernel and the field), a few f32 ulps.
        if !w.z.is_sign_negative() {
            prop_assert!(max_diff(f32k::frame_upper(a), field(FrameField::Duff)) <= 6e-7);
        } else {
            prop_assert!(max_diff(f32k::frame_duff_lower(a), field(FrameField::Duff)) <= 6e-7);
            if w.z > -0.999 {
                let d = max_diff(f32k::frame_geodesic_lower(a), field(FrameField::Geodesic));
                prop_assert!(d <= 2e-6, "{w}: {d:e}");
            }
        }
    }
}

#[test]
fn hard_directions() {
    let s = 0.5f64.sqrt();
    for w in [
        DVec3::Z,
        DVec3::NEG_Z,
        DVec3::X,
        DVec3::new(0.0, 1.0, -0.0),
        DVec3::new(s, -s, 0.0),
        DVec3::new(s, s, -0.0),
        DVec3::new(1e-9, 0.0, -1.0),
        DVec3::new(0.0, -1e-5, -(1.0f64 - 1e-10).sqrt()),
        unit(std::f64::consts::PI - 1e-7, 2.0),
    ] {
        check64(w.normalize(), 2e-15).unwrap();
        check_sqrt64(w.normalize(), DVec3::new(0.0, 1.0, 0.0), 4e-15).unwrap();
        check_sqrt64(w.normalize(), DVec3::new(0.0, 0.0, -3.0), 4e-15).unwrap();
    }
    // Singular sets: the poles (θφ, φθ) and ω ∥ u (perspective) give NaN.
    assert!(f64k::frame_theta_phi_field([0.0, 0.0, 1.0])[0][0].is_nan());
    assert!(f64k::frame_phi_theta_field([0.0, 0.0, -1.0])[1][0].is_nan());
    assert!(f64k::frame_perspective([0.0, 0.0, 1.0], [0.0, 0.0, 2.0])[0][0].is_nan());
    // The geodesic field's singular south pole: 0/0 in the kernel (documented), the
    // library returns the limit along φ = 0.
    assert!(f64k::frame_geodesic_lower([0.0, 0.0, -1.0])[0][0].is_nan());
    let f32_pole = f32k::frame_duff_lower(Vec3::NEG_Z.to_array());
    assert_eq!(
        f32_pole,
        [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
    );
}

/// The metric of every check above fails on one NaN entry and on one entry off by
/// twice the tolerance (10 ulps is within these tolerances of 2–4e-15 at |x| ≤ 1).
#[test]
fn max_diff_fails_on_one_nan_or_one_entry_off() {
    // The checks' comparison, `d <= tol` (false for NaN).
    let within = |d: f64, tol: f64| d <= tol;
    let w = unit(2.0, 0.7);
    let want = cols64(FrameField::Duff.frame(w));
    let got = f64k::frame_duff_lower(w.to_array());
    assert!(max_diff(got, want) <= 2e-15);
    for bad in [f64::NAN, f64::INFINITY, got[1][0] + 4e-15] {
        let mut k = got;
        k[1][0] = bad;
        assert!(!within(max_diff(k, want), 2e-15), "{bad}");
    }
    let mut f32_got = f32k::frame_duff_lower(w.as_vec3().to_array());
    let f32_want = {
        let m = FrameField::Duff.frame(w.as_vec3());
        [
            m.x_axis.to_array(),
            m.y_axis.to_array(),
            m.z_axis.to_array(),
        ]
    };
    assert!(max_diff(f32_got, f32_want) <= 6e-7);
    f32_got[2][1] = f32::NAN;
    assert!(!within(max_diff(f32_got, f32_want), 6e-7));
}

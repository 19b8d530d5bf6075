//! The S2L2 representation: decode ∘ encode = id (18), norm preservation (19),
//! ℂ-linearity (23), the global conversion (25) = R_S2L2, orthogonality of R_S2L2
//! and rotation invariance of d_S2L2, and frame independence, in f64 and f32.

use approx::abs_diff_eq;
use glam::{DMat3, DQuat, DVec3, Vec3};
use proptest::prelude::*;
use s2l2::representation::*;
use s2l2::{stokes, FrameField};

fn quat() -> impl Strategy<Value = DQuat> {
    prop::array::uniform4(-1.0..1.0f64)
        .prop_filter("non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-3)
        .prop_map(|a| DQuat::from_xyzw(a[1], a[2], a[3], a[0]).normalize())
}

fn stokes_vec() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(-1.0..1.0f64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn decode_inverts_encode_in_every_form(q in quat(), s in stokes_vec()) {
        // |s_k| < 1. Largest differences seen in 2e7 random cases: 1.33e-15 for the
        // quaternion round trip; 2.7e-15 (encode) and 2.9e-15 (decode) for the matrix
        // form, whose input is glam's rounded matrix of q; 3.1e-15 and 3.2e-15 for the
        // Euler form, whose angles are rounded too. (The quaternion form is within 2 ulp
        // of mpmath on the case that once reached 2.1e-15 in the matrix form.)
        let f = DMat3::from_quat(q);
        let r = encode_quaternion(q, s);
        prop_assert!(abs_diff_eq!(decode_quaternion(q, r)[..], s[..], epsilon = 2.5e-15));
        prop_assert!(abs_diff_eq!(encode_frame(f, s)[..], r[..], epsilon = 5e-15));
        prop_assert!(abs_diff_eq!(decode_frame(f, r)[..], s[..], epsilon = 5e-15));
        let (a, b, c) = s2l2::frame::to_euler(f.to_cols_array_2d());
        prop_assert!(abs_diff_eq!(encode_euler(a, b, c, s)[..], r[..], epsilon = 6e-15));
        prop_assert!(abs_diff_eq!(decode_euler(a, b, c, r)[..], s[..], epsilon = 6e-15));
    }

    #[test]
    fn norm_preservation(q in quat(), s in stokes_vec()) {
        let r = encode_quaternion(q, s);
        let n10: f64 = r[1..11].iter().map(|x| x * x).sum();
        prop_assert!(abs_diff_eq!(n10, s[1] * s[1] + s[2] * s[2], epsilon = 3e-15));
        prop_assert_eq!((r[0], r[11]), (s[0], s[3]));
    }

    #[test]
    fn complex_linearity(q in quat(), s in stokes_vec(), z in prop::array::uniform2(-2.0..2.0f64)) {
        let zs = [s[0], z[0] * s[1] - z[1] * s[2], z[0] * s[2] + z[1] * s[1], s[3]];
        let (r, rz) = (encode_quaternion(q, s), encode_quaternion(q, zs));
        for k in 0..5 {
            let (a, b) = (r[1 + 2 * k], r[2 + 2 * k]);
            prop_assert!(abs_diff_eq!(rz[1 + 2 * k], z[0] * a - z[1] * b, epsilon = 1e-14));
            prop_assert!(abs_diff_eq!(rz[2 + 2 * k], z[0] * b + z[1] * a, epsilon = 1e-14));
        }
    }

    #[test]
    fn global_conversion_is_r_s2l2_and_orthogonal(rot in quat(), q in quat(), s in stokes_vec()) {
        // S2L2(R_S s) = S2L2(s; R F) = R_S2L2(R) S2L2(s; F)   (Eqs. 24, 25, 28)
        let moved = encode_quaternion(rot * q, s);
        let via = rotate(rot, encode_quaternion(q, s));
        prop_assert!(abs_diff_eq!(moved[..], via[..], epsilon = 4e-15));
        let m = rotation(rot);
        let r = encode_quaternion(q, s);
        let mr: Vec<f64> = (0..12).map(|i| (0..12).map(|j| m[i][j] * r[j]).sum()).collect();
        prop_assert!(abs_diff_eq!(moved[..], mr[..], epsilon = 4e-15));
        for i in 0..12 {
            for j in 0..12 {
                let d: f64 = (0..12).map(|k| m[i][k] * m[j][k]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                prop_assert!(abs_diff_eq!(d, want, epsilon = 2e-15));
            }
        }
    }

    #[test]
    fn distance_is_rotation_invariant(rot in quat(), q1 in quat(), q2 in quat(), s in stokes_vec(), t in stokes_vec()) {
        let d0 = distance(&encode_quaternion(q1, s), &encode_quaternion(q2, t));
        let d1 = distance(&encode_quaternion(rot * q1, s), &encode_quaternion(rot * q2, t));
        prop_assert!(abs_diff_eq!(d0, d1, epsilon = 4e-15));
    }

    #[test]
    fn frame_independence(theta in 0.0..std::f64::consts::PI, phi in -4.0..4.0f64, s in stokes_vec()) {
        // The same physical Stokes vector, written in the θφ, Duff, geodesic and
        // perspective frames at the same direction, encodes to the same 12 numbers.
        let w = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let base = FrameField::ThetaPhi.frame(w);
        let r = encode_frame(base, s);
        for field in [FrameField::PhiTheta, FrameField::Geodesic, FrameField::Duff, FrameField::CubeMap,
                      FrameField::Perspective { up: [0.3, -0.2, 0.9] }] {
            let f = field.frame(w);
            let sf = stokes::rotate(s, base, f);
            prop_assert!(abs_diff_eq!(encode_direction(w, field, sf)[..], r[..], epsilon = 4e-15), "{field:?}");
            prop_assert!(abs_diff_eq!(decode_direction(w, field, r)[..], sf[..], epsilon = 4e-15));
        }
        // The angle form names the same frame except at the poles, where the
        // field uses φ = 0 and the angles carry their own φ.
        if theta.sin() > 1e-12 {
            prop_assert!(abs_diff_eq!(encode_theta_phi(theta, phi, s)[..], r[..], epsilon = 4e-15));
            prop_assert!(abs_diff_eq!(decode_theta_phi(theta, phi, r)[..], s[..], epsilon = 4e-15));
        }
    }

    #[test]
    fn f32_round_trip(q in quat(), s in stokes_vec()) {
        let q = q.as_quat();
        let s32 = s.map(|x| x as f32);
        let back = decode_quaternion(q, encode_quaternion(q, s32));
        for i in 0..4 {
            prop_assert!(abs_diff_eq!(back[i], s32[i], epsilon = 1e-6));
        }
    }
}

#[test]
fn field_kernels_agree_with_the_frame_path_on_both_hemispheres_and_the_equator() {
    let s = [1.0, 0.4, -0.7, 0.2];
    let dirs = [
        DVec3::Z,
        DVec3::NEG_Z,
        DVec3::X,
        DVec3::new(1.0, 0.0, -0.0),
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(0.3, -0.4, -0.866_025_403_784_438_6).normalize(),
        DVec3::new(1e-9, 2e-9, -1.0).normalize(),
    ];
    for w in dirs {
        for field in [FrameField::Geodesic, FrameField::Duff] {
            let via_frame = encode_frame(field.frame(w), s);
            let direct = encode_direction(w, field, s);
            assert!(
                abs_diff_eq!(direct[..], via_frame[..], epsilon = 4e-15),
                "{field:?} at {w}"
            );
            assert!(abs_diff_eq!(
                decode_direction(w, field, direct)[..],
                s[..],
                epsilon = 4e-15
            ));
        }
    }
    // Next to the south pole the f32 geodesic kernel would underflow; the
    // result stays finite and equals the frame path.
    for eps in [1e-12_f32, 6e-11, 1e-9, 1e-7] {
        let w = Vec3::new(eps, eps, -1.0);
        let r = encode_direction(w, FrameField::Geodesic, [1.0, 0.4, -0.7, 0.2]);
        assert!(r.iter().all(|x| x.is_finite()), "{eps}: {r:?}");
        let via = encode_frame(FrameField::Geodesic.frame(w), [1.0, 0.4, -0.7, 0.2]);
        assert!(abs_diff_eq!(r[..], via[..], epsilon = 1e-5), "{eps}");
    }
    // f32 too
    let w = Vec3::new(0.3, -0.4, -0.5).normalize();
    let r = encode_direction(w, FrameField::Duff, [1.0, 0.4, -0.7, 0.2]);
    let back = decode_direction(w, FrameField::Duff, r);
    assert!(
        abs_diff_eq!(back[1], 0.4, epsilon = 1e-6) && abs_diff_eq!(back[2], -0.7, epsilon = 1e-6)
    );
}

#[test]
fn checked_api_rejects_bad_frames() {
    use s2l2::frame::FrameError;
    let s = [1.0, 0.5, 0.0, 0.0];
    let mut f = DMat3::IDENTITY;
    assert!(try_encode_frame(f, s).is_ok());
    f.x_axis.x = 1.1;
    assert_eq!(try_encode_frame(f, s), Err(FrameError::NotOrthonormal));
    assert_eq!(
        try_decode_frame(f, [0.0; 12]),
        Err(FrameError::NotOrthonormal)
    );
    f.x_axis.x = f64::NAN;
    assert_eq!(try_encode_frame(f, s), Err(FrameError::NotFinite));
    assert_eq!(
        try_encode_frame_at(DVec3::X, DMat3::IDENTITY, s),
        Err(FrameError::NotAligned)
    );
    assert_eq!(
        try_encode_frame_at(DVec3::Z * 2.0, DMat3::IDENTITY, s),
        Err(FrameError::NotUnit)
    );
    assert!(try_encode_frame_at(DVec3::Z, DMat3::IDENTITY, s).is_ok());
    // Within the stated tolerance a frame is accepted, beyond it rejected.
    assert_eq!(s2l2::frame::tolerance::<f64>(), 1e-12);
    assert_eq!(s2l2::frame::tolerance::<f32>(), 1e-6);
    let mut g = DMat3::IDENTITY;
    g.x_axis.x = 1.0 + 2e-13;
    assert!(s2l2::frame::check_rotation(g.to_cols_array_2d()).is_ok());
    g.x_axis.x = 1.0 + 2e-12;
    assert_eq!(
        s2l2::frame::check_rotation(g.to_cols_array_2d()),
        Err(FrameError::NotOrthonormal)
    );
    // A reflection (det −1) is not a frame.
    assert_eq!(
        try_encode_frame(DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)), s),
        Err(FrameError::NotOrthonormal)
    );
    assert_eq!(
        stokes::try_rotate(s, DMat3::IDENTITY, FrameField::Duff.frame(DVec3::X)),
        Err(FrameError::NotAligned)
    );
}

#[test]
fn stokes_rotation_matches_the_spin_law() {
    let f = FrameField::Duff.frame(DVec3::new(0.3, -0.4, 0.5).normalize());
    let psi = 0.37_f64;
    let g = f * DMat3::from_rotation_z(psi);
    let s = stokes::rotate([1.0, 0.6, -0.2, 0.1], f, g);
    let (c, sn) = ((2.0 * psi).cos(), (2.0 * psi).sin());
    let want = [1.0, c * 0.6 + sn * -0.2, c * -0.2 - sn * 0.6, 0.1];
    assert!(abs_diff_eq!(s[..], want[..], epsilon = 1e-15));
    // The double angle is read off the frames without trigonometry, and is
    // insensitive to the scale of the columns.
    let (c2, s2) = stokes::double_angle(f.to_cols_array_2d(), (g * 3.0).to_cols_array_2d());
    assert!(abs_diff_eq!(c2, c, epsilon = 1e-15) && abs_diff_eq!(s2, sn, epsilon = 1e-15));
}

/// The comparison of these suites (approx on the 12 or 4 numbers) fails on one
/// NaN, one ±∞ and one number off by twice the tolerance (10 ulps of 1 is within
/// the tolerances of 2.5–6e-15).
#[test]
fn the_comparison_fails_on_one_nan_or_one_number_off() {
    let q = DQuat::from_xyzw(0.2, -0.5, 0.4, 0.7).normalize();
    let s = [0.9, -0.3, 0.5, 0.1];
    let r = encode_quaternion(q, s);
    let back = decode_quaternion(q, r);
    assert!(abs_diff_eq!(back[..], s[..], epsilon = 2.5e-15));
    for bad in [f64::NAN, f64::INFINITY, back[2] + 5e-15] {
        let mut b = back;
        b[2] = bad;
        assert!(!abs_diff_eq!(b[..], s[..], epsilon = 2.5e-15), "{bad}");
    }
}

//! Hard inputs: non-finite values, zero and non-normalized quaternions,
//! non-orthonormal matrices, signed zeros, subnormals, huge angles.

use approx::abs_diff_eq;
use glam::{DMat3, DQuat};
use s2l2::{sh2, wigner};

/// Every output is NaN, except outputs that are identically zero for every input
/// (e.g. Im ₂Y₂₀ of the θφ form), which stay 0.
fn all_nan(v: &[num_complex::Complex<f64>]) -> bool {
    v.iter()
        .all(|c| (c.re.is_nan() || c.re == 0.0) && (c.im.is_nan() || c.im == 0.0))
        && v.iter().any(|c| c.re.is_nan())
}

#[test]
fn structural_zeros_are_the_only_non_nan_outputs() {
    // Im ₂Y₂₀(θ, φ) = 0 for all θ, φ: the θφ kernel emits the constant 0.
    for (t, p) in [(0.3, 1.2), (2.0, -0.4)] {
        assert_eq!(sh2::theta_phi(t, p)[2].im, 0.0);
    }
    assert!(sh2::theta_phi(f64::NAN, 0.3)[2].re.is_nan());
}

#[test]
fn nan_in_gives_nan_out_without_panicking() {
    let n = f64::NAN;
    assert!(all_nan(&sh2::theta_phi(n, 0.3)));
    // NaN reaches every output that depends on the NaN input: ₂Y₂₀(θ, φ) does
    // not depend on φ.
    let y = sh2::theta_phi(0.3, n);
    assert!(y.iter().enumerate().all(|(m, c)| (m == 2) != c.re.is_nan()));
    assert!(all_nan(&sh2::euler(0.1, 0.2, n)));
    assert!(all_nan(&sh2::quaternion(DQuat::from_xyzw(
        n, 0.0, 0.0, 1.0
    ))));
    assert!(all_nan(
        &wigner::quaternion(DQuat::from_xyzw(0.0, n, 0.0, 1.0)).concat()
    ));
    assert!(all_nan(&wigner::euler(0.1, n, 0.3).concat()));
    // A NaN matrix entry reaches every output that reads it.
    let mut m = DMat3::IDENTITY;
    m.x_axis.x = n;
    assert!(sh2::matrix(m).iter().any(|c| c.re.is_nan()));
}

#[test]
fn infinite_angles_give_nan() {
    for x in [f64::INFINITY, f64::NEG_INFINITY] {
        assert!(all_nan(&sh2::theta_phi(x, 0.0)));
        assert!(all_nan(&wigner::euler(0.0, x, 0.0).concat()));
    }
}

#[test]
fn zero_quaternion_gives_nan_and_scaling_is_harmless() {
    assert!(all_nan(&sh2::quaternion(DQuat::from_xyzw(
        0.0, 0.0, 0.0, 0.0
    ))));
    let q = DQuat::from_xyzw(0.3, -0.1, 0.5, 0.8).normalize();
    for s in [1e-3, 7.5, 1e5, 1e30, 1e-30] {
        let a = sh2::quaternion(q * s);
        let b = sh2::quaternion(q);
        for m in 0..5 {
            assert!((a[m] - b[m]).norm() < 1e-15, "scale {s}");
        }
    }
    // The typed API rescales q by a power of two first, so the (q·q)²
    // normalization of the raw kernel cannot overflow (it did for |q| ≳ 1e77).
    let b = sh2::quaternion(q);
    let a = sh2::quaternion(q * 1e100);
    assert!((0..5).all(|m| (a[m] - b[m]).norm() < 1e-15));
    assert!(s2l2::raw::f64::sh2_quaternion([q.w, q.x, q.y, q.z].map(|x| x * 1e100))[0][0].is_nan());
}

#[test]
fn scaled_matrix_scales_quadratically() {
    // The matrix forms are quadratic forms in the entries and do not project:
    // c·R gives c² times the value at R (documented).
    let r = DMat3::from_quat(DQuat::from_xyzw(0.3, -0.1, 0.5, 0.8).normalize());
    let a = sh2::matrix(r * 2.0);
    let b = sh2::matrix(r);
    for m in 0..5 {
        assert!((a[m] - b[m] * 4.0).norm() < 1e-14);
    }
}

#[test]
fn signed_zeros_and_subnormals() {
    let y0 = sh2::quaternion(DQuat::IDENTITY);
    let yz = sh2::quaternion(DQuat::from_xyzw(-0.0, 0.0, -0.0, 1.0));
    assert_eq!(y0, yz.map(|c| c + 0.0));
    let sub = 1e-310;
    let ys = sh2::quaternion(DQuat::from_xyzw(sub, 0.0, 0.0, 1.0));
    assert!(ys.iter().all(|c| c.re.is_finite() && c.im.is_finite()));
    assert_eq!(ys[0].re, y0[0].re);
    let ye = sh2::theta_phi(5e-324_f64, -0.0);
    assert!(ye.iter().all(|c| c.re.is_finite() && c.im.is_finite()));
    assert_eq!(ye[0], y0[0]);
}

#[test]
fn poles_and_gimbal_lock_depend_on_the_frame_only() {
    // At θ = 0 only φ + ψ matters; at θ = π only ψ − φ matters.
    let a = wigner::euler(0.3, 0.0, 0.4);
    let b = wigner::euler(0.7, 0.0, 0.0);
    let c = wigner::euler(0.2, std::f64::consts::PI, 0.9);
    let d = wigner::euler(0.0, std::f64::consts::PI, 0.7);
    for i in 0..5 {
        for j in 0..5 {
            assert!((a[i][j] - b[i][j]).norm() < 1e-15);
            assert!((c[i][j] - d[i][j]).norm() < 1e-15);
        }
    }
    // R_a = 0 and R_b = 0 exactly.
    for q in [
        DQuat::from_xyzw(0.6, 0.8, 0.0, 0.0),
        DQuat::from_xyzw(0.0, 0.0, 0.6, 0.8),
    ] {
        let m = DMat3::from_quat(q);
        let (y, ym) = (sh2::quaternion(q), sh2::matrix(m));
        for k in 0..5 {
            assert!((y[k] - ym[k]).norm() < 1e-15);
        }
    }
}

#[test]
fn huge_angles_stay_on_the_sphere() {
    let want = 5.0 / (4.0 * std::f64::consts::PI);
    for x in [1e6, 1e15, -1e15, 1e300] {
        let s: f64 = sh2::euler(x, x, x).iter().map(|y| y.norm_sqr()).sum();
        assert!(abs_diff_eq!(s, want, epsilon = 1e-15), "{x}");
    }
    let s: f32 = sh2::euler(1e15_f32, 3.0, -1e15)
        .iter()
        .map(|y| y.norm_sqr())
        .sum();
    assert!(abs_diff_eq!(s, 0.397_887_36, epsilon = 1e-6));
}

//! The identities of Appendix C and of the Wigner representation, numerically
//! (the generator proves them exactly; these check the emitted f64/f32 code).

use approx::abs_diff_eq;
use glam::{DMat3, DQuat};
use num_complex::Complex;
use proptest::prelude::*;
use s2l2::{sh2, wigner};

type C = Complex<f64>;

fn quat() -> impl Strategy<Value = DQuat> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(a, b, c, d)| {
            a * a + b * b + c * c + d * d > 1e-3
        })
        .prop_map(|(w, x, y, z)| DQuat::from_xyzw(x, y, z, w).normalize())
}

fn matmul(a: &[[C; 5]; 5], b: &[[C; 5]; 5]) -> [[C; 5]; 5] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..5).map(|k| a[i][k] * b[k][j]).sum()))
}

fn assert_close(a: C, b: C, tol: f64) -> Result<(), TestCaseError> {
    prop_assert!((a - b).norm() <= tol, "{a} vs {b}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn representation(q1 in quat(), q2 in quat()) {
        let lhs = wigner::quaternion(q1 * q2);
        let rhs = matmul(&wigner::quaternion(q1), &wigner::quaternion(q2));
        for i in 0..5 { for j in 0..5 { assert_close(lhs[i][j], rhs[i][j], 1e-14)?; } }
        // Same through the matrix form.
        let lm = wigner::matrix(DMat3::from_quat(q1) * DMat3::from_quat(q2));
        for i in 0..5 { for j in 0..5 { assert_close(lm[i][j], rhs[i][j], 1e-14)?; } }
    }

    #[test]
    fn double_cover_and_unitarity(q in quat()) {
        let d = wigner::quaternion(q);
        let dn = wigner::quaternion(-q);
        for i in 0..5 {
            for j in 0..5 {
                prop_assert_eq!(d[i][j], dn[i][j]);
                let dd: C = (0..5).map(|m| d[i][m] * d[j][m].conj()).sum();
                assert_close(dd, C::new(if i == j { 1.0 } else { 0.0 }, 0.0), 1e-14)?;
            }
        }
    }

    #[test]
    fn conjugation_symmetry(q in quat()) {
        let d = wigner::quaternion(q);
        for i in 0..5 {
            for j in 0..5 {
                let s = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
                assert_close(d[i][j].conj(), d[4 - i][4 - j] * s, 1e-15)?;
            }
        }
    }

    #[test]
    fn spin_law(q in quat(), psi in -10.0..10.0f64) {
        let a = sh2::quaternion(q * DQuat::from_rotation_z(psi));
        let b = sh2::quaternion(q);
        let phase = C::from_polar(1.0, -2.0 * psi);
        for m in 0..5 { assert_close(a[m], b[m] * phase, 1e-14)?; }
    }

    #[test]
    fn rotation_property(r in quat(), f in quat()) {
        // ₂Y₂ₘ(R F) = Σ_{m′} conj(D_{mm′}(R)) ₂Y₂ₘ′(F)  (Eq. 26)
        let lhs = sh2::quaternion(r * f);
        let d = wigner::quaternion(r);
        let y = sh2::quaternion(f);
        for m in 0..5 {
            let rhs: C = (0..5).map(|mp| d[m][mp].conj() * y[mp]).sum();
            assert_close(lhs[m], rhs, 1e-14)?;
        }
    }

    #[test]
    fn sum_of_squares(q in quat(), theta in 0.0..std::f64::consts::PI, phi in -7.0..7.0f64) {
        let want = 5.0 / (4.0 * std::f64::consts::PI);
        let s: f64 = sh2::quaternion(q).iter().map(|y| y.norm_sqr()).sum();
        prop_assert!(abs_diff_eq!(s, want, epsilon = 1e-15));
        let s: f64 = sh2::theta_phi(theta, phi).iter().map(|y| y.norm_sqr()).sum();
        prop_assert!(abs_diff_eq!(s, want, epsilon = 1e-15));
    }

    #[test]
    fn f32_identities(q in quat()) {
        let q = q.as_quat();
        let d = wigner::quaternion(q);
        for i in 0..5 {
            for j in 0..5 {
                let dd: Complex<f32> = (0..5).map(|m| d[i][m] * d[j][m].conj()).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                prop_assert!((dd - Complex::new(want, 0.0)).norm() < 2e-6);
            }
        }
        let s: f32 = sh2::quaternion(q).iter().map(|y| y.norm_sqr()).sum();
        prop_assert!(abs_diff_eq!(s, 0.397_887_36, epsilon = 1e-6));
    }
}

#[test]
fn y_is_sqrt_5_over_4pi_times_conj_d_m_minus2() {
    let q = DQuat::from_xyzw(0.1, -0.7, 0.3, 0.2).normalize();
    let d = wigner::quaternion(q);
    let y = sh2::quaternion(q);
    let k = (5.0 / (4.0 * std::f64::consts::PI)).sqrt();
    for m in 0..5 {
        assert!((y[m] - d[m][0].conj() * k).norm() < 1e-15);
    }
}

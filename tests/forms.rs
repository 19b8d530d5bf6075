//! Every form of every kernel against every other, on random and hard inputs,
//! in f64 and f32.

use glam::{DMat3, DQuat, Mat3};
use num_complex::Complex;
use proptest::prelude::*;
use s2l2::{sh2, wigner};

fn zyz(phi: f64, theta: f64, psi: f64) -> DQuat {
    DQuat::from_rotation_z(phi) * DQuat::from_rotation_y(theta) * DQuat::from_rotation_z(psi)
}

fn close<T: Into<f64> + Copy + std::fmt::Debug>(
    a: &[Complex<T>],
    b: &[Complex<T>],
    tol: f64,
) -> Result<(), TestCaseError> {
    for (x, y) in a.iter().zip(b) {
        let d = ((x.re.into() - y.re.into()).powi(2) + (x.im.into() - y.im.into()).powi(2)).sqrt();
        prop_assert!(d <= tol, "{a:?} vs {b:?}: diff {d}");
    }
    Ok(())
}

fn flat<T: Copy>(d: [[Complex<T>; 5]; 5]) -> Vec<Complex<T>> {
    d.into_iter().flatten().collect()
}

fn angles() -> impl Strategy<Value = (f64, f64, f64)> {
    let pi = std::f64::consts::PI;
    prop_oneof![
        (-4.0 * pi..4.0 * pi, 0.0..pi, -4.0 * pi..4.0 * pi),
        // poles and gimbal lock
        (
            -pi..pi,
            prop_oneof![Just(0.0), Just(pi), Just(1e-300), Just(pi - 1e-16)],
            -pi..pi
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn sh2_forms_agree_f64((phi, theta, psi) in angles()) {
        let q = zyz(phi, theta, psi);
        let e = sh2::euler(phi, theta, psi);
        close(&sh2::quaternion(q), &e, 1e-14)?;
        close(&sh2::matrix(DMat3::from_quat(q)), &e, 1e-14)?;
        // θφ form times e^{−2iψ}
        let tp = sh2::theta_phi(theta, phi).map(|y| y * Complex::from_polar(1.0, -2.0 * psi));
        close(&tp, &e, 1e-14)?;
    }

    #[test]
    fn wigner_forms_agree_f64((phi, theta, psi) in angles()) {
        let q = zyz(phi, theta, psi);
        let e = flat(wigner::euler(phi, theta, psi));
        close(&flat(wigner::quaternion(q)), &e, 1e-14)?;
        close(&flat(wigner::matrix(DMat3::from_quat(q))), &e, 1e-14)?;
    }

    #[test]
    fn f32_forms_agree((phi, theta, psi) in angles()) {
        let q = zyz(phi, theta, psi).as_quat();
        let (p, t, s) = (phi as f32, theta as f32, psi as f32);
        // f32 inputs are rounded, so compare against the f64 kernels at the same f32 inputs.
        let q64 = q.as_dquat();
        let e64 = sh2::euler(p as f64, t as f64, s as f64);
        let lift = |v: [Complex<f32>; 5]| v.map(|c| Complex::new(c.re as f64, c.im as f64));
        close(&lift(sh2::euler(p, t, s)), &e64, 4e-6)?;
        close(&lift(sh2::quaternion(q)), &sh2::quaternion(q64), 4e-6)?;
        close(&lift(sh2::matrix(Mat3::from_quat(q))), &sh2::matrix(DMat3::from_quat(q64)), 4e-6)?;
        let w32: Vec<Complex<f64>> = flat(wigner::quaternion(q)).iter().map(|c| Complex::new(c.re as f64, c.im as f64)).collect();
        close(&w32, &flat(wigner::quaternion(q64)), 6e-6)?;
    }
}

#[test]
fn unit_grid_quaternions_agree_across_forms() {
    // The 80 normalized quaternions with components in {−1, 0, 1}.
    let mut n = 0;
    for code in 0..81 {
        let c: Vec<f64> = (0..4)
            .map(|i| ((code / 3_i32.pow(i)) % 3 - 1) as f64)
            .collect();
        if c.iter().all(|&x| x == 0.0) {
            continue;
        }
        n += 1;
        let q = DQuat::from_xyzw(c[1], c[2], c[3], c[0]).normalize();
        let m = DMat3::from_quat(q);
        close(&sh2::quaternion(q), &sh2::matrix(m), 1e-15).unwrap();
        close(
            &flat(wigner::quaternion(q)),
            &flat(wigner::matrix(m)),
            1e-15,
        )
        .unwrap();
        // Unnormalized: the same rotation.
        close(&sh2::quaternion(q * 7.5), &sh2::quaternion(q), 1e-15).unwrap();
    }
    assert_eq!(n, 80);
}

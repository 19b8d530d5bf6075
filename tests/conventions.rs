//! Each relation stated in `docs/conventions.md`, backed by a test:
//! Wikipedia/Sakurai's D², Mike Boyle's `spherical` (golden vectors in
//! `tests/data/peer_spherical.csv`) and Mitsuba 3's Stokes rotator
//! (`tests/data/peer_mitsuba_*.csv`), both written by `tests/reference/peers.py`.

#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

mod common;
use common::{peer_rows, worst};

use approx::abs_diff_eq;
use glam::{DMat3, DQuat, DVec3};
use num_complex::Complex;
use s2l2::{sh2, wigner};

type C = Complex<f64>;

#[test]
fn wigner_is_the_wikipedia_sakurai_matrix() {
    // Textbook entries of d²(β) (e.g. Sakurai, Table 3.1 / Wikipedia "Wigner D-matrix").
    let (alpha, beta, gamma) = (0.7_f64, 1.1_f64, -0.4_f64);
    let (c, s) = (beta.cos(), beta.sin());
    let d = |mp: i32, m: i32| -> f64 {
        match (mp, m) {
            (2, 2) => (1.0 + c).powi(2) / 4.0,
            (2, 1) => -(1.0 + c) * s / 2.0,
            (2, 0) => (3.0_f64 / 8.0).sqrt() * s * s,
            (2, -1) => -(1.0 - c) * s / 2.0,
            (2, -2) => (1.0 - c).powi(2) / 4.0,
            (1, 1) => (2.0 * c * c + c - 1.0) / 2.0,
            (1, 0) => -(3.0_f64 / 2.0).sqrt() * s * c,
            (1, -1) => (-2.0 * c * c + c + 1.0) / 2.0,
            (0, 0) => (3.0 * c * c - 1.0) / 2.0,
            _ => unreachable!(),
        }
    };
    let ours = wigner::euler(alpha, beta, gamma);
    for (mp, m) in [
        (2, 2),
        (2, 1),
        (2, 0),
        (2, -1),
        (2, -2),
        (1, 1),
        (1, 0),
        (1, -1),
        (0, 0),
    ] {
        let want = C::from_polar(1.0, -(mp as f64) * alpha)
            * d(mp, m)
            * C::from_polar(1.0, -(m as f64) * gamma);
        let got = ours[(mp + 2) as usize][(m + 2) as usize];
        assert!((got - want).norm() < 1e-15, "D_{mp},{m}: {got} vs {want}");
    }
}

#[test]
fn boyle_spherical_d_is_our_conjugate_and_sylm_is_ours() {
    let data = peer_rows("peer_spherical.csv");
    assert!(data.len() >= 40);
    let mut max = (0.0_f64, 0.0_f64);
    for (class, v) in &data {
        let q = DQuat::from_xyzw(v[1], v[2], v[3], v[0]);
        let d = wigner::quaternion(q);
        let y = sh2::quaternion(q);
        for i in 0..5 {
            for j in 0..5 {
                let k = 4 + 2 * (5 * i + j);
                let boyle = C::new(v[k], v[k + 1]);
                max.0 = worst(max.0, (boyle - d[i][j].conj()).norm());
            }
            let k = 54 + 2 * i;
            max.1 = worst(max.1, (C::new(v[k], v[k + 1]) - y[i]).norm());
        }
        assert!(max.0 < 3e-15 && max.1 < 3e-15, "{class}: {max:?}");
    }
}

#[test]
fn mitsuba_rotate_stokes_basis_is_our_spin_law() {
    // Mitsuba's frame for a reference vector b is (b, w × b, w); changing b1 → b2
    // maps (s1, s2) by diag-block [[cos 2ψ, sin 2ψ], [−sin 2ψ, cos 2ψ]], i.e.
    // s1 + i s2 ↦ e^{−2iψ} (s1 + i s2): the spin law ₂Y(F R_z(ψ)) = e^{−2iψ} ₂Y(F).
    let data = peer_rows("peer_mitsuba_rotate_stokes_basis.csv");
    assert!(data.len() >= 40);
    for (class, v) in &data {
        let w = DVec3::new(v[0], v[1], v[2]).normalize();
        let frame = |b: DVec3| {
            let x = (b - w * b.dot(w)).normalize();
            DMat3::from_cols(x, w.cross(x), w)
        };
        let (f1, f2) = (
            frame(DVec3::new(v[3], v[4], v[5])),
            frame(DVec3::new(v[6], v[7], v[8])),
        );
        let (y1, y2) = (sh2::matrix(f1), sh2::matrix(f2));
        // e^{−2iψ} from our kernels: ₂Y(F2) = z ₂Y(F1) for every m.
        let z: C = (0..5).map(|m| y2[m] * y1[m].conj()).sum::<C>()
            / y1.iter().map(|y| y.norm_sqr()).sum::<f64>();
        let ours = [[z.re, -z.im], [z.im, z.re]];
        let m = |i: usize, j: usize| v[9 + 4 * i + j];
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    abs_diff_eq!(m(i + 1, j + 1), ours[i][j], epsilon = 2e-6),
                    "{class}: {:?} vs {ours:?}",
                    m(i + 1, j + 1)
                );
            }
        }
        assert!(
            abs_diff_eq!(m(0, 0), 1.0, epsilon = 1e-6)
                && abs_diff_eq!(m(3, 3), 1.0, epsilon = 1e-6)
        );
    }
}

#[test]
fn mitsuba_rotator_is_the_spin_law_matrix() {
    // rotator(θ) = the change of (s1, s2) when the frame turns by θ about ω̂.
    for (class, v) in peer_rows("peer_mitsuba_rotator.csv") {
        let theta = v[0];
        let q = DQuat::from_xyzw(0.2, 0.4, -0.1, 0.9).normalize();
        let z = sh2::quaternion(q * DQuat::from_rotation_z(theta))[1] / sh2::quaternion(q)[1];
        let m = |i: usize, j: usize| v[1 + 4 * i + j];
        let ours = [[z.re, -z.im], [z.im, z.re]];
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    abs_diff_eq!(m(i + 1, j + 1), ours[i][j], epsilon = 2e-6),
                    "{class} θ = {theta}"
                );
            }
        }
    }
}

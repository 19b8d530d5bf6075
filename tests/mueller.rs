//! Mueller frame calculus and the frame-free directional Mueller calculus:
//! the lifted 12×12 operator does not depend on the frames, and lifted operators
//! compose along a light path with the intermediate frames cancelling.

#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

mod common;
use common::{err, peer_rows, worst};

use approx::abs_diff_eq;
use glam::DVec3;
use proptest::prelude::*;
use s2l2::mueller::{self, Mueller};
use s2l2::{stokes, FrameField};

fn dir() -> impl Strategy<Value = DVec3> {
    (0.05..3.09f64, -3.1..3.1f64)
        .prop_map(|(t, p)| DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()))
}

fn mat() -> impl Strategy<Value = Mueller<f64>> {
    prop::array::uniform4(prop::array::uniform4(-1.0..1.0f64))
}

fn matmul12(a: &[[f64; 12]; 12], b: &[[f64; 12]; 12]) -> [[f64; 12]; 12] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..12).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Max abs difference (NaN-proof: `common::err`).
fn max_diff12(a: &[[f64; 12]; 12], b: &[[f64; 12]; 12]) -> f64 {
    let mut m = 0.0_f64;
    for i in 0..12 {
        for j in 0..12 {
            m = worst(m, err(a[i][j], b[i][j], 1.0));
        }
    }
    m
}

const FIELDS: [FrameField; 4] = [
    FrameField::ThetaPhi,
    FrameField::Duff,
    FrameField::Geodesic,
    FrameField::CubeMap,
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn lifted_operator_is_frame_free(wi in dir(), wo in dir(), m in mat(), a in 0..4usize, b in 0..4usize) {
        let (fi, fo) = (FrameField::ThetaPhi.frame(wi), FrameField::ThetaPhi.frame(wo));
        let (gi, go) = (FIELDS[a].frame(wi), FIELDS[b].frame(wo));
        let m2 = mueller::rotate_mueller_basis(&m, fi, gi, fo, go);
        let l1 = mueller::lift(&m, fi, fo);
        let l2 = mueller::lift(&m2, gi, go);
        prop_assert!(max_diff12(&l1, &l2) < 1e-13, "{}", max_diff12(&l1, &l2));
        // and it acts on S2L2 vectors as M acts on Stokes vectors
        let s = [0.9, 0.3, -0.4, 0.2];
        let r = s2l2::representation::encode_frame(fi, s);
        let lr: Vec<f64> = (0..12).map(|i| (0..12).map(|k| l1[i][k] * r[k]).sum()).collect();
        let want = s2l2::representation::encode_frame(fo, mueller::apply(&m, s));
        for i in 0..12 { prop_assert!(abs_diff_eq!(lr[i], want[i], epsilon = 1e-13)); }
    }

    #[test]
    fn lifted_operators_compose(w0 in dir(), w1 in dir(), w2 in dir(), m1 in mat(), m2 in mat(), a in 0..4usize) {
        let (f0, f1, f2) = (FrameField::Duff.frame(w0), FrameField::ThetaPhi.frame(w1), FrameField::Geodesic.frame(w2));
        let g1 = FIELDS[a].frame(w1);
        // Path ω0 → ω1 → ω2; the second element is written for another frame at ω1.
        let m2g = mueller::rotate_mueller_basis(&m2, f1, g1, f2, f2);
        let path = matmul12(&mueller::lift(&m2g, g1, f2), &mueller::lift(&m1, f0, f1));
        let whole = mueller::lift(&mueller::mul(&m2, &m1), f0, f2);
        prop_assert!(max_diff12(&path, &whole) < 1e-13);
    }

    #[test]
    fn frame_change_matches_stokes_rotation(w in dir(), a in 0..4usize, b in 0..4usize) {
        let (f, g) = (FIELDS[a].frame(w), FIELDS[b].frame(w));
        let s = [1.0, 0.3, -0.5, 0.2];
        let via = mueller::apply(&mueller::frame_change(f, g), s);
        let direct = stokes::rotate(s, f, g);
        for i in 0..4 { prop_assert!(abs_diff_eq!(via[i], direct[i], epsilon = 1e-15)); }
    }
}

#[test]
fn stokes_frame_is_mitsubas_basis_convention() {
    // (b, ω × b, ω), with b projected onto the plane ⊥ ω and normalized.
    let w = [0.0, 0.0, 1.0];
    let f = mueller::stokes_frame(w, [2.0, 0.0, 0.5]);
    assert_eq!(f, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], w]);
    let g = mueller::stokes_frame(w, [0.0, 1.0, 0.0]);
    // Turning the reference by +90° about ω flips s1 and s2 (ψ = π/2 → 2ψ = π).
    let m = mueller::rotate_stokes_basis(w, f[0], g[0]);
    assert_eq!(
        mueller::apply(&m, [1.0, 0.5, 0.25, 0.0]),
        [1.0, -0.5, -0.25, 0.0]
    );
}

#[test]
fn malus_law_and_crossed_polarizers() {
    let theta = 30f64.to_radians();
    let p = mueller::rotated_element(theta, &mueller::linear_polarizer(1.0));
    let out = mueller::apply(&p, [1.0, 1.0, 0.0, 0.0]);
    assert!(abs_diff_eq!(out[0], theta.cos().powi(2), epsilon = 1e-15));
    let crossed = mueller::mul(
        &mueller::rotated_element(std::f64::consts::FRAC_PI_2, &mueller::linear_polarizer(1.0)),
        &mueller::linear_polarizer(1.0),
    );
    assert!(abs_diff_eq!(
        crossed.as_flattened(),
        &[0.0; 16][..],
        epsilon = 1e-16
    ));
    // A quarter-wave plate at 45° turns horizontal into circular light.
    let q = mueller::rotated_element(
        std::f64::consts::FRAC_PI_4,
        &mueller::linear_retarder(std::f64::consts::FRAC_PI_2),
    );
    let c = mueller::apply(&q, [1.0, 1.0, 0.0, 0.0]);
    assert!(
        abs_diff_eq!(c[3].abs(), 1.0, epsilon = 1e-15) && abs_diff_eq!(c[1], 0.0, epsilon = 1e-15)
    );
}

#[test]
fn rotate_stokes_basis_matches_mitsuba() {
    for (class, v) in peer_rows("peer_mitsuba_rotate_stokes_basis.csv") {
        let (w, b1, b2) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]);
        let m = mueller::rotate_stokes_basis(w, b1, b2);
        for i in 0..4 {
            for j in 0..4 {
                assert!(
                    abs_diff_eq!(m[i][j], v[9 + 4 * i + j], epsilon = 2e-6),
                    "{class}: {v:?}"
                );
            }
        }
    }
}

fn assert_mueller_close(m: &Mueller<f64>, want: &[f64], tol: f64, what: &str) {
    for i in 0..4 {
        for j in 0..4 {
            assert!(
                abs_diff_eq!(m[i][j], want[4 * i + j], epsilon = tol),
                "{what}: M{i}{j} = {} vs Mitsuba {}",
                m[i][j],
                want[4 * i + j]
            );
        }
    }
}

#[test]
fn elements_match_mitsuba() {
    let rows = peer_rows("peer_mitsuba_mueller_elements.csv");
    assert!(rows.len() >= 30);
    for (kind, v) in rows {
        let p = v[0];
        let m = match kind.as_str() {
            "linear_polarizer" => mueller::linear_polarizer(p),
            "linear_retarder" => mueller::linear_retarder(p),
            "depolarizer" => mueller::depolarizer(p),
            "rotator" => mueller::rotator(p),
            "rotated_linear_polarizer" => {
                mueller::rotated_element(p, &mueller::linear_polarizer(1.0))
            }
            "rotated_linear_retarder_quarter" => {
                mueller::rotated_element(p, &mueller::linear_retarder(std::f64::consts::FRAC_PI_2))
            }
            other => panic!("unknown kind {other}"),
        };
        assert_mueller_close(&m, &v[1..], 2e-6, &format!("{kind}({p})"));
    }
}

#[test]
fn fresnel_matches_mitsuba() {
    let rows = peer_rows("peer_mitsuba_mueller_fresnel.csv");
    assert!(rows.len() >= 60);
    for (kind, v) in rows {
        let (c, eta) = (v[0], v[1]);
        let m = match kind.as_str() {
            "reflection" => mueller::specular_reflection(c, eta),
            "transmission" => mueller::specular_transmission(c, eta),
            other => panic!("unknown kind {other}"),
        };
        assert_mueller_close(&m, &v[2..], 2e-6, &format!("{kind}(cos {c}, η {eta})"));
    }
    // Energy: reflected + transmitted unpolarized power is conserved.
    for c in [1.0_f64, 0.7, 0.2] {
        let (r, t) = (
            mueller::specular_reflection(c, 1.5),
            mueller::specular_transmission(c, 1.5),
        );
        assert!(abs_diff_eq!(r[0][0] + t[0][0], 1.0, epsilon = 1e-15));
    }
}

#[test]
fn rotate_mueller_basis_matches_mitsuba() {
    let rows = peer_rows("peer_mitsuba_rotate_mueller_basis.csv");
    assert!(rows.len() >= 20);
    for (class, v) in rows {
        let vec3 = |i: usize| [v[i], v[i + 1], v[i + 2]];
        let m: Mueller<f64> = std::array::from_fn(|i| std::array::from_fn(|j| v[18 + 4 * i + j]));
        let out = mueller::rotate_mueller_basis_vectors(
            &m,
            vec3(0),
            vec3(3),
            vec3(6),
            vec3(9),
            vec3(12),
            vec3(15),
        );
        assert_mueller_close(&out, &v[34..50], 4e-6, &class);
    }
}

#[test]
fn fresnel_amplitudes_match_mitsuba() {
    let rows = peer_rows("peer_mitsuba_fresnel_polarized.csv");
    assert!(rows.len() >= 30);
    for (class, v) in rows {
        let (a_s, a_p, eta_it, _) = mueller::fresnel_amplitudes(v[0], v[1]);
        let want = [v[2], v[3], v[4], v[5]];
        let got = [a_s.re, a_s.im, a_p.re, a_p.im];
        for k in 0..4 {
            assert!(
                abs_diff_eq!(got[k], want[k], epsilon = 2e-6),
                "{class} cos {} η {}: {got:?} vs {want:?}",
                v[0],
                v[1]
            );
        }
        assert!(abs_diff_eq!(eta_it, v[7], epsilon = 1e-6), "{class}");
    }
}

#[test]
fn checked_mueller_api_rejects_bad_frames() {
    use s2l2::frame::FrameError;
    let w = DVec3::new(0.2, -0.3, 0.9).normalize();
    let (f, g) = (FrameField::ThetaPhi.frame(w), FrameField::Duff.frame(w));
    let m = mueller::linear_polarizer(1.0);
    assert_eq!(
        mueller::try_rotate_mueller_basis(&m, f, g, f, g),
        Ok(mueller::rotate_mueller_basis(&m, f, g, f, g))
    );
    let elsewhere = FrameField::Duff.frame(DVec3::X);
    assert_eq!(
        mueller::try_rotate_mueller_basis(&m, f, elsewhere, f, g),
        Err(FrameError::NotAligned)
    );
    assert!(mueller::try_lift(&m, f, g).is_ok());
    assert_eq!(
        mueller::try_lift(&m, f * 2.0, g),
        Err(FrameError::NotOrthonormal)
    );
}

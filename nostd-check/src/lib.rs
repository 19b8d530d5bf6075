//! A `#![no_std]` crate that calls every kernel family of `s2l2` built with
//! `default-features = false, features = ["libm"]`. `.ci/run` builds it for
//! `x86_64-unknown-none` and `thumbv7em-none-eabihf` (bare metal, no `std` in
//! the sysroot), so a `std` dependency anywhere in the runtime fails the build.

#![no_std]

use glam::{Mat3, Quat, Vec3};
use s2l2::{frame, mueller, representation, sh2, stokes, wigner, Complex, FrameField};

/// ₂Y₂ₘ in every form (the θφ and Euler forms call `libm::sincosf`).
pub fn sh2_all(q: Quat, theta: f32, phi: f32) -> [[Complex<f32>; 5]; 4] {
    [
        sh2::theta_phi(theta, phi),
        sh2::euler(phi, theta, 0.25),
        sh2::quaternion(q),
        sh2::matrix(Mat3::from_quat(q)),
    ]
}

/// D² in the quaternion and Euler forms (f64).
pub fn wigner_all(q: glam::DQuat, a: f64) -> [wigner::Matrix<f64>; 2] {
    [wigner::quaternion(q), wigner::euler(a, a, a)]
}

/// Encode at a direction in every frame field, decode, rotate, distance, and
/// the checked API (`FrameError` is a `core::error::Error`).
pub fn representation_all(w: Vec3, s: [f32; 4], q: Quat) -> Option<f32> {
    let mut acc = 0.0;
    for field in [
        FrameField::ThetaPhi,
        FrameField::PhiTheta,
        FrameField::Geodesic,
        FrameField::Duff,
        FrameField::CubeMap,
        FrameField::Perspective {
            up: [0.0, 1.0, 0.0],
        },
    ] {
        let r = representation::encode_direction(w, field, s);
        let back = representation::decode_direction(w, field, r);
        let f = field.frame(w);
        let moved = representation::rotate(q, r);
        acc += representation::distance(&moved, &representation::encode_frame(f, back));
        let (_, theta, _) = field.euler(w);
        acc += theta;
    }
    let e: &dyn core::error::Error = &frame::FrameError::ZeroQuaternion;
    let _ = e;
    representation::try_encode_quaternion(q, s).ok()?;
    Some(acc)
}

/// Stokes and Mueller calculus (f64).
pub fn mueller_all(theta: f64, cos_i: f64, eta: f64) -> [[f64; 4]; 4] {
    let f = FrameField::Duff.frame(glam::DVec3::Z);
    let g = FrameField::Geodesic.frame(glam::DVec3::Z);
    let s = stokes::rotate([1.0, 0.5, 0.0, 0.0], f, g);
    let m = mueller::mul(
        &mueller::rotated_element(theta, &mueller::specular_reflection(cos_i, eta)),
        &mueller::linear_retarder(theta),
    );
    let _ = mueller::apply(&m, s);
    m
}

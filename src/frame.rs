//! Conversions of a frame `F = [x̂, ŷ, ω̂]` (a rotation matrix) to a quaternion and
//! to ZYZ Euler angles, and the checks the checked APIs use.
//!
//! ```
//! use glam::{DMat3, DQuat};
//! use s2l2::frame;
//! let q = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_y(1.0) * DQuat::from_rotation_z(-0.6);
//! let f = DMat3::from_quat(q).to_cols_array_2d();
//! let back = frame::to_quaternion(f);
//! assert!((DQuat::from_xyzw(back[1], back[2], back[3], back[0]).dot(q).abs() - 1.0).abs() < 1e-15);
//! assert_eq!(frame::check_rotation(f), Ok(()));
//! ```

use crate::real::Real;

/// `[q0, q1, q2, q3]` (scalar first, `q0 ≥ 0`) of a rotation given by its columns,
/// by Shepperd's method (the largest of `1 + tr`, `1 + 2F_ii − tr` is the pivot),
/// accurate for every rotation. A non-orthonormal input gives the quaternion of
/// its pivot-based projection (not the nearest rotation).
///
/// ```
/// use glam::DMat3;
/// // A turn by 0.5 rad about ẑ: q = (cos 0.25, 0, 0, sin 0.25).
/// let q = s2l2::frame::to_quaternion(DMat3::from_rotation_z(0.5).to_cols_array_2d());
/// assert!((q[0] - 0.25f64.cos()).abs() < 1e-15 && (q[3] - 0.25f64.sin()).abs() < 1e-15);
/// assert_eq!([q[1], q[2]], [0.0, 0.0]);
/// // A half turn about x̂ (trace −1, pivot q1): q = (0, 1, 0, 0).
/// let h = s2l2::frame::to_quaternion(DMat3::from_diagonal(glam::DVec3::new(1.0, -1.0, -1.0)).to_cols_array_2d());
/// assert_eq!(h, [0.0, 1.0, 0.0, 0.0]);
/// ```
#[must_use]
pub fn to_quaternion<T: Real>(cols: [[T; 3]; 3]) -> [T; 4] {
    let f = |r: usize, c: usize| cols[c][r];
    let (one, quarter) = (T::from_f64(1.0), T::from_f64(0.25));
    let tr = f(0, 0) + f(1, 1) + f(2, 2);
    let cands = [tr, f(0, 0), f(1, 1), f(2, 2)];
    let mut k = 0;
    for i in 1..4 {
        if cands[i] > cands[k] {
            k = i;
        }
    }
    let q = match k {
        0 => {
            let s = (one + tr).sqrt_() * T::from_f64(2.0); // 4 q0
            [
                quarter * s,
                (f(2, 1) - f(1, 2)) / s,
                (f(0, 2) - f(2, 0)) / s,
                (f(1, 0) - f(0, 1)) / s,
            ]
        }
        1 => {
            let s = (one + f(0, 0) - f(1, 1) - f(2, 2)).sqrt_() * T::from_f64(2.0); // 4 q1
            [
                (f(2, 1) - f(1, 2)) / s,
                quarter * s,
                (f(0, 1) + f(1, 0)) / s,
                (f(0, 2) + f(2, 0)) / s,
            ]
        }
        2 => {
            let s = (one + f(1, 1) - f(0, 0) - f(2, 2)).sqrt_() * T::from_f64(2.0); // 4 q2
            [
                (f(0, 2) - f(2, 0)) / s,
                (f(0, 1) + f(1, 0)) / s,
                quarter * s,
                (f(1, 2) + f(2, 1)) / s,
            ]
        }
        _ => {
            let s = (one + f(2, 2) - f(0, 0) - f(1, 1)).sqrt_() * T::from_f64(2.0); // 4 q3
            [
                (f(1, 0) - f(0, 1)) / s,
                (f(0, 2) + f(2, 0)) / s,
                (f(1, 2) + f(2, 1)) / s,
                quarter * s,
            ]
        }
    };
    if q[0] < T::from_f64(0.0) {
        q.map(|x| -x)
    } else {
        q
    }
}

/// ZYZ Euler angles `(φ, θ, ψ)` with `F = R_z(φ) R_y(θ) R_z(ψ)`, `θ ∈ [0, π]`, from
/// the quaternion: `θ = 2 atan2(|R_b|, |R_a|)`, `φ + ψ = 2 arg R_a`, `ψ − φ = 2 arg R_b`.
/// In gimbal lock only one combination is defined and `ψ = 0` is returned
/// (`R_b = 0`: φ = 2 arg R_a; `R_a = 0`: φ = −2 arg R_b).
///
/// ```
/// use glam::DQuat;
/// let (phi, theta, psi) = (0.7_f64, 1.9, -2.5);
/// let q = DQuat::from_rotation_z(phi) * DQuat::from_rotation_y(theta) * DQuat::from_rotation_z(psi);
/// let (a, b, c) = s2l2::frame::to_euler(glam::DMat3::from_quat(q).to_cols_array_2d());
/// assert!((a - phi).abs() < 1e-14 && (b - theta).abs() < 1e-14 && (c - psi).abs() < 1e-14);
/// // Gimbal lock (θ = 0): only φ + ψ is defined; ψ = 0 is returned.
/// let lock = glam::DMat3::from_rotation_z(0.9).to_cols_array_2d();
/// let (a, b, c) = s2l2::frame::to_euler(lock);
/// assert!((a - 0.9).abs() < 1e-15 && b == 0.0 && c == 0.0);
/// ```
#[must_use]
pub fn to_euler<T: Real>(cols: [[T; 3]; 3]) -> (T, T, T) {
    let [q0, q1, q2, q3] = to_quaternion(cols);
    let zero = T::from_f64(0.0);
    let two = T::from_f64(2.0);
    let ma = (q0 * q0 + q3 * q3).sqrt_();
    let mb = (q1 * q1 + q2 * q2).sqrt_();
    let theta = two * mb.atan2_(ma);
    if mb == zero {
        return (two * q3.atan2_(q0), theta, zero);
    }
    if ma == zero {
        return (-(two * q1.atan2_(q2)), theta, zero);
    }
    let sum = q3.atan2_(q0); // (φ + ψ)/2
    let diff = q1.atan2_(q2); // (ψ − φ)/2
    (sum - diff, theta, sum + diff)
}

/// Why a frame was rejected by a checked API.
///
/// ```
/// use glam::DMat3;
/// use s2l2::{frame::FrameError, representation as rep};
/// let s = [1.0, 0.5, 0.0, 0.0];
/// let scaled = DMat3::IDENTITY * 2.0;
/// assert_eq!(rep::try_encode_frame(scaled, s), Err(FrameError::NotOrthonormal));
/// assert_eq!(FrameError::ZeroQuaternion.to_string(), "the quaternion is zero");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// A component is NaN or infinite.
    NotFinite,
    /// The columns are not orthonormal with determinant +1 (within the tolerance).
    NotOrthonormal,
    /// The third column is not the given direction (within the tolerance).
    NotAligned,
    /// The direction is not a unit vector (within the tolerance).
    NotUnit,
    /// The quaternion is zero: it is no rotation.
    ZeroQuaternion,
    /// A reference vector is parallel to the direction (or zero), so it spans no
    /// Stokes basis.
    Parallel,
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            FrameError::NotFinite => "frame or direction is not finite",
            FrameError::NotOrthonormal => "frame is not a rotation (orthonormal, det +1)",
            FrameError::NotAligned => "the frame's third column is not the direction",
            FrameError::NotUnit => "direction is not a unit vector",
            FrameError::ZeroQuaternion => "the quaternion is zero",
            FrameError::Parallel => "the reference vector is parallel to the direction",
        })
    }
}

/// `core::error::Error`, so that it also converts into `std` errors (no_std too).
impl core::error::Error for FrameError {}

/// Tolerance of the checks: `1e-6` in f32 and `1e-12` in f64, on every entry of
/// `FᵀF − I` and on `det F − 1`.
///
/// ```
/// assert_eq!(s2l2::frame::tolerance::<f32>(), 1e-6);
/// assert_eq!(s2l2::frame::tolerance::<f64>(), 1e-12);
/// ```
pub fn tolerance<T: Real>() -> f64 {
    if core::mem::size_of::<T>() == 4 {
        1e-6
    } else {
        1e-12
    }
}

/// Checks that `cols` is a rotation matrix.
///
/// ```
/// use glam::{DMat3, DVec3};
/// use s2l2::frame::{check_rotation, FrameError};
/// assert_eq!(check_rotation(DMat3::from_rotation_x(1.0).to_cols_array_2d()), Ok(()));
/// // A reflection is orthonormal but has det −1.
/// let mirror = DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)).to_cols_array_2d();
/// assert_eq!(check_rotation(mirror), Err(FrameError::NotOrthonormal));
/// let mut nan = DMat3::IDENTITY.to_cols_array_2d();
/// nan[1][2] = f64::NAN;
/// assert_eq!(check_rotation(nan), Err(FrameError::NotFinite));
/// ```
pub fn check_rotation<T: Real>(cols: [[T; 3]; 3]) -> Result<(), FrameError> {
    let c = cols.map(|v| v.map(|x| x.to_f64()));
    if c.iter().flatten().any(|x| !x.is_finite()) {
        return Err(FrameError::NotFinite);
    }
    let tol = tolerance::<T>();
    for i in 0..3 {
        for j in 0..3 {
            let d: f64 = (0..3).map(|k| c[i][k] * c[j][k]).sum();
            if (d - if i == j { 1.0 } else { 0.0 }).abs() > tol {
                return Err(FrameError::NotOrthonormal);
            }
        }
    }
    let det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1])
        - c[1][0] * (c[0][1] * c[2][2] - c[0][2] * c[2][1])
        + c[2][0] * (c[0][1] * c[1][2] - c[0][2] * c[1][1]);
    if (det - 1.0).abs() > tol {
        return Err(FrameError::NotOrthonormal);
    }
    Ok(())
}

/// Checks that `cols` is a rotation whose third column is the unit direction `w`.
///
/// ```
/// use s2l2::{frame::{check_frame_at, FrameError}, FrameField};
/// let w = [0.0, 0.6, -0.8];
/// let f = FrameField::Duff.columns(w);
/// assert_eq!(check_frame_at(f, w), Ok(()));
/// assert_eq!(check_frame_at(f, [0.0, 0.0, 1.0]), Err(FrameError::NotAligned));
/// assert_eq!(check_frame_at(f, [0.0, 1.2, -1.6]), Err(FrameError::NotUnit));
/// ```
pub fn check_frame_at<T: Real>(cols: [[T; 3]; 3], w: [T; 3]) -> Result<(), FrameError> {
    check_rotation(cols)?;
    let w = w.map(|x| x.to_f64());
    if w.iter().any(|x| !x.is_finite()) {
        return Err(FrameError::NotFinite);
    }
    let tol = tolerance::<T>();
    if ((w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) - 1.0).abs() > tol {
        return Err(FrameError::NotUnit);
    }
    let tol_aligned = crate::math::Float::sqrt_(tol);
    if (0..3).any(|i| (cols[2][i].to_f64() - w[i]).abs() > tol_aligned) {
        return Err(FrameError::NotAligned);
    }
    Ok(())
}

/// Checks that `q` (scalar first) is finite and non-zero, i.e. the rotation
/// `q/|q|` (its magnitude is free: the typed API rescales it exactly).
///
/// ```
/// use s2l2::frame::{check_quaternion, FrameError};
/// assert_eq!(check_quaternion([0.0_f32; 4]), Err(FrameError::ZeroQuaternion));
/// assert_eq!(check_quaternion([f64::INFINITY, 0.0, 0.0, 0.0]), Err(FrameError::NotFinite));
/// assert_eq!(check_quaternion([1e-300, 0.0, 0.0, 0.0]), Ok(())); // the identity, unnormalized
/// ```
pub fn check_quaternion<T: Real>(q: [T; 4]) -> Result<(), FrameError> {
    let c = q.map(|x| x.to_f64());
    if c.iter().any(|x| !x.is_finite()) {
        return Err(FrameError::NotFinite);
    }
    if c.iter().all(|&x| x == 0.0) {
        return Err(FrameError::ZeroQuaternion);
    }
    Ok(())
}

//! The precision of the experiment: f32 with glam's `Quat`/`Mat3`, f64 with
//! `DQuat`/`DMat3`.

use s2l2::{Frame, Quaternion, Real};

/// `f32` or `f64` with the glam quaternion and matrix of that precision.
pub trait Scalar: Real + Send + Sync + 'static {
    /// `Quat` or `DQuat`.
    type Quat: Quaternion<Real = Self> + Copy + Send + Sync;
    /// `Mat3` or `DMat3` (a frame: columns x̂, ŷ, ω̂).
    type Mat: Frame<Real = Self> + Copy + Send + Sync;
    /// The identity rotation.
    fn quat_identity() -> Self::Quat;
    /// The rotation by `angle` about the unit `axis` (glam's `from_axis_angle`).
    fn quat_axis_angle(axis: [Self; 3], angle: Self) -> Self::Quat;
    /// The Hamilton product `a ⊗ b` (first `b`, then `a`).
    fn quat_mul(a: Self::Quat, b: Self::Quat) -> Self::Quat;
    /// The rotation matrix of a unit quaternion.
    fn quat_to_mat(q: Self::Quat) -> Self::Mat;
    /// matmul
    fn mat_mul(a: Self::Mat, b: Self::Mat) -> Self::Mat;
}

macro_rules! impl_scalar {
    ($t:ty, $quat:ty, $mat:ty, $vec:ty) => {
        impl Scalar for $t {
            type Quat = $quat;
            type Mat = $mat;
            #[inline]
            fn quat_identity() -> $quat {
                <$quat>::IDENTITY
            }
            #[inline]
            fn quat_axis_angle(axis: [$t; 3], angle: $t) -> $quat {
                <$quat>::from_axis_angle(<$vec>::from_array(axis), angle)
            }
            #[inline]
            fn quat_mul(a: $quat, b: $quat) -> $quat {
                a * b
            }
            #[inline]
            fn quat_to_mat(q: $quat) -> $mat {
                <$mat>::from_quat(q)
            }
            #[inline]
            fn mat_mul(a: $mat, b: $mat) -> $mat {
                a * b
            }
        }
    };
}
impl_scalar!(f32, glam::Quat, glam::Mat3, glam::Vec3);
impl_scalar!(f64, glam::DQuat, glam::DMat3, glam::DVec3);

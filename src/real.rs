//! The two precisions and the glam types of each.

use crate::raw;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
    impl Sealed for glam::Quat {}
    impl Sealed for glam::DQuat {}
    impl Sealed for glam::Mat3 {}
    impl Sealed for glam::DMat3 {}
}

/// `f32` or `f64`, with the raw kernels of that precision.
pub trait Real:
    sealed::Sealed
    + Copy
    + Default
    + core::fmt::Debug
    + PartialOrd
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
{
    #[doc(hidden)]
    fn sh2_theta_phi(theta: Self, phi: Self) -> [[Self; 2]; 5];
    #[doc(hidden)]
    fn sh2_euler(phi: Self, theta: Self, psi: Self) -> [[Self; 2]; 5];
    #[doc(hidden)]
    fn sh2_quaternion(q: [Self; 4]) -> [[Self; 2]; 5];
    #[doc(hidden)]
    fn sh2_matrix(cols: [[Self; 3]; 3]) -> [[Self; 2]; 5];
    #[doc(hidden)]
    fn wigner_d2_euler(phi: Self, theta: Self, psi: Self) -> [[[Self; 2]; 5]; 5];
    #[doc(hidden)]
    fn wigner_d2_quaternion(q: [Self; 4]) -> [[[Self; 2]; 5]; 5];
    #[doc(hidden)]
    fn wigner_d2_matrix(cols: [[Self; 3]; 3]) -> [[[Self; 2]; 5]; 5];
}

macro_rules! impl_real {
    ($t:ident) => {
        impl Real for $t {
            #[inline]
            fn sh2_theta_phi(theta: $t, phi: $t) -> [[$t; 2]; 5] {
                raw::$t::sh2_theta_phi(theta, phi)
            }
            #[inline]
            fn sh2_euler(phi: $t, theta: $t, psi: $t) -> [[$t; 2]; 5] {
                raw::$t::sh2_euler(phi, theta, psi)
            }
            #[inline]
            fn sh2_quaternion(q: [$t; 4]) -> [[$t; 2]; 5] {
                raw::$t::sh2_quaternion(q)
            }
            #[inline]
            fn sh2_matrix(cols: [[$t; 3]; 3]) -> [[$t; 2]; 5] {
                raw::$t::sh2_matrix(cols)
            }
            #[inline]
            fn wigner_d2_euler(phi: $t, theta: $t, psi: $t) -> [[[$t; 2]; 5]; 5] {
                raw::$t::wigner_d2_euler(phi, theta, psi)
            }
            #[inline]
            fn wigner_d2_quaternion(q: [$t; 4]) -> [[[$t; 2]; 5]; 5] {
                raw::$t::wigner_d2_quaternion(q)
            }
            #[inline]
            fn wigner_d2_matrix(cols: [[$t; 3]; 3]) -> [[[$t; 2]; 5]; 5] {
                raw::$t::wigner_d2_matrix(cols)
            }
        }
    };
}
impl_real!(f32);
impl_real!(f64);

/// A glam quaternion (`Quat` or `DQuat`), read scalar first: `[w, x, y, z]`.
pub trait Quaternion: sealed::Sealed + Copy {
    /// Its precision.
    type Real: Real;
    /// `[q0, q1, q2, q3] = [w, x, y, z]`.
    fn scalar_first(self) -> [Self::Real; 4];
}

impl Quaternion for glam::Quat {
    type Real = f32;
    #[inline]
    fn scalar_first(self) -> [f32; 4] {
        [self.w, self.x, self.y, self.z]
    }
}

impl Quaternion for glam::DQuat {
    type Real = f64;
    #[inline]
    fn scalar_first(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }
}

/// A glam 3×3 matrix (`Mat3` or `DMat3`) holding a frame: columns `x̂, ŷ, ω̂`.
pub trait Frame: sealed::Sealed + Copy {
    /// Its precision.
    type Real: Real;
    /// The columns.
    fn columns(self) -> [[Self::Real; 3]; 3];
}

impl Frame for glam::Mat3 {
    type Real = f32;
    #[inline]
    fn columns(self) -> [[f32; 3]; 3] {
        self.to_cols_array_2d()
    }
}

impl Frame for glam::DMat3 {
    type Real = f64;
    #[inline]
    fn columns(self) -> [[f64; 3]; 3] {
        self.to_cols_array_2d()
    }
}

//! The two precisions, each with the raw kernels of the library.

use std::fmt::Debug;
use std::str::FromStr;

use s2l2::FrameField;

/// `--precision`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// `f64` (the default).
    F64,
    /// `f32`.
    F32,
}

impl Precision {
    /// Parses the name given on the command line.
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "f64" => Ok(Self::F64),
            "f32" => Ok(Self::F32),
            _ => Err(format!("unknown precision {name:?} (expected f64 or f32)")),
        }
    }
}

/// `f32` or `f64`: parsed with `str::parse`, printed with `{:?}` (shortest
/// round trip) and evaluated with the `s2l2::raw` kernels of that precision
/// (and, for directions, the library's frame fields and `encode_direction`).
pub trait Real: Copy + Default + Debug + FromStr {
    /// How far from 1 the length of an input direction may be: `1e-6` for
    /// `f64`, `1e-5` for `f32` (about 80 ulps of 1, so that directions
    /// printed to 7 digits pass).
    const UNIT_TOLERANCE: f64;
    /// As `f64` (exact).
    fn to_f64(self) -> f64;
    /// `s2l2::raw::*::sh2_theta_phi`.
    fn sh2_theta_phi(theta: Self, phi: Self) -> [[Self; 2]; 5];
    /// `s2l2::raw::*::sh2_euler`.
    fn sh2_euler(phi: Self, theta: Self, psi: Self) -> [[Self; 2]; 5];
    /// `s2l2::raw::*::sh2_quaternion`.
    fn sh2_quaternion(q: [Self; 4]) -> [[Self; 2]; 5];
    /// `s2l2::raw::*::sh2_matrix` (columns of F).
    fn sh2_matrix(cols: [[Self; 3]; 3]) -> [[Self; 2]; 5];
    /// `s2l2::raw::*::wigner_d2_euler`.
    fn wigner_d2_euler(phi: Self, theta: Self, psi: Self) -> [[[Self; 2]; 5]; 5];
    /// `s2l2::raw::*::wigner_d2_quaternion`.
    fn wigner_d2_quaternion(q: [Self; 4]) -> [[[Self; 2]; 5]; 5];
    /// `s2l2::raw::*::wigner_d2_matrix` (columns of F).
    fn wigner_d2_matrix(cols: [[Self; 3]; 3]) -> [[[Self; 2]; 5]; 5];
    /// `s2l2::raw::*::encode_theta_phi`.
    fn encode_theta_phi(theta: Self, phi: Self, s: [Self; 4]) -> [Self; 12];
    /// `s2l2::raw::*::encode_euler`.
    fn encode_euler(phi: Self, theta: Self, psi: Self, s: [Self; 4]) -> [Self; 12];
    /// `s2l2::raw::*::encode_quaternion`.
    fn encode_quaternion(q: [Self; 4], s: [Self; 4]) -> [Self; 12];
    /// `s2l2::raw::*::encode_matrix` (columns of F).
    fn encode_matrix(cols: [[Self; 3]; 3], s: [Self; 4]) -> [Self; 12];
    /// `s2l2::representation::encode_direction` (glam `Vec3` or `DVec3`).
    fn encode_direction(w: [Self; 3], field: FrameField, s: [Self; 4]) -> [Self; 12];
    /// `s2l2::raw::*::decode_theta_phi`.
    fn decode_theta_phi(theta: Self, phi: Self, r: [Self; 12]) -> [Self; 4];
    /// `s2l2::raw::*::decode_euler`.
    fn decode_euler(phi: Self, theta: Self, psi: Self, r: [Self; 12]) -> [Self; 4];
    /// `s2l2::raw::*::decode_quaternion`.
    fn decode_quaternion(q: [Self; 4], r: [Self; 12]) -> [Self; 4];
    /// `s2l2::raw::*::decode_matrix` (columns of F).
    fn decode_matrix(cols: [[Self; 3]; 3], r: [Self; 12]) -> [Self; 4];
    /// `s2l2::representation::decode_direction` (glam `Vec3` or `DVec3`).
    fn decode_direction(w: [Self; 3], field: FrameField, r: [Self; 12]) -> [Self; 4];
    /// `FrameField::columns`: the columns x, y, omega of the frame at `w`.
    fn frame_columns(field: FrameField, w: [Self; 3]) -> [[Self; 3]; 3];
}

macro_rules! impl_real {
    ($t:ident, $vec:ty, $tolerance:expr) => {
        impl Real for $t {
            const UNIT_TOLERANCE: f64 = $tolerance;
            fn to_f64(self) -> f64 {
                s2l2::Real::to_f64(self)
            }
            fn sh2_theta_phi(theta: $t, phi: $t) -> [[$t; 2]; 5] {
                s2l2::raw::$t::sh2_theta_phi(theta, phi)
            }
            fn sh2_euler(phi: $t, theta: $t, psi: $t) -> [[$t; 2]; 5] {
                s2l2::raw::$t::sh2_euler(phi, theta, psi)
            }
            fn sh2_quaternion(q: [$t; 4]) -> [[$t; 2]; 5] {
                s2l2::raw::$t::sh2_quaternion(q)
            }
            fn sh2_matrix(cols: [[$t; 3]; 3]) -> [[$t; 2]; 5] {
                s2l2::raw::$t::sh2_matrix(cols)
            }
            fn wigner_d2_euler(phi: $t, theta: $t, psi: $t) -> [[[$t; 2]; 5]; 5] {
                s2l2::raw::$t::wigner_d2_euler(phi, theta, psi)
            }
            fn wigner_d2_quaternion(q: [$t; 4]) -> [[[$t; 2]; 5]; 5] {
                s2l2::raw::$t::wigner_d2_quaternion(q)
            }
            fn wigner_d2_matrix(cols: [[$t; 3]; 3]) -> [[[$t; 2]; 5]; 5] {
                s2l2::raw::$t::wigner_d2_matrix(cols)
            }
            fn encode_theta_phi(theta: $t, phi: $t, s: [$t; 4]) -> [$t; 12] {
                s2l2::raw::$t::encode_theta_phi(theta, phi, s)
            }
            fn encode_euler(phi: $t, theta: $t, psi: $t, s: [$t; 4]) -> [$t; 12] {
                s2l2::raw::$t::encode_euler(phi, theta, psi, s)
            }
            fn encode_quaternion(q: [$t; 4], s: [$t; 4]) -> [$t; 12] {
                s2l2::raw::$t::encode_quaternion(q, s)
            }
            fn encode_matrix(cols: [[$t; 3]; 3], s: [$t; 4]) -> [$t; 12] {
                s2l2::raw::$t::encode_matrix(cols, s)
            }
            fn encode_direction(w: [$t; 3], field: FrameField, s: [$t; 4]) -> [$t; 12] {
                s2l2::representation::encode_direction(<$vec>::from_array(w), field, s)
            }
            fn decode_theta_phi(theta: $t, phi: $t, r: [$t; 12]) -> [$t; 4] {
                s2l2::raw::$t::decode_theta_phi(theta, phi, r)
            }
            fn decode_euler(phi: $t, theta: $t, psi: $t, r: [$t; 12]) -> [$t; 4] {
                s2l2::raw::$t::decode_euler(phi, theta, psi, r)
            }
            fn decode_quaternion(q: [$t; 4], r: [$t; 12]) -> [$t; 4] {
                s2l2::raw::$t::decode_quaternion(q, r)
            }
            fn decode_matrix(cols: [[$t; 3]; 3], r: [$t; 12]) -> [$t; 4] {
                s2l2::raw::$t::decode_matrix(cols, r)
            }
            fn decode_direction(w: [$t; 3], field: FrameField, r: [$t; 12]) -> [$t; 4] {
                s2l2::representation::decode_direction(<$vec>::from_array(w), field, r)
            }
            fn frame_columns(field: FrameField, w: [$t; 3]) -> [[$t; 3]; 3] {
                field.columns::<$t>(w)
            }
        }
    };
}
impl_real!(f32, glam::Vec3, 1e-5);
impl_real!(f64, glam::DVec3, 1e-6);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precision_names() {
        assert_eq!(Precision::parse("f64"), Ok(Precision::F64));
        assert_eq!(Precision::parse("f32"), Ok(Precision::F32));
        assert!(Precision::parse("F32")
            .unwrap_err()
            .contains("unknown precision \"F32\""));
    }
}

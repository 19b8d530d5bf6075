//! The two precisions, each with the raw kernels of the library.

use std::fmt::Debug;
use std::str::FromStr;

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
/// round trip) and evaluated with the `s2l2::raw` kernels of that precision.
pub trait Real: Copy + Default + Debug + FromStr {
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
}

macro_rules! impl_real {
    ($t:ident) => {
        impl Real for $t {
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
        }
    };
}
impl_real!(f32);
impl_real!(f64);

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

//! `--precision`, and what the CLI needs of a precision beyond the library's
//! [`s2l2::Real`] (whose methods are the raw kernels of the kernel table).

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

/// `f32` or `f64` as the CLI reads it: parsed with `str::parse`, evaluated with the
/// library's kernels of that precision ([`s2l2::Real`]'s methods, generated from the
/// kernel table) and, for directions, its frame fields and `encode_direction`.
pub trait Number: s2l2::Real + FromStr + fast_float2::FastFloat {
    /// How far from 1 the length of an input direction may be: `1e-6` for
    /// `f64`, `1e-5` for `f32` (about 80 ulps of 1, so that directions
    /// printed to 7 digits pass).
    const UNIT_TOLERANCE: f64;
    /// glam's vector of this precision (`Vec3`, `DVec3`).
    type Vec3: s2l2::Direction<Real = Self>;
    /// `[x, y, z]` as [`Number::Vec3`].
    fn vec3(w: [Self; 3]) -> Self::Vec3;
}

impl Number for f32 {
    const UNIT_TOLERANCE: f64 = 1e-5;
    type Vec3 = glam::Vec3;
    fn vec3(w: [f32; 3]) -> glam::Vec3 {
        glam::Vec3::from_array(w)
    }
}

impl Number for f64 {
    const UNIT_TOLERANCE: f64 = 1e-6;
    type Vec3 = glam::DVec3;
    fn vec3(w: [f64; 3]) -> glam::DVec3 {
        glam::DVec3::from_array(w)
    }
}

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

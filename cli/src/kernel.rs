//! The kernels and input forms named on the command line, and their evaluation.

use crate::real::Real;

/// A form that gives a rotation (a frame F).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rotation {
    /// `euler`: φ, θ, ψ with F = R_z(φ) R_y(θ) R_z(ψ).
    Euler,
    /// `quaternion`: q0, q1, q2, q3, scalar first.
    Quaternion,
    /// `matrix`: the 9 entries of F, row by row.
    Matrix,
}

/// The input form of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// `theta-phi`: θ, φ.
    ThetaPhi,
    /// A rotation.
    Rotation(Rotation),
}

/// A kernel with its input form; D² takes only rotations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// `sh2`: ₂Y₂ₘ, m = −2…2.
    Sh2(Form),
    /// `wigner-d2`: D²_{m′m}, rows m′ = −2…2, columns m = −2…2.
    WignerD2(Rotation),
}

/// The result of one row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output<T> {
    /// ₂Y₂ₘ as `[re, im]`.
    Sh2([[T; 2]; 5]),
    /// D²_{m′m} as `[re, im]`, indexed `[m′][m]`.
    WignerD2([[[T; 2]; 5]; 5]),
}

impl Form {
    /// Parses the name given to `--form`.
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "theta-phi" => Ok(Self::ThetaPhi),
            "euler" => Ok(Self::Rotation(Rotation::Euler)),
            "quaternion" => Ok(Self::Rotation(Rotation::Quaternion)),
            "matrix" => Ok(Self::Rotation(Rotation::Matrix)),
            _ => Err(format!(
                "unknown form {name:?} (expected theta-phi, euler, quaternion or matrix)"
            )),
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::ThetaPhi => "theta-phi",
            Self::Rotation(Rotation::Euler) => "euler",
            Self::Rotation(Rotation::Quaternion) => "quaternion",
            Self::Rotation(Rotation::Matrix) => "matrix",
        }
    }

    /// The names of the input columns, in order.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            Self::ThetaPhi => &["theta", "phi"],
            Self::Rotation(Rotation::Euler) => &["phi", "theta", "psi"],
            Self::Rotation(Rotation::Quaternion) => &["q0", "q1", "q2", "q3"],
            Self::Rotation(Rotation::Matrix) => &[
                "F11", "F12", "F13", "F21", "F22", "F23", "F31", "F32", "F33",
            ],
        }
    }
}

impl Kernel {
    /// The kernel `name` with the form named `form` (the value of `--form`).
    pub fn new(name: &str, form: Option<&str>) -> Result<Self, String> {
        let sh2 = match name {
            "sh2" => true,
            "wigner-d2" => false,
            _ => {
                return Err(format!(
                    "unknown kernel {name:?} (expected sh2 or wigner-d2)"
                ))
            }
        };
        let form = Form::parse(form.ok_or("missing --form FORM")?)?;
        match (sh2, form) {
            (true, form) => Ok(Self::Sh2(form)),
            (false, Form::Rotation(r)) => Ok(Self::WignerD2(r)),
            (false, form) => Err(format!(
                "form {} is not valid for wigner-d2, which takes a rotation (expected euler, quaternion or matrix)",
                form.name()
            )),
        }
    }

    /// The input form.
    pub fn form(self) -> Form {
        match self {
            Self::Sh2(form) => form,
            Self::WignerD2(r) => Form::Rotation(r),
        }
    }

    /// Evaluates the kernel on one row of `self.form().columns().len()` numbers.
    pub fn evaluate<T: Real>(self, x: &[T]) -> Output<T> {
        match self {
            Self::Sh2(Form::ThetaPhi) => Output::Sh2(T::sh2_theta_phi(x[0], x[1])),
            Self::Sh2(Form::Rotation(Rotation::Euler)) => {
                Output::Sh2(T::sh2_euler(x[0], x[1], x[2]))
            }
            Self::Sh2(Form::Rotation(Rotation::Quaternion)) => {
                Output::Sh2(T::sh2_quaternion(quaternion(x)))
            }
            Self::Sh2(Form::Rotation(Rotation::Matrix)) => Output::Sh2(T::sh2_matrix(columns(x))),
            Self::WignerD2(Rotation::Euler) => {
                Output::WignerD2(T::wigner_d2_euler(x[0], x[1], x[2]))
            }
            Self::WignerD2(Rotation::Quaternion) => {
                Output::WignerD2(T::wigner_d2_quaternion(quaternion(x)))
            }
            Self::WignerD2(Rotation::Matrix) => Output::WignerD2(T::wigner_d2_matrix(columns(x))),
        }
    }
}

fn quaternion<T: Real>(x: &[T]) -> [T; 4] {
    [x[0], x[1], x[2], x[3]]
}

/// The columns of F from its entries row by row: `cols[c][r] = x[3r + c]`.
fn columns<T: Real>(x: &[T]) -> [[T; 3]; 3] {
    [[x[0], x[3], x[6]], [x[1], x[4], x[7]], [x[2], x[5], x[8]]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for name in ["theta-phi", "euler", "quaternion", "matrix"] {
            assert_eq!(Form::parse(name).unwrap().name(), name);
        }
        assert!(Form::parse("quat")
            .unwrap_err()
            .contains("unknown form \"quat\""));
    }

    #[test]
    fn kernels_and_forms() {
        let q = Form::Rotation(Rotation::Quaternion);
        assert_eq!(
            Kernel::new("sh2", Some("theta-phi")),
            Ok(Kernel::Sh2(Form::ThetaPhi))
        );
        assert_eq!(
            Kernel::new("wigner-d2", Some("quaternion")),
            Ok(Kernel::WignerD2(Rotation::Quaternion))
        );
        assert_eq!(Kernel::WignerD2(Rotation::Quaternion).form(), q);
        let err = |name, form| Kernel::new(name, form).unwrap_err();
        assert!(
            err("wigner-d2", Some("theta-phi")).contains("theta-phi is not valid for wigner-d2")
        );
        assert!(err("sh3", None).contains("unknown kernel \"sh3\""));
        assert!(err("sh2", None).contains("missing --form"));
        assert!(err("sh2", Some("quat")).contains("unknown form \"quat\""));
    }

    #[test]
    fn matrix_rows_become_columns() {
        let x: Vec<f64> = (1..=9).map(f64::from).collect();
        assert_eq!(
            columns(&x),
            [[1.0, 4.0, 7.0], [2.0, 5.0, 8.0], [3.0, 6.0, 9.0]]
        );
    }

    #[test]
    fn identity_forms_agree() {
        let by_q =
            Kernel::Sh2(Form::Rotation(Rotation::Quaternion)).evaluate(&[1.0f64, 0.0, 0.0, 0.0]);
        let by_m = Kernel::Sh2(Form::Rotation(Rotation::Matrix))
            .evaluate(&[1.0f64, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let by_e = Kernel::Sh2(Form::Rotation(Rotation::Euler)).evaluate(&[0.0f64; 3]);
        let by_tp = Kernel::Sh2(Form::ThetaPhi).evaluate(&[0.0f64; 2]);
        for out in [by_m, by_e, by_tp] {
            let (Output::Sh2(a), Output::Sh2(b)) = (by_q, out) else {
                panic!("sh2 gives sh2")
            };
            for (a, b) in a.iter().flatten().zip(b.iter().flatten()) {
                assert!((a - b).abs() < 1e-15);
            }
        }
    }
}

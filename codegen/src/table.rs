//! The kernel table: every kernel in every form, with the signature of its
//! emitted function. This is the one list that the rest of the project
//! enumerates: the proc-macro's `for_each_kernel!` hands it to the runtime
//! crate (raw kernels, the `Real` trait, the batch kernels, the runtime
//! [`Kernel`]/[`Form`] vocabulary), and through that to the CLI, the benches and
//! the tests. Adding a form to [`Kernel::forms`] adds it everywhere.

use crate::derive::Form;
use crate::kernels::Kernel;

/// How a parameter or result of an emitted function is laid out; every shape
/// is a contiguous run of scalars (its [`Shape::len`]) in row-major order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One scalar `T`.
    Scalar,
    /// `[T; n]`.
    Array(usize),
    /// `[[T; 3]; 3]`: a frame's columns `[x̂, ŷ, ω̂]`.
    Columns,
    /// `[[T; 2]; 5]`: ₂Y₂ₘ as `[re, im]`, m = −2…2.
    Complex5,
    /// `[[[T; 2]; 5]; 5]`: D²_{m′m} as `[re, im]`, rows m′, columns m.
    Complex5x5,
}

impl Shape {
    /// The number of scalars.
    pub fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Array(n) => n,
            Shape::Columns => 9,
            Shape::Complex5 => 10,
            Shape::Complex5x5 => 50,
        }
    }

    /// The array dimensions, outermost first (`[5, 5, 2]` for D²; `[3, 3]` for
    /// columns, indexed `[c][r]`; `[]` for a scalar).
    pub fn dims(self) -> Vec<usize> {
        match self {
            Shape::Scalar => vec![],
            Shape::Array(n) => vec![n],
            Shape::Columns => vec![3, 3],
            Shape::Complex5 => vec![5, 2],
            Shape::Complex5x5 => vec![5, 5, 2],
        }
    }

    /// Never: every shape holds at least one scalar.
    pub fn is_empty(self) -> bool {
        false
    }

    /// The Rust type over the scalar type `t` (`f32`, `f64`, `T`, `Self`).
    pub fn rust_type(self, t: &str) -> String {
        match self {
            Shape::Scalar => t.to_string(),
            Shape::Array(n) => format!("[{t}; {n}]"),
            Shape::Columns => format!("[[{t}; 3]; 3]"),
            Shape::Complex5 => format!("[[{t}; 2]; 5]"),
            Shape::Complex5x5 => format!("[[[{t}; 2]; 5]; 5]"),
        }
    }
}

/// A parameter of an emitted function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Param {
    /// Its name in the emitted function (`theta`, `q`, `cols`, `w`, `s`, …).
    pub name: &'static str,
    /// Its layout.
    pub shape: Shape,
}

/// One kernel in one form: an entry of the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Entry {
    /// The kernel.
    pub kernel: Kernel,
    /// Its input form.
    pub form: Form,
}

const fn p(name: &'static str, shape: Shape) -> Param {
    Param { name, shape }
}

impl Entry {
    /// The emitted function's name: `sh2_quaternion`, `frame_perspective`, …
    pub fn fn_name(self) -> String {
        format!("{}_{}", self.kernel.name(), self.form.name())
    }

    /// The name in UpperCamelCase: `Sh2Quaternion`, `FramePerspective`, …
    pub fn camel_name(self) -> String {
        self.fn_name()
            .split('_')
            .map(|w| {
                let mut c = w.chars();
                c.next()
                    .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                    .unwrap_or_default()
            })
            .collect()
    }

    /// Whether the form has angle inputs (evaluated with `sin_cos`).
    pub fn has_angles(self) -> bool {
        matches!(self.form, Form::ThetaPhi | Form::Euler)
    }

    /// The parameters that give the frame, in order (their scalars are the
    /// frame inputs of the kernel program, in order).
    pub fn frame_params(self) -> Vec<Param> {
        match self.form {
            Form::ThetaPhi => vec![p("theta", Shape::Scalar), p("phi", Shape::Scalar)],
            Form::Euler => vec![
                p("phi", Shape::Scalar),
                p("theta", Shape::Scalar),
                p("psi", Shape::Scalar),
            ],
            Form::Quaternion => vec![p("q", Shape::Array(4))],
            Form::Matrix => vec![p("cols", Shape::Columns)],
            Form::Upper
            | Form::GeodesicLower
            | Form::DuffLower
            | Form::ThetaPhiField
            | Form::PhiThetaField
            | Form::Perspective => vec![p("w", Shape::Array(3))],
        }
    }

    /// The parameter after the frame, if any: the Stokes vector `s` (encode),
    /// the S2L2 vector `r` (decode) or the up vector `u` (perspective frames).
    pub fn second_param(self) -> Option<Param> {
        match (self.kernel, self.form) {
            (Kernel::Encode, _) => Some(p("s", Shape::Array(4))),
            (Kernel::Decode, _) => Some(p("r", Shape::Array(12))),
            (Kernel::Frame, Form::Perspective) => Some(p("u", Shape::Array(3))),
            _ => None,
        }
    }

    /// One name for the frame parameters together: the parameter's own name when
    /// there is one (`q`, `cols`, `w`), else the form's (`theta_phi`, `euler`).
    pub fn frame_name(self) -> &'static str {
        match self.frame_params().as_slice() {
            [one] => one.name,
            _ => self.form.name(),
        }
    }

    /// A name for the result: `y` (₂Y₂ₘ), `d` (D²), `r` (S2L2), `s` (Stokes), `f` (frame).
    pub fn output_name(self) -> &'static str {
        match self.kernel {
            Kernel::Sh2 => "y",
            Kernel::WignerD2 => "d",
            Kernel::Encode => "r",
            Kernel::Decode => "s",
            Kernel::Frame => "f",
        }
    }

    /// Every parameter, in order.
    pub fn params(self) -> Vec<Param> {
        let mut v = self.frame_params();
        v.extend(self.second_param());
        v
    }

    /// The result's layout ([`Kernel::output`]).
    pub fn output(self) -> Shape {
        self.kernel.output()
    }

    /// Scalars of the frame parameters.
    pub fn frame_len(self) -> usize {
        self.frame_params().iter().map(|p| p.shape.len()).sum()
    }

    /// Scalars of the second parameter (0 without one).
    pub fn second_len(self) -> usize {
        self.second_param().map_or(0, |p| p.shape.len())
    }

    /// A one-sentence description (batch method docs, CLI help).
    pub fn summary(self) -> String {
        let what = match self.kernel {
            Kernel::Sh2 => "₂Y₂ₘ (m = −2…2)",
            Kernel::WignerD2 => "D²_{m′m}",
            Kernel::Encode => "S2L2 encode (Eq. 8) of Stokes vectors `s`",
            Kernel::Decode => "S2L2 decode (Eq. 9) of S2L2 vectors `r` into Stokes vectors",
            Kernel::Frame => "The frame columns (x̂, ŷ, ω̂)",
        };
        let frame = match self.form {
            Form::ThetaPhi => "the θφ frames at (θ, φ)",
            Form::Euler => "the frames R_z(φ) R_y(θ) R_z(ψ), given as (φ, θ, ψ)",
            Form::Quaternion => "the frames R(q), q scalar first (any non-zero length)",
            Form::Matrix => "frames given by their columns",
            Form::Upper => {
                "the geodesic (= Duff) field at unit directions w on the upper hemisphere (z ≥ +0)"
            }
            Form::GeodesicLower => {
                "the geodesic field at unit directions w with z ≤ −0 (NaN at the south pole)"
            }
            Form::DuffLower => "Duff's field at unit directions w with z ≤ −0",
            Form::ThetaPhiField => "the θφ field at unit directions w (NaN at the poles)",
            Form::PhiThetaField => "the φθ field at unit directions w (NaN at ±y)",
            Form::Perspective => {
                "the perspective field x̂ = normalize(u × w) at unit directions w (NaN where u ∥ w)"
            }
        };
        let join = match self.kernel {
            Kernel::Encode | Kernel::Decode => "in",
            _ => "of",
        };
        format!("{what} {join} {frame}.")
    }
}

impl Kernel {
    /// The layout of the kernel's result, the same in every form.
    pub fn output(self) -> Shape {
        match self {
            Kernel::Sh2 => Shape::Complex5,
            Kernel::WignerD2 => Shape::Complex5x5,
            Kernel::Encode => Shape::Array(12),
            Kernel::Decode => Shape::Array(4),
            Kernel::Frame => Shape::Columns,
        }
    }
}

/// Every entry: [`Kernel::ALL`], each in its [`Kernel::forms`].
pub fn entries() -> Vec<Entry> {
    Kernel::ALL
        .into_iter()
        .flat_map(|kernel| {
            kernel
                .forms()
                .iter()
                .map(move |&form| Entry { kernel, form })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_match_the_kernel_programs() {
        // The scalars of the parameters are the program's inputs, in order.
        for e in entries() {
            let names = crate::kernels::input_names(e.kernel, e.form);
            assert_eq!(
                e.frame_len() + e.second_len(),
                names.len(),
                "{}",
                e.fn_name()
            );
        }
    }

    #[test]
    fn names() {
        let e = Entry {
            kernel: Kernel::WignerD2,
            form: Form::Quaternion,
        };
        assert_eq!(e.fn_name(), "wigner_d2_quaternion");
        assert_eq!(e.camel_name(), "WignerD2Quaternion");
        assert_eq!(Shape::Complex5x5.rust_type("f32"), "[[[f32; 2]; 5]; 5]");
        assert_eq!(entries().len(), 4 + 3 + 7 + 7 + 6);
    }
}

//! The kernels and input forms named on the command line, and their evaluation.

use std::fmt;

use s2l2::FrameField;

use crate::precision::Number;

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

/// The input form of a row: how its first columns give the frame F.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Form {
    /// `theta-phi`: θ, φ.
    ThetaPhi,
    /// A rotation.
    Rotation(Rotation),
    /// `direction` with `--field`: x, y, z, a unit direction ω, and F the
    /// frame of the field at ω (the input of `frame`, and a form of `encode`
    /// and `decode`).
    Direction(FrameField),
}

/// A kernel with its input form; D² takes only rotations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// `sh2`: ₂Y₂ₘ, m = −2…2. The command line does not offer
    /// [`Form::Direction`] for it; evaluated, it gives ₂Y₂ₘ of the field's frame.
    Sh2(Form),
    /// `wigner-d2`: D²_{m′m}, rows m′ = −2…2, columns m = −2…2.
    WignerD2(Rotation),
    /// `frame --field FIELD`: the frame F of the field at a direction.
    Frame(FrameField),
    /// `encode`: the frame columns of the form, then s0…s3; gives r0…r11.
    Encode(Form),
    /// `decode`: the frame columns of the form, then r0…r11; gives s0…s3.
    Decode(Form),
}

/// The result of one row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output<T> {
    /// ₂Y₂ₘ as `[re, im]`.
    Sh2([[T; 2]; 5]),
    /// D²_{m′m} as `[re, im]`, indexed `[m′][m]`.
    WignerD2([[[T; 2]; 5]; 5]),
    /// F row by row: `[row][column]`.
    Frame([[T; 3]; 3]),
    /// The S2L2 vector r0…r11.
    Encode([T; 12]),
    /// The Stokes vector s0…s3.
    Decode([T; 4]),
}

/// A direction in the input that is not a finite unit vector.
#[derive(Clone, Debug, PartialEq)]
pub enum DirectionError {
    /// A component is infinite or NaN.
    NotFinite {
        /// Its index, 0…2.
        index: usize,
        /// Its name, `x`, `y` or `z`.
        name: &'static str,
        /// Its value, as printed.
        value: String,
    },
    /// Its length is farther from 1 than the tolerance of the precision.
    NotUnit {
        /// `(x, y, z)` as printed.
        direction: String,
        /// Its length (computed in f64).
        length: f64,
        /// The tolerance ([`Number::UNIT_TOLERANCE`]).
        tolerance: f64,
    },
}

impl DirectionError {
    /// The index of the input field the error points at (0-based).
    pub fn field(&self) -> usize {
        match self {
            Self::NotFinite { index, .. } => *index,
            Self::NotUnit { .. } => 0,
        }
    }
}

impl fmt::Display for DirectionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite { name, value, .. } => write!(
                f,
                "{name} = {value} is not finite (the direction x, y, z must be a finite unit vector)"
            ),
            Self::NotUnit {
                direction,
                length,
                tolerance,
            } => write!(
                f,
                "the direction (x, y, z) = {direction} is not a unit vector: its length {length:?} \
                 differs from 1 by more than {tolerance:e} (directions are not normalized for you)"
            ),
        }
    }
}

/// The frame field names of `--field` ([`FrameField::NAMES`]), for messages: "a, b, … or z".
fn field_names() -> String {
    let (last, rest) = FrameField::NAMES.split_last().expect("six names");
    format!("{} or {last}", rest.join(", "))
}

/// Parses `--field NAME` (a name of [`FrameField::NAMES`] or `perspective=X,Y,Z`, by
/// [`FrameField`]'s `FromStr`) with the value of `--up`, if given (perspective only; the
/// default up vector is 0,0,1).
pub fn parse_field(name: &str, up: Option<&str>) -> Result<FrameField, String> {
    let field: FrameField = name.parse().map_err(|e| match e {
        s2l2::frame_field::ParseFrameFieldError::Unknown => {
            format!("unknown field {name:?} (expected {})", field_names())
        }
        _ => format!("--field {name:?}: {e}"),
    })?;
    match (field, up) {
        (_, None) => Ok(field),
        (FrameField::Perspective { .. }, Some(_)) if name != "perspective" => Err(format!(
            "--up and --field {name} both give the up vector: give one of them"
        )),
        (FrameField::Perspective { .. }, Some(up)) => {
            Ok(FrameField::Perspective { up: parse_up(up)? })
        }
        (_, Some(_)) => Err(format!(
            "--up is only valid with --field perspective, not with --field {name}"
        )),
    }
}

/// Parses `--up X,Y,Z`: three finite numbers, not all zero.
fn parse_up(value: &str) -> Result<[f64; 3], String> {
    let bad = || format!("--up needs three numbers separated by commas (X,Y,Z), not {value:?}");
    let parts: Vec<&str> = value.split(',').map(str::trim).collect();
    let &[x, y, z] = parts.as_slice() else {
        return Err(bad());
    };
    let mut up = [0.0f64; 3];
    for (slot, text) in up.iter_mut().zip([x, y, z]) {
        *slot = text.parse().map_err(|_| bad())?;
    }
    if !up.iter().all(|c| c.is_finite()) {
        return Err(format!("--up must be finite, not {value:?}"));
    }
    if up == [0.0; 3] {
        return Err("--up must not be the zero vector".into());
    }
    Ok(up)
}

/// `a` followed by `b`.
const fn concat<const A: usize, const B: usize, const N: usize>(
    a: [&'static str; A],
    b: [&'static str; B],
) -> [&'static str; N] {
    assert!(A + B == N);
    let mut out = [""; N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    while i < N {
        out[i] = b[i - A];
        i += 1;
    }
    out
}

const THETA_PHI: [&str; 2] = ["theta", "phi"];
const EULER: [&str; 3] = ["phi", "theta", "psi"];
const QUATERNION: [&str; 4] = ["q0", "q1", "q2", "q3"];
const MATRIX: [&str; 9] = [
    "F11", "F12", "F13", "F21", "F22", "F23", "F31", "F32", "F33",
];
const DIRECTION: [&str; 3] = ["x", "y", "z"];
const S: [&str; 4] = ["s0", "s1", "s2", "s3"];
const R: [&str; 12] = [
    "r0", "r1", "r2", "r3", "r4", "r5", "r6", "r7", "r8", "r9", "r10", "r11",
];
const ENCODE_THETA_PHI: [&str; 6] = concat(THETA_PHI, S);
const ENCODE_EULER: [&str; 7] = concat(EULER, S);
const ENCODE_QUATERNION: [&str; 8] = concat(QUATERNION, S);
const ENCODE_MATRIX: [&str; 13] = concat(MATRIX, S);
const ENCODE_DIRECTION: [&str; 7] = concat(DIRECTION, S);
const DECODE_THETA_PHI: [&str; 14] = concat(THETA_PHI, R);
const DECODE_EULER: [&str; 15] = concat(EULER, R);
const DECODE_QUATERNION: [&str; 16] = concat(QUATERNION, R);
const DECODE_MATRIX: [&str; 21] = concat(MATRIX, R);
const DECODE_DIRECTION: [&str; 15] = concat(DIRECTION, R);

/// The most input columns of any kernel and form (`decode --form matrix`).
pub const MAX_COLUMNS: usize = DECODE_MATRIX.len();

impl Form {
    /// Parses the name given to `--form`: a frame form (`direction`, which
    /// needs `--field`, is parsed by [`Kernel::parse`]).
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
            Self::Direction(_) => "direction",
        }
    }

    /// The names of the input columns, in order.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            Self::ThetaPhi => &THETA_PHI,
            Self::Rotation(Rotation::Euler) => &EULER,
            Self::Rotation(Rotation::Quaternion) => &QUATERNION,
            Self::Rotation(Rotation::Matrix) => &MATRIX,
            Self::Direction(_) => &DIRECTION,
        }
    }

    /// The frame columns of `x` (its first `self.columns().len()` numbers)
    /// and the Stokes or S2L2 numbers after them.
    fn split<T: Number>(self, x: &[T]) -> (&[T], &[T]) {
        x.split_at(self.columns().len())
    }
}

/// What a kernel name on the command line asks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Name {
    Sh2,
    WignerD2,
    Frame,
    Encode,
    Decode,
}

impl Kernel {
    /// The kernel `name` with the form named `form` (the value of `--form`),
    /// without `--field` or `--up`.
    pub fn new(name: &str, form: Option<&str>) -> Result<Self, String> {
        Self::parse(name, form, None, None)
    }

    /// The kernel `name` with the values of `--form`, `--field` and `--up`.
    pub fn parse(
        name: &str,
        form: Option<&str>,
        field: Option<&str>,
        up: Option<&str>,
    ) -> Result<Self, String> {
        let kernel = match name {
            "sh2" => Name::Sh2,
            "wigner-d2" => Name::WignerD2,
            "frame" => Name::Frame,
            "encode" => Name::Encode,
            "decode" => Name::Decode,
            _ => {
                return Err(format!(
                    "unknown kernel {name:?} (expected sh2, wigner-d2, frame, encode or decode)"
                ))
            }
        };
        let field = match (field, up) {
            (Some(field), up) => Some(parse_field(field, up)?),
            (None, Some(_)) => {
                return Err("--up is only valid with --field perspective".into());
            }
            (None, None) => None,
        };
        let no_field = || {
            if field.is_some() {
                Err(
                    "--field is only valid with the frame kernel or with --form direction \
                     (encode and decode)"
                        .to_string(),
                )
            } else {
                Ok(())
            }
        };
        if kernel == Name::Frame {
            if let Some(form) = form {
                return Err(format!(
                    "frame takes no --form (its input is a direction x, y, z), not --form {form}"
                ));
            }
            let field =
                field.ok_or_else(|| format!("missing --field FIELD ({})", field_names()))?;
            return Ok(Self::Frame(field));
        }
        let form = form.ok_or("missing --form FORM")?;
        let form =
            match (kernel, form) {
                (Name::Encode | Name::Decode, "direction") => {
                    Form::Direction(field.ok_or_else(|| {
                        format!("--form direction needs --field FIELD ({})", field_names())
                    })?)
                }
                (Name::Sh2, "direction") => return Err(
                    "form direction is not valid for sh2 (expected theta-phi, euler, quaternion \
                     or matrix; direction is a form of encode and decode)"
                        .into(),
                ),
                (Name::WignerD2, "direction") => {
                    return Err(
                        "form direction is not valid for wigner-d2, which takes a rotation \
                     (expected euler, quaternion or matrix)"
                            .into(),
                    )
                }
                (Name::Encode | Name::Decode, _) => {
                    let form = Form::parse(form).map_err(|_| {
                        format!(
                            "unknown form {form:?} (expected theta-phi, euler, quaternion, matrix \
                         or direction)"
                        )
                    })?;
                    no_field()?;
                    form
                }
                _ => Form::parse(form)?,
            };
        match (kernel, form) {
            (Name::Encode, form) => Ok(Self::Encode(form)),
            (Name::Decode, form) => Ok(Self::Decode(form)),
            (Name::Sh2, form) => no_field().map(|()| Self::Sh2(form)),
            (_, Form::Rotation(r)) => no_field().map(|()| Self::WignerD2(r)),
            (_, form) => Err(format!(
                "form {} is not valid for wigner-d2, which takes a rotation (expected euler, quaternion or matrix)",
                form.name()
            )),
        }
    }

    /// The input form (for `frame`, [`Form::Direction`]).
    pub fn form(self) -> Form {
        match self {
            Self::Sh2(form) | Self::Encode(form) | Self::Decode(form) => form,
            Self::WignerD2(r) => Form::Rotation(r),
            Self::Frame(field) => Form::Direction(field),
        }
    }

    /// What the input is called in messages: the form for `sh2` and
    /// `wigner-d2`, else the kernel (and form).
    pub fn label(self) -> &'static str {
        match self {
            Self::Sh2(form) => form.name(),
            Self::WignerD2(r) => Form::Rotation(r).name(),
            Self::Frame(_) => "frame",
            Self::Encode(form) => match form {
                Form::ThetaPhi => "encode --form theta-phi",
                Form::Rotation(Rotation::Euler) => "encode --form euler",
                Form::Rotation(Rotation::Quaternion) => "encode --form quaternion",
                Form::Rotation(Rotation::Matrix) => "encode --form matrix",
                Form::Direction(_) => "encode --form direction",
            },
            Self::Decode(form) => match form {
                Form::ThetaPhi => "decode --form theta-phi",
                Form::Rotation(Rotation::Euler) => "decode --form euler",
                Form::Rotation(Rotation::Quaternion) => "decode --form quaternion",
                Form::Rotation(Rotation::Matrix) => "decode --form matrix",
                Form::Direction(_) => "decode --form direction",
            },
        }
    }

    /// The names of the input columns, in order (at most [`MAX_COLUMNS`]).
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            Self::Sh2(_) | Self::WignerD2(_) | Self::Frame(_) => self.form().columns(),
            Self::Encode(form) => match form {
                Form::ThetaPhi => &ENCODE_THETA_PHI,
                Form::Rotation(Rotation::Euler) => &ENCODE_EULER,
                Form::Rotation(Rotation::Quaternion) => &ENCODE_QUATERNION,
                Form::Rotation(Rotation::Matrix) => &ENCODE_MATRIX,
                Form::Direction(_) => &ENCODE_DIRECTION,
            },
            Self::Decode(form) => match form {
                Form::ThetaPhi => &DECODE_THETA_PHI,
                Form::Rotation(Rotation::Euler) => &DECODE_EULER,
                Form::Rotation(Rotation::Quaternion) => &DECODE_QUATERNION,
                Form::Rotation(Rotation::Matrix) => &DECODE_MATRIX,
                Form::Direction(_) => &DECODE_DIRECTION,
            },
        }
    }

    /// Checks the direction of a row (`frame` and form `direction`: its first
    /// three numbers): finite, and of length 1 within [`Number::UNIT_TOLERANCE`].
    /// It is not normalized.
    pub fn check<T: Number>(self, x: &[T]) -> Result<(), DirectionError> {
        if !matches!(self.form(), Form::Direction(_)) {
            return Ok(());
        }
        let w = [x[0], x[1], x[2]];
        let c = w.map(T::to_f64);
        if let Some(index) = c.iter().position(|c| !c.is_finite()) {
            return Err(DirectionError::NotFinite {
                index,
                name: DIRECTION[index],
                value: format!("{:?}", w[index]),
            });
        }
        let length = c.iter().map(|c| c * c).sum::<f64>().sqrt();
        if (length - 1.0).abs() > T::UNIT_TOLERANCE {
            return Err(DirectionError::NotUnit {
                direction: format!("({:?}, {:?}, {:?})", w[0], w[1], w[2]),
                length,
                tolerance: T::UNIT_TOLERANCE,
            });
        }
        Ok(())
    }

    /// Evaluates the kernel on one row of `self.columns().len()` numbers
    /// (checked with [`Kernel::check`]).
    pub fn evaluate<T: Number>(self, x: &[T]) -> Output<T> {
        match self {
            Self::Sh2(Form::ThetaPhi) => Output::Sh2(T::sh2_theta_phi(x[0], x[1])),
            Self::Sh2(Form::Rotation(Rotation::Euler)) => {
                Output::Sh2(T::sh2_euler(x[0], x[1], x[2]))
            }
            Self::Sh2(Form::Rotation(Rotation::Quaternion)) => {
                Output::Sh2(T::sh2_quaternion(quaternion(x)))
            }
            Self::Sh2(Form::Rotation(Rotation::Matrix)) => Output::Sh2(T::sh2_matrix(columns(x))),
            Self::Sh2(Form::Direction(field)) => {
                Output::Sh2(T::sh2_matrix(field.columns(array(x))))
            }
            Self::WignerD2(Rotation::Euler) => {
                Output::WignerD2(T::wigner_d2_euler(x[0], x[1], x[2]))
            }
            Self::WignerD2(Rotation::Quaternion) => {
                Output::WignerD2(T::wigner_d2_quaternion(quaternion(x)))
            }
            Self::WignerD2(Rotation::Matrix) => Output::WignerD2(T::wigner_d2_matrix(columns(x))),
            Self::Frame(field) => {
                let [c0, c1, c2] = field.columns(array(x));
                Output::Frame([0, 1, 2].map(|r| [c0[r], c1[r], c2[r]]))
            }
            Self::Encode(form) => {
                let (f, s) = form.split(x);
                let s = array(s);
                Output::Encode(match form {
                    Form::ThetaPhi => T::encode_theta_phi(f[0], f[1], s),
                    Form::Rotation(Rotation::Euler) => T::encode_euler(f[0], f[1], f[2], s),
                    Form::Rotation(Rotation::Quaternion) => T::encode_quaternion(quaternion(f), s),
                    Form::Rotation(Rotation::Matrix) => T::encode_matrix(columns(f), s),
                    Form::Direction(field) => {
                        s2l2::representation::encode_direction(T::vec3(array(f)), field, s)
                    }
                })
            }
            Self::Decode(form) => {
                let (f, r) = form.split(x);
                let r = array(r);
                Output::Decode(match form {
                    Form::ThetaPhi => T::decode_theta_phi(f[0], f[1], r),
                    Form::Rotation(Rotation::Euler) => T::decode_euler(f[0], f[1], f[2], r),
                    Form::Rotation(Rotation::Quaternion) => T::decode_quaternion(quaternion(f), r),
                    Form::Rotation(Rotation::Matrix) => T::decode_matrix(columns(f), r),
                    Form::Direction(field) => {
                        s2l2::representation::decode_direction(T::vec3(array(f)), field, r)
                    }
                })
            }
        }
    }
}

/// The first `N` numbers of `x`.
fn array<T: Number, const N: usize>(x: &[T]) -> [T; N] {
    std::array::from_fn(|i| x[i])
}

fn quaternion<T: Number>(x: &[T]) -> [T; 4] {
    array(x)
}

/// The columns of F from its entries row by row: `cols[c][r] = x[3r + c]`.
fn columns<T: Number>(x: &[T]) -> [[T; 3]; 3] {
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

    #[test]
    fn fields_and_up() {
        for name in FrameField::NAMES {
            assert_eq!(parse_field(name, None).unwrap().name(), name);
        }
        assert_eq!(
            parse_field("perspective", None),
            Ok(FrameField::Perspective {
                up: [0.0, 0.0, 1.0]
            })
        );
        assert_eq!(
            parse_field("perspective", Some(" 1, -2,3e0")),
            Ok(FrameField::Perspective {
                up: [1.0, -2.0, 3.0]
            })
        );
        assert_eq!(
            parse_field("perspective=0,-1,0", None),
            Ok(FrameField::Perspective {
                up: [0.0, -1.0, 0.0]
            })
        );
        let err = |name, up| parse_field(name, up).unwrap_err();
        assert!(err("perspective=0,0,0", None).starts_with("--field \"perspective=0,0,0\""));
        assert!(err("perspective=0,1,0", Some("0,1,0")).starts_with("--up and --field"));
        assert!(err("mitsuba", None).starts_with("unknown field \"mitsuba\""));
        assert_eq!(
            err("duff", Some("0,0,1")),
            "--up is only valid with --field perspective, not with --field duff"
        );
        for up in ["1,2", "1,2,3,4", "1,,2", "a,b,c", ""] {
            assert!(
                err("perspective", Some(up)).starts_with("--up needs three numbers"),
                "{up:?}"
            );
        }
        assert_eq!(
            err("perspective", Some("0,-0,0")),
            "--up must not be the zero vector"
        );
        assert!(err("perspective", Some("0,NaN,1")).starts_with("--up must be finite"));
        assert!(err("perspective", Some("inf,0,1")).starts_with("--up must be finite"));
    }

    #[test]
    fn new_kernels_and_their_options() {
        let p = |name, form, field, up| Kernel::parse(name, form, field, up);
        assert_eq!(
            p("frame", None, Some("duff"), None),
            Ok(Kernel::Frame(FrameField::Duff))
        );
        assert_eq!(
            p(
                "encode",
                Some("direction"),
                Some("perspective"),
                Some("0,1,0")
            ),
            Ok(Kernel::Encode(Form::Direction(FrameField::Perspective {
                up: [0.0, 1.0, 0.0]
            })))
        );
        assert_eq!(
            p("decode", Some("euler"), None, None),
            Ok(Kernel::Decode(Form::Rotation(Rotation::Euler)))
        );
        assert_eq!(
            p("encode", Some("theta-phi"), None, None),
            Ok(Kernel::Encode(Form::ThetaPhi))
        );
        let err = |name, form, field, up| p(name, form, field, up).unwrap_err();
        assert!(err("frame", None, None, None).starts_with("missing --field FIELD"));
        assert!(
            err("frame", Some("euler"), Some("duff"), None).starts_with("frame takes no --form")
        );
        assert!(err("encode", Some("direction"), None, None)
            .starts_with("--form direction needs --field FIELD"));
        assert!(err("encode", None, Some("duff"), None).starts_with("missing --form"));
        let field_only = "--field is only valid with the frame kernel or with --form direction";
        assert!(err("encode", Some("matrix"), Some("duff"), None).starts_with(field_only));
        assert!(err("sh2", Some("euler"), Some("duff"), None).starts_with(field_only));
        assert!(err("wigner-d2", Some("euler"), Some("geodesic"), None).starts_with(field_only));
        assert!(err("wigner-d2", Some("direction"), Some("duff"), None)
            .starts_with("form direction is not valid for wigner-d2"));
        assert!(err("wigner-d2", Some("direction"), None, None)
            .starts_with("form direction is not valid for wigner-d2"));
        assert!(err("sh2", Some("direction"), Some("duff"), None)
            .starts_with("form direction is not valid for sh2"));
        assert_eq!(
            err("decode", Some("euler"), None, Some("0,0,1")),
            "--up is only valid with --field perspective"
        );
        assert!(err("frame", None, Some("geodesic"), Some("0,0,1"))
            .starts_with("--up is only valid with --field perspective"));
        assert!(err("encode", Some("polar"), None, None).contains("matrix or direction"));
        assert!(err("sh4", None, None, None).contains("frame, encode or decode"));
    }

    #[test]
    fn columns_of_each_kernel() {
        let direction = Form::Direction(FrameField::Geodesic);
        let forms = [
            (Form::ThetaPhi, 2),
            (Form::Rotation(Rotation::Euler), 3),
            (Form::Rotation(Rotation::Quaternion), 4),
            (Form::Rotation(Rotation::Matrix), 9),
            (direction, 3),
        ];
        for (form, n) in forms {
            let e = Kernel::Encode(form).columns();
            assert_eq!(e.len(), n + 4);
            assert_eq!(&e[..n], form.columns());
            assert_eq!(&e[n..], ["s0", "s1", "s2", "s3"]);
            let d = Kernel::Decode(form).columns();
            assert_eq!(d.len(), n + 12);
            assert_eq!(&d[..n], form.columns());
            assert_eq!((d[n], d[n + 11]), ("r0", "r11"));
            assert!(d.len() <= MAX_COLUMNS);
            assert!(Kernel::Encode(form).label().ends_with(form.name()));
        }
        assert_eq!(Kernel::Frame(FrameField::Duff).columns(), ["x", "y", "z"]);
        assert_eq!(Kernel::Frame(FrameField::Duff).label(), "frame");
        assert_eq!(Kernel::Encode(direction).label(), "encode --form direction");
    }

    #[test]
    fn directions_are_checked_not_normalized() {
        let frame = Kernel::Frame(FrameField::Geodesic);
        let encode = Kernel::Encode(Form::Direction(FrameField::Duff));
        assert_eq!(frame.check(&[0.6f64, 0.0, 0.8]), Ok(()));
        assert_eq!(frame.check(&[0.0f64, -0.0, -1.0 - 9e-7]), Ok(()));
        assert_eq!(
            encode.check(&[0.0f64, 1.0, 0.0, 5.0, 9.0, 9.0, 9.0]),
            Ok(())
        );
        let Err(DirectionError::NotUnit { length, .. }) = frame.check(&[1.0f64, 0.0, 0.5]) else {
            panic!("not unit")
        };
        assert!((length - 1.25f64.sqrt()).abs() < 1e-15);
        assert!(frame.check(&[0.0f64, 0.0, 1.0 + 2e-6]).is_err());
        assert!(frame.check(&[0.0f64; 3]).is_err());
        // f32: 1e-5.
        assert_eq!(frame.check(&[0.0f32, 0.0, 1.0 + 5e-6]), Ok(()));
        assert!(frame.check(&[0.0f32, 0.0, 1.0 + 2e-5]).is_err());
        let e = encode.check(&[0.0f64, f64::NAN, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(
            e,
            Err(DirectionError::NotFinite {
                index: 1,
                name: "y",
                value: "NaN".into()
            })
        );
        assert_eq!(e.unwrap_err().field(), 1);
        assert!(frame.check(&[f64::INFINITY, 0.0, 0.0]).is_err());
        // Other kernels take any numbers.
        let q = Kernel::Encode(Form::Rotation(Rotation::Quaternion));
        assert_eq!(
            q.check(&[2.0f64, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            Ok(())
        );
    }

    #[test]
    fn frame_is_written_row_by_row() {
        let w = [0.48f64, -0.6, 0.64];
        let cols = FrameField::ThetaPhi.columns(w);
        let Output::Frame(rows) = Kernel::Frame(FrameField::ThetaPhi).evaluate(&w) else {
            panic!("frame gives frame")
        };
        for (r, row) in rows.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                assert_eq!(*x, cols[c][r]);
            }
        }
        assert_eq!([rows[0][2], rows[1][2], rows[2][2]], w);
    }

    #[test]
    fn encode_then_decode_in_every_form() {
        let s = [1.0f64, 0.3, -0.4, 0.2];
        let direction = [0.48f64, -0.6, -0.64];
        let cols = FrameField::Duff.columns(direction);
        let matrix: Vec<f64> = (0..9).map(|i| cols[i % 3][i / 3]).collect();
        let frames: [(Form, Vec<f64>); 5] = [
            (Form::ThetaPhi, vec![0.7, -2.0]),
            (Form::Rotation(Rotation::Euler), vec![0.3, 1.1, -0.7]),
            (
                Form::Rotation(Rotation::Quaternion),
                vec![0.5, -0.5, 0.5, 0.5],
            ),
            (Form::Rotation(Rotation::Matrix), matrix),
            (Form::Direction(FrameField::Duff), direction.to_vec()),
        ];
        let mut by_matrix_and_direction = Vec::new();
        for (form, f) in frames {
            let Output::Encode(r) = Kernel::Encode(form).evaluate(&[&f[..], &s].concat()) else {
                panic!("encode gives encode")
            };
            assert_eq!(r[0], s[0]);
            assert_eq!(r[11], s[3]);
            let Output::Decode(back) = Kernel::Decode(form).evaluate(&[&f[..], &r].concat()) else {
                panic!("decode gives decode")
            };
            for (a, b) in back.iter().zip(&s) {
                assert!((a - b).abs() < 1e-15, "{form:?}: {back:?}");
            }
            if matches!(form, Form::Rotation(Rotation::Matrix) | Form::Direction(_)) {
                by_matrix_and_direction.push(r);
            }
        }
        for (a, b) in by_matrix_and_direction[0]
            .iter()
            .zip(&by_matrix_and_direction[1])
        {
            assert!((a - b).abs() < 1e-15);
        }
    }
}

//! What `s2l2 eval` evaluates, named in the library's vocabulary: an entry of the kernel
//! table ([`s2l2::table::Entry`]: `KERNEL --form FORM` is the raw kernel `KERNEL_FORM`), or a
//! kernel of a frame field at a direction (`frame --field F`, `encode|decode --form direction
//! --field F`: [`FrameField::columns`] and [`s2l2::representation`]'s direction functions).
//!
//! Names are the table's snake_case (`wigner_d2`, `theta_phi`, `geodesic_lower`); the
//! kebab-case spellings (`wigner-d2`, `theta-phi`) are accepted as aliases.

use std::fmt;

use s2l2::table::Entry;
use s2l2::FrameField;

use crate::precision::Number;

/// A kernel with its input form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// `KERNEL --form FORM`: the table's entry `KERNEL_FORM`, evaluated by [`Entry::eval`]
    /// (bit for bit the raw kernel); matrices are read and frames written row by row.
    Table(Entry),
    /// `frame --field FIELD`: the frame F of the field at a direction.
    Frame(FrameField),
    /// `encode --form direction --field FIELD`: the frame of the field at ω, then s0…s3.
    EncodeDirection(FrameField),
    /// `decode --form direction --field FIELD`: the frame of the field at ω, then r0…r11.
    DecodeDirection(FrameField),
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
    list(&FrameField::NAMES)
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

/// A kernel name or form name in the table's spelling: `-` read as `_`.
fn norm(name: &str) -> String {
    name.replace('-', "_")
}

/// The kernels of the table, in its order (`sh2`, `wigner_d2`, `encode`, `decode`, `frame`).
pub fn kernel_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for e in Entry::ALL {
        if !names.contains(&e.kernel()) {
            names.push(e.kernel());
        }
    }
    names
}

/// The forms `--form` offers for `kernel`: the table's, then `direction` for
/// `encode` and `decode`.
pub fn form_names(kernel: &str) -> Vec<&'static str> {
    let mut forms: Vec<&'static str> = Entry::ALL
        .iter()
        .filter(|e| e.kernel() == kernel)
        .map(|e| e.form())
        .collect();
    if has_direction_form(kernel) {
        forms.push("direction");
    }
    forms
}

/// Whether `kernel` has the form `direction` (with `--field`).
fn has_direction_form(kernel: &str) -> bool {
    matches!(kernel, "encode" | "decode")
}

/// "a, b, … or z".
pub fn list(names: &[&str]) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => (*last).to_string(),
        None => String::new(),
    }
}

/// Whether the entry's frame input is a direction x, y, z (no angles, three scalars).
fn takes_direction(e: Entry) -> bool {
    e.frame_len() == 3 && !e.has_angles()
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
const UP: [&str; 3] = ["up_x", "up_y", "up_z"];

/// The names of the frame columns of an entry, by its form.
fn frame_columns(e: Entry) -> &'static [&'static str] {
    match e.form() {
        "theta_phi" => &THETA_PHI,
        "euler" => &EULER,
        "quaternion" => &QUATERNION,
        "matrix" => &MATRIX,
        _ if takes_direction(e) => &DIRECTION,
        form => unreachable!("no column names for the form {form} (add them here)"),
    }
}

/// The names of the second input's columns (by its length: Stokes, S2L2 or an up vector).
fn second_columns(e: Entry) -> &'static [&'static str] {
    match e.second_len() {
        0 => &[],
        4 => &S,
        12 => &R,
        3 => &UP,
        n => unreachable!("no column names for a second input of {n} scalars"),
    }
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
        let kernel = norm(name);
        let kernels = kernel_names();
        let Some(&kernel) = kernels.iter().find(|k| **k == kernel) else {
            return Err(format!(
                "unknown kernel {name:?} (expected {})",
                list(&kernels)
            ));
        };
        let field = match (field, up) {
            (Some(field), up) => Some(parse_field(field, up)?),
            (None, Some(_)) => {
                return Err("--up is only valid with --field perspective".into());
            }
            (None, None) => None,
        };
        let forms = form_names(kernel);
        let form = match (form.map(norm), field) {
            (None, Some(field)) if kernel == "frame" => return Ok(Self::Frame(field)),
            (None, None) if kernel == "frame" => {
                return Err(format!(
                    "missing --field FIELD ({}), or --form FORM for a raw kernel ({})",
                    field_names(),
                    list(&forms)
                ))
            }
            (None, _) => return Err("missing --form FORM".into()),
            (Some(form), _) => form,
        };
        if form == "direction" {
            if !has_direction_form(kernel) {
                return Err(format!(
                    "form direction is not valid for {kernel} (expected {}; direction is a form \
                     of encode and decode)",
                    list(&forms)
                ));
            }
            let field = field.ok_or_else(|| {
                format!("--form direction needs --field FIELD ({})", field_names())
            })?;
            return Ok(match kernel {
                "encode" => Self::EncodeDirection(field),
                _ => Self::DecodeDirection(field),
            });
        }
        if field.is_some() {
            return Err(
                "--field is only valid with the frame kernel (without --form) or with \
                 --form direction (encode and decode)"
                    .into(),
            );
        }
        if let Some(&e) = Entry::ALL
            .iter()
            .find(|e| e.kernel() == kernel && e.form() == form)
        {
            return Ok(Self::Table(e));
        }
        if Entry::ALL.iter().any(|e| e.form() == form) {
            Err(format!(
                "form {form} is not valid for {kernel} (expected {})",
                list(&forms)
            ))
        } else {
            Err(format!("unknown form {form:?} (expected {})", list(&forms)))
        }
    }

    /// What the input is called in messages: the form for `sh2` and
    /// `wigner_d2`, else the kernel (and form).
    pub fn label(self) -> String {
        match self {
            Self::Table(e) if matches!(e.kernel(), "sh2" | "wigner_d2") => e.form().into(),
            Self::Table(e) => format!("{} --form {}", e.kernel(), e.form()),
            Self::Frame(_) => "frame".into(),
            Self::EncodeDirection(_) => "encode --form direction".into(),
            Self::DecodeDirection(_) => "decode --form direction".into(),
        }
    }

    /// The names of the input columns, in order.
    pub fn columns(self) -> Vec<&'static str> {
        match self {
            Self::Table(e) => [frame_columns(e), second_columns(e)].concat(),
            Self::Frame(_) => DIRECTION.to_vec(),
            Self::EncodeDirection(_) => [&DIRECTION[..], &S].concat(),
            Self::DecodeDirection(_) => [&DIRECTION[..], &R].concat(),
        }
    }

    /// The number of output numbers of a row.
    pub fn output_len(self) -> usize {
        match self {
            Self::Table(e) => e.output_len(),
            Self::Frame(_) => 9,
            Self::EncodeDirection(_) => 12,
            Self::DecodeDirection(_) => 4,
        }
    }

    /// Whether the first three numbers of a row are a direction.
    fn takes_direction(self) -> bool {
        match self {
            Self::Table(e) => takes_direction(e),
            _ => true,
        }
    }

    /// Checks the direction of a row (`frame`, form `direction` and the raw
    /// direction forms: its first three numbers): finite, and of length 1 within
    /// [`Number::UNIT_TOLERANCE`]. It is not normalized.
    pub fn check<T: Number>(self, x: &[T]) -> Result<(), DirectionError> {
        if !self.takes_direction() {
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

    /// Evaluates the kernel on one row of `self.columns().len()` numbers (checked
    /// with [`Kernel::check`]) into `out` ([`Kernel::output_len`] numbers): ₂Y₂ₘ as
    /// Re, Im for m = −2…2; D² row m′ by row, each entry Re, Im; a frame row by row;
    /// the S2L2 vector r0…r11; the Stokes vector s0…s3.
    pub fn evaluate<T: Number>(self, x: &[T], out: &mut [T]) {
        let field_frame = |field: FrameField| field.columns(array(x));
        match self {
            Self::Table(e) => {
                let (frame, second) = x.split_at(e.frame_len());
                let cols;
                let frame = if e.form() == "matrix" {
                    cols = transpose(array(frame));
                    &cols[..]
                } else {
                    frame
                };
                e.eval(frame, second, out)
                    .expect("the columns are the entry's arities");
                if e.kernel() == "frame" {
                    let rows = transpose(array(out));
                    out.copy_from_slice(&rows);
                }
            }
            Self::Frame(field) => {
                let [c0, c1, c2] = field_frame(field);
                for (r, row) in out.chunks_exact_mut(3).enumerate() {
                    row.copy_from_slice(&[c0[r], c1[r], c2[r]]);
                }
            }
            Self::EncodeDirection(field) => out.copy_from_slice(
                &s2l2::representation::encode_direction(T::vec3(array(x)), field, array(&x[3..])),
            ),
            Self::DecodeDirection(field) => out.copy_from_slice(
                &s2l2::representation::decode_direction(T::vec3(array(x)), field, array(&x[3..])),
            ),
        }
    }
}

/// The first `N` numbers of `x`.
fn array<T: Number, const N: usize>(x: &[T]) -> [T; N] {
    std::array::from_fn(|i| x[i])
}

/// A 3×3 matrix's entries in the other order: row by row ↔ column by column.
fn transpose<T: Number>(x: [T; 9]) -> [T; 9] {
    std::array::from_fn(|i| x[3 * (i % 3) + i / 3])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(name: &str) -> Kernel {
        Kernel::Table(name.parse().unwrap())
    }

    #[test]
    fn every_table_entry_is_offered_with_named_columns() {
        for &e in Entry::ALL {
            let k = Kernel::new(e.kernel(), Some(e.form())).unwrap();
            assert_eq!(k, Kernel::Table(e));
            assert_eq!(k.columns().len(), e.frame_len() + e.second_len(), "{e}");
            assert_eq!(k.output_len(), e.output_len());
            assert!(form_names(e.kernel()).contains(&e.form()));
        }
        assert_eq!(
            kernel_names(),
            ["sh2", "wigner_d2", "encode", "decode", "frame"]
        );
    }

    #[test]
    fn kernels_and_forms_in_either_spelling() {
        for (kernel, form, name) in [
            ("sh2", "theta_phi", "sh2_theta_phi"),
            ("sh2", "theta-phi", "sh2_theta_phi"),
            ("wigner-d2", "quaternion", "wigner_d2_quaternion"),
            ("wigner_d2", "matrix", "wigner_d2_matrix"),
            ("encode", "duff-lower", "encode_duff_lower"),
            ("frame", "perspective", "frame_perspective"),
        ] {
            assert_eq!(Kernel::new(kernel, Some(form)), Ok(entry(name)));
        }
        let err = |name, form| Kernel::new(name, form).unwrap_err();
        assert_eq!(
            err("wigner-d2", Some("theta-phi")),
            "form theta_phi is not valid for wigner_d2 (expected euler, quaternion or matrix)"
        );
        assert_eq!(
            err("sh3", None),
            "unknown kernel \"sh3\" (expected sh2, wigner_d2, encode, decode or frame)"
        );
        assert_eq!(err("sh2", None), "missing --form FORM");
        assert!(err("sh2", Some("quat")).starts_with("unknown form \"quat\" (expected theta_phi"));
    }

    #[test]
    fn matrix_rows_become_columns_and_frames_rows() {
        let x: Vec<f64> = (1..=9).map(f64::from).collect();
        assert_eq!(
            transpose(array(&x)),
            [1.0, 4.0, 7.0, 2.0, 5.0, 8.0, 3.0, 6.0, 9.0]
        );
        // The raw frame kernel, printed row by row as `frame --field`.
        let w = [0.48f64, -0.6, 0.64];
        let (mut raw, mut field) = ([0.0; 9], [0.0; 9]);
        entry("frame_upper").evaluate(&w, &mut raw);
        Kernel::Frame(FrameField::Geodesic).evaluate(&w, &mut field);
        // The same frame (the upper hemisphere of the geodesic field), in the same layout.
        for (a, b) in raw.iter().zip(&field) {
            approx::assert_abs_diff_eq!(a, b, epsilon = 1e-15);
        }
    }

    #[test]
    fn identity_forms_agree() {
        let run = |name: &str, x: &[f64]| {
            let mut out = [0.0; 10];
            entry(name).evaluate(x, &mut out);
            out
        };
        let by_q = run("sh2_quaternion", &[1.0, 0.0, 0.0, 0.0]);
        let by_m = run("sh2_matrix", &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let by_e = run("sh2_euler", &[0.0; 3]);
        let by_tp = run("sh2_theta_phi", &[0.0; 2]);
        for out in [by_m, by_e, by_tp] {
            for (a, b) in by_q.iter().zip(&out) {
                approx::assert_abs_diff_eq!(a, b, epsilon = 1e-15);
            }
        }
    }

    #[test]
    fn fields_and_up() {
        for name in FrameField::NAMES {
            assert_eq!(parse_field(name, None).unwrap().name(), name);
        }
        assert_eq!(parse_field("theta-phi", None), Ok(FrameField::ThetaPhi));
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
        assert_eq!(
            err("mitsuba", None),
            "unknown field \"mitsuba\" (expected theta_phi, phi_theta, geodesic, duff, \
             perspective or cubemap)"
        );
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
    fn field_kernels_and_their_options() {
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
            Ok(Kernel::EncodeDirection(FrameField::Perspective {
                up: [0.0, 1.0, 0.0]
            }))
        );
        assert_eq!(
            p("decode", Some("direction"), Some("theta_phi"), None),
            Ok(Kernel::DecodeDirection(FrameField::ThetaPhi))
        );
        let err = |name, form, field, up| p(name, form, field, up).unwrap_err();
        assert!(err("frame", None, None, None).starts_with("missing --field FIELD"));
        let field_only = "--field is only valid with the frame kernel (without --form) or with \
                          --form direction";
        assert!(err("frame", Some("upper"), Some("duff"), None).starts_with(field_only));
        assert!(err("encode", Some("direction"), None, None)
            .starts_with("--form direction needs --field FIELD"));
        assert!(err("encode", None, Some("duff"), None).starts_with("missing --form"));
        assert!(err("encode", Some("matrix"), Some("duff"), None).starts_with(field_only));
        assert!(err("sh2", Some("euler"), Some("duff"), None).starts_with(field_only));
        assert!(err("wigner-d2", Some("euler"), Some("geodesic"), None).starts_with(field_only));
        for kernel in ["wigner_d2", "sh2", "frame"] {
            for field in [Some("duff"), None] {
                assert!(err(kernel, Some("direction"), field, None)
                    .starts_with(&format!("form direction is not valid for {kernel}")));
            }
        }
        assert_eq!(
            err("decode", Some("euler"), None, Some("0,0,1")),
            "--up is only valid with --field perspective"
        );
        assert!(err("frame", None, Some("geodesic"), Some("0,0,1"))
            .starts_with("--up is only valid with --field perspective"));
        assert!(err("encode", Some("polar"), None, None).ends_with("duff_lower or direction)"));
    }

    #[test]
    fn columns_and_labels() {
        let direction = Kernel::EncodeDirection(FrameField::Geodesic);
        assert_eq!(direction.columns(), ["x", "y", "z", "s0", "s1", "s2", "s3"]);
        assert_eq!(direction.label(), "encode --form direction");
        let d = Kernel::DecodeDirection(FrameField::Duff).columns();
        assert_eq!((d.len(), d[3], d[14]), (15, "r0", "r11"));
        assert_eq!(entry("decode_matrix").columns().len(), 21);
        assert_eq!(entry("decode_matrix").label(), "decode --form matrix");
        assert_eq!(entry("sh2_euler").label(), "euler");
        assert_eq!(
            entry("frame_perspective").columns(),
            ["x", "y", "z", "up_x", "up_y", "up_z"]
        );
        assert_eq!(Kernel::Frame(FrameField::Duff).columns(), ["x", "y", "z"]);
        assert_eq!(Kernel::Frame(FrameField::Duff).label(), "frame");
    }

    #[test]
    fn directions_are_checked_not_normalized() {
        let frame = Kernel::Frame(FrameField::Geodesic);
        let encode = Kernel::EncodeDirection(FrameField::Duff);
        assert_eq!(frame.check(&[0.6f64, 0.0, 0.8]), Ok(()));
        assert_eq!(frame.check(&[0.0f64, -0.0, -1.0 - 9e-7]), Ok(()));
        assert_eq!(
            encode.check(&[0.0f64, 1.0, 0.0, 5.0, 9.0, 9.0, 9.0]),
            Ok(())
        );
        let Err(DirectionError::NotUnit { length, .. }) = frame.check(&[1.0f64, 0.0, 0.5]) else {
            panic!("not unit")
        };
        approx::assert_abs_diff_eq!(length, 1.25f64.sqrt(), epsilon = 1e-15);
        assert!(frame.check(&[0.0f64, 0.0, 1.0 + 2e-6]).is_err());
        assert!(frame.check(&[0.0f64; 3]).is_err());
        // The raw direction forms are checked too.
        assert!(entry("encode_upper")
            .check(&[0.0f64, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0])
            .is_err());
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
        // Other kernels take any numbers (Euler angles are three numbers, not a direction).
        let q = entry("encode_quaternion");
        assert_eq!(
            q.check(&[2.0f64, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            Ok(())
        );
        assert_eq!(entry("sh2_euler").check(&[5.0f64, 0.0, 0.0]), Ok(()));
    }

    #[test]
    fn frame_is_written_row_by_row() {
        let w = [0.48f64, -0.6, 0.64];
        let cols = FrameField::ThetaPhi.columns(w);
        let mut rows = [0.0; 9];
        Kernel::Frame(FrameField::ThetaPhi).evaluate(&w, &mut rows);
        for (r, row) in rows.chunks(3).enumerate() {
            for (c, x) in row.iter().enumerate() {
                assert_eq!(*x, cols[c][r]);
            }
        }
        assert_eq!([rows[2], rows[5], rows[8]], w);
    }

    #[test]
    fn encode_then_decode_in_every_form() {
        let s = [1.0f64, 0.3, -0.4, 0.2];
        let direction = [0.48f64, -0.6, -0.64];
        let cols = FrameField::Duff.columns(direction);
        let matrix: Vec<f64> = (0..9).map(|i| cols[i % 3][i / 3]).collect();
        let frames: [(&str, Vec<f64>); 4] = [
            ("theta_phi", vec![0.7, -2.0]),
            ("euler", vec![0.3, 1.1, -0.7]),
            ("quaternion", vec![0.5, -0.5, 0.5, 0.5]),
            ("matrix", matrix),
        ];
        let field = FrameField::Duff;
        let by_direction = (
            Kernel::EncodeDirection(field),
            Kernel::DecodeDirection(field),
            direction.to_vec(),
        );
        let kernels = frames
            .into_iter()
            .map(|(form, f)| {
                let k = |kernel| Kernel::new(kernel, Some(form)).unwrap();
                (k("encode"), k("decode"), f)
            })
            .chain([by_direction]);
        let mut by_matrix_and_direction = Vec::new();
        for (encode, decode, f) in kernels {
            let mut r = [0.0; 12];
            encode.evaluate(&[&f[..], &s].concat(), &mut r);
            assert_eq!((r[0], r[11]), (s[0], s[3]));
            let mut back = [0.0; 4];
            decode.evaluate(&[&f[..], &r].concat(), &mut back);
            for (a, b) in back.iter().zip(&s) {
                approx::assert_abs_diff_eq!(a, b, epsilon = 1e-15);
            }
            if f.len() == 9 || encode == Kernel::EncodeDirection(field) {
                by_matrix_and_direction.push(r);
            }
        }
        for (a, b) in by_matrix_and_direction[0]
            .iter()
            .zip(&by_matrix_and_direction[1])
        {
            approx::assert_abs_diff_eq!(a, b, epsilon = 1e-15);
        }
    }
}

//! The benchmarked batch calls: every kernel × form of [`s2l2::batch::Batch`] in
//! both layouts, behind one flat calling convention.
//!
//! Struct of arrays: `a` (frame) and `b` (Stokes or S2L2) are slices of
//! component slices, `o` the output component slices. Array of structs: `a`, `b`,
//! `o` are flat buffers of `n · NA`, `n · NB`, `n · NO` numbers, seen as slices
//! of arrays (the AoS types of the batch API).

use s2l2::batch::Batch;
use s2l2::FrameField;

/// A struct-of-arrays call.
pub type Soa<T> = fn(&Batch<T>, &[&[T]], &[&[T]], &mut [&mut [T]]);
/// An array-of-structs call on flat buffers.
pub type Aos<T> = fn(&Batch<T>, &[T], &[T], &mut [T]);

/// Which inputs a form takes (and how the benchmark draws them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// (θ, φ).
    ThetaPhi,
    /// (φ, θ, ψ).
    Euler,
    /// A unit quaternion, scalar first.
    Quaternion,
    /// A rotation matrix, column by column.
    Matrix,
    /// A unit direction with z ≥ +0.
    Upper,
    /// A unit direction with z ≤ −0.
    Lower,
    /// A unit direction anywhere.
    Direction,
}

/// What the second input is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Second {
    /// None (sh2, wigner-d2, frame fields).
    None,
    /// A Stokes vector (encode).
    Stokes,
    /// An S2L2 vector (decode).
    S2l2,
}

/// The reference of a case's error measurement (see `oracle.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference {
    /// The oracle file of this kernel and form (sh2/wigner-d2) or Eq. 8 applied
    /// to the oracle ₂Y₂ₘ of this form (encode/decode).
    Oracle,
    /// The θφ oracle rows, turned into the frame of a field about ω.
    Field(FrameField),
}

/// One benchmarked kernel and form, in both precisions and layouts.
pub struct Case {
    /// `sh2`, `wigner-d2`, `encode`, `decode`, `frame-field`.
    pub kernel: &'static str,
    /// The form (`theta-phi`, `euler`, `quaternion`, `matrix`, `upper`, …).
    pub form: &'static str,
    /// Frame input and how to draw it.
    pub input: Input,
    /// Second input.
    pub second: Second,
    /// Components of the frame input, of the second input and of the output.
    pub na: usize,
    /// See `na`.
    pub nb: usize,
    /// See `na`.
    pub no: usize,
    /// Error reference.
    pub reference: Reference,
    /// The calls.
    pub soa32: Soa<f32>,
    /// See `soa32`.
    pub aos32: Aos<f32>,
    /// See `soa32`.
    pub soa64: Soa<f64>,
    /// See `soa32`.
    pub aos64: Aos<f64>,
}

fn arr<'a, T, const N: usize>(s: &[&'a [T]]) -> [&'a [T]; N] {
    s.try_into().expect("component count")
}

fn arr_mut<'a, T, const N: usize>(s: &'a mut [&mut [T]]) -> [&'a mut [T]; N] {
    let s: &mut [&mut [T]; N] = s.try_into().expect("component count");
    s.each_mut().map(|x| &mut **x)
}

fn chunks<T, const N: usize>(s: &[T]) -> &[[T; N]] {
    s.as_chunks::<N>().0
}

fn chunks_mut<T, const N: usize>(s: &mut [T]) -> &mut [[T; N]] {
    s.as_chunks_mut::<N>().0
}

fn sh2_out<T>(s: &mut [T]) -> &mut [[[T; 2]; 5]] {
    chunks_mut::<[T; 2], 5>(chunks_mut::<T, 2>(s))
}

fn d2_out<T>(s: &mut [T]) -> &mut [[[[T; 2]; 5]; 5]] {
    chunks_mut::<[[T; 2]; 5], 5>(sh2_out(s))
}

fn frame_out<T>(s: &mut [T]) -> &mut [[[T; 3]; 3]] {
    chunks_mut::<[T; 3], 3>(chunks_mut::<T, 3>(s))
}

/// One-input kernels with nested outputs (`$out` reshapes the flat output).
macro_rules! one {
    ($kernel:literal, $form:literal, $input:ident, $na:literal, $no:literal, $soa:ident, $aos:ident, $out:ident) => {
        Case {
            kernel: $kernel,
            form: $form,
            input: Input::$input,
            second: Second::None,
            na: $na,
            nb: 0,
            no: $no,
            reference: Reference::Oracle,
            soa32: |bt, a, _, o| bt.$soa(arr(a), arr_mut(o)).expect("lengths"),
            aos32: |bt, a, _, o| bt.$aos(chunks::<_, $na>(a), $out(o)).expect("lengths"),
            soa64: |bt, a, _, o| bt.$soa(arr(a), arr_mut(o)).expect("lengths"),
            aos64: |bt, a, _, o| bt.$aos(chunks::<_, $na>(a), $out(o)).expect("lengths"),
        }
    };
}

/// Two-input kernels (encode, decode).
macro_rules! two {
    ($kernel:literal, $form:literal, $input:ident, $second:ident, $reference:expr, $na:literal, $nb:literal, $no:literal, $soa:ident, $aos:ident) => {
        Case {
            kernel: $kernel,
            form: $form,
            input: Input::$input,
            second: Second::$second,
            na: $na,
            nb: $nb,
            no: $no,
            reference: $reference,
            soa32: |bt, a, b, o| bt.$soa(arr(a), arr(b), arr_mut(o)).expect("lengths"),
            aos32: |bt, a, b, o| {
                bt.$aos(chunks::<_, $na>(a), chunks(b), chunks_mut(o))
                    .expect("lengths")
            },
            soa64: |bt, a, b, o| bt.$soa(arr(a), arr(b), arr_mut(o)).expect("lengths"),
            aos64: |bt, a, b, o| {
                bt.$aos(chunks::<_, $na>(a), chunks(b), chunks_mut(o))
                    .expect("lengths")
            },
        }
    };
}

/// Direction-plus-field encode/decode through a frame field.
macro_rules! direction {
    ($kernel:literal, $form:literal, $field:expr, $second:ident, $nb:literal, $no:literal, $soa:ident, $aos:ident) => {
        Case {
            kernel: $kernel,
            form: $form,
            input: Input::Direction,
            second: Second::$second,
            na: 3,
            nb: $nb,
            no: $no,
            reference: Reference::Field($field),
            soa32: |bt, a, b, o| {
                bt.$soa($field, arr(a), arr(b), arr_mut(o))
                    .expect("lengths")
            },
            aos32: |bt, a, b, o| {
                bt.$aos($field, chunks::<_, 3>(a), chunks(b), chunks_mut(o))
                    .expect("lengths")
            },
            soa64: |bt, a, b, o| {
                bt.$soa($field, arr(a), arr(b), arr_mut(o))
                    .expect("lengths")
            },
            aos64: |bt, a, b, o| {
                bt.$aos($field, chunks::<_, 3>(a), chunks(b), chunks_mut(o))
                    .expect("lengths")
            },
        }
    };
}

/// A frame field's frames.
macro_rules! field {
    ($form:literal, $field:expr) => {
        Case {
            kernel: "frame-field",
            form: $form,
            input: Input::Direction,
            second: Second::None,
            na: 3,
            nb: 0,
            no: 9,
            reference: Reference::Field($field),
            soa32: |bt, a, _, o| {
                bt.frame_field_soa($field, arr(a), arr_mut(o))
                    .expect("lengths")
            },
            aos32: |bt, a, _, o| {
                bt.frame_field($field, chunks::<_, 3>(a), frame_out(o))
                    .expect("lengths")
            },
            soa64: |bt, a, _, o| {
                bt.frame_field_soa($field, arr(a), arr_mut(o))
                    .expect("lengths")
            },
            aos64: |bt, a, _, o| {
                bt.frame_field($field, chunks::<_, 3>(a), frame_out(o))
                    .expect("lengths")
            },
        }
    };
}

const GEO: Reference = Reference::Field(FrameField::Geodesic);
const DUFF: Reference = Reference::Field(FrameField::Duff);
const ORACLE: Reference = Reference::Oracle;

/// Every case, in report order.
pub fn all() -> Vec<Case> {
    vec![
        two!(
            "encode",
            "quaternion",
            Quaternion,
            Stokes,
            ORACLE,
            4,
            4,
            12,
            encode_quaternion_soa,
            encode_quaternion
        ),
        two!(
            "encode",
            "theta-phi",
            ThetaPhi,
            Stokes,
            ORACLE,
            2,
            4,
            12,
            encode_theta_phi_soa,
            encode_theta_phi
        ),
        two!(
            "encode",
            "euler",
            Euler,
            Stokes,
            ORACLE,
            3,
            4,
            12,
            encode_euler_soa,
            encode_euler
        ),
        two!(
            "encode",
            "matrix",
            Matrix,
            Stokes,
            ORACLE,
            9,
            4,
            12,
            encode_matrix_soa,
            encode_matrix
        ),
        two!(
            "encode",
            "upper",
            Upper,
            Stokes,
            GEO,
            3,
            4,
            12,
            encode_upper_soa,
            encode_upper
        ),
        two!(
            "encode",
            "geodesic-lower",
            Lower,
            Stokes,
            GEO,
            3,
            4,
            12,
            encode_geodesic_lower_soa,
            encode_geodesic_lower
        ),
        two!(
            "encode",
            "duff-lower",
            Lower,
            Stokes,
            DUFF,
            3,
            4,
            12,
            encode_duff_lower_soa,
            encode_duff_lower
        ),
        direction!(
            "encode",
            "direction-geodesic",
            FrameField::Geodesic,
            Stokes,
            4,
            12,
            encode_direction_soa,
            encode_direction
        ),
        direction!(
            "encode",
            "direction-duff",
            FrameField::Duff,
            Stokes,
            4,
            12,
            encode_direction_soa,
            encode_direction
        ),
        two!(
            "decode",
            "quaternion",
            Quaternion,
            S2l2,
            ORACLE,
            4,
            12,
            4,
            decode_quaternion_soa,
            decode_quaternion
        ),
        two!(
            "decode",
            "theta-phi",
            ThetaPhi,
            S2l2,
            ORACLE,
            2,
            12,
            4,
            decode_theta_phi_soa,
            decode_theta_phi
        ),
        two!(
            "decode",
            "euler",
            Euler,
            S2l2,
            ORACLE,
            3,
            12,
            4,
            decode_euler_soa,
            decode_euler
        ),
        two!(
            "decode",
            "matrix",
            Matrix,
            S2l2,
            ORACLE,
            9,
            12,
            4,
            decode_matrix_soa,
            decode_matrix
        ),
        two!(
            "decode",
            "upper",
            Upper,
            S2l2,
            GEO,
            3,
            12,
            4,
            decode_upper_soa,
            decode_upper
        ),
        two!(
            "decode",
            "geodesic-lower",
            Lower,
            S2l2,
            GEO,
            3,
            12,
            4,
            decode_geodesic_lower_soa,
            decode_geodesic_lower
        ),
        two!(
            "decode",
            "duff-lower",
            Lower,
            S2l2,
            DUFF,
            3,
            12,
            4,
            decode_duff_lower_soa,
            decode_duff_lower
        ),
        direction!(
            "decode",
            "direction-geodesic",
            FrameField::Geodesic,
            S2l2,
            12,
            4,
            decode_direction_soa,
            decode_direction
        ),
        direction!(
            "decode",
            "direction-duff",
            FrameField::Duff,
            S2l2,
            12,
            4,
            decode_direction_soa,
            decode_direction
        ),
        one!(
            "sh2",
            "quaternion",
            Quaternion,
            4,
            10,
            sh2_quaternion_soa,
            sh2_quaternion,
            sh2_out
        ),
        one!(
            "sh2",
            "theta-phi",
            ThetaPhi,
            2,
            10,
            sh2_theta_phi_soa,
            sh2_theta_phi,
            sh2_out
        ),
        one!(
            "sh2",
            "euler",
            Euler,
            3,
            10,
            sh2_euler_soa,
            sh2_euler,
            sh2_out
        ),
        one!(
            "sh2",
            "matrix",
            Matrix,
            9,
            10,
            sh2_matrix_soa,
            sh2_matrix,
            sh2_out
        ),
        one!(
            "wigner-d2",
            "quaternion",
            Quaternion,
            4,
            50,
            wigner_d2_quaternion_soa,
            wigner_d2_quaternion,
            d2_out
        ),
        one!(
            "wigner-d2",
            "euler",
            Euler,
            3,
            50,
            wigner_d2_euler_soa,
            wigner_d2_euler,
            d2_out
        ),
        one!(
            "wigner-d2",
            "matrix",
            Matrix,
            9,
            50,
            wigner_d2_matrix_soa,
            wigner_d2_matrix,
            d2_out
        ),
        field!("theta-phi", FrameField::ThetaPhi),
        field!("geodesic", FrameField::Geodesic),
        field!("duff", FrameField::Duff),
    ]
}

//! The benchmarked batch calls: every entry of the kernel table
//! ([`s2l2::table::Entry::ALL`]) and the typed API's frame fields and
//! direction-plus-field forms, in both layouts, behind one flat calling convention.
//!
//! Struct of arrays: `a` (frame) and `b` (Stokes or S2L2) are slices of
//! component slices, `o` the output component slices. Array of structs: `a`, `b`,
//! `o` are flat buffers of `n · NA`, `n · NB`, `n · NO` numbers, seen as slices
//! of arrays (the AoS types of the batch API).

use s2l2::batch::{Batch, OpMix};
use s2l2::table::Entry;
use s2l2::FrameField;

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
    /// None (sh2, wigner_d2, frames).
    None,
    /// A Stokes vector (encode).
    Stokes,
    /// An S2L2 vector (decode).
    S2l2,
    /// An up vector (the perspective frame kernel).
    Up,
}

/// The reference of a case's error measurement (see `oracle.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference {
    /// The oracle file of this kernel and form (sh2/wigner_d2) or Eq. 8 applied
    /// to the oracle ₂Y₂ₘ of this form (encode/decode).
    Oracle,
    /// The θφ oracle rows, turned into the frame of a field about ω.
    Field(FrameField),
    /// No reference yet (the φθ and perspective frame kernels): the error column
    /// is empty (`null` in JSON).
    None,
}

/// What a case calls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Call {
    /// An entry of the kernel table ([`Batch::soa`], [`Batch::aos`]).
    Table(Entry),
    /// `Batch::frame_field(_soa)`.
    Field(FrameField),
    /// `Batch::frame_field_x(_soa)`: x̂ alone.
    FieldX(FrameField),
    /// `Batch::encode_direction(_soa)` (`encode`) or `decode_direction(_soa)`.
    Direction {
        /// Encode (else decode).
        encode: bool,
        /// The frame field.
        field: FrameField,
    },
}

/// One benchmarked kernel and form, in both precisions and layouts.
pub struct Case {
    /// The kernel (the table's names: `sh2`, `wigner_d2`, `encode`, `decode`,
    /// `frame`; `frame_field` for the typed frame fields).
    pub kernel: &'static str,
    /// The form (the table's: `theta_phi`, `quaternion`, `geodesic_lower`, …;
    /// `direction_geodesic`, `direction_duff`; a field's name for `frame_field`).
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
    /// What it calls.
    pub call: Call,
}

/// The live operation counts of the generator's program of a table entry.
fn program_mix(kernel: &str, form: &str) -> Result<OpMix, String> {
    let v = s2l2_codegen::verified()?;
    let kp = s2l2_codegen::Kernel::parse(kernel)
        .zip(s2l2_codegen::Form::parse(form))
        .and_then(|(k, f)| v.kernel(k, f))
        .ok_or_else(|| format!("the generator has no program {kernel} {form}"))?;
    let c = kp.program.op_counts();
    Ok(OpMix {
        add: c.add,
        mul: c.mul,
        neg: c.neg,
        div: c.div,
        sqrt: c.sqrt,
        sincos: c.sincos,
    })
}

impl Case {
    /// The operations one item costs at least, where the generator knows them: a
    /// table entry's program; for the geodesic and Duff direction forms, the larger of
    /// the two hemisphere programs, class by class (the batch loop evaluates both for
    /// every item and selects by the sign of z, but LLVM may share operations between
    /// them, so their sum would not be a floor). `None` for the typed frame fields and
    /// the other direction forms (hand-written formulas, not generated).
    pub fn mix(&self) -> Result<Option<OpMix>, String> {
        let both = |lower: &str| -> Result<OpMix, String> {
            let k = self.kernel;
            let (a, b) = (program_mix(k, "upper")?, program_mix(k, lower)?);
            Ok(OpMix {
                add: a.add.max(b.add),
                mul: a.mul.max(b.mul),
                neg: a.neg.max(b.neg),
                div: a.div.max(b.div),
                sqrt: a.sqrt.max(b.sqrt),
                sincos: a.sincos.max(b.sincos),
            })
        };
        match self.call {
            Call::Table(e) => program_mix(e.kernel(), e.form()).map(Some),
            Call::Direction { field, .. } => match field {
                FrameField::Geodesic => both("geodesic_lower").map(Some),
                FrameField::Duff => both("duff_lower").map(Some),
                _ => Ok(None),
            },
            Call::Field(_) | Call::FieldX(_) => Ok(None),
        }
    }
}

/// `s` as `[&[T]; N]` (the counts were checked by the case's construction).
fn arr<'a, T, const N: usize>(s: &[&'a [T]]) -> [&'a [T]; N] {
    s.try_into().expect("component count")
}

fn arr_mut<'a, T, const N: usize>(s: &'a mut [&mut [T]]) -> [&'a mut [T]; N] {
    let s: &mut [&mut [T]; N] = s.try_into().expect("component count");
    s.each_mut().map(|x| &mut **x)
}

fn frame_out<T>(s: &mut [T]) -> &mut [[[T; 3]; 3]] {
    s.as_chunks_mut::<3>().0.as_chunks_mut::<3>().0
}

/// The calls of one precision (the batch methods are inherent to `Batch<f32>` and
/// `Batch<f64>`).
macro_rules! calls {
    ($t:ident, $soa:ident, $aos:ident) => {
        impl Case {
            /// The struct-of-arrays call: `a`, `b`, `o` are component slices.
            pub fn $soa(&self, bt: &Batch<$t>, a: &[&[$t]], b: &[&[$t]], o: &mut [&mut [$t]]) {
                match self.call {
                    Call::Table(e) => bt.soa(e, a, b, o),
                    Call::Field(f) => bt.frame_field_soa(f, arr(a), arr_mut(o)),
                    Call::FieldX(f) => bt.frame_field_x_soa(f, arr(a), arr_mut(o)),
                    Call::Direction {
                        encode: true,
                        field,
                    } => bt.encode_direction_soa(field, arr(a), arr(b), arr_mut(o)),
                    Call::Direction {
                        encode: false,
                        field,
                    } => bt.decode_direction_soa(field, arr(a), arr(b), arr_mut(o)),
                }
                .expect("lengths")
            }

            /// The array-of-structs call on flat buffers of `n · na`, `n · nb`, `n · no` numbers.
            pub fn $aos(&self, bt: &Batch<$t>, a: &[$t], b: &[$t], o: &mut [$t]) {
                let w = || a.as_chunks::<3>().0;
                match self.call {
                    Call::Table(e) => bt.aos(e, a, b, o),
                    Call::Field(f) => bt.frame_field(f, w(), frame_out(o)),
                    Call::FieldX(f) => bt.frame_field_x(f, w(), o.as_chunks_mut().0),
                    Call::Direction {
                        encode: true,
                        field,
                    } => bt.encode_direction(field, w(), b.as_chunks().0, o.as_chunks_mut().0),
                    Call::Direction {
                        encode: false,
                        field,
                    } => bt.decode_direction(field, w(), b.as_chunks().0, o.as_chunks_mut().0),
                }
                .expect("lengths")
            }
        }
    };
}
calls!(f32, soa32, aos32);
calls!(f64, soa64, aos64);

/// The case of a table entry: inputs drawn for its form, the oracle for the
/// frame forms and the analytic field frames for the direction forms.
fn table(e: Entry) -> Case {
    let (input, reference) = match (e.kernel(), e.form()) {
        (_, "theta_phi") => (Input::ThetaPhi, Reference::Oracle),
        (_, "euler") => (Input::Euler, Reference::Oracle),
        (_, "quaternion") => (Input::Quaternion, Reference::Oracle),
        (_, "matrix") => (Input::Matrix, Reference::Oracle),
        (_, "upper") => (Input::Upper, GEO),
        (_, "geodesic_lower") => (Input::Lower, GEO),
        (_, "duff_lower") => (Input::Lower, DUFF),
        ("frame", "theta_phi_field") => (Input::Direction, Reference::Field(FrameField::ThetaPhi)),
        // A form without a reference here (a new one included): inputs by its arity.
        _ => match e.frame_len() {
            4 => (Input::Quaternion, Reference::None),
            9 => (Input::Matrix, Reference::None),
            _ => (Input::Direction, Reference::None),
        },
    };
    let second = match (e.kernel(), e.second_len()) {
        (_, 0) => Second::None,
        ("encode", _) => Second::Stokes,
        ("decode", _) => Second::S2l2,
        _ => Second::Up,
    };
    Case {
        kernel: e.kernel(),
        form: e.form(),
        input,
        second,
        na: e.frame_len(),
        nb: e.second_len(),
        no: e.output_len(),
        reference,
        call: Call::Table(e),
    }
}

fn direction(encode: bool, field: FrameField, form: &'static str) -> Case {
    let (kernel, second, nb, no) = if encode {
        ("encode", Second::Stokes, 4, 12)
    } else {
        ("decode", Second::S2l2, 12, 4)
    };
    Case {
        kernel,
        form,
        input: Input::Direction,
        second,
        na: 3,
        nb,
        no,
        reference: Reference::Field(field),
        call: Call::Direction { encode, field },
    }
}

/// A typed frame field: the whole frame (`x_only` false) or x̂ alone.
fn field(form: &'static str, field: FrameField, x_only: bool) -> Case {
    Case {
        kernel: if x_only {
            "frame_field_x"
        } else {
            "frame_field"
        },
        form,
        input: Input::Direction,
        second: Second::None,
        na: 3,
        nb: 0,
        no: if x_only { 3 } else { 9 },
        reference: Reference::Field(field),
        call: if x_only {
            Call::FieldX(field)
        } else {
            Call::Field(field)
        },
    }
}

const GEO: Reference = Reference::Field(FrameField::Geodesic);
const DUFF: Reference = Reference::Field(FrameField::Duff);

/// Every case, in report order: the table's entries (the generator's order), then
/// the typed API's direction-plus-field forms, frame fields and their x̂ alone.
pub fn all() -> Vec<Case> {
    let mut v: Vec<Case> = Entry::ALL.iter().copied().map(table).collect();
    for encode in [true, false] {
        v.push(direction(
            encode,
            FrameField::Geodesic,
            "direction_geodesic",
        ));
        v.push(direction(encode, FrameField::Duff, "direction_duff"));
    }
    for x_only in [false, true] {
        v.push(field("theta_phi", FrameField::ThetaPhi, x_only));
        v.push(field("geodesic", FrameField::Geodesic, x_only));
        v.push(field("duff", FrameField::Duff, x_only));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_entry_is_a_case() {
        let cases = all();
        for &e in Entry::ALL {
            let c = cases
                .iter()
                .find(|c| c.call == Call::Table(e))
                .unwrap_or_else(|| panic!("{e} has no bench case"));
            assert_eq!((c.kernel, c.form), (e.kernel(), e.form()));
            assert_eq!(
                (c.na, c.nb, c.no),
                (e.frame_len(), e.second_len(), e.output_len())
            );
        }
    }

    #[test]
    fn the_generated_cases_have_their_programs_counts() {
        for c in all() {
            let m = c.mix().expect("programs");
            let generated = !matches!(c.call, Call::Field(_) | Call::FieldX(_));
            assert_eq!(m.is_some(), generated, "{} {}", c.kernel, c.form);
            if let Some(m) = m {
                assert!(m.add + m.mul > 0, "{} {}: {m:?}", c.kernel, c.form);
            }
        }
        // The angle forms call sin_cos; the quaternion forms + − × and one division.
        let find = |k: &str, f: &str| all().into_iter().find(|c| (c.kernel, c.form) == (k, f));
        let tp = find("sh2", "theta_phi").unwrap().mix().unwrap().unwrap();
        assert!(tp.sincos > 0);
        let q = find("encode", "quaternion")
            .unwrap()
            .mix()
            .unwrap()
            .unwrap();
        assert_eq!((q.div, q.sqrt, q.sincos), (1, 0, 0));
        // Both hemispheres: the direction form costs at least the larger program.
        let up = find("encode", "upper").unwrap().mix().unwrap().unwrap();
        let lo = find("encode", "duff_lower")
            .unwrap()
            .mix()
            .unwrap()
            .unwrap();
        let d = find("encode", "direction_duff")
            .unwrap()
            .mix()
            .unwrap()
            .unwrap();
        assert_eq!(d.add, up.add.max(lo.add));
        assert_eq!(d.mul, up.mul.max(lo.mul));
    }
}

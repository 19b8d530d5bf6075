//! The kernel table of the batch loops: each kernel of the crate, both precisions
//! (`k32`, `k64`), as a [`Kern`] on flattened inputs.

use super::fields;
use super::loops::Kern;

/// The batch [`Kern`] of every entry of the kernel table (`s2l2_macros::for_each_kernel!`):
/// a unit struct named after the entry (`Sh2ThetaPhi`, `FramePerspective`, …) that
/// calls the emitted kernel on flattened inputs. The batch module's kernels are emitted
/// in the `output = sink` form: [`Kern::eval_into`] hands each output on as the kernel
/// computes it, and [`Kern::eval`] collects them into the output array.
macro_rules! table_kernels {
    ([$t:ident] $({
        kernel = $k:ident, form = $f:ident, name = $name:ident, soa = $soa:ident, camel = $c:ident,
        trig = $trig:ident, frame_name = $fname:ident, frame = $frame:tt,
        second = $second:tt, output_name = $oname:ident, output = $o:tt,
        lens = [$na:literal $nb:literal $no:literal], summary = $doc:literal,
    })*) => {
        $(table_kernel!($trig, $t, $c, $name, $frame, $second, $na, $nb, $no);)*
    };
}

/// One entry's `Kern`. Forms without angles evaluate the batch kernel (`emitted`).
/// Angle forms evaluate it with the `sin_cos` polynomial alone in the main pass;
/// items with an angle outside the polynomial's range or not finite are rare and
/// computed with `crate::raw` (whose `sin_cos` falls back to std/libm there).
macro_rules! table_kernel {
    (none, $t:ident, $c:ident, $name:ident, $frame:tt, $second:tt, $na:literal, $nb:literal, $no:literal) => {
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct $c;
        impl super::Kern<$t, $na, $nb, $no> for $c {
            #[inline(always)]
            fn eval(&self, a: [$t; $na], b: [$t; $nb]) -> [$t; $no] {
                collect!($t, $no, |out| self.eval_into(a, b, out))
            }
            #[inline(always)]
            fn eval_into(&self, a: [$t; $na], b: [$t; $nb], out: &mut impl FnMut(usize, $t)) {
                call!(emitted, $t, $name, a, b, $frame, $second, out)
            }
        }
    };
    (angles, $t:ident, $c:ident, $name:ident, $frame:tt, $second:tt, $na:literal, $nb:literal, $no:literal) => {
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct $c;
        impl super::Kern<$t, $na, $nb, $no> for $c {
            const RARE: bool = true;
            #[inline(always)]
            fn eval(&self, a: [$t; $na], b: [$t; $nb]) -> [$t; $no] {
                collect!($t, $no, |out| self.eval_into(a, b, out))
            }
            #[inline(always)]
            fn eval_into(&self, a: [$t; $na], b: [$t; $nb], out: &mut impl FnMut(usize, $t)) {
                call!(emitted, $t, $name, a, b, $frame, $second, out)
            }
            #[inline(always)]
            fn rare(&self, a: [$t; $na]) -> bool {
                let mut out = false;
                for x in a {
                    out |= !crate::math::Poly::in_range(x);
                }
                out
            }
            fn eval_rare(&self, a: [$t; $na], b: [$t; $nb]) -> [$t; $no] {
                use crate::raw::$t as scalar;
                let out: [$t; $no] = crate::batch::AsArray::as_array(call!(scalar, $t, $name, a, b, $frame, $second));
                out
            }
        }
    };
}

/// `$m::$name` on the flat inputs `$a` (the frame parameters) and `$b` (the second
/// parameter, if any), with the extra last arguments `$out` (the sink of an
/// `output = sink` kernel). The parameters are contiguous runs of `$a`: several
/// scalars (angles) or one array ([`super::FromArray`]).
macro_rules! call {
    ($m:ident, $t:ident, $name:ident, $a:ident, $b:ident,
     [$(($p:ident: [scalar]))+], [$(($q:ident: $qs:tt))?] $(, $out:ident)?) => {{
        let _ = &$b; // unused by one-input kernels
        let [$($p),+] = $a;
        $(let $q = $b;)?
        $m::$name($($p),+ $(, $q)? $(, $out)?)
    }};
    ($m:ident, $t:ident, $name:ident, $a:ident, $b:ident,
     [($p:ident: $ps:tt)], [$(($q:ident: $qs:tt))?] $(, $out:ident)?) => {{
        let _ = &$b; // unused by one-input kernels
        let $p: crate::table::shape!($t; $ps) = crate::batch::FromArray::from_array($a);
        $(let $q = $b;)?
        $m::$name($p $(, $q)? $(, $out)?)
    }};
}

/// The flat output array `[$t; $no]` of `$call`, a call that hands its outputs to
/// the sink `$out` (an `output = sink` kernel, or [`Kern::eval_into`]).
macro_rules! collect {
    ($t:ident, $no:literal, |$out:ident| $call:expr) => {{
        let mut y: [$t; $no] = [0.0; $no];
        {
            let $out = &mut |k: usize, v: $t| y[k] = v;
            $call;
        }
        y
    }};
}

/// The kernels of one precision, flattened: every entry of the kernel table (the
/// emitted kernels, `inline = always`), the frame fields and the
/// direction-plus-field encode/decode.
macro_rules! precision_kernels {
    ($t:ident, $v:ty) => {
        #[allow(clippy::excessive_precision, clippy::unreadable_literal)]
        mod emitted {
            crate::raw::all_kernels!($t, math = crate::math::poly, inline = always, output = sink);
        }
        use super::fields::{sel, Frames};
        use crate::frame_field::FrameField;
        use emitted as e;

        s2l2_macros::for_each_kernel!(table_kernels, $t);

        /// The frame of a field (the branch-free formulas of [`super::fields`]).
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct Field<F>(pub(in crate::batch) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 0, 9> for Field<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 9] {
                crate::batch::AsArray::as_array(self.0.cols(w))
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 9] {
                crate::batch::AsArray::as_array(self.0.field().columns(w))
            }
        }

        /// The first column x̂ of a field's frame alone: the Stokes basis vector (the
        /// compiler drops what only ŷ needs).
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct FieldX<F>(pub(in crate::batch) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 0, 3> for FieldX<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 3] {
                crate::batch::AsArray::as_array(self.0.cols(w)[0])
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 3] {
                self.0.field().columns(w)[0]
            }
        }

        /// Encode in a field's frames through the matrix form (as
        /// `representation::encode_direction` for the fields other than geodesic and Duff).
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct EncodeFrame<F>(pub(in crate::batch) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 4, 12> for EncodeFrame<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], s: [$t; 4]) -> [$t; 12] {
                collect!($t, 12, |out| self.eval_into(w, s, out))
            }
            #[inline(always)]
            fn eval_into(&self, w: [$t; 3], s: [$t; 4], out: &mut impl FnMut(usize, $t)) {
                e::encode_matrix(self.0.cols(w), s, out)
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], s: [$t; 4]) -> [$t; 12] {
                crate::representation::encode_direction(<$v>::from_array(w), self.0.field(), s)
            }
        }

        /// Decode through the matrix form.
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct DecodeFrame<F>(pub(in crate::batch) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 12, 4> for DecodeFrame<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], r: [$t; 12]) -> [$t; 4] {
                collect!($t, 4, |out| self.eval_into(w, r, out))
            }
            #[inline(always)]
            fn eval_into(&self, w: [$t; 3], r: [$t; 12], out: &mut impl FnMut(usize, $t)) {
                e::decode_matrix(self.0.cols(w), r, out)
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], r: [$t; 12]) -> [$t; 4] {
                crate::representation::decode_direction(<$v>::from_array(w), self.0.field(), r)
            }
        }

        /// Whether the geodesic direction forms leave the emitted lower-hemisphere
        /// kernel for the frame path (as `representation::field_kernel`: within
        /// ~1e-9 rad of the south pole, and NaN x or y, on the lower hemisphere).
        #[inline(always)]
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must count as rare
        fn geodesic_rare(w: [$t; 3]) -> bool {
            w[2].is_sign_negative() && !(w[0] * w[0] + w[1] * w[1] > 1e-18)
        }

        /// Both hemispheres' emitted kernels, selected per item by the sign bit of z
        /// (`upper` for z ≥ +0, `lower` for z ≤ −0).
        macro_rules! hemispheres {
            ($name:ident, $nb:literal, $no:literal, $upper:ident, $lower:ident, $field:ident, $scalar:ident, $rare:expr) => {
                #[derive(Clone, Copy)]
                pub(in crate::batch) struct $name;
                impl super::Kern<$t, 3, $nb, $no> for $name {
                    const RARE: bool = $rare;
                    #[inline(always)]
                    fn eval(&self, w: [$t; 3], x: [$t; $nb]) -> [$t; $no] {
                        let lower = w[2].is_sign_negative();
                        let u = collect!($t, $no, |out| e::$upper(w, x, out));
                        let l = collect!($t, $no, |out| e::$lower(w, x, out));
                        core::array::from_fn(|i| sel(lower, l[i], u[i]))
                    }
                    #[inline(always)]
                    fn rare(&self, w: [$t; 3]) -> bool {
                        $rare && geodesic_rare(w)
                    }
                    fn eval_rare(&self, w: [$t; 3], x: [$t; $nb]) -> [$t; $no] {
                        crate::representation::$scalar(<$v>::from_array(w), FrameField::$field, x)
                    }
                }
            };
        }
        hemispheres!(EncodeGeodesic, 4, 12, encode_upper, encode_geodesic_lower, Geodesic, encode_direction, true);
        hemispheres!(EncodeDuff, 4, 12, encode_upper, encode_duff_lower, Duff, encode_direction, false);
        hemispheres!(DecodeGeodesic, 12, 4, decode_upper, decode_geodesic_lower, Geodesic, decode_direction, true);
        hemispheres!(DecodeDuff, 12, 4, decode_upper, decode_duff_lower, Duff, decode_direction, false);
    };
}

pub(super) mod k32 {
    precision_kernels!(f32, glam::Vec3);
}

pub(super) mod k64 {
    precision_kernels!(f64, glam::DVec3);
}

//! The kernel table of the batch loops: each kernel of the crate, both precisions
//! (`k32`, `k64`), as a [`Kern`] on flattened inputs.

use super::fields;
use super::loops::Kern;

/// A `Kern` from an expression in `a`, `b`.
macro_rules! kern {
    ($name:ident, $t:ident, $na:literal, $nb:literal, $no:literal, |$a:pat_param, $b:pat_param| $e:expr) => {
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct $name;
        impl super::Kern<$t, $na, $nb, $no> for $name {
            #[inline(always)]
            fn eval(&self, $a: [$t; $na], $b: [$t; $nb]) -> [$t; $no] {
                $e
            }
        }
    };
    // An angle form: `$e` in terms of a kernel module `$m`, the batch one
    // (`emitted`: the sin_cos polynomial only) in the main pass; items with an
    // angle outside the polynomial's range or not finite are rare and computed
    // with `crate::raw` (whose sin_cos falls back to std/libm there).
    ($name:ident, $t:ident, $na:literal, $nb:literal, $no:literal, angles, |$m:ident, $a:pat_param, $b:pat_param| $e:expr) => {
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct $name;
        impl super::Kern<$t, $na, $nb, $no> for $name {
            const RARE: bool = true;
            #[inline(always)]
            fn eval(&self, $a: [$t; $na], $b: [$t; $nb]) -> [$t; $no] {
                use self::emitted as $m;
                $e
            }
            #[inline(always)]
            fn rare(&self, a: [$t; $na]) -> bool {
                let mut out = false;
                for x in a {
                    out |= !crate::math::Poly::in_range(x);
                }
                out
            }
            fn eval_rare(&self, $a: [$t; $na], $b: [$t; $nb]) -> [$t; $no] {
                use crate::raw::$t as $m;
                $e
            }
        }
    };
}

/// Flattens nested kernel outputs.
macro_rules! flat {
    ($t:ident, $n:literal, $x:expr) => {{
        let x = $x;
        // SAFETY: arrays have no padding; both sides are `$n` contiguous `$t`.
        unsafe { core::mem::transmute::<_, [$t; $n]>(x) }
    }};
}

/// The kernels of one precision, flattened: the emitted kernels (`inline = always`),
/// the frame fields and the direction-plus-field encode/decode.
macro_rules! precision_kernels {
    ($t:ident, $v:ty) => {
        #[allow(clippy::excessive_precision, clippy::unreadable_literal)]
        mod emitted {
            crate::raw::all_kernels!($t, math = crate::math::poly, inline = always);
        }
        use super::fields::{sel, Frames};
        use crate::frame_field::FrameField;
        use emitted as e;

        #[inline(always)]
        fn cols(a: [$t; 9]) -> [[$t; 3]; 3] {
            let [a, b, c, d, f, g, h, i, j] = a;
            [[a, b, c], [d, f, g], [h, i, j]]
        }

        kern!(Sh2ThetaPhi, $t, 2, 0, 10, angles, |m, [t, p], _| flat!($t, 10, m::sh2_theta_phi(t, p)));
        kern!(Sh2Euler, $t, 3, 0, 10, angles, |m, [p, t, s], _| flat!($t, 10, m::sh2_euler(p, t, s)));
        kern!(Sh2Quaternion, $t, 4, 0, 10, |q, _| flat!(
            $t,
            10,
            e::sh2_quaternion(q)
        ));
        kern!(Sh2Matrix, $t, 9, 0, 10, |m, _| flat!(
            $t,
            10,
            e::sh2_matrix(cols(m))
        ));
        kern!(WignerD2Euler, $t, 3, 0, 50, angles, |m, [p, t, s], _| flat!($t, 50, m::wigner_d2_euler(p, t, s)));
        kern!(WignerD2Quaternion, $t, 4, 0, 50, |q, _| flat!(
            $t,
            50,
            e::wigner_d2_quaternion(q)
        ));
        kern!(WignerD2Matrix, $t, 9, 0, 50, |m, _| flat!(
            $t,
            50,
            e::wigner_d2_matrix(cols(m))
        ));
        kern!(EncodeThetaPhi, $t, 2, 4, 12, angles, |m, [t, p], s| m::encode_theta_phi(t, p, s));
        kern!(EncodeEuler, $t, 3, 4, 12, angles, |m, [p, t, y], s| m::encode_euler(p, t, y, s));
        kern!(EncodeQuaternion, $t, 4, 4, 12, |q, s| e::encode_quaternion(
            q, s
        ));
        kern!(EncodeMatrix, $t, 9, 4, 12, |m, s| e::encode_matrix(
            cols(m),
            s
        ));
        kern!(EncodeUpper, $t, 3, 4, 12, |w, s| e::encode_upper(w, s));
        kern!(EncodeGeodesicLower, $t, 3, 4, 12, |w, s| {
            e::encode_geodesic_lower(w, s)
        });
        kern!(EncodeDuffLower, $t, 3, 4, 12, |w, s| e::encode_duff_lower(
            w, s
        ));
        kern!(DecodeThetaPhi, $t, 2, 12, 4, angles, |m, [t, p], r| m::decode_theta_phi(t, p, r));
        kern!(DecodeEuler, $t, 3, 12, 4, angles, |m, [p, t, y], r| m::decode_euler(p, t, y, r));
        kern!(DecodeQuaternion, $t, 4, 12, 4, |q, r| e::decode_quaternion(
            q, r
        ));
        kern!(DecodeMatrix, $t, 9, 12, 4, |m, r| e::decode_matrix(
            cols(m),
            r
        ));
        kern!(DecodeUpper, $t, 3, 12, 4, |w, r| e::decode_upper(w, r));
        kern!(DecodeGeodesicLower, $t, 3, 12, 4, |w, r| {
            e::decode_geodesic_lower(w, r)
        });
        kern!(DecodeDuffLower, $t, 3, 12, 4, |w, r| e::decode_duff_lower(
            w, r
        ));

        /// The frame of a field (the branch-free formulas of [`super::fields`]).
        #[derive(Clone, Copy)]
        pub(in crate::batch) struct Field<F>(pub(in crate::batch) F);
        impl<F: Frames<$t>> super::Kern<$t, 3, 0, 9> for Field<F> {
            const RARE: bool = F::RARE;
            #[inline(always)]
            fn eval(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 9] {
                flat!($t, 9, self.0.cols(w))
            }
            #[inline(always)]
            fn rare(&self, w: [$t; 3]) -> bool {
                self.0.rare(w)
            }
            fn eval_rare(&self, w: [$t; 3], _: [$t; 0]) -> [$t; 9] {
                flat!($t, 9, self.0.field().columns(w))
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
                e::encode_matrix(self.0.cols(w), s)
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
                e::decode_matrix(self.0.cols(w), r)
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
                        let u = e::$upper(w, x);
                        let l = e::$lower(w, x);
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

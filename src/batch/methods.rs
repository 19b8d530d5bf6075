//! The public methods of [`Batch`], two per kernel (struct of arrays, array of
//! structs): length checks, then the kernel's loop (`Batch::exec`).

use core::marker::PhantomData;

use super::fields;
use super::kernels::{k32, k64};
use super::layout::{arity, check, first, items, lens};
use super::loops::{Aos1, Aos2, Soa};
use super::{AsArray, Batch, BatchError};
use crate::frame_field::FrameField;
use crate::table::Entry;

/// A single-input kernel's two methods (struct of arrays, array of structs).
macro_rules! one_input {
    ($t:ident, $soa:ident, $aos:ident, $k:expr, $na:literal, $no:literal, $a:ident, $o:ident: $ot:ty, $doc:literal) => {
        #[doc = concat!($doc, " Struct of arrays: `", stringify!($a), "` is ", stringify!($na),
            " slices, `", stringify!($o), "` ", stringify!($no), " slices (see the module docs).")]
        #[doc = ""]
        #[doc = ex_soa!($t, $soa, $aos, $a, $na, [], $o, $no)]
        pub fn $soa(&self, $a: [&[$t]; $na], $o: [&mut [$t]; $no]) -> Result<(), BatchError> {
            let n = first(&lens(&$a));
            check(n, stringify!($a), &lens(&$a))?;
            check(n, stringify!($o), &$o.each_ref().map(|s| s.len()))?;
            self.exec(Soa { k: $k, a: $a, b: [], o: $o });
            Ok(())
        }

        #[doc = concat!($doc, " Array of structs.")]
        #[doc = ""]
        #[doc = ex_aos!($t, $aos, $a, [])]
        pub fn $aos<A: AsArray<$t, $na>>(&self, $a: &[A], $o: &mut [$ot]) -> Result<(), BatchError> {
            check($a.len(), stringify!($o), &[$o.len()])?;
            self.exec(Aos1 { k: $k, a: $a, o: $o, _t: PhantomData });
            Ok(())
        }
    };
}

/// A two-input kernel's two methods.
macro_rules! two_inputs {
    ($t:ident, $soa:ident, $aos:ident, $k:expr, $na:literal, $nb:literal, $no:literal,
     $a:ident, $b:ident, $o:ident: $ot:ty, $doc:literal) => {
        #[doc = concat!($doc, " Struct of arrays: `", stringify!($a), "` is ", stringify!($na),
            " slices, `", stringify!($b), "` ", stringify!($nb), ", `", stringify!($o), "` ",
            stringify!($no), " (see the module docs).")]
        #[doc = ""]
        #[doc = ex_soa!($t, $soa, $aos, $a, $na, [$b $nb], $o, $no)]
        pub fn $soa(
            &self,
            $a: [&[$t]; $na],
            $b: [&[$t]; $nb],
            $o: [&mut [$t]; $no],
        ) -> Result<(), BatchError> {
            let n = first(&lens(&$a));
            check(n, stringify!($a), &lens(&$a))?;
            check(n, stringify!($b), &lens(&$b))?;
            check(n, stringify!($o), &$o.each_ref().map(|s| s.len()))?;
            self.exec(Soa { k: $k, a: $a, b: $b, o: $o });
            Ok(())
        }

        #[doc = concat!($doc, " Array of structs.")]
        #[doc = ""]
        #[doc = ex_aos!($t, $aos, $a, [$b])]
        pub fn $aos<A: AsArray<$t, $na>>(
            &self,
            $a: &[A],
            $b: &[[$t; $nb]],
            $o: &mut [$ot],
        ) -> Result<(), BatchError> {
            check($a.len(), stringify!($b), &[$b.len()])?;
            check($a.len(), stringify!($o), &[$o.len()])?;
            self.exec(Aos2 { k: $k, a: $a, b: $b, o: $o, _t: PhantomData });
            Ok(())
        }
    };
}

/// Runs `$body` with `$g` bound to the batch formula of `$field` (the match on
/// the field is made once per call, outside the loop).
macro_rules! by_field {
    ($field:expr, $t:ident, |$g:ident| $body:expr) => {
        match $field {
            FrameField::ThetaPhi => {
                let $g = fields::ThetaPhi;
                $body
            }
            FrameField::PhiTheta => {
                let $g = fields::PhiTheta;
                $body
            }
            FrameField::Geodesic => {
                let $g = fields::Geodesic;
                $body
            }
            FrameField::Duff => {
                let $g = fields::Duff;
                $body
            }
            FrameField::Perspective { up } => {
                let $g = fields::Perspective::<$t>::new(up);
                $body
            }
            FrameField::CubeMap => {
                let $g = fields::CubeMap;
                $body
            }
        }
    };
}

/// Runs `$body` with `$kv` bound to the direction-plus-field kernel of `$field`:
/// the two emitted hemisphere kernels for the geodesic and Duff fields (as
/// `representation::encode_direction`), the field's frame and the matrix form otherwise.
macro_rules! by_direction {
    ($field:expr, $t:ident, $k:ident, $geo:ident, $duff:ident, $frame:ident, |$kv:ident| $body:expr) => {
        match $field {
            FrameField::Geodesic => {
                let $kv = $k::$geo;
                $body
            }
            FrameField::Duff => {
                let $kv = $k::$duff;
                $body
            }
            other => by_field!(other, $t, |g| {
                let $kv = $k::$frame(g);
                $body
            }),
        }
    };
}

/// The two methods of every entry of the kernel table (`s2l2_macros::for_each_kernel!`),
/// named after the raw kernel (`NAME` array of structs, `NAME_soa` struct of arrays),
/// with the entry's summary as their docs; then [`Batch::soa`] and [`Batch::aos`],
/// which call them by [`Entry`].
macro_rules! table_methods {
    ([$t:ident, $k:ident] $({
        kernel = $kn:ident, form = $f:ident, name = $name:ident, soa = $soa:ident, camel = $c:ident,
        trig = $trig:ident, frame_name = $fname:ident, frame = $frame:tt,
        second = [$(($q:ident: $qs:tt))?], output_name = $oname:ident, output = $o:tt,
        lens = [$na:literal $nb:literal $no:literal], summary = $doc:literal,
    })*) => {
        impl Batch<$t> {
            $(table_method!($t, $soa, $name, $k::$c, $na, $nb, $no, $fname, [$($q)?],
                $oname: crate::table::shape!($t; $o), $doc);)*


            #[doc = concat!("The batch kernel of `entry` on struct-of-arrays slices: `a` has \
                [`Entry::frame_len`] component slices, `b` [`Entry::second_len`] and `o` \
                [`Entry::output_len`], as in the method of the entry's name (`NAME_soa`).")]
            ///
            /// # Errors
            ///
            /// [`BatchError::Arity`] for a wrong number of slices, [`BatchError::Length`]
            /// as the named method; nothing is written then.
            pub fn soa(&self, entry: Entry, a: &[&[$t]], b: &[&[$t]], o: &mut [&mut [$t]]) -> Result<(), BatchError> {
                arity("a", entry.frame_len(), a.len())?;
                arity("b", entry.second_len(), b.len())?;
                arity("o", entry.output_len(), o.len())?;
                match entry {
                    $(Entry::$c => {
                        let a: [&[$t]; $na] = core::array::from_fn(|i| a[i]);
                        let _b: [&[$t]; $nb] = core::array::from_fn(|i| b[i]);
                        let mut it = o.iter_mut();
                        let o: [&mut [$t]; $no] = core::array::from_fn(|_| match it.next() {
                            Some(s) => &mut **s,
                            None => unreachable!("checked by arity"),
                        });
                        table_call!(soa self, $soa, a, _b, o, $nb, [$($q)?])
                    })*
                }
            }

            #[doc = concat!("The batch kernel of `entry` on array-of-structs buffers: `a` holds \
                `n` items of [`Entry::frame_len`] scalars, `b` of [`Entry::second_len`], `o` of \
                [`Entry::output_len`], each item in the raw kernel's array order (as the \
                method of the entry's name).")]
            ///
            /// # Errors
            ///
            /// [`BatchError::Arity`] when a buffer's length is not a multiple of its
            /// item size, [`BatchError::Length`] when the item counts differ; nothing
            /// is written then.
            pub fn aos(&self, entry: Entry, a: &[$t], b: &[$t], o: &mut [$t]) -> Result<(), BatchError> {
                let n = items("a", entry.frame_len(), a.len())?;
                if entry.second_len() > 0 {
                    check(n, "b", &[items("b", entry.second_len(), b.len())?])?;
                } else {
                    check(0, "b", &[b.len()])?;
                }
                check(n, "o", &[items("o", entry.output_len(), o.len())?])?;
                match entry {
                    $(Entry::$c => {
                        let a: &[[$t; $na]] = a.as_chunks::<$na>().0;
                        let o = items_mut!(o, $o);
                        table_call!(aos self, $name, a, b, o, $nb, [$($q)?])
                    })*
                }
            }
        }
    };
}

/// One entry's two methods: one input (`[]`) or two (`[second]`).
macro_rules! table_method {
    ($t:ident, $soa:ident, $aos:ident, $k:expr, $na:literal, $nb:literal, $no:literal, $a:ident, [],
     $o:ident: $ot:ty, $doc:literal) => {
        one_input!($t, $soa, $aos, $k, $na, $no, $a, $o: $ot, $doc);
    };
    ($t:ident, $soa:ident, $aos:ident, $k:expr, $na:literal, $nb:literal, $no:literal, $a:ident, [$b:ident],
     $o:ident: $ot:ty, $doc:literal) => {
        two_inputs!($t, $soa, $aos, $k, $na, $nb, $no, $a, $b, $o: $ot, $doc);
    };
}

/// Calls an entry's method with or without its second input (array of structs:
/// the flat `$b` as items of `$nb` scalars).
macro_rules! table_call {
    ($layout:ident $self:ident, $m:ident, $a:ident, $b:ident, $o:ident, $nb:literal, []) => {
        $self.$m($a, $o)
    };
    (soa $self:ident, $m:ident, $a:ident, $b:ident, $o:ident, $nb:literal, [$q:ident]) => {
        $self.$m($a, $b, $o)
    };
    (aos $self:ident, $m:ident, $a:ident, $b:ident, $o:ident, $nb:literal, [$q:ident]) => {
        $self.$m($a, $b.as_chunks::<$nb>().0, $o)
    };
}

/// A flat output buffer as items of a kernel shape (`n · len` scalars → `n` items).
macro_rules! items_mut {
    ($o:ident, [array $n:literal]) => {
        $o.as_chunks_mut::<$n>().0
    };
    ($o:ident, [columns]) => {
        $o.as_chunks_mut::<3>().0.as_chunks_mut::<3>().0
    };
    ($o:ident, [complex5]) => {
        $o.as_chunks_mut::<2>().0.as_chunks_mut::<5>().0
    };
    ($o:ident, [complex5x5]) => {
        $o.as_chunks_mut::<2>()
            .0
            .as_chunks_mut::<5>()
            .0
            .as_chunks_mut::<5>()
            .0
    };
}

macro_rules! batch_methods {
    ($t:ident, $k:ident) => {
        impl Batch<$t> {
            /// The frames of `field` at unit directions (as [`FrameField::columns`]).
            /// Struct of arrays: `w` is 3 slices, `f` 9 (column by column).
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.0", stringify!($t), ", 0.6], [0.0, 0.0], [1.0, -0.8]);")]
            #[doc = concat!("let mut f: [Vec<", stringify!($t), ">; 9] = Default::default();")]
            /// f.iter_mut().for_each(|c| c.resize(2, 0.0));
            /// let [a, b, c, d, e, g, h, i, j] = &mut f;
            #[doc = concat!("Batch::<", stringify!($t), ">::new()")]
            ///     .frame_field_soa(FrameField::Geodesic, [&x, &y, &z], [a, b, c, d, e, g, h, i, j])?;
            /// // Item 1 is column by column the scalar frame at (0.6, 0, −0.8).
            /// let want = FrameField::Geodesic.columns([x[1], y[1], z[1]]);
            /// assert!((0..9).all(|k| f[k][1] == want[k / 3][k % 3]));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn frame_field_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                f: [&mut [$t]; 9],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "f", &f.each_ref().map(|s| s.len()))?;
                by_field!(field, $t, |g| self.exec(Soa { k: $k::Field(g), a: w, b: [], o: f }));
                Ok(())
            }

            /// The frames of `field` at unit directions. Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.0, -1.0], [0.6, 0.0, 0.8]];")]
            #[doc = concat!("let mut f = [[[0.0", stringify!($t), "; 3]; 3]; 2];")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().frame_field(FrameField::Duff, &w, &mut f)?;")]
            /// assert_eq!(f[0], FrameField::Duff.columns(w[0])); // the south pole, as Mitsuba
            /// assert_eq!(f[1][2], w[1]); // the third column is ω
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn frame_field<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                f: &mut [[[$t; 3]; 3]],
            ) -> Result<(), BatchError> {
                check(w.len(), "f", &[f.len()])?;
                by_field!(field, $t, |g| self.exec(Aos1 { k: $k::Field(g), a: w, o: f, _t: PhantomData }));
                Ok(())
            }

            /// The first column x̂ of the frames of `field` at unit directions, alone
            /// (`FrameField::columns(ω)[0]`, bit for bit): the reference direction of the
            /// Stokes vectors in that field, what Mitsuba 3's `mueller.stokes_basis(ω)`
            /// returns for [`FrameField::Duff`]. Struct of arrays: `w` and `x` are 3 slices.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.0", stringify!($t), ", 0.6], [0.0, 0.0], [-1.0, 0.8]);")]
            #[doc = concat!("let mut b: [Vec<", stringify!($t), ">; 3] = core::array::from_fn(|_| vec![0.0; 2]);")]
            /// let [b0, b1, b2] = &mut b;
            #[doc = concat!("Batch::<", stringify!($t), ">::new().frame_field_x_soa(FrameField::Duff, [&x, &y, &z], [b0, b1, b2])?;")]
            /// let want = FrameField::Duff.columns([x[1], y[1], z[1]])[0];
            /// assert!((0..3).all(|k| b[k][1] == want[k]));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn frame_field_x_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                x: [&mut [$t]; 3],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "x", &x.each_ref().map(|s| s.len()))?;
                by_field!(field, $t, |g| self.exec(Soa { k: $k::FieldX(g), a: w, b: [], o: x }));
                Ok(())
            }

            /// The first column x̂ of the frames of `field` at unit directions (as
            /// [`Batch::frame_field_x_soa`]). Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.0, -1.0], [0.6, 0.0, 0.8]];")]
            #[doc = concat!("let mut b = [[0.0", stringify!($t), "; 3]; 2];")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().frame_field_x(FrameField::Duff, &w, &mut b)?;")]
            /// assert_eq!(b[0], FrameField::Duff.columns(w[0])[0]); // the south pole, as Mitsuba
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn frame_field_x<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                x: &mut [[$t; 3]],
            ) -> Result<(), BatchError> {
                check(w.len(), "x", &[x.len()])?;
                by_field!(field, $t, |g| self.exec(Aos1 { k: $k::FieldX(g), a: w, o: x, _t: PhantomData }));
                Ok(())
            }

            /// S2L2 encode of Stokes vectors given in the frames of `field` at unit
            /// directions (as [`crate::representation::encode_direction`]). Struct of arrays.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.36", stringify!($t), ", 0.0], [0.48, 0.6], [0.8, -0.8]);")]
            #[doc = concat!("let (s0, s1, s2, s3) = ([1.0", stringify!($t), ", 2.0], [0.3, -1.0], [-0.4, 0.5], [0.2, 0.0]);")]
            #[doc = concat!("let mut r: [Vec<", stringify!($t), ">; 12] = core::array::from_fn(|_| vec![0.0; 2]);")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().encode_direction_soa(")]
            ///     FrameField::Duff,
            ///     [&x, &y, &z],
            ///     [&s0, &s1, &s2, &s3],
            ///     r.each_mut().map(|v| &mut v[..]),
            /// )?;
            /// // Item 1 is bit for bit the scalar encode at (0, 0.6, −0.8).
            /// let want = s2l2::representation::encode_direction(
            #[doc = concat!("    ", ex_vec!($t), "::new(x[1], y[1], z[1]),")]
            ///     FrameField::Duff,
            ///     [s0[1], s1[1], s2[1], s3[1]],
            /// );
            /// assert!((0..12).all(|k| r[k][1] == want[k]));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn encode_direction_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                s: [&[$t]; 4],
                r: [&mut [$t]; 12],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "s", &lens(&s))?;
                check(n, "r", &r.each_ref().map(|x| x.len()))?;
                by_direction!(field, $t, $k, EncodeGeodesic, EncodeDuff, EncodeFrame, |k| self.exec(Soa { k, a: w, b: s, o: r }));
                Ok(())
            }

            /// S2L2 encode in the frames of `field` at unit directions. Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.0, 1.0], [0.0, 0.0, -1.0]];")]
            #[doc = concat!("let s = [[1.0", stringify!($t), ", 0.5, 0.0, 0.1]; 2];")]
            #[doc = concat!("let mut r = [[0.0", stringify!($t), "; 12]; 2];")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().encode_direction(FrameField::CubeMap, &w, &s, &mut r)?;")]
            /// // The cube map's frame, then the matrix form (as `representation::encode_direction`).
            #[doc = concat!("let want = s2l2::raw::", stringify!($t), "::encode_matrix(FrameField::CubeMap.columns(w[1]), s[1]);")]
            /// assert_eq!(r[1], want);
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn encode_direction<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                s: &[[$t; 4]],
                r: &mut [[$t; 12]],
            ) -> Result<(), BatchError> {
                check(w.len(), "s", &[s.len()])?;
                check(w.len(), "r", &[r.len()])?;
                by_direction!(field, $t, $k, EncodeGeodesic, EncodeDuff, EncodeFrame, |k| self.exec(Aos2 { k, a: w, b: s, o: r, _t: PhantomData }));
                Ok(())
            }

            /// S2L2 decode into the frames of `field` at unit directions (as
            /// [`crate::representation::decode_direction`]). Struct of arrays.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let (x, y, z) = ([0.0", stringify!($t), ", 0.6], [0.0, 0.0], [1.0, -0.8]);")]
            #[doc = concat!("let r: [[", stringify!($t), "; 12]; 2] = [[0.5; 12], core::array::from_fn(|k| k as ", stringify!($t), " / 10.0)];")]
            #[doc = concat!("let rs: [Vec<", stringify!($t), ">; 12] = core::array::from_fn(|k| vec![r[0][k], r[1][k]]);")]
            #[doc = concat!("let mut s: [Vec<", stringify!($t), ">; 4] = core::array::from_fn(|_| vec![0.0; 2]);")]
            #[doc = concat!("Batch::<", stringify!($t), ">::new().decode_direction_soa(")]
            ///     FrameField::ThetaPhi,
            ///     [&x, &y, &z],
            ///     rs.each_ref().map(|v| &v[..]),
            ///     s.each_mut().map(|v| &mut v[..]),
            /// )?;
            /// // Item i is bit for bit the scalar decode (item 0 at the north pole).
            /// for i in 0..2 {
            #[doc = concat!("    let w = ", ex_vec!($t), "::new(x[i], y[i], z[i]);")]
            ///     let want = s2l2::representation::decode_direction(w, FrameField::ThetaPhi, r[i]);
            ///     assert!((0..4).all(|k| s[k][i] == want[k]));
            /// }
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn decode_direction_soa(
                &self,
                field: FrameField,
                w: [&[$t]; 3],
                r: [&[$t]; 12],
                s: [&mut [$t]; 4],
            ) -> Result<(), BatchError> {
                let n = first(&lens(&w));
                check(n, "w", &lens(&w))?;
                check(n, "r", &lens(&r))?;
                check(n, "s", &s.each_ref().map(|x| x.len()))?;
                by_direction!(field, $t, $k, DecodeGeodesic, DecodeDuff, DecodeFrame, |k| self.exec(Soa { k, a: w, b: r, o: s }));
                Ok(())
            }

            /// S2L2 decode into the frames of `field` at unit directions. Array of structs.
            ///
            /// ```
            /// use s2l2::{batch::Batch, FrameField};
            #[doc = concat!("let w = [[0.0", stringify!($t), ", 0.6, -0.8]];")]
            #[doc = concat!("let s = [[1.0", stringify!($t), ", 0.25, -0.5, 0.1]];")]
            #[doc = concat!("let (mut r, mut back) = ([[0.0", stringify!($t), "; 12]], [[0.0; 4]]);")]
            #[doc = concat!("let bt = Batch::<", stringify!($t), ">::new();")]
            /// bt.encode_direction(FrameField::ThetaPhi, &w, &s, &mut r)?;
            /// bt.decode_direction(FrameField::ThetaPhi, &w, &r, &mut back)?;
            /// // Decoding in the same frames inverts the encode (Eq. 18).
            /// assert!((0..4).all(|k| (back[0][k] - s[0][k]).abs() < 1e-6));
            /// # Ok::<(), s2l2::batch::BatchError>(())
            /// ```
            pub fn decode_direction<V: AsArray<$t, 3>>(
                &self,
                field: FrameField,
                w: &[V],
                r: &[[$t; 12]],
                s: &mut [[$t; 4]],
            ) -> Result<(), BatchError> {
                check(w.len(), "r", &[r.len()])?;
                check(w.len(), "s", &[s.len()])?;
                by_direction!(field, $t, $k, DecodeGeodesic, DecodeDuff, DecodeFrame, |k| self.exec(Aos2 { k, a: w, b: r, o: s, _t: PhantomData }));
                Ok(())
            }
        }
    };
}

s2l2_macros::for_each_kernel!(table_methods, f32, k32);
s2l2_macros::for_each_kernel!(table_methods, f64, k64);
batch_methods!(f32, k32);
batch_methods!(f64, k64);

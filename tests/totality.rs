//! Totality: every public function of `s2l2` (outside `envmap` and `batch`) on
//! arbitrary floats — NaN, ±∞, ±0, subnormals, huge values, non-normalized
//! quaternions, non-orthonormal matrices, zero directions. Each property asserts
//! that the function returns (no panic), that NaN appears only where the docs
//! say so, and the documented postconditions: unit frames, orthogonal/unitary
//! matrices, norm preservation. The policy is listed in `docs/reliability.md`.

use approx::{abs_diff_eq, relative_eq};
use glam::{DMat3, DQuat, DVec3, Mat3, Quat, Vec3};
use num_complex::Complex;
use proptest::prelude::*;
use s2l2::frame::{self, FrameError};
use s2l2::{math, mueller, representation as rep, sh2, stokes, wigner};
use s2l2_codegen::accuracy::{err, max_err, worst};

#[path = "common/strategies.rs"]
mod strategies;
use strategies::{any_f64, fields};

/// Any finite float, weighted towards the hard ones.
fn finite_f64() -> impl Strategy<Value = f64> {
    any_f64().prop_filter("finite", |x| x.is_finite())
}

/// A finite float whose square, summed a few times, does not overflow.
fn moderate_f64() -> impl Strategy<Value = f64> {
    finite_f64().prop_filter("moderate", |x| x.abs() <= 1e100)
}

fn unit_quat() -> impl Strategy<Value = DQuat> {
    prop::array::uniform4(-1.0..1.0f64)
        .prop_filter("non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-3)
        .prop_map(|a| DQuat::from_xyzw(a[1], a[2], a[3], a[0]).normalize())
}

/// A unit direction: random, or one of the singular sets of the frame fields
/// (poles, the equator with both signs of zero, the cube map's face boundaries).
fn unit_dir() -> impl Strategy<Value = DVec3> {
    let s = 0.5_f64.sqrt();
    let t = 1.0 / 3.0_f64.sqrt();
    prop_oneof![
        1 => prop::sample::select(vec![
            DVec3::Z,
            -DVec3::Z,
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(-0.0, -0.0, 1.0),
            DVec3::X,
            -DVec3::X,
            DVec3::new(0.0, 1.0, -0.0),
            DVec3::new(s, 0.0, s),
            DVec3::new(s, 0.0, -s),
            DVec3::new(t, t, t),
            DVec3::new(-t, t, -t),
            DVec3::new(5e-324, 0.0, -1.0),
            DVec3::new(1e-9, 0.0, -1.0).normalize(),
        ]),
        3 => prop::array::uniform3(-1.0..1.0f64)
            .prop_filter("non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-6)
            .prop_map(|a| DVec3::from_array(a).normalize()),
    ]
}

fn stokes_vec() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(-1.0..1.0f64)
}

fn all_finite<'a>(v: impl IntoIterator<Item = &'a f64>) -> bool {
    v.into_iter().all(|x| x.is_finite())
}

fn flat_c(v: &[Complex<f64>]) -> Vec<f64> {
    v.iter().flat_map(|c| [c.re, c.im]).collect()
}

/// Σ|₂Y₂ₘ|² = 5/(4π) for every frame (the addition theorem at a point).
fn sh2_norm(y: &[Complex<f64>; 5]) -> f64 {
    y.iter().map(|c| c.norm_sqr()).sum()
}
const SH2_NORM: f64 = 5.0 / (4.0 * std::f64::consts::PI);

/// max |D D† − I| (NaN if an entry is NaN).
fn unitarity_error(d: &wigner::Matrix<f64>) -> f64 {
    let mut e: f64 = 0.0;
    for i in 0..5 {
        for j in 0..5 {
            let s: Complex<f64> = (0..5).map(|k| d[i][k] * d[j][k].conj()).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            e = worst(e, (s - want).norm());
        }
    }
    e
}

/// max |AᵀA − I| of a square matrix given as rows (∞ if an entry is not finite).
fn orthogonality_error<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    let mut e: f64 = 0.0;
    for i in 0..N {
        for j in 0..N {
            let s: f64 = (0..N).map(|k| a[k][i] * a[k][j]).sum();
            e = worst(e, err(s, if i == j { 1.0 } else { 0.0 }, 1.0));
        }
    }
    e
}

/// Max abs difference (NaN-proof: see `s2l2_codegen::accuracy::err`).
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    max_err(a, b, 1.0)
}

fn quat_parts(q: [f64; 4]) -> DQuat {
    DQuat::from_xyzw(q[1], q[2], q[3], q[0])
}

/// The quaternion's state as the docs classify it.
fn quat_ok(q: [f64; 4]) -> bool {
    q.iter().all(|x| x.is_finite()) && q.iter().any(|&x| x != 0.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    /// θφ and Euler forms: finite angles (any size) give finite values on the
    /// sphere Σ|Y|² = 5/(4π); a NaN or infinite angle gives NaN.
    #[test]
    fn sh2_angle_forms(a in any_f64(), b in any_f64(), c in any_f64()) {
        for (y, inputs) in [(sh2::theta_phi(a, b), vec![a, b]), (sh2::euler(a, b, c), vec![a, b, c])] {
            let v = flat_c(&y);
            if all_finite(&inputs) {
                prop_assert!(all_finite(&v), "{inputs:?} -> {v:?}");
                prop_assert!(abs_diff_eq!(sh2_norm(&y), SH2_NORM, epsilon = 1e-14), "{inputs:?}");
            } else {
                prop_assert!(v.iter().any(|x| x.is_nan()), "{inputs:?} -> {v:?}");
            }
        }
        let y32 = sh2::euler(a as f32, b as f32, c as f32);
        let finite32 = [a as f32, b as f32, c as f32].iter().all(|x| x.is_finite());
        prop_assert_eq!(y32.iter().all(|z| z.re.is_finite() && z.im.is_finite()), finite32);
    }

    /// Quaternion forms: any non-zero finite `q`, of any magnitude, is the rotation
    /// `q/|q|`: the same bits as `2ᵏ q`, and the same values as the unit quaternion;
    /// `q = 0` or non-finite gives NaN everywhere, and the `try_` form says why.
    #[test]
    fn quaternion_forms_any_magnitude(q in prop::array::uniform4(any_f64()), k in -60i32..60) {
        let y = sh2::quaternion(quat_parts(q));
        let d = wigner::quaternion(quat_parts(q));
        let s = [0.5, 0.6, -0.8, 0.25];
        let r = rep::encode_quaternion(quat_parts(q), s);
        if quat_ok(q) {
            prop_assert!(all_finite(&flat_c(&y)), "{q:?}");
            prop_assert!(abs_diff_eq!(sh2_norm(&y), SH2_NORM, epsilon = 1e-14), "{q:?}");
            prop_assert!(unitarity_error(&d) < 1e-14, "{q:?}");
            prop_assert!(all_finite(&r));
            // norm preservation (Eq. 19) and exact inverse (Eq. 18)
            let n: f64 = r[1..11].iter().map(|x| x * x).sum();
            prop_assert!(abs_diff_eq!(n, 1.0, epsilon = 1e-14));
            let back = rep::decode_quaternion(quat_parts(q), r);
            prop_assert!(max_diff(&back, &s) < 1e-14);
            // Exact scale invariance, unless 2ᵏ q leaves the float range.
            let c = 2f64.powi(k);
            let qc = q.map(|x| x * c);
            if qc.iter().all(|x| x.is_finite()) && q.iter().zip(&qc).all(|(a, b)| (b / c) == *a) {
                // Same bits, except where a component is below 2⁻¹⁰²² of the
                // largest (subnormal once rescaled): there within 1e-300.
                let (yc, dc) = (sh2::quaternion(quat_parts(qc)), wigner::quaternion(quat_parts(qc)));
                let tiny = q.iter().any(|x| *x != 0.0 && x.abs() < f64::MIN_POSITIVE * 2f64.powi(12) * q.iter().fold(0.0_f64, |m, v| m.max(v.abs())));
                if tiny {
                    prop_assert!(max_diff(&flat_c(&yc), &flat_c(&y)) < 1e-300);
                    prop_assert!(max_diff(&flat_c(&dc.concat()), &flat_c(&d.concat())) < 1e-300);
                } else {
                    prop_assert_eq!(yc, y);
                    prop_assert_eq!(dc, d);
                }
            }
            prop_assert_eq!(sh2::try_quaternion(quat_parts(q)), Ok(y));
            prop_assert_eq!(wigner::try_quaternion(quat_parts(q)), Ok(d));
            prop_assert_eq!(rep::try_encode_quaternion(quat_parts(q), s), Ok(r));
            prop_assert_eq!(rep::try_decode_quaternion(quat_parts(q), r), Ok(back));
            let m = rep::rotation(quat_parts(q));
            prop_assert!(orthogonality_error(&m) < 1e-14);
            prop_assert_eq!(rep::try_rotation(quat_parts(q)), Ok(m));
            let v = rep::rotate(quat_parts(q), r);
            prop_assert!(abs_diff_eq!(rep::distance(&v, &[0.0; 12]), rep::distance(&r, &[0.0; 12]), epsilon = 1e-14));
            prop_assert_eq!(rep::try_rotate(quat_parts(q), r), Ok(v));
        } else {
            prop_assert!(flat_c(&y).iter().all(|x| x.is_nan()), "{q:?} -> {y:?}");
            // D²₀₀ is real: its imaginary part is the structural 0.
            prop_assert!(d.iter().flatten().all(|x| x.re.is_nan() && (x.im.is_nan() || x.im == 0.0)), "{q:?}");
            prop_assert!(r[1..11].iter().all(|x| x.is_nan()));
            let want = if q.iter().all(|x| x.is_finite()) {
                FrameError::ZeroQuaternion
            } else {
                FrameError::NotFinite
            };
            prop_assert_eq!(sh2::try_quaternion(quat_parts(q)), Err(want));
            prop_assert_eq!(wigner::try_quaternion(quat_parts(q)), Err(want));
            prop_assert_eq!(rep::try_encode_quaternion(quat_parts(q), s), Err(want));
            prop_assert_eq!(rep::try_decode_quaternion(quat_parts(q), r), Err(want));
            prop_assert_eq!(rep::try_rotation(quat_parts(q)).err(), Some(want));
            prop_assert_eq!(rep::try_rotate(quat_parts(q), r), Err(want));
        }
        // f32: the same at f32's (much smaller) range.
        let q32 = q.map(|x| x as f32);
        let y32 = sh2::quaternion(Quat::from_xyzw(q32[1], q32[2], q32[3], q32[0]));
        let ok32 = q32.iter().all(|x| x.is_finite()) && q32.iter().any(|&x| x != 0.0);
        prop_assert_eq!(y32.iter().all(|z| z.re.is_finite() && z.im.is_finite()), ok32, "{:?}", q32);
        if ok32 {
            let n: f32 = y32.iter().map(|c| c.norm_sqr()).sum();
            prop_assert!(abs_diff_eq!(n as f64, SH2_NORM, epsilon = 1e-5), "{q32:?}");
        }
    }

    /// Matrix forms read the entries as a quadratic form: finite for finite
    /// moderate entries, equal to the quaternion form on rotations, NaN-propagating.
    #[test]
    fn matrix_forms(cols in prop::array::uniform3(prop::array::uniform3(any_f64())), q in unit_quat()) {
        let m = DMat3::from_cols_array_2d(&cols);
        let y = sh2::matrix(m);
        let d = wigner::matrix(m);
        let s = [1.0, 0.3, -0.2, 0.1];
        let r = rep::encode_frame(m, s);
        let back = rep::decode_frame(m, r);
        let flat: Vec<f64> = cols.iter().flatten().copied().collect();
        if flat.iter().all(|x| x.is_finite() && x.abs() <= 1e100) {
            prop_assert!(all_finite(&flat_c(&y)));
            prop_assert!(d.iter().flatten().all(|c| c.re.is_finite() && c.im.is_finite()));
            prop_assert!(all_finite(&r));
        }
        // decode ∘ encode is quartic in the entries.
        if flat.iter().all(|x| x.is_finite() && x.abs() <= 1e50) {
            prop_assert!(all_finite(&back));
        }
        if flat.iter().any(|x| x.is_nan()) {
            // ω̂ is not read by sh2/encode/decode; D² reads every entry.
            prop_assert!(d.iter().flatten().any(|c| c.re.is_nan() || c.im.is_nan()));
        }
        // The checked forms accept exactly the rotations.
        let check = frame::check_rotation(cols);
        prop_assert_eq!(rep::try_encode_frame(m, s).is_ok(), check.is_ok());
        prop_assert_eq!(rep::try_decode_frame(m, r).is_ok(), check.is_ok());
        if flat.iter().any(|x| !x.is_finite()) {
            prop_assert_eq!(check, Err(FrameError::NotFinite));
        }
        // On a rotation every form agrees with the quaternion form.
        let f = DMat3::from_quat(q);
        let yq = sh2::quaternion(q);
        prop_assert!(max_diff(&flat_c(&sh2::matrix(f)), &flat_c(&yq)) < 1e-14);
        let dq = wigner::quaternion(q);
        let dm = wigner::matrix(f);
        prop_assert!(max_diff(&flat_c(&dm.concat()), &flat_c(&dq.concat())) < 1e-14);
        prop_assert_eq!(frame::check_rotation(f.to_cols_array_2d()), Ok(()));
        prop_assert!(rep::try_encode_frame(f, s).is_ok());
    }

    /// Euler-form D² is unitary for every finite angle; NaN for non-finite ones.
    #[test]
    fn wigner_euler(a in any_f64(), b in any_f64(), c in any_f64()) {
        let d = wigner::euler(a, b, c);
        if [a, b, c].iter().all(|x| x.is_finite()) {
            prop_assert!(unitarity_error(&d) < 1e-13, "{a} {b} {c}");
        } else {
            prop_assert!(d.iter().flatten().any(|z| z.re.is_nan()));
        }
        let s = [0.2, -0.4, 0.7, 0.1];
        let r = rep::encode_euler(a, b, c, s);
        let back = rep::decode_euler(a, b, c, r);
        let r2 = rep::encode_theta_phi(a, b, s);
        let back2 = rep::decode_theta_phi(a, b, r2);
        if [a, b, c].iter().all(|x| x.is_finite()) {
            prop_assert!(max_diff(&back, &s) < 1e-14);
            prop_assert!(max_diff(&back2, &s) < 1e-14);
        } else {
            // NaN reaches every output that depends on the NaN angle (₂Y₂₀ does
            // not depend on φ).
            prop_assert!(r[1..11].iter().any(|x| x.is_nan()));
        }
    }

    /// Frame fields on unit directions (incl. their singular sets): a rotation
    /// whose third column is ω, for every field; on any finite moderate vector
    /// (zero, non-unit) a finite matrix; on any input, no panic.
    #[test]
    fn frame_fields_total(w in unit_dir(), field in fields(), raw in prop::array::uniform3(any_f64())) {
        let f = field.frame(w);
        prop_assert_eq!(frame::check_frame_at(f.to_cols_array_2d(), w.to_array()), Ok(()), "{:?} {:?}", field, w);
        let q = field.quaternion(w);
        prop_assert!(abs_diff_eq!(q.length(), 1.0, epsilon = 1e-14));
        prop_assert!(DMat3::from_quat(q).abs_diff_eq(f, 1e-14));
        let (a, b, c) = field.euler(w);
        prop_assert!(a.is_finite() && (0.0..=std::f64::consts::PI).contains(&b) && c.is_finite());
        // f32: a rotation within the f32 tolerance.
        let w32 = w.as_vec3();
        let f32m = field.frame(w32.normalize());
        prop_assert_eq!(frame::check_rotation(f32m.to_cols_array_2d()), Ok(()), "{:?} {:?}", field, w32);
        // Encoding through the field, whichever kernel serves it, inverts exactly.
        let s = [1.0, -0.3, 0.5, 0.2];
        let r = rep::encode_direction(w, field, s);
        prop_assert!(max_diff(&rep::decode_direction(w, field, r), &s) < 1e-14);
        prop_assert!(max_diff(&r, &rep::encode_frame(f, s)) < 1e-13);
        let r32 = rep::encode_direction(w32.normalize(), field, [1.0, -0.3, 0.5, 0.2]);
        prop_assert!(r32.iter().all(|x| x.is_finite()));
        // Arbitrary vectors.
        let v = DVec3::from_array(raw);
        let cols = field.columns(raw);
        if raw.iter().all(|x| x.is_finite() && x.abs() <= 1e100) {
            prop_assert!(cols.iter().flatten().all(|x| x.is_finite()), "{field:?} {raw:?} {cols:?}");
        }
        let _ = (field.frame(v), field.quaternion(v), field.euler(v));
        let _ = (rep::encode_direction(v, field, s), rep::decode_direction(v, field, r));
        let _ = frame::check_frame_at(cols, raw);
    }

    /// Frame conversions: a rotation gives a unit quaternion with `q0 ≥ 0` and
    /// Euler angles that rebuild it; any matrix returns without panic, finite for
    /// finite moderate entries.
    #[test]
    fn frame_conversions(q in unit_quat(), cols in prop::array::uniform3(prop::array::uniform3(any_f64()))) {
        let f = DMat3::from_quat(q);
        let p = frame::to_quaternion(f.to_cols_array_2d());
        prop_assert!(p[0] >= 0.0);
        prop_assert!(abs_diff_eq!(quat_parts(p).length(), 1.0, epsilon = 1e-14));
        prop_assert!(DMat3::from_quat(quat_parts(p)).abs_diff_eq(f, 1e-14));
        let (a, b, c) = frame::to_euler(f.to_cols_array_2d());
        let g = DMat3::from_rotation_z(a) * DMat3::from_rotation_y(b) * DMat3::from_rotation_z(c);
        prop_assert!(g.abs_diff_eq(f, 1e-13));
        let p = frame::to_quaternion(cols);
        let e = frame::to_euler(cols);
        let flat: Vec<f64> = cols.iter().flatten().copied().collect();
        if flat.iter().all(|x| x.is_finite() && x.abs() <= 1e100) {
            prop_assert!(all_finite(&p), "{cols:?} -> {p:?}");
            prop_assert!(e.0.is_finite() && e.1.is_finite() && e.2.is_finite());
        }
        if flat.iter().any(|x| x.is_nan()) {
            prop_assert!(p.iter().any(|x| x.is_nan()));
        }
        let _ = frame::check_rotation(cols.map(|c| c.map(|x| x as f32)));
        prop_assert!(frame::tolerance::<f32>() > frame::tolerance::<f64>());
        prop_assert_eq!(frame::check_quaternion(p).is_ok(), quat_ok(p));
    }

    /// Stokes rotation between frames at one direction preserves s0, s3 and the
    /// linear part's norm; degenerate frames are rejected by `try_rotate`.
    #[test]
    fn stokes_rotation(w in unit_dir(), f1 in fields(), f2 in fields(), s in stokes_vec(),
                       raw in prop::array::uniform3(prop::array::uniform3(any_f64()))) {
        let (a, b) = (f1.frame(w), f2.frame(w));
        let (c2, s2) = stokes::double_angle(a.to_cols_array_2d(), b.to_cols_array_2d());
        prop_assert!(abs_diff_eq!(c2 * c2 + s2 * s2, 1.0, epsilon = 1e-14));
        let t = stokes::rotate(s, a, b);
        prop_assert_eq!((t[0], t[3]), (s[0], s[3]));
        prop_assert!(abs_diff_eq!(t[1].hypot(t[2]), s[1].hypot(s[2]), epsilon = 1e-14));
        prop_assert_eq!(stokes::try_rotate(s, a, b), Ok(t));
        prop_assert!(max_diff(&stokes::rotate(t, b, a), &s) < 1e-14);
        // Arbitrary matrices: no panic; rejected unless rotations at one direction.
        let m = DMat3::from_cols_array_2d(&raw);
        let _ = stokes::rotate(s, m, b);
        let _ = stokes::double_angle(raw, raw);
        if frame::check_rotation(raw).is_err() {
            prop_assert!(stokes::try_rotate(s, m, b).is_err());
        }
        // The scale of the columns cancels (any finite non-zero scale).
        let (c3, s3) = stokes::double_angle((a * 1e200).to_cols_array_2d(), (b * 1e-200).to_cols_array_2d());
        prop_assert!(abs_diff_eq!(c3, c2, epsilon = 1e-14) && abs_diff_eq!(s3, s2, epsilon = 1e-14), "{c3} {s3} vs {c2} {s2}");
    }

    /// Mueller calculus: rotators and frame changes are orthogonal, compositions
    /// are finite for finite moderate input, and lifting is frame-free.
    #[test]
    fn mueller_total(theta in any_f64(), v in any_f64(), w in unit_dir(), f1 in fields(), f2 in fields(),
                     m in prop::array::uniform4(prop::array::uniform4(moderate_f64())),
                     b1 in prop::array::uniform3(any_f64()), b2 in prop::array::uniform3(any_f64())) {
        let rot = mueller::rotator(theta);
        if theta.is_finite() {
            // Also for |θ| > f64::MAX/2, where 2θ overflows (rotator once gave NaN there).
            prop_assert!(orthogonality_error(&rot) < 1e-14);
            let ret = mueller::linear_retarder(theta);
            prop_assert!(orthogonality_error(&ret) < 1e-14);
            let el = mueller::rotated_element(theta, &ret);
            prop_assert!(orthogonality_error(&el) < 1e-13);
        } else {
            prop_assert!(rot[1][1].is_nan());
        }
        let pol = mueller::linear_polarizer(v);
        let dep = mueller::depolarizer(v);
        prop_assert_eq!(pol[0][0].is_nan(), v.is_nan());
        prop_assert_eq!(dep[0][0].to_bits(), v.to_bits());
        let mut bounded = m;
        for row in &mut bounded {
            for x in row.iter_mut() {
                *x = x.clamp(-1e100, 1e100);
            }
        }
        let prod = mueller::mul(&bounded, &mueller::rotator(0.3));
        prop_assert!(prod.iter().flatten().all(|x| x.is_finite()));
        let out = mueller::apply(&bounded, [1.0, 0.5, -0.5, 0.1]);
        prop_assert!(all_finite(&out));
        let (a, b) = (f1.frame(w), f2.frame(w));
        let fc = mueller::frame_change(a, b);
        prop_assert!(orthogonality_error(&fc) < 1e-14);
        prop_assert!(max_diff(&mueller::apply(&fc, [1.0, 0.2, 0.3, 0.4]), &stokes::rotate([1.0, 0.2, 0.3, 0.4], a, b)) < 1e-15);
        let rb = mueller::rotate_mueller_basis(&bounded, a, b, b, a);
        prop_assert!(rb.iter().flatten().all(|x| x.is_finite()));
        prop_assert_eq!(mueller::try_rotate_mueller_basis(&bounded, a, b, b, a), Ok(rb));
        // Lift: frame-free (the same operator for other frames at the same directions).
        let m1 = mueller::linear_polarizer(1.0);
        let l1 = mueller::lift(&m1, a, a);
        let l2 = mueller::lift(&mueller::rotate_mueller_basis(&m1, a, b, a, b), b, b);
        prop_assert!(max_diff(&l1.concat(), &l2.concat()) < 1e-14);
        prop_assert_eq!(mueller::try_lift(&m1, a, a), Ok(l1));
        // Reference-vector forms: orthogonal when b is not parallel to ω, NaN when it is.
        let (b1v, b2v) = (DVec3::from_array(b1), DVec3::from_array(b2));
        let sf = mueller::stokes_frame(w.to_array(), b1);
        let rsb = mueller::rotate_stokes_basis(w.to_array(), b1, b2);
        let usable = |b: DVec3| b.is_finite() && b.abs().max_element() <= 1e100 && b.abs().max_element() >= 1e-100
            && b.normalize().cross(w).length() > 1e-3;
        if usable(b1v) {
            prop_assert_eq!(frame::check_frame_at(sf, w.to_array()), Ok(()), "{:?}", b1);
            prop_assert_eq!(mueller::try_stokes_frame(w.to_array(), b1), Ok(sf));
            if usable(b2v) {
                prop_assert!(orthogonality_error(&rsb) < 1e-13);
                prop_assert_eq!(mueller::try_rotate_stokes_basis(w.to_array(), b1, b2), Ok(rsb));
            }
        }
        if !b1v.is_finite() {
            prop_assert_eq!(mueller::try_stokes_frame(w.to_array(), b1), Err(FrameError::NotFinite));
        } else if b1v == DVec3::ZERO {
            prop_assert_eq!(mueller::try_stokes_frame(w.to_array(), b1), Err(FrameError::Parallel));
            prop_assert!(sf[0].iter().all(|x| x.is_nan()));
        }
        let _ = mueller::rotate_mueller_basis_vectors(&m1, w.to_array(), b1, b2, w.to_array(), b2, b1);
        let _ = mueller::try_rotate_stokes_basis(b1, b2, w.to_array());
    }

    /// Fresnel: for eta > 0 and |cos_i| ≤ 1, |a_s|, |a_p| ≤ 1, the reflection
    /// matrix is a pure (non-depolarizing) Mueller matrix `A² = B² + C² + S²`,
    /// and reflectance + transmittance = 1 (energy; transmission's radiance factor
    /// included); any input returns without panic.
    #[test]
    fn fresnel(ci in -1.0..=1.0f64, eta in 0.05..20.0f64, x in any_f64(), y in any_f64()) {
        let (a_s, a_p, eta_it, _) = mueller::fresnel_amplitudes(ci, eta);
        prop_assert!(a_s.norm() <= 1.0 + 1e-15 && a_p.norm() <= 1.0 + 1e-15);
        prop_assert!(eta_it > 0.0);
        let r = mueller::specular_reflection(ci, eta);
        let (a, b, c, s) = (r[0][0], r[0][1], r[2][2], r[2][3]);
        prop_assert!(abs_diff_eq!(a * a, b * b + c * c + s * s, epsilon = 1e-14));
        let t = mueller::specular_transmission(ci, eta);
        if ci.abs() > 1e-6 {
            let tir = t[0][0] == 0.0;
            prop_assert!(tir || abs_diff_eq!(r[0][0] + t[0][0], 1.0, epsilon = 1e-12), "{ci} {eta}: {} + {}", r[0][0], t[0][0]);
            prop_assert!(!tir || abs_diff_eq!(r[0][0], 1.0, epsilon = 1e-12));
        }
        let _ = (mueller::fresnel_amplitudes(x, y), mueller::specular_reflection(x, y), mueller::specular_transmission(x, y));
    }

    /// The distance is a metric on finite vectors of any magnitude (no spurious
    /// overflow or underflow), NaN for NaN input.
    #[test]
    fn distance_total(a in prop::array::uniform12(any_f64()), k in -1000i32..1000) {
        let z = [0.0; 12];
        let d = rep::distance(&a, &z);
        prop_assert_eq!(rep::distance(&z, &a).to_bits(), d.to_bits());
        if a.iter().any(|x| x.is_nan()) {
            prop_assert!(d.is_nan());
        } else if a.iter().any(|x| x.is_infinite()) {
            prop_assert_eq!(d, f64::INFINITY);
        } else {
            let big = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            // ‖a‖ ∈ [max |aᵢ|, √12 max |aᵢ|]: +∞ only when it exceeds f64::MAX.
            prop_assert!(d >= big);
            if big <= f64::MAX / 4.0 {
                prop_assert!(d.is_finite() && d <= big * 12f64.sqrt() * (1.0 + 1e-15));
            }
            // Scaling by a power of two that keeps every entry normal scales d exactly-ish.
            let c = 2f64.powi(k);
            let ac = a.map(|x| x * c);
            if ac.iter().zip(&a).all(|(y, x)| y.is_finite() && (*x == 0.0 || y.abs() >= f64::MIN_POSITIVE))
                && big > 0.0 && d.is_finite() && big * c <= f64::MAX / 4.0 {
                let dc = rep::distance(&ac, &z);
                prop_assert!(relative_eq!(dc / c, d, epsilon = 0.0, max_relative = 1e-15), "{d} {dc} {c}");
            }
        }
    }

    /// `math::sin_cos`: finite in, on the unit circle out; non-finite in, NaN out.
    #[test]
    fn sin_cos_total(x in any_f64()) {
        let (s, c) = math::sin_cos(x);
        if x.is_finite() {
            prop_assert!(abs_diff_eq!(s * s + c * c, 1.0, epsilon = 1e-15) && s.abs() <= 1.0 && c.abs() <= 1.0);
        } else {
            prop_assert!(s.is_nan() && c.is_nan());
        }
        let (s32, c32) = math::sin_cos(x as f32);
        prop_assert_eq!(s32.is_nan() || c32.is_nan(), !(x as f32).is_finite());
    }

    /// The raw kernels equal the typed API on unit quaternions and rotations
    /// (the typed API adds only the exact rescaling).
    #[test]
    fn raw_kernels_agree(q in unit_quat(), w in unit_dir(), s in stokes_vec()) {
        let qa = [q.w, q.x, q.y, q.z];
        let y = s2l2::raw::f64::sh2_quaternion(qa);
        prop_assert_eq!(y.map(|[re, im]| Complex::new(re, im)), sh2::quaternion(q));
        let cols = DMat3::from_quat(q).to_cols_array_2d();
        prop_assert_eq!(s2l2::raw::f64::encode_matrix(cols, s), rep::encode_frame(DMat3::from_quat(q), s));
        let r = s2l2::raw::f64::encode_upper(w.to_array(), s);
        prop_assert!(all_finite(&r) || w.z < 0.0);
        let q32 = [q.w as f32, q.x as f32, q.y as f32, q.z as f32];
        let y32 = s2l2::raw::f32::wigner_d2_quaternion(q32);
        prop_assert_eq!(y32.map(|row| row.map(|[re, im]| Complex::new(re, im))),
            wigner::quaternion(Quat::from_xyzw(q32[1], q32[2], q32[3], q32[0])));
        let m32 = Mat3::from_cols_array_2d(&cols.map(|c| c.map(|x| x as f32)));
        prop_assert!(rep::encode_frame(m32, s.map(|x| x as f32)).iter().all(|x| x.is_finite()));
        let _ = Vec3::ZERO;
    }
}

/// The documented corner that the rescaling removed: |q| ≳ 1e77 used to
/// overflow (q·q)² to ∞ and give NaN; f32 overflowed already at |q| ≳ 1e10.
#[test]
fn huge_and_tiny_quaternions_are_the_rotation() {
    let q = DQuat::from_xyzw(0.3, -0.1, 0.5, 0.8).normalize();
    let y = sh2::quaternion(q);
    for s in [1e100, 1e300, f64::MAX / 2.0, 1e-300, f64::MIN_POSITIVE] {
        let ys = sh2::quaternion(q * s);
        assert!(max_diff(&flat_c(&ys), &flat_c(&y)) < 1e-15, "{s}");
    }
    let q32 = Quat::from_xyzw(0.3, -0.1, 0.5, 0.8).normalize();
    let y32 = sh2::quaternion(q32);
    for s in [1e10_f32, 1e30, 1e-30, 1e-37] {
        let ys = sh2::quaternion(q32 * s);
        for m in 0..5 {
            assert!(
                (ys[m] - y32[m]).norm() < 2e-6,
                "{s}: {:?} vs {:?}",
                ys[m],
                y32[m]
            );
        }
    }
}

/// The error measures of these suites fail on one NaN entry and on one entry off
/// by twice the tolerance (10 ulps of 1 is within the tolerances of 1e-14).
#[test]
fn the_error_measures_fail_on_one_nan_or_one_entry_off() {
    // The suites' comparison, `e < tol` (false for NaN).
    let below = |e: f64, tol: f64| e < tol;
    let q = DQuat::from_xyzw(0.2, -0.5, 0.4, 0.7).normalize();
    let s = [0.9, -0.3, 0.5, 0.1];
    let back = rep::decode_quaternion(q, rep::encode_quaternion(q, s));
    let (d, m) = (wigner::quaternion(q), rep::rotation(q));
    assert!(max_diff(&back, &s) < 1e-14);
    assert!(unitarity_error(&d) < 1e-14 && orthogonality_error(&m) < 1e-14);
    for bad in [f64::NAN, f64::INFINITY, 2e-14] {
        let mut b = back;
        b[1] += bad;
        assert!(!below(max_diff(&b, &s), 1e-14), "{bad}");
        let mut dd = d;
        dd[1][3].im += bad;
        assert!(!below(unitarity_error(&dd), 1e-14), "{bad}");
        let mut mm = m;
        mm[4][7] += bad;
        assert!(!below(orthogonality_error(&mm), 1e-14), "{bad}");
    }
}

//! Mueller matrices, their frame calculus, and the frame-free directional Mueller
//! calculus of the S2L2 representation.
//!
//! A Mueller matrix `M` (4×4, row-major `M[row][col]`) maps a Stokes vector in an
//! incoming frame `F_in` (at direction ω_in) to one in an outgoing frame `F_out`.
//! Conventions follow Mitsuba 3 (`mitsuba/render/mueller.h`), which shares our
//! Stokes convention (`docs/conventions.md`): [`rotator`] is the change of
//! Stokes numbers when the frame turns by θ about ω̂ (`s1 + i s2 ↦ e^{−2iθ}(s1 + i s2)`).
//!
//! [`lift`] turns `M` into the 12×12 operator `S2L2(·; F_out) ∘ M ∘ S2L2Inv(·; F_in)`
//! on S2L2 vectors, which does not depend on the frames chosen (re-expressing `M`
//! for other frames at the same directions gives the same operator) and composes
//! along a light path (`lift(M₂) lift(M₁) = lift(M₂ M₁)`: the intermediate frame
//! cancels because decode ∘ encode = id).
//!
//! ```
//! use glam::DMat3;
//! use s2l2::mueller;
//! // A polarizer, then a retarder, along one path: lifting commutes with composition,
//! // whatever frame the light passes between them in.
//! let f = DMat3::from_rotation_y(0.4);
//! let (p, r) = (mueller::linear_polarizer(1.0), mueller::linear_retarder(0.5));
//! let two = |a: &[[f64; 12]; 12], b: &[[f64; 12]; 12]| -> Vec<f64> {
//!     (0..144).map(|k| (0..12).map(|j| a[k / 12][j] * b[j][k % 12]).sum()).collect()
//! };
//! let path = two(&mueller::lift(&r, f, f), &mueller::lift(&p, f, f));
//! let whole = mueller::lift(&mueller::mul(&r, &p), f, f);
//! assert!((0..144).all(|k| (path[k] - whole[k / 12][k % 12]).abs() < 1e-14));
//! ```

use crate::frame::{check_frame_at, check_rotation, FrameError};
use crate::real::{Frame, Real};
use crate::stokes::double_angle;
use num_complex::Complex;

/// A 4×4 Mueller matrix, row-major.
///
/// ```
/// use s2l2::mueller::{apply, Mueller};
/// // Row-major: m[row][col]; the identity passes every Stokes vector.
/// let id: Mueller<f64> = core::array::from_fn(|i| core::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }));
/// assert_eq!(apply(&id, [1.0, 0.2, -0.3, 0.4]), [1.0, 0.2, -0.3, 0.4]);
/// ```
pub type Mueller<T> = [[T; 4]; 4];

fn z<T: Real>() -> T {
    T::from_f64(0.0)
}

fn one<T: Real>() -> T {
    T::from_f64(1.0)
}

/// `A B`.
///
/// ```
/// use s2l2::mueller::{mul, rotator};
/// // Rotators compose additively.
/// let (a, b) = (mul(&rotator(0.3_f64), &rotator(0.5)), rotator(0.8));
/// assert!((0..4).all(|i| (0..4).all(|j| (a[i][j] - b[i][j]).abs() < 1e-15)));
/// ```
#[must_use]
pub fn mul<T: Real>(a: &Mueller<T>, b: &Mueller<T>) -> Mueller<T> {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| (0..4).fold(z(), |acc, k| acc + a[i][k] * b[k][j]))
    })
}

/// `M s`.
///
/// ```
/// use s2l2::mueller::{apply, linear_polarizer};
/// // Unpolarized light through an ideal polarizer: half the intensity, fully polarized along x̂.
/// assert_eq!(apply(&linear_polarizer(1.0), [1.0, 0.0, 0.0, 0.0]), [0.5, 0.5, 0.0, 0.0]);
/// ```
#[must_use]
pub fn apply<T: Real>(m: &Mueller<T>, s: [T; 4]) -> [T; 4] {
    core::array::from_fn(|i| (0..4).fold(z(), |acc, k| acc + m[i][k] * s[k]))
}

/// The rotator for a frame turn given by `(cos 2θ, sin 2θ)`.
fn rotator_cs<T: Real>(c: T, s: T) -> Mueller<T> {
    [
        [one(), z(), z(), z()],
        [z(), c, s, z()],
        [z(), -s, c, z()],
        [z(), z(), z(), one()],
    ]
}

/// Stokes numbers after turning the frame by `theta` about ω̂ (Mitsuba's `rotator`):
/// `[[1,0,0,0],[0,cos 2θ, sin 2θ,0],[0,−sin 2θ, cos 2θ,0],[0,0,0,1]]`.
///
/// ```
/// use s2l2::mueller::{apply, rotator};
/// // Turning the frame by 45°: light polarized along the old x̂ is at −45° in the new frame.
/// let s = apply(&rotator(std::f64::consts::FRAC_PI_4), [1.0, 1.0, 0.0, 0.0]);
/// assert!(s[1].abs() < 1e-15 && (s[2] + 1.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn rotator<T: Real>(theta: T) -> Mueller<T> {
    let two = T::from_f64(2.0);
    let double = two * theta;
    if double.to_f64().is_finite() || !theta.to_f64().is_finite() {
        let (s, c) = double.sin_cos_();
        rotator_cs(c, s)
    } else {
        // |θ| > MAX/2: 2θ overflows, but θ is a finite angle; the double-angle
        // formulas from sin_cos(θ) (found by tests/totality.rs).
        let (s, c) = theta.sin_cos_();
        rotator_cs(c * c - s * s, two * s * c)
    }
}

/// An ideal linear polarizer transmitting along x̂, scaled by `value` (Collett,
/// *Polarized Light*, ch. 5; Mitsuba's `linear_polarizer`): `value/2 · [[1,1,0,0],[1,1,0,0],0,0]`.
///
/// ```
/// use s2l2::mueller::{linear_polarizer, mul};
/// // An ideal polarizer is idempotent: P P = P.
/// let p = linear_polarizer(1.0_f64);
/// assert_eq!(mul(&p, &p), p);
/// ```
#[must_use]
pub fn linear_polarizer<T: Real>(value: T) -> Mueller<T> {
    let a = value * T::from_f64(0.5);
    [[a, a, z(), z()], [a, a, z(), z()], [z(); 4], [z(); 4]]
}

/// A linear retarder with its fast axis along x̂ and retardance `phase` (Goldstein,
/// *Polarized Light*, 3rd ed., eq. 6.43; Mitsuba 3's `linear_retarder`):
/// `[[1,0,0,0],[0,1,0,0],[0,0,cos δ, sin δ],[0,0,−sin δ, cos δ]]`.
///
/// ```
/// use s2l2::mueller::{apply, linear_retarder};
/// // A quarter-wave plate turns +45° linear light into circular light.
/// let s = apply(&linear_retarder(std::f64::consts::FRAC_PI_2), [1.0, 0.0, 1.0, 0.0]);
/// assert!(s[2].abs() < 1e-15 && (s[3] + 1.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn linear_retarder<T: Real>(phase: T) -> Mueller<T> {
    let (s, c) = phase.sin_cos_();
    [
        [one(), z(), z(), z()],
        [z(), one(), z(), z()],
        [z(), z(), c, s],
        [z(), z(), -s, c],
    ]
}

/// An ideal depolarizer: `diag(value, 0, 0, 0)`.
///
/// ```
/// use s2l2::mueller::{apply, depolarizer};
/// assert_eq!(apply(&depolarizer(0.5), [1.0, 0.3, -0.2, 0.9]), [0.5, 0.0, 0.0, 0.0]);
/// ```
#[must_use]
pub fn depolarizer<T: Real>(value: T) -> Mueller<T> {
    let mut m = [[z(); 4]; 4];
    m[0][0] = value;
    m
}

/// The element `m` turned by `theta` about the optical axis:
/// `rotator(−θ) · m · rotator(θ)` (Mitsuba's `rotated_element`).
///
/// ```
/// use s2l2::mueller::{apply, linear_polarizer, rotated_element};
/// // A polarizer turned by 90° blocks light polarized along x̂ (crossed polarizers).
/// let crossed = rotated_element(std::f64::consts::FRAC_PI_2, &linear_polarizer(1.0));
/// let s = apply(&crossed, [1.0, 1.0, 0.0, 0.0]);
/// assert!(s.iter().all(|v| v.abs() < 1e-15));
/// ```
#[must_use]
pub fn rotated_element<T: Real>(theta: T, m: &Mueller<T>) -> Mueller<T> {
    mul(&mul(&rotator(-theta), m), &rotator(theta))
}

/// The change of Stokes numbers from frame `from` to frame `to` at the same
/// direction (columns x̂, ŷ, ω̂), trig-free; equals Mitsuba's
/// `rotate_stokes_basis(ω, x̂_from, x̂_to)`.
///
/// ```
/// use glam::DMat3;
/// use s2l2::mueller::{frame_change, rotator};
/// // From F to F R_z(θ): the rotator of θ.
/// let f = DMat3::from_rotation_x(0.6);
/// let (a, b) = (frame_change(f, f * DMat3::from_rotation_z(0.3)), rotator(0.3));
/// assert!((0..4).all(|i| (0..4).all(|j| (a[i][j] - b[i][j]).abs() < 1e-15)));
/// ```
#[must_use]
pub fn frame_change<M: Frame>(from: M, to: M) -> Mueller<M::Real> {
    let (c, s) = double_angle(from.columns(), to.columns());
    rotator_cs(c, s)
}

/// Mitsuba's `rotate_stokes_basis(forward, basis_current, basis_target)`: the
/// frames are `(b, ω × b, ω)`; `b` is made orthogonal to ω and normalized first.
///
/// ```
/// use s2l2::mueller::rotate_stokes_basis;
/// // Along ẑ, from basis x̂ to ŷ: a 90° turn, (s1, s2) ↦ (−s1, −s2).
/// let m = rotate_stokes_basis([0.0_f64, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
/// assert!((m[1][1] + 1.0).abs() < 1e-15 && (m[2][2] + 1.0).abs() < 1e-15 && m[1][2].abs() < 1e-15);
/// ```
#[must_use]
pub fn rotate_stokes_basis<T: Real>(
    forward: [T; 3],
    current: [T; 3],
    target: [T; 3],
) -> Mueller<T> {
    let (c, s) = double_angle(
        stokes_frame(forward, current),
        stokes_frame(forward, target),
    );
    rotator_cs(c, s)
}

/// The frame columns `(b, ω × b, ω)` of Mitsuba's Stokes basis convention, `b`
/// made orthogonal to the unit `ω` and normalized (any finite non-zero scale of
/// `b` works: it is first rescaled exactly by a power of two). NaN when `b` is
/// parallel to ω or zero (see [`try_stokes_frame`]).
///
/// ```
/// // b = (1, 0, 1) at ω = ẑ: x̂ = (1, 0, 0), ŷ = ω × x̂ = (0, 1, 0).
/// let f = s2l2::mueller::stokes_frame([0.0, 0.0, 1.0], [1.0, 0.0, 1.0]);
/// assert_eq!(f, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
/// ```
#[must_use]
pub fn stokes_frame<T: Real>(w: [T; 3], b: [T; 3]) -> [[T; 3]; 3] {
    let b = crate::real::rescale_pow2(b);
    let d = w[0] * b[0] + w[1] * b[1] + w[2] * b[2];
    let p = [b[0] - d * w[0], b[1] - d * w[1], b[2] - d * w[2]];
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt_();
    let x = p.map(|c| c / n);
    let y = [
        w[1] * x[2] - w[2] * x[1],
        w[2] * x[0] - w[0] * x[2],
        w[0] * x[1] - w[1] * x[0],
    ];
    [x, y, w]
}

/// `M` re-expressed for new incoming and outgoing frames:
/// `change(out_old → out_new) · M · change(in_new → in_old)` (Mitsuba's
/// `rotate_mueller_basis`, with frames instead of reference vectors).
///
/// ```
/// use glam::DMat3;
/// use s2l2::mueller::{linear_polarizer, rotate_mueller_basis};
/// let m = linear_polarizer(1.0_f64);
/// let (a, b) = (DMat3::IDENTITY, DMat3::from_rotation_z(0.7));
/// // Re-expressing and expressing back is the identity; a polarizer along x̂, seen in frames
/// // turned by 90°, transmits along the new ŷ: s1 = −1 passes.
/// let back = rotate_mueller_basis(&rotate_mueller_basis(&m, a, b, a, b), b, a, b, a);
/// assert!((0..4).all(|i| (0..4).all(|j| (back[i][j] - m[i][j]).abs() < 1e-15)));
/// let q = DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2);
/// let turned = rotate_mueller_basis(&m, a, q, a, q);
/// assert!((turned[0][1] + 0.5).abs() < 1e-15);
/// ```
#[must_use]
pub fn rotate_mueller_basis<F: Frame>(
    m: &Mueller<F::Real>,
    in_old: F,
    in_new: F,
    out_old: F,
    out_new: F,
) -> Mueller<F::Real> {
    mul(
        &mul(&frame_change(out_old, out_new), m),
        &frame_change(in_new, in_old),
    )
}

/// The 12×12 S2L2 operator of a Mueller matrix from `(ω_in, F_in)` to `(ω_out, F_out)`:
/// `L r = S2L2(M · S2L2Inv(r; F_in); F_out)`, column by column. Frame-free: it
/// depends only on the physical element (see the module docs).
///
/// ```
/// use glam::DMat3;
/// use s2l2::mueller::{lift, rotate_mueller_basis, specular_reflection};
/// // Frame-free: the same element written for other frames lifts to the same operator.
/// let m = specular_reflection(0.6_f64, 1.5);
/// let (f, g) = (DMat3::from_rotation_x(0.5), DMat3::from_rotation_y(2.0));
/// let (f2, g2) = (f * DMat3::from_rotation_z(0.9), g * DMat3::from_rotation_z(-0.4));
/// let (a, b) = (lift(&m, f, g), lift(&rotate_mueller_basis(&m, f, f2, g, g2), f2, g2));
/// assert!((0..12).all(|i| (0..12).all(|j| (a[i][j] - b[i][j]).abs() < 1e-14)));
/// ```
#[must_use]
pub fn lift<F: Frame>(m: &Mueller<F::Real>, f_in: F, f_out: F) -> [[F::Real; 12]; 12] {
    let (cin, cout) = (f_in.columns(), f_out.columns());
    let mut l = [[z(); 12]; 12];
    for k in 0..12 {
        let mut e = [z(); 12];
        e[k] = one();
        let s = F::Real::decode_matrix(cin, e);
        let r = F::Real::encode_matrix(cout, apply(m, s));
        for (i, v) in r.iter().enumerate() {
            l[i][k] = *v;
        }
    }
    l
}

/// Mitsuba's `rotate_mueller_basis(M, in_forward, in_current, in_target,
/// out_forward, out_current, out_target)` with reference vectors:
/// `rotate_stokes_basis(out) · M · rotate_stokes_basis(in_forward, in_target, in_current)`.
///
/// ```
/// use glam::DMat3;
/// use s2l2::mueller::{linear_retarder, rotate_mueller_basis, rotate_mueller_basis_vectors, stokes_frame};
/// let m = linear_retarder(0.4_f64);
/// let (w, b0, b1) = ([0.0, 0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, -0.6]);
/// let a = rotate_mueller_basis_vectors(&m, w, b0, b1, w, b0, b1);
/// let (f0, f1) = (DMat3::from_cols_array_2d(&stokes_frame(w, b0)), DMat3::from_cols_array_2d(&stokes_frame(w, b1)));
/// let b = rotate_mueller_basis(&m, f0, f1, f0, f1);
/// assert!((0..4).all(|i| (0..4).all(|j| (a[i][j] - b[i][j]).abs() < 1e-15)));
/// ```
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn rotate_mueller_basis_vectors<T: Real>(
    m: &Mueller<T>,
    in_forward: [T; 3],
    in_current: [T; 3],
    in_target: [T; 3],
    out_forward: [T; 3],
    out_current: [T; 3],
    out_target: [T; 3],
) -> Mueller<T> {
    let out = rotate_stokes_basis(out_forward, out_current, out_target);
    let inn = rotate_stokes_basis(in_forward, in_target, in_current);
    mul(&mul(&out, m), &inn)
}

/// Fresnel amplitudes at a dielectric interface with real relative index `eta`
/// (transmitted over incident side when `cos_i ≥ +0`; light arriving from the
/// other side, `cos_i < 0`, swaps the media), in Mitsuba 3's convention
/// (`fresnel_polarized`): `a_s = (|c_i| − η c_t)/(|c_i| + η c_t)`,
/// `a_p = (η |c_i| − c_t)/(η |c_i| + c_t)` (so `a_p = −a_s` at normal incidence),
/// with `c_t = −i √(−c_t²)` under total internal reflection. Returns `(a_s, a_p,
/// η_it)` with `η_it` the index ratio used. Sources: Hecht, *Optics*, §4.6;
/// Mitsuba 3 `fresnel.h`.
///
/// ```
/// // Normal incidence on glass (η = 1.5): a_s = (1 − η)/(1 + η) = −0.2, a_p = −a_s.
/// let (a_s, a_p, eta, ct) = s2l2::mueller::fresnel_amplitudes(1.0_f64, 1.5);
/// assert!((a_s.re + 0.2).abs() < 1e-15 && (a_p.re - 0.2).abs() < 1e-15);
/// assert_eq!((eta, ct.re), (1.5, 1.0));
/// // From inside at 60° (beyond the critical angle 41.8°): total internal reflection, |a| = 1.
/// let (a_s, a_p, _, _) = s2l2::mueller::fresnel_amplitudes(-0.5_f64, 1.5);
/// assert!((a_s.norm() - 1.0).abs() < 1e-15 && (a_p.norm() - 1.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn fresnel_amplitudes<T: Real>(cos_i: T, eta: T) -> (Complex<T>, Complex<T>, T, Complex<T>) {
    let one = one::<T>();
    let eta_it = if cos_i.is_sign_negative_() {
        one / eta
    } else {
        eta
    };
    let eta_ti = one / eta_it;
    let ci = if cos_i.is_sign_negative_() {
        -cos_i
    } else {
        cos_i
    };
    let ct2 = one - (one - ci * ci) * eta_ti * eta_ti;
    let ct = if ct2 >= z() {
        Complex::new(ct2.sqrt_(), z())
    } else {
        Complex::new(z(), -(-ct2).sqrt_())
    };
    if eta == one {
        return (Complex::new(z(), z()), Complex::new(z(), z()), eta_it, ct);
    }
    // a_s = (c − η c_t)/(c + η c_t), a_p = (η c − c_t)/(η c + c_t), c real.
    let div = |n: Complex<T>, d: Complex<T>| {
        let q = d.re * d.re + d.im * d.im;
        Complex::new(
            (n.re * d.re + n.im * d.im) / q,
            (n.im * d.re - n.re * d.im) / q,
        )
    };
    let ect = Complex::new(eta_it * ct.re, eta_it * ct.im);
    let a_s = div(
        Complex::new(ci - ect.re, -ect.im),
        Complex::new(ci + ect.re, ect.im),
    );
    let ec = eta_it * ci;
    let a_p = div(
        Complex::new(ec - ct.re, -ct.im),
        Complex::new(ec + ct.re, ct.im),
    );
    (a_s, a_p, eta_it, ct)
}

/// The Mueller matrix of specular reflection at a dielectric (real `eta`), in the
/// frames of Mitsuba 3's `specular_reflection`: `[[A, B, 0, 0], [B, A, 0, 0],
/// [0, 0, C, S], [0, 0, −S, C]]` with `A = (|a_s|² + |a_p|²)/2`,
/// `B = (|a_s|² − |a_p|²)/2`, `C + iS = a_s conj(a_p)` (Collett, *Polarized
/// Light*, ch. 8; Mitsuba 3 `mueller.h`). `s1 = +1` is s-polarized light.
///
/// ```
/// // Normal incidence on glass: R = ((η − 1)/(η + 1))² = 0.04, no polarization change but
/// // the sign of s2, s3 (C = a_s a_p = −0.04).
/// let m = s2l2::mueller::specular_reflection(1.0_f64, 1.5);
/// assert!((m[0][0] - 0.04).abs() < 1e-15 && m[0][1].abs() < 1e-15 && (m[2][2] + 0.04).abs() < 1e-15);
/// // At Brewster's angle (tan θ = η) reflected light is fully s-polarized: m[0][0] = m[0][1].
/// let c = (1.0 / (1.0 + 1.5_f64 * 1.5)).sqrt();
/// let b = s2l2::mueller::specular_reflection(c, 1.5);
/// assert!((b[0][0] - b[0][1]).abs() < 1e-15);
/// ```
#[must_use]
pub fn specular_reflection<T: Real>(cos_i: T, eta: T) -> Mueller<T> {
    let (a_s, a_p, _, _) = fresnel_amplitudes(cos_i, eta);
    let half = T::from_f64(0.5);
    let (rs, rp) = (
        a_s.re * a_s.re + a_s.im * a_s.im,
        a_p.re * a_p.re + a_p.im * a_p.im,
    );
    let (a, b) = (half * (rs + rp), half * (rs - rp));
    // a_s · conj(a_p)
    let (c, s) = (
        a_s.re * a_p.re + a_s.im * a_p.im,
        a_s.im * a_p.re - a_s.re * a_p.im,
    );
    [
        [a, b, z(), z()],
        [b, a, z(), z()],
        [z(), z(), c, s],
        [z(), z(), -s, c],
    ]
}

/// The Mueller matrix of specular transmission through a dielectric interface
/// (real `eta`), as Mitsuba 3's `specular_transmission`:
/// `f · [[A, B, 0, 0], [B, A, 0, 0], [0, 0, C, 0], [0, 0, 0, C]]` with
/// `t_s = 1 + a_s`, `t_p = (1 + a_p)/η_it`, `A = (t_s² + t_p²)/2`,
/// `B = (t_s² − t_p²)/2`, `C = t_s t_p` and the radiance factor
/// `f = η_it c_t / |c_i|` (0 under total internal reflection or for `|c_i| ≤ 1e-8`).
///
/// ```
/// use s2l2::mueller::{specular_reflection, specular_transmission};
/// // Energy conservation for unpolarized light: R + T = 1.
/// for cos_i in [1.0_f64, 0.7, 0.2] {
///     let (r, t) = (specular_reflection(cos_i, 1.5), specular_transmission(cos_i, 1.5));
///     assert!((r[0][0] + t[0][0] - 1.0).abs() < 1e-14);
/// }
/// assert_eq!(specular_transmission(-0.5_f64, 1.5), [[0.0; 4]; 4]); // total internal reflection
/// ```
#[must_use]
pub fn specular_transmission<T: Real>(cos_i: T, eta: T) -> Mueller<T> {
    let (a_s, a_p, eta_it, ct) = fresnel_amplitudes(cos_i, eta);
    let ci = if cos_i.is_sign_negative_() {
        -cos_i
    } else {
        cos_i
    };
    let tir = ct.im != z();
    if tir || ci.to_f64() <= 1e-8 {
        return [[z(); 4]; 4];
    }
    let one = one::<T>();
    let ts = one + a_s.re;
    let tp = (one + a_p.re) / eta_it;
    let half = T::from_f64(0.5);
    let f = eta_it * ct.re / ci;
    let (a, b, c) = (
        f * half * (ts * ts + tp * tp),
        f * half * (ts * ts - tp * tp),
        f * ts * tp,
    );
    [
        [a, b, z(), z()],
        [b, a, z(), z()],
        [z(), z(), c, z()],
        [z(), z(), z(), c],
    ]
}

/// [`rotate_mueller_basis`], rejecting frames that are not rotations and new
/// frames that do not share ω̂ with the old ones.
///
/// ```
/// use glam::DMat3;
/// use s2l2::{frame::FrameError, mueller};
/// let m = mueller::linear_polarizer(1.0_f64);
/// let (f, g) = (DMat3::IDENTITY, DMat3::from_rotation_z(0.2));
/// assert!(mueller::try_rotate_mueller_basis(&m, f, g, f, g).is_ok());
/// let elsewhere = DMat3::from_rotation_x(0.2); // not at the same direction as f
/// assert_eq!(mueller::try_rotate_mueller_basis(&m, f, elsewhere, f, g), Err(FrameError::NotAligned));
/// ```
pub fn try_rotate_mueller_basis<F: Frame>(
    m: &Mueller<F::Real>,
    in_old: F,
    in_new: F,
    out_old: F,
    out_new: F,
) -> Result<Mueller<F::Real>, FrameError> {
    for (old, new) in [(in_old, in_new), (out_old, out_new)] {
        let (a, b) = (old.columns(), new.columns());
        check_frame_at(a, a[2])?;
        check_frame_at(b, a[2])?;
    }
    Ok(rotate_mueller_basis(m, in_old, in_new, out_old, out_new))
}

/// [`lift`], rejecting frames that are not rotations.
///
/// ```
/// use glam::DMat3;
/// use s2l2::{frame::FrameError, mueller};
/// let m = mueller::depolarizer(1.0_f64);
/// assert_eq!(mueller::try_lift(&m, DMat3::IDENTITY, DMat3::IDENTITY * 1.01), Err(FrameError::NotOrthonormal));
/// let l = mueller::try_lift(&m, DMat3::IDENTITY, DMat3::IDENTITY).unwrap();
/// assert!((l[0][0] - 1.0).abs() < 1e-15 && l[1][1].abs() < 1e-15);
/// ```
pub fn try_lift<F: Frame>(
    m: &Mueller<F::Real>,
    f_in: F,
    f_out: F,
) -> Result<[[F::Real; 12]; 12], FrameError> {
    check_rotation(f_in.columns())?;
    check_rotation(f_out.columns())?;
    Ok(lift(m, f_in, f_out))
}

/// Checks a Stokes-basis reference vector `b` at the unit direction `w`.
fn check_reference<T: Real>(w: [T; 3], b: [T; 3]) -> Result<(), FrameError> {
    let (w, b) = (w.map(|x| x.to_f64()), b.map(|x| x.to_f64()));
    if w.iter().chain(&b).any(|x| !x.is_finite()) {
        return Err(FrameError::NotFinite);
    }
    let tol = crate::frame::tolerance::<T>();
    if ((w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) - 1.0).abs() > tol {
        return Err(FrameError::NotUnit);
    }
    // |w × b̂| ≤ √tol: b is too close to ±ω for its projection to be accurate.
    let m = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if m == 0.0 {
        return Err(FrameError::Parallel);
    }
    let b = b.map(|x| x / m);
    let c = [
        w[1] * b[2] - w[2] * b[1],
        w[2] * b[0] - w[0] * b[2],
        w[0] * b[1] - w[1] * b[0],
    ];
    let (cc, bb) = (
        c[0] * c[0] + c[1] * c[1] + c[2] * c[2],
        b[0] * b[0] + b[1] * b[1] + b[2] * b[2],
    );
    if cc <= tol * bb {
        return Err(FrameError::Parallel);
    }
    Ok(())
}

/// [`stokes_frame`], rejecting a non-finite input ([`FrameError::NotFinite`]),
/// a non-unit `w` ([`FrameError::NotUnit`]) and a `b` within `√tolerance` rad
/// of ±ω or zero ([`FrameError::Parallel`]).
///
/// ```
/// use s2l2::{frame::FrameError, mueller};
/// assert_eq!(mueller::try_stokes_frame([0.0, 0.0, 1.0], [0.0, 0.0, 2.0]), Err(FrameError::Parallel));
/// let f = mueller::try_stokes_frame([0.0, 0.0, 1.0], [3.0, 0.0, 1.0]).unwrap();
/// assert_eq!(f[0], [1.0, 0.0, 0.0]);
/// ```
pub fn try_stokes_frame<T: Real>(w: [T; 3], b: [T; 3]) -> Result<[[T; 3]; 3], FrameError> {
    check_reference(w, b)?;
    Ok(stokes_frame(w, b))
}

/// [`rotate_stokes_basis`], rejecting the inputs [`try_stokes_frame`] rejects.
///
/// ```
/// use s2l2::{frame::FrameError, mueller};
/// let z = [0.0, 0.0, 1.0];
/// assert_eq!(mueller::try_rotate_stokes_basis(z, [1.0, 0.0, 0.0], [0.0, 0.0, -3.0]), Err(FrameError::Parallel));
/// assert_eq!(mueller::try_rotate_stokes_basis(z, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]), Ok(mueller::rotator(0.0)));
/// ```
pub fn try_rotate_stokes_basis<T: Real>(
    forward: [T; 3],
    current: [T; 3],
    target: [T; 3],
) -> Result<Mueller<T>, FrameError> {
    check_reference(forward, current)?;
    check_reference(forward, target)?;
    Ok(rotate_stokes_basis(forward, current, target))
}

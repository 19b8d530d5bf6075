//! The resampler's texels in `f32`: the mapping, frame-field and coefficient formulas it
//! evaluates per texel, written for throughput. Each one is a restatement of a reference
//! definition — [`Sampler`] (f64) for pixel ↔ direction, [`FrameField::columns`] for the
//! frames — and the tests below check it against that definition, including the singular
//! sets, where these functions fall back to the reference itself.
//!
//! - Frames come from the generator's emitted, proved `frame_*` kernels and the S2L2
//!   coefficients `c_m(F) = √(4π/5) conj(₂Y₂ₘ(F))` from its `encode_*` kernels (the same
//!   programs as [`crate::raw`], emitted here with `inline = always`).
//! - The equirectangular pixel lookup uses [`atan2`], a polynomial (`tests/reference/fit_atan.py`
//!   fits it; max error 3.1·10⁻⁷ rad with the f32 octant fix-up), instead of libm's.
//! - An equirectangular map in the θφ or φθ field has *separable* coefficients: texels of one
//!   row differ by a rotation about ẑ, `F(θ, φ + α) = R_z(α) F(θ, φ)`, and
//!   `₂Y₂ₘ(R_z(α) F) = e^{imα} ₂Y₂ₘ(F)` (Goldberg's `₂Y₂ₘ(θ, φ) ∝ e^{imφ}`), so
//!   `c_m(i, j) = e^{−imα_i} c_m(0, j)` with `α_i = 2πi/w` ([`Separable`]).

use crate::envmap::mapping::{cube_face, Mapping, Sampler, FACES};
use crate::frame_field::{cube_up, FrameField};

#[allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::neg_multiply,
    clippy::let_and_return,
    dead_code
)]
mod emitted {
    s2l2_macros::kernels!(
        precision = f32,
        encode(matrix),
        frame(theta_phi_field, phi_theta_field, perspective),
        inline = always
    );
}

/// `c_m(F)` for m = −2…2 as `[Re, Im]` pairs: the S2L2 components `r1…r10` of the Stokes
/// vector `(0, 1, 0, 0)` in `F`.
pub(super) type Coeffs = [f32; 10];

/// `|u × ω|²` below which the perspective frame is taken from [`FrameField::columns`] (which
/// projects `u × ω` onto the plane ⊥ ω): above it the emitted kernel's frame is orthonormal
/// to ~6·10⁻⁷ in f32.
const PERSPECTIVE_SAFE: f32 = 1e-2;

/// A frame field prepared for `f32` evaluation (the up vector normalized once).
#[derive(Clone, Copy, Debug)]
pub(super) struct Field {
    field: FrameField,
    kind: Kind,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    ThetaPhi,
    PhiTheta,
    Perspective([f32; 3]),
    CubeMap,
    /// Through [`crate::representation::encode_direction`] and [`FrameField::columns`].
    Reference,
}

impl Field {
    pub(super) fn new(field: FrameField) -> Self {
        let kind = match field {
            FrameField::ThetaPhi => Kind::ThetaPhi,
            FrameField::PhiTheta => Kind::PhiTheta,
            FrameField::CubeMap => Kind::CubeMap,
            FrameField::Perspective { up } => {
                let n = (up[0] * up[0] + up[1] * up[1] + up[2] * up[2]).sqrt();
                if n.is_finite() && n > 1e-150 {
                    Kind::Perspective(up.map(|c| (c / n) as f32))
                } else {
                    Kind::Reference
                }
            }
            FrameField::Geodesic | FrameField::Duff => Kind::Reference,
        };
        Self { field, kind }
    }

    /// The frame columns `[x̂, ŷ, ω]` at the unit travel direction `w`.
    #[inline(always)]
    pub(super) fn frame(&self, w: [f32; 3]) -> [[f32; 3]; 3] {
        let [x, y, _] = w;
        match self.kind {
            Kind::ThetaPhi if x * x + y * y > 1e-30 => emitted::frame_theta_phi_field(w),
            Kind::PhiTheta if x * x + y * y > 1e-30 => emitted::frame_phi_theta_field(w),
            Kind::Perspective(u) => perspective(w, u).unwrap_or_else(|| self.field.columns(w)),
            Kind::CubeMap => perspective(w, cube_up(w)).unwrap_or_else(|| self.field.columns(w)),
            _ => self.field.columns(w),
        }
    }

    /// `c_m(F(w))` at the unit travel direction `w`.
    #[inline(always)]
    pub(super) fn coeffs(&self, w: [f32; 3]) -> Coeffs {
        let r = match self.kind {
            Kind::Reference => crate::representation::encode_direction(
                glam::Vec3::from(w),
                self.field,
                [0.0, 1.0, 0.0, 0.0],
            ),
            _ => emitted::encode_matrix(self.frame(w), [0.0, 1.0, 0.0, 0.0]),
        };
        let mut c = [0.0; 10];
        c.copy_from_slice(&r[1..11]);
        c
    }
}

impl Field {
    /// `c_m` at the travel directions `−d` of lanes `0..n` of `d` (`ẑ` where a lane is not
    /// mapped) into `out[m][l]`: [`Field::coeffs`]' bits, with the perspective and cube-map
    /// fields as a branch-free lane loop (which vectorizes) and a second pass for the lanes
    /// near the singular set.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops over parallel arrays
    pub(super) fn coeffs_lanes(&self, d: &Dirs, n: usize, out: &mut [[f32; LANES]; 10]) {
        let n = n.min(LANES);
        let mut w = [[0.0f32; LANES]; 3];
        for l in 0..n {
            let ok = d.ok[l];
            w[0][l] = if ok { -d.x[l] } else { 0.0 };
            w[1][l] = if ok { -d.y[l] } else { 0.0 };
            w[2][l] = if ok { -d.z[l] } else { -1.0 };
        }
        let mut near = [true; LANES];
        #[inline(always)]
        fn lanes(
            n: usize,
            w: &[[f32; LANES]; 3],
            out: &mut [[f32; LANES]; 10],
            near: &mut [bool; LANES],
            up: impl Fn([f32; 3]) -> [f32; 3],
        ) {
            for l in 0..n {
                let wl = [w[0][l], w[1][l], w[2][l]];
                let u = up(wl);
                let r =
                    emitted::encode_matrix(emitted::frame_perspective(wl, u), [0.0, 1.0, 0.0, 0.0]);
                for m in 0..10 {
                    out[m][l] = r[m + 1];
                }
                near[l] = !safe(wl, u);
            }
        }
        match self.kind {
            Kind::Perspective(u) => lanes(n, &w, out, &mut near, |_| u),
            Kind::CubeMap => lanes(n, &w, out, &mut near, cube_up),
            _ => {}
        }
        if near[..n].contains(&true) {
            for l in 0..n {
                if near[l] {
                    let c = self.coeffs([w[0][l], w[1][l], w[2][l]]);
                    for m in 0..10 {
                        out[m][l] = c[m];
                    }
                }
            }
        }
    }
}

/// The emitted perspective frame, where `|u × ω|²` is safely away from the singular set.
#[inline(always)]
fn perspective(w: [f32; 3], u: [f32; 3]) -> Option<[[f32; 3]; 3]> {
    safe(w, u).then(|| emitted::frame_perspective(w, u))
}

/// Whether `|u × w|² > PERSPECTIVE_SAFE`, where [`perspective`] takes the emitted frame.
#[inline(always)]
fn safe(w: [f32; 3], u: [f32; 3]) -> bool {
    let c = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ];
    c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > PERSPECTIVE_SAFE
}

/// `atan2(y, x)` in `f32`: max error 3.1·10⁻⁷ rad (1.3 ulp of π) against libm's f64
/// `atan2` of the same finite inputs; `atan2(±0, ±0) = ±0`; NaN where an input is NaN or
/// both are infinite. `atan(t)` on `[0, 1]` is the odd degree-15 polynomial fitted by
/// `tests/reference/fit_atan.py`; the octant by `π/2 − a`, `π − a` and the sign of `y`.
#[inline(always)]
#[allow(clippy::excessive_precision)]
pub fn atan2(y: f32, x: f32) -> f32 {
    const C: [f32; 8] = ATAN_C;
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    let t = if hi > 0.0 { lo / hi } else { 0.0 };
    let z = t * t;
    let mut p = C[7];
    for c in C[..7].iter().rev() {
        p = p * z + c;
    }
    let mut a = p * t;
    if ay > ax {
        a = core::f32::consts::FRAC_PI_2 - a;
    }
    if x.is_sign_negative() && !(x == 0.0 && y == 0.0) {
        a = core::f32::consts::PI - a;
    }
    if t.is_nan() || x.is_nan() || y.is_nan() {
        return f32::NAN;
    }
    a.copysign(y)
}

/// The coefficients of [`atan2`]'s polynomial (`tests/reference/fit_atan.py`).
#[allow(clippy::excessive_precision)]
const ATAN_C: [f32; 8] = [
    0.999_999_335_638_273_3,
    -0.333_298_608_716_277_6,
    0.199_465_658_299_607_25,
    -0.139_086_280_365_410_35,
    0.096_421_894_114_426_13,
    -0.055_912_179_864_153_87,
    0.021_862_836_200_887_005,
    -0.004_054_529_371_171_31,
];

/// [`atan2`] for finite `y` and `x`, written with selects instead of branches (so that a
/// loop of it vectorizes): the same operations, so the same bits.
#[inline(always)]
fn atan2_finite(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let lo = if swap { ax } else { ay };
    let hi = if swap { ay } else { ax };
    let q = lo / hi;
    let t = if hi > 0.0 { q } else { 0.0 };
    let z = t * t;
    let mut p = ATAN_C[7];
    for c in ATAN_C[..7].iter().rev() {
        p = p * z + c;
    }
    let a = p * t;
    let a = if swap {
        core::f32::consts::FRAC_PI_2 - a
    } else {
        a
    };
    let turn = x.is_sign_negative() && !(x == 0.0 && y == 0.0);
    let a = if turn { core::f32::consts::PI - a } else { a };
    a.copysign(y)
}

/// [`cube_face`] of `(x, y, z)` with selects (the same comparisons: `f32 → f64` is exact).
#[inline(always)]
fn cube_face32(x: f32, y: f32, z: f32) -> u32 {
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    let zk = if z > 0.0 { 4 } else { 5 };
    let xk = if x.is_sign_negative() { 1 } else { 0 };
    let yk = if y.is_sign_negative() { 3 } else { 2 };
    let xy = if ax >= ay { xk } else { yk };
    if az >= ax && az >= ay && az > 0.0 {
        zk
    } else {
        xy
    }
}

/// `FACES32[k]` (`k ≤ 5`) with selects instead of a table read.
#[inline(always)]
fn face_basis(k: u32) -> [[f32; 3]; 3] {
    let pm = |p: bool, m: bool| {
        if p {
            1.0
        } else if m {
            -1.0
        } else {
            0.0
        }
    };
    [
        [pm(k == 0, k == 1), pm(k == 2, k == 3), pm(k == 4, k == 5)],
        [pm(k == 2, k >= 3), pm(k == 1, k == 0), 0.0],
        [0.0, pm(k == 4, k == 5), pm(k < 4, false)],
    ]
}

/// Lanes of the resampler's struct-of-arrays pipeline (one row of a block of texels).
pub(super) const LANES: usize = 32;

/// The unit viewing directions of up to [`LANES`] texels, one array per coordinate, and
/// whether each texel is mapped.
#[derive(Clone, Copy, Debug)]
pub(super) struct Dirs {
    pub(super) x: [f32; LANES],
    pub(super) y: [f32; LANES],
    pub(super) z: [f32; LANES],
    pub(super) ok: [bool; LANES],
}

impl Default for Dirs {
    fn default() -> Self {
        Self {
            x: [0.0; LANES],
            y: [0.0; LANES],
            z: [1.0; LANES],
            ok: [false; LANES],
        }
    }
}

impl Dirs {
    /// Lane `l` as a vector.
    #[inline(always)]
    pub(super) fn get(&self, l: usize) -> [f32; 3] {
        [self.x[l], self.y[l], self.z[l]]
    }
}

/// [`Lookup::pixels`]' result: the continuous image coordinates per lane and whether
/// [`Lookup::pixel`] gave some.
#[derive(Clone, Copy, Debug)]
pub(super) struct Pixels {
    pub(super) x: [f32; LANES],
    pub(super) y: [f32; LANES],
    pub(super) ok: [bool; LANES],
}

impl Default for Pixels {
    fn default() -> Self {
        Self {
            x: [0.0; LANES],
            y: [0.0; LANES],
            ok: [false; LANES],
        }
    }
}

/// The cube faces' `(forward, right, up)` in `f32` (exact: the entries are 0, ±1).
const FACES32: [[[f32; 3]; 3]; 6] = {
    let mut t = [[[0.0f32; 3]; 3]; 6];
    let mut k = 0;
    while k < 6 {
        let mut c = 0;
        while c < 3 {
            t[k][0][c] = FACES[k].f[c] as f32;
            t[k][1][c] = FACES[k].r[c] as f32;
            t[k][2][c] = FACES[k].u[c] as f32;
            c += 1;
        }
        k += 1;
    }
    t
};

/// Pixel ↔ direction of one mapping in `f32`: equirectangular and cube map written out,
/// the other mappings through their [`Sampler`] (f64).
#[derive(Clone, Copy, Debug)]
pub(super) struct Lookup {
    sampler: Sampler,
    mapping: Mapping,
    wf: f32,
    hf: f32,
}

impl Lookup {
    pub(super) fn new(mapping: Mapping, w: usize, h: usize) -> Self {
        Self {
            sampler: Sampler::new(mapping, w, h),
            mapping,
            wf: w as f32,
            hf: h as f32,
        }
    }

    /// The f64 sampler of the map (used where a fast path is not worth it).
    pub(super) fn sampler(&self) -> &Sampler {
        &self.sampler
    }

    /// The continuous image coordinates of the unit viewing direction `d`
    /// ([`Sampler::pixel`]).
    #[inline(always)]
    pub(super) fn pixel(&self, d: [f32; 3]) -> Option<[f32; 2]> {
        let [x, y, z] = d;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return None;
        }
        match self.mapping {
            Mapping::Equirect => {
                use core::f32::consts::{PI, TAU};
                let rho = (x * x + y * y).sqrt();
                let theta = atan2(rho, z);
                let mut phi = if rho > 0.0 { atan2(y, x) } else { 0.0 };
                if phi < 0.0 {
                    phi += TAU;
                }
                let mut px = phi * (self.wf / TAU);
                if px >= self.wf {
                    px = 0.0;
                }
                Some([px, theta * (self.hf / PI)])
            }
            Mapping::CubeMap => {
                let k = cube_face(d);
                let [bf, br, bu] = FACES32[k];
                let dot = |v: [f32; 3]| x * v[0] + y * v[1] + z * v[2];
                let f = dot(bf);
                let a = (dot(br) / f).clamp(-1.0, 1.0);
                let v = (dot(bu) / f).clamp(-1.0, 1.0);
                let n = self.hf;
                let px = ((k as f32 + (a + 1.0) * 0.5) * n)
                    .min((k as f32 + 1.0) * n * (1.0 - f32::EPSILON));
                Some([px, (1.0 - v) * 0.5 * n])
            }
            _ => self
                .sampler
                .pixel([f64::from(x), f64::from(y), f64::from(z)])
                .map(|p| [p[0] as f32, p[1] as f32]),
        }
    }

    /// [`Lookup::pixel`] of lanes `0..n` of `d` (unmapped lanes give none), bit for bit:
    /// the equirectangular and cube-map lookups as branch-free lane loops.
    #[inline(always)]
    pub(super) fn pixels(&self, d: &Dirs, n: usize, out: &mut Pixels) {
        let n = n.min(LANES);
        for l in 0..n {
            let (x, y, z) = (d.x[l], d.y[l], d.z[l]);
            out.ok[l] = d.ok[l] && x.is_finite() && y.is_finite() && z.is_finite();
        }
        match self.mapping {
            Mapping::Equirect => {
                use core::f32::consts::{PI, TAU};
                let (sx, sy) = (self.wf / TAU, self.hf / PI);
                for l in 0..n {
                    let (x, y, z) = (d.x[l], d.y[l], d.z[l]);
                    let rho = (x * x + y * y).sqrt();
                    let theta = atan2_finite(rho, z);
                    let a = atan2_finite(y, x);
                    let phi = if rho > 0.0 { a } else { 0.0 };
                    let phi = if phi < 0.0 { phi + TAU } else { phi };
                    let px = phi * sx;
                    out.x[l] = if px >= self.wf { 0.0 } else { px };
                    out.y[l] = theta * sy;
                }
            }
            Mapping::CubeMap => {
                let nf = self.hf;
                for l in 0..n {
                    let (x, y, z) = (d.x[l], d.y[l], d.z[l]);
                    let k = cube_face32(x, y, z);
                    let [bf, br, bu] = face_basis(k);
                    let dot = |v: [f32; 3]| x * v[0] + y * v[1] + z * v[2];
                    let f = dot(bf);
                    let a = (dot(br) / f).clamp(-1.0, 1.0);
                    let v = (dot(bu) / f).clamp(-1.0, 1.0);
                    let kf = k as f32;
                    out.x[l] =
                        ((kf + (a + 1.0) * 0.5) * nf).min((kf + 1.0) * nf * (1.0 - f32::EPSILON));
                    out.y[l] = (1.0 - v) * 0.5 * nf;
                }
            }
            _ => {
                for l in 0..n {
                    let p = if out.ok[l] {
                        self.pixel(d.get(l))
                    } else {
                        None
                    };
                    out.ok[l] = p.is_some();
                    [out.x[l], out.y[l]] = p.unwrap_or([0.0; 2]);
                }
            }
        }
    }

    /// The viewing direction at the centre of pixel `(i, j)` ([`Sampler::direction`]);
    /// `cols` are [`columns`] of this map (used by the equirectangular mapping).
    #[inline(always)]
    pub(super) fn texel(
        &self,
        i: usize,
        j: usize,
        row: &Row,
        cols: &[[f32; 2]],
    ) -> Option<[f32; 3]> {
        match self.mapping {
            Mapping::Equirect => {
                let [sp, cp] = cols[i];
                Some([row.st * cp, row.st * sp, row.ct])
            }
            Mapping::CubeMap => {
                let n = self.hf;
                let k = (i as f32 / n) as usize;
                let k = k.min(5);
                let [bf, br, bu] = FACES32[k];
                let a = 2.0 * (i as f32 + 0.5 - k as f32 * n) / n - 1.0;
                let v = 1.0 - 2.0 * (j as f32 + 0.5) / n;
                let p = [
                    bf[0] + a * br[0] + v * bu[0],
                    bf[1] + a * br[1] + v * bu[1],
                    bf[2] + a * br[2] + v * bu[2],
                ];
                let inv = 1.0 / (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                Some(p.map(|c| c * inv))
            }
            _ => self
                .sampler
                .direction(i as f64 + 0.5, j as f64 + 0.5)
                .map(|d| d.map(|c| c as f32)),
        }
    }
}

/// Per-row constants of an equirectangular map: `(sin θ, cos θ)` of the row's centre.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Row {
    st: f32,
    ct: f32,
}

impl Row {
    /// Row `j` of a map `h` texels high.
    pub(super) fn new(j: usize, h: usize) -> Self {
        let (st, ct) = (core::f64::consts::PI * (j as f64 + 0.5) / h as f64).sin_cos();
        Self {
            st: st as f32,
            ct: ct as f32,
        }
    }
}

/// `(sin φ, cos φ)` of the pixel-centre columns of a `w`-wide equirectangular map (nothing
/// for other mappings).
pub(super) fn columns(mapping: Mapping, w: usize) -> Vec<[f32; 2]> {
    if mapping != Mapping::Equirect {
        return Vec::new();
    }
    (0..w)
        .map(|i| {
            let (s, c) = (core::f64::consts::TAU * (i as f64 + 0.5) / w as f64).sin_cos();
            [s as f32, c as f32]
        })
        .collect()
}

/// The separable coefficients of an equirectangular map in the θφ or φθ field (module
/// docs): per column, `e^{−iα_i}` and `e^{−2iα_i}`.
#[derive(Clone, Debug)]
pub(super) struct Separable {
    phases: Vec<[f32; 4]>,
}

impl Separable {
    /// For a `w`-wide map in `mapping` with `field`, where the coefficients separate.
    pub(super) fn new(mapping: Mapping, field: FrameField, w: usize) -> Option<Self> {
        let separable = matches!(field, FrameField::ThetaPhi | FrameField::PhiTheta);
        (mapping == Mapping::Equirect && separable).then(|| Self {
            phases: (0..w)
                .map(|i| {
                    let a = core::f64::consts::TAU * i as f64 / w as f64;
                    let (s1, c1) = a.sin_cos();
                    let (s2, c2) = (2.0 * a).sin_cos();
                    [c1 as f32, -s1 as f32, c2 as f32, -s2 as f32]
                })
                .collect(),
        })
    }

    /// `c_m(i, j)` from `base = c_m(0, j)`.
    #[inline(always)]
    pub(super) fn at(&self, i: usize, base: &Coeffs) -> Coeffs {
        rotate(base, *self.phase(i))
    }

    /// Column `i`'s phases `(cos α, −sin α, cos 2α, −sin 2α)`, `α = 2πi/w`.
    #[inline(always)]
    pub(super) fn phase(&self, i: usize) -> &[f32; 4] {
        &self.phases[i]
    }

    /// Every column's [`Separable::phase`], `w` of them.
    #[inline(always)]
    pub(super) fn phases(&self) -> &[[f32; 4]] {
        &self.phases
    }
}

/// `c_m(i, j)` from `base = c_m(0, j)` and column `i`'s [`Separable::phase`] (the one
/// formula of [`Separable::at`] and the resampler's lane loops).
#[inline(always)]
pub(super) fn rotate(base: &Coeffs, phase: [f32; 4]) -> Coeffs {
    let [c1, s1, c2, s2] = phase;
    let mul = |re: f32, im: f32, pr: f32, pi: f32| [re * pr - im * pi, re * pi + im * pr];
    // m = −2, −1 take the conjugate phases e^{+2iα}, e^{+iα}; m = 0 is unchanged.
    let m2 = mul(base[0], base[1], c2, -s2);
    let m1 = mul(base[2], base[3], c1, -s1);
    let p1 = mul(base[6], base[7], c1, s1);
    let p2 = mul(base[8], base[9], c2, s2);
    [
        m2[0], m2[1], m1[0], m1[1], base[4], base[5], p1[0], p1[1], p2[0], p2[1],
    ]
}

/// The texels of one map, row by row: their viewing directions and the `c_m` of the map's
/// field there (separable maps rotate the coefficients of the row's first texel).
#[derive(Clone, Debug)]
pub(super) struct Texels {
    lookup: Lookup,
    field: Field,
    sep: Option<Separable>,
    cols: Vec<[f32; 2]>,
    h: usize,
}

/// What [`Texels`] computes once per row.
#[derive(Clone, Copy, Debug)]
pub(super) struct RowStart {
    /// The row.
    pub(super) j: usize,
    row: Row,
    base: Option<Coeffs>,
}

impl Texels {
    /// The texels of a `w × h` map in `mapping` with `field`.
    pub(super) fn new(mapping: Mapping, field: FrameField, w: usize, h: usize) -> Self {
        Self {
            lookup: Lookup::new(mapping, w, h),
            field: Field::new(field),
            sep: Separable::new(mapping, field, w),
            cols: columns(mapping, w),
            h,
        }
    }

    /// The map's pixel ↔ direction lookup.
    pub(super) fn lookup(&self) -> &Lookup {
        &self.lookup
    }

    /// The separable rotation of the coefficients, where the map has one.
    pub(super) fn separable(&self) -> Option<&Separable> {
        self.sep.as_ref()
    }

    /// `c_m` at texel 0 of row `j` (zero where unmapped).
    pub(super) fn row_base(&self, j: usize) -> Coeffs {
        let row = Row::new(j, self.h);
        self.lookup
            .texel(0, j, &row, &self.cols)
            .map_or([0.0; 10], |d0| self.field.coeffs(neg(d0)))
    }

    /// The field, prepared.
    pub(super) fn field(&self) -> &Field {
        &self.field
    }

    /// Row `j`'s constants (`coeffs`: whether [`Texels::coeffs`] will be asked).
    pub(super) fn row(&self, j: usize, coeffs: bool) -> RowStart {
        RowStart {
            j,
            row: Row::new(j, self.h),
            base: (coeffs && self.sep.is_some()).then(|| self.row_base(j)),
        }
    }

    /// The viewing direction of texel `i` of the row.
    #[inline(always)]
    pub(super) fn direction(&self, r: &RowStart, i: usize) -> Option<[f32; 3]> {
        self.lookup.texel(i, r.j, &r.row, &self.cols)
    }

    /// [`Texels::direction`] of texels `i0 + l` of the row for lanes `l < n` into `out`, bit
    /// for bit: the equirectangular and cube-map texels as branch-free lane loops.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops over parallel arrays
    pub(super) fn directions(&self, r: &RowStart, i0: usize, n: usize, out: &mut Dirs) {
        let n = n.min(LANES);
        match self.lookup.mapping {
            Mapping::Equirect => {
                let cols = &self.cols[i0..i0 + n];
                let (st, ct) = (r.row.st, r.row.ct);
                for l in 0..n {
                    let [sp, cp] = cols[l];
                    out.x[l] = st * cp;
                    out.y[l] = st * sp;
                    out.z[l] = ct;
                    out.ok[l] = true;
                }
            }
            Mapping::CubeMap if i0 + n < 1 << 24 && r.j < 1 << 24 => {
                let nf = self.lookup.hf;
                let v = 1.0 - 2.0 * (r.j as f32 + 0.5) / nf;
                for l in 0..n {
                    let i = (i0 + l) as i32 as f32;
                    let q = i / nf;
                    // SAFETY: 0 ≤ i / nf < 2²⁴ (the guard above), so it truncates to a `u32`
                    // (as `as` would: without the saturating conversion, which vectorizes).
                    let k = unsafe { q.to_int_unchecked::<u32>() }.min(5);
                    let [bf, br, bu] = face_basis(k);
                    let a = 2.0 * (i + 0.5 - k as f32 * nf) / nf - 1.0;
                    let p = [
                        bf[0] + a * br[0] + v * bu[0],
                        bf[1] + a * br[1] + v * bu[1],
                        bf[2] + a * br[2] + v * bu[2],
                    ];
                    let inv = 1.0 / (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                    out.x[l] = p[0] * inv;
                    out.y[l] = p[1] * inv;
                    out.z[l] = p[2] * inv;
                    out.ok[l] = true;
                }
            }
            _ => {
                for l in 0..n {
                    let d = self.direction(r, i0 + l);
                    out.ok[l] = d.is_some();
                    [out.x[l], out.y[l], out.z[l]] = d.unwrap_or([0.0, 0.0, 1.0]);
                }
            }
        }
    }

    /// [`Texels::coeffs`] of texels `i0 + l` of the row for the mapped lanes `l < n` of `d`
    /// into `out`, one array per component (`out[m][l]`), bit for bit: rotated row
    /// coefficients for a separable map, else [`Field::coeffs_lanes`].
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops over parallel arrays
    pub(super) fn coeffs_lanes(
        &self,
        r: &RowStart,
        i0: usize,
        n: usize,
        d: &Dirs,
        out: &mut [[f32; LANES]; 10],
    ) {
        let n = n.min(LANES);
        if let (Some(sep), Some(base)) = (&self.sep, &r.base) {
            let phases = &sep.phases[i0..i0 + n];
            for l in 0..n {
                let c = rotate(base, phases[l]);
                for m in 0..10 {
                    out[m][l] = c[m];
                }
            }
            return;
        }
        self.field.coeffs_lanes(d, n, out);
    }

    /// `c_m` of the field at texel `i` of the row, whose viewing direction is `d`.
    #[inline(always)]
    pub(super) fn coeffs(&self, r: &RowStart, i: usize, d: [f32; 3]) -> Coeffs {
        match (&self.sep, &r.base) {
            (Some(sep), Some(base)) => sep.at(i, base),
            _ => self.field.coeffs(neg(d)),
        }
    }
}

/// The travel direction `−d` of a viewing direction `d`.
#[inline(always)]
pub(super) fn neg(d: [f32; 3]) -> [f32; 3] {
    [-d[0], -d[1], -d[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::envmap::mapping::travel;

    fn directions() -> Vec<[f64; 3]> {
        let mut v = vec![
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [1e-8, 0.0, 1.0],
            [0.0, -1e-8, -1.0],
            [0.0, 0.0, -0.0],
        ];
        let s = 0.5f64.sqrt();
        v.extend([[s, 0.0, s], [0.0, s, s], [-s, 0.0, -s], [0.5, 0.5, s]]);
        for k in 0..400 {
            // A Fibonacci lattice.
            let z = 1.0 - (k as f64 + 0.5) / 200.0;
            let r = (1.0 - z * z).sqrt();
            let p = 2.399_963_229_728_653 * k as f64;
            v.push([r * p.cos(), r * p.sin(), z]);
        }
        v
    }

    fn fields() -> Vec<FrameField> {
        vec![
            FrameField::ThetaPhi,
            FrameField::PhiTheta,
            FrameField::Geodesic,
            FrameField::Duff,
            FrameField::CubeMap,
            FrameField::Perspective {
                up: [0.0, 0.0, 1.0],
            },
            FrameField::Perspective {
                up: [3.0, -1.0, 0.5],
            },
            FrameField::Perspective {
                up: [0.0, 0.0, 0.0],
            },
        ]
    }

    #[test]
    fn frames_and_coefficients_match_the_frame_fields() {
        for field in fields() {
            let f = Field::new(field);
            for d in directions() {
                let w = d.map(|c| c as f32);
                let (a, b) = (f.frame(w), field.columns(w));
                for c in 0..3 {
                    for r in 0..3 {
                        assert!(
                            (a[c][r] - b[c][r]).abs() < 1e-6,
                            "{field:?} {d:?}: {a:?} {b:?}"
                        );
                    }
                }
                let c = f.coeffs(w);
                let r = crate::representation::encode_direction(
                    glam::DVec3::from(d),
                    field,
                    [0.0, 1.0, 0.0, 0.0],
                );
                for k in 0..10 {
                    assert!((f64::from(c[k]) - r[k + 1]).abs() < 1e-6, "{field:?} {d:?}");
                }
            }
        }
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn lane_coefficients_equal_the_per_texel_ones() {
        for field in fields() {
            let f = Field::new(field);
            let ws: Vec<[f32; 3]> = directions().iter().map(|d| d.map(|c| c as f32)).collect();
            for chunk in ws.chunks(LANES) {
                // Viewing directions −w; the last lane unmapped (its travel direction ẑ).
                let mut d = Dirs::default();
                for (l, w) in chunk.iter().enumerate() {
                    [d.x[l], d.y[l], d.z[l]] = neg(*w);
                    d.ok[l] = l + 1 < LANES;
                }
                let mut out = [[0.0f32; LANES]; 10];
                f.coeffs_lanes(&d, chunk.len(), &mut out);
                for (l, w) in chunk.iter().enumerate() {
                    let want = f.coeffs(if d.ok[l] { *w } else { [0.0, 0.0, -1.0] });
                    let got: Coeffs = core::array::from_fn(|m| out[m][l]);
                    assert_eq!(
                        got.map(f32::to_bits),
                        want.map(f32::to_bits),
                        "{field:?} {w:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn atan2_is_within_its_bound() {
        use s2l2_codegen::accuracy::{err, worst};
        let mut max = 0.0f64;
        for k in 0..200_001 {
            let a = -3.2 + 6.4 * k as f64 / 200_000.0;
            for r in [1e-30f32, 1e-3, 1.0, 7.5, 3e30] {
                let (y, x) = ((a.sin() as f32) * r, (a.cos() as f32) * r);
                let e = err(
                    f64::from(atan2(y, x)),
                    f64::from(y).atan2(f64::from(x)),
                    1.0,
                );
                max = worst(max, e);
            }
        }
        assert!(max < 3.5e-7, "{max}");
        // ±0 / ±0 is ±0 (libm's gives ±π for x = −0); the resampler never asks for it.
        for (y, x) in [(0.0f32, 0.0f32), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
            let a = atan2(y, x);
            assert!(
                a == 0.0 && a.is_sign_negative() == y.is_sign_negative(),
                "{y} {x}"
            );
        }
        assert_eq!(atan2(1.0, 0.0), core::f32::consts::FRAC_PI_2);
        assert!((atan2(0.0, -1.0) - core::f32::consts::PI).abs() < 1e-7);
        assert!(atan2(f32::NAN, 1.0).is_nan() && atan2(1.0, f32::NAN).is_nan());
        assert!(atan2(f32::INFINITY, f32::INFINITY).is_nan());
    }

    #[test]
    fn lookups_match_the_samplers() {
        let maps = [
            (Mapping::Equirect, 64, 32),
            (Mapping::CubeMap, 96, 16),
            (Mapping::Octahedral, 20, 20),
        ];
        for (m, w, h) in maps {
            let (l, s) = (Lookup::new(m, w, h), Sampler::new(m, w, h));
            let cols = columns(m, w);
            for j in 0..h {
                let row = Row::new(j, h);
                for i in 0..w {
                    let a = l.texel(i, j, &row, &cols).unwrap();
                    let b = s.direction(i as f64 + 0.5, j as f64 + 0.5).unwrap();
                    for c in 0..3 {
                        assert!((f64::from(a[c]) - b[c]).abs() < 1e-6, "{m:?} {i} {j}");
                    }
                }
            }
            for d in directions() {
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if n == 0.0 {
                    continue;
                }
                let d = d.map(|c| c / n);
                let (a, b) = (l.pixel(d.map(|c| c as f32)), s.pixel(d));
                let (Some(a), Some(b)) = (a, b) else {
                    assert!(a.is_none() && b.is_none(), "{m:?} {d:?}");
                    continue;
                };
                // The seam: x = 0 and x = w are the same meridian.
                let dx = (f64::from(a[0]) - b[0]).abs();
                let dx = dx.min((dx - w as f64).abs());
                assert!(
                    dx < 1e-4 && (f64::from(a[1]) - b[1]).abs() < 1e-4,
                    "{m:?} {d:?}: {a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn select_forms_give_the_same_bits() {
        for k in 0..6u32 {
            let (a, b) = (face_basis(k), FACES32[k as usize]);
            for v in 0..3 {
                assert_eq!(a[v].map(f32::to_bits), b[v].map(f32::to_bits), "{k} {v}");
            }
        }
        let mut vals = vec![0.0f32, -0.0, 1.0, -1.0, 1e-30, -1e-30, 3e30, 0.5, -0.25];
        vals.extend((0..60).map(|k| ((k as f32) * 0.37).sin() * 2.0));
        for &y in &vals {
            for &x in &vals {
                assert_eq!(
                    atan2_finite(y, x).to_bits(),
                    atan2(y, x).to_bits(),
                    "{y} {x}"
                );
                for &z in &vals[..12] {
                    assert_eq!(
                        cube_face32(x, y, z) as usize,
                        cube_face([x, y, z]),
                        "{x} {y} {z}"
                    );
                }
            }
        }
    }

    /// The lane loops of the pipeline give the per-texel functions' bits.
    #[test]
    #[allow(clippy::needless_range_loop)]
    fn lanes_equal_the_per_texel_functions() {
        let maps = [
            (Mapping::Equirect, FrameField::ThetaPhi, 64, 32),
            (Mapping::Equirect, FrameField::Duff, 40, 20),
            (Mapping::CubeMap, FrameField::CubeMap, 96, 16),
            (Mapping::CubeMap, FrameField::ThetaPhi, 42, 7),
            (Mapping::Octahedral, FrameField::Geodesic, 20, 20),
            (Mapping::MirrorBall, FrameField::Geodesic, 20, 20),
        ];
        let bits = |v: Option<[f32; 3]>| v.map(|d| d.map(f32::to_bits));
        for (m, field, w, h) in maps {
            let t = Texels::new(m, field, w, h);
            let mut d = Dirs::default();
            let mut p = Pixels::default();
            let mut ct = [[0.0; LANES]; 10];
            for j in 0..h {
                let r = t.row(j, true);
                for i0 in (0..w).step_by(LANES) {
                    let n = (w - i0).min(LANES);
                    t.directions(&r, i0, n, &mut d);
                    t.coeffs_lanes(&r, i0, n, &d, &mut ct);
                    for l in 0..n {
                        let want = t.direction(&r, i0 + l);
                        assert_eq!(bits(d.ok[l].then(|| d.get(l))), bits(want), "{m:?} {j}");
                        if let Some(dd) = want {
                            let c = t.coeffs(&r, i0 + l, dd);
                            let got: [f32; 10] = core::array::from_fn(|m| ct[m][l]);
                            assert_eq!(got.map(f32::to_bits), c.map(f32::to_bits));
                        }
                    }
                    // Source lookups of the same directions, turned so that they fall
                    // between texels, onto seams and edges.
                    for (src, sw, sh) in [
                        (Mapping::Equirect, 50, 25),
                        (Mapping::CubeMap, 60, 10),
                        (Mapping::Octahedral, 16, 16),
                    ] {
                        let l32 = Lookup::new(src, sw, sh);
                        let mut e = d;
                        for l in 0..n {
                            let [x, y, z] = d.get(l);
                            [e.x[l], e.y[l], e.z[l]] = [0.8 * x - 0.6 * z, y, 0.6 * x + 0.8 * z];
                        }
                        l32.pixels(&e, n, &mut p);
                        for l in 0..n {
                            let want = if e.ok[l] { l32.pixel(e.get(l)) } else { None };
                            let got = p.ok[l].then(|| [p.x[l], p.y[l]]);
                            let b2 = |v: Option<[f32; 2]>| v.map(|q| q.map(f32::to_bits));
                            assert_eq!(b2(got), b2(want), "{src:?} {:?}", e.get(l));
                        }
                    }
                }
            }
        }
        // Non-finite directions have no pixel.
        let mut d = Dirs::default();
        d.ok[0] = true;
        d.x[0] = f32::NAN;
        d.ok[1] = true;
        d.z[1] = f32::INFINITY;
        let mut p = Pixels::default();
        for m in [Mapping::Equirect, Mapping::CubeMap] {
            Lookup::new(m, 60, 10).pixels(&d, 2, &mut p);
            assert!(!p.ok[0] && !p.ok[1]);
        }
    }

    #[test]
    fn equirect_coefficients_separate() {
        for field in [FrameField::ThetaPhi, FrameField::PhiTheta] {
            let (w, h) = (36, 18);
            let sep = Separable::new(Mapping::Equirect, field, w).unwrap();
            let f = Field::new(field);
            for j in 0..h {
                let d0 = Sampler::new(Mapping::Equirect, w, h)
                    .direction(0.5, j as f64 + 0.5)
                    .unwrap();
                let base = f.coeffs(travel(d0).map(|c| c as f32));
                for i in 0..w {
                    let d = Mapping::Equirect.texel_direction(w, h, i, j).unwrap();
                    let want = crate::representation::encode_direction(
                        glam::DVec3::from(travel(d)),
                        field,
                        [0.0, 1.0, 0.0, 0.0],
                    );
                    let got = sep.at(i, &base);
                    for k in 0..10 {
                        assert!(
                            (f64::from(got[k]) - want[k + 1]).abs() < 1e-6,
                            "{field:?} {i} {j} {k}"
                        );
                    }
                }
            }
        }
        assert!(Separable::new(Mapping::CubeMap, FrameField::ThetaPhi, 6).is_none());
        assert!(Separable::new(Mapping::Equirect, FrameField::Duff, 6).is_none());
    }
}

//! Spherical mappings: image pixel ↔ **viewing direction**, and the standard frame field of
//! each mapping (Appendix E).
//!
//! # Coordinates
//!
//! An image is `w × h` pixels; continuous image coordinates `(x, y)` run over `[0, w] × [0, h]`
//! with `y` down from the top row, and pixel `(i, j)` is the square `[i, i+1] × [j, j+1]` with
//! its **centre at `(i + 0.5, j + 0.5)`**. [`Mapping::direction`] maps continuous coordinates to
//! a unit direction, [`Mapping::pixel`] maps a unit direction back.
//!
//! # Viewing direction versus direction of travel
//!
//! A mapping indexes texels by the **viewing direction** `d`: the texel at `d` holds the light
//! that arrives from `d` (as an environment map or a camera ray looking along `d`). That light
//! travels along `ω = −d`, and the third axis of its Stokes frame is ω (docs/conventions.md,
//! as in Mitsuba 3). So the frame of the texel at `d` is `field.columns(−d)`; this conversion
//! happens in one place, [`travel`] (used by [`MapSpec::frame`]).
//!
//! # The mappings (all directions in the global frame, ẑ up)
//!
//! | mapping | size | pixel ↔ direction | standard field | field singular set in the image |
//! |---|---|---|---|---|
//! | [`Mapping::Equirect`] | any (2:1 usual) | φ = 2π x / w, θ = π y / h, `d = (sin θ cos φ, sin θ sin φ, cos θ)` (φ grows to the right, row 0 is +z) | θφ (or φθ) | top and bottom rows (poles) |
//! | [`Mapping::Perspective`] | any | Mitsuba 3's `perspective` sensor with `look_at` (fov along x, aspect `w/h`) | Mitsuba-perspective with the camera's up (Eq. 33) | none in the image (±up lie outside for fov < 180°) |
//! | [`Mapping::CubeMap`] | `6n × n` | a strip of six 90° perspective faces, see below | cube-map field (Eq. 34) | the edges of the ±z faces |
//! | [`Mapping::Cross`] | `4n × 3n` | polarsh's cross of the same six faces, see below | cube-map field (Eq. 34) | the edges of the ±z faces |
//! | [`Mapping::MirrorBall`] | any, disc inscribed | a chrome ball photographed by an orthographic camera looking along +ẑ with up +ŷ: centre `d = −ẑ`, rim `d = +ẑ` | geodesic (Eq. 35) | the rim (ω = −ẑ ⇔ d = +ẑ) |
//! | [`Mapping::Octahedral`] | any | Cigolle et al.'s octahedral encoding of `(d_x, d_y, −d_z)`: centre `d = −ẑ`, the four corners `d = +ẑ`, right +x, up +y | geodesic | the corners |
//! | [`Mapping::Hemispheres`] | `2n × n` | two orthographic discs: left `d_z ≥ 0` seen from +z (right +x, up +y), right `d_z < 0` seen from −z (right +x, up −y) | Duff (Eq. 36) | the discs' rims (equator) |
//!
//! The mirror ball and the octahedral map put `d = +ẑ` (where the geodesic field of the travel
//! direction `ω = −d` is singular) on the image boundary, as Appendix E asks.
//!
//! ## Cube map faces
//!
//! Face `k` occupies columns `[k n, (k+1) n)`, in the order **+x, −x, +y, −y, +z, −z** (OpenGL's
//! face order). Each face is the image of a Mitsuba 3 `perspective` camera at the origin with
//! fov 90° and `(forward, up)` = (+x, +z), (−x, +z), (+y, +z), (−y, +z), (+z, +ŷ), (−z, −ŷ).
//! Why: with these up vectors each face's Mitsuba-perspective frame field is exactly Eq. 34's
//! cube-map field of the travel direction (the field's "top face" ω_z > 0 is the viewing face
//! −z, with `u = −ŷ`), so six Mitsuba renders with these cameras, concatenated, are a cube map
//! in its standard field. A direction belongs to the face of its largest |component|; ties go
//! to the ±z faces first (as [`FrameField::CubeMap`]), then to ±x.
//!
//! ## The cross (polarsh's layout)
//!
//! A `4n × 3n` image of `n × n` blocks, as polarsh (`envmap_stack`, `SphereGridCube`) reads
//! and writes cube maps: +z in the top row above +y; −x, +y, +x, −y left to right in the
//! middle row; −z in the bottom row below +y; the other six blocks map to no direction. The
//! side faces are the strip's faces; the ±z faces are the strip's turned by 180°: (forward,
//! up) = (+z, −ŷ) and (−z, +ŷ), both with right +x̂, so that each face is continuous with
//! +y across their shared edge. polarsh's frame field is Eq. 34 with the opposite up on the
//! ±z faces (`vec2Fcube`: up +ŷ where ω_z is largest), which turns x̂ and ŷ by 180°: the
//! same Stokes vectors, so the cross's standard field is [`FrameField::CubeMap`] and a
//! cross and a strip of the same light hold the same numbers, texel for texel (moved, and
//! on the ±z faces turned by 180°). `tests/data/polarsh/` checks this against polarsh's own
//! code.
//!
//! ```
//! use s2l2::envmap::mapping::Mapping;
//! // Every texel centre in the mapped region maps to a direction and back to itself.
//! for (m, w, h) in [(Mapping::Equirect, 16, 8), (Mapping::CubeMap, 24, 4),
//!     (Mapping::Cross, 16, 12), (Mapping::MirrorBall, 8, 8), (Mapping::Octahedral, 8, 8),
//!     (Mapping::Hemispheres, 16, 8)] {
//!     for (i, j) in (0..w).flat_map(|i| (0..h).map(move |j| (i, j))) {
//!         let Some(d) = m.texel_direction(w, h, i, j) else { continue };
//!         let [x, y] = m.pixel(w, h, d).unwrap();
//!         assert!((x - i as f64 - 0.5).abs() < 1e-12 && (y - j as f64 - 0.5).abs() < 1e-12);
//!     }
//! }
//! ```

use core::fmt;

use crate::frame_field::{cross, dot, FrameField};
use crate::real::rescale_pow2;

mod cube;
mod spec;
pub(in crate::envmap) use cube::FACES;
pub use cube::{cube_face, cube_face_up};
pub use spec::MapSpec;

/// A unit direction (f64).
///
/// ```
/// use s2l2::envmap::mapping::{Dir, Mapping};
/// // The top edge of an equirectangular map looks at +ẑ; every direction is unit.
/// let d: Dir = Mapping::Equirect.direction(8, 4, 3.0, 0.0).unwrap();
/// assert_eq!(d, [0.0, 0.0, 1.0]);
/// let e: Dir = Mapping::Octahedral.direction(8, 8, 1.3, 2.9).unwrap();
/// assert!((e.iter().map(|c| c * c).sum::<f64>() - 1.0).abs() < 1e-15);
/// ```
pub type Dir = [f64; 3];

/// The direction of travel `ω = −d` of the light seen along the viewing direction `d`: the
/// one place where mappings (indexed by `d`) meet frame fields (evaluated at ω).
///
/// ```
/// use s2l2::envmap::mapping::{travel, MapSpec, Mapping};
/// let d = [0.6, 0.0, 0.8];
/// assert_eq!(travel(d), [-0.6, 0.0, -0.8]);
/// // The third axis of a texel's Stokes frame is the travel direction, not d.
/// assert_eq!(MapSpec::standard(Mapping::Octahedral).frame(d)[2], travel(d));
/// ```
#[inline]
#[must_use]
pub fn travel(d: Dir) -> Dir {
    [-d[0], -d[1], -d[2]]
}

/// A perspective camera at the origin: Mitsuba 3's `perspective` sensor with
/// `to_world = look_at(0, forward, up)`, `fov_axis = x`; the aspect ratio is the image's
/// `w / h`, as Mitsuba's film.
///
/// ```
/// use s2l2::envmap::mapping::{Camera, Mapping};
/// // Looking along +x̂ with +ẑ up: the image's right is forward × up = −ŷ.
/// let cam = Camera { forward: [1.0, 0.0, 0.0], up: [0.0, 0.0, 1.0], fov_deg: 90.0 };
/// let m = Mapping::Perspective(cam);
/// assert_eq!(m.direction(4, 2, 2.0, 1.0), Some([1.0, 0.0, 0.0])); // the centre
/// let r = m.direction(4, 2, 4.0, 1.0).unwrap(); // the right edge, 45° off
/// let s = 0.5_f64.sqrt();
/// assert!((r[0] - s).abs() < 1e-15 && (r[1] + s).abs() < 1e-15 && r[2] == 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Camera {
    /// The viewing direction of the image centre (need not be unit).
    pub forward: Dir,
    /// The up vector (need not be unit or orthogonal to `forward`).
    pub up: Dir,
    /// Horizontal field of view in degrees, in (0, 180).
    pub fov_deg: f64,
}

/// The camera's orthonormal basis `(forward, right, up′)`, `right = forward × up` and
/// `up′ = right × forward` (Mitsuba's `look_at`: its camera +x is `−right`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Basis {
    pub(super) f: Dir,
    pub(super) r: Dir,
    pub(super) u: Dir,
}

fn normalize(a: Dir) -> Dir {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

impl Camera {
    fn basis(&self) -> Basis {
        let f = normalize(self.forward);
        let r = normalize(cross(f, self.up));
        let u = cross(r, f);
        Basis { f, r, u }
    }

    /// The camera's orthonormal up vector `up′` (the y axis of Mitsuba's camera; the up
    /// vector of its Stokes frames).
    ///
    /// ```
    /// use s2l2::envmap::mapping::Camera;
    /// // An up vector tilted towards forward is made orthogonal to it.
    /// let cam = Camera { forward: [1.0, 0.0, 0.0], up: [1.0, 0.0, 1.0], fov_deg: 60.0 };
    /// assert_eq!(cam.true_up(), [0.0, 0.0, 1.0]);
    /// let c = Camera { forward: [0.3, -1.0, 0.2], up: [0.1, 0.2, 1.0], fov_deg: 60.0 };
    /// let u = c.true_up();
    /// let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    /// assert!(dot(u, c.forward).abs() < 1e-15 && (dot(u, u) - 1.0).abs() < 1e-15);
    /// assert!(dot(u, c.up) > 0.0);
    /// ```
    #[must_use]
    pub fn true_up(&self) -> Dir {
        self.basis().u
    }

    fn check(&self) -> Result<(), MappingError> {
        let finite = |v: Dir| v.iter().all(|c| c.is_finite());
        if !finite(self.forward) || !finite(self.up) || dot(self.forward, self.forward) == 0.0 {
            return Err(MappingError::Camera(
                "forward must be finite and non-zero".into(),
            ));
        }
        if !(self.fov_deg > 0.0 && self.fov_deg < 180.0) {
            return Err(MappingError::Camera(format!(
                "fov {} is not in (0, 180) degrees",
                self.fov_deg
            )));
        }
        let c = cross(normalize(self.forward), self.up);
        let across = dot(c, c).sqrt() > 1e-9 * dot(self.up, self.up).sqrt();
        if !across {
            return Err(MappingError::Camera(
                "up is parallel to forward (or zero)".into(),
            ));
        }
        Ok(())
    }
}

/// A spherical mapping (see the module table).
///
/// ```
/// use s2l2::envmap::mapping::Mapping;
/// // Equirectangular: φ grows to the right from x = 0, θ down from +ẑ; x = w/4 looks at +ŷ.
/// let d = Mapping::Equirect.direction(16, 8, 4.0, 4.0).unwrap();
/// assert!(d[0].abs() < 1e-15 && (d[1] - 1.0).abs() < 1e-15 && d[2].abs() < 1e-15);
/// // Octahedral: the centre looks at −ẑ, the four corners at +ẑ.
/// assert_eq!(Mapping::Octahedral.direction(8, 8, 4.0, 4.0), Some([0.0, 0.0, -1.0]));
/// assert_eq!(Mapping::Octahedral.direction(8, 8, 0.0, 8.0), Some([0.0, 0.0, 1.0]));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Mapping {
    /// Equirectangular (latitude–longitude).
    Equirect,
    /// A perspective image.
    Perspective(Camera),
    /// A `6n × n` strip of cube faces.
    CubeMap,
    /// polarsh's `4n × 3n` cross of cube faces.
    Cross,
    /// A mirror ball (chrome ball) image.
    MirrorBall,
    /// An octahedral map.
    Octahedral,
    /// Two orthographic hemispheres side by side, `2n × n`.
    Hemispheres,
}

/// Why a mapping, a size or a spec is not acceptable.
///
/// ```
/// use s2l2::envmap::mapping::{Camera, MapSpec, Mapping, MappingError};
/// assert!(matches!(Mapping::CubeMap.check_size(12, 3), Err(MappingError::Size(_))));
/// let cam = Camera { forward: [0.0, 0.0, 1.0], up: [0.0, 0.0, 2.0], fov_deg: 90.0 };
/// let e = Mapping::Perspective(cam).check_size(4, 4).unwrap_err();
/// assert_eq!(e, MappingError::Camera("up is parallel to forward (or zero)".into()));
/// let e = MapSpec::parse("fisheye").unwrap_err();
/// assert!(matches!(e, MappingError::Spec(_)) && e.to_string().contains("unknown mapping"));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum MappingError {
    /// The image size does not fit the mapping.
    Size(String),
    /// Bad camera parameters.
    Camera(String),
    /// A spec string that does not parse.
    Spec(String),
}

impl fmt::Display for MappingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MappingError::Size(m) | MappingError::Camera(m) | MappingError::Spec(m) => {
                f.write_str(m)
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for MappingError {}

impl Mapping {
    /// The standard frame field of the mapping (Appendix E; θφ for the equirectangular map).
    ///
    /// ```
    /// use s2l2::envmap::mapping::{Camera, Mapping};
    /// use s2l2::FrameField;
    /// assert_eq!(Mapping::Equirect.standard_field(), FrameField::ThetaPhi);
    /// assert_eq!(Mapping::MirrorBall.standard_field(), FrameField::Geodesic);
    /// // A perspective image: Eq. 33 with the camera's orthogonalized up.
    /// let cam = Camera { forward: [1.0, 0.0, 0.0], up: [1.0, 0.0, 1.0], fov_deg: 60.0 };
    /// let up = [0.0, 0.0, 1.0];
    /// assert_eq!(Mapping::Perspective(cam).standard_field(), FrameField::Perspective { up });
    /// ```
    #[must_use]
    pub fn standard_field(&self) -> FrameField {
        match self {
            Mapping::Equirect => FrameField::ThetaPhi,
            Mapping::Perspective(c) => FrameField::Perspective { up: c.true_up() },
            Mapping::CubeMap | Mapping::Cross => FrameField::CubeMap,
            Mapping::MirrorBall | Mapping::Octahedral => FrameField::Geodesic,
            Mapping::Hemispheres => FrameField::Duff,
        }
    }

    /// Checks that a `w × h` image fits the mapping (cube map `6n × n`, hemispheres `2n × n`,
    /// non-zero sizes) and that a camera is valid.
    ///
    /// ```
    /// use s2l2::envmap::mapping::Mapping;
    /// assert!(Mapping::CubeMap.check_size(12, 2).is_ok()); // 6n × n
    /// assert!(Mapping::CubeMap.check_size(12, 3).is_err());
    /// assert!(Mapping::Cross.check_size(16, 12).is_ok()); // 4n × 3n
    /// assert!(Mapping::Cross.check_size(8, 6).is_ok() && Mapping::Cross.check_size(4, 3).is_ok());
    /// assert!(Mapping::Cross.check_size(12, 9).is_ok() && Mapping::Cross.check_size(16, 16).is_err());
    /// assert!(Mapping::Hemispheres.check_size(8, 4).is_ok()); // 2n × n
    /// assert!(Mapping::Hemispheres.check_size(8, 8).is_err());
    /// assert!(Mapping::Equirect.check_size(7, 3).is_ok());
    /// assert!(Mapping::Equirect.check_size(0, 3).is_err());
    /// ```
    pub fn check_size(&self, w: usize, h: usize) -> Result<(), MappingError> {
        if w == 0 || h == 0 {
            return Err(MappingError::Size(format!("size {w}x{h} is empty")));
        }
        match self {
            Mapping::CubeMap if w != 6 * h => Err(MappingError::Size(format!(
                "a cube map is 6n x n (a strip of six square faces), not {w}x{h}"
            ))),
            Mapping::Cross if 3 * w != 4 * h || !h.is_multiple_of(3) => Err(MappingError::Size(
                format!("a cross cube map is 4n x 3n (a 4 x 3 grid of square blocks), not {w}x{h}"),
            )),
            Mapping::Hemispheres if w != 2 * h => Err(MappingError::Size(format!(
                "a hemispheres map is 2n x n (two square discs), not {w}x{h}"
            ))),
            Mapping::Perspective(c) => c.check(),
            _ => Ok(()),
        }
    }

    /// The viewing direction at continuous image coordinates `(x, y)` of a `w × h` image, or
    /// `None` outside the mapped region (outside `[0, w] × [0, h]`, or outside a disc).
    ///
    /// ```
    /// use s2l2::envmap::mapping::Mapping;
    /// // A mirror ball: the centre looks back at the camera (−ẑ), the rim behind the ball.
    /// let ball = Mapping::MirrorBall;
    /// assert_eq!(ball.direction(8, 8, 4.0, 4.0), Some([0.0, 0.0, -1.0]));
    /// assert_eq!(ball.direction(8, 8, 4.0, 0.0), Some([0.0, 0.0, 1.0]));
    /// assert_eq!(ball.direction(8, 8, 0.5, 0.5), None); // outside the disc
    /// assert_eq!(Mapping::Equirect.direction(8, 4, 8.5, 1.0), None); // outside the image
    /// ```
    #[must_use]
    pub fn direction(&self, w: usize, h: usize, x: f64, y: f64) -> Option<Dir> {
        Sampler::new(*self, w, h).direction(x, y)
    }

    /// The viewing direction at the centre of pixel `(i, j)`.
    ///
    /// ```
    /// use s2l2::envmap::mapping::Mapping;
    /// // A 6 × 1 cube map: texel k's centre is the centre of face k (+x, −x, +y, −y, +z, −z).
    /// let faces = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
    ///              [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
    /// for (k, f) in faces.into_iter().enumerate() {
    ///     assert_eq!(Mapping::CubeMap.texel_direction(6, 1, k, 0), Some(f));
    /// }
    /// // A 4 × 3 cross: +z above +y, then −x +y +x −y, then −z; the other texels map nowhere.
    /// let cross = |i, j| Mapping::Cross.texel_direction(4, 3, i, j);
    /// for (i, j, k) in [(1, 0, 4), (0, 1, 1), (1, 1, 2), (2, 1, 0), (3, 1, 3), (1, 2, 5)] {
    ///     assert_eq!(cross(i, j), Some(faces[k]));
    /// }
    /// assert_eq!((cross(0, 0), cross(3, 2)), (None, None));
    /// ```
    #[must_use]
    pub fn texel_direction(&self, w: usize, h: usize, i: usize, j: usize) -> Option<Dir> {
        self.direction(w, h, i as f64 + 0.5, j as f64 + 0.5)
    }

    /// The continuous image coordinates of a viewing direction `d`, or `None` where the
    /// mapping does not cover `d` (a perspective image outside its frustum) or `d` is zero or
    /// not finite. A non-unit `d` is taken as `d/|d|` (a unit `d`, to 8 ulp in `|d|²`, is used
    /// as it is). Total for the spherical mappings; at their singular points it returns one
    /// fixed point: the equirectangular poles `x = 0`, the mirror ball's `d = +ẑ` the top of
    /// the rim.
    ///
    /// ```
    /// use s2l2::envmap::mapping::{Camera, Mapping};
    /// assert_eq!(Mapping::Equirect.pixel(8, 4, [0.0, 0.0, -1.0]), Some([0.0, 4.0])); // pole
    /// assert_eq!(Mapping::MirrorBall.pixel(8, 8, [0.0, 0.0, 1.0]), Some([4.0, 0.0])); // rim top
    /// let cam = Camera { forward: [1.0, 0.0, 0.0], up: [0.0, 0.0, 1.0], fov_deg: 90.0 };
    /// assert_eq!(Mapping::Perspective(cam).pixel(4, 4, [1.0, 0.0, 0.0]), Some([2.0, 2.0]));
    /// assert_eq!(Mapping::Perspective(cam).pixel(4, 4, [-1.0, 0.0, 0.0]), None); // behind
    /// assert_eq!(Mapping::Octahedral.pixel(8, 8, [f64::NAN, 0.0, 1.0]), None);
    /// assert_eq!(Mapping::CubeMap.pixel(12, 2, [0.0; 3]), None);
    /// // Not unit: the pixel of d/|d|.
    /// assert_eq!(Mapping::MirrorBall.pixel(8, 8, [0.0, 0.0, -1e-300]), Some([4.0, 4.0]));
    /// ```
    #[must_use]
    pub fn pixel(&self, w: usize, h: usize, d: Dir) -> Option<[f64; 2]> {
        Sampler::new(*self, w, h).pixel(d)
    }

    /// The texel that a filter tap `(i, j)` (integer pixel indices, possibly outside the
    /// image) of a sample at continuous coordinates `p` reads, or `None` when the tap is
    /// dropped. Equirectangular: columns wrap, a row above/below the image is the row itself
    /// on the opposite meridian (`i + w/2`, exact across the pole; for even `w`). Cube map
    /// (strip or cross):
    /// a tap off the sample's face reads the texel of the neighbouring face that contains
    /// the direction of the tap's centre on the sample face's extended plane. Octahedral:
    /// the fold's mirror symmetry across each edge. Discs: taps whose centre is outside the
    /// disc (or in the other disc) are dropped. Perspective: taps outside are dropped.
    ///
    /// ```
    /// use s2l2::envmap::mapping::Mapping;
    /// let (eq, p) = (Mapping::Equirect, [0.2, 0.7]); // an 8 × 4 map, near the top-left corner
    /// assert_eq!(eq.tap(8, 4, p, -1, 0), Some((7, 0))); // columns wrap at the seam φ = 0
    /// assert_eq!(eq.tap(8, 4, p, -1, -1), Some((3, 0))); // across the pole: column i + w/2
    /// assert_eq!(eq.tap(8, 4, p, 0, -2), None);
    /// // Octahedral: mirrored about the edge's midpoint, (−1, v) ~ (−1, −v).
    /// assert_eq!(Mapping::Octahedral.tap(4, 4, [0.3, 1.5], -1, 1), Some((0, 2)));
    /// assert_eq!(Mapping::MirrorBall.tap(8, 8, [1.0, 1.0], 0, 0), None); // outside the disc
    /// ```
    #[must_use]
    pub fn tap(&self, w: usize, h: usize, p: [f64; 2], i: i64, j: i64) -> Option<(usize, usize)> {
        let (wi, hi) = (w as i64, h as i64);
        match self {
            Mapping::Equirect => {
                let (mut i, mut j) = (i, j);
                if j < 0 || j >= hi {
                    if !w.is_multiple_of(2) || j < -1 || j > hi {
                        return None;
                    }
                    j = if j < 0 { 0 } else { hi - 1 };
                    i = i.rem_euclid(wi) + wi / 2;
                }
                Some((i.rem_euclid(wi) as usize, j as usize))
            }
            Mapping::CubeMap => cube::STRIP.tap(w, h, p, i, j),
            Mapping::Cross => cube::CROSS.tap(w, h, p, i, j),
            Mapping::Octahedral => {
                // The octahedral fold: across an edge, the image continues mirrored about
                // the edge's midpoint, (−1, v) ~ (−1, −v).
                let (mut i, mut j) = (i, j);
                // One fold across each edge at most (beyond, the tap is dropped).
                if i < -wi || i >= 2 * wi || j < -hi || j >= 2 * hi {
                    return None;
                }
                if i < 0 || i >= wi {
                    i = if i < 0 { -1 - i } else { 2 * wi - 1 - i };
                    j = hi - 1 - j;
                }
                if j < 0 || j >= hi {
                    j = if j < 0 { -1 - j } else { 2 * hi - 1 - j };
                    i = wi - 1 - i;
                }
                (i >= 0 && j >= 0 && i < wi && j < hi).then_some((i as usize, j as usize))
            }
            Mapping::MirrorBall | Mapping::Hemispheres => {
                if i < 0 || j < 0 || i >= wi || j >= hi {
                    return None;
                }
                if let Mapping::Hemispheres = self {
                    let left = p[0] <= h as f64;
                    if left != (i < hi) {
                        return None;
                    }
                }
                self.texel_direction(w, h, i as usize, j as usize)
                    .map(|_| (i as usize, j as usize))
            }
            _ => (i >= 0 && j >= 0 && i < wi && j < hi).then_some((i as usize, j as usize)),
        }
    }

    /// The name used in spec strings.
    ///
    /// ```
    /// use s2l2::envmap::mapping::{MapSpec, Mapping};
    /// assert_eq!(Mapping::CubeMap.name(), "cube");
    /// for m in [Mapping::Equirect, Mapping::CubeMap, Mapping::Cross, Mapping::MirrorBall,
    ///           Mapping::Octahedral, Mapping::Hemispheres] {
    ///     assert_eq!(MapSpec::parse(m.name()), Ok(MapSpec::standard(m)));
    /// }
    /// ```
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Mapping::Equirect => "equirect",
            Mapping::Perspective(_) => "perspective",
            Mapping::CubeMap => "cube",
            Mapping::Cross => "cross",
            Mapping::MirrorBall => "mirrorball",
            Mapping::Octahedral => "octahedral",
            Mapping::Hemispheres => "hemispheres",
        }
    }
}

/// A mapping prepared for one image size: the formulas of [`Mapping::direction`] and
/// [`Mapping::pixel`] (which call it) with the per-image constants computed once (the
/// resampler keeps one per image).
///
/// ```
/// use s2l2::envmap::mapping::{Mapping, Sampler};
/// let s = Sampler::new(Mapping::Hemispheres, 16, 8);
/// let (x, y) = (11.3, 2.6); // in the right disc, d_z < 0
/// let d = s.direction(x, y).unwrap();
/// assert!(d[2] < 0.0 && Some(d) == Mapping::Hemispheres.direction(16, 8, x, y));
/// let [px, py] = s.pixel(d).unwrap();
/// assert!((px - x).abs() < 1e-12 && (py - y).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler {
    mapping: Mapping,
    wf: f64,
    hf: f64,
    basis: Basis,
    tx: f64,
    ty: f64,
}

impl Sampler {
    /// Prepares `mapping` for a `w × h` image.
    ///
    /// ```
    /// use s2l2::envmap::mapping::{Camera, Mapping, Sampler};
    /// // A 6 × 4 image: the vertical half-angle is tan(fov/2) · h/w (aspect w/h, as Mitsuba).
    /// let cam = Camera { forward: [0.0, 3.0, 0.0], up: [0.0, 0.0, 1.0], fov_deg: 90.0 };
    /// let s = Sampler::new(Mapping::Perspective(cam), 6, 4);
    /// assert_eq!(s.direction(3.0, 2.0), Some([0.0, 1.0, 0.0])); // the centre looks forward
    /// let top = s.direction(3.0, 0.0).unwrap();
    /// assert!((top[2] / top[1] - 4.0 / 6.0).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn new(mapping: Mapping, w: usize, h: usize) -> Self {
        let (wf, hf) = (w as f64, h as f64);
        let (basis, tx) = match mapping {
            Mapping::Perspective(c) => (c.basis(), (c.fov_deg.to_radians() * 0.5).tan()),
            _ => (FACES[0], 1.0),
        };
        Self {
            mapping,
            wf,
            hf,
            basis,
            tx,
            ty: tx * hf / wf,
        }
    }

    /// [`Mapping::direction`].
    ///
    /// ```
    /// use s2l2::envmap::mapping::{Mapping, Sampler};
    /// // The left disc of a hemispheres map is seen from +ẑ: centre +ẑ, right +x̂, up +ŷ.
    /// let s = Sampler::new(Mapping::Hemispheres, 8, 4);
    /// assert_eq!(s.direction(2.0, 2.0), Some([0.0, 0.0, 1.0]));
    /// assert_eq!(s.direction(4.0, 2.0), Some([1.0, 0.0, 0.0]));
    /// assert_eq!(s.direction(2.0, 0.0), Some([0.0, 1.0, 0.0]));
    /// assert_eq!(s.direction(6.0, 0.0), Some([0.0, -1.0, -0.0])); // right disc: up −ŷ
    /// ```
    #[inline]
    #[must_use]
    pub fn direction(&self, x: f64, y: f64) -> Option<Dir> {
        let (wf, hf) = (self.wf, self.hf);
        if !(x >= 0.0 && x <= wf && y >= 0.0 && y <= hf) {
            return None;
        }
        match self.mapping {
            Mapping::Equirect => {
                let phi = core::f64::consts::TAU * x / wf;
                let theta = core::f64::consts::PI * y / hf;
                let (st, ct) = theta.sin_cos();
                let (sp, cp) = phi.sin_cos();
                Some([st * cp, st * sp, ct])
            }
            Mapping::Perspective(_) => {
                let a = (2.0 * x / wf - 1.0) * self.tx;
                let v = (1.0 - 2.0 * y / hf) * self.ty;
                Some(normalize(plane(self.basis, a, v)))
            }
            Mapping::CubeMap => cube::STRIP.direction(hf, x, y),
            Mapping::Cross => cube::CROSS.direction(hf / 3.0, x, y),
            Mapping::MirrorBall => {
                let (u, v) = (2.0 * x / wf - 1.0, 1.0 - 2.0 * y / hf);
                let r2 = u * u + v * v;
                if r2 > 1.0 {
                    return None;
                }
                // Normal n = (−u, v, −s) facing the camera at −z; d = ẑ + 2 s n.
                let s = (1.0 - r2).sqrt();
                Some([-2.0 * s * u, 2.0 * s * v, 1.0 - 2.0 * s * s])
            }
            Mapping::Octahedral => {
                let (mut u, mut v) = (2.0 * x / wf - 1.0, 1.0 - 2.0 * y / hf);
                let z = 1.0 - u.abs() - v.abs();
                if z < 0.0 {
                    let (au, av) = (u.abs(), v.abs());
                    u = (1.0 - av).copysign(u);
                    v = (1.0 - au).copysign(v);
                }
                let e = normalize([u, v, z]);
                Some([e[0], e[1], -e[2]])
            }
            Mapping::Hemispheres => {
                let n = hf;
                let right = x > n;
                let xl = if right { x - n } else { x };
                let (u, v) = (2.0 * xl / n - 1.0, 1.0 - 2.0 * y / n);
                let r2 = u * u + v * v;
                if r2 > 1.0 {
                    return None;
                }
                let s = (1.0 - r2).sqrt();
                Some(if right { [u, -v, -s] } else { [u, v, s] })
            }
        }
    }

    /// [`Mapping::pixel`].
    ///
    /// ```
    /// use s2l2::envmap::mapping::{Mapping, Sampler};
    /// // Octahedral: a direction and its pixel, both ways (here in the outer, d_z > 0 part).
    /// let s = Sampler::new(Mapping::Octahedral, 8, 8);
    /// let d = s.direction(0.9, 6.5).unwrap();
    /// let [x, y] = s.pixel(d).unwrap();
    /// assert!(d[2] > 0.0 && (x - 0.9).abs() < 1e-12 && (y - 6.5).abs() < 1e-12);
    /// assert_eq!(s.pixel([0.0, 0.0, -1.0]), Some([4.0, 4.0])); // −ẑ: the centre
    /// ```
    #[inline]
    #[must_use]
    pub fn pixel(&self, d: Dir) -> Option<[f64; 2]> {
        if !(d[0].is_finite() && d[1].is_finite() && d[2].is_finite()) {
            return None;
        }
        let d = unit(d)?;
        let (wf, hf) = (self.wf, self.hf);
        match self.mapping {
            Mapping::Equirect => {
                let rho = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let theta = rho.atan2(d[2]);
                // φ = 0 at the poles (atan2(±0, ±0) would give 0 or ±π by the signs).
                let mut phi = if rho > 0.0 { d[1].atan2(d[0]) } else { 0.0 };
                if phi < 0.0 {
                    phi += core::f64::consts::TAU;
                }
                let mut x = phi / core::f64::consts::TAU * wf;
                if x >= wf {
                    x = 0.0; // φ = 2π − tiny rounds up to 2π: the same seam
                }
                Some([x, theta / core::f64::consts::PI * hf])
            }
            Mapping::Perspective(_) => {
                let b = self.basis;
                let z = dot(d, b.f);
                if z.is_nan() || z <= 0.0 {
                    return None;
                }
                let a = dot(d, b.r) / z / self.tx;
                let v = dot(d, b.u) / z / self.ty;
                let p = [(a + 1.0) * 0.5 * wf, (1.0 - v) * 0.5 * hf];
                (p[0] >= 0.0 && p[0] <= wf && p[1] >= 0.0 && p[1] <= hf).then_some(p)
            }
            Mapping::CubeMap => Some(cube::STRIP.pixel(hf, d)),
            Mapping::Cross => Some(cube::CROSS.pixel(hf / 3.0, d)),
            Mapping::MirrorBall => {
                // s = |d − (0, 0, 1)|/2 = √((1 − d_z)/2) and (u, v) = (−d_x, d_y)/(2s).
                let (u, v) = if d[2] > 0.0 {
                    // s² = ρ²/(2(1 + d_z)), without cancellation near d_z = 1. (u, v) depends
                    // on d_x, d_y only through their ratio to ρ, so the exact power-of-two
                    // scale of `rescale_pow2` keeps ρ² from underflowing near +z and gives
                    // the same bits as no scale wherever ρ² does not underflow.
                    let [dx, dy] = rescale_pow2([d[0], d[1]]);
                    let s = ((dx * dx + dy * dy) / (2.0 * (1.0 + d[2]))).sqrt();
                    if s > 0.0 {
                        // Near +z (the rim) |(u, v)| = 1 up to rounding: the clamp keeps
                        // the pixel inside the image.
                        (
                            (-dx / (2.0 * s)).clamp(-1.0, 1.0),
                            (dy / (2.0 * s)).clamp(-1.0, 1.0),
                        )
                    } else {
                        (0.0, 1.0)
                    }
                } else {
                    let s = ((1.0 - d[2]) * 0.5).sqrt(); // ≥ √½
                    (-d[0] / (2.0 * s), d[1] / (2.0 * s))
                };
                Some([(u + 1.0) * 0.5 * wf, (1.0 - v) * 0.5 * hf])
            }
            Mapping::Octahedral => {
                let e = [d[0], d[1], -d[2]];
                let l1 = e[0].abs() + e[1].abs() + e[2].abs();
                let (mut u, mut v) = (e[0] / l1, e[1] / l1);
                if e[2] < 0.0 {
                    let (au, av) = (u.abs(), v.abs());
                    u = (1.0 - av).copysign(u);
                    v = (1.0 - au).copysign(v);
                }
                Some([(u + 1.0) * 0.5 * wf, (1.0 - v) * 0.5 * hf])
            }
            Mapping::Hemispheres => {
                let n = hf;
                let (u, v, off) = if d[2].is_sign_negative() {
                    (d[0], -d[1], n)
                } else {
                    (d[0], d[1], 0.0)
                };
                Some([off + (u + 1.0) * 0.5 * n, (1.0 - v) * 0.5 * n])
            }
        }
    }
}

/// A finite `d` as a unit vector: itself when `|d|²` is within 8 ulp of 1 (so unit inputs
/// keep their bits), else `d/|d|` (scaled by its largest component first, so that neither
/// subnormal nor huge components lose it); `None` for `d = 0`.
fn unit(d: Dir) -> Option<Dir> {
    if (dot(d, d) - 1.0).abs() <= 8.0 * f64::EPSILON {
        return Some(d);
    }
    let m = d[0].abs().max(d[1].abs()).max(d[2].abs());
    if m == 0.0 {
        return None;
    }
    let e = d.map(|c| c / m);
    let n = dot(e, e).sqrt();
    Some(e.map(|c| c / n))
}

fn plane(b: Basis, a: f64, v: f64) -> Dir {
    [
        b.f[0] + a * b.r[0] + v * b.u[0],
        b.f[1] + a * b.r[1] + v * b.u[1],
        b.f[2] + a * b.r[2] + v * b.u[2],
    ]
}

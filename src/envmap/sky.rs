//! Analytic, frame-free Stokes fields over the sphere of viewing directions, evaluated
//! directly in any mapping and frame field (the ground truth of the resampling tests and of
//! `docs/envmaps.md`).
//!
//! Each field gives, at a viewing direction `d`, an intensity `s0`, a *linear-polarization
//! vector* `e ⟂ d` whose direction is the E-field direction and whose squared length is the
//! linearly polarized intensity `√(s1² + s2²)`, and `s3`. In a frame `[x̂, ŷ, ω]` at `ω = −d`
//! (docs/conventions.md: E at angle χ from x̂ towards ŷ has `s1 + i s2 = I_lin e^{2iχ}`):
//! `s1 = (e·x̂)² − (e·ŷ)²`, `s2 = 2 (e·x̂)(e·ŷ)`. These are polynomials in `d`: the fields are
//! smooth on the whole sphere, with no singular set of their own.
//!
//! - [`Field::Rayleigh`]: single-scattering Rayleigh sky for the direction `sun` towards the
//!   sun. With γ the angle between `d` and `sun`: `s0 = k (1 + cos²γ)`, degree of linear
//!   polarization `sin²γ / (1 + cos²γ)`, E-field perpendicular to the scattering plane,
//!   `e = √k (sun × d)` (so `I_lin = k sin²γ`), `s3 = 0`. `k` per colour channel is
//!   `(550 nm / λ)⁴` with λ = 680, 550, 440 nm for R, G, B (1 for a single channel).
//! - [`Field::Uniform`]: unpolarized `s0 = 1` with circular `s3` (both frame independent).
//! - [`Field::Axial`]: `s0 = 1`, E-field along the projection of `axis` on the plane ⟂ d,
//!   `e = axis − (axis·d) d` (fully polarized where `|axis × d| = 1`), `s3 = 0`.
//!
//! ```
//! use s2l2::envmap::sky::Field;
//! // The Rayleigh sky is fully polarized 90° from the sun, unpolarized towards it.
//! let sky = Field::Rayleigh { sun: [0.0, 0.0, 1.0] };
//! let frame = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]; // any frame at ω = −d
//! let s = sky.stokes_in([-1.0, 0.0, 0.0], frame, 1.0);
//! assert!(((s[1] * s[1] + s[2] * s[2]).sqrt() / s[0] - 1.0).abs() < 1e-15);
//! let (s0, e, _) = sky.components([0.0, 0.0, 1.0], 1.0);
//! assert_eq!((s0, e), (2.0, [0.0; 3]));
//! ```

use super::image::{ImageError, StokesImage};
use super::mapping::{Dir, MapSpec};
use super::EnvMap;
use crate::frame_field::{cross, dot};

/// An analytic Stokes field (see the module docs).
///
/// ```
/// use s2l2::envmap::sky::Field;
/// // Unpolarized plus circular light has the same Stokes numbers in every frame.
/// let f = Field::Uniform { s3: 0.25 };
/// let a = f.stokes_in([0.0, 0.0, 1.0], [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]], 1.0);
/// let b = f.stokes_in([0.0, 0.0, 1.0], [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]], 1.0);
/// assert_eq!(a, [1.0, 0.0, 0.0, 0.25]);
/// assert_eq!(a, b);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Field {
    /// Single-scattering Rayleigh sky; `sun` is the unit direction towards the sun.
    Rayleigh {
        /// Unit direction towards the sun.
        sun: Dir,
    },
    /// Unpolarized light of intensity 1 with circular polarization `s3`.
    Uniform {
        /// The circular Stokes component, in [−1, 1].
        s3: f64,
    },
    /// Linear polarization along the projection of a unit `axis`.
    Axial {
        /// Unit axis.
        axis: Dir,
    },
}

/// Relative Rayleigh strength `(550/λ)⁴` of a channel name (`R`, `G`, `B`; else 1).
///
/// ```
/// use s2l2::envmap::sky::channel_weight;
/// assert_eq!(channel_weight("G"), 1.0);
/// assert!((channel_weight("B") - (550.0_f64 / 440.0).powi(4)).abs() < 1e-15); // ≈ 2.44
/// assert_eq!(channel_weight("Y"), 1.0);
/// ```
#[must_use]
pub fn channel_weight(name: &str) -> f64 {
    let lambda = match name {
        "R" => 680.0,
        "G" => 550.0,
        "B" => 440.0,
        _ => 550.0,
    };
    (550.0_f64 / lambda).powi(4)
}

impl Field {
    /// `(s0, e, s3)` at the unit viewing direction `d` for a channel of weight `k`.
    ///
    /// ```
    /// use s2l2::envmap::sky::Field;
    /// // 60° from the sun: s0 = k (1 + cos²γ) = 1.25 k, |e|² = k sin²γ = 0.75 k.
    /// let sky = Field::Rayleigh { sun: [0.0, 0.0, 1.0] };
    /// let d = [0.75_f64.sqrt(), 0.0, 0.5];
    /// let (s0, e, s3) = sky.components(d, 2.0);
    /// let e2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    /// assert!((s0 - 2.5).abs() < 1e-15 && (e2 - 1.5).abs() < 1e-15 && s3 == 0.0);
    /// ```
    #[must_use]
    pub fn components(&self, d: Dir, k: f64) -> (f64, Dir, f64) {
        match *self {
            Field::Rayleigh { sun } => {
                let c = dot(sun, d);
                let e = cross(sun, d).map(|v| v * k.sqrt());
                (k * (1.0 + c * c), e, 0.0)
            }
            Field::Uniform { s3 } => (1.0, [0.0; 3], s3),
            Field::Axial { axis } => {
                let a = dot(axis, d);
                (1.0, [0, 1, 2].map(|i| axis[i] - a * d[i]), 0.0)
            }
        }
    }

    /// The Stokes vector at viewing direction `d`, in the frame `[x̂, ŷ, ω]` (columns; ω = −d).
    ///
    /// ```
    /// use s2l2::envmap::sky::Field;
    /// // E along x̂ at d = ẑ: s1 = +1 in a frame whose x̂ is the axis, −1 when x̂ ⟂ axis.
    /// let f = Field::Axial { axis: [1.0, 0.0, 0.0] };
    /// let along = f.stokes_in([0.0, 0.0, 1.0], [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]], 1.0);
    /// let across = f.stokes_in([0.0, 0.0, 1.0], [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]], 1.0);
    /// assert_eq!(along, [1.0, 1.0, 0.0, 0.0]);
    /// assert_eq!(across, [1.0, -1.0, 0.0, 0.0]);
    /// ```
    #[must_use]
    pub fn stokes_in(&self, d: Dir, frame: [Dir; 3], k: f64) -> [f64; 4] {
        let (s0, e, s3) = self.components(d, k);
        let (a, b) = (dot(e, frame[0]), dot(e, frame[1]));
        [s0, a * a - b * b, 2.0 * a * b, s3]
    }

    /// The Stokes vector at `d` in the frame field of `spec`.
    ///
    /// ```
    /// use s2l2::envmap::{sky::Field, MapSpec, Mapping};
    /// let (sky, d) = (Field::Rayleigh { sun: [0.6, 0.0, 0.8] }, [0.0, 1.0, 0.0]);
    /// let spec = MapSpec::standard(Mapping::Equirect);
    /// assert_eq!(sky.stokes(d, &spec, 1.0), sky.stokes_in(d, spec.frame(d), 1.0));
    /// ```
    #[must_use]
    pub fn stokes(&self, d: Dir, spec: &MapSpec, k: f64) -> [f64; 4] {
        self.stokes_in(d, spec.frame(d), k)
    }

    /// The field sampled at the pixel centres of a `w × h` map (texels outside the mapped
    /// region are zero), with one channel per name (weights [`channel_weight`]).
    ///
    /// ```
    /// use s2l2::envmap::{sky::Field, MapSpec, Mapping};
    /// let map = Field::Uniform { s3: -0.5 }.render(MapSpec::standard(Mapping::Octahedral), 4, 4, &["Y"]).unwrap();
    /// // The octahedral map covers every texel.
    /// assert!(map.image.stokes_vectors().iter().all(|s| *s == [1.0, 0.0, 0.0, -0.5]));
    /// ```
    pub fn render(
        &self,
        spec: MapSpec,
        w: usize,
        h: usize,
        channels: &[&str],
    ) -> Result<EnvMap, RenderError> {
        spec.mapping
            .check_size(w, h)
            .map_err(RenderError::Mapping)?;
        let mut img = StokesImage::zeros(w, h, channels).map_err(RenderError::Image)?;
        let weights: Vec<f64> = channels.iter().map(|c| channel_weight(c)).collect();
        let nc = channels.len();
        for j in 0..h {
            let row = img.row_mut(j);
            for i in 0..w {
                let Some(d) = spec.mapping.texel_direction(w, h, i, j) else {
                    continue;
                };
                let frame = spec.frame(d);
                for (c, &k) in weights.iter().enumerate() {
                    let s = self.stokes_in(d, frame, k);
                    let o = (i * nc + c) * 4;
                    for (t, v) in row[o..o + 4].iter_mut().zip(s) {
                        *t = v as f32;
                    }
                }
            }
        }
        Ok(EnvMap { image: img, spec })
    }
}

/// Why a field could not be rendered.
///
/// ```
/// use s2l2::envmap::{sky::{Field, RenderError}, MapSpec, Mapping};
/// let r = Field::Uniform { s3: 0.0 }.render(MapSpec::standard(Mapping::CubeMap), 10, 2, &["Y"]);
/// assert!(matches!(r, Err(RenderError::Mapping(_)))); // a cube map is 6n × n
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// The size does not fit the mapping.
    Mapping(super::mapping::MappingError),
    /// The image could not be allocated (empty or too large).
    Image(ImageError),
}

impl core::fmt::Display for RenderError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RenderError::Mapping(e) => e.fmt(f),
            RenderError::Image(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for RenderError {}

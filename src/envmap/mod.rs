//! Polarized environment maps (Appendix E): Stokes images over a spherical mapping, expressed
//! in a frame field, and frame-free resampling between mappings.
//!
//! - [`image::StokesImage`]: the pixels (`s0…s3` per colour channel, `f32`).
//! - [`mapping`]: pixel ↔ **viewing direction** `d` for each mapping (pixel centres at
//!   `+0.5`), each mapping's standard frame field, and the spec strings
//!   `MAPPING[/KEY=VALUE…][:FIELD]` of the command line.
//! - [`EnvMap`]: an image with its [`MapSpec`] (mapping + frame field).
//! - [`resample`]: any mapping/field to any other, frame-free (S2L2) or naive.
//! - [`sky`]: analytic frame-free test fields (Rayleigh sky, …) rendered in any mapping.
//!
//! # The one convention to remember
//!
//! Texels are indexed by the viewing direction `d` (the light arriving *from* `d`), but a
//! Stokes frame's third axis is the direction of travel `ω = −d` (as in Mitsuba 3, whose
//! camera ray looking along `d` receives light travelling along `−d`). So the Stokes vector of
//! the texel at `d` is written in the frame `field.columns(−d)`; the conversion is done only by
//! [`mapping::travel`], through [`MapSpec::frame`]. With this rule a perspective map in its
//! standard field holds exactly the numbers of Mitsuba 3's polarized film for the same camera
//! (the `stokes` integrator's frame: x̂ = normalize(d × up′), travel direction −d).
//!
//! ```
//! use s2l2::envmap::{mapping::{MapSpec, Mapping}, resample, sky::Field};
//! let sky = Field::Rayleigh { sun: [0.0, 0.6, 0.8] };
//! let src = sky.render(MapSpec::standard(Mapping::Equirect), 64, 32, &["Y"]).unwrap();
//! let opts = resample::Options { threads: 1, ..Default::default() };
//! let cube = resample::resample(&src, "cube".parse().unwrap(), 96, 16, opts, None).unwrap();
//! assert_eq!(cube.spec.mapping, Mapping::CubeMap);
//! ```

#[cfg(feature = "exr")]
pub mod exr;
pub mod image;
pub mod mapping;
pub mod resample;
#[doc(hidden)]
pub mod singular;
pub mod sky;

pub use image::{ImageError, StokesImage};
pub use mapping::{MapSpec, Mapping};

/// A polarized environment map: a Stokes image, its mapping, and the frame field its Stokes
/// vectors are written in (of the travel direction `−d`, see the module docs).
///
/// With the `serde` feature it serializes as `{image, spec}`; deserializing checks what
/// [`EnvMap::new`] checks (and the image what [`StokesImage::from_data`] checks).
///
/// ```
/// use s2l2::envmap::{EnvMap, MapSpec, Mapping, StokesImage};
/// let img = StokesImage::zeros(12, 2, &["Y"]).unwrap();
/// let map = EnvMap::new(img, MapSpec::standard(Mapping::CubeMap)).unwrap();
/// assert_eq!(map.spec.field, s2l2::FrameField::CubeMap);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "UncheckedEnvMap"))]
pub struct EnvMap {
    /// The pixels.
    pub image: StokesImage,
    /// Mapping and frame field.
    pub spec: MapSpec,
}

/// The serialized form of an [`EnvMap`], checked by `TryFrom` on deserialization.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(rename = "EnvMap", deny_unknown_fields)]
struct UncheckedEnvMap {
    image: StokesImage,
    spec: MapSpec,
}

#[cfg(feature = "serde")]
impl TryFrom<UncheckedEnvMap> for EnvMap {
    type Error = mapping::MappingError;
    fn try_from(u: UncheckedEnvMap) -> Result<Self, Self::Error> {
        EnvMap::new(u.image, u.spec)
    }
}

impl EnvMap {
    /// A map from an image and a spec, checking that the size fits the mapping (and that a
    /// perspective camera is valid).
    ///
    /// ```
    /// use s2l2::envmap::{EnvMap, MapSpec, Mapping, StokesImage};
    /// let img = StokesImage::zeros(8, 2, &["Y"]).unwrap();
    /// // A cube map is a 6n × n strip: 8 × 2 is not one, 8 × 4 is an equirect map.
    /// assert!(EnvMap::new(img.clone(), MapSpec::standard(Mapping::CubeMap)).is_err());
    /// assert!(EnvMap::new(img, MapSpec::standard(Mapping::Equirect)).is_ok());
    /// ```
    pub fn new(image: StokesImage, spec: MapSpec) -> Result<Self, mapping::MappingError> {
        spec.mapping.check_size(image.width(), image.height())?;
        Ok(Self { image, spec })
    }

    /// The viewing direction of pixel `(i, j)`'s centre (`None` outside the mapped region).
    ///
    /// ```
    /// use s2l2::envmap::{EnvMap, MapSpec, Mapping, StokesImage};
    /// let img = StokesImage::zeros(4, 4, &["Y"]).unwrap();
    /// let ball = EnvMap::new(img, MapSpec::standard(Mapping::MirrorBall)).unwrap();
    /// // The corner texel's centre (0.5, 0.5) lies outside the ball's disc of radius 2.
    /// assert_eq!(ball.texel_direction(0, 0), None);
    /// let d = ball.texel_direction(1, 1).unwrap();
    /// assert!((d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - 1.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn texel_direction(&self, i: usize, j: usize) -> Option<mapping::Dir> {
        self.spec
            .mapping
            .texel_direction(self.image.width(), self.image.height(), i, j)
    }

    /// The same light written in another frame field of the same mapping (an exact,
    /// per-texel rotation; texels outside the mapped region stay as they are).
    ///
    /// ```
    /// use s2l2::envmap::{sky::Field, MapSpec, Mapping};
    /// use s2l2::FrameField;
    /// let sky = Field::Rayleigh { sun: [0.0, 0.6, 0.8] };
    /// let tp = sky.render(MapSpec::standard(Mapping::Equirect), 16, 8, &["Y"]).unwrap();
    /// let duff = tp.with_field(FrameField::Duff);
    /// // The same as rendering the field directly in Duff's frames (f32 rounding apart).
    /// let spec = MapSpec { mapping: Mapping::Equirect, field: FrameField::Duff };
    /// let direct = sky.render(spec, 16, 8, &["Y"]).unwrap();
    /// for (a, b) in duff.image.data().iter().zip(direct.image.data()) {
    ///     assert!((a - b).abs() < 1e-6);
    /// }
    /// ```
    #[must_use]
    pub fn with_field(&self, field: crate::FrameField) -> EnvMap {
        let to = MapSpec {
            mapping: self.spec.mapping,
            field,
        };
        let mut image = self.image.clone();
        let nc = image.channels().len();
        for j in 0..image.height() {
            for i in 0..image.width() {
                let Some(d) = self.texel_direction(i, j) else {
                    continue;
                };
                let (a, b) = (self.spec.frame(d), to.frame(d));
                let (c2, s2) = crate::stokes::double_angle(a, b);
                for c in 0..nc {
                    let s = image.get(i, j, c);
                    let (s1, s2v) = (f64::from(s[1]), f64::from(s[2]));
                    image.set(
                        i,
                        j,
                        c,
                        [
                            s[0],
                            (c2 * s1 + s2 * s2v) as f32,
                            (c2 * s2v - s2 * s1) as f32,
                            s[3],
                        ],
                    );
                }
            }
        }
        EnvMap { image, spec: to }
    }
}

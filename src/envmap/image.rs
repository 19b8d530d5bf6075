//! A Stokes image: `width × height` pixels, each with `channels` Stokes vectors `(s0, s1, s2, s3)`.
//!
//! Storage is `f32`, row-major from the top row, pixel-interleaved:
//! `data[((y · width + x) · channels + c) · 4 + k]` is Stokes component `k` of channel `c` at
//! pixel `(x, y)`. The Stokes vectors are only meaningful together with the frame field that
//! the image is expressed in (see the [`envmap`](super) module).
//!
//! ```
//! use s2l2::envmap::StokesImage;
//! // A 2 × 1 RGB image: pixel (1, 0), channel B (c = 2), component s1 (k = 1).
//! let mut img = StokesImage::zeros(2, 1, &["R", "G", "B"]).unwrap();
//! img.set(1, 0, 2, [1.0, 0.5, 0.0, 0.0]);
//! assert_eq!(img.data()[((0 * 2 + 1) * 3 + 2) * 4 + 1], 0.5);
//! ```

/// A Stokes image (one or three channels).
///
/// With the `serde` feature it serializes as `{width, height, channels, data}`;
/// deserializing checks what [`StokesImage::from_data`] checks and fails with its
/// [`ImageError`] message instead of building an invalid image. (JSON cannot hold NaN or
/// ±∞: `serde_json` writes them as `null`, which does not read back; use a binary format
/// for such images.)
///
/// ```
/// use s2l2::envmap::StokesImage;
/// let mut img = StokesImage::zeros(2, 1, &["Y"]).unwrap();
/// img.set(1, 0, 0, [1.0, 0.5, 0.0, 0.0]);
/// // Pixel (1, 0), channel 0 starts at ((0 · 2 + 1) · 1 + 0) · 4 = 4.
/// assert_eq!(&img.data()[4..8], &[1.0, 0.5, 0.0, 0.0]);
/// assert_eq!(img.get(1, 0, 0), [1.0, 0.5, 0.0, 0.0]);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "UncheckedImage"))]
pub struct StokesImage {
    width: usize,
    height: usize,
    channels: Vec<String>,
    data: Vec<f32>,
}

/// The serialized form of a [`StokesImage`], checked by `TryFrom` on deserialization.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(rename = "StokesImage", deny_unknown_fields)]
struct UncheckedImage {
    width: usize,
    height: usize,
    channels: Vec<String>,
    data: Vec<f32>,
}

#[cfg(feature = "serde")]
impl TryFrom<UncheckedImage> for StokesImage {
    type Error = ImageError;
    fn try_from(u: UncheckedImage) -> Result<Self, ImageError> {
        StokesImage::from_data(u.width, u.height, u.channels, u.data)
    }
}

/// Why a [`StokesImage`] could not be made.
///
/// ```
/// use s2l2::envmap::{ImageError, StokesImage};
/// assert_eq!(StokesImage::zeros(0, 4, &["Y"]), Err(ImageError::Empty));
/// let short = StokesImage::from_data(2, 2, vec!["Y".into()], vec![0.0; 15]);
/// assert_eq!(short, Err(ImageError::Length { expected: 16, found: 15 }));
/// assert_eq!(StokesImage::zeros(usize::MAX, 2, &["Y"]), Err(ImageError::TooLarge));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ImageError {
    /// Width, height or channel count is zero.
    Empty,
    /// `data.len()` is not `width · height · channels · 4`.
    Length {
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// `width · height · channels · 4` overflows `usize`.
    TooLarge,
}

impl core::fmt::Display for ImageError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ImageError::Empty => write!(f, "image has zero width, height or channels"),
            ImageError::Length { expected, found } => {
                write!(f, "image data has {found} values, expected {expected}")
            }
            ImageError::TooLarge => write!(f, "image size overflows"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ImageError {}

fn len_for(width: usize, height: usize, channels: usize) -> Result<usize, ImageError> {
    if width == 0 || height == 0 || channels == 0 {
        return Err(ImageError::Empty);
    }
    width
        .checked_mul(height)
        .and_then(|n| n.checked_mul(channels))
        .and_then(|n| n.checked_mul(4))
        .ok_or(ImageError::TooLarge)
}

impl StokesImage {
    /// An all-zero image with the given channel names (e.g. `["R", "G", "B"]` or `["Y"]`).
    ///
    /// ```
    /// let img = s2l2::envmap::StokesImage::zeros(4, 2, &["R", "G", "B"]).unwrap();
    /// assert_eq!(img.data().len(), 4 * 2 * 3 * 4);
    /// assert!(img.data().iter().all(|&v| v == 0.0));
    /// ```
    pub fn zeros(width: usize, height: usize, channels: &[&str]) -> Result<Self, ImageError> {
        let n = len_for(width, height, channels.len())?;
        Ok(Self {
            width,
            height,
            channels: channels.iter().map(|c| (*c).into()).collect(),
            data: vec![0.0; n],
        })
    }

    /// An image from its interleaved data (layout in the module docs).
    ///
    /// ```
    /// use s2l2::envmap::StokesImage;
    /// let data: Vec<f32> = (0..16).map(|v| v as f32).collect();
    /// let img = StokesImage::from_data(2, 2, vec!["Y".into()], data).unwrap();
    /// // Pixel (x, y) = (0, 1) is the third Stokes vector: values 8…11.
    /// assert_eq!(img.get(0, 1, 0), [8.0, 9.0, 10.0, 11.0]);
    /// ```
    pub fn from_data(
        width: usize,
        height: usize,
        channels: Vec<String>,
        data: Vec<f32>,
    ) -> Result<Self, ImageError> {
        let expected = len_for(width, height, channels.len())?;
        if data.len() != expected {
            return Err(ImageError::Length {
                expected,
                found: data.len(),
            });
        }
        Ok(Self {
            width,
            height,
            channels,
            data,
        })
    }

    /// Width in pixels.
    ///
    /// ```
    /// let img = s2l2::envmap::StokesImage::zeros(6, 1, &["Y"]).unwrap();
    /// assert_eq!((img.width(), img.height()), (6, 1));
    /// ```
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    ///
    /// ```
    /// let img = s2l2::envmap::StokesImage::zeros(6, 3, &["Y"]).unwrap();
    /// assert_eq!(img.height(), 3);
    /// assert_eq!(img.data().len(), img.width() * img.height() * 4);
    /// ```
    pub fn height(&self) -> usize {
        self.height
    }

    /// Channel names.
    ///
    /// ```
    /// let img = s2l2::envmap::StokesImage::zeros(1, 1, &["R", "G", "B"]).unwrap();
    /// assert_eq!(img.channels(), ["R", "G", "B"]);
    /// ```
    pub fn channels(&self) -> &[String] {
        &self.channels
    }

    /// The interleaved data.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(1, 1, &["R", "G"]).unwrap();
    /// img.set(0, 0, 1, [1.0, 2.0, 3.0, 4.0]);
    /// assert_eq!(img.data(), &[0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
    /// ```
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// The interleaved data, mutable.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(2, 1, &["Y"]).unwrap();
    /// img.data_mut()[4] = 2.5; // s0 of pixel (1, 0)
    /// assert_eq!(img.get(1, 0, 0), [2.5, 0.0, 0.0, 0.0]);
    /// ```
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// The image's data, consuming it.
    ///
    /// ```
    /// use s2l2::envmap::StokesImage;
    /// let data = vec![1.0, 0.0, 0.0, -1.0];
    /// let img = StokesImage::from_data(1, 1, vec!["Y".into()], data.clone()).unwrap();
    /// assert_eq!(img.into_data(), data);
    /// ```
    pub fn into_data(self) -> Vec<f32> {
        self.data
    }

    /// The Stokes vector of channel `c` at pixel `(x, y)`. Panics when out of range.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(3, 2, &["R", "G", "B"]).unwrap();
    /// img.set(2, 1, 2, [1.0, 0.0, 0.0, 1.0]);
    /// assert_eq!(img.get(2, 1, 2), [1.0, 0.0, 0.0, 1.0]);
    /// assert_eq!(img.get(2, 1, 1), [0.0; 4]); // the other channels are untouched
    /// ```
    pub fn get(&self, x: usize, y: usize, c: usize) -> [f32; 4] {
        let i = self.index(x, y, c);
        [
            self.data[i],
            self.data[i + 1],
            self.data[i + 2],
            self.data[i + 3],
        ]
    }

    /// Sets the Stokes vector of channel `c` at pixel `(x, y)`. Panics when out of range.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(2, 2, &["Y"]).unwrap();
    /// img.set(1, 1, 0, [1.0, -1.0, 0.0, 0.0]);
    /// // The last pixel is the last four values.
    /// assert_eq!(&img.data()[12..], &[1.0, -1.0, 0.0, 0.0]);
    /// ```
    pub fn set(&mut self, x: usize, y: usize, c: usize, s: [f32; 4]) {
        let i = self.index(x, y, c);
        self.data[i..i + 4].copy_from_slice(&s);
    }

    /// The pixel `(x, y)`: `channels · 4` values. Panics when out of range.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(2, 1, &["R", "G"]).unwrap();
    /// img.set(1, 0, 0, [1.0; 4]);
    /// img.set(1, 0, 1, [2.0; 4]);
    /// assert_eq!(img.pixel(1, 0), &[1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0]);
    /// ```
    pub fn pixel(&self, x: usize, y: usize) -> &[f32] {
        let i = self.index(x, y, 0);
        &self.data[i..i + 4 * self.channels.len()]
    }

    /// Row `y`: `width · channels · 4` values. Panics when out of range.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(2, 3, &["Y"]).unwrap();
    /// img.set(1, 2, 0, [7.0, 0.0, 0.0, 0.0]);
    /// assert_eq!(img.row(2), &[0.0, 0.0, 0.0, 0.0, 7.0, 0.0, 0.0, 0.0]);
    /// ```
    pub fn row(&self, y: usize) -> &[f32] {
        let n = self.width * self.channels.len() * 4;
        &self.data[y * n..(y + 1) * n]
    }

    /// Row `y`, mutable. Panics when out of range.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(2, 2, &["Y"]).unwrap();
    /// img.row_mut(1).fill(1.0);
    /// assert_eq!(img.get(0, 1, 0), [1.0; 4]);
    /// assert_eq!(img.get(0, 0, 0), [0.0; 4]);
    /// ```
    pub fn row_mut(&mut self, y: usize) -> &mut [f32] {
        let n = self.width * self.channels.len() * 4;
        &mut self.data[y * n..(y + 1) * n]
    }

    /// The interleaved data as bytes (native-endian `f32`), e.g. to upload a one-channel image
    /// as an `RGBA32F` texture (texel `(x, y)` = `(s0, s1, s2, s3)`) or to write it raw.
    /// Feature `bytemuck`.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(1, 1, &["Y"]).unwrap();
    /// img.set(0, 0, 0, [1.0, 0.25, 0.0, -0.5]);
    /// let b = img.as_bytes();
    /// assert_eq!(b.len(), 16);
    /// assert_eq!(f32::from_ne_bytes(b[4..8].try_into().unwrap()), 0.25);
    /// ```
    #[cfg(feature = "bytemuck")]
    #[must_use]
    pub fn as_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.data)
    }

    /// The data as one `[s0, s1, s2, s3]` per pixel and channel, in the order of
    /// [`data`](Self::data): entry `(y · width + x) · channels + c`.
    ///
    /// ```
    /// let mut img = s2l2::envmap::StokesImage::zeros(2, 1, &["R", "G", "B"]).unwrap();
    /// img.set(1, 0, 2, [1.0, 0.0, 1.0, 0.0]);
    /// let v = img.stokes_vectors();
    /// assert_eq!(v.len(), 2 * 3);
    /// assert_eq!(v[(0 * 2 + 1) * 3 + 2], [1.0, 0.0, 1.0, 0.0]);
    /// ```
    #[must_use]
    pub fn stokes_vectors(&self) -> &[[f32; 4]] {
        // The length is a multiple of 4 by construction: the remainder is empty.
        self.data.as_chunks::<4>().0
    }

    fn index(&self, x: usize, y: usize, c: usize) -> usize {
        assert!(
            x < self.width && y < self.height && c < self.channels.len(),
            "pixel ({x}, {y}) channel {c} out of range for {}x{}x{}",
            self.width,
            self.height,
            self.channels.len()
        );
        ((y * self.width + x) * self.channels.len() + c) * 4
    }
}

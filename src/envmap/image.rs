//! A Stokes image: `width × height` pixels, each with `channels` Stokes vectors `(s0, s1, s2, s3)`.
//!
//! Storage is `f32`, row-major from the top row, pixel-interleaved:
//! `data[((y · width + x) · channels + c) · 4 + k]` is Stokes component `k` of channel `c` at
//! pixel `(x, y)`. The Stokes vectors are only meaningful together with the frame field that
//! the image is expressed in (see the [`envmap`](super) module).

/// A Stokes image (one or three channels).
#[derive(Clone, Debug, PartialEq)]
pub struct StokesImage {
    width: usize,
    height: usize,
    channels: Vec<String>,
    data: Vec<f32>,
}

/// Why a [`StokesImage`] could not be made.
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
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Channel names.
    pub fn channels(&self) -> &[String] {
        &self.channels
    }

    /// The interleaved data.
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// The interleaved data, mutable.
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// The image's data, consuming it.
    pub fn into_data(self) -> Vec<f32> {
        self.data
    }

    /// The Stokes vector of channel `c` at pixel `(x, y)`. Panics when out of range.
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
    pub fn set(&mut self, x: usize, y: usize, c: usize, s: [f32; 4]) {
        let i = self.index(x, y, c);
        self.data[i..i + 4].copy_from_slice(&s);
    }

    /// The pixel `(x, y)`: `channels · 4` values. Panics when out of range.
    pub fn pixel(&self, x: usize, y: usize) -> &[f32] {
        let i = self.index(x, y, 0);
        &self.data[i..i + 4 * self.channels.len()]
    }

    /// Row `y`: `width · channels · 4` values. Panics when out of range.
    pub fn row(&self, y: usize) -> &[f32] {
        let n = self.width * self.channels.len() * 4;
        &self.data[y * n..(y + 1) * n]
    }

    /// Row `y`, mutable. Panics when out of range.
    pub fn row_mut(&mut self, y: usize) -> &mut [f32] {
        let n = self.width * self.channels.len() * 4;
        &mut self.data[y * n..(y + 1) * n]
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

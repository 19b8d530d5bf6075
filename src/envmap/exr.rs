//! OpenEXR I/O of [`StokesImage`]s in the channel layout of Mitsuba 3's polarized film
//! (feature `exr`).
//!
//! # Layout
//!
//! Mitsuba 3 (`*_polarized` variants, `stokes` integrator around `path`, `hdrfilm`) writes one
//! layer with the channels `S0.R S0.G S0.B S1.R … S3.B` (Stokes component `k` of colour channel
//! `c` is the channel `S{k}.{c}`; even the monochromatic variants write `R`, `G`, `B`), next to
//! its ordinary film channels (`R G B`, `Y`, `A`, `X Y Z`, … by `pixel_format`), in `f16`
//! (the `hdrfilm` default) or `f32`. The frame of each pixel's Stokes vector is documented in
//! `docs/conventions.md` ("Mitsuba's polarized film").
//!
//! [`read()`] looks channels up **by name** (OpenEXR stores them alphabetically): the colour
//! channels of the image are the suffixes `c` with a channel `S0.c`, in the order `R`, `G`, `B`
//! first, then the others alphabetically; each needs all of `S1.c`, `S2.c`, `S3.c`. Every other
//! channel (plain `R`, `A`, …) is ignored. `f16` and `f32` samples are read (`f16` widened
//! exactly), `u32` samples are an error. Only the first layer and its full resolution are read.
//!
//! [`write()`] writes the `S{k}.{c}` channels in `f32`, plus one plain channel `c` = `s0` per
//! colour channel (so that ordinary EXR viewers show the intensity), ZIP-compressed (lossless),
//! and the mapping spec, if any, in the string attribute [`MAPPING_ATTRIBUTE`]. The file is
//! written to a temporary file in the target folder, synced, and renamed over the target
//! (then the folder is synced, best effort). [`write_with()`] chooses the compression
//! ([`Compression`]), the sample type ([`Sample::F16`], Mitsuba's default film format) and the
//! number of compression threads ([`WriteOptions`]); the file's bytes do not depend on the
//! thread count (blocks are written in increasing line order).
//!
//! Rows run from the top of the image (OpenEXR's smallest `y`), as in [`StokesImage`].
//!
//! **Stokes sets** (polarsh's layout): four plain-channel files, one per Stokes component,
//! named by a pattern with one `%d` ([`read_set()`], [`write_set()`]; [`read_any()`] and
//! [`write_any()`] pick by the name).
//!
//! ```
//! use s2l2::envmap::{exr, StokesImage};
//! let dir = std::env::temp_dir().join(format!("s2l2-doc-exr-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("sky.exr");
//! let mut img = StokesImage::zeros(4, 2, &["R", "G", "B"]).unwrap();
//! img.set(3, 1, 1, [1.0, 0.5, -0.25, 0.125]);
//! exr::write(&path, &img, Some("equirect:theta_phi")).unwrap();
//! let (back, mapping) = exr::read(&path).unwrap();
//! assert_eq!(back, img); // f32 and lossless compression: bit for bit
//! assert_eq!(mapping.as_deref(), Some("equirect:theta_phi"));
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::fs::File;
use std::io::{BufReader, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use exr::prelude::{
    f16, AnyChannel, AnyChannels, AttributeValue, Encoding, FlatSamples, Image, Layer,
    LayerAttributes, LineOrder, MetaData, ReadChannels, ReadLayers, SmallVec, Text, Vec2,
};

use super::image::{ImageError, StokesImage};

mod set;
pub use set::{is_set, read_any, read_set, set_file, write_any, write_set, SET_PLACEHOLDER};

/// The name of the string header attribute that holds the mapping spec.
///
/// ```
/// assert_eq!(s2l2::envmap::exr::MAPPING_ATTRIBUTE, "s2l2:mapping");
/// ```
pub const MAPPING_ATTRIBUTE: &str = "s2l2:mapping";

/// The largest image [`read()`] accepts, in pixels (`width · height`): 2²⁸, 16 times a
/// 4096 × 4096 map. A header that declares more is rejected before any pixel is decoded.
///
/// ```
/// use s2l2::envmap::exr::MAX_PIXELS;
/// assert_eq!(MAX_PIXELS, 16 * 4096 * 4096);
/// ```
pub const MAX_PIXELS: usize = 1 << 28;

/// Why an EXR file could not be read or written.
///
/// ```
/// use s2l2::envmap::{exr::{self, ExrError}, StokesImage};
/// let dir = std::env::temp_dir().join(format!("s2l2-doc-exrerror-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// assert!(matches!(exr::read(&dir.join("missing.exr")), Err(ExrError::Io { .. })));
/// std::fs::write(dir.join("text.exr"), b"not an image").unwrap();
/// assert!(matches!(exr::read(&dir.join("text.exr")), Err(ExrError::Format { .. })));
/// let img = StokesImage::zeros(1, 1, &["S.0"]).unwrap();
/// assert!(matches!(exr::write(&dir.join("bad.exr"), &img, None), Err(ExrError::ChannelName { .. })));
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug)]
#[non_exhaustive]
pub enum ExrError {
    /// Opening, reading, writing, syncing or renaming a file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The OpenEXR decoder or encoder rejected the file (malformed, truncated, not an EXR file,
    /// or an unsupported feature such as deep data).
    Format {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The first layer's data window is empty (a defensive check: exr 1.74 normalizes every
    /// window to at least 1 × 1, so its files never produce this).
    ZeroSize {
        /// The file.
        path: PathBuf,
    },
    /// The first layer declares more than [`MAX_PIXELS`] pixels.
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Declared width.
        width: usize,
        /// Declared height.
        height: usize,
    },
    /// No `S0.c` channel: the file holds no Stokes image.
    NoStokesChannels {
        /// The file.
        path: PathBuf,
        /// The channel names found.
        found: Vec<String>,
    },
    /// A colour channel `c` has `S0.c` but lacks this Stokes channel.
    MissingChannel {
        /// The file.
        path: PathBuf,
        /// The missing channel's name, e.g. `S1.G`.
        channel: String,
    },
    /// A Stokes channel holds `u32` samples.
    UnsupportedSampleType {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: String,
    },
    /// A Stokes channel has a different number of samples than `width · height` (e.g. it is
    /// subsampled).
    ChannelSize {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: String,
        /// `width · height`.
        expected: usize,
        /// The number of samples found.
        found: usize,
    },
    /// The [`MAPPING_ATTRIBUTE`] attribute exists but is not a string.
    MappingNotText {
        /// The file.
        path: PathBuf,
    },
    /// On write: the mapping spec has a character outside Latin-1, which EXR text cannot hold.
    MappingNotLatin1,
    /// On write: a channel name is empty or contains `.`.
    ChannelName {
        /// The offending name.
        name: String,
    },
    /// On write with [`Sample::F16`]: a finite value whose magnitude rounds above the largest
    /// half float (65504; from 65520 on, rounding gives ±∞). Refused rather than written as ∞
    /// or clamped: either would change the Stokes vector (and an ∞ radiance in a Mitsuba
    /// emitter). Write `f32` instead.
    HalfOverflow {
        /// The Stokes channel, e.g. `S0.R`.
        channel: String,
        /// Column.
        x: usize,
        /// Row (from the top).
        y: usize,
        /// The value.
        value: f32,
    },
    /// On write: more than one compression thread was asked for, but the crate was built
    /// without its `rayon` feature.
    NoParallelism {
        /// The threads asked for.
        threads: usize,
    },
    /// A Stokes set's pattern has no `%d`, or more than one, in its file name
    /// ([`set_file`]).
    SetPattern {
        /// The pattern.
        pattern: PathBuf,
    },
    /// A file of a Stokes set differs from file 0 in size or channel names.
    SetMismatch {
        /// The file.
        path: PathBuf,
        /// File 0's size and channels.
        expected: String,
        /// This file's.
        found: String,
    },
    /// The pixel data does not form a [`StokesImage`].
    Image(ImageError),
}

impl core::fmt::Display for ExrError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ExrError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            ExrError::Format { path, message } => {
                write!(
                    f,
                    "{}: not a readable OpenEXR file: {message}",
                    path.display()
                )
            }
            ExrError::ZeroSize { path } => write!(f, "{}: image has zero size", path.display()),
            ExrError::TooLarge {
                path,
                width,
                height,
            } => write!(
                f,
                "{}: declared size {width}x{height} exceeds the limit of {MAX_PIXELS} pixels",
                path.display()
            ),
            ExrError::NoStokesChannels { path, found } => write!(
                f,
                "{}: no Stokes channels (S0.R, S0.Y, ...); channels found: [{}]",
                path.display(),
                found.join(", ")
            ),
            ExrError::MissingChannel { path, channel } => {
                write!(f, "{}: missing Stokes channel {channel}", path.display())
            }
            ExrError::UnsupportedSampleType { path, channel } => write!(
                f,
                "{}: channel {channel} holds u32 samples (f16 or f32 needed)",
                path.display()
            ),
            ExrError::ChannelSize {
                path,
                channel,
                expected,
                found,
            } => write!(
                f,
                "{}: channel {channel} has {found} samples, expected {expected}",
                path.display()
            ),
            ExrError::MappingNotText { path } => write!(
                f,
                "{}: attribute {MAPPING_ATTRIBUTE} is not a string",
                path.display()
            ),
            ExrError::MappingNotLatin1 => write!(
                f,
                "mapping spec has characters outside Latin-1 (EXR text cannot hold them)"
            ),
            ExrError::ChannelName { name } => {
                write!(f, "channel name {name:?} is empty or contains '.'")
            }
            ExrError::HalfOverflow {
                channel,
                x,
                y,
                value,
            } => write!(
                f,
                "{channel} at ({x}, {y}) is {value}, beyond the half-float range (|v| < 65520); \
                 write f32 instead"
            ),
            ExrError::NoParallelism { threads } => write!(
                f,
                "{threads} compression threads need the rayon feature of s2l2"
            ),
            ExrError::SetPattern { pattern } => write!(
                f,
                "{}: a Stokes set's file name needs exactly one {SET_PLACEHOLDER} \
                 (replaced by 0, 1, 2, 3)",
                pattern.display()
            ),
            ExrError::SetMismatch {
                path,
                expected,
                found,
            } => write!(
                f,
                "{}: is {found}, but file 0 of its Stokes set is {expected}",
                path.display()
            ),
            ExrError::Image(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ExrError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ExrError::Io { source, .. } => Some(source),
            ExrError::Image(e) => Some(e),
            _ => None,
        }
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ExrError + '_ {
    move |source| ExrError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn format_err(path: &Path, e: exr::error::Error) -> ExrError {
    match e {
        exr::error::Error::Io(source) if source.kind() != std::io::ErrorKind::UnexpectedEof => {
            ExrError::Io {
                path: path.to_path_buf(),
                source,
            }
        }
        e => ExrError::Format {
            path: path.to_path_buf(),
            message: e.to_string(),
        },
    }
}

fn text_to_string(t: &Text) -> String {
    // EXR text is Latin-1: each byte is one code point.
    t.bytes().iter().map(|&b| char::from(b)).collect()
}

/// Colour-channel order: `R`, `G`, `B` first, then the rest alphabetically.
fn colour_key(c: &str) -> (usize, &str) {
    match c {
        "R" => (0, ""),
        "G" => (1, ""),
        "B" => (2, ""),
        other => (3, other),
    }
}

/// Reads a Stokes image and its mapping spec (the [`MAPPING_ATTRIBUTE`] string, if present).
/// See the module docs for the layout. Never panics on malformed input: every defect is an
/// [`ExrError`].
///
/// ```
/// use s2l2::envmap::{exr, StokesImage};
/// let dir = std::env::temp_dir().join(format!("s2l2-doc-exrread-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("y.exr");
/// let img = StokesImage::from_data(1, 1, vec!["Y".into()], vec![2.0, 1.0, 0.0, -1.0]).unwrap();
/// exr::write(&path, &img, None).unwrap();
/// let (back, mapping) = exr::read(&path).unwrap();
/// assert_eq!((back.channels(), back.get(0, 0, 0)), (img.channels(), [2.0, 1.0, 0.0, -1.0]));
/// assert_eq!(mapping, None);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn read(path: &Path) -> Result<(StokesImage, Option<String>), ExrError> {
    let file = decode(path)?;
    let names = file.names();
    let mut colours: Vec<&str> = names.iter().filter_map(|c| c.strip_prefix("S0.")).collect();
    if colours.is_empty() {
        return Err(ExrError::NoStokesChannels {
            path: path.to_path_buf(),
            found: names.clone(),
        });
    }
    colours.sort_by_key(|c| colour_key(c));
    let mut data = file.buffer(colours.len())?;
    for (ci, colour) in colours.iter().enumerate() {
        for k in 0..4 {
            let name = format!("S{k}.{colour}");
            let idx =
                names
                    .iter()
                    .position(|c| *c == name)
                    .ok_or_else(|| ExrError::MissingChannel {
                        path: path.to_path_buf(),
                        channel: name.clone(),
                    })?;
            file.copy_channel(idx, &mut data, colours.len(), ci, k)?;
        }
    }
    let mapping = file.mapping()?;
    let channels = colours.iter().map(|c| (*c).to_string()).collect();
    let img =
        StokesImage::from_data(file.width, file.height, channels, data).map_err(ExrError::Image)?;
    Ok((img, mapping))
}

/// The first valid layer of a file, decoded after its declared size was checked.
pub(super) struct Decoded<'a> {
    path: &'a Path,
    image: Image<Layer<AnyChannels<FlatSamples>>>,
    pub(super) width: usize,
    pub(super) height: usize,
}

/// Opens and decodes `path` (every layer's declared size is checked against
/// [`MAX_PIXELS`] before any pixel is decoded).
pub(super) fn decode(path: &Path) -> Result<Decoded<'_>, ExrError> {
    let file = File::open(path).map_err(io_err(path))?;
    let mut reader = BufReader::new(file);

    // Check the declared size before decoding anything.
    let meta = MetaData::read_from_buffered(&mut reader, false).map_err(|e| format_err(path, e))?;
    if meta.headers.is_empty() {
        return Err(ExrError::Format {
            path: path.to_path_buf(),
            message: "no header".into(),
        });
    }
    // Every layer is checked (conservative: only the first valid one is decoded).
    for header in &meta.headers {
        let (w, h) = (header.layer_size.width(), header.layer_size.height());
        if w == 0 || h == 0 {
            return Err(ExrError::ZeroSize {
                path: path.to_path_buf(),
            });
        }
        if w.checked_mul(h).is_none_or(|n| n > MAX_PIXELS) {
            return Err(ExrError::TooLarge {
                path: path.to_path_buf(),
                width: w,
                height: h,
            });
        }
    }
    drop(meta);
    reader.seek(SeekFrom::Start(0)).map_err(io_err(path))?;

    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .non_parallel()
        .from_buffered(reader)
        .map_err(|e| format_err(path, e))?;
    let (width, height) = (
        image.layer_data.size.width(),
        image.layer_data.size.height(),
    );
    if width == 0 || height == 0 {
        return Err(ExrError::ZeroSize {
            path: path.to_path_buf(),
        });
    }
    if width.checked_mul(height).is_none_or(|n| n > MAX_PIXELS) {
        return Err(ExrError::TooLarge {
            path: path.to_path_buf(),
            width,
            height,
        });
    }
    Ok(Decoded {
        path,
        image,
        width,
        height,
    })
}

impl Decoded<'_> {
    /// The channel names, in the file's (alphabetical) order.
    pub(super) fn names(&self) -> Vec<String> {
        let list = &self.image.layer_data.channel_data.list;
        list.iter().map(|c| text_to_string(&c.name)).collect()
    }

    /// A zeroed buffer for `nc` colour channels of Stokes vectors (`w · h · nc · 4`).
    pub(super) fn buffer(&self, nc: usize) -> Result<Vec<f32>, ExrError> {
        let total = (self.width * self.height)
            .checked_mul(nc)
            .and_then(|v| v.checked_mul(4))
            .ok_or(ExrError::TooLarge {
                path: self.path.to_path_buf(),
                width: self.width,
                height: self.height,
            })?;
        Ok(vec![0.0f32; total])
    }

    /// Copies channel `idx` into Stokes component `k` of colour channel `ci` of `data`
    /// (`nc` colour channels; `f16` widened exactly; `u32` and subsampled channels refused).
    pub(super) fn copy_channel(
        &self,
        idx: usize,
        data: &mut [f32],
        nc: usize,
        ci: usize,
        k: usize,
    ) -> Result<(), ExrError> {
        let channel = &self.image.layer_data.channel_data.list[idx];
        let name = || text_to_string(&channel.name);
        let n = self.width * self.height;
        let len = match &channel.sample_data {
            FlatSamples::F16(v) => v.len(),
            FlatSamples::F32(v) => v.len(),
            FlatSamples::U32(_) => {
                return Err(ExrError::UnsupportedSampleType {
                    path: self.path.to_path_buf(),
                    channel: name(),
                })
            }
        };
        if len != n {
            return Err(ExrError::ChannelSize {
                path: self.path.to_path_buf(),
                channel: name(),
                expected: n,
                found: len,
            });
        }
        let out = data.iter_mut().skip(ci * 4 + k).step_by(nc * 4);
        match &channel.sample_data {
            FlatSamples::F16(v) => out.zip(v).for_each(|(o, s)| *o = s.to_f32()),
            FlatSamples::F32(v) => out.zip(v).for_each(|(o, s)| *o = *s),
            FlatSamples::U32(_) => unreachable!("rejected above"),
        }
        Ok(())
    }

    /// The [`MAPPING_ATTRIBUTE`] string of the layer (or of the file), if any.
    pub(super) fn mapping(&self) -> Result<Option<String>, ExrError> {
        let key = Text::from_slice_unchecked(MAPPING_ATTRIBUTE.as_bytes());
        let attr = (self.image.layer_data.attributes.other.get(&key))
            .or_else(|| self.image.attributes.other.get(&key));
        match attr {
            None => Ok(None),
            Some(AttributeValue::Text(t)) => Ok(Some(text_to_string(t))),
            Some(_) => Err(ExrError::MappingNotText {
                path: self.path.to_path_buf(),
            }),
        }
    }
}

/// The compression of a written file (OpenEXR's methods that the `exr` crate encodes).
///
/// Lossless for every sample type: [`None`](Self::None), [`Rle`](Self::Rle),
/// [`Zips`](Self::Zips), [`Zip`](Self::Zip), [`Piz`](Self::Piz). Lossy:
/// [`Pxr24`](Self::Pxr24) rounds `f32` to 24 bits (lossless for `f16`); [`B44`](Self::B44) and
/// [`B44a`](Self::B44a) are lossy for `f16` and store `f32` uncompressed.
///
/// ```
/// use s2l2::envmap::exr::{Compression, Sample};
/// assert_eq!("piz".parse::<Compression>(), Ok(Compression::Piz));
/// assert_eq!(Compression::default(), Compression::Zip);
/// assert!(Compression::Zips.is_lossless_for(Sample::F16));
/// assert!(!Compression::Pxr24.is_lossless_for(Sample::F32));
/// assert!(Compression::Pxr24.is_lossless_for(Sample::F16));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Compression {
    /// No compression.
    None,
    /// Run-length encoding, one scan line per block.
    Rle,
    /// zlib, one scan line per block (OpenEXR's `ZIPS`).
    Zips,
    /// zlib, 16 scan lines per block (OpenEXR's `ZIP`; the default).
    #[default]
    Zip,
    /// Wavelet + Huffman, 32 scan lines per block.
    Piz,
    /// `f32` rounded to 24 bits, then zlib, 16 scan lines per block.
    Pxr24,
    /// 4 × 4 blocks of `f16` packed to 14 bytes, 32 scan lines per block.
    B44,
    /// [`B44`](Self::B44), and uniform blocks packed to 3 bytes.
    B44a,
}

impl Compression {
    /// Every method, in the order above.
    pub const ALL: [Compression; 8] = [
        Self::None,
        Self::Rle,
        Self::Zips,
        Self::Zip,
        Self::Piz,
        Self::Pxr24,
        Self::B44,
        Self::B44a,
    ];

    /// The lower-case name (`none`, `rle`, `zips`, `zip`, `piz`, `pxr24`, `b44`, `b44a`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Rle => "rle",
            Self::Zips => "zips",
            Self::Zip => "zip",
            Self::Piz => "piz",
            Self::Pxr24 => "pxr24",
            Self::B44 => "b44",
            Self::B44a => "b44a",
        }
    }

    /// Whether reading back gives the written samples of type `sample` bit for bit.
    #[must_use]
    pub fn is_lossless_for(self, sample: Sample) -> bool {
        match self {
            Self::Pxr24 => sample == Sample::F16,
            Self::B44 | Self::B44a => sample == Sample::F32,
            _ => true,
        }
    }

    fn to_exr(self) -> exr::compression::Compression {
        use exr::compression::Compression as C;
        match self {
            Self::None => C::Uncompressed,
            Self::Rle => C::RLE,
            Self::Zips => C::ZIP1,
            Self::Zip => C::ZIP16,
            Self::Piz => C::PIZ,
            Self::Pxr24 => C::PXR24,
            Self::B44 => C::B44,
            Self::B44a => C::B44A,
        }
    }
}

impl core::fmt::Display for Compression {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for Compression {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Self::ALL.iter().map(|c| c.name()).collect();
                format!("unknown compression {s:?} (expected {})", names.join(", "))
            })
    }
}

/// The sample type of the written channels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Sample {
    /// 32-bit floats: every value exactly.
    #[default]
    F32,
    /// 16-bit half floats (Mitsuba 3's `hdrfilm` default), each value rounded to nearest
    /// (ties to even), as Mitsuba and OpenEXR round. Half has an 11-bit significand: for
    /// |v| in the normal range [2⁻¹⁴, 65504] the relative error is at most 2⁻¹¹; below 2⁻¹⁴
    /// values become subnormal halves with absolute error at most 2⁻²⁵ (|v| ≤ 2⁻²⁵ becomes
    /// ±0). ±∞ and NaN stay ±∞ and NaN; a finite value with |v| ≥ 65520 (which would round
    /// to ±∞) is refused ([`ExrError::HalfOverflow`]).
    F16,
}

/// How [`write_with()`] writes: compression, sample type, threads.
///
/// ```
/// use s2l2::envmap::exr::{Compression, Sample, WriteOptions};
/// let o = WriteOptions::default();
/// assert_eq!((o.compression, o.sample, o.threads), (Compression::Zip, Sample::F32, 1));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct WriteOptions {
    /// The compression (default [`Compression::Zip`]).
    pub compression: Compression,
    /// The sample type of every channel (default [`Sample::F32`]).
    pub sample: Sample,
    /// Threads that compress blocks (default 1: on the calling thread). More than one needs
    /// the crate's `rayon` feature (else [`ExrError::NoParallelism`]); they run on a pool of
    /// exactly this size, built for the call. The file's bytes are the same for every count.
    pub threads: usize,
}

impl Default for WriteOptions {
    fn default() -> Self {
        Self {
            compression: Compression::Zip,
            sample: Sample::F32,
            threads: 1,
        }
    }
}

/// Writes `img` (channels `S{k}.{c}` in `f32`, plus `c` = `s0`), with `mapping` in the
/// [`MAPPING_ATTRIBUTE`] string attribute, atomically: a temporary file in `path`'s folder is
/// written, synced and renamed over `path`. On error the temporary file is removed and `path`
/// is untouched. The same as [`write_with()`] with [`WriteOptions::default()`] (ZIP, `f32`,
/// one thread).
///
/// ```
/// use s2l2::envmap::{exr, StokesImage};
/// let dir = std::env::temp_dir().join(format!("s2l2-doc-exrwrite-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("map.exr");
/// let old = StokesImage::zeros(2, 1, &["Y"]).unwrap();
/// exr::write(&path, &old, Some("hemispheres")).unwrap();
/// // A failed write leaves the old file as it was, and no temporary file behind.
/// let bad = StokesImage::zeros(2, 1, &[""]).unwrap();
/// assert!(exr::write(&path, &bad, None).is_err());
/// assert_eq!(exr::read(&path).unwrap(), (old, Some("hemispheres".to_string())));
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write(path: &Path, img: &StokesImage, mapping: Option<&str>) -> Result<(), ExrError> {
    write_with(path, img, mapping, &WriteOptions::default())
}

/// [`write()`] with a chosen compression, sample type and number of compression threads.
///
/// ```
/// use s2l2::envmap::{exr::{self, Compression, ExrError, Sample, WriteOptions}, StokesImage};
/// let dir = std::env::temp_dir().join(format!("s2l2-doc-exrwith-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("half.exr");
/// let mut img = StokesImage::zeros(3, 1, &["Y"]).unwrap();
/// img.set(0, 0, 0, [1.0 / 3.0, 0.25, -0.125, 0.0]);
/// let o = WriteOptions { compression: Compression::Piz, sample: Sample::F16, threads: 1 };
/// exr::write_with(&path, &img, None, &o).unwrap();
/// let s0 = exr::read(&path).unwrap().0.get(0, 0, 0)[0];
/// assert!((s0 - 1.0 / 3.0).abs() <= (1.0 / 3.0) * 2f32.powi(-11));
/// img.set(2, 0, 0, [7.0e4, 0.0, 0.0, 0.0]); // beyond 65504
/// assert!(matches!(
///     exr::write_with(&path, &img, None, &o),
///     Err(ExrError::HalfOverflow { x: 2, y: 0, .. })
/// ));
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_with(
    path: &Path,
    img: &StokesImage,
    mapping: Option<&str>,
    options: &WriteOptions,
) -> Result<(), ExrError> {
    check_channel_names(img)?;
    let nc = img.channels().len();
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
    for (ci, c) in img.channels().iter().enumerate() {
        let planes = (0..4)
            .map(|k| {
                let values = img.data().iter().skip(ci * 4 + k).step_by(nc * 4).copied();
                samples(values, img.width(), options.sample, || format!("S{k}.{c}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        list.push(AnyChannel::new(channel_name(c, c)?, planes[0].clone()));
        for (k, samples) in planes.into_iter().enumerate() {
            list.push(AnyChannel::new(
                channel_name(&format!("S{k}.{c}"), c)?,
                samples,
            ));
        }
    }
    write_layer(path, img.width(), img.height(), list, mapping, options)
}

/// Every channel name of `img` is non-empty and without `.` (else [`ExrError::ChannelName`]).
pub(super) fn check_channel_names(img: &StokesImage) -> Result<(), ExrError> {
    match img
        .channels()
        .iter()
        .find(|n| n.is_empty() || n.contains('.'))
    {
        Some(name) => Err(ExrError::ChannelName { name: name.clone() }),
        None => Ok(()),
    }
}

/// An EXR channel name (`ChannelName` naming the image channel `c` when not Latin-1).
pub(super) fn channel_name(name: &str, c: &str) -> Result<Text, ExrError> {
    Text::new_or_none(name).ok_or(ExrError::ChannelName {
        name: c.to_string(),
    })
}

/// The samples of one channel of a `w`-wide image in `sample`'s type; `channel` names it in
/// a [`ExrError::HalfOverflow`].
pub(super) fn samples(
    values: impl Iterator<Item = f32>,
    w: usize,
    sample: Sample,
    channel: impl Fn() -> String,
) -> Result<FlatSamples, ExrError> {
    Ok(match sample {
        Sample::F32 => FlatSamples::F32(values.collect()),
        Sample::F16 => {
            let mut out = Vec::new();
            for (i, v) in values.enumerate() {
                let half = f16::from_f32(v);
                if half.is_infinite() && v.is_finite() {
                    return Err(ExrError::HalfOverflow {
                        channel: channel(),
                        x: i % w,
                        y: i / w,
                        value: v,
                    });
                }
                out.push(half);
            }
            FlatSamples::F16(out)
        }
    })
}

/// Writes one layer of `w × h` with `list`'s channels and the mapping attribute, with
/// `options`' compression and threads, atomically.
pub(super) fn write_layer(
    path: &Path,
    w: usize,
    h: usize,
    list: SmallVec<[AnyChannel<FlatSamples>; 4]>,
    mapping: Option<&str>,
    options: &WriteOptions,
) -> Result<(), ExrError> {
    let threads = options.threads.max(1);
    if threads > 1 && cfg!(not(feature = "rayon")) {
        return Err(ExrError::NoParallelism { threads });
    }
    let text = |s: &str| Text::new_or_none(s).ok_or(ExrError::MappingNotLatin1);
    let channels = AnyChannels::sort(list);
    let mut attributes = LayerAttributes::default();
    if let Some(m) = mapping {
        attributes
            .other
            .insert(text(MAPPING_ATTRIBUTE)?, AttributeValue::Text(text(m)?));
    }
    // Increasing line order: the blocks are written in order whatever the thread count.
    let encoding = Encoding {
        compression: options.compression.to_exr(),
        line_order: LineOrder::Increasing,
        ..Encoding::SMALL_LOSSLESS
    };
    let layer = Layer::new(Vec2(w, h), attributes, encoding, channels);
    let image = Image::from_layer(layer);

    write_atomic(path, |file| {
        let mut buf = BufWriter::new(file);
        encode(&image, &mut buf, threads).map_err(|e| format_err(path, e))?;
        buf.flush().map_err(io_err(path))
    })
}

fn encode(
    image: &Image<Layer<AnyChannels<FlatSamples>>>,
    out: &mut (impl Write + Seek),
    threads: usize,
) -> exr::error::UnitResult {
    use exr::block::writer::ChunksWriter;
    use exr::image::write::layers::{LayersWriter, WritableLayers};
    let headers = image.layer_data.infer_headers(&image.attributes);
    let layers = image.layer_data.create_writer(&headers);
    exr::block::write(out, headers, true, move |meta, chunk_writer| {
        let blocks = meta.collect_ordered_block_data(|block_index| {
            layers.extract_uncompressed_block(&meta.headers, block_index)
        });
        #[cfg(feature = "rayon")]
        if threads > 1 {
            let pool = || rayon::ThreadPoolBuilder::new().num_threads(threads).build();
            if let Some(mut parallel) =
                exr::block::writer::ParallelBlocksCompressor::new_with_thread_pool(
                    &meta,
                    &mut *chunk_writer,
                    pool,
                )
            {
                for (index, block) in blocks {
                    parallel.add_block_to_compression_queue(index, block)?;
                }
                return Ok(());
            }
            // exr declines uncompressed files (nothing to do in parallel): sequential.
        }
        #[cfg(not(feature = "rayon"))]
        let _ = threads;
        let mut sequential = chunk_writer.sequential_blocks_compressor(&meta);
        for (index, block) in blocks {
            sequential.compress_block(index, block)?;
        }
        Ok(())
    })
}

/// Temp file next to `path`, filled by `fill`, synced, renamed over `path`.
fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut File) -> Result<(), ExrError>,
) -> Result<(), ExrError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path.file_name().ok_or_else(|| ExrError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "path has no file name"),
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let unique = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    tmp_name.push(format!(".tmp-{}-{unique}", std::process::id()));
    let tmp = dir.join(tmp_name);

    let result = (|| {
        let mut file = File::create(&tmp).map_err(io_err(&tmp))?;
        fill(&mut file)?;
        file.sync_all().map_err(io_err(&tmp))?;
        drop(file);
        std::fs::rename(&tmp, path).map_err(io_err(path))?;
        // Make the rename durable (best effort: some file systems refuse to sync a folder).
        if let Ok(d) = File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

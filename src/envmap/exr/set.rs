//! Stokes sets: a Stokes image as four ordinary EXR files, one per Stokes component, named
//! by a pattern with one `%d` (`sky_s%d.exr` → `sky_s0.exr` … `sky_s3.exr`), as polarsh
//! reads and writes them (`imread_Stk`, `StokesField.from_cubeimage`).
//!
//! # Layout
//!
//! File `k` holds component `s_k` of every colour channel in plain channels (`R`, `G`, `B`,
//! `Y`, …: every channel of its first layer, in the order `R`, `G`, `B` first, then the rest
//! alphabetically). The four files must have the same size and the same channel names.
//! `f16` and `f32` samples are read. The components are numbered from 0, as polarsh's
//! `imread_Stk` and its shipped maps (`cathedral_64_s0.exr` …); polarsh's
//! `StokesField.save_envmap` numbers them from 1 (read those with a copy renamed, or
//! `imread_Stk(base_idx=1)` in polarsh).
//!
//! [`write_set()`] writes each file as [`super::write_with()`] writes one (compression,
//! sample type, threads, atomic replacement of each file; not of the four together), with
//! the mapping spec in [`super::MAPPING_ATTRIBUTE`] of every file; [`read_set()`] returns
//! the attribute of file 0.
//!
//! ```
//! use s2l2::envmap::{exr, StokesImage};
//! let dir = std::env::temp_dir().join(format!("s2l2-doc-set-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let pattern = dir.join("sky_s%d.exr");
//! let mut img = StokesImage::zeros(4, 3, &["R", "G", "B"]).unwrap();
//! img.set(1, 2, 0, [1.0, 0.5, -0.25, 0.125]);
//! exr::write_set(&pattern, &img, Some("cross"), &exr::WriteOptions::default()).unwrap();
//! assert!(dir.join("sky_s3.exr").exists());
//! assert_eq!(exr::read_set(&pattern).unwrap(), (img, Some("cross".to_string())));
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::path::{Path, PathBuf};

use exr::prelude::{AnyChannel, FlatSamples, SmallVec};

use super::{
    channel_name, check_channel_names, colour_key, decode, samples, write_layer, ExrError,
    WriteOptions,
};
use crate::envmap::image::StokesImage;

/// The placeholder of a Stokes set's file pattern.
pub const SET_PLACEHOLDER: &str = "%d";

/// Whether `path` names a Stokes set: its file name contains [`SET_PLACEHOLDER`].
///
/// ```
/// use s2l2::envmap::exr::is_set;
/// assert!(is_set("maps/sky_s%d.exr".as_ref()));
/// assert!(!is_set("maps/sky.exr".as_ref()) && !is_set("a%d/sky.exr".as_ref()));
/// ```
#[must_use]
pub fn is_set(path: &Path) -> bool {
    path.file_name()
        .is_some_and(|f| f.to_string_lossy().contains(SET_PLACEHOLDER))
}

/// The file of component `k` of the set `pattern` (its one `%d` replaced by `k`).
///
/// ```
/// use s2l2::envmap::exr::set_file;
/// let p = set_file("maps/sky_s%d.exr".as_ref(), 2).unwrap();
/// assert_eq!(p, std::path::PathBuf::from("maps/sky_s2.exr"));
/// assert!(set_file("sky_%d_s%d.exr".as_ref(), 0).is_err()); // two placeholders
/// assert!(set_file("sky.exr".as_ref(), 0).is_err());
/// ```
pub fn set_file(pattern: &Path, k: usize) -> Result<PathBuf, ExrError> {
    let bad = || ExrError::SetPattern {
        pattern: pattern.to_path_buf(),
    };
    let name = pattern
        .file_name()
        .and_then(|f| f.to_str())
        .ok_or_else(bad)?;
    if name.matches(SET_PLACEHOLDER).count() != 1 {
        return Err(bad());
    }
    Ok(pattern.with_file_name(name.replace(SET_PLACEHOLDER, &k.to_string())))
}

/// Reads a Stokes set (see the module docs) and the mapping attribute of its file 0.
pub fn read_set(pattern: &Path) -> Result<(StokesImage, Option<String>), ExrError> {
    let paths = (0..4)
        .map(|k| set_file(pattern, k))
        .collect::<Result<Vec<_>, _>>()?;
    let colours = |names: &[String]| {
        let mut c = names.to_vec();
        c.sort_by(|a, b| colour_key(a).cmp(&colour_key(b)));
        c
    };
    // File 0 fixes the size, the channels and the mapping; it is decoded once.
    let mut first = Some(decode(&paths[0])?);
    let file0 = first.as_ref().expect("decoded");
    let (w, h, names) = (file0.width, file0.height, colours(&file0.names()));
    let mapping = file0.mapping()?;
    let mut data = file0.buffer(names.len())?;
    for (k, path) in paths.iter().enumerate() {
        let file = match first.take() {
            Some(file0) => file0,
            None => decode(path)?,
        };
        let all = file.names();
        if (file.width, file.height) != (w, h) || colours(&all) != names {
            return Err(ExrError::SetMismatch {
                path: path.clone(),
                expected: format!("{w}x{h} [{}]", names.join(", ")),
                found: format!(
                    "{}x{} [{}]",
                    file.width,
                    file.height,
                    colours(&all).join(", ")
                ),
            });
        }
        for (ci, c) in names.iter().enumerate() {
            let idx = all.iter().position(|n| n == c).expect("the same names");
            file.copy_channel(idx, &mut data, names.len(), ci, k)?;
        }
    }
    let img = StokesImage::from_data(w, h, names, data).map_err(ExrError::Image)?;
    Ok((img, mapping))
}

/// Writes `img` as a Stokes set (see the module docs), with `options` for each file.
pub fn write_set(
    pattern: &Path,
    img: &StokesImage,
    mapping: Option<&str>,
    options: &WriteOptions,
) -> Result<(), ExrError> {
    let paths = (0..4)
        .map(|k| set_file(pattern, k))
        .collect::<Result<Vec<_>, _>>()?;
    check_channel_names(img)?;
    let nc = img.channels().len();
    // Every file's samples first: a value beyond the half range writes no file.
    let mut files = Vec::with_capacity(4);
    for k in 0..4 {
        let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
        for (ci, c) in img.channels().iter().enumerate() {
            let values = img.data().iter().skip(ci * 4 + k).step_by(nc * 4).copied();
            let s = samples(values, img.width(), options.sample, || format!("S{k}.{c}"))?;
            list.push(AnyChannel::new(channel_name(c, c)?, s));
        }
        files.push(list);
    }
    for (path, list) in paths.iter().zip(files) {
        write_layer(path, img.width(), img.height(), list, mapping, options)?;
    }
    Ok(())
}

/// [`read_set()`] where `path` [`is_set`], else [`super::read()`].
///
/// ```
/// use s2l2::envmap::exr;
/// # let dir = std::env::temp_dir().join(format!("s2l2-doc-readany-{}", std::process::id()));
/// # std::fs::create_dir_all(&dir).unwrap();
/// # let img = s2l2::envmap::StokesImage::zeros(2, 1, &["Y"]).unwrap();
/// # let o = exr::WriteOptions::default();
/// exr::write_any(&dir.join("one.exr"), &img, None, &o).unwrap();
/// exr::write_any(&dir.join("four_s%d.exr"), &img, None, &o).unwrap();
/// assert_eq!(exr::read_any(&dir.join("one.exr")).unwrap().0, img);
/// assert_eq!(exr::read_any(&dir.join("four_s%d.exr")).unwrap().0, img);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn read_any(path: &Path) -> Result<(StokesImage, Option<String>), ExrError> {
    if is_set(path) {
        read_set(path)
    } else {
        super::read(path)
    }
}

/// [`write_set()`] where `path` [`is_set`], else [`super::write_with()`].
pub fn write_any(
    path: &Path,
    img: &StokesImage,
    mapping: Option<&str>,
    options: &WriteOptions,
) -> Result<(), ExrError> {
    if is_set(path) {
        write_set(path, img, mapping, options)
    } else {
        super::write_with(path, img, mapping, options)
    }
}

//! `s2l2 envmap show`: PNG panels of a Stokes image, as in Figures 2 and 3 of the paper.
//!
//! Six 8-bit PNG panels, each the size of the image, in the image's own frame field:
//!
//! | panel | quantity | colours |
//! |---|---|---|
//! | `s0` | intensity, tone-mapped | RGB images in colour (each channel's `s0`), else grey |
//! | `s1`, `s2`, `s3` | the Stokes component | `colorous::RED_BLUE`: −m red, 0 white, +m blue |
//! | `dolp` | `√(s1² + s2²) / s0`, clamped to [0, 1] | `colorous::VIRIDIS`: 0 dark purple, 1 yellow |
//! | `aolp` | `χ = ½ atan2(s2, s1)` mod π (from x̂ towards ŷ) | `colorous::SINEBOW`, cyclic: χ = 0 and π the same colour |
//!
//! Panels other than `s0` show one Stokes vector per pixel: for an `R, G, B` image its
//! luminance `0.2126 R + 0.7152 G + 0.0722 B` (Rec. 709, the primaries of Mitsuba's linear
//! sRGB; Stokes vectors are linear, so this is the Stokes vector of the luminance), for any
//! other set of channels their mean.
//!
//! Scales: the tone map divides every channel by `p`, the 99th percentile of the finite
//! positive `s0` values (for colour, of each pixel's largest channel, so that saturated
//! colours are not clipped), clamps to [0, 1] and applies the sRGB transfer curve. The signed panels share one symmetric range `[−m, m]`, `m` = the
//! largest finite `|s1|`, `|s2|`, `|s3|` of the image (so that the three are comparable; a
//! zero image gets `m = 1`). Pixels whose value is undefined (non-finite input; `s0 ≤ 0` for
//! DoLP and AoLP; `s1 = s2 = 0` for AoLP) are drawn in the no-data grey [`NO_DATA`].

use std::path::{Path, PathBuf};

use s2l2::envmap::StokesImage;

/// The colour of undefined pixels (mid grey).
pub const NO_DATA: [u8; 3] = [128, 128, 128];

/// The panel names, in the order written.
pub const PANELS: [&str; 6] = ["s0", "s1", "s2", "s3", "dolp", "aolp"];

/// Writes the six panels of `img` into `dir` as `{prefix}_{panel}.png` (`{panel}.png` when
/// `prefix` is empty), each atomically, and returns their paths in [`PANELS`] order. `dir` is
/// created if it does not exist.
pub fn write_panels(img: &StokesImage, dir: &Path, prefix: &str) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let panels = render_panels(img);
    let mut paths = Vec::with_capacity(panels.len());
    for (name, rgb) in PANELS.iter().zip(&panels) {
        let file = if prefix.is_empty() {
            format!("{name}.png")
        } else {
            format!("{prefix}_{name}.png")
        };
        let path = dir.join(file);
        let png = encode_png(img.width(), img.height(), rgb)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        crate::atomic::write_atomic(&path, &png).map_err(|e| format!("{}: {e}", path.display()))?;
        paths.push(path);
    }
    Ok(paths)
}

/// The six panels as RGB8 buffers (`width · height · 3` bytes, rows from the top), in
/// [`PANELS`] order.
pub fn render_panels(img: &StokesImage) -> Vec<Vec<u8>> {
    let (w, h) = (img.width(), img.height());
    let n = w * h;
    let weights = channel_weights(img.channels());
    // The one Stokes vector per pixel used by every panel but `s0`.
    let stokes: Vec<[f32; 4]> = (0..n)
        .map(|i| {
            let px = img.pixel(i % w, i / w);
            let mut s = [0.0f32; 4];
            for (c, wt) in weights.iter().enumerate() {
                for k in 0..4 {
                    s[k] += wt * px[4 * c + k];
                }
            }
            s
        })
        .collect();

    vec![
        s0_panel(img, &stokes),
        signed_panel(&stokes, 1),
        signed_panel(&stokes, 2),
        signed_panel(&stokes, 3),
        stokes.iter().flat_map(|s| dolp_colour(*s)).collect(),
        stokes.iter().flat_map(|s| aolp_colour(*s)).collect(),
    ]
}

fn is_rgb(channels: &[String]) -> bool {
    channels.iter().map(String::as_str).eq(["R", "G", "B"])
}

/// Luminance weights for `R, G, B`; equal weights otherwise.
fn channel_weights(channels: &[String]) -> Vec<f32> {
    if is_rgb(channels) {
        vec![0.2126, 0.7152, 0.0722]
    } else {
        vec![1.0 / channels.len() as f32; channels.len()]
    }
}

fn srgb_encode(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let e = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (e * 255.0 + 0.5) as u8
}

/// The 99th percentile of the finite positive values (`None` if there are none).
fn percentile_99(values: impl Iterator<Item = f32>) -> Option<f32> {
    let mut v: Vec<f32> = values.filter(|x| x.is_finite() && *x > 0.0).collect();
    if v.is_empty() {
        return None;
    }
    let k = ((v.len() - 1) as f64 * 0.99).round() as usize;
    let (_, kth, _) = v.select_nth_unstable_by(k, f32::total_cmp);
    Some(*kth)
}

fn s0_panel(img: &StokesImage, stokes: &[[f32; 4]]) -> Vec<u8> {
    let w = img.width();
    let colour = is_rgb(img.channels());
    let scale = if colour {
        percentile_99((0..stokes.len()).map(|i| {
            let px = img.pixel(i % w, i / w);
            px[0].max(px[4]).max(px[8])
        }))
    } else {
        percentile_99(stokes.iter().map(|s| s[0]))
    }
    .unwrap_or(1.0);
    let mut out = Vec::with_capacity(stokes.len() * 3);
    for (i, s) in stokes.iter().enumerate() {
        if colour {
            let px = img.pixel(i % w, i / w);
            let rgb = [px[0], px[4], px[8]];
            if rgb.iter().all(|v| v.is_finite()) {
                out.extend(rgb.map(|v| srgb_encode(v / scale)));
            } else {
                out.extend(NO_DATA);
            }
        } else if s[0].is_finite() {
            out.extend([srgb_encode(s[0] / scale); 3]);
        } else {
            out.extend(NO_DATA);
        }
    }
    out
}

/// The symmetric range `m` of the signed panels: the largest finite `|s1|, |s2|, |s3|`.
fn signed_range(stokes: &[[f32; 4]]) -> f32 {
    let m = stokes
        .iter()
        .flat_map(|s| s[1..].iter().copied())
        .filter(|v| v.is_finite())
        .fold(0.0f32, |a, v| a.max(v.abs()));
    if m > 0.0 {
        m
    } else {
        1.0
    }
}

fn signed_panel(stokes: &[[f32; 4]], k: usize) -> Vec<u8> {
    let m = signed_range(stokes);
    stokes.iter().flat_map(|s| signed_colour(s[k], m)).collect()
}

/// `v ∈ [−m, m]` on `RED_BLUE` (−m → red end, +m → blue end).
fn signed_colour(v: f32, m: f32) -> [u8; 3] {
    if !v.is_finite() {
        return NO_DATA;
    }
    let t = (0.5 + 0.5 * f64::from(v / m)).clamp(0.0, 1.0);
    colorous::RED_BLUE.eval_continuous(t).as_array()
}

fn dolp_colour(s: [f32; 4]) -> [u8; 3] {
    let d = s[1].hypot(s[2]) / s[0];
    if s[0].is_nan() || s[0] <= 0.0 || !d.is_finite() {
        return NO_DATA;
    }
    colorous::VIRIDIS
        .eval_continuous(f64::from(d).clamp(0.0, 1.0))
        .as_array()
}

/// The angle of linear polarization `½ atan2(s2, s1)` mod π, in `[0, π)`, or `None` where
/// it is undefined.
fn aolp(s: [f32; 4]) -> Option<f64> {
    let (s1, s2) = (f64::from(s[1]), f64::from(s[2]));
    let undefined = s[0].is_nan() || s[0] <= 0.0 || (s1 == 0.0 && s2 == 0.0);
    if undefined || !s1.is_finite() || !s2.is_finite() {
        return None;
    }
    Some((0.5 * s2.atan2(s1)).rem_euclid(std::f64::consts::PI))
}

fn aolp_colour(s: [f32; 4]) -> [u8; 3] {
    match aolp(s) {
        Some(chi) => colorous::SINEBOW
            .eval_continuous((chi / std::f64::consts::PI).clamp(0.0, 1.0))
            .as_array(),
        None => NO_DATA,
    }
}

fn encode_png(w: usize, h: usize, rgb: &[u8]) -> Result<Vec<u8>, String> {
    let too_large = |_| format!("{w}x{h} is too large for PNG");
    let (pw, ph) = (
        u32::try_from(w).map_err(too_large)?,
        u32::try_from(h).map_err(too_large)?,
    );
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, pw, ph);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_channel(pixels: &[[f32; 4]], w: usize) -> StokesImage {
        let data = pixels.iter().flatten().copied().collect();
        StokesImage::from_data(w, pixels.len() / w, vec!["Y".into()], data).unwrap()
    }

    #[test]
    fn panels_have_the_image_size_and_colormap_ends() {
        // Pixel 0: fully polarized along x̂ (s1 = +s0): s1 at +m (blue end), DoLP 1 (yellow),
        // AoLP 0. Pixel 1: along ŷ (s1 = −s0): red end, AoLP π/2. Pixel 2: right circular
        // (s3 = +s0): s3 blue end, DoLP 0, AoLP undefined. Pixel 3: +45° (s2 = +s0).
        let px = [
            [1.0, 1.0, 0.0, 0.0],
            [1.0, -1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [f32::NAN, 0.0, 0.0, 0.0],
        ];
        let img = one_channel(&px, 3);
        let p = render_panels(&img);
        assert_eq!(p.len(), PANELS.len());
        for panel in &p {
            assert_eq!(panel.len(), 3 * 2 * 3);
        }
        let at = |panel: &Vec<u8>, i: usize| [panel[3 * i], panel[3 * i + 1], panel[3 * i + 2]];
        let blue = colorous::RED_BLUE.eval_continuous(1.0).as_array();
        let red = colorous::RED_BLUE.eval_continuous(0.0).as_array();
        let mid = colorous::RED_BLUE.eval_continuous(0.5).as_array();
        assert_eq!(at(&p[1], 0), blue);
        assert_eq!(at(&p[1], 1), red);
        assert_eq!(at(&p[1], 2), mid);
        assert_eq!(at(&p[3], 2), blue);
        assert_eq!(at(&p[2], 3), blue);
        let yellow = colorous::VIRIDIS.eval_continuous(1.0).as_array();
        let purple = colorous::VIRIDIS.eval_continuous(0.0).as_array();
        assert_eq!(at(&p[4], 0), yellow);
        assert_eq!(at(&p[4], 2), purple);
        assert_eq!(at(&p[4], 4), NO_DATA, "s0 = 0: DoLP undefined");
        assert_eq!(
            at(&p[5], 0),
            colorous::SINEBOW.eval_continuous(0.0).as_array()
        );
        assert_eq!(
            at(&p[5], 1),
            colorous::SINEBOW.eval_continuous(0.5).as_array()
        );
        assert_eq!(
            at(&p[5], 3),
            colorous::SINEBOW.eval_continuous(0.25).as_array()
        );
        assert_eq!(at(&p[5], 2), NO_DATA, "circular: AoLP undefined");
        // s0 tone map: the 99th percentile of the positive s0 (all 1) maps to white, 0 to black.
        assert_eq!(at(&p[0], 0), [255; 3]);
        assert_eq!(at(&p[0], 4), [0; 3]);
        assert_eq!(at(&p[0], 5), NO_DATA, "NaN s0");
    }

    #[test]
    fn aolp_is_cyclic_and_measured_from_x_towards_y() {
        use std::f64::consts::PI;
        for deg in [0.0f64, 10.0, 45.0, 89.0, 90.0, 135.0, 179.0] {
            let c = (deg * PI / 90.0).cos() as f32;
            let s = (deg * PI / 90.0).sin() as f32;
            let chi = aolp([1.0, c, s, 0.0]).unwrap();
            let err = (chi - deg.to_radians()).abs();
            assert!(err.min(PI - err) < 1e-6, "{deg}: {chi}");
        }
        // χ just below π and just above 0 get nearly the same colour (cyclic map).
        let a = colorous::SINEBOW.eval_continuous(0.0).as_array();
        let b = colorous::SINEBOW.eval_continuous(1.0).as_array();
        for k in 0..3 {
            assert!(
                (i32::from(a[k]) - i32::from(b[k])).abs() <= 2,
                "{a:?} {b:?}"
            );
        }
    }

    #[test]
    fn rgb_uses_luminance_and_writes_six_files() {
        // R only polarized: luminance s1/s0 = 0.2126.
        let data = vec![
            1.0, 1.0, 0.0, 0.0, // R
            1.0, 0.0, 0.0, 0.0, // G
            1.0, 0.0, 0.0, 0.0, // B
        ];
        let img =
            StokesImage::from_data(1, 1, vec!["R".into(), "G".into(), "B".into()], data).unwrap();
        let p = render_panels(&img);
        let d = colorous::VIRIDIS.eval_continuous(0.2126).as_array();
        assert_eq!(&p[4][..3], &d);
        let dir = std::env::temp_dir()
            .join(format!("s2l2-show-{}", std::process::id()))
            .join("new");
        let paths = write_panels(&img, &dir, "t").unwrap();
        assert_eq!(paths.len(), 6);
        for (path, name) in paths.iter().zip(PANELS) {
            assert_eq!(path.file_name().unwrap(), format!("t_{name}.png").as_str());
            let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
            let reader = dec.read_info().unwrap();
            assert_eq!((reader.info().width, reader.info().height), (1, 1));
        }
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }
}

//! The histograms of Figure 1 (b) and (d): three panels (θφ, Duff, S2L2) with
//! log-scale counts, drawn with plotters into a buffer and written as PNG
//! (atomically: `NAME.png.tmp`, then a rename).

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::{output::precision_name, Report, DISTANCE_TITLES, PERTURBATION_ANGLE};

/// DejaVu Sans, subset (see `cli/assets/README.md`).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans-subset.ttf");
const FAMILY: &str = "sans-serif";

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 400;
/// Bins per panel.
const BINS: usize = 50;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is embedded and known to parse (a unit test checks it).
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Why a plot could not be written.
#[derive(Debug)]
pub enum Error {
    /// Drawing failed.
    Draw(String),
    /// Writing the file failed.
    Io(PathBuf, io::Error),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Draw(e) => write!(f, "drawing a plot failed: {e}"),
            Error::Io(path, e) => write!(f, "cannot write {}: {e}", path.display()),
        }
    }
}

impl std::error::Error for Error {}

fn draw<E: std::error::Error>(e: E) -> Error {
    Error::Draw(e.to_string())
}

/// One panel: the values, their x range and its label.
struct Panel<'a> {
    title: &'a str,
    values: &'a [f64],
    range: (f64, f64),
}

/// Writes `DIR/continuity.png` and `DIR/invariance.png` for the experiments the
/// report has; returns the paths written.
pub fn write_all(report: &Report, dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    if report.continuity.is_none() && report.invariance.is_none() {
        return Ok(written);
    }
    fs::create_dir_all(dir).map_err(|e| Error::Io(dir.to_owned(), e))?;
    let precision = precision_name(report.config.precision);
    if let Some(c) = &report.continuity {
        let panels = [0, 1, 2].map(|d| Panel {
            title: DISTANCE_TITLES[d],
            values: &c.maxima[d],
            range: (0.0, 2.0),
        });
        let title = format!(
            "D.1 continuity: max over {} rotations by {PERTURBATION_ANGLE} rad of d(s, R s), {} vectors ({precision})",
            report.config.directions,
            report.vectors()
        );
        let path = dir.join("continuity.png");
        write_png(
            &path,
            &render(&title, "max perturbation distance", &panels)?,
        )?;
        written.push(path);
    }
    if let Some(inv) = &report.invariance {
        let panels = [0, 1, 2].map(|d| {
            let max = inv.maxima[d].iter().copied().fold(0.0, f64::max);
            // Frame distances: 0..2 like (b); S2L2: its own (tiny) range.
            let hi = if d < 2 { 2.0 } else { nice_upper(max) };
            Panel {
                title: DISTANCE_TITLES[d],
                values: &inv.maxima[d],
                range: (0.0, hi),
            }
        });
        let title = format!(
            "D.2 rotation invariance: max over {} rotations of |d(Rs, Rt) − d(s, t)|, {} pairs ({precision})",
            inv.rotations,
            inv.pairs.len()
        );
        let path = dir.join("invariance.png");
        write_png(&path, &render(&title, "max invariance error", &panels)?)?;
        written.push(path);
    }
    Ok(written)
}

/// A round upper bound a little above `max` (1, 2 or 5 times a power of ten).
fn nice_upper(max: f64) -> f64 {
    if max.is_nan() || max <= 0.0 || max.is_infinite() {
        return 1e-15;
    }
    let e = (max * 1.05).log10().floor();
    let p = 10f64.powf(e);
    let m = max * 1.05 / p;
    let f = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|&f| m <= f)
        .unwrap_or(10.0);
    f * p
}

/// Counts of `values` in `BINS` equal bins over `range` (values outside are
/// clamped into the end bins).
fn histogram(values: &[f64], (lo, hi): (f64, f64)) -> [usize; BINS] {
    let mut counts = [0; BINS];
    for &v in values {
        let t = ((v - lo) / (hi - lo) * BINS as f64).floor();
        let b = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, (BINS - 1) as f64)
        };
        counts[b as usize] += 1;
    }
    counts
}

/// Renders the three panels into an RGB buffer.
fn render(title: &str, x_desc: &str, panels: &[Panel<'_>; 3]) -> Result<Vec<u8>, Error> {
    register_font();
    let mut buf = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw)?;
        let root = root.titled(title, (FAMILY, 18)).map_err(draw)?;
        let areas = root.split_evenly((1, 3));
        let top = panels
            .iter()
            .map(|p| histogram(p.values, p.range).into_iter().max().unwrap_or(0))
            .max()
            .unwrap_or(1)
            .max(1);
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, panel, x_desc, top)?;
        }
        root.present().map_err(draw)?;
    }
    Ok(buf)
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    panel: &Panel<'_>,
    x_desc: &str,
    top: usize,
) -> Result<(), Error> {
    let (lo, hi) = panel.range;
    let bottom = 0.5;
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, (FAMILY, 16))
        .margin(8)
        .margin_right(24)
        .x_label_area_size(40)
        .y_label_area_size(48)
        .build_cartesian_2d(lo..hi, (bottom..top as f64 * 2.0).log_scale())
        .map_err(draw)?;
    let small = hi < 1e-3;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(5)
        .x_label_formatter(&|x| {
            if small {
                format!("{x:.1e}")
            } else {
                format!("{x:.1}")
            }
        })
        .y_label_formatter(&|y| format!("{y:.0}"))
        .x_desc(x_desc)
        .y_desc("count")
        .label_style((FAMILY, 12))
        .axis_desc_style((FAMILY, 13))
        .draw()
        .map_err(draw)?;
    let width = (hi - lo) / BINS as f64;
    let counts = histogram(panel.values, panel.range);
    let color = RGBColor(0x1f, 0x77, 0xb4);
    chart
        .draw_series(
            counts
                .iter()
                .enumerate()
                .filter(|(_, &c)| c > 0)
                .map(|(b, &c)| {
                    let x0 = lo + b as f64 * width;
                    Rectangle::new([(x0, bottom), (x0 + width, c as f64)], color.filled())
                }),
        )
        .map_err(draw)?;
    Ok(())
}

/// Encodes RGB `pixels` as PNG and writes them to `path` through `path.tmp`.
fn write_png(path: &Path, pixels: &[u8]) -> Result<(), Error> {
    let mut data = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut data, WIDTH, HEIGHT);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Best);
        let mut writer = encoder.write_header().map_err(draw)?;
        writer.write_image_data(pixels).map_err(draw)?;
        writer.finish().map_err(draw)?;
    }
    crate::atomic::write_atomic(path, &data).map_err(|e| Error::Io(path.to_owned(), e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_font_parses() {
        assert!(plotters::style::register_font("s2l2-test", FontStyle::Normal, FONT).is_ok());
    }

    #[test]
    fn bins() {
        let h = histogram(&[0.0, 0.01, 1.99, 2.0, 5.0, -1.0], (0.0, 2.0));
        assert_eq!(h[0], 3);
        assert_eq!(h[BINS - 1], 3);
        assert!((nice_upper(3.1e-15) / 5e-15 - 1.0).abs() < 1e-12);
        assert!((nice_upper(0.9) / 1.0 - 1.0).abs() < 1e-12);
        assert_eq!(nice_upper(0.0), 1e-15);
    }
}

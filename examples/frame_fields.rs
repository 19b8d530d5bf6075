//! Writes `docs/frame_fields.md` and its images `docs/frame_fields/*.png`:
//! `cargo run --release --example frame_fields`.
//!
//! Each image shows the two hemispheres in orthographic projection (left: the
//! upper hemisphere seen from +z, right: the lower one seen from −z, both with
//! x̂_g to the right), with the field's x̂ axis drawn as a short segment at a
//! grid of directions: singular points and seams are where the segments turn
//! abruptly. The worked example moves a linearly polarized ray across
//! the equator and prints its Stokes numbers in Duff's frame (which jump) and
//! its S2L2 numbers (which do not).

use glam::DVec3;
use s2l2::representation::{distance, encode_direction};
use s2l2::FrameField;
use std::fmt::Write as _;
use std::path::Path;

const W: usize = 680;
const H: usize = 340;

fn dir(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

const R: f64 = 150.0; // disc radius in pixels

/// Draws a line segment (DDA) in black.
fn line(img: &mut [u8], a: (f64, f64), b: (f64, f64), color: [u8; 3]) {
    let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        let (i, j) = (x.round() as i64, y.round() as i64);
        if (0..W as i64).contains(&i) && (0..H as i64).contains(&j) {
            let p = 3 * (j as usize * W + i as usize);
            img[p..p + 3].copy_from_slice(&color);
        }
    }
}

/// A two-hemisphere hedgehog plot of a field's x̂ axis.
fn hedgehog(field: FrameField) -> Vec<u8> {
    let mut img = vec![255u8; W * H * 3];
    for (half, sign) in [(0.0, 1.0), (1.0, -1.0)] {
        let cx = 170.0 + half * 340.0;
        let cy = 170.0;
        // The rim.
        for k in 0..720 {
            let a = k as f64 / 720.0 * std::f64::consts::TAU;
            let p = (cx + R * a.cos(), cy - R * a.sin());
            line(&mut img, p, p, [160, 160, 160]);
        }
        // Segments at a grid of the disc (u, v) = (x, sign · y) seen from ±z.
        let n = 11;
        for gi in -n..=n {
            for gj in -n..=n {
                let (u, v) = (gi as f64 / n as f64 * 0.97, gj as f64 / n as f64 * 0.97);
                if u * u + v * v > 0.94 {
                    continue;
                }
                let z = sign * (1.0 - u * u - v * v).sqrt();
                let w = DVec3::new(u, sign * v, z);
                let xh = field.frame(w).x_axis;
                let (du, dv) = (xh.x, sign * xh.y);
                let len = 4.5;
                let c = (cx + R * u, cy - R * v);
                line(
                    &mut img,
                    (c.0 - len * du, c.1 + len * dv),
                    (c.0 + len * du, c.1 - len * dv),
                    [0, 0, 0],
                );
                line(&mut img, c, c, [220, 0, 0]);
            }
        }
    }
    img
}

fn write_png(path: &Path, rgb: &[u8]) {
    let tmp = path.with_extension("png.tmp");
    let file = std::fs::File::create(&tmp).expect("create image");
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), W as u32, H as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .expect("png header")
        .write_image_data(rgb)
        .expect("png data");
    std::fs::rename(&tmp, path).expect("rename image");
}

/// Stokes numbers of linear polarization along `e` (⊥ ω) in the frame of `field`.
fn linear_stokes(field: FrameField, w: DVec3, e: DVec3) -> [f64; 4] {
    let f = field.frame(w);
    let chi = e.dot(f.y_axis).atan2(e.dot(f.x_axis));
    [1.0, (2.0 * chi).cos(), (2.0 * chi).sin(), 0.0]
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir_out = root.join("docs/frame_fields");
    std::fs::create_dir_all(&dir_out).expect("output folder");
    let fields: [(&str, FrameField, &str); 6] = [
        ("theta_phi", FrameField::ThetaPhi, "θφ (Eq. 1a): x̂ = ∂ω/∂θ points away from the north pole; singular at both poles (the centres of the discs)."),
        ("phi_theta", FrameField::PhiTheta, "φθ (Eq. 1b, 37): x̂ = ∂ω/∂φ / sin θ runs along the parallels; singular at both poles."),
        ("geodesic", FrameField::Geodesic, "geodesic (Eq. 1c, 35): the parallel transport of F_g from ẑ, smooth everywhere except one singular point of winding 2 at the south pole (centre of the right disc)."),
        ("duff", FrameField::Duff, "Duff / Mitsuba 3 (Eq. 1d, 36): the geodesic field on the upper hemisphere and its mirror image on the lower one; no singular point, but a seam along the whole equator (the rims)."),
        ("perspective", FrameField::Perspective { up: [0.0, 0.0, 1.0] }, "Mitsuba-perspective with up = ẑ (Eq. 33): equal to the φθ field; singular where ω = ±up."),
        ("cubemap", FrameField::CubeMap, "cube map (Eq. 34): perspective per face (up −ŷ_g on the top face, +ŷ_g on the bottom face, ẑ_g on the sides); seams along the boundaries of the top and bottom faces (the squares inside the discs)."),
    ];
    let mut md = String::from(
        "# Frame fields\n\n\
         > Generated by `cargo run --release --example frame_fields` (do not edit by hand).\n\n\
         Each picture shows the upper hemisphere seen from +z (left disc) and the lower hemisphere seen from −z \
         (right disc), both with x̂_g to the right, and the field's first axis x̂ as a segment through each red dot \
         of a grid of directions (its orthographic projection). Where the segments turn abruptly the field is \
         singular (a point) or discontinuous (a seam). The formulas, singular sets and the values returned at singular \
         directions are in the `s2l2::frame_field` docs; which field suits which spherical mapping is Appendix E: θφ/φθ \
         for equirectangular maps, Mitsuba-perspective for perspective images, the cube-map field for cube maps, \
         geodesic for mirror balls and octahedral maps, Duff for two-hemisphere projections (and Mitsuba's rays).\n\n",
    );
    for (name, field, text) in fields {
        write_png(&dir_out.join(format!("{name}.png")), &hedgehog(field));
        let _ = writeln!(
            md,
            "## {name}\n\n{text}\n\n![{name}](frame_fields/{name}.png)\n"
        );
    }
    // Worked example: a ray in the x–z plane crossing the equator, linearly
    // polarized along ŷ_g (a physically constant, continuous field).
    md.push_str(
        "## Crossing Duff's equator, with and without S2L2\n\n\
         A ray travels along the meridian φ = 45°, ω(θ) = (sin θ cos φ, sin θ sin φ, cos θ) for θ from 89.0° to \
         91.0°, linearly polarized along the constant vector (−sin φ, cos φ, 0) the whole time (nothing about the \
         light changes). Written in Duff's frame (Mitsuba's) its Stokes \
         numbers jump at the equator, because the frame does; its S2L2 numbers do not. `Δ` is the Euclidean \
         change from the previous row (Stokes numbers, resp. S2L2 vectors).\n\n\
         | θ (deg) | s1 (Duff) | s2 (Duff) | Δ Stokes | r1 … r10 (S2L2) | Δ S2L2 |\n|---:|---:|---:|---:|---|---:|\n",
    );
    let phi = std::f64::consts::FRAC_PI_4;
    let e = DVec3::new(-phi.sin(), phi.cos(), 0.0);
    let mut prev: Option<([f64; 4], [f64; 12])> = None;
    for k in 0..=8 {
        let theta = (89.0 + 0.25 * k as f64).to_radians();
        let w = dir(theta, phi);
        let s = linear_stokes(FrameField::Duff, w, e);
        let r = encode_direction(w, FrameField::Duff, s);
        let (ds, dr) = match prev {
            Some((ps, pr)) => {
                let ds: f64 = (0..4).map(|i| (s[i] - ps[i]).powi(2)).sum::<f64>().sqrt();
                (format!("{ds:.4}"), format!("{:.4}", distance(&r, &pr)))
            }
            None => ("".into(), "".into()),
        };
        let rs: Vec<String> = r[1..11].iter().map(|x| format!("{x:.3}")).collect();
        let _ = writeln!(
            md,
            "| {:.2} | {:.3} | {:.3} | {ds} | {} | {dr} |",
            theta.to_degrees(),
            s[1],
            s[2],
            rs.join(", ")
        );
        prev = Some((s, r));
    }
    md.push_str(
        "\nThe Stokes numbers change by 2 (the largest possible change of a unit spin-2 vector) at the equator \
         while the light is the same; the S2L2 vector moves smoothly, by the same small amount per step on both sides, as the direction does.\n",
    );
    let path = root.join("docs/frame_fields.md");
    std::fs::write(&path, md).expect("write docs/frame_fields.md");
    println!("wrote {} and {}/*.png", path.display(), dir_out.display());
}

//! How far a direction is from a frame field's singular set: the "near the singular set"
//! regions of the resampling error tables (`docs/envmaps.md`).
//!
//! Fields are evaluated at the travel direction ω (the texel at viewing direction `d` has
//! ω = −d; see [`super::mapping`]). Singular sets (as in [`crate::frame_field`]): θφ and φθ
//! the poles ±ẑ; geodesic the south pole −ẑ; Duff the equator; Mitsuba-perspective ±up;
//! cube map the boundaries of the top (`z ≥ |x|, |y|`) and bottom faces (eight arcs of great
//! circles between the cube's corner directions).
//!
//! For the `s2l2` CLI (`s2l2 envmap report`) and the envmap tests: hidden from the docs and
//! not part of the library's supported API.
//!
//! ```
//! use s2l2::{envmap::singular::distance, FrameField};
//! use std::f64::consts::FRAC_PI_2;
//! // The θφ field is singular at the poles, Duff's on the equator.
//! assert_eq!(distance(FrameField::ThetaPhi, [0.0, 0.0, -1.0]), 0.0);
//! assert_eq!(distance(FrameField::Duff, [0.0, 1.0, 0.0]), 0.0);
//! assert!((distance(FrameField::Duff, [0.0, 0.0, 1.0]) - FRAC_PI_2).abs() < 1e-15);
//! ```

use super::mapping::Dir;
use crate::frame_field::{cross, dot, FrameField};

fn angle(a: Dir, b: Dir) -> f64 {
    let c = cross(a, b);
    dot(c, c).sqrt().atan2(dot(a, b))
}

/// Angular distance from ω to the great-circle arc from `a` to `b` (unit, < π apart).
fn arc_distance(w: Dir, a: Dir, b: Dir) -> f64 {
    let n = cross(a, b);
    let nn = dot(n, n).sqrt();
    let n = n.map(|c| c / nn);
    let h = dot(n, w);
    let q = [w[0] - h * n[0], w[1] - h * n[1], w[2] - h * n[2]];
    let inside = dot(cross(a, q), n) >= 0.0 && dot(cross(q, b), n) >= 0.0 && dot(q, q) > 0.0;
    if inside {
        h.abs().atan2(dot(q, q).sqrt())
    } else {
        angle(w, a).min(angle(w, b))
    }
}

/// The angle in radians between the unit travel direction `w` and the singular set of
/// `field` (0 on it).
///
/// ```
/// use s2l2::{envmap::singular::distance, FrameField};
/// // 30° above the equator: 60° from the θφ poles, 30° from Duff's equator, 120° from the
/// // geodesic field's south pole; a cube-map face centre is 45° from the face boundaries.
/// let w = [0.75_f64.sqrt(), 0.0, 0.5];
/// let deg = |x: f64| x.to_degrees();
/// assert!((deg(distance(FrameField::ThetaPhi, w)) - 60.0).abs() < 1e-12);
/// assert!((deg(distance(FrameField::Duff, w)) - 30.0).abs() < 1e-12);
/// assert!((deg(distance(FrameField::Geodesic, w)) - 120.0).abs() < 1e-12);
/// assert!((deg(distance(FrameField::CubeMap, [0.0, 0.0, 1.0])) - 45.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn distance(field: FrameField, w: Dir) -> f64 {
    let rho = w[0].hypot(w[1]);
    match field {
        FrameField::ThetaPhi | FrameField::PhiTheta => rho.atan2(w[2].abs()),
        FrameField::Geodesic => rho.atan2(-w[2]),
        FrameField::Duff => w[2].abs().atan2(rho),
        FrameField::Perspective { up } => {
            let c = cross(up, w);
            dot(c, c).sqrt().atan2(dot(up, w).abs())
        }
        FrameField::CubeMap => {
            let t = 1.0 / 3.0f64.sqrt();
            let mut best = f64::INFINITY;
            for sz in [1.0, -1.0] {
                let corners = [[t, t], [-t, t], [-t, -t], [t, -t]].map(|c| [c[0], c[1], sz * t]);
                for k in 0..4 {
                    best = best.min(arc_distance(w, corners[k], corners[(k + 1) % 4]));
                }
            }
            best
        }
    }
}

//! The cube mappings' faces: the `6n × n` strip ([`Mapping::CubeMap`]) and polarsh's
//! `4n × 3n` cross ([`Mapping::Cross`]) share the face of a direction ([`cube_face`]) and
//! differ in where each face sits and how it is turned ([`Layout`]).
//!
//! [`Mapping::CubeMap`]: super::Mapping::CubeMap
//! [`Mapping::Cross`]: super::Mapping::Cross

use super::{normalize, plane, Basis, Dir};
use crate::frame_field::dot;

/// Face `(forward, right, up)` of the cube strip, in the order +x, −x, +y, −y, +z, −z.
pub(in crate::envmap) const FACES: [Basis; 6] = [
    Basis {
        f: [1.0, 0.0, 0.0],
        r: [0.0, -1.0, 0.0],
        u: [0.0, 0.0, 1.0],
    },
    Basis {
        f: [-1.0, 0.0, 0.0],
        r: [0.0, 1.0, 0.0],
        u: [0.0, 0.0, 1.0],
    },
    Basis {
        f: [0.0, 1.0, 0.0],
        r: [1.0, 0.0, 0.0],
        u: [0.0, 0.0, 1.0],
    },
    Basis {
        f: [0.0, -1.0, 0.0],
        r: [-1.0, 0.0, 0.0],
        u: [0.0, 0.0, 1.0],
    },
    Basis {
        f: [0.0, 0.0, 1.0],
        r: [-1.0, 0.0, 0.0],
        u: [0.0, 1.0, 0.0],
    },
    Basis {
        f: [0.0, 0.0, -1.0],
        r: [-1.0, 0.0, 0.0],
        u: [0.0, -1.0, 0.0],
    },
];

/// Face `(forward, right, up)` of polarsh's cross, in the order +x, −x, +y, −y, +z, −z: the
/// strip's side faces, and the ±z faces turned by 180° (right +x̂, up ∓ŷ).
const CROSS_FACES: [Basis; 6] = [
    FACES[0],
    FACES[1],
    FACES[2],
    FACES[3],
    Basis {
        f: [0.0, 0.0, 1.0],
        r: [1.0, 0.0, 0.0],
        u: [0.0, -1.0, 0.0],
    },
    Basis {
        f: [0.0, 0.0, -1.0],
        r: [1.0, 0.0, 0.0],
        u: [0.0, 1.0, 0.0],
    },
];

/// Where the six faces of a cube mapping sit (in blocks of `n × n` pixels) and how each is
/// turned; faces in the order +x, −x, +y, −y, +z, −z.
#[derive(Clone, Copy, Debug)]
pub(super) struct Layout {
    bases: [Basis; 6],
    /// `(column, row)` of each face's block.
    blocks: [(u8, u8); 6],
    /// The image in blocks: `cols × rows`.
    pub(super) cols: usize,
    pub(super) rows: usize,
}

/// The strip: faces left to right in their order.
pub(super) const STRIP: Layout = Layout {
    bases: FACES,
    blocks: [(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (5, 0)],
    cols: 6,
    rows: 1,
};

/// polarsh's cross: +z above −x +y +x −y, −z below +y.
pub(super) const CROSS: Layout = Layout {
    bases: CROSS_FACES,
    blocks: [(2, 1), (0, 1), (1, 1), (3, 1), (1, 0), (1, 2)],
    cols: 4,
    rows: 3,
};

impl Layout {
    /// The face in block `(bx, by)`, if any.
    fn face_at(&self, bx: usize, by: usize) -> Option<usize> {
        self.blocks
            .iter()
            .position(|&(c, r)| usize::from(c) == bx && usize::from(r) == by)
    }

    /// The block of continuous coordinates `(x, y)` in `[0, w] × [0, h]` (the right and
    /// bottom image edges belong to the last block), and its face.
    fn block(&self, n: f64, x: f64, y: f64) -> (usize, usize, Option<usize>) {
        let bx = ((x / n) as usize).min(self.cols - 1);
        let by = ((y / n) as usize).min(self.rows - 1);
        (bx, by, self.face_at(bx, by))
    }

    /// The basis and block origin `(x0, y0)` (in pixels) of face `k`.
    fn face(&self, k: usize, n: f64) -> (Basis, f64, f64) {
        let (c, r) = self.blocks[k];
        (self.bases[k], f64::from(c) * n, f64::from(r) * n)
    }

    /// The viewing direction at `(x, y)` (inside the image) of faces with edge `n` pixels, or
    /// `None` in a block without a face.
    pub(super) fn direction(&self, n: f64, x: f64, y: f64) -> Option<Dir> {
        let k = self.block(n, x, y).2?;
        let (b, x0, y0) = self.face(k, n);
        let a = 2.0 * (x - x0) / n - 1.0;
        let v = 1.0 - 2.0 * (y - y0) / n;
        Some(normalize(plane(b, a, v)))
    }

    /// The continuous coordinates of the unit direction `d`.
    pub(super) fn pixel(&self, n: f64, d: Dir) -> [f64; 2] {
        let k = cube_face(d);
        let b = self.bases[k];
        let (c, r) = self.blocks[k];
        let (c, r) = (f64::from(c), f64::from(r));
        let z = dot(d, b.f);
        let a = (dot(d, b.r) / z).clamp(-1.0, 1.0);
        let v = (dot(d, b.u) / z).clamp(-1.0, 1.0);
        // A direction on the face's right (and, in the cross, bottom) edge stays in the
        // face: x < (c + 1) n. The strip's bottom edge is the image's.
        let x = ((c + (a + 1.0) * 0.5) * n).min((c + 1.0) * n * (1.0 - f64::EPSILON));
        let y = (r + (1.0 - v) * 0.5) * n;
        let y = if self.rows > 1 {
            y.min((r + 1.0) * n * (1.0 - f64::EPSILON))
        } else {
            y
        };
        [x, y]
    }

    /// [`super::Mapping::tap`] for a `w × h` image of faces with edge `n` pixels: a tap off
    /// the sample's face reads the texel of the face that contains the direction of the
    /// tap's centre on the sample face's plane, extended (up to 3 face widths out).
    pub(super) fn tap(
        &self,
        w: usize,
        h: usize,
        p: [f64; 2],
        i: i64,
        j: i64,
    ) -> Option<(usize, usize)> {
        let nf = h as f64 / self.rows as f64;
        let ni = (h / self.rows) as i64;
        let k = self.block(nf, p[0].max(0.0), p[1].max(0.0)).2?;
        let (c, r) = self.blocks[k];
        let (i0, j0) = (i64::from(c) * ni, i64::from(r) * ni);
        if i >= i0 && i < i0 + ni && j >= j0 && j < j0 + ni {
            return Some((i as usize, j as usize));
        }
        let (b, x0, y0) = self.face(k, nf);
        let a = 2.0 * (i as f64 + 0.5 - x0) / nf - 1.0;
        let v = 1.0 - 2.0 * (j as f64 + 0.5 - y0) / nf;
        if a.abs() > 3.0 || v.abs() > 3.0 {
            return None;
        }
        let q = self.pixel(nf, normalize(plane(b, a, v)));
        Some(((q[0] as usize).min(w - 1), (q[1] as usize).min(h - 1)))
    }
}

/// The cube face of a direction (0…5 = +x, −x, +y, −y, +z, −z); ties go to ±z, then ±x.
/// `f32` or `f64` components (compared in f64, exactly).
///
/// ```
/// use s2l2::envmap::mapping::cube_face;
/// assert_eq!(cube_face([1.0, 0.0, 0.0]), 0); // +x
/// assert_eq!(cube_face([0.2, -0.9, 0.3]), 3); // −y
/// assert_eq!(cube_face([0.0, 0.0, -1.0]), 5); // −z
/// assert_eq!(cube_face([0.5, -0.5, 0.5]), 4); // a corner: ±z first …
/// assert_eq!(cube_face([-0.5, 0.5, 0.0]), 1); // … then ±x
/// ```
#[must_use]
#[inline]
pub fn cube_face<T: crate::real::Real>(d: [T; 3]) -> usize {
    let d = d.map(|c| c.to_f64());
    let (ax, ay, az) = (d[0].abs(), d[1].abs(), d[2].abs());
    if az >= ax && az >= ay && az > 0.0 {
        if d[2] > 0.0 {
            4
        } else {
            5
        }
    } else if ax >= ay {
        if d[0].is_sign_negative() {
            1
        } else {
            0
        }
    } else if d[1].is_sign_negative() {
        3
    } else {
        2
    }
}

/// The up vector of cube face `k` (its camera's up, the `u` of Eq. 34 for that face).
///
/// ```
/// use s2l2::envmap::mapping::{cube_face, cube_face_up, travel};
/// use s2l2::FrameField;
/// assert_eq!(cube_face_up(4), [0.0, 1.0, 0.0]); // the +z face: up +ŷ
/// // Each face's perspective field is the cube-map field (Eq. 34) of the travel direction.
/// for d in [[0.3, -0.2, 0.93], [0.1, 0.3, -0.95], [-0.9, 0.2, 0.39], [0.2, 0.9, -0.39]] {
///     let persp = FrameField::Perspective { up: cube_face_up(cube_face(d)) };
///     assert_eq!(persp.columns(travel(d)), FrameField::CubeMap.columns(travel(d)));
/// }
/// ```
#[must_use]
pub fn cube_face_up(k: usize) -> Dir {
    FACES[k.min(5)].u
}

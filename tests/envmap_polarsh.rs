//! polarsh's layouts against polarsh's own outputs (`tests/data/polarsh/`, written by
//! `tests/reference/polarsh_fixtures.py` from polarsh 5938237): its 3 × 4 cross cube map is
//! [`Mapping::Cross`] texel for texel, its frames give the same Stokes vectors as ours, and
//! its four-file `*_s%d.exr` sets read as Stokes images.
#![cfg(feature = "exr")]

use std::path::{Path, PathBuf};

mod common;
use common::{err, max_err, worst};

use approx::abs_diff_eq;
use s2l2::envmap::exr;
use s2l2::envmap::mapping::{cube_face, travel, MapSpec, Mapping};
use s2l2::envmap::EnvMap;
use s2l2::FrameField;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/polarsh")
        .join(name)
}

/// One row of `cube_grid_4.csv`.
struct Texel {
    x: usize,
    y: usize,
    face: usize,
    /// The direction of travel.
    w: [f64; 3],
    cube: [[f64; 3]; 2],
    theta_phi: [[f64; 3]; 2],
}

fn grid() -> Vec<Texel> {
    let text = std::fs::read_to_string(data("cube_grid_4.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert!(lines.next().unwrap().starts_with("x,y,face,wx"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            let three = |k: usize| [v[k], v[k + 1], v[k + 2]];
            Texel {
                x: v[0] as usize,
                y: v[1] as usize,
                face: v[2] as usize,
                w: three(3),
                cube: [three(6), three(9)],
                theta_phi: [three(12), three(15)],
            }
        })
        .collect()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// polarsh's `SphereGridCube(4)`, placed in the cross by its `envmap_unfold`: each texel
/// looks along the opposite of polarsh's (travel) direction in [`Mapping::Cross`]; polarsh's
/// cube-map frame is ours (Eq. 34) on the side faces and ours turned by 180° on the ±z
/// faces (the same Stokes vectors); its θφ frame is ours.
#[test]
fn cross_texels_and_frames_are_polarshs() {
    let rows = grid();
    assert_eq!(rows.len(), 96);
    // polarsh's stack order: Up Left Front Right Back Down.
    let faces = [4, 1, 2, 0, 3, 5];
    for t in &rows {
        let d = Mapping::Cross.texel_direction(16, 12, t.x, t.y).unwrap();
        let off = max_err(&d, &t.w.map(|c| -c), 1.0);
        assert!(
            abs_diff_eq!(off, 0.0, epsilon = 1e-15),
            "({}, {})",
            t.x,
            t.y
        );
        assert_eq!(cube_face(d), faces[t.face]);
        let ours = FrameField::CubeMap.columns(travel(d));
        let turned = if faces[t.face] >= 4 { -1.0 } else { 1.0 };
        for (axis, theirs) in t.cube.iter().enumerate() {
            assert!(
                abs_diff_eq!(dot(ours[axis], *theirs), turned, epsilon = 1e-14),
                "({}, {}) axis {axis}",
                t.x,
                t.y
            );
        }
        let tp = FrameField::ThetaPhi.columns(travel(d));
        let off = worst(
            max_err(&tp[0], &t.theta_phi[0], 1.0),
            max_err(&tp[1], &t.theta_phi[1], 1.0),
        );
        assert!(
            abs_diff_eq!(off, 0.0, epsilon = 1e-15),
            "({}, {})",
            t.x,
            t.y
        );
    }
    // The 96 texels that envmap_unfold leaves empty leaves empty map to no direction.
    let mut taken = [[false; 16]; 12];
    rows.iter().for_each(|t| taken[t.y][t.x] = true);
    for (y, row) in taken.iter().enumerate() {
        for (x, &t) in row.iter().enumerate() {
            assert_eq!(Mapping::Cross.texel_direction(16, 12, x, y).is_some(), t);
        }
    }
}

/// The cathedral map that polarsh ships, read as a Stokes set, converted to θφ frames by
/// [`EnvMap::with_field`], is what polarsh's own conversion wrote (to f32 rounding).
#[test]
fn cathedral_in_theta_phi_frames_is_polarshs() {
    let (img, mapping) = exr::read_set(&data("cathedral_64_s%d.exr")).unwrap();
    assert_eq!((img.width(), img.height(), mapping), (256, 192, None));
    assert_eq!(img.channels(), ["R", "G", "B"]);
    let map = EnvMap::new(img, MapSpec::standard(Mapping::Cross)).unwrap();
    let ours = map.with_field(FrameField::ThetaPhi);
    // polarsh's output: s1 and s2 from its files (s0 and s3 are the input's).
    let [s1, s2] = [1, 2].map(|k| {
        let file = data(&format!("cathedral_64_theta_phi_s{k}.exr"));
        let dir = std::env::temp_dir().join(format!("s2l2-polarsh-{}-{k}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for j in 0..4 {
            std::fs::copy(&file, dir.join(format!("c_{j}.exr"))).unwrap();
        }
        let (img, _) = exr::read_set(&dir.join("c_%d.exr")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        img
    });
    let (mut most, mut polarized) = (0.0f64, 0usize);
    for y in 0..192 {
        for x in 0..256 {
            for c in 0..3 {
                let a = ours.image.get(x, y, c).map(f64::from);
                let b = [s1.get(x, y, c)[0], s2.get(x, y, c)[0]].map(f64::from);
                // Relative to the linear polarization |(s1, s2)| (NaN-proof errors).
                let scale = a[1].hypot(a[2]);
                polarized += usize::from(scale > 0.0);
                let unit = scale.max(f64::MIN_POSITIVE);
                most = worst(most, worst(err(a[1], b[0], unit), err(a[2], b[1], unit)));
            }
        }
    }
    assert!(
        polarized > 60_000,
        "{polarized} of 6 · 64² · 3 face texels polarized"
    );
    println!("worst relative difference {most:e} over {polarized} polarized texels");
    assert!(most < 1e-6, "worst relative difference {most}");
}

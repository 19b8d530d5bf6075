//! Polarized environment maps: mappings (round trips, hard cases, Mitsuba's perspective
//! sensor), spec strings, the frame convention, resampling (S2L2 against the literal
//! encode–interpolate–decode, identity, against the analytic Rayleigh sky, S2L2 vs naive).

mod common;
use common::{cross, dot, err, worst};

use approx::abs_diff_eq;
use s2l2::envmap::mapping::{cube_face, travel, Camera, Dir, MapSpec, Mapping};
use s2l2::envmap::resample::{resample, resample_into, Filter, Method, Options, ResampleError};
use s2l2::envmap::sky::Field;
use s2l2::envmap::{EnvMap, StokesImage};
use s2l2::representation as rep;
use s2l2::FrameField;

fn angle(a: Dir, b: Dir) -> f64 {
    let c = cross(a, b);
    dot(c, c).sqrt().atan2(dot(a, b))
}

fn norm(a: Dir) -> Dir {
    let n = dot(a, a).sqrt();
    a.map(|c| c / n)
}

fn camera() -> Camera {
    Camera {
        forward: [0.3, -0.8, 0.5],
        up: [0.1, 0.2, 1.0],
        fov_deg: 70.0,
    }
}

/// Every mapping with a size that fits it.
fn mappings() -> Vec<(Mapping, usize, usize)> {
    vec![
        (Mapping::Equirect, 64, 32),
        (Mapping::Perspective(camera()), 40, 30),
        (Mapping::CubeMap, 96, 16),
        (Mapping::Cross, 64, 48),
        (Mapping::MirrorBall, 33, 33),
        (Mapping::Octahedral, 32, 32),
        (Mapping::Hemispheres, 64, 32),
    ]
}

/// Deterministic directions on the sphere (a Fibonacci lattice) plus the hard ones.
fn directions() -> Vec<Dir> {
    let n = 2000;
    let mut v: Vec<Dir> = (0..n)
        .map(|k| {
            let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = k as f64 * 2.399_963_229_728_653;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect();
    let s = 0.5f64.sqrt();
    let t = (1.0f64 / 3.0).sqrt();
    for d in [
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [s, s, 0.0],
        [s, 0.0, s],
        [0.0, -s, -s],
        [t, t, t],
        [-t, t, -t],
        [1e-9, 0.0, 1.0],
        [0.0, 1e-9, -1.0],
        [1.0, -1e-12, 0.0], // just below the equirect seam φ = 0
        [s, -s, 1e-15],
    ] {
        v.push(norm(d));
    }
    v
}

#[test]
fn pixel_to_direction_to_pixel() {
    for (m, w, h) in mappings() {
        for j in 0..h {
            for i in 0..w {
                let Some(d) = m.texel_direction(w, h, i, j) else {
                    continue;
                };
                assert!(
                    abs_diff_eq!(dot(d, d), 1.0, epsilon = 1e-14),
                    "{m:?}: |d| at ({i}, {j})"
                );
                let p = m
                    .pixel(w, h, d)
                    .unwrap_or_else(|| panic!("{m:?} ({i},{j}) not covered"));
                let (ex, ey) = ((p[0] - i as f64 - 0.5).abs(), (p[1] - j as f64 - 0.5).abs());
                assert!(ex < 1e-9 && ey < 1e-9, "{m:?} ({i}, {j}) -> {d:?} -> {p:?}");
            }
        }
    }
}

#[test]
fn direction_to_pixel_to_direction() {
    for (m, w, h) in mappings() {
        for d in directions() {
            let Some(p) = m.pixel(w, h, d) else {
                assert!(
                    matches!(m, Mapping::Perspective(_)),
                    "{m:?} does not cover {d:?}"
                );
                continue;
            };
            assert!(p[0] >= 0.0 && p[0] <= w as f64 && p[1] >= 0.0 && p[1] <= h as f64);
            let back = m
                .direction(w, h, p[0], p[1])
                .unwrap_or_else(|| panic!("{m:?}: {d:?} -> {p:?} has no direction"));
            // Points mapped to a boundary where the mapping is many-to-one (the equirect
            // poles, the mirror ball rim) still give the same direction back.
            assert!(angle(d, back) < 1e-7, "{m:?}: {d:?} -> {p:?} -> {back:?}");
        }
    }
}

#[test]
fn hard_cases_of_the_mappings() {
    let (w, h) = (64, 32);
    // Equirect: row 0 is +z, φ = 0 at the left edge, growing to the right; poles go to x = 0.
    let e = Mapping::Equirect;
    assert_eq!(e.pixel(w, h, [0.0, 0.0, 1.0]), Some([0.0, 0.0]));
    assert_eq!(e.pixel(w, h, [0.0, 0.0, -1.0]), Some([0.0, h as f64]));
    assert_eq!(e.pixel(w, h, [-0.0, -0.0, 1.0]), Some([0.0, 0.0]));
    let seam = e.pixel(w, h, norm([1.0, -1e-17, 0.0])).unwrap();
    assert!(seam[0] < w as f64 && seam[0] >= 0.0, "{seam:?}");
    assert!(e.pixel(w, h, [0.0, 1.0, 0.0]).unwrap()[0] == 16.0);
    // Outside the image, NaN: no direction, no pixel.
    assert_eq!(e.direction(w, h, -0.1, 3.0), None);
    assert_eq!(e.direction(w, h, f64::NAN, 3.0), None);
    assert_eq!(e.pixel(w, h, [f64::NAN, 0.0, 1.0]), None);
    // Equirect taps: columns wrap; across the pole, the row itself half a turn away.
    assert_eq!(e.tap(w, h, [0.2, 0.2], -1, 0), Some((63, 0)));
    assert_eq!(e.tap(w, h, [0.2, 0.2], 3, -1), Some((35, 0)));
    assert_eq!(e.tap(w, h, [0.2, 31.9], 40, 32), Some((8, 31)));
    // Mirror ball: centre looks along −z, the rim (and only the rim) along +z.
    let mb = Mapping::MirrorBall;
    let c = mb.direction(32, 32, 16.0, 16.0).unwrap();
    assert!(angle(c, [0.0, 0.0, -1.0]) < 1e-15);
    let rim = mb.direction(32, 32, 16.0, 0.0).unwrap();
    assert!(angle(rim, [0.0, 0.0, 1.0]) < 1e-7);
    assert_eq!(mb.direction(32, 32, 0.5, 0.5), None);
    assert_eq!(mb.pixel(32, 32, [0.0, 0.0, 1.0]), Some([16.0, 0.0]));
    // Next to +z the pixel is on the rim in the direction of (−d_x, d_y), even where d_x²
    // underflows (found by tests/totality_envmap.rs: u was −1 − 1.8e-8, outside the image).
    for (dx, dy) in [
        (5e-324, -0.0),
        (1e-160, 0.0),
        (0.0, 3e-170),
        (-2e-300, 2e-300),
    ] {
        let q = mb.pixel(1, 1, [dx, dy, 1.0]).unwrap();
        let (u, v) = (2.0 * q[0] - 1.0, 1.0 - 2.0 * q[1]);
        let (r, e) = (f64::hypot(dx, dy), 1e-15);
        assert!(
            (0.0..=1.0).contains(&q[0]) && (0.0..=1.0).contains(&q[1]),
            "{q:?}"
        );
        assert!(
            abs_diff_eq!(u, -dx / r, epsilon = e) && abs_diff_eq!(v, dy / r, epsilon = e),
            "({dx}, {dy}) -> {q:?}"
        );
    }
    // Octahedral: centre −z, corners +z, the edge midpoints the horizon.
    let o = Mapping::Octahedral;
    assert!(angle(o.direction(32, 32, 16.0, 16.0).unwrap(), [0.0, 0.0, -1.0]) < 1e-15);
    for (x, y) in [(0.0, 0.0), (32.0, 0.0), (0.0, 32.0), (32.0, 32.0)] {
        assert!(angle(o.direction(32, 32, x, y).unwrap(), [0.0, 0.0, 1.0]) < 1e-15);
    }
    assert!(angle(o.direction(32, 32, 32.0, 16.0).unwrap(), [1.0, 0.0, 0.0]) < 1e-15);
    // Hemispheres: left disc z ≥ 0 seen from +z, right disc z < 0 seen from −z.
    let hs = Mapping::Hemispheres;
    assert!(angle(hs.direction(64, 32, 16.0, 16.0).unwrap(), [0.0, 0.0, 1.0]) < 1e-15);
    assert!(angle(hs.direction(64, 32, 48.0, 16.0).unwrap(), [0.0, 0.0, -1.0]) < 1e-15);
    assert!(angle(hs.direction(64, 32, 16.0, 0.0).unwrap(), [0.0, 1.0, 0.0]) < 1e-7);
    assert!(angle(hs.direction(64, 32, 48.0, 0.0).unwrap(), [0.0, -1.0, 0.0]) < 1e-7);
    // On the horizon the sign of z picks the disc (−0: the right one); d = 0 has no pixel.
    assert!(hs.pixel(64, 32, [1.0, 0.0, -0.0]).unwrap()[0] > 32.0 - 1e-12);
    assert!(hs.pixel(64, 32, [1.0, 0.0, 0.0]).unwrap()[0] <= 32.0);
    assert_eq!(hs.pixel(64, 32, [0.0, 0.0, -0.0]), None);
    // Perspective: behind the camera or outside the frustum is not covered.
    let p = Mapping::Perspective(camera());
    assert_eq!(p.pixel(40, 30, norm([-0.3, 0.8, -0.5])), None);
    assert!(p.pixel(40, 30, norm([0.3, -0.8, 0.5])).is_some());
    // Sizes.
    assert!(Mapping::CubeMap.check_size(95, 16).is_err());
    assert!(Mapping::Hemispheres.check_size(64, 31).is_err());
    assert!(Mapping::Equirect.check_size(0, 3).is_err());
}

#[test]
fn cube_faces_edges_and_corners() {
    let n = 16;
    let m = Mapping::CubeMap;
    // Face centres, in the order +x, −x, +y, −y, +z, −z.
    let axes = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    for (k, a) in axes.iter().enumerate() {
        let d = m
            .direction(6 * n, n, (k as f64 + 0.5) * n as f64, n as f64 * 0.5)
            .unwrap();
        assert!(angle(d, *a) < 1e-15, "face {k}");
        assert_eq!(cube_face(*a), k);
    }
    // Edges and corners belong to the ±z faces, as FrameField::CubeMap's rule.
    let s = 0.5f64.sqrt();
    assert_eq!(cube_face([s, 0.0, s]), 4);
    assert_eq!(cube_face([0.0, -s, -s]), 5);
    assert_eq!(cube_face([s, s, 0.0]), 0);
    assert_eq!(cube_face([-s, s, 0.0]), 1);
    // A direction on a face edge maps into that face, never the neighbour's first column.
    let p = m.pixel(6 * n, n, [s, -s, 0.0]).unwrap();
    assert!(p[0] < n as f64, "{p:?}");
    // Each face is the image of a Mitsuba perspective camera with the stated up vector,
    // and its texels' frames are that camera's Mitsuba-perspective frames (Eq. 34).
    let ups = [2, 2, 2, 2, 1, 1].map(|i| i);
    for (k, a) in axes.iter().enumerate() {
        let up = s2l2::envmap::mapping::cube_face_up(k);
        assert!(abs_diff_eq!(dot(up, *a), 0.0, epsilon = 1e-15) && up[ups[k]].abs() == 1.0);
        let cam = Mapping::Perspective(Camera {
            forward: *a,
            up,
            fov_deg: 90.0,
        });
        for j in 0..n {
            for i in 0..n {
                let d_cube = m.texel_direction(6 * n, n, k * n + i, j).unwrap();
                let d_cam = cam.texel_direction(n, n, i, j).unwrap();
                assert!(angle(d_cube, d_cam) < 1e-14);
                let f_cube = FrameField::CubeMap.columns(travel(d_cube));
                let f_cam = FrameField::Perspective { up }.columns(travel(d_cube));
                for c in 0..3 {
                    for r in 0..3 {
                        assert!(
                            abs_diff_eq!(f_cube[c][r], f_cam[c][r], epsilon = 1e-14),
                            "face {k}"
                        );
                    }
                }
            }
        }
    }
}

/// The cross: faces in polarsh's blocks, the side faces as the strip's and the ±z faces
/// turned by 180°; the same light in a cross and a strip is the same numbers, texel for
/// texel; the empty blocks map nowhere, edges stay in their face.
#[test]
fn cross_is_the_strip_rearranged() {
    let n = 8;
    let (cross, strip) = (Mapping::Cross, Mapping::CubeMap);
    // (column, row) of faces +x, −x, +y, −y, +z, −z in the cross.
    let blocks = [(2, 1), (0, 1), (1, 1), (3, 1), (1, 0), (1, 2)];
    let light = sky();
    let a = light
        .render(MapSpec::standard(cross), 4 * n, 3 * n, &["Y"])
        .unwrap();
    let b = light
        .render(MapSpec::standard(strip), 6 * n, n, &["Y"])
        .unwrap();
    for (k, (c, r)) in blocks.into_iter().enumerate() {
        for j in 0..n {
            for i in 0..n {
                // The strip's texel: the same (i, j), or turned by 180° on the ±z faces.
                let (si, sj) = if k >= 4 {
                    (n - 1 - i, n - 1 - j)
                } else {
                    (i, j)
                };
                let (ci, cj) = (c * n + i, r * n + j);
                let d = cross.texel_direction(4 * n, 3 * n, ci, cj).unwrap();
                let e = strip.texel_direction(6 * n, n, k * n + si, sj).unwrap();
                assert!(angle(d, e) < 1e-15, "face {k} ({i}, {j})");
                assert_eq!(cube_face(d), k);
                let p = cross.pixel(4 * n, 3 * n, d).unwrap();
                assert!(abs_diff_eq!(p[0], ci as f64 + 0.5, epsilon = 1e-12));
                assert!(abs_diff_eq!(p[1], cj as f64 + 0.5, epsilon = 1e-12));
                let (u, v) = (a.image.get(ci, cj, 0), b.image.get(k * n + si, sj, 0));
                for q in 0..4 {
                    assert!(
                        abs_diff_eq!(u[q], v[q], epsilon = 1e-6),
                        "face {k}: {u:?} {v:?}"
                    );
                }
            }
        }
    }
    // The six blocks without a face.
    for (c, r) in [(0, 0), (2, 0), (3, 0), (0, 2), (2, 2), (3, 2)] {
        let centre = ((c as f64 + 0.5) * n as f64, (r as f64 + 0.5) * n as f64);
        assert_eq!(cross.direction(4 * n, 3 * n, centre.0, centre.1), None);
        assert_eq!(a.image.get(c * n, r * n, 0), [0.0; 4]);
    }
    // A direction on the edge between +y and −z, or +x and −y, maps into one face.
    let s = 0.5f64.sqrt();
    let p = cross.pixel(4 * n, 3 * n, [0.0, s, -s]).unwrap(); // ties go to −z
    assert!(p[1] >= 2.0 * n as f64 && p[1] < 3.0 * n as f64, "{p:?}");
    let p = cross.pixel(4 * n, 3 * n, [s, -s, 0.0]).unwrap(); // to +x
    assert!(p[0] < 3.0 * n as f64 && p[1] < 2.0 * n as f64, "{p:?}");
    let p = cross.pixel(4 * n, 3 * n, [0.0, s, s]).unwrap(); // to +z, the bottom edge
    assert!(p[1] < n as f64, "{p:?}");
    // Bilinear taps across every face seam read the neighbouring face: resampled to a
    // smaller strip (taps between texel centres, across seams), the cross gives the strip's
    // numbers (the same taps, weights and Stokes vectors; rounding apart).
    let m = 5;
    let to = MapSpec::standard(strip);
    let o = opts(Method::S2l2, Filter::Bilinear);
    let from_cross = resample(&a, to, 6 * m, m, o, None).unwrap();
    let from_strip = resample(&b, to, 6 * m, m, o, None).unwrap();
    let mut most = 0.0f64;
    for j in 0..m {
        for i in 0..6 * m {
            let (u, v) = (from_cross.image.get(i, j, 0), from_strip.image.get(i, j, 0));
            let (u, v) = (u.map(f64::from), v.map(f64::from));
            most = worst(most, common::max_err(&u, &v, 1.0));
        }
    }
    assert!(most < 1e-5, "{most}");
}

/// tests/data/peer_mitsuba_perspective.csv (tests/reference/envmap_perspective.py).
#[test]
fn perspective_matches_mitsuba_sensor() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/peer_mitsuba_perspective.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let cam = Camera {
            forward: [v[0], v[1], v[2]],
            up: [v[3], v[4], v[5]],
            fov_deg: v[6],
        };
        let (w, h) = (v[7] as usize, v[8] as usize);
        let m = Mapping::Perspective(cam);
        let d = m.direction(w, h, v[9], v[10]).unwrap();
        let peer = [v[11], v[12], v[13]];
        // Mitsuba's scalar_rgb variant is f32: a few f32 ulps.
        assert!(angle(d, peer) < 1e-6, "{line}: ours {d:?}");
        // Its Stokes frames' up vector (the camera's world y axis) is our up′.
        assert!(angle(cam.true_up(), [v[14], v[15], v[16]]) < 1e-6, "{line}");
        rows += 1;
    }
    assert_eq!(rows, 45);
}

#[test]
fn spec_strings_parse_and_display() {
    for (s, canon) in [
        ("equirect", "equirect:theta_phi"),
        ("equirect:phi-theta", "equirect:phi_theta"), // the kebab alias
        ("equirect:phi_theta", "equirect:phi_theta"),
        ("cube", "cube:cubemap"),
        ("mirrorball", "mirrorball:geodesic"),
        ("octahedral:duff", "octahedral:duff"),
        ("hemispheres", "hemispheres:duff"),
        ("equirect:perspective=0,1,0", "equirect:perspective=0,1,0"),
        (
            "perspective/fov=60/forward=0,0,-1/up=0,1,0",
            "perspective/forward=0,0,-1/up=0,1,0/fov=60:perspective=0,1,0",
        ),
    ] {
        let spec = MapSpec::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"));
        assert_eq!(spec.to_string(), canon);
        assert_eq!(MapSpec::parse(canon), Ok(spec));
    }
    // The perspective field of a perspective mapping uses the orthonormalized up′.
    let p = MapSpec::parse("perspective/forward=1,0,1/up=0,0,1").unwrap();
    let FrameField::Perspective { up } = p.field else {
        panic!()
    };
    assert!(abs_diff_eq!(dot(up, [1.0, 0.0, 1.0]), 0.0, epsilon = 1e-15) && up[2] > 0.0);
    for bad in [
        "",
        "sphere",
        "equirect:foo",
        "equirect/fov=3",
        "perspective/fov=180",
        "perspective/fov=x",
        "perspective/forward=0,0",
        "perspective/forward=0,0,1/up=0,0,2",
        "perspective/zoom=2",
        "perspective/fov",
        "equirect:perspective=0,0,0",
        "equirect:perspective=1,nan,0",
    ] {
        let e = MapSpec::parse(bad).expect_err(bad);
        assert!(!e.to_string().is_empty());
    }
}

/// The texel at viewing direction d holds light travelling along −d: its frame's third
/// column is −d, and the standard fields' singular sets lie on the image boundaries.
#[test]
fn frames_are_at_the_travel_direction() {
    for (m, w, h) in mappings() {
        let spec = MapSpec::standard(m);
        for j in 0..h {
            for i in 0..w {
                let Some(d) = m.texel_direction(w, h, i, j) else {
                    continue;
                };
                let f = spec.frame(d);
                assert_eq!(f[2], travel(d));
            }
        }
    }
    // Mirror ball and octahedral: the geodesic field's singular point ω = −ẑ is d = +ẑ,
    // at the rim / the corners; every interior texel is at least one texel away from it.
    for (m, w) in [(Mapping::MirrorBall, 64), (Mapping::Octahedral, 64)] {
        let mut closest = f64::INFINITY;
        for j in 0..w {
            for i in 0..w {
                if let Some(d) = m.texel_direction(w, w, i, j) {
                    closest = closest.min(angle(d, [0.0, 0.0, 1.0]));
                }
            }
        }
        assert!(closest > 0.01, "{m:?}: {closest}");
    }
}

fn sky() -> Field {
    Field::Rayleigh {
        sun: norm([0.5, 0.3, 0.6]),
    }
}

#[test]
fn rayleigh_sky_is_physical_and_frame_free() {
    let f = sky();
    let Field::Rayleigh { sun } = f else {
        unreachable!()
    };
    for d in directions() {
        let cg = dot(sun, d);
        for field in [
            FrameField::ThetaPhi,
            FrameField::Geodesic,
            FrameField::Duff,
            FrameField::CubeMap,
        ] {
            let frame = field.columns(travel(d));
            let s = f.stokes_in(d, frame, 1.0);
            assert!(abs_diff_eq!(s[0], 1.0 + cg * cg, epsilon = 1e-12));
            let dolp = s[1].hypot(s[2]) / s[0];
            let want = (1.0 - cg * cg) / (1.0 + cg * cg);
            assert!(
                abs_diff_eq!(dolp, want, epsilon = 1e-12),
                "{d:?}: {dolp} vs {want}"
            );
            // The E-field (angle χ with e^{2iχ} = (s1 + i s2)/|·|) is ⟂ the sun and d.
            if dolp > 1e-6 {
                let chi = 0.5 * s[2].atan2(s[1]);
                let e: Dir = [0, 1, 2].map(|k| chi.cos() * frame[0][k] + chi.sin() * frame[1][k]);
                assert!(
                    abs_diff_eq!(dot(e, sun), 0.0, epsilon = 1e-9)
                        && abs_diff_eq!(dot(e, d), 0.0, epsilon = 1e-12)
                );
            }
            // Frame-free: the same S2L2 vector in every field.
            let r = rep::encode_direction(glam::DVec3::from(travel(d)), field, s);
            let r0 = rep::encode_direction(
                glam::DVec3::from(travel(d)),
                FrameField::Duff,
                f.stokes_in(d, FrameField::Duff.columns(travel(d)), 1.0),
            );
            assert!(rep::distance(&r, &r0) < 1e-12);
        }
    }
    // A sun at the zenith: unpolarized at the zenith, fully polarized at the horizon.
    let z = Field::Rayleigh {
        sun: [0.0, 0.0, 1.0],
    };
    let h = z.stokes(
        norm([1.0, 1.0, 0.0]),
        &MapSpec::standard(Mapping::Equirect),
        1.0,
    );
    assert!(abs_diff_eq!(h[1].hypot(h[2]), h[0], epsilon = 1e-15));
}

fn opts(method: Method, filter: Filter) -> Options {
    Options {
        method,
        filter,
        threads: 2,
        box_n: None,
    }
}

/// Max and mean S2L2-space error (Euclidean in Stokes space, = the S2L2 distance; a
/// non-finite component where the field's is finite, or the converse, is an infinite
/// error) against `field`, and the number of texels.
fn errors(map: &EnvMap, field: &Field, mask: impl Fn(Dir) -> bool) -> (f64, f64, usize) {
    let (w, h) = (map.image.width(), map.image.height());
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0);
    for j in 0..h {
        for i in 0..w {
            let Some(d) = map.texel_direction(i, j) else {
                continue;
            };
            if !mask(d) {
                continue;
            }
            let t = field.stokes(d, &map.spec, 1.0);
            let s = map.image.get(i, j, 0);
            let e = (0..4)
                .map(|k| err(f64::from(s[k]), t[k], 1.0).powi(2))
                .sum::<f64>()
                .sqrt();
            max = worst(max, e);
            sum += e;
            n += 1;
        }
    }
    (max, sum / n.max(1) as f64, n)
}

/// The fast S2L2 path equals the literal one: encode every tap with
/// `representation::encode_direction`, interpolate the 12-vectors bilinearly, decode with
/// `decode_direction` (independently written taps, away from seams).
#[test]
fn s2l2_resampling_is_encode_interpolate_decode() {
    let src = sky()
        .render(MapSpec::standard(Mapping::Equirect), 48, 24, &["Y"])
        .unwrap();
    for to in [
        "octahedral",
        "cube",
        "cross",
        "hemispheres",
        "equirect:phi-theta",
    ] {
        let to = MapSpec::parse(to).unwrap();
        let (w, h) = match to.mapping {
            Mapping::CubeMap => (60, 10),
            Mapping::Cross => (40, 30),
            Mapping::Hemispheres => (40, 20),
            _ => (20, 20),
        };
        let out = resample(&src, to, w, h, opts(Method::S2l2, Filter::Bilinear), None).unwrap();
        let mut checked = 0;
        for j in 0..h {
            for i in 0..w {
                let Some(d) = to.mapping.texel_direction(w, h, i, j) else {
                    continue;
                };
                let p = Mapping::Equirect.pixel(48, 24, d).unwrap();
                let (fx, fy) = (p[0] - 0.5, p[1] - 0.5);
                let (x0, y0) = (fx.floor(), fy.floor());
                if x0 < 0.0 || y0 < 0.0 || x0 + 1.0 > 47.0 || y0 + 1.0 > 23.0 {
                    continue;
                }
                let (tx, ty) = (fx - x0, fy - y0);
                let mut r = [0.0f64; 12];
                for (di, dj, wt) in [
                    (0, 0, (1.0 - tx) * (1.0 - ty)),
                    (1, 0, tx * (1.0 - ty)),
                    (0, 1, (1.0 - tx) * ty),
                    (1, 1, tx * ty),
                ] {
                    let (ti, tj) = (x0 as usize + di, y0 as usize + dj);
                    let dk = src.texel_direction(ti, tj).unwrap();
                    let s = src.image.get(ti, tj, 0).map(f64::from);
                    let rk = rep::encode_direction(
                        glam::DVec3::from(travel(dk)),
                        FrameField::ThetaPhi,
                        s,
                    );
                    for k in 0..12 {
                        r[k] += wt * rk[k];
                    }
                }
                let want = rep::decode_direction(glam::DVec3::from(travel(d)), to.field, r);
                let got = out.image.get(i, j, 0);
                for k in 0..4 {
                    assert!(
                        abs_diff_eq!(f64::from(got[k]), want[k], epsilon = 2e-5),
                        "{to}: ({i},{j}) {got:?} vs {want:?}"
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > w * h / 3, "{to}: {checked}");
    }
}

#[test]
fn resampling_to_the_same_mapping_is_the_identity() {
    for (m, w, h) in mappings() {
        let spec = MapSpec::standard(m);
        let src = Field::Axial {
            axis: norm([0.2, 0.9, -0.3]),
        }
        .render(spec, w, h, &["R", "G", "B"])
        .unwrap();
        for method in [Method::S2l2, Method::Naive] {
            for filter in [Filter::Nearest, Filter::Bilinear] {
                let out = resample(&src, spec, w, h, opts(method, filter), None).unwrap();
                for (a, b) in out.image.data().iter().zip(src.image.data()) {
                    assert!(
                        abs_diff_eq!(a, b, epsilon = 2e-6),
                        "{m:?} {method:?} {filter:?}: {a} vs {b}"
                    );
                }
            }
        }
    }
}

/// Angle between the viewing direction `d` of an output texel and the singular set of the
/// source's field, in units of the source's local texel size there.
fn texels_from_singular(src: &EnvMap, d: Dir) -> f64 {
    let (w, h) = (src.image.width(), src.image.height());
    let m = src.spec.mapping;
    let p = m.pixel(w, h, d).unwrap();
    let step = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)]
        .iter()
        .filter_map(|&(dx, dy)| m.direction(w, h, p[0] + dx, p[1] + dy))
        .map(|e| angle(d, e))
        .fold(0.0f64, f64::max);
    s2l2::envmap::singular::distance(src.spec.field, travel(d)) / step
}

/// Where the source field turns quickly inside a chart (the θφ pole at the centre of a cube
/// map's +z face; the geodesic field near the octahedral corners; Duff's equator across an
/// equirectangular map) naive interpolation mixes very different frames: S2L2 beats it by
/// a clear factor there, and both agree with the analytic sky away from it.
#[test]
fn s2l2_beats_naive_near_the_singular_set() {
    let field = sky();
    let eq = MapSpec::standard(Mapping::Equirect);
    for (from, w, h, to, tw, th, factor) in [
        ("cube:theta-phi", 192, 32, eq, 128, 64, 20.0),
        ("octahedral", 64, 64, eq, 128, 64, 20.0),
        (
            "equirect:duff",
            128,
            64,
            MapSpec::standard(Mapping::CubeMap),
            192,
            32,
            20.0,
        ),
    ] {
        let src = field
            .render(MapSpec::parse(from).unwrap(), w, h, &["Y"])
            .unwrap();
        let s2 = resample(&src, to, tw, th, opts(Method::S2l2, Filter::Bilinear), None).unwrap();
        let nv = resample(
            &src,
            to,
            tw,
            th,
            opts(Method::Naive, Filter::Bilinear),
            None,
        )
        .unwrap();
        let near = |d: Dir| texels_from_singular(&src, d) < 3.0;
        let (s2_near, _, n_near) = errors(&s2, &field, near);
        let (nv_near, _, _) = errors(&nv, &field, near);
        assert!(n_near >= 8, "{from}: {n_near} texels near");
        assert!(nv_near > 0.05, "{from}: naive near {nv_near}");
        assert!(
            nv_near > factor * s2_near,
            "{from}: s2l2 {s2_near} vs naive {nv_near}"
        );
        // Away from the singular set (≥ 3 texels), S2L2 has the interpolation error of a
        // smooth field (O(texel²); texels of ≈ 0.05 rad here, cube-face edges read the
        // neighbour's nearest texel): below 1e-2. (Naive is not bounded there: octahedral
        // taps across the fold mix frames too.)
        let far = |d: Dir| texels_from_singular(&src, d) >= 3.0;
        let (s2_far, _, _) = errors(&s2, &field, far);
        let (nv_far, _, _) = errors(&nv, &field, far);
        assert!(s2_far < 1e-2, "{from} far: s2l2 {s2_far}, naive {nv_far}");
    }
}

/// With the standard fields (singular sets on chart boundaries, taps per chart) both methods
/// agree with the sky: equirect θφ → cube map, within the bound above.
#[test]
fn standard_fields_resample_accurately() {
    let field = sky();
    let src = field
        .render(MapSpec::standard(Mapping::Equirect), 128, 64, &["Y"])
        .unwrap();
    for method in [Method::S2l2, Method::Naive] {
        let out = resample(
            &src,
            MapSpec::standard(Mapping::CubeMap),
            192,
            32,
            opts(method, Filter::Bilinear),
            None,
        )
        .unwrap();
        let (max, mean, _) = errors(&out, &field, |_| true);
        assert!(max < 2e-3 && mean < 1e-3, "{method:?}: {max} {mean}");
    }
}

#[test]
fn box_filter_downsamples_and_threads_agree() {
    let field = sky();
    let src = field
        .render(MapSpec::standard(Mapping::Equirect), 256, 128, &["Y"])
        .unwrap();
    let to = MapSpec::standard(Mapping::Octahedral);
    let one = Options {
        threads: 1,
        ..opts(Method::S2l2, Filter::Box)
    };
    let a = resample(&src, to, 32, 32, one, None).unwrap();
    let b = resample(&src, to, 32, 32, opts(Method::S2l2, Filter::Box), None).unwrap();
    assert_eq!(a, b);
    let (max, mean, _) = errors(&a, &field, |_| true);
    // A box average of a smooth field of unit scale over a texel of ~0.1 rad.
    assert!(max < 0.05 && mean < 0.01, "box: {max} {mean}");
    // Progress reaches every row.
    let rows = std::sync::atomic::AtomicUsize::new(0);
    let cb = |n: usize| {
        rows.fetch_max(n, std::sync::atomic::Ordering::Relaxed);
    };
    resample(
        &src,
        to,
        32,
        32,
        opts(Method::Naive, Filter::Box),
        Some(&cb),
    )
    .unwrap();
    assert_eq!(rows.into_inner(), 32);
}

#[test]
fn resample_into_overwrites_every_texel_of_a_used_map() {
    let src = sky()
        .render("equirect:duff".parse().unwrap(), 64, 32, &["R", "G"])
        .unwrap();
    // Targets with texels outside the mapped region (the mirror ball's corners, the cross's
    // empty cells), which must come out zero, as from `resample`.
    for (spec, w, h) in [("mirrorball", 24, 24), ("cross", 32, 24), ("cube", 48, 8)] {
        let to: MapSpec = spec.parse().unwrap();
        let image = StokesImage::zeros(w, h, &["R", "G"]).unwrap();
        let mut dst = EnvMap::new(image, to).unwrap();
        for method in [Method::S2l2, Method::Naive] {
            for filter in [Filter::Nearest, Filter::Bilinear, Filter::Box] {
                dst.image.data_mut().fill(f32::NAN);
                resample_into(&src, &mut dst, opts(method, filter), None).unwrap();
                let fresh = resample(&src, to, w, h, opts(method, filter), None).unwrap();
                // Bit for bit (a NaN left over is a difference); how many floats differ.
                let (a, b) = (dst.image.data(), fresh.image.data());
                let diff = a
                    .iter()
                    .zip(b)
                    .filter(|(x, y)| x.to_bits() != y.to_bits())
                    .count();
                assert_eq!(diff, 0, "{spec} {method:?} {filter:?}: of {}", a.len());
            }
        }
    }
    // Other channels, or a size the target mapping does not have, are errors.
    let mut one = EnvMap::new(StokesImage::zeros(48, 8, &["R"]).unwrap(), src.spec).unwrap();
    one.spec = "cube".parse().unwrap();
    let e = resample_into(&src, &mut one, Options::default(), None).unwrap_err();
    assert!(
        matches!(&e, ResampleError::Channels { source, target } if source.len() == 2 && target == &["R"])
    );
    let mut bad = EnvMap::new(StokesImage::zeros(10, 2, &["R", "G"]).unwrap(), src.spec).unwrap();
    bad.spec = "cube".parse().unwrap();
    let e = resample_into(&src, &mut bad, Options::default(), None).unwrap_err();
    assert!(matches!(e, ResampleError::Mapping(_)), "{e}");
}

#[test]
fn bad_sizes_and_unit_helpers() {
    let src = sky()
        .render(MapSpec::standard(Mapping::Equirect), 8, 4, &["Y"])
        .unwrap();
    let cube = MapSpec::standard(Mapping::CubeMap);
    assert!(resample(&src, cube, 10, 4, opts(Method::S2l2, Filter::Nearest), None).is_err());
    assert!(sky().render(cube, 10, 4, &["Y"]).is_err());
    assert!(EnvMap::new(src.image.clone(), cube).is_err());
    // with_field is an exact rotation: the S2L2 vectors do not change.
    let other = src.with_field(FrameField::Geodesic);
    for j in 0..4 {
        for i in 0..8 {
            let d = src.texel_direction(i, j).unwrap();
            let w = glam::Vec3::from(travel(d).map(|c| c as f32));
            let a = rep::encode_direction(w, FrameField::ThetaPhi, src.image.get(i, j, 0));
            let b = rep::encode_direction(w, FrameField::Geodesic, other.image.get(i, j, 0));
            assert!(rep::distance(&a, &b) < 1e-5);
        }
    }
}

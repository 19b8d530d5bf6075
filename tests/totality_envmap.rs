//! Totality of `envmap` on arbitrary floats (the counterpart of `tests/totality.rs`): the
//! mappings' pixel ↔ direction maps and filter taps, the cube face rule, the singular-set
//! distance, the analytic sky fields, the spec parser, the image constructors and the
//! resampler never panic, and give `None`/NaN only where their docs say so. Inputs are
//! weighted to NaN, ±∞, ±0, subnormals, huge values, non-unit and zero directions, sizes
//! 0 and 1, and degenerate cameras.

use approx::abs_diff_eq;
use proptest::prelude::*;
use s2l2::envmap::mapping::{cube_face, cube_face_up, Camera, Dir, MapSpec, Mapping, Sampler};
use s2l2::envmap::resample::{resample, Filter, Method, Options};
use s2l2::envmap::sky::{channel_weight, Field};
use s2l2::envmap::{singular, EnvMap, StokesImage};
use s2l2::FrameField;

#[path = "common/strategies.rs"]
mod strategies;
use strategies::{any_f64, fields};

fn any_dir() -> impl Strategy<Value = Dir> {
    prop::array::uniform3(any_f64())
}

/// Unit directions, including the axes, the cube's edges and corners, and ±0 signs.
fn unit_dir() -> impl Strategy<Value = Dir> {
    prop_oneof![
        3 => prop::array::uniform3(-1.0..1.0f64).prop_filter_map("non-zero", |v| {
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            (n > 1e-3).then(|| v.map(|c| c / n))
        }),
        1 => (0usize..3, prop::bool::ANY, prop::bool::ANY).prop_map(|(a, neg, z)| {
            let mut d = [if z { -0.0 } else { 0.0 }; 3];
            d[a] = if neg { -1.0 } else { 1.0 };
            d
        }),
        1 => prop::array::uniform3(prop::sample::select(vec![-1.0f64, 0.0, 1.0])).prop_filter_map(
            "non-zero",
            |v| {
                let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                (n > 0.0).then(|| v.map(|c| c / n))
            }
        ),
    ]
}

fn camera() -> impl Strategy<Value = Camera> {
    prop_oneof![
        2 => (unit_dir(), unit_dir(), 1.0..179.0f64).prop_map(|(forward, up, fov_deg)| Camera {
            forward,
            up,
            fov_deg
        }),
        1 => (any_dir(), any_dir(), any_f64()).prop_map(|(forward, up, fov_deg)| Camera {
            forward,
            up,
            fov_deg
        }),
    ]
}

fn mapping() -> impl Strategy<Value = Mapping> {
    prop_oneof![
        Just(Mapping::Equirect),
        Just(Mapping::CubeMap),
        Just(Mapping::Cross),
        Just(Mapping::MirrorBall),
        Just(Mapping::Octahedral),
        Just(Mapping::Hemispheres),
        camera().prop_map(Mapping::Perspective),
    ]
}

/// A size that the mapping accepts (its shape rule), small.
fn size_for(m: Mapping, n: usize, k: usize) -> (usize, usize) {
    match m {
        Mapping::CubeMap => (6 * n, n),
        Mapping::Cross => (4 * n, 3 * n),
        Mapping::Hemispheres => (2 * n, n),
        Mapping::Equirect => (2 * n + k % 2, n),
        _ => (n + k, n),
    }
}

fn is_unit(d: Dir) -> bool {
    d.iter().all(|c| c.is_finite())
        && abs_diff_eq!(
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2],
            1.0,
            epsilon = 1e-12
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// `direction`, `texel_direction`, `pixel`, `tap` at any size (accepted or not) and any
    /// coordinates: no panic; at an accepted size, directions are unit, pixels inside the
    /// image, taps inside it; the spherical mappings cover every unit direction.
    #[test]
    fn mappings_total(m in mapping(), n in 0usize..9, k in 0usize..3, x in any_f64(), y in any_f64(),
                      d in any_dir(), u in unit_dir(), p in prop::array::uniform2(any_f64()),
                      ti in prop_oneof![-3i64..4, Just(i64::MIN), Just(i64::MAX)],
                      tj in prop_oneof![-3i64..4, Just(i64::MIN), Just(i64::MAX)],
                      (bw, bh) in (0usize..20, 0usize..20)) {
        // Any size, accepted or not: only "no panic" is claimed.
        let _ = m.check_size(bw, bh);
        let ok_any = m.check_size(bw, bh).is_ok();
        if ok_any {
            let _ = (m.direction(bw, bh, x, y), m.pixel(bw, bh, d), m.tap(bw, bh, p, ti, tj));
        }
        let (w, h) = size_for(m, n, k);
        if m.check_size(w, h).is_err() {
            return Ok(());
        }
        let (wf, hf) = (w as f64, h as f64);
        if let Some(v) = m.direction(w, h, x, y) {
            prop_assert!(is_unit(v), "{m:?} {w}x{h} ({x}, {y}) -> {v:?}");
            prop_assert!((0.0..=wf).contains(&x) && (0.0..=hf).contains(&y));
        }
        for (i, j) in [(0, 0), (w.saturating_sub(1), h.saturating_sub(1)), (w / 2, h / 2)] {
            if let Some(v) = m.texel_direction(w, h, i, j) {
                prop_assert!(is_unit(v));
            }
        }
        for dd in [d, u] {
            if let Some(q) = m.pixel(w, h, dd) {
                prop_assert!(q[0].is_finite() && q[1].is_finite(), "{m:?} {dd:?} -> {q:?}");
                prop_assert!((0.0..=wf).contains(&q[0]) && (0.0..=hf).contains(&q[1]), "{m:?} {dd:?} -> {q:?}");
            }
        }
        if !matches!(m, Mapping::Perspective(_)) {
            prop_assert!(m.pixel(w, h, u).is_some(), "{m:?} does not cover {u:?}");
        }
        if d.iter().any(|c| !c.is_finite()) {
            prop_assert_eq!(m.pixel(w, h, d), None);
        }
        if let Some((i, j)) = m.tap(w, h, p, ti, tj) {
            prop_assert!(i < w && j < h, "{m:?} tap ({ti}, {tj}) at {p:?} -> ({i}, {j})");
        }
        let s = Sampler::new(m, w, h);
        prop_assert_eq!(s.direction(x, y), m.direction(w, h, x, y));
        prop_assert_eq!(s.pixel(d), m.pixel(w, h, d));
    }

    /// The cube face rule on any input (NaN included) names a face; `cube_face_up` is unit.
    #[test]
    fn cube_faces_total(d in any_dir()) {
        let k = cube_face(d);
        prop_assert!(k < 6);
        prop_assert!(is_unit(cube_face_up(k)));
        prop_assert_eq!(cube_face(d.map(|c| c as f32)), cube_face(d.map(|c| c as f32) .map(f64::from)));
    }

    /// The distance to a field's singular set: in [0, π] for unit directions, NaN only for
    /// a NaN component; no panic on anything.
    #[test]
    fn singular_distance_total(f in fields(), u in unit_dir(), d in any_dir()) {
        let _ = singular::distance(f, d);
        let v = singular::distance(f, u);
        if let FrameField::Perspective { up } = f
            && up.iter().any(|c| !c.is_finite()) {
                return Ok(());
            }
        prop_assert!((0.0..=core::f64::consts::PI + 1e-12).contains(&v), "{f:?} {u:?} -> {v}");
    }

    /// The sky fields: physical Stokes vectors (s0 ≥ |(s1, s2, s3)|, finite) for unit
    /// directions, unit parameters and any frame field; no panic on anything.
    #[test]
    fn sky_total(sun in unit_dir(), axis in unit_dir(), s3 in -1.0..=1.0f64, d in unit_dir(),
                 bad in any_dir(), kb in any_f64(), m in mapping(), f in fields(), name in ".{0,3}") {
        let k = channel_weight(&name);
        prop_assert!(k.is_finite() && k > 0.0);
        for sky in [Field::Rayleigh { sun }, Field::Uniform { s3 }, Field::Axial { axis }] {
            let _ = (sky.components(bad, kb), sky.stokes_in(bad, [bad; 3], kb));
            let spec = MapSpec { mapping: m, field: f };
            let s = sky.stokes(d, &spec, k);
            let finite_frame = spec.frame(d).iter().flatten().all(|c| c.is_finite());
            if finite_frame {
                prop_assert!(s.iter().all(|c| c.is_finite()), "{sky:?} {d:?} {f:?} -> {s:?}");
                let pol = (s[1] * s[1] + s[2] * s[2] + s[3] * s[3]).sqrt();
                prop_assert!(pol <= s[0] * (1.0 + 1e-12) + 1e-12, "{sky:?} {d:?} -> {s:?}");
            }
        }
    }

    /// The spec parser on arbitrary text, and on near-valid specs: an error, never a panic;
    /// an accepted perspective spec has a camera that `check_size` accepts.
    #[test]
    fn spec_parser_total(text in ".{0,40}",
                         name in prop::sample::select(vec!["equirect", "perspective", "cube", "cross", "mirrorball", "octahedral", "hemispheres", ""]),
                         keys in prop::collection::vec((prop::sample::select(vec!["forward", "up", "fov", "x"]), ".{0,12}"), 0..3),
                         fld in prop::sample::select(vec!["", ":theta-phi", ":phi-theta", ":geodesic", ":duff", ":cubemap", ":perspective", ":perspective=1,e9,NaN", ":perspective=0,0,0"])) {
        let _ = MapSpec::parse(&text);
        let mut spec = name.to_string();
        for (k, v) in &keys {
            spec.push_str(&format!("/{k}={v}"));
        }
        spec.push_str(fld);
        if let Ok(s) = MapSpec::parse(&spec)
            && let Mapping::Perspective(_) = s.mapping {
                prop_assert!(s.mapping.check_size(4, 3).is_ok(), "{spec} -> {s:?}");
            }
    }

    /// Images and maps from arbitrary sizes and data: a typed error or a value, never a panic.
    #[test]
    fn images_total(w in 0usize..6, h in 0usize..6, extra in 0usize..3, v in any_f64(), m in mapping(), f in fields()) {
        let n = w * h * 4 + extra;
        let data = vec![v as f32; n];
        if let Ok(img) = StokesImage::from_data(w, h, vec!["Y".into()], data) {
            prop_assert_eq!(extra, 0);
            let _ = EnvMap::new(img, MapSpec { mapping: m, field: f });
        }
        let _ = StokesImage::zeros(w, h, &[]);
        let _ = StokesImage::zeros(usize::MAX, 2, &["Y"]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The resampler between any two mappings/fields, any method and filter, with pixels
    /// holding NaN, ±∞, huge or subnormal values: no panic; a finite source of moderate
    /// values gives a finite result.
    #[test]
    fn resample_total(ms in mapping(), fs in fields(), mt in mapping(), ft in fields(),
                      n in 1usize..5, nt in 1usize..5, v in any_f64(), hard in prop::bool::ANY,
                      method in prop::sample::select(vec![Method::S2l2, Method::Naive]),
                      filter in prop::sample::select(vec![Filter::Nearest, Filter::Bilinear, Filter::Box]),
                      box_n in prop::option::of(0usize..4), threads in 0usize..3) {
        let (w, h) = size_for(ms, n, 0);
        let (wt, ht) = size_for(mt, nt, 1);
        if ms.check_size(w, h).is_err() {
            return Ok(());
        }
        let mut img = StokesImage::zeros(w, h, &["Y"]).unwrap();
        for (i, x) in img.data_mut().iter_mut().enumerate() {
            // s0 = 1 + |s| ≥ |s|: physical; or the hard value in every component.
            *x = if hard { v as f32 } else if i % 4 == 0 { 2.0 } else { 0.5 * ((i % 3) as f32 - 1.0) };
        }
        let src = match EnvMap::new(img, MapSpec { mapping: ms, field: fs }) {
            Ok(s) => s,
            Err(_) => return Ok(()),
        };
        let opts = Options { method, filter, threads, box_n };
        let to = MapSpec { mapping: mt, field: ft };
        let Ok(out) = resample(&src, to, wt, ht, opts, None) else {
            return Ok(());
        };
        prop_assert_eq!((out.image.width(), out.image.height()), (wt, ht));
        let field_ok = |f: FrameField| match f {
            FrameField::Perspective { up } => up.iter().all(|c| c.is_finite()),
            _ => true,
        };
        if !hard && field_ok(fs) && field_ok(ft) {
            prop_assert!(out.image.data().iter().all(|x| x.is_finite()), "{ms:?}/{fs:?} -> {mt:?}/{ft:?}");
        }
    }
}

//! OpenEXR I/O of Stokes images (`s2l2::envmap::exr`, feature `exr`) against the Mitsuba 3
//! fixture of `tests/data/envmap/` (rendered by `tests/reference/mitsuba_envmap.py`, read back
//! there by Mitsuba's own EXR reader), and on malformed files.
#![cfg(feature = "exr")]

use approx::abs_diff_eq;
use std::path::{Path, PathBuf};

mod common;
use common::{cross, dot};

use exr::prelude::{
    AnyChannel, AnyChannels, AttributeValue, Encoding, FlatSamples, Image, Layer, LayerAttributes,
    SmallVec, Text, Vec2, WritableImage,
};
use s2l2::envmap::exr::{self as sexr, ExrError, MAPPING_ATTRIBUTE};
use s2l2::envmap::StokesImage;
use s2l2::FrameField;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/envmap")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("s2l2-envmap-exr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `(first field, numbers)` of the data rows of a fixture CSV, and its comment lines.
fn csv(name: &str) -> (Vec<(String, Vec<f64>)>, Vec<String>) {
    let text = std::fs::read_to_string(data(name)).unwrap();
    let comments = text
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(String::from)
        .collect();
    let rows = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut f = l.split(',');
            let key = f.next().unwrap().to_string();
            (key, f.map(|x| x.parse::<f64>().unwrap()).collect())
        })
        .collect();
    (rows, comments)
}

struct View {
    up: [f64; 3],
}

fn views() -> std::collections::HashMap<String, View> {
    csv("mitsuba_views.csv")
        .0
        .into_iter()
        .map(|(k, v)| {
            (
                k,
                View {
                    up: [v[3], v[4], v[5]],
                },
            )
        })
        .collect()
}

/// The polarizer plate's absorbing axis (world), from the views CSV header.
fn absorbing_axis() -> [f64; 3] {
    let comments = csv("mitsuba_views.csv").1;
    let line = comments
        .iter()
        .find(|l| l.contains("absorbing axis"))
        .unwrap();
    let after = line.split("absorbing axis (surface V) ").nth(1).unwrap();
    let v: Vec<f64> = after
        .split(',')
        .next()
        .unwrap()
        .split_whitespace()
        .take(3)
        .map(|x| x.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

struct Pixel {
    view: String,
    x: usize,
    y: usize,
    region: i32,
    d: [f64; 3],
    n: [f64; 3],
    /// `stokes[k][c]`: S{k}.{R,G,B}.
    stokes: [[f32; 3]; 4],
}

fn pixels() -> Vec<Pixel> {
    csv("mitsuba_pixels.csv")
        .0
        .into_iter()
        .map(|(view, v)| Pixel {
            view,
            x: v[0] as usize,
            y: v[1] as usize,
            region: v[2] as i32,
            d: [v[3], v[4], v[5]],
            n: [v[6], v[7], v[8]],
            stokes: std::array::from_fn(|k| std::array::from_fn(|c| v[9 + 3 * k + c] as f32)),
        })
        .collect()
}

/// Angle of the line `e` (perpendicular to the frame's third axis) in the frame's (x̂, ŷ)
/// plane, from x̂ towards ŷ, mod 180°.
fn line_angle_deg(frame: [[f64; 3]; 3], e: [f64; 3]) -> f64 {
    dot(e, frame[1])
        .atan2(dot(e, frame[0]))
        .to_degrees()
        .rem_euclid(180.0)
}

/// AoLP `½ atan2(s2, s1)` in degrees, mod 180°.
fn aolp_deg(s1: f64, s2: f64) -> f64 {
    (0.5 * s2.atan2(s1)).to_degrees().rem_euclid(180.0)
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(180.0);
    d.min(180.0 - d)
}

fn luminance(p: &Pixel, k: usize) -> f64 {
    let w = [0.2126, 0.7152, 0.0722];
    (0..3).map(|c| w[c] * f64::from(p.stokes[k][c])).sum()
}

fn read_ok(name: &str) -> StokesImage {
    let (img, mapping) = sexr::read(&data(name)).unwrap();
    assert_eq!(mapping, None, "Mitsuba writes no mapping attribute");
    img
}

#[test]
fn mitsuba_layout_is_s_k_dot_rgb_next_to_the_film_channels() {
    // The raw file, through the exr crate alone: Mitsuba's channel names and sample types.
    for (name, f16) in [
        ("mitsuba_view_a.exr", false),
        ("mitsuba_view_a_f16.exr", true),
        ("mitsuba_view_b.exr", false),
    ] {
        let raw = exr::prelude::read_first_flat_layer_from_file(data(name)).unwrap();
        let layer = &raw.layer_data;
        let mut names: Vec<String> = layer
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        names.sort();
        let mut expected: Vec<String> = ["B", "G", "R"].map(String::from).to_vec();
        for k in 0..4 {
            for c in ["B", "G", "R"] {
                expected.push(format!("S{k}.{c}"));
            }
        }
        expected.sort();
        assert_eq!(names, expected, "{name}");
        for c in &layer.channel_data.list {
            match (&c.sample_data, f16) {
                (FlatSamples::F16(_), true) | (FlatSamples::F32(_), false) => {}
                _ => panic!("{name}: channel {} has an unexpected sample type", c.name),
            }
        }
        let img = read_ok(name);
        assert_eq!((img.width(), img.height()), (48, 32), "{name}");
        assert_eq!(img.channels(), ["R", "G", "B"], "{name}");
    }
}

#[test]
fn values_match_mitsubas_own_reader_bit_for_bit() {
    let a = read_ok("mitsuba_view_a.exr");
    let b = read_ok("mitsuba_view_b.exr");
    let px = pixels();
    assert!(px.len() > 200);
    for p in &px {
        let img = if p.view == "view_a" { &a } else { &b };
        for c in 0..3 {
            let s = img.get(p.x, p.y, c);
            for (k, sk) in s.iter().enumerate() {
                assert_eq!(
                    sk.to_bits(),
                    p.stokes[k][c].to_bits(),
                    "{} ({}, {}) S{k} channel {c}",
                    p.view,
                    p.x,
                    p.y
                );
            }
        }
    }
}

#[test]
fn half_float_file_is_the_float_file_rounded() {
    // Mitsuba rendered view A twice with the same seed, once stored as f16 (the hdrfilm
    // default). Every f16 value must be the f32 value rounded to nearest f16.
    let a = read_ok("mitsuba_view_a.exr");
    let h = read_ok("mitsuba_view_a_f16.exr");
    assert_eq!(a.data().len(), h.data().len());
    let mut polarized = 0;
    for (i, (x, y)) in a.data().iter().zip(h.data()).enumerate() {
        let rounded = exr::prelude::f16::from_f32(*x).to_f32();
        assert_eq!(rounded.to_bits(), y.to_bits(), "{x} vs {y}");
        match i % 4 {
            0 => assert!(*y > 0.0, "every pixel sees light"),
            1 => polarized += usize::from(*y != 0.0),
            _ => {}
        }
    }
    assert!(polarized > 300, "{polarized}");
}

/// The decisive experiment for the frame of Mitsuba's film: an ideal linear polarizer whose
/// transmitted field is along `d × a` (a = absorbing axis; Korger et al.'s tilted polarizer, as
/// Mitsuba implements it). In the frame `FrameField::Perspective { up }` at the travel
/// direction `−d` (up = the camera's up axis) the AoLP must be that line's angle.
#[test]
fn polarizer_aolp_matches_in_the_perspective_frame_at_minus_d() {
    const TOL_DEG: f64 = 0.05;
    let views = views();
    let a = absorbing_axis();
    let (a_img, b_img) = (read_ok("mitsuba_view_a.exr"), read_ok("mitsuba_view_b.exr"));
    let mut n = 0;
    let mut worst: f64 = 0.0;
    for p in pixels().iter().filter(|p| p.region == 1) {
        let up = views[&p.view].up;
        let w = [-p.d[0], -p.d[1], -p.d[2]];
        let frame = FrameField::Perspective { up }.columns(w);
        let e = cross(p.d, a);
        let expected = line_angle_deg(frame, e);
        // From our reader's pixels (the same numbers as the CSV, checked above).
        let img = if p.view == "view_a" { &a_img } else { &b_img };
        for c in 0..3 {
            let s = img.get(p.x, p.y, c).map(f64::from);
            let dolp = s[1].hypot(s[2]) / s[0];
            assert!(dolp > 0.999 && s[3].abs() < 1e-6 * s[0], "{dolp}");
            let got = aolp_deg(s[1], s[2]);
            let err = angle_diff(got, expected);
            worst = common::worst(worst, err);
            assert!(
                err < TOL_DEG,
                "{} ({}, {}) c{c}: AoLP {got} vs {expected}",
                p.view,
                p.x,
                p.y
            );
            // The alternatives are far off: the frame at +d (mirror image) and the frame with
            // x̂ = normalize(up × d) turned by 90° would both fail.
            let mirror = FrameField::Perspective { up }.columns(p.d);
            assert!(angle_diff(got, line_angle_deg(mirror, e)) > 10.0);
        }
        n += 1;
    }
    assert!(n > 100, "{n} plate pixels");
    // View A sees the transmission axis at 30° from its right towards its up (near the axis).
    let near_centre = pixels()
        .into_iter()
        .filter(|p| p.view == "view_a" && p.region == 1)
        .map(|p| aolp_deg(luminance(&p, 1), luminance(&p, 2)))
        .fold(f64::INFINITY, |m, chi| m.min(angle_diff(chi, 30.0)));
    assert!(near_centre < 0.5, "{near_centre}");
    eprintln!("polarizer: {n} pixels, worst AoLP error {worst:.4} deg");
}

/// A second, independent physical check: Fresnel reflection off the gold sphere is
/// s-polarized (the field along `d × n`), so the AoLP is that line's angle in the same frame.
/// Tolerance 1.5°: the box filter averages each pixel over a footprint of varying normals.
#[test]
fn sphere_reflection_is_s_polarized_in_the_same_frame() {
    let views = views();
    let mut n = 0;
    for p in pixels().iter().filter(|p| p.region == 2) {
        let (s0, s1, s2) = (luminance(p, 0), luminance(p, 1), luminance(p, 2));
        if s1.hypot(s2) < 0.02 * s0 {
            continue; // near normal incidence the AoLP is ill-conditioned
        }
        if luminance(p, 3).abs() > 1e-4 * s0 {
            // Gold turns unpolarized light into linearly polarized light only; a circular
            // part means the footprint also saw the polarizer plate's light in the mirror.
            continue;
        }
        let up = views[&p.view].up;
        let frame = FrameField::Perspective { up }.columns([-p.d[0], -p.d[1], -p.d[2]]);
        let expected = line_angle_deg(frame, cross(p.d, p.n));
        let got = aolp_deg(s1, s2);
        assert!(
            angle_diff(got, expected) < 1.5,
            "{} ({}, {}): {got} vs {expected}",
            p.view,
            p.x,
            p.y
        );
        n += 1;
    }
    assert!(n > 50, "{n} sphere pixels");
}

fn special_values() -> Vec<f32> {
    let mut v = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        f32::MIN,
        f32::MIN_POSITIVE,
        f32::from_bits(1),
        -f32::from_bits(1),
        f32::EPSILON,
    ];
    // Deterministic pseudo-random finite floats.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    while v.len() < 7 * 5 * 3 * 4 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let f = f32::from_bits((state >> 32) as u32);
        if f.is_finite() {
            v.push(f);
        }
    }
    v
}

#[test]
fn write_read_round_trip_is_bit_exact() {
    let vals = special_values();
    let rgb = StokesImage::from_data(7, 5, vec!["R".into(), "G".into(), "B".into()], vals.clone())
        .unwrap();
    let y = StokesImage::from_data(7, 15, vec!["Y".into()], vals).unwrap();
    for (img, mapping) in [
        (&rgb, Some("equirect:theta_phi")),
        (&y, None),
        (&y, Some("perspective/fov=50/up=0,0,1:perspective")),
    ] {
        let path = scratch("round_trip.exr");
        sexr::write(&path, img, mapping).unwrap();
        let (back, m) = sexr::read(&path).unwrap();
        assert_eq!(m.as_deref(), mapping);
        assert_eq!(back.channels(), img.channels());
        assert_eq!((back.width(), back.height()), (img.width(), img.height()));
        let bits = |i: &StokesImage| i.data().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(img));
    }
    // NaN stays NaN (the payload is not promised).
    let mut nan = StokesImage::zeros(2, 1, &["Y"]).unwrap();
    nan.set(1, 0, 0, [f32::NAN, 1.0, -f32::NAN, 0.0]);
    let path = scratch("nan.exr");
    sexr::write(&path, &nan, None).unwrap();
    let back = sexr::read(&path).unwrap().0.get(1, 0, 0);
    assert!(back[0].is_nan() && back[2].is_nan() && back[1] == 1.0);
}

#[test]
fn mitsuba_file_round_trips_and_adds_viewer_channels() {
    let a = read_ok("mitsuba_view_a.exr");
    let path = scratch("mitsuba_copy.exr");
    sexr::write(&path, &a, Some("perspective")).unwrap();
    let (back, m) = sexr::read(&path).unwrap();
    assert_eq!(back, a);
    assert_eq!(m.as_deref(), Some("perspective"));
    // Our file has Mitsuba's channel names, and plain R, G, B = s0.
    let raw = exr::prelude::read_first_flat_layer_from_file(&path).unwrap();
    let ch = |name: &str| {
        raw.layer_data
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap_or_else(|| panic!("{name}"))
            .sample_data
            .clone()
    };
    match (ch("G"), ch("S0.G")) {
        (FlatSamples::F32(g), FlatSamples::F32(s0)) => assert_eq!(g, s0),
        _ => panic!("f32 expected"),
    }
}

#[test]
fn atomic_write_replaces_and_leaves_no_temp_file() {
    let dir = std::env::temp_dir().join(format!("s2l2-envmap-exr-atomic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("map.exr");
    std::fs::write(&path, b"old contents").unwrap();
    let img = StokesImage::zeros(3, 2, &["Y"]).unwrap();
    sexr::write(&path, &img, None).unwrap();
    assert_eq!(sexr::read(&path).unwrap().0, img);
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["map.exr"]);
    // A folder that does not exist: an I/O error, nothing written.
    let bad = dir.join("missing").join("map.exr");
    assert!(matches!(
        sexr::write(&bad, &img, None),
        Err(ExrError::Io { .. })
    ));
    // Bad names and mapping text are typed errors, and the old file stays.
    let dotted = StokesImage::zeros(1, 1, &["A.B"]).unwrap();
    assert!(matches!(
        sexr::write(&path, &dotted, None),
        Err(ExrError::ChannelName { .. })
    ));
    assert!(matches!(
        sexr::write(&path, &img, Some("équirect→cube")),
        Err(ExrError::MappingNotLatin1)
    ));
    assert_eq!(sexr::read(&path).unwrap().0, img);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn assert_clean_error(path: &Path) -> ExrError {
    let r = std::panic::catch_unwind(|| sexr::read(path));
    match r {
        Err(_) => panic!("{}: the reader panicked", path.display()),
        Ok(Ok(_)) => panic!("{}: a broken file was accepted", path.display()),
        Ok(Err(e)) => {
            assert!(!e.to_string().is_empty());
            e
        }
    }
}

#[test]
fn empty_and_non_exr_files_are_clean_errors() {
    let empty = scratch("empty.exr");
    std::fs::write(&empty, b"").unwrap();
    assert!(matches!(
        assert_clean_error(&empty),
        ExrError::Format { .. }
    ));
    let text = scratch("text.exr");
    std::fs::write(&text, b"P6\n2 2\n255\nnot an exr file at all").unwrap();
    assert!(matches!(assert_clean_error(&text), ExrError::Format { .. }));
    let missing = scratch("does_not_exist.exr");
    assert!(matches!(assert_clean_error(&missing), ExrError::Io { .. }));
}

#[test]
fn truncated_files_are_clean_errors() {
    for name in ["mitsuba_view_a.exr", "mitsuba_view_a_f16.exr"] {
        let bytes = std::fs::read(data(name)).unwrap();
        let path = scratch(&format!("trunc_{name}"));
        // Every length through the header, then every 97th byte, then the last bytes.
        let lengths = (0..600)
            .chain((600..bytes.len()).step_by(97))
            .chain(bytes.len() - 8..bytes.len());
        for len in lengths {
            std::fs::write(&path, &bytes[..len]).unwrap();
            let e = assert_clean_error(&path);
            assert!(
                matches!(e, ExrError::Format { .. }),
                "{name} cut at {len}: {e}"
            );
        }
    }
}

#[test]
fn corrupted_bytes_never_panic() {
    let bytes = std::fs::read(data("mitsuba_view_a.exr")).unwrap();
    let path = scratch("flipped.exr");
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut rejected = 0;
    let trials = 400;
    for t in 0..trials {
        let mut b = bytes.clone();
        for _ in 0..1 + t % 4 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            // Half the flips land in the first 1 KiB (header and offset table).
            let range = if t % 2 == 0 { 1024 } else { b.len() };
            let i = (state as usize) % range;
            b[i] ^= 1 << ((state >> 40) % 8);
        }
        std::fs::write(&path, &b).unwrap();
        match std::panic::catch_unwind(|| sexr::read(&path)) {
            Err(_) => panic!("trial {t}: the reader panicked"),
            Ok(Err(e)) => {
                assert!(!e.to_string().is_empty());
                rejected += 1;
            }
            // A flip in a sample value can leave a valid file; it must still be a valid image.
            Ok(Ok((img, _))) => assert_eq!(
                img.data().len(),
                img.width() * img.height() * img.channels().len() * 4
            ),
        }
    }
    assert!(rejected > trials / 4, "{rejected} of {trials} rejected");
}

/// Writes a one-layer file with the given channels through the exr crate directly.
fn raw_file(name: &str, w: usize, h: usize, channels: Vec<(&str, FlatSamples)>) -> PathBuf {
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = channels
        .into_iter()
        .map(|(n, s)| AnyChannel::new(n, s))
        .collect();
    let layer = Layer::new(
        Vec2(w, h),
        LayerAttributes::default(),
        Encoding::UNCOMPRESSED,
        AnyChannels::sort(list),
    );
    let path = scratch(name);
    Image::from_layer(layer).write().to_file(&path).unwrap();
    path
}

#[test]
fn wrong_layouts_are_typed_errors() {
    let f = |n: usize| FlatSamples::F32(vec![0.5; n]);
    // Only film channels.
    let p = raw_file(
        "rgb_only.exr",
        4,
        3,
        vec![("R", f(12)), ("G", f(12)), ("B", f(12))],
    );
    match assert_clean_error(&p) {
        ExrError::NoStokesChannels { found, .. } => assert_eq!(found, ["B", "G", "R"]),
        e => panic!("{e}"),
    }
    // S3.G missing.
    let mut ch = vec![];
    let names: Vec<String> = (0..4)
        .flat_map(|k| ["R", "G", "B"].map(move |c| format!("S{k}.{c}")))
        .filter(|n| n != "S3.G")
        .collect();
    for n in &names {
        ch.push((n.as_str(), f(12)));
    }
    let p = raw_file("missing_s3g.exr", 4, 3, ch);
    match assert_clean_error(&p) {
        ExrError::MissingChannel { channel, .. } => assert_eq!(channel, "S3.G"),
        e => panic!("{e}"),
    }
    // u32 samples.
    let p = raw_file(
        "u32.exr",
        2,
        2,
        vec![
            ("S0.Y", FlatSamples::U32(vec![1; 4])),
            ("S1.Y", f(4)),
            ("S2.Y", f(4)),
            ("S3.Y", f(4)),
        ],
    );
    assert!(matches!(
        assert_clean_error(&p),
        ExrError::UnsupportedSampleType { .. }
    ));
    // Mapping attribute of the wrong type.
    let mut attrs = LayerAttributes::default();
    attrs
        .other
        .insert(Text::from(MAPPING_ATTRIBUTE), AttributeValue::I32(3));
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = (0..4)
        .map(|k| AnyChannel::new(format!("S{k}.Y").as_str(), f(4)))
        .collect();
    let layer = Layer::new(
        Vec2(2, 2),
        attrs,
        Encoding::UNCOMPRESSED,
        AnyChannels::sort(list),
    );
    let p = scratch("mapping_int.exr");
    Image::from_layer(layer).write().to_file(&p).unwrap();
    assert!(matches!(
        assert_clean_error(&p),
        ExrError::MappingNotText { .. }
    ));
    // A one-channel file with non-RGB suffix reads as that channel; film extras (alpha, a
    // weight channel, f16 luminance) are ignored.
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = (0..4)
        .map(|k| AnyChannel::new(format!("S{k}.Y").as_str(), f(4)))
        .collect();
    list.push(AnyChannel::new("A", f(4)));
    list.push(AnyChannel::new("W", FlatSamples::U32(vec![7; 4])));
    list.push(AnyChannel::new(
        "Y",
        FlatSamples::F16(vec![exr::prelude::f16::from_f32(2.0); 4]),
    ));
    let layer = Layer::new(
        Vec2(2, 2),
        LayerAttributes::default(),
        Encoding::UNCOMPRESSED,
        AnyChannels::sort(list),
    );
    let p = scratch("y.exr");
    Image::from_layer(layer).write().to_file(&p).unwrap();
    let (img, _) = sexr::read(&p).unwrap();
    assert_eq!(img.channels(), ["Y"]);
    assert_eq!(img.get(1, 1, 0), [0.5; 4]);
}

/// Patches the `dataWindow` box2i (xmin, ymin, xmax, ymax) of a file we wrote.
fn patch_data_window(bytes: &mut [u8], xmax: i32, ymax: i32) {
    let key = b"dataWindow\0box2i\0";
    let at = bytes
        .windows(key.len())
        .position(|w| w == key)
        .expect("dataWindow attribute")
        + key.len()
        + 4; // attribute size
    bytes[at + 8..at + 12].copy_from_slice(&xmax.to_le_bytes());
    bytes[at + 12..at + 16].copy_from_slice(&ymax.to_le_bytes());
}

#[test]
fn huge_and_inverted_declared_sizes_are_clean_errors() {
    let img = StokesImage::zeros(4, 4, &["Y"]).unwrap();
    let path = scratch("size.exr");
    sexr::write(&path, &img, None).unwrap();
    let good = std::fs::read(&path).unwrap();
    // 2^30 x 2^30 pixels.
    let mut huge = good.clone();
    patch_data_window(&mut huge, (1 << 30) - 1, (1 << 30) - 1);
    std::fs::write(&path, &huge).unwrap();
    match assert_clean_error(&path) {
        ExrError::TooLarge { width, height, .. } => assert_eq!((width, height), (1 << 30, 1 << 30)),
        // exr 1.74 itself refuses a window this large ("invalid data window").
        ExrError::Format { message, .. } => assert!(message.contains("window"), "{message}"),
        e => panic!("{e}"),
    }
    // Just over the limit: 2^14 x (2^14 + 1) > 2^28 pixels.
    let mut over = good.clone();
    patch_data_window(&mut over, (1 << 14) - 1, 1 << 14);
    std::fs::write(&path, &over).unwrap();
    let e = assert_clean_error(&path);
    assert!(matches!(e, ExrError::TooLarge { .. }), "{e}");
    // xmax < xmin: exr 1.74 reads the window with min and max swapped (here x = -1..0), so
    // the pixel data no longer fits it: a decoder error, not a panic.
    let mut inverted = good;
    patch_data_window(&mut inverted, -1, 3);
    std::fs::write(&path, &inverted).unwrap();
    let e = assert_clean_error(&path);
    assert!(matches!(e, ExrError::Format { .. }), "{e}");
}

/// Mitsuba's pixel → ray direction for a `perspective` sensor (`fov_axis = x`): pixel `(x, y)`
/// (column from the left, row from the top) looks along
/// `normalize(f + a·t·r − b·t·(H/W)·u)` with `a = 2(x + ½)/W − 1`, `b = 2(y + ½)/H − 1`,
/// `t = tan(fov_x/2)`, `r = −left` (the camera's right), `u` its up axis.
#[test]
fn mitsuba_pixel_rays_are_the_pinhole_formula() {
    let views: std::collections::HashMap<String, Vec<f64>> =
        csv("mitsuba_views.csv").0.into_iter().collect();
    let mut n = 0;
    for p in pixels() {
        let v = &views[&p.view];
        let (left, up, f) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]);
        let (fov, w, h) = (v[12], v[13], v[14]);
        let t = (fov.to_radians() / 2.0).tan();
        let a = 2.0 * (p.x as f64 + 0.5) / w - 1.0;
        let b = 2.0 * (p.y as f64 + 0.5) / h - 1.0;
        let d: [f64; 3] = std::array::from_fn(|i| f[i] - a * t * left[i] - b * t * (h / w) * up[i]);
        let norm = dot(d, d).sqrt();
        for i in 0..3 {
            assert!(
                abs_diff_eq!(d[i] / norm, p.d[i], epsilon = 1e-6),
                "{} ({}, {}): {:?} vs {:?}",
                p.view,
                p.x,
                p.y,
                d,
                p.d
            );
        }
        n += 1;
    }
    assert!(n > 250);
}

/// End to end: view A (read from Mitsuba's EXR) resampled into view B's camera (same origin,
/// turned 6° and rolled 30°) must reproduce Mitsuba's own render of view B on the polarizer
/// plate, where both renders are exact up to pixel footprints (see the polarizer test).
#[test]
fn mitsuba_view_a_resampled_into_view_b_matches_the_view_b_render() {
    use s2l2::envmap::{resample, EnvMap, MapSpec};
    let views: std::collections::HashMap<String, Vec<f64>> =
        csv("mitsuba_views.csv").0.into_iter().collect();
    let spec = |v: &[f64]| {
        let vec = |i: usize| format!("{},{},{}", v[i], v[i + 1], v[i + 2]);
        MapSpec::parse(&format!(
            "perspective/forward={}/up={}/fov={}",
            vec(6),
            vec(3),
            v[12]
        ))
        .unwrap()
    };
    let a = EnvMap::new(read_ok("mitsuba_view_a.exr"), spec(&views["view_a"])).unwrap();
    let b = read_ok("mitsuba_view_b.exr");
    for method in [resample::Method::S2l2, resample::Method::Naive] {
        let opts = resample::Options {
            method,
            threads: 1,
            ..Default::default()
        };
        let out = resample::resample(&a, spec(&views["view_b"]), 48, 32, opts, None).unwrap();
        let (mut n, mut worst_aolp, mut worst_dolp) = (0, 0.0f64, 0.0f64);
        for p in pixels()
            .iter()
            .filter(|p| p.view == "view_b" && p.region == 1)
        {
            // Only where all four bilinear taps in A are pure plate pixels (fully polarized:
            // DoLP > 0.999 in every channel; the plate's edge pixels mix in the unpolarized
            // environment, and part of B's plate lies outside A's frame).
            let d = out.texel_direction(p.x, p.y).unwrap();
            let Some([x, y]) = a.spec.mapping.pixel(48, 32, d) else {
                continue;
            };
            let (i0, j0) = ((x - 0.5).floor() as i64, (y - 0.5).floor() as i64);
            let pure = |i: i64, j: i64| {
                (0..48).contains(&i)
                    && (0..32).contains(&j)
                    && (0..3).all(|c| {
                        let s = a.image.get(i as usize, j as usize, c);
                        s[1].hypot(s[2]) > 0.999 * s[0]
                    })
            };
            if !(pure(i0, j0) && pure(i0 + 1, j0) && pure(i0, j0 + 1) && pure(i0 + 1, j0 + 1)) {
                continue;
            }
            for c in 0..3 {
                let got = out.image.get(p.x, p.y, c).map(f64::from);
                let want = b.get(p.x, p.y, c).map(f64::from);
                let err = angle_diff(aolp_deg(got[1], got[2]), aolp_deg(want[1], want[2]));
                worst_aolp = common::worst(worst_aolp, err);
                let dolp = got[1].hypot(got[2]) / got[0];
                worst_dolp = common::worst(worst_dolp, common::err(dolp, 1.0, 1.0));
            }
            n += 1;
        }
        eprintln!(
            "A -> B {method:?}: {n} plate pixels, worst AoLP error {worst_aolp:.4} deg, \
             worst |DoLP - 1| {worst_dolp:.2e}"
        );
        assert!(n > 40);
        if method == resample::Method::S2l2 {
            assert!(worst_aolp < 0.1, "{worst_aolp}");
            assert!(worst_dolp < 1e-3, "{worst_dolp}");
        }
    }
}

/// Values across the whole half range and its edges (subnormal, flush to zero, the largest
/// finite half and the largest f32 that rounds to it), ±0, ±∞ and deterministic pseudo-random
/// magnitudes 2⁻³⁰ … 2¹⁵.
fn half_range_values(n: usize) -> Vec<f32> {
    let mut v = vec![
        0.0,
        -0.0,
        1.0,
        -1.0 / 3.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        65504.0,
        -65519.996,
        2f32.powi(-14),        // smallest normal half
        2f32.powi(-24),        // smallest subnormal half
        2f32.powi(-25),        // a tie: rounds to even, 0
        1.5 * 2f32.powi(-25),  // rounds up to 2⁻²⁴
        -3.0 * 2f32.powi(-20), // subnormal half, exact
    ];
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    while v.len() < n {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let u = (state >> 11) as f64 / (1u64 << 53) as f64; // [0, 1)
        let e = -30.0 + 44.9 * u;
        let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
        v.push((sign * e.exp2() * (1.0 + 0.7 * ((state >> 3) & 0xff) as f64 / 255.0)) as f32);
    }
    v.truncate(n);
    v
}

fn write_opts(
    compression: sexr::Compression,
    sample: sexr::Sample,
    threads: usize,
) -> sexr::WriteOptions {
    sexr::WriteOptions {
        compression,
        sample,
        threads,
    }
}

#[test]
fn every_lossless_compression_round_trips_f32_bit_for_bit() {
    let vals = special_values();
    let img = StokesImage::from_data(7, 5, vec!["R".into(), "G".into(), "B".into()], vals).unwrap();
    let bits = |i: &StokesImage| i.data().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let mut lossless = 0;
    for c in sexr::Compression::ALL {
        let path = scratch(&format!("f32_{c}.exr"));
        sexr::write_with(
            &path,
            &img,
            Some("cube"),
            &write_opts(c, sexr::Sample::F32, 1),
        )
        .unwrap();
        let (back, m) = sexr::read(&path).unwrap();
        assert_eq!(
            (m.as_deref(), back.channels()),
            (Some("cube"), img.channels())
        );
        if c.is_lossless_for(sexr::Sample::F32) {
            assert_eq!(bits(&back), bits(&img), "{c}");
            lossless += 1;
        } else {
            // PXR24 keeps 15 of f32's 23 fraction bits (rounded): relative error ≤ 2⁻¹⁶
            // for normal values far from overflow.
            assert_eq!(c, sexr::Compression::Pxr24);
            for (b, a) in back.data().iter().zip(img.data()) {
                if a.is_normal() && a.abs() < 1e38 {
                    assert!((b - a).abs() <= a.abs() * 2f32.powi(-16), "{c}: {a} -> {b}");
                }
            }
        }
    }
    assert_eq!(
        lossless, 7,
        "none, rle, zips, zip, piz, b44, b44a store f32 exactly"
    );
}

#[test]
fn half_is_round_to_nearest_within_2_pow_minus_11() {
    let vals = half_range_values(9 * 4 * 4 * 3);
    let img = StokesImage::from_data(9, 4, vec!["R".into(), "G".into(), "B".into()], vals).unwrap();
    for c in sexr::Compression::ALL {
        if !c.is_lossless_for(sexr::Sample::F16) {
            continue;
        }
        let path = scratch(&format!("f16_{c}.exr"));
        sexr::write_with(&path, &img, None, &write_opts(c, sexr::Sample::F16, 1)).unwrap();
        let (back, _) = sexr::read(&path).unwrap();
        for (b, a) in back.data().iter().zip(img.data()) {
            // Exactly Mitsuba's / OpenEXR's rounding (the fixture test above checks that
            // this conversion matches Mitsuba's f16 film) ...
            assert_eq!(
                b.to_bits(),
                exr::prelude::f16::from_f32(*a).to_f32().to_bits(),
                "{c}: {a}"
            );
            // ... and within the stated bound: 2⁻¹¹ relative in the normal range, 2⁻²⁵
            // absolute below it; ±∞ stays ±∞.
            if a.is_infinite() {
                assert_eq!(b, a);
            } else {
                let bound = (a.abs() * 2f32.powi(-11)).max(2f32.powi(-25));
                assert!((b - a).abs() <= bound, "{c}: {a} -> {b}");
            }
        }
        let at = |i: usize| back.data()[i];
        assert_eq!((at(6), at(7)), (65504.0, -65504.0), "{c}");
        assert_eq!(
            (at(9), at(10), at(11)),
            (2f32.powi(-24), 0.0, 2f32.powi(-24)),
            "{c}"
        );
    }
}

#[test]
fn half_overflow_is_refused_and_leaves_the_old_file() {
    let path = scratch("half_overflow.exr");
    let mut img = StokesImage::zeros(3, 2, &["R", "G"]).unwrap();
    img.set(0, 0, 0, [f32::INFINITY, 0.0, 0.0, 0.0]); // ∞ is kept, not refused
    img.set(1, 1, 0, [65519.0, 65519.0, 0.0, 0.0]); // rounds to 65504
    let o = write_opts(sexr::Compression::Zip, sexr::Sample::F16, 1);
    sexr::write_with(&path, &img, None, &o).unwrap();
    let old = std::fs::read(&path).unwrap();
    assert_eq!(
        sexr::read(&path).unwrap().0.get(1, 1, 0)[..2],
        [65504.0, 65504.0]
    );
    img.set(2, 1, 1, [1.0e5, 0.0, -65520.0, 0.0]);
    match sexr::write_with(&path, &img, None, &o) {
        Err(ExrError::HalfOverflow {
            channel,
            x: 2,
            y: 1,
            value,
        }) => {
            // The first offender, in the order channels are converted (S0.c … S3.c).
            assert_eq!((channel.as_str(), value), ("S0.G", 1.0e5));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(std::fs::read(&path).unwrap(), old);
    // f32 holds it.
    let f32_opts = write_opts(sexr::Compression::Zip, sexr::Sample::F32, 1);
    sexr::write_with(&path, &img, None, &f32_opts).unwrap();
    assert_eq!(
        sexr::read(&path).unwrap().0.get(2, 1, 1),
        [1.0e5, 0.0, -65520.0, 0.0]
    );
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_compression_writes_the_same_bytes() {
    // 70 rows: 70 blocks (none, rle, zips), 5 (zip, pxr24), 3 (piz, b44, b44a).
    let vals = half_range_values(5 * 70 * 4 * 3);
    let img =
        StokesImage::from_data(5, 70, vec!["R".into(), "G".into(), "B".into()], vals).unwrap();
    for sample in [sexr::Sample::F32, sexr::Sample::F16] {
        for c in sexr::Compression::ALL {
            let path = scratch(&format!("par_{c}_{sample:?}.exr"));
            let bytes = |threads| {
                sexr::write_with(
                    &path,
                    &img,
                    Some("octahedral"),
                    &write_opts(c, sample, threads),
                )
                .unwrap();
                std::fs::read(&path).unwrap()
            };
            let one = bytes(1);
            assert_eq!(bytes(3), one, "{c} {sample:?}");
            assert_eq!(bytes(2), one, "{c} {sample:?}");
        }
    }
}

#[cfg(not(feature = "rayon"))]
#[test]
fn parallel_compression_needs_the_rayon_feature() {
    let img = StokesImage::zeros(2, 2, &["Y"]).unwrap();
    let o = write_opts(sexr::Compression::Zip, sexr::Sample::F32, 2);
    assert!(matches!(
        sexr::write_with(&scratch("norayon.exr"), &img, None, &o),
        Err(ExrError::NoParallelism { threads: 2 })
    ));
}

/// Stokes sets (polarsh's four files, `sexr::read_set` / `write_set`): bit-exact round
/// trips in f32, f16 as each value rounded, every file a plain EXR image of one component,
/// and every defect a typed error that names the file.
#[test]
fn stokes_sets_round_trip_and_reject_mismatched_files() {
    let bits = |i: &StokesImage| i.data().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let vals = special_values();
    let rgb = StokesImage::from_data(7, 5, vec!["R".into(), "G".into(), "B".into()], vals.clone())
        .unwrap();
    let dir = scratch("sets");
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a_s%d.exr");
    let o = sexr::WriteOptions::default();
    sexr::write_set(&a, &rgb, Some("cross"), &o).unwrap();
    let (back, m) = sexr::read_set(&a).unwrap();
    assert_eq!(
        (bits(&back), back.channels(), m.as_deref()),
        (bits(&rgb), rgb.channels(), Some("cross"))
    );
    assert_eq!(sexr::read_any(&a).unwrap().0, back);
    // File k holds s_k in plain channels R, G, B (what polarsh's cv2 reader reads).
    for k in 0..4 {
        let file = dir.join(format!("a_s{k}.exr"));
        assert!(
            matches!(sexr::read(&file), Err(ExrError::NoStokesChannels { found, .. })
            if found == ["B", "G", "R"])
        );
    }
    // Half floats: each value rounded, as the single-file writer rounds.
    let half = sexr::WriteOptions {
        sample: sexr::Sample::F16,
        ..o
    };
    let small = StokesImage::from_data(
        3,
        2,
        vec!["Y".into()],
        (0..24).map(|i| i as f32 / 7.0).collect(),
    )
    .unwrap();
    sexr::write_set(&dir.join("h_%d.exr"), &small, None, &half).unwrap();
    sexr::write_with(&dir.join("h.exr"), &small, None, &half).unwrap();
    assert_eq!(
        sexr::read_set(&dir.join("h_%d.exr")).unwrap().0,
        sexr::read(&dir.join("h.exr")).unwrap().0
    );
    // A value beyond the half range writes no file at all.
    let mut big = small.clone();
    big.set(2, 1, 0, [1.0, 2.0, 1e6, 0.0]);
    let e = sexr::write_set(&dir.join("big_%d.exr"), &big, None, &half).unwrap_err();
    assert!(
        matches!(e, ExrError::HalfOverflow { ref channel, x: 2, y: 1, .. } if channel == "S2.Y"),
        "{e}"
    );
    assert!(!dir.join("big_0.exr").exists());
    // Patterns: exactly one %d in the file name.
    for bad in ["a.exr", "a_%d_%d.exr"] {
        let e = sexr::read_set(&dir.join(bad)).unwrap_err();
        assert!(
            matches!(e, ExrError::SetPattern { .. }) && e.to_string().contains("exactly one %d"),
            "{e}"
        );
    }
    // A file of another size or with other channels, or a missing one.
    let other = StokesImage::zeros(6, 5, &["R", "G", "B"]).unwrap();
    sexr::write_set(&dir.join("b_s%d.exr"), &other, None, &o).unwrap();
    std::fs::copy(dir.join("b_s2.exr"), dir.join("a_s2.exr")).unwrap();
    let e = sexr::read_set(&a).unwrap_err();
    assert!(
        matches!(e, ExrError::SetMismatch { ref path, .. } if path.ends_with("a_s2.exr")),
        "{e}"
    );
    assert!(
        e.to_string().contains("6x5 [R, G, B]") && e.to_string().contains("7x5 [R, G, B]"),
        "{e}"
    );
    sexr::write_set(
        &dir.join("c_s%d.exr"),
        &StokesImage::zeros(7, 5, &["Y"]).unwrap(),
        None,
        &o,
    )
    .unwrap();
    std::fs::copy(dir.join("c_s1.exr"), dir.join("a_s2.exr")).unwrap();
    assert!(matches!(
        sexr::read_set(&a),
        Err(ExrError::SetMismatch { .. })
    ));
    std::fs::remove_file(dir.join("a_s3.exr")).unwrap();
    std::fs::copy(dir.join("a_s1.exr"), dir.join("a_s2.exr")).unwrap();
    let e = sexr::read_set(&a).unwrap_err();
    assert!(
        matches!(e, ExrError::Io { ref path, .. } if path.ends_with("a_s3.exr")),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

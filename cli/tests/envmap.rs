//! `s2l2 envmap`: synth → convert → show round trip, the report's files, and bad input
//! (exit status 2 with a message naming the problem).

mod common;

use std::path::{Path, PathBuf};

use common::run as s2l2;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2l2-envmap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn synth_convert_show() {
    let d = tmp("round");
    let eq = d.join("sky.exr");
    let r = s2l2(&[
        "envmap",
        "synth",
        "--field-kind",
        "rayleigh",
        "--sun",
        "0.5,0.3,0.6",
        "--mapping",
        "equirect",
        "--size",
        "64x32",
        p(&eq),
    ]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    assert!(r.stdout.contains("equirect:theta_phi"), "{}", r.stdout);
    // The file carries its mapping: convert needs no --from.
    let (img, attr) = s2l2::envmap::exr::read(&eq).unwrap();
    assert_eq!(attr.as_deref(), Some("equirect:theta_phi"));
    assert_eq!(
        (img.width(), img.height(), img.channels().len()),
        (64, 32, 3)
    );
    let cube = d.join("cube.exr");
    for method in ["s2l2", "naive"] {
        let r = s2l2(&[
            "envmap",
            "convert",
            p(&eq),
            "--to",
            "cube",
            "--size",
            "96x16",
            "--method",
            method,
            "--filter",
            "bilinear",
            "--threads",
            "2",
            p(&cube),
        ]);
        assert_eq!(r.status, 0, "{}", r.stderr);
    }
    let (c, attr) = s2l2::envmap::exr::read(&cube).unwrap();
    assert_eq!(attr.as_deref(), Some("cube:cubemap"));
    assert_eq!((c.width(), c.height()), (96, 16));
    // The converted values agree with the sky rendered directly in the cube map.
    let truth = s2l2::envmap::sky::Field::Rayleigh {
        sun: [0.5, 0.3, 0.6].map(|v: f64| v / (0.7f64).sqrt()),
    }
    .render("cube".parse().unwrap(), 96, 16, &["R", "G", "B"])
    .unwrap();
    let max = c
        .data()
        .iter()
        .zip(truth.image.data())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(max < 0.05, "{max}");
    // Box downsampling and an explicit --from.
    let small = d.join("small.exr");
    let r = s2l2(&[
        "envmap",
        "convert",
        p(&eq),
        "--from",
        "equirect:theta_phi",
        "--to",
        "octahedral",
        "--size",
        "8x8",
        "--filter",
        "box",
        p(&small),
    ]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    let out = d.join("panels");
    let r = s2l2(&[
        "envmap",
        "show",
        p(&cube),
        "--out",
        p(&out),
        "--prefix",
        "c",
    ]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    for panel in ["s0", "s1", "s2", "s3", "dolp", "aolp"] {
        assert!(out.join(format!("c_{panel}.png")).is_file(), "{panel}");
    }
    for kind in [
        &["--field-kind", "uniform", "--s3", "-0.25"][..],
        &["--field-kind", "axial", "--axis", "1,0,0"],
    ] {
        let f = d.join("f.exr");
        let mut args = vec![
            "envmap",
            "synth",
            "--mapping",
            "mirrorball",
            "--size",
            "16x16",
            "--channels",
            "y",
        ];
        args.extend_from_slice(kind);
        args.push(p(&f));
        let r = s2l2(&args);
        assert_eq!(r.status, 0, "{}", r.stderr);
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn report_writes_the_page_and_images() {
    let d = tmp("report");
    let r = s2l2(&[
        "envmap",
        "report",
        "--out",
        p(&d),
        "--runs",
        "1",
        "--bench-size",
        "64x32",
    ]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    let md = std::fs::read_to_string(d.join("envmaps.md")).unwrap();
    for needle in [
        "| experiment",
        "## Throughput",
        "M texels/s",
        "| S2L2 / floor |",
        "GB/s) |",
        "S2L2, one thread / two threads (median times): ",
        "`cube:cubemap` 96×16 → `equirect:theta_phi` 64×32 | 1 |",
        "`cube:cubemap` 96×16 → `equirect:theta_phi` 64×32 | 2 |",
    ] {
        assert!(md.contains(needle), "missing {needle}");
    }
    for line in r.stdout.lines().skip(1) {
        assert!(Path::new(line).is_file(), "{line}");
        assert!(
            md.contains(Path::new(line).file_name().unwrap().to_str().unwrap()),
            "{line}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_is_exit_status_2_with_a_message() {
    let d = tmp("bad");
    let good = d.join("g.exr");
    assert_eq!(
        s2l2(&[
            "envmap",
            "synth",
            "--mapping",
            "equirect",
            "--size",
            "8x4",
            p(&good)
        ])
        .status,
        0
    );
    let junk = d.join("junk.exr");
    std::fs::write(&junk, b"not an exr file").unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let trunc = d.join("trunc.exr");
    std::fs::write(&trunc, &bytes[..bytes.len() / 2]).unwrap();
    let o = d.join("o.exr");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["envmap"], "missing SUBCOMMAND"),
        (vec!["envmap", "warp"], "unknown envmap subcommand"),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "sphere",
                "--size",
                "8x4",
                p(&o),
            ],
            "unknown mapping",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "cube",
                "--size",
                "8x4",
                p(&o),
            ],
            "6n x n",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "equirect",
                "--size",
                "8by4",
                p(&o),
            ],
            "not WxH",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "equirect",
                "--size",
                "0x4",
                p(&o),
            ],
            "not WxH",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "equirect",
                "--size",
                "8x4",
                "--sun",
                "0,0,0",
                p(&o),
            ],
            "--sun",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "equirect",
                "--size",
                "8x4",
                "--field-kind",
                "fog",
                p(&o),
            ],
            "--field-kind",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "equirect:nope",
                "--size",
                "8x4",
                p(&o),
            ],
            "unknown frame field",
        ),
        (
            vec!["envmap", "synth", "--mapping", "equirect", "--size", "8x4"],
            "one output file",
        ),
        (
            vec![
                "envmap",
                "synth",
                "--mapping",
                "equirect",
                "--size",
                "8x4",
                "--bogus",
                "1",
                p(&o),
            ],
            "unknown option",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&good),
                "--to",
                "cube",
                "--size",
                "10x4",
                p(&o),
            ],
            "6n x n",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&good),
                "--to",
                "cube",
                "--size",
                "24x4",
                "--method",
                "fast",
                p(&o),
            ],
            "--method",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&good),
                "--to",
                "cube",
                "--size",
                "24x4",
                "--filter",
                "cubic",
                p(&o),
            ],
            "--filter",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&good),
                "--to",
                "cube",
                "--size",
                "24x4",
                "--threads",
                "0",
                p(&o),
            ],
            "--threads",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&good),
                "--to",
                "perspective/fov=200",
                "--size",
                "8x8",
                p(&o),
            ],
            "fov",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&junk),
                "--to",
                "cube",
                "--size",
                "24x4",
                p(&o),
            ],
            "junk.exr",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&trunc),
                "--to",
                "cube",
                "--size",
                "24x4",
                p(&o),
            ],
            "trunc.exr",
        ),
        (
            vec![
                "envmap",
                "convert",
                p(&good),
                "--from",
                "cube",
                "--to",
                "cube",
                "--size",
                "24x4",
                p(&o),
            ],
            "6n x n",
        ),
        (vec!["envmap", "show", p(&junk), "--out", p(&d)], "junk.exr"),
        (vec!["envmap", "show", p(&good)], "missing --out"),
        (vec!["envmap", "report", "--runs", "0"], "--runs"),
    ];
    for (args, needle) in cases {
        let r = s2l2(&args);
        assert_eq!(r.status, 2, "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.contains(needle),
            "{args:?}: {:?} lacks {needle:?}",
            r.stderr
        );
        assert!(!o.exists(), "{args:?} wrote output");
    }
    // A missing file is an I/O error (status 1), not a usage error.
    let r = s2l2(&[
        "envmap",
        "convert",
        p(&d.join("none.exr")),
        "--to",
        "cube",
        "--size",
        "24x4",
        p(&o),
    ]);
    assert_eq!(r.status, 1, "{}", r.stderr);
    // --flag=value, as everywhere.
    let r = s2l2(&[
        "envmap",
        "convert",
        p(&good),
        "--to=cube",
        "--size=24x4",
        p(&o),
    ]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    assert!(o.exists());
    // Help.
    for sub in ["synth", "convert", "show", "report"] {
        let r = s2l2(&["envmap", sub, "--help"]);
        assert_eq!(r.status, 0);
        assert!(
            r.stdout.starts_with(&format!("Usage: s2l2 envmap {sub}")),
            "{}",
            r.stdout
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn compression_and_half_flags() {
    let d = tmp("flags");
    let synth = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "envmap",
            "synth",
            "--mapping",
            "octahedral",
            "--size",
            "16x16",
            "--threads",
            "2",
        ];
        args.extend_from_slice(extra);
        args.push(p(out));
        s2l2(&args)
    };
    let f32_path = d.join("f32.exr");
    let r = synth(&f32_path, &[]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    let (f32_img, _) = s2l2::envmap::exr::read(&f32_path).unwrap();
    // Every lossless method gives the default file's values bit for bit; --half gives each
    // value rounded to nearest f16.
    for c in ["none", "rle", "zips", "zip", "piz"] {
        let path = d.join(format!("{c}.exr"));
        let r = synth(&path, &["--compression", c]);
        assert_eq!(r.status, 0, "{c}: {}", r.stderr);
        assert_eq!(s2l2::envmap::exr::read(&path).unwrap().0, f32_img, "{c}");
        let half = d.join(format!("{c}_half.exr"));
        let r = synth(&half, &["--compression", c, "--half"]);
        assert_eq!(r.status, 0, "{c}: {}", r.stderr);
        let (h, attr) = s2l2::envmap::exr::read(&half).unwrap();
        assert_eq!(attr.as_deref(), Some("octahedral:geodesic"));
        for (b, a) in h.data().iter().zip(f32_img.data()) {
            let bound = (a.abs() * 2f32.powi(-11)).max(2f32.powi(-25));
            assert!((b - a).abs() <= bound, "{c}: {a} -> {b}");
        }
        assert_ne!(h.data(), f32_img.data(), "{c}: --half rounds");
    }
    let r = synth(&d.join("bad.exr"), &["--compression", "lzw"]);
    assert_eq!(r.status, 2);
    assert!(
        r.stderr.contains("unknown compression \"lzw\""),
        "{}",
        r.stderr
    );
}

/// polarsh's cross cube map and four-file Stokes sets (`tests/data/polarsh/`): converted by
/// `envmap convert` to a strip and back (`--filter nearest`: texels moved, the same numbers),
/// and to θφ frames in the cross, where it gives what polarsh's own conversion wrote.
#[test]
fn convert_reads_and_writes_polarsh_sets() {
    let d = tmp("polarsh");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/polarsh");
    let input = data.join("cathedral_64_s%d.exr");
    let convert = |from: &Path, to: &str, size: &str, out: &Path| {
        let mut args = vec!["envmap", "convert", p(from), "--to", to, "--size", size];
        args.extend(["--filter", "nearest", p(out)]);
        if from == input {
            args.extend(["--from", "cross"]);
        }
        let r = s2l2(&args);
        assert_eq!(r.status, 0, "{}", r.stderr);
        s2l2::envmap::exr::read_any(out).unwrap()
    };
    let (source, _) = s2l2::envmap::exr::read_set(&input).unwrap();
    // Without --from, the set (no s2l2:mapping attribute) is refused with the remedy.
    let r = s2l2(&[
        "envmap",
        "convert",
        p(&input),
        "--to",
        "cube",
        "--size",
        "384x64",
        p(&d.join("x.exr")),
    ]);
    assert_eq!(r.status, 2);
    assert!(
        r.stderr.contains(
            "cathedral_64_s%d.exr: no s2l2:mapping attribute; give the mapping with --from"
        ),
        "{}",
        r.stderr
    );
    // Cross → strip (one file) → cross (a set): the same numbers texel for texel.
    let (strip, attr) = convert(&input, "cube", "384x64", &d.join("strip.exr"));
    assert_eq!(
        (strip.width(), attr.as_deref()),
        (384, Some("cube:cubemap"))
    );
    let (back, attr) = convert(
        &d.join("strip.exr"),
        "cross",
        "256x192",
        &d.join("back_%d.exr"),
    );
    assert_eq!(attr.as_deref(), Some("cross:cubemap"));
    assert!(d.join("back_3.exr").exists());
    // The S2L2 path runs in f32: errors of a few ulps of the texel's intensity s0 per pass.
    let ulps = |a: f32, b: f32, s0: f32| f64::from((a - b).abs()) / f64::from(f32::EPSILON * s0);
    let (mut worst, mut face_texels) = (0.0f64, 0);
    for (a, b) in source.stokes_vectors().iter().zip(back.stokes_vectors()) {
        if a[0] == 0.0 {
            assert_eq!(a, b);
            continue;
        }
        face_texels += 1;
        worst = (0..4).map(|k| ulps(a[k], b[k], a[0])).fold(worst, |w, e| {
            if e.is_nan() {
                f64::INFINITY
            } else {
                w.max(e)
            }
        });
    }
    println!("cross -> strip -> cross: worst {worst:.2} ulps of s0");
    assert_eq!(face_texels, 6 * 64 * 64 * 3);
    assert!(worst <= 16.0, "{worst}");
    // Cross in θφ frames: polarsh's s1, s2.
    let (tp, attr) = convert(&input, "cross:theta_phi", "256x192", &d.join("tp_s%d.exr"));
    assert_eq!(attr.as_deref(), Some("cross:theta_phi"));
    for k in [1, 2] {
        let file = data.join(format!("cathedral_64_theta_phi_s{k}.exr"));
        for j in 0..4 {
            std::fs::copy(&file, d.join(format!("polarsh_{j}.exr"))).unwrap();
        }
        let (theirs, _) = s2l2::envmap::exr::read_set(&d.join("polarsh_%d.exr")).unwrap();
        let mut worst = 0.0f64;
        for (a, b) in tp.stokes_vectors().iter().zip(theirs.stokes_vectors()) {
            let e = if a[0] == 0.0 {
                f64::from((a[k] - b[0]).abs())
            } else {
                ulps(a[k], b[0], a[0])
            };
            worst = if e.is_nan() {
                f64::INFINITY
            } else {
                worst.max(e)
            };
        }
        println!("s{k} in θφ frames against polarsh's: worst {worst:.2} ulps of s0");
        assert!(worst <= 8.0, "{worst}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

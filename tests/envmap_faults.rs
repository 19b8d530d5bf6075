//! The resampler's output pages are first touched by a write: one minor page fault per
//! page on two threads. A band whose first touch is a read (the filters add into the
//! output) maps the shared zero page, and its copy on the first store is a second fault,
//! with a TLB flush on every thread of the process (`s2l2 bench --resample --threads 2`,
//! 998784 texels, a fresh 48 MB output each run: 164 ns per texel with the read first, 36
//! with the write, on the 2-core machine of this project). Shown failing with the read
//! first: 9240 faults for 4608 pages (4631 with the write). Its own test binary, so that
//! no other test's faults are counted; Linux only (`/proc/self/stat`).

#![cfg(target_os = "linux")]

use s2l2::envmap::mapping::{MapSpec, Mapping};
use s2l2::envmap::resample::{resample, Filter, Method, Options};
use s2l2::envmap::sky::Field;

/// This process's minor page faults so far (`/proc/self/stat`, field 10).
fn minor_faults() -> u64 {
    let stat = std::fs::read_to_string("/proc/self/stat").expect("/proc/self/stat");
    // Fields after the parenthesized command name, which may hold spaces.
    let rest = &stat[stat.rfind(')').expect("comm") + 2..];
    rest.split(' ')
        .nth(7)
        .expect("minflt")
        .parse()
        .expect("a count")
}

#[test]
fn output_pages_fault_once() {
    let sun = [0.6, 0.35, 0.72];
    let eq = MapSpec::standard(Mapping::Equirect);
    let src = Field::Rayleigh { sun }
        .render(eq, 64, 32, &["R", "G", "B"])
        .unwrap();
    let (w, h) = (1536usize, 256usize); // 48 B a texel: 18.9 MB, a fresh mapping
    let pages = (w * h * 48).div_ceil(4096) as u64;
    for method in [Method::S2l2, Method::Naive] {
        let opts = Options {
            method,
            filter: Filter::Bilinear,
            threads: 2,
            box_n: None,
        };
        let cube = MapSpec::standard(Mapping::CubeMap);
        let before = minor_faults();
        let out = resample(&src, cube, w, h, opts, None).unwrap();
        let faults = minor_faults() - before;
        assert!(out.image.data().iter().all(|v| v.is_finite()));
        // One per page, and a margin for the resampler's own tables and threads.
        assert!(
            faults < pages + pages / 4,
            "{method:?}: {faults} minor faults for {pages} output pages"
        );
    }
}

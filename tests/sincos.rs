//! Accuracy of the crate's own `sin_cos` (src/math/sincos.rs) for |x| ≤
//! `SIN_COS_POLY_LIMIT`: f64 against mpmath (tests/data/sincos_f64.tsv, written
//! by tests/reference/sincos.py), f32 against the standard library's f64
//! `sin_cos`, plus the identities it must keep exactly.

use approx::abs_diff_eq;
use s2l2::math::{sin_cos, SIN_COS_POLY_LIMIT};
use s2l2_codegen::accuracy::err;

/// Max error in f64 ulps over the mpmath inputs (measured: 0.7733, see the report
/// printed by `cargo test --test sincos -- --nocapture`).
const F64_ULPS: f64 = 0.8;
// The bound model assumes 1 ulp in f64; the measurement must stay within it.
const _: () =
    assert!(F64_ULPS <= s2l2_codegen::bound::model::sin_cos_ulps(s2l2_codegen::Precision::F64));
/// Max error in f32 ulps (measured: 0.5009 over every f32 of the range): the
/// proved bound models' constant (`s2l2_codegen::bound::model::sin_cos_ulps`),
/// which the exhaustive test proves.
const F32_ULPS: f64 = s2l2_codegen::bound::model::sin_cos_ulps(s2l2_codegen::Precision::F32);

fn ulp64(t: f64) -> f64 {
    let e = ((t.abs().to_bits() >> 52) as i32).max(1) - 1075;
    2f64.powi(e)
}

fn ulp32(t: f64) -> f64 {
    let t = t.abs();
    if t < f64::from(f32::MIN_POSITIVE) {
        2f64.powi(-149)
    } else {
        2f64.powi(t.log2().floor() as i32 - 23)
    }
}

fn hex(s: &str) -> f64 {
    f64::from_bits(u64::from_str_radix(s, 16).expect("hex bits"))
}

/// The max error in f64 ulps of `f` (the `sin_cos` under test) over the mpmath
/// inputs, with its input and the number of inputs. A NaN or ±∞ result is an
/// infinite error (`s2l2_codegen::accuracy::err`).
fn f64_error(f: impl Fn(f64) -> (f64, f64)) -> (f64, f64, usize) {
    let data = include_str!("data/sincos_f64.tsv");
    let (mut n, mut worst, mut at) = (0, 0.0f64, 0.0f64);
    for line in data.lines().filter(|l| !l.starts_with('#')) {
        let v: Vec<f64> = line.split(' ').map(hex).collect();
        let [x, sh, sl, ch, cl] = v[..] else {
            panic!("bad line {line:?}")
        };
        let (s, c) = f(x);
        for (got, hi, lo) in [(s, sh, sl), (c, ch, cl)] {
            // |(got − hi) − lo| in ulps of hi.
            let err = err(got - hi, lo, ulp64(hi));
            if err > worst {
                (worst, at) = (err, x);
            }
        }
        if x == 0.0 {
            assert_eq!(s.to_bits(), x.to_bits(), "sin(±0) = ±0");
            assert_eq!(c, 1.0);
        }
        n += 1;
    }
    (worst, at, n)
}

/// The f64 check: the max error within [`F64_ULPS`] over more than 5000 inputs.
fn check_f64(f: impl Fn(f64) -> (f64, f64)) {
    let (worst, at, n) = f64_error(f);
    assert!(n > 5000, "{n} inputs");
    println!("f64: max error {worst:.4} ulp at x = {at:e} ({n} inputs, mpmath)");
    assert!(worst <= F64_ULPS, "{worst} ulp at {at:e}");
}

#[test]
fn f64_against_mpmath() {
    check_f64(sin_cos);
}

/// The hard f32 inputs: zeros, subnormals, multiples of π/4 ± ulps, the limit ± ulps.
fn hard_f32() -> Vec<f32> {
    let mut v = vec![0.0, -0.0, f32::from_bits(1), f32::MIN_POSITIVE, 1e-30, 1e-4];
    for k in 1..20_000u32 {
        let x = (f64::from(k) * core::f64::consts::FRAC_PI_4) as f32;
        if f64::from(x) <= SIN_COS_POLY_LIMIT {
            for d in [-2i32, -1, 0, 1, 2] {
                v.push(f32::from_bits(x.to_bits().wrapping_add_signed(d)));
            }
        }
    }
    let l = SIN_COS_POLY_LIMIT as f32;
    v.extend((0..4).map(|d| f32::from_bits(l.to_bits() - d)));
    v
}

/// `f(x)`, checked to be the mirror bits of `f(−x)`: `sin` odd, `cos` even.
fn mirrored(f: &impl Fn(f32) -> (f32, f32), x: f32) -> (f32, f32) {
    let (s, c) = f(x);
    let (sn, cn) = f(-x);
    assert_eq!(
        ((-s).to_bits(), c.to_bits()),
        (sn.to_bits(), cn.to_bits()),
        "{x:e}"
    );
    (s, c)
}

/// The max f32 error of `f` (the `sin_cos` under test) over `xs` (and −xs, checked
/// to be the mirror bits), with its input; a NaN or ±∞ result is an infinite error.
fn f32_error(xs: impl Iterator<Item = f32>, f: impl Fn(f32) -> (f32, f32)) -> (f64, f32) {
    let (mut worst, mut at) = (0.0f64, 0.0f32);
    for x in xs {
        let (s, c) = mirrored(&f, x);
        let (ts, tc) = f64::sin_cos(f64::from(x));
        for (got, t) in [(s, ts), (c, tc)] {
            let err = err(f64::from(got), t, ulp32(t));
            if err > worst {
                (worst, at) = (err, x);
            }
        }
    }
    (worst, at)
}

/// The f32 check: the max error over every 1021st f32 of the range and the hard
/// cases within [`F32_ULPS`].
fn check_f32(f: impl Fn(f32) -> (f32, f32)) {
    let top = (SIN_COS_POLY_LIMIT as f32).to_bits();
    let stride = (0..=top).step_by(1021).map(f32::from_bits);
    let (worst, at) = f32_error(stride.chain(hard_f32()), f);
    println!("f32: max error {worst:.4} ulp at x = {at:e} (every 1021st f32 and hard cases)");
    assert!(worst <= F32_ULPS, "{worst} ulp at {at:e}");
}

#[test]
fn f32_against_f64() {
    check_f32(sin_cos);
}

/// Both checks fail when one input's cosine (even, so that the mirror check still
/// holds) is NaN, or 10 ulps off.
#[test]
fn the_checks_fail_on_one_nan_or_one_result_10_ulps_off() {
    // A non-zero mpmath input, and a hard f32 input (both among those checked).
    let x64 = include_str!("data/sincos_f64.tsv")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| hex(l.split(' ').next().unwrap()))
        .find(|&x| x > 0.5)
        .unwrap();
    let x32 = hard_f32()[20];
    assert!(x32 > 0.5);
    let nan64 = |x: f64| {
        let (s, c) = sin_cos(x);
        (s, if x == x64 { f64::NAN } else { c })
    };
    let off64 = |x: f64| {
        let (s, c) = sin_cos(x);
        (s, if x == x64 { c + 10.0 * ulp64(c) } else { c })
    };
    let nan32 = |x: f32| {
        let (s, c) = sin_cos(x);
        (s, if x.abs() == x32 { f32::NAN } else { c })
    };
    let off32 = |x: f32| {
        let (s, c) = sin_cos(x);
        let d = (10.0 * ulp32(f64::from(c))) as f32;
        (s, if x.abs() == x32 { c + d } else { c })
    };
    assert!(f64_error(nan64).0.is_infinite() && f64_error(off64).0 > 9.0);
    assert!(std::panic::catch_unwind(|| check_f64(nan64)).is_err());
    assert!(std::panic::catch_unwind(|| check_f64(off64)).is_err());
    assert!(std::panic::catch_unwind(|| check_f32(nan32)).is_err());
    assert!(std::panic::catch_unwind(|| check_f32(off32)).is_err());
}

/// Max error in f32 ulps beyond the polynomial's range, where `sin_cos` is the
/// platform's `f32::sin_cos` (or libm's `sincosf`), against the f64 platform
/// function (measured on every f32: 0.5607 at 4.4961822e15).
const F32_BEYOND_ULPS: f64 = 1.0;
/// Every `STRIDE`th f32 beyond the range is measured against f64 (the f64
/// reference of a large argument costs 150 ns; the whole set is 7 times the
/// polynomial range's time).
const BEYOND_STRIDE: usize = 61;
/// Max `|s² + c² − 1|` (computed in f64) in units of ε₃₂ = 2⁻²³ for every finite
/// f32 beyond the range: on the unit circle to rounding (docs/reliability.md;
/// within the range the error bound [`F32_ULPS`] implies it).
const F32_CIRCLE_EPS: f64 = 1.0;

/// The exhaustive f32 result: the max errors (ulps) with their inputs within the
/// polynomial's range (every input) and beyond it (every [`BEYOND_STRIDE`]th
/// finite input), the max distance from the unit circle (ε₃₂) with its input over
/// every finite input beyond the range, and how many NaN or ±∞ inputs gave two NaNs.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Exhaustive {
    poly: (f64, f32),
    beyond: (f64, f32),
    circle: (f64, f32),
    nan_inputs: u64,
}

/// The larger error of two `(error, input)`, the smaller |input| on a tie (so the
/// result does not depend on how the inputs were split among threads).
fn larger(a: (f64, f32), b: (f64, f32)) -> (f64, f32) {
    if b.0 > a.0 || (b.0 == a.0 && b.1.abs() < a.1.abs()) {
        b
    } else {
        a
    }
}

/// The max distance of `f(x)` and `f(−x)` from the unit circle, in ε₃₂ (infinite
/// for a NaN or ±∞ result), with its input, over `xs`; `−x` must give the mirror
/// bits of `x`.
fn circle_error(xs: impl Iterator<Item = f32>, f: impl Fn(f32) -> (f32, f32)) -> (f64, f32) {
    let mut r = (0.0, 0.0);
    for x in xs {
        let (s, c) = mirrored(&f, x);
        let (s, c) = (f64::from(s), f64::from(c));
        let e = err(s.mul_add(s, c * c), 1.0, f64::from(f32::EPSILON));
        let e = if s.abs() > 1.0 || c.abs() > 1.0 {
            f64::INFINITY
        } else {
            e
        };
        r = larger(r, (e, x));
    }
    r
}

/// Every one of the 2³² f32 bit patterns through `f` (the `sin_cos` under test),
/// split across `std::thread::available_parallelism()` threads: each non-negative
/// pattern `x` (from +0 to the NaNs) checks `x` and `−x` (the mirror bits; within
/// the range the error against f64, beyond it the distance from the unit circle),
/// so both signs are covered. A NaN or ±∞ input must give NaN for both.
fn f32_exhaustive_error(f: impl Fn(f32) -> (f32, f32) + Sync) -> Exhaustive {
    use std::sync::atomic::{AtomicU32, Ordering};
    const CHUNK: u32 = 1 << 22;
    let top = (SIN_COS_POLY_LIMIT as f32).to_bits();
    let inf = f32::INFINITY.to_bits();
    let next = AtomicU32::new(0); // the next chunk of CHUNK patterns
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let worker = || {
        let mut r = Exhaustive {
            poly: (0.0, 0.0),
            beyond: (0.0, 0.0),
            circle: (0.0, 0.0),
            nan_inputs: 0,
        };
        loop {
            let c = next.fetch_add(1, Ordering::Relaxed);
            if c >= (1u32 << 31) / CHUNK {
                return r;
            }
            let bits = c * CHUNK..(c + 1) * CHUNK;
            let finite = bits.start.min(inf)..bits.end.min(inf);
            let poly = bits.start.min(top + 1)..bits.end.min(top + 1);
            let beyond = finite.start.max(top + 1)..finite.end.max(top + 1);
            let sample = beyond.clone().step_by(BEYOND_STRIDE).map(f32::from_bits);
            r.poly = larger(r.poly, f32_error(poly.map(f32::from_bits), &f));
            r.beyond = larger(r.beyond, f32_error(sample, &f));
            r.circle = larger(r.circle, circle_error(beyond.map(f32::from_bits), &f));
            for x in (bits.start.max(inf)..bits.end.max(inf)).map(f32::from_bits) {
                for x in [x, -x] {
                    let (s, c) = f(x);
                    assert!(s.is_nan() && c.is_nan(), "{x:?}: ({s:?}, {c:?})");
                }
                r.nan_inputs += 2;
            }
        }
    };
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads).map(|_| scope.spawn(worker)).collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("worker"))
            .reduce(|a, b| Exhaustive {
                poly: larger(a.poly, b.poly),
                beyond: larger(a.beyond, b.beyond),
                circle: larger(a.circle, b.circle),
                nan_inputs: a.nan_inputs + b.nan_inputs,
            })
            .expect("one worker")
    })
}

/// The exhaustive check: within [`F32_ULPS`] for |x| ≤ the limit, within
/// [`F32_BEYOND_ULPS`] beyond it and on the unit circle, NaN for
/// NaN and ±∞.
fn check_f32_exhaustive(f: impl Fn(f32) -> (f32, f32) + Sync) {
    let start = std::time::Instant::now();
    let r = f32_exhaustive_error(f);
    println!(
        "f32, all 2^32 inputs ({:.1} s, {} threads): max error {:.4} ulp at x = {:e} \
         (|x| <= 2^20); beyond (the platform function, every {BEYOND_STRIDE}th) {:.4} ulp \
         at x = {:e}; max |s^2 + c^2 - 1| {:.4} eps32 at x = {:e}; {} NaN/inf inputs give NaN",
        start.elapsed().as_secs_f64(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        r.poly.0,
        r.poly.1,
        r.beyond.0,
        r.beyond.1,
        r.circle.0,
        r.circle.1,
        r.nan_inputs
    );
    let non_finite = (1u64 << 31) - u64::from(f32::INFINITY.to_bits());
    assert_eq!(r.nan_inputs, 2 * non_finite);
    assert!(r.poly.0 <= F32_ULPS, "{} ulp at {:e}", r.poly.0, r.poly.1);
    let (e, x) = r.beyond;
    assert!(e <= F32_BEYOND_ULPS, "beyond the range: {e} ulp at {x:e}");
    let (e, x) = r.circle;
    assert!(e <= F32_CIRCLE_EPS, "|s^2 + c^2 - 1| = {e} eps32 at {x:e}");
}

/// Every f32, all 2³² bit patterns (in CI, `.ci/run`; a minute or more in release):
/// `cargo test --release --test sincos -- --ignored --nocapture`.
#[test]
#[ignore]
fn f32_exhaustive() {
    check_f32_exhaustive(sin_cos);
}

#[test]
fn tiny_and_zero_keep_the_argument() {
    // sin x = x and cos x = 1 after rounding for |x| < 2^-27 (f64), 2^-12 (f32).
    for x in [
        0.0f64, -0.0, 5e-324, -5e-324, 1e-310, 2.2e-308, -1e-20, 7e-9,
    ] {
        assert_eq!(sin_cos(x).0.to_bits(), f64::to_bits(x), "{x:e}");
        assert_eq!(sin_cos(x).1, 1.0);
    }
    for x in [0.0f32, -0.0, 1e-45, -1e-40, 1e-38, 3e-5] {
        assert_eq!(sin_cos(x).0.to_bits(), f32::to_bits(x), "{x:e}");
        assert_eq!(sin_cos(x).1, 1.0);
    }
}

#[test]
fn outside_the_range_is_the_platform_function() {
    let l = SIN_COS_POLY_LIMIT;
    for x in [
        f64::from_bits(l.to_bits() + 1),
        -f64::from_bits(l.to_bits() + 1),
        1e15,
        f64::MAX,
    ] {
        let (s, c) = sin_cos(x);
        #[cfg(feature = "std")]
        assert_eq!((s.to_bits(), c.to_bits()), {
            let (a, b) = x.sin_cos();
            (a.to_bits(), b.to_bits())
        });
        assert!(abs_diff_eq!(s * s + c * c, 1.0, epsilon = 1e-15));
    }
    for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan());
    }
    for x in [f32::INFINITY, f32::NAN, 1e30] {
        let (s, c) = sin_cos(x);
        assert_eq!(s.is_nan(), !x.is_finite());
        assert_eq!(c.is_nan(), !x.is_finite());
    }
}

//! Inputs found by the fuzz targets in `fuzz/` (see `docs/reliability.md`),
//! replayed in the normal test tree (no nightly, no sanitizer).

#![cfg(feature = "exr")]

use std::path::Path;
use std::time::Instant;

/// The slowest input of the `exr` fuzz run (a mutated `mitsuba_view_a_f16.exr`,
/// 34 s under the sanitizer): the reader returns (an image or an error) without
/// panicking, and in bounded time (0.36 s in release when this was written).
#[test]
fn exr_slow_unit_returns() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/exr-slow-1e85bab7.exr");
    let t = Instant::now();
    let result = s2l2::envmap::exr::read(&path);
    let dt = t.elapsed();
    eprintln!(
        "exr slow unit: {:?} in {dt:?}",
        result.as_ref().map(|(i, _)| (i.width(), i.height()))
    );
    assert!(dt.as_secs() < 10, "{dt:?}");
}

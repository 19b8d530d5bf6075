//! `s2l2::envmap::exr::read` on arbitrary bytes (through a file in the
//! fuzzer's temporary folder, since the reader takes a path): never panics;
//! an accepted image is consistent (data length = width · height · channels · 4).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

fn path() -> &'static PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = if std::path::Path::new("/dev/shm").is_dir() {
            PathBuf::from("/dev/shm")
        } else {
            std::env::temp_dir()
        };
        dir.join(format!("s2l2-fuzz-exr-{}.exr", std::process::id()))
    })
}

fuzz_target!(|data: &[u8]| {
    std::fs::write(path(), data).unwrap();
    if let Ok((img, _mapping)) = s2l2::envmap::exr::read(path()) {
        assert_eq!(
            img.data().len(),
            img.width() * img.height() * img.channels().len() * 4
        );
    }
});

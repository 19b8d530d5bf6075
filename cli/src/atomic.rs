//! Atomic file output: every file the CLI writes goes through [`write_atomic`]
//! (or [`write_atomic_with`] for output produced piece by piece), so that an
//! interrupted or failed write leaves either the old file or none at `path`,
//! never a truncated one.
//!
//! Protocol (POSIX): create a new temporary file `.NAME.PID.N.tmp` in the same
//! folder as `path` (so that the rename cannot cross file systems), write it
//! fully, `fsync` it, `rename` it over `path` (atomic on POSIX file systems),
//! then `fsync` the folder so that the rename itself is durable. On any error
//! the temporary file is removed. A process killed mid-write (SIGKILL) can leave
//! its temporary file behind, under a name no reader asks for; `path` is intact.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes the temporary files of one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (see the module docs).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes what `fill` writes to `path` atomically: `fill` gets a buffered writer
/// on the temporary file; `path` is replaced only after `fill` returned `Ok`
/// and the data reached the disk.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> io::Result<()>
where
    F: FnOnce(&mut BufWriter<&mut File>) -> io::Result<()>,
{
    let dir = folder(path);
    let tmp = temp_path(path, &dir)?;
    let mut file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
    let result = (|| {
        let mut w = BufWriter::with_capacity(1 << 16, &mut file);
        fill(&mut w)?;
        w.flush()?;
        drop(w);
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    // The rename is done; make it durable. A folder that cannot be opened or
    // synced (some file systems) does not undo the completed write.
    if let Ok(d) = File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// The folder of `path` (`.` for a bare file name).
fn folder(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf()
}

fn temp_path(path: &Path, dir: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{}: not a file name", path.display()),
        )
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    Ok(dir.join(format!(
        ".{}.{}.{n}.tmp",
        name.to_string_lossy(),
        std::process::id()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("s2l2-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_and_leaves_no_temporary() {
        let d = scratch("replace");
        let p = d.join("out.txt");
        std::fs::write(&p, "old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(entries(&d), ["out.txt"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_failed_fill_keeps_the_old_file_and_removes_the_temporary() {
        let d = scratch("fail");
        let p = d.join("out.txt");
        std::fs::write(&p, "old").unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(&[b'x'; 100_000])?;
            Err(io::Error::other("conversion failed"))
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "conversion failed");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(entries(&d), ["out.txt"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_missing_folder_or_a_folder_as_target_is_an_error() {
        let d = scratch("missing");
        assert!(write_atomic(&d.join("no/such/dir/f"), b"x").is_err());
        // The target is an existing folder: the rename fails, nothing is left.
        std::fs::create_dir(d.join("sub")).unwrap();
        assert!(write_atomic(&d.join("sub"), b"x").is_err());
        assert_eq!(entries(&d), ["sub"]);
        assert!(write_atomic(Path::new("/"), b"x").is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}

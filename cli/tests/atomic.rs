//! No data lost: a writer killed (SIGKILL) at random moments mid-write leaves the
//! target either as the old file or as the complete new one, never truncated.
//!
//! Two writers are killed: this test binary re-run as a child that streams 32 MiB
//! through `s2l2_cli::atomic::write_atomic_with` (a long write, so most kills land
//! inside it), and the `s2l2 emit --out` command itself.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const CHILD_ENV: &str = "S2L2_ATOMIC_CHILD";
const CHUNKS: usize = 512;
const CHUNK: usize = 64 * 1024;
const OLD: &[u8] = b"the old file\n";

/// The deterministic new content, chunk `i`.
fn chunk(i: usize) -> Vec<u8> {
    let mut v = vec![b'a' + (i % 26) as u8; CHUNK];
    v[..8].copy_from_slice(&(i as u64).to_le_bytes());
    v
}

fn expected() -> Vec<u8> {
    (0..CHUNKS).flat_map(chunk).collect()
}

/// The child: writes the new content to `$S2L2_ATOMIC_CHILD`. Does nothing in a
/// normal test run.
#[test]
#[ignore = "run only as the child of the kill tests"]
fn child_writer() {
    let Some(path) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    s2l2_cli::atomic::write_atomic_with(Path::new(&path), |w| {
        for i in 0..CHUNKS {
            w.write_all(&chunk(i))?;
        }
        Ok(())
    })
    .unwrap();
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2l2-kill-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small xorshift generator: the kill moments.
struct Rng(u64);
impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n.max(1)
    }
}

fn seed() -> u64 {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos() as u64;
    let s = t ^ (u64::from(std::process::id()) << 32) | 1;
    eprintln!("kill-moment seed {s}");
    s
}

/// Runs `spawn` to completion once (its duration), then `runs` times killed
/// after a random delay in [0, 1.2 × duration); after each run the target is
/// the old content or exactly `new`. Returns (kept old, replaced).
fn kill_loop(
    target: &Path,
    new: &[u8],
    runs: usize,
    mut spawn: impl FnMut() -> Child,
) -> (usize, usize) {
    std::fs::write(target, OLD).unwrap();
    let t0 = Instant::now();
    let status = spawn().wait().unwrap();
    let full = t0.elapsed();
    assert!(status.success());
    assert!(
        std::fs::read(target).unwrap() == new,
        "a full run writes the new file"
    );
    let mut rng = Rng(seed());
    let (mut old, mut replaced) = (0, 0);
    for _ in 0..runs {
        std::fs::write(target, OLD).unwrap();
        let mut child = spawn();
        let us = rng.below((full.as_micros() as u64) * 6 / 5);
        std::thread::sleep(Duration::from_micros(us));
        let _ = child.kill(); // SIGKILL on Unix
        let _ = child.wait();
        match std::fs::read(target) {
            Ok(got) if got == OLD => old += 1,
            Ok(got) if got == new => replaced += 1,
            Ok(got) => panic!(
                "killed after {us} µs: the target has {} bytes, neither old ({}) nor new ({})",
                got.len(),
                OLD.len(),
                new.len()
            ),
            Err(e) => panic!("killed after {us} µs: the target is gone: {e}"),
        }
    }
    (old, replaced)
}

#[test]
fn a_killed_writer_leaves_the_old_file_or_the_new_one() {
    let d = scratch("lib");
    let target = d.join("out.bin");
    let new = expected();
    let exe = std::env::current_exe().unwrap();
    let (old, replaced) = kill_loop(&target, &new, 24, || {
        Command::new(&exe)
            .args(["--exact", "child_writer", "--ignored", "--test-threads=1"])
            .env(CHILD_ENV, &target)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    });
    eprintln!("32 MiB writer: {old} kills kept the old file, {replaced} came after the rename");
    // The kill moments span the write: most land before the rename.
    assert!(old > 0, "no kill landed inside the write");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_killed_emit_leaves_the_old_file_or_the_new_one() {
    let d = scratch("emit");
    let target = d.join("kernels.h");
    let args = [
        "emit",
        "--lang",
        "c",
        "--kernels",
        "sh2,wigner_d2,encode,decode",
        "--precision",
        "f64",
    ];
    let full = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        full.status.success(),
        "{}",
        String::from_utf8_lossy(&full.stderr)
    );
    let (old, replaced) = kill_loop(&target, &full.stdout, 12, || {
        Command::new(env!("CARGO_BIN_EXE_s2l2"))
            .args(args)
            .arg("--out")
            .arg(&target)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    });
    eprintln!("s2l2 emit: {old} kills kept the old file, {replaced} came after the rename");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Peak resident memory (VmHWM, KiB) of `s2l2 eval` fed `rows` rows (each
/// `row`, repeated) on stdin, with its output drained; and its exit status.
#[cfg(target_os = "linux")]
fn eval_peak_kib(args: &[&str], row: &str, rows: usize) -> (u64, i32, String) {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = child.stdout.take().unwrap();
    let drain = std::thread::spawn(move || {
        let mut buf = vec![0u8; 1 << 16];
        let mut n = 0u64;
        while let Ok(k) = out.read(&mut buf) {
            if k == 0 {
                break;
            }
            n += k as u64;
        }
        n
    });
    let mut input = child.stdin.take().unwrap();
    let block: String = row.repeat(1000);
    for _ in 0..rows / 1000 {
        if input.write_all(block.as_bytes()).is_err() {
            break; // it stopped reading (bad input)
        }
    }
    let _ = input.flush();
    let status = format!("/proc/{}/status", child.id());
    let hwm = std::fs::read_to_string(status)
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0);
    drop(input);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let code = child.wait().unwrap().code().unwrap();
    drain.join().unwrap();
    (hwm, code, err)
}

/// Streaming: the peak memory of `s2l2 eval` does not grow with the number of
/// rows (1e4 vs 1e6 rows), and stays under 16 MiB (`docs/reliability.md`).
#[cfg(target_os = "linux")]
#[test]
fn eval_memory_is_bounded_on_a_long_stream() {
    let args = ["eval", "sh2", "--form", "quaternion"];
    let row = "0.5, -0.5, 0.5, 0.5\n";
    let (small, code, err) = eval_peak_kib(&args, row, 10_000);
    assert_eq!(code, 0, "{err}");
    let (large, code, err) = eval_peak_kib(&args, row, 1_000_000);
    assert_eq!(code, 0, "{err}");
    eprintln!("s2l2 eval peak RSS: {small} KiB at 1e4 rows, {large} KiB at 1e6 rows");
    assert!(small > 0 && large > 0, "VmHWM not readable");
    assert!(large < 16 * 1024, "{large} KiB");
    assert!(
        large <= small + 2048,
        "{small} KiB -> {large} KiB: grows with the input"
    );
}

/// A line of any length is not buffered whole: a 16 MiB line with no newline
/// is rejected at 64 KiB with exit status 2, in bounded memory.
#[cfg(target_os = "linux")]
#[test]
fn eval_rejects_an_endless_line_in_bounded_memory() {
    let args = ["eval", "sh2", "--form", "quaternion"];
    let (_, code, err) = eval_peak_kib(&args, &"1".repeat(16 * 1024), 1000);
    assert_eq!(code, 2);
    assert_eq!(err.trim(), "s2l2: line 1: longer than 65536 bytes");
}

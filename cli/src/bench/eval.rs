//! `s2l2 bench --eval`: rows per second of `s2l2 eval` (parsing, the kernel, shortest
//! round-trip printing; one thread) on rows generated in memory, written to a sink.

use std::io;
use std::time::Instant;

use crate::eval::{self, Options};
use crate::kernel::Kernel;
use crate::precision::Precision;
use crate::rng::SplitMix64;
use crate::stats::median;

/// One measured kernel, form and precision.
#[derive(Clone, Debug)]
pub struct Line {
    /// Kernel, as on the command line.
    pub kernel: &'static str,
    /// Form, as on the command line.
    pub form: &'static str,
    /// `f64` or `f32`.
    pub precision: &'static str,
    /// Rows per sample.
    pub rows: usize,
    /// Timed samples (the figure is their median).
    pub samples: usize,
    /// Median rows per second.
    pub rows_per_second: f64,
    /// Bytes of input.
    pub bytes_in: usize,
    /// Bytes of output of one sample.
    pub bytes_out: usize,
}

/// The cases: the issue's `encode --form quaternion` in both precisions, the widest output
/// (`wigner_d2`, 50 numbers) and the widest input (`decode --form matrix`, 21 numbers).
const CASES: [(&str, &str, Precision); 4] = [
    ("encode", "quaternion", Precision::F64),
    ("encode", "quaternion", Precision::F32),
    ("wigner_d2", "quaternion", Precision::F64),
    ("decode", "matrix", Precision::F64),
];

/// A unit quaternion, uniform (rejection from the 4-cube).
fn quaternion(rng: &mut SplitMix64) -> [f64; 4] {
    loop {
        let q = [(); 4].map(|()| 2.0 * rng.unit_interval() - 1.0);
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 0.1 && n <= 1.0 {
            return q.map(|c| c / n);
        }
    }
}

/// `rows` input rows of `kernel --form form`: a random rotation (as the form's columns),
/// then random Stokes or S2L2 numbers, each in shortest round-trip form, comma-separated.
pub(super) fn input(form: &str, extra: usize, rows: usize, seed: u64) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut rng = SplitMix64::new(seed);
    let mut text = String::with_capacity(rows * 24 * (4 + extra));
    for _ in 0..rows {
        let [w, x, y, z] = quaternion(&mut rng);
        let frame: Vec<f64> = if form == "matrix" {
            // R(q) row by row.
            vec![
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ]
        } else {
            vec![w, x, y, z]
        };
        let rest = (0..extra).map(|_| 2.0 * rng.unit_interval() - 1.0);
        for (i, v) in frame.into_iter().chain(rest).enumerate() {
            let sep = if i == 0 { "" } else { "," };
            let _ = write!(text, "{sep}{v:?}");
        }
        text.push('\n');
    }
    text.into_bytes()
}

/// Counts the bytes written.
struct Count(usize);

impl io::Write for Count {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len();
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// `s2l2 eval encode --form quaternion` (f64) on `text`, the output counted and dropped.
pub(super) fn encode_rows(text: &[u8]) -> Result<(), String> {
    let kernel = Kernel::new("encode", Some("quaternion"))?;
    let options = Options {
        kernel,
        precision: Precision::F64,
    };
    eval::run(options, text, &mut Count(0)).map_err(|e| e.to_string())
}

/// Times every case at each of `sizes` rows.
pub fn run(sizes: &[usize], quick: bool) -> Result<Vec<Line>, String> {
    let samples = if quick { 1 } else { 5 };
    let mut out = Vec::new();
    for (name, form, precision) in CASES {
        let kernel = Kernel::new(name, Some(form))?;
        let Kernel::Table(entry) = kernel else {
            return Err(format!("{name} --form {form} is not a kernel of the table"));
        };
        let extra = entry.second_len();
        let options = Options { kernel, precision };
        for &rows in sizes {
            let text = input(form, extra, rows, 0xE7A1 ^ rows as u64);
            let mut bytes_out = 0;
            let mut once = || -> Result<f64, String> {
                let mut sink = Count(0);
                let t = Instant::now();
                eval::run(options, &text[..], &mut sink).map_err(|e| e.to_string())?;
                let dt = t.elapsed().as_secs_f64();
                bytes_out = sink.0;
                Ok(rows as f64 / dt)
            };
            let mut rates = (0..samples)
                .map(|_| once())
                .collect::<Result<Vec<_>, _>>()?;
            out.push(Line {
                kernel: name,
                form,
                precision: match precision {
                    Precision::F64 => "f64",
                    Precision::F32 => "f32",
                },
                rows,
                samples,
                rows_per_second: median(&mut rates),
                bytes_in: text.len(),
                bytes_out,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every generated row is accepted, and each gives one output row.
    #[test]
    fn a_small_run_of_every_case() {
        let lines = run(&[200], true).unwrap();
        assert_eq!(lines.len(), CASES.len());
        for l in &lines {
            assert!(l.rows_per_second > 0.0 && l.rows == 200, "{l:?}");
            assert!(l.bytes_in > 200 * 8 && l.bytes_out > 200 * 8, "{l:?}");
        }
        // The JSON holds one object per line and nothing after its closing brace; the
        // table one line per case.
        let report = super::super::Report {
            cpu: String::new(),
            threads: 1,
            results: Vec::new(),
            scaling: Vec::new(),
            eval: lines,
            peaks: Vec::new(),
        };
        let json = super::super::json(&report);
        assert!(json.ends_with("\n]}\n"), "{json}");
        assert_eq!(json.matches("\"rows_per_second\": ").count(), CASES.len());
        let table = super::super::table(&report);
        assert_eq!(table.matches(" M rows/s\n").count(), CASES.len(), "{table}");
        let text = input("matrix", 12, 3, 1);
        let mut out = Vec::new();
        let kernel = Kernel::new("decode", Some("matrix")).unwrap();
        let options = Options {
            kernel,
            precision: Precision::F64,
        };
        eval::run(options, &text[..], &mut out).unwrap();
        assert_eq!(out.iter().filter(|&&b| b == b'\n').count(), 3);
    }
}

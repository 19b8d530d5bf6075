//! Shared helpers of the integration tests: the oracle vectors of `tests/data/`
//! (written by `tests/reference/oracle.py`), flat evaluation of the raw kernels, the
//! error metric, 3-vector products and the deterministic random generator of every suite.
#![allow(dead_code)]

use s2l2::raw;
use std::path::PathBuf;

/// One oracle row.
pub struct Row {
    /// Case class (`random`, `pole`, …).
    pub class: String,
    /// Inputs, as f64 (exactly the values the oracle evaluated).
    pub input: Vec<f64>,
    /// 50-digit oracle outputs rounded to f64.
    pub output: Vec<f64>,
}

/// Loads `tests/data/{name}.csv` with the generator's reader
/// (`s2l2_codegen::accuracy::load`, the one that `docs/kernels` and `s2l2 bench` use).
pub fn load(name: &str) -> Vec<Row> {
    load_rows(name, n_inputs(name))
}

/// Rows of `tests/data/NAME.csv` with `n` inputs; panics, naming the file, when it is
/// missing or malformed.
fn load_rows(name: &str, n: usize) -> Vec<Row> {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    s2l2_codegen::accuracy::load(&data, name, n)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .into_iter()
        .map(|(class, input, output)| Row {
            class,
            input,
            output,
        })
        .collect()
}

/// Rows of `tests/data/ENTRY.csv`, the oracle file of a kernel-table entry (named by
/// [`s2l2::table::Entry::name`]; inputs: the frame, matrices row by row, then the
/// second input). Panics when the file is missing or malformed.
pub fn load_entry(e: s2l2::table::Entry) -> Vec<Row> {
    load_rows(e.name(), e.frame_len() + e.second_len())
}

/// Rows of a peer file `tests/data/NAME` (`kind,numbers…` after one `#` header
/// line), as `(kind, numbers)`.
pub fn peer_rows(name: &str) -> Vec<(String, Vec<f64>)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut f = l.split(',');
            let kind = f.next().unwrap().to_string();
            let nums = f.map(|x| {
                x.trim()
                    .parse()
                    .unwrap_or_else(|_| panic!("{name}: bad number {x}"))
            });
            (kind, nums.collect())
        })
        .collect()
}

/// Number of input columns of a data file.
pub fn n_inputs(name: &str) -> usize {
    match name.rsplit('_').next().unwrap() {
        "phi" => 2,
        "euler" => 3,
        "quaternion" => 4,
        "matrix" => 9,
        other => panic!("unknown form {other}"),
    }
}

/// The data files: (name, kernel, form).
pub const FILES: [(&str, &str, &str); 7] = [
    ("sh2_theta_phi", "sh2", "theta_phi"),
    ("sh2_euler", "sh2", "euler"),
    ("sh2_quaternion", "sh2", "quaternion"),
    ("sh2_matrix", "sh2", "matrix"),
    ("wigner_d2_euler", "wigner_d2", "euler"),
    ("wigner_d2_quaternion", "wigner_d2", "quaternion"),
    ("wigner_d2_matrix", "wigner_d2", "matrix"),
];

/// Columns of a row-major 3×3 matrix.
pub fn cols<T: Copy>(m: &[T]) -> [[T; 3]; 3] {
    std::array::from_fn(|c| std::array::from_fn(|r| m[3 * r + c]))
}

macro_rules! flat_eval {
    ($name:ident, $t:ident) => {
        /// Evaluates a raw kernel on flat inputs, returning the flat `[re, im, …]` outputs.
        pub fn $name(kernel: &str, form: &str, x: &[$t]) -> Vec<$t> {
            match (kernel, form) {
                ("sh2", "theta_phi") => raw::$t::sh2_theta_phi(x[0], x[1]).as_flattened().to_vec(),
                ("sh2", "euler") => raw::$t::sh2_euler(x[0], x[1], x[2]).as_flattened().to_vec(),
                ("sh2", "quaternion") => raw::$t::sh2_quaternion([x[0], x[1], x[2], x[3]])
                    .as_flattened()
                    .to_vec(),
                ("sh2", "matrix") => raw::$t::sh2_matrix(cols(x)).as_flattened().to_vec(),
                ("wigner_d2", "euler") => raw::$t::wigner_d2_euler(x[0], x[1], x[2])
                    .as_flattened()
                    .as_flattened()
                    .to_vec(),
                ("wigner_d2", "quaternion") => {
                    raw::$t::wigner_d2_quaternion([x[0], x[1], x[2], x[3]])
                        .as_flattened()
                        .as_flattened()
                        .to_vec()
                }
                ("wigner_d2", "matrix") => raw::$t::wigner_d2_matrix(cols(x))
                    .as_flattened()
                    .as_flattened()
                    .to_vec(),
                ("encode", "theta_phi") => {
                    raw::$t::encode_theta_phi(x[0], x[1], arr(&x[2..])).to_vec()
                }
                ("encode", "euler") => {
                    raw::$t::encode_euler(x[0], x[1], x[2], arr(&x[3..])).to_vec()
                }
                ("encode", "quaternion") => {
                    raw::$t::encode_quaternion(arr(&x[..4]), arr(&x[4..])).to_vec()
                }
                ("encode", "matrix") => raw::$t::encode_matrix(cols(x), arr(&x[9..])).to_vec(),
                ("decode", "theta_phi") => {
                    raw::$t::decode_theta_phi(x[0], x[1], arr(&x[2..])).to_vec()
                }
                ("decode", "euler") => {
                    raw::$t::decode_euler(x[0], x[1], x[2], arr(&x[3..])).to_vec()
                }
                ("decode", "quaternion") => {
                    raw::$t::decode_quaternion(arr(&x[..4]), arr(&x[4..])).to_vec()
                }
                ("decode", "matrix") => raw::$t::decode_matrix(cols(x), arr(&x[9..])).to_vec(),
                _ => panic!("unknown kernel/form {kernel}/{form}"),
            }
        }
    };
}
flat_eval!(eval_f64, f64);
flat_eval!(eval_f32, f32);

/// A fixed-size array from a slice of exactly that length.
pub fn arr<T: Copy + Default, const N: usize>(x: &[T]) -> [T; N] {
    let mut a = [T::default(); N];
    a.copy_from_slice(x);
    a
}

/// Output scale of a kernel: max |₂Y₂ₘ| = √(5/(4π)); max |D_{m′m}| = 1.
pub fn scale(kernel: &str) -> f64 {
    if kernel == "sh2" || kernel == "sh2_oracle" {
        (5.0 / (4.0 * std::f64::consts::PI)).sqrt()
    } else {
        1.0
    }
}

// The NaN-proof error metric (a NaN or ±∞ against a finite reference, or a finite
// number against a non-finite one, is an infinite error), shared with the generator
// and `s2l2 bench`.
#[allow(unused_imports)] // each suite uses some of them
pub use s2l2_codegen::accuracy::{err, max_err, worst};

/// Cross product of 3-vectors.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Dot product of 3-vectors.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Deterministic pseudo-random numbers in [−1, 1) (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    /// The next number, `k / 2⁵² − 1` for a 53-bit `k`.
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// A unit quaternion from four numbers, rejecting those of length² ≤ 0.01.
    pub fn quat(&mut self) -> glam::DQuat {
        loop {
            let q = glam::DQuat::from_xyzw(self.next(), self.next(), self.next(), self.next());
            if q.length_squared() > 0.01 {
                return q.normalize();
            }
        }
    }
}

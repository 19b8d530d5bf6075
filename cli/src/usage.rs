//! The help texts.

/// `s2l2 --help`.
pub const MAIN: &str = "\
s2l2: reference oracle for the spin-2 harmonics 2Y2m and the Wigner matrix D2

Usage: s2l2 COMMAND [ARGS]

Commands:
  eval    evaluate a kernel on rows of numbers read from stdin

Run 's2l2 COMMAND --help' for the options of a command.
";

/// The one-line synopsis of `s2l2`, shown with a usage error.
pub const MAIN_SYNOPSIS: &str = "Usage: s2l2 COMMAND [ARGS] (commands: eval)";

/// `s2l2 eval --help`.
pub const EVAL: &str = "\
Usage: s2l2 eval KERNEL --form FORM [--precision f64|f32]

Reads rows of numbers from stdin and writes one comma-separated row of
results per input row to stdout.

Kernels (output columns):
  sh2         10 numbers: Re, Im of 2Y2m(F) for m = -2..2
  wigner-d2   50 numbers: D2_{m'm}(F) row by row (m' = -2..2), each row
              m = -2..2, each entry Re, Im

Forms (input columns):
  theta-phi   theta, phi: 2Y2m(theta, phi) (sh2 only)
  euler       phi, theta, psi: F = Rz(phi) Ry(theta) Rz(psi)
  quaternion  q0, q1, q2, q3: F = R(q), scalar first
  matrix      the 9 entries of F row by row, F11 F12 F13 F21 .. F33
              (the columns of F are x, y and the direction omega)

Options:
  --form FORM        input columns (required)
  --precision P      f64 (default) or f32: parse the inputs as P and use
                     the P kernels
  -h, --help         print this help

Input: numbers separated by commas and/or white space, in any syntax that
Rust's str::parse accepts (0.5, -0, 1e-300, inf, NaN, ...). Blank lines and
lines whose first non-blank character is '#' are ignored. A leading,
trailing or doubled comma makes an empty field, which is an error.

Output: each number in shortest round-trip form (0.5, 1e-300, -0.0, NaN,
inf, -inf); output is flushed whenever the input has no more rows ready.

Exit status: 0 on success; 2 on a usage error or a bad input row, reported
on stderr with its line and character column (1-based) after all earlier
rows have been written; 1 on an I/O error (quietly on a broken pipe).
";

/// The one-line synopsis of `s2l2 eval`, shown with a usage error.
pub const EVAL_SYNOPSIS: &str = "Usage: s2l2 eval KERNEL --form FORM [--precision f64|f32]";

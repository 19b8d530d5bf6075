//! The help texts.

/// `s2l2 --help`.
pub const MAIN: &str = "\
s2l2: reference oracle for the spin-2 harmonics 2Y2m and the Wigner matrix D2

Usage: s2l2 COMMAND [ARGS]

Commands:
  eval        evaluate a kernel on rows of numbers read from stdin
  validate    reproduce the paper's numerical validation (supplement,
              Appendix D): continuity and rotation invariance of the S2L2
              distance against two frame fields
  emit        write the proved kernels as C, CUDA, GLSL, WGSL, NumPy or
              Rust source
  bench       time the batch kernels against the memory floor, with their
              errors against the oracle
  envmap      polarized environment maps: synth, convert (frame-free S2L2
              resampling between mappings), show (PNG panels), report

Run 's2l2 COMMAND --help' for the options of a command.
";

/// The one-line synopsis of `s2l2`, shown with a usage error.
pub const MAIN_SYNOPSIS: &str = "Usage: s2l2 COMMAND [ARGS] (commands: eval, validate, emit)";

/// `s2l2 emit --help`.
pub const EMIT: &str = "\
Usage: s2l2 emit --lang LANG --kernels K1,K2,... [--precision f32|f64] [--out FILE]

Writes the kernels, emitted from the same proved expression trees as the Rust
kernels, as one source file (stdout, or FILE written atomically).

  --lang LANG        rust, c (C99 header, static inline), cuda (__host__
                     __device__), glsl (450, f32 only), wgsl (f32 only),
                     numpy (vectorized functions on arrays)
  --kernels LIST     comma-separated items KERNEL or KERNEL:FORM[+FORM...]:
                     sh2 (theta-phi, euler, quaternion, matrix), wigner-d2
                     (euler, quaternion, matrix), encode and decode (those
                     four and upper, geodesic-lower, duff-lower: a unit
                     direction with the geodesic/Duff frame field), frame
                     (upper, geodesic-lower, duff-lower: that field's frame
                     itself; theta-phi-field, phi-theta-field, perspective:
                     through one square root; perspective takes an up
                     vector); a bare KERNEL means all its forms
  --precision P      f32 or f64 (default: f32 for glsl and wgsl, else f64)
  --out FILE         write FILE instead of stdout
  -h, --help         print this help

The file's header states the generator version, the conventions and the
identities proved; see docs/kernels/README.md and docs/derivations.md.
Exit status: 0 on success, 2 on a usage error, 1 on an I/O error.
";

/// The one-line synopsis of `s2l2 emit`.
pub const EMIT_SYNOPSIS: &str =
    "Usage: s2l2 emit --lang LANG --kernels K1,K2,... [--precision f32|f64] [--out FILE]";

/// `s2l2 eval --help`.
pub const EVAL: &str = "\
Usage: s2l2 eval KERNEL --form FORM [--precision f64|f32]
       s2l2 eval encode|decode --form direction --field FIELD [--up X,Y,Z] [...]
       s2l2 eval frame --field FIELD [--up X,Y,Z] [--precision f64|f32]

Reads rows of numbers from stdin and writes one comma-separated row of
results per input row to stdout.

Kernels (input columns; output columns):
  sh2         the frame columns of FORM; 10 numbers: Re, Im of 2Y2m(F) for
              m = -2..2
  wigner-d2   the frame columns of FORM (a rotation); 50 numbers:
              D2_{m'm}(F) row by row (m' = -2..2), each row m = -2..2, each
              entry Re, Im
  frame       x, y, z, a unit direction omega; 9 numbers: the frame F of
              --field at omega row by row, F11 F12 F13 F21 .. F33 (the
              columns of F are x, y and omega)
  encode      the frame columns of FORM, then the Stokes vector s0, s1, s2,
              s3 in that frame; 12 numbers: its S2L2 vector r0 .. r11,
              r0 = s0, r(2m+5) + i r(2m+6) = sqrt(4 pi/5) conj(2Y2m(F))
              (s1 + i s2) for m = -2..2, r11 = s3
  decode      the frame columns of FORM, then r0 .. r11; 4 numbers: the
              Stokes vector s0 .. s3 in that frame

Forms (frame columns):
  theta-phi   theta, phi: the theta-phi frame, F = Rz(phi) Ry(theta) (sh2,
              encode, decode)
  euler       phi, theta, psi: F = Rz(phi) Ry(theta) Rz(psi)
  quaternion  q0, q1, q2, q3: F = R(q), scalar first
  matrix      the 9 entries of F row by row, F11 F12 F13 F21 .. F33
              (the columns of F are x, y and the direction omega)
  direction   x, y, z: a unit direction omega, F the frame of --field at
              omega (encode, decode; needs --field)

Frame fields (--field, for frame and --form direction):
  theta-phi   F = Rz(phi) Ry(theta) (Eq. 1a; at the poles phi = 0)
  phi-theta   F = Rz(phi) Ry(theta) Rz(pi/2) (Eq. 1b; at the poles phi = 0)
  geodesic    F = Rz(phi) Ry(theta) Rz(-phi), parallel transport from +z
              (Eq. 1c; at the south pole Ry(pi))
  duff        Duff et al. 2017, bit for bit Mitsuba 3's coordinate_system
              (Eq. 1d): the sign of z picks the hemisphere, so z = -0 and
              z = +0 give different frames
  perspective x = normalize(up x omega), y = omega x x (Eq. 33), with --up
              (default 0,0,1); at omega parallel to up, the duff frame
  cubemap     Eq. 34: perspective with up -y on the top (+z) face, +y on
              the bottom (-z) face and +z on the side faces (edges and
              corners belong to the top and bottom faces)

Options:
  --form FORM        frame columns (required, except for frame)
  --field FIELD      the frame field (frame and --form direction only)
  --up X,Y,Z         the up vector of --field perspective: three numbers
                     separated by commas, finite and not all zero; it need
                     not be unit length (perspective only)
  --precision P      f64 (default) or f32: parse the inputs as P and use
                     the P kernels
  -h, --help         print this help

Input: numbers separated by commas and/or white space, in any syntax that
Rust's str::parse accepts (0.5, -0, 1e-300, inf, NaN, ...). Blank lines and
lines whose first non-blank character is '#' are ignored. A leading,
trailing or doubled comma makes an empty field, which is an error.
Directions (x, y, z of frame and --form direction) must be finite and of
length 1 within 1e-6 (1e-5 with --precision f32); they are not normalized,
and any other direction is a bad input row. The sign of a zero is kept
(-0 selects the lower hemisphere of duff).

Output: each number in shortest round-trip form (0.5, 1e-300, -0.0, NaN,
inf, -inf); output is flushed whenever the input has no more rows ready.

Exit status: 0 on success; 2 on a usage error or a bad input row, reported
on stderr with its line and character column (1-based) after all earlier
rows have been written; 1 on an I/O error (quietly on a broken pipe).
";

/// The synopsis of `s2l2 eval`, shown with a usage error.
pub const EVAL_SYNOPSIS: &str = "\
Usage: s2l2 eval KERNEL --form FORM [--field FIELD [--up X,Y,Z]] [--precision f64|f32]
       s2l2 eval frame --field FIELD [--up X,Y,Z] [--precision f64|f32]";

/// `s2l2 validate --help`.
pub const VALIDATE: &str = "\
Usage: s2l2 validate [OPTIONS]

Reproduces Appendix D of the paper's supplement (see docs/validation.md).
Data set: N spherical Fibonacci directions w_i (z_i = 1 - (2i+1)/N,
phi_i = i * golden angle) and at each the four unit spin-2 Stokes vectors
(0, c, d, 0), (c, d) = (1,0), (0,1), (-1,0), (0,-1), in the theta-phi frame:
4N vectors. Three distances: |[s]_F - [t]_F| (4 Stokes numbers) in the
theta-phi and in Duff et al.'s frame field, and |S2L2(s) - S2L2(t)|.

D.1 continuity: for each vector s, max over the N rotations by 0.1 rad about
    w_1..w_N of d(s, R s); min, median, max and count >= 1.9 over the 4N.
D.2 rotation invariance: for each of P pairs (s, t), max over the N (K-1)
    rotations by 2 pi k/K (k = 1..K-1) about w_1..w_N of
    |d(R s, R t) - d(s, t)|; max and median over the pairs.

Options:
  --directions N      directions (default 1000)
  --pairs P           pairs of D.2 (default 50000), sampled without
                      replacement from all 4N(4N-1)/2; all of them when P
                      is at least that
  --angles K          angles 2 pi k/K of D.2, k = 1..K-1 (default 8, at
                      least 2; k = 0 is the identity and is skipped)
  --seed S            seed of the pair sample (default 1)
  --experiments LIST  comma-separated: continuity, invariance, all
                      (default all)
  --precision P       f64 (default) or f32: kernels, frames and rotations
                      in P (distances are accumulated in f64)
  --method M          how the S2L2 vector of a rotated vector [s]_{R F} is
                      computed: quaternion (default: encode the composed
                      quaternion q_R q_F), matrix (encode the product matrix
                      R F) or wigner (R_S2L2(R) applied to S2L2(s), Eq. 28)
  --threads T         worker threads (default: all cores)
  --json              print one JSON object instead of the table
  --out DIR           folder of the histograms continuity.png and
                      invariance.png (default validation)
  --no-plots          do not draw the histograms
  -q, --quiet         no progress bar (it is shown only when stderr is a
                      terminal)
  -h, --help          print this help

Output: a table of our figures beside the paper's on stdout, or with --json
one object: directions, vectors, perturbation_angle, continuity (per
distance theta_phi, duff, s2l2: min, median, max, count_ge_1_9),
rotation_invariance (pairs, rotations, and per distance max, median),
precision, seconds. An experiment not run is null.

Exit status: 0 on success; 2 on a usage error; 1 on an I/O error.
";

/// The one-line synopsis of `s2l2 validate`, shown with a usage error.
pub const VALIDATE_SYNOPSIS: &str = "Usage: s2l2 validate [--directions N] [--pairs P] [--angles K] [--seed S] \
[--experiments LIST] [--precision f64|f32] [--method M] [--threads T] [--json] [--out DIR] [--no-plots] [--quiet]";

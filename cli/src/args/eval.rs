//! The arguments of `s2l2 eval`.

use clap::Args;

use crate::eval::Options;
use crate::kernel::{kernel_names, list, Kernel};
use crate::precision::Precision;

/// Evaluate a kernel on rows of numbers read from stdin
///
/// Reads rows of numbers from stdin and writes one comma-separated row of
/// results per input row to stdout.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
#[command(after_long_help = AFTER)]
pub struct EvalArgs {
    /// The kernel: sh2, wigner_d2, encode, decode or frame
    ///
    /// Kernels (input columns; output columns), as the functions of s2l2::raw
    /// (KERNEL --form FORM is KERNEL_FORM; wigner-d2 and theta-phi are aliases):
    ///   sh2         the frame columns of FORM; 10 numbers: Re, Im of 2Y2m(F) for
    ///               m = -2..2
    ///   wigner_d2   the frame columns of FORM (a rotation); 50 numbers:
    ///               D2_{m'm}(F) row by row (m' = -2..2), each row m = -2..2, each
    ///               entry Re, Im
    ///   encode      the frame columns of FORM, then the Stokes vector s0, s1, s2,
    ///               s3 in that frame; 12 numbers: its S2L2 vector r0 .. r11,
    ///               r0 = s0, r(2m+5) + i r(2m+6) = sqrt(4 pi/5) conj(2Y2m(F))
    ///               (s1 + i s2) for m = -2..2, r11 = s3
    ///   decode      the frame columns of FORM, then r0 .. r11; 4 numbers: the
    ///               Stokes vector s0 .. s3 in that frame
    ///   frame       x, y, z, a unit direction omega; 9 numbers: the frame F of
    ///               --field (or of the raw kernel --form) at omega row by row,
    ///               F11 F12 F13 F21 .. F33 (the columns of F are x, y and omega)
    #[arg(value_name = "KERNEL", verbatim_doc_comment)]
    pub kernel: Option<String>,

    /// Frame columns (required, except for frame --field)
    ///
    /// Forms (frame columns):
    ///   theta_phi   theta, phi: the theta-phi frame, F = Rz(phi) Ry(theta) (sh2,
    ///               encode, decode)
    ///   euler       phi, theta, psi: F = Rz(phi) Ry(theta) Rz(psi)
    ///   quaternion  q0, q1, q2, q3: F = R(q), scalar first
    ///   matrix      the 9 entries of F row by row, F11 F12 F13 F21 .. F33
    ///               (the columns of F are x, y and the direction omega)
    ///   direction   x, y, z: a unit direction omega, F the frame of --field at
    ///               omega (encode, decode; needs --field)
    ///   upper, geodesic_lower, duff_lower (encode, decode, frame) and
    ///   theta_phi_field, phi_theta_field, perspective (frame)
    ///               x, y, z: a unit direction omega, the raw kernels of one
    ///               hemisphere or field (s2l2::raw); frame --form perspective
    ///               takes up_x, up_y, up_z after x, y, z
    #[arg(long, value_name = "FORM", verbatim_doc_comment)]
    pub form: Option<String>,

    /// The frame field (frame and --form direction only)
    ///
    /// Frame fields (for frame and --form direction; theta-phi and phi-theta
    /// are aliases):
    ///   theta_phi   F = Rz(phi) Ry(theta) (Eq. 1a; at the poles phi = 0)
    ///   phi_theta   F = Rz(phi) Ry(theta) Rz(pi/2) (Eq. 1b; at the poles phi = 0)
    ///   geodesic    F = Rz(phi) Ry(theta) Rz(-phi), parallel transport from +z
    ///               (Eq. 1c; at the south pole Ry(pi))
    ///   duff        Duff et al. 2017, bit for bit Mitsuba 3's coordinate_system
    ///               (Eq. 1d): the sign of z picks the hemisphere, so z = -0 and
    ///               z = +0 give different frames
    ///   perspective x = normalize(up x omega), y = omega x x (Eq. 33), with the up
    ///               vector of --up or of perspective=X,Y,Z (default 0,0,1); at
    ///               omega parallel to up, the duff frame
    ///   cubemap     Eq. 34: perspective with up -y on the top (+z) face, +y on
    ///               the bottom (-z) face and +z on the side faces (edges and
    ///               corners belong to the top and bottom faces)
    #[arg(long, value_name = "FIELD", verbatim_doc_comment)]
    pub field: Option<String>,

    /// The up vector of --field perspective (default 0,0,1)
    ///
    /// The up vector of --field perspective: three numbers separated by
    /// commas, finite and not all zero; it need not be unit length
    /// (perspective only; the same as --field perspective=X,Y,Z).
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        verbatim_doc_comment
    )]
    pub up: Option<String>,

    /// f64 (default) or f32: parse the inputs as P and use the P kernels
    #[arg(long, value_name = "P")]
    pub precision: Option<String>,
}

const AFTER: &str = "\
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
rows have been written; 1 on an I/O error (quietly on a broken pipe).";

impl EvalArgs {
    /// The kernel, form and precision these arguments name.
    pub fn options(&self) -> Result<Options, String> {
        let kernel = self
            .kernel
            .as_deref()
            .ok_or_else(|| format!("missing KERNEL ({})", list(&kernel_names())))?;
        let kernel = Kernel::parse(
            kernel,
            self.form.as_deref(),
            self.field.as_deref(),
            self.up.as_deref(),
        )?;
        let precision = self
            .precision
            .as_deref()
            .map_or(Ok(Precision::F64), Precision::parse)?;
        Ok(Options { kernel, precision })
    }
}

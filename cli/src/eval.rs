//! `s2l2 eval`: one output row per input row, streamed.

use std::fmt;
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};

use crate::kernel::{DirectionError, Kernel};
use crate::precision::{Number, Precision};
use crate::rows::{self, RowError};
use crate::shortest::Shortest;

/// The options of `s2l2 eval`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The kernel and its input form.
    pub kernel: Kernel,
    /// The precision of the inputs, kernels and outputs.
    pub precision: Precision,
}

/// Why `s2l2 eval` stopped.
#[derive(Debug)]
pub enum Error {
    /// A bad input line (every earlier row has been written and flushed).
    Input {
        /// Its 1-based number.
        line: usize,
        /// What is wrong with it.
        error: LineError,
    },
    /// Reading the input failed.
    Read(io::Error),
    /// Writing the output failed.
    Write(io::Error),
}

/// What is wrong with an input line.
#[derive(Debug, PartialEq)]
pub enum LineError {
    /// Not a row of the form.
    Row(RowError),
    /// A row whose direction is not a finite unit vector.
    Direction {
        /// The 1-based character column of the field it points at.
        column: usize,
        /// What is wrong.
        error: DirectionError,
    },
    /// Not UTF-8 from this 1-based character column on.
    Utf8 {
        /// The column.
        column: usize,
    },
    /// Longer than [`MAX_LINE`] bytes (no row of any form comes near it): the
    /// line is not buffered whole, so memory stays bounded on any input.
    TooLong,
}

/// The longest input line accepted, in bytes (with its newline): 64 KiB.
pub const MAX_LINE: usize = 1 << 16;

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input {
                line,
                error: LineError::Row(e),
            } => match e.column() {
                Some(column) => write!(f, "line {line}, column {column}: {e}"),
                None => write!(f, "line {line}: {e}"),
            },
            Self::Input {
                line,
                error: LineError::Direction { column, error },
            } => write!(f, "line {line}, column {column}: {error}"),
            Self::Input {
                line,
                error: LineError::Utf8 { column },
            } => write!(f, "line {line}, column {column}: not valid UTF-8"),
            Self::Input {
                line,
                error: LineError::TooLong,
            } => write!(f, "line {line}: longer than {MAX_LINE} bytes"),
            Self::Read(e) => write!(f, "error reading the input: {e}"),
            Self::Write(e) => write!(f, "error writing the output: {e}"),
        }
    }
}

/// Evaluates `options.kernel` on each row of `input` and writes the results to
/// `output`, flushing whenever no more input is buffered.
pub fn run<R: Read, W: Write>(options: Options, input: R, output: W) -> Result<(), Error> {
    let input = BufReader::with_capacity(1 << 16, input);
    let output = BufWriter::with_capacity(1 << 16, output);
    match options.precision {
        Precision::F64 => stream::<f64, _, _>(options.kernel, input, output),
        Precision::F32 => stream::<f32, _, _>(options.kernel, input, output),
    }
}

fn stream<T: Number + Shortest, R: Read, W: Write>(
    kernel: Kernel,
    mut input: BufReader<R>,
    mut output: BufWriter<W>,
) -> Result<(), Error> {
    let names = kernel.columns();
    let label = kernel.label();
    let mut line = Vec::new();
    let mut row = Vec::new();
    let mut x = vec![T::default(); names.len()];
    let mut out = vec![T::default(); kernel.output_len()];
    for number in 1.. {
        if input.buffer().is_empty() {
            output.flush().map_err(Error::Write)?;
        }
        line.clear();
        let limit = (MAX_LINE + 1) as u64;
        let n = (&mut input)
            .take(limit)
            .read_until(b'\n', &mut line)
            .map_err(Error::Read)?;
        if n == 0 {
            break;
        }
        // `take` stops one byte past the limit: memory per line is bounded.
        let too_long = line.len() > MAX_LINE;
        let parsed = match std::str::from_utf8(&line) {
            _ if too_long => Err(LineError::TooLong),
            Ok(text) if rows::is_ignored(text) => continue,
            Ok(text) => rows::parse_row(text, &label, &names, &mut x)
                .map_err(LineError::Row)
                .and_then(|()| {
                    kernel.check(&x).map_err(|error| LineError::Direction {
                        column: rows::column_of(text, error.field() + 1).unwrap_or(1),
                        error,
                    })
                }),
            Err(e) => Err(LineError::Utf8 {
                column: String::from_utf8_lossy(&line[..e.valid_up_to()])
                    .chars()
                    .count()
                    + 1,
            }),
        };
        if let Err(error) = parsed {
            output.flush().map_err(Error::Write)?;
            return Err(Error::Input {
                line: number,
                error,
            });
        }
        kernel.evaluate(&x, &mut out);
        write_row(&mut output, &mut row, &out).map_err(Error::Write)?;
    }
    output.flush().map_err(Error::Write)
}

/// Writes the numbers of `out` comma-separated, in shortest round-trip form (as `{:?}`,
/// see [`Shortest`]), through the reused buffer `line`.
fn write_row<T: Number + Shortest, W: Write>(
    w: &mut W,
    line: &mut Vec<u8>,
    out: &[T],
) -> io::Result<()> {
    line.clear();
    for (i, x) in out.iter().enumerate() {
        if i > 0 {
            line.push(b',');
        }
        x.write_shortest(line);
    }
    line.push(b'\n');
    w.write_all(line)
}

#[cfg(test)]
mod tests {
    use super::*;
    use s2l2::table::Entry;

    const SH2_Q: Options = Options {
        kernel: Kernel::Table(Entry::Sh2Quaternion),
        precision: Precision::F64,
    };

    fn eval(options: Options, input: &str) -> (String, Result<(), Error>) {
        let mut out = Vec::new();
        let r = run(options, input.as_bytes(), &mut out);
        (String::from_utf8(out).unwrap(), r)
    }

    #[test]
    fn identity_row() {
        let (out, r) = eval(SH2_Q, "# q0 q1 q2 q3\n\n1,0,0,0\n");
        r.unwrap();
        let y: Vec<f64> = out
            .strip_suffix('\n')
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(y.len(), 10);
        assert!((y[0] - (5.0 / (4.0 * std::f64::consts::PI)).sqrt()).abs() < 1e-15);
        assert!(y[1..].iter().all(|&x| x == 0.0));
    }

    #[test]
    fn no_newline_at_end_and_crlf() {
        let (out, r) = eval(SH2_Q, "1 0 0 0\r\n1 0 0 0");
        r.unwrap();
        assert_eq!(out.lines().count(), 2);
    }

    #[test]
    fn bad_row_stops_after_the_rows_before() {
        let (out, r) = eval(SH2_Q, "1,0,0,0\n# c\n1,0,zero,0\n1,0,0,0\n");
        assert_eq!(out.lines().count(), 1);
        let e = r.unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 3, column 5: \"zero\" is not a number (field 3 of 4, q2)"
        );
        let (_, r) = eval(SH2_Q, "1,0,0\n");
        assert_eq!(
            r.unwrap_err().to_string(),
            "line 1: expected 4 numbers for quaternion input, found 3"
        );
    }

    #[test]
    fn invalid_utf8() {
        let mut out = Vec::new();
        let e = run(SH2_Q, &b"1,0,0,0\n1,\xce\xb8,\xff\n"[..], &mut out).unwrap_err();
        assert_eq!(e.to_string(), "line 2, column 5: not valid UTF-8");
        assert_eq!(out.iter().filter(|&&b| b == b'\n').count(), 1);
    }

    #[test]
    fn bad_direction_names_line_and_column() {
        let frame = Options {
            kernel: Kernel::Frame(s2l2::FrameField::Geodesic),
            precision: Precision::F64,
        };
        let (out, r) = eval(frame, "0 0 1\n# x y z\n 1, 0, 0.5\n0 0 1\n");
        assert_eq!(out.lines().count(), 1);
        assert!(r.unwrap_err().to_string().starts_with(
            "line 3, column 2: the direction (x, y, z) = (1.0, 0.0, 0.5) is not a unit vector"
        ));
        let (out, r) = eval(frame, "0 0 1\n0, inf, 1\n");
        assert_eq!(out.lines().count(), 1);
        assert_eq!(
            r.unwrap_err().to_string(),
            "line 2, column 4: y = inf is not finite (the direction x, y, z must be a finite unit vector)"
        );
        let (out, r) = eval(frame, "0 0 1 0\n");
        assert_eq!(out, "");
        assert_eq!(
            r.unwrap_err().to_string(),
            "line 1: expected 3 numbers for frame input, found 4"
        );
    }

    #[test]
    fn frame_encode_decode_row_lengths() {
        let field = s2l2::FrameField::Duff;
        for (kernel, input, n) in [
            (Kernel::Frame(field), "0 -0.6 -0.8\n", 9),
            (
                Kernel::EncodeDirection(field),
                "0 -0.6 -0.8 1 0.5 0 0\n",
                12,
            ),
            (
                Kernel::Table(Entry::DecodeEuler),
                "0.1 0.2 0.3 1 0 0 0 0 0 0 0 0 0 0 1\n",
                4,
            ),
        ] {
            for precision in [Precision::F64, Precision::F32] {
                let (out, r) = eval(Options { kernel, precision }, input);
                r.unwrap();
                assert_eq!(out.lines().count(), 1);
                assert_eq!(out.trim_end().split(',').count(), n, "{kernel:?}");
            }
        }
    }

    #[test]
    fn wigner_rows_have_50_numbers() {
        let options = Options {
            kernel: Kernel::Table(Entry::WignerD2Euler),
            precision: Precision::F32,
        };
        let (out, r) = eval(options, "0 0 0\n0.1 0.2 0.3\n");
        r.unwrap();
        for row in out.lines() {
            assert_eq!(row.split(',').count(), 50);
            assert!(row.split(',').all(|x| x.parse::<f32>().is_ok()));
        }
    }
}

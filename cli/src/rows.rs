//! Splitting an input line into numbers.
//!
//! Fields are separated by white space and/or one comma. A comma before the
//! first field, after the last one or right after another comma makes an empty
//! field, which is an error. Columns are 1-based character (not byte) columns.

use std::fmt;
use std::str::FromStr;

use fast_float2::FastFloat;

/// One field of a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field<'a> {
    /// 1-based number of the field in its line.
    pub number: usize,
    /// 1-based character column of its first character.
    pub column: usize,
    /// The text, without separators.
    pub text: &'a str,
}

/// Why a line is not a row of numbers.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RowError {
    /// A leading, trailing or doubled comma, at the column of that comma.
    EmptyField {
        /// The number the field would have.
        number: usize,
        /// The column of the extra comma.
        column: usize,
    },
    /// Not as many fields as the form has columns.
    Count {
        /// The name of the form.
        form: String,
        /// Its number of columns.
        expected: usize,
        /// The number of fields.
        found: usize,
    },
    /// A field that `str::parse` rejects.
    NotANumber {
        /// The field's number.
        number: usize,
        /// The number of fields in the row.
        of: usize,
        /// The name of the column.
        name: &'static str,
        /// Its column.
        column: usize,
        /// Its text.
        text: String,
    },
}

impl RowError {
    /// The column the error points at, if any.
    pub fn column(&self) -> Option<usize> {
        match self {
            Self::EmptyField { column, .. } | Self::NotANumber { column, .. } => Some(*column),
            Self::Count { .. } => None,
        }
    }
}

/// The message, without line and column.
impl fmt::Display for RowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::EmptyField { number, .. } => write!(
                f,
                "field {number} is empty (leading, trailing or doubled comma)"
            ),
            Self::Count {
                form,
                expected,
                found,
            } => write!(
                f,
                "expected {expected} numbers for {form} input, found {found}"
            ),
            Self::NotANumber {
                number,
                of,
                name,
                text,
                ..
            } => write!(
                f,
                "{text:?} is not a number (field {number} of {of}, {name})"
            ),
        }
    }
}

/// Whether a line holds no row: blank, or a comment (`#` first non-blank).
pub fn is_ignored(line: &str) -> bool {
    matches!(line.trim_start().chars().next(), None | Some('#'))
}

/// The fields of a line, in order; stops after the first error.
pub fn fields(line: &str) -> Fields<'_> {
    Fields {
        rest: line,
        column: 1,
        number: 0,
        comma: None,
        done: false,
        ascii: line.is_ascii(),
    }
}

/// `char::is_whitespace` of an ASCII byte (it includes the vertical tab, which
/// `u8::is_ascii_whitespace` does not).
const fn is_ascii_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\x0b' | b'\x0c' | b'\r')
}

/// Iterator returned by [`fields`].
#[derive(Clone, Debug)]
pub struct Fields<'a> {
    rest: &'a str,
    /// The column of the first character of `rest`.
    column: usize,
    /// Fields returned so far.
    number: usize,
    /// The column of a comma not yet followed by a field.
    comma: Option<usize>,
    done: bool,
    /// The line is ASCII: characters are bytes (the fast path of every number row).
    ascii: bool,
}

impl<'a> Fields<'a> {
    fn advance(&mut self, bytes: usize) {
        self.column += if self.ascii {
            bytes
        } else {
            self.rest[..bytes].chars().count()
        };
        self.rest = &self.rest[bytes..];
    }

    fn empty(&mut self, column: usize) -> Option<Result<Field<'a>, RowError>> {
        self.done = true;
        Some(Err(RowError::EmptyField {
            number: self.number + 1,
            column,
        }))
    }
}

impl<'a> Iterator for Fields<'a> {
    type Item = Result<Field<'a>, RowError>;

    fn next(&mut self) -> Option<Self::Item> {
        while !self.done {
            let blank = if self.ascii {
                let b = self.rest.as_bytes();
                b.iter()
                    .position(|&c| !is_ascii_blank(c))
                    .unwrap_or(b.len())
            } else {
                self.rest.len() - self.rest.trim_start().len()
            };
            self.advance(blank);
            match self.rest.chars().next() {
                None => {
                    self.done = true;
                    return self.comma.and_then(|c| self.empty(c));
                }
                Some(',') => {
                    if self.number == 0 || self.comma.is_some() {
                        return self.empty(self.column);
                    }
                    self.comma = Some(self.column);
                    self.advance(1);
                }
                Some(_) => {
                    let len = if self.ascii {
                        let b = self.rest.as_bytes();
                        b.iter()
                            .position(|&c| c == b',' || is_ascii_blank(c))
                            .unwrap_or(b.len())
                    } else {
                        self.rest
                            .find(|c: char| c == ',' || c.is_whitespace())
                            .unwrap_or(self.rest.len())
                    };
                    let (text, column) = (&self.rest[..len], self.column);
                    self.advance(len);
                    self.number += 1;
                    self.comma = None;
                    return Some(Ok(Field {
                        number: self.number,
                        column,
                        text,
                    }));
                }
            }
        }
        None
    }
}

/// The column of field `number` (1-based) of a line, if it has that many.
pub fn column_of(line: &str, number: usize) -> Option<usize> {
    fields(line)
        .map_while(Result::ok)
        .find(|f| f.number == number)
        .map(|f| f.column)
}

/// Parses a row of `form` with the given column `names` into `out`
/// (`out.len() == names.len()`). Errors in this order: first the separators,
/// then the count, then the first field that is not a number. One pass: the
/// fields are parsed as they are split, and a failed number is reported only
/// once the separators and the count are known to be right.
pub fn parse_row<T: FromStr>(
    line: &str,
    form: &str,
    names: &[&'static str],
    out: &mut [T],
) -> Result<(), RowError> {
    debug_assert_eq!(out.len(), names.len());
    let mut found = 0;
    let mut bad: Option<Field<'_>> = None;
    for field in fields(line) {
        let field = field?;
        if let Some(slot) = out.get_mut(found) {
            if bad.is_none() {
                match field.text.parse() {
                    Ok(x) => *slot = x,
                    Err(_) => bad = Some(field),
                }
            }
        }
        found += 1;
    }
    if found != names.len() {
        return Err(RowError::Count {
            form: form.to_owned(),
            expected: names.len(),
            found,
        });
    }
    match bad {
        None => Ok(()),
        Some(field) => Err(RowError::NotANumber {
            number: field.number,
            of: found,
            name: names[field.number - 1],
            column: field.column,
            text: field.text.to_owned(),
        }),
    }
}

/// How [`parse_row_bytes`] reads each byte.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Byte {
    /// Part of a field: any ASCII byte but the others below.
    Text,
    /// ASCII white space but the newline (as [`is_ascii_blank`]).
    Blank,
    Comma,
    Newline,
    /// Not ASCII, or `#`: a line for [`parse_row`] (a comment, or a field no number
    /// parser accepts).
    Other,
}

/// [`Byte`] of every byte value: one lookup per byte in the fast path.
const BYTES: [Byte; 256] = {
    let mut table = [Byte::Other; 256];
    let mut b = 0;
    while b < 128 {
        table[b] = match b as u8 {
            b'\n' => Byte::Newline,
            b',' => Byte::Comma,
            b'#' => Byte::Other,
            c if is_ascii_blank(c) => Byte::Blank,
            _ => Byte::Text,
        };
        b += 1;
    }
    table
};

/// The fast path of [`parse_row`] on raw input bytes: parses the line at the start of
/// `buf` into `out` when it is complete (its `\n` is in `buf`), ASCII, and a well-formed
/// row of exactly `out.len()` numbers, and returns its length with the newline. Any other
/// line (blank, comment, malformed, not ASCII, not yet whole) gives `None` and is left for
/// [`parse_row`], which reports its error; on every row this accepts, the two agree.
/// One pass: separators by a table lookup per byte, each field parsed where it starts by
/// `fast_float2` (the algorithm of std's `from_str`, correctly rounded), which must end
/// at a separator: a field it reads only a prefix of (`1e`, `1.5.3`, `0x1`) is refused
/// here, so only fields that both parsers read whole are accepted.
pub fn parse_row_bytes<T: FastFloat>(buf: &[u8], out: &mut [T]) -> Option<usize> {
    let class = |i: usize| buf.get(i).map(|&b| BYTES[usize::from(b)]);
    let (mut i, mut found, mut comma) = (0, 0, false);
    loop {
        match class(i)? {
            Byte::Blank => i += 1,
            Byte::Newline => break,
            Byte::Comma if found == 0 || comma => return None,
            Byte::Comma => {
                comma = true;
                i += 1;
            }
            Byte::Other => return None,
            Byte::Text => {
                let (value, length) = T::parse_float_partial(&buf[i..]).ok()?;
                i += length;
                if class(i)? == Byte::Text {
                    return None;
                }
                *out.get_mut(found)? = value;
                found += 1;
                comma = false;
            }
        }
    }
    (!comma && found == out.len()).then_some(i + 1)
}

#[cfg(test)]
mod tests {

    /// The byte fast path accepts exactly the well-formed ASCII rows, with the values
    /// `parse_row` gives, and leaves every other line to it.
    #[test]
    fn byte_fast_path_agrees_with_parse_row() {
        let lines = [
            "1,2,3\n",
            "1 2 3\n",
            " 1 ,\t2 , 3 \r\n",
            "-0 1e-300 inf\n",
            "NaN,+5,.5\n",
            "1,2\n",
            "1,2,3,4\n",
            ",1,2,3\n",
            "1,2,3,\n",
            "1,,2,3\n",
            "# 1 2 3\n",
            "\n",
            "1,2,x\n",
            "1,2,3",
            "1,θ,3\n",
            "1\x0b2\x0c3\n",
            "1 2 3\u{a0}\n",
            // Fields the number parser reads only a prefix of.
            "1e 2 3\n",
            "1.5.3 2 3\n",
            "infinit 2 3\n",
            "nanx 2 3\n",
            "0x1 2 3\n",
            "1_0 2 3\n",
            "1e+ 2 3\n",
            "+ 2 3\n",
            ". 2 3\n",
            "-.e1 2 3\n",
            // Fields read whole.
            "1. -.5e+3 +infinity\n",
            "INF -nan 1E-2\n",
            "0.10000000000000000555111512312578270211815834 2 3\n",
        ];
        for line in lines {
            fast_agrees_with_slow(line);
        }
        // A line whose end is not in the buffer yet is left whole.
        assert_eq!(parse_row_bytes(b"1,2,3", &mut [0.0f64; 3]), None);
        assert_eq!(parse_row_bytes(b"1,2,3\n4", &mut [0.0f64; 3]), Some(6));
    }

    /// Asserts that the fast path accepts `line` exactly when it is a whole,
    /// well-formed ASCII row of 3 numbers, with `parse_row`'s values.
    fn fast_agrees_with_slow(line: &str) {
        let names = ["a", "b", "c"];
        let mut fast = [0.0f64; 3];
        let got = parse_row_bytes(line.as_bytes(), &mut fast);
        let text = line.split_once('\n').map(|(t, _)| t);
        let mut slow = [0.0f64; 3];
        let ok = text.is_some_and(|t| parse_row(t, "f", &names, &mut slow).is_ok());
        match got {
            Some(n) => {
                assert_eq!(Some(n), line.find('\n').map(|at| at + 1), "{line:?}");
                assert!(ok, "{line:?}: accepted by the fast path only");
                assert_eq!(fast.map(f64::to_bits), slow.map(f64::to_bits), "{line:?}");
            }
            // Non-ASCII white space and incomplete lines are left to the slow path.
            None => assert!(
                !ok || !text.is_some_and(str::is_ascii),
                "{line:?}: a well-formed ASCII row the fast path refused"
            ),
        }
    }

    /// Random rows (numbers and separators of every kind), half of them with a random
    /// piece inserted or replaced (signs, exponents, commas, blanks, `#`, letters,
    /// non-ASCII, newlines): the fast path and `parse_row` agree on every one.
    #[test]
    fn byte_fast_path_agrees_on_random_lines() {
        const NUMBERS: [&str; 10] = [
            "0",
            "-0.5",
            "1e-300",
            "+7",
            ".25",
            "5E3",
            "inf",
            "-NaN",
            "0.6176912787777149",
            "1e400",
        ];
        const SEPARATORS: [&str; 8] = [" ", ",", " , ", "\t", ",\t", "  ", "\x0c", "\x0b,"];
        const PIECES: [&str; 16] = [
            "-", "+", ".", "e", ",", " ", "\r", "#", "x", "\u{a0}", "θ", "\n", "0", "", ",,",
            "\r\n",
        ];
        let mut rng = crate::rng::SplitMix64::new(0x5eed);
        let mut pick = |n: usize| rng.below(n as u64) as usize;
        let mut accepted = 0;
        for _ in 0..100_000 {
            let count = 2 + pick(3);
            let mut parts: Vec<&str> = Vec::new();
            if pick(4) == 0 {
                parts.push(SEPARATORS[pick(8)]);
            }
            for k in 0..count {
                if k > 0 {
                    parts.push(SEPARATORS[pick(8)]);
                }
                parts.push(NUMBERS[pick(10)]);
            }
            if pick(4) == 0 {
                parts.push(SEPARATORS[pick(8)]);
            }
            if pick(2) == 0 {
                let at = pick(parts.len() + 1);
                let piece = PIECES[pick(16)];
                if pick(2) == 0 && at < parts.len() {
                    parts[at] = piece;
                } else {
                    parts.insert(at, piece);
                }
            }
            let mut line = parts.concat();
            if pick(8) > 0 {
                line.push_str(if pick(4) == 0 { "\r\n" } else { "\n" });
            }
            fast_agrees_with_slow(&line);
            accepted += usize::from(parse_row_bytes(line.as_bytes(), &mut [0.0f64; 3]).is_some());
        }
        // Not all refused: the agreement holds on accepted rows too.
        assert!(accepted > 10_000, "{accepted} rows accepted");
    }

    /// Random bit patterns of both precisions, printed shortest, to 25 significant digits
    /// (more than the fast path's 19-digit mantissa) and with many zeros: the fast path
    /// reads the bits that std's `from_str` reads.
    #[test]
    fn byte_fast_path_rounds_as_std() {
        fn agree<T: FastFloat + FromStr + Copy + Default + fmt::Debug>(text: &str) {
            let line = format!("{text},{text}\n");
            let mut fast = [T::default(); 2];
            assert!(
                parse_row_bytes(line.as_bytes(), &mut fast).is_some(),
                "{line:?}"
            );
            let slow = text.parse::<T>().ok().unwrap();
            // `{:?}` is exact (shortest round trip, signed zero); no NaN is printed here.
            assert_eq!(format!("{fast:?}"), format!("{:?}", [slow; 2]), "{line:?}");
        }
        let mut rng = crate::rng::SplitMix64::new(0xf10a7);
        for _ in 0..20_000 {
            let bits = rng.next_u64();
            let x = f64::from_bits(bits);
            let y = f32::from_bits(bits as u32);
            if x.is_finite() {
                for text in [format!("{x:?}"), format!("{x:.24e}"), format!("{x:.3e}")] {
                    agree::<f64>(&text);
                    agree::<f32>(&text);
                }
            }
            if y.is_finite() {
                for text in [format!("{y:?}"), format!("{y:.24e}"), format!("{:.30}", y)] {
                    agree::<f32>(&text);
                    agree::<f64>(&text);
                }
            }
        }
    }
    use super::*;

    /// `(column, text)` of each field, or the error message with its column.
    fn split(line: &str) -> Result<Vec<(usize, &str)>, String> {
        fields(line)
            .enumerate()
            .map(|(i, f)| {
                let f = f.map_err(|e| format!("{}: {e}", e.column().unwrap()))?;
                assert_eq!(f.number, i + 1);
                Ok((f.column, f.text))
            })
            .collect()
    }

    const Q: &[&str] = &["q0", "q1", "q2", "q3"];

    fn quaternion(line: &str) -> Result<[f64; 4], String> {
        let mut q = [0.0; 4];
        parse_row(line, "quaternion", Q, &mut q).map_err(|e| match e.column() {
            Some(c) => format!("column {c}: {e}"),
            None => e.to_string(),
        })?;
        Ok(q)
    }

    #[test]
    fn separators() {
        let want = Ok(vec![(1, "1"), (3, "2"), (5, "3")]);
        assert_eq!(split("1,2,3"), want);
        assert_eq!(split("1 2 3"), want);
        assert_eq!(split("1\t2\t3"), want);
        assert_eq!(split("1 2,3\r"), want);
        assert_eq!(
            split("  1 ,  2\t,\t 3  "),
            Ok(vec![(3, "1"), (8, "2"), (13, "3")])
        );
        assert_eq!(split("1, 2 ,3"), Ok(vec![(1, "1"), (4, "2"), (7, "3")]));
        assert_eq!(split(""), Ok(vec![]));
        assert_eq!(split(" \t "), Ok(vec![]));
    }

    /// ASCII lines (columns are bytes) split as lines with other characters do: on every
    /// character `char::is_whitespace` accepts, the vertical tab and form feed included.
    #[test]
    fn ascii_and_unicode_lines_split_alike() {
        for blank in [" ", "\t", "\x0b", "\x0c", "\r"] {
            let ascii = format!("1{blank}2,{blank}3");
            assert_eq!(
                split(&ascii),
                Ok(vec![(1, "1"), (3, "2"), (6, "3")]),
                "{blank:?}"
            );
            let unicode = format!("θ{blank}2,{blank}3");
            assert_eq!(
                split(&unicode),
                Ok(vec![(1, "θ"), (3, "2"), (6, "3")]),
                "{blank:?}"
            );
        }
        // A non-ASCII blank (no-break space is white space for `char::is_whitespace`).
        assert_eq!(split("1\u{a0}2"), Ok(vec![(1, "1"), (3, "2")]));
    }

    #[test]
    fn empty_fields_point_at_the_extra_comma() {
        let msg = "(leading, trailing or doubled comma)";
        assert_eq!(split("1,2,"), Err(format!("4: field 3 is empty {msg}")));
        assert_eq!(split("1,2 , "), Err(format!("5: field 3 is empty {msg}")));
        assert_eq!(split("1,,2"), Err(format!("3: field 2 is empty {msg}")));
        assert_eq!(split("1, ,2"), Err(format!("4: field 2 is empty {msg}")));
        assert_eq!(split(",1"), Err(format!("1: field 1 is empty {msg}")));
        assert_eq!(split("  ,"), Err(format!("3: field 1 is empty {msg}")));
    }

    #[test]
    fn columns_count_characters() {
        assert_eq!(split("θ,φ 1"), Ok(vec![(1, "θ"), (3, "φ"), (5, "1")]));
        assert_eq!(
            quaternion("1,0,0,ψ").unwrap_err(),
            "column 7: \"ψ\" is not a number (field 4 of 4, q3)"
        );
        assert_eq!(
            quaternion("π, 0, abc, 0").unwrap_err(),
            "column 1: \"π\" is not a number (field 1 of 4, q0)"
        );
    }

    #[test]
    fn comments_and_blank_lines() {
        for line in ["", "   ", "\t\r", "#", "# 1,0,0,0", "  \t# x"] {
            assert!(is_ignored(line), "{line:?}");
        }
        for line in ["1", " 1 # x", ",", "x#"] {
            assert!(!is_ignored(line), "{line:?}");
        }
        // A `#` after a number is not a comment.
        assert_eq!(
            quaternion("1 0 0 #").unwrap_err(),
            "column 7: \"#\" is not a number (field 4 of 4, q3)"
        );
    }

    #[test]
    fn numbers() {
        assert_eq!(quaternion("1,0,0,0"), Ok([1.0, 0.0, 0.0, 0.0]));
        assert_eq!(
            quaternion("+1, -0, 1e-300, .5"),
            Ok([1.0, -0.0, 1e-300, 0.5])
        );
        let q = quaternion("inf -inf NaN infinity").unwrap();
        assert_eq!(
            (q[0], q[1], q[3]),
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY)
        );
        assert!(q[2].is_nan());
        assert!(quaternion("-0,0,0,0").unwrap()[0].is_sign_negative());
        let mut x = [0.0f32; 2];
        parse_row("0.1 1e-40", "theta-phi", &["theta", "phi"], &mut x).unwrap();
        assert_eq!(x, [0.1f32, 1e-40f32]);
    }

    #[test]
    fn column_of_a_field() {
        assert_eq!(column_of(" 1, θ,  3", 1), Some(2));
        assert_eq!(column_of(" 1, θ,  3", 2), Some(5));
        assert_eq!(column_of(" 1, θ,  3", 3), Some(9));
        assert_eq!(column_of(" 1, θ,  3", 4), None);
        assert_eq!(column_of("1,,3", 3), None);
    }

    #[test]
    fn counts_and_errors_in_order() {
        assert_eq!(
            quaternion("1,0,0").unwrap_err(),
            "expected 4 numbers for quaternion input, found 3"
        );
        assert_eq!(
            quaternion("1 0 0 0 0").unwrap_err(),
            "expected 4 numbers for quaternion input, found 5"
        );
        // Separators first, then the count, then the numbers.
        assert_eq!(
            quaternion("x,0,").unwrap_err(),
            "column 4: field 3 is empty (leading, trailing or doubled comma)"
        );
        assert_eq!(
            quaternion("x,0").unwrap_err(),
            "expected 4 numbers for quaternion input, found 2"
        );
        assert_eq!(
            quaternion("1,x,y,0").unwrap_err(),
            "column 3: \"x\" is not a number (field 2 of 4, q1)"
        );
    }
}

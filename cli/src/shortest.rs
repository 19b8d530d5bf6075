//! Shortest round-trip printing of `f32` and `f64`, byte for byte as Rust's `{:?}`, with
//! the digits of `zmij`.
//!
//! The layout is `{:?}`'s: `NaN`, `inf`, `-inf`; `0.0` and `-0.0`; plain decimals with at
//! least one digit after the point for `1e-4 <= |x| < 1e16` (`0.5`, `1.0`, `0.0001`,
//! `123456.0`); otherwise `D[.DDD]eK` (`1e-5`, `1.5e-7`, `1e16`, `-2.5e300`). `zmij` gives
//! the same shortest digits, in its own layout (plain for `1e-5 <= |x| < 1e16` in f64 and
//! `1e-6 <= |x| < 1e13` in f32, else `D[.DDD]e±K`); the others are read back and laid out here.

/// A float printed in shortest round-trip form.
pub trait Shortest: Copy {
    /// Appends `{:?}` of `self` to `out`.
    fn write_shortest(self, out: &mut Vec<u8>);
}

macro_rules! impl_shortest {
    ($t:ty, $plain_below:expr) => {
        impl Shortest for $t {
            fn write_shortest(self, out: &mut Vec<u8>) {
                if self.is_nan() {
                    out.extend_from_slice(b"NaN");
                } else if self.is_infinite() {
                    out.extend_from_slice(if self > 0.0 { b"inf" } else { b"-inf" });
                } else {
                    let mut buffer = zmij::Buffer::new();
                    let text = buffer.format_finite(self).as_bytes();
                    // Where `{:?}` is plain (1e-4 <= |x| < 1e16; zero) `zmij` is plain too,
                    // and the same, up to `$plain_below` (f64 1e16, f32 1e13). Elsewhere the
                    // forms differ (`zmij` 0.00001, 1e+13; `{:?}` 1e-5, 10000000000000.0)
                    // and are laid out again. The shortest digits of a float below 1e-4
                    // (or 1e16) never round up to it: they would read back as another float.
                    let magnitude = self.abs();
                    if magnitude == 0.0 || (1e-4..$plain_below).contains(&magnitude) {
                        out.extend_from_slice(text);
                    } else {
                        relayout(text, out);
                    }
                }
            }
        }
    };
}

impl_shortest!(f32, 1e13);
impl_shortest!(f64, 1e16);

/// Lays out a finite number printed by `zmij` (`-`, digits with at most one `.`, then
/// optionally `e` and a signed exponent) as `{:?}` does.
fn relayout(text: &[u8], out: &mut Vec<u8>) {
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let (mantissa, exponent) = match text.iter().position(|&b| b == b'e') {
        Some(at) => (&text[..at], parse_exponent(&text[at + 1..])),
        None => (text, 0),
    };
    // The significant digits d1 d2 … and k with |x| = d1.d2… × 10^k.
    let mut digits = [0u8; 40];
    let mut count = 0;
    let mut point = None;
    let mut leading_zeros_after_point = 0i32;
    for &b in mantissa {
        if b == b'.' {
            point = Some(count);
        } else if count == 0 && b == b'0' {
            if point.is_some() {
                leading_zeros_after_point += 1;
            }
        } else {
            digits[count] = b;
            count += 1;
        }
    }
    if negative {
        out.push(b'-');
    }
    if count == 0 {
        out.extend_from_slice(b"0.0");
        return;
    }
    // Significant digits before the point (leading zeros are not counted).
    let integer_digits = point.unwrap_or(count) as i32;
    let k = if integer_digits > 0 {
        integer_digits - 1 + exponent
    } else {
        -leading_zeros_after_point - 1 + exponent
    };
    while count > 1 && digits[count - 1] == b'0' {
        count -= 1;
    }
    let digits = &digits[..count];
    if !(-4..16).contains(&k) {
        out.push(digits[0]);
        if count > 1 {
            out.push(b'.');
            out.extend_from_slice(&digits[1..]);
        }
        out.push(b'e');
        write_exponent(k, out);
    } else if k >= 0 {
        let whole = k as usize + 1;
        if count <= whole {
            out.extend_from_slice(digits);
            out.extend(std::iter::repeat_n(b'0', whole - count));
            out.extend_from_slice(b".0");
        } else {
            out.extend_from_slice(&digits[..whole]);
            out.push(b'.');
            out.extend_from_slice(&digits[whole..]);
        }
    } else {
        out.extend_from_slice(b"0.");
        out.extend(std::iter::repeat_n(b'0', (-k - 1) as usize));
        out.extend_from_slice(digits);
    }
}

/// The exponent after `e` (`-7`, `+16`, `16`).
fn parse_exponent(text: &[u8]) -> i32 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    sign * digits
        .iter()
        .fold(0i32, |n, &d| 10 * n + i32::from(d - b'0'))
}

/// The decimal digits of an exponent `k` (`|k| < 1000`), `-` first if negative.
fn write_exponent(k: i32, out: &mut Vec<u8>) {
    if k < 0 {
        out.push(b'-');
    }
    let k = k.unsigned_abs();
    if k >= 100 {
        out.push(b'0' + (k / 100) as u8);
    }
    if k >= 10 {
        out.push(b'0' + (k / 10 % 10) as u8);
    }
    out.push(b'0' + (k % 10) as u8);
}

#[cfg(test)]
mod tests {
    use super::Shortest;
    use crate::rng::SplitMix64;

    fn shortest<T: Shortest>(x: T) -> String {
        let mut out = Vec::new();
        x.write_shortest(&mut out);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn the_layouts_of_debug() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            0.1,
            1e-4,
            9.999e-5,
            1e-5,
            1.5e-7,
            1e15,
            9.9e15,
            1e16,
            1.25e16,
            123456.0,
            1e300,
            -2.5e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.63078313050504,
            100.0,
            1e-300,
        ] {
            assert_eq!(shortest(x), format!("{x:?}"));
        }
        for x in [
            0.0f32,
            -0.0,
            1.0,
            0.1,
            1e-4,
            1e-5,
            1e-40,
            f32::MAX,
            3.4e16,
            1e15,
            16777216.0,
        ] {
            assert_eq!(shortest(x), format!("{x:?}"));
        }
    }

    /// `{:?}` of `x`, or at a halfway tie (module docs) a string of the same length, equal
    /// but for its last digit, that parses back to `x`; returns whether it was a tie.
    fn check<T>(x: T) -> bool
    where
        T: Shortest + std::fmt::Debug + std::str::FromStr + PartialEq,
    {
        let (ours, debug) = (shortest(x), format!("{x:?}"));
        if ours == debug {
            return false;
        }
        let (a, b) = (ours.as_bytes(), debug.as_bytes());
        let last = a.len().saturating_sub(1);
        let tie = a.len() == b.len()
            && a[..last] == b[..last]
            && a[last].abs_diff(b[last]) == 1
            && ours.parse::<T>().ok() == Some(x);
        assert!(tie, "{ours} is not {debug}");
        true
    }

    /// Floats next to every threshold of a layout (ours, `{:?}`'s and `zmij`'s), both signs.
    #[test]
    fn identical_to_debug_next_to_the_thresholds() {
        for t in [1e-6f64, 1e-5, 1e-4, 1e13, 1e15, 1e16, 1e17] {
            for sign in [1.0f64, -1.0] {
                let (mut x, mut y) = ((sign * t).next_down(), (sign as f32 * t as f32).next_down());
                for _ in 0..6 {
                    (x, y) = (x.next_down(), y.next_down());
                }
                for _ in 0..13 {
                    check(x);
                    check(y);
                    (x, y) = (x.next_up(), y.next_up());
                }
            }
        }
    }

    /// Random bit patterns (every exponent and sign) and random values of every decade.
    #[test]
    fn identical_to_debug_on_random_floats() {
        let mut rng = SplitMix64::new(2026);
        let mut ties = 0;
        let n = 200_000;
        for _ in 0..n {
            let bits = rng.next_u64();
            ties += usize::from(check(f64::from_bits(bits)));
            ties += usize::from(check(f32::from_bits(bits as u32)));
            let decade = (rng.below(40) as i32) - 20;
            let z = rng.unit_interval() * 10f64.powi(decade);
            ties += usize::from(check(z));
            ties += usize::from(check(z as f32));
        }
        // Ties are rare: 1523 of the 4n = 800000 floats here; at most 0.5%.
        assert!(ties * 200 <= 4 * n, "{ties} ties");
    }
}

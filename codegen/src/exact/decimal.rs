//! Decimal expansions of the kernels' constants, computed with exact integers.
//!
//! A constant of the kernels has the form `± c·√b / √π^k` with `c` rational,
//! `b` square-free and `k ∈ {0, 1}`. Its leading digits are computed with a
//! small arbitrary-precision unsigned integer (no floating point anywhere), and
//! emitted as a 40-significant-digit literal: Rust, C and the shading languages
//! parse decimal literals with correct rounding, so the compiled constant is the
//! correctly rounded `f32`/`f64` value.

use super::rational::Rational;
use std::cmp::Ordering;

/// π to 100 decimals (as the integer `⌊π · 10^100⌋`).
const PI_100: &str = "31415926535897932384626433832795028841971693993751058209749445923078164062862089986280348253421170679";

/// Little-endian base-2^32 unsigned integer.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Big(Vec<u32>);

impl Big {
    fn from_u128(mut v: u128) -> Big {
        let mut d = Vec::new();
        while v > 0 {
            d.push(v as u32);
            v >>= 32;
        }
        Big(d)
    }

    fn trim(mut self) -> Big {
        while self.0.last() == Some(&0) {
            self.0.pop();
        }
        self
    }

    fn is_zero(&self) -> bool {
        self.0.iter().all(|&x| x == 0)
    }

    fn mul(&self, o: &Big) -> Big {
        let mut r = vec![0u64; self.0.len() + o.0.len() + 1];
        for (i, &a) in self.0.iter().enumerate() {
            let mut carry = 0u64;
            for (j, &b) in o.0.iter().enumerate() {
                let t = r[i + j] + (a as u64) * (b as u64) + carry;
                r[i + j] = t & 0xffff_ffff;
                carry = t >> 32;
            }
            let mut k = i + o.0.len();
            while carry > 0 {
                let t = r[k] + carry;
                r[k] = t & 0xffff_ffff;
                carry = t >> 32;
                k += 1;
            }
        }
        Big(r.into_iter().map(|x| x as u32).collect()).trim()
    }

    fn mul_small(&self, m: u32) -> Big {
        self.mul(&Big::from_u128(m as u128))
    }

    fn add_small(&self, m: u32) -> Big {
        let mut r = self.0.clone();
        let mut carry = m as u64;
        for x in r.iter_mut() {
            let t = *x as u64 + carry;
            *x = t as u32;
            carry = t >> 32;
            if carry == 0 {
                break;
            }
        }
        if carry > 0 {
            r.push(carry as u32);
        }
        Big(r)
    }

    fn cmp(&self, o: &Big) -> Ordering {
        let a = self.clone().trim();
        let b = o.clone().trim();
        a.0.len()
            .cmp(&b.0.len())
            .then_with(|| a.0.iter().rev().cmp(b.0.iter().rev()))
    }

    fn sub(&self, o: &Big) -> Big {
        let mut r = self.0.clone();
        let mut borrow = 0i64;
        for (i, x) in r.iter_mut().enumerate() {
            let b = *o.0.get(i).unwrap_or(&0) as i64;
            let mut t = *x as i64 - b - borrow;
            borrow = 0;
            if t < 0 {
                t += 1 << 32;
                borrow = 1;
            }
            *x = t as u32;
        }
        assert!(borrow == 0, "s2l2-codegen: big subtraction underflow");
        Big(r).trim()
    }

    fn bits(&self) -> usize {
        let t = self.clone().trim();
        match t.0.last() {
            None => 0,
            Some(&top) => (t.0.len() - 1) * 32 + (32 - top.leading_zeros() as usize),
        }
    }

    fn bit(&self, i: usize) -> bool {
        self.0.get(i / 32).is_some_and(|w| (w >> (i % 32)) & 1 == 1)
    }

    fn shl(&self, n: usize) -> Big {
        let (words, bits) = (n / 32, n % 32);
        let mut r = vec![0u32; words];
        let mut carry = 0u32;
        for &x in &self.0 {
            if bits == 0 {
                r.push(x);
            } else {
                r.push((x << bits) | carry);
                carry = x >> (32 - bits);
            }
        }
        if carry > 0 {
            r.push(carry);
        }
        Big(r).trim()
    }

    fn set_bit(&mut self, i: usize) {
        while self.0.len() <= i / 32 {
            self.0.push(0);
        }
        self.0[i / 32] |= 1 << (i % 32);
    }

    /// Floor division by binary long division.
    fn div(&self, d: &Big) -> Big {
        assert!(!d.is_zero(), "s2l2-codegen: big division by zero");
        let mut q = Big(Vec::new());
        let mut rem = Big(Vec::new());
        for i in (0..self.bits()).rev() {
            rem = rem.shl(1);
            if self.bit(i) {
                rem = rem.add_small(1);
            }
            if rem.cmp(d) != Ordering::Less {
                rem = rem.sub(d);
                q.set_bit(i);
            }
        }
        q.trim()
    }

    /// Floor square root, bit by bit.
    fn isqrt(&self) -> Big {
        let mut r = Big(Vec::new());
        for i in (0..=self.bits() / 2).rev() {
            let mut cand = r.clone();
            cand.set_bit(i);
            if cand.mul(&cand).cmp(self) != Ordering::Greater {
                r = cand;
            }
        }
        r.trim()
    }

    fn from_decimal(s: &str) -> Big {
        s.bytes().fold(Big(Vec::new()), |acc, c| {
            assert!(c.is_ascii_digit(), "s2l2-codegen: bad decimal");
            acc.mul_small(10).add_small((c - b'0') as u32)
        })
    }

    fn pow10(e: usize) -> Big {
        (0..e).fold(Big::from_u128(1), |acc, _| acc.mul_small(10))
    }

    fn to_decimal(&self) -> String {
        if self.is_zero() {
            return "0".into();
        }
        let mut digits = Vec::new();
        let mut cur = self.clone().trim();
        let ten = Big::from_u128(10);
        while !cur.is_zero() {
            let q = cur.div(&ten);
            let r = cur.sub(&q.mul(&ten));
            digits.push(b'0' + r.0.first().copied().unwrap_or(0) as u8);
            cur = q;
        }
        digits.reverse();
        String::from_utf8(digits).expect("ascii digits")
    }
}

/// The literal of `c · √b · π^{-k/2}` with `sig` significant digits, in scientific
/// notation (`-1.2345e-3`). Digits are truncated, not rounded: with 40 digits the
/// literal is within 1e-39 relative of the true value, far below an f64 ulp.
pub fn literal(c: Rational, b: u64, pi_half_powers: u32, sig: usize) -> String {
    assert!(
        pi_half_powers <= 1,
        "s2l2-codegen: only π^(-1/2) factors are supported"
    );
    if c.is_zero() {
        return "0.0".into();
    }
    let neg = c.num() < 0;
    let (n, d) = (c.num().unsigned_abs(), c.den() as u128);
    // value² = n² b / (d² π^k) = num / den.
    let mut num = Big::from_u128(n)
        .mul(&Big::from_u128(n))
        .mul(&Big::from_u128(b as u128));
    let mut den = Big::from_u128(d).mul(&Big::from_u128(d));
    if pi_half_powers == 1 {
        num = num.mul(&Big::pow10(PI_100.len() - 1));
        den = den.mul(&Big::from_decimal(PI_100));
    }
    // Choose a scale 10^p so that ⌊value · 10^p⌋ has at least `sig` digits.
    let p = sig + 40;
    let scaled = num.mul(&Big::pow10(2 * p)).div(&den).isqrt();
    let digits = scaled.to_decimal();
    // value = digits · 10^{-p}; exponent of the leading digit:
    let exp = digits.len() as i64 - 1 - p as i64;
    let mantissa: String = digits.chars().take(sig).collect();
    format!(
        "{}{}.{}e{}",
        if neg { "-" } else { "" },
        &mantissa[..1],
        &mantissa[1..],
        exp
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_constants() {
        assert_eq!(
            literal(Rational::int(1), 2, 0, 20),
            "1.4142135623730950488e0"
        );
        // 1/√π = 0.56418958354775628694807945156...
        assert_eq!(
            literal(Rational::int(1), 1, 1, 20),
            "5.6418958354775628694e-1"
        );
        // √(5/(4π)) = 0.63078313050504001206...
        assert_eq!(
            literal(Rational::new(1, 2), 5, 1, 18),
            "6.30783130505040012e-1"
        );
        assert_eq!(literal(Rational::new(-3, 1000), 1, 0, 5), "-3.0000e-3");
        assert_eq!(
            Big::from_decimal("123456789012345678901234567890").to_decimal(),
            "123456789012345678901234567890"
        );
    }
}

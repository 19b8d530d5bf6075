"""Oracle for the crate's own `sin_cos` (src/math/sincos.rs), f64.

Writes tests/data/sincos_f64.tsv: one line per input x, five hex bit patterns
    x  sin_hi  sin_lo  cos_hi  cos_lo
with hi the f64 nearest sin x (cos x) and lo the f64 nearest the rest, from mpmath
at 250 bits. tests/sincos.rs measures the error of `s2l2::math::sin_cos` in ulps as
(result - hi - lo) / ulp(hi) and asserts its bound.

Inputs (|x| <= 2^20, the polynomial's range, and a few beyond): zeros and subnormals,
multiples of pi/4 and pi/2 rounded, +-1..3 ulp, the doubles of each binade 2^-1..2^20
closest to a multiple of pi/2 (continued-fraction convergents and semiconvergents of
(pi/2) / ulp: the reduction's hardest cases), 2^20 +-ulp, and random values
(uniform on [-pi, pi], on [-2^20, 2^20], log-uniform). Deterministic
(random.Random(20261214)). Run from the repository root: python3 tests/reference/sincos.py
(needs mpmath; tested with 1.3.0; takes ~10 s).
"""
import random
import struct

import mpmath
from mpmath import mp, mpf

mp.prec = 250
LIMIT = 2.0**20
HALF_PI = mp.pi / 2


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def from_bits(b):
    return struct.unpack("<d", struct.pack("<Q", b))[0]


def next_up(x, n=1):
    """x moved n ulps (n may be negative) through the doubles, sign aware."""
    for _ in range(abs(n)):
        if n > 0:
            x = -next_down_pos(-x) if x < 0 else next_up_pos(x)
        else:
            x = -next_up_pos(-x) if x <= 0 else next_down_pos(x)
    return x


def next_up_pos(x):  # x >= 0
    return from_bits(bits(x) + 1) if x != 0 or bits(x) == 0 else from_bits(1)


def next_down_pos(x):  # x > 0
    return from_bits(bits(x) - 1)


def near_multiples(rng):
    """The doubles of each binade closest to multiples of pi/2 (k <= 2^20)."""
    out = []
    for e in range(0, 21):  # x in [2^e, 2^(e+1)), ulp 2^(e-52)
        beta = HALF_PI / mpf(2) ** (e - 52)  # m/k ~ beta, m the 53-bit significand
        cf = []
        y = beta
        for _ in range(60):
            a = int(mpmath.floor(y))
            cf.append(a)
            frac = y - a
            if frac == 0:
                break
            y = 1 / frac
        p0, q0, p1, q1 = 1, 0, cf[0], 1
        cands = [(p1, q1)]
        for a in cf[1:]:
            for j in range(1, a + 1):  # semiconvergents, then the convergent
                cands.append((j * p1 + p0, j * q1 + q0))
            p0, q0, p1, q1 = p1, q1, a * p1 + p0, a * q1 + q0
            if q1 > 2**21:
                break
        for p, q in cands:
            for c in (1, 2, 3):
                m, k = p * c, q * c
                if 2**52 <= m < 2**53 and k <= 2**20:
                    x = float(m) * 2.0 ** (e - 52)
                    out += [x, next_up(x, 1), next_up(x, -1)]
    return out


def inputs():
    rng = random.Random(20261214)
    xs = [0.0, -0.0, from_bits(1), -from_bits(1), from_bits(0x000F_FFFF_FFFF_FFFF),
          2.2250738585072014e-308, 1e-300, 2.0**-27, 2.0**-26, 1e-8, 0.5, 1.0, 2.0]
    for k in list(range(1, 400)) + [rng.randrange(1, int(LIMIT * 4 / float(mp.pi))) for _ in range(300)]:
        x = float(k * mp.pi / 4)
        if x <= LIMIT:
            xs += [next_up(x, d) for d in (-3, -1, 0, 1, 3)]
    xs += near_multiples(rng)
    xs += [next_up(LIMIT, d) for d in (-3, -2, -1, 0, 1, 2)]
    xs += [rng.uniform(-3.141592653589793, 3.141592653589793) for _ in range(800)]
    xs += [rng.uniform(-LIMIT, LIMIT) for _ in range(600)]
    xs += [rng.choice((-1, 1)) * 2.0 ** rng.uniform(-30, 20) for _ in range(800)]
    xs += [-x for x in xs[:200]]
    seen, out = set(), []
    for x in xs:
        if bits(x) not in seen:
            seen.add(bits(x))
            out.append(x)
    return out


def split(v):
    hi = float(v)
    lo = float(v - mpf(hi))
    return hi, lo


def main():
    # Self-checks: the split constants of sincos.rs sum to pi/2 within 2^-150.
    parts = [0x3FF921FB54400000, 0x3DD0B4611A600000, 0x3BA3198A2E000000, 0x397B839A252049C1]
    s = sum(mpf(from_bits(b)) for b in parts)
    assert abs(s - HALF_PI) < mpf(2) ** -150, s - HALF_PI
    for b in parts[:3]:
        m = bits(from_bits(b)) & ((1 << 52) - 1) | (1 << 52)
        assert (m & ((1 << 20) - 1)) == 0  # <= 33 significant bits
    assert from_bits(0x3FE45F306DC9C883) == float(2 / mp.pi)
    xs = inputs()
    lines = []
    for x in xs:
        sh, sl = split(mpmath.sin(mpf(x)))
        ch, cl = split(mpmath.cos(mpf(x)))
        if x == 0:
            sh = x  # sin(+-0) = +-0
        lines.append(" ".join("%016x" % bits(v) for v in (x, sh, sl, ch, cl)))
    with open("tests/data/sincos_f64.tsv", "w") as f:
        f.write("# x sin_hi sin_lo cos_hi cos_lo (f64 bits, hex): tests/reference/sincos.py\n")
        f.write("\n".join(lines) + "\n")
    print(len(lines), "inputs")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""High-precision reference oracle for s2l2 (spin-2, degree-2 harmonics and Wigner D^2).

Run from the repository root:

    python3 tests/reference/oracle.py

It writes golden CSV files to tests/data/ (deterministic: the same bytes on every run).

Everything is evaluated with mpmath at mp.dps = 50 from the GENERAL formulas
(Goldberg's spin-weighted harmonic sY_lm for any s, l, m; Wigner's small-d sum for
any l).  No closed forms for l = 2 are used for the golden values; closed forms only
appear in self-checks.  Each value is evaluated a second time at 70 digits as a
stability check.  The self-checks that tie the conventions together abort the
script (AssertionError) if they fail.

Conventions (see tests/reference/README.md):
  * direction w = (sin t cos p, sin t sin p, cos t);
  * frame F = R_z(phi) R_y(theta) R_z(psi) (active, right handed), columns (x, y, w);
  * quaternion q = (q0, q1, q2, q3), scalar first, F = R(q/|q|), v -> q v q^-1;
  * 2Y2m(F) = 2Y2m(theta, phi) * exp(-2 i psi);
  * D^l_{m'm}(alpha, beta, gamma) = exp(-i m' alpha) d^l_{m'm}(beta) exp(-i m gamma).
"""

import math
import os
import random
import sys
from fractions import Fraction

import mpmath
from mpmath import mp, mpc, mpf
from mpmath.libmp import to_float

DPS = 50            # working precision of the golden values
CHECK_DPS = 70      # second evaluation, used to verify stability
OUT_DIGITS = 25     # significant digits written
SEED = 20261213
N_RANDOM = 200
TOL = mpf("1e-40")  # tolerance of the self-checks
REGEN = "python3 tests/reference/oracle.py"
MS = (-2, -1, 0, 1, 2)

HERE = os.path.dirname(os.path.abspath(__file__))
DATA_DIR = os.path.normpath(os.path.join(HERE, "..", "data"))


# ---------------------------------------------------------------------------
# Small helpers
# ---------------------------------------------------------------------------

def binom(n, k):
    """Exact integer binomial coefficient; 0 when it is not defined."""
    if n < 0 or k < 0 or k > n:
        return 0
    return math.comb(n, k)


def cis(x):
    """exp(i x) for real mpf x."""
    return mpc(mpmath.cos(x), mpmath.sin(x))


def f64(x):
    """Round an mpf to the nearest binary64 (ties to even); float(mpf) truncates."""
    if isinstance(x, Fraction):
        return float(x)  # correctly rounded
    return to_float(mpf(x)._mpf_, rnd="n")


def sign_pow(n):
    """(-1)**n for an integer n."""
    return -1 if n % 2 else 1


# ---------------------------------------------------------------------------
# General formulas
# ---------------------------------------------------------------------------

def goldberg_sylm(s, l, m, theta, phi):
    """Goldberg's spin-weighted spherical harmonic sY_lm(theta, phi), any s, l, m.

    sY_lm = (-1)^m sqrt((2l+1)/(4 pi) (l+m)!(l-m)!/((l+s)!(l-s)!)) sin^{2l}(theta/2)
            * sum_r C(l-s, r) C(l+s, r+s-m) (-1)^{l-r-s} e^{i m phi} cot^{2r+s-m}(theta/2)

    sin^{2l}(x) cot^k(x) is evaluated as cos^k(x) sin^{2l-k}(x); whenever both binomials
    are non-zero, 0 <= k <= 2l, so this is exact also at theta = 0 and theta = pi.
    """
    if abs(s) > l or abs(m) > l:
        return mpc(0)
    c = mpmath.cos(theta / 2)
    sn = mpmath.sin(theta / 2)
    total = mpf(0)
    for r in range(0, l - s + 1):
        b = binom(l - s, r) * binom(l + s, r + s - m)
        if b == 0:
            continue
        k = 2 * r + s - m
        assert 0 <= k <= 2 * l
        total += sign_pow(l - r - s) * b * c ** k * sn ** (2 * l - k)
    norm = mpf(2 * l + 1) / (4 * mp.pi) * mpf(
        math.factorial(l + m) * math.factorial(l - m)) / mpf(
        math.factorial(l + s) * math.factorial(l - s))
    return sign_pow(m) * mpmath.sqrt(norm) * total * cis(m * phi)


def wigner_small_d(l, mp_, m, beta):
    """Wigner small d^l_{m'm}(beta), Wikipedia's explicit sum, any l."""
    if abs(mp_) > l or abs(m) > l:
        return mpf(0)
    c = mpmath.cos(beta / 2)
    sn = mpmath.sin(beta / 2)
    root = mpmath.sqrt(mpf(math.factorial(l + mp_) * math.factorial(l - mp_)
                           * math.factorial(l + m) * math.factorial(l - m)))
    total = mpf(0)
    for k in range(max(0, m - mp_), min(l + m, l - mp_) + 1):
        den = (math.factorial(l + m - k) * math.factorial(k)
               * math.factorial(l - k - mp_) * math.factorial(k - m + mp_))
        total += (sign_pow(k - m + mp_) * c ** (2 * l + m - mp_ - 2 * k)
                  * sn ** (2 * k - m + mp_)) / den
    return root * total


def wigner_D(l, mp_, m, alpha, beta, gamma):
    """D^l_{m'm}(alpha, beta, gamma) = e^{-i m' alpha} d^l_{m'm}(beta) e^{-i m gamma}."""
    return cis(-mp_ * alpha) * wigner_small_d(l, mp_, m, beta) * cis(-m * gamma)


def wigner_D_matrix(l, alpha, beta, gamma):
    """(2l+1)x(2l+1) list, rows m' = -l..l, columns m = -l..l."""
    return [[wigner_D(l, a, b, alpha, beta, gamma) for b in range(-l, l + 1)]
            for a in range(-l, l + 1)]


# ---------------------------------------------------------------------------
# Rotations: quaternions, matrices, ZYZ Euler angles (all at current mp precision)
# ---------------------------------------------------------------------------

def quat_mul(a, b):
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


def quat_normalize(q):
    q = [mpf(x) for x in q]
    n = mpmath.sqrt(sum(x * x for x in q))
    assert n > 0, "zero quaternion"
    return tuple(x / n for x in q)


def quat_z(a):
    return (mpmath.cos(a / 2), mpf(0), mpf(0), mpmath.sin(a / 2))


def quat_y(b):
    return (mpmath.cos(b / 2), mpf(0), mpmath.sin(b / 2), mpf(0))


def quat_from_euler(phi, theta, psi):
    """Unit quaternion of R_z(phi) R_y(theta) R_z(psi)."""
    return quat_mul(quat_mul(quat_z(phi), quat_y(theta)), quat_z(psi))


def quat_dist_pm(a, b):
    """min(|a - b|, |a + b|) (max norm): distance between rotations' quaternions."""
    return min(max(abs(x - y) for x, y in zip(a, b)),
               max(abs(x + y) for x, y in zip(a, b)))


def euler_from_quat(q):
    """ZYZ Euler angles (phi, theta, psi) of R(q/|q|), with theta in [0, pi].

    Ra = q0 + i q3 = cos(theta/2) e^{i(phi+psi)/2}, Rb = q2 + i q1 = sin(theta/2) e^{i(psi-phi)/2}.
    If Rb == 0 (theta = 0) only phi+psi is defined and psi := 0; if Ra == 0 (theta = pi)
    only psi-phi is defined and psi := 0.  The result is verified by rebuilding the
    quaternion.
    """
    q = quat_normalize(q)
    q0, q1, q2, q3 = q
    abs_ra = mpmath.sqrt(q0 * q0 + q3 * q3)
    abs_rb = mpmath.sqrt(q1 * q1 + q2 * q2)
    theta = 2 * mpmath.atan2(abs_rb, abs_ra)
    if abs_rb == 0:
        phi, psi = 2 * mpmath.atan2(q3, q0), mpf(0)
    elif abs_ra == 0:
        phi, psi = -2 * mpmath.atan2(q1, q2), mpf(0)
    else:
        sigma = 2 * mpmath.atan2(q3, q0)   # phi + psi
        delta = 2 * mpmath.atan2(q1, q2)   # psi - phi
        phi, psi = (sigma - delta) / 2, (sigma + delta) / 2
    err = quat_dist_pm(quat_from_euler(phi, theta, psi), q)
    assert err < mpf("1e-45"), ("quaternion -> Euler round trip failed", q, err)
    return phi, theta, psi


def rotmat_from_quat(q):
    """Standard (active) rotation matrix of the unit quaternion q/|q|; rows of 3."""
    q0, q1, q2, q3 = quat_normalize(q)
    return [[1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)]]


def quat_from_rotmat(M):
    """Shepperd's method: branch on the largest of (trace, M00, M11, M22), then normalize.

    M may be slightly non-orthonormal (f64 input); the result is the normalized quaternion
    of the chosen branch.  Ties go to the first of (trace, M00, M11, M22).
    """
    M = [[mpf(x) for x in row] for row in M]
    tr = M[0][0] + M[1][1] + M[2][2]
    cand = [tr, M[0][0], M[1][1], M[2][2]]
    i = cand.index(max(cand))
    if i == 0:
        q = (1 + tr, M[2][1] - M[1][2], M[0][2] - M[2][0], M[1][0] - M[0][1])
    elif i == 1:
        q = (M[2][1] - M[1][2], 1 + M[0][0] - M[1][1] - M[2][2],
             M[0][1] + M[1][0], M[0][2] + M[2][0])
    elif i == 2:
        q = (M[0][2] - M[2][0], M[0][1] + M[1][0],
             1 - M[0][0] + M[1][1] - M[2][2], M[1][2] + M[2][1])
    else:
        q = (M[1][0] - M[0][1], M[0][2] + M[2][0], M[1][2] + M[2][1],
             1 - M[0][0] - M[1][1] + M[2][2])
    return quat_normalize(q)


def rot_z(a):
    c, s = mpmath.cos(a), mpmath.sin(a)
    return [[c, -s, mpf(0)], [s, c, mpf(0)], [mpf(0), mpf(0), mpf(1)]]


def rot_y(b):
    c, s = mpmath.cos(b), mpmath.sin(b)
    return [[c, mpf(0), s], [mpf(0), mpf(1), mpf(0)], [-s, mpf(0), c]]


def matmul(A, B):
    n, k, p = len(A), len(B), len(B[0])
    return [[sum((A[i][j] * B[j][c] for j in range(k)), mpf(0)) for c in range(p)]
            for i in range(n)]


def max_abs_diff(A, B):
    fa = [x for row in A for x in row] if isinstance(A[0], (list, tuple)) else list(A)
    fb = [x for row in B for x in row] if isinstance(B[0], (list, tuple)) else list(B)
    return max(abs(x - y) for x, y in zip(fa, fb))


# ---------------------------------------------------------------------------
# The quantities of the project
# ---------------------------------------------------------------------------

def sh2_theta_phi(theta, phi):
    """[2Y2m(theta, phi) for m = -2..2] (Goldberg, s = 2, l = 2)."""
    return [goldberg_sylm(2, 2, m, mpf(theta), mpf(phi)) for m in MS]


def sh2_euler(phi, theta, psi):
    """[2Y2m(F) for m = -2..2], F = R_z(phi) R_y(theta) R_z(psi)."""
    spin = cis(-2 * mpf(psi))
    return [y * spin for y in sh2_theta_phi(theta, phi)]


def sh2_quat(q):
    return sh2_euler(*euler_from_quat(q))


def sh2_matrix(M):
    return sh2_quat(quat_from_rotmat(M))


def d2_euler(phi, theta, psi):
    """5x5 D^2_{m'm}(F), rows m' = -2..2, columns m = -2..2."""
    return wigner_D_matrix(2, mpf(phi), mpf(theta), mpf(psi))


def d2_quat(q):
    return d2_euler(*euler_from_quat(q))


def d2_matrix(M):
    return d2_quat(quat_from_rotmat(M))


# ---------------------------------------------------------------------------
# Input generation (deterministic: only IEEE-exact float operations, the rest in mpmath)
# ---------------------------------------------------------------------------

def rand_quat(rng):
    """Uniform random unit quaternion (rejection in the 4-ball), normalized in float."""
    while True:
        v = [rng.uniform(-1.0, 1.0) for _ in range(4)]
        n2 = sum(x * x for x in v)
        if 1e-4 < n2 <= 1.0:
            n = math.sqrt(n2)
            return tuple(x / n for x in v)


def rand_euler(rng):
    """Haar-random ZYZ Euler angles: phi, psi uniform in [-pi, pi), cos(theta) uniform."""
    phi = rng.uniform(-math.pi, math.pi)
    theta = f64(mpmath.acos(mpf(rng.uniform(-1.0, 1.0))))
    psi = rng.uniform(-math.pi, math.pi)
    return phi, theta, psi


def rand_theta_phi(rng):
    theta = f64(mpmath.acos(mpf(rng.uniform(-1.0, 1.0))))
    phi = rng.uniform(0.0, 2 * math.pi) if rng.random() < 0.5 else rng.uniform(-math.pi, math.pi)
    return theta, phi


def fnormalize(v):
    """Normalize a float 4-vector in float arithmetic (correctly rounded ops only)."""
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def fcos(a):
    return f64(mpmath.cos(mpf(a)))


def fsin(a):
    return f64(mpmath.sin(mpf(a)))


def f64_matrix(M):
    return tuple(f64(x) for row in M for x in row)


def rotmat_f64_from_quat(q):
    """f64-rounded matrix of the exact rotation of the float quaternion q (normalized at mp)."""
    return f64_matrix(rotmat_from_quat(q))


def rotmat_f64_exact_rational(qi):
    """Rotation matrix of a rational quaternion, computed exactly, rounded to f64."""
    q0, q1, q2, q3 = (Fraction(x) for x in qi)
    n = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3
    M = [[n - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
         [2 * (q1 * q2 + q0 * q3), n - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
         [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), n - 2 * (q1 * q1 + q2 * q2)]]
    return tuple(float(x / n) for row in M for x in row)


POLE_THETAS = [0.0, math.pi, 1e-300, math.pi - 1e-16, math.nextafter(math.pi, 0.0)]
HUGE = [1e6, 1e15, -1e15]


def cases_theta_phi(rng):
    rows = [("random", rand_theta_phi(rng)) for _ in range(N_RANDOM)]
    for t in POLE_THETAS:
        for p in [0.0, 0.5, 2.0, -3.0, math.pi]:
            rows.append(("pole", (t, p)))
    for tp in [(-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (-0.0, 1.0), (1.0, -0.0),
               (math.pi, -0.0)]:
        rows.append(("signed_zero", tp))
    for tp in [(5e-324, 1.0), (1e-310, 0.0), (1.0, 5e-324), (2.0, -1e-310),
               (5e-324, 5e-324), (math.pi, 1e-310)]:
        rows.append(("subnormal", tp))
    for h in HUGE:
        rows.append(("huge_angle", (h, 0.5)))
        rows.append(("huge_angle", (1.0, h)))
    rows.append(("huge_angle", (1e15, 1e15)))
    rows.append(("huge_angle", (1e6, -1e15)))
    return rows


def cases_euler(rng):
    rows = [("random", rand_euler(rng)) for _ in range(N_RANDOM)]
    for t in POLE_THETAS:
        for p, s in [(0.0, 0.0), (0.5, -1.2), (2.0, 2.0), (-3.0, 0.25)]:
            rows.append(("pole", (p, t, s)))
    for t in [0.0, math.pi]:
        for p, s in [(0.3, -0.3), (1.0, 0.0), (0.0, 1.0), (2.5, 1.5), (-1.0, -2.0),
                     (math.pi, -math.pi), (math.pi, math.pi)]:
            rows.append(("gimbal", (p, t, s)))
    for e in [(-0.0, -0.0, -0.0), (-0.0, 1.0, -0.0), (0.5, -0.0, -0.0), (-0.0, -0.0, 0.7),
              (-0.0, math.pi, -0.0), (1.0, -0.0, 2.0)]:
        rows.append(("signed_zero", e))
    for e in [(5e-324, 1.0, 0.0), (0.0, 5e-324, 0.0), (1.0, 1e-310, -1.0),
              (1e-310, 2.0, 5e-324), (-5e-324, math.pi, 0.5), (0.3, -1e-310, 0.3)]:
        rows.append(("subnormal", e))
    for h in HUGE:
        rows.append(("huge_angle", (h, 1.0, 0.5)))
        rows.append(("huge_angle", (0.5, h, 0.2)))
        rows.append(("huge_angle", (0.2, 1.0, h)))
    rows.append(("huge_angle", (1e15, 1e15, -1e15)))
    rows.append(("huge_angle", (1e6, -1e15, 1e6)))
    return rows


def unit_grid_integer():
    """All 80 non-zero quaternions with components in {-1, 0, 1}, fixed order."""
    vals = (-1, 0, 1)
    out = []
    for a in vals:
        for b in vals:
            for c in vals:
                for d in vals:
                    if (a, b, c, d) != (0, 0, 0, 0):
                        out.append((a, b, c, d))
    assert len(out) == 80
    return out


def unit_grid_float(qi):
    n = math.sqrt(sum(x * x for x in qi))
    return tuple(float(x) / n for x in qi)


def cases_quat_common(rng):
    """Quaternion cases shared by the quaternion and matrix files (without unit_grid)."""
    rows = [("random", rand_quat(rng)) for _ in range(N_RANDOM)]
    for a in [0.3, 1.0, 2.5, -0.7]:
        rows.append(("pole", (fcos(a), 0.0, 0.0, fsin(a))))
        rows.append(("pole", (0.0, fsin(a), fcos(a), 0.0)))
    for q in [(1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 0.0),
              (0.0, 0.0, 1.0, 0.0)]:
        rows.append(("pole", q))
    pairs = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0), (0.6, 0.8), (0.8, -0.6),
             (-0.28, 0.96)]
    for _ in range(3):
        a = rng.uniform(-math.pi, math.pi)
        pairs.append((fcos(a), fsin(a)))
    for x, y in pairs:
        rows.append(("ra_zero", (0.0, x, y, 0.0)))
    for x, y in pairs:
        rows.append(("rb_zero", (x, 0.0, 0.0, y)))
    for eps in [1e-10, 3e-11, -2e-10, 1e-9]:
        a = rng.uniform(-math.pi, math.pi)
        b = rng.uniform(-math.pi, math.pi)
        rows.append(("ra_tiny", fnormalize((eps * fcos(b), fsin(a), fcos(a), eps * fsin(b)))))
        rows.append(("rb_tiny", fnormalize((fcos(a), eps * fsin(b), eps * fcos(b), fsin(a)))))
    rows.append(("ra_tiny", fnormalize((1e-10, 0.6, 0.8, 0.0))))
    rows.append(("ra_tiny", fnormalize((0.0, 1.0, 0.0, 1e-10))))
    rows.append(("rb_tiny", fnormalize((0.6, 0.0, 1e-10, 0.8))))
    rows.append(("rb_tiny", fnormalize((1.0, 1e-10, 0.0, 0.0))))
    for q in [(1.0, -0.0, 0.0, -0.0), (-0.0, 1.0, -0.0, 0.0), (-0.0, -0.0, 1.0, -0.0),
              (-0.0, 0.0, -0.0, 1.0), (-1.0, -0.0, -0.0, -0.0), (-0.0, -0.0, -0.0, -1.0),
              (0.6, -0.0, -0.0, -0.8), (-0.0, 0.6, -0.8, -0.0), (-0.0, -1.0, -0.0, -0.0)]:
        rows.append(("signed_zero", q))
    for q in [(1.0, 5e-324, 0.0, 0.0), (1.0, 0.0, 1e-310, 0.0), (1.0, 0.0, 0.0, 5e-324),
              (5e-324, 1.0, 0.0, 0.0), (1e-310, 0.0, 1.0, 0.0), (0.0, 1.0, 0.0, 5e-324),
              (0.6, 1e-310, -5e-324, 0.8), (5e-324, 0.6, 0.8, 1e-310),
              (1e-310, 1e-310, 1.0, -1e-310)]:
        rows.append(("subnormal", q))
    return rows


def cases_quaternion(rng):
    rows = cases_quat_common(rng)
    for qi in unit_grid_integer():
        rows.append(("unit_grid", unit_grid_float(qi)))
    for scale in [1e-3, 7.5, 1e5]:
        for _ in range(4):
            q = rand_quat(rng)
            rows.append(("unnormalized", tuple(scale * x for x in q)))
        rows.append(("unnormalized", (scale, 0.0, 0.0, 0.0)))
        rows.append(("unnormalized", (0.0, scale * 0.6, scale * -0.8, 0.0)))
        rows.append(("unnormalized", (scale * 0.6, 0.0, 0.0, scale * 0.8)))
    return rows


def cases_matrix(rng):
    rows = [(cls, rotmat_f64_from_quat(q)) for cls, q in cases_quat_common(rng)
            if cls != "signed_zero" and cls != "subnormal"]
    for qi in unit_grid_integer():
        rows.append(("unit_grid", rotmat_f64_exact_rational(qi)))
    z = -0.0
    for M in [(1.0, z, 0.0, z, 1.0, z, 0.0, z, 1.0),
              (0.0, -1.0, z, 1.0, z, 0.0, z, 0.0, 1.0),
              (1.0, z, z, z, -1.0, z, z, z, -1.0),
              (-1.0, z, 0.0, z, -1.0, 0.0, 0.0, z, 1.0),
              (-1.0, z, z, 0.0, 1.0, z, z, 0.0, -1.0),
              (z, 1.0, z, 1.0, z, z, z, z, -1.0)]:
        rows.append(("signed_zero", M))
    for M in [(1.0, -5e-324, 0.0, 5e-324, 1.0, 0.0, 0.0, 0.0, 1.0),
              (1.0, 0.0, 1e-310, 0.0, 1.0, 0.0, -1e-310, 0.0, 1.0),
              (1.0, 0.0, 0.0, 0.0, 1.0, -2.5e-320, 0.0, 2.5e-320, 1.0),
              (1.0, 0.0, 5e-324, 0.0, 1.0, 0.0, -5e-324, 0.0, 1.0),
              (1.0, 0.0, 0.0, 0.0, -1.0, 5e-324, 0.0, -5e-324, -1.0),
              (-1.0, 1e-310, 0.0, -1e-310, -1.0, 0.0, 0.0, 0.0, 1.0),
              (0.6, -0.8, 1e-310, 0.8, 0.6, 0.0, -1e-310 * 0.6, 0.0, 1.0)]:
        rows.append(("subnormal", M))
    return rows


# ---------------------------------------------------------------------------
# Evaluation with stability check and output formatting
# ---------------------------------------------------------------------------

def flatten_complex(vals):
    out = []
    for z in vals:
        if isinstance(z, (list, tuple)):
            out.extend(flatten_complex(z))
        else:
            z = mpc(z)
            out.extend([z.real, z.imag])
    return out


def evaluate_stable(func, inputs):
    """Evaluate at DPS and at CHECK_DPS; return the DPS reals, verified.

    A component is kept when the two evaluations agree to 1e-30 relative (so all
    OUT_DIGITS printed digits are reliable).  Otherwise it must be rounding noise of a
    zero: below 1e-45 in absolute value at DPS and below 1e-60 at CHECK_DPS; it is then
    written as 0.  Anything else aborts the script.
    """
    with mp.workdps(DPS):
        lo = flatten_complex(func(*inputs))
    with mp.workdps(CHECK_DPS):
        hi = flatten_complex(func(*inputs))
    out = []
    n_snapped = 0
    with mp.workdps(CHECK_DPS):
        for a, b in zip(lo, hi):
            if abs(a - b) <= mpf("1e-30") * abs(b):
                out.append(a)
            else:
                assert abs(a) < mpf("1e-45") and abs(b) < mpf("1e-60"), (
                    "unstable value", func.__name__, inputs, a, b)
                out.append(mpf(0))
                n_snapped += 1
    return out, n_snapped


def fmt_out(x):
    return mpmath.nstr(x, OUT_DIGITS)


def fmt_in(x):
    return repr(float(x))


def write_csv(name, description, in_cols, out_cols, rows, func):
    """rows: list of (class, inputs tuple); func(*inputs) -> complex values."""
    path = os.path.join(DATA_DIR, name)
    snapped = 0
    lines = ["# %s | regenerate: %s | columns: %s" % (
        description, REGEN, ",".join(["class"] + in_cols + out_cols))]
    for cls, inputs in rows:
        assert "," not in cls
        vals, n = evaluate_stable(func, inputs)
        snapped += n
        assert len(vals) == len(out_cols)
        lines.append(",".join([cls] + [fmt_in(x) for x in inputs]
                              + [fmt_out(v) for v in vals]))
    with open(path, "w", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")
    counts = {}
    for cls, _ in rows:
        counts[cls] = counts.get(cls, 0) + 1
    print("wrote %-28s %4d rows  %s  (noise->0: %d)" % (
        "tests/data/" + name, len(rows), counts, snapped))
    return len(rows)


def sh_cols():
    return ["Y_m%d_%s" % (m, p) for m in MS for p in ("re", "im")]


def d_cols():
    return ["D_mp%d_m%d_%s" % (a, b, p) for a in MS for b in MS for p in ("re", "im")]


MATRIX_COLS = ["F%d%d" % (i, j) for i in range(3) for j in range(3)]
QUAT_COLS = ["q0", "q1", "q2", "q3"]
EULER_COLS = ["phi", "theta", "psi"]


def sh_matrix_flat(*m):
    return sh2_matrix([m[0:3], m[3:6], m[6:9]])


def d_matrix_flat(*m):
    return d2_matrix([m[0:3], m[3:6], m[6:9]])


def sh_quat_flat(*q):
    return sh2_quat(q)


def d_quat_flat(*q):
    return d2_quat(q)


# ---------------------------------------------------------------------------
# Self-checks (convention ties); each raises AssertionError on failure
# ---------------------------------------------------------------------------

def mp_rand_quat(rng):
    return quat_normalize(rand_quat(rng))


def check(name, err, tol=TOL):
    ok = err < tol
    print("  [%s] %-66s max err %s" % ("ok" if ok else "FAIL", name, mpmath.nstr(err, 3)))
    assert ok, "self-check failed: " + name
    return err


def self_checks():
    rng = random.Random(SEED + 1000)
    mp.dps = DPS
    print("self-checks at mp.dps = %d (tolerance %s):" % (mp.dps, mpmath.nstr(TOL, 3)))
    sq = mpmath.sqrt(5 / (4 * mp.pi))

    # Goldberg closed forms given in the spec (check of the general implementation).
    err = mpf(0)
    for _ in range(20):
        t, p = mpf(rng.uniform(-4, 4)), mpf(rng.uniform(-4, 4))
        c, s = mpmath.cos(t / 2), mpmath.sin(t / 2)
        err = max(err, abs(goldberg_sylm(2, 2, 2, t, p) - sq * s ** 4 * cis(2 * p)))
        err = max(err, abs(goldberg_sylm(2, 2, -2, t, p) - sq * c ** 4 * cis(-2 * p)))
        err = max(err, abs(goldberg_sylm(2, 2, -1, t, p)
                           + mpmath.sqrt(5 / mp.pi) * s * c ** 3 * cis(-p)))
    check("Goldberg s=2,l=2,m=2,-2,-1 closed forms", err)

    # s = 0: Goldberg == mpmath.spherharm (Condon-Shortley phase), l <= 5.
    err = mpf(0)
    for _ in range(10):
        t, p = mpf(rng.uniform(0, 3.1)), mpf(rng.uniform(-3, 3))
        for l in range(6):
            for m in range(-l, l + 1):
                err = max(err, abs(goldberg_sylm(0, l, m, t, p) - mpmath.spherharm(l, m, t, p)))
    check("Goldberg s=0 == mpmath.spherharm, l <= 5", err)

    # General Goldberg-Wigner relation, l <= 4, all s, m:
    # sY_lm(t, p) e^{-i s psi} == (-1)^s sqrt((2l+1)/4pi) conj(D^l_{m,-s}(p, t, psi))
    err = mpf(0)
    for _ in range(5):
        p, t, s_ = (mpf(rng.uniform(-3, 3)) for _ in range(3))
        for l in range(5):
            f = mpmath.sqrt((2 * l + 1) / (4 * mp.pi))
            for s in range(-l, l + 1):
                for m in range(-l, l + 1):
                    lhs = goldberg_sylm(s, l, m, t, p) * cis(-s * s_)
                    rhs = sign_pow(s) * f * mpmath.conj(wigner_D(l, m, -s, p, t, s_))
                    err = max(err, abs(lhs - rhs))
    check("sY_lm e^{-is psi} == (-1)^s sqrt((2l+1)/4pi) conj D^l_{m,-s}, l<=4", err)

    # Sum rule sum_m |2Y2m|^2 = 5/(4 pi)  (random directions and frames).
    err = mpf(0)
    for _ in range(50):
        y = sh2_quat(mp_rand_quat(rng))
        err = max(err, abs(sum(abs(z) ** 2 for z in y) - 5 / (4 * mp.pi)))
    check("sum_m |2Y2m(F)|^2 == 5/(4 pi)", err)

    # D^l unitary, l = 1..3.
    err = mpf(0)
    for _ in range(10):
        e = euler_from_quat(mp_rand_quat(rng))
        for l in (1, 2, 3):
            D = wigner_D_matrix(l, *e)
            n = 2 * l + 1
            for i in range(n):
                for j in range(n):
                    v = sum(D[i][k] * mpmath.conj(D[j][k]) for k in range(n))
                    err = max(err, abs(v - (1 if i == j else 0)))
    check("D^l D^l^dagger == 1, l = 1,2,3", err)

    # Quaternion <-> matrix <-> Euler consistency.
    err_m = err_v = err_s = mpf(0)
    for _ in range(20):
        phi, theta, psi = (mpf(x) for x in rand_euler(rng))
        q = quat_from_euler(phi, theta, psi)
        R = matmul(matmul(rot_z(phi), rot_y(theta)), rot_z(psi))
        err_m = max(err_m, max_abs_diff(rotmat_from_quat(q), R))
        v = [mpf(rng.uniform(-1, 1)) for _ in range(3)]
        qv = quat_mul(quat_mul(q, (mpf(0), v[0], v[1], v[2])), (q[0], -q[1], -q[2], -q[3]))
        Rv = [sum(R[i][j] * v[j] for j in range(3)) for i in range(3)]
        err_v = max(err_v, max_abs_diff(qv[1:], Rv))
        err_s = max(err_s, quat_dist_pm(quat_from_rotmat(R), q))
        # third column is the direction (sin t cos p, sin t sin p, cos t)
        w = [mpmath.sin(theta) * mpmath.cos(phi), mpmath.sin(theta) * mpmath.sin(phi),
             mpmath.cos(theta)]
        err_m = max(err_m, max_abs_diff([R[i][2] for i in range(3)], w))
    check("R(quat_from_euler) == Rz Ry Rz, third column == direction", err_m)
    check("R(q) v == q v q^-1", err_v)
    check("Shepperd(R(q)) == +-q", err_s)

    # Homomorphism D(R1 R2) == D(R1) D(R2), via quaternions and via matrices, l = 1..3.
    err = mpf(0)
    for _ in range(10):
        q1, q2 = mp_rand_quat(rng), mp_rand_quat(rng)
        e1, e2 = euler_from_quat(q1), euler_from_quat(q2)
        e12 = euler_from_quat(quat_mul(q1, q2))
        e12m = euler_from_quat(quat_from_rotmat(matmul(rotmat_from_quat(q1),
                                                      rotmat_from_quat(q2))))
        for l in (1, 2, 3):
            prod = matmul(wigner_D_matrix(l, *e1), wigner_D_matrix(l, *e2))
            err = max(err, max_abs_diff(wigner_D_matrix(l, *e12), prod))
            err = max(err, max_abs_diff(wigner_D_matrix(l, *e12m), prod))
    check("D(R1 R2) == D(R1) D(R2) (quaternion and matrix products), l=1,2,3", err)

    # 2Y2m(F) == sqrt(5/4pi) conj(D^2_{m,-2}(F)).
    err = mpf(0)
    for _ in range(50):
        q = mp_rand_quat(rng)
        y, D = sh2_quat(q), d2_quat(q)
        for i in range(5):
            err = max(err, abs(y[i] - sq * mpmath.conj(D[i][0])))
    check("2Y2m(F) == sqrt(5/(4pi)) conj(D^2_{m,-2}(F))", err)

    # Spin law 2Y(F R_z(a)) == e^{-2ia} 2Y(F), through the quaternion pipeline.
    err = mpf(0)
    for _ in range(30):
        q = mp_rand_quat(rng)
        a = mpf(rng.uniform(-7, 7))
        y0, y1 = sh2_quat(q), sh2_quat(quat_mul(q, quat_z(a)))
        err = max(err, max(abs(u - cis(-2 * a) * v) for u, v in zip(y1, y0)))
    check("spin law 2Y(F Rz(a)) == e^{-2ia} 2Y(F)", err)

    # Rotation covariance (follows from the tie above and the homomorphism; checked
    # directly): 2Y_m(R F) == sum_m' conj(D^2_{m m'}(R)) 2Y_m'(F).
    err = mpf(0)
    for _ in range(10):
        qr, qf = mp_rand_quat(rng), mp_rand_quat(rng)
        y_rf, y_f, Dr = sh2_quat(quat_mul(qr, qf)), sh2_quat(qf), d2_quat(qr)
        for i in range(5):
            v = sum(mpmath.conj(Dr[i][j]) * y_f[j] for j in range(5))
            err = max(err, abs(y_rf[i] - v))
    check("2Y_m(R F) == sum_m' conj(D^2_{m m'}(R)) 2Y_m'(F)", err)
    print()


def check_rows(label, rows, direct, via_quat):
    """Cross-check every row: direct evaluation vs. the quaternion pipeline."""
    err = mpf(0)
    with mp.workdps(DPS):
        for _, inputs in rows:
            a = flatten_complex(direct(*inputs))
            b = flatten_complex(via_quat(*inputs))
            err = max(err, max(abs(x - y) for x, y in zip(a, b)))
    check(label, err)


def check_tie_rows(label, rows, sh, d):
    """Every row: 2Y2m == sqrt(5/4pi) conj D_{m,-2} and sum |Y|^2 == 5/4pi, D unitary."""
    err = mpf(0)
    with mp.workdps(DPS):
        sq = mpmath.sqrt(5 / (4 * mp.pi))
        for _, inputs in rows:
            y, D = sh(*inputs), d(*inputs)
            err = max(err, max(abs(y[i] - sq * mpmath.conj(D[i][0])) for i in range(5)))
            err = max(err, abs(sum(abs(z) ** 2 for z in y) - 5 / (4 * mp.pi)))
            for i in range(5):
                for j in range(5):
                    v = sum(D[i][k] * mpmath.conj(D[j][k]) for k in range(5))
                    err = max(err, abs(v - (1 if i == j else 0)))
    check(label, err)


# ---------------------------------------------------------------------------

def main():
    mp.dps = DPS
    os.makedirs(DATA_DIR, exist_ok=True)
    self_checks()

    tp_rows = cases_theta_phi(random.Random(SEED))
    eu_rows = cases_euler(random.Random(SEED + 1))
    q_rows = cases_quaternion(random.Random(SEED + 2))
    m_rows = cases_matrix(random.Random(SEED + 3))
    eu_rows_d = cases_euler(random.Random(SEED + 4))
    q_rows_d = cases_quaternion(random.Random(SEED + 5))
    m_rows_d = cases_matrix(random.Random(SEED + 6))

    print("row cross-checks:")
    check_rows("theta,phi rows: Goldberg == frame value of Rz(phi)Ry(theta) via quaternion",
               tp_rows, sh2_theta_phi,
               lambda t, p: sh2_quat(quat_from_euler(mpf(p), mpf(t), mpf(0))))
    check_rows("Euler rows (2Y): direct == via quaternion (gimbal handling)",
               eu_rows, sh2_euler,
               lambda *e: sh2_quat(quat_from_euler(*(mpf(x) for x in e))))
    check_rows("Euler rows (D): direct == via quaternion (gimbal handling)",
               eu_rows_d, d2_euler,
               lambda *e: d2_quat(quat_from_euler(*(mpf(x) for x in e))))
    check_rows("quaternion rows (2Y): direct == via mp rotation matrix + Shepperd",
               q_rows, sh_quat_flat, lambda *q: sh2_matrix(rotmat_from_quat(q)))
    check_rows("quaternion rows (D): direct == via mp rotation matrix + Shepperd",
               q_rows_d, d_quat_flat, lambda *q: d2_matrix(rotmat_from_quat(q)))
    check_tie_rows("Euler rows: tie to D, sum rule, unitarity", eu_rows, sh2_euler, d2_euler)
    check_tie_rows("quaternion rows: tie to D, sum rule, unitarity", q_rows,
                   sh_quat_flat, d_quat_flat)
    check_tie_rows("matrix rows: tie to D, sum rule, unitarity", m_rows,
                   sh_matrix_flat, d_matrix_flat)
    print()

    total = 0
    total += write_csv("sh2_theta_phi.csv",
                       "spin-2 harmonic 2Y2m(theta,phi) (Goldberg) for m=-2..2",
                       ["theta", "phi"], sh_cols(), tp_rows, sh2_theta_phi)
    total += write_csv("sh2_euler.csv",
                       "2Y2m(F)=2Y2m(theta,phi)exp(-2i psi), F=Rz(phi)Ry(theta)Rz(psi), m=-2..2",
                       EULER_COLS, sh_cols(), eu_rows, sh2_euler)
    total += write_csv("sh2_quaternion.csv",
                       "2Y2m(F), F=R(q/|q|) (q scalar first), m=-2..2",
                       QUAT_COLS, sh_cols(), q_rows, sh_quat_flat)
    total += write_csv("sh2_matrix.csv",
                       "2Y2m(F), F given row by row (f64; evaluated via Shepperd quaternion), m=-2..2",
                       MATRIX_COLS, sh_cols(), m_rows, sh_matrix_flat)
    total += write_csv("wigner_d2_euler.csv",
                       "Wigner D^2_{m'm}(phi,theta,psi)=e^{-im'phi}d^2_{m'm}(theta)e^{-im psi}, "
                       "m' rows -2..2 outer, m -2..2 inner",
                       EULER_COLS, d_cols(), eu_rows_d, d2_euler)
    total += write_csv("wigner_d2_quaternion.csv",
                       "Wigner D^2_{m'm}(F), F=R(q/|q|), m' outer, m inner",
                       QUAT_COLS, d_cols(), q_rows_d, d_quat_flat)
    total += write_csv("wigner_d2_matrix.csv",
                       "Wigner D^2_{m'm}(F), F row by row (f64; via Shepperd quaternion), "
                       "m' outer, m inner",
                       MATRIX_COLS, d_cols(), m_rows_d, d_matrix_flat)
    print("total rows: %d" % total)


if __name__ == "__main__":
    sys.exit(main())

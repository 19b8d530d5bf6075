#!/usr/bin/env python3
"""A second oracle derivation, sharing no formula with `oracle.py`, checked against it.

Run from the repository root (part of `.ci/run`; writes nothing):

    python3 tests/reference/oracle2.py

* ₂Y₂ₘ from the spin-raising operator applied twice to the scalar harmonic,
  ₂Y₂ₘ = √((l−2)!/(l+2)!) ð² Y₂ₘ with ð η = −(sin θ)^s (∂θ + (i/sin θ) ∂φ)(sin θ)^(−s) η
  for spin-s η (Newman–Penrose / Goldberg et al. 1967). Y₂ₘ is mpmath's `spherharm`
  (associated Legendre functions, Condon–Shortley phase), the θ derivatives are
  numerical (`mpmath.diff`, nested for the second application), ∂φ = i m on e^{imφ}.
* D² as the matrix exponential of the j = 2 angular-momentum generators,
  D(α, β, γ) = exp(−iα J_z) exp(−iβ J_y) exp(−iγ J_z) (`mpmath.expm`), with
  J_z = diag(m) and ⟨m+1|J₊|m⟩ = √(j(j+1) − m(m+1)), J_y = (J₊ − J₋)/(2i), rows and
  columns m = −2…2.

Both are compared with Goldberg's sum and Wigner's sum of `oracle.py` (at 50 digits,
to 1e-40) on random and hard angles (poles, θ = math.pi, huge angles), and with the
committed 25-digit vectors `tests/data/sh2_euler.csv` and `wigner_d2_euler.csv`
(to 1e-23 absolute) on every 8th row. Exit status 1 (AssertionError) on any failure.
"""

import csv
import math
import os
import random
import sys

import mpmath
from mpmath import mp, mpc, mpf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import oracle as O  # noqa: E402  (only to compare with; no formula is shared)

DPS = 60
TOL = mpf("1e-40")
FILE_TOL = mpf("1e-23")
SEED = 20261218
MS = (-2, -1, 0, 1, 2)


def eth_sh2(m, theta):
    """₂Y₂ₘ(θ, 0) from ð² Y₂ₘ (real θ-part; the φ-dependence is e^{imφ})."""
    def y(t):
        return mpmath.re(mpmath.spherharm(2, m, t, 0))

    def eta1(t):
        # s = 0: ð Y = −(∂θ − m / sin θ) Y   (∂φ → i m, and i · i m = −m)
        return -(mpmath.diff(y, t) - m * y(t) / mpmath.sin(t))

    def g(t):
        return eta1(t) / mpmath.sin(t)

    # s = 1: ð η = −sin θ (∂θ − m / sin θ)(η / sin θ)
    s = mpmath.sin(theta)
    eta2 = -s * (mpmath.diff(g, theta) - m * g(theta) / s)
    return eta2 / mpmath.sqrt(24)       # √((l−s)!/(l+s)!) = √(0!/4!)


def eth_sh2_frame(phi, theta, psi):
    """₂Y₂ₘ(F) = ₂Y₂ₘ(θ, φ) e^{−2iψ}, for m = −2..2 (θ off the poles)."""
    return [eth_sh2(m, theta) * O.cis(m * phi) * O.cis(-2 * psi) for m in MS]


def generators(j=2):
    n = 2 * j + 1
    ms = list(range(-j, j + 1))
    jz = mpmath.matrix(n, n)
    jp = mpmath.matrix(n, n)
    for a, m in enumerate(ms):
        jz[a, a] = m
        if a + 1 < n:
            jp[a + 1, a] = mpmath.sqrt(j * (j + 1) - m * (m + 1))
    jm = jp.T
    jy = (jp - jm) / mpc(0, 2)
    return jz, jy


def expm_d2(alpha, beta, gamma):
    jz, jy = generators()
    i = mpc(0, 1)
    return (mpmath.expm(-i * alpha * jz) * mpmath.expm(-i * beta * jy)
            * mpmath.expm(-i * gamma * jz))


def angles(rng):
    out = [(mpf(rng.uniform(-math.pi, math.pi)), mpf(math.acos(rng.uniform(-1, 1))),
            mpf(rng.uniform(-math.pi, math.pi))) for _ in range(12)]
    out += [(mpf(0.3), mpf(math.pi), mpf(-1.1)), (mpf(1e15), mpf(2.0), mpf(-1e15)),
            (mpf(-0.7), mpf(1e-3), mpf(0.2)), (mpf(2.0), mpf(math.pi - 1e-3), mpf(0.0))]
    return out


def check(name, err, tol):
    ok = err < tol
    print("  [%s] %-64s max err %s" % ("ok" if ok else "FAIL", name, mpmath.nstr(err, 3)))
    assert ok, "oracle2: " + name


def data_rows(name, n_out):
    path = os.path.join(O.DATA_DIR, name)
    with open(path) as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    return [([mpf(float(x)) for x in r[1:4]], [mpf(x) for x in r[4:4 + n_out]]) for r in rows[::8]]


def main():
    mp.dps = DPS
    rng = random.Random(SEED)
    print("oracle2 at mp.dps = %d:" % DPS)
    e_y = e_d = mpf(0)
    for phi, theta, psi in angles(rng):
        y2 = eth_sh2_frame(phi, theta, psi)
        y1 = O.sh2_euler(phi, theta, psi)
        e_y = max(e_y, max(abs(a - b) for a, b in zip(y1, y2)))
        D2 = expm_d2(phi, theta, psi)
        D1 = O.d2_euler(phi, theta, psi)
        e_d = max(e_d, max(abs(D1[a][b] - D2[a, b]) for a in range(5) for b in range(5)))
    check("ð² Y₂ₘ / √24 == Goldberg ₂Y₂ₘ (oracle.py)", e_y, TOL)
    check("exp(−iαJz) exp(−iβJy) exp(−iγJz) == Wigner D² (oracle.py)", e_d, TOL)
    # At the poles ð needs a limit; D² covers them (θ = 0 exactly, and the tie to ₂Y₂ₘ).
    e_p = mpf(0)
    sq = mpmath.sqrt(5 / (4 * mp.pi))
    for phi, theta, psi in [(mpf(0.4), mpf(0), mpf(-0.9)), (mpf(-2), mpf(0), mpf(3))]:
        D2 = expm_d2(phi, theta, psi)
        y1 = O.sh2_euler(phi, theta, psi)
        e_p = max(e_p, max(abs(y1[a] - sq * mpmath.conj(D2[a, 0])) for a in range(5)),
                  max(abs(O.d2_euler(phi, theta, psi)[a][b] - D2[a, b])
                      for a in range(5) for b in range(5)))
    check("θ = 0: expm D² == Wigner D², Goldberg ₂Y₂ₘ == √(5/4π) conj(expm D²_{m,−2})", e_p, TOL)
    e_f = mpf(0)
    for x, want in data_rows("sh2_euler.csv", 10):
        if 1e-6 < x[1] < mp.pi - 1e-6:
            got = O.flatten_complex(eth_sh2_frame(*x))
            e_f = max(e_f, max(abs(a - b) for a, b in zip(got, want)))
    check("ð² Y₂ₘ == tests/data/sh2_euler.csv (every 8th row, off the poles)", e_f, FILE_TOL)
    e_f = mpf(0)
    for x, want in data_rows("wigner_d2_euler.csv", 50):
        D2 = expm_d2(*x)
        got = O.flatten_complex([D2[a, b] for a in range(5) for b in range(5)])
        e_f = max(e_f, max(abs(a - b) for a, b in zip(got, want)))
    check("expm D² == tests/data/wigner_d2_euler.csv (every 8th row)", e_f, FILE_TOL)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Directional derivatives, to 25 digits, of every kernel-table entry, for the gradient checks of
the emitted array-API and Dr.Jit kernels (python/tests/test_emitted.py).

Run from the repository root:

    python3 tests/reference/oracle_derivatives.py

It writes tests/data/derivatives/kernels.csv: per entry of the kernel table, ROWS rows
`entry,x…,v…,d…` of an input point x (the entry's inputs, in the order of its oracle file
tests/data/ENTRY.csv: matrices row by row), a tangent v of the same length and the
directional derivative d = d/dt f(c(t)) at t = 0 of each output, where c is a curve with
c(0) = x and c′(0) = v inside the entry's domain:

  * angles, Stokes vectors s and S2L2 vectors r: the line x + t v;
  * quaternions: c(t) = (q + t v)/|q + t v| with v ⊥ q (so c′(0) = v up to |q| − 1);
  * rotation matrices: c(t) = F expm(t K) with K skew, v = F K;
  * directions ω (direction and frame forms): the line ω + t v with v ⊥ ω; the fields are
    defined at ω/|ω| and the frame kernels' third column is ω itself, so this is the
    derivative along the sphere (the emitted kernels, which assume |ω| = 1, agree with it
    to first order in v ⊥ ω); the perspective field's up vector u moves on a line.

f is evaluated from the definitions, as in oracle_kernels.py (₂Y₂ₘ by Goldberg's sum at the
frame's Euler angles, D² by Wigner's sum, encode/decode by Eq. 8/9, the fields by their
Euler angles and Eq. 33) — not from the generator's programs. d is the central difference
(f(c(h)) − f(c(−h)))/(2h) with h = 1e-20 at 70 digits; the script checks it against h =
1e-25 at 95 digits (agreement to 1e-30 relative to max(1, |d|), else it aborts), so the 25
printed digits are the derivative's. The points are generic: every field at least 0.2 (in
ρ = √(x² + y²)) from its singular set, u at least 0.3 from ±ω. Deterministic: the same
bytes on every run.
"""

import math
import os
import random
import sys

import mpmath
from mpmath import mp, mpf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import oracle as O  # noqa: E402
import oracle_kernels as K  # noqa: E402

SEED = 20261218
ROWS = 6
OUT = os.path.join(O.DATA_DIR, "derivatives", "kernels.csv")
REGEN = "python3 tests/reference/oracle_derivatives.py"
# Working digits: the central difference cancels -log10(h) of them (20 and 25).
DPS, CHECK_DPS = O.DPS + 20, O.CHECK_DPS + 25

SH2_FORMS = ["theta_phi", "euler", "quaternion", "matrix"]
D2_FORMS = ["euler", "quaternion", "matrix"]


def entries():
    """(kernel, form) of every table entry, in the table's order."""
    out = [("sh2", f) for f in SH2_FORMS] + [("wigner_d2", f) for f in D2_FORMS]
    for k in ("encode", "decode"):
        out += [(k, f) for f in K.FRAME_FORMS + K.DIRECTION_FORMS]
    return out + [("frame", f) for f in K.FRAME_KERNEL_FORMS]


def value(kernel, form, x):
    """The entry's outputs at the (mpf) inputs x, in the raw kernel's order."""
    if kernel in ("sh2", "wigner_d2"):
        f = {"sh2": {"theta_phi": O.sh2_theta_phi, "euler": O.sh2_euler,
                     "quaternion": lambda *q: O.sh2_quat(q), "matrix": O.sh_matrix_flat},
             "wigner_d2": {"euler": O.d2_euler, "quaternion": lambda *q: O.d2_quat(q),
                           "matrix": O.d_matrix_flat}}[kernel][form]
        return O.flatten_complex(f(*x))
    v = K.kernel_value(kernel, form, list(x))
    assert all(c is not K.NAN for c in v), (kernel, form, x)
    return v


# ---------------------------------------------------------------------------
# Points and tangents (f64 values; IEEE-exact operations or mpmath, rounded once)
# ---------------------------------------------------------------------------

def rand_vec(rng, n):
    return [rng.uniform(-1.0, 1.0) for _ in range(n)]


def project_off(v, x):
    """v − x (x·v)/(x·x), rounded once per component."""
    xv, xx = mpf(0), mpf(0)
    for a, b in zip(x, v):
        xv += mpf(a) * b
        xx += mpf(a) * a
    return [O.f64(mpf(b) - mpf(a) * xv / xx) for a, b in zip(x, v)]


def generic_dir(rng, form):
    """A unit direction (f64) on the form's hemisphere with ρ ≥ 0.2."""
    while True:
        w = K.to_hemisphere(form, K.rand_dir(rng))
        if math.hypot(w[0], w[1]) >= 0.2:
            return list(w)


def skew(rng):
    a, b, c = rand_vec(rng, 3)
    return [[mpf(0), mpf(-c), mpf(b)], [mpf(c), mpf(0), mpf(-a)], [mpf(-b), mpf(a), mpf(0)]]


def frame_point(rng, form):
    """(x, v, curve) of a frame form's inputs: curve(x, t) is the point at t."""
    if form == "theta_phi":
        x = [rng.uniform(0.2, math.pi - 0.2), rng.uniform(-math.pi, math.pi)]
        return x, rand_vec(rng, 2), None
    if form == "euler":
        x = list(O.rand_euler(rng))
        x[1] = min(max(x[1], 0.2), math.pi - 0.2)
        return x, rand_vec(rng, 3), None
    if form == "quaternion":
        q = list(O.rand_quat(rng))
        v = project_off(rand_vec(rng, 4), q)

        def quat_curve(t):
            p = [mpf(a) + t * b for a, b in zip(q, v)]
            return list(O.quat_normalize(p))
        return q, v, quat_curve
    if form == "matrix":
        F = [[mpf(c) for c in row] for row in O.rotmat_from_quat(O.rand_quat(rng))]
        F = [[mpf(O.f64(c)) for c in row] for row in F]           # the f64 input
        Kx = skew(rng)
        V = O.matmul(F, Kx)
        v = [O.f64(c) for row in V for c in row]

        def matrix_curve(t):
            M = O.matmul(F, mpmath.expm(mpmath.matrix(Kx) * t).tolist())
            return [c for row in M for c in row]
        return [float(c) for row in F for c in row], v, matrix_curve
    if form == "perspective":
        while True:
            w, u = K.rand_dir(rng), K.rand_dir(rng)
            c = K.cross(list(w), list(u))
            if math.sqrt(sum(float(e) ** 2 for e in c)) >= 0.3:
                break
        return list(w) + list(u), project_off(rand_vec(rng, 3), w) + rand_vec(rng, 3), None
    w = generic_dir(rng, form)
    return w, project_off(rand_vec(rng, 3), w), None


def point(rng, kernel, form):
    """(x, v, curve): the entry's inputs, a tangent, and the curve of the frame inputs."""
    x, v, curve = frame_point(rng, form)
    if kernel in ("encode", "decode"):
        n = 4 if kernel == "encode" else 12
        x, v = x + rand_vec(rng, n), v + rand_vec(rng, n)
    return x, v, curve


def at(x, v, curve, nf, t):
    """The inputs at t: the frame inputs on `curve` (else the line), the rest on the line."""
    line = [mpf(a) + t * b for a, b in zip(x, v)]
    return (curve(t) if curve else line[:nf]) + line[nf:]


def derivative(kernel, form, x, v, curve, h):
    nf = len(x) - {"encode": 4, "decode": 12}.get(kernel, 0)
    hi = value(kernel, form, at(x, v, curve, nf, mpf(h)))
    lo = value(kernel, form, at(x, v, curve, nf, -mpf(h)))
    return [(a - b) / (2 * mpf(h)) for a, b in zip(hi, lo)]


def main():
    lines = ["# directional derivatives d = d/dt f(c(t)) at t = 0 along a tangent v of every "
             "kernel-table entry (central differences of the definitions at 70 digits, 25 printed) | "
             "regenerate: %s | columns: entry,x (the entry's inputs, as in tests/data/"
             "ENTRY.csv),v (same length),d (one per output)" % REGEN]
    rng = random.Random(SEED)
    for kernel, form in entries():
        name = "%s_%s" % (kernel, form)
        for _ in range(ROWS):
            x, v, curve = point(rng, kernel, form)
            with mp.workdps(DPS):
                d = derivative(kernel, form, x, v, curve, "1e-20")
            with mp.workdps(CHECK_DPS):
                d2 = derivative(kernel, form, x, v, curve, "1e-25")
                for a, b in zip(d, d2):
                    assert abs(a - b) <= mpf("1e-30") * max(1, abs(b)), (name, x, a, b)
            lines.append(",".join([name] + [O.fmt_in(c) for c in x + v]
                                  + [O.fmt_out(c) for c in d]))
        print("%-28s %d rows" % (name, ROWS))
    with open(OUT, "w", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote tests/data/derivatives/kernels.csv: %d rows" % (len(lines) - 1))


if __name__ == "__main__":
    sys.exit(main())

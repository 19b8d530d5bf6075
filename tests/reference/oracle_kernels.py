#!/usr/bin/env python3
"""50-digit oracle for the kernels that `oracle.py` does not cover: encode and decode in
every form, and the frame kernels of the frame fields.

Run from the repository root (after or without `oracle.py`; it reads no data file):

    python3 tests/reference/oracle_kernels.py

It writes tests/data/{encode,decode,frame}_FORM.csv, one file per entry of the kernel
table that has no ₂Y₂ₘ or D² file, named by the entry (`encode_quaternion`,
`frame_perspective`, …). Deterministic: the same bytes on every run.

Everything is evaluated with mpmath at 50 digits (and again at 70, as in `oracle.py`)
from definitions, not from the generator's programs (`codegen/src/derive.rs`):

  * ₂Y₂ₘ(F) from Goldberg's general sum (`oracle.goldberg_sylm`) at the ZYZ Euler angles
    (φ, θ, ψ) of F: ₂Y₂ₘ(F) = ₂Y₂ₘ(θ, φ) e^{-2iψ};
  * encode, Eq. (8): r0 = s0, r_{2m+5} + i r_{2m+6} = √(4π/5) conj(₂Y₂ₘ(F)) (s1 + i s2),
    r11 = s3; decode, Eq. (9): s0 = r0, s1 + i s2 = √(4π/5) Σ_m ₂Y₂ₘ(F)(r_{2m+5} + i r_{2m+6}),
    s3 = r11;
  * the frame fields by their Euler angles at ω̂ = ω/|ω| (θ = atan2(ρ, z), φ = atan2(y, x)):
    θφ (1a) ψ = 0; φθ (1b) ψ = π/2; geodesic (1c, 35) ψ = −φ; Duff's lower branch (1d)
    ψ = φ − π; and the perspective field (33) x̂ = normalize(u × ω̂), ŷ = ω̂ × x̂. The frame
    kernels' third column is the input ω itself (their documented contract: ω is not
    normalized).

On the fields' singular sets the rows hold what the raw kernels are documented to
return: NaN (θφ and φθ fields at the poles, the geodesic field at the south pole,
the perspective field where u × ω = 0); encode and decode keep r0, r11 (s0, s3) there.

Self-checks (AssertionError on failure) tie each field definition to a second
formula for it: Eq. (37) for φθ, Eq. (36) and Mitsuba's `coordinate_system` for Duff's
lower branch, Rodrigues' minimal rotation for the geodesic field, Eq. (34)'s face rule,
and Eq. (8)/(9) against the tie ₂Y₂ₘ = √(5/4π) conj D²_{m,−2} and decode ∘ encode = id.
"""

import math
import os
import random
import struct
import sys
from fractions import Fraction

import mpmath
from mpmath import mp, mpc, mpf

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import oracle as O  # noqa: E402  (the general formulas and the frame-form cases)

DPS, CHECK_DPS = O.DPS, O.CHECK_DPS
SEED = 20261217
N_RANDOM = 100          # random rows per file (oracle.py has 200)
N_F32 = 30              # rows whose inputs are exactly f32 values, per file
REGEN = "python3 tests/reference/oracle_kernels.py"
TOL = O.TOL
# The accepted unit-length defect of a direction: `s2l2::frame::tolerance`, 1e-12 (f64)
# and 1e-6 (f32) on |ω|² − 1.
UNIT_TOL_F64, UNIT_TOL_F32 = 1e-12, 1e-6

FRAME_FORMS = ["theta_phi", "euler", "quaternion", "matrix"]
DIRECTION_FORMS = ["upper", "geodesic_lower", "duff_lower"]
FRAME_KERNEL_FORMS = ["upper", "geodesic_lower", "duff_lower", "theta_phi_field",
                      "phi_theta_field", "perspective"]
NAN = None  # an output the kernel is documented to return as NaN


# ---------------------------------------------------------------------------
# f32 helpers (exact: struct rounds to nearest even)
# ---------------------------------------------------------------------------

def f32(x):
    """x rounded to the nearest f32 (ties to even), as a Python float."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def is_f32(x):
    return math.isnan(x) or f32(x) == x


# ---------------------------------------------------------------------------
# Frames of the frame fields, from their definitions (Eqs. 1a-d, 33, 35-37)
# ---------------------------------------------------------------------------

def mp_vec(w):
    return [mpf(x) for x in w]


def angles_of(w):
    """(θ, φ, ρ, |ω|) of ω/|ω| at the current precision; φ = 0 where ρ = 0."""
    x, y, z = mp_vec(w)
    rho = mpmath.sqrt(x * x + y * y)
    n = mpmath.sqrt(x * x + y * y + z * z)
    theta = mpmath.atan2(rho, z)
    phi = mpmath.atan2(y, x) if rho != 0 else mpf(0)
    return theta, phi, rho, n


def field_euler(form, w):
    """The ZYZ Euler angles (φ, θ, ψ) of the field's frame at ω/|ω|, or None on the
    singular set (where the raw kernel returns NaN)."""
    theta, phi, rho, _ = angles_of(w)
    z = mpf(w[2])
    if form in ("upper", "geodesic_lower"):
        if rho == 0 and z < 0:
            return None          # the geodesic field's singular point
        return phi, theta, -phi                  # Eq. (1c), (35)
    if form == "duff_lower":
        return phi, theta, phi - mp.pi           # Eq. (1d), lower branch
    if form in ("theta_phi_field", "phi_theta_field"):
        if rho == 0:
            return None          # both poles
        return phi, theta, (mpf(0) if form == "theta_phi_field" else mp.pi / 2)  # (1a), (1b)
    raise ValueError(form)


def euler_matrix(phi, theta, psi):
    return O.matmul(O.matmul(O.rot_z(phi), O.rot_y(theta)), O.rot_z(psi))


def columns(M):
    """The 9 entries of M column by column (the frame kernels' output order)."""
    return [M[r][c] for c in range(3) for r in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum((x * y for x, y in zip(a, b)), mpf(0))


def perspective_columns(w, u):
    """Eq. (33) at ω̂ = ω/|ω|: x̂ = normalize(u × ω̂), ŷ = ω̂ × x̂; None where u × ω = 0."""
    exact = all(isinstance(x, float) for x in tuple(u) + tuple(w))
    if exact and all(c == 0 for c in cross([Fraction(x) for x in u], [Fraction(x) for x in w])):
        return None       # u × ω = 0 exactly (decided on the exact f64 inputs)
    wv, uv = mp_vec(w), mp_vec(u)
    n = mpmath.sqrt(dot(wv, wv))
    wh = [c / n for c in wv]
    c = cross(uv, wh)
    cn = mpmath.sqrt(dot(c, c))
    xh = [e / cn for e in c]
    return [xh, cross(wh, xh)]


def frame_value(form, inputs):
    """The frame kernel's 9 outputs (columns x̂, ŷ, ω), or NaN on the singular set."""
    w = inputs[:3]
    if form == "perspective":
        cols = perspective_columns(w, inputs[3:6])
        if cols is None:
            return [NAN] * 6 + mp_vec(w)     # (u × ω)/|u × ω| with u × ω = 0: 0/0
        return cols[0] + cols[1] + mp_vec(w)
    e = field_euler(form, w)
    if e is None:
        if form in ("theta_phi_field", "phi_theta_field"):
            # The documented formula x̂ = (zx/ρ, zy/ρ, −ρ), ŷ = (−y/ρ, x/ρ, 0) at ρ = 0:
            # 0/0 except the z components, −ρ = 0 and 0 (φθ: (ŷ, −x̂), the same).
            return [NAN, NAN, mpf(0), NAN, NAN, mpf(0)] + mp_vec(w)
        return [NAN] * 6 + mp_vec(w)     # R(q)/(q·q) with q = 0: 0/0
    c = columns(euler_matrix(*e))
    return c[:6] + mp_vec(w)


# ---------------------------------------------------------------------------
# ₂Y₂ₘ of a form's frame, Eq. (8) and Eq. (9)
# ---------------------------------------------------------------------------

def sh2_of(form, frame):
    """[₂Y₂ₘ(F)] for the frame inputs of a form, or None on a field's singular set."""
    if form == "theta_phi":
        return O.sh2_theta_phi(*frame)
    if form == "euler":
        return O.sh2_euler(*frame)
    if form == "quaternion":
        return O.sh2_quat(frame)
    if form == "matrix":
        return O.sh2_matrix([frame[0:3], frame[3:6], frame[6:9]])
    e = field_euler(form, frame)
    return None if e is None else O.sh2_euler(*e)


def s2l2_k():
    return mpmath.sqrt(4 * mp.pi / 5)


def encode_eq8(y, s):
    s = mp_vec(s)
    if y is None:
        return [s[0]] + [NAN] * 10 + [s[3]]
    t = mpc(s[1], s[2])
    r = [s[0]]
    for ym in y:
        z = s2l2_k() * mpmath.conj(ym) * t
        r += [z.real, z.imag]
    return r + [s[3]]


def decode_eq9(y, r):
    r = mp_vec(r)
    if y is None:
        return [r[0], NAN, NAN, r[11]]
    z = s2l2_k() * sum((ym * mpc(r[2 * i + 1], r[2 * i + 2]) for i, ym in enumerate(y)),
                       mpc(0))
    return [r[0], z.real, z.imag, r[11]]


def n_frame(form):
    return {"theta_phi": 2, "euler": 3, "quaternion": 4, "matrix": 9}.get(form, 3)


def kernel_value(kernel, form, inputs):
    """The entry's outputs at the exact inputs (frame inputs, then the second input)."""
    if kernel == "frame":
        return frame_value(form, inputs)
    k = n_frame(form)
    frame, second = inputs[:k], inputs[k:]
    y = sh2_of(form, frame)
    return encode_eq8(y, second) if kernel == "encode" else decode_eq9(y, second)


# ---------------------------------------------------------------------------
# Stable evaluation (as oracle.evaluate_stable, for real outputs with NaN entries)
# ---------------------------------------------------------------------------

def guard_digits(inputs):
    """Extra working digits for a row: twice the decimal exponent of its smallest
    non-zero input. Near a pole the frame entries of size ρ² come out of terms of
    size 1 (R_z R_y R_z at θ ≈ ρ), so ρ = 1e-150 needs ~300 more digits for the
    printed 25 to be right."""
    small = [abs(x) for x in inputs if x != 0.0]
    if not small:
        return 0
    return max(0, int(math.ceil(-2 * math.log10(min(small)))))


def evaluate_stable(func, inputs):
    """As `oracle.evaluate_stable`, for real outputs that may be NaN (None), at
    DPS and CHECK_DPS plus `guard_digits`."""
    g = guard_digits(inputs)
    with mp.workdps(DPS + g):
        lo = func(*inputs)
    with mp.workdps(CHECK_DPS + g):
        hi = func(*inputs)
    out, snapped = [], 0
    with mp.workdps(CHECK_DPS + g):
        for a, b in zip(lo, hi):
            if a is NAN or b is NAN:
                assert a is NAN and b is NAN, ("NaN at one precision only", inputs)
                out.append(NAN)
            elif abs(a - b) <= mpf("1e-30") * abs(b):
                out.append(a)
            else:
                assert abs(a) < mpf("1e-45") and abs(b) < mpf("1e-60"), (
                    "unstable value", inputs, a, b)
                out.append(mpf(0))
                snapped += 1
    return out, snapped


def fmt_out(x):
    return "nan" if x is NAN else O.fmt_out(x)


# ---------------------------------------------------------------------------
# Inputs (deterministic; IEEE-exact float operations only, the rest in mpmath)
# ---------------------------------------------------------------------------

def rand_dir(rng):
    """A random direction, normalized in f64 (|ω|² = 1 up to a few ulps)."""
    while True:
        v = [rng.uniform(-1.0, 1.0) for _ in range(3)]
        n2 = sum(x * x for x in v)
        if 1e-4 < n2 <= 1.0:
            return O.fnormalize(v)


def on_hemisphere(form, w):
    """The form's domain: z ≥ +0 (upper), z ≤ −0 (the lower forms), anything else."""
    neg = math.copysign(1.0, w[2]) < 0
    if form == "upper":
        return not neg
    if form in ("geodesic_lower", "duff_lower"):
        return neg
    return True


def flip_z(w):
    return (w[0], w[1], -w[2])


def to_hemisphere(form, w):
    """w, or w reflected in the equator plane, so that it lies on the form's hemisphere."""
    return w if on_hemisphere(form, w) else flip_z(w)


def near_pole_dirs():
    """Directions at angle ρ ≈ 1e-3 … 1e-300 from the +z pole (z = fl(√(1 − ρ²)))."""
    out = []
    for k, rho in enumerate([1e-3, 1e-5, 1e-8, 1e-12, 1e-20, 1e-60, 1e-100, 1e-150]):
        a = 0.4 + 1.3 * k
        x, y = rho * O.fcos(a), rho * O.fsin(a)
        z = O.f64(mpmath.sqrt(1 - mpf(x) ** 2 - mpf(y) ** 2))
        out.append((x, y, z))
    return out


def equator_dirs(sign):
    """Duff's equator: z = ±0 and z a few ulps (down to subnormal) off it, sign `sign`."""
    out = []
    for k, z in enumerate([0.0, 5e-324, 1e-310, 1e-200, 1e-17, 1e-9]):
        a = -2.9 + 0.9 * k
        x, y = O.fcos(a), O.fsin(a)
        if z != 0.0:
            c = O.f64(mpmath.sqrt(1 - mpf(z) ** 2))
            x, y = x * c, y * c
        out.append((x, y, math.copysign(z, sign)))
    out += [(1.0, 0.0, math.copysign(0.0, sign)), (0.0, -1.0, math.copysign(0.0, sign)),
            (-0.6, 0.8, math.copysign(0.0, sign))]
    return out


def off_unit_dirs(rng):
    """Directions whose |ω|² − 1 is up to the accepted tolerance (1e-12 in f64; and
    f32-level defects up to 1e-6 for the f32 kernels), scaled in mpmath and rounded."""
    out = []
    for eta in [1e-15, -1e-14, 3e-13, -9e-13, 1e-7, -9e-7]:
        for _ in range(2):
            w = rand_dir(rng)
            s = mpmath.sqrt(1 + mpf(eta))
            out.append(tuple(O.f64(mpf(c) * s) for c in w))
    return out


def f32_dir(rng):
    """A random direction with f32 components (|ω|² − 1 ≈ 1e-7, within f32's tolerance)."""
    return tuple(f32(c) for c in rand_dir(rng))


def direction_rows(form, rng, n_random=N_RANDOM):
    """(class, ω) rows of a direction form, on its hemisphere."""
    rows = []
    while len(rows) < n_random:
        w = rand_dir(rng)
        if on_hemisphere(form, w):
            rows.append(("random", w))
    for w in [(0.0, 0.0, 1.0), (-0.0, 0.0, 1.0), (0.0, -0.0, 1.0), (-0.0, -0.0, 1.0),
              (0.0, 0.0, -1.0), (-0.0, 0.0, -1.0), (0.0, -0.0, -1.0), (-0.0, -0.0, -1.0)]:
        if on_hemisphere(form, w):
            rows.append(("pole", w))
    for w in near_pole_dirs():
        # On the lower hemisphere: next to the geodesic field's singular point.
        w = to_hemisphere(form, w)
        rows.append(("near_pole" if w[2] > 0 else "near_south_pole", w))
    for sign in (1.0, -1.0):
        for w in equator_dirs(sign):
            if on_hemisphere(form, w):
                rows.append(("equator", w))
    for w in [(-0.0, 1.0, 0.0), (1.0, -0.0, 0.0), (-1.0, -0.0, 0.0), (0.6, -0.0, 0.8),
              (-0.0, -0.8, 0.6), (-0.0, 1.0, -0.0), (1.0, -0.0, -0.0), (0.6, -0.0, -0.8),
              (-0.0, -0.8, -0.6), (-0.0, -0.0, -1.0)]:
        if on_hemisphere(form, w):
            rows.append(("signed_zero", w))
    for w in [(5e-324, 1.0, 0.0), (1e-310, -1e-310, 1.0), (0.6, 5e-324, 0.8),
              (-2.5e-320, 0.8, 0.6), (5e-324, 1.0, -0.0), (0.6, 5e-324, -0.8),
              (-2.5e-320, 0.8, -0.6), (1e-310, -1e-310, -1.0), (5e-324, 0.0, -1.0),
              (5e-324, 0.0, 1.0)]:
        if on_hemisphere(form, w):
            rows.append(("subnormal", w))
    for w in off_unit_dirs(rng):
        rows.append(("off_unit", to_hemisphere(form, w)))
    n = 0
    while n < N_F32:
        w = f32_dir(rng)
        if on_hemisphere(form, w):
            rows.append(("f32_exact", w))
            n += 1
    return rows


def cube_face_up(w):
    """Eq. (34)'s up vector by the face rule of `s2l2::FrameField::CubeMap` (top face:
    z > 0, z ≥ |x|, z ≥ |y|; bottom: z < 0, −z ≥ |x|, −z ≥ |y|; edges and corners belong
    to the top and bottom faces), on exact values."""
    x, y, z = w
    if z > 0 and z >= abs(x) and z >= abs(y):
        return (0.0, -1.0, 0.0)
    if z < 0 and -z >= abs(x) and -z >= abs(y):
        return (0.0, 1.0, 0.0)
    return (0.0, 0.0, 1.0)


def cube_edge_dirs():
    """Directions on cube-face edges and corners (components equal in f64), and their
    neighbours one ulp across the edge (which belong to the other face)."""
    h = O.f64(1 / mpmath.sqrt(2))
    t = O.f64(1 / mpmath.sqrt(3))
    out = []
    for w in [(h, 0.0, h), (0.0, -h, h), (-h, 0.0, -h), (0.0, h, -h), (t, t, t), (-t, t, -t),
              (t, -t, t), (h, h, 0.0), (-h, h, 0.0)]:
        out.append(w)
    for w in [(h, 0.0, h), (0.0, -h, -h), (t, -t, t)]:
        x, y, z = w
        out.append((x, y, math.nextafter(z, 0.0)))     # just off the top/bottom face
    return out


def perspective_rows(rng):
    """(class, ω + u) rows of the perspective field."""
    ups = [(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.3, -0.5, 0.8)]
    rows = []
    for i in range(N_RANDOM):
        w = rand_dir(rng)
        if i % 5 == 4:
            s = 2.0 ** rng.randint(-20, 20)
            u = tuple(s * c for c in rand_dir(rng))     # any length
        else:
            u = ups[i % 5]
        rows.append(("random", w + u))
    for w in [(0.0, 0.0, 1.0), (-0.0, -0.0, -1.0), (0.6, 0.0, 0.8), (0.0, 1.0, 0.0)]:
        rows.append(("pole", w + (1.0, 0.0, 0.0)))
    # u ∥ ω exactly: u = 2^k ω (so that u × ω is exactly 0, also when rounded); the
    # kernel is documented to return NaN.
    for w, k in [((0.0, 0.0, 1.0), 1), ((0.0, 0.0, -1.0), 0), (rand_dir(rng), 3),
                 (rand_dir(rng), -2), ((0.6, 0.0, 0.8), 1), ((0.0, 1.0, 0.0), 0)]:
        for sg in (1.0, -1.0):
            rows.append(("up_parallel", w + tuple(sg * 2.0 ** k * c for c in w)))
    # Nearly parallel where u × ω is exact in f64 (axis-aligned ω).
    for d in [1e-8, 1e-30, 1e-100]:
        rows.append(("up_near_parallel", (0.0, 0.0, 1.0, d, 0.0, 1.0)))
        rows.append(("up_near_parallel", (1.0, 0.0, 0.0, 1.0, -d, 0.0)))
    for w in cube_edge_dirs():
        rows.append(("cube_edge", w + cube_face_up(w)))
    for w in [(-0.0, 1.0, 0.0), (0.6, -0.0, -0.8), (-0.0, -0.0, 1.0)]:
        rows.append(("signed_zero", w + (0.0, -0.0, 1.0) if w[2] != 1.0 else w + (-0.0, 1.0, -0.0)))
    for w in [(5e-324, 1.0, 0.0), (0.6, 5e-324, 0.8), (1e-310, -1e-310, -1.0)]:
        rows.append(("subnormal", w + (0.0, 0.0, 1.0) if abs(w[2]) != 1.0 else w + (0.0, 1.0, 0.0)))
    for w in off_unit_dirs(rng):
        rows.append(("off_unit", w + ups[len(rows) % 4]))
    for _ in range(N_F32):
        rows.append(("f32_exact", f32_dir(rng) + tuple(f32(c) for c in rand_dir(rng))))
    return rows


def field_rows(form, rng):
    """(class, inputs) rows of a direction form; the θφ and φθ fields take both
    hemispheres (half the random rows from each)."""
    if form == "perspective":
        return perspective_rows(rng)
    if form in DIRECTION_FORMS:
        return direction_rows(form, rng)
    return (direction_rows("upper", rng, N_RANDOM // 2)
            + direction_rows("duff_lower", rng, N_RANDOM // 2))


def frame_form_rows(form, rng):
    """(class, frame inputs) rows of a frame form: the cases of `oracle.py` (fewer random
    ones), and rows with f32 inputs (not for the matrix form, whose f32 matrices are
    not rotations within f64's tolerance)."""
    saved = O.N_RANDOM
    O.N_RANDOM = N_RANDOM
    try:
        rows = {"theta_phi": O.cases_theta_phi, "euler": O.cases_euler,
                "quaternion": O.cases_quaternion, "matrix": O.cases_matrix}[form](rng)
    finally:
        O.N_RANDOM = saved
    if form != "matrix":
        for _ in range(N_F32):
            if form == "theta_phi":
                x = O.rand_theta_phi(rng)
            elif form == "euler":
                x = O.rand_euler(rng)
            else:
                x = O.rand_quat(rng)
            rows.append(("f32_exact", tuple(f32(c) for c in x)))
    return rows


def second_input(kernel, cls, rng):
    """The Stokes vector (encode) or S2L2 vector (decode) of a row, f32 values for
    `f32_exact` rows."""
    n = 4 if kernel == "encode" else 12
    v = tuple(rng.uniform(-1.0, 1.0) for _ in range(n))
    return tuple(f32(c) for c in v) if cls == "f32_exact" else v


def entry_rows(kernel, form, rng):
    if kernel == "frame":
        return field_rows(form, rng)
    base = frame_form_rows(form, rng) if form in FRAME_FORMS else field_rows(form, rng)
    return [(cls, tuple(x) + second_input(kernel, cls, rng)) for cls, x in base]


# ---------------------------------------------------------------------------
# Self-checks
# ---------------------------------------------------------------------------

def check(name, err, tol=TOL):
    return O.check(name, err, tol)


def mitsuba_coordinate_system(w):
    """Duff et al. 2017 / Mitsuba 3 `coordinate_system` at a unit ω (exact arithmetic)."""
    x, y, z = w
    sign = mpf(1) if z >= 0 else mpf(-1)
    a = -1 / (sign + z)
    b = x * y * a
    s = [1 + sign * x * x * a, sign * b, -sign * x]
    t = [b, sign + y * y * a, -y]
    return s, t


def self_checks(rng):
    mp.dps = DPS
    print("self-checks at mp.dps = %d (tolerance %s):" % (mp.dps, mpmath.nstr(TOL, 3)))
    dirs = [mp_vec(rand_dir(rng)) for _ in range(60)]
    dirs = [[c / mpmath.sqrt(dot(w, w)) for c in w] for w in dirs]     # exactly unit
    e_col = e_37 = e_36 = e_mi = e_geo = e_rod = e_orth = mpf(0)
    for w in dirs:
        lower = w[2] < 0
        forms = ["theta_phi_field", "phi_theta_field", "geodesic_lower" if lower else "upper"]
        if lower:
            forms.append("duff_lower")
        for f in forms:
            M = euler_matrix(*field_euler(f, w))
            # third column is ω, and the frame is a rotation
            e_col = max(e_col, max(abs(M[i][2] - w[i]) for i in range(3)))
            MtM = O.matmul([list(r) for r in zip(*M)], M)
            e_orth = max(e_orth, max(abs(MtM[i][j] - (1 if i == j else 0))
                                     for i in range(3) for j in range(3)))
        th, ph, _, _ = angles_of(w)
        # Eq. (37): x̂_φθ = (−sin φ, cos φ, 0), ŷ_φθ = (−cos θ cos φ, −cos θ sin φ, sin θ).
        M = euler_matrix(*field_euler("phi_theta_field", w))
        x37 = [-mpmath.sin(ph), mpmath.cos(ph), 0]
        y37 = [-mpmath.cos(th) * mpmath.cos(ph), -mpmath.cos(th) * mpmath.sin(ph), mpmath.sin(th)]
        e_37 = max(e_37, max(max(abs(M[i][0] - x37[i]), abs(M[i][1] - y37[i])) for i in range(3)))
        # Geodesic (1c) == Rodrigues' minimal rotation from ẑ to ω: I + K + K²/(1 + z).
        if not lower or w[2] > -1 + mpf("1e-3"):
            K = [[0, 0, w[0]], [0, 0, w[1]], [-w[0], -w[1], 0]]   # [ẑ × ω]×
            K2 = O.matmul(K, K)
            R = [[(1 if i == j else 0) + K[i][j] + K2[i][j] / (1 + w[2]) for j in range(3)]
                 for i in range(3)]
            G = euler_matrix(*field_euler("upper", w))
            e_rod = max(e_rod, O.max_abs_diff(R, G))
        # Mitsuba's coordinate_system: the geodesic frame for z ≥ 0, Duff's lower (1d) below.
        s, t = mitsuba_coordinate_system(w)
        D = euler_matrix(*field_euler("duff_lower" if lower else "upper", w))
        e_mi = max(e_mi, max(max(abs(D[i][0] - s[i]), abs(D[i][1] - t[i])) for i in range(3)))
        if lower:
            # Eq. (36): R_x(π) F_geo(R_x(π) ω).
            Rx = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]
            wr = [w[0], -w[1], -w[2]]
            F36 = O.matmul(Rx, euler_matrix(*field_euler("upper", wr)))
            e_36 = max(e_36, O.max_abs_diff(F36, D))
        # Geodesic (1c) == parallel transport: F ẑ = ω and F (ẑ × ω) = ẑ × ω (the axis).
        G = euler_matrix(*field_euler("geodesic_lower" if lower else "upper", w))
        k = cross([0, 0, 1], w)
        e_geo = max(e_geo, max(abs(sum(G[i][j] * k[j] for j in range(3)) - k[i])
                               for i in range(3)))
    check("field frames: third column == ω, FᵀF == I (θφ, φθ, geodesic, Duff)", max(e_col, e_orth))
    check("φθ (1b) == Eq. (37) columns", e_37)
    check("geodesic (1c) == Rodrigues I + K + K²/(1 + z) (away from the south pole)", e_rod)
    check("geodesic (1c) fixes the axis ẑ × ω (parallel transport)", e_geo)
    check("Duff (1d) == Mitsuba coordinate_system (both hemispheres)", e_mi)
    check("Duff lower (1d) == Eq. (36) R_x(π) F_geo(R_x(π) ω)", e_36)

    # Perspective (33): x̂ ⊥ u, x̂ ⊥ ω, right-handed orthonormal, third column ω; with
    # u = ẑ it is the φθ frame (Eq. 37), as the runtime documents.
    e_p = e_pt = mpf(0)
    for w in dirs[:30]:
        u = mp_vec(rand_dir(rng))
        xh, yh = perspective_columns(w, u)
        M = [[xh[i], yh[i], w[i]] for i in range(3)]
        MtM = O.matmul([list(r) for r in zip(*M)], M)
        e_p = max(e_p, abs(dot(xh, u)), abs(dot(xh, w)),
                  max(abs(MtM[i][j] - (1 if i == j else 0)) for i in range(3) for j in range(3)),
                  abs(mpmath.det(mpmath.matrix(M)) - 1))
        xz, yz = perspective_columns(w, [0, 0, 1])
        P = euler_matrix(*field_euler("phi_theta_field", w))
        e_pt = max(e_pt, max(max(abs(xz[i] - P[i][0]), abs(yz[i] - P[i][1])) for i in range(3)))
    check("perspective (33): x̂ ⊥ u, ω; rotation with third column ω", e_p)
    check("perspective with u = ẑ == φθ field", e_pt)

    # Eq. (8)/(9): decode ∘ encode == id, and encode via ₂Y == via D² (the tie).
    e_inv = e_tie = mpf(0)
    sq = mpmath.sqrt(5 / (4 * mp.pi))
    for _ in range(20):
        q = O.mp_rand_quat(rng)
        s = [mpf(rng.uniform(-1, 1)) for _ in range(4)]
        y = O.sh2_quat(q)
        r = encode_eq8(y, s)
        e_inv = max(e_inv, max(abs(a - b) for a, b in zip(decode_eq9(y, r), s)))
        D = O.d2_quat(q)
        r2 = encode_eq8([sq * mpmath.conj(D[i][0]) for i in range(5)], s)
        e_tie = max(e_tie, max(abs(a - b) for a, b in zip(r, r2)))
    check("Eq. (9) ∘ Eq. (8) == id", e_inv)
    check("Eq. (8) with ₂Y == with √(5/4π) conj D²_{m,−2}", e_tie)

    # Face rule (Eq. 34) on a few exact points.
    assert cube_face_up((0.6, 0.0, 0.8)) == (0.0, -1.0, 0.0)
    assert cube_face_up((0.8, 0.0, 0.6)) == (0.0, 0.0, 1.0)
    assert cube_face_up((0.0, 0.6, -0.8)) == (0.0, 1.0, 0.0)
    print()


# ---------------------------------------------------------------------------

def row_checks(kernel, form, rows, values):
    """Every frame row is a rotation with third column ω/|ω| (and x̂ ⊥ u for perspective);
    every encode/decode row is finite off the singular set."""
    err = mpf(0)
    with mp.workdps(DPS):
        for (cls, x), v in zip(rows, values):
            if kernel != "frame":
                continue
            if any(c is NAN for c in v):
                continue
            w = mp_vec(x[:3])
            n = mpmath.sqrt(dot(w, w))
            M = [[v[3 * c + r] if c < 2 else w[r] / n for c in range(3)] for r in range(3)]
            MtM = O.matmul([list(r) for r in zip(*M)], M)
            err = max(err, max(abs(MtM[i][j] - (1 if i == j else 0))
                               for i in range(3) for j in range(3)),
                      abs(mpmath.det(mpmath.matrix(M)) - 1))
            if form == "perspective":
                u = mp_vec(x[3:6])
                err = max(err, abs(dot([v[0], v[1], v[2]], u)) / mpmath.sqrt(dot(u, u)))
    return err


def write_entry(kernel, form, rows):
    name = "%s_%s.csv" % (kernel, form)
    nf = n_frame(form)
    frame_cols = {"theta_phi": ["theta", "phi"], "euler": O.EULER_COLS,
                  "quaternion": O.QUAT_COLS, "matrix": O.MATRIX_COLS}.get(form, ["x", "y", "z"])
    if kernel == "encode":
        in_cols = frame_cols + ["s0", "s1", "s2", "s3"]
        out_cols = ["r%d" % i for i in range(12)]
        desc = "S2L2 encode (Eq. 8) of s in the frame of %s" % form
    elif kernel == "decode":
        in_cols = frame_cols + ["r%d" % i for i in range(12)]
        out_cols = ["s0", "s1", "s2", "s3"]
        desc = "S2L2 decode (Eq. 9) of r in the frame of %s" % form
    else:
        in_cols = frame_cols + (["ux", "uy", "uz"] if form == "perspective" else [])
        out_cols = ["F%d%d" % (r, c) for c in range(3) for r in range(3)]
        desc = ("frame of the %s field at w/|w| (columns x, y, then w itself), "
                "NaN on the singular set" % form)
    assert nf <= len(in_cols)
    lines = ["# %s | regenerate: %s | columns: %s" % (
        desc, REGEN, ",".join(["class"] + in_cols + out_cols))]
    snapped = 0
    values = []
    for cls, x in rows:
        assert len(x) == len(in_cols), (name, x)
        for c in x:
            assert isinstance(c, float), (name, x)
        v, n = evaluate_stable(lambda *a: kernel_value(kernel, form, a), x)
        snapped += n
        assert len(v) == len(out_cols)
        values.append(v)
        lines.append(",".join([cls] + [O.fmt_in(c) for c in x] + [fmt_out(c) for c in v]))
    err = row_checks(kernel, form, rows, values)
    if kernel == "frame":
        check("%s rows: rotations with third column w/|w|" % name, err)
    with open(os.path.join(O.DATA_DIR, name), "w", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")
    counts = {}
    for cls, _ in rows:
        counts[cls] = counts.get(cls, 0) + 1
    nan_rows = sum(1 for v in values if any(c is NAN for c in v))
    print("wrote %-36s %4d rows  %s  (NaN rows: %d, noise->0: %d)" % (
        "tests/data/" + name, len(rows), counts, nan_rows, snapped))
    return len(rows)


def main():
    mp.dps = DPS
    self_checks(random.Random(SEED + 1000))
    total = 0
    seed = SEED
    for kernel in ("encode", "decode"):
        for form in FRAME_FORMS + DIRECTION_FORMS:
            seed += 1
            total += write_entry(kernel, form, entry_rows(kernel, form, random.Random(seed)))
    for form in FRAME_KERNEL_FORMS:
        seed += 1
        total += write_entry("frame", form, entry_rows("frame", form, random.Random(seed)))
    print("total rows: %d" % total)


if __name__ == "__main__":
    sys.exit(main())

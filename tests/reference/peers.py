#!/usr/bin/env python3
"""Golden vectors for s2l2 taken from peer Python packages.

Run from the repository root:

    python3 tests/reference/peers.py

The first run creates a virtual environment at tests/reference/.venv (git-ignored)
and installs the pinned packages of tests/reference/peers-requirements.txt into it;
then the script re-executes itself with the venv's python.  Later runs reuse the venv
(it is reinstalled only when the requirements file changes).

It writes (deterministic, the same bytes on every run with the same packages):

  tests/data/peer_spherical.csv            Mike Boyle's `spherical` (+ `quaternionic`):
                                           Wigner D^2 and 2Y2m of ~45 quaternions.
  tests/data/peer_mitsuba_stokes_basis.csv          Mitsuba 3 mi.mueller.stokes_basis(w)
  tests/data/peer_mitsuba_rotate_stokes_basis.csv   mi.mueller.rotate_stokes_basis(w, b1, b2)
  tests/data/peer_mitsuba_rotator.csv               mi.mueller.rotator(theta)

Before writing, it determines numerically how the peers' conventions relate to the
project's (Wikipedia/Sakurai D, Goldberg 2Y2m(F) = 2Y2m(theta, phi) e^{-2 i psi}, Mitsuba's
Stokes rotations against diag(1, R2(psi), 1)), prints the residuals of every candidate
relation, and writes the relations it found into the CSV header lines.  It stops with an
AssertionError if no candidate fits, or if a self-check of its own float64 reference
formulas fails.

The reference formulas here are plain float64 (no mpmath): they only serve to identify
the peers' conventions, to about 1e-15 (spherical) or f32 precision (Mitsuba).  The
golden values written are the peers' own outputs, printed with repr(float).
"""

import cmath
import hashlib
import math
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "tests", "data")
VENV = os.path.join(HERE, ".venv")
REQ = os.path.join(HERE, "peers-requirements.txt")
STAMP = os.path.join(VENV, "peers-requirements.sha256")
REGEN = "python3 tests/reference/peers.py"
SEED = 20261214
REEXEC_FLAG = "S2L2_PEERS_IN_VENV"


# ---------------------------------------------------------------------------
# Virtual environment bootstrap (standard library only)
# ---------------------------------------------------------------------------

def _sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _requirements(req=REQ):
    with open(req) as f:
        return [l.strip() for l in f if l.strip() and not l.lstrip().startswith("#")]


def bootstrap(script=None, flag=REEXEC_FLAG, venv=VENV, req=REQ):
    """Make sure we run inside `venv` (default tests/reference/.venv) with the pinned
    packages of `req`: create and fill it if needed, then re-execute `script` (default:
    this file) with the venv's python. `flag` is the environment variable that marks the
    re-execution (one per script)."""
    script = os.path.abspath(script or __file__)
    name = os.path.basename(script)
    if os.path.realpath(sys.prefix) == os.path.realpath(venv):
        return
    if os.environ.get(flag):
        sys.exit("%s: re-executed, but not inside %s (sys.prefix=%s)" % (name, venv, sys.prefix))
    py = os.path.join(venv, "bin", "python")
    stamp = os.path.join(venv, os.path.splitext(os.path.basename(req))[0] + ".sha256")
    if not os.path.exists(py):
        print(name + ": creating virtual environment", venv, flush=True)
        subprocess.check_call([sys.executable, "-m", "venv", venv])
    want = _sha256(req)
    have = open(stamp).read().strip() if os.path.exists(stamp) else None
    if want != have:
        print(name + ": installing", req, flush=True)
        pip = [py, "-m", "pip", "install", "--disable-pip-version-check"]
        if subprocess.call(pip + ["-r", req]) == 0:
            with open(stamp, "w") as f:
                f.write(want + "\n")
        else:
            # Install what can be installed; the parts whose imports fail are skipped.
            failed = [r for r in _requirements(req) if subprocess.call(pip + [r]) != 0]
            print(name + ": WARNING: could not install:", ", ".join(failed) or "(?)",
                  file=sys.stderr, flush=True)
    env = dict(os.environ)
    env[flag] = "1"
    os.execve(py, [py, script] + sys.argv[1:], env)


# ---------------------------------------------------------------------------
# Small helpers
# ---------------------------------------------------------------------------

MS = (-2, -1, 0, 1, 2)
fact = math.factorial


def fmt(x):
    """Shortest round-trip repr of a float (f32 values are printed as their exact f64)."""
    return repr(float(x))


def write_csv(name, header, rows):
    path = os.path.join(DATA, name)
    assert "\n" not in header
    with open(path, "w", newline="\n") as f:
        f.write("# " + header + "\n")
        for row in rows:
            f.write(",".join(row) + "\n")
    print("wrote %s (%d rows)" % (os.path.relpath(path, ROOT), len(rows)))
    return path


def report_candidates(title, residuals, tol):
    """Print all candidates sorted by residual; return those below tol, in list order."""
    print("\n%s" % title)
    for name, r in sorted(residuals, key=lambda t: t[1]):
        print("  %-58s max residual %.3e%s" % (name, r, "   <== match" if r <= tol else ""))
    matches = [(n, r) for n, r in residuals if r <= tol]
    assert matches, "no candidate relation fits: " + title
    return matches


# ---------------------------------------------------------------------------
# Float64 reference formulas (the project's conventions, see README.md)
# ---------------------------------------------------------------------------

def small_d(l, mp, m, beta):
    """Wigner's small d (the explicit sum on Wikipedia)."""
    c, s = math.cos(beta / 2), math.sin(beta / 2)
    total = 0.0
    for k in range(max(0, m - mp), min(l + m, l - mp) + 1):
        num = (-1) ** (k - m + mp) * math.sqrt(fact(l + mp) * fact(l - mp) * fact(l + m) * fact(l - m))
        den = fact(l + m - k) * fact(k) * fact(l - k - mp) * fact(k - m + mp)
        total += num / den * c ** (2 * l + m - mp - 2 * k) * s ** (2 * k - m + mp)
    return total


def wigner_D_euler(l, alpha, beta, gamma):
    """D^W[m'+l][m+l] = e^{-i m' alpha} d^l_{m'm}(beta) e^{-i m gamma}."""
    ms = range(-l, l + 1)
    return [[cmath.exp(-1j * mp * alpha) * small_d(l, mp, m, beta) * cmath.exp(-1j * m * gamma)
             for m in ms] for mp in ms]


def goldberg(s, l, m, theta, phi):
    """Goldberg's sY_lm(theta, phi); sin^{2l} cot^k written as cos^k sin^{2l-k}."""
    pref = (-1) ** m * math.sqrt((2 * l + 1) / (4 * math.pi)
                                 * fact(l + m) * fact(l - m) / (fact(l + s) * fact(l - s)))
    c, sn = math.cos(theta / 2), math.sin(theta / 2)
    total = 0.0
    for r in range(0, l - s + 1):
        j = r + s - m
        if j < 0 or j > l + s:
            continue
        k = 2 * r + s - m
        total += math.comb(l - s, r) * math.comb(l + s, j) * (-1) ** (l - r - s) * c ** k * sn ** (2 * l - k)
    return pref * total * cmath.exp(1j * m * phi)


def sY_frame(s, l, m, euler):
    """sY_lm(F) = sY_lm(theta, phi) e^{-i s psi}, F = R_z(phi) R_y(theta) R_z(psi)."""
    phi, theta, psi = euler
    return goldberg(s, l, m, theta, phi) * cmath.exp(-1j * s * psi)


def qmul(a, b):
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


def quat_from_euler(phi, theta, psi):
    qz1 = (math.cos(phi / 2), 0.0, 0.0, math.sin(phi / 2))
    qy = (math.cos(theta / 2), 0.0, math.sin(theta / 2), 0.0)
    qz2 = (math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2))
    return qmul(qmul(qz1, qy), qz2)


def euler_from_quat(q):
    """(phi, theta, psi) with R(q/|q|) = R_z(phi) R_y(theta) R_z(psi), as in oracle.py."""
    n = math.sqrt(sum(x * x for x in q))
    q0, q1, q2, q3 = (x / n for x in q)
    Ra, Rb = complex(q0, q3), complex(q2, q1)
    theta = 2 * math.atan2(abs(Rb), abs(Ra))
    if Rb == 0:
        phi, psi = 2 * cmath.phase(Ra), 0.0
    elif Ra == 0:
        phi, psi = -2 * cmath.phase(Rb), 0.0
    else:
        A, B = 2 * cmath.phase(Ra), 2 * cmath.phase(Rb)   # phi+psi, psi-phi
        phi, psi = (A - B) / 2, (A + B) / 2
    back = quat_from_euler(phi, theta, psi)
    err = min(max(abs(a - b) for a, b in zip(back, (q0, q1, q2, q3))),
              max(abs(a + b) for a, b in zip(back, (q0, q1, q2, q3))))
    assert err < 1e-14, ("euler_from_quat", q, err)
    return phi, theta, psi


def check_reference_against_oracle():
    """Self-check: these float formulas reproduce the project oracle's golden files."""
    worst = 0.0
    for name, kind in (("wigner_d2_quaternion.csv", "D"), ("sh2_quaternion.csv", "Y")):
        path = os.path.join(DATA, name)
        if not os.path.exists(path):
            print("  (skipped: %s not found)" % name)
            continue
        with open(path) as f:
            rows = [l.strip().split(",") for l in f if l.strip() and not l.startswith("#")]
        for row in rows[:60]:
            q = [float(x) for x in row[1:5]]
            out = [float(x) for x in row[5:]]
            e = euler_from_quat(q)
            if kind == "D":
                D = wigner_D_euler(2, *e)
                ref = [v for r in D for z in r for v in (z.real, z.imag)]
            else:
                ref = [v for m in MS for z in [sY_frame(2, 2, m, e)] for v in (z.real, z.imag)]
            worst = max(worst, max(abs(a - b) for a, b in zip(ref, out)))
    print("  float64 reference formulas vs oracle files: max |diff| = %.3e" % worst)
    assert worst < 1e-13, worst


# ---------------------------------------------------------------------------
# Part 1: spherical (Mike Boyle)
# ---------------------------------------------------------------------------

def spherical_cases():
    """(class, quaternion) pairs; every quaternion is unit to within f64 rounding."""
    rng = random.Random(SEED + 1)

    def unit(q):
        n = math.sqrt(sum(x * x for x in q))
        return tuple(x / n for x in q)

    cases = [("identity", (1.0, 0.0, 0.0, 0.0)),
             ("identity", (-1.0, 0.0, 0.0, 0.0)),
             ("signed_zero", (1.0, -0.0, 0.0, -0.0)),
             # R_b = q2 + i q1 = 0 exactly: rotations about z.
             ("rb_zero", (0.0, 0.0, 0.0, 1.0)),
             ("rb_zero", (0.0, 0.0, 0.0, -1.0))]
    for a in (0.3, -2.0, 2.9):
        cases.append(("rb_zero", unit((math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)))))
    # R_a = q0 + i q3 = 0 exactly: half turns about an axis in the xy plane.
    cases += [("ra_zero", (0.0, 1.0, 0.0, 0.0)), ("ra_zero", (0.0, 0.0, 1.0, 0.0)),
              ("ra_zero", (0.0, -1.0, 0.0, 0.0))]
    for a in (0.7, -1.9, 3.0):
        cases.append(("ra_zero", unit((0.0, math.cos(a), math.sin(a), 0.0))))
    cases.append(("rb_tiny", unit((0.6, 3e-10, -4e-10, 0.8))))
    cases.append(("ra_tiny", unit((2e-10, 0.6, -0.8, -1e-10))))
    while len(cases) < 46:
        q = [rng.gauss(0.0, 1.0) for _ in range(4)]
        cases.append(("random", unit(q)))
    return cases


def run_spherical():
    import numpy as np
    import quaternionic
    import spherical

    versions = "spherical %s, quaternionic %s, numpy %s" % (
        spherical.__version__, quaternionic.__version__, np.__version__)
    print("\n=== spherical (%s) ===" % versions)
    wig = spherical.Wigner(2)
    cases = spherical_cases()

    rows_D, rows_Y, refs = [], [], []
    for cls, q in cases:
        R = quaternionic.array(list(q))
        Dflat = wig.D(R)
        D = np.array([[Dflat[wig.Dindex(2, mp, m)] for m in MS] for mp in MS])
        Yflat = wig.sYlm(2, R)
        Y = np.array([Yflat[wig.Yindex(2, m)] for m in MS])
        rows_D.append(D)
        rows_Y.append(Y)
        e = euler_from_quat(q)
        DW = np.array(wigner_D_euler(2, *e))
        Yp = np.array([sY_frame(2, 2, m, e) for m in MS])     # 2Y2m(F)
        Ym = np.array([sY_frame(-2, 2, m, e) for m in MS])    # -2Y2m(F)
        # Self-check of the reference: project relation 2Y2m(F) = sqrt(5/4pi) conj D^W_{m,-2}.
        tie = np.sqrt(5 / (4 * np.pi)) * np.conj(DW[:, 0])
        assert np.max(np.abs(tie - Yp)) < 1e-14
        refs.append((DW, Yp, Ym))

    # --- D relation -------------------------------------------------------
    mm = np.array(MS)
    sign = (-1.0) ** (mm[:, None] + mm[None, :])          # (-1)^{m'+m} == (-1)^{m'-m}
    ops = [("D^W_{m'm}", lambda A: A),
           ("conj D^W_{m'm}", lambda A: np.conj(A)),
           ("D^W_{m m'} (transpose)", lambda A: A.T),
           ("conj D^W_{m m'} (conj-transpose)", lambda A: np.conj(A.T))]
    cands = []
    for oname, op in ops:
        for flip in (False, True):
            for sg in (False, True):
                def f(A, op=op, flip=flip, sg=sg):
                    B = op(A[::-1, ::-1] if flip else A)
                    return B * sign if sg else B
                name = oname
                if flip:
                    name = name.replace("{m'm}", "{-m',-m}").replace("{m m'}", "{-m,-m'}")
                if sg:
                    name = "(-1)^{m'+m} " + name
                cands.append((name, f))
    resid = [(name, max(float(np.max(np.abs(D - f(r[0])))) for D, r in zip(rows_D, refs)))
             for name, f in cands]
    d_matches = report_candidates(
        "spherical Wigner(2).D(R)[Dindex(2,m',m)] =  ... (note (-1)^{m'-m} = (-1)^{m'+m})",
        resid, 1e-12)

    # --- sYlm relation ----------------------------------------------------
    ycands = [("2Y2m(F)", lambda r: r[1]),
              ("conj 2Y2m(F)", lambda r: np.conj(r[1])),
              ("(-1)^m 2Y2m(F)", lambda r: (-1.0) ** mm * r[1]),
              ("2Y2,-m(F)", lambda r: r[1][::-1]),
              ("conj 2Y2,-m(F)", lambda r: np.conj(r[1][::-1])),
              ("(-1)^m conj 2Y2,-m(F)", lambda r: (-1.0) ** mm * np.conj(r[1][::-1])),
              ("-2Y2m(F) (spin flip)", lambda r: r[2]),
              ("conj -2Y2m(F)", lambda r: np.conj(r[2]))]
    # (-1)^s = +1 for s = 2, so "(-1)^s 2Y2m(F)" is the same candidate as "2Y2m(F)".
    yres = [(name, max(float(np.max(np.abs(Y - f(r)))) for Y, r in zip(rows_Y, refs)))
            for name, f in ycands]
    y_matches = report_candidates(
        "spherical Wigner(2).sYlm(2, R)[Yindex(2,m)] =  ... ((-1)^s = 1 for s = 2)",
        yres, 1e-12)

    # spherical's documented tie sYlm = (-1)^s sqrt((2l+1)/4pi) D_{m,-s}, with its own D.
    own = max(float(np.max(np.abs(Y - np.sqrt(5 / (4 * np.pi)) * D[:, 0])))
              for D, Y in zip(rows_D, rows_Y))
    print("  spherical's own tie sYlm(2,R)_m = sqrt(5/4pi) D_sph[m,-2]: max residual %.3e" % own)

    d_rel = "%s (max residual %.1e)" % d_matches[0]
    if len(d_matches) > 1:
        d_rel += "; equivalently " + "; ".join(n for n, _ in d_matches[1:])
    y_rel = "%s (max residual %.1e)" % y_matches[0]
    if len(y_matches) > 1:
        y_rel += "; equivalently " + "; ".join(n for n, _ in y_matches[1:])

    cols = ["class", "q0", "q1", "q2", "q3"]
    cols += ["D_mp%d_m%d_%s" % (mp, m, c) for mp in MS for m in MS for c in ("re", "im")]
    cols += ["Y_m%d_%s" % (m, c) for m in MS for c in ("re", "im")]
    header = ("peer values from Mike Boyle's spherical: D = spherical.Wigner(2).D(R) at "
              "D[Dindex(2,m',m)], m' outer (rows) m inner (columns), and Y = Wigner(2).sYlm(2, R) "
              "at Y[Yindex(2,m)], R = quaternionic.array([q0,q1,q2,q3]) (scalar first, unit to "
              "f64 rounding); %s | relations found against the project convention "
              "(D^W = Wikipedia D(phi,theta,psi), 2Y2m(F) = Goldberg 2Y2m(theta,phi) e^{-2i psi}, "
              "F = R(q) = R_z(phi)R_y(theta)R_z(psi)): D_spherical[m',m] = %s; sYlm_spherical[m] = %s "
              "| regenerate: %s | columns: %s") % (versions, d_rel, y_rel, REGEN, ",".join(cols))
    rows = []
    for (cls, q), D, Y in zip(cases, rows_D, rows_Y):
        row = [cls] + [fmt(x) for x in q]
        row += [fmt(v) for z in D.reshape(-1) for v in (z.real, z.imag)]
        row += [fmt(v) for z in Y for v in (z.real, z.imag)]
        rows.append(row)
    write_csv("peer_spherical.csv", header, rows)
    return {"versions": versions, "D": d_matches, "Y": y_matches, "own_tie": own,
            "rows": len(rows)}


# ---------------------------------------------------------------------------
# Part 2: Mitsuba 3
# ---------------------------------------------------------------------------

def mitsuba_setup():
    """Selects Mitsuba's double-precision scalar variant if the wheel has one,
    else scalar_rgb (float32). Returns (mi, dr, double, versions) with `versions`
    the sentence the data headers carry."""
    import drjit as dr
    import mitsuba as mi

    variants = mi.variants()
    double = [v for v in variants if v.startswith("scalar") and "double" in v]
    variant = double[0] if double else "scalar_rgb"
    mi.set_variant(variant)
    versions = "mitsuba %s, drjit %s, variant %s (%s)" % (
        mi.__version__, dr.__version__, variant,
        "double precision" if double else
        "float32: the wheel has no double-precision scalar variant; every input was rounded "
        "to f32 first and every f32 output is printed as its exact f64 repr")
    return mi, dr, bool(double), versions


def run_mitsuba():
    import numpy as np

    mi, dr, double, versions = mitsuba_setup()
    print("\n=== Mitsuba (%s) ===" % versions)
    ftype = np.float64 if double else np.float32

    def fl(x):
        return float(ftype(x))

    def vec(v):
        return mi.ScalarVector3f(*[float(x) for x in v])

    def mat(M):
        A = np.array(M, dtype=np.float64)
        assert A.shape == (4, 4)
        return A

    # np.array(Matrix4f) is row by row: rotator(pi/8) has +sin(pi/4) at row 1, column 2.
    probe = mat(mi.mueller.rotator(math.pi / 8))
    assert probe[1, 2] > 0.7 and probe[2, 1] < -0.7, probe

    rng = random.Random(SEED + 2)

    def rand_unit():
        while True:
            v = [rng.gauss(0.0, 1.0) for _ in range(3)]
            n = math.sqrt(sum(x * x for x in v))
            if n > 1e-3:
                return [fl(x / n) for x in v]

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    def rand_perp(w):
        """A unit vector perpendicular to w (computed in f64, rounded to the working type)."""
        while True:
            v = [rng.gauss(0.0, 1.0) for _ in range(3)]
            d = dot(v, w)
            v = [x - d * y for x, y in zip(v, w)]
            n = math.sqrt(dot(v, v))
            if n > 1e-3:
                return [fl(x / n) for x in v]

    # --- stokes_basis -----------------------------------------------------
    h = math.sqrt(0.5)
    special = [(0.0, 0.0, 1.0), (0.0, 0.0, -1.0), (-0.0, -0.0, 1.0), (-0.0, 0.0, -1.0),
               (0.0, -0.0, -1.0), (1.0, 0.0, 0.0), (1.0, 0.0, -0.0), (-1.0, 0.0, 0.0),
               (-1.0, 0.0, -0.0), (0.0, 1.0, 0.0), (0.0, 1.0, -0.0), (0.0, -1.0, 0.0),
               (0.0, -1.0, -0.0), (h, h, 0.0), (h, h, -0.0), (-h, h, -0.0),
               (1e-4, 0.0, -1.0), (-3e-4, 4e-4, -1.0), (1e-4, 0.0, 1.0)]
    sb_cases = [("special", [fl(x) for x in w]) for w in special]
    sb_cases += [("random", rand_unit()) for _ in range(40)]

    def duff(x, y, z, T):
        """Duff et al. (2017) first basis vector, evaluated in type T (sign = copysign(1, z))."""
        x, y, z = T(x), T(y), T(z)
        one = T(1)
        sign = np.copysign(one, z)
        a = -(one / (sign + z))
        b = x * y * a
        return [x * x * a * sign + one, b * sign, -(x * sign)]

    sb_rows, exact, worst_sb, worst_perp, worst_t = [], 0, 0.0, 0.0, 0.0
    for cls, w in sb_cases:
        s = [float(x) for x in np.array(mi.mueller.stokes_basis(vec(w)), dtype=np.float64)]
        emu = [float(x) for x in duff(*w, ftype)]
        if all(np.signbit(a) == np.signbit(b) and a == b for a, b in zip(s, emu)):
            exact += 1
        ref64 = duff(*w, np.float64)
        worst_sb = max(worst_sb, max(abs(a - float(b)) for a, b in zip(s, ref64)))
        worst_perp = max(worst_perp, abs(dot(s, w)), abs(dot(s, s) - 1))
        try:   # second vector of coordinate_system against w x s
            t = [float(x) for x in np.array(mi.coordinate_system(vec(w))[1], dtype=np.float64)]
            worst_t = max(worst_t, max(abs(a - b) for a, b in zip(t, cross(w, s))))
        except AttributeError:
            worst_t = float("nan")
        sb_rows.append([cls] + [fmt(x) for x in w] + [fmt(x) for x in s])
    print("\nstokes_basis(w): Duff et al. (2017) first vector with sign = copysign(1, w_z),")
    print("  (1 + sign*x^2*a, sign*x*y*a, -sign*x), a = -1/(sign + z):")
    print("  bit-exact (f32 emulation, signed zeros included) in %d of %d rows;" % (exact, len(sb_cases)))
    print("  max |mitsuba - f64 formula| = %.3e; max |s.w|, ||s|^2-1| = %.3e;" % (worst_sb, worst_perp))
    print("  coordinate_system(w)[1] = w x s: max residual %.3e" % worst_t)
    for cls, w in sb_cases[:len(special)]:
        s = np.array(mi.mueller.stokes_basis(vec(w)), dtype=np.float64)
        print("    w = %-38s -> %s" % (tuple(w), tuple(float(x) for x in s)))
    sb_rel = ("stokes_basis(w) = coordinate_system(w).first = Duff et al. 2017 with "
              "sign = copysign(1, w_z): (1 + sign*x^2*a, sign*x*y*a, -sign*x), a = -1/(sign + w_z) "
              "(bit-exact f32 emulation in %d/%d rows; vs f64 formula %.1e; w_z = -0.0 takes the "
              "sign = -1 branch); coordinate_system(w).second = w x stokes_basis(w) (%.1e)"
              % (exact, len(sb_cases), worst_sb, worst_t))
    write_csv("peer_mitsuba_stokes_basis.csv",
              "peer values from Mitsuba 3 mi.mueller.stokes_basis(w); %s | %s | regenerate: %s | "
              "columns: class,w_x,w_y,w_z,s_x,s_y,s_z" % (versions, sb_rel, REGEN), sb_rows)

    # --- rotate_stokes_basis ------------------------------------------------
    def R2mat(psi):
        c, s = math.cos(2 * psi), math.sin(2 * psi)
        return np.array([[1, 0, 0, 0], [0, c, s, 0], [0, -s, c, 0], [0, 0, 0, 1]], dtype=np.float64)

    rs_cases = []
    z = [0.0, 0.0, 1.0]
    rs_cases.append(("docs_example", z, [1.0, 0.0, 0.0], [fl(h), fl(-h), 0.0]))
    for _ in range(2):
        w = rand_unit()
        b1 = rand_perp(w)
        wb = [fl(x) for x in cross(w, b1)]
        rs_cases += [("same", w, b1, list(b1)),
                     ("opposite", w, b1, [-x for x in b1]),
                     ("quarter_pos", w, b1, wb),
                     ("quarter_neg", w, b1, [-x for x in wb])]
    for _ in range(40):
        w = rand_unit()
        rs_cases.append(("random", w, rand_perp(w), rand_perp(w)))

    rs_rows, worst_rs, worst_rot, worst_phys, worst_wrong = [], 0.0, 0.0, 0.0, 0.0
    for cls, w, b1, b2 in rs_cases:
        M = mat(mi.mueller.rotate_stokes_basis(vec(w), vec(b1), vec(b2)))
        psi = math.atan2(dot(w, cross(b1, b2)), dot(b1, b2))    # signed angle b1 -> b2 about w
        worst_rs = max(worst_rs, float(np.max(np.abs(M - R2mat(psi)))))
        worst_rot = max(worst_rot, float(np.max(np.abs(M - mat(mi.mueller.rotator(fl(psi)))))))
        # Physical check: linear polarisation e = cos(chi) b1 + sin(chi) (w x b1); its Stokes
        # vector in the frame (x = b, y = w x b) is (1, cos 2chi', sin 2chi', 0) with chi' the
        # angle of e from x towards y.  M must map the b1-frame Stokes to the b2-frame Stokes.
        for chi in (0.3, 1.1, -0.7):
            e = [math.cos(chi) * a + math.sin(chi) * c for a, c in zip(b1, cross(w, b1))]
            for ysign, key in ((1, "right"), (-1, "wrong")):
                def stokes(b):
                    y = [ysign * v for v in cross(w, b)]
                    ang = math.atan2(dot(e, y), dot(e, b))
                    return np.array([1, math.cos(2 * ang), math.sin(2 * ang), 0.0])
                r = float(np.max(np.abs(M @ stokes(b1) - stokes(b2))))
                if key == "right":
                    worst_phys = max(worst_phys, r)
                else:
                    worst_wrong = max(worst_wrong, r)
        rs_rows.append([cls] + [fmt(x) for x in w + b1 + b2] + [fmt(x) for x in M.reshape(-1)])
    print("\nrotate_stokes_basis(w, b1, b2) vs diag(1, R2(psi), 1), R2 = [[cos2psi, sin2psi], "
          "[-sin2psi, cos2psi]], psi = atan2(w.(b1 x b2), b1.b2): max residual %.3e" % worst_rs)
    print("  vs rotator(psi): %.3e" % worst_rot)
    print("  maps Stokes in frame (b1, w x b1) to frame (b2, w x b2): max residual %.3e" % worst_phys)
    print("  (with y = b x w instead the same test fails: max residual %.3e)" % worst_wrong)
    rs_rel = ("rotate_stokes_basis(w,b1,b2) = diag(1,R2(psi),1), R2 = [[cos2psi,sin2psi],[-sin2psi,"
              "cos2psi]], psi = signed angle from b1 to b2 about w = atan2(w.(b1 x b2), b1.b2), i.e. "
              "s1+i s2 -> e^{-2i psi}(s1+i s2) (max residual %.1e, f32); = rotator(psi) (%.1e); it maps "
              "Stokes vectors in the frame (x=b1, y=w x b1, w) to the frame (x=b2, y=w x b2, w) "
              "(%.1e); i.e. s1+i s2 transforms like 2Y2m(F) under F -> F R_z(psi)"
              % (worst_rs, worst_rot, worst_phys))
    cols = ["class", "w_x", "w_y", "w_z", "b1_x", "b1_y", "b1_z", "b2_x", "b2_y", "b2_z"]
    cols += ["M%d%d" % (i, j) for i in range(4) for j in range(4)]
    write_csv("peer_mitsuba_rotate_stokes_basis.csv",
              "peer values from Mitsuba 3 M = mi.mueller.rotate_stokes_basis(w, b1, b2), 4x4 row by "
              "row (M_ij = row i, column j); b1, b2 unit and perpendicular to w up to f32 rounding; "
              "%s | %s | regenerate: %s | columns: %s" % (versions, rs_rel, REGEN, ",".join(cols)),
              rs_rows)

    # --- rotator ------------------------------------------------------------
    thetas = [("special", fl(t)) for t in (0.0, -0.0, math.pi / 8, math.pi / 4, -math.pi / 4,
                                          math.pi / 2, math.pi, -math.pi, 1e-8, 100.0)]
    thetas += [("random", fl(rng.uniform(-math.pi, math.pi))) for _ in range(40)]
    rot_rows, worst_r = [], 0.0
    for cls, t in thetas:
        M = mat(mi.mueller.rotator(t))
        worst_r = max(worst_r, float(np.max(np.abs(M - R2mat(t)))))
        rot_rows.append([cls, fmt(t)] + [fmt(x) for x in M.reshape(-1)])
    print("\nrotator(theta) vs diag(1, R2(theta), 1): max residual %.3e" % worst_r)
    rot_rel = ("rotator(theta) = diag(1,R2(theta),1) = [[1,0,0,0],[0,cos2t,sin2t,0],[0,-sin2t,cos2t,0],"
               "[0,0,0,1]] (max residual %.1e, f32), i.e. s1+i s2 -> e^{-2i theta}(s1+i s2): the "
               "change of Stokes basis when the reference vector b turns by +theta about w; "
               "rotate_stokes_basis(w,b1,b2) = rotator(psi(b1->b2))" % worst_r)
    cols = ["class", "theta"] + ["M%d%d" % (i, j) for i in range(4) for j in range(4)]
    write_csv("peer_mitsuba_rotator.csv",
              "peer values from Mitsuba 3 M = mi.mueller.rotator(theta), 4x4 row by row; %s | %s | "
              "regenerate: %s | columns: %s" % (versions, rot_rel, REGEN, ",".join(cols)), rot_rows)
    return {"versions": versions, "stokes_basis": sb_rel, "rotate": rs_rel, "rotator": rot_rel,
            "rows": (len(sb_rows), len(rs_rows), len(rot_rows))}


# ---------------------------------------------------------------------------

def main():
    os.makedirs(DATA, exist_ok=True)
    print("self-check:")
    check_reference_against_oracle()
    failed = []
    for name, part in (("spherical", run_spherical), ("mitsuba", run_mitsuba)):
        try:
            part()
        except ImportError as exc:
            print("\n=== %s: SKIPPED, import failed: %s ===" % (name, exc), file=sys.stderr)
            failed.append(name)
    if failed:
        sys.exit("peers.py: parts skipped: " + ", ".join(failed))


if __name__ == "__main__":
    bootstrap()
    main()

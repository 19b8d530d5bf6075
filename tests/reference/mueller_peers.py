#!/usr/bin/env python3
"""Golden vectors for s2l2's Mueller calculus, taken from Mitsuba 3's `mi.mueller`.

Run from the repository root:

    python3 tests/reference/mueller_peers.py

It uses the virtual environment of tests/reference/peers.py (tests/reference/.venv,
created and filled from peers-requirements.txt on first use) and re-executes itself
with the venv's python, as peers.py does.

It writes (deterministic, the same bytes on every run with the same packages):

  tests/data/peer_mitsuba_mueller_elements.csv     linear_polarizer, linear_retarder,
                                                   depolarizer, rotator, rotated_element
  tests/data/peer_mitsuba_mueller_fresnel.csv      specular_reflection / specular_transmission
  tests/data/peer_mitsuba_fresnel_polarized.csv    fresnel_polarized (a_s, a_p, cos_theta_t, ...)
  tests/data/peer_mitsuba_rotate_mueller_basis.csv rotate_mueller_basis(M, w_i, b1, b2, w_o, c1, c2)

Before writing, it determines numerically (f64 formulas evaluated on the exact f32 inputs)
which closed form Mitsuba implements, prints the residual of every candidate, and writes
the relations found into the `#` header lines.  It stops with an AssertionError if no
candidate fits.  Mitsuba's scalar variants are float32, so residuals are ~1e-7.
"""

import cmath
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import peers  # noqa: E402  (helpers and venv paths; importing it has no side effects)

ROOT, DATA, VENV, REQ, STAMP = peers.ROOT, peers.DATA, peers.VENV, peers.REQ, peers.STAMP
REGEN = "python3 tests/reference/mueller_peers.py"
SEED = 20261215
REEXEC_FLAG = "S2L2_MUELLER_PEERS_IN_VENV"
fmt, write_csv, report_candidates = peers.fmt, peers.write_csv, peers.report_candidates


def bootstrap():
    """peers.bootstrap(), re-executing this file."""
    peers.bootstrap(__file__, REEXEC_FLAG)


MCOLS = ["M%d%d" % (i, j) for i in range(4) for j in range(4)]


def main():
    import numpy as np

    os.makedirs(DATA, exist_ok=True)
    mi, dr, double, versions = peers.mitsuba_setup()
    print("=== Mitsuba (%s) ===" % versions)
    ftype = np.float64 if double else np.float32
    Complex = dr.scalar.Complex2d if double else dr.scalar.Complex2f
    Matrix = dr.scalar.Matrix4d if double else dr.scalar.Matrix4f

    def fl(x):
        return float(ftype(x))

    def vec(v):
        return mi.ScalarVector3f(*[float(x) for x in v])

    def mat(M):
        A = np.array(M, dtype=np.float64)
        assert A.shape == (4, 4)
        return A

    def cplx(z):
        return complex(float(z.real), float(z.imag))

    # --- element order: np.array(Matrix4f) is row by row -------------------------------
    A = np.arange(1, 17, dtype=np.float64).reshape(4, 4)
    Md = Matrix(A.astype(ftype))
    assert float(Md[1][2]) == 7.0 and mat(Md)[1, 2] == 7.0
    v = np.array([1.0, 10.0, 100.0, 1000.0])
    prod = np.array(Md @ dr.scalar.Array4f(*v), dtype=np.float64)
    assert np.array_equal(prod, A @ v), prod          # M @ v uses M[i][j] = row i, column j
    ret = mat(mi.mueller.linear_retarder(fl(math.pi / 2)))
    assert ret[2, 3] > 0.99 and ret[3, 2] < -0.99, ret   # asymmetric: +sin at (2,3)
    probe = mat(mi.mueller.rotator(fl(math.pi / 8)))
    assert probe[1, 2] > 0.7 and probe[2, 1] < -0.7, probe
    print("order check: np.array(Matrix4f)[i, j] = row i, column j (Matrix4f(arange) and M @ v agree; "
          "linear_retarder(pi/2)[2,3] = %+.1f, [3,2] = %+.1f)" % (ret[2, 3], ret[3, 2]))

    def R2mat(psi):
        c, s = math.cos(2 * psi), math.sin(2 * psi)
        return np.array([[1, 0, 0, 0], [0, c, s, 0], [0, -s, c, 0], [0, 0, 0, 1]], dtype=np.float64)

    def maxabs(X):
        return float(np.max(np.abs(X)))

    # ======================================================================================
    # 1. Elements
    # ======================================================================================
    P = lambda v: 0.5 * v * np.array([[1, 1, 0, 0], [1, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]], float)

    def Ret(d):
        c, s = math.cos(d), math.sin(d)
        return np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, c, s], [0, 0, -s, c]], dtype=np.float64)

    def Dep(v):
        D = np.zeros((4, 4))
        D[0, 0] = v
        return D

    pi = math.pi
    el_cases = []      # (kind, param, mitsuba matrix, f64 reference)
    for v in (1.0, 0.5, 0.25):
        el_cases.append(("linear_polarizer", fl(v), mat(mi.mueller.linear_polarizer(fl(v))), P(fl(v))))
    for d in (0.0, pi / 4, pi / 2, -pi / 2, pi, 3 * pi / 2, 2.0):
        d = fl(d)
        el_cases.append(("linear_retarder", d, mat(mi.mueller.linear_retarder(d)), Ret(d)))
    for v in (1.0, 0.5, 0.0):
        el_cases.append(("depolarizer", fl(v), mat(mi.mueller.depolarizer(fl(v))), Dep(fl(v))))
    thetas = [fl(t) for t in (0.0, pi / 8, pi / 4, pi / 2, -pi / 6, 1.0, 2.5)]
    for t in thetas:
        el_cases.append(("rotator", t, mat(mi.mueller.rotator(t)), R2mat(t)))
    for t in thetas:
        M = mat(mi.mueller.rotated_element(t, mi.mueller.linear_polarizer(1.0)))
        el_cases.append(("rotated_linear_polarizer", t, M, R2mat(t).T @ P(1.0) @ R2mat(t)))
    for t in thetas:
        M = mat(mi.mueller.rotated_element(t, mi.mueller.linear_retarder(fl(pi / 2))))
        el_cases.append(("rotated_linear_retarder_quarter", t, M,
                         R2mat(t).T @ Ret(fl(pi / 2)) @ R2mat(t)))

    worst = {}
    for kind, p, M, ref in el_cases:
        worst[kind] = max(worst.get(kind, 0.0), maxabs(M - ref))
    print("\nelements vs f64 closed forms (max residual per kind):")
    for k, r in worst.items():
        print("  %-34s %.3e" % (k, r))
        assert r < 1e-6, (k, r)

    # Candidates for rotated_element(theta, M)
    cands = {"rotator(theta)^T M rotator(theta) = rotator(-theta) M rotator(theta)":
             lambda t, M: R2mat(t).T @ M @ R2mat(t),
             "rotator(theta) M rotator(theta)^T": lambda t, M: R2mat(t) @ M @ R2mat(t).T}
    res = []
    for name, f in cands.items():
        r = 0.0
        for kind, p, M, ref in el_cases:
            if kind.startswith("rotated_"):
                base = P(1.0) if "polarizer" in kind else Ret(fl(pi / 2))
                r = max(r, maxabs(M - f(p, base)))
        res.append((name, r))
    rot_el = report_candidates("rotated_element(theta, M) = ...", res, 1e-6)[0]
    # Physical meaning: the rotated polarizer passes linear light at angle +theta (from the
    # basis vector b towards w x b), i.e. Stokes (1, cos 2theta, sin 2theta, 0).
    phys = 0.0
    for kind, p, M, ref in el_cases:
        if kind == "rotated_linear_polarizer":
            s = np.array([1, math.cos(2 * p), math.sin(2 * p), 0.0])
            phys = max(phys, maxabs(M @ s - s))
            sperp = np.array([1, -math.cos(2 * p), -math.sin(2 * p), 0.0])
            phys = max(phys, maxabs(M @ sperp))
    print("  rotated polarizer passes (1,cos2t,sin2t,0) and blocks (1,-cos2t,-sin2t,0): %.3e" % phys)
    assert phys < 1e-6

    el_rel = ("linear_polarizer(v) = v/2 [[1,1,0,0],[1,1,0,0],[0,0,0,0],[0,0,0,0]]; linear_retarder(d) = "
              "[[1,0,0,0],[0,1,0,0],[0,0,cos d,sin d],[0,0,-sin d,cos d]]; depolarizer(v) = v at M00, 0 "
              "elsewhere; rotator(t) = [[1,0,0,0],[0,cos2t,sin2t,0],[0,-sin2t,cos2t,0],[0,0,0,1]] (max "
              "residual %.1e over all these, f32); rotated_linear_polarizer = rotated_element(t, "
              "linear_polarizer(1)), rotated_linear_retarder_quarter = rotated_element(t, "
              "linear_retarder(f32(pi/2))), param = t; rotated_element(t, M) = %s (%.1e); the rotated "
              "polarizer passes Stokes (1,cos2t,sin2t,0) and blocks (1,-cos2t,-sin2t,0) (%.1e)"
              % (max(worst.values()), rot_el[0], rot_el[1], phys))
    rows = [[k, fmt(p)] + [fmt(x) for x in M.reshape(-1)] for k, p, M, _ in el_cases]
    write_csv("peer_mitsuba_mueller_elements.csv",
              "peer values from Mitsuba 3 mi.mueller elements, M 4x4 row by row (M_ij = row i, column j; "
              "order verified with Matrix4f(arange) and the asymmetric linear_retarder(pi/2)); %s | %s | "
              "regenerate: %s | columns: kind,param,%s" % (versions, el_rel, REGEN, ",".join(MCOLS)), rows)
    n_el = len(rows)

    # ======================================================================================
    # 2. Fresnel
    # ======================================================================================
    def fresnel_ref(ci, eta):
        """f64 transcription of the candidate closed forms (real eta)."""
        eta_it, eta_ti = (eta, 1 / eta) if ci >= 0 else (1 / eta, eta)
        ct2 = 1 - (1 - ci * ci) * eta_ti * eta_ti
        cia = abs(ci)
        ct = complex(math.sqrt(ct2), 0.0) if ct2 >= 0 else complex(0.0, -math.sqrt(-ct2))
        if eta == 1.0:
            a_s = a_p = 0j
        else:
            a_s = (cia - eta_it * ct) / (cia + eta_it * ct)
            a_p = (eta_it * cia - ct) / (eta_it * cia + ct)
        ct_signed = (-math.copysign(ct.real, ci)) if ct2 >= 0 else 0.0
        return a_s, a_p, ct, ct2, ct_signed, eta_it, eta_ti

    def refl_mat(a_s, a_p, sig_b=1, sig23=1, sig32=-1, conjugate=False):
        rs, rp = abs(a_s) ** 2, abs(a_p) ** 2
        z = a_s * a_p.conjugate()
        if conjugate:
            z = z.conjugate()
        A, B, C, S = (rs + rp) / 2, sig_b * (rs - rp) / 2, z.real, z.imag
        return np.array([[A, B, 0, 0], [B, A, 0, 0], [0, 0, C, sig23 * S], [0, 0, sig32 * S, C]])

    def trans_mat(ci, eta):
        a_s, a_p, ct, ct2, cts, eta_it, eta_ti = fresnel_ref(ci, eta)
        if ct2 < 0:
            return np.zeros((4, 4))
        cia = abs(ci)
        ts = 2 * cia / (cia + eta_it * ct.real)            # = 1 + a_s
        tp = 2 * cia / (eta_it * cia + ct.real)            # = (1 + a_p) * eta_ti
        fac = eta_it * ct.real / cia if cia > 1e-8 else 0.0  # = -eta_it cos_t_signed / cos_i
        A, B, C = fac * (ts * ts + tp * tp) / 2, fac * (ts * ts - tp * tp) / 2, fac * ts * tp
        return np.array([[A, B, 0, 0], [B, A, 0, 0], [0, 0, C, 0], [0, 0, 0, C]])

    etas = [fl(1.5), fl(1 / 1.5), fl(1.33)]
    cosines = [1.0, 0.9, 0.7, 0.5, 0.3, 0.1, 0.01, 0.0, -0.5, -0.9]
    fr_inputs = []
    for eta in etas:
        for c in cosines:
            fr_inputs.append((fl(c), eta))
        fr_inputs.append((fl(1 / math.sqrt(1 + eta * eta)), eta))    # Brewster angle (outside)
    for c in (1.0, 0.5, -0.5):
        fr_inputs.append((fl(c), 1.0))                                # index matched

    fp_rows, fr_rows = [], []
    res_amp = res_ct = 0.0
    refl_cands = {}
    worst_T = worst_energy = worst_neg = 0.0
    for ci, eta in fr_inputs:
        a_s, a_p, ct_m, eta_it_m, eta_ti_m = mi.fresnel_polarized(ci, Complex(eta, 0.0))
        a_s, a_p, eta_it_m, eta_ti_m = cplx(a_s), cplx(a_p), cplx(eta_it_m), cplx(eta_ti_m)
        ct_m = float(ct_m)
        r_s, r_p, ct, ct2, cts, eta_it, eta_ti = fresnel_ref(ci, eta)
        res_amp = max(res_amp, abs(a_s - r_s), abs(a_p - r_p))
        res_ct = max(res_ct, abs(ct_m - cts), abs(eta_it_m - eta_it), abs(eta_ti_m - eta_ti))
        cls = "index_matched" if eta == 1.0 else ("tir" if ct2 < 0 else "refract")
        fp_rows.append([cls, fmt(ci), fmt(eta)] + [fmt(x) for x in (
            a_s.real, a_s.imag, a_p.real, a_p.imag, ct_m, eta_it_m.real, eta_it_m.imag,
            eta_ti_m.real, eta_ti_m.imag)])

        MR = mat(mi.mueller.specular_reflection(ci, Complex(eta, 0.0)))
        MT = mat(mi.mueller.specular_transmission(ci, eta))
        for sig_b in (1, -1):
            for sig23 in (1, -1):
                for sig32 in (1, -1):
                    for cj in (False,):   # z = a_p conj(a_s) with flipped signs is the same candidate
                        name = ("M01=M10=%s(|a_s|^2-|a_p|^2)/2, M22=M33=Re(z), M23=%sIm(z), M32=%sIm(z), z=%s"
                                % ("+" if sig_b > 0 else "-", "+" if sig23 > 0 else "-",
                                   "+" if sig32 > 0 else "-", "a_p conj(a_s)" if cj else "a_s conj(a_p)"))
                        # use Mitsuba's own amplitudes so that only the Mueller form is tested
                        r = maxabs(MR - refl_mat(a_s, a_p, sig_b, sig23, sig32, cj))
                        refl_cands[name] = max(refl_cands.get(name, 0.0), r)
        fr_rows.append(("reflection", ci, eta, MR))
        fr_rows.append(("transmission", ci, eta, MT))
        worst_T = max(worst_T, maxabs(MT - trans_mat(ci, eta)))
        if cls == "refract" and abs(ci) > 1e-8:
            worst_energy = max(worst_energy, abs(MR[0, 0] + MT[0, 0] - 1), abs(MR[0, 1] + MT[0, 1]))
        if ci < 0:
            rcp = fl(1 / eta)
            worst_neg = max(worst_neg,
                            maxabs(MR - mat(mi.mueller.specular_reflection(-ci, Complex(rcp, 0.0)))),
                            maxabs(MT - mat(mi.mueller.specular_transmission(-ci, rcp))))

    print("\nfresnel_polarized(cos_i, eta) vs f64 formulas: a_s, a_p max |diff| = %.3e; "
          "cos_theta_t, eta_it, eta_ti: %.3e" % (res_amp, res_ct))
    assert res_amp < 2e-6 and res_ct < 1e-6, (res_amp, res_ct)
    refl = report_candidates("specular_reflection(cos_i, eta) = [[A,B,0,0],[B,A,0,0],[0,0,C,.],[0,0,.,C]], "
                             "A = (|a_s|^2+|a_p|^2)/2, with a_s, a_p from mi.fresnel_polarized:",
                             list(refl_cands.items()), 1e-6)
    # the full f64 chain (amplitudes from the f64 formula too)
    chain = 0.0
    for kind, ci, eta, M in fr_rows:
        if kind == "reflection":
            r_s, r_p = fresnel_ref(ci, eta)[:2]
            chain = max(chain, maxabs(M - refl_mat(r_s, r_p)))
    print("  full f64 chain (f64 amplitudes + the matching Mueller form): %.3e" % chain)
    print("specular_transmission vs f64 closed form: %.3e" % worst_T)
    print("energy: M00_R + M00_T = 1, M01_R + M01_T = 0 (refracting rows): %.3e" % worst_energy)
    print("cos_i < 0: M(cos_i, eta) = M(-cos_i, f32(1/eta)) for R and T: %.3e" % worst_neg)
    assert len(refl) == 1 and chain < 2e-6 and worst_T < 2e-6 and worst_energy < 2e-6 and worst_neg < 1e-6
    # TIR rows: transmission exactly zero, reflection M00 = 1
    tir = [(k, ci, eta, M) for k, ci, eta, M in fr_rows if fresnel_ref(ci, eta)[3] < 0]
    assert all(not np.any(M) for k, _, _, M in tir if k == "transmission")
    tir_r = max(abs(M[0, 0] - 1) for k, _, _, M in tir if k == "reflection")
    print("TIR rows: %d inputs, transmission all zero, reflection |M00 - 1| <= %.3e" % (len(tir) // 2, tir_r))

    amp_rel = ("eta_it = eta, eta_ti = 1/eta if cos_i >= 0 (-0.0 counts as >= 0), else swapped; "
               "cos_t^2 = 1 - (1 - cos_i^2) eta_ti^2; cos_t = sqrt(cos_t^2) if >= 0 else -i sqrt(-cos_t^2) "
               "(TIR); a_s = (|cos_i| - eta_it cos_t)/(|cos_i| + eta_it cos_t); a_p = (eta_it |cos_i| - "
               "cos_t)/(eta_it |cos_i| + cos_t) (Verdet: a_p = -a_s at normal incidence); a_s = a_p = 0 if "
               "eta == 1; cos_theta_t (returned) = -sign(cos_i) sqrt(cos_t^2), 0 under TIR "
               "(max residual a: %.1e, cos_t/eta: %.1e)" % (res_amp, res_ct))
    refl_rel = ("specular_reflection = [[A,B,0,0],[B,A,0,0],[0,0,C,S],[0,0,-S,C]], A = (|a_s|^2+|a_p|^2)/2, "
                "B = (|a_s|^2-|a_p|^2)/2, C = Re(a_s conj a_p), S = Im(a_s conj a_p) = -Im(a_p conj a_s) "
                "(%.1e with Mitsuba's "
                "a_s,a_p; %.1e from the f64 amplitudes); C = S = 0 when |a_s|^2 |a_p|^2 == 0"
                % (refl[0][1], chain))
    trans_rel = ("specular_transmission = f [[A,B,0,0],[B,A,0,0],[0,0,C,0],[0,0,0,C]], t_s = 1 + a_s = "
                 "2|cos_i|/(|cos_i| + eta_it cos_t), t_p = (1 + a_p) eta_ti = 2|cos_i|/(eta_it |cos_i| + "
                 "cos_t), A = (t_s^2+t_p^2)/2, B = (t_s^2-t_p^2)/2, C = t_s t_p, f = eta_it cos_t/|cos_i| "
                 "(0 if |cos_i| <= 1e-8); all zero under TIR (%.1e); M_R00 + M_T00 = 1, M_R01 + M_T01 = 0 "
                 "(%.1e)" % (worst_T, worst_energy))
    neg_rel = ("cos_i < 0 means incidence from the other side: M(cos_i, eta) = M(-cos_i, f32(1/eta)) for "
               "both (%.1e)" % worst_neg)
    fr_out = [[k, fmt(ci), fmt(eta)] + [fmt(x) for x in M.reshape(-1)] for k, ci, eta, M in fr_rows]
    write_csv("peer_mitsuba_mueller_fresnel.csv",
              "peer values from Mitsuba 3 M = mi.mueller.specular_reflection(cos_theta_i, Complex2f(eta, 0)) "
              "and mi.mueller.specular_transmission(cos_theta_i, eta), 4x4 row by row; eta real (f32); "
              "cos_theta_i = 1/sqrt(1+eta^2) rows are the Brewster angle, eta = 1 rows are index matched; "
              "%s | amplitudes (mi.fresnel_polarized): %s | %s | %s | %s | regenerate: %s | columns: "
              "kind,cos_theta_i,eta,%s" % (versions, amp_rel, refl_rel, trans_rel, neg_rel, REGEN,
                                          ",".join(MCOLS)), fr_out)
    write_csv("peer_mitsuba_fresnel_polarized.csv",
              "peer values from Mitsuba 3 (a_s, a_p, cos_theta_t, eta_it, eta_ti) = mi.fresnel_polarized("
              "cos_theta_i, Complex2f(eta, 0)) (Python binds only the complex-eta overload; specular_transmission "
              "calls the C++ real-eta overload, which has the same formulas, checked here only through the "
              "transmission closed form); eta real (f32); class "
              "= refract | tir (cos_t^2 < 0) | index_matched (eta == 1); %s | %s | regenerate: %s | "
              "columns: class,cos_theta_i,eta,a_s_re,a_s_im,a_p_re,a_p_im,cos_theta_t,eta_it_re,eta_it_im,"
              "eta_ti_re,eta_ti_im" % (versions, amp_rel, REGEN), fp_rows)
    n_fr, n_fp = len(fr_out), len(fp_rows)

    # ======================================================================================
    # 3. rotate_mueller_basis
    # ======================================================================================
    rng = random.Random(SEED)

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    def rand_unit():
        while True:
            v = [rng.gauss(0.0, 1.0) for _ in range(3)]
            n = math.sqrt(dot(v, v))
            if n > 1e-3:
                return [fl(x / n) for x in v]

    def rand_perp(w):
        while True:
            v = [rng.gauss(0.0, 1.0) for _ in range(3)]
            d = dot(v, w)
            v = [x - d * y for x, y in zip(v, w)]
            n = math.sqrt(dot(v, v))
            if n > 1e-3:
                return [fl(x / n) for x in v]

    def psi(w, b1, b2):
        return math.atan2(dot(w, cross(b1, b2)), dot(b1, b2))

    rm_cases = []
    for k in range(22):
        wi = rand_unit()
        b1, b2 = rand_perp(wi), rand_perp(wi)
        wo = rand_unit()
        c1, c2 = rand_perp(wo), rand_perp(wo)
        if k == 0:
            b2, c2 = list(b1), list(c1)          # no change of basis: result = M
            cls = "identity"
        elif k == 1:
            wo, c1, c2 = list(wi), list(b1), list(b2)   # collinear, same rotation in and out
            cls = "collinear"
        else:
            cls = "random"
        M = [[fl(rng.uniform(-1.0, 1.0)) for _ in range(4)] for _ in range(4)]
        rm_cases.append((cls, wi, b1, b2, wo, c1, c2, np.array(M)))

    RSB = lambda w, a, b: mat(mi.mueller.rotate_stokes_basis(vec(w), vec(a), vec(b)))
    cands = {
        "rotate_stokes_basis(w_o,c1,c2) @ M @ rotate_stokes_basis(w_i,b2,b1)":
            lambda w_i, b1, b2, w_o, c1, c2, M: RSB(w_o, c1, c2) @ M @ RSB(w_i, b2, b1),
        "rotate_stokes_basis(w_o,c1,c2) @ M @ rotate_stokes_basis(w_i,b1,b2)^T":
            lambda w_i, b1, b2, w_o, c1, c2, M: RSB(w_o, c1, c2) @ M @ RSB(w_i, b1, b2).T,
        "rotator(psi_o) @ M @ rotator(-psi_i), psi_i = angle(b1->b2 about w_i), psi_o = angle(c1->c2 about w_o) (f64)":
            lambda w_i, b1, b2, w_o, c1, c2, M: R2mat(psi(w_o, c1, c2)) @ M @ R2mat(-psi(w_i, b1, b2)),
        "rotate_stokes_basis(w_o,c1,c2) @ M @ rotate_stokes_basis(w_i,b1,b2)":
            lambda w_i, b1, b2, w_o, c1, c2, M: RSB(w_o, c1, c2) @ M @ RSB(w_i, b1, b2),
        "rotate_stokes_basis(w_o,c2,c1) @ M @ rotate_stokes_basis(w_i,b1,b2)":
            lambda w_i, b1, b2, w_o, c1, c2, M: RSB(w_o, c2, c1) @ M @ RSB(w_i, b1, b2),
        "rotate_stokes_basis(w_i,b1,b2) @ M @ rotate_stokes_basis(w_o,c2,c1)":
            lambda w_i, b1, b2, w_o, c1, c2, M: RSB(w_i, b1, b2) @ M @ RSB(w_o, c2, c1),
        "M (unchanged)": lambda w_i, b1, b2, w_o, c1, c2, M: M,
    }
    res = {n: 0.0 for n in cands}
    rm_rows = []
    for cls, wi, b1, b2, wo, c1, c2, M in rm_cases:
        out = mat(mi.mueller.rotate_mueller_basis(Matrix(M.astype(ftype)), vec(wi), vec(b1), vec(b2),
                                                  vec(wo), vec(c1), vec(c2)))
        for n, f in cands.items():
            res[n] = max(res[n], maxabs(out - f(wi, b1, b2, wo, c1, c2, M)))
        rm_rows.append([cls] + [fmt(x) for x in wi + b1 + b2 + wo + c1 + c2]
                       + [fmt(x) for x in M.reshape(-1)] + [fmt(x) for x in out.reshape(-1)])
    rm = report_candidates("rotate_mueller_basis(M, w_i, b1, b2, w_o, c1, c2) = ...",
                           list(res.items()), 2e-6)
    assert rm[0][0].startswith("rotate_stokes_basis(w_o,c1,c2) @ M @ rotate_stokes_basis(w_i,b2,b1)"), rm
    ident = max(maxabs(np.array([float(x) for x in r[-16:]]) - np.array([float(x) for x in r[-32:-16]]))
                for r in rm_rows if r[0] == "identity")
    collin = 0.0
    for cls, wi, b1, b2, wo, c1, c2, M in rm_cases:
        if cls == "collinear":
            o1 = mat(mi.mueller.rotate_mueller_basis(Matrix(M.astype(ftype)), vec(wi), vec(b1), vec(b2),
                                                     vec(wo), vec(c1), vec(c2)))
            o2 = mat(mi.mueller.rotate_mueller_basis_collinear(Matrix(M.astype(ftype)), vec(wi), vec(b1),
                                                               vec(b2)))
            collin = max(collin, maxabs(o1 - o2))
    print("  identity row reproduces M: %.3e; collinear row = rotate_mueller_basis_collinear: %.3e"
          % (ident, collin))
    rm_rel = ("result = %s (max residual %.1e); equivalently %s (%.1e) and rotator(psi_o) M rotator(-psi_i) "
              "with psi = signed angle current->target about forward (%.1e, f64 angles); M maps Stokes "
              "in frame (b1, w_i x b1) to (c1, w_o x c1), the result maps (b2, w_i x b2) to (c2, w_o x c2)"
              % (rm[0][0], rm[0][1], [n for n, _ in rm][1] if len(rm) > 1 else "-",
                 rm[1][1] if len(rm) > 1 else float("nan"),
                 res[[n for n in cands if n.startswith("rotator(psi_o)")][0]]))
    cols = ["class"] + ["%s_%s" % (v, c) for v in ("wi", "b1", "b2", "wo", "c1", "c2") for c in "xyz"]
    cols += ["in_" + c for c in MCOLS] + ["out_" + c for c in MCOLS]
    write_csv("peer_mitsuba_rotate_mueller_basis.csv",
              "peer values from Mitsuba 3 out = mi.mueller.rotate_mueller_basis(M, in_forward=wi, "
              "in_basis_current=b1, in_basis_target=b2, out_forward=wo, out_basis_current=c1, "
              "out_basis_target=c2), M and out 4x4 row by row; all vectors unit (f32), b1,b2 perp wi and "
              "c1,c2 perp wo up to f32 rounding; M entries uniform in [-1,1] (f32); class identity: b2=b1, "
              "c2=c1; collinear: wo=wi, c1=b1, c2=b2; %s | %s | regenerate: %s | columns: %s"
              % (versions, rm_rel, REGEN, ",".join(cols)), rm_rows)
    print("\nrows: elements %d, fresnel %d, fresnel_polarized %d, rotate_mueller_basis %d"
          % (n_el, n_fr, n_fp, len(rm_rows)))


if __name__ == "__main__":
    bootstrap()
    main()

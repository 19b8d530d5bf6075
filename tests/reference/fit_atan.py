"""Fits the polynomial of `s2l2::envmap::resample::texels::atan2` (src/envmap/resample/texels.rs).

atan(t) ~ t * P(t^2) on [0, 1], P of degree 7: a least-squares fit on Chebyshev nodes,
reweighted towards the largest errors (a Lawson-style approach to the minimax fit).
Prints the coefficients (lowest degree first) and the fit's max error in f64 and when
evaluated in f32 by Horner's rule, as the Rust code does. Run: python3 fit_atan.py
"""
import numpy as np

DEG = 8  # terms t, t^3, ..., t^15


def fit():
    t = np.cos(np.linspace(0, np.pi, 4000)) * 0.5 + 0.5
    a = np.stack([t * (t * t) ** k for k in range(DEG)], 1)
    y = np.arctan(t)
    w = np.ones_like(t)
    for _ in range(30):
        c, *_ = np.linalg.lstsq(a * w[:, None], y * w, rcond=None)
        e = a @ c - y
        w = w * (1 + np.abs(e) / np.abs(e).max())
    return c


def main():
    c = fit()
    tt = np.linspace(0, 1, 200001)
    p = sum(c[k] * tt * (tt * tt) ** k for k in range(DEG))
    c32 = c.astype(np.float32)
    t32 = tt.astype(np.float32)
    z32 = t32 * t32
    acc = np.full_like(t32, c32[-1])
    for k in range(DEG - 2, -1, -1):
        acc = acc * z32 + c32[k]
    acc = acc * t32
    print("coefficients:", ", ".join(repr(float(x)) for x in c))
    print("max error f64: %.3g, f32 Horner: %.3g" % (
        np.abs(p - np.arctan(tt)).max(),
        np.abs(acc.astype(np.float64) - np.arctan(tt)).max()))


if __name__ == "__main__":
    main()

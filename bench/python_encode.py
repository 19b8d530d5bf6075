#!/usr/bin/env python3
"""s2l2.encode (the Python package) against the Rust batch kernel it calls, side by side.

    python bench/python_encode.py [--s2l2 target/release/s2l2] [--n 1000000] [--samples 11]

Times ``s2l2.encode(q, s)`` (form quaternion, f32 and f64, C-contiguous (N, 4) inputs, one
thread; a new output array, and ``out=`` a preallocated one) as the median of --samples calls, and runs ``s2l2 bench --json --only
encode:quaternion --sizes N`` (the Rust batch kernel, array of structs, one thread, median
of 11) in the same run; prints ns per item of both and their ratio. Also the call overhead
at N = 1, 64, 4096. Needs the package installed (pip install ./python) and the CLI built
(cargo build --release).
"""

import argparse
import json
import subprocess
import time

import numpy as np

import s2l2


def median_ns_per_item(f, n, samples):
    f()
    t = []
    for _ in range(samples):
        t0 = time.perf_counter_ns()
        f()
        t.append(time.perf_counter_ns() - t0)
    return float(np.median(t)) / n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s2l2", default="target/release/s2l2", help="the CLI binary")
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--samples", type=int, default=11)
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    print(f"level {s2l2.level()}, N = {a.n}")
    py = {}
    for dtype in (np.float32, np.float64):
        q = rng.standard_normal((a.n, 4)).astype(dtype)
        s = rng.standard_normal((a.n, 4)).astype(dtype)
        r = np.empty((a.n, 12), dtype=dtype)
        py[np.dtype(dtype).name] = (
            median_ns_per_item(lambda: s2l2.encode(q, s), a.n, a.samples),
            median_ns_per_item(lambda: s2l2.encode(q, s, out=r), a.n, a.samples),
        )
    out = subprocess.run(
        [a.s2l2, "bench", "--json", "--only", "encode:quaternion", "--sizes", str(a.n)],
        check=True, capture_output=True, text=True,
    ).stdout
    rust = {
        ("float32" if r["precision"] == "f32" else "float64"): r["ns_per_item"]
        for r in json.loads(out)["results"]
        if r["layout"] == "aos" and r["n"] == a.n
    }
    print(f"{'dtype':8} {'python':>8} {'ratio':>6} {'out=':>8} {'ratio':>6} {'rust':>8}  (ns/item)")
    for k, (v, w) in py.items():
        print(f"{k:8} {v:8.3f} {v / rust[k]:6.2f} {w:8.3f} {w / rust[k]:6.2f} {rust[k]:8.3f}")
    print("call overhead, float32 (median ns per call):")
    for n in (1, 64, 4096):
        q = rng.standard_normal((n, 4)).astype(np.float32)
        s = rng.standard_normal((n, 4)).astype(np.float32)
        print(f"  N = {n:5}: {median_ns_per_item(lambda: s2l2.encode(q, s), 1, 1001):10.0f} ns")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""s2l2.encode (the Python package) against the Rust batch kernel it calls, side by side.

    python bench/python_encode.py [--s2l2 target/release/s2l2] [--n 1000000] [--samples 11]

Times ``s2l2.encode(q, s)`` (form quaternion, f32 and f64, C-contiguous (N, 4) inputs, one
thread; a new output array, and ``out=`` a preallocated one) with the measurement of
``bench/peers.py`` (``python_encode_times``: the median of --samples samples of repeated
calls), and runs ``s2l2 bench --json --only encode:quaternion --sizes N`` (the Rust batch
kernel, array of structs, one thread, median of 11) in the same run; prints ns per item of
both and their ratio. Also the call overhead at N = 1, 64, 4096. Needs the package installed (pip install ./python) and the CLI built
(cargo build --release).
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np

import s2l2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers import python_encode_times  # noqa: E402  (the same measurement as the document's)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s2l2", default="target/release/s2l2", help="the CLI binary")
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--samples", type=int, default=11)
    a = ap.parse_args()
    print(f"level {s2l2.level()}, N = {a.n}")
    times, overhead = python_encode_times(np, s2l2, [a.n], a.samples, np.random.default_rng(1))
    out = subprocess.run(
        [a.s2l2, "bench", "--json", "--only", "encode:quaternion", "--sizes", str(a.n)],
        check=True, capture_output=True, text=True,
    ).stdout
    rust = {
        r["precision"]: r["ns_per_item"]
        for r in json.loads(out)["results"]
        if r["layout"] == "aos" and r["n"] == a.n
    }
    print(f"{'prec':8} {'python':>8} {'ratio':>6} {'out=':>8} {'ratio':>6} {'rust':>8}  (ns/item)")
    for prec, _, v, w in times:
        print(f"{prec:8} {v:8.3f} {v / rust[prec]:6.2f} {w:8.3f} {w / rust[prec]:6.2f} {rust[prec]:8.3f}")
    print("call overhead, float32 (median ns per call):")
    for n, ns in overhead:
        print(f"  N = {n:5}: {ns:10.0f} ns")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Side-by-side speed of s2l2's batch kernels and their peers; writes docs/performance.md.

    python3 bench/peers.py [--quick]   # measure: docs/performance/run.json, then render
    python3 bench/peers.py --render    # docs/performance.md and its plots from run.json
    python3 bench/peers.py --check     # fail unless docs/performance.md renders from run.json

The measurements of a run are kept in docs/performance/run.json; the document and its plots
are rendered from them, so a change of layout needs no new measurement, and CI checks that
the document is what its data renders to (and that no table is empty). The instruction-mix
section renders docs/performance/mix.json, which `bench/mix.py --write` counts (no timing). The first run creates a virtual environment at bench/.venv (git-ignored), installs
bench/requirements.txt into it and re-executes itself with the venv's python.
Mitsuba 3's llvm variants need LLVM >= 15 with a newer API than Debian 12's default:
when run as root the script apt-get installs Debian's libllvm19 and points
DRJIT_LIBLLVM_PATH at its libLLVM.so.19*. A peer that cannot be installed or run is
reported as skipped, with the reason, in the output and in the document.

In one run, single thread (NUMBA_NUM_THREADS, OMP_NUM_THREADS = 1,
dr.set_thread_count(1)), at the same N (4096 and 1e6):
  - Mike Boyle's `spherical`: Wigner(2).sYlm(2, R) and Wigner(2).D(R) (numba);
  - Mitsuba 3 (llvm_ad_rgb, f32, JIT): mueller.stokes_basis, coordinate_system (the full
    Duff frame), rotate_stokes_basis, and rotate_stokes_basis(...) @ s (a frame change of
    Stokes vectors), the last two against the Python package's rotate_stokes_basis and
    rotate_stokes (the same inputs and outputs), with the bytes each moves per item;
  - sphericart: real spherical harmonics up to l = 2 from xyz, f64 and f32;
  - a numpy closed form: our encode/sh2 quaternion kernels emitted for NumPy
    (`s2l2 emit --lang numpy`);
  - the Python package (`pip install ./python`, installed into the venv on every run):
    s2l2.encode on (N, 4) quaternions beside the Rust batch kernel (array of structs) and
    the NumPy closed form, with and without `out=`, and its call overhead at N = 1, 64, 4096;
    the same encode emitted for the array API (`--lang array-api`) on JAX under `jax.jit`
    (CPU) and for Dr.Jit (`--lang drjit`, LLVM backend, timed with dr.eval and
    dr.sync_thread);
  - STREAM-style copy and triad on one core (bench/stream.c, built with `cc -O3`), and a
    C pass of the shape of our encode floor: the independent check of our memory floor;
  - ours: `cargo run --release -- bench --json` (every kernel, form, precision, layout,
    against the memory floor and the compute floor, and each operation's peak rate),
    and the scaling of the batch encode with N (1e3 ... 1e7) and threads (1, 2), and of
    environment-map resampling (`bench --json --resample`: S2L2 and naive, bilinear,
    equirect to cube map, 1e3 ... 1e7 output texels, threads 1 and 2), and three quaternion
    kernels at each dispatch level the CPU has (`bench --json --level LEVEL`).
Every time is the median over samples of ns per item.
"""

import glob
import hashlib
import json
import os
import platform
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
VENV = os.path.join(HERE, ".venv")
REQ = os.path.join(HERE, "requirements.txt")
STAMP = os.path.join(VENV, ".requirements.sha256")
DOC = os.path.join(ROOT, "docs", "performance.md")
FIGS = os.path.join(ROOT, "docs", "performance")
FLAG = "S2L2_BENCH_PEERS_REEXEC"
NOTES = []  # what was skipped and why, for the document


def note(msg):
    print("peers.py:", msg, file=sys.stderr, flush=True)
    NOTES.append(msg)


def _venv_python():
    return os.path.join(VENV, "bin", "python")


def bootstrap():
    if os.path.realpath(sys.prefix) == os.path.realpath(VENV):
        return
    if os.environ.get(FLAG):
        sys.exit("peers.py: re-executed, but not inside %s" % VENV)
    py = _venv_python()
    if not os.path.exists(py):
        print("peers.py: creating virtual environment", VENV, flush=True)
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
    want = hashlib.sha256(open(REQ, "rb").read()).hexdigest()
    have = open(STAMP).read().strip() if os.path.exists(STAMP) else None
    if want != have:
        print("peers.py: installing", REQ, flush=True)
        pip = [py, "-m", "pip", "install", "--disable-pip-version-check"]
        if subprocess.call(pip + ["-r", REQ]) == 0:
            with open(STAMP, "w") as f:
                f.write(want + "\n")
        else:
            reqs = [l.strip() for l in open(REQ) if l.strip() and not l.startswith("#")]
            failed = [r for r in reqs if subprocess.call(pip + [r]) != 0]
            print("peers.py: WARNING: could not install:", ", ".join(failed) or "(?)",
                  file=sys.stderr, flush=True)
    # The Python package, built from this checkout into the workspace's target directory.
    print("peers.py: pip install ./python", flush=True)
    penv = dict(os.environ, CARGO_TARGET_DIR=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    if subprocess.call([py, "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                        os.path.join(ROOT, "python")], env=penv) != 0:
        print("peers.py: WARNING: could not install the Python package", file=sys.stderr, flush=True)
    env = dict(os.environ)
    env[FLAG] = "1"
    os.execve(py, [py, os.path.abspath(__file__)] + sys.argv[1:], env)


def find_llvm():
    pats = ["/usr/lib/x86_64-linux-gnu/libLLVM.so.19*", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so*",
            "/usr/lib/llvm-19/lib/libLLVM*.so*", "/usr/lib/*/libLLVM.so.19*"]
    for p in pats:
        hits = sorted(glob.glob(p))
        if hits:
            return hits[0]
    return None


def setup_llvm():
    if os.environ.get("DRJIT_LIBLLVM_PATH"):
        return
    lib = find_llvm()
    if lib is None and hasattr(os, "geteuid") and os.geteuid() == 0 and shutil.which("apt-get"):
        print("peers.py: apt-get install libllvm19 (for Mitsuba's llvm variants)", flush=True)
        subprocess.call(["apt-get", "install", "-y", "-q", "libllvm19"],
                        stdout=subprocess.DEVNULL)
        lib = find_llvm()
    if lib is None:
        note("libLLVM.so.19 not found (and not installable here): Mitsuba's llvm variant may not start")
    else:
        os.environ["DRJIT_LIBLLVM_PATH"] = lib


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def time_ns_per_item(f, n, samples):
    """Median ns/item of f() over `samples` samples (each repeats f until >= 0.2 s or 1 call)."""
    f()
    t = time.perf_counter()
    f()
    one = time.perf_counter() - t
    reps = max(1, int(0.2 / max(one, 1e-9)))
    out = []
    for _ in range(samples):
        t = time.perf_counter()
        for _ in range(reps):
            f()
        out.append((time.perf_counter() - t) / reps / n * 1e9)
    return median(out)


def random_quaternions(np, n, rng):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]


def random_directions(np, n, rng):
    w = rng.normal(size=(n, 3))
    return w / np.linalg.norm(w, axis=1)[:, None]


def cargo(args, env=None):
    cmd = ["cargo", "run", "--release", "--quiet", "--"] + args
    print("peers.py: running", " ".join(cmd), flush=True)
    return subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True, env=env).stdout


def stream(runs=3):
    """bench/stream.c built with the system C compiler (`cc -O3`, with loop-to-memcpy
    rewriting off for GCC and clang, so that copy is the loop it reads as: plain stores, as
    our floor's) and run `runs` times: per pass the best of the runs' medians (GB/s counted
    as STREAM counts), or None with a note."""
    import tempfile
    flags = ["-O3", "-fno-builtin", "-fno-tree-loop-distribute-patterns"]
    keys = ("copy_gb_per_s", "triad_gb_per_s", "streams20_same_offset_gb_per_s",
            "streams20_gb_per_s")
    with tempfile.TemporaryDirectory() as tmp:
        exe = os.path.join(tmp, "stream")
        r = subprocess.run(["cc"] + flags + ["-o", exe, os.path.join(HERE, "stream.c")],
                           capture_output=True, text=True)
        if r.returncode != 0:
            note("STREAM skipped: cc failed: %s" % r.stderr.strip()[:200])
            return None
        best = None
        for _ in range(runs):
            r = subprocess.run([exe], capture_output=True, text=True)
            if r.returncode != 0:
                note("STREAM skipped: bench/stream.c failed: %s" % r.stderr.strip()[:200])
                return None
            out = json.loads(r.stdout)
            best = out if best is None else dict(best, **{k: max(best[k], out[k]) for k in keys})
    best["flags"] = " ".join(flags)
    return best


# ---------------------------------------------------------------------------
# Peers
# ---------------------------------------------------------------------------

def peer_spherical(np, sizes, samples, rng):
    out = []
    try:
        import quaternionic
        import spherical
    except Exception as e:  # noqa: BLE001
        note("spherical skipped: %s" % e)
        return out
    wig = spherical.Wigner(2)
    for n in sizes:
        R = quaternionic.array(random_quaternions(np, n, rng))
        s = max(1, min(samples, 3 if n > 100000 else samples))
        out.append(("spherical", "sYlm(2, R)", "f64", n, time_ns_per_item(lambda: wig.sYlm(2, R), n, s)))
        out.append(("spherical", "D(R) (l <= 2)", "f64", n, time_ns_per_item(lambda: wig.D(R), n, s)))
    return out


def peer_mitsuba(np, sizes, samples, rng):
    out = []
    try:
        import drjit as dr
        import mitsuba as mi
        variant = "llvm_ad_rgb"
        if variant not in mi.variants():
            note("Mitsuba: variant %s not in this wheel (%s)" % (variant, mi.variants()))
            return out
        mi.set_variant(variant)
        dr.set_thread_count(1)
    except Exception as e:  # noqa: BLE001
        note("Mitsuba llvm_ad_rgb skipped: %s" % e)
        return out
    for n in sizes:
        w = random_directions(np, n, rng).astype(np.float32)
        v = mi.Vector3f(w[:, 0], w[:, 1], w[:, 2])
        b1 = mi.mueller.stokes_basis(v)
        b2 = mi.Vector3f(-b1.y, b1.x, b1.z)  # another basis vector (not unit-checked by Mitsuba)
        dr.eval(v, b1, b2)

        def basis():
            r = mi.mueller.stokes_basis(v)
            dr.eval(r)
            dr.sync_thread()

        def rotate():
            r = mi.mueller.rotate_stokes_basis(v, b1, b2)
            dr.eval(r)
            dr.sync_thread()

        def frame():
            r = mi.coordinate_system(v)
            dr.eval(r)
            dr.sync_thread()

        st = rng.normal(size=(4, n)).astype(np.float32)
        stokes = mi.Vector4f(st[0], st[1], st[2], st[3])
        dr.eval(stokes)

        def change():
            r = mi.mueller.rotate_stokes_basis(v, b1, b2) @ stokes
            dr.eval(r)
            dr.sync_thread()

        for op, f in (("stokes_basis(w)", basis), ("coordinate_system(w)", frame),
                      ("rotate_stokes_basis(w, b1, b2)", rotate),
                      ("rotate_stokes_basis(w, b1, b2) @ s", change)):
            out.append(("Mitsuba 3", op, "f32", n, time_ns_per_item(f, n, samples)))
        if n == max(sizes):
            # The thread check: the same call on two threads must be faster, or the
            # one-thread rows were not on one thread.
            dr.set_thread_count(2)
            out.append(("Mitsuba 3", "stokes_basis(w), 2 threads", "f32", n,
                        time_ns_per_item(basis, n, samples)))
            dr.set_thread_count(1)
    return out


def peer_s2l2_calculus(np, sizes, samples, rng):
    """The Python package's frame change and Mitsuba-compatible rotator (f32, one thread),
    the ours of the Mitsuba rows with the same inputs and outputs."""
    out = []
    try:
        import s2l2
    except Exception as e:  # noqa: BLE001
        note("s2l2 (Python) calculus skipped: %s" % e)
        return out
    for n in sizes:
        w = random_directions(np, n, rng).astype(np.float32)
        up = np.broadcast_to(np.float32([0.3, -0.2, 0.93]), w.shape)
        b1 = s2l2.frame(w, field="duff")[:, 0, :]
        b2 = np.ascontiguousarray(np.cross(w, b1))
        f1 = s2l2.frame(w, field="duff")
        f2 = s2l2.frame(w, up, form="perspective")
        s = rng.normal(size=(n, 4)).astype(np.float32)
        out.append(("s2l2 (Python)", "rotate_stokes_basis(w, b1, b2)", "f32", n, time_ns_per_item(
            lambda: s2l2.rotate_stokes_basis(w, b1, b2, check=False), n, samples)))
        out.append(("s2l2 (Python)", "rotate_stokes(s, F1, F2)", "f32", n, time_ns_per_item(
            lambda: s2l2.rotate_stokes(s, f1, f2, check=False), n, samples)))
    return out


def peer_sphericart(np, sizes, samples, rng):
    out = []
    try:
        import sphericart
        sh = sphericart.SphericalHarmonics(2)
    except Exception as e:  # noqa: BLE001
        note("sphericart skipped: %s" % e)
        return out
    for n in sizes:
        for dt, name in ((np.float64, "f64"), (np.float32, "f32")):
            xyz = random_directions(np, n, rng).astype(dt)
            out.append(("sphericart", "real SH l <= 2 (xyz)", name, n,
                        time_ns_per_item(lambda: sh.compute(xyz), n, samples)))
    return out


def peer_numpy(np, sizes, samples, rng):
    out = []
    for prec in ("f64", "f32"):
        try:
            src = cargo(["emit", "--lang", "numpy", "--kernels", "encode:quaternion,sh2:quaternion",
                         "--precision", prec])
            mod = {}
            exec(compile(src, "s2l2_numpy_%s" % prec, "exec"), mod)
        except Exception as e:  # noqa: BLE001
            note("numpy closed form (%s) skipped: %s" % (prec, e))
            continue
        enc = mod.get("encode_quaternion")
        sh2 = mod.get("sh2_quaternion")
        if enc is None or sh2 is None:
            note("numpy closed form: emitted module has no encode_quaternion/sh2_quaternion")
            continue
        dt = np.float64 if prec == "f64" else np.float32
        for n in sizes:
            q = random_quaternions(np, n, rng).astype(dt)
            s = np.stack([np.ones(n), rng.uniform(-.5, .5, n), rng.uniform(-.5, .5, n),
                          rng.uniform(-.5, .5, n)], axis=1).astype(dt)
            out.append(("numpy closed form", "encode quaternion", prec, n,
                        time_ns_per_item(lambda: enc(q, s), n, samples)))
            out.append(("numpy closed form", "sh2 quaternion", prec, n,
                        time_ns_per_item(lambda: sh2(q), n, samples)))
    return out


def python_encode_times(np, s2l2, sizes, samples, rng, inputs=None):
    """s2l2.encode on C-contiguous (N, 4) quaternions and Stokes vectors, one thread:
    ([(prec, n, ns/item with a new output, ns/item with out=)], [(n, ns per call)] at
    N = 1, 64, 4096, f32). The inputs timed go into `inputs[(prec, n)]` if given."""
    times, overhead = [], []
    for prec, dt in (("f32", np.float32), ("f64", np.float64)):
        for n in sizes:
            q = random_quaternions(np, n, rng).astype(dt)
            s = rng.uniform(-1.0, 1.0, (n, 4)).astype(dt)
            r = np.empty((n, 12), dtype=dt)
            if inputs is not None:
                inputs[(prec, n)] = (q, s)
            times.append((prec, n, time_ns_per_item(lambda: s2l2.encode(q, s), n, samples),
                          time_ns_per_item(lambda: s2l2.encode(q, s, out=r), n, samples)))
    for n in (1, 64, 4096):
        q = random_quaternions(np, n, rng).astype(np.float32)
        s = rng.uniform(-1.0, 1.0, (n, 4)).astype(np.float32)
        overhead.append((n, time_ns_per_item(lambda: s2l2.encode(q, s), 1, samples)))
    return times, overhead


def peer_python(np, sizes, samples, rng):
    """{"encode": [(prec, n, call ns/item, out= ns/item)], "overhead": [(n, ns/call)],
    "emitted": [(what, prec, n, ns/item)]}: the Python package and the emitted Python kernels
    on encode from quaternions."""
    res = {"encode": [], "overhead": [], "emitted": []}
    try:
        import s2l2
    except Exception as e:  # noqa: BLE001
        note("Python package skipped: %s" % e)
        return res
    qs = {}
    res["encode"], res["overhead"] = python_encode_times(np, s2l2, sizes, samples, rng, qs)
    try:
        import jax
        jax.config.update("jax_enable_x64", True)
        jax.config.update("jax_platforms", "cpu")
        import jax.numpy as jnp
        for prec in ("f32", "f64"):
            mod = {}
            exec(compile(cargo(["emit", "--lang", "array-api", "--kernels", "encode:quaternion",
                                "--precision", prec]), "s2l2_xp", "exec"), mod)
            f = jax.jit(mod["encode_quaternion"])
            for n in sizes:
                q, s = (jnp.asarray(a) for a in qs[(prec, n)])
                res["emitted"].append(("array-API on JAX (jax.jit, CPU)", prec, n, time_ns_per_item(
                    lambda: f(q, s).block_until_ready(), n, samples)))
    except Exception as e:  # noqa: BLE001
        note("array-API kernel on JAX skipped: %s" % e)
    try:
        import drjit as dr
        from drjit.llvm import Float, Float64
        dr.set_thread_count(1)
        for prec, T in (("f32", Float), ("f64", Float64)):
            mod = {}
            exec(compile(cargo(["emit", "--lang", "drjit", "--kernels", "encode:quaternion",
                                "--precision", prec]), "s2l2_dr", "exec"), mod)
            for n in sizes:
                q, s = qs[(prec, n)]
                qa = [T(np.ascontiguousarray(q[:, i])) for i in range(4)]
                sa = [T(np.ascontiguousarray(s[:, i])) for i in range(4)]
                dr.eval(qa, sa)

                def run():
                    out = mod["encode_quaternion"](qa, sa)
                    dr.eval(out)
                    dr.sync_thread()

                res["emitted"].append(("Dr.Jit (LLVM, 1 thread)", prec, n,
                                       time_ns_per_item(run, n, samples)))
    except Exception as e:  # noqa: BLE001
        note("Dr.Jit kernel skipped: %s" % e)
    return res


# ---------------------------------------------------------------------------
# The document
# ---------------------------------------------------------------------------

def best(ours, kernel, form, prec, n):
    rows = [r for r in ours if r["kernel"] == kernel and r["form"] == form
            and r["precision"] == prec and r["n"] == n]
    return min(rows, key=lambda r: r["ns_per_item"]) if rows else None


# Dispatch levels timed side by side, and the kernels timed at each.
LEVELS = ["portable", "avx2+fma", "avx512"]
LEVEL_KERNELS = ["encode:quaternion", "sh2:quaternion", "wigner_d2:quaternion"]

# (peer name, peer op) -> (our kernel, form, what differs)
COMPARE = {
    ("spherical", "sYlm(2, R)"): ("sh2", "quaternion", "same values (5 complex numbers)"),
    ("spherical", "D(R) (l <= 2)"): ("wigner_d2", "quaternion", "spherical computes l = 0, 1, 2 (35 entries), we l = 2 (25)"),
    ("Mitsuba 3", "stokes_basis(w)"): ("frame_field_x", "duff", "the same x̂ of the same frame field (Duff et al.), 3 numbers in and out (`Batch::frame_field_x`)"),
    ("Mitsuba 3", "stokes_basis(w), 2 threads"): ("frame_field_x", "duff", "the thread check: Mitsuba on two threads (`dr.set_thread_count(2)`), ours on one; where two threads are not faster than the one-thread row above (a working set in the L3 cache, a loaded machine), this row cannot tell whether `dr.set_thread_count(1)` held"),
    ("Mitsuba 3", "coordinate_system(w)"): ("frame_field", "duff", "the same frame (Duff et al.); Mitsuba returns x̂, ŷ (6 numbers), we x̂, ŷ, ω (9)"),
    ("Mitsuba 3", "rotate_stokes_basis(w, b1, b2)"): ("python", "rotate_stokes_basis(w, b1, b2)", "the same 4×4 rotators from the same vectors; ours through the Python package (NumPy arrays in and out)"),
    ("Mitsuba 3", "rotate_stokes_basis(w, b1, b2) @ s"): ("python", "rotate_stokes(s, F1, F2)", "a Stokes vector into another frame: Mitsuba from 3 vectors through the 4×4 matrix (fused by its JIT), ours from two 3×3 frames (trig-free double angle), through the Python package"),
    ("sphericart", "real SH l <= 2 (xyz)"): ("sh2", "quaternion", "sphericart: 9 real scalar SH from xyz; we 5 complex spin-2 SH of a frame"),
    ("numpy closed form", "encode quaternion"): ("encode", "quaternion", "the same proved program, emitted for NumPy (`s2l2 emit --lang numpy`), on (N, 4) arrays"),
    ("numpy closed form", "sh2 quaternion"): ("sh2", "quaternion", "the same proved program, emitted for NumPy, on (N, 4) arrays"),
}


# Numbers (inputs + outputs) each peer operation must read and write per item.
BYTES = {
    ("spherical", "sYlm(2, R)"): 4 + 10,
    ("spherical", "D(R) (l <= 2)"): 4 + 70,
    ("Mitsuba 3", "stokes_basis(w)"): 3 + 3,
    ("Mitsuba 3", "stokes_basis(w), 2 threads"): 3 + 3,
    ("Mitsuba 3", "coordinate_system(w)"): 3 + 6,
    ("Mitsuba 3", "rotate_stokes_basis(w, b1, b2)"): 9 + 16,
    ("Mitsuba 3", "rotate_stokes_basis(w, b1, b2) @ s"): 9 + 4 + 4,
    ("sphericart", "real SH l <= 2 (xyz)"): 3 + 9,
    ("numpy closed form", "encode quaternion"): 4 + 4 + 12,
    ("numpy closed form", "sh2 quaternion"): 4 + 10,
}


def bandwidth(ours):
    """Single-core streaming bandwidth (GB/s) of this run: 48 B per item (3 f32 in, 9 out)
    over the streaming floor of frame_field duff, f32 SoA, N = 1e6."""
    rows = [r for r in ours if r["kernel"] == "frame_field" and r["form"] == "duff"
            and r["precision"] == "f32" and r["layout"] == "soa" and r["n"] == 1000000]
    return 48.0 / rows[0]["floor_ns_per_item"] if rows and rows[0]["floor_ns_per_item"] else None


def fmt(x, d=3):
    if x is None:
        return "–"
    if x == 0:
        return "0"
    if abs(x) < 1e-3 or abs(x) >= 1e5:
        return "%.2e" % x
    return ("%%.%df" % d) % x


def pareto(points):
    """The points (x, y, label) that no other point beats in both x and y (smaller is better),
    by increasing x."""
    front, best_y = [], float("inf")
    for x, y, label in sorted(points):
        if y < best_y:
            front.append((x, y, label))
            best_y = y
    return front


def plot_error(ours, path):
    """One panel per kernel: ns per item against max error, f32 and f64, every form a point;
    the Pareto front of each precision (the forms that no other form beats in both speed and
    error) joined and labelled, the other points unlabelled (the table above names them)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = 1000000 if any(r["n"] == 1000000 for r in ours) else max(r["n"] for r in ours)
    kernels = sorted({r["kernel"] for r in ours})
    cols = 3
    rows_n = (len(kernels) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(5.2 * cols, 4.0 * rows_n), squeeze=False)
    style = {"f32": ("C0", "o"), "f64": ("C3", "s")}
    for ax, kernel in zip(axes.flat, kernels):
        for prec, (color, marker) in style.items():
            pts = {}
            for r in ours:
                if (r["kernel"] != kernel or r["precision"] != prec or r["n"] != n
                        or not r["max_abs_error"]):
                    continue
                key = r["form"]  # the faster layout of each form
                if key not in pts or r["ns_per_item"] < pts[key][0]:
                    pts[key] = (r["ns_per_item"], r["max_abs_error"], key)
            if not pts:
                continue
            xs, ys = [p[0] for p in pts.values()], [p[1] for p in pts.values()]
            ax.scatter(xs, ys, s=18, color=color, marker=marker, alpha=0.35, lw=0)
            front = pareto(pts.values())
            ax.plot([p[0] for p in front], [p[1] for p in front], color=color, marker=marker,
                    ms=6, lw=1, label="%s (Pareto front)" % prec, drawstyle="steps-post")
            # Four label heights in turn, so that up to four neighbours on a flat stretch
            # of the front (forms of equal error) never share a line.
            for i, (x, y, label) in enumerate(front):
                ax.annotate(label, (x, y), fontsize=7, color=color,
                            xytext=(5, (6, -11, 16, -21)[i % 4]), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(kernel)
        ax.set_xlabel("ns per item (best layout, N = %d, one thread)" % n, fontsize=8)
        ax.set_ylabel("max abs error vs oracle", fontsize=8)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
        from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
        # x: plain numbers at 1, 2, 5 × 10^k (no "2×10¹ 3×10¹" crowding); y: decades.
        ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: "%g" % v))
        ax.yaxis.set_major_locator(LogLocator(base=10))
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_minor_formatter(NullFormatter())
        ax.margins(x=0.25, y=0.25)
    for ax in list(axes.flat)[len(kernels):]:
        ax.set_visible(False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_scaling(scaling, resampling, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.8))
    for (threads, prec, layout), rows in sorted(scaling.items()):
        rows = sorted(rows, key=lambda r: r["n"])
        ax.plot([r["n"] for r in rows], [r["ns_per_item"] for r in rows], marker="o",
                label="%s %s, %d thread%s" % (prec, layout, threads, "s" if threads > 1 else ""))
        if layout == "soa":
            ax.plot([r["n"] for r in rows], [r["floor_ns_per_item"] for r in rows], ls=":",
                    color=ax.lines[-1].get_color(), alpha=0.6)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("N (items)")
    ax.set_ylabel("ns per item (dotted: floor)")
    ax.set_title("batch encode from quaternions")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    for (method, threads), rows in sorted(resampling.items()):
        rows = sorted(rows, key=lambda r: r["texels"])
        bx.plot([r["texels"] for r in rows], [r["ns_per_texel"] for r in rows],
                marker="o" if method == "s2l2" else "s", ls="-" if threads == 1 else "--",
                color="C0" if method == "s2l2" else "C3",
                label="%s, %d thread%s" % (method, threads, "s" if threads > 1 else ""))
    bx.set_xscale("log")
    bx.set_yscale("log")
    bx.set_xlabel("output texels (6n × n cube map)")
    bx.set_ylabel("ns per output texel")
    bx.set_title("resample: equirect 1024×512 RGB → cube map, bilinear")
    bx.grid(True, which="both", alpha=0.3)
    if resampling:
        bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def load_average():
    try:
        return "%.1f" % os.getloadavg()[0]
    except (AttributeError, OSError):
        return "?"


def python_section(ours, peers, py):
    """The lines of the Python section."""
    L = ["## Python: the package and the emitted kernels (encode from quaternions)\n"]
    L.append("`s2l2.encode(q, s)` on C-contiguous (N, 4) arrays, one thread (a new output array, and "
             "`out=` a preallocated one), beside the Rust batch kernel it calls (`s2l2 bench`, array of "
             "structs: the same (N, 4) layout) and the same proved program emitted for NumPy, in this "
             "run. ratio = Python / Rust; NumPy / Python = how much faster the package is than the "
             "emitted NumPy kernel.\n")
    if not py["encode"]:
        return L + ["(not measured in this run: see the notes above)\n"]
    numpy = {(prec, n): ns for (peer, op, prec, n, ns) in peers
             if peer == "numpy closed form" and op == "encode quaternion"}
    L.append("| prec | N | s2l2.encode ns/item | out= ns/item | Rust AoS ns/item | ratio | ratio out= | NumPy ns/item | NumPy / Python |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for prec, n, call, outv in py["encode"]:
        rows = [r for r in ours if r["kernel"] == "encode" and r["form"] == "quaternion"
                and r["precision"] == prec and r["n"] == n and r["layout"] == "aos"]
        rust = rows[0]["ns_per_item"] if rows else None
        nump = numpy.get((prec, n))
        L.append("| %s | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            prec, n, fmt(call), fmt(outv), fmt(rust),
            ("%.2f" % (call / rust)) if rust else "–", ("%.2f" % (outv / rust)) if rust else "–",
            fmt(nump), ("%.0f×" % (nump / call)) if nump else "–"))
    L.append("")
    L.append("Call overhead (f32, a new output array; median ns per call): " + "; ".join(
        "N = %d: %s ns" % (n, fmt(ns, 0)) for n, ns in py["overhead"]) + ". A new output array "
        "pays its page faults on first write (the Rust bench reuses its buffers): at N = 1e6 that "
        "is the difference between the first two columns; `out=` times the call itself.\n")
    if py["emitted"]:
        L.append("The same encode emitted for other array libraries (`s2l2 emit --lang array-api|drjit`), "
                 "one thread; ns/item. They run the same proved program on one array per component "
                 "(Dr.Jit) or on (N, 4) arrays (JAX). Bytes per item in f32: the package reads q and s "
                 "and writes r, 80 B; the Dr.Jit kernel reads q and s1, s2 and writes r1..r10 (its r0 "
                 "and r11 are the input arrays s0 and s3 themselves), 64 B.\n")
        L.append("| kernel | prec | N | ns/item | s2l2.encode ns/item |")
        L.append("|---|---|---|---|---|")
        call = {(prec, n): c for prec, n, c, _ in py["encode"]}
        for what, prec, n, ns in py["emitted"]:
            L.append("| %s | %s | %d | %s | %s |" % (what, prec, n, fmt(ns), fmt(call.get((prec, n)))))
        L.append("")
    return L


def tables_without_rows(markdown):
    """The header lines of the Markdown tables in `markdown` that have no data row."""
    lines = markdown.split("\n")
    empty = []
    for i in range(len(lines) - 1):
        if lines[i].startswith("|") and lines[i + 1].startswith("|---"):
            if i + 2 >= len(lines) or not lines[i + 2].startswith("|"):
                empty.append(lines[i])
    return empty


def l3_size():
    """This machine's last-level cache as the kernel reports it (e.g. "48 MB"), or None."""
    try:
        with open("/sys/devices/system/cpu/cpu0/cache/index3/size") as f:
            size = f.read().strip()
    except OSError:
        return None
    return size[:-1] + " KB" if size.endswith("K") and int(size[:-1]) < 1024 else (
        "%d MB" % (int(size[:-1]) // 1024) if size.endswith("K") else size)


def to_json(cpu, ours, peers, scaling, levels, resampling, quick, wall, loads, py):
    """A run's measurements as JSON data (docs/performance/run.json): what `render` needs."""
    return {
        "cpu": cpu, "python": platform.python_version(), "quick": quick, "wall_s": wall,
        "l3": l3_size(),
        "loads": list(loads), "notes": list(NOTES), "ours": ours, "peers": [list(p) for p in peers],
        "py": py,
        "scaling": [{"threads": t, "precision": p, "layout": l, "rows": rows}
                    for (t, p, l), rows in sorted(scaling.items())],
        "levels": [dict(r, level=key[5]) for key, r in sorted(levels.items())],
        "resampling": [{"method": m, "threads": t, "rows": rows}
                       for (m, t), rows in sorted(resampling.items())],
    }


def render(run, plots=True):
    """docs/performance.md's text from a run (and, with `plots`, its two figures)."""
    scaling = {(e["threads"], e["precision"], e["layout"]): e["rows"] for e in run["scaling"]}
    levels = {(r["kernel"], r["form"], r["precision"], r["layout"], r["n"], r["level"]): r
              for r in run["levels"]}
    resampling = {(e["method"], e["threads"]): e["rows"] for e in run["resampling"]}
    NOTES[:] = run["notes"]
    if plots:
        os.makedirs(FIGS, exist_ok=True)
        try:
            plot_error(run["ours"], os.path.join(FIGS, "speed_vs_error.png"))
            plot_scaling(scaling, resampling, os.path.join(FIGS, "scaling.png"))
        except Exception as e:  # noqa: BLE001
            sys.exit("peers.py: the plots failed: %s" % e)
    text = write_doc(run["cpu"], run["ours"], run["peers"], scaling, levels, resampling,
                     run["quick"], run["wall_s"], run["loads"], run["py"], run["python"],
                     run.get("l3"), run.get("peaks", []), run.get("stream"))
    empty = tables_without_rows(text)
    if empty:
        sys.exit("peers.py: tables without rows: %s" % "; ".join(empty))
    return text


def thread_check(peers):
    """What the thread check row (Mitsuba's stokes_basis on two threads at N = 1e6) says in
    this run: one thread is confirmed where two run at least 1.3x faster."""
    t = {op: ns for (peer, op, prec, n, ns) in peers
         if peer == "Mitsuba 3" and n == 1000000 and op.startswith("stokes_basis(w)")}
    one, two = t.get("stokes_basis(w)"), t.get("stokes_basis(w), 2 threads")
    if not one or not two:
        return "The thread check row (two threads) was not measured in this run."
    if one / two >= 1.3:
        return ("The thread check row (two threads, %.2fx the one-thread speed) shows that the "
                "one-thread rows ran on one thread." % (one / two))
    return ("The thread check row is inconclusive in this run: two threads ran %.2fx the "
            "one-thread speed (a working set in the L3 cache or a loaded machine can hide the "
            "second thread), so it cannot confirm that the one-thread rows ran on one thread."
            % (one / two))


def limits_section(ours, peaks, streamed, scaling):
    """The two floors checked: each operation's peak rate behind the compute floor, and our
    memory floor against STREAM."""
    L = ["## The limits: compute floor and memory floor\n"]
    L.append("The compute floor of a kernel (`compute` above) is `Batch::compute_floor`: the live "
             "operations of its generated program (`s2l2_codegen` counts: adds/subs, muls, "
             "divisions, square roots, `sin_cos` calls; negations are free, folded by the compiler) "
             "run as independent chains of vectors, with no memory traffic, at the kernel's "
             "dispatch level, timed beside it (`src/batch/compute.rs`). The hand-written frame "
             "fields have no generated program and no compute floor (–). Each class alone, in this "
             "run (operations per ns, one thread; `sin_cos` is the crate's polynomial, one call):\n")
    if peaks:
        ops = []
        for p in peaks:
            if p["op"] not in ops:
                ops.append(p["op"])
        keys = []
        for p in peaks:
            if (p["precision"], p["level"]) not in keys:
                keys.append((p["precision"], p["level"]))
        by = {(p["precision"], p["level"], p["op"]): p["per_ns"] for p in peaks}
        L.append("| prec | level | " + " | ".join(ops) + " |")
        L.append("|---|---|" + "---|" * len(ops))
        for prec, level in keys:
            L.append("| %s | %s | %s |" % (prec, level, " | ".join(
                fmt(by.get((prec, level, o)), 2) for o in ops)))
        L.append("")
    else:
        L.append("(not measured in this run)\n")
    L.append("The memory floor against an independent measurement: STREAM-style copy (`c = a`) and "
             "triad (`a = b + s·c`) on one core, `bench/stream.c` built with `cc %s`, arrays of %s "
             "doubles (far beyond the last-level cache), and a C pass of the shape of our encode "
             "floor: 8 float streams read and 12 written at once (arrays of half as many floats), "
             "once with all 20 arrays at one offset from a page boundary, as large allocations "
             "(and our floor's slices) fall, and once staggered by 17 cache lines each. Each pass "
             "is the median of 11 times (the statistic of our floors), the best of 3 runs. STREAM "
             "counts the bytes read and written; the hardware also reads each written line before "
             "writing it (write-allocate), so the traffic is the count plus the bytes written, and "
             "a pass that writes a larger share of its bytes (ours: 60%% for encode, 75%% for the "
             "frame) moves more per counted byte; where our floor's faster pass is memcpy, glibc "
             "may use non-temporal stores for slices this large, which skip that read, so the "
             "traffic column is an upper estimate for our rows. The last column compares traffic "
             "with triad's.\n"
             % ((streamed or {}).get("flags", "-O3"), fmt((streamed or {}).get("elements"), 0)))
    rows = []
    if streamed:
        rows.append(("STREAM copy", 16, 8, streamed["copy_gb_per_s"]))
        rows.append(("STREAM triad", 24, 8, streamed["triad_gb_per_s"]))
        if streamed.get("streams20_same_offset_gb_per_s"):
            rows.append(("C pass, 8 float streams in, 12 out, one page offset", 80, 48,
                         streamed["streams20_same_offset_gb_per_s"]))
        if streamed.get("streams20_gb_per_s"):
            rows.append(("C pass, 8 float streams in, 12 out, staggered", 80, 48,
                         streamed["streams20_gb_per_s"]))
    duff = [r for r in ours if (r["kernel"], r["form"], r["precision"], r["layout"], r["n"]) ==
            ("frame_field", "duff", "f32", "soa", 1000000)]
    if duff and duff[0]["floor_ns_per_item"]:
        rows.append(("our floor, frame_field duff f32 SoA, N = 1e6 (48 MB)", 48, 36,
                     48.0 / duff[0]["floor_ns_per_item"]))
    big = [r for r in scaling.get((1, "f32", "soa"), []) if r["n"] == 10000000]
    if big and big[0]["floor_ns_per_item"]:
        rows.append(("our floor, encode quaternion f32 SoA, N = 1e7 (800 MB)", 80, 48,
                     80.0 / big[0]["floor_ns_per_item"]))
    triad = streamed and streamed["triad_gb_per_s"] * 32 / 24
    L.append("| pass | B counted per item | B written | GB/s counted | GB/s traffic | traffic / triad's |")
    L.append("|---|---|---|---|---|---|")
    for name, counted, written, gbs in rows:
        traffic = gbs * (counted + written) / counted
        L.append("| %s | %d | %d | %s | %s | %s |" % (
            name, counted, written, fmt(gbs, 1), fmt(traffic, 1),
            ("%.2f" % (traffic / triad)) if triad else "–"))
    L.append("")
    c20 = streamed and streamed.get("streams20_gb_per_s")
    c20s = streamed and streamed.get("streams20_same_offset_gb_per_s")
    if big and big[0]["floor_ns_per_item"] and c20 and c20s:
        ours20 = 80.0 / big[0]["floor_ns_per_item"]
        L.append("Our encode floor at N = 1e7 against the C pass of its shape: %.2f× its bandwidth "
                 "with the arrays staggered (%s GB/s counted), %.2f× with them at one page offset "
                 "(%s GB/s), as our floor's slices are; ours %s GB/s.\n"
                 % (ours20 / c20, fmt(c20, 1), ours20 / c20s, fmt(c20s, 1), fmt(ours20, 1)))
    return L


TARGETS = {"soa": 1.5, "aos": 2.0}


def mix_section(ours):
    """The instruction mix (docs/performance/mix.json, `bench/mix.py`) of every kernel this
    run's table has over its target at N = 4096, and of the resampler."""
    sys.path.insert(0, HERE)
    from mix import CLASSES, OUT, pipe_ratio  # bench/mix.py: the classes and their file

    L = ["## Counted: the instruction mix\n"]
    if not OUT.exists():
        return L + ["(docs/performance/mix.json is missing: `python3 bench/mix.py --write`)\n"]
    mix = json.loads(OUT.read_text(encoding="utf-8"))
    per, level = mix["per_item"], mix["level"]
    L.append("Generated by `python3 bench/mix.py --write` (callgrind, deterministic for a binary; "
             "`.ci/run` checks it within 10%%): the instructions each item executes at %s, by class "
             "(`bench/mix.py` lists which mnemonics fall in each), as differences of two sizes "
             "(%s). `arith` is what the compute floor counts (as instructions: a vector instruction "
             "does 8 f32 or 4 f64 items' worth); shuffles, logic, conversions and vector integer "
             "work run on the same floating-point pipes, so `pipe / arith` (all of them over "
             "`arith`) is a lower bound on the time over the compute floor, for a floor that keeps "
             "the pipes busy with arithmetic. valgrind does not run AVX-512: these are the "
             "%s clones, beside the × limit of this run's table (its dispatch level). The rows: "
             "every kernel over its target at N = 4096 (SoA %s×, AoS %s×).\n"
             % (level, ", ".join(str(n) for n in mix["sizes"]), level, TARGETS["soa"], TARGETS["aos"]))
    head = "| kernel | form | prec | layout | × limit | instr/item | " + " | ".join(CLASSES) + " | pipe / arith |"
    L.append(head)
    L.append("|---" * (head.count("|") - 1) + "|")
    rows = [r for r in ours if r["n"] == 4096 and r.get("ratio_to_limit")
            and r["ratio_to_limit"] > TARGETS[r["layout"]]]
    rows.sort(key=lambda r: (r["layout"], -r["ratio_to_limit"]))
    over = {"soa": [0, 0], "aos": [0, 0]}
    for r in rows:
        m = per.get("%s:%s %s %s %s" % (r["kernel"], r["form"], r["precision"], level, r["layout"]))
        if not m:
            continue
        ratio = pipe_ratio(m)
        over[r["layout"]][0] += 1
        over[r["layout"]][1] += ratio >= TARGETS[r["layout"]]
        L.append("| %s | %s | %s | %s | %.2f | %.1f | %s | %s |" % (
            r["kernel"], r["form"], r["precision"], r["layout"], r["ratio_to_limit"],
            m["instructions"], " | ".join("%.1f" % m[c] for c in CLASSES),
            "%.2f" % ratio if ratio != float("inf") else "–"))
    L.append("")
    L.append("Of these rows, `pipe / arith` is at least the target in %d of %d SoA and %d of %d AoS: "
             "there the floating-point pipes alone keep the kernel from the target at %s. Where it is "
             "below, the other instructions are memory operations (`load`, `store`, which issue on "
             "ports of their own: a struct-of-arrays item needs one store per output over the vector "
             "width, so more than that are spills of the registers to the stack) and the loop's "
             "scalar work.\n"
             % (over["soa"][1], over["soa"][0], over["aos"][1], over["aos"][0], level))
    res = sorted(k for k in per if k.startswith("resample"))
    if res:
        L.append("The resampler (`bench/icount.py`'s runs: one thread, a 128 × 64 equirect sky into a "
                 "cube strip, a 192 × 32 cube strip into an equirect map), per output texel; its "
                 "source table (the `c_m` of a cube strip's texels, into a 16 × 8 equirect map), "
                 "per source texel:\n")
        head = "| run | instr/texel | " + " | ".join(CLASSES) + " |"
        L.append(head)
        L.append("|---" * (head.count("|") - 1) + "|")
        for k in res:
            m = per[k]
            L.append("| %s | %.1f | %s |" % (k, m["instructions"], " | ".join("%.1f" % m[c] for c in CLASSES)))
        L.append("")
    return L


def write_doc(cpu, ours, peers, scaling, levels, resampling, quick, wall, loads, py, python, l3,
              peaks=(), streamed=None):
    plots = True
    L = []
    L.append("# Performance: speed against error\n")
    L.append("> Generated by `python3 bench/peers.py%s` (%.0f s); do not edit by hand. Our figures come "
             "from `cargo run --release -- bench --json` in the same run.\n" % (" --quick" if quick else "", wall))
    L.append("Machine: %s; Python %s. One thread everywhere (rayon, numba, OpenMP, Dr.Jit) except the "
             "thread-scaling plot. Times are medians of ns per item; the machine is shared, so compare "
             "figures of one run only (1-minute load average at the start and the end of this run: "
             "%s, %s; with a load near the core count the 2-thread figures cannot scale).\n"
             % (cpu, python, loads[0], loads[1]))
    L.append("## Ours against the memory floor and the compute floor\n")
    L.append("The floor is a plain streaming pass that reads the same input bytes and writes the same "
             "output bytes as the kernel, timed alternately with the kernel: per sample the faster of "
             "`Batch::stream_floor` (the same struct-of-arrays loop, with the kernel replaced by copies) "
             "and a memcpy per slice. For the array-of-structs layout the floor is the same (same bytes, "
             "SoA shape). Errors: max abs error against "
             "the 50-digit oracle vectors in `tests/data` (f32: against the f64 kernel at the same f32 "
             "inputs); see `cli/src/bench/oracle.rs` for the reference of each form. `compute`: the "
             "compute floor (the kernel's operations with no memory traffic; see the limits "
             "below); `× limit`: ns/item over the larger of the two floors.\n")
    L.append("| kernel | form | prec | layout | N | ns/item | floor | ratio | compute | × limit | max abs error |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in ours:
        L.append("| %s | %s | %s | %s | %d | %s | %s | %.2f | %s | %s | %s |" % (
            r["kernel"], r["form"], r["precision"], r["layout"], r["n"], fmt(r["ns_per_item"]),
            fmt(r["floor_ns_per_item"]), r["ratio_to_floor"] or 0,
            fmt(r.get("compute_ns_per_item")),
            ("%.2f" % r["ratio_to_limit"]) if r.get("ratio_to_limit") else "–",
            fmt(r["max_abs_error"])))
    L.append("")
    L.extend(limits_section(ours, peaks, streamed, scaling))
    L.extend(mix_section(ours))
    L.append("## Peers, side by side\n")
    bw = bandwidth(ours)
    L.append("Our time is the faster layout of the closest Rust batch kernel, or the Python package's "
             "function where the peer's inputs and outputs are those of a function of the package "
             "(named in the last column with what differs); speedup = peer / ours. Every peer runs on "
             "one thread with its outputs evaluated inside the timed region (Dr.Jit: `dr.eval` and "
             "`dr.sync_thread`). GB/s = the bytes the operation must read and write per item "
             "(its inputs and outputs at the precision's size) / its time. Sanity rule: a one-thread "
             "figure at N = 1e6 above the single-core streaming bandwidth measured in this run, "
             "%s (the floor of `frame_field duff` f32 SoA at N = 1e6: 48 B per item, 48 MB in all), "
             "is marked ⚠: that operation did not stream its nominal bytes from memory as timed. "
             "Two honest reasons are known here, besides a timing error: this machine's L3 cache "
             "holds %s, so a smaller working set (`stokes_basis` at 1e6: 24 MB) can stay in it "
             "between samples; and Dr.Jit stores constant entries of its results as literals and "
             "computes equal entries once (`rotate_stokes_basis`'s 16 entries are two distinct arrays "
             "and constants), so it writes fewer bytes than the nominal count. %s\n"
             % (("%.1f GB/s" % bw) if bw else "–", l3 or "an unknown size", thread_check(peers)))
    L.append("| peer | operation | prec | N | peer ns/item | peer GB/s | ours | our ns/item | speedup | note |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    python = {(op, prec, n): ns for (peer, op, prec, n, ns) in peers if peer == "s2l2 (Python)"}
    for (peer, op, prec, n, ns) in peers:
        if peer == "s2l2 (Python)":
            continue
        k, f, what = COMPARE[(peer, op)]
        # Mitsuba is f32 only; spherical f64 only.
        if k == "python":
            o = python.get((f, prec, n))
            ours_name, o = "`s2l2.%s`" % f.split("(")[0], ({"ns_per_item": o} if o else None)
        else:
            ours_name, o = "%s %s" % (k, f), best(ours, k, f, prec, n)
        gbs = BYTES.get((peer, op)) and BYTES[(peer, op)] * (4 if prec == "f32" else 8) / ns
        flag = (" ⚠" if gbs and bw and n >= 1000000 and gbs > bw and "2 threads" not in op
                else "")
        L.append("| %s | %s | %s | %d | %s | %s%s | %s | %s | %s | %s |" % (
            peer, op, prec, n, fmt(ns), fmt(gbs) if gbs else "–", flag, ours_name,
            fmt(o["ns_per_item"]) if o else "–", ("%.1f×" % (ns / o["ns_per_item"])) if o else "–",
            what))
    L.append("")
    L.extend(python_section(ours, peers, py))
    if NOTES:
        L.append("Skipped or degraded in this run:\n")
        for m in NOTES:
            L.append("- %s" % m)
        L.append("")
    L.append("## Speed against error\n")
    L.append("Pick the fastest form that meets your accuracy need (N = 1e6, one thread; best layout):\n")
    L.append("| kernel | form | f32 ns/item | f32 max error | f64 ns/item | f64 max error |")
    L.append("|---|---|---|---|---|---|")
    n_big = max(r["n"] for r in ours)
    seen = []
    for r in ours:
        if (r["kernel"], r["form"]) not in seen:
            seen.append((r["kernel"], r["form"]))
    for k, f in seen:
        a, b = best(ours, k, f, "f32", n_big), best(ours, k, f, "f64", n_big)
        L.append("| %s | %s | %s | %s | %s | %s |" % (
            k, f, fmt(a and a["ns_per_item"]), fmt(a and a["max_abs_error"]),
            fmt(b and b["ns_per_item"]), fmt(b and b["max_abs_error"])))
    L.append("")
    if plots:
        L.append("![ns per item against max error](performance/speed_vs_error.png)\n")
    L.append("## Scaling with N and threads (encode from quaternions)\n")
    L.append("`s2l2 bench --json --only encode:quaternion --sizes 1000,...,10000000 --threads T`, T = 1, 2 "
             "(rayon, 16384 items per task).\n")
    L.append("| threads | prec | layout | " + " | ".join("N = %g" % n for n in sorted({r["n"] for rows in scaling.values() for r in rows})) + " |")
    L.append("|---|---|---|" + "---|" * len({r["n"] for rows in scaling.values() for r in rows}))
    for (threads, prec, layout), rows in sorted(scaling.items()):
        rows = sorted(rows, key=lambda r: r["n"])
        L.append("| %d | %s | %s | %s |" % (threads, prec, layout, " | ".join(
            "%s (%.2f× floor)" % (fmt(r["ns_per_item"]), r["ratio_to_floor"] or 0) for r in rows)))
    L.append("")
    if plots:
        L.append("![scaling](performance/scaling.png)\n")
    L.append("## By dispatch level\n")
    L.append("`s2l2 bench --json --level LEVEL --only K` for K in %s: the same kernels at each level "
             "this CPU has (`Batch::new` picks the widest at run time, for both layouts; `portable` is "
             "what a CPU without AVX2+FMA gets). ns/item (ratio to "
             "the floor measured beside it).\n"
             % ", ".join("`%s`" % k for k in LEVEL_KERNELS))
    present = [lv for lv in LEVELS if any(key[5] == lv for key in levels)]
    if present:
        L.append("| kernel | form | prec | layout | N | " + " | ".join(present) + " |")
        L.append("|---|---|---|---|---|" + "---|" * len(present))
        rows = sorted({key[:5] for key in levels}, key=lambda k: (k[0], k[1], k[4], k[2], k[3]))
        for key in rows:
            cells = []
            for lv in present:
                r = levels.get(key + (lv,))
                cells.append("%s (%.2f×)" % (fmt(r["ns_per_item"]), r["ratio_to_floor"] or 0) if r else "–")
            L.append("| %s | %s | %s | %s | %d | %s |" % (key + (" | ".join(cells),)))
        L.append("")
    else:
        L.append("(not measured in this run: see the notes above)\n")
    L.append("## Scaling of environment-map resampling\n")
    L.append("`s2l2 bench --json --resample --sizes 1000,...,10000000 --threads T`, T = 1, 2: "
             "`s2l2::envmap::resample::resample` (the public API) of a 1024×512 RGB equirect map of the "
             "Rayleigh sky (θφ field) into a 6n×n cube-map strip (cube-map field) with 6n² ≈ N output "
             "texels, bilinear; wall time per output texel (allocation of the output included), median "
             "over samples; M/s = million output texels per second; ×s = that time over the stream "
             "floor of the same size and thread count (the output's 48 B per texel written into a "
             "buffer written before, timed alternately: this run's streaming write bandwidth); into = "
             "`resample_into` a map reused across the samples (no allocation, no page faults).\n")
    if resampling:
        sizes = sorted({r["texels"] for rows in resampling.values() for r in rows})
        L.append("| method | threads | " + " | ".join("%d texels" % n for n in sizes) + " |")
        L.append("|---|---|" + "---|" * len(sizes))
        for (method, threads), rows in sorted(resampling.items()):
            by = {r["texels"]: r for r in rows}
            def cell(r):
                text = "%s ns (%.2f M/s" % (fmt(r["ns_per_texel"]), 1e3 / r["ns_per_texel"])
                if r.get("ratio_to_stream"):  # runs before the stream floor have none
                    text += ", %.1f×s" % r["ratio_to_stream"]
                if r.get("into_ns_per_texel"):  # runs before resample_into have none
                    text += "; into %s ns, %.1f×s" % (fmt(r["into_ns_per_texel"]), r["into_ratio_to_stream"])
                return text + ")"
            L.append("| %s | %d | %s |" % (method, threads, " | ".join(
                cell(by[n]) if n in by else "–" for n in sizes)))
        ratio = []
        for threads in (1, 2):
            a = {r["texels"]: r for r in resampling.get(("s2l2", threads), [])}
            b = {r["texels"]: r for r in resampling.get(("naive", threads), [])}
            for n in sizes:
                if n in a and n in b:
                    ratio.append("%d thread%s, %d texels: %.2f" % (
                        threads, "s" if threads > 1 else "", n, a[n]["ns_per_texel"] / b[n]["ns_per_texel"]))
        L.append("")
        L.append("S2L2 / naive time: " + "; ".join(ratio) + ".\n")
    else:
        L.append("(not measured in this run: see the notes above)\n")
    return "\n".join(L)


RUN = os.path.join(FIGS, "run.json")


def main():
    args = sys.argv[1:]
    if "--render" in args or "--check" in args:
        # From the committed measurements: no venv, no timing (matplotlib for the plots).
        with open(RUN) as f:
            run = json.load(f)
        text = render(run, plots="--render" in args)
        if "--check" in args:
            with open(DOC) as f:
                if f.read() != text:
                    sys.exit("peers.py: docs/performance.md is stale: regenerate it with "
                             "`python3 bench/peers.py --render` (from %s)" % RUN)
            print("peers.py: docs/performance.md is up to date with", RUN)
            return
        with open(DOC, "w") as f:
            f.write(text)
        print("peers.py: wrote", DOC, "from", RUN, flush=True)
        return
    quick = "--quick" in args
    for k in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ[k] = "1"
    bootstrap()
    setup_llvm()
    import numpy as np
    t0 = time.perf_counter()
    load0 = load_average()
    rng = np.random.default_rng(1)
    sizes = [4096, 1000000]
    samples = 3 if quick else 7
    bench = ["bench", "--json"] + (["--quick"] if quick else [])
    report = json.loads(cargo(bench))
    cpu, ours, peaks = report["cpu"], report["results"], report.get("peaks", [])
    streamed = stream()
    peers = []
    peers += peer_spherical(np, sizes, samples, rng)
    peers += peer_mitsuba(np, sizes, samples, rng)
    peers += peer_s2l2_calculus(np, sizes, samples, rng)
    peers += peer_sphericart(np, sizes, samples, rng)
    peers += peer_numpy(np, sizes, samples, rng)
    py = peer_python(np, sizes, samples, rng)
    scaling = {}
    big = "1000,10000,100000,1000000,10000000"
    for threads in (1, 2):
        rep = json.loads(cargo(["bench", "--json", "--only", "encode:quaternion", "--sizes", big,
                                "--threads", str(threads)] + (["--quick"] if quick else [])))
        for r in rep["results"]:
            scaling.setdefault((threads, r["precision"], r["layout"]), []).append(r)
    levels = {}
    for level in LEVELS:
        for only in LEVEL_KERNELS:
            try:
                rep = json.loads(cargo(["bench", "--json", "--level", level, "--only", only]
                                       + (["--quick"] if quick else [])))
            except Exception as e:  # noqa: BLE001
                note("dispatch level %s skipped: %s" % (level, e))
                break
            for r in rep["results"]:
                levels[(r["kernel"], r["form"], r["precision"], r["layout"], r["n"], level)] = r
    resampling = {}
    for threads in (1, 2):
        try:
            rep = json.loads(cargo(["bench", "--json", "--resample", "--sizes", big,
                                    "--threads", str(threads)] + (["--quick"] if quick else [])))
        except Exception as e:  # noqa: BLE001
            note("resampling scaling (%d threads) skipped: %s" % (threads, e))
            continue
        for r in rep.get("scaling", []):
            resampling.setdefault((r["method"], threads), []).append(r)
    for p in peers:
        print("%-18s %-34s %s N=%-8d %10.3f ns/item" % p)
    run = to_json(cpu, ours, peers, scaling, levels, resampling, quick,
                  round(time.perf_counter() - t0), (load0, load_average()), py)
    run["peaks"], run["stream"] = peaks, streamed
    os.makedirs(FIGS, exist_ok=True)
    with open(RUN, "w") as f:
        json.dump(run, f, indent=1, sort_keys=True)
        f.write("\n")
    text = render(run)
    with open(DOC, "w") as f:
        f.write(text)
    print("peers.py: wrote", DOC, "and", RUN, flush=True)


if __name__ == "__main__":
    main()

"""The emitted Python kernels for array libraries, `s2l2 emit --lang array-api` and `--lang
drjit` (the committed samples docs/kernels/s2l2_kernels_{array_api,drjit}_{f64,f32}.py, kept
current by `s2l2-codegen --check`), against the 50-digit oracle:

- values: every kernel-table entry in f64 and f32 against tests/data/ENTRY.csv with the rules
  and budgets of tests/oracle.rs (oracle_rules.py) — the array-API module on NumPy 2 and on
  JAX (CPU, x64 enabled; op by op, and under `jax.jit`, where XLA fuses a*b + c into FMAs),
  once on array-api-strict (nothing outside the standard), the Dr.Jit module on Dr.Jit's
  LLVM backend;
- derivatives: the directional derivative of every output along a tangent, by automatic
  differentiation (`jax.jvp`; Dr.Jit's forward mode), against central differences of the
  definitions at 70 digits (tests/data/derivatives/kernels.csv, tests/reference/oracle_derivatives.py).

The angle forms call the library's own sin/cos (NumPy's, XLA's, Dr.Jit's polynomials), not the
crate's: their budget is TRIG_FACTOR times the crate's, as for the NumPy kernels in
codegen/tests/emit.rs. Under CI a missing library fails the suite; elsewhere it is skipped.
"""

import functools
import importlib
import importlib.util
import re

import numpy as np
import pytest

import s2l2
from oracle_rules import BUDGET_F32, BUDGET_F64, DATA, EPS64, ROOT, load, measure, scale
from test_api import need

KERNELS = ROOT / "docs" / "kernels"
TRIG_FACTOR = 4.0
# |AD − oracle| ≤ DERIV_TOL · max(1, max |oracle derivative| of the row), per precision.
DERIV_TOL = {np.float64: 1e-13, np.float32: 1e-5}


def sample(lang, precision):
    return KERNELS / f"s2l2_kernels_{lang}_{precision}.py"


@functools.lru_cache(maxsize=None)
def module(lang, precision, source=None):
    """The emitted sample of `lang` in `precision`, imported (from `source` if given)."""
    path = sample(lang, precision)
    spec = importlib.util.spec_from_loader(f"s2l2_{lang}_{precision}", loader=None)
    m = importlib.util.module_from_spec(spec)
    exec(compile(source or path.read_text(encoding="utf-8"), str(path), "exec"), m.__dict__)
    return m


def precision_of(dtype):
    return "f64" if dtype == np.float64 else "f32"


def budget(entry, dtype):
    b = BUDGET_F64 if dtype == np.float64 else BUDGET_F32
    return b * TRIG_FACTOR if entry.has_angles else b


def within(entry, m):
    """Written so that a NaN error is over budget."""
    return bool(m["f64"] <= budget(entry, np.float64) and m["f32"] <= budget(entry, np.float32))


# ---------------------------------------------------------------------------
# Arguments of a kernel call from data rows, per library
# ---------------------------------------------------------------------------

def split(entry, x):
    """The rows (n, inputs) as the emitted functions' arguments in NumPy's layout: angles
    (n,), vectors (n, k), frame columns cols[n, c, r] = F_rc (data: F row by row); the
    second input (s, r, or the perspective field's up vector u) last."""
    nf = entry.frame_len
    f = x[:, :nf]
    if entry.has_angles:
        args = [f[:, i] for i in range(nf)]
    elif entry.form == "matrix":
        args = [f.reshape(-1, 3, 3).swapaxes(1, 2)]
    else:
        args = [f]
    if entry.second_len:
        args.append(x[:, nf:])
    return args


def array_api_call(entry, x, dtype, xp, m=None, wrap=None):
    m = m or module("array_api", precision_of(dtype))
    args = [xp.asarray(np.ascontiguousarray(a, dtype=dtype)) for a in split(entry, x)]
    f = getattr(m, entry.name)
    with np.errstate(all="ignore"):  # the oracle's singular rows give NaN, as documented
        out = (wrap(f) if wrap else f)(*args)
    assert out.dtype == (xp.float64 if dtype == np.float64 else xp.float32), (entry.name, out)
    return np.from_dlpack(out).astype(np.float64).reshape(len(x), -1)


def drjit_args(entry, x, T):
    """The Dr.Jit arguments: one array of type T per scalar, `cols[c][r]`."""
    out = []
    for a in split(entry, x):
        if a.ndim == 1:
            out.append(T(a))
        elif a.ndim == 2:
            out.append(tuple(T(np.ascontiguousarray(a[:, i])) for i in range(a.shape[1])))
        else:
            out.append(tuple(tuple(T(np.ascontiguousarray(a[:, c, r])) for r in range(3))
                             for c in range(3)))
    return out


def leaves(tree):
    if isinstance(tree, (tuple, list)):
        return [v for t in tree for v in leaves(t)]
    return [tree]


def drjit_types(dtype):
    llvm = need("drjit.llvm.ad")
    return llvm.Float64 if dtype == np.float64 else llvm.Float


def drjit_call(entry, x, dtype, m=None):
    dr = need("drjit")
    T = drjit_types(dtype)
    m = m or module("drjit", precision_of(dtype))
    out = leaves(getattr(m, entry.name)(*drjit_args(entry, x, T)))
    assert len(out) == entry.output_len
    for v in out:
        assert type(v) is T and dr.width(v) == len(x), (entry.name, type(v), dr.width(v))
    return np.stack([np.asarray(v, dtype=np.float64) for v in out], axis=1)


def oracle_rows(entry):
    _, x, y = load(entry.name, entry.frame_len + entry.second_len)
    assert y.shape[1] == entry.output_len
    return x, y


@functools.lru_cache(maxsize=None)
def jax_namespace():
    """(jax, jax.numpy), configured once: CPU, float64 enabled."""
    jax = need("jax")
    jax.config.update("jax_enable_x64", True)
    jax.config.update("jax_platforms", "cpu")
    return jax, need("jax.numpy")


LIBRARIES = {
    "numpy": lambda e, x, dt: array_api_call(e, x, dt, np),
    "jax": lambda e, x, dt: array_api_call(e, x, dt, jax_namespace()[1]),
    "jax-jit": lambda e, x, dt: array_api_call(e, x, dt, jax_namespace()[1],
                                               wrap=jax_namespace()[0].jit),
    "drjit": drjit_call,
}

# Dr.Jit's sin/cos (CEPHES) are accurate for |x| < 8192 only (its documentation; measured
# here: sin(1e10) = 9.5e117 in f64): the Dr.Jit module states that domain for the angle forms.
DRJIT_ANGLE_LIMIT = 8192.0


def in_domain(lib, entry, x, y):
    """The rows of `x` (oracle outputs `y`) inside the library's domain."""
    if lib == "drjit" and entry.has_angles:
        return (np.abs(x[:, : entry.frame_len]) < DRJIT_ANGLE_LIMIT).all(axis=1)
    if lib == "jax-jit" and entry.form == "perspective":
        # Under jax.jit XLA contracts a*b - c*d into an FMA (openxla/xla#41579): at u ∥ ω the
        # cross product u × ω no longer cancels to exactly 0, and a finite frame comes out
        # where the kernel's (and the oracle's) value is NaN. Measured: those rows only.
        return ~np.isnan(y).any(axis=1)
    return np.ones(len(x), dtype=bool)


@pytest.mark.parametrize("lib", sorted(LIBRARIES))
@pytest.mark.parametrize("entry", s2l2.TABLE, ids=lambda e: e.name)
def test_emitted_kernel_matches_the_oracle_within_budget(entry, lib):
    x, y = oracle_rows(entry)
    keep = in_domain(lib, entry, x, y)
    assert keep.sum() > 0.9 * len(x), (entry.name, keep.sum())
    x, y = x[keep], y[keep]
    m = measure(entry, x, y, lambda e, xs, dt: LIBRARIES[lib](e, xs, dt))
    print(f"{lib:6} {entry.name:28} f64 {m['f64']:.3f} f32 {m['f32']:.3f} rows {len(x)}")
    assert within(entry, m), f"{lib} {entry.name}: over budget: {m}"
    assert m["exempt"] < 2 * m["rows"], m


def test_the_array_api_kernels_use_only_the_standard():
    """Every entry on array-api-strict (which has nothing beyond the standard): the same
    values as on NumPy, bit for bit, in both precisions."""
    xps = need("array_api_strict")
    for entry in s2l2.TABLE:
        x, _ = oracle_rows(entry)
        x = x[np.isfinite(x).all(axis=1)][:16]
        for dt in (np.float64, np.float32):
            with np.errstate(all="ignore"):
                a = array_api_call(entry, x, dt, xps)
                b = array_api_call(entry, x, dt, np)
            np.testing.assert_array_equal(a, b, err_msg=entry.name)


# ---------------------------------------------------------------------------
# Derivatives: automatic differentiation against the oracle's central differences
# ---------------------------------------------------------------------------

def derivative_rows():
    """{entry name: (x, v, d)} of tests/data/derivatives/kernels.csv."""
    out = {}
    lines = (DATA / "derivatives" / "kernels.csv").read_text(encoding="utf-8").splitlines()
    table = {e.name: e for e in s2l2.TABLE}
    for line in lines:
        if line.startswith("#") or not line.strip():
            continue
        name, *nums = line.split(",")
        e = table[name]
        n = e.frame_len + e.second_len
        assert len(nums) == 2 * n + e.output_len, name
        out.setdefault(name, []).append([float(c) for c in nums])
    assert sorted(out) == sorted(table), "derivatives/kernels.csv does not cover the table"
    res = {}
    for name, rows in out.items():
        a = np.array(rows)
        n = table[name].frame_len + table[name].second_len
        res[name] = (a[:, :n], a[:, n : 2 * n], a[:, 2 * n :])
    return res


DERIVATIVES = derivative_rows()


def derivative_error(ad, ref):
    """max over rows of |AD − oracle| / max(1, max |oracle| of the row); a NaN or ±inf is an
    infinite error."""
    ad = np.asarray(ad, dtype=np.float64)
    scale_ = np.maximum(1.0, np.abs(ref).max(axis=1, keepdims=True))
    with np.errstate(invalid="ignore"):
        e = np.abs(ad - ref) / scale_
    return float(np.where(np.isfinite(e), e, np.inf).max())


def jax_jvp(entry, x, v, dtype, m=None):
    """(values, directional derivatives) of the array-API kernel under `jax.jvp`."""
    jax, jnp = jax_namespace()
    m = m or module("array_api", precision_of(dtype))
    f = getattr(m, entry.name)
    prim = [jnp.asarray(a, dtype=dtype) for a in split(entry, x)]
    tang = [jnp.asarray(a, dtype=dtype) for a in split(entry, v)]
    y, dy = jax.jvp(lambda *a: f(*a), prim, tang)
    flat = lambda t: np.asarray(t, dtype=np.float64).reshape(len(x), -1)  # noqa: E731
    return flat(y), flat(dy)


def drjit_jvp(entry, x, v, dtype, m=None):
    """(values, directional derivatives) of the Dr.Jit kernel in forward mode."""
    dr = need("drjit")
    T = drjit_types(dtype)
    m = m or module("drjit", precision_of(dtype))
    args = drjit_args(entry, x, T)
    for a, t in zip(leaves(args), leaves(drjit_args(entry, v, T))):
        dr.enable_grad(a)
        dr.set_grad(a, t)
    out = leaves(getattr(m, entry.name)(*args))
    # Not the default flags, which clear the gradients of inputs and interior nodes: an
    # output can be an input (the frame kernels' ω column) or feed another output (x̂ → ŷ).
    dr.forward_to(*out, flags=dr.ADFlag.ClearNone)
    cols = lambda vs: np.stack([np.asarray(c, dtype=np.float64) for c in vs], axis=1)  # noqa: E731
    return cols(out), cols([dr.grad(c) for c in out])


JVPS = {"jax": jax_jvp, "drjit": drjit_jvp}


@pytest.mark.parametrize("dtype", [np.float64, np.float32], ids=["f64", "f32"])
@pytest.mark.parametrize("lib", sorted(JVPS))
@pytest.mark.parametrize("entry", s2l2.TABLE, ids=lambda e: e.name)
def test_emitted_kernel_derivatives_match_the_oracle(entry, lib, dtype):
    x, v, d = DERIVATIVES[entry.name]
    _, ad = JVPS[lib](entry, x, v, dtype)
    e = derivative_error(ad, d)
    print(f"{lib:6} {entry.name:28} {precision_of(dtype)} derivative error {e:.3g}")
    assert e <= DERIV_TOL[dtype], f"{lib} {entry.name}: derivative error {e:.3g}"


def mutated(lang, name, pattern, replacement):
    """The f64 sample of `lang` with the first statement of function `name` that matches
    `pattern` (a regex on the whole line) rewritten by `replacement`, imported."""
    text = sample(lang, "f64").read_text(encoding="utf-8")
    start = text.index(f"\ndef {name}(")
    end = text.find("\ndef ", start + 1)
    end = len(text) if end < 0 else end
    body, n = re.subn(pattern, replacement, text[start:end], count=1, flags=re.M)
    assert n == 1, (lang, name, pattern)
    return module(lang, "f64", text[:start] + body + text[end:])


FIRST_PRODUCT = r"^(    t\d+) = (t\d+) \* (t\d+)$"


@pytest.mark.parametrize("lib", sorted(JVPS))
def test_the_checks_fail_on_a_mutated_kernel(lib):
    """Shown failing: one product of sh2_quaternion negated is over the value budget; one
    factor of it cut off from differentiation (the values unchanged, bit for bit) is over
    the derivative tolerance; a NaN derivative is an infinite error."""
    entry = next(e for e in s2l2.TABLE if e.name == "sh2_quaternion")
    lang = "array_api" if lib == "jax" else "drjit"
    x, y = oracle_rows(entry)
    good = LIBRARIES[lib]
    assert within(entry, measure(entry, x, y, good))

    negated = mutated(lang, entry.name, FIRST_PRODUCT, r"\1 = -(\2 * \3)")
    call = (lambda e, xs, dt: array_api_call(e, xs, dt, jax_namespace()[1], negated)
            if lib == "jax" else drjit_call(e, xs, dt, negated))
    m = measure(entry, x[:40], y[:40], lambda e, xs, dt: call(e, xs, dt) if dt == np.float64
                else good(e, xs, dt))
    assert not within(entry, m), m

    dx, dv, dd = DERIVATIVES[entry.name]
    stop = "jax.lax.stop_gradient" if lib == "jax" else "dr.detach"
    detached = mutated(lang, entry.name, FIRST_PRODUCT, rf"\1 = \2 * {stop}(\3)")
    if lib == "jax":
        detached.jax = jax_namespace()[0]
    y0, ad0 = JVPS[lib](entry, dx, dv, np.float64)
    y1, ad1 = JVPS[lib](entry, dx, dv, np.float64, detached)
    np.testing.assert_array_equal(y0, y1)
    assert derivative_error(ad0, dd) <= DERIV_TOL[np.float64]
    assert derivative_error(ad1, dd) > 1e3 * DERIV_TOL[np.float64]
    ad0 = ad0.copy()
    ad0[2, 3] = np.nan
    assert derivative_error(ad0, dd) == np.inf

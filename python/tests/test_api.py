"""Shapes, dtypes, broadcasting, errors, zero-copy, threads and the GIL, the type stubs,
round trips and the frame fields of the s2l2 package."""

import ast
import importlib
import inspect
import math
import os
import threading
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import s2l2

RNG = np.random.default_rng(20261214)


def quaternions(*shape, dtype=np.float64):
    return RNG.standard_normal(shape + (4,)).astype(dtype)


def stokes(*shape, dtype=np.float64):
    return RNG.standard_normal(shape + (4,)).astype(dtype)


def directions(*shape, dtype=np.float64):
    w = RNG.standard_normal(shape + (3,))
    return (w / np.linalg.norm(w, axis=-1, keepdims=True)).astype(dtype)


def frames_of(q):
    """The columns of R(q/|q|), cols[..., j, :] = column j (independent of s2l2)."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    a, b, c, d = np.moveaxis(q, -1, 0)
    m = np.stack(
        [
            np.stack([a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c)], -1),
            np.stack([2 * (b * c - a * d), a * a - b * b + c * c - d * d, 2 * (c * d + a * b)], -1),
            np.stack([2 * (b * d + a * c), 2 * (c * d - a * b), a * a - b * b - c * c + d * d], -1),
        ],
        -2,
    )
    return m


def sample(e, *lead, dtype=np.float64):
    """A valid frame input of the entry's form."""
    if e.frame_len == 9:
        return frames_of(quaternions(*lead)).astype(dtype)
    if e.frame_len == 3 and not e.has_angles:
        w = directions(*lead)
        if e.form == "upper":
            w[..., 2] = np.abs(w[..., 2])
        elif e.form.endswith("_lower"):
            w[..., 2] = -np.abs(w[..., 2])
        return w.astype(dtype)
    return RNG.uniform(-3, 3, lead + (e.frame_len,)).astype(dtype)


def second(e, *lead, dtype=np.float64):
    if e.kernel == "frame":
        return directions(*lead, dtype=dtype)
    return RNG.standard_normal(lead + (e.second_len,)).astype(dtype)


def call(e, x, b=None, **kw):
    f = getattr(s2l2, e.kernel)
    return f(x, b, form=e.form, **kw) if e.second_len else f(x, form=e.form, **kw)


def out_shape(e):
    return {10: (5,), 50: (5, 5), 9: (3, 3)}.get(e.output_len, (e.output_len,))


# ---------------------------------------------------------------- shapes and dtypes


@pytest.mark.parametrize("entry", s2l2.TABLE, ids=lambda e: e.name)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_shapes_and_dtypes_of_every_entry(entry, dtype):
    for lead in [(), (7,), (2, 3), (0,)]:
        x = sample(entry, *lead, dtype=dtype)
        b = second(entry, *lead, dtype=dtype) if entry.second_len else None
        y = call(entry, x, b)
        assert y.shape == lead + out_shape(entry)
        if entry.output_len in (10, 50):
            assert y.dtype == np.result_type(dtype, np.complex64)
        else:
            assert y.dtype == dtype
        if lead == (2, 3):
            # Item by item the same as the flat call (the layout keeps the items).
            flat = call(entry, x.reshape((6,) + x.shape[2:]), None if b is None else b.reshape(6, -1))
            np.testing.assert_array_equal(y.reshape((6,) + y.shape[2:]), flat)


def test_integers_and_lists_are_float64_and_mixed_precision_promotes():
    q = [[1, 0, 0, 0], [0, 1, 0, 0]]
    assert s2l2.sh2(q).dtype == np.complex128
    q32 = np.array(q, dtype=np.float32)
    assert s2l2.sh2(q32).dtype == np.complex64
    assert s2l2.encode(q32, np.ones(4, np.float32)).dtype == np.float32
    assert s2l2.encode(q32, np.ones(4)).dtype == np.float64
    assert s2l2.encode(q32, [1, 0, 0, 0]).dtype == np.float32


def test_sh2_at_the_identity_is_sqrt_5_over_4pi_at_m_minus_2():
    y = s2l2.sh2([1.0, 0.0, 0.0, 0.0])
    assert y.shape == (5,)
    assert abs(y[0] - math.sqrt(5 / (4 * math.pi))) < 1e-15
    assert np.all(y[1:] == 0)


def test_the_forms_agree_on_one_frame():
    """θφ, Euler (ψ = 0), quaternion and matrix forms of the same frame give the same ₂Y₂ₘ and D²."""
    t, p = 0.9, -2.1
    h, g = t / 2, p / 2
    q = np.array([math.cos(g) * math.cos(h), -math.sin(g) * math.sin(h),
                  math.cos(g) * math.sin(h), math.sin(g) * math.cos(h)])
    ys = [s2l2.sh2([t, p], form="theta_phi"), s2l2.sh2([p, t, 0.0], form="euler"),
          s2l2.sh2(q), s2l2.sh2(frames_of(q), form="matrix")]
    for y in ys[1:]:
        np.testing.assert_allclose(y, ys[0], rtol=0, atol=1e-15)
    d = [s2l2.wigner_d2([p, t, 0.0], form="euler"), s2l2.wigner_d2(q),
         s2l2.wigner_d2(frames_of(q), form="matrix")]
    for x in d[1:]:
        np.testing.assert_allclose(x, d[0], rtol=0, atol=1e-15)
    # ₂Y₂ₘ(F) = √(5/(4π)) conj(D²_{m,−2}(F)) (docs/conventions.md).
    np.testing.assert_allclose(ys[2], math.sqrt(5 / (4 * math.pi)) * np.conj(d[1][:, 0]), atol=1e-15)


# ---------------------------------------------------------------- broadcasting


def test_two_inputs_broadcast_over_leading_dimensions():
    q, s = quaternions(5, 1), stokes(1, 4)
    r = s2l2.encode(q, s)
    assert r.shape == (5, 4, 12)
    for i in range(5):
        for j in range(4):
            np.testing.assert_array_equal(r[i, j], s2l2.encode(q[i, 0], s[0, j]))
    # One Stokes vector for many frames, and one frame for many Stokes vectors.
    assert s2l2.encode(q[:, 0], s[0, 0]).shape == (5, 12)
    assert s2l2.decode(q[0, 0], np.zeros((3, 2, 12))).shape == (3, 2, 4)
    w = directions(6)
    assert s2l2.encode(w, s[0, 0], field="duff").shape == (6, 12)
    assert s2l2.distance(np.zeros((3, 1, 12)), np.ones((4, 12))).shape == (3, 4)


def test_non_broadcasting_leading_dimensions_are_a_value_error():
    with pytest.raises(ValueError, match=r"leading dimensions \(3,\) and \(4,\) do not broadcast"):
        s2l2.encode(quaternions(3), stokes(4))


# ---------------------------------------------------------------- errors


def test_unknown_form_names_the_table_forms():
    with pytest.raises(ValueError, match="unknown form 'quat'; expected one of: theta_phi, euler, quaternion, matrix"):
        s2l2.sh2(quaternions(2), form="quat")
    with pytest.raises(ValueError, match="unknown form 'theta_phi'"):
        s2l2.wigner_d2([0.1, 0.2], form="theta_phi")


def test_unknown_field_carries_the_rust_message():
    with pytest.raises(ValueError, match=r"unknown frame field \(expected theta_phi, phi_theta, geodesic, duff"):
        s2l2.frame(directions(2), field="mitsuba")
    with pytest.raises(ValueError, match="the up vector of perspective=X,Y,Z must be three finite numbers"):
        s2l2.frame(directions(2), field="perspective=0,0,0")


def test_wrong_dtype_is_a_type_error():
    with pytest.raises(TypeError, match="has dtype complex128; expected float32 or float64"):
        s2l2.sh2(np.ones((2, 4), dtype=complex))
    with pytest.raises(TypeError, match="has dtype <U1"):
        s2l2.encode(quaternions(2), np.array(["a", "b", "c", "d"]))
    with pytest.raises(TypeError, match="has dtype float16"):
        s2l2.sh2(np.ones(4, dtype=np.float16))


def test_wrong_trailing_shape_is_a_value_error():
    with pytest.raises(ValueError, match=r"`x` must have shape \(\.\.\., 4\) \(quaternions, scalar first, form 'quaternion'\), got \(2, 3\)"):
        s2l2.sh2(np.ones((2, 3)))
    with pytest.raises(ValueError, match=r"must have shape \(\.\.\., 3, 3\)"):
        s2l2.sh2(np.ones((2, 9)), form="matrix")
    with pytest.raises(ValueError, match=r"`second input` must have shape \(\.\.\., 12\)"):
        s2l2.decode(quaternions(2), np.ones((2, 4)))
    with pytest.raises(ValueError, match=r"`w` must have shape \(\.\.\., 3\)"):
        s2l2.frame(np.ones(4), field="duff")


def test_non_unit_and_non_finite_directions_carry_the_rust_message():
    w = directions(4)
    w[2] *= 1.001
    with pytest.raises(ValueError, match=r"direction is not a unit vector: item 2 \(flat index\)"):
        s2l2.encode(w, stokes(4), field="geodesic")
    w[2] = [np.nan, 0, 1]
    with pytest.raises(ValueError, match=r"frame or direction is not finite: item 2"):
        s2l2.frame(w, field="duff")
    # f32 directions are checked at the f32 tolerance (1e-6), f64 at 1e-12.
    u = np.array([0.6, 0.0, 0.8 + 1e-9])
    with pytest.raises(ValueError, match="not a unit vector"):
        s2l2.frame(u, field="duff")
    assert s2l2.frame(u.astype(np.float32), field="duff").shape == (3, 3)
    # check=False takes w as given (the field's formulas, no error).
    assert np.isfinite(s2l2.frame(u, field="duff", check=False)).all()


def test_argument_errors():
    with pytest.raises(TypeError, match="takes a second input"):
        s2l2.encode(quaternions(2), None)
    with pytest.raises(TypeError, match="give form= or field=, not both"):
        s2l2.encode(directions(2), stokes(2), form="upper", field="duff")
    with pytest.raises(TypeError, match="give form="):
        s2l2.frame(directions(2))
    with pytest.raises(ValueError, match="threads must be an integer >= 0"):
        s2l2.sh2(quaternions(2), threads=-1)


def test_the_extension_rejects_bad_buffers_with_exceptions():
    """The Rust side's own checks (behind the package's): lengths, dtypes, contiguity, names."""
    from s2l2 import _s2l2

    a, out = np.zeros(8), np.zeros(30)
    with pytest.raises(ValueError, match="batch length mismatch: o"):
        _s2l2.run_entry("sh2_quaternion", a, None, np.zeros(10))
    with pytest.raises(ValueError, match="batch arity mismatch: a has 7"):
        _s2l2.run_entry("sh2_quaternion", np.zeros(7), None, out)
    with pytest.raises(ValueError, match="unknown kernel; expected one of: sh2_theta_phi"):
        _s2l2.run_entry("sh2_quat", a, None, out)
    with pytest.raises(TypeError, match="expected float32 or float64"):
        _s2l2.run_entry("sh2_quaternion", np.zeros(8, dtype=np.int64), None, out)
    with pytest.raises(TypeError, match="first input's dtype"):
        _s2l2.run_entry("sh2_quaternion", a, None, np.zeros(20, dtype=np.float32))
    with pytest.raises(ValueError, match="not contiguous"):
        _s2l2.run_entry("sh2_quaternion", np.zeros(16)[::2], None, np.zeros(20))
    with pytest.raises(TypeError, match="not writeable"):
        ro = np.zeros(20)
        ro.flags.writeable = False
        _s2l2.run_entry("sh2_quaternion", a, None, ro)


# ---------------------------------------------------------------- zero copy


def test_contiguous_inputs_are_read_in_place_and_others_copied_once():
    q = quaternions(1000)
    assert np.shares_memory(s2l2._flat(q, (1000,), (4,), np.float64), q)
    assert not np.shares_memory(s2l2._flat(q[:, ::-1], (1000,), (4,), np.float64), q)
    assert not np.shares_memory(s2l2._flat(q, (1000,), (4,), np.float32), q)


def test_a_call_on_contiguous_input_allocates_only_its_output():
    n = 200_000
    q, s = quaternions(n), stokes(n)
    out_bytes, in_bytes = n * 12 * 8, n * 8 * 8
    s2l2.encode(q[:10], s[:10])
    tracemalloc.start()
    r = s2l2.encode(q, s)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < out_bytes + in_bytes // 4, (peak, out_bytes)
    # A strided input is copied: the same call then allocates the copy too.
    qs = np.concatenate([q, q], axis=-1)[:, :4]
    tracemalloc.start()
    r2 = s2l2.encode(qs, s)
    peak2 = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak2 >= out_bytes + n * 4 * 8, (peak2, out_bytes)
    np.testing.assert_array_equal(r, r2)
    # The inputs are not written.
    assert np.array_equal(q, qs)


# ---------------------------------------------------------------- threads and the GIL


def test_threads_give_the_same_bits():
    n = 3 * 16384 + 5
    q, s = quaternions(n), stokes(n)
    r1 = s2l2.encode(q, s, threads=1)
    for t in (0, 2, 3):
        np.testing.assert_array_equal(s2l2.encode(q, s, threads=t), r1)
    w = directions(n)
    np.testing.assert_array_equal(s2l2.frame(w, field="geodesic", threads=2), s2l2.frame(w, field="geodesic"))


def need(name):
    """The optional test dependency `name` (pinned in requirements-test.txt), imported;
    missing: a failure under CI, a skip elsewhere."""
    if os.environ.get("CI"):
        return importlib.import_module(name)
    return pytest.importorskip(name)


def assert_stub_matches(module, classes):
    """MODULE.pyi beside the module declares every public function of ``module.__all__``
    with the module's parameter names and defaults, and exactly the classes ``classes``."""
    stub = Path(module.__file__).with_suffix(".pyi")
    tree = ast.parse(stub.read_text(encoding="utf-8"))
    defs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    public = {n for n in module.__all__ if inspect.isfunction(getattr(module, n))}
    assert set(defs) == public, stub
    for name, node in defs.items():
        sig = inspect.signature(getattr(module, name))
        args = node.args.posonlyargs + node.args.args + node.args.kwonlyargs
        assert [a.arg for a in args] == list(sig.parameters), name
        stub_defaults = [ast.literal_eval(d) for d in node.args.defaults] + [
            ast.literal_eval(d) for d in node.args.kw_defaults if d is not None
        ]
        defaults = [p.default for p in sig.parameters.values() if p.default is not inspect.Parameter.empty]
        assert stub_defaults == defaults, name
    assert {n.name for n in tree.body if isinstance(n, ast.ClassDef)} == set(classes), stub


def assert_gil_released(call):
    """Another Python thread runs while `call()` (one long call into Rust) runs: it would
    not get a single iteration in the middle of the call if the GIL were held."""
    span = {}

    def work():
        # One call: apart from microseconds of preparation, [t0, t1] is inside Rust.
        span["t0"] = time.perf_counter()
        call()
        span["t1"] = time.perf_counter()

    th = threading.Thread(target=work)
    ticks = []
    th.start()
    while th.is_alive():
        # sleep releases the GIL; waking up needs it back.
        time.sleep(0.001)
        ticks.append(time.perf_counter())
    th.join()
    t0, t1 = span["t0"], span["t1"]
    mid = [t for t in ticks if t0 + 0.25 * (t1 - t0) < t < t0 + 0.75 * (t1 - t0)]
    assert t1 - t0 > 0.005 and len(mid) > 0, (t1 - t0, len(ticks), len(mid))


def test_the_gil_is_released_during_the_work():
    n = 400_000
    q = quaternions(n)
    s2l2.wigner_d2(q[:10])
    assert_gil_released(lambda: s2l2.wigner_d2(q))


# ---------------------------------------------------------------- round trips and fields


@pytest.mark.parametrize("form", s2l2.FORMS["encode"])
def test_decode_inverts_encode_in_every_form(form):
    e = next(x for x in s2l2.TABLE if (x.kernel, x.form) == ("encode", form))
    x, s = sample(e, 50), stokes(50)
    back = s2l2.decode(x, s2l2.encode(x, s, form=form), form=form)
    np.testing.assert_allclose(back, s, rtol=0, atol=1e-14)
    back32 = s2l2.decode(x.astype(np.float32), s2l2.encode(x.astype(np.float32), s.astype(np.float32), form=form), form=form)
    np.testing.assert_allclose(back32, s, rtol=0, atol=1e-5)


@pytest.mark.parametrize("field", s2l2.FIELDS + ("perspective=0.3,-0.5,0.8",))
def test_every_field_round_trips_and_gives_rotations_with_third_column_w(field):
    w, s = directions(300), stokes(300)
    f = s2l2.frame(w, field=field)
    np.testing.assert_array_equal(f[:, 2, :], w)
    np.testing.assert_allclose(f @ f.swapaxes(1, 2), np.broadcast_to(np.eye(3), (300, 3, 3)), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(f), 1.0, atol=1e-14)
    r = s2l2.encode(w, s, field=field)
    # The field's frames and the matrix form give the same S2L2 vectors.
    np.testing.assert_allclose(r, s2l2.encode(f, s, form="matrix"), atol=1e-13)
    np.testing.assert_allclose(s2l2.decode(w, r, field=field), s, atol=1e-13)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("field", s2l2.FIELDS + ("perspective=0.3,-0.5,0.8",))
def test_stokes_basis_is_the_first_frame_column_bit_for_bit(field, dtype):
    # Random directions, the poles (the south pole is Duff's and the geodesic field's
    # singular point) and the equator, in two leading dimensions.
    w = np.concatenate([directions(97, dtype=dtype),
                        np.array([[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, -1, 0]], dtype=dtype)])
    w = w.reshape(101, 1, 3)
    x = s2l2.stokes_basis(w, field=field)
    assert x.shape == (101, 1, 3) and x.dtype == dtype
    np.testing.assert_array_equal(x, s2l2.frame(w, field=field)[..., 0, :])
    out = np.empty_like(x)
    assert s2l2.stokes_basis(w, field=field, out=out, threads=2) is out
    np.testing.assert_array_equal(out, x)


def test_stokes_basis_defaults_to_duff_and_checks_directions():
    w = directions(8)
    np.testing.assert_array_equal(s2l2.stokes_basis(w), s2l2.frame(w, field="duff")[:, 0, :])
    with pytest.raises(ValueError, match="not a unit vector"):
        s2l2.stokes_basis(2 * w)
    assert np.isfinite(s2l2.stokes_basis(2 * w, check=False)).all()


def test_hemisphere_fields_are_the_table_kernels_bit_for_bit():
    """The batch geodesic and Duff direction kernels select the emitted hemisphere kernel
    by the sign of z (src/batch/mod.rs)."""
    w, s = directions(400), stokes(400)
    up, lo = w[w[:, 2] > 0], w[w[:, 2] < 0]
    for field, lower in (("geodesic", "geodesic_lower"), ("duff", "duff_lower")):
        np.testing.assert_array_equal(
            s2l2.encode(up, s[: len(up)], field=field), s2l2.encode(up, s[: len(up)], form="upper"))
        np.testing.assert_array_equal(
            s2l2.encode(lo, s[: len(lo)], field=field), s2l2.encode(lo, s[: len(lo)], form=lower))


def test_distance_is_the_norm_of_the_difference_and_total():
    a, b = RNG.standard_normal((10, 12)), RNG.standard_normal((10, 12))
    np.testing.assert_allclose(s2l2.distance(a, b), np.linalg.norm(a - b, axis=-1), rtol=1e-15)
    big = np.full(12, 1e300)
    assert abs(s2l2.distance(big, np.zeros(12)) / (1e300 * math.sqrt(12)) - 1) < 1e-15
    nan = np.zeros(12)
    nan[3] = np.nan
    assert np.isnan(s2l2.distance(nan, np.zeros(12)))
    # Encode is linear and norm-preserving (Eq. 19): in one frame, d(r(s), r(t)) = |s − t|.
    q, s, t = quaternions(), stokes(), stokes()
    d0 = s2l2.distance(s2l2.encode(q, s), s2l2.encode(q, t))
    np.testing.assert_allclose(d0, np.linalg.norm(s - t), rtol=1e-14)


# ---------------------------------------------------------------- stubs


def _stub():
    return ast.parse((Path(s2l2.__file__).parent / "__init__.pyi").read_text(encoding="utf-8"))


def _literal(tree, name):
    for node in tree.body:
        if isinstance(node, ast.Assign) and node.targets[0].id == name:
            return tuple(ast.literal_eval(e) for e in node.value.slice.elts)
    raise AssertionError(f"stub has no {name}")


def test_the_stub_lists_the_table_forms_fields_and_functions():
    tree = _stub()
    for k in s2l2.KERNELS:
        camel = "".join(p.capitalize() for p in k.split("_")) + "Form"
        assert _literal(tree, camel) == s2l2.FORMS[k], camel
    assert _literal(tree, "Field") == s2l2.FIELDS
    defs = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    public = {n for n in s2l2.__all__ if callable(getattr(s2l2, n)) and n != "Entry"}
    assert defs == public
    assert (Path(s2l2.__file__).parent / "py.typed").exists()


def test_docstrings_list_the_forms_with_the_table_summaries():
    for e in s2l2.TABLE:
        assert f"``{e.form}``: {e.summary}" in getattr(s2l2, e.kernel).__doc__


def test_the_readme_python_example_runs():
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    section = text.split("## Python", 1)[1]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    exec(compile(code, "README.md", "exec"), {})


def test_the_python_md_examples_run(monkeypatch, tmp_path):
    root = Path(__file__).resolve().parents[2]
    # The examples read docs/kernels/… and tests/data/… from the repository root and write
    # their outputs (aolp_dolp.png) where they run: here, a scratch directory with docs/ and
    # tests/ linked in.
    (tmp_path / "docs").symlink_to(root / "docs")
    (tmp_path / "tests").symlink_to(root / "tests")
    monkeypatch.chdir(tmp_path)
    text = (root / "docs" / "python.md").read_text(encoding="utf-8")
    blocks = [b.split("```", 1)[0] for b in text.split("```python\n")[1:]]
    assert blocks, "docs/python.md has no python example"
    assert any("envmap." in b for b in blocks), "docs/python.md has no s2l2.envmap example"
    for code in blocks:
        exec(compile(code, "docs/python.md", "exec"), {})
    assert (tmp_path / "aolp_dolp.png").stat().st_size > 1000


def test_out_is_written_in_place_and_returned():
    q, s = quaternions(6, 2), stokes(6, 2)
    r = np.empty((6, 2, 12))
    assert s2l2.encode(q, s, out=r) is r
    np.testing.assert_array_equal(r, s2l2.encode(q, s))
    y = np.empty((6, 2, 5), dtype=np.complex64)
    assert s2l2.sh2(q.astype(np.float32), out=y) is y
    np.testing.assert_array_equal(y, s2l2.sh2(q.astype(np.float32)))
    d = np.empty((6, 2))
    assert s2l2.distance(r, np.zeros(12), out=d) is d
    f = np.empty((6, 3, 3))
    w = directions(6)
    np.testing.assert_array_equal(s2l2.frame(w, field="duff", out=f), s2l2.frame(w, field="duff"))
    # No allocation of the output: the call's peak is a small fraction of it.
    n = 200_000
    q, s, r = quaternions(n), stokes(n), np.empty((n, 12))
    s2l2.encode(q, s, out=r)
    tracemalloc.start()
    s2l2.encode(q, s, out=r)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < r.nbytes // 100, (peak, r.nbytes)


def test_a_wrong_out_is_an_error():
    q, s = quaternions(3), stokes(3)
    with pytest.raises(ValueError, match=r"`out` must have shape \(3, 12\) and dtype float64, got \(3, 4\)"):
        s2l2.encode(q, s, out=np.empty((3, 4)))
    with pytest.raises(ValueError, match="and dtype complex128, got"):
        s2l2.sh2(q, out=np.empty((3, 5), dtype=np.complex64))
    with pytest.raises(ValueError, match="C-contiguous and writeable"):
        s2l2.encode(q, s, out=np.empty((12, 3)).T)
    with pytest.raises(TypeError, match="`out` must be a NumPy array"):
        s2l2.encode(q, s, out=[0.0] * 36)
    # An out that overlaps an input is refused by the borrow check, not written.
    r = np.zeros((3, 12))
    with pytest.raises(TypeError, match="already borrowed"):
        s2l2.decode(q, r, out=r.reshape(-1)[:12].reshape(3, 4))
    assert not r.any()

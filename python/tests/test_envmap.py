"""s2l2.envmap: EXR round trips, resampling and synthesis against the CLI (`s2l2 envmap`),
texel directions and frames, errors, threads and the GIL."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import s2l2
from s2l2 import envmap
from test_api import assert_gil_released, assert_stub_matches

RNG = np.random.default_rng(20261214)
ROOT = Path(__file__).resolve().parents[2]


def bits(a):
    """The bit patterns of a float32 array (NaN-proof, ±0 distinguished)."""
    a = np.asarray(a)
    assert a.dtype == np.float32, a.dtype
    return a.view(np.uint32)


def cli() -> Path:
    """The release binary `s2l2` (S2L2_CLI, else $CARGO_TARGET_DIR or target/, release/s2l2).
    CI builds it before the Python step; there a missing binary fails the test."""
    env = os.environ.get("S2L2_CLI")
    if env:
        return Path(env)
    target = Path(os.environ.get("CARGO_TARGET_DIR", "target"))
    p = (target if target.is_absolute() else ROOT / target) / "release" / "s2l2"
    if p.is_file():
        return p
    if os.environ.get("CI"):
        pytest.fail(f"{p} missing: CI builds it (cargo test --workspace --release) before pytest")
    pytest.skip(f"{p} not built (cargo build --release -p s2l2-cli)")


def run_cli(*args):
    r = subprocess.run([str(cli()), "envmap", *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def special_image(h, w, c):
    """Random float32 Stokes data with ±0, ±inf, NaN, subnormals and extremes mixed in."""
    a = RNG.standard_normal((h, w, c, 4)).astype(np.float32) * np.float32(100)
    flat = a.reshape(-1)
    specials = np.array(
        [0.0, -0.0, np.inf, -np.inf, np.nan, 1e-45, -1e-40, 3.4028235e38, -1.1754944e-38],
        dtype=np.float32,
    )
    idx = RNG.choice(flat.size, size=min(flat.size, 4 * specials.size), replace=False)
    flat[idx] = np.resize(specials, idx.size)
    return a


# ---------------------------------------------------------------- EXR round trips


@pytest.mark.parametrize("compression", ["zip", "zips", "piz", "rle", "none"])
@pytest.mark.parametrize(
    "shape, channels, mapping, stored",
    [
        ((3, 7, 3), None, "equirect", "equirect:theta_phi"),
        ((4, 24, 1), None, "cube", "cube:cubemap"),
        ((5, 5, 2), ("U", "V"), None, None),
        ((2, 4, 1), ("Y",), "hemispheres:geodesic", "hemispheres:geodesic"),
    ],
)
def test_write_then_read_is_bit_for_bit(tmp_path, compression, shape, channels, mapping, stored):
    a = special_image(*shape)
    p = tmp_path / "m.exr"
    envmap.write_exr(p, a, mapping, channels=channels, compression=compression)
    back = envmap.read_exr(p)
    assert back.data.shape == a.shape and back.data.dtype == np.float32
    np.testing.assert_array_equal(bits(back.data), bits(a))
    assert back.mapping == stored
    assert back.channels == (tuple(channels) if channels else ("R", "G", "B") if shape[2] == 3 else ("Y",))
    # Unpacks as a tuple, and a str path works as a Path does.
    data, m, names = envmap.read_exr(str(p))
    np.testing.assert_array_equal(bits(data), bits(a))


def test_write_float64_rounds_to_float32_and_half_is_within_its_rounding(tmp_path):
    a = RNG.uniform(-4, 4, (6, 12, 3, 4))
    envmap.write_exr(tmp_path / "d.exr", a)
    np.testing.assert_array_equal(bits(envmap.read_exr(tmp_path / "d.exr").data), bits(a.astype(np.float32)))
    # A strided input is the same as its contiguous copy.
    envmap.write_exr(tmp_path / "s.exr", a[:, ::2])
    np.testing.assert_array_equal(envmap.read_exr(tmp_path / "s.exr").data, a[:, ::2].astype(np.float32))
    envmap.write_exr(tmp_path / "h.exr", a, half=True, compression="piz", threads=2)
    h = envmap.read_exr(tmp_path / "h.exr").data.astype(np.float64)
    # f16 round to nearest: relative error <= 2^-11 in the normal range (|a| >= 2^-14).
    normal = np.abs(a) >= 2.0**-14
    assert np.all(np.abs(h - a)[normal] <= np.abs(a)[normal] * 2.0**-11)
    assert np.all(np.abs(h - a)[~normal] <= 2.0**-25)


# ---------------------------------------------------------------- against the CLI

CASES = [
    # source spec, source size, field kind, target spec, target size, method, filter
    ("equirect", (64, 32), "rayleigh", "cube", (96, 16), "s2l2", "bilinear"),
    ("equirect", (64, 32), "rayleigh", "cube", (96, 16), "naive", "bilinear"),
    ("cube", (96, 16), "axial", "equirect:duff", (64, 32), "s2l2", "nearest"),
    ("octahedral", (32, 32), "rayleigh", "mirrorball", (24, 24), "s2l2", "box"),
    ("hemispheres", (64, 32), "uniform", "perspective/forward=0,1,0.2/up=0,0,1/fov=70", (40, 30), "naive", "box"),
    ("mirrorball:theta_phi", (30, 30), "rayleigh", "octahedral:duff", (20, 20), "naive", "nearest"),
]


@pytest.mark.parametrize("src, src_size, kind, dst, dst_size, method, filt", CASES, ids=lambda v: str(v))
def test_synth_and_resample_equal_the_cli(tmp_path, src, src_size, kind, dst, dst_size, method, filt):
    sun, axis = (0.3, -0.5, 0.7), (0.2, 0.9, 0.1)
    w, h = src_size
    a = envmap.synth(src, src_size, kind=kind, sun=sun, axis=axis, s3=-0.25)
    # synth = `s2l2 envmap synth`, bit for bit (and the file's spec is the canonical one).
    run_cli(
        "synth", "--mapping", src, "--size", f"{w}x{h}", "--field-kind", kind,
        "--sun", ",".join(map(str, sun)), "--axis", ",".join(map(str, axis)), "--s3", "-0.25",
        "--threads", "1", tmp_path / "cli_src.exr",
    )
    cli_src = envmap.read_exr(tmp_path / "cli_src.exr")
    np.testing.assert_array_equal(bits(a), bits(cli_src.data))
    assert cli_src.mapping == envmap.parse(src)
    # resample = `s2l2 envmap convert` on the file that write_exr wrote (2 threads there, 1 here).
    envmap.write_exr(tmp_path / "src.exr", a, src)
    tw, th = dst_size
    run_cli(
        "convert", tmp_path / "src.exr", "--to", dst, "--size", f"{tw}x{th}", "--method", method,
        "--filter", filt, "--threads", "2", tmp_path / "out.exr",
    )
    expected = envmap.read_exr(tmp_path / "out.exr")
    got = envmap.resample(a, src, dst, dst_size, method=method, filter=filt)
    assert got.shape == (th, tw, 3, 4) and got.dtype == np.float32
    np.testing.assert_array_equal(bits(got), bits(expected.data))
    assert expected.mapping == envmap.parse(dst)
    # The float64 input rounds to the same float32 map.
    np.testing.assert_array_equal(
        bits(envmap.resample(a.astype(np.float64), src, dst, dst_size, method=method, filter=filt)),
        bits(got),
    )


def test_one_channel_synth_equals_the_cli(tmp_path):
    run_cli("synth", "--mapping", "cube:geodesic", "--size", "48x8", "--channels", "y", "--threads", "1", tmp_path / "y.exr")
    got = envmap.synth("cube:geodesic", (48, 8), channels=("Y",))
    back = envmap.read_exr(tmp_path / "y.exr")
    assert back.channels == ("Y",)
    np.testing.assert_array_equal(bits(got), bits(back.data))


def test_s2l2_beats_naive_against_the_analytic_sky():
    """The README's Rust example: octahedral (geodesic) → equirect (θφ); folded taps mix
    very different frames, which only the naive method averages."""
    src = envmap.synth("octahedral", (64, 64), sun=(0.0, 0.6, 0.8), channels=("Y",))
    truth = envmap.synth("equirect", (128, 64), sun=(0.0, 0.6, 0.8), channels=("Y",))
    err = {m: np.abs(envmap.resample(src, "octahedral", "equirect", (128, 64), method=m) - truth).max() for m in ("s2l2", "naive")}
    assert err["s2l2"] < 1e-2 and err["naive"] > 0.3, err


def test_resample_does_not_depend_on_threads():
    a = envmap.synth("equirect", (128, 64))
    one = envmap.resample(a, "equirect", "octahedral", (64, 64))
    for t in (0, 3):
        np.testing.assert_array_equal(bits(envmap.resample(a, "equirect", "octahedral", (64, 64), threads=t)), bits(one))


@pytest.mark.parametrize("method", ["s2l2", "naive"])
@pytest.mark.parametrize("filt", ["bilinear", "nearest"])
@pytest.mark.parametrize("src_spec,src_size,dst_spec,dst_size", [
    ("equirect", (64, 32), "cube", (96, 16)),
    ("cube", (96, 16), "equirect", (64, 32)),
    ("octahedral", (32, 32), "equirect:duff", (48, 24)),
])
def test_a_plan_gives_resample_bits(method, filt, src_spec, src_size, dst_spec, dst_size):
    """Plan.apply equals resample bit for bit, for every map of the planned shape."""
    plan = envmap.Plan(src_spec, dst_spec, src_size, dst_size, 3, method=method, filter=filt, threads=2)
    assert plan.nbytes == 76 * dst_size[0] * dst_size[1]
    for sun in [(0.0, 0.6, 0.8), (0.6, 0.0, 0.8)]:
        a = envmap.synth(src_spec, src_size, sun=sun, channels=("R", "G", "B"))
        a[..., 3] = np.linspace(-0.3, 0.3, a[..., 3].size, dtype=np.float32).reshape(a[..., 3].shape)
        want = envmap.resample(a, src_spec, dst_spec, dst_size, method=method, filter=filt)
        np.testing.assert_array_equal(bits(plan.apply(a)), bits(want))
        # Into a reused array, every texel written (NaN before).
        out = np.full(want.shape, np.nan, np.float32)
        assert plan.apply(a, out=out) is out
        np.testing.assert_array_equal(bits(out), bits(want))


def test_a_plan_refuses_other_shapes_and_the_box_filter():
    plan = envmap.Plan("equirect", "cube", (32, 16), (24, 4))
    with pytest.raises(ValueError, match="the plan is for"):
        plan.apply(np.zeros((16, 33, 1, 4), np.float32))
    with pytest.raises(ValueError, match="the plan is for"):
        plan.apply(np.zeros((16, 32, 2, 4), np.float32))
    with pytest.raises(ValueError, match="at most four taps"):
        envmap.Plan("equirect", "cube", (32, 16), (24, 4), filter="box")
    with pytest.raises(ValueError, match="channels"):
        envmap.Plan("equirect", "cube", (32, 16), (24, 4), 0)
    a = np.zeros((16, 32, 1, 4), np.float32)
    for bad, err, msg in [
        (np.zeros((4, 24, 1, 4), np.float64), ValueError, "dtype float32"),
        (np.zeros((4, 24, 2, 4), np.float32), ValueError, "must have shape"),
        (np.zeros((24, 4, 1, 4), np.float32).transpose(1, 0, 2, 3), ValueError, "C-contiguous"),
        (np.zeros((4, 24, 1, 4), np.float32).tolist(), TypeError, "NumPy array"),
    ]:
        with pytest.raises(err, match=msg):
            plan.apply(a, out=bad)
    ro = np.zeros((4, 24, 1, 4), np.float32)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="writeable"):
        plan.apply(a, out=ro)
    # A source and target of one shape in one buffer: refused, not read while written.
    same = envmap.Plan("equirect", "equirect", (32, 16), (32, 16))
    with pytest.raises(ValueError, match="overlaps"):
        same.apply(a, out=a)


# ---------------------------------------------------------------- directions and frames

SPECS = [
    ("equirect", (16, 8)),
    ("equirect:duff", (16, 8)),
    ("cube", (24, 4)),
    ("cube:theta_phi", (24, 4)),
    ("cross", (16, 12)),
    ("cross:geodesic", (8, 6)),
    ("mirrorball", (9, 9)),
    ("octahedral", (8, 8)),
    ("hemispheres", (16, 8)),
    ("perspective/forward=1,2,3/up=0,0,1/fov=60", (7, 5)),
    ("perspective/forward=0,0,-1/up=0,1,0/fov=45:geodesic", (6, 6)),
]


@pytest.mark.parametrize("spec, size", SPECS)
def test_directions_are_unit_and_frames_are_rotations_about_the_travel_direction(spec, size):
    d = envmap.directions(spec, size)
    f = envmap.frames(spec, size)
    w, h = size
    assert d.shape == (h, w, 3) and f.shape == (h, w, 3, 3) and d.dtype == f.dtype == np.float64
    inside = ~np.isnan(d[..., 0])
    assert inside.any()
    assert np.array_equal(np.isnan(d).any(-1), ~inside) and np.array_equal(np.isnan(f).any((-1, -2)), ~inside)
    dd, ff = d[inside], f[inside]
    np.testing.assert_allclose(np.linalg.norm(dd, axis=-1), 1.0, rtol=0, atol=1e-14)
    # f[..., j, :] is column j: F = f^T; F^T F = I and det F = +1.
    mats = np.swapaxes(ff, -1, -2)
    np.testing.assert_allclose(np.einsum("nki,nkj->nij", mats, mats), np.broadcast_to(np.eye(3), mats.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(mats), 1.0, atol=1e-14)
    # The third column is the direction of travel −d, exactly.
    np.testing.assert_array_equal(ff[:, 2, :], -dd)
    # The same frames as s2l2.frame of the spec's field at −d.
    field = envmap.parse(spec).rsplit(":", 1)[1]
    np.testing.assert_allclose(ff, s2l2.frame(-dd, field=field), rtol=0, atol=1e-15)


@pytest.mark.parametrize("spec, size", [("cross", (64, 48)), ("equirect:duff", (33, 17)), ("mirrorball", (21, 21))])
def test_directions_and_frames_do_not_depend_on_threads(spec, size):
    for fn in (envmap.directions, envmap.frames):
        one = fn(spec, size)
        for t in (0, 2, 3):
            np.testing.assert_array_equal(fn(spec, size, threads=t), one)
    with pytest.raises(ValueError, match="threads must be an integer >= 0"):
        envmap.frames("cross", (8, 6), threads=-1)


def test_directions_release_the_gil():
    assert_gil_released(lambda: envmap.frames("equirect", (1024, 512)))


def test_directions_follow_the_documented_layouts():
    # Equirect: φ = 2π x / w to the right, θ = π y / h down from +z, at the pixel centres.
    w, h = 16, 8
    phi = 2 * np.pi * (np.arange(w) + 0.5) / w
    theta = np.pi * (np.arange(h) + 0.5) / h
    t, p = np.meshgrid(theta, phi, indexing="ij")
    expected = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1)
    np.testing.assert_allclose(envmap.directions("equirect", (w, h)), expected, atol=1e-15)
    # Mirror ball: centre d = −z; the texels whose centre lies outside the disc are NaN.
    n = 9
    d = envmap.directions("mirrorball", (n, n))
    np.testing.assert_allclose(d[n // 2, n // 2], [0, 0, -1], atol=1e-15)
    u = 2 * (np.arange(n) + 0.5) / n - 1
    outside = u[None, :] ** 2 + u[:, None] ** 2 > 1
    assert np.array_equal(np.isnan(d[..., 0]), outside)
    # Cube strip: the centre of face k looks along +x, −x, +y, −y, +z, −z.
    c = envmap.directions("cube", (12, 2))
    axes = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    for k, ax in enumerate(axes):
        centre = c[:, 2 * k : 2 * k + 2].sum((0, 1))
        np.testing.assert_allclose(centre / np.linalg.norm(centre), ax, atol=1e-15)
    # Cross (polarsh): +z above +y, then −x +y +x −y, then −z; six blocks map nowhere.
    c = envmap.directions("cross", (8, 6))
    for (col, row), ax in zip([(2, 1), (0, 1), (1, 1), (3, 1), (1, 0), (1, 2)], axes):
        centre = c[2 * row : 2 * row + 2, 2 * col : 2 * col + 2].sum((0, 1))
        np.testing.assert_allclose(centre / np.linalg.norm(centre), ax, atol=1e-15)
    assert np.isnan(c[..., 0]).sum() == 6 * 4
    # Perspective: x̂ of the standard field is the image's right, forward × up (Mitsuba).
    f = envmap.frames("perspective/forward=1,0,0/up=0,0,1/fov=90", (3, 3))
    np.testing.assert_allclose(f[1, 1], [[0, -1, 0], [0, 0, 1], [-1, 0, 0]], atol=1e-15)


def test_perspective_texels_match_mitsubas_sensor():
    """tests/data/peer_mitsuba_perspective.csv (Mitsuba 3's sensor.sample_ray, f32): at the
    texel centres among its rows, our viewing directions are Mitsuba's rays, and the x axis
    of the standard field's Stokes frame is normalize(d × up′) with Mitsuba's camera up′."""
    path = ROOT / "tests" / "data" / "peer_mitsuba_perspective.csv"
    rows = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    checked = 0
    for fx, fy, fz, ux, uy, uz, fov, w, h, x, y, dx, dy, dz, vx, vy, vz in rows.tolist():
        i, j = x - 0.5, y - 0.5
        if i != int(i) or j != int(j) or not (0 <= i < w and 0 <= j < h):
            continue
        spec = f"perspective/forward={fx!r},{fy!r},{fz!r}/up={ux!r},{uy!r},{uz!r}/fov={fov!r}"
        d = envmap.directions(spec, (int(w), int(h)))[int(j), int(i)]
        peer = np.array([dx, dy, dz]) / np.linalg.norm([dx, dy, dz])
        assert np.arccos(min(1.0, d @ peer)) < 1e-6, (spec, x, y, d, peer)
        xh = envmap.frames(spec, (int(w), int(h)))[int(j), int(i), 0]
        c = np.cross(d, [vx, vy, vz])
        np.testing.assert_allclose(xh, c / np.linalg.norm(c), atol=1e-6)
        checked += 1
    assert checked >= 10, checked


# ---------------------------------------------------------------- errors


ERRORS = [
    (lambda: envmap.parse("fisheye"), ValueError, 'mapping "fisheye": unknown mapping "fisheye" (expected equirect'),
    (lambda: envmap.parse("cube:nope"), ValueError, "unknown frame field"),
    (lambda: envmap.parse("perspective/up=2,0,0"), ValueError, "up is parallel to forward"),
    (lambda: envmap.directions("cube", (10, 2)), ValueError, "size 10x2"),
    (lambda: envmap.frames("hemispheres", (8, 8)), ValueError, "size 8x8"),
    (lambda: envmap.directions("equirect", (1 << 15, 1 << 14)), ValueError, "exceeds the limit of 268435456 pixels"),
    (lambda: envmap.directions("equirect", (16, 0)), ValueError, "(width, height) with positive integers"),
    (lambda: envmap.directions("equirect", (16.0, 8)), ValueError, "(width, height) with positive integers"),
    (lambda: envmap.synth("equirect", (8, 4), kind="cloudy"), ValueError, 'unknown kind "cloudy" (expected rayleigh, uniform or axial)'),
    (lambda: envmap.synth("equirect", (8, 4), sun=(0, 0, 0)), ValueError, "sun [0.0, 0.0, 0.0] is not a non-zero finite vector"),
    (lambda: envmap.synth("equirect", (8, 4), kind="uniform", s3=2), ValueError, "s3 2 is not in [-1, 1]"),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4)), "equirect", "cube", (8, 8)), ValueError, "to_mapping \"cube\", size 8x8: a cube map is 6n x n (a strip of six square faces), not 8x8"),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4)), "cube", "equirect", (8, 4)), ValueError, 'from_mapping "cube", size 8x4'),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4)), "equirect", "cube", (12, 2), method="fast"), ValueError, 'unknown method "fast"'),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4)), "equirect", "cube", (12, 2), filter="cubic"), ValueError, 'unknown filter "cubic"'),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 3)), "equirect", "cube", (12, 2)), ValueError, "must have shape (H, W, C, 4)"),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4), dtype=np.float16), "equirect", "cube", (12, 2)), TypeError, "dtype float16"),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4)), "equirect", "cube", (12, 2), threads=-1), ValueError, "threads must be"),
    (lambda: envmap.resample(np.zeros((4, 8, 1, 4)), 3, "cube", (12, 2)), TypeError, "`from_mapping` must be a str"),
]


def test_polarsh_stokes_sets_read_and_write(tmp_path):
    """polarsh's four-file sets (tests/data/polarsh, polarsh's own cathedral_64 cross):
    read as the Rust reader reads them; written and read back bit for bit; the CLI reads
    what Python wrote."""
    pattern = ROOT / "tests" / "data" / "polarsh" / "cathedral_64_s%d.exr"
    m = envmap.read_exr(pattern)
    assert m.data.shape == (192, 256, 3, 4) and m.mapping is None and m.channels == ("R", "G", "B")
    # Outside the six faces polarsh writes zeros; every face texel is lit.
    lit = ~np.isnan(envmap.directions("cross", (256, 192))[..., 0])
    assert np.array_equal(m.data[..., 0, 0] > 0, lit)
    out = tmp_path / "copy_s%d.exr"
    envmap.write_exr(out, m.data, "cross")
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"copy_s{k}.exr" for k in range(4)]
    back = envmap.read_exr(out)
    assert back.mapping == "cross:cubemap" and np.array_equal(bits(back.data), bits(m.data))
    eq = tmp_path / "eq.exr"
    r = subprocess.run([cli(), "envmap", "convert", str(out), "--to", "equirect", "--size", "64x32", str(eq)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    np.testing.assert_array_equal(envmap.read_exr(eq).data, envmap.resample(m.data, "cross", "equirect", (64, 32)))
    for bad in ("two_%d_%d.exr", "none.exr"):
        with pytest.raises((ValueError, OSError)):
            envmap.read_exr(tmp_path / bad)
    with pytest.raises(ValueError, match="exactly one %d"):
        envmap.read_exr(tmp_path / "two_%d_%d.exr")


@pytest.mark.parametrize("call, exc, message", ERRORS, ids=lambda v: v if isinstance(v, str) else "")
def test_errors_carry_the_rust_messages(call, exc, message):
    with pytest.raises(exc) as e:
        call()
    assert message in str(e.value), str(e.value)


def test_file_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.exr"):
        envmap.read_exr(tmp_path / "missing.exr")
    (tmp_path / "text.exr").write_bytes(b"not an image")
    with pytest.raises(ValueError, match="not a readable OpenEXR file"):
        envmap.read_exr(tmp_path / "text.exr")
    with pytest.raises(OSError, match="no-such-folder"):
        envmap.write_exr(tmp_path / "no-such-folder" / "a.exr", np.zeros((2, 4, 1, 4)))
    a = np.zeros((2, 4, 1, 4), dtype=np.float32)
    a[1, 3, 0, 2] = 7e4
    with pytest.raises(ValueError, match=r"S2\.Y at \(3, 1\) is 70000, beyond the half-float range"):
        envmap.write_exr(tmp_path / "h.exr", a, half=True)
    with pytest.raises(ValueError, match='unknown compression "lzw"'):
        envmap.write_exr(tmp_path / "c.exr", a, compression="lzw")
    with pytest.raises(ValueError, match=r"channel name \"S.0\" is empty or contains '.'"):
        envmap.write_exr(tmp_path / "n.exr", a, channels=["S.0"])
    with pytest.raises(ValueError, match="give `channels`"):
        envmap.write_exr(tmp_path / "n.exr", np.zeros((2, 4, 2, 4)))
    with pytest.raises(ValueError, match='mapping "cube", size 4x2'):
        envmap.write_exr(tmp_path / "m.exr", a, "cube")
    # A failed write leaves nothing behind.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["text.exr"]


def test_the_gil_is_released_during_a_resample():
    a = envmap.synth("equirect", (256, 128))
    assert_gil_released(lambda: envmap.resample(a, "equirect", "cube", (1536, 256)))


def test_the_stub_matches_the_module():
    """envmap.pyi declares every public function with the module's parameters and defaults."""
    assert_stub_matches(envmap, {"ExrMap", "Plan"})
    assert "envmap" in s2l2.__all__ and s2l2.envmap is envmap

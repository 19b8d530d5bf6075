"""s2l2.mitsuba against Mitsuba 3 itself (pip's mitsuba 3.9.1, variant
scalar_spectral_polarized): the scene of the committed fixture (tests/reference/
mitsuba_envmap.py: a polarizer plate and a gold sphere under a smooth sky, views A and B)
rendered live, read by from_mitsuba, compared with the fixture EXRs, with Mitsuba's rays,
and carried from view A into view B by s2l2.envmap.resample against Mitsuba's render of B.
Under CI a missing Mitsuba fails the suite; elsewhere it is skipped."""

import importlib
import sys

import numpy as np
import pytest

import s2l2
from s2l2 import envmap
from s2l2 import mitsuba as smi
from oracle_rules import ROOT
from test_api import assert_stub_matches, need

FIXTURE = ROOT / "tests" / "data" / "envmap"


@pytest.fixture(scope="module")
def scenes():
    """{view: (scene, bitmap, tensor)} of the fixture's scene rendered live, float32 film."""
    mi = need("mitsuba")
    sys.path.insert(0, str(ROOT / "tests" / "reference"))
    try:
        fixture = importlib.import_module("mitsuba_envmap")
    finally:
        sys.path.pop(0)
    mi.set_variant(fixture.VARIANT)
    out = {}
    for name, view in (("a", fixture.VIEW_A), ("b", fixture.VIEW_B)):
        d, _ = fixture.scene_dict(fixture.camera(np.zeros(3), *view), "float32")
        scene = mi.load_dict(d)
        tensor = mi.render(scene, seed=0)
        out[name] = (scene, scene.sensors()[0].film().bitmap(), tensor)
    return out


def test_a_live_render_is_read_as_the_fixture_file(scenes):
    for view in ("a", "b"):
        scene, bitmap, tensor = scenes[view]
        got = smi.from_mitsuba(bitmap, scene.sensors()[0])
        want = envmap.read_exr(FIXTURE / f"mitsuba_view_{view}.exr")
        assert got.channels == want.channels == ("R", "G", "B")
        assert got.data.dtype == np.float32 and got.data.shape == want.data.shape
        # Mitsuba's own EXR reader of the fixture, bit for bit ours.
        f = smi.from_mitsuba(need("mitsuba").Bitmap(str(FIXTURE / f"mitsuba_view_{view}.exr")))
        np.testing.assert_array_equal(f.data.view(np.uint32), want.data.view(np.uint32))
        assert f.mapping is None
        # The live render is the fixture's up to the last bits of float32 rendering: the
        # pip wheel's ray tracing picks its vector ISA at run time, and a CPU without
        # AVX-512 (an AMD EPYC here) moves 30% of the values by up to 1.2e-6 of the
        # largest; a misread (a channel, a flip, a frame) moves them by O(1).
        scale = float(np.abs(want.data).max())
        np.testing.assert_allclose(got.data, want.data, rtol=0, atol=1e-5 * scale)
        # mi.render's tensor, named by the sensor's film, bit for bit the bitmap's.
        t = smi.from_mitsuba(tensor, scene.sensors()[0])
        np.testing.assert_array_equal(t.data, got.data)
        assert t.mapping == got.mapping


def test_the_sensor_mapping_gives_mitsubas_rays(scenes):
    """directions(sensor_mapping(sensor)) is sensor.sample_ray's direction at every pixel
    centre (float32 rays: 1e-6)."""
    mi = need("mitsuba")
    for view in ("a", "b"):
        scene = scenes[view][0]
        sensor = scene.sensors()[0]
        w, h = sensor.film().size()
        mapping = smi.sensor_mapping(sensor)
        assert mapping == envmap.parse(mapping) and mapping.startswith("perspective/")
        d = envmap.directions(mapping, (w, h))
        worst = 0.0
        for y in range(h):
            for x in range(w):
                ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f((x + 0.5) / w, (y + 0.5) / h),
                                           mi.Point2f(0.5, 0.5))
                worst = max(worst, float(np.abs(np.array(ray.d) - d[y, x]).max()))
        assert worst < 1e-6, (view, worst)


def aolp(s):
    return np.degrees(0.5 * np.arctan2(s[..., 2], s[..., 1]))


def test_view_a_resampled_into_view_b_matches_mitsubas_render_of_b(scenes):
    """Frame-free: from_mitsuba(A) resampled (S2L2, bilinear) into B's camera reproduces
    Mitsuba's render of B on the polarizer plate (fully polarized, the same light in both)
    where every tap in A is plate: AoLP within 0.1°, DoLP within 1e-3 (as tests/envmap_exr.rs).
    Shown failing: written in the θφ field instead of B's camera field, the AoLP misses by
    more than 10°."""
    a = smi.from_mitsuba(scenes["a"][1], scenes["a"][0].sensors()[0])
    b = smi.from_mitsuba(scenes["b"][1], scenes["b"][0].sensors()[0])
    h, w = b.data.shape[:2]
    pure_a = (np.hypot(a.data[..., 1], a.data[..., 2]) > 0.999 * a.data[..., 0]).all(axis=2)
    # B's texels whose bilinear taps in A are all fully polarized (1 after resampling the mask).
    mask = np.repeat(pure_a[:, :, None, None], 4, axis=3).astype(np.float32)
    ab = envmap.resample(mask, a.mapping, b.mapping, (w, h), method="naive")
    plate_b = (np.hypot(b.data[..., 1], b.data[..., 2]) > 0.999 * b.data[..., 0]).all(axis=2)
    keep = (ab[..., 0, 0] == 1.0) & plate_b
    assert keep.sum() > 40, keep.sum()
    for to, ok in ((b.mapping, True), (b.mapping.split(":")[0] + ":theta_phi", False)):
        got = envmap.resample(a.data, a.mapping, to, (w, h))[keep]
        want = b.data[keep]
        e = np.abs((aolp(got) - aolp(want) + 90.0) % 180.0 - 90.0).max()
        dolp = np.abs(np.hypot(got[..., 1], got[..., 2]) / got[..., 0] - 1.0).max()
        print(f"A -> B ({to.split(':')[-1][:10]} field): {keep.sum()} plate texels, AoLP error {e:.4f} deg, |DoLP - 1| {dolp:.2e}")
        if ok:
            assert e < 0.1 and dolp < 1e-3, (e, dolp)
        else:
            assert e > 10.0, e


def test_to_mitsuba_is_mitsubas_layout_and_round_trips(scenes, tmp_path):
    mi = need("mitsuba")
    scene, bitmap, _ = scenes["a"]
    a = smi.from_mitsuba(bitmap, scene.sensors()[0])
    out = smi.to_mitsuba(a.data, mapping=a.mapping)
    st = out.struct_()
    names = [st[i].name for i in range(out.channel_count())]
    st0 = bitmap.struct_()
    assert names == [st0[i].name for i in range(bitmap.channel_count())]
    arr, ref = np.array(out, copy=False), np.array(bitmap, copy=False)
    np.testing.assert_array_equal(arr[..., 3:], ref[..., 3:])  # S0.R … S3.B
    np.testing.assert_array_equal(arr[..., :3], ref[..., 3:6])  # the plain channels: s0
    assert np.abs(ref[..., :3] - ref[..., 3:6]).max() < 1e-5 * ref[..., 3:6].max()
    back = smi.from_mitsuba(out)
    np.testing.assert_array_equal(back.data, a.data)
    path = tmp_path / "a.exr"
    out.write(str(path))
    r = envmap.read_exr(path)
    np.testing.assert_array_equal(r.data, a.data)
    assert r.mapping == a.mapping and r.channels == ("R", "G", "B")
    mono = smi.to_mitsuba(a.data[:, :, :1], channels=["Y"])
    assert mono.channel_count() == 5 and smi.from_mitsuba(mono).channels == ("Y",)


def test_stokes_basis_is_mitsubas(scenes):
    """s2l2.stokes_basis (the Duff field's x̂) against mi.mueller.stokes_basis, float32, at
    random directions, both poles and the equator."""
    mi = need("mitsuba")
    rng = np.random.default_rng(7)
    w = rng.standard_normal((300, 3))
    w = np.concatenate([w, [[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, 1, 0], [0.6, 0, -0.8]]])
    w = (w / np.linalg.norm(w, axis=1, keepdims=True)).astype(np.float32)
    want = np.array([list(mi.mueller.stokes_basis(mi.Vector3f(*map(float, v)))) for v in w],
                    dtype=np.float32)
    got = s2l2.stokes_basis(w)
    np.testing.assert_allclose(got, want, rtol=0, atol=4e-7)


def test_errors(scenes):
    mi = need("mitsuba")
    with pytest.raises(ValueError, match="no Stokes channels"):
        smi.from_mitsuba(mi.Bitmap(np.zeros((2, 3, 3), dtype=np.float32)))
    with pytest.raises(ValueError, match="give `channels`"):
        smi.from_mitsuba(np.zeros((2, 3, 7), dtype=np.float32))
    with pytest.raises(ValueError, match="missing"):
        smi.from_mitsuba(np.zeros((2, 3, 3)), channels=["S0.R", "S1.R", "S2.R"])
    with pytest.raises(ValueError, match="perspective"):
        smi.sensor_mapping(mi.load_dict({"type": "orthographic"}))
    with pytest.raises(ValueError, match="not a rotation"):
        smi.sensor_mapping(mi.load_dict({"type": "perspective", "to_world": mi.ScalarTransform4f().scale([1, -1, 1])}))
    with pytest.raises(ValueError, match=r"\(H, W, C, 4\)"):
        smi.to_mitsuba(np.zeros((2, 3, 4)))


def test_the_stub_matches_the_module():
    assert_stub_matches(smi, set())

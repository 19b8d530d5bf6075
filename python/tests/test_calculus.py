"""Stokes and Mueller calculus of the s2l2 package (rotate_stokes, rotate_mueller, lift,
rotate_stokes_basis) against formulas written here in NumPy: Eq. (2)'s e^{−2iψ} under
F → F R_z(ψ), the rotator matrices, Mitsuba 3's rotate_stokes_basis, and the defining
identity of the 12×12 operator through s2l2.encode."""

import numpy as np
import pytest

import s2l2
from test_api import directions, frames_of, quaternions, stokes

RNG = np.random.default_rng(20261217)
TOL = {np.float64: 1e-13, np.float32: 2e-5}


def rz(psi):
    """R_z(ψ) as matrices (rows, columns)."""
    c, s, z, o = np.cos(psi), np.sin(psi), np.zeros_like(psi), np.ones_like(psi)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def turned(cols, psi):
    """The frame F R_z(ψ), as columns, of the frame F given as columns."""
    return np.swapaxes(np.swapaxes(cols, -1, -2) @ rz(psi), -1, -2)


def rotator(psi):
    """The Mueller matrix of the change from F to F R_z(ψ): s1 + i s2 ↦ e^{−2iψ}(s1 + i s2)."""
    c, s = np.cos(2 * psi), np.sin(2 * psi)
    m = np.zeros(np.shape(psi) + (4, 4))
    m[..., 0, 0] = m[..., 3, 3] = 1
    m[..., 1, 1], m[..., 1, 2], m[..., 2, 1], m[..., 2, 2] = c, s, -s, c
    return m


def frames(n):
    return frames_of(quaternions(n))


def close(a, b, dtype=np.float64):
    assert a.dtype == dtype
    np.testing.assert_allclose(a, b, rtol=0, atol=TOL[dtype] * max(1.0, np.abs(b).max()))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_rotate_stokes_is_eq_2(dtype):
    n = 500
    f, psi, s = frames(n), RNG.uniform(-np.pi, np.pi, n), stokes(n)
    got = s2l2.rotate_stokes(s.astype(dtype), f.astype(dtype), turned(f, psi).astype(dtype))
    z = (s[:, 1] + 1j * s[:, 2]) * np.exp(-2j * psi)
    close(got, np.stack([s[:, 0], z.real, z.imag, s[:, 3]], -1), dtype)


def test_rotate_mueller_is_the_change_of_frames():
    n = 300
    a, b = frames(n), frames(n)
    pa, pb = RNG.uniform(-np.pi, np.pi, n), RNG.uniform(-np.pi, np.pi, n)
    a2, b2 = turned(a, pa), turned(b, pb)
    m = RNG.standard_normal((n, 4, 4))
    got = s2l2.rotate_mueller(m, a, a2, b, b2)
    close(got, rotator(pb) @ m @ rotator(-pa))
    # The same through Stokes vectors: into in_old, through m, into out_new.
    s = stokes(n)
    via = s2l2.rotate_stokes(np.einsum("nij,nj->ni", m, s2l2.rotate_stokes(s, a2, a)), b, b2)
    close(np.einsum("nij,nj->ni", got, s), via)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_lift_is_the_operator_on_s2l2_vectors(dtype):
    n = 200
    f, g, m, s = frames(n), frames(n), RNG.standard_normal((n, 4, 4)), stokes(n)
    l = s2l2.lift(m.astype(dtype), f.astype(dtype), g.astype(dtype))
    assert l.shape == (n, 12, 12)
    r = s2l2.encode(f, s, form="matrix")
    want = s2l2.encode(g, np.einsum("nij,nj->ni", m, s), form="matrix")
    close(np.einsum("nij,nj->ni", l.astype(np.float64), r).astype(dtype), want, dtype)


def test_lift_is_frame_free():
    n = 100
    f, g, m = frames(n), frames(n), RNG.standard_normal((n, 4, 4))
    f2, g2 = turned(f, RNG.uniform(-3, 3, n)), turned(g, RNG.uniform(-3, 3, n))
    close(s2l2.lift(s2l2.rotate_mueller(m, f, f2, g, g2), f2, g2), s2l2.lift(m, f, g))


def mitsuba_rotate_stokes_basis(forward, current, target):
    """Mitsuba 3's mueller.rotate_stokes_basis, written from its definition: rotator(θ) with
    θ the angle from current to target, negative where forward · (current × target) < 0, and
    rotator(θ) = [[1, 0, 0, 0], [0, c, s, 0], [0, −s, c, 0], [0, 0, 0, 1]], (c, s) = (cos 2θ, sin 2θ)."""
    cross = np.cross(current, target)
    theta = np.arctan2(np.linalg.norm(cross, axis=-1), np.einsum("ni,ni->n", current, target))
    theta = np.where(np.einsum("ni,ni->n", forward, cross) < 0, -theta, theta)
    return rotator(theta)


def test_rotate_stokes_basis_is_mitsubas():
    n = 400
    w = directions(n)
    # Reference vectors orthogonal to ω (Mitsuba's precondition), at any scale.
    c = np.cross(w, directions(n)) * RNG.uniform(0.1, 10, (n, 1))
    t = np.cross(w, directions(n)) * RNG.uniform(0.1, 10, (n, 1))
    close(s2l2.rotate_stokes_basis(w, c, t), mitsuba_rotate_stokes_basis(w, c, t))


def test_rotate_stokes_basis_projects_the_reference_vectors():
    n = 200
    w, c, t, s = directions(n), directions(n), directions(n), stokes(n)

    def frame(b):
        b = b - np.einsum("ni,ni->n", b, w)[:, None] * w
        b /= np.linalg.norm(b, axis=-1, keepdims=True)
        return np.stack([b, np.cross(w, b), w], -2)

    m = s2l2.rotate_stokes_basis(w, c, t)
    close(np.einsum("nij,nj->ni", m, s), s2l2.rotate_stokes(s, frame(c), frame(t)))


def test_checks_name_the_item():
    f = frames(5)
    g = turned(f, np.full(5, 0.3))
    s = stokes(5)
    bad = g.copy()
    bad[3] = f[3] @ rz(0.2)  # a rotation, but not at f[3]'s direction
    with pytest.raises(ValueError, match=r"the frame's third column is not the direction: item 3 \(flat index\)"):
        s2l2.rotate_stokes(s, f, bad)
    scaled = g.copy()
    scaled[1] *= 1.01
    with pytest.raises(ValueError, match=r"frame is not a rotation .*: item 1"):
        s2l2.rotate_stokes(s, f, scaled)
    with pytest.raises(ValueError, match=r"frame is not a rotation .*: item 1"):
        s2l2.lift(np.eye(4), f, scaled)
    with pytest.raises(ValueError, match=r"not the direction: item 3"):
        s2l2.rotate_mueller(np.eye(4), f, bad, f, g)
    # check=False takes the frames as given.
    assert np.isfinite(s2l2.rotate_stokes(s, f, bad, check=False)).all()
    z = np.array([0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="the reference vector is parallel to the direction: item 0"):
        s2l2.rotate_stokes_basis(z, [1.0, 0.0, 0.0], [0.0, 0.0, -3.0])
    with pytest.raises(ValueError, match="direction is not a unit vector"):
        s2l2.rotate_stokes_basis(2 * z, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])


def test_shapes_dtypes_and_out():
    one = frames(1)
    f, g = one[0], turned(one, np.array([0.4]))[0]
    s = stokes(2, 3)
    # Leading dimensions broadcast: (2, 3) Stokes vectors, one pair of frames.
    got = s2l2.rotate_stokes(s, f, g)
    assert got.shape == (2, 3, 4) and got.dtype == np.float64
    close(got[1, 2], s2l2.rotate_stokes(s[1, 2], f, g))
    assert s2l2.rotate_stokes(s.astype(np.float32), f.astype(np.float32), g.astype(np.float32)).dtype == np.float32
    # Any float64 input makes the call float64.
    assert s2l2.rotate_stokes(s.astype(np.float32), f, g).dtype == np.float64
    assert s2l2.lift(np.eye(4), f, np.stack([g, g])).shape == (2, 12, 12)
    out = np.empty((2, 3, 4))
    assert s2l2.rotate_stokes(s, f, g, out=out) is out
    with pytest.raises(ValueError, match=r"`out` must have shape \(2, 3, 4\)"):
        s2l2.rotate_stokes(s, f, g, out=np.empty((2, 4)))
    with pytest.raises(ValueError, match=r"`m` must have shape \(\.\.\., 4, 4\) \(Mueller matrices\)"):
        s2l2.lift(np.eye(3), f, g)
    with pytest.raises(ValueError, match="do not broadcast"):
        s2l2.rotate_stokes(stokes(2), frames(3), frames(3))
    with pytest.raises(TypeError, match="expected float32 or float64"):
        s2l2.rotate_stokes(s.astype(np.complex128), f, g)
    # Zero items.
    assert s2l2.rotate_mueller(np.zeros((0, 4, 4)), f, f, g, g).shape == (0, 4, 4)

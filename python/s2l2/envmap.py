"""Polarized environment maps (the Rust ``s2l2::envmap``; the CLI's ``s2l2 envmap``).

A map is a NumPy array of shape (H, W, C, 4): H rows from the top, W columns, C colour
channels (e.g. R, G, B), and the Stokes vector (s0, s1, s2, s3) on the last axis. It is
interpreted by a mapping spec ``MAPPING[/KEY=VALUE…][:FIELD]``, the strings of
``s2l2 envmap`` (parsed by the Rust library's ``MapSpec::parse``; :func:`parse` gives the
canonical form):

- MAPPING: ``equirect`` (any size), ``cube`` (a 6n × n strip, faces +x, −x, +y, −y, +z, −z),
  ``cross`` (polarsh's 4n × 3n cross: +z above +y, then −x +y +x −y, then −z), ``mirrorball``, ``octahedral``, ``hemispheres`` (2n × n), ``perspective`` with the keys
  ``forward=X,Y,Z`` (default 1,0,0), ``up=X,Y,Z`` (0,0,1) and ``fov=DEGREES`` (90, along x):
  Mitsuba 3's perspective sensor.
- FIELD: the frame field the Stokes vectors are written in: ``theta_phi``, ``phi_theta``,
  ``geodesic``, ``duff``, ``cubemap``, ``perspective``, ``perspective=X,Y,Z``; default the
  mapping's standard field (equirect θφ, cube and cross cubemap, mirrorball and octahedral geodesic,
  hemispheres Duff, perspective the camera's up).

Conventions (docs/envmaps.md): texels are indexed by the **viewing direction** d (the texel
holds the light arriving from d); pixel (i, j) has its centre at (i + 0.5, j + 0.5). The
light travels along −d, and a texel's Stokes frame is the field's frame at the direction of
travel −d (third column −d), as Mitsuba 3's polarized film: a perspective map in its
standard field holds the numbers of Mitsuba's ``stokes`` integrator for the same camera.

Precision: the library's Stokes images are float32. float32 or float64 arrays are accepted
(float64 is rounded to float32, values beyond its range become ±inf); images returned are
float32, directions and frames float64. Sizes are ``(width, height)``, as the CLI's
``--size WxH``; the arrays returned have shape (height, width, …). Errors: ``OSError`` (its
subclass for the error: ``FileNotFoundError``, ``PermissionError``) when a file cannot be
read or written, ``ValueError`` for everything else (a bad spec, a size that does not fit the
mapping, a malformed EXR file, a value beyond the half-float range), ``TypeError`` for a
wrong dtype; the messages are those of the Rust errors. The work runs with the GIL released.
"""

from __future__ import annotations

import os
from typing import NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import _s2l2
from ._out import output as _output

__all__ = [
    "ExrMap",
    "MAX_PIXELS",
    "parse",
    "read_exr",
    "write_exr",
    "resample",
    "Plan",
    "synth",
    "directions",
    "frames",
]

#: The largest map in pixels (width · height; the Rust ``exr::MAX_PIXELS``, the CLI's limit).
MAX_PIXELS: int = _s2l2.envmap_max_pixels()


class ExrMap(NamedTuple):
    """What :func:`read_exr` returns."""

    #: The Stokes image, (H, W, C, 4) float32.
    data: np.ndarray
    #: The file's ``s2l2:mapping`` attribute as stored, or None (e.g. a Mitsuba render).
    mapping: Optional[str]
    #: The colour channels, in the order of axis 2 (R, G, B first, then the others).
    channels: Tuple[str, ...]


def parse(mapping: str) -> str:
    """The canonical form of the mapping spec ``mapping`` (every perspective option and the
    field written out; it parses back to the same spec). ValueError for a bad spec."""
    return _s2l2.envmap_parse(_text("parse", "mapping", mapping))


def _text(fn: str, name: str, v) -> str:
    if not isinstance(v, str):
        raise TypeError(f"s2l2.envmap.{fn}: `{name}` must be a str, got {type(v).__name__}")
    return v


def _size(fn: str, size) -> Tuple[int, int]:
    try:
        w, h = size
        ok = all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v > 0 for v in (w, h))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"s2l2.envmap.{fn}: `size` must be (width, height) with positive integers, got {size!r}")
    return int(w), int(h)


def _threads(fn: str, threads) -> int:
    if not isinstance(threads, (int, np.integer)) or isinstance(threads, bool) or threads < 0:
        raise ValueError(f"s2l2.envmap.{fn}: threads must be an integer >= 0, got {threads!r}")
    return int(threads)


def _image(fn: str, data) -> np.ndarray:
    """`data` as a C-contiguous float32 (H, W, C, 4) array (a view when it is one)."""
    a = np.asarray(data)
    if a.dtype not in (np.float32, np.float64):
        raise TypeError(f"s2l2.envmap.{fn}: `data` has dtype {a.dtype}; expected float32 or float64")
    if a.ndim != 4 or a.shape[3] != 4 or 0 in a.shape:
        raise ValueError(
            f"s2l2.envmap.{fn}: `data` must have shape (H, W, C, 4) (Stokes vectors of C "
            f"channels), non-empty, got {a.shape}"
        )
    return np.ascontiguousarray(a, dtype=np.float32)


def _channels(fn: str, channels, c: int) -> list:
    if channels is None:
        if c == 3:
            return ["R", "G", "B"]
        if c == 1:
            return ["Y"]
        raise ValueError(f"s2l2.envmap.{fn}: give `channels` (names) for C = {c} channels")
    names = [channels] if isinstance(channels, str) else list(channels)
    if len(names) != c or not all(isinstance(n, str) for n in names):
        raise ValueError(f"s2l2.envmap.{fn}: `channels` must be {c} names (one per channel), got {channels!r}")
    return names


def read_exr(path) -> ExrMap:
    """Reads an OpenEXR file in Mitsuba 3's polarized layout: ``ExrMap(data, mapping, channels)``.

    The channels ``S0.c``, ``S1.c``, ``S2.c``, ``S3.c`` of each colour ``c`` (looked up by name;
    every other channel ignored), f16 (widened exactly) or f32, as (H, W, C, 4) float32 with
    row 0 at the top; ``mapping`` is the file's ``s2l2:mapping`` attribute (None when absent:
    give the mapping to :func:`resample` yourself, e.g. a Mitsuba render's camera as a
    ``perspective/…`` spec). ``s2l2::envmap::exr::read``.

    A ``path`` whose file name contains ``%d`` is a *Stokes set*, polarsh's layout: four
    files ``%d`` = 0, 1, 2, 3, file k holding s_k of every colour in plain channels (R, G, B
    first, then the rest alphabetically), all of the same size and channels; ``mapping`` is
    file 0's attribute (polarsh's files have none: its cube maps are ``"cross"``).
    ``s2l2::envmap::exr::read_set``.
    """
    data, mapping, channels = _s2l2.envmap_read_exr(os.fspath(path))
    return ExrMap(data, mapping, tuple(channels))


def write_exr(
    path,
    data,
    mapping: Optional[str] = None,
    *,
    channels: Optional[Sequence[str]] = None,
    compression: str = "zip",
    half: bool = False,
    threads: int = 1,
) -> None:
    """Writes the map ``data`` (H, W, C, 4) as OpenEXR in Mitsuba 3's polarized layout.

    Channels ``S{k}.{c}`` plus a plain ``c`` = s0 per colour (for ordinary viewers); names
    ``channels`` (default R, G, B for C = 3, Y for C = 1). ``mapping``, if given, is checked
    against the size and stored canonical in the ``s2l2:mapping`` attribute, as
    ``s2l2 envmap`` writes it. ``compression``: ``zip`` (default), ``zips``, ``piz``, ``rle``,
    ``none`` (lossless), ``pxr24``, ``b44``, ``b44a`` (lossy, see docs/envmaps.md). f32
    samples (bit for bit through :func:`read_exr` with a lossless compression), or f16 with
    ``half=True`` (Mitsuba's film default; rounded to nearest, a finite |v| ≥ 65520 raises
    ValueError). ``threads`` compress (0: one per core; the bytes do not depend on it).
    The file is replaced atomically. ``s2l2::envmap::exr::write_with``.

    A ``path`` whose file name contains ``%d`` writes a Stokes set (see :func:`read_exr`):
    four files, each replaced atomically, each with the plain channels of one component and
    the mapping attribute. ``s2l2::envmap::exr::write_set``.
    """
    a = _image("write_exr", data)
    h, w, c, _ = a.shape
    names = _channels("write_exr", channels, c)
    m = None if mapping is None else _text("write_exr", "mapping", mapping)
    _s2l2.envmap_write_exr(
        os.fspath(path),
        a.reshape(-1),
        w,
        h,
        names,
        m,
        _text("write_exr", "compression", compression),
        bool(half),
        _threads("write_exr", threads),
    )


def resample(
    data,
    from_mapping: str,
    to_mapping: str,
    size,
    *,
    method: str = "s2l2",
    filter: str = "bilinear",
    threads: int = 1,
) -> np.ndarray:
    """The map ``data`` (H, W, C, 4) in ``from_mapping`` resampled to ``to_mapping`` at
    ``size = (width, height)``: (height, width, C, 4) float32, as ``s2l2 envmap convert``.

    ``method="s2l2"`` (frame-free): each source tap is encoded to S2L2 in its own frame,
    interpolated, and decoded in the target frame; ``"naive"``: the Stokes components are
    interpolated, then rotated from the source to the target field at the output direction
    (wrong where the source field turns quickly: near its singular set). ``filter``:
    ``bilinear`` (default), ``nearest``, or ``box`` (n × n bilinear samples per output texel,
    n = ⌈√(source texels / output texels)⌉ ≤ 8, for downsampling). ``threads``: 0 one per
    core; the result is bit for bit the same for every count. Texels outside a mapped region
    (mirror-ball corners, …) are zero. ``s2l2::envmap::resample::resample``.
    """
    a = _image("resample", data)
    h, w, c, _ = a.shape
    tw, th = _size("resample", size)
    return _s2l2.envmap_resample(
        a.reshape(-1),
        w,
        h,
        [f"C{k}" for k in range(c)],
        _text("resample", "from_mapping", from_mapping),
        _text("resample", "to_mapping", to_mapping),
        tw,
        th,
        _text("resample", "method", method),
        _text("resample", "filter", filter),
        _threads("resample", threads),
    )


class Plan:
    """The geometry of :func:`resample` from ``from_mapping`` at ``source_size = (width,
    height)`` with ``channels`` colour channels to ``to_mapping`` at ``size``, computed
    once: every output texel's taps and multipliers (76 bytes per output texel,
    :attr:`nbytes`). :meth:`apply` then resamples any map of that shape by the taps' sums
    alone, bit for bit :func:`resample`'s result with the same ``method``, ``filter`` and
    ``threads``: for many maps of one geometry (the frames of an animated sky, training
    batches). ``filter`` is ``bilinear`` or ``nearest`` (a plan holds at most four taps per
    texel). ``s2l2::envmap::resample::Plan``.
    """

    def __init__(
        self,
        from_mapping: str,
        to_mapping: str,
        source_size,
        size,
        channels: int = 1,
        *,
        method: str = "s2l2",
        filter: str = "bilinear",
        threads: int = 1,
    ):
        w, h = _size("Plan", source_size)
        tw, th = _size("Plan", size)
        if not isinstance(channels, (int, np.integer)) or isinstance(channels, bool) or channels < 1:
            raise ValueError(f"s2l2.envmap.Plan: channels must be an integer >= 1, got {channels!r}")
        self._shape = (h, w, int(channels), 4)
        self._out_shape = (th, tw, int(channels), 4)
        self._plan = _s2l2.EnvmapPlan(
            w,
            h,
            [f"C{k}" for k in range(int(channels))],
            _text("Plan", "from_mapping", from_mapping),
            _text("Plan", "to_mapping", to_mapping),
            tw,
            th,
            _text("Plan", "method", method),
            _text("Plan", "filter", filter),
            _threads("Plan", threads),
        )

    @property
    def nbytes(self) -> int:
        """The bytes the plan holds."""
        return self._plan.nbytes

    def apply(self, data, *, out=None) -> np.ndarray:
        """``data`` (H, W, C, 4) of the plan's source shape, resampled: (height, width, C, 4)
        float32. ``out=`` is written instead of a new array (and returned): a C-contiguous,
        writeable float32 array of that shape that does not overlap ``data``. A C-contiguous
        float32 ``data`` is read in place; the work runs without the GIL."""
        a = _image("Plan.apply", data)
        if a.shape != self._shape:
            raise ValueError(f"s2l2.envmap.Plan.apply: `data` has shape {a.shape}; the plan is for {self._shape}")
        out = _output("envmap.Plan.apply", out, self._out_shape, np.float32)
        if np.shares_memory(out, a):
            raise ValueError("s2l2.envmap.Plan.apply: `out` overlaps `data`")
        self._plan.apply(a.reshape(-1), out.reshape(-1))
        return out


def _vector(fn: str, name: str, v) -> list:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"s2l2.envmap.{fn}: `{name}` must be a vector (x, y, z), got {v!r}")
    return a.tolist()


def synth(
    mapping: str,
    size,
    *,
    kind: str = "rayleigh",
    sun=(0.5, 0.3, 0.6),
    axis=(0.0, 0.0, 1.0),
    s3: float = 0.5,
    channels: Sequence[str] = ("R", "G", "B"),
) -> np.ndarray:
    """An analytic Stokes field sampled at the texel centres of a map: (height, width, C, 4)
    float32, as ``s2l2 envmap synth`` (same defaults; texels outside a mapped region zero).

    ``kind``: ``rayleigh`` (single-scattering Rayleigh sky towards the direction ``sun``:
    s0 = k (1 + cos²γ), DoLP sin²γ / (1 + cos²γ), E-field ⟂ the scattering plane, s3 = 0, with
    k = (550 nm / λ)⁴ for R, G, B = 680, 550, 440 nm and 1 for other names), ``uniform``
    (unpolarized s0 = 1 with circular ``s3`` in [−1, 1]), ``axial`` (s0 = 1, E-field along the
    projection of ``axis``). ``sun`` and ``axis`` are normalized. One channel per name of
    ``channels`` (``("Y",)`` for one). ``s2l2::envmap::sky::Field::render``.
    """
    w, h = _size("synth", size)
    names = [channels] if isinstance(channels, str) else list(channels)
    if not names or not all(isinstance(n, str) for n in names):
        raise ValueError(f"s2l2.envmap.synth: `channels` must be channel names, got {channels!r}")
    return _s2l2.envmap_synth(
        _text("synth", "mapping", mapping),
        w,
        h,
        _text("synth", "kind", kind),
        _vector("synth", "sun", sun),
        _vector("synth", "axis", axis),
        float(s3),
        names,
    )


def directions(mapping: str, size, *, threads: int = 1) -> np.ndarray:
    """The viewing direction d of every texel centre of a map in ``mapping`` at
    ``size = (width, height)``: (height, width, 3) float64, unit; NaN outside the mapped
    region (mirror-ball and hemisphere corners, the cross's empty blocks). The texel holds
    the light arriving from d. ``threads`` split the rows (0: one per core; the values do not
    depend on it)."""
    w, h = _size("directions", size)
    return _s2l2.envmap_directions(_text("directions", "mapping", mapping), w, h, _threads("directions", threads))


def frames(mapping: str, size, *, threads: int = 1) -> np.ndarray:
    """The Stokes frame of every texel of a map in ``mapping`` (its field) at
    ``size = (width, height)``: (height, width, 3, 3) float64 rotations as columns,
    ``f[..., j, :]`` column j (x̂, ŷ, ω̂) as :func:`s2l2.frame` returns them. ω̂ = −d, the
    direction of travel of the light seen along the texel's viewing direction d, so
    ``frames(m, size) == s2l2.frame(-directions(m, size), field=FIELD)``. NaN outside the
    mapped region. ``threads`` as in :func:`directions`."""
    w, h = _size("frames", size)
    return _s2l2.envmap_frames(_text("frames", "mapping", mapping), w, h, _threads("frames", threads))

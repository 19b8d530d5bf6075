"""Mitsuba 3 interop: its polarized renders as s2l2 maps, and s2l2 maps as Mitsuba bitmaps.

Mitsuba's ``stokes`` integrator (a ``*_polarized`` variant) fills the film with the channels of
the plain image (R, G, B; Y in mono variants) followed by ``S0.R`` … ``S3.B``: for every pixel
and colour the Stokes vector of the light arriving along the pixel's ray d, in the sensor's
frame — third axis the direction of travel −d, x̂ = normalize(d × up′) with up′ the camera's
up axis. That is s2l2's ``perspective`` mapping in its standard field (docs/envmaps.md,
checked there against Mitsuba's renders), so a render is a map that :func:`s2l2.envmap.resample`
carries into any other camera or mapping, frame-free.

- :func:`sensor_mapping` — the mapping spec of a Mitsuba ``perspective`` sensor.
- :func:`from_mitsuba` — an ``mi.Bitmap`` (a film's ``bitmap()``, or ``mi.Bitmap(path)``) or
  the tensor of ``mi.render`` → :class:`s2l2.envmap.ExrMap` (data (H, W, C, 4) float32, the
  sensor's mapping, the colour names).
- :func:`to_mitsuba` — a map (H, W, C, 4) → an ``mi.Bitmap`` in that layout (the plain channels
  hold s0), which ``mi.Bitmap.write`` saves as Mitsuba's polarized EXR.

Mitsuba is needed only for :func:`sensor_mapping` (it reads the sensor through
``mi.traverse``) and :func:`to_mitsuba`; it is imported when they are called, never by
``import s2l2``. Errors: ``ValueError`` (not a perspective sensor, a transform with scale or
mirror, no Stokes channels, shapes), ``TypeError`` (dtypes); ``ImportError`` without Mitsuba.
"""

from __future__ import annotations

import re
from typing import List, Optional, Sequence

import numpy as np

from . import envmap
from .envmap import ExrMap

__all__ = ["sensor_mapping", "from_mitsuba", "to_mitsuba", "stokes_channel_names"]

_STOKES = re.compile(r"^S([0-3])\.(.+)$")


def _mi():
    import mitsuba  # noqa: WPS433  (optional: only these functions need it)

    return mitsuba


def stokes_channel_names(colours: Sequence[str]) -> List[str]:
    """The channel names of Mitsuba's polarized film for ``colours``: the colours themselves
    (the plain image), then ``S0.c`` for every colour c, ``S1.c``, ``S2.c``, ``S3.c``."""
    colours = list(colours)
    return colours + [f"S{k}.{c}" for k in range(4) for c in colours]


def _vec(v) -> str:
    return ",".join(repr(float(c)) for c in v)


def sensor_mapping(sensor) -> str:
    """The canonical s2l2 mapping spec (``perspective/forward=…/up=…/fov=…``) of a Mitsuba 3
    ``perspective`` sensor: its ``to_world`` axes (column 2 forward, column 1 up) and its
    field of view along x (``mi.traverse(sensor)["x_fov"]``). Refused (``ValueError``): other
    sensor types, an off-centre principal point, a ``to_world`` that is not a rotation (scale,
    shear or mirror)."""
    mi = _mi()
    name = str(sensor).split("[", 1)[0].strip()
    if name != "PerspectiveCamera":
        raise ValueError(f"s2l2.mitsuba.sensor_mapping: a `perspective` sensor is needed, got {name}")
    params = mi.traverse(sensor)
    scalar = lambda key: float(np.ravel(np.array(params[key]))[0])  # noqa: E731
    for key in ("principal_point_offset_x", "principal_point_offset_y"):
        if key in params and scalar(key) != 0.0:
            raise ValueError(f"s2l2.mitsuba.sensor_mapping: {key} = {scalar(key)} is not supported")
    m = np.array(sensor.world_transform().matrix, dtype=np.float64).reshape(4, 4, -1)[:, :, 0]
    axes = m[:3, :3]
    left, up, forward = axes[:, 0], axes[:, 1], axes[:, 2]
    if not (np.allclose(axes.T @ axes, np.eye(3), atol=1e-5)
            and np.allclose(np.cross(up, forward), left, atol=1e-5)):
        raise ValueError(
            "s2l2.mitsuba.sensor_mapping: the sensor's to_world is not a rotation (scale, shear "
            "or mirror); the perspective mapping needs a look_at camera"
        )
    fov = scalar("x_fov")
    return envmap.parse(f"perspective/forward={_vec(forward)}/up={_vec(up)}/fov={fov!r}")


def from_mitsuba(image, sensor=None, *, channels: Optional[Sequence[str]] = None) -> ExrMap:
    """A Mitsuba polarized render as an s2l2 map: ``ExrMap(data, mapping, colours)``.

    ``image``: an ``mi.Bitmap`` (its channel names are read), or an array-like (H, W, K) —
    ``mi.render``'s tensor, a NumPy array — whose K channel names are ``channels``, by
    default those of ``sensor``'s film (``sensor.film().bitmap()``, after a render), else
    Mitsuba's RGB layout when K = 15. ``data[..., c, k]`` is channel ``S{k}.{colour c}``
    (float32, a copy); the colours are in the order of their S0 channels. ``mapping`` is
    :func:`sensor_mapping` of ``sensor`` (None without one: give it to ``resample``)."""
    if hasattr(image, "struct_") and hasattr(image, "channel_count"):
        st = image.struct_()
        names = [st[i].name for i in range(image.channel_count())]
        arr = np.array(image, copy=False)
    else:
        arr = np.asarray(image)
        if arr.ndim != 3:
            raise ValueError(f"s2l2.mitsuba.from_mitsuba: `image` must have shape (H, W, K), got {arr.shape}")
        if channels is not None:
            names = list(channels)
        elif sensor is not None:
            film = sensor.film().bitmap()
            st = film.struct_()
            names = [st[i].name for i in range(film.channel_count())]
        elif arr.shape[2] == 15:
            names = stokes_channel_names(["R", "G", "B"])
        else:
            raise ValueError(
                f"s2l2.mitsuba.from_mitsuba: {arr.shape[2]} channels: give `channels` (their names) or `sensor`"
            )
    if arr.ndim == 2:
        arr = arr[:, :, None]
    if arr.ndim != 3 or arr.shape[2] != len(names):
        raise ValueError(
            f"s2l2.mitsuba.from_mitsuba: {len(names)} channel names for an image of shape {arr.shape}"
        )
    if arr.dtype not in (np.float16, np.float32, np.float64):
        raise TypeError(f"s2l2.mitsuba.from_mitsuba: `image` has dtype {arr.dtype}; expected floats")
    colours = []
    for n in names:
        m = _STOKES.match(n)
        if m and m.group(1) == "0":
            colours.append(m.group(2))
    if not colours:
        raise ValueError(
            "s2l2.mitsuba.from_mitsuba: no Stokes channels (S0.R, …) among "
            f"{names}: render with the `stokes` integrator in a polarized variant"
        )
    index = {n: i for i, n in enumerate(names)}
    missing = [f"S{k}.{c}" for c in colours for k in range(4) if f"S{k}.{c}" not in index]
    if missing:
        raise ValueError(f"s2l2.mitsuba.from_mitsuba: channels {missing} are missing")
    h, w = arr.shape[:2]
    data = np.empty((h, w, len(colours), 4), dtype=np.float32)
    for c, colour in enumerate(colours):
        for k in range(4):
            data[:, :, c, k] = arr[:, :, index[f"S{k}.{colour}"]]
    mapping = None if sensor is None else sensor_mapping(sensor)
    return ExrMap(data, mapping, tuple(colours))


def to_mitsuba(data, *, channels: Optional[Sequence[str]] = None, mapping: Optional[str] = None):
    """A map (H, W, C, 4) as an ``mi.Bitmap`` in Mitsuba's polarized film layout
    (:func:`stokes_channel_names`, float32): the plain channels hold s0 (Mitsuba's own film
    holds its RGB development there, equal to S0 up to rounding), then S0…S3 of every colour.
    ``channels``: the colour names (default R, G, B for C = 3, Y for C = 1). ``mapping``, if
    given, is stored canonical as the bitmap's ``s2l2:mapping`` metadata, which
    ``mi.Bitmap.write`` keeps as an EXR attribute that :func:`s2l2.envmap.read_exr` returns."""
    mi = _mi()
    data = envmap._image("to_mitsuba", data)  # noqa: SLF001  (the module's own checks)
    colours = envmap._channels("to_mitsuba", channels, data.shape[2])  # noqa: SLF001
    planes = [data[:, :, :, 0]] + [data[:, :, :, k] for k in range(4)]
    arr = np.ascontiguousarray(np.concatenate(planes, axis=2))
    bitmap = mi.Bitmap(arr, mi.Bitmap.PixelFormat.MultiChannel, stokes_channel_names(colours))
    if mapping is not None:
        bitmap.metadata()["s2l2:mapping"] = envmap.parse(mapping)
    return bitmap

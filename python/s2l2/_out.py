"""The check of an ``out=`` argument, shared by :mod:`s2l2`'s kernels and
:mod:`s2l2.envmap`'s ``Plan.apply``."""

from __future__ import annotations

import numpy as np


def output(fn: str, out, shape, dtype) -> np.ndarray:
    """`out` checked for the call (or a new array when it is None)."""
    dtype = np.dtype(dtype)
    if out is None:
        return np.empty(shape, dtype=dtype)
    if not isinstance(out, np.ndarray):
        raise TypeError(f"s2l2.{fn}: `out` must be a NumPy array, got {type(out).__name__}")
    if out.shape != tuple(shape) or out.dtype != dtype:
        raise ValueError(
            f"s2l2.{fn}: `out` must have shape {tuple(shape)} and dtype {dtype}, "
            f"got {out.shape} and {out.dtype}"
        )
    if not (out.flags.c_contiguous and out.flags.writeable):
        raise ValueError(f"s2l2.{fn}: `out` must be C-contiguous and writeable")
    return out

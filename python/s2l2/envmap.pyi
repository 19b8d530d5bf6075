# Type stubs of s2l2.envmap (checked against the module by python/tests/test_envmap.py).
import os
from typing import NamedTuple, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

MAX_PIXELS: int

class ExrMap(NamedTuple):
    data: NDArray[np.float32]
    mapping: Optional[str]
    channels: Tuple[str, ...]

# Mapping specs are str: "MAPPING[/KEY=VALUE…][:FIELD]", parsed by the Rust MapSpec::parse.
def parse(mapping: str) -> str: ...
def read_exr(path: str | os.PathLike[str]) -> ExrMap: ...
def write_exr(
    path: str | os.PathLike[str],
    data: ArrayLike,
    mapping: Optional[str] = None,
    *,
    channels: Optional[Sequence[str]] = None,
    compression: str = "zip",
    half: bool = False,
    threads: int = 1,
) -> None: ...
def resample(
    data: ArrayLike,
    from_mapping: str,
    to_mapping: str,
    size: Tuple[int, int],
    *,
    method: str = "s2l2",
    filter: str = "bilinear",
    threads: int = 1,
) -> NDArray[np.float32]: ...
class Plan:
    def __init__(
        self,
        from_mapping: str,
        to_mapping: str,
        source_size: Tuple[int, int],
        size: Tuple[int, int],
        channels: int = 1,
        *,
        method: str = "s2l2",
        filter: str = "bilinear",
        threads: int = 1,
    ) -> None: ...
    @property
    def nbytes(self) -> int: ...
    def apply(self, data: ArrayLike, *, out: Optional[NDArray[np.float32]] = None) -> NDArray[np.float32]: ...

def synth(
    mapping: str,
    size: Tuple[int, int],
    *,
    kind: str = "rayleigh",
    sun: ArrayLike = (0.5, 0.3, 0.6),
    axis: ArrayLike = (0.0, 0.0, 1.0),
    s3: float = 0.5,
    channels: Sequence[str] = ("R", "G", "B"),
) -> NDArray[np.float32]: ...
def directions(mapping: str, size: Tuple[int, int], *, threads: int = 1) -> NDArray[np.float64]: ...
def frames(mapping: str, size: Tuple[int, int], *, threads: int = 1) -> NDArray[np.float64]: ...

# The extension module (python/src): flat C-contiguous float32/float64 buffers only;
# the package's functions (s2l2/__init__.py) prepare them.
from typing import List, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

def entries() -> List[Tuple[str, str, str, int, int, int, bool, str]]: ...
def field_names() -> List[str]: ...
def parse_field(text: str) -> str: ...
def level() -> str: ...
def run_entry(
    entry: str,
    a: NDArray[np.floating],
    b: Optional[NDArray[np.floating]],
    out: NDArray[np.floating],
    threads: int = 1,
) -> None: ...
def run_field(
    kernel: str,
    field: str,
    w: NDArray[np.floating],
    b: Optional[NDArray[np.floating]],
    out: NDArray[np.floating],
    check: bool = True,
    threads: int = 1,
) -> None: ...
def run_distance(
    a: NDArray[np.floating], b: NDArray[np.floating], out: NDArray[np.floating]
) -> None: ...
def run_calculus(
    call: str,
    inputs: List[NDArray[np.floating]],
    out: NDArray[np.floating],
    check: bool = True,
) -> None: ...
def envmap_parse(text: str) -> str: ...
def envmap_read_exr(path: str) -> Tuple[NDArray[np.float32], Optional[str], List[str]]: ...
def envmap_write_exr(
    path: str,
    data: NDArray[np.float32],
    width: int,
    height: int,
    channels: List[str],
    mapping: Optional[str] = None,
    compression: str = "zip",
    half: bool = False,
    threads: int = 1,
) -> None: ...
def envmap_resample(
    data: NDArray[np.float32],
    width: int,
    height: int,
    channels: List[str],
    from_mapping: str,
    to_mapping: str,
    to_width: int,
    to_height: int,
    method: str = "s2l2",
    filter: str = "bilinear",
    threads: int = 1,
) -> NDArray[np.float32]: ...
class EnvmapPlan:
    def __init__(
        self,
        width: int,
        height: int,
        channels: List[str],
        from_mapping: str,
        to_mapping: str,
        to_width: int,
        to_height: int,
        method: str = "s2l2",
        filter: str = "bilinear",
        threads: int = 1,
    ) -> None: ...
    @property
    def nbytes(self) -> int: ...
    def apply(self, data: NDArray[np.float32], out: NDArray[np.float32]) -> None: ...

def envmap_synth(
    mapping: str,
    width: int,
    height: int,
    kind: str,
    sun: List[float],
    axis: List[float],
    s3: float,
    channels: List[str],
) -> NDArray[np.float32]: ...
def envmap_directions(mapping: str, width: int, height: int, threads: int = 1) -> NDArray[np.float64]: ...
def envmap_frames(mapping: str, width: int, height: int, threads: int = 1) -> NDArray[np.float64]: ...
def envmap_max_pixels() -> int: ...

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

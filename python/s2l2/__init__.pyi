# Type stubs of the s2l2 package. The form and field names below are checked against the
# Rust kernel table by python/tests/test_api.py (a form added to the table fails it).
from typing import Dict, Literal, NamedTuple, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import envmap as envmap
from . import mitsuba as mitsuba

Sh2Form = Literal["theta_phi", "euler", "quaternion", "matrix"]
WignerD2Form = Literal["euler", "quaternion", "matrix"]
EncodeForm = Literal[
    "theta_phi", "euler", "quaternion", "matrix", "upper", "geodesic_lower", "duff_lower"
]
DecodeForm = Literal[
    "theta_phi", "euler", "quaternion", "matrix", "upper", "geodesic_lower", "duff_lower"
]
FrameForm = Literal[
    "upper", "geodesic_lower", "duff_lower", "theta_phi_field", "phi_theta_field", "perspective"
]
# Also "perspective=X,Y,Z" (any str is accepted at run time and parsed by s2l2::FrameField).
Field = Literal["theta_phi", "phi_theta", "geodesic", "duff", "perspective", "cubemap"]

class Entry(NamedTuple):
    name: str
    kernel: str
    form: str
    frame_len: int
    second_len: int
    output_len: int
    has_angles: bool
    summary: str

TABLE: Tuple[Entry, ...]
KERNELS: Tuple[str, ...]
FORMS: Dict[str, Tuple[str, ...]]
FIELDS: Tuple[str, ...]

def level() -> str: ...
def sh2(x: ArrayLike, *, form: Sh2Form = "quaternion", threads: int = 1, out: Optional[NDArray[np.complexfloating]] = None) -> NDArray[np.complexfloating]: ...
def wigner_d2(
    x: ArrayLike,
    *,
    form: WignerD2Form = "quaternion",
    threads: int = 1,
    out: Optional[NDArray[np.complexfloating]] = None,
) -> NDArray[np.complexfloating]: ...
def encode(
    x: ArrayLike,
    s: ArrayLike,
    *,
    form: Optional[EncodeForm] = None,
    field: Optional[Field | str] = None,
    check: bool = True,
    threads: int = 1,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def decode(
    x: ArrayLike,
    r: ArrayLike,
    *,
    form: Optional[DecodeForm] = None,
    field: Optional[Field | str] = None,
    check: bool = True,
    threads: int = 1,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def frame(
    w: ArrayLike,
    up: Optional[ArrayLike] = None,
    *,
    form: Optional[FrameForm] = None,
    field: Optional[Field | str] = None,
    check: bool = True,
    threads: int = 1,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def stokes_basis(
    w: ArrayLike,
    *,
    field: Field | str = "duff",
    check: bool = True,
    threads: int = 1,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def distance(
    a: ArrayLike, b: ArrayLike, *, out: Optional[NDArray[np.floating]] = None
) -> NDArray[np.floating]: ...
def rotate_stokes(
    s: ArrayLike,
    from_frame: ArrayLike,
    to_frame: ArrayLike,
    *,
    check: bool = True,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def rotate_mueller(
    m: ArrayLike,
    in_old: ArrayLike,
    in_new: ArrayLike,
    out_old: ArrayLike,
    out_new: ArrayLike,
    *,
    check: bool = True,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def lift(
    m: ArrayLike,
    f_in: ArrayLike,
    f_out: ArrayLike,
    *,
    check: bool = True,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...
def rotate_stokes_basis(
    forward: ArrayLike,
    current: ArrayLike,
    target: ArrayLike,
    *,
    check: bool = True,
    out: Optional[NDArray[np.floating]] = None,
) -> NDArray[np.floating]: ...

"""s2l2: frame-free polarized spherical harmonics (S2L2) on NumPy arrays.

The verified batch kernels of the Rust crate s2l2 (degree-2 spin-2 spherical harmonics
₂Y₂ₘ, the Wigner matrix D², the S2L2 encode and decode of Stokes vectors, frame fields)
and its Stokes and Mueller calculus (frame changes, the 12×12 S2L2 operators), run in
place on NumPy arrays with the GIL released.

Conventions (docs/conventions.md):

- A frame F is a rotation whose columns are (x̂, ŷ, ω̂): the Stokes reference axes and
  the propagation direction. ZYZ Euler angles (φ, θ, ψ) mean F = R_z(φ) R_y(θ) R_z(ψ);
  (θ, φ) means ψ = 0. A quaternion is scalar first (q0 + q1 i + q2 j + q3 k), acts
  actively, F = R(q/|q|); q and −q are the same frame.
- Matrix arrays hold the columns: ``cols[..., j, :]`` is column j of F (x̂, ŷ, ω̂), as
  the raw Rust kernels' ``[[T; 3]; 3]`` and the emitted NumPy kernels; ``F = cols.swapaxes(-1, -2)``.
- ₂Y₂ₘ(F) := ₂Y₂ₘ(θ, φ) e^{−2iψ} with Goldberg's ₂Y₂ₘ(θ, φ) (Condon–Shortley phase),
  m = −2…2 at index m + 2.
- D²_{m′m}(R) is the Wikipedia/Sakurai matrix, rows m′ = −2…2, columns m = −2…2, for
  which ₂Y₂ₘ(R F) = Σ_{m′} conj(D²_{mm′}(R)) ₂Y₂ₘ′(F) (Eq. 26).
- Stokes vectors (s0, s1, s2, s3) are numbers with respect to a frame; under
  F → F R_z(ψ), s1 + i s2 becomes e^{−2iψ}(s1 + i s2) (Eq. 2, also Mitsuba 3's).
- Mueller matrices (..., 4, 4) act on Stokes column vectors, ``m[..., i, j]`` multiplying
  s_j into s'_i; the 12×12 operators (..., 12, 12) act on S2L2 vectors the same way.
- S2L2 vectors r = (r0 … r11) as Eq. (8): r0 = s0,
  r_{2m+5} + i r_{2m+6} = √(4π/5) conj(₂Y₂ₘ(F)) (s1 + i s2), r11 = s3; decode is Eq. (9).

Arrays: the inputs are any array-likes; the precision is float32 when every float input is
float32, float64 otherwise (integers are taken as float64); other dtypes raise TypeError.
Leading dimensions are kept, and those of two inputs broadcast against each other. A
C-contiguous input of the call's dtype (and of the broadcast shape) is read in place;
anything else is copied once. ``threads=1`` runs on the calling thread, ``threads=0`` on
one thread per core, ``threads=n`` on n threads (bit for bit the same results).
``out=`` (every function) is written instead of a new output array: a C-contiguous, writeable
array of the output's shape and dtype that does not overlap the inputs; it is returned.

The kernels and their forms are those of the Rust kernel table (``s2l2.table``):
``FORMS[kernel]`` lists the forms of each kernel, ``FIELDS`` the frame fields.

Polarized environment maps, (H, W, C, 4) Stokes images in the mappings of ``s2l2 envmap``
(EXR files in Mitsuba 3's layout, frame-free resampling, analytic skies, texel directions
and frames), are in the submodule :mod:`s2l2.envmap`; Mitsuba 3's polarized renders
(``mi.Bitmap``, ``mi.render``'s tensor) become such maps, and back, through
:mod:`s2l2.mitsuba` (which imports Mitsuba only when called).
"""

from __future__ import annotations

import functools
from typing import NamedTuple, Optional, Tuple

import numpy as np

from . import _s2l2
from ._out import output as _output
from . import envmap
from . import mitsuba

__all__ = [
    "sh2",
    "wigner_d2",
    "encode",
    "decode",
    "frame",
    "stokes_basis",
    "distance",
    "rotate_stokes",
    "rotate_mueller",
    "lift",
    "rotate_stokes_basis",
    "Entry",
    "TABLE",
    "KERNELS",
    "FORMS",
    "FIELDS",
    "level",
    "envmap",
    "mitsuba",
]


class Entry(NamedTuple):
    """A kernel in one form, as the Rust kernel table's ``s2l2::table::Entry``."""

    name: str
    kernel: str
    form: str
    frame_len: int
    second_len: int
    output_len: int
    has_angles: bool
    summary: str


#: Every entry of the Rust kernel table, in the generator's order.
TABLE: Tuple[Entry, ...] = tuple(Entry(*row) for row in _s2l2.entries())
#: The kernels, in the table's order.
KERNELS: Tuple[str, ...] = tuple(dict.fromkeys(e.kernel for e in TABLE))
#: The forms of each kernel, in the table's order.
FORMS = {k: tuple(e.form for e in TABLE if e.kernel == k) for k in KERNELS}
#: The frame-field names (``field=``; also ``perspective=X,Y,Z``).
FIELDS: Tuple[str, ...] = tuple(_s2l2.field_names())
_BY_NAME = {(e.kernel, e.form): e for e in TABLE}

# Item shapes by scalar count: a frame given by its columns (9), ₂Y₂ₘ (10 = 5 complex),
# D² (50 = 5 × 5 complex); every other item is a vector.
_COMPLEX = {10: (5,), 50: (5, 5)}


def level() -> str:
    """The dispatch level the kernels run at on this CPU (portable, avx2+fma, avx512)."""
    return _s2l2.level()


def _item_shape(n: int) -> Tuple[int, ...]:
    return (3, 3) if n == 9 else (n,)


def _asarray(fn: str, name: str, x) -> np.ndarray:
    a = np.asarray(x)
    if a.dtype.kind not in "fiu" or (a.dtype.kind == "f" and a.dtype.itemsize not in (4, 8)):
        raise TypeError(
            f"s2l2.{fn}: `{name}` has dtype {a.dtype}; expected float32 or float64 "
            "(integers are taken as float64)"
        )
    return a


def _precision(arrays) -> np.dtype:
    floats = [a.dtype for a in arrays if a.dtype.kind == "f"]
    if floats and all(d == np.float32 for d in floats):
        return np.dtype(np.float32)
    return np.dtype(np.float64)


def _check_item(fn: str, name: str, a: np.ndarray, item: Tuple[int, ...], what) -> None:
    """`what`: the items' description, or a function that makes it (only on an error)."""
    k = len(item)
    if a.ndim < k or a.shape[a.ndim - k :] != item:
        shape = ", ".join(map(str, item))
        what = what() if callable(what) else what
        raise ValueError(
            f"s2l2.{fn}: `{name}` must have shape (..., {shape}) ({what}), got {a.shape}"
        )


def _broadcast(fn: str, lead, other):
    """The broadcast of two leading shapes (the same tuple when they are equal)."""
    if lead == other:
        return lead
    try:
        return np.broadcast_shapes(lead, other)
    except ValueError:
        raise ValueError(
            f"s2l2.{fn}: leading dimensions {lead} and {other} do not broadcast"
        ) from None


def _flat(a: np.ndarray, lead: Tuple[int, ...], item: Tuple[int, ...], dtype) -> np.ndarray:
    """`a` as one flat C-contiguous buffer of `lead + item`: a view when it already is."""
    if a.shape[: a.ndim - len(item)] != lead:
        a = np.broadcast_to(a, lead + item)
    return np.ascontiguousarray(a, dtype=dtype).reshape(-1)


def _entry(fn: str, kernel: str, form: str) -> Entry:
    e = _BY_NAME.get((kernel, form))
    if e is None:
        raise ValueError(
            f"s2l2.{fn}: unknown form {form!r}; expected one of: {', '.join(FORMS[kernel])}"
        )
    return e


def _frame_what(e: Entry) -> str:
    if e.frame_len == 9:
        return "frame columns"
    if e.has_angles:
        return "angles (θ, φ)" if e.frame_len == 2 else "angles (φ, θ, ψ)"
    if e.frame_len == 4:
        return "quaternions, scalar first"
    return "directions"


_FAST_DTYPES = (np.dtype(np.float32), np.dtype(np.float64))


def _ready(e: Entry, x, second):
    """(lead, dtype, flat x, flat second) when the call needs no conversion and no check
    beyond these tests — C-contiguous float32 or float64 arrays of one dtype and one leading
    shape, item shapes right — else None (the general path of :func:`_inputs`)."""
    return _ready_arrays(x, _item_shape(e.frame_len), second, e.second_len)


def _ready_arrays(x, item_a, second, second_len: int):
    """:func:`_ready` for an input of item shape `item_a` and a second input of `second_len`
    numbers per item (0: none)."""
    if not (
        type(x) is np.ndarray
        and x.dtype in _FAST_DTYPES
        and x.flags.c_contiguous
        and (second_len == 0) == (second is None)
    ):
        return None
    k = len(item_a)
    lead = x.shape[: x.ndim - k]
    if x.shape[x.ndim - k :] != item_a:
        return None
    if second is None:
        return lead, x.dtype, x.reshape(-1), None
    if (
        type(second) is np.ndarray
        and second.dtype == x.dtype
        and second.flags.c_contiguous
        and second.shape == lead + (second_len,)
    ):
        return lead, x.dtype, x.reshape(-1), second.reshape(-1)
    return None


def _inputs(fn: str, e: Entry, x, second):
    """(lead, dtype, flat x, flat second or None): any array-likes, checked, converted to the
    call's precision and broadcast."""
    a = _asarray(fn, "x", x)
    item_a = _item_shape(e.frame_len)
    _check_item(fn, "x", a, item_a, lambda: f"{_frame_what(e)}, form {e.form!r}")
    arrays = [a]
    lead = a.shape[: a.ndim - len(item_a)]
    if e.second_len:
        if second is None:
            raise TypeError(f"s2l2.{fn}(form={e.form!r}) takes a second input")
        b = _asarray(fn, "second input", second)
        _check_item(fn, "second input", b, (e.second_len,), lambda: f"form {e.form!r}")
        arrays.append(b)
        lead = _broadcast(fn, lead, b.shape[:-1])
    elif second is not None:
        raise TypeError(f"s2l2.{fn}(form={e.form!r}) takes no second input")
    dtype = _precision(arrays)
    fa = _flat(a, lead, item_a, dtype)
    fb = _flat(arrays[1], lead, (e.second_len,), dtype) if e.second_len else None
    return lead, dtype, fa, fb


def _run(fn: str, e: Entry, x, second, threads: int, out) -> np.ndarray:
    lead, dtype, fa, fb = _ready(e, x, second) or _inputs(fn, e, x, second)
    return _call(
        fn, e.output_len, lead, dtype, lambda o: _s2l2.run_entry(e.name, fa, fb, o, threads), out
    )


def _call(fn: str, output_len: int, lead, dtype, run, out=None) -> np.ndarray:
    """The output of `lead` items (`out`, or a new array), filled by `run` through its flat buffer."""
    if output_len in _COMPLEX:
        out = _output(fn, out, lead + _COMPLEX[output_len], np.result_type(dtype, np.complex64))
        run(out.reshape(-1).view(dtype))
    else:
        out = _output(fn, out, lead + _item_shape(output_len), dtype)
        run(out.reshape(-1))
    return out


@functools.lru_cache(maxsize=64)
def _field(field: str) -> str:
    """The canonical name of a frame field (ValueError for an unknown one; not cached)."""
    return _s2l2.parse_field(field)


def _run_field(fn: str, kernel: str, field: str, w, second, check: bool, threads: int, out):
    canonical = _field(field) if isinstance(field, str) else _s2l2.parse_field(field)
    n2 = {"encode": 4, "decode": 12}.get(kernel, 0)
    ready = _ready_arrays(w, (3,), second if n2 else None, n2)
    if ready:
        lead, dtype, fw, fb = ready
    else:
        a = _asarray(fn, "w", w)
        _check_item(fn, "w", a, (3,), "unit directions")
        arrays = [a]
        lead = a.shape[:-1]
        if n2:
            b = _asarray(fn, "second input", second)
            _check_item(fn, "second input", b, (n2,), "Stokes vectors" if n2 == 4 else "S2L2 vectors")
            arrays.append(b)
            lead = _broadcast(fn, lead, b.shape[:-1])
        dtype = _precision(arrays)
        fw = _flat(a, lead, (3,), dtype)
        fb = _flat(arrays[1], lead, (n2,), dtype) if n2 else None
    n_out = {"frame": 9, "frame_x": 3, "encode": 12, "decode": 4}[kernel]
    return _call(
        fn, n_out, lead, dtype, lambda o: _s2l2.run_field(kernel, canonical, fw, fb, o, check, threads), out
    )


def _kernel(fn: str, x, second, form: Optional[str], field: Optional[str], check: bool, threads: int, out):
    if not isinstance(threads, (int, np.integer)) or threads < 0:
        raise ValueError(f"s2l2.{fn}: threads must be an integer >= 0, got {threads!r}")
    if field is not None:
        if form is not None:
            raise TypeError(f"s2l2.{fn}: give form= or field=, not both")
        return _run_field(fn, fn, field, x, second, check, int(threads), out)
    if form is None:
        raise TypeError(f"s2l2.{fn}: give form= (one of: {', '.join(FORMS[fn])}) or field=")
    return _run(fn, _entry(fn, fn, form), x, second, int(threads), out)


def sh2(x, *, form: str = "quaternion", threads: int = 1, out=None) -> np.ndarray:
    """₂Y₂ₘ(F), m = −2…2, of the frames ``x`` in the form ``form``: shape (..., 5) complex.

    ``x``: (..., 2) (θ, φ) for ``theta_phi``; (..., 3) (φ, θ, ψ) for ``euler``;
    (..., 4) quaternions, scalar first, any non-zero length, for ``quaternion``;
    (..., 3, 3) frame columns (``x[..., j, :]`` is column j) for ``matrix``.
    Entry ``m + 2`` of the last axis is ₂Y₂ₘ(F) = ₂Y₂ₘ(θ, φ) e^{−2iψ} (Goldberg, Condon–Shortley).
    """
    return _kernel("sh2", x, None, form, None, True, threads, out)


def wigner_d2(x, *, form: str = "quaternion", threads: int = 1, out=None) -> np.ndarray:
    """D²_{m′m}(R) (Wikipedia/Sakurai) of the rotations ``x``: shape (..., 5, 5) complex.

    ``x`` as in :func:`sh2` (forms ``euler``, ``quaternion``, ``matrix``). Row m′ + 2,
    column m + 2: D_{m′m}(α, β, γ) = e^{−im′α} d²_{m′m}(β) e^{−imγ} for R = R_z(α) R_y(β) R_z(γ).
    """
    return _kernel("wigner_d2", x, None, form, None, True, threads, out)


def encode(
    x,
    s,
    *,
    form: Optional[str] = None,
    field: Optional[str] = None,
    check: bool = True,
    threads: int = 1,
    out=None,
) -> np.ndarray:
    """S2L2 encode (Eq. 8) of the Stokes vectors ``s`` (..., 4) given in the frames ``x``: (..., 12).

    Give the frames as ``form=`` (``x`` as in :func:`sh2`, or a direction form:
    ``upper``, ``geodesic_lower``, ``duff_lower`` take unit directions (..., 3) on their
    hemisphere, as given, not normalized), or as ``field=`` (a frame field of ``FIELDS``, or
    ``perspective=X,Y,Z``): then ``x`` holds unit directions, checked unless ``check=False``
    (ValueError "direction is not a unit vector" / "frame or direction is not finite").
    Without either, ``form="quaternion"``.
    """
    if form is None and field is None:
        form = "quaternion"
    return _kernel("encode", x, s, form, field, check, threads, out)


def decode(
    x,
    r,
    *,
    form: Optional[str] = None,
    field: Optional[str] = None,
    check: bool = True,
    threads: int = 1,
    out=None,
) -> np.ndarray:
    """S2L2 decode (Eq. 9) of the S2L2 vectors ``r`` (..., 12) into Stokes vectors (..., 4) in the frames ``x``.

    Frames as in :func:`encode` (default ``form="quaternion"``). Decoding in the frames of
    the encode gives the Stokes vectors back (Eq. 18).
    """
    if form is None and field is None:
        form = "quaternion"
    return _kernel("decode", x, r, form, field, check, threads, out)


def frame(
    w,
    up=None,
    *,
    form: Optional[str] = None,
    field: Optional[str] = None,
    check: bool = True,
    threads: int = 1,
    out=None,
) -> np.ndarray:
    """The frames (..., 3, 3), as columns (``f[..., j, :]`` is x̂, ŷ, ω̂ for j = 0, 1, 2), at directions ``w`` (..., 3).

    ``field=``: a frame field of ``FIELDS`` (``theta_phi``, ``phi_theta``, ``geodesic``,
    ``duff``, ``perspective`` (up ẑ), ``perspective=X,Y,Z``, ``cubemap``) at unit
    directions, checked unless ``check=False``; the value on each field's singular set is
    its documented limit (s2l2::frame_field), never NaN for finite input.
    ``form=``: the raw table kernels, w taken as given (NaN on the singular set):
    ``upper``, ``geodesic_lower``, ``duff_lower``, ``theta_phi_field``, ``phi_theta_field``,
    and ``perspective`` with the up vectors ``up`` (..., 3).
    """
    if field is not None and up is not None:
        raise TypeError("s2l2.frame: with field=, give the up vector as field='perspective=X,Y,Z'")
    return _kernel("frame", w, up, form, field, check, threads, out)


def stokes_basis(
    w,
    *,
    field: str = "duff",
    check: bool = True,
    threads: int = 1,
    out=None,
) -> np.ndarray:
    """x̂ alone (..., 3): the first column of the frames of ``field`` at unit directions ``w`` (..., 3).

    The reference direction of Stokes vectors given in that field's frames: with the default
    ``field="duff"``, what Mitsuba 3's ``mi.mueller.stokes_basis(w)`` returns (Duff et al.'s
    frame), bit for bit ``frame(w, field=field)[..., 0, :]`` for any field of ``FIELDS``, and
    faster, since ŷ is never computed. ``w`` is checked unless ``check=False``, as in
    :func:`frame`.
    """
    if not isinstance(threads, (int, np.integer)) or threads < 0:
        raise ValueError(f"s2l2.stokes_basis: threads must be an integer >= 0, got {threads!r}")
    return _run_field("stokes_basis", "frame_x", field, w, None, check, int(threads), out)


def distance(a, b, *, out=None) -> np.ndarray:
    """d_S2L2(a, b) = ‖a − b‖₂ of S2L2 vectors (..., 12), leading dimensions broadcast: shape (...).

    The rotation-invariant metric; total: finite for finite input of any magnitude,
    +∞ when a difference is infinite, NaN when an entry is NaN.
    """
    x, y = _asarray("distance", "a", a), _asarray("distance", "b", b)
    _check_item("distance", "a", x, (12,), "S2L2 vectors")
    _check_item("distance", "b", y, (12,), "S2L2 vectors")
    try:
        lead = np.broadcast_shapes(x.shape[:-1], y.shape[:-1])
    except ValueError:
        raise ValueError(
            f"s2l2.distance: leading dimensions {x.shape[:-1]} and {y.shape[:-1]} do not broadcast"
        ) from None
    dtype = _precision([x, y])
    fa, fb = _flat(x, lead, (12,), dtype), _flat(y, lead, (12,), dtype)
    out = _output("distance", out, lead, dtype)
    _s2l2.run_distance(fa, fb, out.reshape(-1))
    return out


def _calculus(fn: str, call: str, inputs, out_item: Tuple[int, ...], check: bool, out) -> np.ndarray:
    """Runs the calculus call `call` on `inputs` (name, array-like, item shape, what), leading
    dimensions broadcast, into `out` (or a new array of shape lead + `out_item`)."""
    flats = _calculus_ready(inputs)
    if flats is not None:
        lead, dtype, flats = flats
        out = _output(fn, out, lead + out_item, dtype)
        _s2l2.run_calculus(call, flats, out.reshape(-1), bool(check))
        return out
    arrays = []
    for name, x, item, what in inputs:
        a = _asarray(fn, name, x)
        _check_item(fn, name, a, item, what)
        arrays.append((a, item))
    leads = [a.shape[: a.ndim - len(item)] for a, item in arrays]
    try:
        lead = np.broadcast_shapes(*leads)
    except ValueError:
        raise ValueError(
            f"s2l2.{fn}: leading dimensions {', '.join(map(str, leads))} do not broadcast"
        ) from None
    dtype = _precision([a for a, _ in arrays])
    flats = [_flat(a, lead, item, dtype) for a, item in arrays]
    out = _output(fn, out, lead + out_item, dtype)
    _s2l2.run_calculus(call, flats, out.reshape(-1), bool(check))
    return out


def _calculus_ready(inputs):
    """(lead, dtype, flat arrays) when every input of :func:`_calculus` is a C-contiguous
    float32/float64 array of one dtype, its item shape right and one leading shape for all
    (no conversion, no broadcast), else None (the general path)."""
    lead = dtype = None
    flats = []
    for _, x, item, _ in inputs:
        if not (type(x) is np.ndarray and x.dtype in _FAST_DTYPES and x.flags.c_contiguous):
            return None
        k = x.ndim - len(item)
        if k < 0 or x.shape[k:] != item or (lead is not None and (x.shape[:k] != lead or x.dtype != dtype)):
            return None
        lead, dtype = x.shape[:k], x.dtype
        flats.append(x.reshape(-1))
    return lead, dtype, flats


_FRAME = ((3, 3), "frame columns")
_MUELLER = ((4, 4), "Mueller matrices")


def rotate_stokes(s, from_frame, to_frame, *, check: bool = True, out=None) -> np.ndarray:
    """The Stokes vectors ``s`` (..., 4), given in the frames ``from_frame``, expressed in ``to_frame``.

    Frames (..., 3, 3) as columns (x̂, ŷ, ω̂), both at the same direction ω̂: with
    ``to = from R_z(ψ)``, s1 + i s2 becomes e^{−2iψ}(s1 + i s2); s0 and s3 are kept.
    Trig-free (the double angle from the frames' dot products). With ``check``, frames that
    are not rotations or do not share ω̂ raise ValueError ("frame is not a rotation …",
    "the frame's third column is not the direction"), naming the first such item.
    """
    return _calculus(
        "rotate_stokes",
        "rotate_stokes",
        [("s", s, (4,), "Stokes vectors"), ("from_frame", from_frame, *_FRAME), ("to_frame", to_frame, *_FRAME)],
        (4,),
        check,
        out,
    )


def rotate_mueller(m, in_old, in_new, out_old, out_new, *, check: bool = True, out=None) -> np.ndarray:
    """Mueller matrices ``m`` (..., 4, 4) re-expressed for new incoming and outgoing frames: (..., 4, 4).

    ``m`` takes Stokes vectors in ``in_old`` to Stokes vectors in ``out_old``; the result
    takes them from ``in_new`` to ``out_new``: change(out_old → out_new) · m ·
    change(in_new → in_old), as Mitsuba 3's ``rotate_mueller_basis`` with frames instead of
    reference vectors. Each old/new pair shares its direction (checked with ``check``).
    """
    frames = [(n, f, *_FRAME) for n, f in (("in_old", in_old), ("in_new", in_new), ("out_old", out_old), ("out_new", out_new))]
    return _calculus("rotate_mueller", "rotate_mueller", [("m", m, *_MUELLER)] + frames, (4, 4), check, out)


def lift(m, f_in, f_out, *, check: bool = True, out=None) -> np.ndarray:
    """The 12×12 S2L2 operators (..., 12, 12) of Mueller matrices ``m`` (..., 4, 4) from frame ``f_in`` to ``f_out``.

    ``L @ encode(f_in, s, form="matrix") == encode(f_out, m @ s, form="matrix")``: the operator
    acts on S2L2 vectors and is frame-free (the same element written for other frames, by
    :func:`rotate_mueller`, lifts to the same operator). With ``check``, frames that are not
    rotations raise ValueError.
    """
    return _calculus(
        "lift",
        "lift",
        [("m", m, *_MUELLER), ("f_in", f_in, *_FRAME), ("f_out", f_out, *_FRAME)],
        (12, 12),
        check,
        out,
    )


def rotate_stokes_basis(forward, current, target, *, check: bool = True, out=None) -> np.ndarray:
    """Mitsuba 3's ``mueller.rotate_stokes_basis(forward, basis_current, basis_target)``: (..., 4, 4).

    The Mueller rotator taking Stokes vectors with reference vector ``current`` to reference
    vector ``target``, about the unit direction ``forward`` (all (..., 3)); the frames are
    (b, ω × b, ω) with b made orthogonal to ω and normalized first (any finite non-zero
    scale). With ``check``: a non-unit ``forward`` or a reference vector within √tolerance
    rad of ±ω raises ValueError ("the reference vector is parallel to the direction").
    """
    vectors = [(n, v, (3,), "vectors") for n, v in (("forward", forward), ("current", current), ("target", target))]
    return _calculus("rotate_stokes_basis", "rotate_stokes_basis", vectors, (4, 4), check, out)


def _forms_doc() -> None:
    """Appends each kernel's forms, with the table's one-sentence summaries, to its docstring."""
    for k in KERNELS:
        f = globals().get(k)
        if f is None or f.__doc__ is None:
            continue
        lines = [f"- ``{e.form}``: {e.summary}" for e in TABLE if e.kernel == k]
        f.__doc__ += "\n    Forms (the kernel table):\n\n    " + "\n    ".join(lines) + "\n"


_forms_doc()

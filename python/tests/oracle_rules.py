"""The measurement rules of tests/oracle.rs, for the Python package: the oracle files of
tests/data (one per kernel-table entry), the error metric and the budgets.

The budgets and allowances are read from the generator's source
(codegen/src/accuracy.rs, the constants that tests/oracle.rs uses), not retyped:

- error unit: ulps of the output scale (√(5/(4π)) for ₂Y₂ₘ, 1 otherwise), ε = 2⁻⁵² or 2⁻²³;
- NaN-proof metric (``err``): NaN or ±∞ against a finite reference, or a finite value
  against NaN, is an infinite error; the same non-finite value is no error;
- f64 against the oracle beyond the off-unit allowance of direction forms
  (OFF_UNIT_PER_ETA · max(|η| − ROUNDING_DEFECT, 0), η = |ω|² − 1);
- f32 against f64 at the f32-rounded input (every row), and against the oracle on the
  rows whose inputs are exactly f32 values;
- the listed exemptions (squares below the normal range of a direction form) and the
  f32 underflow allowed on the geodesic field's lower branch only.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
ACCURACY_RS = ROOT / "codegen" / "src" / "accuracy.rs"


def _constants() -> Dict[str, float]:
    text = ACCURACY_RS.read_text(encoding="utf-8")
    out = {}
    for name, value, eps in re.findall(
        r"pub const (\w+): f64 = ([0-9.]+)( \* f64::EPSILON)?;", text
    ):
        out[name] = float(value) * (np.finfo(np.float64).eps if eps else 1.0)
    for need in ("BUDGET_F64", "BUDGET_F32", "OFF_UNIT_PER_ETA", "ROUNDING_DEFECT"):
        assert need in out, f"{ACCURACY_RS}: no `pub const {need}: f64 = …;`"
    return out


CONST = _constants()
BUDGET_F64 = CONST["BUDGET_F64"]
BUDGET_F32 = CONST["BUDGET_F32"]
EPS64 = float(np.finfo(np.float64).eps)
EPS32 = float(np.finfo(np.float32).eps)
MIN64 = float(np.finfo(np.float64).tiny)
MIN32 = float(np.finfo(np.float32).tiny)


def load(name: str, n_in: int) -> Tuple[List[str], np.ndarray, np.ndarray]:
    """(classes, inputs, outputs) of tests/data/NAME.csv with `n_in` input columns."""
    classes, rows = [], []
    for i, line in enumerate((DATA / f"{name}.csv").read_text(encoding="utf-8").splitlines()):
        if line.startswith("#") or not line.strip():
            continue
        fields = line.split(",")
        classes.append(fields[0])
        nums = [float(x) for x in fields[1:]]
        assert len(nums) > n_in, f"{name}.csv:{i + 1}: too few columns"
        rows.append(nums)
    a = np.array(rows, dtype=np.float64)
    return classes, a[:, :n_in], a[:, n_in:]


def scale(kernel: str) -> float:
    return math.sqrt(5.0 / (4.0 * math.pi)) if kernel == "sh2" else 1.0


def is_direction(entry) -> bool:
    """Whether the entry's frame input is a direction ω (3 scalars that are not angles)."""
    return entry.frame_len == 3 and not entry.has_angles


def unit_defect(x) -> float:
    """|ω|² − 1 of the first three inputs, exactly rounded."""
    s = sum(Fraction(float(c)) ** 2 for c in x[:3]) - 1
    return float(s)


def off_unit_allowance(eta: float) -> float:
    return CONST["OFF_UNIT_PER_ETA"] * max(abs(eta) - CONST["ROUNDING_DEFECT"], 0.0)


def exemption(entry, x, minimum: float, oracle) -> Optional[str]:
    """accuracy::exemption: squares of a direction form below the normal range."""
    if not is_direction(entry) or np.isnan(oracle).any():
        return None
    x = [float(v) for v in x]
    r2 = x[0] * x[0] + x[1] * x[1]
    f, k = entry.form, entry.kernel
    if f == "geodesic_lower" and (
        (k == "frame" and 4.0 * r2 < minimum) or (k != "frame" and 16.0 * r2 * r2 < minimum)
    ):
        return "geodesic lower branch"
    if f in ("theta_phi_field", "phi_theta_field") and 2.0 * r2 < minimum:
        return "θφ/φθ fields next to a pole"
    if f == "perspective":
        w, u = x[:3], x[3:6]
        c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        if 2.0 * sum(v * v for v in c) < minimum:
            return "perspective: u nearly ∥ ω"
    return None


def err(computed, reference, unit: float) -> np.ndarray:
    """accuracy::err, elementwise: never NaN."""
    c = np.asarray(computed, dtype=np.float64)
    r = np.asarray(reference, dtype=np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        both = np.isfinite(c) & np.isfinite(r)
        same = (c == r) | (np.isnan(c) & np.isnan(r))
        d = np.abs(np.where(both, c - r, 0.0)) / unit
    return np.where(both, d, np.where(same, 0.0, np.inf))


def worst(values) -> float:
    """The largest of the errors; NaN if any is NaN (0 for none)."""
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        return 0.0
    return float("nan") if np.isnan(v).any() else float(v.max())


Evaluate = Callable[[object, np.ndarray, type], np.ndarray]


def measure(entry, inputs: np.ndarray, oracle: np.ndarray, evaluate: Evaluate) -> Dict[str, float]:
    """The errors of `evaluate(entry, inputs, dtype) -> outputs (n, output_len)` on the
    oracle rows: f64 ulps, f32 ulps (worst of vs f64 and vs oracle), rows exempt."""
    s = scale(entry.kernel)
    u64, u32 = EPS64 * s, EPS32 * s
    with np.errstate(over="ignore"):
        x32 = inputs.astype(np.float32).astype(np.float64)
    o64 = evaluate(entry, inputs, np.float64)
    o32 = evaluate(entry, x32, np.float32)
    o64_at_32 = evaluate(entry, x32, np.float64)
    f64_err, f32_err, exempt = [], [], 0
    for i in range(len(inputs)):
        eta = unit_defect(inputs[i]) if is_direction(entry) else 0.0
        allow = off_unit_allowance(eta)

        def beyond(got, unit):
            return worst(np.maximum(err(got, oracle[i], 1.0) - allow, 0.0) / unit)

        if exemption(entry, inputs[i], MIN64, oracle[i]):
            exempt += 1
        else:
            f64_err.append(beyond(o64[i], u64))
        if exemption(entry, x32[i], MIN32, oracle[i]):
            exempt += 1
            continue
        finite32, finite64 = np.isfinite(o32[i]).all(), np.isfinite(o64_at_32[i]).all()
        if not finite32 and finite64 and entry.form == "geodesic_lower":
            continue  # f32 underflow, allowed on this branch only
        f32_err.append(worst(err(o32[i], o64_at_32[i], u32)))
        if all(v == x32[i][j] or math.isnan(v) for j, v in enumerate(inputs[i])):
            f32_err.append(beyond(o32[i], u32))
    return {"f64": worst(f64_err), "f32": worst(f32_err), "exempt": exempt, "rows": len(inputs)}


def within_budget(m: Dict[str, float]) -> bool:
    """Written so that a NaN error is over budget."""
    return bool(m["f64"] <= BUDGET_F64 and m["f32"] <= BUDGET_F32)

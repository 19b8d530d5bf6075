"""Every kernel-table entry, called through the Python API in f64 and f32, against the
committed 50-digit oracle vectors (tests/data/ENTRY.csv) with the budgets and rules of
tests/oracle.rs (oracle_rules.py)."""

import numpy as np
import pytest

import s2l2
from oracle_rules import BUDGET_F64, DATA, EPS64, load, measure, scale, within_budget


def evaluate(entry, x, dtype):
    """The entry on the rows `x` (data order: matrices row by row, then the second
    input) through s2l2's public function of its kernel; outputs as (n, output_len) f64
    in the raw kernel's order (complex as re, im pairs; frames column by column)."""
    x = np.asarray(x, dtype=dtype)
    frame = x[:, : entry.frame_len]
    if entry.form == "matrix":
        frame = frame.reshape(-1, 3, 3).swapaxes(1, 2)  # rows of F -> columns
    f = getattr(s2l2, entry.kernel)
    if entry.second_len:
        out = f(frame, x[:, entry.frame_len :], form=entry.form)
    else:
        out = f(frame, form=entry.form)
    assert out.shape[0] == len(x)
    if np.iscomplexobj(out):
        assert out.dtype == np.result_type(dtype, np.complex64)
        out = np.ascontiguousarray(out).view(out.real.dtype)
    else:
        assert out.dtype == dtype
    return out.reshape(len(x), -1).astype(np.float64)


def rows(entry):
    path = DATA / f"{entry.name}.csv"
    assert path.exists(), f"{entry.name}: no oracle file {path}"
    classes, x, y = load(entry.name, entry.frame_len + entry.second_len)
    assert len(classes) > 0, f"{entry.name}: no oracle rows"
    assert y.shape[1] == entry.output_len, f"{entry.name}: output columns"
    return x, y


@pytest.mark.parametrize("entry", s2l2.TABLE, ids=lambda e: e.name)
def test_entry_matches_the_oracle_within_budget(entry):
    x, y = rows(entry)
    m = measure(entry, x, y, evaluate)
    assert within_budget(m), f"{entry.name}: over budget: {m}"
    # Not every row may be exempt.
    assert m["exempt"] < 2 * m["rows"], m


def test_every_kernel_of_the_table_has_its_function():
    assert len(s2l2.TABLE) > 0
    for k in s2l2.KERNELS:
        assert k in s2l2.__all__ and callable(getattr(s2l2, k, None)), f"no s2l2.{k}"


def test_the_measurement_fails_on_a_perturbed_or_nan_output():
    """The rules above can fail: one component of one row off by 5 ulps of the output
    scale, or NaN, is over budget (the unperturbed evaluation is within it)."""
    entry = next(e for e in s2l2.TABLE if e.name == "sh2_quaternion")
    x, y = rows(entry)
    assert within_budget(measure(entry, x, y, evaluate))

    def perturbed(delta):
        def ev(e, xs, dtype):
            out = evaluate(e, xs, dtype)
            if dtype == np.float64:
                out[3, 1] = out[3, 1] + delta if np.isfinite(delta) else delta
            return out

        return ev

    m = measure(entry, x, y, perturbed(5 * EPS64 * scale("sh2")))
    assert not within_budget(m) and m["f64"] > BUDGET_F64, m
    m = measure(entry, x, y, perturbed(float("nan")))
    assert not within_budget(m) and m["f64"] == float("inf"), m

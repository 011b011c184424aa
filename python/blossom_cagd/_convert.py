"""Checks and conversions of array arguments (private)."""

from fractions import Fraction
import numbers

import numpy as np

from ._errors import InputError, NonFiniteError, ShapeError


def exact(x, name):
    """A Fraction from an int, a Fraction, or a string such as ``"1/3"`` or ``"2.4"``."""
    if isinstance(x, (bool, np.bool_)):
        raise InputError(f"{name}: a boolean is not a number")
    if isinstance(x, str):
        s = x.strip()
        if "/" in s:
            s = "/".join(part.strip() for part in s.split("/"))
        try:
            f = Fraction(s)
        except (ValueError, ZeroDivisionError) as e:
            raise InputError(
                f'{name}: "{x}" is not a number (use e.g. "2.4" or "12/5")'
            ) from e
        return f
    if isinstance(x, Fraction):
        return x
    if isinstance(x, numbers.Integral):
        return Fraction(int(x))
    raise InputError(f"{name}: {x!r} is not exact")


def _leaf_float(x, name):
    if isinstance(x, (str, Fraction)):
        return float(exact(x, name))
    if isinstance(x, (bool, np.bool_)):
        raise InputError(f"{name}: a boolean is not a number")
    if isinstance(x, numbers.Real):
        return float(x)
    if isinstance(x, numbers.Complex):
        raise InputError(f"{name}: complex numbers are not accepted")
    raise InputError(f"{name}: {type(x).__name__} is not a number")


def _nested_floats(x, name):
    if isinstance(x, (list, tuple)):
        return [_nested_floats(v, f"{name}[{i}]") for i, v in enumerate(x)]
    if isinstance(x, np.ndarray):
        return _nested_floats(x.tolist(), name)
    return _leaf_float(x, name)


def index_text(idx):
    return "".join(f"[{int(i)}]" for i in idx)


def check_finite(a, name):
    if a.size and not np.isfinite(a).all():
        idx = np.argwhere(~np.isfinite(a))[0]
        raise NonFiniteError(f"{name}{index_text(idx)}: not finite")


def float_array(x, name, *, ndim=None, min_ndim=None, finite=True):
    """``x`` as a contiguous float64 array.

    Integer and boolean-free numeric arrays are converted; numpy object and string arrays are
    refused; nested lists may hold Fractions and exact strings (rounded to the nearest double).
    """
    if isinstance(x, np.ndarray):
        kind = x.dtype.kind
        if kind == "O":
            raise InputError(
                f"{name}: object arrays are not accepted (pass a float array, or a list of "
                "numbers, Fractions or strings such as '1/3')"
            )
        if kind == "c":
            raise InputError(f"{name}: complex arrays are not accepted")
        if kind not in "iuf":
            raise InputError(f"{name}: arrays of dtype {x.dtype} are not accepted")
        a = np.asarray(x, dtype=np.float64, order="C")
    else:
        try:
            a = np.asarray(x, dtype=np.float64)
        except (TypeError, ValueError):
            nested = _nested_floats(x, name)
            try:
                a = np.asarray(nested, dtype=np.float64)
            except ValueError as e:
                raise ShapeError(f"{name}: rows of different lengths") from e
        a = np.asarray(a, order="C")
    if ndim is not None and a.ndim != ndim:
        raise ShapeError(f"{name}: expected {ndim} dimensions, got shape {a.shape}")
    if min_ndim is not None and a.ndim < min_ndim:
        raise ShapeError(
            f"{name}: expected at least {min_ndim} dimensions, got shape {a.shape}"
        )
    if finite:
        check_finite(a, name)
    return a


def weights_array(w, name, shape):
    if w is None:
        return None
    a = float_array(w, name)
    if a.shape != tuple(shape):
        raise ShapeError(f"{name}: expected shape {tuple(shape)}, got {a.shape}")
    bad = np.argwhere(a <= 0)
    if bad.size:
        idx = bad[0]
        raise _weight_error(f"{name}{index_text(idx)}: {a[tuple(idx)]} is not positive")
    return a


def _weight_error(msg):
    from ._errors import WeightError

    return WeightError(msg)


def json_number(x, name):
    """A number for the JSON formats: exact values as strings, floats as floats."""
    if isinstance(x, (bool, np.bool_)):
        raise InputError(f"{name}: a boolean is not a number")
    if isinstance(x, Fraction):
        return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"
    if isinstance(x, str):
        f = exact(x, name)
        return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"
    if isinstance(x, numbers.Integral):
        return int(x)
    if isinstance(x, numbers.Real):
        v = float(x)
        if not np.isfinite(v):
            raise NonFiniteError(f"{name}: not finite")
        return v
    raise InputError(f"{name}: {type(x).__name__} is not a number")


def json_rows(rows, name, width=None):
    """Nested rows of numbers for the JSON formats, exact entries kept exact."""
    if isinstance(rows, np.ndarray):
        if rows.dtype.kind == "O":
            raise InputError(f"{name}: object arrays are not accepted (pass a list)")
        rows = rows.tolist()
    out = []
    for i, r in enumerate(rows):
        if isinstance(r, np.ndarray):
            r = r.tolist()
        if not isinstance(r, (list, tuple)):
            raise ShapeError(f"{name}[{i}]: expected a row of numbers")
        if width is not None and len(r) != width:
            raise ShapeError(f"{name}[{i}]: expected {width} numbers, got {len(r)}")
        out.append([json_number(v, f"{name}[{i}][{j}]") for j, v in enumerate(r)])
    return out

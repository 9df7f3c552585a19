"""Checks of user input, done once at the boundary of the library.

Every public function validates its arguments with these helpers, so that bad input from
Python, from the command line or from a papermill parameter gives a ``ValueError`` naming the
parameter, its value and the allowed range -- never a NaN or a traceback from deep in numpy.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["real", "integer", "choice", "real_array", "boolean", "sequence", "known_parameters"]


def _fmt_range(low, high, low_open, high_open):
    lo = "(" if low_open else "["
    hi = ")" if high_open else "]"
    # numpy scalars as plain numbers ("0.0", not "np.float64(0.0)")
    low_s = "-inf" if low is None else repr(low.item() if isinstance(low, np.generic) else low)
    high_s = "inf" if high is None else repr(high.item() if isinstance(high, np.generic) else high)
    return f"{lo}{low_s}, {high_s}{hi}"


def _check_bounds(name, value, low, high, low_open, high_open, what):
    bad_low = low is not None and (value < low or (low_open and value == low))
    bad_high = high is not None and (value > high or (high_open and value == high))
    if bad_low or bad_high:
        raise ValueError(
            f"{name} = {what} is out of range: allowed {_fmt_range(low, high, low_open, high_open)}"
        )


def real(name, value, low=None, high=None, *, low_open=False, high_open=False) -> float:
    """Return ``value`` as a finite float in the given range or raise ``ValueError``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} = {value!r} must be a real number")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} = {value!r} must be finite")
    _check_bounds(name, value, low, high, low_open, high_open, repr(value))
    return value


def integer(name, value, low=None, high=None) -> int:
    """Return ``value`` as an int in ``[low, high]`` or raise ``ValueError``."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} = {value!r} must be an integer, not a boolean")
    if not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and float(value).is_integer():
            value = int(value)  # 40.0 from a YAML file is fine
        else:
            raise ValueError(f"{name} = {value!r} must be an integer")
    value = int(value)
    _check_bounds(name, value, low, high, False, False, repr(value))
    return value


def boolean(name, value) -> bool:
    """Return ``value`` as a bool; accept only real booleans (not 'yes' or 0)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"{name} = {value!r} must be True or False")


def choice(name, value, allowed):
    """Return ``value`` if it is one of ``allowed`` or raise ``ValueError`` listing them."""
    if value not in allowed:
        raise ValueError(f"{name} = {value!r} is not one of {', '.join(map(repr, allowed))}")
    return value


def real_array(name, value, low=None, high=None, *, low_open=False, high_open=False) -> np.ndarray:
    """Return ``value`` as a float array, all finite and in range, or raise ``ValueError``.

    The message names the first offending element.
    """
    if value is None or isinstance(value, (str, bytes, bool, np.bool_)):
        raise ValueError(f"{name} = {value!r} must be a real number or an array of them")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} must be a real number or an array of them") from None
    bad = ~np.isfinite(arr)
    if low is not None:
        bad |= (arr < low) | ((arr == low) if low_open else False)
    if high is not None:
        bad |= (arr > high) | ((arr == high) if high_open else False)
    if np.any(bad):
        first = float(arr[bad].flat[0])
        where = "" if arr.ndim == 0 else f" (element {tuple(int(i) for i in np.argwhere(bad)[0])})"
        raise ValueError(
            f"{name} = {first!r}{where} is not allowed: values must be finite and in "
            f"{_fmt_range(low, high, low_open, high_open)}"
        )
    return arr


def sequence(name, value, min_length=0):
    """Return ``value`` as a list if it is a list or tuple (a YAML list) of at least ``min_length`` items,
    else raise ``ValueError``."""
    if isinstance(value, (list, tuple)):
        if len(value) < min_length:
            raise ValueError(f"{name} = {list(value)!r} has {len(value)} item(s): give at least {min_length}")
        return list(value)
    example = value if not isinstance(value, str) else value.strip("[] ") or "..."
    raise ValueError(f"{name} = {value!r} must be a list: with papermill pass it as YAML, "
                     f"-y \"{{{name}: [{example}]}}\" (-p gives a string)")


def known_parameters(namespace, declared):
    """Raise ``ValueError`` if papermill injected a parameter the notebook does not declare.

    Papermill only warns about an undeclared parameter (a misspelt ``-p reccompute True``
    silently runs with the default). The notebooks call this first in their checking cell, with
    their globals and the names of their parameters cell (a list or a space-separated string).
    The injected values are found in IPython's input history: papermill runs its cell, headed
    "# Parameters", just before this one. Outside papermill (JupyterLab, nbval) there is nothing
    to check.
    """
    import re

    declared = set(declared.split() if isinstance(declared, str) else declared)
    history = namespace.get("In")
    if not isinstance(history, list) or len(history) < 2:
        return
    previous = history[-2]
    if not isinstance(previous, str) or not previous.startswith("# Parameters"):
        return
    injected = re.findall(r"^([A-Za-z_]\w*) = ", previous, re.M)
    unknown = sorted(set(injected) - declared)
    if unknown:
        raise ValueError(f"unknown parameter{'s' if len(unknown) > 1 else ''} "
                         f"{', '.join(map(repr, unknown))}: this notebook's parameters are "
                         f"{', '.join(sorted(declared))}")


def folder(name, value):
    """Return ``value`` if it is a folder's path (a string or os.PathLike), else raise ``ValueError``."""
    import os

    if isinstance(value, (str, os.PathLike)) and str(value).strip():
        return value
    raise ValueError(f"{name} = {value!r} must be a folder's path (a string, e.g. \"figures\")")

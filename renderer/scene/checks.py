"""Value checks for scene files: each returns the value or raises InputError naming ``[section].key``.

Examples
--------
>>> _number("[camera].fov", 40, 1, 170)
40.0
>>> _choice("[style].mode", "sed", ("seed", "array"))
Traceback (most recent call last):
...
hatchgen.errors.InputError: [style].mode: 'sed' is not a valid choice (allowed: seed, array)
"""
from __future__ import annotations

import math
import numbers

from hatchgen.errors import InputError

__all__ = ["_fail", "_number", "_integer", "_vector", "_choice", "_boolean"]


def _fail(where, value, problem, allowed):
    raise InputError(f"{where}: {value!r} {problem} (allowed: {allowed})")


def _number(where, value, lo=-math.inf, hi=math.inf, *, lo_open=False):
    if not isinstance(value, numbers.Real) or isinstance(value, bool) or not math.isfinite(float(value)):
        _fail(where, value, "is not a finite number", f"a number in [{lo}, {hi}]")
    v = float(value)
    if v < lo or v > hi or (lo_open and v == lo):
        _fail(where, value, "is out of range", f"{'(' if lo_open else '['}{lo}, {hi}]")
    return v


def _integer(where, value, lo, hi):
    if not isinstance(value, numbers.Integral) or isinstance(value, bool):
        _fail(where, value, "is not an integer", f"{lo}..{hi}")
    if not lo <= int(value) <= hi:
        _fail(where, value, "is out of range", f"{lo}..{hi}")
    return int(value)


def _vector(where, value, lo=0.0, hi=math.inf, n=3):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        _fail(where, value, f"is not a list of {n} numbers", f"[{', '.join(['x'] * n)}] with each in [{lo}, {hi}]")
    return tuple(_number(where, v, lo, hi) for v in value)


def _choice(where, value, allowed):
    if not isinstance(value, str) or value not in allowed:
        _fail(where, value, "is not a valid choice", ", ".join(allowed))
    return value


def _boolean(where, value):
    if not isinstance(value, bool):
        _fail(where, value, "is not a boolean", "true, false")
    return value

"""Field checks shared by the description and the model options; each raises SpecError."""

import math
from numbers import Real

from engines.description.errors import SpecError


def _interval(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool) -> str:
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    lo_txt = "-inf" if lo is None else f"{lo:g}"
    hi_txt = "inf" if hi is None else f"{hi:g}"
    return f"{left}{lo_txt}, {hi_txt}{right}"


def number(
    field: str,
    value,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a float, checked to lie in the interval; SpecError naming ``field`` otherwise."""
    allowed = _interval(lo, hi, lo_open, hi_open) + (f" {unit}" if unit else "")
    if isinstance(value, bool) or not isinstance(value, Real):
        raise SpecError(field, f"must be a number in {allowed}, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise SpecError(field, f"must be a finite number in {allowed}, got {value!r}")
    too_low = lo is not None and (x <= lo if lo_open else x < lo)
    too_high = hi is not None and (x >= hi if hi_open else x > hi)
    if too_low or too_high:
        raise SpecError(field, f"must be in {allowed}, got {x:g}")
    return x


def integer(field: str, value, lo: int, hi: int) -> int:
    """``value`` as an int in ``[lo, hi]``; SpecError naming ``field`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, Real) or float(value) != int(value):
        raise SpecError(field, f"must be an integer in [{lo}, {hi}], got {value!r}")
    n = int(value)
    if not lo <= n <= hi:
        raise SpecError(field, f"must be an integer in [{lo}, {hi}], got {n}")
    return n


def choice(field: str, value, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``; SpecError naming ``field`` otherwise."""
    if value not in allowed:
        raise SpecError(field, f"must be one of {', '.join(repr(a) for a in allowed)}, got {value!r}")
    return value


def boolean(field: str, value) -> bool:
    """``value`` if it is a bool; SpecError naming ``field`` otherwise."""
    if not isinstance(value, bool):
        raise SpecError(field, f"must be true or false, got {value!r}")
    return value

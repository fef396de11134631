"""Field checks shared by the description and the model options; each raises SpecError."""

import math
from numbers import Integral, Real

from engines.description.errors import SpecError

SHOWN_CHARS = 80  # Longest rendering of an offending value in a message.


def _shown(value) -> str:
    """``repr(value)`` for a message: a huge integer as its size, anything else cut to SHOWN_CHARS."""
    if isinstance(value, Integral) and not isinstance(value, bool) and abs(int(value)).bit_length() > 64:
        return f"an integer of about {int(abs(int(value)).bit_length() * math.log10(2)) + 1} digits"
    text = repr(value)
    return text if len(text) <= SHOWN_CHARS else text[:SHOWN_CHARS - 3] + "..."


def _as_float(value) -> float | None:
    """``float(value)``, or None when it does not fit (an integer beyond the float range)."""
    try:
        return float(value)
    except OverflowError:
        return None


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
        raise SpecError(field, f"must be a number in {allowed}, got {_shown(value)}")
    x = _as_float(value)
    if x is None or not math.isfinite(x):
        raise SpecError(field, f"must be a finite number in {allowed}, got {_shown(value)}")
    too_low = lo is not None and (x <= lo if lo_open else x < lo)
    too_high = hi is not None and (x >= hi if hi_open else x > hi)
    if too_low or too_high:
        raise SpecError(field, f"must be in {allowed}, got {x:g}")
    return x


def integer(field: str, value, lo: int, hi: int) -> int:
    """``value`` as an int in ``[lo, hi]``; SpecError naming ``field`` otherwise."""
    whole = not isinstance(value, bool) and isinstance(value, Real)
    if whole and not isinstance(value, Integral):
        x = _as_float(value)
        whole = x is not None and math.isfinite(x) and x.is_integer()
    if not whole:
        raise SpecError(field, f"must be an integer in [{lo}, {hi}], got {_shown(value)}")
    n = int(value)
    if not lo <= n <= hi:
        raise SpecError(field, f"must be an integer in [{lo}, {hi}], got {_shown(n)}")
    return n


def choice(field: str, value, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``; SpecError naming ``field`` otherwise."""
    if value not in allowed:
        raise SpecError(field, f"must be one of {', '.join(repr(a) for a in allowed)}, got {_shown(value)}")
    return value


def boolean(field: str, value) -> bool:
    """``value`` if it is a bool; SpecError naming ``field`` otherwise."""
    if not isinstance(value, bool):
        raise SpecError(field, f"must be true or false, got {_shown(value)}")
    return value

"""Checks of the arguments of the public entry points.

Every entry point checks its arguments here before it builds anything: a
value of the wrong type raises :class:`TypeError` and a value outside its
range :class:`ValueError`, both naming the argument and what is allowed.
Nothing is converted silently: ``True``, ``"4"``, ``b"4"`` and arrays are not
numbers here, and ``2.5`` is not an integer.

Sizes are bounded as well: :func:`check_size` refuses a problem whose
estimated cost is above a documented bound unless the caller passes
``allow_large=True``.

This module imports neither NumPy nor CasADi (NumPy scalars are recognised
through the :mod:`numbers` registry, in which NumPy registers them).
"""

from __future__ import annotations

import math
import numbers
from typing import Any

__all__ = ["short_repr", "real_number", "finite_real", "integer", "flag", "check_size"]


def short_repr(value: Any) -> str:
    """``repr(value)``, cut to 60 characters (a huge integer, a long string)."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _describe(value: Any) -> str:
    return f"{type(value).__name__} {short_repr(value)}"


def real_number(name: str, value: Any) -> float:
    """``value`` as a float, if it is a real number.

    Accepted: :class:`int`, :class:`float`, NumPy integer and floating
    scalars and any other :class:`numbers.Real` (e.g. ``fractions.Fraction``).
    Refused with :class:`TypeError`: ``bool`` (also NumPy's), strings, bytes,
    arrays (0-d ones too), ``None``, complex numbers. An integer too large
    for a float raises :class:`ValueError`. NaN and infinities are returned.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number (int or float), got {_describe(value)}")
    try:
        return float(value)
    except OverflowError:
        raise ValueError(
            f"{name} = {short_repr(value)} is out of range: must be a finite real number"
        ) from None


def finite_real(name: str, value: Any) -> float:
    """:func:`real_number`, and finite (:class:`ValueError` otherwise)."""
    x = real_number(name, value)
    if not math.isfinite(x):
        raise ValueError(
            f"{name} = {short_repr(value)} is out of range: must be a finite real number"
        )
    return x


def _int_range(lo: int, hi: int | None) -> str:
    return f"an integer >= {lo}" if hi is None else f"an integer {lo} to {hi}"


def integer(name: str, value: Any, lo: int, hi: int | None = None) -> int:
    """``value`` as an int in ``[lo, hi]`` (``hi = None``: no upper bound).

    Accepted: :class:`int`, NumPy integer scalars and floats with an
    integral value (``4.0``). Refused: ``bool``, ``None``, strings, arrays
    (:class:`TypeError`); NaN, infinities, non-integral values and values out
    of the range (:class:`ValueError`, with the range).
    """
    allowed = _int_range(lo, hi)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be {allowed}, got {_describe(value)}")
    if isinstance(value, numbers.Integral):
        n = int(value)
    else:
        try:
            x = float(value)
        except OverflowError:
            x = math.inf
        if not (math.isfinite(x) and x.is_integer()):
            raise ValueError(f"{name} = {short_repr(value)} is out of range: must be {allowed}")
        n = int(x)
    if n < lo or (hi is not None and n > hi):
        raise ValueError(f"{name} = {short_repr(value)} is out of range: must be {allowed}")
    return n


def flag(name: str, value: Any) -> bool:
    """``value`` if it is a ``bool`` (Python's or NumPy's); :class:`TypeError` otherwise."""
    kind = type(value)
    numpy_bool = kind.__module__ == "numpy" and kind.__name__ in ("bool", "bool_")
    if numpy_bool or isinstance(value, bool):  # NumPy 2 names its type "bool", 1.x "bool_"
        return bool(value)
    raise TypeError(f"{name} must be True or False, got {_describe(value)}")


def check_size(
    what: str, size: float, bound: float, *, unit: str, cost: str, allow_large: bool
) -> None:
    """Refuse a problem whose size is above ``bound`` unless ``allow_large``.

    Parameters
    ----------
    what : str
        The sized quantity as the caller spells it (e.g.
        ``"periods * samples_per_period"``).
    size, bound : float
        Its value and the largest value accepted without ``allow_large``.
    unit : str
        What ``size`` counts (e.g. ``"samples"``).
    cost : str
        The estimated cost of ``size`` in memory or time, said in the message.
    allow_large : bool
        Accept any size (the caller asked for it deliberately).
    """
    if flag("allow_large", allow_large) or size <= bound:
        return
    raise ValueError(
        f"{what} = {size:.6g}{' ' + unit if unit else ''} is above the bound of "
        f"{bound:.6g} ({cost}); "
        f"pass allow_large=True to run it anyway"
    )

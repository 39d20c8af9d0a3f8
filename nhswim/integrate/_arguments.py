"""The checked arguments of :func:`~nhswim.simulate` and :func:`~nhswim.simulate_chain`.

Every check runs before anything is built. Bad types raise
:class:`TypeError`, bad values :class:`ValueError`, both naming the argument
and its allowed range. A run larger than :data:`MAX_PERIODS` strokes or
:data:`MAX_SAMPLES` output samples is refused unless ``allow_large=True``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from nhswim._bounds import MAX_PERIODS, MAX_SAMPLES
from nhswim._checks import check_size, finite_real, integer, real_number, short_repr
from nhswim.integrate._options import IDASOptions

__all__ = [
    "MAX_PERIODS",
    "MAX_SAMPLES",
    "check_sampling",
    "idas_options",
    "initial_values",
    "output_times",
]

#: Estimated cost of a stroke (s) and of an output sample (bytes).
_SECONDS_PER_STROKE = 1e-3
_BYTES_PER_SAMPLE = 200


def check_sampling(
    periods: Any, samples_per_period: Any, steady_tol: Any, allow_large: Any
) -> tuple[int, int, float]:
    """``periods``, ``samples_per_period`` and ``steady_tol``, checked.

    Raises
    ------
    TypeError, ValueError
        On a bad argument, named with its allowed range, and on a run above
        :data:`MAX_PERIODS` or :data:`MAX_SAMPLES` without ``allow_large``.
    """
    periods = integer("periods", periods, 1)
    n = integer("samples_per_period", samples_per_period, 8)
    tol = finite_real("steady_tol", steady_tol)
    if not (0 < tol < 1):
        raise ValueError(f"steady_tol = {steady_tol!r} is out of range: must be > 0 and < 1")
    check_size(
        "periods",
        periods,
        MAX_PERIODS,
        unit="strokes",
        cost=f"about {periods * _SECONDS_PER_STROKE:.3g} s of integration",
        allow_large=allow_large,
    )
    check_size(
        "periods * samples_per_period",
        periods * n,
        MAX_SAMPLES,
        unit="samples",
        cost=f"about {periods * n * _BYTES_PER_SAMPLE / 1e9:.3g} GB of output",
        allow_large=allow_large,
    )
    return periods, n, tol


def idas_options(options: Any, rtol: Any, atol: Any) -> IDASOptions:
    """``options`` (or the defaults) with the ``rtol``/``atol`` shortcuts applied."""
    if options is not None and not isinstance(options, IDASOptions):
        raise TypeError(f"options must be an IDASOptions or None, got {type(options).__name__}")
    opts = options or IDASOptions()
    if rtol is None and atol is None:
        return opts
    return IDASOptions(
        rtol=opts.rtol if rtol is None else rtol,
        atol=opts.atol if atol is None else atol,
        max_steps=opts.max_steps,
        max_order=opts.max_order,
    )


def initial_values(initial: Any, allowed: Sequence[str]) -> dict[str, float]:
    """The entries of ``initial`` (a mapping of state names to finite reals).

    Raises
    ------
    TypeError
        When ``initial`` is not a mapping, or a value not a real number.
    ValueError
        On an unknown state name or a value that is not finite.
    """
    if initial is None:
        return {}
    if not isinstance(initial, Mapping):
        raise TypeError(
            f"initial must be a mapping of state names ({', '.join(allowed)}) to "
            f"numbers, got {type(initial).__name__} {short_repr(initial)}"
        )
    out: dict[str, float] = {}
    for k, val in initial.items():
        if k not in allowed:
            raise ValueError(f"initial: unknown state {k!r}; allowed: {', '.join(allowed)}")
        out[k] = finite_real(f"initial[{k!r}]", val)
    return out


def _times(t_eval: Any) -> np.ndarray:
    """``t_eval`` as a float array: a one-dimensional sequence of real numbers."""
    wrong = TypeError(
        f"t_eval must be a one-dimensional sequence of times, got "
        f"{type(t_eval).__name__} {short_repr(t_eval)}"
    )
    if isinstance(t_eval, np.ndarray):
        if t_eval.ndim != 1:
            raise wrong
        if t_eval.dtype.kind in "iuf":
            return t_eval.astype(float)
    if isinstance(t_eval, (str, bytes, Mapping)):
        raise wrong
    try:
        values = list(t_eval)
    except TypeError:
        raise wrong from None
    return np.array([real_number("t_eval", x) for x in values], dtype=float)


def output_times(T: float, periods: int, n: int, t_eval: Any):
    """The regular grid, the IDAS output times and the checked ``t_eval`` (or None).

    The output times are the regular grid of ``n`` samples per stroke, joined
    with ``t_eval`` when it is given. ``t_eval`` must be a non-empty, strictly
    increasing sequence of finite real times in ``[0, periods T]``.
    """
    t_end = periods * T
    grid = np.arange(periods * n + 1) * (T / n)
    grid[-1] = t_end
    if t_eval is None:
        return grid, grid, None
    t = _times(t_eval)
    if t.size == 0 or not np.all(np.isfinite(t)):
        raise ValueError("t_eval must be a non-empty sequence of finite times")
    if np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0))
        raise ValueError(
            f"t_eval must be strictly increasing: t_eval[{i + 1}] = {float(t[i + 1])!r} "
            f"follows t_eval[{i}] = {float(t[i])!r}"
        )
    if t[0] < 0 or t[-1] > t_end * (1 + 1e-12):
        raise ValueError(
            f"t_eval spans [{t[0]:g}, {t[-1]:g}] s; allowed range is [0, {t_end:g}] s (periods * T)"
        )
    return grid, np.union1d(grid, t), t

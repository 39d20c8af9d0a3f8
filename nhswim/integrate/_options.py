"""Tolerances and limits of the SUNDIALS IDAS integrator."""

from __future__ import annotations

import math
from dataclasses import dataclass

from nhswim._checks import finite_real, integer, real_number

__all__ = ["IDASOptions"]

#: Smallest absolute tolerance accepted (see :class:`IDASOptions`).
MIN_ATOL = 1e-30
#: Largest ``max_steps`` accepted (see :class:`IDASOptions`).
MAX_STEPS = 2**31 - 1


@dataclass(frozen=True)
class IDASOptions:
    """Tolerances and limits of the IDAS integrator.

    Parameters
    ----------
    rtol : float
        Relative tolerance (0 < rtol < 1).
    atol : float
        Absolute tolerance, in the units of each state (m, m/s, rad)
        (``MIN_ATOL`` = 1e-30 <= atol < inf). IDAS weights errors by
        ``1 / (rtol |y| + atol)`` and squares the weighted errors: from a
        state at rest, an ``atol`` below about 1e-154 makes that square
        overflow and the run hang (measured: ``atol = 1e-100`` fails at once
        with too much work, ``1e-200`` did not finish).
    max_steps : int
        Most internal steps between two output times (1 to
        ``MAX_STEPS`` = 2**31 - 1, SUNDIALS' ``mxstep`` as a 32-bit int).
    max_order : int
        Highest BDF order (1 to 5).

    Raises
    ------
    TypeError
        On a value of the wrong type, named.
    ValueError
        On a value out of its range, named with the range.

    See Also
    --------
    nhswim.simulate : Takes them as ``options`` (``rtol``, ``atol`` override them).
    nhswim.integrate.simulate_chain : The same for a chain swimmer.

    Examples
    --------
    Ten strokes from rest with tolerances looser by four decades: the last
    stroke's mean speed agrees with the default run to six digits.

    >>> from nhswim import IDASOptions, Params, SlotCarModel, simulate
    >>> model = SlotCarModel(Params.table1())
    >>> loose = IDASOptions(rtol=1e-6, atol=1e-8)
    >>> u_loose = simulate(model, periods=10, samples_per_period=16, options=loose).cycle["U"]
    >>> u_tight = simulate(model, periods=10, samples_per_period=16).cycle["U"]
    >>> print(f"{u_loose.iloc[-1]:.6f} {u_tight.iloc[-1]:.6f}")  # m/s
    0.482595 0.482595
    >>> IDASOptions(atol=1e-200)
    Traceback (most recent call last):
    ...
    ValueError: atol = 1e-200 is out of range: must be >= 1e-30 and finite
    """

    rtol: float = 1e-10
    atol: float = 1e-12
    max_steps: int = 100_000
    max_order: int = 5

    def __post_init__(self):
        rtol = finite_real("rtol", self.rtol)
        if not (0 < rtol < 1):
            raise ValueError(f"rtol = {self.rtol!r} is out of range: must be > 0 and < 1")
        atol = real_number("atol", self.atol)
        if not (MIN_ATOL <= atol < math.inf):
            raise ValueError(
                f"atol = {self.atol!r} is out of range: must be >= {MIN_ATOL:g} and finite"
            )
        object.__setattr__(self, "rtol", rtol)
        object.__setattr__(self, "atol", atol)
        object.__setattr__(self, "max_steps", integer("max_steps", self.max_steps, 1, MAX_STEPS))
        object.__setattr__(self, "max_order", integer("max_order", self.max_order, 1, 5))

    def casadi(self) -> dict:
        """The options as :func:`casadi.integrator` expects them."""
        return {
            "reltol": float(self.rtol),
            "abstol": float(self.atol),
            "max_num_steps": int(self.max_steps),
            "max_order": float(self.max_order),
            "calc_ic": True,
        }

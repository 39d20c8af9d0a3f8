"""Grid convergence of a computed quantity: observed order, Richardson extrapolation, GCI.

For three solutions ``f1, f2, f3`` on grids of spacing ``h1 < h2 < h3``
(fine to coarse), the observed order ``p`` is the one for which
``f = f0 + C h^p`` passes through all three:

    e32 / e21 = r21^p (r32^p - 1) / (r21^p - 1),

with ``e21 = f2 - f1``, ``e32 = f3 - f2``, ``r21 = h2 / h1`` and
``r32 = h3 / h2`` (``p = ln(e32 / e21) / ln r`` for a constant ratio
``r``); it is found by bisection.  The extrapolated value is
``f_ext = (r21^p f1 - f2) / (r21^p - 1)`` and the fine-grid convergence
index is ``GCI = F_s |(f1 - f2) / f1| / (r21^p - 1)`` with the safety
factor ``F_s = 1.25`` for three grids: Roache (1994), J. Fluids Eng. 116,
405-413, as set out step by step in Celik et al. (2008), J. Fluids Eng.
130, 078001.  Where no positive order fits (the changes alternate in sign,
or do not shrink fast enough: ``e32 / e21 <= ln r32 / ln r21``) there is
no asymptotic range, and the order, the extrapolation and the index are
NaN rather than a number that means nothing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["grid_convergence_index"]


def grid_convergence_index(
    values: Sequence[float], spacings: Sequence[float], *, safety: float = 1.25
) -> dict[str, float | bool]:
    """Observed order, Richardson extrapolation and GCI from three grids.

    Parameters
    ----------
    values : sequence of float
        The quantity on the three grids, finest first.
    spacings : sequence of float
        Their representative spacings ``h1 < h2 < h3`` (any unit; only the
        ratios matter).
    safety : float
        Safety factor ``F_s`` of the index, in ``[1, 3]`` (1.25 for three
        grids, Roache's).

    Returns
    -------
    dict
        ``monotone`` (the changes shrink with one sign), ``order`` ``p``,
        ``extrapolated`` ``f_ext``, ``gci_fine`` and ``gci_medium`` (relative
        uncertainties of ``f1`` and ``f2``), ``asymptotic`` (``gci_medium /
        (r21^p gci_fine)``, near 1 in the asymptotic range), ``change_fine``
        ``|f1 - f2| / |f1|`` and the ratios ``r21``, ``r32``; NaN where not
        monotone.

    Raises
    ------
    ValueError
        If there are not three finite values and three increasing positive
        spacings, or ``safety`` is out of range.

    See Also
    --------
    nhswim.cfd.taylor_green_space : Observed orders against an exact solution.

    Examples
    --------
    ``f(h) = 1 + 0.5 h^2`` on grids refined by 2 and then by 1.5: the order,
    the limit and the fine grid's error come back exactly:

    >>> from nhswim.cfd import grid_convergence_index
    >>> h = [0.1, 0.2, 0.3]
    >>> g = grid_convergence_index([1 + 0.5 * x**2 for x in h], h)
    >>> round(g["order"], 9), round(g["extrapolated"], 12), g["monotone"]
    (2.0, 1.0, True)
    >>> round(g["gci_fine"] / 1.25, 12)  # |f1 - f_ext| / f1
    0.004975124378

    Changes that grow are not convergence:

    >>> grid_convergence_index([0.171, 0.092, 0.023], [1, 2, 4])["order"]
    nan
    """
    f = [float(v) for v in values]
    h = [float(v) for v in spacings]
    if len(f) != 3 or len(h) != 3:
        raise ValueError(
            f"values and spacings must have three entries each, got {len(f)} and {len(h)}"
        )
    if not all(math.isfinite(v) for v in f):
        raise ValueError(f"values = {f!r} must be finite")
    if not (all(math.isfinite(v) for v in h) and 0 < h[0] < h[1] < h[2]):
        raise ValueError(f"spacings = {h!r} must be positive and increasing (finest first)")
    if not (1.0 <= float(safety) <= 3.0):
        raise ValueError(f"safety = {safety!r} is not in the allowed range [1, 3]")
    r21, r32 = h[1] / h[0], h[2] / h[1]
    e21, e32 = f[1] - f[0], f[2] - f[1]
    out: dict[str, float | bool] = {
        "r21": r21,
        "r32": r32,
        "change_fine": abs(e21) / abs(f[0]) if f[0] != 0 else math.nan,
    }
    nan = {
        "monotone": False,
        "order": math.nan,
        "extrapolated": math.nan,
        "gci_fine": math.nan,
        "gci_medium": math.nan,
        "asymptotic": math.nan,
    }
    if e21 == 0 and e32 == 0:  # converged to the digit on all three
        return {**out, **nan, "monotone": True, "extrapolated": f[0], "gci_fine": 0.0}
    # f = f0 + C h^p gives e32 / e21 = r21^p (r32^p - 1) / (r21^p - 1), which
    # grows with p from ln r32 / ln r21 at p -> 0: a positive order exists
    # only above that
    ratio = e32 / e21 if e21 != 0 else math.nan
    l21, l32 = math.log(r21), math.log(r32)
    if not (ratio > l32 / l21):
        return {**out, **nan}

    def mismatch(q: float) -> float:
        return q * l21 + math.log(math.expm1(q * l32) / math.expm1(q * l21)) - math.log(ratio)

    lo, hi = 1e-9, 1.0
    while mismatch(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > 64:  # an order above 64: the changes are round-off
            return {**out, **nan}
    for _ in range(200):
        p = 0.5 * (lo + hi)
        if mismatch(p) < 0:
            lo = p
        else:
            hi = p
        if hi - lo < 1e-15 * hi:
            break
    p = 0.5 * (lo + hi)
    a21, a32 = r21**p, r32**p
    ext = (a21 * f[0] - f[1]) / (a21 - 1.0)
    gci_fine = safety * abs(e21 / f[0]) / (a21 - 1.0) if f[0] != 0 else math.nan
    gci_medium = safety * abs(e32 / f[1]) / (a32 - 1.0) if f[1] != 0 else math.nan
    return {
        **out,
        "monotone": True,
        "order": p,
        "extrapolated": ext,
        "gci_fine": gci_fine,
        "gci_medium": gci_medium,
        "asymptotic": gci_medium / (a21 * gci_fine) if gci_fine else math.nan,
    }

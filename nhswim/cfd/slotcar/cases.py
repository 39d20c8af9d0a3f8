"""The paper's Table 2: named self-propelled slot-car cases and their viscosities.

Every row of Table 2 is a named case ``caseX_tYY_aZZ_reW``: fin configuration
``X`` (1-4), stroke period ``T = YY/10``, amplitude ``a = ZZ/10`` rad (``015``
is 0.15) and Reynolds-number group ``W``.  The baseline row of each fin
configuration also answers to ``case1`` ... ``case4``.

Fin configurations (``L_f/L2``, ``L_LE/L2``): 1 = (1, 0), 2 = (0.5, 0.12),
3 = (0.5, 0.25), 4 = (0.5, 0.5).

**Viscosity.**  The paper gives ``Re_L = U_s L / nu`` and ``St = f 2 A_m / U_s``
but neither ``nu`` nor ``U_s``.  Their product ``St Re_L / f = 2 A_m L / nu``
is the same, about 5.1e3, in every row of the ``re3`` group, also where ``a``
changes, so the table's ``A_m`` is fixed, ``A_m = L2 sin(0.2)``, and ``nu``
is one value per group.  Each group's ``nu`` is the mean over its rows of
``2 f A_m L / (St Re_L)`` (:func:`group_viscosity`), and the paper's
steady speed of a row is then ``U_s = Re_L nu / L``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

__all__ = [
    "TABLE2",
    "Table2Row",
    "FIN_CONFIGS",
    "SLOTCAR_CASES",
    "group_viscosity",
    "slotcar_case",
    "parse_case_name",
]

#: (L_f/L2, L_LE/L2) of the four fin configurations.
FIN_CONFIGS: dict[int, tuple[float, float]] = {
    1: (1.0, 0.0),
    2: (0.5, 0.12),
    3: (0.5, 0.25),
    4: (0.5, 0.5),
}

_L2 = 0.333
_A_FIXED = _L2 * math.sin(0.2)


@dataclass(frozen=True)
class Table2Row:
    """One row of the paper's Table 2 (values as printed)."""

    name: str
    config: int
    period: float
    amplitude: float
    group: int
    resolution: str
    re_L: float
    st: float
    baseline: bool = False

    @property
    def frequency(self) -> float:
        """Stroke frequency ``f = 1/T``."""
        return 1.0 / self.period


def _row(name: str, resolution: str, re_L: float, st: float, baseline: bool = False):
    c, t, a, g = parse_case_name(name)
    return Table2Row(name, c, t, a, g, resolution, re_L, st, baseline)


def parse_case_name(name: str) -> tuple[int, float, float, int]:
    """``(config, T, a, group)`` from a name ``caseX_tYY_aZZ_reW``.

    Raises
    ------
    ValueError
        If the name does not follow the pattern.
    """
    m = re.fullmatch(r"case([1-4])_t(\d\d)_a(\d{2,3})_re([1-3])", name)
    if not m:
        raise ValueError(
            f"case = {name!r} does not follow the pattern caseX_tYY_aZZ_reW (X in 1-4, W in 1-3)"
        )
    c, t, a, g = m.groups()
    amp = int(a) / 10 if len(a) == 2 else int(a) / 100
    return int(c), int(t) / 10, amp, int(g)


#: Table 2 of the paper, row by row (case 2's baseline at three resolutions).
TABLE2: tuple[Table2Row, ...] = (
    _row("case1_t10_a02_re3", "R2", 7.05e3, 0.73, True),
    _row("case2_t10_a02_re3", "R1", 5.70e3, 0.90),
    _row("case2_t10_a02_re3", "R2", 6.26e3, 0.82, True),
    _row("case2_t10_a02_re3", "R3", 6.39e3, 0.80),
    _row("case3_t10_a02_re3", "R2", 7.73e3, 0.67, True),
    _row("case4_t10_a02_re1", "R2", 6.59e2, 1.95),
    _row("case4_t10_a02_re2", "R2", 2.80e3, 0.92),
    _row("case4_t10_a02_re3", "R2", 9.28e3, 0.58, True),
    _row("case4_t10_a015_re3", "R2", 5.33e3, 0.96),
    _row("case4_t10_a03_re3", "R2", 1.65e4, 0.31),
    _row("case4_t10_a04_re3", "R2", 2.22e4, 0.23),
    _row("case4_t05_a02_re3", "R2", 2.30e4, 0.45),
    _row("case4_t20_a02_re3", "R2", 2.83e3, 0.91),
    _row("case4_t40_a02_re3", "R2", 6.76e2, 1.90),
)

#: Names of the distinct cases (aliases ``case1`` ... ``case4`` for the baselines).
SLOTCAR_CASES: tuple[str, ...] = tuple(dict.fromkeys(r.name for r in TABLE2))
_ALIASES = {f"case{r.config}": r.name for r in TABLE2 if r.baseline}


def group_viscosity(group: int) -> float:
    """Kinematic viscosity ``nu`` (``L^2/T``) of a Reynolds-number group of Table 2.

    The mean over the group's rows of ``2 f A_m L / (St Re_L)`` with the fixed
    ``A_m = L2 sin(0.2)`` and ``L = 1`` (see the module notes).

    Parameters
    ----------
    group : int
        Reynolds-number group ``W`` of the case names, 1, 2 or 3.

    Returns
    -------
    float
        ``nu`` in ``L^2/T``.

    Raises
    ------
    ValueError
        If ``group`` is not 1, 2 or 3.

    See Also
    --------
    nhswim.cfd.slotcar_case : A row's parameters with this viscosity.
    nhswim.cfd.strouhal_numbers : ``St`` in both conventions.
    nhswim.cfd.swim_numbers : ``Re_L`` and ``St`` of a run.

    Examples
    --------
    >>> import math
    >>> from nhswim.cfd import TABLE2, group_viscosity
    >>> nu = group_viscosity(3)
    >>> round(nu * 1e5, 3)
    2.566

    Every row of group 3 satisfies ``St Re_L / f = 2 A_m L / nu`` with that
    one ``nu`` to within 4 %, ``a = 0.15 ... 0.4`` and ``T = 0.5 ... 4``
    alike:

    >>> a_m = 0.333 * math.sin(0.2)
    >>> ratios = [r.st * r.re_L / r.frequency / (2 * a_m / nu) for r in TABLE2 if r.group == 3]
    >>> len(ratios), round(min(ratios), 2), round(max(ratios), 2)
    (12, 0.99, 1.04)

    The groups' viscosities stand in the ratios 4 : 2 : 1:

    >>> round(group_viscosity(1) / nu, 2), round(group_viscosity(2) / nu, 2)
    (4.01, 2.0)
    """
    rows = [r for r in TABLE2 if r.group == group]
    if not rows:
        raise ValueError(f"group = {group!r} is not one of 1, 2, 3")
    return sum(2 * r.frequency * _A_FIXED / (r.st * r.re_L) for r in rows) / len(rows)


def slotcar_case(name: str) -> dict:
    """Physical parameters of a named Table 2 case.

    Parameters
    ----------
    name : str
        A name of ``nhswim.cfd.SLOTCAR_CASES`` (the rows of Table 2) or an
        alias ``case1`` ... ``case4``.

    Returns
    -------
    dict
        ``name``, ``config``, ``fin_length``, ``fin_leading_edge``,
        ``period``, ``amplitude``, ``group``, ``nu`` and the paper's values
        ``paper`` (a list of ``{resolution, Re_L, St, U_s}``, with ``U_s``
        derived as ``Re_L nu / L``).

    Raises
    ------
    ValueError
        If the name is not a case of Table 2 or an alias ``case1`` ... ``case4``.

    See Also
    --------
    nhswim.cfd.group_viscosity : The viscosity of a Reynolds group.
    nhswim.cfd.slotcar_config : A run configuration of the case.
    nhswim.cfd.SlotCarGeometry : The fin configuration as a geometry.

    Examples
    --------
    Case 4's baseline (alias ``case4``): fin configuration 4, ``T = 1``,
    ``a = 0.2`` rad, group 3; the paper's ``Re_L = 9.28e3`` gives
    ``U_s = 9280 nu = 0.2381 L/T``:

    >>> from nhswim.cfd import slotcar_case
    >>> c = slotcar_case("case4")
    >>> c["name"], c["config"], c["fin_length"], c["fin_leading_edge"]
    ('case4_t10_a02_re3', 4, 0.5, 0.5)
    >>> c["period"], c["amplitude"], c["group"], round(c["nu"] * 1e5, 3)
    (1.0, 0.2, 3, 2.566)
    >>> [(p["resolution"], p["Re_L"], p["St"], round(p["U_s"], 4)) for p in c["paper"]]
    [('R2', 9280.0, 0.58, 0.2381)]
    """
    full = _ALIASES.get(name, name)
    if full not in SLOTCAR_CASES:
        raise ValueError(
            f"case = {name!r} is not one of {sorted(SLOTCAR_CASES)} or {sorted(_ALIASES)}"
        )
    rows = [r for r in TABLE2 if r.name == full]
    r0 = rows[0]
    nu = group_viscosity(r0.group)
    lf, le = FIN_CONFIGS[r0.config]
    return {
        "name": full,
        "config": r0.config,
        "fin_length": lf,
        "fin_leading_edge": le,
        "period": r0.period,
        "amplitude": r0.amplitude,
        "group": r0.group,
        "nu": nu,
        "paper": [
            {"resolution": r.resolution, "Re_L": r.re_L, "St": r.st, "U_s": r.re_L * nu}
            for r in rows
        ],
    }

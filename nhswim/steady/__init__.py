"""How steady swimming is found: periodic orbits and their families.

* :func:`periodic_orbit`: one stroke by direct collocation
  (:class:`CollocationScheme`), solved by IPOPT or Newton, with Floquet
  multipliers (:func:`floquet_multipliers` gives them from IDAS instead);
* :func:`chain_orbit`: the steady stroke of a chain swimmer, a relative
  periodic orbit for a free head (heading change per stroke ``Delta``);
  :func:`optimal_gait`: the gait that maximises speed or minimises the cost
  of transport, in one NLP;
* :func:`harmonic_balance`: the orbit as a truncated Fourier series (of a
  chain swimmer too, :class:`ChainHarmonicBalanceResult`);
* :func:`continuation`: a branch of orbits in ``a``, ``omega`` or the drag,
  on a grid or by pseudo-arclength (:class:`ArclengthSolver`) through folds;
* :func:`sweep`: an ``a x omega`` map, on any executor;
* :func:`calibrate_drag`: the drag coefficient for a target speed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from nhswim._lazy import lazy_exports

#: Where each name lives (imported on first access, PEP 562: a single orbit
#: does not import pandas or SciPy's optimizer, which the branch tables and
#: the calibration need).
_EXPORTS: dict[str, str] = {
    "ArclengthSolver": "nhswim.steady._arclength",
    "BranchPoint": "nhswim.steady._arclength",
    "ContinuationError": "nhswim.steady._arclength",
    "DragCalibration": "nhswim.steady._calibration",
    "calibrate_drag": "nhswim.steady._calibration",
    "CollocationScheme": "nhswim.steady._collocation",
    "continuation": "nhswim.steady._continuation",
    "floquet_multipliers": "nhswim.steady._floquet",
    "HarmonicBalanceResult": "nhswim.steady._harmonic_balance",
    "harmonic_balance": "nhswim.steady._harmonic_balance",
    "OptimalGait": "nhswim.steady._optimal_gait",
    "optimal_gait": "nhswim.steady._optimal_gait",
    "PeriodicOrbit": "nhswim.steady._periodic_orbit",
    "periodic_orbit": "nhswim.steady._periodic_orbit",
    "ChainHarmonicBalanceResult": "nhswim.steady._chain_hb_result",
    "ChainOrbit": "nhswim.steady._relative_orbit",
    "ChainOrbitProblem": "nhswim.steady._relative_orbit",
    "chain_orbit": "nhswim.steady._chain_orbit",
    "sweep": "nhswim.steady._sweep",
}

__all__ = [
    "ArclengthSolver",
    "BranchPoint",
    "ChainHarmonicBalanceResult",
    "ChainOrbit",
    "ChainOrbitProblem",
    "CollocationScheme",
    "ContinuationError",
    "DragCalibration",
    "HarmonicBalanceResult",
    "OptimalGait",
    "PeriodicOrbit",
    "calibrate_drag",
    "chain_orbit",
    "continuation",
    "floquet_multipliers",
    "harmonic_balance",
    "optimal_gait",
    "periodic_orbit",
    "sweep",
]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
del lazy_exports


if TYPE_CHECKING:
    from nhswim.steady._arclength import ArclengthSolver, BranchPoint, ContinuationError
    from nhswim.steady._calibration import DragCalibration, calibrate_drag
    from nhswim.steady._chain_hb_result import ChainHarmonicBalanceResult
    from nhswim.steady._chain_orbit import chain_orbit
    from nhswim.steady._collocation import CollocationScheme
    from nhswim.steady._continuation import continuation
    from nhswim.steady._floquet import floquet_multipliers
    from nhswim.steady._harmonic_balance import HarmonicBalanceResult, harmonic_balance
    from nhswim.steady._optimal_gait import OptimalGait, optimal_gait
    from nhswim.steady._periodic_orbit import PeriodicOrbit, periodic_orbit
    from nhswim.steady._relative_orbit import ChainOrbit, ChainOrbitProblem
    from nhswim.steady._sweep import sweep

"""The result of a chain swimmer's harmonic balance: :class:`ChainHarmonicBalanceResult`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from nhswim.model._efficiency import Efficiency, stroke_efficiency
from nhswim.steady._hb_system import SUMMARY_SAMPLES, _basis

__all__ = ["ChainHarmonicBalanceResult", "make_result"]


@dataclass(frozen=True)
class ChainHarmonicBalanceResult:
    """A converged harmonic balance of a chain swimmer's steady stroke.

    Attributes
    ----------
    gait : numpy.ndarray
        The gait vector (``model.gait_names``).
    names : tuple of str
        The reduced state's entries (the head's position left out), as
        ``names`` of :class:`nhswim.steady.ChainOrbitProblem`.
    coefficients : pandas.DataFrame
        Columns ``k`` (the harmonic, 0 to ``H``) and ``<name>_cos``,
        ``<name>_sin`` per state (SI: rad, rad/s, m/s); row ``k = 0`` holds
        the means (in the ``*_cos`` columns, the ``*_sin`` entries zero).
        For a free head they are those of the periodic part ``zeta`` of
        the relative periodic stroke ``z(t) = g_{Delta t / T} zeta(t)``
        (heading without its drift, head velocity in the turning frame).
    mean_velocity : numpy.ndarray
        Displacement of the head over the stroke per period, in the frame
        of the stroke's start (heading zero), m/s.
    mean_speed : float
        Its magnitude (signed along the slot for a slot head), m/s.
    heading_change : float
        ``Delta``, rad per stroke (zero for a slot head).
    turning_rate : float
        ``Delta / T``, rad/s.
    efficiency : Efficiency
        Power, thrust, Froude efficiency, cost of transport, fin forces,
        stroke means on a fine grid of the Fourier waveform.
    harmonics : int
        Retained harmonics ``H``.
    samples : int
        Collocation phases per stroke ``N``.
    solver : str
        The solver that converged: ``"newton"`` or ``"ipopt"``.
    status : str
        ``"converged"``.
    iterations : int
        Iterations of that solver.
    max_residual : float
        Largest absolute projected residual at the solution (in the states'
        rates: rad/s, m/s^2, ...; rad for the free head's gauge).
    solve_time : float
        Wall time of the solve, s (without building or the warm start).

    See Also
    --------
    nhswim.harmonic_balance : The solve that returns it.
    nhswim.steady.chain_orbit : The same stroke by collocation.
    nhswim.HarmonicBalanceResult : The slot car's counterpart.

    Examples
    --------
    The built-in three-link swimmer with four harmonics: the mean speed is
    the mean of ``x_dot``, and the waveform starts at the coefficients'
    sum.

    >>> from nhswim import harmonic_balance
    >>> from nhswim.model import ChainModel, load_swimmer
    >>> hb = harmonic_balance(ChainModel(load_swimmer("three-link")), 4)
    >>> hb.names, hb.coefficients.shape, hb.as_vector().size
    (('theta', 'x_dot'), (5, 5), 18)
    >>> print(f"{hb.mean_speed:.6f} {hb.coefficients.x_dot_cos[0]:.6f}")  # m/s
    1.173074 1.173074
    >>> start = hb.evaluate([0.0])
    >>> bool(abs(start.x_dot[0] - hb.coefficients.x_dot_cos.sum()) < 1e-14)
    True
    """

    gait: np.ndarray
    names: tuple[str, ...]
    coefficients: pd.DataFrame = field(repr=False)
    mean_velocity: np.ndarray
    mean_speed: float
    heading_change: float
    turning_rate: float
    efficiency: Efficiency = field(repr=False)
    harmonics: int
    samples: int
    solver: str
    status: str
    iterations: int
    max_residual: float
    solve_time: float
    # set by make_result after construction (init=False: not constructor arguments)
    _vector: np.ndarray = field(init=False, repr=False)
    _model: Any = field(init=False, repr=False)
    _reduced: Any = field(init=False, repr=False)

    @property
    def period(self) -> float:
        """Stroke period, s."""
        return 2 * math.pi / float(self.gait[0])

    @property
    def U_s(self) -> float:
        """Mean speed (the slot car's name), m/s."""
        return self.mean_speed

    @property
    def fourier(self) -> pd.DataFrame:
        """Alias of ``coefficients``."""
        return self.coefficients

    def as_vector(self) -> np.ndarray:
        """The unknowns: each state's ``[mean, cos 1, sin 1, ..., cos H, sin H]`` in
        ``names`` order, then ``Delta`` for a free head; pass it (or the result) as
        ``initial`` to warm-start another solve."""
        return self._vector.copy()

    def states(self, t) -> np.ndarray:
        """The reduced state at times ``t`` (s), ``len(names) x len(t)``.

        For a free head it is the relative periodic stroke itself (heading
        ``Delta t / T`` plus its periodic part, head velocity turned with it).
        """
        t = np.atleast_1d(np.asarray(t, float)).ravel()
        return _states(self._reduced, self._vector, self.harmonics, self._pvec(), t, self.period)

    def _pvec(self) -> np.ndarray:
        return np.concatenate([self.gait, np.asarray(self._model.parameters, float)])

    def evaluate(self, t=None) -> pd.DataFrame:
        """The Fourier waveform and the forces it implies on a time grid.

        Parameters
        ----------
        t : array_like, optional
            Times, s; by default 128 points over one stroke.

        Returns
        -------
        pandas.DataFrame
            Columns ``t``, the reduced state (``names``), ``thrust`` (N),
            ``power_in`` (W) and ``lambda_<fin>`` (each fin's normal force, N).
        """
        if t is None:
            t = np.arange(128) * (self.period / 128)
        t = np.atleast_1d(np.asarray(t, float)).ravel()
        Z = self.states(t)
        out = _outputs(self._model, self._reduced, Z, t, self.gait)
        data: dict[str, Any] = {"t": t}
        data.update({n: Z[i] for i, n in enumerate(self.names)})
        data["thrust"] = out["thrust"][0]
        data["power_in"] = out["power_in"][0]
        for i, fin in enumerate(self._model.fin_names):
            data[f"lambda_{fin}"] = out["lambda"][i]
        return pd.DataFrame(data)

    def summary(self) -> dict:
        """JSON-friendly summary (the keys of :meth:`ChainOrbit.summary` where they apply)."""
        from nhswim.steady._relative_orbit import motion_summary

        out: dict[str, Any] = {
            **motion_summary(self._model, self),
            "harmonics": self.harmonics,
            "samples": self.samples,
            "solver": self.solver,
            "status": self.status,
            "iterations": self.iterations,
            "residual": self.max_residual,
        }
        out.update(self.efficiency.as_dict())
        return out


def _states(red, x, H: int, pvec, t: np.ndarray, T: float) -> np.ndarray:
    m = 2 * H + 1
    B, _ = _basis(2 * math.pi / T, H, t)
    C = np.asarray(x[: red.nr * m], float).reshape(red.nr, m)
    Z = C @ B.T
    if red.free:
        Z = red.rotated(Z, t, float(x[-1]) * t / T, pvec)
    return Z


def _outputs(model, red, Z: np.ndarray, t: np.ndarray, gait) -> dict[str, np.ndarray]:
    full = np.zeros((len(model.state_names), t.size))
    full[red.keep] = Z
    return model.outputs(full, t, gait)


def _quadrature(free: bool, N: int) -> tuple[np.ndarray, np.ndarray]:
    """Phases and weights of the stroke means: the trapezoidal rule (exact for the
    periodic waveforms of a slot head), Gauss--Legendre for a free head's turning
    frame."""
    M = max(SUMMARY_SAMPLES, 2 * N)
    if not free:
        return np.arange(M) / M, np.full(M, 1.0 / M)
    s, w = np.polynomial.legendre.leggauss(M)
    return 0.5 * (s + 1.0), 0.5 * w


def make_result(
    model, red, x, pvec, *, H, N, solver, status, iterations, max_residual, solve_time
) -> ChainHarmonicBalanceResult:
    """The :class:`ChainHarmonicBalanceResult` of converged unknowns ``x``."""
    g = np.asarray(pvec[: red.n_gait], float)
    T = 2 * math.pi / float(g[0])
    m = 2 * H + 1
    delta = float(x[-1]) if red.free else 0.0
    C = np.asarray(x[: red.nr * m], float).reshape(red.nr, m)
    table: dict[str, Any] = {"k": np.arange(H + 1)}
    for i, name in enumerate(red.names):
        table[f"{name}_cos"] = np.concatenate([C[i, :1], C[i, 1::2]])
        table[f"{name}_sin"] = np.concatenate([[0.0], C[i, 2::2]])
    s, w = _quadrature(red.free, N)
    Z = _states(red, x, H, pvec, s * T, T)
    out = _outputs(model, red, Z, s * T, g)
    names = model.free_names
    vel = np.array([out["coordinate_rates"][names.index(n)] for n in ("x", "y") if n in names])
    mean_vel = vel @ w
    if vel.shape[0] == 1:
        mean_vel = np.array([mean_vel[0], 0.0])
    speed = float(np.hypot(*mean_vel)) if red.free else float(mean_vel[0])
    thrust = out["thrust"][0]
    if red.free and speed > 0:
        d = mean_vel / speed
        ff = out["fin_force"]
        thrust = sum(ff[2 * i] * d[0] + ff[2 * i + 1] * d[1] for i in range(len(model.fin_names)))
    eff = stroke_efficiency(
        w,
        speed=speed,
        thrust=thrust,
        power_in=out["power_in"][0],
        drag_power=out["P_drag"][0],
        fin_forces=out["lambda"],
        torques=out["torque"],
    )
    result = ChainHarmonicBalanceResult(
        gait=g,
        names=red.names,
        coefficients=pd.DataFrame(table),
        mean_velocity=mean_vel,
        mean_speed=speed,
        heading_change=delta,
        turning_rate=delta / T,
        efficiency=eff,
        harmonics=H,
        samples=N,
        solver=solver,
        status=status,
        iterations=iterations,
        max_residual=max_residual,
        solve_time=solve_time,
    )
    # frozen: the private fields are set as dataclasses' own __init__ sets fields
    object.__setattr__(result, "_vector", np.asarray(x, float).copy())
    object.__setattr__(result, "_model", model)
    object.__setattr__(result, "_reduced", red)
    return result

"""Swimming efficiency over one stroke: power, thrust, Froude efficiency, cost of transport.

Over a stroke of period ``T`` with stroke means ``<.>``:

* mean input power ``P_in = <sum_k tau_k phidot_k>`` (W), the work of the
  driven joints per unit time (net: negative power is recovered), and the
  mean positive power ``<max(P, 0)>`` (no recovery);
* mean useful power ``P_u = <thrust> U`` (W), the mean thrust times the
  mean speed;
* the Froude efficiency ``eta = P_u / P_in``;
* the cost of transport ``COT = P_in / |U|`` (J/m): the energy spent per unit
  distance swum (divide by the weight for the dimensionless form).

``U`` and the thrust are signed along the slot for a slot head (a swimmer
that goes backwards has negative thrust and speed, and a positive useful
power), along the direction of travel for a free head.

The fins are ideal knife edges and do no work, so at steady state the input
power all goes into the drag laws and the dampers: ``P_in = -<P_drag> -
<P_damping>``; the Froude efficiency then measures what the speed's
fluctuation over the stroke costs (``eta = 1`` for a steady speed and a
linear drag).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

__all__ = ["Efficiency", "stroke_efficiency"]


@dataclass(frozen=True)
class Efficiency:
    """Efficiency measures of one steady stroke.

    Attributes
    ----------
    mean_speed : float
        ``U``, m/s (displacement per stroke over the period).
    mean_thrust : float
        Stroke-mean thrust, N.
    mean_input_power : float
        Net mean actuation power, W.
    mean_positive_power : float
        Mean of the positive part of the actuation power, W.
    useful_power : float
        ``mean_thrust * mean_speed``, W.
    froude_efficiency : float
        ``useful_power / mean_input_power`` (NaN when no power is put in).
    cost_of_transport : float
        ``mean_input_power / |mean_speed|``, J/m (NaN at zero speed).
    mean_drag_power : float
        Stroke-mean power of the drag laws, W (<= 0).
    max_fin_force : tuple of float
        Largest ``|lambda|`` of each fin over the stroke, N.
    max_torque : tuple of float
        Largest ``|tau|`` of each driven joint over the stroke, N m.

    See Also
    --------
    nhswim.model.stroke_efficiency : Computes it from samples of a stroke.
    nhswim.steady.ChainOrbit : A steady stroke, with its efficiency.
    nhswim.integrate.ChainSimulationResult : A run, with its last stroke's efficiency.

    Examples
    --------
    A stroke that goes nowhere has no cost of transport; in JSON it is
    ``null``:

    >>> from nhswim.model import stroke_efficiency
    >>> eff = stroke_efficiency(
    ...     [0.5, 0.5], speed=0.0, thrust=[1.0, -1.0], power_in=[2.0, 0.0],
    ...     drag_power=[-1.0, -1.0], fin_forces=[[3.0, -4.0]], torques=[[0.5, 1.5]],
    ... )
    >>> eff.mean_input_power, eff.max_fin_force, eff.max_torque
    (1.0, (4.0,), (1.5,))
    >>> eff.as_dict()["cost_of_transport"] is None
    True
    """

    mean_speed: float
    mean_thrust: float
    mean_input_power: float
    mean_positive_power: float
    useful_power: float
    froude_efficiency: float
    cost_of_transport: float
    mean_drag_power: float
    max_fin_force: tuple[float, ...] = ()
    max_torque: tuple[float, ...] = ()

    def as_dict(self) -> dict:
        """JSON-friendly fields (NaN as ``None``)."""

        def clean(x):
            if isinstance(x, tuple):
                return [clean(v) for v in x]
            return None if not math.isfinite(x) else float(x)

        return {f.name: clean(getattr(self, f.name)) for f in fields(self)}


def stroke_efficiency(
    weights, *, speed: float, thrust, power_in, drag_power, fin_forces, torques
) -> Efficiency:
    """Efficiency measures from samples of one stroke.

    Parameters
    ----------
    weights : array_like
        Quadrature weights of the samples, summing to one (the stroke
        mean is ``weights @ samples``).
    speed : float
        Mean speed ``U``, m/s.
    thrust, power_in, drag_power : array_like
        Samples of the thrust (N), the actuation power (W) and the drag
        power (W).
    fin_forces, torques : array_like
        Samples of the fin forces (``n_fins x m``, N) and of the driven-joint
        torques (``n_driven x m``, N m).

    Returns
    -------
    Efficiency
        The stroke means and maxima.

    See Also
    --------
    nhswim.model.Efficiency : What it returns.
    nhswim.steady.chain_orbit : Evaluates it on a steady stroke.
    nhswim.integrate.simulate_chain : Evaluates it on the last stroke of a run.

    Examples
    --------
    A constant thrust of 2 N at 0.5 m/s against the input power
    ``P(t) = 1 + 2 sin(t)`` W, sampled evenly over a stroke: the useful
    power equals the mean input power (``eta = 1``), the cost of transport
    is ``1 W / 0.5 m/s = 2 J/m``, and the mean positive power is
    ``2/3 + sqrt(3)/pi = 1.217996 W``:

    >>> import numpy as np
    >>> from nhswim.model import stroke_efficiency
    >>> m = 2000
    >>> t = 2 * np.pi * np.arange(m) / m
    >>> P = 1 + 2 * np.sin(t)
    >>> eff = stroke_efficiency(
    ...     np.full(m, 1 / m), speed=0.5, thrust=np.full(m, 2.0), power_in=P,
    ...     drag_power=-P, fin_forces=[3 * np.cos(t)], torques=[np.sin(t)],
    ... )
    >>> round(eff.froude_efficiency, 6), round(eff.cost_of_transport, 6)
    (1.0, 2.0)
    >>> round(eff.mean_positive_power, 6), round(2 / 3 + 3**0.5 / np.pi, 6)
    (1.217996, 1.217996)
    """
    w = np.asarray(weights, float)
    P = np.asarray(power_in, float)
    mean_thrust = float(w @ np.asarray(thrust, float))
    P_in = float(w @ P)
    useful = mean_thrust * speed
    lam = np.atleast_2d(np.asarray(fin_forces, float))
    tau = np.atleast_2d(np.asarray(torques, float))
    return Efficiency(
        mean_speed=float(speed),
        mean_thrust=mean_thrust,
        mean_input_power=P_in,
        mean_positive_power=float(w @ np.maximum(P, 0.0)),
        useful_power=float(useful),
        froude_efficiency=float(useful / P_in) if abs(P_in) > 0 else math.nan,
        cost_of_transport=float(P_in / abs(speed)) if speed != 0 else math.nan,
        mean_drag_power=float(w @ np.asarray(drag_power, float)),
        max_fin_force=tuple(float(v) for v in np.max(np.abs(lam), axis=1)) if lam.size else (),
        max_torque=tuple(float(v) for v in np.max(np.abs(tau), axis=1)) if tau.size else (),
    )

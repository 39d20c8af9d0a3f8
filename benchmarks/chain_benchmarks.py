"""Chain swimmers: verification figures and speed.

Prints (and writes as JSON with ``--out``):

* the free Chaplygin sleigh against its closed form (largest error of the
  speed, turning rate and heading over 12 s) and its energy drift;
* the energy drift of an undamped, unforced three-link chain (slot and free
  head) over 10 s;
* the agreement of a three-link, two-fin chain with SymPy's
  ``LagrangesMethod`` (largest relative difference of accelerations and fin
  forces at random states);
* set-up time (derivation and code generation) of a five-link chain with
  two fins, the warm steady-orbit solve of the three-link slot chain, and
  an optimal-gait solve (best of ``--repeat`` runs, wall time);
* the first orbit (model and ``chain_orbit`` from rest, default mesh) of a
  swimmer of a new structure and of a known structure with new numbers
  (the slot car as a chain, the three-link chain, a turning free two-link
  swimmer; for the Chaplygin sleigh, which has no stroke, the model and a
  3-stroke run), beside the same with ``ChainModel(spec, shared=False)`` (a
  fresh derivation and compilation per spec, the numbers in). ``--first``
  runs this part alone.

Run: ``nice python benchmarks/chain_benchmarks.py``
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import casadi as ca
import numpy as np

from nhswim.integrate import simulate_chain
from nhswim.model import ChainModel, ChainSpec, Fin, Joint, Link, LinkDrag, load_swimmer
from nhswim.model import _chain as chain_module
from nhswim.steady import chain_orbit, optimal_gait
from nhswim.steady._relative_orbit import chain_orbit_problem


def sleigh_figures(m=2.0, J=0.3, a=0.3, v0=0.2, w0=1.5) -> dict:
    spec = ChainSpec(links=[Link(1.0, m, J)], fins=[Fin(0, -a)], head="free")
    res = simulate_chain(
        ChainModel(spec), periods=12, initial={"x_dot": v0, "y_dot": a * w0}, rtol=1e-12, atol=1e-14
    )
    f = res.frame
    t = f["t"].to_numpy()
    I = J + m * a**2
    E = 0.5 * m * v0**2 + 0.5 * I * w0**2
    vi = math.sqrt(2 * E / m)
    k, c = m * a * vi / I, math.atanh(v0 / vi)
    amp = vi * math.sqrt(m / I)

    def gd(x):
        return 2 * np.arctan(np.tanh(x / 2))

    u = k * t + c
    return {
        "sleigh_speed_error": float(np.max(np.abs(f["v"] - vi * np.tanh(u)))),
        "sleigh_turning_rate_error": float(np.max(np.abs(f["theta_dot"] - amp / np.cosh(u)))),
        "sleigh_heading_error": float(np.max(np.abs(f["theta"] - amp * (gd(u) - gd(c)) / k))),
        "sleigh_energy_drift": float(np.ptp(f["h"]) / E),
    }


def energy_drift(head: str) -> float:
    links = [Link(0.5, 1.0, 0.05), Link(0.3, 0.4, 0.01), Link(0.3, 0.3, 0.008)]
    joints = [Joint("passive", stiffness=2.0), Joint("passive", stiffness=1.0, rest_angle=0.1)]
    spec = ChainSpec(links=links, joints=joints, fins=[Fin(2, 0.05)], head=head)
    res = simulate_chain(
        ChainModel(spec),
        periods=10,
        initial={"x_dot": 0.4, "phi1": 0.3, "phi2_dot": -1.0},
        rtol=1e-11,
        atol=1e-13,
    )
    h = res.frame["h"].to_numpy()
    return float(np.ptp(h) / h[0])


def sympy_agreement() -> float:
    import runpy

    here = Path(__file__).resolve().parents[1] / "tests" / "test_chain_verification.py"
    ns = runpy.run_path(str(here))
    spec = ns["three_link_spec"]()
    model = ChainModel(spec)
    Md, fd, Mc, fc, Af, _ = ns["sympy_three_link"](spec)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(20):
        z = np.array(
            [0.2, -0.1, rng.uniform(-np.pi, np.pi), rng.uniform(-0.5, 0.5), *rng.uniform(-1, 1, 2)]
        )
        t = rng.uniform(0, 2)
        rate = model.rate(z, t)
        lam = model.outputs(z[:, None], [t])["lambda"][:, 0]
        args = (*z[:4], *rate[:4], t)
        Mdn, fdn, Mcn, fcn, An = (np.asarray(f(*args), float) for f in (Md, fd, Mc, fc, Af))
        K = np.block([[Mdn, An.T], [Mcn, np.zeros((2, 2))]])
        sol = np.linalg.solve(K, np.concatenate([fdn.ravel(), fcn.ravel()]))
        mine = np.concatenate([rate[4:6], lam])
        ref = np.concatenate([sol[:2], -sol[4:]])
        worst = max(worst, float(np.max(np.abs(mine - ref) / np.maximum(1.0, np.abs(ref)))))
    return worst


def five_link_spec(k: int) -> ChainSpec:
    # k makes each spec distinct, so that no cache serves a repeat
    return ChainSpec(
        links=[Link(0.4, 1.0, 0.05)] + [Link(0.15, 0.1, 0.001 * (1 + 1e-9 * k))] * 4,
        joints=[
            Joint(amplitude=0.3),
            Joint("passive", stiffness=0.5, damping=0.05),
            Joint(amplitude=0.3, phase=-1.5),
            Joint("passive", stiffness=0.3, damping=0.02),
        ],
        fins=[Fin(2), Fin(4)],
        drags=[LinkDrag(0, 1.0)],
        head="free",
    )


def best_of(fun, repeat: int) -> float:
    times = []
    for k in range(repeat):
        t0 = time.perf_counter()
        fun(k)
        times.append(time.perf_counter() - t0)
    return min(times)


def speed_figures(repeat: int) -> dict:
    def setup(k):
        model = ChainModel(five_link_spec(k))
        # code generation: the compiled right-hand side and its Jacobian
        ca.Function(
            "rate_jacobian",
            [model._z, model._t, model._g, model._p],
            [ca.jacobian(model._rate, model._z)],
        )(model.initial_state(), 0.0, model.gait, model.parameters)

    out = {"five_link_setup_s": best_of(setup, repeat)}
    chain_module.chain_equations.cache_clear()
    chain_module._SHARED.clear()
    three = ChainModel(load_swimmer("three-link"))
    orbit = chain_orbit(three)
    chain_orbit_problem(three)  # compiled once (cold), then warm solves
    gait = three.gait.copy()

    def warm(k):
        gait[5] = -0.5 + 0.01 * (k + 1)
        chain_orbit(three, gait=gait, initial=orbit)

    out["three_link_warm_orbit_s"] = best_of(warm, repeat)
    start = chain_orbit(three)

    def opt(k):
        optimal_gait(three, vary=("phase2",), start=start)

    out["optimal_gait_s"] = best_of(opt, max(1, repeat // 2))
    res = optimal_gait(three, vary=("phase2",), start=start)
    out["optimal_gait_nlp_solve_s"] = res.solve_time
    out["optimal_phase2"] = res.gait["phase2"]
    out["optimal_speed_gain_over_start"] = res.speed_gain
    return out


def _structures() -> dict:
    """Pairs of specs of one structure (new numbers), and a third of another."""
    from nhswim import Params
    from nhswim.model import slot_car_spec

    def three(m=5.0, b=1.0, length=0.1665, m1=0.0):
        return ChainSpec(
            links=(Link(0.667, m, 1.25), Link(length, m1, m1 / 100), Link(length)),
            joints=(Joint("driven", 0.2), Joint("driven", 0.2, phase=-0.5)),
            fins=(Fin(2),),
            drags=(LinkDrag(0, b, 1.5, "x"),),
        )

    def free(m=5.0, b=1.0, rot=0.5):
        return ChainSpec(
            links=[Link(0.667, m, 1.25), Link(0.333, 0.1, 0.002)],
            joints=[Joint(amplitude=0.3, bias=0.1)],
            fins=[Fin(1)],
            drags=[LinkDrag(0, b, 1.5, "axial", rotational=rot)],
            head="free",
        )

    def sleigh(m=2.0, J=0.3, a=0.3):
        return ChainSpec(links=[Link(1.0, m, J)], fins=[Fin(0, -a)], head="free")

    return {
        "slotcar": (
            slot_car_spec(Params.table1()),
            slot_car_spec(Params.table1(m1=5.5, l1=0.35, l2=0.2, drag=1.3)),
        ),
        "three_link": (three(), three(5.5, 1.3, 0.18)),
        "free_two_link": (free(), free(4.0, 1.4, 0.3)),
        "sleigh": (sleigh(), sleigh(2.5, 0.35, 0.25)),
    }


def first_orbit_figures() -> dict:
    """Wall time of the first orbit of a spec: new structure, known structure."""

    def first(spec, shared=True):
        t0 = time.perf_counter()
        model = ChainModel(spec, shared=shared)
        if spec.joints:
            chain_orbit(model)
        else:
            simulate_chain(model, periods=3, initial={"y_dot": 0.45})
        return time.perf_counter() - t0

    # warm the imports and CasADi's plugins on a structure used nowhere else
    # (a free head with the drag along its axis: with the world-x drag of ``three``
    # a free head has no steady stroke, its sideways speed grows without bound)
    axial = (LinkDrag(0, 1.0, 1.5, "axial"),)
    warm = _structures()["three_link"][0].replace(head="free", drags=axial)
    chain_orbit(ChainModel(warm), elements=8)
    out = {}
    for name, (one, two) in _structures().items():
        out[f"{name}_first_orbit_new_structure_s"] = first(one)
        out[f"{name}_first_orbit_known_structure_s"] = first(two)
        out[f"{name}_first_orbit_fresh_derivation_s"] = first(two.replace(name="x"), False)
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--first", action="store_true", help="first-orbit timings only")
    args = parser.parse_args(argv)
    if args.first:
        figures = first_orbit_figures()
        for k, v in figures.items():
            print(f"{k:48s} {v * 1e3:8.1f} ms")
        if args.out is not None:
            args.out.write_text(json.dumps(figures, indent=2) + "\n")
        return
    figures = sleigh_figures()
    figures["energy_drift_slot"] = energy_drift("slot")
    figures["energy_drift_free"] = energy_drift("free")
    figures["sympy_three_link_max_rel_diff"] = sympy_agreement()
    figures.update(speed_figures(args.repeat))
    figures.update(first_orbit_figures())
    for k, v in figures.items():
        print(f"{k:36s} {v:.3e}")
    if args.out is not None:
        args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()

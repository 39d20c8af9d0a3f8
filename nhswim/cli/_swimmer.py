"""``--swimmer NAME|FILE``: chain swimmers in ``simulate``, ``periodic``, ``hb`` and ``sweep``.

``slotcar`` is the slot car of the parameter options (``--preset``, ``--a``,
``--m1``, ...) built as a two-link chain; any other swimmer (a built-in name
or a TOML file, see :func:`nhswim.model.load_swimmer`) takes ``--a`` (every
harmonic driven joint's amplitude), ``--omega`` and ``--drag`` (every drag
law's coefficient) and refuses the body options, which belong in its file.
"""

from __future__ import annotations

import json
import sys
from typing import TYPE_CHECKING

from nhswim.cli._options import orbit_settings, params_from, simulate_document, write_json
from nhswim.cli._types import write_atomic
from nhswim.model._params import _RANGES

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "chain_model_from",
    "run_calibrate",
    "run_hb",
    "run_periodic",
    "run_simulate",
    "run_sweep",
]

_OVERRIDES = ("a", "omega", "drag")


#: Elements of a swimmer's orbit when --elements is not given (the mesh of a
#: chain orbit is fixed).
_CHAIN_ELEMENTS = 40


def chain_model_from(args, skip: tuple[str, ...] = ()):
    """The :class:`~nhswim.model.ChainModel` of ``--swimmer`` and the overrides."""
    from nhswim.model import ChainModel, load_swimmer, slot_car_spec

    if args.swimmer == "slotcar":
        spec = slot_car_spec(params_from(args))
    else:
        import warnings

        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", UserWarning)
            spec = load_swimmer(args.swimmer, allow_large=bool(getattr(args, "allow_large", False)))
        for w in caught:  # one line each, as the command line's other messages
            print(f"nhswim: warning: {w.message}", file=sys.stderr)
        bad = [
            k for k in _RANGES if k not in _OVERRIDES + skip and getattr(args, k, None) is not None
        ]
        if bad:
            raise ValueError(
                f"--{bad[0]}: not an option of --swimmer {args.swimmer} (set the body in the "
                "swimmer file; --a, --omega and --drag override the gait and the drag)"
            )
        if getattr(args, "a", None) is not None:
            spec = spec.with_gait(amplitude=args.a)
        if getattr(args, "omega", None) is not None:
            spec = spec.with_gait(omega=args.omega)
        if getattr(args, "drag", None) is not None:
            spec = spec.with_drag(args.drag)
    model = ChainModel(spec)
    return model.truncated() if args.model == "cubic" else model


def _initial(args, model) -> dict:
    init = {}
    if args.v0:
        init["x_dot"] = args.v0
    if args.theta0:
        init["theta"] = args.theta0
    for key, value in args.initial or ():  # (name, finite value) pairs, see initial_item
        if key not in model.state_names:
            raise ValueError(
                f"--initial {key}: unknown state; allowed: {', '.join(model.state_names)}"
            )
        init[key] = value
    return init


def _parameters(args, model) -> dict:
    """The swimmer and the overrides (or the slot car's parameters) of a chain run."""
    out: dict = {"swimmer": args.swimmer, "kind": model.kind}
    out.update({k: getattr(args, k) for k in _OVERRIDES if getattr(args, k, None) is not None})
    out["gait"] = dict(zip(model.gait_names, map(float, model.gait), strict=True))
    if args.swimmer == "slotcar":
        out.update(params_from(args).as_dict())
    return out


def _dump(obj) -> None:
    json.dump(obj, sys.stdout, indent=2)
    sys.stdout.write("\n")


def _efficiency_lines(e) -> list[str]:
    return [
        f"  mean input power {e.mean_input_power:.6g} W, useful power {e.useful_power:.6g} W, "
        f"Froude efficiency {e.froude_efficiency:.6g}",
        f"  cost of transport {e.cost_of_transport:.6g} J/m, mean thrust {e.mean_thrust:.6g} N",
    ]


def run_simulate(args) -> int:
    """``nhswim simulate --swimmer ...``."""
    from nhswim.integrate import simulate_chain

    model = chain_model_from(args)
    res = simulate_chain(
        model,
        periods=args.periods,
        samples_per_period=args.samples_per_period,
        rtol=args.rtol,
        atol=args.atol,
        steady_tol=args.steady_tol,
        initial=_initial(args, model),
    )
    summary = simulate_document(res.summary(), args, _parameters(args, model))
    for path in (args.out, args.out_dir and args.out_dir / "simulation.csv"):
        if path:
            write_atomic(path, lambda tmp: res.frame.to_csv(tmp, index=False, float_format="%.17g"))
    if args.out_dir is not None:
        write_json(summary, args.out_dir / "summary.json")
    if args.json:
        _dump(summary)
        return 0
    print(
        f"nhswim simulate: swimmer {model.spec.name} ({model.head} head, {model.kind}), "
        f"{len(res.cycle)} strokes, {'steady' if res.steady else 'NOT steady'}"
    )
    print(
        f"  mean speed {res.mean_speed:.8g} m/s, turning {res.turning_rate * model.period:.6g} "
        "rad per stroke"
    )
    for line in _efficiency_lines(res.efficiency):
        print(line)
    return 0


def run_periodic(args) -> int:
    """``nhswim periodic --swimmer ...``."""
    from nhswim.steady import chain_orbit

    model = chain_model_from(args)
    if not model.driven_names:
        raise ValueError(f"--swimmer {args.swimmer}: no driven joint, so no stroke to solve for")
    orbit = chain_orbit(
        model,
        elements=_CHAIN_ELEMENTS if args.elements is None else args.elements,
        degree=args.degree,
        scheme=args.scheme,
        solver="ipopt" if args.solver == "ipopt" else "auto",
    )
    from nhswim._provenance import describe

    summary = describe(
        orbit.summary(),
        parameters=_parameters(args, model),
        settings=orbit_settings(args, elements=orbit.problem.elements, mesh_tol=None),
    )
    if args.out is not None:
        write_atomic(args.out, lambda tmp: orbit.sample(256).to_csv(tmp, index=False))
    if args.json:
        _dump(summary)
        return 0
    mult = ", ".join(f"{abs(m):.6g}" for m in orbit.floquet_multipliers)
    print(f"nhswim periodic: swimmer {model.spec.name} ({model.head} head, {model.kind})")
    print(
        f"  mean speed   = {orbit.mean_speed:.10g} m/s, turning {orbit.heading_change:.6g} rad "
        "per stroke"
    )
    for line in _efficiency_lines(orbit.efficiency):
        print(line)
    print(f"  Floquet |mu| = {mult}  ({'stable' if orbit.stable else 'UNSTABLE'})")
    print(f"  {orbit.status} in {orbit.iterations} iterations, residual {orbit.residual:.1e}")
    return 0


def run_hb(args) -> int:
    """``nhswim hb --swimmer ...``: the reduced state as Fourier series, Newton then IPOPT."""
    import inspect

    from nhswim._bounds import MAX_HB_SIZE
    from nhswim._provenance import describe
    from nhswim.cli._types import MACHINE, UsageError
    from nhswim.steady import harmonic_balance
    from nhswim.steady._chain_hb import chain_default_samples

    model = chain_model_from(args)
    allow_large = bool(getattr(args, "allow_large", False))
    states = len([n for n in model.state_names if n not in ("x", "y")])
    size = args.harmonics * chain_default_samples(args.harmonics) * states
    if size > MAX_HB_SIZE and not allow_large:
        raise UsageError(
            f"--harmonics {args.harmonics}: harmonics x samples x states = {size} is above "
            f"{MAX_HB_SIZE}, the size bound for a {MACHINE} machine; add --allow-large to go "
            "past it deliberately"
        )
    res = harmonic_balance(model, harmonics=args.harmonics, allow_large=allow_large)
    if args.json:
        settings = {
            "method": "harmonic balance of the reduced state, trigonometric collocation "
            "(residual projected on the harmonics)",
            "harmonics": res.harmonics,
            "samples": res.samples,
            "solver": res.solver,
            # the tolerance harmonic_balance was called with (its default)
            "tol": inspect.signature(harmonic_balance).parameters["tol"].default,
            "model": args.model,
            "swimmer": args.swimmer,
        }
        _dump(describe(res.summary(), parameters=_parameters(args, model), settings=settings))
        return 0
    print(
        f"nhswim hb: swimmer {model.spec.name} ({model.head} head, {model.kind}), "
        f"H = {res.harmonics}, {res.samples} samples"
    )
    print(
        f"  mean speed   = {res.mean_speed:.10g} m/s, turning {res.heading_change:.6g} rad "
        "per stroke"
    )
    for line in _efficiency_lines(res.efficiency):
        print(line)
    print(
        f"  {res.status} ({res.solver}) in {res.iterations} iterations, "
        f"residual {res.max_residual:.1e}"
    )
    return 0


def run_sweep(args, a: np.ndarray, omega: np.ndarray) -> int:
    """``nhswim sweep --swimmer ...``: a continuation in omega per amplitude, warm-started."""
    import pandas as pd

    from nhswim.steady import chain_orbit

    args.a, args.omega = float(a[0]), float(omega[0])
    model = chain_model_from(args, skip=("a", "omega"))
    names = model.gait_names
    amp = [i for i, n in enumerate(names) if n.startswith("a")]
    rows = []
    for ai in a:
        prev = None
        for wi in omega:
            g = model.gait.copy()
            g[0] = wi
            g[amp] = ai
            prev = chain_orbit(
                model,
                gait=g,
                initial=prev,
                elements=_CHAIN_ELEMENTS if args.elements is None else args.elements,
                degree=args.degree,
                scheme=args.scheme,
            )
            e = prev.efficiency
            rows.append(
                {
                    "a": ai,
                    "omega": wi,
                    "mean_speed": prev.mean_speed,
                    "turning_per_stroke": prev.heading_change,
                    "mean_input_power": e.mean_input_power,
                    "froude_efficiency": e.froude_efficiency,
                    "cost_of_transport": e.cost_of_transport,
                    "stable": prev.stable,
                }
            )
    table = pd.DataFrame(rows)
    if args.out is not None:
        write_atomic(args.out, lambda tmp: table.to_csv(tmp, index=False))
    if args.json:
        from nhswim._provenance import describe

        settings = orbit_settings(
            args,
            elements=_CHAIN_ELEMENTS if args.elements is None else args.elements,
            mesh_tol=None,
            solver="ipopt",
            continuation="grid in omega per amplitude, warm-started from the previous point",
            a_range=list(args.a_range),
            omega_range=list(args.omega_range),
        )
        records = json.loads(table.to_json(orient="records"))
        doc = describe(records, parameters=_parameters(args, model), settings=settings)
        json.dump(doc, sys.stdout, indent=1)
        sys.stdout.write("\n")
    elif args.out is None:
        print(table.to_string(index=False))
    else:
        print(f"nhswim sweep: {len(table)} points written to {args.out}")
    return 0


def run_calibrate(args) -> int:
    """``nhswim calibrate --swimmer ...``: every drag law scaled by one factor."""
    from nhswim.steady import calibrate_drag

    kind, args.model = args.model, "full"  # calibrate_drag truncates each model itself
    model = chain_model_from(args)
    args.model = kind
    if not model.gait_names[1:]:
        raise ValueError(f"--swimmer {args.swimmer}: no driven joint, so no stroke to calibrate")
    cal = calibrate_drag(
        model, args.target_speed, drag_range=tuple(args.drag_range), model=args.model
    )
    out = {
        "swimmer": args.swimmer,
        "drag": cal.drag,
        "drags": [d.coefficient for d in cal.params.drags],  # type: ignore[union-attr]
        "target_speed": cal.target_speed,
        "mean_speed": cal.orbit.U_s,
        "relative_error": cal.relative_error,
        "evaluations": cal.evaluations,
    }
    if args.json:
        from nhswim._provenance import describe

        settings = {
            "method": "root of mean_speed(drag) - target, chain orbit per evaluation "
            "(every drag law scaled by one factor)",
            "drag_range": list(args.drag_range),
            "model": args.model,
        }
        doc = describe(out, parameters=_parameters(args, model), settings=settings)
        json.dump(doc, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(
            f"nhswim calibrate: swimmer {model.spec.name}: first drag coefficient "
            f"{cal.drag:.10g} gives mean speed {cal.orbit.U_s:.10g} m/s (target "
            f"{cal.target_speed:g}, relative error {cal.relative_error:.1e}, "
            f"{cal.evaluations} orbit solves)"
        )
    return 0

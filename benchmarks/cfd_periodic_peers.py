"""The periodic Taylor-Green vortex: nhswim beside jax-cfd, at matched grid, step and time.

Both codes run the decaying vortex ``u = sin x cos y e^(-2 nu t)``, ``v =
-cos x sin y e^(-2 nu t)`` on the doubly periodic square ``[0, 2 pi]^2`` with
``n x n`` cells of a staggered (MAC) grid, the same fixed step ``dt`` and the
same final time:

* **nhswim**: the ``taylor-green`` case (:func:`nhswim.cfd.build_case`),
  second-order central differences, Adams-Bashforth 2 convection,
  Crank-Nicolson diffusion, pressure projection; its doubly periodic Poisson
  and Helmholtz solves use real FFTs (``--method eig``: the dense eigenvector
  transforms instead, the solver before the FFT path);
* **jax-cfd** (when importable): ``jax_cfd.base``, central (linear
  interpolation) convection :func:`jax_cfd.base.advection.convect_linear`,
  explicit diffusion, classic RK4 (:func:`jax_cfd.base.time_stepping.classic_rk4`)
  with a projection per stage by :func:`jax_cfd.base.pressure.solve_fast_diag`
  (FFT), float64 (``jax_enable_x64``), the whole run one ``jax.jit``-compiled
  loop (compilation timed apart and not counted).

The step is ``dt = t_end / ceil(t_end / min(0.2 h, 0.3 h^2 / nu))``: a
Courant number of at most 0.4 and, for jax-cfd's explicit diffusion, a
diffusion number inside the RK4 stability limit (``nu dt 8/h^2 <= 2.4 <
2.79``).  The error is the RMS over both velocity components and all faces
of the difference from the exact vortex at ``t_end``.  Times are the process
CPU time of the run (all threads; best of ``--repeat``), with the wall time
beside it, as ns per cell and step (one RK4 step of jax-cfd counts as one
step).  ``--threads 1`` (the default) runs nhswim on one thread and jax
(XLA) with its intra-op thread pool limited to one thread.

Run: ``python benchmarks/cfd_periodic_peers.py`` (jax-cfd lives best in its
own environment: ``pip install jax jax-cfd`` there, with nhswim on
``PYTHONPATH``); ``--n 64 128 256 --t-end 0.5`` picks the grids and the time;
``--no-peer`` skips jax-cfd; ``--csv FILE`` writes the rows.  Without jax-cfd
the script prints nhswim's rows and says why the peer was skipped.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import time


def _limit_threads(threads: int) -> None:
    """Thread limits that must be set before NumPy, SciPy and jax are imported."""
    os.environ.setdefault("NHSWIM_CFD_THREADS", str(threads))
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, str(threads))
    if threads == 1:
        flags = os.environ.get("XLA_FLAGS", "")
        os.environ["XLA_FLAGS"] = (
            flags + " --xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"
        ).strip()


def step_size(n: int, nu: float, t_end: float) -> tuple[float, int]:
    """The common step (time units) and the number of steps to ``t_end``."""
    h = 2.0 * math.pi / n
    dt_max = min(0.2 * h, 0.3 * h * h / nu)
    steps = math.ceil(t_end / dt_max - 1e-9)
    return t_end / steps, steps


def _rms(du, dv) -> float:
    import numpy as np

    return float(np.sqrt((np.sum(du**2) + np.sum(dv**2)) / (du.size + dv.size)))


def run_nhswim(n: int, nu: float, t_end: float, method: str, repeat: int) -> dict:
    """nhswim's run: error against the exact vortex and CPU/wall time per cell-step."""
    import numpy as np

    from nhswim.cfd import build_case, case_config, get_backend
    from nhswim.cfd.runs.cases import taylor_green_exact

    dt, steps = step_size(n, nu, t_end)
    cfg = case_config("taylor-green", n=n, nu=nu, dt=dt, t_end=t_end, pressure_solver=method)
    warm, s = build_case(cfg)  # compiles (numba) or loads the cached kernels
    warm.step(s, dt)
    warm.step(s, dt)
    best = None
    for _ in range(repeat):
        solver, state = build_case(cfg)
        w0, c0 = time.perf_counter(), time.process_time()
        for _ in range(steps):
            solver.step(state, dt)
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        if best is None or cpu < best[0]:
            best = (cpu, wall, solver, state)
    cpu, wall, solver, state = best
    g = solver.grid
    xu, yu = np.meshgrid(g.x.faces[:-1], g.y.centres, indexing="ij")
    xv, yv = np.meshgrid(g.x.centres, g.y.faces[:-1], indexing="ij")
    ue = taylor_green_exact(xu, yu, state.t, nu)[0]
    ve = taylor_green_exact(xv, yv, state.t, nu)[1]
    err = _rms(state.u[:-1] - ue, state.v[:, :-1] - ve)
    name = solver.poisson.name if solver.backend == "numpy" else solver._fast.poisson.name
    return {
        "code": "nhswim",
        "settings": f"backend={get_backend()} pressure_solver={method} ({name}), AB2/CN",
        "n": n,
        "dt": dt,
        "steps": steps,
        "t_end": state.t,
        "l2_error": err,
        "cpu_s": cpu,
        "wall_s": wall,
        "ns_per_cell_step": 1e9 * cpu / (n * n * steps),
        "wall_ns_per_cell_step": 1e9 * wall / (n * n * steps),
        "compile_s": float("nan"),
    }


def peer_version() -> str | None:
    """``"jax-cfd X (jax Y)"`` when jax-cfd imports, else None."""
    try:
        from importlib.metadata import version

        import jax  # noqa: F401
        import jax_cfd.base  # noqa: F401
    except Exception:  # noqa: BLE001 - any import failure skips the peer
        return None
    return f"jax-cfd {version('jax-cfd')} (jax {version('jax')}, jaxlib {version('jaxlib')})"


def run_jax_cfd(n: int, nu: float, t_end: float, repeat: int) -> dict:
    """jax-cfd's run (RK4, central convection, FFT pressure, float64)."""
    import functools

    import jax
    import numpy as np

    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp
    import jax_cfd.base as cfd

    dt, steps = step_size(n, nu, t_end)
    grid = cfd.grids.Grid((n, n), domain=((0.0, 2.0 * np.pi), (0.0, 2.0 * np.pi)))
    bc = cfd.boundaries.periodic_boundary_conditions(2)

    def velocity(t: float):
        f = np.exp(-2.0 * nu * t)
        ox, oy = grid.cell_faces
        xu, yu = grid.mesh(ox)
        xv, yv = grid.mesh(oy)
        u = f * jnp.sin(xu) * jnp.cos(yu)
        v = -f * jnp.cos(xv) * jnp.sin(yv)
        return (
            cfd.grids.GridVariable(cfd.grids.GridArray(u, ox, grid), bc),
            cfd.grids.GridVariable(cfd.grids.GridArray(v, oy, grid), bc),
        )

    explicit = cfd.equations.navier_stokes_explicit_terms(
        density=1.0,
        viscosity=nu,
        dt=dt,
        grid=grid,
        convect=cfd.advection.convect_linear,
        diffuse=cfd.diffusion.diffuse,
    )
    projection = functools.partial(cfd.pressure.projection, solve=cfd.pressure.solve_fast_diag)
    ode = cfd.time_stepping.ExplicitNavierStokesODE(explicit, projection)
    step = cfd.time_stepping.classic_rk4(ode, dt)
    rollout = jax.jit(cfd.funcutils.repeated(step, steps))
    v0 = velocity(0.0)
    c0 = time.perf_counter()
    jax.block_until_ready(rollout(v0))  # compilation (and one run)
    compile_s = time.perf_counter() - c0
    best = None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = jax.block_until_ready(rollout(v0))
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        if best is None or cpu < best[0]:
            best = (cpu, wall, out)
    cpu, wall, out = best
    exact = velocity(steps * dt)
    du = np.asarray(out[0].data) - np.asarray(exact[0].data)
    dv = np.asarray(out[1].data) - np.asarray(exact[1].data)
    return {
        "code": "jax-cfd",
        "settings": (
            f"{peer_version()}, float64, classic_rk4, convect_linear, explicit diffuse, "
            f"solve_fast_diag, XLA_FLAGS='{os.environ.get('XLA_FLAGS', '')}', "
            f"devices={jax.devices()}"
        ),
        "n": n,
        "dt": dt,
        "steps": steps,
        "t_end": steps * dt,
        "l2_error": _rms(du, dv),
        "cpu_s": cpu,
        "wall_s": wall,
        "ns_per_cell_step": 1e9 * cpu / (n * n * steps),
        "wall_ns_per_cell_step": 1e9 * wall / (n * n * steps),
        "compile_s": compile_s,
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, nargs="+", default=[64, 128, 256], help="cells per side")
    ap.add_argument("--nu", type=float, default=0.1, help="kinematic viscosity (length^2/time)")
    ap.add_argument("--t-end", type=float, default=0.5, help="final time (time units)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=2, help="timed runs; the fastest counts")
    ap.add_argument("--method", default="auto", help="nhswim's pressure_solver (auto or eig)")
    ap.add_argument("--no-peer", action="store_true", help="skip jax-cfd")
    ap.add_argument("--csv", help="write the rows to this CSV file")
    args = ap.parse_args(argv)
    checks = [
        ("--n", all(8 <= n <= 4096 for n in args.n), "integers in [8, 4096]"),
        ("--nu", math.isfinite(args.nu) and 0.0 < args.nu <= 100.0, "a number in (0, 100]"),
        ("--t-end", math.isfinite(args.t_end) and 0.0 < args.t_end <= 1e3, "a number in (0, 1e3]"),
        ("--threads", 1 <= args.threads <= 256, "an integer in [1, 256]"),
        ("--repeat", 1 <= args.repeat <= 100, "an integer in [1, 100]"),
        ("--method", args.method in ("auto", "eig"), "auto or eig"),
    ]
    for name, ok, allowed in checks:
        if not ok:
            ap.error(f"{name} must be {allowed}")
    _limit_threads(args.threads)

    import nhswim.cfd as ncfd

    ncfd.set_threads(args.threads)
    peer = None if args.no_peer else peer_version()
    if args.no_peer:
        print("jax-cfd: skipped (--no-peer)")
    elif peer is None:
        print("jax-cfd: not importable here (pip install jax jax-cfd); only nhswim runs")
    else:
        print(f"peer: {peer}")
    print(f"Taylor-Green, nu = {args.nu:g}, t_end = {args.t_end:g}, threads = {args.threads}")
    head = f"{'code':8} {'n':>5} {'steps':>6} {'L2 error':>10} {'ns/cell-step':>13} {'wall':>8}"
    print(head)
    rows = []
    for n in args.n:
        runs = [run_nhswim(n, args.nu, args.t_end, args.method, args.repeat)]
        if peer is not None:
            runs.append(run_jax_cfd(n, args.nu, args.t_end, args.repeat))
        for r in runs:
            print(
                f"{r['code']:8} {n:5d} {r['steps']:6d} {r['l2_error']:10.3e} "
                f"{r['ns_per_cell_step']:13.1f} {r['wall_ns_per_cell_step']:8.1f}"
            )
        if len(runs) == 2:
            a, b = runs
            print(
                f"{'':8} {n:5d} jax-cfd / nhswim CPU time per cell-step: "
                f"{b['ns_per_cell_step'] / a['ns_per_cell_step']:.2f}; "
                f"error ratio {b['l2_error'] / a['l2_error']:.3g}"
            )
        rows += runs
    print("settings:")
    for r in {r["code"]: r for r in rows}.values():
        print(f"  {r['code']}: {r['settings']}")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main(sys.argv[1:])

"""CFD reference solver: 2-D incompressible Navier-Stokes on a staggered grid.

A fractional-step solver (second-order central differences, Adams-Bashforth 2
convection, Crank-Nicolson diffusion, pressure projection) on uniform or
stretched MAC grids, with an immersed boundary (volume-fraction or
sharp-interface forcing) for moving and free rigid bodies and the
self-propelled slot car of the paper's Section 4.
It is independent of the low-order half of :mod:`nhswim`.

The sub-packages, in the order the data flow through them:

- :mod:`nhswim.cfd.flow` -- the flow solver core: grids and stretched axes,
  difference operators, boundary conditions, the separable and sparse
  elliptic solvers, and the fractional step (:class:`Solver`).
- :mod:`nhswim.cfd.backend` -- the compute backends: NumPy, or the fused
  compiled kernels of the ``nhswim[fast]`` extra behind the same stages,
  their threads, and the step benchmark.
- :mod:`nhswim.cfd.immersed` -- immersed bodies: signed-distance shapes,
  prescribed and free motions, the volume-fraction and sharp-interface
  forcings, loads (Uhlmann and control volume), and the coupling of free
  bodies to the flow.
- :mod:`nhswim.cfd.slotcar` -- the self-propelled slot car: geometry and
  fin kinematics, its coupling to the flow, the steady-swimming analysis,
  the Table 2 cases and their figures.
- :mod:`nhswim.cfd.runs` -- run control: the case registry, the stepper
  contract of what a run drives (:class:`Stepper`), run folders,
  atomic checkpoints with bit-identical restart, time series and NetCDF
  snapshots, tables of runs.
- :mod:`nhswim.cfd.verification` -- verification cases with known answers:
  the Taylor-Green vortex, the lid-driven cavity against Ghia, Ghia & Shin
  (1982), Taylor-Couette flow, cylinders, plates and foils, fixed and moving.

The names below are re-exported here and imported on first use (PEP 562),
so that ``import nhswim.cfd`` loads neither SciPy nor pandas.
"""

from __future__ import annotations

import importlib
from typing import Any

#: Where each re-exported name lives: ``name -> module``.
_EXPORTS: dict[str, str] = {
    # errors
    "CFDBlowUp": "nhswim.cfd.errors",
    "CFDError": "nhswim.cfd.errors",
    "CheckpointError": "nhswim.cfd.errors",
    "RunInterrupted": "nhswim.cfd.errors",
    "RunLocked": "nhswim.cfd.errors",
    # flow.grid
    "Axis": "nhswim.cfd.flow.grid",
    "Grid": "nhswim.cfd.flow.grid",
    "mapped_axis": "nhswim.cfd.flow.grid",
    "Resolution": "nhswim.cfd.flow.grid",
    "RESOLUTIONS": "nhswim.cfd.flow.grid",
    "slot_car_grid": "nhswim.cfd.flow.grid",
    "stretched_axis": "nhswim.cfd.flow.grid",
    "uniform_axis": "nhswim.cfd.flow.grid",
    # flow.boundary
    "BoundaryConditions": "nhswim.cfd.flow.boundary",
    "SIDE_KINDS": "nhswim.cfd.flow.boundary",
    # flow.operators
    "centre_operator": "nhswim.cfd.flow.operators",
    "face_operator": "nhswim.cfd.flow.operators",
    "Op1D": "nhswim.cfd.flow.operators",
    # flow.poisson
    "make_solver": "nhswim.cfd.flow.poisson",
    "PressureSolver": "nhswim.cfd.flow.poisson",
    "SeparableSolver": "nhswim.cfd.flow.poisson",
    "SparseLUSolver": "nhswim.cfd.flow.poisson",
    "SpsolveSolver": "nhswim.cfd.flow.poisson",
    # flow.solver
    "FlowState": "nhswim.cfd.flow.solver",
    "Solver": "nhswim.cfd.flow.solver",
    # backend
    "get_backend": "nhswim.cfd.backend",
    "get_threads": "nhswim.cfd.backend",
    "set_backend": "nhswim.cfd.backend",
    "set_threads": "nhswim.cfd.backend",
    # backend.bench
    "bench_ib": "nhswim.cfd.backend.bench",
    "bench_step": "nhswim.cfd.backend.bench",
    # immersed.shapes
    "Annulus": "nhswim.cfd.immersed.shapes",
    "Body": "nhswim.cfd.immersed.shapes",
    "Circle": "nhswim.cfd.immersed.shapes",
    "naca_thickness": "nhswim.cfd.immersed.shapes",
    "NacaFoil": "nhswim.cfd.immersed.shapes",
    "Plate": "nhswim.cfd.immersed.shapes",
    "Shape": "nhswim.cfd.immersed.shapes",
    "shape_from_dict": "nhswim.cfd.immersed.shapes",
    "Union": "nhswim.cfd.immersed.shapes",
    # immersed.motion
    "FreeMotion": "nhswim.cfd.immersed.motion",
    "Kinematics": "nhswim.cfd.immersed.motion",
    "Motion": "nhswim.cfd.immersed.motion",
    "PrescribedMotion": "nhswim.cfd.immersed.motion",
    # immersed.ibm
    "BodyLoad": "nhswim.cfd.immersed.ibm",
    "ImmersedBoundary": "nhswim.cfd.immersed.ibm",
    "Patch": "nhswim.cfd.immersed.ibm",
    "smoothed_heaviside": "nhswim.cfd.immersed.ibm",
    # immersed.loads
    "centre_of_pressure": "nhswim.cfd.immersed.loads",
    "chord_distribution": "nhswim.cfd.immersed.loads",
    "ChordLoad": "nhswim.cfd.immersed.loads",
    "ControlVolume": "nhswim.cfd.immersed.loads",
    # immersed.coupling
    "CouplingError": "nhswim.cfd.immersed.coupling",
    "ExplicitCoupling": "nhswim.cfd.immersed.coupling",
    "ImmersedFlow": "nhswim.cfd.immersed.coupling",
    "make_coupling": "nhswim.cfd.immersed.coupling",
    "SubIterations": "nhswim.cfd.immersed.coupling",
    # immersed.config
    "bodies_config": "nhswim.cfd.immersed.config",
    "body_config": "nhswim.cfd.immersed.config",
    "body_from_config": "nhswim.cfd.immersed.config",
    "coupling_config": "nhswim.cfd.immersed.config",
    "ImmersedCase": "nhswim.cfd.immersed.config",
    "motion_config": "nhswim.cfd.immersed.config",
    "motion_from_config": "nhswim.cfd.immersed.config",
    "MOTION_KINDS": "nhswim.cfd.immersed.config",
    # slotcar.geometry
    "angle_of_attack": "nhswim.cfd.slotcar.geometry",
    "FinMotion": "nhswim.cfd.slotcar.geometry",
    "joint_normal_velocity": "nhswim.cfd.slotcar.geometry",
    "RotationState": "nhswim.cfd.slotcar.geometry",
    "SlotCarGeometry": "nhswim.cfd.slotcar.geometry",
    "strouhal_numbers": "nhswim.cfd.slotcar.geometry",
    "zero_aoa_location": "nhswim.cfd.slotcar.geometry",
    # slotcar.selfpropelled
    "SlotCarFlow": "nhswim.cfd.slotcar.selfpropelled",
    # slotcar.swimming
    "aoa_at": "nhswim.cfd.slotcar.swimming",
    "aoa_snapshots": "nhswim.cfd.slotcar.swimming",
    "extrapolated_speed": "nhswim.cfd.slotcar.swimming",
    "period_table": "nhswim.cfd.slotcar.swimming",
    "phase_resolved": "nhswim.cfd.slotcar.swimming",
    "speed_limit": "nhswim.cfd.slotcar.swimming",
    "steady_state": "nhswim.cfd.slotcar.swimming",
    "swim_numbers": "nhswim.cfd.slotcar.swimming",
    # slotcar.cases
    "group_viscosity": "nhswim.cfd.slotcar.cases",
    "slotcar_case": "nhswim.cfd.slotcar.cases",
    "SLOTCAR_CASES": "nhswim.cfd.slotcar.cases",
    "TABLE2": "nhswim.cfd.slotcar.cases",
    # slotcar.case
    "analyse_series": "nhswim.cfd.slotcar.case",
    "slotcar_config": "nhswim.cfd.slotcar.case",
    "SlotCarCase": "nhswim.cfd.slotcar.case",
    # slotcar.plots
    "plot_fields": "nhswim.cfd.slotcar.plots",
    "plot_fin_aoa": "nhswim.cfd.slotcar.plots",
    "plot_transient": "nhswim.cfd.slotcar.plots",
    # runs.registry
    "BODY_CASES": "nhswim.cfd.runs.registry",
    "CASES": "nhswim.cfd.runs.registry",
    # runs.cases
    "build_case": "nhswim.cfd.runs.cases",
    "case_config": "nhswim.cfd.runs.cases",
    # runs.run
    "read_series": "nhswim.cfd.runs.run",
    "resume": "nhswim.cfd.runs.run",
    "run_case": "nhswim.cfd.runs.run",
    "run_status": "nhswim.cfd.runs.status",
    # runs.stepper
    "Stepper": "nhswim.cfd.runs.stepper",
    # runs._snapshots
    "write_snapshot": "nhswim.cfd.runs._snapshots",
    # runs.table
    "run_table": "nhswim.cfd.runs.table",
    "bracket_speed": "nhswim.cfd.runs.bracket",
    "scaled_speeds": "nhswim.cfd.runs.table",
    "TABLE2_WARM_FROM": "nhswim.cfd.runs.table",
    # verification.convergence
    "grid_convergence_index": "nhswim.cfd.verification.convergence",
    # verification.flows
    "cavity_errors": "nhswim.cfd.verification.flows",
    "ghia_profiles": "nhswim.cfd.verification.flows",
    "observed_orders": "nhswim.cfd.verification.flows",
    "taylor_green_errors": "nhswim.cfd.verification.flows",
    "taylor_green_space": "nhswim.cfd.verification.flows",
    "taylor_green_time": "nhswim.cfd.verification.flows",
    # verification.cylinder
    "cylinder_grid": "nhswim.cfd.verification.cylinder",
    "CYLINDER_RESOLUTIONS": "nhswim.cfd.verification.cylinder",
    "cylinder_setup": "nhswim.cfd.verification.cylinder",
}

_SUBPACKAGES = ("backend", "flow", "immersed", "runs", "slotcar", "verification")

__all__ = sorted(_EXPORTS, key=str.lower)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    if name in _SUBPACKAGES or name == "errors":
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | set(_SUBPACKAGES))

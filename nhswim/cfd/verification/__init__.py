"""Verification cases of the CFD solver against known answers.

- :mod:`~nhswim.cfd.verification.flows` -- the Taylor-Green vortex (exact
  solution) and the lid-driven cavity (Ghia, Ghia & Shin 1982);
- :mod:`~nhswim.cfd.verification.cylinder` -- the grid and set-up of the
  flow past a circular cylinder;
- :mod:`~nhswim.cfd.verification.immersed` -- immersed-boundary cases:
  Taylor-Couette flow, cylinder shedding, recirculation lengths;
- :mod:`~nhswim.cfd.verification.moving` -- moving bodies: towed,
  oscillating and accelerating cylinders, a pitching plate.
"""

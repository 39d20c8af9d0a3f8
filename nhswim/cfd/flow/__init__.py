"""The flow solver core: the fractional step of the incompressible Navier-Stokes equations.

- :mod:`~nhswim.cfd.flow.grid` -- staggered (MAC) grids and their uniform,
  mapped and stretched axes, the named slot-car resolutions;
- :mod:`~nhswim.cfd.flow.operators` -- one-dimensional difference operators
  on cell centres and faces;
- :mod:`~nhswim.cfd.flow.boundary` -- boundary conditions of the four sides
  (walls, inflow, convective outflow, free slip, periodic);
- :mod:`~nhswim.cfd.flow.poisson` -- the elliptic (Poisson and Helmholtz)
  solvers: separable by transforms or eigenvectors, or sparse direct;
- :mod:`~nhswim.cfd.flow.stages` -- the stages of the step (explicit terms,
  body-force hook, boundary values, predictor, projection, pressure update)
  and their NumPy implementation;
- :mod:`~nhswim.cfd.flow.solver` -- the time step as the sequence of those
  stages, and the flow state.
"""

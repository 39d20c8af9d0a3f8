"""Immersed rigid bodies: shapes, motions, the volume-fraction forcing, loads and coupling.

- :mod:`~nhswim.cfd.immersed.shapes` -- shapes as signed distances (circle,
  annulus, plate, NACA foil, unions) and bodies (a shape with a motion);
- :mod:`~nhswim.cfd.immersed.motion` -- prescribed and free rigid-body
  motions;
- :mod:`~nhswim.cfd.immersed.ibm` -- the volume-fraction immersed boundary
  (the forcing that imposes the body velocity) and its body loads;
- :mod:`~nhswim.cfd.immersed.loads` -- control-volume forces and the
  distribution of the load along a chord;
- :mod:`~nhswim.cfd.immersed.coupling` -- the flow coupled to free bodies
  (explicit or sub-iterated);
- :mod:`~nhswim.cfd.immersed.config` -- bodies and motions from plain
  configuration dictionaries, and the immersed case a run drives.
"""

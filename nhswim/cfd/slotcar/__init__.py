"""The self-propelled slot car of the paper's Section 4 on the immersed boundary.

- :mod:`~nhswim.cfd.slotcar.geometry` -- geometry of the two bodies and the
  fin, the fin kinematics, angle of attack and Strouhal numbers;
- :mod:`~nhswim.cfd.slotcar.selfpropelled` -- the fin in the flow coupled to
  the swimmer's surge and rotation;
- :mod:`~nhswim.cfd.slotcar.swimming` -- the steady-swimming analysis of a
  time series (period averages, the steady speed, phase-resolved loads);
- :mod:`~nhswim.cfd.slotcar.cases` -- the cases of the paper's Table 2;
- :mod:`~nhswim.cfd.slotcar.case` -- a slot-car case configured and ready
  to run, and the analysis written into its run folder;
- :mod:`~nhswim.cfd.slotcar.plots` -- figures of the transient, the fin's
  angle of attack and the flow fields.
"""

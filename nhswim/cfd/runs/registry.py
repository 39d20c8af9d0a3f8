"""The names and option ranges of the flow cases, without the solver.

The command line builds its parser from these, so this module imports
nothing beyond the standard library.
"""

from __future__ import annotations

import math

__all__ = ["BODY_CASES", "CASES", "RANGES"]

#: Cases whose bodies are derived from their options (on the cylinder domain).
BODY_CASES = ("cylinder", "oscillating-cylinder", "pitching-plate")
#: Every named flow case of ``nhswim cfd run``, in the order the CLI lists them.
CASES = ("taylor-green", "taylor-green-box", "cavity", "channel", *BODY_CASES)

#: Allowed ranges of the numeric options of the body cases: (low, high, low open).
RANGES = {
    "inflow": (-10.0, 10.0, False),
    "kick": (0.0, 2.0, False),
    "kick_start": (0.0, 1e3, False),
    "kick_time": (0.0, 50.0, True),
    "kc": (0.0, 50.0, True),
    "amplitude": (0.0, math.pi / 2, False),
    "frequency": (0.0, 10.0, True),
    "pivot": (0.0, 1.0, False),
    "thickness": (0.0, 0.5, True),
    "ib_width": (0.5, 4.0, False),
}

"""The array namespace used by every numerical kernel of :mod:`nhswim.cfd`.

All kernels call ``xp.<function>`` instead of ``numpy.<function>`` directly, so
that a GPU array module with the NumPy API (CuPy, for instance) can be swapped
in at this single place.  Only NumPy is supported and tested today.
"""

from __future__ import annotations

import numpy as xp

__all__ = ["xp", "FLOAT"]

#: Floating-point type of all fields (double precision).
FLOAT = xp.float64

"""Staggered (MAC) grids, uniform or stretched independently in x and y.

A :class:`Grid` is the tensor product of two immutable 1-D :class:`Axis`
objects.  Each axis is described by the positions of its cell faces; cell
centres are the mid-points of the faces.  On the staggered grid the pressure
lives at cell centres ``(xc[i], yc[j])``, the x velocity ``u`` at x faces
``(xf[i], yc[j])`` and the y velocity ``v`` at y faces ``(xc[i], yf[j])``.
Arrays are indexed ``[i, j]`` (x first).

Three axis constructors are provided:

* :func:`uniform_axis` - constant spacing (the only choice for periodic axes);
* :func:`mapped_axis` - a smooth analytic map that clusters cells towards both
  ends (used for walls and for convergence studies, because refining the map
  keeps the grid smooth);
* :func:`stretched_axis` - a uniform fine region of spacing ``d_min`` around the
  body and geometric growth towards both far-field boundaries (production).

Named resolutions, including the paper's R1-R3, are in :data:`RESOLUTIONS`
and are built by :func:`slot_car_grid`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from nhswim.cfd.flow._array import FLOAT, xp

__all__ = [
    "Axis",
    "Grid",
    "Resolution",
    "RESOLUTIONS",
    "uniform_axis",
    "mapped_axis",
    "stretched_axis",
    "slot_car_grid",
]


def _check(name: str, value: float, lo: float, hi: float, *, integer: bool = False) -> None:
    """Raise ValueError naming the field, the value and the allowed range."""
    ok = lo <= value <= hi and math.isfinite(value)
    if integer and ok:
        ok = float(value).is_integer()
    if not ok:
        kind = "an integer" if integer else "a number"
        raise ValueError(f"{name} = {value!r} is not {kind} in the allowed range [{lo}, {hi}]")


@dataclass(frozen=True, eq=False)
class Axis:
    """One direction of a staggered grid.

    Parameters
    ----------
    faces : array_like
        Strictly increasing positions of the ``n + 1`` cell faces, in units of
        the reference length (``L``, the body length, for the slot car).
    periodic : bool
        Whether the axis wraps around (then it must be uniform).

    Attributes
    ----------
    n : int
        Number of cells.
    widths : ndarray
        Cell widths ``faces[1:] - faces[:-1]``, shape ``(n,)``.
    centres : ndarray
        Cell centres, shape ``(n,)``.

    Raises
    ------
    ValueError
        If ``faces`` has fewer than 3 points or is not strictly increasing,
        or a periodic axis is not uniform.

    See Also
    --------
    nhswim.cfd.uniform_axis : Equal cells.
    nhswim.cfd.mapped_axis : Cells clustered smoothly towards both ends.
    nhswim.cfd.stretched_axis : A fine region and geometric growth.
    nhswim.cfd.Grid : Two axes make a grid.

    Examples
    --------
    Three cells of widths 0.5, 1 and 1.5; the centres are the mid-points of
    the faces, and neighbouring widths differ by at most a factor 2:

    >>> from nhswim.cfd import Axis
    >>> ax = Axis([0.0, 0.5, 1.5, 3.0])
    >>> ax.n, ax.length, ax.uniform, ax.max_ratio
    (3, 3.0, False, 2.0)
    >>> ax.widths.tolist(), ax.centres.tolist()
    ([0.5, 1.0, 1.5], [0.25, 1.0, 2.25])
    """

    faces: np.ndarray
    periodic: bool = False
    widths: np.ndarray = field(init=False, repr=False)
    centres: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        f = np.array(self.faces, dtype=FLOAT)
        if f.ndim != 1 or f.size < 3:
            raise ValueError(f"faces must be a 1-D array of at least 3 points, got shape {f.shape}")
        w = np.diff(f)
        if not np.all(w > 0):
            raise ValueError("faces must be strictly increasing (all cell widths > 0)")
        uniform = bool(np.ptp(w) <= 1e-12 * w.mean())
        if self.periodic and not uniform:
            raise ValueError("a periodic axis must be uniform (cell widths all equal)")
        c = 0.5 * (f[1:] + f[:-1])
        for a in (f, w, c):
            a.setflags(write=False)
        object.__setattr__(self, "faces", f)
        object.__setattr__(self, "widths", w)
        object.__setattr__(self, "centres", c)
        object.__setattr__(self, "_uniform", uniform)

    @property
    def n(self) -> int:
        """Number of cells."""
        return int(self.widths.size)

    @property
    def lo(self) -> float:
        """Position of the first face."""
        return float(self.faces[0])

    @property
    def hi(self) -> float:
        """Position of the last face."""
        return float(self.faces[-1])

    @property
    def length(self) -> float:
        """Extent ``hi - lo`` of the axis."""
        return self.hi - self.lo

    @property
    def uniform(self) -> bool:
        """True when all cells have the same width (to 1e-12 relative)."""
        return bool(self._uniform)  # type: ignore[attr-defined]

    @property
    def min_spacing(self) -> float:
        """Smallest cell width."""
        return float(self.widths.min())

    @property
    def max_ratio(self) -> float:
        """Largest ratio of neighbouring cell widths (1 for a uniform axis)."""
        r = self.widths[1:] / self.widths[:-1]
        return float(np.max(np.maximum(r, 1.0 / r))) if r.size else 1.0

    @property
    def centre_distances(self) -> np.ndarray:
        """Distances between neighbouring cell centres, shape ``(n - 1,)``."""
        return np.diff(self.centres)

    def to_dict(self) -> dict:
        """JSON-serialisable description (faces as a list)."""
        return {"faces": [float(v) for v in self.faces], "periodic": bool(self.periodic)}

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Axis)
            and self.periodic == other.periodic
            and self.faces.shape == other.faces.shape
            and bool(np.array_equal(self.faces, other.faces))
        )

    def __hash__(self) -> int:
        return hash((self.periodic, self.faces.tobytes()))


@dataclass(frozen=True)
class Grid:
    """A 2-D staggered grid, the tensor product of two axes.

    Parameters
    ----------
    x, y : Axis
        The streamwise and transverse axes.

    See Also
    --------
    nhswim.cfd.Axis : One direction.
    nhswim.cfd.uniform_axis : The simplest axis.
    nhswim.cfd.slot_car_grid : The named grids of the slot-car domain.
    nhswim.cfd.cylinder_grid : The grids of the cylinder domain.
    nhswim.cfd.Solver : Steps a flow on a grid.

    Examples
    --------
    On a 4 x 2 grid of ``[0, 2] x [0, 1]`` the pressure has one value per
    cell, ``u`` one per x face (5 x 2) and ``v`` one per y face (4 x 3); the
    cell areas add up to the area of the domain:

    >>> from nhswim.cfd import Grid, uniform_axis
    >>> g = Grid(uniform_axis(4, 0.0, 2.0), uniform_axis(2, 0.0, 1.0))
    >>> g.shape, g.u_shape, g.v_shape
    ((4, 2), (5, 2), (4, 3))
    >>> float(g.cell_areas.sum())
    2.0
    >>> g.describe()
    '8 cells: x 4 uniform [0, 2] dmin=0.5; y 2 uniform [0, 1] dmin=0.5'
    >>> Grid.from_dict(g.to_dict()) == g
    True
    """

    x: Axis
    y: Axis

    @property
    def shape(self) -> tuple[int, int]:
        """Number of pressure cells ``(nx, ny)``."""
        return (self.x.n, self.y.n)

    @property
    def ncells(self) -> int:
        """Total number of pressure cells."""
        return self.x.n * self.y.n

    @property
    def u_shape(self) -> tuple[int, int]:
        """Shape of the x-velocity array, ``(nx + 1, ny)`` (faces include both ends)."""
        return (self.x.n + 1, self.y.n)

    @property
    def v_shape(self) -> tuple[int, int]:
        """Shape of the y-velocity array, ``(nx, ny + 1)``."""
        return (self.x.n, self.y.n + 1)

    @property
    def cell_areas(self) -> np.ndarray:
        """Cell areas ``dx[i] * dy[j]``, shape ``(nx, ny)``."""
        return xp.multiply.outer(self.x.widths, self.y.widths)

    @property
    def min_spacing(self) -> float:
        """Smallest cell width in either direction."""
        return min(self.x.min_spacing, self.y.min_spacing)

    def describe(self) -> str:
        """One-line human description."""

        def ax(a: Axis) -> str:
            kind = "periodic" if a.periodic else ("uniform" if a.uniform else "stretched")
            return f"{a.n} {kind} [{a.lo:g}, {a.hi:g}] dmin={a.min_spacing:.3g}"

        return f"{self.ncells} cells: x {ax(self.x)}; y {ax(self.y)}"

    def to_dict(self) -> dict:
        """JSON-serialisable description."""
        return {"x": self.x.to_dict(), "y": self.y.to_dict()}

    @classmethod
    def from_dict(cls, d: dict) -> Grid:
        """Inverse of :meth:`to_dict`."""
        return cls(
            Axis(np.asarray(d["x"]["faces"]), bool(d["x"]["periodic"])),
            Axis(np.asarray(d["y"]["faces"]), bool(d["y"]["periodic"])),
        )


def uniform_axis(n: int, lo: float, hi: float, *, periodic: bool = False) -> Axis:
    """Axis of ``n`` equal cells on ``[lo, hi]``.

    Parameters
    ----------
    n : int
        Number of cells, at least 2.
    lo, hi : float
        End positions (reference-length units), ``hi > lo``.
    periodic : bool
        Wrap the axis around.

    Returns
    -------
    Axis
        Faces ``lo + k (hi - lo)/n``, ``k = 0 .. n``.

    Raises
    ------
    ValueError
        If ``n`` is not an integer in ``[2, 1e7]`` or ``hi <= lo``.

    See Also
    --------
    nhswim.cfd.mapped_axis : Smoothly clustered towards both ends.
    nhswim.cfd.stretched_axis : A fine region and geometric growth.
    nhswim.cfd.Axis : What is returned.
    nhswim.cfd.Grid : Two axes make a grid.

    Examples
    --------
    Eight cells on ``[0, 2]`` have spacing ``2/8 = 0.25`` and their first
    centres at 0.125 and 0.375:

    >>> from nhswim.cfd import uniform_axis
    >>> ax = uniform_axis(8, 0.0, 2.0)
    >>> float(ax.widths[0]), ax.centres[:2].tolist(), ax.uniform
    (0.25, [0.125, 0.375], True)

    A periodic axis of the Taylor-Green square ``[0, 2 pi]`` with 8 cells has
    spacing ``pi/4``:

    >>> import math
    >>> ax = uniform_axis(8, 0.0, 2 * math.pi, periodic=True)
    >>> ax.periodic, round(ax.min_spacing, 6), round(math.pi / 4, 6)
    (True, 0.785398, 0.785398)
    """
    _check("n", n, 2, 10**7, integer=True)
    if not hi > lo:
        raise ValueError(f"hi = {hi!r} must be greater than lo = {lo!r}")
    return Axis(np.linspace(lo, hi, int(n) + 1), periodic)


def mapped_axis(n: int, lo: float, hi: float, strength: float = 0.5) -> Axis:
    """Axis clustered smoothly towards both ends by a sine map.

    Face ``k`` sits at ``lo + (hi - lo) * (s - a sin(2 pi s) / (2 pi))`` with
    ``s = k / n`` and ``a = strength``.  The spacing varies smoothly from
    ``(1 - a)`` times the mean at the ends to ``(1 + a)`` times the mean in the
    middle; refining ``n`` keeps the same map, so second-order convergence is
    observable on it.

    Parameters
    ----------
    n : int
        Number of cells, at least 2.
    lo, hi : float
        End positions.
    strength : float
        Clustering amplitude ``a`` in ``[0, 0.95]`` (0 gives a uniform axis).

    Returns
    -------
    Axis
        The clustered axis (never periodic).

    Raises
    ------
    ValueError
        If ``n`` is not an integer in ``[2, 1e7]``, ``strength`` is outside
        ``[0, 0.95]`` or ``hi <= lo``.

    See Also
    --------
    nhswim.cfd.uniform_axis : Equal cells.
    nhswim.cfd.stretched_axis : A fine region and geometric growth.
    nhswim.cfd.Axis : What is returned.

    Examples
    --------
    From the map, the first cell of ``n`` has the width ``(1 - a sin(2 pi/n)
    / (2 pi/n))`` times the mean; for ``n = 16`` and ``a = 0.5`` that is
    0.512752, and the cell in the middle is as much wider than the mean
    (1.487248):

    >>> import math
    >>> from nhswim.cfd import mapped_axis
    >>> ax = mapped_axis(16, 0.0, 1.0, strength=0.5)
    >>> mean = 1.0 / 16
    >>> round(float(ax.widths[0]) / mean, 6), round(float(ax.widths[7]) / mean, 6)
    (0.512752, 1.487248)
    >>> round(1 - 0.5 * math.sin(2 * math.pi / 16) / (2 * math.pi / 16), 6)
    0.512752
    """
    _check("n", n, 2, 10**7, integer=True)
    _check("strength", strength, 0.0, 0.95)
    if not hi > lo:
        raise ValueError(f"hi = {hi!r} must be greater than lo = {lo!r}")
    s = np.linspace(0.0, 1.0, int(n) + 1)
    f = lo + (hi - lo) * (s - strength * np.sin(2 * np.pi * s) / (2 * np.pi))
    f[0], f[-1] = lo, hi
    return Axis(f)


def _geometric_count(length: float, d0: float, r: float) -> float:
    """Continuous number of cells of a geometric series d0 r, d0 r^2, ... covering length."""
    if abs(r - 1.0) < 1e-12:
        return length / d0
    return math.log1p(length * (r - 1.0) / (d0 * r)) / math.log(r)


def _geometric_ratio(length: float, d0: float, m: int) -> float:
    """Growth ratio r so that m cells d0 r, ..., d0 r^m exactly cover ``length``."""
    if m * d0 >= length:
        return 1.0 if m * d0 == length else _bisect(lambda r: _sum_geo(d0, r, m) - length, 0.5, 1.0)
    return _bisect(lambda r: _sum_geo(d0, r, m) - length, 1.0, 4.0)


def _sum_geo(d0: float, r: float, m: int) -> float:
    if abs(r - 1.0) < 1e-14:
        return d0 * m
    return d0 * r * (r**m - 1.0) / (r - 1.0)


def _bisect(f, a: float, b: float) -> float:
    fa = f(a)
    for _ in range(200):
        mid = 0.5 * (a + b)
        fm = f(mid)
        if (fm > 0) == (fa > 0):
            a, fa = mid, fm
        else:
            b = mid
    return 0.5 * (a + b)


def stretched_axis(
    n: int, lo: float, hi: float, fine_lo: float, fine_hi: float, d_min: float
) -> Axis:
    """Axis with a uniform fine region and geometric growth to both ends.

    The region ``[fine_lo, fine_hi]`` is covered by cells of width close to
    ``d_min``; outside it the widths grow geometrically, with one growth ratio
    per side chosen so that exactly ``n`` cells fill ``[lo, hi]`` (the two
    ratios are nearly equal by construction).

    Parameters
    ----------
    n : int
        Total number of cells.
    lo, hi : float
        Domain ends.
    fine_lo, fine_hi : float
        Ends of the fine region, ``lo <= fine_lo < fine_hi <= hi``.
    d_min : float
        Spacing in the fine region.

    Returns
    -------
    Axis
        The stretched axis (never periodic).

    Raises
    ------
    ValueError
        If the fine region needs more than ``n`` cells, or the growth ratio
        needed exceeds 1.2 (too few cells for the far field).

    See Also
    --------
    nhswim.cfd.uniform_axis : Equal cells.
    nhswim.cfd.mapped_axis : Smoothly clustered towards both ends.
    nhswim.cfd.Resolution : A grid of two stretched axes.
    nhswim.cfd.slot_car_grid : The named stretched grids of the slot car.

    Examples
    --------
    48 cells on ``[-2, 3]`` with cells of 0.05 on ``[0, 1]``: the fine region
    takes ``1/0.05 = 20`` equal cells, the other 28 grow geometrically to
    both ends, with neighbouring widths within a factor 1.2:

    >>> import numpy as np
    >>> from nhswim.cfd import stretched_axis
    >>> ax = stretched_axis(48, -2.0, 3.0, 0.0, 1.0, 0.05)
    >>> fine = (ax.centres > 0.0) & (ax.centres < 1.0)
    >>> ax.n, int(fine.sum()), round(ax.min_spacing, 12), (ax.lo, ax.hi)
    (48, 20, 0.05, (-2.0, 3.0))
    >>> bool(np.allclose(ax.widths[fine], 0.05)), 1.0 < ax.max_ratio <= 1.2
    (True, True)
    """
    _check("n", n, 4, 10**7, integer=True)
    if not (lo <= fine_lo < fine_hi <= hi):
        raise ValueError(
            f"need lo <= fine_lo < fine_hi <= hi, got {lo}, {fine_lo}, {fine_hi}, {hi}"
        )
    _check("d_min", d_min, 1e-12, fine_hi - fine_lo)
    n = int(n)
    n_fine = max(1, int(round((fine_hi - fine_lo) / d_min)))
    if n_fine > n:
        raise ValueError(
            f"d_min = {d_min} needs {n_fine} cells in the fine region, more than n = {n}"
        )
    d0 = (fine_hi - fine_lo) / n_fine
    l_left, l_right = fine_lo - lo, hi - fine_hi
    m_out = n - n_fine
    if m_out == 0 and (l_left > 0 or l_right > 0):
        raise ValueError(f"n = {n} leaves no cells outside the fine region")
    # common ratio r with m_left(r) + m_right(r) = m_out, then integer split
    if l_left + l_right > 0:
        need = (l_left + l_right) / d0
        if m_out > need:
            raise ValueError(
                f"n = {n} is more than the {n_fine + int(need)} cells a uniform grid of "
                f"spacing d_min needs; use uniform_axis or fewer cells"
            )
        r = _bisect(
            lambda r: _geometric_count(l_left, d0, r) + _geometric_count(l_right, d0, r) - m_out,
            1.0 + 1e-12,
            4.0,
        )
        m_left = int(round(_geometric_count(l_left, d0, r))) if l_left > 0 else 0
        m_left = min(max(m_left, 1 if l_left > 0 else 0), m_out - (1 if l_right > 0 else 0))
        m_right = m_out - m_left
    else:
        m_left = m_right = 0
    widths = [d0] * n_fine
    ratios = []
    if m_left:
        rl = _geometric_ratio(l_left, d0, m_left)
        ratios.append(rl)
        widths = [d0 * rl**k for k in range(m_left, 0, -1)] + widths
    if m_right:
        rr = _geometric_ratio(l_right, d0, m_right)
        ratios.append(rr)
        widths = widths + [d0 * rr**k for k in range(1, m_right + 1)]
    if ratios and max(ratios) > 1.2:
        raise ValueError(
            f"growth ratio {max(ratios):.3f} exceeds the allowed range [1, 1.2]: "
            f"n = {n} is too few cells for this domain and d_min"
        )
    f = lo + np.concatenate([[0.0], np.cumsum(widths)])
    f[-1] = hi
    return Axis(f)


@dataclass(frozen=True)
class Resolution:
    """A named grid for the slot-car domain.

    Parameters
    ----------
    name : str
        Label (``"R1"`` ...).
    nx, ny : int
        Cells in x and y.
    d_min : float
        Minimum spacing in the fine region, in body lengths ``L``.
    domain : tuple of float
        ``(x0, x1, y0, y1)`` in ``L``; the anchor (mid-point of body 1) is at
        the origin and the flow goes in +x.
    fine : tuple of float
        ``(x0, x1, y0, y1)`` of the uniform fine box around body 2 and the fin.

    See Also
    --------
    nhswim.cfd.slot_car_grid : The grid of a named resolution.
    nhswim.cfd.stretched_axis : The axes of ``build``.
    nhswim.cfd.Grid : What ``build`` returns.

    Examples
    --------
    A coarse grid of the slot-car domain with cells of ``0.05 L`` in a fine
    box of ``L x 0.6 L``:

    >>> from nhswim.cfd import Resolution
    >>> res = Resolution("tiny", 80, 64, 0.05, (-4.0, 12.0, -8.0, 8.0),
    ...                  (0.0, 1.0, -0.3, 0.3))
    >>> g = res.build()
    >>> g.shape, round(g.min_spacing, 12), (g.x.lo, g.x.hi, g.y.lo, g.y.hi)
    ((80, 64), 0.05, (-4.0, 12.0, -8.0, 8.0))
    >>> max(g.x.max_ratio, g.y.max_ratio) <= 1.2
    True
    """

    name: str
    nx: int
    ny: int
    d_min: float
    domain: tuple[float, float, float, float]
    fine: tuple[float, float, float, float]

    def build(self) -> Grid:
        """Build the :class:`Grid`."""
        x0, x1, y0, y1 = self.domain
        fx0, fx1, fy0, fy1 = self.fine
        return Grid(
            stretched_axis(self.nx, x0, x1, fx0, fx1, self.d_min),
            stretched_axis(self.ny, y0, y1, fy0, fy1, self.d_min),
        )

    def widened(self, scale: float) -> Resolution:
        """The same fine box and spacing in a far field ``scale`` times as large.

        The domain is scaled about the origin (the anchor); each axis gets the
        fewest cells whose growth ratio outside the fine box is no larger than
        this resolution's, so only the far field changes.  For domain studies.

        Parameters
        ----------
        scale : float
            Factor on the domain's extent, in ``[1, 8]``.

        Returns
        -------
        Resolution
            Named ``"<name>@<scale>"``; ``scale = 1`` returns ``self``.

        Raises
        ------
        ValueError
            If ``scale`` is outside ``[1, 8]``.

        Examples
        --------
        Medium's far field doubled: the cells in the fine box are the same,
        the growth ratio no larger, the domain ``[-8, 24] x [-16, 16] L``:

        >>> from nhswim.cfd.flow.grid import RESOLUTIONS
        >>> med = RESOLUTIONS["medium"]
        >>> wide = med.widened(2.0)
        >>> wide.name, wide.domain, wide.fine == med.fine, wide.d_min == med.d_min
        ('medium@2', (-8.0, 24.0, -16.0, 16.0), True, True)
        >>> g, g0 = wide.build(), med.build()
        >>> g.x.max_ratio <= g0.x.max_ratio and g.y.max_ratio <= g0.y.max_ratio
        True
        >>> (wide.nx - med.nx, wide.ny - med.ny)
        (47, 32)
        """
        _check("scale", scale, 1.0, 8.0)
        scale = float(scale)
        if scale == 1.0:
            return self
        x0, x1, y0, y1 = self.domain
        fx0, fx1, fy0, fy1 = self.fine
        domain = (x0 * scale, x1 * scale, y0 * scale, y1 * scale)

        def cells(
            n0: int, lo: float, hi: float, flo: float, fhi: float, olo: float, ohi: float
        ) -> int:
            ratio = stretched_axis(n0, olo, ohi, flo, fhi, self.d_min).max_ratio
            n = n0
            while True:
                try:
                    if stretched_axis(n, lo, hi, flo, fhi, self.d_min).max_ratio <= ratio:
                        return n
                except ValueError:  # too few cells for this far field
                    pass
                n += 1

        nx = cells(self.nx, domain[0], domain[1], fx0, fx1, x0, x1)
        ny = cells(self.ny, domain[2], domain[3], fy0, fy1, y0, y1)
        return Resolution(f"{self.name}@{scale:g}", nx, ny, self.d_min, domain, self.fine)


# The paper does not state its domain; we choose 4 L upstream of the anchor,
# 12 L downstream and 8 L to each side, and a fine box that holds body 2 and
# the fin over the whole stroke.  R1-R3 follow Table 2 of the paper; the
# coarse ones run here in minutes.
_DOMAIN = (-4.0, 12.0, -8.0, 8.0)
RESOLUTIONS: dict[str, Resolution] = {
    "C0": Resolution("C0", 160, 112, 0.02, _DOMAIN, (0.0, 1.2, -0.3, 0.3)),
    "C1": Resolution("C1", 256, 176, 0.01, _DOMAIN, (0.1, 1.0, -0.25, 0.25)),
    "C2": Resolution("C2", 400, 280, 0.005, _DOMAIN, (0.15, 0.9, -0.22, 0.22)),
    # the names the slot-car cases use on this machine: coarse is C1, medium is C2
    "coarse": Resolution("coarse", 256, 176, 0.01, _DOMAIN, (0.1, 1.0, -0.25, 0.25)),
    "medium": Resolution("medium", 400, 280, 0.005, _DOMAIN, (0.15, 0.9, -0.22, 0.22)),
    # medium's fine box at half its spacing, with the same far-field cell size
    # (0.32 L): 2.25 times the cells and twice the steps per period
    "fine": Resolution("fine", 600, 420, 0.0025, _DOMAIN, (0.15, 0.9, -0.22, 0.22)),
    "R1": Resolution("R1", 1000, 700, 0.0012, _DOMAIN, (0.2, 0.8, -0.2, 0.2)),
    "R2": Resolution("R2", 1600, 1100, 0.0007, _DOMAIN, (0.2, 0.8, -0.2, 0.2)),
    "R3": Resolution("R3", 2000, 1500, 0.0003, _DOMAIN, (0.3, 0.55, -0.15, 0.15)),
    # the fin resolved as the foil verification asks (133 cells per chord of
    # 0.1665 L, 16 across its thickness) in a box that holds the fin of every
    # Table 2 row over the whole stroke (x 0.33 .. 0.67, |y| <= 0.16) and its
    # near wake, and no more; growth ratio 1.085 to the far field
    "reference": Resolution("reference", 550, 443, 0.00125, _DOMAIN, (0.3, 0.8, -0.18, 0.18)),
}


def slot_car_grid(name: str) -> Grid:
    """Grid of a named resolution from ``nhswim.cfd.flow.grid.RESOLUTIONS``.

    Parameters
    ----------
    name : str
        One of ``C0, C1, C2`` (coarse, for this machine; ``coarse`` and
        ``medium`` are C1 and C2 under the names the slot-car cases use, ``fine``
        halves medium's spacing in the same fine box), ``R1, R2, R3``
        (the paper's 1000x700, 1600x1100 and 2000x1500 grids with minimum
        spacing 0.0012, 0.0007 and 0.0003 L) or ``reference`` (550x443,
        spacing 0.00125 L in a box ``[0.3, 0.8] x [-0.18, 0.18] L`` around the
        fin's sweep, growth ratio 1.085 outside).

    Returns
    -------
    Grid
        The stretched grid of the domain ``[-4, 12] x [-8, 8] L`` (the anchor,
        the mid-point of body 1, at the origin).

    Raises
    ------
    ValueError
        If ``name`` is not a known resolution.

    See Also
    --------
    nhswim.cfd.Resolution : How each named grid is built.
    nhswim.cfd.stretched_axis : The axes of the grid.
    nhswim.cfd.slotcar_case : The slot-car cases that run on these grids.

    Examples
    --------
    The coarsest grid, C0: 160 x 112 cells with a minimum spacing of
    ``0.02 L`` on the domain ``[-4, 12] x [-8, 8] L``:

    >>> from nhswim.cfd import slot_car_grid
    >>> g = slot_car_grid("C0")
    >>> g.shape, round(g.min_spacing, 12)
    ((160, 112), 0.02)
    >>> (g.x.lo, g.x.hi, g.y.lo, g.y.hi)
    (-4.0, 12.0, -8.0, 8.0)
    """
    if name not in RESOLUTIONS:
        raise ValueError(f"resolution = {name!r} is not one of {sorted(RESOLUTIONS)}")
    return RESOLUTIONS[name].build()

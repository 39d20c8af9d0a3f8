"""Rigid body shapes as signed distance functions in their own frame.

A shape answers one question, vectorised over any number of points: how far
is the point ``(xi, eta)`` of the body frame from the surface, negative
inside (:meth:`Shape.sdf`).  Shapes also report a body-frame bounding box
(:meth:`Shape.bounds`), so that the immersed boundary evaluates distances only
near the body, and their area, which the force and added-mass checks need.

Shapes (lengths in the units of the case, ``L`` for the slot car):

:class:`Circle`
    Disc of radius ``R`` about a centre.
:class:`Annulus`
    Ring ``R_in <= r <= R_out`` (the outer cylinder of a Taylor-Couette cell).
:class:`Plate`
    Flat plate with semicircular ends (a "stadium"): the set of points within
    ``thickness/2`` of a segment of given length.
:class:`NacaFoil`
    Symmetric NACA 4-digit hydrofoil with a closed trailing edge (see the class).
:class:`Union`
    Union of shapes, each optionally moved and turned inside the body frame.

The signed distances of the circle, annulus and plate are exact closed forms.
The foil's is the exact distance to a finely sampled polygon of its surface,
tabulated once on a body-frame raster and interpolated bilinearly
(:meth:`NacaFoil.sdf`), which costs a few array operations per point.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Shape",
    "Circle",
    "Annulus",
    "Plate",
    "NacaFoil",
    "Union",
    "Body",
    "naca_thickness",
    "shape_from_dict",
]


def _positive(name: str, value: float, hi: float = math.inf) -> float:
    v = float(value)
    if not (0.0 < v < hi and math.isfinite(v)):
        raise ValueError(f"{name} = {value!r} is not in the allowed range (0, {hi:g})")
    return v


class Shape:
    """Base class of body shapes: a signed distance in the body frame.

    Subclasses implement :meth:`sdf`, :meth:`bounds` and :attr:`area`.

    See Also
    --------
    nhswim.cfd.Circle, nhswim.cfd.Annulus, nhswim.cfd.Plate, nhswim.cfd.NacaFoil,
    nhswim.cfd.Union : The concrete shapes.
    nhswim.cfd.Body : A shape placed in the grid frame by a motion.
    nhswim.cfd.shape_from_dict : A shape from its JSON form.

    Examples
    --------
    Every shape answers the same questions; the distance from ``(0, 2)`` to
    a unit circle is 1, and to a plate of half-thickness 0.25 lying on
    ``-1 <= xi <= 1`` it is ``2 - 0.25``:

    >>> from nhswim.cfd import Circle, Plate, Shape
    >>> shapes = [Circle(1.0), Plate(2.0, 0.5, start=-1.0)]
    >>> all(isinstance(sh, Shape) for sh in shapes)
    True
    >>> [round(float(sh.sdf(0.0, 2.0)), 12) for sh in shapes]
    [1.0, 1.75]
    >>> [sh.to_dict()["shape"] for sh in shapes]
    ['circle', 'plate']
    """

    def sdf(self, xi: np.ndarray, eta: np.ndarray) -> np.ndarray:
        """Signed distance of body-frame points to the surface (negative inside).

        Parameters
        ----------
        xi, eta : ndarray
            Body-frame coordinates (length units), broadcast together.

        Returns
        -------
        ndarray
            Distance in length units; exact where stated by the subclass.
        """
        raise NotImplementedError

    def bounds(self) -> tuple[float, float, float, float]:
        """Body-frame bounding box ``(xi_min, xi_max, eta_min, eta_max)``."""
        raise NotImplementedError

    @property
    def area(self) -> float:
        """Area of the shape (length^2), the displaced fluid volume per unit depth."""
        raise NotImplementedError

    def to_dict(self) -> dict:
        """JSON-serialisable description (``{"shape": name, ...parameters}``)."""
        raise NotImplementedError


@dataclass(frozen=True)
class Circle(Shape):
    """Disc of radius ``radius`` centred at ``centre`` (body frame).

    Parameters
    ----------
    radius : float
        Radius ``R > 0``.
    centre : tuple of float
        Centre in the body frame.

    See Also
    --------
    nhswim.cfd.Annulus : The ring between two circles.
    nhswim.cfd.Shape : The interface.
    nhswim.cfd.Body : The circle placed in the grid frame.

    Examples
    --------
    The point ``(4, 4)`` is 5 from the centre ``(1, 0)``, so 4 from a unit
    circle; the centre is one radius inside:

    >>> import math
    >>> from nhswim.cfd import Circle
    >>> c = Circle(1.0, centre=(1.0, 0.0))
    >>> round(float(c.sdf(4.0, 4.0)), 12), round(float(c.sdf(1.0, 0.0)), 12)
    (4.0, -1.0)
    >>> c.bounds()
    (0.0, 2.0, -1.0, 1.0)
    >>> round(c.area / math.pi, 12)
    1.0
    """

    radius: float
    centre: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _positive("radius", self.radius))
        object.__setattr__(self, "centre", (float(self.centre[0]), float(self.centre[1])))

    def sdf(self, xi, eta):
        """Exact signed distance ``|r - c| - R``."""
        return np.hypot(xi - self.centre[0], eta - self.centre[1]) - self.radius

    def bounds(self):
        """Box ``c +- R``."""
        cx, cy, r = *self.centre, self.radius
        return (cx - r, cx + r, cy - r, cy + r)

    @property
    def area(self) -> float:
        """``pi R^2``."""
        return math.pi * self.radius**2

    def to_dict(self) -> dict:
        """JSON form."""
        return {"shape": "circle", "radius": self.radius, "centre": list(self.centre)}


@dataclass(frozen=True)
class Annulus(Shape):
    """Ring of inner radius ``inner`` and outer radius ``outer`` about ``centre``.

    Parameters
    ----------
    inner, outer : float
        Radii, ``0 < inner < outer``.
    centre : tuple of float
        Centre in the body frame.

    See Also
    --------
    nhswim.cfd.Circle : A disc.
    nhswim.cfd.Shape : The interface.

    Examples
    --------
    Half-way between the radii 1 and 2 the point is 0.5 inside the ring; at
    the centre it is 1 outside (the distance to the inner circle), and the
    area is ``pi (2^2 - 1^2) = 3 pi``:

    >>> import math
    >>> from nhswim.cfd import Annulus
    >>> a = Annulus(1.0, 2.0)
    >>> round(float(a.sdf(1.5, 0.0)), 12), round(float(a.sdf(0.0, 0.0)), 12)
    (-0.5, 1.0)
    >>> round(a.area / math.pi, 12)
    3.0
    """

    inner: float
    outer: float
    centre: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        inner = _positive("inner", self.inner)
        outer = _positive("outer", self.outer)
        if not outer > inner:
            raise ValueError(f"outer = {outer!r} must be greater than inner = {inner!r}")
        object.__setattr__(self, "inner", inner)
        object.__setattr__(self, "outer", outer)
        object.__setattr__(self, "centre", (float(self.centre[0]), float(self.centre[1])))

    def sdf(self, xi, eta):
        """Exact signed distance ``max(R_in - r, r - R_out)``."""
        r = np.hypot(xi - self.centre[0], eta - self.centre[1])
        return np.maximum(self.inner - r, r - self.outer)

    def bounds(self):
        """Box ``c +- R_out``."""
        cx, cy, r = *self.centre, self.outer
        return (cx - r, cx + r, cy - r, cy + r)

    @property
    def area(self) -> float:
        """``pi (R_out^2 - R_in^2)``."""
        return math.pi * (self.outer**2 - self.inner**2)

    def to_dict(self) -> dict:
        """JSON form."""
        return {
            "shape": "annulus",
            "inner": self.inner,
            "outer": self.outer,
            "centre": list(self.centre),
        }


@dataclass(frozen=True)
class Plate(Shape):
    """Flat plate with semicircular ends, along the body ``xi`` axis.

    The points within ``thickness / 2`` of the segment from ``(start, 0)``
    to ``(start + length, 0)``.

    Parameters
    ----------
    length : float
        Length of the straight part (the plate's total length is
        ``length + thickness``).
    thickness : float
        Thickness, ``0 < thickness``.
    start : float
        Body-frame ``xi`` of the segment's first end.

    See Also
    --------
    nhswim.cfd.NacaFoil : A foil section with a sharp trailing edge.
    nhswim.cfd.Union : Plates and other shapes joined.
    nhswim.cfd.Shape : The interface.

    Examples
    --------
    A plate of straight length 2 and thickness 0.2: above its middle the
    distance is the height minus the half-thickness, beyond an end it is
    measured from the end's centre, and the area is that of a rectangle
    plus two half-discs, ``2 * 0.2 + pi 0.1^2``:

    >>> import math
    >>> from nhswim.cfd import Plate
    >>> p = Plate(length=2.0, thickness=0.2)
    >>> round(float(p.sdf(1.0, 0.5)), 12), round(float(p.sdf(2.3, 0.0)), 12)
    (0.4, 0.2)
    >>> round(p.area, 6), round(2 * 0.2 + math.pi * 0.1**2, 6)
    (0.431416, 0.431416)
    >>> p.bounds()
    (-0.1, 2.1, -0.1, 0.1)
    """

    length: float
    thickness: float
    start: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _positive("length", self.length))
        object.__setattr__(self, "thickness", _positive("thickness", self.thickness))
        object.__setattr__(self, "start", float(self.start))

    def sdf(self, xi, eta):
        """Exact signed distance: distance to the segment minus ``thickness/2``."""
        s = np.clip(xi - self.start, 0.0, self.length)
        return np.hypot(xi - self.start - s, eta) - 0.5 * self.thickness

    def bounds(self):
        """Box of the plate and its rounded ends."""
        h = 0.5 * self.thickness
        return (self.start - h, self.start + self.length + h, -h, h)

    @property
    def area(self) -> float:
        """``length * thickness + pi thickness^2 / 4``."""
        return self.length * self.thickness + math.pi * self.thickness**2 / 4

    def to_dict(self) -> dict:
        """JSON form."""
        return {
            "shape": "plate",
            "length": self.length,
            "thickness": self.thickness,
            "start": self.start,
        }


def naca_thickness(x: np.ndarray, t: float, closed: bool = True) -> np.ndarray:
    """Half-thickness of the symmetric NACA 4-digit section, per unit chord.

    ``y_t = 5 t (0.2969 sqrt(x) - 0.1260 x - 0.3516 x^2 + 0.2843 x^3 - k x^4)``
    for ``0 <= x <= 1``, with ``k = 0.1036`` for the closed trailing edge and
    ``0.1015`` for the original open one (Abbott & von Doenhoff, *Theory of
    Wing Sections*, 1959, sec. 6.4).

    Parameters
    ----------
    x : ndarray
        Chordwise position over the chord, in ``[0, 1]``.
    t : float
        Maximum thickness over the chord (0.12 for NACA 0012).
    closed : bool
        Closed (zero-thickness) trailing edge.

    Returns
    -------
    ndarray
        Half-thickness over the chord, ``y_t / c``, same shape as ``x``
        (``x`` is clipped to ``[0, 1]``).

    See Also
    --------
    nhswim.cfd.NacaFoil : The foil shape built on this section.

    Examples
    --------
    NACA 0012 at ``x/c = 0.3``, near its thickest point, is about
    ``0.06 c`` thick on each side, as the polynomial gives:

    >>> import numpy as np
    >>> from nhswim.cfd import naca_thickness
    >>> x, t = 0.3, 0.12
    >>> poly = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2
    ...                 + 0.2843 * x**3 - 0.1036 * x**4)
    >>> round(float(naca_thickness(x, t)), 6), round(float(poly), 6)
    (0.060007, 0.060007)

    The closed trailing edge has zero thickness, the original one
    ``5 t (0.1036 - 0.1015) = 0.00126`` for ``t = 0.12``:

    >>> abs(float(naca_thickness(1.0, t))) < 1e-12
    True
    >>> round(float(naca_thickness(1.0, t, closed=False)), 6)
    0.00126
    """
    k = 0.1036 if closed else 0.1015
    x = np.clip(x, 0.0, 1.0)
    return 5.0 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - k * x**4)


@dataclass(frozen=True)
class NacaFoil(Shape):
    """Symmetric NACA 4-digit hydrofoil (``00tt``) with a closed trailing edge.

    The chord lies on the body ``xi`` axis from the leading edge at
    ``(leading_edge, 0)`` to the trailing edge at ``(leading_edge + chord, 0)``.
    The closed-trailing-edge coefficient makes the section end in a sharp,
    tapered edge, the feature the slot-car fin needs.

    The signed distance is exact to the polygon through ``surface_points``
    points per side (cosine-spaced, so the round nose is resolved), tabulated
    on a raster of spacing ``chord / raster`` that extends ``margin`` beyond
    the foil, and interpolated bilinearly: its error is below
    ``raster_spacing^2 * curvature``, below 2e-5 chord at the defaults
    (largest at the nose).  Beyond the raster it returns a lower bound of the
    distance that is at least ``margin`` (points that far are always outside any smoothing band).

    Parameters
    ----------
    chord : float
        Chord length ``c > 0``.
    thickness : float
        Maximum thickness over the chord, in ``(0, 0.5]`` (default 0.12, NACA 0012).
    leading_edge : float
        Body-frame ``xi`` of the leading edge.
    margin : float or None
        Raster extent beyond the foil (length units); default ``0.1 chord``.
        The immersed boundary refuses a foil whose margin is narrower than its
        smoothing band.
    raster : int
        Raster cells along the chord (default 1000).

    See Also
    --------
    nhswim.cfd.naca_thickness : The section's half-thickness.
    nhswim.cfd.Plate : A flat plate with round ends.
    nhswim.cfd.Shape : The interface.

    Examples
    --------
    A unit-chord NACA 0012 (on a coarse raster, which is quick to build):
    a point of the surface at ``x/c = 0.3`` is at distance 0, the chord
    point below it about one half-thickness inside, and the area matches
    ``2 int_0^1 y_t dx = 10 t (0.2969 (2/3) - 0.1260/2 - 0.3516/3 + 0.2843/4
    - 0.1036/5) = 0.081706`` for ``t = 0.12``:

    >>> from nhswim.cfd import NacaFoil, naca_thickness
    >>> foil = NacaFoil(chord=1.0, thickness=0.12, raster=100)
    >>> y_t = float(naca_thickness(0.3, 0.12))
    >>> round(float(foil.sdf(0.3, y_t)), 6), round(float(foil.sdf(0.3, 0.0)), 4)
    (0.0, -0.06)
    >>> round(foil.area, 5)
    0.08171
    >>> foil.bounds()
    (0.0, 1.0, -0.06, 0.06)
    """

    chord: float
    thickness: float = 0.12
    leading_edge: float = 0.0
    margin: float | None = None
    raster: int = 1000
    _table: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        c = _positive("chord", self.chord)
        t = float(self.thickness)
        if not 0.0 < t <= 0.5:
            raise ValueError(f"thickness = {self.thickness!r} is not in the allowed range (0, 0.5]")
        margin = 0.1 * c if self.margin is None else _positive("margin", self.margin)
        raster: object = self.raster  # as given, not yet checked
        if not (isinstance(raster, int | np.integer) and 50 <= raster <= 20000):
            raise ValueError(f"raster = {self.raster!r} is not an integer in [50, 20000]")
        object.__setattr__(self, "chord", c)
        object.__setattr__(self, "thickness", t)
        object.__setattr__(self, "leading_edge", float(self.leading_edge))
        object.__setattr__(self, "margin", float(margin))

    # ---- exact distance to the sampled surface (used once, for the raster) ----
    def surface(self, n: int = 4000) -> np.ndarray:
        """Closed polygon of the surface, shape ``(2 n - 1, 2)``, from TE over the top to TE."""
        beta = np.linspace(0.0, np.pi, n)
        x = 0.5 * (1.0 - np.cos(beta))
        y = naca_thickness(x, self.thickness)
        top = np.column_stack([x[::-1], y[::-1]])
        bot = np.column_stack([x[1:], -y[1:]])
        return (np.vstack([top, bot]) * self.chord) + [self.leading_edge, 0.0]

    def exact_sdf(self, xi: np.ndarray, eta: np.ndarray) -> np.ndarray:
        """Signed distance to the surface polygon (slow; used to build the raster)."""
        from scipy.spatial import cKDTree

        poly = self.surface()
        tree = cKDTree(poly)
        pts = np.column_stack([np.ravel(xi), np.ravel(eta)])
        _, k = tree.query(pts)
        best = np.full(len(pts), np.inf)
        for a_idx, b_idx in ((k - 1, k), (k, k + 1)):  # the two edges at the nearest vertex
            a_idx = np.clip(a_idx, 0, len(poly) - 1)
            b_idx = np.clip(b_idx, 0, len(poly) - 1)
            a, b = poly[a_idx], poly[b_idx]
            ab = b - a
            den = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
            s = np.clip(np.einsum("ij,ij->i", pts - a, ab) / den, 0.0, 1.0)
            d = np.hypot(*(pts - a - s[:, None] * ab).T)
            best = np.minimum(best, d)
        xr = (pts[:, 0] - self.leading_edge) / self.chord
        inside = (
            (xr >= 0)
            & (xr <= 1)
            & (np.abs(pts[:, 1]) < self.chord * naca_thickness(xr, self.thickness))
        )
        return np.where(inside, -best, best).reshape(np.shape(xi))

    def _raster(self):
        if not self._table:
            object.__setattr__(
                self,
                "_table",
                _naca_table(
                    self.chord, self.thickness, self.leading_edge, self.margin, int(self.raster)
                ),
            )
        return self._table

    def sdf(self, xi, eta):
        """Signed distance by bilinear interpolation of the tabulated exact distance."""
        x0, y0, h, tab = self._raster()
        xi, eta = np.broadcast_arrays(np.asarray(xi, float), np.asarray(eta, float))
        nx, ny = tab.shape
        fx = (xi - x0) / h
        fy = (eta - y0) / h
        inside = (fx >= 0) & (fx <= nx - 1) & (fy >= 0) & (fy <= ny - 1)
        out = np.empty(xi.shape)
        if inside.any():
            gx, gy = fx[inside], fy[inside]
            i = np.minimum(gx.astype(np.intp), nx - 2)
            j = np.minimum(gy.astype(np.intp), ny - 2)
            tx, ty = gx - i, gy - j
            out[inside] = (1 - tx) * ((1 - ty) * tab[i, j] + ty * tab[i, j + 1]) + tx * (
                (1 - ty) * tab[i + 1, j] + ty * tab[i + 1, j + 1]
            )
        if not inside.all():
            o = ~inside
            b = self.bounds()
            dx = np.maximum(np.maximum(b[0] - xi[o], xi[o] - b[1]), 0.0)
            dy = np.maximum(np.maximum(b[2] - eta[o], eta[o] - b[3]), 0.0)
            assert self.margin is not None  # __post_init__ sets it
            out[o] = np.maximum(np.hypot(dx, dy), self.margin)
        return out

    def bounds(self):
        """Box of chord times maximum thickness."""
        half = 0.5 * self.thickness * self.chord
        return (self.leading_edge, self.leading_edge + self.chord, -half, half)

    @property
    def area(self) -> float:
        """Area of the section (trapezoid rule on the cosine-spaced surface)."""
        p = self.surface()
        x, y = p[:, 0], p[:, 1]
        return float(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))

    def to_dict(self) -> dict:
        """JSON form."""
        return {
            "shape": "naca",
            "chord": self.chord,
            "thickness": self.thickness,
            "leading_edge": self.leading_edge,
            "margin": self.margin,
            "raster": int(self.raster),
        }


@dataclass(frozen=True)
class Union(Shape):
    """Union of shapes, each moved by ``offset`` and turned by ``angle`` in the body frame.

    The signed distance is the minimum of the parts' (exact outside the
    union; inside, a bound that is exact near the surface where parts do not
    overlap).

    Parameters
    ----------
    parts : tuple of (Shape, (dx, dy), angle)
        Each part, its offset (length units) and turn (radians) within the
        body frame; a bare shape stands for ``(shape, (0, 0), 0)``.

    See Also
    --------
    nhswim.cfd.Shape : The interface of the parts.
    nhswim.cfd.shape_from_dict : Reads the JSON form, parts included.

    Examples
    --------
    A disc of radius 0.5 at ``(-1, 0)`` and a plate of length 1 and
    thickness 0.2 turned upright at ``(1, 0)``: the origin is 0.5 from the
    disc, ``(1, 2)`` is ``1 - 0.1`` above the plate's top end, and the parts
    do not overlap, so the area is the sum:

    >>> import math
    >>> from nhswim.cfd import Circle, Plate, Union
    >>> u = Union(((Circle(0.5), (-1.0, 0.0), 0.0),
    ...            (Plate(1.0, 0.2), (1.0, 0.0), math.pi / 2)))
    >>> round(float(u.sdf(0.0, 0.0)), 12), round(float(u.sdf(1.0, 2.0)), 12)
    (0.5, 0.9)
    >>> round(u.area, 6), round(math.pi * 0.25 + 0.2 + math.pi * 0.01, 6)
    (1.016814, 1.016814)
    >>> [round(b, 12) for b in u.bounds()]
    [-1.5, 1.1, -0.5, 1.1]
    """

    parts: tuple

    def __post_init__(self) -> None:
        parts = []
        for p in self.parts:
            if isinstance(p, Shape):
                p = (p, (0.0, 0.0), 0.0)
            shape, off, ang = p
            if not isinstance(shape, Shape):
                raise TypeError(f"parts must hold Shape instances, got {type(shape).__name__}")
            parts.append((shape, (float(off[0]), float(off[1])), float(ang)))
        if not parts:
            raise ValueError("parts must hold at least one shape")
        object.__setattr__(self, "parts", tuple(parts))

    @staticmethod
    def _local(xi, eta, off, ang):
        c, s = math.cos(ang), math.sin(ang)
        dx, dy = xi - off[0], eta - off[1]
        return c * dx + s * dy, -s * dx + c * dy

    def sdf(self, xi, eta):
        """Minimum of the parts' signed distances."""
        out = None
        for shape, off, ang in self.parts:
            d = shape.sdf(*self._local(xi, eta, off, ang))
            out = d if out is None else np.minimum(out, d)
        return out

    def bounds(self):
        """Box around the turned boxes of the parts."""
        xs, ys = [], []
        for shape, off, ang in self.parts:
            b = shape.bounds()
            c, s = math.cos(ang), math.sin(ang)
            for bx in b[:2]:
                for by in b[2:]:
                    xs.append(off[0] + c * bx - s * by)
                    ys.append(off[1] + s * bx + c * by)
        return (min(xs), max(xs), min(ys), max(ys))

    @property
    def area(self) -> float:
        """Sum of the parts' areas (exact when they do not overlap)."""
        return float(sum(shape.area for shape, _, _ in self.parts))

    def to_dict(self) -> dict:
        """JSON form."""
        return {
            "shape": "union",
            "parts": [
                {"part": shape.to_dict(), "offset": list(off), "angle": ang}
                for shape, off, ang in self.parts
            ],
        }


@functools.lru_cache(maxsize=16)
def _naca_table(
    chord: float, thickness: float, leading_edge: float, margin: float, raster: int
) -> tuple:
    """Exact signed distance of a foil on a raster (cached: foils are often rebuilt alike)."""
    foil = NacaFoil(chord, thickness, leading_edge, margin, raster)
    h = chord / raster
    half = 0.5 * thickness * chord + margin
    nx = int(math.ceil((chord + 2 * margin) / h)) + 1
    ny = int(math.ceil(2 * half / h)) + 1
    x0, y0 = leading_edge - margin, -half
    xs = x0 + h * np.arange(nx)
    ys = y0 + h * np.arange(ny)
    tab = np.empty((nx, ny))
    for lo in range(0, nx, 256):  # bounded memory
        X, Y = np.meshgrid(xs[lo : lo + 256], ys, indexing="ij")
        tab[lo : lo + 256] = foil.exact_sdf(X, Y)
    tab.setflags(write=False)
    return (x0, y0, h, tab)


def shape_from_dict(d: dict) -> Shape:
    """Inverse of ``Shape.to_dict``.

    Parameters
    ----------
    d : dict
        ``{"shape": name, ...parameters}`` with ``name`` one of ``circle``,
        ``annulus``, ``plate``, ``naca``, ``union``.

    Returns
    -------
    Shape
        The shape described.

    Raises
    ------
    ValueError
        If ``d["shape"]`` is not one of the names above.

    See Also
    --------
    nhswim.cfd.Shape : Whose ``to_dict`` writes the form read here.
    nhswim.cfd.body_config : Validates a body description with its shape.

    Examples
    --------
    The JSON form goes through a text round trip unchanged:

    >>> import json
    >>> from nhswim.cfd import Plate, shape_from_dict
    >>> p = Plate(length=1.0, thickness=0.1, start=-0.25)
    >>> text = json.dumps(p.to_dict())
    >>> q = shape_from_dict(json.loads(text))
    >>> q == p, round(float(q.sdf(0.25, 1.0)), 12)
    (True, 0.95)
    >>> shape_from_dict({"shape": "square"})
    Traceback (most recent call last):
    ...
    ValueError: shape = 'square' is not one of circle, annulus, plate, naca, union
    """
    kind = d.get("shape")
    args = {k: v for k, v in d.items() if k != "shape"}
    if kind == "circle":
        return Circle(args["radius"], tuple(args.get("centre", (0.0, 0.0))))
    if kind == "annulus":
        return Annulus(args["inner"], args["outer"], tuple(args.get("centre", (0.0, 0.0))))
    if kind == "plate":
        return Plate(**args)
    if kind == "naca":
        return NacaFoil(**args)
    if kind == "union":
        return Union(
            tuple(
                (shape_from_dict(p["part"]), tuple(p["offset"]), p["angle"]) for p in args["parts"]
            )
        )
    raise ValueError(f"shape = {kind!r} is not one of circle, annulus, plate, naca, union")


class Body:
    """A shape placed in the grid frame by a rigid motion: the immersed boundary's contract.

    Parameters
    ----------
    shape : Shape
        The shape in its body frame (origin at the motion's pivot).
    motion : Motion, optional
        Its placement over time (:mod:`nhswim.cfd.immersed.motion`); default fixed at
        the origin.
    name : str
        Label used in force tables (``"body0"``, ...).

    See Also
    --------
    nhswim.cfd.Shape : The shape in the body frame.
    nhswim.cfd.PrescribedMotion, nhswim.cfd.FreeMotion : Its motion.
    nhswim.cfd.ImmersedBoundary : Forces the flow towards the bodies.
    nhswim.cfd.body_from_config : A body from its description.

    Examples
    --------
    A cylinder of radius 0.5 towed along ``x`` at unit speed is centred at
    ``(2, 0)`` at ``t = 2``; the point ``(2, 1)`` is 0.5 outside it, with
    the outward normal ``(0, 1)`` and the rigid velocity ``(1, 0)``:

    >>> from nhswim.cfd import Body, Circle, PrescribedMotion
    >>> body = Body(Circle(0.5), PrescribedMotion(x=lambda t: t), name="cyl")
    >>> round(float(body.sdf(2.0, 3.0, t=2.0)), 9)
    2.5
    >>> d, (nx, ny), (u, v) = body.measure(2.0, 1.0, t=2.0)
    >>> [round(float(q), 6) for q in (d, nx, ny, u, v)]
    [0.5, 0.0, 1.0, 1.0, 0.0]
    >>> [round(b, 9) for b in body.grid_bounds(2.0)]
    [1.5, 2.5, -0.5, 0.5]
    """

    def __init__(self, shape: Shape, motion=None, name: str = "body") -> None:
        from nhswim.cfd.immersed.motion import Motion, PrescribedMotion

        if not isinstance(shape, Shape):
            raise TypeError(f"shape must be a Shape, got {type(shape).__name__}")
        motion = PrescribedMotion() if motion is None else motion
        if not isinstance(motion, Motion):
            raise TypeError(f"motion must be a Motion, got {type(motion).__name__}")
        self.shape, self.motion, self.name = shape, motion, str(name)

    def sdf(self, x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
        """Signed distance of grid-frame points to the surface at time ``t`` (negative inside)."""
        return self.shape.sdf(*self.motion.kinematics(t).to_body(x, y))

    def measure(self, x: np.ndarray, y: np.ndarray, t: float, eps: float = 1e-6):
        """Distance, outward normal and rigid velocity at grid-frame points.

        Returns
        -------
        d : ndarray
            Signed distance.
        n : tuple of ndarray
            Unit outward normal ``(nx, ny)`` (central differences of the
            distance with step ``eps``).
        u : tuple of ndarray
            Rigid-body velocity ``(u, v)`` at the points.
        """
        k = self.motion.kinematics(t)
        xi, eta = k.to_body(x, y)
        d = self.shape.sdf(xi, eta)
        gx = (self.shape.sdf(xi + eps, eta) - self.shape.sdf(xi - eps, eta)) / (2 * eps)
        gy = (self.shape.sdf(xi, eta + eps) - self.shape.sdf(xi, eta - eps)) / (2 * eps)
        norm = np.maximum(np.hypot(gx, gy), 1e-300)
        c, s = math.cos(k.theta), math.sin(k.theta)
        nx, ny = (c * gx - s * gy) / norm, (s * gx + c * gy) / norm
        return d, (nx, ny), k.velocity(x, y)

    def grid_bounds(self, t: float) -> tuple[float, float, float, float]:
        """Grid-frame box ``(x0, x1, y0, y1)`` around the body at ``t``."""
        k = self.motion.kinematics(t)
        b = self.shape.bounds()
        xs, ys = k.to_grid(np.array([b[0], b[1], b[0], b[1]]), np.array([b[2], b[2], b[3], b[3]]))
        return float(xs.min()), float(xs.max()), float(ys.min()), float(ys.max())

    def __repr__(self) -> str:
        return f"Body({self.shape!r}, {type(self.motion).__name__}, name={self.name!r})"

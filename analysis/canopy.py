"""The canopy's geometry as plain functions: the upper half of an ellipsoid
(x/a)² + (y/b)² + (z/c)² = 1 about a centre, its axes along the world's.

Used by the metrics (the surface normal under the pad, the share of the
canopy's area the pad touched) and tested against the analytic surface; the
controller never sees any of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def point_columns(p_W) -> np.ndarray:
    """Points as 3 × N (one point: 3 × 1)."""
    p = np.asarray(p_W, float)
    if p.shape[0] != 3 or p.ndim > 2:
        raise ValueError(f"normals: points as 3 × N, got {p.shape}")
    return p.reshape(3, -1)


def unit_rows(d) -> np.ndarray:
    """The columns of the 3 × N ``d`` normalised, as the rows of N × 3."""
    return (d / np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])).T


@dataclass(frozen=True)
class Canopy:
    """An ellipsoidal shell: centre p_WC (world) and semi-axes (a, b, c)."""

    center_W: np.ndarray
    semi_axes: np.ndarray

    def height(self, x, y):
        """z of the upper surface above (x, y) (world), NaN off the canopy."""
        a, b, c = self.semi_axes
        u = (np.asarray(x) - self.center_W[0]) / a
        v = (np.asarray(y) - self.center_W[1]) / b
        r = 1.0 - u * u - v * v
        return np.where(
            r >= 0.0, self.center_W[2] + c * np.sqrt(np.maximum(r, 0.0)), np.nan
        )

    def normal(self, p_W) -> np.ndarray:
        """The outward unit normal at the surface point nearest above/below
        p's (x, y) — the gradient of the ellipsoid's implicit function there."""
        a, b, c = self.semi_axes
        p = np.asarray(p_W, float)
        z = self.height(p[0], p[1])
        d = np.array([(p[0] - self.center_W[0]) / a**2,
                      (p[1] - self.center_W[1]) / b**2,
                      (z - self.center_W[2]) / c**2])  # fmt: skip
        return d / np.linalg.norm(d)

    def normals(self, p_W) -> np.ndarray:
        """:meth:`normal` at each column of the 3 × N points ``p_W``: N × 3."""
        a, b, c = self.semi_axes
        p = point_columns(p_W)
        z = self.height(p[0], p[1])
        d = np.stack([(p[0] - self.center_W[0]) / a**2,
                      (p[1] - self.center_W[1]) / b**2,
                      (z - self.center_W[2]) / c**2])  # fmt: skip
        return unit_rows(d)

    def slope_deg(self, x, y):
        """The surface's slope over (x, y): the angle of its normal from the
        world's z [deg], from the ellipsoid's gradient (u/a, v/b, w/c)."""
        a, b, c = self.semi_axes
        u = (np.asarray(x) - self.center_W[0]) / a
        v = (np.asarray(y) - self.center_W[1]) / b
        w = np.sqrt(np.maximum(1.0 - u * u - v * v, 0.0))
        g = np.stack([u / a, v / b, w / c])
        return np.degrees(np.arccos(np.clip(g[2] / np.linalg.norm(g, axis=0), -1, 1)))

    def area_grid(self, spacing: float = 0.01):
        """Cell centres (x, y) over the canopy's footprint and the surface
        area of each cell, dA = sqrt(1 + z_x² + z_y²) dx dy (cells whose
        slope exceeds 80° are left out: the jig's edge, not polished)."""
        a, b, _ = self.semi_axes
        xs = np.arange(-a + spacing / 2, a, spacing) + self.center_W[0]
        ys = np.arange(-b + spacing / 2, b, spacing) + self.center_W[1]
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        Z = self.height(X, Y)
        inside = np.isfinite(Z)
        gx, gy = np.gradient(np.where(inside, Z, np.nan), spacing, spacing)
        slope = np.sqrt(1.0 + gx**2 + gy**2)
        keep = inside & np.isfinite(slope) & (slope < 1.0 / np.cos(np.radians(80)))
        return X[keep], Y[keep], slope[keep] * spacing**2

    def coverage(self, points_W, pad_radius: float, spacing: float = 0.01) -> float:
        """The share of the canopy's area under the pad at any of
        ``points_W`` (3 × N, the pad's contact points): the surface within
        ``pad_radius`` of the point, measured in space (:func:`_touched`)."""
        grid = CoverageGrid(self, pad_radius, spacing)
        grid.add(points_W)
        return grid.fraction()

    def coverage_by_slope(self, points_W, pad_radius: float,
                          spacing: float = 0.01) -> dict:  # fmt: skip
        """:meth:`coverage` per band of the surface's slope (the angle of its
        normal from the world's z): {band name: the share of that band's
        area touched, or None where the canopy has none}, bands
        :data:`SLOPE_BANDS` and, cumulative, :data:`SLOPES_UP_TO` (the grid
        stops at 80°, the jig's edge)."""
        grid = CoverageGrid(self, pad_radius, spacing)
        grid.add(points_W)
        return grid.by_slope()


class CoverageGrid:
    """The cells of the canopy's area grid under the pad, marked batch by
    batch of contact points (a run's figures in streaming form): the cells
    a union of batches marks are those the points all at once mark, so that
    :meth:`fraction` and :meth:`by_slope` are :meth:`Canopy.coverage` and
    :meth:`Canopy.coverage_by_slope` of all the points added."""

    def __init__(self, canopy: Canopy, pad_radius: float, spacing: float = 0.01):
        self._canopy, self._r, self._spacing = canopy, pad_radius, spacing
        self._X, self._Y, self._dA = canopy.area_grid(spacing)
        self.touched = np.zeros(self._X.shape, dtype=bool)

    def add(self, points_W) -> None:
        """Marks the cells within the pad's radius of the 3 × N points."""
        self.touched |= _touched(self._canopy, self._X, self._Y, points_W,
                                 self._r, self._spacing)  # fmt: skip

    def fraction(self) -> float:
        dA, touched = self._dA, self.touched
        return float(dA[touched].sum() / dA.sum()) if touched.any() else 0.0

    def by_slope(self) -> dict:
        dA, touched = self._dA, self.touched
        slope_deg = self._canopy.slope_deg(self._X, self._Y)
        out = {}
        for name, low, high in (*SLOPE_BANDS, *SLOPES_UP_TO):
            band = (slope_deg > low) & (slope_deg <= high)
            out[name] = (
                float(dA[band & touched].sum() / dA[band].sum()) if band.any() else None
            )
        return out


def dwell_map(canopy: Canopy, points_W, dt: float, pad_radius: float,
              spacing: float = 0.01):  # fmt: skip
    """How long the pad covered each cell of the canopy's area grid: (X, Y,
    dwell [s]) with dwell = dt × the number of ``points_W`` (the pad's
    contact points, one per sample of period dt) under which the cell lies
    (within ``pad_radius`` in space, as :func:`_touched`). A cell with zero
    dwell was missed."""
    X, Y, _ = canopy.area_grid(spacing)
    Z = canopy.height(X, Y)
    dwell = np.zeros(X.shape)
    points = np.asarray(points_W, float)
    if points.size:
        # one entry per half cell, weighted by the samples in it
        cells, counts = np.unique(np.round(points[:2] / (spacing / 2)).astype(int),
                                  axis=1, return_counts=True)  # fmt: skip
        for (cx, cy), n in zip((cells * (spacing / 2)).T, counts, strict=True):
            dwell[_under_pad(canopy, X, Y, Z, cx, cy, pad_radius**2)] += n * dt
    return X, Y, dwell


class RunningCoverage:
    """:meth:`Canopy.coverage` kept up as the pad goes (a live progress
    line): :meth:`add` marks the cells within ``pad_radius`` of a contact
    point, :attr:`fraction` is the share of the area marked so far; the same
    grid and the same rule, so that at the end it equals the batch figure
    for the same points."""

    def __init__(self, canopy: Canopy, pad_radius: float, spacing: float = 0.01):
        self._canopy = canopy
        self._X, self._Y, self._dA = canopy.area_grid(spacing)
        self._Z = canopy.height(self._X, self._Y)
        self._touched = np.zeros(self._X.shape, dtype=bool)
        self._r2, self._half = pad_radius**2, spacing / 2
        self._seen: set = set()
        self._area = 0.0
        self._total = float(self._dA.sum())

    def add(self, p_W) -> None:
        """The pad in contact at p_W (world; only x, y count)."""
        cell = (int(np.round(p_W[0] / self._half)), int(np.round(p_W[1] / self._half)))
        if cell in self._seen:
            return
        self._seen.add(cell)
        cx, cy = cell[0] * self._half, cell[1] * self._half
        under = _under_pad(self._canopy, self._X, self._Y, self._Z, cx, cy, self._r2)
        new = under & ~self._touched
        self._touched |= new
        self._area += float(self._dA[new].sum())

    @property
    def fraction(self) -> float:
        return self._area / self._total


#: (name, lowest, highest slope [deg]) of the coverage bands.
SLOPE_BANDS = (("le30", -1.0, 30.0), ("30_60", 30.0, 60.0), ("60_75", 60.0, 75.0),
               ("gt75", 75.0, 90.0))  # fmt: skip
#: The same, from flat up to a slope (the whole-canopy job's acceptance
#: reads "coverage of the surface with slope ≤ 60°").
SLOPES_UP_TO = (("le60", -1.0, 60.0), ("le75", -1.0, 75.0))


def _under_pad(canopy, X, Y, Z, cx: float, cy: float, r2: float) -> np.ndarray:
    """The cells (X, Y, Z on the surface) under a pad of radius² ``r2`` in
    contact over (cx, cy): within its radius of the surface point there, in
    space (on a slope α the pad's patch seen from above is r cos α across
    the slope, not r; a point off the surface falls back to x, y)."""
    cz = canopy.height(cx, cy)
    d2 = (X - cx) ** 2 + (Y - cy) ** 2
    if np.isfinite(cz):
        d2 = d2 + (Z - cz) ** 2
    return d2 <= r2


def _touched(canopy, X, Y, points_W, pad_radius: float, spacing: float) -> np.ndarray:
    """The grid cells under the pad at any point of ``points_W``
    (:func:`_under_pad`)."""
    touched = np.zeros(X.shape, dtype=bool)
    points = np.asarray(points_W, float)
    if points.size == 0:
        return touched
    Z = canopy.height(X, Y)
    # Thin the points to one per half cell (they come at the control rate).
    cells = np.unique(np.round(points[:2] / (spacing / 2)).astype(int), axis=1)
    for cx, cy in (cells * (spacing / 2)).T:
        touched |= _under_pad(canopy, X, Y, Z, cx, cy, pad_radius**2)
    return touched

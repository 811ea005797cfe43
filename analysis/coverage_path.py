"""The coverage job's path planner (issue 26, the first piece): rows over a
canopy's footprint, as a polishing cell plans them from the jig drawing,
the outline seen from above being the one thing it knows (the height and
the normal stay unknown: found by contact).

* :func:`footprint_outline`: the outline of a canopy (an ellipsoid or a
  mesh, anything with ``height(x, y)`` NaN off it) as a polygon, found by
  marching out from its centre along rays (the footprint star-shaped about
  its centre, as a canopy's is);
* :func:`plan_rows`: rows along x over the outline shrunk by a margin,
  at most ``2 r (1 − overlap)`` apart so that the pad's swaths (radius r)
  overlap by at least ``overlap`` of their width, each long enough to put
  the pad over its band of the region;
* :func:`assign_rows`: each row to the base line (a y the base drives
  along, outside the jig) that reaches it, none where neither does;
* :func:`serpentine`: the rows of one side as one back-and-forth path.

Not yet a job: the trajectory that follows these rows (lift-offs, the base
driving around the jig) is still to be built on them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Row", "assign_rows", "footprint_outline", "plan_rows", "serpentine"]


@dataclass(frozen=True)
class Row:
    """One pass of the pad along x at ``y``, from ``x_start`` to ``x_end``."""

    y: float
    x_start: float
    x_end: float


def footprint_outline(canopy, rays: int = 360, step: float = 0.002) -> np.ndarray:
    """(rays × 2) points of the canopy's outline seen from above: along each
    ray from the footprint's centre, the last point where the canopy has a
    height (``step`` apart). Computed once per canopy and (rays, step):
    kept on the canopy (a frozen dataclass; the run's figures ask for it
    every simulated second), a copy returned."""
    kept = canopy.__dict__.get("_footprint_outlines")
    if kept is None:
        kept = {}
        object.__setattr__(canopy, "_footprint_outlines", kept)
    key = (int(rays), float(step))
    if key not in kept:
        kept[key] = _footprint_outline(canopy, *key)
    return kept[key].copy()


def _footprint_outline(canopy, rays: int, step: float) -> np.ndarray:
    cx, cy = canopy.center_W[:2]
    reach = float(np.hypot(*canopy.semi_axes[:2])) + step
    r = np.arange(0.0, reach, step)
    out = np.empty((rays, 2))
    for k, angle in enumerate(np.linspace(0, 2 * np.pi, rays, endpoint=False)):
        x, y = cx + r * np.cos(angle), cy + r * np.sin(angle)
        inside = np.isfinite(canopy.height(x, y))
        last = int(np.argmin(inside)) - 1 if not inside.all() else r.size - 1
        last = max(last, 0)
        out[k] = x[last], y[last]
    return out


def _inside(outline: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Whether each point is inside the polygon."""
    from matplotlib.path import Path

    return Path(outline).contains_points(points)


def _distance_to_outline(outline: np.ndarray, points: np.ndarray,
                         resolution: float) -> np.ndarray:  # fmt: skip
    """Each point's distance to the polygon's edges, to ``resolution``: to
    the nearest of the edges' points sampled that finely (a k-d tree)."""
    from scipy.spatial import cKDTree

    a, b = outline, np.roll(outline, -1, axis=0)
    samples = []
    for p, q in zip(a, b, strict=True):
        n = max(int(np.ceil(np.linalg.norm(q - p) / resolution)), 1)
        samples.append(p + np.linspace(0.0, 1.0, n, endpoint=False)[:, None] * (q - p))
    distance, _ = cKDTree(np.vstack(samples)).query(points)
    return distance


def plan_rows(outline, pad_radius: float, overlap: float = 0.2,
              margin: float | None = None,
              grid: float = 0.005) -> list[Row]:  # fmt: skip
    """Rows along x, at most ``s = 2 r (1 − overlap)`` apart, that put the
    pad over every point of the outline shrunk by ``margin`` (default the
    pad's radius r: the pad's edge then reaches the outline). The region is
    sampled on a ``grid``; each row covers the band of it within s/2 of its
    y, running to the band's furthest points (so that a row's end lies at
    least r − s/2 inside the outline); rows run alternately forwards and
    backwards."""
    if not 0.0 <= overlap < 1.0:
        raise ValueError(f"overlap must be in [0, 1), got {overlap}")
    if pad_radius <= 0:
        raise ValueError(f"pad_radius must be > 0, got {pad_radius}")
    margin = pad_radius if margin is None else margin
    outline = np.asarray(outline, dtype=float)
    low, high = outline.min(axis=0), outline.max(axis=0)
    xs = np.arange(low[0], high[0] + grid, grid)
    X, Y = np.meshgrid(xs, np.arange(low[1], high[1] + grid, grid), indexing="ij")
    points = np.stack([X.ravel(), Y.ravel()], axis=1)
    points = points[_inside(outline, points)]
    region = points[_distance_to_outline(outline, points, grid / 4) >= margin]
    if not len(region):
        return []
    spacing = 2 * pad_radius * (1 - overlap)
    y_low, y_high = region[:, 1].min(), region[:, 1].max()
    count = max(int(np.ceil((y_high - y_low) / spacing - 1e-9)), 1)
    half = (y_high - y_low) / count / 2  # the bands tile [y_low, y_high]
    rows = []
    for k in range(count):
        y = y_low + (2 * k + 1) * half
        band = region[np.abs(region[:, 1] - y) <= half + 1e-12]
        if not len(band):
            continue
        x0, x1 = float(band[:, 0].min()), float(band[:, 0].max())
        forward = len(rows) % 2 == 0
        rows.append(Row(float(y), *(x0, x1) if forward else (x1, x0)))
    return rows


def assign_rows(rows, base_lines, reach: float) -> tuple[list[list[Row]], list[Row]]:
    """(rows per base line, rows no base line reaches): each row to the
    nearest base line (a y the base drives along) within ``reach`` (the
    arm's horizontal reach from the base's line, less what the tool's tilt
    needs)."""
    sides: list[list[Row]] = [[] for _ in base_lines]
    unreachable = []
    for row in rows:
        distance = [abs(row.y - y) for y in base_lines]
        k = int(np.argmin(distance))
        if distance[k] <= reach:
            sides[k].append(row)
        else:
            unreachable.append(row)
    return sides, unreachable


def serpentine(rows) -> np.ndarray:
    """(2 n × 2) waypoints: each row's start and end in turn, the rows in
    order of their distance from the first (the path runs back and forth,
    stepping across between rows)."""
    if not rows:
        return np.zeros((0, 2))
    ordered = sorted(rows, key=lambda row: abs(row.y - rows[0].y))
    points = []
    for k, row in enumerate(ordered):
        a, b = sorted((row.x_start, row.x_end))
        if k % 2:
            a, b = b, a
        points += [(a, row.y), (b, row.y)]
    return np.asarray(points)

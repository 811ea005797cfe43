"""The coverage planner (analysis/coverage_path.py): the rows cover the
footprint with the stated overlap, and no row is given to a base line that
cannot reach it."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from opspace.analysis.canopy import Canopy
from opspace.analysis.coverage_path import (
    assign_rows,
    footprint_outline,
    plan_rows,
    serpentine,
)

CANOPY = Canopy(np.array([0.3, 1.0, 0.5]), np.array([1.2, 0.45, 0.35]))


def _distance_to_rows(points, rows):
    """The horizontal distance from each point to the nearest row segment."""
    best = np.full(len(points), np.inf)
    for row in rows:
        a, b = sorted((row.x_start, row.x_end))
        dx = np.maximum(np.maximum(a - points[:, 0], points[:, 0] - b), 0.0)
        best = np.minimum(best, np.hypot(dx, points[:, 1] - row.y))
    return best


def test_the_outline_is_the_ellipses():
    outline = footprint_outline(CANOPY, step=0.001)
    u = (outline[:, 0] - 0.3) / 1.2
    v = (outline[:, 1] - 1.0) / 0.45
    # on the rim to the marching step (1 mm), inside it
    np.testing.assert_allclose(np.hypot(u, v), 1.0, atol=0.001 / 0.45 + 1e-9)
    assert (np.hypot(u, v) <= 1.0).all()


@pytest.mark.parametrize("overlap", [0.0, 0.2, 0.5])
def test_the_rows_cover_the_footprint_with_the_stated_overlap(overlap):
    r = 0.045
    rows = plan_rows(footprint_outline(CANOPY), r, overlap)
    ys = np.array([row.y for row in rows])
    spacing = np.diff(ys)
    # swaths 2r wide overlapping by at least `overlap` of their width
    assert spacing.max() <= 2 * r * (1 - overlap) + 1e-9
    assert np.all(2 * r - spacing >= overlap * 2 * r - 1e-9)
    # every point of the footprint shrunk by the pad's radius (where the
    # pad's centre may go) is under the pad somewhere along the rows
    rng = np.random.default_rng(2)
    u, v = rng.uniform(-1, 1, (2, 10000))
    keep = u**2 + v**2 < 1
    points = np.stack([0.3 + 1.2 * u[keep], 1.0 + 0.45 * v[keep]], 1)
    angle = np.linspace(0, 2 * np.pi, 20000, endpoint=False)  # 0.4 mm apart
    rim = np.stack([0.3 + 1.2 * np.cos(angle), 1.0 + 0.45 * np.sin(angle)], 1)
    to_rim, _ = cKDTree(rim).query(points)
    points = points[to_rim >= r]  # the ellipse's points a pad's radius in
    # (the planner samples the region on a 5 mm grid: the region's edge is
    # known to a grid step)
    assert _distance_to_rows(points, rows).max() <= r + 0.005
    # and the pad's centre stays inside the outline (a row's end at least
    # r - s/2 = r overlap inside it)
    for row in rows:
        for x in (row.x_start, row.x_end):
            assert ((x - 0.3) / 1.2) ** 2 + ((row.y - 1.0) / 0.45) ** 2 < 1.0


def test_rows_are_only_given_to_a_base_line_that_reaches_them():
    rows = plan_rows(footprint_outline(CANOPY), 0.045, 0.2)
    near, far, reach = 1.0 - 0.75, 1.0 + 0.75, 0.8  # the base 0.3 m off the rim
    (near_rows, far_rows), unreachable = assign_rows(rows, [near, far], reach)
    assert all(abs(row.y - near) <= reach for row in near_rows)
    assert all(abs(row.y - far) <= reach for row in far_rows)
    assert all(min(abs(row.y - near), abs(row.y - far)) > reach for row in unreachable)
    assert len(near_rows) + len(far_rows) + len(unreachable) == len(rows)
    assert near_rows and far_rows and not unreachable  # both sides cover it
    # one side alone cannot: its far rows are out of reach
    (only,), left = assign_rows(rows, [near], reach)
    assert left and all(abs(row.y - near) > reach for row in left)


def test_the_serpentine_runs_back_and_forth():
    rows = plan_rows(footprint_outline(CANOPY), 0.045, 0.2)
    path = serpentine(rows)
    assert path.shape == (2 * len(rows), 2)
    runs = np.sign(path[1::2, 0] - path[::2, 0])
    assert np.all(runs[1:] == -runs[:-1])  # alternate directions
    np.testing.assert_array_equal(path[1::2, 1], path[::2, 1])  # rows along x


def test_bad_arguments():
    with pytest.raises(ValueError, match="overlap"):
        plan_rows(footprint_outline(CANOPY), 0.045, 1.0)
    with pytest.raises(ValueError, match="pad_radius"):
        plan_rows(footprint_outline(CANOPY), 0.0)


def test_the_outline_kept_on_the_canopy_is_the_one_computed_afresh():
    """footprint_outline keeps each (rays, step) outline on the canopy: the
    same points as computing it anew, per key, and the caller's copy can be
    written to without touching what is kept."""
    from opspace.analysis.coverage_path import _footprint_outline

    canopy = Canopy(CANOPY.center_W.copy(), CANOPY.semi_axes.copy())
    first = footprint_outline(canopy)
    first[:] = 0.0
    np.testing.assert_array_equal(footprint_outline(canopy),
                                  _footprint_outline(canopy, 360, 0.002))  # fmt: skip
    np.testing.assert_array_equal(footprint_outline(canopy, 90, 0.004),
                                  _footprint_outline(canopy, 90, 0.004))  # fmt: skip
    assert footprint_outline(canopy, 90, 0.004).shape == (90, 2)

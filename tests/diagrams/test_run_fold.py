"""The folded figures (diagrams/run_fold.py) against the batch reduction
(run_metrics.reduce_figures) of the same columns whole: every figure to
1e-12, in the same order, whatever the lengths of the pieces folded.

The columns are made up to cross every mask's corner: an approach with the
reference at zero, a step before the first contact, steps, a ramp up, a
planned lift-off's ramp down to zero (the walk-back) and one below zero, a
re-landing, a pressing run that never lands, contact lost while settled,
NaN references, non-finite angles and determinants, a path off the canopy.
"""

import numpy as np
import pytest

from opspace.diagrams.run_fold import FoldedFigures
from opspace.diagrams.run_metrics import coverage_grid, reduce_figures
from opspace.diagrams.scenario import load_scenario
from opspace.diagrams.station import make_station

#: (from [s], to [s], force from, force to): the reference's normal force,
#: linear in between (a step where one piece starts away from the last's end).
PROFILE = [
    (0.0, 2.0, 0.0, 0.0),
    (2.0, 9.0, 10.0, 10.0),
    (9.0, 11.0, 10.0, 15.0),
    (11.0, 13.0, 15.0, 15.0),
    (13.0, 15.0, 12.0, 12.0),
    (15.0, 17.0, 15.0, 0.0),
    (17.0, 19.0, 0.0, 0.0),
    (19.0, 25.0, 10.0, 10.0),
    (25.0, 26.0, 10.0, -1.0),
    (26.0, 27.0, 0.0, 0.0),
    (27.0, 30.0, 8.0, 8.0),
    (30.0, 40.0, 10.0, 10.0),
]
#: When the pad touches: it leaves before the ramp down ends, does not land
#: in the 27-30 s run; (lost) a dropout while settled.
TOUCHING = [(2.2, 16.5), (19.3, 25.5), (30.4, 40.0)]
DROPOUT = (7.0, 7.05)


def _columns(scenario, dt, rng, lost):
    t = np.arange(dt, 40.0, dt)
    n = t.size
    Fz = np.zeros(n)
    for a, b, f0, f1 in PROFILE:
        inside = (t >= a) & (t < b)
        Fz[inside] = f0 + (f1 - f0) * (t[inside] - a) / (b - a)
    F = np.zeros((6, n))
    F[2] = Fz
    F[:, rng.random(n) < 0.001] = np.nan  # a reference that read NaN
    touching = np.zeros(n, dtype=bool)
    for a, b in TOUCHING:
        touching |= (t >= a) & (t < b)
    if lost:
        touching &= ~((t >= DROPOUT[0]) & (t < DROPOUT[1]))
    f = 0.1 * rng.standard_normal((6, n))
    f[2] = np.where(touching, np.nan_to_num(Fz) + 1.5 * rng.standard_normal(n), 0.05)
    f[:2] *= 0.1
    in_contact = np.linalg.norm(f[:3], axis=0) > scenario.metrics.contact_threshold
    norm_p = np.abs(rng.standard_normal(n)) * 1e-3
    norm_o = np.abs(rng.standard_normal(n)) * 1e-2
    bad = ~np.isfinite(F).all(axis=0)
    norm_p[bad] = norm_o[bad] = np.nan
    angle = rng.random(n) * 5.0
    angle[rng.random(n) < 0.01] = np.nan
    det = rng.standard_normal(n)
    det[np.arange(n) % 10 != 0] = np.nan
    columns = {
        "t": t,
        "norm_p": norm_p,
        "norm_o": norm_o,
        "v_max": rng.random(n),
        "finite": rng.random(n) > 1e-4,
        "F_desired": F,
        "f_true_T": f,
        "f_meas_T": f + 0.2 * rng.standard_normal((6, n)),
        "in_contact": in_contact,
        "angle": angle,
        "det_J_arm": det,
    }
    if scenario.base is None:
        far = 0.5 + rng.random(n)
        far[bad] = np.nan
        columns["far"] = far
    else:
        columns["d"] = np.abs(rng.standard_normal(n)) * 1e-3
        columns["off"] = (t > 33.0) & (t < 33.5)
    return columns


#: The torque figures (the runner's, not folded here).
TORQUE = {"torque_max_Nm": 1.0, "torque_jump_max_Nm": 0.5, "torque_jump_p99_Nm": 0.1}


def _batch(scenario, station, columns, grid):
    """The batch reduction of the whole columns."""
    return reduce_figures(scenario, station, columns, grid, TORQUE, (0.0, 0.0),
                          lambda: [])  # fmt: skip


def _piece(columns, a, b):
    return {k: v[..., a:b] for k, v in columns.items()}


def _joined(x, y):
    return {k: np.concatenate([x[k], y[k]], axis=-1) for k in y} if x else y


def _same(folded, batch):
    assert list(folded) == list(batch)
    for key, value in batch.items():
        if isinstance(value, float):
            assert folded[key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
        else:
            assert folded[key] == value, key


@pytest.fixture(scope="module")
def stations():
    out = {}
    for name in ("canopy_polishing", "force_steps_fixed_base"):
        scenario = load_scenario(name)
        out[name] = (scenario, make_station(scenario))
    return out


@pytest.mark.parametrize(
    "name, dt", [("canopy_polishing", 0.005), ("force_steps_fixed_base", 0.002)]
)
@pytest.mark.parametrize("lost", [False, True])
@pytest.mark.parametrize("seed", [0, 1])
def test_folded_pieces_give_the_batch_figures(stations, name, dt, lost, seed):
    scenario, station = stations[name]
    rng = np.random.default_rng(seed)
    columns = _columns(scenario, dt, rng, lost)
    n = columns["t"].size
    grid = coverage_grid(station)
    if grid is not None:  # (the same grid to both: its own fold is its add)
        grid.add(station.X_WT0.translation()[:, None] + 0.01 * rng.random((3, 50)))
    batch = _batch(scenario, station, columns, grid)
    cuts = np.cumsum(rng.integers(1, 900, size=n))
    cuts = np.r_[0, cuts[cuts < n], n]
    fold, kept, pieces = FoldedFigures(scenario, station), {}, 0
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        kept = _joined(kept, _piece(columns, a, b))
        pieces += 1
        if pieces % (1 + seed) == 0:  # (every piece, or every other)
            kept = fold.fold(kept)
            # (what is kept: at most a ramp down, the longest 2 s)
            assert kept["t"].size <= 2.0 / dt + 2
    kept = fold.fold(kept, final=True)
    assert fold.n == n
    folded = fold.figures(grid, TORQUE, (0.0, 0.0), lambda: [], kept)
    _same(folded, batch)
    # the made-up run crossed what it is meant to
    assert batch["contact_lost"] is True  # (the missed landing, at least)
    assert batch["force_step_count"] >= 3


def test_the_dropout_alone_loses_contact_and_the_walk_back_counts(stations):
    """Without the run that never lands, contact is lost only with the
    dropout; the fold says so as the batch does."""
    scenario, station = stations["force_steps_fixed_base"]
    for lost in (False, True):
        rng = np.random.default_rng(5)
        columns = _columns(scenario, 0.002, rng, lost)
        t = columns["t"]
        late = (t >= 27.0) & (t < 30.4)  # that run touches down too, and stays
        columns["f_true_T"][2, late] = 8.0
        columns["in_contact"] |= late
        batch = _batch(scenario, station, columns, None)
        assert batch["contact_lost"] is lost
        fold = FoldedFigures(scenario, station)
        kept = {}
        for a in range(0, t.size, 777):
            kept = fold.fold(_joined(kept, _piece(columns, a, a + 777)))
        kept = fold.fold(kept, final=True)
        _same(fold.figures(None, TORQUE, (0.0, 0.0), lambda: [], kept), batch)

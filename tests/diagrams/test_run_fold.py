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
    # joint speeds over their limits in some samples (two the same largest;
    # with ``lost`` a non-finite one too, which batch's max keeps)
    ratio = 1.3 * rng.random(n)
    ratio[[n // 3, 2 * n // 3]] = 1.31
    if lost:
        ratio[n // 2] = np.nan
    columns = {
        "t": t,
        "norm_p": norm_p,
        "norm_o": norm_o,
        "v_max": rng.random(n),
        "v_ratio": ratio,
        "v_ratio_at": rng.integers(0, 9 if scenario.base else 6, n),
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
            nan_ok = key == "joint_speed_limit_ratio_max"  # (NaN in a state)
            assert folded[key] == pytest.approx(
                value, rel=1e-12, abs=1e-15, nan_ok=nan_ok
            ), key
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


def _fold_once(scenario, station, columns, at, grid=None):
    """The figures of ``columns`` folded once after sample ``at``, then the
    rest."""
    fold = FoldedFigures(scenario, station)
    kept = fold.fold(_piece(columns, 0, at))
    kept = fold.fold(_joined(kept, _piece(columns, at, columns["t"].size)), True)
    return fold.figures(grid, TORQUE, (0.0, 0.0), lambda: [], kept)


def _made(scenario, t, F, f):
    n = t.size
    columns = {"t": t, "norm_p": np.full(n, 1e-3), "norm_o": np.full(n, 1e-2),
               "v_max": np.ones(n), "v_ratio": np.full(n, 0.2),
               "v_ratio_at": np.zeros(n, int), "finite": np.ones(n, bool),
               "F_desired": F, "f_true_T": f, "f_meas_T": f,
               "in_contact": np.linalg.norm(f[:3], axis=0)
               > scenario.metrics.contact_threshold, "angle": np.ones(n),
               "det_J_arm": np.ones(n)}  # fmt: skip
    if scenario.base is None:
        columns["far"] = np.full(n, 0.5)
    else:
        columns["d"], columns["off"] = np.full(n, 1e-3), np.zeros(n, bool)
    return columns


@pytest.mark.parametrize("name", ["force_steps_fixed_base", "canopy_polishing"])
def test_a_fold_just_before_the_first_contact_on_a_falling_reference(stations, name):
    """(Found by an independent review.) The approach folded, the first
    contact the next piece's first sample, the reference falling into it
    and on to zero: the walk-back takes the first contact out of pressing,
    so the approach ended without a landing (contact lost), as the batch
    says."""
    scenario, station = stations[name]
    Fz = np.r_[10.0, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0, np.full(40, 8.0)]
    on = np.r_[np.zeros(5, bool), np.ones(3, bool), np.zeros(3, bool),
               np.ones(40, bool)]  # fmt: skip
    t = 0.1 * np.arange(1, Fz.size + 1)
    F, f = np.zeros((6, t.size)), np.zeros((6, t.size))
    F[2], f[2] = Fz, np.where(on, Fz + 0.1, 0.0)
    columns = _made(scenario, t, F, f)
    grid = coverage_grid(station)
    batch = _batch(scenario, station, columns, grid)
    assert batch["contact_lost"] is True
    _same(_fold_once(scenario, station, columns, 5, grid), batch)


def test_two_force_rows_fold_where_neither_falls(stations):
    """(Found by an independent review.) Two force rows: a fold where one
    row is level and the other still ramping down to zero would keep a
    sample the walk-back takes out (a one-sample pressing run without
    contact: contact lost, where the batch says not)."""
    base, station = stations["force_steps_fixed_base"]
    from opspace.diagrams.scenario import apply_overrides

    scenario = apply_overrides(base, "controller: {motion_axes: [1, 0, 0, 1, 1, 1]}",
                               "test")  # fmt: skip
    Fy = np.r_[np.zeros(16), -1.0, -2, -3, -4, np.full(10, -4.0)]
    Fz = np.r_[np.full(10, 8.0), 7, 6, 5, 4, 3, 2, 1, 0, 0, 0, np.full(10, 8.0)]
    on = np.r_[np.ones(10, bool), np.zeros(12, bool), np.ones(8, bool)]
    t = 0.1 * np.arange(1, Fz.size + 1)
    F, f = np.zeros((6, t.size)), np.zeros((6, t.size))
    F[1], F[2] = Fy, Fz
    f[1], f[2] = np.where(on, Fy, 0.0), np.where(on, Fz, 0.0)
    columns = _made(scenario, t, F, f)
    batch = _batch(scenario, station, columns, None)
    assert batch["contact_lost"] is False
    for at in range(1, t.size):
        _same(_fold_once(scenario, station, columns, at), batch)

"""The whole-canopy job's plan (analysis/coverage_job.py): its references
are smooth and consistent (finite differences), the base keeps to its
lines and clear of the canopy, the turn takes it to the far line round the
nearer end, and the clearance figure against hand-computed cases."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from opspace.analysis.canopy import Canopy
from opspace.analysis.coverage_base import base_clearance, base_lines
from opspace.analysis.coverage_job import JobSettings, plan_job, ramp_profile

CANOPY = Canopy(np.array([0.75, 1.07, 0.92]), np.array([1.2, 0.45, 0.35]))
X_WT0 = RigidTransform([-0.15, 0.87, 1.12])
BASE0 = np.array([0.0, 0.0, np.pi / 2])


@pytest.fixture(scope="module")
def job():
    # few rows (spaced for a flat surface, the outline shrunk by 0.25 m)
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1)  # fmt: skip
    return plan_job(CANOPY, X_WT0, BASE0, settings)


def test_ramp_profile_is_rest_to_rest_and_its_derivatives_are_its_own():
    length, duration, ramp = 1.3, 15.0, 1.0
    t = np.linspace(-0.5, duration + 0.5, 40001)
    s, ds, dds = np.array([ramp_profile(x, length, duration, ramp) for x in t]).T
    assert s[0] == 0 and s[-1] == pytest.approx(length, abs=1e-12)
    assert ds[0] == ds[-1] == 0 and np.all(np.diff(s) >= -1e-15)
    h = t[1] - t[0]
    assert np.max(np.abs(np.gradient(s, h) - ds)) < 1e-4
    assert np.max(np.abs(np.gradient(ds, h) - dds)) < 1e-3
    # the cruise speed: length / (duration − ramp)
    assert ds.max() == pytest.approx(length / (duration - ramp), rel=1e-9)


def test_references_are_continuous_and_differentiate_to_their_rates(job):
    t = np.arange(0.0, job.end_time + 1.0, 0.004)
    samples = [job.evaluate(x) for x in t]
    p = np.array([s.X_WT.translation() for s in samples])
    v = np.array([s.V_WT_W for s in samples])
    base = np.array([job.base_target(x)[0] for x in t])
    rate = np.array([job.base_target(x)[1] for x in t])
    h = t[1] - t[0]
    assert np.max(np.abs(np.gradient(p[:, :2], h, axis=0) - v[:, :2])) < 2e-4
    assert np.max(np.abs(np.gradient(base, h, axis=0) - rate)) < 1e-3
    assert np.max(np.abs(np.diff(p, axis=0))) <= 0.1 * h * 1.01  # ≤ the speed
    assert np.all(p[:, 2] == X_WT0.translation()[2])  # planar: height unknown


def test_base_keeps_to_its_side_on_rows_and_turns_to_the_far_line(job):
    near, far = job.base_lines
    assert near < CANOPY.center_W[1] - 0.45 - 0.315  # outside, its side
    assert far > CANOPY.center_W[1] + 0.45 + 0.315
    turns = [s for s in job.segments if s.kind == "turn"]
    assert len(turns) == 1
    turn = turns[0]
    for s in job.segments:
        if s.kind == "row":
            line = near if s.start < turn.start else far
            # on its line, or back from it to keep the preferred reach
            distance = max(0.9, abs(s.pad_to[1] - line))
            assert abs(s.pad_to[1] - s.base_to[1]) == pytest.approx(distance)
            assert (
                abs(s.base_to[1] - CANOPY.center_W[1])
                >= abs(line - CANOPY.center_W[1]) - 1e-12
            )
            assert s.base_from[1] == pytest.approx(s.base_to[1])
            # the base's x follows the pad's
            assert s.base_to[0] - s.base_from[0] == pytest.approx(
                s.pad_to[0] - s.pad_from[0]
            )
    # to the far line, or back from it by the preferred reach
    reach = max(0.9, abs(far - turn.pad_from[1]))
    assert turn.base_to[1] - turn.pad_from[1] == pytest.approx(reach)
    assert abs(turn.turn) == pytest.approx(np.pi)
    # the pad still through the turn; its heading turns with the base
    mid = turn.start + turn.duration / 2
    assert np.allclose(job.evaluate(mid).X_WT.translation()[:2], turn.pad_from)
    end = job.evaluate(turn.end + 1e-6).X_WT.rotation().matrix()
    assert np.allclose(end[:2, :2], -np.eye(2), atol=1e-6)


def test_planned_base_path_clears_the_canopy_and_its_jig(job):
    t = np.arange(0.0, job.end_time, 0.05)
    xy = np.array([job.base_target(x)[0][:2] for x in t]).T
    jig, outline = base_clearance(xy, 0.315, CANOPY, CANOPY.center_W[:2],
                                  [1.44, 0.54])  # fmt: skip
    assert jig.min() > 0.0 and outline.min() > 0.0


def test_every_row_is_polished_once(job):
    rows = [s for s in job.segments if s.kind == "row"]
    planned = sorted(r.y for r in job.rows_near + job.rows_far)
    # each row's y once (the far side's first twice where the turn left
    # the pad inside it: to its end, then whole)
    assert sorted(set(np.round([s.pad_to[1] for s in rows], 12))) == pytest.approx(
        planned
    )
    assert len(rows) - len(planned) in (0, 1)


def test_base_clearance_hand_computed():
    circle = Canopy(np.array([0.0, 0.0, 0.0]), np.array([1.0, 1.0, 0.5]))
    xy = np.array([[3.0, 0.0, 0.0, 1.2], [0.0, 0.0, -2.0, 0.0]])
    jig, outline = base_clearance(xy, 0.3, circle, [0.0, 0.0], [1.0, 0.6])
    # to the box (half 0.5 × 0.3): 2.5 − 0.3; inside: −(0.3) − 0.3; 1.7 − 0.3;
    # 0.7 − 0.3
    assert jig == pytest.approx([2.2, -0.6, 1.4, 0.4], abs=1e-9)
    # to the unit circle (its outline a 360-gon, 2 mm steps): 2 − 0.3,
    # inside 1 deep, 1 − 0.3, 0.2 − 0.3
    assert outline == pytest.approx([1.7, -1.3, 0.7, -0.1], abs=3e-3)


def test_no_rows_and_out_of_reach_are_errors_naming_the_setting():
    with pytest.raises(ValueError, match="margin"):
        plan_job(CANOPY, X_WT0, BASE0, JobSettings(margin=0.5))
    with pytest.raises(ValueError, match="coverage.reach"):
        plan_job(CANOPY, X_WT0, BASE0, JobSettings(reach=0.5))


def test_path_done_runs_from_none_to_all_with_the_pad(job):
    t = np.linspace(0.0, job.end_time + 1.0, 3000)
    done = np.array([job.path_done(x) for x in t])
    assert done[0] == 0.0 and done[-1] == pytest.approx(1.0)
    assert np.all(np.diff(done) >= -1e-12)
    # half the path: where the pad has gone half the planned length
    p = np.array([job.evaluate(x).X_WT.translation()[:2] for x in t])
    walked = np.concatenate(
        [[0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]
    )
    k = int(np.argmin(np.abs(done - 0.5)))
    assert walked[k] / job.path_length == pytest.approx(0.5, abs=0.01)


def test_retares_lift_off_tare_in_free_air_and_land_with_the_pad_still():
    from opspace.systems.force_reference import ForceReference

    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, retare_interval=30.0)  # fmt: skip
    job = plan_job(CANOPY, X_WT0, BASE0, settings)
    assert len(job.retares) >= 2
    landing = [
        (0.0, [0.0] * 6),
        (0.6, [0, 0, 1.0, 0, 0, 0]),
        (2.5, [0, 0, 10.0, 0, 0, 0]),
    ]
    steps = job.force_steps(landing)
    assert [t for t, _ in steps] == sorted(t for t, _ in steps)
    force = ForceReference(steps, job.force_ramp_time)
    for (start, duration), t_r in zip(job.tare_windows(), job.retares, strict=True):
        segment, _ = job.segment_at(t_r + 1e-6)
        assert segment.kind == "retare"
        # the pad and the base still through it
        a, b = job.evaluate(t_r), job.evaluate(segment.end - 1e-6)
        assert np.allclose(a.X_WT.translation(), b.X_WT.translation())
        assert np.allclose(job.base_target(t_r)[0], job.base_target(segment.end)[0])
        # lifting before the window, zero in it, pressing again at its end
        assert force.value_at(t_r + job.force_ramp_time)[2] == -settings.lift_force
        ticks = np.arange(start, start + duration, job.period)
        assert all(np.all(force.value_at(t) == 0) for t in ticks)
        assert start + duration < segment.end
        assert force.value_at(segment.end)[2] == 10.0


def test_from_the_high_y_side_the_turn_goes_round_the_end_too():
    """The base starting on the canopy's other side (its high-y line): the
    plan mirrors, and the base's planned path stays clear of the outline
    through the turn (a turn chosen from the end alone went across it)."""
    X_high = RigidTransform([-0.15, 1.27, 1.12])
    base_high = np.array([0.0, 2.14, -np.pi / 2])
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1)  # fmt: skip
    job = plan_job(CANOPY, X_high, base_high, settings)
    assert job.base_lines[0] > job.base_lines[1]  # its near line the high one
    t = np.arange(0.0, job.end_time, 0.05)
    xy = np.array([job.base_target(x)[0][:2] for x in t]).T
    _, outline = base_clearance(xy, 0.315, CANOPY, CANOPY.center_W[:2], [1.44, 0.54])
    assert outline.min() > 0.0


def test_the_far_sides_first_row_is_polished_whole(job):
    """Where the turn leaves the pad inside the far side's first row, the
    pad goes to that row's end first and then along the whole row."""
    turn = next(k for k, s in enumerate(job.segments) if s.kind == "turn")
    first = job.rows_far[0]
    xs = [s.pad_to[0] for s in job.segments[turn + 1 : turn + 3]]
    assert sorted(xs) == pytest.approx(sorted((first.x_start, first.x_end)))


def test_ridge_reach_brings_the_base_in_for_the_middle_rows_only():
    # rows over the whole width (spaced for a flat surface): the base's
    # distance from each row is preferred_reach blended to ridge_reach by
    # the square of the row's nearness to the outline's middle, never
    # nearer than its line
    settings = JobSettings(margin=0.06, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, preferred_reach=0.95,
                           ridge_reach=0.75)  # fmt: skip
    plain = plan_job(CANOPY, X_WT0, BASE0, JobSettings(**{
        **settings.__dict__, "ridge_reach": 0.0}))  # fmt: skip
    blended = plan_job(CANOPY, X_WT0, BASE0, settings)
    y_mid, half = CANOPY.center_W[1], 0.45
    checked = 0
    for a, b in zip(plain.segments, blended.segments, strict=True):
        if a.kind != "row" or b.kind != "row":
            continue
        line = min(blended.base_lines, key=lambda y: abs(y - b.base_to[1]))
        w = max(0.0, 1 - abs(b.pad_to[1] - y_mid) / half) ** 2
        expected = max(0.95 - 0.2 * w, abs(b.pad_to[1] - line))
        assert abs(b.pad_to[1] - b.base_to[1]) == pytest.approx(expected)
        assert abs(a.pad_to[1] - a.base_to[1]) == pytest.approx(
            max(0.95, abs(a.pad_to[1] - line)))  # fmt: skip
        checked += 1
    assert checked >= 10
    # the middle row's base on its line; the rim's nearly where it was
    rows = [s for s in blended.segments if s.kind == "row"]
    middle = min(rows, key=lambda s: abs(s.pad_to[1] - y_mid))
    assert min(abs(middle.base_to[1] - y) for y in blended.base_lines) < 1e-9
    rim = min(rows, key=lambda s: abs(s.pad_to[1] - blended.base_lines[0]))
    assert abs(rim.pad_to[1] - rim.base_to[1]) > 0.93


def test_under_the_rim_lines_keep_chassis_off_the_jig_and_pedestal_off_the_outline():
    from opspace.analysis.coverage_path import footprint_outline

    outline = footprint_outline(CANOPY)
    y_low, y_high = outline[:, 1].min(), outline[:, 1].max()
    assert y_low == pytest.approx(1.07 - 0.45, abs=1e-3)
    s = JobSettings(base_clearance=0.06)
    assert base_lines(outline, s) == pytest.approx((y_low - 0.375, y_high + 0.375))
    under = JobSettings(base_clearance=0.06, under_rim=True, pedestal_radius=0.11)
    # the default canopy's jig (0.54 m wide): the chassis's clearance to it
    # binds (1.07 - 0.27 - 0.315 - 0.06), not the pedestal's to the outline
    jig = (np.array([0.75, 1.07]), np.array([1.44, 0.54]), 0.92)
    assert base_lines(outline, under, jig) == pytest.approx((0.425, 1.715))
    # a narrow jig: the pedestal's clearance to the outline binds
    narrow = (np.array([0.75, 1.07]), np.array([1.44, 0.2]), 0.92)
    assert base_lines(outline, under, narrow) == pytest.approx(
        (y_low - 0.17, y_high + 0.17))  # fmt: skip
    # the planned base path keeps both clear
    job = plan_job(CANOPY, X_WT0, BASE0, JobSettings(
        margin=0.25, steepest_slope_deg=0.0, overlap=0.0, speed=0.1,
        under_rim=True, preferred_reach=0.6, reach=0.9), jig=narrow)  # fmt: skip
    assert job.base_lines[0] == pytest.approx(y_low - 0.17)
    t = np.arange(0.0, job.end_time, 0.05)
    xy = np.array([job.base_target(x)[0][:2] for x in t]).T
    chassis, pedestal = base_clearance(xy, 0.315, CANOPY, narrow[0], narrow[1], 0.11)
    assert chassis.min() > 0.0 and pedestal.min() > 0.0
    # the chassis under the outline somewhere: what under_rim allows
    assert base_clearance(xy, 0.315, CANOPY, narrow[0], narrow[1])[1].min() < 0.0
    with pytest.raises(ValueError, match="under_rim: the canopy's rim"):
        base_lines(outline, under, (jig[0], jig[1], 0.5))
    with pytest.raises(ValueError, match="needs the jig"):
        base_lines(outline, under)


def test_the_lateral_offset_holds_in_the_bases_frame_on_both_sides():
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, lateral_offset=-0.25)  # fmt: skip
    job = plan_job(CANOPY, X_WT0, BASE0, settings)
    rows = [s for s in job.segments if s.kind == "row"]
    assert len(rows) >= 4
    for s in rows:  # (the far side's first row starts where the turn ends)
        for pad, base in ((s.pad_to, s.base_to),):
            theta = base[2]
            y_axis = np.array([-np.sin(theta), np.cos(theta)])  # the base's y
            assert (pad - base[:2]) @ y_axis == pytest.approx(-0.25, abs=1e-9)
    # the start's offset where none is set: 0.15 m (the pad at x = -0.15)
    start = plan_job(CANOPY, X_WT0, BASE0, JobSettings(
        margin=0.25, steepest_slope_deg=0.0, overlap=0.0, speed=0.1))  # fmt: skip
    first = next(s for s in start.segments if s.kind == "row")
    assert first.pad_to[0] - first.base_to[0] == pytest.approx(-0.15)


def test_the_turn_inset_moves_the_turn_off_the_rows_end_toward_the_middle():
    base = dict(margin=0.25, steepest_slope_deg=0.0, overlap=0.0, speed=0.1)
    plain = plan_job(CANOPY, X_WT0, BASE0, JobSettings(**base))
    inset = plan_job(CANOPY, X_WT0, BASE0, JobSettings(**base, turn_inset=0.2))
    turns = [next(s for s in j.segments if s.kind == "turn") for j in (plain, inset)]
    end_x = next(s for s in reversed(plain.segments[: plain.segments.index(turns[0])])
                 if s.kind == "row").pad_to[0]  # fmt: skip
    toward_middle = np.sign(CANOPY.center_W[0] - end_x)
    assert turns[0].pad_from[0] == pytest.approx(end_x)
    assert turns[1].pad_from[0] == pytest.approx(end_x + 0.2 * toward_middle)
    # the base still ends on the far side at the row's reach, the far
    # side's first row still polished whole (its end first)
    first = inset.rows_far[0]
    k = inset.segments.index(turns[1])
    xs = [s.pad_to[0] for s in inset.segments[k + 1 : k + 3]]
    assert sorted(xs) == pytest.approx(sorted((first.x_start, first.x_end)))
    assert turns[1].base_to[1] == pytest.approx(turns[0].base_to[1])
    # the base stepped along with the pad: its offset from the pad the same
    # before the turn, and so after it (in the base's frame)
    for turn in turns:
        assert turn.base_from[0] - turn.pad_from[0] == pytest.approx(
            turns[0].base_from[0] - turns[0].pad_from[0])  # fmt: skip


def test_a_due_retare_is_taken_at_the_turns_end_too():
    """The drift goes on while the base turns about the pressing pad: with
    the turn longer than the interval, a re-tare follows it (the pad and
    the base where the turn left them); no stretch of pressing between two
    zeros is longer than the interval plus the longest row and the turn."""
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, retare_interval=10.0)  # fmt: skip
    job = plan_job(CANOPY, X_WT0, BASE0, settings)
    kinds = [s.kind for s in job.segments]
    k = kinds.index("turn")
    turn, after = job.segments[k], job.segments[k + 1]
    assert turn.duration > settings.retare_interval
    assert after.kind == "retare"
    assert np.allclose(after.pad_from, turn.pad_to)
    assert np.allclose(after.base_from, turn.base_to)
    assert np.allclose(after.base_to, turn.base_to)
    # the heading after it is the turn's end (the row goes on from there)
    heading = turn.heading_from + turn.turn
    assert after.heading_from == pytest.approx(heading)
    assert job.segments[k + 2].heading_from == pytest.approx(heading)
    # a re-tare at the first chance once due: a chance after every row and
    # the turn, so no zero is older than the interval, a step, the longest
    # row or turn and the re-tare's own length (the last row takes none)
    longest = max(s.duration for s in job.segments if s.kind in ("row", "turn"))
    step = max(s.duration for s in job.segments if s.kind in ("step", "move"))
    bound = settings.retare_interval + step + longest + after.duration
    gaps = np.diff([0.0, *job.retares])
    assert gaps.max() <= bound


def _within_rows_job(interval=25.0):
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, retare_interval=interval,
                           retare_within_rows=True)  # fmt: skip
    return settings, plan_job(CANOPY, X_WT0, BASE0, settings)


def test_retares_within_rows_keep_every_zero_younger_than_the_interval():
    """With ``retare_within_rows`` a row that would run past the interval is
    cut where the re-tare falls due: no row or step ends later than the
    interval (plus the shortest piece a cut may leave, or a step) after the
    last re-tare began; the turn, which cannot be cut, has a re-tare on
    either side; each row is still polished whole, its pieces end to end,
    and the pad re-tares on the row, the base keeping its offset."""
    from opspace.analysis.coverage_job import MIN_PIECE

    settings, job = _within_rows_job()
    at_ends = plan_job(CANOPY, X_WT0, BASE0, JobSettings(
        margin=0.25, steepest_slope_deg=0.0, overlap=0.0, speed=0.1,
        retare_interval=25.0))  # fmt: skip
    # rows longer than the interval's time after a re-tare: it runs out in them
    longest = max(s.duration for s in at_ends.segments if s.kind == "row")
    assert longest > settings.retare_interval - settings.retare_time()
    assert len(job.retares) > len(at_ends.retares)
    step = max(s.duration for s in job.segments if s.kind == "step")
    last = 0.0
    kinds = [s.kind for s in job.segments]
    for k, seg in enumerate(job.segments):
        if seg.kind == "retare":
            last = seg.start
        elif seg.kind in ("row", "step"):
            assert seg.end - last <= settings.retare_interval + max(MIN_PIECE, step)
        elif seg.kind == "turn":
            assert kinds[k - 2] == "retare" and kinds[k - 1] == "step"
            assert kinds[k + 1] == "retare"
    # each planned row whole: its pieces end to end from one end to the other
    rows = {}
    for seg in job.segments:
        if seg.kind == "row":
            rows.setdefault(round(float(seg.pad_to[1]), 9), []).append(seg)
    cut = 0
    for row in job.rows_near + job.rows_far:
        pieces = rows[round(row.y, 9)]
        xs = sorted(x for p in pieces for x in (p.pad_from[0], p.pad_to[0]))
        assert xs[0] == pytest.approx(min(row.x_start, row.x_end))
        assert xs[-1] == pytest.approx(max(row.x_start, row.x_end))
        for a, b in zip(pieces[:-1], pieces[1:], strict=True):
            between = job.segments[job.segments.index(a) + 1]
            if between.kind == "retare":  # cut here: on the row, mid-way
                cut += 1
                assert np.allclose(b.pad_from, a.pad_to)
                assert min(row.x_start, row.x_end) < a.pad_to[0]
                assert a.pad_to[0] < max(row.x_start, row.x_end)
                # the base's offset from the pad as at the row's end
                end = pieces[-1]
                assert a.base_to[0] - a.pad_to[0] == pytest.approx(
                    end.base_to[0] - end.pad_to[0])  # fmt: skip
                assert a.base_to[1:] == pytest.approx(end.base_to[1:])
                assert a.duration >= MIN_PIECE - 1e-9
    assert cut >= 2


def test_an_interval_shorter_than_a_retare_within_rows_is_refused():
    with pytest.raises(ValueError, match="coverage.retare_interval"):
        _within_rows_job(interval=12.0)


@pytest.mark.parametrize(
    "extra",
    [
        {"ramp_time": 2.0, "retare_interval": 15.7},  # the least: 11.7 + 4
        {"ramp_time": 2.9, "retare_interval": 20.0},
        {"retare_interval": 38.5, "turn_speed": 0.15, "turn_inset": 0.25},
        {"retare_interval": 38.5, "turn_speed": 0.15, "turn_inset": 0.0},
    ],
)
def test_retares_within_rows_with_long_ramps_and_intervals(extra):
    """Pieces are never shorter than two speed ramps (a piece shorter than
    its ramps went backwards along the row: the planner never ended); the
    step and the turn end within the interval after a zero unless a
    re-tare was taken just before the step."""
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, retare_within_rows=True,
                           **extra)  # fmt: skip
    job = plan_job(CANOPY, X_WT0, BASE0, settings)
    ramp = settings.ramp_time
    kinds = [s.kind for s in job.segments]
    assert len(kinds) < 400
    for k, seg in enumerate(job.segments):
        if seg.kind == "row" and kinds[k + 1 : k + 2] == ["retare"]:
            assert seg.duration >= 2 * ramp - 1e-9
            assert seg.length > 0
        if seg.kind == "turn":
            if kinds[k - 2] != "retare":
                last = max(t for t in job.retares if t < seg.start)
                assert seg.end - last <= settings.retare_interval + 1e-9


def test_a_ramp_longer_than_the_pieces_is_refused():
    settings = JobSettings(margin=0.25, steepest_slope_deg=0.0, overlap=0.0,
                           speed=0.1, retare_within_rows=True, ramp_time=3.5,
                           retare_interval=14.5)  # fmt: skip
    with pytest.raises(ValueError, match="coverage.retare_interval"):
        plan_job(CANOPY, X_WT0, BASE0, settings)


def test_the_kept_last_state_gives_what_a_fresh_evaluation_gives(job):
    """The references keep the last t's state and the last heading's
    rotation (the tool's and the base's ask for the same t each tick): in
    any order, repeated or not, the same doubles as the state computed
    afresh and the rotation made anew, and what is kept cannot be written
    to (it is shared). (That the rewrite gives the old code's doubles was
    checked outside the tests: 20001 times, every segment, bit for bit.)"""
    from pydrake.math import RotationMatrix

    rng = np.random.default_rng(5)
    times = rng.uniform(-1.0, job.end_time + 1.0, 400)
    times = np.concatenate([times, times[::-1], np.repeat(times[:50], 3)])
    rng.shuffle(times)
    for t in times:
        fresh = job._state_at(t)
        kept = job.base_target(t) if rng.random() < 0.5 else None
        sample = job.evaluate(t)
        pad, dpad, ddpad, (phi, dphi, ddphi), base, dbase = fresh
        R = RotationMatrix.MakeZRotation(phi) @ job.X_WT0.rotation()
        assert sample.X_WT.rotation().matrix().tobytes() == R.matrix().tobytes()
        assert sample.X_WT.translation()[:2].tobytes() == pad.tobytes()
        assert sample.X_WT.translation()[2] == job.X_WT0.translation()[2]
        assert sample.V_WT_W.tobytes() == np.array([*dpad, 0, 0, 0, dphi]).tobytes()
        assert sample.A_WT_W.tobytes() == np.array([*ddpad, 0, 0, 0, ddphi]).tobytes()
        for got, expected in zip(job.base_target(t), (base, dbase), strict=True):
            assert got.tobytes() == expected.tobytes()
        if kept is not None:
            assert kept[0].tobytes() == base.tobytes()
    for kept in (*job.base_target(times[0]), *job._state(times[0])[:3]):
        with pytest.raises(ValueError, match="read-only"):
            kept[0] = 1.0

"""The whole-canopy coverage job (issue 26, item 1): the pad's path over
the rows of :mod:`opspace.analysis.coverage_path` and the base's path along
its lines and around the canopy's end, timed together.

What the job knows is what a jig drawing gives: the canopy's outline seen
from above. The height and the normal stay unknown (the controller's
``surface_following`` puts the desired point on the pad's tangent plane;
the force and moment laws find the surface). So the pad's reference is
planar (x, y at the start's height) and its orientation is the start's,
turned about the world's z where the base turns.

The job, in order (every segment starts and ends at rest, its speed
blended in and out over ``ramp_time`` by a quintic smoothstep):

1. from the landing point to the first near-side row's start, the base
   driving from its start to its near line (a y outside the outline by
   the base's radius and ``base_clearance``);
   (with ``under_rim``: as near as the chassis clears the jig and the
   arm's pedestal the outline, the chassis under the canopy's overhang);
2. the near side's rows, back and forth (rim first, ridge last), stepping
   across at the row ends; along a row the base follows the pad's x on
   its line, or farther back where the row is nearer the line than
   ``preferred_reach`` (``ridge_reach`` for the row through the outline's
   middle, blended between);
3. the step onto the far side's first row (the row nearest the ridge)
   and the **turn**: the pad stays there, in contact, while the base
   drives round the canopy's nearer end to the far line, turning 180°
   about the pad (the pad's heading turns with it, so that the arm keeps
   its configuration);
4. the far side's rows, ridge first, rim last.

The path never jumps (a row's end is joined to the next row's start on
the surface, the sides by the turn), so the pad need not lift off to go
on; it lifts off only to re-tare the sensor (``retare_interval``). The
rows are spaced for the steepest slope to be covered without gaps
(``steepest_slope_deg``): on a slope α the pad's swath seen from above is
2 r cos α wide, so the planner takes the pad's radius as r cos α (the
height being unknown, a planner that wants no gaps there has to assume
the slope).

Kinematics here are plain functions of time: :class:`CoverageJob` gives the
tool's reference (``evaluate(t)`` → ``TaskSample``) and the base's posture
target (:meth:`CoverageJob.base_target` → (x, y, θ) and its rate).
"""

import bisect
import functools
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from opspace.analysis.coverage_base import base_lines
from opspace.analysis.coverage_moves import move_duration, ramp_profile
from opspace.analysis.coverage_path import (
    Row,
    assign_rows,
    footprint_outline,
    plan_rows,
)
from opspace.analysis.trajectories import TaskSample
from opspace.analysis.validation import ConfigError
from opspace.analysis.validation import nonnegative as _nonnegative
from opspace.analysis.validation import positive as _positive

__all__ = [
    "CoverageJob",
    "JobSettings",
    "Segment",
    "plan_job",
    "ramp_profile",
]


@dataclass
class JobSettings:
    """The job's settings: the scenario's ``coverage:`` section."""

    start_time: float = 3.0  # [s] when the pad leaves the landing point
    pad_radius: float = 0.045  # [m]
    overlap: float = 0.2  # [-] of a swath's width, on the steepest slope
    steepest_slope_deg: float = 60.0  # the rows are spaced for it
    margin: float = 0.045  # [m] the outline shrunk by this for the rows
    speed: float = 0.06  # [m/s] the pad's cruise speed
    ramp_time: float = 1.0  # [s] each segment's speed blended in and out
    base_radius: float = 0.315  # [m] the base's footprint (a disc)
    base_clearance: float = 0.06  # [m] its lines outside the outline
    # The base's chassis may drive under the canopy's overhang (a canopy
    # is a shell on a jig narrower than it; the chassis's top is below the
    # rim): then its lines keep the chassis (base_radius) off the jig's
    # box and the arm's pedestal (pedestal_radius: the PUMA's column and
    # trunk) outside the outline, each by base_clearance. Refused where the
    # rim (the jig's top) is not above the chassis's top (chassis_height,
    # in the base's frame, whose z is the world's 0).
    # The pad's offset [m] from the base's centre along the base's own y
    # axis on the rows (the base facing across them); None: the start's.
    # On a steep row the PUMA's forearm points nearly along the surface's
    # normal where the offset cancels its shoulder's (0.15 m): the wrist
    # straight (q5 ≈ 5–15°), joints 4 and 6 spinning against each other
    # along the row; an offset the other way bends it.
    lateral_offset: float | None = None
    under_rim: bool = False
    pedestal_radius: float = 0.11  # [m]
    chassis_height: float = 0.62  # [m]
    turn_speed: float = 0.15  # [m/s] the base's speed round the end
    # [m] the pad's point for the turn moved this far along the ridge's row
    # from its end toward the canopy's middle: at the row's very end the
    # pad is on the end cap, whose normal points along the canopy, and the
    # base going round the end points the forearm along it half way (the
    # wrist through straight: it flipped, joint 4 went to its limit)
    turn_inset: float = 0.0
    reach: float = 1.0  # [m] the farthest row from a base line
    # [m] the base keeps at least this far (in y) from the row the pad is
    # on: back from its line for the rows near it (the arm folded close to
    # the base turns its wrist straight or its elbow in)
    preferred_reach: float = 0.9
    # [m] the same for the row through the outline's middle (a canopy's
    # ridge: the highest row, where the arm reaching far out bends its
    # wrist to joint 5's limit to hold the tool square), blended to
    # preferred_reach at the rim quadratically in the row's distance from
    # the middle; never nearer than the base's line. 0: preferred_reach.
    ridge_reach: float = 0.0
    # A re-tare at the first row end (or the turn's end) after every
    # ``retare_interval`` [s] (0: none): the pad lifts off (the force
    # reference −lift_force for lift_time), the reading is zeroed in free
    # air (tare_time, the reference zero), the pad lands again (land_force
    # for land_time) and presses (settle_time after the ramp) before it goes
    # on; the base and the pad's x–y still meanwhile.
    retare_interval: float = 0.0
    # Also within a row: a row that would run past the interval is cut where
    # the re-tare falls due (no piece under MIN_PIECE s); one before the
    # step and the turn if they would run past it (the turn is not cut).
    retare_within_rows: bool = False
    lift_force: float = 4.0  # [N]
    lift_time: float = 0.3  # [s]
    tare_time: float = 0.5  # [s]
    land_force: float = 1.0  # [N]
    land_time: float = 5.5  # [s]
    settle_time: float = 2.0  # [s]

    def validate(self, prefix: str) -> None:
        for name in ("pad_radius", "speed", "ramp_time", "base_radius",
                     "pedestal_radius", "chassis_height",
                     "turn_speed", "reach", "preferred_reach", "lift_force",
                     "lift_time", "tare_time", "land_force",
                     "land_time"):  # fmt: skip
            _positive(f"{prefix}.{name}", getattr(self, name))
        for name in ("start_time", "margin", "base_clearance", "retare_interval",
                     "settle_time", "ridge_reach", "turn_inset"):  # fmt: skip
            _nonnegative(f"{prefix}.{name}", getattr(self, name))
        if not 0.0 <= self.overlap < 1.0:
            raise ConfigError(f"{prefix}.overlap must be in [0, 1), got {self.overlap}")
        if self.preferred_reach > self.reach:
            raise ConfigError(
                f"{prefix}.preferred_reach ({self.preferred_reach:g} m) must be ≤ "
                f"{prefix}.reach ({self.reach:g} m)"
            )
        if self.ridge_reach > self.reach:
            raise ConfigError(
                f"{prefix}.ridge_reach ({self.ridge_reach:g} m) must be ≤ "
                f"{prefix}.reach ({self.reach:g} m)"
            )
        if not 0.0 <= self.steepest_slope_deg < 85.0:
            raise ConfigError(
                f"{prefix}.steepest_slope_deg must be in [0, 85), got "
                f"{self.steepest_slope_deg}"
            )

    def retare_times(self, t_r: float, force_ramp_time: float = 1.0,
                     period: float = 0.002) -> tuple:  # fmt: skip
        """(lift, zero, window start, land, press, end) times [s] of a
        re-tare starting at t_r: each force step blended over
        ``force_ramp_time``, the window a control ``period`` after the zero
        is reached, the end ``settle_time`` after the press's ramp."""
        R, T = force_ramp_time, period
        zero = t_r + R + self.lift_time
        window = zero + R + T
        land = window + self.tare_time + T
        press = land + self.land_time
        return t_r, zero, window, land, press, press + R + self.settle_time

    def retare_time(self, force_ramp_time: float = 1.0,
                    period: float = 0.002) -> float:  # fmt: skip
        """A re-tare's length [s] (:meth:`retare_times`)."""
        return self.retare_times(0.0, force_ramp_time, period)[-1]


#: [s] the shortest row piece ``retare_within_rows`` leaves (or two ramps).
MIN_PIECE = 3.0


@dataclass(frozen=True)
class Segment:
    """One piece of the job: the pad from ``pad_from`` to ``pad_to`` (x, y)
    and the base from ``base_from`` to ``base_to`` (x, y, θ) in
    ``duration`` from ``start``; ``kind`` "move", "row", "step", "turn"
    (the pad still, the base turning ``turn`` rad about it) or "retare"
    (both still: a lift-off, a tare in free air and a landing)."""

    kind: str
    start: float
    duration: float
    pad_from: np.ndarray
    pad_to: np.ndarray
    base_from: np.ndarray
    base_to: np.ndarray
    heading_from: float = 0.0  # the pad's heading turned so far [rad]
    turn: float = 0.0  # [rad], for kind "turn"

    @property
    def end(self) -> float:
        return self.start + self.duration

    @functools.cached_property
    def length(self) -> float:
        return float(np.linalg.norm(self.pad_to - self.pad_from))

    @functools.cached_property
    def moves(self) -> tuple[np.ndarray, np.ndarray]:
        """(pad_to − pad_from, base_to − base_from), read-only (computed
        once: the references evaluate them every tick)."""
        d, db = self.pad_to - self.pad_from, self.base_to - self.base_from
        d.setflags(write=False)
        db.setflags(write=False)
        return d, db


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


class CoverageJob:
    """The job's segments and the references they make (see the module
    docstring). ``evaluate(t)`` is the tool's reference (a TaskSample, z at
    the start's height: the surface reference lifts it onto the pad's
    tangent plane); :meth:`base_target` the base's. A job is not changed
    once made: its references keep the last time's state and the last
    heading's rotation, and its segments their lengths."""

    def __init__(self, segments: list[Segment], X_WT0: RigidTransform,
                 rows_near: list[Row], rows_far: list[Row],
                 base_lines: tuple[float, float], ramp: float,
                 settings: JobSettings | None = None, force_ramp_time: float = 1.0,
                 period: float = 0.002):  # fmt: skip
        self.segments = segments
        self.ramp = ramp
        self.settings = settings or JobSettings()
        # the scenario's force ramp (each step blended over it), the control
        # period: the re-tares' timing
        self.force_ramp_time, self.period = force_ramp_time, period
        self.X_WT0 = X_WT0
        self.rows_near, self.rows_far = rows_near, rows_far
        self.base_lines = base_lines
        self._starts = np.array([s.start for s in segments])
        self._start_list = self._starts.tolist()  # (bisect: searchsorted's index)
        # the last _state: the tool's and the base's references ask for the
        # same t every tick (a function of t alone, so a memo is exact)
        self._last_state = (None, None)
        self._last_rotation, self._p0 = (None, None), X_WT0.translation()
        self.path_length = float(sum(s.length for s in segments))

    @property
    def start_time(self) -> float:
        return self.segments[0].start

    @property
    def end_time(self) -> float:
        return self.segments[-1].end

    def segment_at(self, t: float) -> tuple[Segment, float]:
        """The segment under way at t and the time into it."""
        k = bisect.bisect_right(self._start_list, t) - 1
        segment = self.segments[max(k, 0)]
        return segment, t - segment.start

    def _profile(self, segment: Segment, tau: float, ramp: float):
        length = segment.length if segment.kind != "turn" else abs(segment.turn)
        s, ds, dds = ramp_profile(tau, length, segment.duration, ramp)
        if length == 0.0:
            return 0.0, 0.0, 0.0
        return s / length, ds / length, dds / length

    def _state(self, t: float):
        """(pad xy, its rate, its acceleration; heading, rate, acceleration;
        base (x, y, θ), its rate), read-only (the last t's kept)."""
        t = float(t)  # (the key: Drake's times are doubles)
        last_t, state = self._last_state
        if t == last_t:
            return state
        state = self._state_at(t)
        for value in state:
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
        self._last_state = (t, state)
        return state

    def _state_at(self, t: float):
        segment, tau = self.segment_at(t)
        ramp = min(self.ramp, segment.duration / 2)
        u, du, ddu = self._profile(segment, tau, ramp)
        if segment.kind == "turn":
            phi, dphi, ddphi = segment.turn * u, segment.turn * du, segment.turn * ddu
            pad = segment.pad_from.copy()  # (returned read-only)
            r0 = segment.base_from[:2] - pad
            rho0 = float(np.linalg.norm(r0))
            e0 = r0 / rho0
            rho1 = float(np.linalg.norm(segment.base_to[:2] - pad))
            rho, drho = rho0 + u * (rho1 - rho0), du * (rho1 - rho0)
            R = _rz(phi)
            dR = np.array([[-np.sin(phi), -np.cos(phi)], [np.cos(phi), -np.sin(phi)]])
            base = np.array([*(pad + rho * R @ e0), segment.base_from[2] + phi])
            dbase = np.array([*(drho * R @ e0 + rho * dphi * dR @ e0), dphi])
            zero = np.zeros(2)
            heading = (segment.heading_from + phi, dphi, ddphi)
            return pad, zero, zero, heading, base, dbase
        d, db = segment.moves
        pad = segment.pad_from + u * d
        heading = (segment.heading_from, 0.0, 0.0)
        return (pad, du * d, ddu * d, heading, segment.base_from + u * db, du * db)

    def evaluate(self, t: float) -> TaskSample:
        """The tool's reference at t."""
        pad, dpad, ddpad, (phi, dphi, ddphi), _, _ = self._state(t)
        last_phi, R = self._last_rotation  # (the heading holds along a row)
        if phi != last_phi:
            R = RotationMatrix.MakeZRotation(phi) @ self.X_WT0.rotation()
            self._last_rotation = (phi, R)
        p0 = self._p0
        V = np.array([dpad[0], dpad[1], 0.0, 0.0, 0.0, dphi])
        A = np.array([ddpad[0], ddpad[1], 0.0, 0.0, 0.0, ddphi])
        return TaskSample(RigidTransform(R, [pad[0], pad[1], p0[2]]), V, A)

    def base_target(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The base's (x, y, θ) target at t and its rate."""
        *_, base, dbase = self._state(t)
        return base, dbase

    @property
    def retares(self) -> list[float]:
        """When each re-tare segment starts [s]."""
        return [s.start for s in self.segments if s.kind == "retare"]

    def _retare_times(self, t_r: float):
        """(lift, zero, window start, land, press) of the re-tare at t_r."""
        return self.settings.retare_times(t_r, self.force_ramp_time, self.period)[:5]

    def force_steps(self, steps) -> list:
        """The scenario's force schedule ``steps`` [(t, wrench)] with each
        re-tare's steps after it (the press: the schedule's last wrench)."""
        s = self.settings
        out = [(float(t), list(w)) for t, w in steps]
        press = np.asarray(out[-1][1], float)
        unit = press / max(np.linalg.norm(press), 1e-12)
        for t_r in self.retares:
            lift, zero, _, land, again = self._retare_times(t_r)
            out += [(lift, list(-s.lift_force * unit)), (zero, [0.0] * 6),
                    (land, list(s.land_force * unit)),
                    (again, list(press))]  # fmt: skip
        return out

    def tare_windows(self) -> list[tuple[float, float]]:
        """(start, duration) of each re-tare's window in free air."""
        return [(self._retare_times(t)[2], self.settings.tare_time)
                for t in self.retares]  # fmt: skip

    def progress(self, t: float) -> float:
        """The share of the job's time done at t."""
        total = self.end_time - self.start_time
        return float(np.clip((t - self.start_time) / total, 0.0, 1.0))

    def path_done(self, t: float) -> float:
        """The share of the pad's planned path length behind it at t."""
        if self.path_length == 0.0:
            return 1.0
        done = sum(s.length for s in self.segments if s.end <= t)
        segment, tau = self.segment_at(t)
        if segment.end > t and segment.kind != "turn":
            ramp = min(self.ramp, segment.duration / 2)
            done += ramp_profile(tau, segment.length, segment.duration, ramp)[0]
        return float(min(done / self.path_length, 1.0))


def _line(rows: list[Row], reverse: bool) -> list[Row]:
    return sorted(rows, key=lambda row: row.y, reverse=reverse)


def plan_job(canopy, X_WT0: RigidTransform, base0: np.ndarray,
             settings: JobSettings, force_ramp_time: float = 1.0,
             period: float = 0.002, jig=None) -> CoverageJob:  # fmt: skip
    """The job over ``canopy``'s outline (all it reads of the canopy: its
    ``height`` only says where the footprint is) from the tool's start pose
    X_WT0 and the base's start (x, y, θ), the scenario's force ramp and
    control period (the re-tares' timing), and the jig's box (centre x–y,
    size x–y, top z: needed with ``under_rim``): see the module docstring. Raises
    ValueError naming the setting where no job fits (no rows; a row out
    of the base lines' ``reach``)."""
    s = settings
    within = s.retare_within_rows and s.retare_interval > 0
    retare = s.retare_time(force_ramp_time, period)
    min_piece = max(MIN_PIECE, 2.0 * s.ramp_time)  # a piece's two ramps
    if within and s.retare_interval < retare + min_piece:
        raise ValueError(
            f"coverage.retare_interval ({s.retare_interval:g} s) must be ≥ "
            f"{retare + min_piece:.3g} s with coverage.retare_within_rows (a "
            f"re-tare's {retare:.3g} s and {min_piece:g} s of row)"
        )
    outline = footprint_outline(canopy)
    r_eff = s.pad_radius * np.cos(np.radians(s.steepest_slope_deg))
    rows = plan_rows(outline, r_eff, s.overlap, margin=s.margin)
    if len(rows) < 2:
        raise ValueError(
            "coverage: fewer than two rows fit the outline shrunk by margin "
            f"{s.margin:g} m"
        )
    y_low, y_high = outline[:, 1].min(), outline[:, 1].max()
    lines = base_lines(outline, s, jig)
    p0 = X_WT0.translation()[:2]
    # the near side is the start's side
    near_first = abs(lines[0] - base0[1]) <= abs(lines[1] - base0[1])
    if not near_first:
        lines = lines[::-1]
    (near, far), unreachable = assign_rows(rows, lines, s.reach)
    if unreachable:
        raise ValueError(
            f"coverage.reach: {len(unreachable)} rows lie farther than "
            f"{s.reach:g} m from both base lines (y = {lines[0]:.3f}, "
            f"{lines[1]:.3f} m)"
        )
    if not near or not far:
        raise ValueError("coverage: the rows do not reach both sides of the canopy")
    # near side: the rim (farthest from the ridge, i.e. nearest its line) first
    towards_far = lines[1] > lines[0]
    near = _line(near, reverse=not towards_far)
    far = _line(far, reverse=not towards_far)
    segments: list[Segment] = []
    t = s.start_time
    ramp = s.ramp_time

    def add(kind, pad_to, base_to, **extra):
        nonlocal t
        pad_from = segments[-1].pad_to if segments else p0
        base_from = segments[-1].base_to if segments else np.asarray(base0, float)
        heading = segments[-1].heading_from + segments[-1].turn if segments else 0.0
        length = float(np.linalg.norm(np.asarray(pad_to) - pad_from))
        if kind == "turn":
            arc = abs(extra["turn"]) * float(np.linalg.norm(base_from[:2] - pad_from))
            duration = move_duration(arc, s.turn_speed, ramp)
        elif kind == "retare":
            duration = s.retare_time(force_ramp_time, period)
        else:
            duration = move_duration(max(length, 1e-9), s.speed, ramp)
            if kind == "move":  # the base's own way to its line
                way = np.asarray(base_to)[:2] - base_from[:2]
                base_way = float(np.linalg.norm(way))
                duration = max(duration, move_duration(base_way, s.turn_speed, ramp))
        segments.append(Segment(
            kind, t, duration, np.asarray(pad_from, float), np.asarray(pad_to, float),
            base_from, np.asarray(base_to, float), heading, **extra,
        ))  # fmt: skip
        t += duration

    y_mid, half = (y_low + y_high) / 2, (y_high - y_low) / 2
    ridge = s.ridge_reach or s.preferred_reach

    def reach_at(y):
        """The base's least distance (in y) from a row at ``y``."""
        w = max(0.0, 1.0 - abs(y - y_mid) / half) ** 2
        return s.preferred_reach + (ridge - s.preferred_reach) * w

    last_tare = 0.0  # the scenario's own tare: before the landing

    def retare_here():
        nonlocal last_tare
        add("retare", segments[-1].pad_to, segments[-1].base_to)
        last_tare = segments[-1].start

    def row_to(end, base_end):
        """Along the row to ``end`` (the base to ``base_end``), cut where a
        re-tare falls due with ``retare_within_rows``."""
        while within:
            here = segments[-1].pad_to
            whole = move_duration(float(np.linalg.norm(end - here)), s.speed, ramp)
            left = last_tare + s.retare_interval - t  # before one is due
            if whole <= left or whole - left < min_piece:
                break  # it fits, or the rest would be a stub: at the row's end
            if left >= min_piece:  # a piece of the row, then the re-tare
                cut = here + (end - here) * s.speed * (left - ramp) / float(
                    np.linalg.norm(end - here)
                )
                base = np.array(base_end, float)
                base[:2] -= end - cut  # the base's offset from the pad kept
                add("row", cut, base)
            retare_here()
        add("row", end, base_end)

    dx = float(base0[0] - p0[0])  # the base's x off the pad's, kept on a side
    if s.lateral_offset is not None:  # along the base's y: (−sin θ, cos θ)
        dx = s.lateral_offset * float(np.sin(base0[2]))
    theta = float(base0[2])
    for side, rows_side, line in ((0, near, lines[0]), (1, far, lines[1])):
        if side == 1:
            # the turn about the pad (still on the last near row's end)
            # after a step onto the far side's first row at the same x
            first = rows_side[0]
            x_turn = segments[-1].pad_to[0]
            x_turn += s.turn_inset * np.sign(float(canopy.center_W[0]) - x_turn)
            x_turn = float(np.clip(x_turn, min(first.x_start, first.x_end),
                                   max(first.x_start, first.x_end)))  # fmt: skip
            pad = np.array([x_turn, first.y])
            # the base along with the pad (its offset from it kept)
            base_step = segments[-1].base_to.copy()
            base_step[0] += x_turn - segments[-1].pad_to[0]
            if within and segments[-1].kind != "retare":
                # the step and the turn would run past the interval: a zero
                # before them (the turn itself cannot be cut: the base moves)
                way = float(np.linalg.norm(pad - segments[-1].pad_to))
                rho = float(np.linalg.norm(base_step[:2] - pad))
                ahead = move_duration(max(way, 1e-9), s.speed, ramp) + move_duration(
                    np.pi * rho, s.turn_speed, ramp
                )
                if t + ahead - last_tare > s.retare_interval:
                    retare_here()
            add("step", pad, base_step)
            # end of the turn: the base mirrored about the pad onto the far line
            base_from = segments[-1].base_to
            r0 = base_from[:2] - pad
            e0 = r0 / np.linalg.norm(r0)
            # round the nearer end: from the low-y side counter-clockwise at
            # the +x end, from the high-y side clockwise (and the reverse at
            # the −x end)
            centre_x = float(canopy.center_W[0])
            direction = (1.0 if x_turn >= centre_x else -1.0) * -np.sign(e0[1])
            # onto its line, or back from it by the preferred reach
            base_y = pad[1] + np.sign(line - pad[1]) * max(
                reach_at(pad[1]), abs(line - pad[1])
            )
            rho1 = (pad[1] - base_y) / e0[1]
            base_end = np.array([*(pad - rho1 * e0), base_from[2] + direction * np.pi])
            add("turn", pad, base_end, turn=direction * np.pi)
            # the drift goes on through the turn (the pad pressing): a
            # re-tare here if one is due, else the interval spanned the last
            # near row, the turn and the far side's first row (69 s of drift
            # at a 20 s interval: the tool 3.0° off the normal after it)
            if s.retare_interval > 0 and t - last_tare >= s.retare_interval:
                retare_here()
            dx = float(base_end[0] - pad[0])
            if s.lateral_offset is not None:  # (the turn scaled it by ρ1/ρ0)
                dx = s.lateral_offset * float(np.sin(base_end[2]))
            theta = float(base_end[2])
        sign = 1.0 if rows_side[0].y > line else -1.0
        for k, row in enumerate(rows_side):
            distance = max(reach_at(row.y), abs(row.y - line))
            base_y = row.y - sign * distance
            a, b = sorted((row.x_start, row.x_end))
            here = segments[-1].pad_to[0] if segments else p0[0]
            if abs(here - b) < abs(here - a):
                a, b = b, a
            start = np.array([a, row.y])
            if not (side == 1 and k == 0):  # the far side's first: at its start
                kind = "move" if not segments else "step"
                add(kind, start, np.array([a + dx, base_y, theta]))
            elif abs(segments[-1].pad_to[0] - a) > 1e-9:
                # the turn left the pad inside the row: along it to its end
                # first (that stretch twice), then the whole row
                row_to(start, np.array([a + dx, base_y, theta]))
            row_to(np.array([b, row.y]), np.array([b + dx, base_y, theta]))
            due = s.retare_interval > 0 and t - last_tare >= s.retare_interval
            if due and not (side == 1 and k == len(rows_side) - 1):
                retare_here()
    return CoverageJob(segments, X_WT0, near, far, lines, ramp, s,
                       force_ramp_time, period)  # fmt: skip

"""The coverage stage (issue 26): ``coverage:``, the whole-canopy job.

The job (``analysis/coverage_job.py``) is planned from the canopy's outline
alone (``environment.canopy``, as a jig drawing gives it) and the robot's
start: rows over both sides, the base on a line outside the outline on
each side and round the canopy's nearer end between them. It replaces the
scenario's motion reference (``trajectory:`` must be ``!Hold {}``) with the
pad's path and feeds the controller's null-space posture the base's
(x, y, θ) target (``controller.posture_weights`` must weight the base's
three joints, and may leave the arm's free: the task and the base fix it).

Its figures: the base's least clearance to the jig and to the canopy's
outline (the XR4000's footprint a disc; below zero is a collision), the
job's planned and simulated time, how much of the path the run reached.
"""

from dataclasses import dataclass, fields

import numpy as np

from opspace.analysis.coverage_job import JobSettings, plan_job
from opspace.analysis.validation import ConfigError
from opspace.analysis.validation import nonnegative as _nonnegative
from opspace.analysis.validation import positive as _positive
from opspace.diagrams.stage import Section, Stage
from opspace.systems.posture_reference import PostureReference

BASE_JOINTS = ("base_x", "base_y", "base_theta")


@dataclass
class Coverage:
    """The whole-canopy job's settings (``analysis/coverage_job.py``)."""

    start_time: float = 3.0  # [s] when the pad leaves the landing point
    pad_radius: float = 0.045  # [m]
    # of a swath's width, on the steepest slope the rows are spaced for
    overlap: float = 0.2
    steepest_slope_deg: float = 60.0
    margin: float = 0.045  # [m] the rows cover the outline shrunk by this
    speed: float = 0.06  # [m/s] the pad's cruise speed
    ramp_time: float = 1.0  # [s] every segment's speed blended in and out
    base_radius: float = 0.315  # [m] the base's footprint (XR4000: 0.315)
    base_clearance: float = 0.06  # [m] its lines outside the outline
    turn_speed: float = 0.15  # [m/s] the base round the canopy's end
    reach: float = 1.0  # [m] the farthest row from a base line
    # [m] the base at least this far (in y) from the pad's row: back from
    # its line for the rows near it
    preferred_reach: float = 0.9
    # a lift-off and re-tare at the first row end after each interval [s]
    # (0: none; needs tare:), and its settings (analysis/coverage_job.py)
    retare_interval: float = 0.0
    lift_force: float = 4.0  # [N]
    lift_time: float = 0.3  # [s]
    tare_time: float = 0.5  # [s]
    land_force: float = 1.0  # [N]
    land_time: float = 5.5  # [s]
    settle_time: float = 2.0  # [s]

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        for name in ("pad_radius", "speed", "ramp_time", "base_radius",
                     "turn_speed", "reach", "preferred_reach", "lift_force",
                     "lift_time", "tare_time", "land_force",
                     "land_time"):  # fmt: skip
            _positive(f"{prefix}.{name}", getattr(self, name))
        _nonnegative(f"{prefix}.margin", self.margin)
        _nonnegative(f"{prefix}.retare_interval", self.retare_interval)
        _nonnegative(f"{prefix}.settle_time", self.settle_time)
        _nonnegative(f"{prefix}.base_clearance", self.base_clearance)
        if not 0.0 <= self.overlap < 1.0:
            raise ConfigError(f"{prefix}.overlap must be in [0, 1), got {self.overlap}")
        if not 0.0 <= self.steepest_slope_deg < 85.0:
            raise ConfigError(
                f"{prefix}.steepest_slope_deg must be in [0, 85), got "
                f"{self.steepest_slope_deg}"
            )

    def settings(self, force_ramp_time: float, period: float) -> JobSettings:
        """The planner's settings (the scenario's force ramp and control
        period with them)."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        return JobSettings(**values, force_ramp_time=force_ramp_time, period=period)


class _BasePosture:
    """The job's base target as a posture target (q_d, v_d): the base's
    three joints from the job, the others at the start."""

    def __init__(self, job, q0: np.ndarray, indices: list[int]):
        self._job, self._q0, self._indices = job, np.asarray(q0, float), indices

    def evaluate(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        base, rate = self._job.base_target(t)
        q, v = self._q0.copy(), np.zeros_like(self._q0)
        q[self._indices], v[self._indices] = base, rate
        return q, v


def plan_for(scenario, X_WT0, q0, plant):
    """The scenario's job, from the tool's start pose and the robot's start
    q (the canopy placed as the station places it); ConfigError where none
    fits."""
    from opspace.diagrams.station import place_canopy

    canopy = place_canopy(scenario, X_WT0.translation())
    indices = [plant.GetJointByName(n).position_start() for n in BASE_JOINTS]
    try:
        settings = scenario.coverage.settings(scenario.force.ramp_time,
                                              scenario.task.period)  # fmt: skip
        return plan_job(canopy, X_WT0, np.asarray(q0)[indices], settings)
    except ValueError as error:
        raise ConfigError(str(error)) from None


class CoverageStage(Stage):
    name = "coverage"
    # The whole-canopy job: rows over both sides, the base round the end.
    sections = (Section("coverage", Coverage | None),)

    def validate(self, scenario, model) -> None:
        from opspace.diagrams.stages.references import Hold, Steps

        if scenario.environment.canopy is None:
            raise ConfigError("coverage needs environment.canopy (its outline)")
        if not isinstance(scenario.trajectory, Hold):
            raise ConfigError(
                "coverage plans the motion itself: trajectory must be !Hold {}"
            )
        if scenario.posture_reference is not None:
            raise ConfigError(
                "coverage drives the base itself: remove posture_reference"
            )
        for name in BASE_JOINTS:
            if not model.HasJointNamed(name):
                raise ConfigError(
                    f"coverage needs a mobile base: robot '{scenario.robot}' has "
                    f"no joint '{name}'"
                )
        if scenario.coverage.retare_interval > 0 and scenario.tare is None:
            raise ConfigError(
                "coverage.retare_interval lifts the pad off to tare the sensor: "
                "it needs tare: (the first window before the landing)"
            )
        if not isinstance(scenario.force, Steps):
            raise ConfigError(
                "coverage needs force: !Steps (the landing; the job adds its "
                "lift-offs after it)"
            )
        weights = scenario.controller.posture_weights
        indices = [model.GetJointByName(n).velocity_start() for n in BASE_JOINTS]
        if (not weights or scenario.controller.posture_kp <= 0
                or min(weights[i] for i in indices) <= 0):  # fmt: skip
            raise ConfigError(
                "coverage steers the base through the null-space posture: "
                "controller.posture_kp must be > 0 and posture_weights must "
                "weight base_x, base_y and base_theta"
            )

    def plan(self, stack) -> None:
        scenario = stack.scenario
        job = plan_for(scenario, stack.X_WT0, stack.q0, stack.plant)
        stack.reference = job
        stack.systems["coverage_job"] = job
        if job.retares:
            stack.force_steps = job.force_steps(
                scenario.force.schedule(scenario.duration)
            )
            stack.tare_windows.extend(job.tare_windows())

    def after_controller(self, stack) -> None:
        plant = stack.plant
        job = stack.systems["coverage_job"]
        indices = [plant.GetJointByName(n).position_start() for n in BASE_JOINTS]
        system = stack.add(
            "coverage_base_target",
            PostureReference(_BasePosture(job, stack.q0, indices),
                             plant.num_positions(), plant.num_velocities()),
        )  # fmt: skip
        stack.builder.Connect(
            system.GetOutputPort("posture_desired"),
            stack.controller.GetInputPort("posture_desired"),
        )

    def metrics(self, run) -> dict:
        from opspace.analysis.coverage_job import base_clearance
        from opspace.diagrams.station import jig_box

        scenario = run.scenario
        plant = run.station.plant
        canopy = run.station.canopy
        indices = [plant.GetJointByName(n).position_start() for n in BASE_JOINTS]
        xy = run.x[indices[:2]]
        center, size, _ = jig_box(canopy)
        jig, outline = base_clearance(
            xy, scenario.coverage.base_radius, canopy, center, size
        )
        run.series["base_xy"] = xy
        run.series["base_clearance_min"] = min(float(jig.min()), float(outline.min()))
        job = plan_for(scenario, run.station.X_WT0, run.station.q0, plant)
        return {
            "base_jig_clearance_min_m": float(jig.min()),
            "base_canopy_clearance_min_m": float(outline.min()),
            "base_collision_samples": int(np.sum((jig < 0) | (outline < 0))),
            "coverage_job_planned_time_s": job.end_time,
            "coverage_job_done_fraction": job.progress(float(run.t[-1])),
            "coverage_rows": len(job.rows_near) + len(job.rows_far),
        }

    def plots(self, out_dir, run, title) -> None:
        from opspace.analysis.coverage_path import footprint_outline
        from opspace.diagrams.plots import plot_coverage_job
        from opspace.diagrams.station import jig_box

        if "base_xy" not in run.series:
            return
        canopy = run.station.canopy
        center, size, _ = jig_box(canopy)
        p_WT = run.series["p_WT"]
        in_contact = np.asarray(run.series["in_contact"], bool)
        job = plan_for(run.scenario, run.station.X_WT0, run.station.q0,
                       run.station.plant)  # fmt: skip
        plot_coverage_job(
            out_dir, footprint_outline(canopy), center, size,
            job, run.series["base_xy"],
            p_WT[:2, in_contact], run.scenario.coverage.base_radius,
            run.series["base_clearance_min"], title,
        )  # fmt: skip


STAGE = CoverageStage()

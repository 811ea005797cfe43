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

import numpy as np
from pydrake.multibody.tree import BodyIndex

from opspace.analysis.coverage_job import JobSettings, plan_job
from opspace.analysis.validation import ConfigError
from opspace.diagrams.stage import Section, Stage
from opspace.systems.posture_reference import PostureReference

BASE_JOINTS = ("base_x", "base_y", "base_theta")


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
    from opspace.diagrams.station import jig_box, place_canopy

    canopy = place_canopy(scenario, X_WT0.translation())
    indices = [plant.GetJointByName(n).position_start() for n in BASE_JOINTS]
    try:
        return plan_job(canopy, X_WT0, np.asarray(q0)[indices], scenario.coverage,
                        scenario.force.ramp_time, scenario.task.period,
                        jig=jig_box(canopy))  # fmt: skip
    except ValueError as error:
        raise ConfigError(str(error)) from None


def robot_canopy_clearance(station, canopy_name: str, t, x, every: float = 0.1,
                           t0=None, before=None) -> np.ndarray:  # fmt: skip
    """The least signed distance [m] between the canopy's collision shape
    and the robot's other collision geometry (its pad's and the chassis's
    excepted: the pad is meant to touch, the chassis passes under the rim,
    see ``station._chassis_passes_under``), at the first sample at or after
    each of t0, t0 + ``every``, ... (t0 the run's start, default ``t[0]``;
    within 1 ns), SceneGraph's query (a mesh canopy: its convex hull). For
    a span of a run, ``before`` the span before's last sample time: the
    times up to it were that span's."""
    from opspace.diagrams.station import canopy_geometries

    t = np.asarray(t, float)
    t0 = t[0] if t0 is None else t0
    targets = np.arange(t0, t[-1] + 1e-9, every) - 1e-9
    if before is not None:
        targets = targets[targets > before]
    picks = np.unique(np.searchsorted(t, targets))
    if not picks.size:
        return np.empty(0)
    plant, scene_graph = station.plant, station.scene_graph
    canopy = canopy_geometries(plant, scene_graph, canopy_name)
    skip = {"chassis", "ft_sensor"}
    robot = [g for i in range(plant.num_bodies())
             if (body := plant.get_body(BodyIndex(i))).name() not in skip
             and body.model_instance() != plant.world_body().model_instance()
             for g in plant.GetCollisionGeometriesForBody(body)]  # fmt: skip
    # contexts of their own: the station may be inside a larger diagram
    plant_context = plant.CreateDefaultContext()
    sg_context = scene_graph.CreateDefaultContext()
    poses = scene_graph.get_source_pose_port(plant.get_source_id())
    out = np.empty(len(picks))
    nq = plant.num_positions()
    for k, i in enumerate(picks):
        plant.SetPositions(plant_context, x[:nq, i])
        poses.FixValue(
            sg_context, plant.get_geometry_pose_output_port().Eval(plant_context)
        )
        query = scene_graph.get_query_output_port().Eval(sg_context)
        out[k] = min(query.ComputeSignedDistancePairClosestPoints(a, b).distance
                     for a in canopy for b in robot)  # fmt: skip
    return out


def _run_job(run):
    """A run's job, planned once for its figures and pictures."""
    station = run.station
    return run.cached("coverage_job", lambda: plan_for(
        run.scenario, station.X_WT0, station.q0, station.plant))  # fmt: skip


class CoverageStage(Stage):
    name = "coverage"
    # The whole-canopy job: rows over both sides, the base round the end.
    sections = (Section("coverage", JobSettings | None),)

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
        steps = scenario.force.steps
        if steps and steps[-1].time > scenario.coverage.start_time:
            raise ConfigError(
                f"force.steps: the landing's steps must end by coverage.start_time "
                f"({scenario.coverage.start_time:g} s; the job's own come after), "
                f"got a step at {steps[-1].time:g} s"
            )
        if scenario.coverage.retare_interval > 0 and (
            not steps or not any(v != 0 for v in steps[-1].wrench[:3])
        ):
            raise ConfigError(
                "coverage.retare_interval: force.steps must end on the force "
                "the pad presses with (the lift-off is against it), got zero"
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

    def _clearance(self, run, xy):
        from opspace.analysis.coverage_base import base_clearance
        from opspace.diagrams.station import jig_box

        settings, canopy = run.scenario.coverage, run.station.canopy
        center, size, _ = jig_box(canopy)
        return base_clearance(
            xy, settings.base_radius, canopy, center, size,
            settings.pedestal_radius if settings.under_rim else None,
        )  # fmt: skip

    def _base_xy(self, run):
        plant = run.station.plant
        indices = [plant.GetJointByName(n).position_start() for n in BASE_JOINTS]
        return run.x[indices[:2]]

    def series(self, run) -> None:
        xy = self._base_xy(run)
        jig, outline = run.cached("base_clearance", lambda: self._clearance(run, xy))
        run.series["base_xy"] = xy
        run.series["base_clearance_min"] = min(float(jig.min()), float(outline.min()))

    def columns(self, run) -> dict:
        xy = self._base_xy(run)
        jig, outline = run.cached("base_clearance", lambda: self._clearance(run, xy))
        before = None if run.before is None else run.before["t"]
        robot = robot_canopy_clearance(
            run.station, run.scenario.environment.canopy.name, run.t, run.x,
            t0=run.t0, before=before,
        )  # fmt: skip
        return {
            "jig": jig,
            "outline": outline,
            "robot": robot,
            "touching": (jig < 0) | (outline < 0),
            "robot_touching": robot < 0,
        }

    folds = {"jig": np.min, "outline": np.min, "robot": np.min, "touching": np.sum,
             "robot_touching": np.sum}  # fmt: skip

    def figures(self, columns, run) -> dict:
        jig, outline, robot = columns["jig"], columns["outline"], columns["robot"]
        job = _run_job(run)
        planned = np.array([job.base_target(t)[0][:2]
                            for t in np.arange(0.0, job.end_time, 0.1)]).T  # fmt: skip
        planned_clearance = min(c.min() for c in self._clearance(run, planned))
        return {
            "base_jig_clearance_min_m": float(jig.min()),
            "base_canopy_clearance_min_m": float(outline.min()),
            "robot_canopy_clearance_min_m": float(robot.min()),
            "base_planned_clearance_min_m": float(planned_clearance),
            "base_collision_samples": int(np.sum(columns["touching"])),
            "robot_canopy_collision_samples": int(np.sum(columns["robot_touching"])),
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
        job = _run_job(run)
        plot_coverage_job(
            out_dir, footprint_outline(canopy), center, size,
            job, run.series["base_xy"],
            p_WT[:2, in_contact], run.scenario.coverage.base_radius,
            run.series["base_clearance_min"], title,
        )  # fmt: skip


STAGE = CoverageStage()

"""The figures of a run, from its logs: the glue between the diagram's
loggers and the plain functions of ``opspace.analysis.metrics``.

The keys are the table of DESIGN.md and docs/metrics.md.
"""

from __future__ import annotations

import numpy as np

from opspace.analysis import metrics as mx
from opspace.analysis.canopy import CoverageGrid
from opspace.diagrams.run_data import RunData, det_J_arm
from opspace.diagrams.scenario import Scenario
from opspace.diagrams.stages import active_stages
from opspace.diagrams.stages.sensor_tare import tare_warning
from opspace.diagrams.station import Station
from opspace.systems.operational_space_controller import Diagnostics


def _one_dof_joints(plant) -> list[str]:
    return [
        plant.get_joint(i).name()
        for i in plant.GetJointIndices()
        if plant.get_joint(i).num_velocities() == 1
    ]


def canopy_figures(columns, grid, scenario, metrics) -> dict:
    """The canopy's figures: the normal force in its band after contact
    settles, the share of the canopy the pad touched (``grid``: the
    :class:`~opspace.analysis.canopy.CoverageGrid` of the contact points),
    the tangential error (on the tool's motion axes) and the path's
    deviation in the world's x–y (in settled contact)."""
    m = scenario.metrics
    t, in_contact = columns["t"], columns["in_contact"]
    f_true_T, F_desired_T = columns["f_true_T"], columns["F_desired"]
    out = {}
    if in_contact.any():
        # after each landing's settle window (the first, and each re-landing
        # after a planned lift-off: the reference not pushing in between)
        settled = mx.settled_after_landings(t, F_desired_T[2], in_contact,
                                            m.settle_time)  # fmt: skip
        error = np.abs(f_true_T[2] - F_desired_T[2])
        window = settled & in_contact
        out["normal_force_in_band_fraction"] = (
            float(np.mean(error[window] <= m.force_band)) if window.any() else None
        )
        out["normal_force_error_settled_max_N"] = (
            float(error[settled].max()) if settled.any() else None
        )
        # the share of the settled run polished: in contact and in the band
        # (a sample off the canopy counts as not polished)
        out["path_polished_in_band_fraction"] = (
            float(np.mean(in_contact[settled] & (error[settled] <= m.force_band)))
            if settled.any() else None
        )  # fmt: skip
        out["canopy_coverage_fraction"] = grid.fraction()
        out.update(mx.path_deviation_figures(columns["d"], window))
        for band, share in grid.by_slope().items():
            out[f"canopy_coverage_slope_{band}_fraction"] = share
    else:
        out["canopy_coverage_fraction"] = 0.0
        out.update(mx.path_deviation_figures(columns["d"], in_contact))
    # The motion axes are the tool's x, y (and z rotation): the tangential error.
    out["tangential_error_max_m"] = metrics["position_error_max_m"]
    return out


def surface_references(X_desired, p_WT, R_WT) -> np.ndarray:
    """The logged references (7×N [p; quaternion]) as the controller tracked
    them with ``surface_following``: each point lifted into the tool's
    tangent plane at that sample (``osf_law.surface_reference``)."""
    lifted = np.array(X_desired, dtype=float)
    n = np.asarray(R_WT, float).reshape(-1, 3, 3)[:, :, 2].T  # the tool's z in W
    d = p_WT - lifted[:3]
    # where law.surface_reference lifts it (the reference finite, |n_z| not
    # under its 0.1), the same arithmetic, sample by sample
    lift = np.isfinite(lifted[:3]).all(axis=0) & ~(np.abs(n[2]) < 0.1)
    with np.errstate(invalid="ignore", divide="ignore"):
        z = p_WT[2] + (n[0] * d[0] + n[1] * d[1]) / n[2]
    lifted[2, lift] = z[lift]
    return lifted


def align(scenario, station, logs) -> RunData:
    """The run's logs aligned (see :mod:`opspace.diagrams.run_data`)."""
    # The loggers publish at t_k before the discrete updates at t_k, and the
    # discrete plant's (sampled) output ports still report the state sampled
    # at its last update, x(t_{k-1}); the controller's and the sensor's
    # state outputs are likewise those computed at t_{k-1}, while a
    # reference's output is its value at t_k. So plant, controller and
    # sensor sample k belong to time t_{k-1}, with reference sample k - 1.
    # Decimated logs (``log_period`` a multiple of the control period) come
    # paired already (runner._Decimator): no shift here.
    s = 1 if scenario.log_period in (0.0, scenario.task.period) else 0
    n = logs["state"].shape[1] - s
    t = logs["state_t"][:n] if s else logs["X_desired_t"][:n]
    return RunData(scenario, station, logs, s, t, logs["state"][:, s:], pose={})


def _arm_joints(plant) -> list[str] | None:
    """The arm's six joints of a robot on a base (Fig. 8.8's det J_arm), or
    None."""
    arm = [j for j in _one_dof_joints(plant) if not j.startswith("base_")]
    return arm if len(arm) == 6 and plant.num_velocities() > 6 else None


def derive(run: RunData, start: int = 0) -> tuple[dict, dict, np.ndarray]:
    """What every figure of ``run``'s samples is made of, sample by sample
    (a whole run, or a span of one whose first sample is the run's
    ``start``-th): (the series the plots draw, the per-sample columns the
    figures reduce (:func:`reduce_figures`), the contact points for the
    canopy's coverage grid)."""
    scenario, station = run.scenario, run.station
    plant = station.plant
    nq = plant.num_positions()
    t, x = run.t, run.x
    X_desired, F_desired = (
        run.reference_log("X_desired"),
        run.reference_log("F_desired"),
    )
    context = plant.CreateDefaultContext()
    tool = plant.GetFrameByName(scenario.task.operational_frame)
    sensor_frame = plant.GetFrameByName(scenario.task.sensor_frame)
    # (welded: T's pose in S is the same at every q; the default context's)
    X_TS = sensor_frame.CalcPose(context, tool)
    R_TS, p_TS_T = X_TS.rotation().matrix(), X_TS.translation()
    p_WT = np.zeros((3, t.size))
    R_WT = np.empty((t.size, 3, 3))
    for k in range(t.size):
        plant.SetPositions(context, x[:nq, k])
        X = tool.CalcPoseInWorld(context)
        p_WT[:, k] = X.translation()
        R_WT[k] = X.rotation().matrix()
    sigma = scenario.controller.motion_axes
    tracked = X_desired
    if scenario.controller.surface_following:  # the reference the law tracked
        tracked = surface_references(X_desired, p_WT, R_WT)
    pose = mx.tool_pose_errors(
        p_WT, R_WT, tracked, sigma, scenario.controller.task_rows
    )
    run.pose.update(pose)

    # Wrenches in the tool frame, as exerted on the environment (-F_env); the
    # sensor's [f; m] is about S's origin: the moment shifted to T.
    def in_T(F_S):
        f, m = -(R_TS @ F_S[:3]), -(R_TS @ F_S[3:])
        return np.vstack([f, m + np.cross(p_TS_T, f, axis=0)])

    f_true_T = in_T(run.state_log("wrench_true"))
    measured_S = run.state_log("wrench_measured")
    if "tare_state" in run.logs:  # what the controller read: less its zero
        measured_S = measured_S - run.state_log("tare_state")
    f_meas_T = in_T(measured_S)
    m = scenario.metrics
    in_contact = np.linalg.norm(f_true_T[:3], axis=0) > m.contact_threshold
    series = {
        "t": t, "e_p_T": pose["e_p_T"], "e_o_T": pose["e_o_T"],
        "e_p_W": pose["e_p_W"], "e_o_W": pose["e_o_W"], "f_true_T": f_true_T,
        "f_meas_T": f_meas_T, "F_desired_T": F_desired, "v": x[nq:], "p_WT": p_WT,
    }  # fmt: skip
    columns = {
        "t": t.copy(), "norm_p": pose["norm_p"], "norm_o": pose["norm_o"],
        "v_max": np.abs(x[nq:]).max(axis=0), "finite": np.isfinite(x).all(axis=0),
    }  # fmt: skip
    columns.update(speed_columns(plant, x[nq:]))
    if 0 in sigma:  # (the force figures': only with axes under force control)
        columns.update({"F_desired": F_desired.copy(), "f_true_T": f_true_T,
                        "f_meas_T": f_meas_T, "in_contact": in_contact})  # fmt: skip
    normals = None  # (the surface's, for the force figures only)
    canopy = station.canopy
    if 0 in sigma and station.surfaces:
        normals = np.tile(station.surfaces[0].normal_W, (t.size, 1))
    if 0 in sigma and canopy is not None:
        normals = canopy.normals(p_WT)
        columns["d"] = mx.path_deviations(p_WT, X_desired[:3])
    if normals is not None and t.size:
        columns["angle"] = mx.tool_normal_angles_deg(R_WT, normals)
        series["normal_angle_deg"] = columns["angle"]
        series["in_contact"] = in_contact
    path = _path_columns(scenario, plant, X_desired[:3], t, canopy)
    columns.update({k: v for k, v in path.items() if k != "t"})
    if (arm := _arm_joints(plant)) is not None:
        _, series["det_J_arm"] = det_J_arm(plant, tool, x[:nq], arm, start=start)
        columns["det_J_arm"] = series["det_J_arm"]
    return series, columns, p_WT[:, in_contact]


def speed_columns(plant, v) -> dict:
    """Per sample of the joint speeds ``v`` (nv × N): the largest |v_i| over
    joint i's velocity limit (the model's upper one, the limits being
    symmetric; a joint without a finite positive limit counts 0) and the
    index i of it: ``v_ratio``, ``v_ratio_at``."""
    limits = np.abs(plant.GetVelocityUpperLimits())
    limited = np.isfinite(limits) & (limits > 0)  # (the others: no limit)
    ratio = np.zeros(np.shape(v))
    ratio[limited] = np.abs(v[limited]) / limits[limited, None]
    if ratio.shape[0] == 0 or ratio.shape[1] == 0:
        n = ratio.shape[1]
        return {"v_ratio": np.zeros(n), "v_ratio_at": np.zeros(n, int)}
    at = np.argmax(ratio, axis=0)
    return {"v_ratio": ratio[at, np.arange(ratio.shape[1])], "v_ratio_at": at}


def speed_figures(ratio_max, n_over, n) -> dict:
    """The over-speed figures of metrics.json: the largest joint speed over
    its velocity limit, the share of the samples with one over its limit."""
    return {"joint_speed_limit_ratio_max": float(ratio_max),
            "joint_speed_over_limit_fraction": n_over / max(n, 1)}  # fmt: skip


def coverage_grid(station):
    """The canopy's coverage grid of the figures (the pad a 45 mm disc), or
    None without a canopy."""
    if station.canopy is None:
        return None
    return CoverageGrid(station.canopy, pad_radius=0.045)


def compute_metrics(
    scenario: Scenario,
    station: Station,
    logs: dict,
    wall: float,
    partial: bool,
    stopped: str | None = None,
    stream=None,
) -> tuple[dict, RunData]:
    """The run's figures (``metrics.json``, docs/metrics.md), and the aligned
    run with the derived series the plots draw (tool-frame errors and
    wrenches, joint speeds: ``RunData.series``).

    Args:
        scenario: the scenario that ran.
        station: its station (the plant's kinematics, the surfaces).
        logs: :func:`~opspace.diagrams.runner.collect_logs`'s dictionary.
        wall: wall-clock seconds of the simulation.
        partial: the run was interrupted or stopped.
        stopped: when and why Drake stopped it, or None.
        stream: the run's :class:`~opspace.diagrams.run_stream.StreamingFigures`
            (every control tick's, the logs decimated): the figures are its,
            the logs give the series only.
    """
    run = align(scenario, station, logs)
    t = run.t

    def torque():
        return mx.torque_figures(
            logs["tau"],
            logs.get("tau_jump_per_tick"),
            logs.get("tau_abs_max"),
            jumps=logs.get("tau_jump_figures"),
        )

    if stream is not None and stream.samples >= 2:  # every tick's figures
        if t.size >= 2:  # (the series of the decimated logs, for the plots)
            run.series.update(derive(run)[0])
            for stage in active_stages(scenario):
                stage.series(run)
        else:
            run.series["t"] = t
        return stream.figures(torque(), wall, partial, stopped), run
    if t.size < 2:  # stopped before its second control tick: no figures
        run.series["t"] = t
        return {
            "simulated_time_s": float(t[-1]) if t.size else 0.0,
            "real_time_factor": None,
            "partial": partial,
            "stopped": stopped,
            "warnings": ["the run stopped before its second control tick: no "
                         "figures"],
        }, run  # fmt: skip
    series, columns, points = derive(run)
    run.series.update(series)
    grid = coverage_grid(station)
    if grid is not None:
        grid.add(points)
    diagnostics = Diagnostics(logs["diagnostics"])
    counts = (float(np.mean(diagnostics.saturated > 0)),
              float(np.mean(diagnostics.safe_mode > 0)))  # fmt: skip
    metrics = reduce_figures(
        scenario, station, columns, grid, torque(), counts,
        lambda: [stage.metrics(run) for stage in active_stages(scenario)],
    )  # fmt: skip
    return finish(metrics, t[-1], wall, partial, stopped), run


def reduce_figures(scenario, station, columns, grid, torque, fractions,
                   stage_figures) -> dict:  # fmt: skip
    """The figures of a run from :func:`derive`'s columns (a whole run's, or
    its spans' end to end): ``grid`` the canopy's coverage grid (or None),
    ``torque`` :func:`~opspace.analysis.metrics.torque_figures`,
    ``fractions`` (saturated, safe mode) of the control ticks,
    ``stage_figures()`` the active stages' figures (a list of dicts)."""
    sigma = scenario.controller.motion_axes
    metrics = mx.pose_figures(columns["norm_p"], columns["norm_o"])
    metrics["joint_speed_max_rad_s"] = float(columns["v_max"].max())
    ratio = columns["v_ratio"]
    metrics.update(speed_figures(ratio.max(), np.count_nonzero(ratio > 1.0),
                                 ratio.size))  # fmt: skip
    metrics.update(torque)
    if 0 in sigma:
        metrics.update(_contact_figures(scenario, station, columns, grid, metrics))
    for figures in stage_figures():
        metrics.update(figures)
    if "det_J_arm" in columns:
        dets = columns["det_J_arm"][np.isfinite(columns["det_J_arm"])]
        metrics["det_J_arm_min_abs"] = float(np.abs(dets).min()) if dets.size else None
    metrics["simulated_time_s"] = float(columns["t"][-1])
    metrics["saturated_fraction"], metrics["safe_mode_fraction"] = fractions
    metrics["non_finite_state"] = bool(not columns["finite"].all())
    metrics["warnings"] = run_warnings(
        scenario, station.plant, metrics, columns=columns,
        speed_at=int(columns["v_ratio_at"][np.argmax(ratio)]),
    )  # fmt: skip
    return metrics


#: The keys that close metrics.json, in order: how the run ran.
TAIL = ("simulated_time_s", "real_time_factor", "saturated_fraction",
        "safe_mode_fraction", "non_finite_state", "partial", "stopped",
        "warnings")  # fmt: skip


def finish(metrics, t_end, wall, partial, stopped) -> dict:
    """:func:`reduce_figures`' figures and how the run ran, in
    metrics.json's order (:data:`TAIL` last)."""
    simulated = float(t_end)
    tail = {"simulated_time_s": simulated,
            "real_time_factor": simulated / wall if wall > 0 else None,
            "partial": partial, "stopped": stopped}  # fmt: skip
    out = {k: v for k, v in metrics.items() if k not in TAIL}
    for key in TAIL:
        out[key] = tail[key] if key in tail else metrics[key]
    return out


def _contact_figures(scenario, station, columns, grid, metrics) -> dict:
    """The force figures of a run with force-controlled axes: the force
    error, the band, contact loss; on a plate or the canopy the tool axis
    against the surface normal; on the canopy its own figures."""
    t, F_desired, in_contact = columns["t"], columns["F_desired"], columns["in_contact"]
    m = scenario.metrics
    out = mx.force_figures(
        t, columns["f_true_T"], F_desired, scenario.controller.motion_axes,
        settle_time=m.settle_time, band=m.force_band,
        contact_threshold=m.contact_threshold, f_measured_T=columns["f_meas_T"],
    )  # fmt: skip
    if station.canopy is not None:
        out.update(canopy_figures(columns, grid, scenario, metrics))
    if "angle" in columns:
        angles = columns["angle"]
        out["tool_normal_angle_max_deg"] = mx.tool_normal_angle_max_deg(
            None, None, in_contact, angles
        )
        if station.canopy is not None and in_contact.any():
            # after each landing has settled (the pad turns to the surface)
            settled = in_contact & mx.settled_after_landings(
                t, F_desired[2], in_contact, m.settle_time
            )
            out["tool_normal_angle_settled_max_deg"] = mx.tool_normal_angle_max_deg(
                None, None, settled, angles
            )
    return out


#: Above this share of the ticks, saturation is worth a warning.
SATURATION_WARNING = 0.05


def reach_bound(plant, frame_name: str) -> tuple[object, float] | None:
    """(the first body of the chain from the world to ``frame_name``, an
    upper bound on the frame's distance from that body's origin): the sum of
    the lengths of the chain's fixed offsets (every joint's frames on its
    parent and child, the frame's offset on its body). None when a joint on
    the way is not revolute (a prismatic or planar joint has no bound)."""
    context = plant.CreateDefaultContext()
    frame = plant.GetFrameByName(frame_name)
    body = frame.body()
    total = float(np.linalg.norm(frame.GetFixedPoseInBodyFrame().translation()))
    joints = {plant.get_joint(i).child_body().index(): plant.get_joint(i)
              for i in plant.GetJointIndices()}  # fmt: skip
    base = body
    while body.index() in joints:
        joint = joints[body.index()]
        if joint.type_name() == "weld" and joint.parent_body().index() == 0:
            break  # the body welded to the world: the base
        if joint.type_name() not in ("revolute", "weld"):
            return None
        for f in (joint.frame_on_parent(), joint.frame_on_child()):
            total += float(np.linalg.norm(f.GetFixedPoseInBodyFrame().translation()))
        body = base = joint.parent_body()
    del context
    return base, total


def run_warnings(scenario, plant, metrics: dict, p_desired=None, t=None,
                 canopy=None, columns=None, path=None,
                 speed_at=None) -> list[str]:  # fmt: skip
    """Questionable runs, said in words: a large share of saturated ticks,
    the safe mode, a reference that leaves the robot's reach (a fixed-base
    robot: the distance from its base body beyond the chain's length), a
    planned path that leaves the canopy's footprint (its x–y where the
    canopy has no surface: with ``surface_following`` the pad is then sent
    over the rim). The path from ``p_desired`` (3 × N, at the times ``t``,
    over ``canopy``), from :func:`derive`'s ``columns`` (``t``, ``off``,
    ``far``) or from their :func:`path_summary` ``path``. A joint faster
    than its velocity limit (``speed_at``: the velocity index of the
    fastest over its limit)."""
    if path is None:
        if columns is None:
            columns = _path_columns(scenario, plant, p_desired, t, canopy)
        path = path_summary(columns)
    off_t, off_fraction, farthest = path
    warnings = []
    if off_t is not None:
        warnings.append(
            f"the planned path leaves the canopy's footprint (x, y) from t = "
            f"{off_t:.2f} s, in {100 * off_fraction:.1f} % of the samples"
        )
    planned = metrics.get("base_planned_clearance_min_m")
    if planned is not None and planned < 0:
        warnings.append(
            f"the coverage job's planned base path passes {-1000 * planned:.0f} mm "
            "into the jig's box or the canopy's outline (coverage: base_clearance, "
            "preferred_reach, ridge_reach, turn_inset)"
        )
    touched = sum(
        metrics.get(k) or 0
        for k in ("base_collision_samples", "robot_canopy_collision_samples")
    )
    if touched:
        warnings.append(
            f"the robot touched the jig or the canopy (outside the pad) in {touched} "
            "samples (base_collision_samples, robot_canopy_collision_samples)"
        )
    speed = speed_warning(plant, metrics, speed_at)
    if speed is not None:
        warnings.append(speed)
    asked = metrics.get("base_command_top_speed_ratio_max")
    if asked is not None and asked > 1.0:
        warnings.append(
            f"the controller asked the base for up to {asked:.2f}× its top speed "
            f"in {100 * metrics['base_command_limited_fraction']:.2f} % of the "
            "samples (its servo took the top speed instead)"
        )
    tare = tare_warning(scenario)
    if tare is not None:
        warnings.append(tare)
    share = metrics.get("saturated_fraction") or 0.0
    if share > SATURATION_WARNING:
        warnings.append(
            f"the torques saturated in {100 * share:.1f} % of the control ticks"
        )
    safe = metrics.get("safe_mode_fraction") or 0.0
    if safe > 0:
        warnings.append(
            f"the controller was in safe mode (non-finite inputs) in "
            f"{100 * safe:.2f} % of the control ticks"
        )
    if farthest is not None:
        base, reach = reach_bound(plant, scenario.task.operational_frame)
        if farthest > reach:
            warnings.append(
                f"the reference leaves the robot's reach: {farthest:.3f} m from "
                f"{base.name()}, the arm reaches at most {reach:.3f} m"
            )
    return warnings


def speed_warning(plant, metrics, speed_at) -> str | None:
    """The warning of a joint beyond its velocity limit (the model's: the
    plant does not enforce it), or None."""
    ratio = metrics.get("joint_speed_limit_ratio_max")
    if ratio is None or not ratio > 1.0 or speed_at is None:
        return None
    joint = next((plant.get_joint(j) for j in plant.GetJointIndices()
                  if plant.get_joint(j).velocity_start() <= speed_at
                  < plant.get_joint(j).velocity_start()
                  + plant.get_joint(j).num_velocities()), None)  # fmt: skip
    name = joint.name() if joint is not None else f"velocity {speed_at}"
    unit = "m/s" if joint is not None and joint.type_name() == "prismatic" else "rad/s"
    limit = abs(plant.GetVelocityUpperLimits()[speed_at])
    share = 100 * metrics["joint_speed_over_limit_fraction"]
    return (
        f"{name} reached {ratio:.2f}× its velocity limit ({limit:g} {unit}; "
        f"the model's, which the simulation does not enforce): some joint over "
        f"its limit in {share:.2f} % of the samples"
    )


def path_summary(columns) -> tuple:
    """(the first time the planned path is off the canopy's footprint, the
    share of the samples it is, its farthest point from the base [m]) of
    :func:`derive`'s path columns (None where they say nothing)."""
    off, far = columns.get("off"), columns.get("far")
    off_t, off_fraction = None, 0.0
    if off is not None and off.any():
        off_t, off_fraction = float(columns["t"][np.argmax(off)]), float(off.mean())
    farthest = None
    if far is not None and np.isfinite(far).any():
        farthest = float(far[np.isfinite(far)].max())
    return off_t, off_fraction, farthest


def _path_columns(scenario, plant, p_desired, t, canopy) -> dict:
    """:func:`derive`'s path columns of the planned points ``p_desired``."""
    p_desired = np.asarray(p_desired, float)
    finite = np.isfinite(p_desired).all(axis=0)
    columns = {"t": t}
    if canopy is not None and t is not None:
        with np.errstate(invalid="ignore"):
            height = canopy.height(p_desired[0], p_desired[1])
        columns["off"] = finite & ~np.isfinite(height)
    if scenario.base is None and (bound := reach_bound(
            plant, scenario.task.operational_frame)) is not None:  # fmt: skip
        p_base = bound[0].EvalPoseInWorld(plant.CreateDefaultContext()).translation()
        columns["far"] = np.where(
            finite, np.linalg.norm(np.where(finite, p_desired, 0.0) - p_base[:, None],
                                   axis=0), np.nan)  # fmt: skip
    return columns

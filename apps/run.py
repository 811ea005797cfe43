"""``opspace run`` and ``opspace list``: run one scenario and report its figures.

``opspace run NAME_OR_FILE [--scenario_text YAML] [--out DIR] [--meshcat
[--wait]] [--duration S] [--seed N] [--print-scenario]`` loads the scenario
(any field can be overridden with ``--scenario_text``), builds its
diagram, simulates it with a progress bar, prints the metrics as a table
and writes, in DIR (default ``runs/NAME``): ``metrics.json``,
``log.npz``, ``*.png`` plots and a self-contained Meshcat replay
``replay.html``. A bad scenario stops before
anything is written. Ctrl-C stops the simulation early: what ran is still
written, with ``"partial": true``. So does a run that Drake stops (NaN in
an input port, a failed contact solve): ``"stopped"`` says when and why,
and the command exits with status 1.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.common.yaml import yaml_dump_typed
from pydrake.geometry import Meshcat
from pydrake.systems.analysis import Simulator

from opspace.analysis import metrics as mx
from opspace.diagrams.scenario import (
    Scenario,
    ScenarioError,
    apply_overrides,
    load_scenario,
    scenario_names,
    scenario_path,
)
from opspace.diagrams.station import Station, build_station

from . import plots


@dataclass
class RunResult:
    metrics: dict
    out_dir: Path | None
    station: Station
    logs: dict


class ProgressBar:
    """A one-line progress bar on stderr (a few plain lines when not a tty)."""

    def __init__(self, total: float, stream=None, width: int = 30):
        self.total, self.width = total, width
        self.stream = sys.stderr if stream is None else stream
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.start = time.perf_counter()
        self._last_decile = -1

    def update(self, t: float) -> None:
        fraction = min(t / self.total, 1.0) if self.total > 0 else 1.0
        wall = time.perf_counter() - self.start
        rtf = t / wall if wall > 0 else 0.0
        filled = int(round(self.width * fraction))
        line = (
            f"[{'#' * filled}{'.' * (self.width - filled)}] {100 * fraction:5.1f}% "
            f"t = {t:6.2f} / {self.total:.2f} s, real-time factor {rtf:4.2f}"
        )
        if self.tty:
            self.stream.write("\r" + line)
            self.stream.flush()
        elif int(fraction * 10) != self._last_decile:
            self._last_decile = int(fraction * 10)
            self.stream.write(line + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def simulate(
    station: Station, duration: float, progress=None, seed: int = 0
) -> tuple[Simulator, float, bool, str | None]:
    """Runs the station's diagram to ``duration``; (the simulator, whose
    context holds the logs, wall seconds, partial, and when and why Drake
    stopped the run early, or None).

    ``seed`` seeds every random source of the diagram (the sensor noise)."""
    simulator = Simulator(station.diagram)
    context = simulator.get_mutable_context()
    station.diagram.SetRandomContext(context, RandomGenerator(seed))
    station.plant.SetPositions(
        station.plant.GetMyMutableContextFromRoot(context), station.q0
    )
    if station.visualizer is not None:
        station.visualizer.StartRecording(False)
    simulator.Initialize()
    start = time.perf_counter()
    partial, stopped = False, None
    steps = max(int(np.ceil(duration / 0.05)), 1)
    try:
        for k in range(1, steps + 1):
            simulator.AdvanceTo(min(duration, k * duration / steps))
            if progress is not None:
                progress.update(context.get_time())
    except KeyboardInterrupt:
        partial = True
    except RuntimeError as error:
        # Drake stops a diverging run itself (NaN in an input port, a contact
        # solver that fails): keep what ran and say why.
        partial = True
        lines = str(error).strip().splitlines()
        message = lines[0].rstrip(".") if lines else type(error).__name__
        stopped = f"at t = {context.get_time():.4f} s: {message}"
    finally:
        if progress is not None:
            progress.close()
    wall = time.perf_counter() - start
    if station.visualizer is not None:
        station.visualizer.StopRecording()
        station.visualizer.PublishRecording()
    return simulator, wall, partial, stopped


def collect_logs(station: Station, simulator: Simulator) -> dict:
    context = simulator.get_context()
    logs = {}
    for name, sink in station.loggers.items():
        log = sink.FindLog(context)
        logs[name] = log.data().copy()
        logs[f"{name}_t"] = log.sample_times().copy()
    return logs


def compute_metrics(
    scenario: Scenario,
    station: Station,
    logs: dict,
    wall: float,
    partial: bool,
    stopped: str | None = None,
) -> tuple[dict, dict]:
    """The run's figures, and the derived series the plots draw."""
    plant = station.plant
    nq = plant.num_positions()
    # Alignment. The loggers publish at t_k before the discrete updates at
    # t_k, and the discrete plant's (sampled) output ports still report the
    # state sampled at its last update, x(t_{k-1}); the controller's and the
    # sensor's state outputs are likewise those computed at t_{k-1}, while a
    # reference's output is its value at t_k. So plant, controller and sensor
    # sample k belong to time t_{k-1}, with reference sample k - 1.
    n = logs["state"].shape[1] - 1
    t = logs["state_t"][:n]
    x = logs["state"][:, 1:]
    aligned = {
        "X_desired": logs["X_desired"][:, :n],
        "F_desired": logs["F_desired"][:, :n],
        "wrench_true": logs["wrench_true"][:, 1:],
        "wrench_measured": logs["wrench_measured"][:, 1:],
    }
    context = plant.CreateDefaultContext()
    tool = plant.GetFrameByName(scenario.controller.operational_frame)
    sensor_frame = plant.GetFrameByName(scenario.controller.sensor_frame)
    p_WT = np.zeros((3, t.size))
    R_WT = []
    R_TS = None
    for k in range(t.size):
        plant.SetPositions(context, x[:nq, k])
        X = tool.CalcPoseInWorld(context)
        p_WT[:, k] = X.translation()
        R_WT.append(X.rotation().matrix())
        if R_TS is None:
            R_TS = sensor_frame.CalcPose(context, tool).rotation().matrix()
    sigma = scenario.controller.motion_axes
    pose = mx.tool_pose_errors(p_WT, R_WT, aligned["X_desired"], sigma)
    metrics = {
        "position_error_max_m": pose["position_error_max_m"],
        "position_error_rms_m": pose["position_error_rms_m"],
        "orientation_error_max_rad": pose["orientation_error_max_rad"],
        "joint_speed_max_rad_s": float(np.abs(x[nq:]).max()),
    }
    metrics.update(mx.torque_figures(logs["tau"]))

    # Wrenches in the tool frame, as exerted on the environment (-F_env).
    def to_T(F_S):
        R6 = np.zeros((6, 6))
        R6[:3, :3] = R6[3:, 3:] = R_TS
        return -(R6 @ F_S)

    # The sensor's [f; m] is about S's origin; shift the moment to T.
    context_T = plant.CreateDefaultContext()
    p_TS_T = sensor_frame.CalcPose(context_T, tool).translation()

    def shift_to_T(F_T_at_S):
        f, m = F_T_at_S[:3], F_T_at_S[3:]
        return np.vstack([f, m + np.cross(p_TS_T, f, axis=0)])

    f_true_T = shift_to_T(to_T(aligned["wrench_true"]))
    f_meas_T = shift_to_T(to_T(aligned["wrench_measured"]))
    series = {
        "t": t,
        "e_p_T": pose["e_p_T"],
        "e_o_T": pose["e_o_T"],
        "f_true_T": f_true_T,
        "f_meas_T": f_meas_T,
        "F_desired_T": aligned["F_desired"],
        "v": x[nq:],
    }
    force_axes = [i for i in range(6) if sigma[i] == 0]
    if force_axes:
        m = scenario.metrics
        metrics.update(
            mx.force_figures(
                t,
                f_true_T,
                aligned["F_desired"],
                sigma,
                settle_time=m.settle_time,
                band=m.force_band,
                contact_threshold=m.contact_threshold,
                f_measured_T=f_meas_T,
            )
        )
        in_contact = np.linalg.norm(f_true_T[:3], axis=0) > m.contact_threshold
        normals = [station.surfaces[0][2]] * t.size if station.surfaces else []
        if normals:
            metrics["tool_normal_angle_max_deg"] = mx.tool_normal_angle_max_deg(
                R_WT, normals, in_contact
            )
    simulated = float(t[-1]) if t.size else 0.0
    metrics["simulated_time_s"] = simulated
    metrics["real_time_factor"] = simulated / wall if wall > 0 else None
    metrics["saturated_fraction"] = float(np.mean(logs["diagnostics"][14] > 0))
    metrics["partial"] = partial
    metrics["stopped"] = stopped
    return metrics, series


def run(
    scenario: Scenario,
    name: str,
    out_dir: Path | None,
    *,
    meshcat: Meshcat | None = None,
    record: bool = True,
    progress: bool = True,
    plots_on: bool = True,
) -> RunResult:
    """Builds, simulates and reports one (validated) scenario."""
    if record and meshcat is None:
        meshcat = Meshcat()
    if meshcat is not None:
        from opspace.apps.view import configure_scene
        from opspace.diagrams.robots import get_robot

        configure_scene(meshcat, get_robot(scenario.robot))
    station = build_station(scenario, meshcat=meshcat if record else None)
    bar = ProgressBar(scenario.duration) if progress else None
    simulator, wall, partial, stopped = simulate(
        station, scenario.duration, bar, seed=scenario.seed
    )
    logs = collect_logs(station, simulator)
    metrics, series = compute_metrics(scenario, station, logs, wall, partial, stopped)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "metrics.json").write_text(
            json.dumps(_strict_json(metrics), indent=2, allow_nan=False) + "\n"
        )
        np.savez_compressed(
            out_dir / "log.npz",
            **logs,
            **{f"derived_{k}": v for k, v in series.items()},
        )
        if plots_on:
            write_plots(scenario, station, name, out_dir, logs, series)
        if record and meshcat is not None:
            (out_dir / "replay.html").write_text(meshcat.StaticHtml())
    return RunResult(metrics=metrics, out_dir=out_dir, station=station, logs=logs)


def _strict_json(value):
    """NaN and ±inf (a run that stopped, a metric with no data) as null, so
    that metrics.json is JSON for any reader, not only Python's."""
    if isinstance(value, dict):
        return {k: _strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_strict_json(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def write_plots(scenario, station, name, out_dir, logs, series) -> None:
    plant = station.plant
    t = series["t"]
    joints = [
        plant.get_joint(i).name()
        for i in plant.GetJointIndices()
        if plant.get_joint(i).num_velocities() == 1
    ]
    plots.plot_tracking(out_dir, t, series["e_p_T"], series["e_o_T"], name)
    plots.plot_joint_speeds(out_dir, t, series["v"], joints, name)
    limits = station.controller._effort_limit
    plots.plot_torques(out_dir, logs["tau_t"], logs["tau"], limits, joints, name)
    axes = [i for i in range(6) if scenario.controller.motion_axes[i] == 0]
    if axes:
        plots.plot_force(
            out_dir,
            t,
            series["F_desired_T"],
            series["f_true_T"],
            series["f_meas_T"],
            axes,
            name,
        )


def format_metrics(metrics: dict) -> str:
    """The metrics as an aligned two-column table."""
    width = max(len(k) for k in metrics)
    lines = []
    for key, value in metrics.items():
        if isinstance(value, float):
            text = f"{value:.6g}"
        else:
            text = str(value)
        lines.append(f"  {key:<{width}}  {text}")
    return "\n".join(lines)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", help="a scenario name (opspace list) or a file")
    parser.add_argument("--scenario_text", help="YAML overriding any field")
    parser.add_argument("--out", help="output folder (default runs/NAME)")
    parser.add_argument(
        "--meshcat", action="store_true", help="watch live in Meshcat (prints the URL)"
    )
    parser.add_argument(
        "--wait",
        action="store_true",
        help="with --meshcat: keep Meshcat open after the run (its animation "
        "controls replay the run) until Ctrl-C",
    )
    parser.add_argument("--duration", type=float, help="override the duration [s]")
    parser.add_argument("--seed", type=int, help="override the noise seed")
    parser.add_argument(
        "--no-replay", action="store_true", help="skip the Meshcat recording (faster)"
    )
    parser.add_argument(
        "--print-scenario",
        action="store_true",
        help="print the scenario with every key (after the overrides) as YAML "
        "and stop: a starting point for a scenario file",
    )


def main(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario, args.scenario_text)
    overrides = []
    if args.duration is not None:
        overrides.append(f"duration: {args.duration!r}")
    if args.seed is not None:
        overrides.append(f"seed: {args.seed}")
    if overrides:
        scenario = apply_overrides(scenario, "\n".join(overrides), "--duration/--seed")
    if args.print_scenario:
        print(yaml_dump_typed(scenario), end="")
        return 0
    if args.wait and not args.meshcat:
        raise ValueError("--wait keeps the live Meshcat open: it needs --meshcat")
    name = _name(args.scenario)
    out_dir = Path(args.out) if args.out else Path("runs") / name
    # Everything that can be wrong with the scenario fails in build_station,
    # before run() creates the output folder.
    meshcat = None
    if args.meshcat:
        meshcat = Meshcat()
        print(f"meshcat  {meshcat.web_url()}")
    result = run(scenario, name, out_dir, meshcat=meshcat, record=not args.no_replay)
    print(f"scenario {name}: {scenario.description}")
    print(format_metrics(result.metrics))
    replay = "" if args.no_replay else ", replay.html"
    print(f"wrote    {out_dir}/ (metrics.json, log.npz, *.png{replay})")
    if result.metrics["stopped"] is not None:
        print(
            f"opspace run: the simulation stopped {result.metrics['stopped']}; "
            f"what ran is written to {out_dir}/",
            file=sys.stderr,
        )
    if args.wait:
        _wait_for_ctrl_c(meshcat)
    return 1 if result.metrics["stopped"] is not None else 0


def _wait_for_ctrl_c(meshcat: Meshcat) -> None:
    """Keeps the process, hence the Meshcat server, alive until Ctrl-C."""
    print(
        f"waiting  {meshcat.web_url()} stays open (Animations: play the run); "
        "Ctrl-C to quit",
        flush=True,
    )
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        print()


def _name(name_or_file: str) -> str:
    path = scenario_path(name_or_file)
    stem = path.name
    return (
        stem[: -len(".scenario.yaml")] if stem.endswith(".scenario.yaml") else path.stem
    )


def list_main(args: argparse.Namespace) -> int:
    for name in scenario_names():
        scenario = load_scenario(name)
        print(f"{name:<28} {scenario.description}")
    return 0


def list_arguments(parser: argparse.ArgumentParser) -> None:
    del parser


__all__ = ["ScenarioError", "run", "simulate", "compute_metrics"]

"""``opspace bench``: controller cost per tick and simulation speed.

Measured in one run, on this machine, so that the ratios compare like with
like:

* the cost of one ``OperationalSpaceController`` update (the whole tick: model
  update, Λ, J̄, μ, p, the law, the null-space projection and the velocity
  dual) for the 6-joint PUMA
  and the 9-joint PUMA on the XR4000, at random states;
* in the same run, the cost of Drake's C++ ``InverseDynamicsController`` (a
  joint-space computed-torque law: M(q) (kp e + kd ė) + C q̇ - τ_g) on the
  same plants, evaluated from Python the same way, and the ratio;
* the real-time factor of the shipped scenarios (short runs, no replay);
* the time of the chapter-4 identification of the PUMA 560.

Medians and 99th percentiles over many samples; these machines are shared,
so read the ratios rather than the absolute numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.controllers import InverseDynamicsController

from opspace.analysis.validation import ConfigError
from opspace.apps.progress import Progress
from opspace.diagrams.robots import get_robot, make_robot_plant
from opspace.systems.operational_space_controller import (
    OperationalSpaceController,
    OperationalSpaceControllerConfig,
)


def _stats(samples_ns) -> dict:
    us = np.asarray(samples_ns, dtype=float) / 1e3
    return {"median_us": float(np.median(us)), "p99_us": float(np.percentile(us, 99))}


def _random_states(plant, robot: str, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q0 = get_robot(robot).pose(plant, "home")
    n = plant.num_positions()
    q = q0 + rng.normal(scale=0.2, size=(count, n))
    v = rng.normal(scale=0.3, size=(count, plant.num_velocities()))
    return np.hstack([q, v])


def _time_ticks(plant, robot, count, state_port, context, tick, warm_up=50) -> dict:
    """Times ``tick()`` at ``count`` random states fixed on ``state_port``
    (the fixing itself is not timed; the first ``warm_up`` are dropped)."""
    samples = []
    for k, x in enumerate(_random_states(plant, robot, count + warm_up, seed=1)):
        state_port.FixValue(context, x)
        start = time.perf_counter_ns()
        tick()
        elapsed = time.perf_counter_ns() - start
        if k >= warm_up:
            samples.append(elapsed)
    return _stats(samples)


def bench_osf(robot: str, count: int) -> dict:
    plant = make_robot_plant(robot)
    config = OperationalSpaceControllerConfig(motion_axes=[1, 1, 0, 1, 1, 1])
    dut = OperationalSpaceController(plant, config)
    context = dut.CreateDefaultContext()
    X_d = RigidTransform([0.8, 0.15, 0.2])
    dut.GetInputPort("X_WT_desired").FixValue(context, X_d)
    for name in ("V_WT_desired", "A_WT_desired"):
        dut.GetInputPort(name).FixValue(context, np.zeros(6))
    dut.GetInputPort("F_desired").FixValue(context, [0, 0, 10.0, 0, 0, 0])
    dut.GetInputPort("wrench_measured").FixValue(context, [0, 0, -9.0, 0, 0, 0])
    return _time_ticks(
        plant, robot, count, dut.GetInputPort("estimated_state"), context,
        lambda: dut.EvalUniquePeriodicDiscreteUpdate(context),
    )  # fmt: skip


def bench_inverse_dynamics(robot: str, count: int) -> dict:
    plant = make_robot_plant(robot)
    n = plant.num_velocities()
    dut = InverseDynamicsController(
        plant, kp=np.full(n, 100.0), ki=np.zeros(n), kd=np.full(n, 20.0),
        has_reference_acceleration=False,
    )  # fmt: skip
    context = dut.CreateDefaultContext()
    dut.get_input_port_desired_state().FixValue(context, np.zeros(2 * n))
    output = dut.get_output_port_control()
    return _time_ticks(
        plant, robot, count, dut.get_input_port_estimated_state(), context,
        lambda: output.Eval(context),
    )  # fmt: skip


def bench_scenarios(durations: dict) -> dict:
    from opspace.apps.run import run
    from opspace.diagrams.scenario import apply_overrides, load_scenario

    out = {}
    for name, duration in durations.items():
        scenario = apply_overrides(
            load_scenario(name), f"duration: {duration}", "bench"
        )
        result = run(scenario, name, None, record=False, progress=False, plots_on=False)
        out[name] = {
            "simulated_s": duration,
            "real_time_factor": result.metrics["real_time_factor"],
        }
    return out


#: The 9-joint path of the method table: the suite's wrist path with the
#: base's joints at rest (every joint torque controlled).
_WRIST_9 = (
    "robot: puma560_xr4000\ninitial: {q: [0, 0, 0, 10, -40, 140, 20, 30, -10]}\n"
    "trajectory: !JointPath {start_time: 0.2, duration: 3.0, "
    "q_end: [0, 0, 0, -10, -50, 130, 25, -30, 10]}\n"
)
#: the handler's singularities on the 9-joint robot (its factors name the
#: arm's joints 4..9: the straight wrist is s8, as canopy_wrist_crossing)
_HANDLER_9 = (
    "singularity_handler: {singularities: [{name: wrist, factor: s8, "
    "threshold: 0.1, type: 2, frame: link4, lost_row: wx, joint: joint4, "
    "gain: 400.0}]}\n"
)


def bench_methods(duration: float = 1.5, methods=None) -> dict:
    """The controller stack's cost per tick for every handling method, on
    the suite's wrist path (6 joints), the same with the base's joints (9)
    and with virtual joints (6 + 4), run in this process one after the
    other: the stack's Python callbacks per tick timed in the run (median,
    p99 µs; Drake's DiffIK + IDC in C++ timed alone), and the QP's own
    solve (update + OSQP) and iterations."""
    from opspace.apps import compare_suite as cs
    from opspace.apps.cost_map import _Timers
    from opspace.apps.run import run
    from opspace.diagrams.scenario import load_scenario

    out: dict = {}
    for method in methods or cs.METHODS:
        for joints in ("6", "9"):
            if joints == "9" and method in ("virtual", "drake_diffik"):
                continue
            base, text = cs.scenario_text(cs.Pair("wrist", method), 1.05)
            if joints == "9":
                text = _WRIST_9 + "---\n" + cs.METHODS[method]
                if method.startswith("handler"):
                    text += "---\n" + _HANDLER_9
            key = f"{method} ({'6 + 4' if method == 'virtual' else joints} joints)"
            scenario = load_scenario(base, text + f"\n---\nduration: {duration}")
            with _Timers(record_calls=True) as timers:
                result = run(scenario, "bench", None, record=False, progress=False,
                             plots_on=False)  # fmt: skip
            costs = cs._stack_tick_costs(result, timers)
            if method == "drake_diffik":
                costs = cs._cxx_tick_costs(scenario)
            entry = _stats(1e3 * costs)
            if method == "qp":
                qp = _qp_workspace(result)
                entry["qp_solve"] = _stats(1e9 * np.asarray(qp.durations))
                entry["qp_iterations_median"] = float(np.median(qp.iterations))
                entry["qp_iterations_p99"] = float(np.percentile(qp.iterations, 99))
                entry["qp_unsolved"] = qp.failures
            out[key] = entry
    return out


def _qp_workspace(result):
    """The QP workspace of a finished run (the controller's cache entry in
    the run's own context)."""
    controller = result.run.stack.controller
    root = result.simulator.get_context()
    return controller._qp.Eval(controller.GetMyContextFromRoot(root))


#: The scenarios the bench times and maps, and their spans [s].
BENCH_SPANS = {"free_motion": 2.0, "force_steps_fixed_base": 1.0, "canopy_strip": 4.0}


def bench(count: int = 2000, scenarios: bool = True, sweep: bool = False,
          long=None, methods: bool = True, cost_maps=None) -> dict:  # fmt: skip
    from opspace.analysis.osf_compiled import compile_all

    report: dict = {"controller_update": {}, "law_compile_s": compile_all()}
    for robot, joints in (("puma560", 6), ("puma560_xr4000", 9)):
        osf = bench_osf(robot, count)
        idc = bench_inverse_dynamics(robot, count)
        report["controller_update"][f"{joints}_joints"] = {
            "robot": robot,
            "osf": osf,
            "drake_inverse_dynamics_controller": idc,
            "ratio_median": osf["median_us"] / idc["median_us"],
        }
    report["target"] = (
        "OSF update at 9 joints: median <= 50 us and <= 8x Drake's IDC "
        "in the same run (issue 22)"
    )
    from opspace.apps.identify import identify_robot

    start = time.perf_counter()
    identify_robot("puma560")
    report["identify_puma560_s"] = time.perf_counter() - start
    if methods:
        report["methods"] = bench_methods()
    if scenarios:
        report["scenarios"] = bench_scenarios(BENCH_SPANS)
        report["cost_map"] = bench_cost_map(
            parse_cost_maps(f"{name}={s}" for name, s in BENCH_SPANS.items())
        )
    if cost_maps:  # the scenarios asked for by name or file (--cost-map)
        report.setdefault("cost_map", {}).update(bench_cost_map(cost_maps))
    if sweep:
        report["sweep"] = bench_sweep()
    if long:  # one run a duration, shortest first (a cost-growth table)
        report["long_runs"] = [bench_long(d) for d in sorted(long)]
    return report


def bench_sweep(points: int = 8, duration: float = 1.0) -> dict:
    """Wall time of a sweep of ``points`` short free_motion runs on 1 and on
    2 local Dask workers (cluster start included), and the speed-up."""
    import tempfile
    from pathlib import Path

    from opspace.apps import sweep as sw

    values = ",".join(str(30 + 2 * i) for i in range(points))
    out = {}
    for workers in (1, 2):
        parameters = [sw.parse_set(f"controller.natural_frequency={values}")]
        grid = sw.make_points(parameters, f"duration: {duration}")
        sw.resolve("free_motion", grid)
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            sw.sweep("free_motion", grid, Path(folder), workers=workers,
                     record=False, stream=open(os.devnull, "w"))  # fmt: skip
            out[f"{workers}_workers_s"] = time.perf_counter() - start
    out["points"], out["simulated_s_each"] = points, duration
    out["speedup"] = out["1_workers_s"] / out["2_workers_s"]
    return out


def long_run_statistics(log: dict, metrics: dict, window: float = 60.0) -> dict:
    """The normal force's error against its reference in the first and the
    last ``window`` seconds of contact after the settle time (a run shorter
    than two windows: its two halves): mean |e|, its standard deviation and
    max |e| [N]; and whether any sample is NaN."""
    t = log["derived_t"]
    f = log["derived_f_true_T"][2]
    F_d = log["derived_F_desired_T"][2]
    start = (metrics.get("first_contact_s") or 0.0) + 3.0
    window = min(window, max((t[-1] - start) / 2, 2 * (t[1] - t[0])))
    error = np.abs(f - F_d)

    def stats(mask):
        e = error[mask]
        return {"mean_N": float(e.mean()), "std_N": float(e.std()),
                "max_N": float(e.max()), "samples": int(e.size)}  # fmt: skip

    first = (t >= start) & (t < start + window)
    last = t >= t[-1] - window
    out = {"first_minute": stats(first), "last_minute": stats(last),
           "window_s": float(window)}  # fmt: skip
    out["mean_ratio_last_over_first"] = (
        out["last_minute"]["mean_N"] / out["first_minute"]["mean_N"]
    )
    out["any_nan"] = bool(
        any(np.isnan(v).any() for k, v in log.items() if not k.startswith("derived_"))
    )
    return out


def bench_long(duration: float = 600.0, log_period: float = 0.01,
               out: str = "runs/bench_long") -> dict:  # fmt: skip
    """A long polishing run in a child process: canopy_strip for
    ``duration`` s with the sweep in place (its drift along the canopy
    off, so that the first and the last minute polish under the same
    conditions; the canopy placed so that it polishes 10 cm nearer its
    ridge than the job's start), the sensor's zero without its drift (its
    power-on offset, tared, and its noise kept), logs every ``log_period``
    s, outputs in ``out``. Its peak RSS (getrusage of the child), real-time
    factor and :func:`long_run_statistics`.

    Why no drift: the strip tares once, before it lands, and the job
    re-tares in free air every 24 s (docs/canopy.md); polishing in place
    with the drifting zero, the moment loop tilts the pad off the normal
    (1° to 17° in 800 s), the wrist goes straight at about 840 s and the
    plain law loses the canopy (docs/reliability.md)."""
    import shutil
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    folder = Path(out)
    if folder.exists():
        shutil.rmtree(folder)
    command = [
        sys.executable, "-m", "opspace.apps", "run", "canopy_strip",
        "--duration", str(duration), "--no-replay", "--out", str(folder),
        "--scenario_text",
        f"{{log_period: {log_period}, trajectory: {{velocity: [0.0, 0.0, 0.0]}}, "
        # 10 cm nearer the ridge than the job's start, so that the ±12 cm
        # sinusoid stays on the canopy (from the start, 0.30 m from the rim
        # there, it crossed the rim; further along, at x = -0.6 m, the arm
        # settled with its wrist 13° from straight and lost the canopy at
        # 331 s when it went straight)
        "environment: {canopy: {tool_over: [-0.9, -0.1]}}, "
        "sensor: {drift_rate: [0, 0, 0, 0, 0, 0], drift_std: [0, 0, 0, 0, 0, 0]}}",
    ]  # fmt: skip
    start = time.perf_counter()
    with tempfile.TemporaryFile() as err:  # (a pipe could fill and block it)
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(child.pid, 0)  # this child's own peak RSS
        wall = time.perf_counter() - start
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode != 0:
            err.seek(0)
            tail = err.read().decode(errors="replace").strip()[-500:]
            raise RuntimeError(f"bench --long {duration:g}: the run failed: {tail}")
    peak_kb = usage.ru_maxrss
    metrics = json.loads((folder / "metrics.json").read_text())
    with np.load(folder / "log.npz") as data:
        log = {k: data[k] for k in data.files}
    report = {"scenario": "canopy_strip (sweep in place, zero without drift)",
              "simulated_s": duration, "log_period_s": log_period,
              "kept_log_period_s": float(np.median(np.diff(log["state_t"]))),
              "out": str(folder), "peak_rss_MB": peak_kb / 1024.0,
              "wall_s": wall,
              "real_time_factor": metrics["real_time_factor"],
              "contact_lost": metrics.get("contact_lost")}  # fmt: skip
    report.update(long_run_statistics(log, metrics))
    return report


def bench_cost_map(asked: dict) -> dict:
    """The cost map of each scenario over its span: ``asked`` maps a name
    to (its Scenario, seconds), as :func:`parse_cost_maps` gives."""
    from opspace.apps.cost_map import cost_map

    out = {}
    for name, (scenario, seconds) in asked.items():
        print(f"cost map: {name}, {seconds:g} s simulated", file=sys.stderr,
              flush=True)  # fmt: skip
        bar = None  # (made at the first step: its rate is the simulation's)

        def progress(t, seconds=seconds):
            nonlocal bar
            if bar is None:
                bar = Progress(seconds)
            bar.update(t)

        out[name] = cost_map(scenario, seconds, progress=progress)
        if bar is not None:
            bar.close()
    return out


#: --cost-map's default span [s] and its bounds
COST_MAP_SECONDS, COST_MAP_MAX_SECONDS = 10.0, 3600.0


def parse_cost_maps(items) -> dict:
    """``NAME[=SECONDS]`` items (--cost-map) as {name: (scenario, seconds)},
    each scenario loaded (a ConfigError names the bad item); the span must
    be a number in (0, 3600] s (default 10), and at most the scenario's
    duration."""
    from opspace.diagrams.scenario import load_scenario

    out = {}
    for item in items or ():
        name, sep, text = item.rpartition("=")
        if not sep:
            name, text = item, str(COST_MAP_SECONDS)
        try:
            seconds = float(text)
        except ValueError:
            raise ConfigError(
                f"--cost-map {item!r}: SECONDS must be a number, got {text!r}"
            ) from None
        if not (math.isfinite(seconds) and 0 < seconds <= COST_MAP_MAX_SECONDS):
            raise ConfigError(
                f"--cost-map {item!r}: SECONDS must be in (0, 3600], got {text}"
            )
        if not name:
            raise ConfigError(f"--cost-map {item!r}: give a scenario name or file")
        try:
            scenario = load_scenario(name)
        except ConfigError as error:
            raise ConfigError(f"--cost-map {item!r}: {error}") from None
        out[name] = (scenario, min(seconds, scenario.duration))
    return out


def format_report(report: dict) -> str:
    lines = ["controller update (one tick), µs        median      p99"]
    for key, entry in report["controller_update"].items():
        osf, idc = entry["osf"], entry["drake_inverse_dynamics_controller"]
        lines.append(
            f"  OSF, {key:<10} ({entry['robot']:<14}) "
            f"{osf['median_us']:8.1f} {osf['p99_us']:8.1f}"
        )
        lines.append(
            f"  Drake IDC, {key:<10}                  "
            f"{idc['median_us']:8.1f} {idc['p99_us']:8.1f}   "
            f"ratio OSF/IDC {entry['ratio_median']:.1f}"
        )
    lines.append(f"  target: {report['target']}")
    lines.append(
        f"the law's kernels compiled (or loaded) in {report['law_compile_s']:.1f} s"
    )
    if "methods" in report:
        lines.append("controller stack per tick, every handling method (wrist path), µs"
                     "   median      p99")  # fmt: skip
        for key, e in report["methods"].items():
            lines.append(f"  {key:<34} {e['median_us']:8.0f} {e['p99_us']:8.0f}")
            if "qp_solve" in e:
                solve = e["qp_solve"]
                lines.append(
                    f"    its QP (update + OSQP)             {solve['median_us']:8.0f}"
                    f" {solve['p99_us']:8.0f}   iterations median "
                    f"{e['qp_iterations_median']:.0f}, p99 "
                    f"{e['qp_iterations_p99']:.0f}, unsolved {e['qp_unsolved']}"
                )
    lines.append(
        f"opspace identify puma560: {report['identify_puma560_s']:.1f} s "
        "(target: under 30 s)"
    )
    if "scenarios" in report:
        lines.append("simulation speed (no replay)")
        for name, entry in report["scenarios"].items():
            lines.append(
                f"  {name:<26} {entry['simulated_s']:.1f} s simulated, "
                f"real-time factor {entry['real_time_factor']:.2f}"
            )
    if "sweep" in report:
        e = report["sweep"]
        lines.append(
            f"opspace sweep, {e['points']} free_motion points of "
            f"{e['simulated_s_each']:.1f} s: {e['1_workers_s']:.1f} s on 1 worker, "
            f"{e['2_workers_s']:.1f} s on 2 (speed-up {e['speedup']:.2f})"
        )
    for e in report.get("long_runs", []):
        a, b = e["first_minute"], e["last_minute"]
        lines.append(
            f"long run: {e['scenario']} {e['simulated_s']:g} s (log_period "
            f"{e['log_period_s']:g} s, the logs keep every "
            f"{e['kept_log_period_s']:g} s; the figures every tick's): "
            f"{e['wall_s']:.0f} s wall, peak RSS "
            f"{e['peak_rss_MB']:.0f} MB, real-time factor "
            f"{e['real_time_factor']:.2f}, NaN: {e['any_nan']}, contact lost: "
            f"{e['contact_lost']}"
        )
        lines.append(
            f"  |normal force error| first {e['window_s']:g} s mean "
            f"{a['mean_N']:.3f} N (std {a['std_N']:.3f}, max {a['max_N']:.2f}), "
            f"last {e['window_s']:g} s mean {b['mean_N']:.3f} N (std "
            f"{b['std_N']:.3f}, max {b['max_N']:.2f}); ratio "
            f"{e['mean_ratio_last_over_first']:.3f}"
        )
    if "cost_map" in report:
        from opspace.apps.cost_map import format_cost_map

        lines.append("where the time goes (wall µs per simulated ms)")
        for name, entry in report["cost_map"].items():
            lines.extend(format_cost_map(name, entry))
    return "\n".join(lines)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print JSON instead")
    parser.add_argument(
        "--samples",
        type=int,
        default=2000,
        help="timed ticks per controller (default 2000)",
    )
    parser.add_argument(
        "--no-scenarios", action="store_true", help="skip the simulation-speed runs"
    )
    parser.add_argument(
        "--no-methods", action="store_true",
        help="skip the per-tick cost of every handling method",
    )  # fmt: skip
    parser.add_argument(
        "--sweep", action="store_true",
        help="also time a sweep of 8 short points on 1 and 2 Dask workers",
    )  # fmt: skip
    parser.add_argument(
        "--long", type=float, metavar="SECONDS", default=None, nargs="+",
        help="also run canopy_strip this long (e.g. 600; several: a "
        "cost-growth table, e.g. 10 60 600), each in a child process: wall "
        "time, peak RSS, force statistics of its first and last minute",
    )  # fmt: skip
    parser.add_argument(
        "--cost-map", metavar="NAME[=SECONDS]", action="append", default=None,
        help="also map where the time of this scenario's run goes (a name or "
        "a .scenario.yaml file; its first SECONDS, default 10, at most its "
        "duration; repeatable): "
        "each Python system's µs per simulated ms, the rest, the plant alone",
    )  # fmt: skip


def main(args: argparse.Namespace) -> int:
    if not 10 <= args.samples <= 1_000_000:
        raise ConfigError(f"--samples must be in [10, 1e6], got {args.samples}")
    for value in args.long or ():
        if not (math.isfinite(value) and 10 <= value <= 7200):
            raise ConfigError(f"--long must be in [10, 7200] s, got {value:g}")
    cost_maps = parse_cost_maps(args.cost_map)  # (before anything is timed)
    report = bench(args.samples, scenarios=not args.no_scenarios, sweep=args.sweep,
                   long=args.long, methods=not args.no_methods,
                   cost_maps=cost_maps)  # fmt: skip
    print(json.dumps(report, indent=2) if args.json else format_report(report))
    return 0

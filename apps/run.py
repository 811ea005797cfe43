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
import contextlib
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed
from pydrake.geometry import Meshcat

from opspace.diagrams.run_metrics import compute_metrics
from opspace.diagrams.run_plots import write_plots
from opspace.diagrams.run_stream import streams
from opspace.diagrams.runner import (
    LOG_SAMPLES_MAX,
    RunDiagram,
    build_run,
    collect_logs,
    kept_log_period,
    simulate,
)
from opspace.diagrams.scenario import (
    ConfigError,
    Scenario,
    apply_overrides,
    load_scenario,
    scenario_path,
)

from . import signals
from .job_progress import CanopyProgress
from .meshcat_server import DEFAULT_HOST, add_host_argument, start_meshcat
from .outputs import check_folder, safe_name
from .progress import Progress


@dataclass
class RunResult:
    metrics: dict
    out_dir: Path | None
    run: RunDiagram
    logs: dict
    series: dict  # the derived series the plots draw (tool-frame errors, ...)
    simulator: object = None  # the finished run's Simulator (its context)


def run(
    scenario: Scenario,
    name: str,
    out_dir: Path | None,
    *,
    meshcat: Meshcat | None = None,
    record: bool = True,
    progress: bool = True,
    plots_on: bool = True,
    realtime: bool = False,
    meshcat_host: str = DEFAULT_HOST,
    live: bool = False,
    on_meshcat=None,
) -> RunResult:
    """Builds, simulates and reports one (validated) scenario.

    Args:
        meshcat: a Meshcat to watch the run live in (and record it); none:
            with ``live`` or ``record``, a server on ``meshcat_host``
            (quiet unless ``live``) is started once the diagram is built.
        record: write the Meshcat replay (``replay.html``).
        on_meshcat: called with the Meshcat once the diagram is built (and
            before it runs), e.g. to print its URL.
    """
    from opspace.apps.view import configure_scene
    from opspace.diagrams.robots import get_robot

    def make_meshcat():
        server = meshcat
        if server is None:
            server = start_meshcat(meshcat_host, quiet=not live)
        configure_scene(server, get_robot(scenario.robot))
        if on_meshcat is not None:
            on_meshcat(server)
        return server

    diagram = build_run(
        scenario,
        meshcat=make_meshcat if (record or live or meshcat is not None) else None,
    )
    meshcat = diagram.meshcat
    bar = Progress(scenario.duration) if progress else None
    update, observe = (bar.update if bar else None), None
    if bar is not None and diagram.station.canopy is not None:
        job = CanopyProgress(diagram)  # the canopy so far, the force in band
        observe = job.observe

        def update(t):
            bar.update(t, job.text)

    outcome = simulate(diagram, scenario.duration, update, seed=scenario.seed,
                       realtime=realtime, observe=observe)  # fmt: skip
    if bar is not None:
        bar.close()
        if scenario.duration >= SAY_METRICS_AFTER:  # a whole job's: minutes
            print("metrics  computing the figures and the plots...",
                  file=bar.stream, flush=True)  # fmt: skip
    started = time.perf_counter()
    logs = collect_logs(diagram, outcome.simulator, outcome.decimator)
    decimator = outcome.decimator
    stream = decimator.stream if decimator is not None else None
    metrics, data = compute_metrics(
        scenario, diagram.station, logs, outcome.wall_s, outcome.partial,
        outcome.stopped, stream=stream,
    )  # fmt: skip
    if decimator is not None and decimator.stream_error is not None:
        metrics.setdefault("warnings", []).append(
            "the figures are the decimated logs' (log_period), not every tick's: "
            f"the streamed figures failed ({decimator.stream_error})"
        )
    series = data.series
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        # Each file is written under a temporary name and renamed: a second
        # Ctrl-C while writing leaves no half-written file.
        with _atomic(out_dir / "log.npz") as f:
            np.savez_compressed(
                f, **logs, **{f"derived_{k}": v for k, v in series.items()}
            )
        if plots_on and data.t.size >= 2:
            write_plots(data, diagram, name, out_dir)
        if record and meshcat is not None:
            with _atomic(out_dir / "replay.html") as f:
                f.write(meshcat.StaticHtml().encode())
        with _atomic(out_dir / "metrics.json") as f:  # last: the run is complete
            text = json.dumps(_strict_json(metrics), indent=2, allow_nan=False)
            f.write((text + "\n").encode())
    if bar is not None and scenario.duration >= SAY_METRICS_AFTER:
        print(f"metrics  done in {time.perf_counter() - started:.0f} s",
              file=bar.stream, flush=True)  # fmt: skip
    return RunResult(
        metrics=metrics,
        out_dir=out_dir,
        run=diagram,
        logs=logs,
        series=series,
        simulator=outcome.simulator,
    )


@contextlib.contextmanager
def _atomic(path: Path):
    """A binary file handle to a temporary sibling of ``path``, renamed onto
    ``path`` when the block ends without error (removed if it fails)."""
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "wb") as f:
            yield f
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


#: The files a run writes into its folder.
RUN_FILES = (
    "metrics.json", "log.npz", "replay.html", "tracking_error.png",
    "joint_speeds.png", "torques.png", "force.png", "canopy_path.png",
    "normal_angle.png", "det_J.png", "det_J_arm.png", "singularities.png",
    "base.png", "virtual_joints.png",
)  # fmt: skip


def output_folder(path: Path) -> tuple[Path, str | None]:
    """Where a run asked to write into ``path`` goes: ``path`` itself, or,
    when it already holds a run (its metrics.json), the first free
    ``path-2``, ``path-3``, ...; and a line saying so. Raises ConfigError,
    before anything runs, if the folder cannot be written (checked by
    writing there; nothing is left)."""
    chosen = path
    k = 2
    while (chosen / "metrics.json").exists():
        chosen = path.with_name(f"{path.name}-{k}")
        k += 1
    check_folder(chosen, "--out", RUN_FILES)
    note = None
    if chosen != path:
        note = f"{path} holds a run already: this one goes to {chosen}"
    return chosen, note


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


def format_metrics(metrics: dict) -> str:
    """The metrics as an aligned two-column table."""
    shown = {k: v for k, v in metrics.items() if k != "warnings"}  # on stderr
    width = max(len(k) for k in shown)
    lines = []
    for key, value in shown.items():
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
    add_host_argument(parser)
    parser.add_argument(
        "--realtime",
        action="store_true",
        help="run no faster than real time (for watching live; a run slower "
        "than real time is not sped up)",
    )
    parser.add_argument("--duration", type=float, help="override the duration [s]")
    parser.add_argument("--seed", type=int, help="override the noise seed")
    parser.add_argument(
        "--no-replay", action="store_true", help="skip the Meshcat recording (faster)"
    )
    parser.add_argument(
        "--json", action="store_true",
        help="print the metrics as JSON on stdout (the lines of progress and "
        "notes go to stderr)",
    )  # fmt: skip
    parser.add_argument(
        "--print-scenario",
        action="store_true",
        help="print the scenario with every key (after the overrides) as YAML "
        "and stop: a starting point for a scenario file",
    )


#: Runs at least this long [s] say when their metrics are being computed.
SAY_METRICS_AFTER = 60.0
#: Runs longer than this [s] log at AUTO_LOG_PERIOD unless log_period is set.
LONG_RUN = 600.0
AUTO_LOG_PERIOD = 0.01


def _figures_kept(scenario) -> str:
    """What a run whose logs keep fewer samples than its ticks does with its
    figures (the notes of :func:`main`)."""
    if streams(scenario):
        return "its figures still every tick's"
    return "its figures from those samples"


def main(args: argparse.Namespace) -> int:
    if args.scenario_text is not None and not args.scenario_text.strip():
        raise ConfigError("--scenario_text is empty (give YAML fields or leave it out)")
    overrides = []
    if args.duration is not None:
        overrides.append(f"duration: {args.duration!r}")
    if args.seed is not None:
        overrides.append(f"seed: {args.seed}")
    # --duration and --seed on top of --scenario_text, validated once, after
    # both (a tare window is checked against the run's duration as asked)
    text = args.scenario_text
    if overrides:
        text = ((text + "\n---\n") if text else "") + "\n".join(overrides)
    scenario = load_scenario(args.scenario, text)
    if scenario.duration > LONG_RUN and scenario.log_period == 0.0:
        period = max(AUTO_LOG_PERIOD, scenario.task.period)
        scenario = apply_overrides(scenario, f"log_period: {period!r}", "long run")
        print(
            f"note     a {scenario.duration:g} s run logs every {period:g} s "
            f"(log_period; memory), not every tick: {_figures_kept(scenario)}",
            file=sys.stderr if getattr(args, "json", False) else sys.stdout,
        )
    kept = kept_log_period(scenario, scenario.duration)
    if kept > scenario.log_period > 0:
        print(
            f"note     the logs keep a sample every {kept:g} s, not every "
            f"{scenario.log_period:g} s (log_period): at most {LOG_SAMPLES_MAX} "
            f"samples (memory); {_figures_kept(scenario)}",
            file=sys.stderr if getattr(args, "json", False) else sys.stdout,
        )
    if args.print_scenario:
        print(yaml_dump_typed(scenario), end="")
        return 0
    if args.wait and not args.meshcat:
        raise ConfigError("--wait keeps the live Meshcat open: it needs --meshcat")
    name = _name(args.scenario)
    out_dir, note = output_folder(Path(args.out) if args.out else Path("runs") / name)
    if note:
        print(f"note     {note}", file=sys.stderr if args.json else sys.stdout)
    # Everything that can be wrong with the scenario fails in build_run,
    # before run() creates the output folder.
    # The Meshcat server starts once the diagram is built (an error in it
    # starts none), before anything is written.
    result = run(
        scenario, name, out_dir, record=not args.no_replay, realtime=args.realtime,
        meshcat_host=args.meshcat_host, live=args.meshcat,
        on_meshcat=_url_printer(sys.stderr if args.json else sys.stdout)
        if args.meshcat else None,
    )  # fmt: skip
    replay = "" if args.no_replay else ", replay.html"
    if args.json:
        text = json.dumps(_strict_json(result.metrics), indent=2, allow_nan=False)
        print(text)
        print(f"wrote    {out_dir}/ (metrics.json, log.npz, *.png{replay})",
              file=sys.stderr)  # fmt: skip
    else:
        print(f"scenario {name}: {scenario.description}")
        print(format_metrics(result.metrics))
        print(f"wrote    {out_dir}/ (metrics.json, log.npz, *.png{replay})")
    for warning in result.metrics.get("warnings", []):
        print(f"opspace run: warning: {warning}", file=sys.stderr)
    if result.metrics["stopped"] is not None:
        print(
            f"opspace run: the simulation stopped {result.metrics['stopped']}; "
            f"what ran is written to {out_dir}/",
            file=sys.stderr,
        )
    interrupted = result.metrics["partial"] and result.metrics["stopped"] is None
    if interrupted:
        print(
            f"opspace run: interrupted at t = {result.metrics['simulated_time_s']:.3f}"
            f" s; what ran is written to {out_dir}/ (partial)",
            file=sys.stderr,
        )
        return signals.exit_status(130)
    if args.wait:
        _wait_for_ctrl_c(result.run.meshcat)
    return 1 if result.metrics["stopped"] is not None else 0


def _url_printer(stream):
    def print_url(meshcat) -> None:
        print(f"meshcat  {meshcat.web_url()}", file=stream, flush=True)

    return print_url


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
    """The run's name: the scenario file's stem, as one folder name."""
    path = scenario_path(name_or_file)
    stem = path.name
    name = (
        stem[: -len(".scenario.yaml")] if stem.endswith(".scenario.yaml") else path.stem
    )
    return safe_name(name)


__all__ = ["ConfigError", "run"]

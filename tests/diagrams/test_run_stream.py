"""The figures in streaming form (diagrams/run_stream.py) against the batch
figures of the same run's full-rate logs: every figure to 1e-12
(``real_time_factor`` excepted: the two runs' wall times)."""

import os
import signal

import numpy as np
import pytest

from opspace.apps import run as run_app
from opspace.diagrams.run_metrics import compute_metrics
from opspace.diagrams.run_stream import StreamingFigures, streams
from opspace.diagrams.runner import reference_logs
from opspace.diagrams.scenario import load_scenario


def _run(name, text):
    scenario = load_scenario(name, text)
    return run_app.run(scenario, "x", None, record=False, progress=False,
                       plots_on=False)  # fmt: skip


def _same_figures(streamed: dict, batch: dict) -> None:
    assert list(streamed) == list(batch)  # the same keys, in metrics.json's order
    for key, value in batch.items():
        if key == "real_time_factor":
            continue
        got = streamed[key]
        if isinstance(value, float):
            assert got == pytest.approx(value, rel=1e-12, abs=1e-15), key
        else:
            assert got == value, key


#: (scenario, simulated seconds): the plate's force steps on a fixed base;
#: free motion (the canopy: below).
SHORT_RUNS = [("force_steps_fixed_base", 1.5), ("free_motion", 1.0)]


@pytest.mark.parametrize("name, duration", SHORT_RUNS)
def test_the_streamed_figures_are_the_full_rate_batch_figures(name, duration):
    """A run with logs every 5th tick (the figures streamed at every tick)
    against the same run logged at every tick (batch figures): the same
    figures, on a fifth of the logged samples."""
    _streamed_against_batch(name, duration)


def _streamed_against_batch(name, duration):
    period = load_scenario(name).task.period
    full = _run(name, f"{{duration: {duration}, log_period: {period}}}")
    fifth = _run(name, f"{{duration: {duration}, log_period: {5 * period}}}")
    assert streams(full.run.scenario)
    n_full, n_fifth = full.logs["state"].shape[1], fifth.logs["state"].shape[1]
    assert abs(n_fifth - n_full / 5) <= 2
    _same_figures(fifth.metrics, full.metrics)
    # (the decimated logs' own batch figures differ: what the stream adds)
    batch_fifth, _ = compute_metrics(fifth.run.scenario, fifth.run.station,
                                     fifth.logs, 1.0, False)  # fmt: skip
    assert batch_fifth["position_error_max_m"] != full.metrics["position_error_max_m"]
    return full


@pytest.mark.slow
def test_the_canopy_streamed_in_spans_of_any_length_has_the_batch_figures(
    monkeypatch,
):
    """The main job's first 5.5 s (the landing, 2.4 s settled in contact,
    the coverage job and the base): streamed as above; and its full-rate
    logs fed in spans of irregular lengths (1 to 700 samples: the det J_arm
    every tenth sample, the robot's clearance every 0.1 s, the base's steps
    and the landings across span boundaries) give the batch figures of the
    whole. (Blocks of 3 spans, so that the spans are joined into blocks on
    the way as a long run's are.)"""
    from opspace.diagrams import run_stream

    monkeypatch.setattr(run_stream, "BLOCK", 3)
    result = _streamed_against_batch("canopy_polishing", 5.5)
    run = result.run
    logs = {k: v for k, v in result.logs.items() if not k.endswith("_t")}
    stream = StreamingFigures(run.scenario, run.station, reference_logs(run.scenario))
    n = logs["state"].shape[1]
    rng = np.random.default_rng(3)
    cuts = np.cumsum(rng.integers(1, 700, size=n))
    cuts = np.r_[0, cuts[cuts < n], n]
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        stream.feed({name: (data[:, a:b], result.logs[f"{name}_t"][a:b])
                     for name, data in logs.items()})  # fmt: skip
    batch = result.metrics
    torque = {k: batch[k] for k in ("torque_max_Nm", "torque_jump_max_Nm",
                                    "torque_jump_p99_Nm")}  # fmt: skip
    streamed = stream.figures(torque, 1.0, batch["partial"], batch["stopped"])
    _same_figures(streamed, batch)
    assert batch["canopy_coverage_fraction"] > 0  # (the pad landed)


def test_a_stage_whose_figures_need_the_whole_run_keeps_them_batch():
    """The singularity handler's figures (region exits and what follows
    them) are from the whole run: with decimated logs no stream is made,
    and the figures are the decimated logs' (as before the stream)."""
    scenario = load_scenario("wrist_escape", "{duration: 0.3, log_period: 0.01}")
    assert not streams(scenario)
    result = run_app.run(scenario, "x", None, record=False, progress=False,
                         plots_on=False)  # fmt: skip
    assert "region_exits" in result.metrics


def test_an_interrupted_run_streams_the_figures_of_what_ran():
    """A run stopped at 1.234 s (a Ctrl-C from the monitor, as
    ``simulate`` takes it): the streamed figures of its decimated run are
    the batch figures of its full-rate run, both partial."""
    from opspace.diagrams.run_metrics import compute_metrics
    from opspace.diagrams.runner import build_run, collect_logs, simulate

    def stopped_run(text):
        run = build_run(load_scenario("force_steps_fixed_base", text))

        def observe(context):
            if context.get_time() >= 1.234:
                raise KeyboardInterrupt

        outcome = simulate(run, 2.0, observe=observe)
        logs = collect_logs(run, outcome.simulator, outcome.decimator)
        stream = outcome.decimator.stream if outcome.decimator else None
        return compute_metrics(run.scenario, run.station, logs, outcome.wall_s,
                               outcome.partial, outcome.stopped, stream)[0]  # fmt: skip

    full = stopped_run("log_period: 0.001")
    streamed = stopped_run("log_period: 0.004")
    assert full["partial"] and 1.2 < full["simulated_time_s"] < 1.24
    _same_figures(streamed, full)


def test_a_signal_during_a_drain_arrives_after_it():
    """The decimator drains its loggers with SIGINT and SIGTERM held: a
    signal sent in the middle is delivered when the drain is done (a drain
    cut between two loggers would pair the streamed samples wrongly)."""
    from opspace.diagrams.runner import _signals_held

    class Delivered(Exception):
        pass

    def handler(signum, frame):
        raise Delivered

    previous = signal.signal(signal.SIGTERM, handler)
    steps = []
    try:
        with pytest.raises(Delivered):
            with _signals_held():
                os.kill(os.getpid(), signal.SIGTERM)
                steps.append("after the signal, still in the drain")
            steps.append("after the drain")  # (not reached: delivered first)
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert steps == ["after the signal, still in the drain"]


def test_a_long_run_keeps_at_most_the_log_budget_and_says_so(monkeypatch, capsys):
    """The logs keep at most LOG_SAMPLES_MAX samples: a longer run's
    log_period multiplied by the least whole factor that fits (its figures
    streamed, every tick's); `opspace run` says so before it runs."""
    from opspace.apps import run as run_app
    from opspace.diagrams import runner

    assert runner.log_decimation(10, 0.001, 500.0) == 10  # 50 000: fits
    assert runner.log_decimation(10, 0.001, 500.01) == 20
    assert runner.log_decimation(10, 0.001, 3600.0) == 80  # 45 000 samples
    assert runner.log_decimation(1, 0.001, 3600.0) == 1  # every tick's: whole
    monkeypatch.setattr(runner, "LOG_SAMPLES_MAX", 40)
    monkeypatch.setattr(run_app, "LOG_SAMPLES_MAX", 40)
    scenario = load_scenario("free_motion", "{duration: 1.0, log_period: 0.005}")
    assert runner.kept_log_period(scenario, 1.0) == pytest.approx(0.025)
    result = run_app.run(scenario, "x", None, record=False, progress=False,
                         plots_on=False)  # fmt: skip
    assert 38 <= result.logs["state"].shape[1] <= 40
    full = _run("free_motion", "{duration: 1.0, log_period: 0.001}")
    _same_figures(result.metrics, full.metrics)
    from opspace.apps.cli import main

    assert main(["run", "free_motion", "--duration", "1.0", "--scenario_text",
                 "log_period: 0.005", "--print-scenario"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "the logs keep a sample every 0.025 s, not every 0.005 s" in out
    assert "its figures still every tick's" in out

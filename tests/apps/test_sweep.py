"""``opspace sweep``: points, resumption, failures and bad input, on a local
Dask cluster of worker processes."""

import json
import subprocess
import sys
import time

import pytest

from opspace.apps import sweep as sw
from opspace.apps.cli import main

SHORT = "duration: 0.3"


def _crashing_run_point(name_or_file, scenario_text, out_dir, record):
    """A worker function whose point with ω_n = 31 raises after it started
    (the others run normally)."""
    if "natural_frequency: 31" in scenario_text:
        raise RuntimeError("a crash in the middle of the run")
    return sw.run_point(name_or_file, scenario_text, out_dir, record)


def _dying_run_point(name_or_file, scenario_text, out_dir, record):
    """A worker function whose first attempt at the ω_n = 31 point kills its
    worker process (as an out-of-memory kill would); a second attempt runs."""
    import os
    from pathlib import Path

    marker = Path(out_dir) / "died_once"
    if "natural_frequency: 31" in scenario_text and not marker.exists():
        marker.write_text("this point's first worker died here\n")
        os._exit(3)
    return sw.run_point(name_or_file, scenario_text, out_dir, record)


def _points(values, base=SHORT):
    points = sw.make_points(
        [sw.parse_set(f"controller.natural_frequency={values}")], base
    )
    sw.resolve("free_motion", points)
    return points


@pytest.mark.slow
def test_three_points_on_two_workers_then_resumed(tmp_path, capsys):
    out = tmp_path / "sweep"
    args = [
        "sweep",
        "free_motion",
        "--set",
        "controller.natural_frequency=30,40,50",
        "--scenario_text",
        SHORT,
        "--workers",
        "2",
        "--no-replay",
        "--out",
        str(out),
        "--metrics",
        "position_error_max_m,torque_max_Nm",
    ]
    assert main(args) == 0
    rows = json.loads((out / "summary.json").read_text())
    assert [r["controller.natural_frequency"] for r in rows] == [30, 40, 50]
    assert all(r["status"] == "done" for r in rows)
    assert all(r["position_error_max_m"] > 0 for r in rows)
    csv_lines = (out / "summary.csv").read_text().splitlines()
    assert len(csv_lines) == 4 and "torque_max_Nm" in csv_lines[0]
    assert (out / "position_error_max_m.png").is_file()
    for r in rows:
        assert (out / r["point"] / "metrics.json").is_file()
        assert (out / r["point"] / "scenario.yaml").is_file()
    # A stiffer motion law tracks better: the points really differ.
    errors = [r["position_error_max_m"] for r in rows]
    assert errors[0] > errors[1] > errors[2]
    capsys.readouterr()
    # Again with one more value: the three finished points are skipped.
    args[3] = "controller.natural_frequency=30,40,50,60"
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "4 points, 3 already done, 1 to run" in err
    rows = json.loads((out / "summary.json").read_text())
    assert [r["status"] for r in rows] == ["skipped"] * 3 + ["done"]


def test_a_point_equals_opspace_run_of_it(tmp_path):
    out = tmp_path / "sweep"
    text = "duration: 0.4\nseed: 3"
    args = [
        "sweep",
        "force_steps_fixed_base",
        "--set",
        "controller.force_kp=0.2",
        "--scenario_text",
        text,
        "--workers",
        "1",
        "--no-replay",
        "--out",
        str(out),
    ]
    assert main(args) == 0
    (row,) = json.loads((out / "summary.json").read_text())
    swept = json.loads((out / row["point"] / "metrics.json").read_text())
    single = tmp_path / "single"
    assert (
        main(
            [
                "run",
                "force_steps_fixed_base",
                "--no-replay",
                "--out",
                str(single),
                "--scenario_text",
                text + "\ncontroller: {force_kp: 0.2}",
            ]
        )
        == 0
    )
    alone = json.loads((single / "metrics.json").read_text())
    wall = {"real_time_factor"}  # a wall-clock figure: the only one that differs
    assert set(swept) == set(alone)
    assert {k: v for k, v in swept.items() if k not in wall} == {
        k: v for k, v in alone.items() if k not in wall
    }


def test_a_crashing_point_is_recorded_and_the_others_finish(tmp_path):
    points = _points("30,31,32")
    out = tmp_path / "sweep"
    result = sw.sweep(
        "free_motion",
        points,
        out,
        workers=2,
        record=False,
        function=_crashing_run_point,
    )
    status = {p.assignment["controller.natural_frequency"]: p for p in result}
    assert status[31].status == "failed"
    assert "a crash in the middle of the run" in status[31].error
    assert status[30].status == status[32].status == "done"
    sw.write_summary(out, result, ["position_error_max_m"])
    rows = json.loads((out / "summary.json").read_text())
    assert [r["status"] for r in rows] == ["done", "failed", "done"]


@pytest.mark.parametrize(
    "sets, words",
    [
        (
            ["controller.natural_frequencyy=30"],
            "unknown key 'controller.natural_frequencyy'",
        ),
        (["controller.natural_frequency=30,-1"], "natural_frequency must be ≥ 0"),
        (["controller.natural_frequency="], "needs a non-empty list of values"),
        (["natural frequency=3"], "not a dotted scenario key"),
    ],
)
def test_bad_input_is_one_line_before_anything_runs(tmp_path, sets, words):
    out = tmp_path / "never"
    command = [
        sys.executable,
        "-m",
        "opspace.apps",
        "sweep",
        "free_motion",
        "--out",
        str(out),
    ]
    for s in sets:
        command += ["--set", s]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and words in errors[0], result.stderr
    assert not out.exists()


def test_an_unreachable_scheduler_is_an_error(tmp_path, monkeypatch):
    # (a refused port: Dask retries until its timeout, 20 s by default)
    monkeypatch.setattr(sw, "CONNECT_TIMEOUT", 2.0)
    start = time.perf_counter()
    with pytest.raises(ValueError, match="unreachable"):
        sw._client(1, "tcp://127.0.0.1:9")
    assert time.perf_counter() - start < 2.0 + 5.0 + 5.0  # its own deadline


@pytest.mark.slow
def test_a_point_whose_worker_dies_is_run_again(tmp_path):
    points = _points("30,31")
    out = tmp_path / "sweep"
    result = sw.sweep(
        "free_motion", points, out, workers=2, record=False,
        function=_dying_run_point,
    )  # fmt: skip
    assert [p.status for p in result] == ["done", "done"]
    assert (out / result[1].name / "died_once").is_file()
    assert (out / result[1].name / "metrics.json").is_file()


def test_ctrl_c_stops_a_sweep_and_marks_its_points(tmp_path):
    """SIGINT while the points run: the sweep stops within seconds (Dask's
    client would swallow it), writes its summary with the unfinished points
    marked interrupted, and exits 130."""
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "sweep"
    process = subprocess.Popen(
        [sys.executable, "-m", "opspace.apps", "sweep", "free_motion",
         "--set", "controller.natural_frequency=30,35,40,45",
         "--scenario_text", "duration: 30", "--workers", "2", "--no-replay",
         "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not list(out.glob("p00*")):
            time.sleep(0.5)
        time.sleep(4.0)  # the workers are running their points
        sent = time.monotonic()
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
        assert process.returncode == 130, stderr
        assert time.monotonic() - sent < 30
        rows = json.loads((out / "summary.json").read_text())
        assert {r["status"] for r in rows} == {"interrupted"}
    finally:
        if process.poll() is None:
            process.kill()

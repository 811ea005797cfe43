"""The ``opspace`` command as a user runs it."""

import re
import subprocess
import sys

import numpy as np
import pytest

from opspace.apps.cli import main


def _run(*args):
    return subprocess.run(
        [sys.executable, "-m", "opspace.apps", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_help_lists_view():
    result = _run("--help")
    assert result.returncode == 0
    assert "view" in result.stdout


def test_view_prints_the_pose_and_saves_a_page(tmp_path, capsys):
    html = tmp_path / "puma.html"
    assert (
        main(["view", "puma560", "--pose", "qA", "--no-wait", "--html", str(html)]) == 0
    )
    out = capsys.readouterr().out
    assert "meshcat  http://" in out
    assert "joint3=135°" in out
    # qA is wrist-singular: det J (wrist point) vanishes
    det_line = next(line for line in out.splitlines() if line.startswith("det J"))
    assert abs(float(det_line.split()[2])) < 1e-9
    text = html.read_text()
    assert text.startswith("<!DOCTYPE html>") or "<html" in text[:200]
    # the page carries the scene: much more than an empty Meshcat page
    from pydrake.geometry import Meshcat

    empty = len(Meshcat().StaticHtml())
    assert len(text) > empty + 50_000


def test_view_the_mobile_manipulator_with_explicit_q(capsys):
    q = ["0.5", "-0.2", "30", "0", "-45", "135", "0", "30", "0"]
    assert main(["view", "puma560_xr4000", "--q", *q, "--no-wait", "--no-frames"]) == 0
    assert "base_x=0.5 m" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args, words",
    [
        (["view", "puma561", "--no-wait"], ["unknown robot 'puma561'"]),
        (["view", "puma560", "--q", "1", "2", "--no-wait"], ["--q needs 6 values"]),
        (["view", "puma560", "--pose", "qZ", "--no-wait"], ["no pose 'qZ'"]),
        (["run", "free_motion", "--wait"], ["--wait", "needs --meshcat"]),
    ],
)
def test_bad_input_is_one_line_naming_it(args, words):
    result = _run(*args)
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(lines) == 1, result.stderr
    for word in words:
        assert word in lines[0]


def test_identify_planar_arm_json(capsys):
    import json

    assert main(["identify", "planar2r", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert [f["factor"] for f in report["factors"]] == ["s2"]
    (family,) = report["families"]
    assert family["rank_drop"] == 1 and family["type"] == "type 1"
    assert report["svd_examples"][0]["sigma"][0] == pytest.approx(8.5440, abs=1e-4)


def test_identify_unknown_robot_is_one_line():
    result = _run("identify", "planar9r")
    assert result.returncode == 2
    assert "unknown robot 'planar9r'" in result.stderr


def test_view_with_sliders_runs_until_its_timeout(capsys):
    """The interactive mode (JointSliders in the diagram) starts and returns."""
    from opspace.apps.view import view

    result = view("puma560", pose="qA", wait=True, wait_timeout=0.3)
    assert "waiting" in capsys.readouterr().out
    assert result.q.shape == (6,)
    # the sliders round to their step of 1e-4 rad
    np.testing.assert_allclose(np.rad2deg(result.q[2]), 135.0, atol=0.006)


@pytest.mark.parametrize("robot", ["puma560", "planar2r"])
def test_the_report_in_docs_is_the_current_one(robot):
    """docs/reports/identify_ROBOT.txt is what `opspace identify` prints now
    (but for the timing in its first line)."""
    from pathlib import Path

    from opspace.analysis.identification import format_report
    from opspace.apps.identify import identify_robot

    path = Path(__file__).resolve().parents[2] / "docs" / "reports"
    saved = (path / f"identify_{robot}.txt").read_text().splitlines()
    current = format_report(identify_robot(robot)).splitlines()
    assert saved[0].split("  [")[0] == current[0]
    assert saved[1:] == current[1:], (
        f"regenerate: opspace identify {robot} > docs/reports/identify_{robot}.txt"
    )


def test_diagram_writes_the_graphviz_of_the_run(tmp_path, capsys):
    """`opspace diagram` draws station and stack; a bad suffix is an error."""
    out = tmp_path / "run.dot"
    assert main(["diagram", "free_motion", "--depth", "1", "--out", str(out)]) == 0
    text = out.read_text()
    for box in ("station", "controller_stack", "log_state"):
        assert box in text, box
    assert main(["diagram", "free_motion", "--out", str(tmp_path / "x.gif")]) == 2
    assert "--out must end in" in capsys.readouterr().err


def test_view_follows_its_sliders_and_stops_on_the_button():
    """A user who moves joint 3's slider, then presses Stop: the loop polls
    Meshcat on the main thread (Meshcat's own rule), so the user acts there,
    from inside the button poll."""
    from pydrake.geometry import Meshcat

    from opspace.apps.view import view

    class User(Meshcat):
        polls = 0

        def GetButtonClicks(self, name):
            self.polls += 1
            if self.polls == 5:
                self.SetSliderValue("joint3", 2.0)
            if self.polls == 10:
                self.SetSliderValue("joint3", 2.1)
            return 1 if self.polls >= 15 else 0

    result = view("puma560", pose="home", meshcat=User(), wait=True, wait_timeout=30)
    assert result.q[2] == pytest.approx(2.1, abs=1e-4)


def test_view_refuses_an_unwritable_html_before_showing(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    target = blocker / "page.html"  # a file where a folder would be
    assert main(["view", "puma560", "--no-wait", "--html", str(target)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--html" in err[0] and "cannot write" in err[0]


def test_ctrl_c_stops_the_viewer_promptly():
    import os
    import signal
    import subprocess
    import time

    process = subprocess.Popen(
        [sys.executable, "-m", "opspace.apps", "view", "puma560"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    try:
        for line in process.stdout:
            if line.startswith("waiting"):
                break
        time.sleep(0.3)
        sent = time.monotonic()
        os.kill(process.pid, signal.SIGINT)
        assert process.wait(timeout=5) == 0
        assert time.monotonic() - sent < 2.0
    finally:
        if process.poll() is None:
            process.kill()


def test_help_is_plain_sentences_with_examples(capsys):
    """No reStructuredText in any --help: the subcommands' texts are
    sentences and an examples section."""
    from opspace.apps.cli import SUBCOMMANDS

    for name in [None] + [n for n, _ in SUBCOMMANDS]:
        argv = ["--help"] if name is None else [name, "--help"]
        with pytest.raises(SystemExit):
            main(argv)
        text = capsys.readouterr().out
        assert "examples:" in text, name
        for markup in ("``", ":class:", ":func:", ":meth:", "**", ".. "):
            assert markup not in text, (name, markup)
        assert not re.search(r"^\s*\* ", text, re.M), name


def test_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert re.match(r"opspace \d+\.\d+", capsys.readouterr().out)


@pytest.mark.parametrize("argv, loaded, not_loaded", [
    (["--version"], [], ["pydrake", "matplotlib", "numba", "sympy"]),
    (["list"], ["opspace.apps.scenario_list"],
     ["pydrake", "matplotlib", "numba", "opspace.apps.run"]),
    (["run", "no_such_scenario"], ["opspace.apps.run"],
     ["matplotlib", "sympy", "opspace.apps.bench", "opspace.apps.identify"]),
])  # fmt: skip
def test_a_command_imports_only_what_it_needs(argv, loaded, not_loaded):
    """The subcommands' modules load when asked for: ``--version`` answers
    without Drake, and a run's bad input before matplotlib (plots) or the
    identification's sympy are imported."""
    code = (
        "import sys\n"
        "from opspace.apps.cli import main\n"
        "try:\n"
        f"    main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(sorted(m for m in sys.modules if '.' not in m or "
        "m.startswith('opspace.apps.')))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True,
                          text=True, timeout=120)  # fmt: skip
    modules = eval(done.stdout.strip().splitlines()[-1])
    for name in loaded:
        assert name in modules, name
    for name in not_loaded:
        assert name not in modules, name


def test_run_json_prints_the_metrics_as_json(tmp_path, capsys):
    import json

    out = tmp_path / "r"
    assert main(["run", "free_motion", "--duration", "0.2", "--no-replay", "--json",
                 "--out", str(out)]) == 0  # fmt: skip
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["partial"] is False
    assert metrics == json.loads((out / "metrics.json").read_text())


def test_a_ramp_has_no_force_step_figures():
    """The canopy's force reference ramps (2 N to 10 N over 1 s): the step
    figures do not apply and are absent; the plate's square steps have them."""
    from opspace.apps.run import run
    from opspace.diagrams.scenario import load_scenario

    canopy = run(load_scenario("canopy_polishing", "duration: 2.5"), "c", None,
                 record=False, progress=False, plots_on=False)  # fmt: skip
    assert not [k for k in canopy.metrics if k.startswith("force_step")]
    plate = run(load_scenario("force_steps_fixed_base", "duration: 2.3"), "p", None,
                record=False, progress=False, plots_on=False)  # fmt: skip
    assert plate.metrics["force_step_count"] == 1

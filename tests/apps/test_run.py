"""``opspace run`` as a user runs it: short smoke runs of each scenario."""

import json
import subprocess
import sys

import numpy as np
import pytest

from opspace.apps.cli import main


def test_free_motion_smoke_run_writes_everything(tmp_path, capsys):
    out = tmp_path / "free"
    code = main(["run", "free_motion", "--duration", "1.2", "--out", str(out)])
    assert code == 0
    for name in (
        "metrics.json",
        "log.npz",
        "tracking_error.png",
        "joint_speeds.png",
        "torques.png",
        "replay.html",
    ):
        assert (out / name).is_file(), name
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["partial"] is False
    assert metrics["simulated_time_s"] == pytest.approx(1.2, abs=2e-3)
    # the exact model tracks the quintic to well under the 0.5 mm target
    assert metrics["position_error_max_m"] < 5e-4
    assert metrics["orientation_error_max_rad"] < 2e-3
    # the motion has started: the tool moved and the joints turned
    assert metrics["joint_speed_max_rad_s"] > 0.05
    log = np.load(out / "log.npz")
    assert log["state"].shape[0] == 12
    text = capsys.readouterr().out
    assert "position_error_max_m" in text and "wrote" in text


def test_force_steps_smoke_run_makes_contact(tmp_path):
    out = tmp_path / "force"
    code = main(
        [
            "run",
            "force_steps_fixed_base",
            "--duration",
            "0.6",
            "--out",
            str(out),
            "--no-replay",
        ]
    )
    assert code == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["first_contact_s"] < 0.3
    assert metrics["contact_lost"] is False
    assert (out / "force.png").is_file()
    log = np.load(out / "log.npz")
    f_true = log["derived_f_true_T"]
    # 20 N desired: after the first-contact transient the pad presses ~20 N
    assert f_true[2, -100:].mean() == pytest.approx(20.0, abs=1.0)


@pytest.mark.parametrize(
    "extra, words",
    [
        (
            ["--scenario_text", "controller: {force_kpp: 1}"],
            "unknown key 'controller.force_kpp'",
        ),
        (["--scenario_text", "controller: {force_kp: -1}"], "force_kp must be ≥ 0"),
        (
            ["--scenario_text", "task: {operational_frame: nowhere}"],
            "no frame 'nowhere'",
        ),
    ],
)
def test_bad_scenario_exits_with_one_line_and_writes_nothing(tmp_path, extra, words):
    out = tmp_path / "never"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "opspace.apps",
            "run",
            "free_motion",
            "--out",
            str(out),
            *extra,
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and words in errors[0], result.stderr
    assert not out.exists()


def test_list_names_the_scenarios(capsys):
    assert main(["list"]) == 0
    text = capsys.readouterr().out
    assert "free_motion" in text and "force_steps_fixed_base" in text


@pytest.mark.parametrize("name", ["free_motion", "canopy_strip", "wrist_escape"])
def test_the_list_reads_the_description_the_scenario_has(name):
    """``opspace list`` reads the files' descriptions without building the
    scenarios (their tags ignored): the same text as the loaded scenario's."""
    from opspace.apps import scenario_list
    from opspace.diagrams.scenario import load_scenario, scenario_names

    files = scenario_list.shipped()
    assert list(files) == scenario_names()
    assert scenario_list.description(files[name]) == load_scenario(name).description


def test_seed_makes_the_noise_repeatable(tmp_path):
    def measured(seed):
        out = tmp_path / f"seed{seed}"
        args = ["run", "force_steps_fixed_base", "--duration", "0.2", "--no-replay",
                "--out", str(out), "--seed", str(seed)]  # fmt: skip
        assert main(args) == 0
        return np.load(out / "log.npz")["wrench_measured"]

    first, again, other = measured(1), measured(1), measured(2)
    np.testing.assert_array_equal(first, again)
    assert np.abs(first - other).max() > 1e-3


def test_a_run_that_drake_stops_keeps_what_ran(tmp_path, monkeypatch):
    """A controller that starts commanding NaN after 20 ticks (past its own
    safe mode, which would catch a NaN of the law): Drake refuses the
    actuation and stops; the run keeps the first 20 ms, marks itself
    partial, says when and why, and the command exits with 1."""
    import opspace.systems.operational_space_controller as osc
    from opspace.apps import run as run_app
    from opspace.diagrams.scenario import load_scenario

    cls = osc.OperationalSpaceController
    original, calls = cls._update, [0]

    def nan_after_20_ticks(self, context, discrete_state):
        original(self, context, discrete_state)
        calls[0] += 1
        if calls[0] > 20:
            discrete_state.set_value(self._tau_index, np.full(self._nv, np.nan))

    monkeypatch.setattr(cls, "_update", nan_after_20_ticks)
    scenario = load_scenario("free_motion", "duration: 0.5")
    result = run_app.run(scenario, "nan", tmp_path, record=False, progress=False)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["partial"] and "NaN in the actuation" in metrics["stopped"]
    assert 0.015 <= metrics["simulated_time_s"] <= 0.03
    assert result.metrics["stopped"].startswith("at t = 0.02")
    # Strict JSON: the NaN-torque metrics are null, not NaN.
    json.loads(
        (tmp_path / "metrics.json").read_text(),
        parse_constant=lambda c: pytest.fail(f"{c} in metrics.json"),
    )
    assert metrics["torque_jump_max_Nm"] is None


def test_print_scenario_round_trips_as_a_scenario_file(tmp_path, capsys):
    """`--print-scenario` prints every key after the overrides; saved as a
    file, it loads back to the same scenario."""
    from pydrake.common.yaml import yaml_dump_typed

    from opspace.apps.cli import main
    from opspace.diagrams.scenario import load_scenario

    override = "controller: {force_kp: 0.2}"
    assert main(
        ["run", "force_steps_fixed_base", "--scenario_text", override,
         "--seed", "4", "--print-scenario", "--out", str(tmp_path / "never")]
    ) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "relaxation_time: 0.1" in text and "force_kp: 0.2" in text
    assert not (tmp_path / "never").exists()
    path = tmp_path / "mine.scenario.yaml"
    path.write_text(text)
    expected = load_scenario("force_steps_fixed_base", override + "\nseed: 4")
    loaded = load_scenario(str(path))
    assert loaded.controller.force_kp == 0.2 and loaded.seed == 4
    # (MultibodyPlantConfig compares by identity: compare the dumps.)
    assert yaml_dump_typed(loaded) == yaml_dump_typed(expected) == text


def _opspace(*args, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "opspace.apps", *args],
        capture_output=True, text=True, timeout=timeout,
    )  # fmt: skip


def test_an_empty_scenario_file_or_text_is_an_error(tmp_path):
    empty = tmp_path / "empty.scenario.yaml"
    empty.write_text("# nothing but a comment\n")
    out = tmp_path / "never"
    for extra in ([str(empty)], ["free_motion", "--scenario_text", "  "]):
        result = _opspace("run", *extra, "--out", str(out))
        assert result.returncode == 2, result.stderr
        errors = [line for line in result.stderr.splitlines() if "error" in line]
        assert len(errors) == 1 and "empty" in errors[0], result.stderr
        assert not out.exists()


def test_an_unwritable_out_fails_before_the_run(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder\n")
    result = _opspace("run", "free_motion", "--out", str(blocker / "out"))
    assert result.returncode == 2
    assert "cannot write there" in result.stderr
    assert "t =" not in result.stderr  # it never started simulating


def test_a_second_run_into_a_folder_goes_to_its_own(tmp_path, capsys):
    out = tmp_path / "twice"
    args = ["run", "free_motion", "--duration", "0.05", "--no-replay", "--out",
            str(out)]  # fmt: skip
    assert main(args) == 0
    first = (out / "metrics.json").read_text()
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "holds a run already" in text and f"{out}-2" in text
    assert (out / "metrics.json").read_text() == first  # untouched
    assert (tmp_path / "twice-2" / "metrics.json").is_file()


def test_ctrl_c_keeps_what_ran_and_exits_130(tmp_path):
    """SIGINT in the middle of the simulation: logs of one length, metrics
    marked partial, plots, exit status 130 with a line that says so."""
    import signal
    import time

    out = tmp_path / "interrupted"
    process = subprocess.Popen(
        [sys.executable, "-m", "opspace.apps", "run", "free_motion",
         "--duration", "30", "--no-replay", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    deadline = time.monotonic() + 120
    # wait until the simulation runs (the progress line), then interrupt
    while time.monotonic() < deadline:
        line = process.stderr.readline()
        if "t =" in line:
            break
    time.sleep(1.0)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert "interrupted at t =" in stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["partial"] is True and metrics["stopped"] is None
    assert 0.0 < metrics["simulated_time_s"] < 30.0
    log = np.load(out / "log.npz")
    lengths = {log[k].shape[-1] for k in log.files if not k.startswith("derived_")}
    assert len(lengths) == 1  # every log trimmed to the same samples
    assert (out / "tracking_error.png").is_file()
    assert not list(out.glob(".*.tmp"))


def test_ctrl_c_while_writing_leaves_no_half_written_file(tmp_path, monkeypatch):
    """A Ctrl-C that lands while the plots are written (after log.npz):
    log.npz is complete, no temporary file is left, metrics.json (last) is
    not there, and the command says so and exits with 130."""
    from opspace.apps import cli
    from opspace.apps import run as run_app

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(run_app, "write_plots", interrupted)
    out = tmp_path / "out"
    code = cli.main(["run", "free_motion", "--duration", "0.3", "--no-replay",
                     "--out", str(out)])  # fmt: skip
    assert code == 130
    assert not (out / "metrics.json").exists()
    assert not list(out.glob(".*.tmp"))
    log = np.load(out / "log.npz")  # complete: it loads
    assert log["state"].shape[1] > 100


def test_ctrl_c_in_the_middle_of_writing_a_file_removes_it(tmp_path, monkeypatch):
    """The same inside one file's write: the temporary file goes, the name
    never appears."""
    from opspace.apps import run as run_app

    original = np.savez_compressed

    def interrupted_midway(f, **arrays):
        f.write(b"PK\x03\x04 half a zip")
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez_compressed", interrupted_midway)
    from opspace.diagrams.scenario import load_scenario

    scenario = load_scenario("free_motion", "duration: 0.2")
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_app.run(scenario, "x", out, record=False, progress=False)
    monkeypatch.setattr(np, "savez_compressed", original)
    assert not (out / "log.npz").exists()
    assert not list(out.glob(".*"))


def test_decimated_logs_keep_the_figures_and_a_tenth_of_the_samples():
    """log_period: 0.01 keeps every tenth pair of samples, paired as the
    full-rate logs are (the state sample after the reference's): a tenth of
    the samples, and the figures of every tick (streamed: the same
    tracking figures to 1e-12)."""
    from opspace.apps import run as run_app
    from opspace.diagrams.scenario import load_scenario

    def go(text):
        scenario = load_scenario("free_motion", text)
        return run_app.run(scenario, "x", None, record=False, progress=False,
                           plots_on=False)  # fmt: skip

    full = go("duration: 3.0")
    tenth = go("{duration: 3.0, log_period: 0.01}")
    n_full, n_tenth = full.logs["state"].shape[1], tenth.logs["state"].shape[1]
    assert abs(n_tenth - n_full / 10) <= 2
    for key in ("position_error_max_m", "orientation_error_max_rad"):
        assert tenth.metrics[key] == pytest.approx(full.metrics[key], rel=1e-12)
    # the per-tick torque figures are kept from every tick (not per sample)
    for key in ("torque_max_Nm", "torque_jump_max_Nm", "torque_jump_p99_Nm"):
        assert tenth.metrics[key] == pytest.approx(full.metrics[key], abs=1e-12)
    # (kept as the figures of every tick's: not one number a tick)
    assert "tau_jump_per_tick" not in tenth.logs
    assert tenth.logs["tau_jump_figures"].shape == (2,)
    # (from the tenth's own samples the jumps would be some ten ticks' worth)
    sampled = np.abs(np.diff(tenth.logs["tau"], axis=1)).max(axis=0)
    assert np.percentile(sampled, 99) > 2 * full.metrics["torque_jump_p99_Nm"]
    with pytest.raises(ValueError, match="log_period must be 0 or a multiple"):
        load_scenario("free_motion", "log_period: 0.0015")


def test_a_long_run_says_while_its_metrics_are_computed(monkeypatch, capsys):
    """A run of at least SAY_METRICS_AFTER seconds prints a line before its
    metrics and plots (minutes on a whole canopy job) and their time after;
    a shorter one does not."""
    from opspace.apps import run as run_app
    from opspace.diagrams.scenario import load_scenario

    scenario = load_scenario("free_motion", "duration: 0.2")
    monkeypatch.setattr(run_app, "SAY_METRICS_AFTER", 0.1)
    run_app.run(scenario, "x", None, record=False, plots_on=False)
    said = capsys.readouterr().err
    assert "metrics  computing" in said and "metrics  done in" in said
    monkeypatch.setattr(run_app, "SAY_METRICS_AFTER", 60.0)
    run_app.run(scenario, "x", None, record=False, plots_on=False)
    assert "metrics  computing" not in capsys.readouterr().err

"""`opspace compare --suite`: one short pair end to end, and the methods'
bad input."""

import json

import pytest

from opspace.apps import cli
from opspace.apps import compare_suite as cs

KEYS = {
    "feasible_error_max_m", "feasible_error_rms_m", "lost_error_max",
    "joint_speed_max_rad_s", "torque_max_Nm", "torque_jump_max_Nm",
    "time_to_goal_s", "success", "reason", "tick_us_median", "tick_us_p99",
}  # fmt: skip


def _pair(tmp_path, method):
    base, text = cs.scenario_text(cs.Pair("wrist", method), 1.05)
    folder = tmp_path / f"wrist__{method}"
    folder.mkdir()
    return cs.run_pair(base, text, str(folder), False), folder


@pytest.mark.slow
def test_a_handling_method_beats_the_plain_osf_on_the_wrist_path(tmp_path):
    """The wrist path of the suite (5 % mass error): the plain OSF kicks at
    the straight wrist (its largest torque jump is far above the method's),
    damped least squares and the QP pass it."""
    plain, folder = _pair(tmp_path, "plain")
    assert KEYS <= set(plain), KEYS - set(plain)
    assert json.loads((folder / "suite.json").read_text())["method"] == "plain"
    assert (folder / "suite_series.npz").exists()
    assert not plain["success"] and "torque jump" in plain["reason"]
    for method in ("dls", "qp"):
        figures, _ = _pair(tmp_path, method)
        assert figures["success"], figures["reason"]
        assert figures["torque_jump_max_Nm"] < 0.1 * plain["torque_jump_max_Nm"]
        assert figures["feasible_error_max_m"] < 1e-3
    assert figures["qp_unsolved_ticks"] == 0
    assert figures["qp_iterations_median"] >= 1


@pytest.mark.parametrize(
    "argv, words",
    [
        (["run", "wrist_plain_osf", "--scenario_text", "handling: !Bogus {}"],
         "unknown variant '!Bogus'"),
        (["run", "wrist_plain_osf", "--scenario_text",
          "handling: !Blended {low: 0.2, high: 0.1}"], "thresholds out of order"),
        (["run", "wrist_plain_osf", "--scenario_text",
          "handling: !RobustQp {position_weight: 0}"],
         "handling.position_weight must be > 0"),
        (["run", "wrist_plain_osf", "--scenario_text",
          "handling: !RobustQp {regularization: -1}"], "handling.regularization"),
        (["run", "wrist_plain_osf", "--scenario_text",
          "handling: !DampedLeastSquares {threshold: 0}"], "handling.threshold"),
        (["run", "wrist_plain_osf", "--scenario_text",
          "handling: !SingularValueFilter {mode: clip}"], "handling.mode"),
        (["run", "wrist_feasible_svd", "--scenario_text",
          "handling: !DampedLeastSquares {}"], "two handling methods"),
        (["run", "canopy_polishing", "--scenario_text", "handling: !RobustQp {}"],
         "not with base"),
        (["compare", "--suite", "--methods", "plain,bogus"], "unknown bogus"),
        (["compare", "--suite", "--paths", "nowhere"], "unknown nowhere"),
        (["compare", "--suite", "--mass-error", "5"], "--mass-error"),
        (["compare", "runs/a"], "compare needs two run folders"),
    ],
)  # fmt: skip
def test_bad_method_input_is_one_line(tmp_path, capsys, argv, words):
    if argv[0] == "run":
        argv = [*argv, "--no-replay", "--out", str(tmp_path / "out")]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert words in err[0], err[0]
    assert not (tmp_path / "out").exists()

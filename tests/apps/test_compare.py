"""opspace compare: joint differences and per-axis errors of two runs."""

import numpy as np
import pytest

from opspace.apps import cli
from opspace.apps.compare import compare_logs


def _log(q, e_scale, q_v=None):
    n = q.shape[1]
    log = {
        "state": np.vstack([q, np.zeros_like(q)]),
        "derived_e_p_W": e_scale * np.ones((3, n)),
        "derived_e_o_W": e_scale * np.ones((3, n)) * np.array([[1], [2], [0]]),
    }
    if q_v is not None:
        log["derived_q_v"] = q_v
    return log


def test_compare_logs_figures():
    q = np.linspace(0, 1, 20).reshape(2, 10)
    a = _log(q, 1e-4)
    b = _log(q + np.array([[1e-3], [-2e-3]]), 2e-4, q_v=np.full((1, 10), -5e-4))
    result = compare_logs(a, b)
    np.testing.assert_allclose(result["joint_difference_max"], [1e-3, 2e-3])
    np.testing.assert_allclose(result["error_ratio_b_over_a"][:5], [2, 2, 2, 2, 2])
    assert result["error_ratio_b_over_a"][5] is None  # no error on either
    assert result["virtual_displacement_max_b"] == pytest.approx(5e-4)
    assert result["virtual_displacement_max_a"] is None
    with pytest.raises(ValueError, match="not the same robot"):
        compare_logs(a, _log(np.zeros((3, 10)), 1.0))


def test_compare_refuses_a_folder_without_a_run(tmp_path, capsys):
    assert cli.main(["compare", str(tmp_path), str(tmp_path)]) == 2
    assert "holds no log.npz" in capsys.readouterr().err

"""A wheel that works outside the repository: built from the tree, installed
(not editable) into a fresh venv in a temporary folder, and run from there:
`opspace list`, `opspace run free_motion`, `opspace identify puma560` find
their models, scenarios and data as package data. To stay fast, the fresh
venv takes the dependencies (drake, numpy, ...) from the development venv's
site-packages through a .pth line (its editable finder is not loaded that
way); opspace itself comes from the wheel only."""

import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(argv, cwd, timeout=300):
    done = subprocess.run(argv, cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)  # fmt: skip
    assert done.returncode == 0, (argv, done.stdout[-2000:], done.stderr[-2000:])
    return done.stdout


@pytest.mark.slow
def test_the_wheel_runs_from_a_fresh_venv_outside_the_repository(tmp_path):
    wheels = tmp_path / "wheels"
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps",
          "--quiet", str(ROOT), "-w", str(wheels)], cwd=tmp_path)  # fmt: skip
    (wheel,) = wheels.glob("opspace-*.whl")
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", str(venv)], cwd=tmp_path)
    python = venv / "bin" / "python"
    site = Path(
        _run(
            [
                str(python),
                "-c",
                "import sysconfig; print(sysconfig.get_paths()['purelib'])",
            ],
            tmp_path,
        ).strip()
    )
    (site / "opspace_dependencies.pth").write_text(sysconfig.get_paths()["purelib"])
    _run([str(python), "-m", "pip", "install", "--no-deps", "--no-index", "--quiet",
          str(wheel)], cwd=tmp_path)  # fmt: skip
    where = _run([str(python), "-c", "import opspace.models, opspace; "
                  "print(opspace.models.__file__)"], tmp_path)  # fmt: skip
    assert str(venv) in where and str(ROOT) not in where, where
    opspace = str(venv / "bin" / "opspace")
    env = dict(os.environ, PYTHONPATH="")
    listing = subprocess.run([opspace, "list"], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=120)  # fmt: skip
    assert listing.returncode == 0, listing.stderr
    assert "canopy_polishing" in listing.stdout and "free_motion" in listing.stdout
    out = tmp_path / "fm"
    # the numpy law: the wheel's own numba cache would compile the kernels
    # afresh (70-110 s), which the compiled-kernel tests cover
    _run([opspace, "run", "free_motion", "--duration", "0.3", "--no-replay",
          "--scenario_text", "controller: {compiled_kernels: false}",
          "--out", str(out)], cwd=tmp_path)  # fmt: skip
    assert (out / "metrics.json").exists()
    report = _run([opspace, "identify", "puma560"], cwd=tmp_path)
    assert "s5" in report and "agrees" in report

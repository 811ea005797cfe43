"""Hostile input, one case per kind, across the subcommands: every one is a
single line on stderr (status 2), writes nothing, and neither hangs nor
grows; Meshcat listens on loopback unless asked; SIGTERM keeps what ran
(docs/reliability.md, "Hostile input")."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from opspace.apps import cli
from opspace.apps import sweep as sw

OPSPACE = [sys.executable, "-m", "opspace.apps.cli"]


def _one_line_error(capsys, argv, words, status=2):
    assert cli.main(argv) == status, argv
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert words in err[0], err[0]
    return err[0]


# -- scenario text: YAML beyond the typed loader, numbers that cannot run --

SCENARIO_TEXT = [
    ("trajectory: !Quintic 5", "trajectory takes a mapping of fields"),
    ("trajectory: !Quintic [1, 2]", "trajectory takes a mapping of fields"),
    ("force: !Square 3", "force takes a mapping of fields"),
    ("controller: 5", "controller takes a mapping of fields"),
    ("controller: [1, 2]", "controller takes a mapping of fields"),
    ("initial: {q: 5}", "initial.q takes a list"),
    ("duration: abc", "duration must be a number, got 'abc'"),
    ('duration: "abc"', "duration must be a number, got 'abc'"),
    ("duration: [1]", "duration takes a single value"),
    ("robot: [puma560]", "robot takes a single value"),
    ("plant: {time_step: abc}", "plant.time_step must be a number"),
    ("sensor: {compensate_tool_inertia: maybe}", "must be true or false"),
    ("[" * 300 + "]" * 300, "nested more than 24 levels deep"),
    ("a: {" * 300 + "}" * 300, "nested more than 24 levels deep"),
    ("initial: {q: [" + ", ".join(["0"] * 5000) + "]}", "a list of more than 1000"),
    ("a: &x 1\nb: *x", "YAML aliases"),
    ("duration: 1\n  bad: [", "not valid YAML (line 2"),
    ("42", "not a scenario"),
    ("{1: 2}", "unknown key '1'"),
    ("? [1]\n: 2", "a key must be a name"),
    ("force: !Square {interval: 1e-20}", "force.interval must be ≥ 0.001 s"),
    ("task: {period: 1e-9}", "task.period must be ≥ plant.time_step"),
    ("sensor: {period: 1e-9}", "sensor.period must be ≥ plant.time_step"),
    ("duration: 0.0005", "duration must be at least two control ticks"),
    ("trajectory: !Quintic {duration: 1e-9}", "trajectory.duration must be ≥"),
    ("trajectory: !Ellipse {period: 1e-9}", "trajectory.period must be ≥"),
    ("controller: {rcond: -1}", "controller.rcond must be in (0, 0.1]"),
    ("controller: {contact_average_time: 0}", "controller.contact_average_time"),
    ("metrics: {contact_threshold: -1}", "metrics.contact_threshold must be ≥ 0"),
    ("plant: {time_step: 1e-9}", "plant.time_step must be in [0.0001, 0.05]"),
    ("plant: {contact_surface_representation: bogus}",
     "plant.contact_surface_representation must be one of"),
    ("plant: {penetration_allowance: -1}", "plant.penetration_allowance must be > 0"),
    ("plant: {stiction_tolerance: 0}", "plant.stiction_tolerance must be > 0"),
    ("plant: {sap_near_rigid_threshold: -1}", "plant.sap_near_rigid_threshold"),
    ("robot: puma560_xr4000\ninitial: {q: [0, 0, 0, 0, -30, 90, 0, 45, 0]}\n"
     "base: {link: {rate: 5000}}", "base.link.rate must be ≤ 1000 Hz"),
    ("posture_reference: {period: 1e-9}", "posture_reference.period must be ≥"),
]  # fmt: skip


@pytest.mark.parametrize("text, words", SCENARIO_TEXT)
def test_scenario_text_refused_in_one_line(tmp_path, capsys, text, words):
    out = tmp_path / "out"
    argv = ["run", "free_motion", "--no-replay", "--out", str(out)]
    start = time.perf_counter()
    _one_line_error(capsys, argv + ["--scenario_text", text], words)
    assert time.perf_counter() - start < 10.0
    assert not out.exists()


def test_a_tag_alone_is_the_variant_with_its_defaults(capsys):
    assert cli.main(["run", "free_motion", "--print-scenario",
                     "--scenario_text", "trajectory: !Ellipse"]) == 0  # fmt: skip
    assert "period: 10.0" in capsys.readouterr().out


# -- scenario files --------------------------------------------------------


def _file_cases(tmp: Path):
    big = tmp / "big.scenario.yaml"
    big.write_text("initial: {q: [" + ", ".join(["0.0"] * 400_000) + "]}\n")
    binary = tmp / "binary.scenario.yaml"
    binary.write_bytes(bytes(range(256)))
    secret = tmp / "notes.txt"
    secret.write_text("password: hunter2 is not a scenario field\n")
    loop = tmp / "loop.scenario.yaml"
    loop.symlink_to(loop)
    folder = tmp / "folder.scenario.yaml"
    folder.mkdir()
    return [
        (str(big), "bytes: not a scenario"),
        (str(binary), "not UTF-8 text"),
        (str(secret), "unknown key 'password'"),
        (str(loop), "no scenario"),
        (str(folder), "no scenario"),
        ("/etc/passwd", "not a scenario"),
        ("", "no scenario"),
    ]


def test_scenario_files_refused_in_one_line_naming_the_file(tmp_path, capsys):
    for path, words in _file_cases(tmp_path):
        out = tmp_path / "out"
        line = _one_line_error(
            capsys, ["run", path, "--no-replay", "--out", str(out)], words
        )
        assert "hunter2" not in line  # a file is named, never quoted
        assert not out.exists()


def test_a_scenario_files_name_keeps_the_default_folder_inside_runs(
    tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    odd = tmp_path / "...scenario.yaml"
    odd.write_text("duration: 0.004\n")
    assert cli.main(["run", str(odd), "--no-replay"]) == 0
    capsys.readouterr()
    written = [p for p in tmp_path.rglob("metrics.json")]
    assert len(written) == 1
    assert written[0].parent.parent == tmp_path / "runs", written


# -- output places ---------------------------------------------------------


def test_output_places_are_checked_before_anything_runs(tmp_path, capsys):
    a_file = tmp_path / "file"
    a_file.write_text("x")
    run_dir = tmp_path / "run"
    (run_dir / "log.npz").mkdir(parents=True)
    cases = [
        (["run", "free_motion", "--no-replay", "--out", "/proc/opspace"],
         "--out /proc/opspace: cannot write there"),
        (["run", "free_motion", "--no-replay", "--out", str(a_file)],
         "a file, not a folder"),
        (["run", "free_motion", "--no-replay", "--out", str(run_dir)],
         "cannot write log.npz there"),
        (["diagram", "free_motion", "--out", "/proc/opspace/d.png"],
         "--out /proc/opspace/d.png: cannot write there"),
        (["view", "puma560", "--no-wait", "--html", "/proc/x.html"],
         "--html /proc/x.html: cannot write there"),
        (["sweep", "free_motion", "--set", "duration=0.01", "--out", "/proc/sw"],
         "--out /proc/sw: cannot write there"),
    ]  # fmt: skip
    for argv, words in cases:
        start = time.perf_counter()
        _one_line_error(capsys, argv, words)
        assert time.perf_counter() - start < 10.0, argv
    assert not Path("/proc/opspace").exists()
    assert sorted(p.name for p in run_dir.iterdir()) == ["log.npz"]


# -- the command line of the other subcommands -----------------------------


@pytest.mark.parametrize(
    "argv, words",
    [
        (["view", "puma560", "--no-wait", "--q", "nan", "0", "0", "0", "0", "0"],
         "--q: value 1 must be finite"),
        (["view", "puma560", "--no-wait", "--q", "1e300", "0", "0", "0", "0", "0"],
         "--q: values must be within"),
        (["view", "puma560", "--no-wait", "--meshcat-host", "a b"],
         "--meshcat-host 'a b': not a host name"),
        (["run", "free_motion", "--no-replay", "--meshcat", "--meshcat-host", "x;y"],
         "not a host name"),
        (["bench", "--samples", "100000000000"], "--samples must be in"),
        (["bench", "--cost-map", "free_motion=1e9"], "SECONDS must be in (0, 3600]"),
        (["bench", "--cost-map", "free_motion=nan"], "SECONDS must be in"),
        (["bench", "--cost-map", "free_motion=2s"], "SECONDS must be a number"),
        (["bench", "--cost-map", "=2"], "give a scenario name or file"),
        (["bench", "--cost-map", "no_such_scenario"],
         "--cost-map 'no_such_scenario': no scenario"),
        (["sweep", "free_motion", "--set", "x=" + ",".join(map(str, range(40))),
          "--set", "y=" + ",".join(map(str, range(40)))], "1600 points"),
        (["sweep", "free_motion", "--set", "duration=" + "[" * 40 + "]" * 40],
         "nested deeper"),
        (["sweep", "free_motion", "--set", "duration=0.01",
          "--scenario_text", "trajectory: !Quintic 3"], "trajectory takes a mapping"),
        (["sweep", "free_motion", "--set", "duration=0.01",
          "--scenario_text", "a: ["], "not valid YAML"),
        (["sweep", "free_motion", "--set", "duration=0.01",
          "--scheduler", "ftp://host:8786"], "unknown scheme 'ftp'"),
        (["sweep", "free_motion", "--set", "duration=0.01",
          "--scheduler", "tcp://nohostport"], "expected HOST:PORT"),
        (["diagram", "free_motion", "--out", "x.gif"], "--out must end in"),
        (["identify", "two_link"], "identify knows"),
    ],
)  # fmt: skip
def test_arguments_refused_in_one_line(tmp_path, capsys, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    _one_line_error(capsys, argv, words)
    assert not (tmp_path / "runs").exists()


def test_a_sweep_text_with_a_tag_resolves(tmp_path):
    points = sw.make_points([sw.parse_set("duration=0.01,0.02")],
                            "trajectory: !Ellipse {period: 4}")  # fmt: skip
    sw.resolve("free_motion", points)
    assert all("EllipsePath" not in p.resolved for p in points)
    assert all("!Ellipse" in p.resolved for p in points)


# -- a scheduler that is not one -------------------------------------------


def _server(behaviour):
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    stop = threading.Event()

    def serve():
        listener.settimeout(0.2)
        while not stop.is_set():
            try:
                connection, _ = listener.accept()
            except TimeoutError:
                continue
            if behaviour == "garbage":
                connection.sendall(os.urandom(64) * 64)
                connection.close()
            # "silent": accept and never answer

    threading.Thread(target=serve, daemon=True).start()
    return listener.getsockname()[1], stop


@pytest.mark.parametrize("behaviour", ["silent", "garbage"])
def test_a_scheduler_that_does_not_answer_is_refused(capsys, monkeypatch, behaviour):
    monkeypatch.setattr(sw, "CONNECT_TIMEOUT", 2.0)
    port, stop = _server(behaviour)
    try:
        start = time.perf_counter()
        _one_line_error(
            capsys, ["sweep", "free_motion", "--set", "duration=0.01",
                     "--scheduler", f"tcp://127.0.0.1:{port}"],
            f"--scheduler tcp://127.0.0.1:{port}",
        )  # fmt: skip
        assert time.perf_counter() - start < 30.0
    finally:
        stop.set()


# -- damaged run folders ---------------------------------------------------


def test_compare_refuses_damaged_run_folders(tmp_path, capsys):
    good = tmp_path / "good"
    good.mkdir()
    arrays = {"state": np.zeros((12, 5)), "derived_e_p_W": np.zeros((3, 5)),
              "derived_e_o_W": np.zeros((3, 5))}  # fmt: skip
    np.savez(good / "log.npz", **arrays)
    cases = {}
    truncated = tmp_path / "truncated"
    truncated.mkdir()
    (truncated / "log.npz").write_bytes((good / "log.npz").read_bytes()[:200])
    cases[truncated] = "damaged or not a run's log"
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    np.savez(foreign / "log.npz", something=np.zeros(3))
    cases[foreign] = "not a run's log (no state"
    pickled = tmp_path / "pickled"
    pickled.mkdir()
    np.savez(pickled / "log.npz", **{**arrays, "state": np.array([{}, {}], object)})
    cases[pickled] = "damaged or not a run's log"
    shapes = tmp_path / "shapes"
    shapes.mkdir()
    np.savez(shapes / "log.npz", **{**arrays, "derived_e_p_W": np.zeros((2, 5))})
    cases[shapes] = "'derived_e_p_W' has the shape"
    folder_npz = tmp_path / "folder_npz"
    (folder_npz / "log.npz").mkdir(parents=True)
    cases[folder_npz] = "holds no log.npz"
    for folder, words in cases.items():
        _one_line_error(capsys, ["compare", str(good), str(folder)], words)
    assert cli.main(["compare", str(good), str(good)]) == 0


# -- the network: Meshcat on loopback --------------------------------------


def _listening_addresses(pid: int) -> list[str]:
    """The local addresses of the TCP sockets ``pid`` listens on (from
    /proc: its socket inodes, and the kernel's tables)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:  # LISTEN
                found.append(fields[1])
    return found


def _loopback(address: str) -> bool:
    host = address.split(":")[0]
    return host in ("0100007F", "00000000000000000000000001000000")


@pytest.mark.parametrize("host, local", [(None, True), ("0.0.0.0", False)])
def test_meshcat_listens_on_loopback_unless_asked(host, local):
    argv = [*OPSPACE, "view", "puma560"]
    if host is not None:
        argv += ["--meshcat-host", host]
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        addresses = []
        while time.monotonic() < deadline and not addresses:
            time.sleep(0.3)
            addresses = _listening_addresses(process.pid)
        assert addresses, "opspace view never listened"
        assert all(_loopback(a) for a in addresses) == local, addresses
    finally:
        process.send_signal(signal.SIGINT)
        process.wait(timeout=30)


# -- signals ---------------------------------------------------------------


def _simulating(progress: str) -> bool:
    """The run's first progress line (written at its first step) in what it
    said."""
    return "t =" in progress


def test_sigterm_keeps_what_ran_and_exits_143(tmp_path):
    out = tmp_path / "run"
    process = subprocess.Popen(
        [*OPSPACE, "run", "free_motion", "--no-replay", "--duration", "600",
         "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    # signalled 3 s after it starts to simulate (its first progress line: on
    # a loaded machine the imports and the diagram can take longer than a
    # fixed wait)
    said: list[str] = []
    reader = threading.Thread(target=lambda: said.extend(iter(
        lambda: process.stderr.read(1), "")), daemon=True)  # fmt: skip
    reader.start()
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and not _simulating("".join(said)):
        time.sleep(0.5)
    time.sleep(3.0)
    process.send_signal(signal.SIGTERM)
    process.wait(timeout=120)
    reader.join(timeout=10)
    err = "".join(said)
    assert process.returncode == 143, err
    import json

    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["partial"] is True
    assert metrics["simulated_time_s"] > 0.0
    assert "interrupted" in err


@pytest.mark.parametrize("name", ["SIGINT", "SIGTERM"])
def test_a_signal_while_meshcat_starts_is_delivered_after_it(name):
    """Drake's Meshcat logs "listening" through Python's logging from inside
    its constructor; a Ctrl-C (or SIGTERM) handled there raised inside that
    call and Drake's C++ logger swallowed it ("LOG ERROR"), so that a
    command went on as if none came. Sent exactly then (by a logging
    handler), it now arrives once the server has started."""
    code = (
        "import logging, os, signal\n"
        "from opspace.apps import signals\n"
        "from opspace.apps.meshcat_server import start_meshcat\n"
        "class Kick(logging.Handler):\n"
        "    def emit(self, record):\n"
        "        if 'listening' in record.getMessage():\n"
        f"            os.kill(os.getpid(), signal.{name})\n"
        "            sum(range(100000))\n"  # (bytecode: the handler runs here)
        "logging.getLogger('drake').addHandler(Kick())\n"
        "signals.install()\n"
        "try:\n"
        "    start_meshcat('localhost')\n"
        "    print('lost')\n"
        "except KeyboardInterrupt as e:\n"
        "    print('delivered', type(e).__name__, signals.received())\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True,
                          text=True, timeout=60)  # fmt: skip
    expected = {"SIGINT": "KeyboardInterrupt None", "SIGTERM": "Terminated 15"}
    assert done.stdout.strip() == f"delivered {expected[name]}", done.stderr
    assert "LOG ERROR" not in done.stderr

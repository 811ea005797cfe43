"""What ``opspace COMMAND --help`` says: a few plain sentences and examples
per subcommand (the modules' docstrings are for readers of the code)."""

from __future__ import annotations

#: command -> (description, examples)
HELP = {
    "list": (
        "Lists the shipped scenarios, one a line: its name, the thesis figure "
        "it reproduces, and what it does.",
        ["opspace list"],
    ),
    "run": (
        "Runs one scenario (a shipped name or a .scenario.yaml file) with a "
        "progress bar, prints its metrics, and writes metrics.json, log.npz, "
        "plots and a self-contained Meshcat replay into a folder (runs/NAME "
        "by default). Any field can be changed with --scenario_text. Ctrl-C "
        "or SIGTERM stops the run and keeps what ran. A bad input is one line "
        "on stderr and exit status 2; nothing is written then.",
        [
            "opspace run free_motion",
            "opspace run canopy_polishing --meshcat --realtime",
            'opspace run free_motion --scenario_text "controller_model: '
            '{mass_scale: 1.1}" --out runs/mass10',
            'opspace run wrist_plain_osf --scenario_text "handling: !RobustQp {}"',
            "opspace run free_motion --print-scenario > mine.scenario.yaml",
            "opspace run free_motion --json --no-replay",
        ],
    ),
    "view": (
        "Shows a robot model in Meshcat with its frames and joint sliders, "
        "and prints where the tool is and how far the pose is from a "
        "singularity (det J and the smallest singular value at the wrist "
        "point). Meshcat listens on this machine only unless --meshcat-host "
        "says otherwise.",
        [
            "opspace view puma560_xr4000",
            "opspace view puma560 --pose qA",
            "opspace view puma560 --q 0 -45 135 0 5 0 --no-wait --html out.html",
        ],
    ),
    "live": (
        "Runs a scenario's robot in real time, steered from the Meshcat page: "
        "sliders and keys move the tool's target, buttons switch the "
        "singularity-handling method while the robot runs (the command blends "
        "over 0.1 s: no kick), drop the target into the nearest singularity or "
        "reset, and gauges show the distance to each singularity, the joint "
        "speeds and the contact force. Escape, Stop or Ctrl-C ends it.",
        [
            "opspace live",
            "opspace live force_steps_fixed_base --method dls",
            "opspace live canopy_polishing --record runs/live.html",
        ],
    ),
    "diagram": (
        "Draws the Drake diagram of a scenario's run (the station, the "
        "controller stack and the loggers) with Graphviz.",
        [
            "opspace diagram force_steps_fixed_base --out diagram.png",
            "opspace diagram canopy_polishing --depth 1 --out top.svg",
        ],
    ),
    "compare": (
        "Compares two run folders of the same robot: the largest difference "
        "of each joint and each run's largest error per world axis. With "
        "--suite, runs every singularity-handling method on every singular "
        "path of the PUMA (5 % mass error) and writes a table, JSON and "
        "pictures (docs/results.md).",
        [
            "opspace compare runs/vn_plain runs/vn",
            "opspace compare --suite --workers 2",
            "opspace compare --suite --paths wrist,elbow --methods plain,dls,qp",
        ],
    ),
    "sweep": (
        "Runs a scenario over the cartesian product of parameter values on "
        "Dask (local worker processes, or a running Dask scheduler), one "
        "normal run a point, and writes a summary table, CSV, JSON and a plot "
        "of each metric when one parameter varies. A failed point is "
        "recorded and the others go on; run the same command again to run "
        "only the points not finished.",
        [
            "opspace sweep free_motion --set controller_model.mass_scale=0.9,1.0,1.1",
            "opspace sweep virtual_wrist --set virtual_joints.inertia_scale="
            "0.01,0.1,1 --no-replay",
            "opspace sweep free_motion --set duration=2 --scheduler "
            "tcp://10.0.0.5:8786",
        ],
    ),
    "identify": (
        "Prints the singularity report of chapter 4 for a robot: the factors "
        "of det J, their families, the directions lost, their types, and "
        "whether the thesis's statements hold on the model.",
        ["opspace identify puma560", "opspace identify pa10 --json"],
    ),
    "bench": (
        "Measures the controller's cost per tick (every handling method, "
        "with Drake's C++ InverseDynamicsController in the same run as the "
        "yardstick), the simulation speed of some scenarios, and where the "
        "time of a run goes.",
        [
            "opspace bench",
            "opspace bench --json",
            "opspace bench --long 600",
            "opspace bench --no-scenarios --no-methods --long 10 60 600",
            "opspace bench --no-scenarios --no-methods --cost-map canopy_polishing=20",
        ],
    ),
}


def description(command: str) -> str:
    return HELP[command][0]


def epilog(command: str) -> str:
    return "examples:\n" + "\n".join(f"  {line}" for line in HELP[command][1])


__all__ = ["HELP", "description", "epilog"]

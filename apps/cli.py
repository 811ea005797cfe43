"""The ``opspace`` command.

Subcommands grow with the project; each lives in its own module of
``opspace.apps`` with ``add_arguments(parser)`` and ``main(args) -> int``.
Errors a user can make (an unknown robot, a missing model file, a bad value,
an argument that does not fit: every one a ``ConfigError``) end the command
with one line on stderr and exit status 2. Anything else is a bug in
opspace: its traceback is printed, with a line that says so, and the
command exits with status 1.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback

from opspace.analysis.validation import ConfigError

from . import help_texts, signals

#: (name, help) of every subcommand; its module is opspace.apps.<name>
#: (``list``'s: opspace.apps.scenario_list).
SUBCOMMANDS = (
    ("list", "the scenarios, one line each"),
    ("run", "run one scenario: metrics, logs, plots and a Meshcat replay"),
    ("view", "show a robot model and its frames in Meshcat"),
    ("live", "steer the robot live in Meshcat and switch its handling method"),
    ("diagram", "the picture of a run's diagram (Graphviz)"),
    ("compare", "two runs side by side, or every handling method (--suite)"),
    ("sweep", "a parameter sweep over a scenario, on Dask"),
    ("identify", "the singularity report of chapter 4"),
    ("bench", "controller cost per tick and simulation speed"),
)


def subcommand_module(name: str):
    """The module of a subcommand (``add_arguments``, ``main``), imported
    when first asked for: ``opspace run`` loads what a run needs, not the
    benchmark's or the identification's libraries (``opspace --version``
    took 6–7 s with every subcommand imported, measured on a loaded 2-core
    machine)."""
    module = "scenario_list" if name == "list" else name
    return importlib.import_module(f"opspace.apps.{module}")


#: What a user's input can cause (one line, status 2); anything else is a bug.
USER_ERRORS = (ConfigError,)


def version() -> str:
    """The installed distribution's version."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as distribution_version

    try:
        return distribution_version("opspace")
    except PackageNotFoundError:  # pragma: no cover (run from a bare tree)
        return "unknown"


def make_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command's parser; with ``command`` (a subcommand's name) only that
    subcommand's arguments are declared (and its module imported): the
    others keep their names and help, enough for the top-level ``--help``."""
    parser = argparse.ArgumentParser(
        prog="opspace",
        description="Singularity-robust operational space control of a PUMA 560 "
        "on a Nomad XR4000 (Drake). Run a subcommand with --help for what it "
        "does and examples.",
        epilog="examples:\n  opspace list\n  opspace run free_motion\n"
        "  opspace view puma560\n  opspace compare --suite",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"opspace {version()}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for name, help_text in SUBCOMMANDS:
        sub = subparsers.add_parser(
            name, help=help_text, description=help_texts.description(name),
            epilog=help_texts.epilog(name),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )  # fmt: skip
        if command is None or command == name:
            module = subcommand_module(name)
            module.add_arguments(sub)
            sub.set_defaults(_main=module.main)
    _complete(parser)
    return parser


def _complete(parser) -> None:
    """Shell completion when argcomplete is installed (``eval
    "$(register-python-argcomplete opspace)"``); nothing otherwise."""
    try:
        import argcomplete
    except ImportError:
        return
    argcomplete.autocomplete(parser)


def _command_in(argv: list[str]) -> str | None:
    """The subcommand ``argv`` names (its first word not an option; the
    top-level options take no value), or None."""
    names = {name for name, _ in SUBCOMMANDS}
    for word in argv:
        if not word.startswith("-"):
            return word if word in names else None
    return None


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command_in(argv)
    if command is None and "_ARGCOMPLETE" not in os.environ:
        command = ""  # none named: only argparse's usage, help or error
    parser = make_parser(command)  # (a completion request: every subcommand)
    args = parser.parse_args(argv)
    signals.install()
    try:
        status = args._main(args)
    except USER_ERRORS as error:
        print(f"opspace {args.command}: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (``opspace list | head``)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        # A Ctrl-C (or SIGTERM) outside the simulation (e.g. a second one
        # while a run's files are written): each file is complete or absent
        # (written under a temporary name, then renamed), metrics.json last.
        what = (" (files written so far are complete; metrics.json is written "
                "last)" if args.command == "run" else "")  # fmt: skip
        print(f"opspace {args.command}: interrupted{what}", file=sys.stderr)
        return signals.exit_status()
    except Exception:  # a bug: say so, with its traceback
        traceback.print_exc()
        print(
            f"opspace {args.command}: internal error (a bug in opspace, not in "
            "your input): please report it with the traceback above",
            file=sys.stderr,
        )
        return 1
    if signals.received() is not None:  # terminated: what ran was kept
        return signals.exit_status()
    return status


if __name__ == "__main__":
    sys.exit(main())

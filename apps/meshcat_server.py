"""The Meshcat server of a command: bound to this machine unless asked.

Drake's own default host is every interface (``*``): anyone who can reach
the machine could open the page, watch, and press its buttons. opspace binds
it to ``localhost`` (loopback) by default; ``--meshcat-host HOST`` binds it
elsewhere (``0.0.0.0`` or ``*``: every interface, for a page opened from
another machine on a network you trust; docs/reliability.md says the risk).
A server that only records a replay is started quietly.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import re

from opspace.analysis.validation import ConfigError

#: The default host: loopback only.
DEFAULT_HOST = "localhost"

_HOST = re.compile(r"^(\*|[A-Za-z0-9_.:-]{1,253})$")


def check_host(host: str) -> str:
    """What Meshcat is to bind for ``host``: ``localhost``, ``*`` and a
    numeric address as they are, another name resolved to its numeric
    address here (Drake's server given a name that does not resolve, or
    one like ``localhost.``, retries for minutes)."""
    import ipaddress
    import socket

    if not isinstance(host, str) or not _HOST.match(host):
        raise ConfigError(
            f"--meshcat-host {host!r}: not a host name or address (e.g. "
            "localhost, 127.0.0.1, or 0.0.0.0 for every interface)"
        )
    if host in ("*", DEFAULT_HOST):
        return host
    try:
        ipaddress.ip_address(host)
        return host
    except ValueError:
        pass
    try:
        return socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)[0][4][0]
    except (OSError, UnicodeError) as error:
        raise ConfigError(
            f"--meshcat-host {host}: the name does not resolve ({error})"
        ) from None


def start_meshcat(host: str = DEFAULT_HOST, *, quiet: bool = False):
    """A Meshcat server bound to ``host``; ``quiet`` keeps Drake's startup
    line off the terminal (a recording nobody opens live)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    params = MeshcatParams()
    params.host = check_host(host)
    logger = logging.getLogger("drake")
    previous = logger.level if quiet else None
    if quiet:
        logger.setLevel(logging.WARNING)
    try:
        with _signals_held():
            return Meshcat(params)
    except RuntimeError as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else ""
        raise ConfigError(
            f"--meshcat-host {host}: Meshcat cannot listen there ({first})"
        ) from None
    finally:
        if previous is not None:
            logger.setLevel(previous)


@contextlib.contextmanager
def _signals_held():
    """Ctrl-C and SIGTERM held while Drake's Meshcat starts, delivered once
    it has: its constructor logs "listening" through Python's logging (a
    Python call inside C++), and a KeyboardInterrupt raised there was
    swallowed by the C++ logger. A Ctrl-C the moment the server listened
    was then lost (1 of 6 tries on a loaded machine: ``opspace view``
    waited on for good). Outside the main thread: nothing held."""
    import signal
    import threading

    names = (signal.SIGINT, signal.SIGTERM)
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {n: signal.getsignal(n) for n in names}
    held = [n for n in names if callable(previous[n])]  # (Python's own)
    caught: list[int] = []
    for n in held:
        signal.signal(n, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        for n in held:
            signal.signal(n, previous[n])
        for signum in caught[:1]:
            signal.raise_signal(signum)  # the handler of before, now


def add_host_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--meshcat-host",
        default=DEFAULT_HOST,
        metavar="HOST",
        help="where Meshcat listens (default localhost: this machine only; "
        "0.0.0.0 opens the page, and its controls, to every machine that can "
        "reach this one)",
    )


__all__ = ["DEFAULT_HOST", "add_host_argument", "check_host", "start_meshcat"]

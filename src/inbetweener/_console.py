"""The ``inbetweener`` command's entry point (the console script and ``python -m``).

Ctrl-C or SIGTERM while the command line is still being imported: one line and the exit
code of the signal, never a traceback of the import it landed in (the command line takes
the signals over when it starts). This module imports nothing of ours, so the console
script's own ``from inbetweener._console import main`` is over before a signal could land
in it; what is left unguarded is Python's start-up itself (its ``site`` imports).
"""

from __future__ import annotations

import signal
import sys
from typing import NoReturn

__all__ = ["main"]


def main() -> None:
    """Run the command line with the start-up's signals handled (see the module)."""
    stops: list[int] = []

    def stop(signum: int, frame: object) -> None:
        stops.append(signum)
        if len(stops) == 1:
            raise KeyboardInterrupt

    def stopped() -> NoReturn:
        signum = stops[0] if stops else signal.SIGINT
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, signal.SIG_IGN)
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        sys.stderr.write("terminated\n" if signum == signal.SIGTERM else "interrupted\n")
        sys.exit(128 + signum)

    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, stop)
    try:
        from .cli import main as command_line
    except BaseException:
        if stops:
            stopped()
        raise
    if stops:  # one that Python dropped inside an import
        stopped()
    try:
        command_line()
    except KeyboardInterrupt:  # between the import and the command's own handlers
        stopped()

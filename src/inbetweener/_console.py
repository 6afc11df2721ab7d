"""The ``inbetweener`` command's entry point (the console script and ``python -m``).

Ctrl-C or SIGTERM while the command line is still being imported: one line and the exit
code of the signal once the imports are over, never a traceback of the import it landed in
(the command line takes the signals over when it starts). This module imports nothing of
ours, so the console script's own ``from inbetweener._console import main`` is over before
a signal could land in it; what is left unguarded is Python's start-up itself (its
``site`` imports).
"""

from __future__ import annotations

import gc
import importlib
import signal
import sys
from typing import NoReturn

__all__ = ["main"]

# What a command imports as soon as it runs, imported with the rest of the start-up.
_RENDERING = ("inbetweener.render", "inbetweener.scene")
_PRELOAD = {"render": _RENDERING, "demo": _RENDERING}


def main() -> None:
    """Run the command line with the start-up's signals handled (see the module)."""
    stops: list[int] = []
    # While the start-up imports run, a stop is only noted, and acted on when they end: an
    # interrupt raised in the middle of an import can land in one of importlib's callbacks,
    # where Python prints it as an ignored exception, traceback and all, and drops it.
    importing = True

    def stop(signum: int, frame: object) -> None:
        stops.append(signum)
        if len(stops) == 1 and not importing:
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
    # The start-up's imports with the cyclic collector off: they make hundreds of thousands
    # of objects that live as long as the process, and the collector went over them again
    # and again (a one-frame render 284 to 250 ms best, 20 alternating processes). Frozen
    # after, they are left out of every later collection; it is back on before any work.
    gc.disable()
    try:
        from .cli import main as command_line

        for name in _PRELOAD.get(sys.argv[1] if len(sys.argv) > 1 else "", ()):
            importlib.import_module(name)
    except BaseException:
        if stops:
            stopped()
        raise
    finally:
        gc.freeze()
        gc.enable()
    try:
        importing = False  # from here a stop interrupts, until the command line's own
        if stops:  # handlers take over; one noted during the imports ends it now
            stopped()
        command_line()
    except KeyboardInterrupt:  # between the import and the command's own handlers
        stopped()
    finally:
        # Python's exit ends with a collection over every object the libraries made at
        # import (numpy's, skia's, PyAV's: some 20-25 ms here, a tenth of a one-frame
        # render); frozen, they are skipped. Everything is still closed and freed as
        # before: files and writers are closed by the commands themselves, not by the
        # collector.
        gc.freeze()

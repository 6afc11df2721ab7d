import signal
import sys

# Ctrl-C or SIGTERM while the command line is still being imported: one line and the exit
# code of the signal, never a traceback of the import it landed in (the command line takes
# the signals over when it starts).
_stops: list[int] = []


def _stop(signum: int, frame: object) -> None:
    _stops.append(signum)
    if len(_stops) == 1:
        raise KeyboardInterrupt


def _stopped() -> None:
    signum = _stops[0] if _stops else signal.SIGINT
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    sys.stderr.write("terminated\n" if signum == signal.SIGTERM else "interrupted\n")
    sys.exit(128 + signum)


for _s in (signal.SIGINT, signal.SIGTERM):
    signal.signal(_s, _stop)
try:
    from .cli import main
except BaseException:
    if _stops:
        _stopped()
    raise
if _stops:  # one that Python dropped inside an import
    _stopped()
try:
    main()
except KeyboardInterrupt:  # between the import and the command's own handlers
    _stopped()

"""The ``inbetweener`` command line: each command is a docstring and a call into the library.

Bad input ends with one line naming the file and the place, and exit code 2; the project's
errors (:class:`inbetweener.errors.InbetweenerError`) are caught here, once. Start-up
imports only click: a command's module is imported when that command runs (``--help``
imports them all, to list them), and each command imports what it uses when it runs.
"""

from __future__ import annotations

import errno
import importlib
import os
import signal
import sys
import threading
from collections.abc import Sequence
from typing import Any, NoReturn

# Start-up costs the command line has no use for; a user's own setting of either wins.
# The commands' arrays are small and the render workers are processes: BLAS threads only
# cost time (about 50 ms of CPU to start them with numpy).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# pydantic looks for plugins in every installed distribution's entry points when it builds
# the first model (importlib.metadata and email, about 25 ms); the scene files need none.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

import click

from .. import __version__
from ..errors import InbetweenerError

__all__ = ["COMMAND_MODULES", "data_output", "main", "stop_requested"]

# Where each command lives (the module's COMMANDS list holds it).
COMMAND_MODULES = {
    "render": "render_commands",
    "demo": "render_commands",
    "check": "scene_commands",
    "upgrade": "scene_commands",
    "frames": "scene_commands",
    "smooth": "drawing_commands",
    "align": "drawing_commands",
    "import": "import_commands",
    "studio": "studio_commands",
}


class Group(click.Group):
    """Runs a command, turning bad input and a full disk into one line and exit code 2.

    Commands are found in :data:`COMMAND_MODULES` and imported when asked for."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*self.commands, *COMMAND_MODULES})

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in self.commands and name in COMMAND_MODULES:
            module = importlib.import_module(f".{COMMAND_MODULES[name]}", __name__)
            for command in module.COMMANDS:
                self.add_command(command)
        return self.commands.get(name)

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        **extra: Any,
    ) -> Any:
        """Parse and run a command; every error the user can cause ends here, in one line.

        click's own usage errors (an unknown option, a bad value) are shown in the project's
        form too: one line naming the option, exit code 2; the usage stays in ``--help``."""
        previous = _catch_stops()
        try:
            code = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.UsageError as exc:
            if type(exc).__name__ == "NoArgsIsHelpError":  # a bare command: its help
                exc.show()
                sys.exit(exc.exit_code)
            _fail(usage_line(exc))
        except click.ClickException as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except (click.Abort, KeyboardInterrupt):  # Ctrl-C (click's name for it), or SIGTERM
            _stopped()
        except InbetweenerError as exc:
            _fail(str(exc))
        except BrokenPipeError:
            # The reader of standard output went away (``inbetweener frames ... | head``):
            # stop quietly, as other tools do, without a second error when Python flushes.
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            sys.exit(1)
        except OSError as exc:
            if exc.errno in _USER_ERRNOS:
                where = f"{exc.filename}: " if exc.filename else ""
                _fail(f"{where}{exc.strerror}")
            raise
        except MemoryError:
            _fail("out of memory: the input asks for more than this machine has")
        except RecursionError:
            _fail("the input is nested too deeply")
        except Exception:
            # Ctrl-C or SIGTERM landing inside a module's initialisation (skia's, say) or a
            # class's creation surfaces as that module's ImportError or a RuntimeError, not
            # as the interrupt it raised: still a stop.
            if _STOPS:
                _stopped()
            raise
        finally:
            if not _STOPS:
                _restore(previous)
        if _STOPS:  # a stop that was lost on the way (see stop_requested) still stops
            _stopped()
        if not standalone_mode:
            return code
        sys.exit(code if isinstance(code, int) else 0)  # --help and --version give 0


def usage_line(exc: click.UsageError) -> str:
    """click's usage error as one line: the option it names, then what is wrong."""
    if isinstance(exc, click.BadParameter) and not isinstance(exc, click.MissingParameter):
        hint = exc.param_hint
        if hint is None and exc.param is not None:
            hint = exc.param.get_error_hint(exc.ctx) if exc.ctx else exc.param.name
        if isinstance(hint, (list, tuple)):
            hint = " / ".join(hint)
        where = f"{str(hint).replace(chr(39), '')}: " if hint else ""
        return f"{where}{' '.join(exc.message.split()).rstrip('.')}"
    message = " ".join(exc.format_message().split()).rstrip(".")
    if message[:1].isupper() and message[1:2].islower():
        message = message[0].lower() + message[1:]
    if exc.ctx is not None:
        message += f"; see {exc.ctx.command_path} --help"
    return message


# The signals that stopped the command (SIGINT, SIGTERM), in the order they came.
_STOPS: list[int] = []
_RAISED = False  # whether a KeyboardInterrupt was raised for them
# OSErrors that bad input or a full or read-only place cause (the rest are bugs).
_USER_ERRNOS = {
    errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EROFS, errno.EPERM, errno.ENAMETOOLONG,
    errno.ENOTDIR, errno.EISDIR, errno.ELOOP, errno.EBADF,
}  # fmt: skip


def _stop(signum: int, frame: Any) -> None:
    # Ctrl-C and SIGTERM stop a render alike (cleanly, nothing half-written), each with its
    # exit code: 130 for Ctrl-C, 143 for SIGTERM (128 + the signal). Only the first raises:
    # the ones after it (Ctrl-C reaches every process of the group, a user presses it
    # twice) come while the stop is already under way, and are noted only.
    global _RAISED
    _STOPS.append(signum)
    if _RAISED:
        return
    if _in_exec(frame):
        # A KeyboardInterrupt leaving code that exec() runs from a string (a dataclass's
        # methods, as a module is imported) marks the interpreter as interrupted, and
        # ``python -m`` then ends by SIGINT whatever exit code it was given: the signal is
        # sent again in a moment, once that code is left.
        timer = threading.Timer(0.01, os.kill, (os.getpid(), signum))
        timer.daemon = True
        timer.start()
        return
    _RAISED = True
    raise KeyboardInterrupt


def _in_exec(frame: Any) -> bool:
    while frame is not None:
        if frame.f_code.co_filename == "<string>":
            return True
        frame = frame.f_back
    return False


def _catch_stops() -> dict[int, Any]:
    """Install :func:`_stop` for SIGINT and SIGTERM; the handlers it replaces."""
    if threading.current_thread() is not threading.main_thread():
        return {}  # a command run from a thread (a test's): signals are not its to take
    global _RAISED
    _STOPS.clear()
    _RAISED = False
    return {s: signal.signal(s, _stop) for s in (signal.SIGINT, signal.SIGTERM)}


def _restore(previous: dict[int, Any]) -> None:
    for s, handler in previous.items():
        signal.signal(s, handler)


def stop_requested() -> None:
    """Raise KeyboardInterrupt if Ctrl-C or SIGTERM came and was lost on the way (a
    KeyboardInterrupt raised inside a finaliser is printed and dropped by Python): the
    progress of long work calls this."""
    if _STOPS:
        raise KeyboardInterrupt


def _stopped() -> NoReturn:
    """One line and the exit code of the first stopping signal. Signals still to come are
    ignored from here on: the process is ending, and one landing in the interpreter's own
    shutdown would print a traceback or kill it with another exit code."""
    signum = _STOPS[0] if _STOPS else signal.SIGINT
    if _STOPS and threading.current_thread() is threading.main_thread():
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, signal.SIG_IGN)
        # Held, too: should a KeyboardInterrupt have passed through exec()'d code after
        # all, the interpreter's closing SIGINT to itself is then held and the exit code
        # is 130, instead of the process ending by the signal.
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    click.echo("terminated" if signum == signal.SIGTERM else "interrupted", err=True)
    sys.exit(128 + signum)


def _fail(message: str) -> NoReturn:
    # One line, whatever the message holds: a file name with a newline or a control
    # character is shown escaped, as Python's repr would.
    line = "".join(c if c.isprintable() else repr(c)[1:-1] for c in message)
    click.echo(f"error: {line}", err=True)
    sys.exit(2)


def data_output() -> Any:
    """Standard output, for a command's data; refused in one line if it is closed (a
    command run with ``>&-``), instead of the data vanishing with exit code 0."""
    from ..errors import OutputError

    out = sys.stdout
    if out is None:
        raise OutputError("standard output is closed; give -o FILE, or redirect it to a file")
    try:
        os.fstat(out.fileno())
    except (OSError, ValueError):
        raise OutputError(
            "standard output is closed; give -o FILE, or redirect it to a file"
        ) from None
    return out


@click.group(cls=Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="inbetweener")
def main() -> None:
    """Computer-assisted cartoon animation after Miura, Iwata and Tsuda (Hitachi, 1967).

    Key drawings are series of typed points; the computer draws smooth curves through them
    and makes every frame between two keys along hand-drawn motion paths. Scenes are layers
    of shots on a timeline: render them to films, images, sheets or plotter files.
    """

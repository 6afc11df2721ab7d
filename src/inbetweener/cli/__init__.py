"""The ``inbetweener`` command line: each command is a docstring and a call into the library.

Bad input ends with one line naming the file and the place, and exit code 2; the project's
errors (:class:`inbetweener.errors.InbetweenerError`) are caught here, once. Start-up
imports only click: each command imports what it uses when it runs.
"""

from __future__ import annotations

import errno
import signal
import sys
from typing import Any

import click

from .. import __version__
from ..errors import InbetweenerError

__all__ = ["main"]


class Group(click.Group):
    """Runs a command, turning bad input and a full disk into one line and exit code 2."""

    def invoke(self, ctx: click.Context) -> Any:
        signal.signal(signal.SIGTERM, _terminated)
        try:
            return super().invoke(ctx)
        except InbetweenerError as exc:
            _fail(str(exc))
        except OSError as exc:
            if exc.errno in (errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EROFS, errno.EPERM):
                where = f"{exc.filename}: " if exc.filename else ""
                _fail(f"{where}{exc.strerror}")
            raise
        except MemoryError:
            _fail("out of memory: the input asks for more than this machine has")
        except RecursionError:
            _fail("the input is nested too deeply")
        except KeyboardInterrupt:
            click.echo("interrupted", err=True)
            sys.exit(130)


def _terminated(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt  # SIGTERM stops a render as Ctrl-C does: cleanly, nothing half-written


def _fail(message: str) -> None:
    click.echo(f"error: {message}", err=True)
    sys.exit(2)


@click.group(cls=Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="inbetweener")
def main() -> None:
    """Computer-assisted cartoon animation after Miura, Iwata and Tsuda (Hitachi, 1967).

    Key drawings are series of typed points; the computer draws smooth curves through them
    and makes every frame between two keys along hand-drawn motion paths. Scenes are layers
    of shots on a timeline: render them to films, images, sheets or plotter files.
    """


from . import (  # noqa: E402
    drawing_commands,
    import_commands,
    render_commands,
    scene_commands,
    studio_commands,
)

for _module in (
    render_commands,
    scene_commands,
    drawing_commands,
    import_commands,
    studio_commands,
):
    for _command in _module.COMMANDS:
        main.add_command(_command)

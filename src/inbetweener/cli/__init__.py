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
from typing import Any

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

__all__ = ["COMMAND_MODULES", "main"]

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

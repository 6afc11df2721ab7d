"""``studio``: the local web studio, to draw keys and paths and watch the inbetweens."""

from __future__ import annotations

from pathlib import Path

import click

__all__ = ["COMMANDS"]


@click.command("studio")
@click.argument("scene", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--port", type=click.IntRange(0, 65535), default=0, help="Port (default: a free one)."
)
@click.option(
    "--host",
    default="127.0.0.1",
    show_default=True,
    help="Address to listen on. Anything but this machine's loopback lets other machines in.",
)
@click.option("--open", "open_browser", is_flag=True, help="Open the studio in a web browser.")
def studio_command(scene: Path | None, port: int, host: str, open_browser: bool) -> None:
    """Draw key drawings and motion paths in the browser and watch the inbetweens.

    Edits SCENE (created on the first save if it does not exist); without it, opens a
    bundled example, which you save under a name of your own. Files are read and written
    only in SCENE's folder (or the current one).
    """
    from ..studio.server import serve

    serve(scene, host=host, port=port, open_browser=open_browser)


COMMANDS = [studio_command]

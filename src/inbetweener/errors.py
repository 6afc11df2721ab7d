"""The project's one error base class.

Every error that bad input can cause (a malformed file, a drawing that breaks the grammar,
an impossible timing, a hostile expression, a bad command-line option) derives from
:class:`InbetweenerError`. The command line catches this one class, once, and prints its
message on one line with exit code 2; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

__all__ = ["InbetweenerError", "OptionError", "OutputError"]


class InbetweenerError(ValueError):
    """Bad input: the message names the file or the argument, the place, and what was expected."""


class OptionError(InbetweenerError):
    """An option of a library call or of the command line that cannot be used (not a file error)."""


class OutputError(InbetweenerError):
    """An output that cannot be written (a full disk, a read-only folder): the message names
    the file and the reason. Nothing is left under the output's name."""

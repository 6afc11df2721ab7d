"""``python -m inbetweener``: the command line (see :mod:`inbetweener._console`)."""

from ._console import main

main()

"""``python -m inbetweener`` runs the command line."""

from .cli import main

main()

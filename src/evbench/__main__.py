"""``python -m evbench`` runs the CLI."""

from .cli import main

main()

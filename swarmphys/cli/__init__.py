"""The `swarmphys` command line: one module per subcommand, :func:`main` builds and dispatches."""

from swarmphys.cli.app import main

__all__ = ["main"]

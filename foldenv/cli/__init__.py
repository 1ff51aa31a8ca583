"""The `foldenv` console script: one module per subcommand, `main` in foldenv.cli.main."""

from foldenv.cli.main import main  # noqa: F401

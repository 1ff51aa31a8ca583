"""The `foldenv` console script: one module per subcommand (add_arguments, run), `main` in main."""

from foldenv.cli.main import main  # noqa: F401  (`from foldenv.cli import main`, the old path)

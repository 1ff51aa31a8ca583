"""The `foldenv` console script: one module per subcommand; the entry point is foldenv.cli.main:main."""

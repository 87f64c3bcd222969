"""Subcommands of ``python3 -m mortar_analysis``: each module has
``add_parser(subparsers, parents)`` and a function doing the work that
scripts can call directly."""

"""Subcommands of ``python -m asiswalk`` (one module each)."""

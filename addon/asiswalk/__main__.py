"""``python -m asiswalk``: the command-line interface (see ``asiswalk.core.cli``)."""
import sys

from .core.cli import main

sys.exit(main())

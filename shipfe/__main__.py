"""``python -m shipfe``: the ``shipfe`` command."""
import sys

from .cli.main import console

sys.exit(console())

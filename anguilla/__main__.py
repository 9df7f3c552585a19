"""``python -m anguilla``: the command-line entry point (see :mod:`anguilla.cli`)."""
import sys

from anguilla import _bootstrap

_bootstrap.check_python()

if __name__ == "__main__":
    from anguilla.cli import main

    sys.exit(main())

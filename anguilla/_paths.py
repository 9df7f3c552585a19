"""Where the checkout's folders are: the one place that knows the package's depth in the tree.

Every module that reads or writes a file of the checkout (data/, notebooks/, build/) takes its path
from here, so that moving a module between subpackages cannot break a lookup such as
``Path(__file__).parent.parent``. Standard library only, and syntax old interpreters parse:
:mod:`anguilla._bootstrap` uses it before the project's environment exists.
"""
import os
from pathlib import Path

#: the checkout (or the installed copy's parent folder): the folder that holds anguilla/
ROOT = Path(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
#: the committed cached sweeps and published numbers
DATA = ROOT / "data"
#: the notebooks of the collection
NOTEBOOKS = ROOT / "notebooks"
#: what commands write (never committed)
BUILD = ROOT / "build"

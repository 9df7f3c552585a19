"""The one matplotlib style of the collection, and a helper to save figures.

Every notebook calls :func:`use` once; figures are then saved with :func:`save`, which writes
PNG files without a timestamp so that re-running a notebook gives identical files.
"""
from __future__ import annotations

import os
from pathlib import Path

STYLE_FILE = Path(__file__).with_name("anguilla.mplstyle")


def use():
    """Apply the collection's matplotlib style (``anguilla/anguilla.mplstyle``)."""
    import matplotlib.pyplot as plt

    plt.style.use(str(STYLE_FILE))


def save(fig, name, directory="figures"):
    """Save ``fig`` as ``directory/name.png`` (directory created if needed); return the path.

    The PNG metadata carries no date or software version, so the file depends only on the
    figure. ``directory`` is taken relative to the current directory (the notebook's own
    folder when run in JupyterLab or by ``python -m anguilla reproduce``).
    """
    path = Path(directory)
    os.makedirs(path, exist_ok=True)
    out = path / f"{name}.png"
    fig.savefig(out, metadata={"Software": None})
    return out

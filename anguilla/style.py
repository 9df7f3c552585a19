"""The one matplotlib style of the collection, and a helper to save figures.

Every notebook calls :func:`use` once; figures are then saved with :func:`save`, which writes
PNG files without a timestamp so that re-running a notebook gives identical files.
"""
from __future__ import annotations

import os
from pathlib import Path

STYLE_FILE = Path(__file__).with_name("anguilla.mplstyle")
_ROOT = Path(__file__).resolve().parent.parent
#: the committed figures (README, notebooks); written only by ``python -m anguilla refresh``
COMMITTED_FIGURES = _ROOT / "notebooks" / "figures"
BUILD_FIGURES = _ROOT / "build" / "figures"


def use():
    """Apply the collection's matplotlib style (``anguilla/anguilla.mplstyle``)."""
    import matplotlib.pyplot as plt

    plt.style.use(str(STYLE_FILE))


def save(fig, name, directory="figures"):
    """Save ``fig`` as ``directory/name.png`` (directory created if needed); return the path.

    The PNG metadata carries no date or software version, so the file depends only on the
    figure. ``directory`` is taken relative to the current directory (the notebook's own
    folder when run in JupyterLab or by ``python -m anguilla reproduce``). The committed
    ``notebooks/figures/`` is written only by the maintainer command (``python -m anguilla
    refresh``, which sets ``ANGUILLA_MAINTAINER=1``); anyone else's run of a notebook saves its
    figures to ``build/figures/`` instead, so that experimenting never replaces them.
    """
    path = Path(directory)
    if path.resolve() == COMMITTED_FIGURES.resolve() and os.environ.get("ANGUILLA_MAINTAINER") != "1":
        path = BUILD_FIGURES
    os.makedirs(path, exist_ok=True)
    out = path / f"{name}.png"
    fig.savefig(out, metadata={"Software": None})
    return out


def at_most(value, floor, fmt=".1e"):
    """"= value" formatted, or "< floor" if ``value`` is below ``floor`` (a round-off level).

    Quantities at round-off level (conservation errors of an accurate integrator, the energy of a
    rod at rest) differ between CPUs and compilers (SIMD paths, fused multiply-adds); printing
    them as a bound keeps stored notebook outputs identical on every machine while still failing
    if the quantity grows past the bound.
    """
    return f"< {floor:.0e}" if abs(value) < floor else f"= {format(value, fmt)}"

"""The one matplotlib style of the collection, and a helper to save figures.

Every notebook calls :func:`use` once; figures are then saved with :func:`save`, which writes
PNG files without a timestamp so that re-running a notebook gives identical files.
"""
from __future__ import annotations

import os
from pathlib import Path

from anguilla import _paths
from anguilla.common import validation

STYLE_FILE = Path(__file__).with_name("anguilla.mplstyle")
#: the committed figures (README, notebooks); written only by ``python -m anguilla refresh``
COMMITTED_FIGURES = _paths.NOTEBOOKS / "figures"
BUILD_FIGURES = _paths.BUILD / "figures"


def use():
    """Apply the collection's matplotlib style (``anguilla/collection/anguilla.mplstyle``)."""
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
    path = Path(validation.folder("directory", directory))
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


def midline_animation(shapes, times, path=None, *, margin=2.0, size=(6.5, 2.8), dpi=70, fps=15,
                      title=""):
    """An animated GIF (bytes) of swimming midlines, and the key-frame figure beside it.

    ``shapes`` has shape (frames, points, 2) and ``path`` (optional, (samples, 2)) is the mass
    centre's track, both in the unit of the axes (the notebooks use cm); ``times`` (s) label the
    frames. The axes fit every frame with ``margin`` around it, so the body is never out of
    view (a fixed window once showed empty axes for a rod that drifted sideways), with equal
    aspect and the labels inside the figure. A GIF is an image: it shows in an untrusted
    notebook, on GitHub and offline, unlike matplotlib's JavaScript player, which also fetches
    its icons from a CDN. Returns ``(gif_bytes, key_frames)``, the latter a matplotlib figure
    with a few frames overlaid (for print and for readers without animation).
    """
    import io

    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib import animation

    shapes = np.asarray(shapes, float)
    times = np.asarray(times, float)
    if shapes.ndim != 3 or shapes.shape[2] != 2 or shapes.shape[0] != times.size or times.size < 2:
        raise ValueError(f"shapes must be (frames >= 2, points, 2) with one time per frame, got "
                         f"{shapes.shape} and {times.size} times")
    pts = shapes.reshape(-1, 2) if path is None else np.vstack([shapes.reshape(-1, 2), np.asarray(path, float)])
    lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin

    def axes(ax):
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x (cm)", ylabel="y (cm)", aspect="equal")
        if title:
            ax.set_title(title, fontsize=9)

    fig, ax = plt.subplots(figsize=size, dpi=dpi, layout="constrained")
    axes(ax)
    track, = ax.plot([], [], "k--", lw=0.6)
    body, = ax.plot([], [], "k", lw=2)
    label = ax.text(0.02, 0.88, "", transform=ax.transAxes, fontsize=8)

    def draw(j):
        body.set_data(shapes[j, :, 0], shapes[j, :, 1])
        if path is not None:
            upto = max(2, int(round((j + 1) / times.size * len(path))))
            track.set_data(np.asarray(path)[:upto, 0], np.asarray(path)[:upto, 1])
        label.set_text(f"t = {times[j]:.2f} s")
        return body, track, label

    anim = animation.FuncAnimation(fig, draw, frames=times.size, blit=False)
    with io.BytesIO() as buffer, _temporary_gif() as name:
        anim.save(name, writer=animation.PillowWriter(fps=fps))
        plt.close(fig)
        with open(name, "rb") as handle:
            buffer.write(handle.read())
        gif = buffer.getvalue()
    key, kax = plt.subplots(figsize=size, dpi=100, layout="constrained")
    axes(kax)
    picks = np.linspace(0, times.size - 1, min(6, times.size)).round().astype(int)
    for n, j in enumerate(picks):
        kax.plot(shapes[j, :, 0], shapes[j, :, 1], color=str(0.75 - 0.75 * n / max(len(picks) - 1, 1)),
                 lw=1.5, label=f"t = {times[j]:.2f} s")
    if path is not None:
        kax.plot(np.asarray(path)[:, 0], np.asarray(path)[:, 1], "k--", lw=0.6, label="mass centre")
    kax.legend(fontsize=6, loc="upper right", ncol=2)
    return gif, key


class _temporary_gif:
    """A temporary .gif path, removed afterwards (PillowWriter writes to a file name)."""

    def __enter__(self):
        import tempfile

        handle, self.name = tempfile.mkstemp(suffix=".gif")
        os.close(handle)
        return self.name

    def __exit__(self, *exc):
        os.unlink(self.name)
        return False

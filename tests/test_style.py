"""anguilla.style: deterministic figures, written to build/ unless the maintainer asks."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from anguilla.collection import style  # noqa: E402


def _figure():
    style.use()
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [1, 0])
    return fig


def test_saved_png_depends_only_on_the_figure(tmp_path):
    a = style.save(_figure(), "a", tmp_path)
    b = style.save(_figure(), "b", tmp_path / "sub")
    assert a.read_bytes() == b.read_bytes()
    assert b"Software" not in a.read_bytes() and b"matplotlib" not in a.read_bytes()
    plt.close("all")


def test_committed_figures_are_redirected_to_build_unless_maintainer(monkeypatch):
    monkeypatch.delenv("ANGUILLA_MAINTAINER", raising=False)
    written = style.save(_figure(), "test-style-redirect", style.COMMITTED_FIGURES)
    try:
        assert written.parent == style.BUILD_FIGURES
        assert not (style.COMMITTED_FIGURES / "test-style-redirect.png").exists()
    finally:
        written.unlink()
        plt.close("all")


def test_round_off_quantities_print_as_bounds():
    assert style.at_most(3e-17, 1e-12) == "< 1e-12"
    assert style.at_most(2.5e-6, 1e-12) == "= 2.5e-06"


def test_midline_animation_frames_show_the_body_and_differ():
    import io

    import numpy as np
    from PIL import Image, ImageSequence

    import anguilla

    run = anguilla.simulate(n_links=10, t_end=1.0)
    times = np.linspace(0.5, 1.0, 5, endpoint=False)
    # a rod that has drifted far sideways stays in view (the window once was fixed at +-8 cm)
    shapes = run.shapes(times) * 100 + np.array([0.0, 25.0])
    gif, key = style.midline_animation(shapes, times, path=run.com[run.t >= 0.5] * 100 + [0, 25])
    plt.close(key)
    frames = [np.asarray(f.convert("L"), float) for f in ImageSequence.Iterator(Image.open(io.BytesIO(gif)))]
    assert len(frames) == 5
    for f in frames:
        assert np.mean(f < 100) > 0.002        # dark pixels: the body (and axes) are drawn
    # the axes and labels are the same in every frame; only the body moves
    assert all(np.abs(a - b).max() > 0 for a, b in zip(frames, frames[1:]))


def test_midline_animation_refuses_a_single_frame():
    import numpy as np
    import pytest

    with pytest.raises(ValueError, match="frames >= 2"):
        style.midline_animation(np.zeros((1, 5, 2)), [0.0])

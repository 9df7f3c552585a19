"""anguilla.shapes.families (Sect. 3.2, Fig. 7): the four curvature families."""
import numpy as np
import pytest

from anguilla.shapes import families, intrinsic


def _finite_difference_curvature(shape):
    dx = shape.xi[1] - shape.xi[0]
    xs, ys = np.gradient(shape.x, dx), np.gradient(shape.y, dx)
    xss, yss = np.gradient(xs, dx), np.gradient(ys, dx)
    return (xs * yss - ys * xss) / (xs**2 + ys**2) ** 1.5


@pytest.mark.parametrize("family", families.FAMILIES)
def test_each_family_has_the_requested_amplitude_curvature_and_arc_length(family):
    kappa = families.family_curvature(family, 0.025, 0.2)
    # fine grid: the calcium curvature has features of u / c4 ~ 20 um (the cascade's fast root)
    shape = intrinsic.shape_from_curvature(kappa, 0.2, points=40001)
    assert shape.amplitude == pytest.approx(0.025, rel=1e-6)
    assert shape.arc_length == pytest.approx(0.2, rel=1e-6)
    # the centreline's curvature, by finite differences, is the prescribed one (away from the
    # square wave's jumps, where a difference quotient straddles the discontinuity)
    fd, k = _finite_difference_curvature(shape), shape.kappa
    keep = np.ones(k.size, bool)
    keep[:3] = keep[-3:] = False  # one-sided differences at the ends
    if family == "square-wave":
        for j in np.flatnonzero(np.diff(np.sign(k)) != 0):
            keep[max(j - 3, 0): j + 4] = False
    np.testing.assert_allclose(fd[keep], k[keep], atol=1e-4 * np.max(np.abs(k)))
    # the chord of the period lies along +x: y0 returns to its start
    assert abs(shape.y[-1] - shape.y[0]) < 1e-9
    assert 0 < shape.wavelength < 0.2


def test_bad_family_input_is_named():
    with pytest.raises(ValueError, match="family = 'zigzag'"):
        families.family_curvature("zigzag", 0.02)
    with pytest.raises(ValueError, match="apply to family = 'calcium' only"):
        families.family_curvature("square-wave", 0.02, spike_rate=3.0)

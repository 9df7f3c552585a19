"""anguilla.intrinsic (Sect. 3.2, Figs. 6-7): shapes from curvature and the four families."""
import numpy as np
import pytest

from anguilla import activation, families, intrinsic, muscle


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


def test_sine_shape_is_the_sine_of_eq14():
    B, l = 0.03, 0.2
    curv = activation.SineCurvature(B, l)
    shape = intrinsic.shape_from_curvature(curv.intrinsic, l, points=16001)
    assert shape.wavelength == pytest.approx(curv.wavelength, rel=1e-7)
    # y0 is B sin(2 pi x / lambda), up to a shift in x
    x0 = shape.x[np.argmax(shape.y)] - curv.wavelength / 4
    np.testing.assert_allclose(shape.y, B * np.sin(2 * np.pi * (shape.x - x0) / curv.wavelength),
                               atol=1e-6 * B)


def test_straight_and_circular_limits():
    flat = intrinsic.shape_from_curvature(lambda xi: np.zeros_like(xi), 0.2)
    assert flat.amplitude == 0 and flat.wavelength == pytest.approx(0.2)
    # constant curvature K over a length L < 2 pi / K: a circular arc with chord 2 sin(KL/2)/K
    K, L = 5.0, 0.2
    arc = intrinsic.shape_from_curvature(lambda xi: np.full_like(xi, K), L, points=20001)
    assert arc.wavelength == pytest.approx(2 * np.sin(K * L / 2) / K, rel=1e-8)
    assert 2 * arc.amplitude == pytest.approx((1 - np.cos(K * L / 2)) / K, rel=1e-6)


def test_more_spikes_raise_amplitude_and_shorten_the_wavelength():
    lo = muscle.MuscleActivation(spike_rate=25.0, amplitude=0.015)
    hi = muscle.MuscleActivation(spike_rate=50.0, gain=lo.gain)
    a = intrinsic.shape_from_curvature(lambda xi: lo(xi, 0.0), 0.2)
    b = intrinsic.shape_from_curvature(lambda xi: hi(xi, 0.0), 0.2)
    assert a.amplitude == pytest.approx(0.015, rel=1e-6)
    assert b.amplitude > a.amplitude and b.wavelength < a.wavelength
    assert np.max(b.kappa) > np.max(a.kappa)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="family = 'zigzag'"):
        families.family_curvature("zigzag", 0.02)
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        intrinsic.shape_from_curvature([1.0, 2.0, 3.0], 0.2, points=11)
    with pytest.raises(ValueError, match="length = -1"):
        intrinsic.shape_from_curvature(np.zeros, -1.0)
    with pytest.raises(ValueError, match="apply to family = 'calcium' only"):
        families.family_curvature("square-wave", 0.02, spike_rate=3.0)
    with pytest.raises(ValueError, match="amplitude = 0.2"):
        muscle.MuscleActivation(amplitude=0.2)

"""anguilla.shapes.intrinsic (Sect. 3.2): the shape of a curvature, against closed forms and limits."""
import numpy as np
import pytest

from anguilla.shapes import calcium, curvature, intrinsic


def test_sine_shape_is_the_sine_of_eq14():
    B, l = 0.03, 0.2
    curv = curvature.SineCurvature(B, l)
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
    lo = calcium.MuscleActivation(spike_rate=25.0, amplitude=0.015)
    hi = calcium.MuscleActivation(spike_rate=50.0, gain=lo.gain)
    a = intrinsic.shape_from_curvature(lambda xi: lo(xi, 0.0), 0.2)
    b = intrinsic.shape_from_curvature(lambda xi: hi(xi, 0.0), 0.2)
    assert a.amplitude == pytest.approx(0.015, rel=1e-6)
    assert b.amplitude > a.amplitude and b.wavelength < a.wavelength
    assert np.max(b.kappa) > np.max(a.kappa)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        intrinsic.shape_from_curvature([1.0, 2.0, 3.0], 0.2, points=11)
    with pytest.raises(ValueError, match="length = -1"):
        intrinsic.shape_from_curvature(np.zeros, -1.0)
    with pytest.raises(ValueError, match="amplitude = 0.2"):
        calcium.MuscleActivation(amplitude=0.2)

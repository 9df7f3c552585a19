"""Qualitative claims of Sects. 4.3.2-4.3.4 on fresh coarse computations (not the cache), so that a
regression in the physics fails a test rather than only changing a picture."""
import numpy as np
import pytest

from anguilla.collection import experiments
from anguilla.theory import taylor

COARSE = dict(n_links=20, t_end=6.0)


@pytest.fixture(scope="module")
def amplitude_scan():
    B = np.array([0.012, 0.018, 0.025, 0.032, 0.04])
    return B, [experiments.swim_point(amplitude=b, **COARSE) for b in B]


def test_fig11_mas_has_an_interior_maximum_in_b_over_lambda_below_taylor(amplitude_scan):
    B, out = amplitude_scan
    mas = np.array([o["mas"] for o in out])
    i = int(np.argmax(mas))
    assert 0 < i < len(B) - 1
    r = taylor.b_over_lambda_from_amplitude(B, 0.2)
    assert np.all(mas < taylor.swimming_speed(r, np.sqrt(8000.0), "body"))


def test_fig11_time_to_mas_decreases_with_amplitude(amplitude_scan):
    _, out = amplitude_scan
    assert np.all(np.diff([o["time_to_mas_s"] for o in out]) < 0)


def test_fig13_constant_curvature_mas_decreases_with_stiffness():
    mas = [experiments.swim_point(youngs_modulus=E, **COARSE)["mas"] for E in (0.1e6, 1e6, 10e6)]
    assert mas[0] > mas[1] > mas[2]
    assert 0.05 < (mas[0] - mas[2]) / mas[0] < 0.25  # "modestly" (paper 0.53 -> 0.48)


def test_fig13_constant_activation_mas_has_an_interior_maximum_in_stiffness():
    mas = [experiments.swim_point(youngs_modulus=E, activation="constant-activation", **COARSE)["mas"]
           for E in (0.4e6, 0.7e6, 1.5e6)]
    assert mas[1] > mas[0] and mas[1] > mas[2]


def test_fig15_mas_varies_by_less_than_one_percent_for_n_at_least_30():
    mas = [experiments.swim_point(n_links=n, t_end=6.0)["mas"] for n in (30, 60)]
    assert abs(mas[0] / mas[1] - 1) < 0.01


def test_fig14_constant_curvature_taper_raises_mas_at_large_taper():
    mas = [experiments.swim_point(taper=r, **COARSE)["mas"] for r in (0.0, 0.35, 0.7)]
    assert mas[2] > mas[1] > mas[0]


def test_fig12_prescribed_shape_swims_faster_than_prescribed_curvature():
    import anguilla

    shape = anguilla.simulate(prescribed_shape="sine", amplitude=0.025, n_links=20, t_end=6.0).mas
    curvature = anguilla.simulate(amplitude=0.025, n_links=20, t_end=6.0).mas
    assert shape > curvature + 0.05


def test_the_deficit_goes_with_the_free_body_yaw_not_with_departure_from_the_shape():
    # notebook 4.3.2's "not supported" verdict: a free rod that keeps its intrinsic shape almost
    # exactly (E = 700 MPa) is not faster than the elastic base case, while the same shape with its
    # orientation held (prescribed shape) is much faster; the free rods yaw, the held one does not
    d = experiments.deficit_point(amplitude=0.025, n_links=20, t_end=6.0)
    assert d["prescribed_shape_mas"] > d["stiff_mas"] + 0.05   # the issue-12 claim
    assert d["stiff_mas"] <= d["elastic_mas"] < d["prescribed_shape_mas"] - 0.05
    assert d["free_orientation"] > 0.5 * d["deficit"]            # the large term
    assert abs(d["finite_rod"]) < 0.1 * d["deficit"] and d["elasticity"] <= 0.0
    assert d["finite_rod"] + d["free_orientation"] + d["elasticity"] == pytest.approx(d["deficit"], abs=1e-12)
    assert np.degrees(d["stiff_yaw_rad"]) > 5.0 and np.degrees(d["elastic_yaw_rad"]) > 5.0
    assert np.degrees(d["prescribed_shape_yaw_rad"]) < 1.0
    # the Taylor term is Taylor's own prediction for this body (eq. 19), not a stored number
    assert d["taylor_mas"] == pytest.approx(taylor.predict(0.025, 0.2, 0.01, 0.4).n_body, rel=1e-12)

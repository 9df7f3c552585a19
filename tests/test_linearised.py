"""anguilla.rod.linearised (Sect. 3.4): the beam with rotary inertia (54) against the simulator."""
import numpy as np
import pytest

from anguilla.rod import linearised
from anguilla.simulator import modes

EI = 0.7e6 * np.pi * 0.01**4 / 4
RHO_A = 1e3 * np.pi * 0.01**2
RHO_I = 1e3 * np.pi * 0.01**4 / 4


def test_dispersion_limits():
    k = np.array([10.0, 50.0, 200.0])
    eb = linearised.dispersion(k, bending_stiffness=EI, mass_per_length=RHO_A)
    np.testing.assert_allclose(eb, np.sqrt(EI / RHO_A) * k**2, rtol=1e-14)  # Euler-Bernoulli
    ray = linearised.dispersion(k, bending_stiffness=EI, mass_per_length=RHO_A, inertia_per_length=RHO_I)
    np.testing.assert_allclose(ray, eb / np.sqrt(1 + (RHO_I / RHO_A) * k**2), rtol=1e-14)
    # damping: omega solves the quadratic (D); the decay rate is delta k^4 / (2 (rho A + rho I k^2))
    delta = 2e-6
    w = linearised.dispersion(k, bending_stiffness=EI, mass_per_length=RHO_A, inertia_per_length=RHO_I,
                              damping=delta)
    a = RHO_A / k**2 + RHO_I
    np.testing.assert_allclose(a * w**2 + 1j * delta * k**2 * w - EI * k**2, 0, atol=1e-9 * EI * k.max() ** 2)
    np.testing.assert_allclose(-w.imag, delta * k**4 / (2 * (RHO_A + RHO_I * k**2)), rtol=1e-12)
    # the chain's relation tends to the continuum one at second order in h
    errs = [abs(linearised.dispersion(50.0, bending_stiffness=EI, mass_per_length=RHO_A,
                                      inertia_per_length=RHO_I, link_length=h) / ray[1] - 1)
            for h in (0.01, 0.005)]
    assert 3.5 < errs[0] / errs[1] < 4.5


def test_free_free_euler_bernoulli_roots():
    w = linearised.free_frequencies(4, bending_stiffness=EI, mass_per_length=RHO_A, length=0.2)
    beta_l = np.sqrt(w / (np.sqrt(EI / RHO_A) / 0.2**2))
    np.testing.assert_allclose(beta_l, [4.730040745, 7.853204624, 10.99560784, 14.13716549], rtol=1e-9)
    # rotary inertia lowers every frequency
    wr = linearised.free_frequencies(4, bending_stiffness=EI, mass_per_length=RHO_A,
                                     inertia_per_length=RHO_I, length=0.2)
    assert np.all(wr < w)
    # a thick beam (rho I / (rho A l^2) = 1): its lowest modes are far below Euler-Bernoulli's first
    thick = linearised.free_frequencies(2, bending_stiffness=1.0, mass_per_length=1.0, inertia_per_length=1.0,
                                        length=1.0)
    assert thick[0] < 4.730040745**2 / 2
    for wk in thick:  # each is a root of the boundary determinant
        assert abs(linearised._free_determinant(wk, 1.0, 1.0, 1.0, 1.0)) < 1e-8


def test_simulator_converges_to_the_beam_with_rotary_inertia():
    cont = linearised.free_frequencies(4, bending_stiffness=EI, mass_per_length=RHO_A,
                                       inertia_per_length=RHO_I)
    errs = [np.abs(linearised.chain_frequencies(4, n_links=n)[0] / cont - 1) for n in (20, 40, 80)]
    assert np.all(errs[2] < 2e-3)
    ratios = errs[1] / errs[2]
    assert np.all((ratios > 3.6) & (ratios < 4.4))  # second order in h
    eb = linearised.free_frequencies(4, bending_stiffness=EI, mass_per_length=RHO_A)
    # and it is further from the point-mass (Euler-Bernoulli) beam than its own error, for every mode
    assert np.all(np.abs(linearised.chain_frequencies(4, n_links=80)[0] / eb - 1) > 5 * errs[2])


def test_time_domain_run_has_the_linearised_frequency_and_damping():
    m = modes.measure_mode(2, n_links=20)
    w = linearised.chain_frequencies(2, n_links=20)[0][-1]
    assert m.frequency == pytest.approx(w, rel=1e-5)
    assert abs(m.decay_rate) < 1e-3
    # stiffness-proportional damping: sigma = delta omega_n^2 / (2 EI), frequency sqrt(w^2 - sigma^2)
    delta = 2e-6
    d = modes.measure_mode(2, n_links=20, damping=delta)
    sigma = delta * w**2 / (2 * EI)
    assert d.decay_rate == pytest.approx(sigma, rel=2e-3)
    assert d.frequency == pytest.approx(np.sqrt(w**2 - sigma**2), rel=1e-4)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="wavenumber = -1.0"):
        linearised.dispersion(-1.0, bending_stiffness=EI, mass_per_length=RHO_A)
    with pytest.raises(ValueError, match="allowed \\(0, pi / h"):
        linearised.dispersion(1e4, bending_stiffness=EI, mass_per_length=RHO_A, link_length=0.005)
    with pytest.raises(ValueError, match="n_modes = 30"):
        linearised.chain_frequencies(30, n_links=20)

"""anguilla.theory.cnoidal (Sect. 2.3, App. A) against exact results."""
import math

import mpmath
import numpy as np
import pytest

from anguilla.theory import cnoidal, elliptic

DPS = 40


# --- the cnoidal solution (20), (65), (21), (22) --------------------------------------------
@pytest.mark.parametrize("k", ["0.1", "0.6", "0.95"])
def test_cnoidal_solution_satisfies_pendulum_ode_and_first_integral(k):
    with mpmath.workdps(DPS):
        k = mpmath.mpf(k)
        m = k * k

        def phi(e):
            return 2 * mpmath.asin(k * mpmath.ellipfun("sn", e, m=m))

        for e in (mpmath.mpf("0.3"), mpmath.mpf("1.7"), mpmath.mpf("4.1")):
            d1 = mpmath.diff(phi, e)
            d2 = mpmath.diff(phi, e, 2)
            assert abs(d2 + mpmath.sin(phi(e))) < mpmath.mpf(10) ** (-30)  # (60)
            assert abs(d1 - cnoidal.tangent_angle_derivative(e, k, dps=DPS)) < \
                mpmath.mpf(10) ** (-30)  # (65)
            assert abs(d1**2 / 2 + 1 - mpmath.cos(phi(e)) - 2 * k**2) < mpmath.mpf(10) ** (-30)  # (61)
    eta = np.linspace(0, 10, 50)
    kf = float(k)
    np.testing.assert_allclose(
        cnoidal.first_integral(cnoidal.tangent_angle(eta, kf), cnoidal.tangent_angle_derivative(eta, kf)),
        2 * kf**2, rtol=1e-13)


def test_period_and_maximum_angle():
    k = 0.8
    T = cnoidal.period(k)
    eta = np.linspace(0, 3, 31)
    np.testing.assert_allclose(cnoidal.tangent_angle(eta + T, k), cnoidal.tangent_angle(eta, k),
                               atol=1e-13)
    K = elliptic.ellipk(k)
    assert cnoidal.tangent_angle(K, k) == pytest.approx(2 * math.asin(k), rel=1e-14)  # phi0
    assert cnoidal.period(k, alpha=2.0) == pytest.approx(T / 2)
    assert cnoidal.period(0.0) == pytest.approx(2 * math.pi)  # harmonic limit


@pytest.mark.parametrize("alpha_l", [2 * math.pi, 2 * math.pi + 1e-8, 7.0, 12.0, 40.0])
def test_solve_modulus_inverts_eq22(alpha_l):
    k = cnoidal.solve_modulus(alpha_l)
    # K(k) is ill-conditioned as k -> 1: dK/K ~ dk / (k'^2 K); rounding k to a float costs that
    kp2 = 1 - k * k
    rel = max(1e-14, 2.3e-16 / (kp2 * elliptic.ellipk(k))) if k > 0 else 1e-15
    assert 4 * elliptic.ellipk(k) == pytest.approx(alpha_l, rel=rel)


def test_solve_modulus_high_precision():
    with mpmath.workdps(DPS):
        k = cnoidal.solve_modulus(mpmath.mpf(9), dps=DPS)
        assert abs(4 * mpmath.ellipk(k**2) - 9) < mpmath.mpf(10) ** (-35)


def test_cn_fourier_series_eq66():
    eta = np.linspace(-5, 5, 21)
    for k in (0.2, 0.7, 0.99):
        np.testing.assert_allclose(cnoidal.cn_fourier(eta, k), elliptic.cn(eta, k), atol=1e-14)
    with mpmath.workdps(DPS):
        e, k = mpmath.mpf("1.3"), mpmath.mpf("0.9")
        assert abs(cnoidal.cn_fourier(e, k, dps=DPS) - mpmath.ellipfun("cn", e, m=k**2)) < \
            mpmath.mpf(10) ** (-35)
    # truncation after the first term leaves an error of the size of the second
    one = cnoidal.cn_fourier(0.0, 0.7, terms=1)
    q = elliptic.nome(0.7)
    assert 1.0 - one == pytest.approx(2 * math.pi / (0.7 * elliptic.ellipk(0.7))
                                      * q**1.5 / (1 + q**3), rel=0.05)


def test_centreline_integrates_the_tangent_angle():
    k, alpha = 0.7, 3.0
    xi = np.linspace(0, 4 * elliptic.ellipk(k) / alpha, 2001)
    x, y = cnoidal.centreline(alpha * xi, k, alpha)
    phi = cnoidal.tangent_angle(alpha * xi, k)
    # trapezoidal integration of (17), error O(h^2)
    h = xi[1] - xi[0]
    xt = np.concatenate([[0], np.cumsum(h * (np.cos(phi[1:]) + np.cos(phi[:-1])) / 2)])
    yt = np.concatenate([[0], np.cumsum(h * (np.sin(phi[1:]) + np.sin(phi[:-1])) / 2)])
    np.testing.assert_allclose(x, xt, atol=2e-6)
    np.testing.assert_allclose(y, yt, atol=2e-6)
    # one period advances x by (8E - 4K)/alpha and returns y to 0 (Sect. 2.3: y(l) = y(0) = 0)
    assert x[-1] == pytest.approx((8 * elliptic.ellipe(k) - 4 * elliptic.ellipk(k)) / alpha, rel=1e-13)
    assert abs(y[-1]) < 1e-13


def test_travelling_wave_initial_data_moves_along_itself():
    k = 0.5
    l = 0.2
    alpha = 4 * elliptic.ellipk(k) / l
    c = 0.4
    s = np.linspace(0, l, 41)
    st = cnoidal.travelling_wave_initial_data(s, k, alpha, c)
    # phi_t = -c phi_s (fields of s - c t), printed (57) with cn dn / sqrt(1 - k^2 sn^2)
    sn, cn, dn = (elliptic.sn(alpha * s, k), elliptic.cn(alpha * s, k), elliptic.dn(alpha * s, k))
    np.testing.assert_allclose(st.phi_t, -2 * c * k * alpha * cn * dn / np.sqrt(1 - k**2 * sn**2),
                               atol=1e-12)
    np.testing.assert_allclose(np.hypot(st.x_t, st.y_t), c, rtol=1e-14)
    np.testing.assert_allclose(st.x_t * np.sin(st.phi) - st.y_t * np.cos(st.phi), 0, atol=1e-15)
    assert abs(st.phi[0]) < 1e-15 and abs(st.phi[-1]) < 1e-13  # phi(0) = phi(l) = 0, eq. (19)


# --- the Melnikov function (24)-(27) --------------------------------------------------------
@pytest.mark.parametrize("k", ["0.1", "0.5", "0.9", "0.99"])
def test_melnikov_quadrature_equals_closed_form_and_corrected_eq27_to_30_digits(k):
    tol = mpmath.mpf(10) ** (-30)
    with mpmath.workdps(DPS):
        k = mpmath.mpf(k)
        e0 = mpmath.mpf("0.37")
        quad = cnoidal.melnikov(e0, k, amplitude=mpmath.mpf("1.5"), method="quadrature", dps=DPS)
        closed = cnoidal.melnikov(e0, k, amplitude=mpmath.mpf("1.5"), method="closed-form", dps=DPS)
        eq27 = cnoidal.melnikov_eq27(e0, k, amplitude=mpmath.mpf("1.5"), dps=DPS)
        assert abs(quad - closed) < tol * abs(quad)
        assert abs(quad - eq27) < tol * abs(quad)
        # the printed nome (67), either reading, does not give (27)
        for form in ("printed-modulus", "printed-parameter"):
            wrong = cnoidal.melnikov_eq27(e0, k, amplitude=mpmath.mpf("1.5"), nome=form, dps=DPS)
            assert abs(wrong / quad - 1) > mpmath.mpf("1e-3")


def test_melnikov_off_resonance_closed_form_and_symmetries():
    eta0 = np.linspace(-2, 2, 9)
    for L in (3.0, 11.0, 4 * elliptic.ellipk(0.6) / 3):
        a = cnoidal.melnikov(eta0, 0.6, amplitude=0.7, period=L)
        b = cnoidal.melnikov(eta0, 0.6, amplitude=0.7, period=L, method="closed-form")
        np.testing.assert_allclose(a, b, atol=1e-14)
    # linear in A, L-periodic in eta0, simple zeros at eta0 = 0 and L/2 at resonance
    k = 0.6
    L = 4 * elliptic.ellipk(k)
    m = cnoidal.melnikov(eta0, k)
    np.testing.assert_allclose(cnoidal.melnikov(eta0, k, amplitude=3.0), 3 * m, rtol=1e-14, atol=1e-18)
    np.testing.assert_allclose(cnoidal.melnikov(eta0 + L, k), m, rtol=1e-12, atol=1e-14)
    assert abs(cnoidal.melnikov(0.0, k)) < 1e-15 and abs(cnoidal.melnikov(L / 2, k)) < 1e-14
    slope = (cnoidal.melnikov(1e-6, k) - cnoidal.melnikov(-1e-6, k)) / 2e-6
    q = elliptic.nome(k)
    assert slope == pytest.approx(8 * math.pi * 2 * math.pi / L / (q**0.5 + q**-0.5), rel=1e-8)
    # the third harmonic of cn is picked out by forcing at L = 4K/3
    third = cnoidal.melnikov(L / 12, k, period=L / 3, method="closed-form")
    assert third == pytest.approx(8 * math.pi * q**1.5 / (1 + q**3), rel=1e-12)


def test_melnikov_small_k_limit():
    # k -> 0: 2k cn ~ 2k cos, q ~ k^2/16, so M ~ 2 pi k A sin(eta0): (27) -> 8 pi A q^(1/2)
    k = 1e-4
    assert cnoidal.melnikov(math.pi / 2, k) == pytest.approx(2 * math.pi * k, rel=1e-7)


# --- errors ------------------------------------------------------------------------------------
@pytest.mark.parametrize("call,match", [
    (lambda: cnoidal.solve_modulus(6.0), r"alpha_l = 6\.0 is out of range: allowed \[6\.28"),
    (lambda: cnoidal.melnikov(0.1, 1.0), r"k \(elliptic modulus\) = 1\.0"),
    (lambda: cnoidal.melnikov(0.1, 0.5, method="exact"), r"method = 'exact'"),
    (lambda: cnoidal.melnikov(0.1, 0.5, period=-1.0), r"period = -1\.0"),
    (lambda: cnoidal.melnikov(0.1, 0.5, dps=5), r"dps = 5"),
    (lambda: elliptic.ellipk(1.0), r"k \(elliptic modulus\) = 1\.0 .*\[0\.0, 1\.0\)"),
    (lambda: cnoidal.wave_number(1.0, 1e6, 1e-8, 1000.0, 40.0), r"must be > 0"),
    (lambda: cnoidal.travelling_wave_initial_data([0.0, np.nan], 0.5, 1.0, 0.4), r"s = nan"),
    (lambda: cnoidal.cn_fourier(0.1, 0.0), r"k \(elliptic modulus\) = 0\.0"),
])
def test_bad_input_raises_clear_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def _self_intersects(x, y):
    """Brute-force test: do two non-adjacent segments of the polyline cross?"""
    p = np.stack([x, y], -1)
    a, b = p[:-1], p[1:]
    d = b - a
    n = len(a)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))  # the closing ends of a period touch y = 0 only at ends
    i, j = i[keep], j[keep]

    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    denom = cross(d[i], d[j])
    ok = np.abs(denom) > 1e-15
    t = cross(a[j] - a[i], d[j])[ok] / denom[ok]
    u = cross(a[j] - a[i], d[i])[ok] / denom[ok]
    return bool(np.any((t > 0) & (t < 1) & (u > 0) & (u < 1)))


def test_self_crossing_and_figure_eight_moduli():
    k8 = cnoidal.figure_eight_modulus()
    assert 2 * elliptic.ellipe(k8) == pytest.approx(elliptic.ellipk(k8), rel=1e-13)
    kc = cnoidal.self_crossing_modulus()
    assert 1 / math.sqrt(2) < kc < k8
    for k, crosses in ((kc - 0.01, False), (kc + 0.01, True), (0.5, False), (0.95, True)):
        eta = np.linspace(0, 4 * elliptic.ellipk(k), 401)
        x, y = cnoidal.centreline(eta, k)
        assert _self_intersects(x, y) == crosses, k

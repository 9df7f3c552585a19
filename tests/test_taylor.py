"""Tests of anguilla.theory.taylor (Sect. 2.2) against exact results and independent quadrature."""
import math

import numpy as np
import pytest
from scipy import integrate, optimize

from anguilla.theory import taylor

RHO, MU = 1000.0, 1.0e-3  # water, SI


# --- the drag law (9)-(11) -----------------------------------------------------------------
def test_drag_components_match_eq9_by_hand():
    a, vn, vt = 0.01, 0.3, -0.2
    f_n, f_t = taylor.drag_components(vn, vt, a)
    assert f_n == pytest.approx(RHO * a * vn**2 + math.sqrt(8 * RHO * a * MU * vn) * vn, rel=1e-15)
    assert f_t == pytest.approx(2.7 * math.sqrt(2 * RHO * a * MU * vn) * vt, rel=1e-15)


def test_drag_is_odd_in_velocity_and_zero_for_pure_sliding():
    f_n, f_t = taylor.drag_components([-0.3, 0.3], [0.2, -0.2], 0.01)
    assert f_n[0] == -f_n[1] and f_t[0] == -f_t[1]
    # moving only along itself, the tangential force vanishes too (|v_n| under the root)
    assert taylor.drag_components(0.0, 1.0, 0.01) == (0.0, 0.0)


def test_drag_force_resolves_in_n_and_t_and_is_rotation_covariant():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(50, 2))
    phi = rng.uniform(-np.pi, np.pi, 50)
    t = np.stack([np.cos(phi), np.sin(phi)], -1)
    w = taylor.drag_force(v, t, 0.01)
    n = np.stack([-t[:, 1], t[:, 0]], -1)
    f_n, f_t = taylor.drag_components((v * n).sum(-1), (v * t).sum(-1), 0.01)
    np.testing.assert_allclose(w, -f_n[:, None] * n - f_t[:, None] * t, rtol=1e-14)
    rot = np.array([[np.cos(0.7), -np.sin(0.7)], [np.sin(0.7), np.cos(0.7)]])
    np.testing.assert_allclose(taylor.drag_force(v @ rot.T, t @ rot.T, 0.01), w @ rot.T,
                               rtol=1e-12, atol=1e-15)
    # drag always opposes motion: it does negative work on the body
    assert np.all((w * v).sum(-1) <= 0)


# --- eq. (14) ------------------------------------------------------------------------------
@pytest.mark.parametrize("r", [0.0, 1e-4, 0.01, 0.1, 0.3, 1.0, 10.0])
def test_arclength_ratio_equals_numerical_arclength(r):
    beta = 2 * np.pi * r
    numeric, _ = integrate.quad(lambda x: math.sqrt(1 + (beta * math.cos(2 * np.pi * x)) ** 2),
                                0, 1, epsabs=0, epsrel=1e-13, limit=200)
    assert taylor.arclength_ratio(r) == pytest.approx(numeric, rel=1e-12)


def test_arclength_limits():
    assert taylor.arclength_ratio(0.0) == 1.0
    # folded wave: l/lambda -> 4 B/lambda as B/lambda -> inf
    assert taylor.arclength_ratio(1e6) / 4e6 == pytest.approx(1.0, rel=1e-5)


def test_amplitude_inverse_roundtrip_and_range():
    r = np.array([1e-3, 0.05, 0.2, 0.36, 2.0])
    B = taylor.amplitude_from_b_over_lambda(r, 0.2)
    np.testing.assert_allclose(taylor.b_over_lambda_from_amplitude(B, 0.2), r, rtol=1e-10)
    assert np.all(B < 0.05)
    assert taylor.b_over_lambda_from_amplitude(0.0, 0.2) == 0.0
    with pytest.raises(ValueError, match=r"amplitude = 0\.05 .*\[0\.0, 0\.05\)"):
        taylor.b_over_lambda_from_amplitude(0.05, 0.2)


# --- the force balance (13): independent adaptive quadrature in physical units ---------------
def _independent_speed(r, P, frame):
    """V from eq. (13) by QUADPACK + brentq, in SI, using only the drag law.

    The wave y = B sin(2 pi x / lambda) is stationary in the wave frame, where the material
    moves along it at speed u = U l/lambda and the fluid streams at U - V (+x is forward).
    """
    lam, a = 0.1, 0.01
    B = r * lam
    L = taylor.arclength_ratio(r)
    # choose U so that C_N sqrt(R) = P, with R = R1 (inertial) or R2 = R1 l/lambda (body)
    R1 = P**2 if frame == "inertial" else P**2 / L
    U = R1 * MU / (2 * a * RHO)
    u = U * L

    def net_force(V, part, epsabs=0.0):
        # eq. (9) written out again here, by hand, in plain floats (independent of the library)
        def integrand(x):
            slope = 2 * np.pi * B / lam * math.cos(2 * np.pi * x / lam)
            g = math.sqrt(1 + slope**2)
            c, s = 1 / g, slope / g
            vx, vy = u * c - (U - V), u * s
            vn, vt = -vx * s + vy * c, vx * c + vy * s
            f_n = RHO * a * abs(vn) * vn + math.sqrt(8 * RHO * a * MU * abs(vn)) * vn
            f_t = 2.7 * math.sqrt(2 * RHO * a * MU * abs(vn)) * vt
            term = {"all": f_n * s - f_t * c, "thrust": f_n * s, "drag": f_t * c}[part]
            return term * g
        # quarter waves, each with the sqrt(|v_n|) zero crossing at an end, where QUADPACK's
        # extrapolation copes with it
        edges = [0.0, lam / 4, lam / 2, 3 * lam / 4, lam]
        return sum(integrate.quad(integrand, lo, hi, epsabs=epsabs, epsrel=1e-11, limit=200)[0]
                   for lo, hi in zip(edges[:-1], edges[1:]))

    # thrust - drag, each integrated to full relative precision
    def balance(V):
        return net_force(V, "thrust") - net_force(V, "drag")

    V = optimize.brentq(balance, -30 * U, U * (1 - 1e-12), xtol=1e-15 * U, rtol=1e-14)
    # the full x-force W_x vanishes there as well
    scale = net_force(V, "thrust") + net_force(V, "drag")
    assert abs(net_force(V, "all", epsabs=1e-13 * scale)) <= 1e-9 * scale
    return V / U if frame == "inertial" else V / u


# QUADPACK warns of round-off at some trial speeds of the root search (far from the root,
# where thrust and drag nearly cancel pointwise); the agreement asserted below is what counts.
@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@pytest.mark.parametrize("frame", ["inertial", "body"])
@pytest.mark.parametrize("r,P", [(1e-3, 1e4), (0.01, 100.0), (0.05, 10.0), (0.1, 1000.0),
                                 (0.2, 89.44), (0.3, 1.0), (1.0, 500.0), (5.0, 2.0),
                                 (50.0, 1e4)])
def test_speed_matches_independent_quadrature(r, P, frame):
    ours = taylor.swimming_speed(r, P, frame=frame)
    ref = _independent_speed(r, P, frame)
    assert ours == pytest.approx(ref, rel=1e-8)


def test_speed_is_vectorised_and_broadcast():
    r = np.array([0.01, 0.1, 1.0])
    P = np.array([[1.0], [100.0]])
    out = taylor.swimming_speed(r, P, frame="body")
    assert out.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            assert out[i, j] == pytest.approx(taylor.swimming_speed(r[j], P[i, 0], frame="body"),
                                              rel=1e-14)


# --- limits ------------------------------------------------------------------------------------
C12 = math.gamma(0.75) / (math.sqrt(math.pi) * math.gamma(1.25))  # <|cos|^(1/2)>
C52 = math.gamma(1.75) / (math.sqrt(math.pi) * math.gamma(2.25))  # <|cos|^(5/2)>


def test_small_amplitude_limit_is_backward_at_rate_minus_19_over_180():
    # As B -> 0 the balance reduces to 4<s^(5/2)> = 5.4 (<s^(1/2)(l/lambda - c)> + n <s^(1/2)>)
    # to leading order, with s ~ beta|cos|: n / beta^2 -> (1.3 C52 - 1.35 C12)/(5.4 C12), and
    # C52/C12 = 3/5 exactly, so the limit is -19/180: Taylor's law gives a slow *backward*
    # speed for small enough B/lambda at any P.
    assert C52 / C12 == pytest.approx(0.6, rel=1e-14)
    r = 1e-10
    beta = 2 * np.pi * r
    for frame in ("inertial", "body"):
        n = taylor.swimming_speed(r, 1.0, frame=frame)
        assert n / beta**2 == pytest.approx(-19 / 180, rel=1e-4)
    assert taylor.swimming_speed(0.0, 1.0) == 0.0


def test_folded_limit_body_frame_speed_tends_to_zero_from_below():
    # B -> l/4 (B/lambda -> inf): s -> 1 on almost all of the body, so the balance tends to
    # P1 w^(3/2) + 4 w = 5.4 with P1 = P2 (lambda/l)^(1/2) -> 0: w -> 1.35, n -> -0.35 and
    # n' = n lambda/l -> 0 from below.
    r = np.array([1e2, 1e3, 1e4])
    nb = taylor.swimming_speed(r, 1.0, frame="body")
    assert np.all(nb < 0) and np.all(np.diff(np.abs(nb)) < 0)
    n = nb * taylor.arclength_ratio(r)
    assert n[-1] == pytest.approx(-0.35, rel=0.02)
    assert abs(n[-1] + 0.35) < abs(n[0] + 0.35)


def test_inertial_frame_large_amplitude_limit_solves_reduced_balance():
    # Inertial frame, B/lambda -> inf at fixed P: P w^(3/2) + 4 w = 5.4.
    for P in (1.0, 100.0):
        w = optimize.brentq(lambda w: P * w**1.5 + 4 * w - 5.4, 0, 2)
        assert taylor.swimming_speed(1e4, P, frame="inertial") == pytest.approx(1 - w, rel=2e-3)


def test_no_tangential_drag_limit_P_to_infinity_gives_n_to_one():
    # For P -> inf the pressure drag dominates; the balance P w^(3/2) A1 ~ 5.4 L A3 gives
    # 1 - n ~ P^(-2/3), so V -> U (the shape is stationary in the fluid, Sect. 2.2).
    n1 = taylor.swimming_speed(0.1, 1e8, frame="inertial")
    n2 = taylor.swimming_speed(0.1, 8e8, frame="inertial")
    assert (1 - n1) / (1 - n2) == pytest.approx(4.0, rel=1e-3)


def test_body_speed_has_interior_maximum_in_b_over_lambda():
    # Sect. 2.2: "if the arc-length speed u is fixed, V achieves a well-defined maximum"
    r = np.logspace(-2, 0, 400)
    for P in (10.0, 100.0, 1000.0, 10000.0):
        nb = taylor.swimming_speed(r, P, frame="body")
        i = int(np.argmax(nb))
        assert 0 < i < len(r) - 1 and nb[i] > 0


# --- physical helpers ------------------------------------------------------------------------
def test_base_case_reynolds_number_is_8000():
    assert taylor.reynolds_number(0.01, 0.4) == pytest.approx(8000.0, rel=1e-14)
    pred = taylor.predict(0.03, 0.2, 0.01, 0.4)
    assert pred.P == pytest.approx(math.sqrt(8000.0))
    assert pred.speed == pytest.approx(pred.n_body * 0.4)
    assert pred.n_body == taylor.swimming_speed(pred.b_over_lambda, pred.P, frame="body")
    assert pred.wavelength == pytest.approx(0.2 / taylor.arclength_ratio(pred.b_over_lambda))


# --- least work --------------------------------------------------------------------------------
def test_least_work_points_lie_on_their_curves_and_are_minima():
    lw = taylor.least_work_curve(K=[1e2, 1e4])
    for i in range(2):
        r, n, P1, P2 = lw.b_over_lambda[i], lw.n[i], lw.P_inertial[i], lw.P_body[i]
        assert taylor.swimming_speed(r, P1, frame="inertial") == pytest.approx(n, rel=1e-9)
        assert taylor.swimming_speed(r, P2, frame="body") == pytest.approx(lw.n_body[i], rel=1e-9)
        assert n * P1**2 == pytest.approx(lw.K[i], rel=1e-9)  # the speed V is the given one
        # neighbours at the same V (same K) do more work
        for factor in (0.9, 1.1):
            r2 = r * factor
            lw2 = taylor._wave_averages(np.array([2 * np.pi * r2]))
            n2 = taylor._n_at_fixed_speed(lw2, lw.K[i])
            p2 = np.sqrt(lw.K[i] / n2)
            cost = taylor._dimensionless_power(lw2, p2, n2)[0] / (p2[0] * n2[0] ** 3)
            assert cost > lw.power[i]
        assert taylor.rate_of_working(r, P1, frame="inertial") == pytest.approx(lw.power[i],
                                                                                 rel=1e-9)


# --- errors ------------------------------------------------------------------------------------
@pytest.mark.parametrize("call,match", [
    (lambda: taylor.swimming_speed(-0.1, 10.0), r"b_over_lambda = -0\.1"),
    (lambda: taylor.swimming_speed(np.nan, 10.0), r"b_over_lambda = nan"),
    (lambda: taylor.swimming_speed(0.1, 0.0), r"P = 0\.0 .*\(0\.0, inf\]"),
    (lambda: taylor.swimming_speed(0.1, 10.0, frame="lab"), r"frame = 'lab'"),
    (lambda: taylor.arclength_ratio([0.1, -1.0]), r"element \(1,\)"),
    (lambda: taylor.drag_components(1.0, 1.0, -0.01), r"radius = -0\.01"),
    (lambda: taylor.drag_force([1.0, 0.0], [2.0, 0.0], 0.01), r"unit vectors"),
    (lambda: taylor.reynolds_number(0.01, 0.4, viscosity=0.0), r"viscosity = 0\.0"),
])
def test_bad_input_raises_clear_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- the quarter-wave quadrature behind swimming_speed ------------------------------------------
@pytest.mark.parametrize("beta", [1e-6, 1e-3, 0.1, 1.0, 2 / np.pi, 5.0, 60.0, 6e3])
def test_wave_averages_against_adaptive_quadrature(beta):
    av = taylor._wave_averages(np.array([beta]))

    def mean(f):  # (1/2 pi) int_0^{2 pi} f(theta) d theta by QUADPACK, split at the zero crossings
        edges = [0, np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi]
        return sum(integrate.quad(f, a, b, epsabs=0, epsrel=1e-13, limit=500)[0]
                   for a, b in zip(edges[:-1], edges[1:])) / (2 * np.pi)

    def parts(theta):
        x = beta * abs(math.cos(theta))
        g = math.sqrt(1 + x * x)
        return x / g, 1 / g, g

    L = mean(lambda th: parts(th)[2])
    expected = {
        "L": L,
        "A1": mean(lambda th: parts(th)[0] ** 3 * parts(th)[2]),
        "A2": mean(lambda th: parts(th)[0] ** 2.5 * parts(th)[2]),
        "A4": mean(lambda th: parts(th)[0] ** 0.5 * parts(th)[1]),
    }
    for name, value in expected.items():
        assert getattr(av, name)[0] == pytest.approx(value, rel=1e-11), name
    # D = <s^(1/2)(L - c)> is formed without cancellation; compare where the direct form is exact enough
    if beta >= 0.1:
        D = mean(lambda th: parts(th)[0] ** 0.5 * (L - parts(th)[1]))
        assert av.D[0] == pytest.approx(D, rel=1e-9)


def test_small_amplitude_limit_is_not_uniform_in_P():
    # next order: n / beta^2 = -19/180 + P beta^(1/2) C3 / (5.4 C12), C3 = <|cos|^3> = 4/(3 pi),
    # from the P w^(3/2) <s^3 g> term; so n < 0 only where P beta^(1/2) < (19/180)/0.103 ~ 1.02
    C3 = 4 / (3 * math.pi)
    slope = C3 / (5.4 * C12)
    assert slope == pytest.approx(0.103, abs=5e-4)
    beta = 1e-8
    for P in (10.0, 100.0):
        n = taylor.swimming_speed(beta / (2 * np.pi), P, frame="inertial")
        assert n / beta**2 == pytest.approx(-19 / 180 + slope * P * math.sqrt(beta), rel=1e-3)

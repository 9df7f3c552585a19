"""Cnoidal travelling waves in uniform rods and the Melnikov analysis (Sect. 2.3, App. A).

A uniform rod without fluid, with travelling-wave fields of xi = s - c t, satisfies (19)
(E - rho c^2) I phi'' + k1 sin phi = 0. With alpha^2 = k1 / ((E - rho c^2) I) and eta = alpha xi
this is the pendulum (60) phi_eta_eta + sin phi = 0, whose librations are (20)

    phi(eta) = 2 arcsin(k sn(eta, k)),   dphi/deta = 2 k cn(eta, k)   (65),

with period 4 K(k) in eta, so one wave fits the rod when 4 K(k) = alpha l (22). The Melnikov
function (24) of the weakly forced pendulum phi'' + sin phi = eps h(eta), with the travelling
activation h(eta) = A sin(2 pi eta / L), is

    M(eta0) = int_0^{4K} (dphi/deta)(eta) h(eta + eta0) d eta.

For L = 4K (one activation wave per orbit period: the resonance that (22) expresses) only the
first Fourier mode (66) of cn survives and

    M(eta0) = 8 pi A sin(2 pi eta0 / L) / (q^(1/2) + q^(-1/2)),   q = exp(-pi K(k') / K(k)),

k' = sqrt(1 - k^2): eq. (27), *with the nome written correctly*. The printed (67) reads
``q = exp(-pi K(1 - k)/K(k))``, and (26)-(27) write l for the period 4K in eta units; see
``notebooks/2.3-cnoidal-waves-melnikov.ipynb`` for the 30-digit evidence.

Elliptic functions come from :mod:`anguilla.theory.elliptic` (modulus k, mpmath). Physical inputs
are SI.
"""
from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np

from anguilla.theory import elliptic
from anguilla.common import validation

__all__ = [
    "wave_number",
    "solve_modulus",
    "period",
    "tangent_angle",
    "tangent_angle_derivative",
    "first_integral",
    "cn_fourier",
    "centreline",
    "TravellingWaveState",
    "travelling_wave_initial_data",
    "melnikov",
    "melnikov_eq27",
    "figure_eight_modulus",
    "self_crossing_modulus",
    "NOME_FORMS",
    "nome_variant",
]

METHODS = ("quadrature", "closed-form")

#: The readings of eq. (67) compared in the notebook: the correct nome, and the printed
#: exp(-pi K(1 - k)/K(k)) read with K of modulus 1 - k or with K of parameter 1 - k.
NOME_FORMS = ("correct", "printed-modulus", "printed-parameter")


def _ctx(dps):
    return mpmath.workdps(elliptic.FLOAT_DPS if dps is None
                          else validation.integer("dps", dps, 15, 10000))


def _out(value, dps):
    return float(value) if dps is None else +value


def _mpk(k, dps):
    """k as an mpf at the working precision (validated: 0 <= k < 1)."""
    if not isinstance(k, mpmath.mpf):
        validation.real("k (elliptic modulus)", k, 0.0, 1.0, high_open=True)
        return mpmath.mpf(k)
    if not 0 <= k < 1:
        raise ValueError(f"k (elliptic modulus) = {k} is out of range: allowed [0, 1)")
    return k


def wave_number(k1, youngs_modulus, second_moment, density, wave_speed):
    """alpha = sqrt(k1 / ((E - rho c^2) I)) of eq. (19)/(60), in 1/m (SI inputs).

    Parameters
    ----------
    k1 : float
        The integration constant k1 of (16) (N), > 0 for librations.
    youngs_modulus : float
        E, Pa.
    second_moment : float
        I, m^4.
    density : float
        rho, kg/m^3.
    wave_speed : float
        c, m/s; must satisfy E - rho c^2 > 0 (Sect. 2.3).
    """
    k1 = validation.real("k1", k1, 0.0, low_open=True)
    E = validation.real("youngs_modulus", youngs_modulus, 0.0, low_open=True)
    I = validation.real("second_moment", second_moment, 0.0, low_open=True)
    rho = validation.real("density", density, 0.0, low_open=True)
    c = validation.real("wave_speed", wave_speed)
    stiffness = E - rho * c * c
    if stiffness <= 0:
        raise ValueError(f"youngs_modulus - density * wave_speed**2 = {stiffness!r} must be > 0 "
                         "(Sect. 2.3: E - rho c^2 > 0)")
    return float(np.sqrt(k1 / (stiffness * I)))


def solve_modulus(alpha_l, dps=None):
    """The modulus k with 4 K(k) = alpha l, eq. (22): one cnoidal wave in the rod.

    Parameters
    ----------
    alpha_l : float
        alpha l >= 2 pi (4 K(k) grows from 2 pi at k = 0 to infinity as k -> 1).
    dps : int, optional
        Decimal digits (returns an mpf); default: a float.
    """
    if isinstance(alpha_l, mpmath.mpf):
        target = alpha_l
    else:
        target = validation.real("alpha_l", alpha_l, 2 * np.pi)
    with _ctx(dps):
        exact = isinstance(target, mpmath.mpf)
        target = mpmath.mpf(target)
        # a float alpha_l within rounding of 2 pi (float(2 pi) < 2 pi) is the harmonic limit
        tol = 0 if exact else 4 * np.finfo(float).eps * target
        if target < 2 * mpmath.pi - tol:
            raise ValueError(f"alpha_l = {float(target)!r} is out of range: allowed [2 pi, inf)")
        if target <= 2 * mpmath.pi + tol:
            return _out(mpmath.mpf(0), dps)
        # Solve for the complementary parameter m1 = 1 - k^2 on a log scale, which resolves
        # k -> 1 (K ~ log(4/k') there) as well as k -> 0.
        def f(log_m1):
            return 4 * mpmath.ellipk(1 - mpmath.exp(log_m1)) - target

        lo, hi = mpmath.mpf(-10), mpmath.mpf(0)
        while f(lo) < 0:
            lo *= 2
        log_m1 = mpmath.findroot(f, (lo, hi), solver="anderson")
        k = mpmath.sqrt(1 - mpmath.exp(log_m1))
        if dps is None and float(k) >= 1.0:
            raise ValueError(f"alpha_l = {float(target)!r} gives k within 1e-16 of 1; "
                             "use dps= for such waves")
        return _out(k, dps)


def period(k, alpha=1.0, dps=None):
    """Period T = 4 K(k) / alpha of the cnoidal wave in xi, eq. (21) (in eta if alpha = 1)."""
    alpha = validation.real("alpha", alpha, 0.0, low_open=True)
    with _ctx(dps):
        kk = _mpk(k, dps)
        return _out(4 * mpmath.ellipk(elliptic.parameter(kk)) / alpha, dps)


def tangent_angle(eta, k, dps=None):
    """phi(eta) = 2 arcsin(k sn(eta, k)), eq. (20), with eta = alpha xi (radians)."""
    k = _mpk(k, dps)
    with _ctx(dps):
        m = elliptic.parameter(k)
        return elliptic._apply(lambda v: 2 * mpmath.asin(k * mpmath.ellipfun("sn", v, m=m)),
                               eta, dps)


def tangent_angle_derivative(eta, k, dps=None):
    """d phi / d eta = 2 k cn(eta, k), eq. (65)."""
    k = _mpk(k, dps)
    with _ctx(dps):
        m = elliptic.parameter(k)
        return elliptic._apply(lambda v: 2 * k * mpmath.ellipfun("cn", v, m=m), eta, dps)


def first_integral(phi, dphi):
    """(1/2) phi_eta^2 + (1 - cos phi), eq. (61); equals 1 - cos(phi0) = 2 k^2 on the orbit."""
    phi = np.asarray(phi, dtype=float)
    dphi = np.asarray(dphi, dtype=float)
    return 0.5 * dphi**2 + 2.0 * np.sin(0.5 * phi) ** 2  # 1 - cos written without cancellation


def cn_fourier(eta, k, terms=None, dps=None):
    """cn(eta, k) from its Fourier series (66) with the correct nome.

    cn(eta, k) = (2 pi / (k K)) sum_{n>=0} q^(n+1/2) / (1 + q^(2n+1)) cos((2n+1) pi eta / (2K)).

    Parameters
    ----------
    eta : float or array_like
    k : float
        Modulus, 0 < k < 1.
    terms : int, optional
        Number of terms (default: until they fall below the working precision).
    """
    k = _mpk(k, dps)
    if k == 0:
        raise ValueError("k (elliptic modulus) = 0.0 is out of range for the series (66): "
                         "allowed (0, 1); cn(eta, 0) = cos(eta)")
    if terms is not None:
        terms = validation.integer("terms", terms, 1, 10**6)
    with _ctx(dps):
        m = elliptic.parameter(k)
        K = mpmath.ellipk(m)
        q = mpmath.qfrom(m=m)
        coeffs = []
        n = 0
        eps = mpmath.eps
        while True:
            c = q ** (n + mpmath.mpf(1) / 2) / (1 + q ** (2 * n + 1))
            coeffs.append(c)
            n += 1
            if (terms is not None and n >= terms) or (terms is None and c < eps * coeffs[0] / 10):
                break
            if n > 10**6:
                raise RuntimeError("cn_fourier: series did not converge (k too close to 1)")
        pref = 2 * mpmath.pi / (k * K)

        def series(v):
            w = mpmath.pi * v / (2 * K)
            return pref * mpmath.fsum(c * mpmath.cos((2 * j + 1) * w) for j, c in enumerate(coeffs))

        return elliptic._apply(series, eta, dps)


def centreline(eta, k, alpha=1.0):
    """Centreline (x, y) of the cnoidal wave, integrating (17) x' = cos phi, y' = sin phi.

    In closed form, with x(0) = y(0) = 0: alpha x = 2 E(am(eta), k) - eta and
    alpha y = 2 k (1 - cn(eta, k)). Over one period x advances by (8 E(k) - 4 K(k))/alpha,
    which is positive only for k below the figure-of-eight elastica (2E = K, k ~ 0.909); one
    period crosses itself already for k above :func:`self_crossing_modulus` (~ 0.855).

    Parameters
    ----------
    eta : array_like
        alpha xi.
    k : float
        Modulus in [0, 1).
    alpha : float
        alpha, 1/m (SI), to return lengths in m; 1 for eta units.

    Returns
    -------
    x, y : ndarray
    """
    alpha = validation.real("alpha", alpha, 0.0, low_open=True)
    k = float(validation.real("k (elliptic modulus)", k, 0.0, 1.0, high_open=True))
    eta = np.asarray(eta, dtype=float)
    am = elliptic.amplitude(eta, k)
    x = (2.0 * elliptic.ellipeinc(am, k) - eta) / alpha
    y = 2.0 * k * (1.0 - elliptic.cn(eta, k)) / alpha
    return x, y


def figure_eight_modulus():
    """The modulus at which one period of the elastica has zero net advance: 2 E(k) = K(k).

    Above it (k ~ 0.9089) the wave's centreline moves backwards over a period (Sect. 2.3's
    shapes, x advance (8E - 4K)/alpha < 0).
    """
    from scipy import optimize, special

    return float(np.sqrt(optimize.brentq(lambda m: 2 * special.ellipe(m) - special.ellipk(m),
                                         0.5, 0.99, xtol=1e-15)))


def self_crossing_modulus():
    """The smallest modulus at which one period of the elastica crosses itself (k ~ 0.855).

    The period is symmetric about the vertical through its top (eta = 2K), so it crosses itself
    when its first half reaches past that line. Its x is largest where cos(phi) = 0, i.e.
    sn(eta*) = 1/(sqrt(2) k) (possible for k > 1/sqrt(2)), so the threshold solves
    2 E(psi, k) - F(psi, k) = 4 E(k) - 2 K(k) with psi = arcsin(1/(sqrt(2) k)), eta = alpha = 1 units.
    """
    from scipy import optimize, special

    def gap(k):
        m = k * k
        psi = np.arcsin(1.0 / (np.sqrt(2.0) * k))
        return (2 * special.ellipeinc(psi, m) - special.ellipkinc(psi, m)
                - (4 * special.ellipe(m) - 2 * special.ellipk(m)))

    return float(optimize.brentq(gap, 1 / np.sqrt(2) + 1e-9, 0.95, xtol=1e-15))


@dataclass(frozen=True)
class TravellingWaveState:
    """Fields of the cnoidal travelling wave at t = 0 on the arc-length grid ``s`` (SI)."""

    s: np.ndarray  #: arc length, m
    phi: np.ndarray  #: tangent angle, rad
    phi_t: np.ndarray  #: d phi / dt, rad/s
    x: np.ndarray  #: centreline, m
    y: np.ndarray
    x_t: np.ndarray  #: velocity, m/s
    y_t: np.ndarray


def travelling_wave_initial_data(s, k, alpha, wave_speed):
    """Initial data (57) of the unforced, undamped cnoidal wave phi(s - c t) (Sect. 4.2).

    phi(s, 0) = 2 arcsin(k sn(alpha s, k)); phi_t(s, 0) = -c dphi/ds = -2 c k alpha cn(alpha s, k)
    (the printed (57), -2 c k alpha cn dn / sqrt(1 - k^2 sn^2), is the same since
    dn = sqrt(1 - k^2 sn^2)). All fields depend on s - c t only, so x_t = -c cos phi and
    y_t = -c sin phi: the material moves back along the curve at speed c, as the scheme needs.

    Parameters
    ----------
    s : array_like
        Arc length, m.
    k : float
        Modulus in [0, 1).
    alpha : float
        1/m; one wave in a rod of length l needs alpha l = 4 K(k) (see :func:`solve_modulus`).
    wave_speed : float
        c, m/s.
    """
    alpha = validation.real("alpha", alpha, 0.0, low_open=True)
    c = validation.real("wave_speed", wave_speed)
    s = validation.real_array("s", s)
    eta = alpha * s
    phi = tangent_angle(eta, k)
    dphi_ds = alpha * tangent_angle_derivative(eta, k)
    x, y = centreline(eta, k, alpha)
    return TravellingWaveState(s, phi, -c * dphi_ds, x, y, -c * np.cos(phi), -c * np.sin(phi))


# ---------------------------------------------------------------------------------------------
# The Melnikov function (24)-(27)
# ---------------------------------------------------------------------------------------------
def _sinc_integral(omega, T, psi):
    """int_0^T sin(omega eta + psi) d eta, stable as omega -> 0."""
    half = omega * T / 2
    return T * mpmath.sin(half + psi) * mpmath.sinc(half)


def _orbit_integrals(k, L, method):
    """C = int_0^{4K} cn cos(2 pi eta/L), S = int_0^{4K} cn sin(2 pi eta/L)."""
    m = elliptic.parameter(k)
    K = mpmath.ellipk(m)
    T = 4 * K
    nu = 2 * mpmath.pi / L
    if method == "quadrature":
        def cn(v):
            return mpmath.ellipfun("cn", v, m=m)
        nodes = [0, K, 2 * K, 3 * K, T]
        C = mpmath.quad(lambda v: cn(v) * mpmath.cos(nu * v), nodes)
        S = mpmath.quad(lambda v: cn(v) * mpmath.sin(nu * v), nodes)
        return C, S
    # closed form: the Fourier series (66) integrated term by term (elementary integrals)
    if k == 0:  # cn = cos exactly
        omegas, coeffs = [mpmath.mpf(1)], [mpmath.mpf(1)]
    else:
        q = mpmath.qfrom(m=m)
        pref = 2 * mpmath.pi / (k * K)
        omegas, coeffs = [], []
        n = 0
        while True:
            c = pref * q ** (n + mpmath.mpf(1) / 2) / (1 + q ** (2 * n + 1))
            omegas.append((2 * n + 1) * mpmath.pi / (2 * K))
            coeffs.append(c)
            n += 1
            if c < mpmath.eps * coeffs[0] / 1000 and n > 2:
                break
            if n > 10**6:
                raise RuntimeError("melnikov: Fourier series did not converge (k too close to 1)")
    C = S = mpmath.mpf(0)
    half_pi = mpmath.pi / 2
    for w, c in zip(omegas, coeffs):
        # cos(w e) cos(nu e) = [sin((nu+w)e + pi/2) + sin((nu-w)e + pi/2)]/2, same for sin
        C += c * (_sinc_integral(nu + w, T, half_pi) + _sinc_integral(nu - w, T, half_pi)) / 2
        S += c * (_sinc_integral(nu + w, T, 0) + _sinc_integral(nu - w, T, 0)) / 2
    return C, S


def _check_eta0(eta0):
    """eta0 must be finite: an mpf, a real number or an array of them (ValueError naming it)."""
    if isinstance(eta0, mpmath.mpf):
        if not mpmath.isfinite(eta0):
            raise ValueError(f"eta0 = {eta0} must be finite")
        return
    arr = np.asarray(eta0, dtype=object)
    if arr.dtype == object and any(isinstance(x, mpmath.mpf) for x in arr.flat):
        if not all(isinstance(x, mpmath.mpf) and mpmath.isfinite(x) for x in arr.flat):
            raise ValueError("eta0 must hold finite mpf values only")
        return
    validation.real_array("eta0", eta0)


def melnikov(eta0, k, amplitude=1.0, period=None, method="quadrature", dps=None):
    """The Melnikov function (24) for the forcing h(eta) = A sin(2 pi eta / L).

    M(eta0) = int_0^{4K(k)} (dphi/deta) h(eta + eta0) d eta, with dphi/deta = 2 k cn(eta, k)
    the unperturbed libration (65). Expanding sin(2 pi (eta + eta0)/L),
    M = 2 k A [C sin(2 pi eta0/L) + S cos(2 pi eta0/L)] with C, S the integrals of cn against
    cos and sin over one orbit period.

    Parameters
    ----------
    eta0 : float or array_like
        Phase of the forcing relative to the orbit (eta units).
    k : float
        Elliptic modulus of the unperturbed orbit, 0 <= k < 1.
    amplitude : float
        A.
    period : float, optional
        L, the forcing wavelength in eta units; default 4 K(k), the orbit period (resonance,
        eq. 22). For L = 4 K / j with integer j the theory of subharmonic Melnikov functions
        applies; other L give the integral (24) all the same.
    method : {"quadrature", "closed-form"}
        ``"quadrature"``: mpmath's tanh-sinh quadrature of the integrals C, S over the four
        quarter periods. ``"closed-form"``: the Fourier series (66) (with the correct nome)
        integrated term by term -- for L = 4K only its first term survives and this is (27).
    dps : int, optional
        Decimal digits; returns mpmath numbers. Default: floats.

    Returns
    -------
    float, ndarray, mpf or object array
    """
    validation.choice("method", method, METHODS)
    _check_eta0(eta0)
    amplitude_f = amplitude if isinstance(amplitude, mpmath.mpf) else \
        validation.real("amplitude", amplitude)
    with _ctx(dps):
        kk = _mpk(k, dps)
        if period is None:
            L = 4 * mpmath.ellipk(elliptic.parameter(kk))
        elif isinstance(period, mpmath.mpf):
            L = period
        else:
            L = mpmath.mpf(validation.real("period", period, 0.0, low_open=True))
        C, S = _orbit_integrals(kk, L, method)
        A = mpmath.mpf(amplitude_f)
        nu = 2 * mpmath.pi / L
        return elliptic._apply(
            lambda e0: 2 * kk * A * (C * mpmath.sin(nu * e0) + S * mpmath.cos(nu * e0)), eta0, dps
        )


def nome_variant(k, form="correct", dps=None):
    """The nome q in one of the readings of eq. (67) (see :data:`NOME_FORMS`).

    ``"correct"``: exp(-pi K(k')/K(k)), k' = sqrt(1 - k^2) (parameter 1 - k^2).
    ``"printed-modulus"``: exp(-pi K(1 - k)/K(k)) with K of *modulus* 1 - k, as the paper
    writes K(k) elsewhere. ``"printed-parameter"``: the same with K of *parameter* 1 - k.
    """
    validation.choice("form", form, NOME_FORMS)
    with _ctx(dps):
        kk = _mpk(k, dps)
        K = mpmath.ellipk(elliptic.parameter(kk))
        if form == "correct":
            Kp = mpmath.ellipk(1 - elliptic.parameter(kk))
        elif form == "printed-modulus":
            Kp = mpmath.ellipk(elliptic.parameter(1 - kk))
        else:
            Kp = mpmath.ellipk(1 - kk)
        return _out(mpmath.exp(-mpmath.pi * Kp / K), dps)


def melnikov_eq27(eta0, k, amplitude=1.0, nome="correct", dps=None):
    """Eq. (27): M(eta0) = 8 pi A sin(2 pi eta0 / l) / (q^(1/2) + q^(-1/2)), l read as 4K(k).

    ``nome`` selects the reading of (67) (see :func:`nome_variant`); with ``"correct"`` this
    equals :func:`melnikov` at the resonant period to full precision.
    """
    _check_eta0(eta0)
    amplitude_f = amplitude if isinstance(amplitude, mpmath.mpf) else \
        validation.real("amplitude", amplitude)
    with _ctx(dps):
        kk = _mpk(k, dps)
        q = mpmath.mpf(nome_variant(kk, nome, dps=mpmath.mp.dps))
        L = 4 * mpmath.ellipk(elliptic.parameter(kk))
        A = mpmath.mpf(amplitude_f)
        factor = 8 * mpmath.pi * A / (mpmath.sqrt(q) + 1 / mpmath.sqrt(q)) if q > 0 else 0
        return elliptic._apply(lambda e0: factor * mpmath.sin(2 * mpmath.pi * e0 / L), eta0, dps)

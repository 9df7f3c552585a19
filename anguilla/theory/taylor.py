"""Taylor's resistive drag and swimming diagrams (Sect. 2.2, eqs. 8-15).

Taylor (1952) takes the force on each piece of a long thin body to be that on a cylinder
tangent to it in a steady flow equal to the local relative velocity. The force per unit length
has a normal and a tangential component, eq. (9),

    F_N = rho_f a C_N |v_n| v_n + sqrt(8 rho_f a mu |v_n|) v_n,
    F_T = 2.7 sqrt(2 rho_f a mu |v_n|) v_t,

with v_n, v_t the normal and tangential components of the body's velocity relative to still
fluid, a the drag radius (the semi-axis *out of* the swimming plane) and the body force
W = -F_N n - F_T t, eq. (10). Note the *normal* speed under the root in F_T, as printed (and
as in Taylor's yawed-cylinder law): the tangential drag vanishes where the body moves only
along itself.

Swimming diagrams. A body of one wavelength lambda carries the sine wave y = B sin(2 pi x/lambda)
(12), moving backward relative to the body at speed U in the x-direction (u = U l/lambda
along the body, eq. 15), while the body moves forward at V. The steady V balances the
x-components of the forces over one wavelength, eq. (13). Writing w = 1 - n with n = V/U,
and <.> for the average over one wavelength in x, the balance is (derived in
``notebooks/2.2-taylor-swimming-diagrams.ipynb``)

    P w^(3/2) <s^3 g> + 4 w <s^(5/2) g> = 5.4 <s^(1/2) (l/lambda - w c)>,

where s = |sin phi|, c = cos phi, g = sec phi = ds/dx, phi the tangent angle, and
P = C_N sqrt(R1) with R1 = 2 a rho_f U / mu. So n depends on B/lambda and P alone. In the
body frame (Fig. 2 right) the parameter is P' = C_N sqrt(R2), R2 = 2 a rho_f u / mu = R1 l/lambda,
and n' = V/u = n lambda/l.

The root w = 0 (n = 1) of the balance before dividing by sqrt(w) is spurious -- both sides
vanish because F_T carries |v_n|^(1/2) -- and is excluded; the physical root is unique.

All public functions take SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize, special

from anguilla.common import validation

__all__ = [
    "TANGENTIAL_COEFFICIENT",
    "drag_components",
    "drag_force",
    "arclength_ratio",
    "b_over_lambda_from_amplitude",
    "amplitude_from_b_over_lambda",
    "swimming_speed",
    "reynolds_number",
    "reynolds_parameter",
    "TaylorPrediction",
    "predict",
    "rate_of_working",
    "LeastWork",
    "least_work_curve",
]

#: The coefficient 2.7 of the tangential drag in eq. (9).
TANGENTIAL_COEFFICIENT = 2.7

FRAMES = ("inertial", "body")


# ---------------------------------------------------------------------------------------------
# The drag law, eqs. (9)-(11)
# ---------------------------------------------------------------------------------------------
def drag_components(v_normal, v_tangential, radius, *, fluid_density=1.0e3, viscosity=1.0e-3,
                    normal_coefficient=1.0):
    """Normal and tangential drag per unit length, eq. (9).

    Parameters
    ----------
    v_normal, v_tangential : array_like
        Normal and tangential components of the body's velocity relative to the fluid, m/s
        (broadcast together).
    radius : float or array_like
        Drag radius a, m (the semi-axis out of the swimming plane; Sect. 2.2).
    fluid_density : float
        rho_f, kg/m^3 (default water, 1000).
    viscosity : float
        Dynamic viscosity mu, Pa s (default water, 1e-3).
    normal_coefficient : float
        C_N (default 1, as in the paper).

    Returns
    -------
    F_N, F_T : ndarray
        Force per unit length (N/m) that the fluid resists with, along n and t; the body force
        is ``-F_N n - F_T t`` (eq. 10).
    """
    vn = np.asarray(v_normal, dtype=float)
    vt = np.asarray(v_tangential, dtype=float)
    a = validation.real_array("radius", radius, 0.0, low_open=True)
    rho = validation.real("fluid_density", fluid_density, 0.0)
    mu = validation.real("viscosity", viscosity, 0.0)
    cn = validation.real("normal_coefficient", normal_coefficient, 0.0)
    abs_vn = np.abs(vn)
    f_n = rho * a * cn * abs_vn * vn + np.sqrt(8.0 * rho * a * mu * abs_vn) * vn
    f_t = TANGENTIAL_COEFFICIENT * np.sqrt(2.0 * rho * a * mu * abs_vn) * vt
    return f_n, f_t


def drag_force(velocity, tangent, radius, *, fluid_density=1.0e3, viscosity=1.0e-3,
               normal_coefficient=1.0):
    """Body force per unit length W = -F_N n - F_T t of Taylor's law, eqs. (9)-(11).

    Parameters
    ----------
    velocity : array_like, shape (..., 2)
        Velocity of the body's centreline relative to still fluid, m/s.
    tangent : array_like, shape (..., 2)
        Unit tangent t = (cos phi, sin phi) at the same points; n = (-sin phi, cos phi).
    radius, fluid_density, viscosity, normal_coefficient
        As in :func:`drag_components` (SI).

    Returns
    -------
    ndarray, shape (..., 2)
        W in N/m, in the same (x, y) basis.
    """
    v = np.asarray(velocity, dtype=float)
    t = np.asarray(tangent, dtype=float)
    if v.shape[-1:] != (2,) or t.shape[-1:] != (2,):
        raise ValueError(
            f"velocity and tangent must have a last axis of length 2, got shapes {v.shape} "
            f"and {t.shape}"
        )
    norm = np.hypot(t[..., 0], t[..., 1])
    if not np.all(np.abs(norm - 1.0) < 1e-9):
        raise ValueError(f"tangent must be unit vectors; got lengths from {norm.min()} to {norm.max()}")
    n = np.stack([-t[..., 1], t[..., 0]], axis=-1)
    v_n = np.sum(v * n, axis=-1)
    v_t = np.sum(v * t, axis=-1)
    f_n, f_t = drag_components(v_n, v_t, radius, fluid_density=fluid_density,
                               viscosity=viscosity, normal_coefficient=normal_coefficient)
    return -f_n[..., None] * n - f_t[..., None] * t


# ---------------------------------------------------------------------------------------------
# Geometry of the sine wave, eq. (14)
# ---------------------------------------------------------------------------------------------
def arclength_ratio(b_over_lambda):
    """l/lambda, the arc length of one wavelength of y = B sin(2 pi x/lambda), eq. (14).

    l/lambda = (2/pi) sec(alpha) E(m = sin^2 alpha), tan(alpha) = 2 pi B/lambda, with E the
    complete elliptic integral of the second kind (parameter m).

    Parameters
    ----------
    b_over_lambda : float or array_like
        B/lambda >= 0 (dimensionless).

    Returns
    -------
    float or ndarray
        l/lambda >= 1.
    """
    r = validation.real_array("b_over_lambda", b_over_lambda, 0.0)
    beta = 2.0 * np.pi * r
    out = (2.0 / np.pi) * np.sqrt(1.0 + beta**2) * special.ellipe(beta**2 / (1.0 + beta**2))
    return out[()] if out.ndim == 0 else out


def b_over_lambda_from_amplitude(amplitude, length):
    """B/lambda of the sine wave with amplitude B whose one wavelength has arc length l.

    Inverts eq. (14): B/l = sin(alpha) / (4 E(sin^2 alpha)), which increases from 0 to 1/4 as
    alpha goes from 0 to pi/2 (the wave folds onto itself as B -> l/4).

    Parameters
    ----------
    amplitude : float or array_like
        B, m, with 0 <= B < l/4.
    length : float
        l, m (> 0): the arc length of one wavelength (the body length in Sect. 4).

    Returns
    -------
    float or ndarray
        B/lambda (dimensionless).
    """
    l = validation.real("length", length, 0.0, low_open=True)
    b = validation.real_array("amplitude", amplitude, 0.0, l / 4.0, high_open=True)

    def ratio(alpha):
        return np.sin(alpha) / (4.0 * special.ellipe(np.sin(alpha) ** 2))

    def one(target):
        if target == 0.0:
            return 0.0
        alpha = optimize.brentq(lambda al: ratio(al) - target, 0.0, np.pi / 2,
                                xtol=1e-15, rtol=4 * np.finfo(float).eps)
        return np.tan(alpha) / (2.0 * np.pi)

    out = np.vectorize(one, otypes=[float])(b / l)
    return out[()] if out.ndim == 0 else out


def amplitude_from_b_over_lambda(b_over_lambda, length):
    """B (m) of the sine wave with the given B/lambda whose wavelength has arc length ``length`` (m)."""
    l = validation.real("length", length, 0.0, low_open=True)
    r = validation.real_array("b_over_lambda", b_over_lambda, 0.0)
    out = r * l / arclength_ratio(r)
    return out[()] if np.ndim(out) == 0 else out


# ---------------------------------------------------------------------------------------------
# Wavelength averages over the sine wave
# ---------------------------------------------------------------------------------------------
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(64)
_GL_NODES = 0.5 * (_GL_NODES + 1.0)  # on [0, 1]
_GL_WEIGHTS = 0.5 * _GL_WEIGHTS


def _quarter_wave_nodes(beta):
    """Quadrature for averages over one wavelength of functions of |cos theta|.

    With theta = 2 pi x / lambda and tau = pi/2 - theta on a quarter wave, the average over a
    wavelength of f(|cos theta|) is (2/pi) int_0^{pi/2} f(sin tau) d tau. The integrands carry
    sqrt(sin phi) ~ sqrt(tau) at the zero crossing and, for large beta = 2 pi B/lambda, vary
    on the scale tau ~ 1/beta. So the interval is split at tau_c = min(pi/2, 1/beta):
    tau = tau_c v^2 on [0, tau_c] (removes the square root) and tau = tau_c e^u beyond
    (resolves the 1/beta scale), each with 64-point Gauss-Legendre. The averages agree with
    adaptive quadrature to 1e-11 (relative) for beta from 1e-6 to 6e3 (tests/test_taylor.py).

    Returns x = beta cos(theta) = tan(phi) >= 0 at the nodes and the weights of the average,
    both of shape beta.shape + (n,).
    """
    beta = np.asarray(beta, dtype=float)[..., None]
    tau_c = np.minimum(np.pi / 2, 1.0 / np.maximum(beta, 1e-300))
    # piece 1: tau = tau_c v^2, d tau = 2 tau_c v dv
    tau1 = tau_c * _GL_NODES**2
    w1 = 2.0 * tau_c * _GL_NODES * _GL_WEIGHTS
    # piece 2: tau = tau_c exp(u), u in [0, log(pi/(2 tau_c))], d tau = tau du (empty if tau_c = pi/2)
    span = np.log(np.pi / (2.0 * tau_c))
    tau2 = tau_c * np.exp(span * _GL_NODES)
    w2 = span * tau2 * _GL_WEIGHTS
    tau = np.concatenate([np.broadcast_to(tau1, tau2.shape), tau2], axis=-1)
    weights = (2.0 / np.pi) * np.concatenate([np.broadcast_to(w1, w2.shape), w2], axis=-1)
    return beta * np.sin(tau), weights


@dataclass(frozen=True)
class _WaveAverages:
    """Wavelength averages <.> (over x) of the sine wave with beta = 2 pi B/lambda."""

    L: np.ndarray  # l/lambda = <g>
    A1: np.ndarray  # <s^3 g>
    A2: np.ndarray  # <s^(5/2) g>
    A4: np.ndarray  # <s^(1/2) c>
    D: np.ndarray  # <s^(1/2) (L - c)>, formed without cancellation
    x: np.ndarray  # node values of tan(phi)
    weights: np.ndarray


def _wave_averages(beta):
    x, wts = _quarter_wave_nodes(beta)
    g = np.sqrt(1.0 + x**2)  # sec phi
    s = x / g  # sin phi >= 0 on the quarter wave
    c = 1.0 / g
    root_s = np.sqrt(s)
    # l/lambda - 1 and 1 - cos phi, both O(beta^2) for small beta, written without cancellation
    g_minus_1 = x**2 / (g + 1.0)
    one_minus_c = g_minus_1 / g
    L_minus_1 = np.sum(wts * g_minus_1, axis=-1)
    L = 1.0 + L_minus_1
    A1 = np.sum(wts * s**3 * g, axis=-1)
    A2 = np.sum(wts * s**2 * root_s * g, axis=-1)
    A4 = np.sum(wts * root_s * c, axis=-1)
    D = np.sum(wts * root_s * (L_minus_1[..., None] + one_minus_c), axis=-1)
    return _WaveAverages(L, A1, A2, A4, D, x, wts)


def _solve_inertial(av, P):
    """n = V/U from the balance F(n) = 0 for P = C_N sqrt(R1) (arrays broadcast together).

    F(n) = P (1-n)^(3/2) A1 + 4 (1-n) A2 - 5.4 (D + n A4) is convex and decreasing on n < 1,
    positive for n -> -inf and negative at n = 1, so it has one root, and Newton's method
    started to its left (where F >= 0) converges monotonically.
    """
    k = 2.0 * TANGENTIAL_COEFFICIENT  # 5.4
    A1, A2, A4, D = np.broadcast_arrays(av.A1, av.A2, av.A4, av.D)
    P = np.broadcast_to(P, A1.shape)
    # A start with F >= 0: the linear term alone already exceeds the constant there.
    w = k * (D + A4) / (4.0 * A2 + k * A4)
    n = 1.0 - np.maximum(w, 1.0)
    for _ in range(200):
        w = 1.0 - n
        f = P * w**1.5 * A1 + 4.0 * w * A2 - k * (D + n * A4)
        df = -1.5 * P * np.sqrt(w) * A1 - 4.0 * A2 - k * A4
        step = -f / df
        n = np.minimum(n + step, 1.0)
        if np.all(np.abs(step) <= 4e-16 * np.maximum(1.0, np.abs(n))):
            break
    else:  # pragma: no cover - guarded by the monotone convergence above
        raise RuntimeError("Taylor force balance: Newton iteration did not converge")
    return n


def swimming_speed(b_over_lambda, P, frame="body"):
    """Steady swimming speed of Taylor's sine wave, from the force balance (13).

    Parameters
    ----------
    b_over_lambda : float or array_like
        Amplitude-to-wavelength ratio B/lambda >= 0.
    P : float or array_like
        The swimming-diagram parameter C_N R^(1/2) > 0, with R = R1 = 2 a rho_f U/mu for
        ``frame="inertial"`` and R = R2 = 2 a rho_f u/mu for ``frame="body"`` (Fig. 2 left and
        right). Broadcast against ``b_over_lambda``.
    frame : {"inertial", "body"}
        ``"inertial"``: return n = V/U, U the wave speed in the inertial frame (Taylor's
        diagram, Fig. 2 left). ``"body"``: return n' = V/u, u = U l/lambda the wave speed along
        the body (Fig. 2 right), the form used for a rod of fixed length.

    Returns
    -------
    float or ndarray
        n or n'. It tends to 0 as B/lambda -> 0 and (``"body"``) as B -> l/4
        (B/lambda -> inf). It is *negative* where the balance gives a backward speed (small P
        or very large B/lambda): the value is returned as computed, not clipped.

    Notes
    -----
    The wavelength averages are accurate to 1e-11 for 2 pi B/lambda from 1e-6 to 6e3, and n
    agrees to 1e-8 (the accuracy of the reference) with an independent solution of (9)-(13) by
    adaptive quadrature in physical units, for B/lambda from 1e-3 to 50 (``tests/test_taylor.py``).
    """
    r = validation.real_array("b_over_lambda", b_over_lambda, 0.0)
    p = validation.real_array("P", P, 0.0, low_open=True)
    validation.choice("frame", frame, FRAMES)
    r, p = np.broadcast_arrays(r, p)
    beta = 2.0 * np.pi * r
    av = _wave_averages(np.where(beta == 0.0, 1.0, beta))  # B = 0 is set to its limit below
    p_inertial = p if frame == "inertial" else p / np.sqrt(av.L)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = _solve_inertial(av, p_inertial)
    n = np.where(beta == 0.0, 0.0, n)  # the limit B -> 0 (the balance is 0 = 0 there)
    out = n if frame == "inertial" else n / av.L
    return out[()] if out.ndim == 0 else out


# ---------------------------------------------------------------------------------------------
# From physical parameters
# ---------------------------------------------------------------------------------------------
def reynolds_number(radius, speed, *, viscosity=1.0e-3, fluid_density=1.0e3):
    """Taylor's Reynolds number R = 2 a rho_f speed / mu (Sect. 2.2); SI inputs.

    With ``speed`` = U this is R1, with ``speed`` = u (wave speed along the body) it is R2.
    """
    a = validation.real_array("radius", radius, 0.0, low_open=True)
    v = validation.real_array("speed", speed, 0.0, low_open=True)
    mu = validation.real("viscosity", viscosity, 0.0, low_open=True)
    rho = validation.real("fluid_density", fluid_density, 0.0, low_open=True)
    out = 2.0 * a * rho * v / mu
    return out[()] if np.ndim(out) == 0 else out


def reynolds_parameter(radius, speed, *, viscosity=1.0e-3, fluid_density=1.0e3,
                       normal_coefficient=1.0):
    """The swimming-diagram parameter P = C_N R^(1/2) (Fig. 2) from physical values (SI)."""
    cn = validation.real("normal_coefficient", normal_coefficient, 0.0, low_open=True)
    return cn * np.sqrt(reynolds_number(radius, speed, viscosity=viscosity,
                                        fluid_density=fluid_density))


@dataclass(frozen=True)
class TaylorPrediction:
    """Taylor's steady swimming of a body of length l carrying one sine wavelength (SI)."""

    amplitude: float  #: B, m
    length: float  #: l, m (arc length of one wavelength)
    wavelength: float  #: lambda, m
    b_over_lambda: float
    wave_speed: float  #: u, m/s, along the body
    reynolds: float  #: R2 = 2 a rho_f u / mu
    P: float  #: C_N R2^(1/2)
    n_body: float  #: n' = V/u
    speed: float  #: V, m/s (negative: backward)


def predict(amplitude, length, radius, wave_speed, *, viscosity=1.0e-3, fluid_density=1.0e3,
            normal_coefficient=1.0):
    """Taylor's prediction for a swimmer of given size, amplitude and wave speed (all SI).

    Parameters
    ----------
    amplitude : float
        B, m, 0 <= B < l/4.
    length : float
        l, m: the body length, equal to the arc length of one wavelength (Sect. 2.2).
    radius : float
        Drag radius a, m.
    wave_speed : float
        u, m/s: speed of the wave along the body (one body length per period).
    viscosity, fluid_density, normal_coefficient
        mu (Pa s), rho_f (kg/m^3), C_N.

    Returns
    -------
    TaylorPrediction
        Including the swimming speed V in m/s. The base case of Sect. 4 (l = 0.2 m,
        a = 0.01 m, u = 0.4 m/s, water) has R2 = 8000.
    """
    bl = float(b_over_lambda_from_amplitude(amplitude, length))
    R2 = float(reynolds_number(radius, wave_speed, viscosity=viscosity, fluid_density=fluid_density))
    P = float(normal_coefficient) * np.sqrt(R2)
    n_body = float(swimming_speed(bl, P, frame="body"))
    lam = float(length) / float(arclength_ratio(bl))
    return TaylorPrediction(float(amplitude), float(length), lam, bl, float(wave_speed), R2, P,
                            n_body, n_body * float(wave_speed))


# ---------------------------------------------------------------------------------------------
# Rate of working and the least-work curves (dashed lines of Fig. 2)
# ---------------------------------------------------------------------------------------------
def _dimensionless_power(av, P, n):
    """Rate of working on the fluid per unit arc length, in units rho_f a U^3 C_N / P.

    Power density F_N v_n + F_T v_t with v_n = U w sin phi, v_t = U (l/lambda - w cos phi):
    P w^3 <s^3 g> + 4 w^(5/2) <s^(5/2) g> + 5.4 w^(1/2) <s^(1/2) g (L - w c)^2>, divided by L.
    """
    w = (1.0 - n)[..., None]
    x, wts = av.x, av.weights
    g = np.sqrt(1.0 + x**2)
    s, c = x / g, 1.0 / g
    L = av.L[..., None]
    integrand = (P[..., None] * w**3 * s**3 * g + 4.0 * w**2.5 * s**2.5 * g
                 + 2.0 * TANGENTIAL_COEFFICIENT * np.sqrt(w) * np.sqrt(s) * g * (L - w * c) ** 2)
    return np.sum(wts * integrand, axis=-1) / av.L


def rate_of_working(b_over_lambda, P, frame="inertial"):
    """Rate of working on the fluid per unit body length, in units of rho_f a C_N V^3.

    Parameters
    ----------
    b_over_lambda, P, frame
        As in :func:`swimming_speed`.

    Returns
    -------
    float or ndarray
        (mean over one wavelength of F_N v_n + F_T v_t) / (rho_f a C_N V^3), where V is the
        swimming speed that the balance gives. This is the work the body does on the fluid,
        per unit length and time, at swimming speed V; it is what the least-work curves
        minimise at fixed V. ``inf`` where V <= 0.
    """
    r = validation.real_array("b_over_lambda", b_over_lambda, 0.0, low_open=True)
    p = validation.real_array("P", P, 0.0, low_open=True)
    validation.choice("frame", frame, FRAMES)
    r, p = np.broadcast_arrays(r, p)
    av = _wave_averages(2.0 * np.pi * r)
    p1 = p if frame == "inertial" else p / np.sqrt(av.L)
    n = _solve_inertial(av, p1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(n > 0, _dimensionless_power(av, p1, n) / (p1 * n**3), np.inf)
    return out[()] if out.ndim == 0 else out


@dataclass(frozen=True)
class LeastWork:
    """Points of least rate of working at fixed swimming speed (the dashed curves of Fig. 2).

    Each entry belongs to one value of ``K = C_N^2 R_V``, R_V = 2 a rho_f V / mu the Reynolds
    number of the swimming speed itself.
    """

    K: np.ndarray  #: C_N^2 R_V
    b_over_lambda: np.ndarray  #: B/lambda of least work at that speed
    n: np.ndarray  #: V/U there (left panel)
    n_body: np.ndarray  #: V/u there (right panel)
    P_inertial: np.ndarray  #: C_N R1^(1/2) of the curve through that point
    P_body: np.ndarray  #: C_N R2^(1/2) of the curve through that point
    power: np.ndarray  #: the least rate of working, units rho_f a C_N V^3 per unit length


def _n_at_fixed_speed(av, K):
    """n on the curve of fixed V: solve the balance with P = sqrt(K/n) for n in (0, 1).

    At fixed V (fixed R_V), R1 = R_V / n, so P = C_N sqrt(R1) = sqrt(K/n); the balance is
    then decreasing in n from +inf (n -> 0+) to -5.4 (D + A4) < 0 at n = 1. Bisection in
    log-odds of n, vectorised.
    """
    k = 2.0 * TANGENTIAL_COEFFICIENT

    def F(n):
        w = 1.0 - n
        return np.sqrt(K / n) * w**1.5 * av.A1 + 4.0 * w * av.A2 - k * (av.D + n * av.A4)

    lo = np.full(np.shape(av.L), -60.0)  # logit(n)
    hi = np.full(np.shape(av.L), 60.0)
    for _ in range(120):
        mid = 0.5 * (lo + hi)
        positive = F(special.expit(mid)) > 0
        lo = np.where(positive, mid, lo)
        hi = np.where(positive, hi, mid)
    return special.expit(0.5 * (lo + hi))


def least_work_curve(K=None, b_over_lambda_range=(1e-3, 10.0), per="length"):
    """The least-work curves of Fig. 2 (dashed): least rate of working at fixed speed.

    Definition. Fix the body (radius a), the fluid (rho_f, mu) and the forward speed V, and
    let the wave vary: its shape B/lambda and its speed (U or u). The force balance (13)
    determines, for each B/lambda, the wave speed that gives this V, and hence the rate of
    working on the fluid per unit body length, mean of F_N v_n + F_T v_t. The least-work wave
    is the B/lambda that minimises it. Because V is fixed, the rate is measured in units
    rho_f a C_N V^3 and the only parameter left is K = C_N^2 R_V, R_V = 2 a rho_f V / mu. As
    K varies, the minimisers trace one curve in each panel of Fig. 2: (B/lambda, n) on the
    left and (B/lambda, n') on the right -- the *same* physical waves, since R_V does not
    depend on the frame. (Per unit length or per wavelength differ by l/lambda, which varies
    along the family; per unit length is the choice for a body of given length.)

    Parameters
    ----------
    K : array_like, optional
        Values of C_N^2 R_V > 0 (default: 60 values log-spaced over 1e-2 .. 1e8).
    b_over_lambda_range : (float, float)
        Search interval for the minimiser (default 1e-3 .. 10).
    per : {"length", "wavelength"}
        Normalise the rate of working per unit body length (default) or per wavelength
        lambda (the per-length rate times l/lambda): the paper does not say which; the
        notebook shows how much the choice moves the curve.

    Returns
    -------
    LeastWork
        ``power`` in units of rho_f a C_N V^3, per unit body length or (``per="wavelength"``)
        per unit length of lambda.
    """
    if K is None:
        K = np.logspace(-2, 8, 61)
    K = validation.real_array("K", K, 0.0, low_open=True)
    lo = validation.real("b_over_lambda_range[0]", b_over_lambda_range[0], 0.0, low_open=True)
    hi = validation.real("b_over_lambda_range[1]", b_over_lambda_range[1], lo, low_open=True)
    validation.choice("per", per, ("length", "wavelength"))

    def cost(log_r, k):
        av = _wave_averages(np.array([2.0 * np.pi * np.exp(log_r)]))
        n = _n_at_fixed_speed(av, k)
        P = np.sqrt(k / n)
        per_length = _dimensionless_power(av, P, n)[0] / (P[0] * n[0] ** 3)
        return float(per_length * (av.L[0] if per == "wavelength" else 1.0))

    out = {name: [] for name in ("r", "n", "nb", "p1", "p2", "power")}
    grid = np.linspace(np.log(lo), np.log(hi), 41)
    for k in np.atleast_1d(K):
        costs = [cost(g, k) for g in grid]
        i = int(np.argmin(costs))
        if i in (0, len(grid) - 1):  # minimum on the edge of the search interval: not interior
            for key in out:
                out[key].append(np.nan)
            continue
        res = optimize.minimize_scalar(cost, bracket=(grid[i - 1], grid[i], grid[i + 1]),
                                       args=(k,), tol=1e-10)
        r = float(np.exp(res.x))
        av = _wave_averages(np.array([2.0 * np.pi * r]))
        n = float(_n_at_fixed_speed(av, k)[0])
        L = float(av.L[0])
        out["r"].append(r)
        out["n"].append(n)
        out["nb"].append(n / L)
        out["p1"].append(np.sqrt(k / n))
        out["p2"].append(np.sqrt(k / n) * np.sqrt(L))
        out["power"].append(float(res.fun))
    arr = {key: np.array(v) for key, v in out.items()}
    return LeastWork(np.atleast_1d(K), arr["r"], arr["n"], arr["nb"], arr["p1"], arr["p2"],
                     arr["power"])

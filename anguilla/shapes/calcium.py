"""Links, muscles and calcium-driven preferred curvature (Sects. 3.1-3.2, eqs. 38-48).

Joint geometry (Fig. 5, eqs. 38-41). Two links of length h meet at a joint with angle
psi = phi_{i+1} - phi_i. Each carries arms of length w normal to it at its midpoint; the right and
left spring-dashpot-actuators join the arm tips. With l' = sqrt(w^2 + h^2/4) and
beta = arctan(h / (2 w)), their relative extensions and moment arms are

    eps_R = cos(psi/2) - 1 - (2w/h) sin(psi/2),   eps_L = cos(psi/2) - 1 + (2w/h) sin(psi/2),
    L_R = w cos(psi/2) + (h/2) sin(psi/2),        L_L = w cos(psi/2) - (h/2) sin(psi/2),

and the contractile forces G = f + nu eps + gamma eps_t (38) give the joint torque
M = -(G_R L_R - G_L L_L), whose leading order in psi is (41):
M = (f_L - f_R) w + [2 nu w^2 - (f_L + f_R) h^2/4] psi/h + 2 gamma w^2 psi_t/h. For
|psi| > pi - 2 beta the two elements lie on the same side of the joint (Fig. 5d) and the
active forces collapse it; :func:`joint_torque` flags that regime.

Activation cascade (44)-(46) with the paper's constants, read in ms (see CASCADE): motoneuron
spikes u(t) (unit impulses)
drive beta'' + c1 beta' + c2 beta = c3 u, eta'' + c4 eta' + c5 eta = c6 beta, and the muscle
activation is A = (a0 + eta^2)/(1 + eta^2) (rho = 1). The cascade is linear, so eta is the sum of
impulse responses g(t - t_k), given here in closed form (four real exponentials); for a periodic
burst train the periodic steady state sums each exponential's geometric series exactly.

Preferred curvature (48): kappa = 4 alpha^2 F (A_R - A_L) / (pi E b), with F the maximal force
density and E = 8 alpha^3 nu / pi; the left side's bursts lag the right side's by half a period.
SI units throughout.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from anguilla.shapes import intrinsic
from anguilla.common import validation

#: (c1, c2, c3, c4, c5, c6) of (44)-(45) and a0 of (46), Sect. 3.2, in the paper's code units:
#: time in *milliseconds* (see MS_PER_S). Read in seconds, the slow roots (-0.034, -0.075) would
#: make the activation integrate over some 30 s; in ms they make it "peak and collapse within
#: 40-50% of the burst period of 0.5-1 s", as the text says. Spikes are unit impulses in ms.
CASCADE = (6.0, 0.2, 0.5, 20.0, 1.5, 5.0)
A0 = 0.0
MS_PER_S = 1000.0


# ---------------------------------------------------------------------------------------------
# joint geometry and torque (38)-(42)
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class JointTorque:
    """The exact torque of the link/muscle model at one or more joints (N m)."""

    torque: np.ndarray  #: M = -(G_R L_R - G_L L_L)
    leading_order: np.ndarray  #: eq. (41)
    collapsed: np.ndarray  #: |psi| > pi - 2 beta (Fig. 5d)
    extension_right: np.ndarray
    extension_left: np.ndarray
    arm_right: np.ndarray
    arm_left: np.ndarray


def extensions(psi, h, w):
    """Relative extensions (eps_R, eps_L) of the right and left elements, eq. (39)."""
    psi = np.asarray(psi, float)
    c, s = np.cos(psi / 2), np.sin(psi / 2)
    return c - 1 - (2 * w / h) * s, c - 1 + (2 * w / h) * s


def moment_arms(psi, h, w):
    """Moment arms (L_R, L_L) of the right and left elements about the joint, eq. (40)."""
    psi = np.asarray(psi, float)
    c, s = np.cos(psi / 2), np.sin(psi / 2)
    return w * c + (h / 2) * s, w * c - (h / 2) * s


def joint_torque(psi, psi_t, f_right, f_left, *, h, w, nu, gamma=0.0):
    """The joint torque of the link/muscle model, exact and to leading order (38)-(41).

    Parameters
    ----------
    psi, psi_t : array_like
        Joint angle phi_{i+1} - phi_i (rad) and its rate (rad/s).
    f_right, f_left : array_like
        Active contractile forces of the right and left actuators (N).
    h, w : float
        Link length and muscle arm (m).
    nu, gamma : float
        Spring constant (N) and damping coefficient (N s) of each element (per unit relative
        extension).
    """
    h = validation.real("h", h, 0.0, low_open=True)
    w = validation.real("w", w, 0.0, low_open=True)
    nu = validation.real("nu", nu, 0.0)
    gamma = validation.real("gamma", gamma, 0.0)
    psi = validation.real_array("psi", psi, -np.pi, np.pi)
    psi_t = validation.real_array("psi_t", psi_t)
    fR = validation.real_array("f_right", f_right, 0.0)
    fL = validation.real_array("f_left", f_left, 0.0)
    eR, eL = extensions(psi, h, w)
    c, s = np.cos(psi / 2), np.sin(psi / 2)
    # d eps / dt = d eps / d psi * psi_t
    eR_t = (-0.5 * s - (w / h) * c) * psi_t
    eL_t = (-0.5 * s + (w / h) * c) * psi_t
    LR, LL = moment_arms(psi, h, w)
    GR = fR + nu * eR + gamma * eR_t
    GL = fL + nu * eL + gamma * eL_t
    torque = -(GR * LR - GL * LL)
    lead = (fL - fR) * w + (2 * nu * w**2 - (fL + fR) * h**2 / 4) * psi / h + 2 * gamma * w**2 * psi_t / h
    beta = np.arctan(h / (2 * w))
    return JointTorque(torque, lead, np.abs(psi) > np.pi - 2 * beta, eR, eL, LR, LL)


def joint_geometry(psi, h, w):
    """Points of the link/muscle joint of Fig. 5 at joint angle psi (rad), for drawing (m).

    The joint is at the origin and the two links of length h make angles -psi/2 and +psi/2 with
    the x-axis. Each carries at its midpoint arms of length w along its normal +-n; the element
    "R" joins the +n tips, so that for psi > 0 (counter-clockwise bending) it is the inner,
    shortening one, as the extensions (39) say (a positive kappa needs f_R > f_L in (42)).
    Returns a dict of (2,) or (2, 2) arrays: ``joint``, ``link1`` and ``link2`` (end points), ``arm1_R``, ``arm1_L``, ``arm2_R``,
    ``arm2_L`` (midpoint to tip) and the elements ``element_R``, ``element_L`` (tip to tip).
    Their lengths are h (1 + eps_R), h (1 + eps_L) (39), and their distances from the joint the
    moment arms (40); past psi = pi - 2 beta the outer element passes to the other side of the
    joint (Fig. 5d). If w > h/2 the inner tips meet first, at psi = 2 beta (eps = -1): beyond it
    the model has no meaning.
    """
    psi = validation.real("psi", psi, -np.pi, np.pi)
    h = validation.real("h", h, 0.0, low_open=True)
    w = validation.real("w", w, 0.0, low_open=True)
    c, s = np.cos(psi / 2), np.sin(psi / 2)
    t1, t2 = np.array([c, -s]), np.array([c, s])
    n1, n2 = np.array([s, c]), np.array([-s, c])
    m1, m2 = -0.5 * h * t1, 0.5 * h * t2
    o = np.zeros(2)
    return {
        "joint": o,
        "link1": np.array([-h * t1, o]),
        "link2": np.array([o, h * t2]),
        "arm1_R": np.array([m1, m1 + w * n1]), "arm2_R": np.array([m2, m2 + w * n2]),
        "arm1_L": np.array([m1, m1 - w * n1]), "arm2_L": np.array([m2, m2 - w * n2]),
        "element_R": np.array([m1 + w * n1, m2 + w * n2]),
        "element_L": np.array([m1 - w * n1, m2 - w * n2]),
    }


def rod_parameters(f_right, f_left, *, h, w, nu, gamma=0.0):
    """EI, kappa and delta of the rod that the link model is, eq. (42) (softening included)."""
    fR = validation.real_array("f_right", f_right, 0.0)
    fL = validation.real_array("f_left", f_left, 0.0)
    EI = 2 * nu * w**2 - (h**2 / 4) * (fR + fL)
    kappa = 4 * (fR - fL) * w / (8 * nu * w**2 - (fR + fL) * h**2)
    return EI, kappa, 2 * gamma * w**2


def area_scaled_parameters(f_right_density, f_left_density, *, muscle_arm, height, width,
                           stiffness_density, h=0.0):
    """(42) with the area scaling (43): EI (N m^2) and kappa (1/m) of a joint, softening included.

    (43): w = alpha b, f_{R,L} = alpha a b fbar_{R,L}, nu = alpha a b nubar, with the force and
    stiffness densities fbar (N/m^2; fbar = A Fbar by (47)) and nubar (N/m^2). As h -> 0 this tends
    to the continuum limits (48), EI = 2 alpha^3 nubar a b^3 and kappa = (fbar_R - fbar_L) /
    (2 alpha nubar b); with I = pi a b^3 / 4, E = 8 alpha^3 nubar / pi. (The damping of (43) does
    not balance dimensionally and is read as in anguilla.rod.body.)

    Parameters
    ----------
    f_right_density, f_left_density : array_like
        fbar_R, fbar_L, N/m^2 (>= 0).
    muscle_arm : float
        alpha in (0, 1].
    height, width : float
        The semi-axes a and b of the section, m.
    stiffness_density : float
        nubar, N/m^2.
    h : float
        Link length, m (0: the continuum limit (48)).
    """
    fR = validation.real_array("f_right_density", f_right_density, 0.0)
    fL = validation.real_array("f_left_density", f_left_density, 0.0)
    alpha = validation.real("muscle_arm", muscle_arm, 0.0, 1.0, low_open=True)
    a = validation.real("height", height, 0.0, low_open=True)
    b = validation.real("width", width, 0.0, low_open=True)
    nubar = validation.real("stiffness_density", stiffness_density, 0.0, low_open=True)
    h = validation.real("h", h, 0.0)
    scale = alpha * a * b
    if h == 0.0:
        kappa = (fR - fL) / (2 * alpha * nubar * b)
        return np.full(np.shape(kappa), 2 * alpha**3 * nubar * a * b**3), kappa
    EI, kappa, _ = rod_parameters(scale * fR, scale * fL, h=h, w=alpha * b, nu=scale * nubar)
    return EI, kappa


# ---------------------------------------------------------------------------------------------
# the activation cascade (44)-(46)
# ---------------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=16)
def _roots(constants=CASCADE):
    # cached: a calcium-driven swim evaluates the cascade at every time step (240 000 calls for
    # notebook 3's swim), and the roots of its constant polynomials were most of that time
    c1, c2, c3, c4, c5, c6 = constants
    r = np.concatenate([np.roots([1.0, c1, c2]), np.roots([1.0, c4, c5])])
    if np.any(np.abs(np.imag(r)) > 0) or len(set(np.round(r.real, 12))) < 4:
        raise ValueError("the cascade constants must give four distinct real roots")
    r = r.real
    # partial fractions of c3 c6 / prod(s - r_j)
    weights = np.array([c3 * c6 / np.prod([rj - ri for ri in r if ri != rj]) for rj in r])
    r.flags.writeable = False  # shared by every caller through the cache
    weights.flags.writeable = False
    return r, weights


def impulse_response(t, constants=CASCADE):
    """eta(t) after one unit motoneuron impulse at t = 0 (zero before), and d eta/dt (1/s).

    ``t`` in seconds; the cascade runs in ms (see :data:`CASCADE`).
    """
    tau = np.asarray(t, float) * MS_PER_S
    r, a = _roots(tuple(constants))
    e = np.exp(np.multiply.outer(np.maximum(tau, 0.0), r))
    on = (tau >= 0)[..., None]
    return (np.sum(np.where(on, a * e, 0.0), -1),
            MS_PER_S * np.sum(np.where(on, a * r * e, 0.0), -1))


def burst_times(burst_frequency, duty_cycle, spike_rate):
    """Spike times within one period [0, 1/f): a burst of duration duty/f at the given rate (1/s)."""
    f = validation.real("burst_frequency", burst_frequency, 0.0, low_open=True)
    d = validation.real("duty_cycle", duty_cycle, 0.0, 1.0, low_open=True)
    rate = validation.real("spike_rate", spike_rate, 0.0, low_open=True)
    n = max(1, int(round(rate * d / f)))
    return (np.arange(n) + 0.5) * (d / f) / n


def periodic_eta(t, spikes, period, constants=CASCADE):
    """Periodic steady state of eta for spikes repeating with ``period``: (eta, d eta/dt).

    Each exponential term a_j e^{r_j tau} summed over all past periods is
    a_j e^{r_j tau} / (1 - e^{r_j T}) for tau in [0, T), with tau the time since the spike modulo T.
    """
    r, a = _roots(tuple(constants))
    t = np.asarray(t, float)
    T = period * MS_PER_S
    weight = a / (1.0 - np.exp(r * T))
    # every spike at once: tau has shape t.shape + (spikes,), the exponentials one axis more
    tau = np.mod(t[..., None] - np.asarray(spikes, float), period) * MS_PER_S
    e = weight * np.exp(tau[..., None] * r)
    return np.sum(e, axis=(-2, -1)), MS_PER_S * np.sum(e * r, axis=(-2, -1))


def activation_level(eta, a0=A0):
    """Muscle activation A = (a0 + eta^2) / (1 + eta^2), eq. (46) with rho = 1."""
    eta = np.asarray(eta, float)
    return (a0 + eta**2) / (1 + eta**2)


# ---------------------------------------------------------------------------------------------
# calcium-driven preferred curvature, usable by anguilla.simulate
# ---------------------------------------------------------------------------------------------
class MuscleActivation:
    """Preferred curvature (48) from travelling motoneuron bursts (Sect. 3.2); kappa(s, t) in 1/m.

    Bursts at ``burst_frequency`` travel head -> tail at u = f l / wavelengths; the right side's
    activity at s is the periodic steady state of the cascade driven by spikes at times
    t_k + s/u, the left side's half a period later. kappa = gain * (A_R - A_L) / b(s), with
    gain = 4 alpha^2 F / (pi E) (m): pass it directly, or ``amplitude`` to choose the gain whose
    intrinsic shape (anguilla.shapes.intrinsic) has lateral half-amplitude B, as Fig. 7 scales it.

    Parameters
    ----------
    length : float
        Body length l, m.
    spike_rate, duty_cycle, burst_frequency : float
        Spikes per second within a burst, the burst's fraction of the period, bursts per second.
    gain : float, optional
        4 alpha^2 F / (pi E), m (with b in m this gives kappa in 1/m).
    amplitude : float, optional
        Instead of ``gain``: B (m), the lateral half-amplitude of the intrinsic shape of
        kappa(s, 0) along one wavelength of the body.
    width : callable or float
        b(s), m (default 0.01: a uniform 1 cm rod).
    asymmetry : float
        Left-side activity scaled by (1 - asymmetry), for turning (0: symmetric).
    wavelengths : float
        Wavelengths of activity per body length (1 in the paper).
    """

    def __init__(self, length=0.2, *, spike_rate=20.0, duty_cycle=0.4, burst_frequency=2.0,
                 gain=None, amplitude=None, width=0.01, asymmetry=0.0, wavelengths=1.0):
        self.length = validation.real("length", length, 0.0, low_open=True)
        self.frequency = validation.real("burst_frequency", burst_frequency, 0.0, low_open=True)
        self.wavelengths = validation.real("wavelengths", wavelengths, 0.0, 100.0, low_open=True)
        self.asymmetry = validation.real("asymmetry", asymmetry, -1.0, 1.0)
        self.spikes = burst_times(burst_frequency, duty_cycle, spike_rate)
        self.period = 1.0 / self.frequency
        self.wave_speed = self.frequency * self.length / self.wavelengths
        self._width = width
        if (gain is None) == (amplitude is None):
            raise ValueError("give exactly one of gain (m) and amplitude (m)")
        if gain is not None:
            self.gain = validation.real("gain", gain, 0.0, low_open=True)
        else:
            self.gain = self._gain_for_amplitude(validation.real(
                "amplitude", amplitude, 0.0, self.length / self.wavelengths / 4, low_open=True,
                high_open=True))

    def _gain_for_amplitude(self, B):
        """The gain whose intrinsic shape at t = 0 has lateral half-amplitude B (m)."""
        lw = self.length / self.wavelengths
        xi = np.linspace(0.0, lw, 8001)
        base = self._raw(xi, np.zeros_like(xi))[0] / self._b(xi)  # kappa / gain over one period

        def half_amplitude(g):
            return intrinsic.shape_from_curvature(g * base, lw, points=xi.size).amplitude

        # start from the small-amplitude estimate (y0'' = kappa: peak curvature B (2 pi / l)^2)
        # and grow the gain until the shape is wide enough; B(gain) rises until the shape curls
        lo, a_lo = 0.0, 0.0
        hi = B * (2 * np.pi / lw) ** 2 / max(float(np.max(np.abs(base))), 1e-300)
        a_hi = half_amplitude(hi)
        while a_hi < B:
            if a_hi <= a_lo:
                raise ValueError(f"amplitude = {B!r} is out of range for this activation: allowed "
                                 f"(0, {a_lo:.4g}) m (larger gains curl the shape over itself)")
            lo, a_lo = hi, a_hi
            hi *= 1.25
            a_hi = half_amplitude(hi)
        return optimize.brentq(lambda g: half_amplitude(g) - B, lo, hi, xtol=1e-14 * hi, rtol=1e-12)

    def _b(self, s):
        w = self._width
        return np.broadcast_to(w(s) if callable(w) else w, np.shape(s)).astype(float)

    def _raw(self, s, t):
        """(A_R - A_L) and its rate at arc lengths s and times t (broadcast)."""
        s, t = np.broadcast_arrays(np.asarray(s, float), np.asarray(t, float))
        shift = s / self.wave_speed
        etaR, etaR_t = periodic_eta(t - shift, self.spikes, self.period)
        etaL, etaL_t = periodic_eta(t - shift - 0.5 * self.period, self.spikes, self.period)
        AR, AL = activation_level(etaR), activation_level(etaL) * (1 - self.asymmetry)
        dA = lambda eta, eta_t: 2 * eta * eta_t / (1 + eta**2) ** 2  # noqa: E731 (a0 = 0)
        return AR - AL, dA(etaR, etaR_t) - dA(etaL, etaL_t) * (1 - self.asymmetry)

    def __call__(self, s, t):
        diff, _ = self._raw(s, t)
        return self.gain * diff / self._b(s)

    def rate(self, s, t):
        _, rate = self._raw(s, t)
        return self.gain * rate / self._b(s)

    def prepare(self, s):
        s = np.asarray(s, float)
        b = self._b(s)

        def evaluate(t):
            diff, rate = self._raw(s, t)
            return self.gain * diff / b, self.gain * rate / b

        return evaluate

    def spike_positions(self):
        """Where the spikes of one period sit in the wave variable xi = s - u t, m: (right, left).

        The activity at (s, t) is driven by the spikes at times t - s/u, so a spike at t_k of the
        head's burst train sits at xi = -u t_k (mod one wavelength); the left side's half a
        period later. This is the motoneuron panel of Fig. 6.
        """
        lw = self.length / self.wavelengths
        right = np.mod(-self.wave_speed * self.spikes, lw)
        return np.sort(right), np.sort(np.mod(right + 0.5 * lw, lw))

    def curvature_lag(self, points=4000):
        """How far the curvature's maximum lags the midpoint of the right side's burst (s).

        Measured at the head over one period; a positive lag means the curvature peaks after
        mid-burst (Sect. 3.2: "curvature maxima slightly lag burst midpoints").
        """
        t = np.arange(points) * self.period / points
        kappa = self(np.zeros_like(t), t)
        mid = 0.5 * (self.spikes[0] + self.spikes[-1])
        return float(np.mod(t[int(np.argmax(kappa))] - mid + 0.5 * self.period, self.period)
                     - 0.5 * self.period)


def softening_fraction(kappa, width, link_length, muscle_arm=1.0):
    """The relative loss of bending stiffness to co-activation, h^2 |kappa| / (4 alpha b) (-).

    From (42) with (43), (47) and non-overlapping left/right activity (58), f_R + f_L =
    |f_R - f_L|: EI -> EI (1 - h^2 |kappa| / (4 alpha b)); in the paper's notation
    E -> E - h^2 |kappa_sin| / (4 alpha b^2) with kappa_sin = E b kappa (59). The fraction does
    not depend on E at a given curvature; at a given activation (kappa_sin fixed) it falls as 1/E.

    Parameters
    ----------
    kappa : array_like
        Preferred curvature, 1/m.
    width : array_like
        b, the width semi-axis, m.
    link_length : float
        h = l / N, m.
    muscle_arm : float
        alpha in (0, 1], w = alpha b (43).
    """
    kappa = validation.real_array("kappa", kappa)
    b = validation.real_array("width", width, 0.0, low_open=True)
    h = validation.real("link_length", link_length, 0.0, low_open=True)
    alpha = validation.real("muscle_arm", muscle_arm, 0.0, 1.0, low_open=True)
    return h**2 * np.abs(kappa) / (4.0 * alpha * b)

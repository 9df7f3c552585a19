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

from dataclasses import dataclass

import numpy as np

from anguilla import validation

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


def rod_parameters(f_right, f_left, *, h, w, nu, gamma=0.0):
    """EI, kappa and delta of the rod that the link model is, eq. (42) (softening included)."""
    fR = validation.real_array("f_right", f_right, 0.0)
    fL = validation.real_array("f_left", f_left, 0.0)
    EI = 2 * nu * w**2 - (h**2 / 4) * (fR + fL)
    kappa = 4 * (fR - fL) * w / (8 * nu * w**2 - (fR + fL) * h**2)
    return EI, kappa, 2 * gamma * w**2


# ---------------------------------------------------------------------------------------------
# the activation cascade (44)-(46)
# ---------------------------------------------------------------------------------------------
def _roots(constants=CASCADE):
    c1, c2, c3, c4, c5, c6 = constants
    r = np.concatenate([np.roots([1.0, c1, c2]), np.roots([1.0, c4, c5])])
    if np.any(np.abs(np.imag(r)) > 0) or len(set(np.round(r.real, 12))) < 4:
        raise ValueError("the cascade constants must give four distinct real roots")
    r = r.real
    # partial fractions of c3 c6 / prod(s - r_j)
    weights = np.array([c3 * c6 / np.prod([rj - ri for ri in r if ri != rj]) for rj in r])
    return r, weights


def impulse_response(t, constants=CASCADE):
    """eta(t) after one unit motoneuron impulse at t = 0 (zero before), and d eta/dt (1/s).

    ``t`` in seconds; the cascade runs in ms (see :data:`CASCADE`).
    """
    tau = np.asarray(t, float) * MS_PER_S
    r, a = _roots(constants)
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
    r, a = _roots(constants)
    t = np.asarray(t, float)
    T = period * MS_PER_S
    eta = np.zeros(t.shape)
    eta_t = np.zeros(t.shape)
    for tk in spikes:
        tau = (np.mod(t - tk, period) * MS_PER_S)[..., None]
        e = a * np.exp(r * tau) / (1.0 - np.exp(r * T))
        eta += np.sum(e, -1)
        eta_t += MS_PER_S * np.sum(e * r, -1)
    return eta, eta_t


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
    gain = 4 alpha^2 F / (pi E) (m): pass it directly, or ``amplitude`` to scale the curvature's
    peak at the head to that of the intrinsic sine of amplitude B (a convenience of ours).

    Parameters
    ----------
    length : float
        Body length l, m.
    spike_rate, duty_cycle, burst_frequency : float
        Spikes per second within a burst, the burst's fraction of the period, bursts per second.
    gain : float, optional
        4 alpha^2 F / (pi E), m (with b in m this gives kappa in 1/m).
    amplitude : float, optional
        Instead of ``gain``: B (m) of the intrinsic sine whose peak curvature the head should reach.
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
            from anguilla import activation as act

            B = validation.real("amplitude", amplitude, 0.0, self.length / self.wavelengths / 4,
                                low_open=True, high_open=True)
            target = np.max(np.abs(act.SineCurvature(B, self.length, self.wavelengths).intrinsic(
                np.linspace(0, self.length / self.wavelengths, 2001))))
            self.gain = 1.0
            t = np.linspace(0, self.period, 400, endpoint=False)
            peak = np.max(np.abs(self._raw(np.zeros(1), t)[0]))  # max |A_R - A_L| at the head
            self.gain = target * self._b(np.zeros(1))[0] / peak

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

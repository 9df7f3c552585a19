"""Muscles on the rod: a left and a right muscle at every joint, whose force difference bends it.

Beyond the paper. Its rod is driven by a preferred curvature kappa_pref (Sect. 3.3, (31)); its
Sect. 5 asks for "a proper nonlinear muscle model, with velocity and stretch dependent terms".
Here each joint j carries two muscles at the distance d_j from the neutral axis, one on each
side, each with its own strain from the rod's *actual* curvature kappa_j:

    left:  L = L_op (1 + d_j kappa_j),   right: L = L_op (1 - d_j kappa_j)

(L in units of the muscle's rest length L0, L_op its operating length; kappa > 0 bends the body
toward its right side, which then shortens: the paper's convention, in which the right muscle
makes kappa > 0, kappa ~ f_R - f_L in (42) and A_R - A_L in (48), and in which the swimmer's
left is -n, anguilla.analysis.kinematics), and their forces F (in units of P0 A_j, the isometric stress
times the muscle's cross-section) give the active moment

    M_j = sigma A_j d_j (F_right - F_left),

the moment of eq. (48) made by muscles. The rod's equations take it as EI_j kappa_pref,j with
kappa_pref = M / EI: this is the reading of (48) that keeps the paper's model as the special case
of muscles with no length or velocity dependence (:class:`IdealMuscles`, tested to round-off
against the preferred-curvature drive). The body's passive viscoelasticity stays the rod's E and
damping; taper scales the muscles with the body (A_j = area_fraction pi a_j b_j, d_j = arm b_j).

Two muscle models:

* :class:`IdealMuscles` -- force = the activation itself, no length, velocity or calcium
  dynamics: the right muscle carries the positive part of EI kappa_sine / (sigma A d), the left
  one the negative part (non-overlapping activity, as the paper's (47)).
* :class:`WilliamsMuscles` -- the lamprey muscle of :mod:`anguilla.drives.williams` (Williams 2010,
  Tytell's fit) on each side, stimulated by the prescribed motoneuron burst train of
  :class:`BurstDrive` (the paper's u(s - ct) of Sect. 3: bursts travelling head to tail, left and
  right in antiphase). Its length and velocity dependence act on the rod through the protocol's
  linearly implicit terms (anguilla.actuation: d_kappa, d_rate), since the force-velocity slope is
  a strong joint damping that an explicit treatment would not survive.

The active moment is a *moment* drive (``moment_drive = True``): the energy diagnostics
(:mod:`anguilla.analysis.energetics`) then count the active power as the muscles' own, sum_j h M_j
kappa_t,j -- force times shortening velocity summed over both sides -- with the elastic energy
1/2 EI kappa^2, instead of the preferred-curvature bookkeeping. :func:`muscle_work` gives it
muscle by muscle.

Units: SI on the rod (m, s, Pa, N m); the lamprey model's own units inside (L0, P0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from anguilla.shapes import curvature as act
from anguilla.drives import actuation, williams
from anguilla.common import choices, validation

__all__ = ["BurstDrive", "PhaseChain", "Recruitment", "IdealMuscles", "WilliamsMuscles", "Entrainment", "entrainment", "section_geometry",
           "LAMPREY_STRESS", "MARGARIA_POSITIVE_EFFICIENCY", "MARGARIA_NEGATIVE_EFFICIENCY"]

#: Pa: the isometric stress P0 of the lamprey muscle preparation the model was fitted to
#: (67 mN/mm^2; tytell/muscle test_muscle.m, see anguilla.drives.williams)
LAMPREY_STRESS = williams.P0_MN_PER_MM2 * 1.0e3

#: the efficiencies of positive and negative work of human muscle, Margaria (1968), Int. Z. angew.
#: Physiol. 25, 339-351: metabolic cost = W+ / 0.25 + |W-| / 1.2 (the proxy of :func:`muscle_work`)
MARGARIA_POSITIVE_EFFICIENCY = 0.25
MARGARIA_NEGATIVE_EFFICIENCY = -1.2

_STATE = 5  #: state variables per muscle (l_s, v_s, Ca, Caf, m)



def _check_edge(edge, duty):
    """The bursts' smoothed edges must leave them a plateau: edge <= duty / 5 reaches 99 % of full
    stimulation (0.5 (1 + tanh(duty / 2 edge))); BurstDrive(duty=0.01, edge=0.05) never passed 0.55."""
    if edge > 0.2 * duty:
        peak = 0.5 * (1.0 + np.tanh(0.5 * duty / edge))
        raise ValueError(f"edge = {edge!r} is too wide for duty = {duty!r}: the bursts would reach only {peak:.2f} of "
                         f"full stimulation; allowed up to duty / 5 = {0.2 * duty:.4g} cycles")

class BurstDrive:
    """The prescribed motoneuron burst train: bursts travelling head to tail, left and right in antiphase.

    The left muscles at s are stimulated while the phase theta = f t - s / lambda - phase (cycles)
    is within ``duty`` / 2 of an integer; the right ones half a cycle later. The paper's prescribed
    activation u(s - ct) with c = f lambda (Sect. 3) is this at fixed phase.

    Parameters
    ----------
    frequency : float
        f, Hz (> 0).
    wavelength : float
        lambda, m: the burst wave's length along the body (> 0); its speed is f lambda.
    duty : float
        The fraction of a cycle each side is stimulated, in (0, 0.5] (the two sides' bursts do
        not overlap).
    phase : float
        Cycles, added to the burst's position (default 0: the left burst at the head is centred at t = 0).
    edge : float
        Cycles: the width of the bursts' smoothed edges (default 0.005, 2.5 ms at 2 Hz), so that the
        time-stepper's second-order formulas see a smooth stimulus (an isolated muscle in
        :func:`anguilla.drives.williams.isolated` switches exactly).
    """

    def __init__(self, frequency=2.0, wavelength=0.2, duty=0.36, phase=0.0, edge=0.005):
        self.frequency = validation.real("frequency", frequency, 0.0, 50.0, low_open=True)
        self.wavelength = validation.real("wavelength", wavelength, 0.0, 1.0e3, low_open=True)
        self.duty = validation.real("duty", duty, 0.0, 0.5, low_open=True)
        self.phase = validation.real("phase", phase, -1.0e3, 1.0e3)
        self.edge = validation.real("edge", edge, 1.0e-4, 0.05)
        _check_edge(self.edge, self.duty)

    def stimulus(self, s, t):
        """The stimulus in [0, 1] of the left and right muscles at s (m) and t (s)."""
        s, t = np.asarray(s, float), np.asarray(t, float)
        theta = self.frequency * t - s / self.wavelength - self.phase
        return _burst(theta, self.duty, self.edge), _burst(theta - 0.5, self.duty, self.edge)

    def parameters(self):
        return np.array([self.frequency, self.wavelength, self.duty, self.phase, self.edge])


@njit(cache=True)
def _burst_value(theta, duty, edge):
    # distance (cycles) from the nearest burst centre, then a tanh step of width edge at duty / 2
    x = theta - np.floor(theta + 0.5)
    return 0.5 * (1.0 + np.tanh((0.5 * duty - abs(x)) / edge))


def _burst(theta, duty, edge):
    x = theta - np.floor(theta + 0.5)
    return 0.5 * (1.0 + np.tanh((0.5 * duty - np.abs(x)) / edge))


def section_geometry(core_fraction):
    """The muscles' ``area_fraction`` and ``arm`` computed from the elliptic section, not chosen.

    Each side's muscle fills its half of the ellipse (semi-axes a, b) outside a central ellipse of the
    same shape holding ``core_fraction`` of the section's area (the notochord, the spinal cord and
    whatever else is not myotomal muscle: an assumption, varied by the notebooks, since no lamprey
    measurement of the myotomes' share of the section was found). Then

    - ``area_fraction`` = (1 - c) / 2, each side's muscle over the whole section's area;
    - ``arm`` = (4 / 3 pi) (1 - c^{3/2}) / (1 - c), the centroid of the half-ring from the neutral axis
      over b: the arm through which a uniform stress acts (4 / 3 pi = 0.424 for c = 0, the half-
      ellipse's centroid; toward 2 / pi as c -> 1, a thin shell).

    Returns (area_fraction, arm) for :class:`WilliamsMuscles`; ``core_fraction`` in [0, 1).
    """
    c = validation.real("core_fraction", core_fraction, 0.0, 1.0, high_open=True)
    return 0.5 * (1.0 - c), 4.0 / (3.0 * np.pi) * (1.0 - c**1.5) / (1.0 - c)


def _muscle_geometry(body, area_fraction, arm, stress):
    """A_j (m^2), d_j (m) and sigma A_j d_j / EI_j (1/m per unit force) at the joints."""
    b = body.b_joints
    a = np.interp(body.s_joints, body.s_nodes, body.a_nodes)  # linear in s: exact for the linear taper
    area = area_fraction * np.pi * a * b
    d = arm * b
    ei = np.asarray(body.EI, float)
    return area, d, stress * area * d / ei


class _Muscles(actuation.Actuation):
    """What both muscle models share: the geometry and the moment-drive bookkeeping."""

    moment_drive = True

    def _geometry_args(self, area_fraction, arm, stress):
        self.area_fraction = validation.real("area_fraction", area_fraction, 0.0, 0.5, low_open=True)
        self.arm = validation.real("arm", arm, 0.0, 1.0, low_open=True)
        self.stress = validation.real("stress", stress, 0.0, 1.0e7, low_open=True)

    def geometry(self, body):
        """The muscles' cross-section A_j (m^2), moment arm d_j (m) and sigma A_j d_j / EI_j (1/m)."""
        return _muscle_geometry(body, self.area_fraction, self.arm, self.stress)


# --- the special case: muscles with no length or velocity dependence ---------------------------

@njit(actuation.SIGNATURE, cache=True)
def ideal_kernel(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate):
    """Right force max(0, a), left max(0, -a), a = kappa_sine / g; kappa_pref = g (F_right - F_left).

    params: [J, g_j (J), then the sine kernel's params]; g_j = sigma A_j d_j / EI_j.
    """
    nj = int(params[0])
    actuation.sine_kernel(t, state, kappa, kappa_rate, params[1 + nj:], state_rate, preferred,
                          preferred_rate, d_kappa, d_rate)
    for j in range(nj):
        g = params[1 + j]
        a = preferred[j] / g
        right = a if a > 0.0 else 0.0
        left = -a if a < 0.0 else 0.0
        preferred[j] = g * (right - left)


class IdealMuscles(_Muscles):
    """Muscles whose force is their activation (no length, velocity or calcium dynamics).

    The activation is the paper's: the right muscle at a joint carries the positive part of
    EI kappa_sine / (sigma A d), the left one the negative part, so that the active moment is
    EI kappa_sine, the paper's drive exactly (to round-off; tested). Use it to count the paper's
    model's work muscle by muscle (:func:`muscle_work`), or as the reference against which a
    muscle's length and velocity dependence is switched on.

    Parameters
    ----------
    curvature : anguilla.shapes.curvature.SineCurvature
        The paper's drive kappa_sine (31), (37).
    area_fraction : float
        Each side's muscle cross-section as a fraction of the body's, pi a b (default 0.25).
    arm : float
        The moment arm d as a fraction of the half-width b (default 0.5).
    stress : float
        The muscles' isometric stress sigma, Pa (default :data:`LAMPREY_STRESS`); with ideal
        muscles it only sets the force's units.
    """

    kernel = ideal_kernel

    def __init__(self, curvature, area_fraction=0.25, arm=0.5, stress=LAMPREY_STRESS):
        self.sine = actuation.SineActuation(curvature)
        self.curvature, self.frequency = curvature, curvature.frequency
        self._geometry_args(area_fraction, arm, stress)

    def parameters(self, body, t_start, t_stop, reach):
        g = self.geometry(body)[2]
        return np.concatenate([[len(g)], g, self.sine.parameters(body, t_start, t_stop, reach)])

    def forces(self, body, t, state, kappa, kappa_rate):
        """The left and right muscle forces (N), (n, N - 1) each, at sampled times and rod states."""
        pref, _ = self.preferred(body, t, state, kappa, kappa_rate)
        area, _, g = self.geometry(body)
        a = pref / g
        return self.stress * area * np.maximum(-a, 0.0), self.stress * area * np.maximum(a, 0.0)


# --- the lamprey muscle on both sides of every joint --------------------------------------------

#: params slots of the drive in the Williams kernel (burst train or phase chain)
_DRIVE_SLOTS = 11
_P0 = 3 + _DRIVE_SLOTS  #: where the muscle's 18 parameters start
_S0 = _P0 + 18  #: where s_j start (then g_j, then d_j)


@njit(cache=True)
def _chain_rates(state, kappa, kappa_rate, params, state_rate):
    """The phase chain's rates (PhaseChain): 2 J phases, left then right, at the start of the state."""
    nj = int(params[0])
    f, lam, edge, a, ac = params[3], params[4], params[6], params[7], params[8]
    kind, rate_input, gain, h = int(params[9]), int(params[10]), params[11], params[12]
    response = int(params[13])  # 0: the feedback is added; 1: it acts through the response -sin(theta)
    w = 2.0 * np.pi * f
    lag = 2.0 * np.pi * h / lam
    for side in range(2):
        own, other = side * nj, (1 - side) * nj
        sign = 1.0 if side == 0 else -1.0  # the left side is stretched (the right shortened) when kappa > 0
        for j in range(nj):
            th = state[own + j]
            r = w + ac * np.sin(state[other + j] - th - np.pi)
            if j > 0:
                r += a * np.sin(state[own + j - 1] - th - lag)
            if j < nj - 1:
                r += a * np.sin(state[own + j + 1] - th + lag)
            if kind != 0:
                d = params[_S0 + 2 * nj + j]
                strain = sign * d * (kappa_rate[j] if rate_input == 1 else kappa[j])
                push = gain * (strain if kind == 1 else abs(strain))
                r += push if response == 0 else -np.sin(th) * push
            state_rate[own + j] = r


@njit(cache=True)
def _williams_joint(t, j, state, kappa, kappa_rate, params, state_rate, forces):
    """Both muscles of joint j: writes their state rates; returns (F_L - F_R, d/dkappa, d/dkappa_t)."""
    nj = int(params[0])
    lop = params[1]
    chain = int(params[2]) == 1
    p = params[_P0:_P0 + 18]
    s = params[_S0 + j]
    d = params[_S0 + 2 * nj + j]
    offset = 2 * nj if chain else 0  # the chain's phases come first
    net, dk, dr = 0.0, 0.0, 0.0
    for side in range(2):
        sign = 1.0 if side == 0 else -1.0  # the right side shortens when kappa > 0 (the paper's convention)
        if chain:
            # side X bursts while its phase is in [0, duty) of a cycle
            duty, edge = params[5], params[6]
            on = _burst_value(state[side * nj + j] / (2.0 * np.pi) - 0.5 * duty, duty, edge)
        else:
            f, lam, duty, phase, edge = params[3], params[4], params[5], params[6], params[7]
            on = _burst_value(f * t - s / lam - phase - 0.5 * side, duty, edge)
        L = lop * (1.0 + sign * d * kappa[j])
        V = lop * sign * d * kappa_rate[j]
        k = offset + (2 * j + side) * _STATE
        pc, dpdv, dpdl = williams.rates(p, L, V, on, state[k:k + _STATE], state_rate[k:k + _STATE])
        forces[side] = pc
        side_sign = -1.0 if side == 0 else 1.0  # M = sigma A d (F_R - F_L)
        net += side_sign * pc
        dk += side_sign * dpdl * lop * sign * d
        dr += side_sign * dpdv * lop * sign * d
    return net, dk, dr


@njit(cache=True)
def _recruitment_rates(state, kappa, params, state_rate):
    """Recruitment (:class:`Recruitment`): the last two states, the amplitude estimate a and p = q - q0.

    Writes their rates and returns r / r_0 = (1 + e^-q0) / (1 + e^-q), the muscles' force over that at the
    initial recruitment r_0. The state is q's change p, which starts at 0 and stays exactly 0 while the gain
    is 0 (q itself would not, under the extrapolated scheme's (4 q - q) / 3): the factor is then exactly 1."""
    nj = int(params[0])
    base = _S0 + 3 * nj
    sensor, reference, gain, tau = int(params[base + 1]), params[base + 2], params[base + 3], params[base + 4]
    q0 = params[base + 5]
    n = state.shape[0]
    a, q = state[n - 2], q0 + state[n - 1]
    # |kappa| pi / 2: the rectified mean of a sinusoid is 2 / pi of its amplitude
    state_rate[n - 2] = (0.5 * np.pi * abs(kappa[sensor]) - a) / tau
    state_rate[n - 1] = gain * (1.0 - a / reference)
    return (1.0 + np.exp(-q0)) / (1.0 + np.exp(-q))


@njit(actuation.SIGNATURE, cache=True)
def williams_kernel(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate):
    """kappa_pref = g_j (P_c,right - P_c,left) of two Williams muscles per joint (module docstring).

    params: [J, L_op, drive kind (0 burst train, 1 phase chain), the drive's 10 slots, muscle (18),
    s_j (J), g_j (J), d_j (J), recruitment (1 or 0), its sensor joint, reference, gain, time constant, q0];
    state: with a phase chain, its 2 J phases (left, then right) first; then (l_s, v_s, Ca, Caf, m) of
    the left and the right muscle of each joint; with recruitment, its two states last. preferred_rate is
    written as 0: the loop does not use it, and a moment drive's energetics do not need it.
    """
    nj = int(params[0])
    if int(params[2]) == 1:
        _chain_rates(state, kappa, kappa_rate, params, state_rate)
    share = 1.0
    if int(params[_S0 + 3 * nj]) == 1:
        share = _recruitment_rates(state, kappa, params, state_rate)
    forces = np.zeros(2)
    for j in range(nj):
        g = params[_S0 + nj + j]
        if share != 1.0:
            g = g * share
        net, dk, dr = _williams_joint(t, j, state, kappa, kappa_rate, params, state_rate, forces)
        preferred[j] = g * net
        d_kappa[j] = g * dk
        d_rate[j] = g * dr
        preferred_rate[j] = 0.0


@njit(cache=True)
def _williams_forces(t, state, kappa, kappa_rate, params, left, right):
    nj = int(params[0])
    rate = np.zeros(state.shape[1])
    forces = np.zeros(2)
    for i in range(t.shape[0]):
        for j in range(nj):
            _williams_joint(t[i], j, state[i], kappa[i], kappa_rate[i], params, rate, forces)
            left[i, j] = forces[0]
            right[i, j] = forces[1]


FEEDBACK_KINDS = choices.FEEDBACK_KINDS
FEEDBACK_INPUTS = choices.FEEDBACK_INPUTS
PHASE_RESPONSES = ("additive", "sine")


class PhaseChain:
    """A central pattern generator: a chain of left and right phase oscillators, one pair per joint.

    Cohen, Holmes & Rand (1982, J. Math. Biol. 13, 345-369) reduce each segmental oscillator of the
    lamprey's cord to a phase and couple neighbours; with the coupling written with a phase offset,

        d theta_j^X / dt = 2 pi f + a sin(theta_{j-1}^X - theta_j^X - phi) + a sin(theta_{j+1}^X - theta_j^X + phi)
                           + a_c sin(theta_j^Y - theta_j^X - pi) + F_j^X          (X, Y = left, right)

    the travelling wave theta_j^X = 2 pi f t - j phi (the right side half a cycle behind) is an exact,
    stable solution for a, a_c > 0, with phi = 2 pi h / lambda set by the wavelength wanted (about one
    wave per body in lamprey). Each side bursts while its phase is within [0, duty) of a cycle, and
    the burst drives its muscles. The chain starts on that wave, so that without feedback it *is* the
    burst train of :class:`BurstDrive` (to O(dt^2): the loop's first step treats the chain's state
    at the old time, the burst train at the new one; tested).

    Proprioceptive feedback F (beyond the paper; its Sect. 1: "ultimately sensory feedback") reads the
    strain of each side's muscles, e^X = +/- d kappa_j (left/right; > 0 stretched), or its rate (lamprey
    edge cells respond mostly to the bending rate), in the two forms that Hamlet, Hoffman, Tytell &
    Fauci (2018, PLoS Comput. Biol. 14, e1006324) compare:

    * ``"directional"``: F^X = g e^X -- a stretched side is excited (g > 0) or inhibited (g < 0), and the
      other side, being shortened, the opposite;
    * ``"magnitude"``: F^X = g |e^X| -- the same on both sides.

    These are our reading of the forms as that paper's abstract states them; its equations (whether the
    feedback is multiplied by a phase-response function, its gains) were not available to us, so the
    gains here are not theirs. ``response`` says how F enters: ``"additive"`` (the default) adds it to
    the rate, as above; ``"sine"`` multiplies it by the phase response Z(theta) = -sin(theta) of a
    type-II oscillator whose burst starts at theta = 0 (input late in the cycle advances the next burst,
    input during the burst delays it; e.g. Ermentrout 1996, Neural Comput. 8, 979-1001). Only with a
    phase-dependent response can an imposed rhythm entrain the chain: an additive F does not depend on
    the phase, so it cannot lock it (directional feedback's left and right pushes even cancel in the
    chain's mean rate; magnitude feedback's shifts it, whatever the forcing's frequency;
    :func:`entrainment`).

    Parameters
    ----------
    frequency : float
        f, Hz: the chain's own frequency (> 0).
    wavelength : float
        lambda, m: the wave's length along the body (> 0).
    duty : float
        The fraction of each cycle a side bursts, in (0, 0.5].
    coupling, contralateral : float
        a and a_c, rad/s (>= 0): intersegmental and left-right coupling strengths.
    feedback : {"none", "directional", "magnitude"}
    feedback_input : {"curvature", "rate"}
        What the feedback reads: the muscles' strain, or their strain rate (1/s).
    gain : float
        g, either sign: rad/s per unit strain ("curvature") or rad per unit strain rate ("rate").
    edge : float
        Cycles: the width of the bursts' smoothed edges (see :class:`BurstDrive`).
    response : {"additive", "sine"}
        How the feedback enters the phase's rate (above).
    """

    def __init__(self, frequency=2.0, wavelength=0.2, duty=0.36, coupling=20.0, contralateral=20.0,
                 feedback="none", feedback_input="curvature", gain=0.0, edge=0.005, response="additive"):
        self.frequency = validation.real("frequency", frequency, 0.0, 50.0, low_open=True)
        self.wavelength = validation.real("wavelength", wavelength, 0.0, 1.0e3, low_open=True)
        self.duty = validation.real("duty", duty, 0.0, 0.5, low_open=True)
        self.coupling = validation.real("coupling", coupling, 0.0, 1.0e4)
        self.contralateral = validation.real("contralateral", contralateral, 0.0, 1.0e4)
        self.feedback = validation.choice("feedback", feedback, FEEDBACK_KINDS)
        self.feedback_input = validation.choice("feedback_input", feedback_input, FEEDBACK_INPUTS)
        self.gain = validation.real("gain", gain, -1.0e6, 1.0e6)
        self.edge = validation.real("edge", edge, 1.0e-4, 0.05)
        _check_edge(self.edge, self.duty)
        if self.feedback == "none" and self.gain != 0.0:
            raise ValueError(f"gain = {gain!r} would be ignored with feedback = 'none': give feedback = "
                             "'directional' or 'magnitude'")
        self.response = validation.choice("response", response, PHASE_RESPONSES)
        if self.feedback == "none" and self.feedback_input != "curvature":
            raise ValueError(f"feedback_input = {feedback_input!r} would be ignored with feedback = 'none': give "
                             "feedback = 'directional' or 'magnitude'")
        if self.feedback == "none" and self.response != "additive":
            raise ValueError(f"response = {response!r} would be ignored with feedback = 'none': give feedback = "
                             "'directional' or 'magnitude'")

    def parameters(self, body):
        return np.array([self.frequency, self.wavelength, self.duty, self.edge, self.coupling, self.contralateral,
                         FEEDBACK_KINDS.index(self.feedback), FEEDBACK_INPUTS.index(self.feedback_input),
                         self.gain, body.h, PHASE_RESPONSES.index(self.response)])

    def initial_phases(self, body):
        """On the travelling wave, placed so that the bursts are :class:`BurstDrive`'s at phase 0."""
        left = 2.0 * np.pi * (0.5 * self.duty - body.s_joints / self.wavelength)
        return np.concatenate([left, left + np.pi])


class Recruitment:
    """Feedback on how much of the muscle is recruited, holding the body's bending amplitude (beyond the paper).

    Lampreys keep their body's amplitude when the water is made viscous (Tytell et al. 2023: −4 % at 10×)
    and fish recruit more muscle fibres to swim harder; the phase feedbacks of :class:`PhaseChain` move
    the bursts' timing, not their strength. Here the share r of each muscle that is active (the same
    at every joint: recruited motor units, each fibre the same Williams muscle) is set by a slow
    integral controller on the curvature amplitude at one sensor joint:

        da/dt = (pi/2 |kappa_s| - a) / tau,        dq/dt = gain (1 - a / reference),      r = 1 / (1 + e^-q)

    (the state is q's change from its start, q - q0). a is the amplitude the sensor reads (the rectified curvature, low-passed over ``time_constant``
    tau: pi/2 times the mean of |sin| is 1), and the logistic keeps r in (0, 1) without a clamp. The
    controller starts at r_0 = ``initial`` with a = ``reference`` (on target). The muscles' forces, and so
    the active moment, are r / r_0 times those of the muscle as given (its ``stress`` is that of the
    initial recruitment, so that the whole muscle is 1 / r_0 times as strong): with r held at r_0 (gain 0)
    the run is the run without recruitment, exactly (tested). A positive gain recruits more when the amplitude
    falls below the reference; a negative one is positive feedback (r runs to 0 or 1).

    Parameters
    ----------
    reference : float
        The curvature amplitude to hold at the sensor, 1/m (> 0).
    gain : float
        1/s, either sign: how fast q moves per unit relative amplitude error (0: r stays ``initial``).
        Default 5: on the juvenile lamprey at 0.02 MPa, 2 Hz, the force settles within 0.8 % of its
        final value in 6 s from rest (within 5 % at 2/s; measured against 10 s runs).
    sensor : float
        Where the sensor is, a fraction of the body length in [0, 1] (the nearest joint).
    time_constant : float or None
        tau, s (> 0); default one period of the drive's own frequency (for a :class:`PhaseChain`, its own
        frequency: phase feedback may move the actual one).
    initial : float
        r at the start, in (0, 1) (default 0.5: half the muscle, with room to recruit more).
    """

    def __init__(self, reference, gain=5.0, sensor=0.5, time_constant=None, initial=0.5):
        self.reference = validation.real("reference", reference, 0.0, 1.0e4, low_open=True)
        self.gain = validation.real("gain", gain, -1.0e3, 1.0e3)
        self.sensor = validation.real("sensor", sensor, 0.0, 1.0)
        self.time_constant = (None if time_constant is None
                              else validation.real("time_constant", time_constant, 0.0, 1.0e3, low_open=True))
        self.initial = validation.real("initial", initial, 0.0, 1.0, low_open=True, high_open=True)

    def sensor_joint(self, body):
        """The index of the joint nearest ``sensor`` (of the N - 1 joints)."""
        return int(np.argmin(np.abs(body.s_joints - self.sensor * body.length)))

    def parameters(self, body, frequency):
        tau = 1.0 / frequency if self.time_constant is None else self.time_constant
        return np.array([1.0, self.sensor_joint(body), self.reference, self.gain, tau, self.initial_q])

    @property
    def initial_q(self):
        """q at the start: the log-odds of ``initial``."""
        return float(np.log(self.initial / (1.0 - self.initial)))

    def initial_state(self):
        return np.array([self.reference, 0.0])  # a on target; q - q0 = 0


class WilliamsMuscles(_Muscles):
    """Lamprey muscles (Williams 2010, :mod:`anguilla.drives.williams`) on both sides of every joint.

    Each starts at rest (no calcium, no deactivation, the series element slack): the rod starts
    straight and the muscles take it from there. The state (5 per muscle, 10 per joint) is
    integrated with the rod, in the compiled loop.

    Parameters
    ----------
    drive : BurstDrive or PhaseChain
        The motoneuron bursts: prescribed (open loop), or from a CPG chain (with or without feedback).
    muscle : anguilla.drives.williams.MuscleParameters
        Default :data:`anguilla.drives.williams.WILLIAMS_2010`; ``WILLIAMS_2010.but(km1=0)`` removes
        the work-dependent deactivation, ``but(alpha_minus=0, alpha_plus=0)`` the force-velocity
        dependence, ``but(lambda2=0)`` the force-length dependence.
    operating_length : float
        L_op, the muscles' length in the straight body, in units of their rest length L0
        (default the work-loop data's mean length, 2.7 / 2.94).
    area_fraction, arm, stress
        As for :class:`IdealMuscles` (stress default :data:`LAMPREY_STRESS`, the preparation's P0: the
        stress of the whole muscle, all of it recruited).
    recruitment : Recruitment or None
        Feedback on the share of the muscle recruited (default none: all of it, always).
    """

    kernel = williams_kernel

    def __init__(self, drive, muscle=williams.WILLIAMS_2010, operating_length=williams.DATA_MEAN_LENGTH,
                 area_fraction=0.25, arm=0.5, stress=LAMPREY_STRESS, recruitment=None):
        if not isinstance(drive, (BurstDrive, PhaseChain)):
            raise ValueError(f"drive = {drive!r} must be an anguilla.drives.muscles.BurstDrive or PhaseChain")
        if not isinstance(muscle, williams.MuscleParameters):
            raise ValueError(f"muscle = {muscle!r} must be an anguilla.drives.williams.MuscleParameters")
        if recruitment is not None and not isinstance(recruitment, Recruitment):
            raise ValueError(f"recruitment = {recruitment!r} must be None or an anguilla.drives.muscles.Recruitment")
        self.drive, self.muscle, self.recruitment = drive, muscle, recruitment
        self.operating_length = validation.real("operating_length", operating_length, 0.5, 1.5)
        self._geometry_args(area_fraction, arm, stress)
        self.frequency = drive.frequency
        # the rod starts at rest and straight: the open-loop curvature it starts from is zero
        self.curvature = act.SineCurvature(0.0, drive.wavelength, frequency=drive.frequency)

    @property
    def chain(self):
        return isinstance(self.drive, PhaseChain)

    def parameters(self, body, t_start, t_stop, reach):
        _, d, g = self.geometry(body)
        drive = np.zeros(_DRIVE_SLOTS)
        given = self.drive.parameters(body) if self.chain else self.drive.parameters()
        drive[:len(given)] = given
        recruit = (self.recruitment.parameters(body, self.drive.frequency) if self.recruitment is not None
                   else np.zeros(6))
        return np.concatenate([[len(g), self.operating_length, 1.0 if self.chain else 0.0], drive,
                               self.muscle.as_array(), body.s_joints, g, d, recruit]).astype(float)

    def initial_state(self, body):
        state = np.zeros((body.n_links - 1, 2, _STATE))
        state[..., 4] = 1.0  # m = 1: no deactivation
        phases = self.drive.initial_phases(body) if self.chain else np.zeros(0)
        recruit = self.recruitment.initial_state() if self.recruitment is not None else np.zeros(0)
        return np.concatenate([phases, state.ravel(), recruit])

    def state_scale(self, body, frequency):
        # phases ~ 1 rad; l_s ~ 0.05 L0, v_s ~ 0.5 L0/s, Ca and Caf ~ 1, m ~ 1; the recruitment's amplitude
        # estimate ~ its reference, q ~ 1
        phases = np.ones(2 * (body.n_links - 1) if self.chain else 0)
        recruit = np.array([self.recruitment.reference, 1.0]) if self.recruitment is not None else np.zeros(0)
        return np.concatenate([phases, np.tile([0.05, 0.5, 1.0, 1.0, 1.0], 2 * (body.n_links - 1)), recruit])

    def muscle_state(self, body, state):
        """The muscles' part of sampled states: (n, N - 1, 2, 5) = (l_s, v_s, Ca, Caf, m), left and right."""
        state = np.asarray(state, float)
        skip = 2 * (body.n_links - 1) if self.chain else 0
        stop = state.shape[-1] - (2 if self.recruitment is not None else 0)
        return state[..., skip:stop].reshape(state.shape[:-1] + (body.n_links - 1, 2, _STATE))

    def recruited(self, body, state):
        """The share r of the muscle recruited and the sensor's amplitude estimate (1/m) in sampled states,
        two arrays of shape (n,); r = 1 and no estimate (NaN) without :class:`Recruitment`."""
        state = np.atleast_2d(np.asarray(state, float))
        if self.recruitment is None:
            return np.ones(state.shape[0]), np.full(state.shape[0], np.nan)
        return 1.0 / (1.0 + np.exp(-(self.recruitment.initial_q + state[:, -1]))), state[:, -2].copy()

    def force_factor(self, body, state):
        """r / r_0 in sampled states, (n,): the muscles' force over the given muscle's (1 without recruitment)."""
        state = np.atleast_2d(np.asarray(state, float))
        if self.recruitment is None:
            return np.ones(state.shape[0])
        # the kernel's form, exactly 1 while q = q0 (r / r0 computed as such is not, for most r0)
        q0 = self.recruitment.initial_q
        return (1.0 + np.exp(-q0)) / (1.0 + np.exp(-(q0 + state[:, -1])))

    def phases(self, body, state):
        """The chain's phases in sampled states, (n, N - 1, 2) rad (left, right); only with a PhaseChain."""
        if not self.chain:
            raise ValueError("phases: the drive is a BurstDrive (prescribed bursts), which has no phases")
        nj = body.n_links - 1
        state = np.asarray(state, float)
        return np.stack([state[..., :nj], state[..., nj:2 * nj]], axis=-1)

    def check(self, body, t, state):
        """A message if the chain lost its phase locking (a run-away feedback), else None.

        Locked, neighbouring phases differ by phi = 2 pi h / lambda and the sides by pi; a departure
        of more than pi anywhere is a phase slip: the wave the muscles are driven by has broken up.
        """
        if not self.chain:
            return None
        ph = self.phases(body, state)
        lag = 2.0 * np.pi * body.h / self.drive.wavelength
        along = np.abs(ph[:, :-1, :] - ph[:, 1:, :] - lag)
        across = np.abs(ph[..., 1] - ph[..., 0] - np.pi)
        bad = np.flatnonzero(np.any(along > np.pi, axis=(1, 2)) | np.any(across > np.pi, axis=1))
        if bad.size == 0:
            return None
        i = int(bad[0])
        return (f"the CPG chain lost its phase locking near t = {t[i]:.4f} s (a phase slip of more than half a "
                f"cycle between neighbouring or opposite oscillators): feedback = {self.drive.feedback!r} with "
                f"gain = {self.drive.gain!r} is too strong for coupling = {self.drive.coupling!r} rad/s; "
                "the partial result is in .result")

    def forces(self, body, t, state, kappa, kappa_rate):
        """The left and right muscles' forces (N), (n, N - 1) each: sigma A_j P_c at the samples."""
        params = self.parameters(body, float(t[0]), float(t[-1]), float(t[-1]))
        n = len(t)
        left, right = np.zeros((n, body.n_links - 1)), np.zeros((n, body.n_links - 1))
        _williams_forces(np.ascontiguousarray(t, float), np.ascontiguousarray(state, float),
                         np.ascontiguousarray(kappa, float), np.ascontiguousarray(kappa_rate, float),
                         params, left, right)
        area = self.geometry(body)[0]
        factor = self.force_factor(body, state)[:, None]  # r / r_0 (1 without Recruitment)
        return self.stress * area * factor * left, self.stress * area * factor * right


# --- entrainment: the isolated chain under imposed bending ----------------------------------------


@njit(cache=True)
def _entrain_rates(t, th, params, amp, s, w_f, k_f, out):
    arg = w_f * t - k_f * s
    _chain_rates(th, amp * np.cos(arg), -amp * w_f * np.sin(arg), params, out)


@njit(cache=True)
def _entrain(theta, params, amp, s, w_f, k_f, dt, steps, mid):
    """RK4 on the chain's phases under the imposed bending amp_j cos(w_f t - k_f s_j); returns the phases
    at the half-way step and at the end, and the onset times (phase crossing 2 pi n) of the left
    oscillator at ``mid`` over the second half, with their count."""
    n = theta.shape[0]
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    onsets = np.empty(steps)
    count = 0
    half = steps // 2
    theta_half = theta.copy()
    for i in range(steps):
        t = i * dt
        _entrain_rates(t, theta, params, amp, s, w_f, k_f, k1)
        _entrain_rates(t + 0.5 * dt, theta + 0.5 * dt * k1, params, amp, s, w_f, k_f, k2)
        _entrain_rates(t + 0.5 * dt, theta + 0.5 * dt * k2, params, amp, s, w_f, k_f, k3)
        _entrain_rates(t + dt, theta + dt * k3, params, amp, s, w_f, k_f, k4)
        new = theta + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if i >= half:
            before, after = theta[mid] / (2.0 * np.pi), new[mid] / (2.0 * np.pi)
            if np.floor(after) > np.floor(before):
                onsets[count] = t + (np.floor(after) - before) / (after - before) * dt
                count += 1
        theta = new
        if i == half - 1:
            theta_half = theta.copy()
    return theta_half, theta, onsets, count


@dataclass(frozen=True)
class Entrainment:
    """The chain's rhythm under an imposed bending at ``forcing_frequency`` (SI; phases in cycles)."""

    forcing_frequency: float  #: Hz
    frequency: float  #: Hz: the chain's mean frequency over the second half of the run (all oscillators)
    entrained: bool  #: 1:1 -- the chain's frequency is the forcing's to within ``tolerance``
    tolerance: float  #: relative
    burst_phase: float  #: cycles in [0, 1): the left burst's onset at mid-chain after the bending's peak (nan if not entrained)


#: entrainment runs at least this many periods of the slower rhythm (half of them measured)
MIN_ENTRAINMENT_PERIODS = 20.0
#: and at most this much work (steps times joints): past it, refused with the estimated time
MAX_ENTRAINMENT_WORK = 2.0e8
#: s per step and joint of the entrainment integration (measured on this project's 2-core machine: 7e-7)
ENTRAINMENT_SECONDS_PER_STEP_JOINT = 7.0e-7


def entrainment(chain, body, forcing_frequency, amplitude, region=(0.0, 1.0), t_end=None, dt=None, tolerance=1.0e-4):
    """The isolated chain (no muscles, no fluid) driven only by its feedback from an imposed bending.

    The in-vitro experiment of McClellan & Sigvardt (1988) and Kiemel & Cohen (2001): a lamprey's
    spinal cord, its muscles removed, is bent rhythmically, and its fictive rhythm follows the bending
    over a range of frequencies. Here the bending is imposed as a curvature wave
    kappa_j(t) = amplitude cos(2 pi (f_F t - s_j / lambda)) at the joints inside ``region`` (fractions
    of the body length; zero elsewhere), with the chain's own wavelength lambda, and the chain of
    :class:`PhaseChain` reads it through its feedback (strain +/- d_j kappa_j, or its rate) exactly as
    on the swimming rod; its own compiled rates are integrated by the classical fourth-order
    Runge-Kutta method at ``dt`` (default a 200th of the shorter period) for ``t_end`` (default 100
    periods of the chain's own frequency, at least 50 of the forcing's); the frequency is measured over
    the second half.

    For directional feedback through the phase response ``response="sine"``, forced everywhere, the
    chain moves as one oscillator, and first-order averaging gives Adler's equation for its phase psi
    ahead of the forcing, psi' = 2 pi (f - f_F) - (g d A / 2) sin(psi): it locks 1:1 where
    |f_F - f| <= |g| d A / (4 pi) (g the gain, d the muscles' arm, A the amplitude), with the left
    burst asin(x) / (2 pi) cycles after the bending's peak, x = (f_F - f) / that half-width; with
    g < 0, half a cycle later (tested). An additive feedback does not depend on the phase, so it
    cannot lock it (tested).

    Parameters
    ----------
    chain : PhaseChain
        With feedback (a chain without feedback cannot feel the bending).
    body : anguilla.rod.body.Body
        Sets the joints s_j and the muscles' arm d_j (:class:`WilliamsMuscles`' default geometry).
    forcing_frequency : float
        f_F, Hz (> 0).
    amplitude : float
        A, 1/m (>= 0): the imposed curvature's amplitude.
    region : (float, float)
        Fractions of the body length, 0 <= s0 < s1 <= 1, holding at least one joint: where the bending is imposed.
    tolerance : float
        Relative: |f - f_F| / f_F below it counts as 1:1 entrainment.
    """
    if not isinstance(chain, PhaseChain):
        raise ValueError(f"chain = {chain!r} must be an anguilla.drives.muscles.PhaseChain")
    if chain.feedback == "none":
        raise ValueError("chain has feedback = 'none': it cannot feel the imposed bending; give feedback = "
                         "'directional' or 'magnitude' with a gain")
    if not hasattr(body, "s_joints") or not hasattr(body, "n_links"):
        raise ValueError(f"body = {body!r} must be an anguilla.rod.body.Body (e.g. anguilla.rod.body.make_body())")
    forcing_frequency = validation.real("forcing_frequency", forcing_frequency, 0.0, 50.0, low_open=True)
    amplitude = validation.real("amplitude", amplitude, 0.0, 1.0e3)
    tolerance = validation.real("tolerance", tolerance, 0.0, 0.5, low_open=True)
    region = validation.real_array("region", region)
    if region.shape != (2,) or not 0.0 <= region[0] < region[1] <= 1.0:
        raise ValueError(f"region = {region.tolist()!r} must be two fractions of the body length, 0 <= s0 < s1 <= 1")
    s = body.s_joints
    inside = (s >= region[0] * body.length) & (s <= region[1] * body.length)
    if not inside.any():
        raise ValueError(f"region = {region.tolist()!r} holds no joint of the {body.n_links}-link body")
    f_max = max(chain.frequency, forcing_frequency)
    f_min = min(chain.frequency, forcing_frequency)
    # long enough for a chain forced at one end to settle (measured: 40 periods left it 1e-3 off at
    # 2 Hz, forced over its first quarter), and RK4 at 200 steps per period (1e-12 from 2000)
    t_end = validation.real("t_end", max(100.0 / chain.frequency, 50.0 / forcing_frequency) if t_end is None else t_end,
                            0.0, 1.0e5, low_open=True)
    dt = validation.real("dt", 1.0 / (200.0 * f_max) if dt is None else dt, 0.0, 0.05 / f_min, low_open=True)
    if t_end < MIN_ENTRAINMENT_PERIODS / f_min:
        raise ValueError(f"t_end = {t_end!r} s is too short: the frequency is measured over the run's second half, which "
                         f"must hold at least {MIN_ENTRAINMENT_PERIODS / 2:g} periods of the slower rhythm "
                         f"({f_min:g} Hz): give t_end >= {MIN_ENTRAINMENT_PERIODS / f_min:g} s (default: 100 periods)")
    muscles = WilliamsMuscles(chain)
    params = muscles.parameters(body, 0.0, t_end, t_end)
    nj = body.n_links - 1
    theta = chain.initial_phases(body).astype(float)
    steps = int(np.ceil(t_end / dt))
    if steps * nj > MAX_ENTRAINMENT_WORK:
        raise ValueError(f"t_end = {t_end!r} s at dt = {dt:.3g} s is {steps} steps of {nj} joints, about "
                         f"{steps * nj * ENTRAINMENT_SECONDS_PER_STEP_JOINT / 60:.0f} min: more than the "
                         f"{MAX_ENTRAINMENT_WORK:.0e} step-joints (about "
                         f"{MAX_ENTRAINMENT_WORK * ENTRAINMENT_SECONDS_PER_STEP_JOINT / 60:.0f} min) allowed; "
                         "give a shorter t_end, a larger dt or fewer links")
    dt = t_end / steps
    mid = nj // 2
    theta_half, theta, onsets, count = _entrain(theta, params, amplitude * inside.astype(float), s,
                                                2.0 * np.pi * forcing_frequency, 2.0 * np.pi / chain.wavelength,
                                                dt, steps, mid)
    onsets = onsets[:count]
    t, t_half = steps * dt, (steps // 2) * dt
    frequency = float(np.mean(theta - theta_half) / (2.0 * np.pi) / (t - t_half))
    locked = abs(frequency - forcing_frequency) / forcing_frequency < tolerance
    phase = float("nan")
    if locked and count:
        # the bending's peak at the mid joint: 2 pi (f_F t - s_mid / lambda) = 0 mod 2 pi
        rel = np.mod(forcing_frequency * np.array(onsets) - s[mid] / chain.wavelength, 1.0)
        phase = float(np.mod(np.angle(np.mean(np.exp(2j * np.pi * rel))) / (2 * np.pi), 1.0))
    return Entrainment(forcing_frequency, frequency, bool(locked), tolerance, phase)

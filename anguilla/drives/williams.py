"""A force-generating lamprey muscle: Williams' (2010) model with work-dependent deactivation.

Beyond the paper, whose muscles set a preferred curvature (Sects. 3.1-3.3) and whose Sect. 5
asks for "a proper nonlinear muscle model, with velocity and stretch dependent terms". This is
the model of T. L. Williams (2010), *A new model for force generation by skeletal muscle,
incorporating work-dependent deactivation*, J. Exp. Biol. 213, 643-650 (doi:10.1242/jeb.037598),
in the form and with the parameters that E. D. Tytell fitted to Williams' lamprey work-loop
data (public repository tytell/muscle, ``muscle_ode_fcn.m`` case ``'ls'`` and
``fit_muscle_opt-1.mat``, commit 9ab743c, 2015). Equations and values carry over with that
citation; the code is this module's own.

Units: time in s; lengths in units of the rest length L0 (2.94 mm in the data), velocities in
L0/s; forces in units of P0 (67 mN/mm^2); work in P0 L0 (x 196.98 gives the data's uJ per mm^2).

The model (state: series-element extension l_s and its rate v_s, free calcium Ca, calcium bound
to the filaments Caf, deactivation m >= 1):

* contractile element (CE) of length l_c = L - l_s and velocity v_c = V - v_s (> 0 lengthening),
  force P_c = lambda(l_c) alpha(v_c) Caf, with
  force-length lambda = max(0, 1 + lambda_2 (l_c - l_c0)^2) and
  force-velocity alpha = 1 + alpha_+ v_c (lengthening) or 1 + alpha_- v_c (shortening), kept in
  [0, alpha_max];
* series elastic element (SE), force mu l_s with a stiffness that rises with activation,
  mu = mu_0 + mu_1 Caf;
* the force balance of a small mass at the CE-SE junction, mm dv_s/dt = P_c - b v_s - mu l_s
  (the fitted model's closure; the imposed acceleration is left out, as there);
* calcium: release at k1 (C - Ca - Caf) while stimulated, uptake k2 Ca (C - S - Ca - Caf)
  otherwise, binding (k3 Ca - k4 Caf)(1 - Caf) with k3 = k30 / sqrt(m), k4 = k40 sqrt(m);
* work-dependent deactivation: dm/dt = km1 P_c h(-v_c) - km2 (m - 1) g(v_c), h a softplus (the
  shortening speed) and g a sigmoid (lengthening) of width s: m grows with the CE's shortening
  work and recovers while it lengthens.

One departure from the fitting code, on purpose: there the force-velocity cap compares the
velocity, not alpha, with alpha_max (so alpha reaches 6.2 before falling to 1.8) and has no
floor at 0; here alpha is clamped to [0, alpha_max] as the model states. At the work loops of
the data (|v_c| < 0.3 L0/s) the two differ only above v_c = 0.276 L0/s.
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np
from numba import njit
from scipy import integrate

from anguilla.common import validation

__all__ = ["MuscleParameters", "WILLIAMS_2010", "SLOW_FIBRES", "SLOW_FIBRE_FACTOR", "isolated", "recruited",
           "work_loop", "IsolatedRun", "WorkLoop", "TwitchTimes", "twitch_times",
           "REST_LENGTH_MM", "P0_MN_PER_MM2"]

#: L0 and P0 of the lamprey preparation (tytell/muscle, test_muscle.m l. 11 and 21)
REST_LENGTH_MM = 2.94
P0_MN_PER_MM2 = 67.0


@dataclass(frozen=True)
class MuscleParameters:
    """Parameters of the Williams (2010) muscle (units in the module docstring)."""

    mass: float  #: mm, P0 s^2 / L0: the fictitious mass of the force balance
    damping: float  #: b, P0 s / L0
    optimal_length: float  #: l_c0, L0
    k1: float  #: calcium release, 1/s
    k2: float  #: calcium uptake, 1/s
    k30: float  #: calcium binding at m = 1, 1/s
    k40: float  #: calcium unbinding at m = 1, 1/s
    km1: float  #: deactivation gain, 1/(P0 L0)
    km2: float  #: deactivation recovery, 1/s
    mu0: float = 1.0  #: passive SE stiffness, P0/L0
    mu1: float = 23.0  #: activation-dependent SE stiffness, P0/L0
    lambda2: float = -20.0  #: force-length curvature, 1/L0^2
    alpha_minus: float = 0.8  #: force-velocity slope, shortening, s/L0
    alpha_plus: float = 2.9  #: force-velocity slope, lengthening, s/L0
    alpha_max: float = 1.8  #: force-velocity cap
    calcium_total: float = 2.0  #: C
    sr_sites: float = 6.0  #: S
    smoothing: float = 0.05  #: s, width of the deactivation term's softplus and sigmoid

    def __post_init__(self):
        for name in ("mass", "damping", "optimal_length", "k1", "k2", "k30", "k40", "km2", "mu0",
                     "alpha_max", "calcium_total", "sr_sites", "smoothing"):
            validation.real(name, getattr(self, name), 0.0, low_open=True)
        for name in ("km1", "mu1", "alpha_minus", "alpha_plus"):
            validation.real(name, getattr(self, name), 0.0)
        validation.real("lambda2", self.lambda2, high=0.0)

    def but(self, **changes):
        """A copy with some parameters changed (e.g. ``km1=0``: no work-dependent deactivation)."""
        names = [f.name for f in fields(self)]
        unknown = sorted(set(changes) - set(names))
        if unknown:
            raise ValueError(f"{', '.join(unknown)}: not parameters of the muscle; it has {', '.join(names)}")
        return replace(self, **changes)

    def slowed(self, factor):
        """The same muscle with every time scale ``factor`` times longer: a slower fibre type.

        An exact similarity of the model: the rate constants (k1, k2, k30, k40, km2) are divided by
        ``factor``, the force-velocity slopes multiplied by it (the same force at a ``factor`` times
        slower shortening), the junction's mass multiplied by its square and its damping by it, and
        the deactivation term's smoothing width (a velocity) divided by it; km1 (per unit work) and
        every force and length are unchanged. Driven through L(t / factor) with bursts at t * factor,
        the slowed muscle's state at t is the original's at t / factor: the same work loops at
        ``factor`` times lower frequency (tested). How slow real slow fibres are is the choice of
        ``factor`` (:data:`SLOW_FIBRE_FACTOR`).
        """
        f = validation.real("factor", factor, 0.0, 1.0e3, low_open=True)
        return replace(self, mass=self.mass * f * f, damping=self.damping * f, k1=self.k1 / f, k2=self.k2 / f,
                       k30=self.k30 / f, k40=self.k40 / f, km2=self.km2 / f, alpha_minus=self.alpha_minus * f,
                       alpha_plus=self.alpha_plus * f, smoothing=self.smoothing / f)


#: Tytell's fit to Williams' lamprey data (fit_muscle_opt-1.mat: lsqnonlin over 10 work loops,
#: residual sum of squares 6.3956 over 1010 samples), with the fit's fixed values
WILLIAMS_2010 = MuscleParameters(mass=0.054205, damping=0.280169, optimal_length=0.96775, k1=6.728077,
                                 k2=23.279373, k30=51.353728, k40=19.380148, km1=17.58038, km2=6.015599)


#: How much slower slow (red) fibres are than the fitted lamprey muscle, taken as the fast fibres: the
#: ratio of the eel's fast-muscle power optimum, 2 Hz (Ellerby, Spierts & Altringham 2001, J. Exp. Biol.
#: 204, 2231, abstract), to its slow muscle's, 0.3-0.5 Hz in yellow-phase and 0.5-0.8 Hz in silver-phase
#: eels (Ellerby, Spierts & Altringham 2001, J. Exp. Biol. 204, 1369, abstract): 2.5 to 6.7, 3.1 to 5 at
#: the ranges' middles; 4 is taken. No lamprey values were found; data/literature/muscle-fibre-types.json
SLOW_FIBRE_FACTOR = 4.0

#: the slow fibres: :data:`WILLIAMS_2010` slowed by :data:`SLOW_FIBRE_FACTOR` (:meth:`MuscleParameters.slowed`)
SLOW_FIBRES = WILLIAMS_2010.slowed(SLOW_FIBRE_FACTOR)


def recruited(t, length, bursts, drive, slow_fraction=0.2, fast=WILLIAMS_2010, slow=SLOW_FIBRES, rtol=1e-8):
    """A muscle of slow and fast fibres, recruited slow first as the drive rises (size principle).

    A fraction ``slow_fraction`` of the cross-section is slow fibres (``slow``), the rest fast
    (``fast``). The ``drive`` in [0, 1] recruits that fraction of the cross-section, slow fibres
    first: min(drive, slow_fraction) of slow and max(0, drive - slow_fraction) of fast fibres, each
    recruited fibre fully stimulated by the bursts. Returns (force, slow force, fast force), each in
    P0 of the whole cross-section, at the times of :func:`isolated` (same ``t``, ``length``, ``bursts``).
    ``slow_fraction`` is a choice: no lamprey or eel value was found.
    """
    drive = validation.real("drive", drive, 0.0, 1.0)
    slow_fraction = validation.real("slow_fraction", slow_fraction, 0.0, 1.0)
    if not isinstance(fast, MuscleParameters) or not isinstance(slow, MuscleParameters):
        raise ValueError("fast and slow must be anguilla.drives.williams.MuscleParameters")
    share_slow = min(drive, slow_fraction)
    share_fast = max(0.0, drive - slow_fraction)
    f_slow = isolated(t, length, bursts, slow, rtol).force * share_slow
    f_fast = isolated(t, length, bursts, fast, rtol).force * share_fast
    return f_slow + f_fast, f_slow, f_fast


#: the order of the parameters in :meth:`MuscleParameters.as_array` (the compiled rates read them so)
ARRAY_FIELDS = ("mass", "damping", "optimal_length", "k1", "k2", "k30", "k40", "km1", "km2", "mu0", "mu1",
                "lambda2", "alpha_minus", "alpha_plus", "alpha_max", "calcium_total", "sr_sites", "smoothing")


def _as_array(p):
    return np.array([getattr(p, name) for name in ARRAY_FIELDS], float)


MuscleParameters.as_array = _as_array
MuscleParameters.as_array.__doc__ = "The parameters as a float64 array in the order of :data:`ARRAY_FIELDS`."


@njit(cache=True)
def _softplus(x, s):
    # as the fitting code: exact beyond 10 widths (no overflow), softplus in between
    if x > 10 * s:
        return x
    if x < -10 * s:
        return 0.0
    return s * np.log1p(np.exp(x / s))


@njit(cache=True)
def _sigmoid(x, s):
    return 0.5 * (1.0 + np.tanh(x / s))  # = 1 / (1 + exp(-2 x / s)), without overflow


@njit(cache=True)
def rates(p, L, V, stimulus, y, out):
    """The model's rates (module docstring), compiled; returns (P_c, dP_c/dV, dP_c/dL).

    ``p`` the parameters as :meth:`MuscleParameters.as_array`; ``L``, ``V`` the muscle's length
    (L0) and rate (L0/s); ``stimulus`` in [0, 1], the fraction of the time stimulated (1 or 0 for
    a burst's inside and outside; the rod's drive smooths its edges); ``y`` = (l_s, v_s, Ca,
    Caf, m); writes dy/dt into ``out``. The two derivatives, at fixed state, are what a rod needs
    to treat the muscle's length and velocity dependence implicitly.
    """
    ls, vs, ca, caf, m = y[0], y[1], y[2], y[3], y[4]
    lc, vc = L - ls, V - vs
    lam = 1.0 + p[11] * (lc - p[2]) ** 2
    dlam = 2.0 * p[11] * (lc - p[2])
    if lam < 0.0:
        lam, dlam = 0.0, 0.0
    slope = p[13] if vc >= 0 else p[12]
    alpha = 1.0 + slope * vc
    dalpha = slope
    if alpha < 0.0:
        alpha, dalpha = 0.0, 0.0
    elif alpha > p[14]:
        alpha, dalpha = p[14], 0.0
    pc = lam * alpha * caf
    mu = p[9] + p[10] * caf
    root = np.sqrt(m)
    binding = (p[5] / root * ca - p[6] * root * caf) * (1.0 - caf)
    release = p[3] * (p[15] - ca - caf)
    uptake = p[4] * ca * (p[15] - p[16] - ca - caf)
    out[0] = vs
    out[1] = (pc - p[1] * vs - mu * ls) / p[0]
    out[2] = -binding + stimulus * release + (1.0 - stimulus) * uptake
    out[3] = binding
    out[4] = p[7] * pc * _softplus(-vc, p[17]) - p[8] * (m - 1.0) * _sigmoid(vc, p[17])
    return pc, lam * dalpha * caf, dlam * alpha * caf


def _rates(p, L, V, stimulated, y):
    out = np.zeros(5)
    pc = rates(p.as_array(), float(L), float(V), 1.0 if stimulated else 0.0, np.asarray(y, float), out)[0]
    return out, pc, p.mu0 + p.mu1 * y[3]


@dataclass(frozen=True)
class IsolatedRun:
    """One muscle driven through an imposed length and stimulus (units in the module docstring)."""

    t: np.ndarray  #: s
    length: np.ndarray  #: L, L0
    force: np.ndarray  #: P_c, P0: the contractile element's force (what the data are fitted to)
    series_force: np.ndarray  #: mu l_s, P0: the force the series element transmits
    ce_length: np.ndarray  #: l_c, L0
    ce_velocity: np.ndarray  #: v_c, L0/s (> 0 lengthening)
    calcium: np.ndarray  #: Ca
    bound_calcium: np.ndarray  #: Caf, the fraction of filament sites bound
    deactivation: np.ndarray  #: m (1: none)


#: L0: the lengths an imposed length history may reach (the work-loop data span 0.88-0.96 L0; past these
#: bounds the fitted force-length curve is an extrapolation of nothing measured, and L <= 0 is no muscle)
LENGTH_RANGE = (0.3, 2.0)


def _checked_length(length):
    """``length`` wrapped so that a value that is not a finite pair in range is a clear error, naming it
    (a NaN length made the integrator shrink its step forever: it hung)."""
    def checked(ti):
        try:
            L, V = length(ti)
            L, V = float(L), float(V)
        except (TypeError, ValueError):
            raise ValueError(f"length({ti:g}) = {length(ti)!r} must return a pair (L, dL/dt) of real numbers, in L0 "
                             "and L0/s") from None
        if not (np.isfinite(L) and np.isfinite(V)):
            raise ValueError(f"length({ti:g}) = ({L!r}, {V!r}) must be finite")
        if not LENGTH_RANGE[0] <= L <= LENGTH_RANGE[1]:
            raise ValueError(f"length({ti:g}) gives L = {L:g} L0, outside [{LENGTH_RANGE[0]:g}, {LENGTH_RANGE[1]:g}] L0, "
                             "where the muscle's force-length relation is defined")
        return L, V
    return checked


def _bursts(bursts, t_end):
    out = []
    if isinstance(bursts, (str, bytes)) or not hasattr(bursts, "__iter__"):
        raise ValueError(f"bursts = {bursts!r} must be a sequence of (on, off) pairs of times in s")
    for i, burst in enumerate(bursts):
        try:
            on, off = (float(v) for v in burst)
        except (TypeError, ValueError):
            raise ValueError(f"bursts[{i}] = {burst!r} must be a pair (on, off) of times in s") from None
        if not (np.isfinite(on) and np.isfinite(off) and off > on):
            raise ValueError(f"bursts[{i}] = ({on:g}, {off:g}) must have off > on (s)")
        if out and on < out[-1][1]:
            raise ValueError(f"bursts[{i}] = ({on:g}, {off:g}) overlaps the previous burst: give them in "
                             "time order, apart")
        out.append((on, off))
    return out


def isolated(t, length, bursts, parameters=WILLIAMS_2010, rtol=1e-8):
    """Drive one muscle through an imposed length history and stimulus; return an :class:`IsolatedRun`.

    Parameters
    ----------
    t : array
        Increasing output times, s, from the start (the muscle starts at rest: no calcium, no
        deactivation, the series element slack).
    length : callable
        ``length(t) -> (L, dL/dt)``: the imposed muscle length (L0) and its rate (L0/s).
    bursts : sequence of (on, off)
        The stimulus: the motoneuron bursts, each from ``on`` to ``off`` (s).
    parameters : MuscleParameters
        Default: :data:`WILLIAMS_2010`.
    rtol : float
        Relative tolerance of the integration (scipy's DOP853, restarted at every burst's edges).
    """
    t = validation.real_array("t", t)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError("t must be a one-dimensional array of at least 2 increasing times (s)")
    if not callable(length):
        raise ValueError(f"length = {length!r} must be a callable length(t) -> (L, dL/dt) in L0 and L0/s")
    length = _checked_length(length)
    for ti in t:  # checked at the output times before any work (and again at every evaluation)
        length(ti)
    if not isinstance(parameters, MuscleParameters):
        raise ValueError(f"parameters = {parameters!r} must be an anguilla.drives.williams.MuscleParameters")
    rtol = validation.real("rtol", rtol, 1e-12, 1e-3)
    p = parameters
    edges = _bursts(bursts, t[-1])
    switches = sorted({t[0], t[-1], *[e for b in edges for e in b if t[0] < e < t[-1]]})

    def on(ti):
        return any(a <= ti < b for a, b in edges)

    packed = p.as_array()
    y = np.array([0.0, 0.0, 0.0, 0.0, 1.0])
    times, states = [], []
    for a, b in zip(switches[:-1], switches[1:]):
        stimulated = on(0.5 * (a + b))

        def rhs(ti, yi, stimulus=1.0 if stimulated else 0.0):
            L, V = length(ti)
            out = np.zeros(5)
            rates(packed, float(L), float(V), stimulus, yi, out)
            return out

        # the output times in this stretch (each edge once: with the stretch it ends), and its end
        wanted = t[((t > a) | (a == t[0])) & (t <= b)]
        sol = integrate.solve_ivp(rhs, (a, b), y, method="DOP853", t_eval=np.union1d(wanted, [b]),
                                  rtol=rtol, atol=rtol * 1e-2)
        if not sol.success:
            raise RuntimeError(f"the muscle's integration failed between {a:g} and {b:g} s: {sol.message}")
        keep = np.isin(sol.t, wanted)
        times.append(sol.t[keep])
        states.append(sol.y[:, keep])
        y = sol.y[:, -1]
    ts = np.concatenate(times)
    ys = np.concatenate(states, axis=1)
    L = np.array([length(ti)[0] for ti in ts])
    V = np.array([length(ti)[1] for ti in ts])
    pc = np.array([_rates(p, L[i], V[i], on(ts[i]), ys[:, i])[1] for i in range(ts.size)])
    mu = p.mu0 + p.mu1 * ys[3]
    return IsolatedRun(ts, L, pc, mu * ys[0], L - ys[0], V - ys[1], ys[2], ys[3], ys[4])


def sinusoid(mean, amplitude, frequency, phase):
    """L(t) = mean + amplitude cos(2 pi (f t - phase)) and its rate: peak length at t = phase / f.

    ``mean`` and ``amplitude`` in L0 (the length stays within :data:`LENGTH_RANGE`), ``frequency`` in
    Hz (> 0), ``phase`` in cycles.
    """
    mean = validation.real("mean", mean, *LENGTH_RANGE)
    amplitude = validation.real("amplitude", amplitude, 0.0, min(mean - LENGTH_RANGE[0], LENGTH_RANGE[1] - mean))
    frequency = validation.real("frequency", frequency, 0.0, 1.0e3, low_open=True)
    phase = validation.real("phase", phase)
    w = 2 * np.pi * frequency

    def length(t):
        arg = w * t - 2 * np.pi * phase
        return mean + amplitude * np.cos(arg), -w * amplitude * np.sin(arg)

    return length


@dataclass(frozen=True)
class WorkLoop:
    """The last cycle of a work-loop experiment (units in the module docstring)."""

    phase: float  #: of peak length after the stimulus onset, cycles
    work: float  #: net work of the CE force over the last cycle, P0 L0 (> 0: the muscle did work)
    peak_force: float  #: largest P_c over the last cycle, P0
    run: IsolatedRun


#: the data's work loops: mean length 2.7 mm, +-0.125 mm at 1 Hz, stimulus for 36 % of each cycle
#: from its start (tytell/muscle fit_muscle.m and test_muscle.m)
DATA_MEAN_LENGTH = 2.7 / REST_LENGTH_MM
DATA_AMPLITUDE = 0.125 / REST_LENGTH_MM
DATA_DUTY = 0.36


#: the fewest samples per cycle of a work loop: the work is a trapezoidal sum on them (second order), within 7e-4 of
#: its converged value at 100 (measured at phases 0.1, 0.4 and 0.6, 1 Hz, against 2000 samples: 4 samples were 33 % off,
#: 16 were 2.7 %, 32 were 0.6 %, 200 (the default) 1.6e-4)
MIN_SAMPLES_PER_CYCLE = 100


def work_loop(phase, *, cycles=2, frequency=1.0, amplitude=DATA_AMPLITUDE, mean_length=DATA_MEAN_LENGTH,
              duty=DATA_DUTY, parameters=WILLIAMS_2010, samples_per_cycle=200):
    """A work loop: sinusoidal length at ``frequency`` (Hz), stimulated for ``duty`` of each cycle.

    The stimulus starts at each cycle's start; the length peaks ``phase`` cycles later (the data's
    convention). Runs ``cycles`` cycles from rest and reports the last: the work W = -closed integral
    of P_c dL (positive when the muscle shortens under load) and the peak force, on ``samples_per_cycle``
    samples per cycle (at least :data:`MIN_SAMPLES_PER_CYCLE`, which keeps the work within 1e-3).
    """
    phase = validation.real("phase", phase, 0.0, 1.0, high_open=True)
    cycles = validation.integer("cycles", cycles, 1, 100)
    frequency = validation.real("frequency", frequency, 0.0, 100.0, low_open=True)
    duty = validation.real("duty", duty, 0.0, 1.0, low_open=True, high_open=True)
    amplitude = validation.real("amplitude", amplitude, 0.0, 0.5)
    mean_length = validation.real("mean_length", mean_length, 0.3, 2.0)
    samples_per_cycle = validation.integer("samples_per_cycle", samples_per_cycle, MIN_SAMPLES_PER_CYCLE, 100000)
    period = 1.0 / frequency
    t = np.linspace(0.0, cycles * period, cycles * samples_per_cycle + 1)
    bursts = [(k * period, (k + duty) * period) for k in range(cycles)]
    run = isolated(t, sinusoid(mean_length, amplitude, frequency, phase), bursts, parameters)
    last = slice(-(samples_per_cycle + 1), None)
    L, P = run.length[last], run.force[last]
    work = -float(np.trapezoid(P, L))
    return WorkLoop(phase, work, float(np.max(P)), run)


@dataclass(frozen=True)
class TwitchTimes:
    """The time course of an isometric contraction, as physiologists summarise it (s; force as given)."""

    peak: float  #: largest force
    time_to_peak: float  #: s from the record's start (t[0]) to the largest force
    half_rise: float  #: s from the start to the force's first reaching half its peak
    half_relaxation: float  #: s from the start to its falling back below half its peak after it


def twitch_times(t, force):
    """Peak, time to peak and the half-rise and half-relaxation times of a sampled contraction.

    Times are measured from ``t[0]`` (the record's start: the stimulus onset, for the records compared
    here). The half-peak crossings are interpolated linearly between samples; the peak is the largest
    sample. ``t`` (s, increasing) and ``force`` (any unit) are one-dimensional of one length; the
    force must rise above half its peak after the start and fall below it before the end.
    """
    t = validation.real_array("t", t)
    force = validation.real_array("force", force)
    if t.ndim != 1 or force.shape != t.shape or t.size < 3 or np.any(np.diff(t) <= 0):
        raise ValueError(f"t (shape {t.shape}) and force (shape {force.shape}) must be one-dimensional arrays of one "
                         "length (>= 3), t increasing (s)")
    k = int(np.argmax(force))
    half = 0.5 * force[k]
    if not force[k] > 0 or force[0] >= half or force[-1] >= half:
        raise ValueError("force must start and end below half its (positive) peak: a whole contraction is needed")
    up = int(np.flatnonzero(force[:k + 1] >= half)[0])  # first sample at or above half: force[up - 1] < half
    down = k + int(np.flatnonzero(force[k:] < half)[0])  # first sample below half after the peak

    def crossing(i):
        return float(t[i - 1] + (t[i] - t[i - 1]) * (half - force[i - 1]) / (force[i] - force[i - 1]))

    start = float(t[0])
    return TwitchTimes(float(force[k]), float(t[k]) - start, crossing(up) - start, crossing(down) - start)

"""The muscles' work and the neuromechanical phase lag of a muscle-driven run (analysis).

Beyond the paper. What muscle physiologists measure on a run of :mod:`anguilla.drives.muscles`:

* :func:`muscle_work` -- positive and negative work of every muscle, force times shortening velocity
  (Margaria's metabolic proxy beside it);
* :func:`phase_lags` -- the activation (EMG-onset) wave beside the bending wave along the body, and
  their speeds (McMillen, Williams & Holmes 2008).

Units: SI (m, s, J; phases in cycles).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anguilla.analysis import kinematics
from anguilla.common import validation
from anguilla.drives.muscles import (MARGARIA_NEGATIVE_EFFICIENCY, MARGARIA_POSITIVE_EFFICIENCY, WilliamsMuscles, _Muscles)

__all__ = ["MuscleWork", "muscle_work", "PhaseLags", "phase_lags"]


# --- the muscles' work, as muscle physiologists count it --------------------------------------


@dataclass(frozen=True)
class MuscleWork:
    """The work of each muscle over a window of whole periods (J per period; SI)."""

    periods: int
    window: tuple  #: (t0, t1), s
    s: np.ndarray  #: the joints, m
    positive: np.ndarray  #: (N - 1, 2): work while shortening, left and right muscle, J per period (>= 0)
    negative: np.ndarray  #: (N - 1, 2): work while lengthening (stretched while active), J per period (<= 0)
    metabolic: float  #: the proxy sum W+ / 0.25 + |W-| / 1.2 over all muscles (Margaria 1968), J per period
    #: (N - 1,): work one muscle of each joint does into the other, J per period (>= 0; see :func:`muscle_work`)
    antagonist: np.ndarray

    @property
    def net(self):
        """Net work of each muscle, (N - 1, 2), J per period."""
        return self.positive + self.negative

    @property
    def total_positive(self):
        return float(self.positive.sum())

    @property
    def total_negative(self):
        return float(self.negative.sum())

    @property
    def co_contraction_index(self):
        """The work done against the active antagonist over all the positive work (0: none; 1: all)."""
        positive = self.total_positive
        return float(self.antagonist.sum() / positive) if positive > 0 else float("nan")


def muscle_work(result, periods=1):
    """Positive and negative work of every muscle over the last ``periods`` periods of a muscle run.

    Force (N) times shortening velocity (m/s) of each muscle, integrated by the trapezoidal rule
    on the samples: the right muscle of joint j shortens at h d_j kappa_t,j and the left one at
    -h d_j kappa_t,j (h the link length), so that the two together deliver the active moment's
    power h M_j kappa_t,j (:mod:`anguilla.analysis.energetics`, moment drives). The metabolic proxy weights
    positive work by 1/0.25 and negative work by 1/1.2, Margaria's (1968) efficiencies of human
    muscle (no lamprey values are known to us: a stated choice, not a measurement).

    Co-contraction: while one muscle of a joint shortens, the other is stretched at the same speed
    |v|; with forces F_s and F_l, min(F_s, F_l) |v| of the power is delivered by the one straight into
    the other (the rest of the larger muscle's power goes to or comes from the body). Its integral,
    ``antagonist``, is the work done against the active antagonist; over all the positive work it is
    :attr:`MuscleWork.co_contraction_index` (a muscle's passive force, if any, counts as its force).

    Parameters
    ----------
    result : anguilla.SimulationResult
        A run driven by :class:`IdealMuscles` or :class:`WilliamsMuscles`.
    periods : int
        Whole activation periods at the end of the run (>= 1).
    """
    act_ = getattr(result, "actuation", None)
    if not isinstance(act_, _Muscles):
        raise ValueError(f"result was driven by {type(act_).__name__}: muscle_work needs a run driven by "
                         "anguilla.drives.muscles.IdealMuscles or WilliamsMuscles")
    sl = result.last_periods(periods)
    body = result.body
    t = result.t[sl]
    h = body.h
    kappa = np.diff(result.phi[sl], axis=-1) / h
    kappa_t = np.diff(result.phid[sl], axis=-1) / h
    left, right = act_.forces(body, t, result.actuation_state[sl], kappa, kappa_t)
    d = act_.geometry(body)[1]
    shortening = h * d * kappa_t  # the right muscle's; the left one's is its negative
    power = np.stack([-left * shortening, right * shortening], axis=-1)  # (n_t, N - 1, 2), W
    per_period = 1.0 / periods
    positive = np.trapezoid(np.maximum(power, 0.0), t, axis=0) * per_period
    negative = np.trapezoid(np.minimum(power, 0.0), t, axis=0) * per_period
    metabolic = float(positive.sum() / MARGARIA_POSITIVE_EFFICIENCY + negative.sum() / MARGARIA_NEGATIVE_EFFICIENCY)
    # pulling forces only: a muscle that pushed (it cannot) would not be an antagonist
    into_other = np.minimum(np.maximum(left, 0.0), np.maximum(right, 0.0)) * np.abs(shortening)
    antagonist = np.trapezoid(into_other, t, axis=0) * per_period
    return MuscleWork(periods, (float(t[0]), float(t[-1])), body.s_joints.copy(), positive, negative, metabolic,
                      antagonist)


# --- the neuromechanical phase lag: activation wave against bending wave -------------------------


@dataclass(frozen=True)
class PhaseLags:
    """The activation (EMG-onset) wave beside the bending wave, along the body (SI; phases in cycles).

    Phases are of the *left* muscles (the right ones are half a cycle later), in cycles of the drive
    at the times t of the run: ``onset`` is when the left muscles' burst starts, ``peak_length`` when
    the fundamental of the curvature is largest (the left muscle, at L_op (1 + d kappa), is then
    longest). Both are unwrapped along the body, so that they grow tailward by one per wavelength.
    """

    s: np.ndarray  #: the joints, m
    onset: np.ndarray  #: cycles: the burst onset of the left muscles (the EMG onset)
    peak_length: np.ndarray  #: cycles: the left muscles' peak length (the curvature's fundamental at its maximum)
    onset_to_peak_length: np.ndarray  #: cycles in [0, 1): from onset to peak length, the work-loop data's phase
    curvature_amplitude: np.ndarray  #: 1/m: the curvature's fundamental amplitude
    window: tuple  #: (s0, s1), m: where the wave speeds are measured
    emg_wave_speed: float  #: m/s, tailward: the activation wave's speed over ``window``
    curvature_wave_speed: float  #: m/s, tailward: the bending wave's speed over ``window``
    #: m/s, tailward: the burst onsets' speed over ``window``, tracked event by event (both sides)
    emg_onset_speed: float = float("nan")
    #: m/s, tailward: the curvature's zero crossings' speed over ``window``, tracked event by event
    curvature_crossing_speed: float = float("nan")

    @property
    def lag(self):
        """Cycles from onset to peak length, continuous along the body with its mid-body value in
        [-0.5, 0.5): > 0 the burst starts while the muscle still lengthens, < 0 after it began to shorten."""
        lag = self.peak_length - self.onset
        return lag - np.floor(np.interp(0.5 * (self.s[0] + self.s[-1]), self.s, lag) + 0.5)

    @property
    def speed_ratio(self):
        """The EMG wave's speed over the curvature wave's (> 1: the activation wave is the faster)."""
        return self.emg_wave_speed / self.curvature_wave_speed

    @property
    def event_speed_ratio(self):
        """The same ratio from the events: burst onsets over the curvature's zero crossings."""
        return self.emg_onset_speed / self.curvature_crossing_speed

    def onset_gradient(self, length, frequency, events=False):
        """d(onset to peak length)/d(s/l) in cycles per body length ``length`` (m), from the wave speeds.

        A wave of speed c reaches s at f s / c cycles, so the phase from onset to peak length grows
        along the body at l f (1 / c_curvature - 1 / c_EMG) cycles per length (``frequency`` f in Hz):
        > 0 when the activation wave outruns the bending wave (mackerel's onsets about 0.44; issue 31).
        ``events`` uses the event-tracked speeds instead of the fundamentals'.
        """
        length = validation.real("length", length, 0.0, low_open=True)
        frequency = validation.real("frequency", frequency, 0.0, low_open=True)
        events = validation.boolean("events", events)
        emg, bend = ((self.emg_onset_speed, self.curvature_crossing_speed) if events
                     else (self.emg_wave_speed, self.curvature_wave_speed))
        return float(length * frequency * (1.0 / bend - 1.0 / emg))


def phase_lags(result, periods=2, window=(0.2, 0.9)):
    """The neuromechanical phase lag of a run driven by prescribed bursts, along the body.

    At each joint, over the last ``periods`` drive periods (:meth:`anguilla.SimulationResult.last_periods`),
    the fundamentals (:func:`anguilla.analysis.kinematics.fundamental`) of the left muscles' stimulus and of
    the curvature give the burst's onset (its centre less half the duty: the burst is symmetric about
    its centre) and the time the left muscle is longest. Their difference, in cycles from onset to peak
    length, is the phase convention of the lamprey work-loop data (:func:`anguilla.drives.williams.work_loop`):
    near 0.1 the muscle does most positive work, near 0.6 most negative. The two waves' speeds are
    measured over ``window`` (fractions of the body length; the ends are left out, where the free ends'
    boundary conditions bend the wave) with :func:`anguilla.analysis.kinematics.phase_speed`. McMillen, Williams
    & Holmes (2008) ask why the EMG wave of lampreys travels faster than the curvature wave
    (``speed_ratio`` > 1). The same speeds are also measured as experimentalists measure them, event by
    event (:func:`anguilla.analysis.kinematics.crossing_wave_speed`): the burst onsets of both sides, and
    the zero crossings of the curvature (its mean removed), each followed along ``window`` and its
    position regressed on its time (``emg_onset_speed``, ``curvature_crossing_speed``,
    ``event_speed_ratio``). For sinusoidal waves the two methods agree; where the bending wave is not
    one, the events see its timing and the fundamentals its first harmonic.

    Parameters
    ----------
    result : anguilla.SimulationResult
        A run driven by :class:`WilliamsMuscles` with a :class:`BurstDrive` (open loop: the drive's
        frequency defines the cycle; a CPG's would move with its feedback).
    periods : int
        Whole drive periods at the end of the run (>= 1).
    window : (float, float)
        Fractions of the body length, 0 <= s0 < s1 <= 1, holding at least three joints.
    """
    act_ = getattr(result, "actuation", None)
    if not isinstance(act_, WilliamsMuscles) or act_.chain:
        raise ValueError(f"result was driven by {type(act_).__name__}"
                         + (" with a PhaseChain" if isinstance(act_, WilliamsMuscles) else "")
                         + ": phase_lags needs a run driven by WilliamsMuscles with a BurstDrive (prescribed bursts)")
    window = validation.real_array("window", window)
    if window.shape != (2,) or not 0.0 <= window[0] < window[1] <= 1.0:
        raise ValueError(f"window = {window.tolist()!r} must be two fractions of the body length, 0 <= s0 < s1 <= 1")
    body, drive = result.body, act_.drive
    sl = result.last_periods(periods)
    t, s = result.t[sl], body.s_joints
    f = drive.frequency
    inside = (s >= window[0] * body.length) & (s <= window[1] * body.length)
    if np.count_nonzero(inside) < 3:
        raise ValueError(f"window = {window.tolist()!r} holds {np.count_nonzero(inside)} joint(s) of the "
                         f"{body.n_links}-link rod: at least 3 are needed for a wave speed")
    kappa = np.diff(result.phi[sl], axis=-1) / body.h
    z_kappa = kinematics.fundamental(t, kappa, f)
    left, _ = drive.stimulus(s[None, :], t[:, None])
    z_burst = kinematics.fundamental(t, left, f)
    # a signal ~ Re(Z exp(2 pi i f t)) is largest at f t = -arg Z / (2 pi)
    centre = np.unwrap(-np.angle(z_burst)) / (2.0 * np.pi)
    peak = np.unwrap(-np.angle(z_kappa)) / (2.0 * np.pi)
    onset = centre - 0.5 * drive.duty
    # the same waves tracked event by event: the stimulus rising through a half (each side's burst onset:
    # the smoothed burst is above a half for exactly its duty) and the curvature's zero crossings
    # (each side's onsets, and the rising and the falling crossings, are followed as separate kinds)
    right = drive.stimulus(s[None, :], t[:, None])[1]
    onsets = [kinematics.level_crossings(t, side[:, inside], 0.5, "rising") for side in (left, right)]
    bend = kappa[:, inside] - kappa[:, inside].mean(axis=0)
    zeros = [kinematics.level_crossings(t, bend, 0.0, way) for way in ("rising", "falling")]
    return PhaseLags(s=s.copy(), onset=onset, peak_length=peak, onset_to_peak_length=np.mod(peak - onset, 1.0),
                     curvature_amplitude=np.abs(z_kappa), window=tuple(float(w) * body.length for w in window),
                     emg_wave_speed=kinematics.phase_speed(s[inside], z_burst[inside], f),
                     curvature_wave_speed=kinematics.phase_speed(s[inside], z_kappa[inside], f),
                     emg_onset_speed=kinematics.crossing_wave_speed(t, s[inside], *onsets)[0],
                     curvature_crossing_speed=kinematics.crossing_wave_speed(t, s[inside], *zeros)[0])

"""The simulator's free-free modes measured, against the linearised rod (Sect. 3.4).

:func:`measure_mode` runs :func:`anguilla.simulate` from a small mode shape of the linearised
chain (:func:`anguilla.rod.mechanics.linearised.chain_frequencies`) and measures the frequency and decay
rate of the oscillation, to be set beside the closed forms of :mod:`anguilla.rod.mechanics.linearised`.
SI units throughout.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anguilla.common import validation
from anguilla.rod.linearised import chain_frequencies
from anguilla.simulator.simulation import simulate


@dataclass(frozen=True)
class MeasuredMode:
    """Frequency and decay of one free-free mode of the simulated rod."""

    mode: int  #: n: the n-th flexural free-free mode (n + 1 nodes)
    frequency: float  #: omega, rad/s
    decay_rate: float  #: sigma, 1/s (amplitude ~ exp(-sigma t))
    amplitude: float  #: initial largest tangent angle, rad
    n_links: int
    t: np.ndarray  #: sample times, s
    modal_amplitude: np.ndarray  #: projection a(t) of phi on the mode shape, rad


def measure_mode(mode=1, *, n_links=40, amplitude=1e-3, periods=5.0, damping=0.0, length=0.2, radius=0.01, youngs_modulus=0.7e6, density=1.0e3,
                 rtol=1e-10, atol=1e-13):
    """Run the simulator from a small free-free mode shape and measure its frequency (Sect. 3.4).

    The uniform rod with free ends, no fluid and a straight preferred shape starts at rest in
    amplitude * (mode shape n of :func:`chain_frequencies`, scaled to max |phi| = 1) and is
    integrated by :func:`anguilla.simulate` with DOP853. The projection a(t) of phi on the mode
    shape oscillates; the frequency is read from its zero crossings (spaced by pi / omega even
    when it decays as e^{-sigma t} (C cos + D sin)), the decay rate from its successive extrema.

    Parameters
    ----------
    mode : int
        n >= 1 (n = 1: two nodes).
    n_links : int
        N.
    amplitude : float
        Largest tangent angle, rad (small: the nonlinear shift is O(amplitude^2)).
    periods : float
        Run length in periods of the mode (sized from :func:`chain_frequencies`).
    damping : float
        delta, N m^2 s (default 0).
    length, radius, youngs_modulus, density
        The circular rod (SI), as in :func:`anguilla.simulate`.
    rtol, atol : float
        Tolerances of the DOP853 integration.
    """
    eps = validation.real("amplitude", amplitude, 0.0, 0.1, low_open=True)
    periods = validation.real("periods", periods, 2.0, 1000.0)
    mode = validation.integer("mode", mode, 1, 1000)
    omegas, shapes = chain_frequencies(mode, n_links=n_links, length=length, radius=radius,
                                       youngs_modulus=youngs_modulus, density=density)
    shape = shapes[-1] / np.max(np.abs(shapes[-1]))
    period = 2.0 * np.pi / omegas[-1]
    interval = period / 100.0
    q0 = np.concatenate([[0.0, 0.0], eps * shape])
    res = simulate(n_links=n_links, length=length, radius=radius, youngs_modulus=youngs_modulus,
                   density=density, damping=damping, activation=lambda s, t: np.zeros_like(s),
                   fluid=False, method="DOP853", rtol=rtol, atol=atol, t_end=periods * period,
                   output_interval=interval, initial_state={"q": q0})
    a = res.phi @ shape / (shape @ shape)
    t = res.t
    i = np.flatnonzero(np.sign(a[1:]) != np.sign(a[:-1]))
    if i.size < 3:
        raise RuntimeError(f"mode {mode}: fewer than three zero crossings in {t[-1]:.3g} s")
    tc = t[i] - a[i] * (t[i + 1] - t[i]) / (a[i + 1] - a[i])
    frequency = np.pi * (tc.size - 1) / (tc[-1] - tc[0])
    peaks = np.array([np.max(np.abs(a[lo:hi + 1])) for lo, hi in zip(i[:-1], i[1:])])
    decay = -np.polyfit(0.5 * (tc[:-1] + tc[1:]), np.log(peaks), 1)[0]
    return MeasuredMode(mode, float(frequency), float(decay), eps, int(n_links), t, a)

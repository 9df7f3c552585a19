"""The experiments of Sect. 4 as sweep points: module-level functions of plain parameters.

Each returns a dict of numbers, so that :func:`anguilla.sweep.sweep` can run it in worker
processes (or on a dask cluster) and :mod:`anguilla.cache` can store it. SI units in, SI and
dimensionless numbers out (keys say which).
"""
from __future__ import annotations

import numpy as np
from scipy import optimize

from anguilla import prescribed, simulation, taylor, validation


def amplitude_for(shape, b_over_lambda, length):
    """B (m) of the prescribed ``shape`` whose own B/lambda is the given value.

    For the sine this is eq. (14); for the other shapes lambda is the x-extent of one period of
    the shape itself, found by root finding.
    """
    r = validation.real("b_over_lambda", b_over_lambda, 0.0, low_open=True)
    if shape == "sine":
        return float(taylor.amplitude_from_b_over_lambda(r, length))

    def gap(B):
        p = prescribed.Profile(shape, B, length)
        return B / p.wavelength - r

    top = 0.9999 * prescribed.Profile(shape, 1e-3 * length, length).max_amplitude()
    if gap(top) < 0:
        raise ValueError(f"b_over_lambda = {r!r} is out of range for the {shape} profile: "
                         f"allowed up to {top / prescribed.Profile(shape, top, length).wavelength:.4g}")
    return float(optimize.brentq(gap, 1e-6 * length, top, xtol=1e-12))


def prescribed_point(shape, b_over_lambda, n_links=100, length=0.2, radius=0.01, frequency=2.0,
                     t_end=25.0, dt=1e-3):
    """Fig. 8: asymptotic speed V/u and time to reach it for a prescribed shape, from rest."""
    B = amplitude_for(shape, b_over_lambda, length)
    res = simulation.simulate(prescribed_shape=shape, amplitude=B, n_links=n_links, length=length,
                              radius=radius, frequency=frequency, t_end=t_end, dt=dt,
                              output_interval=5 * dt)
    return {"amplitude_m": B, "mas": res.mas, "time_to_mas_s": res.time_to_mas}


def turning_point(mean_curvature, amplitude=0.025, taper=0.5, n_links=40, t_end=8.0):
    """Sect. 4.3.1: turning rate (rad/s, positive counter-clockwise) for a mean curvature (1/m).

    See :meth:`anguilla.simulation.SimulationResult.turning_rate`.
    """
    res = simulation.simulate(amplitude=amplitude, taper=taper, n_links=n_links, t_end=t_end,
                              mean_curvature=mean_curvature)
    return {"turning_rate_rad_s": res.turning_rate(), "mas": res.mas}


def swim_point(amplitude=0.025, youngs_modulus=0.7e6, taper=0.0, circular=True,
               activation="constant-curvature", n_links=40, softening=False, t_end=10.0,
               reference_modulus=0.7e6):
    """Sects. 4.3.2-4.3.4: MAS, time to MAS and the steady oscillation of a swimming rod from rest.

    Returns the MAS (V/u), the time to reach it (s), and, over the last activation period, the
    half-amplitudes (m) of the mass centre's oscillation across and along its mean path.
    """
    res = simulation.simulate(amplitude=amplitude, youngs_modulus=youngs_modulus, taper=taper,
                              circular=circular, activation=activation, n_links=n_links,
                              softening=softening, t_end=t_end, reference_modulus=reference_modulus)
    k = res.samples_per_period
    X = res.com[-k - 1:]
    d = X[-1] - X[0]
    e = d / np.linalg.norm(d)
    rel = X - X[0] - np.outer(np.linspace(0, 1, len(X)), d)  # remove the mean drift
    along = rel @ e
    across = rel @ np.array([-e[1], e[0]])
    return {"mas": res.mas, "time_to_mas_s": res.time_to_mas,
            "lateral_oscillation_m": 0.5 * float(np.ptp(across)),
            "axial_oscillation_m": 0.5 * float(np.ptp(along))}

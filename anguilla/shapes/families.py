"""The curvature families of Fig. 7 (Sect. 3.2), each scaled to a chosen intrinsic amplitude.

Four families, each scaled so that its intrinsic shape (:mod:`anguilla.shapes.intrinsic`) has a chosen
lateral half-amplitude B, one period per body length l:

- ``"sine-shape"``: the curvature of the sine y0 = B sin(2 pi x / lambda) itself (the "preferred
  sinusoid" of Sect. 4, :class:`anguilla.shapes.curvature.SineCurvature`);
- ``"calcium"``: the Hill-type activation of motoneuron bursts through the calcium cascade
  (44)-(48), :class:`anguilla.shapes.calcium.MuscleActivation` (spike rate, duty cycle as parameters);
- ``"sine-of-curvature"``: kappa = -K sin(2 pi xi / l);
- ``"square-wave"``: kappa = -K sign(sin(2 pi xi / l)).

Why a module of its own: the families are built from the activations, the muscle model and the
prescribed profiles, which themselves use :mod:`anguilla.shapes.intrinsic`; kept in ``intrinsic`` they
made an import cycle. SI units: lengths in m, curvature in 1/m.
"""
from __future__ import annotations

import numpy as np

from anguilla.shapes import calcium, curvature
from anguilla.shapes import profiles
from anguilla.common import validation

FAMILIES = ("sine-shape", "calcium", "sine-of-curvature", "square-wave")


def family_curvature(family, amplitude, length=0.2, **muscle_options):
    """The preferred curvature kappa0(xi) (1/m) of one of the families of Fig. 7, as a callable.

    Parameters
    ----------
    family : {"sine-shape", "calcium", "sine-of-curvature", "square-wave"}
        See the module docstring.
    amplitude : float
        B, m: the lateral half-amplitude of the intrinsic shape, 0 < B < (the family's largest).
    length : float
        l, m: one period of curvature per body length.
    **muscle_options
        For ``"calcium"`` only: ``spike_rate``, ``duty_cycle``, ``burst_frequency`` of
        :class:`anguilla.shapes.calcium.MuscleActivation`.
    """
    validation.choice("family", family, FAMILIES)
    length = validation.real("length", length, 0.0, low_open=True)
    if muscle_options and family != "calcium":
        raise ValueError(f"options {sorted(muscle_options)} apply to family = 'calcium' only")
    if family == "sine-shape":
        return curvature.SineCurvature(amplitude, length).intrinsic
    if family == "calcium":
        act = calcium.MuscleActivation(length, amplitude=amplitude, **muscle_options)
        return lambda xi: act(np.asarray(xi, float), 0.0)
    profile = profiles.Profile(family, amplitude, length)
    # mirrored (y0 -> -y0: the same shape) so that every family has the sine's phase, kappa < 0
    # on the first half period, and Fig. 7's rows can be laid over each other
    return lambda xi: -profile(np.asarray(xi, float))[1]

"""Intrinsic shapes from a preferred curvature (Sect. 3.2, Figs. 6-7): a leaf of the package.

A rod that exactly follows its preferred curvature kappa(s, t) = kappa0(s - u t) has, in the
travelling-wave variable xi = s - u t, the tangent angle phi0(xi) = phi_c + int_0^xi kappa0 and
the centreline (x0, y0)(xi) = int_0^xi (cos phi0, sin phi0): the *intrinsic shape* of Figs. 6-7.
The constant phi_c fixes the direction of the body: we choose it so that the chord of one period
of the shape lies along +x, i.e. int sin(phi0) = 0 over the period, which makes y0(x) periodic in
x with wavelength lambda = int cos(phi0) (the x-extent of one period; eq. 14 for a sine).

The four curvature families of Fig. 7 are in :mod:`anguilla.shapes.families`, above the activations
that produce them; this module depends on nothing but :mod:`anguilla.common.validation`, so that
activations and muscles can use it (anguilla/__init__.py lists the layers).

SI units: lengths in m, curvature in 1/m, angles in rad.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anguilla.common import validation



@dataclass(frozen=True)
class IntrinsicShape:
    """One period of an intrinsic shape, sampled at arc lengths ``xi`` (SI units)."""

    xi: np.ndarray  #: travelling-wave arc length xi = s - u t, m
    kappa: np.ndarray  #: preferred curvature kappa0(xi), 1/m
    phi: np.ndarray  #: tangent angle phi0(xi), rad (chord of the period along +x)
    x: np.ndarray  #: centreline x0(xi), m (x0(0) = 0)
    y: np.ndarray  #: centreline y0(xi), m (centred: max y0 = -min y0)

    @property
    def amplitude(self):
        """B: half the lateral extent of the centreline, m."""
        return 0.5 * float(np.ptp(self.y))

    @property
    def wavelength(self):
        """lambda: the x-extent of the period (the shape's wavelength in the inertial frame), m."""
        return float(self.x[-1] - self.x[0])

    @property
    def arc_length(self):
        """Length of the sampled centreline (sum of chords), m: equals the period's arc length."""
        return float(np.sum(np.hypot(np.diff(self.x), np.diff(self.y))))


def _cumulative_trapezoid(f, dx):
    return np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * dx)])


def shape_from_curvature(curvature, length, *, points=4001, align="chord"):
    """Integrate a preferred curvature to its tangent angle and intrinsic shape (Figs. 6-7).

    Parameters
    ----------
    curvature : callable or array_like
        kappa0(xi) in 1/m: a callable of an array of arc lengths (m), or its values on the uniform
        grid ``np.linspace(0, length, points)``.
    length : float
        The arc length of the period to integrate over, m (one body length l in the paper).
    points : int
        Number of grid points (the trapezoid rule's error falls as 1/points^2; discontinuities
        of kappa, as in the square wave, only cost accuracy if they fall between grid points).
    align : {"chord", "mean"}
        How the body is turned: ``"chord"`` (default) puts the chord of the period along +x, so
        that y0(x) of a periodic curvature is periodic in x; ``"mean"`` makes the tangent angle
        zero-mean (the body's mean direction along x), a convention for curvatures that are not
        periodic over ``length``, such as a tapered rod's (:func:`anguilla.shapes.curvature.intrinsic_amplitude`).

    Returns
    -------
    IntrinsicShape
    """
    length = validation.real("length", length, 0.0, low_open=True)
    points = validation.integer("points", points, 3, 10_000_000)
    xi = np.linspace(0.0, length, points)
    kappa = np.asarray(curvature(xi) if callable(curvature) else curvature, float)
    if kappa.shape != xi.shape:
        raise ValueError(f"curvature has shape {kappa.shape}; it must have shape ({points},), "
                         "the grid np.linspace(0, length, points)")
    validation.real_array("curvature", kappa)
    validation.choice("align", align, ("chord", "mean"))
    dx = xi[1] - xi[0]
    phi = _cumulative_trapezoid(kappa, dx)
    if align == "chord":
        phi -= np.arctan2(_cumulative_trapezoid(np.sin(phi), dx)[-1],
                          _cumulative_trapezoid(np.cos(phi), dx)[-1])
    else:
        phi -= np.mean(phi)
    x = _cumulative_trapezoid(np.cos(phi), dx)
    y = _cumulative_trapezoid(np.sin(phi), dx)
    y -= 0.5 * (y.max() + y.min())
    return IntrinsicShape(xi, kappa, phi, x, y)

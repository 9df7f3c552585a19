"""The prescribed shapes of Sect. 4.1 (Fig. 7, Fig. 8): travelling tangent-angle profiles.

The tangent angle is a travelling wave of a fixed profile, phi(s, t) = Phi(s - u t), with Phi
periodic in arc length with period l (one wave per body length) and of zero mean. Three profiles,
each scaled so that the centreline's lateral half-amplitude is B:

- ``"sine"``: the sine y = B sin(2 pi x / lambda) itself (Taylor's shape, eq. 12);
- ``"sine-of-curvature"``: kappa = K sin(2 pi zeta / l), Phi = -(K l / 2 pi) cos(2 pi zeta / l);
- ``"square-wave"``: kappa = K sign(sin(2 pi zeta / l)), Phi a triangle wave.

The shapes are used by the prescribed-shape route of the simulator
(:mod:`anguilla.simulator.prescribed`, eqs. 88-89) and by the curvature families of Fig. 7
(:mod:`anguilla.shapes.families`). SI units: lengths in m, curvature in 1/m.
"""
from __future__ import annotations

import numpy as np
from scipy import optimize

from anguilla.shapes import curvature
from anguilla.common import validation
from anguilla.common.choices import PRESCRIBED_SHAPES

SHAPES = PRESCRIBED_SHAPES
_K_MAX = {}  # (shape, length) -> K of the largest amplitude, computed once


class Profile:
    """Phi(zeta) and its derivative kappa(zeta) for one of :data:`SHAPES`, amplitude B (SI)."""

    def __init__(self, shape, amplitude, length):
        validation.choice("prescribed_shape", shape, SHAPES)
        self.shape = shape
        self.length = validation.real("length", length, 0.0, low_open=True)
        self.amplitude = validation.real("amplitude", amplitude, 0.0, length / 4, high_open=True)
        self.omega = 2 * np.pi / self.length
        if shape == "sine":
            self._sine = curvature.SineCurvature(self.amplitude, self.length)
            self.K = None
        else:
            self._sine = None
            self.K = self._scale_to_amplitude()

    def _raw(self, zeta, K):
        w = self.omega
        if self.shape == "sine-of-curvature":
            return -(K / w) * np.cos(w * zeta), K * np.sin(w * zeta)
        # square wave of curvature: triangle wave of slope +-K, zero mean, Phi(0) = -K l / 4
        z = np.mod(zeta, self.length)
        half = self.length / 2
        phi = np.where(z < half, -K * self.length / 4 + K * z, K * self.length / 4 - K * (z - half))
        return phi, K * np.where(z < half, 1.0, -1.0)

    def _half_amplitude(self, K):
        z = np.linspace(0, self.length, 20001)
        phi = self._raw(z, K)[0]
        s = np.sin(phi)
        y = np.concatenate([[0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(z))])
        return 0.5 * (y.max() - y.min())

    def _K_max(self):
        """The K of largest lateral amplitude: B(K) grows on [0, K_max], then the shape curls."""
        key = (self.shape, self.length)
        if key not in _K_MAX:
            # |Phi| reaches pi at K = pi omega (sine of curvature) or 4 pi / l (square wave)
            top = np.pi * self.omega if self.shape == "sine-of-curvature" else 4 * np.pi / self.length
            Ks = np.linspace(0.01, 0.99, 99) * top
            amps = [self._half_amplitude(K) for K in Ks]
            _K_MAX[key] = float(Ks[max(int(np.argmax(amps)), 1)])
        return _K_MAX[key]

    def max_amplitude(self):
        """The largest lateral half-amplitude B this profile reaches, m."""
        return self._half_amplitude(self._K_max()) if self._sine is None else self.length / 4

    def _scale_to_amplitude(self):
        if self.amplitude == 0:
            return 0.0
        B_max = self.max_amplitude()
        if self.amplitude >= B_max:
            raise ValueError(f"amplitude = {self.amplitude!r} is out of range for the {self.shape} "
                             f"profile: allowed [0, {B_max:.6g}) m at length {self.length!r} m")
        return optimize.brentq(lambda K: self._half_amplitude(K) - self.amplitude, 1e-12,
                               self._K_max(), xtol=1e-14)

    def _sine_series(self):
        """Fourier coefficients (in zeta) of Phi, Phi' = kappa0 and Phi'' of the sine profile."""
        c = self._sine._coeffs
        k = np.arange(c.size)
        w = self.omega
        phi = np.zeros_like(c)
        phi[1:] = c[1:] / (1j * w * k[1:])  # Phi is the zero-mean integral of kappa0
        return k, phi, c, 1j * w * k * c

    def __call__(self, zeta):
        """(Phi, dPhi/dzeta) at arc lengths zeta along the profile."""
        zeta = np.asarray(zeta, float)
        if self._sine is None:
            return self._raw(zeta, self.K)
        k, c_phi, c_kappa, _ = self._sine_series()
        e = np.exp(1j * self.omega * np.multiply.outer(zeta, k))
        return np.real(e @ c_phi), np.real(e @ c_kappa)

    def prepare(self, s):
        """An evaluator of (Phi, dPhi/dzeta) at zeta = s - u t for fixed s: f(u t)."""
        s = np.asarray(s, float)
        if self._sine is None:
            return lambda shift: self._raw(s - shift, self.K)
        k, c_phi, c_kappa, _ = self._sine_series()
        w = self.omega
        base = np.exp(1j * w * np.multiply.outer(s, k))
        cphi, ckap = base * c_phi, base * c_kappa

        def evaluate(shift):
            e = np.exp(-1j * w * k * shift)
            return np.real(cphi @ e), np.real(ckap @ e)

        return evaluate

    def grid(self, points=8192):
        """Phi, Phi' and Phi'' on a uniform grid of one period (for the compiled integrator)."""
        z = np.arange(points) * self.length / points
        if self._sine is not None:
            k, c_phi, c_kappa, c_dkappa = self._sine_series()
            e = np.exp(1j * self.omega * np.multiply.outer(z, k))
            return np.real(e @ c_phi), np.real(e @ c_kappa), np.real(e @ c_dkappa)
        phi, kappa = self._raw(z, self.K)
        if self.shape == "sine-of-curvature":
            return phi, kappa, self.K * self.omega * np.cos(self.omega * z)
        return phi, kappa, np.zeros(points)  # square wave: Phi'' is impulses, left out

    @property
    def wavelength(self):
        """lambda: the x-extent of one period of the shape, m."""
        z = np.linspace(0, self.length, 20001)
        c = np.cos(self(z)[0])
        return float(np.sum(0.5 * (c[1:] + c[:-1]) * np.diff(z)))

"""Jacobi elliptic functions and complete elliptic integrals, in the paper's modulus k.

The paper (Sect. 2.3, App. A) writes sn(u, k), K(k), ... with the **modulus** k; mpmath and
scipy take the **parameter** m = k^2. :func:`parameter` is the one place where k becomes m;
everything else in anguilla calls the functions below.

All functions use mpmath (arbitrary precision). With ``dps=None`` they take floats or numpy
arrays and return floats or float arrays (evaluated at mpmath's default 15 digits plus guard
digits, then rounded). With ``dps=n`` they evaluate at n decimal digits and return mpmath
numbers (an object array for array input), for high-precision checks.
"""
from __future__ import annotations

import mpmath
import numpy as np

from anguilla.common import validation

__all__ = ["parameter", "complementary_modulus", "ellipk", "ellipe", "nome", "sn", "cn", "dn",
           "amplitude", "ellipeinc"]

#: Working precision (decimal digits) for float results: a few guard digits above double.
FLOAT_DPS = 20


def parameter(k):
    """The parameter m = k^2 of mpmath/scipy for the modulus k of the paper (the one conversion)."""
    return k * k


def _modulus(k, *, allow_one=False):
    """Validate a modulus k in [0, 1) (or [0, 1]) and return it as an mpf or float."""
    if isinstance(k, mpmath.mpf):
        if not (0 <= k < 1 or (allow_one and k == 1)):
            raise ValueError(f"k = {k} (elliptic modulus) is out of range: allowed "
                             f"[0, 1{']' if allow_one else ')'}")
        return k
    return validation.real("k (elliptic modulus)", k, 0.0, 1.0, high_open=not allow_one)


def _apply(func, x, dps):
    """Evaluate func(mpf) elementwise on x; float output if dps is None."""
    if dps is None:
        with mpmath.workdps(FLOAT_DPS):
            if np.ndim(x) == 0:
                return float(func(mpmath.mpf(float(x)) if not isinstance(x, mpmath.mpf) else x))
            arr = np.asarray(x, dtype=float)
            return np.frompyfunc(lambda v: float(func(mpmath.mpf(v))), 1, 1)(arr).astype(float)
    dps = validation.integer("dps", dps, 15, 10000)
    with mpmath.workdps(dps):
        if np.ndim(x) == 0:
            return +func(mpmath.mpf(x))
        return np.frompyfunc(lambda v: +func(mpmath.mpf(v)), 1, 1)(np.asarray(x, dtype=object))


def _const(func, k, dps, allow_one=False):
    k = _modulus(k, allow_one=allow_one)
    if dps is None:
        with mpmath.workdps(FLOAT_DPS):
            return float(func(parameter(mpmath.mpf(k))))
    dps = validation.integer("dps", dps, 15, 10000)
    with mpmath.workdps(dps):
        return +func(parameter(mpmath.mpf(k)))


def complementary_modulus(k, dps=None):
    """k' = sqrt(1 - k^2)."""
    return _const(lambda m: mpmath.sqrt(1 - m), k, dps, allow_one=True)


def ellipk(k, dps=None):
    """K(k) = int_0^{pi/2} (1 - k^2 sin^2 psi)^(-1/2) d psi, k in [0, 1) (Sect. 2.3)."""
    return _const(mpmath.ellipk, k, dps)


def ellipe(k, dps=None):
    """E(k) = int_0^{pi/2} (1 - k^2 sin^2 psi)^(1/2) d psi, k in [0, 1]."""
    return _const(mpmath.ellipe, k, dps, allow_one=True)


def nome(k, dps=None):
    """The elliptic nome q = exp(-pi K(k') / K(k)), k' = sqrt(1 - k^2).

    This is the correct form of eq. (67); the printed ``exp(-pi K(1-k)/K(k))`` confuses the
    complementary modulus k' = sqrt(1-k^2) (equivalently the parameter 1 - m) with 1 - k
    (see ``notebooks/2.3-cnoidal-waves-melnikov.ipynb``).
    """
    return _const(lambda m: mpmath.qfrom(m=m), k, dps)


def _jacobi(kind, u, k, dps):
    k = _modulus(k, allow_one=True)
    m = parameter(mpmath.mpf(k))
    return _apply(lambda v: mpmath.ellipfun(kind, v, m=m), u, dps)


def sn(u, k, dps=None):
    """Jacobi sn(u, k) (modulus k in [0, 1]); u float or array."""
    return _jacobi("sn", u, k, dps)


def cn(u, k, dps=None):
    """Jacobi cn(u, k) (modulus k in [0, 1]); u float or array."""
    return _jacobi("cn", u, k, dps)


def dn(u, k, dps=None):
    """Jacobi dn(u, k) (modulus k in [0, 1]); u float or array."""
    return _jacobi("dn", u, k, dps)


def amplitude(u, k, dps=None):
    """Jacobi amplitude am(u, k): the angle with sin(am) = sn, cos(am) = cn, continuous in u."""
    k = _modulus(k, allow_one=True)
    m = parameter(mpmath.mpf(k))

    def am(v):
        if m == 1:  # K = inf: am(u, 1) is the Gudermannian
            return mpmath.asin(mpmath.tanh(v))
        # mpmath has no 'am'; build it from the quarter period so it is continuous in u
        K = mpmath.ellipk(m)
        j = mpmath.floor(v / (2 * K) + mpmath.mpf(1) / 2)  # nearest multiple of 2K
        r = v - 2 * K * j
        return j * mpmath.pi + mpmath.asin(mpmath.ellipfun("sn", r, m=m))

    return _apply(am, u, dps)


def ellipeinc(phi, k, dps=None):
    """Incomplete elliptic integral of the second kind E(phi, k) = int_0^phi sqrt(1-k^2 sin^2)."""
    k = _modulus(k, allow_one=True)
    m = parameter(mpmath.mpf(k))
    return _apply(lambda v: mpmath.ellipe(v, m), phi, dps)

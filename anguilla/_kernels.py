"""Compiled kernels of the rod simulator (numba): the banded solve and the SBDF2 time loop.

Why numba: one time step needs O(N) work on small arrays, for thousands of steps; in numpy the
per-call overhead of ~20 array operations dominates (about 200 us per step at N = 40), while the
compiled loop takes a few microseconds. ``python -m anguilla bench`` measures the difference.

Everything here mirrors :mod:`anguilla.rod` (which is the readable reference, in numpy); the
tests check the two against each other.

The time integrator (see :func:`run`) is the second-order semi-implicit BDF scheme ("SBDF2",
IMEX): the internal moments, linear in phi and phid with constant tridiagonal K and D, are
implicit; inertia (mass matrix and centripetal terms), drag and constraint geometry are taken
at the state extrapolated to the new time, q* = 2 q_n - q_{n-1}. The constraint forces enter
as multipliers of the velocity-level constraints at q*, so each step is *one* banded linear
solve. The first step is the first-order version (q* = q_n). The banded system is the
augmented one of anguilla.rod with the translational unknowns eliminated (see assemble):
3N - 2 unknowns and 3 bands instead of 5N - 2 and 5.
"""
from __future__ import annotations

import numpy as np
from numba import njit

BANDS = 3  # sub- and super-diagonals of the reduced system (see assemble)


@njit(cache=True)
def band_solve(band, rhs):
    """Solve A x = rhs for the banded A stored as band[i, j - i + BANDS] (no pivoting).

    A is the reduced system of :func:`assemble`: symmetric and quasi-definite (positive definite
    in the angular unknowns, negative definite in the contact forces), which has an LDL^T
    factorisation for any ordering, so Gaussian elimination without pivoting is safe.
    """
    n = rhs.shape[0]
    b = BANDS
    for k in range(n):
        inv = 1.0 / band[k, b]
        last = min(k + b, n - 1)
        for i in range(k + 1, last + 1):
            l = band[i, k - i + b] * inv
            if l != 0.0:
                for j in range(k + 1, last + 1):
                    band[i, j - i + b] -= l * band[k, j - k + b]
                rhs[i] -= l * rhs[k]
    x = rhs
    for k in range(n - 1, -1, -1):
        acc = x[k]
        last = min(k + b, n - 1)
        for j in range(k + 1, last + 1):
            acc -= band[k, j - k + b] * x[j]
        x[k] = acc / band[k, b]
    return x


@njit(cache=True)
def assemble(band, sin_phi, cos_phi, h, mass, w_diag, w_off):
    """Fill the reduced banded matrix in place (3 sub- and super-diagonals).

    It is the augmented system of anguilla.rod.solve_augmented with the translational
    accelerations eliminated, a_x,i = (r_x,i + f_i - f_{i-1}) / m_i (and the same for y):
    unknowns (phidd_i, f_i, g_i) link by link, rows
    (W phidd)_i + (h/2) sin(phi_i)(f_i + f_{i-1}) - (h/2) cos(phi_i)(g_i + g_{i-1}) = r_phi,i and
    f_{i-1}/m_i - (1/m_i + 1/m_{i+1}) f_i + f_{i+1}/m_{i+1}
      + (h/2)(sin phi_i phidd_i + sin phi_{i+1} phidd_{i+1}) = c_x,i + r_x,i/m_i - r_x,i+1/m_{i+1}
    (and for g with -cos). See :func:`reduced_rhs` for the right-hand side.
    """
    n = sin_phi.shape[0]
    b = BANDS
    band[:, :] = 0.0
    for i in range(n):
        ip = 3 * i
        hs = 0.5 * h * sin_phi[i]
        hc = 0.5 * h * cos_phi[i]
        band[ip, b] = w_diag[i]
        if i < n - 1:
            jf = ip + 1
            jg = ip + 2
            ipn = ip + 3
            band[ip, ipn - ip + b] = w_off[i]
            band[ipn, ip - ipn + b] = w_off[i]
            band[ip, jf - ip + b] = hs
            band[jf, ip - jf + b] = hs
            band[ip, jg - ip + b] = -hc
            band[jg, ip - jg + b] = -hc
            hs1 = 0.5 * h * sin_phi[i + 1]
            hc1 = 0.5 * h * cos_phi[i + 1]
            band[ipn, jf - ipn + b] = hs1
            band[jf, ipn - jf + b] = hs1
            band[ipn, jg - ipn + b] = -hc1
            band[jg, ipn - jg + b] = -hc1
            inv_sum = -(1.0 / mass[i] + 1.0 / mass[i + 1])
            band[jf, b] = inv_sum
            band[jg, b] = inv_sum
            if i < n - 2:
                couple = 1.0 / mass[i + 1]
                band[jf, jf + 3 - jf + b] = couple
                band[jf + 3, jf - (jf + 3) + b] = couple
                band[jg, jg + 3 - jg + b] = couple
                band[jg + 3, jg - (jg + 3) + b] = couple


@njit(cache=True)
def reduced_solve(band, rhs, sin_phi, cos_phi, h, mass, w_diag, w_off, rx, ry, rphi, cx, cy):
    """Solve the augmented system for given right-hand sides via the reduced banded form.

    Returns (a_x,1, a_y,1) and writes phidd into rphi's companion ``out`` -- here rphi is
    overwritten with phidd. rx, ry, cx, cy as in anguilla.rod.solve_augmented.
    """
    n = sin_phi.shape[0]
    assemble(band, sin_phi, cos_phi, h, mass, w_diag, w_off)
    for i in range(n):
        rhs[3 * i] = rphi[i]
        if i < n - 1:
            rhs[3 * i + 1] = cx[i] + rx[i] / mass[i] - rx[i + 1] / mass[i + 1]
            rhs[3 * i + 2] = cy[i] + ry[i] / mass[i] - ry[i + 1] / mass[i + 1]
    sol = band_solve(band, rhs)
    for i in range(n):
        rphi[i] = sol[3 * i]
    f0 = sol[1] if n > 1 else 0.0
    g0 = sol[2] if n > 1 else 0.0
    return (rx[0] + f0) / mass[0], (ry[0] + g0) / mass[0]


@njit(cache=True)
def node_velocities(h, vx1, vy1, sin_phi, cos_phi, phid, vx, vy):
    n = sin_phi.shape[0]
    vx[0] = vx1
    vy[0] = vy1
    for i in range(n - 1):
        vx[i + 1] = vx[i] - 0.5 * h * (sin_phi[i] * phid[i] + sin_phi[i + 1] * phid[i + 1])
        vy[i + 1] = vy[i] + 0.5 * h * (cos_phi[i] * phid[i] + cos_phi[i + 1] * phid[i + 1])


@njit(cache=True)
def taylor_drag(vx, vy, sin_phi, cos_phi, radius, rho_f, mu, cn, wx, wy):
    """Taylor's drag (9)-(11) per unit length at the midpoints; W = -F_N n - F_T t."""
    for i in range(sin_phi.shape[0]):
        c = cos_phi[i]
        s = sin_phi[i]
        vn = -s * vx[i] + c * vy[i]
        vt = c * vx[i] + s * vy[i]
        a = radius[i]
        avn = abs(vn)
        fn = rho_f * a * cn * avn * vn + np.sqrt(8.0 * rho_f * a * mu * avn) * vn
        ft = 2.7 * np.sqrt(2.0 * rho_f * a * mu * avn) * vt
        wx[i] = fn * s - ft * c
        wy[i] = -fn * c - ft * s


@njit(cache=True)
def _sbdf_step(h, mass, inertia, EI, delta, c, sin_s, cos_s, vphis, hx, hy, hphi_v, hphi_q,
               kappa, wx, wy, band, rhs, vx_nodes, vy_nodes, w_diag, w_off, out, rx, ry, zero):
    """One linear solve of the (S)BDF step for the new reduced velocities.

    Solves [M + c D + c^2 K, G*^T; G*, 0] [V'; mu] = [M V_hist - c K phi_hist + c (F* - M a_c*); 0]
    with everything geometric at the extrapolated state (angles given by sin_s, cos_s; rates
    vphis), V_hist the midpoint velocities of the reduced history velocity (hx, hy, hphi_v) and
    phi_hist = hphi_q. Writes the new angular rates into ``out``; returns the new (V'_x1, V'_y1).
    """
    n = sin_s.shape[0]
    for i in range(n):
        w_diag[i] = inertia[i]
    for i in range(n - 1):
        kd = EI[i] / h
        dd = delta[i] / h
        extra = c * dd + c * c * kd
        w_diag[i] += extra
        w_diag[i + 1] += extra
        w_off[i] = -extra
    # history velocities of the midpoints, at the extrapolated geometry
    node_velocities(h, hx, hy, sin_s, cos_s, hphi_v, vx_nodes, vy_nodes)
    # centripetal accelerations at the extrapolated state; right-hand sides of the x, y rows
    acx = 0.0
    acy = 0.0
    for i in range(n):
        if i > 0:
            w2a = vphis[i - 1] * vphis[i - 1]
            w2b = vphis[i] * vphis[i]
            acx -= 0.5 * h * (cos_s[i - 1] * w2a + cos_s[i] * w2b)
            acy -= 0.5 * h * (sin_s[i - 1] * w2a + sin_s[i] * w2b)
        rx[i] = mass[i] * vx_nodes[i] + c * (h * wx[i] - mass[i] * acx)
        ry[i] = mass[i] * vy_nodes[i] + c * (h * wy[i] - mass[i] * acy)
        # phi rows: J phid_hist - c (K phi_hist)_i + c (kappa torques)_i
        r = inertia[i] * hphi_v[i]
        if i < n - 1:
            r += c * EI[i] * ((hphi_q[i + 1] - hphi_q[i]) / h - kappa[i])
        if i > 0:
            r -= c * EI[i - 1] * ((hphi_q[i] - hphi_q[i - 1]) / h - kappa[i - 1])
        out[i] = r
    for i in range(n - 1):
        zero[i] = 0.0
    return reduced_solve(band, rhs, sin_s, cos_s, h, mass, w_diag, w_off, rx, ry, out, zero, zero)


@njit(cache=True)
def _hermite(grid0, grid1, dz, z):
    """Cubic Hermite interpolation at z of a periodic function with values grid0, slopes grid1."""
    m = grid0.shape[0]
    x = z / dz
    i0 = int(x)
    if i0 >= m:
        i0 = m - 1
    u = x - i0
    i1 = (i0 + 1) % m
    u2 = u * u
    u3 = u2 * u
    return ((2 * u3 - 3 * u2 + 1) * grid0[i0] + (u3 - 2 * u2 + u) * dz * grid1[i0]
            + (-2 * u3 + 3 * u2) * grid0[i1] + (u3 - u2) * dz * grid1[i1])


@njit(cache=True)
def kappa_at(kappa, t, s_joints, grid0, grid1, period_length, wave_speed, scale, mean):
    """kappa(s_j, t) = scale_j kappa0(s_j - u t) + mean by cubic Hermite interpolation of kappa0.

    grid0/grid1 hold kappa0 and d kappa0/d zeta on a uniform periodic grid (from the exact
    Fourier series), so the interpolation error is O(dzeta^4), negligible at 4096 points.
    """
    dz = period_length / grid0.shape[0]
    for j in range(s_joints.shape[0]):
        z = (s_joints[j] - wave_speed * t) % period_length
        val = _hermite(grid0, grid1, dz, z)
        kappa[j] = scale[j] * val + mean


@njit(cache=True)
def run(h, mass, inertia, EI, delta, radius, fluid, rho_f, mu, cn, dt, n_steps, sample_every,
        q_start, v_start, q_prev, v_prev, has_prev, t0, kappa_table, s_joints, grid0, grid1,
        period_length, wave_speed, scale, mean, soft, t_out, q_out, v_out):
    """March n_steps of SBDF2 from (q_start, v_start) at time t0; sample every k steps.

    With ``has_prev`` the previous step's state (q_prev, v_prev) continues the BDF2 history;
    otherwise the first step is BDF1. The preferred curvature at the joints is interpolated from
    the kappa0 grid (grid0, grid1; see :func:`kappa_at`) if grid0 is not empty, else read from
    kappa_table[j] at time t0 + j dt. Writes the sampled reduced states (x1, y1, phi...) into
    q_out and v_out, the start state first; returns the number of samples written, a status
    (0 ok, 1 non-finite state, 2 softened stiffness not positive) and the last two states.

    ``soft`` (one entry per joint, zero without softening) is h^2 / (4 alpha b) of the softening
    terms (42), see anguilla.simulation: EI -> EI (1 - soft |kappa|) and kappa -> kappa / (1 -
    soft |kappa|), which leaves the active moment EI kappa unchanged.
    """
    n = q_start.shape[0] - 2
    size = 3 * n - 2
    band = np.zeros((size, 2 * BANDS + 1))
    rhs = np.zeros(size)
    vxn = np.zeros(n)
    vyn = np.zeros(n)
    wx = np.zeros(n)
    wy = np.zeros(n)
    vx_nodes = np.zeros(n)
    vy_nodes = np.zeros(n)
    w_diag = np.zeros(n)
    w_off = np.zeros(max(n - 1, 1))
    sin_s = np.zeros(n)
    cos_s = np.zeros(n)
    kappa = np.zeros(n - 1)
    rx = np.zeros(n)
    ry = np.zeros(n)
    zero = np.zeros(max(n - 1, 1))
    q = q_start.copy()
    v = v_start.copy()
    qo = q_prev.copy()
    vo = v_prev.copy()
    qs = np.zeros(n + 2)
    vs = np.zeros(n + 2)
    hv = np.zeros(n + 2)
    hq = np.zeros(n + 2)
    nv = np.zeros(n + 2)
    nphid = np.zeros(n)
    use_grid = grid0.shape[0] > 0
    softening = False
    for j in range(soft.shape[0]):
        if soft[j] != 0.0:
            softening = True
    EIs = EI.copy()
    kap = np.zeros(n - 1)
    t_out[0] = t0
    q_out[0, :] = q
    v_out[0, :] = v
    k = 1
    for step in range(n_steps):
        first = step == 0 and not has_prev
        if first:
            c = dt
            for i in range(n + 2):
                qs[i] = q[i]
                vs[i] = v[i]
                hv[i] = v[i]
                hq[i] = q[i]
        else:
            c = 2.0 * dt / 3.0
            for i in range(n + 2):
                qs[i] = 2.0 * q[i] - qo[i]
                vs[i] = 2.0 * v[i] - vo[i]
                hv[i] = (4.0 * v[i] - vo[i]) / 3.0
                hq[i] = (4.0 * q[i] - qo[i]) / 3.0
        for i in range(n):
            sin_s[i] = np.sin(qs[i + 2])
            cos_s[i] = np.cos(qs[i + 2])
        if fluid:
            node_velocities(h, vs[0], vs[1], sin_s, cos_s, vs[2:], vxn, vyn)
            taylor_drag(vxn, vyn, sin_s, cos_s, radius, rho_f, mu, cn, wx, wy)
        if use_grid:
            kappa_at(kappa, t0 + (step + 1) * dt, s_joints, grid0, grid1, period_length,
                     wave_speed, scale, mean)
        else:
            kappa[:] = kappa_table[step + 1]
        if softening:
            for j in range(n - 1):
                factor = 1.0 - soft[j] * abs(kappa[j])
                if factor <= 0.0:
                    return k, 2, q, v, qo, vo
                EIs[j] = EI[j] * factor
                kap[j] = kappa[j] / factor
        else:
            for j in range(n - 1):
                kap[j] = kappa[j]
        nvx, nvy = _sbdf_step(h, mass, inertia, EIs, delta, c, sin_s, cos_s, vs[2:], hv[0], hv[1],
                              hv[2:], hq[2:], kap, wx, wy, band, rhs, vx_nodes, vy_nodes,
                              w_diag, w_off, nphid, rx, ry, zero)
        nv[0] = nvx
        nv[1] = nvy
        nv[2:] = nphid
        ok = True
        for i in range(n + 2):
            # positions: BDF1 q' = q + dt v', BDF2 q' = (4 q - q_old)/3 + c v'
            if first:
                newq = q[i] + dt * nv[i]
            else:
                newq = (4.0 * q[i] - qo[i]) / 3.0 + c * nv[i]
            qo[i] = q[i]
            vo[i] = v[i]
            q[i] = newq
            v[i] = nv[i]
            if not (np.isfinite(newq) and np.isfinite(nv[i])):
                ok = False
        if not ok:
            return k, 1, q, v, qo, vo
        if (step + 1) % sample_every == 0:
            t_out[k] = t0 + (step + 1) * dt
            q_out[k, :] = q
            v_out[k, :] = v
            k += 1
    return k, 0, q, v, qo, vo


@njit(cache=True)
def _prescribed_accel(t, Vx, Vy, h, mass, radius, rho_f, mu, cn, fluid, s_nodes, g0, g1, g2,
                      period_length, wave_speed, phi, phid, sn, cs, vx, vy, wx, wy):
    """Mass-centre acceleration (88)-(89) of the prescribed travelling shape at time t."""
    n = s_nodes.shape[0]
    dz = period_length / g0.shape[0]
    for i in range(n):
        z = (s_nodes[i] - wave_speed * t) % period_length
        phi[i] = _hermite(g0, g1, dz, z)
        phid[i] = -wave_speed * _hermite(g1, g2, dz, z)
        sn[i] = np.sin(phi[i])
        cs[i] = np.cos(phi[i])
    if not fluid:
        return 0.0, 0.0
    node_velocities(h, 0.0, 0.0, sn, cs, phid, vx, vy)
    total = 0.0
    mvx = 0.0
    mvy = 0.0
    for i in range(n):
        total += mass[i]
        mvx += mass[i] * vx[i]
        mvy += mass[i] * vy[i]
    for i in range(n):  # absolute velocities: mass centre + relative
        vx[i] += Vx - mvx / total
        vy[i] += Vy - mvy / total
    taylor_drag(vx, vy, sn, cs, radius, rho_f, mu, cn, wx, wy)
    fx = 0.0
    fy = 0.0
    for i in range(n):
        fx += h * wx[i]
        fy += h * wy[i]
    return fx / total, fy / total


@njit(cache=True)
def run_prescribed(h, mass, radius, rho_f, mu, cn, fluid, s_nodes, g0, g1, g2, period_length,
                   wave_speed, dt, n_steps, sample_every, V0, t_out, X_out, V_out):
    """RK4 on the mass centre (X, V) of a rod with a prescribed travelling shape (Sect. 4.1).

    g0, g1, g2: Phi, Phi' and Phi'' on a uniform periodic grid of one wavelength of arc length;
    Phi and Phi' are interpolated by cubic Hermite polynomials. Writes the samples of X and V.
    """
    n = s_nodes.shape[0]
    phi = np.zeros(n)
    phid = np.zeros(n)
    sn = np.zeros(n)
    cs = np.zeros(n)
    vx = np.zeros(n)
    vy = np.zeros(n)
    wx = np.zeros(n)
    wy = np.zeros(n)
    X = 0.0
    Y = 0.0
    Vx = V0[0]
    Vy = V0[1]
    t_out[0] = 0.0
    X_out[0, 0] = X
    X_out[0, 1] = Y
    V_out[0, 0] = Vx
    V_out[0, 1] = Vy
    k = 1
    for step in range(n_steps):
        t = step * dt
        a1x, a1y = _prescribed_accel(t, Vx, Vy, h, mass, radius, rho_f, mu, cn, fluid, s_nodes, g0,
                                     g1, g2, period_length, wave_speed, phi, phid, sn, cs, vx, vy, wx, wy)
        a2x, a2y = _prescribed_accel(t + dt / 2, Vx + dt / 2 * a1x, Vy + dt / 2 * a1y, h, mass,
                                     radius, rho_f, mu, cn, fluid, s_nodes, g0, g1, g2, period_length,
                                     wave_speed, phi, phid, sn, cs, vx, vy, wx, wy)
        a3x, a3y = _prescribed_accel(t + dt / 2, Vx + dt / 2 * a2x, Vy + dt / 2 * a2y, h, mass,
                                     radius, rho_f, mu, cn, fluid, s_nodes, g0, g1, g2, period_length,
                                     wave_speed, phi, phid, sn, cs, vx, vy, wx, wy)
        a4x, a4y = _prescribed_accel(t + dt, Vx + dt * a3x, Vy + dt * a3y, h, mass, radius, rho_f,
                                     mu, cn, fluid, s_nodes, g0, g1, g2, period_length, wave_speed,
                                     phi, phid, sn, cs, vx, vy, wx, wy)
        X += dt * Vx + dt * dt / 6 * (a1x + a2x + a3x)
        Y += dt * Vy + dt * dt / 6 * (a1y + a2y + a3y)
        Vx += dt / 6 * (a1x + 2 * a2x + 2 * a3x + a4x)
        Vy += dt / 6 * (a1y + 2 * a2y + 2 * a3y + a4y)
        if (step + 1) % sample_every == 0:
            t_out[k] = t + dt
            X_out[k, 0] = X
            X_out[k, 1] = Y
            V_out[k, 0] = Vx
            V_out[k, 1] = Vy
            k += 1
    return k

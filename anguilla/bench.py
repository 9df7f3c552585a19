"""``python -m anguilla bench``: speed of the rod simulator, measured against a baseline.

Prints one table. Rows: the base case (N = 40, B = 2.5 cm, 10 s of swimming) and N = 20 ... 320,
each with the wall time (best of ``repeats``), the cost per simulated second, MAS and its error
against a run at a quarter of the time step (the SBDF2 error falls as dt^2, so this is close to
the dt -> 0 limit), and the speed-up over the baseline. The baseline, measured in the same
process, is the straightforward one: scipy's ``solve_ivp`` RK45 (rtol 1e-6) on the literal
dense Appendix-B equations in numpy (:func:`anguilla.rod.accelerations_appendix_b`). The
equations are stiff (internal damping gives eigenvalues near -1e5 1/s at N = 40), so RK45 needs
tiny steps; it is timed over ``baseline_time`` simulated seconds and its cost per simulated
second extrapolated (it is linear in time for a fixed-stability-limited step), unless
``--full-baseline`` runs it over the whole 10 s.

The first call in a fresh process (loading numba's cached machine code, or compiling it once
after an install) is timed in a subprocess.
"""
from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
from scipy import integrate

from anguilla import activation, body as bodymod, rod, simulation


def _best(fn, repeats):
    best = np.inf
    out = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def baseline(n_links=40, t_end=0.5, amplitude=0.025):
    """Wall time and result of RK45 on the literal Appendix-B equations over t_end seconds."""
    body = bodymod.make_body(n_links=n_links)
    curv = activation.sine_activation(amplitude, body)
    law = simulation.taylor_drag_law(body)
    ev = curv.prepare(body.s_joints)
    q0, v0 = simulation._initial_state(body, curv, None)
    n = n_links

    def rhs(t, y):
        q, v = y[: n + 2], y[n + 2:]
        ax, ay, aphi = rod.accelerations_appendix_b(body, q[2:], v[2:], v[0], v[1], ev(t)[0], law, t)
        return np.concatenate([v, [ax, ay], aphi])

    t0 = time.perf_counter()
    sol = integrate.solve_ivp(rhs, (0.0, t_end), np.concatenate([q0, v0]), method="RK45",
                              rtol=1e-6, atol=1e-9, t_eval=np.arange(0, t_end + 1e-9, 1e-3))
    wall = time.perf_counter() - t0
    return wall, sol


def spectrum(n_links=40, amplitude=0.025, t=0.3):
    """Eigenvalues of the linearised right-hand side y' = (v, a(q, v)) of the base case.

    The Jacobian is formed by central differences of :func:`anguilla.rod.accelerations` at the
    state of a short run (t seconds from rest), so that the drag is linearised about a moving
    rod. Returns the eigenvalues (1/s).
    """
    res = simulation.simulate(n_links=n_links, amplitude=amplitude, t_end=t)
    body = res.body
    law = res.body_force
    kappa = res.curvature.prepare(body.s_joints)(res.t[-1])[0]
    y0 = np.concatenate([[res.x1[-1], res.y1[-1]], res.phi[-1], [res.vx1[-1], res.vy1[-1]], res.phid[-1]])
    n = n_links

    def f(y):
        q, v = y[: n + 2], y[n + 2:]
        ax, ay, aphi = rod.accelerations(body, q[2:], v[2:], v[0], v[1], kappa, law, res.t[-1])
        return np.concatenate([v, [ax, ay], aphi])

    jac = np.empty((2 * n + 4, 2 * n + 4))
    for j in range(2 * n + 4):
        step = 1e-7 * max(1.0, abs(y0[j]))
        e = np.zeros_like(y0)
        e[j] = step
        jac[:, j] = (f(y0 + e) - f(y0 - e)) / (2 * step)
    return np.linalg.eigvals(jac)


def first_call_seconds():
    code = "import anguilla; anguilla.simulate(t_end=0.01)"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - t0


def run(sizes=(20, 40, 80, 160, 320), t_end=10.0, repeats=3, baseline_time=0.5,
        full_baseline=False, stream=sys.stdout):
    """Run the benchmark and print the table; returns the rows as dicts."""
    def say(text=""):
        print(text, file=stream, flush=True)

    say(f"anguilla bench: base case B = 2.5 cm, {t_end:g} s simulated, SBDF2 dt = 0.5 ms "
        f"(best of {repeats})")
    first = first_call_seconds()
    say(f"first call in a fresh process (import + numba cache load + 10 ms run): {first:.2f} s")
    for n in (40, 160):
        ev = spectrum(n_links=n)
        say(f"spectrum of the linearised equations, N = {n}: most negative real part "
            f"{ev.real.min():.3g} 1/s, largest |imaginary part| {np.abs(ev.imag).max():.3g} rad/s, "
            f"largest positive real part {max(ev.real.max(), 0):.3g} 1/s  -> stiff: the internal "
            "moments are integrated implicitly")
    wall_b, sol = baseline(t_end=t_end if full_baseline else baseline_time)
    per_s_base = wall_b / sol.t[-1]
    base_mas = float("nan")
    if full_baseline and sol.success:
        n = 40
        body = bodymod.make_body(n_links=n)
        x, y = rod.positions(body.h, sol.y[0], sol.y[1], sol.y[2:n + 2].T)
        com = np.stack([x @ body.mass, y @ body.mass], -1) / body.total_mass
        base_mas = float(np.linalg.norm(com[-1] - com[-501]) / (0.5 * 0.4))
    say(f"baseline: solve_ivp RK45 (rtol 1e-6) on the dense Appendix-B equations, N = 40: "
        f"{wall_b:.2f} s for {sol.t[-1]:g} s simulated = {per_s_base:.1f} s per simulated second"
        + ("" if full_baseline else " (extrapolated to the full run)"))
    say()
    head = (f"{'N':>4} | {'wall (s)':>9} | {'s per sim. s':>12} | {'cost / N=40':>11} | "
            f"{'MAS':>8} | {'MAS error':>9} | {'speed-up vs baseline':>20}")
    say(head)
    say("-" * len(head))
    rows = []
    ref40 = None
    for n in sizes:
        wall, res = _best(lambda: simulation.simulate(n_links=n, t_end=t_end), repeats)
        fine = simulation.simulate(n_links=n, t_end=t_end, dt=1.25e-4)
        per_s = wall / t_end
        if n == 40:
            ref40 = per_s
        rows.append(dict(n_links=n, wall=wall, per_second=per_s, mas=res.mas,
                         mas_error=res.mas - fine.mas))
    for row in rows:
        ratio = row["per_second"] / ref40 if ref40 else float("nan")
        speedup = per_s_base / rows[[r["n_links"] for r in rows].index(40)]["per_second"] \
            if row["n_links"] == 40 else float("nan")
        row["speedup"] = speedup
        say(f"{row['n_links']:4d} | {row['wall']:9.3f} | {row['per_second']:12.4f} | {ratio:11.2f} | "
            f"{row['mas']:8.5f} | {row['mas_error']:+9.1e} | "
            + (f"{speedup:19.0f}x" if np.isfinite(speedup) else f"{'':>20}"))
    if np.isfinite(base_mas):
        say(f"baseline MAS (N = 40): {base_mas:.5f}")
    say()
    say("targets (issue 3): base case <= 0.3 s wall with MAS within 1e-3 of converged; cost per "
        "simulated second ~linear in N up to 320; first call within a few seconds")
    return rows

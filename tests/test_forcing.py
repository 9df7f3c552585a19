"""Forcings (anguilla.fluids.forcing): compiled external forces summed by the stepper."""
import numba
import numpy as np
import pytest

import anguilla
from anguilla.analysis import energetics
from anguilla.fluids import forcing, resistive
from anguilla.rod import body as bodymod


def test_a_uniform_current_carries_the_swimmer_galilean_invariance():
    body_kw = dict(n_links=20, t_end=0.5)
    still = anguilla.simulate(**body_kw)
    drag = resistive.TaylorDrag.for_body(still.body)
    U = np.array([0.05, -0.02])
    q0 = np.concatenate([[still.x1[0], still.y1[0]], still.phi[0]])
    v0 = np.concatenate([U, np.zeros(20)])
    carried = anguilla.simulate(fluid=forcing.UniformCurrent(drag, U), initial_state={"q": q0, "v": v0},
                                **body_kw)
    shift = carried.com - U[None, :] * carried.t[:, None]
    assert np.max(np.abs(shift - still.com)) < 1e-9 * 0.2
    zero = anguilla.simulate(fluid=forcing.UniformCurrent(drag, (0.0, 0.0)), **body_kw)
    assert np.array_equal(zero.phi, still.phi)  # no current: exactly Taylor's drag


def test_the_reactive_model_in_a_current_is_refused():
    body = anguilla.simulate(n_links=10, t_end=0.01).body
    with pytest.raises(ValueError, match="Lighthill's model in still water"):
        anguilla.simulate(fluid=forcing.UniformCurrent(resistive.TaylorDrag.for_body(body), (0.1, 0.0)),
                          hydrodynamics="resistive+reactive", n_links=10, t_end=0.1)
    with pytest.raises(ValueError, match=r"velocity = .* must be a pair"):
        forcing.UniformCurrent(resistive.TaylorDrag.for_body(body), (0.1, 0.0, 0.0))


# --- the fluid seam: a forcing defined only here, through the protocol of anguilla.fluids.forcing ---

@numba.njit(forcing.SIGNATURE)
def _linear_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    # a linear resistive drag, -h (c_t v_t t + c_n v_n n) on each link (no library code)
    h, ct, cn = params[0], params[1], params[2]
    for i in range(vx.shape[0]):
        vt = cos_phi[i] * vx[i] + sin_phi[i] * vy[i]
        vn = -sin_phi[i] * vx[i] + cos_phi[i] * vy[i]
        fx[i] -= h * (ct * vt * cos_phi[i] - cn * vn * sin_phi[i])
        fy[i] -= h * (ct * vt * sin_phi[i] + cn * vn * cos_phi[i])


class _LinearDrag(forcing.Forcing):
    """Resistive-force theory at zero Reynolds number: drag coefficients c_t, c_n per unit length (N s/m^2)."""

    kernel = _linear_kernel

    def __init__(self, tangential, normal):
        self.tangential, self.normal = tangential, normal

    def parameters(self, body):
        return np.array([body.h, self.tangential, self.normal])

    def link_forces(self, body, t, x, y, vx, vy, phi, phid):
        c, s = np.cos(phi), np.sin(phi)
        vt, vn = c * vx + s * vy, -s * vx + c * vy
        return (-body.h * (self.tangential * vt * c - self.normal * vn * s),
                -body.h * (self.tangential * vt * s + self.normal * vn * c), np.zeros_like(vx))


def test_a_forcing_written_outside_the_library_runs_compiled_and_on_scipy_and_they_agree():
    drag = _LinearDrag(0.5, 1.0)
    with pytest.warns(anguilla.AccuracyWarning, match="shorter than one activation period"):
        compiled = anguilla.simulate(fluid=drag, n_links=10, t_end=0.3, dt=1.0e-5)
    with pytest.warns(anguilla.AccuracyWarning, match="shorter than one activation period"):
        reference = anguilla.simulate(fluid=drag, n_links=10, t_end=0.3, method="BDF", rtol=1e-10, atol=1e-13)
    assert compiled.steps["accepted"] > 0 and reference.steps is None  # the compiled loop, and scipy's
    np.testing.assert_allclose(compiled.phi, reference.phi, rtol=0, atol=1e-6)  # rad
    np.testing.assert_allclose(compiled.x1, reference.x1, rtol=0, atol=1e-6)  # m
    np.testing.assert_allclose(compiled.y1, reference.y1, rtol=0, atol=1e-6)


def test_a_forcing_written_outside_the_library_closes_the_energy_balance():
    drag = _LinearDrag(0.5, 1.0)
    run = anguilla.simulate(fluid=drag, n_links=20, t_end=1.0)
    e = run.energetics()
    # the power to the fluid is the protocol's default: -<link forces . velocities>
    assert e.power_to_fluid > 0 and abs(e.balance_residual) < 1e-4
    assert np.isnan(e.least_power)  # Taylor's least work belongs to Taylor's drag only
    # with c_n = c_t the drag is isotropic and a slender body cannot propel itself (Gray & Hancock 1955)
    still = anguilla.simulate(fluid=_LinearDrag(0.5, 0.5), n_links=20, t_end=1.0)
    assert abs(still.mas) < 1e-6 < run.mas


def test_the_protocols_worked_example_runs_as_printed(capsys):
    doc = forcing.__doc__
    code = doc[doc.index("::\n\n    import numba") + 3: doc.index("Units: SI throughout.")]
    exec(compile("\n".join(line[4:] for line in code.splitlines()), "forcing-docstring-example", "exec"), {})
    out = capsys.readouterr().out
    assert out.startswith("MAS 0.") and "energy balance closes to" in out


def test_a_force_law_runs_the_same_given_as_a_callable_or_as_a_forcing():
    body = bodymod.make_body(n_links=12)
    drag = resistive.TaylorDrag.for_body(body)

    def law(x, y, vx, vy, phi, t):
        return drag(x, y, vx, vy, phi, t)

    runs = [anguilla.simulate(n_links=12, t_end=0.6, dt=5e-4, fluid=f) for f in (law, forcing.ForceLaw(law))]
    np.testing.assert_array_equal(runs[0].phi, runs[1].phi)
    # Taylor's drag built by hand is the compiled forcing of fluid=True, checked against the body
    mine, default = (anguilla.simulate(n_links=12, t_end=0.6, fluid=f) for f in (drag, True))
    np.testing.assert_array_equal(mine.phi, default.phi)


def test_least_power_takes_the_forcings_a_taylor_drag_or_none():
    run = anguilla.simulate(n_links=12, t_end=0.6)
    by_forcings = energetics.least_power(run.body, run.forcings, 0.1)
    assert by_forcings > 0
    assert energetics.least_power(run.body, resistive.TaylorDrag.for_body(run.body), 0.1) == by_forcings
    assert np.isnan(energetics.least_power(run.body, None, 0.1))
    with pytest.raises(ValueError, match="must be a run's forcings"):
        energetics.least_power(run.body, "water", 0.1)


def test_energy_rate_refuses_forcings_it_cannot_count():
    run = anguilla.simulate(n_links=12, t_end=0.6, hydrodynamics="resistive+reactive")
    with pytest.raises(ValueError, match="energy_rate counts forces per unit length only.*ReactiveForcing"):
        run.energy_rate()

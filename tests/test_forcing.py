"""Forcings (anguilla.fluids.forcing): compiled external forces summed by the stepper."""
import numpy as np
import pytest

import anguilla
from anguilla.fluids import forcing, resistive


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
